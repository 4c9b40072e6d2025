#!/bin/sh
# Writes the DEM fixtures of crates/engine/tests/dem.rs with GDAL (Debian: gdal-bin),
# an independent GeoTIFF writer: the ESRI ASCII grids grid.asc, gridf.asc and voids.asc
# (written below) become GeoTIFFs of each sample type, layout and compression.
# The tests compare every value read with the one the grid and its georeference give.
# Run from this folder: sh make.sh
set -eu
# The grid: 37 columns × 29 rows of 0.0025°, the south-west corner at 46.5° N, 7.9° E;
# h(c, r) = 500 + 7c + 13r + 3·((c·r) mod 11) metres (r = 0 the north row).
python3 - <<'PY'
def write(name, value, nodata=None):
    ncols, nrows = 37, 29
    with open(name, "w") as f:
        f.write(f"ncols {ncols}\nnrows {nrows}\nxllcorner 7.9\nyllcorner 46.5\ncellsize 0.0025\n")
        if nodata is not None:
            f.write(f"NODATA_value {nodata}\n")
        for r in range(nrows):
            f.write(" ".join(value(c, r) for c in range(ncols)) + "\n")
h = lambda c, r: 500 + 7 * c + 13 * r + 3 * ((c * r) % 11)
write("grid.asc", lambda c, r: str(h(c, r)))
write("gridf.asc", lambda c, r: repr(h(c, r) + 0.25 * (c % 4) - 0.5 * (r % 3)))
# Voids at (5, 3), (6, 3) and (30, 20).
write("voids.asc", lambda c, r: "-9999" if (c, r) in [(5, 3), (6, 3), (30, 20)] else str(h(c, r)), -9999)
PY
T="gdal_translate -q -of GTiff -a_srs EPSG:4326"
TILES="-co TILED=YES -co BLOCKXSIZE=16 -co BLOCKYSIZE=16"
$T -ot Int16 grid.asc i16_strips_none.tif
$T -ot Int16 -co COMPRESS=DEFLATE -co PREDICTOR=2 $TILES grid.asc i16_tiles_deflate.tif
$T -ot UInt16 $TILES -co COMPRESS=DEFLATE grid.asc u16_tiles_deflate.tif
$T -ot UInt16 -co COMPRESS=LZW -co BLOCKYSIZE=4 grid.asc u16_strips_lzw.tif
$T -ot Int32 -co COMPRESS=LZW -co BLOCKYSIZE=5 grid.asc i32_strips_lzw.tif
$T -ot Int32 $TILES grid.asc i32_tiles_none.tif
$T -ot Float32 $TILES -co COMPRESS=LZW gridf.asc f32_tiles_lzw.tif
$T -ot Float32 -co COMPRESS=DEFLATE gridf.asc f32_strips_deflate.tif
$T -ot Int16 -mo AREA_OR_POINT=Point grid.asc i16_point.tif
$T -ot Float32 -mo AREA_OR_POINT=Point $TILES -co COMPRESS=DEFLATE gridf.asc f32_point_tiles_deflate.tif
$T -ot Int16 voids.asc i16_voids.tif
# A projected one (UTM zone 32N), which the reader refuses.
gdal_translate -q -of GTiff -ot Int16 -a_srs EPSG:32632 -a_ullr 400000 5160000 403700 5157100 grid.asc utm.tif
rm -f ./*.aux.xml
