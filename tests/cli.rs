//! The `iaca` binary as a process: `plan`, `compare`, `check`, and bad input.

use predicates::prelude::*;
use serde_json::Value;

mod common;
use common::{iaca, run_or_skip, scenario};

fn json_of(args: &[&str]) -> Value {
    let out = iaca().args(args).output().expect("run");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

#[test]
fn plan_json_has_the_documented_schema() {
    let paper = scenario("paper");
    let j = json_of(&["plan", &paper, "--seed", "3", "--json", "-"]);
    assert_eq!(j["scenario"], "paper");
    assert_eq!(j["algorithm"], "iaca");
    assert_eq!(j["seed"], 3);
    assert_eq!(j["found"], true);
    let nodes = j["nodes"].as_array().expect("nodes");
    assert_eq!(nodes.first(), Some(&serde_json::json!([0, 10])));
    assert_eq!(nodes.last(), Some(&serde_json::json!([40, 40])));
    let wp = j["waypoints_km"].as_array().expect("waypoints");
    assert_eq!(wp.len(), nodes.len());
    assert_eq!(wp[0][0], 0.0);
    assert_eq!(wp[0][1], 20.0);
    let per_iter = j["best_length_per_iteration_km"]
        .as_array()
        .expect("per iteration");
    assert_eq!(per_iter.len(), 50);
    let l = j["length_km"].as_f64().expect("length");
    assert_eq!(per_iter.last().and_then(Value::as_f64), Some(l));
    assert!(j["length_3d_km"].as_f64().expect("3d") >= l);
    assert!(j["elapsed_ms"].as_f64().expect("ms") >= 0.0);
}

#[test]
fn plan_is_reproducible_and_flags_override_parameters() {
    let paper = scenario("paper");
    let a = json_of(&["plan", &paper, "--seed", "9", "--json", "-"]);
    let b = json_of(&["plan", &paper, "--seed", "9", "--json", "-"]);
    assert_eq!(a["nodes"], b["nodes"]);
    let short = json_of(&[
        "plan",
        &paper,
        "--seed",
        "9",
        "--iterations",
        "7",
        "--alpha",
        "1",
        "--json",
        "-",
    ]);
    assert_eq!(
        short["best_length_per_iteration_km"]
            .as_array()
            .map(Vec::len),
        Some(7)
    );
}

#[test]
fn plan_json_to_a_file_and_a_summary() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("run.json");
    iaca()
        .args(["plan", &scenario("paper"), "-a", "optimal", "--json"])
        .arg(&out)
        .assert()
        .success()
        .stdout(predicate::str::contains("path       110.71 km horizontal"));
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("file")).expect("json");
    assert_eq!(j["algorithm"], "optimal");
    assert_eq!(j["best_length_per_iteration_km"], serde_json::json!([]));
}

#[test]
fn no_path_is_not_an_error() {
    let j = json_of(&["plan", &scenario("infeasible"), "--json", "-"]);
    assert_eq!(j["found"], false);
    assert_eq!(j["length_km"], Value::Null);
    assert_eq!(j["length_3d_km"], Value::Null);
    assert_eq!(j["nodes"], serde_json::json!([]));
    iaca()
        .args(["plan", &scenario("infeasible"), "-a", "optimal"])
        .assert()
        .success()
        .stdout(predicate::str::contains(
            "path       none exists: proved by the exact search",
        ));
}

#[test]
fn compare_json_and_table() {
    let paper = scenario("paper");
    let j = json_of(&[
        "compare",
        &paper,
        "--runs",
        "6",
        "--algorithms",
        "iaca,optimal",
        "--seed",
        "4",
        "--json",
        "-",
    ]);
    assert_eq!(j["runs"], 6);
    assert_eq!(j["seed"], 4);
    let results = j["results"].as_array().expect("results");
    assert_eq!(results.len(), 2);
    assert_eq!(results[0]["algorithm"], "iaca");
    assert_eq!(results[1]["found"], 6);
    assert!((results[1]["min_km"].as_f64().expect("min") - 110.71).abs() < 0.01);
    for key in ["found", "mean_km", "max_km", "min_km", "mean_ms"] {
        assert!(results[0].get(key).is_some(), "{key}");
    }
    iaca()
        .args([
            "compare",
            &paper,
            "--runs",
            "4",
            "--algorithms",
            "former-iaca,iaca,optimal",
        ])
        .assert()
        .success()
        .stdout(
            predicate::str::contains("former-iaca").and(predicate::str::contains("paper: 5.39 %")),
        );
}

