//! Scenario files: the TOML schema (in kilometres and degrees), parsing with
//! line/column errors, validation with allowed ranges, and atomic saving.
//!
//! This and [`crate::dem`] (the DEM a scenario names) are the engine modules that read
//! the file system; [`crate::output`] writes it.

use std::fmt::{self, Write as _};
use std::io::Read;
use std::marker::PhantomData;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::de::{self, Deserializer, IgnoredAny, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};

use crate::dem::{Dem, DemFill};
use crate::error::{Invalid, KeyPath, KeySeg, Location, SaveError, ScenarioError};
use crate::geo::GeoRef;
use crate::keys::{Key, Section};
use crate::output::Backup;
use crate::params::{ColonyParams, Interval, fmt_num};
use crate::world::World;

/// A complete planning problem: space, mission, aircraft, threats and colony parameters.
///
/// In the file, the space's DEM ([`Space::terrain`]) is the top-level `[terrain]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "ScenarioFile", into = "ScenarioFile")]
pub struct Scenario {
    /// Human-readable name.
    pub name: String,
    /// Where the scenario lies on the Earth (`[geo]`, optional): used by the exports,
    /// and to place a DEM.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geo: Option<GeoRef>,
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
    #[serde(deserialize_with = "extent")]
    pub extent_km: [f64; 2],
    /// Highest allowed flight altitude in km.
    pub ceiling_km: f64,
    /// Grid nodes `[nx, ny]`.
    #[serde(deserialize_with = "grid")]
    pub grid: [u32; 2],
    /// z0 of eq. (1).
    #[serde(default)]
    pub base_altitude_km: f64,
    /// The ground from a digital elevation model (the file's `[terrain]` table,
    /// optional; needs `[geo]`).
    #[serde(skip)]
    pub terrain: Option<TerrainSource>,
}

/// A scenario as written in a file: [`Scenario`] with the space's `[terrain]` as a
/// top-level table.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    geo: Option<GeoRef>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    terrain: Option<TerrainSource>,
    space: Space,
    mission: Mission,
    aircraft: Aircraft,
    #[serde(default, rename = "peak")]
    peaks: Vec<Peak>,
    #[serde(default, rename = "wind_shear")]
    wind_shears: Vec<WindShear>,
    #[serde(default)]
    colony: ColonyParams,
}

impl From<ScenarioFile> for Scenario {
    fn from(f: ScenarioFile) -> Self {
        let mut space = f.space;
        space.terrain = f.terrain;
        Self {
            name: f.name,
            geo: f.geo,
            space,
            mission: f.mission,
            aircraft: f.aircraft,
            peaks: f.peaks,
            wind_shears: f.wind_shears,
            colony: f.colony,
        }
    }
}

impl From<Scenario> for ScenarioFile {
    fn from(s: Scenario) -> Self {
        let mut space = s.space;
        let terrain = space.terrain.take();
        Self {
            name: s.name,
            geo: s.geo,
            terrain,
            space,
            mission: s.mission,
            aircraft: s.aircraft,
            peaks: s.peaks,
            wind_shears: s.wind_shears,
            colony: s.colony,
        }
    }
}

impl Space {
    /// Node spacing `[X/nx, Y/ny]`, km (the [`World`]'s).
    pub fn pitch_km(&self) -> [f64; 2] {
        [
            self.extent_km[0] / f64::from(self.grid[0]),
            self.extent_km[1] / f64::from(self.grid[1]),
        ]
    }
}

/// `[terrain]`: the ground from a digital elevation model ([`crate::dem`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TerrainSource {
    /// The DEM file as written: relative to the scenario file's folder, or absolute.
    pub dem: String,
    /// What to do with void samples (`"none"`, the default, or `"nearest"`).
    #[serde(default, skip_serializing_if = "DemFill::is_none")]
    pub dem_fill: DemFill,
    /// The DEM as read ([`Scenario::read_dem`]); not part of the file.
    #[serde(skip)]
    pub loaded: LoadedDem,
}

impl TerrainSource {
    /// A `[terrain]` naming `dem`, not read yet.
    pub fn new(dem: impl Into<String>, dem_fill: DemFill) -> Self {
        Self {
            dem: dem.into(),
            dem_fill,
            loaded: LoadedDem::default(),
        }
    }
}

/// A DEM read for a scenario, shared by its clones. Two are equal when they were read
/// from the same file (the samples are not compared).
#[derive(Debug, Clone, Default)]
pub struct LoadedDem(Option<Arc<Dem>>);

