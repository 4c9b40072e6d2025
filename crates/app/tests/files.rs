//! Files: bundled scenarios, open and save (comments and layout kept), malformed files,
//! the unsaved-changes prompt, the no-dialog path field, drag and drop, large files
//! opened off the UI thread.

mod common;

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable as _;
use iaca::Scenario;
use iaca_app::{EditCommand, FileCommand};

use common::*;

#[test]
fn bundled_scenarios_open_from_the_menu() {
    let mut h = harness();
    h.run_steps(1);
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::OpenBundled("maze")));
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(h.state().doc.scenario.name, "maze");
    assert_eq!(
        h.state().run.engine().shared().world.scenario().name,
        "maze"
    );
}

#[test]
fn unsaved_changes_prompt_and_cancel_keeps_everything() {
    let mut h = harness();
    h.run_steps(2);
    edit(
        &mut h,
        iaca_app::edit::Edit::Delete(iaca_app::edit::Selection::Peak(0)),
    );
    let edited = h.state().doc.scenario.clone();
    assert_eq!(edited.peaks.len(), 7);
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::New));
    h.run_steps(4);
    cancel_prompt_keeps(&mut h, &edited);
    // Discard goes on with the new scenario.
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::New));
    h.run_steps(4);
    h.get_by_label("Discard").click();
    h.run_steps(2);
    assert!(h.state().doc.scenario.peaks.is_empty());
}

#[test]
fn save_and_open_round_trip_keeps_the_sliders() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("edited.toml");
    let mut h = harness();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "β  heuristic weight")
        .set_value_accesskit(3.0);
    h.run_steps(2);
    edit(
        &mut h,
        iaca_app::edit::Edit::Move(iaca_app::edit::Selection::Peak(3), [40.0, 60.0]),
    );
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::SaveTo(
            path.clone(),
        )));
    h.run_steps(2);
    assert!(!h.state().doc.dirty());
    let saved = Scenario::load(&path).expect("the saved file is a valid scenario");
    assert_eq!(saved, h.state().doc.scenario);
    assert!((saved.colony.beta - 3.0).abs() < 1e-9);
    assert_eq!(saved.peaks[3].center_km, [40.0, 60.0]);
    // Open it again in a fresh app: the same world.
    let mut h2 = harness();
    h2.run_steps(1);
    h2.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::Open(path.clone())));
    h2.run_steps(2);
    assert_eq!(h2.state().doc.scenario, saved);
    assert_eq!(h2.state().doc.path.as_deref(), Some(path.as_path()));
}

#[test]
fn a_malformed_file_shows_the_cli_error_and_keeps_the_scenario() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("bad.toml");
    std::fs::write(
        &path,
        iaca::scenario::PAPER_TOML.replacen("rho = 0.3", "rho = 1.5", 1),
    )
    .expect("write");
    let mut h = harness();
    h.run_steps(2);
    let before = h.state().doc.scenario.clone();
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::Open(path.clone())));
    h.run_steps(3);
    assert_eq!(h.state().doc.scenario, before);
    let expected = Scenario::load(&path).expect_err("bad file").to_string();
    assert!(expected.contains("`colony.rho` = 1.5: must be in (0.0, 1.0)"));
    assert!(
        h.query_by_label_contains(&expected).is_some(),
        "the window shows: {expected}"
    );
}

