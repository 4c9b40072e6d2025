//! Digital elevation models: the ground under a scenario from data (`[terrain] dem`).
//!
//! Two formats are read, both in WGS84 latitude and longitude (EPSG:4326):
//!
//! - **GeoTIFF** through the pure-Rust `tiff` crate, one band of `i16`, `u16`, `i32` or
//!   `f32` samples, in strips or tiles, uncompressed, Deflate or LZW. The georeference
//!   comes from the GeoTIFF tags read here: `ModelPixelScaleTag` (33550, the sample
//!   spacing in degrees), `ModelTiepointTag` (33922, a raster point and its longitude and
//!   latitude) and the `GeoKeyDirectoryTag` (34735: `GTModelTypeGeoKey` 1024,
//!   `GTRasterTypeGeoKey` 1025, `GeographicTypeGeoKey` 2048 = 4326 and, refused with the
//!   `gdalwarp` command that converts it, `ProjectedCSTypeGeoKey` 3072). GDAL's nodata
//!   value (tag 42113, `GDAL_NODATA`) marks voids.
//! - **SRTM `.hgt`**: a square of 1201² (3 arc-seconds) or 3601² (1 arc-second)
//!   big-endian `i16` samples, row 0 along the north edge, the south-west corner given by
//!   the file name (`N46E007.hgt` covers 46–47° N, 7–8° E); −32768 is a void.
//!
//! **Where the samples are.** Sample (column c, row r) lies at raster coordinates
//! (c + o, r + o), o = ½ for `PixelIsArea` (the value of a pixel is at its centre) and
//! o = 0 for `PixelIsPoint` and `.hgt` (at the grid coordinates themselves); the tiepoint
//! (i, j) ↔ (lon_t, lat_t) and the pixel scale (dx, dy) put raster coordinates (a, b) at
//! lon = lon_t + (a − i)·dx, lat = lat_t − (b − j)·dy.
//!
//! **Between samples** ([`Dem::height_m`]): bilinear interpolation between the four
//! surrounding samples in the DEM's own grid: with u = (lon − lon₀)/dx and
//! v = (lat₀ − lat)/dy the continuous column and row (lon₀, lat₀ the position of sample
//! (0, 0)), c = ⌊u⌋ and r = ⌊v⌋ (the last cell at the east and south edges), fu = u − c,
//! fv = v − r:
//! `h = (1 − fv)·((1 − fu)·h(c, r) + fu·h(c+1, r)) + fv·((1 − fu)·h(c, r+1) + fu·h(c+1, r+1))`,
//! evaluated in that order. A position within [`EDGE_TOL`] of a sample of the edge counts
//! as on the edge; beyond, it is outside the DEM. A cell with a void corner has no height.
//!
//! **Voids** are kept as voids, or with [`DemFill::Nearest`] each takes the height of the
//! nearest valid sample (Euclidean distance in samples, over the whole file).
//!
//! Reading a DEM is, with `scenario.rs` and `output.rs`, the only file access of the engine.

use std::fmt;
use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// How far beyond the edge sample (in samples) a position still counts as on the edge.
pub const EDGE_TOL: f64 = 1e-6;

/// The largest DEM read, in samples (a 3601² tile is 13 million; this is 16 of them).
pub const MAX_SAMPLES: usize = 16 * 3601 * 3601;

/// What to do with void (nodata) samples (`[terrain] dem_fill`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DemFill {
    /// Keep voids: a world that needs one is refused (the default).
    #[default]
    None,
    /// Fill each void with the height of the nearest valid sample.
    Nearest,
}

impl DemFill {
    /// Whether this is the default (not written to a saved file).
    pub fn is_none(&self) -> bool {
        *self == Self::None
    }
}

/// A GeoTIFF's sample type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SampleType {
    /// Signed 16-bit integers.
    I16,
    /// Unsigned 16-bit integers.
    U16,
    /// Signed 32-bit integers.
    I32,
    /// 32-bit floats.
    F32,
}

/// Where a GeoTIFF puts a pixel's value (`GTRasterTypeGeoKey`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RasterType {
    /// At the pixel's centre (1, the default).
    PixelIsArea,
    /// At the pixel's grid coordinates (2).
    PixelIsPoint,
}

/// The file a DEM was read from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DemFormat {
    /// A GeoTIFF.
    GeoTiff {
        /// The sample type.
        sample: SampleType,
        /// Tiled (true) or in strips.
        tiled: bool,
        /// The compression: `none`, `Deflate` or `LZW`.
        compression: &'static str,
        /// Where the values are.
        raster: RasterType,
    },
    /// An SRTM `.hgt` tile.
    Hgt,
}

impl fmt::Display for DemFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::GeoTiff {
                sample,
                tiled,
                compression,
                raster,
            } => write!(
                f,
                "GeoTIFF, {} samples, {}, {compression}, {}",
                match sample {
                    SampleType::I16 => "i16",
                    SampleType::U16 => "u16",
                    SampleType::I32 => "i32",
                    SampleType::F32 => "f32",
                },
                if *tiled { "tiles" } else { "strips" },
                match raster {
                    RasterType::PixelIsArea => "PixelIsArea",
                    RasterType::PixelIsPoint => "PixelIsPoint",
                }
            ),
            Self::Hgt => f.write_str("SRTM .hgt"),
        }
    }
}

