//! *Fly* over drifting wind-shear cells: Fly plans the flight with `iaca::fly` (the
//! app's algorithm, parameters and seed), then plays it; the cells are drawn where they
//! are at the flight's moment, the plan in force as the best path, the plans given up
//! at replans as ghosts, the intrusions in red; the timeline is the flight's clock; the
//! status line names the latest replan and its planner time. A cell's drift is set by
//! dragging its velocity arrow, one undo step. The pictures are checked through wgpu.

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use iaca::Variant;
use iaca::fly::FlyOptions;
use iaca_app::edit::Selection;
use iaca_app::{
    AppCommand, EditCommand, FileCommand, IacaApp, PresentCommand, ViewCommand, ViewMode,
};

use common::*;

/// A harness on the bundled scenario `name`, loaded and settled.
fn opened(mut h: Harness<'static, IacaApp>, name: &'static str) -> Harness<'static, IacaApp> {
    h.state_mut()
        .push(AppCommand::File(FileCommand::OpenBundled(name)));
    h.run_steps(3);
    settle(&mut h);
    assert_eq!(
        h.state().doc.scenario,
        iaca::Scenario::from_toml_str(
            iaca_app::BUNDLED
                .iter()
                .find(|(n, _)| *n == name)
                .expect("bundled")
                .1,
            "x.toml"
        )
        .expect("the scenario"),
        "{name} is open"
    );
    h
}

/// The crossing cell's scenario open, iaca-plus picked, Fly pressed and the flight
/// planned (the harness waits for background work).
fn flying(replan: bool) -> Harness<'static, IacaApp> {
    let mut h = opened(harness(), "moving/crossing");
    h.state_mut().state.algorithm = Variant::IacaPlus;
    assert!(
        h.query_by_label("Replan in flight").is_some(),
        "offered over drifting cells"
    );
    if !replan {
        h.state_mut()
            .push(AppCommand::View(ViewCommand::SetFlyReplan(false)));
        h.run_steps(2);
        assert!(!h.state().state.fly_replan);
    }
    h.get_by_label("Fly").click();
    h.run_steps(3);
    assert!(
        h.state().flight().is_some_and(|f| f.over_drift),
        "flying the planned flight"
    );
    h
}

/// What the engine flies for the app's settings.
fn engine_flight(h: &Harness<'static, IacaApp>, replan: bool) -> iaca::fly::Flight {
    let app = h.state();
    let s = &app.doc.scenario;
    let mut opts = FlyOptions::new(
        s,
        iaca::Algorithm::Colony(app.state.algorithm),
        app.state.seed,
    );
    opts.params = app.engine_params().clone();
    if !replan {
        opts.replan_every_s = None;
    }
    iaca::fly::fly(s, &opts).expect("a flight")
}

/// Move the flight's clock to `t_s` and draw a frame there; the flight's time then
/// (a frame flies on by 0.25 s × the time scale).
fn seek(h: &mut Harness<'static, IacaApp>, t_s: f64) -> f64 {
    h.state_mut()
        .push(AppCommand::View(ViewCommand::SeekFlight(t_s)));
    h.run_steps(2);
    h.state().flight().expect("flying").t_s
}

