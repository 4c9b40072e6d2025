//! The flyable track: fillets of the minimum turn radius at every turn, the lowest
//! profile that clears terrain + clearance everywhere (between samples too) within the
//! climb and dive limits, the flight time, and the independent `check_track`.
//!
//! The fillets and the envelope are re-derived here from their definitions, not from
//! the builder's code.

mod common;

use iaca::track::{self, Piece, TrackOptions, TrackProblem};
use iaca::verify::{self, TrackViolation};
use iaca::{Scenario, World};
use proptest::prelude::*;

/// The track of the exact optimum of `s`, when there is one.
fn optimum_track(s: &Scenario) -> Option<(World, Vec<iaca::NodeId>, track::Track)> {
    let w = World::new(s).ok()?;
    let best = iaca::optimal::shortest_path(&w);
    let nodes = best.path()?.nodes.clone();
    let t = track::build(&w, &nodes, &TrackOptions::default());
    Some((w, nodes, t))
}

/// Terrain + clearance at a point, from eq. (1) written out here.
fn floor_km(s: &Scenario, p: [f64; 2]) -> f64 {
    s.space.base_altitude_km
        + s.aircraft.clearance_km
        + s.peaks
            .iter()
            .map(|k| {
                let u = (p[0] - k.center_km[0]) / k.spread_km[0];
                let v = (p[1] - k.center_km[1]) / k.spread_km[1];
                k.height_km * (-(u * u) - v * v).exp()
            })
            .sum::<f64>()
}

/// Where piece `k` starts along the track.
fn starts(t: &track::Track) -> Vec<f64> {
    let mut at = 0.0;
    t.pieces
        .iter()
        .map(|p| {
            let s0 = at;
            at += p.length_km();
            s0
        })
        .collect()
}

/// The deepest dip below terrain + clearance (km, positive = below) at `per` points
/// between each two samples, the profile straight between them.
fn deepest_dip_km(s: &Scenario, t: &track::Track, per: usize) -> f64 {
    let st = starts(t);
    let mut worst = f64::NEG_INFINITY;
    for w in t.samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let piece = &t.pieces[a.piece];
        for j in 0..=per {
            let f = j as f64 / per as f64;
            let local =
                (a.s_km + (b.s_km - a.s_km) * f - st[a.piece]).clamp(0.0, piece.length_km());
            let p = piece.point_km(local);
            let z = a.z_km + (b.z_km - a.z_km) * f;
            worst = worst.max(floor_km(s, p) - z);
        }
    }
    worst
}

