//! Editing the scenario with the mouse and the inspector: drags, the wheel, the add
//! tools, grab handles in 3D, refused edits, undo/redo, and edits of a large grid built
//! off the UI thread.

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use iaca::Scenario;
use iaca_app::{EditCommand, IacaApp};

use common::*;

#[test]
fn dragging_a_peak_in_the_top_view_moves_it_and_undo_redo_restore() {
    let mut h = harness();
    h.run_steps(3);
    let before = h.state().doc.scenario.clone();
    let blocked_before = blocked_nodes(h.state());
    // peak[2] is the 5.3 km peak at (60.9, 63.2): drag it 10 km west.
    let tf = h.state().view.top_tf.expect("top view drawn");
    let p = before.peaks[2].center_km;
    let from = tf.screen_from_km(p);
    let to = tf.screen_from_km([p[0] - 10.0, p[1]]);
    drag(&mut h, from, to);
    let after = h.state().doc.scenario.clone();
    let moved = after.peaks[2].center_km;
    assert!(
        (moved[0] - (p[0] - 10.0)).abs() < 0.3 && (moved[1] - p[1]).abs() < 0.3,
        "peak moved to {moved:?}"
    );
    assert_eq!(after.peaks.len(), before.peaks.len());
    assert_ne!(
        blocked_nodes(h.state()),
        blocked_before,
        "the blocked nodes follow the peak"
    );
    assert!(h.state().doc.dirty());
    assert!(
        h.state().title().ends_with(" •"),
        "title marks unsaved changes: {}",
        h.state().title()
    );
    assert_eq!(
        h.state().edit.undo.undo_len(),
        1,
        "a whole drag is one undo step"
    );
    assert_eq!(
        h.state().run.engine().shared().world.scenario(),
        &after,
        "the colony runs on the edited world"
    );

    press_command(&mut h, egui::Key::Z);
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(
        h.state().doc.scenario,
        before,
        "undo restores the exact previous scenario"
    );
    assert_eq!(blocked_nodes(h.state()), blocked_before);
    assert!(!h.state().doc.dirty());

    press_command(&mut h, egui::Key::Y);
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(h.state().doc.scenario, after, "redo reapplies the drag");
}

#[test]
fn moving_the_goal_onto_a_blocked_node_is_refused_with_a_reason() {
    let mut h = harness();
    h.run_steps(2);
    let before = h.state().doc.scenario.clone();
    edit(
        &mut h,
        iaca_app::edit::Edit::Move(iaca_app::edit::Selection::Goal, [58.0, 44.0]),
    );
    assert_eq!(h.state().doc.scenario, before);
    assert!(
        h.query_by_label_contains("the goal node (29, 22) is blocked")
            .is_some(),
        "the reason is visible"
    );
}

/// Guards that the wheel over an unselected object zooms (and edits nothing), and
/// only over the selected object resizes it.
#[test]
fn the_wheel_resizes_only_the_selected_object_and_zooms_elsewhere() {
    let mut h = harness();
    h.run_steps(3);
    let pos = peak2_pos(&h);
    let before = h.state().doc.scenario.clone();
    let (_, cam0) = view3d(&h);
    wheel(&mut h, pos, 3, egui::Modifiers::NONE);
    assert_eq!(
        h.state().doc.scenario,
        before,
        "the wheel over an unselected peak edits nothing"
    );
    assert_eq!(h.state().edit.undo.undo_len(), 0);
    let (_, cam1) = view3d(&h);
    let ratio = cam1.distance_km / cam0.distance_km;
    assert!(
        (ratio / 0.9f32.powi(3) - 1.0).abs() < 0.01,
        "it zooms instead (distance × {ratio})"
    );
    // Select the peak: now the wheel over it resizes it, and the camera stays.
    let pos = peak2_pos(&h);
    click_at(&mut h, pos);
    assert_eq!(
        h.state().edit.selection,
        Some(iaca_app::edit::Selection::Peak(2))
    );
    wheel(&mut h, pos, 2, egui::Modifiers::NONE);
    let after = h.state().doc.scenario.clone();
    // Each notch scales by 1.1 and rounds to 0.01 km.
    let tidy = iaca_app::probe::tidy;
    let want = tidy(tidy(before.peaks[2].spread_km[0] * 1.1) * 1.1);
    assert!(
        (after.peaks[2].spread_km[0] - want).abs() < 1e-9,
        "two notches over the selected peak: spread {} → {}, want {want}",
        before.peaks[2].spread_km[0],
        after.peaks[2].spread_km[0]
    );
    assert_eq!(view3d(&h).1, cam1, "resizing does not zoom");
}

