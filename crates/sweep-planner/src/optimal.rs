//! The optimal baseline: the fewest steps that clean every reachable goal, by A* search
//! over joint states (positions × cleaned set) of a static world with perfect actions.

use crate::error::Error;
use crate::model::admissible;
use std::cmp::Reverse;
use std::collections::hash_map::Entry;
use std::collections::{BinaryHeap, HashMap, VecDeque};
use sweep_core::{
    DoorState, MissionState, NodeId, Operator, Planner, RobotNode, SectorId, Topology,
};

/// Doors of at least this open probability are counted on by the joint-state searches
/// ([`optimal_plan`], [`crate::RecedingHorizon`]); less likely ones only when a goal
/// needs them.
pub const RELIABLE_DOOR: f64 = 0.5;

/// The doors a joint-state search counts on — seen open, or not seen and open with
/// o ≥ [`RELIABLE_DOOR`]; all usable ones if some dirty goal cannot be reached without
/// the others — and the nodes the working robots reach through them.
pub(crate) fn counted_doors(world: &dyn Topology, state: &MissionState) -> (Vec<bool>, Vec<bool>) {
    let starts = || {
        state
            .robots
            .iter()
            .filter(|r| r.active)
            .flat_map(|r| std::iter::once(r.node).chain(r.came_from.map(NodeId::Sector)))
    };
    let reliable: Vec<bool> = world
        .door_ids()
        .map(|d| {
            world.door(d).is_some_and(|a| match a.state {
                DoorState::Open => true,
                DoorState::Closed => false,
                DoorState::Unknown => a.open_probability >= RELIABLE_DOOR,
            })
        })
        .collect();
    let everywhere = crate::model::reachable_from(world, starts());
    let reliably = crate::model::reachable_entering(world, starts(), |n| {
        n.door().is_none_or(|d| reliable[d.index()])
    });
    let all_reliable = state
        .uncleaned_goals()
        .all(|g| !everywhere[g.index()] || reliably[g.index()]);
    let passable: Vec<bool> = if all_reliable {
        reliable
    } else {
        vec![true; world.door_count()]
    };
    let reachable = if all_reliable { reliably } else { everywhere };
    (passable, reachable)
}

/// The default budget of joint states an optimal search may store.
pub const DEFAULT_STATE_BUDGET: usize = 4_000_000;

/// A minimum-step plan.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalPlan {
    /// One joint operator per step.
    pub steps: Vec<Vec<Operator>>,
    /// Joint states stored by the search.
    pub states_stored: usize,
    /// Goals no robot can reach (left out of the search).
    pub unreachable: Vec<SectorId>,
}

#[derive(Clone, PartialEq, Eq, Hash)]
struct Key {
    robots: Box<[(u32, u32)]>,
    cleaned: Box<[u64]>,
}

const NO_SECTOR: u32 = u32::MAX;

/// One robot's move in the search: the operator, the robot's (node, came-from) after
/// it, and the goal slot it cleans.
type RobotOption = (Operator, (u32, u32), Option<usize>);

