//! Experiments over a grid of parameter values: `iaca sweep`, `iaca merge`, and
//! `compare --set`, in the library so that the app can run the same code.
//!
//! An [`Experiment`] varies one or more [`Key`]s over lists of values; every point
//! of the grid (all combinations, the first key outermost) is the scenario with
//! those values set, validated exactly as a file is, and runs seeds
//! `seed..seed + runs` for each algorithm. A point's statistics are therefore
//! those of `compare --set KEY=VALUE …` with the same seeds, to the last digit.
//!
//! Running is one flat rayon job list over (point, algorithm, seed), gathered in
//! order, so results do not depend on the thread count. A world is built once per
//! distinct value of the world keys (colony keys never change it), and an η table
//! once per world, variant, w and β.
//!
//! ```
//! use iaca::sweep::{Experiment, Vary};
//! use iaca::{Algorithm, Scenario};
//! let mut exp = Experiment::new(Scenario::paper(), vec![Algorithm::Optimal], 2, 1);
//! exp.vary = vec![Vary::parse("aircraft.max_turn_deg=45,90").unwrap()];
//! let result = exp.prepare().unwrap().run(&|_| {}, &Default::default()).unwrap();
//! assert!(result.complete);
//! assert_eq!(result.points.len(), 2);
//! ```

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fmt::{self, Write as _};
use std::str::FromStr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::colony::{Colony, Heuristic, Variant};
use crate::error::{Invalid, PlanError};
use crate::keys::{Affects, Key, UnknownKey};
use crate::memory::{self, MemoryEstimate};
use crate::optimal::Budget;
use crate::params::ColonyParams;
use crate::plan::{Algorithm, plan_with};
use crate::scenario::Scenario;
use crate::stats::{PairedGain, ResultRecord, RunSummary, Statistic, all_paired, summarize_runs};
use crate::world::World;

/// The most points a grid may have.
pub const MAX_POINTS: usize = 1_000_000;
/// The most values one `START:STOP:COUNT` may give.
pub const MAX_VALUES: u64 = 100_000;

/// Why an experiment cannot start, or shards cannot be merged.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SweepError {
    /// Text that is not `KEY=VALUE`, a list, or `K/N`.
    #[error("{0}")]
    Syntax(String),
    /// A key that is not in the table.
    #[error(transparent)]
    UnknownKey(#[from] UnknownKey),
    /// A value outside its key's own range.
    #[error(transparent)]
    Invalid(#[from] Invalid),
    /// A point of the grid that breaks a rule of the file (a cross-field rule or the world).
    #[error("at the point {point}: {invalid}")]
    Point {
        /// The point's values, `colony.alpha=0.5, colony.beta=1`.
        point: String,
        /// What is wrong.
        invalid: Invalid,
    },
    /// The experiment as a whole is not runnable (no algorithm, too many points, …).
    #[error("{0}")]
    Experiment(String),
    /// Results that cannot be merged.
    #[error("cannot merge: {0}")]
    Merge(String),
}

/// Split `KEY=VALUE` and look up the key.
fn parse_assignment(s: &str) -> Result<(Key, &str), SweepError> {
    let (k, v) = s.split_once('=').ok_or_else(|| {
        SweepError::Syntax(format!(
            "`{s}` is not KEY=VALUE (a key such as colony.alpha, aircraft.max_turn_deg or space.ceiling_km)"
        ))
    })?;
    let key: Key = k.trim().parse()?;
    Ok((key, v.trim()))
}

/// A number as written on the command line (`inf` and `NaN` parse, then fail their range).
fn parse_number(s: &str) -> Result<f64, SweepError> {
    let t = s.trim();
    t.parse::<f64>()
        .map_err(|_| SweepError::Syntax(format!("`{t}` is not a number")))
}

/// `KEY=VALUE` for `--set`: the key must exist and the value lie in its own range.
///
/// ```
/// use iaca::sweep::parse_set;
/// assert_eq!(parse_set("colony.alpha=3").unwrap(), (iaca::Key::Alpha, 3.0));
/// assert_eq!(parse_set("colony.alpha=30").unwrap_err().to_string(),
///     "`colony.alpha` = 30.0: must be in [0.0, 20.0]");
/// ```
pub fn parse_set(s: &str) -> Result<(Key, f64), SweepError> {
    let (key, v) = parse_assignment(s)?;
    let v = parse_number(v)?;
    key.check(v)?;
    Ok((key, v))
}

/// `v1,v2,...` or `START:STOP:COUNT` (COUNT evenly spaced values, both ends included).
///
/// ```
/// use iaca::sweep::parse_list;
/// assert_eq!(parse_list("0.5:5:10").unwrap(), [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0]);
/// assert_eq!(parse_list("1, 2,4").unwrap(), [1.0, 2.0, 4.0]);
/// assert!(parse_list("1:2").is_err());
/// ```
pub fn parse_list(s: &str) -> Result<Vec<f64>, SweepError> {
    let t = s.trim();
    if t.is_empty() {
        return Err(SweepError::Syntax(
            "an empty list; write v1,v2,... or START:STOP:COUNT".into(),
        ));
    }
    let values = if t.contains(':') {
        let parts: Vec<&str> = t.split(':').collect();
        let [start, stop, count] = parts.as_slice() else {
            return Err(SweepError::Syntax(format!(
                "`{t}` is not START:STOP:COUNT (three parts separated by `:`)"
            )));
        };
        let (start, stop) = (parse_number(start)?, parse_number(stop)?);
        if !start.is_finite() || !stop.is_finite() {
            return Err(SweepError::Syntax(format!(
                "`{t}`: START and STOP must be finite numbers"
            )));
        }
        let count: u64 = count.trim().parse().map_err(|_| {
            SweepError::Syntax(format!(
                "`{t}`: COUNT `{}` is not a whole number",
                count.trim()
            ))
        })?;
        if !(2..=MAX_VALUES).contains(&count) {
            return Err(SweepError::Syntax(format!(
                "`{t}`: COUNT must be in [2, {MAX_VALUES}] (both ends are included)"
            )));
        }
        let last = (count - 1) as f64;
        (0..count)
            .map(|i| {
                if i + 1 == count {
                    stop
                } else {
                    start + (stop - start) * (i as f64) / last
                }
            })
            .collect()
    } else {
        t.split(',')
            .map(parse_number)
            .collect::<Result<Vec<f64>, _>>()?
    };
    for (i, v) in values.iter().enumerate() {
        if values[..i].iter().any(|w| w.to_bits() == v.to_bits()) {
            return Err(SweepError::Syntax(format!(
                "`{t}`: the value {} appears twice",
                crate::params::fmt_num(*v)
            )));
        }
    }
    Ok(values)
}

/// One varied key and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The key.
    pub key: Key,
    /// Its values, in order; each inside the key's own range.
    pub values: Vec<f64>,
}

