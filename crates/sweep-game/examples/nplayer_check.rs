//! Runs N-player methods on seeded random games, or on every `.nfg` file of a
//! directory, and prints for each method how often it reaches an equilibrium, its worst
//! regret (relative to the cost range), its iterations and its time.
//!
//! ```text
//! cargo run --release -p sweep-game --example nplayer_check -- \
//!     [--methods liap,logit,simpdiv] [--games 50] [--first 0] [--players 3] [--actions 3] [--levels 100]
//!     [--dir DIR] [--verbose]
//! ```
//!
//! With `--dir`, the games are the directory's `.nfg` files with three or more players
//! (searched recursively) instead of random games.
//!
//! The method `logit-branch` measures the logit tracer's ends instead: per game, whether
//! `logit` (as `solve_nfg`) reaches regret ≤ 1e-6 of the range; whether its trace stalls
//! (the same tracer without the pure-equilibrium fallback ends `Stalled`, and whether
//! above that regret); and whether the point it returns is the end of the branch, that is within
//! 1e-4 (max-norm) of the end of the pure trace (no polish, no fallback) where that
//! trace reaches the tolerance.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Parser;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_game::algo::{LogitQre, SimplicialSubdivision, max_regret, solver_by_name};
use sweep_game::nfg;
use sweep_game::prelude::*;

/// The command line.
#[derive(Parser, Debug)]
#[command(about = "N-player methods on random games or on a directory of .nfg games")]
struct Args {
    /// Methods to run, comma-separated (names as `solve_nfg --method`, and
    /// `simpdiv-grid`: simplicial subdivision without polish, to 1e-6 of the range).
    #[arg(long, default_value = "liap,logit,simpdiv", value_delimiter = ',')]
    methods: Vec<String>,
    /// Number of random games (seeds `first`, `first + 1`, …).
    #[arg(long, default_value_t = 50)]
    games: u64,
    /// The seed of the first random game.
    #[arg(long, default_value_t = 0)]
    first: u64,
    /// Players of each random game.
    #[arg(long, default_value_t = 3)]
    players: usize,
    /// Actions of each player of a random game.
    #[arg(long, default_value_t = 3)]
    actions: usize,
    /// Random costs are drawn from `0..levels`.
    #[arg(long, default_value_t = 100)]
    levels: u32,
    /// Solve the `.nfg` games of three or more players under this directory instead.
    #[arg(long)]
    dir: Option<PathBuf>,
    /// Print one line per game.
    #[arg(long)]
    verbose: bool,
}

fn nfg_files(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let p = entry?.path();
        if p.is_dir() {
            nfg_files(&p, out)?;
        } else if p.extension().is_some_and(|e| e == "nfg") {
            out.push(p);
        }
    }
    Ok(())
}

fn games(args: &Args) -> Result<Vec<(String, DenseGame)>, Box<dyn std::error::Error>> {
    let Some(dir) = &args.dir else {
        return (args.first..args.first + args.games)
            .map(|seed| {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let space = ProfileSpace::new(&vec![args.actions; args.players])?;
                let g =
                    DenseGame::from_fn(space, |_, _| f64::from(rng.random_range(0..args.levels)))?;
                Ok((format!("seed {seed}"), g))
            })
            .collect();
    };
    let mut files = Vec::new();
    nfg_files(dir, &mut files)?;
    files.sort();
    let mut out = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f)?;
        let g = nfg::parse(&text, &Limits::default())?.game;
        if g.num_players() >= 3 {
            out.push((f.display().to_string(), g));
        }
    }
    Ok(out)
}

/// The relative regret of each profile `s` reports (the largest) and the first profile.
fn outcome(g: &DenseGame, s: &Solution) -> Result<(f64, Option<MixedProfile>), Error> {
    let max = g.costs().iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = g.costs().iter().copied().fold(f64::INFINITY, f64::min);
    let mut worst = 0.0_f64;
    for p in s.mixed() {
        worst = worst.max(max_regret(g, &p, &Limits::default())? / (max - min).max(1e-300));
    }
    Ok((worst, s.mixed().first().cloned()))
}

