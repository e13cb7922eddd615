//! `enumpoly` (all isolated equilibria) on games of our own: games with a known finite
//! set of equilibria, games built to have k of them, two-player games against vertex
//! enumeration's full set, N-player random games against every equilibrium the global
//! Newton method reaches, degenerate games (costs from `0..3`), a game with a continuum
//! of equilibria, and its budgets. Every returned profile has max regret ≤ 1e-6 × the
//! cost range. Runs are bounded by iteration budgets, not time. (Gambit's own games are
//! GPL and not copied here; docs/validation.md compares them side by side.)

mod common;

use common::{ODD_ONE_OUT_EQUILIBRIA, SHAPES, odd_one_out, random_game, range};
use sweep_game::algo::{
    EnumPoly, GlobalNewton, PureNash, Singularity, VertexEnumeration, max_regret,
};
use sweep_game::prelude::*;

/// Boxes and supports per solve: far above what these games need.
const ITERATIONS: u64 = 2_000_000;

fn limits() -> Limits {
    Limits::default().with_max_iterations(ITERATIONS)
}

/// Solves `g`; every equilibrium must have regret ≤ 1e-6 of the range.
fn solve(g: &DenseGame, what: &str) -> Solution {
    let s = EnumPoly::default().solve(g, &limits()).unwrap();
    for p in s.mixed() {
        let r = max_regret(g, &p, &Limits::default()).unwrap();
        assert!(r <= 1e-6 * range(g).max(1e-300), "{what}: regret {r}");
    }
    s
}

/// Whether `p` is within `tol` (max-norm) of one of `list`.
fn among(p: &MixedProfile, list: &[MixedProfile], tol: f64) -> bool {
    list.iter().any(|q| p.distance(q) <= tol)
}

#[test]
fn the_odd_one_out_game_has_exactly_its_three_equilibria() {
    let s = solve(&odd_one_out(), "odd one out");
    assert!(s.is_complete());
    let found = s.mixed();
    assert_eq!(found.len(), 3);
    for want in ODD_ONE_OUT_EQUILIBRIA {
        assert!(
            found
                .iter()
                .any(|p| (0..3).all(|i| (p.strategy(i)[0] - want[i]).abs() < 1e-12)),
            "{want:?} not in {found:?}"
        );
    }
}

/// Battle of the sexes in costs: pure (0,0), (1,1), and P(0) = (2/3, 1/3).
fn battle(i: usize, mine: usize, theirs: usize, first: bool) -> f64 {
    let _ = i;
    match (mine == theirs, mine, first) {
        (false, _, _) => 0.0,
        (true, 0, true) | (true, 1, false) => -2.0,
        (true, _, _) => -1.0,
    }
}

#[test]
fn two_separate_battles_of_the_sexes_have_nine_equilibria() {
    // players 0–1 and 2–3 play two battles of the sexes that do not touch: every pair of
    // the 3 equilibria of each is an equilibrium, and there are no others
    let g = DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2, 2]).unwrap(), |i, p| {
        let partner = i ^ 1;
        battle(i, p[i], p[partner], i % 2 == 0)
    })
    .unwrap();
    let s = solve(&g, "two battles");
    assert!(s.is_complete());
    let found = s.mixed();
    assert_eq!(found.len(), 9, "{found:?}");
    let one = [(1.0, 1.0), (0.0, 0.0), (2.0 / 3.0, 1.0 / 3.0)];
    for a in one {
        for b in one {
            let want = MixedProfile::new(
                &g,
                [a.0, a.1, b.0, b.1]
                    .iter()
                    .map(|&x| vec![x, 1.0 - x])
                    .collect(),
            )
            .unwrap();
            assert!(among(&want, &found, 1e-12), "{want:?}");
        }
    }
}

