//! GPU renderer of the 3D view (wgpu): terrain, wind-shear cylinders, pheromone heatmap, paths.
//!
//! * [`SceneRenderer`] draws a [`World`] plus per-iteration [`Overlays`] seen by an
//!   [`OrbitCamera`] into its own offscreen `Rgba8Unorm` + `Depth32Float` target (4× MSAA
//!   on GPUs; on a software rasteriser none, at 70 % resolution: [`Quality`]).
//! * [`install`] / [`paint_view`]: the egui integration (offscreen render in `prepare()`,
//!   blit in `paint()`), usable in eframe and egui_kittest alike; [`fill`] and
//!   [`picture`]: solid fills and CPU-made pictures in egui's pass, which a
//!   software rasteriser draws far more cheaply than egui's own shapes.
//! * [`headless_device`] / [`render_image`]: the same renderer without a window
//!   (`iaca render`, the tests).
//!
//! Colours are gamma-encoded bytes (egui's convention). Coordinates are km: x east,
//! y north, z up; the vertical exaggeration only scales z when drawing.

pub mod annotate;
mod camera;
mod egui_view;
mod fill;
pub mod gif;
mod headless;
pub mod heat;
mod mesh;
mod picture;
mod scene;
#[cfg(test)]
pub(crate) mod tests;

use iaca::{Colony, NodeId, World};

pub use camera::OrbitCamera;
pub use egui_view::{FrameInput, install, install_with_quality, installed_quality, paint_view};
pub use fill::fill;
pub use headless::{
    HeadlessGpu, commit_png, headless_device, render_image, render_image_on, render_scene_on,
    save_png, shared_headless_device,
};
pub use heat::HeatScale;
pub use mesh::marker_head_km;
pub use picture::picture;
pub use scene::{Quality, SceneRenderer};

/// The named colours of what both views draw (the 3D overlays of [`SceneRenderer`],
/// the top view and the legend), so that each thing has one colour everywhere.
/// Gamma-encoded sRGB bytes, opaque; each view sets its own translucency.
pub mod palette {
    use egui::Color32;

    /// The best path so far (a thick line over a dark halo). The plots use the same.
    pub const BEST: Color32 = Color32::from_rgb(80, 220, 255);
    /// The exact optimum (a dashed line). The plots use the same.
    pub const OPTIMUM: Color32 = Color32::from_rgb(120, 255, 160);
    /// This iteration's tours of the ants that reached the goal (thin, translucent).
    pub const TOUR: Color32 = Color32::from_rgb(205, 225, 255);
    /// Ants that did not reach the goal: their tours and their markers.
    pub const DEAD_ANT: Color32 = Color32::from_rgb(255, 110, 110);
    /// Ants on their way (markers).
    pub const ANT: Color32 = Color32::from_rgb(255, 240, 120);
    /// The selected object's outline and its resize handle.
    pub const SELECTION: Color32 = Color32::from_rgb(225, 110, 255);
    /// The dark halo under the best path.
    pub const HALO: Color32 = Color32::from_rgb(5, 8, 13);
    /// The side-by-side run's best path (the rival colony: another algorithm or a
    /// pinned parameter set). The plots use the same.
    pub const RIVAL: Color32 = Color32::from_rgb(255, 150, 40);
    /// The previous run's best path, kept as a faint ghost after a parameter change.
    pub const GHOST: Color32 = Color32::from_rgb(200, 200, 215);
    /// The flyable track of the best path (a thin line: legs joined by arcs of the
    /// minimum turn radius, at the track's altitude).
    pub const TRACK: Color32 = Color32::from_rgb(250, 250, 240);
    /// The flyable track where it cannot be flown (a turn tightened below the minimum
    /// radius, or a check that fails).
    pub const TRACK_WARNING: Color32 = Color32::from_rgb(255, 60, 90);
    /// The aircraft flying the track (an arrowhead pointing along its heading).
    pub const AIRCRAFT: Color32 = Color32::from_rgb(255, 70, 200);
    /// The flown track where it was inside a wind-shear cell (a thick line).
    pub const INTRUSION: Color32 = Color32::from_rgb(255, 40, 40);
    /// A drifting wind-shear cell's velocity arrow.
    pub const DRIFT: Color32 = Color32::from_rgb(150, 205, 255);

