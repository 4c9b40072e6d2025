//! The ant colonies of the paper, stepped one iteration at a time.
//!
//! * [`Variant::Iaca`]: the paper's IACA (Section 3): goal pheromone, local
//!   update eq. (2), global update eq. (3)–(6) from every successful ant plus
//!   the iteration-best again, clamp to [τ_min, τ_max], heuristic eq. (7)–(11),
//!   transition rule eq. (12)–(13).
//! * [`Variant::FormerIaca`]: the same, but the global update adds only Δτ*.
//! * [`Variant::Aca`]: the conventional ACA: uniform pheromone, η = 1/d_ij,
//!   rule (13) only, no local update, Ant System update from all ants, no clamp.
//! * [`Variant::IacaPlus`]: not from the paper: the IACA with improvements from
//!   the ant colony literature, each switched by a `plus_*` key of `[colony]`
//!   (backtracking out of dead ends, best-so-far reinforcement with MAX–MIN bounds
//!   derived from it, a pitch-independent heuristic, local search on each
//!   iteration's best tour; see [`plus`] and the README). The paper's three
//!   variants ignore those keys and run exactly as before.
//!
//! What sets the variants apart (initial pheromone, local update, deposit, bounds,
//! heuristic, transition rule, the `plus_*` improvements) is each one's [`Rules`],
//! given by the one `match` of [`Variant::rules`]; the colony reads those rules
//! (once per run and per iteration) and never asks which variant it runs.
//!
//! Reference: "Improved ant colony algorithm for path planning of fixed wing
//! unmanned aerial vehicle" (`shared/paper/iaca-fixed-wing-uav.md`).
//!
//! The inner loop allocates nothing: tours go into one reused buffer, visited
//! marks are generation stamps, and pheromone evaporates lazily
//! ([`pheromone`]), so an iteration costs O(tour lengths), not O(grid).

pub mod heuristic;
pub mod pheromone;
pub mod plus;
pub mod rules;

use std::sync::Arc;
use std::time::Instant;

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

use crate::error::ParamError;
use crate::params::ColonyParams;
use crate::tolerance::within_km;
use crate::world::{DIRS, Fillet, NodeId, World};
pub use heuristic::{Heuristic, HeuristicKind, Table, eta};
use pheromone::Pheromone;
pub use rules::{Rules, Variant};

/// One ant's walk in the current iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TourView<'a> {
    /// Nodes from the start; ends at the goal when `reached`, at a dead end otherwise.
    pub nodes: &'a [NodeId],
    /// Horizontal length flown, km.
    pub length_km: f64,
    /// Whether the ant reached the goal.
    pub reached: bool,
}

#[derive(Debug, Clone, Copy)]
struct TourMeta {
    start: u32,
    len: u32,
    length_km: f64,
    reached: bool,
}

/// The best path found so far.
#[derive(Debug, Clone, PartialEq)]
pub struct BestPath {
    /// Nodes from start to goal.
    pub nodes: Vec<NodeId>,
    /// Horizontal length, km.
    pub length_km: f64,
    /// The iteration (1-based) that found it.
    pub iteration: u32,
}

/// What one iteration did.
#[derive(Debug, Clone, PartialEq)]
pub struct IterationReport {
    /// 1-based iteration number.
    pub iteration: u32,
    /// Ants that reached the goal.
    pub succeeded: u32,
    /// Ants that ended at a node with no feasible candidate.
    pub dead_ants: u32,
    /// Shortest tour of this iteration, km.
    pub iteration_best_km: Option<f64>,
    /// Mean length of this iteration's successful tours, km.
    pub mean_km: Option<f64>,
    /// Best so far, km.
    pub best_km: Option<f64>,
    /// Wall time of the iteration, seconds (not part of the deterministic result).
    pub elapsed_s: f64,
}

/// How a parameter change was applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamChange {
    /// Nothing changed.
    Unchanged,
    /// Applied; takes effect from the next iteration.
    Applied,
    /// `tau0` or `tau_goal` changed: they only matter at a restart.
    NeedsRestart,
}

/// Runs `$body` for each direction `$d` set in the bit mask `$mask`, in increasing
/// order: by the set bits when `$sparse` (see [`SPARSE_CANDIDATES`]), else over all
/// eight directions, skipping the unset ones. A `continue` in the body goes on to
/// the next direction.
macro_rules! for_each_direction {
    ($sparse:expr, $mask:expr, |$d:ident| $body:block) => {
        if $sparse {
            // A loop of as many rounds as there are candidates.
            let mut bits: u8 = $mask;
            while bits != 0 {
                let $d = bits.trailing_zeros() as u8;
                bits &= bits - 1;
                $body
            }
        } else {
            // All eight: the CPU predicts their skips better than the rounds of a
            // loop over many set bits.
            let mask: u8 = $mask;
            for $d in 0..8u8 {
                if mask >> $d & 1 == 0 {
                    continue;
                }
                $body
            }
        }
    };
}

