//! The pieces of [`Variant::IacaPlus`](super::Variant::IacaPlus) that the paper's
//! variants never use: the pitch-independent heuristic and the local search on an
//! iteration's best tour.
//!
//! # Local search
//! Two moves, both bounded and both under every flight rule of the [`World`]
//! (feasible legs from its masks, the turn limit at every joint, including the two
//! joints with the rest of the path, no node twice). A move is taken only when the
//! new path is strictly shorter (by more than 1e-9 km), so the range limit keeps
//! holding and the search ends.
//!
//! * **Shortcut** (`plus_shortcut_legs` = W): for every anchor `s` and
//!   `m = W, W/2, W/4, …, 2` (capped by the path's end), the sub-path
//!   `p_s … p_{s+m}` is replaced by the first feasible of three monotone grid lines
//!   from `p_s` to `p_{s+m}` (Bresenham's interleaving of the straight and the
//!   diagonal direction, diagonal run first, straight run first). Each has the
//!   octile length, the shortest possible between the two nodes. The first
//!   improving `m` is taken and the anchor moves on.
//! * **Detour** (`plus_local_search_legs` = L): for every anchor `s`, a depth-first
//!   enumeration of every feasible walk of at most L legs from `p_s` (leaving with a
//!   turn allowed after the leg into `p_s`) that ends on a later node `p_e` of the
//!   path (the leg out of `p_e` must still be an allowed turn) and passes only
//!   through nodes off the path or strictly between `p_s` and `p_e`. The walk that
//!   saves the most replaces `p_s … p_e`; the anchor is tried again until it saves
//!   nothing, then moves on.
//!
//! The two moves alternate, shortcut first, until a round improves nothing
//! (at most [`MAX_ROUNDS`] rounds). The colony passes its best-so-far length:
//! once a shortcut pass has brought the tour down to it, the search stops (the
//! detour is what costs; a tour as short as the best is left to the pheromone).

use crate::world::{DIRS, NodeId, World};

/// Most alternations of the two moves per call.
pub const MAX_ROUNDS: usize = 8;

const NONE: u32 = u32::MAX;
const EPS_KM: f64 = 1e-9;

/// η of the plus heuristic for the leg from `from` in direction `dir` to `next`:
/// `(floor + (1 + cos θ)/2) · s_j`, where `cos θ = (d_iG − d_jG)/d_ij` (clamped to
/// [−1, 1]) is how well the leg points at the goal, and the safety factor
/// `s_j = clamp(hf_j / safety_km, 0.1, 1)` (1 when `safety_km` is 0 or there are no
/// threats). Both factors are ratios of lengths of one scale, so η does not change
/// with the grid's pitch.
pub fn eta(world: &World, floor: f64, safety_km: f64, from: NodeId, dir: u8, next: NodeId) -> f64 {
    let d_ij = world.leg_len_km(dir);
    let cos = ((world.goal_dist_km(from) - world.goal_dist_km(next)) / d_ij).clamp(-1.0, 1.0);
    let align = floor + 0.5 * (1.0 + cos);
    let hf = world.safety_km(next);
    let safety = if safety_km > 0.0 && hf.is_finite() {
        (hf / safety_km).clamp(0.1, 1.0)
    } else {
        1.0
    };
    align * safety
}

/// The direction of the grid step `(di, dj)`.
fn dir_of(di: i64, dj: i64) -> u8 {
    match (di, dj) {
        (1, 0) => 0,
        (1, 1) => 1,
        (0, 1) => 2,
        (-1, 1) => 3,
        (-1, 0) => 4,
        (-1, -1) => 5,
        (0, -1) => 6,
        _ => 7,
    }
}

/// Reusable buffers of the local search (one per colony).
#[derive(Debug, Clone)]
pub struct LocalSearch {
    /// Position + 1 of each node on the current path, 0 off it (so that the
    /// buffer is allocated zeroed and only the pages a path touches become
    /// resident); read through [`LocalSearch::pos_of`].
    pos: Vec<u32>,
    cum: Vec<f64>,
    heading: Vec<u8>,
    stack: Vec<NodeId>,
    best_seq: Vec<NodeId>,
    seq: Vec<NodeId>,
    scratch: Vec<NodeId>,
}

impl LocalSearch {
    /// Buffers for a world of `nodes` nodes.
    pub fn new(nodes: usize) -> Self {
        Self {
            pos: vec![0; nodes],
            cum: Vec::new(),
            heading: Vec::new(),
            stack: Vec::new(),
            best_seq: Vec::new(),
            seq: Vec::new(),
            scratch: Vec::new(),
        }
    }