/// Guards the paper scenario: the optimum's track is flyable, passes `check_track`,
/// its fillets are where the definition puts them, its profile never dips below
/// terrain + clearance at 10× the samples, and its time is its 3D length over the
/// airspeed.
#[test]
fn the_papers_optimum_has_a_flyable_track() {
    let s = Scenario::paper();
    let (w, nodes, t) = optimum_track(&s).expect("the paper has an optimum");
    assert!(t.problems.is_empty(), "{:?}", t.problems);
    t.check(&s).expect("flyable");
    let r = s.aircraft.min_turn_radius_km();
    assert!((r - 0.110_4).abs() < 1e-3, "R = {r} km");
    // Fillets by the definition: at every node where the heading changes by Δψ an arc
    // of radius R whose tangent points lie R·tan(|Δψ|/2) before and after the node.
    let pts: Vec<[f64; 2]> = nodes.iter().map(|&n| w.node_pos_km(n)).collect();
    let mut expected = Vec::new();
    for k in 1..pts.len() - 1 {
        let (a, b, c) = (pts[k - 1], pts[k], pts[k + 1]);
        let h1 = (b[1] - a[1]).atan2(b[0] - a[0]);
        let h2 = (c[1] - b[1]).atan2(c[0] - b[0]);
        let mut d = h2 - h1;
        while d > std::f64::consts::PI {
            d -= std::f64::consts::TAU;
        }
        while d <= -std::f64::consts::PI {
            d += std::f64::consts::TAU;
        }
        if d.abs() > 1e-9 {
            let t_km = r * (0.5 * d.abs()).tan();
            let l1 = (b[0] - a[0]).hypot(b[1] - a[1]);
            let l2 = (c[0] - b[0]).hypot(c[1] - b[1]);
            let tin = [
                b[0] - (b[0] - a[0]) / l1 * t_km,
                b[1] - (b[1] - a[1]) / l1 * t_km,
            ];
            let tout = [
                b[0] + (c[0] - b[0]) / l2 * t_km,
                b[1] + (c[1] - b[1]) / l2 * t_km,
            ];
            expected.push((tin, tout, d));
        }
    }
    let arcs: Vec<&Piece> = t
        .pieces
        .iter()
        .filter(|p| matches!(p, Piece::Arc { .. }))
        .collect();
    assert_eq!(arcs.len(), expected.len(), "one arc per turn");
    for (arc, (tin, tout, d)) in arcs.iter().zip(&expected) {
        let (p0, p1) = (arc.point_km(0.0), arc.point_km(arc.length_km()));
        assert!(
            (p0[0] - tin[0]).hypot(p0[1] - tin[1]) < 1e-9,
            "{p0:?} vs {tin:?}"
        );
        assert!(
            (p1[0] - tout[0]).hypot(p1[1] - tout[1]) < 1e-9,
            "{p1:?} vs {tout:?}"
        );
        match arc {
            Piece::Arc {
                radius_km,
                sweep_rad,
                ..
            } => {
                assert!((radius_km - r).abs() < 1e-12);
                assert!((sweep_rad - d).abs() < 1e-12);
            }
            Piece::Line { .. } => unreachable!(),
        }
    }
    assert!(
        deepest_dip_km(&s, &t, 10) <= 1e-9,
        "dips below terrain + clearance"
    );
    let length: f64 = t
        .samples
        .windows(2)
        .map(|w| (w[1].s_km - w[0].s_km).hypot(w[1].z_km - w[0].z_km))
        .sum();
    assert!((t.length_km - length).abs() < 1e-9);
    let v_km_s = s.aircraft.airspeed_m_s / 1000.0;
    assert!((t.duration_s - length / v_km_s).abs() < 1e-6);
    for w in t.samples.windows(2) {
        assert!(
            w[1].s_km - w[0].s_km <= 0.025 + 1e-12,
            "samples at most 25 m apart"
        );
    }
    // The track sets out at the start's altitude, or higher where the terrain ahead
    // rises faster than the climb limit (the climb over the start), and arrives likewise.
    let (z0, zn) = (t.samples[0].z_km, t.samples[t.samples.len() - 1].z_km);
    assert!((z0 - (w.altitude_km(w.start()) + t.start_climb_km)).abs() < 1e-12);
    assert!((zn - (w.altitude_km(w.goal()) + t.goal_descent_km)).abs() < 1e-12);
    assert!(t.start_climb_km >= 0.0 && t.goal_descent_km >= 0.0);
    eprintln!(
        "paper optimum track: {:.3} km horizontal, {:.3} km 3D, {:.1} s, climb over the start {:.1} m, descent over the goal {:.1} m",
        t.horizontal_km,
        t.length_km,
        t.duration_s,
        t.start_climb_km * 1000.0,
        t.goal_descent_km * 1000.0
    );
}

