//! Tests of the renderer: camera maths (no GPU) and rendered pixels on a headless
//! adapter (lavapipe in CI: `WGPU_BACKEND=vulkan`).

use std::path::PathBuf;
use std::sync::Arc;

use egui_wgpu::wgpu;
use iaca::{Colony, ColonyParams, Scenario, Variant, World, optimal};

use super::*;

type Gpu = (wgpu::Device, wgpu::Queue, wgpu::AdapterInfo);

/// The shared headless device, or `None` (test skipped) when there is no adapter.
/// With `CI=true` a missing adapter is a failure naming the packages to install.
pub(crate) fn gpu() -> Option<&'static Gpu> {
    match crate::shared_headless_device() {
        Ok(g) => Some(g),
        Err(e) => {
            if std::env::var("CI").is_ok_and(|v| v == "true" || v == "1") {
                panic!(
                    "{e}\nCI=true: the render tests need a wgpu adapter; install the Debian packages \
                     `mesa-vulkan-drivers libvulkan1` (apt-get install -y --no-install-recommends \
                     mesa-vulkan-drivers libvulkan1) and run with WGPU_BACKEND=vulkan"
                );
            }
            eprintln!("SKIPPED: {e}");
            None
        }
    }
}

fn render(
    gpu: &Gpu,
    world: &World,
    overlays: &Overlays,
    camera: &OrbitCamera,
    size: [u32; 2],
) -> image::RgbaImage {
    render_image_on(
        &gpu.0,
        &gpu.1,
        world,
        overlays,
        camera,
        &ViewSettings::default(),
        size,
    )
    .expect("render")
}

fn pixel_at(img: &image::RgbaImage, p: [f32; 2]) -> [u8; 3] {
    let x = (p[0].floor() as u32).min(img.width() - 1);
    let y = (p[1].floor() as u32).min(img.height() - 1);
    let c = img.get_pixel(x, y).0;
    [c[0], c[1], c[2]]
}

fn close(a: [u8; 3], b: [u8; 3], tol: u8) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= tol)
}

fn colony_after(world: &Arc<World>, iterations: u32, seed: u64) -> Colony {
    let mut c = Colony::new(
        world.clone(),
        Variant::Iaca,
        ColonyParams::paper_defaults(),
        seed,
    )
    .expect("colony");
    for _ in 0..iterations {
        c.step();
    }
    c
}

#[test]
fn camera_project_and_ray_agree() {
    let world = World::new(&Scenario::paper()).expect("world");
    let vp = [640.0, 400.0];
    for cam in [
        OrbitCamera::default_for(&world),
        OrbitCamera::top_down(&world),
    ] {
        for exag in [1.0, 8.0] {
            for px in [[320.0, 200.0], [10.0, 15.0], [600.0, 380.0]] {
                let (o, d) = cam.ray_km(px, vp, exag);
                let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                assert!((len - 1.0).abs() < 1e-4, "unit direction, got {len}");
                for t in [5.0f32, 50.0, 150.0] {
                    let p = [0, 1, 2].map(|k| f64::from(o[k] + d[k] * t));
                    let q = cam.project_km(p, vp, exag).expect("in front");
                    assert!(
                        (q[0] - px[0]).abs() < 0.2 && (q[1] - px[1]).abs() < 0.2,
                        "{px:?} -> {p:?} -> {q:?}"
                    );
                }
            }
        }
        // The target is in the middle of the view; a point behind the eye is not projected.
        let t = cam.target_km.map(f64::from);
        let c = cam.project_km(t, vp, 8.0).expect("target visible");
        assert!((c[0] - 320.0).abs() < 0.01 && (c[1] - 200.0).abs() < 0.01);
    }
    let cam = OrbitCamera::default_for(&world);
    let (o, d) = cam.ray_km([320.0, 200.0], vp, 8.0);
    let behind = [0, 1, 2].map(|k| f64::from(o[k] - d[k] * 50.0));
    assert_eq!(cam.project_km(behind, vp, 8.0), None);
    // The default view shows start (left, nearer) and goal (right).
    let s = cam
        .project_km(marker_head_km(&world, world.start()), vp, 8.0)
        .expect("start");
    let g = cam
        .project_km(marker_head_km(&world, world.goal()), vp, 8.0)
        .expect("goal");
    for p in [s, g] {
        assert!(
            (0.0..640.0).contains(&p[0]) && (0.0..400.0).contains(&p[1]),
            "{p:?}"
        );
    }
    assert!(s[0] < g[0], "start {s:?} left of goal {g:?}");
}

/// Angle difference wrapped into (−π, π], so a yaw check does not trip over the wrap.
fn angle_diff(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(std::f32::consts::TAU);
    if d > std::f32::consts::PI {
        d - std::f32::consts::TAU
    } else {
        d
    }
}

/// Guards the orbit, zoom and pan contract of [`OrbitCamera`]: a small drag turns yaw and pitch
/// by exactly [`camera::ORBIT_RAD_PER_PX`] per pixel (right = clockwise, down = steeper), far drags
/// stop exactly at [`camera::MIN_PITCH_RAD`] / [`camera::MAX_PITCH_RAD`], yaw stays wrapped,
/// the wheel scales the distance by `exp(-wheel · ZOOM_PER_UNIT)` within
/// [`camera::MIN_DISTANCE_KM`] / [`camera::MAX_DISTANCE_KM`], and a pan moves the ground with the mouse.
#[test]
fn camera_controls_stay_in_range() {
    use camera::{
        MAX_DISTANCE_KM, MAX_PITCH_RAD, MIN_DISTANCE_KM, MIN_PITCH_RAD, ORBIT_RAD_PER_PX,
        ZOOM_PER_UNIT,
    };
    let world = World::new(&Scenario::paper()).expect("world");
    let home = OrbitCamera::default_for(&world);
    assert!(
        home.pitch_rad > MIN_PITCH_RAD + 0.1 && home.pitch_rad < MAX_PITCH_RAD - 0.1,
        "the default view is oblique: {}",
        home.pitch_rad
    );

    // An ordinary small drag: 25 px right, 15 px down.
    let mut cam = home;
    cam.orbit(25.0, 15.0);
    let dyaw = angle_diff(cam.yaw_rad, home.yaw_rad);
    assert!(
        (dyaw - -25.0 * ORBIT_RAD_PER_PX).abs() < 1e-5,
        "drag right turns the eye clockwise by 25 px · {ORBIT_RAD_PER_PX} rad: Δyaw = {dyaw}"
    );
    let dpitch = cam.pitch_rad - home.pitch_rad;
    assert!(
        (dpitch - 15.0 * ORBIT_RAD_PER_PX).abs() < 1e-5,
        "drag down raises the eye by 15 px · {ORBIT_RAD_PER_PX} rad: Δpitch = {dpitch}"
    );
    assert_eq!(
        (cam.target_km, cam.distance_km),
        (home.target_km, home.distance_km),
        "orbiting keeps target and distance"
    );
    // The opposite drag comes back.
    cam.orbit(-25.0, -15.0);
    assert!(angle_diff(cam.yaw_rad, home.yaw_rad).abs() < 1e-5);
    assert!((cam.pitch_rad - home.pitch_rad).abs() < 1e-5);

    // Far drags stop exactly at the bounds, and come back from there at once.
    cam.orbit(0.0, 1e6);
    assert_eq!(cam.pitch_rad, MAX_PITCH_RAD, "far down: straight down");
    cam.orbit(0.0, -1e6);
    assert_eq!(
        cam.pitch_rad, MIN_PITCH_RAD,
        "far up: just above the horizon"
    );
    cam.orbit(0.0, 10.0);
    assert!(
        (cam.pitch_rad - (MIN_PITCH_RAD + 10.0 * ORBIT_RAD_PER_PX)).abs() < 1e-6,
        "no wind-up past the bound: {}",
        cam.pitch_rad
    );
    // Many turns of yaw stay wrapped into (−π, π] and land where the drag says.
    let mut spun = home;
    spun.orbit(10_000.0, 0.0);
    assert!(
        spun.yaw_rad > -std::f32::consts::PI && spun.yaw_rad <= std::f32::consts::PI,
        "yaw wrapped: {}",
        spun.yaw_rad
    );
    let want = home.yaw_rad - 10_000.0 * ORBIT_RAD_PER_PX;
    assert!(
        angle_diff(spun.yaw_rad, want).abs() < 1e-3,
        "{} vs {want}",
        spun.yaw_rad
    );

    // Zoom: one wheel step scales the distance by exp(∓wheel · ZOOM_PER_UNIT).
    let mut z = home;
    z.zoom(100.0);
    let want = home.distance_km * (-100.0 * ZOOM_PER_UNIT).exp();
    assert!(
        (z.distance_km - want).abs() < 1e-4 * want,
        "scroll up zooms in: {} vs {want}",
        z.distance_km
    );
    z.zoom(-100.0);
    assert!((z.distance_km - home.distance_km).abs() < 1e-4 * home.distance_km);
    z.zoom(1e6);
    assert_eq!(z.distance_km, MIN_DISTANCE_KM, "zoomed in to the limit");
    z.zoom(-1e6);
    assert_eq!(z.distance_km, MAX_DISTANCE_KM, "zoomed out to the limit");

    // Pan straight down onto the map: the ground under the pointer follows it.
    let vp = [800.0, 600.0];
    let top = OrbitCamera::top_down(&world);
    let ground = top.target_km.map(f64::from);
    let before = top.project_km(ground, vp, 8.0).expect("centre visible");
    for (dx, dy) in [(100.0, 0.0), (0.0, -60.0), (-40.0, 30.0)] {
        let mut panned = top;
        panned.pan(dx, dy, vp);
        let after = panned.project_km(ground, vp, 8.0).expect("still visible");
        assert!(
            (after[0] - before[0] - dx).abs() < 0.5 && (after[1] - before[1] - dy).abs() < 0.5,
            "drag by ({dx}, {dy}) px moved the ground from {before:?} to {after:?}"
        );
    }
    let mut west = top;
    west.pan(100.0, 0.0, vp);
    assert!(
        west.target_km[0] < top.target_km[0],
        "drag right moves the view west"
    );
}

