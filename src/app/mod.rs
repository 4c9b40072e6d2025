//! The desktop app (eframe + egui, wgpu renderer): the colony animated iteration
//! by iteration over a GPU 3D view and a 2D top view, with its parameters on sliders.
//!
//! Layout of the code: `state` (persisted UI state), `worker` (the engine thread),
//! `panels` (controls, parameters, plots, timeline, status), `topview` (2D),
//! `view3d` (input handling and legend around [`crate::render`]). Panels read the
//! app and push [`AppCommand`]s; [`IacaApp::apply`] is the one place that acts on them.

mod edit;
mod files;
pub mod frame_bench;
mod interact;
mod loader;
mod panels;
mod present;
mod record;
mod state;
#[cfg(test)]
mod tests;
mod topview;
mod view3d;
pub mod worker;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::anyhow;
use iaca::{ColonyParams, NodeId, ParamChange, Scenario, World};
pub use loader::OptimumState;
use loader::{LoadJobs, OptimumJobs};

use edit::{Edit, History, Selection};
pub use state::{AlgorithmChoice, AppState, Layers, ViewMode};
use worker::{EngineCommand, EngineHandle, IterSnapshot, RunSpec};

use crate::render::{self, OrbitCamera, Overlays, normalized_pheromone};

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

/// Everything the UI can ask for; applied after the panels have run.
#[derive(Debug, Clone, PartialEq)]
pub enum AppCommand {
    /// Start stepping at the set speed.
    Play,
    /// Stop stepping.
    Pause,
    /// One iteration.
    Step,
    /// All remaining iterations.
    RunToEnd,
    /// A new run with the current algorithm, parameters and seed.
    Reset,
    /// Playback speed changed.
    SetSpeed,
    /// Colony parameters edited on the sliders.
    SetParams(Box<ColonyParams>),
    /// Algorithm changed (restarts).
    SetAlgorithm(AlgorithmChoice),
    /// Seed changed (restarts).
    SetSeed(u64),
    /// Show iteration `k` of the timeline (`None`: follow the latest).
    ShowIteration(Option<usize>),
    /// 3D camera presets.
    CameraTopDown,
    /// 3D camera back to the default.
    CameraReset,
    /// Open a scenario file.
    Open(PathBuf),
    /// Open a bundled scenario by name.
    OpenBundled(&'static str),
    /// Show the file dialog to open a file.
    OpenDialog,
    /// A new scenario (the paper's space, mission and aircraft, no threats).
    New,
    /// Save to the current file (Save As when there is none).
    Save,
    /// Save under a new name (file dialog, or a path field without one).
    SaveAs,
    /// Save to this path.
    SaveTo(PathBuf),
    /// Close the window.
    Quit,
    /// An edit of the scenario (one undo step, or part of the drag under way).
    Edit(Edit),
    /// A drag of an object begins.
    BeginDrag,
    /// The drag ended.
    EndDrag,
    /// Undo the last edit.
    Undo,
    /// Redo the last undone edit.
    Redo,
    /// Select an object (or nothing).
    Select(Option<Selection>),
    /// Answer to the unsaved-changes prompt.
    Unsaved(UnsavedChoice),
    /// Show a message (a panel found something to say, e.g. an invalid field).
    Tell(Message),
    /// Enter (`true`) or leave presentation mode (full screen, panels hidden).
    Presentation(bool),
    /// Turn the presentation mode's auto-orbit on or off.
    AutoOrbit(bool),
    /// Record GIF… / Export image… (see [`record`]).
    Record(record::RecordCommand),
}

impl AppCommand {
    /// Whether this command is an action of the user that makes the last message stale.
    fn clears_message(&self) -> bool {
        !matches!(
            self,
            Self::SetSpeed
                | Self::BeginDrag
                | Self::EndDrag
                | Self::CameraTopDown
                | Self::CameraReset
                | Self::Tell(_)
                | Self::Presentation(_)
                | Self::AutoOrbit(_)
        )
    }
}

/// How much a message matters; it picks the message's colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MessageKind {
    /// Something was refused or failed.
    Error,
    /// Worth knowing before going on.
    Warning,
    /// What just happened (saved, paused…).
    Info,
}

impl MessageKind {
    /// The colour the message is drawn in.
    pub fn color(self) -> egui::Color32 {
        match self {
            Self::Error => egui::Color32::LIGHT_RED,
            Self::Warning => egui::Color32::from_rgb(255, 170, 60),
            Self::Info => egui::Color32::from_rgb(150, 200, 255),
        }
    }
}

