//! The geo reference of a scenario (`[geo]`): where on the WGS84 ellipsoid the
//! scenario's `x = 0, y = 0, z = 0` lies, and the exact conversion of scenario
//! coordinates to latitude, longitude and altitude above mean sea level.
//!
//! The scenario's x (east) and y (north), in km, are the east and north
//! coordinates, in metres, of a local tangent plane (ENU) at the origin on the
//! WGS84 ellipsoid: a point's latitude and longitude are those of the ENU point
//! `(1000·x, 1000·y, 0)` converted ENU → ECEF → geodetic ([`map_3d::enu2geodetic`]);
//! its altitude AMSL is `origin_amsl_m + 1000·z`, z the flight altitude in km.
//! Longitudes are in [-180, 180] (a path across the antimeridian wraps), latitudes
//! in [-90, 90] (a path across a pole comes down the other side).
//!
//! Without a DEM the world never depends on the geo reference: adding or changing
//! `[geo]` changes no path, only where the exports put it. With `[terrain] dem` it
//! places the DEM under the grid ([`crate::dem::DemGround`]).

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::error::{Invalid, KeyPath};
use crate::params::{Interval, fmt_num};

/// The allowed latitude of the origin, degrees.
pub const LAT_RANGE: Interval = Interval::closed(-90.0, 90.0);
/// The allowed longitude of the origin, degrees.
pub const LON_RANGE: Interval = Interval::closed(-180.0, 180.0);
/// The allowed altitude of `z = 0` above mean sea level, metres (the Dead Sea
/// shore to well above Everest).
pub const AMSL_RANGE: Interval = Interval::closed(-1000.0, 10_000.0);

/// `[geo]`: the WGS84 position of the scenario's origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeoRef {
    /// WGS84 latitude of the point `x = 0, y = 0`, degrees, in [-90, 90].
    pub origin_lat_deg: f64,
    /// WGS84 longitude of the point `x = 0, y = 0`, degrees, in [-180, 180].
    pub origin_lon_deg: f64,
    /// Altitude above mean sea level of `z = 0`, metres.
    pub origin_amsl_m: f64,
}

/// A point on the Earth: WGS84 latitude and longitude, altitude above mean sea level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoPoint {
    /// Latitude, degrees, in [-90, 90].
    pub lat_deg: f64,
    /// Longitude, degrees, in [-180, 180].
    pub lon_deg: f64,
    /// Altitude above mean sea level, metres.
    pub alt_amsl_m: f64,
}

/// A `--origin LAT,LON[,AMSL_M]` that cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("--origin {given}: {reason}")]
pub struct OriginError {
    /// What was given.
    pub given: String,
    /// Why it is refused, with the allowed range.
    pub reason: String,
}

impl GeoRef {
    /// Check every value against its range, naming the key (`geo.origin_lat_deg`).
    pub fn validate(&self) -> Result<(), Invalid> {
        let k = |name| KeyPath::keys(&["geo", name]);
        LAT_RANGE.check(k("origin_lat_deg"), self.origin_lat_deg)?;
        LON_RANGE.check(k("origin_lon_deg"), self.origin_lon_deg)?;
        AMSL_RANGE.check(k("origin_amsl_m"), self.origin_amsl_m)
    }

    /// Parse `--origin LAT,LON[,AMSL_M]`; a missing altitude is `default_amsl_m`
    /// (the scenario's, or 0). Every value is checked against its range.
    ///
    /// ```
    /// let g = iaca::geo::GeoRef::parse_origin("46.55, 7.98", 650.0).unwrap();
    /// assert_eq!((g.origin_lat_deg, g.origin_lon_deg, g.origin_amsl_m), (46.55, 7.98, 650.0));
    /// let e = iaca::geo::GeoRef::parse_origin("91,7.98", 0.0).unwrap_err().to_string();
    /// assert_eq!(e, "--origin 91,7.98: latitude 91.0 must be in [-90.0, 90.0]");
    /// ```
    pub fn parse_origin(s: &str, default_amsl_m: f64) -> Result<Self, OriginError> {
        let fail = |reason: String| OriginError {
            given: s.to_owned(),
            reason,
        };
        if s.trim().is_empty() {
            return Err(fail(
                "is empty: expected LAT,LON or LAT,LON,AMSL_M (degrees, degrees, metres)".into(),
            ));
        }
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        if !(2..=3).contains(&parts.len()) {
            return Err(fail(format!(
                "expected LAT,LON or LAT,LON,AMSL_M (degrees, degrees, metres), found {} value{}",
                parts.len(),
                if parts.len() == 1 { "" } else { "s" }
            )));
        }
        let mut values = [0.0, 0.0, default_amsl_m];
        let names = ["latitude", "longitude", "altitude AMSL"];
        let ranges = [LAT_RANGE, LON_RANGE, AMSL_RANGE];
        for (i, p) in parts.iter().enumerate() {
            let (Some(slot), Some(name), Some(range)) =
                (values.get_mut(i), names.get(i), ranges.get(i))
            else {
                break;
            };
            let v: f64 = p
                .parse()
                .map_err(|_| fail(format!("{name} `{p}` is not a number")))?;
            if !(range.contains(v) && v.is_finite()) {
                return Err(fail(format!("{name} {} must be in {range}", fmt_num(v))));
            }
            *slot = v;
        }
        Ok(Self {
            origin_lat_deg: values[0],
            origin_lon_deg: values[1],
            origin_amsl_m: values[2],
        })
    }