impl LoadedDem {
    /// The DEM, once read.
    pub fn dem(&self) -> Option<&Arc<Dem>> {
        self.0.as_ref()
    }
    /// A DEM read elsewhere.
    pub fn new(dem: Arc<Dem>) -> Self {
        Self(Some(dem))
    }
}

impl PartialEq for LoadedDem {
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b) || a.path() == b.path(),
            (None, None) => true,
            _ => false,
        }
    }
}

/// Why a `[terrain]` without `[geo]` is refused.
pub(crate) const DEM_NEEDS_GEO: &str =
    "a DEM needs `[geo]` (origin_lat_deg, origin_lon_deg, origin_amsl_m) to place the grid on it";

/// Start and goal on the ground plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mission {
    /// Start `[x, y]` in km (snapped to the nearest node).
    #[serde(deserialize_with = "xy")]
    pub start_km: [f64; 2],
    /// Goal `[x, y]` in km (snapped to the nearest node).
    #[serde(deserialize_with = "xy")]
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
    /// True airspeed of the flyable track (no wind), m/s.
    #[serde(default = "default_airspeed_m_s")]
    pub airspeed_m_s: f64,
    /// Steepest bank angle of a level coordinated turn: with the airspeed it sets the
    /// track's minimum turn radius.
    #[serde(default = "default_max_bank_deg")]
    pub max_bank_deg: f64,
    /// 1: the planners plan for the flyable track, taking a turn only where its fillet
    /// of the minimum turn radius fits beside the previous turn's; 0 (the default):
    /// the paper's turn rule only.
    #[serde(default)]
    pub plan_for_track: u32,
}

/// The airspeed of a file that gives none, m/s.
pub const DEFAULT_AIRSPEED_M_S: f64 = 25.0;
/// The largest bank angle of a file that gives none.
pub const DEFAULT_MAX_BANK_DEG: f64 = 30.0;
/// Standard gravity, m/s² (the turn radius's g).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

fn default_airspeed_m_s() -> f64 {
    DEFAULT_AIRSPEED_M_S
}

fn default_max_bank_deg() -> f64 {
    DEFAULT_MAX_BANK_DEG
}

impl Aircraft {
    /// The minimum turn radius of a level coordinated turn, R = v² / (g · tan φ), km
    /// (110 m at 25 m/s and 30°).
    ///
    /// ```
    /// let a = iaca::Scenario::paper().aircraft;
    /// assert!((a.min_turn_radius_km() - 0.1104).abs() < 1e-4);
    /// ```
    pub fn min_turn_radius_km(&self) -> f64 {
        self.airspeed_m_s.powi(2)
            / (STANDARD_GRAVITY_M_S2 * self.max_bank_deg.to_radians().tan())
            / 1000.0
    }
}

/// A Gaussian peak of eq. (1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Peak {
    /// `(x_m, y_m)` in km.
    #[serde(deserialize_with = "xy")]
    pub center_km: [f64; 2],
    /// h_m in km.
    pub height_km: f64,
    /// `(x_sm, y_sm)` in km.
    #[serde(deserialize_with = "spread")]
    pub spread_km: [f64; 2],
}

/// A wind-shear cylinder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindShear {
    /// `(x_wm, y_wm)` in km.
    #[serde(deserialize_with = "xy")]
    pub center_km: [f64; 2],
    /// r_m in km.
    pub radius_km: f64,
    /// h'_m, the top of the cylinder, in km.
    pub height_km: f64,
    /// The cell's drift `[vx, vy]`, km/h (ours; default still): its centre at time t
    /// (seconds after take-off) is `center_km + velocity_km_h · t / 3600`. Only
    /// `iaca fly` moves cells; planning at take-off sees them where they are.
    #[serde(default, skip_serializing_if = "is_still")]
    pub velocity_km_h: [f64; 2],
}

/// The fastest drift a wind-shear cell may have, km/h (faster than any storm cell).
pub const MAX_DRIFT_KM_H: f64 = 1000.0;

fn is_still(v: &[f64; 2]) -> bool {
    *v == [0.0, 0.0]
}

impl WindShear {
    /// The centre at `t_s` seconds after take-off, km.
    pub fn center_at_km(&self, t_s: f64) -> [f64; 2] {
        [
            self.center_km[0] + self.velocity_km_h[0] * t_s / 3600.0,
            self.center_km[1] + self.velocity_km_h[1] * t_s / 3600.0,
        ]
    }

    /// Whether it drifts.
    pub fn moves(&self) -> bool {
        !is_still(&self.velocity_km_h)
    }
}

