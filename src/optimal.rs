//! The exact reference: the shortest feasible path under the same flight rules,
//! by A* over states (node, incoming heading).
//!
//! Turn, climb, dive, blocked nodes and diagonal midpoints are the colony's own
//! rules (the same [`World`] masks). The no-revisit rule is relaxed; a shortest
//! path that still revisits a node is reported as [`PlanError::OptimalNotSimple`]
//! rather than returned. Range is checked on the shortest path: if even it is
//! longer than `max_range_km`, no feasible path exists. When A* exhausts every
//! state, that is a proof that no path exists.

use ordered_float::OrderedFloat;
use pathfinding::directed::astar::astar;

use crate::error::PlanError;
use crate::world::{NO_HEADING, NodeId, World};

/// The exact result.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// Nodes from start to goal.
    pub nodes: Vec<NodeId>,
    /// Horizontal length, km.
    pub length_km: f64,
}

/// The shortest feasible path, `Ok(None)` when provably none exists.
///
/// ```
/// let w = iaca::World::new(&iaca::Scenario::paper()).unwrap();
/// let best = iaca::optimal::shortest_path(&w).unwrap().unwrap();
/// assert_eq!(best.nodes.first(), Some(&w.start()));
/// assert_eq!(best.nodes.last(), Some(&w.goal()));
/// ```
pub fn shortest_path(world: &World) -> Result<Option<Optimum>, PlanError> {
    let goal = world.goal();
    let goal_pos = world.node_pos_km(goal);
    let found = astar(
        &(world.start(), NO_HEADING),
        |&(node, heading)| {
            let mask = world.legal_mask(node) & world.turn_mask(heading);
            (0..8u8)
                .filter(move |d| mask >> d & 1 == 1)
                .filter_map(move |d| {
                    let next = world.neighbor(node, d)?;
                    Some(((next, d), OrderedFloat(world.leg_len_km(d))))
                })
        },
        |&(node, _)| {
            let [x, y] = world.node_pos_km(node);
            OrderedFloat((x - goal_pos[0]).hypot(y - goal_pos[1]))
        },
        |&(node, _)| node == goal,
    );
    let Some((states, _)) = found else {
        return Ok(None);
    };
    let nodes: Vec<NodeId> = states.into_iter().map(|(n, _)| n).collect();
    let mut seen = vec![false; world.node_count()];
    for &n in &nodes {
        if std::mem::replace(&mut seen[n as usize], true) {
            let (i, j) = world.node_ij(n);
            return Err(PlanError::OptimalNotSimple { i, j });
        }
    }
    let length_km = world.path_length_km(&nodes);
    if length_km > world.scenario().aircraft.max_range_km {
        return Ok(None);
    }
    Ok(Some(Optimum { nodes, length_km }))
}
