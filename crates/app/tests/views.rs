//! The views and panels as drawn: the 3D view through wgpu, wheel zoom, double-click, the
//! legend, the plots, the workspace switch and the left panel's layout.

mod common;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use iaca::Scenario;
use iaca_app::IacaApp;

use common::*;
use iaca_app::FileCommand;

#[test]
fn the_app_draws_its_3d_view_through_wgpu() {
    if let Err(e) = iaca_render::shared_headless_device() {
        assert!(
            !std::env::var("CI").is_ok_and(|v| v == "true" || v == "1"),
            "{e}\nCI=true: the app's 3D view needs a wgpu adapter; install the Debian packages \
             `mesa-vulkan-drivers libvulkan1` and run with WGPU_BACKEND=vulkan"
        );
        eprintln!("SKIPPED: {e}");
        return;
    }
    let mut h = Harness::builder()
        .with_size(egui::vec2(1500.0, 920.0))
        .wgpu()
        .build_eframe(|cc| IacaApp::new(cc, Scenario::paper(), None).with_blocking_background());
    h.run_steps(4);
    assert!(h.state().has_wgpu(), "the app found the wgpu render state");
    let rect = h.state().view.view3d_rect().expect("3D view laid out");
    let img = h.render().expect("render the whole app");
    let ppp = img.width() as f32 / 1500.0;
    let [gr, gg, gb] = iaca_render::GOAL_COLOR;
    let (mut goal, mut distinct) = (0, std::collections::HashSet::new());
    for y in (rect.top() * ppp) as u32..(rect.bottom() * ppp) as u32 {
        for x in (rect.left() * ppp) as u32..(rect.right() * ppp) as u32 {
            let p = img.get_pixel(x, y).0;
            if p[0].abs_diff(gr) < 12 && p[1].abs_diff(gg) < 12 && p[2].abs_diff(gb) < 12 {
                goal += 1;
            }
            distinct.insert([p[0] / 16, p[1] / 16, p[2] / 16]);
        }
    }
    assert!(
        goal > 30,
        "the goal pillar is visible in the 3D view ({goal} pixels)"
    );
    assert!(
        distinct.len() > 40,
        "the 3D view is a picture, not a blank frame ({} colours)",
        distinct.len()
    );
    // Vulkan and GL lavapipe differ in a handful of anti-aliased edge pixels.
    h.snapshot_options(
        "app_paper",
        &egui_kittest::SnapshotOptions::new().max_failed_pixels(200),
    );
}

/// Guards the wheel zoom: one notch is a steady 10 % towards the point under the mouse.
#[test]
fn wheel_notches_zoom_the_3d_view_by_ten_percent_about_the_mouse() {
    let mut h = harness();
    h.run_steps(3);
    let pos = open_ground_pos(&h);
    let (_, cam0) = view3d(&h);
    let g0 = ground_under(&h, pos).expect("ground under the mouse");
    let scenario = h.state().doc.scenario.clone();
    wheel(&mut h, pos, 5, egui::Modifiers::NONE);
    let (_, cam1) = view3d(&h);
    let ratio = cam1.distance_km / cam0.distance_km;
    assert!(
        (ratio / 0.9f32.powi(5) - 1.0).abs() < 0.01,
        "5 notches in scale the distance by {ratio}, not 0.9^5"
    );
    let g1 = ground_under(&h, pos).expect("ground under the mouse");
    assert!(
        (g1[0] - g0[0]).hypot(g1[1] - g0[1]) < 0.5,
        "the ground point under the mouse stays: {g0:?} -> {g1:?}"
    );
    wheel(&mut h, pos, -10, egui::Modifiers::NONE);
    let (_, cam2) = view3d(&h);
    let ratio = cam2.distance_km / cam1.distance_km;
    assert!(
        (ratio / 0.9f32.powi(-10) - 1.0).abs() < 0.01,
        "10 notches out scale the distance by {ratio}, not 0.9^-10"
    );
    let g2 = ground_under(&h, pos).expect("ground under the mouse");
    assert!(
        (g2[0] - g0[0]).hypot(g2[1] - g0[1]) < 0.5,
        "the ground point under the mouse stays: {g0:?} -> {g2:?}"
    );
    assert_eq!(h.state().doc.scenario, scenario, "zooming edits nothing");
}

