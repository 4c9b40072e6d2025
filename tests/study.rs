//! `iaca study` end to end: layouts written and read back, real `iaca sweep` output
//! rendered into the document and its figures; the iaca-plus layouts and the
//! ablation table.

mod common;

use common::{iaca, scenario};

#[test]
fn layouts_sweeps_and_report() {
    let dir = tempfile::tempdir().expect("tempdir");
    let data = dir.path().join("data");
    let layouts = data.join("layouts");
    iaca()
        .args(["study", "layouts"])
        .arg(&layouts)
        .args(["--count", "2", "--seed", "5", "--base", &scenario("paper")])
        .assert()
        .success();
    for name in ["random-5", "random-6"] {
        let s = iaca::Scenario::load(&layouts.join(format!("{name}.toml"))).expect("valid file");
        assert_eq!(s.name, name);
        assert_eq!((s.peaks.len(), s.wind_shears.len()), (8, 8));
    }
    let sweep = |scenario: &str, out: &str, statistic: &str| {
        iaca()
            .args(["sweep", scenario, "--vary", "aircraft.max_turn_deg=45,135"])
            .args(["--algorithms", "former-iaca,iaca,aca", "--runs", "3"])
            .args(["--statistic", statistic, "--json"])
            .arg(data.join(out))
            .assert()
            .success();
    };
    sweep(&scenario("paper"), "table1-best.json", "best");
    sweep(&scenario("paper"), "table1-last.json", "last");
    let layout = layouts.join("random-5.toml");
    sweep(
        layout.to_str().expect("utf-8"),
        "layout-random-5-best.json",
        "best",
    );
    let out = dir.path().join("docs");
    iaca()
        .args(["study", "report"])
        .arg(&data)
        .arg("--out")
        .arg(&out)
        .args([
            "--trace-runs",
            "2",
            "--protocol-blocks",
            "0",
            "--base",
            &scenario("paper"),
        ])
        .assert()
        .success();
    let md = std::fs::read_to_string(out.join("reproduction.md")).expect("written");
    assert!(md.contains("**Statistic `best`** (3 runs"), "{md}");
    assert!(md.contains("**Statistic `last`** (3 runs"), "{md}");
    assert!(md.contains("| random-5 |"), "{md}");
    assert!(md.contains("## 6. Verdict"), "{md}");
    for f in [
        "table1",
        "deposit",
        "pheromone_45",
        "pheromone_135",
        "layouts",
    ] {
        let path = out.join("figures").join(format!("{f}.png"));
        let img = image::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(img.width() >= 1000 && img.height() >= 400, "{f}");
    }
}

#[test]
fn a_report_without_table1_fails_with_a_message() {
    let dir = tempfile::tempdir().expect("tempdir");
    iaca()
        .args(["study", "report"])
        .arg(dir.path())
        .arg("--out")
        .arg(dir.path())
        .args(["--base", &scenario("paper")])
        .assert()
        .code(1)
        .stderr(predicates::str::contains("no Table 1 sweep"));
}

/// `study layouts --plus`: the three kinds on the grids asked for, valid scenario
/// files, the same bytes for the same seed, the shipped files for the default one.
#[test]
fn plus_layouts_are_written_and_deterministic() {
    let dir = tempfile::tempdir().expect("tempdir");
    let write = |out: &std::path::Path, seed: Option<&str>| {
        let mut cmd = iaca();
        cmd.args(["study", "layouts", "--plus"])
            .arg(out)
            .args(["--grids", "50"]);
        if let Some(s) = seed {
            cmd.args(["--seed", s]);
        }
        cmd.assert().success();
    };
    let read = |dir: &std::path::Path, file: &str| {
        std::fs::read_to_string(dir.join(file)).expect("written")
    };
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let names = ["plus-scatter-50", "plus-passages-50", "plus-slalom-50"];
    write(&a, None);
    let before: Vec<String> = names
        .iter()
        .map(|n| read(&a, &format!("{n}.toml")))
        .collect();
    // Again into the same folder (the header names it), and with another seed.
    write(&a, None);
    write(&b, Some("5"));
    let mut files: Vec<_> = std::fs::read_dir(&a)
        .expect("written")
        .map(|e| e.expect("entry").file_name())
        .collect();
    files.sort();
    assert_eq!(files.len(), 3, "{files:?}");
    let shipped_dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/plus");
    let body = |t: &str| t.lines().skip(2).collect::<Vec<_>>().join("\n");
    for (name, earlier) in names.into_iter().zip(&before) {
        let file = format!("{name}.toml");
        let text = read(&a, &file);
        assert_eq!(&text, earlier, "{name}: the same seed, the same bytes");
        assert_ne!(body(&text), body(&read(&b, &file)), "{name}: another seed");
        let s = iaca::Scenario::load(&a.join(&file)).expect("a valid scenario");
        assert_eq!(s.name, name);
        let header = text.lines().nth(1).expect("two header lines");
        assert!(
            header.starts_with("# Written by `iaca study layouts --plus ")
                && header.ends_with(" --grids 50`."),
            "{header}"
        );
        // Apart from the line naming the command, the shipped file.
        let shipped = std::fs::read_to_string(shipped_dir.join(&file)).expect("shipped");
        assert_eq!(body(&text), body(&shipped), "{name}");
        assert_eq!(text.lines().next(), shipped.lines().next());
    }
}

