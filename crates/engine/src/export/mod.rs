//! Path exports for flying a plan: QGroundControl (`.waypoints`, `.plan`), GeoJSON,
//! KML and CSV, each from a geo-referenced path ([`PathExport`]) and written
//! atomically (temporary file, sync, rename, as a scenario is saved).
//!
//! Every position goes through [`GeoRef::to_geo`], the one conversion rule.

mod csv;
pub use csv::{TRACK_HEADER, render_track};
mod geojson;
mod kml;
mod qgc;

use std::fmt;
use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::geo::{GeoPoint, GeoRef};
use crate::scenario::Scenario;
use crate::track::Track;
use crate::world::{NodeId, World};

pub use kml::{GOAL_RGB, PATH_RGB, START_RGB, TRACK_EPOCH, WIND_SHEAR_RGB, track_when};
pub use qgc::{
    ARDUPILOT_MAX_ACCEPTANCE_M, CRUISE_SPEED_M_S, HOVER_SPEED_M_S, MissionItem, mission_items,
};

/// What the mission does after the goal (the last item of a `.plan` or `.waypoints`
/// mission flown from the track).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MissionEnd {
    /// `MAV_CMD_NAV_LOITER_UNLIM` (17) over the goal, at the goal's altitude, on a
    /// circle of the minimum turn radius flown clockwise.
    #[default]
    Loiter,
    /// `MAV_CMD_NAV_RETURN_TO_LAUNCH` (20).
    Rtl,
    /// `MAV_CMD_NAV_LAND` (21) at the goal, on the ground.
    Land,
}

impl MissionEnd {
    /// Every mission end, in the order the help lists them.
    pub const ALL: [Self; 3] = [Self::Loiter, Self::Rtl, Self::Land];

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Loiter => "loiter",
            Self::Rtl => "rtl",
            Self::Land => "land",
        }
    }
}

/// Vertices of the ground ring that approximates a wind-shear circle (GeoJSON, KML).
pub const CIRCLE_VERTICES: usize = 64;

/// A file format of the path export, chosen by the file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// QGC WPL 110, the plain-text mission (`.waypoints`).
    QgcWaypoints,
    /// QGroundControl's JSON plan with mission, geofence and rally points (`.plan`).
    QgcPlan,
    /// RFC 7946 GeoJSON (`.geojson`).
    GeoJson,
    /// KML 2.2 for Google Earth (`.kml`).
    Kml,
    /// One row per waypoint (`.csv`).
    Csv,
}

impl Format {
    /// Every format, in the order the dialogs list them.
    pub const ALL: [Self; 5] = [
        Self::QgcPlan,
        Self::QgcWaypoints,
        Self::GeoJson,
        Self::Kml,
        Self::Csv,
    ];

    /// The file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Self::QgcWaypoints => "waypoints",
            Self::QgcPlan => "plan",
            Self::GeoJson => "geojson",
            Self::Kml => "kml",
            Self::Csv => "csv",
        }
    }

    /// What a file dialog calls it.
    pub fn label(self) -> &'static str {
        match self {
            Self::QgcWaypoints => "QGC WPL 110 mission",
            Self::QgcPlan => "QGroundControl plan",
            Self::GeoJson => "GeoJSON",
            Self::Kml => "KML (Google Earth)",
            Self::Csv => "CSV",
        }
    }

    /// The format of `path`, from its extension (case-insensitive).
    ///
    /// ```
    /// use iaca::export::Format;
    /// assert_eq!(Format::from_path("a/b.KML".as_ref()).unwrap(), Format::Kml);
    /// let e = Format::from_path("x.gpx".as_ref()).unwrap_err().to_string();
    /// assert!(e.contains(".plan, .waypoints, .geojson, .kml, .csv"), "{e}");
    /// ```
    pub fn from_path(path: &Path) -> Result<Self, ExportError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_lowercase())
            .unwrap_or_default();
        Self::ALL
            .into_iter()
            .find(|f| f.extension() == ext)
            .ok_or_else(|| ExportError::UnknownFormat {
                path: path.to_owned(),
            })
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.label())
    }
}

