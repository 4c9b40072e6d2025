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
    /// The run's best path so far after its last iteration (a reading: the paper
    /// does not say which length its Table 1 reports).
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
    /// Sample standard deviation of the lengths, km (`None` below two paths).
    pub sd_km: Option<f64>,
    /// Half-width of the 95 % Student-t interval of the mean, km (`None` below two
    /// paths): `t(0.975, n − 1) · sd / √n`.
    pub mean_ci95_km: Option<f64>,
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
    /// Sample standard deviation of the lengths, km (`null` below two paths; absent
    /// in files written before it existed).
    #[serde(default)]
    pub sd_km: Option<f64>,
    /// Half-width of the 95 % Student-t interval of the mean, km (`null` below two
    /// paths; absent in files written before it existed).
    #[serde(default)]
    pub mean_ci95_km: Option<f64>,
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
            sd_km: s.sd_km,
            mean_ci95_km: s.mean_ci95_km,
            mean_ms: s.mean_ms,
            ants_reached_pct: s.ants_reached_pct,
        }
    }
}

/// Two planners run on the same seeds, compared seed by seed: `a`'s length minus
/// `b`'s over the seeds where both found a path, as a percentage of `a`'s mean there
/// (positive: `b` is shorter), with its 95 % paired Student-t interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairedGain {
    /// The first planner's name (the reference).
    pub a: String,
    /// The second planner's name.
    pub b: String,
    /// Seeds where both found a path.
    pub n: u32,
    /// `100 · mean(L_a − L_b) / mean(L_a)` over those seeds (`null` for none).
    pub gain_pct: Option<f64>,
    /// Half-width of its 95 % interval, `100 · t(0.975, n − 1) · sd(L_a − L_b) / √n /
    /// mean(L_a)` (`null` below two seeds).
    pub gain_ci95_pct: Option<f64>,
}

/// "iaca vs former-iaca: +0.15 % ± 0.13 (n = 876)": how much shorter `b` is than `a`.
impl fmt::Display for PairedGain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} vs {}: ", self.b, self.a)?;
        match (self.gain_pct, self.gain_ci95_pct) {
            (Some(g), Some(h)) => write!(f, "{g:+.2} % ± {h:.2}")?,
            (Some(g), None) => write!(f, "{g:+.2} %")?,
            _ => f.write_str("—")?,
        }
        write!(f, " (n = {})", self.n)
    }
}

/// The paired gain of `b` over `a`, from their runs on the same seeds in the same order
/// (`a_runs[k]` and `b_runs[k]` share a seed), the lengths chosen by `statistic`.
pub fn paired_gain(
    a: Algorithm,
    a_runs: &[RunSummary],
    b: Algorithm,
    b_runs: &[RunSummary],
    statistic: Statistic,
) -> PairedGain {
    let pairs: Vec<(f64, f64)> = a_runs
        .iter()
        .zip(b_runs)
        .filter_map(|(x, y)| Some((x.length_km(statistic)?, y.length_km(statistic)?)))
        .collect();
    let la: Vec<f64> = pairs.iter().map(|p| p.0).collect();
    let diff: Vec<f64> = pairs.iter().map(|p| p.0 - p.1).collect();
    let mean_a = mean(&la);
    let gain_pct = mean_a.zip(mean(&diff)).map(|(ma, md)| 100.0 * md / ma);
    let gain_ci95_pct = mean_a
        .zip(ci95_half_width(&diff))
        .map(|(ma, h)| 100.0 * h / ma);
    PairedGain {
        a: a.name().to_owned(),
        b: b.name().to_owned(),
        n: pairs.len() as u32,
        gain_pct,
        gain_ci95_pct,
    }
}

/// Every pair of `algorithms` (each with its runs on the same seeds), the earlier one
/// as `a`, in the order given.
pub fn all_paired(runs: &[(Algorithm, &[RunSummary])], statistic: Statistic) -> Vec<PairedGain> {
    let mut out = Vec::new();
    for (i, &(a, ra)) in runs.iter().enumerate() {
        for &(b, rb) in &runs[i + 1..] {
            out.push(paired_gain(a, ra, b, rb, statistic));
        }
    }
    out
}

/// The sample standard deviation of `values` (`None` below two), by two passes
/// around the compensated mean.
pub fn sample_sd(values: &[f64]) -> Option<f64> {
    if values.len() < 2 {
        return None;
    }
    let m = mean(values)?;
    let squares: Vec<f64> = values.iter().map(|v| (v - m) * (v - m)).collect();
    let n = values.len() as f64;
    Some((mean(&squares)? * n / (n - 1.0)).sqrt())
}

