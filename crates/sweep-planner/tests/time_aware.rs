//! The time-aware planner on toy worlds, and the min-makespan baseline against brute
//! force.

use proptest::prelude::*;
use sweep_core::{MissionState, Operator, Planner, SectorId};
use sweep_planner::{
    MakespanInstance, OneStepNash, TimeAware, TimeCost, TimeStep, min_makespan, run_timed,
};
use sweep_world::{SectorSpec, World, WorldSpec};

/// Sectors side by side in one row, `widths[i]` × 4 m each, each linked to the next
/// (parts of one corridor: GoTo between them).
fn row(widths: &[f64]) -> World {
    let mut x = 0.0;
    let sectors = widths
        .iter()
        .enumerate()
        .map(|(i, &w)| {
            let s = SectorSpec {
                id: format!("S{i}"),
                top_left: [x, 4.0],
                bottom_right: [x + w, 0.0],
                centre: None,
                cluttering: 0.0,
            };
            x += w;
            s
        })
        .collect();
    World::from_spec(&WorldSpec {
        name: "row".to_owned(),
        wall_reflectivity: 0.9,
        sectors,
        doors: Vec::new(),
        links: (1..widths.len())
            .map(|i| [format!("S{}", i - 1), format!("S{i}")])
            .collect(),
        furniture: Vec::new(),
        goals: None,
        starts: Vec::new(),
    })
    .expect("a valid row")
}

fn s(i: u32) -> SectorId {
    SectorId(i)
}

#[test]
fn a_robot_with_nothing_left_waits() {
    let world = row(&[1.0, 1.0, 1.0]);
    // Only S2 is dirty and robot 0 stands in it: robot 1 has nothing left.
    let state = MissionState::new(3, &[s(2)], &[s(2), s(0)], false);
    let ops = TimeAware::default().plan(&world, &state).unwrap();
    assert_eq!(ops, [Operator::Clean(s(2)), Operator::Wait]);
    // Everything clean: everyone waits.
    let done = MissionState::new(3, &[s(0)], &[s(0), s(1)], true);
    let ops = TimeAware::default().plan(&world, &done).unwrap();
    assert_eq!(ops, [Operator::Wait, Operator::Wait]);
    // With a dirty sector left it can reach, it never waits.
    let far = MissionState::new(3, &[s(2)], &[s(0)], false);
    let ops = TimeAware::default().plan(&world, &far).unwrap();
    assert_eq!(ops, [Operator::GoTo(s(0), s(1))]);
}

#[test]
fn two_robots_are_not_sent_to_the_same_small_sector() {
    // S2 is small (1 m wide) between the robots in S1 and S3; S6 is a big room further on.
    let world = row(&[1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 4.0]);
    let state = MissionState::new(7, &[s(2), s(6)], &[s(1), s(3)], false);
    let ops = TimeAware::default().plan(&world, &state).unwrap();
    let into_s2 = ops
        .iter()
        .filter(|op| matches!(op, Operator::GoTo(_, t) if *t == s(2)))
        .count();
    assert_eq!(into_s2, 1, "{ops:?}");
    assert_eq!(ops[1], Operator::GoTo(s(3), s(4)), "the other heads for S6");
    // The only dirty sector left is S2: one goes in, the other waits.
    let state = MissionState::new(7, &[s(2)], &[s(1), s(3)], false);
    let ops = TimeAware::default().plan(&world, &state).unwrap();
    assert_eq!(ops, [Operator::GoTo(s(1), s(2)), Operator::Wait]);
}

#[test]
fn the_biggest_job_is_taken_first_and_the_split_is_balanced() {
    // A big room S0 (4 m wide) beside the robots' start S1, then three small rooms.
    let world = row(&[4.0, 1.0, 1.0, 1.0, 1.0]);
    let goals = [s(0), s(2), s(3), s(4)];
    let state = MissionState::new(5, &goals, &[s(1), s(1)], true);
    let cost = TimeCost::default();
    let step = TimeStep::build(&world, &state, &[], &cost).unwrap();
    let profile = step.solve();
    let ops = step.operators(&profile, 2);
    assert!(ops.contains(&Operator::GoTo(s(1), s(0))), "{ops:?}");
    assert!(ops.contains(&Operator::GoTo(s(1), s(2))), "{ops:?}");
    // Run to the end: within 5 % of the exact min-makespan split, and no later than
    // the paper's planner.
    let time = run_timed(
        &world,
        &mut TimeAware::new(cost),
        state.clone(),
        &cost,
        1000,
    )
    .unwrap();
    assert!(time.completed);
    let (instance, _) = MakespanInstance::from_mission(&world, &state, &cost);
    let best = min_makespan(&instance).unwrap();
    assert!(
        time.makespan_s <= 1.05 * best.makespan,
        "{} vs {}",
        time.makespan_s,
        best.makespan
    );
    let paper = run_timed(&world, &mut OneStepNash::default(), state, &cost, 1000).unwrap();
    assert!(paper.completed);
    assert!(time.makespan_s <= paper.makespan_s + 1e-9);
}

#[test]
fn the_time_aware_planner_completes_random_offices() {
    use sweep_world::OfficeGenerator;
    let cost = TimeCost::default();
    for seed in 0..48u64 {
        let Ok(world) = OfficeGenerator::new(6 + seed as usize % 25, seed).generate() else {
            continue;
        };
        let robots = 1 + (seed as usize) % 4;
        let starts: Vec<SectorId> = (0..robots)
            .map(|i| world.starts()[i % world.starts().len()])
            .collect();
        let state = MissionState::new(world.sectors().len(), world.goals(), &starts, false);
        let run = run_timed(&world, &mut TimeAware::new(cost), state, &cost, 10_000).unwrap();
        assert!(
            run.completed,
            "seed {seed}: {} rounds, {} s",
            run.rounds, run.makespan_s
        );
    }
}

