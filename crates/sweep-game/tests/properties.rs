//! Property tests over random games.

use proptest::prelude::*;
use sweep_game::algo::{
    BestResponseDynamics, LemkeHowson, PureNash, SupportEnumeration, TeamOptimum,
    VertexEnumeration, max_regret, pure_regrets, team_costs,
};
use sweep_game::nfg::{self, NfgForm};
use sweep_game::prelude::*;
#[allow(
    dead_code,
    reason = "the shared strategies; this file uses some of them"
)]
#[path = "common/strategies.rs"]
mod strategies;
use strategies::{arb_actions, arb_game};

/// Random games of 2–6 players with 1–5 actions each (at most 4096 profiles), with
/// small integer costs so ties (and degenerate games) are common.
fn arb_small_game() -> impl Strategy<Value = DenseGame> {
    arb_game(2..=6, 1..=5, 4096, 0..6)
}

fn arb_team_game() -> impl Strategy<Value = TeamGame> {
    arb_actions(2..=6, 1..=5, 4096)
        .prop_flat_map(|actions| {
            let len = actions.iter().product::<usize>();
            (Just(actions), proptest::collection::vec(0i32..20, len))
        })
        .prop_map(|(actions, costs)| {
            TeamGame::from_costs(
                ProfileSpace::new(&actions).unwrap(),
                costs.into_iter().map(f64::from).collect(),
            )
            .unwrap()
        })
}

/// Two-player games with continuous costs (nondegenerate with probability one).
fn arb_bimatrix() -> impl Strategy<Value = DenseGame> {
    (1usize..=5, 1usize..=5)
        .prop_flat_map(|(n, m)| {
            (
                Just((n, m)),
                proptest::collection::vec(-10.0f64..10.0, 2 * n * m),
            )
        })
        .prop_map(|((n, m), c)| {
            DenseGame::from_player_costs(ProfileSpace::new(&[n, m]).unwrap(), c).unwrap()
        })
}

proptest! {
    #![proptest_config(strategies::proptest_config(128))]

    #[test]
    fn pure_equilibria_are_sound_and_complete(g in arb_small_game()) {
        let eqs = PureNash.solve(&g, &Limits::default()).unwrap().pure();
        let mut sorted = eqs.clone();
        sorted.sort();
        prop_assert_eq!(&sorted, &eqs);
        let space = g.space();
        for p in space {
            let regret = pure_regrets(&g, &p).unwrap();
            let stable = regret.iter().all(|&r| r == 0.0);
            prop_assert_eq!(stable, eqs.binary_search(&p).is_ok(), "profile {:?}", p);
        }
    }

    #[test]
    fn team_optimum_is_an_equilibrium_and_minimal(g in arb_team_game()) {
        let limits = Limits::default();
        let opt = TeamOptimum.solve(&g, &limits).unwrap().pure();
        prop_assert!(!opt.is_empty());
        let eqs = PureNash.solve(&g, &limits).unwrap().pure();
        let best = team_costs(&g, &limits).unwrap().into_iter().fold(f64::INFINITY, f64::min);
        for p in &opt {
            prop_assert!(eqs.contains(p));
            prop_assert_eq!(g.team_cost(p), best);
        }
        for p in g.space() {
            prop_assert!(g.team_cost(&p) >= best);
            prop_assert_eq!(g.team_cost(&p) == best, opt.contains(&p));
        }
    }

    #[test]
    fn best_response_dynamics_end_in_equilibrium_on_team_games(
        g in arb_team_game(),
        start_seed in 0usize..1000,
    ) {
        let start: Vec<usize> = g.actions().iter().enumerate()
            .map(|(i, &k)| (start_seed / (i + 1)) % k).collect();
        let s = BestResponseDynamics::from(start).solve(&g, &Limits::default()).unwrap();
        prop_assert!(s.is_complete(), "{:?}", s.termination);
        let eq = &s.pure()[0];
        prop_assert!(pure_regrets(&g, eq).unwrap().iter().all(|&r| r == 0.0));
    }

    #[test]
    fn support_enumeration_is_exact_and_contains_lemke_howson(g in arb_bimatrix()) {
        let limits = Limits::default();
        let se = SupportEnumeration.solve(&g, &limits).unwrap().mixed();
        prop_assert!(!se.is_empty());
        for p in &se {
            prop_assert!(max_regret(&g, p, &limits).unwrap() <= 1e-9);
        }
        let lh = LemkeHowson::all().solve(&g, &limits).unwrap().mixed();
        prop_assert!(!lh.is_empty());
        for p in &lh {
            prop_assert!(se.iter().any(|q| q.distance(p) < 1e-7), "LH {:?} not in SE", p);
        }
        let ve = VertexEnumeration.solve(&g, &limits).unwrap().mixed();
        prop_assert_eq!(ve.len(), se.len());
        // an odd number of equilibria in nondegenerate games
        prop_assert_eq!(se.len() % 2, 1);
    }

    #[test]
    fn vertex_enumeration_is_exact_on_degenerate_games(
        (n, m, c) in (1usize..=4, 1usize..=4).prop_flat_map(|(n, m)|
            (Just(n), Just(m), proptest::collection::vec(0i32..3, 2 * n * m)))
    ) {
        let g = DenseGame::from_player_costs(
            ProfileSpace::new(&[n, m]).unwrap(),
            c.into_iter().map(f64::from).collect(),
        ).unwrap();
        let limits = Limits::default();
        let ve = VertexEnumeration.solve(&g, &limits).unwrap().mixed();
        prop_assert!(!ve.is_empty());
        for p in &ve {
            prop_assert!(max_regret(&g, p, &limits).unwrap() <= 1e-9);
        }
        // every pure equilibrium is an extreme equilibrium
        for p in PureNash.solve(&g, &limits).unwrap().pure() {
            let mp = MixedProfile::pure(&g, &p).unwrap();
            prop_assert!(ve.iter().any(|q| q.distance(&mp) < 1e-9));
        }
        for p in LemkeHowson::all().solve(&g, &limits).unwrap().mixed() {
            prop_assert!(max_regret(&g, &p, &limits).unwrap() <= 1e-9);
        }
    }

    #[test]
    fn nfg_write_read_is_identity(
        g in arb_small_game(),
        scale in prop_oneof![Just(1.0), Just(0.1), Just(1e-7), Just(3.5e12)],
        outcomes in any::<bool>(),
    ) {
        let costs: Vec<f64> = g.costs().iter().map(|c| c * scale - 0.3).collect();
        let g = DenseGame::from_player_costs(g.space().clone(), costs).unwrap();
        let form = if outcomes { NfgForm::Outcomes } else { NfgForm::Payoffs };
        let text = nfg::write(&g, "random", form, &Limits::default()).unwrap();
        let back = nfg::parse(&text, &Limits::default()).unwrap();
        prop_assert_eq!(back.title, "random");
        prop_assert_eq!(back.game.costs(), g.costs());
        prop_assert_eq!(back.game.actions(), g.actions());
    }
}
