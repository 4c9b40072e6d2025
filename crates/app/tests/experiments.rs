//! The Experiments workspace: results equal the library's (and so the CLI's), runs stay
//! off the UI thread, Cancel and changes of what an experiment reads stop them (and
//! nothing else does), a cancelled Table 1 exports what finished, a click loads a
//! point, the plots label their axes and keep every line in sight, and the workspace
//! names algorithms and keys as the rest of the app does.

use std::sync::Arc;
use std::time::{Duration, Instant};

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use iaca::stats::{self, AlgorithmStats, Statistic};
use iaca::sweep::{Experiment, SweepResult, Vary};
use iaca::{Algorithm, Key, Scenario, Variant};

use iaca_app::experiments::{
    CANCELLED_BY_CHANGE, ExperimentCommand as E, Format, JobState, SweepSetup, Tab, TableSetup,
    What, Workspace, export_text, poll,
};
use iaca_app::{AppCommand, EditCommand, IacaApp, MessageKind, RunCommand, ViewCommand};

const IACA: Algorithm = Algorithm::Colony(Variant::Iaca);
const ACA: Algorithm = Algorithm::Colony(Variant::Aca);

fn apply(app: &mut IacaApp, ctx: &egui::Context, cmds: impl IntoIterator<Item = E>) {
    for c in cmds {
        app.push(AppCommand::Experiment(c));
    }
    app.apply(ctx);
}

