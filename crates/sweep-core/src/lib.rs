//! The shared vocabulary of `sweep`: typed ids, poses, velocity set-points, the five
//! operators of the paper, and the traits through which the other crates see a world.
//!
//! `sweep-core` holds value types and traits (the `rand_core` pattern): the world model
//! lives in `sweep-world`, the game solver in `sweep-game`, and so on. Depend on this
//! crate to write your own implementation of any part. The one piece of machinery here
//! is the topological layer every world type shares ([`TopologicalLayer`]: sectors,
//! doors, the weighted sector–door graph and its cached shortest paths, in
//! [`layer`] and [`paths`]), so that the graph logic is written and tested once.
//!
//! # Quick Start
//!
//! ```
//! use sweep_core::prelude::*;
//!
//! // A pose 1 m along x, facing +y, and a point 0.5 m ahead of it.
//! let pose = Pose::new(1.0, 0.0, std::f64::consts::FRAC_PI_2);
//! let ahead = pose.transform_point(&Point2::new(0.5, 0.0));
//! assert!((ahead.x - 1.0).abs() < 1e-12 && (ahead.y - 0.5).abs() < 1e-12);
//!
//! // Operators in the paper's notation.
//! let op = Operator::TraverseDoor(DoorId(2), SectorId(3));
//! assert_eq!(op.kind(), OperatorKind::TraverseDoor);
//! assert_eq!(op.kind().abbreviation(), "TD");
//!
//! // A geometry with no obstacles: every ray goes to its maximum distance.
//! let open = OpenSpace;
//! assert!(open.cast_ray(Point2::origin(), Vector2::x(), 10.0).is_none());
//!
//! // A disc swept along a line: the query names its two lengths.
//! let sweep = DiscCast {
//!     centre: Point2::origin(),
//!     radius: 0.1,
//!     direction: Vector2::x(),
//!     max_distance: 2.0,
//! };
//! assert!(open.cast_disc(sweep).is_none());
//! ```
//!
//! # Crate features
//!
//! - `parallel` (off by default; `sweep-world` turns it on): the shortest-path rows of
//!   a large graph (512 nodes or more) are computed and brought up to date on every
//!   core with rayon. The results are the same bit for bit.
//!
//! Without it the crate depends only on `nalgebra`, `serde`, `thiserror` and
//! `rand_core`.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![doc(test(attr(deny(warnings))))]

pub mod behaviour;
pub mod coverage;
pub mod error;
pub mod geometry;
pub mod heap;
pub mod id;
pub mod layer;
pub mod local;
pub mod mask;
pub mod mask_path;
pub mod math;
pub mod motion;
pub mod operator;
pub mod param;
pub mod paths;
pub mod planning;
pub mod prelude;
pub mod robot;
pub mod sensor;
pub mod shape;
pub mod topology;
mod trig;
pub mod wall;

pub use behaviour::{Arbiter, Behaviour, BehaviourPercept, Decision, Goal};
pub use coverage::{CoveragePercept, CoverageRegion, CoverageStrategy};
pub use error::Error;
pub use geometry::{DiscCast, DiscCastHit, DiscContact, Geometry, OpenSpace, RayHit, Surface};
pub use id::{DoorId, FurnitureId, IdRange, NodeId, SectorId};
pub use layer::{DistanceWeight, DoorRecord, EdgeWeight, SectorRecord, TopologicalLayer};
pub use local::{LocalGeometry, Patch, Primitive};
pub use mask::{CellMask, cell_centre};
pub use math::{Point2, Pose, Real, Vector2};
pub use motion::{VelocitySetPoint, WheelSpeeds};
pub use operator::{Operator, OperatorKind};
pub use paths::ShortestPaths;
pub use planning::{Commitment, DoorObservation, MissionState, Planner, RobotNode};
pub use robot::{ContactEvent, Robot};
pub use sensor::{Ambient, Sensor, SensorLayout};
pub use shape::{Circle, Rect};
pub use topology::{DoorAttributes, DoorState, Neighbour, SectorAttributes, Topology};

/// The linear-algebra crate the vocabulary types are built on.
pub use nalgebra;
