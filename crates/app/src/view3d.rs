//! The 3D view inside egui: mouse input for the orbit camera, the paint callback
//! of [`iaca_render`], and a legend drawn on top.
//!
//! The view reads the app and pushes commands; its orbit camera is a local copy for the
//! frame (orbit, pan, zoom and Fit change it, and it is painted at once), pushed as
//! [`ViewCommand::SetCamera`] when it moved.

use crate::command::{EditCommand, ViewCommand};
use egui::{Align2, Color32, FontId, PointerButton, Rect, Sense, Stroke, Ui, pos2, vec2};

use super::edit::Selection;
use super::view_cache::Pane;
use super::{AppCommand, CommandSink, IacaApp, interact};
use iaca_render::{self as render, FrameInput, GOAL_COLOR, START_COLOR, ViewSettings};
use iaca_render::{heat, palette};

/// Draw the 3D view of `pane` (the colony's, or the side-by-side rival's, which shares
/// the camera) into `rect` and handle orbit, pan and zoom.
pub fn view3d_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui, rect: Rect, pane: Pane) {
    let resp = ui.interact(
        rect,
        ui.scope_id().with(("view3d", pane)),
        Sense::click_and_drag(),
    );
    let mut edit = interact::PointerEdit::of(&app.edit);
    let mut cam = app
        .state
        .camera
        .unwrap_or_else(|| default_camera(app, rect));
    let before = cam;
    // The pane changed size (presentation mode, the 3D / Split switch, the window): a
    // camera the user placed keeps its framing relative to the pane's fit, so a map
    // that filled the small pane fills the large one and the other way round.
    let pane_id = egui::Id::unique("iaca 3d view pane").with(pane);
    let last_pane: Option<Rect> = ui.data(|d| d.get_temp(pane_id));
    ui.data_mut(|d| d.insert_temp(pane_id, rect));
    // A chase camera (the best path's, the aircraft's) frames itself.
    let chasing = app.follow.is_some() || app.fly.is_some_and(|f| f.chase);
    if let (Some(old), Some(_)) = (last_pane, app.state.camera)
        && !chasing
        && (old.size() - rect.size()).length() > 0.5
    {
        cam = refit_to_pane(app, cam, old, rect);
    }
    let viewport = [rect.width(), rect.height()];
    // Editing first: a press on an object drags it, anywhere else orbits.
    let world = app.doc.world.clone();
    let exaggeration = app.state.exaggeration;
    let pick_cam = cam;
    // While a grab from the 3D view moves an object, the pointer moves it in the level plane
    // of the point grabbed, so that it follows the mouse (not the terrain far behind).
    let plane_id = resp.id.with("grab plane");
    let plane_z: Option<f64> = if edit.drag.is_some() {
        ui.data(|d| d.get_temp(plane_id))
    } else {
        ui.data_mut(|d| d.remove::<f64>(plane_id));
        None
    };
    let on_plane = |p: egui::Pos2, z: f64| {
        let (o, d) = pick_cam.ray_km(
            [p.x - rect.left(), p.y - rect.top()],
            viewport,
            exaggeration,
        );
        let (o, d) = (o.map(f64::from), d.map(f64::from));
        let t = (z - o[2]) / d[2];
        (d[2] < -1e-9 && t > 0.0).then(|| [o[0] + d[0] * t, o[1] + d[1] * t])
    };
    let terrain_at = |p: egui::Pos2| {
        pick_ground(
            &world,
            &pick_cam,
            [p.x - rect.left(), p.y - rect.top()],
            viewport,
            exaggeration,
        )
    };
    let km_per_px =
        f64::from(2.0 * cam.distance_km * (0.5 * cam.fov_y_rad()).tan() / rect.height().max(1.0));
    // A double-click resets the view and must not change the selection, but its first
    // click has selected already: remember the selection before each single click.
    let before_click = resp.id.with("selection before click");
    if resp.clicked() && !resp.double_clicked() {
        ui.data_mut(|d| d.insert_temp(before_click, edit.selected()));
    }
    // A press on a grab handle, or on the selected peak's body (its slopes included),
    // moves that object instead of orbiting.
    // Presentation mode shows the run, not the editor: no grabbing, handles or readouts.
    let presenting = app.present.on;
    if !presenting
        && resp.drag_started_by(PointerButton::Primary)
        && edit.drag.is_none()
        && let Some(press) = ui.input(|i| i.pointer.press_origin())
    {
        let g = terrain_at(press);
        // A drift handle (a velocity arrow's tip, on the cylinder's top) sets the
        // cell's drift, in the level plane of that top.
        let drift = drift_handles(app, rect, &pick_cam, edit.selection)
            .into_iter()
            .map(|h| (h, h.pos.distance(press)))
            .filter(|&(_, d)| d <= HANDLE_PICK_PX)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(h, _)| h);
        let handle = grab_handles(app, rect, &pick_cam)
            .into_iter()
            .map(|h| (h, h.pos.distance(press)))
            .filter(|&(_, d)| d <= HANDLE_PICK_PX)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(h, _)| (h.selection, h.altitude_km));
        let body = match (edit.selection, g) {
            (Some(sel @ Selection::Peak(i)), Some(g)) => {
                app.doc.scenario.peaks.get(i).and_then(|pk| {
                    let dx = (g[0] - pk.center_km[0]) / pk.spread_km[0].max(1e-6);
                    let dy = (g[1] - pk.center_km[1]) / pk.spread_km[1].max(1e-6);
                    (dx.hypot(dy) <= 1.2).then(|| (sel, world.terrain().altitude_km(g[0], g[1])))
                })
            }
            _ => None,
        };
        if let Some(h) = drift {
            ui.data_mut(|d| d.insert_temp(plane_id, h.altitude_km));
            interact::begin_drift(&mut edit, sink, h.selection);
        } else if let Some((sel, z)) = handle.or(body) {
            ui.data_mut(|d| d.insert_temp(plane_id, z));
            interact::begin_move(app, &mut edit, sink, sel, on_plane(press, z).or(g));
        }
    }
    let plane_z = plane_z.or_else(|| {
        ui.data(|d| d.get_temp(plane_id))
            .filter(|_| edit.drag.is_some())
    });
    let ground_at = |p: egui::Pos2| match plane_z {
        Some(z) => on_plane(p, z),
        None => terrain_at(p),
    };
    let edited = !presenting
        && interact::edit_input(
            app,
            &mut edit,
            sink,
            ui,
            &resp,
            &ground_at,
            10.0 * km_per_px,
        );
    let delta = resp.drag_delta();
    let extent = app.doc.scenario.space.extent_km.map(|e| e as f32);
    if resp.dragged_by(PointerButton::Primary) && !edited && edit.drag.is_none() {
        // About the map's centre: the framing's offset (clear of the legend) turns with it.
        cam.orbit_about(delta.x, delta.y, [0.5 * extent[0], 0.5 * extent[1]]);
    }
    if resp.dragged_by(PointerButton::Secondary) || resp.dragged_by(PointerButton::Middle) {
        cam.pan(delta.x, delta.y, viewport);
        cam.clamp_target(extent);
    }
    if resp.hovered() && !edited {
        let (notches, _) = interact::wheel_notches(ui);
        if notches != 0.0 {
            // Zoom towards the ground point under the mouse, which stays under it.
            let anchor = resp.hover_pos().and_then(ground_at).map(|g| {
                let z = world.terrain().altitude_km(g[0], g[1]);
                [g[0], g[1], z]
            });
            cam.zoom_at(notches, anchor, exaggeration);
        }
    }
    if resp.double_clicked() {
        cam = default_camera(app, rect);
        let restored = ui
            .data(|d| d.get_temp::<Vec<Selection>>(before_click))
            .unwrap_or_else(|| edit.selected());
        sink.push(AppCommand::Edit(EditCommand::SelectAll(restored)));
    }
    if cam != before {
        sink.push(AppCommand::View(ViewCommand::SetCamera(Some(cam))));
    }
    if app.has_wgpu {
        let (overlays, overlays_generation) = app.view.pane_overlays(pane);
        render::paint_view(
            ui,
            rect,
            FrameInput {
                pane: pane.index(),
                world: app.doc.world.clone(),
                world_generation: app.doc.generation,
                overlays: overlays.clone(),
                overlays_generation,
                camera: cam,
                settings: ViewSettings {
                    vertical_exaggeration: app.state.exaggeration,
                    show_cylinders: app.state.layers.cylinders,
                    show_blocked: app.state.layers.blocked,
                },
            },
        );
    } else {
        ui.painter()
            .rect_filled(rect, 0.0, Color32::from_rgb(20, 23, 31));
        ui.painter().text(
            rect.center(),
            Align2::CENTER_CENTER,
            "The 3D view needs a wgpu adapter (none was found).\nThe top view works without one.",
            FontId::proportional(16.0),
            Color32::GRAY,
        );
    }
    if app.state.layers.cylinders {
        drift_arrows_ui(app, ui, rect, &cam, pane);
    }
    if !presenting {
        handles_ui(app, edit.selection, ui, rect, &cam);
        for sel in edit.selected() {
            highlight_ui(app, ui, rect, &cam, sel, edit.selection == Some(sel));
        }
    }
    legend_ui(app, ui, rect, pane);
    if app.rival.on() {
        pane_title_ui(app, ui, rect, pane);
    }
    // Fit, over the view's top-right corner, beside Top-down and Reset view in the panel.
    let fit_rect = Rect::from_min_size(rect.right_top() + vec2(-62.0, 10.0), vec2(50.0, 24.0));
    let mut bar = ui.new_child(egui::UiBuilder::new().max_rect(fit_rect));
    if !presenting
        && bar
            .add_sized(fit_rect.size(), egui::Button::new("Fit"))
            .on_hover_text("Frame the whole map, looking the same way")
            .clicked()
    {
        cam = fitted_clear_of_legend(app, rect, cam);
        sink.push(AppCommand::View(ViewCommand::SetCamera(Some(cam))));
    }
    if pane == Pane::Main
        && app.iterations_done() == 0
        && !app.run.playing
        && app.flight().is_none()
        && !app.planning_flight()
    {
        let p = ui.painter_at(rect);
        let at = rect.center_bottom() - vec2(0.0, 40.0);
        let text = "Press Play (Space) to start the colony";
        let width = (rect.width() - 48.0).max(80.0);
        let galley = p.layout(
            text.into(),
            FontId::proportional(16.0),
            Color32::WHITE,
            width,
        );
        let bg = Rect::from_center_size(at, galley.size() + vec2(24.0, 12.0));
        crate::widgets::fill_rect(&p, bg, Color32::from_black_alpha(170), app.has_wgpu);
        p.galley(bg.min + vec2(12.0, 6.0), galley, Color32::WHITE);
    }
    if !presenting
        && resp.hovered()
        && !resp.dragged()
        && let Some(pos) = resp.hover_pos()
        && let Some(g) = ground_at(pos)
    {
        crate::hover::hover_box_ui(app, &crate::hover::tooltip_painter(ui), pos, g);
    }
}