/// A DEM that cannot be used.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum DemError {
    /// The file cannot be read.
    #[error("cannot read the DEM {path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        error: std::io::Error,
    },
    /// Not a regular file.
    #[error("cannot read the DEM {path}: it is not a regular file")]
    NotAFile {
        /// The path.
        path: PathBuf,
    },
    /// A TIFF the `tiff` crate cannot decode, or one this reader does not support.
    #[error("the DEM {path} is not a usable GeoTIFF: {reason}")]
    Tiff {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A projected GeoTIFF (UTM and the like).
    #[error(
        "the DEM {path} is in a projected coordinate system ({crs}), not in WGS84 latitude and longitude: convert it with `gdalwarp -t_srs EPSG:4326 in.tif out.tif`"
    )]
    Projected {
        /// The file.
        path: PathBuf,
        /// The coordinate system, e.g. `EPSG:32632`.
        crs: String,
    },
    /// A `.hgt` tile of the wrong size or name.
    #[error("the DEM {path} is not an SRTM .hgt tile: {reason}")]
    Hgt {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
}

/// Why there is no height at a position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DemMiss {
    /// Outside the DEM's samples, beyond the named edge or corner.
    Outside(Side),
    /// A corner of the cell is a void sample, at (column, row).
    Void {
        /// Its column.
        col: usize,
        /// Its row (0 at the north).
        row: usize,
    },
}

/// Beyond which edge or corner of a DEM a position lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Side {
    /// -1 west, 0 within, 1 east.
    pub east: i8,
    /// -1 south, 0 within, 1 north.
    pub north: i8,
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let ns = match self.north {
            1 => "north",
            -1 => "south",
            _ => "",
        };
        let ew = match self.east {
            1 => "east",
            -1 => "west",
            _ => "",
        };
        match (ns.is_empty(), ew.is_empty()) {
            (false, false) => write!(f, "{ns}-{ew} corner"),
            (false, true) => write!(f, "{ns} edge"),
            (true, false) => write!(f, "{ew} edge"),
            (true, true) => f.write_str("inside"),
        }
    }
}

/// A window of samples, columns `c0..=c1`, rows `r0..=r1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Window {
    /// First column.
    pub c0: usize,
    /// Last column.
    pub c1: usize,
    /// First row (north).
    pub r0: usize,
    /// Last row (south).
    pub r1: usize,
}

/// A digital elevation model in memory: heights in metres above mean sea level on a
/// regular latitude–longitude grid, row 0 at the north.
#[derive(Clone, PartialEq)]
pub struct Dem {
    path: PathBuf,
    format: DemFormat,
    width: usize,
    height: usize,
    /// Row-major heights, metres; NaN at a void.
    heights_m: Vec<f32>,
    /// Longitude and latitude of sample (0, 0), degrees.
    origin_deg: [f64; 2],
    /// Spacing of columns (east) and rows (south), degrees, positive.
    spacing_deg: [f64; 2],
    /// Voids in the file.
    voids: usize,
    /// Whether they were filled.
    filled: bool,
}

impl fmt::Debug for Dem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Dem")
            .field("path", &self.path)
            .field("format", &self.format)
            .field("size", &[self.width, self.height])
            .field("origin_deg", &self.origin_deg)
            .field("spacing_deg", &self.spacing_deg)
            .field("voids", &self.voids)
            .field("filled", &self.filled)
            .finish_non_exhaustive()
    }
}

