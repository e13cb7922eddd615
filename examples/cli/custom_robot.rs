//! The command line of `custom_robot`.

use clap::Parser;

/// The paper's office mission with a robot written in the example (a disc with five
/// proximity sensors) instead of the Khepera model.
#[derive(Debug, Parser)]
#[command(name = "custom_robot")]
pub(crate) struct Args {
    /// The seed of everything random (doors, noise, behaviours).
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
}
