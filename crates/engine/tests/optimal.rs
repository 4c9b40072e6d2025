//! The exact optimum against independent searches: a hand-built scenario whose
//! relaxed (node, heading) shortest path must revisit a node, a brute-force
//! simple-path search on thousands of random small mazes, and the budget's
//! "unknown" answer.

use std::collections::HashSet;

use iaca::optimal::{self, Answer, Budget};
use iaca::scenario::{Aircraft, Mission, Space, WindShear};
use iaca::{ColonyParams, NodeId, Scenario, World, verify};
use ordered_float::OrderedFloat;
use pathfinding::directed::astar::astar;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

/// Flat ground, tall cylinders: only the cylinders, the turn limit and the range matter.
fn flat(
    grid: [u32; 2],
    extent_km: [f64; 2],
    max_turn_deg: f64,
    shears: Vec<WindShear>,
) -> Scenario {
    Scenario {
        name: "maze".into(),
        space: Space {
            extent_km,
            ceiling_km: 10.0,
            grid,
            base_altitude_km: 0.0,
            terrain: None,
        },
        mission: Mission {
            start_km: [0.0, 0.0],
            goal_km: [1.0, 1.0],
        },
        aircraft: Aircraft {
            clearance_km: 0.1,
            max_turn_deg,
            max_climb_deg: 15.0,
            max_dive_deg: 20.0,
            max_range_km: 1000.0,
            airspeed_m_s: 25.0,
            max_bank_deg: 30.0,
            plan_for_track: 0,
        },
        peaks: Vec::new(),
        wind_shears: shears,
        colony: ColonyParams::paper_defaults(),
        geo: None,
    }
}

fn shear(x: f64, y: f64, r: f64) -> WindShear {
    WindShear {
        center_km: [x, y],
        radius_km: r,
        height_km: 5.0,
        velocity_km_h: [0.0, 0.0],
    }
}

/// The relaxed search (revisits allowed), written here with the World's masks.
fn relaxed_walk(w: &World) -> Option<Vec<NodeId>> {
    let goal = w.goal();
    astar(
        &(w.start(), iaca::world::NO_HEADING),
        |&(n, h)| {
            let m = w.legal_mask(n) & w.turn_mask(h);
            (0..8u8)
                .filter(move |d| m >> d & 1 == 1)
                .filter_map(move |d| Some(((w.neighbor(n, d)?, d), OrderedFloat(w.leg_len_km(d)))))
        },
        |_| OrderedFloat(0.0),
        |&(n, _)| n == goal,
    )
    .map(|(states, _)| states.into_iter().map(|(n, _)| n).collect())
}

fn revisits(nodes: &[NodeId]) -> bool {
    let mut seen = HashSet::new();
    nodes.iter().any(|n| !seen.insert(*n))
}

/// A scenario on which every command once failed: the relaxed walk revisits nodes.
fn reported_maze() -> World {
    let mut s = flat(
        [11, 11],
        [11.0, 11.0],
        60.0,
        vec![
            shear(7.0, 6.0, 1.0),
            shear(4.0, 3.0, 1.0),
            shear(4.0, 6.0, 1.0),
            shear(9.0, 8.0, 1.0),
        ],
    );
    s.mission.start_km = [10.0, 7.0];
    s.mission.goal_km = [5.0, 8.0];
    s.world().expect("valid")
}

#[test]
fn a_relaxed_path_that_must_revisit_is_refined_to_the_simple_optimum() {
    let w = reported_maze();
    let relaxed = relaxed_walk(&w).expect("a relaxed walk");
    assert!(
        revisits(&relaxed),
        "the relaxed shortest path should revisit a node here"
    );
    let answer = optimal::shortest_path(&w);
    let o = answer.path().expect("a simple path exists");
    assert!(!revisits(&o.nodes));
    assert_eq!(verify::check_path(&w, &o.nodes), Ok(()));
    assert_eq!(format!("{:.2}", o.length_km), "17.90", "{:?}", o.nodes);
    assert_eq!(brute_force_km(&w, f64::INFINITY), Some(o.length_km));
}

