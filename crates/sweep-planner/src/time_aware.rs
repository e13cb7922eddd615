//! The time-aware planner: the paper's step game over the admissible operators, with the
//! team's cost in expected seconds — an estimate of the makespan the joint action leads
//! to — instead of the paper's distance terms. `docs/planner.md` explains the cost.

use crate::candidates::{Candidates, Near};
use crate::error::Error;
use crate::model::{admissible, check_state, lightest_edge};
use crate::time_cost::TimeCost;
use crate::time_plan::{self, Legs, Start, beaten};
use crate::travel_memo::TravelMemo;
use serde::{Deserialize, Serialize};
use sweep_core::{Commitment, MissionState, NodeId, Operator, Planner, Real, SectorId, Topology};

/// One admissible operator of a robot in the time-aware step game.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedCandidate {
    /// The operator.
    pub operator: Operator,
    /// Its expected duration (in seconds; the idle time τ for Wait).
    pub time: Real,
    /// The dirty goal it cleans (index into [`TimeStep::goals`]), for `Clean`.
    pub cleans: Option<usize>,
    /// The travel time (in seconds) from where the operator ends to the first job of
    /// its robot's route in the plan (for a `Clean`, from the sector it cleans); 0 for a
    /// robot with an empty route, infinity when no path leads there.
    pub to_route: Real,
}

/// The time-aware step game of one planning step.
///
/// First the **plan**: from where every working robot is now (a planned robot free now,
/// a busy one when its operator is expected to end, at its destination), the dirty goals
/// are shared out greedily — largest cleaning time first, each to the robot that would
/// finish it soonest (free time + travel + cleaning time C) — which gives every robot a
/// route (its jobs in order; empty for a robot the plan needs nowhere). A planned robot
/// that stands in the dirty goal its last plan led it to ([`TimeAware`] remembers where
/// each robot was heading; a step built on its own has no such memory) — or, with
/// [`Claims::Standing`], any planned robot standing in a dirty goal — is given that goal
/// first, before the greedy shares the rest, and the local search leaves it there: a
/// greedy that starts afresh each step would otherwise give a room a robot has just
/// entered to another robot behind it when a larger room comes first in its order, and
/// the two can take turns at the door for hours (lab_f split into 60 m² parts:
/// docs/maps.md).
///
/// Then the **cost** of a joint action: each robot's finishing time F_i is its action's
/// time (a busy robot's: the time it is still committed; a `Clean(g)`: C(g); a Wait:
/// the idle time τ), then the travel from where the action leaves it to the first job of
/// its route, then the rest of its route; and
///
/// ```text
/// I = max_i F_i + η Σ_i F_i
/// ```
///
/// — committed work, the action's time and the remaining work, shared among the robots by
/// the plan. A robot's F_i depends on its own action only, and I grows with every F_i, so
/// the joint action of least cost is every robot's action of least F_i: the team optimum,
/// hence a pure Nash equilibrium of the team game. It steps along a shortest path toward
/// its first job (or cleans it); a robot with an empty route waits (any move costs more
/// than τ); two robots are never sent to the same sector.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeStep {
    /// The dirty goal sectors some working robot can reach.
    pub goals: Vec<SectorId>,
    /// `clean[g]`: the cleaning time of goal g (in seconds).
    pub clean: Vec<Real>,
    /// The robots planned this step (active ones), by index into the mission state.
    pub planned: Vec<usize>,
    /// `candidates[k]`: the operators of robot `planned[k]`, in [`admissible`] order.
    pub candidates: Vec<Vec<TimedCandidate>>,
    /// Each busy robot: the time it is still committed (in seconds) and the travel time
    /// from its operator's destination to the first job of its route (0 for an empty
    /// route).
    pub busy: Vec<(Real, Real)>,
    /// The idle time τ charged for a Wait.
    pub idle_time: Real,
    /// η.
    pub balance: Real,
    /// The plan: the jobs (goal indices) of every working robot in order, the planned
    /// robots first (as [`TimeStep::planned`]), then the busy ones (as
    /// [`TimeStep::busy`]).
    pub routes: Vec<Vec<usize>>,
    /// Per robot as in `routes`: the time from reaching its first job to finishing its
    /// route (its cleaning times and the travel between them; 0 for an empty route).
    tails: Vec<Real>,
}

