//! Side by side: the rival in lockstep with the colony, pinned parameters, the ghost of
//! the previous best, and a GIF of both.

mod common;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use iaca_app::{IacaApp, PresentCommand, RunCommand};

use common::*;

/// Guards side by side: with ACA as the rival, Run to end brings both timelines to 50
/// iterations; the rival's best is exactly a headless ACA colony's on the same world,
/// parameters and seed; the status line, the tour-length plot, the overlays and the
/// legend show both.
#[test]
fn side_by_side_runs_aca_in_lockstep_and_shows_both_results() {
    let mut h = harness();
    h.run_steps(2);
    side_by_side_on(&mut h);
    assert_eq!(
        h.state().rival.choice,
        iaca_app::RivalChoice::Algorithm(iaca_app::AlgorithmChoice::Aca),
        "ACA is the default rival"
    );
    run_both_to_end(&mut h);
    let app = h.state();
    let rival = app.rival.run().expect("the rival runs");
    assert_eq!((app.iterations_done(), rival.iterations_done()), (50, 50));
    assert_eq!(
        rival.history().len(),
        app.run.history().len(),
        "one timeline each"
    );

    // Determinism: the same world, variant, parameters and seed, headless.
    let mut colony = iaca::Colony::new(
        app.doc.world.clone(),
        iaca::Variant::Aca,
        app.doc.scenario.colony.clone(),
        app.state.seed,
    )
    .expect("a colony");
    let headless = colony.run_to_end().cloned().expect("ACA finds a path");
    let theirs = rival
        .shown_snapshot()
        .and_then(|s| s.best.clone())
        .expect("the rival's best");
    assert_eq!(theirs.nodes, headless.nodes);
    assert!((theirs.length_km - headless.length_km).abs() < 1e-12);
    let mine = app
        .shown_snapshot()
        .and_then(|s| s.best.clone())
        .expect("the colony's best");

    // The status line: both lengths.
    for text in [
        format!("IACA best {:.2} km", mine.length_km),
        format!("ACA best {:.2} km", theirs.length_km),
    ] {
        assert!(
            h.query_by_label_contains(&text).is_some(),
            "the status line says {text:?}"
        );
    }
    // The plot: two best-so-far curves over 50 iterations, named in its legend.
    let curves = iaca_app::probe::length_curves(app);
    assert_eq!(curves.len(), 2, "two curves");
    assert_eq!(curves[0].0, "IACA best so far");
    assert_eq!(curves[1].0, "ACA best so far");
    // One colour per algorithm: the engine table's, as in the Experiments workspace.
    let table = |a: iaca::Variant| {
        let [r, g, b] = iaca::Algorithm::Colony(a).color_srgb();
        egui::Color32::from_rgb(r, g, b)
    };
    assert_eq!(
        (curves[0].1, curves[1].1),
        (table(iaca::Variant::Iaca), table(iaca::Variant::Aca))
    );
    for (name, _, points) in &curves {
        // One point per iteration from the first path found on.
        assert_eq!(
            points.last().map(|p| p[0]),
            Some(50.0),
            "{name} reaches the last iteration"
        );
        assert!(
            points
                .windows(2)
                .all(|w| w[1][0] == w[0][0] + 1.0 && w[1][1] <= w[0][1]),
            "{name}: one point per iteration, never rising"
        );
        assert!(
            h.query_by_label(name).is_some(),
            "the plot's legend names {name:?}"
        );
    }
    assert_eq!(
        curves[1].2.last().map(|p| p[1]),
        Some(theirs.length_km),
        "the rival's curve ends at its best"
    );
    // Hovering a point of either curve names that curve and gives its value.
    let transform = app
        .view
        .lengths_plot_transform()
        .expect("the plot is drawn");
    let points: Vec<(String, [f64; 2])> = curves
        .iter()
        .map(|(name, _, pts)| (name.clone(), pts[pts.len() / 2]))
        .collect();
    for (name, p) in points {
        let at = transform.position_from_point(&egui_plot::PlotPoint::new(p[0], p[1]));
        h.hover_at(at);
        h.run_steps(3);
        let texts = painted_texts(&h);
        assert!(
            texts
                .iter()
                .any(|(_, t)| t.contains(&name) && t.contains(&format!("{:.2} km", p[1]))),
            "hovering {name} at {p:?} shows it: {:?}",
            texts.iter().map(|(_, t)| t).collect::<Vec<_>>()
        );
    }
    let app = h.state();
    // Two panes: the rival's draws its own colony (its best path in its colour, its
    // pheromone), the colony's pane only the colony's.
    let (rival_pane, _) = app.view.pane_overlays(iaca_app::Pane::Rival);
    assert_eq!(
        rival_pane.rival_best,
        Some(iaca_render::path_polyline(&app.doc.world, &theirs.nodes))
    );
    assert_eq!(rival_pane.best, None);
    assert_eq!(app.view.overlays().rival_best, None);
    assert_eq!(
        app.view.overlays().best,
        Some(iaca_render::path_polyline(&app.doc.world, &mine.nodes))
    );
    let heat = |o: &iaca_render::Overlays| o.pheromone.clone().expect("a heatmap");
    assert_ne!(
        heat(rival_pane),
        heat(app.view.overlays()),
        "each pane shows its colony's pheromone"
    );
    assert_eq!(
        iaca_app::probe::pane_titles(app),
        ["IACA".to_owned(), "ACA".to_owned()]
    );
    for title in ["IACA", "ACA"] {
        assert!(
            h.query_all_by_role_and_label(Role::Label, title)
                .next()
                .is_some(),
            "a pane is titled {title:?}"
        );
    }
    // The successes and altitude plots show both colonies, each in its colour.
    let bars = iaca_app::probe::success_series(app);
    let names: Vec<&str> = bars.iter().map(|(n, _, _)| n.as_str()).collect();
    assert_eq!(names, ["IACA reached the goal", "ACA reached the goal"]);
    let counts = |r: &iaca_app::RunState| -> Vec<[f64; 2]> {
        r.history()
            .iter()
            .filter_map(|s| s.report.as_ref())
            .map(|r| [f64::from(r.iteration), f64::from(r.succeeded)])
            .collect()
    };
    assert_eq!(bars[0].2, counts(&app.run));
    assert_eq!(bars[1].2, counts(app.rival.run().expect("the rival runs")));
    assert_eq!(bars[1].1, table(iaca::Variant::Aca));
    let (rival_pane, _) = app.view.pane_overlays(iaca_app::Pane::Rival);
    assert_eq!(
        rival_pane.rival_rgb,
        Some(iaca::Algorithm::Colony(iaca::Variant::Aca).color_srgb()),
        "the rival's path is drawn in ACA's colour"
    );
    let profiles = iaca_app::probe::profile_series(app);
    assert_eq!(profiles.len(), 2, "both best paths' altitude profiles");
    for ((name, _, points), best) in profiles.iter().zip([&mine, &theirs]) {
        let end = points.last().expect("points")[0];
        assert!(
            (end - best.length_km).abs() < 1e-6 * best.length_km,
            "{name} runs the length of its path: {end} km against {} km",
            best.length_km
        );
        assert_eq!(points.len(), best.nodes.len());
    }
    for label in ["IACA best", "ACA best"] {
        assert!(
            h.query_all_by_label(label).next().is_some(),
            "the legend has {label:?}"
        );
    }
    // Presentation mode's overlay gives the rival's result too.
    let rival_text = format!("ACA best {:.2} km (", theirs.length_km);
    h.state_mut()
        .push(iaca_app::AppCommand::Present(PresentCommand::SetOn(true)));
    h.run_steps(3);
    assert!(
        h.query_by_label_contains(&rival_text).is_some(),
        "the presentation overlay says {rival_text:?}"
    );
    for title in ["IACA", "ACA"] {
        assert!(
            h.query_all_by_role_and_label(Role::Label, title)
                .next()
                .is_some(),
            "presentation mode shows the pane titled {title:?}"
        );
    }
    let main_rect = h.state().view.view3d_rect().expect("the 3D view");
    let full = h.ctx.content_rect();
    assert!(
        main_rect.width() < 0.55 * full.width(),
        "the colony's pane is one of two: {main_rect:?} in {full:?}"
    );
    h.state_mut()
        .push(iaca_app::AppCommand::Present(PresentCommand::SetOn(false)));
    h.run_steps(3);
    // Scrubbing shows the same iteration in both.
    h.state_mut()
        .push(iaca_app::AppCommand::Run(RunCommand::ShowIteration(Some(
            10,
        ))));
    h.run_steps(2);
    let app = h.state();
    let k = app.iteration_shown();
    let shown = app.rival.shown_snapshot(Some(k)).map(|s| s.iteration);
    assert_eq!((k, shown), (10, Some(10)));
    assert_eq!(
        iaca_app::probe::viewed_iteration_marked(app),
        Some(10),
        "the plots mark the iteration viewed"
    );
    let rival_snap = app
        .pane_snapshot(iaca_app::Pane::Rival)
        .map(|s| s.iteration);
    assert_eq!(rival_snap, Some(10), "the rival's pane shows iteration 10");
    // Off: the rival and its path go.
    h.get_by_label("Side by side").click();
    h.run_steps(3);
    assert!(!h.state().rival.on());
    assert_eq!(h.state().view.overlays().rival_best, None);
    assert_eq!(
        h.state()
            .view
            .pane_overlays(iaca_app::Pane::Rival)
            .0
            .rival_best,
        None,
        "the second pane is gone"
    );
}