/// Guards Shift+wheel over the selected object: it changes the height (0.1 km a notch), nothing else.
#[test]
fn shift_wheel_changes_the_selected_peaks_height() {
    let mut h = harness();
    h.run_steps(3);
    let pos = peak2_pos(&h);
    click_at(&mut h, pos);
    assert_eq!(
        h.state().edit.selection,
        Some(iaca_app::edit::Selection::Peak(2))
    );
    let before = h.state().doc.scenario.clone();
    let (_, cam0) = view3d(&h);
    wheel(&mut h, pos, 3, egui::Modifiers::SHIFT);
    let after = h.state().doc.scenario.clone();
    assert!(
        (after.peaks[2].height_km - (before.peaks[2].height_km + 0.3)).abs() < 1e-9,
        "three Shift+wheel notches raise peak 2 by 0.3 km: {} → {}",
        before.peaks[2].height_km,
        after.peaks[2].height_km
    );
    assert_eq!(after.peaks[2].spread_km, before.peaks[2].spread_km);
    assert_eq!(
        view3d(&h).1,
        cam0,
        "Shift+wheel over the selection does not zoom"
    );
    wheel(&mut h, pos, -1, egui::Modifiers::SHIFT);
    assert!(
        (h.state().doc.scenario.peaks[2].height_km - (before.peaks[2].height_km + 0.2)).abs()
            < 1e-9,
        "one notch back lowers it by 0.1 km"
    );
}

/// Guards that one wheel gesture is one undo step, as a drag is: three notches on
/// the selected peak undo at once, back to the exact original scenario.
#[test]
fn a_wheel_gesture_is_one_undo_step() {
    let mut h = harness();
    h.run_steps(3);
    let pos = peak2_pos(&h);
    click_at(&mut h, pos);
    assert_eq!(
        h.state().edit.selection,
        Some(iaca_app::edit::Selection::Peak(2))
    );
    let before = h.state().doc.scenario.clone();
    wheel(&mut h, pos, 3, egui::Modifiers::NONE);
    let after = h.state().doc.scenario.clone();
    assert_ne!(after, before, "the notches resized the peak");
    assert_eq!(
        h.state().edit.undo.undo_len(),
        1,
        "three notches, one undo step"
    );
    // A later gesture is a step of its own.
    h.run_steps(4);
    wheel(&mut h, pos, 1, egui::Modifiers::SHIFT);
    assert_eq!(
        h.state().edit.undo.undo_len(),
        2,
        "a new gesture, a new step"
    );
    press_command(&mut h, egui::Key::Z);
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(
        h.state().doc.scenario,
        after,
        "undo takes back the height notch"
    );
    press_command(&mut h, egui::Key::Z);
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(
        h.state().doc.scenario,
        before,
        "undo restores the exact original scenario"
    );
    assert_eq!(h.state().edit.undo.undo_len(), 0);
}

/// Guards: a refused edit's message (inspector and status line) goes away on Ctrl+Z.
#[test]
fn undo_clears_a_refused_edits_message() {
    let mut h = harness();
    h.run_steps(2);
    edit(
        &mut h,
        iaca_app::edit::Edit::Move(iaca_app::edit::Selection::Peak(3), [40.0, 60.0]),
    );
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Select(Some(
            iaca_app::edit::Selection::Goal,
        ))));
    h.run_steps(2);
    edit(
        &mut h,
        iaca_app::edit::Edit::Move(iaca_app::edit::Selection::Goal, [58.0, 44.0]),
    );
    assert!(
        h.query_all_by_label_contains("the goal node (29, 22) is blocked")
            .count()
            > 0
    );
    press_command(&mut h, egui::Key::Z);
    h.run_steps(2);
    settle(&mut h);
    assert!(
        h.query_all_by_label_contains("is blocked").count() == 0,
        "the refused edit's message stays after undo"
    );
    assert!(h.state().message().is_none());
}

/// Guards: text that is not a number in an inspector field is reported, naming the field.
#[test]
fn typing_letters_in_a_number_field_says_which_field() {
    let mut h = harness();
    h.run_steps(2);
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Select(Some(
            iaca_app::edit::Selection::Peak(0),
        ))));
    h.run_steps(2);
    let before = h.state().doc.scenario.clone();
    h.get_by_label("centre x").focus();
    h.run_steps(2);
    h.get_by_label("centre x").type_text("abc");
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    assert_eq!(h.state().doc.scenario, before);
    assert!(
        h.query_all_by_label_contains("centre x: \"abc\" is not a number")
            .count()
            > 0,
        "no message names the field"
    );
}

