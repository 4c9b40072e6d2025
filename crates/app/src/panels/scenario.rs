//! The scenario section: the editing tools, undo/redo and keep pheromone (the inspector
//! has its own place at the bottom of the left panel).

use egui::Ui;

use crate::command::EditCommand;
use crate::widgets::heading_ui;
use crate::{AppCommand, CommandSink, IacaApp, Pheromone, Tool};

/// Scenario section: editing tools, undo/redo, keep pheromone.
pub(super) fn scenario_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    heading_ui(ui, "Scenario");
    ui.horizontal(|ui| {
        let mut tool = app.edit.tool;
        ui.selectable_value(&mut tool, Tool::Select, "Select")
            .on_hover_text("Click to select, drag to move (Esc)");
        ui.selectable_value(&mut tool, Tool::AddPeak, "+ Peak")
            .on_hover_text("Click a view to add a peak (or Ctrl+click)");
        ui.selectable_value(&mut tool, Tool::AddWindShear, "+ Wind shear")
            .on_hover_text("Click a view to add a wind-shear area (or Alt+click)");
        if tool != app.edit.tool {
            sink.push(AppCommand::Edit(EditCommand::SetTool(tool)));
        }
    });
    ui.horizontal(|ui| {
        if ui
            .add_enabled(app.edit.undo.undo_len() > 0, egui::Button::new("Undo"))
            .clicked()
        {
            sink.push(AppCommand::Edit(EditCommand::Undo));
        }
        if ui
            .add_enabled(app.edit.undo.redo_len() > 0, egui::Button::new("Redo"))
            .clicked()
        {
            sink.push(AppCommand::Edit(EditCommand::Redo));
        }
        let mut keep = app.state.keep_pheromone;
        if ui
            .checkbox(&mut keep, "Keep pheromone")
            .on_hover_text(
                "After an edit, go on from the current pheromone instead of restarting from τ0",
            )
            .changed()
        {
            sink.push(AppCommand::Edit(EditCommand::SetKeepPheromone(if keep {
                Pheromone::Keep
            } else {
                Pheromone::Restart
            })));
        }
    });
}
