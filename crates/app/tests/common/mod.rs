//! Helpers shared by the app's UI tests: a harness over the real app (its background
//! work waited for in each frame), running to the end, settling the worker, mouse and
//! keyboard input over the views, and where the views put things on screen.

#![allow(dead_code, unused_imports)]

use std::ffi::OsString;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use iaca::Scenario;
use iaca_app::{EditCommand, FileCommand, IacaApp, PresentCommand, RunCommand};

pub fn harness() -> Harness<'static, IacaApp> {
    Harness::builder()
        .with_size(egui::vec2(1500.0, 920.0))
        .build_eframe(|cc| IacaApp::new(cc, Scenario::paper(), None).with_blocking_background())
}

/// The real app drawn by wgpu (the 3D view included), or `None` without an adapter:
/// SKIPPED, and a failure under `CI=true` naming the packages to install.
pub fn wgpu_harness() -> Option<Harness<'static, IacaApp>> {
    if let Err(e) = iaca_render::shared_headless_device() {
        assert!(
            !std::env::var("CI").is_ok_and(|v| v == "true" || v == "1"),
            "{e}\nCI=true: the app's 3D view needs a wgpu adapter; install the Debian packages \
             `mesa-vulkan-drivers libvulkan1` and run with WGPU_BACKEND=vulkan"
        );
        eprintln!("SKIPPED: {e}");
        return None;
    }
    Some(
        Harness::builder()
            .with_size(egui::vec2(1500.0, 920.0))
            .wgpu()
            .build_eframe(|cc| {
                IacaApp::new(cc, Scenario::paper(), None).with_blocking_background()
            }),
    )
}

/// Click "Run to end" and wait (bounded) until all 50 iterations are on the timeline.
pub fn run_to_end(h: &mut Harness<'static, IacaApp>) {
    h.get_by_label("Run to end").click();
    h.run_steps(1);
    let t0 = std::time::Instant::now();
    while h.state().iterations_done() < 50 {
        assert!(t0.elapsed().as_secs() < 60, "the run did not finish");
        std::thread::sleep(std::time::Duration::from_millis(20));
        settle(h);
    }
}

/// Let the worker finish what it was asked, then run frames until the UI is settled.
pub fn settle(h: &mut Harness<'static, IacaApp>) {
    h.state_mut().sync();
    h.run_steps(3);
}

/// Press at `from`, move in steps to `to`, release: a real pointer drag.
pub fn drag(h: &mut Harness<'static, IacaApp>, from: egui::Pos2, to: egui::Pos2) {
    h.event(egui::Event::PointerMoved(from));
    h.step();
    h.event(egui::Event::PointerButton {
        pos: from,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: Default::default(),
    });
    h.step();
    for k in 1..=8 {
        let p = from + (to - from) * (k as f32 / 8.0);
        h.event(egui::Event::PointerMoved(p));
        h.step();
    }
    h.event(egui::Event::PointerButton {
        pos: to,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: Default::default(),
    });
    h.step();
    settle(h);
}

/// Ctrl (Cmd) + `key`.
/// In the path field that stands in for a missing file dialog: check the file name it
/// offers, replace it with `path` and press `button`.
pub fn replace_offered_path(
    h: &mut Harness<'static, IacaApp>,
    offered: &str,
    path: &std::path::Path,
    button: &str,
) {
    let field = h.get_by_role_and_label(Role::TextInput, "Path");
    assert_eq!(field.value().as_deref(), Some(offered), "offers a name");
    field.focus();
    h.run_steps(1);
    press_command(h, egui::Key::A);
    h.event(egui::Event::Text(path.display().to_string()));
    h.run_steps(2);
    h.get_by_label(button).click();
}

pub fn press_command(h: &mut Harness<'static, IacaApp>, key: egui::Key) {
    h.event(egui::Event::Key {
        key,
        physical_key: None,
        pressed: true,
        repeat: false,
        modifiers: egui::Modifiers::COMMAND,
    });
}

/// Push an edit as the views would.
pub fn edit(h: &mut Harness<'static, IacaApp>, e: iaca_app::edit::Edit) {
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Apply(e)));
    h.run_steps(2);
}

