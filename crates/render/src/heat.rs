//! The pheromone heatmap's colour scale, fixed for a run so that a colour means the same
//! τ in every iteration (the 3D view, the top view, the legend, `iaca render` and its GIF).
//!
//! τ maps to an intensity 0..=1 on a log scale from the colony's floor (τ_min; τ0 for
//! the unbounded `aca`: intensity 0, drawn transparent) up to the highest τ the colony
//! can reach ([`HeatScale::for_colony`]): intensity 1, the brightest colour. A node at
//! the floor (pheromone evaporated from a node no ant crossed) shows the bare terrain;
//! τ0 sits in the lower part of the scale, a faint tint that fades as it evaporates. The intensity
//! picks both the colour ([`color`], the inferno map) and how opaque it is over the
//! terrain ([`weight`]); the terrain shader applies the same two functions.

use egui::Color32;
use iaca::colony::rules::Bounds;
use iaca::{Colony, ColonyParams, Variant, World};

/// The smallest ratio τ_hi / τ_lo a scale spans (a scale narrower than that would
/// turn pheromone noise into full colour).
const MIN_SPAN_RATIO: f32 = 2.0;

/// A fixed τ → intensity map: `ln(τ/τ_lo) / ln(τ_hi/τ_lo)`, clamped to 0..=1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeatScale {
    /// τ at intensity 0 (transparent): the colony's floor τ_min (τ0 when unbounded).
    pub tau_lo: f32,
    /// τ at intensity 1 (the brightest colour): the highest τ the colony can reach.
    pub tau_hi: f32,
}

impl HeatScale {
    /// The scale from `tau_lo` to `tau_hi`, widened to span at least a factor
    /// `MIN_SPAN_RATIO` above `tau_lo`; a non-positive or non-finite `tau_lo` becomes
    /// `tau_hi / 100` (the log scale needs a positive start).
    pub fn new(tau_lo: f32, tau_hi: f32) -> Self {
        let hi = if tau_hi.is_finite() && tau_hi > 0.0 {
            tau_hi
        } else {
            1.0
        };
        let lo = if tau_lo.is_finite() && tau_lo > 0.0 {
            tau_lo
        } else {
            hi / 100.0
        };
        Self {
            tau_lo: lo,
            tau_hi: hi.max(lo * MIN_SPAN_RATIO),
        }
    }

    /// The scale of a run of `variant` with `params` on `world`: from τ_min (τ0 for
    /// the unbounded `aca`, whose τ decays towards 0) to
    /// * τ_max for the bounded variants (`iaca`, `former-iaca`, and `iaca-plus` with
    ///   `plus_p_best` = 0): τ never exceeds it;
    /// * for `iaca-plus` with MAX–MIN bounds, the larger of τ_max and the highest bound
    ///   a best path can derive, (N + 2)·Q / d_SG, d_SG the straight start–goal distance
    ///   (no path is shorter);
    /// * for the unbounded `aca`, the fixed point of its update on a node every ant
    ///   crosses on a path of length d_SG, w·N·Q / (ρ·d_SG) (w the deposit weight), which
    ///   no node's τ settles above.
    ///
    /// The goal's τ_goal, above τ0, shows as a bright spot from iteration 0.
    pub fn for_colony(world: &World, variant: Variant, params: &ColonyParams) -> Self {
        let rules = variant.rules();
        let pitch = world.pitch_km();
        let d_sg_km = world
            .goal_dist_km(world.start())
            .max(pitch[0].min(pitch[1]))
            .max(1e-9);
        let ants = f64::from(params.ants);
        let hi = match rules.bounds {
            Bounds::Fixed => params.tau_max,
            Bounds::MaxMin if params.plus_p_best > 0.0 => {
                params.tau_max.max((ants + 2.0) * params.q / d_sg_km)
            }
            Bounds::MaxMin => params.tau_max,
            Bounds::Unbounded => {
                let again = if rules.deposit.iteration_best() {
                    1.0
                } else {
                    0.0
                };
                let per_ant = if rules.deposit.all_ants() { ants } else { 0.0 };
                rules.deposit.weight(params) * (per_ant + again) * params.q
                    / (params.rho.max(1e-9) * d_sg_km)
            }
        };
        let lo = match rules.bounds {
            Bounds::Fixed | Bounds::MaxMin => params.tau_min,
            Bounds::Unbounded => params.tau0,
        };
        Self::new(lo as f32, hi as f32)
    }

