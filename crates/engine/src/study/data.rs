//! The `iaca sweep --json` files the study reads, their checks, and how the study
//! sorts them by role ([`StudyData`]).
//!
//! The schema: `{"scenario", "runs", "seed", "statistic", "complete", "vary":
//! [{"key", "values"}], "points": [{"set": {KEY: value}, "results": [{"algorithm",
//! "found", "mean_km", "max_km", "min_km", "mean_ms", "ants_reached_pct"}]}]}`; the
//! lengths are `null` where no run found a path. Unknown keys are ignored.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::error::StudyError;

/// The key of the turn limit, varied by every sweep of the study.
pub const TURN_KEY: &str = "aircraft.max_turn_deg";
/// The former IACA's name in the sweep files.
pub const FORMER: &str = "former-iaca";
/// The IACA's name in the sweep files.
pub const IACA: &str = "iaca";
/// The conventional ACA's name in the sweep files.
pub const ACA: &str = "aca";

/// One `iaca sweep --json` file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SweepFile {
    /// The scenario's `name`.
    pub scenario: String,
    /// Runs per algorithm and point.
    pub runs: u32,
    /// Seed of run 0.
    pub seed: u64,
    /// `best` or `last`.
    pub statistic: String,
    /// Whether every point was run.
    #[serde(default = "yes")]
    pub complete: bool,
    /// The varied keys, in the order given.
    pub vary: Vec<Vary>,
    /// One entry per combination of values.
    pub points: Vec<Point>,
}

fn yes() -> bool {
    true
}

/// One `--vary KEY=LIST`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Vary {
    /// A scenario key path, e.g. `colony.w`.
    pub key: String,
    /// Its values.
    pub values: Vec<f64>,
}

/// One combination of the varied values and its Table 1.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Point {
    /// The value of every varied key at this point.
    pub set: BTreeMap<String, f64>,
    /// One row per algorithm.
    pub results: Vec<AlgorithmResult>,
    /// Every pair of algorithms compared seed by seed (absent in older files).
    #[serde(default)]
    pub paired: Vec<crate::stats::PairedGain>,
}

/// One row of Table 1.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct AlgorithmResult {
    /// `iaca`, `former-iaca`, `aca`, …
    pub algorithm: String,
    /// Runs that found a path.
    pub found: u32,
    /// Mean length, km (`null` when nothing was found).
    pub mean_km: Option<f64>,
    /// Longest, km.
    pub max_km: Option<f64>,
    /// Shortest, km.
    pub min_km: Option<f64>,
    /// Sample standard deviation of the lengths, km (absent in older files).
    #[serde(default)]
    pub sd_km: Option<f64>,
    /// Half-width of the 95 % interval of the mean, km (absent in older files).
    #[serde(default)]
    pub mean_ci95_km: Option<f64>,
    /// Mean wall time per run, ms.
    #[serde(default)]
    pub mean_ms: Option<f64>,
    /// Share of all ants of all iterations that reached the goal, %.
    #[serde(default)]
    pub ants_reached_pct: Option<f64>,
}

impl SweepFile {
    /// Parse and check one file's text; `name` starts every message.
    pub fn parse(text: &str, name: &str) -> Result<Self, StudyError> {
        let f: Self = serde_json::from_str(text)
            .map_err(|e| StudyError::Data(format!("{name}: not a sweep JSON file: {e}")))?;
        for p in &f.points {
            for v in &f.vary {
                if !p.set.contains_key(&v.key) {
                    return Err(StudyError::Data(format!(
                        "{name}: a point does not set the varied key `{}`",
                        v.key
                    )));
                }
            }
        }
        f.check()
            .map_err(|e| StudyError::Data(format!("{name}: {e}")))?;
        Ok(f)
    }