#[test]
fn plus_layouts_refuse_bad_input() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    for (args, message) in [
        (&["--plus", "--count", "3"][..], "cannot be used with"),
        (&["--plus", "--grids", "1"][..], "1 is not in 2..=4000"),
        (&["--grids", "50"][..], "--plus"),
    ] {
        iaca()
            .args(["study", "layouts"])
            .arg(&out)
            .args(args)
            .assert()
            .code(1)
            .stderr(predicates::str::contains(message));
    }
    // A file where the folder goes.
    let file = dir.path().join("file");
    std::fs::write(&file, "x").expect("write");
    iaca()
        .args(["study", "layouts", "--plus"])
        .arg(&file)
        .args(["--grids", "50"])
        .assert()
        .code(1)
        .stderr(predicates::str::contains("creating"));
    assert!(!out.exists(), "nothing written");
}

/// `study ablation` on one small scenario: the table's 13 rows, the same file,
/// the same counts and gaps for the same seed (times are measured).
#[test]
fn ablation_on_a_small_input() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("ablation.md");
    let table = |out: Option<&std::path::Path>| {
        let mut cmd = iaca();
        cmd.args(["study", "ablation", &scenario("easy"), "--runs", "2"]);
        if let Some(o) = out {
            cmd.arg("--out").arg(o);
        }
        let done = cmd.output().expect("ablation");
        assert_eq!(done.status.code(), Some(0), "{done:?}");
        String::from_utf8(done.stdout).expect("utf-8")
    };
    let first = table(Some(&out));
    let lines: Vec<&str> = first.lines().collect();
    assert_eq!(lines.len(), 15, "{first}");
    assert_eq!(lines[0], "| iaca-plus switches | easy |");
    assert_eq!(lines[1], "|---|---|");
    assert!(lines[2].starts_with("| none (= iaca) | 2/2, "), "{first}");
    assert!(lines[8].starts_with("| all (defaults) | 2/2, +"), "{first}");
    assert!(
        lines[14].starts_with("| all, plus_safety_km = 0 | "),
        "{first}"
    );
    assert_eq!(
        std::fs::read_to_string(&out).expect("written"),
        first,
        "the file holds the printed table"
    );
    // Runs with a path and the gap, without the times.
    let counts = |t: &str| -> Vec<String> {
        t.lines()
            .skip(2)
            .map(|l| l.split(", ").take(2).collect::<Vec<_>>().join(", "))
            .collect()
    };
    assert_eq!(counts(&table(None)), counts(&first));
}

#[test]
fn ablation_refuses_bad_input() {
    let dir = tempfile::tempdir().expect("tempdir");
    let missing = dir.path().join("missing.toml");
    iaca()
        .args(["study", "ablation"])
        .arg(&missing)
        .args(["--runs", "1"])
        .assert()
        .code(1)
        .stderr(predicates::str::contains("missing.toml"));
    iaca()
        .args(["study", "ablation", &scenario("easy"), "--runs", "0"])
        .assert()
        .code(1)
        .stderr(predicates::str::contains("0 is not in 1..=1000000"));
    let easy = scenario("easy");
    iaca()
        .args(["study", "ablation", &easy, "--runs", "1", "--out", &easy])
        .assert()
        .code(1)
        .stderr(predicates::str::contains("it would be overwritten"));
}
