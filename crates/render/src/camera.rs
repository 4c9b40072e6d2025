//! The orbit camera of the 3D view: a target point, yaw, pitch and distance.
//!
//! World coordinates are km (x east, y north, z up). The renderer draws in a
//! "render space" that is the world with z multiplied by the vertical
//! exaggeration; the camera's target is given in km and its distance in
//! render-space km.

use glam::{Mat4, Vec3, Vec4};
use iaca::World;
use serde::{Deserialize, Serialize};

/// Vertical field of view of oblique views, radians (40°).
pub const FOV_Y_RAD: f32 = 0.698_131_7;
/// Vertical field of view looking straight down, radians (12°): nearly orthographic,
/// so tall pillars and cylinders do not lean outwards on the map.
pub const TOP_FOV_Y_RAD: f32 = 0.209_439_5;
/// Lowest allowed pitch (just above the horizon), radians.
pub const MIN_PITCH_RAD: f32 = 0.03;
/// Highest allowed pitch (straight down), radians.
pub const MAX_PITCH_RAD: f32 = std::f32::consts::FRAC_PI_2;
/// Closest allowed distance, render-space km.
pub const MIN_DISTANCE_KM: f32 = 0.5;
/// Farthest allowed distance, render-space km.
pub const MAX_DISTANCE_KM: f32 = 20_000.0;

/// Radians of orbit per dragged pixel.
pub const ORBIT_RAD_PER_PX: f32 = 0.006;
/// Zoom speed: distance factor `exp(-wheel · ZOOM_PER_UNIT)`.
pub const ZOOM_PER_UNIT: f32 = 0.002;
/// Distance factor of one wheel notch towards the scene (10 % closer).
pub const ZOOM_PER_NOTCH: f32 = 0.9;

/// A camera orbiting a target point.
///
/// `yaw_rad` is the compass angle (counter-clockwise from east) of the
/// direction from the target to the eye; `pitch_rad` the eye's elevation
/// above the horizon (π/2 = straight down onto the map).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrbitCamera {
    /// The point looked at, km (z not exaggerated).
    pub target_km: [f32; 3],
    /// Direction of the eye seen from the target, counter-clockwise from east.
    pub yaw_rad: f32,
    /// Elevation of the eye above the target's horizon.
    pub pitch_rad: f32,
    /// Distance from target to eye, render-space km.
    pub distance_km: f32,
}

impl OrbitCamera {
    /// A 3/4 view of the whole area: the start in the front left, the goal in the back right.
    pub fn default_for(world: &World) -> Self {
        Self::default_fitted(world, [1500.0, 1000.0])
    }

    /// Like [`OrbitCamera::default_for`], backed off until the area fits a viewport of this size.
    pub fn default_fitted(world: &World, viewport_px: [f32; 2]) -> Self {
        let s = world.scenario();
        let [ex, ey] = [s.space.extent_km[0] as f32, s.space.extent_km[1] as f32];
        let start = world.node_pos_km(world.start());
        let goal = world.node_pos_km(world.goal());
        let v = glam::Vec2::new((goal[0] - start[0]) as f32, (goal[1] - start[1]) as f32);
        let v = if v.length() > 1e-6 {
            v.normalize()
        } else {
            glam::Vec2::new(1.0, 1.0).normalize()
        };
        // Look along v turned 28° counter-clockwise, so start→goal runs right and away.
        let look = v.to_angle() + 28f32.to_radians();
        let radius = 0.5 * ex.hypot(ey);
        let mut cam = Self {
            target_km: [0.5 * ex, 0.5 * ey, 0.1 * s.space.ceiling_km as f32],
            yaw_rad: wrap_angle(look + std::f32::consts::PI),
            pitch_rad: 38f32.to_radians(),
            distance_km: radius,
        };
        let vp = [viewport_px[0].max(1.0), viewport_px[1].max(1.0)];
        cam.fit_in(world, vp, [0.0, 0.0, vp[0], vp[1]], 8.0);
        cam
    }

    /// Like [`OrbitCamera::default_fitted`], the scene framed in the part `region_px`
    /// (`[x0, y0, x1, y1]`) of the viewport, e.g. the pane less a legend.
    pub fn default_fitted_in(
        world: &World,
        viewport_px: [f32; 2],
        region_px: [f32; 4],
        exaggeration: f32,
    ) -> Self {
        let mut cam = Self::default_fitted(world, viewport_px);
        cam.fit_in(world, viewport_px, region_px, exaggeration);
        cam
    }

