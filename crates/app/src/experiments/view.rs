//! Drawing the Experiments workspace: the workspace switch, Table 1 (setup, progress,
//! the table, box plots of the lengths, success rate per iteration) and the sweep
//! (setup, progress, a line plot for one key, a heatmap for two, export). Like every
//! panel, these read `&IacaApp` and push commands.

use egui::{Color32, RichText, Ui};
use iaca::Algorithm;
use iaca::keys::Key;
use iaca::stats::{Statistic, percent_longer};
use iaca::sweep::PointRecord;

use super::{ExperimentCommand as E, JobState, Tab, Workspace};
use crate::{AppCommand, CommandSink, IacaApp, files};
use iaca_render::palette;

mod sweep;
mod table;

use sweep::sweep_ui;
use table::table_ui;
fn push(sink: &mut CommandSink, c: E) {
    sink.push(AppCommand::Experiment(c));
}

/// An algorithm's colour in the plots: the engine table's, as in the CLI's figures.
pub fn color_of(a: Algorithm) -> Color32 {
    let [r, g, b] = a.color_srgb();
    Color32::from_rgb(r, g, b)
}

/// An algorithm named as a file names it (`aca`), by its legend label (`ACA`), or as
/// written when no algorithm has that name.
pub fn algorithm_label_of(name: &str) -> String {
    name.parse::<Algorithm>()
        .map_or_else(|_| name.to_owned(), |a| a.short_label().to_owned())
}

/// A key as the colony panel names it, with its unit: `α  pheromone weight`,
/// `Max turn (°)`.
pub fn key_title(k: Key) -> String {
    match k.unit() {
        "" => k.label().to_owned(),
        unit => format!("{} ({unit})", k.label()),
    }
}

/// A key named as a file names it (`colony.alpha`), as [`key_title`] does, or as
/// written when no key has that path.
pub fn key_title_of(path: &str) -> String {
    path.parse::<Key>()
        .map_or_else(|_| path.to_owned(), key_title)
}

/// A number as the experiments write it: ten significant digits at most, so that
/// a value of a `START:STOP:COUNT` range shows as `0.3`, not `0.30000000000000004`.
pub fn number_text(v: f64) -> String {
    let rounded: f64 = format!("{v:.9e}").parse().unwrap_or(v);
    format!("{rounded}")
}

