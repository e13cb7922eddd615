//! Simplicial subdivision (`simpdiv`) on games of our own with the shapes of Gambit's 16
//! games of three or more players (2×2×2 … 2×2×2×2×2, 3×3×3, 8×2×2, 5×4×3, 3×3×3×3):
//! random games, degenerate games (costs from `0..3`, so many ties) and a game with a
//! known equilibrium. Every answer has max regret ≤ 1e-6 × the cost range. (Gambit's
//! own 16 games are GPL and not copied here; `examples/nplayer_check.rs --dir` runs them,
//! see docs/validation.md.)

mod common;

use common::{ODD_ONE_OUT_EQUILIBRIA, SHAPES, odd_one_out, random_game, range};
use sweep_game::algo::{SimplicialSubdivision, max_regret, solver_by_name};
use sweep_game::prelude::*;

/// The pivot budget of one solve: a count, not a time, so the tests pass or fail the
/// same on a loaded machine.
const ITERATIONS: u64 = 200_000;

/// Solves `g` within [`ITERATIONS`] pivots: whether it completed; a completed answer must have
/// regret ≤ 1e-6 of the range, an unfinished one is still reported (its best point).
fn check(g: &DenseGame, solver: &SimplicialSubdivision, what: &str) -> bool {
    let limits = Limits::default().with_max_iterations(ITERATIONS);
    let s = solver.solve(g, &limits).unwrap();
    assert_eq!(s.equilibria.len(), 1, "{what}");
    if !s.is_complete() {
        assert_eq!(s.termination, Termination::IterationLimit, "{what}");
        return false;
    }
    let r = max_regret(g, &s.mixed()[0], &Limits::default()).unwrap();
    assert!(r <= 1e-6 * range(g), "{what}: regret {r}");
    true
}

/// Runs `solver` on 8 seeded games of each shape; returns how many completed.
fn run_shapes(shapes: &[&[usize]], levels: u32, solver: &SimplicialSubdivision) -> usize {
    let mut complete = 0;
    for shape in shapes {
        for seed in 0..8 {
            let g = random_game(shape, levels, seed);
            complete += usize::from(check(&g, solver, &format!("{shape:?} seed {seed}")));
        }
    }
    complete
}

#[test]
fn random_games_of_gambits_shapes() {
    // (59 of 64 completed before the labels named a player's costliest played strategy:
    // the paths converged like mesh^-1/2)
    let complete = run_shapes(&SHAPES, 100, &SimplicialSubdivision::default());
    assert_eq!(complete, 64);
}

#[test]
fn degenerate_games_of_gambits_shapes() {
    // (62 of 64 before the costliest-strategy labels and the dropped grid units)
    let complete = run_shapes(&SHAPES, 3, &SimplicialSubdivision::default());
    assert_eq!(complete, 64);
}

/// Seeded 5×5×5 and 4×4×4×4 games, costs from `0..levels`: every one completes within
/// `budget` pivots at regret ≤ 1e-6 of the range; returns the pivots of the longest solve.
fn every_one_completes(levels: u32, seeds: u64, budget: u64) -> u64 {
    let mut longest = 0;
    for shape in [&[5, 5, 5][..], &[4, 4, 4, 4]] {
        for seed in 0..seeds {
            let g = random_game(shape, levels, seed);
            let limits = Limits::default().with_max_iterations(budget);
            let s = SimplicialSubdivision::default().solve(&g, &limits).unwrap();
            let what = format!("{shape:?} levels {levels} seed {seed}");
            assert!(s.is_complete(), "{what}: {:?}", s.termination);
            let r = max_regret(&g, &s.mixed()[0], &Limits::default()).unwrap();
            assert!(r <= 1e-6 * range(&g), "{what}: regret {r}");
            longest = longest.max(s.iterations);
        }
    }
    longest
}

#[test]
fn every_random_game_of_the_speed_shapes_completes() {
    // 200 + 200 games; the longest needs 208,041 pivots (4×4×4×4 seed 73). Before the
    // costliest-strategy labels, Gambit's `r3_5_4` and `r4_4_4` (and e.g. 4×4×4×4 seed
    // 63 here) did not finish in 10 s: the regret fell like mesh^-1/2, then like 1/m
    // with a few grid units stuck on strategies that were not best replies
    let longest = every_one_completes(100, 200, 250_000);
    assert!(longest > 100_000, "the budget is not slack: {longest}");
}

#[test]
fn every_degenerate_game_of_the_speed_shapes_completes() {
    // costs from 0..3: ties everywhere, equilibria that are not regular
    every_one_completes(3, 100, 250_000);
}

#[test]
fn the_grid_alone_on_small_random_games() {
    // without the polish, refinement alone reaches the tolerance (slower: see the docs)
    let shapes: [&[usize]; 2] = [&[2, 2, 2], &[2, 2, 2, 2]];
    let complete = run_shapes(&shapes, 100, &SimplicialSubdivision::grid_only(1e-6));
    assert_eq!(complete, 16);
}

#[test]
fn known_equilibrium_of_a_three_player_game() {
    let g = odd_one_out();
    let s = solver_by_name("simpdiv")
        .unwrap()
        .solve(&g, &Limits::default())
        .unwrap();
    let p = &s.mixed()[0];
    let first: Vec<f64> = (0..3).map(|i| p.strategy(i)[0]).collect();
    assert!(
        ODD_ONE_OUT_EQUILIBRIA
            .iter()
            .any(|k| k.iter().zip(&first).all(|(a, b)| (a - b).abs() < 1e-6)),
        "{first:?}"
    );
}

#[test]
fn a_time_budget_ends_the_run_with_its_best_point() {
    let g = random_game(&[5, 4, 3], 100, 1);
    let solver = SimplicialSubdivision::grid_only(1e-15);
    let s = solver
        .solve(
            &g,
            &Limits::default().with_time_limit(std::time::Duration::from_millis(20)),
        )
        .unwrap();
    assert!(
        matches!(
            s.termination,
            Termination::TimeLimit | Termination::Stalled | Termination::Complete
        ),
        "{:?}",
        s.termination
    );
    assert_eq!(s.equilibria.len(), 1);
}
