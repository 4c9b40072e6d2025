//! Line charts drawn with `plotters` into an RGB buffer (bitmap backend only) and
//! written as PNG with the `png` crate; text in the Ubuntu Light font that egui
//! ships (`epaint_default_fonts`), so no system font is needed.

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{Context as _, Result, anyhow};
use plotters::prelude::*;

/// The font family name the charts use.
const FONT: &str = "sans-serif";

/// An RGB colour.
pub type Rgb = (u8, u8, u8);

/// An algorithm's colour, the one of the engine's table (the app's plots use it too).
pub fn algorithm_color(a: iaca::Algorithm) -> Rgb {
    let [r, g, b] = a.color_srgb();
    (r, g, b)
}

/// Colours (Okabe–Ito, readable by colour-blind readers).
pub const BLUE: Rgb = (0, 114, 178);
/// Orange-red.
pub const VERMILION: Rgb = (213, 94, 0);
/// Orange.
pub const ORANGE: Rgb = (230, 159, 0);
/// Green.
pub const GREEN: Rgb = (0, 158, 115);
/// Purple.
pub const PURPLE: Rgb = (204, 121, 167);
/// Black.
pub const INK: Rgb = (30, 30, 30);
/// Grey.
pub const GREY: Rgb = (120, 120, 120);

/// How a series is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// A solid line with a dot at every point.
    Solid,
    /// A dashed line with a dot at every point.
    Dashed,
    /// Dots only.
    Points,
}

/// One line of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: Rgb,
    /// Line style.
    pub stroke: Stroke,
    /// `(x, y)` points, in order.
    pub points: Vec<(f64, f64)>,
    /// Optional `(x, low, high)` whiskers.
    pub whiskers: Vec<(f64, f64, f64)>,
    /// Optional shaded band: `(x, low, high)`.
    pub band: Vec<(f64, f64, f64)>,
}

impl Series {
    /// A series with no whiskers or band.
    pub fn new(
        label: impl Into<String>,
        color: Rgb,
        stroke: Stroke,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self {
            label: label.into(),
            color,
            stroke,
            points,
            whiskers: Vec::new(),
            band: Vec::new(),
        }
    }
}

/// A horizontal or vertical reference line.
#[derive(Debug, Clone)]
pub struct Rule {
    /// Legend text.
    pub label: String,
    /// The x (vertical) or y (horizontal) value.
    pub at: f64,
    /// Whether it is vertical.
    pub vertical: bool,
    /// Colour.
    pub color: Rgb,
}

/// One chart of a figure.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Caption.
    pub title: String,
    /// X axis label.
    pub x_label: String,
    /// Y axis label.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Reference lines.
    pub rules: Vec<Rule>,
    /// Categorical x axis: tick labels at x = 0, 1, 2, …
    pub x_categories: Option<Vec<String>>,
    /// Y range; by default the data's, padded.
    pub y_range: Option<(f64, f64)>,
    /// X range; by default the data's, padded.
    pub x_range: Option<(f64, f64)>,
    /// The legend in the upper right corner instead of the upper left.
    pub legend_right: bool,
}

/// A figure: panels side by side.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Panels, left to right.
    pub panels: Vec<Panel>,
}

fn register_font() -> Result<()> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
            .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(anyhow!("the embedded chart font could not be loaded"))
    }
}

fn color(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// The padded range of `values` (`(0, 1)` when empty).
fn padded(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
    (lo - pad * span, hi + pad * span)
}

/// Draw `fig` and write it to `path` as an 8-bit RGB PNG of `fig.width × fig.height`.
pub fn draw(fig: &Figure, path: &Path) -> Result<()> {
    register_font()?;
    let (w, h) = (fig.width, fig.height);
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let n = fig.panels.len().max(1);
        let areas = root.split_evenly((1, n));
        for (panel, area) in fig.panels.iter().zip(&areas) {
            draw_panel(panel, area).map_err(|e| anyhow!("drawing {}: {e}", path.display()))?;
        }
        root.present()
            .map_err(|e| anyhow!("drawing {}: {e}", path.display()))?;
    }
    write_png(path, w, h, &buf)
}