#[test]
fn two_player_games_match_vertex_enumeration() {
    // costs from 0..10^6: nondegenerate, so every equilibrium is extreme and isolated
    let mut compared = 0;
    for shape in [[2, 2], [3, 3], [4, 3], [4, 4], [5, 4]] {
        for seed in 0..6 {
            let g = random_game(&shape, 1_000_000, seed);
            let what = format!("{shape:?} seed {seed}");
            let ours = solve(&g, &what);
            assert!(ours.is_complete(), "{what}");
            let theirs = VertexEnumeration
                .solve(&g, &Limits::default())
                .unwrap()
                .mixed();
            let ours = ours.mixed();
            assert_eq!(ours.len(), theirs.len(), "{what}");
            assert!(theirs.iter().all(|p| among(p, &ours, 1e-9)), "{what}");
            compared += ours.len();
        }
    }
    assert!(compared >= 50, "{compared}");
}

#[test]
fn every_equilibrium_the_global_newton_path_reaches_is_enumerated() {
    let mut reached = 0;
    for shape in [&[2, 2, 2][..], &[2, 2, 2, 2], &[3, 3, 3], &[3, 2, 2]] {
        for seed in 0..4 {
            // costs from 0..10^6: generic (no ties), so the count is odd
            let g = random_game(shape, 1_000_000, seed);
            let what = format!("{shape:?} seed {seed}");
            let ours = solve(&g, &what);
            assert!(ours.is_complete(), "{what}: {:?}", ours.termination);
            let ours = ours.mixed();
            let gnm = GlobalNewton::default()
                .solve(&g, &Limits::default().with_max_iterations(20_000))
                .unwrap();
            for p in gnm.mixed() {
                assert!(among(&p, &ours, 1e-6), "{what}: {p:?} not in {ours:?}");
                reached += 1;
            }
            assert_eq!(ours.len() % 2, 1, "{what}: {}", ours.len());
        }
    }
    assert!(reached >= 16, "{reached}");
}

#[test]
fn random_games_of_gambits_smaller_shapes_keep_every_pure_equilibrium() {
    // (5×4×3, 3×3×3×3 and 4×4×4 take 3–17 s each here: docs/validation.md)
    let mut complete = 0;
    for shape in &SHAPES[..5] {
        for seed in 0..4 {
            let g = random_game(shape, 100, seed);
            let what = format!("{shape:?} seed {seed}");
            let s = solve(&g, &what);
            complete += usize::from(s.is_complete());
            let found = s.mixed();
            for p in PureNash.solve(&g, &Limits::default()).unwrap().pure() {
                let pure = MixedProfile::pure(&g, &p).unwrap();
                assert!(among(&pure, &found, 1e-12), "{what}: {p:?}");
            }
        }
    }
    println!("complete {complete}/20");
    // (costs from 0..100 tie: 3 of these 20 games have a continuum on some support)
    assert!(complete >= 17, "{complete}/20");
}

#[test]
fn degenerate_games_keep_every_pure_equilibrium() {
    let mut runs = 0;
    for shape in [&[2, 2, 2][..], &[3, 3, 3], &[2, 2, 2, 2], &[4, 3, 2]] {
        for seed in 0..6 {
            let g = random_game(shape, 3, seed);
            let what = format!("{shape:?} seed {seed}");
            let s = solve(&g, &what);
            assert!(
                matches!(
                    s.termination,
                    Termination::Complete | Termination::NonIsolated { .. }
                ),
                "{what}: {:?}",
                s.termination
            );
            let found = s.mixed();
            for p in PureNash.solve(&g, &Limits::default()).unwrap().pure() {
                let pure = MixedProfile::pure(&g, &p).unwrap();
                assert!(among(&pure, &found, 1e-12), "{what}: {p:?}");
            }
            runs += 1;
        }
    }
    assert_eq!(runs, 24);
}

