//! An independent feasibility check of a finished path, written from the
//! scenario's rules alone (eq. (1)'s terrain, a DEM's samples interpolated here by
//! the definition of [`crate::dem`], the cylinders, the aircraft's limits; it does not
//! use the [`World`]'s precomputed terrain or masks), so that tests can
//! hold every planner to the rules, and `iaca check --plan` can judge any plan.
//!
//! It shares only the [`tolerance`] with the planners: every
//! limit is compared through the same functions.
//!
//! Numbering: nodes are numbered from 0 (the start); leg `k` (from 1) flies from
//! node `k − 1` to node `k`.

use std::fmt;

use crate::params::fmt_short;
use crate::plan::PlanRecord;
use crate::scenario::Scenario;
use crate::terrain::Terrain;
use crate::tolerance::{self, within_deg, within_km};
use crate::world::{NodeId, World};

/// Stated lengths and altitudes of a plan must agree with the recomputed ones to this, km.
pub const STATED_TOL_KM: f64 = 1e-6;

/// Why a point of a path cannot be flown through.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// Terrain + clearance above the ceiling.
    AboveCeiling {
        /// Flight altitude there, km.
        altitude_km: f64,
        /// The ceiling, km.
        ceiling_km: f64,
    },
    /// Inside a wind-shear cylinder (rim and top included).
    WindShear {
        /// Which cylinder (0-based, as in the file).
        index: usize,
        /// Horizontal distance to its axis, km.
        distance_km: f64,
        /// Its radius, km.
        radius_km: f64,
        /// Flight altitude there, km.
        altitude_km: f64,
        /// Its top, km.
        top_km: f64,
    },
}

impl fmt::Display for Block {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::AboveCeiling {
                altitude_km,
                ceiling_km,
            } => write!(
                f,
                "flight altitude {altitude_km:.3} km is above the ceiling {ceiling_km} km"
            ),
            Self::WindShear {
                index,
                distance_km,
                radius_km,
                altitude_km,
                top_km,
            } => write!(
                f,
                "inside wind_shear[{index}]: {distance_km:.3} km from its axis (radius {radius_km} km) \
                 at flight altitude {altitude_km:.3} km (top {top_km} km)"
            ),
        }
    }
}

/// One broken rule.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// The path has no node.
    Empty,
    /// The first node is not the start node.
    WrongStart {
        /// The path's first node `(i, j)`.
        node: [i64; 2],
        /// The start node.
        expected: [u32; 2],
    },
    /// The last node is not the goal node.
    WrongGoal {
        /// The path's last node.
        node: [i64; 2],
        /// The goal node.
        expected: [u32; 2],
    },
    /// A node lies outside the grid.
    OutsideGrid {
        /// Its number in the path.
        index: usize,
        /// The node.
        node: [i64; 2],
        /// The grid `[nx, ny]`.
        grid: [u32; 2],
    },
    /// A node is visited a second time.
    Revisit {
        /// Its number in the path (the second visit).
        index: usize,
        /// The node.
        node: [i64; 2],
        /// Its number at the first visit.
        first: usize,
    },
    /// A node is blocked.
    NodeBlocked {
        /// Its number in the path.
        index: usize,
        /// The node.
        node: [i64; 2],
        /// Why.
        block: Block,
    },
    /// Consecutive nodes are not grid neighbours.
    NotNeighbour {
        /// The leg.
        leg: usize,
        /// Its first node.
        from: [i64; 2],
        /// Its second node.
        to: [i64; 2],
    },
    /// A diagonal leg passes over a blocked cell centre.
    DiagonalBlocked {
        /// The leg.
        leg: usize,
        /// The cell centre, km.
        midpoint_km: [f64; 2],
        /// Why it is blocked.
        block: Block,
    },
    /// A leg climbs more steeply than `max_climb_deg`.
    Climb {
        /// The leg.
        leg: usize,
        /// Its climb angle.
        angle_deg: f64,
        /// The limit.
        limit_deg: f64,
    },
    /// A leg dives more steeply than `max_dive_deg`.
    Dive {
        /// The leg.
        leg: usize,
        /// Its dive angle (positive).
        angle_deg: f64,
        /// The limit.
        limit_deg: f64,
    },
    /// The heading changes by more than `max_turn_deg` at a node.
    Turn {
        /// The node's number in the path.
        index: usize,
        /// The node.
        node: [i64; 2],
        /// The heading change.
        angle_deg: f64,
        /// The limit.
        limit_deg: f64,
    },
    /// Under `aircraft.plan_for_track`: a straight stretch between two turns (or from
    /// the start to the first turn, or from the last turn to the goal) is shorter than
    /// the fillets of the minimum turn radius at its ends need, R·tan(Δψ/2) each.
    FilletsDoNotFit {
        /// The path's number of the node where the stretch ends.
        index: usize,
        /// That node.
        node: [i64; 2],
        /// The stretch's length.
        stretch_km: f64,
        /// What its fillets need.
        needed_km: f64,
        /// The minimum turn radius.
        radius_km: f64,
    },
    /// The path is longer than `max_range_km` (reported at the first leg past it).
    Range {
        /// The leg where the range is exceeded.
        leg: usize,
        /// The length flown up to the end of that leg.
        length_km: f64,
        /// The limit.
        limit_km: f64,
    },
    /// A plan states a length that is not the path's.
    StatedLength {
        /// `length_km` or `length_3d_km`.
        key: &'static str,
        /// As stated.
        stated_km: f64,
        /// As recomputed.
        actual_km: f64,
    },
    /// A plan's waypoint is not at its node's ground position.
    MovedWaypoint {
        /// The node's number.
        index: usize,
        /// The node.
        node: [i64; 2],
        /// The waypoint's `[x, y]`, km.
        stated_km: [f64; 2],
        /// The node's position, km.
        actual_km: [f64; 2],
    },
    /// A plan's waypoint altitude is not the flight altitude (terrain + clearance).
    WrongAltitude {
        /// The node's number.
        index: usize,
        /// The node.
        node: [i64; 2],
        /// As stated, km.
        stated_km: f64,
        /// Terrain + clearance, km.
        actual_km: f64,
    },
    /// A plan lists a different number of waypoints than nodes.
    WaypointCount {
        /// Waypoints listed.
        waypoints: usize,
        /// Nodes listed.
        nodes: usize,
    },
    /// A plan's `found` disagrees with its nodes or with what the exact search proves.
    Found {
        /// What is wrong.
        what: String,
    },
}

