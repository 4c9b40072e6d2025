//! The sweep in the Experiments workspace: the key pickers, a line plot for one key, a
//! heatmap for two, and the point under the pointer.

use egui::{Color32, RichText, Ui};
use egui_plot::{
    FilledArea, GridInput, GridMark, HLine, Line, LineStyle, Plot, PlotPoint, PlotPoints, Points,
};
use iaca::Algorithm;
use iaca::keys::{Affects, Key};
use iaca::stats::percent_longer;
use iaca::sweep::{PointRecord, SweepResult};

use super::{
    algorithm_label_of, color_of, gap, key_title, key_title_of, km, number_text, push, run_row_ui,
    set_text, setup_row_ui, value_text,
};
use crate::experiments::{ExperimentCommand as E, Format, HeatView, Metric, SweepSetup, What};
use crate::widgets::{legend_row_ui, nice_steps};
use crate::{CommandSink, IacaApp};

/// The key picker of one sweep parameter.
pub(super) fn key_picker_ui(ui: &mut Ui, id: usize, key: &mut Option<Key>, optional: bool) {
    let text = key.map_or_else(|| "none".to_owned(), key_title);
    egui::ComboBox::from_id_salt(("sweep-key", id))
        .selected_text(text)
        .width(300.0)
        .show_ui(ui, |ui| {
            if optional {
                ui.selectable_value(key, None, "none");
            }
            for &k in Key::ALL {
                ui.selectable_value(key, Some(k), key_title(k))
                    .on_hover_text(format!("{}: `{k}` in a scenario file", k.help()));
            }
        });
}

pub(super) fn sweep_ui(
    app: &IacaApp,
    sink: &mut CommandSink,
    ui: &mut Ui,
) -> Vec<(usize, egui::Pos2)> {
    let ex = &app.experiments;
    let mut setup: SweepSetup = ex.sweep_setup.clone();
    egui::Grid::new("sweep-keys").num_columns(4).show(ui, |ui| {
        for slot in 0..2 {
            ui.label(if slot == 0 {
                "Parameter"
            } else {
                "Second parameter"
            });
            let before = setup.keys[slot];
            key_picker_ui(ui, slot, &mut setup.keys[slot], slot == 1);
            if let Some(k) = setup.keys[slot]
                && before != Some(k)
            {
                setup.ranges[slot] = crate::experiments::setup::default_range(k);
            }
            if let Some(k) = setup.keys[slot] {
                let l = ui.label("Values");
                ui.add(
                    egui::TextEdit::singleline(&mut setup.ranges[slot])
                        .desired_width(160.0)
                        .hint_text("START:STOP:COUNT"),
                )
                .labelled_by(l.id);
                ui.label(
                    RichText::new(format!(
                        "START:STOP:COUNT or v1,v2,…; allowed {}",
                        k.range_text()
                    ))
                    .weak(),
                );
            }
            ui.end_row();
        }
    });
    setup_row_ui(
        ui,
        "sweep",
        &mut setup.algorithms,
        &mut setup.runs,
        &mut setup.seed,
        &mut setup.statistic,
    );
    if setup != ex.sweep_setup {
        push(sink, E::SetSweep(setup.clone()));
    }
    let vary = setup.vary();
    if let Err(e) = &vary {
        ui.label(RichText::new(e).color(Color32::LIGHT_RED));
    } else if let Ok(v) = &vary {
        let points: usize = v.iter().map(|v| v.values.len()).product();
        ui.label(
            RichText::new(format!(
                "{points} point(s) × {} algorithm(s) × {} run(s), as `iaca sweep` runs them",
                setup.algorithms.len(),
                setup.runs
            ))
            .weak(),
        );
    }
    let s = ex.sweep.as_ref();
    run_row_ui(
        ui,
        sink,
        ex.running(),
        vary.is_ok() && !setup.algorithms.is_empty(),
        E::RunSweep,
        s.map(|s| (s.done(), s.total, &s.state, s.elapsed_s)),
    );
    let Some(s) = s else {
        return Vec::new();
    };
    let Some(result) = &s.result else {
        return Vec::new();
    };
    ui.horizontal(|ui| {
        if ui.button("Export CSV…").clicked() {
            push(sink, E::Export(What::Sweep, Format::Csv));
        }
        if ui.button("Export JSON…").clicked() {
            push(sink, E::Export(What::Sweep, Format::Json));
        }
        ui.label(RichText::new("Click a point to load its parameters into the colony.").weak());
    });
    if result.points.is_empty() {
        ui.label("No point finished.");
        return Vec::new();
    }
    // The document's optimum stands for every point when no world key varies.
    let world_varies = s
        .experiment
        .vary
        .iter()
        .any(|v| v.key.affects() == Affects::World);
    let doc_opt = (!world_varies
        && crate::experiments::same_world(&s.experiment.scenario, &app.doc.scenario))
    .then(|| app.doc.optimum_km())
    .flatten();
    match result.vary.len() {
        1 => line_plot_ui(ui, sink, result, doc_opt),
        _ => heatmap_ui(ui, sink, result, ex.heat, doc_opt),
    }
}

