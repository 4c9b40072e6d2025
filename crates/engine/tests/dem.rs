//! The DEM reader against files an independent writer made: GeoTIFFs of every sample
//! type, layout and compression that GDAL's `gdal_translate` wrote from ESRI ASCII grids
//! (`tests/data/dem/make.sh`, committed), and an SRTM `.hgt` tile GDAL writes here. Every
//! value read is compared with the one the ASCII grid and its georeference give by the
//! definition (bilinear between the samples, PixelIsArea at pixel centres, PixelIsPoint
//! and `.hgt` at the grid coordinates).

#![allow(
    clippy::unwrap_used,
    reason = "test helpers: a failed unwrap is a failed test"
)]

use std::path::{Path, PathBuf};

use iaca::dem::{Dem, DemError, DemFill, DemFormat, DemMiss, RasterType, SampleType};
use iaca::track::{self, TrackOptions};
use iaca::{Scenario, World, verify};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/dem")
        .join(name)
}

/// An ESRI ASCII grid: its values (row 0 the north), the corner and the cell size.
struct Asc {
    ncols: usize,
    nrows: usize,
    xll: f64,
    yll: f64,
    cell: f64,
    values: Vec<Option<f64>>,
}

fn read_asc(path: &Path) -> Asc {
    let text = std::fs::read_to_string(path).unwrap();
    let mut header = std::collections::HashMap::new();
    let mut values = Vec::new();
    for line in text.lines() {
        let mut words = line.split_whitespace();
        let first = words.next().unwrap();
        if first.chars().next().unwrap().is_ascii_alphabetic() {
            header.insert(first.to_ascii_lowercase(), words.next().unwrap().to_owned());
        } else {
            values.extend(line.split_whitespace().map(|w| w.parse::<f64>().unwrap()));
        }
    }
    let h = |k: &str| header[k].parse::<f64>().unwrap();
    let nodata = header
        .get("nodata_value")
        .map(|v| v.parse::<f64>().unwrap());
    Asc {
        ncols: h("ncols") as usize,
        nrows: h("nrows") as usize,
        xll: h("xllcorner"),
        yll: h("yllcorner"),
        cell: h("cellsize"),
        values: values
            .into_iter()
            .map(|v| (Some(v) != nodata).then_some(v))
            .collect(),
    }
}

impl Asc {
    /// Sample (c, r)'s position: the centre of its cell (which is also where GDAL puts
    /// a PixelIsPoint sample of this grid).
    fn lat_lon(&self, c: f64, r: f64) -> (f64, f64) {
        let north = self.yll + self.nrows as f64 * self.cell;
        (
            north - (r + 0.5) * self.cell,
            self.xll + (c + 0.5) * self.cell,
        )
    }
    fn at(&self, c: usize, r: usize) -> Option<f64> {
        self.values[r * self.ncols + c]
    }
    /// The definition: bilinear between the four samples around (c, r) (fractional).
    fn bilinear(&self, c: f64, r: f64) -> Option<f64> {
        let c0 = (c.floor() as usize).min(self.ncols - 2);
        let r0 = (r.floor() as usize).min(self.nrows - 2);
        let (fu, fv) = (c - c0 as f64, r - r0 as f64);
        let (a, b) = (self.at(c0, r0)?, self.at(c0 + 1, r0)?);
        let (d, e) = (self.at(c0, r0 + 1)?, self.at(c0 + 1, r0 + 1)?);
        Some((1.0 - fv) * ((1.0 - fu) * a + fu * b) + fv * ((1.0 - fu) * d + fu * e))
    }
}

/// Every sample and a spread of points between them, each against the definition.
#[track_caller]
fn check_against(dem: &Dem, asc: &Asc) {
    assert_eq!(dem.size(), [asc.ncols, asc.nrows]);
    let mut checked = 0;
    for r in 0..asc.nrows {
        for c in 0..asc.ncols {
            let (lat, lon) = asc.lat_lon(c as f64, r as f64);
            let want = asc.at(c, r).unwrap();
            let got = dem.height_m(lat, lon).unwrap();
            assert!(
                (got - want).abs() < 1e-6,
                "sample ({c}, {r}): {got} vs {want}"
            );
            checked += 1;
        }
    }
    for k in 0..997 {
        // Fractional positions all over the grid, the edges included.
        let c = (k as f64 * 0.618_034).fract() * (asc.ncols - 1) as f64;
        let r = (k as f64 * 0.414_214).fract() * (asc.nrows - 1) as f64;
        let (lat, lon) = asc.lat_lon(c, r);
        let want = asc.bilinear(c, r).unwrap();
        let got = dem.height_m(lat, lon).unwrap();
        assert!((got - want).abs() < 1e-6, "at ({c}, {r}): {got} vs {want}");
        checked += 1;
    }
    assert!(checked > 1000);
}

