//! The decision problem of one planning step: each robot's admissible operators
//! A_i(x_i), derived from the topology (paper §3.2), and their cost terms.

use crate::cost::{ActionTerms, CostModel};
use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use sweep_core::{
    DoorId, MissionState, NodeId, Operator, OperatorKind, Real, RobotNode, SectorId, Topology,
};
use sweep_game::{SharedRewardAction, SharedRewardGame};

/// One admissible operator of one robot, with where it leads and its cost terms.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// The operator.
    pub operator: Operator,
    /// x_i': the node the robot is in if the operator succeeds.
    pub destination: NodeId,
    /// The unweighted cost terms.
    pub terms: ActionTerms,
    /// The uncleaned goal sector the robot ends in, if any (it earns a share of R).
    pub target: Option<SectorId>,
}

/// The order of operator kinds in a robot's action list, which decides ties between
/// equal-cost joint actions (the lexicographically first profile wins): Clean first,
/// then TraverseDoor, GoTo, FindDoor, and Wait last.
fn kind_rank(kind: OperatorKind) -> u8 {
    match kind {
        OperatorKind::Clean => 0,
        OperatorKind::TraverseDoor => 1,
        OperatorKind::GoTo => 2,
        OperatorKind::FindDoor => 3,
        OperatorKind::Wait => 4,
    }
}

fn operator_key(op: &Operator) -> (u8, u32, u32) {
    let (a, b) = match *op {
        Operator::FindDoor(d) => (d.0, 0),
        Operator::TraverseDoor(d, s) => (s.0, d.0),
        Operator::GoTo(_, s) | Operator::Clean(s) => (s.0, 0),
        Operator::Wait => (0, 0),
    };
    (kind_rank(op.kind()), a, b)
}

/// The admissible operators of a robot at `robot` (paper §3.2, with two refinements):
///
/// * in a sector S: `FindDoor(D)` for every usable edge S–D, `GoTo(S, S2)` for every
///   usable edge S–S2, `Clean(S)` if S is a goal not yet cleaned (cleaning a clean
///   sector achieves nothing), and `Wait`;
/// * at a door D: `TraverseDoor(D, S)` for every usable edge D–S, plus
///   `TraverseDoor(D, S0)` back to the sector it came from when that edge is unusable
///   (the door turned out closed: the robot steps back), and `Wait`;
/// * a broken robot: `Wait` only.
///
/// The list is sorted: Clean, TraverseDoor, GoTo, FindDoor (each by id), Wait.
#[must_use]
pub fn admissible(world: &dyn Topology, state: &MissionState, robot: &RobotNode) -> Vec<Operator> {
    let mut ops = Vec::with_capacity(8);
    if robot.active {
        match robot.node {
            NodeId::Sector(s) => {
                if state.is_uncleaned_goal(s) {
                    ops.push(Operator::Clean(s));
                }
                for nb in world.neighbours(robot.node) {
                    ops.push(match nb.node {
                        NodeId::Door(d) => Operator::FindDoor(d),
                        NodeId::Sector(s2) => Operator::GoTo(s, s2),
                    });
                }
            }
            NodeId::Door(d) => {
                for nb in world.neighbours(robot.node) {
                    if let NodeId::Sector(s) = nb.node {
                        ops.push(Operator::TraverseDoor(d, s));
                    }
                }
                if let Some(back) = robot.came_from {
                    if world
                        .edge_weight(robot.node, NodeId::Sector(back))
                        .is_none()
                    {
                        ops.push(Operator::TraverseDoor(d, back));
                    }
                }
            }
        }
    }
    ops.push(Operator::Wait);
    ops.sort_by_key(operator_key);
    ops.dedup();
    ops
}

/// Whether `op` is admissible for `robot` (see [`admissible`]).
#[must_use]
pub fn is_admissible(
    world: &dyn Topology,
    state: &MissionState,
    robot: &RobotNode,
    op: &Operator,
) -> bool {
    admissible(world, state, robot).contains(op)
}

#[derive(Clone, Copy, PartialEq)]
struct Entry(Real, u32);

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .0
            .total_cmp(&self.0)
            .then_with(|| other.1.cmp(&self.1))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The path cost from every node (dense index: sectors, then doors) to the nearest of