/// Poll (as the frame step does) until `done`, at most a minute.
fn wait_headless(app: &mut IacaApp, done: impl Fn(&IacaApp) -> bool) {
    let t0 = Instant::now();
    loop {
        poll(app);
        if done(app) {
            return;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the experiment did not end"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn table_ended(app: &IacaApp) -> bool {
    app.experiments.table.as_ref().is_some_and(|t| t.ended)
}

fn sweep_ended(app: &IacaApp) -> bool {
    app.experiments
        .sweep
        .as_ref()
        .is_some_and(iaca_app::experiments::SweepRun::ended)
}

/// Statistics without the measured time (never part of a compared result).
fn untimed(mut s: AlgorithmStats) -> AlgorithmStats {
    s.mean_ms = 0.0;
    s
}

fn untimed_sweep(mut r: SweepResult) -> SweepResult {
    for p in &mut r.points {
        for x in &mut p.results {
            x.mean_ms = 0.0;
        }
    }
    r
}

#[test]
fn table1_equals_the_monte_carlo_of_compare() {
    let (mut app, ctx) = IacaApp::headless();
    let setup = TableSetup {
        algorithms: vec![IACA, ACA, Algorithm::Optimal],
        runs: 20,
        seed: 1,
        statistic: Statistic::Best,
    };
    apply(&mut app, &ctx, [E::SetTable(setup), E::RunTable]);
    assert!(app.experiments.running(), "Run started it");
    wait_headless(&mut app, table_ended);
    let t = app.experiments.table.as_ref().expect("a table");
    assert_eq!(t.state, JobState::Finished);
    assert_eq!(t.done, 60);
    // `iaca compare --runs 20 --seed 1`: monte_carlo for colonies, one search for optimal.
    let world = Arc::new(Scenario::paper().world().expect("the paper's world"));
    let params = Scenario::paper().colony;
    for (i, alg) in [IACA, ACA].into_iter().enumerate() {
        let runs = stats::monte_carlo(&world, alg, &params, 20, 1, &|| {}).expect("runs");
        let expected = stats::summarize_with(alg, &runs, Statistic::Best);
        assert!(expected.found >= 15, "{alg}: most runs find a path");
        assert_eq!(
            t.rows[i].stats.clone().map(untimed),
            Some(untimed(expected.clone())),
            "{alg}: the row on screen"
        );
        assert_eq!(
            untimed(t.stats(i).expect("stats")),
            untimed(expected),
            "{alg}"
        );
        let lengths: Vec<f64> = runs.iter().filter_map(|r| r.length_km).collect();
        assert_eq!(t.lengths(i), lengths, "{alg}: box plot data in run order");
        // Success rate per iteration from the runs' reports.
        let rate = t.success_per_iteration(i);
        assert_eq!(rate.len(), params.iterations as usize);
        for (k, [it, frac]) in rate.iter().enumerate() {
            let found = runs
                .iter()
                .filter(|r| r.best_per_iteration_km[k].is_some())
                .count();
            assert_eq!(*it, (k + 1) as f64);
            assert_eq!(*frac, found as f64 / 20.0, "{alg} iteration {}", k + 1);
        }
    }
    let opt = iaca::plan(&world, Algorithm::Optimal, &params, 1, None).expect("optimum");
    let opt_stats = t.stats(2).expect("optimal row");
    assert_eq!(opt_stats.found, 20);
    assert_eq!(opt_stats.min_km, opt.length_km);
    assert_eq!(opt_stats.min_km, app.doc.optimum_km(), "the gap's optimum");
    // Export: `iaca compare --json`'s schema, each row the library's record.
    let dir = tempfile::tempdir().expect("a temp dir");
    let path = dir.path().join("t.json");
    apply(
        &mut app,
        &ctx,
        [E::ExportTo(What::Table, Format::Json, path.clone())],
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("written")).expect("JSON");
    assert_eq!(json["scenario"], "paper");
    assert_eq!(
        (json["runs"].as_u64(), json["seed"].as_u64()),
        (Some(20), Some(1))
    );
    assert_eq!(json["statistic"], "best");
    let rows: Vec<stats::ResultRecord> =
        serde_json::from_value(json["results"].clone()).expect("compare's rows");
    let t = app.experiments.table.as_ref().expect("a table");
    let want: Vec<stats::ResultRecord> = (0..3)
        .map(|i| stats::ResultRecord::new(&t.stats(i).expect("stats")))
        .collect();
    assert_eq!(rows, want);
    assert_eq!(rows[1].algorithm, "aca");
    assert!(rows[0].mean_ci95_km.is_some() && rows[0].sd_km.is_some());
    // The paired gains: `compare`'s, seed by seed.
    let runs: Vec<(Algorithm, Vec<stats::RunSummary>)> = [IACA, ACA]
        .into_iter()
        .map(|alg| {
            let r = stats::monte_carlo(&world, alg, &params, 20, 1, &|| {}).expect("runs");
            (alg, r.iter().map(stats::RunSummary::of).collect())
        })
        .collect();
    let want = stats::paired_gain(IACA, &runs[0].1, ACA, &runs[1].1, Statistic::Best);
    assert_eq!(t.paired()[0], want);
    let paired: Vec<stats::PairedGain> =
        serde_json::from_value(json["paired"].clone()).expect("paired entries");
    assert_eq!(paired.len(), 3);
    assert_eq!(paired[0], want);
}

#[test]
fn cancel_stops_before_all_runs_and_frames_go_on() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1500.0, 920.0))
        .build_eframe(|cc| IacaApp::new(cc, Scenario::paper(), None).with_blocking_background());
    h.run_steps(1);
    h.get_by_label("Experiments").click();
    h.run_steps(2);
    assert_eq!(h.state().experiments.workspace, Workspace::Experiments);
    assert!(h.query_by_label("Table 1").is_some(), "the workspace shows");
    h.state_mut()
        .push(AppCommand::Experiment(E::SetTable(TableSetup {
            algorithms: vec![ACA],
            runs: 2000,
            seed: 1,
            statistic: Statistic::Best,
        })));
    h.run_steps(1);
    h.get_by_label("Run").click();
    // Frames run while the experiment does: none waits for it.
    let mut frames = 0;
    let t0 = Instant::now();
    while frames < 20 {
        let f = Instant::now();
        h.run_steps(1);
        // A frame that waited for the table would take the 2000 runs' time (~50 s in
        // a debug build); 10 s leaves room for a loaded CI machine.
        assert!(f.elapsed() < Duration::from_secs(10), "a frame waited");
        frames += 1;
    }
    // The table fills in as runs finish (frames go on meanwhile).
    while h
        .state()
        .experiments
        .table
        .as_ref()
        .is_some_and(|t| t.done < 2)
    {
        assert!(t0.elapsed() < Duration::from_secs(30), "no run finished");
        std::thread::sleep(Duration::from_millis(10));
        h.run_steps(1);
        frames += 1;
    }
    let t = h.state().experiments.table.as_ref().expect("started");
    assert_eq!(
        t.state,
        JobState::Running,
        "still running after {frames} frames"
    );
    assert!(t.done < t.total);
    let row = t.rows[0]
        .stats
        .clone()
        .expect("a row from the finished runs");
    assert_eq!(u64::from(row.runs), t.done);
    assert!(
        h.query_by_label_contains(" of 2000").is_some(),
        "the table shows the finished runs of 2000 while it runs"
    );
    assert!(t0.elapsed() < Duration::from_secs(30));
    h.get_by_label("Cancel").click();
    h.run_steps(1);
    let t0 = Instant::now();
    while !table_ended(h.state()) {
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "cancel did not stop it"
        );
        std::thread::sleep(Duration::from_millis(10));
        h.run_steps(1);
    }
    h.run_steps(1);
    let t = h.state().experiments.table.as_ref().expect("the table");
    assert_eq!(t.state, JobState::Cancelled("Cancelled".into()));
    assert!(
        t.done < t.total,
        "stopped before all runs: {} of {}",
        t.done,
        t.total
    );
    let done = t.done;
    // The finished runs stay in the table, in run order.
    assert_eq!(t.finished(0).count() as u64, done);
    assert!(h.query_by_label_contains("Cancelled").is_some());
    // It is stopped: nothing more arrives.
    std::thread::sleep(Duration::from_millis(200));
    h.run_steps(2);
    assert_eq!(
        h.state().experiments.table.as_ref().map(|t| t.done),
        Some(done)
    );
}

