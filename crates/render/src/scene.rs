//! [`SceneRenderer`]: the wgpu pipelines and GPU buffers of the 3D view, drawing
//! into its own offscreen target (at [`Quality::FULL`] 4× MSAA, resolved into an
//! `Rgba8Unorm` texture; see [`Quality`] for software adapters).

use bytemuck::{Pod, Zeroable};
use egui_wgpu::wgpu;
use egui_wgpu::wgpu::util::DeviceExt as _;
use iaca::World;

use super::camera::OrbitCamera;
use super::mesh::{self, CylVertex, FlatVertex, Geometry, LineStyle, LineVertex, TerrainVertex};
use super::{GOAL_COLOR, Overlays, START_COLOR, ViewSettings, palette};

/// Colour format of the resolved offscreen target (gamma-encoded bytes, as egui's textures).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Depth format of the offscreen target.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// How the scene is drawn on an adapter: the MSAA samples of its offscreen pass and
/// the resolution of its target relative to the view's pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quality {
    /// MSAA samples of the offscreen pass (1 = none: the pass draws straight into the
    /// colour texture the blit samples).
    pub samples: u32,
    /// Pixels of the offscreen target per pixel of the view, per side (1 = full
    /// resolution; less is upscaled by the blit's linear filter).
    pub scale: f32,
    /// egui's anti-aliased shape edges (feathering) around the view: each line and
    /// filled shape gets a one-pixel fringe of extra triangles, about two thirds of
    /// egui's triangles, which a software rasteriser sets up one by one. Text is drawn
    /// the same either way. Applied by the app (`egui::TessellationOptions::feathering`).
    pub feathering: bool,
    /// Terrain mesh segments per planning-grid cell along each axis (every triangle
    /// is set up on a software rasteriser, whether it covers one pixel or a hundred).
    pub terrain_refine: u32,
}

impl Quality {
    /// 4× MSAA at full resolution: GPUs, and every exported picture and animation.
    pub const FULL: Self = Self {
        samples: 4,
        scale: 1.0,
        feathering: true,
        terrain_refine: mesh::TERRAIN_REFINE,
    };
    /// For a software rasteriser (lavapipe, llvmpipe, WARP), where every sample and
    /// every triangle is CPU time: no MSAA and 70 % of the view's resolution per side
    /// (half its pixels; the 3D scene is softer and its edges show steps), one terrain
    /// segment per grid cell instead of four (at least 64 a side; the shading is the
    /// same, the peaks' tips a little blunter), and no feathering of egui's shapes
    /// (their edges show steps).
    pub const SOFTWARE: Self = Self {
        samples: 1,
        scale: 0.7,
        feathering: false,
        terrain_refine: 1,
    };

    /// The quality named `name`: `full` ([`Quality::FULL`]) or `software`
    /// ([`Quality::SOFTWARE`]), whatever the adapter.
    pub fn named(name: &str) -> Option<Self> {
        match name {
            "full" => Some(Self::FULL),
            "software" => Some(Self::SOFTWARE),
            _ => None,
        }
    }

    /// The quality the app's 3D view uses on an adapter of type `device_type`:
    /// [`Quality::SOFTWARE`] on a CPU adapter, [`Quality::FULL`] on every GPU
    /// (discrete, integrated, virtual or unknown).
    pub fn for_device_type(device_type: wgpu::DeviceType) -> Self {
        match device_type {
            wgpu::DeviceType::Cpu => Self::SOFTWARE,
            wgpu::DeviceType::DiscreteGpu
            | wgpu::DeviceType::IntegratedGpu
            | wgpu::DeviceType::VirtualGpu
            | wgpu::DeviceType::Other => Self::FULL,
        }
    }

    /// The offscreen target's size for a view of `size_px` pixels (at least 1 × 1).
    pub fn target_size_px(&self, size_px: [u32; 2]) -> [u32; 2] {
        let scale = if self.scale.is_finite() {
            self.scale.clamp(0.05, 1.0)
        } else {
            1.0
        };
        size_px.map(|n| ((n as f32 * scale).round() as u32).max(1))
    }
}

