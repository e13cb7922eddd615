//! Budgets: every exhaustive method ends with an error naming the budget and carrying
//! what it found; the callback sees each equilibrium as it is found.

use std::time::Duration;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_game::algo::{PureNash, SupportEnumeration, TeamOptimum, VertexEnumeration};
use sweep_game::prelude::*;
use sweep_game::{Budget, Equilibrium};

fn random_game(actions: &[usize], seed: u64) -> DenseGame {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    DenseGame::from_fn(ProfileSpace::new(actions).unwrap(), |_, _| {
        f64::from(rng.random_range(0..100u8))
    })
    .unwrap()
}

/// A coordination game with `k` pure equilibria and many mixed ones.
fn coordination(k: usize) -> DenseGame {
    DenseGame::from_fn(ProfileSpace::new(&[k, k]).unwrap(), |_, p| {
        if p[0] == p[1] { -1.0 } else { 0.0 }
    })
    .unwrap()
}

#[test]
fn a_16x16_game_ends_within_a_time_budget() {
    let g = random_game(&[16, 16], 1);
    let limits = Limits::default().with_time_limit(Duration::from_millis(200));
    for solver in [
        &VertexEnumeration as &dyn Solver<DenseGame>,
        &SupportEnumeration,
    ] {
        match solver.solve(&g, &limits) {
            Err(Error::BudgetExhausted {
                method,
                budget: Budget::Time(t),
                elapsed,
                ..
            }) => {
                assert_eq!(method, solver.name());
                assert_eq!(t, Duration::from_millis(200));
                assert!(elapsed < Duration::from_secs(5), "{elapsed:?}");
            }
            other => panic!(
                "{}: expected the time budget to run out, got {other:?}",
                solver.name()
            ),
        }
    }
}

#[test]
fn the_error_carries_what_was_found_and_the_callback_saw_it_first() {
    let g = coordination(6);
    let complete = SupportEnumeration.solve(&g, &Limits::default()).unwrap();
    assert!(complete.equilibria.len() > 6);
    let mut seen: Vec<Equilibrium> = Vec::new();
    // support sizes 1 and 2: 36 + 225 pairs, so the pure equilibria are all found
    let limits = Limits::default().with_max_iterations(100);
    let err = SupportEnumeration
        .solve_with(&g, &limits, &mut |e| {
            seen.push(e.clone());
            Flow::Continue
        })
        .unwrap_err();
    let Error::BudgetExhausted {
        budget: Budget::Iterations(100),
        iterations,
        found,
        ..
    } = &err
    else {
        panic!("expected the iteration budget to run out, got {err:?}");
    };
    assert_eq!(*iterations, 100);
    assert_eq!(found, &seen);
    assert!(found.len() >= 6, "{}", found.len());
    for e in found {
        assert!(complete.equilibria.contains(e));
    }
    let message = err.to_string();
    assert!(
        message.contains("iteration budget (100 iterations)"),
        "{message}"
    );
    assert!(
        message.contains(&format!("{} equilibria found so far", found.len())),
        "{message}"
    );
}

#[test]
fn pure_and_team_enumeration_check_the_budgets() {
    let g = random_game(&[8, 8, 8, 8], 2);
    let limits = Limits::default().with_max_iterations(1000);
    assert!(matches!(
        PureNash.solve(&g, &limits),
        Err(Error::BudgetExhausted { method: "pure", .. })
    ));
    assert!(matches!(
        TeamOptimum.solve(&g, &limits),
        Err(Error::BudgetExhausted { method: "team", .. })
    ));
    assert!(
        TeamOptimum
            .solve(&g, &Limits::default())
            .unwrap()
            .is_complete()
    );
}
