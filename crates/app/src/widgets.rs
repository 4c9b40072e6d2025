//! The app's look and its small shared widgets: the palette, the global style, text
//! widths, text fields sized to their content, headings, the plots' 1-2-5 grid and their legend row. It depends on egui and
//! the renderer's palette only, nothing of the app, so that every panel and view can use it.

use egui::{Color32, RichText, Ui};

/// Colours shared by the panels and the top view.
pub mod palette {
    use egui::Color32;
    /// The overlays' colours, one palette for both views, the legend and the plots.
    pub use iaca_render::palette::{BEST, OPTIMUM, TRACK, TRACK_WARNING};
    /// Mean tour length.
    pub const MEAN: Color32 = Color32::from_rgb(255, 170, 60);
    /// Accent for headings.
    pub const ACCENT: Color32 = Color32::from_rgb(255, 196, 0);
}

/// Cover `rect` with the opaque `color`. With wgpu (`gpu`) it is the renderer's
/// [`fill`](iaca_render::fill), which a software rasteriser draws about 25 times faster
/// than egui's own rectangle (the panels' plain backgrounds were most of a frame's cost
/// there); without, egui's rectangle. Square corners only.
pub fn fill_rect(painter: &egui::Painter, rect: egui::Rect, color: Color32, gpu: bool) {
    painter.add(fill_shape(rect, color, gpu));
}

/// The shape [`fill_rect`] paints (for a slot reserved before what goes on top of it).
pub fn fill_shape(rect: egui::Rect, color: Color32, gpu: bool) -> egui::Shape {
    if gpu {
        egui::Shape::Callback(iaca_render::fill(rect, color))
    } else {
        egui::Shape::rect_filled(rect, 0.0, color)
    }
}

/// Global look: dark theme, slightly larger text for projectors.
pub fn style(ctx: &egui::Context) {
    ctx.set_visuals(egui::Visuals::dark());
    ctx.global_style_mut(|s| {
        s.spacing.slider_width = 108.0;
        s.spacing.item_spacing = egui::vec2(8.0, 6.0);
        for (_, font) in s.text_styles.iter_mut() {
            font.size *= 1.08;
        }
    });
}

/// Width of `text` in `style`, one line.
pub fn text_width(ui: &Ui, text: &str, style: &egui::TextStyle) -> f32 {
    let font = style.resolve(ui.style());
    ui.painter()
        .layout_no_wrap(text.to_owned(), font, Color32::WHITE)
        .size()
        .x
}

/// Width of a button showing `text` in `style`.
pub fn button_width(ui: &Ui, text: &str, style: &egui::TextStyle) -> f32 {
    text_width(ui, text, style) + 2.0 * ui.spacing().button_padding.x
}

/// Width of a slider's value box showing `text`.
pub fn value_width(ui: &Ui, text: &str) -> f32 {
    button_width(ui, text, &ui.style().drag_value_text_style).max(ui.spacing().interact_size.x)
}

/// The inner margin of a one-line text field, set on each so that [`field_width`] knows it.
pub const FIELD_MARGIN: egui::Margin = egui::Margin::symmetric(4, 2);

/// Width of a one-line text field (margin [`FIELD_MARGIN`]) that shows the widest of
/// `texts` whole, with room for the cursor; at least `min_width`.
pub fn field_width(ui: &Ui, texts: &[&str], min_width: f32) -> f32 {
    let widest = texts
        .iter()
        .map(|t| text_width(ui, t, &egui::TextStyle::Body))
        .fold(0.0, f32::max);
    let margin = f32::from(FIELD_MARGIN.left) + f32::from(FIELD_MARGIN.right);
    // The cursor and the frame's stroke.
    let slack = 4.0;
    (widest + margin + slack).max(min_width)
}

