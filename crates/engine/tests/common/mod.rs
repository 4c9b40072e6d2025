//! Helpers shared by the engine's integration tests (each test crate uses a part of them).
#![allow(dead_code, reason = "each test crate uses only some of these helpers")]

use iaca::scenario::{Aircraft, Mission, Peak, Space, WindShear};
use iaca::{ColonyParams, Scenario};
use proptest::prelude::*;

/// The path of a shipped scenario, `scenarios/NAME.toml`.
pub fn scenario(name: &str) -> String {
    format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// A 5 × 5 grid over 10 km (2 km pitch) with one peak and one wind-shear area.
pub fn tiny() -> Scenario {
    let mut s = Scenario::paper();
    s.name = "tiny".into();
    s.space.extent_km = [10.0, 10.0];
    s.space.grid = [5, 5];
    s.mission.start_km = [0.0, 0.0];
    s.mission.goal_km = [8.0, 8.0];
    s.peaks = vec![iaca::scenario::Peak {
        center_km: [6.0, 2.0],
        height_km: 0.5,
        spread_km: [3.0, 3.0],
    }];
    s.wind_shears = vec![iaca::scenario::WindShear {
        center_km: [2.0, 8.0],
        radius_km: 1.0,
        height_km: 1.0,
        velocity_km_h: [0.0, 0.0],
    }];
    s
}

/// A point of the `ex` × `ey` km area.
fn point(ex: f64, ey: f64) -> impl Strategy<Value = [f64; 2]> {
    (0.0..=ex, 0.0..=ey).prop_map(|(x, y)| [x, y])
}

prop_compose! {
    /// A small random scenario: peaks that make climbs and ceilings bind, cylinders
    /// that block, any turn limit and sometimes a tight range (12 iterations of 10 ants).
    pub fn random_scenario()(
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
            space: Space { extent_km: [ex, ey], ceiling_km: ceiling, grid: [nx, ny], base_altitude_km: 0.0, terrain: None },
            mission: Mission { start_km: start, goal_km: goal },
            aircraft: Aircraft {
                clearance_km: 0.2,
                max_turn_deg: turn,
                max_climb_deg: climb,
                max_dive_deg: dive,
                max_range_km: d * range_factor + 1.0,
                airspeed_m_s: 25.0,
                max_bank_deg: 30.0,
                plan_for_track: 0,
            },
            peaks: peaks.into_iter().map(|(c, h, sx, sy)| Peak { center_km: c, height_km: h, spread_km: [sx, sy] }).collect(),
            wind_shears: shears.into_iter().map(|(c, r, h)| WindShear { center_km: c, radius_km: r, height_km: h, velocity_km_h: [0.0, 0.0] }).collect(),
            colony: ColonyParams { iterations: 12, ants: 10, ..ColonyParams::paper_defaults() },
            geo: None,
        }
    }
}