/// Shortest simple path by depth-first branch and bound, independent of `optimal`:
/// legs from the World's masks (themselves checked against `verify` elsewhere), and
/// as the lower bound at every step the relaxed cost-to-go per (node, heading)
/// through the nodes this path has not visited yet.
///
/// Only paths shorter than `below_km` are searched for (pass infinity for all): the
/// check below passes the optimum's length plus 1e-9, so the search must still find a
/// path that long and prove that none is shorter.
fn brute_force_km(w: &World, below_km: f64) -> Option<f64> {
    let n = w.node_count();
    let range = w.scenario().aircraft.max_range_km;
    let mut best = below_km;
    let mut visited = vec![false; n];
    /// Relaxed cost-to-go per (node, heading) through unvisited nodes only (revisits
    /// among those allowed): an admissible bound that sees the path's own trail.
    fn avoiding(w: &World, visited: &[bool]) -> Vec<f64> {
        let goal = w.goal();
        let mut dist = vec![f64::INFINITY; w.node_count() * 9];
        dist[goal as usize * 9..goal as usize * 9 + 9].fill(0.0);
        let mut heap = std::collections::BinaryHeap::new();
        for d in 0..8u8 {
            heap.push(std::cmp::Reverse((OrderedFloat(0.0), goal, d)));
        }
        while let Some(std::cmp::Reverse((OrderedFloat(c), u, d))) = heap.pop() {
            if c > dist[u as usize * 9 + usize::from(d)] {
                continue;
            }
            let Some(v) = w.neighbor(u, (d + 4) % 8) else {
                continue;
            };
            if visited[v as usize] || v == goal || w.legal_mask(v) >> d & 1 == 0 {
                continue;
            }
            let t = c + w.leg_len_km(d);
            for h in 0..8u8 {
                let slot = &mut dist[v as usize * 9 + usize::from(h)];
                if w.turn_mask(h) >> d & 1 == 1 && t < *slot {
                    *slot = t;
                    heap.push(std::cmp::Reverse((OrderedFloat(t), v, h)));
                }
            }
        }
        dist
    }
    fn dfs(
        w: &World,
        range: f64,
        node: NodeId,
        heading: u8,
        g: f64,
        visited: &mut [bool],
        best: &mut f64,
    ) {
        if node == w.goal() {
            *best = best.min(g);
            return;
        }
        let around = avoiding(w, visited);
        let m = w.legal_mask(node) & w.turn_mask(heading);
        let mut next: Vec<(f64, NodeId, u8)> = (0..8u8)
            .filter(|d| m >> d & 1 == 1)
            .filter_map(|d| {
                let v = w.neighbor(node, d)?;
                let g2 = g + w.leg_len_km(d);
                let f = g2 + around[v as usize * 9 + usize::from(d)];
                (!visited[v as usize] && f < *best - 1e-12 && iaca::tolerance::within_km(f, range))
                    .then_some((f, v, d))
            })
            .collect();
        next.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (f, v, d) in next {
            if f >= *best - 1e-12 {
                break;
            }
            visited[v as usize] = true;
            dfs(w, range, v, d, g + w.leg_len_km(d), visited, best);
            visited[v as usize] = false;
        }
    }
    visited[w.start() as usize] = true;
    dfs(
        w,
        range,
        w.start(),
        iaca::world::NO_HEADING,
        0.0,
        &mut visited,
        &mut best,
    );
    (best < below_km).then_some(best)
}

