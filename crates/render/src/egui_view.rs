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
//!
//! A pane draws its scene again only when something it shows changed: the world or the
//! overlays (their generations), the camera, the settings or the pane's size. Otherwise
//! `prepare()` renders nothing and `paint()` blits the target kept from the last frame
//! (a paused run under a still camera costs egui's pass only).
//!
//! The scene's [`Quality`] follows the adapter ([`Quality::for_device_type`]): a
//! software rasteriser draws without MSAA into a target of 70 % of the pane's pixels
//! per side (the blit upscales it), GPUs at full quality.

use std::sync::Arc;

use egui_wgpu::wgpu;
use iaca::World;

use super::camera::OrbitCamera;
use super::scene::{Quality, SceneRenderer};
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

/// The blit of a texture into egui's pass (`blit.wgsl`): the 3D view's offscreen
/// target, and the [`picture`](crate::picture)s' textures.
pub(crate) struct Blit {
    pub(crate) pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    /// Linear: the 3D view's target, scaled to its pane.
    sampler: wgpu::Sampler,
    /// [`BlitParams`] of the whole texture, for the 3D view.
    params: wgpu::Buffer,
    target_srgb: bool,
}

/// `blit.wgsl`'s uniform: `flags.x` = 1 when egui's target is an sRGB format (decode the
/// gamma-encoded texels), `uv` the texture-coordinate window drawn (min x, min y,
/// max x, max y).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct BlitParams {
    flags: [f32; 4],
    uv: [f32; 4],
}

