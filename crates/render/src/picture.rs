//! Opaque pictures inside egui's pass (an image the app made on the CPU, such as the top
//! view's node colours), drawn by a pipeline of their own for the reason [`fill`] gives:
//! egui's blended, textured shader costs a software rasteriser about twenty times what
//! a plain opaque texture copy does.
//!
//! A picture lives in a *slot* (one per place that shows one, e.g. each top view pane)
//! whose texture is uploaded again only when the picture's generation changes; every
//! frame only the part shown (its texture coordinates) is written.
//!
//! [`fill`]: crate::fill

use std::collections::HashMap;
use std::sync::Arc;

use egui_wgpu::wgpu;

/// The picture pipeline and its slots, kept in egui's `callback_resources`.
pub(crate) struct PictureResources {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    srgb_target: bool,
    slots: HashMap<u64, Slot>,
}

/// One slot's texture, the generation it holds and its texture-coordinate uniform.
struct Slot {
    size: [usize; 2],
    generation: u64,
    texture: wgpu::Texture,
    params: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

/// `uv`: the shown part's texture coordinates (min x, min y, max x, max y); `flags.x`
/// = 1 when egui's target is an sRGB format (decode the picture's gamma bytes).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    uv: [f32; 4],
    flags: [f32; 4],
}

const SHADER: &str = r"
struct Params {
    uv: vec4<f32>,
    flags: vec4<f32>,
};

@group(0) @binding(0) var picture: texture_2d<f32>;
@group(0) @binding(1) var picture_sampler: sampler;
@group(0) @binding(2) var<uniform> params: Params;

struct Out {
    @builtin(position) pos: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> Out {
    let xy = vec2<f32>(f32(i32(i & 1u) * 4 - 1), f32(i32(i >> 1u) * 4 - 1));
    let t = vec2<f32>(xy.x * 0.5 + 0.5, 0.5 - xy.y * 0.5);
    var o: Out;
    o.pos = vec4<f32>(xy, 0.0, 1.0);
    o.uv = mix(params.uv.xy, params.uv.zw, t);
    return o;
}

@fragment
fn fs_main(in: Out) -> @location(0) vec4<f32> {
    let c = textureSample(picture, picture_sampler, in.uv).rgb;
    if (params.flags.x > 0.5) {
        let lo = c / 12.92;
        let hi = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
        return vec4<f32>(select(hi, lo, c <= vec3<f32>(0.04045)), 1.0);
    }
    return vec4<f32>(c, 1.0);
}
";

impl PictureResources {
    pub(crate) fn new(device: &wgpu::Device, target: wgpu::TextureFormat) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("iaca picture"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("iaca picture"),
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
            label: Some("iaca picture"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("iaca picture"),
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
        // Nearest: one picture texel is one planning-grid node, drawn as a square.
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("iaca picture"),
            ..Default::default()
        });
        Self {
            pipeline,
            layout,
            sampler,
            srgb_target: target.is_srgb(),
            slots: HashMap::new(),
        }
    }

    /// Upload `image` into `slot` when it holds another generation, and write the part
    /// shown.
    fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        slot: u64,
        generation: u64,
        image: &egui::ColorImage,
        uv: [f32; 4],
    ) {
        let size = image.size;
        if size[0] == 0 || size[1] == 0 {
            self.slots.remove(&slot);
            return;
        }
        let fresh = self
            .slots
            .get(&slot)
            .is_none_or(|s| s.size != size || s.generation != generation);
        if self.slots.get(&slot).is_none_or(|s| s.size != size) {
            let texture = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("iaca picture"),
                size: wgpu::Extent3d {
                    width: size[0] as u32,
                    height: size[1] as u32,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba8Unorm,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            let params = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("iaca picture params"),
                size: std::mem::size_of::<Params>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("iaca picture"),
                layout: &self.layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&self.sampler),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: params.as_entire_binding(),
                    },
                ],
            });
            self.slots.insert(
                slot,
                Slot {
                    size,
                    generation,
                    texture,
                    params,
                    bind_group,
                },
            );
        }
        let Some(s) = self.slots.get_mut(&slot) else {
            return;
        };
        if fresh {
            let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
            queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &s.texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                &bytes,
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(4 * size[0] as u32),
                    rows_per_image: Some(size[1] as u32),
                },
                wgpu::Extent3d {
                    width: size[0] as u32,
                    height: size[1] as u32,
                    depth_or_array_layers: 1,
                },
            );
            s.generation = generation;
        }
        let params = Params {
            uv,
            flags: [f32::from(u8::from(self.srgb_target)), 0.0, 0.0, 0.0],
        };
        queue.write_buffer(&s.params, 0, bytemuck::bytes_of(&params));
    }
}

/// A paint callback that draws `image` (opaque; its alpha is ignored) over `rect`, of
/// which only the part inside `clip` is shown. `slot` names where it is kept on the
/// GPU (one slot per place that shows a picture); `generation` changes whenever the
/// image does, and only then is it uploaded again. `None` when nothing of it is inside
/// `clip`.
pub fn picture(
    rect: egui::Rect,
    clip: egui::Rect,
    slot: u64,
    generation: u64,
    image: Arc<egui::ColorImage>,
) -> Option<egui::PaintCallback> {
    let shown = rect.intersect(clip);
    if !(shown.is_positive() && rect.is_positive()) {
        return None;
    }
    let uv = [
        (shown.min.x - rect.min.x) / rect.width(),
        (shown.min.y - rect.min.y) / rect.height(),
        (shown.max.x - rect.min.x) / rect.width(),
        (shown.max.y - rect.min.y) / rect.height(),
    ];
    Some(egui_wgpu::Callback::new_paint_callback(
        shown,
        PictureCallback {
            slot,
            generation,
            image,
            uv,
        },
    ))
}

struct PictureCallback {
    slot: u64,
    generation: u64,
    image: Arc<egui::ColorImage>,
    uv: [f32; 4],
}

impl egui_wgpu::CallbackTrait for PictureCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(res) = resources.get_mut::<PictureResources>() {
            res.prepare(
                device,
                queue,
                self.slot,
                self.generation,
                &self.image,
                self.uv,
            );
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(res) = resources.get::<PictureResources>() else {
            return;
        };
        let Some(slot) = res.slots.get(&self.slot) else {
            return;
        };
        pass.set_pipeline(&res.pipeline);
        pass.set_bind_group(0, &slot.bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
