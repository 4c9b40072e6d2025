//! The paper's Monte-Carlo experiment: `runs` independent runs per algorithm,
//! run k seeded with `seed + k`, in parallel with rayon, gathered in run order
//! so that the statistics are identical for any number of threads.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::colony::Colony;
use crate::error::PlanError;
use crate::params::ColonyParams;
use crate::plan::{Algorithm, PlanOutcome, plan};
use crate::world::World;

/// Which length of a run the statistics take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Statistic {
    /// The run's best path so far after its last iteration (the paper's Table 1).
    #[default]
    Best,
    /// The best path of the run's final iteration; a run whose final iteration
    /// has no successful ant counts as not found.
    Last,
}

impl Statistic {
    /// The name on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::Best => "best",
            Self::Last => "last",
        }
    }
}

impl fmt::Display for Statistic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Statistic {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "best" => Ok(Self::Best),
            "last" => Ok(Self::Last),
            _ => Err(format!("unknown statistic `{s}`; expected best or last")),
        }
    }
}

/// What the statistics need of one run (a [`PlanOutcome`] without its path).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSummary {
    /// Length of the best path so far, km.
    pub best_km: Option<f64>,
    /// Length of the final iteration's best tour, km.
    pub last_km: Option<f64>,
    /// Wall time, seconds.
    pub elapsed_s: f64,
    /// `optimal`'s budget ran out.
    pub optimum_unknown: bool,
    /// Ants that reached the goal, over every iteration.
    pub ants_reached: u64,
    /// Ants that walked, over every iteration.
    pub ants_walked: u64,
}

impl RunSummary {
    /// The summary of one run.
    pub fn of(r: &PlanOutcome) -> Self {
        Self {
            best_km: r.length_km,
            last_km: r.last_iteration_km,
            elapsed_s: r.elapsed_s,
            optimum_unknown: r.optimum_unknown,
            ants_reached: r.ants_reached,
            ants_walked: r.ants_walked,
        }
    }

    /// The run's length under `statistic`.
    pub fn length_km(&self, statistic: Statistic) -> Option<f64> {
        match statistic {
            Statistic::Best => self.best_km,
            Statistic::Last => self.last_km,
        }
    }
}

/// Statistics of one algorithm over the runs (lengths over the runs that found a path).
#[derive(Debug, Clone, PartialEq)]
pub struct AlgorithmStats {
    /// Which planner.
    pub algorithm: Algorithm,
    /// Runs made.
    pub runs: u32,
    /// Runs that found a path.
    pub found: u32,
    /// `optimal` runs whose search budget ran out (the optimum is unknown).
    pub unknown: u32,
    /// Mean length, km.
    pub mean_km: Option<f64>,
    /// Longest, km.
    pub max_km: Option<f64>,
    /// Shortest, km.
    pub min_km: Option<f64>,
    /// Mean wall time per run, ms (measured, so not deterministic).
    pub mean_ms: f64,
    /// Percentage of the ants that reached the goal, over every iteration of
    /// every run (`None` for `optimal`, which has no ants).
    pub ants_reached_pct: Option<f64>,
}

/// One algorithm's row as `compare --json` and `sweep --json` write it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResultRecord {
    /// The planner's name.
    pub algorithm: String,
    /// Runs that found a path.
    pub found: u32,
    /// `optimal` only: `"optimal"`, `"no-path"` or `"unknown"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimum_status: Option<String>,
    /// Mean length, km.
    pub mean_km: Option<f64>,
    /// Longest, km.
    pub max_km: Option<f64>,
    /// Shortest, km.
    pub min_km: Option<f64>,
    /// Mean wall time per run, ms.
    pub mean_ms: f64,
    /// Percentage of the ants that reached the goal (`null` for `optimal`).
    pub ants_reached_pct: Option<f64>,
}