fn ij(n: [i64; 2]) -> String {
    format!("({}, {})", n[0], n[1])
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Empty => f.write_str("the path has no node"),
            Self::WrongStart { node, expected } => write!(
                f,
                "wrong start: the path starts at node {}, the start is node ({}, {})",
                ij(*node),
                expected[0],
                expected[1]
            ),
            Self::WrongGoal { node, expected } => write!(
                f,
                "wrong goal: the path ends at node {}, the goal is node ({}, {})",
                ij(*node),
                expected[0],
                expected[1]
            ),
            Self::OutsideGrid { index, node, grid } => write!(
                f,
                "node {index} {} is outside the {} × {} grid",
                ij(*node),
                grid[0],
                grid[1]
            ),
            Self::Revisit { index, node, first } => write!(
                f,
                "revisit: node {index} {} was already visited as node {first}",
                ij(*node)
            ),
            Self::NodeBlocked { index, node, block } => {
                write!(f, "node {index} {} is blocked: {block}", ij(*node))
            }
            Self::NotNeighbour { leg, from, to } => write!(
                f,
                "leg {leg} {} → {} joins nodes that are not grid neighbours",
                ij(*from),
                ij(*to)
            ),
            Self::DiagonalBlocked {
                leg,
                midpoint_km,
                block,
            } => write!(
                f,
                "leg {leg} is a diagonal through the blocked cell centre ({}, {}) km: {block}",
                midpoint_km[0], midpoint_km[1]
            ),
            Self::Climb {
                leg,
                angle_deg,
                limit_deg,
            } => write!(
                f,
                "leg {leg} climbs at {angle_deg:.3}°, above max_climb_deg = {limit_deg}°"
            ),
            Self::Dive {
                leg,
                angle_deg,
                limit_deg,
            } => write!(
                f,
                "leg {leg} dives at {angle_deg:.3}°, above max_dive_deg = {limit_deg}°"
            ),
            Self::Turn {
                index,
                node,
                angle_deg,
                limit_deg,
            } => write!(
                f,
                "turn of {angle_deg:.3}° at node {index} {}, above max_turn_deg = {limit_deg}°",
                ij(*node)
            ),
            Self::FilletsDoNotFit {
                index,
                node,
                stretch_km,
                needed_km,
                radius_km,
            } => write!(
                f,
                "the straight stretch ending at node {index} {} is {stretch_km:.4} km, \
                 its fillets of radius {radius_km:.4} km need {needed_km:.4} km \
                 (aircraft.plan_for_track = 1)",
                ij(*node)
            ),
            Self::Range {
                leg,
                length_km,
                limit_km,
            } => write!(
                f,
                "range: {length_km:.3} km flown by the end of leg {leg}, above max_range_km = {limit_km} km"
            ),
            Self::StatedLength {
                key,
                stated_km,
                actual_km,
            } => write!(
                f,
                "{key} is stated as {} km, but the path's length is {} km",
                fmt_short(*stated_km),
                fmt_short(*actual_km)
            ),
            Self::MovedWaypoint {
                index,
                node,
                stated_km,
                actual_km,
            } => write!(
                f,
                "waypoint {index} ({}, {}) km is not at node {}, which lies at ({}, {}) km",
                fmt_short(stated_km[0]),
                fmt_short(stated_km[1]),
                ij(*node),
                fmt_short(actual_km[0]),
                fmt_short(actual_km[1])
            ),
            Self::WrongAltitude {
                index,
                node,
                stated_km,
                actual_km,
            } => write!(
                f,
                "waypoint {index} at node {} states altitude {} km, the flight altitude \
                 (terrain + clearance) is {} km",
                ij(*node),
                fmt_short(*stated_km),
                fmt_short(*actual_km)
            ),
            Self::WaypointCount { waypoints, nodes } => {
                write!(f, "{waypoints} waypoints listed for {nodes} nodes")
            }
            Self::Found { what } => f.write_str(what),
        }
    }
}

