//! The study's document, written from computed results: Table 1 at several turn
//! limits, the conventional ACA, the pheromone analysis, the sensitivity to w, Q
//! and α, the random layouts and the verdict, as markdown with PNG figures. The
//! numbers come from the sweep files ([`StudyData`]) and the engine's
//! [`Analysis`]; nothing here runs a colony or a search. One file per section.

mod layouts;
mod pheromone;
mod protocol;
mod sensitivity;
mod table1;
#[cfg(test)]
mod tests;
mod verdict;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result, bail};
use iaca::Scenario;
use iaca::study::analysis::Analysis;
use iaca::study::data::{StudyData, SweepFile};

use super::figures::{self, BLUE, Figure, GREEN, ORANGE, PURPLE, VERMILION};

/// Settings of [`write`].
#[derive(Debug, Clone)]
pub struct Options {
    /// Runs per variant and turn limit of the pheromone trace.
    pub trace_runs: u32,
    /// Wall time of the sweeps, to state.
    pub sweep_seconds: Option<f64>,
    /// How the base scenario's file is named in the text.
    pub base_path: String,
    /// Blocks of 100 runs of the paper's protocol (0: the section is left out).
    pub protocol_blocks: u32,
}

/// Write `out/reproduction.md` and `out/figures/*.png` from the sweeps `data` and
/// what was computed from them, `analysis`. Returns the paths written.
///
/// All or nothing: everything is drawn into a staging folder inside `out` first,
/// and moved into place only once all of it is there and no target is in the way
/// (a folder where a file goes), so a failure leaves the previous report whole.
pub fn write(
    data: &StudyData,
    analysis: &Analysis,
    out: &Path,
    base: &Scenario,
    opts: &Options,
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let stage = out.join(format!(".report-{}.tmp", std::process::id()));
    let staged = write_into(data, analysis, &stage, base, opts).and_then(|names| {
        for name in &names {
            let target = out.join(name);
            if target.is_dir() {
                bail!(
                    "{} is a folder: the report cannot write its file there",
                    target.display()
                );
            }
        }
        Ok(names)
    });
    let moved = staged.and_then(|names| {
        std::fs::create_dir_all(out.join("figures"))
            .with_context(|| format!("creating {}", out.join("figures").display()))?;
        names
            .iter()
            .map(|name| {
                let target = out.join(name);
                std::fs::rename(stage.join(name), &target)
                    .with_context(|| format!("writing {}", target.display()))?;
                Ok(target)
            })
            .collect::<Result<Vec<_>>>()
    });
    let _ = std::fs::remove_dir_all(&stage);
    moved
}

/// [`write`]'s work, into the folder `out`; returns the files' paths relative to it.
fn write_into(
    data: &StudyData,
    analysis: &Analysis,
    out: &Path,
    base: &Scenario,
    opts: &Options,
) -> Result<Vec<PathBuf>> {
    let fig_dir = out.join("figures");
    std::fs::create_dir_all(&fig_dir).with_context(|| format!("creating {}", fig_dir.display()))?;
    let Analysis {
        stats,
        turns,
        optima,
        traces,
        layout_optima,
        bound_km,
        protocol,
    } = analysis;
    let mut written = Vec::new();
    let mut md = String::new();
    intro(&mut md, data, base, opts);
    table1::table1_section(&mut md, data, stats, turns, optima);
    written.push(figure(
        &fig_dir,
        "table1.png",
        table1::table1_figure(data, stats, turns, optima),
    )?);
    table1::aca_section(&mut md, data, stats, turns);
    if let Some(p) = protocol {
        protocol::protocol_section(&mut md, p);
        written.push(figure(
            &fig_dir,
            "protocol.png",
            protocol::protocol_figure(p),
        )?);
        written.push(figure(
            &fig_dir,
            "figures_1_2.png",
            protocol::figures_1_2(p, base),
        )?);
    }
    pheromone::pheromone_section(&mut md, data, turns, traces, &base.colony, opts);
    written.push(figure(
        &fig_dir,
        "deposit.png",
        pheromone::deposit_figure(&base.colony, traces),
    )?);
    for &t in turns {
        let name = format!("pheromone_{}.png", fmt_turn(t));
        written.push(figure(&fig_dir, &name, pheromone::trace_figure(traces, t))?);
    }
    if !data.sensitivity.is_empty() {
        sensitivity::sensitivity_section(&mut md, data, stats, turns, &base.colony);
        written.push(figure(
            &fig_dir,
            "sensitivity.png",
            sensitivity::sensitivity_figure(data, stats, turns),
        )?);
    }
    if !data.layouts.is_empty()
        && let Some(bound) = *bound_km
    {
        layouts::layouts_section(&mut md, data, stats, turns, optima, layout_optima, bound);
        written.push(figure(
            &fig_dir,
            "layouts.png",
            layouts::layouts_figure(data, stats, turns),
        )?);
    }
    verdict::verdict_section(&mut md, data, stats, turns, traces, &base.colony);
    verdict::open_section(&mut md, data, stats, turns);
    if !data.unused.is_empty() {
        let _ = writeln!(md, "\nFiles in the data folder that no section uses:");
        for p in &data.unused {
            let _ = writeln!(md, "- `{}`", p.display());
        }
    }
    let md_path = out.join("reproduction.md");
    std::fs::write(&md_path, md).with_context(|| format!("writing {}", md_path.display()))?;
    written.insert(0, md_path);
    Ok(written
        .into_iter()
        .map(|p| p.strip_prefix(out).map(Path::to_path_buf).unwrap_or(p))
        .collect())
}

