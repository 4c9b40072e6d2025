//! The planning world: the grid of eq. (1)'s terrain reduced to 2D nodes with
//! the flight altitude set directly (terrain + clearance), which nodes are
//! blocked and why, and every leg's feasibility precomputed.
//!
//! Node `(i, j)` sits at `(i·X/nx, j·Y/ny)` km; its id is `j·nx + i`.
//! Directions are numbered counter-clockwise from east: E, NE, N, NW, W, SW, S, SE.

use std::fmt;

use rayon::prelude::*;

use crate::error::{Invalid, KeyPath};
use crate::params::fmt_3;
use crate::scenario::{Scenario, fmt_pair};
use crate::terrain::Terrain;
use crate::tolerance::{self, within_deg, within_km};

/// Index of a grid node: `j·nx + i`.
pub type NodeId = u32;

/// Grid offsets `(di, dj)` of the eight directions, counter-clockwise from east.
pub const DIRS: [(i32, i32); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];

/// The "heading" of an ant that has not moved yet: every direction is allowed.
pub const NO_HEADING: u8 = 8;

/// Why a node (or the midpoint of a diagonal leg) cannot be flown through.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BlockReason {
    /// Terrain + clearance is above the ceiling.
    AboveCeiling {
        /// Flight altitude there.
        altitude_km: f64,
        /// The ceiling.
        ceiling_km: f64,
    },
    /// Inside a wind-shear cylinder, below its top.
    WindShear {
        /// Which cylinder (0-based, as in the file).
        index: usize,
        /// Flight altitude there.
        altitude_km: f64,
        /// The cylinder's top h'_m.
        top_km: f64,
    },
}

impl fmt::Display for BlockReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::AboveCeiling {
                altitude_km,
                ceiling_km,
            } => write!(
                f,
                "flight altitude {} km (terrain + clearance) is above the ceiling {} km",
                fmt_3(altitude_km),
                fmt_3(ceiling_km)
            ),
            Self::WindShear {
                index,
                altitude_km,
                top_km,
            } => write!(
                f,
                "inside wind_shear[{index}] at flight altitude {} km, at or below its top {} km",
                fmt_3(altitude_km),
                fmt_3(top_km)
            ),
        }
    }
}

/// Why a single leg is not flyable (ignoring turn, revisit and range, which depend on the tour).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LegStatus {
    /// The leg is flyable.
    Feasible,
    /// The target lies outside the grid.
    OutsideGrid,
    /// The target node is blocked.
    TargetBlocked(BlockReason),
    /// The midpoint of a diagonal leg is blocked.
    MidpointBlocked(BlockReason),
    /// Climb angle above `max_climb_deg`.
    TooSteepClimb {
        /// The leg's climb angle.
        angle_deg: f64,
    },
    /// Dive angle above `max_dive_deg`.
    TooSteepDive {
        /// The leg's dive angle (positive).
        angle_deg: f64,
    },
}

/// A walk's state for `aircraft.plan_for_track` ([`World::fillet_step`]): the
/// straight distance since its last turn (or the start) and that turn's fillet tangent
/// length R·tan(Δψ/2), km.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fillet {
    /// Straight distance flown since the last turn, km.
    pub run_km: f64,
    /// The last turn's tangent length, km (0 at the start).
    pub tangent_km: f64,
}

impl Fillet {
    /// At the start: no run, no turn.
    pub const START: Self = Self {
        run_km: 0.0,
        tangent_km: 0.0,
    };
}

/// The immutable planning problem built from a [`Scenario`].
#[derive(Debug, Clone)]
pub struct World {
    scenario: Scenario,
    terrain: Terrain,
    nx: u32,
    ny: u32,
    pitch_km: [f64; 2],
    /// The aircraft's clearance: flight altitude = terrain + clearance.
    clearance_km: f64,
    terrain_km: Vec<f64>,
    /// 0 = free, 1 = above ceiling, 2 + k = inside wind shear k.
    block_code: Vec<u16>,
    /// Per node, bit d set when the leg in direction d is feasible (see [`LegStatus`]).
    legal: Vec<u8>,
    leg_len_km: [f64; 8],
    turn_ok: [u8; 9],
    /// With `aircraft.plan_for_track`: per incoming heading (`NO_HEADING` included) and
    /// outgoing direction, the fillet's tangent length R·tan(Δψ/2), km (0 straight on).
    fillet_tangent_km: Option<[[f64; 8]; 9]>,
    /// The heading the aircraft arrives at the start with ([`NO_HEADING`]: none, at
    /// take-off): the first leg's turn is limited from it ([`World::with_start_heading`]).
    start_heading: u8,
    /// Ground position of the goal node (d_jG and hf_j are computed on demand).
    goal_pos_km: [f64; 2],
    start: NodeId,
    goal: NodeId,
    /// [`World::goal_reachable`], computed on first use.
    reachable: std::sync::OnceLock<bool>,
    /// Nodes whose block code is not 0.
    blocked_count: usize,
}

