//! Solve a game stored as a Gambit `.nfg` file (or as a `gambit_peer.py` JSON game) and
//! print its equilibria.
//!
//! ```text
//! cargo run --release --example solve_nfg -- GAME.nfg [--method pure|team|mixed|all] [--json]
//! ```
//!
//! With `--json`, exactly one JSON object goes to stdout:
//! `{"players": N, "actions": [k1, ...], "pure_nash": [[a1, ...], ...], "solve_seconds": t, ...}`
//! with 0-based action indices sorted lexicographically; mixed methods (two players only)
//! add `"mixed"` (all extreme equilibria, by vertex enumeration), `"lemke_howson"` (all
//! equilibria accessible by Lemke–Howson paths) and `"support_enumeration"`; the team
//! method adds `"team_optima"` and `"team_cost"`. `solve_seconds` times the solve alone,
//! not the parse (with `--repeat R`, the fastest of R solves). `--write-nfg` / `--write-nfg-payoffs` also write the game with this
//! crate's `.nfg` writer (outcome-list / payoff-list form). Without arguments it solves a
//! built-in battle of the sexes and checks the answer.

use std::process::ExitCode;
use std::time::Instant;

use serde_json::{Value, json};
use sweep_game::algo::{
    LemkeHowson, PureNash, SupportEnumeration, VertexEnumeration, max_regret, team_optima,
};
use sweep_game::{DenseGame, Error, Game, Limits, MixedProfile, ProfileSpace, Solver, nfg};

fn load(path: &str) -> Result<DenseGame, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let is_json = std::path::Path::new(path)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    if is_json {
        let v: Value = serde_json::from_str(&text).map_err(|e| format!("{path}: {e}"))?;
        let actions: Vec<usize> = serde_json::from_value(v["actions"].clone())
            .map_err(|e| format!("{path}: actions: {e}"))?;
        let costs: Vec<Vec<f64>> = serde_json::from_value(v["costs"].clone())
            .map_err(|e| format!("{path}: costs: {e}"))?;
        let flat: Vec<f64> = costs.into_iter().flatten().collect();
        let space = ProfileSpace::new(&actions).map_err(|e| e.to_string())?;
        DenseGame::from_profile_costs(space, &flat).map_err(|e| e.to_string())
    } else {
        nfg::parse(&text, &Limits::default())
            .map(|f| f.game)
            .map_err(|e| format!("{path}: {e}"))
    }
}

fn mixed_json(list: &[MixedProfile]) -> Value {
    Value::Array(
        list.iter()
            .map(|p| json!(p.probabilities().to_vec()))
            .collect(),
    )
}

fn solve_fastest(game: &DenseGame, method: &str, repeat: usize) -> Result<Value, Error> {
    let mut best = solve(game, method)?;
    for _ in 1..repeat {
        let next = solve(game, method)?;
        if next["solve_seconds"].as_f64() < best["solve_seconds"].as_f64() {
            best = next;
        }
    }
    Ok(best)
}

/// The default time budget of a run (all methods together), in seconds.
const DEFAULT_BUDGET_S: f64 = 10.0;

/// Runs one method within what is left of the run's budget; a budget that runs out is
/// noted in `out["budget_exhausted"]` (with the method and how many equilibria it had
/// found) and yields `None`.
fn within<T>(
    out: &mut Value,
    deadline: Instant,
    f: impl FnOnce(&Limits) -> Result<T, Error>,
) -> Result<Option<T>, Error> {
    let left = deadline.saturating_duration_since(Instant::now());
    match f(&Limits::default().with_time_limit(left)) {
        Ok(v) => Ok(Some(v)),
        Err(e @ Error::BudgetExhausted { .. }) => {
            let Error::BudgetExhausted { method, found, .. } = &e else {
                unreachable!()
            };
            let note = json!({"method": method, "found": found.len(), "error": e.to_string()});
            match out.get_mut("budget_exhausted") {
                Some(Value::Array(list)) => list.push(note),
                _ => out["budget_exhausted"] = json!([note]),
            }
            Ok(None)
        }
        Err(e) => Err(e),
    }
}

