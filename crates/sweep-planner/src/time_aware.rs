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
/// A joint action leaves every working robot free at some time, somewhere: a busy robot
/// when its operator is expected to end, at its destination; a planned robot when its
/// operator ends (a `Clean(g)` takes g's cleaning time C(g) and takes g off the list;
/// a Wait takes the idle time τ), where it leads. The dirty goals left are then shared
/// out by a greedy completion — largest cleaning time first, each to the robot that
/// would finish it soonest (its free time + travel + C) — and the team cost of the joint
/// action is the makespan of that completion plus a small weight η on the sum of the
/// robots' finishing times:
///
/// ```text
/// I = max_i F_i + η Σ_i F_i     (F_i: robot i's finishing time in the completion)
/// ```
///
/// so the team balances committed work, the step's times and the work left. The sum
/// breaks the ties the maximum leaves: a robot off the critical path still steps toward
/// its work (waiting costs it τ), and one the completion gives no work waits (any move
/// costs more than τ).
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
    /// The goals by decreasing cleaning time (ties: by index).
    order: Vec<usize>,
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
        let mut order: Vec<usize> = (0..goals.len()).collect();
        order.sort_by(|&a, &b| clean[b].total_cmp(&clean[a]).then(a.cmp(&b)));
        Ok(Self {
            goals,
            clean,
            travel,
            planned,
            candidates,
            busy,
            idle_time,
            balance: cost.balance,
            order,
        })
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
        self.cost_with(profile, &mut Scratch::default())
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

    /// [`TimeStep::cost`] with scratch space.
    fn cost_with(&self, profile: &[usize], scratch: &mut Scratch) -> Real {
        let Scratch { done, free, at } = scratch;
        let goals = self.goals.len();
        done.clear();
        done.resize(goals, false);
        free.clear();
        at.clear();
        // Where (the row of travel times) and when every working robot is free after
        // the joint action.
        for (k, list) in self.candidates.iter().enumerate() {
            let c = &list[profile[k]];
            if let Some(g) = c.cleans {
                // a second robot cleaning the same sector does it all again
                free.push(if done[g] {
                    c.time + self.idle_time
                } else {
                    c.time
                });
                done[g] = true;
                at.push(g);
            } else {
                free.push(c.time);
                at.push(c.row);
            }
        }
        for &(remaining, row) in &self.busy {
            free.push(remaining);
            at.push(row);
        }
        if free.is_empty() {
            return 0.0;
        }
        // The greedy completion: largest job first, to whoever finishes it soonest.
        for &g in &self.order {
            if done[g] {
                continue;
            }
            let mut best = Real::INFINITY;
            let mut who = usize::MAX;
            for (r, (&f, &row)) in free.iter().zip(at.iter()).enumerate() {
                let t = f + self.travel[row * goals + g];
                if t < best {
                    best = t;
                    who = r;
                }
            }
            if who != usize::MAX {
                free[who] = best + self.clean[g];
                at[who] = g;
            }
        }
        let makespan = free.iter().copied().fold(0.0, Real::max);
        let sum: Real = free.iter().sum();
        makespan + self.balance * sum
    }

    /// The least-cost profile: every profile in lexicographic order when there are at
    /// most `exhaustive_limit` of them (the first least wins ties), else sequential
    /// best-response dynamics from a greedy start, at most `max_rounds` rounds. Either is a
    /// pure Nash equilibrium of the step game (its players share the cost I); the first
    /// is its team optimum.
    ///
    /// # Complexity
    ///
    /// O(Π k_i × N G) exhaustive; O(rounds × Σ k_i × N G) by best responses.
    #[must_use]
    pub fn solve(&self, exhaustive_limit: usize, max_rounds: usize) -> Vec<usize> {
        let counts = self.action_counts();
        let mut taken = Scratch::default();
        let total = counts
            .iter()
            .try_fold(1usize, |acc, &k| acc.checked_mul(k.max(1)));
        if total.is_some_and(|t| t <= exhaustive_limit) {
            let mut profile = vec![0; counts.len()];
            let mut best = (self.cost_with(&profile, &mut taken), profile.clone());
            while next_profile(&mut profile, &counts) {
                let c = self.cost_with(&profile, &mut taken);
                if c < best.0 {
                    best = (c, profile.clone());
                }
            }
            return best.1;
        }
        // Start with everyone waiting (Wait is last), then each robot in turn takes its
        // first improving action, round after round.
        let mut profile: Vec<usize> = counts.iter().map(|&k| k.saturating_sub(1)).collect();
        let mut current = self.cost_with(&profile, &mut taken);
        for _ in 0..max_rounds {
            let mut improved = false;
            for k in 0..counts.len() {
                let mine = profile[k];
                for a in 0..counts[k] {
                    if a == mine {
                        continue;
                    }
                    profile[k] = a;
                    let c = self.cost_with(&profile, &mut taken);
                    if c < current {
                        current = c;
                        improved = true;
                        break;
                    }
                    profile[k] = mine;
                }
            }
            if !improved {
                break;
            }
        }
        profile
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

/// Reused buffers of [`TimeStep::cost`].
#[derive(Debug, Default)]
struct Scratch {
    done: Vec<bool>,
    free: Vec<Real>,
    at: Vec<usize>,
}

/// Advances `profile` to the next in lexicographic order (last robot fastest); `false`
/// after the last.
fn next_profile(profile: &mut [usize], counts: &[usize]) -> bool {
    for k in (0..profile.len()).rev() {
        profile[k] += 1;
        if profile[k] < counts[k] {
            return true;
        }
        profile[k] = 0;
    }
    false
}

/// The time-aware one-step planner: every step, the [`TimeStep`] game of the robots to
/// plan, given what the busy ones are committed to, and its team optimum (or, for teams
/// whose joint actions exceed [`TimeAware::exhaustive_limit`], a pure equilibrium found by
/// best responses). A robot waits only when no dirty goal it can reach is left to it.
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
/// // Twelve dirty sectors, three robots: nobody waits. The robot in S9 leaves it for
/// // S10, the biggest job (the most cluttered room); the others clean their own.
/// let names: Vec<String> = ops.iter().map(|o| o.notation(&office).to_string()).collect();
/// assert_eq!(names, ["CL(S4)", "FD(D9,10)", "CL(S2)"]);
/// # Ok::<(), sweep_planner::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TimeAware {
    /// The rates and weights.
    pub cost: TimeCost,
    /// The most joint actions enumerated exactly (default 100,000).
    pub exhaustive_limit: usize,
    /// The most rounds of best responses past that (default 64).
    pub max_rounds: usize,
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
            exhaustive_limit: 100_000,
            max_rounds: 64,
        }
    }
}

impl Planner for TimeAware {
    type Error = Error;

    fn name(&self) -> String {
        "time-aware one-step".to_owned()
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
        let profile = step.solve(self.exhaustive_limit, self.max_rounds);
        Ok(step.operators(&profile, state.robots.len()))
    }
}
