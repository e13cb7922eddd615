//! Iterated polymatrix approximation (`ipa`) and the global Newton method (`gnm`) on
//! games of our own: seeded random games of the shapes of Gambit's 16 games of three or
//! more players, degenerate games (costs from `0..3`, so many ties), random 3-player
//! 5×5×5 and 4-player 4×4×4×4 games, and a game with known equilibria. Every reported
//! equilibrium of a completed run has max regret ≤ 1e-6 × the cost range; runs have
//! iteration budgets, not time budgets. (Gambit's own games are GPL and not copied here;
//! `examples/nplayer_check.rs --dir` runs them, see docs/validation.md.)

mod common;

use common::{ODD_ONE_OUT_EQUILIBRIA, SHAPES, odd_one_out, random_game, range};
use sweep_game::algo::{GlobalNewton, IteratedPolymatrix, max_regret, solver_by_name};
use sweep_game::prelude::*;

/// Polymatrix approximations per `ipa` solve.
const IPA_ITERATIONS: u64 = 2_000;
/// Predictor–corrector steps per `gnm` solve.
const GNM_ITERATIONS: u64 = 20_000;

/// Solves `g` within `iterations`: whether it completed. Every equilibrium of a completed
/// run must have regret ≤ 1e-6 of the range; an unfinished `ipa` run still reports its
/// best point.
fn check(g: &DenseGame, solver: &dyn Solver<DenseGame>, iterations: u64, what: &str) -> bool {
    let limits = Limits::default().with_max_iterations(iterations);
    let s = solver.solve(g, &limits).unwrap();
    if !s.is_complete() {
        assert!(
            matches!(
                s.termination,
                Termination::IterationLimit | Termination::Stalled
            ),
            "{what}: {:?}",
            s.termination
        );
        return false;
    }
    assert!(!s.equilibria.is_empty(), "{what}");
    for p in s.mixed() {
        let r = max_regret(g, &p, &Limits::default()).unwrap();
        assert!(r <= 1e-6 * range(g), "{what}: regret {r}");
    }
    true
}

/// Runs `solver` on `seeds` seeded games of each shape; how many completed.
fn run_shapes(
    shapes: &[&[usize]],
    levels: u32,
    seeds: u64,
    solver: &dyn Solver<DenseGame>,
    iterations: u64,
) -> usize {
    let mut complete = 0;
    for shape in shapes {
        for seed in 0..seeds {
            let g = random_game(shape, levels, seed);
            let what = format!("{} {shape:?} seed {seed}", solver.name());
            complete += usize::from(check(&g, solver, iterations, &what));
        }
    }
    complete
}

/// Runs `solver` on 8 random and 8 degenerate games of each of Gambit's shapes; the
/// number of completed runs of each kind must reach `min`.
fn gambits_shapes(solver: &dyn Solver<DenseGame>, iterations: u64, min: (usize, usize)) {
    let random = run_shapes(&SHAPES, 100, 8, solver, iterations);
    let degenerate = run_shapes(&SHAPES, 3, 8, solver, iterations);
    println!(
        "{}: random {random}/64, degenerate {degenerate}/64",
        solver.name()
    );
    assert!(
        random >= min.0 && degenerate >= min.1,
        "{random}/64, {degenerate}/64"
    );
}

#[test]
fn ipa_on_random_and_degenerate_games_of_gambits_shapes() {
    // 64 and 64 when measured
    gambits_shapes(&IteratedPolymatrix::default(), IPA_ITERATIONS, (62, 62));
}

#[test]
fn gnm_on_random_and_degenerate_games_of_gambits_shapes() {
    // 64 and 63 when measured (the other degenerate game stalls on all 4 paths)
    gambits_shapes(&GlobalNewton::default(), GNM_ITERATIONS, (62, 62));
}