#[test]
fn goal_marker_has_goal_color() {
    let Some(gpu) = gpu() else { return };
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let overlays = overlays_from_colony(&colony_after(&world, 0, 1), None);
    let cam = OrbitCamera::default_for(&world);
    let size = [320, 240];
    let img = render(gpu, &world, &overlays, &cam, size);
    let vp = [size[0] as f32, size[1] as f32];
    for (node, color) in [(world.goal(), GOAL_COLOR), (world.start(), START_COLOR)] {
        let p = cam
            .project_km(marker_head_km(&world, node), vp, 8.0)
            .expect("marker in front of the camera");
        let got = pixel_at(&img, p);
        assert!(
            close(got, color, 10),
            "marker at {p:?}: {got:?}, expected {color:?}"
        );
    }
    // Somewhere else it is not the goal colour (e.g. the image corner: background).
    assert!(!close(pixel_at(&img, [2.0, 2.0]), GOAL_COLOR, 60));
}

#[test]
fn terrain_hides_what_is_behind_it() {
    let Some(gpu) = gpu() else { return };
    let mut s = Scenario::paper();
    s.wind_shears.clear();
    s.peaks.clear();
    let flat = Arc::new(World::new(&s).expect("flat world"));
    s.peaks.push(iaca::scenario::Peak {
        center_km: [60.0, 60.0],
        height_km: 9.0,
        spread_km: [6.0, 6.0],
    });
    let peaked = Arc::new(World::new(&s).expect("world with a peak"));
    let head = marker_head_km(&flat, flat.goal());
    // Low, south-west of the goal, looking at its pillar head across the peak.
    let cam = OrbitCamera {
        target_km: head.map(|v| v as f32),
        yaw_rad: (-135f32).to_radians(),
        pitch_rad: 4f32.to_radians(),
        distance_km: 60.0,
    };
    let size = [320, 240];
    let centre = cam
        .project_km(head, [320.0, 240.0], 8.0)
        .expect("goal in front");
    let visible = render(gpu, &flat, &Overlays::default(), &cam, size);
    assert!(
        close(pixel_at(&visible, centre), GOAL_COLOR, 10),
        "without the peak the goal is seen: {:?}",
        pixel_at(&visible, centre)
    );
    let hidden = render(gpu, &peaked, &Overlays::default(), &cam, size);
    let got = pixel_at(&hidden, centre);
    assert!(
        !close(got, GOAL_COLOR, 60),
        "the peak hides the goal: {got:?}"
    );
}

#[test]
fn heatmap_follows_the_pheromone() {
    let Some(gpu) = gpu() else { return };
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let heat_only = |c: &Colony| Overlays {
        pheromone: overlays_from_colony(c, None).pheromone,
        ..Overlays::default()
    };
    // From iteration 1 (iteration 0's uniform field is not drawn at all).
    let c0 = colony_after(&world, 1, 1);
    let c10 = colony_after(&world, 10, 1);
    let (o0, o10) = (heat_only(&c0), heat_only(&c10));
    let cam = OrbitCamera::top_down(&world);
    let size = [400, 400];
    let before = render(gpu, &world, &o0, &cam, size);
    let after = render(gpu, &world, &o10, &cam, size);
    let (heat0, heat10) = (
        o0.pheromone.as_ref().expect("pheromone"),
        o10.pheromone.as_ref().expect("pheromone"),
    );
    // The nodes whose heat intensity changed most (the untouched ones evaporated from
    // (1 − ρ)·τ0 to the floor τ_min): their colour follows.
    let rich: Vec<u32> = (0..world.node_count() as u32)
        .filter(|&n| {
            (heat10[n as usize] - heat0[n as usize]).abs() > 0.15
                && n != world.goal()
                && !world.is_blocked(n)
        })
        .collect();
    assert!(
        rich.len() >= 10,
        "10 iterations change the pheromone ({} nodes changed)",
        rich.len()
    );
    let vp = [size[0] as f32, size[1] as f32];
    let mut total = 0u32;
    for &n in &rich {
        let [x, y] = world.node_pos_km(n);
        let p = cam
            .project_km([x, y, world.terrain_km(n)], vp, 8.0)
            .expect("visible");
        let (a, b) = (pixel_at(&before, p), pixel_at(&after, p));
        total += a
            .iter()
            .zip(b)
            .map(|(u, v)| u32::from(u.abs_diff(v)))
            .sum::<u32>();
    }
    let mean = total as f32 / rich.len() as f32;
    assert!(mean > 30.0, "mean colour change over rich nodes {mean}");
}

/// Mean absolute channel difference and the fraction of pixels with a channel off by > 40.
fn image_diff(a: &image::RgbaImage, b: &image::RgbaImage) -> (f64, f64) {
    let mut sum = 0u64;
    let mut bad = 0u64;
    for (p, q) in a.pixels().zip(b.pixels()) {
        let d: Vec<u8> = (0..3).map(|k| p.0[k].abs_diff(q.0[k])).collect();
        sum += d.iter().map(|&v| u64::from(v)).sum::<u64>();
        if d.iter().any(|&v| v > 40) {
            bad += 1;
        }
    }
    let n = u64::from(a.width()) * u64::from(a.height());
    (sum as f64 / (3 * n) as f64, bad as f64 / n as f64)
}

/// Colour of the best path (the opaque line `SceneRenderer::set_overlays` draws over a
/// dark halo): the palette's, as in the top view and the legend.
const BEST_PATH_COLOR: [u8; 3] = palette::rgb(palette::BEST);
/// How far above its points the best path is drawn (its `lift_km` in `set_overlays`).
const BEST_PATH_LIFT_KM: f32 = 0.12;

/// The fraction of sample points along `polyline` (every 3 px of its
/// projection through `cam`, inside the image) with a pixel of `color` (±12 per channel)
/// within 1 px, and the number of samples.
fn polyline_coverage(
    img: &image::RgbaImage,
    cam: &OrbitCamera,
    polyline: &[[f32; 3]],
    lift_km: f32,
    color: [u8; 3],
) -> (f64, usize) {
    let vp = [img.width() as f32, img.height() as f32];
    let exag = ViewSettings::default().vertical_exaggeration;
    let projected: Vec<Option<[f32; 2]>> = polyline
        .iter()
        .map(|p| cam.project_km([p[0], p[1], p[2] + lift_km].map(f64::from), vp, exag))
        .collect();
    let (mut hit, mut samples) = (0usize, 0usize);
    for w in projected.windows(2) {
        let (Some(a), Some(b)) = (w[0], w[1]) else {
            continue;
        };
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        let steps = (len / 3.0).ceil().max(1.0) as usize;
        for k in 0..steps {
            let t = k as f32 / steps as f32;
            let q = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
            if !(2.0..vp[0] - 2.0).contains(&q[0]) || !(2.0..vp[1] - 2.0).contains(&q[1]) {
                continue;
            }
            samples += 1;
            let near = (-1..=1).any(|dy| {
                (-1..=1).any(|dx| {
                    close(
                        pixel_at(img, [q[0] + dx as f32, q[1] + dy as f32]),
                        color,
                        12,
                    )
                })
            });
            if near {
                hit += 1;
            }
        }
    }
    (hit as f64 / samples.max(1) as f64, samples)
}

