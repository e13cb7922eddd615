//! The command line of `experiment`.

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// Experiments that scale out: run a grid of missions from a spec file, one JSON line
/// per run, a shard at a time on as many machines as you like; then merge the shards'
/// lines into tables with 95 % confidence intervals and SVG plots.
#[derive(Debug, Parser)]
#[command(name = "experiment")]
pub(crate) struct Args {
    /// What to do.
    #[command(subcommand)]
    pub(crate) command: Command,
}

/// The two steps.
#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Run the spec's runs (or one shard of them), writing one JSON line per run.
    Run {
        /// The spec file (JSON; see docs/experiments.md).
        #[arg(value_name = "SPEC.json")]
        spec: PathBuf,
        /// Run only the runs whose index % N == K - 1 (K counts from 1, as
        /// `$SLURM_ARRAY_TASK_ID` with `--array=1-N`). Default: every run.
        #[arg(long, value_name = "K/N")]
        shard: Option<crate::spec::Shard>,
        /// Write the lines to FILE instead of stdout.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Only print how many runs the spec and the shard have.
        #[arg(long)]
        count: bool,
    },
    /// Merge the lines of shards into tables and plots.
    Merge {
        /// The shards' files (`-` for stdin).
        #[arg(value_name = "SHARDS", required = true)]
        shards: Vec<PathBuf>,
        /// Write `summary.md`, `summary.json`, `coverage_WORLD.svg` and `makespan.svg` here.
        #[arg(long, value_name = "DIR")]
        dir: Option<PathBuf>,
        /// Print the summary as JSON instead of the Markdown table.
        #[arg(long)]
        json: bool,
    },
}