/// An admissible operator of a planned robot, before the plan: its time, the goal it
/// cleans, and where it leaves the robot (the node, and the sector behind a door).
struct Choice {
    operator: Operator,
    time: Real,
    cleans: Option<usize>,
    node: NodeId,
    back: Option<SectorId>,
}

/// The admissible operators of robot `i` of `state`, in [`admissible`] order.
fn choices(
    world: &dyn Topology,
    state: &MissionState,
    i: usize,
    goals: &[SectorId],
    cost: &TimeCost,
    idle_time: Real,
) -> Vec<Choice> {
    let robot = &state.robots[i];
    admissible(world, state, robot)
        .into_iter()
        .map(|op| {
            let destination = op.destination(robot.node);
            let back = match (robot.node, destination) {
                (NodeId::Sector(s), NodeId::Door(_)) => Some(s),
                (NodeId::Door(_), NodeId::Door(_)) => robot.came_from,
                _ => None,
            };
            let cleans = match op {
                Operator::Clean(s) => goals.iter().position(|&g| g == s),
                _ => None,
            };
            Choice {
                operator: op,
                time: if op == Operator::Wait {
                    idle_time
                } else {
                    cost.operator_time(world, op, robot.node)
                },
                cleans,
                node: destination,
                back,
            }
        })
        .collect()
}

/// The dirty goals (in their order) that a path joins to one of `starts` at least.
fn reachable_goals(world: &dyn Topology, dirty: &[SectorId], starts: &[NodeId]) -> Vec<SectorId> {
    // p_min(goal, node), from the world's (cached) shortest paths.
    let path = |g: SectorId, node: NodeId| {
        world
            .shortest_path_cost(NodeId::Sector(g), node)
            .unwrap_or(Real::INFINITY)
    };
    let (nodes, sectors) = (world.node_count(), world.sector_count());
    let rows: Vec<Option<&[Real]>> = dirty
        .iter()
        .map(|&g| {
            world
                .shortest_path_row(NodeId::Sector(g))
                .filter(|row| row.len() == nodes)
        })
        .collect();
    // The first start's cost in every row, read in one pass with no branch on what is
    // read, so the reads (mostly cache misses, a row each) overlap.
    let first = starts
        .first()
        .filter(|&&n| world.contains(n))
        .map(|n| n.dense_index(sectors));
    let first_reaches: Vec<bool> = rows
        .iter()
        .map(|row| match (row, first) {
            (Some(row), Some(i)) => row.get(i).is_some_and(|c| c.is_finite()),
            _ => false,
        })
        .collect();
    // Which nodes are starts, so that a row the first start does not reach (a goal
    // behind closed doors, read at every start) is read front to back, not once per
    // start.
    let mut is_start = vec![false; nodes];
    for &n in starts.iter().filter(|&&n| world.contains(n)) {
        if let Some(s) = is_start.get_mut(n.dense_index(sectors)) {
            *s = true;
        }
    }
    dirty
        .iter()
        .zip(rows.iter().zip(first_reaches))
        .filter(|&(&g, (row, first_reaches))| {
            first_reaches
                || match row {
                    // the world's row from g, read once: the costs `path` looks up
                    Some(row) => reaches_a_start(row, &is_start),
                    None => starts.iter().any(|&n| path(g, n).is_finite()),
                }
        })
        .map(|(&g, _)| g)
        .collect()
}

