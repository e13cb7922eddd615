//! The time-aware planner's memory of where each robot was heading: a robot that reaches
//! the dirty goal its last plan led it to cleans it, where a plan made afresh may send it
//! on and give the room to a robot behind it (the door livelock of docs/maps.md).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_core::{MissionState, NodeId, Operator, Planner};
use sweep_planner::{Claims, TimeAware, TimeStep};
use sweep_world::{OfficeGenerator, World};

#[path = "support/random_robots.rs"]
mod random_robots;
use random_robots::robots_in_random_sectors;

/// Robots in random sectors of `world`, about `dirt` of its goals left dirty.
fn random_state(world: &World, robots: usize, dirt: f64, rng: &mut ChaCha8Rng) -> MissionState {
    let mut state = robots_in_random_sectors(world, robots, rng);
    for cleaned in &mut state.cleaned {
        *cleaned = !rng.random_bool(dirt);
    }
    state
}

#[test]
fn a_robot_that_reaches_the_goal_it_was_heading_for_cleans_it() {
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let (mut arrivals, mut fresh_elsewhere) = (0, 0);
    for building in 0..4 {
        let world = OfficeGenerator::new(60, building)
            .generate()
            .expect("an office");
        for _ in 0..40 {
            let dirt = rng.random_range(0.2..0.9);
            let before = random_state(&world, 6, dirt, &mut rng);
            let mut planner = TimeAware::default();
            planner.plan(&world, &before).expect("plans");
            // where each robot was heading: its route's first goal
            let step = TimeStep::build(&world, &before, &[], &planner.cost).expect("a step");
            for (k, &i) in step.planned.iter().enumerate() {
                let Some(&first) = step.routes[k].first() else {
                    continue;
                };
                let goal = step.goals[first];
                if before.robots[i].node == NodeId::Sector(goal) {
                    continue;
                }
                // robot i arrives in its goal, the others are where they were
                let mut after = before.clone();
                after.robots[i].node = NodeId::Sector(goal);
                after.robots[i].came_from = None;
                let mut remembering = planner.clone();
                let ops = remembering.plan(&world, &after).expect("plans");
                assert_eq!(ops[i], Operator::Clean(goal), "robot {i} in {goal:?}");
                arrivals += 1;
                let mut afresh = TimeAware::default();
                if afresh.plan(&world, &after).expect("plans")[i] != Operator::Clean(goal) {
                    fresh_elsewhere += 1;
                }
            }
        }
    }
    assert!(arrivals > 100, "{arrivals} arrivals");
    // the memory matters: a fresh plan sends some of these robots on
    assert!(fresh_elsewhere > 0, "{fresh_elsewhere} of {arrivals}");
    eprintln!("{fresh_elsewhere} of {arrivals} arrivals planned elsewhere afresh");
}

#[test]
fn forgetting_the_headings_plans_afresh() {
    let world = OfficeGenerator::new(60, 1).generate().expect("an office");
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut planner = TimeAware::default();
    for _ in 0..30 {
        let state = random_state(&world, 6, 0.6, &mut rng);
        planner.forget_headings();
        let kept = planner.plan(&world, &state).expect("plans");
        let fresh = TimeAware::default().plan(&world, &state).expect("plans");
        assert_eq!(kept, fresh);
    }
}

#[test]
fn with_standing_claims_every_robot_in_a_dirty_goal_cleans_it() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut claimed = 0;
    for building in 0..3 {
        let world = OfficeGenerator::new(60, building)
            .generate()
            .expect("an office");
        for _ in 0..40 {
            let state = random_state(&world, 6, 0.7, &mut rng);
            let mut planner = TimeAware::default();
            planner.claims = Claims::Standing;
            let ops = planner.plan(&world, &state).expect("plans");
            for (i, robot) in state.robots.iter().enumerate() {
                let NodeId::Sector(s) = robot.node else {
                    continue;
                };
                // the first robot standing in a goal claims it
                let first = state.robots.iter().position(|r| r.node == robot.node) == Some(i);
                if first && state.goal[s.index()] && !state.cleaned[s.index()] {
                    assert_eq!(ops[i], Operator::Clean(s), "robot {i} in {s:?}");
                    claimed += 1;
                }
            }
        }
    }
    assert!(claimed > 100, "{claimed}");
}
