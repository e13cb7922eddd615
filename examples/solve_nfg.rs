//! Solve a game stored as a Gambit `.nfg` file (or as a `gambit_peer.py` JSON game) and
//! print its equilibria.
//!
//! ```text
//! cargo run --release --example solve_nfg -- GAME.nfg [--method NAME] [--json]
//!     [--time-budget SECONDS] [--max-iterations N] [--objective welfare|PLAYER] [--coarse]
//!     [--exact] [--repeat R]
//!     [--write-nfg OUT.nfg] [--write-nfg-payoffs OUT.nfg]
//! ```
//!
//! `--method` takes Gambit's names — `enumpure`, `enummixed`, `lcp`, `lp`, `simpdiv`,
//! `gnm`, `ipa`, `liap`, `logit`, `enumpoly` — and `ce` (correlated equilibrium), or this
//! crate's `pure`, `team`, `mixed`, `all` (the default). With `--json`, exactly one JSON
//! object goes to stdout. For one of Gambit's methods:
//! `{"players": N, "actions": [k1, ...], "method": NAME, "equilibria": [[[p, ...], ...], ...],
//! "max_regret": r, "termination": "...", "solve_seconds": t}`, each equilibrium a list
//! per player of probabilities over that player's strategies; for `ce`,
//! `"correlated": {"profiles": [[a1, ..., aN], ...], "probabilities": [...]}` (0-based pure
//! profiles of positive probability), maximising welfare or, with `--objective P`, player
//! P's (0-based) payoff; `--coarse` asks for a coarse correlated equilibrium. With
//! `--exact`, `enummixed` and `lcp` add `"equilibria_exact"` (under `all`:
//! `"enummixed_exact"`, `"lcp_exact"`): each equilibrium re-solved on its supports in
//! exact fractions, printed as Gambit does (`"1/3"`), `null` where that fails. `pure`, `team`, `mixed` and `all` print
//! `"pure_nash"` (sorted 0-based profiles), `"team_optima"` and `"team_cost"` (team),
//! `"mixed"` (vertex enumeration), `"lemke_howson"`, `"support_enumeration"` and
//! `"max_regret"` (two players); `all` adds one key per method of Gambit's that applies,
//! named as the method, and `"correlated"`. `enumpoly` also prints `"non_isolated"`
//! (under `all`: `"enumpoly_non_isolated"`): the supports whose solutions are not all
//! isolated, each with its `"kind"`, a `"point"` and whether that is an equilibrium;
//! `all` runs it only on games of at most 2^20 support profiles.
//!
//! Every run has a time budget (`--time-budget`, default 10 s), shared by the methods of
//! `all` (each gets an equal share of what is left); a method whose budget runs out is
//! listed in `"budget_exhausted"` with what it had found, and `all` goes on with the
//! next. `solve_seconds` times the solve alone, not the parse (with `--repeat R`, the
//! fastest of R solves). `--write-nfg` / `--write-nfg-payoffs` also write the game with
//! this crate's `.nfg` writer (outcome-list / payoff-list form). Without a game it solves
//! a built-in battle of the sexes and checks the answer.

#[allow(dead_code, reason = "shared by the examples; each uses a part")]
#[macro_use]
#[path = "cli/common.rs"]
mod common;

use std::process::ExitCode;
use std::time::{Duration, Instant};

use serde_json::{Value, json};
use sweep_game::algo::{
    CeObjective, CorrelatedLp, EnumPoly, GAMBIT_METHODS, LemkeHowson, PureNash, SupportEnumeration,
    VertexEnumeration, exact_bimatrix, format_rational, is_method_name, max_regret, solver_by_name,
    team_optima,
};
use sweep_game::{
    DenseGame, Equilibrium, Error, Flow, Game, Limits, MixedProfile, ProfileSpace, Solver, nfg,
};

const USAGE: &str = "usage: solve_nfg [GAME.nfg|GAME.json] [--method NAME] [--json] \
[--time-budget SECONDS] [--max-iterations N] [--objective welfare|PLAYER] [--coarse] [--exact] \
[--repeat R] [--write-nfg OUT] [--write-nfg-payoffs OUT]
methods: enumpure enummixed lcp lp simpdiv gnm ipa liap logit enumpoly ce pure team mixed all";

/// `all` runs `enumpoly` on games of at most this many support profiles, `Π (2^k_i − 1)`.
const ENUMPOLY_MAX_SUPPORTS: u64 = 1 << 20;

/// The default time budget of a run (all methods together), in seconds.
const DEFAULT_BUDGET_S: f64 = 10.0;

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

