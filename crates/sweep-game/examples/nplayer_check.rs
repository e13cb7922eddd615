//! Runs the N-player methods on seeded random games and prints how often each reaches
//! an equilibrium and its worst regret (relative to the cost range), and the time.
//!
//! ```text
//! cargo run --release -p sweep-game --example nplayer_check -- [GAMES] [PLAYERS] [ACTIONS] [LEVELS]
//! ```

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_game::algo::{max_regret, solver_by_name};
use sweep_game::prelude::*;

fn main() -> Result<(), Error> {
    let arg = |i: usize, d: usize| -> usize {
        std::env::args()
            .nth(i)
            .and_then(|a| a.parse().ok())
            .unwrap_or(d)
    };
    let (games, n, k, levels) = (arg(1, 50), arg(2, 3), arg(3, 3), arg(4, 100));
    for method in ["liap", "logit"] {
        let solver = solver_by_name(method).expect("known");
        let (mut complete, mut worst, mut total) = (0, 0.0_f64, 0.0);
        for seed in 0..games as u64 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let g = DenseGame::from_fn(ProfileSpace::new(&vec![k; n])?, |_, _| {
                rng.random_range(0..levels) as f64
            })?;
            let max = g.costs().iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let min = g.costs().iter().copied().fold(f64::INFINITY, f64::min);
            let t = Instant::now();
            let s = solver.solve(&g, &Limits::default())?;
            total += t.elapsed().as_secs_f64();
            if s.is_complete() {
                complete += 1;
                for p in s.mixed() {
                    worst = worst.max(max_regret(&g, &p, &Limits::default())? / (max - min));
                }
            } else {
                println!("{method}: seed {seed} {:?}", s.termination);
            }
        }
        println!(
            "{method}: {complete}/{games} complete, worst relative regret {worst:.1e}, {total:.3} s"
        );
    }
    Ok(())
}
