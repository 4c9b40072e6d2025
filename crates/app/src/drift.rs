//! *Fly* over drifting wind-shear cells (`[[wind_shear]] velocity_km_h`): the flight
//! that [`iaca::fly::fly`] plans, flies and replans (the app's algorithm, parameters
//! and seed; replanning every [`iaca::fly::DEFAULT_REPLAN_EVERY_S`] and on a threat
//! ahead, or the first plan flown as it is), computed on a thread of its own when *Fly*
//! is pressed, then played back on the flight clock. At each moment the views draw the
//! cells where they are, the track flown so far, the plan in force, the plans given up
//! at earlier replans (ghosts) and the track's intrusions into a cell (red); the status
//! line names the latest replan, its reason and the planner's time.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, TryRecvError};

use iaca::fly::{Flight, FlyOptions};
use iaca::track::Track;
use iaca::{Algorithm, NodeId, Scenario, World};
use iaca_render::{self as render, Overlays};

use super::{IacaApp, Message, MessageKind};

/// The plans given up at the latest replans that changed the route, drawn as ghosts
/// (more only clutter the map: a colony's replans often move a few legs).
pub const GHOSTS_SHOWN: usize = 3;

/// A track sample's position as the renderer takes it, km.
fn point(s: &iaca::track::TrackSample) -> [f32; 3] {
    [s.x_km as f32, s.y_km as f32, s.z_km as f32]
}

/// Whether any wind-shear cell of `s` drifts: *Fly* then flies with [`iaca::fly`].
pub fn drifts(s: &Scenario) -> bool {
    s.wind_shears.iter().any(iaca::scenario::WindShear::moves)
}

/// A flight over drifting cells, flown in full, and what the views draw of it.
#[derive(Debug)]
pub struct DriftFlight {
    /// What [`iaca::fly::fly`] gave.
    pub flight: Flight,
    /// The track flown (never empty).
    pub track: Track,
    /// The track as drawn ([`render::track_drawn_samples`]: decimated), km: the flown
    /// part's line and the chase camera's path.
    pub polyline: Vec<[f32; 3]>,
    /// The flight time of each point of `polyline`, s.
    polyline_t_s: Vec<f64>,
    /// Each intrusion's samples of the track (every one: an intrusion may be short),
    /// with their flight times.
    intrusion_lines: Vec<Vec<(f64, [f32; 3])>>,
    /// Whether it replanned in flight (`false`: the first plan flown as it is).
    pub replanning: bool,
    /// The planner's label (`iaca-plus`, `IACA`, …).
    pub planner: &'static str,
    /// The document generation it was flown in (an edit ends it).
    pub generation: u64,
    /// The scenario it was flown in (its cells move with the clock).
    scenario: Scenario,
    /// Per replan, the plan in force after it, drawn from where it was made.
    plans: Vec<Vec<[f32; 3]>>,
    /// Per replan, the rest of the plan it gave up (empty where the route stayed).
    abandoned: Vec<Vec<[f32; 3]>>,
}

/// A flight being planned on its thread, or the flight.
pub enum Drift {
    /// [`iaca::fly::fly`] runs on its thread.
    Planning {
        /// Its answer.
        rx: Receiver<Result<DriftFlight, String>>,
        /// The document generation it flies in.
        generation: u64,
    },
    /// Flown: ready to play.
    Ready(Arc<DriftFlight>),
}

impl DriftFlight {
    /// Fly `scenario` in `world` (its world at take-off) with `algorithm`, the app's
    /// `params` and `seed`, replanning in flight or not.
    pub fn fly(
        world: &World,
        scenario: &Scenario,
        algorithm: Algorithm,
        params: &iaca::ColonyParams,
        seed: u64,
        replanning: bool,
        generation: u64,
    ) -> Result<Self, String> {
        let mut opts = FlyOptions::new(scenario, algorithm, seed);
        opts.params = params.clone();
        if !replanning {
            opts.replan_every_s = None;
        }
        let flight = iaca::fly::fly(scenario, &opts).map_err(|e| e.to_string())?;
        let Some(track) = flight.track.clone() else {
            return Err(flight
                .reason
                .clone()
                .unwrap_or_else(|| "the aircraft never left the start".into()));
        };
        let drawn: Vec<iaca::track::TrackSample> = render::track_drawn_samples(&track)
            .into_iter()
            .copied()
            .collect();
        let intrusion_lines = flight
            .intrusions
            .iter()
            .map(|i| {
                track
                    .samples
                    .iter()
                    .filter(|s| s.t_s >= i.from_s && s.t_s <= i.to_s)
                    .map(|s| (s.t_s, point(s)))
                    .collect()
            })
            .collect();
        let line = |nodes: &[NodeId]| render::path_polyline(world, nodes);
        let plans = flight.replans.iter().map(|r| line(&r.plan)).collect();
        let abandoned = flight
            .replans
            .iter()
            .map(|r| {
                if r.changed_route() {
                    line(&r.abandoned)
                } else {
                    Vec::new()
                }
            })
            .collect();
        Ok(Self {
            flight,
            polyline: drawn.iter().map(point).collect(),
            polyline_t_s: drawn.iter().map(|s| s.t_s).collect(),
            intrusion_lines,
            track,
            replanning,
            planner: algorithm.short_label(),
            generation,
            scenario: scenario.clone(),
            plans,
            abandoned,
        })
    }

