//! The 2D top view: terrain and pheromone as a texture at grid resolution,
//! threats, paths and ants drawn with egui's painter, and a hover readout of
//! what is under the cursor (position, altitude, blocked and why, τ).

use egui::{
    Align2, Color32, ColorImage, FontId, PointerButton, Pos2, Rect, Sense, Shape, Stroke, Ui, pos2,
    vec2,
};
use iaca::{NodeId, World};

use super::command::{EditCommand, ViewCommand};
use super::edit::Selection;
use super::hover::{hover_box_ui, tooltip_painter};
use super::state::{Layers, MAX_TOP_ZOOM, TopZoom};
use super::view_cache::Pane;
use super::worker::IterSnapshot;
use super::{AppCommand, CommandSink, IacaApp, interact};
use iaca_render::heat;
use iaca_render::palette;
use iaca_render::{GOAL_COLOR, START_COLOR};

/// Maps km on the ground to screen points, keeping the aspect ratio: the map fitted to
/// its pane, then zoomed and panned ([`TopZoom`]).
#[derive(Debug, Clone, Copy)]
pub struct TopTransform {
    /// Screen rect of the area `[0, X] × [0, Y]` as zoomed and panned.
    pub area: Rect,
    /// `[X, Y]` in km.
    pub extent_km: [f32; 2],
    /// The pane the area is fitted into.
    pub pane: Rect,
    /// Screen rect of the area fitted to the pane (zoom 1, centred).
    pub fitted: Rect,
}

/// Zoom of one wheel notch in the top view, as in the 3D view.
pub const TOP_ZOOM_PER_NOTCH: f32 = 1.1;

impl TopTransform {
    /// Fit the area of `world` into `rect`: centred, its aspect kept, as large as fits
    /// with a 4 px margin.
    pub fn fit(world: &World, rect: Rect) -> Self {
        let [x, y] = world.scenario().space.extent_km.map(|v| v as f32);
        let scale = ((rect.width() - 8.0) / x)
            .min((rect.height() - 8.0) / y)
            .max(0.01);
        let area = Rect::from_center_size(rect.center(), vec2(x * scale, y * scale));
        Self {
            area,
            extent_km: [x, y],
            pane: rect,
            fitted: area,
        }
    }

    /// The fitted view of `world` in `rect`, zoomed and panned by `zoom` (held to its
    /// ranges first; `None`: fitted).
    pub fn view(world: &World, rect: Rect, zoom: Option<TopZoom>) -> Self {
        let fit = Self::fit(world, rect);
        let Some(z) = zoom else {
            return fit;
        };
        let z = z.clamped(fit.extent_km.map(f64::from));
        let size = fit.fitted.size() * z.factor;
        let ppk = vec2(size.x / fit.extent_km[0], size.y / fit.extent_km[1]);
        let c = rect.center();
        let left = c.x - z.center_km[0] as f32 * ppk.x;
        let bottom = c.y + z.center_km[1] as f32 * ppk.y;
        Self {
            area: Rect::from_min_size(pos2(left, bottom - size.y), size),
            ..fit
        }
    }

    /// The zoom and pan this transform shows.
    pub fn zoom(&self) -> TopZoom {
        TopZoom {
            factor: self.area.width() / self.fitted.width().max(1e-6),
            center_km: self.km_from_screen(self.pane.center()),
        }
    }

    /// Screen points per km at zoom `factor`.
    fn px_per_km_at(&self, factor: f32) -> f32 {
        self.fitted.width() / self.extent_km[0] * factor
    }

    /// The zoom after `notches` wheel notches (positive: in) at screen point `at`: each
    /// notch 10 % larger, the ground point under `at` staying under it.
    pub fn zoomed_at(&self, at: Pos2, notches: f32) -> TopZoom {
        let z = self.zoom();
        let g = self.km_from_screen(at);
        let factor = (z.factor * TOP_ZOOM_PER_NOTCH.powf(notches)).clamp(1.0, MAX_TOP_ZOOM);
        let ppk = f64::from(self.px_per_km_at(factor));
        let c = self.pane.center();
        TopZoom {
            factor,
            center_km: [
                g[0] + f64::from(c.x - at.x) / ppk,
                g[1] - f64::from(c.y - at.y) / ppk,
            ],
        }
        .clamped(self.extent_km.map(f64::from))
    }

