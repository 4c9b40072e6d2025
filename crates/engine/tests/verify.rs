//! The oracle of every planner test, `verify`, held to each of its rules: a
//! feasible path passes, and a path that breaks one rule is reported with that
//! rule, the leg or node, the numbers and the limit.

use iaca::plan::PlanRecord;
use iaca::scenario::{Aircraft, Mission, Peak, Space, WindShear};
use iaca::verify::{self, Block, Violation};
use iaca::{ColonyParams, Scenario, World};

/// 10 × 10 nodes, 1 km apart, flat but for one tall peak around (5, 8) whose top is
/// above the 2 km ceiling and whose slope is steep; a cylinder on node (2, 5) and a
/// thin one on the cell centre (7.5, 4.5) that no node touches.
fn scenario() -> Scenario {
    Scenario {
        name: "verify".into(),
        space: Space {
            extent_km: [10.0, 10.0],
            ceiling_km: 2.0,
            grid: [10, 10],
            base_altitude_km: 0.0,
            terrain: None,
        },
        mission: Mission {
            start_km: [0.0, 0.0],
            goal_km: [9.0, 0.0],
        },
        aircraft: Aircraft {
            clearance_km: 0.1,
            max_turn_deg: 45.0,
            max_climb_deg: 15.0,
            max_dive_deg: 20.0,
            max_range_km: 12.0,
            airspeed_m_s: 25.0,
            max_bank_deg: 30.0,
            plan_for_track: 0,
        },
        peaks: vec![Peak {
            center_km: [5.0, 8.0],
            height_km: 3.0,
            spread_km: [0.8, 0.8],
        }],
        wind_shears: vec![
            WindShear {
                center_km: [2.0, 5.0],
                radius_km: 0.6,
                height_km: 5.0,
                velocity_km_h: [0.0, 0.0],
            },
            WindShear {
                center_km: [7.5, 4.5],
                radius_km: 0.3,
                height_km: 5.0,
                velocity_km_h: [0.0, 0.0],
            },
        ],
        colony: ColonyParams::paper_defaults(),
        geo: None,
    }
}

fn world() -> World {
    scenario().world().expect("valid scenario")
}

fn straight() -> Vec<[i64; 2]> {
    (0..10).map(|i| [i, 0]).collect()
}

#[track_caller]
fn reports(path: &[[i64; 2]], wanted: impl Fn(&Violation) -> bool) -> Vec<Violation> {
    let v = verify::violations(&world(), path);
    assert!(v.iter().any(&wanted), "not reported in {v:#?}");
    v
}

#[test]
fn a_feasible_path_has_no_violation() {
    assert_eq!(verify::violations(&world(), &straight()), vec![]);
}

#[test]
fn empty_path() {
    assert_eq!(verify::violations(&world(), &[]), vec![Violation::Empty]);
}

#[test]
fn wrong_start_and_wrong_goal() {
    let v = reports(&straight()[1..], |v| {
        *v == Violation::WrongStart {
            node: [1, 0],
            expected: [0, 0],
        }
    });
    assert_eq!(v.len(), 1, "{v:?}");
    let v = reports(&straight()[..9], |v| {
        *v == Violation::WrongGoal {
            node: [8, 0],
            expected: [9, 0],
        }
    });
    assert_eq!(v.len(), 1, "{v:?}");
}

#[test]
fn a_node_outside_the_grid() {
    let mut p = straight();
    p[4] = [4, -1];
    reports(&p, |v| {
        *v == Violation::OutsideGrid {
            index: 4,
            node: [4, -1],
            grid: [10, 10],
        }
    });
}

#[test]
fn a_leg_between_nodes_that_are_not_neighbours() {
    let mut p = straight();
    p.remove(3);
    let v = reports(&p, |v| {
        *v == Violation::NotNeighbour {
            leg: 3,
            from: [2, 0],
            to: [4, 0],
        }
    });
    assert_eq!(v.len(), 1, "{v:?}");
}

#[test]
fn a_revisited_node() {
    // East, back west, east again: the 180° turns are reported as well.
    let p = [[0, 0], [1, 0], [2, 0], [1, 0], [2, 0], [3, 0]];
    reports(&p, |v| {
        *v == Violation::Revisit {
            index: 3,
            node: [1, 0],
            first: 1,
        }
    });
    reports(
        &p,
        |v| matches!(v, Violation::Turn { index: 2, angle_deg, .. } if (angle_deg - 180.0).abs() < 1e-9),
    );
}

#[test]
fn a_node_above_the_ceiling() {
    let p = [[4, 8], [5, 8], [6, 8]];
    reports(&p, |v| {
        matches!(v, Violation::NodeBlocked { index: 1, node: [5, 8], block: Block::AboveCeiling { altitude_km, ceiling_km } }
            if *altitude_km > 3.0 && *ceiling_km == 2.0)
    });
}

#[test]
fn a_node_inside_a_wind_shear_cylinder() {
    let p = [[1, 5], [2, 5], [3, 5]];
    let v = reports(&p, |v| {
        matches!(v, Violation::NodeBlocked { index: 1, node: [2, 5], block: Block::WindShear { index: 0, distance_km, radius_km, .. } }
            if *distance_km == 0.0 && *radius_km == 0.6)
    });
    assert!(
        v.to_vec()
            .iter()
            .any(|v| v.to_string().contains("wind_shear[0]"))
    );
}

