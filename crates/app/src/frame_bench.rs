//! `iaca bench-frames`: the desktop app rendered headless, frame after frame, while the
//! colony plays (the paper scenario at the window's size), with the CPU time of each frame
//! split into UI, prepare and render, and the GPU time where the adapter has timestamps.
//!
//! The app is driven only through [`IacaApp::new`], [`IacaApp::push`] and the
//! [`eframe::App`] methods, as eframe would: one `Context::run_ui` per frame calling
//! `logic` and `ui`, then egui's tessellation, texture uploads and `update_buffers` (which
//! runs the 3D view's paint callback `prepare`, i.e. the scene's own passes), then the
//! egui render pass into an offscreen target and the submit. The GPU is waited for after
//! each frame (as a swap chain would), outside the CPU times.

use crate::command::RunCommand;
use std::collections::HashMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{Context as _, Result, bail};
use egui_wgpu::wgpu;
use iaca::Scenario;
use serde::Serialize;

use super::{APP_KEY, AppCommand, AppState, IacaApp};

/// What `iaca bench-frames` measures: the window, the frames and the playback speed.
#[derive(Debug, Clone)]
pub struct BenchConfig {
    /// Window size in logical points (= pixels), `[width, height]`.
    pub size: [u32; 2],
    /// Frames measured.
    pub frames: u64,
    /// Frames run first and not measured (fonts, pipelines, first uploads).
    pub warmup: u64,
    /// Colony iterations per second while playing (the app's speed slider).
    pub speed: f32,
    /// Run frames back to back instead of pacing them at 60 Hz.
    pub no_pace: bool,
    /// Measure a paused run: the colony plays during the warm-up and is paused for
    /// the measured frames (the camera stays still, so nothing in the 3D view changes).
    pub still: bool,
}

/// No wgpu adapter (or no device on it): the message says what to install.
#[derive(Debug)]
pub struct NoAdapter(pub String);

impl std::fmt::Display for NoAdapter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NoAdapter {}

/// Mean, median, 95th percentile and maximum of per-frame times, in milliseconds.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Stats {
    /// Mean.
    pub mean: f64,
    /// Median.
    pub median: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    /// Maximum.
    pub max: f64,
}

impl Stats {
    fn of(ms: &[f64]) -> Self {
        let mut v = ms.to_vec();
        v.sort_by(f64::total_cmp);
        let n = v.len().max(1);
        let at = |q: f64| {
            v.get(((q * n as f64).ceil() as usize).clamp(1, n) - 1)
                .copied()
        };
        Self {
            mean: v.iter().sum::<f64>() / n as f64,
            median: at(0.5).unwrap_or(0.0),
            p95: at(0.95).unwrap_or(0.0),
            max: v.last().copied().unwrap_or(0.0),
        }
    }
}

/// What `iaca bench-frames` measured.
#[derive(Debug, Clone, Serialize)]
pub struct FrameReport {
    /// Adapter name.
    pub adapter: String,
    /// Backend and device type, e.g. `Vulkan, Cpu`.
    pub backend: String,
    /// The adapter's type (`Cpu`, `DiscreteGpu`, `IntegratedGpu`, …).
    pub device_type: String,
    /// How the 3D view draws on this adapter, e.g. `4× MSAA` or `no MSAA, 70 % resolution, no feathering`.
    pub quality: String,
    /// The colony was paused for the measured frames (`--still`).
    pub still: bool,
    /// Frame size in pixels.
    pub size: [u32; 2],
    /// Frames measured.
    pub frames: u64,
    /// Frames run before measuring.
    pub warmup: u64,
    /// Frames were paced at 60 Hz.
    pub paced: bool,
    /// CPU: `Context::run_ui` with the app's `logic` and `ui`.
    pub cpu_ui_ms: Stats,
    /// CPU: tessellation, texture uploads and `update_buffers` (the 3D view's `prepare`).
    pub cpu_prepare_ms: Stats,
    /// CPU: encoding egui's render pass and the submit.
    pub cpu_render_ms: Stats,
    /// CPU: UI + prepare + render.
    pub cpu_total_ms: Stats,
    /// Wall time from the submit until the GPU was idle (not in the CPU times).
    pub gpu_wait_ms: Stats,
    /// GPU: from before the 3D view's passes to the end of egui's pass (timestamps).
    pub gpu_ms: Option<Stats>,
    /// GPU: the 3D view's own passes (scene into its offscreen target), from the
    /// paint callback's `prepare`.
    pub gpu_scene_ms: Option<Stats>,
    /// GPU: egui's pass (the panels, plots, top view and the 3D view's blit).
    pub gpu_egui_ms: Option<Stats>,
    /// Why there is no GPU time.
    pub gpu_note: Option<String>,
    /// egui's triangles per measured frame (mean): what the software rasteriser sets up
    /// and bins in egui's pass.
    pub egui_triangles: f64,
    /// egui's meshes (draw calls) per measured frame (mean), paint callbacks not counted.
    pub egui_meshes: f64,
    /// The area egui's triangles cover per measured frame (mean), in units of the
    /// window's area (overdraw: what the rasteriser shades and blends).
    pub egui_coverage: f64,
    /// Measured frames in which a new colony iteration (or a new run) was shown.
    pub frames_with_new_iteration: u64,
    /// Iterations the colony advanced during the measured frames.
    pub iterations_advanced: u64,
    /// Runs restarted (Reset, then Play) because the previous one had finished.
    pub restarts: u64,
}

