//! Files: native dialogs through rfd with a typed-path fallback where no dialog
//! can be shown, the "new scenario" template, and the modal windows (unsaved
//! changes, path field, file errors).

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use egui::{Align2, RichText};
use iaca::Scenario;

/// What a dialog gave.
pub enum Picked {
    /// A path.
    Path(PathBuf),
    /// The user closed the dialog.
    Cancelled,
    /// No dialog could be shown (why).
    Unavailable(String),
}

/// Why no file dialog can be shown, or `None` when one can, judged from environment
/// variables as `var` reports them: `IACA_NO_FILE_DIALOG` (any value) switches dialogs off;
/// on Linux, neither `DISPLAY` nor `WAYLAND_DISPLAY` means there is no display server.
pub fn dialog_blocker_in(var: impl Fn(&str) -> Option<OsString>) -> Option<String> {
    if var("IACA_NO_FILE_DIALOG").is_some() {
        return Some("file dialogs are switched off (IACA_NO_FILE_DIALOG)".into());
    }
    if cfg!(target_os = "linux") && var("DISPLAY").is_none() && var("WAYLAND_DISPLAY").is_none() {
        return Some("no display server for a file dialog".into());
    }
    None
}

/// [`dialog_blocker_in`] of this process's environment; the app reads it once at start.
pub fn dialog_blocker() -> Option<String> {
    dialog_blocker_in(|name| std::env::var_os(name))
}

/// rfd answers `None` both for "cancelled" and for "no portal and no zenity"; the latter
/// comes back at once, a person cannot cancel that fast.
fn interpret(result: Option<PathBuf>, started: Instant) -> Picked {
    match result {
        Some(p) => Picked::Path(p),
        None if started.elapsed() < Duration::from_millis(150) => Picked::Unavailable(
            "no file dialog could be shown (no desktop portal and no zenity)".into(),
        ),
        None => Picked::Cancelled,
    }
}

/// Ask for a scenario to open; `blocker` is why no dialog can be shown ([`dialog_blocker`]).
pub fn pick_open(blocker: Option<&str>) -> Picked {
    if let Some(why) = blocker {
        return Picked::Unavailable(why.into());
    }
    let t = Instant::now();
    interpret(
        rfd::FileDialog::new()
            .add_filter("Scenario (TOML)", &["toml"])
            .set_title("Open scenario")
            .pick_file(),
        t,
    )
}

/// Ask for a DEM to import (GeoTIFF or SRTM `.hgt`); `blocker` as for [`pick_open`].
pub fn pick_dem(blocker: Option<&str>) -> Picked {
    if let Some(why) = blocker {
        return Picked::Unavailable(why.into());
    }
    let t = Instant::now();
    interpret(
        rfd::FileDialog::new()
            .add_filter(
                "DEM (GeoTIFF in EPSG:4326, SRTM .hgt)",
                &["tif", "tiff", "hgt"],
            )
            .set_title("Import DEM")
            .pick_file(),
        t,
    )
}

/// The scenario *File → Import DEM…* opens: [`iaca::dem_import::suggest`] over the DEM
/// at `path` (absolute, so that the scenario finds it wherever it is saved), with the
/// aircraft and colony of `base`; the message says what was chosen.
pub fn scenario_over_dem(path: &Path, base: &Scenario) -> Result<(Scenario, String), String> {
    let path = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut dem =
        iaca::dem::Dem::read(&path, iaca::dem::DemFill::None).map_err(|e| e.to_string())?;
    if dem.voids() > 0 {
        // Voids: filled with the nearest sample (the file keeps `dem_fill = "nearest"`).
        dem =
            iaca::dem::Dem::read(&path, iaca::dem::DemFill::Nearest).map_err(|e| e.to_string())?;
    }
    let fill = if dem.filled() {
        iaca::dem::DemFill::Nearest
    } else {
        iaca::dem::DemFill::None
    };
    let [c, r] = dem.size();
    let shown = path.display().to_string();
    let s = iaca::dem_import::suggest(std::sync::Arc::new(dem), &shown, fill, base)
        .ok_or_else(|| format!("{shown}: too small a DEM ({c} × {r} samples) to plan over"))?;
    let sc = &s.scenario;
    let note = format!(
        "Imported {shown}: {c} × {r} samples, heights {:.0}–{:.0} m; a {} × {} grid over \
         {} × {} km from its south-west corner, the ceiling above the highest ground, \
         start and goal on the lowest ground of opposite corners, no threats yet (add them \
         with the mouse){}",
        s.heights_m[0],
        s.heights_m[1],
        sc.space.grid[0],
        sc.space.grid[1],
        sc.space.extent_km[0],
        sc.space.extent_km[1],
        if fill == iaca::dem::DemFill::None {
            ""
        } else {
            "; its voids filled with the nearest sample"
        }
    );
    Ok((s.scenario, note))
}

