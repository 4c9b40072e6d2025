//! A scenario over a DEM, suggested for a user who imports one (the app's *File →
//! Import DEM…*): `[terrain]` naming the file, `[geo]` at its south-west corner, an
//! extent and a grid that fit inside it, a ceiling above its highest ground, the start
//! and the goal on the lowest ground of opposite corners. The rest (aircraft, colony) is the base
//! scenario's; its peaks and wind-shear areas, placed for another map, are left out.

use std::sync::Arc;

use crate::dem::{Dem, DemFill};
use crate::geo::GeoRef;
use crate::scenario::{LoadedDem, Scenario, TerrainSource};

/// The most nodes per side a suggested grid has (a node per DEM sample up to it).
pub const MAX_SUGGESTED_SIDE: u32 = 200;
/// The fewest nodes per side a suggested grid has.
pub const MIN_SUGGESTED_SIDE: u32 = 20;
/// The share of the DEM's span kept clear at each edge, so that every node lies inside
/// it though the local tangent plane and the latitude–longitude grid do not align.
const EDGE_MARGIN: f64 = 0.03;
/// Metres of one degree of latitude (WGS84, a mean: the margin covers the rest).
const M_PER_DEG_LAT: f64 = 110_574.0;
/// Metres of one degree of longitude at the equator (WGS84).
const M_PER_DEG_LON: f64 = 111_320.0;

/// What [`suggest`] chose, for the user to read.
#[derive(Debug, Clone, PartialEq)]
pub struct Suggestion {
    /// The scenario.
    pub scenario: Scenario,
    /// The DEM's lowest and highest samples under the extent, metres.
    pub heights_m: [f64; 2],
}

/// A scenario over `dem` (read from the file named `dem_field` in `[terrain] dem`),
/// with `base`'s aircraft and colony (see the module docs). `None` when the DEM is too
/// small to hold a grid of [`MIN_SUGGESTED_SIDE`] nodes a side between its samples.
pub fn suggest(
    dem: Arc<Dem>,
    dem_field: &str,
    fill: DemFill,
    base: &Scenario,
) -> Option<Suggestion> {
    let [west, south, east, north] = dem.bounds_deg();
    let (dlon, dlat) = (east - west, north - south);
    if !(dlon > 0.0 && dlat > 0.0) {
        return None;
    }
    let lat0 = south + EDGE_MARGIN * dlat;
    let lon0 = west + EDGE_MARGIN * dlon;
    // The narrowest east–west span: at the edge farther from the equator.
    let widest_lat = south.abs().max(north.abs()).min(89.0);
    let x_km =
        (1.0 - 2.0 * EDGE_MARGIN) * dlon * M_PER_DEG_LON * widest_lat.to_radians().cos() / 1000.0;
    let y_km = (1.0 - 2.0 * EDGE_MARGIN) * dlat * M_PER_DEG_LAT / 1000.0;
    let [cols, rows] = dem.size();
    let side = |samples: usize| {
        u32::try_from(samples)
            .unwrap_or(u32::MAX)
            .clamp(MIN_SUGGESTED_SIDE, MAX_SUGGESTED_SIDE)
    };
    let grid = [side(cols), side(rows)];
    if cols < 2 || rows < 2 || x_km <= 0.0 || y_km <= 0.0 {
        return None;
    }
    let window = dem.window([lat0, north], [lon0, east]);
    let [lo, hi] = dem.min_max_in(window)?;
    let mut s = base.clone();
    s.name = std::path::Path::new(dem_field)
        .file_stem()
        .map_or_else(|| "DEM".to_owned(), |n| n.to_string_lossy().into_owned());
    s.peaks.clear();
    s.wind_shears.clear();
    s.geo = Some(GeoRef {
        origin_lat_deg: lat0,
        origin_lon_deg: lon0,
        // The lowest ground is at the base altitude.
        origin_amsl_m: lo.floor(),
    });
    s.space.base_altitude_km = 0.0;
    s.space.extent_km = [round_km(x_km), round_km(y_km)];
    s.space.grid = grid;
    // Every node flyable at its clearance: the ceiling half a kilometre above.
    s.space.ceiling_km = round_km((hi - lo.floor()) / 1000.0 + s.aircraft.clearance_km + 0.5);
    let mut t = TerrainSource::new(dem_field, fill);
    t.loaded = LoadedDem::new(dem);
    s.space.terrain = Some(t);
    let [ex, ey] = s.space.extent_km;
    s.mission.start_km = [round_km(0.1 * ex), round_km(0.1 * ey)];
    s.mission.goal_km = [round_km(0.9 * ex), round_km(0.9 * ey)];
    // A range that the diagonal fits in three times over.
    s.aircraft.max_range_km = s.aircraft.max_range_km.max(round_km(3.0 * ex.hypot(ey)));
    // The start and the goal on the lowest ground of the south-west and the north-east
    // quarter: valleys, where the climb limits let an aircraft leave and arrive.
    if let Ok(world) = crate::World::new(&s) {
        let lowest = |x: [f64; 2], y: [f64; 2]| {
            (0..world.node_count() as crate::NodeId)
                .filter(|&n| {
                    let p = world.node_pos_km(n);
                    (x[0]..=x[1]).contains(&p[0]) && (y[0]..=y[1]).contains(&p[1])
                })
                .min_by(|&a, &b| world.terrain_km(a).total_cmp(&world.terrain_km(b)))
                .map(|n| world.node_pos_km(n))
        };
        if let (Some(a), Some(b)) = (
            lowest([0.0, 0.3 * ex], [0.0, 0.3 * ey]),
            lowest([0.7 * ex, ex], [0.7 * ey, ey]),
        ) {
            s.mission.start_km = [a[0], a[1]];
            s.mission.goal_km = [b[0], b[1]];
        }
    }
    Some(Suggestion {
        scenario: s,
        heights_m: [lo, hi],
    })
}

