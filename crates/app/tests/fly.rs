//! *Fly*: the shown best path's flyable track played back in time. The aircraft glyph
//! starts at the start and moves towards the goal as frames pass (kittest's frames are
//! a fixed 0.25 s apart), the status line shows the flight clock, the chase camera
//! follows the aircraft until the view is moved, Fly again or Esc ends the flight, the
//! goal ends it, and without a best path there is nothing to fly. The glyph is drawn in
//! both views (through wgpu).

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use iaca_app::{AppCommand, IacaApp, Pane, PresentCommand, ViewCommand, ViewMode};

use common::*;

/// kittest's time between frames, s.
const FRAME_DT_S: f64 = 0.25;

/// The aircraft glyph in the main pane's overlays, if one is drawn.
fn aircraft(h: &Harness<'static, IacaApp>) -> Option<iaca_render::AircraftMarker> {
    h.state().view.overlays().aircraft
}

/// The shown best path's track's (start, goal, duration_s).
fn ends(h: &Harness<'static, IacaApp>) -> ([f32; 3], [f32; 3], f64) {
    let t = h.state().view.track(Pane::Main).expect("a track").clone();
    let p = |s: &iaca::track::TrackSample| [s.x_km as f32, s.y_km as f32, s.z_km as f32];
    (
        p(t.track.samples.first().expect("samples")),
        p(t.track.samples.last().expect("samples")),
        t.track.duration_s,
    )
}

fn dist_xy_km(a: [f32; 3], b: [f32; 3]) -> f32 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// A harness after Run to end, settled.
fn finished() -> Harness<'static, IacaApp> {
    let mut h = harness();
    h.run_steps(2);
    run_to_end(&mut h);
    settle(&mut h);
    h
}

/// Guards the playback: Fly puts the glyph at the start, each frame moves it the time
/// scale × 0.25 s of flight further towards the goal, and the goal ends the flight.
#[test]
fn fly_moves_the_aircraft_from_the_start_to_the_goal() {
    let mut h = finished();
    assert!(aircraft(&h).is_none(), "no glyph before Fly");
    let (start, goal, duration_s) = ends(&h);
    let scale = f64::from(h.state().state.fly_time_scale);
    assert_eq!(scale, f64::from(iaca_app::fly::DEFAULT_TIME_SCALE));
    assert!(
        (20.0..40.0).contains(&(duration_s / scale)),
        "the paper's flight plays in about 30 s, not {} s",
        duration_s / scale
    );
    h.get_by_label("Fly").click();
    h.run_steps(2);
    let first = h.state().flight().expect("flying");
    let a0 = aircraft(&h).expect("the glyph");
    // Two frames' flight at most: 2 × 0.25 s × 150 × 25 m/s ≈ 1.9 km from the start.
    assert!(
        dist_xy_km(a0.position_km, start) < 2.5,
        "the glyph starts at the start: {:?} vs {start:?}",
        a0.position_km
    );
    let mut last_t = first.t_s;
    let mut last_goal_km = dist_xy_km(a0.position_km, goal);
    for _ in 0..10 {
        h.run_steps(4);
        let t = h.state().flight().expect("still flying").t_s;
        assert!(
            (t - last_t - 4.0 * FRAME_DT_S * scale).abs() < 1e-6,
            "4 frames fly {} s, not {} s",
            t - last_t,
            4.0 * FRAME_DT_S * scale
        );
        let a = aircraft(&h).expect("the glyph");
        let want =
            iaca_app::fly::state_at(&h.state().view.track(Pane::Main).expect("track").track, t)
                .expect("a state");
        assert_eq!(a, want.marker(), "the glyph is where the track is at {t} s");
        last_t = t;
        let to_goal = dist_xy_km(a.position_km, goal);
        assert!(
            to_goal < last_goal_km + 2.0,
            "the glyph heads for the goal: {to_goal} km left, {last_goal_km} before"
        );
        last_goal_km = to_goal;
    }
    assert!(
        last_goal_km < dist_xy_km(start, goal) - 10.0,
        "{last_goal_km} km left"
    );
    // On to the goal: the flight ends there and says so.
    for _ in 0..400 {
        if h.state().flight().is_none() {
            break;
        }
        h.step();
    }
    assert!(h.state().flight().is_none(), "the flight ended at the goal");
    assert!(aircraft(&h).is_none(), "no glyph after the flight");
    let (_, text) = h.state().message().expect("a message");
    assert!(text.starts_with("Landed at the goal"), "{text}");
}