/// Guards: selecting an object (the inspector appears) does not change the left panel's width.
#[test]
fn the_left_panel_keeps_its_width_when_the_inspector_appears() {
    let mut h = harness();
    h.state_mut().state.show_help = false;
    h.run_steps(3);
    let before = left_content_right(&h);
    let central = h
        .state()
        .view
        .view3d_rect()
        .expect("3D view laid out")
        .left();
    for sel in [
        iaca_app::edit::Selection::Peak(0),
        iaca_app::edit::Selection::WindShear(0),
        iaca_app::edit::Selection::Goal,
    ] {
        h.state_mut()
            .push(iaca_app::AppCommand::Edit(EditCommand::Select(Some(sel))));
        h.run_steps(3);
        assert_eq!(
            left_content_right(&h),
            before,
            "the left panel's content changed width with {sel:?} selected"
        );
        assert_eq!(
            h.state()
                .view
                .view3d_rect()
                .expect("3D view laid out")
                .left(),
            central
        );
    }
}

/// Guards that what the mouse makes is round: a peak dragged in the top view, resized
/// by its handle and by a wheel notch holds multiples of 0.01 km, and the saved TOML
/// writes them so (no `12.222222222222223`).
#[test]
fn mouse_edits_hold_round_values_in_the_saved_file() {
    use iaca_app::edit::Selection;
    let mut h = harness();
    h.run_steps(3);
    let tf = h.state().view.top_tf.expect("top view drawn");
    let p = h.state().doc.scenario.peaks[2].center_km;
    let from = tf.screen_from_km(p);
    drag(&mut h, from, from + egui::vec2(-37.3, 21.7));
    assert_eq!(h.state().edit.selection, Some(Selection::Peak(2)));
    let peak = h.state().doc.scenario.peaks[2].clone();
    assert_ne!(peak.center_km, p, "the drag moved peak 2");
    // Resize by the handle on the rim, then one wheel notch over the peak.
    let handle = iaca_app::probe::handle_km(h.state(), Selection::Peak(2)).expect("a handle");
    let hp = tf.screen_from_km(handle);
    drag(&mut h, hp, hp + egui::vec2(13.3, 4.1));
    let resized = h.state().doc.scenario.peaks[2].clone();
    assert_ne!(
        resized.spread_km, peak.spread_km,
        "the handle resized peak 2"
    );
    wheel(
        &mut h,
        tf.screen_from_km(resized.center_km),
        1,
        egui::Modifiers::NONE,
    );
    wheel(
        &mut h,
        tf.screen_from_km(resized.center_km),
        1,
        egui::Modifiers::SHIFT,
    );
    let s = h.state().doc.scenario.clone();
    let wheeled = &s.peaks[2];
    assert_ne!(
        wheeled.spread_km, resized.spread_km,
        "the wheel resized peak 2"
    );
    assert_ne!(
        wheeled.height_km, resized.height_km,
        "Shift+wheel raised peak 2"
    );
    for v in [
        peak.center_km[0],
        peak.center_km[1],
        resized.spread_km[0],
        resized.spread_km[1],
        wheeled.spread_km[0],
        wheeled.spread_km[1],
        wheeled.height_km,
    ] {
        assert!(is_cents(v), "{v} is not a multiple of 0.01 km: {wheeled:?}");
    }
    let toml = s.to_toml_string();
    assert_eq!(
        long_decimals(&toml),
        Vec::<String>::new(),
        "saved file:\n{toml}"
    );
}