/// The unsaved-changes prompt is up; Cancel closes it and keeps `edited`.
#[track_caller]
pub fn cancel_prompt_keeps(h: &mut Harness<'static, IacaApp>, edited: &Scenario) {
    assert!(h.state().prompting(), "unsaved changes ask first");
    assert!(
        h.query_by_label_contains("has changes that are not saved")
            .is_some()
    );
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert!(!h.state().prompting());
    assert_eq!(
        &h.state().doc.scenario,
        edited,
        "cancel keeps the edited scenario"
    );
}

pub fn blocked_nodes(app: &IacaApp) -> Vec<u32> {
    let w = &app.doc.world;
    (0..w.node_count() as u32)
        .filter(|&n| w.is_blocked(n))
        .collect()
}

/// A fake environment holding exactly `vars`, for [`iaca_app::probe::dialog_blocker_in`].
pub fn fake_env(
    vars: &'static [(&'static str, &'static str)],
) -> impl Fn(&str) -> Option<OsString> {
    move |name| {
        vars.iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| OsString::from(v))
    }
}

/// Set in the copy of the test binary that
/// [`the_no_dialog_switch_is_read_from_the_environment`] starts.
pub const CHILD_MARK: &str = "IACA_TEST_NO_DIALOG_CHILD";

/// A file as the windowing integration would hand it over.
#[derive(Debug)]
pub struct DroppedPath(pub std::path::PathBuf);

impl egui::DroppedFile for DroppedPath {
    fn path(&self) -> &std::path::Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

/// The 3D view's rect and camera (the default one until the user moved it).
pub fn view3d(h: &Harness<'static, IacaApp>) -> (egui::Rect, iaca_render::OrbitCamera) {
    let app = h.state();
    let rect = app.view.view3d_rect().expect("3D view laid out");
    let cam = app
        .state
        .camera
        .unwrap_or_else(|| iaca_app::probe::default_camera(app, rect));
    (rect, cam)
}

/// The ground point (km) under a screen position of the 3D view.
pub fn ground_under(h: &Harness<'static, IacaApp>, pos: egui::Pos2) -> Option<[f64; 2]> {
    let (rect, cam) = view3d(h);
    let app = h.state();
    iaca_app::probe::pick_ground(
        &app.doc.world,
        &cam,
        [pos.x - rect.left(), pos.y - rect.top()],
        [rect.width(), rect.height()],
        app.state.exaggeration,
    )
}

/// Pointer to `pos`, then `notches` mouse-wheel notches (positive = away from the
/// user), one frame each, as a real wheel sends them.
pub fn wheel(
    h: &mut Harness<'static, IacaApp>,
    pos: egui::Pos2,
    notches: i32,
    modifiers: egui::Modifiers,
) {
    h.event(egui::Event::PointerMoved(pos));
    h.step();
    if modifiers != egui::Modifiers::NONE {
        h.event(egui::Event::ModifiersChanged(modifiers));
        h.step();
    }
    for _ in 0..notches.abs() {
        h.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Line,
            delta: egui::vec2(0.0, notches.signum() as f32),
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Wheel,
            modifiers,
        });
        h.step();
    }
    if modifiers != egui::Modifiers::NONE {
        h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
        h.step();
    }
    settle(h);
}

/// A point of the 3D view over open ground (no object under it).
pub fn open_ground_pos(h: &Harness<'static, IacaApp>) -> egui::Pos2 {
    let (rect, _) = view3d(h);
    for (fx, fy) in [
        (0.35, 0.6),
        (0.65, 0.6),
        (0.4, 0.45),
        (0.6, 0.7),
        (0.3, 0.7),
    ] {
        let pos = rect.lerp_inside(egui::vec2(fx, fy));
        if let Some(g) = ground_under(h, pos)
            && iaca_app::probe::hit_test(h.state(), g, 1.5).is_none()
        {
            return pos;
        }
    }
    panic!("no open ground in the 3D view");
}

