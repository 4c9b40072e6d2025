//! The paper's Monte-Carlo experiment: `runs` independent runs per algorithm,
//! run k seeded with `seed + k`, in parallel with rayon, gathered in run order
//! so that the statistics are identical for any number of threads.

use std::sync::Arc;

use rayon::prelude::*;

use crate::colony::Colony;
use crate::error::PlanError;
use crate::params::ColonyParams;
use crate::plan::{Algorithm, PlanOutcome, plan};
use crate::world::World;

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
}

/// Run `algorithm` `runs` times with seeds `seed, seed+1, …`; `on_run` is called after each run.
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
        Algorithm::Colony(v) => Some(Arc::new(Colony::build_heuristic(world, v, params))),
        Algorithm::Optimal => None,
    };
    (0..runs)
        .into_par_iter()
        .map(|k| {
            let r = plan(
                world,
                algorithm,
                params,
                seed + u64::from(k),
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
    let lengths: Vec<f64> = runs.iter().filter_map(|r| r.length_km).collect();
    let found = lengths.len() as u32;
    let mean_km = (found > 0).then(|| lengths.iter().sum::<f64>() / f64::from(found));
    AlgorithmStats {
        algorithm,
        runs: runs.len() as u32,
        found,
        unknown: runs.iter().filter(|r| r.optimum_unknown).count() as u32,
        mean_km,
        max_km: lengths.iter().copied().reduce(f64::max),
        min_km: lengths.iter().copied().reduce(f64::min),
        mean_ms: if runs.is_empty() {
            0.0
        } else {
            runs.iter().map(|r| r.elapsed_s).sum::<f64>() * 1e3 / runs.len() as f64
        },
    }
}

/// `(a − b) / b` in percent: how much longer `a` is than `b`.
pub fn percent_longer(a: f64, b: f64) -> f64 {
    (a - b) / b * 100.0
}
