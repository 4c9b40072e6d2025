//! The desktop app (eframe + egui, wgpu renderer): the colony animated iteration
//! by iteration over a GPU 3D view and a 2D top view, with its parameters on sliders.
//!
//! [`IacaApp`] is a composition: the persisted UI state (`state`), the open
//! [`Document`], the colony [`RunState`], the views' [`ViewCache`] and the
//! [`EditState`]. Panels and views read `&IacaApp` and push [`AppCommand`]s into a
//! `&mut CommandSink`; the handlers (`handlers.rs`), which run in the same frame, and
//! the app's own frame steps (pulling the worker, polling the background jobs,
//! rebuilding the view cache) are the only code that changes the app (see
//! ARCHITECTURE.md).

mod camera_presets;
mod command;
mod document;
pub mod drift;
pub mod edit;
mod edit_state;
pub mod experiments;
mod export;
mod files;
pub mod fly;
pub mod format;
pub mod frame_bench;
mod handlers;
mod hover;
mod interact;
mod loader;
mod message;
mod panels;
pub(crate) mod panes;
mod present;
pub mod probe;
mod properties;
mod record;
mod rival;
mod run;
mod state;
mod topview;
mod view3d;
mod view_cache;
mod widgets;
pub mod worker;

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use iaca::{ColonyParams, Scenario};
pub use loader::OptimumState;
use loader::{LoadJobs, OptimumJobs, WorldJobs};

pub use camera_presets::CameraPreset;
pub use command::{
    AppCommand, CommandSink, EditCommand, ExportCommand, FileCommand, GeoFields, GifFields,
    GifSettings, Pheromone, PresentCommand, RecordCommand, RunCommand, Shown, Speed, UnsavedChoice,
    ViewCommand,
};
pub use document::Document;
pub use edit_state::{EditState, Tool};
pub use interact::{DRIFT_ARROW_S, drift_arrow_km, drift_velocity_for};
pub use message::{Message, MessageKind, Topic};
pub use rival::{Ghost, Rival, RivalChoice};
pub use run::RunState;
pub use state::{AlgorithmChoice, AppState, Layers, MAX_TOP_ZOOM, TopZoom, ViewMode};
pub(crate) use view_cache::snapshot_overlays;
use view_cache::speed_of;
pub use view_cache::{Pane, ShownTrack, TopPicture, ViewCache};
use worker::{IterSnapshot, RunSpec};

use iaca_render as render;

const APP_KEY: &str = "iaca-studio";

