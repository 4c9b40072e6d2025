//! RFC 7946 GeoJSON through the `geojson` crate: the path as one LineString of
//! `[lon, lat, alt_amsl_m]`, its track as another (every sample, `kind: "track"`), each wind-shear area as a Polygon (its ground circle,
//! a closed counterclockwise ring of [`CIRCLE_VERTICES`](super::CIRCLE_VERTICES)
//! vertices and the first repeated) with its top in the properties, each peak,
//! the start and the goal as Points.

use geojson::{Feature, FeatureCollection, Geometry, JsonObject};
use serde_json::json;

use super::PathExport;
use crate::geo::GeoPoint;

fn feature(geometry: Geometry, properties: serde_json::Value) -> Feature {
    let mut f = Feature::from(geometry);
    if let serde_json::Value::Object(map) = properties {
        f.properties = Some(JsonObject::from_iter(map));
    }
    f
}

fn lon_lat_alt(p: GeoPoint) -> [f64; 3] {
    [p.lon_deg, p.lat_deg, p.alt_amsl_m]
}

/// The FeatureCollection as pretty-printed JSON.
pub fn render(e: &PathExport) -> String {
    let g = &e.geo;
    let s = &e.scenario;
    let mut features = Vec::new();
    let waypoints = e.waypoints_geo();
    features.push(feature(
        Geometry::new_line_string(waypoints.iter().map(|&p| lon_lat_alt(p))),
        json!({
            "kind": "path",
            "scenario": s.name,
            "planner": e.planner,
            "waypoints": waypoints.len(),
        }),
    ));
    if let Some(t) = &e.track {
        let mut props = json!({
            "kind": "track",
            "flyable": e.track_problem.is_none(),
            "samples": t.samples.len(),
            "duration_s": t.duration_s,
            "length_km": t.length_km,
            "horizontal_km": t.horizontal_km,
            "min_turn_radius_km": t.min_turn_radius_km,
        });
        if let (Some(why), Some(map)) = (&e.track_problem, props.as_object_mut()) {
            map.insert("reason".into(), why.clone().into());
        }
        features.push(feature(
            Geometry::new_line_string(
                t.samples
                    .iter()
                    .map(|p| lon_lat_alt(g.to_geo([p.x_km, p.y_km, p.z_km]))),
            ),
            props,
        ));
    }
    for (i, w) in s.wind_shears.iter().enumerate() {
        let ring = PathExport::circle_km(w.center_km, w.radius_km)
            .into_iter()
            .map(|[x, y]| {
                let (lat, lon) = g.lat_lon_deg(x, y);
                [lon, lat]
            });
        features.push(feature(
            Geometry::new_polygon([ring]),
            json!({
                "kind": "wind_shear",
                "index": i,
                "radius_m": 1000.0 * w.radius_km,
                "top_km": w.height_km,
                "top_amsl_m": g.amsl_m(w.height_km),
            }),
        ));
    }
    let ground = crate::terrain::Terrain::new(s);
    for (i, p) in s.peaks.iter().enumerate() {
        // A peak stands on the ground: z0, plus the DEM's part where there is one.
        let top_km = ground.ground_km(p.center_km[0], p.center_km[1]) + p.height_km;
        let top = g.to_geo([p.center_km[0], p.center_km[1], top_km]);
        features.push(feature(
            Geometry::new_point(lon_lat_alt(top)),
            json!({
                "kind": "peak",
                "index": i,
                "height_km": p.height_km,
                "top_amsl_m": top.alt_amsl_m,
            }),
        ));
    }
    for (kind, p) in [("start", waypoints.first()), ("goal", waypoints.last())] {
        if let Some(&p) = p {
            features.push(feature(
                Geometry::new_point(lon_lat_alt(p)),
                json!({ "kind": kind, "alt_amsl_m": p.alt_amsl_m }),
            ));
        }
    }
    let fc = FeatureCollection::new(features);
    let mut text = serde_json::to_string_pretty(&fc).unwrap_or_default();
    text.push('\n');
    text
}
