//! The app's windows over the panels: the unsaved-changes prompt, the path field, the
//! file-error window, and the recording, export and experiment windows.

use egui::{Align2, RichText};

use crate::command::FileCommand;
use crate::files::{PathField, path_field_window};
use crate::{AppCommand, CommandSink, IacaApp, UnsavedChoice};

/// The modal windows: unsaved changes, path field, file error (and the recorder's).
pub fn windows_ui(app: &IacaApp, sink: &mut CommandSink, ctx: &egui::Context) {
    if app.pending.is_some() {
        egui::Window::new("Unsaved changes")
            .collapsible(false)
            .resizable(false)
            .anchor(Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                ui.label(format!(
                    "\"{}\" has changes that are not saved.",
                    app.doc.scenario.name
                ));
                ui.label("Save them first?");
                ui.add_space(6.0);
                ui.horizontal(|ui| {
                    if ui.button("Save").clicked() {
                        sink.push(AppCommand::File(FileCommand::Unsaved(UnsavedChoice::Save)));
                    }
                    if ui.button("Discard").clicked() {
                        sink.push(AppCommand::File(FileCommand::Unsaved(
                            UnsavedChoice::Discard,
                        )));
                    }
                    if ui.button("Cancel").clicked() {
                        sink.push(AppCommand::File(FileCommand::Unsaved(
                            UnsavedChoice::Cancel,
                        )));
                    }
                });
            });
    }
    if let Some(prompt) = &app.path_prompt {
        let (title, ok) = if prompt.saving {
            ("Save scenario as", "Save")
        } else if prompt.dem {
            ("Import DEM", "Import")
        } else {
            ("Open scenario", "Open")
        };
        let mut text = prompt.text.clone();
        match path_field_window(ctx, title, ok, &prompt.why, &mut text) {
            PathField::Open => {
                if text != prompt.text {
                    sink.push(AppCommand::File(FileCommand::PathPromptText(text)));
                }
            }
            PathField::Confirmed(path) => {
                sink.push(AppCommand::File(FileCommand::ClosePathPrompt));
                sink.push(if prompt.saving {
                    AppCommand::File(FileCommand::SaveTo(path))
                } else if prompt.dem {
                    AppCommand::File(FileCommand::ImportDem(path))
                } else {
                    AppCommand::File(FileCommand::Open(path))
                });
            }
            PathField::Cancelled => sink.push(AppCommand::File(FileCommand::ClosePathPrompt)),
        }
    }
    if let Some(err) = &app.error {
        egui::Window::new("Problem with the file")
            .collapsible(false)
            .anchor(Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                ui.label(RichText::new(err.as_str()).monospace());
                if ui.button("OK").clicked() {
                    sink.push(AppCommand::File(FileCommand::DismissError));
                }
            });
    }
    crate::record::windows_ui(app, sink, ctx);
    crate::experiments::windows_ui(app, sink, ctx);
    crate::export::windows_ui(app, sink, ctx);
}