#[test]
fn a_continuum_of_equilibria_is_reported_as_such() {
    // players 0 and 1 play matching pennies, player 2 pays nothing whatever happens:
    // with the pennies mixed half-half every mix of player 2 is an equilibrium
    let g = DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2]).unwrap(), |i, p| match i {
        0 => f64::from(u8::from(p[0] != p[1])),
        1 => f64::from(u8::from(p[0] == p[1])),
        _ => 0.0,
    })
    .unwrap();
    let r = EnumPoly::default()
        .enumerate(&g, &limits(), &mut |_| Flow::Continue)
        .unwrap();
    // isolated on their supports: the pennies' equilibrium with player 2 on 0 or on 1
    let found = r.solution.mixed();
    assert_eq!(found.len(), 2, "{found:?}");
    let full = r
        .non_isolated
        .iter()
        .find(|x| x.support == vec![vec![0, 1]; 3])
        .expect("the full support is listed");
    assert_eq!(full.kind, Singularity::Continuum);
    assert!(full.equilibrium);
    assert!((full.point.strategy(0)[0] - 0.5).abs() < 1e-9);
    assert!(matches!(
        r.solution.termination,
        Termination::NonIsolated { supports } if supports as usize == r.non_isolated.len()
    ));
}

#[test]
fn budgets_and_the_callback_end_the_run() {
    let g = random_game(&[3, 3, 3], 100, 3);
    let all = solve(&g, "3x3x3 seed 3");
    assert_eq!(all.equilibria.len(), 9);
    // an iteration budget: the error names it and carries what was found
    let e = EnumPoly::default()
        .solve(&g, &Limits::default().with_max_iterations(200))
        .unwrap_err();
    let Error::BudgetExhausted { method, found, .. } = e else {
        panic!("{e}")
    };
    assert_eq!(method, "enumpoly");
    assert!(found.len() < all.equilibria.len());
    assert_eq!(found[..], all.equilibria[..found.len()]);
    // the callback stops after the second
    let mut seen = 0;
    let s = EnumPoly::default()
        .solve_with(&g, &limits(), &mut |_| {
            seen += 1;
            match seen {
                2 => Flow::Stop,
                _ => Flow::Continue,
            }
        })
        .unwrap();
    assert_eq!(s.termination, Termination::Stopped);
    assert_eq!(s.equilibria[..], all.equilibria[..2]);
}

#[test]
fn runs_are_deterministic() {
    let g = random_game(&[2, 2, 2, 2], 3, 7);
    let a = EnumPoly::default().solve(&g, &limits()).unwrap();
    let b = EnumPoly::default().solve(&g, &limits()).unwrap();
    assert_eq!(a.equilibria, b.equilibria);
    assert_eq!((a.termination, a.iterations), (b.termination, b.iterations));
}

#[test]
fn one_player_games_single_action_players_and_wide_players() {
    // one player: its cheapest actions, and a continuum where two tie
    let g = DenseGame::from_fn(ProfileSpace::new(&[3]).unwrap(), |_, p| {
        [2.0, 1.0, 1.0][p[0]]
    })
    .unwrap();
    let r = EnumPoly::default()
        .enumerate(&g, &limits(), &mut |_| Flow::Continue)
        .unwrap();
    let found: Vec<_> = r
        .solution
        .mixed()
        .iter()
        .map(|p| p.as_pure(1e-12))
        .collect();
    assert_eq!(found, vec![Some(vec![1]), Some(vec![2])]);
    assert_eq!(r.non_isolated.len(), 1);
    assert_eq!(r.non_isolated[0].support, vec![vec![1, 2]]);
    // a player with one action among mixing ones: odd one out with a spectator
    let g = DenseGame::from_fn(ProfileSpace::new(&[2, 1, 2, 2]).unwrap(), |i, p| {
        let q = [p[0], p[2], p[3]];
        let me = match i {
            0 => 0,
            2 => 1,
            3 => 2,
            _ => return 0.0,
        };
        let alone = q.iter().filter(|&&a| a == q[me]).count() == 1;
        f64::from(u8::from(alone)) + if me == 2 && q[2] == 1 { 0.5 } else { 0.0 }
    })
    .unwrap();
    let s = solve(&g, "odd one out with a spectator");
    assert!(s.is_complete());
    assert_eq!(s.mixed().len(), 3);
    // more than 64 strategies: refused, not enumerated
    let wide =
        DenseGame::from_fn(ProfileSpace::new(&[65, 1]).unwrap(), |_, p| p[0] as f64).unwrap();
    assert!(matches!(
        EnumPoly::default().solve(&wide, &limits()),
        Err(Error::TooLarge { .. })
    ));
}
