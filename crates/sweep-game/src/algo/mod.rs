//! Solvers and algorithms, as free functions and as [`crate::Solver`] implementations.
//!
//! | solver | games | finds |
//! |---|---|---|
//! | [`PureNash`] | any N | all pure Nash equilibria |
//! | [`TeamOptimum`] | any N | all team-cost minimisers |
//! | [`SharedRewardAssignment`] | [`crate::SharedRewardGame`] | one exact team optimum |
//! | [`BestResponseDynamics`] | any N, even implicit | a pure equilibrium, or a cycle |
//! | [`SupportEnumeration`] | 2 players | all equilibria of nondegenerate games |
//! | [`VertexEnumeration`] | 2 players | all extreme equilibria (as Gambit's `enummixed`) |
//! | [`LemkeHowson`] | 2 players | equilibria on Lemke–Howson paths (as Gambit's `lcp`) |
//! | [`Liapunov`] | any N | equilibria from several starts (as Gambit's `liap`) |
//! | [`CorrelatedLp`] | any N | a (coarse) correlated equilibrium, optimal for an objective |
//! | [`ZeroSumLp`] | 2 players, constant sum | one equilibrium (as Gambit's `lp`) |
//! | [`LogitQre`] | any N | one ε-equilibrium with its measured regret (as Gambit's `logit`) |
//! | [`SimplicialSubdivision`] | any N | one equilibrium (as Gambit's `simpdiv`) |
//! | [`IteratedPolymatrix`] | any N | one equilibrium (as Gambit's `ipa`) |
//! | [`GlobalNewton`] | any N | the equilibria on a homotopy path (as Gambit's `gnm`) |
//! | [`EnumPoly`] | any N, small | all isolated equilibria (as Gambit's `enumpoly`) |
//!
//! and the verifier: [`pure_regrets`], [`mixed_regrets`], [`max_regret`]; every method
//! by its Gambit name: [`solver_by_name`].

pub(crate) mod assignment;
mod best_response;
mod bimatrix;
mod correlated;
mod enumpoly;
mod exact;
mod expect;
#[cfg(test)]
pub(crate) mod fixtures;
mod gnm;
mod ipa;
mod lemke;
mod liap;
mod linalg;
mod logit_qre;
mod nplayer;
mod polysys;
mod pure_nash;
mod registry;
mod regret;
mod simpdiv;
mod tableau;
mod team;

pub use assignment::{Assignment, min_cost_assignment};
pub use best_response::BestResponseDynamics;
pub use bimatrix::{
    LemkeHowson, LemkeHowsonStart, SupportEnumeration, TOLERANCE, VertexEnumeration,
};
pub use correlated::{CeObjective, CorrelatedLp, ZeroSumLp, correlated_violation};
pub use enumpoly::{EnumPoly, EnumPolyReport, NonIsolated, Singularity};
pub use exact::{ExactProfile, exact_bimatrix, format_rational};
pub use gnm::GlobalNewton;
pub use ipa::IteratedPolymatrix;
pub use liap::Liapunov;
pub use logit_qre::LogitQre;
pub use pure_nash::{PureNash, pure_nash};
pub use registry::{GAMBIT_METHODS, OWN_METHODS, is_method_name, solver_by_name};
pub use regret::{expected_action_costs, max_regret, mixed_regrets, pure_regrets};
pub use simpdiv::SimplicialSubdivision;
pub use team::{
    SelectionPolicy, SharedRewardAssignment, TeamOptima, TeamOptimum, select_pure_equilibrium,
    team_costs, team_optima,
};