/// Guards the add tools: *+ Peak* / *+ Wind shear* place one object and return to
/// Select, unless Shift is held while clicking (then the tool stays for the next one).
#[test]
fn an_add_tool_places_one_object_and_returns_to_select_unless_shift() {
    use iaca_app::Tool;
    let mut h = harness();
    h.run_steps(3);
    let tf = h.state().view.top_tf.expect("top view drawn");
    // Open ground in the top view, away from the objects of the paper scenario.
    let mut spots: Vec<[f64; 2]> = Vec::new();
    for j in 1..19 {
        for i in 1..19 {
            let p = [5.0 * f64::from(i), 5.0 * f64::from(j)];
            let free = iaca_app::probe::hit_test(h.state(), p, 10.0).is_none();
            let apart = spots
                .iter()
                .all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) > 10.0);
            if free && apart && spots.len() < 4 {
                spots.push(p);
            }
        }
    }
    assert_eq!(spots.len(), 4, "four free spots: {spots:?}");
    let (peaks0, shears0) = {
        let s = &h.state().doc.scenario;
        (s.peaks.len(), s.wind_shears.len())
    };
    for (label, tool) in [
        ("+ Peak", Tool::AddPeak),
        ("+ Wind shear", Tool::AddWindShear),
    ] {
        h.get_by_label(label).click();
        h.run_steps(2);
        assert_eq!(h.state().edit.tool, tool);
    }
    // + Wind shear is on: a Shift+click keeps it, a plain click ends it.
    click_with(&mut h, tf.screen_from_km(spots[0]), egui::Modifiers::SHIFT);
    assert_eq!(h.state().doc.scenario.wind_shears.len(), shears0 + 1);
    assert_eq!(
        h.state().edit.tool,
        Tool::AddWindShear,
        "Shift keeps the tool"
    );
    click_with(&mut h, tf.screen_from_km(spots[1]), egui::Modifiers::NONE);
    assert_eq!(h.state().doc.scenario.wind_shears.len(), shears0 + 2);
    assert_eq!(
        h.state().edit.tool,
        Tool::Select,
        "a plain click returns to Select"
    );
    // The same for + Peak.
    h.get_by_label("+ Peak").click();
    h.run_steps(2);
    click_with(&mut h, tf.screen_from_km(spots[2]), egui::Modifiers::SHIFT);
    assert_eq!(h.state().doc.scenario.peaks.len(), peaks0 + 1);
    assert_eq!(h.state().edit.tool, Tool::AddPeak, "Shift keeps the tool");
    click_with(&mut h, tf.screen_from_km(spots[3]), egui::Modifiers::NONE);
    assert_eq!(h.state().doc.scenario.peaks.len(), peaks0 + 2);
    assert_eq!(
        h.state().edit.tool,
        Tool::Select,
        "a plain click returns to Select"
    );
    assert_eq!(h.state().doc.scenario.wind_shears.len(), shears0 + 2);
}

/// Guards grabbing in 3D: a press on peak 0's grab handle (floating over its top, where the
/// old picking saw no peak) and a drag move the peak and leave the camera as it was; a press
/// on the selected peak's slope moves it too; a press on open ground still orbits.
#[test]
fn grab_handles_in_3d_move_peaks_and_open_ground_still_orbits() {
    use iaca_app::edit::Selection;
    let mut h = harness();
    h.state_mut().state.view_mode = iaca_app::ViewMode::ThreeD;
    h.run_steps(3);
    let (_, cam0) = view3d(&h);
    let c0 = h.state().doc.scenario.peaks[0].center_km;
    let z = h.state().doc.world.terrain().altitude_km(c0[0], c0[1]);
    let handle =
        screen_of_3d(&h, [c0[0], c0[1], z]) - egui::vec2(0.0, iaca_app::probe::HANDLE_LIFT_PX);
    assert!(
        ground_under(&h, handle).is_none_or(
            |g| iaca_app::probe::hit_test(h.state(), g, 1.5) != Some(Selection::Peak(0))
        ),
        "the handle is not over peak 0's picked body"
    );
    drag(&mut h, handle, handle + egui::vec2(50.0, 10.0));
    let c1 = h.state().doc.scenario.peaks[0].center_km;
    assert!(
        (c1[0] - c0[0]).hypot(c1[1] - c0[1]) > 1.0,
        "dragging the handle moved peak 0: {c0:?} → {c1:?}"
    );
    // It follows the mouse at the peak's depth (not the ground far behind the handle).
    let px_per_km = {
        let a = screen_of_3d(&h, [c1[0], c1[1], z]);
        let b = screen_of_3d(&h, [c0[0], c0[1], z]);
        (a - b).length() / (c1[0] - c0[0]).hypot(c1[1] - c0[1]) as f32
    };
    assert!(
        ((c1[0] - c0[0]).hypot(c1[1] - c0[1]) as f32 * px_per_km - 51.0).abs() < 8.0,
        "peak 0 moved {c0:?} → {c1:?}, {px_per_km} px/km, for a drag of 51 px"
    );
    assert_eq!(view3d(&h).1, cam0, "and the camera did not move");
    assert_eq!(h.state().edit.selection, Some(Selection::Peak(0)));
    // The selected peak's slope: 0.8 spreads from its centre, where the old rule saw no peak.
    let pk = h.state().doc.scenario.peaks[0].clone();
    let pos = [(-1.0, 0.0), (1.0, 0.0), (0.0, -1.0), (0.0, 1.0)]
        .into_iter()
        .find_map(|(dx, dy)| {
            let p = [
                pk.center_km[0] + 0.8 * dx * pk.spread_km[0],
                pk.center_km[1] + 0.8 * dy * pk.spread_km[1],
            ];
            let z = h.state().doc.world.terrain().altitude_km(p[0], p[1]);
            let pos = screen_of_3d(&h, [p[0], p[1], z]);
            // Seen (the ray meets this slope first) and outside the old pick radius.
            let g = ground_under(&h, pos)?;
            let on_slope = ((g[0] - pk.center_km[0]) / pk.spread_km[0])
                .hypot((g[1] - pk.center_km[1]) / pk.spread_km[1])
                < 1.0;
            let old_pick = iaca_app::probe::hit_test(h.state(), g, 1.5);
            (on_slope && old_pick != Some(Selection::Peak(0))).then_some(pos)
        })
        .expect("a visible slope of peak 0");
    drag(&mut h, pos, pos + egui::vec2(-40.0, 0.0));
    let c2 = h.state().doc.scenario.peaks[0].center_km;
    assert!(
        (c2[0] - c1[0]).hypot(c2[1] - c1[1]) > 1.0,
        "dragging the selected peak's slope moved it: {c1:?} → {c2:?}"
    );
    assert_eq!(view3d(&h).1, cam0, "and the camera did not move");
    // Open ground, away from every object and handle: orbits.
    h.state_mut().edit.selection = None;
    h.run_steps(2);
    let open = open_ground_pos(&h);
    let scenario = h.state().doc.scenario.clone();
    drag(&mut h, open, open + egui::vec2(60.0, 20.0));
    assert_ne!(view3d(&h).1, cam0, "a drag on open ground orbits");
    assert_eq!(h.state().doc.scenario, scenario, "and edits nothing");
}