/// Guards that the process environment is the source of the switch and that the app reads
/// it at start: a copy of this test binary (no environment changes inside this process, which
/// would race other tests) is run with `DISPLAY` set, once with `IACA_NO_FILE_DIALOG=1`
/// (dialogs off, in `files::dialog_blocker()` and in a new app) and once without (allowed).
#[test]
fn the_no_dialog_switch_is_read_from_the_environment() {
    if std::env::var_os(CHILD_MARK).is_some() {
        let blocker = iaca_app::probe::dialog_blocker();
        let h = harness();
        assert_eq!(
            h.state().file_dialog_blocker().map(str::to_owned),
            blocker,
            "the app starts with the environment's answer"
        );
        if std::env::var_os("IACA_NO_FILE_DIALOG").is_some() {
            assert!(
                blocker
                    .as_deref()
                    .is_some_and(|w| w.contains("IACA_NO_FILE_DIALOG")),
                "switched off: {blocker:?}"
            );
        } else {
            assert_eq!(blocker, None, "a display and no switch: dialogs allowed");
        }
        return;
    }
    // An integration test's name is its function's name.
    let name = "the_no_dialog_switch_is_read_from_the_environment";
    let exe = std::env::current_exe().expect("the test binary");
    for switched_off in [true, false] {
        let mut cmd = std::process::Command::new(&exe);
        cmd.args([name, "--exact", "--test-threads=1", "--nocapture"])
            .env(CHILD_MARK, "1")
            .env("DISPLAY", ":0")
            .env_remove("WAYLAND_DISPLAY");
        if switched_off {
            cmd.env("IACA_NO_FILE_DIALOG", "1");
        } else {
            cmd.env_remove("IACA_NO_FILE_DIALOG");
        }
        let out = cmd.output().expect("run the test binary");
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && stdout.contains(&format!("test {name} ... ok")),
            "child with IACA_NO_FILE_DIALOG {}: {}\n{stdout}\n{}",
            if switched_off { "set" } else { "unset" },
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// Guards the no-dialog fallback through the app's own mechanism: with the detection's answer
/// for `IACA_NO_FILE_DIALOG=1` (a display present), File ▸ Save As… and Ctrl+O open the path
/// field (saying why), and the typed path is written, then opened.
#[test]
fn without_a_file_dialog_a_path_field_is_offered() {
    let mut h = harness();
    // What the app reads at start (see the_no_dialog_switch_is_read_from_the_environment);
    // set here rather than in the environment, which is shared by the tests running alongside.
    h.state_mut()
        .set_file_dialog_blocker(iaca_app::probe::dialog_blocker_in(fake_env(&[
            ("IACA_NO_FILE_DIALOG", "1"),
            ("DISPLAY", ":0"),
        ])));
    assert!(
        h.state().file_dialog_blocker().map(str::to_owned).is_some(),
        "dialogs off, so no real dialog can open in a test"
    );
    let why = "file dialogs are switched off (IACA_NO_FILE_DIALOG): type a path instead.";
    h.run_steps(2);
    edit(
        &mut h,
        iaca_app::edit::Edit::Delete(iaca_app::edit::Selection::Peak(1)),
    );
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("typed.toml");

    // Save As from the File menu.
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label("Save As… Ctrl+Shift+S").click();
    h.run_steps(3);
    assert!(
        h.query_by_label("Save scenario as").is_some(),
        "the save path field"
    );
    assert!(h.query_by_label_contains(why).is_some(), "it says why");
    replace_offered_path(&mut h, "paper.toml", &path, "Save");
    h.run_steps(3);
    let saved = Scenario::load(&path).expect("saved through the path field");
    assert_eq!(saved.peaks.len(), 7);
    assert_eq!(saved, h.state().doc.scenario);
    assert_eq!(h.state().doc.path.as_deref(), Some(path.as_path()));
    assert!(!h.state().doc.dirty());
    assert!(h.query_by_label("Save scenario as").is_none(), "closed");

    // Open with Ctrl+O: the field starts in the current file's folder; Enter confirms.
    let other = dir.path().join("maze.toml");
    let maze = Scenario::from_toml_str(iaca_app::BUNDLED[2].1, "maze.toml").expect("maze");
    maze.save(&other).expect("save maze");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.run_steps(3);
    assert!(
        h.query_by_label("Open scenario").is_some(),
        "the open path field"
    );
    assert!(h.query_by_label_contains(why).is_some(), "it says why");
    let field = h.get_by_role_and_label(Role::TextInput, "Path");
    assert_eq!(
        field.value(),
        Some(format!("{}/", dir.path().display())),
        "starts in the folder of the current file"
    );
    field.focus();
    h.run_steps(1);
    h.event(egui::Event::Text("maze.toml".into()));
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    settle(&mut h);
    assert_eq!(
        h.state().doc.scenario,
        maze,
        "opened through the path field"
    );
    assert_eq!(h.state().doc.path.as_deref(), Some(other.as_path()));
    assert!(h.query_by_label("Open scenario").is_none(), "closed");
}

/// The Open path field starts in the current file's folder with the keyboard in it:
/// typing goes after the folder at once, and an absolute path typed there opens that
/// path, not the folder followed by it.
#[test]
fn the_open_path_field_is_focused_and_takes_an_absolute_path() {
    let mut h = harness();
    h.state_mut()
        .set_file_dialog_blocker(iaca_app::probe::dialog_blocker_in(fake_env(&[
            ("IACA_NO_FILE_DIALOG", "1"),
            ("DISPLAY", ":0"),
        ])));
    h.run_steps(2);
    let (here, there) = (
        tempfile::tempdir().expect("tempdir"),
        tempfile::tempdir().expect("tempdir"),
    );
    let current = here.path().join("current.toml");
    Scenario::paper().save(&current).expect("save");
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::Open(
            current.clone(),
        )));
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(h.state().doc.path.as_deref(), Some(current.as_path()));
    let other = there.path().join("maze.toml");
    let maze = Scenario::from_toml_str(iaca_app::BUNDLED[2].1, "maze.toml").expect("maze");
    maze.save(&other).expect("save maze");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.run_steps(3);
    let field = h.get_by_role_and_label(Role::TextInput, "Path");
    assert_eq!(field.value(), Some(format!("{}/", here.path().display())));
    assert!(field.is_focused(), "the path field has the keyboard");
    // Typed straight away, without selecting the folder first.
    h.event(egui::Event::Text(other.display().to_string()));
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    settle(&mut h);
    assert_eq!(h.state().doc.path.as_deref(), Some(other.as_path()));
    assert_eq!(h.state().doc.scenario, maze, "the absolute path opened");
    assert!(
        h.query_by_label("Problem with the file").is_none(),
        "no file error"
    );
}

