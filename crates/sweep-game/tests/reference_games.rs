//! Reference games with known answers, and bad input.

use approx::assert_relative_eq;
use sweep_game::algo::{
    BestResponseDynamics, LemkeHowson, PureNash, SelectionPolicy, SupportEnumeration, TeamOptimum,
    VertexEnumeration, max_regret, mixed_regrets, pure_regrets, select_pure_equilibrium,
};
use sweep_game::prelude::*;
use sweep_game::{SharedRewardAction, nfg};

fn limits() -> Limits {
    Limits::default()
}

fn prisoners_dilemma() -> DenseGame {
    // years in prison; 0 = silent, 1 = confess
    DenseGame::from_bimatrix(
        &[vec![1.0, 3.0], vec![0.0, 2.0]],
        &[vec![1.0, 0.0], vec![3.0, 2.0]],
    )
    .unwrap()
}

fn matching_pennies() -> DenseGame {
    DenseGame::from_bimatrix(
        &[vec![-1.0, 1.0], vec![1.0, -1.0]],
        &[vec![1.0, -1.0], vec![-1.0, 1.0]],
    )
    .unwrap()
}

fn battle_of_the_sexes() -> DenseGame {
    DenseGame::from_bimatrix(
        &[vec![-2.0, 0.0], vec![0.0, -1.0]],
        &[vec![-1.0, 0.0], vec![0.0, -2.0]],
    )
    .unwrap()
}

fn rock_paper_scissors() -> DenseGame {
    // cost = -payoff; rock 0, paper 1, scissors 2
    let win = |a: usize, b: usize| -> f64 {
        if a == b {
            0.0
        } else if (a + 3 - b) % 3 == 1 {
            -1.0
        } else {
            1.0
        }
    };
    DenseGame::from_fn(ProfileSpace::new(&[3, 3]).unwrap(), |i, p| {
        if i == 0 {
            win(p[0], p[1])
        } else {
            win(p[1], p[0])
        }
    })
    .unwrap()
}

/// Three players, two actions: a player pays 1 when in the minority (the only one on its
/// action), and player 2 pays 0.5 more for action 1. Worked by hand:
/// pure equilibria (0,0,0) and (1,1,1); a completely mixed equilibrium with
/// P(player 0 plays 0) = P(player 1 plays 0) = 1/4 and P(player 2 plays 0) = 3/4
/// (indifference: p1 + q = 1, p0 + q = 1, (1 - p)^2 = 0.5 + p^2).
fn biased_majority() -> DenseGame {
    DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2]).unwrap(), |i, p| {
        let same = p.iter().filter(|&&a| a == p[i]).count();
        let minority = if same == 1 { 1.0 } else { 0.0 };
        minority + if i == 2 && p[2] == 1 { 0.5 } else { 0.0 }
    })
    .unwrap()
}

fn all_mixed(g: &DenseGame) -> Vec<Vec<MixedProfile>> {
    vec![
        VertexEnumeration.solve(g, &limits()).unwrap().mixed(),
        SupportEnumeration.solve(g, &limits()).unwrap().mixed(),
        LemkeHowson::all().solve(g, &limits()).unwrap().mixed(),
    ]
}

fn assert_profile(p: &MixedProfile, expected: &[&[f64]]) {
    for (row, want) in p.probabilities().iter().zip(expected) {
        for (x, y) in row.iter().zip(want.iter()) {
            assert_relative_eq!(*x, *y, epsilon = 1e-12);
        }
    }
}

#[test]
fn prisoners_dilemma_has_one_equilibrium() {
    let g = prisoners_dilemma();
    assert_eq!(
        PureNash.solve(&g, &limits()).unwrap().pure(),
        vec![vec![1, 1]]
    );
    for list in all_mixed(&g) {
        assert_eq!(list.len(), 1);
        assert_eq!(list[0].as_pure(0.0), Some(vec![1, 1]));
    }
    // the team optimum (both silent) is not an equilibrium; selection picks the equilibrium
    let t = TeamOptimum.solve(&g, &limits()).unwrap();
    assert_eq!(t.pure(), vec![vec![0, 0]]);
    assert_eq!(pure_regrets(&g, &[0, 0]).unwrap(), vec![1.0, 1.0]);
    assert_eq!(
        select_pure_equilibrium(&g, SelectionPolicy::MinTeamCost, &limits()).unwrap(),
        Some(vec![1, 1])
    );
    let br = BestResponseDynamics::default()
        .solve(&g, &limits())
        .unwrap();
    assert_eq!(br.pure(), vec![vec![1, 1]]);
}