/// Every split of the jobs and every order of each robot's share.
fn brute_force(instance: &MakespanInstance) -> f64 {
    let m = instance.clean.len();
    let n = instance.start.len();
    let mut best = f64::INFINITY;
    let mut owner = vec![0usize; m];
    loop {
        let mut makespan: f64 = 0.0;
        for r in 0..n {
            let jobs: Vec<usize> = (0..m).filter(|&j| owner[j] == r).collect();
            makespan = makespan.max(best_order(instance, r, &jobs));
        }
        best = best.min(makespan);
        // next assignment (base-n counter)
        let mut k = 0;
        while k < m {
            owner[k] += 1;
            if owner[k] < n {
                break;
            }
            owner[k] = 0;
            k += 1;
        }
        if k == m {
            return best;
        }
    }
}

fn best_order(instance: &MakespanInstance, r: usize, jobs: &[usize]) -> f64 {
    fn go(inst: &MakespanInstance, at: Option<usize>, r: usize, left: &mut Vec<usize>) -> f64 {
        if left.is_empty() {
            return 0.0;
        }
        let mut best = f64::INFINITY;
        for k in 0..left.len() {
            let j = left.remove(k);
            let travel = at.map_or(inst.start[r][j], |i| inst.travel[i][j]);
            best = best.min(travel + inst.clean[j] + go(inst, Some(j), r, left));
            left.insert(k, j);
        }
        best
    }
    go(instance, None, r, &mut jobs.to_vec())
}

fn instance() -> impl Strategy<Value = MakespanInstance> {
    (1usize..=3, 0usize..=6).prop_flat_map(|(n, m)| {
        (
            proptest::collection::vec(0.0f64..50.0, m),
            proptest::collection::vec(proptest::collection::vec(0.0f64..20.0, m), n),
            proptest::collection::vec(proptest::collection::vec(0.0f64..20.0, m), m),
        )
            .prop_map(|(clean, start, travel)| MakespanInstance {
                clean,
                start,
                travel,
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(14), ..ProptestConfig::default() })]

    #[test]
    fn the_baseline_matches_brute_force(instance in instance()) {
        let plan = min_makespan(&instance).unwrap();
        let brute = brute_force(&instance);
        prop_assert!((plan.makespan - brute).abs() <= 1e-9 * brute.max(1.0), "{} vs {brute}", plan.makespan);
        // The routes are a split of the jobs that achieves it.
        let mut seen = vec![false; instance.clean.len()];
        let mut latest: f64 = 0.0;
        for (r, route) in plan.routes.iter().enumerate() {
            let mut t = 0.0;
            for (k, &j) in route.iter().enumerate() {
                prop_assert!(!seen[j]);
                seen[j] = true;
                t += if k == 0 { instance.start[r][j] } else { instance.travel[route[k - 1]][j] };
                t += instance.clean[j];
            }
            prop_assert!((t - plan.finish[r]).abs() <= 1e-9 * t.max(1.0));
            latest = latest.max(t);
        }
        prop_assert!(seen.iter().all(|&s| s));
        prop_assert!((latest - plan.makespan).abs() <= 1e-9 * latest.max(1.0));
    }
}

#[test]
fn bad_instances_are_errors() {
    let mut instance = MakespanInstance {
        clean: vec![1.0, 2.0],
        start: vec![vec![0.0, 1.0]],
        travel: vec![vec![0.0, 1.0]],
    };
    assert!(matches!(
        min_makespan(&instance),
        Err(sweep_planner::Error::SizeMismatch { what: "travel", .. })
    ));
    instance.travel.push(vec![1.0, f64::NAN]);
    assert!(matches!(
        min_makespan(&instance),
        Err(sweep_planner::Error::InvalidParameter { name: "travel", .. })
    ));
    instance.travel[1][1] = 0.0;
    instance.start[0][1] = f64::INFINITY;
    assert!(matches!(
        min_makespan(&instance),
        Err(sweep_planner::Error::Unreachable { job: 1 })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: proptest::test_runner::RngSeed::Fixed(15), ..ProptestConfig::default() })]

    /// With doors that turn out closed (the topological mission: a traversal of a
    /// closed door fails and the map learns it), every reachable goal still gets cleaned
    /// and the rest is reported unreachable: the time-aware planner never stalls.
    #[test]
    fn with_closed_doors_every_reachable_goal_is_cleaned(sectors in 2usize..40, robots in 1usize..6, seed in any::<u64>()) {
        use sweep_planner::{DoorTruth, MissionConfig, Outcome, mission::step_bound, run_mission};
        let Ok(mut world) = sweep_world::OfficeGenerator::new(sectors, seed).generate() else {
            return Ok(());
        };
        let doors = DoorTruth::sample(&world, seed ^ 0x5eed);
        let starts: Vec<SectorId> = (0..robots)
            .map(|i| world.starts()[i % world.starts().len()])
            .collect();
        let state = MissionState::new(world.sectors().len(), world.goals(), &starts, seed % 2 == 0);
        let goals = state.uncleaned_goals().count();
        let config = MissionConfig {
            max_steps: 4 * step_bound(&world, robots, goals),
            ..MissionConfig::default()
        };
        let report = run_mission(&mut world, &mut TimeAware::default(), state, &doors, &config).unwrap();
        prop_assert!(
            matches!(report.outcome, Outcome::Completed | Outcome::Unreachable),
            "{:?} after {} steps", report.outcome, report.steps
        );
    }
}
