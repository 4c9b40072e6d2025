//! Scenario files: the TOML schema (in kilometres and degrees), parsing with
//! line/column errors, validation with allowed ranges, and atomic saving.
//!
//! This is the only engine module that touches the file system.

use std::io::Write;
use std::ops::Range;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Invalid, KeyPath, KeySeg, Location, SaveError, ScenarioError};
use crate::params::{ColonyParams, Interval, fmt_num};
use crate::world::World;

/// A complete planning problem: space, mission, aircraft, threats and colony parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Human-readable name.
    pub name: String,
    /// The task space and its grid.
    pub space: Space,
    /// Start and goal.
    pub mission: Mission,
    /// Flight-performance limits.
    pub aircraft: Aircraft,
    /// Gaussian peaks of eq. (1).
    #[serde(default, rename = "peak")]
    pub peaks: Vec<Peak>,
    /// Wind-shear cylinders.
    #[serde(default, rename = "wind_shear")]
    pub wind_shears: Vec<WindShear>,
    /// Colony parameters (the paper's values where the file is silent).
    #[serde(default)]
    pub colony: ColonyParams,
}

/// The task space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Space {
    /// Ground extent `[X, Y]` in km.
    pub extent_km: [f64; 2],
    /// Highest allowed flight altitude in km.
    pub ceiling_km: f64,
    /// Grid nodes `[nx, ny]`.
    pub grid: [u32; 2],
    /// z0 of eq. (1).
    #[serde(default)]
    pub base_altitude_km: f64,
}

/// Start and goal on the ground plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mission {
    /// Start `[x, y]` in km (snapped to the nearest node).
    pub start_km: [f64; 2],
    /// Goal `[x, y]` in km (snapped to the nearest node).
    pub goal_km: [f64; 2],
}

/// Fixed-wing flight-performance limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Aircraft {
    /// Height above terrain set directly at every node (the paper's direct height setting).
    pub clearance_km: f64,
    /// Largest heading change between two legs.
    pub max_turn_deg: f64,
    /// Steepest climb angle of a leg.
    pub max_climb_deg: f64,
    /// Steepest dive angle of a leg.
    pub max_dive_deg: f64,
    /// Longest horizontal path.
    pub max_range_km: f64,
}

/// A Gaussian peak of eq. (1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Peak {
    /// `(x_m, y_m)` in km.
    pub center_km: [f64; 2],
    /// h_m in km.
    pub height_km: f64,
    /// `(x_sm, y_sm)` in km.
    pub spread_km: [f64; 2],
}

/// A wind-shear cylinder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindShear {
    /// `(x_wm, y_wm)` in km.
    pub center_km: [f64; 2],
    /// r_m in km.
    pub radius_km: f64,
    /// h'_m, the top of the cylinder, in km.
    pub height_km: f64,
}

/// The largest grid side we accept (a 4000 × 4000 grid already needs ~1 GB).
pub const MAX_GRID_SIDE: u32 = 4000;

/// The paper scenario, embedded so the app and the tests work from any directory.
pub const PAPER_TOML: &str = include_str!("../scenarios/paper.toml");

impl Scenario {
    /// The built-in paper scenario (Section 4 set-up).
    ///
    /// ```
    /// let s = iaca::Scenario::paper();
    /// assert_eq!(s.space.grid, [50, 50]);
    /// assert_eq!(s.peaks.len(), 8);
    /// ```
    #[expect(clippy::missing_panics_doc, reason = "the embedded file is tested")]
    pub fn paper() -> Self {
        #[expect(clippy::expect_used, reason = "the embedded file is covered by tests")]
        Self::from_toml_str(PAPER_TOML, "paper.toml").expect("embedded paper scenario is valid")
    }

    /// Read and validate a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parse and validate scenario text; `file` names it in error messages.
    ///
    /// ```
    /// let bad = iaca::scenario::PAPER_TOML.replace("rho = 0.3", "rho = 1.5");
    /// let err = iaca::Scenario::from_toml_str(&bad, "x.toml").unwrap_err().to_string();
    /// assert!(err.starts_with("x.toml:"), "{err}");
    /// assert!(err.contains("`colony.rho` = 1.5: must be in (0.0, 1.0)"), "{err}");
    /// ```
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, ScenarioError> {
        let scenario: Self = toml::from_str(text).map_err(|e| ScenarioError::Syntax {
            location: location_of(text, file, e.span().map_or(0, |s| s.start)),
            message: e.message().trim_end().to_owned(),
        })?;
        scenario
            .validate_all()
            .map_err(|invalid| ScenarioError::Invalid {
                location: location_of(text, file, span_of_key(text, &invalid.key)),
                invalid,
            })?;
        Ok(scenario)
    }

