//! Flying a plan while the wind-shear cells drift (`[[wind_shear]] velocity_km_h`),
//! replanning in flight: the paper's closing future work ("dynamic threats").
//!
//! The flight is simulated node by node on the scenario's grid. Before take-off, and
//! then at the first node the aircraft reaches once `replan_every_s` of flight have
//! passed since the last replan, or at once when the rest of the plan would meet a
//! cell's predicted position within the horizon, the planner plans again from that
//! node, entering it with the aircraft's heading ([`World::with_start_heading`]), to the
//! goal, in the world *predicted* over the horizon: every drifting cell is replaced by
//! copies of itself at its positions every `sweep_step_s` from now to the horizon, each
//! widened by half the distance it drifts in one step, so their union covers the cell's
//! whole sweep (a conservative prediction: the cell blocks its path over the horizon
//! whenever the aircraft would get there). When no replan is possible (the node is
//! inside the predicted cells, or no path is found) the aircraft keeps its plan.
//! `replan_every_s = None` flies the first plan as it is, planned on the world at
//! take-off: the baseline. A colony starts each replan from the pheromone its previous
//! planning ended with (the grid is the same; only the cells moved), with
//! `replan_iterations` iterations; the exact search replans from scratch.
//!
//! The times at nodes are the 3D length flown over the airspeed. When the goal is
//! reached (or the flight gives up), the track of the nodes flown is built once
//! ([`crate::track::build`]) and checked against every cell *at its position at each
//! sample's time* (inside its radius and below its top): each time interval inside a
//! cell is an [`Intrusion`].

use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use crate::error::PlanError;
use crate::plan::plan;
use crate::scenario::{Scenario, WindShear};
use crate::track::{self, Track, TrackOptions};
use crate::world::{NodeId, World};
use crate::{Algorithm, ColonyParams};

/// Seconds of flight between two replans by default.
pub const DEFAULT_REPLAN_EVERY_S: f64 = 30.0;
/// How far ahead the prediction and the threat check look by default, s.
pub const DEFAULT_HORIZON_S: f64 = 600.0;
/// The time step of a drifting cell's swept copies by default, s.
pub const DEFAULT_SWEEP_STEP_S: f64 = 60.0;

/// How to fly.
#[derive(Debug, Clone)]
pub struct FlyOptions {
    /// The planner.
    pub algorithm: Algorithm,
    /// Its parameters (the colonies').
    pub params: ColonyParams,
    /// Its seed.
    pub seed: u64,
    /// Seconds of flight between replans; `None`: the first plan, flown as it is.
    pub replan_every_s: Option<f64>,
    /// How far ahead the prediction and the threat check look, s.
    pub horizon_s: f64,
    /// The time step of a drifting cell's swept copies, s.
    pub sweep_step_s: f64,
    /// A colony's iterations at each replan in flight (`None`: as many as at take-off).
    /// A colony starts each replan from the pheromone its previous planning ended with.
    pub replan_iterations: Option<u32>,
}

impl FlyOptions {
    /// Replanning every [`DEFAULT_REPLAN_EVERY_S`] with `algorithm`, the scenario's own
    /// colony parameters and `seed`.
    pub fn new(scenario: &Scenario, algorithm: Algorithm, seed: u64) -> Self {
        Self {
            algorithm,
            params: scenario.colony.clone(),
            seed,
            replan_every_s: Some(DEFAULT_REPLAN_EVERY_S),
            horizon_s: DEFAULT_HORIZON_S,
            sweep_step_s: DEFAULT_SWEEP_STEP_S,
            replan_iterations: None,
        }
    }
}

/// One planning during the flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Replan {
    /// Flight time, s (0: before take-off).
    pub t_s: f64,
    /// The planner's wall time, ms.
    pub ms: f64,
    /// The horizontal length still to fly after it, km (the kept plan's when it failed).
    pub remaining_km: f64,
    /// Why it ran.
    pub reason: String,
    /// What came of it when the plan was kept (no path, start inside a predicted cell).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kept: Option<String>,
    /// The plan in force after it, from the node it was made at to the goal (the kept
    /// plan's rest when it failed).
    #[serde(skip)]
    pub plan: Vec<NodeId>,
    /// The rest of the plan it replaced, from the same node (empty at take-off, and
    /// when the plan was kept).
    #[serde(skip)]
    pub abandoned: Vec<NodeId>,
}