/// Whether `row` (a cost per dense node index) has a finite cost at a node marked in
/// `is_start`: read in blocks with no branch inside one, so that the reads stream.
fn reaches_a_start(row: &[Real], is_start: &[bool]) -> bool {
    const BLOCK: usize = 64;
    row.chunks(BLOCK)
        .zip(is_start.chunks(BLOCK))
        .any(|(costs, marks)| {
            costs
                .iter()
                .zip(marks)
                .fold(false, |any, (c, &m)| any | (m & c.is_finite()))
        })
}

impl TimeStep {
    /// Builds the step game of `state` in `world`, with what the busy robots do in
    /// `commitments` (indexed like `state.robots`; missing entries count as `None`).
    ///
    /// # Errors
    ///
    /// [`Error::SectorCountMismatch`] or [`Error::RobotOutsideWorld`] for a state that
    /// does not fit the world.
    ///
    /// # Complexity
    ///
    /// Look-ups of the world's shortest path costs ([`Topology::shortest_path_cost`];
    /// sweep-world and sweep-map cache a row per source, so from each goal) only where
    /// the plan needs them: at most G × N for the greedy plan and O(Σ k_i) for the
    /// actions, for N working robots and G goals; the local search's moves are priced
    /// by their insertion and removal deltas, O(Σ_r L_r) look-ups per job of the latest
    /// robot tried, for routes of L_r jobs, fewer where bounds rule a robot out.
    ///
    /// Above [`Candidates::default`]'s size the plan is narrowed, as
    /// [`TimeStep::build_narrowed`] says.
    pub fn build(
        world: &dyn Topology,
        state: &MissionState,
        commitments: &[Option<Commitment>],
        cost: &TimeCost,
    ) -> Result<Self, Error> {
        Self::build_narrowed(world, state, commitments, cost, &Candidates::default())
    }

    /// [`TimeStep::build`], with the plan narrowed to `candidates` when its size is
    /// above theirs ([`Candidates`]): each goal tried by about k + s robots, not N.
    ///
    /// # Errors
    ///
    /// As [`TimeStep::build`].
    ///
    /// # Complexity
    ///
    /// Narrowed, the greedy looks up O(G (k + s)) travel times instead of up to G × N,
    /// for k = [`Candidates::nearest`] and s = [`Candidates::soonest`] (every robot's
    /// for a goal none of them reaches), after O((N + G) log(N + G)) to find the
    /// nearest places; the local search tries a job in about k + s routes, not N − 1.
    pub fn build_narrowed(
        world: &dyn Topology,
        state: &MissionState,
        commitments: &[Option<Commitment>],
        cost: &TimeCost,
        candidates: &Candidates,
    ) -> Result<Self, Error> {
        Self::build_with(
            world,
            state,
            commitments,
            cost,
            candidates,
            None,
            (Claims::Heading, &[]),
        )
    }