/// Guards the pinned set: pinned, the rival keeps its parameters when a slider moves
/// afterwards (only the colony on screen takes the change), and says what is pinned.
#[test]
fn pinned_parameters_stay_when_a_slider_moves() {
    use iaca_app::RivalChoice;
    let mut h = harness();
    h.run_steps(2);
    side_by_side_on(&mut h);
    h.state_mut()
        .push(iaca_app::AppCommand::Run(RunCommand::SetRival(
            RivalChoice::Pinned,
        )));
    h.run_steps(2);
    h.get_by_label("Pin current parameters").click();
    h.run_steps(2);
    settle(&mut h);
    assert!(
        h.query_by_label_contains("IACA · α 2.5 ").is_some(),
        "the pinned set's summary shows"
    );
    h.get_by_role_and_label(Role::Slider, "α  pheromone weight")
        .set_value_accesskit(1.25);
    h.run_steps(2);
    settle(&mut h);
    let app = h.state();
    let rival = app.rival.run().expect("the rival runs");
    assert!(
        (app.engine_params().alpha - 1.25).abs() < 1e-9,
        "main changed"
    );
    assert!(
        (rival.engine_params().alpha - 2.5).abs() < 1e-12,
        "the pinned rival keeps α = 2.5, has {}",
        rival.engine_params().alpha
    );
    assert_eq!(app.rival.pinned.as_ref().map(|p| p.params.alpha), Some(2.5));
    // Following the current parameters instead, the rival takes the next change.
    h.state_mut()
        .push(iaca_app::AppCommand::Run(RunCommand::SetRival(
            RivalChoice::Algorithm(iaca_app::AlgorithmChoice::Aca),
        )));
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "α  pheromone weight")
        .set_value_accesskit(1.5);
    h.run_steps(2);
    settle(&mut h);
    let rival = h.state().rival.run().expect("the rival runs");
    assert!((rival.engine_params().alpha - 1.5).abs() < 1e-9);
}

