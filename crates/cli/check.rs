//! `iaca check`: validate a scenario and print what it holds.

use std::path::PathBuf;
use std::process::ExitCode;

use std::path::Path;

use anyhow::{Result, anyhow};
use clap::Args;
use iaca::params::{fmt_3, fmt_short as f};
use iaca::plan::PlanRecord;
use iaca::{BlockReason, World, optimal, verify};

use super::{ExactBudget, load_scenario, read_text};

/// Arguments of `iaca check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Validate this plan (JSON in the `iaca plan --json` schema) against the
    /// scenario's rules instead of describing the scenario. Exit 0 when valid, 1 when not.
    #[arg(long, value_name = "PLAN.json")]
    plan: Option<PathBuf>,
    #[command(flatten)]
    budget: ExactBudget,
    #[command(flatten)]
    memory: crate::memory::MemoryArgs,
}

pub fn run(args: &CheckArgs) -> Result<ExitCode> {
    let s = load_scenario(&args.scenario)?;
    // The world and the exact optimum (or the plan's check), on this thread.
    args.memory
        .fit_one_world(&s, &[iaca::Algorithm::Optimal], 1)?;
    let world = World::new(&s)?;
    if let Some(plan) = &args.plan {
        return check_plan(&world, &args.scenario, plan, &args.budget.budget());
    }
    let (mut ceiling, mut shear) = (0usize, 0usize);
    for n in 0..world.node_count() as u32 {
        match world.block_reason(n) {
            Some(BlockReason::AboveCeiling { .. }) => ceiling += 1,
            Some(BlockReason::WindShear { .. }) => shear += 1,
            None => {}
        }
    }
    outln!(
        "{}: valid scenario \"{}\"",
        args.scenario.display(),
        crate::shown(&s.name)
    );
    outln!(
        "space      {} × {} km, ceiling {} km, base altitude {} km",
        f(s.space.extent_km[0]),
        f(s.space.extent_km[1]),
        f(s.space.ceiling_km),
        f(s.space.base_altitude_km)
    );
    let pitch = world.pitch_km();
    let [px, py] = pitch;
    outln!(
        "grid       {} × {} nodes, pitch {} × {} km",
        world.nx(),
        world.ny(),
        f(px),
        f(py)
    );
    for (what, node, p) in [
        ("start", world.start(), s.mission.start_km),
        ("goal", world.goal(), s.mission.goal_km),
    ] {
        let (i, j) = world.node_ij(node);
        outln!(
            "{what:<10} ({}, {}) km → node ({i}, {j}), terrain {} km, flight altitude {} km",
            f(p[0]),
            f(p[1]),
            fmt_3(world.terrain_km(node)),
            fmt_3(world.altitude_km(node))
        );
        let at = world.node_pos_km(node);
        if (0..2).any(|a| (p[a] - at[a]).abs() > 0.5 * pitch[a] + iaca::tolerance::LENGTH_TOL_KM) {
            // Nodes sit at i·extent/n: a point past the last node snaps back to it.
            outln!(
                "note       the {what} ({}, {}) km is {} km from its node, at ({}, {}) km \
                 (nodes sit at i × pitch, the last one a pitch short of the far edge)",
                f(p[0]),
                f(p[1]),
                fmt_3((p[0] - at[0]).hypot(p[1] - at[1])),
                f(at[0]),
                f(at[1])
            );
        }
    }
    outln!(
        "aircraft   clearance {} km, turn ≤ {}°, climb ≤ {}°, dive ≤ {}°, range ≤ {} km",
        f(s.aircraft.clearance_km),
        f(s.aircraft.max_turn_deg),
        f(s.aircraft.max_climb_deg),
        f(s.aircraft.max_dive_deg),
        f(s.aircraft.max_range_km)
    );
    outln!(
        "flying     {} m/s, bank ≤ {}°: minimum turn radius {:.0} m (R = v² / (g · tan φ)); {}",
        f(s.aircraft.airspeed_m_s),
        f(s.aircraft.max_bank_deg),
        s.aircraft.min_turn_radius_km() * 1000.0,
        if s.aircraft.plan_for_track != 0 {
            "planners turn only where the fillets fit (plan_for_track = 1)"
        } else {
            "planners follow the paper's turn rule (plan_for_track = 0)"
        }
    );
    let drifting = s.wind_shears.iter().filter(|w| w.moves()).count();
    outln!(
        "threats    {} peaks, {} wind-shear areas{}",
        s.peaks.len(),
        s.wind_shears.len(),
        if drifting > 0 {
            format!(" ({drifting} drifting: see `iaca fly`)")
        } else {
            String::new()
        }
    );
    match s.geo {
        Some(g) => outln!(
            "geo        x = 0, y = 0 at {}°, {}° (WGS84), z = 0 at {} m above mean sea level",
            f(g.origin_lat_deg),
            f(g.origin_lon_deg),
            f(g.origin_amsl_m)
        ),
        None => outln!("geo        none (path exports need a [geo] section or --origin)"),
    }
    if let Some(g) = &world.terrain().dem {
        dem_lines(s.space.terrain.as_ref(), g)?;
    }
    outln!(
        "blocked    {} of {} nodes ({ceiling} above the ceiling, {shear} in wind shear)",
        ceiling + shear,
        world.node_count()
    );
    let c = &s.colony;
    outln!(
        "colony     {} iterations × {} ants, α {} β {} ρ {} ξ {} q0 {} Q {} w {} τ [{}, {}] τ0 {} τ_goal {}",
        c.iterations,
        c.ants,
        f(c.alpha),
        f(c.beta),
        f(c.rho),
        f(c.xi),
        f(c.q0),
        f(c.q),
        f(c.w),
        f(c.tau_min),
        f(c.tau_max),
        f(c.tau0),
        f(c.tau_goal)
    );
    outln!(
        "optimum    {}",
        optimal::shortest_path_with(&world, &args.budget.budget())
    );
    Ok(ExitCode::SUCCESS)
}