/// Guards the flight's picture: it is the engine's flight for the app's settings; the
/// cells move with the clock (their centres are where the velocity puts them), the best
/// path is the plan in force, and the plans given up at replans that changed the route
/// appear as ghosts once those replans have happened.
#[test]
fn fly_plays_the_engines_flight_with_the_cells_drifting() {
    let mut h = flying(true);
    let want = engine_flight(&h, true);
    let d = h.state().drift_flight().expect("the flight").clone();
    assert_eq!(d.flight.nodes, want.nodes, "the engine's flight");
    assert_eq!(d.flight.replans.len(), want.replans.len());
    assert!(want.reached_goal && want.intrusions.is_empty(), "{want:?}");
    let moving: Vec<usize> = (0..d.flight.replans.len())
        .filter(|&k| d.flight.replans[k].changed_route())
        .collect();
    assert!(
        !moving.is_empty(),
        "iaca-plus changes its route in flight here"
    );
    let s = h.state().doc.scenario.clone();
    for t_s in [0.0, 600.0, 2400.0] {
        let t_s = seek(&mut h, t_s);
        let o = h.state().view.overlays().clone();
        let centres = o.wind_shear_centers_km.clone().expect("the cells' centres");
        for (w, c) in s.wind_shears.iter().zip(&centres) {
            let at = w.center_at_km(t_s);
            assert!(
                (f64::from(c[0]) - at[0]).abs() < 1e-3 && (f64::from(c[1]) - at[1]).abs() < 1e-3,
                "at {t_s} s a cell is drawn at {c:?}, not at {at:?}"
            );
        }
        let done = d.replans_by(t_s);
        let plan = &d.flight.replans[done - 1].plan;
        assert_eq!(
            o.best.as_ref().expect("the plan in force"),
            &iaca_render::path_polyline(&h.state().doc.world, plan),
            "at {t_s} s the best path is the plan in force"
        );
        let ghosts = moving
            .iter()
            .filter(|&&k| k < done)
            .count()
            .min(iaca_app::drift::GHOSTS_SHOWN);
        assert_eq!(o.abandoned.len(), ghosts, "ghosts at {t_s} s");
        assert!(o.intrusions.is_empty());
        assert!(o.tours.is_empty() && o.ants.is_empty() && o.pheromone.is_none());
        let a = o.aircraft.expect("the aircraft");
        let p = d.track.sample_at(t_s).expect("a sample");
        assert!((f64::from(a.position_km[0]) - p.x_km).abs() < 1e-3);
    }
    // The drifting cell moved between the two moments.
    let c = |h: &Harness<'static, IacaApp>| h.state().view.overlays().wind_shear_centers_km.clone();
    seek(&mut h, 100.0);
    let early = c(&h).expect("centres");
    seek(&mut h, 3000.0);
    let late = c(&h).expect("centres");
    let moved = early
        .iter()
        .zip(&late)
        .filter(|(a, b)| (a[1] - b[1]).abs() > 1.0)
        .count();
    assert_eq!(moved, 1, "one cell drifts: {early:?} → {late:?}");
}

/// Guards the baseline: with replanning off the first plan is flown as it is; it meets
/// the cell, and the flown track's part inside it is drawn in red once the aircraft got
/// there; the status line says INSIDE while it is, and the landing message names the
/// intrusion.
#[test]
fn without_replanning_the_intrusion_is_drawn_in_red() {
    let mut h = flying(false);
    let want = engine_flight(&h, false);
    let i = want
        .intrusions
        .first()
        .expect("the first plan meets the cell")
        .clone();
    let d = h.state().drift_flight().expect("the flight").clone();
    assert_eq!(d.flight.replans.len(), 1, "take-off only");
    seek(&mut h, i.from_s - 60.0);
    assert!(h.state().view.overlays().intrusions.is_empty(), "not yet");
    let mid = 0.5 * (i.from_s + i.to_s);
    let t = seek(&mut h, mid - 20.0);
    assert!(t > i.from_s && t < i.to_s, "{t} s is inside {i:?}");
    let o = h.state().view.overlays().clone();
    assert_eq!(o.intrusions.len(), 1, "the intrusion so far");
    let status = iaca_app::fly::status_text(h.state()).expect("flying");
    assert!(
        status.contains(&format!("INSIDE wind shear {}", i.threat + 1)),
        "{status}"
    );
    // To the end: the message names the intrusion.
    h.state_mut().push(AppCommand::View(ViewCommand::SeekFlight(
        d.duration_s() - 1.0,
    )));
    for _ in 0..20 {
        if h.state().flight().is_none() {
            break;
        }
        h.step();
    }
    assert!(h.state().flight().is_none(), "landed");
    let (kind, text) = h.state().message().expect("a message");
    assert!(
        text.contains("1 intrusion") && text.contains(&format!("wind shear {}", i.threat + 1)),
        "{text}"
    );
    assert_eq!(kind, iaca_app::MessageKind::Warning);
}

