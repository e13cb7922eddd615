//! The command line of `world_check`.

use clap::Parser;
use std::path::PathBuf;

/// Checks a world file: prints a one-line summary of a valid world and its warnings
/// (furniture blocking a door or filling a goal, goals cut off) and exits 0, or the
/// validation error (naming the offending object) and exits 1.
#[derive(Debug, Parser)]
#[command(name = "world_check")]
pub(crate) struct Args {
    /// The world file (JSON, see docs/world-format.md).
    #[arg(value_name = "FILE.json")]
    pub(crate) file: PathBuf,
    /// Exit 1 when the world has warnings too.
    #[arg(long)]
    pub(crate) deny_warnings: bool,
}
