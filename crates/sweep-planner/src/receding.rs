//! A receding-horizon planner: look H steps ahead over joint actions, finish each
//! look-ahead with the one-step planner, take the first step of the best, and plan again
//! next step.

use crate::error::Error;
use crate::model::admissible;
use crate::one_step::OneStepNash;
use crate::optimal::{counted_doors, successor};
use std::collections::HashMap;
use sweep_core::{MissionState, Operator, Planner, Topology};

/// Receding-horizon planning by *rollout*: every sequence of H joint actions from the
/// current state is scored by its length plus the steps the one-step Nash planner (the
/// base) then needs to finish, in a static world where every operator succeeds; the
/// first joint action of the best sequence is executed, and the planner looks again
/// next step.
///
/// Because the base planner's own choice is among the sequences scored, and the base is
/// deterministic, the planner never needs more steps than the base in that static world
/// (Bertsekas' rollout improvement), and with H at least the optimal number of steps
/// left it is optimal. In a world where doors turn out closed it replans like the
/// others, with no such guarantee.
///
/// # Examples
///
/// ```
/// use sweep_core::{MissionState, Planner};
/// use sweep_planner::RecedingHorizon;
/// use sweep_world::World;
///
/// let office = World::paper_office();
/// let state = MissionState::new(12, office.goals(), office.starts(), true);
/// let ops = RecedingHorizon::new(1).plan(&office, &state).unwrap();
/// assert_eq!(ops.len(), 3);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RecedingHorizon {
    /// H ≥ 1: how many joint actions to enumerate before the base planner takes over.
    pub horizon: u32,
    /// The base planner that finishes every look-ahead.
    pub base: OneStepNash,
    /// The most joint actions one plan may score (an error past it).
    pub budget: usize,
    /// The most steps a base roll-out may take before it counts as not finishing.
    pub max_rollout_steps: usize,
}

impl RecedingHorizon {
    /// Looks `horizon` steps ahead (at least 1), the default one-step planner as the
    /// base, a budget of 200,000 scored joint actions.
    #[must_use]
    pub fn new(horizon: u32) -> Self {
        Self {
            horizon: horizon.max(1),
            base: OneStepNash::default(),
            budget: 200_000,
            max_rollout_steps: 10_000,
        }
    }

    /// The steps the base planner needs from `state` to clean every goal it can reach
    /// (`max_rollout_steps + 1` when it does not finish).
    fn rollout(&self, world: &dyn Topology, mut state: MissionState) -> Result<usize, Error> {
        let mut base = self.base.clone();
        for steps in 0..=self.max_rollout_steps {
            let model = crate::model::StepModel::build(world, &state, &base.cost)?;
            if state.uncleaned_goals().count() == model.unreachable.len() {
                return Ok(steps);
            }
            let ops = base.plan(world, &state)?;
            let next = successor(&state, &ops);
            if next == state {
                break;
            }
            state = next;
        }
        Ok(self.max_rollout_steps + 1)
    }

    /// The best score reachable from `state` with `depth` joint actions to enumerate,
    /// and the first joint action that reaches it.
    fn score(
        &self,
        world: &dyn Topology,
        state: &MissionState,
        depth: u32,
        scored: &mut usize,
        memo: &mut HashMap<(MissionState, u32), usize>,
    ) -> Result<(usize, Vec<Operator>), Error> {
        let model = crate::model::StepModel::build(world, state, &self.base.cost)?;
        if state.uncleaned_goals().count() == model.unreachable.len() {
            return Ok((0, Vec::new()));
        }
        if depth == 0 {
            return Ok((self.rollout(world, state.clone())?, Vec::new()));
        }
        // The base's own choice first, so that ties keep to it.
        let base_ops = self.base.clone().plan(world, state)?;
        // Only through doors a static plan may count on (as the optimal search does).
        let (passable, _) = counted_doors(world, state);
        let options: Vec<Vec<Operator>> = state
            .robots
            .iter()
            .map(|r| {
                admissible(world, state, r)
                    .into_iter()
                    .filter(|op| {
                        let to = op.destination(r.node);
                        to == r.node || to.door().is_none_or(|d| passable[d.index()])
                    })
                    .collect()
            })
            .collect();
        let mut best: Option<(usize, Vec<Operator>)> = None;
        let mut consider = |ops: Vec<Operator>,
                            scored: &mut usize,
                            memo: &mut HashMap<(MissionState, u32), usize>|
         -> Result<(), Error> {
            *scored += 1;
            if *scored > self.budget {
                return Err(Error::BudgetExceeded {
                    what: "joint actions scored by the receding-horizon planner",
                    limit: self.budget,
                });
            }
            let next = successor(state, &ops);
            let key = (next, depth - 1);
            let value = if let Some(&v) = memo.get(&key) {
                v
            } else {
                let v = self.score(world, &key.0, depth - 1, scored, memo)?.0;
                memo.insert(key, v);
                v
            };
            if best.as_ref().is_none_or(|(b, _)| 1 + value < *b) {
                best = Some((1 + value, ops));
            }
            Ok(())
        };
        consider(base_ops.clone(), scored, memo)?;
        let mut choice = vec![0usize; options.len()];
        loop {
            let ops: Vec<Operator> = choice.iter().zip(&options).map(|(&c, o)| o[c]).collect();
            if ops != base_ops {
                consider(ops, scored, memo)?;
            }
            let mut r = 0;
            while r < choice.len() {
                choice[r] += 1;
                if choice[r] < options[r].len() {
                    break;
                }
                choice[r] = 0;
                r += 1;
            }
            if r == choice.len() {
                break;
            }
        }
        Ok(best.unwrap_or((0, base_ops)))
    }
}

impl Default for RecedingHorizon {
    fn default() -> Self {
        Self::new(1)
    }
}

impl Planner for RecedingHorizon {
    type Error = Error;

    /// "receding horizon (one-step roll-out)"; the horizon is
    /// [`RecedingHorizon::horizon`].
    fn name(&self) -> &'static str {
        "receding horizon (one-step roll-out)"
    }

    fn plan(&mut self, world: &dyn Topology, state: &MissionState) -> Result<Vec<Operator>, Error> {
        let mut scored = 0;
        let mut memo = HashMap::new();
        let (_, ops) = self.score(world, state, self.horizon, &mut scored, &mut memo)?;
        Ok(if ops.is_empty() {
            vec![Operator::Wait; state.robots.len()]
        } else {
            ops
        })
    }
}
