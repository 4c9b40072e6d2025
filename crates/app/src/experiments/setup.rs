//! What the Experiments workspace is set to and asked for: the workspace and tab, Table
//! 1's and the sweep's setups, the heatmap's view, the export formats, and
//! [`ExperimentCommand`]. Plain data over the library's types, nothing of the app, so
//! that the command enum can name it without importing the workspace's jobs.

use std::path::PathBuf;

use iaca::keys::Key;
use iaca::stats::Statistic;
use iaca::sweep::{Experiment, Vary};
use iaca::{Algorithm, Scenario};

/// What fills the central area.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Workspace {
    /// The live colony: the 3D and top views and the plots.
    #[default]
    Colony,
    /// Table 1 and sweeps.
    Experiments,
}

/// The Experiments workspace's tabs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tab {
    /// The paper's Table 1 on the current scenario.
    #[default]
    Table,
    /// A sweep over one or two keys.
    Sweep,
}

/// What Table 1 runs.
#[derive(Debug, Clone, PartialEq)]
pub struct TableSetup {
    /// The planners, in table order.
    pub algorithms: Vec<Algorithm>,
    /// Runs per algorithm.
    pub runs: u32,
    /// Seed of run 0.
    pub seed: u64,
    /// Which length of each run counts.
    pub statistic: Statistic,
}

impl Default for TableSetup {
    fn default() -> Self {
        Self {
            algorithms: Algorithm::ALL.to_vec(),
            runs: 100,
            seed: 1,
            statistic: Statistic::Best,
        }
    }
}

/// What a sweep runs.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSetup {
    /// The first and (optionally) the second varied key.
    pub keys: [Option<Key>; 2],
    /// Their values as `--vary` takes them: `START:STOP:COUNT` or `v1,v2,…`.
    pub ranges: [String; 2],
    /// The planners.
    pub algorithms: Vec<Algorithm>,
    /// Runs per point and algorithm.
    pub runs: u32,
    /// Seed of run 0.
    pub seed: u64,
    /// Which length of each run counts.
    pub statistic: Statistic,
}

impl Default for SweepSetup {
    fn default() -> Self {
        Self {
            keys: [Some(Key::Alpha), None],
            ranges: [default_range(Key::Alpha), default_range(Key::Beta)],
            algorithms: vec![
                Algorithm::Colony(iaca::Variant::Iaca),
                Algorithm::Colony(iaca::Variant::Aca),
                Algorithm::Optimal,
            ],
            runs: 20,
            seed: 1,
            statistic: Statistic::Best,
        }
    }
}

/// Five values over a key's slider range (whole numbers for whole keys).
pub fn default_range(key: Key) -> String {
    let r = key.slider_range();
    let (a, b) = (*r.start(), *r.end());
    if key.is_integer() {
        let mut v: Vec<f64> = (0..5)
            .map(|i| (a + (b - a) * f64::from(i) / 4.0).round())
            .collect();
        v.dedup();
        v.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
    } else {
        format!("{a}:{b}:5")
    }
}

impl SweepSetup {
    /// The varied keys, parsed and checked as `iaca sweep --vary KEY=LIST` does.
    pub fn vary(&self) -> Result<Vec<Vary>, String> {
        let mut out = Vec::new();
        for (key, range) in self.keys.iter().zip(&self.ranges) {
            if let Some(k) = key {
                out.push(Vary::parse(&format!("{k}={range}")).map_err(|e| e.to_string())?);
            }
        }
        if out.is_empty() {
            return Err("pick a parameter to vary".into());
        }
        Ok(out)
    }

    /// The experiment on `scenario`, as `iaca sweep` builds it.
    pub fn experiment(&self, scenario: &Scenario) -> Result<Experiment, String> {
        let mut e = Experiment::new(
            scenario.clone(),
            self.algorithms.clone(),
            self.runs,
            self.seed,
        );
        e.statistic = self.statistic;
        e.vary = self.vary()?;
        Ok(e)
    }
}

/// What the heatmap colours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Metric {
    /// Mean length, km.
    #[default]
    Mean,
    /// Shortest length, km.
    Min,
    /// Runs that found a path, percent.
    Success,
    /// Mean over the optimum, percent.
    Gap,
}

impl Metric {
    /// Every metric in menu order.
    pub const ALL: [Self; 4] = [Self::Mean, Self::Min, Self::Success, Self::Gap];

    /// Its label.
    pub fn label(self) -> &'static str {
        match self {
            Self::Mean => "mean km",
            Self::Min => "min km",
            Self::Success => "success %",
            Self::Gap => "mean vs optimum %",
        }
    }
}

/// How the heatmap shows a two-key sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct HeatView {
    /// Index of the algorithm in the sweep's result rows.
    pub algorithm: usize,
    /// What colours the cells.
    pub metric: Metric,
}

/// An export format (the CLI's schemas).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `iaca sweep --json`.
    Json,
    /// `iaca sweep --csv`.
    Csv,
}

/// What is exported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum What {
    /// Table 1 (`iaca compare --json`): finished, or cancelled (partial).
    Table,
    /// The sweep's result (`iaca sweep --json` / `--csv`).
    Sweep,
}

impl What {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::Table => "table1",
            Self::Sweep => "sweep",
        }
    }
    pub(crate) fn title(self) -> &'static str {
        match self {
            Self::Table => "Table 1",
            Self::Sweep => "sweep",
        }
    }
}

impl Format {
    pub(crate) fn ext(self) -> &'static str {
        match self {
            Self::Json => "json",
            Self::Csv => "csv",
        }
    }
}

/// Everything the Experiments workspace asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum ExperimentCommand {
    /// Show the colony or the experiments.
    SetWorkspace(Workspace),
    /// Show Table 1 or the sweep.
    SetTab(Tab),
    /// Table 1's setup edited.
    SetTable(TableSetup),
    /// The sweep's setup edited.
    SetSweep(SweepSetup),
    /// The heatmap's algorithm or metric.
    SetHeat(HeatView),
    /// Start Table 1 on the current scenario.
    RunTable,
    /// Start the sweep on the current scenario.
    RunSweep,
    /// Stop what runs (the finished runs stay).
    Cancel,
    /// Load point `i` of the sweep's result into the live colony and show it.
    LoadPoint(usize),
    /// Export Table 1 or the sweep (file dialog, or a path field without one).
    Export(What, Format),
    /// Export Table 1 or the sweep to this path.
    ExportTo(What, Format, PathBuf),
    /// The text typed in the export path field.
    ExportPromptText(String),
    /// Close the export path field.
    CloseExportPrompt,
}