/// A colony run: the problem, the parameters, the RNG and the state, stepped by [`Colony::step`].
///
/// ```
/// use std::sync::Arc;
/// use iaca::{Colony, ColonyParams, Scenario, Variant, World};
/// let world = Arc::new(World::new(&Scenario::paper()).unwrap());
/// let mut colony = Colony::new(world, Variant::Iaca, ColonyParams::paper_defaults(), 7).unwrap();
/// let report = colony.step();
/// assert_eq!(report.iteration, 1);
/// assert_eq!(colony.tours().count(), 20);
/// while !colony.is_finished() { colony.step(); }
/// assert!(colony.best().is_some());
/// ```
#[derive(Debug, Clone)]
pub struct Colony {
    world: Arc<World>,
    variant: Variant,
    /// The variant's rules, read once per run and per iteration.
    rules: Rules,
    params: ColonyParams,
    seed: u64,
    rng: Xoshiro256PlusPlus,
    pheromone: Pheromone,
    heuristic: Arc<Heuristic>,
    dir_offset: [i64; 8],
    keep: f64,
    keep_pow: f64,
    iteration: u32,
    tour_nodes: Vec<NodeId>,
    tours: Vec<TourMeta>,
    best: Option<BestPath>,
    visited: Vec<u32>,
    stamp: u32,
    delta: Vec<f64>,
    touched: Vec<u32>,
    reports: Vec<IterationReport>,
    /// `iaca-plus`: (heading, length) before each step of the walking ant, for backtracking.
    back: Vec<(u8, f64)>,
    /// `iaca-plus` under `plan_for_track`: the fillet state before each step, likewise.
    back_fillet: Vec<Fillet>,
    /// `iaca-plus`: the local search's buffers (built on first use).
    local_search: Option<Box<plus::LocalSearch>>,
    /// `iaca-plus`: the MAX–MIN bounds derived from the best-so-far path, once there is one.
    plus_bounds: Option<[f64; 2]>,
    /// `iaca-plus`: moves forward per node of nx + ny an ant may make (see `walk_backtracking`).
    plus_moves: u64,
    /// `iaca-plus`: the last tour given to the local search and what it made of it.
    ls_cache: (Vec<NodeId>, Vec<NodeId>),
    /// Tests: force [`Colony::walk`]'s candidate loop (`Some(true)` by set bits,
    /// `Some(false)` over all eight) instead of choosing it by the turn limit.
    #[cfg(test)]
    sparse_override: Option<bool>,
}

impl Colony {
    /// A new run with its own RNG seeded from `seed`.
    pub fn new(
        world: Arc<World>,
        variant: Variant,
        params: ColonyParams,
        seed: u64,
    ) -> Result<Self, ParamError> {
        params.validate()?;
        let heuristic = Arc::new(Self::build_heuristic(&world, variant, &params));
        Self::with_heuristic(world, variant, params, seed, heuristic)
    }

    /// The heuristic table this variant and these parameters need.
    pub fn build_heuristic(world: &World, variant: Variant, params: &ColonyParams) -> Heuristic {
        Heuristic::with_safety(
            world,
            variant.rules().heuristic.kind(params),
            params.w,
            params.beta,
            params.plus_heuristic_floor,
            params.plus_safety_km,
        )
    }

    /// Like [`Colony::new`], sharing a precomputed heuristic (Monte-Carlo runs share one).
    /// A heuristic built for other w/β or another variant is rebuilt.
    pub fn with_heuristic(
        world: Arc<World>,
        variant: Variant,
        params: ColonyParams,
        seed: u64,
        heuristic: Arc<Heuristic>,
    ) -> Result<Self, ParamError> {
        params.validate()?;
        let rules = variant.rules();
        let heuristic = if heuristic.matches(rules.heuristic.kind(&params), &params) {
            heuristic
        } else {
            Arc::new(Self::build_heuristic(&world, variant, &params))
        };
        let n = world.node_count();
        let nx = i64::from(world.nx());
        let dir_offset = std::array::from_fn(|d| i64::from(DIRS[d].0) + i64::from(DIRS[d].1) * nx);
        let pheromone = Self::initial_pheromone(&world, rules, &params);
        let (keep, keep_pow) = keep_factors(rules, &params);
        Ok(Self {
            variant,
            rules,
            seed,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            pheromone,
            heuristic,
            dir_offset,
            keep,
            keep_pow,
            iteration: 0,
            tour_nodes: Vec::with_capacity(params.ants as usize * 64),
            tours: Vec::with_capacity(params.ants as usize),
            best: None,
            visited: vec![0; n],
            stamp: 0,
            delta: vec![0.0; n],
            touched: Vec::new(),
            reports: Vec::with_capacity(params.iterations as usize),
            back: Vec::new(),
            back_fillet: Vec::new(),
            local_search: None,
            plus_bounds: None,
            ls_cache: (Vec::new(), Vec::new()),
            #[cfg(test)]
            sparse_override: None,
            plus_moves: 0,
            params,
            world,
        })
    }