/// Random maze number `seed`: 8 × 8 to 12 × 12 nodes, pitch 0.8–1.25 km per axis
/// (so turn angles vary), turn limit 45–90°, 3–14 tall cylinders, random start and
/// goal (half the time within 3 km of each other), sometimes a binding range.
fn random_maze(seed: u64) -> Option<World> {
    let rng = &mut Xoshiro256PlusPlus::seed_from_u64(seed);
    let nx = rng.random_range(8..=12u32);
    let ny = rng.random_range(8..=12u32);
    let ex = f64::from(nx) * rng.random_range(0.8..1.25);
    let ey = f64::from(ny) * rng.random_range(0.8..1.25);
    let turn = rng.random_range(45.0..=90.0);
    let dense = rng.random_bool(0.5);
    let (count, radius) = if dense {
        (6..=14, 0.3..1.0)
    } else {
        (3..=9, 0.4..1.6)
    };
    let shears = (0..rng.random_range(count))
        .map(|_| {
            shear(
                rng.random_range(0.0..ex),
                rng.random_range(0.0..ey),
                rng.random_range(radius.clone()),
            )
        })
        .collect();
    let mut s = flat([nx, ny], [ex, ey], turn, shears);
    let start = [rng.random_range(0.0..ex), rng.random_range(0.0..ey)];
    s.mission.start_km = start;
    s.mission.goal_km = if dense {
        [
            (start[0] + rng.random_range(-3.0..3.0)).clamp(0.0, ex),
            (start[1] + rng.random_range(-3.0..3.0)).clamp(0.0, ey),
        ]
    } else {
        [rng.random_range(0.0..ex), rng.random_range(0.0..ey)]
    };
    if rng.random_range(0..4) == 0 {
        // Sometimes a range limit that binds.
        let d = (s.mission.goal_km[0] - start[0]).hypot(s.mission.goal_km[1] - start[1]);
        s.aircraft.max_range_km = d * rng.random_range(1.0..1.6) + 0.5;
    }
    s.world().ok()
}

/// Seeds of `random_maze` whose relaxed shortest path revisits a node, found by
/// scanning seeds 0..2,000,000 (see `scan_for_refined_mazes`); the test below checks that
/// each still needs the refinement, so the list cannot go stale silently.
const REFINED_SEEDS: &[u64] = &[
    22955, 28321, 35129, 35411, 42231, 44514, 62006, 74481, 76278, 87688, 91604, 92601, 101737,
    102773, 109599, 114727, 126316, 130184, 135902, 140646, 147227, 165898, 166926, 173455, 174340,
    223434, 236024, 252537, 262537, 263143, 273919, 286266, 301490, 304178, 307317, 311029, 332320,
    334279, 341505, 354877, 379464, 389477, 422650, 437269, 442119, 467612, 506450, 524836, 545454,
    617462, 625951, 634094, 634591, 639704, 646722, 652355, 656882, 660760, 664659, 670174, 683604,
    683924, 690112, 701692, 710415, 723479, 739077, 739713, 741262, 747388, 759269, 761640, 779564,
    782454, 783961, 794381, 800024, 800397, 801276, 813919, 824151, 828915, 846135, 859417, 878634,
    882146, 882760, 890320, 912692, 920225, 926460, 934487, 945243, 947798, 961567, 972014, 991216,
    996596, 1007127, 1008662, 1032381, 1033481, 1035893, 1052593, 1069418, 1071068, 1073704,
    1089183, 1101660, 1106016, 1114810, 1127860, 1130894, 1133183, 1142038, 1148841, 1158430,
    1160743, 1168364, 1182792, 1190296, 1205044, 1207019, 1207687, 1222140, 1224553, 1225019,
    1230299, 1251548, 1254051, 1261066, 1263670, 1298520, 1305516, 1317955, 1320406, 1329451,
    1347596, 1362212, 1363236, 1363841, 1367815, 1368434, 1389855, 1393403, 1409240, 1476105,
    1498933, 1499939, 1529649, 1530365, 1532399, 1561716, 1568216, 1590101, 1595350, 1600652,
    1607460, 1613717, 1624927, 1637248, 1639409, 1639986, 1649439, 1660707, 1671108, 1676539,
    1684692, 1708762, 1715961, 1723528, 1728190, 1734157, 1758144, 1779323, 1789475, 1796505,
    1797103, 1812534, 1812636, 1827459, 1847561, 1848990, 1856609, 1881899, 1910177, 1913598,
    1926457, 1931312, 1933562, 1935296, 1935337, 1935359, 1936457, 1937379, 1971802, 1983580,
    1983702,
];

