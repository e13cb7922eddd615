//! Criterion benches for `sweep-game`: pure-equilibrium enumeration on random games of
//! (players × actions) = (3 × 5), (6 × 5), (8 × 5), (10 × 3), and the shared-reward
//! assignment solver on 100 players × 1,000 targets.
//!
//! Run with `cargo bench --bench game`.

#![allow(
    missing_docs,
    reason = "criterion's macros generate undocumented items"
)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_game::algo::{PureNash, SharedRewardAssignment};
use sweep_game::{DenseGame, Limits, ProfileSpace, SharedRewardAction, SharedRewardGame, Solver};

fn random_game(players: usize, actions: usize, seed: u64) -> DenseGame {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let space = ProfileSpace::new(&vec![actions; players]).expect("small game");
    DenseGame::from_fn(space, |_, _| f64::from(rng.random_range(0..100u32))).expect("finite")
}

fn random_shared_reward(players: usize, targets: usize, seed: u64) -> SharedRewardGame {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let actions = (0..players)
        .map(|_| {
            let mut list = vec![SharedRewardAction::idle(0.0)];
            list.extend(
                (0..targets).map(|t| SharedRewardAction::reaching(rng.random_range(0.0..100.0), t)),
            );
            list
        })
        .collect();
    SharedRewardGame::new(actions, targets, 50.0).expect("valid game")
}

fn pure_enumeration(c: &mut Criterion) {
    let mut group = c.benchmark_group("pure_nash");
    for (n, k) in [(3, 5), (6, 5), (8, 5), (10, 3)] {
        let game = random_game(n, k, 7);
        let limits = Limits::default();
        group.bench_function(format!("{n}x{k}"), |b| {
            b.iter(|| PureNash.solve(black_box(&game), &limits).expect("solvable"));
        });
    }
    group.finish();
}

fn assignment(c: &mut Criterion) {
    let mut group = c.benchmark_group("shared_reward_assignment");
    let game = random_shared_reward(100, 1000, 11);
    let limits = Limits::default();
    group.bench_function("100x1000", |b| {
        b.iter(|| {
            SharedRewardAssignment
                .solve(black_box(&game), &limits)
                .expect("solvable")
        });
    });
    group.finish();
}

criterion_group!(benches, pure_enumeration, assignment);
criterion_main!(benches);
