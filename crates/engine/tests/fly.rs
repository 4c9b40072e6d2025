//! Flying while the wind-shear cells drift: intrusions found at the cells' positions at
//! each time, the prediction covering a cell's sweep, replanning that avoids a crossing
//! cell, a stationary scenario flown exactly as planned, determinism, and a log that
//! is continuous at the airspeed.

use iaca::fly::{self, FlyOptions};
use iaca::scenario::{MAX_DRIFT_KM_H, WindShear};
use iaca::{Algorithm, Scenario};

/// A flat 100 × 100 km map with no threat but one cell, 5 km in radius, that drifts
/// across the straight route from (0, 50) to (100, 50): at `speed_km_h` north from
/// (50, 50 − `offset_km`).
fn crossing(speed_km_h: f64, offset_km: f64) -> Scenario {
    let mut s = Scenario::paper();
    s.peaks.clear();
    s.mission.start_km = [0.0, 50.0];
    s.mission.goal_km = [100.0, 50.0];
    s.wind_shears = vec![WindShear {
        center_km: [50.0, 50.0 - offset_km],
        radius_km: 5.0,
        height_km: 4.0,
        velocity_km_h: [0.0, speed_km_h],
    }];
    s
}

fn opts(s: &Scenario, algorithm: &str, replan: bool) -> FlyOptions {
    let mut o = FlyOptions::new(s, algorithm.parse::<Algorithm>().expect("algorithm"), 1);
    if !replan {
        o.replan_every_s = None;
    }
    o
}

/// A hand-built case: the cell reaches the straight route as the aircraft gets there.
/// At 25 m/s the aircraft is at x = 50 km after 2000 s; the cell, 10 km south at
/// 18 km/h, is centred on the route at 2000 s. Flown as planned, the aircraft is inside
/// it around 2000 s, and the intrusion says so; replanning, it is not.
#[test]
fn a_cell_that_drifts_onto_the_route_is_an_intrusion_unless_the_aircraft_replans() {
    let s = crossing(18.0, 10.0);
    let straight = fly::fly(&s, &opts(&s, "optimal", false)).expect("flies");
    assert!(straight.reached_goal);
    assert_eq!(straight.replans.len(), 1, "only the take-off's plan");
    let i = straight.intrusions.first().expect("an intrusion");
    assert_eq!(i.threat, 0);
    assert!(i.from_s < 2000.0 && 2000.0 < i.to_s, "{i:?}");
    // The deepest point: the axis itself (the cell is centred on the route at 2000 s).
    assert!(i.depth_km > 4.5, "{i:?}");
    // The interval, from the geometry: the aircraft and the cell close at
    // √(90² + 18²) km/h, so it is inside for about 2·5 km over that speed.
    let closing_km_s = (90.0f64.hypot(18.0)) / 3600.0;
    let expected_s = 2.0 * 5.0 / closing_km_s;
    assert!(
        ((i.to_s - i.from_s) - expected_s).abs() < 40.0,
        "inside for {} s, expected about {expected_s:.0} s",
        i.to_s - i.from_s
    );

    let replanned = fly::fly(&s, &opts(&s, "optimal", true)).expect("flies");
    assert!(replanned.reached_goal, "{:?}", replanned.reason);
    assert!(
        replanned.intrusions.is_empty(),
        "{:?}",
        replanned.intrusions
    );
    assert!(replanned.replans.len() > 1);
    assert!(
        replanned.length_km > straight.length_km,
        "it went round the cell"
    );
}

/// The intrusion check follows the cell: a still cell beside the route is never
/// entered, and the same cell drifting across it is.
#[test]
fn intrusions_are_checked_where_each_cell_is_at_each_time() {
    let mut still = crossing(0.0, 10.0);
    still.wind_shears[0].velocity_km_h = [0.0, 0.0];
    let f = fly::fly(&still, &opts(&still, "optimal", false)).expect("flies");
    assert!(f.intrusions.is_empty());
    let moving = crossing(18.0, 10.0);
    let g = fly::fly(&moving, &opts(&moving, "optimal", false)).expect("flies");
    assert_eq!(f.nodes, g.nodes, "the same plan at take-off");
    assert!(!g.intrusions.is_empty());
}