/// Prints refined seeds beyond the list: `cargo test --release --test optimal scan -- --ignored --nocapture`.
#[test]
#[ignore = "a generator for REFINED_SEEDS, not a check"]
fn scan_for_refined_mazes() {
    let found: Vec<u64> = (0..2_000_000u64)
        .filter(|&seed| {
            random_maze(seed).is_some_and(|w| relaxed_walk(&w).is_some_and(|r| revisits(&r)))
        })
        .collect();
    println!("{} refined: {found:?}", found.len());
}

fn check_against_brute_force(seed: u64, w: &World) -> Option<bool> {
    let answer = optimal::shortest_path(w);
    let brute = brute_force_km(w, answer.length_km().map_or(f64::INFINITY, |l| l + 1e-9));
    match (&answer, brute) {
        (Answer::Found(o), Some(b)) => {
            assert_eq!(verify::check_path(w, &o.nodes), Ok(()), "maze {seed}");
            assert!(
                (o.length_km - b).abs() < 1e-9,
                "maze {seed}: optimum {} vs brute force {b}",
                o.length_km
            );
            Some(true)
        }
        (Answer::NoPath, None) => Some(false),
        _ => panic!(
            "maze {seed}: optimum {answer:?} vs brute force {brute:?} on {}",
            w.scenario().to_toml_string()
        ),
    }
}

#[test]
fn the_optimum_equals_a_brute_force_search_on_random_mazes() {
    let (mut checked, mut found, mut none) = (0, 0, 0);
    for seed in 0..3000u64 {
        let Some(w) = random_maze(seed) else {
            continue;
        };
        checked += 1;
        match check_against_brute_force(seed, &w) {
            Some(true) => found += 1,
            _ => none += 1,
        }
    }
    // The sample must exercise both answers, not only one.
    assert!(
        checked >= 2000 && found > 500 && none > 50,
        "{checked} mazes: found {found}, none {none}"
    );
}

#[test]
fn mazes_that_need_the_refinement_match_the_brute_force_search() {
    assert!(REFINED_SEEDS.len() >= 20, "too few refined mazes");
    let mut with_path = 0;
    for &seed in REFINED_SEEDS {
        let w = random_maze(seed).expect("a valid maze");
        assert!(
            relaxed_walk(&w).is_some_and(|r| revisits(&r)),
            "maze {seed} no longer needs the refinement"
        );
        if check_against_brute_force(seed, &w) == Some(true) {
            with_path += 1;
        }
    }
    assert!(with_path > 0, "no refined maze has a simple path");
}

#[test]
fn a_budget_too_small_gives_unknown_not_an_error() {
    // The reported maze needs conflict nodes; with none allowed the answer is unknown.
    let w = reported_maze();
    let tight = Budget {
        max_conflict_nodes: 0,
        ..Budget::default()
    };
    match optimal::shortest_path_with(&w, &tight) {
        Answer::Unknown { lower_bound_km, .. } => {
            assert!(lower_bound_km > 0.0 && lower_bound_km <= 17.90);
        }
        other => panic!("expected unknown, got {other:?}"),
    }
    let few_states = Budget {
        max_expanded_states: 3,
        ..Budget::default()
    };
    assert!(matches!(
        optimal::shortest_path_with(&w, &few_states),
        Answer::Unknown { .. }
    ));
    assert!(
        optimal::shortest_path_with(&w, &Budget::default())
            .path()
            .is_some()
    );
}