/// Guards the whole 3D picture against `tests/snapshots/render_paper.png`, and (because the
/// diff tolerance exceeds the path's pixel count) that the best path is drawn in
/// [`BEST_PATH_COLOR`] where it projects, which fails once the path is left out.
#[test]
fn snapshot_paper_after_ten_iterations() {
    let Some(gpu) = gpu() else { return };
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let opt = optimal::shortest_path(&world);
    let opt = opt.path().expect("a path");
    let overlays = overlays_from_colony(&colony_after(&world, 10, 1), Some(&opt.nodes));
    let img = render(
        gpu,
        &world,
        &overlays,
        &OrbitCamera::default_for(&world),
        [480, 300],
    );
    // The image diff below tolerates more changed pixels than the best path covers, so the
    // path is checked on its own. Seen from the snapshot's oblique camera much of it is behind
    // peaks or inside translucent cylinders, so the check looks straight down on the same
    // overlays: the path's pixels have its colour along its projection, and lose it once the
    // path is removed from the overlays.
    let top = OrbitCamera::top_down(&world);
    let best = overlays
        .best
        .clone()
        .expect("a best path after 10 iterations");
    let coverage = |o: &Overlays| {
        let shot = render(gpu, &world, o, &top, [480, 300]);
        polyline_coverage(&shot, &top, &best, BEST_PATH_LIFT_KM, BEST_PATH_COLOR)
    };
    let (drawn, samples) = coverage(&overlays);
    assert!(
        samples >= 50,
        "the best path spans the view ({samples} samples)"
    );
    assert!(
        drawn >= 0.8,
        "the best path is drawn in {BEST_PATH_COLOR:?} along its projection: {:.1} % of {samples} \
         samples (need 80 %)",
        drawn * 100.0
    );
    let without = Overlays {
        best: None,
        ..overlays.clone()
    };
    let (absent, _) = coverage(&without);
    assert!(
        absent < 0.1,
        "without the best path the check fails: {:.1} % of the samples still have its colour",
        absent * 100.0
    );
    let path: PathBuf = [
        env!("CARGO_MANIFEST_DIR"),
        "tests",
        "snapshots",
        "render_paper.png",
    ]
    .iter()
    .collect();
    let update = std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|v| v == "1" || v == "true");
    if update || !path.exists() {
        std::fs::create_dir_all(path.parent().expect("parent")).expect("mkdir");
        img.save(&path).expect("write snapshot");
        let ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
        assert!(
            update || !ci,
            "missing snapshot {} (written now; commit it, or run with UPDATE_SNAPSHOTS=1)",
            path.display()
        );
        eprintln!("wrote snapshot {}", path.display());
        return;
    }
    let reference = image::open(&path).expect("read snapshot").to_rgba8();
    assert_eq!(reference.dimensions(), img.dimensions(), "snapshot size");
    let (mean, bad) = image_diff(&reference, &img);
    if mean >= 3.0 || bad >= 0.02 {
        let new = path.with_extension("new.png");
        let _ = img.save(&new);
        panic!(
            "render differs from {}: mean channel difference {mean:.2} (limit 3), {:.2} % pixels off by > 40 \
             (limit 2 %); the new image is {}; UPDATE_SNAPSHOTS=1 accepts it",
            path.display(),
            bad * 100.0,
            new.display()
        );
    }
}

#[test]
fn pheromone_intensities_lie_on_the_run_scale() {
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let colony = colony_after(&world, 5, 3);
    let o = overlays_from_colony(&colony, None);
    let tau = o.pheromone.expect("pheromone");
    assert_eq!(tau.len(), world.node_count());
    let scale = HeatScale::of(&colony);
    for (v, t) in tau.iter().zip(colony.pheromone()) {
        assert_eq!(*v, scale.intensity(t as f32));
    }
    assert!(tau.iter().all(|t| (0.0..=1.0).contains(t)));
    assert!(
        tau.contains(&0.0),
        "nodes evaporated to τ_min are transparent"
    );
    assert!(o.best.is_some());
    assert_eq!(
        o.tours.len() + o.dead_tours.len(),
        20,
        "every ant's tour, split by whether it reached the goal"
    );
}

/// How far above its points the optimum is drawn (its `lift_km` in `set_overlays`).
const OPTIMUM_LIFT_KM: f32 = 0.2;

/// Guards one palette for both views: the 3D view draws the exact optimum (dashed) in
/// `palette::OPTIMUM`, the colour the top view and the legend use, along its projection.
#[test]
fn the_optimum_is_drawn_in_the_palette_colour() {
    let Some(gpu) = gpu() else { return };
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let opt = optimal::shortest_path(&world);
    let opt = opt.path().expect("a path");
    let line = path_polyline(&world, &opt.nodes);
    let only = Overlays {
        optimal: Some(line.clone()),
        ..Overlays::default()
    };
    let top = OrbitCamera::top_down(&world);
    let color = palette::rgb(palette::OPTIMUM);
    let coverage = |o: &Overlays| {
        let shot = render(gpu, &world, o, &top, [480, 300]);
        polyline_coverage(&shot, &top, &line, OPTIMUM_LIFT_KM, color)
    };
    let (drawn, samples) = coverage(&only);
    assert!(
        samples >= 50,
        "the optimum spans the view ({samples} samples)"
    );
    assert!(
        drawn >= 0.3,
        "the dashed optimum is drawn in {color:?} along its projection: {:.1} % of {samples} \
         samples (need 30 %)",
        drawn * 100.0
    );
    let (absent, _) = coverage(&Overlays::default());
    assert!(
        absent < 0.05,
        "without the optimum the check fails: {:.1} %",
        absent * 100.0
    );
}

/// Guards the heatmap against stripes: a single rich node (its neighbours at τ_min) draws one
/// smooth spot centred on the node, not a ring or double lines around it.
#[test]
fn heatmap_spot_has_one_peak_on_its_node() {
    let Some(gpu) = gpu() else { return };
    let world = World::new(&Scenario::paper()).expect("world");
    let (nx, ny) = (world.nx(), world.ny());
    // An open node near the middle whose 9×9 neighbourhood is free and away from the goal.
    let node = (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i, j)))
        .filter(|&(i, j)| i >= 5 && j >= 5 && i + 5 < nx && j + 5 < ny)
        .min_by_key(|&(i, j)| {
            let free = (i - 4..=i + 4)
                .flat_map(|a| (j - 4..=j + 4).map(move |b| (a, b)))
                .all(|(a, b)| {
                    let n = world.node_at(a, b).expect("node");
                    !world.is_blocked(n) && n != world.goal()
                });
            (!free, i.abs_diff(nx / 2) + j.abs_diff(ny / 2))
        })
        .map(|(i, j)| world.node_at(i, j).expect("node"))
        .expect("an open node");
    let mut tau = vec![0.0; world.node_count()];
    tau[node as usize] = 1.0;
    let heat = Overlays {
        pheromone: Some(tau),
        ..Overlays::default()
    };
    let cold = Overlays {
        pheromone: Some(vec![0.0; world.node_count()]),
        ..Overlays::default()
    };
    let cam = OrbitCamera::top_down(&world);
    let size = [800, 800];
    let vp = [size[0] as f32, size[1] as f32];
    let hot_img = render(gpu, &world, &heat, &cam, size);
    let cold_img = render(gpu, &world, &cold, &cam, size);
    let [x, y] = world.node_pos_km(node);
    let z = world.terrain_km(node);
    let centre = cam.project_km([x, y, z], vp, 8.0).expect("visible");
    let pitch = world.pitch_km();
    let right = cam
        .project_km([x + 4.0 * pitch[0], y, z], vp, 8.0)
        .expect("visible");
    let down = cam
        .project_km([x, y + 4.0 * pitch[1], z], vp, 8.0)
        .expect("visible");
    for end in [right, down] {
        // The profile along the line from −4 to +4 node pitches through the node.
        let steps = 160;
        let profile: Vec<f32> = (0..=steps)
            .map(|k| {
                let t = 2.0 * k as f32 / steps as f32 - 1.0;
                let p = [
                    centre[0] + t * (end[0] - centre[0]),
                    centre[1] + t * (end[1] - centre[1]),
                ];
                let (a, b) = (pixel_at(&hot_img, p), pixel_at(&cold_img, p));
                a.iter()
                    .zip(b)
                    .map(|(u, v)| f32::from(u.abs_diff(v)))
                    .sum::<f32>()
            })
            .collect();
        let peak = profile.iter().cloned().fold(0.0, f32::max);
        assert!(peak > 60.0, "the rich node shows ({peak})");
        // One peak: rising up to the maximum and falling after it (a little pixel noise allowed).
        let top = profile.iter().position(|&v| v == peak).expect("max");
        let tol = 0.08 * peak;
        let mut run_max = 0.0f32;
        for (k, &v) in profile[..=top].iter().enumerate() {
            assert!(
                v >= run_max - tol,
                "a dip before the peak at sample {k}: {v} after {run_max}; profile {profile:?}"
            );
            run_max = run_max.max(v);
        }
        let mut run_max = 0.0f32;
        for (k, &v) in profile[top..].iter().enumerate().rev() {
            assert!(
                v >= run_max - tol,
                "a dip after the peak at sample {}: {v}; profile {profile:?}",
                top + k
            );
            run_max = run_max.max(v);
        }
        // The plateau of the maximum is centred on the node's projected position (± 2 px).
        let last = profile.iter().rposition(|&v| v >= peak - tol).expect("max");
        let first = profile.iter().position(|&v| v >= peak - tol).expect("max");
        let mid_t = (first + last) as f32 / steps as f32 - 1.0;
        let len = ((end[0] - centre[0]).powi(2) + (end[1] - centre[1]).powi(2)).sqrt();
        assert!(
            (mid_t * len).abs() <= 2.0,
            "peak {:.1} px off the node (len {len})",
            mid_t * len
        );
    }
}