/// `iaca check SCENARIO --plan PLAN.json`: every violated rule, or "valid".
fn check_plan(
    world: &World,
    scenario: &Path,
    plan_path: &Path,
    budget: &optimal::Budget,
) -> Result<ExitCode> {
    let text = read_text(plan_path, "plan")?;
    // A plan is an object, as `plan --json` writes it: serde would also take an array
    // of the fields in order, and call `[]` "invalid length 0, expected struct …".
    let first = text.trim_start().chars().next();
    if first != Some('{') {
        let at = iaca::Location::at(
            &text,
            &plan_path.display().to_string(),
            text.len() - text.trim_start().len(),
        );
        let found = match first {
            None => "an empty file".to_owned(),
            Some('[') => "an array".to_owned(),
            Some(c) => format!("`{}`", c.escape_default()),
        };
        anyhow::bail!(
            "{at}: not a plan in the `iaca plan --json` schema: a plan is a JSON \
             object {{\"nodes\": …, …}}, found {found}"
        );
    }
    let plan: PlanRecord = serde_json::from_str(&text).map_err(|e| {
        anyhow!(
            "{}:{}:{}: not a plan in the `iaca plan --json` schema: {}",
            plan_path.display(),
            e.line(),
            e.column(),
            e
        )
    })?;
    let mut violations = verify::check_plan(world, &plan);
    let answer = optimal::shortest_path_with(world, budget);
    if plan.nodes.is_empty()
        && plan.found != Some(true)
        && let optimal::Answer::Found(o) = &answer
    {
        violations.push(verify::Violation::Found {
            what: format!(
                "the plan states no path, but the exact search finds one of {:.2} km",
                o.length_km
            ),
        });
    }
    let name = plan_path.display();
    if violations.is_empty() {
        match (plan.nodes.is_empty(), answer.length_km()) {
            (true, _) => {
                outln!("{name}: valid: states no path, and the exact search says: {answer}")
            }
            (false, Some(o)) => {
                let l = verify_length_km(world, &plan);
                outln!(
                    "{name}: valid plan on {}: {} nodes, {l:.2} km ({:+.2} % vs the optimum {o:.2} km)",
                    scenario.display(),
                    plan.nodes.len(),
                    iaca::stats::percent_longer(l, o)
                );
            }
            (false, None) => outln!(
                "{name}: valid plan on {}: {} nodes, {:.2} km",
                scenario.display(),
                plan.nodes.len(),
                verify_length_km(world, &plan)
            ),
        }
        return Ok(ExitCode::SUCCESS);
    }
    outln!(
        "{name}: invalid plan on {}: {} violation(s)",
        scenario.display(),
        violations.len()
    );
    for v in violations.iter().take(MAX_VIOLATIONS_SHOWN) {
        outln!("  {v}");
    }
    if violations.len() > MAX_VIOLATIONS_SHOWN {
        outln!(
            "  … and {} more (the first {MAX_VIOLATIONS_SHOWN} are shown)",
            violations.len() - MAX_VIOLATIONS_SHOWN
        );
    }
    Ok(ExitCode::FAILURE)
}