#[test]
fn both_on_random_3_player_5x5x5_and_4_player_4x4x4x4_games() {
    let shapes: [&[usize]; 2] = [&[5, 5, 5], &[4, 4, 4, 4]];
    let ipa = run_shapes(
        &shapes,
        100,
        4,
        &IteratedPolymatrix::default(),
        IPA_ITERATIONS,
    );
    let gnm = run_shapes(&shapes, 100, 4, &GlobalNewton::default(), GNM_ITERATIONS);
    println!("5x5x5 and 4x4x4x4: ipa {ipa}/8, gnm {gnm}/8");
    assert!(ipa >= 7 && gnm >= 7, "ipa {ipa}/8, gnm {gnm}/8");
}

/// Whether `p` is one of the odd-one-out game's equilibria.
fn is_known(p: &MixedProfile) -> bool {
    let first: Vec<f64> = (0..3).map(|i| p.strategy(i)[0]).collect();
    ODD_ONE_OUT_EQUILIBRIA
        .iter()
        .any(|k| k.iter().zip(&first).all(|(a, b)| (a - b).abs() < 1e-6))
}

#[test]
fn known_equilibria_of_a_three_player_game() {
    let g = odd_one_out();
    for name in ["ipa", "gnm"] {
        let s = solver_by_name(name)
            .unwrap()
            .solve(&g, &Limits::default())
            .unwrap();
        assert!(s.is_complete(), "{name}: {s:?}");
        assert!(s.mixed().iter().all(is_known), "{name}: {s:?}");
    }
    // a path from λ = +∞ to −∞ crosses λ = 0 an odd number of times
    let s = GlobalNewton::default()
        .solve(&g, &Limits::default())
        .unwrap();
    assert_eq!(s.mixed().len() % 2, 1, "{s:?}");
}

#[test]
fn gnm_seeds_start_different_paths_and_a_callback_stops_the_search() {
    let g = random_game(&[3, 3, 3], 100, 5);
    let mut found = Vec::new();
    for seed in 0..6 {
        let s = GlobalNewton::with_seed(seed)
            .solve(&g, &Limits::default())
            .unwrap();
        assert!(s.is_complete(), "seed {seed}");
        for p in s.mixed() {
            if !found.iter().any(|q: &MixedProfile| q.distance(&p) < 1e-6) {
                found.push(p);
            }
        }
    }
    assert!(found.len() >= 2, "{}", found.len());
    let mut calls = 0;
    let s = GlobalNewton::default()
        .solve_with(&g, &Limits::default(), &mut |_| {
            calls += 1;
            Flow::Stop
        })
        .unwrap();
    assert_eq!((calls, s.termination), (1, Termination::Stopped));
}

#[test]
fn budgets_end_both_runs_deterministically() {
    let g = random_game(&[4, 4, 4], 100, 3);
    let limits = Limits::default().with_max_iterations(5);
    for solver in [
        Box::new(GlobalNewton::default()) as Box<dyn Solver<DenseGame>>,
        Box::new(IteratedPolymatrix::default()),
    ] {
        let a = solver.solve(&g, &limits).unwrap();
        let b = solver.solve(&g, &limits).unwrap();
        assert!(a.iterations <= 5, "{}: {a:?}", solver.name());
        assert_eq!(a.equilibria, b.equilibria, "{}", solver.name());
        assert_eq!(a.termination, b.termination, "{}", solver.name());
    }
}

#[test]
fn one_player_constant_and_single_action_games() {
    let games = [
        DenseGame::from_fn(ProfileSpace::new(&[3]).unwrap(), |_, p| {
            [2.0, 0.5, 1.0][p[0]]
        })
        .unwrap(),
        DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2]).unwrap(), |_, _| 4.0).unwrap(),
        random_game(&[1, 3, 2], 10, 7),
        random_game(&[2, 1, 1, 3], 10, 8),
    ];
    for (n, g) in games.iter().enumerate() {
        for name in ["ipa", "gnm"] {
            let s = solver_by_name(name)
                .unwrap()
                .solve(g, &Limits::default().with_max_iterations(GNM_ITERATIONS))
                .unwrap();
            assert!(
                s.is_complete() && !s.mixed().is_empty(),
                "{name} game {n}: {s:?}"
            );
            for p in s.mixed() {
                let r = max_regret(g, &p, &Limits::default()).unwrap();
                assert!(r <= 1e-6 * range(g).max(1.0), "{name} game {n}: {r}");
            }
        }
    }
}
