//! The binary against hostile surroundings and odd input: closed or full standard
//! output, outputs that are links, devices or the scenario itself, seeds past the
//! end, rules between two keys, numbers at the edge of the allowed ranges.

use predicates::prelude::*;

mod common;
use common::{iaca, scenario};

/// A closed pipe on standard output (`iaca check … | head -c1`) ends the process
/// quietly with the status of SIGPIPE, never with a panic.
#[test]
fn a_closed_pipe_ends_quietly() {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_iaca"))
        .args(["compare", &scenario("paper"), "--runs", "2"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn");
    // Close the reading end before the first line is written.
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(141), "{stderr}");
}

/// A full device on standard output is an error with a message and status 1.
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_is_an_error_not_a_panic() {
    let full = std::fs::File::options()
        .write(true)
        .open("/dev/full")
        .expect("/dev/full");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_iaca"))
        .args(["check", &scenario("paper")])
        .stdout(full)
        .output()
        .expect("run");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("No space left on device"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// An output given as a symbolic link replaces the link's target and keeps the link.
#[cfg(unix)]
#[test]
fn an_output_link_is_followed_and_kept() {
    let dir = tempfile::tempdir().expect("tempdir");
    let target = dir.path().join("result.json");
    std::fs::write(&target, "old").expect("write");
    let link = dir.path().join("latest.json");
    std::os::unix::fs::symlink("result.json", &link).expect("symlink");
    iaca()
        .args(["plan", &scenario("paper"), "--json"])
        .arg(&link)
        .assert()
        .success();
    assert!(
        std::fs::symlink_metadata(&link)
            .expect("link")
            .file_type()
            .is_symlink(),
        "the link was replaced by a file"
    );
    let text = std::fs::read_to_string(&target).expect("target");
    assert!(text.contains("\"scenario\": \"paper\""), "{text}");
}

/// A named pipe as the output is written into, not replaced by a plain file.
#[cfg(target_os = "linux")]
#[test]
fn an_output_pipe_is_written_in_place() {
    let dir = tempfile::tempdir().expect("tempdir");
    let fifo = dir.path().join("out.json");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo");
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::Builder::new()
            .name("fifo reader".into())
            .spawn(move || std::fs::read_to_string(fifo).expect("read the pipe"))
            .expect("spawn the reader")
    };
    iaca()
        .args(["plan", &scenario("paper"), "--json"])
        .arg(&fifo)
        .timeout(std::time::Duration::from_secs(60))
        .assert()
        .success();
    // The pipe first: had it been replaced, the reader would wait for ever.
    let kind = std::fs::symlink_metadata(&fifo).expect("fifo").file_type();
    assert!(
        std::os::unix::fs::FileTypeExt::is_fifo(&kind),
        "the pipe became {kind:?}"
    );
    let text = reader.join().expect("reader");
    assert!(text.contains("\"scenario\": \"paper\""), "{text}");
}

/// Two outputs on one file, or an output on the scenario, are refused before any run.
#[test]
fn outputs_that_collide_are_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let s = dir.path().join("s.toml");
    std::fs::write(&s, iaca::scenario::PAPER_TOML).expect("write");
    iaca()
        .arg("plan")
        .arg(&s)
        .arg("--json")
        .arg(&s)
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "is the scenario: it would be overwritten",
        ));
    assert_eq!(
        std::fs::read_to_string(&s).expect("read"),
        iaca::scenario::PAPER_TOML
    );
    iaca()
        .args([
            "sweep",
            &scenario("paper"),
            "--vary",
            "colony.alpha=1,2",
            "--runs",
            "1",
            "--json",
            "-",
            "--csv",
            "-",
        ])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "--json and --csv both write standard output (-)",
        ));
}

/// Seeds never wrap round past the largest.
#[test]
fn seeds_past_the_largest_are_refused() {
    let max = u64::MAX.to_string();
    iaca()
        .args(["compare", &scenario("paper"), "--runs", "3", "--seed", &max])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(format!(
            "use a seed of at most {}",
            u64::MAX - 2
        )));
    iaca()
        .args([
            "compare",
            &scenario("paper"),
            "--runs",
            "1",
            "--seed",
            &max,
            "--algorithms",
            "iaca",
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains(format!("seeds {max}..={max}")));
}

