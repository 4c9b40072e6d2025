//! The mountain terrain of eq. (1) and the wind-shear cylinders.
//!
//! Coordinates: x east, y north, z up, all in km; the ground plane spans
//! `[0, X] × [0, Y]`.
//!
//! With a DEM (`[terrain] dem`), the ground under eq. (1)'s peaks comes from data:
//! z1(x, y) = z0 + (DEM(lat, lon) − origin_amsl_m) / 1000 + Σ peaks, (lat, lon) the
//! point's WGS84 position by the exports' conversion ([`crate::dem::DemGround`]).

use crate::dem::DemGround;
use crate::error::{Invalid, KeyPath};
use crate::scenario::{Peak, Scenario, WindShear};

/// Relative margin around a squared distance within which only the exact `hypot`
/// decides (squares and `hypot` differ by a few ulps, far less than this).
pub(crate) const SQ_MARGIN: f64 = 1e-9;

/// Eq. (1)'s terms are left out where they are below `TERRAIN_TOL_KM / peaks` (see
/// [`Terrain::altitude_km`]), so that the terms left out at any point add up to less
/// than this, km: a grid's cost grows with the area each peak reaches, not with nodes
/// × peaks.
pub const TERRAIN_TOL_KM: f64 = 1e-12;

/// The exponent `q = dx² + dy²` beyond which the term `h · e^(−q)` of a peak of
/// height `h` is below `TERRAIN_TOL_KM / peaks`: `ln(h · peaks / TERRAIN_TOL_KM)`
/// (−∞ for a peak of height 0, whose term is 0 everywhere).
pub fn cutoff_q(height_km: f64, peaks: usize) -> f64 {
    (height_km * peaks as f64 / TERRAIN_TOL_KM).ln()
}

/// Peak `p`'s term of eq. (1), `h · e^(−a − b)`, from its squared offsets `a = dx²`,
/// `b = dy²`, or `None` where it is left out (`a + b` beyond its `cut_q`): the one
/// rule [`Terrain::altitude_km`] and the world's row sums both apply.
#[inline]
pub(crate) fn kept_term(p: &Peak, a: f64, b: f64, cut_q: f64) -> Option<f64> {
    (a + b <= cut_q).then(|| p.height_km * (-a - b).exp())
}

/// Terrain altitude z1(x, y) of eq. (1) and the threats above it.
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    /// z0.
    pub base_altitude_km: f64,
    /// The peaks.
    pub peaks: Vec<Peak>,
    /// The wind-shear cylinders.
    pub wind_shears: Vec<WindShear>,
    /// The ground from a DEM (`[terrain] dem`, read and placed by `[geo]`), if any.
    pub dem: Option<DemGround>,
}

impl Terrain {
    /// The terrain of a scenario. A `[terrain] dem` is used when it was read (by
    /// [`Scenario::load`] or [`Scenario::read_dem`]) and `[geo]` places it;
    /// [`Terrain::check`] says whether the scenario's grid can be planned over it.
    pub fn new(s: &Scenario) -> Self {
        let dem = s.space.terrain.as_ref().and_then(|t| {
            let dem = t.loaded.dem()?;
            let geo = s.geo?;
            Some(DemGround::new(
                dem.clone(),
                geo,
                s.space.grid,
                s.space.pitch_km(),
            ))
        });
        Self {
            base_altitude_km: s.space.base_altitude_km,
            peaks: s.peaks.clone(),
            wind_shears: s.wind_shears.clone(),
            dem,
        }
    }

    /// Whether a scenario's terrain can be planned over: without `[terrain]` always;
    /// with it, its DEM was read, `[geo]` places it, and every node lies inside the DEM
    /// with no void among the samples the nodes read ([`DemGround::check`]). The error
    /// names `terrain.dem`, the file and the reason.
    pub fn check(s: &Scenario) -> Result<(), Invalid> {
        let Some(t) = &s.space.terrain else {
            return Ok(());
        };
        let fail = |reason: String| Invalid {
            key: KeyPath::keys(&["terrain", "dem"]),
            value: format!("{:?}", t.dem),
            reason,
        };
        let Some(dem) = t.loaded.dem() else {
            return Err(fail("the DEM file has not been read".into()));
        };
        let Some(geo) = s.geo else {
            return Err(fail(crate::scenario::DEM_NEEDS_GEO.into()));
        };
        DemGround::new(dem.clone(), geo, s.space.grid, s.space.pitch_km())
            .check(s.space.grid, s.space.pitch_km())
            .map_err(fail)
    }

