//! The 3D view inside egui (pattern A): `prepare()` renders the scene offscreen with
//! egui's encoder, `paint()` blits the result into egui's pass with a fullscreen triangle.
//!
//! Works in eframe (any `depth_buffer`) and in egui_kittest, whose pass has no depth.
//! The blit pipeline assumes egui's pass is single-sampled (eframe's default `multisampling`).
//!
//! Several views can be on screen at once (two panes side by side): each is a *pane*,
//! named by [`FrameInput::pane`], with its own scene renderer (overlays, camera, target)
//! and blit bind group; the blit pipeline is shared. A pane's renderer is made the first
//! time the pane is painted and kept (its world and overlays re-uploaded only when their
//! generation changes), so two panes over one world never fight over one target.

use std::sync::Arc;

use egui_wgpu::wgpu;
use iaca::World;

use super::camera::OrbitCamera;
use super::scene::SceneRenderer;
use super::{Overlays, ViewSettings};

/// What one frame of the view needs. Generations say when world/overlays changed:
/// they are re-uploaded only when their generation differs from the pane's last frame.
#[derive(Clone, Debug)]
pub struct FrameInput {
    /// Which pane this is (0 for the main view, 1 for the second of two side by side).
    pub pane: u32,
    /// The world shown.
    pub world: Arc<World>,
    /// Bump after every change of `world`.
    pub world_generation: u64,
    /// Heatmap, tours and paths.
    pub overlays: Arc<Overlays>,
    /// Bump after every change of `overlays`.
    pub overlays_generation: u64,
    /// The camera.
    pub camera: OrbitCamera,
    /// Display settings.
    pub settings: ViewSettings,
}

/// The blit from the offscreen target into egui's pass.
struct Blit {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    params: wgpu::Buffer,
}

/// One pane's renderer and what it last uploaded.
struct Pane {
    scene: SceneRenderer,
    /// The blit's bind group and the scene target generation it samples.
    bind_group: Option<(wgpu::BindGroup, u64)>,
    world_generation: Option<u64>,
    overlays_generation: Option<u64>,
}

/// Everything the callback keeps in egui's `callback_resources`.
struct ViewResources {
    /// The panes by [`FrameInput::pane`]; pane 0 is made at [`install`].
    panes: std::collections::BTreeMap<u32, Pane>,
    blit: Blit,
}

impl Pane {
    fn new(scene: SceneRenderer) -> Self {
        Self {
            scene,
            bind_group: None,
            world_generation: None,
            overlays_generation: None,
        }
    }
}

/// Put the renderer (scene + blit) into egui's callback resources; call once at start-up,
/// e.g. from `eframe::CreationContext::wgpu_render_state`.
pub fn install(render_state: &egui_wgpu::RenderState, world: &World) {
    let device = &render_state.device;
    let scene = SceneRenderer::new(device, &render_state.queue, world);
    let blit = Blit::new(device, render_state.target_format);
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(ViewResources {
            panes: [(0, Pane::new(scene))].into_iter().collect(),
            blit,
        });
}

/// Paint the 3D view into `rect` of `ui` (allocate the rect and handle input yourself).
pub fn paint_view(ui: &egui::Ui, rect: egui::Rect, input: FrameInput) {
    let ppp = ui.pixels_per_point();
    let size_px = [
        ((rect.width() * ppp).round() as u32).max(1),
        ((rect.height() * ppp).round() as u32).max(1),
    ];
    ui.painter().add(egui_wgpu::Callback::new_paint_callback(
        rect,
        ViewCallback { input, size_px },
    ));
}

struct ViewCallback {
    input: FrameInput,
    size_px: [u32; 2],
}

impl egui_wgpu::CallbackTrait for ViewCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        egui_encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(res) = resources.get_mut::<ViewResources>() else {
            log::warn!("iaca 3D view: render::install was not called");
            return Vec::new();
        };
        let input = &self.input;
        let pane = res
            .panes
            .entry(input.pane)
            .or_insert_with(|| Pane::new(SceneRenderer::new(device, queue, &input.world)));
        if pane.world_generation != Some(input.world_generation) {
            pane.scene.set_world(device, queue, &input.world);
            pane.world_generation = Some(input.world_generation);
            pane.overlays_generation = None;
        }
        if pane.overlays_generation != Some(input.overlays_generation) {
            pane.scene.set_overlays(device, queue, &input.overlays);
            pane.overlays_generation = Some(input.overlays_generation);
        }
        pane.scene.render(
            device,
            queue,
            egui_encoder,
            self.size_px,
            &input.camera,
            &input.settings,
        );
        let generation = pane.scene.target_generation();
        if pane.bind_group.as_ref().map(|b| b.1) != Some(generation) {
            let bg = res.blit.bind_group_for(device, pane.scene.target_view());
            pane.bind_group = Some((bg, generation));
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(res) = resources.get::<ViewResources>() else {
            return;
        };
        let Some((bg, _)) = res
            .panes
            .get(&self.input.pane)
            .and_then(|p| p.bind_group.as_ref())
        else {
            return;
        };
        pass.set_pipeline(&res.blit.pipeline);
        pass.set_bind_group(0, bg, &[]);
        pass.draw(0..3, 0..1);
    }
}

impl Blit {
    fn new(device: &wgpu::Device, target: wgpu::TextureFormat) -> Self {
        use wgpu::util::DeviceExt as _;
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("iaca blit.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                concat!(include_str!("common.wgsl"), include_str!("blit.wgsl")).into(),
            ),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("iaca blit"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
            ],
        });
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("iaca blit"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("iaca blit"),
            layout: Some(&pl),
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
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("iaca blit"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let flags: [f32; 4] = [if target.is_srgb() { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0];
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("iaca blit params"),
            contents: bytemuck::cast_slice(&flags),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        Self {
            pipeline,
            layout,
            sampler,
            params,
        }
    }

    fn bind_group_for(&self, device: &wgpu::Device, view: &wgpu::TextureView) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("iaca blit"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: self.params.as_entire_binding(),
                },
            ],
        })
    }
}