fn small_sweep() -> SweepSetup {
    SweepSetup {
        keys: [Some(Key::Alpha), None],
        ranges: ["1,3".into(), String::new()],
        algorithms: vec![IACA, Algorithm::Optimal],
        runs: 3,
        seed: 1,
        statistic: Statistic::Best,
    }
}

#[test]
fn a_sweep_equals_the_library_sweep_and_exports_its_schemas() {
    let (mut app, ctx) = IacaApp::headless();
    apply(&mut app, &ctx, [E::SetSweep(small_sweep()), E::RunSweep]);
    wait_headless(&mut app, sweep_ended);
    let s = app.experiments.sweep.as_ref().expect("a sweep");
    assert_eq!(s.state, JobState::Finished);
    let got = s.result.clone().expect("a result");
    // `iaca sweep paper.toml --vary colony.alpha=1,3 --algorithms iaca,optimal --runs 3 --seed 1`.
    let mut exp = Experiment::new(Scenario::paper(), vec![IACA, Algorithm::Optimal], 3, 1);
    exp.vary = vec![Vary::parse("colony.alpha=1,3").expect("vary")];
    let want = exp
        .prepare()
        .expect("prepared")
        .run(&|_| {}, &Default::default())
        .expect("ran");
    assert!(want.complete && want.points.len() == 2);
    assert!(want.points[0].results[0].found > 0);
    assert_eq!(untimed_sweep(got.clone()), untimed_sweep(want));
    assert_eq!(s.done(), 12, "progress counts every run");
    // Export writes the CLI's schemas.
    let dir = tempfile::tempdir().expect("a temp dir");
    let json = dir.path().join("s.json");
    let csv = dir.path().join("s.csv");
    apply(
        &mut app,
        &ctx,
        [
            E::ExportTo(What::Sweep, Format::Json, json.clone()),
            E::ExportTo(What::Sweep, Format::Csv, csv.clone()),
        ],
    );
    let read: SweepResult =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json written"))
            .expect("the sweep --json schema");
    assert_eq!(read, got);
    let text = std::fs::read_to_string(&csv).expect("csv written");
    assert_eq!(text, got.to_csv());
    assert_eq!(
        export_text(&app.experiments, What::Sweep, Format::Csv).expect("csv"),
        got.to_csv()
    );
    assert_eq!(app.message().map(|m| m.0), Some(MessageKind::Info));
    // Without a file dialog, Export offers the path field with a proposed name.
    app.set_file_dialog_blocker(Some("no dialog in this test".into()));
    apply(&mut app, &ctx, [E::Export(What::Sweep, Format::Csv)]);
    let prompt = app
        .experiments
        .export_prompt
        .as_ref()
        .expect("a path field");
    assert_eq!(prompt.text, "paper-sweep.csv");
    assert_eq!((prompt.what, prompt.format), (What::Sweep, Format::Csv));
}

