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
