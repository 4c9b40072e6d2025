//! The top view's zoom and pan (the wheel about the pointer, a right or middle drag, a
//! double-click back to the fitted map, the map kept in its pane), its km scale bar, and
//! where it puts the peaks' height labels.

mod common;

use egui_kittest::Harness;
use iaca_app::IacaApp;
use iaca_app::probe::{TopTransform, rects_overlap};

use common::*;

fn top_tf(h: &Harness<'static, IacaApp>) -> TopTransform {
    h.state().view.top_tf.expect("top view drawn")
}

/// Screen points per km of the top view.
fn px_per_km(tf: &TopTransform) -> f32 {
    tf.area.width() / tf.extent_km[0]
}

/// A point of the top view over open ground (no object under it).
fn open_top_pos(h: &Harness<'static, IacaApp>) -> egui::Pos2 {
    let tf = top_tf(h);
    for p in [[30.0, 45.0], [45.0, 30.0], [25.0, 50.0], [70.0, 20.0]] {
        if iaca_app::probe::hit_test(h.state(), p, 2.0).is_none() {
            return tf.screen_from_km(p);
        }
    }
    panic!("no open ground in the top view");
}

/// Press `button` at `from`, move in steps to `to`, release.
fn drag_by(
    h: &mut Harness<'static, IacaApp>,
    from: egui::Pos2,
    to: egui::Pos2,
    button: egui::PointerButton,
) {
    h.event(egui::Event::PointerMoved(from));
    h.step();
    h.event(egui::Event::PointerButton {
        pos: from,
        button,
        pressed: true,
        modifiers: Default::default(),
    });
    h.step();
    for k in 1..=8 {
        h.event(egui::Event::PointerMoved(
            from + (to - from) * (k as f32 / 8.0),
        ));
        h.step();
    }
    h.event(egui::Event::PointerButton {
        pos: to,
        button,
        pressed: false,
        modifiers: Default::default(),
    });
    h.step();
    settle(h);
}

/// Guards the top view's wheel zoom: one notch scales the map by 10 % about the pointer
/// (the ground point under it stays under it), and edits nothing.
#[test]
fn a_wheel_notch_zooms_the_top_view_about_the_pointer() {
    let mut h = harness();
    h.run_steps(3);
    let scenario = h.state().doc.scenario.clone();
    let tf = top_tf(&h);
    let at = open_top_pos(&h);
    let g = tf.km_from_screen(at);
    wheel(&mut h, at, 1, egui::Modifiers::NONE);
    let zoomed = top_tf(&h);
    let ratio = px_per_km(&zoomed) / px_per_km(&tf);
    assert!((ratio - 1.1).abs() < 1e-3, "one notch scaled by {ratio}");
    let now = zoomed.screen_from_km(g);
    assert!(
        now.distance(at) < 0.5,
        "the point under the pointer moved from {at:?} to {now:?}"
    );
    wheel(&mut h, at, 3, egui::Modifiers::NONE);
    let more = top_tf(&h);
    let ratio = px_per_km(&more) / px_per_km(&tf);
    assert!(
        (ratio - 1.1f32.powi(4)).abs() < 1e-2,
        "four notches scaled by {ratio}"
    );
    assert!(more.screen_from_km(g).distance(at) < 0.5);
    // Picking follows the zoom: the peak under its zoomed marker is what a click selects.
    let p = scenario.peaks[2].center_km;
    click_at(&mut h, more.screen_from_km(p));
    assert_eq!(
        h.state().edit.selection,
        Some(iaca_app::edit::Selection::Peak(2)),
        "a click on the zoomed marker picks it"
    );
    assert_eq!(h.state().doc.scenario, scenario, "zooming edits nothing");
}