/// Guards the 3D height labels: every peak and cylinder keeps its grab handle, but only
/// the selected object's and the hovered handle's heights are written.
#[test]
fn only_the_selected_or_hovered_handle_shows_its_height_in_3d() {
    use iaca_app::edit::Selection;
    let mut h = harness();
    h.run_steps(3);
    // The pointer away from the views.
    h.hover_at(egui::pos2(100.0, 300.0));
    h.run_steps(2);
    let (rect, cam) = view3d(&h);
    let handles = iaca_app::probe::grab_handles(h.state(), rect, &cam);
    assert!(handles.len() >= 2, "the paper's peaks have handles");
    assert_eq!(
        height_labels_3d(&h),
        Vec::<String>::new(),
        "no labels at rest"
    );
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Select(Some(
            Selection::Peak(0),
        ))));
    h.run_steps(2);
    let p0 = iaca_app::format::km(h.state().doc.scenario.peaks[0].height_km);
    assert_eq!(
        height_labels_3d(&h),
        vec![p0.clone()],
        "the selected peak's label"
    );
    // Hovering another handle writes its height too.
    let other = handles
        .iter()
        .find(|g| g.selection != Selection::Peak(0))
        .expect("another handle");
    h.hover_at(other.pos);
    h.run_steps(2);
    let labels = height_labels_3d(&h);
    assert_eq!(labels.len(), 2, "selected and hovered: {labels:?}");
    assert!(labels.contains(&iaca_app::format::km(other.height_km)));
}

