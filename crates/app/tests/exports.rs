//! File → Export path… and Scenario properties…: the best path shown written through the
//! path field, nothing to export, the geo reference.

mod common;

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable as _;
use iaca::Scenario;
use iaca_app::{EditCommand, FileCommand, RunCommand};

use common::*;

#[test]
fn export_path_through_the_path_field_writes_the_best_path_shown() {
    let mut h = harness();
    h.state_mut()
        .set_file_dialog_blocker(iaca_app::probe::dialog_blocker_in(fake_env(&[
            ("IACA_NO_FILE_DIALOG", "1"),
            ("DISPLAY", ":0"),
        ])));
    h.run_steps(2);
    for _ in 0..3 {
        h.state_mut()
            .push(iaca_app::AppCommand::Run(RunCommand::Step));
        h.run_steps(1);
        settle(&mut h);
    }
    let best = h
        .state()
        .shown_snapshot()
        .and_then(|s| s.best.clone())
        .expect("a best path after 3 iterations");
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("typed.geojson");
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label_contains("Export path…").click();
    h.run_steps(4);
    replace_offered_path(&mut h, "paper.plan", &path, "Export");
    h.run_steps(2);
    let message = h.state().message().map(|(_, t)| t.to_owned());
    assert!(
        message
            .as_deref()
            .is_some_and(|m| m.starts_with("exported the path to") && m.contains("typed.geojson")),
        "{message:?}"
    );
    let text = std::fs::read_to_string(&path).expect("the export");
    let gj: geojson::GeoJson = text.parse().expect("GeoJSON");
    let geojson::GeoJson::FeatureCollection(fc) = gj else {
        panic!("not a FeatureCollection")
    };
    let line = fc
        .features
        .iter()
        .find_map(|f| match f.geometry.as_ref().map(|g| &g.value) {
            Some(geojson::GeometryValue::LineString { coordinates }) => Some(coordinates.clone()),
            _ => None,
        })
        .expect("the path");
    let world = h.state().doc.world.clone();
    let geo = h.state().doc.scenario.geo.expect("the paper's [geo]");
    let want = world.waypoints_km(&best.nodes);
    assert_eq!(line.len(), want.len());
    for (p, w) in line.iter().zip(&want) {
        let g = geo.to_geo(*w);
        assert!((p[0] - g.lon_deg).abs() < 1e-9 && (p[1] - g.lat_deg).abs() < 1e-9);
        assert!((p[2] - g.alt_amsl_m).abs() < 1e-6);
    }
    // An unknown extension: said in the error window, nothing written.
    let bad = dir.path().join("p.gpx");
    h.state_mut()
        .push(iaca_app::AppCommand::Export(iaca_app::ExportCommand::To(
            bad.clone(),
        )));
    h.run_steps(2);
    assert!(
        h.state()
            .file_error()
            .is_some_and(|e| e.contains(".plan, .waypoints, .geojson, .kml, .csv")),
        "{:?}",
        h.state().file_error()
    );
    assert!(!bad.exists());
}

#[test]
fn export_before_any_path_says_so_and_writes_nothing() {
    let mut h = harness();
    h.run_steps(2);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("p.csv");
    h.state_mut()
        .push(iaca_app::AppCommand::Export(iaca_app::ExportCommand::To(
            path.clone(),
        )));
    h.run_steps(2);
    let message = h.state().message().map(|(_, t)| t.to_owned());
    assert!(
        message
            .as_deref()
            .is_some_and(|m| m.starts_with("No path yet")),
        "{message:?}"
    );
    assert!(!path.exists());
}