impl Dem {
    /// Read a DEM: a `.hgt` tile by its extension (any case), a GeoTIFF otherwise.
    pub fn read(path: &Path, fill: DemFill) -> Result<Self, DemError> {
        let meta = std::fs::metadata(path).map_err(|error| DemError::Io {
            path: path.to_owned(),
            error,
        })?;
        if !meta.is_file() {
            return Err(DemError::NotAFile {
                path: path.to_owned(),
            });
        }
        let hgt = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("hgt"));
        let mut dem = if hgt {
            read_hgt(path, meta.len())?
        } else {
            read_geotiff(path)?
        };
        dem.voids = dem.heights_m.iter().filter(|h| h.is_nan()).count();
        if fill == DemFill::Nearest && dem.voids > 0 && dem.voids < dem.heights_m.len() {
            fill_nearest(dem.width, dem.height, &mut dem.heights_m);
            dem.filled = true;
        }
        Ok(dem)
    }

    /// A DEM from samples in memory (row-major, row 0 at the north, NaN at a void):
    /// sample (c, r) lies at longitude `origin_deg[0] + c·spacing_deg[0]` and latitude
    /// `origin_deg[1] − r·spacing_deg[1]`. `None` unless there are at least 2 × 2
    /// samples, `heights_m` holds `width · height` of them and the spacings are positive.
    pub fn from_samples(
        path: PathBuf,
        width: usize,
        height: usize,
        heights_m: Vec<f32>,
        origin_deg: [f64; 2],
        spacing_deg: [f64; 2],
    ) -> Option<Self> {
        let ok = width >= 2
            && height >= 2
            && width.checked_mul(height) == Some(heights_m.len())
            && spacing_deg.iter().all(|s| s.is_finite() && *s > 0.0)
            && origin_deg.iter().all(|o| o.is_finite());
        ok.then(|| Self {
            path,
            format: DemFormat::Hgt,
            width,
            height,
            voids: heights_m.iter().filter(|h| h.is_nan()).count(),
            heights_m,
            origin_deg,
            spacing_deg,
            filled: false,
        })
    }

    /// The file it was read from.
    pub fn path(&self) -> &Path {
        &self.path
    }
    /// What kind of file.
    pub fn format(&self) -> &DemFormat {
        &self.format
    }
    /// Columns and rows.
    pub fn size(&self) -> [usize; 2] {
        [self.width, self.height]
    }
    /// Longitude and latitude of sample (0, 0) (the north-west one), degrees.
    pub fn origin_deg(&self) -> [f64; 2] {
        self.origin_deg
    }
    /// Spacing of columns (east) and of rows (south), degrees.
    pub fn spacing_deg(&self) -> [f64; 2] {
        self.spacing_deg
    }
    /// Void samples in the file (before any fill).
    pub fn voids(&self) -> usize {
        self.voids
    }
    /// Whether the voids were filled ([`DemFill::Nearest`]).
    pub fn filled(&self) -> bool {
        self.filled
    }
    /// The longitudes and latitudes of the outermost samples: `[west, south, east, north]`.
    pub fn bounds_deg(&self) -> [f64; 4] {
        let east = self.origin_deg[0] + (self.width - 1) as f64 * self.spacing_deg[0];
        let south = self.origin_deg[1] - (self.height - 1) as f64 * self.spacing_deg[1];
        [self.origin_deg[0], south, east, self.origin_deg[1]]
    }
    /// Sample (c, r), metres (NaN at a void, `None` outside).
    pub fn sample(&self, col: usize, row: usize) -> Option<f32> {
        (col < self.width && row < self.height).then(|| self.heights_m[row * self.width + col])
    }

    /// The continuous column and row of a position, clamped onto the DEM when within
    /// [`EDGE_TOL`] of it; the side it lies beyond otherwise.
    pub fn grid_position(&self, lat_deg: f64, lon_deg: f64) -> Result<[f64; 2], Side> {
        let u = (lon_deg - self.origin_deg[0]) / self.spacing_deg[0];
        let v = (self.origin_deg[1] - lat_deg) / self.spacing_deg[1];
        let (wu, hv) = ((self.width - 1) as f64, (self.height - 1) as f64);
        let side = |t: f64, hi: f64| -> i8 {
            if t < -EDGE_TOL {
                -1
            } else if t > hi + EDGE_TOL || t.is_nan() {
                1
            } else {
                0
            }
        };
        let (su, sv) = (side(u, wu), side(v, hv));
        if su != 0 || sv != 0 {
            return Err(Side {
                east: su,
                north: -sv,
            });
        }
        Ok([u.clamp(0.0, wu), v.clamp(0.0, hv)])
    }

    /// DEM(lat, lon): the bilinear interpolation of the module docs, metres.
    pub fn height_m(&self, lat_deg: f64, lon_deg: f64) -> Result<f64, DemMiss> {
        let [u, v] = self
            .grid_position(lat_deg, lon_deg)
            .map_err(DemMiss::Outside)?;
        let c = (u.floor() as usize).min(self.width - 2);
        let r = (v.floor() as usize).min(self.height - 2);
        let (fu, fv) = (u - c as f64, v - r as f64);
        let at = |c: usize, r: usize| f64::from(self.heights_m[r * self.width + c]);
        let (h00, h10, h01, h11) = (at(c, r), at(c + 1, r), at(c, r + 1), at(c + 1, r + 1));
        if [h00, h10, h01, h11].iter().any(|h| h.is_nan()) {
            let (col, row) = [(c, r), (c + 1, r), (c, r + 1), (c + 1, r + 1)]
                .into_iter()
                .find(|&(c, r)| at(c, r).is_nan())
                .unwrap_or((c, r));
            return Err(DemMiss::Void { col, row });
        }
        Ok((1.0 - fv) * ((1.0 - fu) * h00 + fu * h10) + fv * ((1.0 - fu) * h01 + fu * h11))
    }

    /// The samples a bilinear interpolation reads for positions within the longitudes
    /// `lon_deg` and latitudes `lat_deg` (each `[min, max]`), clipped to the DEM.
    pub fn window(&self, lat_deg: [f64; 2], lon_deg: [f64; 2]) -> Window {
        let col = |lon: f64| (lon - self.origin_deg[0]) / self.spacing_deg[0];
        let row = |lat: f64| (self.origin_deg[1] - lat) / self.spacing_deg[1];
        let clip = |t: f64, n: usize| t.clamp(0.0, (n - 1) as f64) as usize;
        Window {
            c0: clip(col(lon_deg[0]).floor(), self.width),
            c1: clip(col(lon_deg[1]).ceil(), self.width),
            r0: clip(row(lat_deg[1]).floor(), self.height),
            r1: clip(row(lat_deg[0]).ceil(), self.height),
        }
    }

    /// The voids in a window: how many, and the first in row order.
    pub fn voids_in(&self, w: Window) -> (usize, Option<(usize, usize)>) {
        let mut count = 0;
        let mut first = None;
        for r in w.r0..=w.r1 {
            let row = &self.heights_m[r * self.width..(r + 1) * self.width];
            for (c, h) in row.iter().enumerate().take(w.c1 + 1).skip(w.c0) {
                if h.is_nan() {
                    count += 1;
                    first.get_or_insert((c, r));
                }
            }
        }
        (count, first)
    }

    /// The lowest and highest valid height in a window, metres (`None`: all void).
    pub fn min_max_in(&self, w: Window) -> Option<[f64; 2]> {
        let mut mm: Option<[f64; 2]> = None;
        for r in w.r0..=w.r1 {
            let row = &self.heights_m[r * self.width..(r + 1) * self.width];
            for h in row.iter().take(w.c1 + 1).skip(w.c0) {
                if !h.is_nan() {
                    let h = f64::from(*h);
                    let m = mm.get_or_insert([h, h]);
                    m[0] = m[0].min(h);
                    m[1] = m[1].max(h);
                }
            }
        }
        mm
    }

    /// The largest height change between neighbouring valid samples of a window, along
    /// a row and along a column, metres: within a cell the bilinear surface's slope
    /// along u is at most the first divided by the column spacing, along v the second
    /// by the row spacing.
    pub fn max_steps_m(&self, w: Window) -> [f64; 2] {
        let mut steps = [0.0f64; 2];
        for r in w.r0..=w.r1 {
            for c in w.c0..=w.c1 {
                let h = self.heights_m[r * self.width + c];
                if c < w.c1 {
                    let e = self.heights_m[r * self.width + c + 1];
                    steps[0] = steps[0].max(f64::from((e - h).abs()).max(0.0));
                }
                if r < w.r1 {
                    let s = self.heights_m[(r + 1) * self.width + c];
                    steps[1] = steps[1].max(f64::from((s - h).abs()).max(0.0));
                }
            }
        }
        // A NaN step (a void) is skipped by `max`; f32 differences are exact enough:
        // round each up by a relative 10⁻⁶ (f32 keeps 2⁻²⁴).
        steps.map(|s| s * (1.0 + 1e-6))
    }
}