/// The largest grid side we accept (a 4000 × 4000 grid already needs ~1 GB).
pub const MAX_GRID_SIDE: u32 = 4000;

/// The largest scenario file [`Scenario::load`] reads: 16 MiB (the shipped files are a few KiB).
pub const MAX_SCENARIO_BYTES: u64 = 16 * 1024 * 1024;

/// The paper scenario, embedded so the app and the tests work from any directory.
pub const PAPER_TOML: &str = include_str!("../../../scenarios/paper.toml");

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
    ///
    /// Only a regular file of at most [`MAX_SCENARIO_BYTES`] is read: a directory, a
    /// FIFO or a device is refused before it is opened, and a larger file (or one
    /// that grows past the limit while it is read) is refused without reading it all.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        Self::load_with_text(path).map(|(s, _)| s)
    }

    /// [`Scenario::load`], also returning the file's text (to save over it later).
    pub fn load_with_text(path: &Path) -> Result<(Self, String), ScenarioError> {
        let file = path.display().to_string();
        let text = String::from_utf8(read_limited(path)?).map_err(|e| {
            let valid = e.utf8_error().valid_up_to();
            // The bytes before the first invalid one are valid UTF-8.
            let before = String::from_utf8_lossy(e.as_bytes().get(..valid).unwrap_or_default());
            ScenarioError::Syntax {
                location: Location::at(&before, &file, valid),
                message: "invalid UTF-8: a scenario file must be UTF-8 text".into(),
            }
        })?;
        let dir = path.parent().unwrap_or_else(|| Path::new(""));
        Self::from_toml_str_in(&text, &file, dir).map(|s| (s, text))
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
        Self::from_toml_str_in(text, file, Path::new(""))
    }

    /// [`Scenario::from_toml_str`], a relative `[terrain] dem` read from `dir` (the
    /// scenario file's folder; the current directory for `""`).
    pub fn from_toml_str_in(text: &str, file: &str, dir: &Path) -> Result<Self, ScenarioError> {
        // TOML's integers are 64-bit (the spec): the `toml` crate reads larger ones too
        // (as u64, i128 or u128) and hands them to the schema, which took some as a float
        // and refused others with a type error. A plain TOML table, whose integers are
        // i64, refuses each with its span; only worth it when a long digit run exists.
        if has_long_digit_run(text) {
            toml::from_str::<toml::Table>(text).map_err(|e| syntax_error(text, file, &e))?;
        }
        let mut scenario: Self = toml::from_str(text).map_err(|e| syntax_error(text, file, &e))?;
        let at = |invalid: Invalid| ScenarioError::Invalid {
            location: Location::at(text, file, span_of_key(text, &invalid.key)),
            invalid,
        };
        scenario.validate().map_err(at)?;
        scenario.read_dem(dir).map_err(at)?;
        World::check_endpoints(&scenario).map_err(at)?;
        Ok(scenario)
    }

    /// The text as a scenario that passes the schema's rules ([`Scenario::validate`]),
    /// without reading its DEM or checking its world; `None` otherwise.
    pub(crate) fn parse_schema(text: &str) -> Option<Self> {
        let s: Self = toml::from_str(text).ok()?;
        s.validate().ok()?;
        Some(s)
    }

    /// Where a `[terrain] dem` is read from: relative to `dir`, or absolute.
    pub fn dem_path(&self, dir: &Path) -> Option<PathBuf> {
        self.space.terrain.as_ref().map(|t| dir.join(&t.dem))
    }

    /// Read the DEM of `[terrain]` (nothing to do without one), relative to `dir`; the
    /// error names `terrain.dem`, the file and why it cannot be used.
    pub fn read_dem(&mut self, dir: &Path) -> Result<(), Invalid> {
        let Some(path) = self.dem_path(dir) else {
            return Ok(());
        };
        let Some(t) = self.space.terrain.as_mut() else {
            return Ok(());
        };
        let dem = Dem::read(&path, t.dem_fill).map_err(|e| Invalid {
            key: KeyPath::keys(&["terrain", "dem"]),
            value: format!("{:?}", t.dem),
            reason: e.to_string(),
        })?;
        t.loaded = LoadedDem::new(Arc::new(dem));
        Ok(())
    }

    /// Every rule of the schema plus the world checks (start and goal not blocked), at
    /// the cost of two nodes ([`World::check_endpoints`], which fails exactly when
    /// [`World::new`] would): loading a scenario does not build its world.
    pub fn validate_all(&self) -> Result<(), Invalid> {
        self.validate()?;
        World::check_endpoints(self)
    }

    /// Validate everything and build the [`World`] (one pass: the world is the last check).
    pub fn world(&self) -> Result<World, Invalid> {
        self.validate()?;
        World::new(self)
    }

    /// The schema's range rules (not the world checks; see [`Scenario::validate_all`]).
    /// A rule between two keys blames, when only one of them differs from its default,
    /// that one (a file "gives" the keys it changes).
    pub fn validate(&self) -> Result<(), Invalid> {
        self.validate_blaming(&|k| k.get(self) != k.default_value())
    }

    /// [`Scenario::validate`], where a rule between two keys (the ceiling above the
    /// base altitude, `tau_min < tau_max`, …) blames the key `set_by_user` names when
    /// only one of the two was given (a `--set`, a sweep's varied key): raising only
    /// the base altitude above the ceiling blames the base altitude, not the ceiling.
    pub fn validate_blaming(&self, set_by_user: &dyn Fn(Key) -> bool) -> Result<(), Invalid> {
        let k = KeyPath::keys;
        let s = &self.space;
        for (axis, v) in s.extent_km.iter().enumerate() {
            EXTENT_KM.check(
                KeyPath(vec![
                    KeySeg::Key("space"),
                    KeySeg::Key("extent_km"),
                    KeySeg::Index(axis),
                ]),
                *v,
            )?;
        }
        // Each value's own range first (table order: the base altitude before the
        // ceiling): a bad base altitude must not be blamed on the ceiling, whose range
        // starts at it.
        // The ceiling's own range starts at the base altitude (`Key::allowed`), which
        // blames the ceiling; a base altitude given alone is blamed by the two-key rule.
        let (base, ceiling) = (Key::BaseAltitudeKm, Key::CeilingKm);
        if set_by_user(base) && !set_by_user(ceiling) {
            base.check(s.base_altitude_km)?;
            ceiling.check(s.ceiling_km)?;
            crate::params::check_order(
                (base, s.base_altitude_km),
                (ceiling, s.ceiling_km),
                true,
                set_by_user,
            )?;
        }
        for key in Key::in_section(Section::Space) {
            key.validate(self)?;
        }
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
            check_point(k(&["mission", name]), p)?;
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
        for key in Key::in_section(Section::Aircraft) {
            key.validate(self)?;
        }
        for (i, p) in self.peaks.iter().enumerate() {
            p.validate(i)?;
        }
        for (i, w) in self.wind_shears.iter().enumerate() {
            w.validate(i)?;
        }
        if let Some(geo) = &self.geo {
            geo.validate()?;
        }
        if let Some(t) = &s.terrain {
            let fail = |reason: &str| Invalid {
                key: k(&["terrain", "dem"]),
                value: format!("{:?}", t.dem),
                reason: reason.into(),
            };
            if t.dem.trim().is_empty() {
                return Err(fail("must name a DEM file (GeoTIFF or SRTM .hgt)"));
            }
            if self.geo.is_none() {
                return Err(fail(DEM_NEEDS_GEO));
            }
        }
        self.colony.validate_blaming(set_by_user).map_err(|e| e.0)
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
        crate::output::write_bytes(path, self.to_toml_string().as_bytes(), Backup::Keep).map_err(
            |error| SaveError {
                path: path.to_owned(),
                error,
            },
        )
    }

    /// Save like [`Scenario::save`], written over `original`, the text the file held
    /// when it was opened or last saved: its comments, key order and layout stay, and
    /// only the values that changed are rewritten ([`Scenario::to_toml_over`]).
    pub fn save_over(&self, path: &Path, original: &str) -> Result<String, SaveError> {
        let text = self.to_toml_over(original);
        crate::output::write_bytes(path, text.as_bytes(), Backup::Keep).map_err(|error| {
            SaveError {
                path: path.to_owned(),
                error,
            }
        })?;
        Ok(text)
    }
}

