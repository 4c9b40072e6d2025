//! A fast proof that no path exists, before any planner runs.
//!
//! Every planner's path is a walk of the world's state graph: states (node, incoming
//! heading), a leg from `u` in direction `d` allowed when it is feasible
//! ([`World::legal_mask`]) and within the turn limit of the heading it arrives with
//! ([`World::turn_mask`]). Dropping the no-revisit rule and the range only adds walks,
//! so when no state of the goal node can be reached from the start in that graph, no
//! planner can find a path, and a colony's runs would each end with every ant dead.
//!
//! The search marks, per node, the headings it has been entered with (one byte) and
//! the headings not yet expanded (one byte); a node waits on the work stack at most
//! once at a time. Time O(8 · nodes), memory at most six bytes a node
//! ([`BYTES_PER_NODE`]).

use crate::world::{NO_HEADING, NodeId, World};

/// Most bytes per node the search allocates (two masks and the work stack).
pub const BYTES_PER_NODE: u64 = 6;

/// Whether some walk of feasible legs within the turn limits leads from the start to
/// the goal (ignoring the no-revisit rule and the range). `false` proves that no
/// planner finds a path.
///
/// ```
/// let w = iaca::World::new(&iaca::Scenario::paper()).unwrap();
/// assert!(iaca::reach::goal_reachable(&w));
/// ```
pub fn goal_reachable(world: &World) -> bool {
    let n = world.node_count();
    let (start, goal) = (world.start(), world.goal());
    // `entered[v]`: bit d set once v was entered with heading d.
    let mut entered = vec![0u8; n];
    // `pending[v]`: headings v was entered with that are not expanded yet.
    let mut pending = vec![0u8; n];
    let mut stack: Vec<NodeId> = Vec::new();
    let expand = |u: NodeId,
                  headings: u8,
                  entered: &mut [u8],
                  pending: &mut [u8],
                  stack: &mut Vec<NodeId>| {
        let legal = world.legal_mask(u);
        let mut out = 0u8;
        if headings == 0 {
            out = legal & world.turn_mask(NO_HEADING);
        }
        let mut h = headings;
        while h != 0 {
            out |= legal & world.turn_mask(h.trailing_zeros() as u8);
            h &= h - 1;
        }
        while out != 0 {
            let d = out.trailing_zeros() as u8;
            out &= out - 1;
            let Some(v) = world.neighbor(u, d) else {
                continue;
            };
            let bit = 1u8 << d;
            let vi = v as usize;
            if entered[vi] & bit == 0 {
                entered[vi] |= bit;
                if pending[vi] == 0 {
                    stack.push(v);
                }
                pending[vi] |= bit;
            }
        }
    };
    expand(start, 0, &mut entered, &mut pending, &mut stack);
    while let Some(u) = stack.pop() {
        if u == goal {
            return true;
        }
        let headings = std::mem::take(&mut pending[u as usize]);
        expand(u, headings, &mut entered, &mut pending, &mut stack);
    }
    entered[goal as usize] != 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;
    use crate::optimal::{Answer, shortest_path};

    #[test]
    fn a_wall_of_cylinders_is_proved_impassable() {
        let s: Scenario = toml::from_str(include_str!("../../../scenarios/infeasible.toml"))
            .expect("the shipped infeasible scenario parses");
        let w = World::new(&s).unwrap();
        assert!(!goal_reachable(&w));
        assert_eq!(shortest_path(&w), Answer::NoPath);
    }

    #[test]
    fn the_turn_limit_counts() {
        // A corridor one node wide that doubles back: start and goal at the west end of
        // the bottom and top rows, the middle row walled off but for its east node.
        // Every node on the way is free, but at 45° per node the aircraft cannot turn
        // round within one row; at 90° it can.
        let mut s = Scenario::paper();
        s.peaks.clear();
        s.wind_shears.clear();
        s.space.grid = [5, 3];
        s.space.extent_km = [5.0, 3.0];
        s.mission.start_km = [0.0, 0.0];
        s.mission.goal_km = [0.0, 2.0];
        assert!(goal_reachable(&World::new(&s).unwrap()), "open field");
        for i in 0..4 {
            s.wind_shears.push(crate::scenario::WindShear {
                center_km: [f64::from(i), 1.0],
                radius_km: 0.1,
                height_km: 10.0,
                velocity_km_h: [0.0, 0.0],
            });
        }
        let w = World::new(&s).unwrap();
        assert_eq!(w.blocked_count(), 4);
        assert!(!goal_reachable(&w), "a U-turn in one row at 45° per node");
        assert_eq!(shortest_path(&w), Answer::NoPath);
        s.aircraft.max_turn_deg = 90.0;
        let w = World::new(&s).unwrap();
        assert!(goal_reachable(&w));
        assert!(shortest_path(&w).path().is_some());
    }
}