#[test]
fn changing_the_scenario_cancels_the_experiment() {
    let (mut app, ctx) = IacaApp::headless();
    let setup = TableSetup {
        algorithms: vec![ACA],
        runs: 2000,
        seed: 1,
        statistic: Statistic::Best,
    };
    apply(&mut app, &ctx, [E::SetTable(setup), E::RunTable]);
    poll(&mut app);
    assert!(app.experiments.running());
    // A slider change of the colony parameters changes the scenario too.
    let mut p = app.doc.scenario.colony.clone();
    p.alpha = 1.5;
    app.push(AppCommand::Run(RunCommand::SetParams(Box::new(p))));
    app.apply(&ctx);
    poll(&mut app);
    let t = app.experiments.table.as_ref().expect("the table");
    assert_eq!(t.state, JobState::Cancelled(CANCELLED_BY_CHANGE.into()));
    assert_eq!(
        app.message(),
        Some((MessageKind::Warning, CANCELLED_BY_CHANGE))
    );
    wait_headless(&mut app, table_ended);
    let t = app.experiments.table.as_ref().expect("the table");
    assert!(t.done < t.total);
    // A sweep is cancelled by an edit of the scenario alike.
    let mut big = small_sweep();
    big.ranges[0] = "0.5:5:10".into();
    big.runs = 200;
    big.algorithms = vec![ACA];
    apply(&mut app, &ctx, [E::SetSweep(big), E::RunSweep]);
    assert!(app.experiments.running());
    app.push(AppCommand::Edit(EditCommand::Apply(
        iaca_app::edit::Edit::SetKeys(vec![(Key::MaxTurnDeg, 60.0)]),
    )));
    app.apply(&ctx);
    poll(&mut app);
    let s = app.experiments.sweep.as_ref().expect("the sweep");
    assert_eq!(s.state, JobState::Cancelled(CANCELLED_BY_CHANGE.into()));
    wait_headless(&mut app, sweep_ended);
    let s = app.experiments.sweep.as_ref().expect("the sweep");
    assert!(s.result.as_ref().is_some_and(|r| !r.complete));
}

fn harness() -> Harness<'static, IacaApp> {
    Harness::builder()
        .with_size(egui::vec2(1500.0, 920.0))
        .build_eframe(|cc| IacaApp::new(cc, Scenario::paper(), None).with_blocking_background())
}

/// Run frames until the sweep has its result.
fn wait_sweep(h: &mut Harness<'static, IacaApp>) {
    let t0 = Instant::now();
    while !sweep_ended(h.state()) {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the sweep did not end"
        );
        std::thread::sleep(Duration::from_millis(10));
        h.run_steps(1);
    }
    h.run_steps(3);
}

fn click_at(h: &mut Harness<'static, IacaApp>, pos: egui::Pos2) {
    h.event(egui::Event::PointerMoved(pos));
    h.step();
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: Default::default(),
        });
        h.step();
    }
    h.run_steps(2);
    h.state_mut().sync();
    h.run_steps(2);
}