/// The allowed side of the area, km: from 1 m (below, half a pitch of a fine grid
/// falls under the 10⁻⁹ km length tolerance that snaps points to nodes) to
/// 20 000 km, half the Earth's circumference (beyond, squared lengths head for
/// overflow long before the map means anything).
pub const EXTENT_KM: Interval = Interval::closed(1.0e-3, 2.0e4);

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
        Interval::closed(0.0, 1.0e3).check(key("height_km"), self.height_km)?;
        check_point(key("velocity_km_h"), self.velocity_km_h)?;
        let speed = self.velocity_km_h[0].hypot(self.velocity_km_h[1]);
        if speed > MAX_DRIFT_KM_H {
            return Err(Invalid {
                key: key("velocity_km_h"),
                value: fmt_pair(self.velocity_km_h),
                reason: format!(
                    "its speed {speed} km/h is above the allowed {MAX_DRIFT_KM_H} km/h"
                ),
            });
        }
        Ok(())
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

/// Deserialize an array of exactly `N` elements; `shape` names them in the error
/// (`must have exactly 2 elements [x, y], found 3`). Serde's own arrays stop reading
/// after `N` elements and so would accept, and silently drop, extra ones.
pub(crate) fn exact<'de, D, T, const N: usize>(
    d: D,
    shape: &'static str,
) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    struct Exact<T, const N: usize>(&'static str, PhantomData<T>);
    impl<'de, T: Deserialize<'de>, const N: usize> Visitor<'de> for Exact<T, N> {
        type Value = [T; N];
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "an array of {N} elements {}", self.0)
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[T; N], A::Error> {
            let mut items = Vec::with_capacity(N);
            while items.len() < N {
                match seq.next_element()? {
                    Some(v) => items.push(v),
                    None => break,
                }
            }
            let mut found = items.len();
            while seq.next_element::<IgnoredAny>()?.is_some() {
                found += 1;
            }
            let wrong = || {
                de::Error::custom(format!(
                    "{LENGTH_RULE}{N} elements {}, found {found}",
                    self.0
                ))
            };
            if found != N {
                return Err(wrong());
            }
            items.try_into().map_err(|_| wrong())
        }
    }
    d.deserialize_seq(Exact(shape, PhantomData))
}