/// Guards the double-click in the 3D view: it resets the view and selects nothing
/// (the selection stays what it was before the first click).
#[test]
fn double_click_on_a_peak_resets_the_view_and_selects_nothing() {
    let mut h = harness();
    h.run_steps(3);
    let pos = open_ground_pos(&h);
    wheel(&mut h, pos, 4, egui::Modifiers::NONE);
    assert!(h.state().state.camera.is_some(), "zoomed in");
    assert_eq!(h.state().edit.selection, None);
    let pos = peak2_pos(&h);
    h.event(egui::Event::PointerMoved(pos));
    h.step();
    // Two clicks in consecutive frames (one step apart, within the double-click delay).
    for _ in 0..2 {
        for pressed in [true, false] {
            h.input_mut().events.push(egui::Event::PointerButton {
                pos,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: Default::default(),
            });
        }
        h.step();
    }
    settle(&mut h);
    let (rect, cam) = view3d(&h);
    let home = iaca_app::probe::default_camera(h.state(), rect);
    assert_eq!(cam, home, "the double-click reset the view");
    assert_eq!(h.state().edit.selection, None, "and selected nothing");
}

/// Guards the 3D view's legend: it names every overlay both views draw (best path,
/// optimum, ant tours, dead ants, the selection) besides start, goal and threats, and
/// only while it is drawn: the optimum with its layer on, the selection while there
/// is one, the ants with theirs.
#[test]
fn the_legend_lists_every_overlay_it_draws() {
    let mut h = harness();
    h.run_steps(3);
    let has = |h: &egui_kittest::Harness<'static, iaca_app::IacaApp>, label: &str| {
        h.query_all_by_label(label).next().is_some()
    };
    for label in [
        "Start",
        "Goal",
        "Best path",
        "Ant tours",
        "Dead ants",
        "Wind-shear area",
        "Blocked / above ceiling",
    ] {
        assert!(has(&h, label), "the legend has an entry {label:?}");
    }
    assert!(!has(&h, "Optimum"), "the optimum layer is off by default");
    assert!(!has(&h, "Selection"), "nothing is selected");
    let mut layers = h.state().state.layers;
    layers.optimum = true;
    h.state_mut().push(iaca_app::AppCommand::View(
        iaca_app::ViewCommand::SetLayers(layers),
    ));
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(iaca_app::EditCommand::Select(
            Some(iaca_app::edit::Selection::Peak(1)),
        )));
    settle(&mut h);
    assert!(h.state().state.layers.optimum, "the layer is on");
    assert!(h.state().doc.optimum().is_some(), "the optimum is known");
    assert!(has(&h, "Optimum"), "the optimum layer on");
    assert!(has(&h, "Selection"), "a peak selected");
    layers.tours = false;
    h.state_mut().push(iaca_app::AppCommand::View(
        iaca_app::ViewCommand::SetLayers(layers),
    ));
    settle(&mut h);
    assert!(!has(&h, "Dead ants"), "the ants' layer off");
}

/// Guards the top bar: the 3D / Split / Top switch shows in the Colony workspace only
/// (the Experiments workspace has no views to switch).
#[test]
fn the_view_switch_shows_only_in_the_colony_workspace() {
    let mut h = harness();
    h.run_steps(2);
    assert!(h.query_by_label("Split").is_some(), "Colony: the switch");
    h.get_by_label("Experiments").click();
    h.run_steps(3);
    assert!(
        h.query_by_label("Split").is_none(),
        "Experiments: no switch"
    );
    h.get_by_role_and_label(Role::Button, "Colony").click();
    h.run_steps(3);
    assert!(h.query_by_label("Split").is_some(), "back in Colony");
}

