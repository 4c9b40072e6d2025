//! CPU-side geometry of the 3D view: the terrain height field, wind-shear
//! cylinders, start/goal pillars and screen-space wide lines (paths, frame).
//!
//! Every position is in km with z NOT exaggerated; the shaders scale z.

use bytemuck::{Pod, Zeroable};
use iaca::{NodeId, World};

/// Terrain segments per planning-grid cell along each axis at full quality.
pub const TERRAIN_REFINE: u32 = 4;
/// Most terrain segments along one axis.
pub const TERRAIN_MAX_SEGMENTS: u32 = 511;

/// A terrain vertex: position (km) and the height gradient (dz/dx, dz/dy).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct TerrainVertex {
    /// x, y, z1(x, y) in km.
    pub pos: [f32; 3],
    /// ∂z/∂x, ∂z/∂y (the shader builds the normal for the current exaggeration).
    pub grad: [f32; 2],
}

/// A cylinder vertex.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct CylVertex {
    /// km.
    pub pos: [f32; 3],
    /// Outward normal.
    pub normal: [f32; 3],
    /// 0 at the foot, 1 at the rim of the wall; 2 on the top cap.
    pub v: f32,
}

/// A flat, unlit vertex: an anchor in km plus an offset in render space (not exaggerated).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct FlatVertex {
    /// Anchor, km (z is exaggerated by the shader).
    pub anchor: [f32; 3],
    /// Offset added after exaggeration, render-space km.
    pub offset: [f32; 3],
    /// sRGB colour and alpha, 0..1.
    pub color: [f32; 4],
}

/// A corner of a screen-space wide line segment.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct LineVertex {
    /// Segment start (km) and the distance along the polyline at this corner (km).
    pub a: [f32; 4],
    /// Segment end (km) and the dash period in km (0 = solid).
    pub b: [f32; 4],
    /// Which end (0 = a, 1 = b), side (−1 / +1), width in reference pixels, unused.
    pub params: [f32; 4],
    /// sRGB colour and alpha, 0..1.
    pub color: [f32; 4],
}

/// Vertices and u32 indices.
#[derive(Debug, Clone)]
pub struct Geometry<V> {
    /// Vertices.
    pub vertices: Vec<V>,
    /// Triangle-list indices.
    pub indices: Vec<u32>,
}

impl<V> Default for Geometry<V> {
    fn default() -> Self {
        Self {
            vertices: Vec::new(),
            indices: Vec::new(),
        }
    }
}

impl<V> Geometry<V> {
    fn base(&self) -> u32 {
        self.vertices.len() as u32
    }
}

/// Fewest terrain segments along one axis (a coarse grid's peaks still look round).
pub const TERRAIN_MIN_SEGMENTS: u32 = 64;

/// Terrain mesh resolution (segments) along x and y for a world, `refine` segments per
/// grid cell, at least [`TERRAIN_MIN_SEGMENTS`] and at most [`TERRAIN_MAX_SEGMENTS`].
/// Over a DEM, at full quality (`refine` ≥ 2), the DEM's own resolution: a segment per
/// DEM sample the extent spans, if that is finer (still within the same bounds, the
/// GPU's cap); a software renderer (`refine` 1) keeps the grid's resolution.
pub fn terrain_segments(world: &World, refine: u32) -> [u32; 2] {
    let refine = refine.max(1);
    let dem = world
        .terrain()
        .dem
        .as_ref()
        .filter(|_| refine >= 2)
        .map(|d| {
            let w = d.window();
            [w.c1.saturating_sub(w.c0), w.r1.saturating_sub(w.r0)]
                .map(|n| u32::try_from(n).unwrap_or(u32::MAX))
        })
        .unwrap_or([0, 0]);
    [world.nx(), world.ny()]
        .into_iter()
        .zip(dem)
        .map(|(n, d)| {
            (n * refine)
                .max(d)
                .clamp(TERRAIN_MIN_SEGMENTS, TERRAIN_MAX_SEGMENTS)
        })
        .collect::<Vec<_>>()
        .try_into()
        .unwrap_or([TERRAIN_MIN_SEGMENTS; 2])
}

