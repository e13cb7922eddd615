//! Finite N-player normal-form games in cost form (players minimise): pure and mixed
//! Nash equilibria, team optima, equilibrium selection, regret, and Gambit `.nfg`
//! interop.
//!
//! `sweep-game` is a general game-theory library: it depends on nothing else of
//! `sweep`. Games implement the [`Game`] trait (number of players, actions per player,
//! a player's cost at a pure profile); solvers implement [`Solver`], so users can plug in
//! their own; results can be checked with the regret verifier in [`algo`] and against
//! Gambit through [`nfg`].
//!
//! # Quick Start
//!
//! ```
//! use sweep_game::prelude::*;
//! use sweep_game::algo::{max_regret, pure_nash, PureNash, VertexEnumeration};
//!
//! // Prisoner's dilemma in years of prison (costs); action 0 = stay silent, 1 = confess.
//! let pd = DenseGame::from_bimatrix(
//!     &[vec![1.0, 3.0], vec![0.0, 2.0]],
//!     &[vec![1.0, 0.0], vec![3.0, 2.0]],
//! )?;
//! assert_eq!(pure_nash(&pd, &Limits::default())?, vec![vec![1, 1]]);
//!
//! // Matching pennies has no pure equilibrium and one mixed: 1/2-1/2.
//! let pennies = DenseGame::from_bimatrix(
//!     &[vec![-1.0, 1.0], vec![1.0, -1.0]],
//!     &[vec![1.0, -1.0], vec![-1.0, 1.0]],
//! )?;
//! assert!(PureNash.solve(&pennies, &Limits::default())?.equilibria.is_empty());
//! let mixed = VertexEnumeration.solve(&pennies, &Limits::default())?.mixed();
//! assert_eq!(mixed.len(), 1);
//! assert!(max_regret(&pennies, &mixed[0], &Limits::default())? < 1e-12);
//!
//! // Games too large to store can be implicit; refuse those too large to enumerate.
//! let big = ClosureGame::new(vec![10; 12], |i, p: &[usize]| p[i] as f64)?;
//! assert!(matches!(
//!     PureNash.solve(&big, &Limits::default()),
//!     Err(Error::TooManyProfiles { .. })
//! ));
//! # Ok::<(), sweep_game::Error>(())
//! ```
//!
//! # Profile order
//!
//! Profiles are numbered row-major (the last player's action varies fastest) — see
//! [`space`]. Gambit's `.nfg` files list the first player fastest; [`nfg`] converts.
//!
//! # Crate features
//!
//! None; the dependencies are `thiserror` and `microlp` (linear programs, pure Rust).

#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![doc(test(attr(deny(warnings))))]
// the unit tests (`mod tests` of each module) compare exactly representable values
#![cfg_attr(
    test,
    allow(clippy::float_cmp, reason = "unit tests compare exact values")
)]

pub mod algo;
mod error;
pub mod game;
pub mod nfg;
pub mod prelude;
mod profile;
mod solver;
pub mod space;

pub use error::Error;
pub use game::{
    ClosureGame, DenseGame, Game, PayoffView, SharedRewardAction, SharedRewardGame,
    SharedRewardOptimum, TeamGame,
};

pub use profile::{MixedProfile, PROBABILITY_TOLERANCE};
pub use solver::{
    Budget, Correlated, DEFAULT_MAX_PAYOFFS, Equilibrium, Flow, Limits, Solution, Solver,
    Termination,
};
pub use space::{DEFAULT_MAX_PROFILES, ProfileSpace, Profiles, checked_profile_count};
