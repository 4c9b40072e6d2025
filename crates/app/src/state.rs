//! UI state that survives restarts (eframe persistence): view choices, camera,
//! playback speed, algorithm and seed, recent files. Engine state is not here.

use std::path::PathBuf;

use iaca::Variant;
use serde::{Deserialize, Serialize};

use iaca_render::OrbitCamera;

/// Which view fills the central area.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ViewMode {
    /// The GPU 3D view.
    ThreeD,
    /// The 2D top view.
    Top,
    /// Both, side by side.
    Split,
}

/// The algorithm picked in the UI: one of the engine's colony variants, whose table
/// gives the menu ([`Variant::ALL`], in its order), the labels ([`Variant::label`],
/// [`Variant::short_label`]) and the persisted name (the variant's).
pub type AlgorithmChoice = Variant;

/// What is drawn on top of the terrain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Layers {
    /// Pheromone heatmap.
    pub heatmap: bool,
    /// Wind-shear cylinders.
    pub cylinders: bool,
    /// Blocked nodes in red.
    pub blocked: bool,
    /// This iteration's ant tours.
    pub tours: bool,
    /// The best path so far.
    pub best: bool,
    /// The exact optimum.
    pub optimum: bool,
    /// Ants moving along their tours.
    pub animate_ants: bool,
    /// The previous run's best path, faint, after a parameter, algorithm or seed change.
    pub ghost: bool,
    /// The flyable track of the best path (legs joined by arcs of the minimum turn
    /// radius, at the altitudes the aircraft can climb and dive to).
    pub track: bool,
}

impl Default for Layers {
    fn default() -> Self {
        Self {
            heatmap: true,
            cylinders: true,
            blocked: true,
            tours: true,
            best: true,
            optimum: false,
            animate_ants: true,
            ghost: true,
            track: true,
        }
    }
}

/// The top view zoomed in and panned: how much larger than the fitted map, and which
/// ground point sits at the pane's centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopZoom {
    /// Scale over the fitted view (1: fitted), in `[1, MAX_TOP_ZOOM]`.
    pub factor: f32,
    /// The ground point at the pane's centre, km (always on the map).
    pub center_km: [f64; 2],
}

/// The top view's largest zoom over the fitted map.
pub const MAX_TOP_ZOOM: f32 = 64.0;

impl TopZoom {
    /// Held to its ranges on a map of `extent_km`: the factor in `[1, MAX_TOP_ZOOM]`, the
    /// centre on the map (so the map can never leave the pane).
    #[must_use]
    pub fn clamped(self, extent_km: [f64; 2]) -> Self {
        Self {
            factor: self.factor.clamp(1.0, MAX_TOP_ZOOM),
            center_km: [0, 1].map(|a| self.center_km[a].clamp(0.0, extent_km[a])),
        }
    }
}

/// Persisted UI state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AppState {
    /// Algorithm of new runs.
    pub algorithm: AlgorithmChoice,
    /// Seed of new runs.
    pub seed: u64,
    /// Iterations per second while playing.
    pub speed_ips: f32,
    /// Ignore `speed_ips` and run as fast as possible.
    pub max_speed: bool,
    /// Central view.
    pub view_mode: ViewMode,
    /// 3D camera (None: the default for the scenario). Not kept between launches: the
    /// next launch may open another scenario, for which this view would be wrong.
    #[serde(skip)]
    pub camera: Option<OrbitCamera>,
    /// The top view's zoom and pan, one for both panes side by side (None: the map
    /// fitted to its pane). Not kept between launches, as the camera.
    #[serde(skip)]
    pub top_zoom: Option<TopZoom>,
    /// Vertical exaggeration of the 3D view.
    pub exaggeration: f32,
    /// Overlay toggles.
    pub layers: Layers,
    /// Show the plots panel.
    pub show_plots: bool,
    /// Most recent first.
    pub recent_files: Vec<PathBuf>,
    /// After an edit, go on from the current pheromone instead of restarting from τ0.
    pub keep_pheromone: bool,
    /// The "How it works" paragraph is open.
    pub show_help: bool,
    /// *Fly*: flight time per second of wall-clock time (×10 to ×600).
    pub fly_time_scale: f32,
    /// *Fly*: the chase camera follows the aircraft (presentation mode always chases).
    pub fly_chase: bool,
    /// *Fly* over drifting wind-shear cells: replan in flight (`false`: the first plan
    /// is flown as it is, the baseline).
    pub fly_replan: bool,
}

/// Recent files kept.
pub const MAX_RECENT: usize = 10;

impl AppState {
    /// Put `path` first in the recent files (once), keeping at most `MAX_RECENT` = 10.
    pub fn remember(&mut self, path: &std::path::Path) {
        self.recent_files.retain(|r| r != path);
        self.recent_files.insert(0, path.to_path_buf());
        self.recent_files.truncate(MAX_RECENT);
    }
}

impl Default for AppState {
    fn default() -> Self {
        Self {
            algorithm: AlgorithmChoice::Iaca,
            seed: 1,
            speed_ips: 4.0,
            max_speed: false,
            view_mode: ViewMode::Split,
            camera: None,
            top_zoom: None,
            exaggeration: 8.0,
            layers: Layers::default(),
            show_plots: true,
            recent_files: Vec::new(),
            keep_pheromone: false,
            show_help: true,
            fly_time_scale: crate::fly::DEFAULT_TIME_SCALE,
            fly_chase: false,
            fly_replan: true,
        }
    }
}