/// The run's options.
#[derive(Clone, Copy)]
struct Budget {
    deadline: Instant,
    max_iterations: Option<u64>,
    /// the `ce` method's objective and kind
    ce: CorrelatedLp,
    /// also print exact fractions for enummixed / lcp
    exact: bool,
}

impl Budget {
    /// Limits with an equal share (1 / `share`) of the time left.
    fn limits(&self, share: usize) -> Limits {
        let left = self.deadline.saturating_duration_since(Instant::now());
        let mut l = Limits::default().with_time_limit(left / share.max(1) as u32);
        if let Some(m) = self.max_iterations {
            l = l.with_max_iterations(m);
        }
        l
    }
}

/// Runs `f`; a budget that runs out is noted in `out["budget_exhausted"]` (with the
/// method and what it had found) and yields `None`.
fn within<T>(
    out: &mut Value,
    limits: &Limits,
    f: impl FnOnce(&Limits) -> Result<T, Error>,
) -> Result<Option<T>, Error> {
    match f(limits) {
        Ok(v) => Ok(Some(v)),
        Err(e) => {
            let Error::BudgetExhausted { method, found, .. } = &e else {
                return Err(e);
            };
            let note = json!({"method": method, "found": found.len(), "error": e.to_string()});
            match out.get_mut("budget_exhausted") {
                Some(Value::Array(list)) => list.push(note),
                _ => out["budget_exhausted"] = json!([note]),
            }
            Ok(None)
        }
    }
}

/// Whether `method` applies to `game` (for `all`).
fn applies(method: &str, game: &DenseGame) -> bool {
    match method {
        "enummixed" | "lcp" => game.num_players() == 2,
        "lp" => game.num_players() == 2 && is_zero_sum(game),
        // all isolated equilibria: only where the support profiles are few
        "enumpoly" => game
            .actions()
            .iter()
            .try_fold(1u64, |n, &k| n.checked_mul((1u64 << k.min(63)) - 1))
            .is_some_and(|n| n <= ENUMPOLY_MAX_SUPPORTS),
        _ => true,
    }
}

fn is_zero_sum(game: &DenseGame) -> bool {
    let sum = |p: &[usize]| game.cost(0, p) + game.cost(1, p);
    let first = sum(&[0, 0]);
    game.num_players() == 2
        && game
            .space()
            .iter()
            .all(|p| (sum(&p) - first).abs() <= 1e-9 * (1.0 + first.abs()))
}

/// Solves with one named method; `None` if the name is unknown or not implemented.
/// Fills `key` (the equilibria) and, for a single method, the regret and termination.
fn gambit_method(
    game: &DenseGame,
    method: &str,
    (ce, exact): (CorrelatedLp, bool),
    limits: &Limits,
    out: &mut Value,
    key: &str,
) -> Result<bool, Error> {
    let solver: Box<dyn Solver<DenseGame>> = if method == "ce" {
        Box::new(ce)
    } else if let Some(s) = solver_by_name(method) {
        s
    } else {
        return Ok(false);
    };
    // enumpoly also lists the supports whose solutions are not isolated
    let mut non_isolated = None;
    let Some(s) = within(out, limits, |l| {
        if method == "enumpoly" {
            let r = EnumPoly::default().enumerate(game, l, &mut |_| Flow::Continue)?;
            non_isolated = Some(r.non_isolated);
            Ok(r.solution)
        } else {
            solver.solve(game, l)
        }
    })?
    else {
        return Ok(true);
    };
    if let Some(list) = non_isolated {
        let name = if key == "equilibria" {
            "non_isolated".into()
        } else {
            format!("{key}_non_isolated")
        };
        out[name] = Value::Array(
            list.iter()
                .map(|x| {
                    json!({"support": x.support, "kind": format!("{:?}", x.kind),
                        "point": x.point.probabilities(), "equilibrium": x.equilibrium})
                })
                .collect(),
        );
    }
    let mut worst: f64 = 0.0;
    let mut list = Vec::new();
    for e in &s.equilibria {
        let p = match e {
            Equilibrium::Correlated(c) => {
                out["correlated"] = json!({"profiles": c.profiles, "probabilities": c.probabilities, "max_violation": c.max_violation});
                continue;
            }
            Equilibrium::Pure(p) => MixedProfile::pure(game, p)?,
            Equilibrium::Mixed { profile, .. } => profile.clone(),
            _ => continue,
        };
        worst = worst.max(max_regret(game, &p, &Limits::default())?);
        list.push(json!(p.probabilities()));
    }
    if exact && matches!(method, "enummixed" | "lcp") {
        let mut fractions = Vec::new();
        for p in s.mixed() {
            fractions.push(match exact_bimatrix(game, &p, &Limits::default())? {
                Some(q) => json!(
                    q.iter()
                        .map(|row| row.iter().map(format_rational).collect::<Vec<_>>())
                        .collect::<Vec<_>>()
                ),
                None => Value::Null,
            });
        }
        out[format!("{key}_exact")] = Value::Array(fractions);
    }
    if method != "ce" {
        out[key] = Value::Array(list);
    }
    if key == "equilibria" {
        out["max_regret"] = json!(worst);
        out["termination"] = json!(format!("{:?}", s.termination));
    }
    Ok(true)
}

