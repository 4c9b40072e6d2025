//! File → Record GIF… and Export image…: the 3D view written headless, on a thread of
//! its own (never in a frame), with the same renderer as `iaca render`.
//!
//! The GIF is rendered from the app's timeline snapshots (pheromone, tours and best path
//! of every iteration from 0 to the latest), so it shows exactly the run on screen,
//! slider changes included, without re-running the colony.

use std::ops::RangeInclusive;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use anyhow::{Context as _, Result};
use egui::{Align2, RichText};

use super::files::{self, Picked};
use super::worker::IterSnapshot;
use super::{AppCommand, CommandSink, IacaApp, Message, MessageKind};
use crate::command::{GifFields, GifSettings, RecordCommand};
use crate::widgets;
use iaca_render::annotate::{Annotation, Layout};
use iaca_render::{self as render, OrbitCamera, Overlays, ViewSettings};

/// Default size of the recorded GIF frames, px.
pub const GIF_SIZE: [u32; 2] = [800, 500];
/// Default frames per second of a GIF (140 ms a frame).
pub const GIF_DEFAULT_FPS: u32 = 7;
/// Frames per second a GIF may have.
pub const GIF_FPS: RangeInclusive<u32> = 1..=30;
/// Width and height a GIF frame may have, px.
pub const GIF_SIDE_PX: RangeInclusive<u32> = 64..=1920;
/// Default size of an exported image, px.
pub const EXPORT_SIZE: [u32; 2] = [1920, 1080];
/// Largest side of an exported image, px.
const MAX_SIDE: u32 = 8192;

/// A GIF or PNG being written on its thread.
struct Job {
    gif: bool,
    size_px: [u32; 2],
    path: PathBuf,
    done: Arc<AtomicU32>,
    total: u32,
    cancel: Arc<AtomicBool>,
    handle: Option<JoinHandle<Result<u32>>>,
    started: Instant,
}

/// What the path field will write.
#[derive(Clone, Copy)]
enum Target {
    /// A GIF of these settings.
    Gif(GifSettings),
    /// A GIF of the flight over drifting cells at these settings' size and pace.
    Flight(GifSettings),
    /// A PNG of this size, px.
    Png([u32; 2]),
}

/// The path field shown where no dialog can be.
struct Prompt {
    why: String,
    text: String,
    target: Target,
}

/// The export window's fields.
struct ExportFields {
    width: String,
    height: String,
}

/// Recording state of the app.
#[derive(Default)]
pub struct Recorder {
    job: Option<Job>,
    prompt: Option<Prompt>,
    export: Option<ExportFields>,
    record: Option<GifFields>,
}

impl Recorder {
    /// Whether a GIF or PNG is being written.
    pub fn busy(&self) -> bool {
        self.job.is_some()
    }

    /// Whether the export window is open (tests).
    pub fn export_open(&self) -> bool {
        self.export.is_some()
    }

    /// Whether the recording window is open (tests).
    pub fn record_open(&self) -> bool {
        self.record.is_some()
    }

    /// `(frames written, frames in all)` of the job under way.
    pub fn progress(&self) -> Option<(u32, u32)> {
        self.job
            .as_ref()
            .map(|j| (j.done.load(Ordering::Relaxed), j.total))
    }
}

/// A file name from the scenario's name.
fn file_name(app: &IacaApp, ext: &str) -> String {
    super::files::file_name_for(&app.doc.scenario.name, "iaca", ext)
}

/// What a picture carries besides the scene: the legend of what is drawn and the
/// caption (scenario, algorithm, iteration, best length and gap).
pub fn annotation_for(app: &IacaApp) -> Annotation {
    Annotation {
        legend: super::view3d::picture_legend(app),
        caption: caption_for(app, app.shown_snapshot().map(|s| &**s)),
    }
}

/// The caption of the picture of `snap` (the run's latest state when `None`).
fn caption_for(app: &IacaApp, snap: Option<&IterSnapshot>) -> String {
    let total = app.engine_params().iterations;
    let iteration = snap.map_or(app.iterations_done(), |s| s.iteration);
    let best = snap.and_then(|s| s.best.as_ref()).map(|b| b.length_km);
    format!(
        "{} · {} · seed {} · iteration {iteration} / {total} · {}",
        app.doc.scenario.name,
        app.state.algorithm.label(),
        app.state.seed,
        super::present::best_text_of(app, best),
    )
}

