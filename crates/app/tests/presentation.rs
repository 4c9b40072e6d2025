//! Presentation mode: F11 and Esc, the overlay's play and step, the auto-orbit, and what
//! the overlay says while the optimum computes.

mod common;

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable as _;
use iaca_app::PresentCommand;

use common::*;

/// F11 enters presentation mode: full screen asked for, the panels gone, the overlay shown.
#[test]
fn f11_enters_presentation_mode() {
    let mut h = harness();
    h.run_steps(2);
    assert!(h.query_by_label("Run to end").is_some());
    assert!(h.query_all_by_label("Timeline").next().is_some());
    h.key_press(egui::Key::F11);
    h.run_steps(1);
    assert_eq!(h.state().fullscreen_requested(), Some(true));
    h.run_steps(1);
    assert!(
        h.query_by_label("Run to end").is_none(),
        "left panel hidden"
    );
    assert!(
        h.query_all_by_label("Timeline").next().is_none(),
        "timeline hidden"
    );
    assert!(h.query_by_label("File").is_none(), "menu bar hidden");
    assert!(
        h.query_by_label("Iteration 0 / 50").is_some(),
        "overlay counter"
    );
    assert!(h.query_by_label("Play").is_some(), "overlay Play");
    assert!(h.query_by_label("Step").is_some(), "overlay Step");
    assert!(
        h.query_by_label("Auto-orbit").is_some(),
        "overlay Auto-orbit"
    );
    // The View menu entry does the same.
    let mut h = harness();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "View").click();
    h.run_steps(2);
    h.get_by_label("Presentation mode (F11)").click();
    h.run_steps(3);
    assert!(h.query_by_label("Run to end").is_none());
    assert!(h.query_by_label("Auto-orbit").is_some());
    assert_eq!(h.state().fullscreen_requested(), Some(true));
    // The command reaches the window (a key press spreads over several frames, so
    // the frame that handled it is checked with a pushed command).
    h.state_mut()
        .push(iaca_app::AppCommand::Present(PresentCommand::SetOn(false)));
    h.step();
    assert_eq!(fullscreen_command(&h), Some(false), "windowed again");
    h.state_mut()
        .push(iaca_app::AppCommand::Present(PresentCommand::SetOn(true)));
    h.step();
    assert_eq!(
        fullscreen_command(&h),
        Some(true),
        "full screen asked of the window"
    );
}

/// Play and Step in the presentation overlay run the colony.
#[test]
fn the_presentation_overlay_plays_and_steps() {
    let mut h = harness();
    h.run_steps(2);
    h.key_press(egui::Key::F11);
    h.run_steps(2);
    h.get_by_label("Step").click();
    h.run_steps(1);
    settle(&mut h);
    assert!(h.query_by_label("Iteration 1 / 50").is_some(), "Step");
    h.get_by_label("Play").click();
    h.run_steps(1);
    let t0 = std::time::Instant::now();
    while h.state().iterations_done() < 4 {
        assert!(t0.elapsed().as_secs() < 60, "the run does not play");
        std::thread::sleep(std::time::Duration::from_millis(20));
        settle(&mut h);
    }
    assert!(h.state().run.playing());
    assert!(h.query_by_label("Pause").is_some(), "Play became Pause");
    assert!(
        h.query_all_by_label_contains("Best ").next().is_some()
            || h.query_all_by_label_contains("No path yet")
                .next()
                .is_some(),
        "the best length or its absence is shown"
    );
    h.get_by_label("Pause").click();
    h.run_steps(1);
    settle(&mut h);
    let k = h.state().iterations_done();
    assert!(k >= 4);
    assert!(
        h.query_by_label(&format!("Iteration {k} / 50")).is_some(),
        "overlay counter at {k}"
    );
    assert!(!h.state().run.playing());
}