/// The one message of the status line; the next action or an undo/redo clears it.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    /// Its kind (colour).
    pub kind: MessageKind,
    /// Its text, one line.
    pub text: String,
    /// What it is about (where else it shows, what replaces it).
    pub topic: Topic,
}

/// What a [`Message`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Topic {
    /// Anything else.
    General,
    /// The inspector's object: shown in the inspector too.
    Edit,
    /// Scrubbing the timeline paused the run: scrubbing on keeps it up to date.
    ScrubPause,
}

impl Message {
    /// A message of `kind`.
    pub fn new(kind: MessageKind, text: impl Into<String>) -> Self {
        Self {
            kind,
            text: text.into(),
            topic: Topic::General,
        }
    }

    /// An error about the edited object (also shown in the inspector).
    pub fn edit_error(text: impl Into<String>) -> Self {
        Self {
            topic: Topic::Edit,
            ..Self::new(MessageKind::Error, text)
        }
    }
}

/// What the unsaved-changes prompt offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnsavedChoice {
    /// Save, then go on.
    Save,
    /// Drop the changes and go on.
    Discard,
    /// Stay.
    Cancel,
}

/// Editing tool of the views.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tool {
    /// Select and drag.
    Select,
    /// Click to add a peak.
    AddPeak,
    /// Click to add a wind-shear area.
    AddWindShear,
}

/// The scenarios shipped in `scenarios/`, embedded in the binary.
pub const BUNDLED: [(&str, &str); 4] = [
    ("paper", include_str!("../../scenarios/paper.toml")),
    ("easy", include_str!("../../scenarios/easy.toml")),
    ("maze", include_str!("../../scenarios/maze.toml")),
    (
        "infeasible",
        include_str!("../../scenarios/infeasible.toml"),
    ),
];

/// The open scenario and what is derived from it.
pub struct Document {
    /// The scenario as edited (its `[colony]` holds the slider values).
    pub scenario: Scenario,
    /// Where it came from.
    pub path: Option<PathBuf>,
    /// The world built from it.
    pub world: Arc<World>,
    /// Increases whenever `world` is rebuilt.
    pub generation: u64,
    /// The exact optimum as far as it is known: [`OptimumState::Computing`] until the
    /// "optimum" thread answers for this generation ([`Document::optimum`],
    /// [`Document::optimum_km`] and [`Document::optimum_found`] read it).
    pub optimum_state: OptimumState,
    /// The scenario as last saved or opened (unsaved changes = differs from it).
    pub saved: Scenario,
    /// The text it was opened from or last saved as: saving writes over it, keeping
    /// the file's comments and layout ([`Scenario::save_over`]). `None` for a new one.
    pub saved_text: Option<String>,
}

impl Document {
    fn new(
        scenario: Scenario,
        path: Option<PathBuf>,
        generation: u64,
    ) -> Result<Self, iaca::Invalid> {
        let world = World::new(&scenario)?;
        Ok(Self::with_world(scenario, path, generation, world))
    }

    /// A document over a world already built (by the loader thread).
    fn with_world(
        scenario: Scenario,
        path: Option<PathBuf>,
        generation: u64,
        world: World,
    ) -> Self {
        let world = Arc::new(world);
        Self {
            optimum_state: OptimumState::Computing,
            saved: scenario.clone(),
            saved_text: None,
            scenario,
            path,
            world,
            generation,
        }
    }

    /// An edited scenario and its world: the generation moves on and the optimum is
    /// computing again (the app starts its job).
    fn replace(&mut self, scenario: Scenario, world: Arc<World>) {
        self.set_optimum(OptimumState::Computing);
        self.scenario = scenario;
        self.world = world;
        self.generation += 1;
    }

    /// Whether the scenario differs from the file.
    pub fn dirty(&self) -> bool {
        self.scenario != self.saved
    }
}

impl Document {
    /// Take the optimum's state.
    fn set_optimum(&mut self, state: OptimumState) {
        self.optimum_state = state;
    }

    /// The exact optimum's nodes, when it is known.
    pub fn optimum(&self) -> Option<&[NodeId]> {
        match &self.optimum_state {
            OptimumState::Found { nodes, .. } => Some(nodes),
            _ => None,
        }
    }

    /// The exact optimum's length, when it is known.
    pub fn optimum_km(&self) -> Option<f64> {
        match self.optimum_state {
            OptimumState::Found { km, .. } => Some(km),
            _ => None,
        }
    }