/// `cam`, placed by the user in a pane `old`, moved to the pane `new`: its distance and
/// target change as the fit's do between the two panes (looking the same way), so it
/// frames the same part of the scene relative to the pane.
pub fn refit_to_pane(
    app: &IacaApp,
    cam: render::OrbitCamera,
    old: Rect,
    new: Rect,
) -> render::OrbitCamera {
    let (a, b) = (
        fitted_clear_of_legend(app, old, cam),
        fitted_clear_of_legend(app, new, cam),
    );
    if !(a.distance_km > 0.0 && b.distance_km.is_finite()) {
        return cam;
    }
    let mut out = cam;
    out.distance_km = cam.distance_km * b.distance_km / a.distance_km;
    for k in 0..3 {
        out.target_km[k] = cam.target_km[k] + (b.target_km[k] - a.target_km[k]);
    }
    out
}

/// The default 3/4 view, fitted to this view's size and clear of the legend: the scene
/// fills the larger of the parts of the pane right of and below the legend.
pub fn default_camera(app: &IacaApp, rect: Rect) -> render::OrbitCamera {
    let key = super::view_cache::CameraKey {
        generation: app.doc.generation,
        pane: rect,
        legend: legend_fit_rect(app, rect),
        exaggeration: app.state.exaggeration,
    };
    if let Some((k, cam)) = app.view.default_camera.get()
        && k == key
    {
        return cam;
    }
    let vp = [rect.width(), rect.height()];
    let base = render::OrbitCamera::default_fitted(&app.doc.world, vp);
    let cam = fitted_clear_of_legend(app, rect, base);
    app.view.default_camera.set(Some((key, cam)));
    cam
}

