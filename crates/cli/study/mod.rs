//! `iaca study`: the reproduction study (`docs/reproduction.md`) and the iaca-plus
//! study (`docs/model.md`). Argument parsing, progress and writing only; what they
//! compute is in the engine ([`iaca::study`]).
//!
//! * `iaca study layouts DIR` writes the seeded random threat layouts the
//!   sweeps run on ([`iaca::study::layouts`]); `iaca study layouts --plus DIR`
//!   writes the iaca-plus layouts of `scenarios/plus/`
//!   ([`iaca::study::plus_layouts`]).
//! * `iaca study report DATA_DIR --out DOCS` reads the `iaca sweep --json` files
//!   in `DATA_DIR` ([`iaca::study::data`]), has the engine run its pheromone trace
//!   and the exact optimum of every scenario and turn limit
//!   ([`iaca::study::analysis`]), and writes `DOCS/reproduction.md` with its
//!   figures in `DOCS/figures/`.
//! * `iaca study ablation` prints the iaca-plus ablation table
//!   ([`iaca::study::ablation`]).
//!
//! `docs/reproduce.sh` runs every sweep and then `layouts` and `report`.

mod ablation;
pub(crate) mod figures;
mod report;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context as _, Result, bail};
use clap::{Args, Subcommand};
use iaca::Scenario;
use iaca::study::analysis::Analysis;
use iaca::study::data::StudyData;
use iaca::study::plus_layouts::{self, Kind};

use super::load_scenario;

/// Arguments of `iaca study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    #[command(subcommand)]
    command: StudyCommand,
}

#[derive(Debug, Subcommand)]
enum StudyCommand {
    /// Write seeded random threat layouts (8 peaks, 8 cylinders) as scenario files,
    /// or with `--plus` the iaca-plus layouts of `scenarios/plus/`.
    Layouts(LayoutsArgs),
    /// Render the study (markdown and PNG figures) from `iaca sweep --json` files.
    Report(ReportArgs),
    /// Print the iaca-plus ablation table: each improvement alone, all, all but each.
    Ablation(ablation::AblationArgs),
}

/// Arguments of `iaca study layouts`.
#[derive(Debug, Args)]
struct LayoutsArgs {
    /// Folder to write into (created if missing): `random-<seed>.toml`, or with
    /// `--plus` `plus-<kind>-<grid>.toml`.
    out: PathBuf,
    /// Write the iaca-plus layouts instead: scatter, passages and slalom, each on
    /// every grid of `--grids` with the same threats.
    #[arg(long)]
    plus: bool,
    /// Layouts to write (random layouts).
    #[arg(long, default_value_t = 8, conflicts_with = "plus",
          value_parser = clap::value_parser!(u64).range(1..=1000))]
    count: u64,
    /// Seed of the first layout; layout k uses `seed + k` [default: 1; with `--plus`
    /// 11, so scatter 11, passages 12, slalom 13: the shipped files].
    #[arg(long)]
    seed: Option<u64>,
    /// The scenario whose space, mission, aircraft and colony the random layouts keep.
    #[arg(long, default_value = "scenarios/paper.toml", conflicts_with = "plus")]
    base: PathBuf,
    /// Grids of the iaca-plus layouts, nodes per side (2 to 4000; with `--plus`).
    #[arg(long, value_delimiter = ',', default_values_t = plus_layouts::GRIDS, requires = "plus",
          value_parser = clap::value_parser!(u32).range(2..=i64::from(iaca::scenario::MAX_GRID_SIDE)))]
    grids: Vec<u32>,
}

/// Arguments of `iaca study report`.
#[derive(Debug, Args)]
struct ReportArgs {
    /// Folder of `iaca sweep --json` files (and `layouts/` with their scenarios).
    data: PathBuf,
    /// Folder to write `reproduction.md` and `figures/*.png` into.
    #[arg(long, default_value = "docs")]
    out: PathBuf,
    /// The base scenario (Table 1, the sensitivity sweeps and the pheromone trace).
    #[arg(long, default_value = "scenarios/paper.toml")]
    base: PathBuf,
    /// Runs per algorithm and turn limit of the pheromone trace (seeds 1..=N).
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    trace_runs: u32,
    /// Wall time of the sweeps in seconds, to state in the document (0 to 10⁷).
    #[arg(long, value_parser = parse_seconds)]
    sweep_seconds: Option<f64>,
    /// Blocks of 100 runs per algorithm and turn limit for the paper's protocol
    /// (seeds 1..=100·N; 0 leaves the section out).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(0..=1000))]
    protocol_blocks: u32,
}

