//! `iaca study` end to end: layouts written and read back, real `iaca sweep` output
//! rendered into the document and its figures.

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
        .args(["--trace-runs", "2", "--base", &scenario("paper")])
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
