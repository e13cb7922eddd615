//! The command line of `office`.

use clap::{Parser, ValueEnum};

/// The cost weights of the game-based planners.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Weights {
    /// Ours: R = 10, β = 1, γ = 2, ε = half β × the lightest edge (`CostWeights::default`).
    Ours,
    /// The paper's: R = 10, β = γ = 1, no idle penalty (`CostWeights::paper`).
    Paper,
}

/// The paper's scenario (§5.1): three robots in the paper's office, the one-step Nash
/// planner beside the receding-horizon, optimal and greedy ones; writes `office.svg`.
#[derive(Debug, Parser)]
#[command(name = "office")]
pub(crate) struct Args {
    /// The seed doors are drawn open or closed with (every planner meets the same doors).
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Print one JSON object (`seed`, `paper_steps`, `closed_doors` and one entry per planner).
    #[arg(long)]
    pub(crate) json: bool,
    /// The cost weights of the one-step and receding-horizon planners (and of the terms
    /// the report shows).
    #[arg(long, value_enum, default_value_t = Weights::Ours)]
    pub(crate) weights: Weights,
}