/// Esc (and F11 again) leaves presentation mode: windowed again and the panels back.
#[test]
fn esc_leaves_presentation_mode() {
    let mut h = harness();
    h.run_steps(2);
    h.key_press(egui::Key::F11);
    h.run_steps(2);
    assert!(h.query_by_label("Run to end").is_none());
    h.key_press(egui::Key::Escape);
    h.run_steps(1);
    assert_eq!(h.state().fullscreen_requested(), Some(false));
    h.run_steps(1);
    assert!(h.query_by_label("Run to end").is_some(), "left panel back");
    assert!(
        h.query_all_by_label("Timeline").next().is_some(),
        "timeline back"
    );
    assert!(h.query_by_label("Auto-orbit").is_none(), "overlay gone");
    h.key_press(egui::Key::F11);
    h.run_steps(2);
    assert!(h.query_by_label("Run to end").is_none());
    h.key_press(egui::Key::F11);
    h.run_steps(2);
    assert!(h.query_by_label("Run to end").is_some(), "F11 again leaves");
    assert_eq!(h.state().fullscreen_requested(), Some(false));
}

/// Auto-orbit turns the camera slowly while it is on, and stops when it is off.
#[test]
fn auto_orbit_turns_the_camera() {
    let mut h = harness();
    h.run_steps(2);
    h.key_press(egui::Key::F11);
    h.run_steps(2);
    h.get_by_label("Auto-orbit").click();
    h.run_steps(2);
    let yaw0 = h
        .state()
        .state
        .camera
        .expect("a camera once orbiting")
        .yaw_rad;
    h.run_steps(4);
    let yaw1 = h.state().state.camera.expect("camera").yaw_rad;
    let turned = (yaw1 - yaw0).rem_euclid(std::f32::consts::TAU);
    assert!(
        turned > 0.01_f32.to_radians() && turned < 30.0_f32.to_radians(),
        "turned {}°",
        turned.to_degrees()
    );
    h.get_by_label("Auto-orbit").click();
    h.run_steps(2);
    let yaw2 = h.state().state.camera.expect("camera").yaw_rad;
    h.run_steps(4);
    assert_eq!(
        h.state().state.camera.expect("camera").yaw_rad,
        yaw2,
        "stopped"
    );
}

/// Guards that the presentation overlay says "computing" while the optimum is on its
/// thread, not "unknown" (which means the budget ran out).
#[test]
fn the_presentation_overlay_tells_computing_from_unknown() {
    let mut h = harness();
    h.run_steps(2);
    h.state_mut()
        .doc
        .set_optimum(iaca_app::OptimumState::Computing);
    assert_eq!(
        iaca_app::probe::best_text(h.state()),
        "No path yet · optimum: computing…"
    );
    h.state_mut()
        .doc
        .set_optimum(iaca_app::OptimumState::Unknown);
    assert_eq!(
        iaca_app::probe::best_text(h.state()),
        "No path yet · optimum unknown"
    );
}

/// Presentation mode shows the run, not the editor: with a peak selected and the
/// pointer over the 3D view, no hover readout, no grab handle's height, no selection
/// key and no key for an overlay that is not drawn (the optimum is off by default, no
/// ghost before a second run); the windowed view keeps the selection key.
#[test]
fn presentation_hides_the_editor_and_unused_legend_keys() {
    use iaca_app::edit::Selection;
    let mut h = harness();
    h.run_steps(2);
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(iaca_app::EditCommand::Select(
            Some(Selection::Peak(0)),
        )));
    h.run_steps(2);
    assert!(h.query_by_label("Selection").is_some(), "windowed: the key");
    assert!(h.query_by_label("Optimum").is_none(), "optimum layer off");
    assert!(
        h.query_by_label("Ghost: previous best").is_none(),
        "no ghost yet"
    );
    h.key_press(egui::Key::F11);
    h.run_steps(3);
    let (rect, _) = view3d(&h);
    h.hover_at(rect.center());
    h.run_steps(2);
    let texts: Vec<String> = painted_texts(&h).into_iter().map(|(_, t)| t).collect();
    assert!(
        !texts.iter().any(|t| t.contains("flight altitude")),
        "no hover readout: {texts:?}"
    );
    assert!(
        !texts.iter().any(|t| t.ends_with(" km") && t.len() < 10),
        "no handle height label: {texts:?}"
    );
    assert!(h.query_by_label("Selection").is_none(), "no selection key");
    assert!(h.query_by_label("Start").is_some(), "the start key stays");
    assert!(h.query_by_label("Fit").is_none(), "no Fit button");
}

