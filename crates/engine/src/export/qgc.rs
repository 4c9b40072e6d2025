//! QGroundControl: the plain-text QGC WPL 110 mission and the JSON `.plan`
//! (mission, geofence, rally points), following QGroundControl's documented
//! plan file format. Every item is in MAV_FRAME_GLOBAL (0): latitude, longitude and
//! altitude above mean sea level.
//!
//! When the path's track can be flown the mission follows it: a fixed-wing takeoff
//! (MAV_CMD_NAV_TAKEOFF, 22) at the start, one MAV_CMD_NAV_WAYPOINT (16) per turn of
//! the track (at the corner, the path's node whose turn the arc flies, at the track's
//! altitude at the arc's middle, with the fillet's tangent length `R·tan(|Δψ|/2)` as
//! its acceptance radius), one at the goal, then the [`MissionEnd`]. The acceptance
//! radius follows ArduPlane, which turns for the next waypoint once it is within
//! that radius of this one (as `WP_RADIUS` does), so the turn starts where the
//! fillet starts. When the track cannot be flown the mission is one waypoint per node
//! of the grid path, acceptance radius 0 (the autopilot's own).

use std::fmt::Write as _;

use serde_json::{Value, json};

use super::{MissionEnd, PathExport};
use crate::geo::GeoPoint;
use crate::track::{Piece, Track};

/// MAV_CMD_NAV_WAYPOINT.
const NAV_WAYPOINT: u32 = 16;
/// MAV_CMD_NAV_LOITER_UNLIM.
const NAV_LOITER_UNLIM: u32 = 17;
/// MAV_CMD_NAV_RETURN_TO_LAUNCH.
const NAV_RETURN_TO_LAUNCH: u32 = 20;
/// MAV_CMD_NAV_LAND.
const NAV_LAND: u32 = 21;
/// MAV_CMD_NAV_TAKEOFF.
const NAV_TAKEOFF: u32 = 22;
/// MAV_FRAME_GLOBAL: altitudes above mean sea level.
const FRAME_GLOBAL: u32 = 0;
/// QGroundControl's `AltitudeMode` for absolute (AMSL) altitudes.
const ALTITUDE_MODE_ABSOLUTE: u32 = 2;
/// `firmwareType`: MAV_AUTOPILOT_PX4 (QGroundControl's default).
const FIRMWARE_PX4: u32 = 12;
/// `vehicleType`: MAV_TYPE_FIXED_WING.
const FIXED_WING: u32 = 1;
/// The plan's `cruiseSpeed`, m/s (the scenario has no speed; a typical small fixed wing).
pub const CRUISE_SPEED_M_S: f64 = 20.0;
/// The plan's `hoverSpeed`, m/s (unused by a fixed wing; QGroundControl requires it).
pub const HOVER_SPEED_M_S: f64 = 5.0;

/// The largest acceptance radius ArduPilot can store, m: it keeps a waypoint's
/// acceptance radius in one byte, whole metres.
pub const ARDUPILOT_MAX_ACCEPTANCE_M: f64 = 255.0;

/// One mission item, in MAV_FRAME_GLOBAL; param4 (yaw) is left unchanged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MissionItem {
    /// The MAV_CMD.
    pub command: u32,
    /// param1 to param3.
    pub params: [f64; 3],
    /// Where (all zero for a return to launch).
    pub at: GeoPoint,
}

/// The track's altitude `s_km` along it, km (linear between samples).
fn altitude_at_km(track: &Track, s_km: f64) -> f64 {
    let samples = &track.samples;
    let i = samples.partition_point(|p| p.s_km < s_km);
    if i == 0 {
        return samples.first().map_or(0.0, |p| p.z_km);
    }
    let Some(b) = samples.get(i) else {
        return samples.last().map_or(0.0, |p| p.z_km);
    };
    let a = &samples[i - 1];
    let f = if b.s_km > a.s_km {
        (s_km - a.s_km) / (b.s_km - a.s_km)
    } else {
        0.0
    };
    a.z_km + (b.z_km - a.z_km) * f
}

