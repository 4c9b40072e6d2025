//! CSV: one row per waypoint, with the leg into it.

use std::fmt::Write as _;

use super::{PathExport, legs};

/// The header row.
pub const HEADER: &str =
    "index,x_km,y_km,z_km,lat_deg,lon_deg,alt_amsl_m,leg_km,heading_deg,climb_deg";

/// The CSV text: the header, then per waypoint its scenario and geographic
/// coordinates, the horizontal length of the leg into it, that leg's heading
/// (clockwise from north) and climb angle; the first row's leg is 0 and its
/// heading and climb are empty.
pub fn render(e: &PathExport) -> String {
    let mut out = format!("{HEADER}\n");
    let geo = e.waypoints_geo();
    for (i, ((w, p), leg)) in e
        .waypoints_km
        .iter()
        .zip(&geo)
        .zip(legs(&e.waypoints_km))
        .enumerate()
    {
        let (len, heading, climb) = match leg {
            Some((l, h, c)) => (format!("{l:.6}"), format!("{h:.6}"), format!("{c:.6}")),
            None => ("0".to_owned(), String::new(), String::new()),
        };
        let _ = writeln!(
            out,
            "{i},{:.6},{:.6},{:.6},{:.9},{:.9},{:.3},{len},{heading},{climb}",
            w[0], w[1], w[2], p.lat_deg, p.lon_deg, p.alt_amsl_m
        );
    }
    out
}

/// The header of a track's CSV, without and with a geo reference.
pub const TRACK_HEADER: &str = "t_s,s_km,x_km,y_km,z_km,heading_deg,bank_deg,climb_deg";

/// A flyable track as CSV: one row per sample (at most 25 m apart by default) with the
/// flight time, the horizontal distance along the track, the position and altitude in
/// the scenario's frame, the compass heading, the bank angle (positive right) and the
/// climb angle to the next sample; with a geo reference, also its WGS84 latitude,
/// longitude and altitude above mean sea level, by the conversion of every export.
pub fn render_track(track: &crate::track::Track, geo: Option<&crate::geo::GeoRef>) -> String {
    let mut out = String::from(TRACK_HEADER);
    if geo.is_some() {
        out.push_str(",lat_deg,lon_deg,alt_amsl_m");
    }
    out.push('\n');
    for p in &track.samples {
        let _ = write!(
            out,
            "{:.3},{:.6},{:.6},{:.6},{:.6},{:.3},{:.3},{:.4}",
            p.t_s, p.s_km, p.x_km, p.y_km, p.z_km, p.heading_deg, p.bank_deg, p.climb_deg
        );
        if let Some(g) = geo {
            let q = g.to_geo([p.x_km, p.y_km, p.z_km]);
            let _ = write!(
                out,
                ",{:.9},{:.9},{:.3}",
                q.lat_deg, q.lon_deg, q.alt_amsl_m
            );
        }
        out.push('\n');
    }
    out
}
