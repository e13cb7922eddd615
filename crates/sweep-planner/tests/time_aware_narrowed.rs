//! The time-aware plan narrowed to candidates ([`Candidates`]) against the exact plan:
//! the same goals get a robot, each once; the makespan estimate stays close; below the
//! default threshold nothing changes; and a pin of a narrowed run.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
#[path = "support/building.rs"]
mod building;

use building::case;
use sweep_core::{DoorId, DoorState, Planner, Topology};
use sweep_planner::{Candidates, TimeAware, TimeCost, TimeStep, run_timed};

/// The goals routed in `step`, sorted, and whether any is routed twice.
fn routed(step: &TimeStep) -> (Vec<usize>, bool) {
    let mut goals: Vec<usize> = step.routes.iter().flatten().copied().collect();
    goals.sort_unstable();
    let before = goals.len();
    goals.dedup();
    (goals.clone(), goals.len() != before)
}

#[test]
fn narrowed_plans_route_every_goal_the_exact_plan_routes() {
    let cost = TimeCost::default();
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for (sectors, robots, seed) in [(200, 20, 1), (300, 40, 2), (400, 10, 3)] {
        let (mut world, mut state) = case(sectors, robots, seed);
        // a tenth of the doors seen closed, and a few goals already clean
        for d in 0..world.door_count() {
            if rng.random_bool(0.1) {
                world
                    .set_door_state(DoorId(d as u32), DoorState::Closed)
                    .expect("a door");
            }
        }
        for s in 0..sectors {
            if rng.random_bool(0.2) {
                state.cleaned[s] = true;
            }
        }
        let exact = TimeStep::build_narrowed(&world, &state, &[], &cost, &Candidates::exact())
            .expect("a step");
        let narrowed =
            TimeStep::build_narrowed(&world, &state, &[], &cost, &Candidates::narrowed())
                .expect("a step");
        let (exact_goals, _) = routed(&exact);
        let (narrowed_goals, twice) = routed(&narrowed);
        assert!(!twice, "{sectors} sectors: a goal routed twice");
        assert_eq!(narrowed_goals, exact_goals, "{sectors} sectors");
        assert_eq!(narrowed_goals.len(), exact.goals.len(), "{sectors} sectors");
    }
}

#[test]
fn narrowed_makespan_estimates_stay_near_the_exact_ones() {
    let cost = TimeCost::default();
    for (sectors, robots) in [(600, 100), (300, 30)] {
        let (world, state) = case(sectors, robots, 1);
        let estimate = |candidates: Candidates| {
            let step =
                TimeStep::build_narrowed(&world, &state, &[], &cost, &candidates).expect("a step");
            step.makespan(&step.solve())
        };
        let (exact, narrowed) = (
            estimate(Candidates::exact()),
            estimate(Candidates::narrowed()),
        );
        assert!(
            narrowed <= 1.1 * exact,
            "{robots} x {sectors}: narrowed {narrowed} s against exact {exact} s"
        );
    }
}

#[test]
fn below_the_threshold_the_default_plan_is_exact() {
    let (world, state) = case(500, 50, 4);
    let ops = |candidates| {
        TimeAware::with_candidates(TimeCost::default(), candidates)
            .plan(&world, &state)
            .expect("plans")
    };
    assert!(!Candidates::default().narrows(50, 500));
    assert_eq!(ops(Candidates::default()), ops(Candidates::exact()));
    assert_ne!(ops(Candidates::narrowed()), ops(Candidates::exact()));
}

/// Folds `bytes` into a 64-bit FNV-1a digest `hash`.
fn fold(hash: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(hash, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[test]
fn a_narrowed_run_is_pinned() {
    // An expected-time run of 10 robots in 100 sectors to its end, always narrowed: a
    // pin for the narrowed code as time_aware_pin.rs pins the exact one (a change that
    // moves it must say why). The exact plan's run ends at 2,464.5 s.
    let (world, state) = case(100, 10, 1);
    let cost = TimeCost::default();
    let mut planner = TimeAware::with_candidates(cost, Candidates::narrowed());
    let run = run_timed(&world, &mut planner, state, &cost, 1_000).expect("runs");
    assert!(run.completed);
    assert!(
        (run.makespan_s - 2_501.454).abs() < 0.01,
        "{}",
        run.makespan_s
    );
    let mut digest = 0xcbf2_9ce4_8422_2325;
    for &(when, robot, op) in &run.log {
        digest = fold(digest, &when.to_bits().to_le_bytes());
        digest = fold(digest, &(robot as u64).to_le_bytes());
        digest = fold(digest, format!("{op:?};").as_bytes());
    }
    let digest = fold(digest, &run.makespan_s.to_bits().to_le_bytes());
    assert_eq!(
        digest, 920_538_399_985_720_164,
        "makespan {} s",
        run.makespan_s
    );
}