/// `cam`, looking the same way, moved so that the whole map fills the larger of the parts
/// of the pane `rect` right of and below the legend (Reset view, Fit and Top-down alike).
pub fn fitted_clear_of_legend(
    app: &IacaApp,
    rect: Rect,
    cam: render::OrbitCamera,
) -> render::OrbitCamera {
    let world = &app.doc.world;
    let vp = [rect.width(), rect.height()];
    let legend = legend_fit_rect(app, rect).translate(-rect.min.to_vec2());
    let right = [legend.right() + 8.0, 0.0, vp[0], vp[1]];
    let below = [0.0, legend.bottom() + 8.0, vp[0], vp[1]];
    let exag = app.state.exaggeration;
    let (mut a, mut b) = (cam, cam);
    a.fit_in(world, vp, right, exag);
    b.fit_in(world, vp, below, exag);
    if a.distance_km <= b.distance_km { a } else { b }
}

/// How far above a peak's top its grab handle floats, px.
pub const HANDLE_LIFT_PX: f32 = 18.0;
/// A press this close to a grab handle (px) grabs its object.
pub const HANDLE_PICK_PX: f32 = 9.0;
/// The pointer this close to a grab handle (px) shows its height label.
pub const HANDLE_LABEL_HOVER_PX: f32 = 14.0;

/// A grab handle of the 3D view: a disc over a peak's top or at a cylinder's top centre.
#[derive(Debug, Clone, Copy)]
pub struct GrabHandle {
    /// The object it grabs.
    pub selection: Selection,
    /// Where the object's top shows (the stem's foot), screen.
    pub top: egui::Pos2,
    /// The disc, screen.
    pub pos: egui::Pos2,
    /// The object's height, km (a peak's own height, a cylinder's top altitude).
    pub height_km: f64,
    /// The altitude of the object's top, km.
    pub altitude_km: f64,
}