impl Replan {
    /// Whether it changed the route: a new plan that differs from the rest of the old.
    pub fn changed_route(&self) -> bool {
        self.kept.is_none() && !self.abandoned.is_empty() && self.abandoned != self.plan
    }
}

/// A time interval the aircraft spent inside a cell.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Intrusion {
    /// The cell's number in the file (0-based, as `[[wind_shear]]` entries come).
    pub threat: usize,
    /// From, s.
    pub from_s: f64,
    /// To, s.
    pub to_s: f64,
    /// The deepest it got: the radius minus the least distance to the axis, km.
    pub depth_km: f64,
}

/// One row of the flight log.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LogRow {
    /// Flight time, s.
    pub t_s: f64,
    /// Position, km.
    pub x_km: f64,
    /// Position, km.
    pub y_km: f64,
    /// Altitude, km.
    pub z_km: f64,
    /// Compass heading, degrees clockwise from north.
    pub heading_deg: f64,
}

/// What the flight did.
#[derive(Debug, Clone, Serialize)]
pub struct Flight {
    /// Whether the aircraft reached the goal.
    pub reached_goal: bool,
    /// Flight time, s.
    pub duration_s: f64,
    /// The 3D length flown, km.
    pub length_km: f64,
    /// Every interval inside a cell.
    pub intrusions: Vec<Intrusion>,
    /// Every planning, the take-off's first.
    pub replans: Vec<Replan>,
    /// Why the goal was not reached.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The nodes flown.
    #[serde(skip)]
    pub nodes: Vec<NodeId>,
    /// The track flown (`None` when the aircraft never left the start).
    #[serde(skip)]
    pub track: Option<Track>,
}

impl Flight {
    /// The log: a row every `step_s` of flight from take-off, and one at landing,
    /// interpolated along the track ([`Track::sample_at`]).
    pub fn log(&self, step_s: f64) -> Vec<LogRow> {
        let Some(t) = &self.track else {
            return Vec::new();
        };
        let (Some(first), Some(last)) = (t.samples.first(), t.samples.last()) else {
            return Vec::new();
        };
        let step_s = if step_s.is_finite() && step_s > 0.0 {
            step_s
        } else {
            1.0
        };
        let row = |p: crate::track::TrackSample| LogRow {
            t_s: p.t_s,
            x_km: p.x_km,
            y_km: p.y_km,
            z_km: p.z_km,
            heading_deg: p.heading_deg,
        };
        let ticks = (1u64..)
            .map(|k| first.t_s + k as f64 * step_s)
            .take_while(|&at| at < last.t_s - 1e-9)
            .filter_map(|at| t.sample_at(at));
        let mut rows: Vec<LogRow> = std::iter::once(*first).chain(ticks).map(row).collect();
        if last.t_s > first.t_s {
            rows.push(row(*last));
        }
        rows
    }
}

/// The scenario with every cell where it is `t_s` seconds after take-off.
pub fn scenario_at(s: &Scenario, t_s: f64) -> Scenario {
    let mut out = s.clone();
    for w in &mut out.wind_shears {
        w.center_km = w.center_at_km(t_s);
        w.velocity_km_h = [0.0, 0.0];
    }
    out
}

/// The scenario as predicted from `t_s` over `horizon_s`: a still cell where it is,
/// a drifting one as copies at its positions every `step_s` (and at the horizon), each
/// widened by half the distance it drifts in one step.
pub fn predicted(s: &Scenario, t_s: f64, horizon_s: f64, step_s: f64) -> Scenario {
    let mut out = s.clone();
    let step_s = step_s.max(1.0);
    out.wind_shears = s
        .wind_shears
        .iter()
        .flat_map(|w| {
            let speed_km_s = w.velocity_km_h[0].hypot(w.velocity_km_h[1]) / 3600.0;
            let n = if w.moves() {
                (horizon_s.max(0.0) / step_s).ceil() as usize
            } else {
                0
            };
            (0..=n).map(move |k| WindShear {
                center_km: w.center_at_km(t_s + (k as f64 * step_s).min(horizon_s.max(0.0))),
                radius_km: w.radius_km
                    + if n > 0 {
                        0.5 * speed_km_s * step_s
                    } else {
                        0.0
                    },
                height_km: w.height_km,
                velocity_km_h: [0.0, 0.0],
            })
        })
        .collect();
    out
}