    /// [`TimeStep::build_narrowed`], with the travel times kept in `memo` from earlier
    /// steps, and the robots standing in a dirty goal given it first as `claims` says
    /// (`heading[i]`: the goal robot i's last plan led it to).
    fn build_with(
        world: &dyn Topology,
        state: &MissionState,
        commitments: &[Option<Commitment>],
        cost: &TimeCost,
        candidates: &Candidates,
        memo: Option<&mut TravelMemo>,
        (claims, heading): (Claims, &[Option<SectorId>]),
    ) -> Result<Self, Error> {
        check_state(world, state)?;
        let dirty: Vec<SectorId> = state.uncleaned_goals().collect();
        let planned: Vec<usize> = (0..state.robots.len())
            .filter(|&i| state.robots[i].active)
            .collect();
        let busy_robots: Vec<(usize, Commitment)> = (0..state.robots.len())
            .filter(|&i| !state.robots[i].active)
            .filter_map(|i| commitments.get(i).copied().flatten().map(|c| (i, c)))
            .collect();
        // Goals some working robot can reach (from where it is, or will be).
        let mut starts: Vec<NodeId> = Vec::new();
        for &i in &planned {
            let r = &state.robots[i];
            starts.push(r.node);
            starts.extend(r.came_from.map(NodeId::Sector));
        }
        starts.extend(busy_robots.iter().map(|&(i, _)| state.robots[i].node));
        let goals = reachable_goals(world, &dirty, &starts);
        let clean: Vec<Real> = goals
            .iter()
            .map(|&g| cost.clean_time(world, g).unwrap_or(0.0))
            .collect();
        // a world that lends its shortest-path rows needs no copies of them
        let lent = goals
            .first()
            .is_some_and(|&g| world.shortest_path_row(NodeId::Sector(g)).is_some());
        let memo = memo.map(|m| {
            m.prepare(world, cost.travel_speed, if lent { &[] } else { &goals });
            &*m
        });
        let legs = Legs::new(world, cost, &goals, memo);
        let idle_time = cost.idle_time(lightest_edge(world));
        let choices: Vec<Vec<Choice>> = planned
            .iter()
            .map(|&i| choices(world, state, i, &goals, cost, idle_time))
            .collect();
        // A planned robot starts where its Wait leaves it (Wait is always its last
        // candidate), a busy one where its operator ends, when it is expected to end.
        // A planned robot standing in the dirty goal it was heading for claims it.
        let mut route_starts: Vec<Start> = choices
            .iter()
            .zip(&planned)
            .map(|(list, &i)| {
                let (node, back) = list
                    .last()
                    .map_or((NodeId::Sector(SectorId(0)), None), |c| (c.node, c.back));
                let claim = match (state.robots[i].node, heading.get(i).copied().flatten()) {
                    // the goals are in sector order (`uncleaned_goals`, filtered)
                    (NodeId::Sector(s), h) if claims == Claims::Standing || h == Some(s) => {
                        goals.binary_search(&s).ok()
                    }
                    _ => None,
                };
                Start {
                    free: 0.0,
                    node,
                    back,
                    claim,
                }
            })
            .collect();
        route_starts.extend(busy_robots.iter().map(|(i, c)| Start {
            free: cost.remaining(world, c),
            node: state.robots[*i].node,
            back: None,
            claim: None,
        }));
        let near = candidates
            .narrows(route_starts.len(), goals.len())
            .then(|| Near::new(world, &goals, &route_starts, candidates));
        let routes = time_plan::plan(&legs, &clean, &route_starts, near.as_ref());
        let tails = time_plan::tails(&legs, &clean, &routes);
        // The travel from where each action (or busy robot) ends to its route's first job.
        let to_route = |r: usize, node: NodeId, back: Option<SectorId>, cleans: Option<usize>| {
            routes[r].first().map_or(0.0, |&j| match cleans {
                Some(g) => legs.between(g, j),
                None => legs.leaving_node(node, back, j),
            })
        };
        let candidates = choices
            .into_iter()
            .enumerate()
            .map(|(k, list)| {
                list.into_iter()
                    .map(|c| TimedCandidate {
                        operator: c.operator,
                        time: c.time,
                        cleans: c.cleans,
                        to_route: to_route(k, c.node, c.back, c.cleans),
                    })
                    .collect()
            })
            .collect();
        let busy = route_starts[planned.len()..]
            .iter()
            .enumerate()
            .map(|(b, s)| (s.free, to_route(planned.len() + b, s.node, None, None)))
            .collect();
        Ok(Self {
            goals,
            clean,
            planned,
            candidates,
            busy,
            idle_time,
            balance: cost.balance,
            routes,
            tails,
        })
    }

    /// Planned robot k's finishing time if it takes action `a`.
    fn finish(&self, k: usize, a: usize) -> Real {
        let c = &self.candidates[k][a];
        match (c.cleans, self.routes[k].first()) {
            (Some(g), Some(&j)) if g == j => c.time + self.tails[k] - self.clean[j],
            (_, Some(_)) => c.time + c.to_route + self.tails[k],
            (_, None) => c.time,
        }
    }

