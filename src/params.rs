//! Colony parameters: the paper's Section 4 values, their allowed ranges and validation.

use serde::{Deserialize, Serialize};

use crate::error::{Invalid, KeyPath, ParamError};

/// Parameters of every colony variant (`iaca`, `former-iaca`, `aca`).
///
/// The names follow the paper: ξ (`xi`) local decay, ρ (`rho`) evaporation,
/// Q (`q`) pheromone strength, w the distance weight of eq. (7), α and β the
/// exponents of eq. (12)–(13), q0 the exploitation threshold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ColonyParams {
    /// I_max: iterations of a run.
    pub iterations: u32,
    /// N: ants per iteration.
    pub ants: u32,
    /// ξ, local pheromone decay of eq. (2), in (0, 1).
    pub xi: f64,
    /// ρ, pheromone volatility of eq. (3), in (0, 1).
    pub rho: f64,
    /// Q, pheromone strength of eq. (5)–(6).
    pub q: f64,
    /// Lower pheromone bound.
    pub tau_min: f64,
    /// Upper pheromone bound.
    pub tau_max: f64,
    /// w, weight of the leg length in the distance factor of eq. (7), in (0, 1).
    pub w: f64,
    /// α, importance of pheromone.
    pub alpha: f64,
    /// β, importance of the heuristic.
    pub beta: f64,
    /// q0 of eq. (12), in [0, 1].
    pub q0: f64,
    /// Initial pheromone of every node but the goal (not given by the paper).
    pub tau0: f64,
    /// Initial pheromone of the goal node (not given by the paper: "a big value").
    pub tau_goal: f64,
}

impl Default for ColonyParams {
    fn default() -> Self {
        Self::paper_defaults()
    }
}

/// A closed, open or half-open interval used to check and describe a parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Whether `lo` itself is allowed.
    pub lo_inclusive: bool,
    /// Upper end (may be infinite).
    pub hi: f64,
    /// Whether `hi` itself is allowed.
    pub hi_inclusive: bool,
}

impl Interval {
    /// `(lo, hi)`.
    pub const fn open(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            lo_inclusive: false,
            hi,
            hi_inclusive: false,
        }
    }
    /// `[lo, hi]`.
    pub const fn closed(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            lo_inclusive: true,
            hi,
            hi_inclusive: true,
        }
    }
    /// `(lo, hi]`.
    pub const fn left_open(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            lo_inclusive: false,
            hi,
            hi_inclusive: true,
        }
    }
    /// `(0, ∞)`.
    pub const POSITIVE: Self = Self::open(0.0, f64::INFINITY);
    /// `[0, ∞)`.
    pub const NON_NEGATIVE: Self = Self {
        lo: 0.0,
        lo_inclusive: true,
        hi: f64::INFINITY,
        hi_inclusive: false,
    };

    /// Whether `v` lies inside (NaN never does).
    pub fn contains(&self, v: f64) -> bool {
        let lo_ok = if self.lo_inclusive {
            v >= self.lo
        } else {
            v > self.lo
        };
        let hi_ok = if self.hi_inclusive {
            v <= self.hi
        } else {
            v < self.hi
        };
        lo_ok && hi_ok && !v.is_nan()
    }

    /// Check `v`, naming `key` in the error.
    pub fn check(&self, key: KeyPath, v: f64) -> Result<(), Invalid> {
        if self.contains(v) && v.is_finite() {
            Ok(())
        } else {
            Err(Invalid {
                key,
                value: fmt_num(v),
                reason: format!("must be in {self}"),
            })
        }
    }
}

impl std::fmt::Display for Interval {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let end = |v: f64| {
            if v.is_infinite() {
                "∞".to_owned()
            } else {
                fmt_num(v)
            }
        };
        write!(
            f,
            "{}{}, {}{}",
            if self.lo_inclusive { '[' } else { '(' },
            end(self.lo),
            end(self.hi),
            if self.hi_inclusive && self.hi.is_finite() {
                ']'
            } else {
                ')'
            }
        )
    }
}

/// Format a number as the user would write it (`0.3`, `60.0`, `1e-9`, `1e308`):
/// magnitudes of at least 1e15 or below 1e-6 in the shortest exponent form, so a
/// message never spells out a 309-digit number.
pub fn fmt_num(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && (a >= 1e15 || (a > 0.0 && a < 1e-6)) {
        format!("{v:e}")
    } else if v.is_finite() && v == v.trunc() {
        format!("{v:.1}")
    } else {
        format!("{v}")
    }
}

/// The allowed range of every floating-point colony parameter, by TOML key.
pub const FLOAT_RANGES: [(&str, Interval); 11] = [
    ("xi", Interval::open(0.0, 1.0)),
    ("rho", Interval::open(0.0, 1.0)),
    ("q", Interval::POSITIVE),
    ("tau_min", Interval::POSITIVE),
    ("tau_max", Interval::POSITIVE),
    ("w", Interval::open(0.0, 1.0)),
    ("alpha", Interval::closed(0.0, 20.0)),
    ("beta", Interval::closed(0.0, 20.0)),
    ("q0", Interval::closed(0.0, 1.0)),
    ("tau0", Interval::POSITIVE),
    ("tau_goal", Interval::POSITIVE),
];