/// Where a ground point (km) shows in the 3D view.
pub fn screen_of(h: &Harness<'static, IacaApp>, p: [f64; 2]) -> egui::Pos2 {
    let (rect, cam) = view3d(h);
    let app = h.state();
    let z = app.doc.world.terrain().altitude_km(p[0], p[1]);
    let q = cam
        .project_km(
            [p[0], p[1], z],
            [rect.width(), rect.height()],
            app.state.exaggeration,
        )
        .expect("in front of the camera");
    egui::pos2(rect.left() + q[0], rect.top() + q[1])
}

/// A primary click at `pos` (move there, press, release).
pub fn click_at(h: &mut Harness<'static, IacaApp>, pos: egui::Pos2) {
    h.event(egui::Event::PointerMoved(pos));
    h.step();
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: Default::default(),
        });
        h.step();
    }
    settle(h);
}

/// Peak 2 (5.3 km at (60.9, 63.2)) on the screen of the 3D view, checked to be what is picked there.
pub fn peak2_pos(h: &Harness<'static, IacaApp>) -> egui::Pos2 {
    let pos = screen_of(h, h.state().doc.scenario.peaks[2].center_km);
    let g = ground_under(h, pos).expect("ground under peak 2");
    assert_eq!(
        iaca_app::probe::hit_test(h.state(), g, 1.5),
        Some(iaca_app::edit::Selection::Peak(2)),
        "peak 2 is under {pos:?}"
    );
    pos
}

/// The map's four corners (on the terrain) and the start, as the 3D view shows them,
/// each checked to lie inside the 3D pane.
#[track_caller]
pub fn assert_map_framed(h: &Harness<'static, IacaApp>, what: &str) {
    if let Err(e) = map_framed(h) {
        panic!("{what}: {e}");
    }
}

/// Whether the map's corners and the start show inside the 3D pane; else which does not.
pub fn map_framed(h: &Harness<'static, IacaApp>) -> Result<(), String> {
    let (rect, cam) = view3d(h);
    let app = h.state();
    let s = &app.doc.scenario;
    let [ex, ey] = s.space.extent_km;
    let mut points = vec![("corner", [0.0, 0.0]), ("corner", [ex, 0.0])];
    points.extend([("corner", [0.0, ey]), ("corner", [ex, ey])]);
    points.push(("start", s.mission.start_km));
    for (name, p) in points {
        let z = app.doc.world.terrain().altitude_km(p[0], p[1]);
        let q = cam
            .project_km(
                [p[0], p[1], z],
                [rect.width(), rect.height()],
                app.state.exaggeration,
            )
            .expect("in front of the camera");
        let on_screen = egui::pos2(rect.left() + q[0], rect.top() + q[1]);
        if !rect.contains(on_screen) {
            return Err(format!(
                "the {name} {p:?} shows at {on_screen:?}, outside the 3D pane {rect:?}"
            ));
        }
    }
    Ok(())
}

/// Width of `text` laid out in the button font, plus the button's padding.
pub fn button_width_for(h: &Harness<'static, IacaApp>, text: &str, small: bool) -> f32 {
    let style = h.ctx.global_style();
    let ts = if small {
        egui::TextStyle::Small
    } else {
        egui::TextStyle::Button
    };
    let font = style.text_styles[&ts].clone();
    let w = h.ctx.fonts_mut(|f| {
        f.layout_no_wrap(text.to_owned(), font, egui::Color32::WHITE)
            .size()
            .x
    });
    w + 2.0 * style.spacing.button_padding.x
}

/// Right edge of the left panel's content (its full-width progress bar).
pub fn left_content_right(h: &Harness<'static, IacaApp>) -> f32 {
    h.get_by_role(Role::ProgressIndicator).rect().right()
}

