//! Geo reference and path exports: the conversion against values computed
//! independently, `[geo]` parsing and saving, every export format read back with an
//! independent reader and held to the plan's waypoints (or the missions and the
//! track, to the flyable track's items and samples) within 1 m, the command line.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers: a failed unwrap is a failed test"
)]

use std::path::Path;
use std::str::FromStr as _;
use std::sync::Arc;

use iaca::export::{ExportError, Format, MissionEnd, PathExport};
use iaca::geo::GeoRef;
use iaca::{Algorithm, ColonyParams, Scenario, World, plan};

mod common;
use common::iaca;

// ---------- an independent ENU → geodetic (not the library's code) ----------

const A: f64 = 6_378_137.0;
const F: f64 = 1.0 / 298.257_223_563;

/// ENU metres at `(lat0, lon0)` (degrees, on the ellipsoid) → (lat, lon) degrees:
/// the rotation written out, then latitude by fixed-point iteration
/// φ ← atan2(Z + e²·N(φ)·sin φ, p), which is stable up to the poles.
fn enu_to_lat_lon(lat0: f64, lon0: f64, e: f64, n: f64) -> (f64, f64) {
    let e2 = F * (2.0 - F);
    let (p0, l0) = (lat0.to_radians(), lon0.to_radians());
    let n0 = A / (1.0 - e2 * p0.sin().powi(2)).sqrt();
    let x0 = n0 * p0.cos() * l0.cos();
    let y0 = n0 * p0.cos() * l0.sin();
    let z0 = n0 * (1.0 - e2) * p0.sin();
    let x = x0 - l0.sin() * e - p0.sin() * l0.cos() * n;
    let y = y0 + l0.cos() * e - p0.sin() * l0.sin() * n;
    let z = z0 + p0.cos() * n;
    let p = x.hypot(y);
    let mut phi = z.atan2(p * (1.0 - e2));
    for _ in 0..50 {
        let nn = A / (1.0 - e2 * phi.sin().powi(2)).sqrt();
        phi = (z + e2 * nn * phi.sin()).atan2(p);
    }
    (phi.to_degrees(), y.atan2(x).to_degrees())
}

/// The stated rule, independently: `[x, y, z]` km → (lat, lon, alt AMSL m).
fn expected(g: &GeoRef, w: [f64; 3]) -> (f64, f64, f64) {
    let (lat, lon) = enu_to_lat_lon(
        g.origin_lat_deg,
        g.origin_lon_deg,
        1000.0 * w[0],
        1000.0 * w[1],
    );
    (lat, lon, g.origin_amsl_m + 1000.0 * w[2])
}

/// Ground distance in metres between two positions (degrees), good to well under a
/// millimetre at these distances, and right across the antimeridian.
fn ground_m(a: (f64, f64), b: (f64, f64)) -> f64 {
    let (pa, pb) = (a.0.to_radians(), b.0.to_radians());
    let dl = (b.1 - a.1).to_radians();
    // Chord form (no acos loss near 0).
    let dx = pb.cos() * dl.cos() - pa.cos();
    let dy = pb.cos() * dl.sin();
    let dz = pb.sin() - pa.sin();
    2.0 * A * ((dx * dx + dy * dy + dz * dz).sqrt() / 2.0).asin()
}

fn assert_close(got: (f64, f64, f64), want: (f64, f64, f64), what: &str) {
    let d = ground_m((got.0, got.1), (want.0, want.1));
    assert!(d < 1.0, "{what}: {got:?} vs {want:?}: {d} m apart");
    assert!(
        (got.2 - want.2).abs() < 1.0,
        "{what}: altitude {} vs {}",
        got.2,
        want.2
    );
    assert!(
        (-180.0..=180.0).contains(&got.1),
        "{what}: longitude {got:?}"
    );
    assert!((-90.0..=90.0).contains(&got.0), "{what}: latitude {got:?}");
}

fn geo(lat: f64, lon: f64, amsl: f64) -> GeoRef {
    GeoRef {
        origin_lat_deg: lat,
        origin_lon_deg: lon,
        origin_amsl_m: amsl,
    }
}

// ---------- the conversion ----------

#[test]
fn conversion_matches_values_computed_elsewhere() {
    // (lat0, lon0, east m, north m) → (lat, lon), computed with pymap3d's enu2geodetic.
    let table = [
        (
            46.55,
            7.98,
            100_000.0,
            100_000.0,
            47.441_779_216_132_06,
            9.305_581_455_037_828,
        ),
        (46.55, 7.98, 0.0, 20_000.0, 46.729_914_067_350_73, 7.98),
        (
            -33.9,
            151.2,
            50_000.0,
            -20_000.0,
            -34.079_111_941_540_03,
            151.741_706_156_727_96,
        ),
        (
            10.0,
            179.95,
            30_000.0,
            5_000.0,
            10.045_091_732_985_657,
            -179.776_339_904_652_1,
        ),
        (
            89.95,
            20.0,
            1_000.0,
            15_000.0,
            89.915_230_618_334_9,
            -166.062_664_662_823_24,
        ),
    ];
    for (lat0, lon0, e, n, lat, lon) in table {
        let g = geo(lat0, lon0, 0.0);
        let (la, lo) = g.lat_lon_deg(e / 1000.0, n / 1000.0);
        assert!(
            (la - lat).abs() < 1e-9,
            "{lat0},{lon0} {e},{n}: lat {la} vs {lat}"
        );
        assert!(
            (lo - lon).abs() < 1e-9,
            "{lat0},{lon0} {e},{n}: lon {lo} vs {lon}"
        );
        let (ia, io) = enu_to_lat_lon(lat0, lon0, e, n);
        assert!(
            ground_m((ia, io), (lat, lon)) < 1e-3,
            "the test's own conversion"
        );
    }
}

#[test]
fn conversion_matches_the_independent_one_everywhere() {
    let origins = [
        (46.55, 7.98),
        (0.0, 0.0),
        (-45.0, -120.0),
        (60.0, 179.99),
        (-60.0, -179.99),
        (89.99, 0.0),
        (-89.99, 45.0),
        (90.0, 0.0),
    ];
    for (lat0, lon0) in origins {
        let g = geo(lat0, lon0, 123.0);
        for (x, y) in [
            (0.0, 0.0),
            (100.0, 0.0),
            (0.0, 100.0),
            (-70.0, 40.0),
            (250.0, -250.0),
        ] {
            let got = g.to_geo([x, y, 1.5]);
            assert_close(
                (got.lat_deg, got.lon_deg, got.alt_amsl_m),
                expected(&g, [x, y, 1.5]),
                &format!("origin {lat0},{lon0} point {x},{y}"),
            );
            assert!((got.alt_amsl_m - 1623.0).abs() < 1e-9);
        }
    }
}

#[test]
fn a_path_across_the_antimeridian_wraps() {
    let g = geo(20.0, 179.9, 0.0);
    let mut lons = Vec::new();
    for k in 0..=40 {
        let x = f64::from(k) * 2.5; // 0 → 100 km east
        let p = g.to_geo([x, 0.0, 0.5]);
        assert_close(
            (p.lat_deg, p.lon_deg, p.alt_amsl_m),
            expected(&g, [x, 0.0, 0.5]),
            "antimeridian",
        );
        lons.push(p.lon_deg);
    }
    assert!(
        lons[0] > 179.0 && *lons.last().unwrap() < -179.0,
        "{lons:?}"
    );
}