#[test]
fn geotiffs_of_every_sample_type_layout_and_compression() {
    let grid = read_asc(&data("grid.asc"));
    let gridf = read_asc(&data("gridf.asc"));
    let cases = [
        ("i16_strips_none.tif", SampleType::I16, false, "none", &grid),
        (
            "i16_tiles_deflate.tif",
            SampleType::I16,
            true,
            "Deflate",
            &grid,
        ),
        (
            "u16_tiles_deflate.tif",
            SampleType::U16,
            true,
            "Deflate",
            &grid,
        ),
        ("u16_strips_lzw.tif", SampleType::U16, false, "LZW", &grid),
        ("i32_strips_lzw.tif", SampleType::I32, false, "LZW", &grid),
        ("i32_tiles_none.tif", SampleType::I32, true, "none", &grid),
        ("f32_tiles_lzw.tif", SampleType::F32, true, "LZW", &gridf),
        (
            "f32_strips_deflate.tif",
            SampleType::F32,
            false,
            "Deflate",
            &gridf,
        ),
    ];
    for (name, sample, tiled, compression, asc) in cases {
        let dem = Dem::read(&data(name), DemFill::None).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(
            *dem.format(),
            DemFormat::GeoTiff {
                sample,
                tiled,
                compression,
                raster: RasterType::PixelIsArea
            },
            "{name}"
        );
        assert_eq!(dem.voids(), 0);
        check_against(&dem, asc);
    }
}

#[test]
fn pixel_is_point_puts_samples_at_the_grid_coordinates() {
    for (name, asc) in [
        ("i16_point.tif", "grid.asc"),
        ("f32_point_tiles_deflate.tif", "gridf.asc"),
    ] {
        let dem = Dem::read(&data(name), DemFill::None).unwrap();
        assert!(
            matches!(
                dem.format(),
                DemFormat::GeoTiff {
                    raster: RasterType::PixelIsPoint,
                    ..
                }
            ),
            "{name}: {:?}",
            dem.format()
        );
        check_against(&dem, &read_asc(&data(asc)));
    }
}

#[test]
fn positions_outside_name_the_side() {
    let dem = Dem::read(&data("i16_strips_none.tif"), DemFill::None).unwrap();
    let [w, s, e, n] = dem.bounds_deg();
    let miss = |lat, lon| match dem.height_m(lat, lon) {
        Err(DemMiss::Outside(side)) => side.to_string(),
        other => panic!("{other:?}"),
    };
    assert_eq!(miss(n + 0.01, w - 0.01), "north-west corner");
    assert_eq!(miss(s - 0.01, (w + e) / 2.0), "south edge");
    assert_eq!(miss((s + n) / 2.0, e + 0.001), "east edge");
    assert_eq!(miss(s - 1.0, e + 1.0), "south-east corner");
    // The outermost samples themselves are inside.
    assert!(dem.height_m(n, w).is_ok() && dem.height_m(s, e).is_ok());
}

#[test]
fn voids_are_read_from_gdal_nodata_and_filled_on_request() {
    let asc = read_asc(&data("voids.asc"));
    let dem = Dem::read(&data("i16_voids.tif"), DemFill::None).unwrap();
    assert_eq!((dem.voids(), dem.filled()), (3, false));
    let (lat, lon) = asc.lat_lon(5.5, 3.0);
    assert_eq!(
        dem.height_m(lat, lon),
        Err(DemMiss::Void { col: 5, row: 3 })
    );
    let filled = Dem::read(&data("i16_voids.tif"), DemFill::Nearest).unwrap();
    assert_eq!((filled.voids(), filled.filled()), (3, true));
    // Each void takes the value of a nearest valid sample (distance 1).
    for (c, r) in [(5usize, 3usize), (6, 3), (30, 20)] {
        let got = f64::from(filled.sample(c, r).unwrap());
        let near: Vec<f64> = [(0i64, -1i64), (-1, 0), (1, 0), (0, 1)]
            .iter()
            .filter_map(|&(dc, dr)| asc.at((c as i64 + dc) as usize, (r as i64 + dr) as usize))
            .collect();
        assert!(near.contains(&got), "({c}, {r}): {got} not in {near:?}");
    }
}