/// The two-sided 97.5 % quantile of Student's t with `df` degrees of freedom.
pub fn t_975(df: u32) -> f64 {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    StudentsT::new(0.0, 1.0, f64::from(df.max(1)))
        .map(|t| t.inverse_cdf(0.975))
        .unwrap_or(f64::NAN)
}

/// Half-width of the 95 % Student-t interval of the mean of `values`: `t(0.975, n −
/// 1) · sd / √n` (`None` below two values).
pub fn ci95_half_width(values: &[f64]) -> Option<f64> {
    Some(ci95_of_sd(sample_sd(values)?, values.len()))
}

/// [`ci95_half_width`] from the sample SD `sd` of `n` ≥ 2 values.
fn ci95_of_sd(sd: f64, n: usize) -> f64 {
    t_975(n as u32 - 1) * sd / (n as f64).sqrt()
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
    let sd_km = sample_sd(&lengths);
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
        sd_km,
        mean_ci95_km: sd_km.map(|sd| ci95_of_sd(sd, lengths.len())),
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

    /// Student's t quantiles as the tables give them.
    #[test]
    fn t_quantiles_match_the_tables() {
        for (df, want) in [
            (1, 12.7062),
            (2, 4.3027),
            (10, 2.2281),
            (19, 2.0930),
            (999, 1.9623),
        ] {
            assert!(
                (t_975(df) - want).abs() < 1e-4,
                "t(0.975, {df}) = {}",
                t_975(df)
            );
        }
    }

    /// SD and interval by hand: 1, 2, 3, 4 has mean 2.5, SD √(5/3), and the interval's
    /// half-width t(0.975, 3) · SD / 2.
    #[test]
    fn sd_and_interval_by_hand() {
        let runs: Vec<RunSummary> = [1.0, 2.0, 3.0, 4.0].iter().map(|&k| run(k)).collect();
        let s = summarize_runs(Algorithm::Optimal, &runs, Statistic::Best);
        let sd = (5.0f64 / 3.0).sqrt();
        assert!((s.sd_km.unwrap() - sd).abs() < 1e-12);
        assert!((s.mean_ci95_km.unwrap() - 3.182_446_305 * sd / 2.0).abs() < 1e-8);
        let one = summarize_runs(Algorithm::Optimal, &runs[..1], Statistic::Best);
        assert_eq!(
            (one.sd_km, one.mean_ci95_km),
            (None, None),
            "one path: no spread"
        );
    }

    /// The paired gain over the seeds where both found a path, by hand: a = 10, 20,
    /// (none), 30; b = 9, 19, 5, 27: pairs (10, 9), (20, 19), (30, 27), differences 1, 1,
    /// 3, mean 5/3 over a's mean 20 → 8.33 %; SD of the differences 2/√3.
    #[test]
    fn the_paired_gain_uses_the_seeds_both_found() {
        let a: Vec<RunSummary> = [Some(10.0), Some(20.0), None, Some(30.0)]
            .iter()
            .map(|&k| RunSummary {
                best_km: k,
                ..run(1.0)
            })
            .collect();
        let b: Vec<RunSummary> = [9.0, 19.0, 5.0, 27.0].iter().map(|&k| run(k)).collect();
        let ia = Algorithm::Colony(crate::Variant::FormerIaca);
        let ib = Algorithm::Colony(crate::Variant::Iaca);
        let p = paired_gain(ia, &a, ib, &b, Statistic::Best);
        assert_eq!(p.n, 3);
        assert!((p.gain_pct.unwrap() - 100.0 * (5.0 / 3.0) / 20.0).abs() < 1e-12);
        let sd = 2.0 / 3f64.sqrt();
        let want = 100.0 * t_975(2) * sd / 3f64.sqrt() / 20.0;
        assert!((p.gain_ci95_pct.unwrap() - want).abs() < 1e-9);
        assert_eq!(
            p.to_string(),
            format!("iaca vs former-iaca: +8.33 % ± {want:.2} (n = 3)")
        );
        let all = all_paired(
            &[(ia, &a), (ib, &b), (Algorithm::Optimal, &b)],
            Statistic::Best,
        );
        let names: Vec<(&str, &str)> = all.iter().map(|p| (p.a.as_str(), p.b.as_str())).collect();
        assert_eq!(
            names,
            [
                ("former-iaca", "iaca"),
                ("former-iaca", "optimal"),
                ("iaca", "optimal")
            ]
        );
        assert_eq!(all[2].gain_pct, Some(0.0));
    }

    #[test]
    fn the_compensated_mean_is_exact_where_a_running_sum_is_not() {
        // 0.1 ten times: a running sum gives 0.9999999999999999.
        assert_eq!(mean(&[0.1; 10]), Some(0.1));
        assert_eq!(mean(&[1e16, 1.0, -1e16, 3.0]), Some(1.0));
    }
}
