//! Criterion benchmarks of the engine: one colony run, the exact optimum,
//! world building, the flyable track, and how an iteration scales with grid size.
#![expect(missing_docs, reason = "criterion_group! generates an undocumented fn")]

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use iaca::{Algorithm, Colony, ColonyParams, Scenario, Variant, World, optimal, plan};

fn scaled(side: u32) -> Scenario {
    let mut s = Scenario::paper();
    s.space.grid = [side, side];
    s
}

fn bench(c: &mut Criterion) {
    let scenario = Scenario::paper();
    let world = Arc::new(World::new(&scenario).expect("paper scenario"));
    let params = ColonyParams::paper_defaults();
    let heuristic = Arc::new(Colony::build_heuristic(&world, Variant::Iaca, &params));

    c.bench_function("iaca run, paper.toml (50 it × 20 ants)", |b| {
        let mut seed = 0;
        b.iter(|| {
            seed += 1;
            plan(
                &world,
                Algorithm::Colony(Variant::Iaca),
                &params,
                seed,
                Some(&heuristic),
            )
            .expect("plan")
        });
    });
    c.bench_function("iaca run incl. heuristic table, paper.toml", |b| {
        b.iter(|| plan(&world, Algorithm::Colony(Variant::Iaca), &params, 1, None).expect("plan"));
    });
    c.bench_function("optimal, paper.toml", |b| {
        b.iter(|| optimal::shortest_path(black_box(&world)))
    });
    c.bench_function("world build, paper.toml", |b| {
        b.iter(|| World::new(black_box(&scenario)))
    });
    let best = optimal::shortest_path(&world)
        .path()
        .expect("the paper's optimum")
        .nodes
        .clone();
    c.bench_function("flyable track of the optimum, paper.toml", |b| {
        b.iter(|| {
            iaca::track::build(
                &world,
                black_box(&best),
                &iaca::track::TrackOptions::default(),
            )
        })
    });

    let mut group = c.benchmark_group("grid side");
    group.sample_size(10);
    for side in [50u32, 200, 1000] {
        let scenario = scaled(side);
        group.bench_function(format!("world build {side}x{side}"), |b| {
            b.iter(|| World::new(black_box(&scenario)))
        });
        let w = Arc::new(World::new(&scenario).expect("scaled world"));
        group.bench_function(format!("optimal {side}x{side}"), |b| {
            b.iter(|| optimal::shortest_path(black_box(&w)))
        });
        group.bench_function(format!("heuristic table {side}x{side}"), |b| {
            b.iter(|| Colony::build_heuristic(&w, Variant::Iaca, &params));
        });
        if let Some(o) = optimal::shortest_path(&w).path() {
            let nodes = o.nodes.clone();
            group.bench_function(format!("flyable track {side}x{side}"), |b| {
                b.iter(|| {
                    iaca::track::build(&w, black_box(&nodes), &iaca::track::TrackOptions::default())
                })
            });
        }
        let long = ColonyParams {
            iterations: iaca::params::MAX_ITERATIONS,
            ..params.clone()
        };
        let mut colony = Colony::new(w, Variant::Iaca, long, 1).expect("colony");
        // Report the work an iteration does here: ant steps, so the time per step can be read off.
        let mut steps = 0usize;
        for _ in 0..5 {
            colony.step();
            steps += colony.tours().map(|t| t.nodes.len() - 1).sum::<usize>();
        }
        eprintln!(
            "{side}x{side}: {:.0} ant steps per iteration (20 ants)",
            steps as f64 / 5.0
        );
        group.bench_function(format!("one iaca iteration {side}x{side}"), |b| {
            b.iter(|| colony.step())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