/// Largest number of ants per iteration.
pub const MAX_ANTS: u32 = 100_000;
/// Largest number of iterations per run.
pub const MAX_ITERATIONS: u32 = 1_000_000;

impl ColonyParams {
    /// The paper's Section 4 values, plus our documented `tau0 = 1` and `tau_goal = tau_max`.
    pub const fn paper_defaults() -> Self {
        Self {
            iterations: 50,
            ants: 20,
            xi: 0.3,
            rho: 0.3,
            q: 60.0,
            tau_min: 0.4,
            tau_max: 6.0,
            w: 0.3,
            alpha: 2.5,
            beta: 1.5,
            q0: 0.8,
            tau0: 1.0,
            tau_goal: 6.0,
        }
    }

    /// The value of a floating-point parameter by TOML key.
    pub fn float(&self, key: &str) -> Option<f64> {
        Some(match key {
            "xi" => self.xi,
            "rho" => self.rho,
            "q" => self.q,
            "tau_min" => self.tau_min,
            "tau_max" => self.tau_max,
            "w" => self.w,
            "alpha" => self.alpha,
            "beta" => self.beta,
            "q0" => self.q0,
            "tau0" => self.tau0,
            "tau_goal" => self.tau_goal,
            _ => return None,
        })
    }

    /// Check every parameter against its range; keys are reported under `colony.`.
    ///
    /// ```
    /// let mut p = iaca::ColonyParams::paper_defaults();
    /// assert!(p.validate().is_ok());
    /// p.rho = 1.5;
    /// assert_eq!(p.validate().unwrap_err().to_string(),
    ///     "invalid colony parameter: `colony.rho` = 1.5: must be in (0.0, 1.0)");
    /// ```
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check().map_err(ParamError)
    }

    fn check(&self) -> Result<(), Invalid> {
        let key = |k: &'static str| KeyPath::keys(&["colony", k]);
        if !(1..=MAX_ITERATIONS).contains(&self.iterations) {
            return Err(Invalid {
                key: key("iterations"),
                value: self.iterations.to_string(),
                reason: format!("must be in [1, {MAX_ITERATIONS}]"),
            });
        }
        if !(1..=MAX_ANTS).contains(&self.ants) {
            return Err(Invalid {
                key: key("ants"),
                value: self.ants.to_string(),
                reason: format!("must be in [1, {MAX_ANTS}]"),
            });
        }
        for (name, range) in FLOAT_RANGES {
            let v = self.float(name).unwrap_or(f64::NAN);
            let static_name: &'static str = name;
            range.check(key(static_name), v)?;
        }
        if self.tau_min >= self.tau_max {
            return Err(Invalid {
                key: key("tau_min"),
                value: fmt_num(self.tau_min),
                reason: format!("must be below tau_max = {}", fmt_num(self.tau_max)),
            });
        }
        for (name, v) in [("tau0", self.tau0), ("tau_goal", self.tau_goal)] {
            Interval::closed(self.tau_min, self.tau_max)
                .check(key(name), v)
                .map_err(|mut e| {
                    e.reason.push_str(" (between tau_min and tau_max)");
                    e
                })?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_defaults_are_valid() {
        assert!(ColonyParams::paper_defaults().validate().is_ok());
    }

    #[test]
    fn interval_display() {
        assert_eq!(Interval::open(0.0, 1.0).to_string(), "(0.0, 1.0)");
        assert_eq!(Interval::closed(0.0, 1.0).to_string(), "[0.0, 1.0]");
        assert_eq!(Interval::POSITIVE.to_string(), "(0.0, ∞)");
    }

    #[test]
    fn numbers_print_short() {
        assert_eq!(fmt_num(0.3), "0.3");
        assert_eq!(fmt_num(60.0), "60.0");
        assert_eq!(fmt_num(-0.0), "-0.0");
        assert_eq!(fmt_num(123_456.5), "123456.5");
        assert_eq!(fmt_num(1e308), "1e308");
        assert_eq!(fmt_num(-1.5e20), "-1.5e20");
        assert_eq!(fmt_num(f64::MAX), "1.7976931348623157e308");
        assert_eq!(fmt_num(1e-9), "1e-9");
        assert_eq!(fmt_num(5e-324), "5e-324");
        assert_eq!(fmt_num(f64::NAN), "NaN");
        assert_eq!(fmt_num(f64::NEG_INFINITY), "-inf");
    }

    #[test]
    fn tau_order_is_checked() {
        let p = ColonyParams {
            tau_min: 6.0,
            tau_max: 0.4,
            ..ColonyParams::paper_defaults()
        };
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.contains("`colony.tau_min` = 6.0: must be below tau_max = 0.4"),
            "{e}"
        );
    }

    #[test]
    fn tau_goal_must_lie_within_bounds() {
        let p = ColonyParams {
            tau_goal: 10.0,
            ..ColonyParams::paper_defaults()
        };
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.contains("`colony.tau_goal` = 10.0: must be in [0.4, 6.0]"),
            "{e}"
        );
    }
}