    /// `Some(true)` the optimum was found, `Some(false)` the search proved that no path
    /// exists, `None` the optimum is not known (still computing, or the budget ran out).
    pub fn optimum_found(&self) -> Option<bool> {
        match self.optimum_state {
            OptimumState::Found { .. } => Some(true),
            OptimumState::NoPath => Some(false),
            OptimumState::Computing | OptimumState::Unknown => None,
        }
    }

    /// Whether the exact search for this world is still running.
    pub fn optimum_computing(&self) -> bool {
        self.optimum_state == OptimumState::Computing
    }
}

/// The overlays of one snapshot under the given layers, without ant markers: the
/// app's 3D view and the GIF recorder draw the same thing.
pub(crate) fn snapshot_overlays(
    world: &World,
    snap: &IterSnapshot,
    l: Layers,
    optimum: Option<&[NodeId]>,
) -> Overlays {
    let tours = |reached: bool| {
        if l.tours {
            snap.tours
                .iter()
                .filter(|t| t.reached == reached && t.nodes.len() >= 2)
                .map(|t| render::path_polyline(world, &t.nodes))
                .collect()
        } else {
            Vec::new()
        }
    };
    Overlays {
        pheromone: l
            .heatmap
            .then(|| normalized_pheromone(&snap.pheromone, world.goal()).0),
        tours: tours(true),
        dead_tours: tours(false),
        best: l
            .best
            .then(|| {
                snap.best
                    .as_ref()
                    .map(|b| render::path_polyline(world, &b.nodes))
            })
            .flatten(),
        optimal: l
            .optimum
            .then(|| optimum.map(|n| render::path_polyline(world, n)))
            .flatten(),
        ants: Vec::new(),
        dead_ants: Vec::new(),
    }
}

/// The app.
pub struct IacaApp {
    /// Persisted UI state.
    pub state: AppState,
    /// The open scenario.
    pub doc: Document,
    engine: EngineHandle,
    /// Local copy of the worker's timeline.
    history: Vec<Arc<IterSnapshot>>,
    run_id: u64,
    playing: bool,
    finished: bool,
    /// Parameters in force in the worker.
    engine_params: ColonyParams,
    last_change: ParamChange,
    /// Selected timeline entry (`None`: the latest).
    shown: Option<usize>,
    overlays: Arc<Overlays>,
    overlays_generation: u64,
    overlays_key: Option<OverlayKey>,
    anim: (u32, Instant),
    has_wgpu: bool,
    message: Option<Message>,
    top_texture: Option<(Option<OverlayKey>, egui::TextureHandle)>,
    commands: Vec<AppCommand>,
    /// Undo/redo of scenario edits.
    pub undo: History,
    /// The selected object.
    pub selection: Option<Selection>,
    /// The editing tool.
    pub tool: Tool,
    /// The action waiting for the unsaved-changes prompt.
    pending: Option<AppCommand>,
    /// The no-file-dialog fallback: a path field.
    path_prompt: Option<files::PathPrompt>,
    /// Why no file dialog can be shown ([`files::dialog_blocker`], read once at start).
    no_dialog: Option<String>,
    /// A file error to show in a window.
    error: Option<String>,
    /// Where the top view was last drawn (for picking and tests).
    pub top_tf: Option<topview::TopTransform>,
    /// Where the 3D view was last drawn.
    view3d_rect: Option<egui::Rect>,
    /// Where the tour-length plot was last drawn (tests).
    lengths_plot_rect: Option<egui::Rect>,
    title: String,
    allow_close: bool,
    /// The object drag under way.
    drag: Option<interact::Drag>,
    /// Where the context menu was opened, km.
    context_km: Option<[f64; 2]>,
    /// Presentation mode (not persisted).
    present: present::Presentation,
    /// GIF recording / image export under way.
    record: record::Recorder,
    /// The exact optimum's background jobs.
    optimum_jobs: OptimumJobs,
    /// The scenario being opened (its world builds off the UI thread).
    loader: LoadJobs,
    /// Tests wait for the loader in the next frame (a test about the wait itself turns it off).
    #[cfg(test)]
    pub wait_loads: bool,
}