/// Ants moved along a tour of `overlays`, `k` steps in: one ant per tour, at point `k % len`.
fn ants_at(overlays: &Overlays, k: usize) -> Vec<[f32; 3]> {
    overlays.tours.iter().map(|t| t[k % t.len()]).collect()
}

/// Render with a kept [`SceneRenderer`] (as the app does frame after frame).
fn render_kept(
    gpu: &Gpu,
    scene: &mut SceneRenderer,
    overlays: &Overlays,
    camera: &OrbitCamera,
    size: [u32; 2],
) -> image::RgbaImage {
    headless::render_scene_on(
        &gpu.0,
        &gpu.1,
        scene,
        overlays,
        camera,
        &ViewSettings::default(),
        size,
    )
    .expect("render")
}

/// Animated frames (the ants move, their count stays) rewrite the overlay buffers in place:
/// no buffer is created after the first frame, and the image shows the latest positions.
#[test]
fn moving_ants_reuse_the_overlay_buffers() {
    let Some(gpu) = gpu() else { return };
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let cam = OrbitCamera::top_down(&world);
    let size = [400, 400];
    let vp = [size[0] as f32, size[1] as f32];
    let mut scene = SceneRenderer::new(&gpu.0, &gpu.1, &world);
    // One ant at a fixed, distinct place; nothing else drawn, so its pixel is unambiguous.
    let a = world.node_count() as u32 / 3 + 7;
    let b = world.node_count() as u32 * 2 / 3 + 11;
    let at = |n: u32| path_polyline(&world, &[n])[0];
    let frame = |p: [f32; 3]| Overlays {
        ants: vec![p],
        ..Overlays::default()
    };
    let first = render_kept(gpu, &mut scene, &frame(at(a)), &cam, size);
    let after_first = scene.buffers_created();
    for k in 0..50 {
        let t = k as f32 / 49.0;
        let (pa, pb) = (at(a), at(b));
        let p = [0, 1, 2].map(|i| pa[i] + (pb[i] - pa[i]) * t);
        scene.set_overlays(&gpu.0, &gpu.1, &frame(p));
    }
    assert_eq!(
        scene.buffers_created(),
        after_first,
        "50 frames of moving ants created new buffers"
    );
    let last = render_kept(gpu, &mut scene, &frame(at(b)), &cam, size);
    assert_eq!(scene.buffers_created(), after_first);
    let ant = palette::rgb(palette::ANT);
    let px = |p: [f32; 3]| {
        cam.project_km(p.map(f64::from), vp, 8.0)
            .expect("ant in view")
    };
    let lift = |mut p: [f32; 3]| {
        p[2] += 0.15;
        p
    };
    let (pa, pb) = (px(lift(at(a))), px(lift(at(b))));
    assert!(
        close(pixel_at(&first, pa), ant, 12),
        "first frame: ant at a"
    );
    assert!(
        !close(pixel_at(&first, pb), ant, 40),
        "first frame: no ant at b"
    );
    assert!(
        close(pixel_at(&last, pb), ant, 12),
        "last frame: ant at b {:?}",
        pixel_at(&last, pb)
    );
    assert!(
        !close(pixel_at(&last, pa), ant, 40),
        "last frame: no ant left at a"
    );
}

/// An ant in a 800 × 500 recording over the heatmap-free terrain is a readable marker:
/// at least 6 × 6 pixels of its colour, ringed by a dark outline on every side.
#[test]
fn an_ant_marker_reads_in_a_recording() {
    let Some(gpu) = gpu() else { return };
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let cam = OrbitCamera::top_down(&world);
    let size = [800, 500];
    let vp = [size[0] as f32, size[1] as f32];
    let node = world.node_count() as u32 / 2 + 5;
    let at = path_polyline(&world, &[node])[0];
    let overlays = Overlays {
        ants: vec![at],
        ..Overlays::default()
    };
    let img = render(gpu, &world, &overlays, &cam, size);
    let centre = cam
        .project_km([at[0], at[1], at[2] + 0.16].map(f64::from), vp, 8.0)
        .expect("the ant in view");
    let ant = palette::rgb(palette::ANT);
    let (cx, cy) = (centre[0] as i64, centre[1] as i64);
    let near: Vec<(i64, i64)> = (-12..=12)
        .flat_map(|dy| (-12..=12).map(move |dx| (dx, dy)))
        .collect();
    let pixel = |dx: i64, dy: i64| pixel_at(&img, [(cx + dx) as f32, (cy + dy) as f32]);
    let coloured = near
        .iter()
        .filter(|&&(dx, dy)| close(pixel(dx, dy), ant, 12))
        .count();
    assert!(coloured >= 36, "{coloured} pixels of the ant's colour");
    let dark = |c: [u8; 3]| c.iter().all(|&v| v < 40);
    for (dx, dy) in [(5, 0), (-5, 0), (0, 5), (0, -5)] {
        assert!(
            dark(pixel(dx, dy)),
            "no outline {dx},{dy} px from the ant: {:?}",
            pixel(dx, dy)
        );
    }
}

/// A tour list that outgrows the buffer's capacity recreates that buffer once, and the new
/// tours are drawn.
#[test]
fn growing_tours_recreate_the_buffer_once() {
    let Some(gpu) = gpu() else { return };
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let cam = OrbitCamera::top_down(&world);
    let size = [400, 400];
    let vp = [size[0] as f32, size[1] as f32];
    let mut scene = SceneRenderer::new(&gpu.0, &gpu.1, &world);
    let (nx, ny) = (world.nx(), world.ny());
    // A tour along grid row `j` at flight altitude.
    let row = |j: u32| path_polyline(&world, &(0..nx).map(|i| j * nx + i).collect::<Vec<_>>());
    // One short tour along row 2, then many along rows ny/2..ny-3.
    let small = Overlays {
        tours: vec![row(2)[..3].to_vec()],
        ..Overlays::default()
    };
    render_kept(gpu, &mut scene, &small, &cam, size);
    let before = scene.buffers_created();
    let rows: Vec<u32> = (ny / 2..ny - 2).collect();
    let many: Vec<Vec<[f32; 3]>> = (0..2000).map(|k| row(rows[k % rows.len()])).collect();
    let big = Overlays {
        tours: many,
        ..Overlays::default()
    };
    let img = render_kept(gpu, &mut scene, &big, &cam, size);
    let grown = scene.buffers_created() - before;
    assert!(
        (1..=2).contains(&grown),
        "outgrowing the capacity recreates the tour buffers (vertex + index) once: {grown}"
    );
    // Again the same size: fits now, nothing new.
    render_kept(gpu, &mut scene, &big, &cam, size);
    assert_eq!(scene.buffers_created() - before, grown);
    // The new tours are drawn: on row ny - 3 the image differs from the background.
    let bg = render_kept(gpu, &mut scene, &Overlays::default(), &cam, size);
    let q = row(ny - 3)[nx as usize / 2];
    let p = cam
        .project_km([q[0], q[1], q[2] + 0.05].map(f64::from), vp, 8.0)
        .expect("in view");
    let (got, empty) = (pixel_at(&img, p), pixel_at(&bg, p));
    assert!(
        !close(got, empty, 20),
        "a grown tour is drawn at {p:?}: {got:?} vs background {empty:?}"
    );
}

