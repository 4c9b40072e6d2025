//! The Experiments workspace: the paper's Table 1 and parameter sweeps of the open
//! scenario, run on background threads with the library's own code, so that the
//! results equal the command line's (`iaca compare`, `iaca sweep`) for the same seeds.
//!
//! - Table 1: the chosen algorithms, `runs` runs each with seeds `seed..seed + runs`
//!   (one search for `optimal`, as `compare` does), one rayon job per run on an
//!   `experiment` thread; each run's summary comes back over a channel as it finishes,
//!   into its slot, and the table is `stats::summarize_runs` over the finished runs in
//!   run order (so the finished table is `compare`'s to the last digit).
//! - Sweep: one or two keys of the typed table (`Key::ALL`) over `START:STOP:COUNT`
//!   ranges, run by `iaca::sweep::Experiment::prepare` / `Prepared::run` (the code of
//!   `iaca sweep`), with its progress counter and stop flag.
//!
//! Nothing here blocks a frame: the frame step [`poll`] drains the channels. A running
//! experiment is cancelled when the document's scenario changes in something it reads
//! ([`reads_change`]): the world, or a colony key that one of its algorithms reads and
//! the sweep does not vary. View, layer, camera, playback and live-colony changes, and
//! keys that none of its algorithms reads, leave it running.
//! Panels read [`Experiments`] through `&IacaApp` and push [`ExperimentCommand`]s;
//! [`apply`] is their handler.

mod export;
pub(crate) mod setup;
mod view;

use crate::command::{EditCommand, RunCommand, Stale, ViewCommand};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, mpsc};
use std::time::Instant;

use iaca::colony::{Colony, Heuristic};
use iaca::keys::{Key, Section};
use iaca::stats::{AlgorithmStats, RunSummary, summarize_runs};
use iaca::sweep::{Experiment, PointRecord, SweepResult};
use iaca::{Algorithm, PlanOutcome, Scenario, World, plan};
use rayon::prelude::*;

pub use export::{export_text, table_exportable};
pub use setup::{
    ExperimentCommand, Format, HeatView, Metric, SweepSetup, Tab, TableSetup, What, Workspace,
};
pub use view::{central_ui, windows_ui, workspace_switch_ui};

use super::edit::Edit;
use super::{AppCommand, IacaApp, Message, MessageKind, files};

/// The message when a scenario change cancelled an experiment.
pub const CANCELLED_BY_CHANGE: &str =
    "Experiment cancelled: the scenario or a parameter it uses changed";

/// Whether `a` and `b` build the same world: everything but the colony parameters, the
/// name and the geo reference (which only the exports read). Every field is named, so
/// that a new field of [`Scenario`] has to be sorted here.
pub fn same_world(a: &Scenario, b: &Scenario) -> bool {
    let Scenario {
        name: _,
        geo: _,
        space,
        mission,
        aircraft,
        peaks,
        wind_shears,
        colony: _,
    } = a;
    *space == b.space
        && *mission == b.mission
        && *aircraft == b.aircraft
        && *peaks == b.peaks
        && *wind_shears == b.wind_shears
}

/// Whether an experiment of `algorithms` that varies `varied` reads the colony key
/// `key`: the sweep sets a varied key itself, `optimal` reads no colony key, and a
/// colony variant reads every key it does not ignore ([`iaca::Variant::ignored_key`]).
pub fn reads_key(algorithms: &[Algorithm], varied: &[Key], key: Key) -> bool {
    !varied.contains(&key)
        && algorithms.iter().any(|a| match a {
            Algorithm::Colony(v) => v.ignored_key(key).is_none(),
            Algorithm::Optimal => false,
        })
}

