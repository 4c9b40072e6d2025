//! One planning run by algorithm name: the entry point the CLI, the tests and
//! the Monte-Carlo statistics share.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;
use std::time::Instant;

use crate::colony::{Colony, Heuristic, Variant};
use crate::error::PlanError;
use crate::optimal;
use crate::params::ColonyParams;
use crate::world::{NodeId, World};

/// Every planner, selectable by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Algorithm {
    /// A colony variant.
    Colony(Variant),
    /// The exact A* reference.
    Optimal,
}

impl Algorithm {
    /// Every algorithm in the order of the paper's comparison.
    pub const ALL: [Self; 4] = [
        Self::Colony(Variant::FormerIaca),
        Self::Colony(Variant::Iaca),
        Self::Colony(Variant::Aca),
        Self::Optimal,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Colony(v) => v.name(),
            Self::Optimal => "optimal",
        }
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| {
                format!("unknown algorithm `{s}`; expected one of iaca, former-iaca, aca, optimal")
            })
    }
}

/// What one run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOutcome {
    /// Which planner.
    pub algorithm: Algorithm,
    /// The seed (ignored by `optimal`).
    pub seed: u64,
    /// Nodes from start to goal; empty when no path was found.
    pub nodes: Vec<NodeId>,
    /// Horizontal length, km.
    pub length_km: Option<f64>,
    /// 3D length at flight altitude, km.
    pub length_3d_km: Option<f64>,
    /// Best so far after each iteration (empty for `optimal`).
    pub best_per_iteration_km: Vec<Option<f64>>,
    /// Wall time, seconds.
    pub elapsed_s: f64,
}

impl PlanOutcome {
    /// Whether a path was found.
    pub fn found(&self) -> bool {
        !self.nodes.is_empty()
    }
}

/// Plan with `algorithm`; the same world, parameters and seed give the same path.
///
/// ```
/// use std::sync::Arc;
/// use iaca::{plan, Algorithm, ColonyParams, Scenario, World};
/// let world = Arc::new(World::new(&Scenario::paper()).unwrap());
/// let a = plan(&world, Algorithm::Optimal, &ColonyParams::paper_defaults(), 0, None).unwrap();
/// let b = plan(&world, "iaca".parse().unwrap(), &ColonyParams::paper_defaults(), 3, None).unwrap();
/// assert!(a.length_km.unwrap() <= b.length_km.unwrap());
/// ```
pub fn plan(
    world: &Arc<World>,
    algorithm: Algorithm,
    params: &ColonyParams,
    seed: u64,
    heuristic: Option<&Arc<Heuristic>>,
) -> Result<PlanOutcome, PlanError> {
    let t0 = Instant::now();
    let (nodes, best_per_iteration_km) = match algorithm {
        Algorithm::Optimal => (
            optimal::shortest_path(world)?
                .map(|o| o.nodes)
                .unwrap_or_default(),
            Vec::new(),
        ),
        Algorithm::Colony(variant) => {
            let mut colony = match heuristic {
                Some(h) => {
                    Colony::with_heuristic(world.clone(), variant, params.clone(), seed, h.clone())?
                }
                None => Colony::new(world.clone(), variant, params.clone(), seed)?,
            };
            let nodes = colony
                .run_to_end()
                .map(|b| b.nodes.clone())
                .unwrap_or_default();
            (nodes, colony.reports().iter().map(|r| r.best_km).collect())
        }
    };
    let elapsed_s = t0.elapsed().as_secs_f64();
    let found = !nodes.is_empty();
    Ok(PlanOutcome {
        algorithm,
        seed,
        length_km: found.then(|| world.path_length_km(&nodes)),
        length_3d_km: found.then(|| world.path_length_3d_km(&nodes)),
        nodes,
        best_per_iteration_km,
        elapsed_s,
    })
}