    /// `c` as the renderer's `[r, g, b, a]` in 0..=1 (gamma-encoded, as egui's), with `alpha`.
    pub fn rgba(c: Color32, alpha: f32) -> [f32; 4] {
        let [r, g, b, _] = c.to_array();
        [
            f32::from(r) / 255.0,
            f32::from(g) / 255.0,
            f32::from(b) / 255.0,
            alpha,
        ]
    }

    /// `c` as `[r, g, b]` bytes.
    pub const fn rgb(c: Color32) -> [u8; 3] {
        let [r, g, b, _] = c.to_array();
        [r, g, b]
    }
}

/// Flat colour of the goal pillar (sRGB).
pub const GOAL_COLOR: [u8; 3] = [255, 196, 0];
/// Flat colour of the start pillar (sRGB).
pub const START_COLOR: [u8; 3] = [40, 230, 110];

/// What changes per iteration; every position in km (x, y, z = flight altitude).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overlays {
    /// Per node (`j·nx + i`, length nx·ny), the heat intensity 0..=1 of its τ on the
    /// run's [`HeatScale`]; `None` = heatmap off.
    pub pheromone: Option<Vec<f32>>,
    /// This iteration's tours of the ants that reached the goal (thin translucent
    /// lines, [`palette::TOUR`]).
    pub tours: Vec<Vec<[f32; 3]>>,
    /// This iteration's tours of the ants that did not ([`palette::DEAD_ANT`]).
    pub dead_tours: Vec<Vec<[f32; 3]>>,
    /// The best path so far (thick line, [`palette::BEST`]).
    pub best: Option<Vec<[f32; 3]>>,
    /// The exact optimum (dashed, [`palette::OPTIMUM`]).
    pub optimal: Option<Vec<[f32; 3]>>,
    /// The side-by-side run's best path so far (thick line, [`palette::RIVAL`]).
    pub rival_best: Option<Vec<[f32; 3]>>,
    /// The previous run's best path (thin translucent line, [`palette::GHOST`]).
    pub ghost: Option<Vec<[f32; 3]>>,
    /// The flyable track of the best path ([`track_polyline`]: thin line,
    /// [`palette::TRACK`], or [`palette::TRACK_WARNING`] with `track_warning`).
    pub track: Option<Vec<[f32; 3]>>,
    /// The track cannot be flown: draw it in [`palette::TRACK_WARNING`].
    pub track_warning: bool,
    /// Positions of the ants on tours that reach the goal (small markers, [`palette::ANT`]).
    pub ants: Vec<[f32; 3]>,
    /// Positions of the ants on tours that do not ([`palette::DEAD_ANT`]).
    pub dead_ants: Vec<[f32; 3]>,
    /// The best path's colour (`None`: [`palette::BEST`]); side by side, the algorithm's.
    pub best_rgb: Option<[u8; 3]>,
    /// The side-by-side run's colour (`None`: [`palette::RIVAL`]).
    pub rival_rgb: Option<[u8; 3]>,
    /// The aircraft flying the track (an arrowhead, [`palette::AIRCRAFT`]); `None`: no
    /// flight is shown.
    pub aircraft: Option<AircraftMarker>,
    /// Where the wind-shear cylinders are drawn, km, one centre per cylinder in the
    /// scenario's order (a flight with drifting cells: their positions at its moment);
    /// `None`: at the scenario's centres.
    pub wind_shear_centers_km: Option<Vec<[f32; 2]>>,
    /// Plans given up in flight, from where each replan was made (thin translucent lines,
    /// [`palette::GHOST`]).
    pub abandoned: Vec<Vec<[f32; 3]>>,
    /// The parts of the flown track inside a wind-shear cell at that time (thick,
    /// [`palette::INTRUSION`]).
    pub intrusions: Vec<Vec<[f32; 3]>>,
}

impl Overlays {
    /// Where wind-shear cylinder `i` (its own centre `own_km`) is drawn, km: at the
    /// flight's centre for it ([`Overlays::wind_shear_centers_km`]), else at its own.
    pub fn wind_shear_center_km(&self, i: usize, own_km: [f64; 2]) -> [f64; 2] {
        self.wind_shear_centers_km
            .as_ref()
            .and_then(|c| c.get(i))
            .map_or(own_km, |c| c.map(f64::from))
    }
}

/// Where the aircraft flying the track is and where it points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AircraftMarker {
    /// Its position, km (x east, y north, z the flight altitude).
    pub position_km: [f32; 3],
    /// Its direction of travel, counter-clockwise from east (+x), rad.
    pub heading_rad: f32,
}

