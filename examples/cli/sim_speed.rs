//! The command line of `sim_speed`.

use clap::Parser;

/// The most robots: the arena is then 400 × 500 m and the robots take about 2 GB.
pub(crate) const MAX_ROBOTS: u64 = 1_000_000;

/// Simulation speed: N Kheperas running bump-and-turn in an empty arena scaled to keep
/// one robot per 2,000 cm².
#[derive(Debug, Parser)]
#[command(name = "sim_speed")]
pub(crate) struct Args {
    /// How many robots (1 to 1,000,000).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=MAX_ROBOTS))]
    pub(crate) robots: u64,
    /// Simulated seconds (> 0, at most 1e6).
    #[arg(long, default_value_t = 10.0, value_parser = |s: &str| crate::common::positive_at_most(s, 1e6))]
    pub(crate) seconds: f64,
    /// The seed of the start poses and of every noise stream.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Print one JSON object
    /// `{"robots", "seconds", "dt", "robot_steps_per_second", "real_time_factor"}`.
    #[arg(long)]
    pub(crate) json: bool,
}