/// The ground of a scenario as this module reads it: z0 + the DEM's part (read here,
/// from the DEM's samples, by the definition in [`crate::dem`]) + eq. (1)'s peaks.
struct Ground {
    /// Eq. (1): with z0 without a DEM; its peaks alone (z0 = 0) with one.
    t: Terrain,
    base_km: f64,
    dem: Option<(std::sync::Arc<crate::dem::Dem>, crate::geo::GeoRef)>,
}

impl Ground {
    fn new(s: &Scenario) -> Self {
        let mut t = Terrain::new(s);
        let dem = t.dem.take().map(|g| (g.dem().clone(), *g.geo()));
        if dem.is_some() {
            t.base_altitude_km = 0.0;
        }
        Self {
            t,
            base_km: s.space.base_altitude_km,
            dem,
        }
    }

    /// Terrain altitude at `(x, y)`, km (NaN where the DEM has no height).
    fn altitude_km(&self, x: f64, y: f64) -> f64 {
        match &self.dem {
            None => self.t.altitude_km(x, y),
            Some((dem, geo)) => {
                let (lat, lon) = geo.lat_lon_deg(x, y);
                let h = dem_bilinear_m(dem, lat, lon).unwrap_or(f64::NAN);
                (self.base_km + (h - geo.origin_amsl_m) / 1000.0) + self.t.altitude_km(x, y)
            }
        }
    }
}

/// DEM(lat, lon), metres, from the samples alone: the bilinear interpolation between the
/// four samples around the position in the DEM's grid (`None` outside, within
/// [`crate::dem::EDGE_TOL`] of the edge counting as on it, or next to a void).
fn dem_bilinear_m(dem: &crate::dem::Dem, lat: f64, lon: f64) -> Option<f64> {
    let [w, h] = dem.size();
    let [lon0, lat0] = dem.origin_deg();
    let [dx, dy] = dem.spacing_deg();
    let (col, row) = ((lon - lon0) / dx, (lat0 - lat) / dy);
    let tol = crate::dem::EDGE_TOL;
    let (last_c, last_r) = ((w - 1) as f64, (h - 1) as f64);
    if !(col >= -tol && col <= last_c + tol && row >= -tol && row <= last_r + tol) {
        return None;
    }
    let (col, row) = (col.clamp(0.0, last_c), row.clamp(0.0, last_r));
    // The cell: its west column and north row, the last cell on the east and south edges.
    let c = (col.floor() as usize).min(w - 2);
    let r = (row.floor() as usize).min(h - 2);
    let (a, b) = (col - c as f64, row - r as f64);
    let z = |c: usize, r: usize| dem.sample(c, r).map(f64::from).filter(|v| !v.is_nan());
    let (nw, ne, sw, se) = (z(c, r)?, z(c + 1, r)?, z(c, r + 1)?, z(c + 1, r + 1)?);
    Some((1.0 - b) * ((1.0 - a) * nw + a * ne) + b * ((1.0 - a) * sw + a * se))
}

/// The rules of one scenario, computed from the file's values alone.
struct Rules<'a> {
    s: &'a Scenario,
    t: Ground,
    grid: [u32; 2],
    pitch_km: [f64; 2],
}

impl<'a> Rules<'a> {
    /// The rules of `s`, from the file's values alone (not the `World`'s).
    fn new(s: &'a Scenario) -> Self {
        let [nx, ny] = s.space.grid;
        Rules {
            s,
            t: Ground::new(s),
            grid: [nx, ny],
            pitch_km: [
                s.space.extent_km[0] / f64::from(nx),
                s.space.extent_km[1] / f64::from(ny),
            ],
        }
    }
    fn pos_km(&self, n: [i64; 2]) -> [f64; 2] {
        [
            n[0] as f64 * self.pitch_km[0],
            n[1] as f64 * self.pitch_km[1],
        ]
    }
    fn altitude_km(&self, p: [f64; 2]) -> f64 {
        self.t.altitude_km(p[0], p[1]) + self.s.aircraft.clearance_km
    }
    fn blocked(&self, p: [f64; 2]) -> Option<Block> {
        let z = self.altitude_km(p);
        if !within_km(z, self.s.space.ceiling_km) {
            return Some(Block::AboveCeiling {
                altitude_km: z,
                ceiling_km: self.s.space.ceiling_km,
            });
        }
        self.s
            .wind_shears
            .iter()
            .enumerate()
            .find_map(|(index, w)| {
                let d = (p[0] - w.center_km[0]).hypot(p[1] - w.center_km[1]);
                tolerance::inside_cylinder(d, w.radius_km, z, w.height_km).then_some(
                    Block::WindShear {
                        index,
                        distance_km: d,
                        radius_km: w.radius_km,
                        altitude_km: z,
                        top_km: w.height_km,
                    },
                )
            })
    }
    fn inside(&self, n: [i64; 2]) -> bool {
        (0..i64::from(self.grid[0])).contains(&n[0]) && (0..i64::from(self.grid[1])).contains(&n[1])
    }
}