/// How every wrong-length message starts (see [`exact`]).
const LENGTH_RULE: &str = "must have exactly ";

fn xy<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    exact(d, "[x, y]")
}

fn extent<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    exact(d, "[X, Y]")
}

fn spread<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    exact(d, "[x_sm, y_sm]")
}

fn grid<'de, D: Deserializer<'de>>(d: D) -> Result<[u32; 2], D::Error> {
    exact(d, "[nx, ny]")
}

/// The bytes of `path` if it is a regular file of at most [`MAX_SCENARIO_BYTES`]
/// (scenario files, and the plans `iaca check --plan` reads).
pub fn read_limited(path: &Path) -> Result<Vec<u8>, ScenarioError> {
    let io = |error| ScenarioError::Io {
        path: path.to_owned(),
        error,
    };
    let too_large = |size| ScenarioError::TooLarge {
        path: path.to_owned(),
        size,
    };
    // Look before opening: opening a FIFO for reading blocks until a writer comes.
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(ScenarioError::NotAFile {
            path: path.to_owned(),
            kind: kind_of(&meta.file_type()),
        });
    }
    if meta.len() > MAX_SCENARIO_BYTES {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(io)?;
    // The file may grow (or be swapped) after the look: never read past the limit.
    read_at_most(file, MAX_SCENARIO_BYTES)
        .map_err(io)?
        .ok_or_else(|| too_large(MAX_SCENARIO_BYTES + 1))
}

/// Everything `reader` holds if that is at most `limit` bytes, else `None` after
/// reading `limit + 1` bytes (an endless reader is not read to its end).
fn read_at_most(reader: impl Read, limit: u64) -> std::io::Result<Option<Vec<u8>>> {
    let mut bytes = Vec::new();
    reader
        .take(limit.saturating_add(1))
        .read_to_end(&mut bytes)?;
    Ok((bytes.len() as u64 <= limit).then_some(bytes))
}

/// What a file that is not a regular file is, for [`ScenarioError::NotAFile`].
fn kind_of(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else {
        "neither a file nor a directory"
    }
}

/// Whether `text` has 19 digits in a row, the length of `i64::MAX`.
fn has_long_digit_run(text: &str) -> bool {
    let mut run = 0;
    text.bytes().any(|b| {
        run = if b.is_ascii_digit() { run + 1 } else { 0 };
        run >= 19
    })
}

/// The message for an integer outside TOML's 64-bit range, with the key's own
/// allowed range where the key is in the table.
fn integer_range_message(key: &str, value: &str) -> String {
    let allowed = key
        .parse::<crate::keys::Key>()
        .map(|k| format!("; `{key}` must be in {}", k.range_text()))
        .unwrap_or_default();
    format!(
        "`{key}` = {value}: an integer beyond TOML's range of {} to {} (write a larger \
         number as a float, e.g. 1e19){allowed}",
        i64::MIN,
        i64::MAX
    )
}