impl World {
    /// Build the world; fails when the start or goal node is blocked, or both snap to one node.
    /// The scenario's own ranges are assumed checked ([`Scenario::validate`]).
    ///
    /// ```
    /// let w = iaca::World::new(&iaca::Scenario::paper()).unwrap();
    /// assert_eq!(w.node_ij(w.start()), (0, 10));
    /// assert_eq!(w.node_ij(w.goal()), (40, 40));
    /// ```
    pub fn new(scenario: &Scenario) -> Result<Self, Invalid> {
        Terrain::check(scenario)?;
        let s = scenario.clone();
        let terrain = Terrain::new(&s);
        let [nx, ny] = s.space.grid;
        let pitch_km = [
            s.space.extent_km[0] / f64::from(nx),
            s.space.extent_km[1] / f64::from(ny),
        ];
        let n = nx as usize * ny as usize;
        let nxu = nx as usize;
        let clearance = s.aircraft.clearance_km;
        let ceiling_km = s.space.ceiling_km;
        let pos = |id: usize| {
            [
                (id % nxu) as f64 * pitch_km[0],
                (id / nxu) as f64 * pitch_km[1],
            ]
        };

        // Every node is evaluated on its own, row by row over the cores: the result
        // does not depend on the thread count. Eq. (1) a row at a time, each peak over
        // the columns its term reaches (`PeakRows`), the same sum as `Terrain::altitude_km`.
        let peaks = PeakRows::new(&terrain);
        let y_km = |j: f64| j * pitch_km[1];
        let mut terrain_km = vec![0.0; n];
        let mut block_code = vec![0u16; n];
        terrain_km
            .par_chunks_mut(nxu)
            .zip(block_code.par_chunks_mut(nxu))
            .enumerate()
            .for_each(|(j, (z_row, code_row))| {
                let active = peaks.active(y_km(j as f64));
                peaks.row_sums(&active, pitch_km[0], 0.0, z_row);
                for (i, (z, code)) in z_row.iter_mut().zip(code_row).enumerate() {
                    let [x, y] = pos(j * nxu + i);
                    // z0 (+ the DEM's part) + Σ (addition commutes bit for bit).
                    *z += terrain.ground_km(x, y);
                    *code = block_code_at(&terrain, ceiling_km, x, y, *z + clearance);
                }
            });
        // Cell centres: the shared midpoint of the four diagonal legs of a grid cell.
        // The terrain's slope is bounded (see `terrain_slope_bound`, plus the DEM's
        // `Terrain::dem_slope_bound`), so a centre's altitude lies within `slack` of each
        // corner's: where that decides the ceiling test and no cylinder is near, the
        // centre's own terrain is not needed.
        let slack_km = cell_slack_km(&terrain, pitch_km);
        let cells_x = nxu - 1;
        let mut cell_blocked = vec![false; cells_x * (ny as usize - 1)];
        cell_blocked
            .par_chunks_mut(cells_x.max(1))
            .enumerate()
            .for_each(|(cj, row)| {
                let y = (cj as f64 + 0.5) * pitch_km[1];
                // The row's centre sums, computed when the first centre needs its own.
                let mut sums: Option<Vec<f64>> = None;
                let mut centre_sum = |ci: usize| {
                    sums.get_or_insert_with(|| {
                        let mut row = vec![0.0; cells_x];
                        peaks.row_sums(&peaks.active(y), pitch_km[0], 0.5, &mut row);
                        row
                    })[ci]
                };
                for (ci, blocked) in row.iter_mut().enumerate() {
                    // Read only for a diagonal into a free node: a cell whose four
                    // corners are all blocked is never read, so its centre is not computed.
                    let corner = cj * nxu + ci;
                    if [corner, corner + 1, corner + nxu, corner + nxu + 1]
                        .iter()
                        .all(|&k| block_code[k] != 0)
                    {
                        *blocked = true;
                        continue;
                    }
                    let x = (ci as f64 + 0.5) * pitch_km[0];
                    let corners_km = [corner, corner + 1, corner + nxu, corner + nxu + 1]
                        .map(|k| terrain_km[k] + clearance);
                    if let Some(b) =
                        cell_blocked_from_corners(corners_km, slack_km, ceiling_km, || {
                            terrain.near_wind_shear(x, y)
                        })
                    {
                        *blocked = b;
                        continue;
                    }
                    let z = terrain.ground_km(x, y) + centre_sum(ci) + clearance;
                    *blocked = block_code_at(&terrain, ceiling_km, x, y, z) != 0;
                }
            });

        let leg_len_km = std::array::from_fn(|d| {
            let (di, dj) = DIRS[d];
            (f64::from(di) * pitch_km[0]).hypot(f64::from(dj) * pitch_km[1])
        });
        let max_turn_deg = s.aircraft.max_turn_deg;
        let turn_ok = std::array::from_fn(|h| {
            if h == usize::from(NO_HEADING) {
                return 0xff;
            }
            (0..8).fold(0u8, |m, d| {
                if within_deg(turn_angle_rad(pitch_km, h, d).to_degrees(), max_turn_deg) {
                    m | 1 << d
                } else {
                    m
                }
            })
        });
        let radius_km = s.aircraft.min_turn_radius_km();
        let fillet_tangent_km = (s.aircraft.plan_for_track != 0).then(|| {
            std::array::from_fn(|h| {
                std::array::from_fn(|d| {
                    if h == usize::from(NO_HEADING) || h == d {
                        0.0
                    } else {
                        radius_km * (0.5 * turn_angle_rad(pitch_km, h, d).abs()).tan()
                    }
                })
            })
        });
        let climb = ClimbCheck::new(
            s.aircraft.max_climb_deg,
            s.aircraft.max_dive_deg,
            &leg_len_km,
        );
        let mut legal = vec![0u8; n];
        legal.par_chunks_mut(nxu).enumerate().for_each(|(jj, row)| {
            let j = jj as i64;
            for (ii, out) in row.iter_mut().enumerate() {
                let (i, id) = (ii as i64, jj * nxu + ii);
                let from_km = terrain_km[id] + clearance;
                let mut mask = 0u8;
                for (d, (di, dj)) in DIRS.iter().enumerate() {
                    let (ti, tj) = (i + i64::from(*di), j + i64::from(*dj));
                    if ti < 0 || tj < 0 || ti >= i64::from(nx) || tj >= i64::from(ny) {
                        continue;
                    }
                    let t = (tj * i64::from(nx) + ti) as usize;
                    if block_code[t] != 0 {
                        continue;
                    }
                    if *di != 0 && *dj != 0 {
                        let c = (i.min(ti) + j.min(tj) * cells_x as i64) as usize;
                        if cell_blocked[c] {
                            continue;
                        }
                    }
                    if climb.ok(from_km, terrain_km[t] + clearance, d, leg_len_km[d]) {
                        mask |= 1 << d;
                    }
                }
                *out = mask;
            }
        });
        drop(cell_blocked);

        let snap = |p: [f64; 2]| -> NodeId {
            let i = tolerance::snap_index(p[0], pitch_km[0], nx);
            let j = tolerance::snap_index(p[1], pitch_km[1], ny);
            j * nx + i
        };
        let start = snap(s.mission.start_km);
        let goal = snap(s.mission.goal_km);
        let goal_pos_km = pos(goal as usize);
        let blocked_count = block_code.par_iter().filter(|&&c| c != 0).count();

        let world = Self {
            terrain,
            nx,
            ny,
            pitch_km,
            clearance_km: clearance,
            terrain_km,
            block_code,
            legal,
            leg_len_km,
            turn_ok,
            fillet_tangent_km,
            start_heading: NO_HEADING,
            goal_pos_km,
            start,
            goal,
            reachable: std::sync::OnceLock::new(),
            blocked_count,
            scenario: s,
        };
        let m = &world.scenario.mission;
        for (key, what, node, p) in [
            ("start_km", "start", start, m.start_km),
            ("goal_km", "goal", goal, m.goal_km),
        ] {
            if let Some(reason) = world.block_reason(node) {
                let (i, j) = world.node_ij(node);
                return Err(Invalid {
                    key: KeyPath::keys(&["mission", key]),
                    value: fmt_pair(p),
                    reason: format!("the {what} node ({i}, {j}) is blocked: {reason}"),
                });
            }
        }
        if start == goal {
            return Err(Invalid {
                key: KeyPath::keys(&["mission", "goal_km"]),
                value: fmt_pair(world.scenario.mission.goal_km),
                reason: "snaps to the same node as the start".into(),
            });
        }
        Ok(world)
    }