/// Every broken rule of the path `nodes` (grid indices `(i, j)`, possibly outside the
/// grid) in `world`'s scenario, in path order; empty when the path is feasible.
pub fn violations(world: &World, nodes: &[[i64; 2]]) -> Vec<Violation> {
    let s = world.scenario();
    let [nx, ny] = s.space.grid;
    let r = Rules::new(s);
    let a = &s.aircraft;
    let mut out = Vec::new();
    let (Some(&first), Some(&last)) = (nodes.first(), nodes.last()) else {
        return vec![Violation::Empty];
    };
    let snap = |p: [f64; 2]| {
        [
            tolerance::snap_index(p[0], r.pitch_km[0], nx),
            tolerance::snap_index(p[1], r.pitch_km[1], ny),
        ]
    };
    let start = snap(s.mission.start_km);
    let goal = snap(s.mission.goal_km);
    let as_i64 = |n: [u32; 2]| [i64::from(n[0]), i64::from(n[1])];
    if first != as_i64(start) {
        out.push(Violation::WrongStart {
            node: first,
            expected: start,
        });
    }
    if last != as_i64(goal) {
        out.push(Violation::WrongGoal {
            node: last,
            expected: goal,
        });
    }
    let mut seen: std::collections::HashMap<[i64; 2], usize> = std::collections::HashMap::new();
    let mut length_km = 0.0;
    let mut range_reported = false;
    let mut prev_leg: Option<[f64; 2]> = None;
    for (k, &n) in nodes.iter().enumerate() {
        if !r.inside(n) {
            out.push(Violation::OutsideGrid {
                index: k,
                node: n,
                grid: r.grid,
            });
        }
        if let Some(&first) = seen.get(&n) {
            out.push(Violation::Revisit {
                index: k,
                node: n,
                first,
            });
        } else {
            seen.insert(n, k);
        }
        let p = r.pos_km(n);
        if r.inside(n)
            && let Some(block) = r.blocked(p)
        {
            out.push(Violation::NodeBlocked {
                index: k,
                node: n,
                block,
            });
        }
        if k == 0 {
            continue;
        }
        let prev = nodes[k - 1];
        // In i128: a plan's nodes are any i64 (another tool's file), and their
        // difference must not wrap round into a neighbour.
        let (di, dj) = (
            i128::from(n[0]) - i128::from(prev[0]),
            i128::from(n[1]) - i128::from(prev[1]),
        );
        if di.abs() > 1 || dj.abs() > 1 || (di == 0 && dj == 0) {
            out.push(Violation::NotNeighbour {
                leg: k,
                from: prev,
                to: n,
            });
            // Angles and lengths of a non-leg mean nothing; start the turn check afresh.
            prev_leg = None;
            continue;
        }
        let q = r.pos_km(prev);
        let v = [p[0] - q[0], p[1] - q[1]];
        let len = v[0].hypot(v[1]);
        if di != 0 && dj != 0 {
            let mid = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0];
            if let Some(block) = r.blocked(mid) {
                out.push(Violation::DiagonalBlocked {
                    leg: k,
                    midpoint_km: mid,
                    block,
                });
            }
        }
        let climb = crate::world::climb_angle_deg(r.altitude_km(q), r.altitude_km(p), len);
        if !within_deg(climb, a.max_climb_deg) {
            out.push(Violation::Climb {
                leg: k,
                angle_deg: climb,
                limit_deg: a.max_climb_deg,
            });
        } else if !within_deg(-climb, a.max_dive_deg) {
            out.push(Violation::Dive {
                leg: k,
                angle_deg: -climb,
                limit_deg: a.max_dive_deg,
            });
        }
        if let Some(u) = prev_leg {
            let cos = ((u[0] * v[0] + u[1] * v[1]) / (u[0].hypot(u[1]) * len)).clamp(-1.0, 1.0);
            let turn = cos.acos().to_degrees();
            if !within_deg(turn, a.max_turn_deg) {
                out.push(Violation::Turn {
                    index: k - 1,
                    node: prev,
                    angle_deg: turn,
                    limit_deg: a.max_turn_deg,
                });
            }
        }
        prev_leg = Some(v);
        length_km += len;
        if !range_reported && !within_km(length_km, a.max_range_km) {
            range_reported = true;
            out.push(Violation::Range {
                leg: k,
                length_km,
                limit_km: a.max_range_km,
            });
        }
    }
    if a.plan_for_track != 0 && out.is_empty() {
        out.extend(fillet_violations(
            nodes,
            |n| r.pos_km(n),
            a.min_turn_radius_km(),
        ));
    }
    out
}

