//! The command line of `pure_scaling`.

use clap::Parser;

/// Time and memory of pure-equilibrium enumeration on random games (seeded).
#[derive(Debug, Parser)]
#[command(name = "pure_scaling")]
pub(crate) struct Args {
    /// Pairs of PLAYERS ACTIONS (default: 3 5 6 5 8 5 10 3); each 1 to 64.
    #[arg(value_name = "PLAYERS ACTIONS", value_parser = clap::value_parser!(u16).range(1..=64))]
    pub(crate) sizes: Vec<u16>,
}

impl Args {
    /// The (players, actions) pairs asked for, or the defaults.
    ///
    /// # Errors
    ///
    /// A message when an odd count of numbers was given.
    pub(crate) fn pairs(&self) -> Result<Vec<(usize, usize)>, String> {
        if self.sizes.is_empty() {
            return Ok(vec![(3, 5), (6, 5), (8, 5), (10, 3)]);
        }
        if self.sizes.len() % 2 == 1 {
            return Err(format!(
                "{} numbers given: expected pairs of PLAYERS ACTIONS",
                self.sizes.len()
            ));
        }
        Ok(self
            .sizes
            .chunks_exact(2)
            .map(|c| (usize::from(c[0]), usize::from(c[1])))
            .collect())
    }
}
