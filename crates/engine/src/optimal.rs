//! The exact reference: the shortest feasible path that visits no node twice,
//! under the colony's own flight rules (the same [`World`] masks: blocked nodes,
//! diagonal midpoints, climb, dive, turn), and the range limit.
//!
//! # Method
//! 1. A* over states (node, incoming heading) with the octile distance to the goal
//!    (the unobstructed grid's own shortest distance) as its heuristic. The no-revisit rule is relaxed, so its answer is a
//!    lower bound; when that walk visits no node twice it is the optimum.
//! 2. When the walk revisits nodes, those nodes become *conflict nodes* and the
//!    search runs again over states (node, heading, set of conflict nodes visited),
//!    which forbids entering a conflict node twice. Every simple path is a walk of
//!    this refined graph, so its shortest walk is still a lower bound, and once it is
//!    simple it is the shortest simple path. Each round adds the walk's newly
//!    revisited nodes. From the second round on the heuristic is the exact
//!    cost-to-go of the relaxed problem (one reverse Dijkstra from the goal), which is
//!    consistent and keeps the refined searches narrow.
//! 3. Range: if the shortest simple path (or any lower bound) is longer than
//!    `max_range_km`, no feasible path exists; when A* exhausts every state, that is
//!    a proof that no path exists.
//!
//! The answer is one of three ([`Answer`]): the optimum, a proof that there is no
//! path, or *unknown* when the documented [`Budget`] runs out first.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::fmt;

use ordered_float::OrderedFloat;
use pathfinding::directed::astar::astar;

use crate::tolerance::within_km;
use crate::world::{NO_HEADING, NodeId, World};

/// The shortest simple feasible path.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// Nodes from start to goal.
    pub nodes: Vec<NodeId>,
    /// Horizontal length, km.
    pub length_km: f64,
}

/// What the exact search proved.
#[derive(Debug, Clone, PartialEq)]
pub enum Answer {
    /// The shortest simple feasible path.
    Found(Optimum),
    /// No feasible path exists (proved).
    NoPath,
    /// The [`Budget`] ran out before the search proved an answer.
    Unknown {
        /// A proved lower bound on the optimum's length, km.
        lower_bound_km: f64,
        /// Which limit of the budget ran out.
        exhausted: Exhausted,
    },
}

/// The limit of the [`Budget`] that ran out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exhausted {
    /// More conflict nodes were needed than [`Budget::max_conflict_nodes`].
    ConflictNodes {
        /// The limit.
        limit: usize,
    },
    /// A refinement round expanded more than [`Budget::max_expanded_states`] states.
    States {
        /// The limit.
        limit: u64,
    },
}

impl fmt::Display for Exhausted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::ConflictNodes { limit } => {
                write!(f, "more than {limit} conflict nodes needed")
            }
            Self::States { limit } => {
                write!(f, "a refinement round expanded more than {limit} states")
            }
        }
    }
}

impl Answer {
    /// The optimum, when one was found.
    pub fn path(&self) -> Option<&Optimum> {
        match self {
            Self::Found(o) => Some(o),
            _ => None,
        }
    }
    /// The optimum's length, when one was found.
    pub fn length_km(&self) -> Option<f64> {
        self.path().map(|o| o.length_km)
    }
    /// `Some(true)` found, `Some(false)` proved no path, `None` unknown.
    pub fn found(&self) -> Option<bool> {
        match self {
            Self::Found(_) => Some(true),
            Self::NoPath => Some(false),
            Self::Unknown { .. } => None,
        }
    }
    /// `"optimal"`, `"no-path"` or `"unknown"`: the `optimum_status` of the JSON outputs.
    pub fn status(&self) -> &'static str {
        match self {
            Self::Found(_) => "optimal",
            Self::NoPath => "no-path",
            Self::Unknown { .. } => "unknown",
        }
    }
}

impl fmt::Display for Answer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Found(o) => write!(f, "{:.2} km over {} nodes", o.length_km, o.nodes.len()),
            Self::NoPath => f.write_str("no feasible path exists (exhaustive search)"),
            Self::Unknown {
                lower_bound_km,
                exhausted,
            } => write!(
                f,
                "unknown: the search budget ran out ({exhausted}); the optimum is at least {lower_bound_km:.2} km"
            ),
        }
    }
}

