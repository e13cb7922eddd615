//! Agreement with Gambit on games written by Gambit itself.
//!
//! `tests/data/*.nfg` were written by Gambit 16.7 (`Game.to_nfg()`, via
//! `gambit_peer.py --write-nfg`), and `*.expected.json` hold Gambit's answers:
//! `enumpure` (`pure_nash`), the team optima of identical-interest games, and for
//! two-player games `enummixed` and `lcp` (exact rationals, rounded to 9 decimals).
//! `tools/validate_gambit.py` regenerates them.
//!
//! Lemke–Howson must reach exactly the equilibria Gambit's `lcp` reports, degenerate games
//! included: both resolve ties in the ratio test by the same lexicographic rule (see
//! `LemkeHowson`), so the sets of accessible equilibria coincide.

use std::path::Path;

use serde_json::Value;
use sweep_game::algo::{LemkeHowson, PureNash, VertexEnumeration, max_regret, team_optima};
use sweep_game::nfg::{self, NfgForm};
use sweep_game::prelude::*;

/// Degenerate fixtures where the degeneracy rule matters: with the earlier rule (smallest
/// instead of largest ratio in the slack columns on a tie) Lemke–Howson reached other sets
/// of equilibria than `lcp` here. They must be present and agree exactly, like all others.
const DEGENERATE: [&str; 4] = [
    "game_N2_K5_S101",
    "game_N2_K6_S2_team",
    "game_N2_K6_S3_team",
    "game_N2_K8_S3",
];

fn close(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| x.iter().zip(y).all(|(p, q)| (p - q).abs() <= 1e-6))
}

fn subset(small: &[Vec<Vec<f64>>], big: &[Vec<Vec<f64>>]) -> bool {
    small.iter().all(|e| big.iter().any(|f| close(e, f)))
}

fn same_set(a: &[Vec<Vec<f64>>], b: &[Vec<Vec<f64>>]) -> bool {
    a.len() == b.len() && subset(a, b) && subset(b, a)
}

fn mixed_lists(v: &Value) -> Vec<Vec<Vec<f64>>> {
    serde_json::from_value(v.clone()).unwrap()
}

#[test]
fn gambit_fixtures_agree() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "nfg").then_some(p)
        })
        .collect();
    names.sort();
    assert!(
        names.len() >= 30,
        "expected the committed fixtures, found {}",
        names.len()
    );
    let limits = Limits::default();
    let (mut two_player, mut team, mut degenerate) = (0, 0, 0);
    for path in &names {
        let text = std::fs::read_to_string(path).unwrap();
        let file = nfg::parse(&text, &limits).unwrap();
        let game = &file.game;
        let expected: Value = serde_json::from_str(
            &std::fs::read_to_string(path.with_extension("expected.json")).unwrap(),
        )
        .unwrap();
        let want: Vec<Vec<usize>> = serde_json::from_value(expected["pure_nash"].clone()).unwrap();
        let got = PureNash.solve(game, &limits).unwrap().pure();
        assert_eq!(got, want, "{}", path.display());

        // writing and reading back in both forms gives the same game
        for form in [NfgForm::Payoffs, NfgForm::Outcomes] {
            let again = nfg::parse(
                &nfg::write(game, &file.title, form, &limits).unwrap(),
                &limits,
            )
            .unwrap();
            assert_eq!(&again.game, game);
        }

        if let Some(t) = expected.get("team_optima") {
            team += 1;
            let want: Vec<Vec<usize>> = serde_json::from_value(t.clone()).unwrap();
            assert_eq!(
                team_optima(game, &limits).unwrap().profiles,
                want,
                "{}",
                path.display()
            );
        }
        if let Some(em) = expected.get("enummixed") {
            two_player += 1;
            let ours = VertexEnumeration.solve(game, &limits).unwrap().mixed();
            for p in &ours {
                assert!(max_regret(game, p, &limits).unwrap() < 1e-9);
            }
            let ours: Vec<Vec<Vec<f64>>> =
                ours.iter().map(|p| p.probabilities().to_vec()).collect();
            let em = mixed_lists(em);
            assert!(same_set(&ours, &em), "enummixed {}", path.display());
            let lh = LemkeHowson::all().solve(game, &limits).unwrap().mixed();
            for p in &lh {
                assert!(max_regret(game, p, &limits).unwrap() < 1e-9);
            }
            let lh: Vec<Vec<Vec<f64>>> = lh.iter().map(|p| p.probabilities().to_vec()).collect();
            let lcp = mixed_lists(&expected["lcp"]);
            assert!(same_set(&lh, &lcp), "lcp {}", path.display());
            if DEGENERATE.contains(&path.file_stem().unwrap().to_str().unwrap()) {
                degenerate += 1;
            }
        }
    }
    assert_eq!(degenerate, DEGENERATE.len());
    assert!(
        two_player >= 10 && team >= 10,
        "{two_player} two-player, {team} team fixtures"
    );
}