/// Finds a plan of the fewest steps that cleans every goal of `state` reachable by the
/// working robots, assuming every operator succeeds in the world as it is now (doors
/// seen open or with o ≥ [`RELIABLE_DOOR`] pass, the rest are avoided unless a goal needs
/// them). The heuristic — the most steps any single
/// dirty goal needs (hops of its nearest robot, plus one to clean it), and the dirty
/// goals shared among the robots — never overestimates, so the first plan found is
/// optimal.
///
/// # Errors
///
/// [`Error::BudgetExceeded`] past `state_budget` stored joint states.
///
/// # Complexity
///
/// Exponential in the number of robots and dirty goals: for small instances (the
/// paper's office with three robots needs ≈ 10⁵ states).
pub fn optimal_plan(
    world: &dyn Topology,
    state: &MissionState,
    state_budget: usize,
) -> Result<OptimalPlan, Error> {
    let sectors = world.sector_count();
    let nodes = world.node_count();
    let (passable, reachable) = counted_doors(world, state);
    let enters = |to: NodeId| to.door().is_none_or(|d| passable[d.index()]);
    let (goals, unreachable): (Vec<SectorId>, Vec<SectorId>) =
        state.uncleaned_goals().partition(|g| reachable[g.index()]);
    let words = goals.len().div_ceil(64).max(1);
    // Hop distances from every dirty goal to every node.
    let hops: Vec<Vec<u32>> = goals
        .iter()
        .map(|&g| {
            let mut h = vec![u32::MAX; nodes];
            let mut queue = VecDeque::from([g.index()]);
            h[g.index()] = 0;
            while let Some(u) = queue.pop_front() {
                for nb in world.neighbours(NodeId::from_dense_index(u, sectors)) {
                    let v = nb.node.dense_index(sectors);
                    if h[v] == u32::MAX && enters(nb.node) {
                        h[v] = h[u] + 1;
                        queue.push_back(v);
                    }
                }
            }
            h
        })
        .collect();
    let goal_slot = |s: SectorId| goals.binary_search(&s).ok();
    let active: Vec<bool> = state.robots.iter().map(|r| r.active).collect();
    let working = active.iter().filter(|a| **a).count().max(1) as u32;
    let heuristic = |key: &Key| -> u32 {
        let mut worst = 0;
        let mut dirty: u32 = 0;
        for (k, h) in hops.iter().enumerate() {
            if key.cleaned[k / 64] >> (k % 64) & 1 == 1 {
                continue;
            }
            dirty += 1;
            let nearest = key
                .robots
                .iter()
                .zip(&active)
                .filter(|(_, a)| **a)
                .map(|(&(node, back), _)| {
                    let direct = h[node as usize];
                    let via_back = if back == NO_SECTOR {
                        u32::MAX
                    } else {
                        h[back as usize].saturating_add(1)
                    };
                    direct.min(via_back)
                })
                .min()
                .unwrap_or(u32::MAX);
            worst = worst.max(nearest.saturating_add(1));
        }
        worst.max(dirty.div_ceil(working))
    };
    let start = Key {
        robots: state
            .robots
            .iter()
            .map(|r| {
                (
                    r.node.dense_index(sectors) as u32,
                    r.came_from.map_or(NO_SECTOR, |s| s.0),
                )
            })
            .collect(),
        cleaned: vec![0; words].into_boxed_slice(),
    };
    let done = |key: &Key| (0..goals.len()).all(|k| key.cleaned[k / 64] >> (k % 64) & 1 == 1);
    let path_to = |parents: &[(u32, Box<[Operator]>)], id: u32| {
        let mut steps = Vec::new();
        let mut at = id;
        while parents[at as usize].0 != u32::MAX {
            steps.push(parents[at as usize].1.to_vec());
            at = parents[at as usize].0;
        }
        steps.reverse();
        steps
    };
    // Stored states: key, parent, joint operator that led here, depth.
    let mut keys: Vec<Key> = vec![start.clone()];
    let mut parents: Vec<(u32, Box<[Operator]>)> = vec![(u32::MAX, Box::new([]))];
    let mut depth: Vec<u32> = vec![0];
    let mut index: HashMap<Key, u32> = HashMap::from([(start.clone(), 0)]);
    let mut open = BinaryHeap::from([(Reverse(heuristic(&start)), 0u32, 0u32)]);
    let mut closed = vec![false];
    let mut per_robot: Vec<Vec<RobotOption>> = Vec::new();
    while let Some((_, _, id)) = open.pop() {
        let id_usize = id as usize;
        if closed[id_usize] {
            continue;
        }
        closed[id_usize] = true;
        let key = keys[id_usize].clone();
        if done(&key) {
            return Ok(OptimalPlan {
                steps: path_to(&parents, id),
                states_stored: keys.len(),
                unreachable,
            });
        }
        // Each robot's options from this state.
        per_robot.clear();
        let mut view = MissionState {
            robots: Vec::new(),
            goal: state.goal.clone(),
            cleaned: state.cleaned.clone(),
        };
        for (k, g) in goals.iter().enumerate() {
            view.cleaned[g.index()] = key.cleaned[k / 64] >> (k % 64) & 1 == 1;
        }
        for (r, &(node, back)) in key.robots.iter().enumerate() {
            let robot = RobotNode {
                node: NodeId::from_dense_index(node as usize, sectors),
                came_from: (back != NO_SECTOR).then_some(SectorId(back)),
                active: active[r],
            };
            let options = admissible(world, &view, &robot)
                .into_iter()
                .filter(|op| {
                    enters(op.destination(robot.node)) || op.destination(robot.node) == robot.node
                })
                .map(|op| {
                    let to = op.destination(robot.node);
                    let came_from = match (robot.node, to) {
                        (NodeId::Sector(s), NodeId::Door(_)) => s.0,
                        (NodeId::Door(_), NodeId::Door(_)) => back,
                        _ => NO_SECTOR,
                    };
                    let cleans = match op {
                        Operator::Clean(s) => goal_slot(s),
                        _ => None,
                    };
                    (op, (to.dense_index(sectors) as u32, came_from), cleans)
                })
                .collect();
            per_robot.push(options);
        }
        // Enumerate the joint actions (odometer over the robots' option lists).
        let mut choice = vec![0usize; per_robot.len()];
        loop {
            let mut cleaned = key.cleaned.clone();
            let mut robots = Vec::with_capacity(choice.len());
            for (r, &c) in choice.iter().enumerate() {
                let (_, pos, cleans) = per_robot[r][c];
                robots.push(pos);
                if let Some(k) = cleans {
                    cleaned[k / 64] |= 1 << (k % 64);
                }
            }
            let next = Key {
                robots: robots.into_boxed_slice(),
                cleaned,
            };
            let g = depth[id_usize] + 1;
            match index.entry(next) {
                Entry::Occupied(slot) => {
                    // Found again by a shorter path before it was expanded: re-link.
                    let other = *slot.get() as usize;
                    if !closed[other] && g < depth[other] {
                        let ops: Box<[Operator]> = choice
                            .iter()
                            .enumerate()
                            .map(|(r, &c)| per_robot[r][c].0)
                            .collect();
                        parents[other] = (id, ops);
                        depth[other] = g;
                        open.push((Reverse(g + heuristic(slot.key())), g, other as u32));
                    }
                }
                Entry::Vacant(slot) => {
                    if keys.len() >= state_budget {
                        return Err(Error::BudgetExceeded {
                            what: "joint states of the optimal search",
                            limit: state_budget,
                        });
                    }
                    let new_id = keys.len() as u32;
                    let h = heuristic(slot.key());
                    keys.push(slot.key().clone());
                    slot.insert(new_id);
                    let ops: Box<[Operator]> = choice
                        .iter()
                        .enumerate()
                        .map(|(r, &c)| per_robot[r][c].0)
                        .collect();
                    parents.push((id, ops));
                    depth.push(g);
                    closed.push(false);
                    open.push((Reverse(g + h), g, new_id));
                }
            }
            // Advance the odometer.
            let mut r = 0;
            loop {
                if r == choice.len() {
                    break;
                }
                choice[r] += 1;
                if choice[r] < per_robot[r].len() {
                    break;
                }
                choice[r] = 0;
                r += 1;
            }
            if r == choice.len() {
                break;
            }
        }
    }
    // The open list ran dry: every reachable goal is cleaned in some state, so this is
    // only reached when there was nothing to clean.
    Ok(OptimalPlan {
        steps: Vec::new(),
        states_stored: keys.len(),
        unreachable,
    })
}

