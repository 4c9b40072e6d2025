//! Numbers as the app shows them: a parameter's true value beyond its slider's range,
//! typed values over the key's whole range, one format per unit, and fields wide
//! enough for the whole value.

mod common;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use iaca::Scenario;
use iaca_app::{IacaApp, RecordCommand, RunCommand, ViewCommand};

use common::*;

/// The paper scenario with `alpha` set outside α's slider range (0 to 5).
fn harness_with_alpha(alpha: f64) -> Harness<'static, IacaApp> {
    let mut s = Scenario::paper();
    s.colony.alpha = alpha;
    Harness::builder()
        .with_size(egui::vec2(1500.0, 920.0))
        .build_eframe(move |cc| IacaApp::new(cc, s.clone(), None).with_blocking_background())
}

/// Type `text` into the value box of the parameter `label` and press Enter.
fn type_into(h: &mut Harness<'static, IacaApp>, label: &str, text: &str) {
    h.get_by_role_and_label(Role::SpinButton, label).focus();
    h.run_steps(2);
    press_command(h, egui::Key::A);
    h.get_by_role_and_label(Role::SpinButton, label)
        .type_text(text);
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
}

/// The texts painted last frame that stick out of their clip rectangle.
fn clipped(h: &Harness<'static, IacaApp>, text: &str) -> (usize, Vec<String>) {
    let mut found = 0;
    let mut out = Vec::new();
    for c in &h.output().shapes {
        if let egui::Shape::Text(t) = &c.shape
            && t.galley.text() == text
        {
            found += 1;
            let r = t.galley.rect.translate(t.pos.to_vec2());
            if r.right() > c.clip_rect.right() + 0.5 || r.left() < c.clip_rect.left() - 0.5 {
                out.push(format!("{text}: {r:?} clipped to {:?}", c.clip_rect));
            }
        }
    }
    (found, out)
}

#[test]
fn a_parameter_beyond_its_slider_shows_its_true_value_and_takes_its_whole_range() {
    let label = "α  pheromone weight";
    let mut h = harness_with_alpha(9.5);
    h.run_steps(3);
    settle(&mut h);
    let shown = h
        .get_by_role_and_label(Role::SpinButton, label)
        .accesskit_node()
        .numeric_value();
    assert_eq!(shown, Some(9.5), "the box shows the document's value");
    assert!(
        painted_texts(&h).iter().any(|(_, t)| t == "9.5"),
        "no \"9.5\" painted"
    );
    assert_eq!(
        h.state().doc.scenario.colony.alpha,
        9.5,
        "the colony keeps it"
    );

    // A value beyond the slider's end, inside α's range [0, 20], is taken.
    type_into(&mut h, label, "12.25");
    settle(&mut h);
    assert_eq!(h.state().doc.scenario.colony.alpha, 12.25);
    assert_eq!(h.state().engine_params().alpha, 12.25);

    // One outside the key's range is refused with the range.
    type_into(&mut h, label, "30");
    settle(&mut h);
    assert_eq!(h.state().doc.scenario.colony.alpha, 12.25, "30 refused");
    let message = h.state().message().map(|(_, t)| t.to_owned());
    assert!(
        message
            .as_deref()
            .is_some_and(|m| m.contains("[0.0, 20.0]")),
        "{message:?}"
    );
}

#[test]
fn each_unit_has_one_number_format() {
    let mut h = harness();
    h.run_steps(2);
    let mut p = h.state().doc.scenario.colony.clone();
    p.beta = 2.5;
    h.state_mut()
        .push(iaca_app::AppCommand::Run(RunCommand::SetParams(Box::new(
            p,
        ))));
    for x in [20.0, 1.0, 8.0] {
        h.state_mut()
            .push(iaca_app::AppCommand::View(ViewCommand::SetExaggeration(x)));
        h.run_steps(2);
        settle(&mut h);
        let texts: Vec<String> = painted_texts(&h).into_iter().map(|(_, t)| t).collect();
        // The slider paints the number and its "×" apart.
        let factor = iaca_app::format::factor(f64::from(x));
        assert!(
            texts
                .windows(2)
                .any(|w| format!("{}{}", w[0], w[1]) == factor),
            "no {factor} in {texts:?}"
        );
        // Dimensionless: "2.5" beside "paper 1.5", never "2.50".
        assert!(texts.iter().any(|t| t == "2.5"), "β's box: {texts:?}");
        assert!(!texts.iter().any(|t| t == "2.50"), "β's box: {texts:?}");
    }
    // Kilometres, two decimals: the views' heights as the status line's lengths.
    run_to_end(&mut h);
    // The top view's scale bar names its round length ("20 km"), not a reading.
    let scale = h
        .state()
        .view
        .top_tf
        .map(|tf| iaca_app::probe::scale_bar_label(iaca_app::probe::scale_bar(&tf).1));
    let km_texts: Vec<String> = painted_texts(&h)
        .into_iter()
        .map(|(_, t)| t)
        .filter(|t| t.ends_with(" km") && Some(t) != scale.as_ref())
        .collect();
    assert!(km_texts.len() >= 5, "few km texts: {km_texts:?}");
    for t in &km_texts {
        let number = t.trim_end_matches(" km").rsplit(' ').next().unwrap_or("");
        assert_eq!(
            number.split_once('.').map(|(_, d)| d.len()),
            Some(2),
            "{t} in {km_texts:?}"
        );
    }
    let best = h
        .state()
        .shown_snapshot()
        .and_then(|s| s.best.as_ref())
        .map(|b| b.length_km)
        .expect("a best path");
    let status = format!("Best {}", iaca_app::format::km(best));
    assert!(
        h.query_by_label_contains(&status).is_some(),
        "no {status:?} in the status line"
    );
}

#[test]
fn the_export_image_size_fields_show_the_whole_number() {
    let mut h = harness();
    h.run_steps(2);
    h.state_mut()
        .push(iaca_app::AppCommand::Record(RecordCommand::ExportWindow));
    h.state_mut()
        .push(iaca_app::AppCommand::Record(RecordCommand::ExportFields {
            width: "1920".into(),
            height: "1080".into(),
        }));
    h.run_steps(6);
    for text in ["1920", "1080"] {
        let (found, bad) = clipped(&h, text);
        assert_eq!(found, 1, "{text} painted {found} times");
        assert!(bad.is_empty(), "{bad:?}");
    }
}

#[test]
fn the_scenario_properties_fields_show_the_whole_number() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label_contains("Scenario properties…").click();
    h.run_steps(6);
    let lat = h
        .get_by_role_and_label(Role::TextInput, "Latitude (°)")
        .value()
        .expect("latitude");
    assert_eq!(lat, "46.55");
    let (found, bad) = clipped(&h, &lat);
    assert_eq!(found, 1, "{lat} painted {found} times");
    assert!(bad.is_empty(), "{bad:?}");
}