/// The height field of eq. (1) (over a DEM's ground, where the scenario has one) over
/// the whole extent, finer than the planning grid.
/// `refine` segments per grid cell (see [`terrain_segments`]).
pub fn terrain(world: &World, refine: u32) -> Geometry<TerrainVertex> {
    let [sx, sy] = terrain_segments(world, refine);
    let ext = world.scenario().space.extent_km;
    let t = world.terrain();
    let mut g = Geometry {
        vertices: Vec::with_capacity(((sx + 1) * (sy + 1)) as usize),
        indices: Vec::with_capacity((sx * sy * 6) as usize),
    };
    for j in 0..=sy {
        let y = ext[1] * f64::from(j) / f64::from(sy);
        for i in 0..=sx {
            let x = ext[0] * f64::from(i) / f64::from(sx);
            // z0, plus a DEM's part (its gradient by central differences over a segment).
            let mut z = t.ground_km(x, y);
            let (mut gx, mut gy) = match t.dem {
                None => (0.0, 0.0),
                Some(_) => {
                    let (hx, hy) = (0.5 * ext[0] / f64::from(sx), 0.5 * ext[1] / f64::from(sy));
                    (
                        (t.ground_km(x + hx, y) - t.ground_km(x - hx, y)) / (2.0 * hx),
                        (t.ground_km(x, y + hy) - t.ground_km(x, y - hy)) / (2.0 * hy),
                    )
                }
            };
            for p in &t.peaks {
                let dx = (x - p.center_km[0]) / p.spread_km[0];
                let dy = (y - p.center_km[1]) / p.spread_km[1];
                let e = p.height_km * (-(dx * dx) - dy * dy).exp();
                z += e;
                gx += e * -2.0 * dx / p.spread_km[0];
                gy += e * -2.0 * dy / p.spread_km[1];
            }
            g.vertices.push(TerrainVertex {
                pos: [x as f32, y as f32, z as f32],
                grad: [gx as f32, gy as f32],
            });
        }
    }
    let row = sx + 1;
    for j in 0..sy {
        for i in 0..sx {
            let a = j * row + i;
            let (b, c, d) = (a + 1, a + row, a + row + 1);
            g.indices.extend_from_slice(&[a, b, d, a, d, c]);
        }
    }
    g
}

/// Segments around a cylinder.
const CYL_SEGMENTS: u32 = 72;

/// Every wind-shear cylinder from the base altitude to its top h'_m.
pub fn cylinders(world: &World) -> Geometry<CylVertex> {
    cylinders_at(world.scenario(), None)
}

/// Every wind-shear cylinder of `s` from the base altitude to its top h'_m, centred at
/// `centers_km` (one per cylinder, in order: where drifting cells are at a moment of a
/// flight), or at their own centres (`None`, or past the list's end).
pub fn cylinders_at(s: &iaca::Scenario, centers_km: Option<&[[f32; 2]]>) -> Geometry<CylVertex> {
    let z0 = s.space.base_altitude_km as f32;
    let mut g = Geometry::default();
    for (i, w) in s.wind_shears.iter().enumerate() {
        let [cx, cy] = centers_km
            .and_then(|c| c.get(i).copied())
            .unwrap_or([w.center_km[0] as f32, w.center_km[1] as f32]);
        let (r, top) = (w.radius_km as f32, w.height_km as f32);
        let wall = g.base();
        for k in 0..=CYL_SEGMENTS {
            let a = std::f32::consts::TAU * k as f32 / CYL_SEGMENTS as f32;
            let (sa, ca) = a.sin_cos();
            let n = [ca, sa, 0.0];
            let (x, y) = (cx + r * ca, cy + r * sa);
            g.vertices.push(CylVertex {
                pos: [x, y, z0],
                normal: n,
                v: 0.0,
            });
            g.vertices.push(CylVertex {
                pos: [x, y, top],
                normal: n,
                v: 1.0,
            });
        }
        for k in 0..CYL_SEGMENTS {
            let a = wall + 2 * k;
            g.indices
                .extend_from_slice(&[a, a + 2, a + 3, a, a + 3, a + 1]);
        }
        let centre = g.base();
        g.vertices.push(CylVertex {
            pos: [cx, cy, top],
            normal: [0.0, 0.0, 1.0],
            v: 2.0,
        });
        for k in 0..=CYL_SEGMENTS {
            let a = std::f32::consts::TAU * k as f32 / CYL_SEGMENTS as f32;
            let (sa, ca) = a.sin_cos();
            g.vertices.push(CylVertex {
                pos: [cx + r * ca, cy + r * sa, top],
                normal: [0.0, 0.0, 1.0],
                v: 2.0,
            });
        }
        for k in 0..CYL_SEGMENTS {
            g.indices
                .extend_from_slice(&[centre, centre + 1 + k, centre + 2 + k]);
        }
    }
    g
}

/// Top of the start/goal pillars, km: a quarter above the ceiling.
pub fn marker_top_km(world: &World) -> f64 {
    let s = world.scenario();
    let base = s.space.base_altitude_km;
    base + 1.3 * (s.space.ceiling_km - base)
}

/// Half size of a pillar's head (render-space km), from the area's size.
fn marker_head_half_km(world: &World) -> f32 {
    let e = world.scenario().space.extent_km;
    (0.02 * e[0].max(e[1])) as f32
}

/// Centre of a node's pillar head, km; the test and the app project it to find the marker.
pub fn marker_head_km(world: &World, node: NodeId) -> [f64; 3] {
    let [x, y] = world.node_pos_km(node);
    [x, y, marker_top_km(world)]
}

