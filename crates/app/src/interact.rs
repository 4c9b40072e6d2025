//! Mouse editing shared by the top view and the 3D view: both turn the pointer
//! into a ground point (km) and hand it here. Picking, dragging (a whole drag is
//! one undo step), resize handles, the wheel, adding and deleting.
//!
//! Nothing here writes the app: input becomes commands in a [`CommandSink`], and the
//! view's [`PointerEdit`] (a copy of the edit state for this frame) follows them, so that
//! later input in the same frame sees the grab or selection it made.

use crate::command::EditCommand;
use egui::{PointerButton, Response, Ui};
use iaca::scenario::{Peak, WindShear};

use super::edit::{Drag, DragKind, Edit, Selection};
use super::{AppCommand, CommandSink, EditState, IacaApp, Tool};

/// A view's working copy of the edit state for one frame: what its input changed is
/// pushed as commands and kept here too, until the handlers apply them after the views.
#[derive(Debug, Clone, PartialEq)]
pub struct PointerEdit {
    /// The selected object (the primary one).
    pub selection: Option<Selection>,
    /// The other selected peaks and wind-shear areas.
    pub extra: Vec<Selection>,
    /// The object drag under way.
    pub drag: Option<Drag>,
    /// The editing tool.
    pub tool: Tool,
}

impl PointerEdit {
    /// The edit state as the frame began.
    pub fn of(edit: &EditState) -> Self {
        Self {
            selection: edit.selection,
            extra: edit.extra.clone(),
            drag: edit.drag,
            tool: edit.tool,
        }
    }

    /// Every selected object, the primary one first.
    pub fn selected(&self) -> Vec<Selection> {
        self.selection
            .into_iter()
            .chain(self.extra.iter().copied())
            .collect()
    }

    /// Grab an object: it is dragged, and selected (a multiple selection it belongs to
    /// stays selected).
    fn grab(&mut self, sink: &mut CommandSink, drag: Drag) {
        (self.selection, self.extra) =
            super::edit::grabbed(self.selection, &self.extra, drag.selection);
        self.drag = Some(drag);
        sink.push(AppCommand::Edit(EditCommand::Grab(drag)));
    }

    /// Let the object go.
    fn release(&mut self, sink: &mut CommandSink) {
        self.drag = None;
        sink.push(AppCommand::Edit(EditCommand::Release));
    }
}

/// Wheel edits on one object closer together than this (s) are one gesture.
pub const WHEEL_GESTURE_S: f64 = 0.6;

/// A wheel gesture under way: its edits make one undo step, as a drag does.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WheelGesture {
    /// The object the wheel edits.
    selection: Selection,
    /// Time of its latest notch (egui's input time, s).
    last_s: f64,
}

fn wheel_gesture_id() -> egui::Id {
    egui::Id::unique("iaca-wheel-gesture")
}

/// End the wheel gesture under way, if any: its edits become one undo step. The
/// step is closed before anything else asked for this frame.
fn end_wheel_gesture(sink: &mut CommandSink, ui: &Ui) {
    let open = ui.data_mut(|d| {
        let g = d.get_temp::<WheelGesture>(wheel_gesture_id());
        d.remove::<WheelGesture>(wheel_gesture_id());
        g
    });
    if open.is_some() {
        sink.push_first(AppCommand::Edit(EditCommand::EndDrag));
    }
}

/// A wheel edit on `sel` at `now_s`: open a gesture (one undo step) or go on with it.
fn wheel_gesture_edit(sink: &mut CommandSink, ui: &Ui, sel: Selection, now_s: f64) {
    let open = ui.data(|d| d.get_temp::<WheelGesture>(wheel_gesture_id()));
    if open.is_none_or(|g| g.selection != sel) {
        end_wheel_gesture(sink, ui);
        sink.push(AppCommand::Edit(EditCommand::BeginDrag));
    }
    ui.data_mut(|d| {
        d.insert_temp(
            wheel_gesture_id(),
            WheelGesture {
                selection: sel,
                last_s: now_s,
            },
        )
    });
    // Close it once the wheel has rested, even if no other input comes.
    ui.ctx()
        .request_repaint_after(std::time::Duration::from_secs_f64(WHEEL_GESTURE_S + 0.05));
}