fn solve(game: &DenseGame, method: &str) -> Result<Value, Error> {
    let limits = Limits::default();
    let deadline = Instant::now() + std::time::Duration::from_secs_f64(DEFAULT_BUDGET_S);
    let mut out = json!({
        "players": game.num_players(),
        "actions": game.actions(),
    });
    let t0 = Instant::now();
    if matches!(method, "pure" | "all") {
        out["pure_nash"] = json!(PureNash.solve(game, &limits)?.pure());
    }
    if matches!(method, "team" | "all") {
        let t = team_optima(game, &limits)?;
        out["team_optima"] = json!(t.profiles);
        out["team_cost"] = json!(t.cost);
    }
    let mut worst_regret: f64 = 0.0;
    if matches!(method, "mixed" | "all") && game.num_players() == 2 {
        let lh = within(&mut out, deadline, |l| LemkeHowson::all().solve(game, l))?
            .map(|s| s.mixed())
            .unwrap_or_default();
        let vertex = within(&mut out, deadline, |l| VertexEnumeration.solve(game, l))?
            .map(|s| s.mixed())
            .unwrap_or_default();
        let support = within(&mut out, deadline, |l| SupportEnumeration.solve(game, l))?
            .map(|s| s.mixed())
            .unwrap_or_default();
        for p in vertex.iter().chain(&lh).chain(&support) {
            worst_regret = worst_regret.max(max_regret(game, p, &limits)?);
        }
        out["mixed"] = mixed_json(&vertex);
        out["lemke_howson"] = mixed_json(&lh);
        out["support_enumeration"] = mixed_json(&support);
    }
    out["solve_seconds"] = json!(t0.elapsed().as_secs_f64());
    if out.get("mixed").is_some() {
        out["max_regret"] = json!(worst_regret);
    }
    if out.get("pure_nash").is_none() && method != "team" {
        out["pure_nash"] = json!(PureNash.solve(game, &limits)?.pure());
    }
    Ok(out)
}

fn print_human(v: &Value) {
    println!("players: {}, actions: {}", v["players"], v["actions"]);
    for (key, label) in [
        ("pure_nash", "pure Nash equilibria"),
        ("team_optima", "team optima"),
        ("mixed", "extreme mixed equilibria (vertex enumeration)"),
        ("lemke_howson", "Lemke-Howson accessible equilibria"),
        ("support_enumeration", "support enumeration"),
    ] {
        if let Some(Value::Array(list)) = v.get(key) {
            println!("{label}: {}", list.len());
            for e in list {
                println!("  {e}");
            }
        }
    }
    println!("solve time: {} s", v["solve_seconds"]);
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut path = None;
    let mut method = "all".to_string();
    let mut as_json = false;
    let mut writes: Vec<(nfg::NfgForm, String)> = Vec::new();
    let mut repeat = 1usize;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--json" => as_json = true,
            "--repeat" => match it.next().and_then(|r| r.parse().ok()) {
                Some(r) if r >= 1 => repeat = r,
                _ => {
                    eprintln!("--repeat needs a positive count");
                    return ExitCode::from(2);
                }
            },
            "--write-nfg" | "--write-nfg-payoffs" => {
                let form = if a == "--write-nfg" {
                    nfg::NfgForm::Outcomes
                } else {
                    nfg::NfgForm::Payoffs
                };
                let Some(out) = it.next() else {
                    eprintln!("{a} needs a file name");
                    return ExitCode::from(2);
                };
                writes.push((form, out.clone()));
            }
            "--method" => match it.next().map(String::as_str) {
                Some(m @ ("pure" | "team" | "mixed" | "all")) => method = m.to_string(),
                other => {
                    eprintln!("--method needs pure|team|mixed|all, got {other:?}");
                    return ExitCode::from(2);
                }
            },
            p => path = Some(p.to_string()),
        }
    }
    let game = if let Some(p) = path {
        match load(&p) {
            Ok(g) => g,
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::FAILURE;
            }
        }
    } else {
        // battle of the sexes, as a self-check
        let g = DenseGame::from_bimatrix(
            &[vec![-2.0, 0.0], vec![0.0, -1.0]],
            &[vec![-1.0, 0.0], vec![0.0, -2.0]],
        )
        .expect("valid game");
        let v = solve(&g, "all").expect("solvable");
        assert_eq!(v["pure_nash"], json!([[0, 0], [1, 1]]));
        assert_eq!(v["mixed"].as_array().map(Vec::len), Some(3));
        g
    };
    for (form, out) in &writes {
        let written = nfg::write(&game, "written by sweep-game", *form, &Limits::default())
            .map_err(|e| e.to_string())
            .and_then(|text| std::fs::write(out, text).map_err(|e| format!("{out}: {e}")));
        if let Err(e) = written {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    }
    match solve_fastest(&game, &method, repeat) {
        Ok(v) => {
            if as_json {
                println!("{v}");
            } else {
                print_human(&v);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}