/// The camera of a picture of `size`: looking the way the 3D view looks (the default
/// 3/4 view when it has not moved), framed to fill the picture clear of its legend and
/// caption ([`Layout::scene_region_px`]), whatever the pane's own size.
pub fn camera_for(app: &IacaApp, size: [u32; 2], annotation: &Annotation) -> OrbitCamera {
    let vp = [size[0] as f32, size[1] as f32];
    let mut cam = app
        .state
        .camera
        .unwrap_or_else(|| OrbitCamera::default_fitted(&app.doc.world, vp));
    let region = Layout::of(annotation, size).scene_region_px(size);
    cam.fit_in(&app.doc.world, vp, region, app.state.exaggeration);
    cam
}

fn settings_of(app: &IacaApp) -> ViewSettings {
    ViewSettings {
        vertical_exaggeration: app.state.exaggeration,
        show_cylinders: app.state.layers.cylinders,
        show_blocked: app.state.layers.blocked,
    }
}

/// Parse the export window's fields.
pub fn parse_size(width: &str, height: &str) -> Result<[u32; 2], String> {
    let side = |s: &str, what: &str| -> Result<u32, String> {
        match s.trim().parse::<u32>() {
            Ok(v) if (16..=MAX_SIDE).contains(&v) => Ok(v),
            _ => Err(format!(
                "{what} `{}`: a whole number of pixels from 16 to {MAX_SIDE}",
                s.trim()
            )),
        }
    };
    Ok([side(width, "Width")?, side(height, "Height")?])
}

/// The latest iteration on the timeline (0 before any).
fn latest_iteration(app: &IacaApp) -> u32 {
    app.run.history.last().map_or(0, |s| s.iteration)
}

/// The recording window's first fields: the default size and pace, the whole timeline.
pub fn default_gif_settings(app: &IacaApp) -> GifSettings {
    GifSettings {
        size_px: GIF_SIZE,
        fps: GIF_DEFAULT_FPS,
        iterations: [0, latest_iteration(app)],
    }
}

impl GifFields {
    /// The fields showing `s`.
    pub fn of(s: &GifSettings) -> Self {
        Self {
            width: s.size_px[0].to_string(),
            height: s.size_px[1].to_string(),
            fps: s.fps.to_string(),
            from: s.iterations[0].to_string(),
            to: s.iterations[1].to_string(),
        }
    }

    /// The settings typed, each field checked against its range (the iterations against
    /// the timeline, whose latest iteration is `latest`); the message names the field and
    /// its allowed range.
    pub fn parse(&self, latest: u32) -> Result<GifSettings, String> {
        let whole = |s: &str, what: &str, range: RangeInclusive<u32>, unit: &str| match s
            .trim()
            .parse::<u32>()
        {
            Ok(v) if range.contains(&v) => Ok(v),
            _ => Err(format!(
                "{what} `{}`: a whole number{unit} from {} to {}",
                s.trim(),
                range.start(),
                range.end()
            )),
        };
        let iteration = |s: &str, what: &str, first: u32| match s.trim().parse::<u32>() {
            Ok(v) if (first..=latest).contains(&v) => Ok(v),
            _ => Err(format!(
                "{what} `{}`: an iteration from {first} to {latest} (the timeline's latest)",
                s.trim()
            )),
        };
        let width = whole(&self.width, "Width", GIF_SIDE_PX, " of pixels")?;
        let height = whole(&self.height, "Height", GIF_SIDE_PX, " of pixels")?;
        let fps = whole(&self.fps, "Frames per second", GIF_FPS, "")?;
        let from = iteration(&self.from, "From", 0)?;
        let to = iteration(&self.to, "To", from)?;
        Ok(GifSettings {
            size_px: [width, height],
            fps,
            iterations: [from, to],
        })
    }
}

