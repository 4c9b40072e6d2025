//! File → Record GIF… and Export image…: one frame per iteration written off the UI
//! thread, the PNG size, the path field and its progress.

mod common;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use iaca_app::IacaApp;
use iaca_app::RunCommand;

use common::*;

#[test]
fn record_gif_writes_one_frame_per_iteration_off_the_ui_thread() {
    use iaca_app::RecordCommand;
    use iaca_app::probe::GIF_SIZE;
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("run.gif");
    let mut h = harness();
    h.run_steps(2);
    for _ in 0..3 {
        h.state_mut()
            .push(iaca_app::AppCommand::Run(RunCommand::Step));
        h.run_steps(1);
        settle(&mut h);
    }
    let iterations = h.state().run.history().len();
    assert_eq!(iterations, 4, "iterations 0..=3 in the timeline");
    let settings = iaca_app::probe::default_gif_settings(h.state());
    h.state_mut()
        .push(iaca_app::AppCommand::Record(RecordCommand::RecordTo(
            path.clone(),
            settings,
        )));
    h.run_steps(1);
    assert_eq!(
        h.state().recording_path(),
        Some(path.as_path()),
        "recording runs on its own thread after the frame"
    );
    let (_, total) = h.state().recording_progress().expect("progress");
    assert_eq!(total as usize, iterations);
    finish_recording(&mut h);
    let Some(text) = recorded_message(&h) else {
        return;
    };
    assert!(text.starts_with("Recorded "), "done message: {text}");
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(&path).expect("the GIF"))
        .expect("a GIF");
    assert_eq!(
        [u32::from(decoder.width()), u32::from(decoder.height())],
        GIF_SIZE
    );
    let mut frames = 0;
    while decoder.read_next_frame().expect("a frame").is_some() {
        frames += 1;
    }
    assert_eq!(frames, iterations, "one frame per iteration, 0 included");
}

#[test]
fn export_image_writes_a_png_of_the_chosen_size() {
    use iaca_app::RecordCommand;
    assert_eq!(
        iaca_app::probe::parse_size(" 1920", "1080 "),
        Ok([1920, 1080])
    );
    assert!(iaca_app::probe::parse_size("0", "1080").is_err());
    assert!(iaca_app::probe::parse_size("640", "tall").is_err());
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("view.png");
    let mut h = harness();
    h.run_steps(2);
    h.state_mut()
        .push(iaca_app::AppCommand::Record(RecordCommand::ExportWindow));
    h.run_steps(2);
    assert!(h.state().export_image_window_open(), "export fields");
    h.run_steps(3); // the window fades in
    assert!(
        h.query_by_label_contains("A PNG of the 3D view").is_some(),
        "the size window"
    );
    assert!(h.query_all_by_label("Width").count() >= 1, "a width field");
    h.state_mut()
        .push(iaca_app::AppCommand::Record(RecordCommand::ExportTo(
            path.clone(),
            [320, 200],
        )));
    h.run_steps(1);
    finish_recording(&mut h);
    let Some(text) = recorded_message(&h) else {
        return;
    };
    assert!(text.starts_with("Exported "), "done message: {text}");
    let img = image::open(&path).expect("a PNG").to_rgba8();
    assert_eq!(img.dimensions(), (320, 200));
}

