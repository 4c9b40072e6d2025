//! The ant colonies of the paper, stepped one iteration at a time.
//!
//! * [`Variant::Iaca`]: the paper's IACA (Section 3): goal pheromone, local
//!   update eq. (2), global update eq. (3)–(6) from every successful ant plus
//!   the iteration-best again, clamp to [τ_min, τ_max], heuristic eq. (7)–(11),
//!   transition rule eq. (12)–(13).
//! * [`Variant::FormerIaca`]: the same, but the global update adds only Δτ*.
//! * [`Variant::Aca`]: the conventional ACA: uniform pheromone, η = 1/d_ij,
//!   rule (13) only, no local update, Ant System update from all ants, no clamp.
//!
//! Reference: "Improved ant colony algorithm for path planning of fixed wing
//! unmanned aerial vehicle" (`shared/paper/iaca-fixed-wing-uav.md`).
//!
//! The inner loop allocates nothing: tours go into one reused buffer, visited
//! marks are generation stamps, and pheromone evaporates lazily
//! ([`pheromone`]), so an iteration costs O(tour lengths), not O(grid).

pub mod heuristic;
pub mod pheromone;

use std::sync::Arc;
use std::time::Instant;

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

use crate::error::ParamError;
use crate::params::ColonyParams;
use crate::tolerance::within_km;
use crate::world::{DIRS, NO_HEADING, NodeId, World};
pub use heuristic::{Heuristic, HeuristicKind, eta};
use pheromone::Pheromone;

/// Which colony algorithm runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variant {
    /// The paper's improved ant colony algorithm.
    Iaca,
    /// The "former IACA": global update from the iteration-best path only.
    FormerIaca,
    /// The conventional ant colony algorithm (Ant System).
    Aca,
}

impl Variant {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Iaca => "iaca",
            Self::FormerIaca => "former-iaca",
            Self::Aca => "aca",
        }
    }
}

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
        Heuristic::new(world, heuristic_kind(variant), params.w, params.beta)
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
        let heuristic = if heuristic.matches(heuristic_kind(variant), params.w, params.beta) {
            heuristic
        } else {
            Arc::new(Self::build_heuristic(&world, variant, &params))
        };
        let n = world.node_count();
        let nx = i64::from(world.nx());
        let dir_offset = std::array::from_fn(|d| i64::from(DIRS[d].0) + i64::from(DIRS[d].1) * nx);
        let pheromone = Self::initial_pheromone(&world, variant, &params);
        let (keep, keep_pow) = keep_factors(variant, &params);
        Ok(Self {
            variant,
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
            params,
            world,
        })
    }

    fn initial_pheromone(world: &World, variant: Variant, p: &ColonyParams) -> Pheromone {
        let n = world.node_count();
        let goal = world.goal() as usize;
        match variant {
            Variant::Aca => Pheromone::new(
                n,
                goal,
                p.tau0,
                p.tau0,
                pheromone_bounds(variant, p),
                p.alpha,
                p.rho,
            ),
            _ => Pheromone::new(
                n,
                goal,
                p.tau0,
                p.tau_goal,
                pheromone_bounds(variant, p),
                p.alpha,
                p.rho,
            ),
        }
    }

    /// Run one iteration: every ant walks, then the global update.
    pub fn step(&mut self) -> IterationReport {
        let t0 = Instant::now();
        self.tour_nodes.clear();
        self.tours.clear();
        for _ in 0..self.params.ants {
            self.walk();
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

    fn walk(&mut self) {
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
        let exploit = if self.variant == Variant::Aca {
            -1.0
        } else {
            self.params.q0
        };
        let local = self.variant != Variant::Aca;

        let mut cur = world.start();
        let mut heading = NO_HEADING;
        let mut length_km = 0.0;
        self.visited[cur as usize] = stamp;
        self.tour_nodes.push(cur);
        let reached = loop {
            if cur == goal {
                break true;
            }
            let mask = world.legal_mask(cur) & world.turn_mask(heading);
            let mut dirs = [0u8; 8];
            let mut weights = [0.0f64; 8];
            let mut n = 0usize;
            let mut total = 0.0;
            for d in 0..8u8 {
                if mask >> d & 1 == 0 {
                    continue;
                }
                let next = (i64::from(cur) + self.dir_offset[usize::from(d)]) as usize;
                if self.visited[next] == stamp
                    || !within_km(length_km + world.leg_len_km(d), max_range)
                {
                    continue;
                }
                let wgt = self.pheromone.weight(next) * self.heuristic.eta_pow(cur, d);
                dirs[n] = d;
                weights[n] = wgt;
                total += wgt;
                n += 1;
            }
            if n == 0 {
                break false;
            }
            let pick = if exploit >= 0.0 && self.rng.random::<f64>() <= exploit {
                argmax(&weights[..n])
            } else {
                roulette(&weights[..n], total, &mut self.rng)
            };
            let d = dirs[pick];
            let next = (i64::from(cur) + self.dir_offset[usize::from(d)]) as NodeId;
            length_km += world.leg_len_km(d);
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

    fn global_update(&mut self) {
        let q = self.params.q;
        let iter_best = self
            .tours
            .iter()
            .filter(|t| t.reached)
            .min_by(|a, b| a.length_km.total_cmp(&b.length_km))
            .copied();
        let (all_ants, best_again, scale) = match self.variant {
            Variant::Iaca => (true, true, self.params.rho),
            Variant::FormerIaca => (false, true, self.params.rho),
            Variant::Aca => (true, false, 1.0),
        };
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
        let p = &self.params;
        if old == *p {
            return Ok(ParamChange::Unchanged);
        }
        if old.alpha != p.alpha
            || old.rho != p.rho
            || old.tau_min != p.tau_min
            || old.tau_max != p.tau_max
        {
            self.pheromone
                .reconfigure(p.alpha, p.rho, pheromone_bounds(self.variant, p));
        }
        if !self
            .heuristic
            .matches(heuristic_kind(self.variant), p.w, p.beta)
        {
            self.heuristic = Arc::new(Self::build_heuristic(&self.world, self.variant, p));
        }
        (self.keep, self.keep_pow) = keep_factors(self.variant, p);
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

fn heuristic_kind(variant: Variant) -> HeuristicKind {
    match variant {
        Variant::Aca => HeuristicKind::InverseDistance,
        _ => HeuristicKind::Safety,
    }
}

fn pheromone_bounds(variant: Variant, p: &ColonyParams) -> [f64; 2] {
    match variant {
        Variant::Aca => [0.0, f64::INFINITY],
        _ => [p.tau_min, p.tau_max],
    }
}

fn keep_factors(variant: Variant, p: &ColonyParams) -> (f64, f64) {
    match variant {
        Variant::Aca => (1.0, 1.0),
        _ => (1.0 - p.xi, (1.0 - p.xi).powf(p.alpha)),
    }
}

/// Eq. (12), q ≤ q0: the candidate with the largest τ^α η^β (the first on ties).
fn argmax(weights: &[f64]) -> usize {
    let mut best = 0;
    for (k, w) in weights.iter().enumerate().skip(1) {
        if *w > weights[best] {
            best = k;
        }
    }
    best
}

/// Eq. (13): pick k with probability weights[k] / total; uniformly if every weight is 0.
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
