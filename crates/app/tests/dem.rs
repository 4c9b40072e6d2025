//! DEMs in the app: *File → Import DEM…* opens a scenario over the DEM (its extent,
//! grid and ceiling chosen to fit it, said in the status line), a DEM that cannot be
//! used leaves the current scenario as it was with the reason, and saving a scenario
//! whose DEM is relative into another folder keeps it finding its DEM.

mod common;

use iaca::Scenario;
use iaca_app::{AppCommand, FileCommand};

use common::*;

fn repo(p: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
}

/// Guards Import DEM: the scenario opened is the engine's suggestion over the DEM,
/// with the DEM's absolute path in `[terrain]`, its world built over the DEM, and the
/// status line says what was chosen.
#[test]
fn import_dem_opens_a_scenario_over_the_dem() {
    let mut h = harness();
    h.run_steps(2);
    let tif = repo("scenarios/dem/valley.tif");
    h.state_mut()
        .push(AppCommand::File(FileCommand::ImportDem(tif.clone())));
    h.run_steps(3);
    settle(&mut h);
    let app = h.state();
    let s = &app.doc.scenario;
    let t = s.space.terrain.as_ref().expect("[terrain]");
    let abs = std::path::absolute(&tif).expect("absolute");
    assert_eq!(std::path::Path::new(&t.dem), abs.as_path());
    assert!(s.geo.is_some() && s.peaks.is_empty() && s.wind_shears.is_empty());
    assert!(
        app.doc.world.terrain().dem.is_some(),
        "the world stands on the DEM"
    );
    assert_eq!(app.doc.world.blocked_count(), 0);
    let (_, text) = app.message().expect("a message");
    assert!(
        text.starts_with("Imported ") && text.contains("samples"),
        "{text}"
    );
    // The engine's suggestion, exactly.
    let dem =
        std::sync::Arc::new(iaca::dem::Dem::read(&abs, iaca::dem::DemFill::None).expect("the DEM"));
    let want = iaca::dem_import::suggest(
        dem,
        &abs.display().to_string(),
        iaca::dem::DemFill::None,
        &Scenario::paper(),
    )
    .expect("a suggestion");
    assert_eq!(s.space.extent_km, want.scenario.space.extent_km);
    assert_eq!(s.space.grid, want.scenario.space.grid);
    assert_eq!(s.geo, want.scenario.geo);
}

/// Guards a DEM that cannot be used: a projected GeoTIFF is refused with the command
/// that converts it, and the scenario on screen stays.
#[test]
fn a_dem_that_cannot_be_used_leaves_the_scenario() {
    let mut h = harness();
    h.run_steps(2);
    let before = h.state().doc.scenario.clone();
    h.state_mut()
        .push(AppCommand::File(FileCommand::ImportDem(repo(
            "crates/engine/tests/data/dem/utm.tif",
        ))));
    h.run_steps(3);
    settle(&mut h);
    assert_eq!(h.state().doc.scenario, before);
    let err = h.state().file_error().expect("the reason");
    assert!(err.contains("gdalwarp -t_srs EPSG:4326"), "{err}");
    h.state_mut()
        .push(AppCommand::File(FileCommand::ImportDem(repo(
            "no/such.hgt",
        ))));
    h.run_steps(3);
    settle(&mut h);
    assert_eq!(h.state().doc.scenario, before);
    assert!(
        h.state()
            .file_error()
            .expect("the reason")
            .contains("such.hgt")
    );
}

/// Guards Save As into another folder: a relative `dem` becomes absolute in the saved
/// file, which then opens over the same DEM.
#[test]
fn save_as_elsewhere_keeps_the_dem_found() {
    let dir = tempfile::tempdir().expect("tempdir");
    let src = dir.path().join("a");
    let dst = dir.path().join("b");
    std::fs::create_dir_all(&src).unwrap();
    std::fs::create_dir_all(&dst).unwrap();
    std::fs::copy(repo("scenarios/dem/valley.tif"), src.join("valley.tif")).unwrap();
    std::fs::copy(repo("scenarios/dem/valley.toml"), src.join("valley.toml")).unwrap();
    let mut h = harness();
    h.run_steps(2);
    h.state_mut()
        .push(AppCommand::File(FileCommand::Open(src.join("valley.toml"))));
    h.run_steps(3);
    settle(&mut h);
    assert_eq!(
        h.state()
            .doc
            .scenario
            .space
            .terrain
            .as_ref()
            .map(|t| t.dem.as_str()),
        Some("valley.tif")
    );
    let saved = dst.join("valley.toml");
    h.state_mut()
        .push(AppCommand::File(FileCommand::SaveTo(saved.clone())));
    h.run_steps(2);
    let text = std::fs::read_to_string(&saved).expect("saved");
    let want = std::path::absolute(src.join("valley.tif")).unwrap();
    assert!(
        text.contains(&format!("dem = \"{}\"", want.display())),
        "{text}"
    );
    let again = Scenario::load(&saved).expect("the saved file opens over its DEM");
    assert!(again.world().expect("world").terrain().dem.is_some());
}
