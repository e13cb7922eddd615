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
//! Run with `cargo run --release --example makespan -- [SEEDS] [--clean-factor F]
//! [--split-area A]` (default 10: seeds 0..10; F: a `Clean` takes F × the ideal sweep
//! time, default 1; A: the office's sectors above A m² split into parts,
//! `sweep_sim::SplitSectors`); `--json` prints one JSON object per seed. With more than
//! `MAX_JOBS` (16) sectors the exact baseline is out of reach and its column shows the
//! lower bound Σ cleaning times ÷ robots instead (marked ≥).

use sweep::core::{DoorObservation, DoorState, MissionState, Real, SectorId, Topology};
use sweep::planner::makespan::MAX_JOBS;
use sweep::planner::{
    DoorTruth, MakespanInstance, OneStepNash, TimeAware, TimeCost, min_makespan, run_timed,
};
use sweep::sim::{SplitParams, SplitSectors};
use sweep::world::World;

/// The office as the mission plans on it: whole, or split above `split` m².
fn office(split: Option<Real>) -> Result<Box<dyn Office>, Box<dyn std::error::Error>> {
    Ok(match split {
        None => Box::new(World::paper_office()),
        Some(a) => Box::new(SplitSectors::new(
            World::paper_office(),
            SplitParams::new(a)?,
        )?),
    })
}

/// A world whose doors can be set.
trait Office: Topology + DoorObservation {
    /// The sectors the team starts in (the parts holding the world's start points).
    fn start_sectors(&self) -> Vec<SectorId>;
}

impl Office for World {
    fn start_sectors(&self) -> Vec<SectorId> {
        self.starts().to_vec()
    }
}

impl Office for SplitSectors<World> {
    fn start_sectors(&self) -> Vec<SectorId> {
        let inner = self.inner();
        inner
            .starts()
            .iter()
            .filter_map(|&s| self.sector_at(inner.sector(s)?.centre))
            .collect()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut seeds = 10u64;
    let mut json = false;
    let mut cost = TimeCost::default();
    let mut split = None;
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
        } else if arg == "--split-area" {
            let a = args.next().ok_or("--split-area: expected an area (m²)")?;
            split = Some(
                a.parse::<Real>()
                    .map_err(|_| format!("--split-area {a}: not a number"))?,
            );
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
        let mut world = office(split)?;
        let truth = DoorTruth::sample(&*world, seed);
        let doors: Vec<_> = world.door_ids().collect();
        for d in doors {
            let state = if truth.is_open(d) {
                DoorState::Open
            } else {
                DoorState::Closed
            };
            world.observe_door(d, state);
        }
        let state = MissionState::new(
            world.sector_count(),
            world.goals(),
            &world.start_sectors(),
            false,
        );
        let (instance, _) = MakespanInstance::from_mission(&*world, &state, &cost);
        // exact when it fits, else the lower bound of perfectly shared cleaning
        let (baseline, routes) = if instance.clean.len() <= MAX_JOBS {
            let plan = min_makespan(&instance)?;
            (plan.makespan, Some(plan.routes))
        } else {
            let robots = instance.start.len().max(1) as Real;
            (instance.clean.iter().sum::<Real>() / robots, None)
        };
        let time = run_timed(
            &*world,
            &mut TimeAware::new(cost),
            state.clone(),
            &cost,
            10_000,
        )?;
        let paper = run_timed(&*world, &mut OneStepNash::default(), state, &cost, 10_000)?;
        assert!(time.completed && paper.completed, "seed {seed}");
        assert!(baseline <= time.makespan_s + 1e-9);
        assert!(baseline <= paper.makespan_s + 1e-9);
        if std::env::var_os("MAKESPAN_LOG").is_some() {
            for run in [&time, &paper] {
                eprintln!("seed {seed}, {}:", run.planner);
                for (at, robot, op) in &run.log {
                    eprintln!("  {at:7.1} s  robot {robot}  {}", op.notation(&*world));
                }
            }
        }
        if json {
            println!(
                "{}",
                serde_json::json!({
                    "seed": seed,
                    "baseline_s": baseline,
                    "baseline_exact": routes.is_some(),
                    "time_s": time.makespan_s,
                    "paper_s": paper.makespan_s,
                    "routes": routes,
                })
            );
        } else {
            let mark = if routes.is_some() { "" } else { "≥ " };
            println!(
                "{seed} | {mark}{baseline:.0} | {:.0} | {:.0}",
                time.makespan_s, paper.makespan_s
            );
        }
    }
    Ok(())
}
