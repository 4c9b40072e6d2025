//! The layers section: what is drawn over the terrain, and the 3D view's vertical
//! exaggeration.

use egui::{RichText, Ui};

use crate::command::ViewCommand;
use crate::widgets::heading_ui;
use crate::{AppCommand, CommandSink, IacaApp};

pub(super) fn layers_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    heading_ui(ui, "View");
    let mut layers = app.state.layers;
    let l = &mut layers;
    egui::Grid::new("layers").num_columns(2).show(ui, |ui| {
        ui.checkbox(&mut l.heatmap, "Pheromone heatmap");
        ui.checkbox(&mut l.tours, "Ant tours");
        ui.end_row();
        ui.checkbox(&mut l.best, "Best path");
        ui.checkbox(&mut l.optimum, "Exact optimum");
        ui.end_row();
        ui.checkbox(&mut l.cylinders, "Wind shear");
        ui.checkbox(&mut l.blocked, "Blocked nodes");
        ui.end_row();
        ui.checkbox(&mut l.animate_ants, "Animate ants");
        ui.checkbox(&mut l.track, "Flyable track").on_hover_text(
            "The track a fixed-wing flies for the best path: legs joined by arcs of the \
             minimum turn radius, climbing and diving within the limits",
        );
        ui.end_row();
    });
    ui.checkbox(&mut l.ghost, "Ghost of the previous run")
        .on_hover_text(
            "After a parameter, algorithm or seed change, the previous best path stays, faint",
        );
    if layers != app.state.layers {
        sink.push(AppCommand::View(ViewCommand::SetLayers(layers)));
    }
    ui.horizontal(|ui| {
        let label = ui.label("Vertical exaggeration");
        let mut x = app.state.exaggeration;
        if ui
            .add(
                egui::Slider::new(&mut x, 1.0..=20.0)
                    .custom_formatter(|v, _| crate::format::factor_value(v))
                    .suffix("×"),
            )
            .labelled_by(label.id)
            .changed()
        {
            sink.push(AppCommand::View(ViewCommand::SetExaggeration(x)));
        }
    });
    ui.horizontal(|ui| {
        if ui.button("Top-down").clicked() {
            sink.push(AppCommand::View(ViewCommand::CameraTopDown));
        }
        if ui.button("Reset view").clicked() {
            sink.push(AppCommand::View(ViewCommand::CameraReset));
        }
        ui.menu_button("More views", |ui| {
            for preset in crate::camera_presets::CameraPreset::ALL {
                if ui.button(preset.label()).clicked() {
                    sink.push(AppCommand::View(ViewCommand::CameraPreset(preset)));
                    ui.close();
                }
            }
            ui.separator();
            let mut follow = app.following_path();
            if ui
                .checkbox(&mut follow, "Follow the best path")
                .on_hover_text(
                    "A chase camera flies along the best path, start to goal, until you move the view",
                )
                .changed()
            {
                sink.push(AppCommand::View(ViewCommand::FollowPath(follow)));
                ui.close();
            }
        });
        fly_button_ui(app, sink, ui);
    });
    // Over drifting cells the replanning switch joins the chase camera, and the time
    // scale takes a row of its own.
    let drifting = crate::drift::drifts(&app.doc.scenario);
    ui.horizontal(|ui| {
        let mut chase = app.flight().map_or(app.state.fly_chase, |f| f.chase);
        if ui
            .checkbox(&mut chase, "Chase camera")
            .on_hover_text(
                "While flying, the camera follows behind the aircraft until you move the view",
            )
            .changed()
        {
            sink.push(AppCommand::View(ViewCommand::SetFlyChase(chase)));
        }
        if drifting {
            let mut replan = app.state.fly_replan;
            if ui
                .checkbox(&mut replan, "Replan in flight")
                .on_hover_text(
                    "The wind-shear cells drift: Fly replans every 30 s of flight and when a \
                     cell is predicted on the plan (off: the first plan is flown as it is)",
                )
                .changed()
            {
                sink.push(AppCommand::View(ViewCommand::SetFlyReplan(replan)));
            }
        } else {
            time_scale_ui(app, sink, ui);
        }
    });
    if drifting {
        ui.horizontal(|ui| time_scale_ui(app, sink, ui));
    }
    ui.label(
        RichText::new("3D: drag to orbit, right/middle drag to pan, wheel to zoom.")
            .weak()
            .small(),
    );
}

/// The flight's time scale: seconds of flight per second.
fn time_scale_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    let label = ui.label("Time scale");
    let mut x = app.state.fly_time_scale;
    if ui
        .add(
            egui::Slider::new(&mut x, crate::fly::TIME_SCALE_RANGE)
                .logarithmic(true)
                .fixed_decimals(0)
                .prefix("×"),
        )
        .labelled_by(label.id)
        .on_hover_text("Seconds of flight per second while flying")
        .changed()
    {
        sink.push(AppCommand::View(ViewCommand::SetFlyTimeScale(x)));
    }
}

/// *Fly*: plays the shown best path's track (again: ends the flight); greyed out until
/// there is a track. The View section and presentation mode's overlay both show it.
pub(crate) fn fly_button_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    let flying = app.flight().is_some() || app.planning_flight();
    let r = ui
        .add_enabled(
            flying || crate::fly::can_fly(app),
            egui::Button::new("Fly").selected(flying),
        )
        .on_hover_text(if flying {
            "End the flight (Esc)"
        } else if crate::drift::drifts(&app.doc.scenario) {
            "The cells drift: the algorithm plans the flight, replanning in flight, and an \
             aircraft flies it at its airspeed, time-scaled"
        } else {
            "An aircraft flies the best path's track at its airspeed, time-scaled"
        })
        .on_disabled_hover_text(if app.planning_flight() {
            "Planning the flight…"
        } else {
            "Run the colony first: there is no best path to fly"
        });
    if r.clicked() {
        sink.push(AppCommand::View(ViewCommand::Fly(!flying)));
    }
}