/// Whether the change from `started` (the scenario an experiment of `algorithms`,
/// varying `varied`, started from) to `now` changes what it reads: the world
/// ([`same_world`]) or a colony key it reads ([`reads_key`]).
pub fn reads_change(
    started: &Scenario,
    now: &Scenario,
    algorithms: &[Algorithm],
    varied: &[Key],
) -> bool {
    !same_world(started, now)
        || (started.colony != now.colony
            && Key::in_section(Section::Colony).any(|k| {
                k.get_colony(&started.colony) != k.get_colony(&now.colony)
                    && reads_key(algorithms, varied, k)
            }))
}

/// Where a job stands.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum JobState {
    /// Runs are under way.
    Running,
    /// Every run finished.
    Finished,
    /// Stopped (why); what finished stays.
    Cancelled(String),
    /// A run failed (why).
    Failed(String),
}

/// What the Table 1 keeps of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// What the statistics need.
    pub summary: RunSummary,
    /// Whether a best path existed after each iteration (empty for `optimal`).
    pub found_by: Vec<bool>,
}

impl RunResult {
    fn of(o: &PlanOutcome) -> Self {
        Self {
            summary: RunSummary::of(o),
            found_by: o
                .best_per_iteration_km
                .iter()
                .map(Option::is_some)
                .collect(),
        }
    }
}

/// A message from the Table 1 thread.
enum TableMsg {
    /// Run `run` of algorithm `alg` finished (`optimal`: run 0 stands for all).
    Run {
        alg: usize,
        run: u32,
        result: Result<RunResult, String>,
    },
    /// The thread ended.
    Done,
}

/// What Table 1 shows of one algorithm, recomputed when runs arrive (not per frame).
#[derive(Debug, Clone, Default)]
pub struct Row {
    /// [`TableRun::stats`].
    pub stats: Option<AlgorithmStats>,
    /// Finished runs.
    pub finished: usize,
    /// [`TableRun::lengths`], sorted.
    pub sorted_lengths: Vec<f64>,
    /// [`TableRun::success_per_iteration`].
    pub success: Vec<[f64; 2]>,
}

/// A Table 1 experiment and its results so far.
pub struct TableRun {
    /// What it runs.
    pub setup: TableSetup,
    /// The scenario it runs on, as it was at the start (a change of what the
    /// experiment reads cancels it, see [`reads_change`]).
    pub scenario: Scenario,
    /// The exact optimum of that scenario, once known.
    pub optimum_km: Option<f64>,
    /// `slots[alg][run]`, filled as runs finish.
    pub slots: Vec<Vec<Option<RunResult>>>,
    /// Runs finished (`optimal` counts as `runs`).
    pub done: u64,
    /// Runs in all.
    pub total: u64,
    /// Where it stands.
    pub state: JobState,
    /// The thread ended (no run is in flight).
    pub ended: bool,
    /// Wall time so far, s.
    pub elapsed_s: f64,
    /// One row per algorithm, as drawn.
    pub rows: Vec<Row>,
    started: Instant,
    stop: Arc<AtomicBool>,
    rx: mpsc::Receiver<TableMsg>,
}

impl TableRun {
    /// Finished runs of algorithm `i`, in run order.
    pub fn finished(&self, i: usize) -> impl Iterator<Item = &RunResult> {
        self.slots.get(i).into_iter().flatten().flatten()
    }

    /// The statistics of algorithm `i` over its finished runs in run order (`None`
    /// before any finished): once all have finished, `compare`'s row.
    pub fn stats(&self, i: usize) -> Option<AlgorithmStats> {
        let runs: Vec<RunSummary> = self.finished(i).map(|r| r.summary).collect();
        (!runs.is_empty())
            .then(|| summarize_runs(self.setup.algorithms[i], &runs, self.setup.statistic))
    }

