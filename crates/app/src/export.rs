//! File → Export path… (the best path shown, in any format of [`iaca::export`]) and
//! File → Scenario properties… (the scenario's own fields, see [`crate::properties`],
//! and its geo reference, `[geo]`).
//!
//! The geo reference changes no path, so setting it neither rebuilds the `World`
//! nor restarts the colony: it changes the document's scenario (one undo step, saved
//! with the file) and nothing else.

use std::time::{Duration, Instant};

use egui::{Align2, RichText};
use iaca::export::{Format, PathExport};
use iaca::geo::GeoRef;

use super::files::{self, Picked};
use super::{AppCommand, CommandSink, IacaApp, Message, MessageKind};
use crate::command::{ExportCommand, GeoFields};
use crate::widgets;

/// The widest text a geo reference field is sized for: a longitude to the micro-degree.
const WIDEST_GEO_TEXT: &str = "-179.999999";

impl GeoFields {
    /// The fields showing `geo` (empty without one).
    pub fn of(geo: Option<GeoRef>) -> Self {
        geo.map_or_else(Self::default, |g| Self {
            lat: g.origin_lat_deg.to_string(),
            lon: g.origin_lon_deg.to_string(),
            amsl: g.origin_amsl_m.to_string(),
        })
    }

    /// The geo reference typed, validated as the file's `[geo]` is.
    pub fn parse(&self) -> Result<GeoRef, String> {
        let num = |what: &str, s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| format!("{what}: \"{}\" is not a number", s.trim()))
        };
        let g = GeoRef {
            origin_lat_deg: num("latitude", &self.lat)?,
            origin_lon_deg: num("longitude", &self.lon)?,
            origin_amsl_m: num("altitude AMSL", &self.amsl)?,
        };
        g.validate().map_err(|e| e.to_string())?;
        Ok(g)
    }
}

/// The export's state in the app.
#[derive(Default)]
pub struct Exporter {
    /// The path field shown where no dialog can be (why, text).
    prompt: Option<(String, String)>,
    /// The properties window, open.
    properties: Option<GeoFields>,
}

impl Exporter {
    /// Whether the properties window is open (tests).
    pub fn properties_open(&self) -> bool {
        self.properties.is_some()
    }
}

/// The file name offered: the scenario's name, `.plan`.
fn file_name(app: &IacaApp) -> String {
    files::file_name_for(&app.doc.scenario.name, "path", "plan")
}

/// The save dialog with one filter per format.
fn pick(blocker: Option<&str>, name: &str) -> Picked {
    if let Some(why) = blocker {
        return Picked::Unavailable(why.into());
    }
    let mut d = rfd::FileDialog::new()
        .set_title("Export path")
        .set_file_name(name);
    for f in Format::ALL {
        d = d.add_filter(f.label(), &[f.extension()]);
    }
    let t = Instant::now();
    match d.save_file() {
        Some(p) => Picked::Path(p),
        // rfd answers `None` at once when it has no dialog to show (see files.rs).
        None if t.elapsed() < Duration::from_millis(150) => Picked::Unavailable(
            "no file dialog could be shown (no desktop portal and no zenity)".into(),
        ),
        None => Picked::Cancelled,
    }
}

/// Handle one export command.
pub fn apply(app: &mut IacaApp, cmd: ExportCommand) {
    match cmd {
        ExportCommand::Dialog => match pick(app.no_dialog.as_deref(), &file_name(app)) {
            Picked::Path(p) => app.commands.push(AppCommand::Export(ExportCommand::To(p))),
            Picked::Cancelled => {}
            Picked::Unavailable(why) => app.export.prompt = Some((why, file_name(app))),
        },
        ExportCommand::To(path) => export_to(app, &path),
        ExportCommand::PromptText(text) => {
            if let Some((_, t)) = &mut app.export.prompt {
                *t = text;
            }
        }
        ExportCommand::ClosePrompt => app.export.prompt = None,
        ExportCommand::Properties => {
            app.export.properties = Some(GeoFields::of(app.doc.scenario.geo));
        }
        ExportCommand::PropertiesFields(f) => {
            if let Some(p) = &mut app.export.properties {
                *p = f;
            }
        }
        ExportCommand::CloseProperties => app.export.properties = None,
        ExportCommand::SetGeo(geo) => set_geo(app, geo),
    }
}

/// Set the geo reference: validated, one undo step, no new world (it changes no path).
fn set_geo(app: &mut IacaApp, geo: Option<GeoRef>) {
    if let Some(Err(e)) = geo.map(|g| g.validate()) {
        app.message = Some(Message::edit_error(format!("edit refused: {e}")));
        return;
    }
    if app.doc.scenario.geo == geo {
        return;
    }
    let before = app.doc.scenario.clone();
    app.doc.scenario.geo = geo;
    app.edit.undo.record(before, &app.doc.scenario);
    app.message = Some(Message::new(
        MessageKind::Info,
        match geo {
            Some(g) => format!(
                "geo reference: {}°, {}°, {} m AMSL",
                g.origin_lat_deg, g.origin_lon_deg, g.origin_amsl_m
            ),
            None => "geo reference removed".to_owned(),
        },
    ));
}

