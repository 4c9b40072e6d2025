//! The flyable track of the shown best path in the app: drawn in both views from the
//! engine's track (decimated), toggled by its layer, its flight time and turn radius in
//! the status line, its altitude profile in the altitude plot, and marked where it
//! cannot be flown.

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use iaca::Scenario;
use iaca::track::{Track, TrackOptions};
use iaca_app::{AppCommand, IacaApp, ViewCommand, ViewMode};

use common::*;

/// The engine's track of the best path the main pane shows.
fn shown_track(h: &Harness<'static, IacaApp>) -> Track {
    let app = h.state();
    let best = app
        .shown_snapshot()
        .and_then(|s| s.best.clone())
        .expect("a best path after Run to end");
    iaca::track::build(&app.doc.world, &best.nodes, &TrackOptions::default())
}

/// The track's samples as the views draw them: `[x, y, z]` km.
fn sample_points(t: &Track) -> Vec<[f32; 3]> {
    t.samples
        .iter()
        .map(|s| [s.x_km as f32, s.y_km as f32, s.z_km as f32])
        .collect()
}

/// A harness on the paper scenario with `airspeed_m_s`: fast enough, its minimum turn
/// radius leaves no leg room for its fillets.
fn harness_at_airspeed(airspeed_m_s: f64) -> Harness<'static, IacaApp> {
    let mut s = Scenario::paper();
    s.aircraft.airspeed_m_s = airspeed_m_s;
    Harness::builder()
        .with_size(egui::vec2(1500.0, 920.0))
        .build_eframe(move |cc| IacaApp::new(cc, s.clone(), None).with_blocking_background())
}

/// Guards the track layer: after Run to end the main pane's overlays hold the shown best
/// path's flyable track, the engine's samples decimated to at most 2000 points (first and
/// last kept, every point a sample), distinct from the grid path; in the flyable colour.
#[test]
fn the_overlays_draw_the_flyable_track_of_the_best_path() {
    let mut h = harness();
    h.run_steps(3);
    run_to_end(&mut h);
    let track = shown_track(&h);
    assert!(
        track.problems.is_empty(),
        "the paper's best path can be flown"
    );
    let app = h.state();
    let drawn = app
        .view
        .overlays()
        .track
        .clone()
        .expect("the overlays hold the track");
    assert_eq!(drawn, iaca_render::track_polyline(&track));
    let samples = sample_points(&track);
    assert!(
        samples.len() > iaca_render::TRACK_MAX_POINTS || drawn.len() == samples.len(),
        "a short track is drawn whole"
    );
    assert!(
        drawn.len() <= iaca_render::TRACK_MAX_POINTS,
        "{}",
        drawn.len()
    );
    assert!(
        drawn.len() > 100,
        "dense enough to show the arcs: {}",
        drawn.len()
    );
    assert_eq!(drawn.first(), samples.first(), "starts at the first sample");
    assert_eq!(drawn.last(), samples.last(), "ends at the last sample");
    assert!(
        drawn.iter().all(|p| samples.contains(p)),
        "every drawn point is a sample"
    );
    let best = app.view.overlays().best.clone().expect("the best path");
    assert_ne!(drawn, best, "the track is not the grid path");
    assert!(!app.view.overlays().track_warning, "drawn as flyable");
    assert_eq!(
        h.query_all_by_label("Flyable track").count(),
        2,
        "the layer's checkbox and the legend's key"
    );
}

/// The top view's lines painted last frame in `color` with `n` points.
fn top_lines(h: &Harness<'static, IacaApp>, color: egui::Color32, n: usize) -> usize {
    h.output()
        .shapes
        .iter()
        .filter(|c| {
            matches!(&c.shape, egui::Shape::Path(p)
                if p.points.len() == n
                    && p.stroke.color == egui::epaint::ColorMode::Solid(color))
        })
        .count()
}

/// Guards the layer's switch: unticking "Flyable track" removes the track from the
/// overlays (and so from both views), ticking it brings it back.
#[test]
fn the_flyable_track_layer_toggles_the_track() {
    let mut h = harness();
    h.run_steps(3);
    run_to_end(&mut h);
    assert!(h.state().state.layers.track, "on by default");
    assert!(h.state().view.overlays().track.is_some());
    let mut layers = h.state().state.layers;
    layers.track = false;
    h.state_mut()
        .push(AppCommand::View(ViewCommand::SetLayers(layers)));
    settle(&mut h);
    assert!(h.state().view.overlays().track.is_none(), "layer off");
    assert!(
        h.state().view.overlays().best.is_some(),
        "the best path stays"
    );
    layers.track = true;
    h.state_mut()
        .push(AppCommand::View(ViewCommand::SetLayers(layers)));
    settle(&mut h);
    assert!(h.state().view.overlays().track.is_some(), "layer on again");
    // The top view draws it too, as a thin line of the same points.
    h.state_mut()
        .push(AppCommand::View(ViewCommand::SetViewMode(ViewMode::Top)));
    settle(&mut h);
    let n = h.state().view.overlays().track.as_ref().map_or(0, Vec::len);
    assert_eq!(top_lines(&h, iaca_render::palette::TRACK, n), 1, "top view");
    layers.track = false;
    h.state_mut()
        .push(AppCommand::View(ViewCommand::SetLayers(layers)));
    settle(&mut h);
    assert_eq!(
        top_lines(&h, iaca_render::palette::TRACK, n),
        0,
        "top view, layer off"
    );
}