#[test]
fn matching_pennies_has_unique_half_half() {
    let g = matching_pennies();
    assert!(PureNash.solve(&g, &limits()).unwrap().equilibria.is_empty());
    for list in all_mixed(&g) {
        assert_eq!(list.len(), 1);
        assert_profile(&list[0], &[&[0.5, 0.5], &[0.5, 0.5]]);
    }
    for label in 0..4 {
        let s = LemkeHowson::from_label(label).solve(&g, &limits()).unwrap();
        assert_profile(&s.mixed()[0], &[&[0.5, 0.5], &[0.5, 0.5]]);
    }
    let br = BestResponseDynamics::default()
        .solve(&g, &limits())
        .unwrap();
    assert!(matches!(br.termination, Termination::Cycle { .. }));
}

#[test]
fn battle_of_the_sexes_has_two_pure_and_one_mixed() {
    let g = battle_of_the_sexes();
    assert_eq!(
        PureNash.solve(&g, &limits()).unwrap().pure(),
        vec![vec![0, 0], vec![1, 1]]
    );
    for list in all_mixed(&g) {
        assert_eq!(list.len(), 3);
        assert_profile(&list[0], &[&[0.0, 1.0], &[0.0, 1.0]]);
        assert_profile(
            &list[1],
            &[&[2.0 / 3.0, 1.0 / 3.0], &[1.0 / 3.0, 2.0 / 3.0]],
        );
        assert_profile(&list[2], &[&[1.0, 0.0], &[1.0, 0.0]]);
    }
    // label 0 (the row player's first action) leads to (0, 0) from the artificial start
    let s = LemkeHowson::from_label(0).solve(&g, &limits()).unwrap();
    assert_eq!(s.mixed()[0].as_pure(1e-12), Some(vec![0, 0]));
}

/// Degenerate 2 × 2 games where the set of Lemke–Howson-accessible equilibria depends on
/// the degeneracy rule; the expected sets are what Gambit 16.7's `lcp` reports
/// (`pygambit.nash.lcp_solve(game, rational=True)`), in exact rationals.
#[test]
fn degenerate_lemke_howson_matches_gambit_lcp() {
    let sorted = |g: &DenseGame| {
        let mut v: Vec<Vec<Vec<f64>>> = LemkeHowson::all()
            .solve(g, &limits())
            .unwrap()
            .mixed()
            .iter()
            .map(|p| p.probabilities().to_vec())
            .collect();
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v
    };
    let check = |got: &[Vec<Vec<f64>>], want: &[[[f64; 2]; 2]]| {
        assert_eq!(got.len(), want.len(), "{got:?}");
        for (p, w) in got.iter().zip(want) {
            for (row, wrow) in p.iter().zip(w) {
                for (x, y) in row.iter().zip(wrow) {
                    assert_relative_eq!(*x, *y, epsilon = 1e-12);
                }
            }
        }
    };
    // the column player is indifferent against the first row; Gambit's lcp reaches all
    // three extreme equilibria, also the end ((1, 0), (1/3, 2/3)) of the segment of
    // equilibria with the first row
    let g = DenseGame::from_bimatrix(
        &[vec![0.0, 1.0], vec![2.0, 0.0]],
        &[vec![1.0, 1.0], vec![1.0, 0.0]],
    )
    .unwrap();
    check(
        &sorted(&g),
        &[
            [[0.0, 1.0], [0.0, 1.0]],
            [[1.0, 0.0], [1.0 / 3.0, 2.0 / 3.0]],
            [[1.0, 0.0], [1.0, 0.0]],
        ],
    );
    // the row player is indifferent against the second column: two extreme equilibria,
    // but the Lemke–Howson paths of Gambit's degeneracy rule meet only
    // ((1/2, 1/2), (0, 1)); the pure ((0, 1), (0, 1)) is not accessible
    let g = DenseGame::from_bimatrix(
        &[vec![2.0, 1.0], vec![0.0, 1.0]],
        &[vec![1.0, 2.0], vec![2.0, 1.0]],
    )
    .unwrap();
    check(&sorted(&g), &[[[0.5, 0.5], [0.0, 1.0]]]);
    assert_eq!(
        VertexEnumeration
            .solve(&g, &limits())
            .unwrap()
            .mixed()
            .len(),
        2
    );
    for p in LemkeHowson::all().solve(&g, &limits()).unwrap().mixed() {
        assert!(max_regret(&g, &p, &limits()).unwrap() <= 1e-12);
    }
}

