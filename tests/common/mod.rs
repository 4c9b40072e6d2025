//! Helpers shared by the integration tests (each test crate uses a part of them).
#![allow(dead_code, reason = "each test crate uses only some of these helpers")]

use assert_cmd::Command;
use iaca::Scenario;

/// The `iaca` binary built for this test run.
pub fn iaca() -> Command {
    Command::cargo_bin("iaca").expect("binary")
}

/// The path of a shipped scenario, `scenarios/NAME.toml`.
pub fn scenario(name: &str) -> String {
    format!("{}/scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"))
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
    }];
    s
}