impl std::fmt::Display for Quality {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.samples > 1 {
            write!(f, "{}× MSAA", self.samples)?;
        } else {
            f.write_str("no MSAA")?;
        }
        if self.scale < 1.0 {
            write!(f, ", {:.0} % resolution", self.scale * 100.0)?;
        }
        if !self.feathering {
            f.write_str(", no feathering")?;
        }
        Ok(())
    }
}

/// Reference viewport height for line widths: widths scale with `height / LINE_REF_HEIGHT_PX`.
const LINE_REF_HEIGHT_PX: f32 = 800.0;

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light_dir: [f32; 4],
    scene: [f32; 4],
    grid: [f32; 4],
    flags: [f32; 4],
    viewport: [f32; 4],
}

/// Smallest capacity, bytes, of a [`GrowBuffer`] (so the first few frames of a run do not
/// each outgrow the last).
const MIN_GROW_BYTES: u64 = 16 * 1024;
/// How far above its points the side-by-side run's best path is drawn, km (below the
/// colony's own best path at 0.12 km, so shared legs show the colony's colour).
pub const RIVAL_LIFT_KM: f32 = 0.1;
/// How far the flyable track is lifted towards the camera: over the best path.
pub const TRACK_LIFT_KM: f32 = 0.14;

/// Lift of the aircraft glyph above its position, km: over the track and the paths.
const AIRCRAFT_LIFT_KM: f32 = 1.0;

/// A GPU buffer kept across frames and rewritten in place with `queue.write_buffer`; it is
/// recreated, with the next power-of-two capacity, only when the data outgrows it.
struct GrowBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: Option<wgpu::Buffer>,
}

impl GrowBuffer {
    fn new(label: &'static str, usage: wgpu::BufferUsages) -> Self {
        Self {
            label,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            buffer: None,
        }
    }

    /// Capacity, bytes (0 before the first non-empty write).
    fn capacity(&self) -> u64 {
        self.buffer.as_ref().map_or(0, wgpu::Buffer::size)
    }

    /// Write `bytes` at offset 0 (a multiple of 4 long); returns whether the buffer was
    /// (re)created. Empty data leaves the buffer as it is.
    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) -> bool {
        let needed = bytes.len() as u64;
        if needed == 0 {
            return false;
        }
        let created = needed > self.capacity();
        if created {
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size: needed.next_power_of_two().max(MIN_GROW_BYTES),
                usage: self.usage,
                mapped_at_creation: false,
            }));
        }
        if let Some(b) = &self.buffer {
            queue.write_buffer(b, 0, bytes);
        }
        created
    }
}

/// Growable vertex + index buffers whose contents change every frame (the overlays);
/// draws only the indices of the last write.
struct DynMesh {
    vertices: GrowBuffer,
    indices: GrowBuffer,
    count: u32,
}

impl DynMesh {
    fn new(label: &'static str) -> Self {
        Self {
            vertices: GrowBuffer::new(label, wgpu::BufferUsages::VERTEX),
            indices: GrowBuffer::new(label, wgpu::BufferUsages::INDEX),
            count: 0,
        }
    }

    /// Upload `g`; returns how many buffers were (re)created (0..=2).
    fn set<V: Pod>(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, g: &Geometry<V>) -> u64 {
        self.count = g.indices.len() as u32;
        if self.count == 0 {
            return 0;
        }
        let v = self
            .vertices
            .write(device, queue, bytemuck::cast_slice(&g.vertices));
        let i = self
            .indices
            .write(device, queue, bytemuck::cast_slice(&g.indices));
        u64::from(v) + u64::from(i)
    }

    fn clear(&mut self) {
        self.count = 0;
    }

    fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.count == 0 {
            return;
        }
        let (Some(v), Some(i)) = (&self.vertices.buffer, &self.indices.buffer) else {
            return;
        };
        pass.set_vertex_buffer(0, v.slice(..));
        pass.set_index_buffer(i.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.count, 0, 0..1);
    }
}

/// A vertex + index buffer pair, made once (the world's static meshes).
struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

impl GpuMesh {
    fn new<V: Pod>(
        device: &wgpu::Device,
        label: &str,
        g: &Geometry<V>,
        created: &mut u64,
    ) -> Option<Self> {
        if g.indices.is_empty() {
            return None;
        }
        *created += 2;
        Some(Self {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&g.vertices),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&g.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            count: g.indices.len() as u32,
        })
    }

    fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.count, 0, 0..1);
    }
}

