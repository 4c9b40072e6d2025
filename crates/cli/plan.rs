//! `iaca plan`: one run, a short human summary and optional JSON.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use iaca::export::{Format, MissionEnd, PathExport};
use iaca::geo::GeoRef;
use iaca::plan::{PlanOutcome, PlanRecord};
use iaca::{Algorithm, World, optimal, plan_with};

use super::{ExactBudget, ParamOverrides, load_scenario, write_output};

/// Arguments of `iaca plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    // The planner; its help lists the engine's table of algorithms.
    #[arg(long, short, default_value = "iaca",
          help = format!("Planner: {}", Algorithm::names(&Algorithm::ALL)))]
    algorithm: Algorithm,
    /// RNG seed (ignored by optimal).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Write the result as JSON to this file (`-` for stdout).
    #[arg(long)]
    json: Option<PathBuf>,
    /// Export the path to this file (repeatable); the format comes from the extension:
    /// .plan (QGroundControl), .waypoints (QGC WPL 110), .geojson, .kml, .csv.
    /// The missions fly the flyable track (takeoff, a waypoint per turn, the goal,
    /// --mission-end); the GeoJSON and the KML carry the track too.
    /// Needs a geo reference: the scenario's [geo] section or --origin.
    #[arg(long, value_name = "PATH")]
    export: Vec<PathBuf>,
    /// What the .plan and .waypoints missions do after the goal: loiter there on a
    /// circle of the minimum turn radius, return to launch, or land there.
    #[arg(long, value_enum, default_value_t = EndArg::Loiter)]
    mission_end: EndArg,
    /// Write the flyable track to this CSV file: one row at most every 25 m of
    /// horizontal distance (t_s, s_km, x_km, y_km, z_km, heading_deg, bank_deg,
    /// climb_deg, and lat_deg, lon_deg, alt_amsl_m with a geo reference). A track that
    /// cannot be flown is not written: the command says why and exits with status 1.
    #[arg(long, value_name = "FILE.csv")]
    track: Option<PathBuf>,
    /// Draw the track over the grid path into this PNG file: the plan view, a close-up
    /// of the sharpest turn and the altitude profiles (a track that cannot be flown is
    /// drawn too, and labelled so).
    #[arg(long, value_name = "FILE.png")]
    track_figure: Option<PathBuf>,
    /// The geo reference LAT,LON[,AMSL_M] (WGS84 degrees of x = 0, y = 0; metres
    /// above mean sea level of z = 0, else the scenario's or 0): supplies or
    /// overrides the scenario's [geo].
    #[arg(long, value_name = "LAT,LON[,AMSL_M]", allow_hyphen_values = true)]
    origin: Option<String>,
    #[command(flatten)]
    params: ParamOverrides,
    #[command(flatten)]
    budget: ExactBudget,
    #[command(flatten)]
    memory: crate::memory::MemoryArgs,
}

/// `--mission-end`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum EndArg {
    /// MAV_CMD_NAV_LOITER_UNLIM over the goal.
    Loiter,
    /// MAV_CMD_NAV_RETURN_TO_LAUNCH.
    Rtl,
    /// MAV_CMD_NAV_LAND at the goal.
    Land,
}

impl From<EndArg> for MissionEnd {
    fn from(e: EndArg) -> Self {
        match e {
            EndArg::Loiter => Self::Loiter,
            EndArg::Rtl => Self::Rtl,
            EndArg::Land => Self::Land,
        }
    }
}