/// `sources`, over usable edges: one multi-source Dijkstra, O((V + E) log V). Nodes that
/// reach no source get infinity.
#[must_use]
pub fn distances_to_nearest(
    world: &dyn Topology,
    sources: impl Iterator<Item = SectorId>,
) -> Vec<Real> {
    let sectors = world.sector_count();
    let mut dist = vec![Real::INFINITY; world.node_count()];
    let mut heap = BinaryHeap::new();
    for s in sources {
        if let Some(d) = dist.get_mut(s.index()) {
            *d = 0.0;
            heap.push(Entry(0.0, s.0));
        }
    }
    while let Some(Entry(c, u)) = heap.pop() {
        let u = u as usize;
        if c > dist[u] {
            continue;
        }
        for nb in world.neighbours(NodeId::from_dense_index(u, sectors)) {
            let v = nb.node.dense_index(sectors);
            let next = c + nb.weight;
            if next < dist[v] {
                dist[v] = next;
                heap.push(Entry(next, v as u32));
            }
        }
    }
    dist
}

/// The nodes reachable over usable edges from any of `starts` (dense index).
#[must_use]
pub fn reachable_from(world: &dyn Topology, starts: impl Iterator<Item = NodeId>) -> Vec<bool> {
    reachable_entering(world, starts, |_| true)
}

/// The nodes reachable over usable edges from any of `starts`, entering only nodes for
/// which `enters` holds (dense index; the starts count as reached).
pub(crate) fn reachable_entering(
    world: &dyn Topology,
    starts: impl Iterator<Item = NodeId>,
    enters: impl Fn(NodeId) -> bool,
) -> Vec<bool> {
    let sectors = world.sector_count();
    let mut seen = vec![false; world.node_count()];
    let mut stack = Vec::new();
    for s in starts {
        if world.contains(s) && !seen[s.dense_index(sectors)] {
            seen[s.dense_index(sectors)] = true;
            stack.push(s);
        }
    }
    while let Some(u) = stack.pop() {
        for nb in world.neighbours(u) {
            let v = nb.node.dense_index(sectors);
            if !seen[v] && enters(nb.node) {
                seen[v] = true;
                stack.push(nb.node);
            }
        }
    }
    seen
}

/// The lightest positive weight of any usable edge (infinity in a world without one).
#[must_use]
pub fn lightest_edge(world: &dyn Topology) -> Real {
    let sectors = world.sector_count();
    (0..world.node_count())
        .flat_map(|i| world.neighbours(NodeId::from_dense_index(i, sectors)))
        .map(|nb| nb.weight)
        .filter(|&w| w > 0.0)
        .fold(Real::INFINITY, Real::min)
}

/// The terms of one robot's joint-action entry, as the trace shows them.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct StepTerms {
    /// R_i: this robot's share of the reward (R/k, or 0).
    pub reward: Real,
    /// w(x_i, x_i').
    pub energy: Real,
    /// D_min,i.
    pub distance: Real,
}

/// The step game of one planning step: every robot's candidates and their private
/// costs, the reward R, and the goals no robot can reach any more.
#[derive(Debug, Clone, PartialEq)]
pub struct StepModel {
    /// `candidates[i]`: robot i's admissible operators, in [`admissible`] order.
    pub candidates: Vec<Vec<Candidate>>,
    /// `private[i][a]`: the private cost of robot i's action a.
    pub private: Vec<Vec<Real>>,
    /// The reward R.
    pub reward: Real,
    /// The idle penalty ε in force.
    pub idle_penalty: Real,
    /// Uncleaned goal sectors that no working robot can reach over usable edges.
    pub unreachable: Vec<SectorId>,
}