/// The optimum at a point: its `optimal` row, else the document's.
fn optimum_at(p: &PointRecord, doc_opt: Option<f64>) -> Option<f64> {
    p.results
        .iter()
        .find(|r| r.algorithm == "optimal")
        .and_then(|r| r.min_km)
        .or(doc_opt)
}

/// The numbers of a point, one line per algorithm.
fn point_text(result: &SweepResult, p: &PointRecord, doc_opt: Option<f64>) -> String {
    let mut s = set_text(p);
    let opt = optimum_at(p, doc_opt);
    for r in &p.results {
        s.push_str(&format!(
            "\n{}: {}/{} found, mean {}, max {}, min {} km, {} vs opt.",
            algorithm_label_of(&r.algorithm),
            r.found,
            result.runs,
            km(r.mean_km),
            km(r.max_km),
            km(r.min_km),
            gap(r.mean_km, opt)
        ));
    }
    s
}

/// The plots' finest grid spacing, px (egui_plot's default, named so that
/// [`value_marks`] can turn its grid input back into pixels).
const GRID_MIN_PX: f32 = 8.0;
/// The plots' coarsest grid spacing, px (egui_plot's default).
const GRID_MAX_PX: f32 = 300.0;
/// The least room between two labelled values on the x-axis, px.
const LABEL_GAP_PX: f64 = 64.0;
/// The spacing a labelled mark claims, px: above egui_plot's x-axis label spacing
/// (60–80 px), so that its label is painted at full strength.
const LABELLED_MARK_PX: f64 = 100.0;
/// The spacing an unlabelled mark claims, px: below that label spacing, so that it
/// draws a grid line without a label.
const UNLABELLED_MARK_PX: f64 = 30.0;

/// The x-axis marks of a one-key sweep: a grid line at each swept value in view, every
/// k-th labelled so that labels stay at least [`LABEL_GAP_PX`] apart (the first value
/// always), whatever the plot's width and the values' spacing.
fn value_marks(values: Vec<f64>) -> impl Fn(GridInput) -> Vec<GridMark> {
    let mut values: Vec<f64> = values.into_iter().filter(|v| v.is_finite()).collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    move |input: GridInput| {
        if input.base_step_size <= 0.0 || !input.base_step_size.is_finite() {
            return Vec::new();
        }
        let px_per_unit = f64::from(GRID_MIN_PX) / input.base_step_size;
        let (lo, hi) = input.bounds;
        let shown: Vec<f64> = values
            .iter()
            .copied()
            .filter(|v| (lo..=hi).contains(v))
            .collect();
        let min_gap_px = shown
            .windows(2)
            .map(|w| (w[1] - w[0]) * px_per_unit)
            .fold(f64::INFINITY, f64::min);
        let every = if min_gap_px.is_finite() && min_gap_px > 0.0 {
            ((LABEL_GAP_PX / min_gap_px).ceil() as usize).max(1)
        } else {
            1
        };
        shown
            .iter()
            .enumerate()
            .map(|(i, &value)| GridMark {
                value,
                step_size: if i % every == 0 {
                    LABELLED_MARK_PX
                } else {
                    UNLABELLED_MARK_PX
                } / px_per_unit,
            })
            .collect()
    }
}

