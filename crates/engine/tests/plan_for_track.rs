//! Planning for the flyable track (`aircraft.plan_for_track = 1`): every planner takes
//! a turn only where its fillet of the minimum turn radius fits beside the previous
//! turn's, so the track of every path found has no overlapping fillets; off (the
//! default), the paper's turn rule alone, and the same results as before.

use std::sync::Arc;

use iaca::track::{self, TrackOptions, TrackProblem};
use iaca::verify::{self, Violation};
use iaca::{Algorithm, ColonyParams, Scenario, World};

/// The paper scenario flown by a fast aircraft with a shallow bank: R ≈ 3.8 km, so a
/// 45° fillet's tangent is about 1.58 km and two turns need two grid steps between them.
fn fast(plan_for_track: u32) -> Scenario {
    let mut s = Scenario::paper();
    s.aircraft.airspeed_m_s = 100.0;
    s.aircraft.max_bank_deg = 15.0;
    s.aircraft.plan_for_track = plan_for_track;
    s
}

fn overlaps(w: &World, nodes: &[iaca::NodeId]) -> usize {
    let t = track::build(w, nodes, &TrackOptions::default());
    t.problems
        .iter()
        .filter(|p| matches!(p, TrackProblem::FilletsOverlap { .. }))
        .count()
}

fn plan(w: &Arc<World>, algorithm: &str, seed: u64) -> Vec<iaca::NodeId> {
    let a: Algorithm = algorithm.parse().expect("an algorithm");
    iaca::plan(w, a, &ColonyParams::paper_defaults(), seed, None)
        .expect("plans")
        .nodes
}

/// Without the rule the fast aircraft's optimum has turns too close for their fillets
/// (the scenario shows the rule binding); with it, no planner's path has any, every
/// path passes `check_path`, and the exact search's optimum is no shorter.
#[test]
fn with_the_rule_every_planners_track_fits_its_fillets() {
    let free = Arc::new(World::new(&fast(0)).expect("world"));
    let free_best = plan(&free, "optimal", 0);
    assert!(
        overlaps(&free, &free_best) > 0,
        "the paper rule's optimum should have turns too close for R = {:.2} km",
        free.scenario().aircraft.min_turn_radius_km()
    );

    let w = Arc::new(World::new(&fast(1)).expect("world"));
    assert!(w.plans_for_track());
    let best = plan(&w, "optimal", 0);
    assert!(!best.is_empty(), "a flyable path exists");
    assert_eq!(overlaps(&w, &best), 0);
    assert!(w.fillets_fit(&best));
    assert_eq!(verify::check_path(&w, &best), Ok(()));
    let (l_free, l) = (free.path_length_km(&free_best), w.path_length_km(&best));
    assert!(l + 1e-9 >= l_free, "{l} < {l_free}");

    for algorithm in ["aca", "former-iaca", "iaca", "iaca-plus"] {
        for seed in 1..=3 {
            let nodes = plan(&w, algorithm, seed);
            if nodes.is_empty() {
                continue;
            }
            assert_eq!(overlaps(&w, &nodes), 0, "{algorithm} seed {seed}");
            assert_eq!(
                verify::check_path(&w, &nodes),
                Ok(()),
                "{algorithm} seed {seed}"
            );
            let len = w.path_length_km(&nodes);
            assert!(
                len + 1e-9 >= l,
                "{algorithm} seed {seed}: {len} km beats the exact optimum {l} km"
            );
        }
    }
    // iaca-plus finds a path under the rule.
    assert!(!plan(&w, "iaca-plus", 1).is_empty());
}

/// The rule changes nothing where every fillet fits anyway: on the paper's own aircraft
/// (R = 110 m against 2 km legs) the colonies' paths with and without it are the same,
/// seed for seed, and the optimum is as long (the exact search may pick another of
/// the equally short paths: with the rule it searches a larger state space).
#[test]
fn where_every_fillet_fits_the_rule_changes_nothing() {
    let mut on = Scenario::paper();
    on.aircraft.plan_for_track = 1;
    let (off, on) = (
        Arc::new(World::new(&Scenario::paper()).expect("world")),
        Arc::new(World::new(&on).expect("world")),
    );
    for algorithm in ["aca", "iaca", "iaca-plus"] {
        for seed in [1, 7] {
            assert_eq!(
                plan(&off, algorithm, seed),
                plan(&on, algorithm, seed),
                "{algorithm} seed {seed}"
            );
        }
    }
    let (a, b) = (plan(&off, "optimal", 0), plan(&on, "optimal", 0));
    assert!((off.path_length_km(&a) - on.path_length_km(&b)).abs() < 1e-9);
    assert!(on.fillets_fit(&b));
}

