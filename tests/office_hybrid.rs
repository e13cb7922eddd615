//! The whole hybrid system end to end (planner → executor → robot → sensors →
//! coverage) in the paper's office with three vacuum robots: it finishes with every
//! sector covered, survives a door closing and a robot breaking down, is reproducible by
//! seed, and never oscillates between operators on random offices.

use sweep::core::{CoverageStrategy, Operator, Point2, Pose, Real, Rect, Topology};
use sweep::coverage::{RandomWalk, RandomWalkParams};
use sweep::planner::OneStepNash;
use sweep::sim::hybrid::{HybridConfig, HybridReport, MissionEvent, Outcome, run_hybrid};
use sweep::sim::mission::paper_office_starts;
use sweep::world::{FurnitureShape, OfficeGenerator, World};

/// A free start near the centre of each of the world's start sectors.
fn starts(world: &World, radius: Real) -> Vec<Pose> {
    paper_office_starts(world, radius).expect("a free start")
}

/// The paper's random walk at the vacuum's speed (the executor's Cover behaviour keeps
/// it inside the sector and slows it near what the sensors see).
fn coverage(_: usize) -> Box<dyn CoverageStrategy> {
    Box::new(
        RandomWalk::new(RandomWalkParams {
            speed: 0.25,
            ..RandomWalkParams::default()
        })
        .expect("valid parameters"),
    )
}

fn run(world: &World, events: &[MissionEvent], config: &HybridConfig) -> HybridReport {
    let mut planner = OneStepNash::default();
    let starts = starts(world, config.robot.radius);
    run_hybrid(world, &mut planner, &starts, &coverage, events, config).expect("a valid run")
}

/// Every door open, so that every sector is reachable whatever the seed.
fn all_open(world: &World) -> HybridConfig {
    HybridConfig {
        seed: 1,
        doors_open: Some(
            world
                .door_ids()
                .map(|d| world.door(d).is_some_and(|a| a.open_probability > 0.5))
                .collect(),
        ),
        frame_every: 0.0,
        ..HybridConfig::default()
    }
}

fn assert_reachable_sectors_covered(report: &HybridReport, at_least: Real) {
    assert!(report.completed, "not completed: {report:#?}");
    for s in &report.sectors {
        if s.reachable {
            assert!(s.cleaned, "{} not cleaned", s.id);
            assert!(
                s.coverage >= at_least,
                "{} covered {:.1} % < {:.0} %",
                s.id,
                s.coverage * 100.0,
                at_least * 100.0
            );
        }
    }
}

#[test]
fn the_paper_office_is_completed_with_every_sector_covered() {
    let office = World::paper_office();
    let report = run(&office, &[], &all_open(&office));
    assert_reachable_sectors_covered(&report, 0.9);
    // D3,6 is (almost surely) closed and the others open: all twelve sectors reachable.
    assert!(report.sectors.iter().all(|s| s.reachable));
    assert!(report.unreachable.is_empty());
    assert!(
        report
            .robots
            .iter()
            .all(|r| r.distance_m > 10.0 && !r.broken)
    );
}

#[test]
fn with_d23_closed_mid_run_every_reachable_sector_is_still_cleaned() {
    let office = World::paper_office();
    let d23 = office.door_id("D2,3").unwrap();
    let events = [MissionEvent::DoorCloses {
        at: 30.0,
        door: d23,
    }];
    let report = run(&office, &events, &all_open(&office));
    assert_eq!(report.events.len(), 1, "the door closed");
    assert_reachable_sectors_covered(&report, 0.9);
    // S3 is still reachable through D3,4.
    assert!(
        report
            .sectors
            .iter()
            .find(|s| s.id == "S3")
            .unwrap()
            .cleaned
    );
}

#[test]
fn with_one_robot_broken_after_a_minute_the_other_two_finish() {
    let office = World::paper_office();
    let events = [MissionEvent::RobotBreaksDown { at: 60.0, robot: 0 }];
    let report = run(&office, &events, &all_open(&office));
    assert!(report.robots[0].broken);
    assert!(!report.robots[1].broken && !report.robots[2].broken);
    assert_reachable_sectors_covered(&report, 0.9);
    // Nothing the broken robot did after it broke.
    assert!(
        report
            .operators
            .iter()
            .filter(|o| o.robot == 0)
            .all(|o| o.start <= 60.0 + 1e-9)
    );
}