impl FrameReport {
    /// The report as the CLI prints it.
    pub fn text(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let pace = if self.paced {
            "paced at 60 Hz"
        } else {
            "back to back"
        };
        let run = if self.still { "paused" } else { "playing" };
        let _ = writeln!(
            s,
            "frame benchmark: paper scenario, {}×{} px, {} frames after {} warm-up, {pace}, colony {run}",
            self.size[0], self.size[1], self.frames, self.warmup
        );
        let _ = writeln!(s, "adapter: {} ({})", self.adapter, self.backend);
        let _ = writeln!(
            s,
            "3D view on this adapter type ({}): {}",
            self.device_type, self.quality
        );
        let _ = writeln!(
            s,
            "{:<14} {:>8} {:>8} {:>8} {:>8}",
            "ms per frame", "mean", "median", "p95", "max"
        );
        let mut row = |name: &str, st: &Stats| {
            let _ = writeln!(
                s,
                "{name:<14} {:>8.3} {:>8.3} {:>8.3} {:>8.3}",
                st.mean, st.median, st.p95, st.max
            );
        };
        row("CPU UI", &self.cpu_ui_ms);
        row("CPU prepare", &self.cpu_prepare_ms);
        row("CPU render", &self.cpu_render_ms);
        row("CPU total", &self.cpu_total_ms);
        row("GPU wait", &self.gpu_wait_ms);
        for (name, g) in [
            ("GPU", &self.gpu_ms),
            ("  3D scene", &self.gpu_scene_ms),
            ("  egui pass", &self.gpu_egui_ms),
        ] {
            if let Some(g) = g {
                row(name, g);
            }
        }
        if let Some(note) = &self.gpu_note {
            let _ = writeln!(s, "{note}");
        }
        let _ = writeln!(
            s,
            "egui: {:.0} triangles in {:.0} meshes per frame, covering {:.2}× the window",
            self.egui_triangles, self.egui_meshes, self.egui_coverage
        );
        let _ = write!(
            s,
            "colony: {} of {} frames showed a new iteration ({} iterations, {} restarts)",
            self.frames_with_new_iteration, self.frames, self.iterations_advanced, self.restarts
        );
        s
    }
}

/// eframe's storage, in memory: hands the app its UI state (the playback speed).
#[derive(Default)]
struct MemoryStorage(HashMap<String, String>);