pub(super) fn line_plot_ui(
    ui: &mut Ui,
    sink: &mut CommandSink,
    result: &SweepResult,
    doc_opt: Option<f64>,
) -> Vec<(usize, egui::Pos2)> {
    let key = result.vary[0].key.clone();
    let algs: Vec<String> = result.points[0]
        .results
        .iter()
        .map(|r| r.algorithm.clone())
        .collect();
    let title = key_title_of(&key);
    ui.label(
        RichText::new(format!(
            "Path length over {title}: mean per algorithm, min–max band, exact optimum dashed"
        ))
        .strong(),
    );
    let x_of = |p: &PointRecord| p.set.get(&key).copied().unwrap_or(f64::NAN);
    let hover_key = key.clone();
    let hover_title = title.clone();
    let values = result.vary[0].values.clone();
    // The legend above the plot, clear of the data.
    let names: Vec<(String, Color32)> = algs
        .iter()
        .map(|name| {
            let alg: Option<Algorithm> = name.parse().ok();
            let c = alg.map_or(Color32::GRAY, color_of);
            if alg == Some(Algorithm::Optimal) {
                ("exact optimum".to_owned(), c)
            } else {
                (
                    format!("{} mean (band: min–max)", algorithm_label_of(name)),
                    c,
                )
            }
        })
        .chain(
            (doc_opt.is_some() && !algs.iter().any(|a| a == "optimal"))
                .then(|| ("exact optimum".to_owned(), color_of(Algorithm::Optimal))),
        )
        .collect();
    let entries: Vec<(&str, Color32)> = names.iter().map(|(n, c)| (n.as_str(), *c)).collect();
    legend_row_ui(ui, &entries);
    let response = Plot::new("sweep-line")
        .height(360.0)
        .x_axis_label(title)
        .y_axis_label("km")
        .grid_spacing(egui::Rangef::new(GRID_MIN_PX, GRID_MAX_PX))
        .x_grid_spacer(value_marks(values))
        .x_axis_formatter(|mark, _| number_text(mark.value))
        .y_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .label_formatter(move |pos| match pos {
            egui_plot::HoverPosition::NearDataPoint {
                plot_name,
                position,
                ..
            } => Some(format!(
                "{plot_name}\n{hover_title} = {}: {:.2} km",
                value_text(&hover_key, position.x),
                position.y
            )),
            egui_plot::HoverPosition::Elsewhere { .. } => None,
        })
        .show(ui, |p| {
            for (j, name) in algs.iter().enumerate() {
                let alg: Option<Algorithm> = name.parse().ok();
                let c = alg.map_or(Color32::GRAY, color_of);
                let rows: Vec<(f64, &iaca::stats::ResultRecord)> = result
                    .points
                    .iter()
                    .filter_map(|pt| pt.results.get(j).map(|r| (x_of(pt), r)))
                    .collect();
                if alg == Some(Algorithm::Optimal) {
                    let pts: Vec<[f64; 2]> = rows
                        .iter()
                        .filter_map(|(x, r)| r.min_km.map(|m| [*x, m]))
                        .collect();
                    p.line(
                        Line::new("exact optimum", PlotPoints::from(pts))
                            .color(c)
                            .style(LineStyle::dashed_loose())
                            .width(2.0),
                    );
                    continue;
                }
                let band: Vec<(f64, f64, f64)> = rows
                    .iter()
                    .filter_map(|(x, r)| Some((*x, r.min_km?, r.max_km?)))
                    .collect();
                if band.len() > 1 {
                    let xs: Vec<f64> = band.iter().map(|b| b.0).collect();
                    let lo: Vec<f64> = band.iter().map(|b| b.1).collect();
                    let hi: Vec<f64> = band.iter().map(|b| b.2).collect();
                    // Unnamed: the band stays out of the legend (its line names it).
                    p.add(
                        FilledArea::new("", &xs, &lo, &hi)
                            .fill_color(c.linear_multiply(0.18))
                            .allow_hover(false),
                    );
                }
                let mean: Vec<[f64; 2]> = rows
                    .iter()
                    .filter_map(|(x, r)| r.mean_km.map(|m| [*x, m]))
                    .collect();
                let label = format!("{} mean", algorithm_label_of(name));
                p.line(
                    Line::new(label.clone(), PlotPoints::from(mean.clone()))
                        .color(c)
                        .width(2.0),
                );
                p.points(
                    Points::new(label, PlotPoints::from(mean))
                        .color(c)
                        .radius(3.0),
                );
            }
            if let Some(o) = doc_opt
                && !algs.iter().any(|a| a == "optimal")
            {
                p.hline(
                    HLine::new("exact optimum", o)
                        .color(color_of(Algorithm::Optimal))
                        .style(LineStyle::dashed_loose()),
                );
            }
            p.pointer_coordinate()
        });
    let tf = response.transform;
    // Each point's anchor: its first algorithm's mean (else the plot's middle height).
    let mid_y = (tf.bounds().min()[1] + tf.bounds().max()[1]) / 2.0;
    let drawn: Vec<(usize, egui::Pos2)> = result
        .points
        .iter()
        .enumerate()
        .map(|(i, pt)| {
            let y = pt
                .results
                .iter()
                .find_map(|r| r.mean_km.or(r.min_km))
                .unwrap_or(mid_y);
            (i, tf.position_from_point(&PlotPoint::new(x_of(pt), y)))
        })
        .collect();
    // The point under the pointer: the nearest value of the key.
    let nearest = |pos: egui::Pos2| {
        drawn
            .iter()
            .min_by(|a, b| (a.1.x - pos.x).abs().total_cmp(&(b.1.x - pos.x).abs()))
            .map(|d| d.0)
    };
    let hovered = response
        .response
        .hover_pos()
        .and_then(nearest)
        .filter(|_| response.inner.is_some());
    if response.response.clicked()
        && let Some(i) = response.response.interact_pointer_pos().and_then(nearest)
    {
        push(sink, E::LoadPoint(i));
    }
    let shown = hovered.unwrap_or(0);
    ui.label(
        RichText::new(if hovered.is_some() {
            "The point under the pointer"
        } else {
            "Hover a point for its numbers; the first point"
        })
        .weak(),
    );
    ui.label(RichText::new(point_text(result, &result.points[shown], doc_opt)).monospace());
    drawn
}

