//! A topological mission in expected time: every operator takes exactly its expected
//! duration ([`TimeCost::operator_time`]), and the planner is asked again whenever a robot
//! finishes, told what the busy ones are doing — as the physical mission asks it, without
//! the physics. It measures what a planner's choices cost in makespan, noise-free.

use crate::error::Error;
use crate::time_cost::TimeCost;
use serde::{Deserialize, Serialize};
use sweep_core::{Commitment, MissionState, NodeId, Operator, Planner, Real, RobotNode, Topology};

/// What a [`run_timed`] run did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimedRun {
    /// The planner's name.
    pub planner: String,
    /// Whether every goal was cleaned.
    pub completed: bool,
    /// When the last goal was cleaned (in seconds; the time of the last event when not
    /// completed).
    pub makespan_s: Real,
    /// Per robot: the time spent cleaning (in seconds).
    pub cleaning_s: Vec<Real>,
    /// Per robot: the time spent travelling (in seconds).
    pub travel_s: Vec<Real>,
    /// How many times the planner was asked.
    pub rounds: usize,
    /// Every operator begun other than `Wait`: (when, in seconds; robot; operator).
    pub log: Vec<(Real, usize, Operator)>,
}

#[derive(Clone, Copy)]
struct Busy {
    operator: Operator,
    from: NodeId,
    start: Real,
    end: Real,
}

/// Runs `planner` from `state` in the static `world` (every usable edge can be taken)
/// until every goal is cleaned, the planner has every robot wait with nothing under way,
/// or `max_rounds` rounds have passed.
///
/// # Errors
///
/// The planner's errors; [`Error::Inadmissible`] when it gives a robot an operator that
/// leaves along no usable edge.
pub fn run_timed<P>(
    world: &dyn Topology,
    planner: &mut P,
    mut state: MissionState,
    cost: &TimeCost,
    max_rounds: usize,
) -> Result<TimedRun, Error>
where
    P: Planner + ?Sized,
    Error: From<P::Error>,
{
    let n = state.robots.len();
    let mut run = TimedRun {
        planner: planner.name().to_owned(),
        completed: state.is_complete(),
        makespan_s: 0.0,
        cleaning_s: vec![0.0; n],
        travel_s: vec![0.0; n],
        rounds: 0,
        log: Vec::new(),
    };
    let mut tasks: Vec<Option<Busy>> = vec![None; n];
    let mut now = 0.0;
    while !state.is_complete() && run.rounds < max_rounds {
        run.rounds += 1;
        let mut planning = state.clone();
        let mut commitments = vec![None; n];
        for (i, task) in tasks.iter().enumerate() {
            if let Some(t) = task {
                if let Operator::Clean(s) = t.operator {
                    planning.cleaned[s.index()] = true;
                }
                planning.robots[i] = RobotNode {
                    node: t.operator.destination(t.from),
                    came_from: t.from.sector(),
                    active: false,
                };
                commitments[i] = Some(Commitment::new(t.operator, t.from, now - t.start));
            }
        }
        let ops = planner.plan_committed(world, &planning, &commitments)?;
        for i in (0..n).filter(|&i| planning.robots[i].active) {
            let op = ops.get(i).copied().unwrap_or(Operator::Wait);
            let from = state.robots[i].node;
            let moves = !matches!(op, Operator::Wait | Operator::Clean(_));
            if moves && world.edge_weight(from, op.destination(from)).is_none() {
                return Err(Error::Inadmissible {
                    robot: i,
                    operator: op,
                    node: from,
                });
            }
            if op != Operator::Wait {
                run.log.push((now, i, op));
                let end = now + cost.operator_time(world, op, from);
                tasks[i] = Some(Busy {
                    operator: op,
                    from,
                    start: now,
                    end,
                });
            }
        }
        let Some(next) = tasks.iter().flatten().map(|t| t.end).reduce(Real::min) else {
            break; // everyone waits with nothing under way
        };
        now = next;
        for (i, task) in tasks.iter_mut().enumerate() {
            let Some(t) = task.filter(|t| t.end <= now) else {
                continue;
            };
            *task = None;
            let spent = t.end - t.start;
            match t.operator {
                Operator::Clean(s) => {
                    run.cleaning_s[i] += spent;
                    if !state.cleaned[s.index()] {
                        state.cleaned[s.index()] = true;
                        run.makespan_s = now;
                    }
                }
                Operator::FindDoor(d) => {
                    run.travel_s[i] += spent;
                    state.robots[i].came_from = t.from.sector();
                    state.robots[i].node = NodeId::Door(d);
                }
                Operator::TraverseDoor(_, s) | Operator::GoTo(_, s) => {
                    run.travel_s[i] += spent;
                    state.robots[i].came_from = None;
                    state.robots[i].node = NodeId::Sector(s);
                }
                Operator::Wait => {}
            }
        }
    }
    run.completed = state.is_complete();
    if !run.completed {
        run.makespan_s = now;
    }
    Ok(run)
}