    /// Every rule of the schema plus the world checks (start and goal not blocked).
    pub fn validate_all(&self) -> Result<(), Invalid> {
        self.world().map(|_| ())
    }

    /// Validate everything and build the [`World`] (one pass: the world is the last check).
    pub fn world(&self) -> Result<World, Invalid> {
        self.validate()?;
        World::new(self)
    }

    /// The schema's range rules (not the world checks; see [`Scenario::validate_all`]).
    pub fn validate(&self) -> Result<(), Invalid> {
        let k = KeyPath::keys;
        let s = &self.space;
        for (axis, v) in s.extent_km.iter().enumerate() {
            Interval::POSITIVE.check(
                KeyPath(vec![
                    KeySeg::Key("space"),
                    KeySeg::Key("extent_km"),
                    KeySeg::Index(axis),
                ]),
                *v,
            )?;
        }
        Interval::open(s.base_altitude_km, f64::INFINITY)
            .check(k(&["space", "ceiling_km"]), s.ceiling_km)
            .map_err(|mut e| {
                e.reason.push_str(" (above base_altitude_km)");
                e
            })?;
        Interval::closed(-1.0e3, 1.0e3)
            .check(k(&["space", "base_altitude_km"]), s.base_altitude_km)?;
        for (axis, n) in s.grid.iter().enumerate() {
            if !(2..=MAX_GRID_SIDE).contains(n) {
                return Err(Invalid {
                    key: KeyPath(vec![
                        KeySeg::Key("space"),
                        KeySeg::Key("grid"),
                        KeySeg::Index(axis),
                    ]),
                    value: n.to_string(),
                    reason: format!("must be in [2, {MAX_GRID_SIDE}] nodes"),
                });
            }
        }
        for (name, p) in [
            ("start_km", self.mission.start_km),
            ("goal_km", self.mission.goal_km),
        ] {
            let inside =
                (0.0..=s.extent_km[0]).contains(&p[0]) && (0.0..=s.extent_km[1]).contains(&p[1]);
            if !inside {
                return Err(Invalid {
                    key: k(&["mission", name]),
                    value: fmt_pair(p),
                    reason: format!(
                        "lies outside the area [0, {}] × [0, {}] km",
                        fmt_num(s.extent_km[0]),
                        fmt_num(s.extent_km[1])
                    ),
                });
            }
        }
        let a = &self.aircraft;
        Interval::NON_NEGATIVE.check(k(&["aircraft", "clearance_km"]), a.clearance_km)?;
        Interval::left_open(0.0, 180.0).check(k(&["aircraft", "max_turn_deg"]), a.max_turn_deg)?;
        Interval::open(0.0, 90.0).check(k(&["aircraft", "max_climb_deg"]), a.max_climb_deg)?;
        Interval::open(0.0, 90.0).check(k(&["aircraft", "max_dive_deg"]), a.max_dive_deg)?;
        Interval::POSITIVE.check(k(&["aircraft", "max_range_km"]), a.max_range_km)?;
        for (i, p) in self.peaks.iter().enumerate() {
            p.validate(i)?;
        }
        for (i, w) in self.wind_shears.iter().enumerate() {
            w.validate(i)?;
        }
        self.colony.validate().map_err(|e| e.0)
    }

    /// The scenario as TOML text that [`Scenario::from_toml_str`] reads back to the same value.
    pub fn to_toml_string(&self) -> String {
        // Serialising plain structs of numbers, strings and arrays cannot fail.
        toml::to_string_pretty(self).unwrap_or_default()
    }

    /// Save atomically: write a temporary file in the same folder, flush and sync it,
    /// keep the previous version as `<name>.bak` (also replaced atomically), then rename
    /// over the target. On any failure, or a kill at any moment, the previous file is intact.
    pub fn save(&self, path: &Path) -> Result<(), SaveError> {
        let err = |source| SaveError {
            path: path.to_owned(),
            source,
        };
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let file_name = path.file_name().ok_or_else(|| {
            err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "not a file name",
            ))
        })?;
        let tmp = dir.join(format!(
            ".{}.tmp-{}",
            file_name.to_string_lossy(),
            std::process::id()
        ));
        let write = || -> std::io::Result<()> {
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(self.to_toml_string().as_bytes())?;
            f.sync_all()
        };
        if let Err(e) = write() {
            let _ = std::fs::remove_file(&tmp);
            return Err(err(e));
        }
        if path.exists() {
            // The previous version becomes NAME.bak, atomically too: a hard link (or a
            // synced copy where links are not supported) under a temporary name, renamed.
            let bak = dir.join(format!("{}.bak", file_name.to_string_lossy()));
            let bak_tmp = dir.join(format!(
                ".{}.bak-{}",
                file_name.to_string_lossy(),
                std::process::id()
            ));
            let keep = || -> std::io::Result<()> {
                let _ = std::fs::remove_file(&bak_tmp);
                if std::fs::hard_link(path, &bak_tmp).is_err() {
                    std::fs::copy(path, &bak_tmp)?;
                    std::fs::File::open(&bak_tmp)?.sync_all()?;
                }
                std::fs::rename(&bak_tmp, &bak)
            };
            if let Err(e) = keep() {
                let _ = std::fs::remove_file(&bak_tmp);
                let _ = std::fs::remove_file(&tmp);
                return Err(err(e));
            }
        }
        std::fs::rename(&tmp, path).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            err(e)
        })
    }
}