/// The independent checker: turns too close for their fillets are named under the rule
/// and accepted without it.
#[test]
fn check_path_names_a_stretch_too_short_for_its_fillets() {
    let free = World::new(&fast(0)).expect("world");
    let nodes = plan(&Arc::new(free.clone()), "optimal", 0);
    assert_eq!(verify::check_path(&free, &nodes), Ok(()));
    let ruled = World::new(&fast(1)).expect("world");
    assert!(!ruled.fillets_fit(&nodes));
    match verify::check_path(&ruled, &nodes) {
        Err(v @ Violation::FilletsDoNotFit { .. }) => {
            let text = v.to_string();
            assert!(text.contains("plan_for_track"), "{text}");
            if let Violation::FilletsDoNotFit {
                stretch_km,
                needed_km,
                radius_km,
                ..
            } = v
            {
                assert!(needed_km > stretch_km);
                assert!((radius_km - ruled.scenario().aircraft.min_turn_radius_km()).abs() < 1e-12);
            }
        }
        other => panic!("expected FilletsDoNotFit, got {other:?}"),
    }
}

/// The key is validated like every key: 0 or 1.
#[test]
fn the_key_takes_zero_or_one() {
    let text = iaca::scenario::PAPER_TOML.replace("[aircraft]", "[aircraft]\nplan_for_track = 2");
    let e = Scenario::from_toml_str(&text, "fast.toml").expect_err("2 is out of range");
    let msg = e.to_string();
    assert!(
        msg.contains("plan_for_track") && msg.contains('2') && msg.contains("fast.toml"),
        "{msg}"
    );
    let ok = iaca::scenario::PAPER_TOML.replace("[aircraft]", "[aircraft]\nplan_for_track = 1");
    let s = Scenario::from_toml_str(&ok, "fast.toml").expect("1 is allowed");
    assert_eq!(s.aircraft.plan_for_track, 1);
}

/// The shortest path under the rule by exhaustive branch and bound over simple paths
/// (every turn mask, leg mask, range and fillet step checked at each move).
fn brute_force_km(w: &World) -> Option<f64> {
    struct Search<'a> {
        w: &'a World,
        seen: Vec<bool>,
        best: Option<f64>,
    }
    impl Search<'_> {
        fn go(&mut self, node: iaca::NodeId, heading: u8, f: iaca::Fillet, len: f64) {
            let w = self.w;
            if node == w.goal() {
                self.best = Some(self.best.map_or(len, |b: f64| b.min(len)));
                return;
            }
            let [x, y] = w.node_pos_km(node);
            let [gx, gy] = w.node_pos_km(w.goal());
            if self
                .best
                .is_some_and(|b| len + (x - gx).hypot(y - gy) >= b - 1e-12)
            {
                return;
            }
            let mask = w.legal_mask(node) & w.turn_mask(heading);
            for d in 0..8u8 {
                let Some(next) = w.neighbor(node, d).filter(|_| mask >> d & 1 == 1) else {
                    continue;
                };
                let l = len + w.leg_len_km(d);
                if self.seen[next as usize] || l > w.scenario().aircraft.max_range_km + 1e-9 {
                    continue;
                }
                let Some(f2) = w.fillet_step(heading, d, f, next == w.goal()) else {
                    continue;
                };
                self.seen[next as usize] = true;
                self.go(next, d, f2, l);
                self.seen[next as usize] = false;
            }
        }
    }
    let mut s = Search {
        w,
        seen: vec![false; w.node_count()],
        best: None,
    };
    s.seen[w.start() as usize] = true;
    s.go(w.start(), iaca::world::NO_HEADING, iaca::Fillet::START, 0.0);
    s.best
}

/// The exact search under the rule is exact: on small grids, as long as the exhaustive
/// search's shortest path, for several turn radii.
#[test]
fn the_exact_search_under_the_rule_matches_an_exhaustive_search() {
    let (mut compared, mut binding) = (0, 0);
    for (airspeed_m_s, bank_deg) in [
        (25.0, 30.0),
        (120.0, 10.0),
        (150.0, 8.0),
        (170.0, 7.0),
        (200.0, 5.0),
    ] {
        let mut s = Scenario::paper();
        s.space.grid = [11, 11];
        s.mission.start_km = [0.0, 20.0];
        s.mission.goal_km = [80.0, 80.0];
        s.aircraft.airspeed_m_s = airspeed_m_s;
        s.aircraft.max_bank_deg = bank_deg;
        s.aircraft.plan_for_track = 1;
        let Ok(w) = World::new(&s) else { continue };
        let w = Arc::new(w);
        let exact = plan(&w, "optimal", 0);
        let brute = brute_force_km(&w);
        match brute {
            None => assert!(exact.is_empty(), "R {airspeed_m_s}/{bank_deg}: no path"),
            Some(b) => {
                assert!(
                    (w.path_length_km(&exact) - b).abs() < 1e-9,
                    "R {airspeed_m_s}/{bank_deg}: exact {} vs exhaustive {b}",
                    w.path_length_km(&exact)
                );
                assert!(w.fillets_fit(&exact));
                compared += 1;
                let mut free = s.clone();
                free.aircraft.plan_for_track = 0;
                let free = Arc::new(World::new(&free).expect("world"));
                if free.path_length_km(&plan(&free, "optimal", 0)) < b - 1e-9 {
                    binding += 1;
                }
            }
        }
    }
    assert!(compared >= 3, "{compared} radii compared");
    assert!(binding >= 1, "the rule bound in {binding} of them");
}
