//! The report written from fixtures: the tables' values, the gains computed from
//! them, the figures' sizes, and the refusal of data without Table 1.

use std::path::Path;

use iaca::Scenario;

use super::Options;
use crate::study::render;

const FIXTURE: &str = r#"{"scenario": "paper", "runs": 10, "seed": 1, "statistic": "best",
  "complete": true,
  "vary": [{"key": "aircraft.max_turn_deg", "values": [45.0, 135.0]}],
  "points": [
    {"set": {"aircraft.max_turn_deg": 45.0}, "results": [
      {"algorithm": "former-iaca", "found": 10, "mean_km": 140.0, "max_km": 150.0, "min_km": 130.0, "mean_ms": 1.2, "ants_reached_pct": 50.0},
      {"algorithm": "iaca", "found": 10, "mean_km": 133.0, "max_km": 147.0, "min_km": 117.0, "mean_ms": 1.3, "ants_reached_pct": 60.0},
      {"algorithm": "aca", "found": 7, "mean_km": 170.5, "max_km": 240.0, "min_km": 126.0, "mean_ms": 1.3, "ants_reached_pct": 5.0}]},
    {"set": {"aircraft.max_turn_deg": 135.0}, "results": [
      {"algorithm": "former-iaca", "found": 10, "mean_km": 160.0, "max_km": 170.0, "min_km": 150.0, "mean_ms": 1.2, "ants_reached_pct": 50.0},
      {"algorithm": "iaca", "found": 10, "mean_km": 140.0, "max_km": 150.0, "min_km": 120.0, "mean_ms": 1.3, "ants_reached_pct": 60.0},
      {"algorithm": "aca", "found": 0, "mean_km": null, "max_km": null, "min_km": null, "mean_ms": 1.3, "ants_reached_pct": 0.0}]}
  ]}"#;

fn sensitivity_fixture() -> String {
    let mut points = Vec::new();
    for w in [0.1, 0.5] {
        for t in [45.0, 135.0] {
            points.push(format!(
                r#"{{"set": {{"colony.w": {w}, "aircraft.max_turn_deg": {t}}}, "results": [
                  {{"algorithm": "former-iaca", "found": 5, "mean_km": 150.0, "max_km": 160.0, "min_km": 140.0, "mean_ms": 1.0, "ants_reached_pct": 1.0}},
                  {{"algorithm": "iaca", "found": 5, "mean_km": {}, "max_km": 150.0, "min_km": 130.0, "mean_ms": 1.0, "ants_reached_pct": 1.0}}]}}"#,
                150.0 - 15.0 * w
            ));
        }
    }
    format!(
        r#"{{"scenario": "paper", "runs": 5, "seed": 7, "statistic": "best", "complete": true,
          "vary": [{{"key": "colony.w", "values": [0.1, 0.5]}}, {{"key": "aircraft.max_turn_deg", "values": [45.0, 135.0]}}],
          "points": [{}]}}"#,
        points.join(",")
    )
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert!(bytes.len() > 1000, "{} is nearly empty", path.display());
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let img = image::load_from_memory(&bytes).unwrap();
    (img.width(), img.height())
}

#[test]
fn renders_the_fixture() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    std::fs::create_dir_all(&data).unwrap();
    std::fs::write(data.join("table1-best.json"), FIXTURE).unwrap();
    std::fs::write(data.join("sens-w-best.json"), sensitivity_fixture()).unwrap();
    std::fs::write(
        data.join("other.json"),
        FIXTURE.replace("\"paper\"", "\"maze\""),
    )
    .unwrap();
    let out = dir.path().join("docs");
    let opts = Options {
        trace_runs: 2,
        sweep_seconds: Some(12.0),
        base_path: "scenarios/paper.toml".into(),
        protocol_blocks: 1,
    };
    let written = render(&data, &out, &Scenario::paper(), &opts).unwrap();
    let md = std::fs::read_to_string(out.join("reproduction.md")).unwrap();
    // The table's values and the gains computed from them: (140 − 133)/140 = 5.00 %,
    // (150 − 147)/150 = 2.00 %, (130 − 117)/130 = 10.00 %; at 135°: 12.50 %.
    assert!(md.contains("| 45° | 140.00 / 150.00 / 130.00 (10/10) | 133.00 / 147.00 / 117.00 (10/10) | +5.00 % / +2.00 % / +10.00 % | — | 7/10 |"), "{md}");
    assert!(md.contains("+12.50 % / +11.76 % / +20.00 %"), "{md}");
    // A null row prints as a dash, and the ACA statement follows the data.
    assert!(md.contains("| 135° | 0/10 | — |"), "{md}");
    assert!(
        md.contains(
            "The paper's statement that the ACA finds no feasible path holds here only at 135°."
        ),
        "{md}"
    );
    // The sensitivity table: w = 0.5 gives (150 − 142.5)/150 = 5.00 %.
    assert!(md.contains("| 0.5 | +5.00 % | +5.00 % |"), "{md}");
    assert!(md.contains("| 0.1 | +1.00 % | +1.00 % |"), "{md}");
    assert!(md.contains("The sweeps took 12 s"), "{md}");
    // The paper's protocol: one block of 100 runs at each turn limit, both statistics.
    assert!(
        md.contains("## The paper's protocol: 1 tables of 100 runs"),
        "{md}"
    );
    assert!(
        md.contains("| 45° | `best` |") && md.contains("| 45° | `last` |"),
        "{md}"
    );
    assert!(
        md.contains("**Timing.**") && md.contains("**Figures 1–2.**"),
        "{md}"
    );
    assert!(md.contains("other.json"), "the unused file is named: {md}");
    // Figures: the stated size, non-empty PNGs.
    for (name, size) in [
        ("table1.png", (1200, 480)),
        ("deposit.png", (1000, 560)),
        ("pheromone_45.png", (1500, 440)),
        ("pheromone_135.png", (1500, 440)),
        ("sensitivity.png", (520, 520)),
        ("protocol.png", (1500, 520)),
        ("figures_1_2.png", (1400, 700)),
    ] {
        let path = out.join("figures").join(name);
        assert!(written.contains(&path), "{name} not reported");
        assert_eq!(png_size(&path), size, "{name}");
        assert!(md.contains(&format!("figures/{name}")), "{name} not linked");
    }
    assert!(!out.join("figures/layouts.png").exists());
}

#[test]
fn without_table1_it_refuses() {
    let dir = tempfile::tempdir().unwrap();
    let opts = Options {
        trace_runs: 1,
        sweep_seconds: None,
        base_path: "p".into(),
        protocol_blocks: 0,
    };
    let err = render(dir.path(), dir.path(), &Scenario::paper(), &opts).unwrap_err();
    assert!(err.to_string().contains("no Table 1 sweep"), "{err}");
}