/// Open the app on `scenario` (loaded from `path`, or the built-in paper scenario).
pub fn run(scenario: Scenario, path: Option<PathBuf>) -> anyhow::Result<()> {
    if std::env::var_os("RUST_LOG").is_some() {
        let _ = env_logger::try_init();
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title(title_of(&scenario, path.as_deref(), false))
            .with_inner_size([1500.0, 920.0])
            .with_min_inner_size([960.0, 600.0])
            .with_app_id("iaca-studio"),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    eframe::run_native(
        "IACA Studio",
        options,
        Box::new(move |cc| Ok(Box::new(IacaApp::new(cc, scenario, path)))),
    )
    .map_err(|e| anyhow!("could not open the window: {e}"))
}

/// `IACA Studio — name (file) •`, with the mark when there are unsaved changes.
pub fn title_of(scenario: &Scenario, path: Option<&Path>, dirty: bool) -> String {
    let file = path.and_then(Path::file_name).map_or_else(
        || "not saved".to_owned(),
        |f| f.to_string_lossy().into_owned(),
    );
    let mark = if dirty { " •" } else { "" };
    format!("IACA Studio — {} ({file}){mark}", scenario.name)
}

/// The scenarios shipped in `scenarios/`, embedded in the binary.
pub const BUNDLED: [(&str, &str); 7] = [
    ("paper", include_str!("../../../scenarios/paper.toml")),
    ("easy", include_str!("../../../scenarios/easy.toml")),
    ("maze", include_str!("../../../scenarios/maze.toml")),
    (
        "infeasible",
        include_str!("../../../scenarios/infeasible.toml"),
    ),
    (
        "moving/crossing",
        include_str!("../../../scenarios/moving/crossing.toml"),
    ),
    (
        "moving/closing",
        include_str!("../../../scenarios/moving/closing.toml"),
    ),
    (
        "moving/goal-approach",
        include_str!("../../../scenarios/moving/goal-approach.toml"),
    ),
];

/// The app: a composition of the states below; only the command handlers change it.
pub struct IacaApp {
    /// Persisted UI state (view, camera, speed, layers, recent files).
    pub state: AppState,
    /// The open scenario.
    pub doc: Document,
    /// The colony run on screen.
    pub run: RunState,
    /// The side-by-side rival (a second run in lockstep) and the pinned parameters.
    pub rival: Rival,
    /// The previous run's best path (after a parameter, algorithm or seed change).
    pub ghost: Option<Ghost>,
    /// What the views draw from (overlays, the top view's texture, where each was drawn).
    pub view: ViewCache,
    /// Undo history, selection, drag, tool.
    pub edit: EditState,
    /// The Experiments workspace (Table 1, sweeps) and its background jobs.
    pub experiments: experiments::Experiments,
    has_wgpu: bool,
    message: Option<Message>,
    commands: CommandSink,
    /// The action waiting for the unsaved-changes prompt.
    pending: Option<AppCommand>,
    /// The no-file-dialog fallback: a path field.
    path_prompt: Option<files::PathPrompt>,
    /// Why no file dialog can be shown ([`files::dialog_blocker`], read once at start).
    no_dialog: Option<String>,
    /// A file error to show in a window.
    error: Option<String>,
    title: String,
    allow_close: bool,
    /// Presentation mode (not persisted).
    present: present::Presentation,
    /// The chase camera along the best path, while it follows it.
    follow: Option<camera_presets::Follow>,
    /// The flight along the shown best path's track, while one is under way.
    fly: Option<fly::Flight>,
    /// *Fly* over drifting cells: the flight being planned, or planned and played.
    drift: Option<drift::Drift>,
    /// GIF recording / image export under way.
    record: record::Recorder,
    /// File → Export path… and Scenario properties….
    export: export::Exporter,
    /// The exact optimum's background jobs.
    optimum_jobs: OptimumJobs,
    /// The scenario being opened (its world builds off the UI thread).
    loader: LoadJobs,
    /// What an imported DEM's scenario was made of, for the message once it opens
    /// (written by the loader's thread).
    import_note: std::sync::Arc<std::sync::Mutex<Option<String>>>,
    /// The world of an edit of a large grid, building on the "world" thread.
    world_jobs: WorldJobs,
    /// Whether a frame waits for the background jobs ([`Background`]).
    background: Background,
}

/// How the app treats its background work: the exact optimum, opening a scenario, the
/// world of an edit of a large grid. The app never waits; tests and tools that need a
/// settled app after each frame install [`Background::Blocking`] at construction
/// ([`IacaApp::with_blocking_background`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Background {
    /// A frame takes what has arrived and never waits (the app).
    #[default]
    Async,
    /// A frame that polls a job waits for it (at most a minute), and the app starts
    /// from a settled document (its optimum known).
    Blocking,
}

impl Background {
    /// How long a poll of a job waits (`None`: not at all).
    fn wait_limit(self) -> Option<std::time::Duration> {
        match self {
            Self::Async => None,
            Self::Blocking => Some(std::time::Duration::from_secs(60)),
        }
    }
}

/// The environment variable that overrides the drawing quality chosen by adapter type:
/// `full` or `software` (see [`view_quality`]).
pub const QUALITY_ENV: &str = "IACA_QUALITY";

/// The quality the app draws at on an adapter of `device_type`: [`QUALITY_ENV`]'s
/// value `env` when set (`full`, `software`), else [`render::Quality::for_device_type`].
/// An unknown value is an error naming the allowed ones.
pub fn view_quality(
    device_type: egui_wgpu::wgpu::DeviceType,
    env: Option<&str>,
) -> Result<render::Quality, String> {
    match env.map(str::trim).filter(|v| !v.is_empty()) {
        None => Ok(render::Quality::for_device_type(device_type)),
        Some(v) => render::Quality::named(&v.to_ascii_lowercase()).ok_or_else(|| {
            format!(
                "{QUALITY_ENV}={v:?} is not a quality: use `full` or `software` \
                 (unset: chosen by the adapter type)"
            )
        }),
    }
}