    /// Whether some walk of feasible legs within the turn limits leads from the start
    /// to the goal ([`crate::reach::goal_reachable`], computed once per world): `false`
    /// proves that no planner finds a path, so none needs to run.
    pub fn goal_reachable(&self) -> bool {
        *self
            .reachable
            .get_or_init(|| crate::reach::goal_reachable(self))
    }

    /// The scenario this world was built from.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
    /// Terrain and threats.
    pub fn terrain(&self) -> &Terrain {
        &self.terrain
    }
    /// Nodes along x.
    pub fn nx(&self) -> u32 {
        self.nx
    }
    /// Nodes along y.
    pub fn ny(&self) -> u32 {
        self.ny
    }
    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.terrain_km.len()
    }
    /// Node spacing `[X/nx, Y/ny]` in km.
    pub fn pitch_km(&self) -> [f64; 2] {
        self.pitch_km
    }
    /// The start node.
    pub fn start(&self) -> NodeId {
        self.start
    }
    /// The goal node.
    pub fn goal(&self) -> NodeId {
        self.goal
    }
    /// `(i, j)` of a node.
    pub fn node_ij(&self, node: NodeId) -> (u32, u32) {
        (node % self.nx, node / self.nx)
    }
    /// The node at `(i, j)`, if inside the grid.
    pub fn node_at(&self, i: u32, j: u32) -> Option<NodeId> {
        (i < self.nx && j < self.ny).then(|| j * self.nx + i)
    }
    /// Ground position `[x, y]` of a node in km.
    pub fn node_pos_km(&self, node: NodeId) -> [f64; 2] {
        let (i, j) = self.node_ij(node);
        [
            f64::from(i) * self.pitch_km[0],
            f64::from(j) * self.pitch_km[1],
        ]
    }
    /// Terrain altitude z1 at a node, km.
    pub fn terrain_km(&self, node: NodeId) -> f64 {
        self.terrain_km[node as usize]
    }
    /// Flight altitude at a node (terrain + clearance), km.
    pub fn altitude_km(&self, node: NodeId) -> f64 {
        self.terrain_km[node as usize] + self.clearance_km
    }
    /// Whether a node can be flown through.
    pub fn is_blocked(&self, node: NodeId) -> bool {
        self.block_code[node as usize] != 0
    }
    /// Why a node is blocked, or `None` when it is free.
    pub fn block_reason(&self, node: NodeId) -> Option<BlockReason> {
        self.reason_of(self.block_code[node as usize], self.altitude_km(node))
    }

    /// The reason behind a block code (see `block_code_at`) at flight altitude `altitude_km`.
    fn reason_of(&self, code: u16, altitude_km: f64) -> Option<BlockReason> {
        reason_for(
            &self.terrain,
            self.scenario.space.ceiling_km,
            code,
            altitude_km,
        )
    }
    /// Number of blocked nodes.
    pub fn blocked_count(&self) -> usize {
        self.blocked_count
    }
    /// Node offset of each direction: the leg from `n` in direction d, when legal
    /// (it then stays inside the grid), ends at `n + offset[d]`.
    pub fn dir_offsets(&self) -> [i64; 8] {
        let nx = i64::from(self.nx);
        std::array::from_fn(|d| i64::from(DIRS[d].0) + i64::from(DIRS[d].1) * nx)
    }
    /// The neighbour of `node` in direction `dir`, if inside the grid.
    pub fn neighbor(&self, node: NodeId, dir: u8) -> Option<NodeId> {
        let (i, j) = self.node_ij(node);
        let (di, dj) = DIRS[usize::from(dir)];
        let ti = i.checked_add_signed(di)?;
        let tj = j.checked_add_signed(dj)?;
        self.node_at(ti, tj)
    }
    /// The direction from `a` to its neighbour `b`, if they are neighbours.
    pub fn dir_between(&self, a: NodeId, b: NodeId) -> Option<u8> {
        (0..8u8).find(|&d| self.neighbor(a, d) == Some(b))
    }
    /// Bit mask of the feasible legs out of `node` (bit d = direction d).
    pub fn legal_mask(&self, node: NodeId) -> u8 {
        self.legal[node as usize]
    }
    /// Bit mask of the directions allowed after arriving with `heading` ([`NO_HEADING`] at the start).
    pub fn turn_mask(&self, heading: u8) -> u8 {
        self.turn_ok[usize::from(heading)]
    }
    /// The most directions any heading's turn mask allows (8 at the start).
    pub fn max_turn_candidates(&self) -> u32 {
        self.turn_ok[..8]
            .iter()
            .map(|m| m.count_ones())
            .max()
            .unwrap_or(0)
    }
    /// Horizontal length of a leg in direction `dir`, km.
    pub fn leg_len_km(&self, dir: u8) -> f64 {
        self.leg_len_km[usize::from(dir)]
    }

    /// The same world, entered at the start with heading `dir` (a replan in flight: the
    /// aircraft is at the start node flying in direction `dir`): every planner then
    /// limits the first leg's turn from it (the turn mask of `dir`) and, under
    /// `plan_for_track`, counts it as a turn needing its fillet, so a replan goes on
    /// straight at its start. `NO_HEADING` (or any value ≥ 8) is the take-off.
    pub fn with_start_heading(mut self, dir: u8) -> Self {
        self.start_heading = dir.min(NO_HEADING);
        self
    }

    /// The heading at the start ([`NO_HEADING`] at take-off).
    pub fn start_heading(&self) -> u8 {
        self.start_heading
    }

    /// Whether the planners plan for the flyable track (`aircraft.plan_for_track`):
    /// then a turn is taken only where its fillet fits ([`World::fillet_step`]).
    pub fn plans_for_track(&self) -> bool {
        self.fillet_tangent_km.is_some()
    }

    /// The fillet tangent length R·tan(Δψ/2) of turning from `heading` into `dir`, km
    /// (0 straight on, from or into no heading, or without `plan_for_track`).
    pub fn fillet_tangent_km(&self, heading: u8, dir: u8) -> f64 {
        match &self.fillet_tangent_km {
            Some(t) if heading <= NO_HEADING && dir < NO_HEADING => {
                t[usize::from(heading)][usize::from(dir)]
            }
            _ => 0.0,
        }
    }

    /// One step of a walk under `plan_for_track`, the track's own rule
    /// ([`crate::track::horizontal`]: on every leg between two corners, the two fillets'
    /// tangent lengths fit): a walk that came in on `heading` has run `fillet.run_km`
    /// straight since its last turn, whose tangent length is `fillet.tangent_km`.
    /// Stepping into `dir` (onto the goal when `into_goal`) is allowed when a turn
    /// there leaves room for both fillets on the leg it ends (`run ≥ t_last + t`) and,
    /// onto the goal, the last leg holds its fillet; returns the state after the step.
    /// Without `plan_for_track` every step is allowed.
    pub fn fillet_step(
        &self,
        heading: u8,
        dir: u8,
        fillet: Fillet,
        into_goal: bool,
    ) -> Option<Fillet> {
        let Some(table) = &self.fillet_tangent_km else {
            return Some(fillet);
        };
        let len = self.leg_len_km[usize::from(dir)];
        let tol = tolerance::LENGTH_TOL_KM;
        if heading == NO_HEADING || heading == dir {
            let run_km = fillet.run_km + len;
            return (!into_goal || run_km + tol >= fillet.tangent_km).then_some(Fillet {
                run_km,
                tangent_km: fillet.tangent_km,
            });
        }
        let t = table[usize::from(heading)][usize::from(dir)];
        let fits = fillet.run_km + tol >= fillet.tangent_km + t && (!into_goal || len + tol >= t);
        fits.then_some(Fillet {
            run_km: len,
            tangent_km: t,
        })
    }

    /// Whether every fillet of `path` fits under `plan_for_track` (always true without
    /// it): [`World::fillet_step`] along the whole path.
    pub fn fillets_fit(&self, path: &[NodeId]) -> bool {
        if !self.plans_for_track() {
            return true;
        }
        let mut heading = NO_HEADING;
        let mut fillet = Fillet::START;
        for (k, w) in path.windows(2).enumerate() {
            let Some(d) = self.dir_between(w[0], w[1]) else {
                return false;
            };
            let into_goal = k + 2 == path.len();
            match self.fillet_step(heading, d, fillet, into_goal) {
                Some(f) => fillet = f,
                None => return false,
            }
            heading = d;
        }
        true
    }
    /// 3D length of the leg from `a` to `b` at flight altitude, km.
    pub fn leg_len_3d_km(&self, a: NodeId, b: NodeId) -> f64 {
        let [xa, ya] = self.node_pos_km(a);
        let [xb, yb] = self.node_pos_km(b);
        let dz = self.altitude_km(b) - self.altitude_km(a);
        ((xb - xa).powi(2) + (yb - ya).powi(2) + dz * dz).sqrt()
    }
    /// hf_j of eq. (10) at a node, km (computed on each call: the η table reads it once
    /// per node).
    pub fn safety_km(&self, node: NodeId) -> f64 {
        let [x, y] = self.node_pos_km(node);
        self.terrain.safety_km(x, y)
    }
    /// d_jG of eq. (7): horizontal distance from a node to the goal node, km.
    pub fn goal_dist_km(&self, node: NodeId) -> f64 {
        let [x, y] = self.node_pos_km(node);
        (x - self.goal_pos_km[0]).hypot(y - self.goal_pos_km[1])
    }
    /// Why the leg from `node` in direction `dir` is (not) flyable.
    pub fn leg_status(&self, node: NodeId, dir: u8) -> LegStatus {
        let Some(t) = self.neighbor(node, dir) else {
            return LegStatus::OutsideGrid;
        };
        if let Some(r) = self.block_reason(t) {
            return LegStatus::TargetBlocked(r);
        }
        let (di, dj) = DIRS[usize::from(dir)];
        if di != 0 && dj != 0 {
            let [x, y] = self.node_pos_km(node);
            let (mx, my) = (
                x + f64::from(di) * self.pitch_km[0] / 2.0,
                y + f64::from(dj) * self.pitch_km[1] / 2.0,
            );
            let z = self.terrain.altitude_km(mx, my) + self.scenario.aircraft.clearance_km;
            let code = block_code_at(&self.terrain, self.scenario.space.ceiling_km, mx, my, z);
            if let Some(reason) = self.reason_of(code, z) {
                return LegStatus::MidpointBlocked(reason);
            }
        }
        let angle_deg = climb_angle_deg(
            self.altitude_km(node),
            self.altitude_km(t),
            self.leg_len_km(dir),
        );
        if !within_deg(angle_deg, self.scenario.aircraft.max_climb_deg) {
            LegStatus::TooSteepClimb { angle_deg }
        } else if !within_deg(-angle_deg, self.scenario.aircraft.max_dive_deg) {
            LegStatus::TooSteepDive {
                angle_deg: -angle_deg,
            }
        } else {
            LegStatus::Feasible
        }
    }
    /// Horizontal length of a node path, km: the sum of its legs' lengths in order
    /// (so every planner reports bit-identical lengths for the same path).
    pub fn path_length_km(&self, nodes: &[NodeId]) -> f64 {
        nodes
            .windows(2)
            .map(|w| {
                self.dir_between(w[0], w[1])
                    .map_or(f64::NAN, |d| self.leg_len_km(d))
            })
            .sum()
    }
    /// 3D length of a node path at flight altitude, km.
    pub fn path_length_3d_km(&self, nodes: &[NodeId]) -> f64 {
        nodes
            .windows(2)
            .map(|w| self.leg_len_3d_km(w[0], w[1]))
            .sum()
    }
    /// Waypoints `[x, y, z]` of a node path at flight altitude, km.
    pub fn waypoints_km(&self, nodes: &[NodeId]) -> Vec<[f64; 3]> {
        nodes
            .iter()
            .map(|&n| {
                let [x, y] = self.node_pos_km(n);
                [x, y, self.altitude_km(n)]
            })
            .collect()
    }
}