/// The supported extensions, as listed in error messages: `.plan, .waypoints, …`.
pub fn supported_extensions() -> String {
    Format::ALL
        .iter()
        .map(|f| format!(".{}", f.extension()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Why a path could not be exported. Nothing is written in any of these cases.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The extension names no supported format.
    #[error(
        "{path}: unknown export format; the extension must be one of {}",
        supported_extensions()
    )]
    UnknownFormat {
        /// The file asked for.
        path: PathBuf,
    },
    /// The scenario has no geo reference.
    #[error(
        "the scenario has no geo reference: add a [geo] section (origin_lat_deg, origin_lon_deg, origin_amsl_m)"
    )]
    NoGeo,
    /// An origin other than `[geo]` for a scenario whose ground comes from a DEM.
    #[error(
        "--origin cannot move a scenario whose ground comes from a DEM ([terrain] dem): [geo] places the DEM, so the path is exported at [geo]'s origin; drop --origin or change [geo]"
    )]
    OriginOverDem,
    /// There is no path to export.
    #[error("no path to export: {reason}")]
    NoPath {
        /// Why there is none.
        reason: String,
    },
    /// Writing failed; the previous file, if any, is intact and no temporary file is left.
    ///
    /// The OS error is part of the message, not a [`std::error::Error::source`].
    #[error("{path}: cannot write the export: {error}")]
    Write {
        /// The target file.
        path: PathBuf,
        /// The OS error.
        error: std::io::Error,
    },
}

/// A planned path on the Earth: everything an export writes.
#[derive(Debug, Clone, PartialEq)]
pub struct PathExport {
    /// The scenario (its name, threats and peaks).
    pub scenario: Scenario,
    /// The geo reference in force (the scenario's `[geo]` or `--origin`).
    pub geo: GeoRef,
    /// The waypoints `[x, y, z]` of the path, km, z the flight altitude; start first.
    pub waypoints_km: Vec<[f64; 3]>,
    /// The home position `[x, y, z]`, km: the start node on the ground.
    pub home_km: [f64; 3],
    /// Who planned it (`iaca`, `optimal`, …), for the files' descriptions.
    pub planner: String,
    /// The track of the path ([`crate::track::build`] with the default options; `None`
    /// for a path of fewer than two nodes).
    pub track: Option<Track>,
    /// Why the track cannot be flown ([`Track::check`]); `None`: it can. The missions
    /// then follow the grid path, one waypoint per node.
    pub track_problem: Option<String>,
    /// What a mission flown from the track does after the goal.
    pub mission_end: MissionEnd,
}

impl PathExport {
    /// The path `nodes` on `world`, placed on the Earth by `geo`; an empty path is
    /// [`ExportError::NoPath`] with `no_path_reason`.
    pub fn new(
        world: &World,
        geo: GeoRef,
        nodes: &[NodeId],
        planner: &str,
        no_path_reason: &str,
    ) -> Result<Self, ExportError> {
        let flown = crate::track::Flown::of(world, nodes);
        Self::with_track(world, geo, nodes, planner, no_path_reason, flown)
    }

    /// [`PathExport::new`] with the path's track already built and checked.
    pub fn with_track(
        world: &World,
        geo: GeoRef,
        nodes: &[NodeId],
        planner: &str,
        no_path_reason: &str,
        flown: Option<crate::track::Flown>,
    ) -> Result<Self, ExportError> {
        if nodes.is_empty() {
            return Err(ExportError::NoPath {
                reason: no_path_reason.to_owned(),
            });
        }
        let start = world.start();
        let [hx, hy] = world.node_pos_km(start);
        let (track, track_problem) = match flown {
            Some(f) => (Some(f.track), f.verdict.err()),
            None => (None, Some(crate::track::TrackProblem::TooShort.to_string())),
        };
        Ok(Self {
            scenario: world.scenario().clone(),
            geo,
            waypoints_km: world.waypoints_km(nodes),
            home_km: [hx, hy, world.terrain_km(start)],
            planner: planner.to_owned(),
            track,
            track_problem,
            mission_end: MissionEnd::default(),
        })
    }