    /// The zoom after the map was dragged by `delta` screen points.
    pub fn panned(&self, delta: egui::Vec2) -> TopZoom {
        let z = self.zoom();
        let ppk = f64::from(self.px_per_km_at(z.factor));
        TopZoom {
            factor: z.factor,
            center_km: [
                z.center_km[0] - f64::from(delta.x) / ppk,
                z.center_km[1] + f64::from(delta.y) / ppk,
            ],
        }
        .clamped(self.extent_km.map(f64::from))
    }

    /// Screen position of a ground point.
    pub fn screen_from_km(&self, p_km: [f64; 2]) -> Pos2 {
        pos2(
            self.area.left() + p_km[0] as f32 / self.extent_km[0] * self.area.width(),
            self.area.bottom() - p_km[1] as f32 / self.extent_km[1] * self.area.height(),
        )
    }
    /// Ground point of a screen position.
    pub fn km_from_screen(&self, p: Pos2) -> [f64; 2] {
        [
            f64::from((p.x - self.area.left()) / self.area.width() * self.extent_km[0]),
            f64::from((self.area.bottom() - p.y) / self.area.height() * self.extent_km[1]),
        ]
    }
    /// Screen length of `km` along x.
    pub fn len(&self, km: f64) -> f32 {
        km as f32 / self.extent_km[0] * self.area.width()
    }
}

/// The scale bar's length for screen scale `px_per_km`: the longest 1-2-5 length
/// (…, 0.5, 1, 2, 5, 10, 20, … km) that is at most [`SCALE_BAR_MAX_PX`] long.
pub fn scale_bar_km(px_per_km: f32) -> f64 {
    let max_km = f64::from(SCALE_BAR_MAX_PX / px_per_km.max(1e-6));
    let decade = 10f64.powf(max_km.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&l| l <= max_km * (1.0 + 1e-9))
        .unwrap_or(decade)
}

/// The scale bar's label: `10 km`, `0.5 km`.
pub fn scale_bar_label(length_km: f64) -> String {
    format!("{} km", crate::format::number(length_km))
}

/// The scale bar's largest length on screen, points.
pub const SCALE_BAR_MAX_PX: f32 = 120.0;

/// Colour of the terrain at a node (altitude ramp with hill shading), as in the 3D view.
fn terrain_color(world: &World, node: NodeId) -> [f32; 3] {
    let ceiling = world.scenario().space.ceiling_km;
    let h = (world.terrain_km(node) / ceiling).clamp(0.0, 1.0) as f32;
    let ramp: [(f32, [f32; 3]); 5] = [
        (0.0, [0.30, 0.46, 0.24]),
        (0.25, [0.46, 0.52, 0.28]),
        (0.5, [0.52, 0.42, 0.29]),
        (0.75, [0.55, 0.53, 0.51]),
        (1.0, [0.95, 0.96, 0.98]),
    ];
    let mut c = ramp[0].1;
    for w in ramp.windows(2) {
        if h >= w[0].0 {
            let t = ((h - w[0].0) / (w[1].0 - w[0].0)).clamp(0.0, 1.0);
            c = [0, 1, 2].map(|k| w[0].1[k] + (w[1].1[k] - w[0].1[k]) * t);
        }
    }
    // Hill shading from the north-west.
    let (i, j) = world.node_ij(node);
    let z = |di: i32, dj: i32| {
        world
            .node_at(
                i.saturating_add_signed(di).min(world.nx() - 1),
                j.saturating_add_signed(dj).min(world.ny() - 1),
            )
            .map_or(0.0, |n| world.terrain_km(n))
    };
    let [px, py] = world.pitch_km();
    let gx = (z(1, 0) - z(-1, 0)) / (2.0 * px) * 8.0;
    let gy = (z(0, 1) - z(0, -1)) / (2.0 * py) * 8.0;
    let shade = (1.0 - 0.25 * (gx - gy) as f32).clamp(0.75, 1.2);
    c.map(|v| (v * shade).clamp(0.0, 1.0))
}

