//! The plots panel (right): tour length, successes per iteration and the best path's
//! altitude profile.

use egui::{Color32, RichText, Ui};
use egui_plot::{Bar, BarChart, HLine, Line, Plot, PlotPoints};

use crate::widgets::{fill_shape, heading_ui, legend_row_ui, nice_steps, palette};
use crate::{IacaApp, format};

/// X axis hints: the 1-2-5 labels may sit closer than egui_plot's default 60 px.
fn x_axis(label: &str) -> egui_plot::AxisHints<'static> {
    egui_plot::AxisHints::new_x()
        .label(label.to_owned())
        .label_spacing(30.0..=50.0)
}

/// Show `plot` with its background painted by [`fill_rect`] under it instead of by
/// egui_plot (cheap on a software rasteriser), and egui_plot's frame stroke on top.
fn show_plot<R>(
    app: &IacaApp,
    ui: &mut Ui,
    plot: Plot<'_>,
    build: impl FnOnce(&mut egui_plot::PlotUi<'_>) -> R,
) -> egui_plot::PlotResponse<R> {
    let slot = ui.painter().add(egui::Shape::Noop);
    let shown = plot.show_background(false).show(ui, build);
    let rect = shown.response.rect;
    let visuals = ui.visuals();
    ui.painter().set(
        slot,
        fill_shape(rect, visuals.extreme_bg_color, app.has_wgpu),
    );
    ui.painter().rect_stroke(
        rect,
        2,
        visuals.widgets.noninteractive.bg_stroke,
        egui::StrokeKind::Inside,
    );
    shown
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

/// A colony the plots show: its name, colour, run and shown snapshot (the colony's,
/// and side by side the rival's).
struct Colony<'a> {
    name: String,
    color: Color32,
    run: &'a crate::RunState,
    snap: Option<&'a std::sync::Arc<crate::worker::IterSnapshot>>,
}

/// The colonies on screen, the main one first.
fn colonies(app: &IacaApp) -> Vec<Colony<'_>> {
    let mut out = vec![Colony {
        name: crate::rival::short_label(app.state.algorithm).to_owned(),
        color: crate::rival::colors(app)[0],
        run: &app.run,
        snap: app.pane_snapshot(crate::Pane::Main),
    }];
    if let Some(r) = app.rival.run() {
        out.push(Colony {
            name: app.rival.label(app.state.algorithm),
            color: crate::rival::colors(app)[1],
            run: r,
            snap: app.pane_snapshot(crate::Pane::Rival),
        });
    }
    out
}

/// The successes plot's series: per colony on screen, its name, colour and
/// `[iteration, ants that reached the goal]`.
pub fn success_series(app: &IacaApp) -> Vec<(String, Color32, Vec<[f64; 2]>)> {
    let colonies = colonies(app);
    let solo = colonies.len() == 1;
    colonies
        .iter()
        .map(|c| {
            let counts = c
                .run
                .history
                .iter()
                .filter_map(|s| s.report.as_ref())
                .map(|r| [f64::from(r.iteration), f64::from(r.succeeded)])
                .collect();
            if solo {
                ("reached the goal".to_owned(), palette::OPTIMUM, counts)
            } else {
                (format!("{} reached the goal", c.name), c.color, counts)
            }
        })
        .collect()
}

/// `[distance along the path km, value(node)]` at each node of the path `nodes`.
fn along_path(
    world: &iaca::World,
    nodes: &[iaca::NodeId],
    value: impl Fn(iaca::NodeId) -> f64,
) -> Vec<[f64; 2]> {
    let mut d = 0.0;
    nodes
        .iter()
        .enumerate()
        .map(|(i, &n)| {
            if i > 0 {
                d += world.path_length_km(&nodes[i - 1..=i]);
            }
            [d, value(n)]
        })
        .collect()
}

/// The altitude plot's flight-altitude series: per colony on screen that has a best
/// path, its name, colour and `[distance along the path km, altitude km]` at its nodes.
pub fn profile_series(app: &IacaApp) -> Vec<(String, Color32, Vec<[f64; 2]>)> {
    let colonies = colonies(app);
    let solo = colonies.len() == 1;
    let world = &app.doc.world;
    colonies
        .iter()
        .filter_map(|c| {
            let b = c.snap?.best.as_ref()?;
            let points = along_path(world, &b.nodes, |n| world.altitude_km(n));
            let name = if solo {
                "flight altitude".to_owned()
            } else {
                format!("{} flight altitude", c.name)
            };
            Some((name, c.color, points))
        })
        .collect()
}

/// The altitude plot's flyable-track series: per colony on screen whose best path has
/// a track, its name, colour (the warning colour where it cannot be flown) and
/// `[distance along the track km, altitude km]` at its (decimated) samples.
pub fn track_profile_series(app: &IacaApp) -> Vec<(String, Color32, Vec<[f64; 2]>)> {
    track_profiles(app)
        .into_iter()
        .map(|(name, color, t)| {
            let points = t.profile.iter().map(|p| [p[0], p[1]]).collect();
            (name, color, points)
        })
        .collect()
}