    /// Every pair of algorithms compared seed by seed over the seeds both finished
    /// ([`iaca::stats::all_paired`]): `compare`'s `paired` once all have finished.
    pub fn paired(&self) -> Vec<iaca::stats::PairedGain> {
        // Seeds that every algorithm finished, so the pairs share their seeds.
        let runs = self.slots.iter().map(Vec::len).min().unwrap_or(0);
        let done: Vec<usize> = (0..runs)
            .filter(|&k| self.slots.iter().all(|s| s[k].is_some()))
            .collect();
        let per: Vec<Vec<RunSummary>> = self
            .slots
            .iter()
            .map(|s| {
                done.iter()
                    .filter_map(|&k| s[k].as_ref().map(|r| r.summary))
                    .collect()
            })
            .collect();
        let of: Vec<(iaca::Algorithm, &[RunSummary])> = self
            .setup
            .algorithms
            .iter()
            .copied()
            .zip(per.iter().map(Vec::as_slice))
            .collect();
        iaca::stats::all_paired(&of, self.setup.statistic)
    }

    /// The lengths of algorithm `i`'s finished runs that found a path, in run order.
    pub fn lengths(&self, i: usize) -> Vec<f64> {
        self.finished(i)
            .filter_map(|r| r.summary.length_km(self.setup.statistic))
            .collect()
    }

    /// `[iteration, fraction]`: the fraction of algorithm `i`'s finished runs with a
    /// best path after each iteration (empty for `optimal`).
    pub fn success_per_iteration(&self, i: usize) -> Vec<[f64; 2]> {
        let runs: Vec<&RunResult> = self.finished(i).collect();
        let iterations = runs.iter().map(|r| r.found_by.len()).max().unwrap_or(0);
        if runs.is_empty() || iterations == 0 {
            return Vec::new();
        }
        (0..iterations)
            .map(|k| {
                let found = runs
                    .iter()
                    .filter(|r| r.found_by.get(k).copied().unwrap_or(false))
                    .count();
                [(k + 1) as f64, found as f64 / runs.len() as f64]
            })
            .collect()
    }

    fn cancel(&mut self, why: &str) {
        self.stop.store(true, Ordering::SeqCst);
        if self.state == JobState::Running {
            self.state = JobState::Cancelled(why.into());
        }
    }

    fn drain(&mut self) {
        let mut arrived = false;
        while let Ok(msg) = self.rx.try_recv() {
            arrived = true;
            match msg {
                TableMsg::Run { alg, run, result } => match result {
                    Ok(r) => {
                        let slots = &mut self.slots[alg];
                        if self.setup.algorithms[alg] == Algorithm::Optimal {
                            // Deterministic: one search stands for every run, as in `compare`.
                            self.done += slots.len() as u64;
                            for s in slots.iter_mut() {
                                *s = Some(r.clone());
                            }
                        } else {
                            self.done += 1;
                            slots[run as usize] = Some(r);
                        }
                    }
                    Err(e) => {
                        self.stop.store(true, Ordering::SeqCst);
                        self.state = JobState::Failed(e);
                    }
                },
                TableMsg::Done => {
                    self.ended = true;
                    if self.state == JobState::Running {
                        self.state = JobState::Finished;
                    }
                }
            }
        }
        if !self.ended {
            self.elapsed_s = self.started.elapsed().as_secs_f64();
        }
        if arrived {
            self.rows = (0..self.setup.algorithms.len())
                .map(|i| {
                    let mut sorted_lengths = self.lengths(i);
                    sorted_lengths.sort_by(f64::total_cmp);
                    Row {
                        stats: self.stats(i),
                        finished: self.finished(i).count(),
                        sorted_lengths,
                        success: self.success_per_iteration(i),
                    }
                })
                .collect();
        }
    }
}

/// A message from the sweep thread.
enum SweepMsg {
    /// The grid is validated and its worlds built: this many runs.
    Prepared(u64),
    /// The thread ended with this result (partial when stopped).
    Done(Result<SweepResult, String>),
}

