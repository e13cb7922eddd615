//! The command line of `plan_scaling`.

use clap::Parser;

/// How the one-step planner scales: one planning step on offices of 12 to 10,000
/// sectors, and a whole mission of 100 robots on 1,000 sectors.
#[derive(Debug, Parser)]
#[command(name = "plan_scaling")]
pub(crate) struct Args {
    /// Print one JSON object `{"cases": [...], "mission": {...}}` instead of text.
    #[arg(long)]
    pub(crate) json: bool,
}
