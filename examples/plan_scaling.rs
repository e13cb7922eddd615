//! How the one-step planner scales: the time of one planning step (building the step
//! game and solving it) on the paper's office with 3 robots and on generated offices of
//! (10 robots, 100 sectors), (100, 1,000) and (1,000, 10,000); and the time of a whole
//! mission of 100 robots on 1,000 sectors. Exhaustive enumeration is tried where it
//! fits and reported refused where it does not.
//!
//! Run with `cargo run --release --example plan_scaling [-- --json]`; `--help` lists
//! the flags. A progress bar shows on a terminal (not with `--json`).

#[path = "cli/plan_scaling.rs"]
mod cli;
#[allow(dead_code, reason = "shared by the examples; each uses a part")]
#[macro_use]
#[path = "cli/common.rs"]
mod common;

use clap::Parser;
use std::time::Instant;
use sweep::core::{MissionState, Planner, SectorId, Topology};
use sweep::planner::{DoorTruth, Formulation, MissionConfig, OneStepNash, StepSolver, run_mission};
use sweep::world::{OfficeGenerator, World};

/// Mean seconds of one `plan` call over at least `min_runs` calls and 0.2 s.
fn time_step(
    planner: &mut OneStepNash,
    world: &World,
    state: &MissionState,
    min_runs: u32,
) -> Result<f64, sweep::planner::Error> {
    planner.plan(world, state)?; // warm the path cache and the allocator
    let start = Instant::now();
    let mut runs = 0u32;
    while runs < min_runs || start.elapsed().as_secs_f64() < 0.2 {
        std::hint::black_box(planner.plan(world, state)?);
        runs += 1;
    }
    Ok(start.elapsed().as_secs_f64() / f64::from(runs))
}

fn spread_starts(world: &World, robots: usize) -> Vec<SectorId> {
    let n = world.sector_count();
    (0..robots)
        .map(|i| SectorId((i * n / robots) as u32))
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let json = cli::Args::parse().json;
    let mut cases = Vec::new();
    let worlds: Vec<(World, usize)> = vec![
        (World::paper_office(), 3),
        (OfficeGenerator::new(100, 1).generate()?, 10),
        (OfficeGenerator::new(1_000, 1).generate()?, 100),
        (OfficeGenerator::new(10_000, 1).generate()?, 1_000),
    ];
    // 3 solvers per world, then the mission
    let bar = common::progress(3 * worlds.len() as u64 + 1, json, "cases");
    for (world, robots) in &worlds {
        let starts = if world.sector_count() == 12 {
            world.starts().to_vec()
        } else {
            spread_starts(world, *robots)
        };
        let state = MissionState::new(world.sector_count(), world.goals(), &starts, true);
        let solvers = [
            ("assignment", OneStepNash::default()),
            (
                "exhaustive",
                OneStepNash::default().with(Formulation::Team, StepSolver::Exhaustive),
            ),
            (
                "individual best-response",
                OneStepNash::default().with(Formulation::Individual, StepSolver::BestResponse),
            ),
        ];
        for (name, mut planner) in solvers {
            let runs = if world.sector_count() >= 10_000 {
                3
            } else {
                20
            };
            let entry = match time_step(&mut planner, world, &state, runs) {
                Ok(t) => {
                    serde_json::json!({"robots": robots, "sectors": world.sector_count(), "solver": name, "step_seconds": t})
                }
                Err(e) => {
                    serde_json::json!({"robots": robots, "sectors": world.sector_count(), "solver": name, "step_seconds": null, "refused": e.to_string()})
                }
            };
            if !json {
                bar.suspend(|| match entry["step_seconds"].as_f64() {
                    Some(t) => outln!(
                        "{robots:>5} robots {:>6} sectors  {name:<26} {:>12.1} µs per step",
                        world.sector_count(),
                        t * 1e6
                    ),
                    None => outln!(
                        "{robots:>5} robots {:>6} sectors  {name:<26} refused: {}",
                        world.sector_count(),
                        entry["refused"]
                    ),
                });
            }
            bar.inc(1);
            cases.push(entry);
        }
    }
    // A whole mission: 100 robots, 1,000 sectors.
    let (world, robots) = &worlds[2];
    let state = MissionState::new(
        world.sector_count(),
        world.goals(),
        &spread_starts(world, *robots),
        true,
    );
    let doors = DoorTruth::sample(world, 1);
    let mut w = world.clone();
    let start = Instant::now();
    let report = run_mission(
        &mut w,
        &mut OneStepNash::default(),
        state,
        &doors,
        &MissionConfig::default(),
    )?;
    let mission_seconds = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    if json {
        outln!(
            "{}",
            serde_json::json!({
                "cases": cases,
                "mission": {"robots": robots, "sectors": world.sector_count(), "steps": report.steps, "outcome": report.outcome, "mission_seconds": mission_seconds}
            })
        );
    } else {
        outln!(
            "mission: {robots} robots, {} sectors: {:?} in {} steps, {:.3} s",
            world.sector_count(),
            report.outcome,
            report.steps,
            mission_seconds
        );
    }
    Ok(())
}
