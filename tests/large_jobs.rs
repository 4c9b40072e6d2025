//! Jobs too large for the machine and jobs with no possible path: refused or
//! narrowed before they start, with a message, never an abort half-way.

mod common;
use common::{iaca, scenario};

/// The paper scenario on a `n × n` grid, written to `dir`.
fn paper_on(dir: &std::path::Path, n: u32) -> String {
    let text = std::fs::read_to_string(scenario("paper")).expect("io");
    let text = text.replace("grid = [50, 50]", &format!("grid = [{n}, {n}]"));
    assert!(text.contains(&format!("grid = [{n}, {n}]")));
    let path = dir.join(format!("paper-{n}.toml"));
    std::fs::write(&path, text).expect("io");
    path.to_str().expect("io").to_owned()
}

#[test]
fn a_job_that_cannot_fit_is_refused_before_it_starts() {
    let dir = tempfile::tempdir().expect("io");
    let big = paper_on(dir.path(), 4000);
    let json = dir.path().join("old.json");
    std::fs::write(&json, "{\"kept\": true}").expect("io");
    let out = iaca()
        .args([
            "compare",
            &big,
            "--algorithms",
            "iaca-plus",
            "--max-memory-mb",
            "500",
        ])
        .arg("--json")
        .arg(&json)
        .output()
        .expect("io");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("4000 × 4000 nodes with iaca-plus needs about")
            && err.contains("more than the 500 MB that --max-memory-mb allows"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&json).expect("io"),
        "{\"kept\": true}"
    );
    for cmd in [
        vec!["plan", big.as_str(), "-a", "iaca-plus"],
        vec![
            "sweep",
            big.as_str(),
            "--vary",
            "colony.beta=1,2",
            "--algorithms",
            "iaca",
        ],
        vec!["check", big.as_str()],
    ] {
        let out = iaca()
            .args(&cmd)
            .args(["--max-memory-mb", "100"])
            .output()
            .expect("io");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{cmd:?}: {err}");
        assert!(err.contains("needs about"), "{cmd:?}: {err}");
    }
}

/// Under an address-space limit (`ulimit -v`), the limit is read and named: the job is
/// refused with status 1 instead of aborting (status 134) when an allocation fails.
#[cfg(target_os = "linux")]
#[test]
fn an_address_space_limit_is_respected() {
    let dir = tempfile::tempdir().expect("io");
    let big = paper_on(dir.path(), 4000);
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v 1000000 && exec '{}' compare '{big}' --algorithms iaca-plus --runs 2",
            env!("CARGO_BIN_EXE_iaca")
        ))
        .output()
        .expect("io");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("the address-space limit (ulimit -v)"), "{err}");
}

#[test]
fn too_many_threads_are_lowered_and_the_results_stay_the_same() {
    let dir = tempfile::tempdir().expect("io");
    let run = |threads: &str, limit: Option<&str>, name: &str| {
        let json = dir.path().join(name);
        let mut cmd = iaca();
        cmd.args([
            "compare",
            &scenario("paper"),
            "--runs",
            "12",
            "--threads",
            threads,
        ])
        .arg("--json")
        .arg(&json);
        if let Some(mb) = limit {
            cmd.args(["--max-memory-mb", mb]);
        }
        let out = cmd.output().expect("io");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(json).expect("io")).expect("io");
        for r in v["results"].as_array_mut().expect("io") {
            r["mean_ms"] = serde_json::Value::Null;
        }
        (v, String::from_utf8_lossy(&out.stderr).into_owned())
    };
    let (one, _) = run("1", None, "one.json");
    // Each thread costs at least its 8 MiB of stack and buffers: 8 do not fit in 30 MB.
    let (lowered, note) = run("8", Some("30"), "lowered.json");
    assert!(
        note.contains("on 8 threads, more than the 30 MB that --max-memory-mb allows")
            && note.contains("thread(s) instead (the results are the same)"),
        "{note}"
    );
    assert_eq!(one, lowered);
}

#[test]
fn a_proved_impossible_plan_says_so_and_runs_no_ant() {
    let out = iaca()
        .args(["plan", &scenario("infeasible"), "-a", "iaca-plus"])
        .output()
        .expect("io");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("path       none exists: no walk of feasible legs within the turn limit")
            && text.contains("proved before the colony ran, so no ant walked"),
        "{text}"
    );
}

/// A sweep over four worlds of a 600 × 600 grid with room for one world at a time
/// runs them one after another and gives the results of a sweep with all of them.
#[test]
fn a_sweep_narrowed_to_one_world_at_a_time_gives_the_same_results() {
    let dir = tempfile::tempdir().expect("io");
    let grid = paper_on(dir.path(), 600);
    let run = |limit: Option<&str>, name: &str| {
        let json = dir.path().join(name);
        let mut cmd = iaca();
        cmd.args([
            "sweep",
            &grid,
            "--vary",
            "aircraft.max_turn_deg=45,60,90,135",
            "--algorithms",
            "optimal",
            "--runs",
            "1",
            "--threads",
            "2",
        ])
        .arg("--json")
        .arg(&json);
        if let Some(mb) = limit {
            cmd.args(["--max-memory-mb", mb]);
        }
        let out = cmd.output().expect("io");
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(out.status.success(), "{err}");
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(json).expect("io")).expect("io");
        for p in v["points"].as_array_mut().expect("io") {
            for r in p["results"].as_array_mut().expect("io") {
                r["mean_ms"] = serde_json::Value::Null;
            }
        }
        (v, err)
    };
    // 360 000 nodes: a world is about 6.5 MB and an exact search about 50 MB; two
    // threads with two worlds alive need about 130 MB, with one world about 125 MB.
    let (all, err) = run(None, "all.json");
    assert!(
        err.contains("4 world(s) (2 at a time), 2 thread(s)"),
        "{err}"
    );
    let (one, err) = run(Some("128"), "one.json");
    assert!(
        err.contains("4 world(s) (1 at a time), 2 thread(s)"),
        "{err}"
    );
    assert_eq!(all, one);
}