impl ResultRecord {
    /// Check what no run can produce: lengths that are not positive and finite, a
    /// mean outside [min, max] (beyond a relative 10⁻⁹, the drift of a plain sum in
    /// files written before means were compensated), lengths present without a path
    /// found or missing with one, a negative or non-finite time, a percentage outside
    /// [0, 100]. The error names the field and its value.
    pub fn check(&self) -> Result<(), String> {
        let lengths = [
            ("mean_km", self.mean_km),
            ("max_km", self.max_km),
            ("min_km", self.min_km),
        ];
        for (field, v) in lengths {
            match v {
                None if self.found > 0 => {
                    return Err(format!(
                        "{field} is null although {} run(s) found a path",
                        self.found
                    ));
                }
                Some(v) if self.found == 0 => {
                    return Err(format!("{field} is {v} although no run found a path"));
                }
                Some(v) if !(v.is_finite() && v > 0.0) => {
                    return Err(format!(
                        "{field} is {v}; a path's length is positive and finite"
                    ));
                }
                _ => {}
            }
        }
        if let (Some(mean), Some(max), Some(min)) = (self.mean_km, self.max_km, self.min_km) {
            let slack = 1e-9 * max;
            if min > max || mean < min - slack || mean > max + slack {
                return Err(format!(
                    "mean_km {mean}, min_km {min} and max_km {max}: a mean lies between the \
                     shortest and the longest"
                ));
            }
        }
        if !(self.mean_ms.is_finite() && self.mean_ms >= 0.0) {
            return Err(format!(
                "mean_ms is {}; a time is at least 0 and finite",
                self.mean_ms
            ));
        }
        if let Some(p) = self.ants_reached_pct
            && !(0.0..=100.0).contains(&p)
        {
            return Err(format!("ants_reached_pct is {p}; a share is 0 to 100"));
        }
        Ok(())
    }
}

impl ResultRecord {
    /// The record of `s`.
    pub fn new(s: &AlgorithmStats) -> Self {
        Self {
            algorithm: s.algorithm.name().to_owned(),
            found: s.found,
            optimum_status: (s.algorithm == Algorithm::Optimal).then(|| {
                if s.unknown > 0 {
                    "unknown"
                } else if s.found > 0 {
                    "optimal"
                } else {
                    "no-path"
                }
                .to_owned()
            }),
            mean_km: s.mean_km,
            max_km: s.max_km,
            min_km: s.min_km,
            mean_ms: s.mean_ms,
            ants_reached_pct: s.ants_reached_pct,
        }
    }
}

/// The seed of the last of `runs` runs from `seed` (`seed + runs − 1`, for display;
/// it stays at `u64::MAX` rather than wrap, and is `seed` for no run).
pub fn last_seed(seed: u64, runs: u32) -> u64 {
    seed.saturating_add(u64::from(runs).saturating_sub(1))
}

/// Run `algorithm` `runs` times with seeds `seed, seed+1, …` (wrapping past `u64::MAX`;
/// the command line refuses such seeds); `on_run` is called after each run.
pub fn monte_carlo(
    world: &Arc<World>,
    algorithm: Algorithm,
    params: &ColonyParams,
    runs: u32,
    seed: u64,
    on_run: &(dyn Fn() + Sync),
) -> Result<Vec<PlanOutcome>, PlanError> {
    params.validate()?;
    let heuristic = match algorithm {
        // No ant walks where the goal is unreachable ([`World::goal_reachable`]).
        Algorithm::Colony(v) if world.goal_reachable() => {
            Some(Arc::new(Colony::build_heuristic(world, v, params)))
        }
        Algorithm::Colony(_) | Algorithm::Optimal => None,
    };
    (0..runs)
        .into_par_iter()
        .map(|k| {
            let r = plan(
                world,
                algorithm,
                params,
                seed.wrapping_add(u64::from(k)),
                heuristic.as_ref(),
            );
            on_run();
            r
        })
        .collect()
}

/// Summarise runs in run order.
///
/// ```
/// use std::sync::Arc;
/// use iaca::{stats, Algorithm, ColonyParams, Scenario, World};
/// let world = Arc::new(World::new(&Scenario::paper()).unwrap());
/// let runs = stats::monte_carlo(&world, Algorithm::Optimal, &ColonyParams::paper_defaults(), 2, 0, &|| {}).unwrap();
/// let s = stats::summarize(Algorithm::Optimal, &runs);
/// assert_eq!(s.found, 2);
/// assert_eq!(s.min_km, s.max_km);
/// ```
pub fn summarize(algorithm: Algorithm, runs: &[PlanOutcome]) -> AlgorithmStats {
    summarize_with(algorithm, runs, Statistic::Best)
}

/// [`summarize`] with the length each run contributes chosen by `statistic`.
pub fn summarize_with(
    algorithm: Algorithm,
    runs: &[PlanOutcome],
    statistic: Statistic,
) -> AlgorithmStats {
    let runs: Vec<RunSummary> = runs.iter().map(RunSummary::of).collect();
    summarize_runs(algorithm, &runs, statistic)
}

