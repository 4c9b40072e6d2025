//! `iaca fly`: fly the plan while the wind-shear cells drift, replanning in flight
//! ([`iaca::fly`]); a summary, an optional per-second log (CSV) and JSON.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Result, bail};
use clap::Args;
use iaca::Algorithm;
use iaca::fly::{self, FlyOptions};
use serde::Serialize;

use super::{ParamOverrides, load_scenario, write_output};

/// Arguments of `iaca fly`.
#[derive(Debug, Args)]
pub struct FlyArgs {
    /// Scenario file (TOML); `[[wind_shear]] velocity_km_h = [vx, vy]` makes a cell drift.
    scenario: PathBuf,
    // The planner; its help lists the engine's table of algorithms.
    #[arg(long, short, default_value = "iaca-plus",
          help = format!("Planner: {}", Algorithm::names(&Algorithm::ALL)))]
    algorithm: Algorithm,
    /// RNG seed of the colonies (ignored by optimal).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Seconds of flight between replans (and at once when a cell is predicted on the
    /// rest of the plan within the horizon).
    #[arg(long, value_name = "SECONDS", default_value_t = fly::DEFAULT_REPLAN_EVERY_S)]
    replan_every: f64,
    /// Fly the first plan, made on the world at take-off, as it is: the baseline.
    #[arg(long, conflicts_with = "replan_every")]
    no_replan: bool,
    /// How far ahead the prediction and the threat check look, seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = fly::DEFAULT_HORIZON_S)]
    horizon: f64,
    /// A colony's iterations at each replan in flight (default: as many as at
    /// take-off); each replan starts from the pheromone the previous one ended with.
    #[arg(long, value_name = "N")]
    replan_iterations: Option<u32>,
    /// Write the flight log: a row every second of flight (t_s, x_km, y_km, z_km,
    /// heading_deg, and lat_deg, lon_deg, alt_amsl_m with the scenario's [geo]).
    #[arg(long, value_name = "LOG.csv")]
    log: Option<PathBuf>,
    /// Write the flight as JSON (`-` for stdout): reached_goal, duration_s, length_km,
    /// intrusions, replans, reason.
    #[arg(long, value_name = "FLY.json")]
    json: Option<PathBuf>,
    /// Fly seeds S..S+N−1 (in parallel) and print, per planner, the share of flights
    /// that reached the goal clear of every cell (with its 95 % interval), the mean
    /// flight time and the planner time per replan; `--json` then holds the summaries.
    #[arg(long, default_value_t = 1, value_name = "N")]
    runs: u32,
    /// With `--runs`: the planners to compare (comma-separated; default `-a`'s).
    #[arg(long, value_delimiter = ',', value_name = "A,B,...")]
    algorithms: Vec<Algorithm>,
    #[command(flatten)]
    params: ParamOverrides,
}

/// The JSON of `--runs`: one summary per planner.
#[derive(Serialize)]
struct RunsRecord {
    scenario: String,
    seeds: [u64; 2],
    replan_every_s: Option<f64>,
    horizon_s: f64,
    planners: Vec<PlannerSummary>,
}

#[derive(Serialize)]
struct PlannerSummary {
    algorithm: String,
    #[serde(flatten)]
    summary: fly::FlySummary,
}

