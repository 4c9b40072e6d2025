//! Camera presets of the 3D view: side views from each compass direction, a low view
//! along the line from the start to the goal, and *Follow the best path*, a chase
//! camera that moves along the colony's best path (start to goal, then again) until the
//! user moves the camera or picks another view.
//!
//! Every preset is fitted like *Reset view*: the whole map, clear of the legend.

use std::f32::consts::{FRAC_PI_2, PI};

use iaca::World;
use iaca_render::OrbitCamera;

use super::IacaApp;

/// A fixed view of the whole map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CameraPreset {
    /// From the south, looking north, low over the terrain.
    South,
    /// From the west, looking east.
    West,
    /// From the north, looking south.
    North,
    /// From the east, looking west.
    East,
    /// From behind the start, looking towards the goal.
    AlongStartGoal,
}

impl CameraPreset {
    /// Every preset, in menu order.
    pub const ALL: [Self; 5] = [
        Self::South,
        Self::West,
        Self::North,
        Self::East,
        Self::AlongStartGoal,
    ];

    /// Its name in the menu.
    pub fn label(self) -> &'static str {
        match self {
            Self::South => "Side view from the south",
            Self::West => "Side view from the west",
            Self::North => "Side view from the north",
            Self::East => "Side view from the east",
            Self::AlongStartGoal => "From the start towards the goal",
        }
    }

    /// The eye's direction seen from the map (counter-clockwise from east) and its
    /// elevation, rad.
    pub fn yaw_pitch_rad(self, world: &World) -> (f32, f32) {
        match self {
            Self::South => (-FRAC_PI_2, SIDE_PITCH_RAD),
            Self::West => (PI, SIDE_PITCH_RAD),
            Self::North => (FRAC_PI_2, SIDE_PITCH_RAD),
            Self::East => (0.0, SIDE_PITCH_RAD),
            Self::AlongStartGoal => {
                let s = world.node_pos_km(world.start());
                let g = world.node_pos_km(world.goal());
                // The eye is behind the start: from the goal through the start.
                (
                    ((s[1] - g[1]) as f32).atan2((s[0] - g[0]) as f32),
                    ALONG_PITCH_RAD,
                )
            }
        }
    }
}

/// Elevation of the side views: low enough to see the relief, high enough to see over
/// the nearest peaks.
pub const SIDE_PITCH_RAD: f32 = 12.0 * PI / 180.0;

/// Elevation of the view from the start towards the goal.
pub const ALONG_PITCH_RAD: f32 = 22.0 * PI / 180.0;

/// Elevation of the chase camera that follows the best path.
pub const FOLLOW_PITCH_RAD: f32 = 45.0 * PI / 180.0;

/// The chase camera covers the best path in this many seconds, whatever its length.
pub const FOLLOW_PASS_S: f32 = 24.0;

/// The chase camera's least distance from its target, as a fraction of the map's larger
/// side.
const FOLLOW_DISTANCE_FRACTION: f32 = 0.7;

/// The chase camera's eye stays at least this many times the (exaggerated) ceiling above
/// its target, so that it looks over the relief rather than into it.
const FOLLOW_CLEARANCE_CEILINGS: f32 = 1.2;

/// The chase camera looks along the path's direction over this many km either side of
/// its target, so that it turns smoothly at the path's kinks.
const FOLLOW_HEADING_SPAN_KM: f64 = 8.0;

/// The camera of `preset` for the 3D pane `rect`: looking from its direction, the whole
/// map fitted clear of the legend.
pub fn preset_camera(app: &IacaApp, rect: egui::Rect, preset: CameraPreset) -> OrbitCamera {
    let world = &app.doc.world;
    let (yaw_rad, pitch_rad) = preset.yaw_pitch_rad(world);
    let mut cam = OrbitCamera::default_fitted(world, [rect.width(), rect.height()]);
    cam.yaw_rad = yaw_rad;
    cam.pitch_rad = pitch_rad;
    super::view3d::fitted_clear_of_legend(app, rect, cam)
}

/// The point `along_km` (horizontal distance) along the polyline `points` (km), clamped
/// to its ends.
pub fn point_along(points: &[[f64; 3]], along_km: f64) -> Option<[f64; 3]> {
    let first = *points.first()?;
    let mut left = along_km.max(0.0);
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        if left <= len && len > 0.0 {
            let t = left / len;
            return Some([
                a[0] + (b[0] - a[0]) * t,
                a[1] + (b[1] - a[1]) * t,
                a[2] + (b[2] - a[2]) * t,
            ]);
        }
        left -= len;
    }
    Some(*points.last().unwrap_or(&first))
}

/// The horizontal length of the polyline `points`, km.
pub fn horizontal_length_km(points: &[[f64; 3]]) -> f64 {
    points
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum()
}