/// Guards: the tour-length plot has readable axes: at least three labels on each after a run.
#[test]
fn the_tour_length_plot_has_several_tick_labels() {
    let mut h = harness();
    h.run_steps(2);
    run_to_end(&mut h);
    settle(&mut h);
    let (y, x) = length_plot_ticks(&h);
    eprintln!("TICKS y {y:?} x {x:?}");
    assert!(y.len() >= 3, "y tick labels: {y:?}");
    assert!(x.len() >= 3, "x tick labels: {x:?}");
}

/// Guards: before the first iteration the plots say so instead of showing empty axes.
#[test]
fn empty_plots_show_a_placeholder() {
    let mut h = harness();
    h.run_steps(2);
    assert!(
        h.query_all_by_label("No iterations yet").count() >= 2,
        "no placeholder before the first iteration"
    );
    h.get_by_label("Step").click();
    h.run_steps(1);
    settle(&mut h);
    assert_eq!(h.query_all_by_label("No iterations yet").count(), 0);
}

/// Guards: where no ant reaches the goal (the bundled infeasible scenario) the tour-length
/// plot says so instead of drawing empty axes.
#[test]
fn a_run_without_tours_says_so_in_the_length_plot() {
    let mut h = harness();
    h.run_steps(2);
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::OpenBundled(
            "infeasible",
        )));
    settle(&mut h);
    for _ in 0..3 {
        h.get_by_label("Step").click();
        h.run_steps(1);
        settle(&mut h);
    }
    assert!(h.state().iterations_done() >= 1, "iterations ran");
    assert!(
        h.query_by_label_contains("No ant has reached the goal in")
            .is_some(),
        "the plot names why it is empty"
    );
    assert_eq!(
        h.state().view.lengths_plot_rect(),
        None,
        "no empty axes are drawn"
    );
}

/// Guards: the exact optimum's line keeps room below it in the tour-length plot, never
/// on its bottom edge.
#[test]
fn the_optimum_line_is_clear_of_the_plots_edge() {
    let mut h = harness();
    h.run_steps(2);
    let mut layers = h.state().state.layers;
    layers.optimum = true;
    h.state_mut().push(iaca_app::AppCommand::View(
        iaca_app::ViewCommand::SetLayers(layers),
    ));
    run_to_end(&mut h);
    settle(&mut h);
    let o = h.state().doc.optimum_km().expect("the optimum is known");
    let tf = h
        .state()
        .view
        .lengths_plot_transform()
        .expect("the plot is drawn");
    let (bottom, top) = (tf.bounds().min()[1], tf.bounds().max()[1]);
    assert!(
        o - bottom >= 0.09 * (top - bottom),
        "the plot's bottom {bottom} km sits under the optimum {o} km with room (top {top} km)"
    );
}

/// Guards: the tour-length plot's legend sits outside the plot, never over the data.
#[test]
fn the_legend_does_not_cover_the_tour_length_plot() {
    let mut h = harness();
    h.run_steps(2);
    for _ in 0..3 {
        h.get_by_label("Step").click();
        h.run_steps(1);
        settle(&mut h);
    }
    let plot = h
        .state()
        .view
        .lengths_plot_rect()
        .expect("the plot is drawn");
    for name in ["best so far", "mean of iteration", "exact optimum"] {
        let r = h.get_by_label(name).rect();
        assert!(
            !r.intersects(plot),
            "{name} at {r:?} covers the plot {plot:?}"
        );
    }
}