/// The offscreen colour and depth target.
struct Target {
    size: [u32; 2],
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    /// The multisampled colour, resolved into `color`; `None` without MSAA (the pass
    /// draws into `color` itself).
    msaa_view: Option<wgpu::TextureView>,
    depth_view: wgpu::TextureView,
}

impl Target {
    fn new(device: &wgpu::Device, size: [u32; 2], samples: u32) -> Self {
        let extent = wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        };
        let tex = |label, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: extent,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = tex(
            "iaca view colour",
            COLOR_FORMAT,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
        );
        let msaa = (samples > 1).then(|| {
            tex(
                "iaca view msaa",
                COLOR_FORMAT,
                samples,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            )
        });
        let depth = tex(
            "iaca view depth",
            DEPTH_FORMAT,
            samples,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        Self {
            size,
            color_view: color.create_view(&wgpu::TextureViewDescriptor::default()),
            msaa_view: msaa.map(|m| m.create_view(&wgpu::TextureViewDescriptor::default())),
            depth_view: depth.create_view(&wgpu::TextureViewDescriptor::default()),
            color,
        }
    }
}

struct Pipelines {
    background: wgpu::RenderPipeline,
    terrain: wgpu::RenderPipeline,
    flat: wgpu::RenderPipeline,
    line_opaque: wgpu::RenderPipeline,
    line_blend: wgpu::RenderPipeline,
    cyl_back: wgpu::RenderPipeline,
    cyl_front: wgpu::RenderPipeline,
}

/// Per-world data kept on the CPU.
struct WorldInfo {
    nx: u32,
    ny: u32,
    pitch_km: [f32; 2],
    ceiling_km: f32,
    clearance_km: f32,
    base_km: f32,
    /// Per node: 255 when blocked.
    blocked: Vec<u8>,
}

/// Draws the 3D view of a [`World`] and its [`Overlays`] into an offscreen texture.
pub struct SceneRenderer {
    layout: wgpu::BindGroupLayout,
    globals: wgpu::Buffer,
    sampler: wgpu::Sampler,
    node_tex: wgpu::Texture,
    bind_group: wgpu::BindGroup,
    pipelines: Pipelines,
    info: WorldInfo,
    terrain: Option<GpuMesh>,
    cylinders: Option<GpuMesh>,
    /// The scenario the cylinders are of (they are rebuilt where a flight moves them).
    scenario: iaca::Scenario,
    /// Where the cylinders were last built (`None`: at the scenario's centres).
    cylinder_centers_km: Option<Vec<[f32; 2]>>,
    markers: Option<GpuMesh>,
    frame: Option<GpuMesh>,
    /// Translucent overlay lines (tours, dead tours), rewritten in place every update.
    lines_under: DynMesh,
    /// Opaque overlay lines and points (best, optimum, ants), rewritten in place.
    lines_over: DynMesh,
    heat_on: bool,
    /// The pheromone last written into `node_tex` (`None`: none, or the texture is fresh),
    /// so frames that only move the ants skip the texel rebuild and upload.
    uploaded_pheromone: Option<Vec<f32>>,
    node_uploads: u64,
    target: Option<Target>,
    target_generation: u64,
    buffers_created: u64,
    quality: Quality,
    /// How many times the scene has been drawn ([`SceneRenderer::render`] calls).
    renders: u64,
}