/// The intervals `track` (its times from take-off) spends inside the cells of `s` at
/// their positions at those times, inside the radius and below the top.
pub fn intrusions(s: &Scenario, track: &Track) -> Vec<Intrusion> {
    let mut out = Vec::new();
    for (k, w) in s.wind_shears.iter().enumerate() {
        let mut open: Option<Intrusion> = None;
        for p in &track.samples {
            let c = w.center_at_km(p.t_s);
            let d = (p.x_km - c[0]).hypot(p.y_km - c[1]);
            let inside = d < w.radius_km - crate::tolerance::LENGTH_TOL_KM && p.z_km < w.height_km;
            match (&mut open, inside) {
                (Some(i), true) => {
                    i.to_s = p.t_s;
                    i.depth_km = i.depth_km.max(w.radius_km - d);
                }
                (None, true) => {
                    open = Some(Intrusion {
                        threat: k,
                        from_s: p.t_s,
                        to_s: p.t_s,
                        depth_km: w.radius_km - d,
                    });
                }
                (Some(_), false) => out.extend(open.take()),
                (None, false) => {}
            }
        }
        out.extend(open);
    }
    out.sort_by(|a, b| a.from_s.total_cmp(&b.from_s));
    out
}

/// Whether the rest of a plan (`nodes`, the first reached at `t0_s`) meets a cell of `s`
/// at its position at the time the aircraft would be there, within `horizon_s`: the
/// first such cell and time, checked at every node and leg midpoint.
fn threat_ahead(
    world: &World,
    s: &Scenario,
    nodes: &[NodeId],
    t0_s: f64,
    horizon_s: f64,
) -> Option<(usize, f64)> {
    let v_km_s = s.aircraft.airspeed_m_s / 1000.0;
    let mut t = t0_s;
    for w in nodes.windows(2) {
        let (a, b) = (world.node_pos_km(w[0]), world.node_pos_km(w[1]));
        let leg_s = world.leg_len_3d_km(w[0], w[1]) / v_km_s;
        for (f, p) in [(0.5, [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]), (1.0, b)] {
            let at = t + f * leg_s;
            if at - t0_s > horizon_s {
                return None;
            }
            let z = if f < 1.0 {
                0.5 * (world.altitude_km(w[0]) + world.altitude_km(w[1]))
            } else {
                world.altitude_km(w[1])
            };
            for (k, c) in s.wind_shears.iter().enumerate() {
                let o = c.center_at_km(at);
                if (p[0] - o[0]).hypot(p[1] - o[1]) < c.radius_km && z < c.height_km {
                    return Some((k, at));
                }
            }
        }
        t += leg_s;
    }
    None
}

/// Plan in `scenario` from its start entered with `heading`: the path, the planner's
/// wall time and, for a colony, the pheromone it ended with (its next planning starts
/// from it), or why not. `pheromone`: the field to start a colony from; `iterations`:
/// a colony's iterations (`None`: the parameters').
fn plan_from(
    scenario: &Scenario,
    heading: u8,
    opts: &FlyOptions,
    pheromone: Option<&[f64]>,
    iterations: Option<u32>,
) -> Result<Planned, String> {
    let world = World::new(scenario).map_err(|e| e.to_string())?;
    let world = Arc::new(world.with_start_heading(heading));
    let t0 = Instant::now();
    let (nodes, field) = match opts.algorithm {
        Algorithm::Colony(variant) if world.goal_reachable() => {
            let mut params = opts.params.clone();
            if let Some(n) = iterations {
                params.iterations = n.max(1);
            }
            let mut colony = crate::colony::Colony::new(world, variant, params, opts.seed)
                .map_err(|e| e.to_string())?;
            if let Some(p) = pheromone {
                colony.set_pheromone(p);
            }
            let nodes = colony
                .run_to_end()
                .map(|b| b.nodes.clone())
                .unwrap_or_default();
            (nodes, Some(colony.pheromone()))
        }
        _ => {
            let out = plan(&world, opts.algorithm, &opts.params, opts.seed, None)
                .map_err(|e: PlanError| e.to_string())?;
            (out.nodes, None)
        }
    };
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    if nodes.is_empty() {
        Err("no path found".into())
    } else {
        Ok(Planned {
            nodes,
            ms,
            pheromone: field,
        })
    }
}