/// A file name offered by a save dialog: the scenario's name with every character
/// but letters, digits and `-` made `_` (`fallback` when it is empty), then `.ext`.
pub fn file_name_for(scenario_name: &str, fallback: &str, ext: &str) -> String {
    let name: String = scenario_name
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("{}.{ext}", if name.is_empty() { fallback } else { &name })
}

/// Ask where to save; `blocker` as for [`pick_open`].
pub fn pick_save(blocker: Option<&str>, current: Option<&Path>, name: &str) -> Picked {
    if let Some(why) = blocker {
        return Picked::Unavailable(why.into());
    }
    let mut d = rfd::FileDialog::new()
        .add_filter("Scenario (TOML)", &["toml"])
        .set_title("Save scenario as");
    if let Some(dir) = current.and_then(Path::parent) {
        d = d.set_directory(dir);
    }
    d = d.set_file_name(format!("{name}.toml"));
    let t = Instant::now();
    interpret(d.save_file(), t)
}

/// A new scenario: the paper's space, mission and aircraft, no threats.
pub fn new_scenario() -> Scenario {
    let mut s = Scenario::paper();
    s.name = "untitled".into();
    s.peaks.clear();
    s.wind_shears.clear();
    s
}

/// The typed-path fallback.
pub struct PathPrompt {
    /// Open or save.
    pub saving: bool,
    /// Opening a DEM to import, not a scenario.
    pub dem: bool,
    /// Why it is shown.
    pub why: String,
    /// The path typed so far.
    pub text: String,
}

impl PathPrompt {
    /// For opening.
    pub fn open(why: &str, current: Option<&Path>) -> Self {
        let text = current
            .and_then(Path::parent)
            .map(|d| format!("{}/", d.display()))
            .unwrap_or_default();
        Self {
            saving: false,
            dem: false,
            why: why.into(),
            text,
        }
    }
    /// For importing a DEM.
    pub fn import_dem(why: &str, current: Option<&Path>) -> Self {
        Self {
            dem: true,
            ..Self::open(why, current)
        }
    }
    /// For saving.
    pub fn save(why: &str, current: Option<&Path>, name: &str) -> Self {
        let text = current.map_or_else(|| format!("{name}.toml"), |p| p.display().to_string());
        Self {
            saving: true,
            dem: false,
            why: why.into(),
            text,
        }
    }
}

/// Ask where to save a file that is not a scenario (a GIF, a PNG): `title`, one filter
/// (`kind`, `ext`), the proposed `file_name`; `blocker` as for [`pick_open`].
pub fn pick_save_file(
    blocker: Option<&str>,
    title: &str,
    kind: &str,
    ext: &str,
    file_name: &str,
) -> Picked {
    if let Some(why) = blocker {
        return Picked::Unavailable(why.into());
    }
    let d = rfd::FileDialog::new()
        .add_filter(kind, &[ext])
        .set_title(title)
        .set_file_name(file_name);
    let t = Instant::now();
    interpret(d.save_file(), t)
}