/// Guards panning and the reset: a right drag (and a middle drag) moves the map by the
/// drag, the map never leaves its pane however far it is dragged, and a double-click
/// brings back the fitted view.
#[test]
fn a_right_drag_pans_the_top_view_and_a_double_click_resets_it() {
    let mut h = harness();
    h.run_steps(3);
    let fitted = top_tf(&h);
    let at = open_top_pos(&h);
    wheel(&mut h, at, 5, egui::Modifiers::NONE);
    let tf = top_tf(&h);
    let g = tf.km_from_screen(at);
    let to = at + egui::vec2(-60.0, 40.0);
    drag_by(&mut h, at, to, egui::PointerButton::Secondary);
    let panned = top_tf(&h);
    assert!(
        panned.screen_from_km(g).distance(to) < 1.0,
        "the ground point under the drag followed it: {:?} vs {to:?}",
        panned.screen_from_km(g)
    );
    assert!(
        (px_per_km(&panned) - px_per_km(&tf)).abs() < 1e-3,
        "panning keeps the zoom"
    );
    let from = panned.screen_from_km(g);
    drag_by(
        &mut h,
        from,
        from + egui::vec2(30.0, 0.0),
        egui::PointerButton::Middle,
    );
    assert!(
        top_tf(&h)
            .screen_from_km(g)
            .distance(from + egui::vec2(30.0, 0.0))
            < 1.0
    );
    // Far beyond the map: the pane's centre stays on it.
    for _ in 0..3 {
        let c = top_tf(&h).pane.center();
        drag_by(
            &mut h,
            c,
            c + egui::vec2(400.0, -300.0),
            egui::PointerButton::Secondary,
        );
    }
    let far = top_tf(&h);
    assert!(
        far.area.contains(far.pane.center()),
        "the map left its pane: {:?} in {:?}",
        far.area,
        far.pane
    );
    assert_eq!(h.state().edit.selection, None);
    // A double-click on open ground: the fitted view again.
    let pos = far.pane.center();
    h.event(egui::Event::PointerMoved(pos));
    h.step();
    for _ in 0..2 {
        for pressed in [true, false] {
            h.input_mut().events.push(egui::Event::PointerButton {
                pos,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: Default::default(),
            });
        }
        h.step();
    }
    settle(&mut h);
    assert_eq!(
        h.state().state.top_zoom,
        None,
        "the double-click reset the zoom"
    );
    assert_eq!(top_tf(&h).area, fitted.area);
}

/// The 1-2-5 rule of the scale bar, written out: the longest of …, 1, 2, 5, 10, 20, … km
/// that is at most `SCALE_BAR_MAX_PX` points long.
fn expected_bar_km(px_per_km: f32) -> f64 {
    let mut best = 0.0;
    for e in -3..6 {
        for m in [1.0, 2.0, 5.0] {
            let l = m * 10f64.powi(e);
            if l * f64::from(px_per_km) <= f64::from(iaca_app::probe::SCALE_BAR_MAX_PX) + 1e-3 {
                best = l;
            }
        }
    }
    best
}

/// The km label painted in the top pane's bottom-left corner.
fn bar_label(h: &mut Harness<'static, IacaApp>) -> String {
    // No hover readout under the pointer.
    h.event(egui::Event::PointerGone);
    h.run_steps(2);
    let two_decimals = |t: &str| {
        t.trim_end_matches(" km")
            .split('.')
            .nth(1)
            .is_some_and(|d| d.len() == 2)
    };
    let h = &*h;
    let pane = top_tf(h).pane;
    let corner = egui::Rect::from_min_max(
        pane.left_bottom() + egui::vec2(0.0, -40.0),
        pane.left_bottom() + egui::vec2(200.0, 0.0),
    );
    let found: Vec<String> = painted_texts(h)
        .into_iter()
        .filter(|(p, t)| corner.contains(*p) && t.ends_with(" km") && !two_decimals(t))
        .map(|(_, t)| t)
        .collect();
    assert_eq!(found.len(), 1, "one km label at the bottom left: {found:?}");
    found[0].clone()
}

/// Guards the scale bar: its label is the 1-2-5 length that fits the map's scale, at the
/// fitted view and after zooming in.
#[test]
fn the_scale_bar_follows_the_zoom() {
    let mut h = harness();
    h.run_steps(3);
    let mut seen = Vec::new();
    for notches in [0, 8, 12] {
        if notches > 0 {
            let at = open_top_pos(&h);
            wheel(&mut h, at, notches, egui::Modifiers::NONE);
        }
        let tf = top_tf(&h);
        let km = expected_bar_km(px_per_km(&tf));
        assert!(km > 0.0);
        let label = bar_label(&mut h);
        assert_eq!(
            label,
            iaca_app::probe::scale_bar_label(km),
            "at {notches} notches in"
        );
        assert!(tf.len(km) >= 0.4 * iaca_app::probe::SCALE_BAR_MAX_PX);
        seen.push(label);
    }
    seen.dedup();
    assert!(
        seen.len() >= 2,
        "zooming in shortened the bar's length: {seen:?}"
    );
}