/// The stretches of a path (of neighbouring, distinct nodes) too short for their
/// fillets: the path's corners are where its direction changes; on each stretch between
/// two corners (the start and the goal count as corners without a turn) the tangent
/// lengths R·tan(Δψ/2) of the turns at its ends must fit.
fn fillet_violations(
    nodes: &[[i64; 2]],
    pos_km: impl Fn([i64; 2]) -> [f64; 2],
    radius_km: f64,
) -> Vec<Violation> {
    let p: Vec<[f64; 2]> = nodes.iter().map(|&n| pos_km(n)).collect();
    let step = |k: usize| [nodes[k + 1][0] - nodes[k][0], nodes[k + 1][1] - nodes[k][1]];
    // Corners: the start, every node where the grid step changes, the goal.
    let mut corners = vec![0];
    for k in 1..nodes.len().saturating_sub(1) {
        if step(k - 1) != step(k) {
            corners.push(k);
        }
    }
    corners.push(nodes.len() - 1);
    let tangent = |c: usize| -> f64 {
        if c == 0 || c + 1 >= nodes.len() {
            return 0.0;
        }
        let (u, v) = (
            [p[c][0] - p[c - 1][0], p[c][1] - p[c - 1][1]],
            [p[c + 1][0] - p[c][0], p[c + 1][1] - p[c][1]],
        );
        let cos =
            ((u[0] * v[0] + u[1] * v[1]) / (u[0].hypot(u[1]) * v[0].hypot(v[1]))).clamp(-1.0, 1.0);
        radius_km * (0.5 * cos.acos()).tan()
    };
    corners
        .windows(2)
        .filter_map(|w| {
            let (a, b) = (w[0], w[1]);
            let stretch_km = (p[b][0] - p[a][0]).hypot(p[b][1] - p[a][1]);
            let needed_km = tangent(a) + tangent(b);
            (!within_km(needed_km, stretch_km)).then_some(Violation::FilletsDoNotFit {
                index: b,
                node: nodes[b],
                stretch_km,
                needed_km,
                radius_km,
            })
        })
        .collect()
}

/// The first broken rule of a path of node ids, or `Ok(())` when it is feasible.
///
/// ```
/// let w = iaca::World::new(&iaca::Scenario::paper()).unwrap();
/// let best = iaca::optimal::shortest_path(&w);
/// let best = best.path().unwrap();
/// assert_eq!(iaca::verify::check_path(&w, &best.nodes), Ok(()));
/// assert!(iaca::verify::check_path(&w, &best.nodes[1..]).is_err());
/// ```
pub fn check_path(world: &World, nodes: &[NodeId]) -> Result<(), Violation> {
    let cells: Vec<[i64; 2]> = nodes
        .iter()
        .map(|&n| {
            let (i, j) = world.node_ij(n);
            [i64::from(i), i64::from(j)]
        })
        .collect();
    match violations(world, &cells).into_iter().next() {
        None => Ok(()),
        Some(v) => Err(v),
    }
}

/// Every broken rule of a plan in the `iaca plan --json` schema: the path's rules
/// ([`violations`]), then its stated lengths, waypoints and altitudes, compared to
/// [`STATED_TOL_KM`]. A plan that states no path is checked against `found`.
pub fn check_plan(world: &World, plan: &PlanRecord) -> Vec<Violation> {
    let mut out = Vec::new();
    if plan.nodes.is_empty() {
        if plan.found == Some(true) {
            out.push(Violation::Found {
                what: "found is true, but the plan lists no node".into(),
            });
        }
        return out;
    }
    if plan.found == Some(false) {
        out.push(Violation::Found {
            what: format!(
                "found is false, but the plan lists {} nodes",
                plan.nodes.len()
            ),
        });
    }
    out.extend(violations(world, &plan.nodes));
    let s = world.scenario();
    let r = Rules::new(s);
    let points: Vec<[f64; 3]> = plan
        .nodes
        .iter()
        .map(|&n| {
            let p = r.pos_km(n);
            [p[0], p[1], r.altitude_km(p)]
        })
        .collect();
    let horizontal: f64 = points
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum();
    let spatial: f64 = points
        .windows(2)
        .map(|w| {
            let d = [w[1][0] - w[0][0], w[1][1] - w[0][1], w[1][2] - w[0][2]];
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
        })
        .sum();
    let off = |a: f64, b: f64| (a - b).is_nan() || (a - b).abs() > STATED_TOL_KM;
    for (key, stated, actual) in [
        ("length_km", plan.length_km, horizontal),
        ("length_3d_km", plan.length_3d_km, spatial),
    ] {
        if let Some(stated) = stated
            && off(stated, actual)
        {
            out.push(Violation::StatedLength {
                key,
                stated_km: stated,
                actual_km: actual,
            });
        }
    }
    if !plan.waypoints_km.is_empty() {
        if plan.waypoints_km.len() != plan.nodes.len() {
            out.push(Violation::WaypointCount {
                waypoints: plan.waypoints_km.len(),
                nodes: plan.nodes.len(),
            });
        }
        for (index, (w, (p, &node))) in plan
            .waypoints_km
            .iter()
            .zip(points.iter().zip(&plan.nodes))
            .enumerate()
        {
            if off(w[0], p[0]) || off(w[1], p[1]) {
                out.push(Violation::MovedWaypoint {
                    index,
                    node,
                    stated_km: [w[0], w[1]],
                    actual_km: [p[0], p[1]],
                });
            } else if off(w[2], p[2]) {
                out.push(Violation::WrongAltitude {
                    index,
                    node,
                    stated_km: w[2],
                    actual_km: p[2],
                });
            }
        }
    }
    out
}

