//! Framing: Reset view, Top down and Fit show the whole map in its pane, clear of the
//! legend; the default camera follows the pane.

mod common;

use egui_kittest::kittest::Queryable as _;
use iaca_app::IacaApp;

use common::*;

/// Guards that Reset, Top-down (after Reset) and Fit frame the whole map in the
/// 3D pane's own aspect, the start included.
#[test]
fn reset_top_down_and_fit_frame_the_whole_map() {
    let mut h = harness();
    h.run_steps(3);
    h.get_by_label("Reset view").click();
    h.run_steps(2);
    assert_map_framed(&h, "Reset view");
    h.get_by_label("Top-down").click();
    h.run_steps(2);
    assert!(h.state().state.camera.is_some(), "Top-down set a camera");
    assert_map_framed(&h, "Top-down after Reset view");
    // Zoomed in and turned, Fit brings the whole map back, looking the same way.
    let pos = open_ground_pos(&h);
    wheel(&mut h, pos, 12, egui::Modifiers::NONE);
    let (rect, _) = view3d(&h);
    drag(
        &mut h,
        rect.lerp_inside(egui::vec2(0.5, 0.5)),
        rect.lerp_inside(egui::vec2(0.6, 0.3)),
    );
    let (_, turned) = view3d(&h);
    assert!(map_framed(&h).is_err(), "zoomed in, the map is cut off");
    h.get_by_label("Fit").click();
    h.run_steps(2);
    assert_map_framed(&h, "Fit");
    let (_, fitted) = view3d(&h);
    assert_eq!(
        (fitted.yaw_rad, fitted.pitch_rad),
        (turned.yaw_rad, turned.pitch_rad),
        "Fit keeps the viewing direction"
    );
}

/// Guards the framing of Reset view: in the split and in the 3D-only layout the map fills
/// at least 70 % of the 3D pane's width or height, lies inside the pane and clear of the
/// legend.
#[test]
fn reset_view_fills_the_3d_pane_clear_of_the_legend() {
    use iaca_app::ViewMode;
    for mode in [ViewMode::Split, ViewMode::ThreeD] {
        let mut h = harness();
        h.state_mut().state.view_mode = mode;
        h.run_steps(3);
        h.get_by_label("Reset view").click();
        h.run_steps(3);
        let (rect, _) = view3d(&h);
        let bb = map_bbox_3d(&h);
        let legend = iaca_app::probe::legend_rect(h.state(), rect, iaca_app::Pane::Main);
        let fill = (bb.width() / rect.width()).max(bb.height() / rect.height());
        assert!(
            fill >= 0.7,
            "{mode:?}: the map {bb:?} fills {:.0} % of the pane {rect:?}",
            100.0 * fill
        );
        assert!(
            rect.contains_rect(bb),
            "{mode:?}: the map {bb:?} is cut by {rect:?}"
        );
        assert!(
            !bb.intersects(legend),
            "{mode:?}: the map {bb:?} runs under the legend {legend:?}"
        );
    }
}

/// Guards the top view's framing: the map keeps its aspect, is centred, and fills at least
/// 95 % of the pane's binding dimension (split and top-only layouts).
#[test]
fn the_top_view_map_fills_its_pane() {
    use iaca_app::ViewMode;
    for mode in [ViewMode::Split, ViewMode::Top] {
        let mut h = harness();
        h.state_mut().state.view_mode = mode;
        h.run_steps(3);
        let tf = h.state().view.top_tf.expect("top view laid out");
        let (area, pane) = (tf.area, tf.pane);
        let fill = (area.width() / pane.width()).max(area.height() / pane.height());
        assert!(
            fill >= 0.95,
            "{mode:?}: the map {area:?} fills {:.0} % of the pane {pane:?}",
            100.0 * fill
        );
        assert!(
            pane.contains_rect(area),
            "{mode:?}: {area:?} outside {pane:?}"
        );
        assert!(
            (area.center() - pane.center()).length() < 1.0,
            "{mode:?}: centred"
        );
        let [x, y] = tf.extent_km;
        assert!(
            (area.width() / area.height() - x / y).abs() < 0.01,
            "{mode:?}: the map keeps its aspect"
        );
    }
}

