//! Errors of planning and of running a mission.

use sweep_core::Operator;

/// What went wrong while planning or running a mission.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The step game could not be built or solved (too large for the chosen solver, a
    /// non-finite cost, …).
    #[error("step game: {0}")]
    Game(#[from] sweep_game::Error),
    /// A robot is at a node the world does not have.
    #[error("robot {robot} is at {node}, which is not in the world")]
    RobotOutsideWorld {
        /// The robot (0-based).
        robot: usize,
        /// Where it claims to be.
        node: sweep_core::NodeId,
    },
    /// The mission state's sector lists do not match the world.
    #[error("the mission state has {got} sectors, the world {expected}")]
    SectorCountMismatch {
        /// The world's sector count.
        expected: usize,
        /// The state's.
        got: usize,
    },
    /// A planner gave a robot an operator whose preconditions do not hold.
    #[error("robot {robot} was given {operator}, whose preconditions do not hold at {node}")]
    Inadmissible {
        /// The robot.
        robot: usize,
        /// The operator.
        operator: Operator,
        /// Where the robot is.
        node: sweep_core::NodeId,
    },
    /// A planner gave the wrong number of operators.
    #[error("the planner gave {got} operators for {expected} robots")]
    WrongPlanLength {
        /// Robots in the team.
        expected: usize,
        /// Operators given.
        got: usize,
    },
    /// A search exceeded its budget (states, joint actions); nothing was allocated past
    /// it.
    #[error("{what}: more than {limit} needed; refused")]
    BudgetExceeded {
        /// What ran out.
        what: &'static str,
        /// The budget.
        limit: usize,
    },
    /// A parameter is outside its range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// Rows or lists of an instance disagree in size.
    #[error("{what} has {got} entries, expected {expected}")]
    SizeMismatch {
        /// Which list.
        what: &'static str,
        /// The size it should have.
        expected: usize,
        /// The size it has.
        got: usize,
    },
    /// A job of a min-makespan instance that no robot can reach.
    #[error("job {job} cannot be reached by any robot")]
    Unreachable {
        /// The job (0-based).
        job: usize,
    },
    /// No split of a min-makespan instance's jobs lets every robot reach its own (each job
    /// is reachable, but not along any one robot's route).
    #[error("no split of the jobs between the robots has a finite makespan")]
    Infeasible,
}

impl From<sweep_core::param::InvalidParameter> for Error {
    fn from(e: sweep_core::param::InvalidParameter) -> Self {
        Self::InvalidParameter {
            name: e.name,
            value: e.value,
            reason: e.reason,
        }
    }
}

/// Checks that `value` is finite and > 0, naming it `name`.
pub(crate) fn finite_positive(name: &'static str, value: f64) -> Result<(), Error> {
    Ok(sweep_core::param::check(
        name,
        value,
        value > 0.0,
        "must be finite and > 0",
    )?)
}

/// Checks that `value` is finite and >= 0, naming it `name`.
pub(crate) fn finite_non_negative(name: &'static str, value: f64) -> Result<(), Error> {
    Ok(sweep_core::param::check(
        name,
        value,
        value >= 0.0,
        "must be finite and >= 0",
    )?)
}
