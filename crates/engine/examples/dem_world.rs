//! Times a world over a full SRTM tile: a synthetic 1-arc-second `N46E007.hgt`
//! (3601² samples, written to a temporary folder) under a `SIDE × SIDE` grid that
//! covers most of it: `cargo run -p iaca --release --example dem_world -- SIDE`
//! (1000 by default). Peak memory: run it under `/usr/bin/time -v`.
use std::time::Instant;

use iaca::{Scenario, World};

fn main() {
    let side: u32 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    let dir = tempfile::tempdir().expect("temporary folder");
    let n = 3601usize;
    // Rough ground: ridges every few kilometres and 1-arc-second noise.
    let mut bytes = Vec::with_capacity(2 * n * n);
    let mut seed = 1u64;
    for r in 0..n {
        for c in 0..n {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let noise = (seed >> 60) as f64;
            let (x, y) = (c as f64 / 120.0, r as f64 / 120.0);
            let h = 1500.0 + 700.0 * (x * 0.9).sin() * (y * 0.7).cos() + 3.0 * noise;
            bytes.extend_from_slice(&(h as i16).to_be_bytes());
        }
    }
    std::fs::write(dir.path().join("N46E007.hgt"), &bytes).expect("tile written");
    drop(bytes);
    // The grid over most of the tile (1° ≈ 76 km east and 111 km north here).
    let text = "name = \"tile\"\n\n[geo]\norigin_lat_deg = 46.05\norigin_lon_deg = 7.05\n\
                origin_amsl_m = 0.0\n\n[terrain]\ndem = \"N46E007.hgt\"\n\n[space]\n\
                extent_km = [70.0, 100.0]\nceiling_km = 2.4\ngrid = [50, 50]\n\n[mission]\n\
                start_km = [1.0, 1.0]\ngoal_km = [60.0, 90.0]\n\n[aircraft]\nclearance_km = 0.3\n\
                max_turn_deg = 45.0\nmax_climb_deg = 15.0\nmax_dive_deg = 20.0\nmax_range_km = 400.0\n";
    let path = dir.path().join("tile.toml");
    std::fs::write(&path, text).expect("scenario written");
    let t = Instant::now();
    let mut s = Scenario::load(&path).expect("scenario over the tile");
    let load = t.elapsed().as_secs_f64();
    s.space.grid = [side, side];
    s.validate().expect("valid");
    let t = Instant::now();
    let w = World::new(&s).expect("world");
    let build = t.elapsed().as_secs_f64();
    println!(
        "tile 3601² read and checked: {:.0} ms; world {side}² over it: {:.0} ms ({} blocked nodes)",
        load * 1e3,
        build * 1e3,
        w.blocked_count()
    );
}