#[test]
fn a_path_across_a_pole_comes_down_the_other_side() {
    // 89.95° N: the pole is about 5.6 km north of the origin.
    let g = geo(89.95, 30.0, 0.0);
    let mut lats = Vec::new();
    for k in 0..=20 {
        let y = f64::from(k) * 1.0;
        let p = g.to_geo([0.0, y, 0.0]);
        assert_close(
            (p.lat_deg, p.lon_deg, p.alt_amsl_m),
            expected(&g, [0.0, y, 0.0]),
            "pole",
        );
        lats.push((p.lat_deg, p.lon_deg));
    }
    let (top, _) = lats
        .iter()
        .copied()
        .fold((0.0, 0.0), |m, p| if p.0 > m.0 { p } else { m });
    assert!(top > 89.99, "{lats:?}");
    let last = lats.last().unwrap();
    assert!(last.0 < top, "{lats:?}");
    // Past the pole the longitude is the opposite meridian's (30° − 180°).
    assert!((last.1 + 150.0).abs() < 1e-6, "{lats:?}");
}

// ---------- [geo] in scenario files ----------

fn with_geo(section: &str) -> String {
    iaca::scenario::PAPER_TOML.replace(
        &iaca::scenario::PAPER_TOML[iaca::scenario::PAPER_TOML.find("[geo]").unwrap()
            ..iaca::scenario::PAPER_TOML.find("[space]").unwrap()],
        section,
    )
}

#[test]
fn the_paper_scenario_has_a_geo_reference() {
    let g = Scenario::paper().geo.unwrap();
    assert_eq!(g, geo(46.55, 7.98, 650.0));
}

#[test]
fn geo_values_are_validated_with_key_value_range_and_place() {
    let cases = [
        (
            "origin_lat_deg",
            "95.0",
            "`geo.origin_lat_deg` = 95.0: must be in [-90.0, 90.0]",
        ),
        (
            "origin_lon_deg",
            "-180.5",
            "`geo.origin_lon_deg` = -180.5: must be in [-180.0, 180.0]",
        ),
        (
            "origin_amsl_m",
            "nan",
            "`geo.origin_amsl_m` = NaN: must be in [-1000.0, 10000.0]",
        ),
    ];
    for (key, bad, want) in cases {
        let mut section = String::from("[geo]\n");
        for (k, v) in [
            ("origin_lat_deg", "1.0"),
            ("origin_lon_deg", "2.0"),
            ("origin_amsl_m", "3.0"),
        ] {
            section += &format!("{k} = {}\n", if k == key { bad } else { v });
        }
        let text = with_geo(&(section + "\n"));
        let err = Scenario::from_toml_str(&text, "g.toml")
            .unwrap_err()
            .to_string();
        let line_no = text.lines().position(|l| l.starts_with(key)).unwrap() + 1;
        assert!(err.starts_with(&format!("g.toml:{line_no}:1: ")), "{err}");
        assert!(err.contains(want), "{err}");
    }
    let unknown = with_geo(
        "[geo]\norigin_lat_deg = 1.0\norigin_lon_deg = 2.0\norigin_amsl_m = 3.0\nzone = 4\n\n",
    );
    let err = Scenario::from_toml_str(&unknown, "g.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("zone"), "{err}");
    let missing = with_geo("[geo]\norigin_lat_deg = 1.0\norigin_lon_deg = 2.0\n\n");
    let err = Scenario::from_toml_str(&missing, "g.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("origin_amsl_m"), "{err}");
}

#[test]
fn geo_is_optional_and_changes_no_result() {
    let without = with_geo("");
    let a = Scenario::from_toml_str(&without, "a.toml").unwrap();
    assert_eq!(a.geo, None);
    let b = Scenario::paper();
    let (wa, wb) = (
        Arc::new(World::new(&a).unwrap()),
        Arc::new(World::new(&b).unwrap()),
    );
    let p = ColonyParams::paper_defaults();
    let ra = plan(&wa, Algorithm::from_str("iaca").unwrap(), &p, 7, None).unwrap();
    let rb = plan(&wb, Algorithm::from_str("iaca").unwrap(), &p, 7, None).unwrap();
    assert_eq!(ra.nodes, rb.nodes);
    assert_eq!(ra.best_per_iteration_km, rb.best_per_iteration_km);
}

#[test]
fn geo_round_trips_through_both_saves() {
    let s = Scenario::paper();
    assert_eq!(
        Scenario::from_toml_str(&s.to_toml_string(), "rt").unwrap(),
        s
    );
    let text = iaca::scenario::PAPER_TOML;
    // Changed: only that value is rewritten, the comments stay.
    let mut t = s.clone();
    t.geo = Some(geo(-12.5, 130.25, 20.0));
    let over = t.to_toml_over(text);
    assert!(
        over.contains("origin_lat_deg = -12.5    # WGS84 latitude"),
        "{over}"
    );
    assert!(over.contains("# Where the map lies on the Earth"), "{over}");
    assert_eq!(Scenario::from_toml_str(&over, "o").unwrap(), t);
    // Removed: the section goes.
    t.geo = None;
    let over = t.to_toml_over(text);
    assert!(!over.contains("origin_lat_deg"), "{over}");
    assert_eq!(Scenario::from_toml_str(&over, "o").unwrap(), t);
    // Added to a file without one.
    let without = with_geo("");
    let mut u = Scenario::from_toml_str(&without, "w").unwrap();
    u.geo = Some(geo(1.0, 2.0, 3.0));
    let over = u.to_toml_over(&without);
    assert!(over.contains("[geo]\norigin_lat_deg = 1.0\n"), "{over}");
    assert!(over.starts_with("# The paper's Section 4 set-up"), "{over}");
    assert_eq!(Scenario::from_toml_str(&over, "o").unwrap(), u);
    // Saved atomically to a file and read back.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("g.toml");
    u.save_over(&path, &without).unwrap();
    assert_eq!(Scenario::load(&path).unwrap(), u);
}

// ---------- the exports ----------

/// The paper scenario's optimum, exported.
fn paper_export() -> (PathExport, World) {
    let s = Scenario::paper();
    let world = World::new(&s).unwrap();
    let w = Arc::new(world.clone());
    let out = plan(
        &w,
        Algorithm::Optimal,
        &ColonyParams::paper_defaults(),
        0,
        None,
    )
    .unwrap();
    let e = PathExport::new(&world, s.geo.unwrap(), &out.nodes, "optimal", "none").unwrap();
    (e, world)
}

fn check_waypoints(got: &[(f64, f64, f64)], e: &PathExport, what: &str) {
    assert_eq!(got.len(), e.waypoints_km.len(), "{what}");
    for (g, w) in got.iter().zip(&e.waypoints_km) {
        assert_close(*g, expected(&e.geo, *w), what);
    }
}

/// A mission item: command, param1–3, position (lat, lon, alt AMSL).
type Item = (u32, [f64; 3], (f64, f64, f64));

/// The mission a flyable track gives, recomputed here from the track's pieces and
/// samples and the grid path: (command, param1–3, position) per item after home.
fn expected_mission(e: &PathExport, end: &str) -> Vec<Item> {
    let t = e.track.as_ref().expect("a track");
    assert!(e.track_problem.is_none(), "{:?}", e.track_problem);
    let (first, last) = (t.samples[0], *t.samples.last().unwrap());
    // The altitude at `s` along the track, between the samples around it.
    let z_at = |s: f64| {
        let k = t.samples.iter().position(|p| p.s_km >= s).unwrap();
        let (a, b) = (t.samples[k.max(1) - 1], t.samples[k.max(1)]);
        a.z_km + (b.z_km - a.z_km) * (s - a.s_km) / (b.s_km - a.s_km)
    };
    let mut out = vec![(
        22,
        [e.scenario.aircraft.max_climb_deg, 0.0, 0.0],
        expected(&e.geo, [first.x_km, first.y_km, first.z_km]),
    )];
    let mut s0 = 0.0;
    for piece in &t.pieces {
        let len = piece.length_km();
        if let iaca::track::Piece::Arc { node, .. } = *piece {
            // The heading change at the node, from the grid path's legs.
            let w = &e.waypoints_km;
            let h = |a: [f64; 3], b: [f64; 3]| (b[1] - a[1]).atan2(b[0] - a[0]);
            let mut dpsi = h(w[node], w[node + 1]) - h(w[node - 1], w[node]);
            dpsi = (dpsi + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            let accept = 1000.0 * t.min_turn_radius_km * (dpsi.abs() / 2.0).tan();
            let z = z_at(s0 + len / 2.0);
            out.push((
                16,
                [0.0, accept, 0.0],
                expected(&e.geo, [w[node][0], w[node][1], z]),
            ));
        }
        s0 += len;
    }
    out.push((
        16,
        [0.0; 3],
        expected(&e.geo, [last.x_km, last.y_km, last.z_km]),
    ));
    let r = 1000.0 * t.min_turn_radius_km;
    out.push(match end {
        "loiter" => (
            17,
            [0.0, 0.0, r],
            expected(&e.geo, [last.x_km, last.y_km, t.goal_altitude_km]),
        ),
        "rtl" => (20, [0.0; 3], (0.0, 0.0, 0.0)),
        "land" => (
            21,
            [0.0; 3],
            expected(&e.geo, [last.x_km, last.y_km, last.terrain_km]),
        ),
        other => panic!("{other}"),
    });
    out
}

/// `got` (command, param1–3, position) against `want`: params to the millimetre.
fn check_mission(got: &[Item], want: &[Item], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: items");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert_eq!(g.0, w.0, "{what}: item {i}'s command");
        for k in 0..3 {
            assert!(
                (g.1[k] - w.1[k]).abs() < 1e-3,
                "{what}: item {i}'s param{}: {} vs {}",
                k + 1,
                g.1[k],
                w.1[k]
            );
        }
        if w.0 == 20 {
            assert_eq!(g.2, (0.0, 0.0, 0.0), "{what}: RTL has no position");
        } else {
            assert_close(g.2, w.2, &format!("{what}: item {i}"));
        }
    }
}

#[test]
fn qgc_waypoints_file() {
    let (e, _) = paper_export();
    let text = e.render(Format::QgcWaypoints);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("QGC WPL 110"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split('\t').collect()).collect();
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), 12, "{r:?}");
        assert_eq!(r[0], i.to_string());
        assert_eq!(r[1], if i == 0 { "1" } else { "0" });
        assert_eq!(
            (r[2], r[7], r[11]),
            ("0", "0", "1"),
            "frame, yaw, autocontinue"
        );
    }
    let num = |s: &str| s.parse::<f64>().unwrap();
    let home = &rows[0];
    assert_eq!(home[3], "16");
    assert_close(
        (num(home[8]), num(home[9]), num(home[10])),
        expected(&e.geo, e.home_km),
        "home",
    );
    let got: Vec<_> = rows[1..]
        .iter()
        .map(|r| {
            (
                r[3].parse().unwrap(),
                [num(r[4]), num(r[5]), num(r[6])],
                (num(r[8]), num(r[9]), num(r[10])),
            )
        })
        .collect();
    check_mission(&got, &expected_mission(&e, "loiter"), "waypoints");
    // Takeoff, a waypoint per turn, the goal and the loiter: far fewer than the nodes.
    let turns = e
        .track
        .as_ref()
        .unwrap()
        .pieces
        .iter()
        .filter(|p| matches!(p, iaca::track::Piece::Arc { .. }))
        .count();
    assert_eq!(got.len(), turns + 3);
    assert!(got.len() < e.waypoints_km.len() / 2, "{} items", got.len());
}

