//! One planning run by algorithm name: the entry point the CLI, the tests and
//! the Monte-Carlo statistics share.

use std::sync::Arc;
use std::time::Instant;

pub use crate::algorithm::Algorithm;
use crate::colony::{Colony, Heuristic};
use crate::error::PlanError;
use crate::optimal;
use crate::params::ColonyParams;
use crate::world::{NodeId, World};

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
    /// The shortest tour of the final iteration, km (`None` when no ant of that
    /// iteration reached the goal; the path's length for `optimal`).
    pub last_iteration_km: Option<f64>,
    /// Ants that reached the goal, over every iteration (0 for `optimal`).
    pub ants_reached: u64,
    /// Ants that walked, over every iteration (0 for `optimal`).
    pub ants_walked: u64,
    /// Wall time, seconds.
    pub elapsed_s: f64,
    /// `optimal` only: its budget ran out ([`optimal::Answer::Unknown`]), so no path
    /// is given although one may exist. Always `false` for a colony.
    pub optimum_unknown: bool,
    /// No planner can find a path, and that is proved: by [`World::goal_reachable`]
    /// before anything ran (a colony's ants then do not walk: the outcome is the one
    /// its run would give, every ant of every iteration dead), or by the exact search.
    pub no_path_proved: bool,
}

impl PlanOutcome {
    /// Whether a path was found.
    pub fn found(&self) -> bool {
        !self.nodes.is_empty()
    }
    /// `Some(true)` a path, `Some(false)` none, `None` the optimum is unknown.
    pub fn found_state(&self) -> Option<bool> {
        (!self.optimum_unknown).then(|| self.found())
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
    plan_with(
        world,
        algorithm,
        params,
        seed,
        heuristic,
        &optimal::Budget::default(),
    )
}

/// [`plan`] with the exact search's [`Budget`](optimal::Budget) given (used by `optimal` only).
pub fn plan_with(
    world: &Arc<World>,
    algorithm: Algorithm,
    params: &ColonyParams,
    seed: u64,
    heuristic: Option<&Arc<Heuristic>>,
    budget: &optimal::Budget,
) -> Result<PlanOutcome, PlanError> {
    let t0 = Instant::now();
    let mut optimum_unknown = false;
    let mut last_iteration_km = None;
    let (mut ants_reached, mut ants_walked) = (0, 0);
    let mut no_path_proved = false;
    let (nodes, best_per_iteration_km) = match algorithm {
        Algorithm::Optimal => {
            let answer = optimal::shortest_path_with(world, budget);
            optimum_unknown = answer.found().is_none();
            match answer {
                optimal::Answer::Found(o) => (o.nodes, Vec::new()),
                optimal::Answer::NoPath => {
                    no_path_proved = true;
                    (Vec::new(), Vec::new())
                }
                optimal::Answer::Unknown { .. } => (Vec::new(), Vec::new()),
            }
        }
        Algorithm::Colony(_) if !world.goal_reachable() => {
            // What the run would give, without walking a single ant.
            params.validate()?;
            no_path_proved = true;
            ants_walked = u64::from(params.iterations) * u64::from(params.ants);
            (Vec::new(), vec![None; params.iterations as usize])
        }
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
            let reports = colony.reports();
            last_iteration_km = reports.last().and_then(|r| r.iteration_best_km);
            for r in reports {
                ants_reached += u64::from(r.succeeded);
                ants_walked += u64::from(r.succeeded) + u64::from(r.dead_ants);
            }
            (nodes, reports.iter().map(|r| r.best_km).collect())
        }
    };
    let elapsed_s = t0.elapsed().as_secs_f64();
    let found = !nodes.is_empty();
    let length_km = found.then(|| world.path_length_km(&nodes));
    if algorithm == Algorithm::Optimal {
        last_iteration_km = length_km;
    }
    Ok(PlanOutcome {
        algorithm,
        seed,
        length_km,
        length_3d_km: found.then(|| world.path_length_3d_km(&nodes)),
        nodes,
        best_per_iteration_km,
        last_iteration_km,
        ants_reached,
        ants_walked,
        elapsed_s,
        optimum_unknown,
        no_path_proved,
    })
}

