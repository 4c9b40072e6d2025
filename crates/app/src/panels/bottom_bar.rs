//! The bottom bar: the timeline slider and the status line (iteration, best length, gap
//! to the optimum, the message).

use egui::{Color32, RichText, Ui};

use crate::command::RunCommand;
use crate::widgets::{button_width, palette, value_width};
use crate::{AppCommand, CommandSink, IacaApp, MessageKind};

/// Bottom bar: timeline slider and status line.
pub fn bottom_bar_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    egui::Panel::bottom("status").show(ui, |ui| {
        ui.add_space(4.0);
        ui.horizontal(|ui| {
            if let Some(f) = app.flight()
                && let Some(track) = crate::fly::flown_track(app, f.over_drift)
            {
                flight_timeline_ui(sink, ui, f.t_s, track.duration_s);
                return;
            }
            let label = ui.label("Timeline");
            let last = app.run.history.len().saturating_sub(1);
            // The slider takes what is left once its value and "Latest" have their room.
            let gap = ui.spacing().item_spacing.x;
            let value = value_width(ui, &format!("iteration {}", last.max(1)));
            let latest = if app.run.shown.is_some() {
                button_width(ui, "Latest", &egui::TextStyle::Button) + gap
            } else {
                0.0
            };
            let w = (ui.available_width() - value - latest - gap - 4.0).max(60.0);
            ui.spacing_mut().slider_width = w;
            crate::widgets::timeline_slider(app, sink, ui, label.id);
            if app.run.shown.is_some() && ui.button("Latest").clicked() {
                sink.push(AppCommand::Run(RunCommand::ShowIteration(None)));
            }
        });
        ui.horizontal(|ui| status_line_ui(app, ui));
        ui.add_space(2.0);
    });
}

/// The timeline while flying: the flight's clock from take-off to landing, dragged to
/// move the aircraft.
fn flight_timeline_ui(sink: &mut CommandSink, ui: &mut Ui, t_s: f64, duration_s: f64) {
    let label = ui.label("Flight time");
    let gap = ui.spacing().item_spacing.x;
    let value = value_width(ui, &crate::fly::clock(duration_s.max(600.0)));
    ui.spacing_mut().slider_width = (ui.available_width() - value - gap - 4.0).max(60.0);
    let mut t = t_s;
    let r = ui
        .add(
            egui::Slider::new(&mut t, 0.0..=duration_s.max(1.0))
                .custom_formatter(|v, _| crate::fly::clock(v))
                .custom_parser(|s| {
                    let (m, sec) = s.trim().split_once(':')?;
                    Some(m.trim().parse::<f64>().ok()? * 60.0 + sec.trim().parse::<f64>().ok()?)
                }),
        )
        .labelled_by(label.id)
        .on_hover_text("Flight time: drag to move the aircraft");
    if r.changed() {
        sink.push(AppCommand::View(crate::command::ViewCommand::SeekFlight(t)));
    }
}

/// The status line: one line; the message is cut with an ellipsis when it does not fit.
fn status_line_ui(app: &IacaApp, ui: &mut Ui) {
    if app.run.playing {
        // Time between frames while animating: the frame rate the user sees.
        let dt = ui.input(|i| i.stable_dt);
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            ui.label(
                RichText::new(format!(
                    "{:.1} ms/frame ({:.0} fps)",
                    dt * 1e3,
                    1.0 / dt.max(1e-4)
                ))
                .weak(),
            );
            ui.with_layout(egui::Layout::left_to_right(egui::Align::Center), |ui| {
                status_parts_ui(app, ui)
            });
        });
    } else {
        status_parts_ui(app, ui);
    }
}