    fn initial_pheromone(world: &World, rules: Rules, p: &ColonyParams) -> Pheromone {
        let tau_goal = match rules.start {
            rules::Start::Uniform => p.tau0,
            rules::Start::GoalWeighted => p.tau_goal,
        };
        Pheromone::new(
            world.node_count(),
            world.goal() as usize,
            p.tau0,
            tau_goal,
            rules.bounds.initial(p),
            p.alpha,
            p.rho,
        )
    }

    /// Run one iteration: every ant walks, then the global update.
    pub fn step(&mut self) -> IterationReport {
        let t0 = Instant::now();
        self.tour_nodes.clear();
        self.tours.clear();
        // The table's layout is picked once, so each walk's inner loop is compiled for it.
        let heuristic = Arc::clone(&self.heuristic);
        match heuristic.table() {
            Table::PerLeg(values) => {
                self.walks::<true>(|cur, d, _| values[cur as usize * 8 + usize::from(d)]);
            }
            Table::PerTarget { values, class } => {
                self.walks::<false>(|_, d, next| {
                    values[next as usize * 4 + usize::from(class[usize::from(d)])]
                });
            }
        }
        let r = self.rules;
        if r.backtracking || r.local_search || r.bounds == rules::Bounds::MaxMin {
            self.plus_after_walks();
        }
        self.global_update();
        self.iteration += 1;

        let mut succeeded = 0u32;
        let mut sum = 0.0;
        let mut iter_best: Option<usize> = None;
        for (k, t) in self.tours.iter().enumerate() {
            if t.reached {
                succeeded += 1;
                sum += t.length_km;
                if iter_best.is_none_or(|b| t.length_km < self.tours[b].length_km) {
                    iter_best = Some(k);
                }
            }
        }
        if let Some(b) = iter_best {
            let t = self.tours[b];
            if self
                .best
                .as_ref()
                .is_none_or(|best| t.length_km < best.length_km)
            {
                self.best = Some(BestPath {
                    nodes: self.tour_nodes[t.start as usize..(t.start + t.len) as usize].to_vec(),
                    length_km: t.length_km,
                    iteration: self.iteration,
                });
            }
        }
        let report = IterationReport {
            iteration: self.iteration,
            succeeded,
            dead_ants: self.params.ants - succeeded,
            iteration_best_km: iter_best.map(|b| self.tours[b].length_km),
            mean_km: (succeeded > 0).then(|| sum / f64::from(succeeded)),
            best_km: self.best.as_ref().map(|b| b.length_km),
            elapsed_s: t0.elapsed().as_secs_f64(),
        };
        self.reports.push(report.clone());
        report
    }

    /// Step until [`Colony::is_finished`].
    pub fn run_to_end(&mut self) -> Option<&BestPath> {
        while !self.is_finished() {
            self.step();
        }
        self.best.as_ref()
    }

    /// Whether `iterations` iterations have run.
    pub fn is_finished(&self) -> bool {
        self.iteration >= self.params.iterations
    }

    /// Every ant's walk of one iteration; `eta(node, dir, next)` is η^β of a feasible leg.
    /// `SMALL`: the grid has the per-leg table (at most [`heuristic::PER_LEG_MAX_NODES`]
    /// nodes), so its pheromone and η stay in the CPU's caches.
    fn walks<const SMALL: bool>(&mut self, eta: impl Fn(NodeId, u8, NodeId) -> f64 + Copy) {
        let backtrack = self.rules.backtracking && self.params.plus_backtrack > 0;
        let few = (0..8).map(|h| self.world.turn_mask(h).count_ones()).max();
        let sparse = SMALL && few.is_some_and(|n| n <= SPARSE_CANDIDATES);
        #[cfg(test)]
        let sparse = self.sparse_override.unwrap_or(sparse);
        let fillet = self.world.plans_for_track();
        for _ in 0..self.params.ants {
            match (backtrack, sparse, fillet) {
                (true, true, false) => self.walk_backtracking::<true, false>(eta),
                (true, false, false) => self.walk_backtracking::<false, false>(eta),
                (false, true, false) => self.walk::<true, false>(eta),
                (false, false, false) => self.walk::<false, false>(eta),
                (true, true, true) => self.walk_backtracking::<true, true>(eta),
                (true, false, true) => self.walk_backtracking::<false, true>(eta),
                (false, true, true) => self.walk::<true, true>(eta),
                (false, false, true) => self.walk::<false, true>(eta),
            }
        }
    }