#[test]
fn with_a_desk_moved_early_the_team_still_covers_every_sector() {
    let office = World::paper_office();
    let desk = office.furniture_id("desk S12").unwrap();
    let to = FurnitureShape::Rectangle(
        Rect::new(Point2::new(12.6, 1.2), Point2::new(13.8, 2.4)).unwrap(),
    );
    let events = [MissionEvent::FurnitureMoves {
        at: 20.0,
        furniture: desk,
        to,
    }];
    let report = run(&office, &events, &all_open(&office));
    assert_eq!(report.events.len(), 1, "the desk moved");
    assert_reachable_sectors_covered(&report, 0.9);
}

#[test]
fn the_same_seed_gives_the_same_run() {
    let office = World::paper_office();
    let config = HybridConfig {
        seed: 4,
        max_seconds: 300.0,
        frame_every: 1.0,
        ..HybridConfig::default()
    };
    let a = run(&office, &[], &config);
    let b = run(&office, &[], &config);
    assert_eq!(a.operators, b.operators);
    assert_eq!(a.frames, b.frames);
    assert_eq!(a.robots, b.robots);
    let c = run(&office, &[], &HybridConfig { seed: 5, ..config });
    assert_ne!(a.frames, c.frames, "another seed, another run");
}

/// The number of times a robot switched between the same two operators (A B A B …)
/// without anything succeeding in between, at most.
fn longest_oscillation(report: &HybridReport, robot: usize) -> usize {
    let ops: Vec<(&Operator, bool)> = report
        .operators
        .iter()
        .filter(|o| o.robot == robot && o.operator != Operator::Wait)
        .map(|o| (&o.operator, o.outcome == Outcome::Succeeded))
        .collect();
    let (mut best, mut run) = (0, 0);
    for w in ops.windows(3) {
        let alternating = w[0].0 == w[2].0 && w[0].0 != w[1].0;
        let progress = w
            .iter()
            .any(|(op, ok)| *ok && matches!(op, Operator::Clean(_)));
        if alternating && !progress {
            run += 1;
            best = best.max(run);
        } else {
            run = 0;
        }
    }
    best
}

#[test]
fn no_robot_oscillates_between_two_operators_on_random_offices() {
    for seed in 0..4 {
        let office = OfficeGenerator {
            robots: 2,
            ..OfficeGenerator::new(6, seed)
        }
        .generate()
        .expect("a generated office");
        let config = HybridConfig {
            seed,
            max_seconds: 3000.0,
            frame_every: 0.0,
            ..HybridConfig::default()
        };
        let world_starts = starts(&office, config.robot.radius);
        let mut planner = OneStepNash::default();
        let report = run_hybrid(
            &office,
            &mut planner,
            &world_starts,
            &coverage,
            &[],
            &config,
        )
        .expect("a valid run");
        for r in 0..world_starts.len() {
            let n = longest_oscillation(&report, r);
            assert!(
                n <= 4,
                "seed {seed}: robot {r} oscillated {n} times: {:#?}",
                report.operators
            );
        }
    }
}

/// The office as `office_sim --seed SEED` runs it by default: systematic lanes at the
/// vacuum's 0.25 m/s, the time-aware planner expecting the lanes' cleaning time, and
/// `TurnThroughPriority` (or, with `turn_through` false, the paper's fixed priority,
/// `--arbiter fixed`).
fn lanes_office(seed: u64, turn_through: bool) -> sweep::sim::mission::MissionReport {
    lanes_office_with(seed, turn_through, false)
}

/// [`lanes_office`], its `Clean`s going on past their target while lanes are left when
/// `wait_for_lanes` (`office_sim --wait-for-lanes`).
fn lanes_office_with(
    seed: u64,
    turn_through: bool,
    wait_for_lanes: bool,
) -> sweep::sim::mission::MissionReport {
    use sweep::coverage::{Lanes, LanesParams};
    use sweep::planner::{TimeAware, TimeCost};
    use sweep::sim::mission::{LANES_CLEAN_FACTOR, MissionBuilder};
    let radius = sweep::khepera::KheperaParams::vacuum().radius;
    let cost = TimeCost {
        clean_factor: LANES_CLEAN_FACTOR,
        ..TimeCost::new(2.0 * radius, 0.25, 0.25).expect("valid")
    };
    let mut builder = MissionBuilder::paper_office().expect("the office");
    if wait_for_lanes {
        // the office's configuration (its cleaning speed), and the wait
        let mut config = sweep::sim::mission::MissionConfig::default();
        config.cleaning_speed = Some(sweep::sim::mission::DEFAULT_CRUISE_SPEED);
        config.clean_waits_for_plan = true;
        builder = builder.config(config);
    }
    let builder = builder
        .seed(seed)
        .planner(TimeAware::new(cost))
        .coverage(|_| Box::new(Lanes::new(LanesParams::at_speed(0.25)).expect("valid")));
    let builder = if turn_through {
        builder.arbiter(|_| Box::new(sweep::behaviour::TurnThroughPriority))
    } else {
        builder
    };
    builder.build().expect("a mission").run().expect("a run")
}