    /// Straight down onto the whole area, north up.
    pub fn top_down(world: &World) -> Self {
        let s = world.scenario();
        let [ex, ey] = [s.space.extent_km[0] as f32, s.space.extent_km[1] as f32];
        Self {
            target_km: [0.5 * ex, 0.5 * ey, 0.0],
            yaw_rad: -std::f32::consts::FRAC_PI_2,
            pitch_rad: MAX_PITCH_RAD,
            distance_km: 0.5 * ex.max(ey) / (0.5 * TOP_FOV_Y_RAD).tan() * 1.08,
        }
    }

    /// Straight down onto the whole area, north up, backed off just enough that the whole
    /// area and both pillar heads fit a viewport of this size (any aspect).
    pub fn top_down_fitted(world: &World, viewport_px: [f32; 2], exaggeration: f32) -> Self {
        let mut cam = Self::top_down(world);
        cam.fit(world, viewport_px, exaggeration);
        cam
    }

    /// Frame the whole area: look at its centre from the present direction (yaw and
    /// pitch kept), at the least distance where the task-space box and both pillar heads
    /// fit a viewport of this size.
    pub fn fit(&mut self, world: &World, viewport_px: [f32; 2], exaggeration: f32) {
        let vp = [viewport_px[0].max(1.0), viewport_px[1].max(1.0)];
        self.fit_in(world, viewport_px, [0.0, 0.0, vp[0], vp[1]], exaggeration);
    }