impl Vary {
    /// `KEY=LIST` as `--vary` takes it; every value is checked against the key's range.
    pub fn parse(s: &str) -> Result<Self, SweepError> {
        let (key, list) = parse_assignment(s)?;
        let values = parse_list(list)?;
        for &v in &values {
            key.check(v)?;
        }
        Ok(Self { key, values })
    }
}

/// `--shard K/N`: run only the points p with p mod N = K − 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// K, 1-based.
    pub index: u32,
    /// N.
    pub count: u32,
}

impl Shard {
    /// Whether point `p` (0-based) belongs to this shard.
    pub fn holds(self, p: usize) -> bool {
        p % self.count as usize == (self.index - 1) as usize
    }
}

impl FromStr for Shard {
    type Err = SweepError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || SweepError::Syntax(format!("`{s}` is not K/N with 1 ≤ K ≤ N"));
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let number = |t: &str| -> Result<u32, SweepError> {
            let t = t.trim();
            t.parse().map_err(|_| {
                if !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit()) {
                    SweepError::Syntax(format!(
                        "`{s}`: {t} is above the largest shard count, {}",
                        u32::MAX
                    ))
                } else {
                    bad()
                }
            })
        };
        let (index, count) = (number(k)?, number(n)?);
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// An experiment: a scenario, the keys varied, the algorithms and the seeds.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// The scenario every point starts from.
    pub scenario: Scenario,
    /// The varied keys; the grid is all combinations, the first key outermost.
    pub vary: Vec<Vary>,
    /// The planners, in output order.
    pub algorithms: Vec<Algorithm>,
    /// Runs per point and algorithm.
    pub runs: u32,
    /// Seed of run 0.
    pub seed: u64,
    /// Which length of each run counts.
    pub statistic: Statistic,
    /// The exact search's budget (`optimal`).
    pub budget: Budget,
    /// Run only a shard of the points.
    pub shard: Option<Shard>,
}

/// One point of a prepared experiment.
#[derive(Debug, Clone)]
struct Point {
    /// Its index in the whole grid.
    index: usize,
    /// The varied keys' values.
    set: Vec<(Key, f64)>,
    /// The colony parameters at this point.
    params: ColonyParams,
    /// Index into [`Prepared`]'s distinct worlds.
    world: usize,
}