/// The reason behind a block code (see `block_code_at`) at flight altitude `altitude_km`.
fn reason_for(
    terrain: &Terrain,
    ceiling_km: f64,
    code: u16,
    altitude_km: f64,
) -> Option<BlockReason> {
    match code {
        0 => None,
        1 => Some(BlockReason::AboveCeiling {
            altitude_km,
            ceiling_km,
        }),
        c => {
            let index = usize::from(c - 2);
            let top_km = terrain
                .wind_shears
                .get(index)
                .map_or(f64::NAN, |w| w.height_km);
            Some(BlockReason::WindShear {
                index,
                altitude_km,
                top_km,
            })
        }
    }
}

impl World {
    /// The checks of [`World::new`] that concern the mission alone, at the cost of two
    /// nodes instead of the whole grid: the start and goal nodes are not blocked, and they
    /// are not the same node. `World::new` of a valid scenario fails exactly when this
    /// does, with the same error (tests/properties.rs holds them to it), so the app can
    /// refuse an edit at once and build the edited world of a large grid off the UI thread.
    pub fn check_endpoints(scenario: &Scenario) -> Result<(), Invalid> {
        let s = scenario;
        Terrain::check(s)?;
        let terrain = Terrain::new(s);
        let [nx, ny] = s.space.grid;
        let pitch_km = [
            s.space.extent_km[0] / f64::from(nx),
            s.space.extent_km[1] / f64::from(ny),
        ];
        let snap = |p: [f64; 2]| {
            (
                tolerance::snap_index(p[0], pitch_km[0], nx),
                tolerance::snap_index(p[1], pitch_km[1], ny),
            )
        };
        let m = &s.mission;
        let (start, goal) = (snap(m.start_km), snap(m.goal_km));
        for (key, what, (i, j), p) in [
            ("start_km", "start", start, m.start_km),
            ("goal_km", "goal", goal, m.goal_km),
        ] {
            let (x, y) = (f64::from(i) * pitch_km[0], f64::from(j) * pitch_km[1]);
            let z = terrain.altitude_km(x, y) + s.aircraft.clearance_km;
            let code = block_code_at(&terrain, s.space.ceiling_km, x, y, z);
            if let Some(reason) = reason_for(&terrain, s.space.ceiling_km, code, z) {
                return Err(Invalid {
                    key: KeyPath::keys(&["mission", key]),
                    value: fmt_pair(p),
                    reason: format!("the {what} node ({i}, {j}) is blocked: {reason}"),
                });
            }
        }
        if start == goal {
            return Err(Invalid {
                key: KeyPath::keys(&["mission", "goal_km"]),
                value: fmt_pair(m.goal_km),
                reason: "snaps to the same node as the start".into(),
            });
        }
        Ok(())
    }
}