/// The colonies' tracks with the altitude plot's name and colour for each.
fn track_profiles(app: &IacaApp) -> Vec<(String, Color32, std::sync::Arc<crate::ShownTrack>)> {
    let colonies = colonies(app);
    let solo = colonies.len() == 1;
    [crate::Pane::Main, crate::Pane::Rival]
        .into_iter()
        .zip(&colonies)
        .filter_map(|(pane, c)| {
            let t = app.view.track(pane)?;
            let name = if solo {
                "flyable track".to_owned()
            } else {
                format!("{} flyable track", c.name)
            };
            let color = if t.flyable() {
                palette::TRACK
            } else {
                palette::TRACK_WARNING
            };
            Some((name, color, t.clone()))
        })
        .collect()
}

/// The iteration the plots mark as viewed (while scrubbing the timeline; `None`: the
/// latest is on screen and nothing is marked).
pub fn viewed_iteration_marked(app: &IacaApp) -> Option<u32> {
    app.run.shown.is_some().then(|| app.iteration_shown())
}

/// The marker of the iteration viewed while scrubbing the timeline (`None`: the latest
/// is on screen).
fn viewed_iteration(app: &IacaApp) -> Option<egui_plot::VLine> {
    viewed_iteration_marked(app).map(|k| {
        egui_plot::VLine::new("viewed iteration", f64::from(k))
            .color(VIEWED)
            .width(1.5)
    })
}

/// The viewed iteration's marker colour.
const VIEWED: Color32 = Color32::from_rgba_premultiplied(200, 200, 200, 200);

/// Terrain under a path in the altitude profile.
const TERRAIN: Color32 = Color32::from_rgb(160, 130, 90);

/// Terrain + clearance under the flyable track in the altitude profile.
const CLEARANCE: Color32 = Color32::from_rgb(140, 190, 110);

/// The room kept below an optimum line so that it never sits on the plot's edge: this
/// fraction of the span from the optimum to the highest value plotted.
const OPTIMUM_MARGIN: f64 = 0.1;

