//! A pin of the time-aware planner's choices: digests of the actions it picks over seeded
//! sequences of steps, which a speed-up of the planner must not move, bit for bit.
//!
//! Each case folds every operator the planner returns (as its `Debug` text) into one
//! 64-bit FNV-1a digest:
//! - expected-time runs ([`run_timed`]) on the paper's office (3 robots), on generated
//!   buildings of 10 robots × 100 sectors and 20 × 200, and a few steps of 100 × 1,000;
//! - steps from seeded random mission states (robots in sectors and doors, some busy with
//!   a commitment under way, random sectors cleaned), on the office and on a generated
//!   building with a fifth of its doors seen closed.
//!
//! Beside the pins, the planner that keeps travel times between steps plans as a fresh
//! step game does while doors close between the steps.
//!
//! A commit that moves a pin must say why in its message; the failing assertion prints
//! the new value.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_core::{
    Commitment, DoorId, DoorState, MissionState, NodeId, Operator, Planner, SectorId, Topology,
};
use sweep_planner::{TimeAware, TimeCost, TimeStep, admissible, run_timed};
use sweep_world::{OfficeGenerator, World};

#[path = "support/random_robots.rs"]
mod random_robots;
use random_robots::robots_in_random_sectors;

/// Folds `bytes` into a 64-bit FNV-1a digest `hash`.
fn fold(hash: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(hash, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The FNV-1a offset basis: the digest of nothing.
const EMPTY: u64 = 0xcbf2_9ce4_8422_2325;

/// Folds an operator (its `Debug` text) into `hash`.
fn fold_op(hash: u64, op: Operator) -> u64 {
    fold(hash, format!("{op:?};").as_bytes())
}

/// The paper's office from its own starts (`sectors` = 12), or a generated building
/// (seed 1) of `sectors` with `robots` spread evenly over the sector ids, as the planner
/// bench has them; start sectors count as cleaned.
fn case(sectors: usize, robots: usize) -> (World, MissionState) {
    let (world, starts) = if sectors == 12 {
        let office = World::paper_office();
        let starts = office.starts().to_vec();
        (office, starts)
    } else {
        let spread = (0..robots).map(|i| SectorId((i * sectors / robots) as u32));
        let building = OfficeGenerator::new(sectors, 1).generate();
        (building.expect("a valid office"), spread.collect())
    };
    let state = MissionState::new(world.sector_count(), world.goals(), &starts, true);
    (world, state)
}

/// The digest of an expected-time run of at most `rounds` planning rounds.
fn run_digest(sectors: usize, robots: usize, rounds: usize) -> u64 {
    let (world, state) = case(sectors, robots);
    let cost = TimeCost::default();
    let run = run_timed(&world, &mut TimeAware::new(cost), state, &cost, rounds).expect("runs");
    let mut digest = EMPTY;
    for &(when, robot, op) in &run.log {
        digest = fold(digest, &when.to_bits().to_le_bytes());
        digest = fold(digest, &(robot as u64).to_le_bytes());
        digest = fold_op(digest, op);
    }
    fold(digest, &run.makespan_s.to_bits().to_le_bytes())
}

/// A random mission state of `world` with `robots` robots and about a `dirt` share of
/// its goals cleaned: a quarter of the robots stand in a door next to their sector, a
/// third are busy with an operator they began from there; and the busy robots'
/// commitments.
fn random_state(
    world: &World,
    robots: usize,
    dirt: f64,
    rng: &mut ChaCha8Rng,
) -> (MissionState, Vec<Option<Commitment>>) {
    let mut state = robots_in_random_sectors(world, robots, rng);
    for cleaned in &mut state.cleaned {
        *cleaned = rng.random_bool(0.9 * dirt);
    }
    let mut commitments = vec![None; robots];
    for (i, commitment) in commitments.iter_mut().enumerate() {
        if world.door_count() > 0 && rng.random_bool(0.25) {
            let d = DoorId(rng.random_range(0..world.door_count()) as u32);
            let sides = world.neighbours(NodeId::Door(d));
            if let Some(side) = sides.get(rng.random_range(0..sides.len().max(1))) {
                state.robots[i].node = NodeId::Door(d);
                state.robots[i].came_from = side.node.sector();
            }
        }
        if rng.random_bool(0.33) {
            let from = state.robots[i];
            let ops: Vec<Operator> = admissible(world, &state, &from)
                .into_iter()
                .filter(|&op| op != Operator::Wait)
                .collect();
            if let Some(&op) = ops.get(rng.random_range(0..ops.len().max(1))) {
                let elapsed = rng.random_range(0.0..60.0);
                *commitment = Some(Commitment::new(op, from.node, elapsed));
                if let Operator::Clean(s) = op {
                    state.cleaned[s.index()] = true;
                }
                state.robots[i].node = op.destination(from.node);
                state.robots[i].came_from = from.node.sector();
                state.robots[i].active = false;
            }
        }
    }
    (state, commitments)
}

/// The digest of the planner's actions over `steps` random states of `world` with
/// `robots` robots, drawn from `seed`.
fn random_states_digest(world: &World, robots: usize, steps: usize, seed: u64) -> u64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut planner = TimeAware::default();
    let mut digest = EMPTY;
    for step in 0..steps {
        let dirt = step as f64 / steps as f64;
        let (state, commitments) = random_state(world, robots, dirt, &mut rng);
        // states that do not follow each other: no robot was heading anywhere
        planner.forget_headings();
        let ops = planner
            .plan_committed(world, &state, &commitments)
            .expect("plans");
        digest = ops.into_iter().fold(digest, fold_op);
    }
    digest
}

#[test]
fn office_run_is_pinned() {
    assert_eq!(run_digest(12, 3, 1_000), 17_256_840_663_011_492_483);
}

#[test]
fn building_10x100_run_is_pinned() {
    assert_eq!(run_digest(100, 10, 1_000), 16_984_510_500_226_318_706);
}

#[test]
fn building_20x200_run_is_pinned() {
    assert_eq!(run_digest(200, 20, 1_000), 17_806_063_898_215_026_650);
}

#[test]
fn building_100x1000_steps_are_pinned() {
    assert_eq!(run_digest(1_000, 100, 40), 3_835_273_232_518_384_865);
}

#[test]
fn random_office_states_are_pinned() {
    let office = World::paper_office();
    assert_eq!(
        random_states_digest(&office, 3, 200, 7),
        4_758_764_789_431_939_799
    );
}

#[test]
fn random_states_with_closed_doors_are_pinned() {
    let mut world = OfficeGenerator::new(100, 3).generate().expect("an office");
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for d in 0..world.door_count() {
        if rng.random_bool(0.2) {
            world
                .set_door_state(DoorId(d as u32), DoorState::Closed)
                .expect("a door");
        }
    }
    assert_eq!(
        random_states_digest(&world, 10, 60, 5),
        14_801_884_533_360_398_306
    );
}

#[test]
fn kept_travel_times_change_no_plan() {
    // Doors close one by one between the steps, and the travel speed changes: the
    // planner, which keeps the travel times it looked up while the graph and the speed
    // stay the same, plans as a fresh step game.
    let mut world = OfficeGenerator::new(100, 5).generate().expect("an office");
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut planner = TimeAware::default();
    for step in 0..48_u32 {
        if step % 3 == 2 {
            let d = DoorId(rng.random_range(0..world.door_count()) as u32);
            world.set_door_state(d, DoorState::Closed).expect("a door");
        }
        if step % 8 == 5 {
            planner.cost.travel_speed = if step % 16 == 5 { 0.5 } else { 0.25 };
        }
        let dirt = f64::from(step) / 48.0;
        let (state, commitments) = random_state(&world, 10, dirt, &mut rng);
        planner.forget_headings();
        let kept = planner
            .plan_committed(&world, &state, &commitments)
            .expect("plans");
        let fresh = TimeStep::build(&world, &state, &commitments, &planner.cost).expect("a step");
        let fresh = fresh.operators(&fresh.solve(), state.robots.len());
        assert_eq!(kept, fresh, "step {step}");
    }
}