#[test]
fn rock_paper_scissors_is_uniform() {
    let g = rock_paper_scissors();
    assert!(PureNash.solve(&g, &limits()).unwrap().equilibria.is_empty());
    let third = 1.0 / 3.0;
    for list in all_mixed(&g) {
        assert_eq!(list.len(), 1);
        assert_profile(&list[0], &[&[third; 3], &[third; 3]]);
    }
    let rock = MixedProfile::pure(&g, &[0, 0]).unwrap();
    assert_eq!(mixed_regrets(&g, &rock, &limits()).unwrap(), vec![1.0, 1.0]);
}

#[test]
fn hand_worked_three_player_game() {
    let g = biased_majority();
    assert_eq!(
        PureNash.solve(&g, &limits()).unwrap().pure(),
        vec![vec![0, 0, 0], vec![1, 1, 1]]
    );
    for p in [[0, 0, 1], [1, 1, 0], [0, 1, 0], [1, 0, 1]] {
        assert!(pure_regrets(&g, &p).unwrap().iter().any(|&r| r > 0.0));
    }
    let eq = MixedProfile::new(
        &g,
        vec![vec![0.25, 0.75], vec![0.25, 0.75], vec![0.75, 0.25]],
    )
    .unwrap();
    assert!(max_regret(&g, &eq, &limits()).unwrap() < 1e-15);
    let off =
        MixedProfile::new(&g, vec![vec![0.3, 0.7], vec![0.25, 0.75], vec![0.75, 0.25]]).unwrap();
    // player 1: cost(0) = 0.7 * 0.25 = 0.175, cost(1) = 0.3 * 0.75 = 0.225
    let r = mixed_regrets(&g, &off, &limits()).unwrap();
    assert_relative_eq!(r[1], 0.75 * (0.225 - 0.175), epsilon = 1e-12);
    assert!(matches!(
        VertexEnumeration.solve(&g, &limits()),
        Err(Error::NotTwoPlayer { players: 3 })
    ));
}

#[test]
fn team_game_optimum_selection_and_dynamics() {
    // 3 players choose a meeting point 0..3; cost = spread of choices, point 2 is best
    let g = TeamGame::from_fn(ProfileSpace::new(&[4, 4, 4]).unwrap(), |p| {
        let max = *p.iter().max().unwrap() as f64;
        let min = *p.iter().min().unwrap() as f64;
        max - min + if p == [2, 2, 2] { -1.0 } else { 0.0 }
    })
    .unwrap();
    let t = TeamOptimum.solve(&g, &limits()).unwrap();
    assert_eq!(t.pure(), vec![vec![2, 2, 2]]);
    let eqs = PureNash.solve(&g, &limits()).unwrap().pure();
    assert!(eqs.contains(&vec![2, 2, 2]) && eqs.contains(&vec![0, 0, 0]));
    assert_eq!(
        select_pure_equilibrium(&g, SelectionPolicy::MinTeamCost, &limits()).unwrap(),
        Some(vec![2, 2, 2])
    );
    assert_eq!(
        select_pure_equilibrium(&g, SelectionPolicy::Lexicographic, &limits()).unwrap(),
        Some(vec![0, 0, 0])
    );
    // ties: two optimal profiles -> the lexicographically smallest is selected
    let tie = TeamGame::from_costs(
        ProfileSpace::new(&[2, 2]).unwrap(),
        vec![1.0, 5.0, 5.0, 1.0],
    )
    .unwrap();
    assert_eq!(
        select_pure_equilibrium(&tie, SelectionPolicy::MinTeamCost, &limits()).unwrap(),
        Some(vec![0, 0])
    );
    let br = BestResponseDynamics::from(vec![3, 0, 1])
        .solve(&g, &limits())
        .unwrap();
    assert!(br.is_complete());
    assert_eq!(pure_regrets(&g, &br.pure()[0]).unwrap(), vec![0.0; 3]);
}