/// The path a path field's `text` names. The field starts with a folder; a path typed
/// after it that starts at the root (`DIR//abs/file.toml`: a `/` typed after the folder's
/// own) is that absolute path, as in file choosers where `//` starts over at the root.
pub fn typed_path(text: &str) -> PathBuf {
    let text = text.trim();
    match text.rfind("//") {
        Some(at) => PathBuf::from(&text[at + 1..]),
        None => PathBuf::from(text),
    }
}

/// What the user did with a path-field window this frame.
pub enum PathField {
    /// Still typing.
    Open,
    /// Confirmed (the button or Enter) with this path.
    Confirmed(PathBuf),
    /// Cancelled.
    Cancelled,
}

/// The window that asks for a path where no file dialog can be shown: `why` says
/// why, `ok` names the confirming button (Enter confirms too).
pub fn path_field_window(
    ctx: &egui::Context,
    title: &str,
    ok: &str,
    why: &str,
    text: &mut String,
) -> PathField {
    let mut outcome = PathField::Open;
    egui::Window::new(title)
        .collapsible(false)
        .anchor(Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            ui.label(RichText::new(format!("{why}: type a path instead.")).weak());
            let label = ui.label("Path");
            let r = ui
                .add(egui::TextEdit::singleline(text).desired_width(420.0))
                .labelled_by(label.id);
            let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            // Typing goes to the field from the start (the cursor after the folder).
            if !enter && ui.memory(|m| m.focused().is_none()) {
                r.request_focus();
            }
            ui.horizontal(|ui| {
                if ui.button(ok).clicked() || enter {
                    outcome = PathField::Confirmed(typed_path(text));
                }
                if ui.button("Cancel").clicked() {
                    outcome = PathField::Cancelled;
                }
            });
        });
    outcome
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fake environment holding exactly `vars`, for [`dialog_blocker_in`].
    fn fake_env(
        vars: &'static [(&'static str, &'static str)],
    ) -> impl Fn(&str) -> Option<OsString> {
        move |name| {
            vars.iter()
                .find(|(n, _)| *n == name)
                .map(|(_, v)| OsString::from(v))
        }
    }

    #[test]
    fn a_path_typed_from_the_root_after_the_folder_is_absolute() {
        assert_eq!(
            typed_path("/home/u/maps//tmp/x/bad-syntax.toml"),
            PathBuf::from("/tmp/x/bad-syntax.toml")
        );
        assert_eq!(
            typed_path(" /home/u/maps/valley.toml "),
            PathBuf::from("/home/u/maps/valley.toml")
        );
        assert_eq!(typed_path("valley.toml"), PathBuf::from("valley.toml"));
    }

    /// Guards the no-dialog detection: `IACA_NO_FILE_DIALOG` switches dialogs off even with a
    /// display (whatever its value), no display server blocks them on Linux, and X11 or Wayland
    /// alone allows them.
    #[test]
    fn file_dialog_detection_follows_the_environment() {
        for switched_off in [
            fake_env(&[("IACA_NO_FILE_DIALOG", "1"), ("DISPLAY", ":0")]),
            fake_env(&[
                ("IACA_NO_FILE_DIALOG", ""),
                ("WAYLAND_DISPLAY", "wayland-0"),
            ]),
            fake_env(&[("IACA_NO_FILE_DIALOG", "0")]),
        ] {
            let why = dialog_blocker_in(switched_off).expect("the switch blocks dialogs");
            assert!(
                why.contains("IACA_NO_FILE_DIALOG"),
                "the reason names it: {why}"
            );
        }
        assert_eq!(dialog_blocker_in(fake_env(&[("DISPLAY", ":0")])), None);
        assert_eq!(
            dialog_blocker_in(fake_env(&[("WAYLAND_DISPLAY", "wayland-0")])),
            None
        );
        let headless = dialog_blocker_in(fake_env(&[("HOME", "/root")]));
        if cfg!(target_os = "linux") {
            assert!(
                headless.is_some_and(|w| w.contains("no display server")),
                "Linux without a display server has no dialog"
            );
        } else {
            assert_eq!(headless, None);
        }
    }
}