/// What the overlays were built from.
#[derive(Debug, Clone, Copy, PartialEq)]
struct OverlayKey {
    run_id: u64,
    iteration: usize,
    layers: Layers,
    world_generation: u64,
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
        panels::style(&cc.egui_ctx);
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
        let has_wgpu = if let Some(rs) = cc.wgpu_render_state.as_ref() {
            render::install(rs, &doc.world);
            true
        } else {
            false
        };
        let ctx = cc.egui_ctx.clone();
        let spec = RunSpec {
            world: doc.world.clone(),
            variant: state.algorithm.variant(),
            params: doc.scenario.colony.clone(),
            seed: state.seed,
            pheromone: None,
        };
        let engine = EngineHandle::spawn(spec, Box::new(move || ctx.request_repaint()))
            .unwrap_or_else(|e| panic!("cannot start the colony thread: {e}"));
        engine.send(EngineCommand::SetSpeed(speed_of(&state)));
        let mut app = Self {
            engine_params: doc.scenario.colony.clone(),
            state,
            doc,
            engine,
            history: Vec::new(),
            run_id: u64::MAX,
            playing: false,
            finished: false,
            last_change: ParamChange::Unchanged,
            shown: None,
            overlays: Arc::new(Overlays::default()),
            overlays_generation: 0,
            overlays_key: None,
            anim: (0, Instant::now()),
            has_wgpu,
            message,
            top_texture: None,
            commands: Vec::new(),
            undo: History::default(),
            selection: None,
            tool: Tool::Select,
            pending: None,
            path_prompt: None,
            no_dialog: files::dialog_blocker(),
            error: None,
            top_tf: None,
            view3d_rect: None,
            lengths_plot_rect: None,
            title: String::new(),
            allow_close: false,
            drag: None,
            context_km: None,
            present: present::Presentation::default(),
            record: record::Recorder::default(),
            optimum_jobs: OptimumJobs::new(Some(cc.egui_ctx.clone())),
            loader: LoadJobs::new(Some(cc.egui_ctx.clone())),
            #[cfg(test)]
            wait_loads: true,
        };
        app.start_optimum();
        // Tests start from a settled document (the paper's optimum takes milliseconds);
        // the app itself never waits.
        #[cfg(test)]
        app.wait_optimum();
        app.pull();
        app
    }

    /// Push a command as a panel would (tests, `iaca bench-frames`).
    pub fn push(&mut self, cmd: AppCommand) {
        self.commands.push(cmd);
    }

    /// The message on the status line: its kind and text (tests).
    #[cfg(test)]
    pub fn message(&self) -> Option<(MessageKind, &str)> {
        self.message.as_ref().map(|m| (m.kind, m.text.as_str()))
    }

    /// The last full-screen state presentation mode asked of the window (tests).
    #[cfg(test)]
    pub fn fullscreen_requested(&self) -> Option<bool> {
        self.present.fullscreen_requested
    }

    /// The unsaved-changes prompt is showing.
    #[cfg(test)]
    pub fn prompting(&self) -> bool {
        self.pending.is_some()
    }

    /// Replace the scenario after an edit, undo or redo: rebuild the world and restart the
    /// colony, carrying the pheromone over when "keep pheromone" is on and the grid is the same.
    fn set_scenario(&mut self, scenario: Scenario, world: Option<World>) {
        let world = match world.map_or_else(|| World::new(&scenario), Ok) {
            Ok(w) => Arc::new(w),
            Err(e) => {
                self.message = Some(Message::edit_error(format!("edit refused: {e}")));
                return;
            }
        };
        let same_grid = world.nx() == self.doc.world.nx() && world.ny() == self.doc.world.ny();
        let carry = (self.state.keep_pheromone && same_grid)
            .then(|| self.history_latest_pheromone())
            .flatten();
        self.doc.replace(scenario, world);
        self.start_optimum();
        self.top_texture = None;
        let was_playing = self.playing;
        let mut spec = self.spec();
        spec.pheromone = carry;
        self.engine.send(EngineCommand::Reset(Box::new(spec)));
        if was_playing {
            self.engine.send(EngineCommand::Play);
        }
        self.shown = None;
    }

    fn fix_selection(&mut self, s: &Scenario) {
        self.selection = match self.selection {
            Some(Selection::Peak(i)) if i >= s.peaks.len() => None,
            Some(Selection::WindShear(i)) if i >= s.wind_shears.len() => None,
            other => other,
        };
    }

    fn history_latest_pheromone(&self) -> Option<Vec<f64>> {
        self.history
            .last()
            .map(|s| s.pheromone.iter().map(|&v| f64::from(v)).collect())
    }

    /// Run `cmd` now, or ask first when it would drop unsaved changes.
    fn guard(&mut self, cmd: AppCommand) -> bool {
        if self.doc.dirty() {
            self.pending = Some(cmd);
            false
        } else {
            true
        }
    }

    /// Wait for the worker to handle every command and for the exact optimum (bounded),
    /// and take their state (tests).
    #[cfg(test)]
    pub fn sync(&mut self) {
        self.engine.sync();
        self.wait_optimum();
        self.pull();
    }

    /// Wait (at most a minute) for the optimum of the current world (tests).
    #[cfg(test)]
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
        self.overlays_key = None;
        self.top_texture = None;
    }

    /// Copy what the worker published since the last frame.
    fn pull(&mut self) {
        let sh = self.engine.shared();
        if sh.run_id != self.run_id {
            self.run_id = sh.run_id;
            self.history.clear();
            self.shown = None;
        }
        if sh.history.len() > self.history.len() {
            let new = sh.history[self.history.len()..].to_vec();
            self.history.extend(new);
        }
        self.playing = sh.playing;
        self.finished = sh.finished;
        self.engine_params = sh.params.clone();
        self.last_change = sh.last_change;
    }

    /// The snapshot on screen.
    pub fn shown_snapshot(&self) -> Option<&Arc<IterSnapshot>> {
        match self.shown {
            Some(k) => self.history.get(k),
            None => self.history.last(),
        }
    }

    /// Iterations completed in the run.
    pub fn iterations_done(&self) -> u32 {
        self.history.last().map_or(0, |s| s.iteration)
    }

    /// Parameters the colony is running with.
    pub fn engine_params(&self) -> &ColonyParams {
        &self.engine_params
    }

    fn spec(&self) -> RunSpec {
        RunSpec {
            world: self.doc.world.clone(),
            variant: self.state.algorithm.variant(),
            params: self.doc.scenario.colony.clone(),
            seed: self.state.seed,
            pheromone: None,
        }
    }

    fn restart(&mut self) {
        self.engine
            .send(EngineCommand::Reset(Box::new(self.spec())));
        self.shown = None;
    }

    /// Save the document to `path` over the text it came from (comments and layout
    /// kept), or plainly when it has none; returns the text written.
    fn save_to(&self, path: &std::path::Path) -> Result<String, iaca::SaveError> {
        let s = &self.doc.scenario;
        match &self.doc.saved_text {
            Some(original) => s.save_over(path, original),
            None => s.save(path).map(|()| s.to_toml_string()),
        }
    }

    /// What is being opened, while its world builds.
    pub fn loading(&self) -> Option<&str> {
        self.loader.pending()
    }

    /// Take the scenario being opened once its world is built.
    fn poll_load(&mut self) {
        #[cfg(test)]
        let wait = self
            .wait_loads
            .then_some(std::time::Duration::from_secs(60));
        #[cfg(not(test))]
        let wait = None;
        let Some(loaded) = self.loader.poll(wait) else {
            return;
        };
        if self.doc.dirty() && loaded.result.is_ok() {
            // Edited while it loaded (the unsaved-changes prompt came before the load).
            self.message = Some(Message::new(
                MessageKind::Warning,
                "The scenario was edited while another one loaded: that one was not opened",
            ));
            return;
        }
        let loader::Loaded { path, result } = *loaded;
        match result {
            Ok((scenario, text, world)) => {
                let mut doc = Document::with_world(scenario, path, self.doc.generation + 1, world);
                doc.saved_text = text;
                if let Some(p) = &doc.path {
                    self.state.remember(p);
                }
                self.doc = doc;
                self.start_optimum();
                self.state.camera = None;
                self.top_texture = None;
                self.message = None;
                self.undo.clear();
                self.selection = None;
                self.restart();
            }
            Err(e) => {
                self.error = Some(format!(
                    "The scenario was not opened; the current one is unchanged.\n\n{e}"
                ))
            }
        }
    }

    /// Act on every command the panels pushed this frame.
    fn apply(&mut self, ctx: &egui::Context) {
        for cmd in std::mem::take(&mut self.commands) {
            let scrub_pause = matches!(
                (&cmd, &self.message),
                (
                    AppCommand::ShowIteration(Some(_)),
                    Some(Message {
                        topic: Topic::ScrubPause,
                        ..
                    })
                )
            );
            if cmd.clears_message() {
                self.message = None;
            }
            match cmd {
                AppCommand::Play => {
                    if self.finished {
                        self.restart();
                        self.message = Some(Message::new(
                            MessageKind::Info,
                            "The run had finished: a new run started",
                        ));
                    }
                    self.shown = None;
                    self.engine.send(EngineCommand::Play);
                }
                AppCommand::Pause => self.engine.send(EngineCommand::Pause),
                AppCommand::Step => {
                    self.shown = None;
                    self.engine.send(EngineCommand::Step(1));
                }
                AppCommand::RunToEnd => {
                    self.shown = None;
                    self.engine.send(EngineCommand::RunToEnd);
                }
                AppCommand::Reset => self.restart(),
                AppCommand::SetSpeed => self
                    .engine
                    .send(EngineCommand::SetSpeed(speed_of(&self.state))),
                AppCommand::SetParams(p) => {
                    if p.validate().is_ok() {
                        self.doc.scenario.colony = (*p).clone();
                        self.engine.send(EngineCommand::SetParams(p));
                    }
                }
                AppCommand::SetAlgorithm(a) => {
                    self.state.algorithm = a;
                    self.restart();
                }
                AppCommand::SetSeed(s) => {
                    self.state.seed = s;
                    self.restart();
                }
                AppCommand::ShowIteration(k) => {
                    self.shown = k.filter(|&k| k + 1 < self.history.len());
                    if let Some(k) = self.shown {
                        if self.playing || scrub_pause {
                            let it = self.history.get(k).map_or(k as u32, |s| s.iteration);
                            self.message = Some(Message {
                                topic: Topic::ScrubPause,
                                ..Message::new(
                                    MessageKind::Info,
                                    format!("Paused at iteration {it}"),
                                )
                            });
                        }
                        self.engine.send(EngineCommand::Pause);
                    }
                }
                AppCommand::CameraTopDown => {
                    // Fitted to the 3D pane's own size, so a narrow pane shows the whole map.
                    let vp = self
                        .view3d_rect
                        .map_or([1500.0, 1000.0], |r| [r.width(), r.height()]);
                    self.state.camera = Some(OrbitCamera::top_down_fitted(
                        &self.doc.world,
                        vp,
                        self.state.exaggeration,
                    ))
                }
                AppCommand::CameraReset => self.state.camera = None,
                AppCommand::Open(ref path) => {
                    if self.guard(cmd.clone()) {
                        let p = path.clone();
                        let what = path.file_name().map_or_else(
                            || path.display().to_string(),
                            |n| n.to_string_lossy().into_owned(),
                        );
                        self.loader.start(
                            what,
                            Some(path.clone()),
                            Box::new(move || {
                                Scenario::load_with_text(&p)
                                    .map(|(s, text)| (s, Some(text)))
                                    .map_err(|e| e.to_string())
                            }),
                        );
                    }
                }
                AppCommand::OpenBundled(name) => {
                    if self.guard(cmd.clone())
                        && let Some((_, text)) = BUNDLED.iter().find(|(n, _)| *n == name)
                    {
                        let text: &'static str = text;
                        self.loader.start(
                            format!("{name}.toml"),
                            None,
                            Box::new(move || {
                                Scenario::from_toml_str(text, &format!("{name}.toml"))
                                    .map(|s| (s, Some(text.to_owned())))
                                    .map_err(|e| e.to_string())
                            }),
                        );
                    }
                }
                AppCommand::OpenDialog => {
                    if self.guard(cmd.clone()) {
                        match files::pick_open(self.no_dialog.as_deref()) {
                            files::Picked::Path(p) => self.commands.push(AppCommand::Open(p)),
                            files::Picked::Cancelled => {}
                            files::Picked::Unavailable(why) => {
                                self.path_prompt =
                                    Some(files::PathPrompt::open(&why, self.doc.path.as_deref()));
                            }
                        }
                    }
                }
                AppCommand::New => {
                    if self.guard(cmd.clone()) {
                        self.loader.start(
                            "new scenario".into(),
                            None,
                            Box::new(|| Ok((files::new_scenario(), None))),
                        );
                    }
                }
                AppCommand::Save => match self.doc.path.clone() {
                    Some(p) => self.commands.push(AppCommand::SaveTo(p)),
                    None => self.commands.push(AppCommand::SaveAs),
                },
                AppCommand::SaveAs => {
                    match files::pick_save(
                        self.no_dialog.as_deref(),
                        self.doc.path.as_deref(),
                        &self.doc.scenario.name,
                    ) {
                        files::Picked::Path(p) => self.commands.push(AppCommand::SaveTo(p)),
                        files::Picked::Cancelled => self.pending = None,
                        files::Picked::Unavailable(why) => {
                            self.path_prompt = Some(files::PathPrompt::save(
                                &why,
                                self.doc.path.as_deref(),
                                &self.doc.scenario.name,
                            ));
                        }
                    }
                }
                AppCommand::SaveTo(path) => match self.save_to(&path) {
                    Ok(text) => {
                        self.doc.saved = self.doc.scenario.clone();
                        self.doc.saved_text = Some(text);
                        self.doc.path = Some(path.clone());
                        self.state.remember(&path);
                        self.message = Some(Message::new(
                            MessageKind::Info,
                            format!("saved {}", path.display()),
                        ));
                        if let Some(next) = self.pending.take() {
                            self.commands.push(next);
                        }
                    }
                    Err(e) => {
                        self.pending = None;
                        self.error =
                            Some(format!("Not saved; the previous file is intact.\n\n{e}"));
                    }
                },
                AppCommand::Quit => {
                    if self.guard(cmd.clone()) {
                        self.allow_close = true;
                        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                    }
                }
                AppCommand::Unsaved(choice) => {
                    let Some(next) = self.pending.take() else {
                        continue;
                    };
                    match choice {
                        UnsavedChoice::Cancel => {}
                        UnsavedChoice::Discard => {
                            self.doc.saved = self.doc.scenario.clone();
                            self.commands.push(next);
                        }
                        UnsavedChoice::Save => {
                            self.pending = Some(next);
                            self.commands.push(AppCommand::Save);
                        }
                    }
                }
                AppCommand::Edit(e) => match edit::apply_with_world(&self.doc.scenario, &e) {
                    Ok((next, world)) => {
                        match e {
                            Edit::AddPeak(_) => {
                                self.selection = Some(Selection::Peak(next.peaks.len() - 1))
                            }
                            Edit::AddWindShear(_) => {
                                self.selection =
                                    Some(Selection::WindShear(next.wind_shears.len() - 1));
                            }
                            Edit::Delete(_) => self.selection = None,
                            _ => {}
                        }
                        self.undo.record(self.doc.scenario.clone(), &next);
                        self.set_scenario(next, Some(world));
                    }
                    Err(err) => {
                        self.message = Some(Message::edit_error(format!("edit refused: {err}")))
                    }
                },
                AppCommand::BeginDrag => self.undo.begin_drag(&self.doc.scenario),
                AppCommand::EndDrag => self.undo.end_drag(&self.doc.scenario),
                AppCommand::Undo => {
                    if let Some(prev) = self.undo.undo(&self.doc.scenario) {
                        self.fix_selection(&prev);
                        self.set_scenario(prev, None);
                    }
                }
                AppCommand::Redo => {
                    if let Some(next) = self.undo.redo(&self.doc.scenario) {
                        self.fix_selection(&next);
                        self.set_scenario(next, None);
                    }
                }
                AppCommand::Select(sel) => self.selection = sel,
                AppCommand::Tell(m) => self.message = Some(m),
                AppCommand::Presentation(on) => present::set(self, ctx, on),
                AppCommand::AutoOrbit(on) => self.present.auto_orbit = on && self.present.on,
                AppCommand::Record(c) => record::apply(self, c),
            }
        }
    }

    /// Rebuild the renderer's overlays when what they show changed.
    fn refresh_overlays(&mut self) {
        let Some(snap) = self.shown_snapshot().cloned() else {
            return;
        };
        let key = OverlayKey {
            run_id: self.run_id,
            iteration: snap.iteration as usize,
            layers: self.state.layers,
            world_generation: self.doc.generation,
        };
        let animating =
            self.state.layers.animate_ants && self.state.layers.tours && snap.iteration > 0;
        if self.overlays_key == Some(key) && !animating {
            return;
        }
        if self.anim.0 != snap.iteration {
            self.anim = (snap.iteration, Instant::now());
        }
        let world = &self.doc.world;
        let l = self.state.layers;
        let (ants, dead_ants) = if animating {
            self.ant_positions(&snap)
        } else {
            (Vec::new(), Vec::new())
        };
        if self.overlays_key == Some(key)
            && ants == self.overlays.ants
            && dead_ants == self.overlays.dead_ants
        {
            return;
        }
        let mut overlays = snapshot_overlays(world, &snap, l, self.doc.optimum());
        overlays.ants = ants;
        overlays.dead_ants = dead_ants;
        self.overlays = Arc::new(overlays);
        self.overlays_generation += 1;
        self.overlays_key = Some(key);
    }

    /// Fraction of the current iteration's animation that has played (0..=1).
    fn anim_fraction(&self) -> f32 {
        let period = 1.0 / speed_of(&self.state).clamp(0.25, 30.0);
        (self.anim.1.elapsed().as_secs_f32() / period).min(1.0)
    }

    /// Where the ants are now: those on tours that reach the goal, and those that do not.
    fn ant_positions(&self, snap: &IterSnapshot) -> (Vec<[f32; 3]>, Vec<[f32; 3]>) {
        let t = self.anim_fraction();
        let world = &self.doc.world;
        snap.tours
            .iter()
            .filter(|tour| !tour.nodes.is_empty())
            .map(|tour| {
                let f = t * (tour.nodes.len() - 1) as f32;
                let k = (f.floor() as usize).min(tour.nodes.len() - 1);
                let a = render::path_polyline(world, &tour.nodes[k..(k + 2).min(tour.nodes.len())]);
                let s = f - k as f32;
                let at = match a.as_slice() {
                    [p, q] => [
                        p[0] + (q[0] - p[0]) * s,
                        p[1] + (q[1] - p[1]) * s,
                        p[2] + (q[2] - p[2]) * s,
                    ],
                    [p] => *p,
                    _ => [0.0; 3],
                };
                (tour.reached, at)
            })
            .fold(
                (Vec::new(), Vec::new()),
                |(mut ok, mut dead), (reached, at)| {
                    if reached {
                        ok.push(at)
                    } else {
                        dead.push(at)
                    }
                    (ok, dead)
                },
            )
    }
}