/// The mission items of `e` (the home position not included): from the track when it
/// can be flown, else one waypoint per node of the grid path.
pub fn mission_items(e: &PathExport) -> Vec<MissionItem> {
    let Some(track) = e.flyable_track() else {
        return e
            .waypoints_geo()
            .into_iter()
            .map(|at| MissionItem {
                command: NAV_WAYPOINT,
                params: [0.0; 3],
                at,
            })
            .collect();
    };
    let (Some(first), Some(last)) = (track.samples.first(), track.samples.last()) else {
        return Vec::new();
    };
    let geo = |x: f64, y: f64, z: f64| e.geo.to_geo([x, y, z]);
    let mut items = vec![MissionItem {
        command: NAV_TAKEOFF,
        params: [e.scenario.aircraft.max_climb_deg, 0.0, 0.0],
        at: geo(first.x_km, first.y_km, first.z_km),
    }];
    let mut s_at = 0.0;
    for piece in &track.pieces {
        let len = piece.length_km();
        if let Piece::Arc {
            radius_km,
            sweep_rad,
            node,
            ..
        } = *piece
            && let Some(w) = e.waypoints_km.get(node)
        {
            let z = altitude_at_km(track, s_at + 0.5 * len);
            let acceptance_m = 1000.0 * radius_km * (0.5 * sweep_rad.abs()).tan();
            items.push(MissionItem {
                command: NAV_WAYPOINT,
                params: [0.0, acceptance_m, 0.0],
                at: geo(w[0], w[1], z),
            });
        }
        s_at += len;
    }
    items.push(MissionItem {
        command: NAV_WAYPOINT,
        params: [0.0; 3],
        at: geo(last.x_km, last.y_km, last.z_km),
    });
    let radius_m = 1000.0 * track.min_turn_radius_km;
    items.push(match e.mission_end {
        MissionEnd::Loiter => MissionItem {
            command: NAV_LOITER_UNLIM,
            // Positive: clockwise.
            params: [0.0, 0.0, radius_m],
            at: geo(last.x_km, last.y_km, track.goal_altitude_km),
        },
        MissionEnd::Rtl => MissionItem {
            command: NAV_RETURN_TO_LAUNCH,
            params: [0.0; 3],
            at: GeoPoint {
                lat_deg: 0.0,
                lon_deg: 0.0,
                alt_amsl_m: 0.0,
            },
        },
        MissionEnd::Land => MissionItem {
            command: NAV_LAND,
            params: [0.0; 3],
            at: geo(last.x_km, last.y_km, last.terrain_km),
        },
    });
    items
}

/// A parameter as WPL writes it: `0`, or to the millimetre.
fn wpl_param(v: f64) -> String {
    if v == 0.0 {
        "0".to_owned()
    } else {
        format!("{v:.3}")
    }
}

/// One WPL line: 12 tab-separated fields.
fn wpl_line(out: &mut String, index: usize, current: u8, item: &MissionItem) {
    let [p1, p2, p3] = item.params.map(wpl_param);
    let p = item.at;
    let _ = writeln!(
        out,
        "{index}\t{current}\t{FRAME_GLOBAL}\t{}\t{p1}\t{p2}\t{p3}\t0\t{:.9}\t{:.9}\t{:.3}\t1",
        item.command, p.lat_deg, p.lon_deg, p.alt_amsl_m
    );
}

/// QGC WPL 110: the header, the home line (index 0, current 1), one line per item.
pub fn waypoints(e: &PathExport) -> String {
    let mut out = String::from("QGC WPL 110\n");
    let home = MissionItem {
        command: NAV_WAYPOINT,
        params: [0.0; 3],
        at: e.home_geo(),
    };
    wpl_line(&mut out, 0, 1, &home);
    for (i, item) in mission_items(e).iter().enumerate() {
        wpl_line(&mut out, i + 1, 0, item);
    }
    out
}

/// QGroundControl's `.plan` JSON.
pub fn plan(e: &PathExport) -> String {
    let home = e.home_geo();
    let items: Vec<Value> = mission_items(e)
        .iter()
        .enumerate()
        .map(|(i, item)| {
            let p = item.at;
            let [p1, p2, p3] = item.params;
            json!({
                "AMSLAltAboveTerrain": null,
                "Altitude": p.alt_amsl_m,
                "AltitudeMode": ALTITUDE_MODE_ABSOLUTE,
                "autoContinue": true,
                "command": item.command,
                "doJumpId": i + 1,
                "frame": FRAME_GLOBAL,
                // param1 to param3 (a waypoint's hold, acceptance radius and pass
                // radius), yaw (null: unchanged), latitude, longitude, altitude.
                "params": [p1, p2, p3, null, p.lat_deg, p.lon_deg, p.alt_amsl_m],
                "type": "SimpleItem"
            })
        })
        .collect();
    let circles: Vec<Value> = e
        .scenario
        .wind_shears
        .iter()
        .map(|w| {
            let c = e.geo.to_geo([w.center_km[0], w.center_km[1], 0.0]);
            json!({
                "circle": { "center": [c.lat_deg, c.lon_deg], "radius": 1000.0 * w.radius_km },
                "inclusion": false,
                "version": 1
            })
        })
        .collect();
    let plan = json!({
        "fileType": "Plan",
        "geoFence": { "circles": circles, "polygons": [], "version": 2 },
        "groundStation": "QGroundControl",
        "mission": {
            "cruiseSpeed": CRUISE_SPEED_M_S,
            "firmwareType": FIRMWARE_PX4,
            "globalPlanAltitudeMode": ALTITUDE_MODE_ABSOLUTE,
            "hoverSpeed": HOVER_SPEED_M_S,
            "items": items,
            "plannedHomePosition": [home.lat_deg, home.lon_deg, home.alt_amsl_m],
            "vehicleType": FIXED_WING,
            "version": 2
        },
        "rallyPoints": { "points": [], "version": 2 },
        "version": 1
    });
    let mut text = serde_json::to_string_pretty(&plan).unwrap_or_default();
    text.push('\n');
    text
}
