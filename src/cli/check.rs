//! `iaca check`: validate a scenario and print what it holds.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use iaca::{BlockReason, World, optimal};

use super::load_scenario;

/// Arguments of `iaca check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
}

pub fn run(args: &CheckArgs) -> Result<ExitCode> {
    let s = load_scenario(&args.scenario)?;
    let world = World::new(&s)?;
    let (mut ceiling, mut shear) = (0usize, 0usize);
    for n in 0..world.node_count() as u32 {
        match world.block_reason(n) {
            Some(BlockReason::AboveCeiling { .. }) => ceiling += 1,
            Some(BlockReason::WindShear { .. }) => shear += 1,
            None => {}
        }
    }
    println!("{}: valid scenario \"{}\"", args.scenario.display(), s.name);
    println!(
        "space      {} × {} km, ceiling {} km, base altitude {} km",
        s.space.extent_km[0], s.space.extent_km[1], s.space.ceiling_km, s.space.base_altitude_km
    );
    let [px, py] = world.pitch_km();
    println!(
        "grid       {} × {} nodes, pitch {px} × {py} km",
        world.nx(),
        world.ny()
    );
    for (what, node, p) in [
        ("start", world.start(), s.mission.start_km),
        ("goal", world.goal(), s.mission.goal_km),
    ] {
        let (i, j) = world.node_ij(node);
        println!(
            "{what:<10} ({}, {}) km → node ({i}, {j}), terrain {:.3} km, flight altitude {:.3} km",
            p[0],
            p[1],
            world.terrain_km(node),
            world.altitude_km(node)
        );
    }
    println!(
        "aircraft   clearance {} km, turn ≤ {}°, climb ≤ {}°, dive ≤ {}°, range ≤ {} km",
        s.aircraft.clearance_km,
        s.aircraft.max_turn_deg,
        s.aircraft.max_climb_deg,
        s.aircraft.max_dive_deg,
        s.aircraft.max_range_km
    );
    println!(
        "threats    {} peaks, {} wind-shear areas",
        s.peaks.len(),
        s.wind_shears.len()
    );
    println!(
        "blocked    {} of {} nodes ({ceiling} above the ceiling, {shear} in wind shear)",
        ceiling + shear,
        world.node_count()
    );
    let c = &s.colony;
    println!(
        "colony     {} iterations × {} ants, α {} β {} ρ {} ξ {} q0 {} Q {} w {} τ [{}, {}] τ0 {} τ_goal {}",
        c.iterations,
        c.ants,
        c.alpha,
        c.beta,
        c.rho,
        c.xi,
        c.q0,
        c.q,
        c.w,
        c.tau_min,
        c.tau_max,
        c.tau0,
        c.tau_goal
    );
    match optimal::shortest_path(&world)? {
        Some(o) => println!(
            "optimum    {:.2} km over {} nodes (exact A*)",
            o.length_km,
            o.nodes.len()
        ),
        None => println!("optimum    no feasible path exists (exhaustive A* search)"),
    }
    Ok(ExitCode::SUCCESS)
}
