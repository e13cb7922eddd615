//! Errors of the coverage measure and the strategies' parameters.

/// What is wrong with a coverage grid or a strategy's parameters.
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
    /// The grid would have more cells than the limit.
    #[error("a coverage grid of {cells} cells is beyond the limit of {limit}")]
    TooManyCells {
        /// Cells asked for.
        cells: u128,
        /// The limit.
        limit: usize,
    },
}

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