fn plan_items(e: &PathExport) -> Vec<Item> {
    let v: serde_json::Value = serde_json::from_str(&e.render(Format::QgcPlan)).unwrap();
    let f = |v: &serde_json::Value| v.as_f64().unwrap();
    v["mission"]["items"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .map(|(i, it)| {
            assert_eq!(it["type"], "SimpleItem");
            assert_eq!(it["frame"], 0);
            assert_eq!(it["autoContinue"], true);
            assert_eq!(it["doJumpId"], i + 1);
            assert_eq!(it["AltitudeMode"], 2);
            assert!(it["AMSLAltAboveTerrain"].is_null());
            let p = it["params"].as_array().unwrap();
            assert_eq!(p.len(), 7);
            assert!(p[3].is_null(), "yaw unchanged");
            assert_eq!(f(&it["Altitude"]), f(&p[6]));
            (
                u32::try_from(it["command"].as_u64().unwrap()).unwrap(),
                [f(&p[0]), f(&p[1]), f(&p[2])],
                (f(&p[4]), f(&p[5]), f(&p[6])),
            )
        })
        .collect()
}

#[test]
fn qgc_plan_mission_ends() {
    let (e, _) = paper_export();
    for (end, name) in [
        (MissionEnd::Loiter, "loiter"),
        (MissionEnd::Rtl, "rtl"),
        (MissionEnd::Land, "land"),
    ] {
        assert_eq!(end.name(), name);
        let e = e.clone().with_mission_end(end);
        check_mission(&plan_items(&e), &expected_mission(&e, name), name);
    }
}

/// A track that cannot be flown (an aircraft too fast for the grid's legs): the
/// mission is the grid path, one waypoint per node, as without a track.
#[test]
fn an_unflyable_track_gives_the_grid_mission() {
    let mut s = Scenario::paper();
    s.aircraft.airspeed_m_s = 80.0;
    s.aircraft.max_bank_deg = 10.0;
    let world = World::new(&s).unwrap();
    let w = Arc::new(world.clone());
    let out = plan(&w, Algorithm::Optimal, &s.colony, 0, None).unwrap();
    let e = PathExport::new(&world, s.geo.unwrap(), &out.nodes, "optimal", "none").unwrap();
    assert!(
        e.track_problem
            .as_deref()
            .is_some_and(|p| p.contains("fillets")),
        "{:?}",
        e.track_problem
    );
    let items = plan_items(&e);
    assert!(items.iter().all(|i| i.0 == 16 && i.1 == [0.0; 3]));
    let got: Vec<_> = items.iter().map(|i| i.2).collect();
    check_waypoints(&got, &e, "grid plan items");
    let wpl = e.render(Format::QgcWaypoints);
    assert_eq!(wpl.lines().count(), e.waypoints_km.len() + 2);
    // The GeoJSON and the KML still carry the track, marked as not flyable.
    let gj: serde_json::Value = serde_json::from_str(&e.render(Format::GeoJson)).unwrap();
    let track = gj["features"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["properties"]["kind"] == "track")
        .unwrap();
    assert_eq!(track["properties"]["flyable"], false);
    assert_eq!(
        track["properties"]["reason"].as_str(),
        e.track_problem.as_deref()
    );
    assert!(e.render(Format::Kml).contains("<description>not flyable: "));
    assert!(
        wpl.lines()
            .skip(1)
            .all(|l| l.split('\t').nth(3) == Some("16"))
    );
}

#[test]
fn qgc_plan_file() {
    let (e, _) = paper_export();
    let v: serde_json::Value = serde_json::from_str(&e.render(Format::QgcPlan)).unwrap();
    assert_eq!(v["fileType"], "Plan");
    assert_eq!(v["groundStation"], "QGroundControl");
    assert_eq!(v["version"], 1);
    let m = &v["mission"];
    assert_eq!(m["version"], 2);
    assert_eq!(m["vehicleType"], 1);
    assert!(m["firmwareType"].is_u64());
    assert!(m["cruiseSpeed"].as_f64().unwrap() > 0.0);
    assert!(m["hoverSpeed"].as_f64().unwrap() > 0.0);
    let home = m["plannedHomePosition"].as_array().unwrap();
    let f = |v: &serde_json::Value| v.as_f64().unwrap();
    assert_close(
        (f(&home[0]), f(&home[1]), f(&home[2])),
        expected(&e.geo, e.home_km),
        "home",
    );
    check_mission(
        &plan_items(&e),
        &expected_mission(&e, "loiter"),
        "plan items",
    );
    let fence = &v["geoFence"];
    assert_eq!(fence["version"], 2);
    assert!(fence["polygons"].as_array().unwrap().is_empty());
    let circles = fence["circles"].as_array().unwrap();
    assert_eq!(circles.len(), e.scenario.wind_shears.len());
    for (c, w) in circles.iter().zip(&e.scenario.wind_shears) {
        assert_eq!(c["inclusion"], false);
        assert_eq!(c["version"], 1);
        let ctr = c["circle"]["center"].as_array().unwrap();
        let want = expected(&e.geo, [w.center_km[0], w.center_km[1], 0.0]);
        assert!(ground_m((f(&ctr[0]), f(&ctr[1])), (want.0, want.1)) < 1.0);
        assert!((f(&c["circle"]["radius"]) - 1000.0 * w.radius_km).abs() < 1e-9);
    }
    assert_eq!(v["rallyPoints"]["version"], 2);
    assert!(v["rallyPoints"]["points"].as_array().unwrap().is_empty());
}

/// Twice the signed area of a ring in (lon, lat): positive counterclockwise.
fn signed_area(ring: &[Vec<f64>]) -> f64 {
    ring.windows(2)
        .map(|w| w[0][0] * w[1][1] - w[1][0] * w[0][1])
        .sum()
}

#[test]
fn geojson_file() {
    let (e, _) = paper_export();
    let text = e.render(Format::GeoJson);
    let gj = geojson::GeoJson::from_str(&text).unwrap();
    let geojson::GeoJson::FeatureCollection(fc) = gj else {
        panic!("not a FeatureCollection")
    };
    let kind = |f: &geojson::Feature| {
        f.property("kind")
            .and_then(|k| k.as_str())
            .unwrap()
            .to_owned()
    };
    let mut lines = 0;
    let mut tracks = 0;
    let mut polygons = Vec::new();
    let mut peaks = 0;
    let mut ends = Vec::new();
    for f in &fc.features {
        let g = f.geometry.as_ref().unwrap();
        match (&g.value, kind(f).as_str()) {
            (geojson::GeometryValue::LineString { coordinates }, "path") => {
                lines += 1;
                let got: Vec<_> = coordinates.iter().map(|p| (p[1], p[0], p[2])).collect();
                check_waypoints(&got, &e, "geojson path");
            }
            (geojson::GeometryValue::LineString { coordinates }, "track") => {
                tracks += 1;
                let t = e.track.as_ref().unwrap();
                assert_eq!(f.property("flyable"), Some(&serde_json::json!(true)));
                assert!(f.property("reason").is_none());
                let n = f.property("samples").unwrap().as_u64().unwrap();
                assert_eq!(n as usize, t.samples.len());
                assert_eq!(coordinates.len(), t.samples.len());
                let d = f.property("duration_s").unwrap().as_f64().unwrap();
                assert!((d - t.duration_s).abs() < 1e-9);
                for (c, p) in coordinates.iter().zip(&t.samples) {
                    assert_close(
                        (c[1], c[0], c[2]),
                        expected(&e.geo, [p.x_km, p.y_km, p.z_km]),
                        "geojson track",
                    );
                }
            }
            (geojson::GeometryValue::Polygon { coordinates }, "wind_shear") => {
                polygons.push((
                    coordinates.clone(),
                    f.property("top_amsl_m").unwrap().as_f64().unwrap(),
                ));
            }
            (geojson::GeometryValue::Point { coordinates }, "peak") => {
                let p = &e.scenario.peaks[peaks];
                let h = f.property("height_km").unwrap().as_f64().unwrap();
                assert_eq!(h, p.height_km);
                let want = expected(&e.geo, [p.center_km[0], p.center_km[1], p.height_km]);
                assert_close(
                    (coordinates[1], coordinates[0], coordinates[2]),
                    want,
                    "peak",
                );
                peaks += 1;
            }
            (geojson::GeometryValue::Point { coordinates }, k @ ("start" | "goal")) => {
                ends.push((
                    k.to_owned(),
                    (coordinates[1], coordinates[0], coordinates[2]),
                ));
            }
            (v, k) => panic!("unexpected {k}: {v:?}"),
        }
    }
    assert_eq!(lines, 1);
    assert_eq!(tracks, 1);
    assert_eq!(peaks, e.scenario.peaks.len());
    assert_eq!(polygons.len(), e.scenario.wind_shears.len());
    for ((rings, top), w) in polygons.iter().zip(&e.scenario.wind_shears) {
        assert_eq!(rings.len(), 1, "one exterior ring, no holes");
        let ring: Vec<Vec<f64>> = rings[0].iter().map(|p| p.as_slice().to_vec()).collect();
        assert!(ring.len() >= 33, "at least 32 vertices, closed");
        assert_eq!(ring.first(), ring.last(), "closed");
        assert!(
            signed_area(&ring) > 0.0,
            "counterclockwise (RFC 7946 §3.1.6)"
        );
        assert!((top - (650.0 + 1000.0 * w.height_km)).abs() < 1e-9);
        let n = ring.len() - 1;
        for (k, p) in ring[..n].iter().enumerate() {
            // On the circle in the tangent plane, counterclockwise from east.
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            let (x, y) = (
                w.center_km[0] + w.radius_km * a.cos(),
                w.center_km[1] + w.radius_km * a.sin(),
            );
            let c = expected(&e.geo, [x, y, 0.0]);
            let d = ground_m((p[1], p[0]), (c.0, c.1));
            assert!(d < 1.0, "vertex {k}: {d} m off");
        }
    }
    let first = expected(&e.geo, e.waypoints_km[0]);
    let last = expected(&e.geo, *e.waypoints_km.last().unwrap());
    assert_eq!(ends.len(), 2);
    assert_eq!(ends[0].0, "start");
    assert_close(ends[0].1, first, "start");
    assert_eq!(ends[1].0, "goal");
    assert_close(ends[1].1, last, "goal");
}

fn kml_coords(s: &str) -> Vec<(f64, f64, f64)> {
    s.split_whitespace()
        .map(|t| {
            let v: Vec<f64> = t.split(',').map(|x| x.parse().unwrap()).collect();
            (v[1], v[0], v[2])
        })
        .collect()
}

#[test]
fn kml_file() {
    let (e, _) = paper_export();
    let text = e.render(Format::Kml);
    let doc = roxmltree::Document::parse(&text).unwrap();
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "kml");
    assert_eq!(
        root.tag_name().namespace(),
        Some("http://www.opengis.net/kml/2.2")
    );
    fn child<'a, 'i>(n: roxmltree::Node<'a, 'i>, name: &str) -> roxmltree::Node<'a, 'i> {
        n.children()
            .find(|c| c.tag_name().name() == name)
            .unwrap_or_else(|| panic!("no {name}"))
    }
    let text_of = |n: roxmltree::Node<'_, '_>, name: &str| {
        child(n, name).text().unwrap_or("").trim().to_owned()
    };
    let styles: Vec<(String, String)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("Style"))
        .map(|s| {
            let c = s.descendants().find(|n| n.has_tag_name("color")).unwrap();
            (
                s.attribute("id").unwrap().to_owned(),
                c.text().unwrap().to_owned(),
            )
        })
        .collect();
    let style = |id: &str| styles.iter().find(|s| s.0 == id).unwrap().1.clone();
    assert_eq!(style("path"), "ffffdc50", "BEST (80, 220, 255) as aabbggrr");
    assert_eq!(style("start"), "ff6ee628");
    assert_eq!(style("goal"), "ff00c4ff");
    let placemarks: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("Placemark"))
        .collect();
    let line = placemarks
        .iter()
        .find(|p| text_of(**p, "name") == "Path")
        .unwrap();
    assert_eq!(text_of(*line, "styleUrl"), "#path");
    let ls = child(*line, "LineString");
    assert_eq!(text_of(ls, "altitudeMode"), "absolute");
    check_waypoints(&kml_coords(&text_of(ls, "coordinates")), &e, "kml path");
    // The flyable track: a gx:Track with a <when> and a <gx:coord> per sample.
    let gx = "http://www.google.com/kml/ext/2.2";
    let track = e.track.as_ref().unwrap();
    let tp = placemarks
        .iter()
        .find(|p| text_of(**p, "name") == "Track")
        .unwrap();
    assert_eq!(text_of(*tp, "styleUrl"), "#track");
    assert!(text_of(*tp, "description").starts_with("flyable;"));
    let gt = tp
        .children()
        .find(|c| c.tag_name().name() == "Track" && c.tag_name().namespace() == Some(gx))
        .expect("gx:Track");
    assert_eq!(text_of(gt, "altitudeMode"), "absolute");
    let whens: Vec<&str> = gt
        .children()
        .filter(|c| c.has_tag_name("when"))
        .map(|c| c.text().unwrap())
        .collect();
    let gcoords: Vec<&str> = gt
        .children()
        .filter(|c| c.tag_name().name() == "coord" && c.tag_name().namespace() == Some(gx))
        .map(|c| c.text().unwrap())
        .collect();
    assert_eq!(whens.len(), track.samples.len());
    assert_eq!(gcoords.len(), track.samples.len());
    assert!(track.samples.len() > 1000, "dense: {}", track.samples.len());
    for ((w, c), p) in whens.iter().zip(&gcoords).zip(&track.samples) {
        // 2000-01-01Thh:mm:ss.sssZ within the first day (the flight is 74 min).
        let hms = w
            .strip_prefix("2000-01-01T")
            .and_then(|r| r.strip_suffix('Z'))
            .unwrap_or_else(|| panic!("{w}"));
        let f: Vec<f64> = hms.split(':').map(|x| x.parse().unwrap()).collect();
        let t = 3600.0 * f[0] + 60.0 * f[1] + f[2];
        assert!((t - p.t_s).abs() <= 0.0005 + 1e-9, "{w} vs {} s", p.t_s);
        let v: Vec<f64> = c.split(' ').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v.len(), 3, "lon lat alt: {c}");
        assert_close(
            (v[1], v[0], v[2]),
            expected(&e.geo, [p.x_km, p.y_km, p.z_km]),
            "gx:coord",
        );
    }
    let shears: Vec<_> = placemarks
        .iter()
        .filter(|p| text_of(**p, "name").starts_with("Wind shear"))
        .collect();
    assert_eq!(shears.len(), e.scenario.wind_shears.len());
    for (p, w) in shears.iter().zip(&e.scenario.wind_shears) {
        let poly = child(**p, "Polygon");
        assert_eq!(text_of(poly, "extrude"), "1");
        assert_eq!(text_of(poly, "altitudeMode"), "absolute");
        let ring = child(child(poly, "outerBoundaryIs"), "LinearRing");
        let pts = kml_coords(&text_of(ring, "coordinates"));
        assert!(pts.len() >= 33);
        assert_eq!(pts.first(), pts.last());
        let ll: Vec<Vec<f64>> = pts.iter().map(|p| vec![p.1, p.0]).collect();
        assert!(signed_area(&ll) > 0.0, "counterclockwise");
        for q in &pts {
            assert!(
                (q.2 - (650.0 + 1000.0 * w.height_km)).abs() < 1e-3,
                "at the top"
            );
        }
    }
    for (name, w) in [
        ("Start", e.waypoints_km[0]),
        ("Goal", *e.waypoints_km.last().unwrap()),
    ] {
        let p = placemarks
            .iter()
            .find(|p| text_of(**p, "name") == name)
            .unwrap();
        let pt = child(*p, "Point");
        assert_eq!(text_of(pt, "altitudeMode"), "absolute");
        assert_close(
            kml_coords(&text_of(pt, "coordinates"))[0],
            expected(&e.geo, w),
            name,
        );
    }
}

