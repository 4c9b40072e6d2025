//! What the UI can ask for: [`AppCommand`], by concern, and the [`CommandSink`] that
//! panels and views push into. It imports only the leaf modules its payloads come from
//! (edit, edit_state, state, rival's choice, experiments' setup, message), never a
//! module that pushes commands.
//!
//! Panels and views never write app state: they read it (`&IacaApp`) and push commands
//! into a `&mut CommandSink`; [`super::IacaApp::apply`] drains the sink in the same frame
//! (follow-up commands included, see [`MAX_PASSES`]).

use std::path::PathBuf;

use iaca::geo::GeoRef;

use iaca::ColonyParams;

use super::edit::{Drag, Edit, Selection};
use super::edit_state::Tool;
use super::experiments::setup::ExperimentCommand;
use super::message::Message;
use super::rival::RivalChoice;
use super::state::{AlgorithmChoice, Layers, TopZoom, ViewMode};
use iaca_render::OrbitCamera;

/// Passes over the queue in one frame: commands that handlers push (follow-ups, e.g.
/// Save → SaveTo) run in the next pass of the same frame; what is left after this many
/// passes waits for the next frame (no chain of follow-ups is that long).
pub const MAX_PASSES: usize = 16;

/// Everything the UI can ask for, by concern; applied after the panels have run, in the
/// same frame. Each concern has its handler, whose match says for every command whether
/// it makes the status line's message stale.
#[derive(Debug, Clone, PartialEq)]
pub enum AppCommand {
    /// The colony run and the side-by-side rival (see [`RunCommand`]).
    Run(RunCommand),
    /// What shows and how: the view, the panels, the layers, the camera, the status line
    /// (see [`ViewCommand`]).
    View(ViewCommand),
    /// Files and the document: open, new, save, the prompts, quit (see [`FileCommand`]).
    File(FileCommand),
    /// Editing the scenario: edits, drags, undo/redo, the selection, the tool (see
    /// [`EditCommand`]).
    Edit(EditCommand),
    /// Presentation mode (see [`PresentCommand`]).
    Present(PresentCommand),
    /// Record GIF… / Export image… (the `record` module).
    Record(RecordCommand),
    /// The Experiments workspace (see [`super::experiments`]).
    Experiment(ExperimentCommand),
    /// Export path… / Scenario properties… (the `export` module).
    Export(ExportCommand),
}

/// The colony run: playback, parameters, algorithm, seed, the timeline, and the
/// side-by-side rival that runs in lockstep with it.
#[derive(Debug, Clone, PartialEq)]
pub enum RunCommand {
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
    /// Playback speed: iterations per second, or as fast as possible.
    SetSpeed(Speed),
    /// Colony parameters edited on the sliders.
    SetParams(Box<ColonyParams>),
    /// Algorithm changed (restarts).
    SetAlgorithm(AlgorithmChoice),
    /// Seed changed (restarts).
    SetSeed(u64),
    /// Show iteration `k` of the timeline (`None`: follow the latest).
    ShowIteration(Option<usize>),
    /// Side by side on or off: a second colony (the rival) in lockstep with this one.
    SetSideBySide(bool),
    /// What the side-by-side rival runs (restarts it in step with the colony).
    SetRival(RivalChoice),
    /// Keep the current parameters and algorithm as the rival's pinned set.
    PinParameters,
}

/// What shows and how: the central view, the panels, the layers, the 3D camera, and the
/// status line's message.
#[derive(Debug, Clone, PartialEq)]
pub enum ViewCommand {
    /// Which view fills the central area.
    SetViewMode(ViewMode),
    /// Show or hide the plots panel.
    SetPlotsPanel(Shown),
    /// Open or close the "How it works" paragraph.
    SetHelp(Shown),
    /// What is drawn over the terrain.
    SetLayers(Layers),
    /// Vertical exaggeration of the 3D view.
    SetExaggeration(f32),
    /// The 3D camera as the view's orbit, pan, zoom or Fit left it (`None`: the default).
    SetCamera(Option<OrbitCamera>),
    /// The top view's zoom and pan as the wheel or a drag left them (`None`: fitted).
    SetTopZoom(Option<TopZoom>),
    /// 3D camera presets.
    CameraTopDown,
    /// 3D camera back to the default.
    CameraReset,
    /// 3D camera from a side, or from the start towards the goal.
    CameraPreset(crate::camera_presets::CameraPreset),
    /// The 3D camera follows the best path (`true`), or stops where it is.
    FollowPath(bool),
    /// Fly (`true`: from the start; over drifting cells, planned first), or end the
    /// flight.
    Fly(bool),
    /// Over drifting cells, replan in flight (`true`) or fly the first plan as it is.
    SetFlyReplan(bool),
    /// Move the flight's clock to this time, s (the timeline dragged).
    SeekFlight(f64),
    /// The chase camera follows the flying aircraft (`true`), or stays where it is.
    SetFlyChase(bool),
    /// Flight time per second of wall-clock time while flying (×10 to ×600).
    SetFlyTimeScale(f32),
    /// Show a message (a panel found something to say, e.g. an invalid field).
    Tell(Message),
}

