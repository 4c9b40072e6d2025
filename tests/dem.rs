//! Scenarios over a DEM (`[terrain] dem`) as processes: `check` describes the DEM,
//! `plan` plans over it and `check --plan` accepts the plan, `render` draws it, and
//! every bad input is an error naming the file and the reason, with exit status 1.

use std::path::{Path, PathBuf};

mod common;
use common::{iaca, run_or_skip, scenario};

struct Run {
    code: i32,
    out: String,
    err: String,
}

fn run_in(dir: &Path, args: &[&str]) -> Run {
    let o = iaca().current_dir(dir).args(args).output().expect("run");
    let r = Run {
        code: o.status.code().unwrap_or(-1),
        out: String::from_utf8_lossy(&o.stdout).into_owned(),
        err: String::from_utf8_lossy(&o.stderr).into_owned(),
    };
    assert!(!r.err.contains("panicked"), "{}", r.err);
    r
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("crates/engine/tests/data/dem")
        .join(name)
}

/// A scenario over the fixture grid (37 × 29 samples of 0.0025° from 46.5° N, 7.9° E)
/// written into `dir` as `s.toml`, `terrain` the `[terrain]` table's body.
fn write_scenario(dir: &Path, terrain: &str, extent_km: f64) -> PathBuf {
    let text = format!(
        "name = \"over a DEM\"\n\n[geo]\norigin_lat_deg = 46.505\norigin_lon_deg = 7.905\n\
         origin_amsl_m = 500.0\n\n[terrain]\n{terrain}\n\n[space]\nextent_km = [{extent_km}, {extent_km}]\n\
         ceiling_km = 1.0\ngrid = [24, 24]\n\n[mission]\nstart_km = [0.5, 0.5]\ngoal_km = [5.0, 5.5]\n\n\
         [aircraft]\nclearance_km = 0.1\nmax_turn_deg = 45.0\nmax_climb_deg = 30.0\nmax_dive_deg = 30.0\n\
         max_range_km = 60.0\n"
    );
    let path = dir.join("s.toml");
    std::fs::write(&path, text).expect("written");
    path
}

#[test]
fn check_describes_the_shipped_dem() {
    let valley = scenario("dem/valley");
    // From another directory: the DEM is found beside the scenario.
    let r = run_in(Path::new("/"), &["check", &valley]);
    assert_eq!(r.code, 0, "{}", r.err);
    for want in [
        "terrain    DEM valley.tif (GeoTIFF, i16 samples, tiles, Deflate, PixelIsArea): 241 × 241 samples of 3″ × 3″",
        "the grid covers 46.50",
        "(218 × 226 samples), heights 421 to 2735 m",
        "optimum    12.11 km",
    ] {
        assert!(r.out.contains(want), "lacks `{want}`:\n{}", r.out);
    }
}

#[test]
fn a_plan_over_the_dem_checks_and_exports() {
    let dir = tempfile::tempdir().expect("dir");
    let valley = scenario("dem/valley");
    let plan = dir.path().join("plan.json");
    let geojson = dir.path().join("path.geojson");
    let r = run_in(
        dir.path(),
        &[
            "plan",
            &valley,
            "-a",
            "optimal",
            "--json",
            plan.to_str().expect("utf-8"),
            "--export",
            geojson.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(r.code, 0, "{}", r.err);
    assert!(r.out.contains("12.11 km"), "{}", r.out);
    let r = run_in(
        dir.path(),
        &["check", &valley, "--plan", plan.to_str().expect("utf-8")],
    );
    assert_eq!(r.code, 0, "{}{}", r.out, r.err);
    // The exported waypoints fly above the DEM's ground (z = 0 at 400 m AMSL; the
    // valley floor is above 420 m): every altitude is above 570 m.
    let g: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&geojson).expect("export")).expect("json");
    let line = g["features"]
        .as_array()
        .expect("features")
        .iter()
        .find(|f| f["geometry"]["type"] == "LineString")
        .expect("the path");
    let coords = line["geometry"]["coordinates"].as_array().expect("coords");
    assert!(coords.len() > 10);
    for c in coords {
        assert!(c[2].as_f64().expect("altitude") > 570.0, "{c}");
    }
    // Another origin would move the path off the ground it was planned over.
    let r = run_in(
        dir.path(),
        &[
            "plan",
            &valley,
            "--export",
            geojson.to_str().expect("utf-8"),
            "--origin",
            "40,7",
        ],
    );
    assert_eq!(r.code, 1);
    assert!(
        r.err
            .contains("--origin cannot move a scenario whose ground comes from a DEM"),
        "{}",
        r.err
    );
}