fn status_parts_ui(app: &IacaApp, ui: &mut Ui) {
    let message = |ui: &mut Ui| {
        if let Some(m) = &app.message {
            ui.add(egui::Label::new(RichText::new(&m.text).color(m.kind.color())).truncate())
                .on_hover_text(&m.text);
        }
    };
    if let Some(what) = app.loading() {
        ui.add(egui::Spinner::new().size(12.0));
        ui.label(format!("Loading scenario… ({what})"));
    }
    if app.building_world() {
        ui.add(egui::Spinner::new().size(12.0));
        ui.label("Building the edited world…");
    }
    let Some(snap) = app.shown_snapshot() else {
        if let Some(text) = crate::fly::status_text(app) {
            ui.label(
                RichText::new(text)
                    .strong()
                    .color(iaca_render::palette::AIRCRAFT),
            );
        }
        message(ui);
        return;
    };
    let mut parts: Vec<RichText> = Vec::new();
    if app.doc.optimum_computing() {
        ui.add(egui::Spinner::new().size(12.0));
    }
    // Side by side: both results, kept short (no per-iteration figures).
    let compare = crate::rival::status_parts(app, snap);
    let solo = compare.is_none();
    if let Some(c) = compare {
        parts = c;
    }
    match (&snap.best, app.doc.optimum_km()) {
        _ if !solo => {}
        (best, _) if app.doc.optimum_computing() => {
            parts.push(match best {
                Some(b) => RichText::new(format!("Best {}", crate::format::km(b.length_km)))
                    .strong()
                    .color(palette::BEST),
                None => RichText::new("No path yet"),
            });
            parts.push(RichText::new("optimum: computing…"));
        }
        (Some(b), Some(o)) => {
            parts.push(
                RichText::new(format!("Best {}", crate::format::km(b.length_km)))
                    .strong()
                    .color(palette::BEST),
            );
            parts.push(RichText::new(format!(
                "optimum {o_km} (gap {})",
                crate::format::signed_percent((b.length_km - o) / o * 100.0),
                o_km = crate::format::km(o)
            )));
        }
        (Some(b), None) => {
            parts.push(RichText::new(format!("Best {}", crate::format::km(b.length_km))).strong());
            if app.doc.optimum_found().is_none() {
                parts.push(RichText::new(
                    "optimum unknown (exact search budget ran out)",
                ));
            }
        }
        (None, Some(o)) => parts.push(RichText::new(format!(
            "No path yet · optimum {o_km}",
            o_km = crate::format::km(o)
        ))),
        (None, None) if app.doc.optimum_found().is_none() => parts.push(RichText::new(
            "No path yet · optimum unknown (exact search budget ran out)",
        )),
        (None, None) => parts.push(
            RichText::new("No feasible path exists (exact search)").color(Color32::LIGHT_RED),
        ),
    }
    if solo && snap.best.is_some() {
        parts.extend(track_parts(app));
    }
    if solo && let Some(r) = &snap.report {
        let ants = r.succeeded + r.dead_ants;
        parts.push(RichText::new(format!(
            "{}/{} ants reached the goal",
            r.succeeded, ants
        )));
        parts.push(RichText::new(format!(
            "{:.0} µs per iteration",
            r.elapsed_s * 1e6
        )));
    }
    let runs: u32 = app
        .run
        .history
        .iter()
        .filter_map(|s| s.report.as_ref())
        .map(|r| r.succeeded)
        .sum();
    let all: u32 = app
        .run
        .history
        .iter()
        .filter_map(|s| s.report.as_ref())
        .map(|r| r.succeeded + r.dead_ants)
        .sum();
    if solo && all > 0 {
        parts.push(RichText::new(format!(
            "success rate {}",
            crate::format::percent(f64::from(runs) / f64::from(all) * 100.0)
        )));
    }
    if app.run.shown.is_some() {
        parts.push(
            RichText::new(format!("viewing iteration {}", snap.iteration)).color(palette::MEAN),
        );
    }
    if app.run.finished && !app.run.playing && app.run.shown.is_none() {
        parts.push(
            RichText::new("Run finished — Play starts a new run").color(MessageKind::Info.color()),
        );
    }
    // A flight over drifting cells is not the colony's: its words alone.
    if app.view.flight_shown() || app.planning_flight() {
        parts.clear();
    }
    // A flight under way: its clock first.
    if let Some(text) = crate::fly::status_text(app) {
        parts.insert(
            0,
            RichText::new(text)
                .strong()
                .color(iaca_render::palette::AIRCRAFT),
        );
    }
    for (k, p) in parts.into_iter().enumerate() {
        if k > 0 {
            ui.label(RichText::new("·").weak());
        }
        ui.label(p);
    }
    if app.message.is_some() {
        ui.label(RichText::new("·").weak());
    }
    message(ui);
}

/// The status line's words on the flyable track of the shown best path: its flight time
/// and minimum turn radius, or why it cannot be flown (nothing before it is built).
fn track_parts(app: &IacaApp) -> Vec<RichText> {
    let Some(t) = app.view.track(crate::Pane::Main) else {
        return Vec::new();
    };
    match &t.verdict {
        Ok(()) => vec![
            RichText::new(format!(
                "flight {}",
                crate::format::duration(t.track.duration_s)
            ))
            .color(palette::TRACK),
            RichText::new(format!(
                "turn radius {}",
                crate::format::metres(t.track.min_turn_radius_km)
            )),
        ],
        Err(why) => {
            vec![RichText::new(format!("track not flyable: {why}")).color(palette::TRACK_WARNING)]
        }
    }
}