#[test]
fn scenario_properties_edit_the_geo_reference_without_restarting_the_run() {
    let mut h = harness();
    h.run_steps(2);
    h.state_mut()
        .push(iaca_app::AppCommand::Run(RunCommand::Step));
    h.run_steps(1);
    settle(&mut h);
    let generation = h.state().doc.generation;
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label_contains("Scenario properties…").click();
    h.run_steps(3);
    assert!(h.state().properties_open());
    let field = h.get_by_role_and_label(Role::TextInput, "Latitude (°)");
    assert_eq!(field.value().as_deref(), Some("46.55"));
    field.focus();
    h.run_steps(1);
    press_command(&mut h, egui::Key::A);
    h.event(egui::Event::Text("-16.5".into()));
    h.run_steps(2);
    h.get_by_label("Apply").click();
    h.run_steps(2);
    assert!(!h.state().properties_open());
    let message = h.state().message().map(|(_, t)| t.to_owned());
    assert_eq!(
        message.as_deref(),
        Some("geo reference: -16.5°, 7.98°, 650 m AMSL")
    );
    let geo = h.state().doc.scenario.geo.expect("geo");
    assert_eq!(geo.origin_lat_deg, -16.5);
    assert_eq!(geo.origin_lon_deg, 7.98);
    assert_eq!(h.state().doc.generation, generation, "no new world");
    assert_eq!(h.state().iterations_done(), 1, "the run goes on");
    // Saved with the scenario, over the opened text.
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("g.toml");
    h.state_mut()
        .push(iaca_app::AppCommand::File(FileCommand::SaveTo(
            path.clone(),
        )));
    h.run_steps(2);
    let saved = Scenario::load(&path).expect("saved");
    assert_eq!(saved.geo, Some(geo));
    // One undo step; an out-of-range value is refused with the file's message.
    h.state_mut()
        .push(iaca_app::AppCommand::Edit(EditCommand::Undo));
    h.run_steps(2);
    assert_eq!(
        h.state().doc.scenario.geo.map(|g| g.origin_lat_deg),
        Some(46.55)
    );
    h.state_mut().push(iaca_app::AppCommand::Export(
        iaca_app::ExportCommand::SetGeo(Some(iaca::geo::GeoRef {
            origin_lat_deg: 95.0,
            origin_lon_deg: 0.0,
            origin_amsl_m: 0.0,
        })),
    ));
    h.run_steps(2);
    let message = h.state().message().map(|(_, t)| t.to_owned());
    assert!(
        message
            .as_deref()
            .is_some_and(|m| m.contains("`geo.origin_lat_deg` = 95.0: must be in [-90.0, 90.0]")),
        "{message:?}"
    );
    assert_eq!(
        h.state().doc.scenario.geo.map(|g| g.origin_lat_deg),
        Some(46.55)
    );
}

/// Replace the text of the field labelled `label` with `text` and press Enter.
fn enter_into(h: &mut egui_kittest::Harness<'static, iaca_app::IacaApp>, label: &str, text: &str) {
    h.get_by_role_and_label(Role::TextInput, label).focus();
    h.run_steps(1);
    press_command(h, egui::Key::A);
    h.event(egui::Event::Text(text.to_owned()));
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
}

