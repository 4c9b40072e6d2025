//! *Fly*: the flyable track of the shown best path played back in time. An aircraft
//! glyph moves along the track at the airspeed, time-scaled (×10 to ×600), in the 3D
//! view and the top view; the status line shows the flight clock; the chase camera
//! (optional, on in presentation mode) follows behind the aircraft until the user
//! moves the view. The flight ends at the goal, on *Fly* again, or on Esc.

use iaca::track::Track;
use iaca_render::AircraftMarker;

use super::{IacaApp, Message, MessageKind, Pane, camera_presets};

/// The time scale a flight starts with: the paper's flight of about 74 min plays in
/// about 30 s.
pub const DEFAULT_TIME_SCALE: f32 = 150.0;

/// The time scales the slider offers.
pub const TIME_SCALE_RANGE: std::ops::RangeInclusive<f32> = 10.0..=600.0;

/// The longest step of flight time one frame may take, s of wall-clock time (a frame
/// after a long idle does not jump).
const MAX_FRAME_DT_S: f32 = 0.25;

/// A flight under way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    /// Flight time from the start, s.
    pub t_s: f64,
    /// The chase camera follows the aircraft.
    pub chase: bool,
    /// It flies the flight planned over drifting cells ([`crate::drift`]), not the
    /// shown best path's track.
    pub over_drift: bool,
}

/// Where the aircraft is at a moment of its flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlyState {
    /// Position, km (x east, y north, z the flight altitude).
    pub position_km: [f64; 3],
    /// Horizontal distance flown from the start, km.
    pub s_km: f64,
    /// Direction of travel, counter-clockwise from east (+x), rad.
    pub heading_rad: f64,
}

impl FlyState {
    /// The renderer's glyph of this state.
    pub fn marker(&self) -> AircraftMarker {
        AircraftMarker {
            position_km: self.position_km.map(|v| v as f32),
            heading_rad: self.heading_rad as f32,
        }
    }
}

/// The aircraft on `track` at flight time `t_s` ([`Track::sample_at`]: clamped to the
/// flight, interpolated, the heading turning the short way). `None`: no samples.
pub fn state_at(track: &Track, t_s: f64) -> Option<FlyState> {
    let p = track.sample_at(t_s)?;
    Some(FlyState {
        position_km: [p.x_km, p.y_km, p.z_km],
        s_km: p.s_km,
        // Compass degrees clockwise from north → counter-clockwise from east, in
        // (-180°, 180°].
        heading_rad: {
            let ccw_deg = (90.0 - p.heading_deg).rem_euclid(360.0);
            if ccw_deg > 180.0 {
                ccw_deg - 360.0
            } else {
                ccw_deg
            }
            .to_radians()
        },
    })
}

/// `t_s` as minutes and seconds, "74:24".
pub fn clock(t_s: f64) -> String {
    let whole = t_s.max(0.0).floor() as u64;
    format!("{}:{:02}", whole / 60, whole % 60)
}

/// "Flying 12:34 / 74:24 (×150)": the flight clock at `t_s` of `duration_s`.
pub fn clock_text(t_s: f64, duration_s: f64, time_scale: f32) -> String {
    format!(
        "Flying {} / {} (×{time_scale:.0})",
        clock(t_s),
        clock(duration_s),
    )
}

/// The track a flight flies: the drifting-cell flight's, or the shown best path's.
pub fn flown_track(app: &IacaApp, over_drift: bool) -> Option<&Track> {
    if over_drift {
        app.drift_flight().map(|d| &d.track)
    } else {
        app.view.track(Pane::Main).map(|t| &t.track)
    }
}

/// The status line's flight clock, while a flight is under way (over drifting cells,
/// with the latest replan and any cell the aircraft is in).
pub fn status_text(app: &IacaApp) -> Option<String> {
    if app.planning_flight() {
        return Some("Planning the flight over the drifting cells…".into());
    }
    let flight = app.fly?;
    let track = flown_track(app, flight.over_drift)?;
    let clock = clock_text(flight.t_s, track.duration_s, app.state.fly_time_scale);
    match app.drift_flight().filter(|_| flight.over_drift) {
        Some(d) => Some(format!("{clock} · {}", d.status_at(flight.t_s))),
        None => Some(clock),
    }
}