#[test]
fn a_click_on_a_sweep_point_loads_it_into_the_live_colony() {
    let mut h = harness();
    h.run_steps(1);
    for c in [
        E::SetWorkspace(Workspace::Experiments),
        E::SetTab(Tab::Sweep),
        E::SetSweep(small_sweep()),
    ] {
        h.state_mut().push(AppCommand::Experiment(c));
    }
    h.run_steps(2);
    h.get_by_label("Run").click();
    wait_sweep(&mut h);
    assert!(h.query_by_label("Export CSV…").is_some());
    let drawn = h.state().experiments.drawn_points.clone();
    assert_eq!(drawn.len(), 2, "both points drawn");
    let result = h
        .state()
        .experiments
        .sweep
        .as_ref()
        .and_then(|s| s.result.clone())
        .expect("result");
    let (k, pos) = drawn[1];
    assert_eq!(result.points[k].set.get("colony.alpha"), Some(&3.0));
    assert_eq!(h.state().engine_params().alpha, 2.5);
    // Hovering shows the point's numbers, keys and algorithms named as the colony panel names them.
    assert!(
        h.query_by_label_contains("α  pheromone weight = 3\n")
            .is_none()
    );
    h.event(egui::Event::PointerMoved(pos));
    h.run_steps(2);
    let iaca = &result.points[k].results[0];
    let numbers = format!(
        "α  pheromone weight = 3\nIACA: {}/3 found, mean {:.2}",
        iaca.found,
        iaca.mean_km.expect("a mean")
    );
    assert!(
        h.query_by_label_contains(&numbers).is_some(),
        "hover shows {numbers}"
    );
    click_at(&mut h, pos);
    assert_eq!(
        h.state().engine_params().alpha,
        3.0,
        "loaded into the colony"
    );
    assert_eq!(h.state().doc.scenario.colony.alpha, 3.0);
    assert_eq!(h.state().experiments.workspace, Workspace::Colony);
    assert_eq!(h.state().iterations_done(), 0, "a new run at that point");
    assert!(
        h.state()
            .message()
            .is_some_and(|m| m.1.contains("α  pheromone weight = 3"))
    );
}

#[test]
fn a_click_on_a_heatmap_cell_loads_world_keys_as_one_undoable_edit() {
    let mut h = harness();
    h.run_steps(1);
    let setup = SweepSetup {
        keys: [Some(Key::Alpha), Some(Key::MaxTurnDeg)],
        ranges: ["1,3".into(), "45,90".into()],
        algorithms: vec![IACA],
        runs: 1,
        seed: 1,
        statistic: Statistic::Best,
    };
    for c in [
        E::SetWorkspace(Workspace::Experiments),
        E::SetTab(Tab::Sweep),
        E::SetSweep(setup),
        E::RunSweep,
    ] {
        h.state_mut().push(AppCommand::Experiment(c));
    }
    h.run_steps(1);
    wait_sweep(&mut h);
    let drawn = h.state().experiments.drawn_points.clone();
    assert_eq!(drawn.len(), 4, "a cell per point");
    let result = h
        .state()
        .experiments
        .sweep
        .as_ref()
        .and_then(|s| s.result.clone())
        .expect("result");
    // Point 1: alpha 1, max turn 90 (the first key outermost).
    let (k, pos) = drawn[1];
    assert_eq!(result.points[k].set.get("colony.alpha"), Some(&1.0));
    assert_eq!(
        result.points[k].set.get("aircraft.max_turn_deg"),
        Some(&90.0)
    );
    let before = h.state().doc.scenario.clone();
    h.event(egui::Event::PointerMoved(pos));
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("Max turn (°) = 90°, α  pheromone weight = 1\nIACA:")
            .is_some(),
        "hovering a cell shows its numbers"
    );
    click_at(&mut h, pos);
    let app = h.state();
    assert_eq!(app.doc.scenario.aircraft.max_turn_deg, 90.0);
    assert_eq!(app.doc.scenario.colony.alpha, 1.0);
    assert_eq!(app.engine_params().alpha, 1.0, "the live colony runs it");
    assert_eq!(app.edit.undo.undo_len(), 1, "one undo step");
    assert_eq!(app.experiments.workspace, Workspace::Colony);
    h.state_mut().push(AppCommand::Edit(EditCommand::Undo));
    h.run_steps(2);
    assert_eq!(h.state().doc.scenario, before);
}

/// Start Table 1 of ACA with 2000 runs (far more than a test waits for).
fn start_long_table(app: &mut IacaApp, ctx: &egui::Context) {
    let setup = TableSetup {
        algorithms: vec![ACA],
        runs: 2000,
        seed: 1,
        statistic: Statistic::Best,
    };
    apply(app, ctx, [E::SetTable(setup), E::RunTable]);
    poll(app);
    assert!(app.experiments.running());
}

/// Set the colony parameters as the left panel's sliders do, then poll.
fn set_params(app: &mut IacaApp, ctx: &egui::Context, edit: impl FnOnce(&mut iaca::ColonyParams)) {
    let mut p = app.doc.scenario.colony.clone();
    edit(&mut p);
    app.push(AppCommand::Run(RunCommand::SetParams(Box::new(p))));
    app.apply(ctx);
    poll(app);
}