#[test]
fn dropping_a_toml_file_on_the_window_opens_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("dropped.toml");
    let mut maze = Scenario::from_toml_str(iaca_app::BUNDLED[2].1, "maze.toml").expect("maze");
    maze.name = "dropped maze".into();
    maze.save(&path).expect("save");
    let mut h = harness();
    h.run_steps(2);
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(DroppedPath(path.clone())));
    h.run_steps(3);
    settle(&mut h);
    assert_eq!(h.state().doc.scenario, maze);
    assert_eq!(h.state().doc.path.as_deref(), Some(path.as_path()));
    assert_eq!(
        h.state().run.engine().shared().world.scenario().name,
        "dropped maze"
    );
    assert!(
        h.state().state.recent_files.first() == Some(&path),
        "remembered as a recent file"
    );
}

#[test]
fn closing_with_unsaved_changes_asks_and_cancel_keeps_the_window() {
    let mut h = harness();
    h.run_steps(2);
    edit(
        &mut h,
        iaca_app::edit::Edit::Delete(iaca_app::edit::Selection::WindShear(2)),
    );
    let edited = h.state().doc.scenario.clone();
    h.input_mut()
        .viewports
        .entry(egui::ViewportId::ROOT)
        .or_default()
        .events
        .push(egui::ViewportEvent::Close);
    h.run_steps(4);
    cancel_prompt_keeps(&mut h, &edited);
    assert!(!h.state().closing_allowed(), "cancel keeps the window open");
}

/// Guards: "saved …" is an Info message, not shown in the error colour.
#[test]
fn saving_says_so_as_info() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("s.toml");
    let mut h = harness();
    h.run_steps(2);
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::SaveTo(
            path.clone(),
        )));
    h.run_steps(2);
    let (kind, text) = h.state().message().expect("a message after saving");
    assert!(text.starts_with("saved "), "{text}");
    assert_eq!(kind, iaca_app::MessageKind::Info);
    assert!(h.query_by_label_contains("saved ").is_some());
}

/// Guards that saving an edit of a commented, hand-formatted file keeps its
/// comments, key order and layout and rewrites only the edited value.
#[test]
fn saving_an_edit_keeps_the_files_comments_and_layout() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("hand.toml");
    let original = iaca::scenario::PAPER_TOML
        .replace("ceiling_km = 4.0", "ceiling_km = 4.0      # hand-set, keep")
        .replace("grid = [50, 50]", "grid = [50,50]")
        .replace(
            "[[wind_shear]]\ncenter_km = [34.6, 83.0]",
            "# the north cell\n[[wind_shear]]\ncenter_km = [34.6, 83.0]",
        );
    std::fs::write(&path, &original).expect("write");
    let mut h = harness();
    h.run_steps(1);
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::Open(path.clone())));
    h.run_steps(2);
    edit(
        &mut h,
        iaca_app::edit::Edit::Move(iaca_app::edit::Selection::Peak(3), [40.0, 60.0]),
    );
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::SaveTo(
            path.clone(),
        )));
    h.run_steps(2);
    let text = std::fs::read_to_string(&path).expect("saved");
    let expected = original.replace("center_km = [38.0, 67.8]", "center_km = [40.0, 60.0]");
    assert_eq!(text, expected);
    // And the next save, after another edit, writes over what was saved.
    edit(
        &mut h,
        iaca_app::edit::Edit::Move(iaca_app::edit::Selection::Peak(3), [41.0, 60.0]),
    );
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::SaveTo(
            path.clone(),
        )));
    h.run_steps(2);
    let text = std::fs::read_to_string(&path).expect("saved");
    assert_eq!(text, expected.replace("[40.0, 60.0]", "[41.0, 60.0]"));
}

