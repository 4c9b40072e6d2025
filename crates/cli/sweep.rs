//! `iaca sweep`: compare's experiment at every point of a grid of parameter values.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::{Context as _, Result, bail};
use clap::Args;
use iaca::Algorithm;
use iaca::stats::Statistic;
use iaca::sweep::{Experiment, Shard, SweepResult, Vary};
use indicatif::{ProgressBar, ProgressStyle};

use super::{ExactBudget, Output, load_scenario};

/// Arguments of `iaca sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// A key and its values, `KEY=v1,v2,...` or `KEY=START:STOP:COUNT` (COUNT evenly
    /// spaced values, both ends included); once or twice (the grid of all combinations).
    /// KEY is any numeric key of [aircraft], [colony] or [space] but grid, by its path:
    /// `colony.alpha`, `aircraft.max_turn_deg`, `space.ceiling_km`.
    #[arg(
        long,
        value_name = "KEY=LIST",
        required = true,
        allow_hyphen_values = true
    )]
    vary: Vec<String>,
    /// Comma-separated algorithms.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "former-iaca,iaca,aca,optimal"
    )]
    algorithms: Vec<Algorithm>,
    /// Runs per point and algorithm; run k uses seed `seed + k`.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    runs: u32,
    /// Seed of run 0.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Which length of each run counts: `best` (the best so far) or `last` (the best of
    /// the final iteration; none there counts as not found).
    #[arg(long, default_value_t = Statistic::Best)]
    statistic: Statistic,
    /// Worker threads, 1 to 256 (default: all cores). Results do not depend on it.
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=256))]
    threads: Option<usize>,
    /// Write the results as JSON to this file (`-` for stdout).
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write the results as CSV to this file (`-` for stdout).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write one CSV row per run to this file (`-` for stdout): the varied keys, then
    /// `seed, algorithm, found, length_km, last_km, ms`.
    #[arg(long, value_name = "FILE.csv")]
    per_run: Option<PathBuf>,
    /// Run only the points p with p mod N = K − 1 (join the shards with `iaca merge`).
    #[arg(long, value_name = "K/N", value_parser = parse_shard, allow_hyphen_values = true)]
    shard: Option<Shard>,
    #[command(flatten)]
    budget: ExactBudget,
    #[command(flatten)]
    memory: crate::memory::MemoryArgs,
}

fn parse_shard(s: &str) -> Result<Shard, String> {
    s.parse()
        .map_err(|e: iaca::sweep::SweepError| e.to_string())
}

