//! The menu bar: File (new, open, bundled scenarios, recent files, save, record, export,
//! quit), View, Experiments.

use egui::{RichText, Ui};

use crate::command::{EditCommand, FileCommand, PresentCommand, ViewCommand};
use crate::{AppCommand, BUNDLED, CommandSink, IacaApp, Shown, ViewMode};

/// The menu bar: File (open, bundled scenarios, recent), View.
pub fn menu_bar_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    egui::Panel::top("menu").show(ui, |ui| {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                let mut item = |ui: &mut Ui, label: &str, shortcut: &str, cmd: AppCommand| {
                    if ui
                        .add(egui::Button::new(label).shortcut_text(shortcut))
                        .clicked()
                    {
                        sink.push(cmd);
                        ui.close();
                    }
                };
                item(ui, "New", "Ctrl+N", AppCommand::File(FileCommand::New));
                item(
                    ui,
                    "Open…",
                    "Ctrl+O",
                    AppCommand::File(FileCommand::OpenDialog),
                );
                item(
                    ui,
                    "Import DEM…",
                    "",
                    AppCommand::File(FileCommand::ImportDemDialog),
                );
                item(ui, "Save", "Ctrl+S", AppCommand::File(FileCommand::Save));
                item(
                    ui,
                    "Save As…",
                    "Ctrl+Shift+S",
                    AppCommand::File(FileCommand::SaveAs),
                );
                ui.separator();
                item(
                    ui,
                    "Record GIF…",
                    "",
                    AppCommand::Record(crate::command::RecordCommand::RecordWindow),
                );
                item(
                    ui,
                    "Export image…",
                    "",
                    AppCommand::Record(crate::command::RecordCommand::ExportWindow),
                );
                item(
                    ui,
                    "Export path…",
                    "",
                    AppCommand::Export(crate::command::ExportCommand::Dialog),
                );
                item(
                    ui,
                    "Scenario properties…",
                    "",
                    AppCommand::Export(crate::command::ExportCommand::Properties),
                );
                ui.separator();
                ui.menu_button("Bundled scenarios", |ui| {
                    for (name, _) in BUNDLED {
                        if ui.button(name).clicked() {
                            sink.push(AppCommand::File(FileCommand::OpenBundled(name)));
                            ui.close();
                        }
                    }
                });
                ui.add_enabled_ui(!app.state.recent_files.is_empty(), |ui| {
                    ui.menu_button("Recent", |ui| {
                        for p in app.state.recent_files.clone() {
                            if ui.button(p.display().to_string()).clicked() {
                                sink.push(AppCommand::File(FileCommand::Open(p)));
                                ui.close();
                            }
                        }
                    });
                });
                ui.separator();
                if ui.button("Quit").clicked() {
                    sink.push(AppCommand::File(FileCommand::Quit));
                    ui.close();
                }
            });
            ui.menu_button("Edit", |ui| {
                let undo = egui::Button::new(format!("Undo ({})", app.edit.undo.undo_len()))
                    .shortcut_text("Ctrl+Z");
                if ui.add_enabled(app.edit.undo.undo_len() > 0, undo).clicked() {
                    sink.push(AppCommand::Edit(EditCommand::Undo));
                    ui.close();
                }
                let redo = egui::Button::new(format!("Redo ({})", app.edit.undo.redo_len()))
                    .shortcut_text("Ctrl+Shift+Z");
                if ui.add_enabled(app.edit.undo.redo_len() > 0, redo).clicked() {
                    sink.push(AppCommand::Edit(EditCommand::Redo));
                    ui.close();
                }
                let delete = app.edit.delete_edit();
                if ui
                    .add_enabled(
                        delete.is_some(),
                        egui::Button::new("Delete selection").shortcut_text("Del"),
                    )
                    .clicked()
                    && let Some(e) = delete
                {
                    sink.push(AppCommand::Edit(EditCommand::Apply(e)));
                    ui.close();
                }
            });
            ui.menu_button("View", |ui| {
                let mut mode = app.state.view_mode;
                ui.radio_value(&mut mode, ViewMode::ThreeD, "3D view");
                ui.radio_value(&mut mode, ViewMode::Top, "Top view");
                ui.radio_value(&mut mode, ViewMode::Split, "3D + top view");
                if mode != app.state.view_mode {
                    sink.push(AppCommand::View(ViewCommand::SetViewMode(mode)));
                }
                ui.separator();
                let mut plots = app.state.show_plots;
                if ui.checkbox(&mut plots, "Plots panel").changed() {
                    sink.push(AppCommand::View(ViewCommand::SetPlotsPanel(
                        Shown::from_open(plots),
                    )));
                }
                ui.separator();
                if ui.button("Presentation mode (F11)").clicked() {
                    sink.push(AppCommand::Present(PresentCommand::SetOn(true)));
                    ui.close();
                }
            });
            ui.separator();
            crate::experiments::workspace_switch_ui(app, sink, ui);
            ui.separator();
            let dirty = if app.doc.dirty() { " •" } else { "" };
            ui.label(RichText::new(format!("{}{dirty}", app.doc.scenario.name)).strong());
            if let Some(p) = &app.doc.path {
                ui.label(RichText::new(p.display().to_string()).weak());
            }
            // The view switch belongs to the Colony workspace (Experiments has no views).
            let colony = app.experiments.workspace == crate::experiments::Workspace::Colony;
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                if !colony {
                    return;
                }
                let mut shown = app.state.view_mode;
                for (mode, label) in [
                    (ViewMode::Top, "Top"),
                    (ViewMode::Split, "Split"),
                    (ViewMode::ThreeD, "3D"),
                ] {
                    ui.selectable_value(&mut shown, mode, label);
                }
                if shown != app.state.view_mode {
                    sink.push(AppCommand::View(ViewCommand::SetViewMode(shown)));
                }
            });
        });
    });
}