#[test]
fn only_a_change_of_what_an_experiment_reads_cancels_it() {
    let (mut app, ctx) = IacaApp::headless();
    start_long_table(&mut app, &ctx);
    let started = app.doc.scenario.clone();
    // ACA ignores q0 and has no plus_* switches: the table stays valid.
    set_params(&mut app, &ctx, |p| p.q0 = 0.5);
    set_params(&mut app, &ctx, |p| p.plus_backtrack += 1);
    // Views, layers, the live colony's algorithm, seed and playback are not the table's.
    let mut layers = app.state.layers;
    layers.heatmap = !layers.heatmap;
    for c in [
        AppCommand::View(ViewCommand::SetLayers(layers)),
        AppCommand::View(ViewCommand::SetExaggeration(3.0)),
        AppCommand::View(ViewCommand::CameraTopDown),
        AppCommand::Run(RunCommand::SetAlgorithm(Variant::IacaPlus)),
        AppCommand::Run(RunCommand::SetSeed(7)),
        AppCommand::Run(RunCommand::Step),
    ] {
        app.push(c);
    }
    app.apply(&ctx);
    poll(&mut app);
    let t = app.experiments.table.as_ref().expect("the table");
    assert_eq!(t.state, JobState::Running, "nothing it reads changed");
    assert_eq!(t.scenario, started, "it keeps the scenario it started from");
    assert!(app.message().is_none_or(|m| m.0 != MessageKind::Warning));
    // α is read by ACA: the table is stale.
    set_params(&mut app, &ctx, |p| p.alpha = 1.5);
    let t = app.experiments.table.as_ref().expect("the table");
    assert_eq!(t.state, JobState::Cancelled(CANCELLED_BY_CHANGE.into()));
    wait_headless(&mut app, table_ended);
    // A sweep of α: the left panel's α is not the sweep's, nor is an ignored plus_* key.
    let mut sweep = small_sweep();
    sweep.ranges[0] = "0.5:5:10".into();
    sweep.runs = 200;
    sweep.algorithms = vec![IACA];
    apply(&mut app, &ctx, [E::SetSweep(sweep), E::RunSweep]);
    poll(&mut app);
    set_params(&mut app, &ctx, |p| p.alpha = 4.0);
    set_params(&mut app, &ctx, |p| p.plus_shortcut_legs += 1);
    let s = app.experiments.sweep.as_ref().expect("the sweep");
    assert_eq!(
        s.state,
        JobState::Running,
        "α is varied, plus_* ignored by IACA"
    );
    // β is held at the document's value: a change makes the sweep stale.
    set_params(&mut app, &ctx, |p| p.beta = 2.0);
    let s = app.experiments.sweep.as_ref().expect("the sweep");
    assert_eq!(s.state, JobState::Cancelled(CANCELLED_BY_CHANGE.into()));
    assert_eq!(
        app.message(),
        Some((MessageKind::Warning, CANCELLED_BY_CHANGE))
    );
    wait_headless(&mut app, sweep_ended);
}