impl SceneRenderer {
    /// Pipelines, buffers and the terrain of `world`, at [`Quality::FULL`] (pictures
    /// and animations are exported at full quality on every adapter).
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, world: &World) -> Self {
        Self::with_quality(device, queue, world, Quality::FULL)
    }

    /// [`SceneRenderer::new`] at the given quality (the app's view picks it with
    /// [`Quality::for_device_type`]).
    pub fn with_quality(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        world: &World,
        quality: Quality,
    ) -> Self {
        let quality = Quality {
            samples: quality.samples.max(1),
            ..quality
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("iaca scene"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("iaca globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("iaca node sampler"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let pipelines = Pipelines::new(device, &layout, quality.samples);
        let node_tex = node_texture(device, 1, 1);
        let bind_group = bind_group(device, &layout, &globals, &node_tex, &sampler);
        let mut me = Self {
            layout,
            globals,
            sampler,
            node_tex,
            bind_group,
            pipelines,
            info: WorldInfo {
                nx: 1,
                ny: 1,
                pitch_km: [1.0, 1.0],
                ceiling_km: 1.0,
                clearance_km: 0.0,
                base_km: 0.0,
                blocked: vec![0],
            },
            terrain: None,
            cylinders: None,
            scenario: world.scenario().clone(),
            cylinder_centers_km: None,
            markers: None,
            frame: None,
            lines_under: DynMesh::new("iaca lines (translucent)"),
            lines_over: DynMesh::new("iaca lines (opaque)"),
            heat_on: false,
            uploaded_pheromone: None,
            node_uploads: 0,
            target: None,
            target_generation: 0,
            buffers_created: 0,
            quality,
            renders: 0,
        };
        me.set_world(device, queue, world);
        me
    }

    /// Rebuild everything that depends on the world (after an edit); clears the overlays.
    pub fn set_world(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, world: &World) {
        let s = world.scenario();
        let pitch = world.pitch_km();
        let (nx, ny) = (world.nx(), world.ny());
        self.info = WorldInfo {
            nx,
            ny,
            pitch_km: [pitch[0] as f32, pitch[1] as f32],
            ceiling_km: s.space.ceiling_km as f32,
            clearance_km: s.aircraft.clearance_km as f32,
            base_km: s.space.base_altitude_km as f32,
            blocked: (0..world.node_count() as iaca::NodeId)
                .map(|n| if world.is_blocked(n) { 255 } else { 0 })
                .collect(),
        };
        self.node_tex = node_texture(device, nx, ny);
        self.bind_group = bind_group(
            device,
            &self.layout,
            &self.globals,
            &self.node_tex,
            &self.sampler,
        );
        self.upload_nodes(queue, None);
        self.uploaded_pheromone = None;
        let n = &mut self.buffers_created;
        self.terrain = GpuMesh::new(
            device,
            "iaca terrain",
            &mesh::terrain(world, self.quality.terrain_refine),
            n,
        );
        self.cylinders = GpuMesh::new(device, "iaca cylinders", &mesh::cylinders(world), n);
        self.scenario = s.clone();
        self.cylinder_centers_km = None;
        self.markers = GpuMesh::new(
            device,
            "iaca markers",
            &mesh::markers(world, START_COLOR, GOAL_COLOR),
            n,
        );
        self.frame = GpuMesh::new(
            device,
            "iaca frame",
            &mesh::frame(
                world,
                LineStyle {
                    width_px: 1.4,
                    color: [0.72, 0.78, 0.9, 0.45],
                    dash_km: 0.0,
                    lift_km: 0.0,
                },
            ),
            n,
        );
        self.lines_under.clear();
        self.lines_over.clear();
        self.heat_on = false;
    }

    /// Upload the per-iteration overlays: heatmap, tours, the ghost, the rival's and the
    /// colony's best paths, the optimum, ants.
    pub fn set_overlays(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        overlays: &Overlays,
    ) {
        self.heat_on = overlays.pheromone.is_some();
        // Drifting cells: the cylinders are rebuilt where the flight has them (a few
        // hundred vertices each), and back at their own centres after it.
        if overlays.wind_shear_centers_km != self.cylinder_centers_km {
            self.cylinders = GpuMesh::new(
                device,
                "iaca cylinders",
                &mesh::cylinders_at(&self.scenario, overlays.wind_shear_centers_km.as_deref()),
                &mut self.buffers_created,
            );
            self.cylinder_centers_km
                .clone_from(&overlays.wind_shear_centers_km);
        }
        // The texture is written in place (it is recreated only by `set_world`), and only
        // when the pheromone changed: animated frames of one iteration share it.
        if let Some(p) = overlays.pheromone.as_deref()
            && self.uploaded_pheromone.as_deref() != Some(p)
        {
            self.upload_nodes(queue, Some(p));
            self.uploaded_pheromone = Some(p.to_vec());
        }

        // Translucent lines: drawn without depth writes before the opaque ones.
        let mut under = Geometry::default();
        let tour_style = |color| LineStyle {
            width_px: 1.6,
            color: palette::rgba(color, 0.38),
            dash_km: 0.0,
            lift_km: 0.05,
        };
        for t in &overlays.tours {
            mesh::push_polyline(&mut under, t, tour_style(palette::TOUR));
        }
        for t in &overlays.dead_tours {
            mesh::push_polyline(&mut under, t, tour_style(palette::DEAD_ANT));
        }
        for a in &overlays.abandoned {
            mesh::push_polyline(
                &mut under,
                a,
                LineStyle {
                    width_px: 3.0,
                    color: palette::rgba(palette::GHOST, 0.4),
                    dash_km: 0.0,
                    lift_km: 0.08,
                },
            );
        }
        if let Some(ghost) = &overlays.ghost {
            mesh::push_polyline(
                &mut under,
                ghost,
                LineStyle {
                    width_px: 4.0,
                    color: palette::rgba(palette::GHOST, 0.45),
                    dash_km: 0.0,
                    lift_km: 0.08,
                },
            );
        }
        for path in [&overlays.rival_best, &overlays.best].into_iter().flatten() {
            mesh::push_polyline(
                &mut under,
                path,
                LineStyle {
                    width_px: 10.0,
                    color: palette::rgba(palette::HALO, 0.75),
                    dash_km: 0.0,
                    lift_km: 0.12,
                },
            );
        }
        let mut over = Geometry::default();
        // The rival first, so where both paths share legs the colony's own is on top.
        if let Some(rival) = &overlays.rival_best {
            mesh::push_polyline(
                &mut over,
                rival,
                LineStyle {
                    width_px: 6.0,
                    color: palette::rgba(
                        overlays
                            .rival_rgb
                            .map_or(palette::RIVAL, |[r, g, b]| egui::Color32::from_rgb(r, g, b)),
                        1.0,
                    ),
                    dash_km: 0.0,
                    lift_km: RIVAL_LIFT_KM,
                },
            );
        }
        if let Some(best) = &overlays.best {
            mesh::push_polyline(
                &mut over,
                best,
                LineStyle {
                    width_px: 6.0,
                    color: palette::rgba(
                        overlays
                            .best_rgb
                            .map_or(palette::BEST, |[r, g, b]| egui::Color32::from_rgb(r, g, b)),
                        1.0,
                    ),
                    dash_km: 0.0,
                    lift_km: 0.12,
                },
            );
        }
        // The flyable track: thin, over the best path (which stays visible around it).
        if let Some(track) = &overlays.track {
            mesh::push_polyline(
                &mut over,
                track,
                LineStyle {
                    width_px: 2.5,
                    color: palette::rgba(
                        if overlays.track_warning {
                            palette::TRACK_WARNING
                        } else {
                            palette::TRACK
                        },
                        1.0,
                    ),
                    dash_km: 0.0,
                    lift_km: TRACK_LIFT_KM,
                },
            );
        }
        for i in &overlays.intrusions {
            mesh::push_polyline(
                &mut over,
                i,
                LineStyle {
                    width_px: 7.0,
                    color: palette::rgba(palette::INTRUSION, 1.0),
                    dash_km: 0.0,
                    lift_km: TRACK_LIFT_KM + 0.01,
                },
            );
        }
        if let Some(opt) = &overlays.optimal {
            mesh::push_polyline(
                &mut over,
                opt,
                LineStyle {
                    width_px: 3.5,
                    color: palette::rgba(palette::OPTIMUM, 1.0),
                    dash_km: 2.4,
                    lift_km: 0.2,
                },
            );
        }
        // Ants: a square in the ant's colour on a dark outline, large enough to read in a
        // 500-pixel-high recording over the bright tours and heatmap.
        for (ants, color) in [
            (&overlays.ants, palette::ANT),
            (&overlays.dead_ants, palette::DEAD_ANT),
        ] {
            for a in ants {
                for (width_px, color, lift_km) in [(19.0, palette::HALO, 0.15), (11.0, color, 0.16)]
                {
                    mesh::push_point(
                        &mut over,
                        *a,
                        LineStyle {
                            width_px,
                            color: palette::rgba(color, 1.0),
                            dash_km: 0.0,
                            lift_km,
                        },
                    );
                }
            }
        }
        if let Some(aircraft) = &overlays.aircraft {
            self.push_aircraft(&mut over, aircraft);
        }
        self.buffers_created += self.lines_under.set(device, queue, &under);
        self.buffers_created += self.lines_over.set(device, queue, &over);
    }

    /// The aircraft glyph: a square at the aircraft and an arrowhead filled with a fan of
    /// lines from its nose over its back edge, on a dark outline, above every other
    /// overlay.
    fn push_aircraft(&self, over: &mut Geometry<LineVertex>, aircraft: &super::AircraftMarker) {
        let i = &self.info;
        let side_km = (i.pitch_km[0] * i.nx.saturating_sub(1) as f32)
            .max(i.pitch_km[1] * i.ny.saturating_sub(1) as f32);
        let [nose, right, notch, left] =
            super::aircraft_outline_km(aircraft, super::aircraft_length_km(side_km));
        let style = |width_px, color, lift_km| LineStyle {
            width_px,
            color: palette::rgba(color, 1.0),
            dash_km: 0.0,
            lift_km,
        };
        // A square under the arrow, a fixed size on screen: the aircraft reads from any
        // distance and from low views that foreshorten the arrow.
        for (width_px, color, lift_km) in [
            (30.0, palette::HALO, AIRCRAFT_LIFT_KM),
            (20.0, palette::AIRCRAFT, AIRCRAFT_LIFT_KM + 0.01),
        ] {
            mesh::push_point(over, aircraft.position_km, style(width_px, color, lift_km));
        }
        mesh::push_polyline(
            over,
            &[nose, right, notch, left, nose],
            style(10.0, palette::HALO, AIRCRAFT_LIFT_KM),
        );
        let lerp = |a: [f32; 3], b: [f32; 3], t: f32| {
            [
                a[0] + (b[0] - a[0]) * t,
                a[1] + (b[1] - a[1]) * t,
                a[2] + (b[2] - a[2]) * t,
            ]
        };
        // The fan: from the nose to points along right → notch → left.
        const FAN: usize = 16;
        for k in 0..=FAN {
            let t = k as f32 / FAN as f32;
            let back = if t <= 0.5 {
                lerp(right, notch, 2.0 * t)
            } else {
                lerp(notch, left, 2.0 * t - 1.0)
            };
            mesh::push_polyline(
                over,
                &[nose, back],
                style(3.0, palette::AIRCRAFT, AIRCRAFT_LIFT_KM + 0.01),
            );
        }
        mesh::push_polyline(
            over,
            &[nose, right, notch, left, nose],
            style(2.5, palette::AIRCRAFT, AIRCRAFT_LIFT_KM + 0.01),
        );
    }

    fn upload_nodes(&mut self, queue: &wgpu::Queue, pheromone: Option<&[f32]>) {
        self.node_uploads += 1;
        let n = self.info.blocked.len();
        let mut data = vec![0u8; n * 4];
        for (k, texel) in data.chunks_exact_mut(4).enumerate() {
            let tau = pheromone
                .and_then(|p| p.get(k).copied())
                .unwrap_or(0.0)
                .clamp(0.0, 1.0);
            texel[0] = (tau * 255.0).round() as u8;
            texel[1] = self.info.blocked[k];
            texel[3] = 255;
        }
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &self.node_tex,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &data,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * self.info.nx),
                rows_per_image: Some(self.info.ny),
            },
            wgpu::Extent3d {
                width: self.info.nx,
                height: self.info.ny,
                depth_or_array_layers: 1,
            },
        );
    }

    /// Render the view into the offscreen target (recreated when `size_px` changes).
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        size_px: [u32; 2],
        camera: &OrbitCamera,
        settings: &ViewSettings,
    ) {
        self.renders += 1;
        let size = [size_px[0].max(1), size_px[1].max(1)];
        if self.target.as_ref().map(|t| t.size) != Some(size) {
            self.target = Some(Target::new(device, size, self.quality.samples));
            self.target_generation += 1;
        }
        let exag = settings.vertical_exaggeration.clamp(0.1, 100.0);
        let (w, h) = (size[0] as f32, size[1] as f32);
        let vp = camera.view_proj(w / h, exag);
        let eye = camera.eye_render(exag);
        // The sun from the camera's front left, moving to the screen's top left (the
        // classic hill-shade direction) as the camera looks straight down.
        let t = (camera.pitch_rad / std::f32::consts::FRAC_PI_2).clamp(0.0, 1.0);
        let az = camera.yaw_rad - 45f32.to_radians() - 90f32.to_radians() * t * t;
        let el = 50f32.to_radians();
        let light = glam::Vec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        let info = &self.info;
        let globals = Globals {
            view_proj: vp.to_cols_array_2d(),
            eye: [eye.x, eye.y, eye.z, 1.0],
            light_dir: [light.x, light.y, light.z, 0.0],
            scene: [exag, info.ceiling_km, info.clearance_km, info.base_km],
            grid: [
                info.nx as f32,
                info.ny as f32,
                info.pitch_km[0],
                info.pitch_km[1],
            ],
            flags: [
                if self.heat_on { 1.0 } else { 0.0 },
                if settings.show_blocked { 1.0 } else { 0.0 },
                (h / LINE_REF_HEIGHT_PX).clamp(0.4, 4.0),
                0.0,
            ],
            viewport: [w, h, 1.0 / w, 1.0 / h],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));

        let Some(target) = self.target.as_ref() else {
            return;
        };
        // With MSAA the samples are resolved into the colour texture and dropped;
        // without, the pass draws into the colour texture and keeps it.
        let (view, resolve_target, store) = match &target.msaa_view {
            Some(msaa) => (msaa, Some(&target.color_view), wgpu::StoreOp::Discard),
            None => (&target.color_view, None, wgpu::StoreOp::Store),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("iaca view"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: 0.05,
                        g: 0.055,
                        b: 0.07,
                        a: 1.0,
                    }),
                    store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.bind_group, &[]);
        let p = &self.pipelines;
        pass.set_pipeline(&p.background);
        pass.draw(0..3, 0..1);
        if let Some(m) = &self.terrain {
            pass.set_pipeline(&p.terrain);
            m.draw(&mut pass);
        }
        if let Some(m) = &self.markers {
            pass.set_pipeline(&p.flat);
            m.draw(&mut pass);
        }
        if self.lines_under.count > 0 {
            pass.set_pipeline(&p.line_blend);
            self.lines_under.draw(&mut pass);
        }
        if self.lines_over.count > 0 {
            pass.set_pipeline(&p.line_opaque);
            self.lines_over.draw(&mut pass);
        }
        if let Some(m) = &self.frame {
            pass.set_pipeline(&p.line_blend);
            m.draw(&mut pass);
        }
        if settings.show_cylinders
            && let Some(m) = &self.cylinders
        {
            pass.set_pipeline(&p.cyl_back);
            m.draw(&mut pass);
            pass.set_pipeline(&p.cyl_front);
            m.draw(&mut pass);
        }
    }

    /// The offscreen target's size in pixels (`None` before the first render).
    pub fn target_size(&self) -> Option<[u32; 2]> {
        self.target.as_ref().map(|t| t.size)
    }

    /// The resolved colour of the last [`SceneRenderer::render`] (`Rgba8Unorm`, gamma-encoded).
    ///
    /// # Panics
    /// Before the first call of [`SceneRenderer::render`].
    pub fn target_view(&self) -> &wgpu::TextureView {
        #[expect(clippy::expect_used, reason = "documented precondition")]
        &self
            .target
            .as_ref()
            .expect("SceneRenderer::render must run before target_view")
            .color_view
    }

    /// The resolved colour texture, if rendered yet.
    pub(crate) fn target_texture(&self) -> Option<&wgpu::Texture> {
        self.target.as_ref().map(|t| &t.color)
    }

    /// How many GPU vertex/index buffers this renderer has created so far.
    pub fn buffers_created(&self) -> u64 {
        self.buffers_created
    }

    /// How many times the node texture (pheromone, blocked) has been written.
    pub fn node_uploads(&self) -> u64 {
        self.node_uploads
    }

    /// How many times the scene has been drawn ([`SceneRenderer::render`] calls).
    pub fn renders(&self) -> u64 {
        self.renders
    }

    /// The quality this renderer draws at.
    pub fn quality(&self) -> Quality {
        self.quality
    }

    /// Bumped whenever the offscreen target is recreated (bind groups that sample it are stale).
    pub(crate) fn target_generation(&self) -> u64 {
        self.target_generation
    }
}