#[test]
fn csv_file() {
    let (e, _) = paper_export();
    let text = e.render(Format::Csv);
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_owned).collect();
    assert_eq!(
        header.join(","),
        "index,x_km,y_km,z_km,lat_deg,lon_deg,alt_amsl_m,leg_km,heading_deg,climb_deg"
    );
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    let f = |r: &csv::StringRecord, i: usize| r[i].parse::<f64>().unwrap();
    let got: Vec<_> = rows.iter().map(|r| (f(r, 4), f(r, 5), f(r, 6))).collect();
    check_waypoints(&got, &e, "csv");
    for (i, (row, w)) in rows.iter().zip(&e.waypoints_km).enumerate() {
        assert_eq!(row[0].parse::<usize>().unwrap(), i);
        for (k, wk) in w.iter().enumerate() {
            assert!((f(row, k + 1) - wk).abs() < 1e-6);
        }
        if i == 0 {
            assert_eq!((f(row, 7), &row[8], &row[9]), (0.0, "", ""));
        } else {
            let p = e.waypoints_km[i - 1];
            let (dx, dy) = (w[0] - p[0], w[1] - p[1]);
            assert!((f(row, 7) - dx.hypot(dy)).abs() < 1e-6);
            let heading = f(row, 8);
            assert!((0.0..360.0).contains(&heading));
            // Heading clockwise from north: east is 90°.
            let back = (
                heading.to_radians().sin() * dx.hypot(dy),
                heading.to_radians().cos() * dx.hypot(dy),
            );
            assert!(
                (back.0 - dx).abs() < 1e-5 && (back.1 - dy).abs() < 1e-5,
                "{heading}"
            );
            let climb = f(row, 9);
            assert!((climb - (w[2] - p[2]).atan2(dx.hypot(dy)).to_degrees()).abs() < 1e-5);
        }
    }
}

