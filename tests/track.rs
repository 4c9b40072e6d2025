//! `iaca plan --track`: the flyable track as CSV, its summary in `--json`, and a track
//! that cannot be flown never written.

mod common;

use common::{iaca, scenario};

/// Guards the track file: its header (with the geo columns of the paper's `[geo]`),
/// samples at most 25 m apart from the start to the goal, the time at the airspeed,
/// and the JSON's `track` object agreeing with it.
#[test]
fn plan_writes_the_flyable_track() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (csv, json) = (dir.path().join("t.csv"), dir.path().join("p.json"));
    let out = iaca()
        .args(["plan", &scenario("paper"), "-a", "optimal", "--track"])
        .arg(&csv)
        .arg("--json")
        .arg(&json)
        .output()
        .expect("iaca runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("track      flyable"), "{stdout}");
    let text = std::fs::read_to_string(&csv).expect("the track file");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,s_km,x_km,y_km,z_km,heading_deg,bank_deg,climb_deg,lat_deg,lon_deg,alt_amsl_m")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect();
    assert!(rows.len() > 4000, "{} rows", rows.len());
    assert!(rows.iter().all(|r| r.len() == 11));
    for w in rows.windows(2) {
        assert!(w[1][1] - w[0][1] <= 0.025 + 1e-6, "at most 25 m apart");
        assert!(w[1][0] > w[0][0], "time runs forward");
    }
    let (first, last) = (&rows[0], &rows[rows.len() - 1]);
    assert_eq!((first[2], first[3]), (0.0, 20.0), "from the start");
    assert_eq!((last[2], last[3]), (80.0, 80.0), "to the goal");
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("JSON");
    let track = &plan["track"];
    assert_eq!(track["flyable"], true);
    let duration = track["duration_s"].as_f64().expect("a duration");
    assert!(
        (duration - last[0]).abs() < 1e-3,
        "{duration} s vs the last row's {} s",
        last[0]
    );
    let length = track["length_km"].as_f64().expect("a length");
    assert!(
        (duration - length / 0.025).abs() < 1e-6,
        "time = 3D length / 25 m/s"
    );
    assert!((track["min_turn_radius_km"].as_f64().expect("R") - 0.1104).abs() < 1e-4);
}

/// Guards a track that cannot be flown: with a 23 km turn radius the paper's turns
/// do not fit its 2 km legs, so the file is not written, the reason names the leg,
/// and the exit status is 1; the JSON says `flyable: false` with the reason.
#[test]
fn an_unflyable_track_is_never_written() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = std::fs::read_to_string(scenario("paper")).expect("the paper scenario");
    let fast = text.replace(
        "max_range_km = ",
        "airspeed_m_s = 200.0\nmax_bank_deg = 10.0\nmax_range_km = ",
    );
    assert_ne!(fast, text, "the aircraft section was found");
    let path = dir.path().join("fast.toml");
    std::fs::write(&path, fast).expect("write");
    let csv = dir.path().join("t.csv");
    let out = iaca()
        .args(["plan", "-a", "optimal"])
        .arg(&path)
        .arg("--track")
        .arg(&csv)
        .output()
        .expect("iaca runs");
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("cannot be flown")
            && stderr.contains("leg")
            && stderr.contains("turn radius"),
        "{stderr}"
    );
    assert!(!csv.exists(), "nothing written");
    let json = dir.path().join("p.json");
    let out = iaca()
        .args(["plan", "-a", "optimal"])
        .arg(&path)
        .arg("--json")
        .arg(&json)
        .output()
        .expect("iaca runs");
    assert!(out.status.success());
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("JSON");
    assert_eq!(plan["track"]["flyable"], false);
    assert!(
        plan["track"]["reason"]
            .as_str()
            .is_some_and(|r| r.contains("leg"))
    );
}

/// Guards `iaca check`: it prints the minimum turn radius of the aircraft.
#[test]
fn check_prints_the_minimum_turn_radius() {
    let out = iaca()
        .args(["check", &scenario("paper")])
        .output()
        .expect("iaca runs");
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("25 m/s, bank ≤ 30°: minimum turn radius 110 m"),
        "{stdout}"
    );
}

/// The paper scenario flown by a fast aircraft with a shallow bank (R ≈ 3.8 km), with
/// `plan_for_track` as given, written to `dir`.
fn fast_scenario(dir: &std::path::Path, plan_for_track: u32) -> std::path::PathBuf {
    let text = std::fs::read_to_string(scenario("paper")).expect("the paper scenario");
    assert!(!text.contains("airspeed_m_s") && !text.contains("max_bank_deg"));
    let text = text.replace(
        "[aircraft]",
        &format!(
            "[aircraft]\nplan_for_track = {plan_for_track}\nairspeed_m_s = 100.0\nmax_bank_deg = 15.0"
        ),
    );
    let path = dir.join(format!("fast-{plan_for_track}.toml"));
    std::fs::write(&path, text).expect("write");
    path
}

/// Guards `aircraft.plan_for_track` from the command line: the fast aircraft's optimum
/// cannot be flown under the paper's turn rule (no track file, exit 1), and under the
/// rule it can; `iaca check` says which rule the planners follow.
#[test]
fn plan_for_track_makes_the_optimum_flyable() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("t.csv");
    let paper_rule = fast_scenario(dir.path(), 0);
    let out = iaca()
        .args(["plan", "-a", "optimal", "--track"])
        .arg(&csv)
        .arg(&paper_rule)
        .output()
        .expect("iaca runs");
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("cannot be flown"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!csv.exists());

    let ruled = fast_scenario(dir.path(), 1);
    let out = iaca()
        .args(["plan", "-a", "optimal", "--track"])
        .arg(&csv)
        .arg(&ruled)
        .output()
        .expect("iaca runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("track      flyable"));
    assert!(csv.exists());

    let out = iaca().arg("check").arg(&ruled).output().expect("iaca runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("plan_for_track = 1"), "{stdout}");
}

/// Guards `--track-figure`: a 1800 × 600 PNG of the track over the grid path; no path,
/// no picture (exit 1); `-` is refused.
#[test]
fn plan_draws_the_track_over_the_grid_path() {
    let dir = tempfile::tempdir().expect("tempdir");
    let png = dir.path().join("track.png");
    let out = iaca()
        .args([
            "plan",
            &scenario("paper"),
            "-a",
            "optimal",
            "--track-figure",
        ])
        .arg(&png)
        .output()
        .expect("iaca runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&png).expect("the figure");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let (w, h) = (
        u32::from_be_bytes(bytes[16..20].try_into().expect("width")),
        u32::from_be_bytes(bytes[20..24].try_into().expect("height")),
    );
    assert_eq!((w, h), (1800, 600));
    assert!(
        bytes.len() > 20_000,
        "a drawn picture, {} bytes",
        bytes.len()
    );

    let none = dir.path().join("none.png");
    let out = iaca()
        .args([
            "plan",
            &scenario("paper"),
            "--iterations",
            "1",
            "--ants",
            "1",
            "--seed",
            "3",
            "-a",
            "aca",
            "--track-figure",
        ])
        .arg(&none)
        .output()
        .expect("iaca runs");
    if !out.status.success() {
        assert_eq!(out.status.code(), Some(1));
        assert!(!none.exists());
    }
    let out = iaca()
        .args(["plan", &scenario("paper"), "--track-figure", "-"])
        .output()
        .expect("iaca runs");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--track-figure"));
}