fn figure(dir: &Path, name: &str, fig: Figure) -> Result<PathBuf> {
    let path = dir.join(name);
    figures::draw(&fig, &path)?;
    Ok(path)
}

// ---------------------------------------------------------------- formatting

fn km(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_owned(), |v| format!("{v:.2}"))
}

fn pct(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_owned(), |v| format!("{v:+.2} %"))
}

/// `+1.2`, `-0.5`, and `+0.0` for anything that rounds to zero.
fn signed1(v: f64) -> String {
    let r = (v * 10.0).round() / 10.0;
    if r == 0.0 {
        "+0.0".to_owned()
    } else {
        format!("{r:+.1}")
    }
}

fn fmt_turn(t: f64) -> String {
    format!("{t}")
}

fn fmt_value(v: f64) -> String {
    let s = format!("{v}");
    if s.len() > 8 { format!("{v:.3}") } else { s }
}

/// "mean ± 95 % / max / min" (the interval where the file has it).
fn triple(f: &SweepFile, at: &[(&str, f64)], alg: &str) -> String {
    match f.result(at, alg) {
        Some(r) => format!(
            "{}{} / {} / {}",
            km(r.mean_km),
            r.mean_ci95_km
                .map_or_else(String::new, |h| format!(" ± {h:.2}")),
            km(r.max_km),
            km(r.min_km)
        ),
        None => "not run".to_owned(),
    }
}

/// A paired gain with its interval, "+0.15 ± 0.13 % (n = 876)" (`—` without one).
fn paired_pct(p: Option<&iaca::stats::PairedGain>) -> String {
    match p.and_then(|p| Some((p.gain_pct?, p.gain_ci95_pct, p.n))) {
        Some((g, Some(h), n)) => format!("{g:+.2} ± {h:.2} % (n = {n})"),
        Some((g, None, n)) => format!("{g:+.2} % (n = {n})"),
        None => "—".to_owned(),
    }
}

fn statistic_meaning(stat: &str) -> &'static str {
    match stat {
        "best" => "the best path each run found over all its iterations",
        "last" => "the shortest tour of each run's last iteration",
        _ => "a statistic this document does not know",
    }
}

fn param_name(key: &str) -> &str {
    match key {
        "colony.w" => "w",
        "colony.q" => "Q",
        "colony.alpha" => "α",
        other => other.trim_start_matches("colony."),
    }
}

// ---------------------------------------------------------------- intro

fn intro(md: &mut String, data: &StudyData, base: &Scenario, opts: &Options) {
    let t1 = data.table1.values().next();
    let _ = writeln!(
        md,
        "# Reproduction study: Table 1 of the IACA paper\n\n\
         This file is generated: `docs/reproduce.sh` runs every `iaca sweep` of the study \
         into `docs/data/` (release build) and then `iaca study report docs/data --out docs`, \
         which writes this text and the figures in `docs/figures/` from those JSON files, \
         its own pheromone trace ({} runs per algorithm and turn limit, seeds 1..={}) and the \
         exact optimum (`optimal`) of every scenario and turn limit. Every number below is \
         measured by that one command; nothing is typed in by hand except the paper's own \
         values, which are labelled as such.\n",
        opts.trace_runs, opts.trace_runs
    );
    let p = &base.colony;
    let _ = writeln!(
        md,
        "Set-up: `{}` (the paper's Section 4: 100 × 100 km, 50 × 50 grid, start (0, 20), goal \
         (80, 80), 8 peaks and 8 wind-shear areas at positions of ours, since the paper gives \
         none), the paper's parameters: I_max = {}, N = {}, ξ = {}, ρ = {}, Q = {}, \
         τ_min = {}, τ_max = {}, w = {}, α = {}, β = {}, q0 = {}; our τ0 = {} and goal \
         τ = {} (the paper gives no values). Run k of a point uses seed `seed + k`; the \
         sweeps' seeds and run counts are stated with each result. `gain` is the paper's \
         figure of merit: how much shorter the IACA is than the former IACA, in percent of \
         the former's value ((139.78 − 132.25) / 139.78 = 5.39 % in the paper).\n",
        opts.base_path,
        p.iterations,
        p.ants,
        p.xi,
        p.rho,
        p.q,
        p.tau_min,
        p.tau_max,
        p.w,
        p.alpha,
        p.beta,
        p.q0,
        p.tau0,
        p.tau_goal
    );
    let _ = writeln!(
        md,
        "Two statistics of a run are reported, because the paper does not say which it tabulates:\n"
    );
    for s in data.statistics() {
        let _ = writeln!(md, "- `{s}`: {}.", statistic_meaning(&s));
    }
    if let Some(f) = t1 {
        let _ = writeln!(
            md,
            "\nTable 1 uses {} runs per algorithm and point (seeds {}..={}).",
            f.runs,
            f.seed,
            iaca::stats::last_seed(f.seed, f.runs)
        );
    }
    if let Some(s) = opts.sweep_seconds {
        let _ = writeln!(
            md,
            "The sweeps took {s:.0} s of wall time on the machine that last ran the script."
        );
    }
    let incomplete: Vec<&str> = data
        .table1
        .values()
        .chain(data.sensitivity.values())
        .chain(data.layouts.values())
        .filter(|f| !f.complete)
        .map(|f| f.scenario.as_str())
        .collect();
    if !incomplete.is_empty() {
        let _ = writeln!(
            md,
            "\n**Warning:** some sweeps are incomplete (interrupted): {}.",
            incomplete.join(", ")
        );
    }
    md.push('\n');
}

/// The colour of the k-th turn limit in the figures.
fn turn_color(k: usize) -> figures::Rgb {
    [BLUE, ORANGE, GREEN, PURPLE, VERMILION][k % 5]
}
