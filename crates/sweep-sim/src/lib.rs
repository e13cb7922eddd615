//! The simulation of `sweep`: many robots in a world with a fixed time step, one seeded
//! ChaCha RNG stream per robot and per controller, bit-for-bit reproducible for a seed.
//!
//! - [`Simulation`] steps robots ([`sweep_core::Robot`], e.g. the
//!   [`Khepera`](sweep_khepera::Khepera)) driven by [`Controller`]s. Robots meet walls,
//!   furniture and each other, never passing through; robot–robot queries go through a
//!   uniform grid, so the cost grows about linearly with the number of robots.
//! - [`Trace`] records poses, odometry, commands, readings and bumps (serde), and draws
//!   the trajectories over the world as SVG.
//! - [`run_coverage`] runs one Khepera with a coverage strategy on the coverage grid
//!   (the paper's Table 2 harness), [`run_coverage_with`] any robot in any world;
//!   [`picture`] draws its heat map and coverage-over-time plots; [`CoverageController`]
//!   drives a simulated robot with any strategy.
//! - [`mission::Mission`] is the paper's whole hybrid system, generic over the world,
//!   the robots, the planner, the executors' behaviours and arbiter, and the coverage
//!   strategy: the planner chooses operators, each robot's behaviour-based executor
//!   carries them out on its sensors and the [`localisation`] layer's pose estimate, and
//!   the planner replans when a robot finishes or fails; doors, furniture and breakdowns
//!   happen on the floor as [`mission::MissionEvent`]s. It is stepwise
//!   ([`mission::Mission::step`] returns what happened) and built by
//!   [`mission::MissionBuilder`] (`MissionBuilder::paper_office()` gives the defaults in
//!   one line). [`hybrid::run_hybrid`] is its one-call wrapper for sweep-world's `World`
//!   and the Khepera model. [`animation`] writes a self-contained HTML page of a run.
//! - [`BumpAndTurn`] is the simple reactive controller of the examples and benchmarks;
//!   [`Scripted`] replays commands (the test double).
//! - [`SplitSectors`] wraps any world and splits its big sectors into parts joined by
//!   `GoTo` edges, so several robots can share a big room.
//!
//! # Quick Start
//!
//! ```
//! use sweep_khepera::KheperaParams;
//! use sweep_sim::{BumpAndTurn, SimConfig, Simulation, arena};
//! use sweep_core::{Pose, Robot};
//!
//! // The paper's smallest arena, 400 × 500 mm, with two Kheperas for 10 s.
//! let world = arena(0.4, 0.5, Vec::new()).unwrap();
//! let config = SimConfig { dt: 0.01, seed: 7, record_every: 10 };
//! let mut sim = Simulation::new(world, config).unwrap();
//! for (x, y) in [(0.1, 0.1), (0.3, 0.4)] {
//!     sim.add_khepera(KheperaParams::khepera_ii(), Pose::new(x, y, 1.0), BumpAndTurn::default())
//!         .unwrap();
//! }
//! sim.run_for(10.0).unwrap();
//! let (a, b) = (sim.robots()[0].pose(), sim.robots()[1].pose());
//! assert!((a.position() - b.position()).norm() >= 0.07 - 1e-9); // never overlapping
//!
//! let trace = sim.take_trace().unwrap();
//! let svg = trace.to_svg(sim.world(), sweep_world::SvgOptions { scale: 1000.0, ..Default::default() });
//! assert!(svg.contains("<polyline"));
//! ```
//!
//! # Crate features
//!
//! None.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![doc(test(attr(deny(warnings))))]

pub mod animation;
pub mod controller;
pub mod coverage;
pub mod error;
mod grid;
pub mod hybrid;
pub mod localisation;
pub mod mission;
pub mod picture;
mod scene;
pub mod sim;
pub mod split;
pub mod trace;

pub use controller::{BumpAndTurn, Command, Controller, Percept, Scripted};
pub use coverage::{
    CoverageController, CoverageRun, CoverageRunConfig, run_coverage, run_coverage_with,
};
pub use error::Error;
pub use sim::{SimConfig, Simulation, arena, khepera_factory, robot_rng};
pub use split::{SplitParams, SplitSectors};

/// The defaults of `P` spoiled by each of `spoils` in turn, for the tests that bad
/// parameters are refused: one field out of range per set.
#[cfg(test)]
fn spoiled<P: Default>(spoils: &[fn(&mut P)]) -> impl Iterator<Item = P> + '_ {
    spoils.iter().map(|spoil| {
        let mut p = P::default();
        spoil(&mut p);
        p
    })
}
pub use trace::{Frame, RobotFrame, Trace};