/// A sweep and its result.
pub struct SweepRun {
    /// The experiment, as `iaca sweep` would build it.
    pub experiment: Experiment,
    /// Runs in all, once prepared.
    pub total: Option<u64>,
    /// The result, when the thread has ended.
    pub result: Option<SweepResult>,
    /// Where it stands.
    pub state: JobState,
    /// Wall time so far, s.
    pub elapsed_s: f64,
    started: Instant,
    progress: Arc<AtomicU64>,
    stop: Arc<AtomicBool>,
    rx: mpsc::Receiver<SweepMsg>,
}

impl SweepRun {
    /// Runs finished so far.
    pub fn done(&self) -> u64 {
        self.progress.load(Ordering::Relaxed)
    }

    /// The thread ended (its result, if any, is in).
    pub fn ended(&self) -> bool {
        self.result.is_some() || matches!(self.state, JobState::Failed(_))
    }

    fn cancel(&mut self, why: &str) {
        self.stop.store(true, Ordering::SeqCst);
        if self.state == JobState::Running {
            self.state = JobState::Cancelled(why.into());
        }
    }

    fn drain(&mut self) {
        while let Ok(msg) = self.rx.try_recv() {
            match msg {
                SweepMsg::Prepared(n) => self.total = Some(n),
                SweepMsg::Done(Ok(r)) => {
                    if self.state == JobState::Running {
                        self.state = if r.complete {
                            JobState::Finished
                        } else {
                            JobState::Cancelled("Cancelled".into())
                        };
                    }
                    self.result = Some(r);
                }
                SweepMsg::Done(Err(e)) => self.state = JobState::Failed(e),
            }
        }
        if !self.ended() {
            self.elapsed_s = self.started.elapsed().as_secs_f64();
        }
    }
}

/// The export path field (where no file dialog can be shown).
pub struct ExportPrompt {
    /// Table 1 or the sweep.
    pub what: What,
    /// What is exported.
    pub format: Format,
    /// Why no dialog.
    pub why: String,
    /// The path typed so far.
    pub text: String,
}

/// The Experiments workspace's state.
#[derive(Default)]
pub struct Experiments {
    /// What fills the central area.
    pub workspace: Workspace,
    /// The tab shown.
    pub tab: Tab,
    /// Table 1's setup.
    pub table_setup: TableSetup,
    /// The sweep's setup.
    pub sweep_setup: SweepSetup,
    /// The heatmap's choices.
    pub heat: HeatView,
    /// The last Table 1 run.
    pub table: Option<TableRun>,
    /// The last sweep.
    pub sweep: Option<SweepRun>,
    /// The export path field.
    pub export_prompt: Option<ExportPrompt>,
    /// Where the sweep's points were last drawn: (index in the result's points, screen position).
    pub drawn_points: Vec<(usize, egui::Pos2)>,
}

impl Experiments {
    /// Whether an experiment is running.
    pub fn running(&self) -> bool {
        self.table
            .as_ref()
            .is_some_and(|t| t.state == JobState::Running)
            || self
                .sweep
                .as_ref()
                .is_some_and(|s| s.state == JobState::Running)
    }
}

/// Threads for an experiment: all cores but one (for the UI and the colony), at least one.
/// The results do not depend on it.
fn pool() -> Result<rayon::ThreadPool, String> {
    let n = std::thread::available_parallelism()
        .map_or(2, std::num::NonZeroUsize::get)
        .saturating_sub(1)
        .max(1);
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .thread_name(|i| format!("experiment-{i}"))
        .build()
        .map_err(|e| e.to_string())
}

