//! The topological mission runner: apply each joint operator, sample doors, update the
//! cleaned set, replan, until every goal is cleaned or no progress is possible.

use crate::cost::PaperCost;
use crate::error::Error;
use crate::model::{StepModel, StepTerms, is_admissible};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use sweep_core::{
    DoorId, DoorObservation, DoorState, MissionState, NodeId, Operator, Planner, SectorId, Topology,
};

/// Whether each door is really open: what robots find when they try to pass.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct DoorTruth {
    /// `open[d]`: whether door d is open.
    pub open: Vec<bool>,
}

impl DoorTruth {
    /// Draws every door open with its probability o, from `seed` (ChaCha8): the same
    /// seed gives the same doors.
    #[must_use]
    pub fn sample(world: &dyn Topology, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let open = world
            .door_ids()
            .map(|d| {
                let o = world.door(d).map_or(0.0, |a| a.open_probability);
                rng.random_bool(o.clamp(0.0, 1.0))
            })
            .collect();
        Self { open }
    }

    /// Every door open with o > 0, closed with o = 0: the static world of the planner's
    /// expectations.
    #[must_use]
    pub fn expected(world: &dyn Topology) -> Self {
        Self {
            open: world
                .door_ids()
                .map(|d| {
                    world
                        .door(d)
                        .is_some_and(|a| a.effective_open_probability() > 0.0)
                })
                .collect(),
        }
    }

    /// Whether `door` is open (an unknown door is closed).
    #[must_use]
    pub fn is_open(&self, door: DoorId) -> bool {
        self.open.get(door.index()).copied().unwrap_or(false)
    }
}

/// How a mission ended.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Every goal sector is cleaned.
    Completed,
    /// Every goal still dirty is unreachable (listed in the report).
    Unreachable,
    /// A step changed nothing, so (planners being deterministic) nothing ever would.
    Stalled,
    /// The step limit was reached first.
    StepLimit,
}

/// What happened to one robot in one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotStep {
    /// The operator.
    pub operator: Operator,
    /// The operator in the paper's Table 1 notation.
    pub notation: String,
    /// Whether it failed (a door found closed).
    pub failed: bool,
    /// The robot's R_i, w and D at the planned joint action.
    pub terms: StepTerms,
}

/// One row of the trace.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    /// 1-based step number.
    pub step: usize,
    /// One entry per robot.
    pub robots: Vec<RobotStep>,
    /// The team cost I of the joint action.
    pub team_cost: f64,
    /// Sectors cleaned by this step (names).
    pub cleaned: Vec<String>,
}

/// A whole mission: its trace and metrics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MissionReport {
    /// The planner's name.
    pub planner: String,
    /// How it ended.
    pub outcome: Outcome,
    /// Steps taken.
    pub steps: usize,
    /// Σ w(x_i, x_i') over all moves made (failed ones included).
    pub energy: f64,
    /// Robot-steps spent in Wait (working robots only).
    pub idle_robot_steps: usize,
    /// Door traversals that failed.
    pub failures: usize,
    /// Goal sectors left dirty and unreachable at the end (names).
    pub unreachable: Vec<String>,
    /// The per-step trace.
    pub trace: Vec<StepRecord>,
    /// The final state.
    pub final_state: MissionState,
}

/// Settings of a mission run.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionConfig {
    /// The most steps to take.
    pub max_steps: usize,
    /// The cost model used to report the terms of the trace (whatever the planner).
    pub cost: PaperCost,
}

impl Default for MissionConfig {
    fn default() -> Self {
        Self {
            max_steps: 10_000,
            cost: PaperCost::default(),
        }
    }
}

/// An upper bound on the steps the default one-step planner needs (docs/planner.md):
/// between two cleanings every working robot moves at most V − 1 times, each move
/// strictly lowers its distance to the nearest dirty goal, and some robot moves every
/// step; each failed door adds one more such phase.
#[must_use]
pub fn step_bound(world: &dyn Topology, robots: usize, goals: usize) -> usize {
    let v = world.node_count().max(1);
    let phase = robots.max(1).saturating_mul(v - 1).saturating_add(1);
    goals
        .saturating_add(world.door_count())
        .saturating_add(1)
        .saturating_mul(phase)
}