    /// z0 plus the DEM's part at `(x, y)` (the ground without eq. (1)'s peaks), km:
    /// z0 alone without a DEM.
    #[inline]
    pub fn ground_km(&self, x_km: f64, y_km: f64) -> f64 {
        match &self.dem {
            None => self.base_altitude_km,
            Some(g) => self.base_altitude_km + g.offset_km(x_km, y_km),
        }
    }

    /// A bound on the magnitude of the DEM part's gradient over the grid, km per km
    /// (0 without a DEM; see [`DemGround::slope_bound`]).
    pub fn dem_slope_bound(&self) -> f64 {
        self.dem.as_ref().map_or(0.0, DemGround::slope_bound)
    }

    /// Eq. (1): z1(x, y) = z0 (+ the DEM's part, [`Terrain::ground_km`]) + Σ h_m exp(−((x−x_m)/x_sm)² − ((y−y_m)/y_sm)²), the
    /// peaks summed in order, leaving out each term whose exponent's magnitude
    /// `q = dx² + dy²` is above [`cutoff_q`]: every term left out is below
    /// [`TERRAIN_TOL_KM`] / peaks, so z1 is within [`TERRAIN_TOL_KM`] (10⁻¹² km) of the
    /// full sum (plus the rounding of the terms kept). The world's grid evaluates the
    /// same sum, bit for bit, visiting only the nodes each peak reaches.
    ///
    /// ```
    /// # let s = iaca::Scenario::paper();
    /// let t = iaca::Terrain::new(&s);
    /// let p = &s.peaks[0];
    /// let z = t.altitude_km(p.center_km[0], p.center_km[1]);
    /// assert!(z >= s.space.base_altitude_km + p.height_km);
    /// ```
    pub fn altitude_km(&self, x_km: f64, y_km: f64) -> f64 {
        let n = self.peaks.len();
        self.ground_km(x_km, y_km)
            + self
                .peaks
                .iter()
                .filter_map(|p| {
                    let dx = (x_km - p.center_km[0]) / p.spread_km[0];
                    let dy = (y_km - p.center_km[1]) / p.spread_km[1];
                    kept_term(p, dx * dx, dy * dy, cutoff_q(p.height_km, n))
                })
                .sum::<f64>()
    }

    /// The first wind-shear cylinder that contains the point `(x, y, z)`:
    /// horizontal distance ≤ r_m and z ≤ h'_m, within the [`tolerance`](crate::tolerance).
    ///
    /// Exactly [`tolerance::inside_cylinder`](crate::tolerance::inside_cylinder) of the
    /// `hypot` distance, but the (slow) `hypot` is only computed for points whose squared
    /// distance lies within a relative 10⁻⁹ of the rim: far from it the squared distance
    /// decides the same way.
    pub fn wind_shear_at(&self, x_km: f64, y_km: f64, z_km: f64) -> Option<usize> {
        self.wind_shears.iter().position(|w| {
            if !crate::tolerance::within_km(z_km, w.height_km) {
                return false;
            }
            let (dx, dy) = (x_km - w.center_km[0], y_km - w.center_km[1]);
            let rim = w.radius_km + crate::tolerance::LENGTH_TOL_KM;
            let (d2, rim2) = (dx * dx + dy * dy, rim * rim);
            if d2 > rim2 * (1.0 + SQ_MARGIN) {
                false
            } else if d2 < rim2 * (1.0 - SQ_MARGIN) {
                true
            } else {
                crate::tolerance::inside_cylinder(dx.hypot(dy), w.radius_km, z_km, w.height_km)
            }
        })
    }

    /// Whether `(x, y)` may lie inside some cylinder at some height: horizontally
    /// within its rim, or within the relative margin where only `hypot` decides.
    pub(crate) fn near_wind_shear(&self, x_km: f64, y_km: f64) -> bool {
        self.wind_shears.iter().any(|w| {
            let (dx, dy) = (x_km - w.center_km[0], y_km - w.center_km[1]);
            let rim = w.radius_km + crate::tolerance::LENGTH_TOL_KM;
            dx * dx + dy * dy <= rim * rim * (1.0 + SQ_MARGIN)
        })
    }