/// Every text painted last frame with its screen rect.
fn painted_text_rects(h: &Harness<'static, IacaApp>) -> Vec<(egui::Rect, String)> {
    fn walk(s: &egui::Shape, out: &mut Vec<(egui::Rect, String)>) {
        match s {
            egui::Shape::Text(t) => out.push((
                t.galley.rect.translate(t.pos.to_vec2()),
                t.galley.text().to_owned(),
            )),
            egui::Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for c in &h.output().shapes {
        walk(&c.shape, &mut out);
    }
    out
}

/// Guards the peaks' height labels in a small top view (there, drawn right of their
/// markers, heights covered the start's name and each other): no two drawn labels overlap,
/// and none covers a peak's marker, the start's or the goal's disc, or their names; the
/// labels drawn are those the probe lays out.
#[test]
fn peak_labels_overlap_no_marker_and_no_other_label() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(960.0, 600.0))
        .build_eframe(|cc| {
            IacaApp::new(cc, iaca::Scenario::paper(), None).with_blocking_background()
        });
    // The smallest window without the plots: the top view about 240 points wide.
    h.state_mut().state.show_plots = false;
    h.run_steps(3);
    let tf = top_tf(&h);
    let app = h.state();
    let s = &app.doc.scenario;
    let heights: Vec<String> = s
        .peaks
        .iter()
        .map(|p| iaca_app::format::km(p.height_km))
        .collect();
    let texts = painted_text_rects(&h);
    let labels: Vec<(egui::Rect, String)> = texts
        .iter()
        .filter(|(r, t)| tf.pane.contains_rect(*r) && heights.contains(t))
        .cloned()
        .collect();
    let names: Vec<egui::Rect> = texts
        .iter()
        .filter(|(r, t)| tf.pane.contains_rect(*r) && (t == "Start" || t == "Goal"))
        .map(|(r, _)| *r)
        .collect();
    assert_eq!(names.len(), 2, "Start and Goal are named");
    let mut markers: Vec<egui::Rect> = s
        .peaks
        .iter()
        .map(|p| {
            let c = tf.screen_from_km(p.center_km);
            egui::Rect::from_min_max(c + egui::vec2(-6.0, -7.0), c + egui::vec2(6.0, 5.0))
        })
        .collect();
    for p in [s.mission.start_km, s.mission.goal_km] {
        markers.push(egui::Rect::from_center_size(
            tf.screen_from_km(p),
            egui::vec2(16.0, 16.0),
        ));
    }
    assert!(labels.len() >= 6, "most heights are drawn: {labels:?}");
    for (k, (a, ta)) in labels.iter().enumerate() {
        for (b, tb) in &labels[k + 1..] {
            assert!(
                !rects_overlap(*a, *b),
                "{ta} at {a:?} overlaps {tb} at {b:?}"
            );
        }
        for m in markers.iter().chain(&names) {
            assert!(
                !rects_overlap(*a, *m),
                "{ta} at {a:?} covers a marker or name at {m:?}"
            );
        }
    }
    // Start and Goal are named clear of every peak marker (the paper's start sits
    // beside a peak, where a name right of it covered the marker).
    let peak_markers = &markers[..s.peaks.len()];
    for n in &names {
        for m in peak_markers {
            assert!(
                !rects_overlap(*n, *m),
                "a name at {n:?} covers a peak marker at {m:?}"
            );
        }
    }
    let laid = iaca_app::probe::top_labels(&h.ctx, app, &tf);
    assert_eq!(laid.peaks.len(), labels.len());
    for (_, r, t) in &laid.peaks {
        assert!(
            labels
                .iter()
                .any(|(p, pt)| pt == t && p.min.distance(r.min) < 1.0),
            "{t} laid out at {r:?} is drawn there"
        );
    }
}