    /// What `iaca sweep` itself never writes otherwise: the shape `merge` checks too
    /// ([`crate::sweep::check_shape`]), then an unknown statistic, lengths that are
    /// negative, not finite or out of order (min ≤ mean ≤ max), times that are not,
    /// a share of ants outside [0, 100] %.
    fn check(&self) -> Result<(), String> {
        let vary: Vec<(&str, &[f64])> = self
            .vary
            .iter()
            .map(|v| (v.key.as_str(), v.values.as_slice()))
            .collect();
        let found = self.points.iter().flat_map(|p| {
            p.results
                .iter()
                .map(move |r| (&p.set, r.algorithm.as_str(), r.found))
        });
        crate::sweep::check_shape(self.runs, &vary, found)?;
        if !matches!(self.statistic.as_str(), "best" | "last") {
            return Err(format!(
                "\"statistic\" is \"{}\"; it is \"best\" or \"last\"",
                self.statistic
            ));
        }
        for p in &self.points {
            for r in &p.results {
                let at = || format!("the point {:?}, {}", p.set, r.algorithm);
                for (what, v) in [
                    ("mean_km", r.mean_km),
                    ("max_km", r.max_km),
                    ("min_km", r.min_km),
                ] {
                    if let Some(v) = v
                        && !(v.is_finite() && v >= 0.0)
                    {
                        return Err(format!(
                            "{}: {what} = {v} is not a length (finite, ≥ 0)",
                            at()
                        ));
                    }
                }
                if let (Some(lo), Some(mean), Some(hi)) = (r.min_km, r.mean_km, r.max_km)
                    && !(lo <= mean * (1.0 + 1e-12) && mean <= hi * (1.0 + 1e-12))
                {
                    return Err(format!(
                        "{}: mean_km = {mean} is not between min_km = {lo} and max_km = {hi}",
                        at()
                    ));
                }
                if let Some(ms) = r.mean_ms
                    && !(ms.is_finite() && ms >= 0.0)
                {
                    return Err(format!(
                        "{}: mean_ms = {ms} is not a time (finite, ≥ 0)",
                        at()
                    ));
                }
                if let Some(pct) = r.ants_reached_pct
                    && !(0.0..=100.0).contains(&pct)
                {
                    return Err(format!(
                        "{}: ants_reached_pct = {pct} is not in [0, 100]",
                        at()
                    ));
                }
            }
        }
        Ok(())
    }

    /// The varied keys, in order.
    pub fn keys(&self) -> Vec<&str> {
        self.vary.iter().map(|v| v.key.as_str()).collect()
    }

    /// The values of `key` as given.
    pub fn values(&self, key: &str) -> Vec<f64> {
        self.vary
            .iter()
            .find(|v| v.key == key)
            .map(|v| v.values.clone())
            .unwrap_or_default()
    }

    /// The paired gain of `b` over `a` at the point `at`, if the file has it.
    pub fn paired(
        &self,
        at: &[(&str, f64)],
        a: &str,
        b: &str,
    ) -> Option<&crate::stats::PairedGain> {
        self.point(at)?.paired.iter().find(|p| p.a == a && p.b == b)
    }

    /// The point where every `(key, value)` of `at` holds.
    fn point(&self, at: &[(&str, f64)]) -> Option<&Point> {
        self.points.iter().find(|p| {
            at.iter()
                .all(|(k, v)| p.set.get(*k).is_some_and(|x| (x - v).abs() < 1e-9))
        })
    }

    /// The row of `algorithm` at the point where every `(key, value)` of `at` holds.
    pub fn result(&self, at: &[(&str, f64)], algorithm: &str) -> Option<&AlgorithmResult> {
        self.point(at)?
            .results
            .iter()
            .find(|r| r.algorithm == algorithm)
    }
}

/// What the study found in its data folder, sorted by role.
#[derive(Debug, Default)]
pub struct StudyData {
    /// Table 1 on the base scenario, the turn limit varied alone; by statistic.
    pub table1: BTreeMap<String, SweepFile>,
    /// Sensitivity on the base scenario: (colony key, statistic) → the sweep that
    /// varies that key and the turn limit.
    pub sensitivity: BTreeMap<(String, String), SweepFile>,
    /// Random layouts, the turn limit varied alone: (scenario, statistic) → sweep.
    pub layouts: BTreeMap<(String, String), SweepFile>,
    /// Files that fit none of these roles.
    pub unused: Vec<PathBuf>,
}

