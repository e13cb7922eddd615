//! `sweep`: sweeping large, complex indoor spaces with a team of small cleaning robots.
//!
//! This facade re-exports the workspace's crates under short names and gathers the
//! traits and most used types in a [`prelude`].
//!
//! | module | crate | what it is |
//! |---|---|---|
//! | [`core`] | `sweep-core` | ids, poses, operators, and the traits that join the parts |
//! | [`world`] | `sweep-world` | the two-layer workspace model, files, the paper's office |
//! | [`behaviour`] | `sweep-behaviour` | the six behaviours, the arbiters, the operator executor |
//! | [`coverage`] | `sweep-coverage` | surface-covering strategies and the coverage measure |
//! | [`game`] | `sweep-game` | N-player normal-form games, Nash equilibria, Gambit files |
//! | [`planner`] | `sweep-planner` | the game-based planner, baselines, the mission runner |
//! | [`khepera`] | `sweep-khepera` | the Khepera II robot: drive, encoders, IR sensors, contact |
//! | [`sim`] | `sweep-sim` | the multi-robot simulation loop, traces and their pictures |
//! | [`map`] | `sweep-map` | occupancy-grid maps, room segmentation, doors, the grid as a world |
//!
//! # Quick Start
//!
//! ```
//! use sweep::prelude::*;
//! use sweep::world::World;
//!
//! let office = World::paper_office();
//! assert_eq!(office.sector_count(), 12);
//! let hit = office.cast_ray(Point2::new(7.5, 5.0), -Vector2::x(), 100.0).unwrap();
//! assert!(hit.point.x.abs() < 1e-9); // the west wall
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![doc(test(attr(deny(warnings))))]

pub mod prelude;

#[doc(inline)]
pub use sweep_behaviour as behaviour;
#[doc(inline)]
pub use sweep_core as core;
#[doc(inline)]
pub use sweep_coverage as coverage;
#[doc(inline)]
pub use sweep_game as game;
#[doc(inline)]
pub use sweep_khepera as khepera;
#[doc(inline)]
pub use sweep_map as map;
#[doc(inline)]
pub use sweep_planner as planner;
#[doc(inline)]
pub use sweep_sim as sim;
#[doc(inline)]
pub use sweep_world as world;