/// A one-line text field as wide as [`field_width`] of `widest` and its own text.
pub fn sized_field<'t>(
    ui: &Ui,
    text: &'t mut String,
    widest: &str,
    min_width: f32,
) -> egui::TextEdit<'t> {
    let w = field_width(ui, &[widest, text.as_str()], min_width);
    egui::TextEdit::singleline(text)
        .margin(FIELD_MARGIN)
        .desired_width(w)
        .min_size(egui::vec2(w, 0.0))
}

/// A heading: strong, in the accent colour.
pub fn heading_ui(ui: &mut Ui, text: &str) {
    ui.add_space(4.0);
    ui.label(RichText::new(text).strong().color(palette::ACCENT));
}

/// Grid steps in a 1-2-5 progression where each step divides the next
/// (1 → 2 → 10, 2 → 10 → 20, 5 → 10 → 20), so the labels of a level never crowd.
pub fn nice_steps(input: egui_plot::GridInput) -> [f64; 3] {
    let base = input.base_step_size.abs().max(1e-9);
    let p = 10f64.powf(base.log10().floor());
    let first = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&s| s >= base * (1.0 - 1e-9))
        .unwrap_or(10.0 * p);
    let next = |s: f64| {
        let m = s / 10f64.powf(s.log10().floor());
        // 1 → 2 → 10 → 20 …, 5 → 10: every step divides the next.
        if (m.round() - 2.0).abs() < 1e-6 {
            s * 5.0
        } else {
            s * 2.0
        }
    };
    let second = next(first);
    [first, second, next(second)]
}

/// The colour of a plot legend's names: near-white, readable on the dark panel.
pub const LEGEND_TEXT: Color32 = Color32::from_gray(225);

/// A plot's legend, drawn above it so that it never covers the data.
pub fn legend_row_ui(ui: &mut Ui, entries: &[(&str, Color32)]) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 4.0;
        for (k, (name, color)) in entries.iter().enumerate() {
            // An entry moves to the next row whole (its swatch with its name).
            let width = 18.0
                + 4.0
                + ui.painter()
                    .layout_no_wrap(
                        (*name).to_owned(),
                        egui::FontId::proportional(12.5),
                        LEGEND_TEXT,
                    )
                    .size()
                    .x;
            if k > 0 && ui.available_size_before_wrap().x < width {
                ui.end_row();
            }
            let (r, _) = ui.allocate_exact_size(egui::vec2(18.0, 12.0), egui::Sense::hover());
            ui.painter()
                .hline(r.x_range(), r.center().y, egui::Stroke::new(3.0, *color));
            // Legible beside the plot: body size, near-white.
            ui.add(
                egui::Label::new(RichText::new(*name).size(12.5).color(LEGEND_TEXT))
                    .wrap_mode(egui::TextWrapMode::Extend),
            );
            ui.add_space(6.0);
        }
    });
}

/// egui's number parsing: spaces ignored, the minus sign U+2212 read as '-', an optional " km".
pub fn parse_number(text: &str) -> Option<f64> {
    let t: String = text
        .trim()
        .trim_end_matches("km")
        .chars()
        .filter(|c| !c.is_whitespace())
        .map(|c| if c == '−' { '-' } else { c })
        .collect();
    t.parse().ok()
}

/// The run's timeline as a slider over the iterations so far (the bottom bar's
/// *Timeline* and the presentation overlay's *Replay*), labelled by `label`: moving it
/// shows an earlier iteration, its right end the latest.
pub fn timeline_slider(
    app: &crate::IacaApp,
    sink: &mut crate::CommandSink,
    ui: &mut egui::Ui,
    label: egui::Id,
) {
    let last = app.run.history().len().saturating_sub(1);
    let mut k = app.run.shown.unwrap_or(last);
    let r = ui
        .add_enabled(
            last > 0,
            egui::Slider::new(&mut k, 0..=last.max(1)).prefix("iteration "),
        )
        .labelled_by(label);
    if r.changed() {
        sink.push(crate::AppCommand::Run(
            crate::command::RunCommand::ShowIteration((k < last).then_some(k)),
        ));
    }
}