/// The top view's texture at grid resolution: terrain, the pheromone of `snap` and the
/// blocked nodes, as `layers` asks (the app's [`super::ViewCache`] makes it).
pub fn node_image(
    world: &World,
    snap: Option<&std::sync::Arc<IterSnapshot>>,
    layers: Layers,
) -> ColorImage {
    let (nx, ny) = (world.nx() as usize, world.ny() as usize);
    let tau = snap
        .filter(|_| layers.heatmap)
        .map(|s| s.heat_scale.intensities(&s.pheromone.values()));
    let mut pixels = Vec::with_capacity(nx * ny);
    for r in 0..ny {
        let j = ny - 1 - r;
        for i in 0..nx {
            let node = (j * nx + i) as NodeId;
            let mut c = terrain_color(world, node);
            if let Some(&t) = tau.as_ref().and_then(|t| t.get(node as usize))
                && t > 0.0
            {
                let (heat, wgt) = (heat::color(t), heat::weight(t));
                let h = [heat.r(), heat.g(), heat.b()].map(|v| f32::from(v) / 255.0);
                c = [0, 1, 2].map(|k| c[k] + (h[k] - c[k]) * wgt);
            }
            if layers.blocked && world.is_blocked(node) {
                c = [
                    c[0] * 0.35 + 0.8 * 0.65,
                    c[1] * 0.35 + 0.05,
                    c[2] * 0.35 + 0.04,
                ];
            }
            let b = c.map(|v| (v.clamp(0.0, 1.0) * 255.0) as u8);
            pixels.push(Color32::from_rgb(b[0], b[1], b[2]));
        }
    }
    ColorImage::new([nx, ny], pixels)
}

