//! Drawing cheaply on a software rasteriser: the panels' backgrounds and the plots' as
//! opaque fills of the renderer's, the top view's node picture through the renderer's
//! picture pipeline, the drawing quality chosen by adapter type (or `IACA_QUALITY`), and
//! the best path's flyable track built by the colony's worker, off the UI thread.

mod common;

use egui_kittest::Harness;
use iaca_app::{AppCommand, IacaApp, Pane, ViewCommand, ViewMode};

use common::*;

/// [`common::wgpu_harness`], a few frames in.
fn drawn_harness() -> Option<Harness<'static, IacaApp>> {
    let mut h = wgpu_harness()?;
    h.run_steps(4);
    Some(h)
}

/// The panels' background is drawn (kittest clears its target to transparent black, so
/// a panel egui no longer fills would show through), in the panel colour, opaque.
#[test]
fn the_panels_background_is_one_opaque_fill_in_the_panel_colour() {
    let Some(mut h) = drawn_harness() else { return };
    let fill = h.ctx.global_style().visuals.panel_fill;
    let img = h.render().expect("render the whole app");
    let ppp = img.width() as f32 / 1500.0;
    // The left panel's margin column and the right panel's, top to bottom.
    for x in [2.0, 1497.0] {
        for y in (40..820).step_by(7) {
            let p = img.get_pixel((x * ppp) as u32, (y as f32 * ppp) as u32).0;
            assert_eq!(
                p,
                [fill.r(), fill.g(), fill.b(), 255],
                "the panel background at ({x}, {y})"
            );
        }
    }
    assert!(h.state().has_wgpu());
}

/// The top view's node picture, drawn by the renderer's picture pipeline, shows each
/// node's colour at the node's place (the right way up, not stretched).
#[test]
fn the_top_view_draws_its_node_picture_at_the_nodes() {
    let Some(mut h) = drawn_harness() else { return };
    h.state_mut()
        .push(AppCommand::View(ViewCommand::SetViewMode(ViewMode::Split)));
    h.run_steps(3);
    let tf = h.state().view.top_tf.expect("top view drawn");
    let picture = h
        .state()
        .view
        .top_texture(Pane::Main)
        .expect("the top view's picture");
    assert!(
        picture.texture.is_none(),
        "with wgpu the picture is not also an egui texture"
    );
    let image = picture.image.clone();
    let world = h.state().doc.world.clone();
    let [px, py] = world.pitch_km();
    let (nx, ny) = (world.nx() as usize, world.ny() as usize);
    let img = h.render().expect("render the whole app");
    let ppp = img.width() as f32 / 1500.0;
    let (mut same, mut total) = (0, 0);
    for j in (1..ny - 1).step_by(3) {
        for i in (1..nx - 1).step_by(3) {
            let at = tf.screen_from_km([i as f64 * px, j as f64 * py]);
            let p = img.get_pixel((at.x * ppp) as u32, (at.y * ppp) as u32).0;
            let want = image.pixels[(ny - 1 - j) * nx + i];
            total += 1;
            if [want.r(), want.g(), want.b()]
                .iter()
                .zip(p)
                .all(|(w, g)| w.abs_diff(g) <= 3)
            {
                same += 1;
            }
        }
    }
    // Markers, circles and labels cover some nodes; the rest show the picture.
    assert!(
        same * 10 >= total * 7,
        "{same} of {total} nodes show their picture colour"
    );
}

/// A software rasteriser draws at [`Quality::SOFTWARE`](iaca_render::Quality::SOFTWARE)
/// (egui's feathering off), every GPU at full quality, unless `IACA_QUALITY` says
/// otherwise; a wrong value is refused with the allowed ones.
#[test]
fn the_quality_follows_the_adapter_type_unless_the_environment_names_one() {
    use egui_wgpu::wgpu::DeviceType;
    use iaca_render::Quality;
    assert_eq!(
        iaca_app::view_quality(DeviceType::Cpu, None),
        Ok(Quality::SOFTWARE)
    );
    assert_eq!(
        iaca_app::view_quality(DeviceType::DiscreteGpu, None),
        Ok(Quality::FULL)
    );
    assert_eq!(
        iaca_app::view_quality(DeviceType::Cpu, Some(" Full ")),
        Ok(Quality::FULL)
    );
    assert_eq!(
        iaca_app::view_quality(DeviceType::IntegratedGpu, Some("software")),
        Ok(Quality::SOFTWARE)
    );
    assert_eq!(
        iaca_app::view_quality(DeviceType::Cpu, Some("")),
        Ok(Quality::SOFTWARE),
        "empty is unset"
    );
    let e = iaca_app::view_quality(DeviceType::Cpu, Some("fast")).expect_err("not a quality");
    assert!(
        e.contains("IACA_QUALITY") && e.contains("\"fast\"") && e.contains("full"),
        "{e}"
    );

    // The app applies its quality to egui's tessellation.
    let Some(h) = drawn_harness() else { return };
    let feathering = h.ctx.tessellation_options(|o| o.feathering);
    let env = std::env::var(iaca_app::QUALITY_ENV).ok();
    let adapter = iaca_render::shared_headless_device()
        .map(|(_, _, info)| info.device_type)
        .expect("an adapter");
    let quality = iaca_app::view_quality(adapter, env.as_deref()).unwrap_or(Quality::FULL);
    assert_eq!(feathering, quality.feathering, "{quality}");
}

/// The colony's worker builds the best path's track with each snapshot (the UI thread
/// only shows it); a snapshot whose best path did not change keeps the same track.
#[test]
fn the_worker_builds_the_best_paths_track() {
    let mut h = harness();
    h.run_steps(2);
    run_to_end(&mut h);
    settle(&mut h);
    let app = h.state();
    let snap = app.shown_snapshot().expect("a snapshot").clone();
    let best = snap.best.as_ref().expect("the paper run finds a path");
    let track = snap
        .track
        .as_ref()
        .expect("its track came with the snapshot");
    assert_eq!(track.nodes, best.nodes);
    assert!(std::sync::Arc::ptr_eq(&track.world, &app.doc.world));
    let shown = app.view.track(Pane::Main).expect("the shown track");
    assert!(
        std::sync::Arc::ptr_eq(shown, track),
        "the view shows the worker's track, not one built again"
    );
    let fresh = iaca_app::ShownTrack::build(&app.doc.world, &best.nodes);
    assert_eq!(fresh.track, track.track, "the same track as built here");
}