/// The ground of a scenario from its DEM: the DEM placed by the geo reference, and
/// what a world needs of it over the grid's extent.
#[derive(Debug, Clone)]
pub struct DemGround {
    dem: std::sync::Arc<Dem>,
    geo: crate::geo::GeoRef,
    /// The samples the grid's nodes read (a bounding window of their positions).
    window: Window,
    /// The latitudes and longitudes of the nodes, `[min, max]` each.
    lat_deg: [f64; 2],
    lon_deg: [f64; 2],
    /// [`DemGround::slope_bound`], computed on first use.
    slope: std::sync::Arc<std::sync::OnceLock<f64>>,
}

impl PartialEq for DemGround {
    fn eq(&self, other: &Self) -> bool {
        (std::sync::Arc::ptr_eq(&self.dem, &other.dem) || self.dem.path == other.dem.path)
            && self.geo == other.geo
            && self.window == other.window
    }
}

/// The nodes on the edge of a grid of `[nx, ny]` nodes at `pitch_km`, its four corners
/// first: `(i, j, x, y)`.
fn edge_nodes(grid: [u32; 2], pitch_km: [f64; 2]) -> impl Iterator<Item = (u32, u32, f64, f64)> {
    let [nx, ny] = grid;
    let corners = [(0, 0), (nx - 1, 0), (0, ny - 1), (nx - 1, ny - 1)];
    let bottom_top = (0..nx).flat_map(move |i| [(i, 0), (i, ny - 1)]);
    let left_right = (0..ny).flat_map(move |j| [(0, j), (nx - 1, j)]);
    corners
        .into_iter()
        .chain(bottom_top)
        .chain(left_right)
        .map(move |(i, j)| (i, j, f64::from(i) * pitch_km[0], f64::from(j) * pitch_km[1]))
}

/// Where node (i, j) lies on the edge of a grid of `[nx, ny]` nodes: "the grid's
/// north-east corner", "the grid's west edge".
fn place_on_grid(i: u32, j: u32, grid: [u32; 2]) -> String {
    let ns = if j + 1 == grid[1] {
        "north"
    } else if j == 0 {
        "south"
    } else {
        ""
    };
    let ew = if i + 1 == grid[0] {
        "east"
    } else if i == 0 {
        "west"
    } else {
        ""
    };
    match (ns.is_empty(), ew.is_empty()) {
        (false, false) => format!("the grid's {ns}-{ew} corner"),
        (false, true) => format!("on the grid's {ns} edge"),
        (true, false) => format!("on the grid's {ew} edge"),
        (true, true) => "inside the grid".into(),
    }
}

impl DemGround {
    /// The DEM under the grid of `[nx, ny]` nodes at `pitch_km`, placed by `geo`.
    ///
    /// A node's latitude grows with y along its column and its longitude with x along its
    /// row (away from the poles), so the edge nodes bound every node's position.
    pub fn new(
        dem: std::sync::Arc<Dem>,
        geo: crate::geo::GeoRef,
        grid: [u32; 2],
        pitch_km: [f64; 2],
    ) -> Self {
        let mut lat_deg = [f64::INFINITY, f64::NEG_INFINITY];
        let mut lon_deg = [f64::INFINITY, f64::NEG_INFINITY];
        for (_, _, x, y) in edge_nodes(grid, pitch_km) {
            let (lat, lon) = geo.lat_lon_deg(x, y);
            lat_deg = [lat_deg[0].min(lat), lat_deg[1].max(lat)];
            lon_deg = [lon_deg[0].min(lon), lon_deg[1].max(lon)];
        }
        let window = dem.window(lat_deg, lon_deg);
        Self {
            dem,
            geo,
            window,
            lat_deg,
            lon_deg,
            slope: std::sync::Arc::default(),
        }
    }

