//! The game-based planner of `sweep` (the paper's §2 "The planner" and §3): every step it
//! builds the team's decision problem as a normal-form game over each robot's admissible
//! operators and picks one operator per robot from its Nash equilibrium; plus a
//! receding-horizon planner, an exact optimal baseline, a greedy baseline, and a
//! topological mission runner with seeded door draws and a trace.
//!
//! It sees a world only through [`sweep_core::Topology`] and solves games only through
//! `sweep-game`. `docs/planner.md` explains the model, the defaults and their progress
//! guarantee.
//!
//! # Quick Start
//!
//! ```
//! use sweep_core::MissionState;
//! use sweep_planner::{run_mission, DoorTruth, MissionConfig, OneStepNash, Outcome};
//! use sweep_world::World;
//!
//! // The paper's scenario: three robots in S4, S9, S2, start sectors counted as cleaned.
//! let mut office = World::paper_office();
//! let state = MissionState::new(12, office.goals(), office.starts(), true);
//! let doors = DoorTruth::sample(&office, 1); // which doors are really open
//! let report = run_mission(
//!     &mut office,
//!     &mut OneStepNash::default(),
//!     state,
//!     &doors,
//!     &MissionConfig::default(),
//! )?;
//! assert_eq!(report.outcome, Outcome::Completed);
//! let first: Vec<&str> = report.trace[0].robots.iter().map(|r| r.notation.as_str()).collect();
//! assert_eq!(first, ["FD(D4,5)", "FD(D8,9)", "FD(D2,3)"]);
//! # Ok::<(), sweep_planner::Error>(())
//! ```
//!
//! # Crate features
//!
//! None.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![doc(test(attr(deny(warnings))))]
#![allow(
    clippy::doc_markdown,
    reason = "the docs use the paper's math notation (x_i, I_R, p_min), not code"
)]

pub mod candidates;
pub mod choice;
pub mod cost;
pub mod error;
pub mod greedy;
pub mod makespan;
pub mod mission;
pub mod model;
pub mod one_step;
pub mod optimal;
pub mod receding;
mod soonest;
pub mod time_aware;
pub mod time_cost;
mod time_plan;
pub mod timed;
mod travel_memo;

pub use candidates::Candidates;
pub use choice::PlannerChoice;
pub use cost::{ActionTerms, CostModel, CostWeights, PaperCost};
pub use error::Error;
pub use greedy::Greedy;
pub use makespan::{MakespanInstance, MakespanPlan, min_makespan};
pub use mission::{DoorTruth, MissionConfig, MissionReport, Outcome, run_mission};
pub use model::{Candidate, StepModel, StepTerms, admissible};
pub use one_step::{Formulation, OneStepNash, OneStepWithSolver, StepSolver};
pub use optimal::{Optimal, OptimalPlan, optimal_plan};
pub use receding::RecedingHorizon;
pub use time_aware::{Claims, TimeAware, TimeStep, TimedCandidate};
pub use time_cost::TimeCost;
pub use timed::{TimedRun, run_timed};