    /// Eq. (8)–(10): the smallest horizontal distance from `(x, y)` to any peak
    /// centre or wind-shear centre (hf_j). Infinite when there are no threats.
    ///
    /// The `hypot` distance of the nearest centre, as if every centre's were compared;
    /// only the centres whose squared distance is within a relative 10⁻⁹ of the smallest
    /// one get their `hypot` computed (the others cannot be the minimum).
    pub fn safety_km(&self, x_km: f64, y_km: f64) -> f64 {
        let centres = || {
            self.peaks
                .iter()
                .map(|p| p.center_km)
                .chain(self.wind_shears.iter().map(|w| w.center_km))
        };
        let d2 = |c: [f64; 2]| (x_km - c[0]).powi(2) + (y_km - c[1]).powi(2);
        let near2 = centres().map(d2).fold(f64::INFINITY, f64::min);
        if !near2.is_finite() {
            // No threats (or distances too large to square): compare every hypot.
            return centres()
                .map(|c| (x_km - c[0]).hypot(y_km - c[1]))
                .fold(f64::INFINITY, f64::min);
        }
        // The absolute term keeps every candidate where the squares are subnormal.
        let cut = near2 * (1.0 + SQ_MARGIN) + 1e-300;
        centres()
            .filter(|&c| d2(c) <= cut)
            .map(|c| (x_km - c[0]).hypot(y_km - c[1]))
            .fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn terrain() -> Terrain {
        Terrain {
            base_altitude_km: 0.1,
            peaks: vec![
                Peak {
                    center_km: [10.0, 10.0],
                    height_km: 2.0,
                    spread_km: [4.0, 2.0],
                },
                Peak {
                    center_km: [30.0, 0.0],
                    height_km: 1.0,
                    spread_km: [5.0, 5.0],
                },
            ],
            wind_shears: vec![WindShear {
                center_km: [0.0, 0.0],
                radius_km: 3.0,
                height_km: 1.5,
                velocity_km_h: [0.0, 0.0],
            }],
            dem: None,
        }
    }

    #[test]
    fn eq1_hand_computed() {
        // At (12, 11): peak 1: 2·exp(−(2/4)² − (1/2)²) = 2·exp(−0.5) = 1.2130613;
        // peak 2: 1·exp(−(18/5)² − (11/5)²) = exp(−12.96 − 4.84) = exp(−17.8) = 1.8554e−8.
        let z = terrain().altitude_km(12.0, 11.0);
        let expected = 0.1 + 2.0 * (-0.5f64).exp() + (-17.8f64).exp();
        assert!((z - expected).abs() < 1e-12, "{z} vs {expected}");
        assert!((z - 1.313_061_3).abs() < 1e-6);
    }

    /// The terms left out add up to less than `TERRAIN_TOL_KM`: against the full sum
    /// of eq. (1), at points near and far from thousands of peaks.
    #[test]
    fn the_cut_off_stays_within_its_bound() {
        let mut t = terrain();
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        t.peaks = (0..3000)
            .map(|_| Peak {
                center_km: [100.0 * next(), 100.0 * next()],
                height_km: 0.01 + 2.0 * next(),
                spread_km: [0.2 + 3.0 * next(), 0.2 + 3.0 * next()],
            })
            .collect();
        let full = |x: f64, y: f64| {
            t.base_altitude_km
                + t.peaks
                    .iter()
                    .map(|p| {
                        let dx = (x - p.center_km[0]) / p.spread_km[0];
                        let dy = (y - p.center_km[1]) / p.spread_km[1];
                        p.height_km * (-(dx * dx) - dy * dy).exp()
                    })
                    .sum::<f64>()
        };
        let mut differ = 0;
        for k in 0..2000 {
            let (x, y) = (100.0 * next(), 100.0 * next());
            let (culled, exact) = (t.altitude_km(x, y), full(x, y));
            // The bound, plus the rounding of summing 3000 terms of up to `exact` each.
            let rounding = 3000.0 * f64::EPSILON * exact.abs();
            assert!(
                (culled - exact).abs() <= TERRAIN_TOL_KM + rounding,
                "point {k} ({x}, {y}): {culled} vs {exact}"
            );
            differ += usize::from(culled != exact);
        }
        assert!(differ > 0, "some terms were left out");
    }

    #[test]
    fn wind_shear_cylinder_contains() {
        let t = terrain();
        assert_eq!(t.wind_shear_at(2.0, 2.0, 1.0), Some(0)); // d = 2.83 ≤ 3, z ≤ 1.5
        assert_eq!(t.wind_shear_at(2.0, 2.0, 1.6), None); // above the top
        assert_eq!(t.wind_shear_at(3.0, 1.0, 1.0), None); // d = 3.16 > 3
    }

    #[test]
    fn eq10_safety_is_min_distance() {
        // (3, 4) → wind shear at (0, 0): 5; peak (10, 10): √(49 + 36) = 9.22.
        assert!((terrain().safety_km(3.0, 4.0) - 5.0).abs() < 1e-12);
    }
}