/// Guards the envelope's definition: each sample's altitude is the least the rules
/// allow, tight against its floor (terrain + clearance, or the raise between samples)
/// or against a neighbour's climb or dive limit.
#[test]
fn the_profile_is_the_lowest_the_limits_allow() {
    let s = Scenario::paper();
    let (_, _, t) = optimum_track(&s).expect("an optimum");
    let a = &s.aircraft;
    let (tc, td) = (
        a.max_climb_deg.to_radians().tan(),
        a.max_dive_deg.to_radians().tan(),
    );
    let n = t.samples.len();
    let mut at_floor = 0;
    for i in 1..n - 1 {
        let (p, q, r) = (&t.samples[i - 1], &t.samples[i], &t.samples[i + 1]);
        let floor = q.terrain_km + a.clearance_km;
        let by_dive = p.z_km - td * (q.s_km - p.s_km);
        let by_climb = r.z_km - tc * (r.s_km - q.s_km);
        assert!(q.z_km >= floor - 1e-12 && q.z_km >= by_dive - 1e-12 && q.z_km >= by_climb - 1e-12);
        let tight = |x: f64| (q.z_km - x).abs() < 1e-9;
        // Raised between samples, for the terrain there: less than the sample spacing
        // (25 m) times the terrain's slope bound, which is below 1 here.
        let raised = q.z_km - floor < 0.025;
        assert!(
            tight(by_dive) || tight(by_climb) || raised,
            "sample {i} at {:.4} km is higher than its floor {floor:.4} km and both neighbours need",
            q.z_km
        );
        // Within a metre of terrain + clearance: the tent's raise where the slope is gentle.
        at_floor += usize::from(q.z_km - floor < 0.001);
    }
    assert!(
        at_floor > n / 10,
        "the profile follows the terrain over long stretches ({at_floor} of {n})"
    );
}

/// Guards the point of the track's profile: a grid path over a ridge between two
/// nodes dips below terrain + clearance (the paper's direct height setting only sets
/// the nodes), the track never does.
#[test]
fn a_ridge_between_two_nodes_is_cleared_by_the_track() {
    let mut s = Scenario::paper();
    s.space.grid = [10, 10];
    s.space.extent_km = [10.0, 10.0];
    s.mission.start_km = [0.0, 5.0];
    s.mission.goal_km = [10.0, 5.0];
    s.wind_shears.clear();
    // A narrow ridge across the straight line, midway between the nodes x = 4 and x = 5.
    s.peaks = vec![iaca::scenario::Peak {
        center_km: [4.5, 5.0],
        height_km: 0.8,
        spread_km: [0.2, 6.0],
    }];
    s.aircraft.max_climb_deg = 60.0;
    s.aircraft.max_dive_deg = 60.0;
    let w = World::new(&s).expect("a world");
    let nodes: Vec<_> = (0..=9).map(|i| w.node_at(i, 5).expect("a node")).collect();
    assert_eq!((nodes[0], nodes[9]), (w.start(), w.goal()));
    // The grid path's straight leg from (4, 5) to (5, 5) passes under the ridge's top.
    let (a, b) = (w.altitude_km(nodes[4]), w.altitude_km(nodes[5]));
    assert!(
        0.5 * (a + b) < floor_km(&s, [4.5, 5.0]) - 0.3,
        "the grid path dips under the ridge"
    );
    let t = track::build(&w, &nodes, &TrackOptions::default());
    assert!(t.problems.is_empty(), "{:?}", t.problems);
    t.check(&s).expect("flyable");
    assert!(deepest_dip_km(&s, &t, 10) <= 1e-9);
    let top = t
        .samples
        .iter()
        .min_by(|p, q| (p.x_km - 4.5).abs().total_cmp(&(q.x_km - 4.5).abs()))
        .expect("a sample by the ridge");
    assert!(top.z_km >= floor_km(&s, [4.5, 5.0]) - 1e-9);
}

