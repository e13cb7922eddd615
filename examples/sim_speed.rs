//! Simulation speed: N Kheperas with 8 IR sensors each (default noise on), running
//! bump-and-turn for T simulated seconds with 10 ms steps in an empty arena scaled to
//! keep one robot per 2,000 cm² (1 robot: 40 × 50 cm; N robots: 0.4·√N × 0.5·√N m).
//! Robots start on a jittered grid with random headings (seeded).
//!
//! Run with `cargo run --release --example sim_speed -- --robots 1000 --seconds 10 --json`;
//! `--json` prints one JSON object:
//! `{"robots": N, "seconds": T, "dt": 0.01, "robot_steps_per_second": r, "real_time_factor": f}`.
//! `--help` lists the flags; at most 1,000,000 robots.

#[path = "cli/sim_speed.rs"]
mod cli;
#[allow(dead_code, reason = "shared by the examples; each uses a part")]
#[macro_use]
#[path = "cli/common.rs"]
mod common;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::process::ExitCode;
use std::time::Instant;
use sweep::core::{Pose, Robot};
use sweep::khepera::KheperaParams;
use sweep::sim::{BumpAndTurn, SimConfig, Simulation, arena};

fn main() -> ExitCode {
    let args = <cli::Args as clap::Parser>::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("sim_speed: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &cli::Args) -> Result<(), sweep::sim::Error> {
    // at most MAX_ROBOTS (clap checks), so this fits
    let n = usize::try_from(args.robots).unwrap_or(usize::MAX);
    let side = (n as f64).sqrt();
    let (width, height) = (0.4 * side, 0.5 * side);
    let world = arena(width, height, Vec::new())?;
    let dt = 0.01;
    let config = SimConfig {
        dt,
        seed: args.seed,
        record_every: 0,
    };
    let mut sim = Simulation::new(world, config)?;
    let columns = side.ceil() as usize;
    let rows = n.div_ceil(columns);
    let (cw, ch) = (width / columns as f64, height / rows as f64);
    let mut place = ChaCha8Rng::seed_from_u64(args.seed);
    for i in 0..n {
        let (c, r) = (i % columns, i / columns);
        let jitter = (0.5 * cw - 0.04).min(0.5 * ch - 0.04).max(0.0);
        let x = (c as f64 + 0.5) * cw + place.random_range(-jitter..=jitter);
        let y = (r as f64 + 0.5) * ch + place.random_range(-jitter..=jitter);
        let theta = place.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        sim.add_khepera(
            KheperaParams::khepera_ii(),
            Pose::new(x, y, theta),
            BumpAndTurn::default(),
        )?;
    }
    let start = Instant::now();
    let steps = sim.run_for(args.seconds)?;
    let elapsed = start.elapsed().as_secs_f64();
    let robot_steps = (n as u64 * steps) as f64;
    let rate = robot_steps / elapsed;
    let factor = args.seconds / elapsed;
    let bumps: usize = sim.robots().iter().map(|r| r.contacts().len()).sum();
    if args.json {
        outln!(
            "{{\"robots\": {n}, \"seconds\": {}, \"dt\": {dt}, \"robot_steps_per_second\": {rate:.0}, \"real_time_factor\": {factor:.1}}}",
            args.seconds
        );
    } else {
        outln!(
            "{n} robots, {} s simulated in {elapsed:.3} s of wall time: {rate:.0} robot-steps/s, {factor:.1}× real time ({bumps} robots touching something at the end)",
            args.seconds
        );
    }
    Ok(())
}