#[test]
fn a_cancelled_table1_exports_its_finished_runs_marked_partial() {
    let (mut app, ctx) = IacaApp::headless();
    start_long_table(&mut app, &ctx);
    wait_headless(&mut app, |a| {
        a.experiments.table.as_ref().is_some_and(|t| t.done >= 2)
    });
    apply(&mut app, &ctx, [E::Cancel]);
    wait_headless(&mut app, table_ended);
    let t = app.experiments.table.as_ref().expect("the table");
    assert_eq!(t.state, JobState::Cancelled("Cancelled".into()));
    let done = t.done;
    assert!((2..2000).contains(&done), "{done} runs finished");
    let row = stats::ResultRecord::new(&t.stats(0).expect("stats of the finished runs"));
    let dir = tempfile::tempdir().expect("a temp dir");
    let (json, csv) = (dir.path().join("t.json"), dir.path().join("t.csv"));
    apply(
        &mut app,
        &ctx,
        [
            E::ExportTo(What::Table, Format::Json, json.clone()),
            E::ExportTo(What::Table, Format::Csv, csv.clone()),
        ],
    );
    assert_eq!(app.message().map(|m| m.0), Some(MessageKind::Info));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json written")).expect("JSON");
    assert_eq!(v["complete"], false, "marked partial");
    assert_eq!(v["runs"], 2000, "the runs asked for");
    assert_eq!(
        v["runs_finished"],
        serde_json::json!([{"algorithm": "aca", "runs": done}])
    );
    let rows: Vec<stats::ResultRecord> =
        serde_json::from_value(v["results"].clone()).expect("compare's rows");
    assert_eq!(rows, vec![row.clone()]);
    let text = std::fs::read_to_string(&csv).expect("csv written");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "algorithm,found,runs,mean_km,max_km,min_km,mean_ms,ants_reached_pct,sd_km,mean_ci95_km"
    );
    assert!(
        lines[1].starts_with(&format!("aca,{},{done},", row.found)),
        "the runs column holds the finished runs: {}",
        lines[1]
    );
    // The proposed file name says it is partial.
    app.set_file_dialog_blocker(Some("no dialog in this test".into()));
    apply(&mut app, &ctx, [E::Export(What::Table, Format::Json)]);
    let prompt = app
        .experiments
        .export_prompt
        .as_ref()
        .expect("a path field");
    assert_eq!(prompt.text, "paper-table1-partial.json");
}

/// The texts painted in `rect` (the galleys of text shapes).
fn painted_texts(h: &Harness<'static, IacaApp>, rect: egui::Rect) -> Vec<String> {
    h.output()
        .shapes
        .iter()
        .filter_map(|c| match &c.shape {
            egui::Shape::Text(t) if rect.contains(t.pos) => Some(t.galley.text().to_owned()),
            _ => None,
        })
        .collect()
}

/// Run a sweep of `setup` in the harness's Sweep tab until it ends.
fn run_sweep_ui(h: &mut Harness<'static, IacaApp>, setup: SweepSetup) {
    h.run_steps(1);
    for c in [
        E::SetWorkspace(Workspace::Experiments),
        E::SetTab(Tab::Sweep),
        E::SetSweep(setup),
        E::RunSweep,
    ] {
        h.state_mut().push(AppCommand::Experiment(c));
    }
    h.run_steps(1);
    wait_sweep(h);
}

#[test]
fn a_one_key_sweep_plot_labels_its_x_axis_with_the_values_and_the_unit() {
    let mut h = harness();
    run_sweep_ui(
        &mut h,
        SweepSetup {
            keys: [Some(Key::MaxTurnDeg), None],
            ranges: ["47,53,83".into(), String::new()],
            algorithms: vec![IACA],
            runs: 1,
            seed: 1,
            statistic: Statistic::Best,
        },
    );
    // The plot lies between the export buttons and the point's numbers.
    let top = h.get_by_label("Export CSV…").rect().bottom();
    let bottom = h.get_by_label_contains("Hover a point").rect().top();
    let below = egui::Rect::from_min_max(egui::pos2(0.0, top), egui::pos2(1500.0, bottom));
    let texts = painted_texts(&h, below);
    for value in ["47", "53", "83"] {
        assert!(
            texts.iter().any(|t| t == value),
            "the x-axis shows {value}: {texts:?}"
        );
    }
    assert!(
        texts.iter().any(|t| t == "Max turn (°)"),
        "the x-axis names the key with its unit: {texts:?}"
    );
}

