//! What a picture or GIF frame carries besides the scene: a legend (the keys of what
//! is drawn) in the top-left corner and a caption line along the bottom (scenario,
//! algorithm, iteration, best length and gap), drawn with the app's font
//! (`epaint_default_fonts`) so no system font is needed. [`Layout`] says where they go
//! for a picture size, so that the camera can frame the scene clear of both
//! ([`crate::OrbitCamera::fit_in`]).

use ab_glyph::{FontRef, PxScale};
use image::{Rgba, RgbaImage};
use imageproc::drawing::{draw_filled_rect_mut, draw_text_mut, text_size};
use imageproc::rect::Rect;

/// One key of the legend.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendKey {
    /// What it names ("Best path").
    pub label: String,
    /// Its colour (sRGB).
    pub rgb: [u8; 3],
    /// A line (a path) rather than a swatch (an object).
    pub line: bool,
}

/// The legend and caption of one picture.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Annotation {
    /// The keys, top to bottom.
    pub legend: Vec<LegendKey>,
    /// The caption line ("paper · IACA (paper) · seed 1 · iteration 50 / 50 · Best 126.91 km · gap +14.6 %").
    pub caption: String,
}

/// Where the legend and caption go in a picture, pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    /// Text height, px.
    pub font_px: f32,
    /// The legend's box `[x0, y0, x1, y1]`.
    pub legend_px: [f32; 4],
    /// The caption bar `[x0, y0, x1, y1]` (the picture's full width).
    pub caption_px: [f32; 4],
}

impl Layout {
    /// The layout of `annotation` on a picture of `size_px`: text scaled with the
    /// picture's height (at least 13 px), the legend one row per key.
    pub fn of(annotation: &Annotation, size_px: [u32; 2]) -> Self {
        let [w, h] = [size_px[0] as f32, size_px[1] as f32];
        let font_px = (h / 48.0).max(13.0);
        let font = font();
        let scale = PxScale::from(font_px);
        let widest = annotation
            .legend
            .iter()
            .map(|k| text_size(scale, &font, &k.label).0 as f32)
            .fold(0.0_f32, f32::max);
        let pad = 0.6 * font_px;
        let row = 1.45 * font_px;
        let legend_w = if annotation.legend.is_empty() {
            0.0
        } else {
            2.0 * pad + 1.8 * font_px + widest
        };
        let legend_h = if annotation.legend.is_empty() {
            0.0
        } else {
            2.0 * pad + row * annotation.legend.len() as f32
        };
        let margin = pad;
        let caption_h = if annotation.caption.is_empty() {
            0.0
        } else {
            2.2 * font_px
        };
        Self {
            font_px,
            legend_px: [margin, margin, margin + legend_w, margin + legend_h],
            caption_px: [0.0, h - caption_h, w, h],
        }
    }

    /// The part of the picture the scene should fill `[x0, y0, x1, y1]`: above the
    /// caption, and right of or below the legend, whichever is larger.
    pub fn scene_region_px(&self, size_px: [u32; 2]) -> [f32; 4] {
        let [w, _] = [size_px[0] as f32, size_px[1] as f32];
        let bottom = self.caption_px[1];
        let gap = 0.5 * self.font_px;
        let right = [self.legend_px[2] + gap, 0.0, w, bottom];
        let below = [0.0, self.legend_px[3] + gap, w, bottom];
        let area = |r: [f32; 4]| (r[2] - r[0]).max(0.0) * (r[3] - r[1]).max(0.0);
        if self.legend_px[2] <= self.legend_px[0] {
            [0.0, 0.0, w, bottom]
        } else if area(right) >= area(below) {
            right
        } else {
            below
        }
    }
}

/// The app's proportional font (Ubuntu Light), embedded.
fn font() -> FontRef<'static> {
    FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT)
        .unwrap_or_else(|_| unreachable!("epaint's embedded font parses"))
}