/// The overlay names what runs: the algorithm with its key parameters and the speed,
/// and has a replay slider over the iterations.
#[test]
fn the_presentation_overlay_names_the_run_and_replays_it() {
    let mut h = harness();
    h.run_steps(2);
    h.key_press(egui::Key::F11);
    h.run_steps(3);
    assert!(
        h.query_by_label(
            "IACA (paper) · α 2.5 · β 1.5 · ρ 0.3 · ξ 0.3 · q0 0.8 · 20 ants · 4.0 it/s"
        )
        .is_some(),
        "algorithm, parameters and speed"
    );
    assert!(
        h.query_by_role_and_label(Role::Slider, "Replay").is_some(),
        "the replay slider"
    );
    for _ in 0..3 {
        h.get_by_label("Step").click();
        h.run_steps(1);
        settle(&mut h);
    }
    assert!(h.query_by_label("Iteration 3 / 50").is_some());
    // One step back on the replay slider (keyboard): iteration 2 is shown.
    h.get_by_role_and_label(Role::Slider, "Replay").focus();
    h.run_steps(1);
    h.key_press(egui::Key::ArrowLeft);
    h.run_steps(3);
    assert_eq!(
        h.state().shown_snapshot().map(|s| s.iteration),
        Some(2),
        "the replay slider shows an earlier iteration"
    );
}

/// Play after a finished run starts a new one and says so once: the frame after the
/// click does not also say "Run finished — Play starts a new run", windowed or in
/// presentation mode (where the message shows in the overlay).
#[test]
fn play_after_a_finished_run_says_so_once() {
    for presenting in [false, true] {
        let mut h = harness();
        h.run_steps(2);
        run_to_end(&mut h);
        settle(&mut h);
        if presenting {
            h.key_press(egui::Key::F11);
            h.run_steps(3);
        } else {
            assert!(
                h.query_all_by_label_contains("Run finished — Play starts a new run")
                    .next()
                    .is_some(),
                "the hint before Play"
            );
        }
        h.get_by_label("Play").click();
        h.run_steps(2);
        let restarted = h
            .query_all_by_label_contains("The run had finished: a new run started")
            .count();
        let hint = h
            .query_all_by_label_contains("Run finished — Play starts a new run")
            .count();
        assert_eq!((restarted, hint), (1, 0), "presenting: {presenting}");
    }
}

/// Auto-orbit keeps the whole map and the start's pillar in the frame all the way
/// round: 240 steps of the longest frame (1.5° each, 360° in all) from the default
/// view, every map corner and the start inside the 3D pane at each.
#[test]
fn auto_orbit_keeps_the_map_in_the_frame_all_the_way_round() {
    let mut h = harness();
    h.run_steps(3);
    h.key_press(egui::Key::F11);
    h.run_steps(4);
    let (rect, mut cam) = view3d(&h);
    let app = h.state();
    let s = &app.doc.scenario;
    let [ex, ey] = s.space.extent_km;
    let start_head = iaca_render::marker_head_km(&app.doc.world, app.doc.world.start());
    for step in 0..240 {
        cam = iaca_app::probe::orbit_framed(app, rect, cam, 0.25);
        let mut points: Vec<[f64; 3]> = [[0.0, 0.0], [ex, 0.0], [0.0, ey], [ex, ey]]
            .iter()
            .map(|p| [p[0], p[1], app.doc.world.terrain().altitude_km(p[0], p[1])])
            .collect();
        points.push(start_head);
        for p in points {
            let q = cam
                .project_km(p, [rect.width(), rect.height()], app.state.exaggeration)
                .expect("in front of the camera");
            let at = egui::pos2(rect.left() + q[0], rect.top() + q[1]);
            assert!(
                rect.contains(at),
                "step {step} (yaw {:.0}°): {p:?} at {at:?} outside {rect:?}",
                cam.yaw_rad.to_degrees()
            );
        }
    }
}