/// Guards: an edit of a large grid (400 × 400 nodes) shows at once in the scenario, while
/// the world on screen and the colony stay those before the edit until the "world" thread
/// has built the new world (the status line says so); then the world and the run are
/// replaced. A refused edit is refused at once, with the message of a small grid.
#[test]
fn an_edit_of_a_large_grid_builds_its_world_off_the_ui_thread() {
    use iaca_app::edit::{Edit, Selection};
    let mut h = Harness::builder()
        .with_size(egui::vec2(1500.0, 920.0))
        .build_eframe(|cc| {
            IacaApp::new(cc, paper_scenario_on_grid(400), None).with_blocking_background()
        });
    h.run_steps(2);
    h.state_mut().set_background(iaca_app::Background::Async);
    let (generation, run_id) = (h.state().doc.generation, h.state().run.run_id());
    let before = h.state().doc.scenario.peaks[3].center_km;
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Apply(Edit::Move(
            Selection::Peak(3),
            [40.0, 60.0],
        ))));
    h.run_steps(1);
    let app = h.state();
    assert_eq!(
        app.doc.scenario.peaks[3].center_km,
        [40.0, 60.0],
        "the edit shows"
    );
    // The world of 160 000 nodes takes far longer than a frame to build (~0.3 s in a
    // debug build), so the frame after the edit still shows the old one.
    assert!(app.building_world(), "the world builds off the frame");
    assert_eq!(
        app.doc.generation, generation,
        "the old world stays meanwhile"
    );
    assert_eq!(app.doc.world.scenario().peaks[3].center_km, before);
    assert_eq!(app.run.run_id(), run_id, "the colony goes on meanwhile");
    h.run_steps(1);
    if h.state().building_world() {
        assert!(
            h.query_by_label("Building the edited world…").is_some(),
            "the status line says so"
        );
    }
    let end = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while h.state().building_world() {
        assert!(std::time::Instant::now() < end, "the world was not built");
        std::thread::sleep(std::time::Duration::from_millis(20));
        h.run_steps(1);
    }
    settle(&mut h);
    let app = h.state();
    assert!(
        app.doc.generation > generation,
        "the new world is installed"
    );
    assert_eq!(app.doc.world.scenario(), &app.doc.scenario);
    assert_ne!(app.run.run_id(), run_id, "the colony restarted on it");
    assert_eq!(app.edit.undo.undo_len(), 1, "one undo step");

    // Refused at once: the start moved into a wind-shear cylinder.
    let inside = app.doc.scenario.wind_shears[0].center_km;
    let small = iaca_app::edit::apply(&Scenario::paper(), &Edit::Move(Selection::Start, inside))
        .expect_err("refused on the small grid");
    let large = iaca_app::edit::apply_checked(
        &paper_scenario_on_grid(400),
        &Edit::Move(Selection::Start, inside),
    )
    .expect_err("refused on the large grid");
    assert!(large.to_string().contains("is blocked"), "{large}");
    assert_eq!(
        small.reason.split(" (").next(),
        large.reason.split(" (").next(),
        "the same refusal"
    );
    let generation = h.state().doc.generation;
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Apply(Edit::Move(
            Selection::Start,
            inside,
        ))));
    h.run_steps(1);
    assert!(!h.state().building_world(), "nothing to build");
    assert_eq!(h.state().doc.generation, generation);
    assert!(
        h.state()
            .message()
            .is_some_and(|(_, t)| t.starts_with("edit refused") && t.contains("is blocked")),
        "refused at once: {:?}",
        h.state().message()
    );
}

/// Esc that closes a menu leaves the selection as it was; with no menu open, Esc
/// clears it.
#[test]
fn esc_closes_a_menu_before_it_clears_the_selection() {
    use egui::accesskit::Role;
    use iaca_app::edit::Selection;
    let mut h = harness();
    h.run_steps(2);
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Select(Some(
            Selection::Peak(2),
        ))));
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "View").click();
    h.run_steps(2);
    assert!(
        h.query_by_label("Presentation mode (F11)").is_some(),
        "the View menu is open"
    );
    h.key_press(egui::Key::Escape);
    h.run_steps(3);
    assert!(
        h.query_by_label("Presentation mode (F11)").is_none(),
        "Esc closed the menu"
    );
    assert_eq!(h.state().edit.selection, Some(Selection::Peak(2)), "kept");
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert_eq!(h.state().edit.selection, None, "the second Esc clears it");
}