/// The prediction covers a drifting cell's whole sweep over the horizon: every point of
/// the cell at every time in it lies in one of the copies.
#[test]
fn the_prediction_covers_the_cells_sweep() {
    let s = crossing(40.0, 20.0);
    let p = fly::predicted(&s, 100.0, 900.0, 60.0);
    assert!(p.wind_shears.len() > 10);
    let w = &s.wind_shears[0];
    for k in 0..=900 {
        let t = 100.0 + f64::from(k);
        let c = w.center_at_km(t);
        for edge in [[w.radius_km, 0.0], [0.0, w.radius_km], [0.0, -w.radius_km]] {
            let q = [c[0] + 0.999 * edge[0], c[1] + 0.999 * edge[1]];
            assert!(
                p.wind_shears
                    .iter()
                    .any(|v| (q[0] - v.center_km[0]).hypot(q[1] - v.center_km[1]) <= v.radius_km),
                "at {t} s, {q:?} is outside every copy"
            );
        }
    }
    // A still cell is one copy, unchanged.
    let paper = Scenario::paper();
    assert_eq!(
        fly::predicted(&paper, 0.0, 600.0, 60.0).wind_shears,
        paper.wind_shears
    );
}

/// Without drifting cells, replanning changes nothing: the exact search's flight is as
/// long as its take-off plan and enters no cell, and the flight without replanning
/// flies the take-off plan node for node.
#[test]
fn a_stationary_scenario_is_flown_as_planned() {
    let s = Scenario::paper();
    let planned = fly::fly(&s, &opts(&s, "optimal", false)).expect("flies");
    let w = iaca::World::new(&s).expect("world");
    let best = iaca::optimal::shortest_path(&w);
    assert_eq!(planned.nodes, best.path().expect("a path").nodes);
    assert!(planned.reached_goal && planned.intrusions.is_empty());
    let replanned = fly::fly(&s, &opts(&s, "optimal", true)).expect("flies");
    assert!(replanned.reached_goal && replanned.intrusions.is_empty());
    assert!((w.path_length_km(&replanned.nodes) - w.path_length_km(&planned.nodes)).abs() < 1e-9);
}

/// The same scenario, planner and seed fly the same flight.
#[test]
fn a_flight_is_deterministic_for_a_seed() {
    let s = crossing(18.0, 10.0);
    let strip = |f: &fly::Flight| {
        (
            f.nodes.clone(),
            f.replans
                .iter()
                .map(|r| (r.t_s, r.remaining_km, r.reason.clone()))
                .collect::<Vec<_>>(),
        )
    };
    let o = opts(&s, "iaca-plus", true);
    let a = fly::fly(&s, &o).expect("flies");
    let b = fly::fly(&s, &o).expect("flies");
    assert_eq!(strip(&a), strip(&b));
}

/// The log has a row every second of flight, from the start to the goal, and
/// the aircraft never moves faster than its airspeed between rows.
#[test]
fn the_log_is_continuous_at_the_airspeed() {
    let s = crossing(18.0, 10.0);
    let f = fly::fly(&s, &opts(&s, "optimal", true)).expect("flies");
    let log = f.log(1.0);
    assert!(log.len() > 3000, "{} rows", log.len());
    let w = iaca::World::new(&s).expect("world");
    let [sx, sy] = w.node_pos_km(w.start());
    let [gx, gy] = w.node_pos_km(w.goal());
    assert!((log[0].x_km - sx).abs() < 1e-9 && (log[0].y_km - sy).abs() < 1e-9);
    let last = log.last().expect("rows");
    assert!((last.x_km - gx).abs() < 1e-9 && (last.y_km - gy).abs() < 1e-9);
    assert!((last.t_s - f.duration_s).abs() < 1e-9);
    let v_km_s = s.aircraft.airspeed_m_s / 1000.0;
    for w in log.windows(2) {
        let dt = w[1].t_s - w[0].t_s;
        assert!(dt > 0.0 && dt <= 1.0 + 1e-9, "{dt}");
        let d = (w[1].x_km - w[0].x_km)
            .hypot(w[1].y_km - w[0].y_km)
            .hypot(w[1].z_km - w[0].z_km);
        assert!(d <= v_km_s * dt + 1e-9, "{d} km in {dt} s");
    }
}