    /// Improve `path` (start to goal, feasible) in place; whether it changed.
    pub fn improve(
        &mut self,
        world: &World,
        path: &mut Vec<NodeId>,
        detour_legs: u32,
        shortcut_legs: u32,
    ) -> bool {
        self.improve_towards(world, path, detour_legs, shortcut_legs, None)
    }

    /// [`LocalSearch::improve`], stopping as soon as the path is no longer than
    /// `good_km` (the colony passes its best-so-far length: a tour that the
    /// shortcut move brings down to it is left to the pheromone).
    pub fn improve_towards(
        &mut self,
        world: &World,
        path: &mut Vec<NodeId>,
        detour_legs: u32,
        shortcut_legs: u32,
        good_km: Option<f64>,
    ) -> bool {
        if path.len() < 3 || (detour_legs == 0 && shortcut_legs == 0) {
            return false;
        }
        let mut changed = false;
        self.index(world, path);
        for _ in 0..MAX_ROUNDS {
            let mut round = false;
            if shortcut_legs >= 2 {
                round |= self.shortcut_pass(world, path, shortcut_legs as usize);
            }
            if good_km.is_some_and(|g| self.cum.last().is_some_and(|&l| l <= g + EPS_KM)) {
                changed |= round;
                break;
            }
            if detour_legs > 0 {
                round |= self.detour_pass(world, path, detour_legs as usize);
            }
            changed |= round;
            if !round {
                break;
            }
        }
        for &n in path.iter() {
            self.pos[n as usize] = 0;
        }
        changed
    }

    /// Position of `node` on the current path, [`NONE`] off it.
    #[inline]
    fn pos_of(&self, node: NodeId) -> u32 {
        self.pos[node as usize].wrapping_sub(1)
    }

    /// Positions, cumulative lengths and headings of `path` (clears the old positions first).
    fn index(&mut self, world: &World, path: &[NodeId]) {
        self.cum.clear();
        self.heading.clear();
        let mut len = 0.0;
        for (k, &n) in path.iter().enumerate() {
            self.pos[n as usize] = k as u32 + 1;
            let h = if k == 0 {
                world.start_heading()
            } else {
                let d = step_dir(world, path[k - 1], n);
                len += world.leg_len_km(d);
                d
            };
            self.cum.push(len);
            self.heading.push(h);
        }
    }

    /// Replace `path[s+1..e]` by `seq` and re-index.
    fn splice(&mut self, world: &World, path: &mut Vec<NodeId>, s: usize, e: usize) {
        for &n in path.iter() {
            self.pos[n as usize] = 0;
        }
        path.splice(s + 1..e, self.best_seq.iter().copied());
        self.index(world, path);
    }

    fn shortcut_pass(&mut self, world: &World, path: &mut Vec<NodeId>, w: usize) -> bool {
        let mut changed = false;
        let mut s = 0;
        while s + 2 < path.len() {
            let mut m = w.min(path.len() - 1 - s);
            while m >= 2 {
                let e = s + m;
                if self.try_lines(world, path, s, e) {
                    self.splice(world, path, s, e);
                    changed = true;
                    break;
                }
                m /= 2;
            }
            s += 1;
        }
        changed
    }

    /// Whether a monotone line from `path[s]` to `path[e]` is feasible and shorter;
    /// its inner nodes go to `best_seq`.
    fn try_lines(&mut self, world: &World, path: &[NodeId], s: usize, e: usize) -> bool {
        let (a, b) = (path[s], path[e]);
        let (ia, ja) = world.node_ij(a);
        let (ib, jb) = world.node_ij(b);
        let (di, dj) = (i64::from(ib) - i64::from(ia), i64::from(jb) - i64::from(ja));
        let (adi, adj) = (di.abs(), dj.abs());
        let major = adi.max(adj);
        let minor = adi.min(adj);
        let straight = if adi >= adj {
            dir_of(di.signum(), 0)
        } else {
            dir_of(0, dj.signum())
        };
        let diagonal = dir_of(di.signum(), dj.signum());
        let old = self.cum[e] - self.cum[s];
        let new = (major - minor) as f64 * world.leg_len_km(straight)
            + minor as f64 * world.leg_len_km(diagonal);
        // Same length as any monotone line, in the order the legs are summed.
        if new >= old - EPS_KM {
            return false;
        }
        let out = (e + 1 < path.len()).then(|| self.heading[e + 1]);
        for variant in 0..3 {
            // A straight or diagonal run has one form only.
            if (minor == 0 || minor == major) && variant > 0 {
                break;
            }
            self.seq.clear();
            let mut u = a;
            let mut h = self.heading[s];
            let mut ok = true;
            let mut prev_minor = 0i64;
            for k in 1..=major {
                let d = match variant {
                    0 => {
                        let mk = (2 * k * minor + major) / (2 * major);
                        let d = if mk > prev_minor { diagonal } else { straight };
                        prev_minor = mk;
                        d
                    }
                    1 => {
                        if k <= minor {
                            diagonal
                        } else {
                            straight
                        }
                    }
                    _ => {
                        if k <= major - minor {
                            straight
                        } else {
                            diagonal
                        }
                    }
                };
                if world.legal_mask(u) >> d & 1 == 0 || world.turn_mask(h) >> d & 1 == 0 {
                    ok = false;
                    break;
                }
                let Some(next) = world.neighbor(u, d) else {
                    ok = false;
                    break;
                };
                if k < major {
                    let p = self.pos_of(next);
                    if p != NONE && (p as usize <= s || p as usize >= e) {
                        ok = false;
                        break;
                    }
                    self.seq.push(next);
                }
                u = next;
                h = d;
            }
            if !ok || u != b {
                continue;
            }
            if let Some(o) = out
                && world.turn_mask(h) >> o & 1 == 0
            {
                continue;
            }
            // Recompute the length exactly as the path will sum it.
            self.scratch.clear();
            self.scratch.push(a);
            self.scratch.extend_from_slice(&self.seq);
            self.scratch.push(b);
            let exact = world.path_length_km(&self.scratch);
            if exact < old - EPS_KM {
                std::mem::swap(&mut self.best_seq, &mut self.seq);
                return true;
            }
        }
        false
    }