/// A rule between two keys is reported on the one the user gave.
#[test]
fn a_rule_between_two_keys_blames_the_one_given() {
    let paper = scenario("paper");
    for (args, says) in [
        (
            vec!["plan", &paper, "--tau-max", "0.1"],
            "--tau-max 0.1: must be above tau_min = 0.4",
        ),
        (
            vec!["plan", &paper, "--tau-min", "7"],
            "--tau-min 7.0: must be below tau_max = 6.0",
        ),
        (
            vec![
                "compare",
                &paper,
                "--runs",
                "1",
                "--set",
                "colony.tau_max=3",
            ],
            "`colony.tau_max` = 3.0: must be at least tau_goal = 6.0",
        ),
    ] {
        iaca()
            .args(&args)
            .assert()
            .code(1)
            .stderr(predicate::str::contains(says));
    }
    // In a file that sets only tau_max, the error points at tau_max's line.
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("s.toml");
    let text = iaca::scenario::PAPER_TOML.replacen("tau_max = 6.0", "tau_max = 0.4", 1);
    assert_ne!(
        text,
        iaca::scenario::PAPER_TOML,
        "the paper file sets tau_max"
    );
    std::fs::write(&path, &text).expect("write");
    let line = text[..text.find("tau_max = 0.4").expect("tau_max")]
        .matches('\n')
        .count()
        + 1;
    iaca()
        .arg("check")
        .arg(&path)
        .assert()
        .code(1)
        .stderr(predicate::str::contains(format!(
            "s.toml:{line}:1: `colony.tau_max` = 0.4: must be above tau_min = 0.4"
        )));
}

/// Extents and heights beyond what the model can compute are refused with their
/// range; huge and tiny numbers in summaries are written in exponent form.
#[test]
fn extreme_numbers_are_refused_or_written_short() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("s.toml");
    for (from, to, says) in [
        (
            "extent_km = [100.0, 100.0]",
            "extent_km = [1e-9, 100.0]",
            "`space.extent_km[0]` = 1e-9: must be in [0.001, 20000.0]",
        ),
        (
            "extent_km = [100.0, 100.0]",
            "extent_km = [100.0, 1e160]",
            "`space.extent_km[1]` = 1e160: must be in [0.001, 20000.0]",
        ),
        (
            "clearance_km = 0.3",
            "clearance_km = 1e308",
            "`aircraft.clearance_km` = 1e308: must be in [0.0, 1000.0]",
        ),
        (
            "ceiling_km = 4.0",
            "ceiling_km = 1e300",
            "`space.ceiling_km` = 1e300: must be in (0.0, 2000.0]",
        ),
        (
            "ceiling_km = 4.0",
            "ceiling_km = 1979-05-27T07:32:00Z",
            "invalid type: a date-time, expected f64",
        ),
    ] {
        let text = iaca::scenario::PAPER_TOML.replacen(from, to, 1);
        assert_ne!(text, iaca::scenario::PAPER_TOML, "{from}");
        std::fs::write(&path, &text).expect("write");
        iaca()
            .arg("check")
            .arg(&path)
            .assert()
            .code(1)
            .stderr(predicate::str::contains(says))
            .stderr(predicate::str::contains("panicked").not());
    }
    let text = iaca::scenario::PAPER_TOML
        .replacen("rho = 0.3", "rho = 1e-300", 1)
        .replacen("q = 60.0", "q = 1e300", 1);
    std::fs::write(&path, &text).expect("write");
    iaca()
        .arg("check")
        .arg(&path)
        .assert()
        .success()
        .stdout(predicate::str::contains("ρ 1e-300"))
        .stdout(predicate::str::contains("Q 1e300"));
}

/// A start or goal past the last node (nodes sit at i × pitch) gets a note with the
/// distance to the node it snaps to.
#[test]
fn a_point_far_from_its_node_gets_a_note() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("s.toml");
    let text = iaca::scenario::PAPER_TOML.replacen("grid = [50, 50]", "grid = [2, 2]", 1);
    let text = text.replacen("goal_km = [80.0, 80.0]", "goal_km = [100.0, 100.0]", 1);
    std::fs::write(&path, &text).expect("write");
    let out = iaca().arg("check").arg(&path).output().expect("run");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains(
            "note       the goal (100, 100) km is 70.711 km from its node, at (50, 50) km"
        ),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let paper = iaca()
        .args(["check", &scenario("paper")])
        .output()
        .expect("run");
    assert!(!String::from_utf8_lossy(&paper.stdout).contains("note"));
}