impl StudyData {
    /// Read every `*.json` directly in `dir`, in name order; `base` is the base
    /// scenario's name.
    pub fn load(dir: &Path, base: &str) -> Result<Self, StudyError> {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(|e| StudyError::Read(format!("reading {}: {e}", dir.display())))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "json") && p.is_file())
            .collect();
        paths.sort();
        let mut data = Self::default();
        for path in paths {
            let text = read_sweep_text(&path)?;
            let file = SweepFile::parse(&text, &path.display().to_string())?;
            data.add(file, base, &path)?;
        }
        Ok(data)
    }

    /// File `file` under its role.
    pub fn add(&mut self, file: SweepFile, base: &str, path: &Path) -> Result<(), StudyError> {
        let keys = file.keys();
        let stat = file.statistic.clone();
        let dup = |what: &str| StudyError::Duplicate {
            path: path.to_owned(),
            what: what.to_owned(),
            statistic: stat.clone(),
        };
        if keys == [TURN_KEY] && file.scenario == base {
            if self.table1.contains_key(&stat) {
                return Err(dup("Table 1"));
            }
            self.table1.insert(stat, file);
        } else if keys == [TURN_KEY] && file.scenario.starts_with("random-") {
            let k = (file.scenario.clone(), stat.clone());
            if self.layouts.contains_key(&k) {
                return Err(dup(&file.scenario));
            }
            self.layouts.insert(k, file);
        } else if file.scenario == base
            && keys.len() == 2
            && keys.contains(&TURN_KEY)
            && let Some(param) = keys.iter().find(|k| k.starts_with("colony."))
        {
            let k = ((*param).to_owned(), stat.clone());
            if self.sensitivity.contains_key(&k) {
                return Err(dup(param));
            }
            self.sensitivity.insert(k, file);
        } else {
            self.unused.push(path.to_owned());
        }
        Ok(())
    }

    /// The statistics present in Table 1, `best` first.
    pub fn statistics(&self) -> Vec<String> {
        let mut s: Vec<String> = self.table1.keys().cloned().collect();
        s.sort_by_key(|k| (k != "best", k.clone()));
        s
    }

    /// The random layouts' names, by their number (`random-2` before `random-10`).
    pub fn layout_names(&self) -> Vec<String> {
        let mut names: Vec<String> = self.layouts.keys().map(|(n, _)| n.clone()).collect();
        names.sort_by_key(|n| {
            (
                n.trim_start_matches("random-")
                    .parse::<u64>()
                    .unwrap_or(u64::MAX),
                n.clone(),
            )
        });
        names.dedup();
        names
    }

    /// The colony keys of the sensitivity sweeps: w, Q, α first, then the others.
    pub fn sensitivity_params(&self) -> Vec<String> {
        let mut keys: Vec<String> = self.sensitivity.keys().map(|(k, _)| k.clone()).collect();
        keys.dedup();
        let order = |k: &String| match k.as_str() {
            "colony.w" => 0,
            "colony.q" => 1,
            "colony.alpha" => 2,
            _ => 3,
        };
        keys.sort_by_key(|k| (order(k), k.clone()));
        keys.dedup();
        keys
    }
}

/// A sweep file's text under the scenario files' rules: a regular file of at most
/// 16 MiB, UTF-8, a leading byte-order mark dropped.
fn read_sweep_text(path: &Path) -> Result<String, StudyError> {
    use crate::error::ScenarioError as E;
    let name = path.display();
    let what = "sweep file";
    let bytes = crate::scenario::read_limited(path).map_err(|e| match e {
        E::NotAFile { kind, .. } => StudyError::Read(format!(
            "{name}: cannot read the {what}: it is {kind}, not a regular file"
        )),
        E::TooLarge { size, .. } => StudyError::Read(format!(
            "{name}: cannot read the {what}: it is larger than the 16 MiB limit ({size} bytes)"
        )),
        E::Io { error, .. } => StudyError::Read(format!("{name}: cannot read the {what}: {error}")),
        other => other.into(),
    })?;
    let text = String::from_utf8(bytes)
        .map_err(|_| StudyError::Read(format!("{name}: the {what} is not UTF-8 text")))?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_owned(),
        None => text,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nulls_and_unknown_keys_are_read() {
        let text = r#"{"scenario": "paper", "runs": 3, "seed": 1, "statistic": "last",
            "complete": true, "extra": 1,
            "vary": [{"key": "aircraft.max_turn_deg", "values": [45.0]}],
            "points": [{"set": {"aircraft.max_turn_deg": 45.0}, "results": [
              {"algorithm": "aca", "found": 0, "mean_km": null, "max_km": null,
               "min_km": null, "mean_ms": 1.0, "ants_reached_pct": 0.0}]}]}"#;
        let f = SweepFile::parse(text, "t.json").unwrap();
        let r = f.result(&[(TURN_KEY, 45.0)], "aca").unwrap();
        assert_eq!((r.found, r.mean_km), (0, None));
        assert!(f.result(&[(TURN_KEY, 90.0)], "aca").is_none());
    }

    #[test]
    fn a_point_without_a_varied_key_is_refused() {
        let text = r#"{"scenario": "paper", "runs": 3, "seed": 1, "statistic": "best",
            "complete": true, "vary": [{"key": "colony.w", "values": [0.3]}],
            "points": [{"set": {}, "results": []}]}"#;
        assert!(SweepFile::parse(text, "t.json").is_err());
    }
}