/// The `logit-branch` measurement (see the crate docs above).
fn logit_branch(games: &[(String, DenseGame)], verbose: bool) -> Result<(), Error> {
    let limits = Limits::default();
    let no_fallback = LogitQre {
        pure_fallback: false,
        ..LogitQre::default()
    };
    let pure_trace = LogitQre {
        polish_from: 0.0,
        ..no_fallback
    };
    let (mut solved, mut stalled, mut stalled_far) = (0, 0, 0);
    let (mut traced, mut on_branch, mut off_branch) = (0, 0, 0);
    for (name, g) in games {
        let t = Instant::now();
        let (r, p) = outcome(g, &LogitQre::default().solve(g, &limits)?)?;
        let dt = t.elapsed().as_secs_f64();
        let stall = no_fallback.solve(g, &limits)?;
        let (rs, _) = outcome(g, &stall)?;
        let (rt, end) = outcome(g, &pure_trace.solve(g, &limits)?)?;
        solved += usize::from(r <= 1e-6);
        stalled += usize::from(stall.termination == Termination::Stalled);
        stalled_far += usize::from(rs > 1e-6);
        let mut verdict = "trace stalls";
        if rt <= 1e-6
            && let (Some(p), Some(end)) = (&p, &end)
        {
            traced += 1;
            if p.distance(end) <= 1e-4 {
                on_branch += 1;
                verdict = "on the branch";
            } else {
                off_branch += 1;
                verdict = "OFF the branch";
            }
        }
        if verbose || rs > 1e-6 || verdict == "OFF the branch" {
            println!(
                "logit-branch: {name}: logit {r:.1e} in {dt:.3} s, without fallback {rs:.1e} \
                 ({:?}, {} steps), pure trace {rt:.1e}: {verdict}",
                stall.termination, stall.iterations
            );
        }
    }
    println!(
        "logit-branch: {} games: logit reaches 1e-6 of the range on {solved}; without the \
         fallback the trace stalls on {stalled}, above 1e-6 on {stalled_far}; the pure trace \
         reaches 1e-6 on {traced}, where logit's answer is its end on {on_branch} and \
         elsewhere on {off_branch}",
        games.len()
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let games = games(&args)?;
    for method in &args.methods {
        if method == "logit-branch" {
            logit_branch(&games, args.verbose)?;
            continue;
        }
        let solver: Box<dyn Solver<DenseGame>> = if method == "simpdiv-grid" {
            Box::new(SimplicialSubdivision::grid_only(1e-6))
        } else {
            solver_by_name(method).ok_or(format!("unknown method {method}"))?
        };
        let (mut complete, mut worst, mut total, mut iterations) = (0, 0.0_f64, 0.0, 0);
        for (name, g) in &games {
            let max = g.costs().iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let min = g.costs().iter().copied().fold(f64::INFINITY, f64::min);
            let t = Instant::now();
            let s = solver.solve(g, &Limits::default())?;
            let dt = t.elapsed().as_secs_f64();
            total += dt;
            iterations += s.iterations;
            let mut here = 0.0_f64;
            for p in s.mixed() {
                here = here.max(max_regret(g, &p, &Limits::default())? / (max - min).max(1e-300));
            }
            if s.is_complete() {
                complete += 1;
                worst = worst.max(here);
            } else {
                println!(
                    "{method}: {name} {:?}, relative regret {here:.1e}",
                    s.termination
                );
            }
            if args.verbose {
                println!(
                    "{method}: {name}: {:?} {} iterations, relative regret {here:.1e}, {dt:.6} s",
                    s.termination, s.iterations
                );
            }
        }
        println!(
            "{method}: {complete}/{} complete, worst relative regret {worst:.1e}, {iterations} iterations, {total:.3} s",
            games.len()
        );
    }
    Ok(())
}