    /// The number of actions of each planned robot.
    #[must_use]
    pub fn action_counts(&self) -> Vec<usize> {
        self.candidates.iter().map(Vec::len).collect()
    }

    /// The team cost I of a profile (one action index per planned robot; see the type's
    /// docs).
    ///
    /// # Panics
    ///
    /// If the profile is shorter than the planned robots or names an action a robot does
    /// not have (a programmer error).
    #[must_use]
    #[track_caller]
    pub fn cost(&self, profile: &[usize]) -> Real {
        let (makespan, sum) = self.finishing(profile);
        makespan + self.balance * sum
    }

    /// The plan's makespan estimate under a profile: max_i F_i, the latest working
    /// robot's finishing time (in seconds from now; see the type's docs).
    ///
    /// # Panics
    ///
    /// As [`TimeStep::cost`].
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_core::MissionState;
    /// use sweep_planner::{TimeCost, TimeStep};
    /// use sweep_world::World;
    ///
    /// let office = World::paper_office();
    /// let state = MissionState::new(12, office.goals(), office.starts(), false);
    /// let step = TimeStep::build(&office, &state, &[], &TimeCost::default())?;
    /// let profile = step.solve();
    /// let makespan = step.makespan(&profile);
    /// assert!(makespan > 0.0 && makespan < step.cost(&profile));
    /// # Ok::<(), sweep_planner::Error>(())
    /// ```
    #[must_use]
    #[track_caller]
    pub fn makespan(&self, profile: &[usize]) -> Real {
        self.finishing(profile).0
    }

    /// The latest finishing time and the sum of all, under `profile`.
    #[track_caller]
    fn finishing(&self, profile: &[usize]) -> (Real, Real) {
        let planned = (0..self.candidates.len()).map(|k| self.finish(k, profile[k]));
        let busy = self
            .busy
            .iter()
            .enumerate()
            .map(|(b, &(remaining, to_route))| {
                let r = self.candidates.len() + b;
                self.routes[r]
                    .first()
                    .map_or(remaining, |_| remaining + to_route + self.tails[r])
            });
        let (mut makespan, mut sum) = (0.0, 0.0);
        for f in planned.chain(busy) {
            makespan = Real::max(makespan, f);
            sum += f;
        }
        (makespan, sum)
    }

    /// The joint action of least cost: each planned robot's action of least finishing
    /// time (ties: the first, in [`admissible`] order) — exactly the team optimum, as
    /// the type's docs say.
    ///
    /// # Complexity
    ///
    /// O(Σ k_i).
    #[must_use]
    pub fn solve(&self) -> Vec<usize> {
        (0..self.candidates.len())
            .map(|k| {
                let mut best = (Real::INFINITY, 0);
                for a in 0..self.candidates[k].len() {
                    let f = self.finish(k, a);
                    if f < beaten(best.0) {
                        best = (f, a);
                    }
                }
                best.1
            })
            .collect()
    }

    /// The operators of a profile, one per robot of the mission state (Wait for robots
    /// not planned).
    #[must_use]
    pub fn operators(&self, profile: &[usize], robots: usize) -> Vec<Operator> {
        let mut ops = vec![Operator::Wait; robots];
        for (k, &i) in self.planned.iter().enumerate() {
            if let (Some(slot), Some(c)) = (
                ops.get_mut(i),
                profile.get(k).and_then(|&a| self.candidates[k].get(a)),
            ) {
                *slot = c.operator;
            }
        }
        ops
    }
}