/// The keys and values of a point as the colony panel names them:
/// `α  pheromone weight = 3, Max turn (°) = 90°`.
pub fn set_text(p: &PointRecord) -> String {
    p.set
        .iter()
        .map(|(k, v)| format!("{} = {}", key_title_of(k), value_text(k, *v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A value of the key at `path` with its unit: `90°`, `0.5 km`, `3`.
pub fn value_text(path: &str, v: f64) -> String {
    match path.parse::<Key>().map(Key::unit) {
        Ok("°") => format!("{}°", number_text(v)),
        Ok("") | Err(_) => number_text(v),
        Ok(unit) => format!("{} {unit}", number_text(v)),
    }
}

fn km(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_owned(), |v| format!("{v:.2}"))
}

fn gap(mean: Option<f64>, opt: Option<f64>) -> String {
    match (mean, opt) {
        (Some(m), Some(o)) => {
            let g = percent_longer(m, o);
            format!("{:+.2} %", if g.abs() < 5e-3 { 0.0 } else { g })
        }
        _ => "—".into(),
    }
}

/// The top bar's switch between the colony and the experiments.
pub fn workspace_switch_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    let ex = &app.experiments;
    let mut w = ex.workspace;
    ui.selectable_value(&mut w, Workspace::Colony, "Colony");
    ui.selectable_value(&mut w, Workspace::Experiments, "Experiments");
    if w != ex.workspace {
        push(sink, E::SetWorkspace(w));
    }
    if ex.running() {
        ui.spinner();
    }
}

/// The central area of the Experiments workspace; returns where the sweep's points were drawn.
pub fn central_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) -> Vec<(usize, egui::Pos2)> {
    egui::CentralPanel::default()
        .show(ui, |ui| {
            let mut tab = app.experiments.tab;
            ui.horizontal(|ui| {
                ui.selectable_value(&mut tab, Tab::Table, "Table 1");
                ui.selectable_value(&mut tab, Tab::Sweep, "Sweep");
                ui.label(
                    RichText::new(format!(
                        "on \"{}\" with the parameters of the left panel",
                        app.doc.scenario.name
                    ))
                    .weak(),
                );
            });
            if tab != app.experiments.tab {
                push(sink, E::SetTab(tab));
            }
            ui.separator();
            egui::ScrollArea::vertical()
                .show(ui, |ui| match app.experiments.tab {
                    Tab::Table => {
                        table_ui(app, sink, ui);
                        Vec::new()
                    }
                    Tab::Sweep => sweep_ui(app, sink, ui),
                })
                .inner
        })
        .inner
}

/// Algorithm checkboxes, runs, seed and statistic; returns the edited values.
fn setup_row_ui(
    ui: &mut Ui,
    id: &str,
    algorithms: &mut Vec<Algorithm>,
    runs: &mut u32,
    seed: &mut u64,
    statistic: &mut Statistic,
) {
    ui.horizontal_wrapped(|ui| {
        ui.label("Algorithms");
        for a in Algorithm::ALL {
            let mut on = algorithms.contains(&a);
            if ui
                .checkbox(&mut on, a.label())
                .on_hover_text(a.description())
                .changed()
            {
                if on {
                    algorithms.push(a);
                    algorithms.sort_by_key(|x| Algorithm::ALL.iter().position(|y| y == x));
                } else {
                    algorithms.retain(|x| *x != a);
                }
            }
        }
        ui.separator();
        let l = ui.label("Runs");
        ui.add(egui::DragValue::new(runs).range(1..=100_000))
            .labelled_by(l.id);
        let l = ui.label("Seed");
        ui.add(egui::DragValue::new(seed)).labelled_by(l.id);
        egui::ComboBox::from_id_salt(("statistic", id))
            .selected_text(format!("length: {}", statistic.name()))
            .show_ui(ui, |ui| {
                ui.selectable_value(statistic, Statistic::Best, "best so far (Table 1)");
                ui.selectable_value(statistic, Statistic::Last, "final iteration's best");
            });
    });
}

/// Run / Cancel and the progress bar.
fn run_row_ui(
    ui: &mut Ui,
    sink: &mut CommandSink,
    running: bool,
    can_run: bool,
    run: E,
    progress: Option<(u64, Option<u64>, &JobState, f64)>,
) {
    ui.horizontal(|ui| {
        if ui
            .add_enabled(!running && can_run, egui::Button::new("Run"))
            .clicked()
        {
            push(sink, run);
        }
        if ui
            .add_enabled(running, egui::Button::new("Cancel"))
            .clicked()
        {
            push(sink, E::Cancel);
        }
        if let Some((done, total, state, elapsed)) = progress {
            let frac = total.map_or(0.0, |t| done as f32 / t.max(1) as f32);
            let text = match total {
                Some(t) => format!("{done} / {t} runs"),
                None => "preparing…".into(),
            };
            ui.add(
                egui::ProgressBar::new(frac)
                    .desired_width(260.0)
                    .text(text)
                    .animate(running),
            );
            let (what, color) = match state {
                JobState::Running => ("running".to_owned(), crate::widgets::palette::ACCENT),
                JobState::Finished => ("finished".to_owned(), palette::OPTIMUM),
                JobState::Cancelled(why) => (why.clone(), Color32::from_rgb(255, 170, 60)),
                JobState::Failed(why) => (format!("failed: {why}"), Color32::LIGHT_RED),
            };
            ui.label(RichText::new(format!("{what}, {elapsed:.1} s")).color(color));
        }
    });
}

/// The export path field, where no file dialog can be shown.
pub fn windows_ui(app: &IacaApp, sink: &mut CommandSink, ctx: &egui::Context) {
    if let Some(prompt) = &app.experiments.export_prompt {
        let mut text = prompt.text.clone();
        let title = format!("Export {}", prompt.what.title());
        match files::path_field_window(ctx, &title, "Export", &prompt.why, &mut text) {
            files::PathField::Open => {
                if text != prompt.text {
                    push(sink, E::ExportPromptText(text));
                }
            }
            files::PathField::Confirmed(path) => {
                push(sink, E::CloseExportPrompt);
                push(sink, E::ExportTo(prompt.what, prompt.format, path));
            }
            files::PathField::Cancelled => push(sink, E::CloseExportPrompt),
        }
    }
}
