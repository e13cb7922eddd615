//! Set-ups shared by the integration tests: a test file includes it with `mod common;`.

use proptest::test_runner::{Config, RngSeed};

/// The seed of the property tests: the same cases run after run, so a failure
/// reproduces.
pub(crate) const PROPTEST_SEED: u64 = 0x5eed_2026;

/// A property-test configuration of `cases` cases drawn from [`PROPTEST_SEED`].
pub(crate) fn proptest_config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(PROPTEST_SEED),
        ..Config::default()
    }
}