/// Limits of the exact search; past them the answer is [`Answer::Unknown`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    /// Most nodes carried in the search state (at most 128).
    pub max_conflict_nodes: usize,
    /// Most states one refinement round may expand (the first, relaxed round is not
    /// limited: it is bounded by 9 states per node).
    pub max_expanded_states: u64,
}

impl Default for Budget {
    /// 64 conflict nodes and 4 million expanded states per refinement round.
    fn default() -> Self {
        Self {
            max_conflict_nodes: 64,
            max_expanded_states: 4_000_000,
        }
    }
}

/// The shortest simple feasible path with the default [`Budget`].
///
/// ```
/// let w = iaca::World::new(&iaca::Scenario::paper()).unwrap();
/// let best = iaca::optimal::shortest_path(&w);
/// let best = best.path().unwrap();
/// assert_eq!(best.nodes.first(), Some(&w.start()));
/// assert_eq!(best.nodes.last(), Some(&w.goal()));
/// ```
pub fn shortest_path(world: &World) -> Answer {
    shortest_path_with(world, &Budget::default())
}

/// Conflict nodes and the bit each one has in a search state's visited set.
struct Conflicts {
    bit: Vec<u8>,
    count: usize,
}

const NOT_A_CONFLICT: u8 = u8::MAX;

/// A search state: node, incoming heading ([`NO_HEADING`] at the start), the fillet
/// state under `plan_for_track` ([`FilletKey`]; always 0 without), and the conflict
/// nodes visited so far.
type State = (NodeId, u8, FilletKey, u128);

/// Under `aircraft.plan_for_track`, what a state needs of the turns behind it: the
/// heading before its last turn ([`NO_HEADING`]: none yet) in the high byte, and the
/// legs flown straight since (saturated once they hold any two fillets) in the low
/// byte. With the state's own heading that gives [`World::fillet_step`]'s `Fillet`
/// exactly, so the search over these states is still exact.
type FilletKey = u16;

/// The shortest simple feasible path within `budget`.
pub fn shortest_path_with(world: &World, budget: &Budget) -> Answer {
    if !world.goal_reachable() {
        // Proved at the cost of a few bytes a node: no state of the goal is reachable.
        return Answer::NoPath;
    }
    let max_range_km = world.scenario().aircraft.max_range_km;
    let max_conflicts = budget.max_conflict_nodes.min(128);
    let mut conflicts = Conflicts {
        bit: vec![NOT_A_CONFLICT; world.node_count()],
        count: 0,
    };
    let mut exact: Option<Vec<f64>> = None;
    let mut lower_bound_km = 0.0_f64;
    loop {
        let walk = match search(
            world,
            &conflicts,
            exact.as_deref(),
            budget.max_expanded_states,
        ) {
            Search::Exhausted => {
                return Answer::Unknown {
                    lower_bound_km,
                    exhausted: Exhausted::States {
                        limit: budget.max_expanded_states,
                    },
                };
            }
            Search::None => return Answer::NoPath,
            Search::Walk(nodes) => nodes,
        };
        let length_km = world.path_length_km(&walk);
        lower_bound_km = lower_bound_km.max(length_km);
        if !within_km(length_km, max_range_km) {
            // Every feasible path is a walk of this graph, hence at least this long.
            return Answer::NoPath;
        }
        let mut seen = vec![false; world.node_count()];
        let mut repeated = Vec::new();
        for &n in &walk {
            if std::mem::replace(&mut seen[n as usize], true) && !repeated.contains(&n) {
                repeated.push(n);
            }
        }
        if repeated.is_empty() {
            return Answer::Found(Optimum {
                nodes: walk,
                length_km,
            });
        }
        for n in repeated {
            if conflicts.count >= max_conflicts {
                return Answer::Unknown {
                    lower_bound_km,
                    exhausted: Exhausted::ConflictNodes {
                        limit: max_conflicts,
                    },
                };
            }
            // A repeated node cannot already be a conflict node: the search forbids that.
            conflicts.bit[n as usize] = conflicts.count as u8;
            conflicts.count += 1;
        }
        if exact.is_none() {
            exact = Some(relaxed_cost_to_go_km(world));
        }
    }
}

enum Search {
    Walk(Vec<NodeId>),
    None,
    Exhausted,
}