/// Carry out one [`RecordCommand`].
/// A recorded frame's flyable track: that of the frame's best path with the track
/// layer on ([`crate::ShownTrack::of_snapshot`]), from `cache` while the best path stays.
fn frame_track(
    overlays: &mut Overlays,
    world: &std::sync::Arc<iaca::World>,
    snap: &IterSnapshot,
    layers: crate::Layers,
    cache: &mut Option<std::sync::Arc<crate::ShownTrack>>,
) {
    let Some(b) = snap.best.as_ref().filter(|_| layers.track) else {
        return;
    };
    if cache.as_ref().is_none_or(|t| t.nodes != b.nodes) {
        *cache = crate::ShownTrack::of_snapshot(world, snap);
    }
    if let Some(t) = cache {
        overlays.track = Some(t.polyline.clone());
        overlays.track_warning = !t.flyable();
    }
}

pub fn apply(app: &mut IacaApp, cmd: RecordCommand) {
    match cmd {
        RecordCommand::RecordWindow => {
            app.record.record = Some(GifFields::of(&default_gif_settings(app)));
        }
        RecordCommand::RecordFields(fields) => {
            if let Some(f) = &mut app.record.record {
                *f = fields;
            }
        }
        RecordCommand::CloseRecord => app.record.record = None,
        RecordCommand::RecordDialog(settings) => ask_where(
            app,
            ("Record GIF", "Animated GIF", "gif"),
            file_name(app, "gif"),
            Target::Gif(settings),
        ),
        RecordCommand::ExportWindow => {
            app.record.export = Some(ExportFields {
                width: EXPORT_SIZE[0].to_string(),
                height: EXPORT_SIZE[1].to_string(),
            });
        }
        RecordCommand::ExportDialog(size) => ask_where(
            app,
            ("Export image", "PNG image", "png"),
            file_name(app, "png"),
            Target::Png(size),
        ),
        RecordCommand::FlightDialog(settings) => ask_where(
            app,
            ("Record the flight", "Animated GIF", "gif"),
            file_name(app, "flight.gif"),
            Target::Flight(settings),
        ),
        RecordCommand::RecordTo(path, settings) => start_gif(app, path, settings),
        RecordCommand::FlightTo(path, settings) => start_flight_gif(app, path, settings),
        RecordCommand::ExportTo(path, size) => start_png(app, path, size),
        RecordCommand::Cancel => {
            if let Some(job) = &app.record.job {
                job.cancel.store(true, Ordering::Relaxed);
            }
        }
        RecordCommand::PromptText(text) => {
            if let Some(p) = &mut app.record.prompt {
                p.text = text;
            }
        }
        RecordCommand::ClosePrompt => app.record.prompt = None,
        RecordCommand::ExportFields { width, height } => {
            if let Some(f) = &mut app.record.export {
                *f = ExportFields { width, height };
            }
        }
        RecordCommand::CloseExport => app.record.export = None,
    }
}

/// Ask where to write `target` (a dialog of `title`, one filter of `kind` and `ext`,
/// offering `name`), or open the path field where no dialog can be shown.
fn ask_where(
    app: &mut IacaApp,
    (title, kind, ext): (&str, &str, &str),
    name: String,
    target: Target,
) {
    match files::pick_save_file(app.no_dialog.as_deref(), title, kind, ext, &name) {
        Picked::Path(p) => app.commands.push(AppCommand::Record(target.to(p))),
        Picked::Cancelled => {}
        Picked::Unavailable(why) => {
            app.record.prompt = Some(Prompt {
                why,
                text: name,
                target,
            });
        }
    }
}

impl Target {
    /// The command that writes this to `path`.
    fn to(self, path: PathBuf) -> RecordCommand {
        match self {
            Self::Png(size) => RecordCommand::ExportTo(path, size),
            Self::Gif(settings) => RecordCommand::RecordTo(path, settings),
            Self::Flight(settings) => RecordCommand::FlightTo(path, settings),
        }
    }
}

fn refuse_if_busy(app: &mut IacaApp) -> bool {
    if app.record.busy() {
        app.message = Some(Message::new(
            MessageKind::Warning,
            "A recording is under way: wait for it or cancel it first",
        ));
        return true;
    }
    false
}