/// The grab handles of the peaks and (when shown) the wind-shear cylinders, in `rect`.
pub fn grab_handles(app: &IacaApp, rect: Rect, cam: &render::OrbitCamera) -> Vec<GrabHandle> {
    let s = &app.doc.scenario;
    let vp = [rect.width(), rect.height()];
    let exag = app.state.exaggeration;
    let at = |p: [f64; 3]| {
        cam.project_km(p, vp, exag)
            .map(|q| pos2(rect.left() + q[0], rect.top() + q[1]))
    };
    let terrain = app.doc.world.terrain();
    let mut out = Vec::new();
    for (i, pk) in s.peaks.iter().enumerate() {
        let [x, y] = pk.center_km;
        let z = terrain.altitude_km(x, y);
        if let Some(top) = at([x, y, z]) {
            out.push(GrabHandle {
                selection: Selection::Peak(i),
                top,
                pos: top - vec2(0.0, HANDLE_LIFT_PX),
                height_km: pk.height_km,
                altitude_km: z,
            });
        }
    }
    if app.state.layers.cylinders {
        for (i, w) in s.wind_shears.iter().enumerate() {
            let [x, y] = w.center_km;
            if let Some(top) = at([x, y, w.height_km]) {
                out.push(GrabHandle {
                    selection: Selection::WindShear(i),
                    top,
                    pos: top,
                    height_km: w.height_km,
                    altitude_km: w.height_km,
                });
            }
        }
    }
    out.retain(|h| rect.contains(h.pos));
    out
}

/// The drift handles of the 3D view, on the cylinders' tops: every drifting cell's
/// velocity arrow tip, and the `selected` still cell's north rim point.
pub fn drift_handles(
    app: &IacaApp,
    rect: Rect,
    cam: &render::OrbitCamera,
    selected: Option<Selection>,
) -> Vec<GrabHandle> {
    if !app.state.layers.cylinders {
        return Vec::new();
    }
    let vp = [rect.width(), rect.height()];
    let exag = app.state.exaggeration;
    app.doc
        .scenario
        .wind_shears
        .iter()
        .enumerate()
        .filter_map(|(i, w)| {
            let sel = Selection::WindShear(i);
            let tip = if w.moves() || selected == Some(sel) {
                interact::drift_handle_km(app, sel)?
            } else {
                return None;
            };
            let q = cam.project_km([tip[0], tip[1], w.height_km], vp, exag)?;
            let pos = pos2(rect.left() + q[0], rect.top() + q[1]);
            Some(GrabHandle {
                selection: sel,
                top: pos,
                pos,
                height_km: w.height_km,
                altitude_km: w.height_km,
            })
        })
        .filter(|h| rect.contains(h.pos))
        .collect()
}

/// The drifting cells' velocity arrows on their tops (where a flight over them has
/// them at its moment), and the selected still cell's drift handle.
fn drift_arrows_ui(app: &IacaApp, ui: &Ui, rect: Rect, cam: &render::OrbitCamera, pane: Pane) {
    let vp = [rect.width(), rect.height()];
    let exag = app.state.exaggeration;
    let at = |p: [f64; 2], z: f64| {
        cam.project_km([p[0], p[1], z], vp, exag)
            .map(|q| pos2(rect.left() + q[0], rect.top() + q[1]))
    };
    let painter = ui.painter_at(rect);
    let (overlays, _) = app.view.pane_overlays(pane);
    for (i, w) in app.doc.scenario.wind_shears.iter().enumerate() {
        let center_km = overlays.wind_shear_center_km(i, w.center_km);
        if let Some([tail, tip]) = interact::drift_arrow_km(w, center_km)
            && let (Some(a), Some(b)) = (at(tail, w.height_km), at(tip, w.height_km))
        {
            crate::topview::arrow_ui(&painter, a, b, render::palette::DRIFT);
        }
    }
    if !app.present.on
        && let Some(sel @ Selection::WindShear(i)) = app.edit.selection
        && let Some(w) = app.doc.scenario.wind_shears.get(i)
        && !w.moves()
        && let Some(h) = interact::drift_handle_km(app, sel).and_then(|h| at(h, w.height_km))
    {
        painter.circle(
            h,
            4.5,
            Color32::from_black_alpha(120),
            Stroke::new(1.5, render::palette::DRIFT),
        );
    }
}

/// The grab handles, with the height label of the selected or hovered one.
fn handles_ui(
    app: &IacaApp,
    selected: Option<Selection>,
    ui: &Ui,
    rect: Rect,
    cam: &render::OrbitCamera,
) {
    let p = ui.painter_at(rect);
    let font = FontId::proportional(11.0);
    let pointer = ui
        .input(|i| i.pointer.hover_pos())
        .filter(|p| rect.contains(*p));
    for h in grab_handles(app, rect, cam) {
        let selected = selected == Some(h.selection);
        // Only the selected object's and the hovered handle's heights are written: a label
        // per peak and cylinder crowds the view (the inspector and the top view give them).
        let hovered = pointer.is_some_and(|q| q.distance(h.pos) <= HANDLE_LABEL_HOVER_PX);
        let ring = if selected {
            palette::SELECTION
        } else {
            Color32::from_gray(40)
        };
        if h.top != h.pos {
            p.line_segment(
                [h.top, h.pos],
                Stroke::new(1.5, Color32::from_white_alpha(200)),
            );
        }
        p.circle(h.pos, 4.5, Color32::WHITE, Stroke::new(1.5, ring));
        if !(selected || hovered) {
            continue;
        }
        p.text(
            h.pos + vec2(7.0, 0.0),
            Align2::LEFT_CENTER,
            crate::format::km(h.height_km),
            font.clone(),
            Color32::WHITE,
        );
    }
}

