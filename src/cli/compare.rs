//! `iaca compare`: the paper's Monte-Carlo experiment and its Table 1.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context as _, Result};
use clap::Args;
use iaca::stats::{self, AlgorithmStats, percent_longer};
use iaca::{Algorithm, Variant, World};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use super::{ExactBudget, ParamOverrides, load_scenario, write_output};

/// Arguments of `iaca compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Runs per algorithm; run k uses seed `seed + k`.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    runs: u32,
    /// Comma-separated algorithms.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "former-iaca,iaca,aca,optimal"
    )]
    algorithms: Vec<Algorithm>,
    /// Seed of run 0.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Worker threads, 1 to 256 (default: all cores). Results do not depend on it.
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=256))]
    threads: Option<usize>,
    /// Write the statistics as JSON to this file (`-` for stdout).
    #[arg(long)]
    json: Option<PathBuf>,
    #[command(flatten)]
    params: ParamOverrides,
    #[command(flatten)]
    budget: ExactBudget,
}

#[derive(Serialize)]
struct CompareJson<'a> {
    scenario: &'a str,
    runs: u32,
    seed: u64,
    results: Vec<ResultJson>,
}

#[derive(Serialize)]
struct ResultJson {
    algorithm: &'static str,
    found: u32,
    /// `optimal` only: `"optimal"`, `"no-path"` or `"unknown"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    optimum_status: Option<&'static str>,
    mean_km: Option<f64>,
    max_km: Option<f64>,
    min_km: Option<f64>,
    mean_ms: f64,
}

pub fn run(args: &CompareArgs) -> Result<ExitCode> {
    let scenario = load_scenario(&args.scenario)?;
    let params = args.params.apply(&scenario.colony)?;
    let world = Arc::new(World::new(&scenario)?);
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        pool = pool.num_threads(n);
    }
    let pool = pool.build().context("starting the worker threads")?;

    let total = u64::from(args.runs) * args.algorithms.len() as u64;
    let bar = ProgressBar::new(total).with_style(
        ProgressStyle::with_template("{msg:>12} [{bar:40}] {pos}/{len} runs, {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let budget = args.budget.budget();
    let t0 = Instant::now();
    let mut table: Vec<AlgorithmStats> = Vec::new();
    for &alg in &args.algorithms {
        bar.set_message(alg.name());
        let runs = if alg == Algorithm::Optimal {
            // Deterministic: one search stands for every run.
            let one = iaca::plan_with(&world, alg, &params, args.seed, None, &budget)?;
            bar.inc(u64::from(args.runs));
            vec![one; args.runs as usize]
        } else {
            pool.install(|| {
                stats::monte_carlo(&world, alg, &params, args.runs, args.seed, &|| bar.inc(1))
            })?
        };
        table.push(stats::summarize(alg, &runs));
    }
    bar.finish_and_clear();
    let wall_s = t0.elapsed().as_secs_f64();

    if let Some(path) = &args.json {
        let json = CompareJson {
            scenario: &scenario.name,
            runs: args.runs,
            seed: args.seed,
            results: table
                .iter()
                .map(|s| ResultJson {
                    algorithm: s.algorithm.name(),
                    found: s.found,
                    optimum_status: (s.algorithm == Algorithm::Optimal).then_some(
                        if s.unknown > 0 {
                            "unknown"
                        } else if s.found > 0 {
                            "optimal"
                        } else {
                            "no-path"
                        },
                    ),
                    mean_km: s.mean_km,
                    max_km: s.max_km,
                    min_km: s.min_km,
                    mean_ms: s.mean_ms,
                })
                .collect(),
        };
        write_output(path, &serde_json::to_string_pretty(&json)?)?;
        if path.as_os_str() == "-" {
            return Ok(ExitCode::SUCCESS);
        }
    }
    // The gap column always refers to the exact optimum, computed here if it was not compared.
    let (optimum_km, optimum_unknown) =
        match table.iter().find(|t| t.algorithm == Algorithm::Optimal) {
            Some(t) => (t.min_km, t.unknown > 0),
            None => {
                let answer = iaca::optimal::shortest_path_with(&world, &budget);
                (answer.length_km(), answer.found().is_none())
            }
        };
    let threads = pool.current_num_threads();
    print!(
        "{}",
        format_table(
            &scenario.name,
            args,
            &params,
            &table,
            optimum_km,
            wall_s,
            threads
        )
    );
    if optimum_unknown {
        println!(
            "optimum    unknown: the exact search's budget ran out before it proved an answer, \
             so the gap column is blank"
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn km(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_owned(), |v| format!("{v:.2}"))
}

fn format_table(
    name: &str,
    args: &CompareArgs,
    params: &iaca::ColonyParams,
    table: &[AlgorithmStats],
    opt: Option<f64>,
    wall_s: f64,
    threads: usize,
) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Table 1 on \"{name}\": {} runs per algorithm, seeds {}..={}, {} iterations × {} ants",
        args.runs,
        args.seed,
        args.seed + u64::from(args.runs) - 1,
        params.iterations,
        params.ants
    );
    let _ = writeln!(
        s,
        "{:<12} {:>9} {:>10} {:>10} {:>10} {:>12} {:>14}",
        "algorithm", "success", "mean km", "max km", "min km", "ms per run", "mean vs opt."
    );
    for t in table {
        let gap = match (t.mean_km, opt) {
            (Some(m), Some(o)) => {
                // Means of identical lengths can differ from the optimum in the last bit.
                let g = percent_longer(m, o);
                format!("{:+.2} %", if g.abs() < 5e-3 { 0.0 } else { g })
            }
            _ => "—".into(),
        };
        let success = if t.unknown > 0 {
            "unknown".to_owned()
        } else {
            format!("{:>5}/{:<3}", t.found, t.runs)
        };
        let _ = writeln!(
            s,
            "{:<12} {:>9} {:>10} {:>10} {:>10} {:>12.3} {:>14}",
            t.algorithm.name(),
            success,
            km(t.mean_km),
            km(t.max_km),
            km(t.min_km),
            t.mean_ms,
            gap
        );
    }
    let get = |v| table.iter().find(|t| t.algorithm == Algorithm::Colony(v));
    if let (Some(ours), Some(former)) = (get(Variant::Iaca), get(Variant::FormerIaca)) {
        let pct = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => format!("{:.2} %", (b - a) / b * 100.0),
            _ => "—".into(),
        };
        let _ = writeln!(
            s,
            "iaca shorter than former-iaca by: mean {}, max {}, min {}   (paper: 5.39 %, 4.99 %, 6.70 %)",
            pct(ours.mean_km, former.mean_km),
            pct(ours.max_km, former.max_km),
            pct(ours.min_km, former.min_km)
        );
    }
    let _ = writeln!(s, "wall time {:.3} s on {threads} thread(s)", wall_s);
    s
}
