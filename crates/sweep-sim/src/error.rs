//! Errors of the simulation.

/// What went wrong setting up or running a simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A bad number (a NaN time step, a negative radius…).
    #[error(transparent)]
    Core(#[from] sweep_core::Error),
    /// A bad robot parameter.
    #[error(transparent)]
    Khepera(#[from] sweep_khepera::Error),
    /// A bad coverage grid.
    #[error(transparent)]
    Coverage(#[from] sweep_coverage::Error),
    /// A bad executor parameter or goal.
    #[error(transparent)]
    Behaviour(#[from] sweep_behaviour::Error),
    /// The planner failed.
    #[error("planner: {0}")]
    Planner(String),
    /// A world that does not validate.
    #[error(transparent)]
    World(#[from] sweep_world::Error),
    /// A robot placed where its body touches a wall or furniture.
    #[error("robot {robot} is placed overlapping the world at ({x}, {y})")]
    RobotInObstacle {
        /// The robot's index.
        robot: usize,
        /// Its position x (in meters).
        x: f64,
        /// Its position y (in meters).
        y: f64,
    },
    /// A robot placed overlapping another.
    #[error("robot {robot} is placed overlapping robot {other}")]
    RobotsOverlap {
        /// The robot being added.
        robot: usize,
        /// The robot it overlaps.
        other: usize,
    },
    /// A trace file that does not parse.
    #[error("trace JSON: {message}")]
    Json {
        /// The parser's message.
        message: String,
    },
}