/// Climb angle of a leg of horizontal length `len_km` from altitude `from_km` to `to_km`,
/// degrees (negative for a dive).
pub fn climb_angle_deg(from_km: f64, to_km: f64, len_km: f64) -> f64 {
    ((to_km - from_km) / len_km).atan().to_degrees()
}

/// [`Terrain::altitude_km`]'s sum of eq. (1)'s kept terms, bit for bit the same, a row
/// at a time: a peak whose `dy²` is already beyond its cut-off is left out of the whole
/// row, and the others visit only the columns they can reach.
struct PeakRows<'a> {
    peaks: &'a [crate::scenario::Peak],
    /// Each peak's [`cutoff_q`](crate::terrain::cutoff_q).
    cut_q: Vec<f64>,
}

impl<'a> PeakRows<'a> {
    fn new(terrain: &'a Terrain) -> Self {
        let n = terrain.peaks.len();
        Self {
            peaks: &terrain.peaks,
            cut_q: terrain
                .peaks
                .iter()
                .map(|p| crate::terrain::cutoff_q(p.height_km, n))
                .collect(),
        }
    }

    /// The peaks whose term reaches the row at `y`, in order, with their `dy²`.
    fn active(&self, y_km: f64) -> Vec<(usize, f64)> {
        self.peaks
            .iter()
            .enumerate()
            .filter_map(|(m, p)| {
                let dy = (y_km - p.center_km[1]) / p.spread_km[1];
                let b = dy * dy;
                (b <= self.cut_q[m]).then_some((m, b))
            })
            .collect()
    }

    /// Peak `m`'s kept term at `x`, given its `dy²`.
    #[inline]
    fn term(&self, m: usize, b: f64, x_km: f64) -> Option<f64> {
        let p = &self.peaks[m];
        let dx = (x_km - p.center_km[0]) / p.spread_km[0];
        crate::terrain::kept_term(p, dx * dx, b, self.cut_q[m])
    }

    /// The sum at every point `x = (i + offset) · pitch` of a row, into `out`: each
    /// active peak adds its terms, in peak order, over the columns it reaches (one
    /// more on each side than its cut-off's width; each is still tested exactly).
    fn row_sums(&self, active: &[(usize, f64)], pitch_x_km: f64, offset: f64, out: &mut [f64]) {
        let zero: f64 = std::iter::empty::<f64>().sum();
        out.fill(zero);
        let nx = out.len();
        for &(m, b) in active {
            let p = &self.peaks[m];
            let half_km = p.spread_km[0] * (self.cut_q[m] - b).max(0.0).sqrt();
            let column = |x_km: f64| x_km / pitch_x_km - offset;
            let lo = ((column(p.center_km[0] - half_km)).floor() - 1.0).max(0.0) as usize;
            let hi = (((column(p.center_km[0] + half_km)).ceil() + 2.0).max(0.0) as usize).min(nx);
            for (i, z) in out.iter_mut().enumerate().take(hi).skip(lo) {
                if let Some(t) = self.term(m, b, (i as f64 + offset) * pitch_x_km) {
                    *z += t;
                }
            }
        }
    }
}

/// [`tolerance::climb_ok`] of [`climb_angle_deg`], with the `atan` skipped where the
/// slope is clearly (relative 10⁻⁹) inside or outside the limits' tangents.
///
/// The clear cases compare the height change with per-direction thresholds
/// (tangent × margin × leg length), so no division is needed either: the thresholds
/// are within a few ulps of the band's edges, 10⁷ times closer than the band is wide,
/// and anything inside the band goes to the exact test.
struct ClimbCheck {
    max_climb_deg: f64,
    max_dive_deg: f64,
    /// Per direction, when both limits are in (0°, 89°): the height change below which a
    /// leg clearly climbs within the limit, the one above which it clearly dives within
    /// it, and the two beyond which it clearly does not.
    thresholds: Option<[ClimbThresholds; 8]>,
}

#[derive(Clone, Copy)]
struct ClimbThresholds {
    up_in_km: f64,
    down_in_km: f64,
    up_out_km: f64,
    down_out_km: f64,
}

impl ClimbCheck {
    const MARGIN: f64 = 1e-9;