    /// The DEM.
    pub fn dem(&self) -> &std::sync::Arc<Dem> {
        &self.dem
    }
    /// The geo reference that places it.
    pub fn geo(&self) -> &crate::geo::GeoRef {
        &self.geo
    }
    /// The samples the grid reads.
    pub fn window(&self) -> Window {
        self.window
    }
    /// The nodes' latitudes and longitudes: `([south, north], [west, east])`, degrees.
    pub fn extent_deg(&self) -> ([f64; 2], [f64; 2]) {
        (self.lat_deg, self.lon_deg)
    }

    /// `(DEM(lat, lon) − origin_amsl_m) / 1000` at the ground point `(x, y)`, km, where
    /// (lat, lon) is [`crate::geo::GeoRef::lat_lon_deg`]. A position the world refuses
    /// (outside the DEM, at a void) reads the nearest edge and a void reads the origin's
    /// altitude, so that drawing and probing never fail.
    #[inline]
    pub fn offset_km(&self, x_km: f64, y_km: f64) -> f64 {
        let (lat, lon) = self.geo.lat_lon_deg(x_km, y_km);
        let h = match self.dem.height_m(lat, lon) {
            Ok(h) => h,
            Err(_) => {
                let [w, s, e, n] = self.dem.bounds_deg();
                self.dem
                    .height_m(lat.clamp(s, n), lon.clamp(w, e))
                    .unwrap_or(self.geo.origin_amsl_m)
            }
        };
        (h - self.geo.origin_amsl_m) / 1000.0
    }

    /// Whether the grid can be planned over: every node inside the DEM, no void among
    /// the samples the nodes read. The reason otherwise, naming the file.
    pub fn check(&self, grid: [u32; 2], pitch_km: [f64; 2]) -> Result<(), String> {
        let path = self.dem.path.display();
        let [w, s, e, n] = self.dem.bounds_deg();
        for (i, j, x, y) in edge_nodes(grid, pitch_km) {
            let (lat, lon) = self.geo.lat_lon_deg(x, y);
            if let Err(side) = self.dem.grid_position(lat, lon) {
                return Err(format!(
                    "node ({i}, {j}), {}, at {lat:.6}°, {lon:.6}° lies outside the DEM {path}, beyond its {side} (its samples span latitudes {s:.6}° to {n:.6}°, longitudes {w:.6}° to {e:.6}°)",
                    place_on_grid(i, j, grid)
                ));
            }
        }
        let (count, first) = self.dem.voids_in(self.window);
        if let Some((c, r)) = first {
            let [lon0, lat0] = self.dem.origin_deg;
            let [dx, dy] = self.dem.spacing_deg;
            return Err(format!(
                "the DEM {path} has {count} void sample{} among those the grid reads, the first at column {c}, row {r} ({:.6}°, {:.6}°): fill them with `dem_fill = \"nearest\"` or choose another extent",
                if count == 1 { "" } else { "s" },
                lat0 - r as f64 * dy,
                lon0 + c as f64 * dx,
            ));
        }
        Ok(())
    }

    /// An upper bound on the magnitude of the gradient of [`DemGround::offset_km`] over
    /// the nodes' window, km per km: within a DEM cell the bilinear surface's slope along
    /// a row is at most the largest height step between neighbouring samples divided by
    /// the column spacing in metres (at the window's latitude farthest from the equator,
    /// with the ellipsoid's smallest radii of curvature), along a column likewise by the
    /// row spacing; a margin of 1 % covers the tangent plane's distortion. Infinite
    /// within 0.1° of a pole.
    pub fn slope_bound(&self) -> f64 {
        *self.slope.get_or_init(|| {
            // The smallest radii of curvature of WGS84: the meridian's at the equator,
            // a(1 − e²), and the prime vertical's, a.
            const MERIDIAN_MIN_M: f64 = 6_335_439.0;
            const PRIME_MIN_M: f64 = 6_378_137.0;
            let [step_e, step_s] = self.dem.max_steps_m(self.window);
            let [dx, dy] = self.dem.spacing_deg;
            let lat0 = self.dem.origin_deg[1];
            let lat_far = [self.window.r0, self.window.r1]
                .map(|r| (lat0 - r as f64 * dy).abs())
                .into_iter()
                .fold(0.0f64, f64::max)
                .max(self.lat_deg[0].abs().max(self.lat_deg[1].abs()));
            if lat_far > 89.9 {
                return f64::INFINITY;
            }
            let east_m = dx.to_radians() * PRIME_MIN_M * lat_far.to_radians().cos();
            let north_m = dy.to_radians() * MERIDIAN_MIN_M;
            (step_e / east_m).hypot(step_s / north_m) * 1.01
        })
    }
}