/// CPU time of an animated frame (`set_overlays` with moved ants + render + submit):
/// `WGPU_BACKEND=vulkan cargo test -p iaca-render --release animated_frame_timing -- --ignored --nocapture`
#[test]
#[ignore = "timing, prints numbers"]
fn animated_frame_timing() {
    let Some(gpu) = gpu() else { return };
    let (device, queue) = (&gpu.0, &gpu.1);
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let colony = colony_after(&world, 10, 1);
    let mut overlays = overlays_from_colony(&colony, None);
    let cam = OrbitCamera::default_for(&world);
    let settings = ViewSettings::default();
    let mut scene = SceneRenderer::new(device, queue, &world);
    let frames = 300;
    let mut upload = std::time::Duration::ZERO;
    let mut encode = std::time::Duration::ZERO;
    let mut total = std::time::Duration::ZERO;
    for k in 0..frames + 20 {
        overlays.ants = ants_at(&overlays, k);
        let t0 = std::time::Instant::now();
        scene.set_overlays(device, queue, &overlays);
        let t1 = std::time::Instant::now();
        let mut encoder =
            device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
        scene.render(device, queue, &mut encoder, [800, 600], &cam, &settings);
        let te = std::time::Instant::now();
        let index = queue.submit([encoder.finish()]);
        let t2 = std::time::Instant::now();
        device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(index),
                timeout: None,
            })
            .expect("poll");
        if k >= 20 {
            upload += t1 - t0;
            encode += te - t1;
            total += t2 - t0;
        }
    }
    let per = |d: std::time::Duration| d.as_secs_f64() * 1e6 / frames as f64;
    eprintln!(
        "animated frame ({} tours, {} ants): set_overlays {:.1} µs, render (encode) {:.1} µs, set_overlays + render + submit {:.1} µs (CPU, mean of {frames}); buffers created {}",
        overlays.tours.len() + overlays.dead_tours.len(),
        overlays.ants.len(),
        per(upload),
        per(encode),
        per(total),
        scene.buffers_created()
    );
}

/// Frames that only move the ants leave the heatmap texture alone; a new pheromone is
/// written (in place) and shown.
#[test]
fn unchanged_pheromone_is_not_uploaded_again() {
    let Some(gpu) = gpu() else { return };
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let mut scene = SceneRenderer::new(&gpu.0, &gpu.1, &world);
    let mut o = overlays_from_colony(&colony_after(&world, 10, 1), None);
    scene.set_overlays(&gpu.0, &gpu.1, &o);
    let n = scene.node_uploads();
    for k in 0..20 {
        o.ants = ants_at(&o, k);
        scene.set_overlays(&gpu.0, &gpu.1, &o);
    }
    assert_eq!(
        scene.node_uploads(),
        n,
        "moving ants re-uploaded the heatmap"
    );
    let heat_only = |c: &Colony| Overlays {
        pheromone: overlays_from_colony(c, None).pheromone,
        ..Overlays::default()
    };
    let cam = OrbitCamera::top_down(&world);
    let size = [200, 200];
    let a = render_kept(
        gpu,
        &mut scene,
        &heat_only(&colony_after(&world, 1, 1)),
        &cam,
        size,
    );
    assert_eq!(scene.node_uploads(), n + 1);
    let b = render_kept(
        gpu,
        &mut scene,
        &heat_only(&colony_after(&world, 10, 1)),
        &cam,
        size,
    );
    assert_eq!(scene.node_uploads(), n + 2);
    let fresh = render(
        gpu,
        &world,
        &heat_only(&colony_after(&world, 10, 1)),
        &cam,
        size,
    );
    assert!(image_diff(&a, &b).0 > 1.0, "the new pheromone is shown");
    assert!(image_diff(&b, &fresh).0 < 0.5, "as on a fresh renderer");
}

/// Side by side: the rival colony's best path is drawn in `palette::RIVAL` along its
/// projection (a colour of its own, not the colony's), and the previous run's ghost
/// changes the pixels along its line.
#[test]
fn the_rival_path_and_the_ghost_are_drawn() {
    let Some(gpu) = gpu() else { return };
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let colony = colony_after(&world, 10, 4);
    let line = path_polyline(&world, &colony.best().expect("a best path").nodes);
    let top = OrbitCamera::top_down(&world);
    let rival = Overlays {
        rival_best: Some(line.clone()),
        ..Overlays::default()
    };
    let rival_color = palette::rgb(palette::RIVAL);
    let coverage = |o: &Overlays, color| {
        let shot = render(gpu, &world, o, &top, [480, 300]);
        polyline_coverage(&shot, &top, &line, crate::scene::RIVAL_LIFT_KM, color)
    };
    let (drawn, samples) = coverage(&rival, rival_color);
    assert!(samples >= 50, "the path spans the view ({samples} samples)");
    assert!(
        drawn >= 0.8,
        "the rival is drawn in {rival_color:?}: {:.1} % of {samples} samples (need 80 %)",
        drawn * 100.0
    );
    let (as_best, _) = coverage(&rival, palette::rgb(palette::BEST));
    assert!(
        as_best < 0.1,
        "the rival is not drawn in the colony's colour ({:.1} %)",
        as_best * 100.0
    );
    let (absent, _) = coverage(&Overlays::default(), rival_color);
    assert!(absent < 0.1, "without the rival: {:.1} %", absent * 100.0);

    let plain = render(gpu, &world, &Overlays::default(), &top, [480, 300]);
    let ghost = render(
        gpu,
        &world,
        &Overlays {
            ghost: Some(line.clone()),
            ..Overlays::default()
        },
        &top,
        [480, 300],
    );
    let vp = [480.0, 300.0];
    let exag = ViewSettings::default().vertical_exaggeration;
    let (mut changed, mut n) = (0, 0);
    for p in &line {
        let Some(q) = top.project_km([p[0], p[1], p[2] + 0.08].map(f64::from), vp, exag) else {
            continue;
        };
        if !(2.0..vp[0] - 2.0).contains(&q[0]) || !(2.0..vp[1] - 2.0).contains(&q[1]) {
            continue;
        }
        n += 1;
        let (a, b) = (pixel_at(&plain, q), pixel_at(&ghost, q));
        if a.iter().zip(b).any(|(x, y)| x.abs_diff(y) > 20) {
            changed += 1;
        }
    }
    assert!(n >= 10, "the ghost spans the view ({n} nodes)");
    assert!(
        changed * 10 >= n * 7,
        "the ghost changes the pixels at {changed} of its {n} nodes (need 70 %)"
    );
}

/// τ of every node of the paper world: `base`, and `tau` on the 5×5 block around `node`.
fn field_with_block(world: &World, node: NodeId, base: f64, tau: f64) -> Vec<f64> {
    let (ci, cj) = (node % world.nx(), node / world.nx());
    (0..world.node_count() as u32)
        .map(|n| {
            let (i, j) = (n % world.nx(), n / world.nx());
            if i.abs_diff(ci) <= 2 && j.abs_diff(cj) <= 2 {
                tau
            } else {
                base
            }
        })
        .collect()
}

/// A node at a given τ gets the same heat colour whatever the rest of the field holds:
/// two pheromone fields (two iterations) share a node's neighbourhood at τ = 2 but
/// differ elsewhere (one all at τ_min with a rich trail at τ_max, one near τ0), and
/// the node's heat intensity and its rendered colour are the same in both.
#[test]
fn heat_colour_of_a_tau_is_the_same_in_every_iteration() {
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let p = ColonyParams::paper_defaults();
    let (nx, ny) = (world.nx(), world.ny());
    let node = world.node_at(nx / 2, ny / 2).expect("node");
    let mut early = field_with_block(&world, node, 0.9, 2.0);
    early[world.node_at(3, 3).expect("node") as usize] = 1.2;
    let mut late = field_with_block(&world, node, p.tau_min, 2.0);
    for i in 0..nx {
        late[world.node_at(i, 2).expect("node") as usize] = p.tau_max;
    }
    let overlays = |tau: &[f64]| {
        let mut c = Colony::new(world.clone(), Variant::Iaca, p.clone(), 1).expect("colony");
        c.set_pheromone(tau);
        Overlays {
            pheromone: overlays_from_colony(&c, None).pheromone,
            ..Overlays::default()
        }
    };
    let (a, b) = (overlays(&early), overlays(&late));
    let (va, vb) = (
        a.pheromone.as_ref().expect("heat")[node as usize],
        b.pheromone.as_ref().expect("heat")[node as usize],
    );
    assert!(
        (va - vb).abs() < 1e-6,
        "τ = 2 maps to {va} in one field and {vb} in the other"
    );
    assert!(va > 0.1, "τ = 2 shows on the heatmap ({va})");
    let Some(gpu) = gpu() else { return };
    let cam = OrbitCamera::top_down(&world);
    let size = [400, 400];
    let vp = [size[0] as f32, size[1] as f32];
    let [x, y] = world.node_pos_km(node);
    let at = cam
        .project_km([x, y, world.terrain_km(node)], vp, 8.0)
        .expect("visible");
    let (pa, pb) = (
        pixel_at(&render(gpu, &world, &a, &cam, size), at),
        pixel_at(&render(gpu, &world, &b, &cam, size), at),
    );
    assert!(close(pa, pb, 2), "the node's colour {pa:?} vs {pb:?}");
}

