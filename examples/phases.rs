//! Times the phases of `iaca check` on a large grid: `cargo run --release --example phases -- SIDE`.
use std::time::Instant;

use iaca::{Colony, ColonyParams, Scenario, Variant, World, optimal};

fn main() {
    let side: u32 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    let mut s = Scenario::paper();
    s.space.grid = [side, side];
    let t = Instant::now();
    let w = World::new(&s).expect("world");
    println!(
        "world build {side}²: {:.1} ms",
        t.elapsed().as_secs_f64() * 1e3
    );
    if std::env::args().any(|a| a == "--eta") {
        let t = Instant::now();
        let h = Colony::build_heuristic(&w, Variant::Iaca, &ColonyParams::paper_defaults());
        println!("η table {side}²: {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
        drop(h);
    }
    let t = Instant::now();
    let a = optimal::shortest_path(&w);
    println!(
        "optimal {side}²: {:.1} ms: {a}",
        t.elapsed().as_secs_f64() * 1e3
    );
}