    /// The scale of `colony`'s run (its world, variant and parameters in force).
    pub fn of(colony: &Colony) -> Self {
        Self::for_colony(colony.world(), colony.variant(), colony.params())
    }

    /// The intensity of `tau`, 0..=1 (NaN maps to 0).
    pub fn intensity(&self, tau: f32) -> f32 {
        let v = (tau / self.tau_lo).ln() / (self.tau_hi / self.tau_lo).ln();
        if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) }
    }

    /// The τ at intensity `v` (0..=1): the legend's tick values.
    pub fn tau_at(&self, v: f32) -> f32 {
        self.tau_lo * (self.tau_hi / self.tau_lo).powf(v.clamp(0.0, 1.0))
    }

    /// [`HeatScale::intensity`] of every node: the heatmap input of [`crate::Overlays`].
    /// A uniform field (every node at one τ but at most one, the goal's τ_goal: a run's
    /// start) says nothing about where ants went, so it is drawn as bare terrain (all
    /// 0); the legend names its value.
    pub fn intensities(&self, tau: &[f32]) -> Vec<f32> {
        if is_uniform(tau) {
            return vec![0.0; tau.len()];
        }
        tau.iter().map(|&t| self.intensity(t)).collect()
    }
}

/// Whether every value but at most one is the same.
pub fn is_uniform(tau: &[f32]) -> bool {
    tau.is_empty() || uniform_value(tau).is_some()
}

/// The value every node but at most one (the goal's τ_goal) holds, if there is one.
pub fn uniform_value(tau: &[f32]) -> Option<f32> {
    let &common = match tau {
        [a, b, c, ..] if a != b && a != c => b,
        [a, ..] => a,
        [] => return None,
    };
    // Stops at the second value that differs: a field of a running colony is told at once.
    tau.iter()
        .filter(|&&t| t != common)
        .nth(1)
        .is_none()
        .then_some(common)
}

/// The heat colour of intensity `v` (0..=1): the inferno map from its dark purple
/// (0.1) to its pale yellow (1.0); the terrain shader uses the same polynomial.
pub fn color(v: f32) -> Color32 {
    let t = 0.1 + 0.9 * v.clamp(0.0, 1.0);
    let c = [
        [0.000_218_94, 0.001_651, -0.019_480_9],
        [0.106_513_42, 0.563_956_4, 3.932_712_4],
        [11.602_493, -3.972_854, -15.942_394],
        [-41.703_996, 17.436_4, 44.354_145],
        [77.162_94, -33.402_36, -81.807_31],
        [-71.319_43, 32.626_064, 73.209_52],
        [25.131_126, -12.242_669, -23.070_325],
    ];
    let ch = |i: usize| {
        let x = c.iter().rev().fold(0.0f32, |acc, k| acc * t + k[i]);
        (x.clamp(0.0, 1.0) * 255.0).round() as u8
    };
    Color32::from_rgb(ch(0), ch(1), ch(2))
}

/// How opaque the heat colour of intensity `v` is over the terrain: 0 at intensity 0,
/// rising linearly to its full 0.9 at [`WEIGHT_FULL`] (the shader's `heat_weight`).
/// Linear, so that the faint trails just above the scale's start still show.
pub fn weight(v: f32) -> f32 {
    (v / WEIGHT_FULL).clamp(0.0, 1.0) * MAX_WEIGHT
}

/// The intensity from which the heat is at its full opacity.
pub const WEIGHT_FULL: f32 = 0.5;
/// The heat's full opacity (the terrain's shading still shows through).
pub const MAX_WEIGHT: f32 = 0.9;