    fn walk<const SPARSE: bool, const FILLET: bool>(
        &mut self,
        eta: impl Fn(NodeId, u8, NodeId) -> f64,
    ) {
        let world = &*self.world;
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.visited.fill(0);
            self.stamp = 1;
        }
        let stamp = self.stamp;
        let start_offset = self.tour_nodes.len() as u32;
        let goal = world.goal();
        let max_range = world.scenario().aircraft.max_range_km;
        let exploit = self.rules.exploitation.threshold(&self.params);
        let local = self.rules.local_update;

        let mut cur = world.start();
        let mut heading = world.start_heading();
        let mut length_km = 0.0;
        let mut fillet = Fillet::START;
        self.visited[cur as usize] = stamp;
        self.tour_nodes.push(cur);
        // The step's candidates (only the first n of each are read).
        let mut dirs = [0u8; 8];
        let mut nexts = [0 as NodeId; 8];
        let mut weights = [0.0f64; 8];
        let reached = loop {
            if cur == goal {
                break true;
            }
            let mask = world.legal_mask(cur) & world.turn_mask(heading);
            let mut n = 0usize;
            let mut total = 0.0;
            // Each candidate leg `d`, in direction order: its weight τ^α η^β.
            for_each_direction!(SPARSE, mask, |d| {
                let next = (i64::from(cur) + self.dir_offset[usize::from(d)]) as usize;
                if self.visited[next] == stamp
                    || !within_km(length_km + world.leg_len_km(d), max_range)
                    || (FILLET
                        && world
                            .fillet_step(heading, d, fillet, next == goal as usize)
                            .is_none())
                {
                    continue;
                }
                let wgt = self.pheromone.weight(next) * eta(cur, d, next as NodeId);
                dirs[n] = d;
                nexts[n] = next as NodeId;
                weights[n] = wgt;
                total += wgt;
                n += 1;
            });
            if n == 0 {
                break false;
            }
            let (d, next) = if exploit >= 0.0 && self.rng.random::<f64>() <= exploit {
                // Eq. (12)'s argmax, carrying the direction and the node along (selects,
                // the first largest), so that the next step does not wait on a lookup.
                let (mut best_w, mut d, mut next) = (weights[0], dirs[0], nexts[0]);
                for k in 1..n {
                    let ahead = weights[k] > best_w;
                    best_w = if ahead { weights[k] } else { best_w };
                    d = if ahead { dirs[k] } else { d };
                    next = if ahead { nexts[k] } else { next };
                }
                (d, next)
            } else {
                let k = roulette(&weights[..n], total, &mut self.rng);
                (dirs[k], nexts[k])
            };
            length_km += world.leg_len_km(d);
            if FILLET {
                fillet = world
                    .fillet_step(heading, d, fillet, next == goal)
                    .unwrap_or(fillet);
            }
            if local {
                self.pheromone
                    .local_update(next as usize, self.keep, self.keep_pow);
            }
            self.visited[next as usize] = stamp;
            self.tour_nodes.push(next);
            cur = next;
            heading = d;
        };
        self.tours.push(TourMeta {
            start: start_offset,
            len: self.tour_nodes.len() as u32 - start_offset,
            length_km,
            reached,
        });
    }

    /// `iaca-plus`: a walk that steps back out of dead ends. The stuck node keeps its
    /// visited mark, so it is tabu for the rest of this ant's walk and every node is
    /// entered at most once: the walk ends, at the goal, back at the start with
    /// nothing left to try, or after b·(nx + ny) moves forward (then the ant dies
    /// where it stands, as the paper's ants do). Until a first path is found the
    /// budget b starts at `plus_backtrack` and doubles after every iteration in
    /// which no ant reached the goal, up to [`PLUS_MOVES_MAX`] (deep pockets between
    /// start and goal need more than a straight approach); once there is a best path
    /// of n nodes the budget is 2n moves (an ant that has not arrived by then is lost:
    /// with the larger budget of the first path's search, the few lost ants of a
    /// converged colony made a third of all moves).
    ///
    /// Its start and candidate body are [`Colony::walk`]'s (the direction loop is the
    /// shared [`for_each_direction!`]), written out again on
    /// purpose: sharing the candidate body through a helper, inlined or not, measured
    /// 3–25 % slower per paper run (the loop is a chain of dependent loads, and the
    /// compiler's register use is fragile), and even a shared stamp helper moved
    /// `World::new` at 1000² from 38.4 to 40.6 ms through the crate's code layout.
    fn walk_backtracking<const SPARSE: bool, const FILLET: bool>(
        &mut self,
        eta: impl Fn(NodeId, u8, NodeId) -> f64,
    ) {
        let world = &*self.world;
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.visited.fill(0);
            self.stamp = 1;
        }
        let stamp = self.stamp;
        let start_offset = self.tour_nodes.len() as u32;
        let goal = world.goal();
        let max_range = world.scenario().aircraft.max_range_km;
        let exploit = self.rules.exploitation.threshold(&self.params);
        let local = self.rules.local_update;
        self.back.clear();
        let sides = u64::from(world.nx()) + u64::from(world.ny());
        let b = u64::from(self.params.plus_backtrack);
        let mut moves_left = match &self.best {
            Some(best) => 2 * best.nodes.len() as u64,
            None => self.plus_moves.max(b) * sides,
        };

        let mut cur = world.start();
        let mut heading = world.start_heading();
        let mut length_km = 0.0;
        let mut fillet = Fillet::START;
        self.back_fillet.clear();
        self.visited[cur as usize] = stamp;
        self.tour_nodes.push(cur);
        let mut dirs = [0u8; 8];
        let mut weights = [0.0f64; 8];
        let reached = loop {
            if cur == goal {
                break true;
            }
            let mask = world.legal_mask(cur) & world.turn_mask(heading);
            let mut n = 0usize;
            let mut total = 0.0;
            for_each_direction!(SPARSE, mask, |d| {
                let next = (i64::from(cur) + self.dir_offset[usize::from(d)]) as usize;
                if self.visited[next] == stamp
                    || !within_km(length_km + world.leg_len_km(d), max_range)
                    || (FILLET
                        && world
                            .fillet_step(heading, d, fillet, next == goal as usize)
                            .is_none())
                {
                    continue;
                }
                let wgt = self.pheromone.weight(next) * eta(cur, d, next as NodeId);
                dirs[n] = d;
                weights[n] = wgt;
                total += wgt;
                n += 1;
            });
            if moves_left == 0 {
                break false;
            }
            if n == 0 {
                // Step back: `cur` stays marked, so this ant never enters it again.
                let Some((h, l)) = self.back.pop() else {
                    break false;
                };
                self.tour_nodes.pop();
                cur = *self.tour_nodes.last().expect("the start stays");
                heading = h;
                length_km = l;
                if FILLET {
                    fillet = self.back_fillet.pop().unwrap_or(Fillet::START);
                }
                continue;
            }
            let pick = if exploit >= 0.0 && self.rng.random::<f64>() <= exploit {
                argmax(&weights[..n])
            } else {
                roulette(&weights[..n], total, &mut self.rng)
            };
            let d = dirs[pick];
            let next = (i64::from(cur) + self.dir_offset[usize::from(d)]) as NodeId;
            self.back.push((heading, length_km));
            moves_left -= 1;
            length_km += world.leg_len_km(d);
            if FILLET {
                self.back_fillet.push(fillet);
                fillet = world
                    .fillet_step(heading, d, fillet, next == goal)
                    .unwrap_or(fillet);
            }
            if local {
                self.pheromone
                    .local_update(next as usize, self.keep, self.keep_pow);
            }
            self.visited[next as usize] = stamp;
            self.tour_nodes.push(next);
            cur = next;
            heading = d;
        };
        self.tours.push(TourMeta {
            start: start_offset,
            len: self.tour_nodes.len() as u32 - start_offset,
            length_km,
            reached,
        });
    }

    /// `iaca-plus`, between the walks and the global update: local search on the
    /// iteration-best tour (the improved tour replaces it, so it is what the global
    /// update reinforces), then the best-so-far path and its MAX–MIN bounds.
    fn plus_after_walks(&mut self) {
        let Some(b) = self
            .tours
            .iter()
            .enumerate()
            .filter(|(_, t)| t.reached)
            .min_by(|a, b| a.1.length_km.total_cmp(&b.1.length_km))
            .map(|(k, _)| k)
        else {
            let b = u64::from(self.params.plus_backtrack);
            if self.rules.backtracking && b > 0 {
                self.plus_moves = (self.plus_moves.max(b) * 2).min(PLUS_MOVES_MAX.max(b));
            }
            return;
        };
        let (detour, shortcut) = (
            self.params.plus_local_search_legs,
            self.params.plus_shortcut_legs,
        );
        if self.rules.local_search && (detour > 0 || shortcut >= 2) {
            let t = self.tours[b];
            let mut path = self.tour_nodes[t.start as usize..(t.start + t.len) as usize].to_vec();
            // The same tour as last time (a converged colony) gives the same answer.
            let changed = if path == self.ls_cache.0 {
                path.clone_from(&self.ls_cache.1);
                self.ls_cache.0 != self.ls_cache.1
            } else {
                let ls = self.local_search.get_or_insert_with(|| {
                    Box::new(plus::LocalSearch::new(self.world.node_count()))
                });
                self.ls_cache.0.clone_from(&path);
                let good = self.best.as_ref().map(|b| b.length_km);
                let mut changed =
                    ls.improve_towards(&self.world, &mut path, detour, shortcut, good);
                if changed && !self.world.fillets_fit(&path) {
                    // Under `plan_for_track` an improvement whose turns leave no room
                    // for their fillets is not taken: the tour stays as walked.
                    path.clone_from(&self.ls_cache.0);
                    changed = false;
                }
                self.ls_cache.1.clone_from(&path);
                changed
            };
            if changed {
                let length_km = self.world.path_length_km(&path);
                let start = self.tour_nodes.len() as u32;
                self.tour_nodes.extend_from_slice(&path);
                self.tours[b] = TourMeta {
                    start,
                    len: path.len() as u32,
                    length_km,
                    reached: true,
                };
            }
        }
        let t = self.tours[b];
        if self
            .best
            .as_ref()
            .is_none_or(|best| t.length_km < best.length_km)
        {
            self.best = Some(BestPath {
                nodes: self.tour_nodes[t.start as usize..(t.start + t.len) as usize].to_vec(),
                length_km: t.length_km,
                iteration: self.iteration + 1,
            });
            if self.rules.bounds == rules::Bounds::MaxMin && self.params.plus_p_best > 0.0 {
                let bounds = self.derived_bounds();
                let p = &self.params;
                self.pheromone.reconfigure(p.alpha, p.rho, bounds);
            }
        }
    }

    /// `iaca-plus`: MAX–MIN bounds from the best-so-far path (Stützle & Hoos 2000),
    /// in eq. (3)'s scaling: τ_max = (N + 2)·Q / L_bs, the fixed point of eq. (3) on a
    /// node that every ant, the iteration best and the best-so-far path deposit on;
    /// τ_min = min(τ_max·(1 − p^(1/n)) / ((c − 1)·p^(1/n)), τ_max/2) with p = `plus_p_best`, n the
    /// legs of the best path and c the directions the turn limit leaves (at least 2). Stored in
    /// `plus_bounds`.
    fn derived_bounds(&mut self) -> [f64; 2] {
        let best = self.best.as_ref().expect("a best-so-far path");
        let p = &self.params;
        let tau_max = (f64::from(p.ants) + 2.0) * p.q / best.length_km;
        let n = (best.nodes.len().max(2) - 1) as f64;
        let c = f64::from(self.world.turn_mask(0).count_ones().max(2));
        let root = p.plus_p_best.powf(1.0 / n);
        // Capped at τ_max / 2 (on very short paths the formula exceeds τ_max).
        let tau_min = (tau_max * (1.0 - root) / ((c - 1.0) * root)).min(tau_max / 2.0);
        let bounds = [tau_min, tau_max];
        self.plus_bounds = Some(bounds);
        bounds
    }

    fn global_update(&mut self) {
        let q = self.params.q;
        let iter_best = self
            .tours
            .iter()
            .filter(|t| t.reached)
            .min_by(|a, b| a.length_km.total_cmp(&b.length_km))
            .copied();
        let deposit = self.rules.deposit;
        let (all_ants, best_again, scale) = (
            deposit.all_ants(),
            deposit.iteration_best(),
            deposit.weight(&self.params),
        );
        let add = |t: &TourMeta, delta: &mut [f64], touched: &mut Vec<u32>, nodes: &[NodeId]| {
            let amount = q / t.length_km;
            // Every node the tour enters (the start is never entered).
            for &j in &nodes[t.start as usize + 1..(t.start + t.len) as usize] {
                if delta[j as usize] == 0.0 {
                    touched.push(j);
                }
                delta[j as usize] += amount;
            }
        };
        if all_ants {
            for t in self.tours.iter().filter(|t| t.reached) {
                add(t, &mut self.delta, &mut self.touched, &self.tour_nodes);
            }
        }
        if best_again && let Some(b) = iter_best {
            add(&b, &mut self.delta, &mut self.touched, &self.tour_nodes);
        }
        if self.rules.bounds == rules::Bounds::MaxMin
            && self.params.plus_p_best > 0.0
            && let Some(best) = &self.best
        {
            // Δτ of the best-so-far path, Q / L_bs on every node it enters.
            let amount = q / best.length_km;
            for &j in &best.nodes[1..] {
                if self.delta[j as usize] == 0.0 {
                    self.touched.push(j);
                }
                self.delta[j as usize] += amount;
            }
        }
        self.pheromone
            .global_update(&self.touched, &self.delta, scale);
        for &j in &self.touched {
            self.delta[j as usize] = 0.0;
        }
        self.touched.clear();
    }

    /// Change parameters mid-run; they take effect from the next iteration.
    pub fn set_params(&mut self, params: ColonyParams) -> Result<ParamChange, ParamError> {
        params.validate()?;
        let old = std::mem::replace(&mut self.params, params);
        // The local search's keys may have changed.
        self.ls_cache.0.clear();
        let p = &self.params;
        if old == *p {
            return Ok(ParamChange::Unchanged);
        }
        let max_min = self.rules.bounds == rules::Bounds::MaxMin;
        let plus_changed =
            max_min && (old.plus_p_best != p.plus_p_best || old.ants != p.ants || old.q != p.q);
        if old.alpha != p.alpha
            || old.rho != p.rho
            || old.tau_min != p.tau_min
            || old.tau_max != p.tau_max
            || plus_changed
        {
            let bounds = if max_min && p.plus_p_best > 0.0 && self.best.is_some() {
                self.derived_bounds()
            } else {
                self.plus_bounds = None;
                self.rules.bounds.initial(&self.params)
            };
            let p = &self.params;
            self.pheromone.reconfigure(p.alpha, p.rho, bounds);
        }
        let p = &self.params;
        if !self.heuristic.matches(self.rules.heuristic.kind(p), p) {
            self.heuristic = Arc::new(Self::build_heuristic(&self.world, self.variant, p));
        }
        (self.keep, self.keep_pow) = keep_factors(self.rules, p);
        if old.tau0 != p.tau0 || old.tau_goal != p.tau_goal {
            Ok(ParamChange::NeedsRestart)
        } else {
            Ok(ParamChange::Applied)
        }
    }

    /// Carry pheromone values over (e.g. from a run on an edited world of the same grid).
    pub fn set_pheromone(&mut self, values: &[f64]) {
        self.pheromone.set_values(values);
    }

    /// The world.
    pub fn world(&self) -> &Arc<World> {
        &self.world
    }
    /// The algorithm.
    pub fn variant(&self) -> Variant {
        self.variant
    }
    /// The parameters in force.
    pub fn params(&self) -> &ColonyParams {
        &self.params
    }
    /// The seed this run started from.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// Iterations completed.
    pub fn iteration(&self) -> u32 {
        self.iteration
    }
    /// The best path so far.
    pub fn best(&self) -> Option<&BestPath> {
        self.best.as_ref()
    }
    /// One report per completed iteration.
    pub fn reports(&self) -> &[IterationReport] {
        &self.reports
    }
    /// The last iteration's tours, one per ant, in walking order.
    pub fn tours(&self) -> impl ExactSizeIterator<Item = TourView<'_>> + '_ {
        self.tours.iter().map(|t| TourView {
            nodes: &self.tour_nodes[t.start as usize..(t.start + t.len) as usize],
            length_km: t.length_km,
            reached: t.reached,
        })
    }
    /// τ of every node (O(grid area); for display).
    pub fn pheromone(&self) -> Vec<f64> {
        self.pheromone.values()
    }
    /// τ of one node.
    pub fn pheromone_at(&self, node: NodeId) -> f64 {
        self.pheromone.value(node as usize)
    }
    /// The heuristic table in use.
    pub fn heuristic(&self) -> &Arc<Heuristic> {
        &self.heuristic
    }
}