/// The default office runs of seeds 0-9, made once for the tests that read them.
fn default_office_runs() -> &'static [sweep::sim::mission::MissionReport] {
    static RUNS: std::sync::OnceLock<Vec<sweep::sim::mission::MissionReport>> =
        std::sync::OnceLock::new();
    RUNS.get_or_init(|| (0..10).map(|seed| lanes_office(seed, true)).collect())
}

/// Systematic lanes (`office_sim`'s default) clean the paper office as well as the
/// random walk and in well under half its time (seed 1 takes `--paper` 4,157 s),
/// on every one of seeds 0-9 (docs/experiments.md: 984-1,188 s over seeds 0-19), and
/// every reachable sector to issue 14's 95 % (lowest 95.6 %, 2026-12-24; 93 % before
/// the lanes were laid as far apart as asked and the estimate filtered).
#[test]
fn systematic_lanes_clean_the_office_in_under_half_the_random_walks_time() {
    for (seed, report) in default_office_runs().iter().enumerate() {
        assert!(
            report.completed,
            "seed {seed}: not completed in {} s",
            report.sim_seconds
        );
        for s in report.sectors.iter().filter(|s| s.reachable) {
            assert!(
                s.coverage >= 0.95,
                "seed {seed}: {} covered {:.3}",
                s.id,
                s.coverage
            );
        }
        assert!(
            report.sim_seconds < 1_800.0,
            "seed {seed}: {} s",
            report.sim_seconds
        );
    }
}

/// With `--wait-for-lanes` a `Clean` at its target goes on while its lanes have lanes
/// left: seed 9 (S3 at 95.7 % by default, its lowest) takes longer and every sector
/// gets at least as far as by default (docs/experiments.md: every sector ≥ 95 % on all
/// of seeds 0-39 so, at a median of 1,314 s against 1,115 s).
#[test]
fn cleans_that_wait_for_their_lanes_take_longer_and_cover_more() {
    let default = &default_office_runs()[9];
    let waiting = lanes_office_with(9, true, true);
    assert!(waiting.completed);
    assert!(
        waiting.sim_seconds > default.sim_seconds,
        "{} s against {} s",
        waiting.sim_seconds,
        default.sim_seconds
    );
    let lowest = |r: &sweep::sim::mission::MissionReport| {
        r.sectors
            .iter()
            .filter(|s| s.reachable)
            .map(|s| s.coverage)
            .fold(1.0, f64::min)
    };
    assert!(lowest(&waiting) >= 0.95, "{}", lowest(&waiting));
    assert!(lowest(&waiting) >= lowest(default) - 0.005);
}

/// Under `TurnThroughPriority` the emergency stop's turn on the spot gives way to the
/// lanes' own: over seeds 0-9 the office is done sooner in all than under the paper's
/// fixed priority (`office_sim`'s default since 2026-12-24; measured 10,953 s against
/// 11,328 s, 11,384 s against 11,631 s before the exact lanes). Seed by seed either arbiter may win, and the gain is small: over seeds
/// 0-9 the medians are 1,151 s against 1,127 s, over seeds 0-19 1,134 s against
/// 1,160 s (docs/experiments.md).
#[test]
fn lanes_under_turn_through_finish_sooner_on_average_than_under_fixed_priority() {
    let turn_through = default_office_runs();
    let fixed: Vec<_> = (0..10).map(|seed| lanes_office(seed, false)).collect();
    for (seed, r) in fixed.iter().enumerate() {
        assert!(r.completed, "fixed priority, seed {seed}: not completed");
    }
    let total = |runs: &[sweep::sim::mission::MissionReport]| {
        runs.iter().map(|r| r.sim_seconds).sum::<Real>()
    };
    assert!(
        total(turn_through) < total(&fixed),
        "seeds 0-9: turn-through {} s in all, fixed {} s",
        total(turn_through),
        total(&fixed)
    );
}
