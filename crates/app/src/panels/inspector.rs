//! The inspector: the selected object's exact numbers, editable and validated like the
//! file.

use egui::{RichText, Ui};

use crate::command::{EditCommand, ViewCommand};
use crate::edit::{Edit, Selection, field_label};
use crate::widgets::parse_number;
use crate::{AppCommand, CommandSink, IacaApp, Message, Topic};
use crate::{format, interact};

/// What the inspector's number fields did this frame.
#[derive(Default)]
struct FieldEvents {
    changed: bool,
    began: bool,
    ended: bool,
    /// A field's text that is not a number, as a message naming the field.
    invalid: Option<String>,
}

impl FieldEvents {
    /// One labelled number field in km.
    fn row(&mut self, ui: &mut Ui, label: &str, v: &mut f64, speed: f64) {
        self.row_in(ui, label, v, speed, " km");
    }

    /// One labelled number field in `unit` (its suffix, " km/h").
    fn row_in(&mut self, ui: &mut Ui, label: &str, v: &mut f64, speed: f64, unit: &str) {
        let l = ui.label(label);
        let bad = std::cell::RefCell::new(None::<String>);
        let r = ui
            .add(
                egui::DragValue::new(v)
                    .speed(speed)
                    .custom_formatter(|v, _| format::km_field(v))
                    .suffix(unit)
                    .custom_parser(|t| {
                        let n = parse_number(t);
                        if n.is_none() {
                            *bad.borrow_mut() = Some(t.trim().to_owned());
                        }
                        n
                    }),
            )
            .labelled_by(l.id);
        // While typing, a half-written number is not an error; once the field is left it is.
        if let Some(t) = bad.into_inner()
            && !r.has_focus()
        {
            self.invalid = Some(format!("{label}: \"{t}\" is not a number"));
        }
        self.changed |= r.changed();
        self.began |= r.drag_started();
        self.ended |= r.drag_stopped();
        ui.end_row();
    }
}

/// The selected object's exact numbers, editable and validated like the file.
pub(super) fn inspector_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    let selected = app.edit.selected();
    if selected.len() > 1 {
        ui.label(RichText::new(format!("{} objects selected", selected.len())).strong());
        let names: Vec<String> = selected.iter().map(|s| s.name()).collect();
        ui.label(RichText::new(names.join(", ")).weak().small());
        ui.label(
            RichText::new("Drag one to move them all; Shift+click to add or remove one.")
                .weak()
                .small(),
        );
        if ui.button("Delete").clicked()
            && let Some(e) = app.edit.delete_edit()
        {
            sink.push(AppCommand::Edit(EditCommand::Apply(e)));
        }
        edit_message_ui(app, ui);
        return;
    }
    let Some(sel) = app.edit.selection else {
        ui.label(
            RichText::new(
                "Click a peak, a wind-shear area, the start or the goal to edit it; \
                 Shift+click to select several.",
            )
            .weak()
            .small(),
        );
        return;
    };
    let s = app.doc.scenario.clone();
    let mut ev = FieldEvents::default();
    ui.label(RichText::new(format!("Selected: {}", sel.name())).strong());
    let edit = egui::Grid::new("inspector")
        .num_columns(2)
        .spacing([8.0, 4.0])
        .show(ui, |ui| match sel {
            Selection::Peak(i) => {
                let mut p = s.peaks.get(i)?.clone();
                let l = |k| field_label("peak", k);
                ev.row(
                    ui,
                    &format!("{} x", l("center_km")),
                    &mut p.center_km[0],
                    0.1,
                );
                ev.row(
                    ui,
                    &format!("{} y", l("center_km")),
                    &mut p.center_km[1],
                    0.1,
                );
                ev.row(ui, l("height_km"), &mut p.height_km, 0.02);
                ev.row(
                    ui,
                    &format!("{} x", l("spread_km")),
                    &mut p.spread_km[0],
                    0.05,
                );
                ev.row(
                    ui,
                    &format!("{} y", l("spread_km")),
                    &mut p.spread_km[1],
                    0.05,
                );
                Some(Edit::SetPeak(i, p))
            }
            Selection::WindShear(i) => {
                let mut w = s.wind_shears.get(i)?.clone();
                let l = |k| field_label("wind_shear", k);
                ev.row(
                    ui,
                    &format!("{} x", l("center_km")),
                    &mut w.center_km[0],
                    0.1,
                );
                ev.row(
                    ui,
                    &format!("{} y", l("center_km")),
                    &mut w.center_km[1],
                    0.1,
                );
                ev.row(ui, l("radius_km"), &mut w.radius_km, 0.05);
                ev.row(ui, l("height_km"), &mut w.height_km, 0.02);
                for (k, axis) in [(0, "x"), (1, "y")] {
                    ev.row_in(
                        ui,
                        &format!("{} {axis}", l("velocity_km_h")),
                        &mut w.velocity_km_h[k],
                        0.5,
                        " km/h",
                    );
                }
                Some(Edit::SetWindShear(i, w))
            }
            Selection::Start | Selection::Goal => {
                let mut p = if sel == Selection::Start {
                    s.mission.start_km
                } else {
                    s.mission.goal_km
                };
                ev.row(ui, "x", &mut p[0], 0.1);
                ev.row(ui, "y", &mut p[1], 0.1);
                Some(Edit::Move(sel, p))
            }
        });
    if ev.began {
        sink.push(AppCommand::Edit(EditCommand::BeginDrag));
    }
    if ev.changed
        && let Some(e) = edit.inner
    {
        sink.push(AppCommand::Edit(EditCommand::Apply(e)));
    }
    if ev.ended {
        sink.push(AppCommand::Edit(EditCommand::EndDrag));
    }
    if let Some(node) = interact::center_km(app, sel).and_then(|c| {
        let [px, py] = app.doc.world.pitch_km();
        app.doc.world.node_at(
            (c[0] / px).round().max(0.0) as u32,
            (c[1] / py).round().max(0.0) as u32,
        )
    }) {
        let (i, j) = app.doc.world.node_ij(node);
        ui.label(
            RichText::new(format!(
                "nearest node ({i}, {j}), terrain {}",
                format::km(app.doc.world.terrain_km(node))
            ))
            .weak()
            .small(),
        );
    }
    if matches!(sel, Selection::Peak(_) | Selection::WindShear(_)) && ui.button("Delete").clicked()
    {
        sink.push(AppCommand::Edit(EditCommand::Apply(Edit::Delete(sel))));
    }
    edit_message_ui(app, ui);
    if let Some(m) = ev.invalid {
        sink.push(AppCommand::View(ViewCommand::Tell(Message::edit_error(m))));
    }
}

/// The message about the edited object, if any (it also shows on the status line).
fn edit_message_ui(app: &IacaApp, ui: &mut Ui) {
    if let Some(m) = &app.message
        && m.topic == Topic::Edit
    {
        ui.colored_label(m.kind.color(), &m.text);
    }
}
