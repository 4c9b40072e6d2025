//! Table 1 in the Experiments workspace: the table of lengths, gaps and success rates,
//! box plots of the lengths and the success rate per iteration.

use egui::{Color32, RichText, Ui};
use egui_plot::{BoxElem, BoxPlot, BoxSpread, HLine, Line, LineStyle, Plot, PlotPoints};
use iaca::Algorithm;
use iaca::stats::Statistic;

use super::{color_of, gap, km, push, run_row_ui, setup_row_ui};
use crate::experiments::{
    ExperimentCommand as E, Format, JobState, TableSetup, What, table_exportable,
};
use crate::widgets::{legend_row_ui, nice_steps};
use crate::{CommandSink, IacaApp};

pub(super) fn table_ui(app: &IacaApp, sink: &mut CommandSink, ui: &mut Ui) {
    let ex = &app.experiments;
    let mut setup: TableSetup = ex.table_setup.clone();
    setup_row_ui(
        ui,
        "table",
        &mut setup.algorithms,
        &mut setup.runs,
        &mut setup.seed,
        &mut setup.statistic,
    );
    if setup != ex.table_setup {
        push(sink, E::SetTable(setup.clone()));
    }
    let t = ex.table.as_ref();
    run_row_ui(
        ui,
        sink,
        ex.running(),
        !setup.algorithms.is_empty(),
        E::RunTable,
        t.map(|t| (t.done, Some(t.total), &t.state, t.elapsed_s)),
    );
    let Some(t) = t else {
        ui.label(
            RichText::new(
                "Press Run: each algorithm runs with seeds seed, seed+1, …, as `iaca compare` does.",
            )
            .weak(),
        );
        return;
    };
    ui.add_space(6.0);
    let p = &t.scenario.colony;
    ui.label(
        RichText::new(format!(
            "Table 1 on \"{}\": {} runs per algorithm, seeds {}..={}, {} iterations × {} ants{}",
            t.scenario.name,
            t.setup.runs,
            t.setup.seed,
            iaca::stats::last_seed(t.setup.seed, t.setup.runs),
            p.iterations,
            p.ants,
            if t.setup.statistic == Statistic::Last {
                ", lengths of each run's final iteration"
            } else {
                ""
            }
        ))
        .strong(),
    );
    let opt = t
        .setup
        .algorithms
        .iter()
        .position(|a| *a == Algorithm::Optimal)
        .and_then(|i| t.rows[i].stats.as_ref())
        .and_then(|s| s.min_km)
        .or(t.optimum_km);
    egui::Grid::new("table1")
        .striped(true)
        .num_columns(9)
        .min_col_width(64.0)
        .show(ui, |ui| {
            for h in [
                "algorithm",
                "success",
                "mean km",
                "± 95 %",
                "sd km",
                "max km",
                "min km",
                "ms per run",
                "mean vs opt.",
            ] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            for (i, a) in t.setup.algorithms.iter().enumerate() {
                ui.label(RichText::new(a.label()).color(color_of(*a)))
                    .on_hover_text(a.description());
                match &t.rows[i].stats {
                    Some(s) => {
                        let finished = t.rows[i].finished;
                        ui.label(if s.unknown > 0 {
                            "unknown".to_owned()
                        } else if finished < t.setup.runs as usize {
                            format!("{}/{finished} of {}", s.found, t.setup.runs)
                        } else {
                            format!("{}/{}", s.found, s.runs)
                        });
                        ui.label(km(s.mean_km));
                        ui.label(km(s.mean_ci95_km))
                            .on_hover_text("Half-width of the 95 % Student-t interval of the mean");
                        ui.label(km(s.sd_km)).on_hover_text(
                            "Sample standard deviation over the runs that found a path",
                        );
                        ui.label(km(s.max_km));
                        ui.label(km(s.min_km));
                        ui.label(format!("{:.3}", s.mean_ms));
                        ui.label(gap(s.mean_km, opt));
                    }
                    None => {
                        for _ in 0..8 {
                            ui.label("…");
                        }
                    }
                }
                ui.end_row();
            }
        });
    if t.state == JobState::Finished {
        let paired = t.paired();
        if !paired.is_empty() {
            ui.label(
                RichText::new(
                    "Paired, seed by seed over the seeds where both found a path: how much \
                     shorter the second is, with its 95 % interval",
                )
                .weak(),
            );
            for p in &paired {
                ui.label(p.to_string());
            }
        }
    }
    if table_exportable(t) {
        ui.horizontal(|ui| {
            if ui.button("Export JSON…").clicked() {
                push(sink, E::Export(What::Table, Format::Json));
            }
            if ui.button("Export CSV…").clicked() {
                push(sink, E::Export(What::Table, Format::Csv));
            }
            let note = if t.state == JobState::Finished {
                "`iaca compare --json`'s schema; CSV as `iaca sweep --csv`'s rows".to_owned()
            } else {
                format!(
                    "Partial: {} of {} runs finished; the files hold the finished runs \
                     per algorithm (\"complete\": false)",
                    t.done, t.total
                )
            };
            ui.label(RichText::new(note).weak());
        });
    }
    ui.add_space(8.0);
    ui.columns(2, |cols| {
        lengths_plot_ui(t, opt, &mut cols[0]);
        success_plot_ui(t, &mut cols[1]);
    });
}

