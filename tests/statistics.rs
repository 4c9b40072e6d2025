//! The statistics `compare` and `sweep` report, recomputed by hand from their own
//! per-run rows (`--per-run`): each algorithm's SD and the 95 % interval of its mean,
//! and each pair's gain seed by seed with its interval; the same on one thread and two.

mod common;

use common::*;
use serde_json::Value;

/// Student's t at 0.975 for the degrees of freedom used here (tables).
fn t_975(df: usize) -> f64 {
    match df {
        29 => 2.045_229_642,
        9 => 2.262_157_163,
        _ => panic!("no table entry for {df}"),
    }
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn sd(v: &[f64]) -> f64 {
    let m = mean(v);
    (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

/// Per-run rows: (seed, algorithm, length) for runs that found a path.
fn rows(csv: &str, header: &str) -> Vec<(u64, String, Option<f64>, Option<f64>)> {
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(header));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let n = f.len();
            let [seed, alg, found, length, last, ms] =
                [f[n - 6], f[n - 5], f[n - 4], f[n - 3], f[n - 2], f[n - 1]];
            assert!(ms.parse::<f64>().expect("ms") >= 0.0);
            let length = length.parse::<f64>().ok();
            assert_eq!(found == "1", length.is_some(), "{l}");
            (
                seed.parse().expect("seed"),
                alg.to_owned(),
                length,
                last.parse::<f64>().ok(),
            )
        })
        .collect()
}

/// Guards `compare --per-run` and the intervals: one row per run and algorithm with
/// its seed; `sd_km`, `mean_ci95_km` and every `paired` entry recomputed from those
/// rows match the JSON; the table prints them.
#[test]
fn compare_reports_intervals_that_the_per_run_rows_reproduce() {
    let dir = tempfile::tempdir().expect("tempdir");
    let per_run = dir.path().join("runs.csv");
    let json = dir.path().join("c.json");
    let runs = 30;
    let o = iaca()
        .args([
            "compare",
            &scenario("paper"),
            "--runs",
            &runs.to_string(),
            "--seed",
            "7",
            "--algorithms",
            "former-iaca,iaca,optimal",
            "--per-run",
            per_run.to_str().expect("path"),
            "--json",
            json.to_str().expect("path"),
        ])
        .output()
        .expect("run");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("± 95 %") && table.contains("sd km"),
        "{table}"
    );
    assert!(table.contains("iaca vs former-iaca: "), "{table}");
    let csv = std::fs::read_to_string(&per_run).expect("per-run csv");
    let rows = rows(&csv, "seed,algorithm,found,length_km,last_km,ms");
    assert_eq!(rows.len(), 3 * runs);
    let j: Value = serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).unwrap();
    let lengths = |alg: &str| -> Vec<Option<f64>> {
        let v: Vec<Option<f64>> = rows.iter().filter(|r| r.1 == alg).map(|r| r.2).collect();
        let seeds: Vec<u64> = rows.iter().filter(|r| r.1 == alg).map(|r| r.0).collect();
        assert_eq!(
            seeds,
            (7..7 + runs as u64).collect::<Vec<_>>(),
            "{alg}'s seeds"
        );
        v
    };
    for r in j["results"].as_array().expect("results") {
        let alg = r["algorithm"].as_str().expect("name");
        let found: Vec<f64> = lengths(alg).into_iter().flatten().collect();
        assert_eq!(r["found"].as_u64(), Some(found.len() as u64));
        let want_sd = sd(&found);
        let got_sd = r["sd_km"].as_f64().expect("sd_km");
        assert!(
            (got_sd - want_sd).abs() < 1e-9 * (1.0 + want_sd),
            "{alg}: {got_sd} vs {want_sd}"
        );
        let want_ci = t_975(found.len() - 1) * want_sd / (found.len() as f64).sqrt();
        let got_ci = r["mean_ci95_km"].as_f64().expect("mean_ci95_km");
        assert!(
            (got_ci - want_ci).abs() < 1e-6 * (1.0 + want_ci),
            "{alg}: {got_ci} vs {want_ci}"
        );
        assert!(
            (r["mean_km"].as_f64().expect("mean") - mean(&found)).abs() < 1e-9,
            "{alg}'s mean"
        );
    }
    let paired = j["paired"].as_array().expect("paired");
    assert_eq!(paired.len(), 3, "every pair of three");
    for p in paired {
        let (a, b) = (p["a"].as_str().unwrap(), p["b"].as_str().unwrap());
        let pairs: Vec<(f64, f64)> = lengths(a)
            .into_iter()
            .zip(lengths(b))
            .filter_map(|(x, y)| Some((x?, y?)))
            .collect();
        assert_eq!(p["n"].as_u64(), Some(pairs.len() as u64), "{a} {b}");
        let la: Vec<f64> = pairs.iter().map(|q| q.0).collect();
        let d: Vec<f64> = pairs.iter().map(|q| q.0 - q.1).collect();
        let gain = 100.0 * mean(&d) / mean(&la);
        assert!(
            (p["gain_pct"].as_f64().unwrap() - gain).abs() < 1e-9,
            "{a} {b}"
        );
        let h = 100.0 * t_975(pairs.len() - 1) * sd(&d) / (pairs.len() as f64).sqrt() / mean(&la);
        assert!(
            (p["gain_ci95_pct"].as_f64().unwrap() - h).abs() < 1e-6 * (1.0 + h),
            "{a} {b}: {} vs {h}",
            p["gain_ci95_pct"]
        );
    }
}