#[test]
fn shared_reward_game_matches_exhaustive_and_is_consistent() {
    use SharedRewardAction as A;
    let g = SharedRewardGame::new(
        vec![
            vec![A::idle(0.0), A::reaching(1.0, 0), A::reaching(4.0, 1)],
            vec![A::idle(0.0), A::reaching(2.0, 0), A::reaching(3.0, 2)],
            vec![A::idle(0.0), A::reaching(1.0, 0)],
        ],
        3,
        6.0,
    )
    .unwrap();
    let opt = g.team_optimum().unwrap();
    let exhaustive = sweep_game::algo::team_optima(&g, &limits()).unwrap();
    assert_relative_eq!(opt.cost, exhaustive.cost, epsilon = 1e-12);
    assert!(exhaustive.profiles.contains(&opt.profile));
    // three targets: player 0 to target 1 (4 - 6), player 1 to 2 (3 - 6), player 2 to 0 (1 - 6)
    assert_eq!(opt.profile, vec![2, 2, 1]);
    assert_relative_eq!(opt.cost, -10.0);
    // sharing: players 0 and 2 on target 0 share the reward
    assert_relative_eq!(g.cost(0, &[1, 0, 1]), 1.0 - 3.0);
}

#[test]
fn bad_input_gives_typed_errors() {
    assert_eq!(ProfileSpace::new(&[]).unwrap_err(), Error::NoPlayers);
    assert_eq!(
        ProfileSpace::new(&[3, 0, 2]).unwrap_err(),
        Error::NoActions { player: 1 }
    );
    assert!(matches!(
        ClosureGame::new(vec![], |_, _: &[usize]| 0.0),
        Err(Error::NoPlayers)
    ));
    assert!(matches!(
        DenseGame::from_bimatrix(&[vec![f64::NAN]], &[vec![0.0]]),
        Err(Error::NonFiniteCost { player: 0, .. })
    ));
    assert!(matches!(
        TeamGame::from_fn(ProfileSpace::new(&[2]).unwrap(), |_| f64::INFINITY),
        Err(Error::NonFiniteCost { .. })
    ));
    let huge = ClosureGame::new(vec![1000; 4], |_, _: &[usize]| 0.0).unwrap();
    assert_eq!(
        PureNash.solve(&huge, &limits()).unwrap_err(),
        Error::TooManyProfiles {
            limit: sweep_game::DEFAULT_MAX_PROFILES
        }
    );
    let overflow = ClosureGame::new(vec![usize::MAX; 3], |_, _: &[usize]| 0.0).unwrap();
    assert!(matches!(
        TeamOptimum.solve(&overflow, &Limits::default().with_max_profiles(usize::MAX)),
        Err(Error::TooManyProfiles { .. })
    ));
    let nan_somewhere = ClosureGame::new(vec![3, 3], |i, p: &[usize]| {
        if i == 1 && p == [2, 1] { f64::NAN } else { 0.0 }
    })
    .unwrap();
    assert_eq!(
        PureNash.solve(&nan_somewhere, &limits()).unwrap_err(),
        Error::NonFiniteCost {
            player: 1,
            profile: vec![2, 1]
        }
    );
    assert!(matches!(
        nfg::parse("NFG 1 R \"x\" { \"a\" } { 2 }\n1 oops", &limits()),
        Err(Error::Nfg {
            line: 2,
            column: 3,
            ..
        })
    ));
    assert!(matches!(
        MixedProfile::new(&prisoners_dilemma(), vec![vec![0.5, 0.5], vec![-0.5, 1.5]]),
        Err(Error::InvalidMixedStrategy { player: 1, .. })
    ));
}

#[test]
fn limits_and_callbacks_stop_searches() {
    let g = battle_of_the_sexes();
    let mut seen = 0;
    let s = VertexEnumeration
        .solve_with(&g, &limits(), &mut |_| {
            seen += 1;
            Flow::Stop
        })
        .unwrap();
    assert_eq!((seen, s.equilibria.len()), (1, 1));
    assert_eq!(s.termination, Termination::Stopped);
    let s = LemkeHowson::all()
        .solve(&g, &Limits::default().with_max_iterations(1))
        .unwrap();
    assert_eq!(s.termination, Termination::IterationLimit);
    let budget = Limits::default().with_time_limit(std::time::Duration::ZERO);
    match SupportEnumeration.solve(&g, &budget) {
        Err(Error::BudgetExhausted {
            method: "support-enumeration",
            budget: sweep_game::Budget::Time(t),
            found,
            ..
        }) => assert!(t.is_zero() && found.is_empty()),
        other => panic!("expected the time budget to run out, got {other:?}"),
    }
}
