//! Errors of the vocabulary types' checked constructors.

/// What is wrong with a value given to a checked constructor of this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A number that must be finite is NaN or infinite.
    #[error("{what} must be finite, got {value}")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A size that must be positive is zero or negative.
    #[error("{what} must be positive, got {value}")]
    NonPositive {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A number above the largest value it may take.
    #[error("{what} must be at most {max}, got {value}")]
    TooLarge {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
        /// The largest value allowed.
        max: f64,
    },
    /// A proximity sensor of a [`SensorLayout`](crate::sensor::SensorLayout) with a bad
    /// number, or a group index naming no sensor.
    #[error("sensor {index}: {what}")]
    InvalidSensor {
        /// The sensor's index (or the bad index itself).
        index: usize,
        /// What is wrong.
        what: &'static str,
    },
    /// A topological layer's edge weight rule gave a negative or NaN weight.
    #[error("edge {edge:?} has weight {weight}: weights must be >= 0 or infinite (no edge)")]
    InvalidWeight {
        /// The edge's two ends.
        edge: [crate::NodeId; 2],
        /// The weight given.
        weight: f64,
    },
    /// An object named by index that does not exist (a door of a topological layer, or
    /// the sector a door or link names).
    #[error("{object}: no {kind} with index {index}")]
    UnknownObject {
        /// What names it (a door's name, "a link", or the door asked for).
        object: String,
        /// "sector" or "door".
        kind: &'static str,
        /// The index given.
        index: usize,
    },
    /// An optional capability the implementation does not have.
    #[error("{what} is not supported by this implementation")]
    Unsupported {
        /// Which capability.
        what: &'static str,
    },
}

/// Checks that `value` is finite, naming it `what` in the error.
///
/// # Errors
///
/// [`Error::NonFinite`] when `value` is NaN or infinite.
pub fn require_finite(what: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { what, value })
    }
}

/// Checks that `value` is finite and strictly positive, naming it `what` in the error.
///
/// # Errors
///
/// [`Error::NonFinite`] or [`Error::NonPositive`].
pub fn require_positive(what: &'static str, value: f64) -> Result<f64, Error> {
    let value = require_finite(what, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::NonPositive { what, value })
    }
}