/// The chase camera `along_km` along the path `points` (km, altitude in z) over `world`
/// drawn with the vertical `exaggeration`: looking at that point of the path from behind
/// it (its direction over a few km either side), from above the relief.
pub fn follow_camera(
    world: &World,
    points: &[[f64; 3]],
    along_km: f64,
    exaggeration: f32,
) -> Option<OrbitCamera> {
    let at = point_along(points, along_km)?;
    let behind = point_along(points, along_km - FOLLOW_HEADING_SPAN_KM)?;
    let ahead = point_along(points, along_km + FOLLOW_HEADING_SPAN_KM)?;
    let (dx, dy) = (ahead[0] - behind[0], ahead[1] - behind[1]);
    let s = world.scenario();
    let side = s.space.extent_km[0].max(s.space.extent_km[1]) as f32;
    Some(OrbitCamera {
        target_km: [at[0] as f32, at[1] as f32, at[2] as f32],
        // The eye is behind the aircraft: opposite its direction of travel.
        yaw_rad: if dx == 0.0 && dy == 0.0 {
            -FRAC_PI_2
        } else {
            (-dy as f32).atan2(-dx as f32)
        },
        pitch_rad: FOLLOW_PITCH_RAD,
        distance_km: (FOLLOW_DISTANCE_FRACTION * side).max(
            FOLLOW_CLEARANCE_CEILINGS * s.space.ceiling_km as f32 * exaggeration
                / FOLLOW_PITCH_RAD.sin(),
        ),
    })
}

/// The chase camera's progress along the best path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Follow {
    /// Horizontal distance from the start along the path, km.
    pub along_km: f64,
}

/// The best path the chase camera follows: the main pane's shown best path, as points.
fn followed_path(app: &IacaApp) -> Option<Vec<[f64; 3]>> {
    let best = app.shown_snapshot()?.best.as_ref()?;
    let world = &app.doc.world;
    Some(
        best.nodes
            .iter()
            .map(|&n| {
                let p = world.node_pos_km(n);
                [p[0], p[1], world.altitude_km(n)]
            })
            .collect(),
    )
}

/// Start following the best path (`false`: there is none yet).
pub fn start_follow(app: &mut IacaApp) -> bool {
    let Some(points) = followed_path(app) else {
        return false;
    };
    app.follow = Some(Follow { along_km: 0.0 });
    app.state.camera =
        follow_camera(&app.doc.world, &points, 0.0, app.state.exaggeration).or(app.state.camera);
    true
}

/// Move the chase camera by this frame's share of its pass (the app calls it before
/// drawing, as the auto-orbit); from the goal it starts again at the start. A best path
/// that went away stops it.
pub fn advance_follow(app: &mut IacaApp, ctx: &egui::Context) {
    let Some(f) = app.follow else {
        return;
    };
    let Some(points) = followed_path(app) else {
        app.follow = None;
        return;
    };
    let length = horizontal_length_km(&points).max(1e-9);
    let dt = f64::from(ctx.input(|i| i.stable_dt).clamp(0.0, 0.25));
    let mut along = f.along_km + length * dt / f64::from(FOLLOW_PASS_S);
    if along > length {
        along = 0.0;
    }
    app.follow = Some(Follow { along_km: along });
    if let Some(cam) = follow_camera(&app.doc.world, &points, along, app.state.exaggeration) {
        app.state.camera = Some(cam);
    }
    ctx.request_repaint();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_along_a_polyline_are_measured_horizontally_and_clamped() {
        let pts = [[0.0, 0.0, 1.0], [3.0, 4.0, 2.0], [3.0, 10.0, 2.0]];
        assert_eq!(horizontal_length_km(&pts), 11.0);
        assert_eq!(point_along(&pts, 0.0), Some([0.0, 0.0, 1.0]));
        assert_eq!(point_along(&pts, 2.5), Some([1.5, 2.0, 1.5]));
        assert_eq!(point_along(&pts, 8.0), Some([3.0, 7.0, 2.0]));
        assert_eq!(point_along(&pts, 99.0), Some([3.0, 10.0, 2.0]));
        assert_eq!(point_along(&pts, -1.0), Some([0.0, 0.0, 1.0]));
        assert_eq!(point_along(&[], 1.0), None);
    }

    #[test]
    fn the_chase_camera_looks_from_behind_the_direction_of_travel() {
        let world = World::new(&iaca::Scenario::paper()).expect("the paper's world");
        // Flying east: the eye is west of the target (yaw π).
        let east = [[10.0, 50.0, 1.0], [60.0, 50.0, 1.0]];
        let cam = follow_camera(&world, &east, 20.0, 8.0).expect("a camera");
        assert_eq!(cam.target_km, [30.0, 50.0, 1.0]);
        assert!((cam.yaw_rad.abs() - PI).abs() < 1e-5, "{}", cam.yaw_rad);
        // Flying north: the eye is south (yaw −π/2).
        let north = [[50.0, 10.0, 1.0], [50.0, 60.0, 1.0]];
        let cam = follow_camera(&world, &north, 20.0, 8.0).expect("a camera");
        assert!((cam.yaw_rad + FRAC_PI_2).abs() < 1e-5, "{}", cam.yaw_rad);
        assert!(cam.pitch_rad > 0.0 && cam.distance_km > 0.0);
    }

    #[test]
    fn presets_look_from_their_side() {
        let world = World::new(&iaca::Scenario::paper()).expect("the paper's world");
        assert_eq!(CameraPreset::South.yaw_pitch_rad(&world).0, -FRAC_PI_2);
        assert_eq!(CameraPreset::East.yaw_pitch_rad(&world).0, 0.0);
        // The paper's start is south-west of its goal: the eye is further south-west.
        let (yaw, _) = CameraPreset::AlongStartGoal.yaw_pitch_rad(&world);
        assert!(yaw < -FRAC_PI_2 && yaw > -PI, "{yaw}");
    }
}