#[test]
fn a_path_over_the_antimeridian_exports_wrapped_longitudes() {
    let mut s = Scenario::paper();
    s.geo = Some(geo(-16.5, 179.7, 0.0)); // Fiji: the map spans 179.7° E → 179.4° W
    let world = World::new(&s).unwrap();
    let w = Arc::new(world.clone());
    let out = plan(&w, Algorithm::Optimal, &s.colony, 0, None).unwrap();
    let e = PathExport::new(&world, s.geo.unwrap(), &out.nodes, "optimal", "none").unwrap();
    let text = e.render(Format::Csv);
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let got: Vec<_> = r
        .records()
        .map(|r| {
            let r = r.unwrap();
            (
                r[4].parse().unwrap(),
                r[5].parse().unwrap(),
                r[6].parse().unwrap(),
            )
        })
        .collect();
    check_waypoints(&got, &e, "antimeridian csv");
    assert!(
        got.iter().any(|p: &(f64, f64, f64)| p.1 < -179.0),
        "crosses"
    );
    assert!(got.iter().any(|p| p.1 > 179.0), "crosses");
}

#[test]
fn a_failed_write_leaves_nothing_and_says_why() {
    let (e, _) = paper_export();
    let dir = tempfile::tempdir().unwrap();
    // The target is a directory: the rename fails after the temporary file was written.
    let target = dir.path().join("taken.kml");
    std::fs::create_dir(&target).unwrap();
    std::fs::write(target.join("inside"), "x").unwrap();
    let err = e.write(&target).unwrap_err();
    assert!(matches!(err, ExportError::Write { .. }), "{err}");
    assert!(
        err.to_string()
            .contains("taken.kml: cannot write the export"),
        "{err}"
    );
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|d| d.unwrap().file_name())
        .collect();
    assert_eq!(names, ["taken.kml"], "no temporary file left");
    // A missing folder.
    let err = e.write(&dir.path().join("no/such/dir/p.csv")).unwrap_err();
    assert!(err.to_string().contains("cannot write the export"), "{err}");
    // An unknown extension.
    let err = e.write(&dir.path().join("p.gpx")).unwrap_err().to_string();
    assert!(
        err.contains(".plan, .waypoints, .geojson, .kml, .csv"),
        "{err}"
    );
    // A good write replaces the file whole, with no backup.
    let ok = dir.path().join("p.csv");
    std::fs::write(&ok, "old").unwrap();
    assert_eq!(e.write(&ok).unwrap(), Format::Csv);
    assert!(std::fs::read_to_string(&ok).unwrap().starts_with("index,"));
    assert!(!dir.path().join("p.csv.bak").exists());
}