/// Read an SRTM `.hgt` tile.
fn read_hgt(path: &Path, len: u64) -> Result<Dem, DemError> {
    let fail = |reason: String| DemError::Hgt {
        path: path.to_owned(),
        reason,
    };
    let side = match len {
        2_884_802 => 1201,
        25_934_402 => 3601,
        _ => {
            return Err(fail(format!(
                "it is {len} bytes, and a tile is 2884802 (1201 × 1201 samples, 3 arc-seconds) or 25934402 (3601 × 3601, 1 arc-second)"
            )));
        }
    };
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or_default();
    let [lat, lon] = hgt_corner(stem).ok_or_else(|| {
        fail(format!(
            "its name `{stem}` does not give the tile's south-west corner, like N46E007.hgt or S12W077.hgt"
        ))
    })?;
    let mut bytes = Vec::with_capacity(len as usize);
    std::fs::File::open(path)
        .and_then(|f| f.take(len).read_to_end(&mut bytes))
        .map_err(|error| DemError::Io {
            path: path.to_owned(),
            error,
        })?;
    if bytes.len() != side * side * 2 {
        return Err(fail(format!(
            "it was truncated while it was read ({} bytes)",
            bytes.len()
        )));
    }
    let heights_m = bytes
        .chunks_exact(2)
        .map(|b| {
            let v = i16::from_be_bytes([b[0], b[1]]);
            if v == i16::MIN {
                f32::NAN
            } else {
                f32::from(v)
            }
        })
        .collect();
    let step = 1.0 / (side - 1) as f64;
    Ok(Dem {
        path: path.to_owned(),
        format: DemFormat::Hgt,
        width: side,
        height: side,
        heights_m,
        origin_deg: [f64::from(lon), f64::from(lat) + 1.0],
        spacing_deg: [step, step],
        voids: 0,
        filled: false,
    })
}

/// The south-west corner `[lat, lon]` of a tile named like `N46E007` (any case).
pub fn hgt_corner(stem: &str) -> Option<[i32; 2]> {
    let s = stem.as_bytes();
    if s.len() != 7 || !s.is_ascii() {
        return None;
    }
    let sign = |c: u8, pos: u8, neg: u8| match c.to_ascii_uppercase() {
        c if c == pos => Some(1),
        c if c == neg => Some(-1),
        _ => None,
    };
    let digits = |d: &str| {
        d.bytes()
            .all(|b| b.is_ascii_digit())
            .then(|| d.parse::<i32>().ok())
            .flatten()
    };
    let lat = sign(s[0], b'N', b'S')? * digits(stem.get(1..3)?)?;
    let lon = sign(s[3], b'E', b'W')? * digits(stem.get(4..7)?)?;
    ((-90..90).contains(&lat) && (-180..180).contains(&lon)).then_some([lat, lon])
}