impl IacaApp {
    /// Create the app; uses eframe's storage for the UI state when there is one.
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        scenario: Scenario,
        path: Option<PathBuf>,
    ) -> Self {
        let state: AppState = cc
            .storage
            .and_then(|s| eframe::get_value(s, APP_KEY))
            .unwrap_or_default();
        widgets::style(&cc.egui_ctx);
        Self::with_context(
            &cc.egui_ctx,
            cc.wgpu_render_state.as_ref(),
            state,
            scenario,
            path,
        )
    }

    /// Create the app on `ctx` (the window's, or a bare one in tests), with the 3D view
    /// when there is a wgpu `render_state`.
    fn with_context(
        ctx: &egui::Context,
        render_state: Option<&egui_wgpu::RenderState>,
        state: AppState,
        scenario: Scenario,
        path: Option<PathBuf>,
    ) -> Self {
        let (doc, message) = match Document::new(scenario, path.clone(), 0) {
            Ok(d) => (d, None),
            Err(e) => {
                let d = Document::new(Scenario::paper(), None, 0)
                    .unwrap_or_else(|_| unreachable!("the built-in scenario is valid"));
                (
                    d,
                    Some(Message::new(
                        MessageKind::Warning,
                        format!(
                            "{}: {e}; showing the built-in paper scenario",
                            path.unwrap_or_default().display()
                        ),
                    )),
                )
            }
        };
        let mut doc = doc;
        // The text to save over: the file it was opened from, or the built-in file.
        doc.saved_text = match &doc.path {
            Some(p) => Scenario::load_with_text(p)
                .ok()
                .filter(|(s, _)| *s == doc.scenario)
                .map(|(_, text)| text),
            None if doc.scenario == Scenario::paper() => {
                Some(iaca::scenario::PAPER_TOML.to_owned())
            }
            None => None,
        };
        let mut message = message;
        if let Some(rs) = render_state {
            let device_type = rs.adapter.get_info().device_type;
            let env = std::env::var(QUALITY_ENV).ok();
            let quality = view_quality(device_type, env.as_deref()).unwrap_or_else(|e| {
                message.get_or_insert(Message::new(MessageKind::Warning, e));
                render::Quality::for_device_type(device_type)
            });
            render::install_with_quality(rs, &doc.world, quality);
            ctx.tessellation_options_mut(|o| o.feathering = quality.feathering);
        }
        let repaint = ctx.clone();
        let spec = RunSpec {
            world: doc.world.clone(),
            variant: state.algorithm,
            params: doc.scenario.colony.clone(),
            seed: state.seed,
            pheromone: None,
        };
        let run = RunState::spawn(
            spec,
            speed_of(&state),
            Box::new(move || repaint.request_repaint()),
        )
        .unwrap_or_else(|e| panic!("cannot start the colony thread: {e}"));
        let mut app = Self {
            state,
            doc,
            run,
            rival: Rival::default(),
            ghost: None,
            view: ViewCache::default(),
            edit: EditState::default(),
            experiments: experiments::Experiments::default(),
            has_wgpu: render_state.is_some(),
            message,
            commands: CommandSink::default(),
            pending: None,
            path_prompt: None,
            no_dialog: files::dialog_blocker(),
            error: None,
            title: String::new(),
            allow_close: false,
            present: present::Presentation::default(),
            follow: None,
            fly: None,
            drift: None,
            record: record::Recorder::default(),
            export: export::Exporter::default(),
            optimum_jobs: OptimumJobs::new(Some(ctx.clone())),
            loader: LoadJobs::new(Some(ctx.clone())),
            import_note: Default::default(),
            world_jobs: WorldJobs::new(Some(ctx.clone())),
            background: Background::Async,
        };
        app.start_optimum();
        app.run.pull();
        app
    }

    /// Draw at `quality` whatever the adapter (the 3D view's resources are made again,
    /// and egui's feathering follows): e.g. [`render::Quality::FULL`] for pictures made
    /// on a software rasteriser. Without wgpu it changes nothing.
    pub fn with_quality(self, cc: &eframe::CreationContext<'_>, quality: render::Quality) -> Self {
        if let Some(rs) = cc.wgpu_render_state.as_ref() {
            render::install_with_quality(rs, &self.doc.world, quality);
            cc.egui_ctx
                .tessellation_options_mut(|o| o.feathering = quality.feathering);
        }
        self
    }

    /// A window-less app on the paper scenario over a bare egui context, waiting for
    /// its background work ([`Background::Blocking`]): for tests and tools that drive the
    /// app through [`Self::push`] without a window.
    pub fn headless() -> (Self, egui::Context) {
        let ctx = egui::Context::default();
        let app = Self::with_context(&ctx, None, AppState::default(), Scenario::paper(), None)
            .with_blocking_background();
        (app, ctx)
    }

    /// The app with `background` as its way of treating background work; with
    /// [`Background::Blocking`] it first waits for the current world's optimum.
    #[must_use]
    pub fn with_background(mut self, background: Background) -> Self {
        self.set_background(background);
        if background == Background::Blocking {
            self.wait_optimum();
        }
        self
    }

    /// The app waiting for its background work in each frame, from a settled document
    /// (tests, tools): `with_background(Background::Blocking)`.
    #[must_use]
    pub fn with_blocking_background(self) -> Self {
        self.with_background(Background::Blocking)
    }

    /// Change how later frames treat background work (e.g. a test of the wait itself).
    pub fn set_background(&mut self, background: Background) {
        self.background = background;
    }

    /// Push a command as a panel would (tests, `iaca bench-frames`); it runs in the
    /// next frame's command passes.
    pub fn push(&mut self, cmd: AppCommand) {
        self.commands.push(cmd);
    }

    /// The message on the status line: its kind and text.
    pub fn message(&self) -> Option<(MessageKind, &str)> {
        self.message.as_ref().map(|m| (m.kind, m.text.as_str()))
    }

    /// The last full-screen state presentation mode asked of the window.
    pub fn fullscreen_requested(&self) -> Option<bool> {
        self.present.fullscreen_requested
    }

    /// The unsaved-changes prompt is showing.
    pub fn prompting(&self) -> bool {
        self.pending.is_some()
    }

    /// Wait for the worker to handle every command and for the exact optimum (bounded),
    /// and take their state (tests, tools).
    pub fn sync(&mut self) {
        self.run.engine().sync();
        if let Some(r) = self.rival.run() {
            r.engine().sync();
        }
        self.wait_optimum();
        self.run.pull();
        self.rival.pull();
    }

    /// Wait (at most a minute) for the optimum of the current world (tests, tools).
    pub fn wait_optimum(&mut self) {
        if self.doc.optimum_computing()
            && let Some(s) = self
                .optimum_jobs
                .wait(self.doc.generation, std::time::Duration::from_secs(60))
        {
            self.take_optimum(s);
        }
    }

    /// Ask the "optimum" thread for the current world's exact optimum.
    fn start_optimum(&mut self) {
        self.optimum_jobs
            .start(self.doc.generation, self.doc.world.clone());
    }

    /// Take the answer of the "optimum" thread, if it has come for the current world.
    fn poll_optimum(&mut self) {
        if self.doc.optimum_computing()
            && let Some(s) = self.optimum_jobs.poll(self.doc.generation)
        {
            self.take_optimum(s);
        }
    }

    fn take_optimum(&mut self, s: OptimumState) {
        self.doc.set_optimum(s);
        // The optimum line is part of the overlays and the top view's texture.
        self.view.invalidate();
    }

    /// The snapshot on screen.
    pub fn shown_snapshot(&self) -> Option<&std::sync::Arc<IterSnapshot>> {
        self.run.shown_snapshot()
    }

    /// Iterations completed in the run.
    pub fn iterations_done(&self) -> u32 {
        self.run.iterations_done()
    }

    /// Parameters the colony is running with.
    pub fn engine_params(&self) -> &ColonyParams {
        self.run.engine_params()
    }

    /// What a new run of the document is: its world and parameters, the chosen
    /// algorithm and seed.
    fn spec(&self) -> RunSpec {
        RunSpec {
            world: self.doc.world.clone(),
            variant: self.state.algorithm,
            params: self.doc.scenario.colony.clone(),
            seed: self.state.seed,
            pheromone: None,
        }
    }

    /// What the side-by-side rival runs over this document.
    fn rival_spec(&self) -> RunSpec {
        self.rival.spec(&self.spec(), self.state.algorithm)
    }

    /// The ghost's path for the main pane's overlays (the rival has its own pane).
    fn extras(&self) -> rival::Extras {
        rival::Extras {
            rival: None,
            colors: rival::colors_rgb(self),
            ..rival::extras(&self.rival, None, self.ghost.as_ref(), self.doc.generation)
        }
    }

    /// The iteration the rival shows beside the colony's: the same one (a faster rival
    /// waits for it), or the rival's latest once the colony's run has finished.
    fn rival_iteration(&self) -> Option<u32> {
        (self.run.shown.is_some() || !self.run.finished).then(|| self.iteration_shown())
    }

    /// The snapshot a pane shows: the colony's, or the side-by-side rival's for the same
    /// iteration.
    pub fn pane_snapshot(&self, pane: Pane) -> Option<&std::sync::Arc<IterSnapshot>> {
        match pane {
            Pane::Main => self.shown_snapshot(),
            Pane::Rival => self.rival.shown_snapshot(self.rival_iteration()),
        }
    }

    /// The iteration on screen (0 before the first).
    pub fn iteration_shown(&self) -> u32 {
        self.shown_snapshot().map_or(0, |s| s.iteration)
    }

    /// What is being opened, while its world builds.
    pub fn loading(&self) -> Option<&str> {
        self.loader.pending()
    }

    /// Whether the world of an edit of a large grid is being built (the colony and the
    /// views show the world before the edit until it is ready).
    pub fn building_world(&self) -> bool {
        self.world_jobs.building()
    }

    /// Whether the 3D view is drawn through wgpu (a render state was given at start).
    pub fn has_wgpu(&self) -> bool {
        self.has_wgpu
    }

    /// Whether the window may close now (Quit passed the unsaved-changes prompt).
    pub fn closing_allowed(&self) -> bool {
        self.allow_close
    }

    /// The file error the error window shows.
    pub fn file_error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// Why no file dialog can be shown (the path field replaces it), read from the
    /// environment at start.
    pub fn file_dialog_blocker(&self) -> Option<&str> {
        self.no_dialog.as_deref()
    }

    /// Replace the reason no file dialog can be shown (`None`: dialogs allowed), as if the
    /// environment had said so at start.
    pub fn set_file_dialog_blocker(&mut self, why: Option<String>) {
        self.no_dialog = why;
    }

    /// Whether a GIF or PNG is being written, or waits to be collected by a frame.
    pub fn recording(&self) -> bool {
        self.record.busy()
    }

    /// `(frames written, frames in all)` of the recording under way.
    pub fn recording_progress(&self) -> Option<(u32, u32)> {
        self.record.progress()
    }

    /// The file the recording under way writes.
    pub fn recording_path(&self) -> Option<&Path> {
        record::job_path(self)
    }

    /// Wait (at most `limit`) until the recording thread has ended; a frame then
    /// collects it.
    pub fn wait_recording(&self, limit: std::time::Duration) -> anyhow::Result<()> {
        record::wait(self, limit)
    }

    /// Whether File → Export image…'s size window is open.
    pub fn export_image_window_open(&self) -> bool {
        self.record.export_open()
    }

    /// Whether the 3D camera follows the best path.
    pub fn following_path(&self) -> bool {
        self.follow.is_some()
    }

    /// The flight along the track under way (*Fly*), if any.
    pub fn flight(&self) -> Option<fly::Flight> {
        self.fly
    }

    /// The flight over drifting cells being played (or last played), if it is of the
    /// current document.
    pub fn drift_flight(&self) -> Option<&std::sync::Arc<drift::DriftFlight>> {
        drift::ready(self)
    }

    /// Whether a flight over drifting cells is being planned.
    pub fn planning_flight(&self) -> bool {
        drift::planning(self)
    }

    /// Whether the Record GIF window (size, pace, iterations) is open.
    pub fn record_window_open(&self) -> bool {
        self.record.record_open()
    }

    /// Whether the Scenario properties window is open.
    pub fn properties_open(&self) -> bool {
        self.export.properties_open()
    }

    /// Window title as shown (with the unsaved mark).
    pub fn title(&self) -> &str {
        &self.title
    }

    /// Keyboard shortcuts of the whole window, as commands.
    fn shortcuts(&mut self, ctx: &egui::Context) {
        use egui::{Key, KeyboardShortcut, Modifiers};
        let typing = ctx.egui_wants_keyboard_input();
        let hit = |m: Modifiers, k: Key| {
            ctx.input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(m, k)))
        };
        let sink = &mut self.commands;
        if hit(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z) || hit(Modifiers::COMMAND, Key::Y) {
            sink.push(AppCommand::Edit(EditCommand::Redo));
        } else if hit(Modifiers::COMMAND, Key::Z) {
            sink.push(AppCommand::Edit(EditCommand::Undo));
        }
        if hit(Modifiers::COMMAND | Modifiers::SHIFT, Key::S) {
            sink.push(AppCommand::File(FileCommand::SaveAs));
        } else if hit(Modifiers::COMMAND, Key::S) {
            sink.push(AppCommand::File(FileCommand::Save));
        }
        if hit(Modifiers::COMMAND, Key::O) {
            sink.push(AppCommand::File(FileCommand::OpenDialog));
        }
        if hit(Modifiers::COMMAND, Key::N) {
            sink.push(AppCommand::File(FileCommand::New));
        }
        if !typing
            && ctx.input(|i| i.key_pressed(Key::Delete) || i.key_pressed(Key::Backspace))
            && let Some(e) = self.edit.delete_edit()
        {
            sink.push(AppCommand::Edit(EditCommand::Apply(e)));
        }
        if !typing
            && hit(Modifiers::COMMAND, Key::D)
            && let Some(e) = self.edit.duplicate_edit()
        {
            sink.push(AppCommand::Edit(EditCommand::Apply(e)));
        }
        // Esc closes an open menu or popup first (egui does that); only with none open
        // does it cancel the tool and the selection.
        if !typing && !egui::Popup::is_any_open(ctx) && ctx.input(|i| i.key_pressed(Key::Escape)) {
            sink.push(AppCommand::Edit(EditCommand::CancelTool));
        }
    }

    /// Build the flyable tracks of the panes' shown best paths when they changed (the
    /// status line and the plots read them before the views draw).
    fn refresh_tracks(&mut self) {
        let main = self.run.shown_snapshot().cloned();
        self.view.refresh_track(
            &self.doc,
            Pane::Main,
            main.as_deref().map(|s| (self.run.run_id, s)),
        );
        let rival = self
            .rival
            .run()
            .map(|r| r.run_id)
            .zip(self.pane_snapshot(Pane::Rival).cloned());
        self.view.refresh_track(
            &self.doc,
            Pane::Rival,
            rival.as_ref().map(|(id, s)| (*id, s.as_ref())),
        );
    }

    /// Side by side: rebuild the rival pane's overlays (its ants as far along as the
    /// colony's) and top texture; with side by side off, drop them.
    fn refresh_rival_pane(&mut self, ctx: &egui::Context) {
        let fraction = self.run.animation_fraction(speed_of(&self.state));
        let shown = self
            .rival
            .run()
            .map(|r| r.run_id)
            .zip(self.pane_snapshot(Pane::Rival).cloned());
        let rgb = rival::colors_rgb(self).map(|c| c[1]);
        self.view.refresh_rival_overlays(
            &self.doc,
            shown.as_ref().map(|(id, s)| (*id, s)),
            &self.state,
            fraction,
            rgb,
        );
        if shown.is_some() && self.state.view_mode != ViewMode::ThreeD {
            self.view.refresh_rival_top_texture(
                ctx,
                &self.doc,
                shown.as_ref().map(|(_, s)| s),
                self.state.layers,
                self.has_wgpu,
            );
        }
    }

    /// Draw the panels and views: they read `self` and push into the queue, moved out
    /// of `self` while they run (so that a view's `push_first` still goes before the
    /// shortcuts' commands of this frame).
    fn draw(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        // The panels' background, under everything, in opaque fills; the panels
        // themselves then fill nothing (see `widgets::fill_rect`). The central area
        // fills its own background beside the views, so once it is laid out the fills
        // cover only the four bands around it (slots reserved under everything now).
        let screen = ctx.content_rect();
        let gpu = self.has_wgpu;
        let background = if self.present.on {
            ui.visuals().extreme_bg_color
        } else {
            ui.visuals().panel_fill
        };
        let slots: [egui::layers::ShapeIdx; 4] =
            std::array::from_fn(|_| ui.painter().add(egui::Shape::Noop));
        ui.painter()
            .set(slots[0], widgets::fill_shape(screen, background, gpu));
        ui.visuals_mut().panel_fill = egui::Color32::TRANSPARENT;
        let mut sink = std::mem::take(&mut self.commands);
        self.refresh_tracks();
        if self.present.on {
            let extras = self.extras();
            self.view
                .refresh_overlays(&self.doc, &mut self.run, &self.state, &extras);
            self.refresh_rival_pane(&ctx);
            present::advance_orbit(self, &ctx);
            camera_presets::advance_follow(self, &ctx);
            fly::advance(self, &ctx);
            fly::show(self, &ctx);
            let rect = present::presentation_ui(self, &mut sink, ui);
            self.view.view3d_rect = Some(rect);
            panels::windows_ui(self, &mut sink, &ctx);
            self.commands = sink;
            return;
        }
        // The flight's clock moves before the status line shows it.
        fly::advance(self, &ctx);
        panels::menu_bar_ui(self, &mut sink, ui);
        panels::bottom_bar_ui(self, &mut sink, ui);
        panels::controls_ui(self, &mut sink, ui);
        if self.experiments.workspace == experiments::Workspace::Experiments {
            self.experiments.drawn_points = experiments::central_ui(self, &mut sink, ui);
            panels::windows_ui(self, &mut sink, &ctx);
            self.commands = sink;
            return;
        }
        if self.state.show_plots
            && let Some((rect, transform)) = panels::plots_ui(self, ui)
        {
            self.view.lengths_plot_rect = Some(rect);
            self.view.lengths_plot_transform = Some(transform);
        }
        let extras = self.extras();
        self.view
            .refresh_overlays(&self.doc, &mut self.run, &self.state, &extras);
        self.refresh_rival_pane(&ctx);
        camera_presets::advance_follow(self, &ctx);
        fly::show(self, &ctx);
        if self.state.view_mode != ViewMode::ThreeD {
            self.view.refresh_top_texture(
                &ctx,
                &self.doc,
                &self.run,
                self.state.layers,
                self.has_wgpu,
            );
        }
        let app: &Self = self;
        let fill = ui.visuals().extreme_bg_color;
        let central = egui::CentralPanel::default()
            .frame(egui::Frame::new())
            .show(ui, |ui| {
                let rect = ui.available_rect_before_wrap();
                (rect, panes::central_ui(app, &mut sink, ui, rect, fill))
            })
            .inner;
        let (c, (rect3d, top_tf)) = central;
        let bands = [
            egui::Rect::from_min_max(screen.min, egui::pos2(screen.max.x, c.min.y)),
            egui::Rect::from_min_max(egui::pos2(screen.min.x, c.max.y), screen.max),
            egui::Rect::from_min_max(
                egui::pos2(screen.min.x, c.min.y),
                egui::pos2(c.min.x, c.max.y),
            ),
            egui::Rect::from_min_max(
                egui::pos2(c.max.x, c.min.y),
                egui::pos2(screen.max.x, c.max.y),
            ),
        ];
        for (slot, band) in slots.into_iter().zip(bands) {
            let shape = if band.is_positive() {
                widgets::fill_shape(band, background, gpu)
            } else {
                egui::Shape::Noop
            };
            ui.painter().set(slot, shape);
        }
        if rect3d.is_some() {
            self.view.view3d_rect = rect3d;
        }
        if top_tf.is_some() {
            self.view.top_tf = top_tf;
        }
        panels::windows_ui(self, &mut sink, &ctx);
        self.commands = sink;
    }
}

