//! Proptest strategies shared by the property tests: random games of a range of shapes
//! with integer costs.

use std::ops::{Range, RangeInclusive};

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use sweep_game::prelude::*;

/// The seed of the property tests: the same cases run after run, so a failure
/// reproduces.
pub(crate) const PROPTEST_SEED: u64 = 0x5eed_2026;

/// A property-test configuration of `cases` cases drawn from [`PROPTEST_SEED`].
pub(crate) fn proptest_config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        rng_seed: RngSeed::Fixed(PROPTEST_SEED),
        ..ProptestConfig::with_cases(cases)
    }
}

/// The action counts of `players` players with `actions` actions each, at most
/// `max_profiles` profiles in all.
pub(crate) fn arb_actions(
    players: RangeInclusive<usize>,
    actions: RangeInclusive<usize>,
    max_profiles: usize,
) -> impl Strategy<Value = Vec<usize>> {
    players
        .prop_flat_map(move |n| proptest::collection::vec(actions.clone(), n))
        .prop_filter("too many profiles", move |a| {
            a.iter().product::<usize>() <= max_profiles
        })
}

/// Games of [`arb_actions`]' shapes with every cost drawn from `costs`.
pub(crate) fn arb_game(
    players: RangeInclusive<usize>,
    actions: RangeInclusive<usize>,
    max_profiles: usize,
    costs: Range<i32>,
) -> impl Strategy<Value = DenseGame> {
    arb_actions(players, actions, max_profiles)
        .prop_flat_map(move |actions| {
            let len = actions.iter().product::<usize>() * actions.len();
            (Just(actions), proptest::collection::vec(costs.clone(), len))
        })
        .prop_map(|(actions, costs)| {
            let space = ProfileSpace::new(&actions).unwrap();
            DenseGame::from_player_costs(space, costs.into_iter().map(f64::from).collect()).unwrap()
        })
}

/// Two-player games of 1–4 actions each with every cost drawn from `costs`.
pub(crate) fn arb_integer_bimatrix(costs: Range<i32>) -> impl Strategy<Value = DenseGame> {
    (1usize..=4, 1usize..=4)
        .prop_flat_map(move |(n, m)| {
            (
                Just((n, m)),
                proptest::collection::vec(costs.clone(), 2 * n * m),
            )
        })
        .prop_map(|((n, m), c)| {
            let c: Vec<f64> = c.into_iter().map(f64::from).collect();
            DenseGame::from_player_costs(ProfileSpace::new(&[n, m]).unwrap(), c).unwrap()
        })
}
