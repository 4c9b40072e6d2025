//! `iaca plan --track-figure FILE.png`: the flyable track over the grid path it was built
//! from, in three panels: the plan view, a close-up of the path's sharpest turn (where
//! the fillet of the minimum turn radius cuts the grid path's corner), and the altitude
//! profiles (the grid path's node altitudes, the track's envelope, the terrain under the
//! track and the ceiling).

use std::path::Path;

use anyhow::Result;
use iaca::track::Track;
use iaca::{NodeId, World};

use crate::study::figures::{self, Figure, Panel, Rule, Series, Stroke};

/// The most track points drawn in the plan view and the profile (the figure is a few
/// hundred pixels wide; the close-up draws every sample in its window).
const MAX_POINTS: usize = 1500;

/// Every `k`-th sample of `n`, the last one kept, at most [`MAX_POINTS`].
fn decimated(n: usize) -> impl Iterator<Item = usize> {
    let step = n.div_ceil(MAX_POINTS).max(1);
    (0..n)
        .step_by(step)
        .chain((n > 0 && !(n - 1).is_multiple_of(step)).then_some(n - 1))
}

/// The interior node of `nodes` with the largest heading change, and that change in
/// degrees (`None` for a straight path).
fn sharpest_turn(world: &World, nodes: &[NodeId]) -> Option<(usize, f64)> {
    (1..nodes.len().saturating_sub(1))
        .map(|k| {
            let [a, b, c] = [nodes[k - 1], nodes[k], nodes[k + 1]].map(|n| world.node_pos_km(n));
            let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
            let cos = ((u[0] * v[0] + u[1] * v[1]) / (u[0].hypot(u[1]) * v[0].hypot(v[1])))
                .clamp(-1.0, 1.0);
            (k, cos.acos().to_degrees())
        })
        .filter(|&(_, deg)| deg > 1e-6)
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// Draw the figure of `track`, built from `nodes` in `world`, into `path` (PNG);
/// `flyable`: whether the track can be flown (its label says so when not).
pub fn write(
    world: &World,
    nodes: &[NodeId],
    track: &Track,
    flyable: bool,
    path: &Path,
) -> Result<()> {
    let label = if flyable {
        "flyable track"
    } else {
        "track (cannot be flown)"
    };
    let s = world.scenario();
    let radius_km = s.aircraft.min_turn_radius_km();
    let grid: Vec<(f64, f64)> = nodes
        .iter()
        .map(|&n| {
            let [x, y] = world.node_pos_km(n);
            (x, y)
        })
        .collect();
    let samples = &track.samples;
    let plan_track: Vec<(f64, f64)> = decimated(samples.len())
        .map(|k| (samples[k].x_km, samples[k].y_km))
        .collect();
    let [ex, ey] = s.space.extent_km;
    let side = ex.max(ey);
    let plan = Panel {
        title: format!("Plan view: {} nodes", nodes.len()),
        x_label: "x (km)".into(),
        y_label: "y (km)".into(),
        series: vec![
            Series::new("grid path", figures::GREY, Stroke::Dashed, grid.clone()),
            Series::new(label, figures::BLUE, Stroke::Solid, plan_track),
        ],
        x_range: Some((0.0, side)),
        y_range: Some((0.0, side)),
        ..Panel::default()
    };

    // The close-up: a square about the sharpest turn, wide enough for its fillet.
    let close = match sharpest_turn(world, nodes) {
        Some((k, deg)) => {
            let (cx, cy) = grid[k];
            let tangent_km = radius_km * (0.5 * deg.to_radians()).tan();
            let half_m = 1000.0 * (3.0 * tangent_km).max(1.5 * radius_km).max(0.05);
            // Metres from the node: readable ticks at any position.
            let local = |x: f64, y: f64| (1000.0 * (x - cx), 1000.0 * (y - cy));
            let inside = |(x, y): (f64, f64)| x.abs() <= 1.2 * half_m && y.abs() <= 1.2 * half_m;
            let near_track: Vec<(f64, f64)> = samples
                .iter()
                .map(|p| local(p.x_km, p.y_km))
                .filter(|&q| inside(q))
                .collect();
            // The grid path's two legs at the node, cut at the window's edge.
            let reach_m = 1.2 * half_m;
            let cut = |(x, y): (f64, f64)| {
                let (dx, dy) = local(x, y);
                let len = dx.hypot(dy);
                let f = if len > reach_m { reach_m / len } else { 1.0 };
                (dx * f, dy * f)
            };
            let near_grid = vec![cut(grid[k - 1]), (0.0, 0.0), cut(grid[k + 1])];
            Panel {
                title: format!(
                    "Sharpest turn: {deg:.0}° at node {k}, fillet R = {:.0} m",
                    radius_km * 1000.0
                ),
                x_label: "east of the node (m)".into(),
                y_label: "north of the node (m)".into(),
                series: vec![
                    Series::new("grid path", figures::GREY, Stroke::Dashed, near_grid),
                    Series::new(label, figures::BLUE, Stroke::Solid, near_track),
                    Series::new("node", figures::INK, Stroke::Points, vec![(0.0, 0.0)]),
                ],
                x_range: Some((-half_m, half_m)),
                y_range: Some((-half_m, half_m)),
                ..Panel::default()
            }
        }
        None => Panel {
            title: "The path goes straight: no turn".into(),
            x_label: "x (km)".into(),
            y_label: "y (km)".into(),
            series: vec![Series::new(
                "grid path",
                figures::GREY,
                Stroke::Dashed,
                grid.clone(),
            )],
            ..Panel::default()
        },
    };

    // The profiles, each along its own horizontal path.
    let mut along = 0.0;
    let grid_profile: Vec<(f64, f64)> = nodes
        .iter()
        .enumerate()
        .map(|(k, &n)| {
            if k > 0 {
                along += world.path_length_km(&nodes[k - 1..=k]);
            }
            (along, world.altitude_km(n))
        })
        .collect();
    let keep: Vec<usize> = decimated(samples.len()).collect();
    let track_profile = keep
        .iter()
        .map(|&k| (samples[k].s_km, samples[k].z_km))
        .collect();
    let terrain = keep
        .iter()
        .map(|&k| (samples[k].s_km, samples[k].terrain_km))
        .collect();
    let profile = Panel {
        title: format!(
            "Altitude: {} m clearance",
            (s.aircraft.clearance_km * 1000.0).round()
        ),
        x_label: "distance along the path (km)".into(),
        y_label: "altitude (km)".into(),
        series: vec![
            Series::new(
                "grid path (direct height setting)",
                figures::GREY,
                Stroke::Dashed,
                grid_profile,
            ),
            Series::new(label, figures::BLUE, Stroke::Solid, track_profile),
            Series::new(
                "terrain under the track",
                figures::ORANGE,
                Stroke::Solid,
                terrain,
            ),
        ],
        rules: vec![Rule {
            label: "ceiling".into(),
            at: s.space.ceiling_km,
            vertical: false,
            color: figures::VERMILION,
        }],
        legend_right: true,
        ..Panel::default()
    };
    figures::draw(
        &Figure {
            width: 1800,
            height: 600,
            panels: vec![plan, close, profile],
        },
        path,
    )
}