/// Guards Top-down and Fit: like Reset view, they frame the map clear of the legend.
#[test]
fn top_down_and_fit_frame_the_map_clear_of_the_legend() {
    let mut h = harness();
    h.run_steps(3);
    h.get_by_label("Top-down").click();
    h.run_steps(3);
    assert_clear_of_legend(&h, "Top-down");
    let pos = open_ground_pos(&h);
    wheel(&mut h, pos, 8, egui::Modifiers::NONE);
    h.get_by_label("Fit").click();
    h.run_steps(3);
    assert_clear_of_legend(&h, "Fit after zooming in");
    h.get_by_label("Reset view").click();
    h.run_steps(3);
    let pos = open_ground_pos(&h);
    wheel(&mut h, pos, 8, egui::Modifiers::NONE);
    h.get_by_label("Fit").click();
    h.run_steps(3);
    assert_clear_of_legend(&h, "Fit of the 3/4 view");
}

/// Guards the default camera's memo: it is the fitted camera of the pane asked for,
/// never a stale one from another pane size or exaggeration.
#[test]
fn the_default_camera_memo_follows_the_pane() {
    let mut h = harness();
    h.run_steps(2);
    let fresh = |app: &IacaApp, rect: egui::Rect| {
        let vp = [rect.width(), rect.height()];
        let base = iaca_render::OrbitCamera::default_fitted(&app.doc.world, vp);
        iaca_app::probe::fitted_clear_of_legend(app, rect, base)
    };
    let a = egui::Rect::from_min_size(egui::pos2(300.0, 30.0), egui::vec2(700.0, 600.0));
    let b = egui::Rect::from_min_size(egui::pos2(300.0, 30.0), egui::vec2(400.0, 600.0));
    let app = h.state();
    let cam_a = iaca_app::probe::default_camera(app, a);
    assert_eq!(cam_a, fresh(app, a));
    let cam_b = iaca_app::probe::default_camera(app, b);
    assert_eq!(cam_b, fresh(app, b));
    assert_ne!(cam_a, cam_b, "a narrower pane frames from further away");
    assert_eq!(iaca_app::probe::default_camera(app, a), cam_a);
}

/// The map bounding box's share of the 3D pane: (width share, height share).
fn fill_share(h: &egui_kittest::Harness<'static, IacaApp>) -> (f32, f32) {
    let (rect, _) = view3d(h);
    let bb = map_bbox_3d(h);
    (bb.width() / rect.width(), bb.height() / rect.height())
}

/// A camera the user placed keeps its framing when the pane changes size: after Fit in
/// the split layout, presentation mode (the 3D view over the whole window), leaving it,
/// and the 3D-only layout each show the whole map, filling the pane about as well.
#[test]
fn a_placed_camera_follows_the_pane_through_presentation_and_layouts() {
    let mut h = harness();
    h.run_steps(3);
    // Turn the view a little and Fit it: a camera of the user's, framed in the split pane.
    let (rect, _) = view3d(&h);
    drag(
        &mut h,
        rect.lerp_inside(egui::vec2(0.5, 0.5)),
        rect.lerp_inside(egui::vec2(0.55, 0.45)),
    );
    h.get_by_label("Fit").click();
    h.run_steps(2);
    assert!(h.state().state.camera.is_some());
    assert_map_framed(&h, "Fit in the split layout");
    let split = fill_share(&h);
    h.key_press(egui::Key::F11);
    h.run_steps(4);
    assert_map_framed(&h, "presentation mode");
    let full = fill_share(&h);
    // Fitted to its pane, the map fills at least 70 % of one side of it (as Reset view's
    // framing does); the split pane's camera alone would leave it under half the
    // width of the full-screen pane.
    assert!(
        split.0.max(split.1) >= 0.7 && full.0.max(full.1) >= 0.7,
        "the map fills the full-screen pane as it filled the split one: {full:?} vs {split:?}"
    );
    h.key_press(egui::Key::Escape);
    h.run_steps(4);
    assert_map_framed(&h, "after presentation mode");
    h.get_by_label("3D").click();
    h.run_steps(4);
    assert_map_framed(&h, "the 3D-only layout");
    h.get_by_label("Split").click();
    h.run_steps(4);
    assert_map_framed(&h, "back to the split layout");
}