    fn new(max_climb_deg: f64, max_dive_deg: f64, leg_len_km: &[f64; 8]) -> Self {
        let (up, down) = (
            max_climb_deg + tolerance::ANGLE_TOL_DEG,
            max_dive_deg + tolerance::ANGLE_TOL_DEG,
        );
        let usable = |a: f64| a > 0.0 && a < 89.0;
        let thresholds = (usable(up) && usable(down)).then(|| {
            let (up, down) = (up.to_radians().tan(), down.to_radians().tan());
            leg_len_km.map(|len| ClimbThresholds {
                up_in_km: up * (1.0 - Self::MARGIN) * len,
                down_in_km: -down * (1.0 - Self::MARGIN) * len,
                up_out_km: up * (1.0 + Self::MARGIN) * len,
                down_out_km: -down * (1.0 + Self::MARGIN) * len,
            })
        });
        Self {
            max_climb_deg,
            max_dive_deg,
            thresholds,
        }
    }

    /// Whether the leg in direction `dir` (of length `len_km`) from `from_km` to `to_km`
    /// keeps within the climb and dive limits.
    #[inline]
    fn ok(&self, from_km: f64, to_km: f64, dir: usize, len_km: f64) -> bool {
        if let Some(t) = &self.thresholds {
            let t = t[dir];
            let dz = to_km - from_km;
            if dz < t.up_in_km && dz > t.down_in_km {
                return true;
            }
            if dz > t.up_out_km || dz < t.down_out_km {
                return false;
            }
        }
        tolerance::climb_ok(
            climb_angle_deg(from_km, to_km, len_km),
            self.max_climb_deg,
            self.max_dive_deg,
        )
    }
}

/// A cell centre's blocked state from its corners' flight altitudes alone, where
/// they decide it: the centre's altitude is within `slack_km` of each corner's, so
/// it is above the ceiling if the highest corner is more than `slack_km` above it, and
/// below it if the lowest is more than `slack_km` below and no cylinder is `near`.
/// `None`: only the centre's own altitude decides.
#[inline]
fn cell_blocked_from_corners(
    corners_km: [f64; 4],
    slack_km: f64,
    ceiling_km: f64,
    near: impl FnOnce() -> bool,
) -> Option<bool> {
    let lowest = corners_km.iter().copied().fold(f64::INFINITY, f64::min);
    let highest = corners_km.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if highest - slack_km > ceiling_km + tolerance::LENGTH_TOL_KM {
        Some(true)
    } else if lowest + slack_km < ceiling_km && !near() {
        Some(false)
    } else {
        None
    }
}

/// How far a cell centre's terrain can lie from each of its corners', km: the slope
/// bound of eq. (1)'s peaks plus the DEM's, times half the cell's diagonal, with margins.
fn cell_slack_km(terrain: &Terrain, pitch_km: [f64; 2]) -> f64 {
    let dem = terrain.dem_slope_bound();
    let peaks = terrain_slope_bound(terrain);
    // Without a DEM, the paper's expression bit for bit.
    let slope = if terrain.dem.is_some() {
        peaks + dem
    } else {
        peaks
    };
    slope * 0.5 * pitch_km[0].hypot(pitch_km[1]) * (1.0 + 1e-9) + 1e-9
}

/// A bound on |∇z1| of eq. (1): each peak's slope is at most √(2/e)·|h|/min(x_s, y_s)
/// (at distance 1/√2 in spread units), and the slopes add up.
fn terrain_slope_bound(terrain: &Terrain) -> f64 {
    // √(2/e) = 0.857 763 88…, rounded up.
    const GAUSS_SLOPE_MAX: f64 = 0.857_763_9;
    terrain
        .peaks
        .iter()
        .map(|p| GAUSS_SLOPE_MAX * p.height_km.abs() / p.spread_km[0].min(p.spread_km[1]))
        .sum()
}

fn block_code_at(terrain: &Terrain, ceiling_km: f64, x: f64, y: f64, z: f64) -> u16 {
    if !within_km(z, ceiling_km) {
        1
    } else {
        terrain
            .wind_shear_at(x, y, z)
            .map_or(0, |k| 2 + k.min(usize::from(u16::MAX - 2)) as u16)
    }
}