/// Start Table 1 of `scenario` (whose world is `world`).
fn start_table(
    setup: TableSetup,
    scenario: Scenario,
    world: Arc<World>,
    repaint: Arc<dyn Fn() + Send + Sync>,
) -> Result<TableRun, String> {
    let (tx, rx) = mpsc::channel();
    let stop = Arc::new(AtomicBool::new(false));
    let pool = pool()?;
    let (algs, runs, seed) = (setup.algorithms.clone(), setup.runs, setup.seed);
    let params = scenario.colony.clone();
    params.validate().map_err(|e| e.to_string())?;
    let flag = stop.clone();
    std::thread::Builder::new()
        .name("experiment".into())
        .spawn(move || {
            pool.install(|| {
                // As `stats::monte_carlo`: one η table per colony algorithm, shared by its runs.
                let heuristics: Vec<Option<Arc<Heuristic>>> = algs
                    .par_iter()
                    .map(|a| match *a {
                        Algorithm::Colony(v) => {
                            Some(Arc::new(Colony::build_heuristic(&world, v, &params)))
                        }
                        Algorithm::Optimal => None,
                    })
                    .collect();
                // The one search of `optimal` first, then run by run across the
                // algorithms, so that every row of the table fills at once.
                let mut jobs: Vec<(usize, u32)> = (0..algs.len())
                    .filter(|&i| algs[i] == Algorithm::Optimal)
                    .map(|i| (i, 0))
                    .collect();
                for r in 0..runs {
                    jobs.extend(
                        (0..algs.len())
                            .filter(|&i| algs[i] != Algorithm::Optimal)
                            .map(|i| (i, r)),
                    );
                }
                jobs.par_iter()
                    .for_each_with(tx.clone(), |tx, &(alg, run)| {
                        if flag.load(Ordering::Relaxed) {
                            return;
                        }
                        let result = plan(
                            &world,
                            algs[alg],
                            &params,
                            seed.wrapping_add(u64::from(run)),
                            heuristics[alg].as_ref(),
                        )
                        .map(|o| RunResult::of(&o))
                        .map_err(|e| e.to_string());
                        let _ = tx.send(TableMsg::Run { alg, run, result });
                        repaint();
                    });
            });
            let _ = tx.send(TableMsg::Done);
            repaint();
        })
        .map_err(|e| e.to_string())?;
    Ok(TableRun {
        slots: setup
            .algorithms
            .iter()
            .map(|_| vec![None; runs as usize])
            .collect(),
        total: u64::from(runs) * setup.algorithms.len() as u64,
        rows: vec![Row::default(); setup.algorithms.len()],
        setup,
        scenario,
        optimum_km: None,
        done: 0,
        state: JobState::Running,
        ended: false,
        elapsed_s: 0.0,
        started: Instant::now(),
        stop,
        rx,
    })
}

/// Start `experiment` as `iaca sweep` runs it.
fn start_sweep(
    experiment: Experiment,
    repaint: Arc<dyn Fn() + Send + Sync>,
) -> Result<SweepRun, String> {
    let (tx, rx) = mpsc::channel();
    let stop = Arc::new(AtomicBool::new(false));
    let progress = Arc::new(AtomicU64::new(0));
    let pool = pool()?;
    let (flag, count, exp) = (stop.clone(), progress.clone(), experiment.clone());
    std::thread::Builder::new()
        .name("experiment".into())
        .spawn(move || {
            let result = pool.install(|| {
                let prepared = exp.prepare().map_err(|e| e.to_string())?;
                let _ = tx.send(SweepMsg::Prepared(prepared.total_runs()));
                repaint();
                prepared
                    .run(
                        &|n| {
                            count.fetch_add(n, Ordering::Relaxed);
                            repaint();
                        },
                        &flag,
                    )
                    .map_err(|e| e.to_string())
            });
            let _ = tx.send(SweepMsg::Done(result));
            repaint();
        })
        .map_err(|e| e.to_string())?;
    Ok(SweepRun {
        experiment,
        total: None,
        result: None,
        state: JobState::Running,
        elapsed_s: 0.0,
        started: Instant::now(),
        progress,
        stop,
        rx,
    })
}

