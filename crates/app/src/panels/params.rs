//! The parameter table: one row per colony parameter (slider, paper value, reset),
//! disabled where the chosen algorithm ignores it.

use egui::{RichText, Ui};
use iaca::keys::{Key, Scale, Section};
use iaca::{ColonyParams, ParamChange};

use crate::command::{RunCommand, ViewCommand};
use crate::format;
use crate::widgets::{button_width, heading_ui, palette, parse_number, value_width};
use crate::{AlgorithmChoice, AppCommand, CommandSink, IacaApp, Message, MessageKind};

/// Why the chosen algorithm ignores parameter `key`, if it does.
fn ignored_by(alg: AlgorithmChoice, key: Key) -> Option<&'static str> {
    alg.ignored_key(key)
}

/// What a parameter row shows after a change: nothing new, a new value, or a refusal.
enum RowChange {
    Unchanged,
    Changed,
    Refused(String),
}

/// Height of the line under the sliders that says when a change applies, points.
const HINT_HEIGHT: f32 = 22.0;

/// One parameter row of the typed table [`Key`]: label, slider (the key's slider range
/// and scale, whole numbers for integer keys), the paper's value (our default where the
/// paper gives none) and a reset button; disabled when `ignored` says why the algorithm
/// ignores it. Text typed in the value box that is not a number, or a number outside the
/// key's allowed range, is refused with a message naming the parameter. The box shows
/// the document's true value and takes any value of the key's allowed range, also
/// outside the slider's range (the slider then stays pinned at its end).
fn param_row_ui(ui: &mut Ui, p: &mut ColonyParams, key: Key, ignored: Option<&str>) -> RowChange {
    let reference = key.paper_value().unwrap_or(key.default_value());
    let shown = format::number;
    let Some(mut v) = key.get_colony(p) else {
        return RowChange::Unchanged;
    };
    let mut change = RowChange::Unchanged;
    let label = ui.label(key.label());
    // The paper gives no τ0 and no τ goal: those are our defaults.
    let reset_text = match key.paper_value() {
        Some(_) => format!("paper {}", shown(reference)),
        None => format!("default {}", shown(reference)),
    };
    ui.horizontal(|ui| {
        // Value and reset button keep their room; the slider gets the rest.
        let gap = ui.spacing().item_spacing.x;
        let widest = widest_text(key, v);
        let room = value_width(ui, &widest)
            + button_width(ui, &reset_text, &egui::TextStyle::Small)
            + 2.0 * gap
            + 2.0;
        ui.spacing_mut().slider_width = (ui.available_width() - room).clamp(40.0, 108.0);
        let bad = std::cell::RefCell::new(None::<String>);
        let mut slider = egui::Slider::new(&mut v, key.slider_range())
            .logarithmic(key.scale() == Scale::Log)
            // The slider's range is for exploring; the box takes the key's whole range,
            // checked below like the file.
            .clamping(egui::SliderClamping::Never)
            .custom_formatter(|v, _| format::number(v))
            .custom_parser(|t| {
                let n = parse_number(t);
                if n.is_none() {
                    *bad.borrow_mut() = Some(t.trim().to_owned());
                }
                n
            });
        if key.is_integer() {
            slider = slider.integer();
        }
        let r = ui
            .add_enabled(ignored.is_none(), slider)
            .labelled_by(label.id);
        // As in the inspector: a half-typed number is fine until the box is left.
        if let Some(t) = bad.into_inner()
            && !r.has_focus()
        {
            change = RowChange::Refused(format!("{}: \"{t}\" is not a number", key.label()));
        }
        if r.changed() {
            change = RowChange::Changed;
        }
        if let Some(why) = ignored {
            r.on_disabled_hover_text(why);
        }
        let differs = (v - reference).abs() > 1e-12;
        let reset = ui
            .add_enabled(
                differs && ignored.is_none(),
                egui::Button::new(RichText::new(&reset_text).small()),
            )
            .on_hover_text(match key.paper_value() {
                Some(_) => format!("Reset to the paper's value {}", shown(reference)),
                None => format!(
                    "Reset to our default {} (the paper gives no value)",
                    shown(reference)
                ),
            });
        if reset.clicked() {
            v = reference;
            change = RowChange::Changed;
        }
    });
    ui.end_row();
    if matches!(change, RowChange::Changed)
        && let Err(e) = key.set_colony(p, v)
    {
        change = RowChange::Refused(e.to_string());
    }
    change
}

/// The widest text the value box of `key` shows now: its current value, or the slider's
/// ends, or a value with all the decimals of [`format::number`].
fn widest_text(key: Key, v: f64) -> String {
    let (lo, hi) = (*key.slider_range().start(), *key.slider_range().end());
    let decimals = if key.is_integer() { 0.0 } else { 0.888 };
    [v, lo, hi, hi.trunc() + decimals]
        .into_iter()
        .map(format::number)
        .max_by_key(String::len)
        .unwrap_or_default()
}

pub(super) fn params_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    heading_ui(ui, "Parameters");
    let alg = app.state.algorithm;
    let mut refused = None;
    let mut p = app.doc.scenario.colony.clone();
    let mut changed = false;
    let mut row = |ui: &mut Ui, p: &mut ColonyParams, key: Key| match param_row_ui(
        ui,
        p,
        key,
        ignored_by(alg, key),
    ) {
        RowChange::Unchanged => {}
        RowChange::Changed => changed = true,
        RowChange::Refused(why) => refused = Some(why),
    };
    egui::Grid::new("params")
        .num_columns(2)
        .spacing([8.0, 4.0])
        .show(ui, |ui| {
            for key in Key::COLONY_SLIDERS {
                row(ui, &mut p, key);
            }
        });
    egui::CollapsingHeader::new("More parameters")
        .id_salt("more-params")
        .show(ui, |ui| {
            egui::Grid::new("params-more")
                .num_columns(2)
                .spacing([8.0, 4.0])
                .show(ui, |ui| {
                    for key in Key::in_section(Section::Colony) {
                        if !Key::COLONY_SLIDERS.contains(&key) {
                            row(ui, &mut p, key);
                        }
                    }
                });
        });
    if let Some(m) = refused {
        sink.push(AppCommand::View(ViewCommand::Tell(Message::new(
            MessageKind::Error,
            m,
        ))));
    }
    if changed {
        match p.validate() {
            Ok(()) => sink.push(AppCommand::Run(RunCommand::SetParams(Box::new(p)))),
            Err(e) => sink.push(AppCommand::View(ViewCommand::Tell(Message::new(
                MessageKind::Error,
                e.0.to_string(),
            )))),
        }
    }
    // The hint's line is kept when there is none, so the sections below never move.
    let (line, _) = ui.allocate_exact_size(
        egui::vec2(ui.available_width(), HINT_HEIGHT),
        egui::Sense::hover(),
    );
    let ui = &mut ui.new_child(egui::UiBuilder::new().max_rect(line));
    match app.run.last_change {
        ParamChange::NeedsRestart => {
            ui.horizontal(|ui| {
                ui.colored_label(palette::MEAN, "τ0 / τ goal apply from the next reset.");
                if ui.small_button("Reset now").clicked() {
                    sink.push(AppCommand::Run(RunCommand::Reset));
                }
            });
        }
        ParamChange::Applied => {
            ui.label(
                RichText::new("Changes apply from the next iteration; the run goes on.")
                    .weak()
                    .small(),
            );
        }
        ParamChange::Unchanged => {}
    }
}