fn start_gif(app: &mut IacaApp, path: PathBuf, settings: GifSettings) {
    if refuse_if_busy(app) {
        return;
    }
    if app.run.history.is_empty() {
        app.message = Some(Message::new(
            MessageKind::Warning,
            "Nothing to record yet: the run has no iteration",
        ));
        return;
    }
    // Checked again here: the timeline may have changed since the window was filled in.
    if let Err(e) = GifFields::of(&settings).parse(latest_iteration(app)) {
        app.message = Some(Message::new(
            MessageKind::Error,
            format!("Recording refused: {e}"),
        ));
        return;
    }
    let [from, to] = settings.iterations;
    let size = settings.size_px;
    let frame_ms = settings.frame_ms();
    let snaps: Vec<Arc<IterSnapshot>> = app
        .run
        .history
        .iter()
        .filter(|s| (from..=to).contains(&s.iteration))
        .cloned()
        .collect();
    let world = app.doc.world.clone();
    let layers = app.state.layers;
    let colors = super::rival::colors_rgb(app);
    let optimum = app.doc.optimum().map(<[iaca::NodeId]>::to_vec);
    // Side by side: the rival's best at each frame's iteration; the ghost as on screen.
    let rival_bests: Vec<Option<Vec<[f32; 3]>>> = snaps
        .iter()
        .map(|snap| {
            let extras = super::rival::extras(
                &app.rival,
                Some(snap.iteration),
                app.ghost.as_ref(),
                app.doc.generation,
            );
            extras
                .rival
                .and_then(|(_, s)| s.best.as_ref().map(|b| b.nodes.clone()))
                .map(|nodes| render::path_polyline(&world, &nodes))
        })
        .collect();
    let ghost = super::rival::extras(&app.rival, None, app.ghost.as_ref(), app.doc.generation)
        .ghost
        .filter(|_| layers.ghost)
        .map(|(_, nodes)| render::path_polyline(&world, &nodes));
    let legend = super::view3d::picture_legend(app);
    let captions: Vec<String> = snaps.iter().map(|s| caption_for(app, Some(s))).collect();
    // One camera for every frame, framed clear of the legend and the longest caption.
    let camera = camera_for(
        app,
        size,
        &Annotation {
            legend: legend.clone(),
            caption: captions.last().cloned().unwrap_or_default(),
        },
    );
    let spec = GifSpec {
        path,
        size,
        frame_ms,
        camera,
        view: settings_of(app),
        legend,
    };
    let total = u32::try_from(snaps.len()).unwrap_or(u32::MAX);
    // The flyable track of each frame's best path, looked up again only when the best
    // path changed.
    let mut track = None;
    let mut frames = snaps.into_iter().zip(rival_bests).zip(captions);
    let scene_world = world.clone();
    spawn_gif(app, "iaca record", spec, scene_world, total, move || {
        let ((snap, rival_best), caption) = frames.next()?;
        let mut overlays = crate::snapshot_overlays(&world, &snap, layers, optimum.as_deref());
        frame_track(&mut overlays, &world, &snap, layers, &mut track);
        overlays.rival_best = rival_best;
        overlays.best_rgb = colors.map(|c| c[0]);
        overlays.rival_rgb = colors.map(|c| c[1]);
        overlays.ghost.clone_from(&ghost);
        Some((overlays, caption))
    });
}

/// What a GIF recording writes besides its frames: where, how large, how fast, from
/// where it is seen, and its legend.
struct GifSpec {
    path: PathBuf,
    size: [u32; 2],
    frame_ms: u32,
    camera: OrbitCamera,
    view: ViewSettings,
    legend: Vec<render::annotate::LegendKey>,
}

/// Write a GIF of `spec` on a thread of its own: each frame `next` gives (its overlays
/// and caption) drawn headless over `world`, until it gives none or the recording is
/// cancelled; `total` frames are expected (the progress bar's end).
fn spawn_gif(
    app: &mut IacaApp,
    thread_name: &str,
    spec: GifSpec,
    world: Arc<iaca::World>,
    total: u32,
    mut next: impl FnMut() -> Option<(Overlays, String)> + Send + 'static,
) {
    let done = Arc::new(AtomicU32::new(0));
    let cancel = Arc::new(AtomicBool::new(false));
    let (d, c) = (done.clone(), cancel.clone());
    let (path, size) = (spec.path.clone(), spec.size);
    let handle = std::thread::Builder::new()
        .name(thread_name.into())
        .spawn(move || {
            let mut gif = render::gif::GifWriter::create(&spec.path, spec.size, spec.frame_ms)?;
            let (device, queue, _) = render::headless_device().map_err(anyhow::Error::msg)?;
            let mut scene = render::SceneRenderer::new(&device, &queue, &world);
            while !c.load(Ordering::Relaxed) {
                let Some((overlays, caption)) = next() else {
                    break;
                };
                let mut image = render::render_scene_on(
                    &device,
                    &queue,
                    &mut scene,
                    &overlays,
                    &spec.camera,
                    &spec.view,
                    spec.size,
                )?;
                render::annotate::annotate(
                    &mut image,
                    &Annotation {
                        legend: spec.legend.clone(),
                        caption,
                    },
                );
                gif.push(&image)?;
                d.fetch_add(1, Ordering::Relaxed);
            }
            let frames = u32::try_from(gif.frames()).unwrap_or(u32::MAX);
            gif.commit()
                .with_context(|| format!("writing {}", spec.path.display()))?;
            Ok(frames)
        });
    launch(app, (true, size), path, done, total, cancel, handle);
}