#[test]
fn a_projected_geotiff_is_refused_with_the_conversion() {
    let e = Dem::read(&data("utm.tif"), DemFill::None).unwrap_err();
    assert!(matches!(e, DemError::Projected { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains("utm.tif"), "{msg}");
    assert!(msg.contains("EPSG:32632"), "{msg}");
    assert!(
        msg.contains("gdalwarp -t_srs EPSG:4326 in.tif out.tif"),
        "{msg}"
    );
}

#[test]
fn bad_files_are_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("none.tif");
    let e = Dem::read(&missing, DemFill::None).unwrap_err().to_string();
    assert!(e.contains("none.tif") && e.contains("cannot read"), "{e}");
    // A truncated TIFF, and one that is not a TIFF at all.
    let bytes = std::fs::read(data("i16_tiles_deflate.tif")).unwrap();
    let cut = dir.path().join("cut.tif");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let e = Dem::read(&cut, DemFill::None).unwrap_err();
    assert!(
        matches!(e, DemError::Tiff { .. } | DemError::Io { .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("cut.tif"));
    let junk = dir.path().join("junk.tif");
    std::fs::write(&junk, b"this is not a TIFF").unwrap();
    let e = Dem::read(&junk, DemFill::None).unwrap_err().to_string();
    assert!(
        e.contains("junk.tif") && e.contains("not a usable GeoTIFF"),
        "{e}"
    );
    // .hgt: the wrong size, a bad name.
    let short = dir.path().join("N46E007.hgt");
    std::fs::write(&short, vec![0u8; 1000]).unwrap();
    let e = Dem::read(&short, DemFill::None).unwrap_err().to_string();
    assert!(e.contains("N46E007.hgt") && e.contains("1000 bytes"), "{e}");
    let named = dir.path().join("valley.hgt");
    std::fs::write(&named, vec![0u8; 2 * 1201 * 1201]).unwrap();
    let e = Dem::read(&named, DemFill::None).unwrap_err().to_string();
    assert!(e.contains("south-west corner"), "{e}");
    // A directory.
    let e = Dem::read(dir.path(), DemFill::None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("not a regular file"), "{e}");
}

/// Whether GDAL's `gdal_translate` runs; without it the test fails under CI=true and
/// says SKIPPED elsewhere.
fn have_gdal() -> bool {
    let ok = std::process::Command::new("gdal_translate")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var("CI").map_or(true, |v| v != "true"),
            "CI=true: this test needs GDAL's gdal_translate (Debian: apt-get install gdal-bin)"
        );
        eprintln!("SKIPPED: needs GDAL's gdal_translate (Debian: apt-get install gdal-bin)");
    }
    ok
}

/// An SRTM tile written by GDAL's SRTMHGT driver: row 0 the north edge, the corner from
/// the name, −32768 a void.
#[test]
fn an_srtm_tile_written_by_gdal() {
    if !have_gdal() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let n = 1201usize;
    let step = 1.0 / (n - 1) as f64;
    let h = |c: usize, r: usize| -> i64 {
        if (c, r) == (600, 17) {
            -32768
        } else {
            (200 + 3 * c + 2 * r + (c * r) % 97) as i64
        }
    };
    let mut asc = format!(
        "ncols {n}\nnrows {n}\nxllcorner {}\nyllcorner {}\ncellsize {step}\nNODATA_value -32768\n",
        7.0 - step / 2.0,
        46.0 - step / 2.0
    );
    for r in 0..n {
        let row: Vec<String> = (0..n).map(|c| h(c, r).to_string()).collect();
        asc.push_str(&row.join(" "));
        asc.push('\n');
    }
    let src = dir.path().join("tile.asc");
    std::fs::write(&src, asc).unwrap();
    let tile = dir.path().join("N46E007.hgt");
    let out = std::process::Command::new("gdal_translate")
        .args([
            "-q",
            "-of",
            "SRTMHGT",
            "-ot",
            "Int16",
            "-a_srs",
            "EPSG:4326",
        ])
        .arg(&src)
        .arg(&tile)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dem = Dem::read(&tile, DemFill::None).unwrap();
    assert_eq!(*dem.format(), DemFormat::Hgt);
    assert_eq!(dem.size(), [n, n]);
    assert_eq!(dem.bounds_deg(), [7.0, 46.0, 8.0, 47.0]);
    assert_eq!(dem.voids(), 1);
    let at = |c: f64, r: f64| (47.0 - r * step, 7.0 + c * step);
    for (c, r) in [
        (0, 0),
        (1200, 1200),
        (0, 1200),
        (1200, 0),
        (345, 678),
        (599, 17),
    ] {
        let (lat, lon) = at(c as f64, r as f64);
        let got = dem.height_m(lat, lon).unwrap();
        assert!((got - h(c, r) as f64).abs() < 1e-6, "({c}, {r}): {got}");
    }
    for k in 0..500 {
        let c = 1.0 + (k as f64 * 0.618_034).fract() * 500.0;
        let r = 100.0 + (k as f64 * 0.414_214).fract() * 1000.0;
        let (c0, r0) = (c.floor() as usize, r.floor() as usize);
        let (fu, fv) = (c - c0 as f64, r - r0 as f64);
        let v = |c, r| h(c, r) as f64;
        let want = (1.0 - fv) * ((1.0 - fu) * v(c0, r0) + fu * v(c0 + 1, r0))
            + fv * ((1.0 - fu) * v(c0, r0 + 1) + fu * v(c0 + 1, r0 + 1));
        let (lat, lon) = at(c, r);
        let got = dem.height_m(lat, lon).unwrap();
        assert!((got - want).abs() < 1e-6, "({c}, {r}): {got} vs {want}");
    }
    let (lat, lon) = at(600.5, 16.5);
    assert_eq!(
        dem.height_m(lat, lon),
        Err(DemMiss::Void { col: 600, row: 17 })
    );
}

// ---- A DEM under a scenario ----------------------------------------------------------

/// A scenario over the fixture grid (37 × 29 samples of 0.0025° from 46.5° N, 7.9° E):
/// `terrain` is the `[terrain]` table's body, written into `dir` as `s.toml`.
fn dem_scenario(dir: &Path, terrain: &str, geo: bool) -> String {
    let geo = if geo {
        "[geo]\norigin_lat_deg = 46.505\norigin_lon_deg = 7.905\norigin_amsl_m = 500.0\n\n"
    } else {
        ""
    };
    let text = format!(
        "name = \"over a DEM\"\n\n{geo}[terrain]\n{terrain}\n\n[space]\nextent_km = [6.0, 6.0]\n\
         ceiling_km = 1.0\ngrid = [24, 24]\nbase_altitude_km = 0.05\n\n[mission]\nstart_km = [0.5, 0.5]\n\
         goal_km = [5.0, 5.5]\n\n[aircraft]\nclearance_km = 0.1\nmax_turn_deg = 45.0\nmax_climb_deg = 30.0\n\
         max_dive_deg = 30.0\nmax_range_km = 60.0\n\n[[peak]]\ncenter_km = [3.0, 2.0]\nheight_km = 0.2\n\
         spread_km = [0.5, 0.8]\n"
    );
    std::fs::write(dir.join("s.toml"), &text).unwrap();
    text
}

fn load_error(dir: &Path) -> String {
    Scenario::load(&dir.join("s.toml")).unwrap_err().to_string()
}

#[test]
fn the_world_is_the_definition_at_every_node() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(data("i16_strips_none.tif"), dir.path().join("g.tif")).unwrap();
    dem_scenario(dir.path(), "dem = \"g.tif\"", true);
    // Loaded from another directory: the path is the scenario file's folder's.
    let s = Scenario::load(&dir.path().join("s.toml")).unwrap();
    let w = World::new(&s).unwrap();
    let asc = read_asc(&data("grid.asc"));
    let geo = s.geo.unwrap();
    let north = asc.yll + asc.nrows as f64 * asc.cell;
    for node in 0..w.node_count() as u32 {
        let [x, y] = w.node_pos_km(node);
        let (lat, lon) = geo.lat_lon_deg(x, y);
        let c = (lon - (asc.xll + 0.5 * asc.cell)) / asc.cell;
        let r = (north - 0.5 * asc.cell - lat) / asc.cell;
        let dem_m = asc.bilinear(c, r).unwrap();
        let p = &s.peaks[0];
        let peak = p.height_km
            * (-((x - p.center_km[0]) / p.spread_km[0]).powi(2)
                - ((y - p.center_km[1]) / p.spread_km[1]).powi(2))
            .exp();
        let want = 0.05 + (dem_m - 500.0) / 1000.0 + peak;
        assert!(
            (w.terrain_km(node) - want).abs() < 1e-9,
            "node {:?}: {} vs {want}",
            w.node_ij(node),
            w.terrain_km(node)
        );
    }
    // The planners, the independent check and the flyable track over it.
    let best = iaca::optimal::shortest_path(&w);
    let nodes = best.path().expect("a path over the DEM").nodes.clone();
    assert_eq!(verify::check_path(&w, &nodes), Ok(()));
    let t = track::build(&w, &nodes, &TrackOptions::default());
    assert_eq!(t.check(&s), Ok(()));
    for smp in &t.samples {
        assert!((smp.terrain_km - w.terrain().altitude_km(smp.x_km, smp.y_km)).abs() < 1e-9);
    }
    let run = iaca::plan(
        &std::sync::Arc::new(w.clone()),
        "iaca-plus".parse().unwrap(),
        &s.colony,
        1,
        None,
    )
    .unwrap();
    assert!(run.found());
    assert_eq!(verify::check_path(&w, &run.nodes), Ok(()));
}