/// A* over (node, heading, visited conflict nodes); `exact` is the relaxed
/// cost-to-go per `node·9 + heading`, else the straight-line distance is used.
fn search(world: &World, conflicts: &Conflicts, exact: Option<&[f64]>, limit: u64) -> Search {
    let goal = world.goal();
    let goal_pos = world.node_pos_km(goal);
    let h = |node: NodeId, heading: u8| -> f64 {
        match exact {
            Some(c) => c[node as usize * 9 + usize::from(heading)],
            None => {
                let [x, y] = world.node_pos_km(node);
                (x - goal_pos[0]).hypot(y - goal_pos[1])
            }
        }
    };
    let fillets = world.plans_for_track();
    let caps = fillet_legs_caps(world);
    if conflicts.count == 0 && exact.is_none() && !fillets {
        // The relaxed round (always the first): no visited set, dense state ids.
        return relaxed_astar(world);
    }
    if conflicts.count == 0 && !fillets {
        let found = astar(
            &(world.start(), world.start_heading()),
            |&(node, heading): &(NodeId, u8)| {
                legs(world, node, heading)
                    .filter(|&(next, d)| h(next, d).is_finite())
                    .map(|(next, d)| ((next, d), OrderedFloat(world.leg_len_km(d))))
            },
            |&(node, heading)| OrderedFloat(h(node, heading)),
            |&(node, _)| node == goal,
        );
        return match found {
            Some((states, _)) => Search::Walk(states.into_iter().map(|(n, _)| n).collect()),
            None => Search::None,
        };
    }
    let mut expanded = 0u64;
    let mut over = false;
    let found = astar(
        &(
            world.start(),
            world.start_heading(),
            FILLET_START,
            start_mask(world.start(), conflicts),
        ),
        |&(node, heading, fillet, mask): &State| {
            expanded += 1;
            if expanded > limit {
                over = true;
            }
            let open = !over;
            legs(world, node, heading)
                .filter(move |_| open)
                .filter_map(move |(next, d)| {
                    let fillet = if fillets {
                        fillet_step(world, &caps, heading, d, fillet, next == goal)?
                    } else {
                        fillet
                    };
                    let mut mask = mask;
                    let b = conflicts.bit[next as usize];
                    if b != NOT_A_CONFLICT {
                        if mask >> b & 1 == 1 {
                            return None;
                        }
                        mask |= 1 << b;
                    }
                    h(next, d)
                        .is_finite()
                        .then(|| ((next, d, fillet, mask), OrderedFloat(world.leg_len_km(d))))
                })
        },
        |&(node, heading, _, _)| OrderedFloat(h(node, heading)),
        |&(node, _, _, _)| node == goal,
    );
    match found {
        _ if over => Search::Exhausted,
        Some((states, _)) => Search::Walk(states.into_iter().map(|(n, _, _, _)| n).collect()),
        None => Search::None,
    }
}

/// An open-list entry, ordered exactly as `pathfinding`'s A* orders its own (smallest
/// estimate first, then the largest cost; the state takes no part), so that the same
/// pushes pop in the same order and ties resolve to the same path. Costs and estimates
/// are sums of leg lengths and distances, never negative nor NaN, so comparing their
/// bits as integers is comparing them as `OrderedFloat`s.
struct Open {
    estimate_bits: u64,
    cost_bits: u64,
    state: u32,
}

impl PartialEq for Open {
    fn eq(&self, other: &Self) -> bool {
        self.estimate_bits == other.estimate_bits && self.cost_bits == other.cost_bits
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        other
            .estimate_bits
            .cmp(&self.estimate_bits)
            .then_with(|| self.cost_bits.cmp(&other.cost_bits))
    }
}

/// The nine states (one per incoming heading) of a node reached by [`relaxed_astar`]:
/// best cost so far (infinite: not reached), parent state, and the node's straight-line
/// distance to the goal.
struct NodeStates {
    cost: [f64; 9],
    parent: [u32; 9],
    to_goal_km: f64,
}

const NONE: u32 = u32::MAX;

/// The grid distance to the goal ignoring obstacles, climbs and turns: with a and b
/// the steps along x and y, min(a, b) diagonal legs and |a − b| straight ones. It is
/// the exact cost-to-go of the unobstructed 8-connected grid, so a consistent A*
/// heuristic, and much tighter than the straight line (100 against 104.9 km from the
/// paper's start to its goal, whose optimum is 105.2 km), so A* expands far fewer
/// states. Scaled down by 10⁻⁹ so that rounding cannot make it exceed a path's summed
/// leg lengths.
struct Octile {
    goal: (i64, i64),
    nx: u32,
    axis_km: [f64; 2],
    diagonal_km: f64,
}

