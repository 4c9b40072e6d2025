//! Properties of every planner on random scenarios (proptest): every returned
//! path passes `verify`, no colony is shorter than the exact optimum, no colony
//! finds a path where the optimum proves there is none, and the optimum's length
//! is what `World::path_length_km` says of its nodes.

use std::sync::Arc;

use iaca::scenario::{Aircraft, Mission, Peak, Space, WindShear};
use iaca::{Algorithm, ColonyParams, Scenario, optimal, plan, verify};
use proptest::prelude::*;

fn point(ex: f64, ey: f64) -> impl Strategy<Value = [f64; 2]> {
    (0.0..=ex, 0.0..=ey).prop_map(|(x, y)| [x, y])
}

prop_compose! {
    /// A small random scenario: peaks that make climbs and ceilings bind, cylinders
    /// that block, any turn limit and sometimes a tight range.
    fn scenario()(
        nx in 6u32..=16, ny in 6u32..=16,
        ex in 5.0f64..40.0, ey in 5.0f64..40.0,
    )(
        start in point(ex, ey), goal in point(ex, ey),
        peaks in prop::collection::vec((point(ex, ey), 0.0f64..3.0, 1.0f64..8.0, 1.0f64..8.0), 0..5),
        shears in prop::collection::vec((point(ex, ey), 0.3f64..4.0, 0.5f64..4.0), 0..6),
        turn in 30.0f64..=180.0, climb in 5.0f64..60.0, dive in 5.0f64..60.0,
        range_factor in 1.0f64..3.0,
        ceiling in 1.5f64..4.0,
        nx in Just(nx), ny in Just(ny), ex in Just(ex), ey in Just(ey),
    ) -> Scenario {
        let d = (goal[0] - start[0]).hypot(goal[1] - start[1]);
        Scenario {
            name: "random".into(),
            space: Space { extent_km: [ex, ey], ceiling_km: ceiling, grid: [nx, ny], base_altitude_km: 0.0 },
            mission: Mission { start_km: start, goal_km: goal },
            aircraft: Aircraft {
                clearance_km: 0.2,
                max_turn_deg: turn,
                max_climb_deg: climb,
                max_dive_deg: dive,
                max_range_km: d * range_factor + 1.0,
            },
            peaks: peaks.into_iter().map(|(c, h, sx, sy)| Peak { center_km: c, height_km: h, spread_km: [sx, sy] }).collect(),
            wind_shears: shears.into_iter().map(|(c, r, h)| WindShear { center_km: c, radius_km: r, height_km: h }).collect(),
            colony: ColonyParams { iterations: 12, ants: 10, ..ColonyParams::paper_defaults() },
            geo: None,
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, max_global_rejects: 100_000, ..ProptestConfig::default() })]

    #[test]
    fn planners_agree_with_the_rules_and_the_optimum(s in scenario(), seed in 0u64..1000) {
        // Start or goal blocked, or both on one node: not a planning problem, so
        // rejected (proptest draws another; 300 valid cases run).
        let w = s.world();
        prop_assume!(w.is_ok());
        let w = Arc::new(w.expect("checked"));
        let answer = optimal::shortest_path(&w);
        prop_assert!(answer.found().is_some(), "optimum unknown on a {}-node grid", w.node_count());
        if let Some(o) = answer.path() {
            prop_assert_eq!(verify::check_path(&w, &o.nodes), Ok(()));
            prop_assert_eq!(o.length_km, w.path_length_km(&o.nodes));
        }
        for alg in ["iaca", "former-iaca", "aca"] {
            let alg: Algorithm = alg.parse().expect("name");
            let r = plan(&w, alg, &w.scenario().colony, seed, None).expect("plan");
            if !r.found() {
                continue;
            }
            prop_assert_eq!(verify::check_path(&w, &r.nodes), Ok(()), "{}", alg);
            let Some(o) = answer.path() else {
                return Err(TestCaseError::fail(format!("{alg} found a path where the optimum proves none")));
            };
            let l = r.length_km.expect("length");
            prop_assert!(l >= o.length_km - 1e-9, "{} {} shorter than the optimum {}", alg, l, o.length_km);
        }
    }
}