/// At iteration 1 of the default paper run the heatmap does not wash the map: the
/// nodes no ant touched (τ evaporated from τ0 to (1 − ρ)·τ0) sit in the scale's lower
/// quarter, drawn well under half opaque, whatever the iteration's own range.
#[test]
fn heatmap_at_iteration_one_does_not_wash_the_map() {
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let c = colony_after(&world, 1, 1);
    let heat = overlays_from_colony(&c, None).pheromone.expect("heat");
    let open: Vec<usize> = (0..world.node_count())
        .filter(|&n| n != world.goal() as usize)
        .collect();
    let low = open.iter().filter(|&&n| heat[n] < 0.25).count();
    assert!(
        low as f64 >= 0.9 * open.len() as f64,
        "only {low} of {} nodes map to the lower quarter of the scale at iteration 1",
        open.len()
    );
    let faint = open
        .iter()
        .filter(|&&n| heat::weight(heat[n]) < 0.45)
        .count();
    assert!(
        faint as f64 >= 0.9 * open.len() as f64,
        "only {faint} of {} nodes are drawn faint at iteration 1",
        open.len()
    );
}

#[test]
fn heat_scale_is_fixed_by_the_colony_parameters() {
    let world = World::new(&Scenario::paper()).expect("world");
    let p = ColonyParams::paper_defaults();
    let s = HeatScale::for_colony(&world, Variant::Iaca, &p);
    assert_eq!(
        s.intensity(p.tau_min as f32),
        0.0,
        "the floor τ_min is transparent"
    );
    let v0 = s.intensity(p.tau0 as f32);
    assert!(v0 > 0.0 && v0 < 0.5, "τ0 is in the lower half ({v0})");
    assert!((s.intensity(p.tau_max as f32) - 1.0).abs() < 1e-6);
    assert!((s.tau_at(0.5) - s.tau_lo * (s.tau_hi / s.tau_lo).sqrt()).abs() < 1e-4);
    assert!((s.intensity(s.tau_at(0.3)) - 0.3).abs() < 1e-5);
    // The unbounded Ant System: the fixed point of its update on the straight line.
    let aca = HeatScale::for_colony(&world, Variant::Aca, &p);
    let d = world.goal_dist_km(world.start());
    let want = f64::from(p.ants) * p.q / (p.rho * d);
    assert!(
        (f64::from(aca.tau_hi) - want).abs() < 1e-3 * want,
        "{aca:?} vs {want}"
    );
    // MAX–MIN bounds reach up to (N + 2)·Q / d_SG.
    let plus = HeatScale::for_colony(&world, Variant::IacaPlus, &p);
    assert!(plus.tau_hi >= s.tau_hi);
    assert_eq!(heat::weight(0.0), 0.0);
    assert!((heat::weight(1.0) - heat::MAX_WEIGHT).abs() < 1e-6);
}

/// Orbiting about the map's centre keeps that centre where it shows, even when the
/// view is framed off-centre (its target panned clear of a legend); orbiting about the
/// target swings it sideways.
#[test]
fn orbit_about_the_map_centre_keeps_it_in_place() {
    let world = World::new(&Scenario::paper()).expect("world");
    let vp = [700.0, 600.0];
    let mut cam = OrbitCamera::default_fitted_in(&world, vp, [230.0, 0.0, 700.0, 600.0], 8.0);
    let centre = [50.0f64, 50.0, 0.0];
    let at = |c: &OrbitCamera| c.project_km(centre, vp, 8.0).expect("in front");
    let before = at(&cam);
    let mut plain = cam;
    plain.orbit(300.0, 0.0);
    cam.orbit_about(300.0, 0.0, [50.0, 50.0]);
    let moved = |p: [f32; 2]| (p[0] - before[0]).hypot(p[1] - before[1]);
    assert!(
        moved(at(&cam)) < 1.0,
        "about the centre: {:?} → {:?}",
        before,
        at(&cam)
    );
    assert!(
        moved(at(&plain)) > 20.0,
        "about the target it swings: {:?}",
        at(&plain)
    );
}

/// A pan near the horizon cannot throw the target far away: one drag across the view
/// at a 10° pitch moves it at most twice as far along the view as across it, and the
/// target stays over the map widened by half its size.
#[test]
fn a_pan_near_the_horizon_stays_near_the_map() {
    let world = World::new(&Scenario::paper()).expect("world");
    let vp = [800.0, 600.0];
    let mut cam = OrbitCamera::default_fitted(&world, vp);
    cam.pitch_rad = 10f32.to_radians();
    let t0 = cam.target_km;
    let mut across = cam;
    across.pan(100.0, 0.0, vp);
    let mut along = cam;
    along.pan(0.0, 100.0, vp);
    let d = |c: &OrbitCamera| (c.target_km[0] - t0[0]).hypot(c.target_km[1] - t0[1]);
    assert!(
        d(&along) <= 2.0 * d(&across) + 1e-3,
        "{} vs {}",
        d(&along),
        d(&across)
    );
    for _ in 0..50 {
        cam.pan(0.0, 600.0, vp);
        cam.clamp_target([100.0, 100.0]);
    }
    let [x, y, _] = cam.target_km;
    assert!(
        (-50.0..=150.0).contains(&x) && (-50.0..=150.0).contains(&y),
        "{x}, {y}"
    );
}

/// A run's start (every node at τ0, the goal at τ_goal) says nothing about the ants:
/// its heat is 0 everywhere, not a tint over the whole map; one iteration later the
/// field is drawn.
#[test]
fn the_uniform_start_field_is_not_drawn() {
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let heat = |it| {
        overlays_from_colony(&colony_after(&world, it, 1), None)
            .pheromone
            .expect("pheromone")
    };
    assert!(heat(0).iter().all(|&v| v == 0.0), "iteration 0");
    assert!(heat(1).iter().any(|&v| v > 0.0), "iteration 1");
    assert!(heat::is_uniform(&[1.0, 1.0, 6.0, 1.0]));
    assert!(!heat::is_uniform(&[1.0, 0.7, 6.0, 1.0]));
    assert!(heat::is_uniform(&[6.0, 1.0, 1.0]), "the goal first");
    assert_eq!(
        heat::uniform_value(&[6.0, 1.0, 1.0]),
        Some(1.0),
        "its common value"
    );
}

/// The app's 3D view draws without MSAA at 70 % resolution on a software rasteriser and
/// at full quality on every GPU.
#[test]
fn the_view_quality_follows_the_adapter_type() {
    use crate::Quality;
    let cpu = Quality::for_device_type(wgpu::DeviceType::Cpu);
    assert_eq!(cpu, Quality::SOFTWARE);
    assert_eq!(cpu.samples, 1, "{cpu}");
    for gpu in [
        wgpu::DeviceType::DiscreteGpu,
        wgpu::DeviceType::IntegratedGpu,
        wgpu::DeviceType::VirtualGpu,
        wgpu::DeviceType::Other,
    ] {
        let q = Quality::for_device_type(gpu);
        assert_eq!(q, Quality::FULL, "{gpu:?}");
        assert_eq!(q.samples, 4, "{gpu:?}");
    }
    assert_ne!(cpu, Quality::FULL);
    assert_eq!(Quality::FULL.to_string(), "4× MSAA");
    assert_eq!(cpu.to_string(), "no MSAA, 70 % resolution, no feathering");
    assert!(Quality::FULL.feathering && !cpu.feathering);
    assert_eq!((Quality::FULL.terrain_refine, cpu.terrain_refine), (4, 1));
    assert_eq!(Quality::named("full"), Some(Quality::FULL));
    assert_eq!(Quality::named("software"), Some(Quality::SOFTWARE));
    assert_eq!(Quality::named("best"), None);
    assert_eq!(cpu.target_size_px([1000, 500]), [700, 350]);
    assert_eq!(Quality::FULL.target_size_px([1000, 500]), [1000, 500]);
    assert_eq!(cpu.target_size_px([1, 1]), [1, 1], "never an empty target");
}

