//! The central area's views: the 3D view, the top view or both (Split), once for the
//! colony or, side by side, once for each colony in two equal columns that share one
//! camera (the colony's on the left, the rival's on the right), each titled by what
//! differs between them.

use egui::{Rect, Ui, vec2};

use super::state::ViewMode;
use super::topview::{self, TopTransform};
use super::view_cache::Pane;
use super::widgets::fill_rect;
use super::{CommandSink, IacaApp, view3d};

/// Gap between the two columns side by side, points.
const COLUMN_GAP: f32 = 4.0;

/// The panes' rectangles in the central area `rect`: per pane, where its 3D view and its
/// top view go (`None`: not shown in this view mode).
pub fn layout(rect: Rect, mode: ViewMode, two: bool) -> Vec<(Pane, Option<Rect>, Option<Rect>)> {
    let columns: Vec<(Pane, Rect)> = if two {
        let w = 0.5 * (rect.width() - COLUMN_GAP);
        vec![
            (
                Pane::Main,
                Rect::from_min_size(rect.min, vec2(w, rect.height())),
            ),
            (
                Pane::Rival,
                Rect::from_min_size(rect.min + vec2(w + COLUMN_GAP, 0.0), vec2(w, rect.height())),
            ),
        ]
    } else {
        vec![(Pane::Main, rect)]
    };
    columns
        .into_iter()
        .map(|(pane, col)| match mode {
            ViewMode::ThreeD => (pane, Some(col), None),
            ViewMode::Top => (pane, None, Some(col)),
            // One colony: the 3D view left of the top view; two: each column's 3D view
            // above its top view.
            ViewMode::Split if two => {
                let (a, b) = col.split_top_bottom_at_fraction(0.6);
                (pane, Some(a), Some(b.shrink(4.0)))
            }
            ViewMode::Split => {
                let (a, b) = col.split_left_right_at_fraction(0.58);
                (pane, Some(a), Some(b.shrink(4.0)))
            }
        })
        .collect()
}

/// Draw the central area's views into `rect`; returns where the colony's 3D view and
/// top view were drawn. The views' background `fill` goes only where no 3D view paints
/// every pixel itself (a fill under it would be shaded and overwritten every frame).
pub fn central_ui(
    app: &IacaApp,
    sink: &mut CommandSink,
    ui: &mut Ui,
    rect: Rect,
    fill: egui::Color32,
) -> (Option<Rect>, Option<TopTransform>) {
    let (mut rect3d, mut top) = (None, None);
    let panes = layout(rect, app.state.view_mode, app.rival.on());
    if panes.len() == 2
        && let (Some(a), Some(b)) = (column_of(&panes[0]), column_of(&panes[1]))
    {
        let gap = Rect::from_min_max(
            egui::pos2(a.right(), rect.top()),
            egui::pos2(b.left(), rect.bottom()),
        );
        fill_rect(ui.painter(), gap, fill, app.has_wgpu);
    }
    for (pane, r3, rt) in panes {
        if let Some(r) = rt {
            fill_rect(ui.painter(), r.expand(4.0), fill, app.has_wgpu);
        }
        if let Some(r) = r3 {
            view3d::view3d_ui(app, sink, ui, r, pane);
            if pane == Pane::Main {
                rect3d = Some(r);
            }
        }
        if let Some(r) = rt {
            let tf = topview::top_view_ui(app, sink, ui, r, pane);
            if pane == Pane::Main {
                top = Some(tf);
            }
        }
    }
    (rect3d, top)
}

/// The horizontal extent of a pane's views (its column).
fn column_of(p: &(Pane, Option<Rect>, Option<Rect>)) -> Option<Rect> {
    match (p.1, p.2) {
        (Some(a), Some(b)) => Some(a.union(b)),
        (a, b) => a.or(b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::pos2;

    #[test]
    fn two_panes_split_the_area_into_equal_columns() {
        let rect = Rect::from_min_max(pos2(100.0, 50.0), pos2(1104.0, 750.0));
        let one = layout(rect, ViewMode::ThreeD, false);
        assert_eq!(one, vec![(Pane::Main, Some(rect), None)]);
        let two = layout(rect, ViewMode::ThreeD, true);
        let (a, b) = (two[0].1.expect("3D"), two[1].1.expect("3D"));
        assert_eq!((two[0].0, two[1].0), (Pane::Main, Pane::Rival));
        assert_eq!(a.size(), b.size());
        assert_eq!(a.width(), 500.0);
        assert!(a.right() < b.left() && a.left() == rect.left() && b.right() == rect.right());
        // Split side by side: each column's 3D view above its top view.
        for (_, r3, rt) in layout(rect, ViewMode::Split, true) {
            let (r3, rt) = (r3.expect("3D"), rt.expect("top"));
            assert!(r3.bottom() <= rt.top() && (r3.center().x - rt.center().x).abs() < 0.5);
        }
        let top = layout(rect, ViewMode::Top, true);
        assert!(top.iter().all(|(_, r3, rt)| r3.is_none() && rt.is_some()));
    }
}