fn solve(game: &DenseGame, method: &str, budget: Budget) -> Result<Value, Error> {
    let mut out = json!({
        "players": game.num_players(),
        "actions": game.actions(),
    });
    let t0 = Instant::now();
    if GAMBIT_METHODS.contains(&method) {
        out["method"] = json!(method);
        if !gambit_method(
            game,
            method,
            (budget.ce, budget.exact),
            &budget.limits(1),
            &mut out,
            "equilibria",
        )? {
            return Err(Error::Solver {
                method: "solve_nfg",
                reason: format!("method '{method}' is not implemented in this version"),
            });
        }
        out["solve_seconds"] = json!(t0.elapsed().as_secs_f64());
        return Ok(out);
    }
    // the legacy methods, then (for all) Gambit's
    let mut left = match method {
        "all" => 3 + GAMBIT_METHODS.iter().filter(|m| applies(m, game)).count(),
        _ => 3,
    };
    if matches!(method, "pure" | "all") {
        let l = budget.limits(left);
        if let Some(s) = within(&mut out, &l, |l| PureNash.solve(game, l))? {
            out["pure_nash"] = json!(s.pure());
        }
    }
    left -= 1;
    if matches!(method, "team" | "all") {
        let l = budget.limits(left);
        if let Some(t) = within(&mut out, &l, |l| team_optima(game, l))? {
            out["team_optima"] = json!(t.profiles);
            out["team_cost"] = json!(t.cost);
        }
    }
    left -= 1;
    let mut worst_regret: f64 = 0.0;
    if matches!(method, "mixed" | "all") && game.num_players() == 2 {
        let l = budget.limits(left);
        let third = Limits {
            time_limit: l.time_limit.map(|t| t / 3),
            ..l
        };
        let mut lists = Vec::new();
        for solver in [
            &LemkeHowson::all() as &dyn Solver<DenseGame>,
            &VertexEnumeration,
            &SupportEnumeration,
        ] {
            let found = within(&mut out, &third, |l| solver.solve(game, l))?
                .map(|s| s.mixed())
                .unwrap_or_default();
            for p in &found {
                worst_regret = worst_regret.max(max_regret(game, p, &Limits::default())?);
            }
            lists.push(found);
        }
        out["lemke_howson"] = mixed_json(&lists[0]);
        out["mixed"] = mixed_json(&lists[1]);
        out["support_enumeration"] = mixed_json(&lists[2]);
    }
    left -= 1;
    if method == "all" {
        for m in GAMBIT_METHODS.iter().filter(|m| applies(m, game)) {
            let l = budget.limits(left);
            gambit_method(game, m, (budget.ce, budget.exact), &l, &mut out, m)?;
            left -= 1;
        }
    }
    out["solve_seconds"] = json!(t0.elapsed().as_secs_f64());
    if out.get("mixed").is_some() {
        out["max_regret"] = json!(worst_regret);
    }
    if out.get("pure_nash").is_none() && method != "team" {
        out["pure_nash"] = json!(PureNash.solve(game, &Limits::default())?.pure());
    }
    Ok(out)
}

fn print_human(v: &Value) {
    outln!("players: {}, actions: {}", v["players"], v["actions"]);
    for (key, label) in [
        ("pure_nash", "pure Nash equilibria"),
        ("team_optima", "team optima"),
        ("mixed", "extreme mixed equilibria (vertex enumeration)"),
        ("lemke_howson", "Lemke-Howson accessible equilibria"),
        ("support_enumeration", "support enumeration"),
        ("equilibria", "equilibria"),
    ] {
        if let Some(Value::Array(list)) = v.get(key) {
            outln!("{label}: {}", list.len());
            for e in list {
                outln!("  {e}");
            }
        }
    }
    for m in GAMBIT_METHODS {
        if let Some(Value::Array(list)) = v.get(*m) {
            outln!("{m}: {} equilibria", list.len());
        }
    }
    if let Some(c) = v.get("correlated") {
        outln!("correlated equilibrium: {c}");
    }
    for key in ["non_isolated", "enumpoly_non_isolated"] {
        if let Some(Value::Array(list)) = v.get(key) {
            outln!("supports with non-isolated solutions: {}", list.len());
            for x in list {
                outln!(
                    "  {} {}: {} (an equilibrium: {})",
                    x["kind"],
                    x["support"],
                    x["point"],
                    x["equilibrium"]
                );
            }
        }
    }
    if let Some(Value::Array(list)) = v.get("budget_exhausted") {
        for b in list {
            outln!("budget exhausted: {}", b["error"]);
        }
    }
    outln!("solve time: {} s", v["solve_seconds"]);
}