#[test]
fn no_path_is_an_error() {
    let s = Scenario::paper();
    let world = World::new(&s).unwrap();
    let err = PathExport::new(
        &world,
        s.geo.unwrap(),
        &[],
        "iaca",
        "no ant reached the goal",
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "no path to export: no ant reached the goal"
    );
    assert!(matches!(
        PathExport::geo_of(
            &iaca::Scenario::from_toml_str(&with_geo(""), "x").unwrap(),
            None
        ),
        Err(ExportError::NoGeo)
    ));
}

// ---------- the command line ----------

fn write_scenario(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|d| d.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn cli_exports_every_format_held_to_the_json_waypoints() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = iaca()
        .args(["plan", "scenarios/paper.toml", "--seed", "3", "--json"])
        .arg(d.join("plan.json"))
        .args(Format::ALL.iter().flat_map(|f| {
            [
                "--export".to_owned(),
                d.join(format!("p.{}", f.extension())).display().to_string(),
            ]
        }))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("exported   ") && stdout.contains("p.kml (KML"),
        "{stdout}"
    );
    let rec: iaca::plan::PlanRecord =
        serde_json::from_str(&std::fs::read_to_string(d.join("plan.json")).unwrap()).unwrap();
    let g = Scenario::paper().geo.unwrap();
    let want: Vec<_> = rec.waypoints_km.iter().map(|&w| expected(&g, w)).collect();
    // CSV and WPL, read back here; the other formats have their own tests above.
    let csv_text = std::fs::read_to_string(d.join("p.csv")).unwrap();
    let mut r = csv::Reader::from_reader(csv_text.as_bytes());
    for (row, w) in r.records().zip(&want) {
        let row = row.unwrap();
        assert_close(
            (
                row[4].parse().unwrap(),
                row[5].parse().unwrap(),
                row[6].parse().unwrap(),
            ),
            *w,
            "cli csv",
        );
    }
    // The mission flies the track: takeoff over the start, a waypoint per turn at its
    // node, the goal, the loiter over it (the file's own tests check every item).
    let wpl = std::fs::read_to_string(d.join("p.waypoints")).unwrap();
    let rows: Vec<Vec<f64>> = wpl
        .lines()
        .skip(2)
        .map(|l| l.split('\t').map(|x| x.parse().unwrap()).collect())
        .collect();
    let (first, goal, end) = (&rows[0], &rows[rows.len() - 2], &rows[rows.len() - 1]);
    assert_eq!((first[3], goal[3], end[3]), (22.0, 16.0, 17.0));
    let ground = |r: &Vec<f64>, w: &(f64, f64, f64)| ground_m((r[8], r[9]), (w.0, w.1));
    assert!(ground(first, &want[0]) < 1.0 && ground(goal, want.last().unwrap()) < 1.0);
    for r in &rows[1..rows.len() - 2] {
        assert!(
            want.iter().any(|w| ground(r, w) < 1.0),
            "a turn at a node: {r:?}"
        );
    }
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("p.plan")).unwrap()).unwrap();
    assert_eq!(
        plan["mission"]["items"].as_array().unwrap().len(),
        rows.len()
    );
    assert!(
        geojson::GeoJson::from_str(&std::fs::read_to_string(d.join("p.geojson")).unwrap()).is_ok()
    );
    assert!(roxmltree::Document::parse(&std::fs::read_to_string(d.join("p.kml")).unwrap()).is_ok());
}

#[test]
fn cli_origin_supplies_and_overrides_the_reference() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let s = write_scenario(d, "nogeo.toml", &with_geo(""));
    let out = iaca()
        .args([
            "plan",
            "--algorithm",
            "optimal",
            "--origin",
            "-16.5,179.7,12",
        ])
        .arg(&s)
        .arg("--export")
        .arg(d.join("p.csv"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(d.join("p.csv")).unwrap();
    let first: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    let g = geo(-16.5, 179.7, 12.0);
    let z: f64 = first[3].parse().unwrap();
    let want = expected(
        &g,
        [first[1].parse().unwrap(), first[2].parse().unwrap(), z],
    );
    assert_close(
        (
            first[4].parse().unwrap(),
            first[5].parse().unwrap(),
            first[6].parse().unwrap(),
        ),
        want,
        "origin",
    );
    // Without AMSL the scenario's is kept: paper's 650 m.
    let out = iaca()
        .args([
            "plan",
            "scenarios/paper.toml",
            "--algorithm",
            "optimal",
            "--origin",
            "0,0",
            "--export",
        ])
        .arg(d.join("q.csv"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = std::fs::read_to_string(d.join("q.csv")).unwrap();
    let row: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    let z: f64 = row[3].parse().unwrap();
    let alt: f64 = row[6].parse().unwrap();
    assert!((alt - (650.0 + 1000.0 * z)).abs() < 1e-2, "{alt}");
}

#[test]
fn cli_bad_input_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let nogeo = write_scenario(d, "nogeo.toml", &with_geo(""));
    let run = |args: &[&str], path: &Path| {
        let out = iaca().arg("plan").args(args).arg(path).output().unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let export = d.join("out.plan");
    let e = export.to_str().unwrap();
    // No geo reference anywhere.
    let (code, err) = run(&["--export", e], &nogeo);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("[geo]") && err.contains("--origin LAT,LON[,AMSL_M]"),
        "{err}"
    );
    // --origin out of range.
    let (code, err) = run(&["--origin", "12,200", "--export", e], &nogeo);
    assert_eq!(code, Some(1));
    assert!(
        err.contains("--origin 12,200: longitude 200.0 must be in [-180.0, 180.0]"),
        "{err}"
    );
    // An unknown extension, even next to a good one.
    let gpx = d.join("out.gpx");
    let (code, err) = run(
        &["--export", e, "--export", gpx.to_str().unwrap()],
        Path::new("scenarios/paper.toml"),
    );
    assert_eq!(code, Some(1));
    assert!(
        err.contains("unknown export format")
            && err.contains(".plan, .waypoints, .geojson, .kml, .csv"),
        "{err}"
    );
    // No path: the range is too short to reach the goal.
    let short = write_scenario(
        d,
        "short.toml",
        &iaca::scenario::PAPER_TOML.replace("max_range_km = 250.0", "max_range_km = 60.0"),
    );
    let (code, err) = run(&["--algorithm", "optimal", "--export", e], &short);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("no path to export: no feasible path exists"),
        "{err}"
    );
    let (code, err) = run(&["--iterations", "1", "--ants", "1", "--export", e], &short);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("no ant of iaca (seed 1) reached the goal in 1 iterations"),
        "{err}"
    );
    assert_eq!(files_in(d), ["nogeo.toml", "short.toml"], "nothing written");
}

#[test]
fn the_shipped_exports_are_up_to_date() {
    // The command docs/guide.md gives (debug build here), into a temporary folder.
    let dir = tempfile::tempdir().unwrap();
    let mut cmd = iaca();
    cmd.args(["plan", "scenarios/paper.toml", "--algorithm", "optimal"]);
    for f in Format::ALL {
        cmd.arg("--export")
            .arg(dir.path().join(format!("paper.{}", f.extension())));
    }
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in Format::ALL {
        let name = format!("paper.{}", f.extension());
        let fresh = std::fs::read_to_string(dir.path().join(&name)).unwrap();
        let shipped = std::fs::read_to_string(Path::new("assets/exports").join(&name))
            .unwrap_or_else(|e| panic!("assets/exports/{name}: {e}"));
        assert!(
            fresh == shipped,
            "assets/exports/{name} is stale: regenerate it with the command in docs/guide.md's Exports section"
        );
    }
}