/// Eq. (2)'s factors (1 − ξ) and (1 − ξ)^α of the local update (1 without one).
fn keep_factors(rules: Rules, p: &ColonyParams) -> (f64, f64) {
    if rules.local_update {
        (1.0 - p.xi, (1.0 - p.xi).powf(p.alpha))
    } else {
        (1.0, 1.0)
    }
}

/// `iaca-plus`: the largest that budget grows to.
const PLUS_MOVES_MAX: u64 = 256;

/// Up to this many directions after a turn, [`Colony::walk`] visits the candidates
/// by the mask's set bits (a loop of as many rounds as there are candidates);
/// beyond, over all eight directions, whose skips the CPU predicts better. Measured
/// (criterion): a paper run 1.08 → 0.99 ms; by the set bits the 8-neighbour
/// `peer-discs.toml` ran 14 % slower, and a 1000² iteration, whose candidates miss
/// the caches, 10 % slower (there the eight predicted skips let the loads overlap),
/// so large grids keep the loop over all eight.
const SPARSE_CANDIDATES: u32 = 4;

/// Eq. (12), q ≤ q0: the candidate with the largest τ^α η^β (the first on ties).
#[inline(always)]
fn argmax(weights: &[f64]) -> usize {
    // Selects, not branches: which candidate leads is a coin toss to the CPU.
    let (mut best, mut best_w) = (0, weights[0]);
    for (k, &w) in weights.iter().enumerate().skip(1) {
        let ahead = w > best_w;
        best = if ahead { k } else { best };
        best_w = if ahead { w } else { best_w };
    }
    best
}