/// The most frames a flight's GIF has (a longer flight takes longer steps of time).
pub const MAX_FLIGHT_FRAMES: usize = 900;

/// The flight times of a flight GIF's frames: from take-off, `time_scale / fps` s of
/// flight apart (the pace on screen), the landing last; at most [`MAX_FLIGHT_FRAMES`].
pub fn flight_frame_times(duration_s: f64, time_scale: f32, fps: u32) -> Vec<f64> {
    let duration_s = duration_s.max(0.0);
    let step_s = (f64::from(time_scale) / f64::from(fps.max(1)))
        .max(duration_s / (MAX_FLIGHT_FRAMES - 1) as f64)
        .max(1e-3);
    let mut times: Vec<f64> = (0..)
        .map(|k| f64::from(k) * step_s)
        .take_while(|&t| t < duration_s - 1e-9)
        .collect();
    times.push(duration_s);
    times
}

/// Record the flight over drifting cells: each frame the scene at its flight time, as
/// the views draw it ([`crate::drift::DriftFlight::overlays_at`]), captioned with the
/// flight's clock and its latest replan.
fn start_flight_gif(app: &mut IacaApp, path: PathBuf, settings: GifSettings) {
    if refuse_if_busy(app) {
        return;
    }
    let Some(d) = app.drift_flight().cloned() else {
        app.message = Some(Message::new(
            MessageKind::Warning,
            "Nothing to record yet: press Fly to fly over the drifting cells first",
        ));
        return;
    };
    let size = settings.size_px;
    let frame_ms = settings.frame_ms();
    let scale = app.state.fly_time_scale;
    let times = flight_frame_times(d.duration_s(), scale, settings.fps);
    let world = app.doc.world.clone();
    let layers = app.state.layers;
    let best_rgb = super::rival::colors_rgb(app).map(|c| c[0]);
    let name = app.doc.scenario.name.clone();
    let caption = move |d: &crate::drift::DriftFlight, t: f64| {
        format!(
            "{name} · {} · {}",
            crate::fly::clock_text(t, d.duration_s(), scale),
            d.status_at(t)
        )
    };
    let end = d.overlays_at(&Overlays::default(), d.duration_s(), layers);
    let legend = super::view3d::flight_picture_legend(&end, layers);
    let captions: Vec<String> = times.iter().map(|&t| caption(&d, t)).collect();
    let longest = captions
        .iter()
        .max_by_key(|c| c.chars().count())
        .cloned()
        .unwrap_or_default();
    // The whole map, looking the way the view looks (a chase camera's view of one
    // moment would hide the drift).
    let chasing = app.fly.is_some_and(|f| f.chase);
    let annotation = Annotation {
        legend: legend.clone(),
        caption: longest,
    };
    let camera = if chasing {
        let vp = [size[0] as f32, size[1] as f32];
        let mut cam = OrbitCamera::default_fitted(&world, vp);
        let region = Layout::of(&annotation, size).scene_region_px(size);
        cam.fit_in(&world, vp, region, app.state.exaggeration);
        cam
    } else {
        camera_for(app, size, &annotation)
    };
    let spec = GifSpec {
        path,
        size,
        frame_ms,
        camera,
        view: settings_of(app),
        legend,
    };
    let total = u32::try_from(times.len()).unwrap_or(u32::MAX);
    let mut frames = times.into_iter().zip(captions);
    spawn_gif(app, "iaca record flight", spec, world, total, move || {
        let (t, caption) = frames.next()?;
        let base = Overlays {
            aircraft: crate::fly::state_at(&d.track, t).map(|s| s.marker()),
            best_rgb,
            ..Overlays::default()
        };
        Some((d.overlays_at(&base, t, layers), caption))
    });
}