/// Paint `annotation` onto `image` where [`Layout::of`] puts it.
pub fn annotate(image: &mut RgbaImage, annotation: &Annotation) {
    let size = [image.width(), image.height()];
    let layout = Layout::of(annotation, size);
    let font = font();
    let scale = PxScale::from(layout.font_px);
    let white = Rgba([255, 255, 255, 255]);
    let rect = |r: [f32; 4]| {
        Rect::at(r[0] as i32, r[1] as i32).of_size(
            ((r[2] - r[0]).max(1.0)) as u32,
            ((r[3] - r[1]).max(1.0)) as u32,
        )
    };
    let f = layout.font_px;
    if !annotation.legend.is_empty() {
        blend_rect(image, layout.legend_px, [12, 14, 20], 0.72);
        let pad = 0.6 * f;
        let row = 1.45 * f;
        let x = layout.legend_px[0] + pad;
        for (k, key) in annotation.legend.iter().enumerate() {
            let y = layout.legend_px[1] + pad + row * k as f32;
            let [r, g, b] = key.rgb;
            let c = Rgba([r, g, b, 255]);
            if key.line {
                draw_filled_rect_mut(image, rect([x, y + 0.45 * f, x + 1.3 * f, y + 0.6 * f]), c);
            } else {
                draw_filled_rect_mut(
                    image,
                    rect([x + 0.25 * f, y + 0.15 * f, x + 1.05 * f, y + 0.95 * f]),
                    c,
                );
            }
            draw_text_mut(
                image,
                white,
                (x + 1.8 * f) as i32,
                (y - 0.05 * f) as i32,
                scale,
                &font,
                &key.label,
            );
        }
    }
    if !annotation.caption.is_empty() {
        blend_rect(image, layout.caption_px, [12, 14, 20], 0.78);
        draw_text_mut(
            image,
            white,
            (0.8 * f) as i32,
            (layout.caption_px[1] + 0.55 * f) as i32,
            scale,
            &font,
            &annotation.caption,
        );
    }
}

/// Darken a rectangle towards `rgb` by `alpha` (a translucent panel).
fn blend_rect(image: &mut RgbaImage, r: [f32; 4], rgb: [u8; 3], alpha: f32) {
    let (w, h) = (image.width() as f32, image.height() as f32);
    let (x0, y0) = (r[0].clamp(0.0, w) as u32, r[1].clamp(0.0, h) as u32);
    let (x1, y1) = (r[2].clamp(0.0, w) as u32, r[3].clamp(0.0, h) as u32);
    for y in y0..y1 {
        for x in x0..x1 {
            let p = image.get_pixel_mut(x, y);
            for (c, &to) in p.0.iter_mut().zip(&rgb) {
                *c = (f32::from(*c) * (1.0 - alpha) + f32::from(to) * alpha) as u8;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn annotation() -> Annotation {
        Annotation {
            legend: vec![
                LegendKey {
                    label: "Start".into(),
                    rgb: [40, 220, 90],
                    line: false,
                },
                LegendKey {
                    label: "Best path".into(),
                    rgb: [80, 210, 255],
                    line: true,
                },
            ],
            caption: "paper · IACA (paper) · iteration 50 / 50 · best 126.91 km".into(),
        }
    }

    #[test]
    fn the_scene_region_clears_legend_and_caption() {
        let a = annotation();
        let l = Layout::of(&a, [1920, 1080]);
        let r = l.scene_region_px([1920, 1080]);
        assert!(
            l.caption_px[1] < 1080.0 && l.caption_px[1] > 1000.0,
            "{l:?}"
        );
        assert!(r[3] <= l.caption_px[1], "above the caption: {r:?}");
        let clear_right = r[0] >= l.legend_px[2];
        let clear_below = r[1] >= l.legend_px[3];
        assert!(
            clear_right || clear_below,
            "clear of the legend: {r:?} {l:?}"
        );
        // Text grows with the picture.
        assert!(Layout::of(&a, [3840, 2160]).font_px > l.font_px);
    }

    #[test]
    fn the_legend_and_caption_are_painted_where_the_layout_says() {
        let a = annotation();
        let mut img = RgbaImage::from_pixel(800, 500, Rgba([200, 200, 200, 255]));
        annotate(&mut img, &a);
        let l = Layout::of(&a, [800, 500]);
        let inside = |r: [f32; 4]| (r[0] as u32 + 2, r[1] as u32 + 2);
        let (x, y) = inside(l.legend_px);
        assert!(img.get_pixel(x, y).0[0] < 100, "the legend's panel is dark");
        let (x, y) = inside(l.caption_px);
        assert!(img.get_pixel(x, y).0[0] < 100, "the caption bar is dark");
        // Some white text in the caption bar.
        let bar = l.caption_px;
        let white = (bar[1] as u32..500)
            .flat_map(|y| (0..800).map(move |x| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0[0] > 200)
            .count();
        assert!(white > 50, "caption text: {white} white pixels");
        // Outside both, the picture is untouched.
        assert_eq!(img.get_pixel(700, 200).0, [200, 200, 200, 255]);
    }
}