/// Files and the document: opening, a new scenario, saving, the path field and error
/// window, the unsaved-changes prompt, quitting.
#[derive(Debug, Clone, PartialEq)]
pub enum FileCommand {
    /// Open a scenario file.
    Open(PathBuf),
    /// Ask for a DEM to import (dialog, or a path field without one).
    ImportDemDialog,
    /// A new scenario over this DEM (`iaca::dem_import::suggest`), as *New*
    /// does (the unsaved-changes prompt first).
    ImportDem(PathBuf),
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
    /// The text typed in the path field (where no file dialog can be shown).
    PathPromptText(String),
    /// Close the path field.
    ClosePathPrompt,
    /// Close the file-error window.
    DismissError,
    /// Close the window.
    Quit,
    /// Answer to the unsaved-changes prompt.
    Unsaved(UnsavedChoice),
}

/// Editing the scenario: edits, drags, undo/redo, the selection, the context menu, the
/// editing tool and what an edit does to the pheromone.
#[derive(Debug, Clone, PartialEq)]
pub enum EditCommand {
    /// An edit of the scenario (one undo step, or part of the drag under way).
    Apply(Edit),
    /// A drag begins (an inspector field, a wheel gesture): its edits become one undo step.
    BeginDrag,
    /// The drag ended.
    EndDrag,
    /// The pointer grabbed an object: select it, and its drag begins ([`EditCommand::BeginDrag`]).
    Grab(Drag),
    /// The pointer let the object go: the drag ends ([`EditCommand::EndDrag`]).
    Release,
    /// The context menu opened at a ground point (km; `None`: over no ground), over
    /// `selection` (selected when there is a ground point).
    ContextMenu {
        /// Where it opened, km.
        at_km: Option<[f64; 2]>,
        /// The object under it.
        selection: Option<Selection>,
    },
    /// Undo the last edit.
    Undo,
    /// Redo the last undone edit.
    Redo,
    /// Select an object alone (or nothing).
    Select(Option<Selection>),
    /// Shift/Ctrl+click: add a peak or a wind-shear area to the selection, or take it out.
    ToggleSelect(Selection),
    /// Select these objects, the first the primary one.
    SelectAll(Vec<Selection>),
    /// The editing tool of the views.
    SetTool(Tool),
    /// Esc: back to the Select tool, nothing selected.
    CancelTool,
    /// After an edit, go on from the current pheromone (or restart from τ0).
    SetKeepPheromone(Pheromone),
}

/// Presentation mode: full screen, panels hidden, the 3D view orbiting on its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PresentCommand {
    /// Enter (`true`) or leave presentation mode.
    SetOn(bool),
    /// Turn the auto-orbit on or off.
    SetAutoOrbit(bool),
}

/// What a command does to the status line's message; every arm of the handlers says it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stale {
    /// An action of the user: the last message no longer applies.
    Clears,
    /// A view choice (layers, camera, tool, windows): the message stays.
    Keeps,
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

/// What File → Record GIF… / Export image… asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum RecordCommand {
    /// Show the recording window (size, pace and iterations of the GIF).
    RecordWindow,
    /// The recording window's fields as typed.
    RecordFields(GifFields),
    /// Close the recording window.
    CloseRecord,
    /// Ask where to write a GIF of these settings (dialog, or a path field without one).
    RecordDialog(GifSettings),
    /// Record the run's iterations these settings name into this GIF.
    RecordTo(PathBuf, GifSettings),
    /// Ask where to write a GIF of the flight over drifting cells (the settings' size
    /// and pace; the iterations are not used).
    FlightDialog(GifSettings),
    /// Record the flight over drifting cells, take-off to landing at the flight's time
    /// scale, into this GIF.
    FlightTo(PathBuf, GifSettings),
    /// Show the export window (size fields).
    ExportWindow,
    /// Ask where to write the PNG of this size.
    ExportDialog([u32; 2]),
    /// Write the 3D view at this size into this PNG.
    ExportTo(PathBuf, [u32; 2]),
    /// Stop the recording under way.
    Cancel,
    /// The text typed in the path field.
    PromptText(String),
    /// Close the path field.
    ClosePrompt,
    /// The export window's fields as typed.
    ExportFields {
        /// Width, px, as typed.
        width: String,
        /// Height, px, as typed.
        height: String,
    },
    /// Close the export window.
    CloseExport,
}