fn write_png(path: &Path, w: u32, h: u32, rgb: &[u8]) -> Result<()> {
    let file =
        std::fs::File::create(path).with_context(|| format!("writing {}", path.display()))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header()
        .and_then(|mut wr| {
            wr.write_image_data(rgb)?;
            wr.finish()
        })
        .with_context(|| format!("writing {}", path.display()))
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

fn draw_panel(p: &Panel, area: &Area<'_>) -> Result<(), Box<dyn std::error::Error>> {
    let xs = p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0));
    let x_range = match (&p.x_categories, p.x_range) {
        (_, Some(r)) => r,
        (Some(c), None) => (-0.5, c.len() as f64 - 0.5),
        (None, None) => padded(
            xs.chain(p.rules.iter().filter(|r| r.vertical).map(|r| r.at)),
            0.04,
        ),
    };
    let y_range = p.y_range.unwrap_or_else(|| {
        let (lo, hi) = padded(
            p.series
                .iter()
                .flat_map(|s| {
                    s.points
                        .iter()
                        .map(|q| q.1)
                        .chain(s.whiskers.iter().flat_map(|w| [w.1, w.2]))
                        .chain(s.band.iter().flat_map(|w| [w.1, w.2]))
                })
                .chain(p.rules.iter().filter(|r| !r.vertical).map(|r| r.at)),
            0.08,
        );
        // Headroom for the legend, which sits at the top.
        let entries = (p.series.len() + p.rules.len()) as f64;
        (lo, hi + (hi - lo) * 0.07 * entries)
    });
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(62)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    let categories = p.x_categories.clone();
    let fmt_x = move |v: &f64| match &categories {
        Some(c) => {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 {
                c.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        }
        None => format!("{v}"),
    };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 16))
        .x_label_formatter(&fmt_x)
        .light_line_style(RGBColor(235, 235, 235));
    if let Some(c) = &p.x_categories {
        mesh.x_labels(c.len() + 1);
    }
    mesh.draw()?;

    for r in &p.rules {
        let style = color(r.color).stroke_width(1);
        let pts = if r.vertical {
            vec![(r.at, y_range.0), (r.at, y_range.1)]
        } else {
            vec![(x_range.0, r.at), (x_range.1, r.at)]
        };
        chart
            .draw_series(DashedLineSeries::new(pts, 6, 4, style))?
            .label(&r.label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
    }
    for s in &p.series {
        let c = color(s.color);
        if !s.band.is_empty() {
            let mut poly: Vec<(f64, f64)> = s.band.iter().map(|b| (b.0, b.2)).collect();
            poly.extend(s.band.iter().rev().map(|b| (b.0, b.1)));
            chart.draw_series(std::iter::once(Polygon::new(poly, c.mix(0.15).filled())))?;
        }
        for &(x, lo, hi) in &s.whiskers {
            // A vertical bar with caps, 8 px wide.
            let ws = c.mix(0.8).stroke_width(1);
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(x, lo), (x, hi)],
                ws,
            )))?;
            for y in [lo, hi] {
                chart.draw_series(std::iter::once(
                    EmptyElement::at((x, y)) + PathElement::new(vec![(-4, 0), (4, 0)], ws),
                ))?;
            }
        }
        let style = c.stroke_width(2);
        let legend_style = style;
        let anno = match s.stroke {
            Stroke::Solid => chart.draw_series(LineSeries::new(s.points.clone(), style))?,
            Stroke::Dashed => {
                chart.draw_series(DashedLineSeries::new(s.points.clone(), 8, 5, style))?
            }
            Stroke::Points => {
                chart.draw_series(s.points.iter().map(|&q| Circle::new(q, 4, c.filled())))?
            }
        };
        let dashed = s.stroke == Stroke::Dashed;
        // A series with no label has no legend entry.
        if !s.label.is_empty() {
            anno.label(&s.label).legend(move |(x, y)| {
                if dashed {
                    PathElement::new(vec![(x, y), (x + 9, y)], legend_style)
                } else {
                    PathElement::new(vec![(x, y), (x + 22, y)], legend_style)
                }
            });
        }
        if s.stroke != Stroke::Points && s.points.len() < 40 {
            chart.draw_series(s.points.iter().map(|&q| Circle::new(q, 3, c.filled())))?;
        }
    }
    if !p.series.is_empty() || !p.rules.is_empty() {
        chart
            .configure_series_labels()
            .label_font((FONT, 14))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .position(if p.legend_right {
                SeriesLabelPosition::UpperRight
            } else {
                SeriesLabelPosition::UpperLeft
            })
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_is_a_png_of_its_size() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f.png");
        let fig = Figure {
            width: 640,
            height: 320,
            panels: vec![
                Panel {
                    title: "τ after one deposit".into(),
                    x_label: "L (km)".into(),
                    y_label: "τ".into(),
                    series: vec![Series::new(
                        "a",
                        BLUE,
                        Stroke::Dashed,
                        vec![(1.0, 2.0), (2.0, 3.0)],
                    )],
                    rules: vec![Rule {
                        label: "τ_min".into(),
                        at: 2.5,
                        vertical: false,
                        color: GREY,
                    }],
                    ..Panel::default()
                },
                Panel {
                    x_categories: Some(vec!["0.1".into(), "0.3".into()]),
                    series: vec![Series::new("b", GREEN, Stroke::Points, vec![(0.0, 1.0)])],
                    ..Panel::default()
                },
            ],
        };
        draw(&fig, &path).unwrap();
        let img = image::open(&path).unwrap();
        assert_eq!((img.width(), img.height()), (640, 320));
        // Something was drawn: not every pixel is white.
        let rgb = img.to_rgb8();
        assert!(rgb.pixels().any(|p| p.0 != [255, 255, 255]));
    }
}
