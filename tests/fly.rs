//! `iaca fly`: the shipped crossing cell entered without replanning (exit 1, the
//! intrusion named) and avoided with it (exit 0); the JSON's fields and the per-second
//! log.

mod common;

use common::iaca;

fn crossing() -> String {
    format!(
        "{}/scenarios/moving/crossing.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// Guards the baseline: the take-off plan flown as it is meets the drifting cell.
#[test]
fn without_replanning_the_crossing_cell_is_entered() {
    let dir = tempfile::tempdir().expect("tempdir");
    let json = dir.path().join("fly.json");
    let out = iaca()
        .args(["fly", &crossing(), "-a", "optimal", "--no-replan", "--json"])
        .arg(&json)
        .output()
        .expect("iaca runs");
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("entered wind shear 9"), "{stderr}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("JSON");
    assert_eq!(v["reached_goal"], true);
    assert_eq!(v["replan_every_s"], serde_json::Value::Null);
    let i = &v["intrusions"][0];
    assert_eq!(i["threat"], 8);
    assert!(i["from_s"].as_f64().expect("from") < i["to_s"].as_f64().expect("to"));
    assert_eq!(v["replans"].as_array().expect("replans").len(), 1);
}

/// Guards replanning: the same flight replanned every 30 s reaches the goal clear of
/// every cell; the JSON lists the replans with their times, planner times and lengths;
/// the log has a row every second.
#[test]
fn replanning_avoids_the_crossing_cell() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (json, log) = (dir.path().join("fly.json"), dir.path().join("log.csv"));
    let out = iaca()
        .args(["fly", &crossing(), "-a", "optimal", "--json"])
        .arg(&json)
        .arg("--log")
        .arg(&log)
        .output()
        .expect("iaca runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("reached the goal"), "{stdout}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("JSON");
    assert_eq!(v["reached_goal"], true);
    assert_eq!(v["intrusions"].as_array().expect("intrusions").len(), 0);
    let replans = v["replans"].as_array().expect("replans");
    assert!(replans.len() > 1);
    for r in replans {
        assert!(r["t_s"].as_f64().is_some() && r["ms"].as_f64().is_some());
        assert!(r["remaining_km"].as_f64().expect("remaining") > 0.0);
        assert!(r["reason"].as_str().is_some());
    }
    let duration = v["duration_s"].as_f64().expect("duration");
    let text = std::fs::read_to_string(&log).expect("the log");
    let mut lines = text.lines();
    // The crossing scenario has the paper's [geo]: the WGS84 columns come too.
    assert_eq!(
        lines.next(),
        Some("t_s,x_km,y_km,z_km,heading_deg,lat_deg,lon_deg,alt_amsl_m")
    );
    let t: Vec<f64> = lines
        .map(|l| l.split(',').next().expect("t").parse().expect("a number"))
        .collect();
    assert_eq!(t[0], 0.0);
    assert!((t[t.len() - 1] - duration).abs() < 1e-3);
    assert!(
        t.windows(2)
            .all(|w| w[1] > w[0] && w[1] - w[0] <= 1.0 + 1e-9)
    );
}

/// Bad flags are refused with the flag named.
#[test]
fn a_bad_replan_interval_is_refused() {
    let out = iaca()
        .args(["fly", &crossing(), "--replan-every", "0"])
        .output()
        .expect("iaca runs");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--replan-every"));
}

/// `iaca check` counts the drifting cells.
#[test]
fn check_counts_the_drifting_cells() {
    let out = iaca()
        .args(["check", &crossing()])
        .output()
        .expect("iaca runs");
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("9 wind-shear areas (1 drifting"),
        "{stdout}"
    );
}

/// Guards `--runs`: one summary per planner, with the rate's interval, in the table
/// and the JSON; `--log` does not combine with it.
#[test]
fn runs_summarize_each_planner() {
    let dir = tempfile::tempdir().expect("tempdir");
    let json = dir.path().join("runs.json");
    let out = iaca()
        .args([
            "fly",
            &crossing(),
            "--runs",
            "3",
            "--algorithms",
            "optimal,iaca",
            "--json",
        ])
        .arg(&json)
        .output()
        .expect("iaca runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("optimal") && stdout.contains("iaca"),
        "{stdout}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("JSON");
    let planners = v["planners"].as_array().expect("planners");
    assert_eq!(planners.len(), 2);
    for p in planners {
        assert_eq!(p["runs"], 3);
        let ci = p["clear_rate_ci95"].as_array().expect("interval");
        let rate = p["clear_rate"].as_f64().expect("rate");
        assert!(ci[0].as_f64().expect("lo") <= rate && rate <= ci[1].as_f64().expect("hi"));
    }
    assert_eq!(v["seeds"], serde_json::json!([1, 3]));
    let out = iaca()
        .args(["fly", &crossing(), "--runs", "2", "--log"])
        .arg(dir.path().join("log.csv"))
        .output()
        .expect("iaca runs");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--log"));
}

/// Every shipped moving scenario shows what it is for: the exact search's take-off
/// plan, flown as it is, enters a drifting cell; replanning, it reaches the goal clear.
#[test]
fn every_shipped_moving_scenario_needs_replanning() {
    let dir = format!("{}/scenarios/moving", env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .expect("the moving scenarios")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 3, "{names:?}");
    for path in names {
        let plain = iaca()
            .args(["fly", "-a", "optimal", "--no-replan"])
            .arg(&path)
            .output()
            .expect("iaca runs");
        assert_eq!(plain.status.code(), Some(1), "{}", path.display());
        assert!(
            String::from_utf8_lossy(&plain.stderr).contains("entered wind shear"),
            "{}",
            path.display()
        );
        let replanned = iaca()
            .args(["fly", "-a", "optimal"])
            .arg(&path)
            .output()
            .expect("iaca runs");
        assert!(
            replanned.status.success(),
            "{}: {}",
            path.display(),
            String::from_utf8_lossy(&replanned.stderr)
        );
    }
}
