//! The time-aware planner: the paper's step game over the admissible operators, with the
//! team's cost in expected seconds — an estimate of the makespan the joint action leads
//! to — instead of the paper's distance terms. `docs/planner.md` explains the cost.

use crate::error::Error;
use crate::model::{admissible, check_state, lightest_edge};
use crate::time_cost::TimeCost;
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
    /// The row of [`TimeStep::travel_times`] from where the operator ends.
    pub row: usize,
}

/// The time-aware step game of one planning step.
///
/// First the **plan**: from where every working robot is now (a planned robot free now,
/// a busy one when its operator is expected to end, at its destination), the dirty goals
/// are shared out greedily — largest cleaning time first, each to the robot that would
/// finish it soonest (free time + travel + cleaning time C) — which gives every robot a
/// route (its jobs in order; empty for a robot the plan needs nowhere).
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
    /// Rows of travel times to every goal (in seconds; infinity when unreachable), one
    /// after another: row g from goal g, then the candidates' and the busy robots' rows.
    travel: Vec<Real>,
    /// The robots planned this step (active ones), by index into the mission state.
    pub planned: Vec<usize>,
    /// `candidates[k]`: the operators of robot `planned[k]`, in [`admissible`] order.
    pub candidates: Vec<Vec<TimedCandidate>>,
    /// Each busy robot: the time it is still committed (in seconds) and the row of
    /// [`TimeStep::travel_times`] from its operator's destination.
    pub busy: Vec<(Real, usize)>,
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
    /// O((G + Σ k_i + busy) × G) look-ups of the world's shortest path costs
    /// ([`Topology::shortest_path_cost`]; sweep-world and sweep-map cache a row per
    /// source, so from each goal).
    pub fn build(
        world: &dyn Topology,
        state: &MissionState,
        commitments: &[Option<Commitment>],
        cost: &TimeCost,
    ) -> Result<Self, Error> {
        check_state(world, state)?;
        let dirty: Vec<SectorId> = state.uncleaned_goals().collect();
        // p_min(goal, node), from the world's (cached) shortest paths.
        let path = |g: SectorId, node: NodeId| {
            world
                .shortest_path_cost(NodeId::Sector(g), node)
                .unwrap_or(Real::INFINITY)
        };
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
        let live: Vec<usize> = (0..dirty.len())
            .filter(|&g| starts.iter().any(|&n| path(dirty[g], n).is_finite()))
            .collect();
        let goals: Vec<SectorId> = live.iter().map(|&g| dirty[g]).collect();
        let clean: Vec<Real> = goals
            .iter()
            .map(|&g| cost.clean_time(world, g).unwrap_or(0.0))
            .collect();
        // Travel times to every live goal from `node`; from a door no path leaves (it was
        // found closed), from the sector behind it. Not the quicker of the two: a robot
        // in a door is in neither sector, and counting it in both would let waiting
        // there look better than stepping through.
        let mut travel: Vec<Real> = Vec::new();
        let mut add_row = |node: NodeId, back: Option<SectorId>| -> usize {
            let row = travel.len() / goals.len().max(1);
            travel.extend(goals.iter().map(|&g| {
                let mut best = path(g, node);
                if let (NodeId::Door(_), Some(b), false) = (node, back, best.is_finite()) {
                    best = path(g, NodeId::Sector(b));
                }
                cost.travel_time(best)
            }));
            row
        };
        for &g in &goals {
            add_row(NodeId::Sector(g), None);
        }
        let idle_time = cost.idle_time(lightest_edge(world));
        let candidates = planned
            .iter()
            .map(|&i| {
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
                        TimedCandidate {
                            operator: op,
                            time: if op == Operator::Wait {
                                idle_time
                            } else {
                                cost.operator_time(world, op, robot.node)
                            },
                            cleans,
                            row: add_row(destination, back),
                        }
                    })
                    .collect()
            })
            .collect();
        let busy = busy_robots
            .iter()
            .map(|(i, c)| {
                (
                    cost.remaining(world, c),
                    add_row(state.robots[*i].node, None),
                )
            })
            .collect();
        let mut step = Self {
            goals,
            clean,
            travel,
            planned,
            candidates,
            busy,
            idle_time,
            balance: cost.balance,
            routes: Vec::new(),
            tails: Vec::new(),
        };
        step.plan();
        Ok(step)
    }

    /// The greedy plan from where the robots are now (see the type's docs).
    fn plan(&mut self) {
        let goals = self.goals.len();
        let mut order: Vec<usize> = (0..goals).collect();
        order.sort_by(|&a, &b| self.clean[b].total_cmp(&self.clean[a]).then(a.cmp(&b)));
        // Free time and travel row of every working robot; a planned robot is where its
        // Wait leaves it (Wait is always its last candidate).
        let start: Vec<(Real, usize)> = self
            .candidates
            .iter()
            .map(|list| (0.0, list.last().map_or(0, |c| c.row)))
            .chain(self.busy.iter().copied())
            .collect();
        // Largest job first, each to the robot that would finish it soonest after the
        // jobs it already has.
        let goals = self.goals.len();
        let mut routes: Vec<Vec<usize>> = vec![Vec::new(); start.len()];
        let mut free: Vec<(Real, usize)> = start.clone();
        for &g in &order {
            let mut best: Option<(Real, usize)> = None;
            for (r, &(f, row)) in free.iter().enumerate() {
                let t = f + self.travel[row * goals + g];
                // a later robot must be better by more than rounding
                let better = best.is_none_or(|(b, _)| t < b - TIE * b.abs().min(1e12));
                if t.is_finite() && better {
                    best = Some((t, r));
                }
            }
            if let Some((t, r)) = best {
                routes[r].push(g);
                free[r] = (t + self.clean[g], g);
            }
        }
        self.improve(&start, &mut routes);
        self.tails = routes
            .iter()
            .map(|route| {
                // from the first job's own row: no travel to it
                route
                    .first()
                    .map_or(0.0, |&j| self.route_finish((0.0, j), route))
            })
            .collect();
        self.routes = routes;
    }

    /// When a robot free at `start.0` with travel row `start.1` finishes `route`.
    fn route_finish(&self, start: (Real, usize), route: &[usize]) -> Real {
        let goals = self.goals.len();
        let (mut t, mut row) = start;
        for &g in route {
            t += self.travel[row * goals + g] + self.clean[g];
            row = g;
        }
        t
    }

    /// Local search on the plan: moves a job of the latest robot into another robot's
    /// route (anywhere in it) while that makes the latest finish sooner; at most 64 moves.
    fn improve(&self, start: &[(Real, usize)], routes: &mut [Vec<usize>]) {
        let mut finish: Vec<Real> = (0..routes.len())
            .map(|r| self.route_finish(start[r], &routes[r]))
            .collect();
        for _ in 0..64 {
            let Some((crit, &latest)) = finish
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)))
            else {
                return;
            };
            // (resulting latest of the two, crit's job position, robot, insertion point)
            let mut best: Option<(Real, usize, usize, usize)> = None;
            let mut trial = Vec::new();
            for p in 0..routes[crit].len() {
                let job = routes[crit][p];
                trial.clone_from(&routes[crit]);
                trial.remove(p);
                let crit_after = self.route_finish(start[crit], &trial);
                for r in (0..routes.len()).filter(|&r| r != crit) {
                    for q in 0..=routes[r].len() {
                        let mut other = routes[r].clone();
                        other.insert(q, job);
                        let r_after = self.route_finish(start[r], &other);
                        let worst = crit_after.max(r_after);
                        if worst < latest - TIE * latest.abs().min(1e12)
                            && best.is_none_or(|(b, ..)| worst < b - TIE * b.abs().min(1e12))
                        {
                            best = Some((worst, p, r, q));
                        }
                    }
                }
            }
            let Some((_, p, r, q)) = best else { return };
            let job = routes[crit].remove(p);
            routes[r].insert(q, job);
            finish[crit] = self.route_finish(start[crit], &routes[crit]);
            finish[r] = self.route_finish(start[r], &routes[r]);
        }
    }

    /// Planned robot k's finishing time if it takes action `a`.
    fn finish(&self, k: usize, a: usize) -> Real {
        let c = &self.candidates[k][a];
        let goals = self.goals.len();
        match (c.cleans, self.routes[k].first()) {
            (Some(g), Some(&j)) if g == j => c.time + self.tails[k] - self.clean[j],
            (Some(g), Some(&j)) => c.time + self.travel[g * goals + j] + self.tails[k],
            (None, Some(&j)) => c.time + self.travel[c.row * goals + j] + self.tails[k],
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
        let goals = self.goals.len();
        let planned = (0..self.candidates.len()).map(|k| self.finish(k, profile[k]));
        let busy = self.busy.iter().enumerate().map(|(b, &(remaining, row))| {
            let r = self.candidates.len() + b;
            self.routes[r].first().map_or(remaining, |&j| {
                remaining + self.travel[row * goals + j] + self.tails[r]
            })
        });
        let (mut makespan, mut sum) = (0.0, 0.0);
        for f in planned.chain(busy) {
            makespan = Real::max(makespan, f);
            sum += f;
        }
        makespan + self.balance * sum
    }

    /// The travel times to every goal (in seconds) of a row: row g from goal g, the
    /// others as [`TimedCandidate::row`] and [`TimeStep::busy`] name them.
    ///
    /// # Panics
    ///
    /// For a row the step does not have (a programmer error).
    #[must_use]
    #[track_caller]
    pub fn travel_times(&self, row: usize) -> &[Real] {
        let g = self.goals.len();
        &self.travel[row * g..(row + 1) * g]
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
                    if f < best.0 - TIE * best.0.abs().min(1e12) {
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

/// The relative margin by which a choice must beat an earlier one (ties go to the
/// first): far above rounding, far below any real difference in seconds.
const TIE: Real = 1e-9;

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
#[derive(Debug, Clone, PartialEq)]
pub struct TimeAware {
    /// The rates and weights.
    pub cost: TimeCost,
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
        Self { cost }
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
        let step = TimeStep::build(world, state, commitments, &self.cost)?;
        let profile = step.solve();
        Ok(step.operators(&profile, state.robots.len()))
    }
}
