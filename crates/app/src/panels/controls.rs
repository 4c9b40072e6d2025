//! The left panel: the scenario, the run controls (play, pause, step, speed, algorithm,
//! seed), side by side, the parameters, the layers and the help, top to bottom, and the
//! inspector in a place of its own at the bottom.

use egui::{RichText, Ui};

use super::help::help_ui;
use super::layers::layers_ui;
use super::params::params_ui;
use super::scenario::scenario_ui;
use crate::command::RunCommand;
use crate::widgets::heading_ui;
use crate::{AlgorithmChoice, AppCommand, CommandSink, IacaApp, Speed};

/// The inspector's largest height at the bottom of the left panel, points: a peak's
/// five fields, its node, the Delete button and a two-line message (more scrolls).
pub const INSPECTOR_MAX_HEIGHT: f32 = 250.0;

/// Left panel: run controls, parameters, layers; the inspector in a place of its own
/// at the bottom.
pub fn controls_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    egui::Panel::left("controls")
        .exact_size(372.0)
        .resizable(false)
        .show(ui, |ui| {
            // The inspector and its messages keep a place of their own at the bottom,
            // so that a selection or an error appearing never moves the controls.
            // It grows upwards over the sections' scroll area, which keeps its top.
            egui::Panel::bottom("inspector-area")
                .resizable(false)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .id_salt("inspector-scroll")
                        .max_height(INSPECTOR_MAX_HEIGHT)
                        .show(ui, |ui| super::inspector::inspector_ui(app, sink, ui));
                });
            egui::ScrollArea::vertical().show(ui, |ui| {
                scenario_ui(app, sink, ui);
                ui.separator();
                run_controls_ui(app, sink, ui);
                ui.separator();
                super::compare::compare_ui(app, sink, ui);
                ui.separator();
                params_ui(app, sink, ui);
                ui.separator();
                layers_ui(app, sink, ui);
                ui.separator();
                help_ui(app, sink, ui);
            });
        });
}

fn run_controls_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    heading_ui(ui, "Colony");
    let total = app.engine_params().iterations;
    let done = app.iterations_done();
    ui.label(
        RichText::new(format!("Iteration {done} / {total}"))
            .size(20.0)
            .strong(),
    );
    ui.add(egui::ProgressBar::new(done as f32 / total.max(1) as f32).desired_height(6.0));
    ui.horizontal(|ui| {
        if app.run.playing {
            if ui.button("Pause").on_hover_text("Pause (Space)").clicked() {
                sink.push(AppCommand::Run(RunCommand::Pause));
            }
        } else if ui
            .button("Play")
            .on_hover_text(if app.run.finished {
                "The run has finished: start a new run and play it (Space)"
            } else {
                "Run the colony iteration by iteration (Space)"
            })
            .clicked()
        {
            sink.push(AppCommand::Run(RunCommand::Play));
        }
        if ui
            .add_enabled(!app.run.finished, egui::Button::new("Step"))
            .on_hover_text("One iteration")
            .clicked()
        {
            sink.push(AppCommand::Run(RunCommand::Step));
        }
        if ui
            .add_enabled(!app.run.finished, egui::Button::new("Run to end"))
            .clicked()
        {
            sink.push(AppCommand::Run(RunCommand::RunToEnd));
        }
        if ui
            .button("Reset")
            .on_hover_text("Start a new run (same seed)")
            .clicked()
        {
            sink.push(AppCommand::Run(RunCommand::Reset));
        }
    });
    if ui.input(|i| i.key_pressed(egui::Key::Space)) && !ui.ctx().egui_wants_keyboard_input() {
        sink.push(if app.run.playing {
            AppCommand::Run(RunCommand::Pause)
        } else {
            AppCommand::Run(RunCommand::Play)
        });
    }
    egui::Grid::new("run-grid")
        .num_columns(2)
        .spacing([10.0, 6.0])
        .show(ui, |ui| {
            let label = ui.label("Speed");
            ui.horizontal(|ui| {
                let (mut ips, mut max) = (app.state.speed_ips, app.state.max_speed);
                let r = ui
                    .add_enabled(
                        !max,
                        egui::Slider::new(&mut ips, 0.5..=30.0)
                            .logarithmic(true)
                            .suffix(" it/s"),
                    )
                    .labelled_by(label.id);
                let m = ui.checkbox(&mut max, "max");
                if r.changed() || m.changed() {
                    sink.push(AppCommand::Run(RunCommand::SetSpeed(if max {
                        Speed::Max { kept_ips: ips }
                    } else {
                        Speed::IterationsPerSecond(ips)
                    })));
                }
            });
            ui.end_row();
            let label = ui.label("Algorithm");
            let mut alg = app.state.algorithm;
            let combo = egui::ComboBox::from_id_salt("algorithm")
                .selected_text(alg.label())
                .show_ui(ui, |ui| {
                    for a in AlgorithmChoice::ALL {
                        ui.selectable_value(&mut alg, a, a.label());
                    }
                });
            let _ = combo.response.labelled_by(label.id);
            if alg != app.state.algorithm {
                sink.push(AppCommand::Run(RunCommand::SetAlgorithm(alg)));
            }
            ui.end_row();
            let label = ui.label("Seed");
            ui.horizontal(|ui| {
                let mut seed = app.state.seed;
                let r = ui
                    .add(egui::DragValue::new(&mut seed))
                    .labelled_by(label.id);
                if r.on_hover_text("Changing the seed restarts the run")
                    .changed()
                {
                    sink.push(AppCommand::Run(RunCommand::SetSeed(seed)));
                }
                if ui
                    .small_button("Random")
                    .on_hover_text("A new random seed (restarts the run)")
                    .clicked()
                {
                    sink.push(AppCommand::Run(RunCommand::SetSeed(random_seed(seed))));
                }
            });
            ui.end_row();
        });
}

/// A random seed below 2³², other than `current`, from the standard library's per-process
/// random hash keys.
fn random_seed(current: u64) -> u64 {
    use std::hash::{BuildHasher as _, Hasher as _};
    let mut k = 0u64;
    loop {
        let mut h = std::collections::hash_map::RandomState::new().build_hasher();
        h.write_u64(k);
        let seed = h.finish() >> 32;
        if seed != current {
            return seed;
        }
        k += 1;
    }
}
