//! Simulation speed: N Kheperas with 8 IR sensors each (default noise on), running
//! bump-and-turn for T simulated seconds with 10 ms steps in an empty arena scaled to
//! keep one robot per 2,000 cm² (1 robot: 40 × 50 cm; N robots: 0.4·√N × 0.5·√N m).
//! Robots start on a jittered grid with random headings (seeded).
//!
//! Run with `cargo run --release --example sim_speed -- --robots 1000 --seconds 10 --json`;
//! `--json` prints one JSON object:
//! `{"robots": N, "seconds": T, "dt": 0.01, "robot_steps_per_second": r, "real_time_factor": f}`.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::process::ExitCode;
use std::time::Instant;
use sweep::core::{Pose, Robot};
use sweep::khepera::KheperaParams;
use sweep::sim::{BumpAndTurn, SimConfig, Simulation, arena};

struct Args {
    robots: usize,
    seconds: f64,
    json: bool,
    seed: u64,
}

fn parse() -> Result<Args, String> {
    let mut args = Args {
        robots: 1,
        seconds: 10.0,
        json: false,
        seed: 1,
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = |name: &str| it.next().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            "--robots" => {
                args.robots = value("--robots")?
                    .parse()
                    .map_err(|e| format!("--robots: {e}"))?;
            }
            "--seconds" => {
                args.seconds = value("--seconds")?
                    .parse()
                    .map_err(|e| format!("--seconds: {e}"))?;
            }
            "--seed" => {
                args.seed = value("--seed")?
                    .parse()
                    .map_err(|e| format!("--seed: {e}"))?;
            }
            "--json" => args.json = true,
            other => return Err(format!("unknown argument {other}")),
        }
    }
    if args.robots == 0 || !(args.seconds.is_finite() && args.seconds > 0.0) {
        return Err("--robots must be ≥ 1 and --seconds positive".to_owned());
    }
    Ok(args)
}

fn main() -> ExitCode {
    let args = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!(
                "sim_speed: {e}\nusage: sim_speed [--robots N] [--seconds T] [--seed S] [--json]"
            );
            return ExitCode::from(2);
        }
    };
    let n = args.robots;
    let side = (n as f64).sqrt();
    let (width, height) = (0.4 * side, 0.5 * side);
    let world = arena(width, height, Vec::new()).expect("a valid arena");
    let dt = 0.01;
    let config = SimConfig {
        dt,
        seed: args.seed,
        record_every: 0,
    };
    let mut sim = Simulation::new(world, config).expect("a valid config");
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
        )
        .expect("a free start");
    }
    let start = Instant::now();
    let steps = sim.run_for(args.seconds).expect("a run");
    let elapsed = start.elapsed().as_secs_f64();
    let robot_steps = (n as u64 * steps) as f64;
    let rate = robot_steps / elapsed;
    let factor = args.seconds / elapsed;
    let bumps: usize = sim.robots().iter().map(|r| r.contacts().len()).sum();
    if args.json {
        println!(
            "{{\"robots\": {n}, \"seconds\": {}, \"dt\": {dt}, \"robot_steps_per_second\": {rate:.0}, \"real_time_factor\": {factor:.1}}}",
            args.seconds
        );
    } else {
        println!(
            "{n} robots, {} s simulated in {elapsed:.3} s of wall time: {rate:.0} robot-steps/s, {factor:.1}× real time ({bumps} robots touching something at the end)",
            args.seconds
        );
    }
    ExitCode::SUCCESS
}
