//! Correlated equilibria by LP: the answer obeys every obedience constraint, every Nash
//! equilibrium is a correlated equilibrium, and the LP is optimal over sets that nest
//! (Nash ⊆ correlated ⊆ coarse correlated). The zero-sum LP agrees with vertex
//! enumeration.

use proptest::prelude::*;
use sweep_game::algo::{
    CeObjective, CorrelatedLp, PureNash, VertexEnumeration, ZeroSumLp, correlated_violation,
    max_regret,
};
use sweep_game::prelude::*;
use sweep_game::{Correlated, Equilibrium};
#[allow(
    dead_code,
    reason = "the shared strategies; this file uses some of them"
)]
#[path = "common/strategies.rs"]
mod strategies;
use strategies::{arb_game, arb_integer_bimatrix};

fn solve_ce(g: &DenseGame, solver: CorrelatedLp) -> Correlated {
    let s = solver.solve(g, &Limits::default()).unwrap();
    assert!(s.is_complete());
    match &s.equilibria[..] {
        [Equilibrium::Correlated(c)] => c.clone(),
        other => panic!("expected one correlated equilibrium, got {other:?}"),
    }
}

/// Expected total (or one player's) cost under a correlated distribution.
fn expected_cost(g: &DenseGame, ce: &Correlated, player: Option<usize>) -> f64 {
    ce.profiles
        .iter()
        .zip(&ce.probabilities)
        .map(|(p, w)| {
            w * match player {
                Some(i) => g.cost(i, p),
                None => (0..g.num_players()).map(|i| g.cost(i, p)).sum(),
            }
        })
        .sum()
}

/// The product distribution of a mixed profile.
fn product(g: &DenseGame, m: &MixedProfile) -> Correlated {
    let mut profiles = Vec::new();
    let mut probabilities = Vec::new();
    for p in g.space() {
        let w: f64 = p
            .iter()
            .enumerate()
            .map(|(i, &a)| m.strategy(i)[a])
            .product();
        if w > 0.0 {
            profiles.push(p);
            probabilities.push(w);
        }
    }
    let mut c = solve_ce(g, CorrelatedLp::default());
    c.profiles = profiles;
    c.probabilities = probabilities;
    c
}

fn range(g: &DenseGame) -> f64 {
    let max = g.costs().iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = g.costs().iter().copied().fold(f64::INFINITY, f64::min);
    (max - min).max(1.0)
}

proptest! {
    #![proptest_config(strategies::proptest_config(64))]

    #[test]
    fn the_lp_answer_obeys_every_constraint_and_is_optimal(g in arb_game(2..=4, 1..=4, 256, 0..20)) {
        let l = Limits::default();
        let ce = solve_ce(&g, CorrelatedLp::default());
        let total: f64 = ce.probabilities.iter().sum();
        prop_assert!((total - 1.0).abs() < 1e-9);
        prop_assert!(ce.probabilities.iter().all(|&w| w > 0.0));
        let v = correlated_violation(&g, &ce, false, &l).unwrap();
        prop_assert!(v <= 1e-7 * range(&g), "violation {}", v);
        prop_assert!((v - ce.max_violation).abs() <= 1e-9 * range(&g));
        // every pure Nash equilibrium is a CE, so none has lower total cost
        for p in PureNash.solve(&g, &l).unwrap().pure() {
            let nash = MixedProfile::pure(&g, &p).unwrap();
            let as_ce = product(&g, &nash);
            prop_assert!(correlated_violation(&g, &as_ce, false, &l).unwrap() <= 1e-12);
            prop_assert!(expected_cost(&g, &ce, None) <= expected_cost(&g, &as_ce, None) + 1e-7 * range(&g));
        }
        // CE ⊆ CCE: the coarse optimum is at least as good, and obeys its constraints
        let cce = solve_ce(&g, CorrelatedLp::coarse());
        prop_assert!(correlated_violation(&g, &cce, true, &l).unwrap() <= 1e-7 * range(&g));
        prop_assert!(expected_cost(&g, &cce, None) <= expected_cost(&g, &ce, None) + 1e-7 * range(&g));
        // a player's own objective serves it at least as well as welfare does
        let mine = solve_ce(&g, CorrelatedLp::maximising(CeObjective::Player(0)));
        prop_assert!(expected_cost(&g, &mine, Some(0)) <= expected_cost(&g, &ce, Some(0)) + 1e-7 * range(&g));
    }

    #[test]
    fn every_mixed_nash_equilibrium_is_a_correlated_equilibrium(g in arb_integer_bimatrix(-10..10)) {
        let l = Limits::default();
        let ce = solve_ce(&g, CorrelatedLp::default());
        for m in VertexEnumeration.solve(&g, &l).unwrap().mixed() {
            let as_ce = product(&g, &m);
            prop_assert!(correlated_violation(&g, &as_ce, false, &l).unwrap() <= 1e-9 * range(&g));
            prop_assert!(expected_cost(&g, &ce, None) <= expected_cost(&g, &as_ce, None) + 1e-7 * range(&g));
        }
    }

    #[test]
    fn the_zero_sum_lp_finds_an_equilibrium_of_the_game_value(g in arb_integer_bimatrix(-10..10)) {
        let zs = DenseGame::from_fn(g.space().clone(), |i, p| {
            if i == 0 { g.cost(0, p) } else { 3.0 - g.cost(0, p) }
        }).unwrap();
        let l = Limits::default();
        let s = ZeroSumLp.solve(&zs, &l).unwrap();
        let eq = &s.mixed()[0];
        prop_assert!(max_regret(&zs, eq, &l).unwrap() <= 1e-7 * range(&zs));
        let value = |m: &MixedProfile| -> f64 {
            zs.space().iter().map(|p| {
                zs.cost(0, &p) * m.strategy(0)[p[0]] * m.strategy(1)[p[1]]
            }).sum()
        };
        for m in VertexEnumeration.solve(&zs, &l).unwrap().mixed() {
            prop_assert!((value(&m) - value(eq)).abs() <= 1e-7 * range(&zs));
        }
    }
}

#[test]
fn the_zero_sum_lp_refuses_other_games() {
    let pd = DenseGame::from_bimatrix(
        &[vec![1.0, 3.0], vec![0.0, 2.0]],
        &[vec![1.0, 0.0], vec![3.0, 2.0]],
    )
    .unwrap();
    assert!(matches!(
        ZeroSumLp.solve(&pd, &Limits::default()),
        Err(Error::NotConstantSum { .. })
    ));
}

#[test]
fn chicken_has_a_correlated_equilibrium_better_than_any_nash() {
    // costs; 0 = swerve, 1 = dare. Nash: (0,1), (1,0), and a mix with welfare -?; the
    // welfare-optimal CE puts weight on (0,0)
    let g = DenseGame::from_bimatrix(
        &[vec![0.0, 1.0], vec![-1.0, 10.0]],
        &[vec![0.0, -1.0], vec![1.0, 10.0]],
    )
    .unwrap();
    let ce = solve_ce(&g, CorrelatedLp::default());
    assert!(ce.profiles.contains(&vec![0, 0]), "{ce:?}");
    assert!(!ce.profiles.contains(&vec![1, 1]));
    // a player's own objective: player 0 is recommended to dare more often
    let mine = solve_ce(&g, CorrelatedLp::maximising(CeObjective::Player(0)));
    assert!(expected_cost(&g, &mine, Some(0)) < expected_cost(&g, &ce, Some(0)));
}