/// Draw the top view of `pane` (the colony's, or the side-by-side rival's) into `rect`
/// and turn its pointer input into commands; returns where the area was drawn.
pub fn top_view_ui(
    app: &IacaApp,
    sink: &mut CommandSink,
    ui: &mut Ui,
    rect: Rect,
    pane: Pane,
) -> TopTransform {
    let world = app.doc.world.clone();
    let tf = TopTransform::view(&world, rect, app.state.top_zoom);
    let resp = ui.interact(
        rect,
        ui.scope_id().with(("topview", pane)),
        Sense::click_and_drag(),
    );
    let km_per_px = f64::from(tf.extent_km[0] / tf.area.width().max(1.0));
    let mut edit = interact::PointerEdit::of(&app.edit);
    // A double-click resets the zoom and must not change the selection, but its first
    // click has selected already: remember the selection before each single click.
    let before_click = resp.id.with("selection before click");
    if resp.clicked() && !resp.double_clicked() {
        ui.data_mut(|d| d.insert_temp(before_click, edit.selected()));
    }
    let edited = interact::edit_input(
        app,
        &mut edit,
        sink,
        ui,
        &resp,
        &|p| Some(tf.km_from_screen(p)),
        8.0 * km_per_px,
    );
    zoom_input(app, sink, ui, &resp, &tf, edited, before_click);
    let painter = ui.painter_at(tf.pane);
    crate::widgets::fill_rect(
        &painter,
        tf.pane,
        Color32::from_rgb(18, 20, 26),
        app.has_wgpu,
    );

    // The texture follows what the overlays show (run, iteration, layers, world); the
    // app remade it before the views ran.
    let [px, py] = world.pitch_km();
    let img_rect = Rect::from_min_max(
        tf.screen_from_km([-px / 2.0, world.ny() as f64 * py - py / 2.0]),
        tf.screen_from_km([world.nx() as f64 * px - px / 2.0, -py / 2.0]),
    );
    if let Some(picture) = app.view.top_texture(pane) {
        if let Some(tex) = &picture.texture {
            painter.image(
                tex.id(),
                img_rect,
                Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0)),
                Color32::WHITE,
            );
        } else if let Some(cb) = iaca_render::picture(
            img_rect,
            tf.pane,
            pane as u64,
            picture.generation,
            picture.image.clone(),
        ) {
            painter.add(cb);
        }
    }
    painter.rect_stroke(
        tf.area,
        0.0,
        Stroke::new(1.0, Color32::from_gray(90)),
        egui::StrokeKind::Outside,
    );

    // Threats: where a flight over drifting cells has them at its moment, each
    // drifting cell with its velocity arrow.
    let s = world.scenario();
    let (overlays, _) = app.view.pane_overlays(pane);
    if app.state.layers.cylinders {
        for (i, w) in s.wind_shears.iter().enumerate() {
            let center_km = overlays.wind_shear_center_km(i, w.center_km);
            let c = tf.screen_from_km(center_km);
            painter.circle(
                c,
                tf.len(w.radius_km),
                Color32::from_rgba_unmultiplied(90, 130, 255, 40),
                Stroke::new(1.5, Color32::from_rgb(130, 170, 255)),
            );
            if let Some([tail, tip]) = interact::drift_arrow_km(w, center_km) {
                arrow_ui(
                    &painter,
                    tf.screen_from_km(tail),
                    tf.screen_from_km(tip),
                    palette::DRIFT,
                );
            }
        }
    }
    let labels = top_labels(ui.ctx(), app, &tf);
    for p in &s.peaks {
        let c = tf.screen_from_km(p.center_km);
        let tri = vec![c + vec2(0.0, -7.0), c + vec2(6.0, 5.0), c + vec2(-6.0, 5.0)];
        painter.add(Shape::convex_polygon(
            tri,
            Color32::from_rgb(235, 225, 210),
            Stroke::new(1.0, Color32::BLACK),
        ));
    }
    for (_, r, text) in &labels.peaks {
        painter.text(
            r.min,
            Align2::LEFT_TOP,
            text,
            FontId::proportional(PEAK_LABEL_PT),
            Color32::from_white_alpha(200),
        );
    }

    for sel in edit.selected() {
        highlight_ui(app, &painter, &tf, sel, edit.selection == Some(sel));
    }

    // Paths (a flight over drifting cells draws its own, from the overlays).
    let flight = pane == Pane::Main && app.view.flight_shown();
    let snap = app.pane_snapshot(pane).cloned().filter(|_| !flight);
    let line = |nodes: &[NodeId]| {
        nodes
            .iter()
            .map(|&n| tf.screen_from_km(world.node_pos_km(n)))
            .collect::<Vec<_>>()
    };
    if let Some(snap) = &snap {
        if app.state.layers.tours {
            for t in &snap.tours {
                let color = if t.reached {
                    palette::TOUR.gamma_multiply(0.4)
                } else {
                    palette::DEAD_ANT.gamma_multiply(0.4)
                };
                painter.add(Shape::line(line(&t.nodes), Stroke::new(1.0, color)));
            }
        }
        if app.state.layers.optimum
            && let Some(o) = app.doc.optimum()
        {
            painter.extend(Shape::dashed_line(
                &line(o),
                Stroke::new(2.0, palette::OPTIMUM),
                6.0,
                4.0,
            ));
        }
        // The ghost (faint) under the colony's best path; the rival's pane draws its
        // best path in its own colour.
        if pane == Pane::Main
            && let Some(g) = super::rival::shown_ghost(app)
        {
            painter.add(Shape::line(
                line(&g.nodes),
                Stroke::new(2.0, palette::GHOST.gamma_multiply(0.6)),
            ));
        }
        if pane == Pane::Rival
            && app.state.layers.best
            && let Some(b) = &snap.best
        {
            best_line(&painter, line(&b.nodes), super::rival::colors(app)[1]);
        }
        if pane == Pane::Main
            && app.state.layers.best
            && let Some(b) = &snap.best
        {
            best_line(&painter, line(&b.nodes), super::rival::colors(app)[0]);
        }
    }
    let to_screen = |line: &[[f32; 3]]| -> Vec<Pos2> {
        line.iter()
            .map(|p| tf.screen_from_km([f64::from(p[0]), f64::from(p[1])]))
            .collect()
    };
    if flight {
        for a in &overlays.abandoned {
            painter.add(Shape::line(
                to_screen(a),
                Stroke::new(2.0, palette::GHOST.gamma_multiply(0.5)),
            ));
        }
        if let Some(b) = &overlays.best {
            best_line(&painter, to_screen(b), super::rival::colors(app)[0]);
        }
    }
    // The flyable track: thin, over the best path.
    if let Some(track) = &overlays.track {
        let color = if overlays.track_warning {
            palette::TRACK_WARNING
        } else {
            palette::TRACK
        };
        painter.add(Shape::line(
            track
                .iter()
                .map(|p| tf.screen_from_km([f64::from(p[0]), f64::from(p[1])]))
                .collect(),
            Stroke::new(1.2, color),
        ));
    }
    for i in &overlays.intrusions {
        painter.add(Shape::line(
            to_screen(i),
            Stroke::new(4.0, iaca_render::palette::INTRUSION),
        ));
    }
    for (ants, color) in [
        (&overlays.ants, palette::ANT),
        (&overlays.dead_ants, palette::DEAD_ANT),
    ] {
        for ant in ants {
            painter.circle_filled(
                tf.screen_from_km([f64::from(ant[0]), f64::from(ant[1])]),
                3.0,
                color,
            );
        }
    }
    // The flying aircraft: a small arrowhead along its heading, a fixed size on screen.
    if let Some(aircraft) = &overlays.aircraft {
        let length_km = AIRCRAFT_PX / tf.len(1.0).max(1e-6);
        let outline: Vec<Pos2> = iaca_render::aircraft_outline_km(aircraft, length_km)
            .iter()
            .map(|p| tf.screen_from_km([f64::from(p[0]), f64::from(p[1])]))
            .collect();
        // Nose, right tip, notch and left tip: two convex halves, one outline.
        for half in [[0, 1, 2], [0, 2, 3]] {
            painter.add(Shape::convex_polygon(
                half.iter().map(|&k| outline[k]).collect(),
                iaca_render::palette::AIRCRAFT,
                Stroke::NONE,
            ));
        }
        let mut closed = outline.clone();
        closed.push(outline[0]);
        painter.add(Shape::line(closed, Stroke::new(1.5, palette::HALO)));
    }
    let rgb = |c: [u8; 3]| Color32::from_rgb(c[0], c[1], c[2]);
    for ((node, color), (r, name)) in [
        (world.start(), rgb(START_COLOR)),
        (world.goal(), rgb(GOAL_COLOR)),
    ]
    .into_iter()
    .zip(&labels.names)
    {
        let c = tf.screen_from_km(world.node_pos_km(node));
        painter.circle(c, 7.0, color, Stroke::new(2.0, Color32::BLACK));
        painter.text(
            r.min,
            Align2::LEFT_TOP,
            *name,
            FontId::proportional(NAME_PT),
            Color32::WHITE,
        );
    }
    scale_bar_ui(&painter, &tf, app.has_wgpu);
    let title = if app.rival.on() {
        let titles = super::rival::pane_titles(app);
        let t = if pane == Pane::Main {
            &titles[0]
        } else {
            &titles[1]
        };
        format!("Top view · {t}")
    } else {
        "Top view".to_owned()
    };
    painter.text(
        rect.left_top() + vec2(10.0, 8.0),
        Align2::LEFT_TOP,
        title,
        FontId::proportional(13.0),
        Color32::from_white_alpha(160),
    );

    legend_ui(app, ui, &painter, rect, pane);

    if let Some(pos) = resp.hover_pos() {
        hover_readout_ui(app, ui, &painter, &tf, pos);
    }
    tf
}

