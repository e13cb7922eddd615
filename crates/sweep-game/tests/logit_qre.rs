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
    let (_, iterations) = solved_to_tolerance(&LogitQre::default(), &g, "seed 142");
    assert!(iterations < 1_000, "{iterations}");
}

/// Solves `g` by `solver` within 10,000 steps, asserting that it completes at a regret
/// of at most 1e-9 of the range; the profile and the steps.
#[track_caller]
fn solved_to_tolerance(solver: &LogitQre, g: &DenseGame, what: &str) -> (MixedProfile, u64) {
    let limits = Limits::default().with_max_iterations(10_000);
    let s = solver.solve(g, &limits).unwrap();
    assert!(
        s.is_complete(),
        "{what}: {:?} after {}",
        s.termination,
        s.iterations
    );
    let p = s.mixed()[0].clone();
    let r = max_regret(g, &p, &limits).unwrap();
    assert!(r <= 1e-9 * range(g), "{what}: {r}");
    (p, s.iterations)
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
        solved_to_tolerance(&no_fallback, &g, &format!("seed {seed}"));
    }
}

#[test]
fn a_trace_ending_on_a_segment_of_equilibria_converges_to_its_limit() {
    // 3 players × 4 actions, seed 101 of `nplayer_check`: the branch ends on a segment
    // of equilibria (integer costs tie), where Newton's system on the support is
    // singular; the trace stalled at 2e-7 of the range, its end did not polish, and the
    // pure-equilibrium fallback answered another equilibrium, off the branch. The end is
    // now polished with minimum-norm steps and is the limit the branch approaches.
    let g = random_game(&[4, 4, 4], 100, 101);
    let (p, _) = solved_to_tolerance(&LogitQre::default(), &g, "seed 101");
    let limits = Limits::default();
    // the pure trace (no polish, no fallback) cut at growing λ comes ever closer to it,
    // as c / λ with one c (an answer off the branch's limit by δ would show as d ≈ δ
    // for large λ; the trace's end itself is 4.7e-7 from the answer and the stalled end,
    // polished from where it is rather than from the extrapolated limit, is 1e-6 off)
    let pure = LogitQre {
        polish_from: 0.0,
        pure_fallback: false,
        ..LogitQre::default()
    };
    let mut scaled = Vec::new();
    for max_lambda in [1e2, 1e3, 1e4, 1e5, 1e6] {
        let cut = LogitQre { max_lambda, ..pure }.solve(&g, &limits).unwrap();
        scaled.push(cut.mixed()[0].distance(&p) * max_lambda);
    }
    // d · λ: 0.505, 0.307, 0.395, 0.496, 0.496
    assert!(scaled.iter().all(|&c| c > 0.2 && c < 0.6), "{scaled:?}");
    assert!((scaled[4] / scaled[3] - 1.0).abs() < 0.05, "{scaled:?}");
}