/// Violations printed one per line; the rest are counted (a plan of a million bad
/// nodes would otherwise print millions of lines).
const MAX_VIOLATIONS_SHOWN: usize = 200;

/// The plan's horizontal length from its nodes.
fn verify_length_km(world: &World, plan: &PlanRecord) -> f64 {
    let [px, py] = world.pitch_km();
    plan.nodes
        .windows(2)
        .map(|w| ((w[1][0] - w[0][0]) as f64 * px).hypot((w[1][1] - w[0][1]) as f64 * py))
        .sum()
}

/// The `terrain` lines: the DEM's file, size and resolution, the part the grid reads
/// with its heights, and its voids.
fn dem_lines(
    source: Option<&iaca::scenario::TerrainSource>,
    g: &iaca::dem::DemGround,
) -> Result<()> {
    let dem = g.dem();
    let [w, h] = dem.size();
    let [dx, dy] = dem.spacing_deg();
    let (lat, lon) = g.extent_deg();
    let mid_lat = 0.5 * (lat[0] + lat[1]);
    // Metres on a sphere of the mean Earth radius: a readout, not a rule.
    let m = |deg: f64| deg.to_radians() * 6_371_000.0;
    outln!(
        "terrain    DEM {} ({}): {w} × {h} samples of {}″ × {}″ (≈ {:.0} × {:.0} m)",
        source.map_or_else(|| dem.path().display().to_string(), |t| t.dem.clone()),
        dem.format(),
        f(dx * 3600.0),
        f(dy * 3600.0),
        m(dx) * mid_lat.to_radians().cos(),
        m(dy)
    );
    let win = g.window();
    let heights = dem.min_max_in(win).map_or_else(
        || "no valid height".to_owned(),
        |[lo, hi]| format!("heights {} to {} m", f(lo), f(hi)),
    );
    outln!(
        "           the grid covers {:.5}° to {:.5}° N, {:.5}° to {:.5}° E: columns {}–{}, rows {}–{} ({} × {} samples), {heights}",
        lat[0],
        lat[1],
        lon[0],
        lon[1],
        win.c0,
        win.c1,
        win.r0,
        win.r1,
        win.c1 - win.c0 + 1,
        win.r1 - win.r0 + 1
    );
    if dem.filled() {
        outln!(
            "           {} void samples in the file filled with the nearest valid sample (dem_fill = \"nearest\")",
            dem.voids()
        );
    } else if dem.voids() > 0 {
        outln!(
            "           {} void samples in the file, none where the grid reads",
            dem.voids()
        );
    }
    Ok(())
}