/// The view's resources over the paper world at `quality`, and pane 0's first input.
fn paper_view(
    gpu: &crate::HeadlessGpu,
    quality: crate::Quality,
) -> (crate::egui_view::ViewResources, FrameInput) {
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let res = crate::egui_view::ViewResources::new(
        &gpu.0,
        &gpu.1,
        crate::scene::COLOR_FORMAT,
        &world,
        quality,
    );
    let input = FrameInput {
        pane: 0,
        world: world.clone(),
        world_generation: 1,
        overlays: Arc::new(Overlays::default()),
        overlays_generation: 1,
        camera: OrbitCamera::default_for(&world),
        settings: ViewSettings::default(),
    };
    (res, input)
}

/// At [`Quality::SOFTWARE`](crate::Quality::SOFTWARE) a pane's scene is drawn into a
/// target of 70 % of the pane's pixels per side, which the blit scales up to the pane.
#[test]
fn a_software_pane_draws_at_its_reduced_resolution() {
    let Some(gpu) = gpu() else { return };
    let (device, queue) = (&gpu.0, &gpu.1);
    let (mut res, input) = paper_view(gpu, crate::Quality::SOFTWARE);
    let mut encoder = device.create_command_encoder(&Default::default());
    res.prepare(device, queue, &mut encoder, &input, [400, 300]);
    queue.submit([encoder.finish()]);
    assert_eq!(res.target_size(0), Some([280, 210]));
}

/// A pane whose inputs did not change is not drawn again (its kept target is blitted);
/// each change of the camera, the settings, the overlays, the world or the size draws
/// it once; two panes keep their own state.
#[test]
fn an_unchanged_pane_is_not_drawn_again() {
    let Some(gpu) = gpu() else { return };
    let (device, queue) = (&gpu.0, &gpu.1);
    let (mut res, input) = paper_view(gpu, crate::Quality::FULL);
    let frame = |res: &mut crate::egui_view::ViewResources, input: &FrameInput, size| {
        let mut encoder = device.create_command_encoder(&Default::default());
        res.prepare(device, queue, &mut encoder, input, size);
        queue.submit([encoder.finish()]);
    };
    let size = [200, 150];
    frame(&mut res, &input, size);
    assert_eq!(res.renders(0), Some(1));
    assert_eq!(
        res.target_size(0),
        Some(size),
        "full quality: full resolution"
    );
    frame(&mut res, &input, size);
    frame(&mut res, &input, size);
    assert_eq!(res.renders(0), Some(1), "unchanged frames drew the scene");

    let mut moved = input.clone();
    moved.camera.yaw_rad += 0.1;
    frame(&mut res, &moved, size);
    frame(&mut res, &moved, size);
    assert_eq!(res.renders(0), Some(2), "a camera move draws once");

    moved.settings.show_cylinders = false;
    frame(&mut res, &moved, size);
    assert_eq!(res.renders(0), Some(3), "a setting");

    moved.overlays_generation += 1;
    frame(&mut res, &moved, size);
    frame(&mut res, &moved, size);
    assert_eq!(res.renders(0), Some(4), "new overlays");

    moved.world_generation += 1;
    frame(&mut res, &moved, size);
    assert_eq!(res.renders(0), Some(5), "a new world");

    frame(&mut res, &moved, [210, 150]);
    frame(&mut res, &moved, [210, 150]);
    assert_eq!(res.renders(0), Some(6), "a new size");

    // A second pane over the same inputs, painted in the same frames as the first.
    let mut second = moved.clone();
    second.pane = 1;
    for _ in 0..3 {
        frame(&mut res, &moved, [210, 150]);
        frame(&mut res, &second, [180, 150]);
    }
    assert_eq!(res.renders(0), Some(6), "pane 0 drew again beside pane 1");
    assert_eq!(res.renders(1), Some(1), "pane 1 drew more than once");
    second.camera.pitch_rad *= 0.9;
    frame(&mut res, &moved, [210, 150]);
    frame(&mut res, &second, [180, 150]);
    assert_eq!((res.renders(0), res.renders(1)), (Some(6), Some(2)));
}

/// The software quality draws the same picture as the full one, less the anti-aliasing:
/// the single-sampled pass keeps what it drew (no resolve).
#[test]
fn the_software_quality_draws_the_same_scene() {
    let Some(gpu) = gpu() else { return };
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let colony = colony_after(&world, 10, 1);
    let overlays = overlays_from_colony(&colony, None);
    let cam = OrbitCamera::default_for(&world);
    let size = [480, 320];
    let mut full = SceneRenderer::with_quality(&gpu.0, &gpu.1, &world, crate::Quality::FULL);
    let mut soft = SceneRenderer::with_quality(&gpu.0, &gpu.1, &world, crate::Quality::SOFTWARE);
    assert_eq!(soft.quality(), crate::Quality::SOFTWARE);
    let a = render_kept(gpu, &mut full, &overlays, &cam, size);
    let b = render_kept(gpu, &mut soft, &overlays, &cam, size);
    assert_eq!(b.dimensions(), (size[0], size[1]));
    let (mean, share) = image_diff(&a, &b);
    assert!(
        mean < 4.0 && share < 0.08,
        "software quality differs from full: mean {mean:.2}, share {share:.3}"
    );
}

/// The flyable track: drawn thin in `palette::TRACK` along its projection, in
/// `palette::TRACK_WARNING` where it cannot be flown, and not at all without it; a
/// long track is decimated to at most `TRACK_MAX_POINTS` samples, its ends kept.
#[test]
fn the_flyable_track_is_drawn_in_its_colour() {
    let world = Arc::new(World::new(&Scenario::paper()).expect("world"));
    let colony = colony_after(&world, 10, 4);
    let nodes = &colony.best().expect("a best path").nodes;
    let track = iaca::track::build(&world, nodes, &iaca::track::TrackOptions::default());
    let line = track_polyline(&track);
    let n = track.samples.len();
    assert!(n > TRACK_MAX_POINTS, "a long track: {n} samples");
    assert!(line.len() <= TRACK_MAX_POINTS && line.len() > TRACK_MAX_POINTS / 2);
    let at = |s: &iaca::track::TrackSample| [s.x_km as f32, s.y_km as f32, s.z_km as f32];
    assert_eq!(line[0], at(&track.samples[0]));
    assert_eq!(line[line.len() - 1], at(&track.samples[n - 1]));
    let Some(gpu) = gpu() else { return };
    let top = OrbitCamera::top_down(&world);
    let coverage = |o: &Overlays, color| {
        // Large enough that the thin line keeps its width (lines scale with the height).
        let shot = render(gpu, &world, o, &top, [1152, 720]);
        polyline_coverage(&shot, &top, &line, crate::scene::TRACK_LIFT_KM, color)
    };
    let flyable = Overlays {
        track: Some(line.clone()),
        ..Overlays::default()
    };
    let (drawn, samples) = coverage(&flyable, palette::rgb(palette::TRACK));
    assert!(
        samples >= 50,
        "the track spans the view ({samples} samples)"
    );
    assert!(
        drawn >= 0.8,
        "the track is drawn: {:.1} % of {samples} samples (need 80 %)",
        drawn * 100.0
    );
    let warned = Overlays {
        track_warning: true,
        ..flyable.clone()
    };
    let (warning, _) = coverage(&warned, palette::rgb(palette::TRACK_WARNING));
    assert!(
        warning >= 0.8,
        "an unflyable track in the warning colour: {:.1} %",
        warning * 100.0
    );
    let (absent, _) = coverage(&Overlays::default(), palette::rgb(palette::TRACK));
    assert!(absent < 0.1, "without the track: {:.1} %", absent * 100.0);
}

/// The terrain mesh has `refine` segments per grid cell, never fewer than
/// `TERRAIN_MIN_SEGMENTS` nor more than `TERRAIN_MAX_SEGMENTS` a side.
#[test]
fn terrain_segments_follow_the_refinement_within_their_bounds() {
    use crate::mesh::{TERRAIN_MAX_SEGMENTS, TERRAIN_MIN_SEGMENTS, terrain, terrain_segments};
    let world = World::new(&Scenario::paper()).expect("world");
    let n = world.nx();
    assert_eq!(
        terrain_segments(&world, 4)[0],
        (4 * n).min(TERRAIN_MAX_SEGMENTS)
    );
    assert_eq!(terrain_segments(&world, 1)[0], n.max(TERRAIN_MIN_SEGMENTS));
    assert_eq!(terrain_segments(&world, 0), terrain_segments(&world, 1));
    let [sx, sy] = terrain_segments(&world, 1);
    assert_eq!(terrain(&world, 1).indices.len() as u32, sx * sy * 6);
}

