//! An expected-time run ([`sweep_planner::run_timed`]: every operator takes exactly its
//! expected time, the planner asked again whenever a robot is done) of the time-aware
//! planner to its end, in a generated office (seed 1) with robots spread over the sector
//! ids, exact or narrowed ([`sweep_planner::Candidates`]), to compare the makespans the
//! two plans lead to.
//!
//! `cargo run --release -p sweep-planner --example time_run -- SECTORS ROBOTS
//! exact|narrowed|default` prints whether the run completed, its rounds, its makespan
//! (simulated seconds) and the wall time it took.

#[path = "../tests/support/building.rs"]
mod support;

use std::time::Instant;
use sweep_planner::{Candidates, TimeAware, TimeCost, run_timed};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let number = |i: usize, default: usize| args.get(i).map_or(Ok(default), |a| a.parse());
    let (sectors, robots) = (number(0, 600)?, number(1, 100)?.max(1));
    let candidates = match args.get(2).map(String::as_str) {
        Some("exact") => Candidates::exact(),
        Some("narrowed") => Candidates::narrowed(),
        _ => Candidates::default(),
    };
    let (world, state) = support::case(sectors, robots, 1);
    let cost = TimeCost::default();
    let mut planner = TimeAware::with_candidates(cost, candidates);
    let clock = Instant::now();
    let run = run_timed(&world, &mut planner, state, &cost, 1_000_000)?;
    println!(
        "{robots} robots x {sectors} sectors, {candidates:?}: completed {}, {} rounds, makespan {:.1} s, {:.1} s wall",
        run.completed,
        run.rounds,
        run.makespan_s,
        clock.elapsed().as_secs_f64()
    );
    Ok(())
}
