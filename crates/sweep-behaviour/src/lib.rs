//! The behaviour-based executor of `sweep` (paper §2, fig. 1): six behaviours turn
//! percepts (proximity readings, the pose estimate, the current operator's goal) into a
//! velocity set-point or abstain, a fixed-priority arbiter picks one, and the
//! [`Executor`] maps each operator of the planner to its behaviours, watches progress and
//! reports success or failure (door closed, stuck, timeout) back.
//!
//! The behaviours, highest priority first (see `docs/behaviour.md`):
//!
//! | rank | behaviour | speaks when |
//! |---|---|---|
//! | 1 | [`AvoidCollision`] | a bump, or an obstacle very close ahead |
//! | 2 | [`Escape`] | trapped: no progress while trying to move, or repeated bumps |
//! | 3 | [`DoorTraversal`] | `TraverseDoor`: align with the door, pass its circle |
//! | 4 | [`GoToPoint`] | `FindDoor`, `GoTo`: the way to the next waypoint is free |
//! | 5 | [`WallFollow`] | `FindDoor`, `GoTo`: an obstacle is in the way (bug-style) |
//! | 6 | [`Cover`] | `Clean`: any [`CoverageStrategy`](sweep_core::CoverageStrategy) inside a virtual wall |
//!
//! Behaviours and arbiters are sweep-core's [`Behaviour`](sweep_core::Behaviour) and
//! [`Arbiter`](sweep_core::Arbiter) traits: swap any of them
//! ([`Executor::replace`], [`Executor::set_arbiter`], [`WeightedFusion`]).
//! [`resolve_goal`] turns an operator into its goal on any
//! [`Topology`](sweep_core::Topology).
//!
//! # Quick Start
//!
//! ```
//! use rand::SeedableRng;
//! use sweep_behaviour::{Executor, ExecutorParams, Observation, Status};
//! use sweep_core::{CoveragePercept, CoverageStrategy, Goal, Operator, Point2, Pose, VelocitySetPoint};
//!
//! /// A coverage strategy is only needed for Clean; this one just drives on.
//! #[derive(Debug)]
//! struct Ahead;
//! impl CoverageStrategy for Ahead {
//!     fn name(&self) -> &str { "ahead" }
//!     fn reset(&mut self) {}
//!     fn command(&mut self, _: &CoveragePercept<'_>, _: &mut dyn rand_core::RngCore) -> VelocitySetPoint {
//!         VelocitySetPoint::new(0.1, 0.0)
//!     }
//! }
//!
//! // A vacuum robot in open space goes 2 m to the north-east.
//! let mut ex = Executor::new(ExecutorParams::vacuum(), Box::new(Ahead)).unwrap();
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
//! let goal = Goal::Reach { waypoints: vec![Point2::new(1.5, 1.5)], tolerance: 0.1 };
//! let mut pose = Pose::default();
//! ex.start_at(Operator::GoTo(sweep_core::SectorId(0), sweep_core::SectorId(1)), goal, &pose, 0.0).unwrap();
//! let dt = 0.05;
//! let mut t = 0.0;
//! let status = loop {
//!     t += dt;
//!     let obs = Observation { proximity: &[0; 8], layout: sweep_core::SensorLayout::empty(), pose, bumped: false, bump_bearing: None, time: t, dt };
//!     let step = ex.step(&obs, &mut rng).unwrap();
//!     if step.status != Status::Running { break step.status; }
//!     // An ideal robot: integrate the set-point.
//!     let v = step.set_point;
//!     pose = Pose::new(pose.x, pose.y, pose.theta + v.angular * dt).advanced(v.linear * dt, 0.0);
//! };
//! assert_eq!(status, Status::Succeeded);
//! assert!(t < 15.0, "{t} s");
//! ```
//!
//! # Crate features
//!
//! None. Depends on `sweep-core` only (plus `rand`, `rand_core`, `serde`, `thiserror`),
//! never on `sweep-coverage` or `sweep-world`.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![doc(test(attr(deny(warnings))))]

/// `sweep_core::validated_constructors!` for a behaviour of this crate (errors
/// [`Error`]).
macro_rules! validated_constructors {
    ($ty:ident, $params:ident) => {
        sweep_core::validated_constructors!($ty, $params, crate::error::Error);
    };
}

pub mod arbiter;
pub mod avoid;
pub mod cover;
pub mod door;
pub mod error;
pub mod escape;
pub mod estimate;
pub mod executor;
pub mod go_to;
mod motion;
pub mod resolve;
mod sensing;
pub mod wall;

pub use arbiter::{FixedPriority, TurnThroughPriority, WeightedFusion};
pub use avoid::{AvoidCollision, AvoidCollisionParams};
pub use cover::{Cover, CoverParams};
pub use door::{DoorTraversal, DoorTraversalParams};
pub use error::Error;
pub use escape::{Escape, EscapeParams};
pub use estimate::{CoverageEstimate, MAX_ESTIMATE_CELLS};
pub use executor::{Executor, ExecutorParams, Failure, Observation, Role, Status, Step};
pub use go_to::{GoToPoint, GoToPointParams};
pub use resolve::resolve_goal;
pub use sweep_core::sensor::{Ambient, SensorLayout};
pub use wall::{WallFollow, WallFollowParams, WallSide};