/// One plan as `iaca plan --json` writes it and `iaca check --plan` reads it.
///
/// Reading is lenient about what it does not check: only `nodes` is required, and
/// unknown keys are ignored, so a plan from another tool can be validated too.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlanRecord {
    /// The scenario's name.
    #[serde(default)]
    pub scenario: String,
    /// The planner's name.
    #[serde(default)]
    pub algorithm: String,
    /// The RNG seed.
    #[serde(default)]
    pub seed: u64,
    /// `true` a path, `false` none, `null` the exact optimum is unknown.
    #[serde(default)]
    pub found: Option<bool>,
    /// `optimal` only: `"optimal"`, `"no-path"` or `"unknown"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimum_status: Option<String>,
    /// Horizontal length, km.
    #[serde(default)]
    pub length_km: Option<f64>,
    /// 3D length at flight altitude, km.
    #[serde(default)]
    pub length_3d_km: Option<f64>,
    /// Grid nodes `[i, j]` from start to goal.
    #[serde(deserialize_with = "exact_list::<_, i64, 2>")]
    pub nodes: Vec<[i64; 2]>,
    /// `[x, y, z]` of every node at flight altitude, km.
    #[serde(default, deserialize_with = "exact_list::<_, f64, 3>")]
    pub waypoints_km: Vec<[f64; 3]>,
    /// Best length so far after each iteration (colonies).
    #[serde(default)]
    pub best_length_per_iteration_km: Vec<Option<f64>>,
    /// Wall time of the run, ms.
    #[serde(default)]
    pub elapsed_ms: f64,
    /// The flyable track of the path ([`crate::track`]), when there is a path.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track: Option<TrackRecord>,
}

/// A flyable track's summary in a plan's JSON.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrackRecord {
    /// Whether an aircraft can fly it.
    pub flyable: bool,
    /// Why not, when it cannot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Its 3D length, km.
    pub length_km: f64,
    /// Its horizontal length, km.
    pub horizontal_km: f64,
    /// The flight time at the airspeed, s.
    pub duration_s: f64,
    /// The minimum turn radius it was built for, km.
    pub min_turn_radius_km: f64,
    /// How far the aircraft climbs over the start before setting out, km.
    pub start_climb_km: f64,
    /// How far it comes down over the goal after arriving, km.
    pub goal_descent_km: f64,
}

impl TrackRecord {
    /// The summary of a checked track.
    pub fn of(flown: &crate::track::Flown) -> Self {
        let track = &flown.track;
        let reason = flown.verdict.clone().err();
        Self {
            flyable: reason.is_none(),
            reason,
            length_km: track.length_km,
            horizontal_km: track.horizontal_km,
            duration_s: track.duration_s,
            min_turn_radius_km: track.min_turn_radius_km,
            start_climb_km: track.start_climb_km,
            goal_descent_km: track.goal_descent_km,
        }
    }
}

/// A list of arrays of exactly `N` elements each: one of another length is named as
/// such (`must have exactly 2 elements [i, j], found 3`) instead of serde's "trailing
/// characters".
fn exact_list<'de, D, T, const N: usize>(d: D) -> Result<Vec<[T; N]>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::Deserialize<'de>,
{
    struct Item<T, const N: usize>([T; N]);
    impl<'de, T: serde::Deserialize<'de>, const N: usize> serde::Deserialize<'de> for Item<T, N> {
        fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            let shape = if N == 2 { "[i, j]" } else { "[x, y, z]" };
            crate::scenario::exact(d, shape).map(Item)
        }
    }
    let items = <Vec<Item<T, N>> as serde::Deserialize>::deserialize(d)?;
    Ok(items.into_iter().map(|i| i.0).collect())
}

impl PlanRecord {
    /// The record of a run on `world`.
    pub fn new(world: &World, outcome: &PlanOutcome) -> Self {
        Self::with_track(
            world,
            outcome,
            crate::track::Flown::of(world, &outcome.nodes).as_ref(),
        )
    }

    /// [`PlanRecord::new`] with the path's track already built and checked.
    pub fn with_track(
        world: &World,
        outcome: &PlanOutcome,
        flown: Option<&crate::track::Flown>,
    ) -> Self {
        Self {
            scenario: world.scenario().name.clone(),
            algorithm: outcome.algorithm.name().to_owned(),
            seed: outcome.seed,
            found: outcome.found_state(),
            optimum_status: (outcome.algorithm == Algorithm::Optimal).then(|| {
                match outcome.found_state() {
                    Some(true) => "optimal",
                    Some(false) => "no-path",
                    None => "unknown",
                }
                .to_owned()
            }),
            length_km: outcome.length_km,
            length_3d_km: outcome.length_3d_km,
            nodes: outcome
                .nodes
                .iter()
                .map(|&n| {
                    let (i, j) = world.node_ij(n);
                    [i64::from(i), i64::from(j)]
                })
                .collect(),
            waypoints_km: world.waypoints_km(&outcome.nodes),
            best_length_per_iteration_km: outcome.best_per_iteration_km.clone(),
            elapsed_ms: outcome.elapsed_s * 1e3,
            track: flown.map(TrackRecord::of),
        }
    }
}
