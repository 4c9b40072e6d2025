//! One tolerance at every limit: exactly at a limit (up to float rounding) is
//! feasible for the range, ceiling, climb, dive and turn limits and counts as
//! inside a wind-shear cylinder; just beyond it (2·10⁻⁹) is not. Every layer is
//! checked: the World's masks, `verify`, the exact optimum and a colony.

use std::sync::Arc;

use iaca::scenario::{Aircraft, Mission, Peak, Space, WindShear};
use iaca::{Algorithm, ColonyParams, Scenario, World, optimal, plan, verify};

const BEYOND: f64 = 2e-9;

/// A corridor of 31 × 2 nodes 0.1 km apart: the straight path to the goal at 3 km has
/// 30 legs of 0.1 km, which add up to 3.0000000000000013 km.
fn corridor(max_range_km: f64) -> Scenario {
    Scenario {
        name: "corridor".into(),
        space: Space {
            extent_km: [3.1, 0.2],
            ceiling_km: 4.0,
            grid: [31, 2],
            base_altitude_km: 0.0,
            terrain: None,
        },
        mission: Mission {
            start_km: [0.0, 0.0],
            goal_km: [3.0, 0.0],
        },
        aircraft: Aircraft {
            clearance_km: 0.1,
            max_turn_deg: 45.0,
            max_climb_deg: 15.0,
            max_dive_deg: 20.0,
            max_range_km,
            airspeed_m_s: 25.0,
            max_bank_deg: 30.0,
            plan_for_track: 0,
        },
        peaks: Vec::new(),
        wind_shears: Vec::new(),
        colony: ColonyParams::paper_defaults(),
        geo: None,
    }
}

#[test]
fn a_path_exactly_as_long_as_the_range_is_flown() {
    let legs: f64 = std::iter::repeat_n(0.1, 30).sum();
    assert!(legs > 3.0, "the float sum should exceed 3: {legs}");
    let w = Arc::new(corridor(3.0).world().expect("valid"));
    let opt = optimal::shortest_path(&w);
    let o = opt.path().expect("the straight path is within range");
    assert_eq!(o.nodes.len(), 31);
    assert_eq!(verify::check_path(&w, &o.nodes), Ok(()));
    for alg in ["iaca", "former-iaca", "aca"] {
        let alg: Algorithm = alg.parse().expect("name");
        let r = plan(&w, alg, &w.scenario().colony, 1, None).expect("plan");
        if r.found() {
            assert_eq!(verify::check_path(&w, &r.nodes), Ok(()), "{alg}");
        }
    }
    let r = plan(
        &w,
        "iaca".parse().expect("name"),
        &w.scenario().colony,
        1,
        None,
    )
    .expect("plan");
    assert!(r.found(), "the IACA finds the only path within range");

    let w = Arc::new(corridor(3.0 - BEYOND).world().expect("valid"));
    assert_eq!(optimal::shortest_path(&w), optimal::Answer::NoPath);
    for alg in Algorithm::ALL {
        let r = plan(&w, alg, &w.scenario().colony, 1, None).expect("plan");
        assert!(!r.found(), "{alg} flew beyond the range");
    }
}

/// Flat ground at 0.1 km with 0.2 km clearance: the flight altitude is
/// 0.1 + 0.2 = 0.30000000000000004 km.
fn low(ceiling_km: f64, shear_top_km: Option<f64>) -> Scenario {
    let mut s = corridor(100.0);
    s.space.extent_km = [2.0, 2.0];
    s.space.grid = [20, 20];
    s.mission.goal_km = [1.9, 1.9];
    s.space.base_altitude_km = 0.1;
    s.aircraft.clearance_km = 0.2;
    s.space.ceiling_km = ceiling_km;
    s.wind_shears = shear_top_km
        .map(|top| WindShear {
            center_km: [1.0, 1.0],
            radius_km: 0.3,
            height_km: top,
            velocity_km_h: [0.0, 0.0],
        })
        .into_iter()
        .collect();
    s
}

#[test]
fn flying_at_the_ceiling_is_allowed() {
    let w = low(0.3, None).world().expect("at the ceiling: valid");
    assert_eq!(w.blocked_count(), 0);
    let err = low(0.3 - BEYOND, None)
        .world()
        .expect_err("above the ceiling");
    assert!(err.to_string().contains("above the ceiling"), "{err}");
}

