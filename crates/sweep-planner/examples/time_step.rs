//! One time-aware planning step, repeated: the building-scale case of the planner bench
//! (`time_aware_plan/100x1000`: a generated office of 1,000 sectors, seed 1, 100 robots
//! spread over it, every sector a dirty goal but the starts) planned `STEPS` times, for a
//! profiler (callgrind counts the same instructions every run) and for a quick timing.
//!
//! `cargo run --release -p sweep-planner --example time_step -- [SECTORS [ROBOTS [STEPS
//! [WORDS]]]]` (defaults 1000 100 10) prints the mean wall time of a step, the plan's
//! makespan estimate and the first robots' operators. The trailing words: `fresh` gives
//! every step a planner of its own, which keeps no travel times from an earlier step
//! (the world's shortest-path rows stay cached); `exact` plans exactly at any size,
//! `narrowed` narrows at any size ([`sweep_planner::Candidates`]; by default, above
//! 250,000 robots × goals).

use std::time::Instant;
use sweep_core::{MissionState, Planner, SectorId, Topology};
use sweep_planner::{Candidates, TimeAware, TimeCost, TimeStep};
use sweep_world::OfficeGenerator;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let word = |args: &mut Vec<String>, w: &str| {
        let found = args.iter().any(|a| a == w);
        args.retain(|a| a != w);
        found
    };
    let fresh = word(&mut args, "fresh");
    let candidates = if word(&mut args, "exact") {
        Candidates::exact()
    } else if word(&mut args, "narrowed") {
        Candidates::narrowed()
    } else {
        Candidates::default()
    };
    let args: Vec<usize> = args.iter().map(|a| a.parse()).collect::<Result<_, _>>()?;
    let sectors = args.first().copied().unwrap_or(1_000);
    let robots = args.get(1).copied().unwrap_or(100).max(1);
    let steps = args.get(2).copied().unwrap_or(10).max(1);
    let world = OfficeGenerator::new(sectors, 1).generate()?;
    let starts: Vec<SectorId> = (0..robots)
        .map(|i| SectorId((i * sectors / robots) as u32))
        .collect();
    let state = MissionState::new(world.sector_count(), world.goals(), &starts, true);
    let cost = TimeCost::default();
    let mut planner = TimeAware::with_candidates(cost, candidates);
    // the world's shortest-path rows are cached on first use, as in the bench's warm-up
    let first = planner.plan(&world, &state)?;
    let clock = Instant::now();
    for _ in 0..steps {
        if fresh {
            planner = TimeAware::with_candidates(cost, candidates);
        }
        std::hint::black_box(planner.plan(&world, &state)?);
    }
    let mean = clock.elapsed().as_secs_f64() / steps as f64;
    let kind = if fresh {
        "a fresh planner"
    } else {
        "one planner"
    };
    println!(
        "{robots} robots x {sectors} sectors, {kind}: {:.3} ms a step",
        mean * 1e3
    );
    let step = TimeStep::build_narrowed(&world, &state, &[], &cost, &candidates)?;
    let narrowed = candidates.narrows(robots, step.goals.len());
    println!(
        "plan ({}): makespan estimate {:.1} s",
        if narrowed { "narrowed" } else { "exact" },
        step.makespan(&step.solve())
    );
    let shown: Vec<String> = first
        .iter()
        .take(5)
        .map(|o| o.notation(&world).to_string())
        .collect();
    println!("first operators: {}", shown.join(" "));
    Ok(())
}