impl StepModel {
    /// Builds the step game of `state` in `world` under `cost`.
    ///
    /// # Errors
    ///
    /// [`Error::SectorCountMismatch`] or [`Error::RobotOutsideWorld`] for a state that
    /// does not fit the world.
    pub fn build(
        world: &dyn Topology,
        state: &MissionState,
        cost: &(impl CostModel + ?Sized),
    ) -> Result<Self, Error> {
        check_state(world, state)?;
        let sectors = world.sector_count();
        let dist = distances_to_nearest(world, state.uncleaned_goals());
        let finite = |d: Real| if d.is_finite() { d } else { 0.0 };
        let distance_of = |node: NodeId, came_from: Option<SectorId>| {
            let mut d = dist[node.dense_index(sectors)];
            if let (NodeId::Door(_), Some(back)) = (node, came_from) {
                d = d.min(dist[back.index()]);
            }
            finite(d)
        };
        let reachable = reachable_from(
            world,
            state
                .robots
                .iter()
                .filter(|r| r.active)
                .flat_map(|r| std::iter::once(r.node).chain(r.came_from.map(NodeId::Sector))),
        );
        let unreachable = state
            .uncleaned_goals()
            .filter(|g| !reachable[g.index()])
            .collect();
        let idle_penalty = cost.idle_penalty(lightest_edge(world));
        let mut candidates = Vec::with_capacity(state.robots.len());
        let mut private = Vec::with_capacity(state.robots.len());
        for robot in &state.robots {
            let list: Vec<Candidate> = admissible(world, state, robot)
                .into_iter()
                .map(|op| {
                    let destination = op.destination(robot.node);
                    let energy = match op {
                        Operator::Wait | Operator::Clean(_) => 0.0,
                        _ => world.edge_weight(robot.node, destination).unwrap_or(0.0),
                    };
                    let came_from = match (robot.node, destination) {
                        (NodeId::Sector(s), NodeId::Door(_)) => Some(s),
                        (NodeId::Door(_), NodeId::Door(_)) => robot.came_from,
                        _ => None,
                    };
                    let target = destination
                        .sector()
                        .filter(|&s| robot.active && state.is_uncleaned_goal(s));
                    Candidate {
                        operator: op,
                        destination,
                        terms: ActionTerms {
                            energy,
                            distance: distance_of(destination, came_from),
                            idle: op == Operator::Wait,
                        },
                        target,
                    }
                })
                .collect();
            private.push(
                list.iter()
                    .map(|c| cost.private_cost(&c.terms, idle_penalty))
                    .collect(),
            );
            candidates.push(list);
        }
        Ok(Self {
            candidates,
            private,
            reward: cost.reward(),
            idle_penalty,
            unreachable,
        })
    }

    /// The number of robots.
    #[must_use]
    pub fn robots(&self) -> usize {
        self.candidates.len()
    }

    /// The number of actions of each robot.
    #[must_use]
    pub fn action_counts(&self) -> Vec<usize> {
        self.candidates.iter().map(Vec::len).collect()
    }

    /// The operators of a profile (one action index per robot).
    #[must_use]
    pub fn operators(&self, profile: &[usize]) -> Vec<Operator> {
        profile
            .iter()
            .zip(&self.candidates)
            .map(|(&a, list)| list[a].operator)
            .collect()
    }

    /// The profile of a joint operator, if every operator is a candidate.
    #[must_use]
    pub fn profile_of(&self, operators: &[Operator]) -> Option<Vec<usize>> {
        if operators.len() != self.robots() {
            return None;
        }
        operators
            .iter()
            .zip(&self.candidates)
            .map(|(op, list)| list.iter().position(|c| c.operator == *op))
            .collect()
    }

    fn sharing(&self, profile: &[usize], target: SectorId) -> usize {
        profile
            .iter()
            .zip(&self.candidates)
            .filter(|(a, list)| list[**a].target == Some(target))
            .count()
    }

    /// The team cost I = −I_R + I_E + I_D (weighted) of a profile: Σ private − R × the
    /// number of distinct uncleaned goal sectors reached.
    #[must_use]
    pub fn team_cost(&self, profile: &[usize]) -> Real {
        let mut total = 0.0;
        let mut reached: Vec<SectorId> = Vec::with_capacity(profile.len());
        for (i, &a) in profile.iter().enumerate() {
            total += self.private[i][a];
            if let Some(t) = self.candidates[i][a].target {
                if !reached.contains(&t) {
                    reached.push(t);
                }
            }
        }
        total - self.reward * reached.len() as Real
    }

    /// Robot `robot`'s own cost in the individual game: private − R/k.
    #[must_use]
    pub fn robot_cost(&self, robot: usize, profile: &[usize]) -> Real {
        let c = &self.candidates[robot][profile[robot]];
        let share = c
            .target
            .map_or(0.0, |t| self.reward / self.sharing(profile, t) as Real);
        self.private[robot][profile[robot]] - share
    }

    /// Each robot's R_i, w and D at a profile.
    #[must_use]
    pub fn terms(&self, profile: &[usize]) -> Vec<StepTerms> {
        profile
            .iter()
            .enumerate()
            .map(|(i, &a)| {
                let c = &self.candidates[i][a];
                StepTerms {
                    reward: c
                        .target
                        .map_or(0.0, |t| self.reward / self.sharing(profile, t) as Real),
                    energy: c.terms.energy,
                    distance: c.terms.distance,
                }
            })
            .collect()
    }