/// Guards the overlap rule: a leg too short for the fillets of both its turns makes
/// the track not flyable, naming the leg and the numbers, and `check_track` reports the
/// tightened turn.
#[test]
fn turns_too_close_for_their_fillets_are_reported() {
    let mut s = Scenario::paper();
    s.peaks.clear();
    s.wind_shears.clear();
    // Two right-angle turns 0.15 km apart at a radius of about 0.73 km (60 m/s, 27°).
    s.aircraft.airspeed_m_s = 60.0;
    s.aircraft.max_bank_deg = 27.0;
    let r = s.aircraft.min_turn_radius_km();
    let pts = [[0.0, 20.0], [10.0, 20.0], [10.0, 20.15], [0.0, 20.15]];
    let t = track::build_through(&s, &pts, None, &TrackOptions::default());
    match t.problems.first() {
        Some(TrackProblem::FilletsOverlap {
            leg,
            leg_km,
            needed_km,
            radius_km,
        }) => {
            assert_eq!(*leg, 2);
            assert!((leg_km - 0.15).abs() < 1e-9);
            assert!((needed_km - 2.0 * r).abs() < 1e-9 && (radius_km - r).abs() < 1e-12);
        }
        other => panic!("expected an overlap, got {other:?}"),
    }
    assert!(t.check(&s).is_err());
    assert!(matches!(
        verify::check_track(&s, &t),
        Err(TrackViolation::TurnTooTight { .. }) | Err(TrackViolation::Endpoint { .. })
    ));
}

/// Guards `check_track` against a track it did not build: a sample lowered below the
/// terrain, an arc tightened, and a cylinder moved onto the track are each reported.
#[test]
fn check_track_reports_each_broken_rule() {
    let s = Scenario::paper();
    let (_, _, t) = optimum_track(&s).expect("an optimum");
    verify::check_track(&s, &t).expect("the built track passes");
    let mut low = t.clone();
    let k = low.samples.len() / 2;
    low.samples[k].z_km = low.samples[k].terrain_km;
    assert!(matches!(
        verify::check_track(&s, &low),
        Err(TrackViolation::BelowClearance { .. } | TrackViolation::Climb { .. })
    ));
    let mut tight = t.clone();
    if let Some(Piece::Arc { radius_km, .. }) = tight
        .pieces
        .iter_mut()
        .find(|p| matches!(p, Piece::Arc { .. }))
    {
        *radius_km *= 0.5;
    }
    assert!(verify::check_track(&s, &tight).is_err());
    let mut moved = s.clone();
    let mid = &t.samples[t.samples.len() / 3];
    moved.wind_shears.push(iaca::scenario::WindShear {
        center_km: [mid.x_km + 0.3, mid.y_km],
        radius_km: 0.5,
        height_km: moved.space.ceiling_km,
        velocity_km_h: [0.0, 0.0],
    });
    assert!(matches!(
        verify::check_track(&moved, &t),
        Err(TrackViolation::WindShear { .. })
    ));
    let mut short = s.clone();
    short.aircraft.max_range_km = t.horizontal_km - 1.0;
    assert!(matches!(
        verify::check_track(&short, &t),
        Err(TrackViolation::Range { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, max_shrink_iters: 50, ..ProptestConfig::default() })]

    /// On random scenarios, a track built without a problem breaks none of the rules
    /// the builder answers for (clearance, climb and dive, the turn radius, joins,
    /// endpoints), never dips below terrain + clearance at 10× the samples, and its
    /// time is its 3D length over the airspeed; what the builder does not answer for
    /// (a fillet cutting into a cylinder, the ceiling, the range) may fail `check_track`.
    #[test]
    fn tracks_keep_the_rules_the_builder_answers_for(s in common::random_scenario()) {
        let Some((_, _, t)) = optimum_track(&s) else { return Ok(()); };
        if !t.problems.is_empty() {
            return Ok(());
        }
        match verify::check_track(&s, &t) {
            Ok(()) | Err(TrackViolation::WindShear { .. } | TrackViolation::AboveCeiling { .. } | TrackViolation::Range { .. }) => {}
            Err(v) => prop_assert!(false, "{v}"),
        }
        prop_assert!(deepest_dip_km(&s, &t, 10) <= 1e-9);
        let r = s.aircraft.min_turn_radius_km();
        for p in &t.pieces {
            if let Piece::Arc { radius_km, .. } = p {
                prop_assert!(*radius_km >= r - 1e-12, "curvature above 1/R");
            }
        }
        let v_km_s = s.aircraft.airspeed_m_s / 1000.0;
        prop_assert!((t.duration_s - t.length_km / v_km_s).abs() < 1e-6);
    }
}
