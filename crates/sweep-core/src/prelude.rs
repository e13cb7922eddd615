//! The traits and the most used types, for a glob import: `use sweep_core::prelude::*;`.

#[doc(no_inline)]
pub use crate::behaviour::{Arbiter, Behaviour, BehaviourPercept, Decision, Goal};
#[doc(no_inline)]
pub use crate::coverage::{CoveragePercept, CoverageStrategy};
#[doc(no_inline)]
pub use crate::geometry::{
    DiscCast, DiscCastHit, DiscContact, Geometry, OpenSpace, RayHit, Surface,
};
#[doc(no_inline)]
pub use crate::id::{DoorId, FurnitureId, NodeId, SectorId};
#[doc(no_inline)]
pub use crate::local::{LocalGeometry, Patch, Primitive};
#[doc(no_inline)]
pub use crate::math::{Point2, Pose, Real, Vector2};
#[doc(no_inline)]
pub use crate::motion::{VelocitySetPoint, WheelSpeeds};
#[doc(no_inline)]
pub use crate::operator::{Operator, OperatorKind};
#[doc(no_inline)]
pub use crate::planning::{DoorObservation, MissionState, Planner, RobotNode};
#[doc(no_inline)]
pub use crate::robot::{ContactEvent, Robot};
#[doc(no_inline)]
pub use crate::sensor::SensorLayout;
#[doc(no_inline)]
pub use crate::shape::{Circle, Rect};
#[doc(no_inline)]
pub use crate::topology::{DoorAttributes, DoorState, Neighbour, SectorAttributes, Topology};