/// Guards the ghost: after a parameter change the previous best path stays as the ghost
/// (equal to the best before the change), drawn and named in the legend; its layer hides
/// it; an edit of the world drops it (the old path may cross the edit).
#[test]
fn the_ghost_is_the_previous_best_after_a_parameter_change() {
    let mut h = harness();
    h.run_steps(2);
    run_to_end(&mut h);
    assert!(h.state().ghost.is_none(), "no ghost before any change");
    let before = h
        .state()
        .shown_snapshot()
        .and_then(|s| s.best.clone())
        .expect("a best path");
    h.get_by_role_and_label(Role::Slider, "q0  exploitation")
        .set_value_accesskit(0.5);
    h.run_steps(2);
    settle(&mut h);
    let app = h.state();
    let ghost = app.ghost.clone().expect("a ghost after the change");
    assert_eq!(ghost.nodes, before.nodes);
    assert_eq!(ghost.length_km, before.length_km);
    assert_eq!(
        app.view.overlays().ghost,
        Some(iaca_render::path_polyline(&app.doc.world, &before.nodes))
    );
    assert!(
        h.query_all_by_label(iaca_app::probe::GHOST_LABEL)
            .next()
            .is_some(),
        "the legend names the ghost"
    );
    // The layer toggle hides it.
    h.get_by_label("Ghost of the previous run").click();
    h.run_steps(3);
    assert_eq!(h.state().view.overlays().ghost, None);
    assert!(
        h.query_all_by_label(iaca_app::probe::GHOST_LABEL)
            .next()
            .is_none()
    );
    h.get_by_label("Ghost of the previous run").click();
    h.run_steps(3);
    assert!(h.state().view.overlays().ghost.is_some());
    // A seed change keeps the latest best as the ghost too.
    h.state_mut()
        .push(iaca_app::AppCommand::Run(RunCommand::SetSeed(2)));
    h.run_steps(2);
    settle(&mut h);
    assert!(
        h.state().view.overlays().ghost.is_some(),
        "kept across the seed change"
    );
    // A world edit drops it.
    edit(
        &mut h,
        iaca_app::edit::Edit::AddPeak(iaca::scenario::Peak {
            center_km: [30.0, 30.0],
            height_km: 2.0,
            spread_km: [5.0, 5.0],
        }),
    );
    settle(&mut h);
    assert_eq!(
        h.state().view.overlays().ghost,
        None,
        "not on the edited world"
    );
}