/// Eq. (13): pick k with probability weights[k] / total; uniformly if every weight is 0.
#[inline(always)]
fn roulette(weights: &[f64], total: f64, rng: &mut Xoshiro256PlusPlus) -> usize {
    if !(total > 0.0 && total.is_finite()) {
        return rng.random_range(0..weights.len());
    }
    let r = rng.random::<f64>() * total;
    let mut acc = 0.0;
    for (k, w) in weights.iter().enumerate() {
        acc += w;
        if r < acc {
            return k;
        }
    }
    weights.len() - 1
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run reads the per-target table (large grids) exactly as the per-leg one.
    #[test]
    fn both_table_layouts_give_the_same_run() {
        let easy = crate::Scenario::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/easy.toml"
        )))
        .unwrap();
        for s in [crate::Scenario::paper(), easy] {
            let grid = s.space.grid;
            let world = Arc::new(World::new(&s).unwrap());
            for variant in [Variant::Iaca, Variant::FormerIaca, Variant::Aca] {
                let p = ColonyParams::paper_defaults();
                let kind = variant.rules().heuristic.kind(&p);
                let layouts = [PER_LEG_MAX_NODES_FOR_TESTS, 0].map(|max| {
                    Arc::new(Heuristic::with_layout(
                        &world,
                        kind,
                        [p.w, p.beta, p.plus_heuristic_floor, p.plus_safety_km],
                        max,
                    ))
                });
                let mut found = 0;
                for seed in 1..=4 {
                    let [a, b] = layouts.clone().map(|h| {
                        let mut c =
                            Colony::with_heuristic(world.clone(), variant, p.clone(), seed, h)
                                .unwrap();
                        c.run_to_end();
                        (c.best().cloned(), c.pheromone())
                    });
                    found += usize::from(a.0.is_some());
                    assert_eq!(a.0, b.0, "{variant:?} {grid:?} seed {seed}");
                    assert!(
                        a.1.iter()
                            .zip(&b.1)
                            .all(|(x, y)| x.to_bits() == y.to_bits())
                    );
                }
                assert!(found > 0, "{variant:?} {grid:?}: no run found a path");
            }
        }
    }

    const PER_LEG_MAX_NODES_FOR_TESTS: usize = heuristic::PER_LEG_MAX_NODES;

    /// The walks' two candidate loops (by set bits, over all eight directions) make
    /// the same runs, bit for bit, under a narrow and a wide turn limit, for every
    /// variant (iaca-plus's backtracking walk included).
    #[test]
    fn both_candidate_loops_give_the_same_run() {
        let easy = crate::Scenario::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/easy.toml"
        )))
        .unwrap();
        let mut wide = crate::Scenario::paper();
        wide.aircraft.max_turn_deg = 135.0;
        for s in [crate::Scenario::paper(), easy, wide] {
            let world = Arc::new(World::new(&s).unwrap());
            let mut found = 0;
            for variant in [
                Variant::Iaca,
                Variant::FormerIaca,
                Variant::Aca,
                Variant::IacaPlus,
            ] {
                for seed in 1..=3 {
                    let [a, b] = [true, false].map(|sparse| {
                        let mut c =
                            Colony::new(world.clone(), variant, s.colony.clone(), seed).unwrap();
                        c.sparse_override = Some(sparse);
                        c.run_to_end();
                        (c.best().cloned(), c.reports.clone(), c.pheromone())
                    });
                    found += usize::from(a.0.is_some());
                    assert_eq!(a.0, b.0, "{variant:?} {} seed {seed}", s.name);
                    assert_eq!(a.1.len(), b.1.len());
                    for (x, y) in a.1.iter().zip(&b.1) {
                        assert_eq!((x.succeeded, x.best_km), (y.succeeded, y.best_km));
                    }
                    assert!(
                        a.2.iter()
                            .zip(&b.2)
                            .all(|(x, y)| x.to_bits() == y.to_bits())
                    );
                }
            }
            assert!(found > 0, "{}: no run found a path", s.name);
        }
    }

    #[test]
    fn argmax_takes_the_first_largest() {
        assert_eq!(argmax(&[1.0, 3.0, 3.0, 2.0]), 1);
    }

    #[test]
    fn roulette_follows_probabilities() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        let w = [1.0, 3.0, 0.0];
        let mut counts = [0u32; 3];
        for _ in 0..40_000 {
            counts[roulette(&w, 4.0, &mut rng)] += 1;
        }
        assert_eq!(counts[2], 0);
        let share = f64::from(counts[1]) / 40_000.0;
        assert!((share - 0.75).abs() < 0.01, "{share}");
    }
}
