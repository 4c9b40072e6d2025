//! The readout both views show under the pointer: the ground point, its node, terrain
//! and flight altitude, blocked and why, τ, drawn on a painter above the panels.

use egui::{Color32, FontId, Pos2, Rect, Ui, vec2};
use iaca::NodeId;

use crate::{IacaApp, format};

/// A painter above the panels, so that a readout is never cut by its view.
pub fn tooltip_painter(ui: &Ui) -> egui::Painter {
    ui.ctx().layer_painter(egui::LayerId::new(
        egui::Order::Tooltip,
        ui.scope_id().with("hover-readout"),
    ))
}

/// What is under the cursor at ground point `ground_km`: position, node, terrain and
/// flight altitude, blocked and why, τ. Drawn next to `pos`; returns the node. Nothing
/// while a menu or popup is open (the right-click menu opens where the readout would be).
pub fn hover_box_ui(
    app: &IacaApp,
    painter: &egui::Painter,
    pos: Pos2,
    ground_km: [f64; 2],
) -> Option<NodeId> {
    if egui::Popup::is_any_open(painter.ctx()) {
        return None;
    }
    let world = &app.doc.world;
    let [x, y] = ground_km;
    let [px, py] = world.pitch_km();
    let (i, j) = ((x / px).round(), (y / py).round());
    if i < 0.0 || j < 0.0 {
        return None;
    }
    let node = world.node_at(i as u32, j as u32)?;
    let mut text = format!(
        "{} · node ({i}, {j})\nterrain {} · flight altitude {}",
        format::km_point([x, y]),
        format::km(world.terrain_km(node)),
        format::km(world.altitude_km(node))
    );
    match world.block_reason(node) {
        Some(r) => text.push_str(&format!("\nBLOCKED: {r}")),
        None => text.push_str("\nfree"),
    }
    if let Some(s) = app.shown_snapshot()
        && let Some(t) = s.pheromone.get(node as usize)
    {
        text.push_str(&format!(" · τ = {}", format::number(f64::from(t))));
    }
    let galley = painter.layout(text, FontId::proportional(12.5), Color32::WHITE, 420.0);
    let at = pos + vec2(16.0, 16.0);
    let bg = Rect::from_min_size(at, galley.size() + vec2(12.0, 8.0));
    let bg = bg.translate(vec2(
        (painter.clip_rect().right() - bg.right()).min(0.0),
        (painter.clip_rect().bottom() - bg.bottom()).min(0.0),
    ));
    painter.rect_filled(bg, 4.0, Color32::from_black_alpha(200));
    painter.galley(bg.min + vec2(6.0, 4.0), galley, Color32::WHITE);
    Some(node)
}