fn start_png(app: &mut IacaApp, path: PathBuf, size: [u32; 2]) {
    if refuse_if_busy(app) {
        return;
    }
    let world = app.doc.world.clone();
    // Side by side, the picture draws the rival's best path over the colony's pane,
    // in its colour, as its legend says.
    let (rival, _) = app.view.pane_overlays(super::view_cache::Pane::Rival);
    let overlays = Overlays {
        ants: Vec::new(),
        rival_best: rival.rival_best.clone(),
        rival_rgb: rival.rival_rgb,
        ..(*app.view.overlays).clone()
    };
    let annotation = annotation_for(app);
    let camera = camera_for(app, size, &annotation);
    let settings = settings_of(app);
    let done = Arc::new(AtomicU32::new(0));
    let cancel = Arc::new(AtomicBool::new(false));
    let (d, p) = (done.clone(), path.clone());
    let handle = std::thread::Builder::new()
        .name("iaca export".into())
        .spawn(move || {
            let mut image = render::render_image(&world, &overlays, &camera, &settings, size)?;
            render::annotate::annotate(&mut image, &annotation);
            render::save_png(&image, &p)?;
            d.store(1, Ordering::Relaxed);
            Ok(1)
        });
    launch(app, (false, size), path, done, 1, cancel, handle);
}

fn launch(
    app: &mut IacaApp,
    (gif, size_px): (bool, [u32; 2]),
    path: PathBuf,
    done: Arc<AtomicU32>,
    total: u32,
    cancel: Arc<AtomicBool>,
    handle: std::io::Result<JoinHandle<Result<u32>>>,
) {
    match handle {
        Ok(h) => {
            app.record.job = Some(Job {
                gif,
                size_px,
                path,
                done,
                total,
                cancel,
                handle: Some(h),
                started: Instant::now(),
            });
        }
        Err(e) => {
            app.message = Some(Message::new(
                MessageKind::Error,
                format!("cannot start a thread to write {}: {e}", path.display()),
            ));
        }
    }
}

/// What a finished job says.
fn outcome(job: &Job, result: Result<u32>) -> Message {
    let secs = job.started.elapsed().as_secs_f64();
    match result {
        Ok(n) if job.gif && job.cancel.load(Ordering::Relaxed) => Message::new(
            MessageKind::Warning,
            format!(
                "Recording cancelled: {} has the first {n} of {} frames",
                job.path.display(),
                job.total
            ),
        ),
        Ok(n) if job.gif => Message::new(
            MessageKind::Info,
            format!(
                "Recorded {} ({n} frames, {}×{} px, {secs:.1} s)",
                job.path.display(),
                job.size_px[0],
                job.size_px[1]
            ),
        ),
        Ok(_) => Message::new(
            MessageKind::Info,
            format!("Exported {} ({secs:.1} s)", job.path.display()),
        ),
        Err(e) => Message::new(
            MessageKind::Error,
            format!(
                "{} failed: {e:#}",
                if job.gif { "Recording" } else { "Export" }
            ),
        ),
    }
}

/// Take the job's outcome once its thread has finished (a message); until then, look
/// again in a tenth of a second.
pub fn poll(app: &mut IacaApp, ctx: &egui::Context) {
    let Some(job) = &mut app.record.job else {
        return;
    };
    if job.handle.as_ref().is_some_and(JoinHandle::is_finished) {
        let result = match job.handle.take().map(JoinHandle::join) {
            Some(Ok(r)) => r,
            Some(Err(_)) | None => Err(anyhow::anyhow!("the recording thread panicked")),
        };
        app.message = Some(outcome(job, result));
        app.record.job = None;
    } else {
        ctx.request_repaint_after(Duration::from_millis(100));
    }
}

