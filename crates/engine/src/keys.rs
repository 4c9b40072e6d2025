//! The one typed table of every numeric scalar key of a scenario: `[colony]`,
//! `[aircraft]` and `[space]` (except `grid`, a pair of node counts).
//!
//! Each [`Key`] knows its path in the file (`colony.alpha`), its label and unit
//! for a user interface, its allowed range, a slider range and scale, its default
//! (the shipped paper scenario's value), the paper's value where Section 4 gives
//! one, whether it is a whole number, what a change to it invalidates, and how to
//! read and write it in a [`Scenario`]. The file validation, the command-line
//! flags (`--alpha`, `--set colony.alpha=…`, `iaca sweep --vary …`) and the app's
//! sliders all read this table: adding a parameter is one row in the `keys!` table below.
//!
//! ```
//! use iaca::keys::Key;
//! let key: Key = "colony.alpha".parse().unwrap();
//! assert_eq!(key, Key::Alpha);
//! assert_eq!(key.label(), "α  pheromone weight");
//! assert_eq!(key.range().to_string(), "[0.0, 20.0]");
//! let mut s = iaca::Scenario::paper();
//! key.set(&mut s, 3.0).unwrap();
//! assert_eq!(key.get(&s), 3.0);
//! assert_eq!(key.set(&mut s, 30.0).unwrap_err().to_string(),
//!     "`colony.alpha` = 30.0: must be in [0.0, 20.0]");
//! ```

use std::fmt;
use std::ops::RangeInclusive;
use std::str::FromStr;

use thiserror::Error;

use crate::error::{Invalid, KeyPath};
use crate::params::{ColonyParams, Interval, MAX_ANTS, MAX_ITERATIONS, fmt_num};
use crate::scenario::{Aircraft, Scenario, Space};

/// How a slider maps its range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Evenly.
    Linear,
    /// Logarithmically (the range is positive).
    Log,
}

/// The table of the scenario file a key lives in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Section {
    /// `[space]`.
    Space,
    /// `[aircraft]`.
    Aircraft,
    /// `[colony]`.
    Colony,
}

impl Section {
    /// The table's name in the file.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Space => "space",
            Self::Aircraft => "aircraft",
            Self::Colony => "colony",
        }
    }
}

/// What a change of a key's value makes stale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Affects {
    /// Only the colony's own parameters: the world and the η table stay.
    Colony,
    /// The η^β table of the colonies (w, β); the world stays.
    Heuristic,
    /// The [`World`](crate::World): terrain, blocked nodes, feasible legs.
    World,
}

/// One row of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Spec {
    label: &'static str,
    unit: &'static str,
    help: &'static str,
    range: Interval,
    slider: (f64, f64),
    scale: Scale,
    default: f64,
    paper: Option<f64>,
    integer: bool,
    affects: Affects,
}

/// Reading and writing the keys of one section's struct.
trait Fields {
    /// The value of `key`, if it lives in this struct.
    fn field(&self, key: Key) -> Option<f64>;
    /// Store `v` (already checked) under `key`; whether it lives in this struct.
    fn store(&mut self, key: Key, v: f64) -> bool;
}

/// A number as one of the schema's field types.
trait FromF64 {
    fn from_f64(v: f64) -> Self;
}

impl FromF64 for f64 {
    fn from_f64(v: f64) -> Self {
        v
    }
}

impl FromF64 for u32 {
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "only whole numbers checked against the key's range reach here"
    )]
    fn from_f64(v: f64) -> Self {
        v as u32
    }
}