/// The error for text that TOML or the schema rejects, with the parser's message made
/// specific: wrong lengths and types name the key and the value, duplicate keys name
/// both lines, and `[peak]` written for `[[peak]]` gets a hint.
fn syntax_error(text: &str, file: &str, e: &toml::de::Error) -> ScenarioError {
    let span = e.span();
    let offset = span.as_ref().map_or(0, |s| s.start);
    let raw = e.message().trim_end();
    let lines = scan_lines(text);
    let here = lines.iter().rposition(|l| l.start <= offset);
    let too_large = raw == "u64 value was too large"
        || raw == "integer number overflowed"
        || (raw.starts_with("invalid type: integer")
            && (raw.contains(" as i128") || raw.contains(" as u128")));
    let mut message = if too_large {
        match span.clone().and_then(|s| key_and_value_at(text, s)) {
            Some((key, value)) => integer_range_message(&key, &value),
            None => format!(
                "{raw}: an integer beyond TOML's range of {} to {}",
                i64::MIN,
                i64::MAX
            ),
        }
    } else if raw == "duplicate key" {
        here.and_then(|i| duplicate_key(text, offset, &lines, i))
            .unwrap_or_else(|| raw.to_owned())
    } else if raw.starts_with(LENGTH_RULE)
        || raw.starts_with("invalid type")
        || raw.starts_with("invalid value")
        || raw.starts_with("unknown variant")
    {
        match span.and_then(|s| key_and_value_at(text, s)) {
            // TOML hands a date-time to the schema as a map: name it for what it is.
            Some((key, value)) if raw.starts_with("invalid type: map") && is_datetime(&value) => {
                format!(
                    "`{key}` = {value}: invalid type: a date-time, {}",
                    raw.split_once(", ").map_or("", |(_, rest)| rest)
                )
            }
            Some((key, value)) => format!("`{key}` = {value}: {raw}"),
            None => raw.to_owned(),
        }
    } else {
        raw.to_owned()
    };
    // `[peak]` (a table) where `[[peak]]` (an array of tables) is meant: the schema
    // then sees a map, or a later `[[peak]]` clashes with it.
    if let Some(LineKind::Header { name, .. }) = here.and_then(|i| lines.get(i)).map(|l| &l.kind) {
        let plain = lines
            .iter()
            .any(|l| matches!(&l.kind, LineKind::Header { name: n, array: false } if n == name));
        let what = match name.as_str() {
            "peak" => Some("peak"),
            "wind_shear" => Some("wind-shear area"),
            _ => None,
        };
        if let (true, Some(what)) = (plain, what) {
            let _ = write!(
                message,
                " (write [[{name}]], an array of tables, once per {what})"
            );
        }
    }
    ScenarioError::Syntax {
        location: Location::at(text, file, offset),
        message,
    }
}

/// Whether a value as written is a TOML date, time or date-time (`1979-05-27`,
/// `07:32:00`, `1979-05-27T07:32:00Z`).
fn is_datetime(value: &str) -> bool {
    let b = value.trim().as_bytes();
    let date = b.len() >= 10
        && b[..4].iter().all(u8::is_ascii_digit)
        && b[4] == b'-'
        && b[5..7].iter().all(u8::is_ascii_digit)
        && b[7] == b'-';
    let time = b.len() >= 8 && b[..2].iter().all(u8::is_ascii_digit) && b[2] == b':';
    date || time
}

/// "duplicate key `k` in [t]: first on line A, again on line B" for a duplicate whose
/// second occurrence starts at `offset`, on line `second` of `lines` (the TOML parser
/// reports only the second one).
fn duplicate_key(text: &str, offset: usize, lines: &[Line], second: usize) -> Option<String> {
    let line = lines.get(second)?;
    let before = lines.get(..second)?;
    let (key, place, first) = match &line.kind {
        LineKind::Header { name, .. } => {
            // A table defined twice: by an earlier header, or by dotted keys at the top.
            let segs: Vec<String> = name.split('.').map(str::to_owned).collect();
            let first = before.iter().position(|l| match &l.kind {
                LineKind::Header { name: n, .. } => n == name,
                LineKind::Key(p) => l.table == 0 && same_prefix(p, &segs),
                LineKind::Other => false,
            });
            (name.clone(), String::new(), first)
        }
        LineKind::Key(path) => {
            let first = before.iter().position(|l| {
                l.table == line.table && matches!(&l.kind, LineKind::Key(p) if same_prefix(p, path))
            });
            (path.join("."), table_name(lines, line.table), first)
        }
        LineKind::Other => return None,
    };
    // The parser points at the very segment that clashes; prefer it to the whole path.
    let key = key_token_at(text, offset).unwrap_or(key);
    Some(match first {
        Some(f) => format!(
            "duplicate key `{key}`{place}: first on line {}, again on line {}",
            f + 1,
            second + 1
        ),
        None => format!("duplicate key `{key}`{place}"),
    })
}