/// The time-aware one-step planner: every step, the [`TimeStep`] game of the robots to
/// plan, given what the busy ones are committed to, and its team optimum. A robot waits
/// only when the plan leaves it no dirty goal it can reach.
///
/// # Examples
///
/// ```
/// use sweep_core::{MissionState, Planner};
/// use sweep_planner::TimeAware;
/// use sweep_world::World;
///
/// let office = World::paper_office();
/// let state = MissionState::new(12, office.goals(), office.starts(), false);
/// let ops = TimeAware::default().plan(&office, &state)?;
/// // Twelve dirty sectors, three robots: nobody waits. The plan shares the rooms out;
/// // here the robots in S4 and S9 head for S3 and S10 first, S2's cleans S2.
/// let names: Vec<String> = ops.iter().map(|o| o.notation(&office).to_string()).collect();
/// assert_eq!(names, ["FD(D3,4)", "FD(D9,10)", "CL(S2)"]);
/// # Ok::<(), sweep_planner::Error>(())
/// ```
///
/// The planner remembers, for every robot it planned, the first goal of its route —
/// where it was heading — and a robot found standing in that goal, still dirty, is given
/// it first ([`TimeStep`]'s plan); [`TimeAware::forget_headings`] clears that memory for
/// states of another mission.
///
/// The planner keeps the travel times it looked up from step to step while the world's
/// graph (its neighbour lists and weights) and the travel speed stay the same, up to
/// 2^22 of them (32 MiB); a change of either drops them. Two planners are equal when
/// their costs and candidates are: the kept travel times change no plan (the headings
/// do, and are not compared).
///
/// Above a size, working robots × goals > [`Candidates::exact_pairs`] (250,000 by
/// default), the plan tries each goal only with nearby robots and the few free soonest
/// ([`Candidates`]); at or below it, exactly as above.
#[derive(Debug, Clone)]
pub struct TimeAware {
    /// The rates and weights.
    pub cost: TimeCost,
    /// When and how widely the plan is narrowed at building scale.
    pub candidates: Candidates,
    /// Which robots standing in a dirty goal are given it first.
    pub claims: Claims,
    /// Travel times kept between steps.
    memo: TravelMemo,
    /// Per robot: the goal its route led to when it was last planned.
    heading: Vec<Option<SectorId>>,
}

impl PartialEq for TimeAware {
    fn eq(&self, other: &Self) -> bool {
        self.cost == other.cost
            && self.candidates == other.candidates
            && self.claims == other.claims
    }
}

/// Which planned robots standing in a dirty goal the time-aware plan gives that goal
/// first, before the greedy shares out the rest (see [`TimeStep`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Claims {
    /// A robot that reached the goal its last plan led it to (the default): it cleans
    /// the room it came for, where a plan made afresh may give the room to a robot
    /// behind it and send it on.
    #[default]
    Heading,
    /// Any robot standing in a dirty goal, whether it came for it or passes through:
    /// the office's makespan 6 % lower over seeds 0–39, but more sectors below 95 %
    /// and more idle time (docs/experiments.md).
    Standing,
}

impl Default for TimeAware {
    fn default() -> Self {
        Self::new(TimeCost::default())
    }
}

impl TimeAware {
    /// The planner with `cost`.
    #[must_use]
    pub fn new(cost: TimeCost) -> Self {
        Self {
            cost,
            candidates: Candidates::default(),
            claims: Claims::default(),
            memo: TravelMemo::default(),
            heading: Vec::new(),
        }
    }

    /// Forgets the goal each robot was heading for (see the type's docs): for a planner
    /// that goes on with states of another mission, or with states that do not follow
    /// each other.
    pub fn forget_headings(&mut self) {
        self.heading.clear();
    }

    /// The planner with `cost`, narrowed to `candidates` at their size.
    #[must_use]
    pub fn with_candidates(cost: TimeCost, candidates: Candidates) -> Self {
        Self {
            candidates,
            ..Self::new(cost)
        }
    }
}

impl Planner for TimeAware {
    type Error = Error;