/// Whether there is something to fly: with drifting cells, always (the flight plans
/// itself) unless it is being planned; else the shown best path's track.
pub fn can_fly(app: &IacaApp) -> bool {
    if crate::drift::drifts(&app.doc.scenario) {
        return !app.planning_flight();
    }
    app.view
        .track(Pane::Main)
        .is_some_and(|t| !t.track.samples.is_empty())
}

/// Start a flight (`false`: there is nothing to fly). With drifting cells the flight is
/// planned first, on its own thread ([`crate::drift::start`]), and begins when it is
/// flown; else it flies the shown best path's track from its start.
pub fn start(app: &mut IacaApp) -> bool {
    if !can_fly(app) {
        return false;
    }
    app.fly = None;
    if crate::drift::drifts(&app.doc.scenario) {
        crate::drift::start(app);
        return true;
    }
    app.drift = None;
    play(app, false);
    true
}

/// The drifting-cell flight has been flown: play it from take-off.
pub fn begin(app: &mut IacaApp) {
    play(app, true);
}

/// Play a flight from its start, the chase camera as set (always on in presentation
/// mode).
fn play(app: &mut IacaApp, over_drift: bool) {
    let chase = app.state.fly_chase || app.present.on;
    app.fly = Some(Flight {
        t_s: 0.0,
        chase,
        over_drift,
    });
    if chase {
        app.follow = None;
        app.present.auto_orbit = false;
        chase_camera(app);
    }
}

/// Set the flight's clock (the timeline dragged), within the flight.
pub fn seek(app: &mut IacaApp, t_s: f64) {
    if let Some(f) = app.fly
        && let Some(track) = flown_track(app, f.over_drift)
    {
        let t_s = t_s.clamp(0.0, track.duration_s);
        app.fly = Some(Flight { t_s, ..f });
        chase_camera(app);
    }
}

/// The chase camera behind the aircraft, when a chased flight is under way.
fn chase_camera(app: &mut IacaApp) {
    let Some(flight) = app.fly.filter(|f| f.chase) else {
        return;
    };
    let Some(track) = flown_track(app, flight.over_drift) else {
        return;
    };
    let Some(at) = state_at(track, flight.t_s) else {
        return;
    };
    // The decimated polyline the views draw (a few hundred points), not every sample.
    let polyline = if flight.over_drift {
        app.drift_flight().map(|d| d.polyline.as_slice())
    } else {
        app.view.track(Pane::Main).map(|t| t.polyline.as_slice())
    };
    let points: Vec<[f64; 3]> = polyline
        .unwrap_or_default()
        .iter()
        .map(|p| p.map(f64::from))
        .collect();
    if let Some(cam) =
        camera_presets::follow_camera(&app.doc.world, &points, at.s_km, app.state.exaggeration)
    {
        app.state.camera = Some(cam);
    }
}

/// Move the flight by this frame's share of time (the app calls it before drawing, as
/// the auto-orbit), the chase camera with it. At the goal the flight ends; a track that
/// went away (an edit) ends it too. Frames are asked for only while a flight is under
/// way.
pub fn advance(app: &mut IacaApp, ctx: &egui::Context) {
    let Some(flight) = app.fly else {
        return;
    };
    let Some(duration_s) = flown_track(app, flight.over_drift).map(|t| t.duration_s) else {
        app.fly = None;
        return;
    };
    let dt_s = f64::from(ctx.input(|i| i.stable_dt).clamp(0.0, MAX_FRAME_DT_S));
    let t_s = flight.t_s + dt_s * f64::from(app.state.fly_time_scale);
    if t_s >= duration_s {
        app.fly = None;
        app.message = Some(match app.drift_flight().filter(|_| flight.over_drift) {
            Some(d) => d.end_message(),
            None => Message::new(
                MessageKind::Info,
                format!("Landed at the goal after {} of flight", clock(duration_s)),
            ),
        });
    } else {
        app.fly = Some(Flight { t_s, ..flight });
        chase_camera(app);
        ctx.request_repaint();
    }
}

