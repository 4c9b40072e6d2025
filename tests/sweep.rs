//! `iaca sweep`, `iaca merge` and `compare --set` / `--statistic`, as processes and
//! through the library (`iaca::sweep`).

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use iaca::stats::{self, Statistic};
use iaca::sweep::{Experiment, Vary, merge};
use iaca::{Algorithm, Key, Scenario, Variant, World};
use serde_json::Value;

mod common;
use common::{iaca, scenario};

/// Run `iaca` with `args`, expecting success; its stdout as JSON.
fn json_of(args: &[&str]) -> Value {
    let out = iaca().args(args).output().expect("run");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

/// Run `iaca` with `args`, expecting exit status 1; its stderr.
fn fails(args: &[&str]) -> String {
    let out = iaca().args(args).output().expect("run");
    assert_eq!(out.status.code(), Some(1), "{args:?}");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// `v` with every `mean_ms` (a measured time) removed.
fn without_times(mut v: Value) -> Value {
    fn strip(v: &mut Value) {
        match v {
            Value::Object(m) => {
                m.remove("mean_ms");
                m.values_mut().for_each(strip);
            }
            Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut v);
    v
}

fn write_json(dir: &std::path::Path, name: &str, v: &Value) -> String {
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string(v).expect("json")).expect("write");
    p.display().to_string()
}

const SWEEP: [&str; 8] = [
    "--vary",
    "colony.alpha=1,3",
    "--vary",
    "aircraft.clearance_km=0.3:1.2:2",
    "--runs",
    "3",
    "--algorithms",
    "iaca,former-iaca,optimal",
];

fn sweep(extra: &[&str]) -> Value {
    let paper = scenario("paper");
    let mut args = vec!["sweep", paper.as_str()];
    args.extend(SWEEP);
    args.extend(extra);
    args.extend(["--json", "-"]);
    json_of(&args)
}

#[test]
fn every_point_equals_compare_with_set_to_the_last_digit() {
    let j = sweep(&["--seed", "5"]);
    assert_eq!(j["complete"], true);
    assert_eq!(j["statistic"], "best");
    assert_eq!(j["vary"][1]["values"], serde_json::json!([0.3, 1.2]));
    let points = j["points"].as_array().expect("points");
    assert_eq!(points.len(), 4);
    // Grid order: the first key outermost.
    assert_eq!(points[1]["set"]["colony.alpha"], 1.0);
    assert_eq!(points[1]["set"]["aircraft.clearance_km"], 1.2);
    for p in points {
        let (a, t) = (
            p["set"]["colony.alpha"].as_f64().expect("alpha"),
            p["set"]["aircraft.clearance_km"].as_f64().expect("turn"),
        );
        let c = json_of(&[
            "compare",
            &scenario("paper"),
            "--runs",
            "3",
            "--seed",
            "5",
            "--algorithms",
            "iaca,former-iaca,optimal",
            "--set",
            &format!("colony.alpha={a}"),
            "--set",
            &format!("aircraft.clearance_km={t}"),
            "--json",
            "-",
        ]);
        assert_eq!(
            without_times(p["results"].clone()),
            without_times(c["results"].clone()),
            "point alpha={a} turn={t}"
        );
        for r in p["results"].as_array().expect("results") {
            assert!(r["mean_ms"].as_f64().is_some());
            if r["algorithm"] == "optimal" {
                assert_eq!(r["ants_reached_pct"], Value::Null);
            } else {
                let pct = r["ants_reached_pct"].as_f64().expect("pct");
                assert!(pct > 0.0 && pct <= 100.0, "{pct}");
            }
        }
    }
    // The points differ: the keys took effect (a higher clearance blocks more nodes).
    let opt = |i: usize| points[i]["results"][2]["min_km"].as_f64().expect("km");
    assert!(opt(1) > opt(0), "{} {}", opt(1), opt(0));
}

#[test]
fn the_library_sweep_equals_the_monte_carlo_of_compare() {
    let mut exp = Experiment::new(
        Scenario::paper(),
        vec![Algorithm::Colony(Variant::Iaca)],
        4,
        11,
    );
    exp.vary = vec![Vary::parse("colony.beta=1,2.5").expect("vary")];
    exp.statistic = Statistic::Last;
    let r = exp
        .prepare()
        .expect("prepare")
        .run(&|_| {}, &AtomicBool::new(false))
        .expect("run");
    for (p, beta) in r.points.iter().zip([1.0, 2.5]) {
        let mut s = Scenario::paper();
        Key::Beta.set(&mut s, beta).expect("beta");
        let world = Arc::new(World::new(&s).expect("world"));
        let alg = Algorithm::Colony(Variant::Iaca);
        let runs = stats::monte_carlo(&world, alg, &s.colony, 4, 11, &|| {}).expect("runs");
        let expected =
            stats::ResultRecord::new(&stats::summarize_with(alg, &runs, Statistic::Last));
        let got = &p.results[0];
        assert_eq!(
            (
                got.found,
                got.mean_km,
                got.max_km,
                got.min_km,
                got.ants_reached_pct
            ),
            (
                expected.found,
                expected.mean_km,
                expected.max_km,
                expected.min_km,
                expected.ants_reached_pct
            )
        );
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let one = sweep(&["--threads", "1"]);
    let two = sweep(&["--threads", "2"]);
    assert_eq!(without_times(one), without_times(two));
}

#[test]
fn shards_merged_equal_the_unsharded_sweep() {
    let dir = tempfile::tempdir().expect("tempdir");
    let whole = sweep(&[]);
    let a = sweep(&["--shard", "1/2"]);
    let b = sweep(&["--shard", "2/2"]);
    assert_eq!(a["points"].as_array().map(Vec::len), Some(2));
    assert_eq!(a["complete"], true);
    // Shard 1/2 holds points 0 and 2.
    assert_eq!(a["points"][1]["set"]["colony.alpha"], 3.0);
    assert_eq!(a["points"][1]["set"]["aircraft.clearance_km"], 0.3);
    let (pa, pb) = (
        write_json(dir.path(), "a.json", &a),
        write_json(dir.path(), "b.json", &b),
    );
    let out = dir.path().join("merged.json");
    let csv = dir.path().join("merged.csv");
    iaca()
        .args(["merge", &pb, &pa, "--json"])
        .arg(&out)
        .arg("--csv")
        .arg(&csv)
        .assert()
        .success();
    let merged: Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("read")).expect("json");
    assert_eq!(without_times(merged.clone()), without_times(whole.clone()));
    // The times are the shards' own, carried over exactly.
    assert_eq!(merged["points"][1], b["points"][0]);

    // One shard alone merges into an incomplete result.
    let part = json_of(&["merge", &pa, "--json", "-"]);
    assert_eq!(part["complete"], false);
    assert_eq!(part["points"].as_array().map(Vec::len), Some(2));

    let csv = std::fs::read_to_string(&csv).expect("csv");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "colony.alpha,aircraft.clearance_km,algorithm,found,runs,mean_km,max_km,min_km,mean_ms,ants_reached_pct,sd_km,mean_ci95_km"
    );
    assert_eq!(lines.len(), 1 + 4 * 3);
    assert!(lines[1].starts_with("1,0.3,iaca,3,3,"), "{}", lines[1]);
    assert!(lines[3].starts_with("1,0.3,optimal,3,3,"), "{}", lines[3]);
    assert_eq!(
        lines[3].split(',').nth(9),
        Some(""),
        "optimal has no ants: {}",
        lines[3]
    );
    assert!(
        lines[3].ends_with(",0,0"),
        "optimal's lengths are all one: no spread: {}",
        lines[3]
    );
}

#[test]
fn merge_refuses_results_that_do_not_agree() {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = sweep(&["--shard", "1/2"]);
    let other = sweep(&["--shard", "2/2"]);
    let pa = write_json(dir.path(), "a.json", &base);
    for (what, field, value) in [
        ("seed", "seed", serde_json::json!(2)),
        ("runs", "runs", serde_json::json!(4)),
        ("statistic", "statistic", serde_json::json!("last")),
        ("scenario", "scenario", serde_json::json!("other")),
    ] {
        let mut b = other.clone();
        b[field] = value;
        let pb = write_json(dir.path(), "b.json", &b);
        let err = fails(&["merge", &pa, &pb, "--json", "-"]);
        assert!(err.contains(&format!("differ in {what}")), "{err}");
    }
    // Same name, another scenario: the digest of the whole scenario differs.
    let mut b = other.clone();
    b["scenario_digest"] = serde_json::json!("0000000000000000");
    let pb = write_json(dir.path(), "b.json", &b);
    let err = fails(&["merge", &pa, &pb, "--json", "-"]);
    assert!(err.contains("differ in scenario content"), "{err}");
    // What no sweep writes: no runs, more paths than runs, a value twice, three keys.
    for (edit, says) in [
        (
            Box::new(|v: &mut Value| v["runs"] = serde_json::json!(0)) as Box<dyn Fn(&mut Value)>,
            "\"runs\" is 0",
        ),
        (
            Box::new(|v: &mut Value| v["points"][0]["results"][0]["found"] = serde_json::json!(99)),
            "found a path in 99 of 3 runs",
        ),
        (
            Box::new(|v: &mut Value| v["vary"][0]["values"] = serde_json::json!([1.0, 1.0])),
            "list 1 twice",
        ),
        (
            Box::new(|v: &mut Value| {
                let extra = v["vary"][0].clone();
                v["vary"].as_array_mut().expect("vary").push(extra);
            }),
            "\"vary\" lists 3 keys",
        ),
    ] {
        let mut b = other.clone();
        edit(&mut b);
        let pb = write_json(dir.path(), "b.json", &b);
        let err = fails(&["merge", &pa, &pb, "--json", "-"]);
        assert!(err.contains(says), "{says}: {err}");
    }
    // A different grid, really run.
    let paper = scenario("paper");
    let g = json_of(&[
        "sweep",
        &paper,
        "--vary",
        "colony.alpha=1,2",
        "--vary",
        "aircraft.clearance_km=0.3:1.2:2",
        "--runs",
        "3",
        "--algorithms",
        "iaca,former-iaca,optimal",
        "--shard",
        "2/2",
        "--json",
        "-",
    ]);
    let pg = write_json(dir.path(), "g.json", &g);
    let err = fails(&["merge", &pa, &pg, "--json", "-"]);
    assert!(err.contains("differ in grid"), "{err}");
    // The same shard twice overlaps.
    let err = fails(&["merge", &pa, &pa, "--json", "-"]);
    assert!(err.contains("shards overlap"), "{err}");
    // Another kind of file.
    let plan = dir.path().join("plan.json");
    std::fs::write(&plan, "{\"nodes\": []}").expect("write");
    let err = fails(&["merge", &pa, plan.to_str().expect("path"), "--json", "-"]);
    assert!(err.contains("not a sweep result"), "{err}");
}

#[test]
fn unknown_keys_and_out_of_range_values_are_refused_before_running() {
    let paper = scenario("paper");
    let sweep_err = |vary: &str| {
        let err = fails(&["sweep", &paper, "--vary", vary, "--runs", "1"]);
        assert!(!err.contains("sweep:"), "a run started: {err}");
        err
    };
    let err = sweep_err("colony.alhpa=1,2");
    assert!(
        err.contains("unknown key `colony.alhpa`; expected one of colony.iterations, colony.ants"),
        "{err}"
    );
    assert!(
        err.contains("aircraft.max_turn_deg") && err.contains("space.ceiling_km"),
        "{err}"
    );
    let err = sweep_err("space.grid=10,20");
    assert!(err.contains("unknown key `space.grid`"), "{err}");
    let err = sweep_err("colony.alpha=1,30");
    assert!(
        err.contains("--vary colony.alpha=1,30: `colony.alpha` = 30.0: must be in [0.0, 20.0]"),
        "{err}"
    );
    let err = sweep_err("aircraft.max_turn_deg=0:90:4");
    assert!(
        err.contains("`aircraft.max_turn_deg` = 0.0: must be in (0.0, 180.0]"),
        "{err}"
    );
    let err = sweep_err("colony.ants=1:10:3");
    assert!(
        err.contains("`colony.ants` = 5.5: must be a whole number in [1, 100000]"),
        "{err}"
    );
    // A point that breaks a cross-field rule or the world, found before any run.
    let err = sweep_err("colony.tau_min=0.5,8");
    assert!(
        err.contains(
            "at the point colony.tau_min=8: `colony.tau_min` = 8.0: must be below tau_max = 6.0"
        ),
        "{err}"
    );
    let err = sweep_err("space.ceiling_km=4,1");
    assert!(
        err.contains("at the point space.ceiling_km=1: `mission.start_km`"),
        "{err}"
    );
    let err = fails(&[
        "sweep",
        &paper,
        "--vary",
        "colony.alpha=1",
        "--vary",
        "colony.beta=1",
        "--vary",
        "colony.q0=1",
    ]);
    assert!(err.contains("one or two keys"), "{err}");
    let err = fails(&[
        "sweep",
        &paper,
        "--vary",
        "colony.alpha=1",
        "--vary",
        "colony.alpha=2",
    ]);
    assert!(err.contains("`colony.alpha` is varied twice"), "{err}");
    let err = fails(&[
        "sweep",
        &paper,
        "--vary",
        "colony.alpha=1",
        "--shard",
        "3/2",
    ]);
    assert!(err.contains("`3/2` is not K/N"), "{err}");
    // compare --set: the same messages.
    let err = fails(&["compare", &paper, "--set", "colony.alpha=-1"]);
    assert!(
        err.contains("--set colony.alpha=-1: `colony.alpha` = -1.0: must be in [0.0, 20.0]"),
        "{err}"
    );
    let err = fails(&["compare", &paper, "--set", "aircraft.turn=1"]);
    assert!(err.contains("unknown key `aircraft.turn`"), "{err}");
    let err = fails(&["compare", &paper, "--set", "colony.alpha"]);
    assert!(err.contains("is not KEY=VALUE"), "{err}");
    let err = fails(&[
        "compare",
        &paper,
        "--set",
        "colony.tau_goal=9",
        "--runs",
        "1",
    ]);
    assert!(
        err.contains(
            "`colony.tau_goal` = 9.0: must be in [0.4, 6.0] (between tau_min and tau_max)"
        ),
        "{err}"
    );
}

#[test]
fn start_stop_count_lists() {
    let paper = scenario("paper");
    let j = json_of(&[
        "sweep",
        &paper,
        "--vary",
        "colony.alpha=0.5:5:10",
        "--runs",
        "1",
        "--algorithms",
        "optimal",
        "--json",
        "-",
    ]);
    assert_eq!(
        j["vary"][0]["values"],
        serde_json::json!([0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0])
    );
    assert_eq!(j["points"].as_array().map(Vec::len), Some(10));
    for (list, message) in [
        ("1:2:1", "COUNT must be in [2, 100000]"),
        ("1:2", "is not START:STOP:COUNT"),
        ("1:2:3:4", "is not START:STOP:COUNT"),
        ("1:x:3", "`x` is not a number"),
        ("1:2:0.5", "COUNT `0.5` is not a whole number"),
        ("1:nan:3", "START and STOP must be finite"),
        ("1,2,1", "appears twice"),
        ("", "an empty list"),
    ] {
        let err = fails(&["sweep", &paper, "--vary", &format!("colony.alpha={list}")]);
        assert!(err.contains(message), "{list}: {err}");
    }
}

#[test]
fn statistic_last_takes_the_final_iteration() {
    let paper = scenario("paper");
    let run = |statistic: &str| {
        json_of(&[
            "compare",
            &paper,
            "--runs",
            "10",
            "--algorithms",
            "iaca,optimal",
            "--set",
            "colony.ants=3",
            "--statistic",
            statistic,
            "--json",
            "-",
        ])
    };
    let (best, last) = (run("best"), run("last"));
    assert_eq!(best["statistic"], "best");
    assert_eq!(last["statistic"], "last");
    let (b, l) = (&best["results"][0], &last["results"][0]);
    // With 3 ants the final iteration often has no ant at the goal: those runs count
    // as not found, and the final iteration's tours are no shorter than the best so far.
    assert_eq!(b["found"], 10);
    let found = l["found"].as_u64().expect("found");
    assert!(found < 10, "{found}");
    assert!(l["min_km"].as_f64() >= b["min_km"].as_f64());
    assert_ne!(l["mean_km"], b["mean_km"]);
    assert_eq!(l["ants_reached_pct"], b["ants_reached_pct"]);
    // The optimum is one path: the same under both.
    assert_eq!(
        without_times(best["results"][1].clone()),
        without_times(last["results"][1].clone())
    );
    // The sweep takes the same statistic.
    let s = json_of(&[
        "sweep",
        &paper,
        "--vary",
        "colony.ants=3",
        "--runs",
        "10",
        "--algorithms",
        "iaca",
        "--statistic",
        "last",
        "--json",
        "-",
    ]);
    assert_eq!(s["statistic"], "last");
    assert_eq!(
        without_times(s["points"][0]["results"][0].clone()),
        without_times(l.clone())
    );
    let err = fails(&["compare", &paper, "--statistic", "worst"]);
    assert!(
        err.contains("unknown statistic `worst`; expected best or last"),
        "{err}"
    );
}

#[test]
fn merge_in_the_library_checks_the_grid() {
    let run = |seed| {
        let mut exp = Experiment::new(Scenario::paper(), vec![Algorithm::Optimal], 1, seed);
        exp.vary = vec![Vary::parse("aircraft.max_turn_deg=45,90").expect("vary")];
        exp.prepare()
            .expect("prepare")
            .run(&|_| {}, &AtomicBool::new(false))
            .expect("run")
    };
    let a = run(1);
    assert_eq!(merge(&[("a".into(), a.clone())]).ok(), Some(a.clone()));
    let e = merge(&[("a".into(), a), ("b".into(), run(2))])
        .unwrap_err()
        .to_string();
    assert_eq!(e, "cannot merge: b and a differ in seed: 2 vs 1");
}

/// Ctrl+C: the sweep stops, writes what has finished with `"complete": false` and exits 130.
#[cfg(unix)]
#[test]
fn ctrl_c_writes_what_finished_and_exits_130() {
    use std::io::{BufRead as _, BufReader};
    use std::process::{Command, Stdio};
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("partial.json");
    let mut child = Command::new(assert_cmd::cargo::cargo_bin("iaca"))
        .args([
            "sweep",
            &scenario("paper"),
            "--vary",
            "colony.alpha=0.5:5:200",
            "--vary",
            "colony.beta=0.5:5:100",
            "--runs",
            "2",
            "--algorithms",
            "iaca",
            "--json",
        ])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    // The handler is installed before the "sweep:" line.
    let mut stderr = BufReader::new(child.stderr.take().expect("stderr"));
    let mut line = String::new();
    stderr.read_line(&mut line).expect("read");
    assert!(line.starts_with("sweep: 20000 point(s)"), "{line}");
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(status.success());
    let status = child.wait().expect("wait");
    let mut rest = String::new();
    let _ = std::io::Read::read_to_string(&mut stderr, &mut rest);
    assert_eq!(status.code(), Some(130), "{rest}");
    assert!(rest.contains("interrupted"), "{rest}");
    let j: Value = serde_json::from_str(&std::fs::read_to_string(&out).expect("partial JSON"))
        .expect("valid JSON");
    assert_eq!(j["complete"], false);
    let points = j["points"].as_array().expect("points");
    assert!(points.len() < 20000, "{}", points.len());
    for p in points {
        assert_eq!(p["results"][0]["algorithm"], "iaca");
        assert!(p["results"][0]["found"].as_u64().is_some());
    }
}

/// Statistics no sweep can produce are refused with the file, the point and the
/// field; an output naming an input shard is refused before anything is read.
#[test]
fn merge_refuses_impossible_statistics_and_an_output_on_an_input() {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = sweep(&["--shard", "1/2"]);
    let other = sweep(&["--shard", "2/2"]);
    let pa = write_json(dir.path(), "a.json", &base);
    let iaca_row = |v: &Value| {
        v["points"][0]["results"]
            .as_array()
            .expect("results")
            .iter()
            .position(|r| r["algorithm"] == "iaca" && r["found"].as_u64() > Some(0))
            .expect("an iaca row that found a path")
    };
    let i = iaca_row(&other);
    let max = other["points"][0]["results"][i]["max_km"]
        .as_f64()
        .expect("max");
    for (field, value, says) in [
        ("mean_km", serde_json::json!(-5.0), "mean_km is -5"),
        (
            "mean_km",
            serde_json::json!(max + 1e9),
            "a mean lies between the shortest and the longest",
        ),
        (
            "ants_reached_pct",
            serde_json::json!(500.0),
            "ants_reached_pct is 500",
        ),
        (
            "mean_km",
            serde_json::Value::Null,
            "mean_km is null although",
        ),
    ] {
        let mut b = other.clone();
        b["points"][0]["results"][i][field] = value;
        let pb = write_json(dir.path(), "b.json", &b);
        let err = fails(&["merge", &pa, &pb, "--json", "-"]);
        assert!(err.contains("b.json: the point"), "{err}");
        assert!(err.contains(says), "{field}: {err}");
    }
    let pb = write_json(dir.path(), "b.json", &other);
    let before = std::fs::read(&pa).expect("read");
    let err = fails(&["merge", &pa, &pb, "--json", &pa]);
    assert!(
        err.contains("is an input: it would be overwritten"),
        "{err}"
    );
    assert_eq!(
        std::fs::read(&pa).expect("read"),
        before,
        "the shard is intact"
    );
}

/// An output that cannot be written fails before the first run, not after all of them.
#[test]
fn an_unwritable_output_fails_before_any_run() {
    let dir = tempfile::tempdir().expect("tempdir");
    let missing = dir.path().join("no-such-folder");
    for flag in ["--json", "--csv"] {
        let out = missing.join("s.out");
        let out = out.to_str().expect("utf-8");
        let o = iaca()
            .args([
                "sweep",
                &scenario("paper"),
                "--vary",
                "colony.alpha=1,2",
                "--runs",
                "2",
                flag,
                out,
            ])
            .output()
            .expect("run");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{flag}: {err}");
        assert!(err.contains(&format!("writing {out}")), "{flag}: {err}");
        assert!(
            !err.contains("runs,"),
            "{flag}: failed before the runs started: {err}"
        );
    }
    let o = iaca()
        .args([
            "compare",
            &scenario("easy"),
            "--runs",
            "2",
            "--json",
            missing.join("c.json").to_str().expect("utf-8"),
        ])
        .output()
        .expect("run");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("c.json"), "{err}");
}