/// Read a single-band GeoTIFF in EPSG:4326.
fn read_geotiff(path: &Path) -> Result<Dem, DemError> {
    use tiff::decoder::{ChunkType, Decoder, DecodingResult};
    use tiff::tags::Tag;
    let fail = |reason: String| DemError::Tiff {
        path: path.to_owned(),
        reason,
    };
    let terr = |e: tiff::TiffError| fail(e.to_string());
    let file = std::fs::File::open(path).map_err(|error| DemError::Io {
        path: path.to_owned(),
        error,
    })?;
    let mut limits = tiff::decoder::Limits::default();
    limits.decoding_buffer_size = MAX_SAMPLES * 4;
    let mut d = Decoder::new(BufReader::new(file))
        .map_err(terr)?
        .with_limits(limits);
    let (w, h) = d.dimensions().map_err(terr)?;
    let (width, height) = (w as usize, h as usize);
    if width < 2 || height < 2 {
        return Err(fail(format!(
            "it has {width} × {height} samples, and at least 2 × 2 are needed"
        )));
    }
    if width.saturating_mul(height) > MAX_SAMPLES {
        return Err(fail(format!(
            "it has {width} × {height} samples, more than the {MAX_SAMPLES} allowed"
        )));
    }
    match d.colortype().map_err(terr)? {
        tiff::ColorType::Gray(16 | 32) => {}
        other => {
            return Err(fail(format!(
                "its samples are {other:?}: one band of i16, u16, i32 or f32 is needed"
            )));
        }
    }
    let compression = match d
        .find_tag_unsigned::<u16>(Tag::Compression)
        .map_err(terr)?
        .unwrap_or(1)
    {
        1 => "none",
        5 => "LZW",
        8 | 32946 => "Deflate",
        c => {
            return Err(fail(format!(
                "its compression {c} is not supported (none, Deflate or LZW)"
            )));
        }
    };
    let tiled = d.get_chunk_type() == ChunkType::Tile;
    let f64s = |d: &mut Decoder<_>, tag: Tag| -> Result<Option<Vec<f64>>, DemError> {
        d.find_tag(tag)
            .map_err(terr)?
            .map(|v| v.into_f64_vec().map_err(terr))
            .transpose()
    };
    let keys = d
        .find_tag(Tag::GeoKeyDirectoryTag)
        .map_err(terr)?
        .map(|v| v.into_u16_vec().map_err(terr))
        .transpose()?
        .ok_or_else(|| {
            fail("it has no GeoKeyDirectoryTag (34735): it is a TIFF but not a GeoTIFF".into())
        })?;
    let key = |id: u16| -> Option<u16> {
        keys.get(4..)?
            .chunks_exact(4)
            .find(|e| e[0] == id && e[1] == 0)
            .map(|e| e[3])
    };
    if let Some(code) = key(3072) {
        return Err(DemError::Projected {
            path: path.to_owned(),
            crs: if code == 32767 {
                "a user-defined projection".into()
            } else {
                format!("EPSG:{code}")
            },
        });
    }
    match key(1024) {
        Some(1) => {
            return Err(DemError::Projected {
                path: path.to_owned(),
                crs: "GTModelTypeGeoKey = projected".into(),
            });
        }
        Some(2) | None => {}
        Some(m) => return Err(fail(format!("its model type {m} is not geographic (2)"))),
    }
    match key(2048) {
        Some(4326) => {}
        Some(code) => {
            return Err(fail(format!(
                "its geographic coordinate system {} is not WGS84 (EPSG:4326): convert it with `gdalwarp -t_srs EPSG:4326 in.tif out.tif`",
                if code == 32767 {
                    "(user-defined)".to_owned()
                } else {
                    format!("EPSG:{code}")
                }
            )));
        }
        None => {
            return Err(fail(
                "its GeographicTypeGeoKey (2048) is missing: WGS84 (EPSG:4326) is needed".into(),
            ));
        }
    }
    let raster = match key(1025) {
        Some(1) | None => RasterType::PixelIsArea,
        Some(2) => RasterType::PixelIsPoint,
        Some(t) => return Err(fail(format!("its raster type {t} is neither 1 nor 2"))),
    };
    let scale = f64s(&mut d, Tag::ModelPixelScaleTag)?
        .ok_or_else(|| fail("it has no ModelPixelScaleTag (33550)".into()))?;
    let tie = f64s(&mut d, Tag::ModelTiepointTag)?
        .ok_or_else(|| fail("it has no ModelTiepointTag (33922)".into()))?;
    let (&[dx, dy, ..], &[ti, tj, _, tx, ty, ..]) = (scale.as_slice(), tie.as_slice()) else {
        return Err(fail(format!(
            "its ModelPixelScaleTag {scale:?} or ModelTiepointTag {tie:?} is too short"
        )));
    };
    let usable = dx.is_finite()
        && dy.is_finite()
        && dx > 0.0
        && dy > 0.0
        && [ti, tj, tx, ty].iter().all(|v| v.is_finite());
    if !usable {
        return Err(fail(format!(
            "its pixel scale ({dx}, {dy}) must be positive (north up) and its tiepoint finite"
        )));
    }
    let nodata = d
        .find_tag(Tag::GdalNodata)
        .map_err(terr)?
        .map(|v| v.into_string().map_err(terr))
        .transpose()?
        .map(|s| {
            let s = s.trim_matches(char::from(0)).trim();
            s.parse::<f64>()
                .map_err(|_| fail(format!("its GDAL_NODATA `{s}` is not a number")))
        })
        .transpose()?;
    let image = d.read_image().map_err(terr)?;
    let is_void = |v: f64| v.is_nan() || nodata.is_some_and(|n| v == n);
    let conv = |v: f64| if is_void(v) { f32::NAN } else { v as f32 };
    let (sample, heights_m): (SampleType, Vec<f32>) = match image {
        DecodingResult::I16(v) => (
            SampleType::I16,
            v.into_iter().map(|x| conv(f64::from(x))).collect(),
        ),
        DecodingResult::U16(v) => (
            SampleType::U16,
            v.into_iter().map(|x| conv(f64::from(x))).collect(),
        ),
        DecodingResult::I32(v) => (
            SampleType::I32,
            v.into_iter().map(|x| conv(f64::from(x))).collect(),
        ),
        DecodingResult::F32(v) => (
            SampleType::F32,
            v.into_iter().map(|x| conv(f64::from(x))).collect(),
        ),
        other => {
            return Err(fail(format!(
                "its sample type {} is not supported (i16, u16, i32 or f32)",
                match other {
                    DecodingResult::U8(_) => "u8",
                    DecodingResult::I8(_) => "i8",
                    DecodingResult::U32(_) => "u32",
                    DecodingResult::U64(_) => "u64",
                    DecodingResult::I64(_) => "i64",
                    DecodingResult::F16(_) => "f16",
                    DecodingResult::F64(_) => "f64",
                    _ => "of this kind",
                }
            )));
        }
    };
    if heights_m.len() != width * height {
        return Err(fail(format!(
            "it decoded to {} samples, not {width} × {height}",
            heights_m.len()
        )));
    }
    let o = match raster {
        RasterType::PixelIsArea => 0.5,
        RasterType::PixelIsPoint => 0.0,
    };
    Ok(Dem {
        path: path.to_owned(),
        format: DemFormat::GeoTiff {
            sample,
            tiled,
            compression,
            raster,
        },
        width,
        height,
        heights_m,
        origin_deg: [tx + (o - ti) * dx, ty - (o - tj) * dy],
        spacing_deg: [dx, dy],
        voids: 0,
        filled: false,
    })
}