/// Whether one dotted key is a prefix of the other (`a` and `a.b` clash too).
fn same_prefix(a: &[String], b: &[String]) -> bool {
    a.iter().zip(b).all(|(x, y)| x == y)
}

/// " in [space]", " in peak[2]" or " at the top level" for table number `table`.
fn table_name(lines: &[Line], table: usize) -> String {
    let header = lines.iter().find(|l| l.table == table).map(|l| &l.kind);
    match header {
        Some(LineKind::Header { name, array: true }) if table > 0 => {
            let index = lines
                .iter()
                .filter(|l| {
                    l.table < table
                        && matches!(&l.kind, LineKind::Header { name: n, array: true } if n == name)
                })
                .count();
            format!(" in {name}[{index}]")
        }
        Some(LineKind::Header { name, .. }) if table > 0 => format!(" in [{name}]"),
        _ => " at the top level".to_owned(),
    }
}

/// One line of TOML text, as far as the duplicate-key message needs it.
struct Line {
    /// Byte offset of its first character.
    start: usize,
    /// The table it belongs to: 0 for the top level, `n` from the `n`-th header on.
    table: usize,
    /// What the line starts with.
    kind: LineKind,
}

enum LineKind {
    /// `[name]` or `[[name]]`, the name's segments unquoted and joined by `.`.
    Header { name: String, array: bool },
    /// `a.b = ...`: the key's segments, unquoted.
    Key(Vec<String>),
    /// Blank, comment, the rest of a multi-line value, or not TOML.
    Other,
}

/// Classify every line (a light scan, good on text the TOML parser mostly accepts).
fn scan_lines(text: &str) -> Vec<Line> {
    let mut lines = Vec::new();
    let (mut start, mut table) = (0, 0);
    let mut open_string: Option<&str> = None;
    for raw in text.split_inclusive('\n') {
        let kind = if open_string.is_some() {
            LineKind::Other
        } else {
            classify(raw)
        };
        if matches!(kind, LineKind::Header { .. }) {
            table += 1;
        }
        lines.push(Line { start, table, kind });
        start += raw.len();
        // Multi-line strings: an odd count of delimiters opens or closes one.
        for delim in ["\"\"\"", "'''"] {
            if raw.matches(delim).count() % 2 == 1 {
                match open_string {
                    None => open_string = Some(delim),
                    Some(d) if d == delim => open_string = None,
                    Some(_) => {}
                }
            }
        }
    }
    lines
}

/// What one line starts with.
fn classify(raw: &str) -> LineKind {
    let t = raw.trim_start();
    let header = |rest: &str, close: &str, array: bool| {
        let (segs, rest) = key_path(rest)?;
        rest.starts_with(close).then(|| LineKind::Header {
            name: segs.join("."),
            array,
        })
    };
    let kind = if let Some(rest) = t.strip_prefix("[[") {
        header(rest, "]]", true)
    } else if let Some(rest) = t.strip_prefix('[') {
        header(rest, "]", false)
    } else {
        key_path(t).and_then(|(segs, rest)| rest.starts_with('=').then_some(LineKind::Key(segs)))
    };
    kind.unwrap_or(LineKind::Other)
}

/// A dotted key at the start of `s` (segments unquoted) and the text after it and
/// the blanks that follow it.
fn key_path(s: &str) -> Option<(Vec<String>, &str)> {
    let mut segs = Vec::new();
    let mut rest = s;
    loop {
        let (seg, after) = key_segment(rest.trim_start())?;
        segs.push(seg);
        let after = after.trim_start();
        match after.strip_prefix('.') {
            Some(more) => rest = more,
            None => return Some((segs, after)),
        }
    }
}