/// An experiment whose every point is validated. Its distinct worlds are built
/// when [`Prepared::run`] needs them, a batch of [`Prepared::worlds_at_once`] at a
/// time, and freed as soon as the batch's runs are done.
#[derive(Debug)]
pub struct Prepared {
    experiment: Experiment,
    /// Every point of the grid (the shard's are run).
    points: Vec<Point>,
    /// The scenario of each distinct world (by the world keys' values).
    worlds: Vec<Scenario>,
    /// Worlds alive at once while running (at least 1).
    worlds_at_once: usize,
}

/// The grid of all combinations, the first key outermost.
pub fn grid(vary: &[Vary]) -> Vec<Vec<(Key, f64)>> {
    let mut points = vec![Vec::new()];
    for v in vary {
        points = points
            .into_iter()
            .flat_map(|p| {
                v.values.iter().map(move |&x| {
                    let mut q = p.clone();
                    q.push((v.key, x));
                    q
                })
            })
            .collect();
    }
    points
}

/// `colony.alpha=0.5, colony.beta=1`.
fn point_name(set: &[(Key, f64)]) -> String {
    set.iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The scenario with `set` applied and validated exactly as a file is (the schema's
/// rules; the world is checked by building it).
pub fn point_scenario(base: &Scenario, set: &[(Key, f64)]) -> Result<Scenario, Invalid> {
    let mut s = base.clone();
    for &(k, v) in set {
        k.set(&mut s, v)?;
    }
    s.validate_blaming(&|k| set.iter().any(|&(key, _)| key == k))?;
    Ok(s)
}

impl Experiment {
    /// An experiment on `scenario` with nothing varied (one point), statistic `best`.
    pub fn new(scenario: Scenario, algorithms: Vec<Algorithm>, runs: u32, seed: u64) -> Self {
        Self {
            scenario,
            vary: Vec::new(),
            algorithms,
            runs,
            seed,
            statistic: Statistic::Best,
            budget: Budget::default(),
            shard: None,
        }
    }

    /// Validate every point of the grid (all shards', so every shard refuses the same
    /// grid), one world per distinct value of the world keys; the worlds themselves are
    /// built by [`Prepared::run`] ([`World::check_endpoints`] refuses here exactly what
    /// [`World::new`] would).
    pub fn prepare(&self) -> Result<Prepared, SweepError> {
        if self.algorithms.is_empty() {
            return Err(SweepError::Experiment("no algorithm to run".into()));
        }
        if self.runs == 0 {
            return Err(SweepError::Experiment("runs must be at least 1".into()));
        }
        for (i, v) in self.vary.iter().enumerate() {
            if self.vary[..i].iter().any(|w| w.key == v.key) {
                return Err(SweepError::Experiment(format!(
                    "`{}` is varied twice",
                    v.key
                )));
            }
        }
        let total = self
            .vary
            .iter()
            .try_fold(1usize, |n, v| n.checked_mul(v.values.len()))
            .filter(|&n| n <= MAX_POINTS)
            .ok_or_else(|| {
                SweepError::Experiment(format!("the grid has more than {MAX_POINTS} points"))
            })?;
        let mut points = Vec::with_capacity(total);
        let mut worlds: Vec<Scenario> = Vec::new();
        let mut world_of: HashMap<Vec<u64>, usize> = HashMap::new();
        for (index, set) in grid(&self.vary).into_iter().enumerate() {
            let at = |invalid| SweepError::Point {
                point: point_name(&set),
                invalid,
            };
            let s = point_scenario(&self.scenario, &set).map_err(at)?;
            let signature: Vec<u64> = set
                .iter()
                .filter(|(k, _)| k.affects() == Affects::World)
                .map(|(_, v)| v.to_bits())
                .collect();
            let world = match world_of.get(&signature) {
                Some(&w) => w,
                None => {
                    World::check_endpoints(&s).map_err(at)?;
                    worlds.push(s.clone());
                    world_of.insert(signature, worlds.len() - 1);
                    worlds.len() - 1
                }
            };
            points.push(Point {
                index,
                set,
                params: s.colony,
                world,
            });
        }
        Ok(Prepared {
            experiment: self.clone(),
            points,
            worlds,
            worlds_at_once: rayon::current_num_threads().max(1),
        })
    }
}

/// What an η table depends on besides the world and variant.
fn heuristic_key(p: &ColonyParams) -> [u64; 4] {
    [
        p.w.to_bits(),
        p.beta.to_bits(),
        p.plus_heuristic_floor.to_bits(),
        p.plus_safety_km.to_bits(),
    ]
}

/// One unit of work.
#[derive(Debug, Clone, Copy)]
enum Job {
    /// Run `seed + run` of colony algorithm number `alg` at point number `point` (of the shard).
    Colony { point: usize, alg: usize, run: u32 },
    /// The exact optimum of a world (deterministic: one search stands for every run).
    Optimal { world: usize },
}

impl Prepared {
    /// The experiment.
    pub fn experiment(&self) -> &Experiment {
        &self.experiment
    }

    /// Points in the whole grid.
    pub fn grid_points(&self) -> usize {
        self.points.len()
    }

    /// The shard's points.
    fn selected(&self) -> Vec<&Point> {
        self.points
            .iter()
            .filter(|p| self.experiment.shard.is_none_or(|s| s.holds(p.index)))
            .collect()
    }

    /// Points this shard runs.
    pub fn shard_points(&self) -> usize {
        self.selected().len()
    }

    /// Runs this shard makes, as the progress counts them (an `optimal` search counts
    /// as `runs` runs of every point it stands for).
    pub fn total_runs(&self) -> u64 {
        self.shard_points() as u64
            * self.experiment.algorithms.len() as u64
            * u64::from(self.experiment.runs)
    }

    /// Distinct worlds (one per distinct value of the world keys).
    pub fn world_count(&self) -> usize {
        self.worlds.len()
    }

    /// Worlds alive at once while running: by default the thread count of the rayon
    /// pool [`Experiment::prepare`] ran in.
    pub fn worlds_at_once(&self) -> usize {
        self.worlds_at_once
    }

    /// Keep at most `worlds` worlds alive at once (at least 1); the results do not
    /// depend on it.
    pub fn set_worlds_at_once(&mut self, worlds: usize) {
        self.worlds_at_once = worlds.max(1);
    }

    /// The memory [`Prepared::run`] needs ([`crate::memory`]): its largest batch of
    /// worlds with their η tables shared, and the largest run of any point's
    /// algorithms per thread.
    pub fn memory_estimate(&self) -> MemoryEstimate {
        let selected = self.selected();
        let mut per_world = vec![0u64; self.worlds.len()];
        let mut tables: HashSet<(usize, Variant, [u64; 4])> = HashSet::new();
        let mut per_run = 0;
        for p in &selected {
            let n = memory::nodes(&self.worlds[p.world]);
            per_world[p.world] = memory::world_bytes(&self.worlds[p.world]);
            for &a in &self.experiment.algorithms {
                per_run = per_run.max(memory::run_bytes(n, a));
                if let Algorithm::Colony(v) = a
                    && tables.insert((p.world, v, heuristic_key(&p.params)))
                {
                    per_world[p.world] +=
                        memory::heuristic_bytes(&self.worlds[p.world], v, &p.params);
                }
            }
        }
        per_world.sort_unstable_by(|a, b| b.cmp(a));
        MemoryEstimate {
            shared_bytes: per_world.iter().take(self.worlds_at_once).sum(),
            per_run_bytes: per_run,
            alone_bytes: 0,
        }
    }

    /// Run the shard's points; `progress(n)` is called as `n` runs finish. When
    /// `stop` is set, no new run starts and the points that finished are returned
    /// with `complete: false`.
    pub fn run(
        &self,
        progress: &(dyn Fn(u64) + Sync),
        stop: &AtomicBool,
    ) -> Result<SweepResult, PlanError> {
        let exp = &self.experiment;
        let selected = self.selected();
        let runs = exp.runs;

        // η tables: one per world, variant, w and β.
        type HKey = (usize, Variant, [u64; 4]);
        let hkey = |p: &Point, v: Variant| (p.world, v, heuristic_key(&p.params));

        // Optimal searches: one per world that a selected point uses, weighted by its points.
        let has_optimal = exp.algorithms.contains(&Algorithm::Optimal);
        let mut optimal_weight: BTreeMap<usize, u64> = BTreeMap::new();
        if has_optimal {
            for p in &selected {
                *optimal_weight.entry(p.world).or_default() += u64::from(runs);
            }
        }
        let mut jobs: Vec<Job> = optimal_weight
            .keys()
            .map(|&world| Job::Optimal { world })
            .collect();
        let optimal_jobs = jobs.len();
        for point in 0..selected.len() {
            for (alg, a) in exp.algorithms.iter().enumerate() {
                if matches!(a, Algorithm::Colony(_)) {
                    jobs.extend((0..runs).map(|run| Job::Colony { point, alg, run }));
                }
            }
        }

        // The worlds in batches, each freed once its runs are done: a job's result does
        // not depend on which batch it ran in.
        let mut jobs_of_world: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for (j, job) in jobs.iter().enumerate() {
            let world = match *job {
                Job::Optimal { world } => world,
                Job::Colony { point, .. } => selected[point].world,
            };
            jobs_of_world.entry(world).or_default().push(j);
        }
        let used: Vec<usize> = jobs_of_world.keys().copied().collect();
        let run_job = |job: &Job,
                       worlds: &HashMap<usize, Arc<World>>,
                       heuristics: &HashMap<HKey, Arc<Heuristic>>|
         -> Option<Result<RunSummary, PlanError>> {
            if stop.load(Ordering::Relaxed) {
                return None;
            }
            let r = match *job {
                Job::Optimal { world } => {
                    let r = plan_with(
                        &worlds[&world],
                        Algorithm::Optimal,
                        &exp.scenario.colony,
                        exp.seed,
                        None,
                        &exp.budget,
                    );
                    progress(optimal_weight.get(&world).copied().unwrap_or(0));
                    r
                }
                Job::Colony { point, alg, run } => {
                    let p = selected[point];
                    let a = exp.algorithms[alg];
                    let h = match a {
                        Algorithm::Colony(v) => heuristics.get(&hkey(p, v)),
                        Algorithm::Optimal => None,
                    };
                    let r = plan_with(
                        &worlds[&p.world],
                        a,
                        &p.params,
                        exp.seed.wrapping_add(u64::from(run)),
                        h,
                        &exp.budget,
                    );
                    progress(1);
                    r
                }
            };
            Some(r.map(|o| RunSummary::of(&o)))
        };
        let mut outcomes: Vec<Option<Result<RunSummary, PlanError>>> = vec![None; jobs.len()];
        for batch in used.chunks(self.worlds_at_once) {
            if stop.load(Ordering::Relaxed) {
                break;
            }
            let built: Vec<Arc<World>> = batch
                .par_iter()
                .map(|&w| World::new(&self.worlds[w]).map(Arc::new))
                .collect::<Result<_, _>>()
                .map_err(PlanError::from)?;
            let worlds: HashMap<usize, Arc<World>> = batch.iter().copied().zip(built).collect();
            let mut wanted: Vec<(HKey, &Point, Variant)> = Vec::new();
            let mut seen: HashSet<HKey> = HashSet::new();
            for p in selected.iter().filter(|p| worlds.contains_key(&p.world)) {
                if !worlds[&p.world].goal_reachable() {
                    // No ant walks there: no table is needed.
                    continue;
                }
                for alg in &exp.algorithms {
                    if let Algorithm::Colony(v) = *alg {
                        let k = hkey(p, v);
                        if seen.insert(k) {
                            wanted.push((k, p, v));
                        }
                    }
                }
            }
            let heuristics: HashMap<HKey, Arc<Heuristic>> = wanted
                .par_iter()
                .map(|&(k, p, v)| {
                    let h = Colony::build_heuristic(&worlds[&p.world], v, &p.params);
                    (k, Arc::new(h))
                })
                .collect();
            let in_batch: Vec<usize> = batch
                .iter()
                .flat_map(|w| jobs_of_world[w].iter().copied())
                .collect();
            let done: Vec<(usize, Option<Result<RunSummary, PlanError>>)> = in_batch
                .par_iter()
                .map(|&j| (j, run_job(&jobs[j], &worlds, &heuristics)))
                .collect();
            for (j, r) in done {
                outcomes[j] = r;
            }
        }

        let mut done: Vec<Option<RunSummary>> = Vec::with_capacity(outcomes.len());
        for o in outcomes {
            done.push(o.transpose()?);
        }
        let optimal_of: HashMap<usize, Option<RunSummary>> = optimal_weight
            .keys()
            .enumerate()
            .map(|(i, &w)| (w, done[i]))
            .collect();
        let mut colony_runs = done[optimal_jobs..].chunks(runs as usize);

        let mut points = Vec::with_capacity(selected.len());
        for p in &selected {
            let mut results = Vec::with_capacity(exp.algorithms.len());
            let mut per_run: Vec<Vec<RunSummary>> = Vec::with_capacity(exp.algorithms.len());
            let mut finished = true;
            for &a in &exp.algorithms {
                let summaries: Option<Vec<RunSummary>> = match a {
                    Algorithm::Optimal => optimal_of
                        .get(&p.world)
                        .copied()
                        .flatten()
                        .map(|one| vec![one; runs as usize]),
                    Algorithm::Colony(_) => colony_runs
                        .next()
                        .and_then(|chunk| chunk.iter().copied().collect()),
                };
                match summaries {
                    Some(s) => {
                        results.push(ResultRecord::new(&summarize_runs(a, &s, exp.statistic)));
                        per_run.push(s);
                    }
                    None => finished = false,
                }
            }
            if finished {
                let runs_of: Vec<(Algorithm, &[RunSummary])> = exp
                    .algorithms
                    .iter()
                    .copied()
                    .zip(per_run.iter().map(Vec::as_slice))
                    .collect();
                let paired = all_paired(&runs_of, exp.statistic);
                points.push(PointRecord {
                    set: p
                        .set
                        .iter()
                        .map(|(k, v)| (k.path().to_owned(), *v))
                        .collect(),
                    results,
                    paired,
                    runs: per_run,
                });
            }
        }
        Ok(SweepResult {
            scenario: exp.scenario.name.clone(),
            scenario_digest: Some(scenario_digest(&exp.scenario)),
            runs,
            seed: exp.seed,
            statistic: exp.statistic,
            complete: points.len() == selected.len(),
            vary: exp
                .vary
                .iter()
                .map(|v| VaryRecord {
                    key: v.key.path().to_owned(),
                    values: v.values.clone(),
                })
                .collect(),
            points,
        })
    }
}

/// One varied key as the JSON writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VaryRecord {
    /// The key's path.
    pub key: String,
    /// Its values.
    pub values: Vec<f64>,
}

/// One point's results. Two points are equal when what the JSON holds is (the
/// in-memory per-run summaries are left out: a merged sweep has none).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointRecord {
    /// The varied keys' values.
    pub set: BTreeMap<String, f64>,
    /// One row per algorithm, in the experiment's order.
    pub results: Vec<ResultRecord>,
    /// Every pair of algorithms compared seed by seed (absent in files written before
    /// it existed).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub paired: Vec<PairedGain>,
    /// Per algorithm (the experiment's order), each run's summary, seed by seed: kept
    /// in memory for `sweep --per-run`, not written to the JSON.
    #[serde(skip)]
    pub runs: Vec<Vec<RunSummary>>,
}