/// Fill every NaN of a `width × height` grid with the value of the nearest non-NaN
/// sample (Euclidean distance in samples; exact, by the separable distance transform of
/// Felzenszwalb and Huttenlocher carrying the nearest sample along). At least one sample
/// must be valid.
fn fill_nearest(width: usize, height: usize, h: &mut [f32]) {
    // Pass 1: per column, the nearest valid row (as an index) above or below.
    let none = usize::MAX;
    let mut near_row = vec![none; width * height];
    for c in 0..width {
        let mut last = none;
        for r in 0..height {
            if !h[r * width + c].is_nan() {
                last = r;
            }
            near_row[r * width + c] = last;
        }
        let mut next = none;
        for r in (0..height).rev() {
            if !h[r * width + c].is_nan() {
                next = r;
            }
            let k = r * width + c;
            let prev = near_row[k];
            let d = |x: usize| if x == none { usize::MAX } else { x.abs_diff(r) };
            if d(next) < d(prev) {
                near_row[k] = next;
            }
        }
    }
    // Pass 2: per row, the lower envelope of the parabolas (c − q)² + g(q)², g(q) the
    // vertical distance of column q's nearest valid sample.
    let mut out = h.to_vec();
    let mut v = vec![0usize; width];
    let mut z = vec![0f64; width + 1];
    for r in 0..height {
        let f = |q: usize| -> f64 {
            let nr = near_row[r * width + q];
            if nr == none {
                f64::INFINITY
            } else {
                let g = nr.abs_diff(r) as f64;
                g * g
            }
        };
        let cols: Vec<usize> = (0..width).filter(|&q| f(q).is_finite()).collect();
        if cols.is_empty() {
            continue;
        }
        let mut k = 0usize;
        v[0] = cols[0];
        z[0] = f64::NEG_INFINITY;
        z[1] = f64::INFINITY;
        for &q in &cols[1..] {
            loop {
                let p = v[k];
                let s = ((f(q) + (q * q) as f64) - (f(p) + (p * p) as f64))
                    / (2.0 * q as f64 - 2.0 * p as f64);
                if s <= z[k] && k > 0 {
                    k -= 1;
                } else {
                    k += 1;
                    v[k] = q;
                    z[k] = s;
                    z[k + 1] = f64::INFINITY;
                    break;
                }
            }
        }
        let mut k = 0usize;
        for c in 0..width {
            while z[k + 1] < c as f64 {
                k += 1;
            }
            let q = v[k];
            let nr = near_row[r * width + q];
            out[r * width + c] = h[nr * width + q];
        }
    }
    h.copy_from_slice(&out);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tile_names_give_the_corner() {
        assert_eq!(hgt_corner("N46E007"), Some([46, 7]));
        assert_eq!(hgt_corner("s12w077"), Some([-12, -77]));
        assert_eq!(hgt_corner("N46E07"), None);
        assert_eq!(hgt_corner("X46E007"), None);
        assert_eq!(hgt_corner("N9aE007"), None);
    }

    /// The fill gives each void the value of a sample at the smallest Euclidean
    /// distance (brute force over random grids).
    #[test]
    fn nearest_fill_is_the_nearest() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(5);
        let mut filled = 0;
        for _ in 0..200 {
            let (w, hh) = (rng.random_range(1..12usize), rng.random_range(1..12usize));
            let p = rng.random_range(0.05..0.95);
            let mut h: Vec<f32> = (0..w * hh)
                .map(|k| {
                    if rng.random_bool(p) {
                        f32::NAN
                    } else {
                        k as f32
                    }
                })
                .collect();
            if h.iter().all(|x| x.is_nan()) {
                continue;
            }
            let before = h.clone();
            fill_nearest(w, hh, &mut h);
            for r in 0..hh {
                for c in 0..w {
                    let k = r * w + c;
                    if !before[k].is_nan() {
                        assert_eq!(h[k].to_bits(), before[k].to_bits());
                        continue;
                    }
                    let d2 = |q: usize| {
                        let (qc, qr) = (q % w, q / w);
                        qc.abs_diff(c).pow(2) + qr.abs_diff(r).pow(2)
                    };
                    let best = (0..w * hh)
                        .filter(|&q| !before[q].is_nan())
                        .map(d2)
                        .min()
                        .unwrap();
                    let got = h[k] as usize;
                    assert!(
                        !before[got].is_nan() && d2(got) == best,
                        "({c}, {r}) of {w}×{hh}"
                    );
                    filled += 1;
                }
            }
        }
        assert!(filled > 1000, "{filled}");
    }

    #[test]
    fn bilinear_between_samples_and_edges() {
        // 3 × 2 samples: row 0 (north, lat 1) 0 10 20; row 1 (lat 0) 100 110 120.
        let d = Dem::from_samples(
            "t".into(),
            3,
            2,
            vec![0.0, 10.0, 20.0, 100.0, 110.0, 120.0],
            [0.0, 1.0],
            [1.0, 1.0],
        )
        .unwrap();
        assert_eq!(d.height_m(1.0, 0.0), Ok(0.0));
        assert_eq!(d.height_m(0.0, 2.0), Ok(120.0));
        assert_eq!(d.height_m(0.5, 1.5), Ok(65.0));
        assert_eq!(d.height_m(0.75, 0.25), Ok(27.5));
        assert_eq!(
            d.height_m(1.5, -0.5),
            Err(DemMiss::Outside(Side { east: -1, north: 1 }))
        );
        assert_eq!(
            d.height_m(0.5, 2.1).unwrap_err(),
            DemMiss::Outside(Side { east: 1, north: 0 })
        );
        assert_eq!(Side { east: -1, north: 1 }.to_string(), "north-west corner");
        assert_eq!(Side { east: 0, north: -1 }.to_string(), "south edge");
    }
}