/// The aircraft glyph's outline, km: nose, right wing tip, tail notch, left wing tip
/// (horizontal, at the aircraft's altitude), `length_km` from nose to wing tips,
/// centred on the aircraft and pointing along its heading.
pub fn aircraft_outline_km(aircraft: &AircraftMarker, length_km: f32) -> [[f32; 3]; 4] {
    let [x, y, z] = aircraft.position_km;
    let (s, c) = aircraft.heading_rad.sin_cos();
    // In the aircraft's frame: forward u, left v.
    let at = |u: f32, v: f32| [x + u * c - v * s, y + u * s + v * c, z];
    let l = length_km;
    [
        at(0.6 * l, 0.0),
        at(-0.4 * l, -0.45 * l),
        at(-0.15 * l, 0.0),
        at(-0.4 * l, 0.45 * l),
    ]
}

/// The aircraft glyph's length in a world whose larger side is `side_km`: large enough
/// to read over the whole map, small beside the track's turns.
pub fn aircraft_length_km(side_km: f32) -> f32 {
    0.08 * side_km
}

/// How the view is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewSettings {
    /// Vertical exaggeration of z, 1..=20.
    pub vertical_exaggeration: f32,
    /// Draw the wind-shear cylinders.
    pub show_cylinders: bool,
    /// Tint blocked nodes and above-ceiling terrain red.
    pub show_blocked: bool,
}

impl Default for ViewSettings {
    fn default() -> Self {
        Self {
            vertical_exaggeration: 8.0,
            show_cylinders: true,
            show_blocked: true,
        }
    }
}

/// A node path as a polyline at flight altitude, km.
pub fn path_polyline(world: &World, nodes: &[NodeId]) -> Vec<[f32; 3]> {
    nodes
        .iter()
        .map(|&n| {
            let [x, y] = world.node_pos_km(n);
            [x as f32, y as f32, world.altitude_km(n) as f32]
        })
        .collect()
}

/// The most points a drawn track keeps ([`track_polyline`]): its overlay is rebuilt
/// every frame while the ants move, so it stays small.
pub const TRACK_MAX_POINTS: usize = 600;

/// The samples of a flyable track that are drawn: every `k`-th (the smallest `k` that
/// keeps at most [`TRACK_MAX_POINTS`]) and the last one.
pub fn track_drawn_samples(track: &iaca::track::Track) -> Vec<&iaca::track::TrackSample> {
    let n = track.samples.len();
    if n == 0 {
        return Vec::new();
    }
    let step = (n - 1).div_ceil(TRACK_MAX_POINTS - 1).max(1);
    let mut out: Vec<_> = track.samples.iter().step_by(step).collect();
    if !(n - 1).is_multiple_of(step) {
        out.push(&track.samples[n - 1]);
    }
    out
}

/// A flyable track's drawn samples ([`track_drawn_samples`]) as a polyline, km.
pub fn track_polyline(track: &iaca::track::Track) -> Vec<[f32; 3]> {
    track_drawn_samples(track)
        .into_iter()
        .map(|s| [s.x_km as f32, s.y_km as f32, s.z_km as f32])
        .collect()
}

/// Overlays of a colony's current state: τ as intensities on the run's fixed
/// [`HeatScale`], this iteration's tours (split by whether they reached the goal), the
/// best path and optionally the exact optimum.
/// `ants` and `dead_ants` stay empty (the app animates them along the tours).
pub fn overlays_from_colony(colony: &Colony, optimal: Option<&[NodeId]>) -> Overlays {
    let world = colony.world();
    let tau: Vec<f32> = colony.pheromone().into_iter().map(|t| t as f32).collect();
    Overlays {
        pheromone: Some(HeatScale::of(colony).intensities(&tau)),
        tours: colony
            .tours()
            .filter(|t| t.reached && t.nodes.len() >= 2)
            .map(|t| path_polyline(world, t.nodes))
            .collect(),
        dead_tours: colony
            .tours()
            .filter(|t| !t.reached && t.nodes.len() >= 2)
            .map(|t| path_polyline(world, t.nodes))
            .collect(),
        best: colony.best().map(|b| path_polyline(world, &b.nodes)),
        optimal: optimal.map(|n| path_polyline(world, n)),
        ..Overlays::default()
    }
}