    fn name(&self) -> &'static str {
        "time-aware one-step"
    }

    fn plan(&mut self, world: &dyn Topology, state: &MissionState) -> Result<Vec<Operator>, Error> {
        self.plan_committed(world, state, &[])
    }

    fn plan_committed(
        &mut self,
        world: &dyn Topology,
        state: &MissionState,
        commitments: &[Option<Commitment>],
    ) -> Result<Vec<Operator>, Error> {
        self.cost.validate()?;
        let (cost, candidates, memo) = (&self.cost, &self.candidates, Some(&mut self.memo));
        let claims = (self.claims, &self.heading[..]);
        let step = TimeStep::build_with(world, state, commitments, cost, candidates, memo, claims)?;
        let profile = step.solve();
        self.heading.resize(state.robots.len(), None);
        for (k, &i) in step.planned.iter().enumerate() {
            self.heading[i] = step.routes[k].first().map(|&j| step.goals[j]);
        }
        Ok(step.operators(&profile, state.robots.len()))
    }
}

#[cfg(test)]
mod tests {
    use super::{reachable_goals, reaches_a_start};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use sweep_core::{DoorId, DoorState, NodeId, Real, SectorId, Topology};
    use sweep_world::OfficeGenerator;

    /// The blocked read of a row says what a scan of the marked nodes says, at every
    /// length (blocks cut short) and with marks on finite and infinite costs alike.
    #[test]
    fn blocked_read_agrees_with_a_scan_of_the_marks() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (mut reached, mut missed) = (0, 0);
        for _ in 0..2_000 {
            let n = rng.random_range(0..300);
            let finite = rng.random_range(0.0..1.0);
            let marked = rng.random_range(0.0..0.1);
            let row: Vec<Real> = (0..n)
                .map(|_| {
                    if rng.random_bool(finite) {
                        rng.random_range(0.0..100.0)
                    } else {
                        Real::INFINITY
                    }
                })
                .collect();
            let marks: Vec<bool> = (0..n).map(|_| rng.random_bool(marked)).collect();
            let want = row.iter().zip(&marks).any(|(c, &m)| m && c.is_finite());
            assert_eq!(reaches_a_start(&row, &marks), want);
            if want {
                reached += 1;
            } else {
                missed += 1;
            }
        }
        assert!(
            reached > 200 && missed > 200,
            "{reached} reached, {missed} missed"
        );
    }

    /// With doors closed (some goals cut off from some starts), the goals kept are those
    /// a path joins to at least one start, by the world's own path costs.
    #[test]
    fn reachable_goals_are_those_some_start_reaches() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut world = OfficeGenerator::new(60, 2).generate().unwrap();
        for d in 0..world.door_count() {
            if rng.random_bool(0.4) {
                world
                    .set_door_state(DoorId(d as u32), DoorState::Closed)
                    .unwrap();
            }
        }
        let dirty: Vec<SectorId> = world.sector_ids().collect();
        let (mut kept, mut cut_off) = (0, 0);
        for _ in 0..50 {
            let starts: Vec<NodeId> = (0..rng.random_range(1..6))
                .map(|_| match rng.random_range(0..4) {
                    0 => NodeId::Door(DoorId(rng.random_range(0..world.door_count()) as u32)),
                    _ => NodeId::Sector(SectorId(rng.random_range(0..60))),
                })
                .collect();
            let want: Vec<SectorId> = dirty
                .iter()
                .copied()
                .filter(|&g| {
                    starts.iter().any(|&n| {
                        world
                            .shortest_path_cost(NodeId::Sector(g), n)
                            .is_some_and(Real::is_finite)
                    })
                })
                .collect();
            let got = reachable_goals(&world, &dirty, &starts);
            assert_eq!(got, want);
            kept += got.len();
            cut_off += dirty.len() - got.len();
        }
        assert!(
            kept > 100 && cut_off > 100,
            "{kept} kept, {cut_off} cut off"
        );
    }
}
