//! What the executor reads every tick and what it reports: the observation, the step,
//! the operator's status and why it failed.

use super::Role;
use serde::{Deserialize, Serialize};
use sweep_core::sensor::SensorLayout;
use sweep_core::{Pose, Real, VelocitySetPoint};

/// Why an operator failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// Trying to pass a door, the robot was held at it by something its sensors see
    /// across the opening, for
    /// [`ExecutorParams::door_closed_time`](super::ExecutorParams::door_closed_time).
    DoorClosed,
    /// No progress toward the goal for
    /// [`ExecutorParams::stuck_time`](super::ExecutorParams::stuck_time).
    Stuck,
    /// The operator's time budget ran out.
    Timeout,
}

/// What the executor reports to the planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// No operator was started yet: the robot stands still.
    Idle,
    /// The operator is under way.
    Running,
    /// The operator completed (a Wait: its time is up); the robot stands still until the
    /// next one.
    Succeeded,
    /// The operator failed; the robot stands still until the next one.
    Failed(Failure),
}

impl Status {
    /// Whether the operator is over (succeeded or failed).
    #[must_use]
    pub const fn is_finished(self) -> bool {
        matches!(self, Self::Succeeded | Self::Failed(_))
    }
}

/// What the robot observed this tick: the executor's input.
#[derive(Debug, Clone, Copy)]
pub struct Observation<'a> {
    /// The proximity readings (raw counts, see
    /// [`BehaviourPercept::proximity`](sweep_core::BehaviourPercept::proximity)).
    pub proximity: &'a [u16],
    /// Where the sensors are and which ones watch where: the robot's
    /// [`Robot::sensor_layout`](sweep_core::Robot::sensor_layout) (unless
    /// [`ExecutorParams::layout`](super::ExecutorParams::layout) overrides it).
    pub layout: &'a SensorLayout,
    /// The pose estimate (world frame): the robot knows nothing better.
    pub pose: Pose,
    /// Whether the body bumped into something during the last step.
    pub bumped: bool,
    /// The bump's bearing in the robot frame (in radians), when known (see
    /// [`sweep_core::behaviour::bump_bearing`]).
    pub bump_bearing: Option<Real>,
    /// Time (in seconds).
    pub time: Real,
    /// The control period (in seconds, > 0).
    pub dt: Real,
}

/// What the executor decided this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The set-point for the robot.
    pub set_point: VelocitySetPoint,
    /// The operator's status after this tick.
    pub status: Status,
    /// The role of the behaviour that won the arbitration, `None` when none spoke (or the
    /// operator is over).
    pub winner: Option<Role>,
}