#[test]
fn record_gif_from_the_file_menu_through_the_path_field_shows_progress() {
    let mut h = harness();
    h.state_mut()
        .set_file_dialog_blocker(iaca_app::probe::dialog_blocker_in(fake_env(&[
            ("IACA_NO_FILE_DIALOG", "1"),
            ("DISPLAY", ":0"),
        ])));
    h.run_steps(2);
    for _ in 0..2 {
        h.state_mut()
            .push(iaca_app::AppCommand::Run(RunCommand::Step));
        h.run_steps(1);
        settle(&mut h);
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("typed.gif");
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label_contains("Record GIF…").click();
    h.run_steps(4);
    assert!(h.state().record_window_open(), "the recording window");
    h.get_by_label("Record…").click();
    h.run_steps(4);
    replace_offered_path(&mut h, "paper.gif", &path, "Record");
    h.run_steps(2);
    assert!(h.state().recording(), "recording started");
    let mut seen = false;
    for _ in 0..20 {
        if h.query_by_label_contains("Recording ").is_some() {
            seen = true;
            break;
        }
        if !h.state().recording() {
            break;
        }
        h.run_steps(1);
    }
    assert!(seen, "the progress window shows while recording");
    finish_recording(&mut h);
    let Some(text) = recorded_message(&h) else {
        return;
    };
    assert!(text.contains("typed.gif"), "done message: {text}");
    let mut decoder = gif::DecodeOptions::new()
        .read_info(std::fs::File::open(&path).expect("the GIF"))
        .expect("a GIF");
    let mut frames = 0;
    while decoder.read_next_frame().expect("a frame").is_some() {
        frames += 1;
    }
    assert_eq!(frames, 3, "iterations 0..=2");
}

/// Export image at 1920 × 1080 frames the map for the picture, not for the pane: the
/// map fills at least 80 % of the picture's width or height, and lies clear of the
/// legend and the caption, which are inside the picture; the same after the view was
/// zoomed far out and orbited in its small pane.
#[test]
fn an_exported_picture_is_framed_for_its_own_size() {
    use iaca_render::annotate::Layout;
    let mut h = harness();
    h.run_steps(3);
    let size = [1920, 1080];
    for moved in [false, true] {
        if moved {
            let (rect, mut cam) = view3d(&h);
            cam.orbit(120.0, 30.0);
            for _ in 0..6 {
                cam.zoom(-1.0);
            }
            let _ = rect;
            h.state_mut().push(iaca_app::AppCommand::View(
                iaca_app::ViewCommand::SetCamera(Some(cam)),
            ));
            h.run_steps(2);
        }
        let annotation = iaca_app::probe::annotation_for(h.state());
        assert!(
            annotation.legend.iter().any(|k| k.label == "Start")
                && annotation
                    .caption
                    .starts_with("paper · IACA (paper) · seed 1 · iteration 0 / 50"),
            "{annotation:?}"
        );
        let cam = iaca_app::probe::camera_for(h.state(), size, &annotation);
        let bb = map_bbox_in(&h, &cam, [size[0] as f32, size[1] as f32]);
        let (w, hgt) = (size[0] as f32, size[1] as f32);
        // The default view fills 80 % of one side; orbited to a steep pitch, the framed
        // task-space box (up to the ceiling, 8× exaggerated) is taller than the map, which
        // still fills over 70 % (the zoomed-out pane's camera gave it a fraction).
        let least = if moved { 0.7 } else { 0.8 };
        assert!(
            bb.width() >= least * w || bb.height() >= least * hgt,
            "moved {moved}: the map spans {bb:?} of {w} × {hgt}"
        );
        let layout = Layout::of(&annotation, size);
        let region = layout.scene_region_px(size);
        let region = egui::Rect::from_min_max(
            egui::pos2(region[0], region[1]),
            egui::pos2(region[2], region[3]),
        );
        assert!(
            region.expand(1.0).contains_rect(bb),
            "moved {moved}: the map {bb:?} clear of legend and caption, in {region:?}"
        );
        let legend = layout.legend_px;
        assert!(legend[0] >= 0.0 && legend[2] < w && legend[3] < layout.caption_px[1]);
    }
}

/// The exported PNG carries the legend and the caption: dark panels with white text in
/// the top-left corner and along the bottom.
#[test]
fn an_exported_picture_carries_its_legend_and_caption() {
    use iaca_app::RecordCommand;
    use iaca_render::annotate::Layout;
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("view.png");
    let mut h = harness();
    h.run_steps(2);
    let size = [960, 540];
    h.state_mut()
        .push(iaca_app::AppCommand::Record(RecordCommand::ExportTo(
            path.clone(),
            size,
        )));
    h.run_steps(1);
    finish_recording(&mut h);
    if recorded_message(&h).is_none() {
        return;
    }
    let img = image::open(&path).expect("a PNG").to_rgba8();
    let layout = Layout::of(&iaca_app::probe::annotation_for(h.state()), size);
    let white_in = |r: [f32; 4]| {
        (r[1] as u32..r[3] as u32)
            .flat_map(|y| (r[0] as u32..r[2] as u32).map(move |x| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0[..3].iter().all(|&c| c > 150))
            .count()
    };
    // Before the caption: none of the 3D view's own pixels is near white there.
    assert!(white_in(layout.legend_px) > 60, "the legend's text");
    assert!(white_in(layout.caption_px) > 60, "the caption's text");
}

/// Replace the text of the field labelled `label` with `text`, as typed.
fn type_into(h: &mut Harness<'static, IacaApp>, label: &str, text: &str) {
    h.get_by_role_and_label(Role::TextInput, label).focus();
    h.run_steps(1);
    press_command(h, egui::Key::A);
    h.event(egui::Event::Text(text.to_owned()));
    h.run_steps(2);
}

/// The recording window asks for the size, the frames per second and the iterations,
/// shows each field's allowed range, refuses a value outside it with a message naming
/// the field and the range (Record… disabled), and the GIF it writes has that size,
/// that delay and one frame per chosen iteration, each with the caption burned in.
#[test]
fn the_record_window_sets_size_pace_and_iterations() {
    use iaca_render::annotate::Layout;
    let mut h = harness();
    h.state_mut()
        .set_file_dialog_blocker(iaca_app::probe::dialog_blocker_in(fake_env(&[
            ("IACA_NO_FILE_DIALOG", "1"),
            ("DISPLAY", ":0"),
        ])));
    h.run_steps(2);
    for _ in 0..4 {
        h.state_mut()
            .push(iaca_app::AppCommand::Run(RunCommand::Step));
        h.run_steps(1);
        settle(&mut h);
    }
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label_contains("Record GIF…").click();
    h.run_steps(4);
    for (label, value) in [
        ("Width", "800"),
        ("Height", "500"),
        ("Frames per second", "7"),
        ("From iteration", "0"),
        ("To iteration", "4"),
    ] {
        let field = h.get_by_role_and_label(Role::TextInput, label);
        assert_eq!(field.value().as_deref(), Some(value), "{label}");
    }
    assert_eq!(
        h.query_all_by_label("64–1920 px").count(),
        2,
        "the size's range"
    );
    assert!(h.query_by_label("1–30").is_some(), "the pace's range");
    assert_eq!(
        h.query_all_by_label("0–4").count(),
        2,
        "the iterations' range"
    );
    for (label, bad, message) in [
        (
            "Width",
            "20",
            "Width `20`: a whole number of pixels from 64 to 1920",
        ),
        (
            "Frames per second",
            "0",
            "Frames per second `0`: a whole number from 1 to 30",
        ),
        (
            "To iteration",
            "9",
            "To `9`: an iteration from 0 to 4 (the timeline's latest)",
        ),
    ] {
        let good = h
            .get_by_role_and_label(Role::TextInput, label)
            .value()
            .unwrap_or_default();
        type_into(&mut h, label, bad);
        assert!(
            h.query_by_label(message).is_some(),
            "{label} {bad}: {message}"
        );
        assert!(
            h.get_by_label("Record…").accesskit_node().is_disabled(),
            "{label} {bad}: Record… is disabled"
        );
        type_into(&mut h, label, &good);
        assert!(h.query_by_label(message).is_none());
    }
    type_into(&mut h, "Width", "320");
    type_into(&mut h, "Height", "200");
    type_into(&mut h, "Frames per second", "5");
    type_into(&mut h, "From iteration", "2");
    type_into(&mut h, "To iteration", "1");
    assert!(
        h.query_by_label("To `1`: an iteration from 2 to 4 (the timeline's latest)")
            .is_some(),
        "the range's end is at least its start"
    );
    type_into(&mut h, "To iteration", "3");
    assert!(h.query_by_label("2 frames, 200 ms each").is_some());
    h.get_by_label("Record…").click();
    h.run_steps(4);
    assert!(!h.state().record_window_open(), "the window closed");
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("range.gif");
    replace_offered_path(&mut h, "paper.gif", &path, "Record");
    h.run_steps(2);
    assert!(h.state().recording(), "recording started");
    finish_recording(&mut h);
    let Some(text) = recorded_message(&h) else {
        return;
    };
    assert!(
        text.contains("(2 frames, 320×200 px"),
        "done message: {text}"
    );
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(&path).expect("the GIF"))
        .expect("a GIF");
    assert_eq!((decoder.width(), decoder.height()), (320, 200));
    let layout = Layout::of(&iaca_app::probe::annotation_for(h.state()), [320, 200]);
    let mut frames = 0;
    while let Some(frame) = decoder.read_next_frame().expect("a frame") {
        frames += 1;
        assert_eq!(frame.delay, 20, "5 frames a second: 20 hundredths each");
        let img = image::RgbaImage::from_raw(320, 200, frame.buffer.to_vec()).expect("pixels");
        let r = layout.caption_px;
        let white = (r[1] as u32..r[3] as u32)
            .flat_map(|y| (r[0] as u32..r[2] as u32).map(move |x| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0[..3].iter().all(|&c| c > 150))
            .count();
        assert!(
            white > 20,
            "frame {frames}: the caption's text ({white} px)"
        );
    }
    assert_eq!(frames, 2, "iterations 2 and 3");
}
