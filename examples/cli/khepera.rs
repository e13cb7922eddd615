//! The command line of `khepera`.

use clap::Parser;

/// One Khepera II in a 400 × 500 mm arena: its IR readings next to a wall, then 60 s
/// of bump-and-turn; writes the trajectory to `khepera.svg`. Takes no arguments.
#[derive(Debug, Parser)]
#[command(name = "khepera")]
pub(crate) struct Args {}