/// One bare or quoted key at the start of `s` (unquoted) and the text after it.
fn key_segment(s: &str) -> Option<(String, &str)> {
    let mut chars = s.char_indices();
    match chars.next()? {
        (_, q @ ('"' | '\'')) => {
            let mut escaped = false;
            for (i, c) in chars {
                if c == q && !escaped {
                    return Some((s.get(1..i)?.to_owned(), s.get(i + 1..)?));
                }
                escaped = q == '"' && c == '\\' && !escaped;
            }
            None
        }
        _ => {
            let end = s
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '-'))
                .unwrap_or(s.len());
            let (key, rest) = s.split_at_checked(end)?;
            (end > 0).then(|| (key.to_owned(), rest))
        }
    }
}

/// The key at byte `offset` of `text`, unquoted.
fn key_token_at(text: &str, offset: usize) -> Option<String> {
    key_segment(text.get(offset..)?).map(|(k, _)| k)
}

/// The key path (`peak[2].center_km`) of the value written exactly at `span`, and the
/// value as written (on one line, shortened).
fn key_and_value_at(text: &str, span: Range<usize>) -> Option<(String, String)> {
    use toml::de::{DeTable, DeValue};
    fn in_table(t: &DeTable<'_>, span: &Range<usize>, path: &mut String) -> bool {
        for (k, v) in t.iter() {
            let len = path.len();
            if !path.is_empty() {
                path.push('.');
            }
            path.push_str(k.get_ref());
            if in_value(v, span, path) {
                return true;
            }
            path.truncate(len);
        }
        false
    }
    fn in_value(v: &toml::Spanned<DeValue<'_>>, span: &Range<usize>, path: &mut String) -> bool {
        match v.get_ref() {
            DeValue::Table(t) => in_table(t, span, path),
            DeValue::Array(items) => {
                if v.span() == *span {
                    return true;
                }
                for (i, item) in items.iter().enumerate() {
                    let len = path.len();
                    let _ = write!(path, "[{i}]");
                    if in_value(item, span, path) {
                        return true;
                    }
                    path.truncate(len);
                }
                false
            }
            _ => v.span() == *span,
        }
    }
    const SHOWN: usize = 60;
    let root = DeTable::parse(text).ok()?;
    let mut path = String::new();
    if !in_table(root.get_ref(), &span, &mut path) {
        return None;
    }
    let written = text
        .get(span)?
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    let value = if written.chars().count() > SHOWN {
        let mut short: String = written.chars().take(SHOWN).collect();
        short.push('…');
        short
    } else {
        written
    };
    Some((path, value))
}

/// `[x, y]` as written in a file.
pub fn fmt_pair(p: [f64; 2]) -> String {
    format!("[{}, {}]", fmt_num(p[0]), fmt_num(p[1]))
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
        let l = Location::at(t, "f", t.find("2").unwrap_or(0));
        assert_eq!((l.line, l.column), (2, 6));
    }

    #[test]
    fn span_points_at_indexed_key() {
        let t = "name='x'\n[[peak]]\nheight_km = 1\n[[peak]]\nheight_km = 2\n";
        let off = span_of_key(t, &KeyPath::indexed("peak", 1, "height_km"));
        let l = Location::at(t, "f", off);
        assert_eq!((l.line, l.column), (5, 1));
    }

    #[test]
    fn reading_stops_after_the_limit() {
        // An endless reader (like a file that keeps growing) is refused, not read to the end.
        assert_eq!(read_at_most(std::io::repeat(b'x'), 1000).ok(), Some(None));
        assert_eq!(
            read_at_most(&b"abc"[..], 3).ok().flatten().as_deref(),
            Some(&b"abc"[..])
        );
        assert_eq!(read_at_most(&b"abcd"[..], 3).ok(), Some(None));
    }

    #[test]
    fn lines_are_classified() {
        let t = "a = 1\n[[peak]]\n  \"q k\" . b=2\n[ s . 't' ]\ns = \"\"\"\nx = 1\n\"\"\"\n";
        let kinds: Vec<String> = scan_lines(t)
            .iter()
            .map(|l| match &l.kind {
                LineKind::Header { name, array } => format!("{}:h{name}{array}", l.table),
                LineKind::Key(p) => format!("{}:k{}", l.table, p.join("|")),
                LineKind::Other => format!("{}:-", l.table),
            })
            .collect();
        assert_eq!(
            kinds,
            [
                "0:ka",
                "1:hpeaktrue",
                "1:kq k|b",
                "2:hs.tfalse",
                "2:ks",
                "2:-",
                "2:-"
            ]
        );
    }

    #[test]
    fn round_trip_keeps_the_scenario() {
        let s = Scenario::paper();
        let back = Scenario::from_toml_str(&s.to_toml_string(), "rt").unwrap();
        assert_eq!(s, back);
    }
}