#[test]
fn the_top_and_the_rim_of_a_cylinder_are_inside() {
    let w = low(1.0, Some(0.3)).world().expect("valid");
    // Node (10, 10) is the axis; (13, 10) lies on the rim, 0.3 km away.
    let axis = w.node_at(10, 10).expect("node");
    let rim = w.node_at(13, 10).expect("node");
    let outside = w.node_at(14, 10).expect("node");
    assert!(
        w.is_blocked(axis),
        "top: 0.30000000000000004 km counts as at 0.3 km"
    );
    assert!(w.is_blocked(rim), "rim");
    assert!(!w.is_blocked(outside));
    let opt = optimal::shortest_path(&w);
    let o = opt.path().expect("a path around");
    assert!(!o.nodes.contains(&axis) && !o.nodes.contains(&rim));
    assert_eq!(verify::check_path(&w, &o.nodes), Ok(()));
    let through: Vec<[i64; 2]> = (9..=11).map(|i| [i, 10]).collect();
    assert!(
        verify::violations(&w, &through)
            .iter()
            .any(|v| matches!(v, verify::Violation::NodeBlocked { index: 1, .. }))
    );

    let w = low(1.0, Some(0.3 - BEYOND)).world().expect("valid");
    assert!(!w.is_blocked(axis), "below the flight altitude: not inside");
}

/// One peak whose flank gives the leg (4, 0) → (5, 0) a known climb angle.
fn slope(max_climb_deg: f64, max_dive_deg: f64) -> Scenario {
    let mut s = corridor(100.0);
    s.space.extent_km = [10.0, 2.0];
    s.space.grid = [10, 2];
    s.mission.goal_km = [9.0, 0.0];
    s.peaks = vec![Peak {
        center_km: [7.0, 0.0],
        height_km: 1.0,
        spread_km: [2.0, 2.0],
    }];
    s.aircraft.max_climb_deg = max_climb_deg;
    s.aircraft.max_dive_deg = max_dive_deg;
    s
}

fn angle_deg(w: &World, a: u32, b: u32) -> f64 {
    ((w.altitude_km(b) - w.altitude_km(a)) / 1.0)
        .atan()
        .to_degrees()
}

#[test]
fn climbing_and_diving_at_the_limit_are_allowed() {
    let w = slope(89.0, 89.0).world().expect("valid");
    let (a, b) = (w.node_at(4, 0).expect("n"), w.node_at(5, 0).expect("n"));
    let up = angle_deg(&w, a, b);
    assert!(up > 5.0, "{up}");
    // Climb a → b (east, direction 0); dive b → a (west, direction 4).
    for (limit, ok) in [(up, true), (up - BEYOND, false)] {
        let w = slope(limit, 89.0).world().expect("valid");
        assert_eq!(w.legal_mask(a) & 1 == 1, ok, "climb at limit {limit}");
        let path = [[4, 0], [5, 0]];
        let climb = verify::violations(&w, &path)
            .iter()
            .any(|v| matches!(v, verify::Violation::Climb { .. }));
        assert_eq!(climb, !ok);
        let w = slope(89.0, limit).world().expect("valid");
        assert_eq!(w.legal_mask(b) >> 4 & 1 == 1, ok, "dive at limit {limit}");
        let dive = verify::violations(&w, &[[5, 0], [4, 0]])
            .iter()
            .any(|v| matches!(v, verify::Violation::Dive { .. }));
        assert_eq!(dive, !ok);
    }
}

#[test]
fn turning_at_the_limit_is_allowed() {
    // On a square grid a diagonal after an east leg turns by 45° (acos rounds it to
    // 45.00000000000001°).
    let path = [[0, 0], [1, 0], [2, 1]];
    for (limit, ok) in [(45.0, true), (45.0 - BEYOND, false)] {
        let mut s = corridor(100.0);
        s.aircraft.max_turn_deg = limit;
        let w = s.world().expect("valid");
        assert_eq!(w.turn_mask(0) >> 1 & 1 == 1, ok, "mask at {limit}");
        let turn = verify::violations(&w, &path)
            .iter()
            .any(|v| matches!(v, verify::Violation::Turn { .. }));
        assert_eq!(turn, !ok, "verify at {limit}");
    }
}

#[test]
fn positions_at_a_half_snap_away_from_zero() {
    // 0.15 / 0.1 = 1.4999999999999998: a half within the tolerance, so node 2.
    let mut s = corridor(100.0);
    s.mission.start_km = [0.15, 0.0];
    let w = s.world().expect("valid");
    assert_eq!(w.node_ij(w.start()), (2, 0));
    s.mission.start_km = [0.15 - BEYOND, 0.0];
    let w = s.world().expect("valid");
    assert_eq!(w.node_ij(w.start()), (1, 0));
}