/// The top view's legend of the compared paths (side by side, the ghost), under its
/// title; nothing when neither shows.
fn legend_ui(app: &IacaApp, ui: &Ui, painter: &egui::Painter, rect: Rect, pane: Pane) {
    let mut keys: Vec<(Color32, String, f32)> = Vec::new();
    if let Some(rival) = super::rival::rival_label(app) {
        keys.push(match pane {
            Pane::Main => (
                super::rival::colors(app)[0],
                super::rival::main_best_label(app),
                3.0,
            ),
            Pane::Rival => (super::rival::colors(app)[1], rival, 3.0),
        });
    }
    if pane == Pane::Main && super::rival::shown_ghost(app).is_some() {
        keys.push((
            palette::GHOST.gamma_multiply(0.6),
            super::rival::GHOST_LABEL.to_owned(),
            2.0,
        ));
    }
    if keys.is_empty() {
        return;
    }
    let font = FontId::proportional(12.0);
    let origin = rect.left_top() + vec2(10.0, 28.0);
    let panel = Rect::from_min_size(origin, vec2(170.0, 8.0 + 16.0 * keys.len() as f32));
    crate::widgets::fill_rect(painter, panel, Color32::from_black_alpha(150), app.has_wgpu);
    for (k, (color, label, width)) in keys.iter().enumerate() {
        let y = panel.top() + 4.0 + 16.0 * k as f32;
        let x = panel.left() + 6.0;
        painter.line_segment(
            [pos2(x, y + 7.0), pos2(x + 18.0, y + 7.0)],
            Stroke::new(*width, *color),
        );
        painter.text(
            pos2(x + 24.0, y),
            Align2::LEFT_TOP,
            label,
            font.clone(),
            Color32::WHITE,
        );
        let row = Rect::from_min_size(pos2(x, y), vec2(panel.width() - 12.0, 14.0));
        ui.interact(
            row,
            ui.scope_id().with(("top legend", k, pane)),
            Sense::hover(),
        )
        .widget_info(|| egui::WidgetInfo::labeled(egui::Role::Label, true, label.as_str()));
    }
}