impl IacaApp {
    /// Window title as shown (with the unsaved mark).
    #[cfg(test)]
    pub fn title(&self) -> &str {
        &self.title
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        use egui::{Key, KeyboardShortcut, Modifiers};
        let typing = ctx.egui_wants_keyboard_input();
        let hit = |m: Modifiers, k: Key| {
            ctx.input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(m, k)))
        };
        if hit(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z) || hit(Modifiers::COMMAND, Key::Y) {
            self.commands.push(AppCommand::Redo);
        } else if hit(Modifiers::COMMAND, Key::Z) {
            self.commands.push(AppCommand::Undo);
        }
        if hit(Modifiers::COMMAND | Modifiers::SHIFT, Key::S) {
            self.commands.push(AppCommand::SaveAs);
        } else if hit(Modifiers::COMMAND, Key::S) {
            self.commands.push(AppCommand::Save);
        }
        if hit(Modifiers::COMMAND, Key::O) {
            self.commands.push(AppCommand::OpenDialog);
        }
        if hit(Modifiers::COMMAND, Key::N) {
            self.commands.push(AppCommand::New);
        }
        if !typing
            && ctx.input(|i| i.key_pressed(Key::Delete) || i.key_pressed(Key::Backspace))
            && let Some(sel @ (Selection::Peak(_) | Selection::WindShear(_))) = self.selection
        {
            self.commands.push(AppCommand::Edit(Edit::Delete(sel)));
        }
        if !typing && ctx.input(|i| i.key_pressed(Key::Escape)) {
            self.tool = Tool::Select;
            self.selection = None;
        }
    }
}