/// Guards the timeline and the status line: while flying the timeline is the flight's
/// clock (dragging it moves the aircraft), and the status line names the latest replan,
/// its reason and the planner's time.
#[test]
fn the_timeline_is_the_flight_clock_and_the_status_names_the_replan() {
    let mut h = flying(true);
    let d = h.state().drift_flight().expect("the flight").clone();
    assert!(
        h.query_all_by_label("Flight time").next().is_some(),
        "the flight timeline"
    );
    let r = d
        .flight
        .replans
        .iter()
        .find(|r| r.changed_route())
        .expect("a route change")
        .clone();
    let t = seek(&mut h, r.t_s + 1.0);
    let f = h.state().flight().expect("flying");
    assert!(t > r.t_s && t < r.t_s + 100.0, "{t}");
    let status = iaca_app::fly::status_text(h.state()).expect("flying");
    let k = d.replans_by(f.t_s);
    let latest = &d.flight.replans[k - 1];
    assert!(
        status.contains(&format!(
            "replan {k} at {}",
            iaca_app::fly::clock(latest.t_s)
        )) && status.contains(&format!("{:.1} ms", latest.ms))
            && status.contains(&latest.reason),
        "{status}"
    );
    assert!(
        h.query_by_label_contains(&format!("replan {k} at"))
            .is_some(),
        "the status line shows it"
    );
    // Esc ends the flight and the colony's overlays come back.
    h.key_press(egui::Key::Escape);
    h.run_steps(3);
    assert!(h.state().flight().is_none());
    assert!(h.state().view.overlays().wind_shear_centers_km.is_none());
}

/// Guards an edit in flight: the scenario changed, so the flight ends.
#[test]
fn an_edit_ends_the_flight() {
    let mut h = flying(true);
    let mut w = h.state().doc.scenario.wind_shears[0].clone();
    w.radius_km += 1.0;
    edit(&mut h, iaca_app::edit::Edit::SetWindShear(0, w));
    h.run_steps(2);
    assert!(h.state().flight().is_none(), "the flight ended");
}

/// Guards presentation mode: Fly there flies the planned flight with the chase camera
/// and shows the replan status.
#[test]
fn presentation_mode_flies_over_the_drifting_cells() {
    let mut h = opened(harness(), "moving/crossing");
    h.state_mut()
        .push(AppCommand::Present(PresentCommand::SetOn(true)));
    h.run_steps(3);
    h.get_by_label("Fly").click();
    h.run_steps(3);
    let f = h.state().flight().expect("flying");
    assert!(f.over_drift && f.chase);
    assert!(h.query_by_label_contains("planned by").is_some());
}

/// Guards the velocity arrow: dragging a still cell's drift handle (its north rim) out
/// sets its velocity along the drag, as far as it drifts in 15 minutes past the rim,
/// in one undo step; the arrow's tip then drags it again; Undo restores it.
#[test]
fn dragging_the_velocity_arrow_sets_the_drift_in_one_undo_step() {
    let mut h = harness();
    h.state_mut().state.view_mode = ViewMode::Top;
    h.run_steps(3);
    let w0 = h.state().doc.scenario.wind_shears[0].clone();
    assert!(!w0.moves());
    h.state_mut()
        .push(AppCommand::Edit(EditCommand::Select(Some(
            Selection::WindShear(0),
        ))));
    h.run_steps(2);
    let tf = h.state().view.top_tf.expect("the top view");
    let handle = [w0.center_km[0], w0.center_km[1] + w0.radius_km];
    // 5 km past the rim, north-east: 5 km in 900 s = 20 km/h.
    let to = [
        w0.center_km[0] + (w0.radius_km + 5.0) * std::f64::consts::FRAC_1_SQRT_2,
        w0.center_km[1] + (w0.radius_km + 5.0) * std::f64::consts::FRAC_1_SQRT_2,
    ];
    drag(&mut h, tf.screen_from_km(handle), tf.screen_from_km(to));
    let w = h.state().doc.scenario.wind_shears[0].clone();
    assert!(w.moves(), "the cell drifts");
    let speed = w.velocity_km_h[0].hypot(w.velocity_km_h[1]);
    assert!((speed - 20.0).abs() < 1.0, "{:?}", w.velocity_km_h);
    assert!(
        (w.velocity_km_h[0] - w.velocity_km_h[1]).abs() < 1.0,
        "north-east"
    );
    assert_eq!(w.center_km, w0.center_km, "the cell did not move");
    // Its tip drags it again: due east now.
    let tip = iaca_app::drift_arrow_km(&w, w.center_km).expect("an arrow")[1];
    let east = [w.center_km[0] + w.radius_km + 2.5, w.center_km[1]];
    drag(&mut h, tf.screen_from_km(tip), tf.screen_from_km(east));
    let w2 = h.state().doc.scenario.wind_shears[0].clone();
    assert!(
        (w2.velocity_km_h[0] - 10.0).abs() < 1.0,
        "{:?}",
        w2.velocity_km_h
    );
    assert!(w2.velocity_km_h[1].abs() < 1.0, "{:?}", w2.velocity_km_h);
    h.state_mut().push(AppCommand::Edit(EditCommand::Undo));
    h.run_steps(2);
    assert_eq!(
        h.state().doc.scenario.wind_shears[0],
        w,
        "one undo step per drag"
    );
    h.state_mut().push(AppCommand::Edit(EditCommand::Undo));
    h.run_steps(2);
    assert_eq!(h.state().doc.scenario.wind_shears[0], w0);
    // Saved: the key is written.
    let mut s = h.state().doc.scenario.clone();
    s.wind_shears[0] = w2;
    assert!(s.to_toml_string().contains("velocity_km_h"));
}