/// The ground point under a pixel: the first crossing of the pointer ray with the
/// terrain (eq. 1) inside the area, refined by bisection.
pub fn pick_ground(
    world: &iaca::World,
    cam: &render::OrbitCamera,
    pixel: [f32; 2],
    viewport: [f32; 2],
    exaggeration: f32,
) -> Option<[f64; 2]> {
    let (o, d) = cam.ray_km(pixel, viewport, exaggeration);
    let o = o.map(f64::from);
    let d = d.map(f64::from);
    let s = world.scenario();
    let top = s.space.base_altitude_km
        + s.peaks
            .iter()
            .map(|p| p.height_km)
            .sum::<f64>()
            .max(s.space.ceiling_km);
    let lo = [0.0, 0.0, s.space.base_altitude_km - 0.01];
    let hi = [s.space.extent_km[0], s.space.extent_km[1], top + 0.01];
    // Slab clipping of the ray against the box of the scene.
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for k in 0..3 {
        if d[k].abs() < 1e-12 {
            if o[k] < lo[k] || o[k] > hi[k] {
                return None;
            }
        } else {
            let (a, b) = ((lo[k] - o[k]) / d[k], (hi[k] - o[k]) / d[k]);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
    }
    if t0 > t1 {
        return None;
    }
    let terrain = world.terrain();
    let above = |t: f64| o[2] + d[2] * t - terrain.altitude_km(o[0] + d[0] * t, o[1] + d[1] * t);
    let step = world.pitch_km()[0].min(world.pitch_km()[1]) * 0.5;
    let mut t = t0;
    while t < t1 {
        let next = (t + step).min(t1);
        if above(next) <= 0.0 {
            let (mut a, mut b) = (t, next);
            for _ in 0..24 {
                let m = 0.5 * (a + b);
                if above(m) > 0.0 { a = m } else { b = m }
            }
            return Some([o[0] + d[0] * b, o[1] + d[1] * b]);
        }
        t = next;
    }
    None
}

/// Outline of a selected object on the terrain, drawn over the 3D view, with the resize
/// handle of the `primary` one.
fn highlight_ui(
    app: &IacaApp,
    ui: &Ui,
    rect: Rect,
    cam: &render::OrbitCamera,
    sel: Selection,
    primary: bool,
) {
    let Some(c) = interact::center_km(app, sel) else {
        return;
    };
    let world = &app.doc.world;
    let exag = app.state.exaggeration;
    let viewport = [rect.width(), rect.height()];
    let at = |p: [f64; 2]| {
        let z = world.terrain().altitude_km(p[0], p[1]) + world.scenario().aircraft.clearance_km;
        cam.project_km([p[0], p[1], z], viewport, exag)
            .map(|q| pos2(rect.left() + q[0], rect.top() + q[1]))
    };
    let r = interact::size_km(app, sel).unwrap_or(2.0);
    let ring: Vec<_> = (0..=64)
        .filter_map(|k| {
            let a = f64::from(k) / 64.0 * std::f64::consts::TAU;
            at([c[0] + r * a.cos(), c[1] + r * a.sin()])
        })
        .collect();
    let p = ui.painter_at(rect);
    p.add(egui::Shape::line(
        ring,
        Stroke::new(2.5, palette::SELECTION),
    ));
    if let (true, Some(h), Some(cp)) = (primary, interact::handle_km(app, sel).and_then(at), at(c))
    {
        p.line_segment([cp, h], Stroke::new(1.0, palette::SELECTION));
        p.circle(h, 5.0, Color32::WHITE, Stroke::new(2.0, palette::SELECTION));
    }
}

/// Width of the legend's heat colour bar, points.
const LEGEND_BAR_W: f32 = 180.0;

/// A τ for the legend, in the app's format of dimensionless numbers.
fn tau_label(tau: f32) -> String {
    crate::format::number(f64::from(tau))
}

/// Whether `pane` draws the pheromone heatmap (not while it shows a flight over
/// drifting cells).
fn heat_shown(app: &IacaApp, pane: Pane) -> bool {
    app.state.layers.heatmap && !(pane == Pane::Main && app.view.flight_shown())
}

/// Where the legend sits in the 3D view `rect` of `pane` (its top-left corner, under
/// the pane's title side by side).
pub fn legend_rect(app: &IacaApp, rect: Rect, pane: Pane) -> Rect {
    let origin = rect.left_top() + vec2(12.0, 12.0 + pane_title_height(app));
    let heat = if heat_shown(app, pane) { 46.0 } else { 0.0 };
    let rows = legend_keys(app, Some(pane)).len() as f32;
    Rect::from_min_size(origin, vec2(210.0, 16.0 + heat + rows * 18.0))
}

/// Keys the legend may hold besides the rival's and the ghost's (start, goal, best,
/// the flyable track, optimum, ant tours, dead ants, selection, wind shear, blocked).
const LEGEND_FIT_ROWS: usize = 10;

/// The legend's room as the camera fits clear of it: as many rows as it may hold, so
/// that selecting an object or toggling a layer, which adds or removes a key, does not
/// move the camera.
/// Both panes side by side fit clear of the main pane's legend, so that they share one
/// camera.
fn legend_fit_rect(app: &IacaApp, rect: Rect) -> Rect {
    let drawn = legend_rect(app, rect, Pane::Main);
    let extra = LEGEND_FIT_ROWS.saturating_sub(legend_keys(app, Some(Pane::Main)).len()) as f32;
    Rect::from_min_size(drawn.min, drawn.size() + vec2(0.0, extra * 18.0))
}

/// Height of a pane's title side by side (0 with one pane), points.
fn pane_title_height(app: &IacaApp) -> f32 {
    if app.rival.on() { 30.0 } else { 0.0 }
}

/// A pane's title side by side: what its colony runs (what differs from the other
/// pane), in the colour of its best path, with its best so far.
fn pane_title_ui(app: &IacaApp, ui: &Ui, rect: Rect, pane: Pane) {
    let titles = super::rival::pane_titles(app);
    let (title, color) = match pane {
        Pane::Main => (&titles[0], super::rival::colors(app)[0]),
        Pane::Rival => (&titles[1], super::rival::colors(app)[1]),
    };
    let best = app
        .pane_snapshot(pane)
        .and_then(|s| s.best.as_ref())
        .map_or_else(
            || "no path yet".to_owned(),
            |b| format!("best {}", crate::format::km(b.length_km)),
        );
    let p = ui.painter_at(rect);
    let galley = p.layout_no_wrap(
        format!("{title}   {best}"),
        FontId::proportional(16.0),
        Color32::WHITE,
    );
    let bg = Rect::from_min_size(
        rect.left_top() + vec2(12.0, 8.0),
        galley.size() + vec2(20.0, 8.0),
    );
    crate::widgets::fill_rect(&p, bg, Color32::from_black_alpha(170), app.has_wgpu);
    p.rect_filled(
        Rect::from_min_size(bg.min, vec2(5.0, bg.height())),
        2.0,
        color,
    );
    p.galley(bg.min + vec2(12.0, 4.0), galley, Color32::WHITE);
    ui.interact(
        bg,
        ui.scope_id().with(("pane title", pane)),
        egui::Sense::hover(),
    )
    .widget_info(|| egui::WidgetInfo::labeled(egui::Role::Label, true, title.as_str()));
}

/// A colour bar and marker keys in the view's top-left corner.
fn legend_ui(app: &IacaApp, ui: &Ui, rect: Rect, pane: Pane) {
    let p = ui.painter_at(rect);
    let panel = legend_rect(app, rect, pane);
    crate::widgets::fill_rect(&p, panel, Color32::from_black_alpha(150), app.has_wgpu);
    let font = FontId::proportional(13.0);
    let mut y = panel.top() + 10.0;
    let x = panel.left() + 10.0;
    if heat_shown(app, pane) {
        let scale = app.pane_snapshot(pane).map(|snap| snap.heat_scale);
        p.text(
            pos2(x, y),
            Align2::LEFT_TOP,
            "Pheromone τ (log scale)",
            font.clone(),
            Color32::WHITE,
        );
        y += 18.0;
        // The bar shows the heat as the map does: blended over a mid-grey ground with
        // its opacity, so that its transparent start (τ0) reads as bare terrain.
        let bar = Rect::from_min_size(pos2(x, y), vec2(LEGEND_BAR_W, 10.0));
        let ground = [120.0f32, 118.0, 110.0];
        let n = 48;
        for k in 0..n {
            let v = (k as f32 + 0.5) / n as f32;
            let (c, w) = (heat::color(v), heat::weight(v));
            let mix = |h: u8, g: f32| (g + (f32::from(h) - g) * w).round() as u8;
            let seg = Rect::from_min_max(
                pos2(bar.left() + bar.width() * k as f32 / n as f32, bar.top()),
                pos2(
                    bar.left() + bar.width() * (k + 1) as f32 / n as f32,
                    bar.bottom(),
                ),
            );
            p.rect_filled(
                seg,
                0.0,
                Color32::from_rgb(
                    mix(c.r(), ground[0]),
                    mix(c.g(), ground[1]),
                    mix(c.b(), ground[2]),
                ),
            );
        }
        let uniform = app.pane_snapshot(pane).and_then(|snap| snap.uniform_tau);
        if let Some(tau) = uniform {
            p.text(
                pos2(bar.left(), bar.bottom() + 2.0),
                Align2::LEFT_TOP,
                format!("uniform, τ = {}: not drawn", tau_label(tau)),
                FontId::proportional(11.0),
                Color32::GRAY,
            );
        } else if let Some(scale) = scale {
            let small = FontId::proportional(11.0);
            let ticks = [
                (0.0, Align2::LEFT_TOP, tau_label(scale.tau_lo)),
                (0.5, Align2::CENTER_TOP, tau_label(scale.tau_at(0.5))),
                (1.0, Align2::RIGHT_TOP, tau_label(scale.tau_hi)),
            ];
            for (v, align, text) in ticks {
                let at = pos2(bar.left() + bar.width() * v, bar.bottom() + 2.0);
                p.line_segment(
                    [pos2(at.x, bar.top()), pos2(at.x, bar.bottom() + 1.0)],
                    Stroke::new(1.0, Color32::from_white_alpha(90)),
                );
                p.text(at, align, text, small.clone(), Color32::GRAY);
            }
        }
        y += 28.0;
    }
    // Each key is painted, and named for accesskit (the tests query it by label).
    let key = |y: f32, color: Color32, label: &str, kind: Key| {
        let (a, b) = (pos2(x, y + 7.0), pos2(x + 18.0, y + 7.0));
        match kind {
            Key::Swatch => {
                p.rect_filled(
                    Rect::from_min_size(pos2(x + 4.0, y + 1.0), vec2(10.0, 12.0)),
                    2.0,
                    color,
                );
            }
            Key::Line(w) => {
                p.line_segment([a, b], Stroke::new(w, color));
            }
            Key::Dashed => {
                p.extend(egui::Shape::dashed_line(
                    &[a, b],
                    Stroke::new(3.0, color),
                    5.0,
                    3.0,
                ));
            }
            Key::Ring => {
                p.circle_stroke(pos2(x + 9.0, y + 7.0), 6.0, Stroke::new(2.5, color));
            }
        }
        p.text(
            pos2(x + 26.0, y),
            Align2::LEFT_TOP,
            label,
            font.clone(),
            Color32::WHITE,
        );
        let row = Rect::from_min_size(pos2(x, y), vec2(panel.width() - 20.0, 16.0));
        ui.interact(
            row,
            ui.scope_id().with(("legend", label, pane)),
            egui::Sense::hover(),
        )
        .widget_info(|| egui::WidgetInfo::labeled(egui::Role::Label, true, label));
    };
    for (k, (color, label, kind)) in legend_keys(app, Some(pane)).into_iter().enumerate() {
        key(y + 18.0 * k as f32, color, &label, kind);
    }
}

/// The legend as an exported picture carries it: the keys of what is drawn (without
/// the selection, which a picture does not show), in the view's colours.
pub fn picture_legend(app: &IacaApp) -> Vec<render::annotate::LegendKey> {
    legend_keys(app, None)
        .into_iter()
        .filter(|(_, label, _)| label != "Selection")
        .map(|(c, label, kind)| render::annotate::LegendKey {
            label,
            rgb: [c.r(), c.g(), c.b()],
            line: matches!(kind, Key::Line(_) | Key::Dashed),
        })
        .collect()
}

/// The legend keys of a flight over drifting cells beside the start and the goal:
/// what `o` (its overlays at a moment) draws.
fn flight_keys(o: &render::Overlays, l: crate::Layers) -> Vec<(Color32, String, Key)> {
    let mut keys = Vec::new();
    if o.best.is_some() {
        keys.push((palette::BEST, "Plan in force".into(), Key::Line(4.0)));
    }
    if !o.abandoned.is_empty() {
        keys.push((
            palette::GHOST,
            "Given up at a replan".into(),
            Key::Line(2.0),
        ));
    }
    if o.track.is_some() {
        keys.push((palette::TRACK, "Track flown".into(), Key::Line(2.0)));
    }
    if !o.intrusions.is_empty() {
        keys.push((
            palette::INTRUSION,
            "Inside a wind shear".into(),
            Key::Line(4.0),
        ));
    }
    if l.cylinders {
        keys.push((
            Color32::from_rgba_unmultiplied(130, 160, 255, 170),
            "Wind-shear area".into(),
            Key::Swatch,
        ));
    }
    keys
}

/// A flight picture's legend: start, goal and what `o` (the flight's overlays at its
/// landing) draws.
pub fn flight_picture_legend(
    o: &render::Overlays,
    l: crate::Layers,
) -> Vec<render::annotate::LegendKey> {
    let rgb = |c: [u8; 3]| Color32::from_rgb(c[0], c[1], c[2]);
    [
        (rgb(START_COLOR), "Start".to_owned(), Key::Swatch),
        (rgb(GOAL_COLOR), "Goal".to_owned(), Key::Swatch),
    ]
    .into_iter()
    .chain(flight_keys(o, l))
    .map(|(c, label, kind)| render::annotate::LegendKey {
        label,
        rgb: [c.r(), c.g(), c.b()],
        line: matches!(kind, Key::Line(_) | Key::Dashed),
    })
    .collect()
}

/// How a legend key is drawn.
#[derive(Clone, Copy)]
enum Key {
    /// A filled square.
    Swatch,
    /// A line of this width.
    Line(f32),
    /// A dashed line.
    Dashed,
    /// A ring, as the selection's outline.
    Ring,
}

/// The legend's keys, top to bottom: colour, label, look, of a pane (`None`: of an
/// exported picture, which draws the rival's best path over the colony's). Side by side
/// names each pane's best path (both in a picture), the ghost layer its path when one is
/// drawn (in the main pane).
fn legend_keys(app: &IacaApp, pane: Option<Pane>) -> Vec<(Color32, String, Key)> {
    let rgb = |c: [u8; 3]| Color32::from_rgb(c[0], c[1], c[2]);
    let mut keys: Vec<(Color32, String, Key)> = vec![
        (rgb(START_COLOR), "Start".into(), Key::Swatch),
        (rgb(GOAL_COLOR), "Goal".into(), Key::Swatch),
    ];
    let l = &app.state.layers;
    if pane != Some(Pane::Rival) && app.view.flight_shown() {
        keys.extend(flight_keys(app.view.overlays(), *l));
        if l.cylinders {
            keys.push((palette::DRIFT, "Drift in 15 min".into(), Key::Line(2.0)));
        }
        return keys;
    }
    match super::rival::rival_label(app) {
        Some(rival) => {
            if pane != Some(Pane::Rival) {
                keys.push((
                    super::rival::colors(app)[0],
                    super::rival::main_best_label(app),
                    Key::Line(4.0),
                ));
            }
            if pane != Some(Pane::Main) {
                keys.push((super::rival::colors(app)[1], rival, Key::Line(4.0)));
            }
        }
        None => keys.push((palette::BEST, "Best path".into(), Key::Line(4.0))),
    }
    if pane != Some(Pane::Rival) && super::rival::shown_ghost(app).is_some() {
        keys.push((
            palette::GHOST,
            super::rival::GHOST_LABEL.into(),
            Key::Line(2.0),
        ));
    }
    // Only what the view draws now: a key for a hidden layer or an absent object
    // explains nothing.
    if l.track
        && let Some(t) = app.view.track(pane.unwrap_or(Pane::Main))
    {
        keys.push(if t.flyable() {
            (palette::TRACK, "Flyable track".into(), Key::Line(2.0))
        } else {
            (
                palette::TRACK_WARNING,
                "Track not flyable".into(),
                Key::Line(2.0),
            )
        });
    }
    if l.optimum && app.doc.optimum().is_some() {
        keys.push((palette::OPTIMUM, "Optimum".into(), Key::Dashed));
    }
    if l.tours {
        keys.push((palette::TOUR, "Ant tours".into(), Key::Line(1.5)));
        keys.push((palette::DEAD_ANT, "Dead ants".into(), Key::Line(1.5)));
    }
    if !app.present.on && app.edit.selection.is_some() {
        keys.push((palette::SELECTION, "Selection".into(), Key::Ring));
    }
    if l.cylinders && !app.doc.scenario.wind_shears.is_empty() {
        keys.push((
            Color32::from_rgba_unmultiplied(130, 160, 255, 170),
            "Wind-shear area".into(),
            Key::Swatch,
        ));
        if crate::drift::drifts(&app.doc.scenario) {
            keys.push((palette::DRIFT, "Drift in 15 min".into(), Key::Line(2.0)));
        }
    }
    if l.blocked && app.doc.world.blocked_count() > 0 {
        keys.push((
            Color32::from_rgb(205, 30, 25),
            "Blocked / above ceiling".into(),
            Key::Swatch,
        ));
    }
    keys
}

#[cfg(test)]
mod tests {
    use super::*;
    use iaca::Scenario;

    #[test]
    fn picking_finds_the_terrain_point_under_the_pointer() {
        let world = iaca::World::new(&Scenario::paper()).expect("world");
        let cam = iaca_render::OrbitCamera::default_for(&world);
        let viewport = [900.0, 600.0];
        for p in [[60.9, 63.2], [45.0, 50.0], [80.0, 80.0]] {
            let z = world.terrain().altitude_km(p[0], p[1]);
            let px = cam
                .project_km([p[0], p[1], z], viewport, 8.0)
                .expect("on screen");
            let g = pick_ground(&world, &cam, px, viewport, 8.0).expect("the ray hits the terrain");
            assert!(
                (g[0] - p[0]).hypot(g[1] - p[1]) < 0.5,
                "picked {g:?} for {p:?}"
            );
        }
        // Above the horizon there is no ground.
        assert_eq!(pick_ground(&world, &cam, [450.0, 1.0], viewport, 8.0), None);
    }
}
