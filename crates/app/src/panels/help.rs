//! "How it works": the colony in a paragraph a newcomer can read while it runs.

use egui::{RichText, Ui};

use crate::command::ViewCommand;
use crate::widgets::palette;
use crate::{AppCommand, CommandSink, IacaApp, Shown};

/// What the colony does, in a paragraph a newcomer can read while it runs.
pub(super) fn help_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    let r = egui::CollapsingHeader::new(RichText::new("How it works").strong().color(palette::ACCENT))
        .id_salt("help")
        .open(Some(app.state.show_help))
        .show(ui, |ui| {
            let p = (app.engine_params().ants, app.engine_params().q0);
            ui.label(format!(
                "Each iteration {} ants fly from the start (green) towards the goal (gold), node by node. \
                 An ant may only go to a neighbour it can fly to: not blocked (red: above the ceiling or \
                 inside a wind-shear cylinder), climb and dive within limits, a turn of at most the \
                 aircraft's limit, not visited before.",
                p.0
            ));
            ui.label(format!(
                "Among those it takes the best τ^α·η^β with probability q0 = {}, otherwise it draws one \
                 in proportion. η prefers nodes far from every threat and near the goal, which is why \
                 paths bend around peaks and cylinders.",
                crate::format::number(p.1)
            ));
            ui.label(
                "Entering a node lowers its pheromone a little (ξ), so later ants spread out. After the \
                 iteration every node evaporates (ρ) and the nodes of successful tours gain Q/L, the \
                 iteration's best tour twice. The heatmap shows that pheromone; the thick bright line is \
                 the best path so far; the plots compare it with the exact optimum.",
            );
        });
    if r.header_response.clicked() {
        sink.push(AppCommand::View(ViewCommand::SetHelp(Shown::from_open(
            !app.state.show_help,
        ))));
    }
}