/// The aircraft glyph's outline points along the heading: the nose ahead of the
/// aircraft, the wing tips behind it either side, all at its altitude.
#[test]
fn the_aircraft_outline_points_along_its_heading() {
    let a = AircraftMarker {
        position_km: [10.0, 20.0, 1.5],
        heading_rad: std::f32::consts::FRAC_PI_2,
    };
    let [nose, right, notch, left] = aircraft_outline_km(&a, 4.0);
    // Heading north: the nose is north, the right wing tip east, the left one west.
    assert!((nose[0] - 10.0).abs() < 1e-5 && nose[1] > 21.0, "{nose:?}");
    assert!(right[0] > 10.0 && right[1] < 20.0, "{right:?}");
    assert!(left[0] < 10.0 && left[1] < 20.0, "{left:?}");
    assert!(notch[1] < 20.0 && notch[1] > right[1], "{notch:?}");
    assert!([nose, right, notch, left].iter().all(|p| p[2] == 1.5));
}

/// The aircraft overlay draws its colour at the aircraft (seen from above), with its
/// nose further along the heading than its tail, and nothing of it without one.
#[test]
fn the_aircraft_overlay_is_drawn_along_its_heading() {
    let Some(gpu) = gpu() else { return };
    let world = World::new(&Scenario::paper()).expect("world");
    let cam = OrbitCamera::top_down(&world);
    let size = [600, 600];
    let vp = [size[0] as f32, size[1] as f32];
    let z = world.scenario().space.ceiling_km as f32;
    let a = AircraftMarker {
        position_km: [50.0, 50.0, z],
        heading_rad: 0.0,
    };
    let with = render(
        gpu,
        &world,
        &Overlays {
            aircraft: Some(a),
            ..Overlays::default()
        },
        &cam,
        size,
    );
    let without = render(gpu, &world, &Overlays::default(), &cam, size);
    let pink = palette::rgb(palette::AIRCRAFT);
    let px = |p: [f32; 3]| cam.project_km(p.map(f64::from), vp, 8.0).expect("in view");
    let count = |img: &image::RgbaImage| {
        img.pixels()
            .filter(|p| close([p.0[0], p.0[1], p.0[2]], pink, 24))
            .count()
    };
    assert_eq!(count(&without), 0, "no aircraft, no glyph");
    assert!(
        count(&with) > 200,
        "the glyph is drawn ({} pixels)",
        count(&with)
    );
    // Heading east: ahead of the aircraft (towards the nose) is the glyph's colour,
    // far behind it (past the tail notch) is not.
    let length = aircraft_length_km(100.0);
    let ahead = px([50.0 + 0.45 * length, 50.0, z]);
    let behind = px([50.0 - 0.7 * length, 50.0, z]);
    assert!(
        close(pixel_at(&with, ahead), pink, 40),
        "the nose: {:?}",
        pixel_at(&with, ahead)
    );
    assert!(
        !close(pixel_at(&with, behind), pink, 40),
        "behind the tail: {:?}",
        pixel_at(&with, behind)
    );
}

/// A flight over drifting cells draws each cylinder where `wind_shear_centers_km` puts
/// it; without the centres the cylinders are back at the scenario's, drawn as before.
#[test]
fn cylinders_are_drawn_where_the_flight_has_them() {
    let mut s = Scenario::paper();
    s.peaks.clear();
    s.wind_shears = vec![iaca::scenario::WindShear {
        center_km: [30.0, 50.0],
        radius_km: 8.0,
        height_km: 4.0,
        velocity_km_h: [20.0, 0.0],
    }];
    let world = World::new(&s).expect("world");
    let moved = crate::mesh::cylinders_at(&s, Some(&[[70.0, 50.0]]));
    let own = crate::mesh::cylinders(&world);
    assert_eq!(moved.vertices.len(), own.vertices.len());
    for (m, o) in moved.vertices.iter().zip(&own.vertices) {
        assert!((m.pos[0] - o.pos[0] - 40.0).abs() < 1e-4 && (m.pos[1] - o.pos[1]).abs() < 1e-4);
    }
    let Some(gpu) = gpu() else { return };
    let size = [640, 640];
    let cam = OrbitCamera::top_down(&world);
    let mut scene = SceneRenderer::new(&gpu.0, &gpu.1, &world);
    let shot = |scene: &mut SceneRenderer, o: &Overlays| {
        headless::render_scene_on(
            &gpu.0,
            &gpu.1,
            scene,
            o,
            &cam,
            &ViewSettings::default(),
            size,
        )
        .expect("render")
    };
    let px = |img: &image::RgbaImage, p: [f64; 2]| {
        let q = cam
            .project_km([p[0], p[1], 0.0], [size[0] as f32, size[1] as f32], 1.0)
            .expect("in view");
        pixel_at(img, q)
    };
    let before = shot(&mut scene, &Overlays::default());
    let flying = shot(
        &mut scene,
        &Overlays {
            wind_shear_centers_km: Some(vec![[70.0, 50.0]]),
            ..Overlays::default()
        },
    );
    let after = shot(&mut scene, &Overlays::default());
    let bare = headless::render_scene_on(
        &gpu.0,
        &gpu.1,
        &mut scene,
        &Overlays::default(),
        &cam,
        &ViewSettings {
            show_cylinders: false,
            ..ViewSettings::default()
        },
        size,
    )
    .expect("render");
    let (west, east) = ([30.0, 50.0], [70.0, 50.0]);
    let tinted = |img: &image::RgbaImage, p| !close(px(img, p), px(&bare, p), 6);
    assert!(
        tinted(&before, west) && !tinted(&before, east),
        "at its own place"
    );
    assert!(
        tinted(&flying, east) && !tinted(&flying, west),
        "where the flight has it"
    );
    assert_eq!(after, before, "back at its own centre");
}

/// Over a DEM the mesh stands on the world's terrain: every vertex inside the grid at
/// the terrain's altitude (z0 + the DEM's part + the peaks).
#[test]
fn the_terrain_mesh_follows_a_dem() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/dem/valley.toml");
    let s = Scenario::load(&path).expect("the shipped DEM scenario");
    let world = World::new(&s).expect("world");
    let g = crate::mesh::terrain(&world, 1);
    let t = world.terrain();
    let pitch = world.pitch_km();
    let last = [0, 1].map(|a| f64::from(s.space.grid[a] - 1) * pitch[a]);
    let mut inside = 0;
    for v in &g.vertices {
        let (x, y) = (f64::from(v.pos[0]), f64::from(v.pos[1]));
        if x <= last[0] && y <= last[1] {
            let z = t.altitude_km(x, y);
            assert!(
                (f64::from(v.pos[2]) - z).abs() < 1e-3,
                "({x}, {y}): {} vs {z}",
                v.pos[2]
            );
            inside += 1;
        }
        assert!(v.grad.iter().all(|g| g.is_finite()));
    }
    assert!(inside > 1000, "{inside}");
}

/// Over a DEM at full quality the mesh has a segment per DEM sample the extent spans
/// (when that is finer than four per grid cell), within the GPU's cap; a software
/// renderer keeps the grid's resolution.
#[test]
fn the_terrain_mesh_takes_the_dems_resolution() {
    use crate::mesh::{TERRAIN_MAX_SEGMENTS, TERRAIN_MIN_SEGMENTS, terrain_segments};
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/dem/valley.toml");
    let mut s = Scenario::load(&path).expect("the shipped DEM scenario");
    // A coarse grid: the DEM is finer than four segments per cell.
    s.space.grid = [20, 30];
    let world = World::new(&s).expect("world");
    let w = world.terrain().dem.as_ref().expect("a DEM").window();
    let samples = [w.c1 - w.c0, w.r1 - w.r0].map(|n| n as u32);
    assert!(samples[0] > 4 * 20 && samples[1] > 4 * 30, "{samples:?}");
    let full = terrain_segments(&world, 4);
    for a in 0..2 {
        assert_eq!(
            full[a],
            samples[a].clamp(TERRAIN_MIN_SEGMENTS, TERRAIN_MAX_SEGMENTS),
            "axis {a}"
        );
    }
    assert_eq!(
        terrain_segments(&world, 1),
        [64, 64],
        "software: the grid's (at least 64)"
    );
    // Without the DEM, four per cell as before.
    let mut flat = s.clone();
    flat.space.terrain = None;
    let plain = World::new(&flat).expect("world");
    assert_eq!(terrain_segments(&plain, 4), [80, 120]);
}