impl eframe::Storage for MemoryStorage {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_owned(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

/// A render state as eframe's wgpu integration would make, on a headless device that has
/// `TIMESTAMP_QUERY` when the adapter offers it.
fn render_state() -> Result<(egui_wgpu::RenderState, wgpu::AdapterInfo)> {
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = pollster::block_on(wgpu::util::initialize_adapter_from_env_or_default(
        &instance, None,
    ))
    .map_err(|e| {
        NoAdapter(format!(
            "no wgpu adapter ({e}). Without a GPU, install the software Vulkan driver \
             (Debian/Ubuntu: `apt-get install mesa-vulkan-drivers libvulkan1`) and set \
             WGPU_BACKEND=vulkan"
        ))
    })?;
    let info = adapter.get_info();
    let features = adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("iaca bench-frames"),
        required_features: features,
        required_limits: adapter.limits(),
        ..Default::default()
    }))
    .map_err(|e| {
        NoAdapter(format!(
            "cannot open a device on {} ({:?}): {e}",
            info.name, info.backend
        ))
    })?;
    let target_format = wgpu::TextureFormat::Rgba8Unorm;
    let renderer = egui_wgpu::Renderer::new(&device, target_format, Default::default());
    let rs = egui_wgpu::RenderState {
        adapter,
        available_adapters: Vec::new(),
        instance,
        device,
        queue,
        target_format,
        renderer: Arc::new(egui::mutex::RwLock::new(renderer)),
    };
    Ok((rs, info))
}

/// Three timestamps per frame: before the 3D view's passes, at the start and at the end
/// of egui's pass.
struct Timestamps {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
    period_ns: f64,
}

impl Timestamps {
    fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<Self> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 24,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(Self {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("iaca bench timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 3,
            }),
            resolve: buffer(
                "iaca bench timestamps resolve",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            read: buffer(
                "iaca bench timestamps read",
                wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            ),
            period_ns: f64::from(queue.get_timestamp_period()),
        })
    }

    /// Milliseconds of the 3D scene and of egui's pass in the frame just waited for.
    fn read_ms(&self, device: &wgpu::Device) -> Result<[f64; 2]> {
        let (tx, rx) = std::sync::mpsc::channel();
        self.read.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: Some(Duration::from_secs(30)),
            })
            .context("waiting for the timestamps")?;
        rx.recv()
            .context("the timestamp read-back never ran")?
            .context("mapping the timestamps")?;
        let ticks = {
            let view = self
                .read
                .get_mapped_range(..)
                .context("reading the timestamps")?;
            let t = |i: usize| {
                let mut b = [0u8; 8];
                b.copy_from_slice(&view[8 * i..8 * i + 8]);
                u64::from_le_bytes(b)
            };
            [t(1).saturating_sub(t(0)), t(2).saturating_sub(t(1))]
        };
        self.read.unmap();
        Ok(ticks.map(|d| d as f64 * self.period_ns / 1e6))
    }
}