/// Guards the status line: with a best path shown it gives the track's flight time
/// (minutes and seconds) and the minimum turn radius (metres).
#[test]
fn the_status_line_gives_the_flight_time_and_turn_radius() {
    let mut h = harness();
    h.run_steps(3);
    run_to_end(&mut h);
    let track = shown_track(&h);
    let secs = track.duration_s.round() as u64;
    let time = format!("flight {} min {} s", secs / 60, secs % 60);
    let radius = format!("turn radius {:.0} m", track.min_turn_radius_km * 1000.0);
    assert_eq!(radius, "turn radius 110 m", "the paper's aircraft");
    for text in [&time, &radius] {
        assert!(
            h.query_by_label(text).is_some(),
            "the status line has {text:?}"
        );
    }
}

/// Guards the altitude plot: it has the track's profile, named "flyable track", its
/// altitude against the distance along the track at evenly decimated samples (at most
/// `PLOT_PROFILE_POINTS`, the first and the last kept), each one of the track's.
#[test]
fn the_altitude_plot_has_the_track_profile() {
    let mut h = harness();
    h.run_steps(3);
    run_to_end(&mut h);
    let track = shown_track(&h);
    let app = h.state();
    let series = iaca_app::probe::track_profile_series(app);
    assert_eq!(series.len(), 1, "one colony, one track");
    let (name, color, points) = &series[0];
    assert_eq!(name, "flyable track");
    assert_eq!(*color, iaca_render::palette::TRACK);
    assert!(
        (100..=iaca_app::probe::PLOT_PROFILE_POINTS).contains(&points.len()),
        "{} points: few enough to tessellate every frame, enough to show the profile",
        points.len()
    );
    for p in points {
        assert!(
            track.samples.iter().any(|s| [s.s_km, s.z_km] == *p),
            "{p:?} is a sample of the track"
        );
    }
    let first = &track.samples[0];
    let last = track.samples.last().expect("samples");
    assert_eq!(points[0], [first.s_km, first.z_km]);
    assert_eq!(*points.last().expect("points"), [last.s_km, last.z_km]);
    assert!(
        points.windows(2).all(|w| w[1][0] > w[0][0]),
        "along the track"
    );
    assert!(
        h.query_by_label("flyable track").is_some(),
        "the plot's legend names it"
    );
}

/// Guards the warning: where the aircraft is too fast for the grid's legs (its minimum
/// turn radius leaves no room for the fillets), the track is drawn in the warning
/// colour, and the status line and the legend say it cannot be flown and why.
#[test]
fn a_track_that_cannot_be_flown_is_marked() {
    let mut h = harness_at_airspeed(150.0);
    h.run_steps(3);
    run_to_end(&mut h);
    let track = shown_track(&h);
    assert!(!track.problems.is_empty(), "the fillets overlap at 150 m/s");
    let app = h.state();
    assert!(app.view.overlays().track.is_some(), "still drawn");
    assert!(app.view.overlays().track_warning, "in the warning colour");
    let why = format!("track not flyable: {}", track.problems[0]);
    assert!(
        h.query_by_label(&why).is_some(),
        "the status line says why: {why:?}"
    );
    assert!(
        h.query_by_label("Track not flyable").is_some(),
        "the legend"
    );
    assert!(h.query_by_label("Flyable track").is_some(), "the checkbox");
    let series = iaca_app::probe::track_profile_series(app);
    assert_eq!(series[0].1, iaca_render::palette::TRACK_WARNING);
}

/// Guards the rival's pane: side by side, each pane's overlays hold the flyable track of
/// its own colony's best path.
#[test]
fn side_by_side_each_pane_draws_its_colonys_track() {
    let mut h = harness();
    h.run_steps(3);
    side_by_side_on(&mut h);
    run_both_to_end(&mut h);
    let app = h.state();
    for pane in [iaca_app::Pane::Main, iaca_app::Pane::Rival] {
        let best = app
            .pane_snapshot(pane)
            .and_then(|s| s.best.clone())
            .expect("both colonies have a best path");
        let track = iaca::track::build(&app.doc.world, &best.nodes, &TrackOptions::default());
        let (overlays, _) = app.view.pane_overlays(pane);
        assert_eq!(
            overlays.track.as_ref(),
            Some(&iaca_render::track_polyline(&track)),
            "{pane:?}"
        );
    }
    let names: Vec<String> = iaca_app::probe::track_profile_series(app)
        .into_iter()
        .map(|(n, _, _)| n)
        .collect();
    assert_eq!(names, ["IACA flyable track", "ACA flyable track"]);
}
