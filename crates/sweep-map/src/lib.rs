//! Occupancy-grid maps for `sweep`: ROS map_server files, the grid as a [`Geometry`],
//! room segmentation into sectors and doors, and the segmented map as a world.
//!
//! # Quick Start
//!
//! ```
//! use sweep_core::prelude::*;
//! use sweep_map::{FloorPlanGenerator, Segmenter, VoronoiSegmenter, SegmentedMap, score};
//!
//! // A random office with its ground truth, segmented and scored as the survey scores.
//! let plan = FloorPlanGenerator::new(7).generate().unwrap();
//! let seg = VoronoiSegmenter::default().segment(&plan.plain).unwrap();
//! let s = score(&seg.labels, &plan.labels, plan.plain.width(), plan.plain.height()).unwrap();
//! assert!(s.recall > 0.8 && s.precision > 0.8);
//!
//! // The segmented map is a world: sectors, doors, shortest paths, ray casts.
//! let world = SegmentedMap::new(plan.plain.clone(), &seg).unwrap();
//! assert!(world.sector_count() >= 2 && world.door_count() >= 1);
//! let centre = world.sector(SectorId(0)).unwrap().centre;
//! assert_eq!(world.sector_at(centre), Some(SectorId(0)));
//! assert!(world.cast_ray(centre, Vector2::x(), 100.0).is_some());
//! ```
//!
//! # Crate features
//!
//! None. Images are read with `image` (PNG and PNM only), YAML with `yaml-rust2`.
//!
//! # Conventions
//!
//! Grids are in image order (row 0 at the top); world coordinates are meters with y up,
//! the grid's lower-left corner at its origin (ROS map_server's convention). Solid cells
//! (occupied, unknown, outside the grid) are walls to the geometry; only free cells are
//! segmented.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![doc(test(attr(deny(warnings))))]
#![allow(
    clippy::cast_possible_wrap,
    reason = "grid sizes and cell indices are far below 2^63"
)]

mod distance;
mod doors;
pub mod error;
pub mod generator;
pub mod geometry;
pub mod grid;
pub mod labels;
pub mod raster;
pub mod ros;
pub mod score;
pub mod segment;
pub mod start;
pub mod svg;
pub mod world;
pub mod world_file;

pub use error::Error;
pub use generator::{FloorPlan, FloorPlanGenerator};
pub use geometry::WALL_REFLECTIVITY;
pub use grid::{Cell, OccupancyGrid};
pub use labels::{read_label_image, write_label_image};
pub use raster::rasterise;
pub use ros::{
    LoadOptions, MapMetadata, Mode, load_image_map, load_ros_map, load_ros_map_with, save_ros_map,
};
pub use score::{Score, score};
pub use segment::{
    DistanceSegmenter, MorphologicalSegmenter, RoomParams, Segmentation, Segmenter,
    VoronoiSegmenter, WatershedSegmenter, segmenter_by_name,
};
pub use start::{START_CLEARANCE_RADII, free_start_poses};
pub use world::{MapDoor, MapSector, SegmentedMap};

#[doc(no_inline)]
pub use sweep_core::Geometry;