/// Quartile `q` of sorted `v` (linear interpolation).
fn quantile(v: &[f64], q: f64) -> f64 {
    let pos = q * v.len().saturating_sub(1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    v[lo] + (v[hi] - v[lo]) * (pos - lo as f64)
}

pub(super) fn lengths_plot_ui(t: &crate::experiments::TableRun, opt: Option<f64>, ui: &mut Ui) {
    ui.label(RichText::new("Path lengths per algorithm").strong());
    let names: Vec<&'static str> = t.setup.algorithms.iter().map(|a| a.short_label()).collect();
    let n = t.setup.algorithms.len();
    let mut plot = Plot::new("table1-lengths")
        .height(260.0)
        .include_x(-0.5)
        .include_x(n as f64 - 0.5)
        .y_axis_label("km")
        .y_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .x_axis_formatter(move |m, _| {
            let i = m.value.round();
            if (m.value - i).abs() < 1e-6 && i >= 0.0 {
                names
                    .get(i as usize)
                    .map_or(String::new(), |n| (*n).to_owned())
            } else {
                String::new()
            }
        });
    if let Some(o) = opt {
        plot = plot.include_y(o);
    }
    plot.show(ui, |p| {
        for (i, a) in t.setup.algorithms.iter().enumerate() {
            let v = &t.rows[i].sorted_lengths;
            if v.is_empty() {
                continue;
            }
            let spread = BoxSpread::new(
                v[0],
                quantile(v, 0.25),
                quantile(v, 0.5),
                quantile(v, 0.75),
                v[v.len() - 1],
            );
            let c = color_of(*a);
            p.box_plot(
                BoxPlot::new(
                    a.short_label(),
                    vec![
                        BoxElem::new(i as f64, spread)
                            .name(a.short_label())
                            .box_width(0.5)
                            .fill(c.linear_multiply(0.25))
                            .stroke(egui::Stroke::new(1.5, c)),
                    ],
                )
                .color(c),
            );
        }
        if let Some(o) = opt {
            p.hline(
                HLine::new("exact optimum", o)
                    .color(color_of(Algorithm::Optimal))
                    .style(LineStyle::dashed_loose()),
            );
        }
    });
}

/// The width of the success-rate line drawn `k`-th of `n`, px: the first drawn is the
/// widest and each later one narrower, so that a line under another (two algorithms
/// with the same rates) shows as a border around it.
pub fn success_line_width(k: usize, n: usize) -> f32 {
    const NARROWEST_PX: f32 = 2.0;
    const STEP_PX: f32 = 3.0;
    NARROWEST_PX + STEP_PX * n.saturating_sub(k + 1) as f32
}

/// Room below 0 and above 1 in the success-rate plot, so that the frame does not cut a
/// line at either (every run finding a path is the common case).
const RATE_MARGIN: f64 = 0.05;

pub(super) fn success_plot_ui(t: &crate::experiments::TableRun, ui: &mut Ui) {
    ui.label(RichText::new("Success rate per iteration (best path found so far)").strong());
    let colonies: Vec<(usize, Algorithm)> = t
        .setup
        .algorithms
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, a)| *a != Algorithm::Optimal)
        .collect();
    let entries: Vec<(&str, Color32)> = colonies
        .iter()
        .map(|(_, a)| (a.short_label(), color_of(*a)))
        .collect();
    legend_row_ui(ui, &entries);
    if colonies.len() > 1 {
        ui.label(
            RichText::new("Wider lines lie under narrower ones: equal rates show as a border.")
                .small()
                .weak(),
        );
    }
    Plot::new("table1-success")
        .height(260.0 - 36.0)
        .x_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
        .y_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
        .x_axis_label("iteration")
        .y_axis_label("runs with a path")
        .include_y(-RATE_MARGIN)
        .include_y(1.0 + RATE_MARGIN)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .label_formatter(|pos| {
            let (name, p) = match pos {
                egui_plot::HoverPosition::NearDataPoint {
                    plot_name,
                    position,
                    ..
                } => (format!("{plot_name}\n"), position),
                egui_plot::HoverPosition::Elsewhere { position } => (String::new(), position),
            };
            Some(format!("{name}iteration {:.0}: {:.0} %", p.x, p.y * 100.0))
        })
        .show(ui, |p| {
            let n = colonies.len();
            for (k, (i, a)) in colonies.iter().enumerate() {
                let pts = t.rows[*i].success.clone();
                if !pts.is_empty() {
                    p.line(
                        Line::new(a.short_label(), PlotPoints::from(pts))
                            .color(color_of(*a))
                            .width(success_line_width(k, n)),
                    );
                }
            }
        });
}