/// Angle between the leg directions `a` and `b` on a grid of the given pitch, radians.
fn turn_angle_rad(pitch_km: [f64; 2], a: usize, b: usize) -> f64 {
    let v = |d: usize| {
        (
            f64::from(DIRS[d].0) * pitch_km[0],
            f64::from(DIRS[d].1) * pitch_km[1],
        )
    };
    let (ax, ay) = v(a);
    let (bx, by) = v(b);
    let cos = (ax * bx + ay * by) / (ax.hypot(ay) * bx.hypot(by));
    cos.clamp(-1.0, 1.0).acos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Peak;

    /// The corner shortcut for cell centres never disagrees with the centre's own
    /// eq. (1), on random steep and gentle terrains at coarse and fine pitches.
    #[test]
    fn cell_shortcut_agrees_with_the_centre_altitude() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(11);
        let mut decided = [0usize; 2];
        for _ in 0..60 {
            let mut s = Scenario::paper();
            let side = rng.random_range(8..160u32);
            s.space.grid = [side, rng.random_range(8..160u32)];
            s.space.ceiling_km = rng.random_range(1.0..6.0);
            s.aircraft.clearance_km = rng.random_range(0.0..0.5);
            let pitch = [
                s.space.extent_km[0] / f64::from(s.space.grid[0]),
                s.space.extent_km[1] / f64::from(s.space.grid[1]),
            ];
            let sharp = rng.random_bool(0.5);
            if sharp {
                s.peaks.truncate(rng.random_range(1..3));
            }
            for p in &mut s.peaks {
                if sharp {
                    // A narrow peak whose top, at a cell centre, just clears or just
                    // breaks the ceiling while its cell's corners stay far lower.
                    let cell = [0, 1].map(|a| {
                        (f64::from(rng.random_range(1..s.space.grid[a] - 2)) + 0.5) * pitch[a]
                    });
                    p.center_km = cell;
                    p.spread_km = [0, 1].map(|a| pitch[a] * rng.random_range(0.3..2.0));
                    p.height_km =
                        s.space.ceiling_km - s.aircraft.clearance_km + rng.random_range(-0.3..0.3);
                } else {
                    p.height_km = rng.random_range(0.2..7.0);
                    p.spread_km = [rng.random_range(0.3..20.0), rng.random_range(0.3..20.0)];
                }
            }
            let terrain = Terrain::new(&s);
            let slack = cell_slack_km(&terrain, pitch);
            let c = s.aircraft.clearance_km;
            let z = |x: f64, y: f64| terrain.altitude_km(x, y) + c;
            for cj in 0..s.space.grid[1] - 1 {
                for ci in 0..s.space.grid[0] - 1 {
                    let (x0, y0) = (f64::from(ci) * pitch[0], f64::from(cj) * pitch[1]);
                    let (x1, y1) = (x0 + pitch[0], y0 + pitch[1]);
                    let (x, y) = (x0 + 0.5 * pitch[0], y0 + 0.5 * pitch[1]);
                    let corners = [z(x0, y0), z(x1, y0), z(x0, y1), z(x1, y1)];
                    let exact = block_code_at(&terrain, s.space.ceiling_km, x, y, z(x, y)) != 0;
                    if let Some(b) =
                        cell_blocked_from_corners(corners, slack, s.space.ceiling_km, || {
                            terrain.near_wind_shear(x, y)
                        })
                    {
                        decided[usize::from(b)] += 1;
                        assert_eq!(b, exact, "cell ({ci}, {cj}) of a {:?} grid", s.space.grid);
                    }
                }
            }
        }
        // Both shortcuts must be taken, or this tests nothing.
        assert!(decided[0] > 10_000 && decided[1] > 500, "{decided:?}");
    }

    /// The same for a DEM: rough random samples (cliffs of up to 600 m between
    /// neighbours) under grids coarser and finer than the DEM, with peaks on top; the
    /// DEM's slope bound must hold between the corners and the centre of every cell.
    #[test]
    fn cell_shortcut_agrees_with_the_centre_altitude_over_a_dem() {
        use rand::{RngExt, SeedableRng};
        use std::sync::Arc;
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(17);
        let mut decided = [0usize; 2];
        let mut undecided = 0usize;
        for round in 0..24 {
            let (w, h) = (rng.random_range(3..60usize), rng.random_range(3..60usize));
            let step = 0.002;
            let heights: Vec<f32> = (0..w * h)
                .map(|_| rng.random_range(0.0..if round % 2 == 0 { 600.0 } else { 60.0 }))
                .collect();
            let dem = crate::dem::Dem::from_samples(
                "rough".into(),
                w,
                h,
                heights,
                [8.0, 46.0 + (h - 1) as f64 * step],
                [step, step],
            )
            .unwrap();
            let mut s = Scenario::paper();
            s.geo = Some(crate::geo::GeoRef {
                origin_lat_deg: 46.0 + step * 0.3,
                origin_lon_deg: 8.0 + step * 0.3,
                origin_amsl_m: 100.0,
            });
            // Within the DEM: its width is w·0.153 km east, h·0.222 km north.
            s.space.extent_km = [(w as f64 - 1.5) * 0.13, (h as f64 - 1.5) * 0.19];
            s.space.grid = [rng.random_range(3..90u32), rng.random_range(3..90u32)];
            s.space.ceiling_km = rng.random_range(0.05..0.8);
            s.aircraft.clearance_km = rng.random_range(0.0..0.1);
            s.peaks.truncate(2);
            for p in &mut s.peaks {
                p.center_km = [0.5 * s.space.extent_km[0], 0.5 * s.space.extent_km[1]];
                p.height_km = rng.random_range(0.0..0.3);
                p.spread_km = [0.3, 0.5];
            }
            s.space.terrain = Some(crate::scenario::TerrainSource {
                dem: "rough".into(),
                dem_fill: crate::dem::DemFill::None,
                loaded: crate::scenario::LoadedDem::new(Arc::new(dem)),
            });
            Terrain::check(&s).unwrap();
            let terrain = Terrain::new(&s);
            let pitch = s.space.pitch_km();
            let slack = cell_slack_km(&terrain, pitch);
            let c = s.aircraft.clearance_km;
            let z = |x: f64, y: f64| terrain.altitude_km(x, y) + c;
            for cj in 0..s.space.grid[1] - 1 {
                for ci in 0..s.space.grid[0] - 1 {
                    let (x0, y0) = (f64::from(ci) * pitch[0], f64::from(cj) * pitch[1]);
                    let (x1, y1) = (x0 + pitch[0], y0 + pitch[1]);
                    let (x, y) = (x0 + 0.5 * pitch[0], y0 + 0.5 * pitch[1]);
                    let corners = [z(x0, y0), z(x1, y0), z(x0, y1), z(x1, y1)];
                    // The bound itself, against every corner.
                    for k in corners {
                        assert!((z(x, y) - k).abs() <= slack, "cell ({ci}, {cj})");
                    }
                    let exact = block_code_at(&terrain, s.space.ceiling_km, x, y, z(x, y)) != 0;
                    match cell_blocked_from_corners(corners, slack, s.space.ceiling_km, || {
                        terrain.near_wind_shear(x, y)
                    }) {
                        Some(b) => {
                            decided[usize::from(b)] += 1;
                            assert_eq!(b, exact, "cell ({ci}, {cj}) of {:?}", s.space.grid);
                        }
                        None => undecided += 1,
                    }
                }
            }
        }
        assert!(
            decided[0] > 1000 && decided[1] > 100 && undecided > 100,
            "{decided:?} {undecided}"
        );
    }

    /// Over a DEM too, the grid's terrain is the point-wise terrain bit for bit, and
    /// the legal masks agree with `leg_status` (which evaluates each midpoint itself).
    #[test]
    fn dem_terrain_is_the_point_wise_terrain_bit_for_bit() {
        use std::sync::Arc;
        let (w, h, step) = (40usize, 50usize, 0.002);
        let heights: Vec<f32> = (0..w * h)
            .map(|k| (300 + (k * 7919) % 400) as f32 * 0.75)
            .collect();
        let dem = crate::dem::Dem::from_samples(
            "ridges".into(),
            w,
            h,
            heights,
            [8.0, 46.0 + (h - 1) as f64 * step],
            [step, step],
        )
        .unwrap();
        let mut s = Scenario::paper();
        s.geo = Some(crate::geo::GeoRef {
            origin_lat_deg: 46.001,
            origin_lon_deg: 8.001,
            origin_amsl_m: 250.0,
        });
        s.space.extent_km = [5.5, 10.0];
        s.space.grid = [37, 61];
        s.space.ceiling_km = 0.45;
        s.aircraft.clearance_km = 0.05;
        s.mission.start_km = [0.0, 0.0];
        s.mission.goal_km = [5.0, 9.0];
        for p in &mut s.peaks {
            p.center_km = [2.0, 5.0];
            p.spread_km = [0.7, 1.1];
            p.height_km = 0.05;
        }
        s.space.terrain = Some(crate::scenario::TerrainSource {
            dem: "ridges".into(),
            dem_fill: crate::dem::DemFill::None,
            loaded: crate::scenario::LoadedDem::new(Arc::new(dem)),
        });
        let Ok(world) = World::new(&s) else {
            panic!("the start or goal is blocked")
        };
        let t = world.terrain();
        assert!(t.dem.is_some());
        for node in 0..world.node_count() as NodeId {
            let [x, y] = world.node_pos_km(node);
            assert_eq!(
                world.terrain_km(node).to_bits(),
                t.altitude_km(x, y).to_bits()
            );
        }
        let mut legs = [0usize; 2];
        for node in 0..world.node_count() as NodeId {
            for d in 0..8u8 {
                let feasible = world.leg_status(node, d) == LegStatus::Feasible;
                assert_eq!(
                    world.legal_mask(node) >> d & 1 == 1,
                    feasible,
                    "node {node} dir {d}"
                );
                legs[usize::from(feasible)] += 1;
            }
        }
        assert!(legs[0] > 1000 && legs[1] > 1000, "{legs:?}");
    }

    #[test]
    fn turn_mask_allows_45_degrees_on_a_square_grid() {
        let w = World::new(&Scenario::paper()).unwrap();
        // heading E (0): E, NE, SE allowed.
        assert_eq!(w.turn_mask(0), 0b1000_0011);
        assert_eq!(w.turn_mask(NO_HEADING), 0xff);
    }

    #[test]
    fn terrain_is_eq1_bit_for_bit() {
        let mut s = Scenario::paper();
        s.space.grid = [97, 41];
        let w = World::new(&s).unwrap();
        for node in 0..w.node_count() as NodeId {
            let [x, y] = w.node_pos_km(node);
            assert_eq!(
                w.terrain_km(node).to_bits(),
                w.terrain().altitude_km(x, y).to_bits()
            );
            assert_eq!(
                w.altitude_km(node).to_bits(),
                (w.terrain().altitude_km(x, y) + s.aircraft.clearance_km).to_bits()
            );
        }
    }

    /// Many narrow peaks, some off the map, some of height 0: most terms are left out
    /// at most nodes, and the grid's row-at-a-time sums are still bit for bit the
    /// point-wise eq. (1), at the nodes and at the cell centres (the blocked diagonals
    /// equal a direct test of each centre).
    #[test]
    fn culled_terrain_is_the_same_on_the_grid_and_point_wise() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(3);
        let mut s = Scenario::paper();
        s.space.grid = [131, 89];
        s.space.ceiling_km = 1.2;
        s.aircraft.clearance_km = 0.05;
        s.mission.start_km = [0.0, 0.0];
        s.peaks = (0..400)
            .map(|k| Peak {
                center_km: [
                    rng.random_range(-20.0..120.0),
                    rng.random_range(-20.0..120.0),
                ],
                height_km: if k % 50 == 0 {
                    0.0
                } else {
                    rng.random_range(0.05..1.5)
                },
                spread_km: [rng.random_range(0.2..4.0), rng.random_range(0.2..4.0)],
            })
            .collect();
        s.peaks.push(Peak {
            center_km: [0.0, 0.0],
            height_km: 0.0,
            spread_km: [1.0, 1.0],
        });
        let Ok(w) = World::new(&s) else {
            panic!("the start or goal is blocked: pick another seed")
        };
        let t = w.terrain();
        let cut = crate::terrain::cutoff_q(1.0, s.peaks.len());
        let mut left_out = 0usize;
        for node in 0..w.node_count() as NodeId {
            let [x, y] = w.node_pos_km(node);
            assert_eq!(w.terrain_km(node).to_bits(), t.altitude_km(x, y).to_bits());
            left_out += s
                .peaks
                .iter()
                .filter(|p| {
                    let q = ((x - p.center_km[0]) / p.spread_km[0]).powi(2)
                        + ((y - p.center_km[1]) / p.spread_km[1]).powi(2);
                    q > cut
                })
                .count();
        }
        assert!(
            left_out > w.node_count() * 300,
            "the cut-off is exercised: {left_out}"
        );
        let pitch = w.pitch_km();
        let mut diagonals = [0usize; 2];
        for node in 0..w.node_count() as NodeId {
            let (i, j) = w.node_ij(node);
            if i + 1 >= w.nx() || j + 1 >= w.ny() || w.is_blocked(node) {
                continue;
            }
            let ne = w.node_at(i + 1, j + 1).unwrap();
            if w.is_blocked(ne) {
                continue;
            }
            let (x, y) = (
                (f64::from(i) + 0.5) * pitch[0],
                (f64::from(j) + 0.5) * pitch[1],
            );
            let z = t.altitude_km(x, y) + s.aircraft.clearance_km;
            let centre_blocked = block_code_at(t, s.space.ceiling_km, x, y, z) != 0;
            let (from, to) = (w.altitude_km(node), w.altitude_km(ne));
            let climb_ok = tolerance::climb_ok(
                climb_angle_deg(from, to, w.leg_len_km(1)),
                s.aircraft.max_climb_deg,
                s.aircraft.max_dive_deg,
            );
            if climb_ok {
                let legal = w.legal_mask(node) >> 1 & 1 == 1;
                assert_eq!(legal, !centre_blocked, "the diagonal from ({i}, {j})");
                diagonals[usize::from(centre_blocked)] += 1;
            }
        }
        assert!(diagonals[0] > 100 && diagonals[1] > 10, "{diagonals:?}");
    }

    #[test]
    fn the_world_and_its_eta_table_do_not_depend_on_the_thread_count() {
        use crate::colony::{Heuristic, HeuristicKind};
        let mut s = Scenario::paper();
        s.space.grid = [123, 77];
        let build = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    let w = World::new(&s).unwrap();
                    let h = Heuristic::new(&w, HeuristicKind::Safety, 0.3, 1.5);
                    (w, h)
                })
        };
        let (w1, h1) = build(1);
        let (w3, h3) = build(3);
        for node in 0..w1.node_count() as NodeId {
            assert_eq!(w1.terrain_km(node).to_bits(), w3.terrain_km(node).to_bits());
            assert_eq!(w1.legal_mask(node), w3.legal_mask(node));
            assert_eq!(w1.block_reason(node), w3.block_reason(node));
            for d in 0..8 {
                assert_eq!(h1.eta_pow(node, d).to_bits(), h3.eta_pow(node, d).to_bits());
            }
        }
    }

    #[test]
    fn legal_mask_agrees_with_leg_status() {
        let w = World::new(&Scenario::paper()).unwrap();
        for node in 0..w.node_count() as NodeId {
            for d in 0..8u8 {
                let feasible = w.leg_status(node, d) == LegStatus::Feasible;
                assert_eq!(
                    w.legal_mask(node) >> d & 1 == 1,
                    feasible,
                    "node {node} dir {d}"
                );
            }
        }
    }
}
