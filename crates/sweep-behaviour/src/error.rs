//! Errors of the behaviours' parameters, the executor and goal resolution.

use sweep_core::{NodeId, Operator};

/// What is wrong with a parameter, an observation, an operator or a goal.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is NaN, infinite or out of its range.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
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

/// Checks `ok` for a finite `value`, naming it `name`.
pub(crate) fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    reason: &'static str,
) -> Result<(), Error> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason,
        })
    }
}

/// Checks that `value` is finite and positive, naming it `name`.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), Error> {
    check(name, value, value > 0.0, "must be positive")
}

/// Checks that `value` is finite and not negative, naming it `name`.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<(), Error> {
    check(name, value, value >= 0.0, "must be >= 0")
}

/// Checks that `value` is in (0, 1], naming it `name`.
pub(crate) fn fraction(name: &'static str, value: f64) -> Result<(), Error> {
    check(
        name,
        value,
        value > 0.0 && value <= 1.0,
        "must be in (0, 1]",
    )
}
