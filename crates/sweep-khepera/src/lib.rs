//! The Khepera II, the paper's testbed robot, modelled well enough that an algorithm tuned
//! in `sweep` behaves the same on the real robot.
//!
//! - Differential drive with exact arc integration for constant wheel speeds, commands
//!   rounded to the real speed unit (8 mm/s) and limited to ±127 units, optional
//!   acceleration, seeded motor noise.
//! - Wheel encoders of 0.08 mm pulses and odometry that integrates whole pulses, with
//!   optional slip noise, so the odometry pose drifts from the true one.
//! - 8 IR proximity sensors at the real positions and angles, each a fan of rays; the
//!   K-Team calibration table (interpolated) by default, Enki's closed form or Webots'
//!   table as options; per-sensor background offsets, seeded noise, saturation at 1023,
//!   and surface reflectivity (dark surfaces look farther away).
//! - Contact without tunnelling at any speed and time step: the body is swept along its
//!   motion ([`sweep_core::Geometry::cast_disc`]), stops at what it meets, slides along
//!   it, and reports a bump ([`sweep_core::ContactEvent`]).
//!
//! The robot sees the world only through sweep-core's [`Geometry`](sweep_core::Geometry)
//! trait; when the world can list its nearby surfaces
//! ([`Geometry::surfaces_in`](sweep_core::Geometry::surfaces_in)), one query per step
//! serves every ray and the body sweep. All units are SI (meters, m/s, radians);
//! [`KheperaParams`] documents each field.
//!
//! # Quick Start
//!
//! ```
//! use sweep_core::local::{LocalGeometry, Patch, Primitive};
//! use sweep_core::{Point2, Pose, Rect, Robot, Surface, WheelSpeeds};
//! use sweep_khepera::{Khepera, KheperaParams};
//!
//! // A white wall 100 mm ahead of the robot's centre.
//! let wall = Patch {
//!     primitive: Primitive::Segment { a: Point2::new(0.1, -1.0), b: Point2::new(0.1, 1.0) },
//!     reflectivity: 1.0,
//!     surface: Surface::Wall,
//! };
//! let region = Rect::new(Point2::new(-2.0, -2.0), Point2::new(2.0, 2.0)).unwrap();
//! let world = LocalGeometry::new(region, vec![wall]);
//!
//! let mut k = Khepera::new(KheperaParams::khepera_ii().noise_free(), Pose::default(), 42).unwrap();
//! k.sense(&world);
//! // Sensors 2 and 3 (front) are 29 mm ahead of the centre: 71 mm from the wall.
//! assert!(k.proximity()[2] > 80 && k.proximity()[2] < 125);
//!
//! // Drive into the wall at full speed with 50 ms steps: the body stops at it.
//! k.set_wheel_speeds(WheelSpeeds::new(1.0, 1.0)).unwrap();
//! for _ in 0..10 {
//!     k.advance(0.05, &world).unwrap();
//! }
//! assert!(k.pose().x <= 0.1 - 0.035 && k.pose().x > 0.1 - 0.035 - 1e-6);
//! assert!(!k.contacts().is_empty());
//! assert!(k.proximity()[2] >= 1000); // 6 mm away: saturated
//! ```
//!
//! # Crate features
//!
//! None. Depends on `sweep-core` only (plus `rand`, `rand_chacha`, `rand_distr`, `serde`,
//! `thiserror`), never on `sweep-world`.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![doc(test(attr(deny(warnings))))]

pub mod error;
pub mod khepera;
pub mod params;
mod ziggurat;

pub use error::Error;
pub use khepera::Khepera;
pub use params::{
    Background, IrMount, IrParams, IrResponse, K_TEAM_TABLE, KheperaParams, WEBOTS_TABLE,
};