/// Every text painted last frame, with where it starts.
pub fn painted_texts(h: &Harness<'static, IacaApp>) -> Vec<(egui::Pos2, String)> {
    fn walk(s: &egui::Shape, out: &mut Vec<(egui::Pos2, String)>) {
        match s {
            egui::Shape::Text(t) => out.push((t.pos, t.galley.text().to_owned())),
            egui::Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for c in &h.output().shapes {
        walk(&c.shape, &mut out);
    }
    out
}

/// The tour-length plot's tick labels: (y labels, x labels).
pub fn length_plot_ticks(h: &Harness<'static, IacaApp>) -> (Vec<String>, Vec<String>) {
    let top = h.get_by_label("Tour length per iteration").rect();
    let bottom = h.get_by_label("Ants reaching the goal").rect().top();
    let nums: Vec<(egui::Pos2, String)> = painted_texts(h)
        .into_iter()
        .filter(|(p, t)| {
            p.y > top.bottom()
                && p.y < bottom
                && p.x >= top.left() - 2.0
                && t.trim().replace('−', "-").parse::<f64>().is_ok()
        })
        .collect();
    let x_row = nums.iter().map(|(p, _)| p.y).fold(f32::MIN, f32::max);
    let (x, y): (Vec<_>, Vec<_>) = nums
        .into_iter()
        .partition(|(p, _)| (p.y - x_row).abs() < 1.0);
    (
        y.into_iter().map(|(_, t)| t).collect(),
        x.into_iter().map(|(_, t)| t).collect(),
    )
}

/// Whether `v` is written with at most two decimals (a multiple of 0.01 as Rust and TOML print it).
pub fn is_cents(v: f64) -> bool {
    format!("{v}")
        .split('.')
        .nth(1)
        .is_none_or(|d| d.len() <= 2)
}

/// Numbers in `toml` written with more than four decimals (such as `12.222222222222223`).
pub fn long_decimals(toml: &str) -> Vec<String> {
    toml.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
        .filter(|t| t.split('.').nth(1).is_some_and(|d| d.len() > 4))
        .map(str::to_owned)
        .collect()
}

/// A primary click at `pos` with `modifiers` held (e.g. Shift).
pub fn click_with(h: &mut Harness<'static, IacaApp>, pos: egui::Pos2, modifiers: egui::Modifiers) {
    h.event(egui::Event::PointerMoved(pos));
    h.event(egui::Event::ModifiersChanged(modifiers));
    h.step();
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers,
        });
        h.step();
    }
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    h.step();
    settle(h);
}

/// Whether the last frame asked the window to go full screen (`Some(true)`) or back (`Some(false)`).
pub fn fullscreen_command(h: &Harness<'static, IacaApp>) -> Option<bool> {
    h.output()
        .viewport_output
        .get(&egui::ViewportId::ROOT)
        .and_then(|v| {
            v.commands.iter().rev().find_map(|c| match c {
                egui::ViewportCommand::Fullscreen(on) => Some(*on),
                _ => None,
            })
        })
}

/// Run frames until the recording thread is done (bounded), then one more to collect it.
pub fn finish_recording(h: &mut Harness<'static, IacaApp>) {
    h.state()
        .wait_recording(std::time::Duration::from_secs(120))
        .expect("recording ends");
    h.run_steps(2);
    assert!(!h.state().recording(), "the job was collected");
}

/// The app's last message; `None` (SKIPPED) when there is no GPU adapter outside CI.
pub fn recorded_message(h: &Harness<'static, IacaApp>) -> Option<String> {
    let text = h
        .state()
        .message()
        .map(|(_, t)| t.to_owned())
        .unwrap_or_default();
    if text.contains("no wgpu adapter") {
        assert!(
            std::env::var("CI").map_or(true, |v| v != "true"),
            "{text}\nCI=true: recording needs a wgpu adapter: install mesa-vulkan-drivers libvulkan1"
        );
        eprintln!("SKIPPED (no GPU adapter): {text}");
        return None;
    }
    Some(text)
}

/// The screen bounding box of the map (the terrain surface sampled on a 41 × 41 grid) in the 3D view.
pub fn map_bbox_3d(h: &Harness<'static, IacaApp>) -> egui::Rect {
    let (rect, cam) = view3d(h);
    map_bbox_in(h, &cam, [rect.width(), rect.height()]).translate(rect.min.to_vec2())
}

