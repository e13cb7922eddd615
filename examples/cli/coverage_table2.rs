//! The command line of `coverage_table2`.

use clap::{Parser, ValueEnum};
use std::path::PathBuf;

/// The most runs per (arena, strategy, start).
pub(crate) const MAX_RUNS: usize = 10_000;

/// Which start poses to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Starts {
    /// Random poses, the centre and near a wall (tests every claim).
    All,
    /// Random poses only (the start-point claims are then not tested).
    Random,
}

/// The paper's Table 2 experiment: a Khepera II covering four arenas with every
/// coverage strategy, R seeds per arena, strategy and start; tests the paper's claims.
#[derive(Debug, Parser)]
#[command(name = "coverage_table2")]
pub(crate) struct Args {
    /// Runs (seeds) per arena, strategy and start (2 to 10,000).
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(2..=MAX_RUNS as u64))]
    pub(crate) runs: u64,
    /// Simulated seconds of each run (> 0, at most 3600).
    #[arg(long, default_value_t = 60.0, value_parser = |s: &str| crate::common::positive_at_most(s, 3600.0))]
    pub(crate) seconds: f64,
    /// Print one JSON object (rows, claims, timing) instead of the table; no progress bar.
    #[arg(long)]
    pub(crate) json: bool,
    /// The folder of the pictures, or `none` to skip them.
    #[arg(long, value_name = "DIR|none", default_value = "coverage_table2")]
    pub(crate) pictures: String,
    /// Which start poses to run.
    #[arg(long, value_enum, default_value_t = Starts::All)]
    pub(crate) starts: Starts,
    /// Also draw the table as an SVG chart: per arena and strategy, the mean area of
    /// the random starts with its 95 % CI, the paper's value beside it.
    #[arg(long, value_name = "FILE")]
    pub(crate) svg: Option<PathBuf>,
    /// Run only these strategies (names as the table prints them, comma-separated,
    /// e.g. `--strategies "random walk,hybrid spiral"`); default every one. A claim
    /// whose strategies are left out is reported as not tested.
    #[arg(long, value_name = "NAME,NAME", value_delimiter = ',')]
    pub(crate) strategies: Vec<String>,
}

impl Args {
    /// The pictures' folder, `None` for `--pictures none`.
    pub(crate) fn pictures_dir(&self) -> Option<PathBuf> {
        (self.pictures != "none").then(|| PathBuf::from(&self.pictures))
    }
}