fn push_box(
    g: &mut Geometry<FlatVertex>,
    anchor_lo: [f32; 3],
    anchor_hi: [f32; 3],
    half: [f32; 3],
    color: [f32; 4],
) {
    // 8 corners: bit 0 = +x, bit 1 = +y, bit 2 = top (anchor_hi, +z).
    let b = g.base();
    for k in 0..8u32 {
        let sx = if k & 1 == 1 { 1.0 } else { -1.0 };
        let sy = if k & 2 == 2 { 1.0 } else { -1.0 };
        let top = k & 4 == 4;
        let sz = if top { 1.0 } else { -1.0 };
        g.vertices.push(FlatVertex {
            anchor: if top { anchor_hi } else { anchor_lo },
            offset: [sx * half[0], sy * half[1], sz * half[2]],
            color,
        });
    }
    const FACES: [[u32; 4]; 6] = [
        [0, 1, 3, 2], // bottom
        [4, 6, 7, 5], // top
        [0, 4, 5, 1], // -y
        [2, 3, 7, 6], // +y
        [0, 2, 6, 4], // -x
        [1, 5, 7, 3], // +x
    ];
    for f in FACES {
        g.indices
            .extend_from_slice(&[b + f[0], b + f[1], b + f[2], b + f[0], b + f[2], b + f[3]]);
    }
}

/// Start and goal pillars: a pole from the terrain up to [`marker_top_km`] and a cube head.
pub fn markers(world: &World, start_rgb: [u8; 3], goal_rgb: [u8; 3]) -> Geometry<FlatVertex> {
    let mut g = Geometry::default();
    let head = marker_head_half_km(world);
    let top = marker_top_km(world) as f32;
    for (node, rgb) in [(world.start(), start_rgb), (world.goal(), goal_rgb)] {
        let [x, y] = world.node_pos_km(node);
        let (x, y) = (x as f32, y as f32);
        let ground = world.terrain_km(node) as f32;
        let c = [
            f32::from(rgb[0]) / 255.0,
            f32::from(rgb[1]) / 255.0,
            f32::from(rgb[2]) / 255.0,
            1.0,
        ];
        let pole = 0.3 * head;
        push_box(&mut g, [x, y, ground], [x, y, top], [pole, pole, 0.0], c);
        push_box(&mut g, [x, y, top], [x, y, top], [head, head, head], c);
    }
    g
}

/// How a polyline is drawn.
#[derive(Clone, Copy, Debug)]
pub struct LineStyle {
    /// Width in pixels of an 800-pixel-high view (scaled with the view's height).
    pub width_px: f32,
    /// sRGB colour and alpha, 0..1.
    pub color: [f32; 4],
    /// Dash period, km (0 = solid).
    pub dash_km: f32,
    /// Lift above the given points, km (not exaggerated).
    pub lift_km: f32,
}

/// Append a polyline as screen-space quads (one per segment, square caps close the joints).
pub fn push_polyline(g: &mut Geometry<LineVertex>, points: &[[f32; 3]], style: LineStyle) {
    let lift = |p: [f32; 3]| [p[0], p[1], p[2] + style.lift_km];
    let mut dist = 0.0f32;
    for w in points.windows(2) {
        let (a, b) = (lift(w[0]), lift(w[1]));
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
        push_segment(g, a, b, [dist, dist + len], style);
        dist += len;
    }
}

/// Append a square point marker (a zero-length segment).
pub fn push_point(g: &mut Geometry<LineVertex>, p: [f32; 3], style: LineStyle) {
    let p = [p[0], p[1], p[2] + style.lift_km];
    push_segment(g, p, p, [0.0, 0.0], style);
}

fn push_segment(
    g: &mut Geometry<LineVertex>,
    a: [f32; 3],
    b: [f32; 3],
    dist: [f32; 2],
    style: LineStyle,
) {
    let base = g.base();
    for (end, side) in [(0.0, -1.0), (0.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
        let d = if end > 0.5 { dist[1] } else { dist[0] };
        g.vertices.push(LineVertex {
            a: [a[0], a[1], a[2], d],
            b: [b[0], b[1], b[2], style.dash_km],
            params: [end, side, style.width_px, 0.0],
            color: style.color,
        });
    }
    g.indices
        .extend_from_slice(&[base, base + 2, base + 3, base, base + 3, base + 1]);
}

/// The bounding box of the task space from the base altitude to the ceiling.
pub fn frame(world: &World, style: LineStyle) -> Geometry<LineVertex> {
    let s = world.scenario();
    let [x, y] = [s.space.extent_km[0] as f32, s.space.extent_km[1] as f32];
    let z0 = s.space.base_altitude_km as f32;
    let z1 = s.space.ceiling_km as f32;
    let mut g = Geometry::default();
    for z in [z0, z1] {
        push_polyline(
            &mut g,
            &[
                [0.0, 0.0, z],
                [x, 0.0, z],
                [x, y, z],
                [0.0, y, z],
                [0.0, 0.0, z],
            ],
            style,
        );
    }
    for [cx, cy] in [[0.0, 0.0], [x, 0.0], [x, y], [0.0, y]] {
        push_polyline(&mut g, &[[cx, cy, z0], [cx, cy, z1]], style);
    }
    g
}