fn hover_readout_ui(app: &IacaApp, ui: &Ui, painter: &egui::Painter, tf: &TopTransform, pos: Pos2) {
    let ground = tf.km_from_screen(pos);
    if let Some(node) = hover_box_ui(app, &tooltip_painter(ui), pos, ground) {
        let c = tf.screen_from_km(app.doc.world.node_pos_km(node));
        painter.circle_stroke(c, 5.0, Stroke::new(1.5, Color32::WHITE));
    }
}

/// Outline of a selected object, and the resize handle of the `primary` one.
fn highlight_ui(
    app: &IacaApp,
    painter: &egui::Painter,
    tf: &TopTransform,
    sel: Selection,
    primary: bool,
) {
    let Some(c) = interact::center_km(app, sel) else {
        return;
    };
    let accent = palette::SELECTION;
    let centre = tf.screen_from_km(c);
    match sel {
        Selection::Peak(i) => {
            let Some(p) = app.doc.scenario.peaks.get(i) else {
                return;
            };
            let pts: Vec<Pos2> = (0..=64)
                .map(|k| {
                    let a = f64::from(k) / 64.0 * std::f64::consts::TAU;
                    tf.screen_from_km([
                        c[0] + p.spread_km[0] * a.cos(),
                        c[1] + p.spread_km[1] * a.sin(),
                    ])
                })
                .collect();
            painter.extend(Shape::dashed_line(&pts, Stroke::new(1.5, accent), 5.0, 4.0));
        }
        Selection::WindShear(i) => {
            let Some(w) = app.doc.scenario.wind_shears.get(i) else {
                return;
            };
            painter.circle_stroke(centre, tf.len(w.radius_km), Stroke::new(2.5, accent));
            // A still cell's drift handle: drag it out to set a drift.
            if primary
                && !w.moves()
                && let Some(h) = interact::drift_handle_km(app, sel)
            {
                painter.circle(
                    tf.screen_from_km(h),
                    4.5,
                    Color32::from_black_alpha(120),
                    Stroke::new(1.5, palette::DRIFT),
                );
            }
        }
        Selection::Start | Selection::Goal => {
            painter.circle_stroke(centre, 11.0, Stroke::new(2.5, accent));
        }
    }
    if primary && let Some(h) = interact::handle_km(app, sel) {
        let hp = tf.screen_from_km(h);
        painter.line_segment([centre, hp], Stroke::new(1.0, accent));
        painter.circle(hp, 5.0, Color32::WHITE, Stroke::new(2.0, accent));
    }
}

/// The wheel zooms about the pointer (unless it edited the selected object), a right or
/// middle drag pans, a double-click goes back to the fitted map (the selection as it was
/// before the double-click's first click). One zoom for both panes side by side.
fn zoom_input(
    app: &IacaApp,
    sink: &mut CommandSink,
    ui: &Ui,
    resp: &egui::Response,
    tf: &TopTransform,
    edited: bool,
    before_click: egui::Id,
) {
    let mut zoom = app.state.top_zoom;
    if resp.hovered()
        && !edited
        && let Some(at) = resp.hover_pos()
    {
        let (notches, _) = interact::wheel_notches(ui);
        if notches != 0.0 {
            zoom = Some(tf.zoomed_at(at, notches));
        }
    }
    if resp.dragged_by(PointerButton::Secondary) || resp.dragged_by(PointerButton::Middle) {
        // egui reports a drag once the pointer has moved a little: its first frame
        // takes the whole way from the press, so the map stays under the pointer.
        let since_press = ui.input(|i| {
            i.pointer
                .press_origin()
                .zip(i.pointer.latest_pos())
                .map(|(from, to)| to - from)
        });
        let delta = match since_press {
            Some(d) if resp.drag_started() => d,
            _ => resp.drag_delta(),
        };
        if delta != egui::Vec2::ZERO {
            zoom = Some(tf.panned(delta));
        }
    }
    if resp.double_clicked() {
        zoom = None;
        let restored = ui
            .data(|d| d.get_temp::<Vec<Selection>>(before_click))
            .unwrap_or_else(|| app.edit.selected());
        sink.push(AppCommand::Edit(EditCommand::SelectAll(restored)));
    }
    if zoom != app.state.top_zoom {
        sink.push(AppCommand::View(ViewCommand::SetTopZoom(zoom)));
        ui.ctx().request_repaint();
    }
}

