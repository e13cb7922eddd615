//! The traits and key types, for glob import: `use sweep_game::prelude::*;`.

#[doc(no_inline)]
pub use crate::error::Error;
#[doc(no_inline)]
pub use crate::game::{ClosureGame, DenseGame, Game, PayoffView, SharedRewardGame, TeamGame};
#[doc(no_inline)]
pub use crate::profile::MixedProfile;
#[doc(no_inline)]
pub use crate::solver::{Equilibrium, Flow, Limits, Solution, Solver, Termination};
#[doc(no_inline)]
pub use crate::space::ProfileSpace;