#[test]
fn compare_gives_the_gap_to_the_optimum_even_without_optimal_in_the_list() {
    iaca()
        .args([
            "compare",
            &scenario("paper"),
            "--runs",
            "3",
            "--algorithms",
            "iaca",
        ])
        .assert()
        .success()
        .stdout(
            predicate::str::is_match(
                // mean, ± 95 %, sd, max, min, ms, gap.
                r"iaca\s+3/3\s+[0-9.]+\s+[0-9.]+\s+[0-9.]+\s+[0-9.]+\s+[0-9.]+\s+[0-9.]+\s+\+[0-9]+\.[0-9]{2} %",
            )
            .expect("regex"),
        );
}

#[test]
fn compare_is_the_same_on_one_and_two_threads() {
    let paper = scenario("paper");
    let strip = |mut v: Value| {
        for r in v["results"].as_array_mut().expect("results") {
            r["mean_ms"] = Value::Null;
        }
        v
    };
    let args = |t: &'static str| {
        [
            "compare",
            &paper,
            "--runs",
            "10",
            "--algorithms",
            "iaca,former-iaca",
            "--threads",
            t,
            "--json",
            "-",
        ]
        .map(str::to_owned)
    };
    let one = strip(json_of(
        &args("1").iter().map(String::as_str).collect::<Vec<_>>(),
    ));
    let two = strip(json_of(
        &args("2").iter().map(String::as_str).collect::<Vec<_>>(),
    ));
    assert_eq!(one, two);
}

#[test]
fn check_prints_what_the_file_holds() {
    iaca()
        .args(["check", &scenario("paper")])
        .assert()
        .success()
        .stdout(
            predicate::str::contains("node (0, 10)")
                .and(predicate::str::contains("node (40, 40)"))
                .and(predicate::str::contains("blocked")),
        );
    iaca()
        .args(["check", &scenario("infeasible")])
        .assert()
        .success()
        .stdout(predicate::str::contains("no feasible path exists"));
}

#[test]
fn bad_file_fails_with_location_and_no_panic() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("bad.toml");
    let text = iaca::scenario::PAPER_TOML.replacen("rho = 0.3", "rho = 1.5", 1);
    std::fs::write(&path, &text).expect("write");
    let line = text[..text.find("rho = 1.5").expect("rho")]
        .matches('\n')
        .count()
        + 1;
    iaca()
        .arg("plan")
        .arg(&path)
        .assert()
        .failure()
        .code(1)
        .stderr(predicate::str::contains(format!(
            "bad.toml:{line}:1: `colony.rho` = 1.5: must be in (0.0, 1.0)"
        )))
        .stderr(predicate::str::contains("panicked").not());
    iaca()
        .arg("check")
        .arg(dir.path().join("missing.toml"))
        .assert()
        .failure()
        .stderr(predicate::str::contains("cannot read the scenario"));
}

#[test]
fn bad_flags_are_rejected() {
    iaca()
        .args(["plan", &scenario("paper"), "--rho", "1.5"])
        .assert()
        .failure()
        .stderr(predicate::str::contains("--rho 1.5: must be in (0.0, 1.0)"));
    iaca()
        .args(["plan", &scenario("paper"), "--algorithm", "dijkstra"])
        .assert()
        .failure()
        .stderr(predicate::str::contains("unknown algorithm `dijkstra`"));
    iaca()
        .args(["compare", &scenario("paper"), "--runs", "0"])
        .assert()
        .failure();
}

#[test]
fn render_writes_a_png_of_the_requested_size_showing_the_terrain() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("paper.png");
    if !run_or_skip(&[
        "render",
        &scenario("paper"),
        "--iterations",
        "3",
        "--size",
        "320x200",
        "--out",
        out.to_str().expect("utf-8"),
    ]) {
        return;
    }
    let img = image::open(&out).expect("a PNG").to_rgba8();
    assert_eq!(img.dimensions(), (320, 200));
    let green = img
        .pixels()
        .filter(|p| p[1] > p[0] && p[1] > p[2] && p[1] > 60)
        .count();
    let distinct: std::collections::HashSet<_> = img
        .pixels()
        .map(|p| [p[0] / 8, p[1] / 8, p[2] / 8])
        .collect();
    assert!(
        green > 3_000,
        "lowland terrain is green: {green} green pixels"
    );
    assert!(
        distinct.len() > 150,
        "a picture, not a blank frame: {} colours",
        distinct.len()
    );
    iaca()
        .args(["render", &scenario("paper"), "--size", "0x10", "--out"])
        .arg(&out)
        .assert()
        .failure()
        .stderr(predicate::str::contains("--size"));
}