/// A negative number for an option that takes none fails with that option's own
/// message, not with clap's "unexpected argument".
#[test]
fn negative_values_name_their_option() {
    for (args, says) in [
        (
            vec!["compare", "--seed", "-1"],
            "invalid value '-1' for '--seed <SEED>'",
        ),
        (
            vec!["check", "--exact-max-states", "-5"],
            "invalid value '-5' for '--exact-max-states",
        ),
        (
            vec!["sweep", "--vary", "colony.alpha=1,2", "--shard", "-1/2"],
            "`-1/2` is not K/N",
        ),
    ] {
        let paper = scenario("paper");
        let mut full = vec![args[0], paper.as_str()];
        full.extend(&args[1..]);
        iaca()
            .args(&full)
            .assert()
            .code(1)
            .stderr(predicate::str::contains(says))
            .stderr(predicate::str::contains("unexpected argument").not());
    }
}

/// `--plus-*` flags without iaca-plus among the algorithms get a note, not silence.
#[test]
fn plus_flags_without_iaca_plus_get_a_note() {
    iaca()
        .args([
            "plan",
            &scenario("paper"),
            "-a",
            "iaca",
            "--plus-backtrack",
            "5",
        ])
        .assert()
        .success()
        .stderr(predicate::str::contains(
            "note: --plus-backtrack only affects iaca-plus, which this command does not run",
        ));
    iaca()
        .args([
            "plan",
            &scenario("paper"),
            "-a",
            "iaca-plus",
            "--plus-backtrack",
            "5",
        ])
        .assert()
        .success()
        .stderr(predicate::str::contains("note:").not());
}

/// Another tool's plan with nodes at the ends of i64 is not taken for a leg between
/// neighbours (the difference wraps round in i64); a plan with a byte-order mark
/// reads; a plan of very many bad nodes prints a bounded report.
#[test]
fn hostile_plans_are_judged_right() {
    let dir = tempfile::tempdir().expect("tempdir");
    let plan = dir.path().join("p.json");
    std::fs::write(
        &plan,
        r#"{"nodes": [[9223372036854775807, 0], [-9223372036854775808, 0]]}"#,
    )
    .expect("write");
    iaca()
        .args(["check", &scenario("easy"), "--plan"])
        .arg(&plan)
        .assert()
        .code(1)
        .stdout(predicate::str::contains(
            "joins nodes that are not grid neighbours",
        ))
        .stdout(predicate::str::contains("range:").not());
    // A node of three numbers is named as such.
    std::fs::write(&plan, r#"{"nodes": [[0, 10], [1, 11, 5]]}"#).expect("write");
    iaca()
        .args(["check", &scenario("paper"), "--plan"])
        .arg(&plan)
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "must have exactly 2 elements [i, j], found 3",
        ));
    // A byte-order mark before the JSON.
    let paper = scenario("paper");
    let out = iaca()
        .args(["plan", &paper, "--json", "-"])
        .output()
        .expect("plan");
    let mut bom = "\u{feff}".as_bytes().to_vec();
    bom.extend(&out.stdout);
    std::fs::write(&plan, bom).expect("write");
    iaca()
        .args(["check", &paper, "--plan"])
        .arg(&plan)
        .assert()
        .success()
        .stdout(predicate::str::contains("valid plan"));
    // 5 000 nodes off the grid: 200 lines shown, the rest counted.
    let nodes: Vec<String> = (0..5000).map(|k| format!("[{}, -7]", 100 + k)).collect();
    std::fs::write(&plan, format!("{{\"nodes\": [{}]}}", nodes.join(","))).expect("write");
    let out = iaca()
        .args(["check", &paper, "--plan"])
        .arg(&plan)
        .output()
        .expect("check");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stdout.lines().count() <= 202,
        "{} lines",
        stdout.lines().count()
    );
    assert!(
        stdout.contains("more (the first 200 are shown)"),
        "{stdout}"
    );
}

