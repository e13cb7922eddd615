//! Hostile `.nfg` input: the parser returns `Ok` or `Err`, never panics, never allocates
//! what a header merely claims. The corpus (`tests/corpus/`) keeps each input that once
//! aborted or panicked the process, or produced an "equilibrium" of infinite regret.

use proptest::prelude::*;
use sweep_game::algo::{PureNash, max_regret};
use sweep_game::prelude::*;
use sweep_game::{Limits, nfg};
#[allow(
    dead_code,
    reason = "the shared strategies; this file uses some of them"
)]
#[path = "common/strategies.rs"]
mod strategies;

fn corpus(name: &str) -> String {
    let path = format!("{}/tests/corpus/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn nfg_message(name: &str) -> String {
    match nfg::parse(&corpus(name), &Limits::default()) {
        Err(Error::Nfg { message, .. }) => message,
        other => panic!("{name}: expected an nfg error, got {other:?}"),
    }
}

#[test]
fn a_claimed_billion_strategies_is_refused_before_any_name_is_built() {
    // used to build 10^9 name strings, then abort on memory
    assert!(matches!(
        nfg::parse(&corpus("claims_1e9_strategies.nfg"), &Limits::default()),
        Err(Error::TooManyProfiles { .. })
    ));
}

#[test]
fn a_count_of_u64_max_is_refused_not_a_capacity_overflow() {
    assert!(matches!(
        nfg::parse(&corpus("count_u64_max.nfg"), &Limits::default()),
        Err(Error::TooManyProfiles { .. })
    ));
    // one more digit does not fit a usize at all
    let text = "NFG 1 R \"\" { \"a\" } { 184467440737095516150 }\n";
    match nfg::parse(text, &Limits::default()) {
        Err(Error::Nfg { message, .. }) => assert!(message.contains("too large"), "{message}"),
        other => panic!("expected an nfg error, got {other:?}"),
    }
}

#[test]
fn twenty_six_players_of_two_strategies_are_refused_before_payoffs_are_stored() {
    // 2^26 profiles is within max_profiles, but 26 x 2^26 payoffs (14 GB) is not
    assert!(matches!(
        nfg::parse(&corpus("players26_x2.nfg"), &Limits::default()),
        Err(Error::TooManyPayoffs { limit }) if limit == sweep_game::DEFAULT_MAX_PAYOFFS
    ));
}

#[test]
fn a_header_at_the_profile_limit_allocates_only_what_is_read() {
    // 2^26 strategies: accepted by the header check, then the file ends after 3 payoffs
    let message = nfg_message("at_profile_limit.nfg");
    assert!(message.contains("end of file"), "{message}");
}

#[test]
fn a_signed_strategy_count_is_refused() {
    let message = nfg_message("count_plus_sign.nfg");
    assert!(message.contains("'+2'"), "{message}");
}

#[test]
fn an_outcome_with_a_trailing_comma_is_refused() {
    let message = nfg_message("outcome_trailing_comma.nfg");
    assert!(message.contains("after ','"), "{message}");
    // without the comma the same file reads
    let fixed = corpus("outcome_trailing_comma.nfg").replace("2, }", "2 }");
    assert!(nfg::parse(&fixed, &Limits::default()).is_ok());
}

#[test]
fn payoffs_whose_regrets_would_overflow_are_refused() {
    for name in ["payoff_1e308.nfg", "outcome_payoff_1e300.nfg"] {
        let message = nfg_message(name);
        assert!(message.contains("exceeds"), "{name}: {message}");
    }
    // the largest accepted magnitude keeps every regret finite
    let m = nfg::MAX_PAYOFF_MAGNITUDE;
    let text = format!(
        "NFG 1 R \"\" {{ \"a\" \"b\" }} {{ 2 1 }}\n\"\"\n{m:e} 0 {:e} 0\n",
        -m
    );
    let g = nfg::parse(&text, &Limits::default()).unwrap().game;
    let half = MixedProfile::new(&g, vec![vec![0.5, 0.5], vec![1.0]]).unwrap();
    let r = max_regret(&g, &half, &Limits::default()).unwrap();
    assert!(r.is_finite() && r > 0.0, "{r}");
}

#[test]
fn an_outcome_number_that_overflows_is_refused() {
    let message = nfg_message("outcome_number_overflow.nfg");
    assert!(message.contains("too large"), "{message}");
}

#[test]
fn every_corpus_file_is_refused() {
    let dir = format!("{}/tests/corpus", env!("CARGO_MANIFEST_DIR"));
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            nfg::parse(&text, &Limits::default()).is_err(),
            "{}",
            path.display()
        );
        count += 1;
    }
    assert!(count >= 9, "corpus has {count} files");
}

/// A small valid file in each form, for mutation.
const VALID: [&str; 2] = [
    "NFG 1 R \"pd\" { \"Row\" \"Col\" } { 2 2 }\n\"\"\n-1 -1 0 -3 -3 0 -2 -2\n",
    "NFG 1 R \"g\" { \"a\" \"b\" \"c\" }\n{ { \"x\" \"y\" } { \"z\" \"w\" } { \"v\" } }\n\"\"\n{\n{ \"\" 1, 2, 3 }\n{ \"o\" 3/2 -4 5e1 }\n}\n1 2 0 1\n",
];

/// Tokens a mutation may splice in: the shapes of every hostile input above.
const SPLICE: [&str; 12] = [
    "18446744073709551615",
    "1000000000",
    "67108864",
    "+2",
    ",",
    "}",
    "{",
    "\"",
    "1e308",
    "-1e400",
    "0",
    "\\",
];

/// Checks what an accepted file must satisfy: a solvable game with finite regrets.
fn check_accepted(text: &str) -> Result<(), TestCaseError> {
    if let Ok(file) = nfg::parse(text, &Limits::default()) {
        let g = &file.game;
        prop_assert_eq!(file.strategies.len(), g.num_players());
        if g.space().len() <= 1 << 12 {
            PureNash.solve(g, &Limits::default()).unwrap();
            let uniform = (0..g.num_players())
                .map(|i| vec![1.0 / g.num_actions(i) as f64; g.num_actions(i)])
                .collect();
            let uniform = MixedProfile::new(g, uniform).unwrap();
            prop_assert!(
                max_regret(g, &uniform, &Limits::default())
                    .unwrap()
                    .is_finite()
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(strategies::proptest_config(512))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        check_accepted(&text)?;
        // and behind a valid header
        check_accepted(&format!("NFG 1 R \"\" {{ \"a\" \"b\" }} {{ 2 2 }}\n{text}"))?;
    }

    #[test]
    fn mutated_valid_files_never_panic(
        which in 0usize..2,
        edits in proptest::collection::vec((any::<prop::sample::Index>(), 0u8..4, 0usize..12, any::<u8>()), 1..6),
    ) {
        let mut text: Vec<u8> = VALID[which].as_bytes().to_vec();
        for (at, kind, splice, byte) in edits {
            let i = at.index(text.len() + 1);
            match kind {
                0 => text.insert(i, byte),
                1 if i < text.len() => { text.remove(i); }
                2 => { let s = SPLICE[splice].as_bytes(); text.splice(i..i, s.iter().copied()); }
                _ if i < text.len() => text[i] = byte,
                _ => {}
            }
        }
        check_accepted(&String::from_utf8_lossy(&text))?;
    }
}