/// Right panel: length per iteration, successes per iteration, altitude profile; side
/// by side, each for both colonies. Returns where the tour-length plot was drawn and
/// its transform, when it was.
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
            let colonies = colonies(app);
            let total = f64::from(app.engine_params().iterations.max(1));
            heading_ui(ui, "Tour length per iteration");
            // Side by side: both colonies' best so far (the mean, near the rival's
            // colour, is left out).
            let curves = crate::rival::length_curves(app);
            let solo = curves.len() == 1;
            let mean: Vec<[f64; 2]> = reports
                .iter()
                .filter_map(|r| r.mean_km.map(|m| [f64::from(r.iteration), m]))
                .collect();
            let mut entries: Vec<(&str, Color32)> =
                curves.iter().map(|(n, c, _)| (n.as_str(), *c)).collect();
            if solo {
                entries.push(("mean of iteration", palette::MEAN));
            }
            if app.doc.optimum_km().is_some() {
                entries.push(("exact optimum", palette::OPTIMUM));
            }
            legend_row_ui(ui, &entries);
            let no_tour = curves.iter().all(|(_, _, p)| p.is_empty()) && mean.is_empty();
            if reports.is_empty() {
                placeholder_ui(ui, h, "No iterations yet");
            } else if no_tour {
                placeholder_ui(
                    ui,
                    h,
                    &format!(
                        "No ant has reached the goal in {} iteration{}",
                        reports.len(),
                        if reports.len() == 1 { "" } else { "s" }
                    ),
                );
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
                    let top = curves
                        .iter()
                        .flat_map(|(_, _, p)| p.iter())
                        .chain(mean.iter())
                        .map(|p| p[1])
                        .fold(o, f64::max);
                    let room = (OPTIMUM_MARGIN * (top - o)).max(0.01 * o);
                    plot = plot.include_y(o).include_y(o - room);
                }
                let shown_plot = show_plot(app, ui, plot, |p| {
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
                    if let Some(v) = viewed_iteration(app) {
                        p.vline(v);
                    }
                });
                lengths_rect = Some((shown_plot.response.rect, shown_plot.transform));
            }
            heading_ui(ui, "Ants reaching the goal");
            if colonies.len() > 1 {
                let names: Vec<(&str, Color32)> = colonies
                    .iter()
                    .map(|c| (c.name.as_str(), c.color))
                    .collect();
                legend_row_ui(ui, &names);
            }
            if reports.is_empty() {
                placeholder_ui(ui, h * 0.8, "No iterations yet");
            } else {
                let ants = colonies
                    .iter()
                    .map(|c| c.run.engine_params().ants)
                    .max()
                    .unwrap_or(1);
                let plot = Plot::new("successes")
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
                    .include_y(f64::from(ants))
                    .allow_scroll(false);
                show_plot(app, ui, plot, |p| {
                    let series = success_series(app);
                    let width = 0.8 / series.len().max(1) as f64;
                    for (k, (name, color, counts)) in series.into_iter().enumerate() {
                        // Side by side, each iteration's bars stand next to each other.
                        let offset = (k as f64 - 0.5 * (colonies.len() - 1) as f64) * width;
                        let bars = counts
                            .iter()
                            .map(|&[x, y]| Bar::new(x + offset, y).width(width))
                            .collect();
                        p.bar_chart(BarChart::new(name, bars).color(color));
                    }
                    if let Some(v) = viewed_iteration(app) {
                        p.vline(v);
                    }
                });
            }
            heading_ui(ui, "Altitude profile of the best path");
            let world = &app.doc.world;
            let profiles: Vec<(&Colony<'_>, iaca::BestPath)> = colonies
                .iter()
                .filter_map(|c| c.snap.and_then(|s| s.best.clone()).map(|b| (c, b)))
                .collect();
            let flight_names: Vec<String> = colonies
                .iter()
                .map(|c| {
                    if colonies.len() == 1 {
                        "flight altitude".to_owned()
                    } else {
                        format!("{} flight altitude", c.name)
                    }
                })
                .collect();
            let mut entries: Vec<(&str, Color32)> = colonies
                .iter()
                .zip(&flight_names)
                .map(|(c, n)| (n.as_str(), c.color))
                .collect();
            let tracks = track_profiles(app);
            if let Some((_, color, _)) = tracks.first() {
                // Side by side the rival's track is dashed.
                entries.push((
                    if tracks.len() == 1 {
                        "flyable track"
                    } else {
                        "flyable tracks"
                    },
                    *color,
                ));
            }
            entries.push(("terrain", TERRAIN));
            if !tracks.is_empty() {
                entries.push(("clearance", CLEARANCE));
            }
            entries.push(("ceiling", Color32::LIGHT_RED));
            legend_row_ui(ui, &entries);
            if profiles.is_empty() {
                placeholder_ui(ui, h, "No path yet");
                return;
            }
            let plot = Plot::new("profile")
                .height(h)
                .custom_x_axes(vec![x_axis("distance along path (km)")])
                .y_axis_label("km")
                .x_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
                .y_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
                .label_formatter(hover_label("distance (km)", format::km_value, format::km))
                .include_y(0.0)
                .include_y(app.doc.scenario.space.ceiling_km)
                .allow_scroll(false);
            show_plot(app, ui, plot, |p| {
                p.hline(
                    HLine::new("ceiling", app.doc.scenario.space.ceiling_km)
                        .color(Color32::LIGHT_RED),
                );
                for (k, (c, b)) in profiles.iter().enumerate() {
                    let ground = along_path(world, &b.nodes, |n| world.terrain_km(n));
                    // The first path's terrain filled, the second's as a dashed line.
                    let terrain = Line::new(
                        if profiles.len() == 1 {
                            "terrain".to_owned()
                        } else {
                            format!("terrain under {}", c.name)
                        },
                        PlotPoints::from(ground),
                    )
                    .color(TERRAIN);
                    p.line(if k == 0 {
                        terrain.fill(0.0)
                    } else {
                        terrain.style(egui_plot::LineStyle::dashed_loose())
                    });
                }
                for (name, color, flight) in profile_series(app) {
                    p.line(
                        Line::new(name, PlotPoints::from(flight))
                            .color(color)
                            .width(2.0),
                    );
                }
                // The first track's terrain and terrain + clearance (dashed), the
                // tracks over the grid paths' altitudes.
                let clearance = app.doc.scenario.aircraft.clearance_km;
                for (k, (name, color, t)) in tracks.iter().enumerate() {
                    let along = |f: &dyn Fn(&[f64; 3]) -> f64| {
                        PlotPoints::from(t.profile.iter().map(|q| [q[0], f(q)]).collect::<Vec<_>>())
                    };
                    if k == 0 {
                        p.line(
                            Line::new("terrain under the track", along(&|q| q[2]))
                                .color(TERRAIN)
                                .width(1.0),
                        );
                        p.line(
                            Line::new("clearance", along(&|q| q[2] + clearance))
                                .color(CLEARANCE)
                                .style(egui_plot::LineStyle::dashed_dense()),
                        );
                    }
                    let line = Line::new(name.as_str(), along(&|q| q[1]))
                        .color(*color)
                        .width(1.2);
                    p.line(if k == 0 {
                        line
                    } else {
                        line.style(egui_plot::LineStyle::dashed_dense())
                    });
                }
            });
        });
    lengths_rect
}