/// Pixels of `img` within `rect` (points, scaled by `ppp`) near `rgb`.
fn pixels_near(img: &image::RgbaImage, rect: egui::Rect, ppp: f32, rgb: [u8; 3]) -> usize {
    let mut n = 0;
    for y in (rect.top() * ppp) as u32..((rect.bottom() * ppp) as u32).min(img.height()) {
        for x in (rect.left() * ppp) as u32..((rect.right() * ppp) as u32).min(img.width()) {
            let p = img.get_pixel(x, y).0;
            if p[0].abs_diff(rgb[0]) < 20
                && p[1].abs_diff(rgb[1]) < 20
                && p[2].abs_diff(rgb[2]) < 20
            {
                n += 1;
            }
        }
    }
    n
}

/// Guards the pictures: in flight without replanning, the intrusion's red shows in the
/// 3D view once the aircraft has been inside, and not before; the drifting cell's arrow
/// is drawn. With `IACA_FLY_SHOTS=DIR` the pictures are also written there.
#[test]
fn the_intrusion_and_the_arrow_are_drawn() {
    let Some(h) = wgpu_harness() else { return };
    let mut h = opened(h, "moving/crossing");
    h.state_mut().state.algorithm = Variant::IacaPlus;
    h.state_mut().state.fly_replan = false;
    h.get_by_label("Fly").click();
    h.run_steps(3);
    let d = h.state().drift_flight().expect("the flight").clone();
    let i = d.flight.intrusions.first().expect("an intrusion").clone();
    let shots = std::env::var_os("IACA_FLY_SHOTS").map(std::path::PathBuf::from);
    let shot = |h: &mut Harness<'static, IacaApp>, name: &str| {
        let img = h.render().expect("render the app");
        if let Some(dir) = &shots {
            img.save(dir.join(format!("{name}.png"))).expect("write");
        }
        let ppp = img.width() as f32 / 1500.0;
        let r3 = h.state().view.view3d_rect().expect("3D view");
        (
            pixels_near(
                &img,
                r3,
                ppp,
                iaca_render::palette::rgb(iaca_render::palette::INTRUSION),
            ),
            pixels_near(
                &img,
                r3,
                ppp,
                iaca_render::palette::rgb(iaca_render::palette::DRIFT),
            ),
        )
    };
    seek(&mut h, i.from_s - 120.0);
    h.run_steps(2);
    let (red_before, arrow) = shot(&mut h, "drift-before");
    seek(&mut h, i.to_s + 60.0);
    h.run_steps(2);
    let (red_after, _) = shot(&mut h, "drift-after");
    assert!(arrow > 30, "the velocity arrow is drawn: {arrow} px");
    assert!(
        red_after > red_before + 40,
        "the intrusion is drawn in red: {red_before} → {red_after} px"
    );
    // Replanning: the flight goes round the cell, and no red is drawn.
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    h.state_mut().state.fly_replan = true;
    h.get_by_label("Fly").click();
    h.run_steps(3);
    let d = h.state().drift_flight().expect("the flight").clone();
    assert!(d.flight.intrusions.is_empty(), "{:?}", d.flight.intrusions);
    seek(&mut h, i.to_s + 60.0);
    h.run_steps(2);
    let (red, _) = shot(&mut h, "drift-replanned");
    assert!(red < red_before + 10, "no intrusion, no red: {red} px");
}