#[test]
fn a_diagonal_through_a_blocked_cell_centre() {
    // Neither (7, 4) nor (8, 5) is inside the thin cylinder; the leg's midpoint is.
    let p = [[7, 4], [8, 5]];
    reports(&p, |v| {
        matches!(v, Violation::DiagonalBlocked { leg: 1, midpoint_km, block: Block::WindShear { index: 1, .. } }
            if *midpoint_km == [7.5, 4.5])
    });
    assert!(
        !verify::violations(&world(), &p)
            .iter()
            .any(|v| matches!(v, Violation::NodeBlocked { .. }))
    );
}

#[test]
fn too_steep_a_climb_and_too_steep_a_dive() {
    // (5, 6) → (5, 7) climbs the peak's flank at about 32°.
    let w = world();
    let expected = ((w.altitude_km(7 * 10 + 5) - w.altitude_km(6 * 10 + 5)) / 1.0)
        .atan()
        .to_degrees();
    assert!(expected > 20.0, "{expected}");
    reports(&[[5, 6], [5, 7]], |v| {
        matches!(v, Violation::Climb { leg: 1, angle_deg, limit_deg }
            if (angle_deg - expected).abs() < 1e-12 && *limit_deg == 15.0)
    });
    reports(&[[5, 7], [5, 6]], |v| {
        matches!(v, Violation::Dive { leg: 1, angle_deg, limit_deg }
            if (angle_deg - expected).abs() < 1e-12 && *limit_deg == 20.0)
    });
}

#[test]
fn too_sharp_a_turn() {
    let p = [[0, 0], [1, 0], [1, 1]];
    let v = reports(&p, |v| {
        matches!(v, Violation::Turn { index: 1, node: [1, 0], angle_deg, limit_deg: 45.0 }
            if (angle_deg - 90.0).abs() < 1e-9)
    });
    assert!(v[v.len() - 1].to_string().contains("max_turn_deg = 45°"));
    // 45° itself is allowed.
    assert!(
        !verify::violations(&world(), &[[0, 0], [1, 0], [2, 1]])
            .iter()
            .any(|v| matches!(v, Violation::Turn { .. }))
    );
}

#[test]
fn beyond_the_range() {
    let mut s = scenario();
    s.aircraft.max_range_km = 8.5;
    let w = s.world().expect("valid");
    let v = verify::violations(&w, &straight());
    assert_eq!(
        v,
        vec![Violation::Range {
            leg: 9,
            length_km: 9.0,
            limit_km: 8.5
        }]
    );
}

fn record(w: &World, path: &[[i64; 2]]) -> PlanRecord {
    let nodes: Vec<iaca::NodeId> = path
        .iter()
        .map(|p| w.node_at(p[0] as u32, p[1] as u32).expect("inside"))
        .collect();
    PlanRecord {
        scenario: "verify".into(),
        algorithm: "test".into(),
        seed: 0,
        found: Some(true),
        optimum_status: None,
        length_km: Some(w.path_length_km(&nodes)),
        length_3d_km: Some(w.path_length_3d_km(&nodes)),
        nodes: path.to_vec(),
        waypoints_km: w.waypoints_km(&nodes),
        best_length_per_iteration_km: Vec::new(),
        elapsed_ms: 0.0,
        track: None,
    }
}

#[test]
fn a_plan_with_true_statements_passes() {
    let w = world();
    assert_eq!(verify::check_plan(&w, &record(&w, &straight())), vec![]);
}

#[test]
fn a_plan_that_misstates_its_length() {
    let w = world();
    let mut r = record(&w, &straight());
    r.length_km = Some(8.0);
    assert_eq!(
        verify::check_plan(&w, &r),
        vec![Violation::StatedLength {
            key: "length_km",
            stated_km: 8.0,
            actual_km: 9.0
        }]
    );
    let mut r = record(&w, &straight());
    r.length_3d_km = Some(9.5);
    assert!(matches!(
        verify::check_plan(&w, &r)[..],
        [Violation::StatedLength {
            key: "length_3d_km",
            ..
        }]
    ));
}

#[test]
fn a_plan_with_a_moved_waypoint_or_a_wrong_altitude() {
    let w = world();
    let mut r = record(&w, &straight());
    r.waypoints_km[3][1] += 0.5;
    assert_eq!(
        verify::check_plan(&w, &r),
        vec![Violation::MovedWaypoint {
            index: 3,
            node: [3, 0],
            stated_km: [3.0, 0.5],
            actual_km: [3.0, 0.0]
        }]
    );
    let mut r = record(&w, &straight());
    r.waypoints_km[4][2] = 1.0;
    assert!(matches!(
        verify::check_plan(&w, &r)[..],
        [Violation::WrongAltitude {
            index: 4,
            stated_km: 1.0,
            ..
        }]
    ));
    let mut r = record(&w, &straight());
    r.waypoints_km.pop();
    assert_eq!(
        verify::check_plan(&w, &r),
        vec![Violation::WaypointCount {
            waypoints: 9,
            nodes: 10
        }]
    );
}

#[test]
fn a_plan_whose_found_flag_contradicts_its_nodes() {
    let w = world();
    let mut r = record(&w, &straight());
    r.found = Some(false);
    assert!(matches!(
        verify::check_plan(&w, &r)[..],
        [Violation::Found { .. }]
    ));
    let mut r = record(&w, &[]);
    r.nodes.clear();
    r.found = Some(true);
    assert!(matches!(
        verify::check_plan(&w, &r)[..],
        [Violation::Found { .. }]
    ));
}
