//! Time and memory of pure-equilibrium enumeration on random games.
//!
//! ```text
//! cargo run --release --example pure_scaling -- [PLAYERS ACTIONS]...
//! ```
//!
//! For each (players, actions) pair (default: 3 5, 6 5, 8 5, 10 3) it builds a random
//! game with integer costs 0..99 (seeded), solves it 20 times and prints the fastest
//! solve, the number of equilibria, the size of the cost tensor and the growth of the
//! process's peak resident memory during the solves (Linux `VmHWM`), and checks every
//! reported equilibrium with the regret verifier. A game beyond the solver's default
//! size limit is refused with the limit's message (exit 1); `--help` lists the usage.

#[path = "cli/pure_scaling.rs"]
mod cli;
#[allow(dead_code, reason = "shared by the examples; each uses a part")]
#[macro_use]
#[path = "cli/common.rs"]
mod common;

use std::process::ExitCode;
use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_game::algo::{PureNash, pure_regrets};
use sweep_game::{DenseGame, Limits, ProfileSpace, Solver};

fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn main() -> ExitCode {
    let args = <cli::Args as clap::Parser>::parse();
    let pairs = match args.pairs() {
        Ok(p) => p,
        Err(e) => <cli::Args as clap::CommandFactory>::command()
            .error(clap::error::ErrorKind::WrongNumberOfValues, e)
            .exit(),
    };
    for (n, k) in pairs {
        if let Err(e) = measure(n, k) {
            eprintln!("pure_scaling: {n} players x {k} actions: {e}");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}

/// Builds, solves and reports one random game of `n` players with `k` actions each.
fn measure(n: usize, k: usize) -> Result<(), sweep_game::Error> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let space = ProfileSpace::new(&vec![k; n])?;
    let profiles = space.len();
    let game = DenseGame::from_fn(space, |_, _| f64::from(rng.random_range(0..100u32)))?;
    let tensor_mib = (game.costs().len() * 8) as f64 / (1024.0 * 1024.0);
    let before = peak_rss_kib();
    let mut best = Duration::MAX;
    let mut found = Vec::new();
    for _ in 0..20 {
        let t0 = Instant::now();
        let s = PureNash.solve(&game, &Limits::default())?;
        best = best.min(t0.elapsed());
        found = s.pure();
    }
    let after = peak_rss_kib();
    for p in &found {
        assert!(pure_regrets(&game, p)?.iter().all(|&r| r == 0.0));
    }
    let growth = match (before, after) {
        (Some(b), Some(a)) => format!("{:.2} MiB", (a - b) as f64 / 1024.0),
        _ => "n/a".into(),
    };
    outln!(
        "{n} players x {k} actions: {profiles} profiles, {} equilibria, best solve {:.3} ms, \
         cost tensor {tensor_mib:.2} MiB, peak RSS growth during solves {growth}",
        found.len(),
        best.as_secs_f64() * 1e3
    );
    Ok(())
}