/// Defines [`Key`], its table and its accessors, one row per key.
macro_rules! keys {
    ($(
        $section:ident($sec:ident): $ty:ty {
            $( $(#[doc = $doc:literal])* $var:ident = $field:ident => $spec:expr, )*
        }
    )*) => {
        /// A numeric scalar key of a scenario file, e.g. `colony.alpha`.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Key {
            $($( $(#[doc = $doc])* $var, )*)*
        }

        impl Key {
            /// Every key, in the order of the file's validation: `[colony]`, `[aircraft]`, `[space]`.
            pub const ALL: &'static [Self] = &[$($(Self::$var,)*)*];

            const fn spec(self) -> Spec {
                match self {
                    $($(Self::$var => $spec,)*)*
                }
            }

            /// The key's name inside its table (`alpha`).
            pub const fn name(self) -> &'static str {
                match self {
                    $($(Self::$var => stringify!($field),)*)*
                }
            }

            /// The table it lives in.
            pub const fn section(self) -> Section {
                match self {
                    $($(Self::$var => Section::$sec,)*)*
                }
            }

            /// Its path in the file (`colony.alpha`).
            pub const fn path(self) -> &'static str {
                match self {
                    $($(Self::$var => concat!(stringify!($section), ".", stringify!($field)),)*)*
                }
            }

            /// The value in `scenario`.
            pub fn get(self, scenario: &Scenario) -> f64 {
                match self.section() {
                    $(Section::$sec => scenario.$section.field(self),)*
                }
                .unwrap_or(f64::NAN)
            }

            /// Write `v` without any check (the caller checked it).
            fn store(self, scenario: &mut Scenario, v: f64) {
                let _stored = match self.section() {
                    $(Section::$sec => scenario.$section.store(self, v),)*
                };
            }
        }

        $(
            impl Fields for $ty {
                fn field(&self, key: Key) -> Option<f64> {
                    match key {
                        $(Key::$var => Some(f64::from(self.$field)),)*
                        #[allow(unreachable_patterns, reason = "a section may hold every key")]
                        _ => None,
                    }
                }
                fn store(&mut self, key: Key, v: f64) -> bool {
                    match key {
                        $(Key::$var => { self.$field = FromF64::from_f64(v); true })*
                        #[allow(unreachable_patterns, reason = "a section may hold every key")]
                        _ => false,
                    }
                }
            }
        )*
    };
}

/// A row with the common fields spelled out.
#[expect(clippy::too_many_arguments, reason = "one table row")]
const fn row(
    label: &'static str,
    unit: &'static str,
    help: &'static str,
    range: Interval,
    slider: (f64, f64),
    scale: Scale,
    default: f64,
    paper: Option<f64>,
    integer: bool,
    affects: Affects,
) -> Spec {
    Spec {
        label,
        unit,
        help,
        range,
        slider,
        scale,
        default,
        paper,
        integer,
        affects,
    }
}

use Affects::{Colony as C, Heuristic as H, World as Wd};
use Scale::{Linear, Log};

keys! {
    colony(Colony): ColonyParams {
        /// I_max: iterations of a run.
        Iterations = iterations => row("Iterations", "", "Iterations per run (I_max)",
            Interval::closed(1.0, MAX_ITERATIONS as f64), (1.0, 1000.0), Log, 50.0, Some(50.0), true, C),
        /// N: ants per iteration.
        Ants = ants => row("Ants N", "", "Ants per iteration (N)",
            Interval::closed(1.0, MAX_ANTS as f64), (1.0, 200.0), Linear, 20.0, Some(20.0), true, C),
        /// ξ, local pheromone decay of eq. (2).
        Xi = xi => row("ξ  local decay", "", "Local pheromone decay ξ, in (0, 1)",
            Interval::open(0.0, 1.0), (0.01, 0.99), Linear, 0.3, Some(0.3), false, C),
        /// ρ, pheromone volatility of eq. (3).
        Rho = rho => row("ρ  evaporation", "", "Pheromone volatility ρ, in (0, 1)",
            Interval::open(0.0, 1.0), (0.01, 0.99), Linear, 0.3, Some(0.3), false, C),
        /// Q, pheromone strength of eq. (5)–(6).
        Q = q => row("Q  strength", "", "Pheromone strength Q",
            Interval::POSITIVE, (1.0, 500.0), Log, 60.0, Some(60.0), false, C),
        /// Lower pheromone bound.
        TauMin = tau_min => row("τmin", "", "Lower pheromone bound",
            Interval::POSITIVE, (0.01, 5.0), Linear, 0.4, Some(0.4), false, C),
        /// Upper pheromone bound.
        TauMax = tau_max => row("τmax", "", "Upper pheromone bound",
            Interval::POSITIVE, (0.5, 50.0), Log, 6.0, Some(6.0), false, C),
        /// w, weight of the leg length in eq. (7).
        W = w => row("w  leg weight", "", "Distance weight w of eq. (7), in (0, 1)",
            Interval::open(0.0, 1.0), (0.01, 0.99), Linear, 0.3, Some(0.3), false, H),
        /// α, importance of pheromone.
        Alpha = alpha => row("α  pheromone weight", "", "Pheromone importance α",
            Interval::closed(0.0, 20.0), (0.0, 5.0), Linear, 2.5, Some(2.5), false, C),
        /// β, importance of the heuristic.
        Beta = beta => row("β  heuristic weight", "", "Heuristic importance β",
            Interval::closed(0.0, 20.0), (0.0, 10.0), Linear, 1.5, Some(1.5), false, H),
        /// q0 of eq. (12).
        Q0 = q0 => row("q0  exploitation", "", "Exploitation threshold q0, in [0, 1]",
            Interval::closed(0.0, 1.0), (0.0, 1.0), Linear, 0.8, Some(0.8), false, C),
        /// Initial pheromone of every node but the goal (the paper gives none).
        Tau0 = tau0 => row("τ0  initial", "", "Initial pheromone of every node but the goal",
            Interval::POSITIVE, (0.01, 50.0), Log, 1.0, None, false, C),
        /// Initial pheromone of the goal node (the paper: "a big value").
        TauGoal = tau_goal => row("τ goal", "", "Initial pheromone of the goal node",
            Interval::POSITIVE, (0.01, 50.0), Log, 6.0, None, false, C),
        /// `iaca-plus`: backtrack out of dead ends; move budget per node of nx + ny (0: off).
        PlusBacktrack = plus_backtrack => row("plus: backtrack", "",
            "iaca-plus: a stuck ant steps back, the dead end tabu; its moves per node of nx + ny (0 off)",
            Interval::closed(0.0, 256.0), (0.0, 64.0), Linear, 4.0, None, true, C),
        /// `iaca-plus`: p_best of the MAX–MIN bounds from the best-so-far path (0: off).
        PlusPBest = plus_p_best => row("plus: MMAS p_best", "",
            "iaca-plus: reinforce the best-so-far path, MAX-MIN bounds from it with this p_best (0 off)",
            Interval::closed(0.0, 0.99), (0.0, 0.5), Linear, 0.05, None, false, C),
        /// `iaca-plus`: floor ε of the pitch-independent heuristic (0: eq. (11)).
        PlusHeuristicFloor = plus_heuristic_floor => row("plus: heuristic floor", "",
            "iaca-plus: pitch-independent heuristic (eps + (1 + cos)/2) x safety with this eps (0: eq. 11)",
            Interval::closed(0.0, 10.0), (0.0, 1.0), Linear, 0.1, None, false, H),
        /// `iaca-plus`: safety length of the plus heuristic (0: no safety term).
        PlusSafetyKm = plus_safety_km => row("plus: safety length", "km",
            "iaca-plus: distance to a threat centre at which the safety factor reaches 1 (0 off)",
            Interval::closed(0.0, 1.0e4), (0.0, 50.0), Linear, 4.0, None, false, H),
        /// `iaca-plus`: longest detour of the bounded-window local search.
        PlusLocalSearchLegs = plus_local_search_legs => row("plus: local search legs", "",
            "iaca-plus: longest detour (legs) of the local search on each iteration's best (0 off)",
            Interval::closed(0.0, 8.0), (0.0, 8.0), Linear, 4.0, None, true, C),
        /// `iaca-plus`: longest sub-path replaced by a straight shortcut (0 or 1: off,
        /// a one-leg span cannot be shortened).
        PlusShortcutLegs = plus_shortcut_legs => row("plus: shortcut legs", "",
            "iaca-plus: longest sub-path (legs) the shortcut local search replaces (0 or 1 off: one leg cannot be shortened)",
            Interval::closed(0.0, 100_000.0), (0.0, 1000.0), Linear, 128.0, None, true, C),
    }
    aircraft(Aircraft): Aircraft {
        /// Height above terrain at every node.
        ClearanceKm = clearance_km => row("Clearance", "km", "Height above terrain at every node",
            Interval::closed(0.0, 1.0e3), (0.0, 2.0), Linear, 0.3, None, false, Wd),
        /// Largest heading change between two legs.
        MaxTurnDeg = max_turn_deg => row("Max turn", "°", "Largest heading change between two legs",
            Interval::left_open(0.0, 180.0), (1.0, 180.0), Linear, 45.0, None, false, Wd),
        /// Steepest climb angle of a leg.
        MaxClimbDeg = max_climb_deg => row("Max climb", "°", "Steepest climb angle of a leg",
            Interval::open(0.0, 90.0), (1.0, 89.0), Linear, 15.0, None, false, Wd),
        /// Steepest dive angle of a leg.
        MaxDiveDeg = max_dive_deg => row("Max dive", "°", "Steepest dive angle of a leg",
            Interval::open(0.0, 90.0), (1.0, 89.0), Linear, 20.0, None, false, Wd),
        /// Longest horizontal path.
        MaxRangeKm = max_range_km => row("Max range", "km", "Longest horizontal path",
            Interval::POSITIVE, (10.0, 1000.0), Log, 250.0, None, false, Wd),
        /// True airspeed of the flyable track.
        AirspeedMS = airspeed_m_s => row("Airspeed", "m/s", "True airspeed of the flyable track (no wind)",
            Interval::closed(1.0, 400.0), (10.0, 100.0), Linear, 25.0, None, false, Wd),
        /// Steepest bank angle of a turn (with the airspeed, the minimum turn radius).
        MaxBankDeg = max_bank_deg => row("Max bank", "°", "Steepest bank angle of a level turn: sets the minimum turn radius",
            Interval::closed(1.0, 80.0), (5.0, 60.0), Linear, 30.0, None, false, Wd),
        /// 1: the planners take a turn only where its fillet fits (a flyable track
        /// exists whenever they find a path); 0: the paper's turn rule only.
        PlanForTrack = plan_for_track => row("Plan for the track", "",
            "1: planners take a turn only where its fillet of the minimum turn radius fits beside the previous one (0: the paper's turn rule only)",
            Interval::closed(0.0, 1.0), (0.0, 1.0), Linear, 0.0, None, true, Wd),
    }
    space(Space): Space {
        /// z0 of eq. (1).
        BaseAltitudeKm = base_altitude_km => row("Base altitude", "km", "Base terrain altitude z0 of eq. (1)",
            Interval::closed(-1.0e3, 1.0e3), (0.0, 5.0), Linear, 0.0, None, false, Wd),
        /// Highest allowed flight altitude (above `base_altitude_km`).
        CeilingKm = ceiling_km => row("Ceiling", "km", "Highest allowed flight altitude",
            Interval::left_open(-1.0e3, MAX_CEILING_KM), (0.5, 20.0), Linear, 4.0, Some(4.0), false, Wd),
    }
}

/// The highest ceiling, km: above the highest terrain eq. (1) allows here
/// (a base altitude of 1000 km plus peaks of 1000 km), so it never binds a real map.
pub const MAX_CEILING_KM: f64 = 2.0e3;

impl Key {
    /// The colony sliders shown first in the app.
    pub const COLONY_SLIDERS: [Self; 5] = [Self::Alpha, Self::Beta, Self::Rho, Self::Xi, Self::Q0];

    /// The label for a user interface (`α  pheromone weight`).
    pub const fn label(self) -> &'static str {
        self.spec().label
    }

    /// The unit (`km`, `°`, or empty for a pure number).
    pub const fn unit(self) -> &'static str {
        self.spec().unit
    }

    /// One line of help (a command-line flag's description).
    pub const fn help(self) -> &'static str {
        self.spec().help
    }

    /// The key's own allowed range (cross-field rules such as `tau_min < tau_max`
    /// or the ceiling above the base altitude come on top; see [`Key::allowed`]).
    pub const fn range(self) -> Interval {
        self.spec().range
    }

    /// The range in the context of `scenario`: the ceiling must lie above the base altitude.
    pub fn allowed(self, scenario: &Scenario) -> Interval {
        match self {
            Self::CeilingKm => Interval::left_open(scenario.space.base_altitude_km, MAX_CEILING_KM),
            _ => self.range(),
        }
    }

    /// A slider's range for a user interface: inside [`Key::range`], wide enough to explore.
    pub const fn slider_range(self) -> RangeInclusive<f64> {
        let (lo, hi) = self.spec().slider;
        lo..=hi
    }

    /// How a slider maps [`Key::slider_range`].
    pub const fn scale(self) -> Scale {
        self.spec().scale
    }

    /// The default: the value of the shipped paper scenario (and [`ColonyParams::paper_defaults`]).
    pub const fn default_value(self) -> f64 {
        self.spec().default
    }

    /// The paper's Section 4 value, where the paper gives one.
    pub const fn paper_value(self) -> Option<f64> {
        self.spec().paper
    }

    /// Whether the key holds a whole number.
    pub const fn is_integer(self) -> bool {
        self.spec().integer
    }

    /// What a change of this key makes stale.
    pub const fn affects(self) -> Affects {
        self.spec().affects
    }

    /// Whether only `iaca-plus` reads the key (the `plus_*` switches).
    pub fn is_plus_only(self) -> bool {
        self.name().starts_with("plus_")
    }

    /// The command-line flag's name (`tau-min` for `--tau-min`).
    pub fn flag(self) -> String {
        self.name().replace('_', "-")
    }

    /// The key path for error messages.
    pub fn key_path(self) -> KeyPath {
        KeyPath::keys(&[self.section().name(), self.name()])
    }

    /// Every key of one section, in table order.
    pub fn in_section(section: Section) -> impl Iterator<Item = Self> {
        Self::ALL
            .iter()
            .copied()
            .filter(move |k| k.section() == section)
    }

    /// The key of `section` named `name` (`"alpha"` in [`Section::Colony`]).
    pub fn find(section: Section, name: &str) -> Option<Self> {
        Self::in_section(section).find(|k| k.name() == name)
    }

    /// The range as the messages write it: `[1, 1000000]` for a whole number.
    pub fn range_text(self) -> String {
        let r = self.range();
        if self.is_integer() {
            format!("[{}, {}]", r.lo, r.hi)
        } else {
            r.to_string()
        }
    }

    /// Check `v` against the key's own range (and being whole, for an integer key).
    pub fn check(self, v: f64) -> Result<(), Invalid> {
        self.check_within(v, self.range(), "")
    }

    /// Check the key's value in `scenario` against [`Key::allowed`].
    pub fn validate(self, scenario: &Scenario) -> Result<(), Invalid> {
        let note = match self {
            Self::CeilingKm => " (above base_altitude_km)",
            _ => "",
        };
        self.check_within(self.get(scenario), self.allowed(scenario), note)
    }

    fn check_within(self, v: f64, range: Interval, note: &str) -> Result<(), Invalid> {
        let result = if self.is_integer() {
            if v.is_finite() && v == v.trunc() && range.contains(v) {
                Ok(())
            } else {
                let value = if v.is_finite() && v == v.trunc() {
                    format!("{v:.0}")
                } else {
                    fmt_num(v)
                };
                let whole = if v.is_finite() && v == v.trunc() {
                    ""
                } else {
                    "a whole number "
                };
                Err(Invalid {
                    key: self.key_path(),
                    value,
                    reason: format!("must be {whole}in {}", self.range_text()),
                })
            }
        } else {
            range.check(self.key_path(), v)
        };
        result.map_err(|mut e| {
            e.reason.push_str(note);
            e
        })
    }

    /// Set the key in `scenario` to `v` after checking it against the key's own range.
    /// Cross-field rules (`tau_min < tau_max`, the world) are left to
    /// [`Scenario::validate_all`], run once every value is set.
    pub fn set(self, scenario: &mut Scenario, v: f64) -> Result<(), Invalid> {
        self.check(v)?;
        self.store(scenario, v);
        Ok(())
    }

    /// The value in `params` (colony keys only).
    pub fn get_colony(self, params: &ColonyParams) -> Option<f64> {
        params.field(self)
    }

    /// Set a colony key in `params` after checking its own range; `false` for another section's key.
    pub fn set_colony(self, params: &mut ColonyParams, v: f64) -> Result<bool, Invalid> {
        if self.section() != Section::Colony {
            return Ok(false);
        }
        self.check(v)?;
        Ok(params.store(self, v))
    }
}

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.path())
    }
}

