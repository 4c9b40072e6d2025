//! How much memory a planning job needs, from the grid's size alone, so that a
//! front end can compare it with what the machine has before anything runs.
//!
//! A job holds *shared* data once per world (the world's per-node tables and the
//! η tables its colonies read) and *per-run* data once per run in progress (a
//! colony's pheromone, visited stamps and deposits; the exact search's tables), so
//! its peak on `t` worker threads is about `shared + t · per_run`. The colony's
//! figures are the bytes it allocates; the pheromone, stamps and deposits are
//! allocated zeroed, so the memory a run actually touches is often far less (only
//! the pages of nodes its ants reach). The exact search's hash map grows with the
//! states it expands: [`OPTIMAL_BYTES_PER_NODE`] is measured, not a bound.

use crate::algorithm::Algorithm;
use crate::colony::heuristic::{HeuristicKind, PER_LEG_MAX_NODES};
use crate::colony::{Variant, pheromone};
use crate::params::ColonyParams;
use crate::scenario::Scenario;

/// Bytes a [`World`](crate::World) keeps per node: altitude (8), block code (2),
/// legal-leg mask (1), plus the reachability search's masks while it runs (2).
pub const WORLD_BYTES_PER_NODE: u64 = 13;

/// Bytes per node while a world is built, on top of what it keeps: the diagonal
/// cells' flags (1) and the reachability search's stack (4).
pub const WORLD_BUILD_BYTES_PER_NODE: u64 = 5;

/// Bytes of one colony run per node: pheromone ([`pheromone::BYTES_PER_NODE`]),
/// the visited stamp (4) and the deposit (8).
pub const COLONY_RUN_BYTES_PER_NODE: u64 = pheromone::BYTES_PER_NODE as u64 + 4 + 8;

/// `iaca-plus` adds the local search's position of each node (4).
pub const PLUS_RUN_BYTES_PER_NODE: u64 = COLONY_RUN_BYTES_PER_NODE + 4;

/// Bytes of one exact search per node: its dense tables (conflict bits 1, seen
/// flags 1, the relaxed cost-to-go 9 × 8) and its A* map, measured at about 64
/// bytes a node on a 4000 × 4000 grid (16 million nodes) whose search expands
/// every reachable state.
pub const OPTIMAL_BYTES_PER_NODE: u64 = 74 + 64;

/// Fixed bytes of any run, whatever the grid (tours, reports, buffers).
pub const RUN_BASE_BYTES: u64 = 1 << 20;

/// Memory a job needs: see the module docs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MemoryEstimate {
    /// Held once, whatever the thread count, bytes.
    pub shared_bytes: u64,
    /// Held by every run in progress, bytes.
    pub per_run_bytes: u64,
    /// A run made alone while no other runs (the exact search in `compare`), bytes.
    pub alone_bytes: u64,
}

impl MemoryEstimate {
    /// The peak on `threads` worker threads, each costing `per_thread_bytes` besides
    /// its run (its stack and allocator arena), bytes.
    pub fn peak_bytes(&self, threads: usize, per_thread_bytes: u64) -> u64 {
        let t = threads as u64;
        let parallel = t.saturating_mul(self.per_run_bytes.saturating_add(per_thread_bytes));
        self.shared_bytes
            .saturating_add(parallel.max(self.alone_bytes))
    }

    /// The most threads (at most `wanted`) whose peak fits in `budget_bytes`; 0 when
    /// not even one does.
    pub fn threads_within(&self, wanted: usize, per_thread_bytes: u64, budget_bytes: u64) -> usize {
        (1..=wanted)
            .rev()
            .find(|&t| self.peak_bytes(t, per_thread_bytes) <= budget_bytes)
            .unwrap_or(0)
    }
}

/// Nodes of a scenario's grid.
pub fn nodes(scenario: &Scenario) -> u64 {
    u64::from(scenario.space.grid[0]) * u64::from(scenario.space.grid[1])
}

/// A world's bytes: what it keeps, and while it is built, each row's list of the
/// peaks that reach it (16 bytes a peak, one list per worker thread; counted twice).
pub fn world_bytes(scenario: &Scenario) -> u64 {
    let n = nodes(scenario);
    n * (WORLD_BYTES_PER_NODE + WORLD_BUILD_BYTES_PER_NODE) + scenario.peaks.len() as u64 * 32
}