/// The frame step: take what the experiment threads sent, keep Table 1's optimum up
/// to date, and cancel a running experiment when the document's scenario changed in
/// something it reads ([`reads_change`]).
pub fn poll(app: &mut IacaApp) {
    let ex = &mut app.experiments;
    let now = &app.doc.scenario;
    let mut changed = false;
    if let Some(t) = &mut ex.table {
        t.drain();
        if same_world(&t.scenario, now) {
            t.optimum_km = app.doc.optimum_km();
        }
        if t.state == JobState::Running && reads_change(&t.scenario, now, &t.setup.algorithms, &[])
        {
            t.cancel(CANCELLED_BY_CHANGE);
            changed = true;
        }
    }
    if let Some(s) = &mut ex.sweep {
        s.drain();
        let e = &s.experiment;
        let varied: Vec<Key> = e.vary.iter().map(|v| v.key).collect();
        if s.state == JobState::Running && reads_change(&e.scenario, now, &e.algorithms, &varied) {
            s.cancel(CANCELLED_BY_CHANGE);
            changed = true;
        }
    }
    if changed {
        app.message = Some(Message::new(MessageKind::Warning, CANCELLED_BY_CHANGE));
    }
}

/// The repaint callback the experiment threads call.
fn repaint_of(ctx: &egui::Context) -> Arc<dyn Fn() + Send + Sync> {
    let ctx = ctx.clone();
    Arc::new(move || ctx.request_repaint())
}

/// The handler of [`ExperimentCommand`]s.
pub fn apply(app: &mut IacaApp, cmd: ExperimentCommand, ctx: &egui::Context) {
    let error = |text: String| Some(Message::new(MessageKind::Error, text));
    match cmd {
        ExperimentCommand::SetWorkspace(w) => {
            app.stale(Stale::Keeps);
            app.experiments.workspace = w;
        }
        ExperimentCommand::SetTab(t) => {
            app.stale(Stale::Keeps);
            app.experiments.tab = t;
        }
        ExperimentCommand::SetTable(s) => {
            app.stale(Stale::Keeps);
            app.experiments.table_setup = s;
        }
        ExperimentCommand::SetSweep(s) => {
            app.stale(Stale::Keeps);
            app.experiments.sweep_setup = s;
        }
        ExperimentCommand::SetHeat(h) => {
            app.stale(Stale::Keeps);
            app.experiments.heat = h;
        }
        ExperimentCommand::RunTable => {
            app.stale(Stale::Clears);
            if app.experiments.running() {
                return;
            }
            let setup = app.experiments.table_setup.clone();
            if setup.algorithms.is_empty() || setup.runs == 0 {
                app.message = error("Pick at least one algorithm and one run".into());
                return;
            }
            let repaint = repaint_of(ctx);
            match start_table(
                setup,
                app.doc.scenario.clone(),
                app.doc.world.clone(),
                repaint,
            ) {
                Ok(mut t) => {
                    t.optimum_km = app.doc.optimum_km();
                    app.experiments.table = Some(t);
                }
                Err(e) => app.message = error(format!("Table 1 not started: {e}")),
            }
        }
        ExperimentCommand::RunSweep => {
            app.stale(Stale::Clears);
            if app.experiments.running() {
                return;
            }
            let setup = &app.experiments.sweep_setup;
            if setup.algorithms.is_empty() || setup.runs == 0 {
                app.message = error("Pick at least one algorithm and one run".into());
                return;
            }
            let started = setup
                .experiment(&app.doc.scenario)
                .and_then(|e| start_sweep(e, repaint_of(ctx)));
            match started {
                Ok(s) => app.experiments.sweep = Some(s),
                Err(e) => app.message = error(format!("Sweep not started: {e}")),
            }
        }
        ExperimentCommand::Cancel => {
            app.stale(Stale::Clears);
            if let Some(t) = &mut app.experiments.table {
                t.cancel("Cancelled");
            }
            if let Some(s) = &mut app.experiments.sweep {
                s.cancel("Cancelled");
            }
        }
        ExperimentCommand::LoadPoint(i) => {
            app.stale(Stale::Clears);
            load_point(app, i);
        }
        ExperimentCommand::Export(what, format) => {
            app.stale(Stale::Clears);
            // Nothing to export: say so before asking where.
            if let Err(e) = export_text(&app.experiments, what, format) {
                app.message = error(e);
                return;
            }
            let partial = what == What::Table
                && app
                    .experiments
                    .table
                    .as_ref()
                    .is_some_and(|t| t.state != JobState::Finished);
            let name = format!(
                "{}-{}{}.{}",
                app.doc.scenario.name,
                what.name(),
                if partial { "-partial" } else { "" },
                format.ext()
            );
            match files::pick_save_file(
                app.no_dialog.as_deref(),
                &format!("Export {}", what.title()),
                format.ext(),
                format.ext(),
                &name,
            ) {
                files::Picked::Path(p) => {
                    app.commands
                        .push(AppCommand::Experiment(ExperimentCommand::ExportTo(
                            what, format, p,
                        )))
                }
                files::Picked::Cancelled => {}
                files::Picked::Unavailable(why) => {
                    app.experiments.export_prompt = Some(ExportPrompt {
                        what,
                        format,
                        why,
                        text: name,
                    });
                }
            }
        }
        ExperimentCommand::ExportTo(what, format, path) => {
            app.stale(Stale::Clears);
            let written = export_text(&app.experiments, what, format).and_then(|t| {
                iaca::output::write_bytes(&path, t.as_bytes(), iaca::output::Backup::None)
                    .map_err(|e| e.to_string())
            });
            app.message = Some(match written {
                Ok(()) => Message::new(MessageKind::Info, format!("exported {}", path.display())),
                Err(e) => Message::new(
                    MessageKind::Error,
                    format!("not exported to {}: {e}", path.display()),
                ),
            });
        }
        ExperimentCommand::ExportPromptText(text) => {
            app.stale(Stale::Keeps);
            if let Some(p) = &mut app.experiments.export_prompt {
                p.text = text;
            }
        }
        ExperimentCommand::CloseExportPrompt => {
            app.stale(Stale::Keeps);
            app.experiments.export_prompt = None;
        }
    }
}