/// The parsed command line.
struct Args {
    path: Option<String>,
    method: String,
    as_json: bool,
    writes: Vec<(nfg::NfgForm, String)>,
    repeat: usize,
    budget_s: f64,
    max_iterations: Option<u64>,
    ce: CorrelatedLp,
    exact: bool,
}

fn parse_args(args: &[String]) -> Result<Args, String> {
    let mut a = Args {
        path: None,
        method: "all".into(),
        as_json: false,
        writes: Vec::new(),
        repeat: 1,
        budget_s: DEFAULT_BUDGET_S,
        max_iterations: None,
        ce: CorrelatedLp::default(),
        exact: false,
    };
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let mut value = |what: &str| it.next().cloned().ok_or(format!("{arg} needs {what}"));
        match arg.as_str() {
            "--json" => a.as_json = true,
            "--repeat" => {
                a.repeat = value("a count")?
                    .parse()
                    .ok()
                    .filter(|&r| r >= 1)
                    .ok_or("--repeat needs a positive count")?;
            }
            "--time-budget" => {
                a.budget_s = value("seconds")?
                    .parse()
                    .ok()
                    .filter(|s: &f64| s.is_finite() && *s > 0.0 && *s < 1e9)
                    .ok_or("--time-budget needs a positive number of seconds")?;
            }
            "--max-iterations" => {
                a.max_iterations = Some(
                    value("a count")?
                        .parse()
                        .map_err(|_| "--max-iterations needs a count")?,
                );
            }
            "--coarse" => a.ce.coarse = true,
            "--exact" => a.exact = true,
            "--objective" => {
                a.ce.objective = match value("welfare or a player")?.as_str() {
                    "welfare" => CeObjective::Welfare,
                    p => CeObjective::Player(
                        p.parse()
                            .map_err(|_| "--objective needs 'welfare' or a 0-based player")?,
                    ),
                };
            }
            "--write-nfg" => a.writes.push((nfg::NfgForm::Outcomes, value("a file")?)),
            "--write-nfg-payoffs" => a.writes.push((nfg::NfgForm::Payoffs, value("a file")?)),
            "--method" => {
                let m = value("a method name")?;
                if m != "all" && !is_method_name(&m) {
                    return Err(format!("unknown method '{m}'"));
                }
                a.method = m;
            }
            flag if flag.starts_with("--") => return Err(format!("unknown flag {flag}")),
            p => a.path = Some(p.to_string()),
        }
    }
    Ok(a)
}

fn main() -> ExitCode {
    let raw: Vec<String> = std::env::args().skip(1).collect();
    if raw.iter().any(|a| a == "--help" || a == "-h") {
        outln!("{USAGE}");
        return ExitCode::SUCCESS;
    }
    let args = match parse_args(&raw) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    let budget = || Budget {
        deadline: Instant::now() + Duration::from_secs_f64(args.budget_s),
        max_iterations: args.max_iterations,
        ce: args.ce,
        exact: args.exact,
    };
    let game = if let Some(p) = &args.path {
        match load(p) {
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
        let v = solve(&g, "all", budget()).expect("solvable");
        assert_eq!(v["pure_nash"], json!([[0, 0], [1, 1]]));
        assert_eq!(v["mixed"].as_array().map(Vec::len), Some(3));
        g
    };
    for (form, out) in &args.writes {
        let written = nfg::write(&game, "written by sweep-game", *form, &Limits::default())
            .map_err(|e| e.to_string())
            .and_then(|text| std::fs::write(out, text).map_err(|e| format!("{out}: {e}")));
        if let Err(e) = written {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    }
    let mut best: Option<Value> = None;
    for _ in 0..args.repeat {
        match solve(&game, &args.method, budget()) {
            Ok(v) => {
                if best
                    .as_ref()
                    .is_none_or(|b| v["solve_seconds"].as_f64() < b["solve_seconds"].as_f64())
                {
                    best = Some(v);
                }
            }
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::FAILURE;
            }
        }
    }
    let v = best.unwrap_or_default();
    if args.as_json {
        outln!("{v}");
    } else {
        print_human(&v);
    }
    ExitCode::SUCCESS
}
