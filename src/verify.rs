//! An independent feasibility check of a finished path, written from the
//! scenario's rules alone (it does not use the [`World`]'s precomputed masks),
//! so that tests can hold every planner to the rules.

use crate::scenario::Scenario;
use crate::terrain::Terrain;
use crate::world::{NodeId, World};

/// Check that `nodes` is a feasible path from the start to the goal of `world`'s scenario.
/// Returns the first broken rule, with the index of the node where it breaks.
///
/// ```
/// let w = iaca::World::new(&iaca::Scenario::paper()).unwrap();
/// let best = iaca::optimal::shortest_path(&w).unwrap().unwrap();
/// assert_eq!(iaca::verify::check_path(&w, &best.nodes), Ok(()));
/// assert!(iaca::verify::check_path(&w, &best.nodes[1..]).is_err());
/// ```
pub fn check_path(world: &World, nodes: &[NodeId]) -> Result<(), String> {
    let s: &Scenario = world.scenario();
    let t = Terrain::new(s);
    let [nx, ny] = s.space.grid;
    let px = s.space.extent_km[0] / f64::from(nx);
    let py = s.space.extent_km[1] / f64::from(ny);
    let ij = |n: NodeId| (i64::from(n % nx), i64::from(n / nx));
    let snap = |p: [f64; 2]| {
        (
            ((p[0] / px).round() as i64).min(i64::from(nx) - 1),
            ((p[1] / py).round() as i64).min(i64::from(ny) - 1),
        )
    };
    let blocked = |x: f64, y: f64| -> Option<String> {
        let z = t.altitude_km(x, y) + s.aircraft.clearance_km;
        if z > s.space.ceiling_km {
            return Some(format!("flight altitude {z:.3} km above ceiling"));
        }
        for (k, w) in s.wind_shears.iter().enumerate() {
            if (x - w.center_km[0]).hypot(y - w.center_km[1]) <= w.radius_km && z <= w.height_km {
                return Some(format!("inside wind_shear[{k}]"));
            }
        }
        None
    };
    let (Some(&first), Some(&last)) = (nodes.first(), nodes.last()) else {
        return Err("empty path".into());
    };
    if ij(first) != snap(s.mission.start_km) {
        return Err(format!("path starts at {:?}, not at the start", ij(first)));
    }
    if ij(last) != snap(s.mission.goal_km) {
        return Err(format!("path ends at {:?}, not at the goal", ij(last)));
    }
    let mut seen = std::collections::HashSet::new();
    let mut length = 0.0;
    let mut prev_dir: Option<(f64, f64)> = None;
    for (k, &n) in nodes.iter().enumerate() {
        let (i, j) = ij(n);
        if n >= nx * ny {
            return Err(format!("node {k} outside the grid"));
        }
        if !seen.insert(n) {
            return Err(format!("node {k} {:?} visited twice", (i, j)));
        }
        let (x, y) = (i as f64 * px, j as f64 * py);
        if let Some(why) = blocked(x, y) {
            return Err(format!("node {k} {:?} is blocked: {why}", (i, j)));
        }
        if k == 0 {
            continue;
        }
        let (pi, pj) = ij(nodes[k - 1]);
        let (di, dj) = (i - pi, j - pj);
        if di.abs() > 1 || dj.abs() > 1 || (di == 0 && dj == 0) {
            return Err(format!(
                "node {k} {:?} is not a neighbour of the previous node",
                (i, j)
            ));
        }
        let (vx, vy) = (di as f64 * px, dj as f64 * py);
        let len = vx.hypot(vy);
        if di != 0 && dj != 0 {
            let (mx, my) = (
                (pi as f64 + di as f64 / 2.0) * px,
                (pj as f64 + dj as f64 / 2.0) * py,
            );
            if let Some(why) = blocked(mx, my) {
                return Err(format!("leg into node {k} has a blocked midpoint: {why}"));
            }
        }
        let za = t.altitude_km(pi as f64 * px, pj as f64 * py);
        let zb = t.altitude_km(x, y);
        let climb = ((zb - za) / len).atan().to_degrees();
        if climb > s.aircraft.max_climb_deg + 1e-9 || climb < -s.aircraft.max_dive_deg - 1e-9 {
            return Err(format!("leg into node {k} climbs at {climb:.2}°"));
        }
        if let Some((ux, uy)) = prev_dir {
            let cos = ((ux * vx + uy * vy) / (ux.hypot(uy) * len)).clamp(-1.0, 1.0);
            let turn = cos.acos().to_degrees();
            if turn > s.aircraft.max_turn_deg + 1e-6 {
                return Err(format!("turn of {turn:.1}° at node {}", k - 1));
            }
        }
        prev_dir = Some((vx, vy));
        length += len;
        if length > s.aircraft.max_range_km + 1e-9 {
            return Err(format!("range exceeded at node {k}: {length:.2} km"));
        }
    }
    Ok(())
}
