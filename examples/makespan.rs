//! The exact min-makespan baseline on the paper's office beside the two one-step
//! planners, in expected time: for each seed the doors are drawn as the mission draws
//! them (`DoorTruth::sample`), every sector's cleaning time is its area × (1 + c) ÷
//! (0.34 m × 0.25 m/s), travel runs at 0.25 m/s along shortest paths, and
//!
//! - `baseline`: the optimal split of the sectors between the three robots (exact DP
//!   over subsets, knowing which doors are open);
//! - `time` / `paper`: the time-aware and the paper's planner run in expected time
//!   (`run_timed`: every operator takes its expected duration, replanning as robots
//!   finish, no physics).
//!
//! Run with `cargo run --release --example makespan -- [SEEDS] [--clean-factor F]`
//! (default 10: seeds 0..10; F: a `Clean` takes F × the ideal sweep time, default 1);
//! `--json` prints one JSON object per seed.

use sweep::core::{DoorObservation, DoorState, MissionState, Topology};
use sweep::planner::{
    DoorTruth, MakespanInstance, OneStepNash, TimeAware, TimeCost, min_makespan, run_timed,
};
use sweep::world::World;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut seeds = 10u64;
    let mut json = false;
    let mut cost = TimeCost::default();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        if arg == "--json" {
            json = true;
        } else if arg == "--clean-factor" {
            let f = args.next().ok_or("--clean-factor: expected a number")?;
            cost.clean_factor = f
                .parse()
                .map_err(|_| format!("--clean-factor {f}: not a number"))?;
            cost.validate()?;
        } else {
            seeds = arg
                .parse()
                .map_err(|_| format!("{arg}: expected a number of seeds or --json"))?;
        }
    }
    if !json {
        println!("seed | baseline s | time-aware s | paper s");
        println!("---|---|---|---");
    }
    for seed in 0..seeds {
        let mut world = World::paper_office();
        let truth = DoorTruth::sample(&world, seed);
        let doors: Vec<_> = world.door_ids().collect();
        for d in doors {
            let state = if truth.is_open(d) {
                DoorState::Open
            } else {
                DoorState::Closed
            };
            world.observe_door(d, state);
        }
        let state = MissionState::new(world.sector_count(), world.goals(), world.starts(), false);
        let (instance, _) = MakespanInstance::from_mission(&world, &state, &cost);
        let baseline = min_makespan(&instance)?;
        let time = run_timed(
            &world,
            &mut TimeAware::new(cost),
            state.clone(),
            &cost,
            10_000,
        )?;
        let paper = run_timed(&world, &mut OneStepNash::default(), state, &cost, 10_000)?;
        assert!(time.completed && paper.completed, "seed {seed}");
        assert!(baseline.makespan <= time.makespan_s + 1e-9);
        assert!(baseline.makespan <= paper.makespan_s + 1e-9);
        if std::env::var_os("MAKESPAN_LOG").is_some() {
            for run in [&time, &paper] {
                eprintln!("seed {seed}, {}:", run.planner);
                for (at, robot, op) in &run.log {
                    eprintln!("  {at:7.1} s  robot {robot}  {}", op.notation(&world));
                }
            }
        }
        if json {
            println!(
                "{}",
                serde_json::json!({
                    "seed": seed,
                    "baseline_s": baseline.makespan,
                    "time_s": time.makespan_s,
                    "paper_s": paper.makespan_s,
                    "routes": baseline.routes,
                })
            );
        } else {
            println!(
                "{seed} | {:.0} | {:.0} | {:.0}",
                baseline.makespan, time.makespan_s, paper.makespan_s
            );
        }
    }
    Ok(())
}