/// Ctrl+D duplicates the selected peak beside it (offset by its larger spread, so both
/// show) and selects the copy, one undo step; the right-click menu over a wind-shear
/// area duplicates it too, offset by its diameter.
#[test]
fn ctrl_d_and_the_context_menu_duplicate_a_threat() {
    use iaca_app::edit::Selection;
    let mut h = harness();
    h.run_steps(3);
    let s0 = h.state().doc.scenario.clone();
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Select(Some(
            Selection::Peak(2),
        ))));
    h.run_steps(2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::D);
    h.run_steps(2);
    settle(&mut h);
    let s1 = h.state().doc.scenario.clone();
    assert_eq!(s1.peaks.len(), s0.peaks.len() + 1, "one more peak");
    let (orig, copy) = (&s0.peaks[2], &s1.peaks[s0.peaks.len()]);
    let d = orig.spread_km[0].max(orig.spread_km[1]);
    assert_eq!(copy.height_km, orig.height_km);
    assert_eq!(copy.spread_km, orig.spread_km);
    for a in 0..2 {
        assert!(
            ((copy.center_km[a] - orig.center_km[a]).abs() - d).abs() < 1e-9,
            "offset by the spread on axis {a}: {:?} → {:?}",
            orig.center_km,
            copy.center_km
        );
    }
    assert_eq!(
        h.state().edit.selection,
        Some(Selection::Peak(s0.peaks.len())),
        "the copy is selected"
    );
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Undo));
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(h.state().doc.scenario, s0, "one undo step");

    // The right-click menu over wind-shear area 6 (index 5, the large one).
    let centre = s0.wind_shears[5].center_km;
    let pos = screen_of(&h, centre);
    h.event(egui::Event::PointerMoved(pos));
    h.step();
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Secondary,
            pressed,
            modifiers: Default::default(),
        });
        h.step();
    }
    h.run_steps(2);
    h.get_by_label("Duplicate Wind-shear area 6").click();
    h.run_steps(2);
    settle(&mut h);
    let s2 = h.state().doc.scenario.clone();
    assert_eq!(s2.wind_shears.len(), s0.wind_shears.len() + 1);
    let (orig, copy) = (&s0.wind_shears[5], &s2.wind_shears[s0.wind_shears.len()]);
    assert_eq!(
        (copy.radius_km, copy.height_km),
        (orig.radius_km, orig.height_km)
    );
    let d = 2.0 * orig.radius_km;
    for a in 0..2 {
        assert!(((copy.center_km[a] - orig.center_km[a]).abs() - d).abs() < 1e-9);
    }
    assert_eq!(
        h.state().edit.selection,
        Some(Selection::WindShear(s0.wind_shears.len()))
    );
}

/// The selected objects, the primary one first.
fn selected(h: &Harness<'static, IacaApp>) -> Vec<iaca_app::edit::Selection> {
    h.state().edit.selected()
}

/// Guards the multiple selection: Shift+click adds a second peak in the top view (both
/// highlighted, the inspector says how many), a drag of one moves both by the same
/// offset, and one undo puts both back.
#[test]
fn shift_click_selects_two_peaks_and_a_drag_moves_both_in_one_undo_step() {
    use iaca_app::edit::Selection;
    let mut h = harness();
    h.run_steps(3);
    let before = h.state().doc.scenario.clone();
    let tf = h.state().view.top_tf.expect("top view drawn");
    let (p2, p3) = (before.peaks[2].center_km, before.peaks[3].center_km);
    click_at(&mut h, tf.screen_from_km(p2));
    click_with(&mut h, tf.screen_from_km(p3), egui::Modifiers::SHIFT);
    assert_eq!(selected(&h), vec![Selection::Peak(2), Selection::Peak(3)]);
    assert!(
        h.query_by_label("2 objects selected").is_some(),
        "the inspector counts them"
    );
    // Shift+click on a selected one takes it out; again puts it back.
    click_with(&mut h, tf.screen_from_km(p3), egui::Modifiers::SHIFT);
    assert_eq!(selected(&h), vec![Selection::Peak(2)]);
    click_with(&mut h, tf.screen_from_km(p3), egui::Modifiers::COMMAND);
    assert_eq!(selected(&h), vec![Selection::Peak(2), Selection::Peak(3)]);
    assert_eq!(h.state().doc.scenario, before, "selecting adds no peak");
    // Drag peak 3 (the second one selected) 10 km west.
    drag(
        &mut h,
        tf.screen_from_km(p3),
        tf.screen_from_km([p3[0] - 10.0, p3[1]]),
    );
    let after = h.state().doc.scenario.clone();
    let d = |a: [f64; 2], b: [f64; 2]| [b[0] - a[0], b[1] - a[1]];
    let (d2, d3) = (
        d(p2, after.peaks[2].center_km),
        d(p3, after.peaks[3].center_km),
    );
    assert!(
        (d3[0] + 10.0).abs() < 0.3 && d3[1].abs() < 0.3,
        "the dragged peak moved by {d3:?}"
    );
    assert!(
        (d2[0] - d3[0]).abs() < 1e-6 && (d2[1] - d3[1]).abs() < 1e-6,
        "both moved by the same offset: {d2:?} and {d3:?}"
    );
    assert_eq!(after.peaks[0], before.peaks[0], "the others stay");
    assert_eq!(selected(&h).len(), 2, "the drag keeps both selected");
    assert_eq!(h.state().edit.undo.undo_len(), 1, "one undo step");
    press_command(&mut h, egui::Key::Z);
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(h.state().doc.scenario, before, "one undo puts both back");
}