    /// The step game of the given robots as a sweep-game shared-reward game (targets
    /// renumbered densely): the individual game; its social cost is the team cost.
    ///
    /// # Errors
    ///
    /// Whatever [`SharedRewardGame::new`] refuses (non-finite costs).
    pub fn shared_reward_game(&self, robots: &[usize]) -> Result<SharedRewardGame, Error> {
        let mut targets: Vec<SectorId> = robots
            .iter()
            .flat_map(|&i| self.candidates[i].iter().filter_map(|c| c.target))
            .collect();
        targets.sort_unstable();
        targets.dedup();
        let actions = robots
            .iter()
            .map(|&i| {
                self.candidates[i]
                    .iter()
                    .zip(&self.private[i])
                    .map(|(c, &p)| SharedRewardAction {
                        cost: p,
                        target: c.target.and_then(|t| targets.binary_search(&t).ok()),
                    })
                    .collect()
            })
            .collect();
        Ok(SharedRewardGame::new(actions, targets.len(), self.reward)?)
    }

    /// An exact team optimum, in polynomial time: robots are split into groups that
    /// compete for no common target, each group is solved as a min-cost assignment of
    /// robots to distinct targets (sweep-game's [`SharedRewardGame::team_optimum`]),
    /// and robots that can reach no target take their cheapest action.
    ///
    /// # Errors
    ///
    /// As [`StepModel::shared_reward_game`].
    pub fn team_optimum(&self) -> Result<Vec<usize>, Error> {
        let n = self.robots();
        // Union-find over robots that share a target.
        let mut parent: Vec<usize> = (0..n).collect();
        let mut owner: std::collections::HashMap<SectorId, usize> =
            std::collections::HashMap::new();
        for (i, list) in self.candidates.iter().enumerate() {
            for t in list.iter().filter_map(|c| c.target) {
                match owner.get(&t) {
                    Some(&j) => {
                        let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                        parent[a.max(b)] = a.min(b);
                    }
                    None => {
                        owner.insert(t, i);
                    }
                }
            }
        }
        let mut groups: Vec<Vec<usize>> = vec![Vec::new(); n];
        for i in 0..n {
            let r = root(&mut parent, i);
            groups[r].push(i);
        }
        let mut profile = vec![0; n];
        for group in groups.into_iter().filter(|g| !g.is_empty()) {
            let has_target = group
                .iter()
                .any(|&i| self.candidates[i].iter().any(|c| c.target.is_some()));
            if has_target {
                let game = self.shared_reward_game(&group)?;
                let best = game.team_optimum()?;
                for (&i, &a) in group.iter().zip(&best.profile) {
                    profile[i] = a;
                }
            } else {
                for &i in &group {
                    profile[i] = argmin(&self.private[i]);
                }
            }
        }
        Ok(profile)
    }
}

