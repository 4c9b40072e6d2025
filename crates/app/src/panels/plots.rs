//! The plots panel (right): tour length, successes per iteration and the best path's
//! altitude profile.

use egui::{Color32, RichText, Ui};
use egui_plot::{Bar, BarChart, HLine, Line, Plot, PlotPoints};

use crate::widgets::{heading_ui, legend_row_ui, nice_steps, palette};
use crate::{IacaApp, format};

/// X axis hints: the 1-2-5 labels may sit closer than egui_plot's default 60 px.
fn x_axis(label: &str) -> egui_plot::AxisHints<'static> {
    egui_plot::AxisHints::new_x()
        .label(label.to_owned())
        .label_spacing(30.0..=50.0)
}

/// What an empty plot shows instead of meaningless axes.
pub(super) fn placeholder_ui(ui: &mut Ui, height: f32, text: &str) {
    let (rect, _) = ui.allocate_exact_size(
        egui::vec2(ui.available_width(), height),
        egui::Sense::hover(),
    );
    ui.painter()
        .rect_filled(rect, 4.0, ui.visuals().extreme_bg_color);
    ui.put(rect, egui::Label::new(RichText::new(text).weak()));
}

/// Hover text of a plot: the nearest point's series and values, else the pointer's.
fn hover_label<'a>(
    x_name: &'a str,
    x_text: fn(f64) -> String,
    y_text: fn(f64) -> String,
) -> impl Fn(&egui_plot::HoverPosition<'_>) -> Option<String> + 'a {
    move |pos| match pos {
        egui_plot::HoverPosition::NearDataPoint {
            plot_name,
            position,
            ..
        } => Some(format!(
            "{plot_name}\n{x_name} {}: {}",
            x_text(position.x),
            y_text(position.y)
        )),
        egui_plot::HoverPosition::Elsewhere { position } => Some(format!(
            "{x_name} {}: {}",
            x_text(position.x),
            y_text(position.y)
        )),
    }
}

/// An iteration number as the lengths plot's hover names it.
fn iteration_text(x: f64) -> String {
    format!("{x:.0}")
}

/// Right panel: length per iteration, successes per iteration, altitude profile.
/// Returns where the tour-length plot was drawn and its transform, when it was.
pub fn plots_ui(app: &IacaApp, ui: &mut Ui) -> Option<(egui::Rect, egui_plot::PlotTransform)> {
    let mut lengths_rect = None;
    egui::Panel::right("plots")
        .default_size(380.0)
        .show(ui, |ui| {
            let h = ((ui.available_height() - 150.0) / 3.0).max(110.0);
            let reports: Vec<_> = app
                .run
                .history
                .iter()
                .filter_map(|s| s.report.clone())
                .collect();
            let shown = app.shown_snapshot().map_or(0, |s| s.iteration);
            let total = f64::from(app.engine_params().iterations.max(1));
            heading_ui(ui, "Tour length per iteration");
            // Side by side: both colonies' best so far (the mean, near the rival's
            // colour, is left out).
            let curves = crate::rival::length_curves(app);
            let solo = curves.len() == 1;
            let mut entries: Vec<(&str, Color32)> =
                curves.iter().map(|(n, c, _)| (n.as_str(), *c)).collect();
            if solo {
                entries.push(("mean of iteration", palette::MEAN));
            }
            if app.doc.optimum_km().is_some() {
                entries.push(("exact optimum", palette::OPTIMUM));
            }
            legend_row_ui(ui, &entries);
            if reports.is_empty() {
                placeholder_ui(ui, h, "No iterations yet");
            } else {
                let mut plot = Plot::new("lengths")
                    .height(h)
                    .custom_x_axes(vec![x_axis("iteration")])
                    .y_axis_label("km")
                    .x_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
                    .y_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
                    .label_formatter(hover_label("iteration", iteration_text, format::km))
                    .include_x(0.0)
                    .include_x(total)
                    .allow_scroll(false);
                if let Some(o) = app.doc.optimum_km() {
                    plot = plot.include_y(o);
                }
                let shown_plot = plot.show(ui, |p| {
                    let mean: Vec<[f64; 2]> = reports
                        .iter()
                        .filter_map(|r| r.mean_km.map(|m| [f64::from(r.iteration), m]))
                        .collect();
                    if solo {
                        p.line(
                            Line::new("mean of iteration", PlotPoints::from(mean))
                                .color(palette::MEAN),
                        );
                    }
                    for (name, color, points) in curves.iter().rev() {
                        p.line(
                            Line::new(name.as_str(), PlotPoints::from(points.clone()))
                                .color(*color)
                                .width(2.5),
                        );
                    }
                    if let Some(o) = app.doc.optimum_km() {
                        p.hline(HLine::new("exact optimum", o).color(palette::OPTIMUM));
                    }
                    if app.run.shown.is_some() {
                        p.vline(
                            egui_plot::VLine::new("shown iteration", f64::from(shown))
                                .color(Color32::from_white_alpha(60)),
                        );
                    }
                });
                lengths_rect = Some((shown_plot.response.rect, shown_plot.transform));
            }
            heading_ui(ui, "Ants reaching the goal");
            if reports.is_empty() {
                placeholder_ui(ui, h * 0.8, "No iterations yet");
            } else {
                Plot::new("successes")
                    .height(h * 0.8)
                    .custom_x_axes(vec![x_axis("iteration")])
                    .x_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
                    .y_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
                    .label_formatter(hover_label("iteration", iteration_text, |y| {
                        format!("{y:.0} ants")
                    }))
                    .include_x(0.0)
                    .include_x(total)
                    .include_y(0.0)
                    .include_y(f64::from(app.engine_params().ants))
                    .allow_scroll(false)
                    .show(ui, |p| {
                        let bars = reports
                            .iter()
                            .map(|r| {
                                Bar::new(f64::from(r.iteration), f64::from(r.succeeded)).width(0.8)
                            })
                            .collect();
                        p.bar_chart(
                            BarChart::new("reached the goal", bars).color(palette::OPTIMUM),
                        );
                    });
            }
            heading_ui(ui, "Altitude profile of the best path");
            let world = &app.doc.world;
            let best = app.shown_snapshot().and_then(|s| s.best.clone());
            legend_row_ui(
                ui,
                &[
                    ("flight altitude", palette::BEST),
                    ("terrain", Color32::from_rgb(160, 130, 90)),
                    ("ceiling", Color32::LIGHT_RED),
                ],
            );
            let Some(b) = best else {
                placeholder_ui(ui, h, "No path yet");
                return;
            };
            Plot::new("profile")
                .height(h)
                .custom_x_axes(vec![x_axis("distance along path (km)")])
                .y_axis_label("km")
                .x_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
                .y_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
                .label_formatter(hover_label("distance (km)", format::km_value, format::km))
                .include_y(0.0)
                .include_y(app.doc.scenario.space.ceiling_km)
                .allow_scroll(false)
                .show(ui, |p| {
                    p.hline(
                        HLine::new("ceiling", app.doc.scenario.space.ceiling_km)
                            .color(Color32::LIGHT_RED),
                    );
                    let (mut ground, mut flight) = (Vec::new(), Vec::new());
                    let mut d = 0.0;
                    for (k, &n) in b.nodes.iter().enumerate() {
                        if k > 0 {
                            d += world.path_length_km(&b.nodes[k - 1..=k]);
                        }
                        ground.push([d, world.terrain_km(n)]);
                        flight.push([d, world.altitude_km(n)]);
                    }
                    p.line(
                        Line::new("terrain", PlotPoints::from(ground))
                            .color(Color32::from_rgb(160, 130, 90))
                            .fill(0.0),
                    );
                    p.line(
                        Line::new("flight altitude", PlotPoints::from(flight))
                            .color(palette::BEST)
                            .width(2.0),
                    );
                });
        });
    lengths_rect
}
