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
    // 60 of these 64 complete within the pivot budget when measured: on the others the
    // restarted paths converge only slowly (regret ~ mesh^-1/2) and the polish does not
    // find the support, the method's known weakness
    let complete = run_shapes(&SHAPES, 100, &SimplicialSubdivision::default());
    assert!(complete >= 59, "{complete}/64");
}

#[test]
fn degenerate_games_of_gambits_shapes() {
    // (62 of 64 within the pivot budget when measured; the same slow convergence)
    let complete = run_shapes(&SHAPES, 3, &SimplicialSubdivision::default());
    assert!(complete >= 60, "{complete}/64");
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
