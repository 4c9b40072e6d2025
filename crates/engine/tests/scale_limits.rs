//! What large or impossible jobs cost: a world where no path exists is proved so
//! before any ant walks (and the proof's outcome is exactly the one a colony's run
//! gives), and sweeps build their worlds in batches whose size does not change a
//! result.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use iaca::sweep::{Experiment, Vary};
use iaca::{Algorithm, Colony, ColonyParams, Scenario, World, plan};

fn infeasible() -> Scenario {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/infeasible.toml"
    ))
    .expect("valid");
    Scenario::from_toml_str(&text, "infeasible.toml").expect("valid")
}

#[test]
fn an_impossible_world_is_proved_so_and_the_proof_gives_the_runs_outcome() {
    let world = Arc::new(World::new(&infeasible()).expect("valid"));
    assert!(!world.goal_reachable());
    let params = ColonyParams::paper_defaults();
    for name in ["iaca", "former-iaca", "aca", "iaca-plus"] {
        let alg: Algorithm = name.parse().expect("valid");
        let Algorithm::Colony(variant) = alg else {
            unreachable!()
        };
        let proved = plan(&world, alg, &params, 7, None).expect("valid");
        assert!(proved.no_path_proved, "{name}");
        // The colony run the proof stands for: every ant of every iteration dies.
        let mut colony = Colony::new(world.clone(), variant, params.clone(), 7).expect("valid");
        assert!(colony.run_to_end().is_none(), "{name}");
        let walked: u64 = colony
            .reports()
            .iter()
            .map(|r| u64::from(r.succeeded + r.dead_ants))
            .sum();
        assert_eq!(proved.ants_walked, walked, "{name}");
        assert_eq!(proved.ants_reached, 0, "{name}");
        let per_iteration: Vec<Option<f64>> = colony.reports().iter().map(|r| r.best_km).collect();
        assert_eq!(proved.best_per_iteration_km, per_iteration, "{name}");
        assert_eq!(proved.last_iteration_km, None, "{name}");
        assert!(proved.nodes.is_empty());
    }
    let optimal = plan(&world, Algorithm::Optimal, &params, 0, None).expect("valid");
    assert!(optimal.no_path_proved && !optimal.optimum_unknown);
    // Bad parameters are still refused, proof or not.
    let mut bad = params.clone();
    bad.rho = 2.0;
    assert!(plan(&world, "iaca".parse().expect("valid"), &bad, 0, None).is_err());
}

#[test]
fn a_reachable_goal_runs_the_colony() {
    let world = Arc::new(World::new(&Scenario::paper()).expect("valid"));
    assert!(world.goal_reachable());
    let out = plan(
        &world,
        "iaca".parse().expect("valid"),
        &ColonyParams::paper_defaults(),
        1,
        None,
    )
    .expect("valid");
    assert!(!out.no_path_proved && out.found());
}

#[test]
fn sweeps_give_the_same_results_whatever_the_worlds_alive_at_once() {
    let mut exp = Experiment::new(
        Scenario::paper(),
        ["iaca", "iaca-plus", "optimal"]
            .iter()
            .map(|n| n.parse().expect("valid"))
            .collect(),
        3,
        11,
    );
    exp.vary = vec![
        Vary::parse("aircraft.max_turn_deg=45,90,135").expect("valid"),
        Vary::parse("colony.beta=1,2").expect("valid"),
    ];
    let stop = AtomicBool::new(false);
    let mut results = Vec::new();
    for worlds in [1, 2, 3, 100] {
        let mut p = exp.prepare().expect("valid");
        assert_eq!(p.world_count(), 3);
        p.set_worlds_at_once(worlds);
        let mut r = p.run(&|_| {}, &stop).expect("valid");
        // Wall times are not part of the result.
        for row in r.points.iter_mut().flat_map(|p| p.results.iter_mut()) {
            row.mean_ms = 0.0;
        }
        results.push(r);
    }
    for r in &results[1..] {
        assert_eq!(r, &results[0]);
    }
    // The estimate counts the batch: one world at a time shares less than all three.
    let mut p = exp.prepare().expect("valid");
    p.set_worlds_at_once(1);
    let one = p.memory_estimate();
    p.set_worlds_at_once(3);
    let three = p.memory_estimate();
    assert!(
        three.shared_bytes > 2 * one.shared_bytes,
        "{one:?} {three:?}"
    );
    assert_eq!(one.per_run_bytes, three.per_run_bytes);
}