#[test]
fn a_path_over_a_pole_exports_the_stated_positions() {
    let mut s = Scenario::paper();
    // 89.7° N: the pole is ~33 km north of the origin, inside the 100 km map.
    s.geo = Some(geo(89.7, -40.0, 0.0));
    let world = World::new(&s).unwrap();
    let w = Arc::new(world.clone());
    let out = plan(&w, Algorithm::Optimal, &s.colony, 0, None).unwrap();
    let e = PathExport::new(&world, s.geo.unwrap(), &out.nodes, "optimal", "none").unwrap();
    let doc_text = e.render(Format::Kml);
    let doc = roxmltree::Document::parse(&doc_text).unwrap();
    let coords = doc
        .descendants()
        .find(|n| n.has_tag_name("LineString"))
        .and_then(|l| l.descendants().find(|n| n.has_tag_name("coordinates")))
        .and_then(|c| c.text())
        .unwrap();
    let got = kml_coords(coords);
    check_waypoints(&got, &e, "pole kml");
    // It passes the pole: the longitudes swing through 180°, the latitudes rise and fall.
    let lon_span = got.iter().map(|p| p.1).fold(f64::MIN, f64::max)
        - got.iter().map(|p| p.1).fold(f64::MAX, f64::min);
    assert!(lon_span > 90.0, "{lon_span}");
    let top = got.iter().map(|p| p.0).fold(f64::MIN, f64::max);
    assert!(top > 89.9 && got.last().unwrap().0 < top, "{got:?}");
}

#[test]
fn check_shows_the_geo_reference() {
    let out = iaca()
        .args(["check", "scenarios/paper.toml"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains(
            "geo        x = 0, y = 0 at 46.55°, 7.98° (WGS84), z = 0 at 650 m above mean sea level"
        ),
        "{stdout}"
    );
}

/// Within 1000 km of the origin the conversion agrees with the independent one to
/// 1e-9°; farther out the tangent plane's points rise above the ellipsoid and
/// `map_3d`'s one-step geodetic inversion drifts (docs/guide.md gives the measured
/// drift; `-- --ignored --nocapture` prints it).
#[test]
fn conversion_is_exact_within_1000_km() {
    for (d, tol) in [(250.0, 1e-12), (1000.0, 1e-9)] {
        let worst = worst_latitude_error_deg(d);
        assert!(worst < tol, "{d} km: {worst:e}°");
    }
}

#[test]
#[ignore = "a measurement for docs/guide.md"]
fn conversion_drift_far_from_the_origin() {
    for d in [250.0, 1000.0, 2000.0, 5000.0, 10000.0, 20000.0] {
        println!(
            "{d} km: worst latitude difference {:e}°",
            worst_latitude_error_deg(d)
        );
    }
}

/// The largest latitude difference from the independent conversion over a few
/// origins and points `d` km away.
fn worst_latitude_error_deg(d: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for (lat0, lon0) in [
        (46.55, 7.98),
        (0.0, 0.0),
        (-45.0, -120.0),
        (60.0, 179.99),
        (89.99, 0.0),
    ] {
        let g = geo(lat0, lon0, 0.0);
        for (x, y) in [(d, 0.0), (0.0, d), (-d, d), (d * 0.7, -d * 0.7)] {
            let got = g.to_geo([x, y, 0.0]);
            let want = expected(&g, [x, y, 0.0]);
            worst = worst.max((got.lat_deg - want.0).abs());
        }
    }
    worst
}

/// A scenario name with characters XML 1.0 forbids (C0 controls), an escape
/// sequence, markup and quotes: every format is still well-formed and parses with
/// an independent reader; KML shows each forbidden character as U+FFFD, the JSON
/// formats keep the name exactly (JSON escapes them).
#[test]
fn hostile_names_give_well_formed_files_in_every_format() {
    let (mut e, _) = paper_export();
    let name = "bad\u{1}name \u{1b}[2J<&>\"' \u{7}\u{FFFE}end\nline";
    e.scenario.name = name.to_owned();
    let kml = e.render(Format::Kml);
    let doc = roxmltree::Document::parse(&kml).expect("well-formed KML");
    let shown = doc
        .descendants()
        .find(|n| n.has_tag_name("name"))
        .and_then(|n| n.text())
        .expect("the document's name")
        .to_owned();
    assert_eq!(
        shown,
        format!(
            "bad\u{FFFD}name \u{FFFD}[2J<&>\"' \u{FFFD}\u{FFFD}end\nline ({})",
            e.planner
        )
    );
    let plan: serde_json::Value =
        serde_json::from_str(&e.render(Format::QgcPlan)).expect("valid .plan JSON");
    assert!(plan.is_object());
    let gj: serde_json::Value =
        serde_json::from_str(&e.render(Format::GeoJson)).expect("valid GeoJSON");
    assert_eq!(
        gj["features"][0]["properties"]["scenario"], name,
        "GeoJSON keeps the name"
    );
    geojson::GeoJson::from_str(&e.render(Format::GeoJson)).expect("GeoJSON");
    let csv_text = e.render(Format::Csv);
    let rows = csv::Reader::from_reader(csv_text.as_bytes())
        .records()
        .collect::<Result<Vec<_>, _>>()
        .expect("CSV");
    assert_eq!(rows.len(), e.waypoints_km.len());
    assert!(e.render(Format::QgcWaypoints).starts_with("QGC WPL 110\n"));
}

/// The real clients read what we write: GDAL (`ogrinfo`) opens the GeoJSON and the
/// KML, hostile name included, and pymavlink loads the `.waypoints` mission with
/// every waypoint. Without the tools: SKIPPED, or a failure under `CI=true` naming
/// the packages (`gdal-bin`; `pip install pymavlink`).
#[test]
fn gdal_and_pymavlink_read_the_exports() {
    let ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    let have = |cmd: &str, args: &[&str]| {
        std::process::Command::new(cmd)
            .args(args)
            .output()
            .is_ok_and(|o| o.status.success())
    };
    let gdal = have("ogrinfo", &["--version"]);
    let mavlink = have("python3", &["-c", "import pymavlink.mavwp"]);
    if !(gdal && mavlink) {
        let msg = "needs GDAL's ogrinfo (Debian: apt-get install gdal-bin) and pymavlink \
                   (pip install pymavlink)";
        assert!(!ci, "CI=true: {msg}");
        eprintln!("SKIPPED: {msg}");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (mut e, _) = paper_export();
    e.scenario.name = "bad\u{1}name <&> \"quoted\"".into();
    for (format, ext) in [(Format::GeoJson, "geojson"), (Format::Kml, "kml")] {
        let path = dir.path().join(format!("p.{ext}"));
        std::fs::write(&path, e.render(format)).unwrap();
        let o = std::process::Command::new("ogrinfo")
            .args(["-ro", "-al", "-so"])
            .arg(&path)
            .output()
            .unwrap();
        let out = String::from_utf8_lossy(&o.stdout);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success() && !err.contains("ERROR"), "{ext}: {err}");
        assert!(out.contains("Feature Count"), "{ext}: {out}");
    }
    // GDAL reads the gx:Track as a LineString of every sample, timed from the epoch.
    let o = std::process::Command::new("ogrinfo")
        .args(["-ro", "-al", "-geom=SUMMARY", "-where", "Name='Track'"])
        .arg(dir.path().join("p.kml"))
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    let n = e.track.as_ref().unwrap().samples.len();
    assert!(out.contains(&format!("LINESTRING : {n} points")), "{out}");
    assert!(
        out.contains("begin (DateTime) = 2000/01/01 00:00:00"),
        "{out}"
    );
    assert!(out.contains("end (DateTime) = 2000/01/01 01:14:"), "{out}");
    // GDAL's GeoJSON reader sees the track feature, a LineString of every sample.
    let o = std::process::Command::new("ogrinfo")
        .args(["-ro", "-al", "-geom=SUMMARY", "-where", "kind='track'"])
        .arg(dir.path().join("p.geojson"))
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains(&format!("LINESTRING Z : {n} points"))
            || out.contains(&format!("LINESTRING : {n} points")),
        "{out}"
    );
    let wp = dir.path().join("p.waypoints");
    std::fs::write(&wp, e.render(Format::QgcWaypoints)).unwrap();
    let o = std::process::Command::new("python3")
        .args([
            "-c",
            "import sys; from pymavlink import mavwp; w = mavwp.MAVWPLoader(); \
             print(w.load(sys.argv[1]))",
        ])
        .arg(&wp)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = e.render(Format::QgcWaypoints).lines().count() - 1;
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        rows.to_string(),
        "pymavlink loads every item"
    );
}

