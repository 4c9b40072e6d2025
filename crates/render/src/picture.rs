//! Opaque pictures inside egui's pass (an image the app made on the CPU, such as the top
//! view's node colours), drawn by the 3D view's blit pipeline (a window of the texture,
//! nearest-sampled) for the reason [`fill`] gives: egui's blended, textured shader costs
//! a software rasteriser about twenty times what a plain opaque texture copy does.
//!
//! A picture lives in a *slot* (one per place that shows one, e.g. each top view pane)
//! whose texture is uploaded again only when the picture's generation changes; every
//! frame only the part shown (its texture coordinates) is written.
//!
//! [`fill`]: crate::fill

use std::collections::HashMap;
use std::sync::Arc;

use egui_wgpu::wgpu;

use crate::egui_view::{Blit, BlitParams};

/// The pictures' blit and their slots, kept in egui's `callback_resources`.
pub(crate) struct PictureResources {
    /// The 3D view's blit pipeline (`blit.wgsl`), with a texture-coordinate window.
    blit: Blit,
    /// Nearest: one picture texel is one planning-grid node, drawn as a square.
    sampler: wgpu::Sampler,
    slots: HashMap<u64, Slot>,
}

/// One slot's texture, the generation it holds and its [`BlitParams`] uniform.
struct Slot {
    size: [usize; 2],
    generation: u64,
    texture: wgpu::Texture,
    params: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl PictureResources {
    pub(crate) fn new(device: &wgpu::Device, target: wgpu::TextureFormat) -> Self {
        Self {
            blit: Blit::new(device, target),
            sampler: device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("iaca picture"),
                ..Default::default()
            }),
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
                size: std::mem::size_of::<BlitParams>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            let bind_group = self.blit.bind_group(device, &view, &self.sampler, &params);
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
        let params = self.blit.params(uv);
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
        pass.set_pipeline(&res.blit.pipeline);
        pass.set_bind_group(0, &slot.bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