/// A broken rule of a flyable track, found by [`check_track`].
#[derive(Debug, Clone, PartialEq)]
pub enum TrackViolation {
    /// The track does not start at the start or end at the goal.
    Endpoint {
        /// `"start"` or `"goal"`.
        which: &'static str,
        /// How far the track's end is from it (horizontally, or in altitude), km.
        off_km: f64,
    },
    /// Two pieces do not join: a gap or a kink in heading.
    Join {
        /// The later piece (0-based).
        piece: usize,
        /// The gap, km.
        gap_km: f64,
        /// The heading change at the join, degrees.
        kink_deg: f64,
    },
    /// An arc tighter than the minimum turn radius.
    TurnTooTight {
        /// The piece (0-based).
        piece: usize,
        /// Its radius, km.
        radius_km: f64,
        /// The minimum turn radius, km.
        min_radius_km: f64,
    },
    /// Below terrain + clearance.
    BelowClearance {
        /// Where, km along the track.
        s_km: f64,
        /// The flight altitude there, km.
        z_km: f64,
        /// Terrain + clearance there, km.
        floor_km: f64,
    },
    /// Above the ceiling.
    AboveCeiling {
        /// Where, km along the track.
        s_km: f64,
        /// The flight altitude there, km.
        z_km: f64,
        /// The ceiling, km.
        ceiling_km: f64,
    },
    /// A climb or dive beyond the limits.
    Climb {
        /// Where (the interval's start), km along the track.
        s_km: f64,
        /// The angle, degrees (positive up).
        angle_deg: f64,
        /// The limit it breaks, degrees.
        limit_deg: f64,
    },
    /// Inside a wind-shear cylinder (rim and top included).
    WindShear {
        /// Which cylinder (0-based, as in the file).
        index: usize,
        /// Where (the interval's start), km along the track.
        s_km: f64,
        /// The least horizontal distance to its axis over the interval, km.
        distance_km: f64,
        /// Its radius, km.
        radius_km: f64,
        /// The lowest flight altitude over the interval, km.
        z_km: f64,
        /// Its top, km.
        top_km: f64,
    },
    /// Longer than the range.
    Range {
        /// The track's horizontal length, km.
        length_km: f64,
        /// The range, km.
        limit_km: f64,
    },
    /// A sample is not on its piece, or the samples are out of order.
    Samples {
        /// The sample (0-based).
        sample: usize,
        /// How far it is from its piece, km.
        off_km: f64,
    },
}

impl fmt::Display for TrackViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Endpoint { which, off_km } => {
                write!(
                    f,
                    "the track's end is {:.3} m from the {which}",
                    off_km * 1000.0
                )
            }
            Self::Join {
                piece,
                gap_km,
                kink_deg,
            } => write!(
                f,
                "piece {piece} does not join the one before: a gap of {:.3} m and a kink of {kink_deg:.4}°",
                gap_km * 1000.0
            ),
            Self::TurnTooTight {
                piece,
                radius_km,
                min_radius_km,
            } => write!(
                f,
                "the turn of piece {piece} has a radius of {:.0} m, below the minimum turn radius {:.0} m",
                radius_km * 1000.0,
                min_radius_km * 1000.0
            ),
            Self::BelowClearance {
                s_km,
                z_km,
                floor_km,
            } => write!(
                f,
                "{s_km:.3} km along the track, the flight altitude {z_km:.4} km is below terrain + clearance {floor_km:.4} km"
            ),
            Self::AboveCeiling {
                s_km,
                z_km,
                ceiling_km,
            } => write!(
                f,
                "{s_km:.3} km along the track, the flight altitude {z_km:.4} km is above the ceiling {ceiling_km} km"
            ),
            Self::Climb {
                s_km,
                angle_deg,
                limit_deg,
            } => write!(
                f,
                "{s_km:.3} km along the track, a climb angle of {angle_deg:.3}° breaks the limit of {limit_deg}°"
            ),
            Self::WindShear {
                index,
                s_km,
                distance_km,
                radius_km,
                z_km,
                top_km,
            } => write!(
                f,
                "{s_km:.3} km along the track, {distance_km:.3} km from wind-shear area {} (radius {radius_km} km) at {z_km:.3} km altitude (top {top_km} km)",
                index + 1
            ),
            Self::Range {
                length_km,
                limit_km,
            } => write!(
                f,
                "the track is {length_km:.3} km long, above max_range_km = {limit_km} km"
            ),
            Self::Samples { sample, off_km } => write!(
                f,
                "sample {sample} lies {:.3} m off its piece or out of order",
                off_km * 1000.0
            ),
        }
    }
}