/// `velocity_km_h` is validated (finite, at most the allowed speed) and saved.
#[test]
fn a_cells_velocity_is_validated_and_saved() {
    let mut s = crossing(18.0, 10.0);
    let text = s.to_toml_string();
    assert!(text.contains("velocity_km_h"), "{text}");
    let back = Scenario::from_toml_str(&text, "moving.toml").expect("reads back");
    assert_eq!(back.wind_shears[0].velocity_km_h, [0.0, 18.0]);
    assert!(
        !Scenario::paper().to_toml_string().contains("velocity_km_h"),
        "still cells write no velocity"
    );
    s.wind_shears[0].velocity_km_h = [MAX_DRIFT_KM_H, 1.0];
    let e = s.validate().expect_err("too fast");
    let msg = e.to_string();
    assert!(
        msg.contains("wind_shear") && msg.contains("velocity_km_h") && msg.contains("1000"),
        "{msg}"
    );
    s.wind_shears[0].velocity_km_h = [f64::NAN, 0.0];
    assert!(s.validate().is_err());
}

/// A colony replanning with few iterations, from the pheromone of its previous
/// planning, still flies clear of the crossing cell; the same seed, the same flight.
#[test]
fn a_colony_replans_from_its_pheromone_with_few_iterations() {
    let s = crossing(18.0, 10.0);
    let mut o = opts(&s, "iaca-plus", true);
    o.replan_iterations = Some(5);
    let f = fly::fly(&s, &o).expect("flies");
    assert!(
        f.reached_goal && f.intrusions.is_empty(),
        "{:?}",
        f.intrusions
    );
    let g = fly::fly(&s, &o).expect("flies");
    assert_eq!(f.nodes, g.nodes);
    assert!(f.replans.len() > 1, "it replanned");
}

/// Guards the replans' record, which the app draws: each replan's plan starts at the
/// node it was made at and ends at the goal; the flight follows it until the next
/// replan; a replan that changed the route keeps the rest of the plan it gave up, from
/// the same node; the take-off's planning gave up nothing.
#[test]
fn each_replan_records_its_plan_and_the_plan_it_gave_up() {
    let s = crossing(18.0, 10.0);
    let flight = fly::fly(&s, &opts(&s, "iaca-plus", true)).expect("a flight");
    assert!(flight.reached_goal);
    let goal = *flight.nodes.last().expect("nodes");
    assert!(flight.replans[0].abandoned.is_empty());
    assert!(!flight.replans[0].changed_route());
    let mut changed = 0;
    for (k, r) in flight.replans.iter().enumerate() {
        assert_eq!(r.plan.last(), Some(&goal), "replan {k} plans to the goal");
        let at = flight
            .nodes
            .iter()
            .position(|n| *n == r.plan[0])
            .expect("the plan starts on the flown route");
        // Until the next replan's node, the flight follows this plan.
        let next_start = flight.replans.get(k + 1).map(|n| n.plan[0]);
        for (flown, planned) in flight.nodes[at..].iter().zip(&r.plan) {
            assert_eq!(flown, planned, "replan {k} is flown as planned");
            if Some(*flown) == next_start {
                break;
            }
        }
        if r.changed_route() {
            changed += 1;
            assert_eq!(r.abandoned[0], r.plan[0], "given up from the same node");
            assert_eq!(r.abandoned.last(), Some(&goal));
            assert_ne!(r.abandoned, r.plan);
        }
    }
    assert!(changed >= 1, "the crossing cell changes the route");
}
