//! The README's and the guide's screenshots, made by the app itself: the real app
//! driven headless at 1500 × 920 (the paper scenario, Run to end) and drawn by its own
//! wgpu renderer, 3D views included, into `assets/`. Ignored (it writes files):
//! `WGPU_BACKEND=vulkan cargo test --release -p iaca-app --test screenshots -- --ignored`
//! (release: the flight's status line shows the planner's time).

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use iaca::Scenario;
use iaca_app::{AppCommand, IacaApp, PresentCommand, RunCommand};

use common::*;

/// Where the pictures go: the workspace's `assets/`.
fn asset(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets")
        .join(name)
}

/// Draw the whole window and write it to `assets/NAME`.
fn save(h: &mut Harness<'static, IacaApp>, name: &str) {
    // The pointer leaves the window, so no hover shows.
    h.event(egui::Event::PointerGone);
    h.run_steps(4);
    let img = h.render().expect("render the whole app");
    assert_eq!(img.width(), 1500, "{name}: one pixel per point");
    img.save(asset(name))
        .unwrap_or_else(|e| panic!("write {name}: {e}"));
    eprintln!("wrote assets/{name}");
}

/// The real app at 1500 × 920 through wgpu, at full quality (4× MSAA, feathered
/// shapes) on any adapter, its background work waited for.
fn full_quality_harness() -> Harness<'static, IacaApp> {
    if let Err(e) = iaca_render::shared_headless_device() {
        panic!("{e}\nthe screenshots need a wgpu adapter: `mesa-vulkan-drivers libvulkan1`");
    }
    Harness::builder()
        .with_size(egui::vec2(1500.0, 920.0))
        .wgpu()
        .build_eframe(|cc| {
            IacaApp::new(cc, Scenario::paper(), None)
                .with_quality(cc, iaca_render::Quality::FULL)
                .with_blocking_background()
        })
}

#[test]
#[ignore = "writes the README's screenshots into assets/"]
fn readme_screenshots() {
    let mut h = full_quality_harness();
    h.run_steps(4);
    run_to_end(&mut h);
    settle(&mut h);
    save(&mut h, "screenshot_app.png");

    // The paper's IACA against iaca-plus, in two 3D panes.
    h.state_mut()
        .push(AppCommand::View(iaca_app::ViewCommand::SetViewMode(
            iaca_app::ViewMode::ThreeD,
        )));
    h.state_mut().push(AppCommand::Run(RunCommand::SetRival(
        iaca_app::RivalChoice::Algorithm(iaca_app::AlgorithmChoice::IacaPlus),
    )));
    h.run_steps(2);
    side_by_side_on(&mut h);
    run_both_to_end(&mut h);
    settle(&mut h);
    assert!(
        h.query_all_by_label_contains("IACA+ best").next().is_some(),
        "the rival's result shows"
    );
    save(&mut h, "screenshot_side_by_side.png");

    h.state_mut()
        .push(AppCommand::Present(PresentCommand::SetOn(true)));
    h.run_steps(4);
    save(&mut h, "screenshot_presentation.png");
}

#[test]
#[ignore = "writes the README's flight screenshot into assets/"]
fn readme_flight_screenshot() {
    let mut h = full_quality_harness();
    h.run_steps(2);
    h.state_mut()
        .push(AppCommand::File(iaca_app::FileCommand::OpenBundled(
            "moving/crossing",
        )));
    h.run_steps(3);
    settle(&mut h);
    h.state_mut().push(AppCommand::Run(RunCommand::SetAlgorithm(
        iaca_app::AlgorithmChoice::IacaPlus,
    )));
    h.run_steps(2);
    // The colony's run on the world at take-off fills the plots; then the flight.
    run_to_end(&mut h);
    settle(&mut h);
    h.state_mut()
        .push(AppCommand::View(iaca_app::ViewCommand::Fly(true)));
    h.run_steps(3);
    // 35 minutes in: the cell has drifted onto the take-off route, and the plan in
    // force goes round it.
    h.state_mut()
        .push(AppCommand::View(iaca_app::ViewCommand::SeekFlight(2100.0)));
    h.run_steps(3);
    save(&mut h, "screenshot_fly_drift.png");
}