/// Guards determinism: the statistics and the per-run lengths are the same on one
/// thread and on two (only the times differ).
#[test]
fn the_statistics_are_the_same_on_any_number_of_threads() {
    let out = |threads: &str| {
        let o = iaca()
            .args([
                "compare",
                &scenario("paper"),
                "--runs",
                "12",
                "--algorithms",
                "former-iaca,iaca",
                "--threads",
                threads,
                "--json",
                "-",
            ])
            .output()
            .expect("run");
        assert!(o.status.success());
        let mut j: Value = serde_json::from_slice(&o.stdout).expect("json");
        for r in j["results"].as_array_mut().unwrap() {
            r["mean_ms"] = Value::Null;
        }
        j
    };
    assert_eq!(out("1"), out("2"));
}

/// Guards `sweep --per-run` and the sweep's intervals: the rows carry the varied key,
/// and each point's `sd_km`, `mean_ci95_km` and `paired` entry match them.
#[test]
fn sweep_reports_intervals_per_point_and_writes_every_run() {
    let dir = tempfile::tempdir().expect("tempdir");
    let per_run = dir.path().join("runs.csv");
    let json = dir.path().join("s.json");
    let o = iaca()
        .args([
            "sweep",
            &scenario("paper"),
            "--vary",
            "colony.q0=0.5,0.9",
            "--runs",
            "10",
            "--algorithms",
            "former-iaca,iaca",
            "--per-run",
            per_run.to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
        ])
        .output()
        .expect("run");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(&per_run).expect("csv");
    let all = rows(&csv, "colony.q0,seed,algorithm,found,length_km,last_km,ms");
    assert_eq!(all.len(), 2 * 2 * 10);
    let j: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    for p in j["points"].as_array().unwrap() {
        let q0 = p["set"]["colony.q0"].as_f64().unwrap();
        // The rows of this point: their first column is the varied key's value.
        let point_rows: Vec<_> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse::<f64>().unwrap())
            .zip(all.iter())
            .filter(|(x, _)| *x == q0)
            .map(|(_, r)| r.clone())
            .collect();
        assert_eq!(point_rows.len(), 20);
        let of = |alg: &str| -> Vec<Option<f64>> {
            point_rows
                .iter()
                .filter(|r| r.1 == alg)
                .map(|r| r.2)
                .collect()
        };
        for r in p["results"].as_array().unwrap() {
            let found: Vec<f64> = of(r["algorithm"].as_str().unwrap())
                .into_iter()
                .flatten()
                .collect();
            let want = t_975(found.len() - 1) * sd(&found) / (found.len() as f64).sqrt();
            assert!((r["mean_ci95_km"].as_f64().unwrap() - want).abs() < 1e-6 * (1.0 + want));
        }
        let pr = &p["paired"][0];
        assert_eq!(
            (pr["a"].as_str(), pr["b"].as_str()),
            (Some("former-iaca"), Some("iaca"))
        );
        let pairs: Vec<(f64, f64)> = of("former-iaca")
            .into_iter()
            .zip(of("iaca"))
            .filter_map(|(x, y)| Some((x?, y?)))
            .collect();
        let d: Vec<f64> = pairs.iter().map(|q| q.0 - q.1).collect();
        let la: Vec<f64> = pairs.iter().map(|q| q.0).collect();
        assert!((pr["gain_pct"].as_f64().unwrap() - 100.0 * mean(&d) / mean(&la)).abs() < 1e-9);
    }
}
