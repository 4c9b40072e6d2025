//! KML 2.2 through `quick-xml`: the path as a LineString at absolute altitudes,
//! the flyable track as a `gx:Track` (a `<when>` and a `<gx:coord>` per sample, so
//! Google Earth plays the flight), every wind-shear cylinder as a polygon at its top
//! extruded to the ground (it stands in 3D in Google Earth), start and goal
//! placemarks, in the app's colours.

use std::fmt::Write as _;
use std::io;

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesText, Event};

use super::PathExport;
use crate::geo::GeoPoint;

/// The best path's colour, `render::palette::BEST` in the app (sRGB bytes).
pub const PATH_RGB: [u8; 3] = [80, 220, 255];
/// The start pillar's colour, `render::START_COLOR` in the app.
pub const START_RGB: [u8; 3] = [40, 230, 110];
/// The goal pillar's colour, `render::GOAL_COLOR` in the app.
pub const GOAL_RGB: [u8; 3] = [255, 196, 0];
/// The wind-shear areas' colour, as the app's legend shows them.
pub const WIND_SHEAR_RGB: [u8; 3] = [130, 160, 255];

/// The track's timestamps count from this instant (`<when>` = it + `t_s`).
pub const TRACK_EPOCH: &str = "2000-01-01T00:00:00Z";

/// The Google extension namespace of `gx:Track`.
const GX_NS: &str = "http://www.google.com/kml/ext/2.2";

/// [`TRACK_EPOCH`] plus `t_s` seconds as an ISO 8601 UTC time to the millisecond.
pub fn track_when(t_s: f64) -> String {
    let ms = (t_s.max(0.0) * 1000.0).round() as u64;
    let (days, ms_of_day) = (ms / 86_400_000, ms % 86_400_000);
    // The civil date of `days` after 2000-01-01 (Howard Hinnant's civil_from_days).
    let z = days as i64 + 10_957 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    let (h, m) = (ms_of_day / 3_600_000, ms_of_day / 60_000 % 60);
    let (sec, milli) = (ms_of_day / 1000 % 60, ms_of_day % 1000);
    format!("{year:04}-{month:02}-{day:02}T{h:02}:{m:02}:{sec:02}.{milli:03}Z")
}

/// KML's `aabbggrr`.
fn kml_color(rgb: [u8; 3], alpha: u8) -> String {
    format!("{alpha:02x}{:02x}{:02x}{:02x}", rgb[2], rgb[1], rgb[0])
}

fn coords(points: impl IntoIterator<Item = GeoPoint>) -> String {
    let mut s = String::new();
    for p in points {
        if !s.is_empty() {
            s.push(' ');
        }
        let _ = write!(s, "{:.9},{:.9},{:.3}", p.lon_deg, p.lat_deg, p.alt_amsl_m);
    }
    s
}

type W = Writer<Vec<u8>>;

fn text(w: &mut W, name: &str, value: &str) -> io::Result<()> {
    w.create_element(name)
        .write_text_content(BytesText::new(&xml_chars(value)))
        .map(|_| ())
}

/// `s` with every character XML 1.0 does not allow in a document (the C0 controls
/// but tab, line feed and carriage return; U+FFFE and U+FFFF) replaced by U+FFFD, so
/// that a scenario name such as `"bad\u0001name"` still gives a well-formed file.
/// quick-xml escapes `<`, `>`, `&` and quotes; these it cannot escape at all.
fn xml_chars(s: &str) -> std::borrow::Cow<'_, str> {
    let allowed = |c: char| {
        matches!(c, '\t' | '\n' | '\r') || (c >= ' ' && c != '\u{FFFE}' && c != '\u{FFFF}')
    };
    if s.chars().all(allowed) {
        return std::borrow::Cow::Borrowed(s);
    }
    s.chars()
        .map(|c| if allowed(c) { c } else { '\u{FFFD}' })
        .collect::<String>()
        .into()
}

fn style(w: &mut W, id: &str, body: impl FnOnce(&mut W) -> io::Result<()>) -> io::Result<()> {
    w.create_element("Style")
        .with_attribute(("id", id))
        .write_inner_content(body)
        .map(|_| ())
}

fn point(w: &mut W, name: &str, style: &str, p: GeoPoint) -> io::Result<()> {
    w.create_element("Placemark")
        .write_inner_content(|w| {
            text(w, "name", name)?;
            text(w, "styleUrl", &format!("#{style}"))?;
            w.create_element("Point").write_inner_content(|w| {
                text(w, "altitudeMode", "absolute")?;
                text(w, "coordinates", &coords([p]))
            })?;
            Ok(())
        })
        .map(|_| ())
}

