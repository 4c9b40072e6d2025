//! Animated GIFs of a colony run: one frame of the 3D view per iteration (frame 0 = the
//! initial pheromone), rendered headless with the same [`SceneRenderer`] as the PNG and
//! the app, quantised to 256 colours by NeuQuant with the overlay colours held exactly
//! ([`KEPT_RGB`]), so the start pillar stays green and the paths keep their hues.

use std::io::Write;
use std::path::Path;

use anyhow::{Context as _, Result, bail};
use egui_wgpu::wgpu;
use iaca::output::{AtomicFile, Backup};
use iaca::{Colony, NodeId};

use super::camera::OrbitCamera;
use super::headless::render_scene_on;
use super::scene::SceneRenderer;
use super::{GOAL_COLOR, START_COLOR, ViewSettings, overlays_from_colony, palette};

/// Default delay between frames, ms.
pub const DEFAULT_FRAME_MS: u32 = 150;
/// NeuQuant's sampling factor (1 best … 30 fastest).
const QUANT_SPEED: i32 = 15;
/// Colours every frame's palette holds exactly, beside NeuQuant's: the pillars and the
/// keys of the legend. NeuQuant spends its entries on large areas, so a small pillar's
/// green would otherwise take the nearest terrain colour (teal). The side-by-side
/// rival's orange is left to NeuQuant: its thick line is large enough, and a fixed
/// entry would draw the orange-brown of shaded slopes into it.
pub const KEPT_RGB: [[u8; 3]; 11] = [
    START_COLOR,
    GOAL_COLOR,
    palette::rgb(palette::BEST),
    palette::rgb(palette::OPTIMUM),
    palette::rgb(palette::TOUR),
    palette::rgb(palette::DEAD_ANT),
    palette::rgb(palette::ANT),
    palette::rgb(palette::SELECTION),
    palette::rgb(palette::HALO),
    palette::rgb(palette::GHOST),
    [255, 255, 255],
];

/// Squared RGB distance.
fn distance2(a: &[u8], b: &[u8]) -> u32 {
    let d = |k: usize| u32::from(a[k].abs_diff(b[k]));
    d(0) * d(0) + d(1) * d(1) + d(2) * d(2)
}

/// `rgba` (opaque pixels) as palette indices and an RGB palette of at most 256 colours:
/// NeuQuant's colours, then [`KEPT_RGB`]; each pixel takes the nearest of both.
pub fn quantise(rgba: &[u8]) -> (Vec<u8>, Vec<u8>) {
    let nq = color_quant::NeuQuant::new(QUANT_SPEED, 256 - KEPT_RGB.len(), rgba);
    let mut palette = nq.color_map_rgb();
    let kept_from = palette.len() / 3;
    for c in KEPT_RGB {
        palette.extend_from_slice(&c);
    }
    // A frame has far fewer colours than pixels: each is matched once.
    let mut seen: std::collections::HashMap<[u8; 4], u8> = std::collections::HashMap::new();
    let indices = rgba
        .chunks_exact(4)
        .map(|px| {
            let key = [px[0], px[1], px[2], px[3]];
            *seen.entry(key).or_insert_with(|| {
                let i = nq.index_of(px);
                let mut best = (distance2(&palette[3 * i..3 * i + 3], px), i);
                for (k, c) in KEPT_RGB.iter().enumerate() {
                    let d = distance2(c, px);
                    if d < best.0 {
                        best = (d, kept_from + k);
                    }
                }
                best.1 as u8
            })
        })
        .collect();
    (indices, palette)
}

/// An animated GIF being written: fixed size, one delay, loops forever.
pub struct GifWriter<W: Write> {
    encoder: ::gif::Encoder<W>,
    size: [u16; 2],
    delay_cs: u16,
    frames: usize,
}

impl GifWriter<AtomicFile> {
    /// Start a GIF at `path`. Nothing changes there until [`GifWriter::commit`]: the
    /// frames go into a temporary file beside it ([`AtomicFile`]), so a recording that
    /// fails, is cancelled or killed leaves the previous file as it was.
    pub fn create(path: &Path, size_px: [u32; 2], frame_ms: u32) -> Result<Self> {
        let file = AtomicFile::create(path, Backup::None)
            .with_context(|| format!("creating {}", path.display()))?;
        Self::new(file, size_px, frame_ms).with_context(|| format!("writing {}", path.display()))
    }

    /// Write the trailer and put the GIF in place.
    pub fn commit(self) -> Result<()> {
        Ok(self.finish()?.commit()?)
    }
}

impl<W: Write> GifWriter<W> {
    /// A GIF of `size_px` frames shown `frame_ms` each, into `out`.
    pub fn new(out: W, size_px: [u32; 2], frame_ms: u32) -> Result<Self> {
        let [w, h] = size_px;
        let (Ok(w16), Ok(h16)) = (u16::try_from(w), u16::try_from(h)) else {
            bail!("GIF size {w}×{h}: each side must be at most 65535 pixels");
        };
        if w16 == 0 || h16 == 0 {
            bail!("GIF size {w}×{h}: each side must be at least 1 pixel");
        }
        let mut encoder = ::gif::Encoder::new(out, w16, h16, &[])?;
        encoder.set_repeat(::gif::Repeat::Infinite)?;
        let delay_cs = u16::try_from(frame_ms.div_ceil(10).max(1)).unwrap_or(u16::MAX);
        Ok(Self {
            encoder,
            size: [w16, h16],
            delay_cs,
            frames: 0,
        })
    }