/// `km` rounded down to 0.01 km (the values the file shows).
fn round_km(km: f64) -> f64 {
    (km * 100.0).floor() / 100.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::World;

    fn valley() -> Arc<Dem> {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/dem/valley.tif");
        Arc::new(Dem::read(&path, DemFill::None).expect("the demo DEM"))
    }

    /// The suggestion builds a world over the DEM: every node inside it, none blocked
    /// by the ceiling, start and goal at opposite corners, the heights the DEM's.
    #[test]
    fn the_suggested_scenario_fits_the_dem() {
        let dem = valley();
        let s = suggest(
            dem.clone(),
            "/data/valley.tif",
            DemFill::None,
            &Scenario::paper(),
        )
        .expect("a suggestion");
        let world = World::new(&s.scenario).expect("a world over the DEM");
        assert_eq!(s.scenario.name, "valley");
        assert!(s.scenario.peaks.is_empty() && s.scenario.wind_shears.is_empty());
        assert_eq!(
            world.blocked_count(),
            0,
            "the ceiling clears the highest ground"
        );
        let [lo, hi] = s.heights_m;
        assert!(lo < hi);
        let ground: Vec<f64> = (0..world.node_count() as u32)
            .map(|n| world.terrain_km(n))
            .collect();
        let top = ground.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(top <= (hi - lo.floor()) / 1000.0 + 1e-6, "{top}");
        let [nx, ny] = s.scenario.space.grid;
        let [c, r] = dem.size();
        assert_eq!(
            [nx, ny],
            [c, r].map(|n| (n as u32).clamp(MIN_SUGGESTED_SIDE, MAX_SUGGESTED_SIDE))
        );
        // Start and goal on low ground at opposite corners: a path exists.
        let start = world.node_pos_km(world.start());
        let goal = world.node_pos_km(world.goal());
        let [ex, ey] = s.scenario.space.extent_km;
        assert!(start[0] <= 0.3 * ex && start[1] <= 0.3 * ey, "{start:?}");
        assert!(goal[0] >= 0.7 * ex && goal[1] >= 0.7 * ey, "{goal:?}");
        assert!(
            crate::optimal::shortest_path(&world).found().is_some(),
            "a path"
        );
        let text = s.scenario.to_toml_string();
        assert!(
            text.contains("[terrain]") && text.contains("dem = \"/data/valley.tif\""),
            "{text}"
        );
    }
}