/// `study report` refuses data no sweep writes, and a `--sweep-seconds` that is no
/// duration, before writing anything.
#[test]
fn study_report_refuses_impossible_input() {
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/data");
    let dir = tempfile::tempdir().expect("tempdir");
    let copy = dir.path().join("data");
    // docs/data copied (its files, and its layouts folder as a whole), with one
    // sweep file's runs set to 0.
    let copied = std::process::Command::new("cp")
        .arg("-r")
        .arg(&data)
        .arg(dir.path())
        .status()
        .expect("cp");
    assert!(copied.success());
    let edited = "table1-best.json";
    let file = copy.join(edited);
    let text = std::fs::read_to_string(&file).expect("read");
    assert!(text.contains("\"runs\": 1000"), "{edited} has 1000 runs");
    std::fs::write(&file, text.replacen("\"runs\": 1000", "\"runs\": 0", 1)).expect("write");
    let out = dir.path().join("out");
    iaca()
        .args(["study", "report"])
        .arg(&copy)
        .arg("--out")
        .arg(&out)
        .assert()
        .code(1)
        .stderr(predicate::str::contains(format!("{edited}: \"runs\" is 0")));
    assert!(
        !out.join("reproduction.md").exists(),
        "written despite the error"
    );
    iaca()
        .args(["study", "report"])
        .arg(&data)
        .arg("--out")
        .arg(&out)
        .args(["--sweep-seconds", "NaN"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("must be in [0, 10000000] s"));
    assert!(!out.join("reproduction.md").exists());
}

/// `study report` is all or nothing: with a folder where one of its figures goes,
/// it fails and leaves the previous report as it was, with no staging folder behind.
#[test]
fn study_report_is_all_or_nothing() {
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/data");
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    std::fs::create_dir_all(out.join("figures/layouts.png")).expect("mkdir");
    std::fs::write(out.join("reproduction.md"), "the previous report").expect("write");
    iaca()
        .args(["study", "report"])
        .arg(&data)
        .arg("--out")
        .arg(&out)
        .args(["--trace-runs", "2", "--protocol-blocks", "0"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("layouts.png is a folder"));
    assert_eq!(
        std::fs::read_to_string(out.join("reproduction.md")).expect("read"),
        "the previous report"
    );
    assert!(
        !out.join("figures/table1.png").exists(),
        "a figure was written"
    );
    let left: Vec<_> = std::fs::read_dir(&out)
        .expect("out")
        .map(|e| e.expect("entry").file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
}

/// A scenario name reaches the terminal with its control characters written out:
/// no escape sequence (clearing the screen, colours), bell or line break gets through.
#[test]
fn control_characters_in_a_name_are_shown_escaped() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("n.toml");
    let text = std::fs::read_to_string(scenario("easy"))
        .expect("read")
        .replacen("name = \"easy\"", "name = \"a\\u001b[2J\\u0007b\\nc\"", 1);
    assert!(text.contains("\\u001b"), "the name was replaced");
    std::fs::write(&path, text).expect("write");
    let p = path.to_str().expect("utf-8");
    for args in [
        vec!["check", p],
        vec!["plan", p, "--seed", "1"],
        vec!["compare", p, "--runs", "1", "--algorithms", "iaca"],
    ] {
        let o = iaca().args(&args).output().expect("run");
        assert!(o.status.success(), "{args:?}");
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(
            !out.contains('\u{1b}') && !out.contains('\u{7}'),
            "{args:?}: {out:?}"
        );
        assert!(out.contains(r"a\u{1b}[2J\u{7}b\nc"), "{args:?}: {out}");
    }
}

/// Raising only the base altitude above the ceiling blames the base altitude (the
/// key given), in `--set` and in a sweep alike.
#[test]
fn the_base_altitude_set_alone_is_the_one_blamed() {
    let paper = scenario("paper");
    iaca()
        .args([
            "compare",
            &paper,
            "--set",
            "space.base_altitude_km=5",
            "--runs",
            "1",
        ])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "`space.base_altitude_km` = 5.0: must be below ceiling_km = 4.0 (after --set)",
        ));
    iaca()
        .args(["sweep", &paper, "--vary", "space.base_altitude_km=1,5", "--runs", "1"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "at the point space.base_altitude_km=5: `space.base_altitude_km` = 5.0: must be below ceiling_km = 4.0",
        ));
}

/// Tiny lengths print in exponent form, never as `0.000 km`.
#[test]
fn tiny_lengths_are_not_printed_as_zero() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("t.toml");
    let text = std::fs::read_to_string(scenario("paper"))
        .expect("read")
        .replacen("ceiling_km = 4.0", "ceiling_km = 1e-9", 1);
    std::fs::write(&path, text).expect("write");
    iaca()
        .args(["check", path.to_str().expect("utf-8")])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("above the ceiling 1e-9 km"));
}