/// The progress, path-field and export windows.
pub fn windows_ui(app: &IacaApp, sink: &mut CommandSink, ctx: &egui::Context) {
    if let Some(job) = &app.record.job {
        let done = job.done.load(Ordering::Relaxed);
        let mut cancel = false;
        egui::Window::new(if job.gif { "Recording" } else { "Exporting" })
            .collapsible(false)
            .resizable(false)
            .anchor(Align2::RIGHT_BOTTOM, [-12.0, -40.0])
            .show(ctx, |ui| {
                if job.gif {
                    ui.label(format!("Recording {done}/{}…", job.total));
                    ui.add(
                        egui::ProgressBar::new(done as f32 / job.total.max(1) as f32)
                            .desired_width(220.0),
                    );
                    if ui.button("Cancel").clicked() {
                        cancel = true;
                    }
                } else {
                    ui.label(format!("Exporting {}…", job.path.display()));
                }
            });
        if cancel {
            sink.push(AppCommand::Record(RecordCommand::Cancel));
        }
    }
    if let Some(prompt) = &app.record.prompt {
        let (title, ok) = match prompt.target {
            Target::Png(_) => ("Export image", "Export"),
            Target::Gif(_) | Target::Flight(_) => ("Record GIF", "Record"),
        };
        let mut text = prompt.text.clone();
        match files::path_field_window(ctx, title, ok, &prompt.why, &mut text) {
            files::PathField::Open => {
                if text != prompt.text {
                    sink.push(AppCommand::Record(RecordCommand::PromptText(text)));
                }
            }
            files::PathField::Confirmed(path) => {
                sink.push(AppCommand::Record(RecordCommand::ClosePrompt));
                sink.push(AppCommand::Record(prompt.target.to(path)));
            }
            files::PathField::Cancelled => {
                sink.push(AppCommand::Record(RecordCommand::ClosePrompt));
            }
        }
    }
    record_window_ui(app, sink, ctx);
    let mut close = false;
    if let Some(fields) = &app.record.export {
        let (mut width, mut height) = (fields.width.clone(), fields.height.clone());
        egui::Window::new("Export image")
            .collapsible(false)
            .resizable(false)
            .anchor(Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                ui.label("A PNG of the 3D view, as it is now.");
                egui::Grid::new("export size").show(ui, |ui| {
                    let l = ui.label("Width");
                    ui.add(widgets::sized_field(
                        ui,
                        &mut width,
                        &MAX_SIDE.to_string(),
                        60.0,
                    ))
                    .labelled_by(l.id);
                    ui.end_row();
                    let l = ui.label("Height");
                    ui.add(widgets::sized_field(
                        ui,
                        &mut height,
                        &MAX_SIDE.to_string(),
                        60.0,
                    ))
                    .labelled_by(l.id);
                    ui.end_row();
                });
                let size = parse_size(&width, &height);
                if let Err(e) = &size {
                    ui.label(RichText::new(e).color(MessageKind::Error.color()));
                }
                ui.horizontal(|ui| {
                    if ui
                        .add_enabled(size.is_ok(), egui::Button::new("Export…"))
                        .clicked()
                        && let Ok(size) = size
                    {
                        sink.push(AppCommand::Record(RecordCommand::ExportDialog(size)));
                        close = true;
                    }
                    if ui.button("Cancel").clicked() {
                        close = true;
                    }
                });
            });
        if width != fields.width || height != fields.height {
            sink.push(AppCommand::Record(RecordCommand::ExportFields {
                width,
                height,
            }));
        }
    }
    if close {
        sink.push(AppCommand::Record(RecordCommand::CloseExport));
    }
}