/// Font size of a peak's height label, points.
const PEAK_LABEL_PT: f32 = 11.0;
/// Font size of the Start and Goal names, points.
const NAME_PT: f32 = 13.0;

/// Where the top view puts its markers and labels (screen rects).
#[derive(Debug, Clone, PartialEq)]
pub struct TopLabels {
    /// The peaks' triangles and the start's and goal's discs.
    pub markers: Vec<Rect>,
    /// The Start and Goal names, in that order.
    pub names: Vec<(Rect, &'static str)>,
    /// The peaks' height labels that fit: the peak's index, where, the text.
    pub peaks: Vec<(usize, Rect, String)>,
}

/// Whether two rects share more than an edge.
pub fn rects_overlap(a: Rect, b: Rect) -> bool {
    let i = a.intersect(b);
    i.width() > 0.0 && i.height() > 0.0
}

/// The first of `candidates` inside `pane` that overlaps none of `taken`.
fn first_free(
    candidates: impl IntoIterator<Item = Rect>,
    pane: Rect,
    taken: &[Rect],
) -> Option<Rect> {
    candidates
        .into_iter()
        .find(|r| pane.contains_rect(*r) && !taken.iter().any(|t| rects_overlap(*r, *t)))
}

/// Lay out the top view's labels: the Start and Goal names at the first of right, left,
/// above, below and the diagonals of their disc that lies in the pane and covers no
/// marker or name (right where none does), then each peak's height at the first of its
/// candidate places (right of its marker, left, above, below) that lies in the pane and
/// overlaps no marker, no name and no label placed before; a label that fits nowhere is
/// left out (the inspector and the 3D view show every height).
pub fn top_labels(ctx: &egui::Context, app: &IacaApp, tf: &TopTransform) -> TopLabels {
    let world = &app.doc.world;
    let s = world.scenario();
    let size = |text: &str, pt: f32| {
        ctx.fonts_mut(|f| {
            f.layout_no_wrap(text.to_owned(), FontId::proportional(pt), Color32::WHITE)
                .size()
        })
    };
    let pane = tf.pane;
    let peak_marker = |c: Pos2| Rect::from_min_max(c + vec2(-6.0, -7.0), c + vec2(6.0, 5.0));
    let mut markers: Vec<Rect> = s
        .peaks
        .iter()
        .map(|p| peak_marker(tf.screen_from_km(p.center_km)))
        .collect();
    let mut names = Vec::new();
    let ends = [(world.start(), "Start"), (world.goal(), "Goal")];
    for (node, _) in ends {
        let c = tf.screen_from_km(world.node_pos_km(node));
        markers.push(Rect::from_center_size(c, vec2(18.0, 18.0)));
    }
    // Start and Goal first, each at the first of right, left, above, below and the
    // diagonals of its marker that covers no marker and stays in the pane (right where
    // none does).
    for (node, name) in ends {
        let c = tf.screen_from_km(world.node_pos_km(node));
        let sz = size(name, NAME_PT);
        let candidates = [
            pos2(c.x + 10.0, c.y - 0.5 * sz.y),
            pos2(c.x - 10.0 - sz.x, c.y - 0.5 * sz.y),
            pos2(c.x - 0.5 * sz.x, c.y - 10.0 - sz.y),
            pos2(c.x - 0.5 * sz.x, c.y + 10.0),
            // Diagonally, for a marker at the pane's edge.
            pos2(c.x + 4.0, c.y - 10.0 - sz.y),
            pos2(c.x + 4.0, c.y + 10.0),
            pos2(c.x - 4.0 - sz.x, c.y - 10.0 - sz.y),
            pos2(c.x - 4.0 - sz.x, c.y + 10.0),
        ];
        let rects = candidates.map(|min| Rect::from_min_size(min, sz));
        let taken: Vec<Rect> = markers
            .iter()
            .chain(names.iter().map(|(n, _)| n))
            .copied()
            .collect();
        let r = first_free(rects, pane, &taken)
            .or_else(|| first_free(rects, pane, &[]))
            .unwrap_or(rects[0]);
        names.push((r, name));
    }
    let mut taken: Vec<Rect> = markers.clone();
    taken.extend(names.iter().map(|(r, _)| *r));
    let mut peaks = Vec::new();
    for (i, p) in s.peaks.iter().enumerate() {
        let m = peak_marker(tf.screen_from_km(p.center_km));
        if !pane.intersects(m) {
            continue;
        }
        let text = crate::format::km(p.height_km);
        let sz = size(&text, PEAK_LABEL_PT);
        let gap = 2.0;
        let cy = m.center().y - 0.5 * sz.y;
        let candidates = [
            pos2(m.right() + gap, cy),
            pos2(m.left() - gap - sz.x, cy),
            pos2(m.center().x - 0.5 * sz.x, m.top() - gap - sz.y),
            pos2(m.center().x - 0.5 * sz.x, m.bottom() + gap),
        ];
        let place = first_free(
            candidates.map(|min| Rect::from_min_size(min, sz)),
            pane,
            &taken,
        );
        if let Some(r) = place {
            taken.push(r);
            peaks.push((i, r, text));
        }
    }
    TopLabels {
        markers,
        names,
        peaks,
    }
}

/// Where the scale bar sits in the pane: its left end, and its length in km.
pub fn scale_bar(tf: &TopTransform) -> (Pos2, f64) {
    let ppk = tf.area.width() / tf.extent_km[0];
    (tf.pane.left_bottom() + vec2(12.0, -14.0), scale_bar_km(ppk))
}

/// A best path (screen points): a thick line in `color` over a dark halo.
fn best_line(painter: &egui::Painter, pts: Vec<Pos2>, color: Color32) {
    painter.add(Shape::line(
        pts.clone(),
        Stroke::new(5.0, palette::HALO.gamma_multiply(0.75)),
    ));
    painter.add(Shape::line(pts, Stroke::new(3.0, color)));
}

/// An arrow from `tail` to `tip` (screen), its head a fixed size on screen.
pub fn arrow_ui(painter: &egui::Painter, tail: Pos2, tip: Pos2, color: Color32) {
    let d = tip - tail;
    let len = d.length();
    if len < 1.0 {
        return;
    }
    let u = d / len;
    let n = vec2(-u.y, u.x);
    let head = ARROW_HEAD_PX.min(0.6 * len);
    let base = tip - u * head;
    painter.line_segment([tail, base], Stroke::new(4.0, palette::HALO));
    painter.line_segment([tail, base], Stroke::new(2.0, color));
    painter.add(Shape::convex_polygon(
        vec![tip, base + n * 0.5 * head, base - n * 0.5 * head],
        color,
        Stroke::new(1.0, palette::HALO),
    ));
}

/// A velocity arrow's head, px.
const ARROW_HEAD_PX: f32 = 11.0;

/// The flying aircraft's glyph in the top view, px from nose to wing tips.
const AIRCRAFT_PX: f32 = 22.0;

/// The km scale bar at the pane's bottom left: a 1-2-5 length that follows the zoom.
fn scale_bar_ui(painter: &egui::Painter, tf: &TopTransform, gpu: bool) {
    let (at, km) = scale_bar(tf);
    let len = tf.len(km);
    let stroke = Stroke::new(2.0, Color32::WHITE);
    let back = Rect::from_min_max(at + vec2(-6.0, -22.0), at + vec2(len + 6.0, 6.0));
    crate::widgets::fill_rect(painter, back, Color32::from_black_alpha(150), gpu);
    painter.line_segment([at, at + vec2(len, 0.0)], stroke);
    for x in [0.0, len] {
        painter.line_segment([at + vec2(x, -4.0), at + vec2(x, 0.0)], stroke);
    }
    painter.text(
        at + vec2(0.5 * len, -5.0),
        Align2::CENTER_BOTTOM,
        scale_bar_label(km),
        FontId::proportional(11.0),
        Color32::WHITE,
    );
}
