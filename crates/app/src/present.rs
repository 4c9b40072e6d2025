//! Presentation mode (F11): full screen, every panel hidden, the 3D view filling the
//! window without the editor's handles, selection and hover readouts, and a small
//! overlay (iteration, best length and gap, the algorithm with its key parameters and
//! the playback speed, a replay slider over the iterations, the last message,
//! Play/Pause, Step, auto-orbit). Esc or F11 again leaves. Not persisted: the app never
//! starts in it.

use crate::command::{PresentCommand, RunCommand};
use egui::{Color32, RichText, Ui};

use super::{AppCommand, CommandSink, IacaApp, view3d};
use iaca_render::OrbitCamera;

/// Auto-orbit speed: degrees of yaw per second.
pub const ORBIT_DEG_PER_S: f32 = 6.0;

/// The longest time step one frame may orbit by (a frame after a long idle does not jump).
const MAX_ORBIT_DT_S: f32 = 0.25;

/// Presentation-mode UI state (kept in the app, never saved).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Presentation {
    /// Presentation mode is on.
    pub on: bool,
    /// The camera turns slowly around its target.
    pub auto_orbit: bool,
    /// The last full-screen state asked of the window (`None`: never asked).
    pub fullscreen_requested: Option<bool>,
}

/// Turn `cam` around its target by the auto-orbit speed over `dt_s` seconds.
pub fn orbit_step(cam: &mut OrbitCamera, dt_s: f32) {
    let dt = dt_s.clamp(0.0, MAX_ORBIT_DT_S);
    let yaw = cam.yaw_rad + ORBIT_DEG_PER_S.to_radians() * dt;
    // Keep the angle in (-π, π] as the camera's own orbit does.
    let mut a = yaw.rem_euclid(std::f32::consts::TAU);
    if a > std::f32::consts::PI {
        a -= std::f32::consts::TAU;
    }
    cam.yaw_rad = a;
}

/// One auto-orbit step of `cam` in the 3D pane `rect`, refitted at its new heading
/// (looking the same way, clear of the legend) so that the whole map and both
/// pillars stay in the frame all the way round.
pub fn orbit_framed(app: &IacaApp, rect: egui::Rect, cam: OrbitCamera, dt_s: f32) -> OrbitCamera {
    let mut cam = cam;
    orbit_step(&mut cam, dt_s);
    view3d::fitted_clear_of_legend(app, rect, cam)
}

/// F11 toggles presentation mode; Esc leaves it (and is consumed then).
pub fn shortcuts(present: &Presentation, sink: &mut CommandSink, ctx: &egui::Context) {
    use egui::{Key, Modifiers};
    if ctx.input_mut(|i| i.consume_key(Modifiers::NONE, Key::F11)) {
        sink.push(AppCommand::Present(PresentCommand::SetOn(!present.on)));
    } else if present.on && ctx.input_mut(|i| i.consume_key(Modifiers::NONE, Key::Escape)) {
        sink.push(AppCommand::Present(PresentCommand::SetOn(false)));
    }
}

/// Enter or leave presentation mode (the handler of [`PresentCommand::SetOn`]).
pub fn set(app: &mut IacaApp, ctx: &egui::Context, on: bool) {
    app.present.on = on;
    ctx.send_viewport_cmd(egui::ViewportCommand::Fullscreen(on));
    app.present.fullscreen_requested = Some(on);
    if !on {
        app.present.auto_orbit = false;
    }
}

/// Turn the camera by this frame's share of the auto-orbit, when it is on (the app
/// calls it before drawing: it is time passing, not a panel).
pub fn advance_orbit(app: &mut IacaApp, ctx: &egui::Context) {
    if app.present.auto_orbit {
        let rect = app.view.view3d_rect.unwrap_or_else(|| ctx.content_rect());
        let cam = app.state.camera.unwrap_or_else(|| {
            OrbitCamera::default_fitted(&app.doc.world, [rect.width(), rect.height()])
        });
        app.state.camera = Some(orbit_framed(app, rect, cam, ctx.input(|i| i.stable_dt)));
        ctx.request_repaint();
    }
}

/// The whole window in presentation mode: the 3D view (side by side, both panes) and
/// the overlay; returns where the colony's 3D view was drawn.
pub fn presentation_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) -> egui::Rect {
    let ctx = ui.ctx().clone();
    let rect = egui::CentralPanel::default()
        .frame(egui::Frame::new())
        .show(ui, |ui| {
            let rect = ui.available_rect_before_wrap();
            // Side by side: both colonies' 3D views, one camera.
            let panes = crate::panes::layout(rect, crate::ViewMode::ThreeD, app.rival.on());
            let mut main = rect;
            for (pane, r3, _) in panes {
                if let Some(r) = r3 {
                    view3d::view3d_ui(app, sink, ui, r, pane);
                    if pane == crate::Pane::Main {
                        main = r;
                    }
                }
            }
            main
        })
        .inner;
    overlay_ui(app, sink, &ctx);
    rect
}

/// "Best … km · gap …" as the status line says it (or why there is none).
pub fn best_text(app: &IacaApp) -> String {
    best_text_of(
        app,
        app.shown_snapshot()
            .and_then(|s| s.best.as_ref())
            .map(|b| b.length_km),
    )
}