/// A planning's path, its wall time and a colony's final pheromone.
struct Planned {
    nodes: Vec<NodeId>,
    ms: f64,
    pheromone: Option<Vec<f64>>,
}

/// Fly `scenario` (see the module docs). An error only for parameters a planner
/// refuses; a flight that does not reach the goal says why in [`Flight::reason`].
pub fn fly(scenario: &Scenario, opts: &FlyOptions) -> Result<Flight, PlanError> {
    opts.params.validate()?;
    let base = World::new(&scenario_at(scenario, 0.0)).map_err(PlanError::from)?;
    let goal = base.goal();
    let v_km_s = scenario.aircraft.airspeed_m_s / 1000.0;
    let horizon_s = opts.horizon_s.max(0.0);
    let first_world = match opts.replan_every_s {
        Some(_) => predicted(scenario, 0.0, horizon_s, opts.sweep_step_s),
        None => scenario_at(scenario, 0.0),
    };
    let mut replans = Vec::new();
    let mut flown = vec![base.start()];
    let mut field: Option<Vec<f64>>;
    let take_off = plan_from(&first_world, crate::world::NO_HEADING, opts, None, None);
    // The plan in force, from the node the aircraft is at (`plan[at]`) to the goal.
    let mut at = 0;
    let mut plan: Vec<NodeId> = match take_off {
        Ok(Planned {
            nodes,
            ms,
            pheromone: f,
        }) => {
            field = f;
            replans.push(Replan {
                t_s: 0.0,
                ms,
                remaining_km: base.path_length_km(&nodes),
                reason: "take-off".into(),
                kept: None,
                plan: nodes.clone(),
                abandoned: Vec::new(),
            });
            nodes
        }
        Err(why) => {
            return Ok(Flight {
                reached_goal: false,
                duration_s: 0.0,
                length_km: 0.0,
                intrusions: Vec::new(),
                replans,
                reason: Some(format!("no plan at take-off: {why}")),
                nodes: flown,
                track: None,
            });
        }
    };
    let mut t_s = 0.0;
    let mut last_replan_s = 0.0;
    let mut reason = None;
    let most_steps = 4 * base.node_count();
    while let Some(&next) = plan.get(at + 1) {
        let here = plan[at];
        t_s += base.leg_len_3d_km(here, next) / v_km_s;
        flown.push(next);
        at += 1;
        if next == goal {
            break;
        }
        if flown.len() > most_steps {
            reason = Some("gave up: the flight went round in circles".to_owned());
            break;
        }
        let Some(every_s) = opts.replan_every_s else {
            continue;
        };
        let rest = &plan[at..];
        let why = threat_ahead(&base, scenario, rest, t_s, horizon_s)
            .map(|(k, at)| format!("wind shear {} predicted on the plan at {at:.0} s", k + 1))
            .or_else(|| (t_s - last_replan_s >= every_s).then(|| format!("every {every_s} s")));
        let Some(why) = why else { continue };
        last_replan_s = t_s;
        let heading = base
            .dir_between(here, next)
            .unwrap_or(crate::world::NO_HEADING);
        let mut s = predicted(scenario, t_s, horizon_s, opts.sweep_step_s);
        s.mission.start_km = base.node_pos_km(next);
        match plan_from(&s, heading, opts, field.as_deref(), opts.replan_iterations) {
            Ok(Planned {
                nodes,
                ms,
                pheromone: f,
            }) => {
                field = f.or(field);
                replans.push(Replan {
                    t_s,
                    ms,
                    remaining_km: base.path_length_km(&nodes),
                    reason: why,
                    kept: None,
                    plan: nodes.clone(),
                    abandoned: plan[at..].to_vec(),
                });
                (plan, at) = (nodes, 0);
            }
            Err(e) => replans.push(Replan {
                t_s,
                ms: 0.0,
                remaining_km: base.path_length_km(&plan[at..]),
                reason: why,
                kept: Some(format!("kept the plan: {e}")),
                plan: plan[at..].to_vec(),
                abandoned: Vec::new(),
            }),
        }
    }
    let reached = flown.last() == Some(&goal);
    let track = (flown.len() >= 2).then(|| track::build(&base, &flown, &TrackOptions::default()));
    let intrusions = track
        .as_ref()
        .map(|t| intrusions(scenario, t))
        .unwrap_or_default();
    let (duration_s, length_km) = track
        .as_ref()
        .and_then(|t| t.samples.last())
        .map_or((0.0, 0.0), |s| (s.t_s, s.t_s * v_km_s));
    if reason.is_none() && !reached {
        reason = Some("the plan ended before the goal".into());
    }
    Ok(Flight {
        reached_goal: reached,
        duration_s,
        length_km,
        intrusions,
        replans,
        reason,
        nodes: flown,
        track,
    })
}

