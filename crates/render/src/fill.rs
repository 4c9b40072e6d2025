//! Solid fills inside egui's pass, drawn by pipelines of their own.
//!
//! egui draws every shape with one blended, textured shader. On a GPU that costs nothing,
//! but on a software rasteriser (lavapipe) it costs about 50 ns a pixel, so the panels'
//! plain backgrounds (most of a window's area) cost more than everything else in the
//! frame. A [`fill`] is a paint callback that covers its rectangle with one colour through
//! a constant-colour pipeline (the colour is the blend constant, so there are no buffers;
//! a translucent colour takes two such passes, darken then add),
//! which lavapipe draws about as fast as it clears: a full 1500 × 920 window in about
//! 2 ms instead of about 70.
//!
//! [`install`](crate::install) puts the pipeline into egui's callback resources; a fill
//! painted before that draws nothing (the app falls back to egui's own rectangle where it
//! has no wgpu render state).

use egui_wgpu::wgpu;

/// The constant-colour pipelines, kept in egui's `callback_resources`.
pub(crate) struct FillResources {
    /// `result = constant`: an opaque colour.
    pipeline: wgpu::RenderPipeline,
    /// `result = destination · constant`: the first half of a translucent colour,
    /// darkening what is under it by `1 − alpha`.
    scale: wgpu::RenderPipeline,
    /// `result = destination + constant`: the second half, adding the premultiplied colour.
    add: wgpu::RenderPipeline,
    /// egui's target decodes gamma on write: the constant is given in linear values.
    srgb_target: bool,
}

const SHADER: &str = r"
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    return vec4<f32>(f32(i32(i & 1u) * 4 - 1), f32(i32(i >> 1u) * 4 - 1), 0.0, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return vec4<f32>(1.0);
}
";

impl FillResources {
    pub(crate) fn new(device: &wgpu::Device, target: wgpu::TextureFormat) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("iaca fill"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("iaca fill"),
            bind_group_layouts: &[],
            immediate_size: 0,
        });
        let component = |src_factor, dst_factor| wgpu::BlendComponent {
            src_factor,
            dst_factor,
            operation: wgpu::BlendOperation::Add,
        };
        let make = |label, blend: wgpu::BlendComponent| {
            let blend = wgpu::BlendState {
                color: blend,
                alpha: blend,
            };
            super::egui_view::fullscreen_pipeline(
                device,
                label,
                &shader,
                &layout,
                target,
                Some(blend),
            )
        };
        use wgpu::BlendFactor::{Constant, One, Zero};
        // The shader writes 1, so `src · Constant` is the blend constant itself.
        let pipeline = make("iaca fill", component(Constant, Zero));
        let scale = make("iaca fill scale", component(Zero, Constant));
        let add = make("iaca fill add", component(Constant, One));
        Self {
            pipeline,
            scale,
            add,
            srgb_target: target.is_srgb(),
        }
    }
}

/// `color` (premultiplied, as egui's colours are) in a target's encoding
/// (`srgb_target`: one that encodes linear values to gamma on write), as egui's shader
/// would output it.
fn encoded(color: egui::Color32, srgb_target: bool) -> [f32; 4] {
    if srgb_target {
        egui::Rgba::from(color).to_array()
    } else {
        color.to_normalized_gamma_f32()
    }
}

fn wgpu_color([r, g, b, a]: [f32; 4]) -> wgpu::Color {
    wgpu::Color {
        r: f64::from(r),
        g: f64::from(g),
        b: f64::from(b),
        a: f64::from(a),
    }
}

/// The blend constant that writes the opaque `color` into a target.
fn constant_of(color: egui::Color32, srgb_target: bool) -> wgpu::Color {
    wgpu_color(encoded(color, srgb_target))
}

/// The two blend constants of a translucent `color`, egui's premultiplied blend
/// `src + dst · (1 − src_alpha)` in two passes: first `dst · (1 − alpha)` (the alpha
/// channel kept), then `+ src` (alpha added, as egui's blend adds it).
fn translucent_constants(color: egui::Color32, srgb_target: bool) -> (wgpu::Color, wgpu::Color) {
    let c = encoded(color, srgb_target);
    let keep = 1.0 - c[3];
    (wgpu_color([keep, keep, keep, keep]), wgpu_color(c))
}

/// A paint callback that covers `rect` (clipped as any shape is) with `color`: in one
/// pass when it is opaque; a translucent colour blends over what is under it as egui's
/// own shapes do, in two passes.
pub fn fill(rect: egui::Rect, color: egui::Color32) -> egui::PaintCallback {
    egui_wgpu::Callback::new_paint_callback(rect, FillCallback { color })
}

struct FillCallback {
    color: egui::Color32,
}

impl egui_wgpu::CallbackTrait for FillCallback {
    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(res) = resources.get::<FillResources>() else {
            return;
        };
        if self.color.a() == 255 {
            pass.set_pipeline(&res.pipeline);
            pass.set_blend_constant(constant_of(self.color, res.srgb_target));
            pass.draw(0..3, 0..1);
        } else if self.color.a() > 0 {
            let (keep, add) = translucent_constants(self.color, res.srgb_target);
            pass.set_pipeline(&res.scale);
            pass.set_blend_constant(keep);
            pass.draw(0..3, 0..1);
            pass.set_pipeline(&res.add);
            pass.set_blend_constant(add);
            pass.draw(0..3, 0..1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_constant_is_the_colour_in_the_targets_encoding() {
        let c = egui::Color32::from_rgb(27, 27, 27);
        let gamma = constant_of(c, false);
        assert!((gamma.r - 27.0 / 255.0).abs() < 1e-6);
        assert_eq!(gamma.a, 1.0);
        let black = egui::Color32::from_black_alpha(150);
        let (keep, add) = translucent_constants(black, false);
        assert!((keep.r - (1.0 - 150.0 / 255.0)).abs() < 1e-6);
        assert_eq!((add.r, add.g, add.b), (0.0, 0.0, 0.0));
        assert!((add.a - 150.0 / 255.0).abs() < 1e-6);
        let linear = constant_of(c, true);
        // sRGB 27 is ((27/255 + 0.055) / 1.055)^2.4 = 0.01096 in linear light.
        assert!((linear.r - 0.01096).abs() < 1e-4, "{}", linear.r);
    }
}