/// Scenario properties edit the name, the grid, the extent and every `[space]` and
/// `[aircraft]` key of the engine's table, each field beside its allowed range: a field
/// left with a new value is one edit and one undo step, a value outside its range is
/// refused with the file's message, and a text that is not a number names its field.
#[test]
fn scenario_properties_edit_the_grid_extent_ceiling_and_aircraft() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label_contains("Scenario properties…").click();
    h.run_steps(3);
    let labels = [
        ("Name", "paper"),
        ("Grid nodes x", "50"),
        ("Grid nodes y", "50"),
        ("Extent x (km)", "100"),
        ("Extent y (km)", "100"),
        ("Base altitude (km)", "0"),
        ("Ceiling (km)", "4"),
        ("Clearance (km)", "0.3"),
        ("Max turn (°)", "45"),
        ("Max climb (°)", "15"),
        ("Max dive (°)", "20"),
        ("Max range (km)", "250"),
    ];
    for (label, value) in labels {
        let field = h.get_by_role_and_label(Role::TextInput, label);
        assert_eq!(field.value().as_deref(), Some(value), "{label}");
    }
    for range in ["[2, 4000] nodes", "(0.0, 180.0] °", "(0.0, 2000.0] km"] {
        assert!(
            h.query_all_by_label(range).count() >= 1,
            "the range {range}"
        );
    }
    let undo_len =
        |h: &egui_kittest::Harness<'static, iaca_app::IacaApp>| h.state().edit.undo.undo_len();
    type Holds = fn(&Scenario) -> bool;
    let edits: [(&str, &str, Holds); 7] = [
        ("Name", "valley run", |s| s.name == "valley run"),
        ("Grid nodes x", "60", |s| s.space.grid == [60, 50]),
        ("Extent y (km)", "120", |s| {
            s.space.extent_km == [100.0, 120.0]
        }),
        ("Ceiling (km)", "4.5", |s| s.space.ceiling_km == 4.5),
        ("Base altitude (km)", "0.25", |s| {
            s.space.base_altitude_km == 0.25
        }),
        ("Max turn (°)", "60", |s| s.aircraft.max_turn_deg == 60.0),
        ("Max range (km)", "300", |s| {
            s.aircraft.max_range_km == 300.0
        }),
    ];
    for (k, (label, text, holds)) in edits.iter().enumerate() {
        enter_into(&mut h, label, text);
        settle(&mut h);
        assert!(holds(&h.state().doc.scenario), "{label} = {text}");
        assert_eq!(undo_len(&h), k + 1, "{label}: one undo step");
        let field = h.get_by_role_and_label(Role::TextInput, label);
        assert_eq!(field.value().as_deref(), Some(*text), "{label} shows it");
    }
    assert_eq!(h.state().doc.world.nx(), 60, "the world follows the grid");
    // Refused with the file's message; the scenario stays.
    let before = h.state().doc.scenario.clone();
    for (label, text, message) in [
        (
            "Max turn (°)",
            "200",
            "edit refused: `aircraft.max_turn_deg` = 200.0: must be in (0.0, 180.0]",
        ),
        (
            "Grid nodes y",
            "1",
            "edit refused: `space.grid[1]` = 1: must be in [2, 4000] nodes",
        ),
        (
            "Ceiling (km)",
            "abc",
            "Ceiling (km): \"abc\" is not a number",
        ),
    ] {
        enter_into(&mut h, label, text);
        let shown = h.state().message().map(|(_, t)| t.to_owned());
        assert_eq!(shown.as_deref(), Some(message), "{label} = {text}");
        assert!(
            h.query_all_by_label(message).count() >= 2,
            "in the window as on the status line: {message}"
        );
        assert_eq!(h.state().doc.scenario, before, "{label} = {text} refused");
    }
    // Each step undoes alone, back to the paper scenario.
    for _ in 0..edits.len() {
        h.state_mut()
            .push(iaca_app::AppCommand::Edit(EditCommand::Undo));
        h.run_steps(2);
    }
    settle(&mut h);
    assert_eq!(h.state().doc.scenario, Scenario::paper());
    let field = h.get_by_role_and_label(Role::TextInput, "Grid nodes x");
    assert_eq!(
        field.value().as_deref(),
        Some("50"),
        "the field follows the undo"
    );
}

/// The *Random* button beside the seed sets a new seed, which restarts the run.
#[test]
fn the_random_seed_button_sets_a_new_seed() {
    let mut h = harness();
    h.run_steps(2);
    h.state_mut()
        .push(iaca_app::AppCommand::Run(RunCommand::Step));
    h.run_steps(1);
    settle(&mut h);
    assert_eq!(h.state().iterations_done(), 1);
    let seed = h.state().state.seed;
    h.get_by_label("Random").click();
    h.run_steps(2);
    settle(&mut h);
    let new = h.state().state.seed;
    assert_ne!(new, seed, "a new seed");
    assert!(new < 1 << 32);
    assert_eq!(h.state().iterations_done(), 0, "the run restarted");
}
