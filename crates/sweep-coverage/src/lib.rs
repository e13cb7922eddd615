//! Surface-covering strategies for one robot in one room (the paper's §4) and the
//! coverage measure.
//!
//! Strategies implement sweep-core's [`CoverageStrategy`](sweep_core::CoverageStrategy):
//! proximity readings, odometry and a bump flag in, a velocity set-point out, with all
//! randomness from the RNG they are handed: the paper's [`RandomWalk`] and
//! [`HybridSpiral`] (as §4.3 has them with [`RandomWalkParams::paper`] and
//! [`HybridSpiralParams::paper`], improved by default), and beyond the paper [`WallFollow`] (edge cleaning, with offset
//! laps), [`Boustrophedon`] (back-and-forth lanes on odometry), [`Lanes`] (systematic
//! lanes planned over a room it is told of, on the pose estimate: `office_sim`'s
//! default `Clean`) and [`Composite`]
//! (spiral, wall following and bouncing in turn, as commercial vacuums do). The
//! measure, [`CoverageGrid`], rasterises the footprint on a fine grid and reports
//! covered area, coverage, redundancy and efficiency against the physical limit.
//!
//! # Quick Start
//!
//! ```
//! use rand::SeedableRng;
//! use sweep_core::{CoveragePercept, CoverageStrategy, Point2, Pose, Rect};
//! use sweep_coverage::{CoverageGrid, HybridSpiral};
//!
//! // Drive the spiral on perfect odometry in open space for 10 s and measure it.
//! let arena = Rect::new(Point2::new(-0.5, -0.5), Point2::new(0.5, 0.5)).unwrap();
//! let mut grid = CoverageGrid::new(arena, 0.005, 0.07, |_| true).unwrap();
//! let mut spiral = HybridSpiral::default();
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
//! let (mut pose, dt, clear) = (Pose::default(), 0.01, [0u16; 8]);
//! // A Khepera II's eight sensors, as the robot publishes them.
//! let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
//! for k in 0..1000 {
//!     let p = CoveragePercept { proximity: &clear, layout: &layout, odometry: pose, bumped: false, time: f64::from(k) * dt, dt };
//!     let v = spiral.command(&p, &mut rng);
//!     let next = Pose::new(pose.x, pose.y, pose.theta + v.angular * dt).advanced(v.linear * dt, 0.0);
//!     grid.sweep(pose.position(), next.position());
//!     pose = next;
//! }
//! let m = grid.metrics(0.08, 10.0);
//! assert!(m.efficiency > 0.7, "a spiral in the open wastes little: η = {}", m.efficiency);
//! ```
//!
//! # Crate features
//!
//! None.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![doc(test(attr(deny(warnings))))]

pub mod boustrophedon;
pub mod composite;
pub mod error;
pub mod grid;
pub mod lanes;
mod motion;
pub mod random_walk;
pub mod spiral;
pub mod stats;
pub mod stc;
pub mod wall_follow;

pub use boustrophedon::{Boustrophedon, BoustrophedonParams};
pub use composite::{Composite, CompositeParams, CompositePhase};
pub use error::Error;
pub use grid::{CoverageGrid, CoverageMetrics, MAX_CELLS, MAX_SWEEPERS};
pub use lanes::{Lanes, LanesParams};
pub use motion::MAX_AMBIENT;
pub use random_walk::{RandomWalk, RandomWalkParams};
pub use spiral::{EscapeTurn, HybridSpiral, HybridSpiralParams};
pub use stc::{AfterCoverage, SpiralStc, SpiralStcParams, StcProgress};
pub use wall_follow::{WallFollow, WallFollowParams, WallSide};