pub fn run(args: &StudyArgs) -> Result<ExitCode> {
    match &args.command {
        StudyCommand::Layouts(a) if a.plus => plus(a),
        StudyCommand::Layouts(a) => layouts(a),
        StudyCommand::Report(a) => {
            let base = load_scenario(&a.base)?;
            let opts = report::Options {
                trace_runs: a.trace_runs,
                sweep_seconds: a.sweep_seconds,
                base_path: a.base.display().to_string(),
                protocol_blocks: a.protocol_blocks,
            };
            let written = render(&a.data, &a.out, &base, &opts)?;
            for p in written {
                outln!("wrote {}", p.display());
            }
            Ok(ExitCode::SUCCESS)
        }
        StudyCommand::Ablation(a) => ablation::run(a),
    }
}

/// The study's document from the sweeps in `data_dir`: load them, have the engine
/// compute the rest, write `out/reproduction.md` and `out/figures/*.png`.
/// Returns the paths written.
pub fn render(
    data_dir: &Path,
    out: &Path,
    base: &Scenario,
    opts: &report::Options,
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let data = StudyData::load(data_dir, &base.name)?;
    let analysis = Analysis::run(&data, data_dir, base, opts.trace_runs)?
        .with_protocol(base, opts.protocol_blocks)?;
    report::write(&data, &analysis, out, base, opts)
}

fn layouts(a: &LayoutsArgs) -> Result<ExitCode> {
    use iaca::study::layouts::{random_layout, to_file_text};
    let first = a.seed.unwrap_or(1);
    crate::check_seeds(first, a.count, "layouts")?;
    let base = load_scenario(&a.base)?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    for k in 0..a.count {
        let seed = first.wrapping_add(k);
        let Some((s, draws)) = random_layout(&base, seed) else {
            bail!(
                "seed {seed}: no acceptable layout in {} draws",
                iaca::study::layouts::MAX_DRAWS
            );
        };
        let path = a.out.join(format!("{}.toml", s.name));
        std::fs::write(&path, to_file_text(&s, seed, draws))
            .with_context(|| format!("writing {}", path.display()))?;
        outln!("wrote {} (draw {draws})", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// `iaca study layouts --plus`: every kind on every grid, each file checked as a
/// scenario file is before any is written.
fn plus(a: &LayoutsArgs) -> Result<ExitCode> {
    let first = a.seed.unwrap_or(plus_layouts::FIRST_SEED);
    crate::check_seeds(first, Kind::ALL.len() as u64, "layouts")?;
    // The header names the command, with the flags that differ from the defaults.
    let mut command = format!("`iaca study layouts --plus {}", a.out.display());
    if first != plus_layouts::FIRST_SEED {
        command += &format!(" --seed {first}");
    }
    if a.grids != plus_layouts::GRIDS {
        let grids: Vec<String> = a.grids.iter().map(u32::to_string).collect();
        command += &format!(" --grids {}", grids.join(","));
    }
    command.push('`');
    let mut files = Vec::new();
    for (k, kind) in Kind::ALL.into_iter().enumerate() {
        let layout = plus_layouts::generate(kind, first + k as u64);
        for &grid in &a.grids {
            let name = format!("{}.toml", layout.name(grid));
            let text = layout.file_text(grid, &command);
            Scenario::from_toml_str(&text, &name)
                .with_context(|| format!("the layout {name} (seed {})", first + k as u64))?;
            files.push((a.out.join(name), text));
        }
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    for (path, text) in files {
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
        outln!("wrote {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// `--sweep-seconds`: a finite number of seconds in [0, 10⁷] (about 116 days).
fn parse_seconds(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|e| format!("`{s}` is not a number: {e}"))?;
    if v.is_finite() && (0.0..=1.0e7).contains(&v) {
        Ok(v)
    } else {
        Err(format!("`{s}`: must be in [0, 10000000] s"))
    }
}