/// Guards the camera presets: each side view and the view from the start towards the
/// goal looks from its direction and frames the whole map in the pane.
#[test]
fn camera_presets_look_from_their_side_and_frame_the_map() {
    let mut h = harness();
    h.run_steps(3);
    for preset in iaca_app::CameraPreset::ALL {
        h.get_by_label("More views").click();
        h.run_steps(2);
        h.get_by_label(preset.label()).click();
        h.run_steps(3);
        let cam = h.state().state.camera.expect("the preset set a camera");
        let (yaw, pitch) = preset.yaw_pitch_rad(&h.state().doc.world);
        assert!(
            (cam.yaw_rad - yaw).abs() < 1e-5 && (cam.pitch_rad - pitch).abs() < 1e-5,
            "{}: yaw {} pitch {}",
            preset.label(),
            cam.yaw_rad,
            cam.pitch_rad
        );
        assert_map_framed(&h, preset.label());
    }
}

/// Guards *Follow the best path*: the camera's target moves forward along the best path
/// frame after frame, looking along it, and stops when the user moves the view.
#[test]
fn the_chase_camera_follows_the_best_path_until_the_view_is_moved() {
    let mut h = harness();
    h.run_steps(2);
    run_to_end(&mut h);
    settle(&mut h);
    h.get_by_label("More views").click();
    h.run_steps(2);
    h.get_by_label("Follow the best path").click();
    h.run_steps(2);
    assert!(h.state().following_path(), "following");
    let app = h.state();
    let best = app
        .shown_snapshot()
        .and_then(|s| s.best.clone())
        .expect("a best path");
    let world = app.doc.world.clone();
    let pts: Vec<[f64; 2]> = best.nodes.iter().map(|&n| world.node_pos_km(n)).collect();
    // Horizontal distance of `p` along the path, if it lies on it.
    let along = |p: [f32; 3]| -> Option<f64> {
        let p = [f64::from(p[0]), f64::from(p[1])];
        let mut d = 0.0;
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            let t = ((p[0] - a[0]) * (b[0] - a[0]) + (p[1] - a[1]) * (b[1] - a[1])) / len.powi(2);
            let q = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
            if (-1e-6..=1.0 + 1e-6).contains(&t) && (q[0] - p[0]).hypot(q[1] - p[1]) < 1e-3 {
                return Some(d + t * len);
            }
            d += len;
        }
        None
    };
    let mut last = -1.0;
    for _ in 0..5 {
        h.run_steps(6);
        let cam = h.state().state.camera.expect("the chase camera");
        let d = along(cam.target_km).unwrap_or_else(|| {
            panic!("the camera looks at {:?}, off the best path", cam.target_km)
        });
        assert!(
            d > last,
            "the camera moves forward along the path: {d} km after {last} km"
        );
        last = d;
    }
    // Dragging in the 3D view moves the camera: following stops there.
    let (rect, _) = view3d(&h);
    drag(
        &mut h,
        rect.lerp_inside(egui::vec2(0.6, 0.6)),
        rect.lerp_inside(egui::vec2(0.7, 0.6)),
    );
    h.run_steps(2);
    assert!(!h.state().following_path(), "a drag stops the chase camera");
    let cam = h.state().state.camera;
    h.run_steps(6);
    assert_eq!(
        h.state().state.camera,
        cam,
        "the camera stays where it was left"
    );
}
