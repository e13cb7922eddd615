//! Errors of the Khepera model's parameters.

/// What is wrong with a parameter set or an argument.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A vocabulary-level fault: a NaN or infinite number, or a size that must be
    /// positive.
    #[error(transparent)]
    Core(#[from] sweep_core::Error),
    /// A number outside its allowed interval.
    #[error("{what} must be in [{min}, {max}], got {value}")]
    OutOfRange {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
        /// The smallest allowed value.
        min: f64,
        /// The largest allowed value.
        max: f64,
    },
    /// A response table whose distances do not strictly increase.
    #[error("IR response table: distance at row {row} does not increase")]
    UnsortedTable {
        /// The first offending row.
        row: usize,
    },
    /// A response table with no rows.
    #[error("IR response table is empty")]
    EmptyTable,
    /// A sensor mounted outside the robot's body.
    #[error(
        "IR sensor {index} is mounted {distance} m from the centre, outside the body radius {radius} m"
    )]
    SensorOutsideBody {
        /// The sensor's index.
        index: usize,
        /// Its distance from the robot's centre (in meters).
        distance: f64,
        /// The body radius (in meters).
        radius: f64,
    },
    /// A background offset list whose length differs from the number of sensors.
    #[error("{got} background offsets for {expected} sensors")]
    BackgroundCount {
        /// How many offsets were given.
        got: usize,
        /// How many sensors there are.
        expected: usize,
    },
}