    /// Append one frame (must have the GIF's size).
    pub fn push(&mut self, image: &image::RgbaImage) -> Result<()> {
        let [w, h] = self.size;
        if image.dimensions() != (u32::from(w), u32::from(h)) {
            bail!(
                "frame of {}×{} pixels in a {w}×{h} GIF",
                image.width(),
                image.height()
            );
        }
        let (indices, palette) = quantise(image.as_raw());
        let mut frame = ::gif::Frame::from_palette_pixels(w, h, indices, palette, None);
        frame.delay = self.delay_cs;
        self.encoder.write_frame(&frame)?;
        self.frames += 1;
        Ok(())
    }

    /// Frames written so far.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Write the trailer and flush.
    pub fn finish(self) -> Result<W> {
        let mut out = self.encoder.into_inner()?;
        out.flush()?;
        Ok(out)
    }
}

/// What to record: view, size and pace.
#[derive(Clone, Copy, Debug)]
pub struct Recording<'a> {
    /// The camera of every frame.
    pub camera: &'a OrbitCamera,
    /// View settings of every frame.
    pub settings: &'a ViewSettings,
    /// Frame size, px.
    pub size_px: [u32; 2],
    /// Iterations to run after frame 0.
    pub iterations: u32,
    /// The exact optimum to draw, if any.
    pub optimal: Option<&'a [NodeId]>,
}

/// Render frame 0 (the colony as given), then step the colony `rec.iterations` times with
/// one frame after each, into `gif`. `progress(done, total)` is called after every frame
/// (`done` = frames written, `total` = iterations + 1); returning `false` stops early.
pub fn record_colony<W: Write>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    colony: &mut Colony,
    rec: &Recording<'_>,
    gif: &mut GifWriter<W>,
    progress: &mut dyn FnMut(u32, u32) -> bool,
) -> Result<()> {
    let total = rec.iterations + 1;
    let mut scene = SceneRenderer::new(device, queue, colony.world());
    for k in 0..total {
        if k > 0 {
            colony.step();
        }
        let overlays = overlays_from_colony(colony, rec.optimal);
        let image = render_scene_on(
            device,
            queue,
            &mut scene,
            &overlays,
            rec.camera,
            rec.settings,
            rec.size_px,
        )?;
        gif.push(&image)
            .with_context(|| format!("frame {k} of {total}"))?;
        if !progress(k + 1, total) {
            break;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use iaca::{Colony, ColonyParams, Scenario, Variant, World};

    use super::*;
    use crate::{marker_head_km, render_image_on};

    /// The first frame of `gif`, decoded to RGBA.
    fn first_frame(gif: &[u8]) -> image::RgbaImage {
        let mut options = ::gif::DecodeOptions::new();
        options.set_color_output(::gif::ColorOutput::RGBA);
        let mut decoder = options.read_info(gif).expect("a GIF");
        let (w, h) = (u32::from(decoder.width()), u32::from(decoder.height()));
        let frame = decoder
            .read_next_frame()
            .expect("decodes")
            .expect("a frame");
        image::RgbaImage::from_raw(w, h, frame.buffer.to_vec()).expect("the frame's pixels")
    }

    /// The paper scene at the app's recording size: the pixels of the start and goal
    /// pillars' heads in the decoded GIF are within a few levels of their colours.
    #[test]
    fn the_pillars_keep_their_colours_in_a_gif() {
        let Some(gpu) = crate::tests::gpu() else {
            return;
        };
        let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
        let colony = Colony::new(
            world.clone(),
            Variant::Iaca,
            ColonyParams::paper_defaults(),
            1,
        )
        .expect("colony");
        let overlays = overlays_from_colony(&colony, None);
        let size = [800, 500];
        let vp = [size[0] as f32, size[1] as f32];
        let cam = OrbitCamera::default_fitted(&world, vp);
        let settings = ViewSettings::default();
        let image = render_image_on(&gpu.0, &gpu.1, &world, &overlays, &cam, &settings, size)
            .expect("render");
        let mut gif = GifWriter::new(Vec::new(), size, DEFAULT_FRAME_MS).expect("writer");
        gif.push(&image).expect("a frame");
        let decoded = first_frame(&gif.finish().expect("the GIF"));
        for (node, color) in [(world.start(), START_COLOR), (world.goal(), GOAL_COLOR)] {
            let p = cam
                .project_km(
                    marker_head_km(&world, node),
                    vp,
                    settings.vertical_exaggeration,
                )
                .expect("the pillar in front of the camera");
            let (x, y) = (p[0] as u32, p[1] as u32);
            let rendered = image.get_pixel(x, y).0;
            assert!(
                distance2(&rendered, &color) <= 3 * 4,
                "the rendered head at {p:?} is {rendered:?}, not {color:?}"
            );
            let got = decoded.get_pixel(x, y).0;
            assert!(
                distance2(&got, &color) <= 3 * 6 * 6,
                "the head at {p:?} is {got:?} in the GIF, expected {color:?}"
            );
        }
    }
}
