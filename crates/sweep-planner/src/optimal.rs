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
    let (passable, reachable) = counted_doors(world, state);
    let enters = |to: NodeId| to.door().is_none_or(|d| passable[d.index()]);
    let (goals, unreachable): (Vec<SectorId>, Vec<SectorId>) =
        state.uncleaned_goals().partition(|g| reachable[g.index()]);
    let words = goals.len().div_ceil(64).max(1);
    let active: Vec<bool> = state.robots.iter().map(|r| r.active).collect();
    let heuristic = Heuristic {
        hops: goal_hops(world, &goals, &enters),
        working: active.iter().filter(|a| **a).count().max(1) as u32,
        active: active.clone(),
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
    let mut search = Search::new(start, &heuristic);
    let mut per_robot: Vec<Vec<RobotOption>> = Vec::new();
    while let Some((_, _, id)) = search.open.pop() {
        let id_usize = id as usize;
        if search.closed[id_usize] {
            continue;
        }
        search.closed[id_usize] = true;
        let key = search.keys[id_usize].clone();
        if done(&key) {
            return Ok(OptimalPlan {
                steps: search.path_to(id),
                states_stored: search.keys.len(),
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
            per_robot.push(robot_options(world, &view, &robot, back, &goals, &enters));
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
            search.offer(next, id, &choice, &per_robot, &heuristic, state_budget)?;
            if !advance_odometer(&mut choice, &per_robot) {
                break;
            }
        }
    }
    // The open list ran dry: every reachable goal is cleaned in some state, so this is
    // only reached when there was nothing to clean.
    Ok(OptimalPlan {
        steps: Vec::new(),
        states_stored: search.keys.len(),
        unreachable,
    })
}

/// Hop distances (over usable edges, entering only nodes `enters` allows) from every
/// dirty goal to every node, by dense index.
fn goal_hops(
    world: &dyn Topology,
    goals: &[SectorId],
    enters: &dyn Fn(NodeId) -> bool,
) -> Vec<Vec<u32>> {
    let sectors = world.sector_count();
    let nodes = world.node_count();
    goals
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
        .collect()
}

/// The search's admissible heuristic: the most steps any single dirty goal needs (hops
/// of its nearest working robot, plus one to clean it), and the dirty goals shared among
/// the working robots.
struct Heuristic {
    hops: Vec<Vec<u32>>,
    active: Vec<bool>,
    working: u32,
}

impl Heuristic {
    fn of(&self, key: &Key) -> u32 {
        let mut worst = 0;
        let mut dirty: u32 = 0;
        for (k, h) in self.hops.iter().enumerate() {
            if key.cleaned[k / 64] >> (k % 64) & 1 == 1 {
                continue;
            }
            dirty += 1;
            let nearest = key
                .robots
                .iter()
                .zip(&self.active)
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
        worst.max(dirty.div_ceil(self.working))
    }
}

/// One robot's options from where it stands: its admissible operators whose
/// destination the search may enter, with the position after each and the goal slot
/// it cleans.
fn robot_options(
    world: &dyn Topology,
    view: &MissionState,
    robot: &RobotNode,
    back: u32,
    goals: &[SectorId],
    enters: &dyn Fn(NodeId) -> bool,
) -> Vec<RobotOption> {
    let sectors = world.sector_count();
    admissible(world, view, robot)
        .into_iter()
        .filter(|op| enters(op.destination(robot.node)) || op.destination(robot.node) == robot.node)
        .map(|op| {
            let to = op.destination(robot.node);
            let came_from = match (robot.node, to) {
                (NodeId::Sector(s), NodeId::Door(_)) => s.0,
                (NodeId::Door(_), NodeId::Door(_)) => back,
                _ => NO_SECTOR,
            };
            let cleans = match op {
                Operator::Clean(s) => goals.binary_search(&s).ok(),
                _ => None,
            };
            (op, (to.dense_index(sectors) as u32, came_from), cleans)
        })
        .collect()
}

/// Advances the odometer `choice` over the robots' option lists; `false` once it has
/// wrapped around (every joint action seen).
fn advance_odometer(choice: &mut [usize], per_robot: &[Vec<RobotOption>]) -> bool {
    for (r, c) in choice.iter_mut().enumerate() {
        *c += 1;
        if *c < per_robot[r].len() {
            return true;
        }
        *c = 0;
    }
    false
}

/// The A* search's stored states: key, parent and the joint operator that led there,
/// depth, whether expanded, and the open list.
struct Search {
    keys: Vec<Key>,
    parents: Vec<(u32, Box<[Operator]>)>,
    depth: Vec<u32>,
    index: HashMap<Key, u32>,
    open: BinaryHeap<(Reverse<u32>, u32, u32)>,
    closed: Vec<bool>,
}

impl Search {
    fn new(start: Key, heuristic: &Heuristic) -> Self {
        Self {
            keys: vec![start.clone()],
            parents: vec![(u32::MAX, Box::new([]))],
            depth: vec![0],
            open: BinaryHeap::from([(Reverse(heuristic.of(&start)), 0u32, 0u32)]),
            index: HashMap::from([(start, 0)]),
            closed: vec![false],
        }
    }

    /// The joint operators from the start to state `id`.
    fn path_to(&self, id: u32) -> Vec<Vec<Operator>> {
        let mut steps = Vec::new();
        let mut at = id;
        while self.parents[at as usize].0 != u32::MAX {
            steps.push(self.parents[at as usize].1.to_vec());
            at = self.parents[at as usize].0;
        }
        steps.reverse();
        steps
    }

    /// State `next`, reached from `id` by the joint action `choice`: stored if new,
    /// re-linked if found again by a shorter path before it was expanded.
    fn offer(
        &mut self,
        next: Key,
        id: u32,
        choice: &[usize],
        per_robot: &[Vec<RobotOption>],
        heuristic: &Heuristic,
        state_budget: usize,
    ) -> Result<(), Error> {
        let g = self.depth[id as usize] + 1;
        let ops = || -> Box<[Operator]> {
            choice
                .iter()
                .enumerate()
                .map(|(r, &c)| per_robot[r][c].0)
                .collect()
        };
        match self.index.entry(next) {
            Entry::Occupied(slot) => {
                let other = *slot.get() as usize;
                if !self.closed[other] && g < self.depth[other] {
                    self.parents[other] = (id, ops());
                    self.depth[other] = g;
                    self.open
                        .push((Reverse(g + heuristic.of(slot.key())), g, other as u32));
                }
            }
            Entry::Vacant(slot) => {
                if self.keys.len() >= state_budget {
                    return Err(Error::BudgetExceeded {
                        what: "joint states of the optimal search",
                        limit: state_budget,
                    });
                }
                let new_id = self.keys.len() as u32;
                let h = heuristic.of(slot.key());
                self.keys.push(slot.key().clone());
                slot.insert(new_id);
                self.parents.push((id, ops()));
                self.depth.push(g);
                self.closed.push(false);
                self.open.push((Reverse(g + h), g, new_id));
            }
        }
        Ok(())
    }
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

    fn name(&self) -> &'static str {
        "optimal (A* over joint states)"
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