    /// The same export with the mission ending in `end`.
    pub fn with_mission_end(mut self, end: MissionEnd) -> Self {
        self.mission_end = end;
        self
    }

    /// The track, when it can be flown.
    pub fn flyable_track(&self) -> Option<&Track> {
        self.track.as_ref().filter(|_| self.track_problem.is_none())
    }

    /// The geo reference of `scenario`, or `origin` where given (it wins), except over
    /// a DEM: the ground under the path was placed by `[geo]`, so another origin is
    /// refused.
    pub fn geo_of(scenario: &Scenario, origin: Option<GeoRef>) -> Result<GeoRef, ExportError> {
        if scenario.space.terrain.is_some()
            && let Some(o) = origin
            && Some(o) != scenario.geo
        {
            return Err(ExportError::OriginOverDem);
        }
        origin.or(scenario.geo).ok_or(ExportError::NoGeo)
    }

    /// The waypoints on the Earth.
    pub fn waypoints_geo(&self) -> Vec<GeoPoint> {
        self.waypoints_km
            .iter()
            .map(|&p| self.geo.to_geo(p))
            .collect()
    }

    /// The home position on the Earth.
    pub fn home_geo(&self) -> GeoPoint {
        self.geo.to_geo(self.home_km)
    }

    /// The text of the export in `format`.
    pub fn render(&self, format: Format) -> String {
        match format {
            Format::QgcWaypoints => qgc::waypoints(self),
            Format::QgcPlan => qgc::plan(self),
            Format::GeoJson => geojson::render(self),
            Format::Kml => kml::render(self),
            Format::Csv => csv::render(self),
        }
    }

    /// Write the export to `path`, in the format its extension names, atomically:
    /// on any failure nothing new is left behind and a previous file is intact.
    pub fn write(&self, path: &Path) -> Result<Format, ExportError> {
        let format = Format::from_path(path)?;
        crate::output::write_bytes(
            path,
            self.render(format).as_bytes(),
            crate::output::Backup::None,
        )
        .map_err(|error| ExportError::Write {
            path: path.to_owned(),
            error,
        })?;
        Ok(format)
    }

    /// The ground ring (`[x, y]` km) of a circle: [`CIRCLE_VERTICES`]
    /// points counterclockwise from east, closed (the first point repeated last).
    pub fn circle_km(center_km: [f64; 2], radius_km: f64) -> Vec<[f64; 2]> {
        let n = CIRCLE_VERTICES;
        (0..=n)
            .map(|k| {
                let a = std::f64::consts::TAU * (k % n) as f64 / n as f64;
                [
                    center_km[0] + radius_km * a.cos(),
                    center_km[1] + radius_km * a.sin(),
                ]
            })
            .collect()
    }
}

/// Per waypoint: horizontal length of the leg into it (km), its compass heading
/// (degrees clockwise from north, in [0, 360)) and climb angle (degrees, negative
/// for a dive); `None` for the first waypoint.
pub fn legs(waypoints_km: &[[f64; 3]]) -> Vec<Option<(f64, f64, f64)>> {
    let mut out = vec![None];
    out.extend(waypoints_km.windows(2).map(|w| {
        let (dx, dy, dz) = (w[1][0] - w[0][0], w[1][1] - w[0][1], w[1][2] - w[0][2]);
        let len = dx.hypot(dy);
        let heading = dx.atan2(dy).to_degrees().rem_euclid(360.0);
        let climb = dz.atan2(len).to_degrees();
        Some((len, heading, climb))
    }));
    out.truncate(waypoints_km.len());
    out
}