/// Guards the clock: while flying the status line reads "Flying m:ss / m:ss (×150)",
/// the total being the track's flight time; the time scale changes it and the pace.
#[test]
fn the_status_line_shows_the_flight_clock() {
    let mut h = finished();
    let (_, _, duration_s) = ends(&h);
    h.get_by_label("Fly").click();
    h.run_steps(4);
    let t = h.state().flight().expect("flying").t_s;
    let want = iaca_app::fly::clock_text(t, duration_s, 150.0);
    assert!(
        want.ends_with("(×150)") && want.starts_with("Flying "),
        "{want}"
    );
    assert!(
        h.query_by_label(&want).is_some(),
        "the status line reads {want:?}; it has {:?}",
        painted_texts(&h)
            .into_iter()
            .map(|(_, s)| s)
            .filter(|s| s.contains("Fly"))
            .collect::<Vec<_>>()
    );
    h.state_mut()
        .push(AppCommand::View(ViewCommand::SetFlyTimeScale(600.0)));
    h.step();
    let t0 = h.state().flight().expect("flying").t_s;
    h.step();
    let t1 = h.state().flight().expect("flying").t_s;
    assert!((t1 - t0 - FRAME_DT_S * 600.0).abs() < 1e-6, "{}", t1 - t0);
    let want = iaca_app::fly::clock_text(t1, duration_s, 600.0);
    assert!(h.query_by_label(&want).is_some(), "{want}");
    assert_eq!(
        h.state().state.fly_time_scale,
        600.0,
        "kept in the settings"
    );
}

/// Guards the chase camera: it looks at the aircraft frame after frame; moving the view
/// by hand lets go of it, and the flight goes on.
#[test]
fn the_chase_camera_follows_the_aircraft_until_the_view_is_moved() {
    let mut h = finished();
    h.get_by_label("Chase camera").click();
    h.run_steps(2);
    assert!(h.state().state.fly_chase);
    h.get_by_label("Fly").click();
    h.step();
    let mut targets = Vec::new();
    for _ in 0..4 {
        h.run_steps(3);
        let cam = h.state().state.camera.expect("the chase camera");
        let a = aircraft(&h).expect("the glyph");
        assert!(
            dist_xy_km(cam.target_km, a.position_km) < 1e-3,
            "the camera looks at the aircraft: {:?} vs {:?}",
            cam.target_km,
            a.position_km
        );
        targets.push(cam.target_km);
    }
    assert!(
        targets.windows(2).all(|w| dist_xy_km(w[0], w[1]) > 0.5),
        "the camera moves with the aircraft: {targets:?}"
    );
    // A drag in the 3D view: the camera stays where the user put it, the flight goes on.
    let from = open_ground_pos(&h);
    drag(&mut h, from, from + egui::vec2(120.0, 0.0));
    let f = h.state().flight().expect("still flying");
    assert!(!f.chase, "the drag let go of the aircraft");
    let cam = h.state().state.camera;
    h.run_steps(4);
    assert_eq!(h.state().state.camera, cam, "the camera no longer chases");
    assert!(
        h.state().flight().expect("flying").t_s > f.t_s,
        "the flight goes on"
    );
}

/// Guards ending a flight: Fly again, and Esc, each end it and take the glyph away.
#[test]
fn fly_again_or_esc_ends_the_flight() {
    let mut h = finished();
    h.get_by_label("Fly").click();
    h.run_steps(3);
    assert!(h.state().flight().is_some() && aircraft(&h).is_some());
    h.get_by_label("Fly").click();
    h.run_steps(2);
    assert!(h.state().flight().is_none(), "Fly again ends the flight");
    assert!(aircraft(&h).is_none());
    h.get_by_label("Fly").click();
    h.run_steps(3);
    assert!(h.state().flight().is_some());
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert!(h.state().flight().is_none(), "Esc ends the flight");
    assert!(aircraft(&h).is_none());
}

/// Guards presentation mode: its overlay offers Fly, which chases the aircraft there;
/// Esc ends the flight before it leaves presentation mode.
#[test]
fn presentation_mode_flies_with_the_chase_camera() {
    let mut h = finished();
    assert!(!h.state().state.fly_chase, "off outside presentation mode");
    h.state_mut()
        .push(AppCommand::Present(PresentCommand::SetOn(true)));
    h.run_steps(3);
    h.get_by_label("Fly").click();
    h.run_steps(3);
    assert!(h.state().flight().expect("flying").chase, "chasing");
    let t = h.state().flight().expect("flying").t_s;
    let (_, _, duration_s) = ends(&h);
    let want = iaca_app::fly::clock_text(t, duration_s, 150.0);
    assert!(
        h.query_by_label(&want).is_some(),
        "the overlay shows {want}"
    );
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert!(h.state().flight().is_none(), "Esc ends the flight");
    assert_eq!(
        h.state().fullscreen_requested(),
        Some(true),
        "still presenting"
    );
}

