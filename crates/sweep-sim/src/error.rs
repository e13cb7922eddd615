//! Errors of the simulation.

/// What went wrong setting up or running a simulation.
#[derive(Debug, Clone, thiserror::Error)]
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
    /// The planner failed; its own error is the source.
    #[error("the planner {planner:?} failed")]
    Planner {
        /// The planner's name.
        planner: String,
        /// What the planner said.
        #[source]
        source: std::sync::Arc<dyn std::error::Error + Send + Sync>,
    },
    /// The robot factory could not make a robot; its error is the source.
    #[error("robot {robot} could not be made")]
    Robot {
        /// The robot's index.
        robot: usize,
        /// What the factory said.
        #[source]
        source: std::sync::Arc<dyn std::error::Error + Send + Sync>,
    },
    /// An event names something the world does not have (a door, a piece of furniture,
    /// or a furniture mover for a world without one).
    #[error("an event names {kind} {index}, which the world does not have")]
    NoSuchTarget {
        /// What kind of thing.
        kind: &'static str,
        /// Its index.
        index: usize,
    },
    /// No free start pose in a start sector.
    #[error("no free start pose in sector {sector}")]
    NoFreeStart {
        /// The sector's name.
        sector: String,
    },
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
    /// A bad parameter of [`crate::SplitParams`].
    #[error("split parameter {name} = {value}: {reason}")]
    SplitParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A world [`crate::SplitSectors`] cannot split: its topology does not describe one
    /// of its objects.
    #[error("cannot split the world: {what} {index} {reason}")]
    SplitWorld {
        /// What kind of object ("sector", "door").
        what: &'static str,
        /// Its index.
        index: usize,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A trace file that does not parse.
    #[error("trace JSON: {message}")]
    Json {
        /// The parser's message.
        message: String,
    },
}
