//! The memory estimate ([`iaca::memory`]) is an upper bound of what the world, an η
//! table and a run allocate, and not far above it. One test in its own binary: the
//! allocator's counts are process-wide.

use std::sync::Arc;

use iaca::{Algorithm, Colony, ColonyParams, Scenario, World, memory, plan, stats};
use peak_alloc::PeakAlloc;

#[global_allocator]
static ALLOC: PeakAlloc = PeakAlloc;

/// The allocation peak of `f` above what was live when it started, bytes.
fn peak_of<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = ALLOC.current_usage();
    ALLOC.reset_peak_usage();
    let out = f();
    (out, ALLOC.peak_usage().saturating_sub(base))
}

#[test]
fn the_estimate_bounds_what_a_colony_run_allocates() {
    let mut s = Scenario::paper();
    s.space.grid = [300, 300];
    let world = Arc::new(World::new(&s).expect("valid"));
    let n = memory::nodes(&s);
    for name in ["iaca", "iaca-plus"] {
        let alg: Algorithm = name.parse().expect("valid");
        let Algorithm::Colony(v) = alg else {
            unreachable!()
        };
        let mut params = ColonyParams::paper_defaults();
        params.iterations = 5;
        let (_, table_peak) = peak_of(|| Colony::build_heuristic(&world, v, &params));
        let h = Arc::new(Colony::build_heuristic(&world, v, &params));
        let (_, run_peak) = peak_of(|| plan(&world, alg, &params, 3, Some(&h)).expect("valid"));
        let table = memory::heuristic_bytes(&s, v, &params) as usize;
        let run = memory::run_bytes(n, alg) as usize;
        assert!(table_peak <= table, "{name}: table {table_peak} > {table}");
        assert!(
            table_peak * 2 > table,
            "{name}: table {table_peak} ≪ {table}"
        );
        assert!(run_peak <= run, "{name}: run {run_peak} > {run}");
        assert!(run_peak * 2 > run, "{name}: run {run_peak} ≪ {run}");
    }
    let (_, world_peak) = peak_of(|| World::new(&s).expect("valid").goal_reachable());
    let world_estimate = memory::world_bytes(&s) as usize;
    assert!(
        world_peak <= world_estimate,
        "world {world_peak} > {world_estimate}"
    );
    assert!(
        world_peak * 2 > world_estimate,
        "world {world_peak} ≪ {world_estimate}"
    );
    // Monte-Carlo runs share the world and the table: compare's estimate covers them.
    let alg: Algorithm = "iaca-plus".parse().expect("valid");
    let e = memory::compare_estimate(&s, &[alg]);
    let mut params = s.colony.clone();
    params.iterations = 3;
    let threads = rayon::current_num_threads();
    let (_, peak) =
        peak_of(|| stats::monte_carlo(&world, alg, &params, 4, 0, &|| {}).expect("valid"));
    assert!(
        peak as u64 <= e.peak_bytes(threads, 0),
        "{peak} > {:?} on {threads}",
        e
    );
}