    /// How long the flight lasts, s.
    pub fn duration_s(&self) -> f64 {
        self.track.duration_s
    }

    /// The replans made by `t_s` (the take-off's planning first).
    pub fn replans_by(&self, t_s: f64) -> usize {
        self.flight
            .replans
            .iter()
            .take_while(|r| r.t_s <= t_s)
            .count()
    }

    /// The wind-shear cells' centres at `t_s`, km.
    pub fn centers_at(&self, t_s: f64) -> Vec<[f32; 2]> {
        self.scenario
            .wind_shears
            .iter()
            .map(|w| w.center_at_km(t_s).map(|v| v as f32))
            .collect()
    }

    /// The cells the aircraft is inside at `t_s` (0-based, in the file's order).
    pub fn inside_at(&self, t_s: f64) -> Vec<usize> {
        self.flight
            .intrusions
            .iter()
            .filter(|i| (i.from_s..=i.to_s).contains(&t_s))
            .map(|i| i.threat)
            .collect()
    }

    /// What the views draw of the flight at `t_s` over `base` (the colony's overlays):
    /// the cells where they are, the flown track up to the aircraft, the plan in force
    /// as the best path, the plans given up at the latest [`GHOSTS_SHOWN`] route
    /// changes, the intrusions so far; the colony's
    /// own tours, ants, heatmap, optimum and side-by-side paths are of the world at
    /// take-off and are left out.
    pub fn overlays_at(&self, base: &Overlays, t_s: f64, layers: crate::Layers) -> Overlays {
        let done = self.replans_by(t_s);
        let upto = self.polyline_t_s.partition_point(|&t| t <= t_s);
        let flown: Vec<[f32; 3]> = self.polyline[..upto]
            .iter()
            .copied()
            .chain(self.track.sample_at(t_s).map(|s| point(&s)))
            .collect();
        let intrusions = self
            .intrusion_lines
            .iter()
            .map(|l| {
                l.iter()
                    .take_while(|(t, _)| *t <= t_s)
                    .map(|(_, p)| *p)
                    .collect::<Vec<_>>()
            })
            .filter(|l| l.len() >= 2)
            .collect();
        Overlays {
            best: layers
                .best
                .then(|| done.checked_sub(1).map(|k| self.plans[k].clone()))
                .flatten(),
            track: layers.track.then_some(flown),
            track_warning: false,
            abandoned: if layers.ghost {
                let given_up: Vec<&Vec<[f32; 3]>> = self.abandoned[..done]
                    .iter()
                    .filter(|a| a.len() >= 2)
                    .collect();
                given_up[given_up.len().saturating_sub(GHOSTS_SHOWN)..]
                    .iter()
                    .map(|a| (*a).clone())
                    .collect()
            } else {
                Vec::new()
            },
            intrusions,
            wind_shear_centers_km: Some(self.centers_at(t_s)),
            aircraft: base.aircraft,
            best_rgb: base.best_rgb,
            ..Overlays::default()
        }
    }

    /// The status line's words on the flight at `t_s`: the latest replan (when, why,
    /// the planner's time, whether it changed the route) and any cell the aircraft is in.
    pub fn status_at(&self, t_s: f64) -> String {
        let done = self.replans_by(t_s);
        let mut parts = Vec::new();
        if !self.replanning {
            parts.push(format!("first plan only ({})", self.planner));
        } else if let Some(r) = done.checked_sub(1).map(|k| &self.flight.replans[k]) {
            let what = if done == 1 {
                format!("planned by {} in {:.1} ms", self.planner, r.ms)
            } else if let Some(kept) = &r.kept {
                format!("replan {done} at {}: {kept}", super::fly::clock(r.t_s))
            } else {
                format!(
                    "replan {done} at {} in {:.1} ms ({}{})",
                    super::fly::clock(r.t_s),
                    r.ms,
                    r.reason,
                    if r.changed_route() { ", new route" } else { "" }
                )
            };
            parts.push(what);
        }
        for k in self.inside_at(t_s) {
            parts.push(format!("INSIDE wind shear {}", k + 1));
        }
        parts.join(" · ")
    }

