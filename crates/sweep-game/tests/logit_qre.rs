//! The N-player logit QRE tracer returns ε-equilibria with honestly measured regret.

#[allow(
    dead_code,
    reason = "the shared games module; this file uses two of its items"
)]
mod common;

use common::{random_game, range};
use proptest::prelude::*;
use sweep_game::algo::{LogitQre, VertexEnumeration, max_regret};
use sweep_game::prelude::*;
#[allow(
    dead_code,
    reason = "the shared strategies; this file uses some of them"
)]
#[path = "common/strategies.rs"]
mod strategies;
use strategies::arb_game;

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(64), ..ProptestConfig::default() })]

    #[test]
    fn qre_reaches_an_epsilon_equilibrium(g in arb_game(2..=5, 1..=4, 400, 0..100)) {
        let limits = Limits::default();
        let solver = LogitQre::default();
        let s = solver.solve(&g, &limits).unwrap();
        prop_assert_eq!(s.equilibria.len(), 1);
        let Equilibrium::Mixed { profile, regret } = &s.equilibria[0] else {
            panic!("the tracer reports a mixed profile");
        };
        let max = g.costs().iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = g.costs().iter().copied().fold(f64::INFINITY, f64::min);
        prop_assert_eq!(*regret, max_regret(&g, profile, &limits).unwrap());
        prop_assert!(s.is_complete(), "{:?} with regret {}", s.termination, regret);
        prop_assert!(*regret <= solver.tolerance * (max - min));
    }
}

#[test]
fn qre_on_two_player_games_lands_on_an_enummixed_equilibrium() {
    // battle of the sexes: the logit branch selects one of the three equilibria
    let g = DenseGame::from_bimatrix(
        &[vec![-2.0, 0.0], vec![0.0, -1.0]],
        &[vec![-1.0, 0.0], vec![0.0, -2.0]],
    )
    .unwrap();
    let s = LogitQre::default().solve(&g, &Limits::default()).unwrap();
    let q = s.mixed()[0].clone();
    let all = VertexEnumeration
        .solve(&g, &Limits::default())
        .unwrap()
        .mixed();
    assert!(all.iter().any(|p| p.distance(&q) < 1e-6), "{q:?}");
}

#[test]
fn a_trace_whose_step_no_longer_moves_it_ends() {
    // 3 players × 4 actions, seed 142 of `nplayer_check`: at λ ≈ 7.2e5 (regret 3.7e-7 of
    // the range) the step that converges, 1.1e-10, no longer changes λ in floating
    // point; the trace repeated that point forever (no budget ended it). Now the step
    // floor is relative to |z|: the trace stalls there, the polish of its end completes.
    let g = random_game(&[4, 4, 4], 100, 142);
    let limits = Limits::default().with_max_iterations(10_000);
    let s = LogitQre::default().solve(&g, &limits).unwrap();
    assert!(
        s.is_complete(),
        "{:?} after {}",
        s.termination,
        s.iterations
    );
    assert!(s.iterations < 1_000, "{}", s.iterations);
    let r = max_regret(&g, &s.mixed()[0], &limits).unwrap();
    assert!(r <= 1e-9 * range(&g), "{r}");
}

#[test]
fn a_trace_that_leaves_the_branch_is_traced_again_carefully() {
    // seeds 38 (3 × 3) and 126 (3 × 4) of `nplayer_check`: the usual step control
    // (steps doubling up to ~100) follows seed 38's branch over a fold at λ ≈ 489 and
    // back down, then a long step jumps onto the branch's first sheet, which it follows
    // backwards through the centroid to λ ≈ −1.5e6, where the step collapses (regret 0.31
    // of the range). The second trace, at most ~10° of turn per step and a first
    // correction of at most 0.3 h, stays on the branch to its end.
    let no_fallback = LogitQre {
        pure_fallback: false,
        ..LogitQre::default()
    };
    for (actions, seed) in [(&[3, 3, 3][..], 38), (&[4, 4, 4][..], 126)] {
        let g = random_game(actions, 100, seed);
        let limits = Limits::default().with_max_iterations(10_000);
        let s = no_fallback.solve(&g, &limits).unwrap();
        assert!(
            s.is_complete(),
            "seed {seed}: {:?} after {}",
            s.termination,
            s.iterations
        );
        let r = max_regret(&g, &s.mixed()[0], &limits).unwrap();
        assert!(r <= 1e-9 * range(&g), "seed {seed}: {r}");
    }
}