/// The pixels `mesh`'s triangles cover, each clipped to `clip`'s bounding box (an
/// estimate of what the rasteriser shades: a triangle partly outside the clip
/// rectangle counts by its area inside the box it shares with it).
fn mesh_area_px(mesh: &egui::Mesh, clip: egui::Rect) -> f64 {
    let mut area = 0.0;
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| {
            mesh.vertices
                .get(i as usize)
                .map_or(egui::Pos2::ZERO, |v| v.pos)
        });
        let full = f64::from(((b - a).x * (c - a).y - (b - a).y * (c - a).x).abs()) * 0.5;
        let bbox = egui::Rect::from_points(&[a, b, c]);
        let inside = bbox.intersect(clip);
        if full > 0.0 && inside.is_positive() {
            area += full * f64::from(inside.area() / bbox.area()).min(1.0);
        }
    }
    area
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// Run the benchmark (see the module docs). A missing adapter is a [`NoAdapter`] error.
pub fn bench(args: &BenchConfig) -> Result<FrameReport> {
    let [w, h] = args.size;
    if !(args.speed.is_finite() && args.speed > 0.0) {
        bail!("--speed {}: must be a positive number", args.speed);
    }
    let (rs, info) = render_state()?;
    let max = rs.device.limits().max_texture_dimension_2d;
    if w > max || h > max {
        bail!("size {w}×{h} is over this adapter's {max} pixels per side");
    }
    let timestamps = Timestamps::new(&rs.device, &rs.queue);

    let ctx = egui::Context::default();
    let mut storage = MemoryStorage::default();
    let state = AppState {
        speed_ips: args.speed,
        ..AppState::default()
    };
    eframe::set_value(&mut storage, APP_KEY, &state);
    let mut cc = eframe::CreationContext::_new_kittest(ctx.clone());
    cc.storage = Some(&storage);
    cc.wgpu_render_state = Some(rs.clone());
    let mut app = IacaApp::new(&cc, Scenario::paper(), None);
    let mut frame = eframe::Frame::_new_kittest();
    frame.wgpu_render_state = Some(rs.clone());
    app.push(AppCommand::Run(RunCommand::Play));

    let target = rs.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("iaca bench-frames target"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: rs.target_format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let target_view = target.create_view(&Default::default());
    let screen = egui_wgpu::ScreenDescriptor {
        size_in_pixels: [w, h],
        pixels_per_point: 1.0,
    };
    let mut viewports = egui::ViewportIdMap::default();
    viewports.insert(
        egui::ViewportId::ROOT,
        egui::ViewportInfo {
            native_pixels_per_point: Some(1.0),
            focused: Some(true),
            ..Default::default()
        },
    );

    // With `still`, the warm-up goes on (up to `MAX_SETTLE_FRAMES` more) until the
    // paused colony has delivered its last iteration.
    const MAX_SETTLE_FRAMES: u64 = 120;
    let mut warmup = args.warmup;
    let dt = 1.0 / 60.0;
    let n = args.frames as usize;
    let (mut ui_ms, mut prep_ms, mut render_ms, mut total_ms, mut wait_ms) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    let (mut gpu_ms, mut scene_ms, mut egui_ms) = (Vec::new(), Vec::new(), Vec::new());
    let (mut new_iteration, mut advanced, mut restarts) = (0, 0, 0);
    let mut restarting = false;
    let (mut triangles, mut meshes, mut area_px) = (0u64, 0u64, 0.0f64);
    let mut last_iteration = app.iterations_done();
    let t_start = Instant::now();
    let mut i = 0;
    while i < warmup + args.frames {
        let measured = i >= warmup;
        let raw = egui::RawInput {
            viewport_id: egui::ViewportId::ROOT,
            viewports: viewports.clone(),
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(w as f32, h as f32),
            )),
            time: Some(i as f64 * dt),
            predicted_dt: dt as f32,
            focused: true,
            ..Default::default()
        };

        // (a) UI: the app's logic and ui in one egui pass.
        let t0 = Instant::now();
        let output = ctx.run_ui(raw, |ui| {
            eframe::App::logic(&mut app, ui.ctx(), &mut frame);
            eframe::App::ui(&mut app, ui, &mut frame);
        });
        let t1 = Instant::now();

        // (b) Prepare: tessellation, textures, buffers and the paint callback's prepare.
        let mut encoder = rs
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("iaca bench-frames"),
            });
        if let Some(ts) = &timestamps {
            // An empty pass only to stamp the time before the 3D view's passes.
            drop(encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("iaca bench start"),
                timestamp_writes: Some(wgpu::ComputePassTimestampWrites {
                    query_set: &ts.set,
                    beginning_of_pass_write_index: Some(0),
                    end_of_pass_write_index: None,
                }),
            }));
        }
        let mut textures = output.textures_delta;
        let primitives = ctx.tessellate(output.shapes, output.pixels_per_point);
        // Counting egui's triangles and their area is the benchmark's own work: kept
        // out of the frame's CPU time.
        let counting = Instant::now();
        if measured {
            for p in &primitives {
                match &p.primitive {
                    egui::epaint::Primitive::Mesh(m) => {
                        triangles += m.indices.len() as u64 / 3;
                        meshes += 1;
                        area_px += mesh_area_px(m, p.clip_rect);
                    }
                    egui::epaint::Primitive::Callback(_) => {}
                }
            }
        }
        let counted = counting.elapsed();
        let mut renderer = rs.renderer.write();
        for (id, deltas) in textures.set.drain() {
            for delta in &deltas {
                renderer.update_texture(&rs.device, &rs.queue, id, delta);
            }
        }
        let user_buffers =
            renderer.update_buffers(&rs.device, &rs.queue, &mut encoder, &primitives, &screen);
        let t2 = Instant::now();

        // (c) Render: egui's pass (the 3D view's blit among its shapes) and the submit.
        {
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("iaca bench-frames egui"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &target_view,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                            store: wgpu::StoreOp::Store,
                        },
                        depth_slice: None,
                    })],
                    timestamp_writes: timestamps.as_ref().map(|ts| {
                        wgpu::RenderPassTimestampWrites {
                            query_set: &ts.set,
                            beginning_of_pass_write_index: Some(1),
                            end_of_pass_write_index: Some(2),
                        }
                    }),
                    ..Default::default()
                })
                .forget_lifetime();
            renderer.render(&mut pass, &primitives, &screen);
        }
        for id in textures.free.drain() {
            renderer.free_texture(&id);
        }
        drop(renderer);
        if let Some(ts) = &timestamps {
            encoder.resolve_query_set(&ts.set, 0..3, &ts.resolve, 0);
            encoder.copy_buffer_to_buffer(&ts.resolve, 0, &ts.read, 0, 24);
        }
        let index = rs
            .queue
            .submit(user_buffers.into_iter().chain([encoder.finish()]));
        let t3 = Instant::now();

        rs.device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(index),
                timeout: Some(Duration::from_secs(30)),
            })
            .context("waiting for the GPU")?;
        let t4 = Instant::now();
        let gpu = timestamps
            .as_ref()
            .map(|ts| ts.read_ms(&rs.device))
            .transpose()?;

        // Keep the colony playing: a finished run is reset, and played once it is new.
        let mut it = app.iterations_done();
        if args.still && i + 1 == args.warmup.max(1) {
            app.push(AppCommand::Run(RunCommand::Pause));
            // Paused now, and every iteration the worker had begun delivered before the
            // measured frames (a slow iteration would otherwise arrive in one of them).
            app.run.pause();
            app.sync();
            it = app.iterations_done();
        }
        if args.still
            && i + 1 == warmup
            && it != last_iteration
            && warmup < args.warmup + MAX_SETTLE_FRAMES
        {
            warmup += 1;
        }
        if measured && it != last_iteration {
            new_iteration += 1;
            // A new run starts over: its iterations so far all count.
            advanced += u64::from(if it > last_iteration {
                it - last_iteration
            } else {
                it
            });
        }
        last_iteration = it;
        let end = app.engine_params().iterations;
        if args.still {
            // Paused: no restart.
        } else if !restarting && it >= end {
            app.push(AppCommand::Run(RunCommand::Reset));
            restarting = true;
            restarts += u64::from(measured);
        } else if restarting && it < end {
            app.push(AppCommand::Run(RunCommand::Play));
            restarting = false;
        }

        if measured {
            ui_ms.push(ms(t1 - t0));
            prep_ms.push(ms(t2 - t1 - counted));
            render_ms.push(ms(t3 - t2));
            total_ms.push(ms(t3 - t0 - counted));
            wait_ms.push(ms(t4 - t3));
            if let Some([scene, egui]) = gpu {
                gpu_ms.push(scene + egui);
                scene_ms.push(scene);
                egui_ms.push(egui);
            }
        }
        if !args.no_pace {
            let next = t_start + Duration::from_secs_f64((i + 1) as f64 * dt);
            if let Some(rest) = next.checked_duration_since(Instant::now()) {
                std::thread::sleep(rest);
            }
        }
        i += 1;
    }

    let quality = iaca_render::installed_quality(&rs).map_or_else(
        || "(the 3D view was not installed)".to_owned(),
        |q| q.to_string(),
    );
    Ok(FrameReport {
        adapter: info.name.clone(),
        backend: format!("{:?}, {:?}", info.backend, info.device_type),
        device_type: format!("{:?}", info.device_type),
        quality,
        still: args.still,
        size: args.size,
        frames: args.frames,
        warmup,
        paced: !args.no_pace,
        cpu_ui_ms: Stats::of(&ui_ms),
        cpu_prepare_ms: Stats::of(&prep_ms),
        cpu_render_ms: Stats::of(&render_ms),
        cpu_total_ms: Stats::of(&total_ms),
        gpu_wait_ms: Stats::of(&wait_ms),
        gpu_ms: timestamps.is_some().then(|| Stats::of(&gpu_ms)),
        gpu_scene_ms: timestamps.is_some().then(|| Stats::of(&scene_ms)),
        gpu_egui_ms: timestamps.is_some().then(|| Stats::of(&egui_ms)),
        gpu_note: timestamps
            .is_none()
            .then(|| format!("GPU timestamps: not supported by {}", info.name)),
        egui_triangles: triangles as f64 / args.frames.max(1) as f64,
        egui_meshes: meshes as f64 / args.frames.max(1) as f64,
        egui_coverage: area_px / args.frames.max(1) as f64 / (f64::from(w) * f64::from(h)),
        frames_with_new_iteration: new_iteration,
        iterations_advanced: advanced,
        restarts,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(frames: u64) -> BenchConfig {
        BenchConfig {
            size: [320, 240],
            frames,
            warmup: 2,
            speed: 30.0,
            no_pace: false,
            still: false,
        }
    }

    #[test]
    fn stats_are_nearest_rank() {
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        let s = Stats::of(&v);
        assert!((s.mean - 10.5).abs() < 1e-12);
        assert!((s.median - 10.0).abs() < 1e-12);
        assert!((s.p95 - 19.0).abs() < 1e-12);
        assert!((s.max - 20.0).abs() < 1e-12);
    }

    /// The benchmark's report, or `None` (skipped) without an adapter: SKIPPED, or a
    /// failure under `CI=true`.
    fn bench_or_skip(config: &BenchConfig) -> Option<FrameReport> {
        match bench(config) {
            Ok(r) => Some(r),
            Err(e) if e.downcast_ref::<NoAdapter>().is_some() => {
                assert!(
                    std::env::var("CI").map_or(true, |v| v != "true" && v != "1"),
                    "{e}\nCI=true: bench-frames needs a wgpu adapter; install the Debian \
                     packages `mesa-vulkan-drivers libvulkan1` and run with WGPU_BACKEND=vulkan"
                );
                eprintln!("SKIPPED (no GPU adapter): {e}");
                None
            }
            Err(e) => panic!("{e:#}"),
        }
    }

    /// A paused run (`--still`): the colony does not advance in the measured frames, and
    /// the report names the adapter's type and the 3D view's quality chosen for it.
    #[test]
    fn bench_measures_a_paused_run() {
        let config = BenchConfig {
            still: true,
            ..args(10)
        };
        let Some(report) = bench_or_skip(&config) else {
            return;
        };
        assert!(report.still);
        // The iterations made before the pause took effect come in with the first
        // measured frame; none after it.
        assert!(report.frames_with_new_iteration <= 1, "{}", report.text());
        let expected = if report.device_type == "Cpu" {
            iaca_render::Quality::SOFTWARE
        } else {
            iaca_render::Quality::FULL
        };
        assert_eq!(report.quality, expected.to_string());
        let text = report.text();
        assert!(text.contains("colony paused"), "{text}");
        assert!(
            text.contains(&format!("({}): {}", report.device_type, report.quality)),
            "{text}"
        );
        // The panels' backgrounds are one opaque fill of the renderer's, not egui's
        // rectangles: egui's own triangles cover well under half the window (they
        // covered it 1.3 times over when egui filled the panels).
        assert!(report.egui_coverage < 0.6, "{}", report.egui_coverage);
        assert!(report.egui_triangles > 100.0, "{}", report.egui_triangles);
    }

    /// A few frames of the real app: the report counts them, the colony advanced, the
    /// times are positive. Without an adapter: SKIPPED, or a failure under `CI=true`.
    #[test]
    fn bench_reports_animated_frames() {
        let Some(report) = bench_or_skip(&args(40)) else {
            return;
        };
        assert!(!report.still);
        assert_eq!(report.frames, 40);
        assert_eq!(report.size, [320, 240]);
        assert!(
            report.frames_with_new_iteration > 0 && report.iterations_advanced > 0,
            "{}",
            report.text()
        );
        for s in [
            report.cpu_ui_ms,
            report.cpu_prepare_ms,
            report.cpu_render_ms,
            report.cpu_total_ms,
        ] {
            assert!(s.mean > 0.0 && s.median > 0.0 && s.max >= s.p95, "{s:?}");
        }
        assert!(report.cpu_total_ms.mean >= report.cpu_ui_ms.mean);
        assert_eq!(report.gpu_ms.is_some(), report.gpu_note.is_none());
        if let Some(g) = report.gpu_ms {
            assert!(g.max > 0.0, "{g:?}");
        }
        let text = report.text();
        assert!(
            text.contains("CPU total") && text.contains("adapter:"),
            "{text}"
        );
        let json = serde_json::to_value(&report).expect("json");
        assert!(json["cpu_total_ms"]["p95"].is_number(), "{json}");
    }
}