pub fn run(args: &PlanArgs) -> Result<ExitCode> {
    let outputs: Vec<(&str, &std::path::Path)> = args
        .json
        .iter()
        .map(|p| ("--json", p.as_path()))
        .chain(args.export.iter().map(|p| ("--export", p.as_path())))
        .chain(args.track.iter().map(|p| ("--track", p.as_path())))
        .chain(
            args.track_figure
                .iter()
                .map(|p| ("--track-figure", p.as_path())),
        )
        .collect();
    if args
        .track_figure
        .as_ref()
        .is_some_and(|p| p.as_os_str() == "-")
    {
        bail!("--track-figure writes a PNG file: give a file name, not -");
    }
    super::check_distinct_outputs(&[("the scenario", &args.scenario)], &outputs)?;
    let scenario = load_scenario(&args.scenario)?;
    let params = args.params.apply(&scenario.colony)?;
    args.params.note_unused_plus(&[args.algorithm]);
    let origin = match &args.origin {
        Some(s) => Some(GeoRef::parse_origin(
            s,
            scenario.geo.map_or(0.0, |g| g.origin_amsl_m),
        )?),
        None => None,
    };
    // Every export is checked before planning: a bad one writes nothing.
    let mut exports = Vec::new();
    for path in &args.export {
        exports.push((path, Format::from_path(path)?));
    }
    let geo = match PathExport::geo_of(&scenario, origin) {
        Ok(g) => Some(g),
        Err(e @ iaca::export::ExportError::OriginOverDem) => return Err(e.into()),
        Err(_) if exports.is_empty() => None,
        Err(_) => bail!(
            "--export needs a geo reference and {} has none: add a [geo] section \
             (origin_lat_deg, origin_lon_deg, origin_amsl_m) to the scenario, or give \
             --origin LAT,LON[,AMSL_M]",
            args.scenario.display()
        ),
    };
    let mut planned = scenario.clone();
    planned.colony = params.clone();
    args.memory.fit_one_world(&planned, &[args.algorithm], 1)?;
    let world = Arc::new(World::new(&scenario)?);
    let budget = args.budget.budget();
    let out = plan_with(&world, args.algorithm, &params, args.seed, None, &budget)?;
    // The path's track, built and checked once for every report of it.
    let flown = iaca::track::Flown::of(&world, &out.nodes);

    let mut exported = Vec::new();
    if let (Some(geo), false) = (geo, exports.is_empty()) {
        let reason = no_path_reason(&out, params.iterations);
        let export = PathExport::with_track(
            &world,
            geo,
            &out.nodes,
            args.algorithm.name(),
            &reason,
            flown.clone(),
        )?
        .with_mission_end(args.mission_end.into());
        let mission = exports
            .iter()
            .any(|(_, f)| matches!(f, Format::QgcPlan | Format::QgcWaypoints));
        if let (true, Some(why)) = (mission, &export.track_problem) {
            eprintln!(
                "warning: the track of the path cannot be flown ({why}), so the mission \
                 follows the grid path, one waypoint per node, which a fixed-wing cannot fly \
                 as planned"
            );
        }
        let widest_m = iaca::export::mission_items(&export)
            .iter()
            .map(|i| i.params[1])
            .fold(0.0, f64::max);
        if mission && widest_m > iaca::export::ARDUPILOT_MAX_ACCEPTANCE_M {
            eprintln!(
                "warning: the mission's turns need acceptance radii up to {widest_m:.0} m \
                 (the fillets' tangent lengths at the minimum turn radius {:.0} m), more than \
                 the {:.0} m ArduPilot can store",
                export
                    .track
                    .as_ref()
                    .map_or(0.0, |t| 1000.0 * t.min_turn_radius_km),
                iaca::export::ARDUPILOT_MAX_ACCEPTANCE_M
            );
        }
        for (path, format) in exports {
            export.write(path)?;
            exported.push(format!("{} ({format})", path.display()));
        }
    }

    if let Some(path) = &args.track {
        match flown.as_ref().map(|f| (&f.track, &f.verdict)) {
            Some((t, Ok(()))) => {
                // The writer ends the text with its own newline.
                write_output(path, iaca::export::render_track(t, geo.as_ref()).trim_end())?;
            }
            Some((_, Err(why))) => bail!(
                "the track of the path cannot be flown, so {} was not written: {why}",
                path.display()
            ),
            _ => bail!(
                "no path was found, so there is no track: {} was not written ({})",
                path.display(),
                no_path_reason(&out, params.iterations)
            ),
        }
    }

    if let Some(path) = &args.track_figure {
        match &flown {
            Some(f) => {
                crate::track_figure::write(&world, &out.nodes, &f.track, f.verdict.is_ok(), path)?
            }
            None => bail!(
                "no path was found, so there is no track: {} was not written ({})",
                path.display(),
                no_path_reason(&out, params.iterations)
            ),
        }
    }

    if let Some(path) = &args.json {
        let json = PlanRecord::with_track(&world, &out, flown.as_ref());
        write_output(path, &serde_json::to_string_pretty(&json)?)?;
        if path.as_os_str() == "-" {
            return Ok(ExitCode::SUCCESS);
        }
    }

    let (si, sj) = world.node_ij(world.start());
    let (gi, gj) = world.node_ij(world.goal());
    outln!(
        "scenario   {} ({}), {}×{} grid, {} of {} nodes blocked, start node ({si}, {sj}), goal node ({gi}, {gj})",
        crate::shown(&scenario.name),
        args.scenario.display(),
        world.nx(),
        world.ny(),
        world.blocked_count(),
        world.node_count()
    );
    match args.algorithm {
        Algorithm::Optimal => outln!(
            "algorithm  optimal (exact: A* over node × heading, refined until the path is simple)"
        ),
        Algorithm::Colony(_) => outln!(
            "algorithm  {}, seed {}, {} iterations × {} ants",
            args.algorithm,
            args.seed,
            params.iterations,
            params.ants
        ),
    }
    match (out.length_km, out.length_3d_km) {
        (Some(l), Some(l3)) => {
            let found_at = out
                .best_per_iteration_km
                .iter()
                .position(|b| *b == Some(l))
                .map(|i| i + 1);
            let at = found_at
                .map(|i| format!(", best found in iteration {i}"))
                .unwrap_or_default();
            outln!(
                "path       {l:.2} km horizontal, {l3:.2} km 3D, {} nodes{at}",
                out.nodes.len()
            );
            if args.algorithm != Algorithm::Optimal {
                match optimal::shortest_path_with(&world, &budget) {
                    optimal::Answer::Found(opt) => outln!(
                        "optimum    {:.2} km (this path is {:+.2} % longer)",
                        opt.length_km,
                        iaca::stats::percent_longer(l, opt.length_km)
                    ),
                    other => outln!("optimum    {other}"),
                }
            }
        }
        _ if out.optimum_unknown => outln!(
            "path       optimum unknown: the exact search's budget ran out before it proved an answer"
        ),
        _ if out.no_path_proved => outln!("path       none exists: {}", no_path_proof(&out)),
        _ => outln!("path       none found"),
    }
    if let Some(iaca::track::Flown {
        track: t,
        verdict: ok,
    }) = &flown
    {
        let minutes = (t.duration_s / 60.0).floor();
        let seconds = t.duration_s - 60.0 * minutes;
        match ok {
            Ok(()) => outln!(
                "track      flyable: {:.2} km 3D, {minutes:.0} min {seconds:04.1} s at {} m/s, turn radius {:.0} m{}",
                t.length_km,
                scenario.aircraft.airspeed_m_s,
                t.min_turn_radius_km * 1000.0,
                climb_note(t)
            ),
            Err(why) => outln!("track      not flyable: {why}"),
        }
    }
    if let Some(path) = &args.track
        && path.as_os_str() != "-"
    {
        outln!("track file {}", path.display());
    }
    outln!("time       {:.3} ms", out.elapsed_s * 1e3);
    for e in exported {
        outln!("exported   {e}");
    }
    Ok(ExitCode::SUCCESS)
}