/// Guards the lockstep: Step, a seed change, an algorithm change, Reset and a world edit
/// act on the rival too, so both timelines stay at the same iteration over the same
/// world and seed; a new rival choice catches up to the colony's iteration.
#[test]
fn the_rival_follows_every_playback_and_restart() {
    use iaca_app::AppCommand;
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Step").click();
    h.run_steps(1);
    settle(&mut h);
    // Turned on at iteration 1: the rival catches up.
    side_by_side_on(&mut h);
    let done = |h: &Harness<'static, IacaApp>| {
        let app = h.state();
        (
            app.iterations_done(),
            app.rival.run().map(iaca_app::RunState::iterations_done),
        )
    };
    assert_eq!(done(&h), (1, Some(1)), "caught up on start");
    for _ in 0..2 {
        h.get_by_label("Step").click();
        h.run_steps(1);
    }
    settle(&mut h);
    assert_eq!(done(&h), (3, Some(3)), "Step steps both");
    h.state_mut().push(AppCommand::Run(RunCommand::SetRival(
        iaca_app::RivalChoice::Algorithm(iaca_app::AlgorithmChoice::FormerIaca),
    )));
    h.run_steps(1);
    settle(&mut h);
    assert_eq!(done(&h), (3, Some(3)), "a new rival catches up");
    assert_eq!(
        h.state().rival.run().map(|r| r.engine().shared().variant),
        Some(iaca::Variant::FormerIaca)
    );
    h.state_mut().push(AppCommand::Run(RunCommand::SetSeed(5)));
    h.run_steps(1);
    settle(&mut h);
    assert_eq!(done(&h), (0, Some(0)), "a seed change restarts both");
    assert_eq!(
        h.state().rival.run().map(|r| r.engine().shared().seed),
        Some(5)
    );
    h.get_by_label("Step").click();
    h.run_steps(1);
    settle(&mut h);
    h.state_mut().push(AppCommand::Run(RunCommand::SetAlgorithm(
        iaca_app::AlgorithmChoice::Aca,
    )));
    h.run_steps(1);
    settle(&mut h);
    assert_eq!(done(&h), (0, Some(0)), "an algorithm change restarts both");
    h.get_by_label("Step").click();
    h.run_steps(1);
    settle(&mut h);
    h.get_by_label("Reset").click();
    h.run_steps(1);
    settle(&mut h);
    assert_eq!(done(&h), (0, Some(0)), "Reset restarts both");
    edit(
        &mut h,
        iaca_app::edit::Edit::AddPeak(iaca::scenario::Peak {
            center_km: [30.0, 30.0],
            height_km: 2.0,
            spread_km: [5.0, 5.0],
        }),
    );
    settle(&mut h);
    let app = h.state();
    let rival_world = app.rival.run().map(|r| r.engine().shared().world.clone());
    assert!(
        rival_world.is_some_and(|w| std::sync::Arc::ptr_eq(&w, &app.doc.world)),
        "the rival runs on the edited world"
    );
    // Play after the end starts both over.
    run_both_to_end(&mut h);
    let ids = |h: &Harness<'static, IacaApp>| {
        let app = h.state();
        (app.run.run_id(), app.rival.run().map(|r| r.run_id()))
    };
    let (main_id, rival_id) = ids(&h);
    h.get_by_label("Play").click();
    h.run_steps(1);
    h.state_mut().push(AppCommand::Run(RunCommand::Pause));
    h.run_steps(1);
    settle(&mut h);
    let (main_now, rival_now) = ids(&h);
    assert!(
        main_now != main_id && rival_now != rival_id,
        "both restarted"
    );
    let (a, b) = done(&h);
    assert!(
        a < 50 && b.is_some_and(|b| b < 50),
        "both start over: {a}, {b:?}"
    );
}