fn document(w: &mut W, e: &PathExport) -> io::Result<()> {
    let g = &e.geo;
    let s = &e.scenario;
    text(w, "name", &format!("{} ({})", s.name, e.planner))?;
    style(w, "path", |w| {
        w.create_element("LineStyle").write_inner_content(|w| {
            text(w, "color", &kml_color(PATH_RGB, 0xff))?;
            text(w, "width", "4")
        })?;
        Ok(())
    })?;
    style(w, "track", |w| {
        w.create_element("LineStyle").write_inner_content(|w| {
            text(w, "color", &kml_color(PATH_RGB, 0xff))?;
            text(w, "width", "2")
        })?;
        Ok(())
    })?;
    style(w, "wind_shear", |w| {
        w.create_element("LineStyle").write_inner_content(|w| {
            text(w, "color", &kml_color(WIND_SHEAR_RGB, 0xff))?;
            text(w, "width", "1.5")
        })?;
        w.create_element("PolyStyle")
            .write_inner_content(|w| text(w, "color", &kml_color(WIND_SHEAR_RGB, 0x80)))?;
        Ok(())
    })?;
    for (id, rgb) in [("start", START_RGB), ("goal", GOAL_RGB)] {
        style(w, id, |w| {
            w.create_element("IconStyle").write_inner_content(|w| {
                text(w, "color", &kml_color(rgb, 0xff))?;
                text(w, "scale", "1.2")
            })?;
            Ok(())
        })?;
    }
    let waypoints = e.waypoints_geo();
    w.create_element("Placemark").write_inner_content(|w| {
        text(w, "name", "Path")?;
        text(
            w,
            "description",
            &format!(
                "{} waypoints, altitudes above mean sea level",
                waypoints.len()
            ),
        )?;
        text(w, "styleUrl", "#path")?;
        w.create_element("LineString").write_inner_content(|w| {
            text(w, "altitudeMode", "absolute")?;
            text(w, "coordinates", &coords(waypoints.iter().copied()))
        })?;
        Ok(())
    })?;
    if let Some(track) = &e.track {
        let flyable = match &e.track_problem {
            None => "flyable".to_owned(),
            Some(why) => format!("not flyable: {why}"),
        };
        w.create_element("Placemark").write_inner_content(|w| {
            text(w, "name", "Track")?;
            text(
                w,
                "description",
                &format!(
                    "{flyable}; {} samples, times from {TRACK_EPOCH}, altitudes above mean sea level",
                    track.samples.len()
                ),
            )?;
            text(w, "styleUrl", "#track")?;
            w.create_element("gx:Track").write_inner_content(|w| {
                text(w, "altitudeMode", "absolute")?;
                for p in &track.samples {
                    text(w, "when", &track_when(p.t_s))?;
                }
                for p in &track.samples {
                    let q = g.to_geo([p.x_km, p.y_km, p.z_km]);
                    text(
                        w,
                        "gx:coord",
                        &format!("{:.9} {:.9} {:.3}", q.lon_deg, q.lat_deg, q.alt_amsl_m),
                    )?;
                }
                Ok(())
            })?;
            Ok(())
        })?;
    }
    for (i, ws) in s.wind_shears.iter().enumerate() {
        let top = g.amsl_m(ws.height_km);
        let ring = super::PathExport::circle_km(ws.center_km, ws.radius_km)
            .into_iter()
            .map(|[x, y]| {
                let (lat_deg, lon_deg) = g.lat_lon_deg(x, y);
                GeoPoint {
                    lat_deg,
                    lon_deg,
                    alt_amsl_m: top,
                }
            });
        w.create_element("Placemark").write_inner_content(|w| {
            text(w, "name", &format!("Wind shear {i}"))?;
            text(
                w,
                "description",
                &format!("radius {:.0} m, top {top:.0} m AMSL", 1000.0 * ws.radius_km),
            )?;
            text(w, "styleUrl", "#wind_shear")?;
            w.create_element("Polygon").write_inner_content(|w| {
                text(w, "extrude", "1")?;
                text(w, "altitudeMode", "absolute")?;
                w.create_element("outerBoundaryIs")
                    .write_inner_content(|w| {
                        w.create_element("LinearRing")
                            .write_inner_content(|w| text(w, "coordinates", &coords(ring)))?;
                        Ok(())
                    })?;
                Ok(())
            })?;
            Ok(())
        })?;
    }
    if let (Some(&a), Some(&b)) = (waypoints.first(), waypoints.last()) {
        point(w, "Start", "start", a)?;
        point(w, "Goal", "goal", b)?;
    }
    Ok(())
}

/// The KML document.
pub fn render(e: &PathExport) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let written = (|| -> io::Result<()> {
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        w.create_element("kml")
            .with_attribute(("xmlns", "http://www.opengis.net/kml/2.2"))
            .with_attribute(("xmlns:gx", GX_NS))
            .write_inner_content(|w| {
                w.create_element("Document")
                    .write_inner_content(|w| document(w, e))?;
                Ok(())
            })?;
        Ok(())
    })();
    // Writing into a Vec cannot fail.
    debug_assert!(written.is_ok());
    let mut text = String::from_utf8(w.into_inner()).unwrap_or_default();
    text.push('\n');
    text
}

#[cfg(test)]
mod tests {
    use super::track_when;

    #[test]
    fn track_times_count_from_the_epoch() {
        assert_eq!(track_when(0.0), "2000-01-01T00:00:00.000Z");
        assert_eq!(track_when(4464.25), "2000-01-01T01:14:24.250Z");
        // 60 days: 2000 is a leap year.
        assert_eq!(
            track_when(60.0 * 86_400.0 + 1.0),
            "2000-03-01T00:00:01.000Z"
        );
        assert_eq!(track_when(366.0 * 86_400.0), "2001-01-01T00:00:00.000Z");
    }
}