impl eframe::App for IacaApp {
    fn logic(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
        self.run.pull();
        self.rival.pull();
        self.poll_load();
        self.poll_world();
        self.poll_optimum();
        experiments::poll(self);
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        });
        for path in dropped {
            self.commands
                .push(AppCommand::File(FileCommand::Open(path)));
        }
        // New iterations wake the UI from the worker; only the ant animation needs frames in between.
        let l = self.state.layers;
        if l.animate_ants && l.tours && self.run.animation_fraction(speed_of(&self.state)) < 1.0 {
            ctx.request_repaint();
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        // Esc ends a flight first (in presentation mode, a second Esc leaves it).
        if self.fly.is_some()
            && !ctx.egui_wants_keyboard_input()
            && ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Escape))
        {
            self.commands
                .push(AppCommand::View(ViewCommand::Fly(false)));
        }
        present::shortcuts(&self.present, &mut self.commands, &ctx);
        self.shortcuts(&ctx);
        record::poll(self, &ctx);
        drift::poll(self, &ctx);
        if ctx.input(|i| i.viewport().close_requested()) && !self.allow_close && self.doc.dirty() {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.pending = Some(AppCommand::File(FileCommand::Quit));
        }
        let title = title_of(
            &self.doc.scenario,
            self.doc.path.as_deref(),
            self.doc.dirty(),
        );
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
        self.draw(ui);
        self.apply(&ctx);
        self.poll_load();
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, APP_KEY, &self.state);
    }
}