    /// Like [`OrbitCamera::fit`], into the part `region_px` (`[x0, y0, x1, y1]`) of the
    /// viewport: the least distance at which the task-space box and both pillar heads fit
    /// it (a margin of 1 % of the width and 3 % of the height kept), the target panned so
    /// that the framed scene is centred in the region.
    pub fn fit_in(
        &mut self,
        world: &World,
        viewport_px: [f32; 2],
        region_px: [f32; 4],
        exaggeration: f32,
    ) {
        let s = world.scenario();
        let [ex, ey] = s.space.extent_km;
        self.target_km = [
            0.5 * ex as f32,
            0.5 * ey as f32,
            0.1 * s.space.ceiling_km as f32,
        ];
        let (z0, z1) = (s.space.base_altitude_km, s.space.ceiling_km);
        let top = super::mesh::marker_top_km(world);
        let mut points: Vec<[f64; 3]> = Vec::new();
        for z in [z0, z1] {
            for [x, y] in [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]] {
                points.push([x * ex, y * ey, z]);
            }
        }
        for n in [world.start(), world.goal()] {
            let [x, y] = world.node_pos_km(n);
            points.push([x, y, top]);
        }
        let vp = [viewport_px[0].max(1.0), viewport_px[1].max(1.0)];
        let (mx, my) = (0.01 * vp[0], 0.03 * vp[1]);
        let [x0, y0, x1, y1] = region_px;
        let (x0, y0) = (x0.max(0.0) + mx, y0.max(0.0) + my);
        let (x1, y1) = (x1.min(vp[0]) - mx, y1.min(vp[1]) - my);
        let centre = [0.5 * (x0 + x1), 0.5 * (y0 + y1)];
        let bbox = |cam: &Self| {
            let mut b = [
                f32::INFINITY,
                f32::INFINITY,
                f32::NEG_INFINITY,
                f32::NEG_INFINITY,
            ];
            for &p in &points {
                let q = cam.project_km(p, vp, exaggeration)?;
                b = [
                    b[0].min(q[0]),
                    b[1].min(q[1]),
                    b[2].max(q[0]),
                    b[3].max(q[1]),
                ];
            }
            Some(b)
        };
        let base = *self;
        // At distance d: the camera with the scene's box centred in the region, if it fits.
        let placed = |d: f32| -> Option<Self> {
            let mut cam = Self {
                distance_km: d,
                ..base
            };
            for _ in 0..4 {
                let b = bbox(&cam)?;
                let (dx, dy) = (
                    centre[0] - 0.5 * (b[0] + b[2]),
                    centre[1] - 0.5 * (b[1] + b[3]),
                );
                if dx.abs() < 0.25 && dy.abs() < 0.25 {
                    break;
                }
                cam.pan(dx, dy, vp);
            }
            let b = bbox(&cam)?;
            (b[0] >= x0 && b[1] >= y0 && b[2] <= x1 && b[3] <= y1).then_some(cam)
        };
        // Bracket the least fitting distance, then bisect.
        let radius = 0.5 * (ex as f32).hypot(ey as f32).max(1e-3);
        let mut hi = radius;
        while placed(hi).is_none() && hi < MAX_DISTANCE_KM {
            hi *= 2.0;
        }
        let mut lo = (0.5 * hi).max(MIN_DISTANCE_KM);
        while placed(lo).is_some() && lo > MIN_DISTANCE_KM {
            hi = lo;
            lo = (0.5 * lo).max(MIN_DISTANCE_KM);
        }
        for _ in 0..30 {
            let mid = 0.5 * (lo + hi);
            if placed(mid).is_some() {
                hi = mid
            } else {
                lo = mid
            }
        }
        let d = hi.clamp(MIN_DISTANCE_KM, MAX_DISTANCE_KM);
        *self = placed(d).unwrap_or(Self {
            distance_km: d,
            ..base
        });
    }

    /// Orbit by a mouse drag of `(dx, dy)` pixels (right/down positive).
    pub fn orbit(&mut self, dx_px: f32, dy_px: f32) {
        self.yaw_rad = wrap_angle(self.yaw_rad - dx_px * ORBIT_RAD_PER_PX);
        self.pitch_rad =
            (self.pitch_rad + dy_px * ORBIT_RAD_PER_PX).clamp(MIN_PITCH_RAD, MAX_PITCH_RAD);
    }

    /// [`OrbitCamera::orbit`] about a point `pivot_km` (z not exaggerated) instead of the
    /// target: the target's horizontal offset from the pivot turns with the yaw, so a
    /// view framed off-centre (clear of a legend) keeps the pivot where it shows on
    /// screen instead of swinging it sideways.
    pub fn orbit_about(&mut self, dx_px: f32, dy_px: f32, pivot_km: [f32; 2]) {
        let before = self.yaw_rad;
        self.orbit(dx_px, dy_px);
        let (s, c) = (self.yaw_rad - before).sin_cos();
        let [ox, oy] = [
            self.target_km[0] - pivot_km[0],
            self.target_km[1] - pivot_km[1],
        ];
        self.target_km[0] = pivot_km[0] + c * ox - s * oy;
        self.target_km[1] = pivot_km[1] + s * ox + c * oy;
    }

    /// Keep the target over the area `[0, X] × [0, Y]` widened by half its size on each
    /// side: a pan can take the view past the map's edge, not away from it.
    pub fn clamp_target(&mut self, extent_km: [f32; 2]) {
        for (t, e) in self.target_km.iter_mut().zip(extent_km) {
            *t = t.clamp(-0.5 * e, 1.5 * e);
        }
    }

    /// Zoom by a scroll amount (egui points; positive = scroll up = closer).
    pub fn zoom(&mut self, wheel_delta: f32) {
        self.distance_km = (self.distance_km * (-wheel_delta * ZOOM_PER_UNIT).exp())
            .clamp(MIN_DISTANCE_KM, MAX_DISTANCE_KM);
    }

    /// Zoom by `notches` wheel notches (positive = closer, each `ZOOM_PER_NOTCH` (0.9)) about the
    /// point `anchor_km` (z not exaggerated): the eye and the target scale towards it, so the
    /// point stays under the same pixel. Without an anchor, zoom towards the target.
    pub fn zoom_at(&mut self, notches: f32, anchor_km: Option<[f64; 3]>, exaggeration: f32) {
        let old = self.distance_km;
        let new = (old * ZOOM_PER_NOTCH.powf(notches)).clamp(MIN_DISTANCE_KM, MAX_DISTANCE_KM);
        self.distance_km = new;
        let Some(a) = anchor_km else {
            return;
        };
        let f = new / old.max(1e-6);
        let e = if exaggeration.abs() > 1e-6 {
            exaggeration
        } else {
            1.0
        };
        let a = Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32 * e);
        let t = a + (self.target_render(e) - a) * f;
        self.target_km = [t.x, t.y, t.z / e];
    }

    /// Pan by a drag of `(dx, dy)` pixels in a viewport of `viewport_px`: the ground follows the mouse.
    pub fn pan(&mut self, dx_px: f32, dy_px: f32, viewport_px: [f32; 2]) {
        let h = viewport_px[1].max(1.0);
        let km_per_px = 2.0 * self.distance_km * (0.5 * self.fov_y_rad()).tan() / h;
        let (sy, cy) = self.yaw_rad.sin_cos();
        let right = [-sy, cy];
        let forward = [-cy, -sy];
        // A pixel's ground depth grows as 1/sin(pitch); capped at twice the across-screen
        // rate so that a drag near the horizon does not throw the target far away.
        let fy = km_per_px / self.pitch_rad.sin().max(0.5);
        self.target_km[0] += -right[0] * dx_px * km_per_px + forward[0] * dy_px * fy;
        self.target_km[1] += -right[1] * dx_px * km_per_px + forward[1] * dy_px * fy;
    }

    /// The vertical field of view: `FOV_Y_RAD`, narrowing to `TOP_FOV_Y_RAD` as the
    /// pitch goes from 70° to straight down.
    pub fn fov_y_rad(&self) -> f32 {
        let t = ((self.pitch_rad - 70f32.to_radians()) / 20f32.to_radians()).clamp(0.0, 1.0);
        let t = t * t * (3.0 - 2.0 * t);
        FOV_Y_RAD + (TOP_FOV_Y_RAD - FOV_Y_RAD) * t
    }

    /// Unit vector from the target towards the eye (render space).
    fn eye_dir(&self) -> Vec3 {
        let (sp, cp) = self.pitch_rad.sin_cos();
        let (sy, cy) = self.yaw_rad.sin_cos();
        Vec3::new(cp * cy, cp * sy, sp)
    }

    /// The camera's up vector (perpendicular to the view direction, well defined straight down).
    fn up(&self) -> Vec3 {
        let (sp, cp) = self.pitch_rad.sin_cos();
        let (sy, cy) = self.yaw_rad.sin_cos();
        Vec3::new(-sp * cy, -sp * sy, cp)
    }

    /// The target in render space.
    fn target_render(&self, exaggeration: f32) -> Vec3 {
        let t = self.target_km;
        Vec3::new(t[0], t[1], t[2] * exaggeration)
    }

    /// The eye position in render space (z exaggerated).
    pub fn eye_render(&self, exaggeration: f32) -> Vec3 {
        self.target_render(exaggeration) + self.eye_dir() * self.distance_km
    }

    /// Near and far clip distances.
    fn clip_range(&self) -> (f32, f32) {
        let d = self.distance_km.max(MIN_DISTANCE_KM);
        ((0.01 * d).max(0.02), 50.0 * d + 2000.0)
    }

    /// View-projection matrix (wgpu NDC: y up, z in 0..1) of render space.
    pub fn view_proj(&self, aspect: f32, exaggeration: f32) -> Mat4 {
        let (near, far) = self.clip_range();
        let aspect = if aspect.is_finite() && aspect > 1e-4 {
            aspect
        } else {
            1.0
        };
        let proj =
            glam::camera::rh::proj::directx::perspective(self.fov_y_rad(), aspect, near, far);
        let view = glam::camera::rh::view::look_at_mat4(
            self.eye_render(exaggeration),
            self.target_render(exaggeration),
            self.up(),
        );
        proj * view
    }

    /// Where a point (km) lands in a viewport: pixel coordinates from the top left,
    /// `None` when it is behind the camera.
    pub fn project_km(
        &self,
        p_km: [f64; 3],
        viewport_px: [f32; 2],
        exaggeration: f32,
    ) -> Option<[f32; 2]> {
        let [w, h] = viewport_px;
        let vp = self.view_proj(w / h.max(1.0), exaggeration);
        let clip = vp
            * Vec4::new(
                p_km[0] as f32,
                p_km[1] as f32,
                p_km[2] as f32 * exaggeration,
                1.0,
            );
        if clip.w <= 1e-6 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some([(ndc.x * 0.5 + 0.5) * w, (0.5 - ndc.y * 0.5) * h])
    }

    /// The ray through a pixel: origin (on the near plane) and unit direction, in km space
    /// (z not exaggerated), e.g. to pick a point on the terrain.
    pub fn ray_km(
        &self,
        pixel: [f32; 2],
        viewport_px: [f32; 2],
        exaggeration: f32,
    ) -> ([f32; 3], [f32; 3]) {
        let [w, h] = viewport_px;
        let inv = self.view_proj(w / h.max(1.0), exaggeration).inverse();
        let x = pixel[0] / w.max(1.0) * 2.0 - 1.0;
        let y = 1.0 - pixel[1] / h.max(1.0) * 2.0;
        let e = if exaggeration.abs() > 1e-6 {
            exaggeration
        } else {
            1.0
        };
        let to_km = |v: Vec3| Vec3::new(v.x, v.y, v.z / e);
        let near = to_km(inv.project_point3(Vec3::new(x, y, 0.0)));
        let far = to_km(inv.project_point3(Vec3::new(x, y, 1.0)));
        let dir = (far - near).normalize_or_zero();
        (near.to_array(), dir.to_array())
    }
}

/// Wrap an angle into (−π, π].
fn wrap_angle(a: f32) -> f32 {
    let two_pi = std::f32::consts::TAU;
    let mut a = a % two_pi;
    if a > std::f32::consts::PI {
        a -= two_pi;
    } else if a <= -std::f32::consts::PI {
        a += two_pi;
    }
    a
}