/// `--runs N`: every planner over the seeds, in parallel, one summary each.
fn run_many(args: &FlyArgs, scenario: &iaca::Scenario, opts: &FlyOptions) -> Result<ExitCode> {
    use rayon::prelude::*;
    if args.log.is_some() {
        bail!(
            "--log writes one flight: it does not combine with --runs {}",
            args.runs
        );
    }
    let algorithms = if args.algorithms.is_empty() {
        vec![args.algorithm]
    } else {
        args.algorithms.clone()
    };
    let seeds = [args.seed, args.seed + u64::from(args.runs) - 1];
    let mut planners = Vec::new();
    println!(
        "{:<14} {:>5} {:>22} {:>20} {:>16}",
        "planner", "runs", "clear of every cell", "mean flight", "planner ms/plan"
    );
    for a in algorithms {
        let flights: Vec<fly::Flight> = (seeds[0]..=seeds[1])
            .into_par_iter()
            .map(|seed| {
                let o = FlyOptions {
                    algorithm: a,
                    seed,
                    ..opts.clone()
                };
                fly::fly(scenario, &o)
            })
            .collect::<Result<_, _>>()?;
        let s = fly::summarize(&flights);
        let flight = match (s.mean_duration_s, s.duration_ci95_half_s) {
            (Some(m), Some(h)) => format!("{:.1} ± {:.1} min", m / 60.0, h / 60.0),
            (Some(m), None) => format!("{:.1} min", m / 60.0),
            _ => "-".into(),
        };
        println!(
            "{:<14} {:>5} {:>22} {:>20} {:>16}",
            a.to_string(),
            s.runs,
            format!(
                "{:.0} % [{:.0}, {:.0}]",
                100.0 * s.clear_rate,
                100.0 * s.clear_rate_ci95[0],
                100.0 * s.clear_rate_ci95[1]
            ),
            flight,
            format!("{:.2} (max {:.1})", s.mean_planner_ms, s.max_planner_ms)
        );
        planners.push(PlannerSummary {
            algorithm: a.to_string(),
            summary: s,
        });
    }
    if let Some(path) = &args.json {
        let record = RunsRecord {
            scenario: args.scenario.display().to_string(),
            seeds,
            replan_every_s: opts.replan_every_s,
            horizon_s: opts.horizon_s,
            planners,
        };
        write_output(path, &serde_json::to_string_pretty(&record)?)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The JSON of a flight.
#[derive(Serialize)]
struct FlightRecord<'a> {
    scenario: String,
    algorithm: String,
    seed: u64,
    replan_every_s: Option<f64>,
    horizon_s: f64,
    #[serde(flatten)]
    flight: &'a fly::Flight,
}

/// Run `iaca fly`.
pub fn run(args: &FlyArgs) -> Result<ExitCode> {
    for (flag, v) in [
        ("--replan-every", args.replan_every),
        ("--horizon", args.horizon),
    ] {
        if !(v.is_finite() && v > 0.0) {
            bail!("{flag} {v}: must be a positive number of seconds");
        }
    }
    let outputs: Vec<(&str, &std::path::Path)> = args
        .json
        .iter()
        .map(|p| ("--json", p.as_path()))
        .chain(args.log.iter().map(|p| ("--log", p.as_path())))
        .collect();
    super::check_distinct_outputs(&[("the scenario", &args.scenario)], &outputs)?;
    let scenario = load_scenario(&args.scenario)?;
    let mut opts = FlyOptions::new(&scenario, args.algorithm, args.seed);
    opts.params = args.params.apply(&scenario.colony)?;
    args.params.note_unused_plus(&[args.algorithm]);
    opts.replan_every_s = (!args.no_replan).then_some(args.replan_every);
    opts.horizon_s = args.horizon;
    if args.replan_iterations == Some(0) {
        bail!("--replan-iterations 0: a replan needs at least one iteration");
    }
    opts.replan_iterations = args.replan_iterations;
    if args.runs == 0 {
        bail!("--runs 0: fly at least one run");
    }
    if args.runs > 1 || !args.algorithms.is_empty() {
        return run_many(args, &scenario, &opts);
    }
    let flight = fly::fly(&scenario, &opts)?;

    if let Some(path) = &args.log {
        // With the scenario's [geo], the WGS84 position too (the exports' conversion).
        let geo = iaca::export::PathExport::geo_of(&scenario, None).ok();
        let mut text = String::from("t_s,x_km,y_km,z_km,heading_deg");
        if geo.is_some() {
            text.push_str(",lat_deg,lon_deg,alt_amsl_m");
        }
        for r in flight.log(1.0) {
            let _ = write!(
                text,
                "\n{:.3},{:.6},{:.6},{:.6},{:.3}",
                r.t_s, r.x_km, r.y_km, r.z_km, r.heading_deg
            );
            if let Some(g) = &geo {
                let q = g.to_geo([r.x_km, r.y_km, r.z_km]);
                let _ = write!(
                    text,
                    ",{:.9},{:.9},{:.3}",
                    q.lat_deg, q.lon_deg, q.alt_amsl_m
                );
            }
        }
        write_output(path, &text)?;
    }
    if let Some(path) = &args.json {
        let record = FlightRecord {
            scenario: args.scenario.display().to_string(),
            algorithm: args.algorithm.to_string(),
            seed: args.seed,
            replan_every_s: opts.replan_every_s,
            horizon_s: opts.horizon_s,
            flight: &flight,
        };
        write_output(path, &serde_json::to_string_pretty(&record)?)?;
    }
    let quiet = args.json.as_ref().is_some_and(|p| p.as_os_str() == "-");
    if !quiet {
        let (m, s) = ((flight.duration_s / 60.0).floor(), flight.duration_s % 60.0);
        println!(
            "flight     {}: {:.2} km 3D in {m:.0} min {s:04.1} s, {} replan{}",
            if flight.reached_goal {
                "reached the goal"
            } else {
                "did not reach the goal"
            },
            flight.length_km,
            flight.replans.len().saturating_sub(1),
            if flight.replans.len() == 2 { "" } else { "s" }
        );
        for r in &flight.replans {
            println!(
                "replan     t = {:.0} s: {} ({:.1} ms, {:.2} km to go){}",
                r.t_s,
                r.reason,
                r.ms,
                r.remaining_km,
                r.kept
                    .as_ref()
                    .map(|k| format!(": {k}"))
                    .unwrap_or_default()
            );
        }
        for i in &flight.intrusions {
            println!(
                "intrusion  wind shear {} from {:.0} s to {:.0} s, {:.0} m inside",
                i.threat + 1,
                i.from_s,
                i.to_s,
                i.depth_km * 1000.0
            );
        }
    }
    if !flight.reached_goal {
        bail!(
            "the flight did not reach the goal: {}",
            flight.reason.as_deref().unwrap_or("unknown")
        );
    }
    if let Some(i) = flight.intrusions.first() {
        bail!(
            "the flight entered wind shear {} at {:.0} s ({} intrusion{} in all)",
            i.threat + 1,
            i.from_s,
            flight.intrusions.len(),
            if flight.intrusions.len() == 1 {
                ""
            } else {
                "s"
            }
        );
    }
    Ok(ExitCode::SUCCESS)
}