/// Put the flight into the main pane's overlays (after they were refreshed for this
/// frame): the aircraft's glyph, and over drifting cells the flight's whole picture at
/// its moment ([`crate::drift::DriftFlight::overlays_at`]); or take them away when no
/// flight is under way.
pub fn show(app: &mut IacaApp, ctx: &egui::Context) {
    let flight = app.fly;
    let marker = flight.and_then(|f| {
        let track = flown_track(app, f.over_drift)?;
        state_at(track, f.t_s).map(|s| s.marker())
    });
    app.view.set_aircraft(marker);
    let drifting = flight
        .filter(|f| f.over_drift)
        .and_then(|f| app.drift_flight().map(|d| (d.clone(), f.t_s)));
    let overlays = drifting.map(|(d, t_s)| {
        let (base, _) = app.view.pane_overlays(Pane::Main);
        d.overlays_at(base, t_s, app.state.layers)
    });
    if overlays.is_none() && app.view.flight_shown() {
        // The colony's overlays come back on the next frame.
        ctx.request_repaint();
    }
    app.view.set_flight(overlays);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_track() -> Track {
        let world = iaca::World::new(&iaca::Scenario::paper()).expect("the paper's world");
        let nodes = match iaca::optimal::shortest_path(&world) {
            iaca::optimal::Answer::Found(p) => p.nodes,
            other => panic!("no optimum: {other:?}"),
        };
        iaca::track::build(&world, &nodes, &iaca::track::TrackOptions::default())
    }

    #[test]
    fn the_flight_starts_at_the_start_and_ends_at_the_goal() {
        let track = paper_track();
        let first = track.samples.first().expect("samples");
        let last = track.samples.last().expect("samples");
        let at0 = state_at(&track, 0.0).expect("a state");
        assert_eq!(at0.position_km, [first.x_km, first.y_km, first.z_km]);
        assert_eq!(at0.s_km, 0.0);
        let end = state_at(&track, track.duration_s).expect("a state");
        for (got, want) in end
            .position_km
            .iter()
            .zip([last.x_km, last.y_km, last.z_km])
        {
            assert!((got - want).abs() < 1e-9, "{got} vs {want}");
        }
        assert!((end.s_km - track.horizontal_km).abs() < 1e-6);
        // Before the start and after the goal: clamped.
        assert_eq!(state_at(&track, -5.0), Some(at0));
        assert_eq!(state_at(&track, track.duration_s + 100.0), Some(end));
    }

    #[test]
    fn the_aircraft_moves_forward_and_turns_smoothly() {
        let track = paper_track();
        // Steps of about 0.1 s of flight.
        let n = 50_000;
        let mut last: Option<FlyState> = None;
        for k in 0..=n {
            let t_s = track.duration_s * f64::from(k) / f64::from(n);
            let s = state_at(&track, t_s).expect("a state");
            if let Some(prev) = last {
                assert!(s.s_km >= prev.s_km - 1e-12, "backwards at {t_s} s");
                let turn = (s.heading_rad - prev.heading_rad + std::f64::consts::PI)
                    .rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                // A 30° bank at 25 m/s turns 13°/s: about 1.3° a step.
                assert!(
                    turn.abs() < 3f64.to_radians(),
                    "a jump of {turn} rad at {t_s} s"
                );
                let d = (s.position_km[0] - prev.position_km[0])
                    .hypot(s.position_km[1] - prev.position_km[1]);
                assert!(d < 0.1, "a jump of {d} km at {t_s} s");
            }
            last = Some(s);
        }
    }

    #[test]
    fn headings_are_counter_clockwise_from_east_and_turn_the_short_way() {
        let mut track = paper_track();
        track.samples.truncate(2);
        track.samples[0].t_s = 0.0;
        track.samples[1].t_s = 10.0;
        // Compass 350° → 10°: through north, not through south.
        track.samples[0].heading_deg = 350.0;
        track.samples[1].heading_deg = 10.0;
        let mid = state_at(&track, 5.0).expect("a state");
        assert!((mid.heading_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        // Compass 90° (east) is 0 rad.
        track.samples[0].heading_deg = 90.0;
        let start = state_at(&track, 0.0).expect("a state");
        assert!(start.heading_rad.abs() < 1e-12);
        // Compass 270° (west) is π, south-west (225°) is -3π/4: within (-π, π].
        track.samples[0].heading_deg = 270.0;
        let west = state_at(&track, 0.0).expect("a state");
        assert!((west.heading_rad - std::f64::consts::PI).abs() < 1e-12);
        track.samples[0].heading_deg = 225.0;
        let sw = state_at(&track, 0.0).expect("a state");
        assert!((sw.heading_rad + 0.75 * std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn the_clock_reads_minutes_and_seconds() {
        assert_eq!(clock(0.0), "0:00");
        assert_eq!(clock(754.9), "12:34");
        assert_eq!(clock(4464.0), "74:24");
        assert_eq!(
            clock_text(754.0, 4464.0, 150.0),
            "Flying 12:34 / 74:24 (×150)"
        );
    }
}