/// The map's bounding box on a picture of `size_px` seen by `cam` (picture coordinates).
pub fn map_bbox_in(
    h: &Harness<'static, IacaApp>,
    cam: &iaca_render::OrbitCamera,
    size_px: [f32; 2],
) -> egui::Rect {
    let app = h.state();
    let [ex, ey] = app.doc.scenario.space.extent_km;
    let mut bb = egui::Rect::NOTHING;
    for a in 0..=40 {
        for b in 0..=40 {
            let p = [ex * f64::from(a) / 40.0, ey * f64::from(b) / 40.0];
            let z = app.doc.world.terrain().altitude_km(p[0], p[1]);
            let q = cam
                .project_km([p[0], p[1], z], size_px, app.state.exaggeration)
                .expect("in front of the camera");
            bb.extend_with(egui::pos2(q[0], q[1]));
        }
    }
    bb
}

/// Where a point (km, z = altitude) shows in the 3D view.
pub fn screen_of_3d(h: &Harness<'static, IacaApp>, p: [f64; 3]) -> egui::Pos2 {
    let (rect, cam) = view3d(h);
    let q = cam
        .project_km(
            p,
            [rect.width(), rect.height()],
            h.state().state.exaggeration,
        )
        .expect("in front of the camera");
    egui::pos2(rect.left() + q[0], rect.top() + q[1])
}

/// The paper scenario on a `n × n` grid, written to a file in `dir`.
pub fn paper_on_grid(dir: &std::path::Path, n: usize) -> std::path::PathBuf {
    let path = dir.join(format!("paper-{n}.toml"));
    let text =
        iaca::scenario::PAPER_TOML.replacen("grid = [50, 50]", &format!("grid = [{n}, {n}]"), 1);
    assert!(text.contains(&format!("grid = [{n}, {n}]")));
    std::fs::write(&path, text).expect("write");
    path
}

/// Turn side by side on from the controls and let the rival start.
pub fn side_by_side_on(h: &mut Harness<'static, IacaApp>) {
    h.get_by_label("Side by side").click();
    h.run_steps(2);
    settle(h);
    assert!(h.state().rival.on(), "side by side is on");
}

/// Run to the end and wait (bounded) for the rival's 50 iterations too.
pub fn run_both_to_end(h: &mut Harness<'static, IacaApp>) {
    run_to_end(h);
    let t0 = std::time::Instant::now();
    while h
        .state()
        .rival
        .run()
        .is_some_and(|r| r.iterations_done() < 50)
    {
        assert!(t0.elapsed().as_secs() < 60, "the rival did not finish");
        std::thread::sleep(std::time::Duration::from_millis(20));
        settle(h);
    }
}

/// Whether the map's box, as the 3D view shows it, lies inside the pane and clear of the legend.
pub fn assert_clear_of_legend(h: &Harness<'static, IacaApp>, what: &str) {
    let (rect, _) = view3d(h);
    let bb = map_bbox_3d(h);
    let legend = iaca_app::probe::legend_rect(h.state(), rect, iaca_app::Pane::Main);
    assert!(
        rect.contains_rect(bb),
        "{what}: the map {bb:?} is cut by {rect:?}"
    );
    assert!(
        !bb.intersects(legend),
        "{what}: the map {bb:?} runs under the legend {legend:?}"
    );
}

/// The height labels painted in the 3D view ("1.50 km" next to a handle).
pub fn height_labels_3d(h: &Harness<'static, IacaApp>) -> Vec<String> {
    let (rect, _) = view3d(h);
    let s = &h.state().doc.scenario;
    let heights: Vec<String> = s
        .peaks
        .iter()
        .map(|p| p.height_km)
        .chain(s.wind_shears.iter().map(|w| w.height_km))
        .map(iaca_app::format::km)
        .collect();
    painted_texts(h)
        .into_iter()
        .filter(|(p, t)| rect.contains(*p) && heights.contains(t))
        .map(|(_, t)| t)
        .collect()
}

/// The paper scenario on a `n` × `n` grid.
pub fn paper_scenario_on_grid(n: u32) -> Scenario {
    let mut s = Scenario::paper();
    s.space.grid = [n, n];
    s
}