/// The representative of `i`'s set in a union-find forest (with path halving).
fn root(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// The index of the least value, the lowest on ties.
fn argmin(values: &[Real]) -> usize {
    let mut best = 0;
    for (i, v) in values.iter().enumerate() {
        if *v < values[best] {
            best = i;
        }
    }
    best
}

/// Checks `state` fits `world`: one entry per sector in its lists, every robot (and the
/// sector it came from) in the world.
pub(crate) fn check_state(world: &dyn Topology, state: &MissionState) -> Result<(), Error> {
    let sectors = world.sector_count();
    for len in [state.goal.len(), state.cleaned.len()] {
        if len != sectors {
            return Err(Error::SectorCountMismatch {
                expected: sectors,
                got: len,
            });
        }
    }
    for (robot, r) in state.robots.iter().enumerate() {
        let back_ok = r.came_from.is_none_or(|s| world.contains(s.into()));
        if !world.contains(r.node) || !back_ok {
            return Err(Error::RobotOutsideWorld {
                robot,
                node: r.node,
            });
        }
    }
    Ok(())
}

/// The door a robot at `node` stands in, if any.
#[must_use]
pub fn door_of(node: NodeId) -> Option<DoorId> {
    node.door()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cost::PaperCost;
    use sweep_core::{DoorAttributes, Neighbour, SectorAttributes};

    /// A corridor of three sectors 0 – 1 – 2 joined by links of weight 1, and one door
    /// between sector 2 and sector 3 (edges of weight 2).
    struct Line {
        lists: Vec<Vec<Neighbour>>,
    }

    impl Line {
        fn new() -> Self {
            let s = |i| NodeId::Sector(SectorId(i));
            let d = NodeId::Door(DoorId(0));
            let n = |node, weight| Neighbour { node, weight };
            Self {
                lists: vec![
                    vec![n(s(1), 1.0)],
                    vec![n(s(0), 1.0), n(s(2), 1.0)],
                    vec![n(s(1), 1.0), n(d, 2.0)],
                    vec![n(d, 2.0)],
                    vec![n(s(2), 2.0), n(s(3), 2.0)],
                ],
            }
        }
    }

    impl Topology for Line {
        fn sector_count(&self) -> usize {
            4
        }
        fn door_count(&self) -> usize {
            1
        }
        fn name(&self, _: NodeId) -> Option<&str> {
            None
        }
        fn sector(&self, _: SectorId) -> Option<SectorAttributes> {
            None
        }
        fn door(&self, _: DoorId) -> Option<DoorAttributes> {
            None
        }
        fn neighbours(&self, node: NodeId) -> &[Neighbour] {
            self.lists
                .get(node.dense_index(4))
                .map_or(&[], Vec::as_slice)
        }
        fn shortest_path_cost(&self, _: NodeId, _: NodeId) -> Option<Real> {
            None
        }
        fn shortest_path(&self, _: NodeId, _: NodeId) -> Option<Vec<NodeId>> {
            None
        }
    }

    #[test]
    fn admissible_sets_follow_the_preconditions() {
        let world = Line::new();
        let mut state = MissionState::new(4, &[SectorId(2), SectorId(3)], &[SectorId(2)], false);
        let ops = admissible(&world, &state, &state.robots[0]);
        assert_eq!(
            ops,
            vec![
                Operator::Clean(SectorId(2)),
                Operator::GoTo(SectorId(2), SectorId(1)),
                Operator::FindDoor(DoorId(0)),
                Operator::Wait
            ]
        );
        // In a door: traverse to either side, or wait.
        state.robots[0] = RobotNode {
            node: NodeId::Door(DoorId(0)),
            came_from: Some(SectorId(2)),
            active: true,
        };
        let ops = admissible(&world, &state, &state.robots[0]);
        assert_eq!(
            ops,
            vec![
                Operator::TraverseDoor(DoorId(0), SectorId(2)),
                Operator::TraverseDoor(DoorId(0), SectorId(3)),
                Operator::Wait
            ]
        );
        // A broken robot only waits.
        state.robots[0].active = false;
        assert_eq!(
            admissible(&world, &state, &state.robots[0]),
            vec![Operator::Wait]
        );
    }

    #[test]
    fn distances_and_terms() {
        let world = Line::new();
        let dist = distances_to_nearest(&world, [SectorId(3)].into_iter());
        assert_eq!(dist, vec![6.0, 5.0, 4.0, 0.0, 2.0]);
        assert_eq!(lightest_edge(&world), 1.0);
        let state = MissionState::new(4, &[SectorId(3)], &[SectorId(0)], false);
        let model = StepModel::build(&world, &state, &PaperCost::default()).unwrap();
        // Robot in 0: GoTo(0, 1) then Wait.
        assert_eq!(model.candidates[0].len(), 2);
        let go = &model.candidates[0][0];
        assert_eq!(go.operator, Operator::GoTo(SectorId(0), SectorId(1)));
        assert_eq!((go.terms.energy, go.terms.distance), (1.0, 5.0));
        // Defaults: 1 * 1 + 2 * 5 for the move; 2 * 6 + ε for waiting, ε = 0.5.
        assert_eq!(model.private[0], vec![11.0, 12.5]);
        assert_eq!(model.team_optimum().unwrap(), vec![0]);
        assert!(model.unreachable.is_empty());
    }

    #[test]
    fn states_that_do_not_fit_the_world_are_errors() {
        let world = Line::new();
        let mut state = MissionState::new(3, &[], &[SectorId(0)], false);
        assert!(matches!(
            StepModel::build(&world, &state, &PaperCost::default()),
            Err(Error::SectorCountMismatch { .. })
        ));
        state = MissionState::new(4, &[], &[SectorId(9)], false);
        assert!(matches!(
            StepModel::build(&world, &state, &PaperCost::default()),
            Err(Error::RobotOutsideWorld { robot: 0, .. })
        ));
    }
}