/// Guards the GIF of a side-by-side run: its frames draw the rival's best path in
/// ACA's colour (the 3D view's overlays, frame by frame), and a GIF of the same run
/// without the rival has no such pixels.
#[test]
fn record_gif_of_a_side_by_side_run_draws_the_rival() {
    use iaca_app::RecordCommand;
    let dir = tempfile::tempdir().expect("tempdir");
    let mut h = harness();
    h.run_steps(2);
    side_by_side_on(&mut h);
    run_both_to_end(&mut h);
    assert!(
        h.state()
            .rival
            .shown_snapshot(None)
            .is_some_and(|s| s.best.is_some()),
        "the rival found a path"
    );
    // The heatmap's orange (its upper middle) would count as the rival's colour.
    h.get_by_label("Pheromone heatmap").click();
    h.run_steps(2);
    let rival_pixels = |h: &mut Harness<'static, IacaApp>, name: &str| -> Option<usize> {
        let path = dir.path().join(name);
        // The last frame is what is checked: record the run's last iterations only.
        let mut settings = iaca_app::probe::default_gif_settings(h.state());
        settings.iterations[0] = settings.iterations[1].saturating_sub(2);
        h.state_mut()
            .push(iaca_app::AppCommand::Record(RecordCommand::RecordTo(
                path.clone(),
                settings,
            )));
        h.run_steps(1);
        finish_recording(h);
        recorded_message(h)?;
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options
            .read_info(std::fs::File::open(&path).expect("the GIF"))
            .expect("a GIF");
        let mut last = Vec::new();
        while let Some(frame) = decoder.read_next_frame().expect("a frame") {
            last = frame.buffer.to_vec();
        }
        let [r, g, b] = iaca::Algorithm::Colony(iaca::Variant::Aca).color_srgb();
        Some(
            last.chunks_exact(4)
                .filter(|p| {
                    p[0].abs_diff(r) <= 24 && p[1].abs_diff(g) <= 24 && p[2].abs_diff(b) <= 24
                })
                .count(),
        )
    };
    let Some(with) = rival_pixels(&mut h, "both.gif") else {
        return;
    };
    h.get_by_label("Side by side").click();
    h.run_steps(2);
    settle(&mut h);
    assert!(!h.state().rival.on());
    let without = rival_pixels(&mut h, "alone.gif").expect("recorded");
    assert!(
        with >= 200 && without * 10 < with,
        "rival-coloured pixels in the last frame: {with} with the rival, {without} without"
    );
}

/// Guards iaca-plus in the app: it is in the algorithm menu and in side by side against
/// the paper's IACA, where its best is exactly a headless `iaca-plus` colony's on the same
/// world, parameters and seed, and the status line names it.
#[test]
fn iaca_plus_runs_side_by_side_against_the_papers_iaca() {
    let mut h = harness();
    h.run_steps(2);
    side_by_side_on(&mut h);
    h.state_mut()
        .push(iaca_app::AppCommand::Run(RunCommand::SetRival(
            iaca_app::RivalChoice::Algorithm(iaca_app::AlgorithmChoice::IacaPlus),
        )));
    h.run_steps(2);
    settle(&mut h);
    run_both_to_end(&mut h);
    let app = h.state();
    let rival = app.rival.run().expect("the rival runs");
    let mut colony = iaca::Colony::new(
        app.doc.world.clone(),
        iaca::Variant::IacaPlus,
        app.doc.scenario.colony.clone(),
        app.state.seed,
    )
    .expect("a colony");
    let headless = colony
        .run_to_end()
        .cloned()
        .expect("iaca-plus finds a path");
    let theirs = rival
        .shown_snapshot()
        .and_then(|s| s.best.clone())
        .expect("the rival's best");
    assert_eq!(theirs.nodes, headless.nodes);
    assert_eq!(
        iaca::verify::check_path(&app.doc.world, &theirs.nodes),
        Ok(())
    );
    assert!(
        h.query_by_label_contains(&format!("IACA+ best {:.2} km", theirs.length_km))
            .is_some(),
        "the status line names it"
    );
}