impl PartialEq for PointRecord {
    fn eq(&self, other: &Self) -> bool {
        self.set == other.set && self.results == other.results && self.paired == other.paired
    }
}

/// What `iaca sweep --json` writes and `iaca merge` reads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepResult {
    /// The scenario's name.
    pub scenario: String,
    /// A digest of the whole scenario (its canonical TOML, FNV-1a 64, hex), so that
    /// `merge` refuses shards of two scenarios that share a name. Absent in files
    /// written before it existed (then only the name is compared).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario_digest: Option<String>,
    /// Runs per point and algorithm.
    pub runs: u32,
    /// Seed of run 0.
    pub seed: u64,
    /// Which length of each run counts.
    pub statistic: Statistic,
    /// Whether every point (of the shard, or of the grid once merged) is present.
    pub complete: bool,
    /// The varied keys and values: the grid.
    pub vary: Vec<VaryRecord>,
    /// The points that finished, in grid order.
    pub points: Vec<PointRecord>,
}

impl SweepResult {
    /// The points of the grid.
    pub fn grid_points(&self) -> usize {
        self.vary.iter().map(|v| v.values.len()).product()
    }

    /// The index in the grid of a point, from its values.
    fn index_of(&self, p: &PointRecord) -> Option<usize> {
        if p.set.len() != self.vary.len() {
            return None;
        }
        let mut index = 0;
        for v in &self.vary {
            let x = p.set.get(&v.key)?;
            let i = v.values.iter().position(|w| w.to_bits() == x.to_bits())?;
            index = index * v.values.len() + i;
        }
        Some(index)
    }