/// pymavlink, a real MAVLink client, loads the `.waypoints` mission flown from the
/// paper optimum's track: its own constants name the commands (takeoff, a waypoint
/// per turn, the goal, the loiter), and each turn's acceptance radius is the fillet's
/// tangent length R·tan(|Δψ|/2), Δψ recomputed here from the grid path. Without
/// pymavlink: SKIPPED, or a failure under `CI=true`.
#[test]
fn pymavlink_reads_the_mission_flown_from_the_track() {
    let ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    let ok = std::process::Command::new("python3")
        .args(["-c", "import pymavlink.mavwp"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        let msg = "needs pymavlink (pip install pymavlink)";
        assert!(!ci, "CI=true: {msg}");
        eprintln!("SKIPPED: {msg}");
        return;
    }
    let (e, _) = paper_export();
    let dir = tempfile::tempdir().unwrap();
    for end in ["loiter", "rtl", "land"] {
        let e = e.clone().with_mission_end(match end {
            "loiter" => MissionEnd::Loiter,
            "rtl" => MissionEnd::Rtl,
            _ => MissionEnd::Land,
        });
        let wp = dir.path().join(format!("{end}.waypoints"));
        std::fs::write(&wp, e.render(Format::QgcWaypoints)).unwrap();
        let script = "import sys, json\n\
from pymavlink import mavwp, mavutil\n\
m = mavutil.mavlink\n\
w = mavwp.MAVWPLoader()\n\
n = w.load(sys.argv[1])\n\
items = [[p.command, p.param1, p.param2, p.param3, p.x, p.y, p.z] for p in (w.wp(i) for i in range(n))]\n\
print(json.dumps({'ids': {'takeoff': m.MAV_CMD_NAV_TAKEOFF, 'waypoint': m.MAV_CMD_NAV_WAYPOINT, \
'loiter': m.MAV_CMD_NAV_LOITER_UNLIM, 'rtl': m.MAV_CMD_NAV_RETURN_TO_LAUNCH, \
'land': m.MAV_CMD_NAV_LAND}, 'items': items}))\n";
        let o = std::process::Command::new("python3")
            .args(["-c", script])
            .arg(&wp)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let id = |k: &str| u32::try_from(v["ids"][k].as_u64().unwrap()).unwrap();
        let f = |x: &serde_json::Value| x.as_f64().unwrap();
        let items = v["items"].as_array().unwrap();
        // Item 0 is the home position.
        let got: Vec<_> = items[1..]
            .iter()
            .map(|it| {
                (
                    u32::try_from(it[0].as_u64().unwrap()).unwrap(),
                    [f(&it[1]), f(&it[2]), f(&it[3])],
                    (f(&it[4]), f(&it[5]), f(&it[6])),
                )
            })
            .collect();
        let mut want = expected_mission(&e, end);
        // Our expectation's numbers against pymavlink's constants.
        let cmds: Vec<u32> = want.iter().map(|w| w.0).collect();
        let mut named = vec![id("takeoff")];
        named.extend(std::iter::repeat_n(id("waypoint"), want.len() - 2));
        named.push(id(end));
        assert_eq!(cmds, named, "{end}: command ids");
        for (w, n) in want.iter_mut().zip(&named) {
            w.0 = *n;
        }
        check_mission(&got, &want, &format!("pymavlink {end}"));
        // Takeoff + one per turn + goal + end: far fewer than the 46 grid nodes.
        assert_eq!(e.waypoints_km.len(), 46);
        assert!(got.len() <= 12, "{end}: {} items", got.len());
        assert!(got[1..got.len() - 2].iter().all(|g| g.1[1] > 0.0));
    }
}

/// `--mission-end` picks the last item, clap refuses other values, and a path whose
/// track cannot be flown is exported as the grid mission with a warning naming why.
#[test]
fn cli_mission_end_and_the_unflyable_warning() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let last_command = |path: &Path| {
        let text = std::fs::read_to_string(path).unwrap();
        text.lines()
            .last()
            .unwrap()
            .split('\t')
            .nth(3)
            .unwrap()
            .to_owned()
    };
    for (end, cmd) in [("loiter", "17"), ("rtl", "20"), ("land", "21")] {
        let wp = d.join(format!("{end}.waypoints"));
        let plan_file = d.join(format!("{end}.plan"));
        let out = iaca()
            .args([
                "plan",
                "scenarios/paper.toml",
                "-a",
                "optimal",
                "--mission-end",
                end,
            ])
            .arg("--export")
            .arg(&wp)
            .arg("--export")
            .arg(&plan_file)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
        assert_eq!(last_command(&wp), cmd, "{end}");
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&plan_file).unwrap()).unwrap();
        let items = v["mission"]["items"].as_array().unwrap();
        assert_eq!(items.last().unwrap()["command"].to_string(), cmd, "{end}");
        assert_eq!(items[0]["command"], 22);
    }
    let out = iaca()
        .args([
            "plan",
            "scenarios/paper.toml",
            "--mission-end",
            "circle",
            "--export",
        ])
        .arg(d.join("x.waypoints"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("possible values: loiter, rtl, land"), "{err}");
    assert!(!d.join("x.waypoints").exists());
    // Too fast for the grid's legs: R = 80² / (g · tan 10°) ≈ 3.7 km.
    let text = std::fs::read_to_string("scenarios/paper.toml")
        .unwrap()
        .replace(
            "max_range_km = 250.0",
            "max_range_km = 250.0\nairspeed_m_s = 80.0\nmax_bank_deg = 10.0",
        );
    let sc = write_scenario(d, "fast.toml", &text);
    let wp = d.join("fast.waypoints");
    let out = iaca()
        .args(["plan", "-a", "optimal"])
        .arg(&sc)
        .arg("--export")
        .arg(&wp)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning: the track of the path cannot be flown (")
            && err.contains("fillets")
            && err.contains("the mission follows the grid path"),
        "{err}"
    );
    let wpl = std::fs::read_to_string(&wp).unwrap();
    assert!(
        wpl.lines()
            .skip(1)
            .all(|l| l.split('\t').nth(3) == Some("16"))
    );
    // Fast enough for R = 60² / (g · tan 20°) ≈ 1009 m, still flyable: the turns' 418 m
    // acceptance radii are more than ArduPilot stores, and the command says so.
    let text = std::fs::read_to_string("scenarios/paper.toml")
        .unwrap()
        .replace(
            "max_range_km = 250.0",
            "max_range_km = 250.0\nairspeed_m_s = 60.0\nmax_bank_deg = 20.0",
        );
    let wide = write_scenario(d, "wide.toml", &text);
    let out = iaca()
        .args(["plan", "-a", "optimal"])
        .arg(&wide)
        .arg("--export")
        .arg(d.join("wide.waypoints"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("acceptance radii up to 418 m")
            && err.contains("minimum turn radius 1009 m")
            && err.contains("than the 255 m ArduPilot can store")
            && !err.contains("cannot be flown"),
        "{err}"
    );
    // A GeoJSON alone is no mission: no warning.
    let out = iaca()
        .args(["plan", "-a", "optimal"])
        .arg(&sc)
        .arg("--export")
        .arg(d.join("fast.geojson"))
        .output()
        .unwrap();
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
}