/// Guards: hovering the tour-length plot shows the values under the pointer, in km.
#[test]
fn hovering_the_tour_length_plot_shows_values() {
    let mut h = harness();
    h.run_steps(2);
    for _ in 0..3 {
        h.get_by_label("Step").click();
        h.run_steps(1);
        settle(&mut h);
    }
    let plot = h
        .state()
        .view
        .lengths_plot_rect()
        .expect("the plot is drawn");
    h.hover_at(plot.center());
    h.run_steps(3);
    let texts = painted_texts(&h);
    assert!(
        texts
            .iter()
            .any(|(_, t)| t.contains("iteration ") && t.contains(" km")),
        "no values on hover: {:?}",
        texts.iter().map(|(_, t)| t).collect::<Vec<_>>()
    );
}

/// Guards: the timeline's "Latest" button shows its whole text inside the window.
#[test]
fn the_latest_button_is_not_clipped() {
    let mut h = harness();
    h.run_steps(1);
    for _ in 0..12 {
        h.get_by_label("Step").click();
        h.run_steps(1);
        settle(&mut h);
    }
    h.get_by_role_and_label(Role::Slider, "Timeline")
        .set_value_accesskit(10.0);
    h.run_steps(3);
    let r = h.get_by_label("Latest").rect();
    let need = button_width_for(&h, "Latest", false);
    assert!(r.width() + 0.5 >= need, "Latest is {r:?}, needs {need}");
    assert!(r.right() <= 1500.0, "Latest ends outside the window: {r:?}");
}

/// Guards: the parameters' reset buttons fit in the left panel, whatever the value's decimals.
#[test]
fn the_reset_buttons_fit_the_left_panel() {
    use egui_kittest::kittest::NodeT as _;
    let mut h = harness();
    h.run_steps(2);
    for (label, v) in [
        ("α  pheromone weight", 1.234),
        ("β  heuristic weight", 7.777),
        ("ρ  evaporation", 0.123),
        ("ξ  local decay", 0.987),
        ("q0  exploitation", 0.456),
    ] {
        h.get_by_role_and_label(Role::Slider, label)
            .set_value_accesskit(v);
        h.run_steps(2);
    }
    h.run_steps(2);
    let panel_right = h.get_by_label("Reset").rect().left().max(0.0).max(372.0);
    let mut seen = 0;
    for n in h.query_all_by_label_contains("paper ") {
        let Some(text) = n.accesskit_node().label() else {
            continue;
        };
        if !text.starts_with("paper ") {
            continue;
        }
        let r = n.rect();
        let need = button_width_for(&h, &text, true);
        assert!(r.width() + 0.5 >= need, "{text} is {r:?}, needs {need}");
        assert!(
            r.right() <= panel_right,
            "{text} ends outside the panel: {r:?}"
        );
        seen += 1;
    }
    assert!(seen >= 5, "only {seen} reset buttons");
}

/// The hover readout (position, node, altitudes) gives way to the right-click menu: it
/// shows over open ground, not while the menu is open, and again once the menu closed.
#[test]
fn the_hover_readout_hides_while_the_context_menu_is_open() {
    let mut h = harness();
    h.run_steps(3);
    let pos = open_ground_pos(&h);
    let readout = |h: &Harness<'static, IacaApp>| {
        painted_texts(h)
            .iter()
            .any(|(_, t)| t.contains(" · node (") && t.contains("flight altitude"))
    };
    h.event(egui::Event::PointerMoved(pos));
    h.run_steps(2);
    assert!(readout(&h), "the readout shows over open ground");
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
    assert!(
        h.query_by_label("Add a peak here").is_some(),
        "the context menu is open"
    );
    // Still over the view, beside the menu (which opens below and right of the click).
    h.event(egui::Event::PointerMoved(pos + egui::vec2(-20.0, -20.0)));
    h.run_steps(2);
    assert!(h.query_by_label("Add a peak here").is_some(), "still open");
    assert!(!readout(&h), "no readout over the open menu");
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert!(h.query_by_label("Add a peak here").is_none(), "closed");
    h.event(egui::Event::PointerMoved(pos));
    h.run_steps(2);
    assert!(readout(&h), "the readout is back");
}