/// The least distance from `c` to the piece `p` between its lengths `s0` and `s1`, km.
fn piece_distance_km(p: &crate::track::Piece, s0: f64, s1: f64, c: [f64; 2]) -> f64 {
    use crate::track::Piece;
    match *p {
        Piece::Line { .. } => {
            let (a, b) = (p.point_km(s0), p.point_km(s1));
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let l2 = dx * dx + dy * dy;
            let t = if l2 > 0.0 {
                (((c[0] - a[0]) * dx + (c[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (a[0] + dx * t - c[0]).hypot(a[1] + dy * t - c[1])
        }
        Piece::Arc {
            center_km,
            radius_km,
            start_rad,
            sweep_rad,
            ..
        } => {
            // The nearest point of the whole circle is on the ray from its centre
            // through c; it is on this part of the arc if its angle is in the span.
            let sign = sweep_rad.signum();
            let (a0, a1) = (
                start_rad + sign * s0 / radius_km,
                start_rad + sign * s1 / radius_km,
            );
            let ac = (c[1] - center_km[1]).atan2(c[0] - center_km[0]);
            let span = (a1 - a0).abs();
            let from = if sign >= 0.0 { a0 } else { a1 };
            let rel = (ac - from).rem_euclid(std::f64::consts::TAU);
            let ends = (p.point_km(s0)[0] - c[0])
                .hypot(p.point_km(s0)[1] - c[1])
                .min((p.point_km(s1)[0] - c[0]).hypot(p.point_km(s1)[1] - c[1]));
            if rel <= span {
                ((c[0] - center_km[0]).hypot(c[1] - center_km[1]) - radius_km)
                    .abs()
                    .min(ends)
            } else {
                ends
            }
        }
    }
}

/// Every rule a flyable track must keep, checked from the scenario's rules alone (not
/// from how [`crate::track::build`] made it), the first broken one as the error:
///
/// - it starts at the start's position and ends at the goal's (within [`STATED_TOL_KM`]);
/// - its pieces join with no gap and no kink in heading, each sample lies on its piece
///   and the samples run forward;
/// - every arc's radius is at least the minimum turn radius;
/// - the flight altitude is at least terrain + clearance at every sample and at three
///   points between each two (the profile is straight between samples; the terrain is
///   eq. (1) evaluated there);
/// - no sample is above the ceiling (the profile is straight between samples, so
///   nothing between them is higher);
/// - no interval climbs or dives beyond the limits;
/// - no interval comes within a wind-shear cylinder's radius of its axis, exactly over
///   its piece (a line or an arc), where its lowest altitude is not above the top;
/// - the horizontal length is within the range.
///
/// Every comparison goes through [`crate::tolerance`].
pub fn check_track(scenario: &Scenario, track: &crate::track::Track) -> Result<(), TrackViolation> {
    use crate::track::Piece;
    let a = &scenario.aircraft;
    let terrain = Ground::new(scenario);
    let samples = &track.samples;
    let (Some(first), Some(last)) = (samples.first(), samples.last()) else {
        return Err(TrackViolation::Samples {
            sample: 0,
            off_km: f64::INFINITY,
        });
    };
    let rules = Rules::new(scenario);
    let snap = |p: [f64; 2]| {
        let n = [0, 1].map(|k| {
            i64::from(tolerance::snap_index(
                p[k],
                rules.pitch_km[k],
                scenario.space.grid[k],
            ))
        });
        rules.pos_km(n)
    };
    for (which, sample, target) in [
        ("start", first, snap(scenario.mission.start_km)),
        ("goal", last, snap(scenario.mission.goal_km)),
    ] {
        let off = (sample.x_km - target[0]).hypot(sample.y_km - target[1]);
        if off > STATED_TOL_KM {
            return Err(TrackViolation::Endpoint { which, off_km: off });
        }
    }
    // The pieces join, with the heading continuous.
    for (k, w) in track.pieces.windows(2).enumerate() {
        let (p, q) = (&w[0], &w[1]);
        let end = p.point_km(p.length_km());
        let start = q.point_km(0.0);
        let gap = (end[0] - start[0]).hypot(end[1] - start[1]);
        let kink = (q.direction_rad(0.0) - p.direction_rad(p.length_km()))
            .sin()
            .asin()
            .to_degrees()
            .abs();
        if gap > STATED_TOL_KM || kink > 1e-6 {
            return Err(TrackViolation::Join {
                piece: k + 1,
                gap_km: gap,
                kink_deg: kink,
            });
        }
    }
    for (k, p) in track.pieces.iter().enumerate() {
        if let Piece::Arc { radius_km, .. } = *p
            && !within_km(track.min_turn_radius_km, radius_km)
        {
            return Err(TrackViolation::TurnTooTight {
                piece: k,
                radius_km,
                min_radius_km: a.min_turn_radius_km(),
            });
        }
    }
    if !within_km(track.min_turn_radius_km, a.min_turn_radius_km())
        || !within_km(a.min_turn_radius_km(), track.min_turn_radius_km)
    {
        return Err(TrackViolation::TurnTooTight {
            piece: 0,
            radius_km: track.min_turn_radius_km,
            min_radius_km: a.min_turn_radius_km(),
        });
    }
    let starts: Vec<f64> = track
        .pieces
        .iter()
        .scan(0.0, |at, p| {
            let s0 = *at;
            *at += p.length_km();
            Some(s0)
        })
        .collect();
    let c = a.clearance_km;
    let floor = |x: f64, y: f64| terrain.altitude_km(x, y) + c;
    for (i, smp) in samples.iter().enumerate() {
        let Some(piece) = track.pieces.get(smp.piece) else {
            return Err(TrackViolation::Samples {
                sample: i,
                off_km: f64::INFINITY,
            });
        };
        // A sample at a piece's end belongs to the next piece's interval.
        let local = (smp.s_km - starts[smp.piece]).clamp(0.0, piece.length_km());
        let on = piece.point_km(local);
        let off = (on[0] - smp.x_km).hypot(on[1] - smp.y_km);
        let back = i > 0 && smp.s_km < samples[i - 1].s_km;
        if off > STATED_TOL_KM || back {
            return Err(TrackViolation::Samples {
                sample: i,
                off_km: off,
            });
        }
        let f = floor(smp.x_km, smp.y_km);
        if !within_km(f, smp.z_km) {
            return Err(TrackViolation::BelowClearance {
                s_km: smp.s_km,
                z_km: smp.z_km,
                floor_km: f,
            });
        }
        if !within_km(smp.z_km, scenario.space.ceiling_km) {
            return Err(TrackViolation::AboveCeiling {
                s_km: smp.s_km,
                z_km: smp.z_km,
                ceiling_km: scenario.space.ceiling_km,
            });
        }
    }
    for w in samples.windows(2) {
        let (p, q) = (&w[0], &w[1]);
        let ds = q.s_km - p.s_km;
        let piece = &track.pieces[p.piece];
        let (l0, l1) = (
            (p.s_km - starts[p.piece]).clamp(0.0, piece.length_km()),
            (q.s_km - starts[p.piece]).clamp(0.0, piece.length_km()),
        );
        if ds > 0.0 {
            let angle = (q.z_km - p.z_km).atan2(ds).to_degrees();
            if !tolerance::climb_ok(angle, a.max_climb_deg, a.max_dive_deg) {
                return Err(TrackViolation::Climb {
                    s_km: p.s_km,
                    angle_deg: angle,
                    limit_deg: if angle > 0.0 {
                        a.max_climb_deg
                    } else {
                        a.max_dive_deg
                    },
                });
            }
            for f in [0.25, 0.5, 0.75] {
                let at = piece.point_km(l0 + (l1 - l0) * f);
                let z = p.z_km + (q.z_km - p.z_km) * f;
                let fl = floor(at[0], at[1]);
                if !within_km(fl, z) {
                    return Err(TrackViolation::BelowClearance {
                        s_km: p.s_km + ds * f,
                        z_km: z,
                        floor_km: fl,
                    });
                }
            }
        }
        let z_low = p.z_km.min(q.z_km);
        for (index, w) in scenario.wind_shears.iter().enumerate() {
            let d = piece_distance_km(piece, l0, l1, w.center_km);
            if tolerance::inside_cylinder(d, w.radius_km, z_low, w.height_km) {
                return Err(TrackViolation::WindShear {
                    index,
                    s_km: p.s_km,
                    distance_km: d,
                    radius_km: w.radius_km,
                    z_km: z_low,
                    top_km: w.height_km,
                });
            }
        }
    }
    let length = last.s_km;
    if !within_km(length, a.max_range_km) {
        return Err(TrackViolation::Range {
            length_km: length,
            limit_km: a.max_range_km,
        });
    }
    Ok(())
}
