//! The workspace model of `sweep`, in the paper's two layers: a topological graph of
//! sectors and doors (sweep-core's [`TopologicalLayer`](sweep_core::TopologicalLayer),
//! the same as a segmented map's, with a petgraph view in [`World::graph`]), and a
//! geometric layer of rectangles, door circles, walls and furniture (on parry2d) with a
//! spatial index for ray casts and contacts.
//!
//! A [`World`] is always valid: it is built only from a [`WorldSpec`] that passed every
//! check (a file, [`World::paper_office`], or the [`OfficeGenerator`]), and bad input is
//! an [`Error`] that names the offending object. It implements sweep-core's
//! [`Topology`](sweep_core::Topology) and [`Geometry`](sweep_core::Geometry) traits.
//!
//! # Quick Start
//!
//! ```
//! use sweep_core::{Geometry, Point2, Topology, Vector2};
//! use sweep_world::World;
//!
//! let office = World::paper_office();
//! // Topological layer: 12 sectors, 13 doors, shortest paths between any two objects.
//! let s4 = office.find("S4").unwrap();
//! let s9 = office.find("S9").unwrap();
//! assert!(office.shortest_path_cost(s4, s9).unwrap() > 0.0);
//!
//! // Geometric layer: a ray from the middle of the corridor, straight down the x axis,
//! // hits the east wall at x = 15 m.
//! let hit = office.cast_ray(Point2::new(7.5, 5.0), Vector2::x(), 100.0).unwrap();
//! assert!((hit.point.x - 15.0).abs() < 1e-9);
//!
//! // Save and load: the identity.
//! let again = World::from_json(&office.to_json()).unwrap();
//! assert_eq!(again, office);
//! ```
//!
//! # Crate features
//!
//! - `parallel` (default; turns on sweep-core's `parallel`): the shortest-path rows of a
//!   world of 512 nodes or more ([`World::compute_all_shortest_paths`], the updates when
//!   a door changes) run on every core with rayon; without it, on one thread (same
//!   results).
//!
//! Units are meters and radians throughout.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![doc(test(attr(deny(warnings))))]

pub mod arena;
pub mod error;
pub mod generator;
pub mod geometry;
pub mod lint;
mod office;
pub mod paths;
mod sector_grid;
pub mod spec;
pub mod svg;
pub mod validate;
pub mod weight;
pub mod world;

pub use error::Error;
pub use generator::OfficeGenerator;
pub use geometry::WallSegment;
pub use lint::Warning;
pub use spec::{DoorSpec, FurnitureSpec, SectorSpec, ShapeSpec, WorldSpec};
pub use svg::{SvgCanvas, SvgOptions};
pub use weight::{DistanceWeight, WeightRule};
pub use world::{Door, Furniture, FurnitureShape, Sector, World};