#[test]
fn terrain_round_trips_and_its_errors_name_file_line_and_reason() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(data("i16_voids.tif"), dir.path().join("v.tif")).unwrap();
    std::fs::copy(data("i16_strips_none.tif"), dir.path().join("g.tif")).unwrap();
    let text = dem_scenario(dir.path(), "dem = \"v.tif\"\ndem_fill = \"nearest\"", true);
    let s = Scenario::load(&dir.path().join("s.toml")).unwrap();
    let dem = s.space.terrain.as_ref().unwrap();
    assert_eq!(
        (dem.dem.as_str(), dem.dem_fill),
        ("v.tif", DemFill::Nearest)
    );
    let saved = s.to_toml_string();
    assert!(
        saved.contains("[terrain]\ndem = \"v.tif\"\ndem_fill = \"nearest\""),
        "{saved}"
    );
    let again = Scenario::from_toml_str_in(&saved, "again.toml", dir.path()).unwrap();
    assert_eq!(again, s);
    assert_eq!(again.to_toml_string(), saved);
    // Saved over the text it was read from, the file stays as written.
    assert_eq!(s.to_toml_over(&text), text);

    // Voids where the grid reads: the count and the first.
    dem_scenario(dir.path(), "dem = \"v.tif\"", true);
    let e = load_error(dir.path());
    assert!(e.contains("s.toml:9:1: `terrain.dem` = \"v.tif\""), "{e}");
    assert!(
        e.contains("has 1 void sample among those the grid reads, the first at column 30, row 20"),
        "{e}"
    );
    assert!(e.contains("dem_fill = \"nearest\""), "{e}");
    // No [geo].
    dem_scenario(dir.path(), "dem = \"g.tif\"", false);
    let e = load_error(dir.path());
    assert!(
        e.contains("`terrain.dem`") && e.contains("needs `[geo]`"),
        "{e}"
    );
    // An unknown fill.
    dem_scenario(dir.path(), "dem = \"g.tif\"\ndem_fill = \"linear\"", true);
    let e = load_error(dir.path());
    assert!(
        e.contains("s.toml:10:") && e.contains("unknown variant `linear`"),
        "{e}"
    );
    assert!(
        e.contains("`terrain.dem_fill` = \"linear\": unknown variant `linear`, expected `none` or `nearest`"),
        "{e}"
    );
    // A missing file.
    dem_scenario(dir.path(), "dem = \"gone.tif\"", true);
    let e = load_error(dir.path());
    assert!(
        e.contains("s.toml:9:1") && e.contains("gone.tif") && e.contains("cannot read the DEM"),
        "{e}"
    );
    // A projected one.
    std::fs::copy(data("utm.tif"), dir.path().join("utm.tif")).unwrap();
    dem_scenario(dir.path(), "dem = \"utm.tif\"", true);
    let e = load_error(dir.path());
    assert!(e.contains("gdalwarp -t_srs EPSG:4326"), "{e}");
    // A grid reaching past the DEM: the node and the corner.
    let wide = dem_scenario(dir.path(), "dem = \"g.tif\"", true)
        .replace("extent_km = [6.0, 6.0]", "extent_km = [9.0, 9.0]");
    std::fs::write(dir.path().join("s.toml"), wide).unwrap();
    let e = load_error(dir.path());
    assert!(
        e.contains("node (23, 0), the grid's south-east corner, at ")
            && e.contains("lies outside the DEM")
            && e.contains("beyond its east edge"),
        "{e}"
    );
}

/// The shipped demo: it loads from its folder, says it is synthetic, and its optimum
/// passes the independent check.
#[test]
fn the_shipped_valley_plans() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/dem/valley.toml");
    let s = Scenario::load(&path).unwrap();
    let w = World::new(&s).unwrap();
    let g = w.terrain().dem.as_ref().expect("a DEM");
    assert_eq!(g.dem().size(), [241, 241]);
    let best = iaca::optimal::shortest_path(&w);
    let nodes = best.path().expect("a path").nodes.clone();
    assert_eq!(verify::check_path(&w, &nodes), Ok(()));
    let tif = std::fs::read(path.with_file_name("valley.tif")).unwrap();
    let says = b"Synthetic demo DEM generated by IACA Studio";
    assert!(tif.windows(says.len()).any(|w| w == says));
}