impl Octile {
    fn new(world: &World) -> Self {
        let (gi, gj) = world.node_ij(world.goal());
        let p = world.pitch_km();
        Self {
            goal: (i64::from(gi), i64::from(gj)),
            nx: world.nx(),
            axis_km: p,
            diagonal_km: p[0].hypot(p[1]),
        }
    }

    fn km(&self, node: NodeId) -> f64 {
        let (i, j) = (i64::from(node % self.nx), i64::from(node / self.nx));
        let (a, b) = ((i - self.goal.0).abs(), (j - self.goal.1).abs());
        let m = a.min(b);
        let straight = (a - m) as f64 * self.axis_km[0] + (b - m) as f64 * self.axis_km[1];
        (m as f64 * self.diagonal_km + straight) * (1.0 - 1e-9)
    }
}

/// The relaxed round: A* over the states `node·9 + incoming heading` with the
/// [`Octile`] distance to the goal, step for step the `pathfinding` A* it replaces
/// (same expansions in the same order, same tie-breaking, hence the same walk), with
/// its state map kept compact: a per-node slot table and one block of nine states per
/// node reached, instead of a hash map of states.
fn relaxed_astar(world: &World) -> Search {
    let goal = world.goal();
    let offset = world.dir_offsets();
    let mut slot = vec![NONE; world.node_count()];
    // Room for an eighth of the nodes up front (untouched capacity costs no memory):
    // fewer copies as the blocks grow, and no old and new buffer side by side until then.
    let mut blocks: Vec<NodeStates> = Vec::with_capacity(world.node_count() / 8);
    let mut open = BinaryHeap::new();
    let octile = Octile::new(world);
    let block_of = |slot: &mut [u32], blocks: &mut Vec<NodeStates>, node: NodeId| -> usize {
        let s = &mut slot[node as usize];
        if *s == NONE {
            *s = blocks.len() as u32;
            blocks.push(NodeStates {
                cost: [f64::INFINITY; 9],
                parent: [NONE; 9],
                to_goal_km: octile.km(node),
            });
        }
        *s as usize
    };
    let start = world.start();
    let b = block_of(&mut slot, &mut blocks, start);
    blocks[b].cost[usize::from(world.start_heading())] = 0.0;
    open.push(Open {
        estimate_bits: 0.0f64.to_bits(),
        cost_bits: 0.0f64.to_bits(),
        state: start * 9 + u32::from(world.start_heading()),
    });
    while let Some(Open {
        cost_bits, state, ..
    }) = open.pop()
    {
        let cost = f64::from_bits(cost_bits);
        let (node, heading) = (state / 9, (state % 9) as u8);
        if node == goal {
            let mut walk = Vec::new();
            let mut s = state;
            while s != NONE {
                walk.push(s / 9);
                s = blocks[slot[(s / 9) as usize] as usize].parent[(s % 9) as usize];
            }
            walk.reverse();
            return Search::Walk(walk);
        }
        let here = slot[node as usize] as usize;
        if cost > blocks[here].cost[usize::from(heading)] {
            continue;
        }
        let mask = world.legal_mask(node) & world.turn_mask(heading);
        for d in 0..8u8 {
            if mask >> d & 1 == 0 {
                continue;
            }
            // A legal leg stays inside the grid.
            let next = (i64::from(node) + offset[usize::from(d)]) as NodeId;
            let new_cost = cost + world.leg_len_km(d);
            let b = block_of(&mut slot, &mut blocks, next);
            let target = &mut blocks[b];
            let h = target.to_goal_km;
            // Not reached yet (infinite) or reached at a higher cost.
            if !h.is_finite() || target.cost[usize::from(d)] <= new_cost {
                continue;
            }
            target.cost[usize::from(d)] = new_cost;
            target.parent[usize::from(d)] = state;
            open.push(Open {
                estimate_bits: (new_cost + h).to_bits(),
                cost_bits: new_cost.to_bits(),
                state: next * 9 + u32::from(d),
            });
        }
    }
    Search::None
}

