//! What an experiment's export writes: Table 1 as `iaca compare --json` (or CSV rows),
//! a sweep as `iaca sweep --json` / `--csv`. A cancelled Table 1 exports the runs that
//! finished, marked as partial: `"complete": false` and the finished runs per algorithm
//! in the JSON, the finished runs in the CSV's `runs` column.

use std::fmt::Write as _;

use iaca::stats::{ResultRecord, Statistic};
use iaca::sweep::SweepResult;

use super::{Experiments, Format, JobState, TableRun, What};

/// `iaca compare --json`'s schema, with the partial table's marks.
#[derive(serde::Serialize)]
struct CompareRecord<'a> {
    scenario: &'a str,
    runs: u32,
    seed: u64,
    statistic: Statistic,
    /// `false` when cancelled (absent when every run finished, as `compare` writes it).
    #[serde(skip_serializing_if = "Option::is_none")]
    complete: Option<bool>,
    /// The finished runs per algorithm, when cancelled.
    #[serde(skip_serializing_if = "Option::is_none")]
    runs_finished: Option<Vec<RunsFinished<'a>>>,
    results: Vec<ResultRecord>,
    /// Every pair of algorithms, seed by seed (over the seeds all finished).
    paired: Vec<iaca::stats::PairedGain>,
}

/// How many runs of one algorithm a partial Table 1 holds.
#[derive(serde::Serialize)]
struct RunsFinished<'a> {
    algorithm: &'a str,
    runs: usize,
}

/// Whether Table 1 can export: finished, or cancelled with at least one finished run
/// (then the export is partial).
pub fn table_exportable(t: &TableRun) -> bool {
    match t.state {
        JobState::Finished => true,
        JobState::Cancelled(_) => t.done > 0,
        JobState::Running | JobState::Failed(_) => false,
    }
}

/// Table 1 as CSV: the columns of `sweep --csv` without key columns, `runs` the
/// algorithm's finished runs (all of them once finished).
fn table_csv(t: &TableRun, results: &[(usize, ResultRecord)]) -> String {
    let mut s = String::from(
        "algorithm,found,runs,mean_km,max_km,min_km,mean_ms,ants_reached_pct,sd_km,mean_ci95_km\n",
    );
    let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for (i, r) in results {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{}",
            r.algorithm,
            r.found,
            t.finished(*i).count(),
            opt(r.mean_km),
            opt(r.max_km),
            opt(r.min_km),
            r.mean_ms,
            opt(r.ants_reached_pct),
            opt(r.sd_km),
            opt(r.mean_ci95_km)
        );
    }
    s
}

/// What an export writes: Table 1 as `iaca compare --json` does (CSV: the rows of
/// `sweep --csv` without key columns), partial when cancelled; a sweep as `iaca sweep
/// --json` / `--csv`.
pub fn export_text(ex: &Experiments, what: What, format: Format) -> Result<String, String> {
    let text = match what {
        What::Sweep => {
            let r: &SweepResult = ex
                .sweep
                .as_ref()
                .and_then(|s| s.result.as_ref())
                .ok_or("No sweep result to export yet")?;
            match format {
                Format::Json => serde_json::to_string_pretty(r).map_err(|e| e.to_string())?,
                Format::Csv => r.to_csv().trim_end().to_owned(),
            }
        }
        What::Table => {
            let t = ex
                .table
                .as_ref()
                .filter(|t| table_exportable(t))
                .ok_or("Table 1 has no finished run: nothing to export")?;
            let complete = t.state == JobState::Finished;
            let results: Vec<(usize, ResultRecord)> = (0..t.setup.algorithms.len())
                .filter_map(|i| t.stats(i).map(|s| (i, ResultRecord::new(&s))))
                .collect();
            match format {
                Format::Json => serde_json::to_string_pretty(&CompareRecord {
                    scenario: &t.scenario.name,
                    runs: t.setup.runs,
                    seed: t.setup.seed,
                    statistic: t.setup.statistic,
                    complete: (!complete).then_some(false),
                    runs_finished: (!complete).then(|| {
                        t.setup
                            .algorithms
                            .iter()
                            .enumerate()
                            .map(|(i, a)| RunsFinished {
                                algorithm: a.name(),
                                runs: t.finished(i).count(),
                            })
                            .collect()
                    }),
                    results: results.into_iter().map(|(_, r)| r).collect(),
                    paired: t.paired(),
                })
                .map_err(|e| e.to_string())?,
                Format::Csv => table_csv(t, &results).trim_end().to_owned(),
            }
        }
    };
    Ok(text + "\n")
}