    fn detour_pass(&mut self, world: &World, path: &mut Vec<NodeId>, legs: usize) -> bool {
        let mut changed = false;
        let mut s = 0;
        while s + 1 < path.len() {
            let mut best = (0.0, 0usize);
            self.stack.clear();
            self.dfs(
                world,
                path,
                s,
                path[s],
                self.heading[s],
                0.0,
                0,
                legs,
                &mut best,
            );
            if best.0 > EPS_KM {
                let e = best.1;
                self.splice(world, path, s, e);
                changed = true;
                continue;
            }
            s += 1;
        }
        changed
    }

    /// Walks of at most `legs` legs from `u` (reached with heading `h`, `len` km from `path[s]`,
    /// through `self.stack`, whose path positions are all below `max_pos`).
    #[expect(clippy::too_many_arguments, reason = "one recursive search state")]
    fn dfs(
        &mut self,
        world: &World,
        path: &[NodeId],
        s: usize,
        u: NodeId,
        h: u8,
        len: f64,
        max_pos: usize,
        legs: usize,
        best: &mut (f64, usize),
    ) {
        if self.stack.len() >= legs {
            return;
        }
        let mask = world.legal_mask(u) & world.turn_mask(h);
        for d in 0..8u8 {
            if mask >> d & 1 == 0 {
                continue;
            }
            let Some(next) = world.neighbor(u, d) else {
                continue;
            };
            let l = len + world.leg_len_km(d);
            let p = self.pos_of(next);
            if p != NONE {
                let p = p as usize;
                if p <= s {
                    continue;
                }
                // `next` as the end p_e.
                if p > max_pos
                    && (p + 1 >= path.len() || world.turn_mask(d) >> self.heading[p + 1] & 1 == 1)
                {
                    let saving = self.cum[p] - self.cum[s] - l;
                    if saving > best.0 + EPS_KM {
                        // Check the exact summed length before committing.
                        self.scratch.clear();
                        self.scratch.push(path[s]);
                        self.scratch.extend_from_slice(&self.stack);
                        self.scratch.push(next);
                        let exact = world.path_length_km(&self.scratch);
                        let saving = self.cum[p] - self.cum[s] - exact;
                        if saving > best.0 + EPS_KM {
                            *best = (saving, p);
                            self.best_seq.clear();
                            self.best_seq.extend_from_slice(&self.stack);
                        }
                    }
                }
            }
            if self.stack.contains(&next) || next == path[s] {
                continue;
            }
            let max_pos = if p == NONE {
                max_pos
            } else {
                max_pos.max(p as usize)
            };
            self.stack.push(next);
            self.dfs(world, path, s, next, d, l, max_pos, legs, best);
            self.stack.pop();
        }
    }
}

/// The direction of the leg from `a` to its neighbour `b`.
fn step_dir(world: &World, a: NodeId, b: NodeId) -> u8 {
    let (ia, ja) = world.node_ij(a);
    let (ib, jb) = world.node_ij(b);
    let d = dir_of(i64::from(ib) - i64::from(ia), i64::from(jb) - i64::from(ja));
    debug_assert_eq!(
        (
            i64::from(ia) + i64::from(DIRS[usize::from(d)].0),
            i64::from(ja) + i64::from(DIRS[usize::from(d)].1)
        ),
        (i64::from(ib), i64::from(jb))
    );
    d
}
