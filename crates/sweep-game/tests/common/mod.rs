//! Games shared by the N-player method tests: seeded random games of the shapes of
//! Gambit's 16 games of three or more players, and the cost range.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_game::prelude::*;

/// The shapes of Gambit's 16 games of three or more players (2×2×2 … 2×2×2×2×2, 3×3×3,
/// 8×2×2, 5×4×3, 3×3×3×3), and 4×4×4.
pub(crate) const SHAPES: [&[usize]; 8] = [
    &[2, 2, 2],
    &[2, 2, 2, 2],
    &[2, 2, 2, 2, 2],
    &[3, 3, 3],
    &[8, 2, 2],
    &[5, 4, 3],
    &[3, 3, 3, 3],
    &[4, 4, 4],
];

/// A game of `actions` with every cost drawn from `0..levels` (few levels: many ties).
pub(crate) fn random_game(actions: &[usize], levels: u32, seed: u64) -> DenseGame {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    DenseGame::from_fn(ProfileSpace::new(actions).unwrap(), |_, _| {
        f64::from(rng.random_range(0..levels))
    })
    .unwrap()
}

/// Max cost − min cost.
pub(crate) fn range(g: &DenseGame) -> f64 {
    let max = g.costs().iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = g.costs().iter().copied().fold(f64::INFINITY, f64::min);
    max - min
}

/// The odd-one-out game: three players pay 1 when alone on their action, player 2 pays
/// 0.5 more for action 1. Its equilibria: (0,0,0), (1,1,1), and P(action 0) =
/// (1/4, 1/4, 3/4).
pub(crate) fn odd_one_out() -> DenseGame {
    DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2]).unwrap(), |i, p| {
        let alone = p.iter().filter(|&&a| a == p[i]).count() == 1;
        f64::from(u8::from(alone)) + if i == 2 && p[2] == 1 { 0.5 } else { 0.0 }
    })
    .unwrap()
}

/// The probability of action 0 of each player of the odd-one-out game's equilibria.
pub(crate) const ODD_ONE_OUT_EQUILIBRIA: [[f64; 3]; 3] =
    [[1.0, 1.0, 1.0], [0.0, 0.0, 0.0], [0.25, 0.25, 0.75]];