/// The legs allowed out of `node` after arriving with `heading`: (next node, direction).
fn legs(world: &World, node: NodeId, heading: u8) -> impl Iterator<Item = (NodeId, u8)> + '_ {
    let mask = world.legal_mask(node) & world.turn_mask(heading);
    (0..8u8)
        .filter(move |d| mask >> d & 1 == 1)
        .filter_map(move |d| Some((world.neighbor(node, d)?, d)))
}

/// The fillet state at the start: no turn behind, nothing flown.
const FILLET_START: FilletKey = (NO_HEADING as FilletKey) << 8;

/// [`World::fillet_step`] on a [`FilletKey`]: the key after stepping from a state that
/// came in on `heading` into `dir`, or `None` when the turn's fillet does not fit.
fn fillet_step(
    world: &World,
    caps: &[u8; 8],
    heading: u8,
    dir: u8,
    key: FilletKey,
    into_goal: bool,
) -> Option<FilletKey> {
    let (before, legs) = ((key >> 8) as u8, (key & 0xff) as u8);
    let state = crate::world::Fillet {
        run_km: if heading == NO_HEADING {
            0.0
        } else {
            f64::from(legs) * world.leg_len_km(heading)
        },
        tangent_km: world.fillet_tangent_km(before, heading),
    };
    world.fillet_step(heading, dir, state, into_goal)?;
    let straight = heading == NO_HEADING || heading == dir;
    let (before, legs) = if straight {
        (before, legs.saturating_add(1).min(caps[usize::from(dir)]))
    } else {
        (heading, 1)
    };
    Some(FilletKey::from(before) << 8 | FilletKey::from(legs))
}

/// Per direction, the straight legs after which a run holds any two fillets of the
/// world: more change nothing, so a state's count saturates there and the search stays
/// exact. (At most 255: a turn radius over about 60 legs' length would make the search
/// refuse some turns that fit; the shipped scenarios need 2 to 4.)
fn fillet_legs_caps(world: &World) -> [u8; 8] {
    let most = (0..=NO_HEADING)
        .flat_map(|h| (0..8).map(move |d| (h, d)))
        .map(|(h, d)| world.fillet_tangent_km(h, d))
        .fold(0.0_f64, f64::max);
    std::array::from_fn(|d| {
        let legs = (2.0 * most / world.leg_len_km(d as u8)).ceil() + 1.0;
        legs.clamp(1.0, 255.0) as u8
    })
}

fn start_mask(start: NodeId, conflicts: &Conflicts) -> u128 {
    match conflicts.bit[start as usize] {
        NOT_A_CONFLICT => 0,
        b => 1 << b,
    }
}

/// The exact cost-to-go of the relaxed problem (revisits allowed, no range limit)
/// from every state (node, incoming heading), indexed `node·9 + heading`; infinite
/// where the goal cannot be reached. One reverse Dijkstra from the goal.
fn relaxed_cost_to_go_km(world: &World) -> Vec<f64> {
    let goal = world.goal();
    let mut cost = vec![f64::INFINITY; world.node_count() * 9];
    // Reverse search over (node, arrival direction d): a state (v, h) of the forward
    // search reaches (u, d) when v = u − DIRS[d], leg d is legal at v and allowed after h.
    let mut heap: BinaryHeap<Reverse<(OrderedFloat<f64>, NodeId, u8)>> = BinaryHeap::new();
    for h in 0..9 {
        cost[goal as usize * 9 + h] = 0.0;
    }
    for d in 0..8u8 {
        heap.push(Reverse((OrderedFloat(0.0), goal, d)));
    }
    while let Some(Reverse((OrderedFloat(c), u, d))) = heap.pop() {
        if c > cost[u as usize * 9 + usize::from(d)] {
            continue;
        }
        let Some(v) = world.neighbor(u, (d + 4) % 8) else {
            continue;
        };
        if v == goal || world.legal_mask(v) >> d & 1 == 0 {
            continue;
        }
        let through = c + world.leg_len_km(d);
        for h in 0..9u8 {
            if world.turn_mask(h) >> d & 1 == 0 {
                continue;
            }
            let slot = &mut cost[v as usize * 9 + usize::from(h)];
            if through < *slot {
                *slot = through;
                if h < NO_HEADING {
                    heap.push(Reverse((OrderedFloat(through), v, h)));
                }
            }
        }
    }
    cost
}
