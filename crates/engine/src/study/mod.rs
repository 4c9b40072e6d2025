//! The reproduction study's engine side (`docs/reproduction.md`) and the
//! iaca-plus study (`docs/model.md`): everything that computes, so that the
//! command line only parses, shows progress and writes.
//!
//! * This module: the algebra of one pheromone deposit under eq. (2)–(3).
//! * [`data`]: the `iaca sweep --json` files the report reads, their checks and
//!   their roles; [`gains`]: the paper's figure of merit read from them.
//! * [`trace`]: a per-iteration pheromone trace of a colony run and its summary
//!   over many seeds; [`analysis`]: the optima and traces behind the report.
//! * [`layouts`]: seeded random threat layouts; [`plus_layouts`]: the iaca-plus
//!   layouts of `scenarios/plus/` (with [`python_random`], the generator they
//!   were first drawn with).
//! * [`protocol`]: Table 1 as the paper ran it, 100-run blocks over many seeds, its
//!   timing claim and its Figures 1–2.
//! * [`ablation`]: the iaca-plus ablation table.
//! * [`error`]: the errors, [`StudyError`].
//!
//! Reference: "Improved ant colony algorithm for path planning of fixed wing
//! unmanned aerial vehicle" (`shared/paper/iaca-fixed-wing-uav.md`), Section 3.1.

pub mod ablation;
pub mod analysis;
pub mod data;
pub mod error;
pub mod gains;
pub mod layouts;
pub mod plus_layouts;
pub mod protocol;
pub mod python_random;
pub mod trace;

pub use error::StudyError;

use crate::params::ColonyParams;

/// Eq. (3) on one node: `clamp((1−ρ)·τ + ρ·Σ Q/L_n, τ_min, τ_max)`, one `L_n` per
/// deposit the node receives (the former IACA: only the iteration-best tour's; the
/// IACA: every successful tour through the node, plus the iteration-best again).
///
/// ```
/// let p = iaca::ColonyParams::paper_defaults();
/// // A node at τ_min on a 120 km iteration-best tour of the former IACA:
/// // 0.7·0.4 + 0.3·60/120 = 0.28 + 0.15.
/// let tau = iaca::study::deposit(p.tau_min, &[120.0], &p);
/// assert!((tau - 0.43).abs() < 1e-12);
/// ```
pub fn deposit(tau: f64, lengths_km: &[f64], p: &ColonyParams) -> f64 {
    let added: f64 = lengths_km.iter().map(|l| p.q / l).sum();
    ((1.0 - p.rho) * tau + p.rho * added).clamp(p.tau_min, p.tau_max)
}

/// Eq. (2) on one node: `max(τ_min, (1−ξ)·τ)` (the colony clamps after it too).
///
/// ```
/// let p = iaca::ColonyParams::paper_defaults();
/// assert!((iaca::study::after_local_update(0.43, &p) - 0.4).abs() < 1e-12);
/// ```
pub fn after_local_update(tau: f64, p: &ColonyParams) -> f64 {
    ((1.0 - p.xi) * tau).clamp(p.tau_min, p.tau_max)
}

/// The tour length at or above which one deposit on a node at τ_min leaves it at
/// τ_min: `(1−ρ)·τ_min + ρ·Q/L ≤ τ_min ⇔ L ≥ Q/τ_min`, whatever ρ is
/// (150 km with the paper's Q = 60 and τ_min = 0.4).
///
/// ```
/// let p = iaca::ColonyParams::paper_defaults();
/// assert!((iaca::study::break_even_length_km(&p) - 150.0).abs() < 1e-12);
/// ```
pub fn break_even_length_km(p: &ColonyParams) -> f64 {
    p.q / p.tau_min
}

/// The largest τ a node may hold after the local update and still be driven back to
/// τ_min by one more ant: `τ_min / (1−ξ)` (0.571 with the paper's values).
///
/// ```
/// let p = iaca::ColonyParams::paper_defaults();
/// assert!((iaca::study::local_reset_threshold(&p) - 0.4 / 0.7).abs() < 1e-12);
/// ```
pub fn local_reset_threshold(p: &ColonyParams) -> f64 {
    p.tau_min / (1.0 - p.xi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_former_deposit_at_tau_min_is_0_28_plus_18_over_l() {
        let p = ColonyParams::paper_defaults();
        for l in [100.0_f64, 120.0, 129.0, 140.0, 150.0, 200.0] {
            let expected = (0.28 + 18.0 / l).max(0.4);
            assert!((deposit(0.4, &[l], &p) - expected).abs() < 1e-12, "{l}");
        }
        // At or above Q/τ_min = 150 km the deposit leaves the node at τ_min.
        assert!((deposit(0.4, &[150.0], &p) - 0.4).abs() < 1e-12);
        assert!((deposit(0.4, &[180.0], &p) - 0.4).abs() < 1e-12);
        assert!(deposit(0.4, &[149.0], &p) > 0.4);
        // One more ant then drives any such node back to τ_min.
        for l in [100.0, 120.0, 150.0] {
            let after = deposit(0.4, &[l], &p);
            assert!(after < local_reset_threshold(&p), "{l}");
            assert!((after_local_update(after, &p) - 0.4).abs() < 1e-12);
        }
    }

    #[test]
    fn many_deposits_reach_the_upper_bound() {
        let p = ColonyParams::paper_defaults();
        // 20 ants on 130 km tours plus the iteration-best again, from τ_min:
        // 0.28 + 0.3·21·60/130 = 3.19.
        let l = [130.0; 21];
        assert!((deposit(0.4, &l, &p) - (0.28 + 0.3 * 21.0 * 60.0 / 130.0)).abs() < 1e-12);
        assert!(
            (deposit(5.0, &l, &p) - 6.0).abs() < 1e-12,
            "clamped to τ_max"
        );
    }

    #[test]
    fn the_colony_agrees_with_the_algebra() {
        // The engine's own pheromone store, driven by hand like one former-IACA
        // iteration: a local update, then the global update with one deposit.
        use crate::colony::pheromone::Pheromone;
        let p = ColonyParams::paper_defaults();
        let mut ph = Pheromone::new(2, 1, 0.5, 6.0, [p.tau_min, p.tau_max], p.alpha, p.rho);
        ph.local_update(0, 1.0 - p.xi, (1.0 - p.xi).powf(p.alpha));
        assert!((ph.value(0) - after_local_update(0.5, &p)).abs() < 1e-12);
        let l = 131.0;
        ph.global_update(&[0], &[p.q / l, 0.0], p.rho);
        assert!((ph.value(0) - deposit(0.4, &[l], &p)).abs() < 1e-12);
    }
}
