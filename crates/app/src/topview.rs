//! The 2D top view: terrain and pheromone as a texture at grid resolution,
//! threats, paths and ants drawn with egui's painter, and a hover readout of
//! what is under the cursor (position, altitude, blocked and why, τ).

use egui::{Align2, Color32, ColorImage, FontId, Pos2, Rect, Sense, Shape, Stroke, Ui, pos2, vec2};
use iaca::{NodeId, World};

use super::edit::Selection;
use super::hover::{hover_box_ui, tooltip_painter};
use super::state::Layers;
use super::view_cache::Pane;
use super::worker::IterSnapshot;
use super::{CommandSink, IacaApp, interact};
use iaca_render::heat;
use iaca_render::palette;
use iaca_render::{GOAL_COLOR, START_COLOR};

/// Maps km on the ground to screen points, keeping the aspect ratio.
#[derive(Debug, Clone, Copy)]
pub struct TopTransform {
    /// Screen rect of the area `[0, X] × [0, Y]`.
    pub area: Rect,
    /// `[X, Y]` in km.
    pub extent_km: [f32; 2],
    /// The pane the area is fitted into.
    pub pane: Rect,
}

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
        }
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
            if let Some(t) = tau.as_ref().and_then(|t| t.get(node as usize)) {
                let (heat, wgt) = (heat::color(*t), heat::weight(*t));
                c = [heat.r(), heat.g(), heat.b()]
                    .map(f32::from)
                    .map(|v| v / 255.0)
                    .iter()
                    .zip(c)
                    .map(|(h, base)| base + (h - base) * wgt)
                    .collect::<Vec<_>>()
                    .try_into()
                    .unwrap_or(c);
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
    let tf = TopTransform::fit(&world, rect);
    let resp = ui.interact(
        rect,
        ui.scope_id().with(("topview", pane)),
        Sense::click_and_drag(),
    );
    let km_per_px = f64::from(tf.extent_km[0] / tf.area.width().max(1.0));
    let mut edit = interact::PointerEdit::of(&app.edit);
    interact::edit_input(
        app,
        &mut edit,
        sink,
        ui,
        &resp,
        &|p| Some(tf.km_from_screen(p)),
        8.0 * km_per_px,
    );
    let painter = ui.painter_at(tf.pane);
    painter.rect_filled(tf.pane, 0.0, Color32::from_rgb(18, 20, 26));

    // The texture follows what the overlays show (run, iteration, layers, world); the
    // app remade it before the views ran.
    let [px, py] = world.pitch_km();
    let img_rect = Rect::from_min_max(
        tf.screen_from_km([-px / 2.0, world.ny() as f64 * py - py / 2.0]),
        tf.screen_from_km([world.nx() as f64 * px - px / 2.0, -py / 2.0]),
    );
    if let Some(tex) = app.view.top_texture(pane) {
        painter.image(
            tex.id(),
            img_rect,
            Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0)),
            Color32::WHITE,
        );
    }
    painter.rect_stroke(
        tf.area,
        0.0,
        Stroke::new(1.0, Color32::from_gray(90)),
        egui::StrokeKind::Outside,
    );

    // Threats.
    let s = world.scenario();
    if app.state.layers.cylinders {
        for w in &s.wind_shears {
            let c = tf.screen_from_km(w.center_km);
            painter.circle(
                c,
                tf.len(w.radius_km),
                Color32::from_rgba_unmultiplied(90, 130, 255, 40),
                Stroke::new(1.5, Color32::from_rgb(130, 170, 255)),
            );
        }
    }
    for p in &s.peaks {
        let c = tf.screen_from_km(p.center_km);
        let tri = vec![c + vec2(0.0, -7.0), c + vec2(6.0, 5.0), c + vec2(-6.0, 5.0)];
        painter.add(Shape::convex_polygon(
            tri,
            Color32::from_rgb(235, 225, 210),
            Stroke::new(1.0, Color32::BLACK),
        ));
        // Right of the marker, or left of it where the pane's edge would cut the text.
        let text = crate::format::km(p.height_km);
        let font = FontId::proportional(11.0);
        let width = painter
            .layout_no_wrap(text.clone(), font.clone(), Color32::WHITE)
            .size()
            .x;
        let (at, align) = if c.x + 8.0 + width > painter.clip_rect().right() {
            (c + vec2(-8.0, -2.0), Align2::RIGHT_CENTER)
        } else {
            (c + vec2(8.0, -2.0), Align2::LEFT_CENTER)
        };
        painter.text(at, align, text, font, Color32::from_white_alpha(200));
    }

    if let Some(sel) = edit.selection {
        highlight_ui(app, &painter, &tf, sel);
    }

    // Paths.
    let snap = app.pane_snapshot(pane).cloned();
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
            let pts = line(&b.nodes);
            painter.add(Shape::line(
                pts.clone(),
                Stroke::new(5.0, palette::HALO.gamma_multiply(0.75)),
            ));
            painter.add(Shape::line(pts, Stroke::new(3.0, palette::RIVAL)));
        }
        if pane == Pane::Main
            && app.state.layers.best
            && let Some(b) = &snap.best
        {
            let pts = line(&b.nodes);
            painter.add(Shape::line(
                pts.clone(),
                Stroke::new(5.0, palette::HALO.gamma_multiply(0.75)),
            ));
            painter.add(Shape::line(pts, Stroke::new(3.0, palette::BEST)));
        }
    }
    let (overlays, _) = app.view.pane_overlays(pane);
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
    let rgb = |c: [u8; 3]| Color32::from_rgb(c[0], c[1], c[2]);
    for (node, color, label) in [
        (world.start(), rgb(START_COLOR), "Start"),
        (world.goal(), rgb(GOAL_COLOR), "Goal"),
    ] {
        let c = tf.screen_from_km(world.node_pos_km(node));
        painter.circle(c, 7.0, color, Stroke::new(2.0, Color32::BLACK));
        // Right of the marker, or left of it where the pane's edge would cut the name.
        let font = FontId::proportional(13.0);
        let width = painter
            .layout_no_wrap(label.to_owned(), font.clone(), Color32::WHITE)
            .size()
            .x;
        let (at, align) = if c.x + 10.0 + width > painter.clip_rect().right() {
            (c + vec2(-10.0, 0.0), Align2::RIGHT_CENTER)
        } else {
            (c + vec2(10.0, 0.0), Align2::LEFT_CENTER)
        };
        painter.text(at, align, label, font, Color32::WHITE);
    }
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
            Pane::Main => (palette::BEST, super::rival::main_best_label(app), 3.0),
            Pane::Rival => (palette::RIVAL, rival, 3.0),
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
    painter.rect_filled(panel, 4.0, Color32::from_black_alpha(150));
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

/// Outline of the selected object and its resize handle.
fn highlight_ui(app: &IacaApp, painter: &egui::Painter, tf: &TopTransform, sel: Selection) {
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
        }
        Selection::Start | Selection::Goal => {
            painter.circle_stroke(centre, 11.0, Stroke::new(2.5, accent));
        }
    }
    if let Some(h) = interact::handle_km(app, sel) {
        let hp = tf.screen_from_km(h);
        painter.line_segment([centre, hp], Stroke::new(1.0, accent));
        painter.circle(hp, 5.0, Color32::WHITE, Stroke::new(2.0, accent));
    }
}