#[test]
fn render_draws_the_dem() {
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("v.png");
    if !run_or_skip(&[
        "render",
        &scenario("dem/valley"),
        "--out",
        out.to_str().expect("utf-8"),
        "--size",
        "320x200",
        "--iterations",
        "2",
    ]) {
        return;
    }
    assert!(std::fs::metadata(&out).expect("png").len() > 1000);
}

#[test]
fn check_says_when_voids_were_filled() {
    let dir = tempfile::tempdir().expect("dir");
    std::fs::copy(fixture("i16_voids.tif"), dir.path().join("v.tif")).expect("copy");
    let s = write_scenario(dir.path(), "dem = \"v.tif\"\ndem_fill = \"nearest\"", 6.0);
    let r = run_in(Path::new("/"), &["check", s.to_str().expect("utf-8")]);
    assert_eq!(r.code, 0, "{}", r.err);
    assert!(
        r.out.contains("3 void samples in the file filled with the nearest valid sample (dem_fill = \"nearest\")"),
        "{}",
        r.out
    );
}

/// Each bad input: exit 1, and the message names the scenario, the DEM file and why.
#[test]
fn bad_dems_are_errors_with_the_file_and_the_reason() {
    let dir = tempfile::tempdir().expect("dir");
    let d = dir.path();
    std::fs::copy(fixture("i16_voids.tif"), d.join("v.tif")).expect("copy");
    std::fs::copy(fixture("utm.tif"), d.join("utm.tif")).expect("copy");
    std::fs::copy(fixture("i16_strips_none.tif"), d.join("g.tif")).expect("copy");
    std::fs::write(d.join("N46E007.hgt"), vec![0u8; 2 * 1201 * 1200]).expect("short tile");
    std::fs::write(d.join("junk.tif"), b"II*\0 not really").expect("junk");
    let cases: [(&str, f64, &[&str]); 6] = [
        (
            "dem = \"gone.tif\"",
            6.0,
            &["gone.tif", "cannot read the DEM"],
        ),
        (
            "dem = \"utm.tif\"",
            6.0,
            &[
                "utm.tif",
                "EPSG:32632",
                "gdalwarp -t_srs EPSG:4326 in.tif out.tif",
            ],
        ),
        (
            "dem = \"N46E007.hgt\"",
            6.0,
            &["N46E007.hgt", "is not an SRTM .hgt tile", "2882400 bytes"],
        ),
        (
            "dem = \"junk.tif\"",
            6.0,
            &["junk.tif", "not a usable GeoTIFF"],
        ),
        (
            "dem = \"v.tif\"",
            6.0,
            &[
                "v.tif",
                "has 1 void sample",
                "column 30, row 20",
                "dem_fill = \"nearest\"",
            ],
        ),
        (
            "dem = \"g.tif\"",
            9.0,
            &["g.tif", "lies outside the DEM", "beyond its"],
        ),
    ];
    for (terrain, extent, wants) in cases {
        let s = write_scenario(d, terrain, extent);
        for cmd in ["check", "plan"] {
            let r = run_in(Path::new("/"), &[cmd, s.to_str().expect("utf-8")]);
            assert_eq!(r.code, 1, "{cmd} {terrain}: {}{}", r.out, r.err);
            assert!(r.err.starts_with("error: "), "{}", r.err);
            assert!(
                r.err.contains("s.toml:9:1: `terrain.dem`"),
                "{terrain}: {}",
                r.err
            );
            for w in wants {
                assert!(r.err.contains(w), "{terrain}: lacks `{w}`: {}", r.err);
            }
        }
    }
}