/// The climb over the start and the descent over the goal, when there are any.
fn climb_note(t: &iaca::track::Track) -> String {
    let mut out = String::new();
    if t.start_climb_km > 0.0005 {
        out.push_str(&format!(
            ", climbs {:.0} m over the start first",
            t.start_climb_km * 1000.0
        ));
    }
    if t.goal_descent_km > 0.0005 {
        out.push_str(&format!(
            ", comes down {:.0} m over the goal",
            t.goal_descent_km * 1000.0
        ));
    }
    out
}

/// How a run proved that no path exists.
fn no_path_proof(out: &PlanOutcome) -> &'static str {
    match out.algorithm {
        Algorithm::Optimal => "proved by the exact search",
        Algorithm::Colony(_) => {
            "no walk of feasible legs within the turn limit leads from the start to the goal, \
             proved before the colony ran, so no ant walked"
        }
    }
}

/// Why a run found no path, for the export's error.
fn no_path_reason(out: &PlanOutcome, iterations: u32) -> String {
    match out.algorithm {
        Algorithm::Optimal if out.optimum_unknown => {
            "the exact search's budget ran out before it proved an answer".into()
        }
        _ if out.no_path_proved => format!("no feasible path exists ({})", no_path_proof(out)),
        Algorithm::Optimal => "no feasible path exists (proved by the exact search)".into(),
        Algorithm::Colony(_) => format!(
            "no ant of {} (seed {}) reached the goal in {iterations} iterations",
            out.algorithm, out.seed
        ),
    }
}