    /// CSV: a header, then one row per point and algorithm: the varied keys,
    /// `algorithm, found, runs, mean_km, max_km, min_km, mean_ms, ants_reached_pct,
    /// sd_km, mean_ci95_km` (an empty cell where a value is null).
    pub fn to_csv(&self) -> String {
        let mut s = String::new();
        for v in &self.vary {
            let _ = write!(s, "{},", v.key);
        }
        s.push_str(
            "algorithm,found,runs,mean_km,max_km,min_km,mean_ms,ants_reached_pct,sd_km,mean_ci95_km\n",
        );
        let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
        for p in &self.points {
            for r in &p.results {
                for v in &self.vary {
                    let _ = write!(
                        s,
                        "{},",
                        p.set.get(&v.key).map(|x| x.to_string()).unwrap_or_default()
                    );
                }
                let _ = writeln!(
                    s,
                    "{},{},{},{},{},{},{},{},{},{}",
                    r.algorithm,
                    r.found,
                    self.runs,
                    opt(r.mean_km),
                    opt(r.max_km),
                    opt(r.min_km),
                    r.mean_ms,
                    opt(r.ants_reached_pct),
                    opt(r.sd_km),
                    opt(r.mean_ci95_km)
                );
            }
        }
        s
    }
}

/// The digest [`SweepResult::scenario_digest`] records: FNV-1a 64 of the scenario's
/// canonical TOML, as 16 hex digits.
pub fn scenario_digest(scenario: &Scenario) -> String {
    let h = scenario
        .to_toml_string()
        .bytes()
        .fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        });
    format!("{h:016x}")
}

