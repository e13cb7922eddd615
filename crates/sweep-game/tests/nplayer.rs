//! The N-player methods (Lyapunov descent, the logit tracer) on games of our own: random
//! games, degenerate games (small integer costs, so many ties) and games with known
//! equilibria. Every profile reported as an equilibrium has max regret ≤ 1e-6 × the
//! cost range.

use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_game::algo::{Liapunov, LogitQre, max_regret};
use sweep_game::prelude::*;
#[allow(
    dead_code,
    reason = "the shared games module; this file uses one of its items"
)]
mod common;
#[allow(
    dead_code,
    reason = "the shared strategies; this file uses some of them"
)]
#[path = "common/strategies.rs"]
mod strategies;
use common::range;
use strategies::arb_game;

fn check_all(g: &DenseGame, s: &Solution) -> Result<(), TestCaseError> {
    prop_assert!(!s.equilibria.is_empty());
    for p in s.mixed() {
        let r = max_regret(g, &p, &Limits::default()).unwrap();
        prop_assert!(r <= 1e-6 * range(g), "regret {} ({:?})", r, s.termination);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, rng_seed: proptest::test_runner::RngSeed::Fixed(12), ..ProptestConfig::default() })]

    #[test]
    fn liap_is_deterministic(g in arb_game(3..=4, 2..=4, 128, 0..100), seed in 0u64..1000) {
        let mut solver = Liapunov::default();
        solver.seed = seed;
        let a = solver.solve(&g, &Limits::default()).unwrap();
        let b = solver.solve(&g, &Limits::default()).unwrap();
        prop_assert_eq!(a.equilibria, b.equilibria);
    }

}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, rng_seed: proptest::test_runner::RngSeed::Fixed(12), ..ProptestConfig::default() })]

    /// The logit answer is the end of the branch it traces: a pure trace (no polish at
    /// all), followed until its own regret is 1e-9 of the range, ends within 1e-4 of it.
    #[test]
    fn logit_returns_the_end_of_its_branch(g in arb_game(3..=4, 2..=4, 128, 0..100)) {
        let fine = LogitQre::default().solve(&g, &Limits::default()).unwrap();
        check_all(&g, &fine)?;
        let pure_trace = LogitQre { polish_from: 0.0, pure_fallback: false, ..LogitQre::default() }
            .solve(&g, &Limits::default())
            .unwrap();
        prop_assume!(pure_trace.is_complete());
        let (f, c) = (&fine.mixed()[0], &pure_trace.mixed()[0]);
        prop_assert!(f.distance(c) <= 1e-4, "fine {:?} trace {:?}", f, c);
    }
}

/// Three players pay 1 when alone on their action; player 2 pays 0.5 more for action 1.
/// Its equilibria: (0,0,0), (1,1,1), and P(action 0) = (1/4, 1/4, 3/4).
fn odd_one_out() -> DenseGame {
    DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2]).unwrap(), |i, p| {
        let alone = p.iter().filter(|&&a| a == p[i]).count() == 1;
        f64::from(u8::from(alone)) + if i == 2 && p[2] == 1 { 0.5 } else { 0.0 }
    })
    .unwrap()
}

#[test]
fn liap_finds_the_known_equilibria_of_a_three_player_game() {
    let g = odd_one_out();
    let s = Liapunov::with_starts(40)
        .solve(&g, &Limits::default())
        .unwrap();
    let known = [[1.0, 1.0, 1.0], [0.0, 0.0, 0.0], [0.25, 0.25, 0.75]];
    let mut hit = [false; 3];
    for p in s.mixed() {
        let first: Vec<f64> = (0..3).map(|i| p.strategy(i)[0]).collect();
        let k = known
            .iter()
            .position(|k| k.iter().zip(&first).all(|(a, b)| (a - b).abs() < 1e-6));
        let k = k.unwrap_or_else(|| panic!("{first:?} is none of the known equilibria"));
        hit[k] = true;
    }
    assert_eq!(hit, [true; 3], "40 starts reach all three");
}

#[test]
fn liap_stops_on_its_iteration_budget() {
    let g = odd_one_out();
    let s = Liapunov::default()
        .solve(&g, &Limits::default().with_max_iterations(1))
        .unwrap();
    assert_eq!(s.termination, Termination::IterationLimit);
}

/// Lyapunov descent on 40 seeded random games, with costs from `0..levels`: every
/// reported equilibrium has tiny regret, and at least 36 of the 40 runs reach one (a run
/// whose every start ends in a local minimum of L reports `Stalled`).
fn liap_on_random_games(players: usize, actions: usize, levels: u32) {
    let mut complete = 0;
    for seed in 0..40 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let g = DenseGame::from_fn(
            ProfileSpace::new(&vec![actions; players]).unwrap(),
            |_, _| f64::from(rng.random_range(0..levels)),
        )
        .unwrap();
        let s = Liapunov::default().solve(&g, &Limits::default()).unwrap();
        if s.is_complete() {
            complete += 1;
            check_all(&g, &s).unwrap();
        } else {
            assert_eq!(s.termination, Termination::Stalled);
        }
    }
    assert!(complete >= 36, "{complete}/40");
}

#[test]
fn liap_on_random_three_player_games() {
    liap_on_random_games(3, 3, 100);
}

#[test]
fn liap_on_degenerate_four_player_games() {
    liap_on_random_games(4, 2, 3);
}