/// Iterations per second the worker runs at.
fn speed_of(state: &AppState) -> f32 {
    if state.max_speed {
        f32::INFINITY
    } else {
        state.speed_ips.max(0.1)
    }
}

impl eframe::App for IacaApp {
    fn logic(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
        self.pull();
        self.poll_load();
        self.poll_optimum();
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        });
        for path in dropped {
            self.commands.push(AppCommand::Open(path));
        }
        // New iterations wake the UI from the worker; only the ant animation needs frames in between.
        if self.state.layers.animate_ants && self.state.layers.tours && self.anim_fraction() < 1.0 {
            ctx.request_repaint();
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        present::shortcuts(self, &ctx);
        self.shortcuts(&ctx);
        if ctx.input(|i| i.viewport().close_requested()) && !self.allow_close && self.doc.dirty() {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.pending = Some(AppCommand::Quit);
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
        if self.present.on {
            self.refresh_overlays();
            present::ui(self, ui);
            files::windows(self, &ctx);
            self.apply(&ctx);
            self.poll_load();
            return;
        }
        panels::menu_bar(self, ui);
        panels::bottom_bar(self, ui);
        panels::controls(self, ui);
        if self.state.show_plots {
            panels::plots(self, ui);
        }
        self.refresh_overlays();
        egui::CentralPanel::default()
            .frame(egui::Frame::new().fill(ui.visuals().extreme_bg_color))
            .show(ui, |ui| {
                let rect = ui.available_rect_before_wrap();
                match self.state.view_mode {
                    ViewMode::ThreeD => view3d::view3d_ui(self, ui, rect),
                    ViewMode::Top => topview::top_view_ui(self, ui, rect),
                    ViewMode::Split => {
                        let (left, right) = rect.split_left_right_at_fraction(0.58);
                        view3d::view3d_ui(self, ui, left.shrink2(egui::vec2(0.0, 0.0)));
                        topview::top_view_ui(self, ui, right.shrink(4.0));
                    }
                }
            });
        files::windows(self, &ctx);
        self.apply(&ctx);
        self.poll_load();
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, APP_KEY, &self.state);
    }
}
