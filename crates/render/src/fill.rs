//! Opaque solid fills inside egui's pass, drawn by a pipeline of their own.
//!
//! egui draws every shape with one blended, textured shader. On a GPU that costs nothing,
//! but on a software rasteriser (lavapipe) it costs about 50 ns a pixel, so the panels'
//! plain backgrounds (most of a window's area) cost more than everything else in the
//! frame. A [`fill`] is a paint callback that covers its rectangle with one colour through
//! a constant-colour pipeline (the colour is the blend constant, so there are no buffers),
//! which lavapipe draws about as fast as it clears: a full 1500 × 920 window in about
//! 2 ms instead of about 70.
//!
//! [`install`](crate::install) puts the pipeline into egui's callback resources; a fill
//! painted before that draws nothing (the app falls back to egui's own rectangle where it
//! has no wgpu render state).

use egui_wgpu::wgpu;

/// The constant-colour pipeline, kept in egui's `callback_resources`.
pub(crate) struct FillResources {
    pipeline: wgpu::RenderPipeline,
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
        // result = 1 · constant + destination · 0: the blend constant, opaque.
        let constant = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::Constant,
            dst_factor: wgpu::BlendFactor::Zero,
            operation: wgpu::BlendOperation::Add,
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("iaca fill"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: target,
                    blend: Some(wgpu::BlendState {
                        color: constant,
                        alpha: constant,
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        Self {
            pipeline,
            srgb_target: target.is_srgb(),
        }
    }
}

/// The blend constant that writes `color` into a target (`srgb_target`: one that
/// encodes linear values to gamma on write).
fn constant_of(color: egui::Color32, srgb_target: bool) -> wgpu::Color {
    let [r, g, b, a] = if srgb_target {
        egui::Rgba::from(color).to_array()
    } else {
        color.to_normalized_gamma_f32()
    };
    wgpu::Color {
        r: f64::from(r),
        g: f64::from(g),
        b: f64::from(b),
        a: f64::from(a),
    }
}

/// A paint callback that covers `rect` (clipped as any shape is) with `color`, opaque
/// (a translucent colour replaces what is under it instead of blending with it).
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
        pass.set_pipeline(&res.pipeline);
        pass.set_blend_constant(constant_of(self.color, res.srgb_target));
        pass.draw(0..3, 0..1);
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
        let linear = constant_of(c, true);
        // sRGB 27 is ((27/255 + 0.055) / 1.055)^2.4 = 0.01096 in linear light.
        assert!((linear.r - 0.01096).abs() < 1e-4, "{}", linear.r);
    }
}