/// A key path that names no numeric scalar key.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown key `{0}`; expected one of {list}", list = key_list())]
pub struct UnknownKey(pub String);

/// Every key's path, comma-separated.
pub fn key_list() -> String {
    Key::ALL
        .iter()
        .map(|k| k.path())
        .collect::<Vec<_>>()
        .join(", ")
}

impl FromStr for Key {
    type Err = UnknownKey;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        Self::ALL
            .iter()
            .copied()
            .find(|k| k.path() == t)
            .ok_or_else(|| UnknownKey(t.to_owned()))
    }
}

/// The floating-point colony keys' names and ranges, in table order (for [`crate::params::FLOAT_RANGES`]).
pub(crate) const fn colony_float_ranges<const N: usize>() -> [(&'static str, Interval); N] {
    let mut out = [("", Interval::POSITIVE); N];
    let (mut i, mut n) = (0, 0);
    while i < Key::ALL.len() {
        let k = Key::ALL[i];
        if matches!(k.section(), Section::Colony) && !k.is_integer() {
            assert!(
                n < N,
                "FLOAT_RANGES is shorter than the table's float colony keys"
            );
            out[n] = (k.name(), k.range());
            n += 1;
        }
        i += 1;
    }
    assert!(
        n == N,
        "FLOAT_RANGES is longer than the table's float colony keys"
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_round_trips() {
        for &key in Key::ALL {
            let mut s = Scenario::paper();
            // A value inside the range that differs from the current one.
            let (lo, hi) = (*key.slider_range().start(), *key.slider_range().end());
            let v = if key.is_integer() {
                // A switch on by default is turned off.
                let up = (lo + 1.0).min(hi);
                if up == key.get(&s) { lo } else { up }
            } else {
                lo + (hi - lo) * 0.375
            };
            assert_ne!(key.get(&s), v, "{key}");
            key.set(&mut s, v).unwrap_or_else(|e| panic!("{key}: {e}"));
            assert_eq!(key.get(&s), v, "{key}");
            // Only that key changed.
            for &other in Key::ALL {
                if other != key {
                    assert_eq!(
                        other.get(&s).to_bits(),
                        other.get(&Scenario::paper()).to_bits(),
                        "{key} changed {other}"
                    );
                }
            }
            let parsed: Key = key.path().parse().unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(parsed, key);
            assert_eq!(key.to_string(), key.path());
            assert_eq!(Key::find(key.section(), key.name()), Some(key));
            if key.section() == Section::Colony {
                let mut p = ColonyParams::paper_defaults();
                assert_eq!(key.set_colony(&mut p, v), Ok(true));
                assert_eq!(key.get_colony(&p), Some(v));
            } else {
                assert_eq!(key.get_colony(&s.colony), None);
            }
        }
    }

    #[test]
    fn defaults_and_sliders_lie_in_their_ranges() {
        for &key in Key::ALL {
            let r = key.range();
            assert!(r.contains(key.default_value()), "{key} default");
            let (lo, hi) = (*key.slider_range().start(), *key.slider_range().end());
            assert!(lo < hi, "{key} slider");
            assert!(
                r.contains(lo) && r.contains(hi),
                "{key} slider {lo}..={hi} in {r}"
            );
            if key.scale() == Scale::Log {
                assert!(lo > 0.0, "{key}: a log slider needs a positive range");
            }
            assert!(key.check(key.default_value()).is_ok(), "{key}");
            if let Some(p) = key.paper_value() {
                assert!(r.contains(p), "{key} paper value");
            }
            assert!(!key.label().is_empty() && !key.help().is_empty(), "{key}");
        }
    }

    #[test]
    fn defaults_are_the_paper_scenario_and_paper_values_are_section_4() {
        let paper = Scenario::paper();
        let colony = ColonyParams::paper_defaults();
        for &key in Key::ALL {
            assert_eq!(key.default_value(), key.get(&paper), "{key}");
            if let Some(v) = key.get_colony(&colony) {
                assert_eq!(key.default_value(), v, "{key}");
            }
        }
        // Section 4: I_max = 50, N = 20, ξ = 0.3, ρ = 0.3, Q = 60, τmin = 0.4,
        // τmax = 6, w = 0.3, α = 2.5, β = 1.5, q0 = 0.8; the space is 4 km high.
        let section_4 = [
            (Key::Iterations, 50.0),
            (Key::Ants, 20.0),
            (Key::Xi, 0.3),
            (Key::Rho, 0.3),
            (Key::Q, 60.0),
            (Key::TauMin, 0.4),
            (Key::TauMax, 6.0),
            (Key::W, 0.3),
            (Key::Alpha, 2.5),
            (Key::Beta, 1.5),
            (Key::Q0, 0.8),
            (Key::CeilingKm, 4.0),
        ];
        for &key in Key::ALL {
            let expected = section_4.iter().find(|(k, _)| *k == key).map(|&(_, v)| v);
            assert_eq!(key.paper_value(), expected, "{key}");
            if let Some(p) = key.paper_value() {
                assert_eq!(p, key.get(&paper), "{key}");
            }
        }
        assert_eq!(Key::Tau0.paper_value(), None);
        assert_eq!(Key::TauGoal.paper_value(), None);
    }

    #[test]
    fn unknown_keys_list_the_valid_ones() {
        let e = "colony.alhpa".parse::<Key>().unwrap_err().to_string();
        assert!(
            e.starts_with("unknown key `colony.alhpa`; expected one of "),
            "{e}"
        );
        for &key in Key::ALL {
            assert!(e.contains(key.path()), "{e}");
        }
        assert!(!e.contains("space.grid"), "{e}");
        assert!("space.grid".parse::<Key>().is_err());
        assert!("alpha".parse::<Key>().is_err());
    }

    #[test]
    fn out_of_range_values_name_key_value_and_range() {
        let mut s = Scenario::paper();
        let e = |r: Result<(), Invalid>| r.map_err(|e| e.to_string()).unwrap_err();
        assert_eq!(
            e(Key::Ants.set(&mut s, 0.0)),
            "`colony.ants` = 0: must be in [1, 100000]"
        );
        assert_eq!(
            e(Key::Iterations.set(&mut s, 2.5)),
            "`colony.iterations` = 2.5: must be a whole number in [1, 1000000]"
        );
        assert_eq!(
            e(Key::MaxTurnDeg.set(&mut s, 0.0)),
            "`aircraft.max_turn_deg` = 0.0: must be in (0.0, 180.0]"
        );
        assert_eq!(
            e(Key::Rho.set(&mut s, f64::NAN)),
            "`colony.rho` = NaN: must be in (0.0, 1.0)"
        );
        assert_eq!(s, Scenario::paper(), "a refused value changes nothing");
        s.space.base_altitude_km = 1.0;
        s.space.ceiling_km = 0.5;
        assert_eq!(
            e(Key::CeilingKm.validate(&s)),
            "`space.ceiling_km` = 0.5: must be in (1.0, 2000.0] (above base_altitude_km)"
        );
        assert!(Key::CeilingKm.check(0.5).is_ok(), "its own range allows it");
    }

    #[test]
    fn float_ranges_follow_the_table() {
        for (name, range) in crate::params::FLOAT_RANGES {
            let key = Key::find(Section::Colony, name).unwrap_or_else(|| panic!("{name}"));
            assert_eq!(key.range(), range);
            assert!(!key.is_integer());
        }
    }
}