/// A pipeline drawing the fullscreen triangle of `shader`'s `vs_main` and `fs_main`
/// into one single-sampled `target` colour attachment, no depth: the passes our paint
/// callbacks add to egui's (the blit, the fills).
pub(crate) fn fullscreen_pipeline(
    device: &wgpu::Device,
    label: &str,
    shader: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    target: wgpu::TextureFormat,
    blend: Option<wgpu::BlendState>,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some("vs_main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some("fs_main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: target,
                blend,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// What a pane's target shows besides the world and the overlays: the scene is drawn
/// again when this differs from the last frame's.
#[derive(Clone, Copy, Debug, PartialEq)]
struct ViewKey {
    size_px: [u32; 2],
    camera: OrbitCamera,
    settings: ViewSettings,
}

/// One pane's renderer and what it last uploaded and drew.
struct Pane {
    scene: SceneRenderer,
    /// The blit's bind group and the scene target generation it samples.
    bind_group: Option<(wgpu::BindGroup, u64)>,
    world_generation: Option<u64>,
    overlays_generation: Option<u64>,
    /// The view of the last render (`None`: not drawn since the last upload).
    drawn: Option<ViewKey>,
}

/// Everything the callback keeps in egui's `callback_resources`.
pub(crate) struct ViewResources {
    /// The panes by [`FrameInput::pane`]; pane 0 is made at [`install`].
    panes: std::collections::BTreeMap<u32, Pane>,
    blit: Blit,
    /// The quality every pane's scene is drawn at.
    quality: Quality,
}

impl Pane {
    fn new(scene: SceneRenderer) -> Self {
        Self {
            scene,
            bind_group: None,
            world_generation: None,
            overlays_generation: None,
            drawn: None,
        }
    }
}

/// Put the renderer (scene + blit, and the [`fill`](crate::fill) and
/// [`picture`](crate::picture) pipelines) into egui's
/// callback resources; call once at start-up, e.g. from
/// `eframe::CreationContext::wgpu_render_state`. The scene's quality is
/// [`Quality::for_device_type`] of the render state's adapter.
pub fn install(render_state: &egui_wgpu::RenderState, world: &World) {
    let quality = Quality::for_device_type(render_state.adapter.get_info().device_type);
    install_with_quality(render_state, world, quality);
}

/// [`install`] at a chosen `quality`.
pub fn install_with_quality(
    render_state: &egui_wgpu::RenderState,
    world: &World,
    quality: Quality,
) {
    let resources = ViewResources::new(
        &render_state.device,
        &render_state.queue,
        render_state.target_format,
        world,
        quality,
    );
    let (device, format) = (&render_state.device, render_state.target_format);
    let fill = super::fill::FillResources::new(device, format);
    let picture = super::picture::PictureResources::new(device, format);
    let mut renderer = render_state.renderer.write();
    renderer.callback_resources.insert(resources);
    renderer.callback_resources.insert(fill);
    renderer.callback_resources.insert(picture);
}

/// The quality [`install`] chose for the 3D view of `render_state` (`None` before it).
pub fn installed_quality(render_state: &egui_wgpu::RenderState) -> Option<Quality> {
    render_state
        .renderer
        .read()
        .callback_resources
        .get::<ViewResources>()
        .map(|r| r.quality)
}

impl ViewResources {
    /// Pane 0 over `world` and the blit into a `target_format` pass.
    pub(crate) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target_format: wgpu::TextureFormat,
        world: &World,
        quality: Quality,
    ) -> Self {
        let scene = SceneRenderer::with_quality(device, queue, world, quality);
        Self {
            panes: [(0, Pane::new(scene))].into_iter().collect(),
            blit: Blit::new(device, target_format),
            quality,
        }
    }

    /// The paint callback's `prepare` for one pane of `size_px` pixels: uploads what
    /// changed, draws the scene only when something it shows changed, and keeps the
    /// blit's bind group on the pane's target.
    pub(crate) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        input: &FrameInput,
        size_px: [u32; 2],
    ) {
        let quality = self.quality;
        let pane = self.panes.entry(input.pane).or_insert_with(|| {
            Pane::new(SceneRenderer::with_quality(
                device,
                queue,
                &input.world,
                quality,
            ))
        });
        if pane.world_generation != Some(input.world_generation) {
            pane.scene.set_world(device, queue, &input.world);
            pane.world_generation = Some(input.world_generation);
            pane.overlays_generation = None;
        }
        if pane.overlays_generation != Some(input.overlays_generation) {
            pane.scene.set_overlays(device, queue, &input.overlays);
            pane.overlays_generation = Some(input.overlays_generation);
            pane.drawn = None;
        }
        let view = ViewKey {
            size_px,
            camera: input.camera,
            settings: input.settings,
        };
        if pane.drawn != Some(view) {
            pane.scene.render(
                device,
                queue,
                encoder,
                quality.target_size_px(size_px),
                &input.camera,
                &input.settings,
            );
            pane.drawn = Some(view);
        }
        let generation = pane.scene.target_generation();
        if pane.bind_group.as_ref().map(|b| b.1) != Some(generation) {
            let bg = self.blit.bind_group_for(device, pane.scene.target_view());
            pane.bind_group = Some((bg, generation));
        }
    }

    /// How many times pane `pane`'s scene has been drawn (`None`: no such pane).
    #[cfg(test)]
    pub(crate) fn renders(&self, pane: u32) -> Option<u64> {
        self.panes.get(&pane).map(|p| p.scene.renders())
    }

    /// The size of pane `pane`'s offscreen target (`None`: not drawn yet).
    #[cfg(test)]
    pub(crate) fn target_size(&self, pane: u32) -> Option<[u32; 2]> {
        self.panes.get(&pane).and_then(|p| p.scene.target_size())
    }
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
        res.prepare(device, queue, egui_encoder, &self.input, self.size_px);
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
    pub(crate) fn new(device: &wgpu::Device, target: wgpu::TextureFormat) -> Self {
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
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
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
        let pipeline = fullscreen_pipeline(device, "iaca blit", &shader, &pl, target, None);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("iaca blit"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let target_srgb = target.is_srgb();
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("iaca blit params"),
            contents: bytemuck::bytes_of(&BlitParams::window(target_srgb, [0.0, 0.0, 1.0, 1.0])),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        Self {
            pipeline,
            layout,
            sampler,
            params,
            target_srgb,
        }
    }

    /// The uniform that draws the window `uv` of a texture into this blit's target.
    pub(crate) fn params(&self, uv: [f32; 4]) -> BlitParams {
        BlitParams::window(self.target_srgb, uv)
    }

    fn bind_group_for(&self, device: &wgpu::Device, view: &wgpu::TextureView) -> wgpu::BindGroup {
        self.bind_group(device, view, &self.sampler, &self.params)
    }

    /// A bind group drawing `view` through `sampler` with the [`BlitParams`] in `params`.
    pub(crate) fn bind_group(
        &self,
        device: &wgpu::Device,
        view: &wgpu::TextureView,
        sampler: &wgpu::Sampler,
        params: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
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
                    resource: wgpu::BindingResource::Sampler(sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: params.as_entire_binding(),
                },
            ],
        })
    }
}

impl BlitParams {
    fn window(target_srgb: bool, uv: [f32; 4]) -> Self {
        Self {
            flags: [f32::from(u8::from(target_srgb)), 0.0, 0.0, 0.0],
            uv,
        }
    }
}