    /// Latitude and longitude (degrees) of the ground point `(x, y)` in km.
    pub fn lat_lon_deg(&self, x_km: f64, y_km: f64) -> (f64, f64) {
        let (lat, lon, _) = map_3d::enu2geodetic(
            1000.0 * x_km,
            1000.0 * y_km,
            0.0,
            self.origin_lat_deg.to_radians(),
            self.origin_lon_deg.to_radians(),
            0.0,
            map_3d::Ellipsoid::WGS84,
        );
        (lat.to_degrees(), wrap_lon_deg(lon.to_degrees()))
    }

    /// Altitude above mean sea level of the scenario altitude `z_km`, metres.
    pub fn amsl_m(&self, z_km: f64) -> f64 {
        self.origin_amsl_m + 1000.0 * z_km
    }

    /// The point `[x, y, z]` (km) on the Earth.
    pub fn to_geo(&self, xyz_km: [f64; 3]) -> GeoPoint {
        let (lat_deg, lon_deg) = self.lat_lon_deg(xyz_km[0], xyz_km[1]);
        GeoPoint {
            lat_deg,
            lon_deg,
            alt_amsl_m: self.amsl_m(xyz_km[2]),
        }
    }
}

/// `lon` wrapped into [-180, 180].
pub fn wrap_lon_deg(lon: f64) -> f64 {
    if (-180.0..=180.0).contains(&lon) {
        lon
    } else {
        (lon + 180.0).rem_euclid(360.0) - 180.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_origin_is_the_origin() {
        let g = GeoRef {
            origin_lat_deg: 46.55,
            origin_lon_deg: 7.98,
            origin_amsl_m: 650.0,
        };
        let p = g.to_geo([0.0, 0.0, 0.3]);
        assert!((p.lat_deg - 46.55).abs() < 1e-12, "{p:?}");
        assert!((p.lon_deg - 7.98).abs() < 1e-12, "{p:?}");
        assert!((p.alt_amsl_m - 950.0).abs() < 1e-9, "{p:?}");
    }

    #[test]
    fn origin_flags_are_checked() {
        let e = |s| GeoRef::parse_origin(s, 0.0).unwrap_err().to_string();
        assert!(e("1").contains("found 1 value"), "{}", e("1"));
        assert!(e("1,2,3,4").contains("found 4 values"));
        assert!(e(" ").contains("is empty"), "{}", e(" "));
        assert!(e("1,x").contains("longitude `x` is not a number"));
        assert!(e("1,181").contains("longitude 181.0 must be in [-180.0, 180.0]"));
        assert!(e("1,2,20000").contains("altitude AMSL 20000.0 must be in [-1000.0, 10000.0]"));
        assert!(e("nan,2").contains("latitude NaN"), "{}", e("nan,2"));
        let g = GeoRef::parse_origin("-10,20,5", 7.0).unwrap();
        assert_eq!(g.origin_amsl_m, 5.0);
    }

    #[test]
    fn longitudes_wrap() {
        assert_eq!(wrap_lon_deg(180.0), 180.0);
        assert!((wrap_lon_deg(181.0) + 179.0).abs() < 1e-12);
        assert!((wrap_lon_deg(-190.0) - 170.0).abs() < 1e-12);
    }
}