/// Runs a mission on the topological level: each step the planner chooses, operators
/// apply (a TraverseDoor through a door that `doors` says is closed fails, the robot
/// stays at the door and the world learns the door is closed; one found open is
/// learnt open), Clean marks its sector cleaned, and the loop goes on until every goal
/// is cleaned, every dirty goal is unreachable, a step changes nothing, or
/// `config.max_steps`.
///
/// # Errors
///
/// [`Error::WrongPlanLength`] or [`Error::Inadmissible`] when the planner breaks the
/// rules, and whatever the planner returns.
pub fn run_mission<W, P>(
    world: &mut W,
    planner: &mut P,
    mut state: MissionState,
    doors: &DoorTruth,
    config: &MissionConfig,
) -> Result<MissionReport, Error>
where
    W: DoorObservation,
    P: Planner + ?Sized,
    Error: From<P::Error>,
{
    let mut report = MissionReport {
        planner: planner.name().to_owned(),
        outcome: Outcome::StepLimit,
        steps: 0,
        energy: 0.0,
        idle_robot_steps: 0,
        failures: 0,
        unreachable: Vec::new(),
        trace: Vec::new(),
        final_state: state.clone(),
    };
    let name_of = |w: &W, s: SectorId| w.name(s.into()).unwrap_or("?").to_owned();
    for step in 1..=config.max_steps {
        let model = StepModel::build(&*world, &state, &config.cost)?;
        let dirty = state.uncleaned_goals().count();
        if dirty == 0 {
            report.outcome = Outcome::Completed;
            break;
        }
        if model.unreachable.len() == dirty {
            report.outcome = Outcome::Unreachable;
            break;
        }
        let ops = planner.plan(&*world, &state)?;
        if ops.len() != state.robots.len() {
            return Err(Error::WrongPlanLength {
                expected: state.robots.len(),
                got: ops.len(),
            });
        }
        for (robot, (r, op)) in state.robots.iter().zip(&ops).enumerate() {
            if !is_admissible(&*world, &state, r, op) {
                return Err(Error::Inadmissible {
                    robot,
                    operator: *op,
                    node: r.node,
                });
            }
        }
        let terms = model.profile_of(&ops).map_or_else(
            || vec![StepTerms::default(); ops.len()],
            |p| model.terms(&p),
        );
        let team_cost = model
            .profile_of(&ops)
            .map_or(f64::NAN, |p| model.team_cost(&p));
        let mut changed = false;
        let mut record = StepRecord {
            step,
            robots: Vec::with_capacity(ops.len()),
            team_cost,
            cleaned: Vec::new(),
        };
        for (i, op) in ops.iter().enumerate() {
            let r = state.robots[i];
            let mut failed = false;
            let energy = match op {
                Operator::Wait | Operator::Clean(_) => 0.0,
                _ => world
                    .edge_weight(r.node, op.destination(r.node))
                    .unwrap_or(0.0),
            };
            match *op {
                Operator::Wait => {
                    if r.active {
                        report.idle_robot_steps += 1;
                    }
                }
                Operator::Clean(s) => {
                    if !state.cleaned[s.index()] {
                        state.cleaned[s.index()] = true;
                        record.cleaned.push(name_of(world, s));
                        changed = true;
                    }
                }
                Operator::FindDoor(d) => {
                    state.robots[i].node = NodeId::Door(d);
                    state.robots[i].came_from = r.node.sector();
                    changed = true;
                }
                Operator::GoTo(_, s) => {
                    state.robots[i].node = NodeId::Sector(s);
                    changed = true;
                }
                Operator::TraverseDoor(d, s) => {
                    // Going back to the side it came from passes no door.
                    let passes = r.came_from != Some(s);
                    if !passes || doors.is_open(d) {
                        if passes && world.door(d).is_some_and(|a| a.state == DoorState::Unknown) {
                            world.observe_door(d, DoorState::Open);
                        }
                        state.robots[i].node = NodeId::Sector(s);
                        state.robots[i].came_from = None;
                    } else {
                        failed = true;
                        report.failures += 1;
                        world.observe_door(d, DoorState::Closed);
                    }
                    changed = true;
                }
            }
            report.energy += energy;
            record.robots.push(RobotStep {
                operator: *op,
                notation: op.notation(&*world).to_string(),
                failed,
                terms: terms[i],
            });
        }
        report.trace.push(record);
        report.steps = step;
        if !changed {
            report.outcome = Outcome::Stalled;
            break;
        }
    }
    if report.outcome == Outcome::StepLimit && state.is_complete() {
        report.outcome = Outcome::Completed;
    }
    let model = StepModel::build(&*world, &state, &config.cost)?;
    report.unreachable = model
        .unreachable
        .iter()
        .map(|&s| name_of(world, s))
        .collect();
    if report.outcome == Outcome::StepLimit
        && !report.unreachable.is_empty()
        && state.uncleaned_goals().count() == report.unreachable.len()
    {
        report.outcome = Outcome::Unreachable;
    }
    report.final_state = state;
    Ok(report)
}