    /// What the flight came to, for the message at its end.
    pub fn summary(&self) -> String {
        let f = &self.flight;
        let changed = f.replans.iter().filter(|r| r.changed_route()).count();
        let mean_ms = if f.replans.is_empty() {
            0.0
        } else {
            f.replans.iter().map(|r| r.ms).sum::<f64>() / f.replans.len() as f64
        };
        let end = if f.reached_goal {
            format!(
                "Landed at the goal after {}",
                super::fly::clock(self.duration_s())
            )
        } else {
            format!(
                "The flight ended at {}: {}",
                super::fly::clock(self.duration_s()),
                f.reason.as_deref().unwrap_or("the goal was not reached")
            )
        };
        let plans = if self.replanning {
            format!(
                "{} plannings by {} ({changed} changed the route), {mean_ms:.1} ms each",
                f.replans.len(),
                self.planner
            )
        } else {
            format!("the first plan by {} flown as it was", self.planner)
        };
        let intrusions = match f.intrusions.as_slice() {
            [] => "no intrusion".to_owned(),
            all => {
                let cells: Vec<String> = all
                    .iter()
                    .map(|i| {
                        format!(
                            "wind shear {} for {:.0} s",
                            i.threat + 1,
                            (i.to_s - i.from_s).max(0.0)
                        )
                    })
                    .collect();
                format!(
                    "{} intrusion{}: {}",
                    all.len(),
                    if all.len() == 1 { "" } else { "s" },
                    cells.join(", ")
                )
            }
        };
        format!("{end} · {plans} · {intrusions}")
    }

    /// The message at the flight's end: a warning when it intruded or missed the goal.
    pub fn end_message(&self) -> Message {
        let ok = self.flight.reached_goal && self.flight.intrusions.is_empty();
        Message::new(
            if ok {
                MessageKind::Info
            } else {
                MessageKind::Warning
            },
            self.summary(),
        )
    }
}

/// Start flying the document's scenario on a thread of its own (the flight begins when
/// it is flown: [`poll`]).
pub fn start(app: &mut IacaApp) {
    let world = app.doc.world.clone();
    let scenario = app.doc.scenario.clone();
    let algorithm = Algorithm::Colony(app.state.algorithm);
    let params = app.engine_params().clone();
    let seed = app.state.seed;
    let replanning = app.state.fly_replan;
    let generation = app.doc.generation;
    let (tx, rx) = std::sync::mpsc::channel();
    let spawned = std::thread::Builder::new()
        .name("iaca fly".into())
        .spawn(move || {
            let out = DriftFlight::fly(
                &world, &scenario, algorithm, &params, seed, replanning, generation,
            );
            let _ = tx.send(out);
        });
    match spawned {
        Ok(_) => app.drift = Some(Drift::Planning { rx, generation }),
        Err(e) => {
            app.message = Some(Message::new(
                MessageKind::Error,
                format!("Could not start the flight: {e}"),
            ));
        }
    }
}

/// Whether a flight is being planned.
pub fn planning(app: &IacaApp) -> bool {
    matches!(app.drift, Some(Drift::Planning { .. }))
}

/// The flight being played, if it is of the current document.
pub fn ready(app: &IacaApp) -> Option<&Arc<DriftFlight>> {
    match &app.drift {
        Some(Drift::Ready(f)) if f.generation == app.doc.generation => Some(f),
        _ => None,
    }
}

/// Take the planned flight when it has come (waiting for it with a blocking
/// background) and start playing it; drop it when the document changed meanwhile.
pub fn poll(app: &mut IacaApp, ctx: &egui::Context) {
    let Some(Drift::Planning { rx, generation }) = &app.drift else {
        return;
    };
    let got = match app.background.wait_limit() {
        Some(limit) => rx
            .recv_timeout(limit)
            .map_err(|_| TryRecvError::Disconnected),
        None => rx.try_recv(),
    };
    let generation = *generation;
    match got {
        Err(TryRecvError::Empty) => {
            ctx.request_repaint_after(std::time::Duration::from_millis(50));
        }
        Err(TryRecvError::Disconnected) => {
            app.drift = None;
            app.message = Some(Message::new(
                MessageKind::Error,
                "The flight's planner stopped without an answer",
            ));
        }
        Ok(_) if generation != app.doc.generation => app.drift = None,
        Ok(Err(why)) => {
            app.drift = None;
            app.message = Some(Message::new(
                MessageKind::Warning,
                format!("No flight: {why}"),
            ));
        }
        Ok(Ok(flight)) => {
            app.drift = Some(Drift::Ready(Arc::new(flight)));
            super::fly::begin(app);
            ctx.request_repaint();
        }
    }
}