/// Round what the mouse makes to 0.01 km, so that the scenario holds round values
/// and fields and saved files show `12.34`, not `12.340000000000002`.
pub fn tidy(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// The edit that scales `sel`'s size by `f`, every size rounded by [`tidy`] (a peak's
/// x spread to `x_km` when given, its y spread by the same factor); `None` when
/// nothing changes.
fn scaled(app: &IacaApp, sel: Selection, f: f64, x_km: Option<f64>) -> Option<Edit> {
    let s = &app.doc.scenario;
    match sel {
        Selection::Peak(i) => {
            let p = s.peaks.get(i)?;
            let x = tidy(x_km.unwrap_or(p.spread_km[0] * f)).max(0.01);
            let y = tidy(p.spread_km[1] * f).max(0.01);
            let mut new = p.clone();
            new.spread_km = [x, y];
            (new != *p).then_some(Edit::SetPeak(i, new))
        }
        Selection::WindShear(i) => {
            let w = s.wind_shears.get(i)?;
            let r = tidy(x_km.unwrap_or(w.radius_km * f)).max(0.01);
            let mut new = w.clone();
            new.radius_km = r;
            (new != *w).then_some(Edit::SetWindShear(i, new))
        }
        Selection::Start | Selection::Goal => None,
    }
}

/// Centre of a selectable object.
pub fn center_km(app: &IacaApp, sel: Selection) -> Option<[f64; 2]> {
    let s = &app.doc.scenario;
    match sel {
        Selection::Peak(i) => s.peaks.get(i).map(|p| p.center_km),
        Selection::WindShear(i) => s.wind_shears.get(i).map(|w| w.center_km),
        Selection::Start => Some(s.mission.start_km),
        Selection::Goal => Some(s.mission.goal_km),
    }
}

/// Size shown for an object (peak: x spread, cylinder: radius), km.
pub fn size_km(app: &IacaApp, sel: Selection) -> Option<f64> {
    let s = &app.doc.scenario;
    match sel {
        Selection::Peak(i) => s.peaks.get(i).map(|p| p.spread_km[0]),
        Selection::WindShear(i) => s.wind_shears.get(i).map(|w| w.radius_km),
        Selection::Start | Selection::Goal => None,
    }
}

/// The resize handle of a selected object: on its rim, to the east.
pub fn handle_km(app: &IacaApp, sel: Selection) -> Option<[f64; 2]> {
    let c = center_km(app, sel)?;
    Some([c[0] + size_km(app, sel)?, c[1]])
}

/// How long a drifting cell's velocity arrow reaches, s: the arrow is as long as the
/// cell drifts in this time (30 km/h: 7.5 km).
pub const DRIFT_ARROW_S: f64 = 900.0;

/// A drifting cell's velocity arrow when its centre is at `center_km`: from its rim, in
/// the direction it drifts, as long as it drifts in [`DRIFT_ARROW_S`] (`None`: it is
/// still).
pub fn drift_arrow_km(w: &WindShear, center_km: [f64; 2]) -> Option<[[f64; 2]; 2]> {
    let [vx, vy] = w.velocity_km_h;
    let speed = vx.hypot(vy);
    if !w.moves() || speed <= 0.0 {
        return None;
    }
    let (ux, uy) = (vx / speed, vy / speed);
    let tail = [
        center_km[0] + w.radius_km * ux,
        center_km[1] + w.radius_km * uy,
    ];
    let reach_km = speed * DRIFT_ARROW_S / 3600.0;
    Some([tail, [tail[0] + reach_km * ux, tail[1] + reach_km * uy]])
}

/// The drift handle of a wind-shear cell: its velocity arrow's tip, or for a still
/// cell the north point of its rim (dragging it out sets a drift).
pub fn drift_handle_km(app: &IacaApp, sel: Selection) -> Option<[f64; 2]> {
    let Selection::WindShear(i) = sel else {
        return None;
    };
    let w = app.doc.scenario.wind_shears.get(i)?;
    Some(drift_arrow_km(w, w.center_km).map_or(
        [w.center_km[0], w.center_km[1] + w.radius_km],
        |[_, tip]| tip,
    ))
}

/// The velocity, km/h, that puts `w`'s arrow tip at the ground point `g` (km): along
/// the centre-to-`g` direction, the distance past the rim drifted in
/// [`DRIFT_ARROW_S`]; still inside the rim. Rounded to 0.1 km/h, capped at
/// [`iaca::scenario::MAX_DRIFT_KM_H`].
pub fn drift_velocity_for(w: &WindShear, g: [f64; 2]) -> [f64; 2] {
    let (dx, dy) = (g[0] - w.center_km[0], g[1] - w.center_km[1]);
    let d = dx.hypot(dy);
    if d <= w.radius_km || d <= 0.0 {
        return [0.0, 0.0];
    }
    let speed = ((d - w.radius_km) * 3600.0 / DRIFT_ARROW_S).min(iaca::scenario::MAX_DRIFT_KM_H);
    let round = |v: f64| {
        let r = (v * 10.0).round() / 10.0;
        if r == 0.0 { 0.0 } else { r }
    };
    [round(speed * dx / d), round(speed * dy / d)]
}

/// Start setting wind-shear cell `sel`'s drift by its velocity arrow's tip: selects it
/// and opens one undo step.
pub fn begin_drift(edit: &mut PointerEdit, sink: &mut CommandSink, sel: Selection) {
    edit.grab(
        sink,
        Drag {
            selection: sel,
            kind: DragKind::Drift,
        },
    );
}

/// Start moving `sel` by a drag that went down over ground point `g` (km; `None`: the
/// pointer is over no ground, the object's centre stands in): selects it and opens one
/// undo step.
pub fn begin_move(
    app: &IacaApp,
    edit: &mut PointerEdit,
    sink: &mut CommandSink,
    sel: Selection,
    g: Option<[f64; 2]>,
) {
    let Some(c) = center_km(app, sel) else {
        return;
    };
    let g = g.unwrap_or(c);
    edit.grab(
        sink,
        Drag {
            selection: sel,
            kind: DragKind::Move {
                offset_km: [c[0] - g[0], c[1] - g[1]],
            },
        },
    );
}

/// Size factor of one wheel notch over the selected object.
pub const WHEEL_SCALE_PER_NOTCH: f64 = 1.1;
/// Height change of one Shift+wheel notch over the selected object, km.
pub const WHEEL_HEIGHT_KM_PER_NOTCH: f64 = 0.1;

/// Whether `p` (km) is on the object `sel`, by the same rule as [`hit_test`].
pub fn is_over(app: &IacaApp, sel: Selection, p: [f64; 2], tol_km: f64) -> bool {
    let s = &app.doc.scenario;
    let d = |c: [f64; 2]| (p[0] - c[0]).hypot(p[1] - c[1]);
    match sel {
        Selection::Peak(i) => s.peaks.get(i).is_some_and(|pk| {
            d(pk.center_km) <= (0.35 * pk.spread_km[0].min(pk.spread_km[1])).max(tol_km)
        }),
        Selection::WindShear(i) => s
            .wind_shears
            .get(i)
            .is_some_and(|w| d(w.center_km) <= w.radius_km.max(tol_km)),
        Selection::Start | Selection::Goal => {
            center_km(app, sel).is_some_and(|c| d(c) <= tol_km * 1.5)
        }
    }
}

/// This frame's mouse-wheel input in notches (positive = away from the user) and the
/// modifiers held. Read from the raw events: egui's `smooth_scroll_delta` spreads a
/// notch over several frames (each of which would be its own edit) and turns
/// Shift+wheel into horizontal scrolling.
pub fn wheel_notches(ui: &Ui) -> (f32, egui::Modifiers) {
    let line = ui
        .ctx()
        .options(|o| o.input_options.line_scroll_speed)
        .max(1.0);
    ui.input(|i| {
        let mut notches = 0.0;
        let mut mods = i.modifiers;
        for e in &i.events {
            if let egui::Event::MouseWheel {
                unit,
                delta,
                phase: egui::TouchPhase::Move,
                modifiers,
                ..
            } = e
            {
                let per = match unit {
                    egui::MouseWheelUnit::Line => 1.0,
                    egui::MouseWheelUnit::Point => 1.0 / line,
                    egui::MouseWheelUnit::Page => i.viewport_rect().height() / line,
                };
                // Some platforms send Shift+wheel as horizontal scrolling.
                let d = if modifiers.shift {
                    delta.x + delta.y
                } else {
                    delta.y
                };
                notches += d * per;
                mods |= *modifiers;
            }
        }
        (notches, mods)
    })
}

/// The object under `p` (km); `tol_km` is the pick tolerance (a few pixels).
pub fn hit_test(app: &IacaApp, p: [f64; 2], tol_km: f64) -> Option<Selection> {
    let s = &app.doc.scenario;
    let d = |c: [f64; 2]| (p[0] - c[0]).hypot(p[1] - c[1]);
    for sel in [Selection::Start, Selection::Goal] {
        if center_km(app, sel).is_some_and(|c| d(c) <= tol_km * 1.5) {
            return Some(sel);
        }
    }
    let peak = s
        .peaks
        .iter()
        .enumerate()
        .map(|(i, pk)| {
            (
                i,
                d(pk.center_km),
                (0.35 * pk.spread_km[0].min(pk.spread_km[1])).max(tol_km),
            )
        })
        .filter(|(_, dist, r)| dist <= r)
        .min_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((i, _, _)) = peak {
        return Some(Selection::Peak(i));
    }
    s.wind_shears
        .iter()
        .enumerate()
        .filter(|(_, w)| d(w.center_km) <= w.radius_km.max(tol_km))
        .min_by(|a, b| a.1.radius_km.total_cmp(&b.1.radius_km))
        .map(|(i, _)| Selection::WindShear(i))
}

/// The edit that moves the grabbed object `sel` to `target_km`: with several peaks and
/// wind-shear areas selected and `sel` among them, each selected one moves by the same
/// offset (one edit, so one step of the drag's undo step).
fn moved_together(app: &IacaApp, edit: &PointerEdit, sel: Selection, target_km: [f64; 2]) -> Edit {
    let selected = edit.selected();
    let Some(c) = center_km(app, sel).filter(|_| selected.len() > 1 && selected.contains(&sel))
    else {
        return Edit::Move(sel, target_km);
    };
    let d = [target_km[0] - c[0], target_km[1] - c[1]];
    let moves = selected
        .into_iter()
        .filter_map(|o| {
            if o == sel {
                return Some((o, target_km));
            }
            let p = center_km(app, o)?;
            Some((
                o,
                [
                    super::edit::tidy_fine(p[0] + d[0]),
                    super::edit::tidy_fine(p[1] + d[1]),
                ],
            ))
        })
        .collect();
    Edit::MoveAll(moves)
}

/// Handle pointer input on a view: commands into `sink`, and `edit` kept in step with
/// them. `ground_at` maps a screen position to the ground point under it (km), `tol_km`
/// is the pick tolerance. Returns whether the input was an edit (so that a 3D view does
/// not also orbit).
pub fn edit_input(
    app: &IacaApp,
    edit: &mut PointerEdit,
    sink: &mut CommandSink,
    ui: &Ui,
    resp: &Response,
    ground_at: &dyn Fn(egui::Pos2) -> Option<[f64; 2]>,
    tol_km: f64,
) -> bool {
    let mut consumed = false;
    let modifiers = ui.input(|i| i.modifiers);
    let active = resp.hovered() || resp.dragged() || edit.drag.is_some();
    let ground = ui
        .input(|i| i.pointer.latest_pos())
        .filter(|_| active)
        .and_then(ground_at);
    // A wheel gesture ends when the wheel rests, or at any other action.
    let now_s = ui.input(|i| i.time);
    if let Some(g) = ui.data(|d| d.get_temp::<WheelGesture>(wheel_gesture_id())) {
        let other = ui.input(|i| {
            i.pointer.any_pressed()
                || i.events
                    .iter()
                    .any(|e| matches!(e, egui::Event::Key { pressed: true, .. }))
        });
        if other || now_s - g.last_s > WHEEL_GESTURE_S || edit.selection != Some(g.selection) {
            end_wheel_gesture(sink, ui);
        }
    }
    // Drag start: a handle of the selection, else an object, picked where the button went
    // down (egui reports a drag only once the pointer has moved a little).
    // (A view may have started a drag already, from its own grab handles.)
    if resp.drag_started_by(PointerButton::Primary)
        && edit.drag.is_none()
        && let Some(g) = ui
            .input(|i| i.pointer.press_origin())
            .and_then(ground_at)
            .or(ground)
    {
        let near = |h: [f64; 2]| (g[0] - h[0]).hypot(g[1] - h[1]);
        // The nearest handle within reach: the selection's resize handle and drift
        // handle, and every drifting cell's arrow tip.
        let on_handle =
            edit.selection
                .and_then(|sel| handle_km(app, sel).map(|h| (sel, DragKind::Resize, near(h))))
                .into_iter()
                .chain(edit.selection.and_then(|sel| {
                    drift_handle_km(app, sel).map(|h| (sel, DragKind::Drift, near(h)))
                }))
                .chain(
                    app.doc
                        .scenario
                        .wind_shears
                        .iter()
                        .enumerate()
                        .filter_map(|(i, w)| {
                            let [_, tip] = drift_arrow_km(w, w.center_km)?;
                            Some((Selection::WindShear(i), DragKind::Drift, near(tip)))
                        }),
                )
                .filter(|&(_, _, d)| d <= tol_km * 1.2)
                .min_by(|a, b| a.2.total_cmp(&b.2));
        let drag = if let Some((sel, kind, _)) = on_handle {
            Some(Drag {
                selection: sel,
                kind,
            })
        } else {
            hit_test(app, g, tol_km).and_then(|sel| {
                let c = center_km(app, sel)?;
                Some(Drag {
                    selection: sel,
                    kind: DragKind::Move {
                        offset_km: [c[0] - g[0], c[1] - g[1]],
                    },
                })
            })
        };
        if let Some(d) = drag {
            edit.grab(sink, d);
            consumed = true;
        }
    }
    if let Some(d) = edit.drag {
        consumed = true;
        if resp.dragged_by(PointerButton::Primary)
            && let Some(g) = ground
        {
            let change = match d.kind {
                DragKind::Move { offset_km } => {
                    let mut target = [tidy(g[0] + offset_km[0]), tidy(g[1] + offset_km[1])];
                    if matches!(d.selection, Selection::Start | Selection::Goal) {
                        // Start and goal sit on nodes: snap to the nearest one.
                        let [px, py] = app.doc.world.pitch_km();
                        target = [
                            tidy((g[0] / px).round() * px),
                            tidy((g[1] / py).round() * py),
                        ];
                    }
                    (center_km(app, d.selection) != Some(target))
                        .then(|| moved_together(app, edit, d.selection, target))
                }
                DragKind::Drift => match d.selection {
                    Selection::WindShear(i) => app.doc.scenario.wind_shears.get(i).and_then(|w| {
                        let v = drift_velocity_for(w, g);
                        (v != w.velocity_km_h).then(|| {
                            let mut new = w.clone();
                            new.velocity_km_h = v;
                            Edit::SetWindShear(i, new)
                        })
                    }),
                    _ => None,
                },
                DragKind::Resize => {
                    let c = center_km(app, d.selection).unwrap_or(g);
                    let new = tidy((g[0] - c[0]).hypot(g[1] - c[1]).max(0.2));
                    size_km(app, d.selection)
                        .filter(|old| (new - old).abs() > 1e-9)
                        .and_then(|old| scaled(app, d.selection, new / old, Some(new)))
                }
            };
            if let Some(e) = change {
                sink.push(AppCommand::Edit(EditCommand::Apply(e)));
            }
        }
        if resp.drag_stopped() || !ui.input(|i| i.pointer.primary_down()) {
            edit.release(sink);
        }
    }
    // Clicks: add with a tool or a modifier, else select. The second click of a
    // double-click does neither (the 3D view resets instead).
    if resp.clicked_by(PointerButton::Primary)
        && !resp.double_clicked()
        && let Some(g) = ground
    {
        let p = [tidy(g[0]), tidy(g[1])];
        let hit = hit_test(app, g, tol_km);
        // Shift/Ctrl+click with the Select tool adds a threat to the selection or takes
        // it out; Shift+click on open ground leaves the selection as it is.
        let multi = edit.tool == Tool::Select && (modifiers.shift || modifiers.command);
        let add_peak = edit.tool == Tool::AddPeak || modifiers.command;
        let add_shear = edit.tool == Tool::AddWindShear || modifiers.alt;
        // An add tool places one object, then it is back to Select; Shift keeps it.
        if (add_peak || add_shear) && edit.tool != Tool::Select && !modifiers.shift {
            edit.tool = Tool::Select;
            sink.push(AppCommand::Edit(EditCommand::SetTool(Tool::Select)));
        }
        if multi && let Some(sel) = hit.filter(|h| h.is_threat()) {
            (edit.selection, edit.extra) = super::edit::toggled(edit.selection, &edit.extra, sel);
            sink.push(AppCommand::Edit(EditCommand::ToggleSelect(sel)));
        } else if add_peak {
            sink.push(AppCommand::Edit(EditCommand::Apply(Edit::AddPeak(Peak {
                center_km: p,
                height_km: 2.5,
                spread_km: [6.0, 6.0],
            }))));
        } else if multi && hit.is_none() {
            // Shift+click beside the objects: nothing changes.
        } else if add_shear {
            sink.push(AppCommand::Edit(EditCommand::Apply(Edit::AddWindShear(
                WindShear {
                    center_km: p,
                    radius_km: 4.0,
                    height_km: 3.0,
                    velocity_km_h: [0.0, 0.0],
                },
            ))));
        } else {
            edit.selection = hit;
            edit.extra.clear();
            sink.push(AppCommand::Edit(EditCommand::Select(hit)));
        }
        consumed = true;
    }
    // Wheel over the selected object: resize it (Shift: change its height). Over
    // anything else the wheel is left to the view (the 3D view zooms).
    if resp.hovered()
        && let Some(g) = ground
        && let Some(sel @ (Selection::Peak(_) | Selection::WindShear(_))) = edit.selection
        && is_over(app, sel, g, tol_km)
    {
        // egui turns Shift+wheel into horizontal scrolling: read the raw notches.
        let (notches, mods) = wheel_notches(ui);
        let change = if notches == 0.0 {
            None
        } else if mods.shift {
            let h = match sel {
                Selection::Peak(i) => app.doc.scenario.peaks.get(i).map(|p| p.height_km),
                Selection::WindShear(i) => app.doc.scenario.wind_shears.get(i).map(|w| w.height_km),
                _ => None,
            };
            h.map(|h| {
                let new = h + WHEEL_HEIGHT_KM_PER_NOTCH * f64::from(notches);
                Edit::SetHeight(sel, tidy(new.max(0.0)))
            })
        } else {
            // Each notch 10 % larger (away from the user) or smaller, rounded.
            scaled(
                app,
                sel,
                WHEEL_SCALE_PER_NOTCH.powf(f64::from(notches)),
                None,
            )
        };
        if let Some(e) = change {
            wheel_gesture_edit(sink, ui, sel, now_s);
            sink.push(AppCommand::Edit(EditCommand::Apply(e)));
            consumed = true;
        }
    }
    // Context menu at the right-click point.
    let mut context_km = app.edit.context_km;
    if resp.secondary_clicked() {
        context_km = ground;
        let selection = ground.and_then(|g| hit_test(app, g, tol_km));
        if ground.is_some() {
            (edit.selection, edit.extra) = match selection {
                Some(sel) => super::edit::grabbed(edit.selection, &edit.extra, sel),
                None => (None, Vec::new()),
            };
        }
        sink.push(AppCommand::Edit(EditCommand::ContextMenu {
            at_km: ground,
            selection,
        }));
    }
    resp.context_menu(|ui| {
        let Some(p) = context_km.map(|g| [tidy(g[0]), tidy(g[1])]) else {
            return;
        };
        ui.label(crate::format::km_point(p));
        let threats: Vec<Selection> = edit
            .selected()
            .into_iter()
            .filter(|s| s.is_threat())
            .collect();
        let what = match threats.as_slice() {
            [] => None,
            [one] => Some((one.name(), Edit::Delete(*one), Edit::Duplicate(*one))),
            all => Some((
                format!("{} objects", all.len()),
                Edit::DeleteAll(all.to_vec()),
                Edit::DuplicateAll(all.to_vec()),
            )),
        };
        if let Some((name, delete, duplicate)) = what {
            if ui.button(format!("Delete {name}")).clicked() {
                sink.push(AppCommand::Edit(EditCommand::Apply(delete)));
                ui.close();
            }
            if ui
                .button(format!("Duplicate {name}"))
                .on_hover_text("A copy beside it (Ctrl+D)")
                .clicked()
            {
                sink.push(AppCommand::Edit(EditCommand::Apply(duplicate)));
                ui.close();
            }
        }
        if ui.button("Add a peak here").clicked() {
            sink.push(AppCommand::Edit(EditCommand::Apply(Edit::AddPeak(Peak {
                center_km: p,
                height_km: 2.5,
                spread_km: [6.0, 6.0],
            }))));
            ui.close();
        }
        if ui.button("Add a wind-shear area here").clicked() {
            sink.push(AppCommand::Edit(EditCommand::Apply(Edit::AddWindShear(
                WindShear {
                    center_km: p,
                    radius_km: 4.0,
                    height_km: 3.0,
                    velocity_km_h: [0.0, 0.0],
                },
            ))));
            ui.close();
        }
    });
    consumed
}