/// The keys and values of a point of a sweep's result.
pub fn point_set(p: &PointRecord) -> Vec<(Key, f64)> {
    p.set
        .iter()
        .filter_map(|(k, v)| k.parse::<Key>().ok().map(|k| (k, *v)))
        .collect()
}

/// Load point `i`: colony keys as new parameters and a new run (`SetParams`, `Reset`);
/// aircraft or space keys as one undoable edit of the scenario (which restarts the run).
/// Then show the colony.
fn load_point(app: &mut IacaApp, i: usize) {
    let Some(p) = app
        .experiments
        .sweep
        .as_ref()
        .and_then(|s| s.result.as_ref())
        .and_then(|r| r.points.get(i))
    else {
        return;
    };
    let set = point_set(p);
    let text = view::set_text(p);
    // Checked against the document as it is now (it may have changed since the sweep).
    let point = match iaca::sweep::point_scenario(&app.doc.scenario, &set) {
        Ok(s) => s,
        Err(e) => {
            app.message = Some(Message::new(
                MessageKind::Error,
                format!("The point {text} does not fit the scenario now: {e}"),
            ));
            return;
        }
    };
    let push = |app: &mut IacaApp, c| app.commands.push(c);
    if set.iter().all(|(k, _)| k.section() == Section::Colony) {
        push(
            app,
            AppCommand::Run(RunCommand::SetParams(Box::new(point.colony))),
        );
        push(app, AppCommand::Run(RunCommand::Reset));
    } else {
        push(
            app,
            AppCommand::Edit(EditCommand::Apply(Edit::SetKeys(set))),
        );
    }
    push(
        app,
        AppCommand::Experiment(ExperimentCommand::SetWorkspace(Workspace::Colony)),
    );
    push(
        app,
        AppCommand::View(ViewCommand::Tell(Message::new(
            MessageKind::Info,
            format!("Loaded from the sweep: {text}"),
        ))),
    );
}