/// Guards the enabled state: before any run there is no best path, so Fly is greyed
/// out and a Fly command only says why.
#[test]
fn fly_is_disabled_without_a_path() {
    let mut h = harness();
    h.run_steps(3);
    assert!(h.state().view.track(Pane::Main).is_none());
    assert!(h.get_by_label("Fly").accesskit_node().is_disabled());
    h.get_by_label("Fly").click();
    h.run_steps(2);
    assert!(h.state().flight().is_none());
    h.state_mut().push(AppCommand::View(ViewCommand::Fly(true)));
    h.run_steps(2);
    assert!(h.state().flight().is_none());
    let (_, text) = h.state().message().expect("a message");
    assert!(text.contains("No track to fly"), "{text}");
    // After a run it is offered.
    run_to_end(&mut h);
    settle(&mut h);
    assert!(!h.get_by_label("Fly").accesskit_node().is_disabled());
}

/// Pixels of `img` within `rect` (points, scaled by `ppp`) in the aircraft's colour.
fn aircraft_pixels(img: &image::RgbaImage, rect: egui::Rect, ppp: f32) -> usize {
    let [r, g, b] = iaca_render::palette::rgb(iaca_render::palette::AIRCRAFT);
    let mut n = 0;
    for y in (rect.top() * ppp) as u32..((rect.bottom() * ppp) as u32).min(img.height()) {
        for x in (rect.left() * ppp) as u32..((rect.right() * ppp) as u32).min(img.width()) {
            let p = img.get_pixel(x, y).0;
            if p[0].abs_diff(r) < 24 && p[1].abs_diff(g) < 24 && p[2].abs_diff(b) < 24 {
                n += 1;
            }
        }
    }
    n
}

/// Guards the glyph as drawn: in flight, the aircraft's colour shows in the 3D view and
/// in the top view (Split), and not before. With `IACA_FLY_SHOTS=DIR` the pictures are
/// also written there.
#[test]
fn the_aircraft_is_drawn_in_both_views() {
    let Some(mut h) = wgpu_harness() else { return };
    h.run_steps(2);
    run_to_end(&mut h);
    settle(&mut h);
    assert_eq!(h.state().state.view_mode, ViewMode::Split);
    let shots = std::env::var_os("IACA_FLY_SHOTS").map(std::path::PathBuf::from);
    let count = |h: &mut Harness<'static, IacaApp>, name: &str| {
        let r3 = h.state().view.view3d_rect().expect("3D view");
        let img = h.render().expect("render the app");
        let ppp = img.width() as f32 / 1500.0;
        if let Some(dir) = &shots {
            img.save(dir.join(format!("{name}.png")))
                .expect("write the picture");
        }
        // The top view: the central area beside the 3D pane, above the status line.
        let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1500.0, 920.0));
        let top = if r3.left() > screen.center().x - 300.0 {
            egui::Rect::from_x_y_ranges(0.0..=r3.left(), r3.y_range())
        } else {
            egui::Rect::from_x_y_ranges(r3.right()..=1500.0, r3.y_range())
        };
        (
            aircraft_pixels(&img, r3, ppp),
            aircraft_pixels(&img, top, ppp),
        )
    };
    let (before3, before_top) = count(&mut h, "before");
    h.get_by_label("Fly").click();
    h.run_steps(50);
    let (in3, in_top) = count(&mut h, "flying_split");
    assert!(
        in3 > before3 + 60,
        "the glyph shows in the 3D view ({before3} → {in3} pixels)"
    );
    assert!(
        in_top > before_top + 60,
        "the glyph shows in the top view ({before_top} → {in_top} pixels)"
    );
    if shots.is_some() {
        h.state_mut()
            .push(AppCommand::View(ViewCommand::SetFlyChase(true)));
        h.state_mut()
            .push(AppCommand::View(ViewCommand::SetViewMode(ViewMode::ThreeD)));
        h.run_steps(8);
        count(&mut h, "flying_3d_chase");
    }
}

/// Run frames until one asks for no next frame (the background threads quiet);
/// whether that happened within `limit` frames.
fn idles_within(h: &mut Harness<'static, IacaApp>, limit: usize) -> bool {
    for _ in 0..limit {
        h.step();
        if !h.ctx.has_requested_repaint() {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    false
}

/// Guards the frame budget: a flight asks for the next frame every frame, and nothing
/// does once it has ended (the app idles again).
#[test]
fn frames_are_asked_for_only_while_flying() {
    let mut h = finished();
    assert!(idles_within(&mut h, 40), "idle before Fly");
    h.get_by_label("Fly").click();
    h.run_steps(2);
    for _ in 0..8 {
        h.step();
        assert!(h.ctx.has_requested_repaint(), "flying asks for frames");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    h.get_by_label("Fly").click();
    h.run_steps(1);
    assert!(h.state().flight().is_none());
    assert!(idles_within(&mut h, 40), "idle after the flight");
}