/// Export the best path shown to `path`.
fn export_to(app: &mut IacaApp, path: &std::path::Path) {
    let Some(geo) = app.doc.scenario.geo else {
        app.error = Some(
            "Not exported: the scenario has no geo reference.\n\nSet one in File → Scenario \
             properties… (or add a [geo] section to the file)."
                .to_owned(),
        );
        return;
    };
    let nodes = app
        .shown_snapshot()
        .and_then(|s| s.best.as_ref())
        .map(|b| b.nodes.clone())
        .unwrap_or_default();
    let planner = app.state.algorithm.name();
    let result = PathExport::new(
        &app.doc.world,
        geo,
        &nodes,
        planner,
        "No path yet: run the colony until an ant reaches the goal",
    )
    .and_then(|e| e.write(path));
    match result {
        Ok(format) => {
            app.message = Some(Message::new(
                MessageKind::Info,
                format!("exported the path to {} ({format})", path.display()),
            ));
        }
        Err(iaca::export::ExportError::NoPath { reason }) => {
            app.message = Some(Message::new(MessageKind::Warning, reason));
        }
        Err(e) => app.error = Some(format!("Not exported.\n\n{e}")),
    }
}

/// The path field and the properties window.
pub fn windows_ui(app: &IacaApp, sink: &mut CommandSink, ctx: &egui::Context) {
    if let Some((why, text)) = &app.export.prompt {
        let mut typed = text.clone();
        let why = format!(
            "{why}. The format comes from the extension: {}.",
            iaca::export::supported_extensions()
        );
        match files::path_field_window(ctx, "Export path", "Export", &why, &mut typed) {
            files::PathField::Open => {
                if typed != *text {
                    sink.push(AppCommand::Export(ExportCommand::PromptText(typed)));
                }
            }
            files::PathField::Confirmed(path) => {
                sink.push(AppCommand::Export(ExportCommand::ClosePrompt));
                sink.push(AppCommand::Export(ExportCommand::To(path)));
            }
            files::PathField::Cancelled => {
                sink.push(AppCommand::Export(ExportCommand::ClosePrompt));
            }
        }
    }
    let Some(fields) = &app.export.properties else {
        return;
    };
    let mut f = fields.clone();
    // Closing comes first: it clears the status line, the new geo reference then says what it set.
    let mut close = false;
    let mut set = None;
    egui::Window::new("Scenario properties")
        .collapsible(false)
        .resizable(false)
        .anchor(Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            crate::properties::scenario_fields_ui(app, sink, ui);
            ui.separator();
            ui.label(RichText::new("Geo reference").strong());
            ui.label("Where x = 0, y = 0, z = 0 lies on the Earth (WGS84); used by the exports.");
            egui::Grid::new("geo fields").show(ui, |ui| {
                for (label, value) in [
                    ("Latitude (°)", &mut f.lat),
                    ("Longitude (°)", &mut f.lon),
                    ("Altitude AMSL (m)", &mut f.amsl),
                ] {
                    let l = ui.label(label);
                    ui.add(widgets::sized_field(ui, value, WIDEST_GEO_TEXT, 120.0))
                        .labelled_by(l.id);
                    ui.end_row();
                }
            });
            let parsed = f.parse();
            if let Err(e) = &parsed {
                ui.label(RichText::new(e).color(MessageKind::Error.color()));
            }
            ui.horizontal(|ui| {
                if ui
                    .add_enabled(parsed.is_ok(), egui::Button::new("Apply"))
                    .clicked()
                    && let Ok(g) = parsed
                {
                    set = Some(Some(g));
                }
                if ui
                    .add_enabled(app.doc.scenario.geo.is_some(), egui::Button::new("Remove"))
                    .clicked()
                {
                    set = Some(None);
                }
                if ui.button("Cancel").clicked() {
                    close = true;
                }
            });
        });
    if close || set.is_some() {
        sink.push(AppCommand::Export(ExportCommand::CloseProperties));
        if let Some(geo) = set {
            sink.push(AppCommand::Export(ExportCommand::SetGeo(geo)));
        }
    } else if f != *fields {
        sink.push(AppCommand::Export(ExportCommand::PropertiesFields(f)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kml_styles_are_the_app_palette() {
        use iaca_render::{GOAL_COLOR, START_COLOR, palette};
        assert_eq!(iaca::export::PATH_RGB, palette::rgb(palette::BEST));
        assert_eq!(iaca::export::START_RGB, START_COLOR);
        assert_eq!(iaca::export::GOAL_RGB, GOAL_COLOR);
    }

    #[test]
    fn geo_fields_are_validated_like_the_file() {
        let f = |lat: &str, lon: &str, amsl: &str| GeoFields {
            lat: lat.into(),
            lon: lon.into(),
            amsl: amsl.into(),
        };
        assert_eq!(
            f("46.55", " 7.98", "650").parse(),
            Ok(GeoRef {
                origin_lat_deg: 46.55,
                origin_lon_deg: 7.98,
                origin_amsl_m: 650.0
            })
        );
        assert_eq!(
            f("x", "0", "0").parse(),
            Err("latitude: \"x\" is not a number".to_owned())
        );
        assert_eq!(
            f("0", "190", "0").parse(),
            Err("`geo.origin_lon_deg` = 190.0: must be in [-180.0, 180.0]".to_owned())
        );
        let g = f("1.5", "-2", "3").parse().ok();
        assert_eq!(GeoFields::of(g).parse().ok(), g, "round trip");
    }
}