/// What flights of one planner over several seeds did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlySummary {
    /// Flights.
    pub runs: usize,
    /// Flights that reached the goal with no intrusion.
    pub clear: usize,
    /// `clear / runs`.
    pub clear_rate: f64,
    /// The 95 % Wilson interval of `clear_rate`.
    pub clear_rate_ci95: [f64; 2],
    /// Mean flight time of the flights that reached the goal, s (`None`: none did).
    pub mean_duration_s: Option<f64>,
    /// Half the width of its 95 % interval (normal approximation, 1.96 standard
    /// errors; `None` below two flights).
    pub duration_ci95_half_s: Option<f64>,
    /// Replans in flight (the take-off's plans not counted), all flights.
    pub replans: usize,
    /// Mean planner time per planning (take-off's included), ms.
    pub mean_planner_ms: f64,
    /// The longest planning, ms.
    pub max_planner_ms: f64,
}

/// The summary of `flights`.
pub fn summarize(flights: &[Flight]) -> FlySummary {
    let runs = flights.len();
    let clear = flights
        .iter()
        .filter(|f| f.reached_goal && f.intrusions.is_empty())
        .count();
    let (rate, ci) = wilson_95(clear, runs);
    let durations: Vec<f64> = flights
        .iter()
        .filter(|f| f.reached_goal)
        .map(|f| f.duration_s)
        .collect();
    let n = durations.len() as f64;
    let mean = (n > 0.0).then(|| durations.iter().sum::<f64>() / n);
    let half = mean.filter(|_| n >= 2.0).map(|m| {
        let var = durations.iter().map(|d| (d - m).powi(2)).sum::<f64>() / (n - 1.0);
        1.96 * (var / n).sqrt()
    });
    let ms: Vec<f64> = flights
        .iter()
        .flat_map(|f| f.replans.iter().map(|r| r.ms))
        .collect();
    FlySummary {
        runs,
        clear,
        clear_rate: rate,
        clear_rate_ci95: ci,
        mean_duration_s: mean,
        duration_ci95_half_s: half,
        replans: flights
            .iter()
            .map(|f| f.replans.len().saturating_sub(1))
            .sum(),
        mean_planner_ms: if ms.is_empty() {
            0.0
        } else {
            ms.iter().sum::<f64>() / ms.len() as f64
        },
        max_planner_ms: ms.iter().copied().fold(0.0, f64::max),
    }
}

/// A proportion `k / n` and its 95 % Wilson score interval.
fn wilson_95(k: usize, n: usize) -> (f64, [f64; 2]) {
    if n == 0 {
        return (0.0, [0.0, 1.0]);
    }
    let (k, n, z) = (k as f64, n as f64, 1.96f64);
    let p = k / n;
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / (1.0 + z * z / n);
    (p, [(centre - half).max(0.0), (centre + half).min(1.0)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wilson_interval_matches_its_formula() {
        // 8 of 10: the textbook interval [0.490, 0.943].
        let (p, [lo, hi]) = wilson_95(8, 10);
        assert!((p - 0.8).abs() < 1e-12);
        assert!(
            (lo - 0.4902).abs() < 1e-3 && (hi - 0.9433).abs() < 1e-3,
            "{lo} {hi}"
        );
        let (_, [lo, hi]) = wilson_95(10, 10);
        assert!(hi == 1.0 && (lo - 0.7225).abs() < 1e-3, "{lo}");
        assert_eq!(wilson_95(0, 0), (0.0, [0.0, 1.0]));
    }
}