fn layout_of(stride: usize, attrs: &[wgpu::VertexAttribute]) -> wgpu::VertexBufferLayout<'_> {
    wgpu::VertexBufferLayout {
        array_stride: stride as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: attrs,
    }
}

fn node_texture(device: &wgpu::Device, nx: u32, ny: u32) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("iaca node data (pheromone, blocked)"),
        size: wgpu::Extent3d {
            width: nx.max(1),
            height: ny.max(1),
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    })
}

fn bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    globals: &wgpu::Buffer,
    tex: &wgpu::Texture,
    sampler: &wgpu::Sampler,
) -> wgpu::BindGroup {
    let view = tex.create_view(&wgpu::TextureViewDescriptor::default());
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("iaca scene"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&view),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(sampler),
            },
        ],
    })
}

impl Pipelines {
    fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, samples: u32) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("iaca scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                concat!(include_str!("common.wgsl"), include_str!("scene.wgsl")).into(),
            ),
        });
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("iaca scene"),
            bind_group_layouts: &[Some(layout)],
            immediate_size: 0,
        });
        let terrain_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x2];
        let cyl_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32];
        let flat_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
        let line_attrs = wgpu::vertex_attr_array![
            0 => Float32x4, 1 => Float32x4, 2 => Float32x4, 3 => Float32x4
        ];
        let make = |label: &str,
                    vs: &str,
                    fs: &str,
                    buffer: Option<wgpu::VertexBufferLayout<'_>>,
                    cull: Option<wgpu::Face>,
                    depth_write: bool,
                    depth_compare: wgpu::CompareFunction,
                    blend: Option<wgpu::BlendState>| {
            let buffers = [buffer];
            let buffers: &[Option<wgpu::VertexBufferLayout<'_>>] =
                if buffers[0].is_some() { &buffers } else { &[] };
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pl),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some(vs),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    cull_mode: cull,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(depth_compare),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: samples,
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(fs),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR_FORMAT,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        use wgpu::CompareFunction::{Always, LessEqual};
        let alpha = Some(wgpu::BlendState::ALPHA_BLENDING);
        Self {
            background: make(
                "iaca background",
                "vs_background",
                "fs_background",
                None,
                None,
                false,
                Always,
                None,
            ),
            terrain: make(
                "iaca terrain",
                "vs_terrain",
                "fs_terrain",
                Some(layout_of(
                    std::mem::size_of::<TerrainVertex>(),
                    &terrain_attrs,
                )),
                None,
                true,
                LessEqual,
                None,
            ),
            flat: make(
                "iaca markers",
                "vs_flat",
                "fs_flat",
                Some(layout_of(std::mem::size_of::<FlatVertex>(), &flat_attrs)),
                None,
                true,
                LessEqual,
                None,
            ),
            line_opaque: make(
                "iaca lines (opaque)",
                "vs_line",
                "fs_line",
                Some(layout_of(std::mem::size_of::<LineVertex>(), &line_attrs)),
                None,
                true,
                LessEqual,
                alpha,
            ),
            line_blend: make(
                "iaca lines (translucent)",
                "vs_line",
                "fs_line",
                Some(layout_of(std::mem::size_of::<LineVertex>(), &line_attrs)),
                None,
                false,
                LessEqual,
                alpha,
            ),
            cyl_back: make(
                "iaca cylinders (back)",
                "vs_cylinder",
                "fs_cylinder",
                Some(layout_of(std::mem::size_of::<CylVertex>(), &cyl_attrs)),
                Some(wgpu::Face::Front),
                false,
                LessEqual,
                alpha,
            ),
            cyl_front: make(
                "iaca cylinders (front)",
                "vs_cylinder",
                "fs_cylinder",
                Some(layout_of(std::mem::size_of::<CylVertex>(), &cyl_attrs)),
                Some(wgpu::Face::Back),
                false,
                LessEqual,
                alpha,
            ),
        }
    }
}