/// The η table of a variant on a scenario's grid while it is built, bytes
/// ([`crate::colony::Heuristic`]): `iaca-plus`'s 8 values a node per leg; the
/// paper's heuristics 4 per target node, spread out to 8 per leg on grids of up to
/// [`PER_LEG_MAX_NODES`] nodes (both alive while that runs) with the threat centres'
/// squared distances per column; plus the legal masks.
pub fn heuristic_bytes(scenario: &Scenario, variant: Variant, params: &ColonyParams) -> u64 {
    let n = nodes(scenario);
    if variant.rules().heuristic.kind(params) == HeuristicKind::Plus {
        return n * (64 + 1);
    }
    let centres = (scenario.peaks.len() + scenario.wind_shears.len()) as u64;
    let columns = u64::from(scenario.space.grid[0]) * centres * 8;
    let per_node = if n <= PER_LEG_MAX_NODES as u64 {
        32 + 64
    } else {
        32
    };
    n * (per_node + 1) + columns
}

/// One run of `algorithm` on a grid of `nodes` nodes, bytes.
pub fn run_bytes(nodes: u64, algorithm: Algorithm) -> u64 {
    let per_node = match algorithm {
        Algorithm::Optimal => OPTIMAL_BYTES_PER_NODE,
        Algorithm::Colony(v) if v.rules().local_search => PLUS_RUN_BYTES_PER_NODE,
        Algorithm::Colony(_) => COLONY_RUN_BYTES_PER_NODE,
    };
    RUN_BASE_BYTES + nodes * per_node
}

/// `iaca plan` and `iaca compare` on one world: the algorithms run one after another,
/// each colony's runs in parallel sharing one η table, the exact search alone.
pub fn compare_estimate(scenario: &Scenario, algorithms: &[Algorithm]) -> MemoryEstimate {
    let n = nodes(scenario);
    let mut e = MemoryEstimate {
        shared_bytes: world_bytes(scenario),
        ..MemoryEstimate::default()
    };
    let mut table = 0;
    for &a in algorithms {
        match a {
            Algorithm::Optimal => e.alone_bytes = e.alone_bytes.max(run_bytes(n, a)),
            Algorithm::Colony(v) => {
                table = table.max(heuristic_bytes(scenario, v, &scenario.colony));
                e.per_run_bytes = e.per_run_bytes.max(run_bytes(n, a));
            }
        }
    }
    e.shared_bytes += table;
    e
}

/// Format a byte count for messages: `512 MB`, `1.3 GB` (decimal units).
pub fn fmt_bytes(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.0} MB", b / 1e6)
    } else {
        format!("{:.0} kB", (b / 1e3).max(1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_peak_grows_with_threads_and_the_fit_lowers_them() {
        let e = MemoryEstimate {
            shared_bytes: 1000,
            per_run_bytes: 100,
            alone_bytes: 350,
        };
        assert_eq!(
            e.peak_bytes(1, 0),
            1350,
            "the lone run dominates one thread"
        );
        assert_eq!(e.peak_bytes(8, 10), 1000 + 8 * 110);
        assert_eq!(e.threads_within(8, 10, 1000 + 5 * 110), 5);
        assert_eq!(e.threads_within(8, 10, 1000 + 100 * 110), 8);
        assert_eq!(e.threads_within(8, 10, 1349), 0, "not even one thread fits");
    }

    #[test]
    fn the_paper_grid_is_small_and_4000_squared_is_not() {
        let s = Scenario::paper();
        let a: Vec<Algorithm> = ["iaca", "iaca-plus", "optimal"]
            .iter()
            .map(|n| n.parse().unwrap())
            .collect();
        let small = compare_estimate(&s, &a);
        assert!(small.peak_bytes(2, 0) < 10_000_000, "{small:?}");
        let mut big = s.clone();
        big.space.grid = [4000, 4000];
        let big = compare_estimate(&big, &a);
        // 16 million nodes: the world and iaca-plus's per-leg table, over 1 GB shared;
        // each iaca-plus run 640 MB allocated.
        assert!(big.shared_bytes > 1_200_000_000, "{big:?}");
        assert_eq!(big.per_run_bytes, RUN_BASE_BYTES + 16_000_000 * 40);
        assert_eq!(fmt_bytes(big.per_run_bytes), "641 MB");
        assert_eq!(fmt_bytes(2_345_000_000), "2.3 GB");
    }
}
