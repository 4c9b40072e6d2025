//! `iaca compare`: the paper's Monte-Carlo experiment and its Table 1.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context as _, Result};
use clap::Args;
use iaca::stats::{
    self, AlgorithmStats, PairedGain, ResultRecord, RunSummary, Statistic, percent_longer,
};
use iaca::{Algorithm, Variant};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use super::{ExactBudget, Output, ParamOverrides, apply_set, load_scenario};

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
    /// Write one CSV row per run to this file (`-` for stdout): `seed, algorithm,
    /// found, length_km, last_km, ms`, so that every statistic can be recomputed.
    #[arg(long, value_name = "FILE.csv")]
    per_run: Option<PathBuf>,
    /// Which length of each run counts (two readings: the paper does not say): `best`,
    /// the best path so far, or `last`, the best path of the final iteration (a run
    /// whose final iteration has no successful ant counts as not found).
    #[arg(long, default_value_t = Statistic::Best)]
    statistic: Statistic,
    /// Set any numeric key of [aircraft], [colony] or [space] (not grid), named by
    /// its path in the file: `--set aircraft.max_turn_deg=60` (repeatable; validated
    /// as the file is; the colony flags apply after it).
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    set: Vec<String>,
    #[command(flatten)]
    params: ParamOverrides,
    #[command(flatten)]
    budget: ExactBudget,
    #[command(flatten)]
    memory: crate::memory::MemoryArgs,
}

#[derive(Serialize)]
struct CompareJson<'a> {
    scenario: &'a str,
    runs: u32,
    seed: u64,
    statistic: Statistic,
    results: Vec<ResultRecord>,
    /// Every pair of algorithms, seed by seed.
    paired: Vec<PairedGain>,
}

/// The per-run CSV: a header, then one row per run of each algorithm, in the order
/// run: `seed, algorithm, found, length_km, last_km, ms` (`length_km` the best path
/// so far, `last_km` the final iteration's; empty where there is none).
pub fn per_run_csv(seed: u64, runs: &[(Algorithm, Vec<RunSummary>)], prefix: &str) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for (a, rs) in runs {
        for (k, r) in rs.iter().enumerate() {
            let _ = writeln!(
                s,
                "{prefix}{},{},{},{},{},{}",
                seed.wrapping_add(k as u64),
                a.name(),
                u8::from(r.best_km.is_some()),
                opt(r.best_km),
                opt(r.last_km),
                r.elapsed_s * 1e3
            );
        }
    }
    s
}

/// The per-run CSV's header.
pub const PER_RUN_HEADER: &str = "seed,algorithm,found,length_km,last_km,ms";

pub fn run(args: &CompareArgs) -> Result<ExitCode> {
    super::check_seeds(args.seed, u64::from(args.runs), "runs")?;
    let outputs: Vec<(&str, &std::path::Path)> =
        [("--json", &args.json), ("--per-run", &args.per_run)]
            .into_iter()
            .filter_map(|(n, p)| p.as_deref().map(|p| (n, p)))
            .collect();
    if !outputs.is_empty() {
        super::check_distinct_outputs(&[("the scenario", &args.scenario)], &outputs)?;
    }
    let mut scenario = load_scenario(&args.scenario)?;
    apply_set(&mut scenario, &args.set)?;
    // Opened now: an output that cannot be written fails before the runs.
    let [json_out, per_run_out] =
        Output::open_all([args.json.as_deref(), args.per_run.as_deref()])?;
    let params = args.params.apply(&scenario.colony)?;
    args.params.note_unused_plus(&args.algorithms);
    scenario.colony = params.clone();
    // Checked before the world is built: a job that cannot fit is refused at once.
    let threads = args.memory.fit_one_world(
        &scenario,
        &args.algorithms,
        crate::memory::wanted_threads(args.threads),
    )?;
    let world = Arc::new(
        scenario
            .world()
            .context("the scenario after the command-line settings")?,
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting the worker threads")?;

    let total = u64::from(args.runs) * args.algorithms.len() as u64;
    let bar = ProgressBar::new(total).with_style(
        ProgressStyle::with_template("{msg:>12} [{bar:40}] {pos}/{len} runs, {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let budget = args.budget.budget();
    let t0 = Instant::now();
    let mut table: Vec<AlgorithmStats> = Vec::new();
    let mut all_runs: Vec<(Algorithm, Vec<RunSummary>)> = Vec::new();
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
        table.push(stats::summarize_with(alg, &runs, args.statistic));
        all_runs.push((alg, runs.iter().map(RunSummary::of).collect()));
    }
    bar.finish_and_clear();
    let wall_s = t0.elapsed().as_secs_f64();
    let paired = stats::all_paired(
        &all_runs
            .iter()
            .map(|(a, r)| (*a, r.as_slice()))
            .collect::<Vec<_>>(),
        args.statistic,
    );
    let mut quiet = false;
    if let Some(out) = per_run_out {
        quiet |= matches!(out, Output::Stdout);
        out.write(
            format!(
                "{PER_RUN_HEADER}\n{}",
                per_run_csv(args.seed, &all_runs, "")
            )
            .trim_end(),
        )?;
    }

    if let Some(out) = json_out {
        let to_stdout = matches!(out, Output::Stdout);
        let json = CompareJson {
            scenario: &scenario.name,
            runs: args.runs,
            seed: args.seed,
            statistic: args.statistic,
            results: table.iter().map(ResultRecord::new).collect(),
            paired: paired.clone(),
        };
        out.write(&serde_json::to_string_pretty(&json)?)?;
        quiet |= to_stdout;
    }
    if quiet {
        return Ok(ExitCode::SUCCESS);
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
    out!(
        "{}",
        format_table(
            &crate::shown(&scenario.name),
            args,
            &params,
            &table,
            optimum_km,
            wall_s,
            threads
        )
    );
    out!("{}", format_paired(&paired));
    if optimum_unknown {
        outln!(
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
        "Table 1 on \"{name}\": {} runs per algorithm, seeds {}..={}, {} iterations × {} ants{}",
        args.runs,
        args.seed,
        iaca::stats::last_seed(args.seed, args.runs),
        params.iterations,
        params.ants,
        if args.statistic == Statistic::Last {
            ", lengths of each run's final iteration"
        } else {
            ""
        }
    );
    let _ = writeln!(
        s,
        "{:<12} {:>9} {:>10} {:>8} {:>8} {:>10} {:>10} {:>12} {:>14}",
        "algorithm",
        "success",
        "mean km",
        "± 95 %",
        "sd km",
        "max km",
        "min km",
        "ms per run",
        "mean vs opt."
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
            "{:<12} {:>9} {:>10} {:>8} {:>8} {:>10} {:>10} {:>12.3} {:>14}",
            t.algorithm.name(),
            success,
            km(t.mean_km),
            km(t.mean_ci95_km),
            km(t.sd_km),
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

/// The paired gains under the table.
fn format_paired(paired: &[PairedGain]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    if !paired.is_empty() {
        let _ = writeln!(
            s,
            "paired, seed by seed over the seeds where both found a path: how much shorter \
             the second is (95 % interval)"
        );
    }
    for p in paired {
        let _ = writeln!(s, "  {p}");
    }
    s
}