/// The shape every sweep result has, which `iaca sweep` never writes otherwise: at
/// least 1 run, one or two varied keys, no value listed twice, no more runs with a
/// path than runs. `vary` is each key with its values, `found` each result row as
/// (point, algorithm, runs with a path). `merge` and the study's report both check
/// their files with it; the message names no file.
pub fn check_shape<'a>(
    runs: u32,
    vary: &[(&str, &[f64])],
    found: impl IntoIterator<Item = (&'a BTreeMap<String, f64>, &'a str, u32)>,
) -> Result<(), String> {
    if runs == 0 {
        return Err("\"runs\" is 0; a sweep has at least 1 run per point".into());
    }
    if !(1..=2).contains(&vary.len()) {
        return Err(format!(
            "\"vary\" lists {} keys; a sweep varies one or two",
            vary.len()
        ));
    }
    for (key, values) in vary {
        for (i, x) in values.iter().enumerate() {
            if values[..i].iter().any(|y| y.to_bits() == x.to_bits()) {
                return Err(format!("the values of {key} list {x} twice"));
            }
        }
    }
    for (set, algorithm, n) in found {
        if n > runs {
            return Err(format!(
                "the point {set:?}: {algorithm} found a path in {n} of {runs} runs"
            ));
        }
    }
    Ok(())
}