pub fn run(args: &SweepArgs) -> Result<ExitCode> {
    super::check_seeds(args.seed, u64::from(args.runs), "runs")?;
    let outputs: Vec<(&str, &std::path::Path)> = [
        ("--json", &args.json),
        ("--csv", &args.csv),
        ("--per-run", &args.per_run),
    ]
    .into_iter()
    .filter_map(|(f, p)| Some((f, p.as_deref()?)))
    .collect();
    super::check_distinct_outputs(&[("the scenario", &args.scenario)], &outputs)?;
    let scenario = load_scenario(&args.scenario)?;
    if args.vary.len() > 2 {
        bail!(
            "--vary is given {} times; a sweep varies one or two keys",
            args.vary.len()
        );
    }
    let vary = args
        .vary
        .iter()
        .map(|s| Vary::parse(s).with_context(|| format!("--vary {s}")))
        .collect::<Result<Vec<_>>>()?;
    let experiment = Experiment {
        scenario,
        vary,
        algorithms: args.algorithms.clone(),
        runs: args.runs,
        seed: args.seed,
        statistic: args.statistic,
        budget: args.budget.budget(),
        shard: args.shard,
    };
    let mut prepared = experiment.prepare()?;
    // As many worlds alive as threads, else one at a time; then as many threads as fit.
    let wanted = crate::memory::wanted_threads(args.threads);
    let limit = args.memory.limit()?;
    prepared.set_worlds_at_once(wanted.min(prepared.world_count()));
    if !crate::memory::fits(&prepared.memory_estimate(), wanted, limit.as_ref()) {
        prepared.set_worlds_at_once(1);
    }
    let threads = crate::memory::fit_threads(
        &prepared.memory_estimate(),
        wanted,
        limit.as_ref(),
        &crate::memory::job_name(&experiment.scenario, &args.algorithms),
    )?;
    // Every output is opened now: one that cannot be written fails before the runs.
    let [json_out, csv_out, per_run_out] = Output::open_all([
        args.json.as_deref(),
        args.csv.as_deref(),
        args.per_run.as_deref(),
    ])?;

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting the worker threads")?;

    // Ctrl+C: no new run starts; what has finished is written, exit status 130.
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst))
            .context("installing the Ctrl+C handler")?;
    }
    let total = prepared.total_runs();
    eprintln!(
        "sweep: {} point(s){} × {} algorithm(s) × {} run(s) = {total} runs, {} world(s){}, {} thread(s)",
        prepared.shard_points(),
        args.shard
            .map(|s| format!(" of {} (shard {s})", prepared.grid_points()))
            .unwrap_or_default(),
        args.algorithms.len(),
        args.runs,
        prepared.world_count(),
        if prepared.worlds_at_once() < prepared.world_count() {
            format!(" ({} at a time)", prepared.worlds_at_once())
        } else {
            String::new()
        },
        pool.current_num_threads()
    );
    let bar = ProgressBar::new(total).with_style(
        ProgressStyle::with_template("sweep [{bar:40}] {pos}/{len} runs, {elapsed}, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let t0 = Instant::now();
    let result = pool.install(|| prepared.run(&|n| bar.inc(n), &stop))?;
    bar.finish_and_clear();
    let wall_s = t0.elapsed().as_secs_f64();
    let interrupted = stop.load(Ordering::SeqCst);

    let mut to_stdout = false;
    if let Some(out) = json_out {
        to_stdout |= matches!(out, Output::Stdout);
        out.write(&serde_json::to_string_pretty(&result)?)?;
    }
    if let Some(out) = csv_out {
        to_stdout |= matches!(out, Output::Stdout);
        out.write(result.to_csv().trim_end())?;
    }
    if let Some(out) = per_run_out {
        to_stdout |= matches!(out, Output::Stdout);
        out.write(per_run_csv(&result, &args.algorithms).trim_end())?;
    }
    if !to_stdout {
        out!("{}", format_table(&result));
        outln!(
            "wall time {wall_s:.3} s on {} thread(s){}",
            pool.current_num_threads(),
            if result.complete {
                ""
            } else {
                " (interrupted: incomplete)"
            }
        );
    }
    if interrupted {
        eprintln!(
            "sweep: interrupted; {} point(s) finished, written with \"complete\": false",
            result.points.len()
        );
        return Ok(ExitCode::from(130));
    }
    Ok(ExitCode::SUCCESS)
}

/// The per-run CSV of a sweep: the varied keys, then `compare --per-run`'s columns.
fn per_run_csv(r: &SweepResult, algorithms: &[Algorithm]) -> String {
    let mut s = String::new();
    for v in &r.vary {
        s.push_str(&v.key);
        s.push(',');
    }
    s.push_str(crate::compare::PER_RUN_HEADER);
    s.push('\n');
    for p in &r.points {
        let prefix: String = r
            .vary
            .iter()
            .map(|v| {
                format!(
                    "{},",
                    p.set.get(&v.key).map(f64::to_string).unwrap_or_default()
                )
            })
            .collect();
        let runs: Vec<(Algorithm, Vec<iaca::stats::RunSummary>)> = algorithms
            .iter()
            .copied()
            .zip(p.runs.iter().cloned())
            .collect();
        s.push_str(&crate::compare::per_run_csv(r.seed, &runs, &prefix));
    }
    s
}

fn format_table(r: &SweepResult) -> String {
    use std::fmt::Write as _;
    let km = |v: Option<f64>| v.map_or_else(|| "—".to_owned(), |v| format!("{v:.2}"));
    let mut s = String::new();
    let _ = writeln!(
        s,
        "sweep on \"{}\": {} runs per point and algorithm, seeds {}..={}, statistic {}",
        crate::shown(&r.scenario),
        r.runs,
        r.seed,
        iaca::stats::last_seed(r.seed, r.runs),
        r.statistic
    );
    for v in &r.vary {
        let _ = write!(s, "{:>22} ", v.key);
    }
    let _ = writeln!(
        s,
        "{:<12} {:>9} {:>10} {:>8} {:>10} {:>10} {:>8}",
        "algorithm", "success", "mean km", "± 95 %", "max km", "min km", "ants %"
    );
    for p in &r.points {
        for x in &p.results {
            for v in &r.vary {
                let _ = write!(
                    s,
                    "{:>22} ",
                    p.set.get(&v.key).map(f64::to_string).unwrap_or_default()
                );
            }
            let _ = writeln!(
                s,
                "{:<12} {:>9} {:>10} {:>8} {:>10} {:>10} {:>8}",
                x.algorithm,
                format!("{}/{}", x.found, r.runs),
                km(x.mean_km),
                km(x.mean_ci95_km),
                km(x.max_km),
                km(x.min_km),
                x.ants_reached_pct
                    .map_or_else(|| "—".to_owned(), |v| format!("{v:.1}"))
            );
        }
    }
    s
}