/// [`best_text`] of a best length `best` (an iteration's, e.g. a GIF frame's).
pub fn best_text_of(app: &IacaApp, best: Option<f64>) -> String {
    let computing = app.doc.optimum_computing();
    match (best, app.doc.optimum_km()) {
        (Some(b), Some(o)) => format!(
            "Best {b_km} · gap {}",
            crate::format::signed_percent((b - o) / o * 100.0),
            b_km = crate::format::km(b)
        ),
        (Some(b), None) if computing => format!(
            "Best {b_km} · optimum: computing…",
            b_km = crate::format::km(b)
        ),
        (None, None) if computing => "No path yet · optimum: computing…".to_owned(),
        (Some(b), None) if app.doc.optimum_found().is_none() => {
            format!("Best {b_km} · optimum unknown", b_km = crate::format::km(b))
        }
        (Some(b), None) => format!("Best {b_km}", b_km = crate::format::km(b)),
        (None, Some(o)) => format!("No path yet · optimum {o_km}", o_km = crate::format::km(o)),
        (None, None) if app.doc.optimum_found().is_none() => {
            "No path yet · optimum unknown".to_owned()
        }
        (None, None) => "No feasible path exists".to_owned(),
    }
}

/// "IACA (paper) · α 2.5 · β 1.5 · ρ 0.3 · ξ 0.3 · q0 0.8 · 20 ants · 4.0 it/s": what
/// runs, with the parameters the paper varies and the playback speed.
pub fn run_text(app: &IacaApp) -> String {
    let p = app.engine_params();
    let speed = if app.state.max_speed {
        "full speed".to_owned()
    } else {
        crate::format::speed(f64::from(app.state.speed_ips))
    };
    format!(
        "{} · {} · {} ants · {speed}",
        app.state.algorithm.label(),
        crate::format::key_params(p),
        p.ants,
    )
}

fn overlay_ui(app: &IacaApp, sink: &mut CommandSink, ctx: &egui::Context) {
    egui::Area::new(egui::Id::unique("presentation overlay"))
        .anchor(egui::Align2::LEFT_BOTTOM, egui::vec2(16.0, -16.0))
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style())
                .fill(Color32::from_black_alpha(170))
                .inner_margin(10.0)
                .show(ui, |ui| overlay_contents_ui(app, sink, ui));
        });
}

fn overlay_contents_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    let total = app.engine_params().iterations;
    let done = app.iterations_done();
    ui.label(
        RichText::new(format!("Iteration {done} / {total}"))
            .size(20.0)
            .strong()
            .color(Color32::WHITE),
    );
    ui.label(
        RichText::new(best_text(app))
            .size(16.0)
            .color(crate::widgets::palette::BEST),
    );
    ui.label(
        RichText::new(run_text(app))
            .size(14.0)
            .color(Color32::from_gray(215)),
    );
    // Side by side: the rival's result under the colony's.
    if let Some(text) = app
        .shown_snapshot()
        .and_then(|snap| super::rival::rival_text(app, snap))
    {
        ui.label(
            RichText::new(text)
                .size(16.0)
                .color(crate::rival::colors(app)[1]),
        );
    }
    ui.horizontal(|ui| {
        if app.run.playing {
            if ui.button("Pause").on_hover_text("Pause (Space)").clicked() {
                sink.push(AppCommand::Run(RunCommand::Pause));
            }
        } else if ui.button("Play").on_hover_text("Play (Space)").clicked() {
            sink.push(AppCommand::Run(RunCommand::Play));
        }
        if ui
            .add_enabled(!app.run.finished, egui::Button::new("Step"))
            .clicked()
        {
            sink.push(AppCommand::Run(RunCommand::Step));
        }
        crate::panels::fly_button_ui(app, sink, ui);
        let mut orbit = app.present.auto_orbit;
        if ui
            .checkbox(&mut orbit, "Auto-orbit")
            .on_hover_text(format!("Turn the camera {ORBIT_DEG_PER_S}°/s"))
            .changed()
        {
            sink.push(AppCommand::Present(PresentCommand::SetAutoOrbit(orbit)));
        }
        if ui
            .button("Exit")
            .on_hover_text("Leave (Esc or F11)")
            .clicked()
        {
            sink.push(AppCommand::Present(PresentCommand::SetOn(false)));
        }
    });
    if let Some(text) = crate::fly::status_text(app) {
        ui.label(
            RichText::new(text)
                .size(16.0)
                .strong()
                .color(iaca_render::palette::AIRCRAFT),
        );
    }
    // The timeline: any iteration of the run so far, as the bottom bar's slider.
    ui.horizontal(|ui| {
        let label = ui.label(RichText::new("Replay").color(Color32::WHITE));
        ui.spacing_mut().slider_width = 260.0;
        crate::widgets::timeline_slider(app, sink, ui, label.id);
    });
    if let Some((kind, text)) = app.message() {
        ui.label(RichText::new(text).size(13.0).color(kind.color()));
    }
    if ui.input(|i| i.key_pressed(egui::Key::Space)) && !ui.ctx().egui_wants_keyboard_input() {
        sink.push(if app.run.playing {
            AppCommand::Run(RunCommand::Pause)
        } else {
            AppCommand::Run(RunCommand::Play)
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use iaca::Scenario;

    /// The auto-orbit step turns 6°/s of yaw, stays in (-π, π] and ignores long idle gaps.
    #[test]
    fn orbit_step_turns_six_degrees_a_second() {
        let world = iaca::World::new(&Scenario::paper()).expect("world");
        let mut cam = iaca_render::OrbitCamera::default_for(&world);
        cam.yaw_rad = 0.0;
        orbit_step(&mut cam, 0.25);
        assert!((cam.yaw_rad.to_degrees() - 1.5).abs() < 1e-4);
        orbit_step(&mut cam, 60.0);
        assert!(
            (cam.yaw_rad.to_degrees() - 3.0).abs() < 1e-4,
            "one frame at most 0.25 s"
        );
        cam.yaw_rad = std::f32::consts::PI - 0.001;
        orbit_step(&mut cam, 0.25);
        assert!(
            cam.yaw_rad < 0.0 && cam.yaw_rad > -std::f32::consts::PI,
            "wrapped"
        );
    }
}
