//! The scenario's own fields in File → Scenario properties…: its name, the grid's nodes,
//! the extent, and every `[space]` and `[aircraft]` key of the engine's table (base
//! altitude, ceiling, clearance, turn, climb, dive, range), each beside its allowed range.
//!
//! A field takes effect when it is left (Enter, Tab or a click elsewhere) with a changed
//! value: one edit, validated as the file is (the handler refuses it with the file's
//! message), one undo step. A text that is not a number is named with its field.

use egui::{Id, RichText, Ui};
use iaca::Key;
use iaca::keys::Section;
use iaca::scenario::{EXTENT_KM, MAX_GRID_SIDE};

use crate::command::{EditCommand, ViewCommand};
use crate::edit::Edit;
use crate::widgets::{self, parse_number};
use crate::{AppCommand, CommandSink, IacaApp, Message, Topic};

/// The widest number a field is sized for.
const WIDEST: &str = "20000.000";

/// A text field showing `shown` that gives back its text once it is left with a change.
/// While it has the keyboard, what is typed is kept in egui's memory under `id`.
fn committed_field(ui: &mut Ui, label: Id, id: Id, shown: &str) -> Option<String> {
    let key = id.with("typed");
    let mut text = ui
        .data(|d| d.get_temp::<String>(key))
        .unwrap_or_else(|| shown.to_owned());
    let r = ui
        .add(widgets::sized_field(ui, &mut text, WIDEST, 90.0).id(id))
        .labelled_by(label);
    if r.has_focus() {
        ui.data_mut(|d| d.insert_temp(key, text));
        return None;
    }
    ui.data_mut(|d| d.remove::<String>(key));
    (r.lost_focus() && text.trim() != shown).then(|| text.trim().to_owned())
}

/// A value as a field shows it: Rust's shortest form that reads back exactly.
fn shown(v: f64) -> String {
    format!("{v}")
}

/// One labelled row: the field, its allowed range; what was typed, if left changed.
fn row_ui(ui: &mut Ui, label: &str, value: &str, range: &str) -> Option<String> {
    let l = ui.label(label);
    let id = ui.scope_id().with(("scenario property", label));
    let typed = committed_field(ui, l.id, id, value);
    ui.label(RichText::new(range).weak());
    ui.end_row();
    typed
}

/// The scenario section of the properties window.
pub fn scenario_fields_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    let s = &app.doc.scenario;
    let mut edit = None;
    let mut invalid = None;
    let number = |label: &str, t: &str| {
        parse_number(t).ok_or_else(|| format!("{label}: \"{t}\" is not a number"))
    };
    ui.label(RichText::new("Scenario").strong());
    egui::Grid::new("scenario fields")
        .num_columns(3)
        .show(ui, |ui| {
            if let Some(t) = row_ui(ui, "Name", &s.name, "") {
                edit = Some(Edit::SetName(t));
            }
            let sides = format!("[2, {MAX_GRID_SIDE}] nodes");
            for (axis, label) in ["Grid nodes x", "Grid nodes y"].into_iter().enumerate() {
                if let Some(t) = row_ui(ui, label, &s.space.grid[axis].to_string(), &sides) {
                    match t.parse::<u32>() {
                        Ok(n) => {
                            let mut grid = s.space.grid;
                            grid[axis] = n;
                            edit = Some(Edit::SetGrid(grid));
                        }
                        Err(_) => {
                            invalid = Some(format!("{label}: \"{t}\" is not a whole number"));
                        }
                    }
                }
            }
            let extent = format!("{EXTENT_KM} km");
            for (axis, label) in ["Extent x (km)", "Extent y (km)"].into_iter().enumerate() {
                if let Some(t) = row_ui(ui, label, &shown(s.space.extent_km[axis]), &extent) {
                    match number(label, &t) {
                        Ok(v) => {
                            let mut e = s.space.extent_km;
                            e[axis] = v;
                            edit = Some(Edit::SetExtent(e));
                        }
                        Err(m) => invalid = Some(m),
                    }
                }
            }
            for key in Key::in_section(Section::Space).chain(Key::in_section(Section::Aircraft)) {
                let label = match key.unit() {
                    "" => key.label().to_owned(),
                    unit => format!("{} ({unit})", key.label()),
                };
                let range = format!("{} {}", key.allowed(s), key.unit());
                if let Some(t) = row_ui(ui, &label, &shown(key.get(s)), range.trim()) {
                    match number(&label, &t) {
                        Ok(v) => edit = Some(Edit::SetKeys(vec![(key, v)])),
                        Err(m) => invalid = Some(m),
                    }
                }
            }
        });
    if let Some(m) = &app.message
        && m.topic == Topic::Edit
    {
        ui.colored_label(m.kind.color(), &m.text);
    }
    if let Some(e) = edit {
        sink.push(AppCommand::Edit(EditCommand::Apply(e)));
    }
    if let Some(m) = invalid {
        sink.push(AppCommand::View(ViewCommand::Tell(Message::edit_error(m))));
    }
}