/// Opening a large file builds its world on the loader thread: the frame that opens it
/// returns at once, the current scenario stays on screen with "Loading scenario…", and
/// the new one replaces it when its world is ready.
#[test]
fn opening_a_large_file_builds_its_world_off_the_ui_thread() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = paper_on_grid(dir.path(), 600);
    let mut h = harness();
    h.run_steps(2);
    h.state_mut().set_background(iaca_app::Background::Async);
    let t = std::time::Instant::now();
    h.run_steps(1);
    let plain_frame = t.elapsed();
    let t = std::time::Instant::now();
    Scenario::load_with_text(&path).expect("the file");
    let parse = t.elapsed();
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::Open(path.clone())));
    let t = std::time::Instant::now();
    h.run_steps(1);
    let open_frame = t.elapsed();
    assert!(
        h.state().loading().is_some(),
        "the world was built in the frame"
    );
    assert_eq!(h.state().doc.path, None, "the current document stays");
    assert_eq!(h.state().doc.world.nx(), 50);
    let end = std::time::Instant::now() + std::time::Duration::from_secs(120);
    let (mut frames, mut shown) = (0, false);
    while h.state().loading().is_some() && std::time::Instant::now() < end {
        std::thread::sleep(std::time::Duration::from_millis(10));
        h.run_steps(1);
        frames += 1;
        if h.state().loading().is_some() {
            shown |= h
                .query_by_label_contains("Loading scenario… (paper-600.toml)")
                .is_some();
        }
    }
    assert_eq!(h.state().doc.path.as_deref(), Some(path.as_path()));
    assert_eq!(h.state().doc.world.nx(), 600);
    assert!(frames <= 1 || shown, "the status line said it was loading");
    eprintln!(
        "600²: a frame before {plain_frame:?}; reading the file {parse:?}; the Open frame \
         {open_frame:?}; {frames} frames drawn while the world built"
    );
}

/// A scenario edited while another one loads keeps its edit: the load is dropped, with a warning.
#[test]
fn an_edit_during_a_load_keeps_the_edit() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = paper_on_grid(dir.path(), 600);
    let mut h = harness();
    h.run_steps(2);
    h.state_mut().set_background(iaca_app::Background::Async);
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::Open(path)));
    h.run_steps(1);
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Apply(
            iaca_app::edit::Edit::Move(iaca_app::edit::Selection::Peak(3), [40.0, 60.0]),
        )));
    h.run_steps(1);
    assert!(
        h.state().loading().is_some(),
        "the world was built in the frame"
    );
    h.state_mut().set_background(iaca_app::Background::Blocking);
    h.run_steps(2);
    assert!(h.state().loading().is_none());
    assert_eq!(h.state().doc.world.nx(), 50);
    assert_eq!(h.state().doc.scenario.peaks[3].center_km, [40.0, 60.0]);
    assert!(
        h.state()
            .message()
            .is_some_and(|(_, m)| m.contains("was not opened")),
        "{:?}",
        h.state().message()
    );
}

/// Guards opening a scenario of another grid after a run: no frame draws the old run's
/// tours on the new world (their nodes are not its nodes), and the new run shows.
#[test]
fn opening_another_grid_after_a_run_draws_only_the_new_run() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = paper_on_grid(dir.path(), 30);
    let mut h = harness();
    h.run_steps(2);
    run_to_end(&mut h);
    settle(&mut h);
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::Open(path)));
    for _ in 0..6 {
        h.step();
    }
    settle(&mut h);
    let app = h.state();
    assert_eq!(app.doc.world.nx(), 30);
    let n = app.doc.world.node_count();
    if let Some(snap) = app.shown_snapshot() {
        for t in &snap.tours {
            assert!(
                t.nodes.iter().all(|&v| (v as usize) < n),
                "a node of the old grid"
            );
        }
    }
}