/// Guards the flight's recording: one frame per `time scale / fps` s of flight from
/// take-off to landing; without replanning the intrusion's red is in the last frame and
/// not in the first; the frame times stay within the frame cap.
#[test]
fn record_the_flight_writes_the_flight_from_take_off_to_landing() {
    use iaca_app::RecordCommand;
    use iaca_app::probe::{MAX_FLIGHT_FRAMES, flight_frame_times};
    let times = flight_frame_times(4000.0, 150.0, 7);
    assert_eq!(times.first(), Some(&0.0));
    assert_eq!(times.last(), Some(&4000.0));
    assert!((times[1] - 150.0 / 7.0).abs() < 1e-9);
    assert!(flight_frame_times(1e7, 10.0, 30).len() <= MAX_FLIGHT_FRAMES);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("flight.gif");
    let mut h = flying(false);
    h.state_mut()
        .push(AppCommand::View(ViewCommand::SetFlyTimeScale(600.0)));
    h.run_steps(1);
    let d = h.state().drift_flight().expect("the flight").clone();
    let mut settings = iaca_app::probe::default_gif_settings(h.state());
    settings.size_px = [400, 250];
    settings.fps = 2;
    let want = flight_frame_times(d.duration_s(), 600.0, 2).len();
    h.state_mut()
        .push(AppCommand::Record(RecordCommand::FlightTo(
            path.clone(),
            settings,
        )));
    h.run_steps(1);
    let (_, total) = h.state().recording_progress().expect("progress");
    assert_eq!(total as usize, want);
    finish_recording(&mut h);
    let Some(text) = recorded_message(&h) else {
        return;
    };
    assert!(text.starts_with("Recorded "), "{text}");
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(&path).expect("the GIF"))
        .expect("a GIF");
    // Red-dominant pixels: the GIF's palette, made per frame, moves the intrusion's red
    // a little; the scene's other reds (blocked nodes, the legend) are in every frame.
    let red = |buf: &[u8]| {
        buf.chunks_exact(4)
            .filter(|p| {
                let (r, g, b) = (i32::from(p[0]), i32::from(p[1]), i32::from(p[2]));
                r > 170 && r - g > 70 && r - b > 70
            })
            .count()
    };
    let mut reds = Vec::new();
    let mut last = Vec::new();
    while let Some(f) = decoder.read_next_frame().expect("a frame") {
        reds.push(red(&f.buffer));
        last = f.buffer.to_vec();
    }
    if let Some(dir) = std::env::var_os("IACA_FLY_SHOTS") {
        image::RgbaImage::from_raw(400, 250, last)
            .expect("a frame")
            .save(std::path::Path::new(&dir).join("flight-gif-last.png"))
            .expect("write");
    }
    assert_eq!(reds.len(), want, "one frame per step of flight");
    assert!(
        reds[reds.len() - 1] > reds[0] + 20,
        "the intrusion shows by landing: {reds:?}"
    );
}

/// Guards the 3D view's velocity arrow: a drifting cell's arrow tip, on the cylinder's
/// top, drags its drift in the level plane of that top (one undo step), and the 3D
/// view does not orbit meanwhile.
#[test]
fn the_velocity_arrow_drags_in_the_3d_view() {
    let mut h = opened(harness(), "moving/crossing");
    h.state_mut().state.view_mode = ViewMode::ThreeD;
    h.run_steps(3);
    let s = h.state().doc.scenario.clone();
    let (i, w) = s
        .wind_shears
        .iter()
        .enumerate()
        .find(|(_, w)| w.moves())
        .expect("a drifting cell");
    let [_, tip] = iaca_app::drift_arrow_km(w, w.center_km).expect("its arrow");
    let from = screen_of_3d(&h, [tip[0], tip[1], w.height_km]);
    // Drag the tip 4 km further east, on the top's plane.
    let to = screen_of_3d(&h, [tip[0] + 4.0, tip[1], w.height_km]);
    let camera = h.state().state.camera;
    drag(&mut h, from, to);
    let moved = h.state().doc.scenario.wind_shears[i].clone();
    let want = iaca_app::drift_velocity_for(w, [tip[0] + 4.0, tip[1]]);
    assert!(
        (moved.velocity_km_h[0] - want[0]).abs() < 1.5
            && (moved.velocity_km_h[1] - want[1]).abs() < 1.5,
        "{:?} vs {want:?}",
        moved.velocity_km_h
    );
    assert!(
        moved.velocity_km_h[0] > 5.0,
        "now drifting east too: {:?}",
        moved.velocity_km_h
    );
    assert_eq!(moved.center_km, w.center_km, "the cell did not move");
    assert_eq!(h.state().state.camera, camera, "no orbit");
    h.state_mut().push(AppCommand::Edit(EditCommand::Undo));
    h.run_steps(2);
    assert_eq!(&h.state().doc.scenario.wind_shears[i], w, "one undo step");
}
