//! Errors of the coverage measure and the strategies' parameters.

/// What is wrong with a coverage grid or a strategy's parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is NaN, infinite or out of its range.
    #[error(transparent)]
    InvalidParameter(#[from] sweep_core::param::InvalidParameter),
    /// The grid would have more cells than the limit.
    #[error("a coverage grid of {cells} cells is beyond the limit of {limit}")]
    TooManyCells {
        /// Cells asked for.
        cells: u128,
        /// The limit.
        limit: usize,
    },
    /// The region to cover has no area.
    #[error("the region to cover is empty ({width} x {height} m)")]
    EmptyRegion {
        /// Its width (in meters).
        width: f64,
        /// Its height (in meters).
        height: f64,
    },
    /// The robot's body at its start pose touches the map.
    #[error("the start ({x}, {y}) is not free for a body of radius {radius} m")]
    StartNotFree {
        /// Start x (in meters).
        x: f64,
        /// Start y (in meters).
        y: f64,
        /// The body's radius (in meters).
        radius: f64,
    },
    /// No free cell of the region can be reached from the start.
    #[error("no free cell of the region can be reached from the start ({x}, {y})")]
    NothingToCover {
        /// Start x (in meters).
        x: f64,
        /// Start y (in meters).
        y: f64,
    },
}

pub(crate) use sweep_core::param::{check, fraction, non_negative, positive};
