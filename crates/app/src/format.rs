//! The app's number formats: one rule per unit, used by every panel, view, plot and
//! status line that shows such a number (the engine and the command line keep their own).
//!
//! - Kilometres shown as a reading (path lengths, optima, heights, positions, the
//!   plots' hover texts): two decimals, 10 m, `45.36 km`, `4.90 km`.
//! - Kilometres in an editable box: the stored value, two decimals at least and three
//!   (the metre) where it has them: `46.55`, `0.125`.
//! - Dimensionless parameters (α, β, ρ, τ, Q …): the value to three decimals at most,
//!   trailing zeros dropped, whole numbers without a point: `1.5`, `2.5`, `0.05`, `60`;
//!   magnitudes below 0.001 in exponent form (`2.5e-5`) so they never read as `0`.
//! - Factors (the vertical exaggeration): one decimal and `×`: `8.0×`, `20.0×`.
//! - Percentages in the views and status lines (gaps, differences, success rates):
//!   one decimal, a space before `%`, signed where it is a difference: `14.0 %`,
//!   `+6.9 %`. The Experiments workspace's tables keep the command line's two
//!   decimals (`+0.15 %`), so a table reads the same in both.
//! - Playback speeds: one decimal and `it/s`: `4.0 it/s`, `0.5 it/s`.
//! - A scale bar names its round 1-2-5 length as a dimensionless number (`20 km`,
//!   `0.5 km`): it is a length drawn, not a reading.

/// Decimals of a kilometre reading: 10 m.
pub const KM_DECIMALS: usize = 2;
/// Most decimals of a kilometre box: 1 m.
pub const KM_FIELD_MAX_DECIMALS: usize = 3;
/// Most decimals of a dimensionless parameter.
pub const NUMBER_MAX_DECIMALS: usize = 3;
/// Decimals of a factor.
pub const FACTOR_DECIMALS: usize = 1;

/// `v` to `max` decimals, trailing zeros (and a trailing point) dropped, but at least
/// `min` decimals kept; −0 written 0.
fn trimmed(v: f64, min: usize, max: usize) -> String {
    let mut s = format!("{v:.max$}");
    if let Some(point) = s.find('.') {
        let keep = point + 1 + min;
        while s.len() > keep && s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s = s.trim_start_matches('-').to_owned();
    }
    s
}

/// A kilometre reading without its unit: `45.36`.
pub fn km_value(v_km: f64) -> String {
    let s = format!("{v_km:.KM_DECIMALS$}");
    // A value that rounds to zero reads 0.00, not −0.00.
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_owned()
    } else {
        s
    }
}

/// A kilometre reading with its unit: `45.36 km`.
pub fn km(v_km: f64) -> String {
    format!("{} km", km_value(v_km))
}

/// A flight time, to the second: `74 min 24 s`, `42 s`.
pub fn duration(v_s: f64) -> String {
    let total = v_s.max(0.0).round() as u64;
    let (min, s) = (total / 60, total % 60);
    if min == 0 {
        format!("{s} s")
    } else {
        format!("{min} min {s} s")
    }
}

/// A length read in metres, to the metre: `110 m`.
pub fn metres(v_km: f64) -> String {
    format!("{:.0} m", v_km * 1000.0)
}

/// A point on the map, km: `(12.35, 40.10) km`.
pub fn km_point(p_km: [f64; 2]) -> String {
    format!("({}, {}) km", km_value(p_km[0]), km_value(p_km[1]))
}

/// A kilometre box's text without its unit: `46.55`, `0.125`, `4.90`.
pub fn km_field(v_km: f64) -> String {
    trimmed(v_km, KM_DECIMALS, KM_FIELD_MAX_DECIMALS)
}

/// A dimensionless parameter: `1.5`, `0.05`, `60`, `2.5e-5`.
pub fn number(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a > 0.0 && a < 0.001 {
        let e = format!("{v:.2e}");
        // Trim the mantissa's zeros: 2.50e-5 → 2.5e-5.
        match e.split_once('e') {
            Some((m, exp)) => format!("{}e{exp}", trimmed(m.parse().unwrap_or(v), 0, 2)),
            None => e,
        }
    } else {
        trimmed(v, 0, NUMBER_MAX_DECIMALS)
    }
}

/// The colony parameters the paper varies: `α 2.5 · β 1.5 · ρ 0.3 · ξ 0.3 · q0 0.8`.
pub fn key_params(p: &iaca::ColonyParams) -> String {
    format!(
        "α {} · β {} · ρ {} · ξ {} · q0 {}",
        number(p.alpha),
        number(p.beta),
        number(p.rho),
        number(p.xi),
        number(p.q0)
    )
}

/// Decimals of a percentage in the views.
pub const PERCENT_DECIMALS: usize = 1;

/// A share or rate: `14.0 %`.
pub fn percent(v_percent: f64) -> String {
    format!("{v_percent:.PERCENT_DECIMALS$} %")
}

/// A difference in percent, signed: `+6.9 %`, `-12.8 %`.
pub fn signed_percent(v_percent: f64) -> String {
    format!("{v_percent:+.PERCENT_DECIMALS$} %")
}

/// A playback speed: `4.0 it/s`.
pub fn speed(v_ips: f64) -> String {
    format!("{v_ips:.1} it/s")
}

/// A factor's number without its sign: `8.0`.
pub fn factor_value(x: f64) -> String {
    format!("{x:.FACTOR_DECIMALS$}")
}

/// A factor: `8.0×`.
pub fn factor(x: f64) -> String {
    format!("{}×", factor_value(x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentages_and_speeds_have_one_rule_each() {
        assert_eq!(percent(14.0), "14.0 %");
        assert_eq!(percent(2.0 / 3.0 * 100.0), "66.7 %");
        assert_eq!(signed_percent(6.94), "+6.9 %");
        assert_eq!(signed_percent(-12.84), "-12.8 %");
        assert_eq!(speed(4.0), "4.0 it/s");
        assert_eq!(speed(0.5), "0.5 it/s");
    }

    #[test]
    fn kilometres() {
        assert_eq!(km(45.3612), "45.36 km");
        assert_eq!(km(4.9), "4.90 km");
        assert_eq!(km(-0.001), "0.00 km");
        assert_eq!(km(-1.5), "-1.50 km");
        assert_eq!(km_point([12.345, 40.1]), "(12.35, 40.10) km");
        assert_eq!(km_field(46.55), "46.55");
        assert_eq!(km_field(0.125), "0.125");
        assert_eq!(km_field(4.9), "4.90");
        assert_eq!(km_field(3.0), "3.00");
    }

    #[test]
    fn numbers_and_factors() {
        assert_eq!(number(1.5), "1.5");
        assert_eq!(number(2.50), "2.5");
        assert_eq!(number(0.05), "0.05");
        assert_eq!(number(60.0), "60");
        assert_eq!(number(9.5), "9.5");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(0.123_456), "0.123");
        assert_eq!(number(2.5e-5), "2.5e-5");
        assert_eq!(factor(8.0), "8.0×");
        assert_eq!(factor(20.0), "20.0×");
        assert_eq!(factor(1.0), "1.0×");
    }

    #[test]
    fn flight_times_and_metres() {
        assert_eq!(duration(4464.4), "74 min 24 s");
        assert_eq!(duration(42.0), "42 s");
        assert_eq!(duration(59.6), "1 min 0 s");
        assert_eq!(metres(0.1104), "110 m");
    }
}