#[test]
fn experiments_name_algorithms_and_keys_as_the_colony_panel_does() {
    let mut h = harness();
    run_sweep_ui(&mut h, small_sweep());
    let everything = painted_texts(&h, egui::Rect::EVERYTHING);
    for a in Algorithm::ALL {
        assert!(
            h.query_all_by_role_and_label(Role::CheckBox, a.label())
                .next()
                .is_some(),
            "a checkbox named {}",
            a.label()
        );
        assert!(
            !everything.iter().any(|t| t == a.name()),
            "`{}` is a command-line name",
            a.name()
        );
    }
    assert!(
        everything.iter().any(|t| t == Key::Alpha.label()),
        "the key picker and the axis say {}",
        Key::Alpha.label()
    );
    assert!(
        !everything.iter().any(|t| t.contains("colony.alpha")),
        "no command-line key path on screen: {everything:?}"
    );
    assert!(everything.iter().any(|t| t == "IACA mean (band: min–max)"));
    // Table 1: rows by the table's labels, the plots' legends by its short labels.
    h.state_mut()
        .push(AppCommand::Experiment(E::SetTable(TableSetup {
            algorithms: vec![Algorithm::Colony(Variant::FormerIaca), ACA],
            runs: 1,
            seed: 1,
            statistic: Statistic::Best,
        })));
    h.state_mut()
        .push(AppCommand::Experiment(E::SetTab(Tab::Table)));
    h.state_mut().push(AppCommand::Experiment(E::RunTable));
    h.run_steps(1);
    let t0 = Instant::now();
    while !table_ended(h.state()) {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the table did not end"
        );
        std::thread::sleep(Duration::from_millis(10));
        h.run_steps(1);
    }
    h.run_steps(2);
    // The central area only: the left panel's own menus name algorithms too.
    let central = egui::Rect::from_min_max(
        egui::pos2(h.get_by_label("Sweep").rect().left() - 80.0, 0.0),
        egui::pos2(1500.0, 920.0),
    );
    let everything = painted_texts(&h, central);
    for want in ["Conventional ACA", "ACA", "Former IACA"] {
        assert!(
            everything.iter().any(|t| t == want),
            "Table 1 shows {want}: {everything:?}"
        );
    }
    for name in ["aca", "former-iaca"] {
        assert!(!everything.iter().any(|t| t == name), "`{name}` on screen");
    }
}

#[test]
fn a_success_rate_line_under_another_stays_visible() {
    let mut h = harness();
    h.run_steps(1);
    // Former IACA is drawn first; IACA+ finds a path as often, so their lines overlap.
    let former = Algorithm::Colony(Variant::FormerIaca);
    let plus = Algorithm::Colony(Variant::IacaPlus);
    for c in [
        E::SetWorkspace(Workspace::Experiments),
        E::SetTable(TableSetup {
            algorithms: vec![former, plus],
            runs: 4,
            seed: 1,
            statistic: Statistic::Best,
        }),
        E::RunTable,
    ] {
        h.state_mut().push(AppCommand::Experiment(c));
    }
    h.run_steps(1);
    let t0 = Instant::now();
    while !table_ended(h.state()) {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the table did not end"
        );
        std::thread::sleep(Duration::from_millis(10));
        h.run_steps(1);
    }
    h.run_steps(3);
    let t = h.state().experiments.table.as_ref().expect("the table");
    let (a, b) = (&t.rows[0].success, &t.rows[1].success);
    let same = a.iter().zip(b).filter(|(x, y)| x == y).count();
    assert!(
        same * 2 > a.len(),
        "the rates agree on most iterations: {a:?} {b:?}"
    );
    // The plot: below its title, the legend row excluded.
    let title = h
        .get_by_label("Success rate per iteration (best path found so far)")
        .rect();
    let plot = egui::Rect::from_min_max(
        title.left_bottom() + egui::vec2(0.0, 40.0),
        egui::pos2(1500.0, title.bottom() + 250.0),
    );
    let img = h.render().expect("render");
    let ppp = img.width() as f32 / 1500.0;
    let count = |a: Algorithm| {
        let [r, g, b] = a.color_srgb();
        let mut n = 0;
        for y in (plot.top() * ppp) as u32..((plot.bottom() * ppp) as u32).min(img.height()) {
            for x in (plot.left() * ppp) as u32..((plot.right() * ppp) as u32).min(img.width()) {
                let p = img.get_pixel(x, y).0;
                if p[0].abs_diff(r) < 16 && p[1].abs_diff(g) < 16 && p[2].abs_diff(b) < 16 {
                    n += 1;
                }
            }
        }
        n
    };
    let (under, over) = (count(former), count(plus));
    assert!(over > 200, "IACA+'s line is drawn ({over} pixels)");
    assert!(
        under * 2 > over,
        "Former IACA's line shows beside IACA+'s: {under} against {over} pixels"
    );
}
