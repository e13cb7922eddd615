//! The command line of `office`.

use clap::Parser;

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
}
