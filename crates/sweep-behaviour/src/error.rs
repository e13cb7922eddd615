//! Errors of the behaviours' parameters, the executor and goal resolution.

use sweep_core::{NodeId, Operator};

/// What is wrong with a parameter, an observation, an operator or a goal.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is NaN, infinite or out of its range.
    #[error(transparent)]
    InvalidParameter(#[from] sweep_core::param::InvalidParameter),
    /// A number of an observation (pose, time, time step) is unusable; the robot
    /// should be stopped.
    #[error("unusable observation: {what} = {value}")]
    BadObservation {
        /// Which quantity.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A goal has a bad number.
    #[error("invalid goal: {0}")]
    Goal(#[from] sweep_core::Error),
    /// An operator names an object the map does not have.
    #[error("operator {operator} names {node}, which the map does not have")]
    NoSuchObject {
        /// The operator.
        operator: Operator,
        /// The unknown object.
        node: NodeId,
    },
    /// An operator's objects are not joined as it needs (a door not on the sector, two
    /// corridor parts without a common edge…).
    #[error("operator {operator} cannot be resolved: {reason}")]
    Unresolvable {
        /// The operator.
        operator: Operator,
        /// Why.
        reason: &'static str,
    },
    /// A behaviour role is listed twice, or one is missing.
    #[error("behaviour role {role} is {reason}")]
    Roles {
        /// The role's name.
        role: &'static str,
        /// "listed twice" or "missing".
        reason: &'static str,
    },
    /// The operator's goal is not the kind the operator needs.
    #[error("operator {operator} cannot run with a goal of another kind")]
    GoalMismatch {
        /// The operator.
        operator: Operator,
    },
}

pub(crate) use sweep_core::param::{check, fraction, non_negative, positive};