/// A colour of the heatmap's scale, `t` in 0..=1 (dark blue → teal → yellow).
fn heat_color(t: f64) -> Color32 {
    const STOPS: [[f32; 3]; 5] = [
        [40.0, 30.0, 110.0],
        [40.0, 100.0, 160.0],
        [30.0, 160.0, 140.0],
        [120.0, 200.0, 80.0],
        [250.0, 230.0, 60.0],
    ];
    let t = t.clamp(0.0, 1.0) as f32 * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f32;
    let c: Vec<u8> = (0..3)
        .map(|k| (STOPS[i][k] + (STOPS[i + 1][k] - STOPS[i][k]) * f).round() as u8)
        .collect();
    Color32::from_rgb(c[0], c[1], c[2])
}

/// The metric's value at a point for result row `alg`.
fn metric_of(
    result: &SweepResult,
    p: &PointRecord,
    alg: usize,
    m: Metric,
    doc_opt: Option<f64>,
) -> Option<f64> {
    let r = p.results.get(alg)?;
    match m {
        Metric::Mean => r.mean_km,
        Metric::Min => r.min_km,
        Metric::Success => Some(f64::from(r.found) * 100.0 / f64::from(result.runs.max(1))),
        Metric::Gap => Some(percent_longer(r.mean_km?, optimum_at(p, doc_opt)?)),
    }
}