/// [`check_shape`] of one file to merge.
fn check_part(name: &str, r: &SweepResult) -> Result<(), SweepError> {
    let vary: Vec<(&str, &[f64])> = r
        .vary
        .iter()
        .map(|v| (v.key.as_str(), v.values.as_slice()))
        .collect();
    let found = r.points.iter().flat_map(|p| {
        p.results
            .iter()
            .map(move |x| (&p.set, x.algorithm.as_str(), x.found))
    });
    check_shape(r.runs, &vary, found).map_err(|e| SweepError::Merge(format!("{name}: {e}")))?;
    for p in &r.points {
        for x in &p.results {
            x.check().map_err(|e| {
                SweepError::Merge(format!(
                    "{name}: the point {:?}, {}: {e}",
                    p.set, x.algorithm
                ))
            })?;
        }
    }
    Ok(())
}

/// Join shards (`name`, result) into one result in grid order, after checking that
/// each is a sweep's result, and that scenario (name and digest), seed, runs,
/// statistic, grid and algorithms agree; a point present twice is refused.
/// `complete` is whether every point of the grid is present.
pub fn merge(parts: &[(String, SweepResult)]) -> Result<SweepResult, SweepError> {
    let Some((first_name, first)) = parts.first() else {
        return Err(SweepError::Merge("no results to merge".into()));
    };
    for (name, r) in parts {
        check_part(name, r)?;
    }
    let algorithms = |r: &SweepResult| {
        r.points.first().map(|p| {
            p.results
                .iter()
                .map(|x| x.algorithm.clone())
                .collect::<Vec<_>>()
        })
    };
    let mut algs = algorithms(first);
    let mut slots: Vec<Option<(usize, PointRecord)>> = vec![None; first.grid_points()];
    for (part, (name, r)) in parts.iter().enumerate() {
        let differ = |what: &str, a: &dyn fmt::Display, b: &dyn fmt::Display| {
            SweepError::Merge(format!(
                "{name} and {first_name} differ in {what}: {a} vs {b}"
            ))
        };
        if r.scenario != first.scenario {
            return Err(differ("scenario", &r.scenario, &first.scenario));
        }
        if let (Some(a), Some(b)) = (&r.scenario_digest, &first.scenario_digest)
            && a != b
        {
            return Err(differ(
                "scenario content (same name, another map, aircraft or colony)",
                a,
                b,
            ));
        }
        if r.seed != first.seed {
            return Err(differ("seed", &r.seed, &first.seed));
        }
        if r.runs != first.runs {
            return Err(differ("runs", &r.runs, &first.runs));
        }
        if r.statistic != first.statistic {
            return Err(differ("statistic", &r.statistic, &first.statistic));
        }
        if r.vary != first.vary {
            let grid = |r: &SweepResult| {
                r.vary
                    .iter()
                    .map(|v| {
                        format!(
                            "{}=[{}]",
                            v.key,
                            v.values
                                .iter()
                                .map(f64::to_string)
                                .collect::<Vec<_>>()
                                .join(",")
                        )
                    })
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            return Err(differ("grid", &grid(r), &grid(first)));
        }
        for p in &r.points {
            let these: Vec<String> = p.results.iter().map(|x| x.algorithm.clone()).collect();
            match &algs {
                Some(a) if *a != these => {
                    return Err(differ("algorithms", &these.join(","), &a.join(",")));
                }
                Some(_) => {}
                None => algs = Some(these),
            }
            let index = r.index_of(p).ok_or_else(|| {
                SweepError::Merge(format!("{name}: a point {:?} is not on its grid", p.set))
            })?;
            match slots.get_mut(index) {
                Some(Some((other, _))) => {
                    return Err(SweepError::Merge(format!(
                        "the point {:?} is in both {} and {name} (shards overlap)",
                        p.set, parts[*other].0
                    )));
                }
                Some(slot) => *slot = Some((part, p.clone())),
                None => {
                    return Err(SweepError::Merge(format!(
                        "{name}: a point beyond the grid"
                    )));
                }
            }
        }
    }
    let total = slots.len();
    let points: Vec<PointRecord> = slots.into_iter().flatten().map(|(_, p)| p).collect();
    Ok(SweepResult {
        scenario: first.scenario.clone(),
        // Vouched for only when every part carries it (they then all agree).
        scenario_digest: parts
            .iter()
            .all(|(_, r)| r.scenario_digest.is_some())
            .then(|| first.scenario_digest.clone())
            .flatten(),
        runs: first.runs,
        seed: first.seed,
        statistic: first.statistic,
        complete: points.len() == total,
        vary: first.vary.clone(),
        points,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_parse_and_refuse() {
        assert_eq!(parse_list("0:1:3").ok(), Some(vec![0.0, 0.5, 1.0]));
        assert_eq!(parse_list("5:0.5:2").ok(), Some(vec![5.0, 0.5]));
        let e = |s: &str| parse_list(s).unwrap_err().to_string();
        assert!(
            e("1:2:1").contains("COUNT must be in [2,"),
            "{}",
            e("1:2:1")
        );
        assert!(e("1:2:x").contains("COUNT `x` is not a whole number"));
        assert!(e("1:2:2.5").contains("is not a whole number"));
        assert!(e("1:2").contains("is not START:STOP:COUNT"));
        assert!(e("1:2:3:4").contains("is not START:STOP:COUNT"));
        assert!(e("a:2:3").contains("`a` is not a number"));
        assert!(e("1:inf:3").contains("must be finite"));
        assert!(e("1,,2").contains("`` is not a number"));
        assert!(e("1,2,1").contains("the value 1.0 appears twice"));
        assert!(e("3:3:2").contains("appears twice"));
        assert!(e("").contains("an empty list"));
    }

    #[test]
    fn the_grid_is_every_combination_first_key_outermost() {
        let a = Vary::parse("colony.alpha=1,2").unwrap_or_else(|e| panic!("{e}"));
        let b = Vary::parse("colony.beta=0:1:3").unwrap_or_else(|e| panic!("{e}"));
        let g = grid(&[a, b]);
        assert_eq!(g.len(), 6);
        assert_eq!(g[1], [(Key::Alpha, 1.0), (Key::Beta, 0.5)]);
        assert_eq!(g[3], [(Key::Alpha, 2.0), (Key::Beta, 0.0)]);
    }

    #[test]
    fn shards_parse() {
        assert_eq!(
            "2/3".parse::<Shard>().ok(),
            Some(Shard { index: 2, count: 3 })
        );
        for bad in ["0/2", "3/2", "1", "a/b", "1/0"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        let s = Shard { index: 2, count: 3 };
        assert_eq!((0..7).filter(|&p| s.holds(p)).collect::<Vec<_>>(), [1, 4]);
    }

    #[test]
    fn bad_points_are_refused_before_running() {
        let mut exp = Experiment::new(Scenario::paper(), vec![Algorithm::Optimal], 1, 1);
        exp.vary = vec![Vary::parse("colony.tau_min=0.5,7").unwrap_or_else(|e| panic!("{e}"))];
        let e = exp.prepare().unwrap_err().to_string();
        assert_eq!(
            e,
            "at the point colony.tau_min=7: `colony.tau_min` = 7.0: must be below tau_max = 6.0"
        );
    }
}