/// The recording window: size, frames per second and the iterations, each field with
/// its allowed range beside it and the first invalid one's message under them.
fn record_window_ui(app: &IacaApp, sink: &mut CommandSink, ctx: &egui::Context) {
    let Some(fields) = &app.record.record else {
        return;
    };
    let latest = latest_iteration(app);
    let mut f = fields.clone();
    let mut close = false;
    egui::Window::new("Record GIF")
        .collapsible(false)
        .resizable(false)
        .anchor(Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            ui.label("An animated GIF of the 3D view, one frame per iteration.");
            let side = format!("{}–{} px", GIF_SIDE_PX.start(), GIF_SIDE_PX.end());
            let fps = format!("{}–{}", GIF_FPS.start(), GIF_FPS.end());
            let iterations = format!("0–{latest}");
            egui::Grid::new("record settings").show(ui, |ui| {
                let widest = GIF_SIDE_PX.end().to_string();
                for (label, text, range) in [
                    ("Width", &mut f.width, &side),
                    ("Height", &mut f.height, &side),
                    ("Frames per second", &mut f.fps, &fps),
                    ("From iteration", &mut f.from, &iterations),
                    ("To iteration", &mut f.to, &iterations),
                ] {
                    let l = ui.label(label);
                    ui.add(widgets::sized_field(ui, text, &widest, 60.0))
                        .labelled_by(l.id);
                    ui.label(RichText::new(range.as_str()).weak());
                    ui.end_row();
                }
            });
            let settings = f.parse(latest);
            match &settings {
                Err(e) => {
                    ui.label(RichText::new(e).color(MessageKind::Error.color()));
                }
                Ok(s) => {
                    ui.label(
                        RichText::new(format!(
                            "{} frames, {} ms each",
                            s.iterations[1] - s.iterations[0] + 1,
                            s.frame_ms()
                        ))
                        .weak(),
                    );
                }
            }
            ui.horizontal(|ui| {
                if ui
                    .add_enabled(settings.is_ok(), egui::Button::new("Record…"))
                    .clicked()
                    && let Ok(s) = settings
                {
                    sink.push(AppCommand::Record(RecordCommand::RecordDialog(s)));
                    close = true;
                }
                if ui.button("Cancel").clicked() {
                    close = true;
                }
            });
            if let Some(d) = app.drift_flight() {
                ui.separator();
                let fps = settings.as_ref().map_or(GIF_DEFAULT_FPS, |s| s.fps);
                let frames =
                    flight_frame_times(d.duration_s(), app.state.fly_time_scale, fps).len();
                ui.label(format!(
                    "The flight over the drifting cells: {frames} frames, take-off to landing \
                     at ×{:.0} (the iterations are not used).",
                    app.state.fly_time_scale
                ));
                if ui
                    .add_enabled(settings.is_ok(), egui::Button::new("Record the flight…"))
                    .clicked()
                    && let Ok(s) = settings
                {
                    sink.push(AppCommand::Record(RecordCommand::FlightDialog(s)));
                    close = true;
                }
            }
        });
    if f != *fields {
        sink.push(AppCommand::Record(RecordCommand::RecordFields(f)));
    }
    if close {
        sink.push(AppCommand::Record(RecordCommand::CloseRecord));
    }
}

/// Wait (bounded) for the job under way; tests.
pub fn wait(app: &IacaApp, limit: Duration) -> Result<()> {
    let t = Instant::now();
    while let Some(job) = &app.record.job {
        if job.handle.as_ref().is_none_or(JoinHandle::is_finished) {
            return Ok(());
        }
        if t.elapsed() > limit {
            anyhow::bail!("still recording after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    Ok(())
}

/// The path of the job under way (tests).
pub fn job_path(app: &IacaApp) -> Option<&std::path::Path> {
    app.record.job.as_ref().map(|j| j.path.as_path())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::Document;
    use crate::worker::RunSpec;
    use iaca::Scenario;

    #[test]
    fn a_recorded_frame_draws_the_track_of_its_best_path() {
        let doc = Document::new(Scenario::paper(), None, 0).expect("the paper's world");
        let spec = RunSpec {
            world: doc.world.clone(),
            variant: iaca::Variant::Iaca,
            params: doc.scenario.colony.clone(),
            seed: 1,
            pheromone: None,
        };
        let mut run = crate::RunState::spawn(spec, 10.0, Box::new(|| {})).expect("a worker");
        run.step();
        let t0 = std::time::Instant::now();
        while run.iterations_done() < 1 {
            assert!(t0.elapsed().as_secs() < 30, "no iteration");
            run.sync();
        }
        let snap = run.shown_snapshot().cloned().expect("a snapshot");
        let best = snap.best.clone().expect("a best path after one iteration");
        let layers = crate::Layers::default();
        let mut cache = None;
        let mut overlays = Overlays::default();
        frame_track(&mut overlays, &doc.world, &snap, layers, &mut cache);
        let track = iaca::track::build(&doc.world, &best.nodes, &Default::default());
        assert_eq!(overlays.track, Some(render::track_polyline(&track)));
        assert_eq!(overlays.track_warning, !track.problems.is_empty());
        let off = crate::Layers {
            track: false,
            ..layers
        };
        let mut without = Overlays::default();
        frame_track(&mut without, &doc.world, &snap, off, &mut cache);
        assert!(without.track.is_none(), "the layer off");
    }
}