/// What a GIF recording writes: its size, pace and the iterations it shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GifSettings {
    /// Frame width and height, px.
    pub size_px: [u32; 2],
    /// Frames per second.
    pub fps: u32,
    /// The first and last iteration recorded (both included).
    pub iterations: [u32; 2],
}

impl GifSettings {
    /// The delay between frames, ms: the GIF keeps hundredths of a second, so the
    /// nearest multiple of 10 ms to `1000 / fps`.
    pub fn frame_ms(&self) -> u32 {
        let fps = self.fps.max(1);
        10 * ((100 + fps / 2) / fps).max(1)
    }
}

/// The recording window's fields, as typed.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct GifFields {
    /// Frame width, px.
    pub width: String,
    /// Frame height, px.
    pub height: String,
    /// Frames per second.
    pub fps: String,
    /// The first iteration recorded.
    pub from: String,
    /// The last iteration recorded.
    pub to: String,
}

/// What File → Export path… / Scenario properties… ask for.
#[derive(Clone, Debug, PartialEq)]
pub enum ExportCommand {
    /// Ask where to export the path (a dialog with one filter per format, or a path field).
    Dialog,
    /// Export the path shown to this file (the format from its extension).
    To(PathBuf),
    /// The text typed in the path field.
    PromptText(String),
    /// Close the path field.
    ClosePrompt,
    /// Open the scenario properties window on the scenario's geo reference.
    Properties,
    /// The properties window's fields as typed.
    PropertiesFields(GeoFields),
    /// Close the properties window.
    CloseProperties,
    /// Set (or, `None`, remove) the scenario's geo reference.
    SetGeo(Option<GeoRef>),
}

/// The properties window's fields, as typed.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct GeoFields {
    /// Latitude, degrees.
    pub lat: String,
    /// Longitude, degrees.
    pub lon: String,
    /// Altitude AMSL of z = 0, metres.
    pub amsl: String,
}

/// Playback speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    /// This many iterations per second.
    IterationsPerSecond(f32),
    /// As fast as the colony runs, keeping the set rate for later.
    Max {
        /// The rate the slider keeps, iterations per second.
        kept_ips: f32,
    },
}

/// Whether a panel or paragraph shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shown {
    /// It shows.
    Open,
    /// It is hidden.
    Closed,
}

impl Shown {
    /// `Open` when `open`.
    pub fn from_open(open: bool) -> Self {
        if open { Self::Open } else { Self::Closed }
    }
}

/// What an edit does to the pheromone.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pheromone {
    /// The new run goes on from the current pheromone (same grid only).
    Keep,
    /// The new run starts from τ0.
    Restart,
}

/// The queue panels and views push commands into; the app drains it in the frame.
#[derive(Debug, Default)]
pub struct CommandSink {
    queue: Vec<AppCommand>,
}

impl CommandSink {
    /// Ask for `cmd` after what was asked before.
    pub fn push(&mut self, cmd: AppCommand) {
        self.queue.push(cmd);
    }

    /// Ask for `cmd` before anything else asked so far (e.g. closing a wheel gesture's
    /// undo step before the click that ended it).
    pub fn push_first(&mut self, cmd: AppCommand) {
        self.queue.insert(0, cmd);
    }

    /// Take what was asked, oldest first, leaving the sink empty.
    pub fn take(&mut self) -> Vec<AppCommand> {
        std::mem::take(&mut self.queue)
    }

    /// Whether nothing is waiting.
    pub fn is_empty(&self) -> bool {
        self.queue.is_empty()
    }

    /// What is waiting, oldest first.
    pub fn pending(&self) -> &[AppCommand] {
        &self.queue
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sink_keeps_order_and_push_first_goes_first() {
        let mut sink = CommandSink::default();
        sink.push(AppCommand::Run(RunCommand::Play));
        sink.push(AppCommand::Run(RunCommand::Step));
        sink.push_first(AppCommand::Edit(EditCommand::EndDrag));
        assert_eq!(
            sink.pending(),
            [
                AppCommand::Edit(EditCommand::EndDrag),
                AppCommand::Run(RunCommand::Play),
                AppCommand::Run(RunCommand::Step)
            ]
        );
        assert_eq!(sink.take().len(), 3);
        assert!(sink.is_empty());
    }
}