/// Guards Delete on a multiple selection: every selected peak and wind-shear area goes
/// in one undo step; Esc clears the selection.
#[test]
fn delete_removes_every_selected_threat_in_one_undo_step() {
    use iaca_app::edit::Selection;
    let mut h = harness();
    h.run_steps(3);
    let before = h.state().doc.scenario.clone();
    let tf = h.state().view.top_tf.expect("top view drawn");
    click_at(&mut h, tf.screen_from_km(before.peaks[2].center_km));
    click_with(
        &mut h,
        tf.screen_from_km(before.wind_shears[1].center_km),
        egui::Modifiers::SHIFT,
    );
    click_with(
        &mut h,
        tf.screen_from_km(before.peaks[0].center_km),
        egui::Modifiers::SHIFT,
    );
    assert_eq!(
        selected(&h),
        vec![
            Selection::Peak(2),
            Selection::WindShear(1),
            Selection::Peak(0)
        ]
    );
    h.key_press(egui::Key::Delete);
    h.run_steps(2);
    settle(&mut h);
    let after = h.state().doc.scenario.clone();
    let mut expected = before.clone();
    expected.peaks.remove(2);
    expected.peaks.remove(0);
    expected.wind_shears.remove(1);
    assert_eq!(
        after, expected,
        "the three selected threats are gone, nothing else"
    );
    assert!(selected(&h).is_empty());
    assert_eq!(h.state().edit.undo.undo_len(), 1, "one undo step");
    press_command(&mut h, egui::Key::Z);
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(h.state().doc.scenario, before);
    // Duplicate (Ctrl+D) copies each selected threat; Esc clears the selection.
    click_at(&mut h, tf.screen_from_km(before.peaks[2].center_km));
    click_with(
        &mut h,
        tf.screen_from_km(before.peaks[3].center_km),
        egui::Modifiers::SHIFT,
    );
    press_command(&mut h, egui::Key::D);
    h.run_steps(2);
    settle(&mut h);
    let dup = h.state().doc.scenario.clone();
    assert_eq!(dup.peaks.len(), before.peaks.len() + 2, "two copies");
    let n = before.peaks.len();
    assert_eq!(
        selected(&h),
        vec![Selection::Peak(n), Selection::Peak(n + 1)],
        "the copies are selected"
    );
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert!(selected(&h).is_empty(), "Esc clears the selection");
}

/// Guards the left panel's steadiness: selecting a peak (the inspector appears) and an
/// invalid inspector value (its error appears) leave the α slider where it was.
#[test]
fn the_sliders_stay_put_when_the_inspector_and_its_errors_appear() {
    use egui::accesskit::Role;
    let mut h = harness();
    h.run_steps(3);
    let alpha = |h: &Harness<'static, IacaApp>| {
        h.get_by_role_and_label(Role::Slider, "α  pheromone weight")
            .rect()
    };
    let before = alpha(&h);
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Select(Some(
            iaca_app::edit::Selection::Peak(0),
        ))));
    h.run_steps(3);
    assert!(h.query_by_label("Selected: Peak 1").is_some());
    assert_eq!(alpha(&h), before, "the inspector moved the α slider");
    h.get_by_label("height h").focus();
    h.run_steps(2);
    press_command(&mut h, egui::Key::A);
    h.get_by_label("height h").type_text("-1");
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    assert!(
        h.state()
            .message()
            .is_some_and(|(_, t)| t.contains("must be in")),
        "the value was refused: {:?}",
        h.state().message()
    );
    assert_eq!(alpha(&h), before, "the error moved the α slider");
}

/// Guards the app's messages about a refused edit: they name the object and the field
/// as the inspector does, keep the value and the allowed range, and quote no file key.
#[test]
fn a_refused_top_height_names_the_wind_shear_area_and_the_field() {
    let mut h = harness();
    h.run_steps(3);
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Select(Some(
            iaca_app::edit::Selection::WindShear(2),
        ))));
    h.run_steps(3);
    h.get_by_label("top height").focus();
    h.run_steps(2);
    press_command(&mut h, egui::Key::A);
    h.get_by_label("top height").type_text("-1");
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    let text = h
        .state()
        .message()
        .map(|(_, t)| t.to_owned())
        .unwrap_or_default();
    assert!(
        text.contains("Wind-shear area 3 · top height") && text.contains("-1"),
        "{text}"
    );
    assert!(
        text.contains("must be in [0.0, 1000.0]"),
        "the allowed range: {text}"
    );
    assert!(!text.contains("wind_shear["), "no file key: {text}");
    assert!(
        h.query_all_by_label_contains("Wind-shear area 3 · top height")
            .count()
            > 0,
        "the inspector shows it"
    );
}