pub(super) fn heatmap_ui(
    ui: &mut Ui,
    sink: &mut CommandSink,
    result: &SweepResult,
    heat: HeatView,
    doc_opt: Option<f64>,
) -> Vec<(usize, egui::Pos2)> {
    let algs: Vec<String> = result.points[0]
        .results
        .iter()
        .map(|r| algorithm_label_of(&r.algorithm))
        .collect();
    let mut h = heat;
    h.algorithm = h.algorithm.min(algs.len().saturating_sub(1));
    ui.horizontal(|ui| {
        egui::ComboBox::from_id_salt("heat-alg")
            .selected_text(algs[h.algorithm].clone())
            .show_ui(ui, |ui| {
                for (j, a) in algs.iter().enumerate() {
                    ui.selectable_value(&mut h.algorithm, j, a);
                }
            });
        egui::ComboBox::from_id_salt("heat-metric")
            .selected_text(h.metric.label())
            .show_ui(ui, |ui| {
                for m in Metric::ALL {
                    ui.selectable_value(&mut h.metric, m, m.label());
                }
            });
    });
    if h != heat {
        push(sink, E::SetHeat(h));
    }
    let (kx, ky) = (&result.vary[0], &result.vary[1]);
    let (nx, ny) = (kx.values.len(), ky.values.len());
    // Grid cell of each finished point.
    let cell_of = |p: &PointRecord| {
        let i = kx.values.iter().position(|v| {
            p.set
                .get(&kx.key)
                .is_some_and(|x| x.to_bits() == v.to_bits())
        })?;
        let j = ky.values.iter().position(|v| {
            p.set
                .get(&ky.key)
                .is_some_and(|x| x.to_bits() == v.to_bits())
        })?;
        Some((i, j))
    };
    let values: Vec<Option<f64>> = result
        .points
        .iter()
        .map(|p| metric_of(result, p, h.algorithm, h.metric, doc_opt))
        .collect();
    let (lo, hi) = values
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    ui.label(
        RichText::new(format!(
            "{} of {} over {} (x) and {} (y)",
            h.metric.label(),
            algs[h.algorithm],
            key_title_of(&kx.key),
            key_title_of(&ky.key)
        ))
        .strong(),
    );
    let size = egui::vec2(ui.available_width().min(760.0), 380.0);
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click());
    let painter = ui.painter_at(rect.expand(2.0));
    let plot = egui::Rect::from_min_max(
        rect.min + egui::vec2(70.0, 20.0),
        rect.max - egui::vec2(90.0, 40.0),
    );
    let (cw, ch) = (plot.width() / nx as f32, plot.height() / ny as f32);
    let cell_rect = |i: usize, j: usize| {
        egui::Rect::from_min_size(
            egui::pos2(
                plot.left() + cw * i as f32,
                plot.bottom() - ch * (j + 1) as f32,
            ),
            egui::vec2(cw, ch),
        )
    };
    let text_color = ui.visuals().text_color();
    let font = egui::FontId::proportional(11.0);
    let mut drawn = Vec::new();
    for (k, p) in result.points.iter().enumerate() {
        let Some((i, j)) = cell_of(p) else { continue };
        let r = cell_rect(i, j);
        let fill = match values[k] {
            Some(v) if hi > lo => heat_color((v - lo) / (hi - lo)),
            Some(_) => heat_color(0.5),
            None => Color32::from_gray(60),
        };
        painter.rect_filled(r.shrink(0.5), 0.0, fill);
        if cw > 44.0 && ch > 16.0 {
            let t = values[k].map_or_else(|| "—".into(), |v| format!("{v:.2}"));
            painter.text(
                r.center(),
                egui::Align2::CENTER_CENTER,
                t,
                font.clone(),
                Color32::BLACK,
            );
        }
        drawn.push((k, r.center()));
    }
    let every = |n: usize, room: f32| ((n as f32 * 40.0 / room).ceil() as usize).max(1);
    for (i, v) in kx
        .values
        .iter()
        .enumerate()
        .step_by(every(nx, plot.width()))
    {
        painter.text(
            egui::pos2(cell_rect(i, 0).center().x, plot.bottom() + 4.0),
            egui::Align2::CENTER_TOP,
            value_text(&kx.key, *v),
            font.clone(),
            text_color,
        );
    }
    painter.text(
        egui::pos2(plot.center().x, plot.bottom() + 22.0),
        egui::Align2::CENTER_TOP,
        key_title_of(&kx.key),
        font.clone(),
        text_color,
    );
    for (j, v) in ky
        .values
        .iter()
        .enumerate()
        .step_by(every(ny, plot.height() * 0.5))
    {
        painter.text(
            egui::pos2(plot.left() - 4.0, cell_rect(0, j).center().y),
            egui::Align2::RIGHT_CENTER,
            value_text(&ky.key, *v),
            font.clone(),
            text_color,
        );
    }
    painter.text(
        egui::pos2(rect.left(), plot.top() - 2.0),
        egui::Align2::LEFT_BOTTOM,
        key_title_of(&ky.key),
        font.clone(),
        text_color,
    );
    // The colour legend.
    let bar = egui::Rect::from_min_max(
        egui::pos2(plot.right() + 14.0, plot.top()),
        egui::pos2(plot.right() + 30.0, plot.bottom()),
    );
    let steps = 32;
    for s in 0..steps {
        let y0 = bar.bottom() - bar.height() * s as f32 / steps as f32;
        let y1 = bar.bottom() - bar.height() * (s + 1) as f32 / steps as f32;
        painter.rect_filled(
            egui::Rect::from_x_y_ranges(bar.x_range(), y1..=y0),
            0.0,
            heat_color((f64::from(s) + 0.5) / f64::from(steps)),
        );
    }
    if lo.is_finite() {
        for (v, y) in [(hi, bar.top()), (lo, bar.bottom())] {
            painter.text(
                egui::pos2(bar.right() + 4.0, y),
                egui::Align2::LEFT_CENTER,
                format!("{v:.2}"),
                font.clone(),
                text_color,
            );
        }
    }
    let under = |pos: egui::Pos2| {
        result.points.iter().enumerate().find_map(|(k, p)| {
            let (i, j) = cell_of(p)?;
            cell_rect(i, j).contains(pos).then_some(k)
        })
    };
    if let Some(k) = response.hover_pos().and_then(under) {
        painter.rect_stroke(
            cell_rect(
                cell_of(&result.points[k]).map_or(0, |c| c.0),
                cell_of(&result.points[k]).map_or(0, |c| c.1),
            ),
            0.0,
            egui::Stroke::new(2.0, Color32::WHITE),
            egui::StrokeKind::Inside,
        );
        let text = point_text(result, &result.points[k], doc_opt);
        response
            .clone()
            .on_hover_text_at_pointer(RichText::new(text).monospace());
    }
    if response.clicked()
        && let Some(k) = response.interact_pointer_pos().and_then(under)
    {
        push(sink, E::LoadPoint(k));
    }
    drawn
}