/// Summarise run summaries in run order: the one place the statistics are computed.
pub fn summarize_runs(
    algorithm: Algorithm,
    runs: &[RunSummary],
    statistic: Statistic,
) -> AlgorithmStats {
    let lengths: Vec<f64> = runs.iter().filter_map(|r| r.length_km(statistic)).collect();
    let found = lengths.len() as u32;
    let mean_km = mean(&lengths);
    let walked: u64 = runs.iter().map(|r| r.ants_walked).sum();
    let reached: u64 = runs.iter().map(|r| r.ants_reached).sum();
    AlgorithmStats {
        algorithm,
        runs: runs.len() as u32,
        found,
        unknown: runs.iter().filter(|r| r.optimum_unknown).count() as u32,
        mean_km,
        max_km: lengths.iter().copied().reduce(f64::max),
        min_km: lengths.iter().copied().reduce(f64::min),
        mean_ms: mean(&runs.iter().map(|r| r.elapsed_s * 1e3).collect::<Vec<_>>()).unwrap_or(0.0),
        ants_reached_pct: (algorithm != Algorithm::Optimal && walked > 0)
            .then(|| reached as f64 * 100.0 / walked as f64),
    }
}

/// The mean of `values` (`None` for none), summed with Neumaier's compensated
/// summation and held to [min, max]: however many values, the mean of equal values
/// is exactly that value and no mean falls outside its values (a plain running sum
/// of 10⁶ lengths drifts by many ulps).
///
/// ```
/// assert_eq!(iaca::stats::mean(&[110.7106781186547; 1_000_000]), Some(110.7106781186547));
/// assert_eq!(iaca::stats::mean(&[]), None);
/// ```
pub fn mean(values: &[f64]) -> Option<f64> {
    let (&first, _) = values.split_first()?;
    let (mut sum, mut compensation) = (0.0f64, 0.0f64);
    let (mut min, mut max) = (first, first);
    for &v in values {
        let t = sum + v;
        compensation += if sum.abs() >= v.abs() {
            (sum - t) + v
        } else {
            (v - t) + sum
        };
        sum = t;
        min = min.min(v);
        max = max.max(v);
    }
    Some(((sum + compensation) / values.len() as f64).clamp(min, max))
}

/// `(a − b) / b` in percent: how much longer `a` is than `b`.
pub fn percent_longer(a: f64, b: f64) -> f64 {
    (a - b) / b * 100.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(km: f64) -> RunSummary {
        RunSummary {
            best_km: Some(km),
            last_km: Some(km),
            elapsed_s: 1e-3,
            optimum_unknown: false,
            ants_reached: 1,
            ants_walked: 1,
        }
    }

    /// A million runs of one length (the optimum's, say): the mean is that length,
    /// exactly, as are the min and the max (a running sum gave …894257 against
    /// a min and max of …86547).
    #[test]
    fn equal_lengths_have_exactly_that_mean() {
        let km = 110.710_678_118_654_7;
        let runs = vec![run(km); 1_000_000];
        let s = summarize_runs(Algorithm::Optimal, &runs, Statistic::Best);
        assert_eq!(
            (s.mean_km, s.min_km, s.max_km),
            (Some(km), Some(km), Some(km))
        );
        assert_eq!(s.mean_ms, 1.0);
    }

    proptest::proptest! {
        /// The mean is never outside [min, max], whatever the lengths and their number.
        #[test]
        fn the_mean_lies_between_min_and_max(
            base in 1.0f64..1000.0,
            offsets in proptest::collection::vec(0.0f64..1e-9, 1..2000),
        ) {
            let runs: Vec<RunSummary> = offsets.iter().map(|o| run(base + o)).collect();
            let s = summarize_runs(Algorithm::Optimal, &runs, Statistic::Best);
            let (mean, min, max) = (s.mean_km.unwrap(), s.min_km.unwrap(), s.max_km.unwrap());
            proptest::prop_assert!(min <= mean && mean <= max, "{min} {mean} {max}");
        }
    }

    #[test]
    fn the_compensated_mean_is_exact_where_a_running_sum_is_not() {
        // 0.1 ten times: a running sum gives 0.9999999999999999.
        assert_eq!(mean(&[0.1; 10]), Some(0.1));
        assert_eq!(mean(&[1e16, 1.0, -1e16, 3.0]), Some(1.0));
    }
}