/// The optimal baseline as a planner: it searches once, then replays the plan while the
/// world behaves as expected, and searches again when it does not (a door found closed).
#[derive(Debug, Clone, PartialEq)]
pub struct Optimal {
    /// The state budget of each search.
    pub state_budget: usize,
    plan: Vec<Vec<Operator>>,
    next: usize,
    expected: Option<MissionState>,
}

impl Default for Optimal {
    fn default() -> Self {
        Self::with_budget(DEFAULT_STATE_BUDGET)
    }
}

impl Optimal {
    /// An optimal planner whose searches store at most `state_budget` joint states.
    #[must_use]
    pub fn with_budget(state_budget: usize) -> Self {
        Self {
            state_budget,
            plan: Vec::new(),
            next: 0,
            expected: None,
        }
    }
}

/// The state after `ops` if every operator succeeds.
pub(crate) fn successor(state: &MissionState, ops: &[Operator]) -> MissionState {
    let mut next = state.clone();
    for (r, op) in next.robots.iter_mut().zip(ops) {
        let to = op.destination(r.node);
        if let Operator::Clean(s) = op {
            next.cleaned[s.index()] = true;
        }
        r.came_from = match (r.node, to) {
            (NodeId::Sector(s), NodeId::Door(_)) => Some(s),
            (NodeId::Door(_), NodeId::Door(_)) => r.came_from,
            _ => None,
        };
        r.node = to;
    }
    next
}

impl Planner for Optimal {
    type Error = Error;

    fn name(&self) -> String {
        "optimal (A* over joint states)".to_owned()
    }

    fn plan(&mut self, world: &dyn Topology, state: &MissionState) -> Result<Vec<Operator>, Error> {
        let on_plan = self.expected.as_ref() == Some(state) && self.next < self.plan.len();
        if !on_plan {
            self.plan = optimal_plan(world, state, self.state_budget)?.steps;
            self.next = 0;
        }
        let ops = self
            .plan
            .get(self.next)
            .cloned()
            .unwrap_or_else(|| vec![Operator::Wait; state.robots.len()]);
        self.next += 1;
        self.expected = Some(successor(state, &ops));
        Ok(ops)
    }
}
