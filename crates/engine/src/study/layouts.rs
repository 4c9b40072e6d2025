//! Seeded random threat layouts on the paper's set-up: the same space, mission,
//! aircraft and colony as a base scenario, with [`PEAKS`] peaks and [`CYLINDERS`]
//! wind-shear cylinders drawn uniformly over the area.
//!
//! A draw is kept only if it passes every check a scenario file gets
//! ([`Scenario::validate_all`]), the start, the goal and all their grid neighbours
//! are free, and a feasible path exists at [`CHECK_TURN_DEG`]; otherwise the next
//! draw of the same generator is taken, so a seed always gives the same layout.
//! Nothing about the colonies' results enters the choice.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

use crate::optimal;
use crate::scenario::{Peak, Scenario, WindShear};
use crate::world::World;

/// Peaks per layout (the paper's Section 4: 8).
pub const PEAKS: usize = 8;
/// Wind-shear cylinders per layout (the paper's Section 4: 8).
pub const CYLINDERS: usize = 8;
/// The turn limit at which a feasible path must exist (the smallest the study uses).
pub const CHECK_TURN_DEG: f64 = 45.0;
/// Peak height h_m, km (the shipped paper layout: 2.1 to 5.4).
pub const PEAK_HEIGHT_KM: [f64; 2] = [2.0, 5.5];
/// Peak spread x_sm and y_sm, each drawn alone, km (shipped: 6.0 to 8.8).
pub const PEAK_SPREAD_KM: [f64; 2] = [6.0, 9.0];
/// Cylinder radius, km (shipped: 3.1 to 6.7).
pub const CYLINDER_RADIUS_KM: [f64; 2] = [3.0, 7.0];
/// Cylinder top, km (shipped: 3.0 to 3.9).
pub const CYLINDER_HEIGHT_KM: [f64; 2] = [3.0, 4.0];
/// Draws tried before giving up.
pub const MAX_DRAWS: u32 = 1000;

/// A random layout on `base` from `seed`, named `random-<seed>`, and the number of
/// draws it took (1 when the first draw passed). `None` if [`MAX_DRAWS`] draws fail.
///
/// ```
/// let base = iaca::Scenario::paper();
/// let (a, _) = iaca::study::layouts::random_layout(&base, 3).unwrap();
/// let (b, _) = iaca::study::layouts::random_layout(&base, 3).unwrap();
/// assert_eq!(a, b);
/// assert_eq!((a.peaks.len(), a.wind_shears.len()), (8, 8));
/// assert_eq!(a.mission, base.mission);
/// ```
pub fn random_layout(base: &Scenario, seed: u64) -> Option<(Scenario, u32)> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let [x_max, y_max] = base.space.extent_km;
    let mut uniform = |r: [f64; 2]| r[0] + (r[1] - r[0]) * rng.random::<f64>();
    for draw in 1..=MAX_DRAWS {
        let mut s = base.clone();
        s.name = format!("random-{seed}");
        s.peaks = (0..PEAKS)
            .map(|_| Peak {
                center_km: [round(uniform([0.0, x_max])), round(uniform([0.0, y_max]))],
                height_km: round(uniform(PEAK_HEIGHT_KM)),
                spread_km: [
                    round(uniform(PEAK_SPREAD_KM)),
                    round(uniform(PEAK_SPREAD_KM)),
                ],
            })
            .collect();
        s.wind_shears = (0..CYLINDERS)
            .map(|_| WindShear {
                center_km: [round(uniform([0.0, x_max])), round(uniform([0.0, y_max]))],
                radius_km: round(uniform(CYLINDER_RADIUS_KM)),
                height_km: round(uniform(CYLINDER_HEIGHT_KM)),
                velocity_km_h: [0.0, 0.0],
            })
            .collect();
        if accepts(&s) {
            return Some((s, draw));
        }
    }
    None
}

/// Values to 0.1 km, as a hand-written file would give them.
fn round(v: f64) -> f64 {
    (v * 10.0).round() / 10.0
}

/// The acceptance rule of the module docs.
pub fn accepts(s: &Scenario) -> bool {
    if s.validate_all().is_err() {
        return false;
    }
    let Ok(world) = World::new(s) else {
        return false;
    };
    let clear = |node| {
        !world.is_blocked(node)
            && (0..8u8)
                .filter_map(|d| world.neighbor(node, d))
                .all(|n| !world.is_blocked(n))
    };
    if !(clear(world.start()) && clear(world.goal())) {
        return false;
    }
    let mut at_check = s.clone();
    at_check.aircraft.max_turn_deg = CHECK_TURN_DEG;
    World::new(&at_check)
        .is_ok_and(|w| matches!(optimal::shortest_path(&w), optimal::Answer::Found(_)))
}

/// The file text of a layout: a header saying how it was made, then the scenario.
pub fn to_file_text(s: &Scenario, seed: u64, draws: u32) -> String {
    format!(
        "# A random layout of the reproduction study (docs/reproduction.md), written by\n\
         # `iaca study layouts`: seed {seed}, accepted at draw {draws}. {PEAKS} peaks and\n\
         # {CYLINDERS} wind-shear cylinders drawn uniformly over the area on the paper's\n\
         # set-up; see src/study/layouts.rs for the ranges and the acceptance rule.\n{}",
        // Compact (arrays on one line); reads back to the same scenario (tested).
        toml::to_string(s).unwrap_or_else(|_| s.to_toml_string())
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_are_valid_deterministic_and_differ_by_seed() {
        let base = Scenario::paper();
        let mut seen = Vec::new();
        for seed in 1..=4 {
            let (s, draws) = random_layout(&base, seed).expect("a layout");
            assert!(draws >= 1);
            assert_eq!((s.peaks.len(), s.wind_shears.len()), (PEAKS, CYLINDERS));
            assert_eq!(s.space, base.space);
            assert_eq!(s.mission, base.mission);
            assert_eq!(s.aircraft, base.aircraft);
            assert_eq!(s.colony, base.colony);
            assert!(accepts(&s));
            for p in &s.peaks {
                assert!((PEAK_HEIGHT_KM[0]..=PEAK_HEIGHT_KM[1]).contains(&p.height_km));
            }
            for w in &s.wind_shears {
                assert!((CYLINDER_RADIUS_KM[0]..=CYLINDER_RADIUS_KM[1]).contains(&w.radius_km));
            }
            assert_eq!(random_layout(&base, seed), Some((s.clone(), draws)));
            // Read back from its file text like any scenario file.
            let text = to_file_text(&s, seed, draws);
            assert_eq!(
                Scenario::from_toml_str(&text, "layout.toml").ok(),
                Some(s.clone())
            );
            assert!(!seen.contains(&s), "seed {seed} repeats a layout");
            seen.push(s);
        }
    }

    #[test]
    fn a_blocked_start_is_refused() {
        let (mut s, _) = random_layout(&Scenario::paper(), 1).expect("a layout");
        s.wind_shears[0] = WindShear {
            center_km: s.mission.start_km,
            radius_km: 5.0,
            height_km: 4.0,
            velocity_km_h: [0.0, 0.0],
        };
        assert!(!accepts(&s));
    }
}