impl Peak {
    /// Check this peak (number `index` in the file).
    pub fn validate(&self, index: usize) -> Result<(), Invalid> {
        let key = |k| KeyPath::indexed("peak", index, k);
        check_point(key("center_km"), self.center_km)?;
        Interval::closed(0.0, 1.0e3).check(key("height_km"), self.height_km)?;
        for v in self.spread_km {
            Interval::POSITIVE.check(key("spread_km"), v)?;
        }
        Ok(())
    }
}

impl WindShear {
    /// Check this wind-shear area (number `index` in the file).
    pub fn validate(&self, index: usize) -> Result<(), Invalid> {
        let key = |k| KeyPath::indexed("wind_shear", index, k);
        check_point(key("center_km"), self.center_km)?;
        Interval::POSITIVE.check(key("radius_km"), self.radius_km)?;
        Interval::closed(0.0, 1.0e3).check(key("height_km"), self.height_km)
    }
}

fn check_point(key: KeyPath, p: [f64; 2]) -> Result<(), Invalid> {
    if p.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Invalid {
            key,
            value: fmt_pair(p),
            reason: "must be finite".into(),
        })
    }
}

/// `[x, y]` as written in a file.
pub fn fmt_pair(p: [f64; 2]) -> String {
    format!("[{}, {}]", fmt_num(p[0]), fmt_num(p[1]))
}

/// 1-based line and column of byte `offset` in `text`.
fn location_of(text: &str, file: &str, offset: usize) -> Location {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = text
        .get(line_start..offset)
        .map_or(1, |s| s.chars().count() + 1);
    Location {
        file: file.to_owned(),
        line,
        column,
    }
}

/// Byte offset of the deepest part of `key` that the text spells out: the key
/// itself if present, else its enclosing table (a defaulted key), else 0.
fn span_of_key(text: &str, key: &KeyPath) -> usize {
    use toml::de::{DeTable, DeValue};
    let Ok(root) = DeTable::parse(text) else {
        return 0;
    };
    let mut best: Range<usize> = 0..0;
    let mut table: Option<&DeTable<'_>> = Some(root.get_ref());
    let mut value: Option<&DeValue<'_>> = None;
    for seg in &key.0 {
        match seg {
            KeySeg::Key(name) => {
                let Some(t) = table.take().or(match value {
                    Some(DeValue::Table(t)) => Some(t),
                    _ => None,
                }) else {
                    break;
                };
                let Some((k, v)) = t.iter().find(|(k, _)| k.get_ref().as_ref() == *name) else {
                    break;
                };
                best = k.span();
                value = Some(v.get_ref());
            }
            KeySeg::Index(i) => {
                let Some(DeValue::Array(a)) = value else {
                    break;
                };
                let Some(item) = a.get(*i) else { break };
                best = item.span();
                value = Some(item.get_ref());
            }
        }
    }
    best.start
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn location_counts_lines_and_columns() {
        let t = "a = 1\nbb = 2\n";
        let l = location_of(t, "f", t.find("2").unwrap_or(0));
        assert_eq!((l.line, l.column), (2, 6));
    }

    #[test]
    fn span_points_at_indexed_key() {
        let t = "name='x'\n[[peak]]\nheight_km = 1\n[[peak]]\nheight_km = 2\n";
        let off = span_of_key(t, &KeyPath::indexed("peak", 1, "height_km"));
        let l = location_of(t, "f", off);
        assert_eq!((l.line, l.column), (5, 1));
    }

    #[test]
    fn round_trip_keeps_the_scenario() {
        let s = Scenario::paper();
        let back = Scenario::from_toml_str(&s.to_toml_string(), "rt").unwrap();
        assert_eq!(s, back);
    }
}
