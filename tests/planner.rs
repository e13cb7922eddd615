//! The planner against the world: preconditions, completion within the stated bound,
//! the assignment solver against exhaustive enumeration, the orderings theory
//! guarantees, and the paper's scenario.

mod common;

use proptest::prelude::*;
use sweep::core::{MissionState, NodeId, Operator, Planner, RobotNode, SectorId, Topology};
use sweep::game::algo::TeamOptimum;
use sweep::game::{Limits, ProfileSpace, Solver, TeamGame};
use sweep::planner::mission::step_bound;
use sweep::planner::{
    CostWeights, DoorTruth, Formulation, Greedy, MissionConfig, OneStepNash, Optimal, Outcome,
    PaperCost, RecedingHorizon, StepModel, StepSolver, run_mission,
};
use sweep::world::{OfficeGenerator, World};

fn office(sectors: usize, seed: u64) -> World {
    OfficeGenerator::new(sectors, seed).generate().unwrap()
}

/// `robots` distinct start sectors drawn from `seed`.
fn starts(world: &World, robots: usize, seed: u64) -> Vec<SectorId> {
    let n = world.sector_count() as u64;
    let mut out: Vec<SectorId> = Vec::new();
    let mut x = seed | 1;
    while out.len() < robots.min(world.sector_count()) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let s = SectorId((x % n) as u32);
        if !out.contains(&s) {
            out.push(s);
        }
    }
    out
}

fn mission(world: &World, robots: usize, seed: u64) -> MissionState {
    MissionState::new(
        world.sector_count(),
        world.goals(),
        &starts(world, robots, seed),
        seed % 2 == 0,
    )
}

// ------------------------------------------------------------------ the paper's office

#[test]
fn the_papers_scenario_completes() {
    let mut office = World::paper_office();
    let doors = DoorTruth::sample(&office, 1);
    let state = MissionState::new(12, office.goals(), office.starts(), true);
    let report = run_mission(
        &mut office,
        &mut OneStepNash::default(),
        state,
        &doors,
        &MissionConfig::default(),
    )
    .unwrap();
    assert_eq!(report.outcome, Outcome::Completed);
    assert!(report.final_state.is_complete());
    // Every row has three operators, each in the paper's notation.
    for row in &report.trace {
        assert_eq!(row.robots.len(), 3);
        for r in &row.robots {
            assert!(
                ["FD(", "TD(", "GT(", "CL(", "W("]
                    .iter()
                    .any(|p| r.notation.starts_with(p)),
                "{}",
                r.notation
            );
        }
    }
}

#[test]
fn a_reward_reached_by_k_robots_is_split_r_over_k() {
    let office = World::paper_office();
    let s5 = office.sector_id("S5").unwrap();
    let s6 = office.sector_id("S6").unwrap();
    let s7 = office.sector_id("S7").unwrap();
    // Robots in S5 and S7, both next to dirty S6 through corridor links.
    let mut state = MissionState::new(12, office.goals(), &[s5, s7], false);
    for s in [s5, s7] {
        state.cleaned[s.index()] = true;
    }
    let cost = PaperCost::default();
    let model = StepModel::build(&office, &state, &cost).unwrap();
    let both = model
        .profile_of(&[Operator::GoTo(s5, s6), Operator::GoTo(s7, s6)])
        .unwrap();
    let terms = model.terms(&both);
    let r = cost.weights.reward;
    assert_eq!(terms[0].reward, r / 2.0);
    assert_eq!(terms[1].reward, r / 2.0);
    let one = model
        .profile_of(&[Operator::GoTo(s5, s6), Operator::Wait])
        .unwrap();
    assert_eq!(model.terms(&one)[0].reward, r);
    // The team counts the sector once.
    let private: f64 = both
        .iter()
        .enumerate()
        .map(|(i, &a)| model.private[i][a])
        .sum();
    assert!((model.team_cost(&both) - (private - r)).abs() < 1e-12);
}

#[test]
fn with_the_papers_weights_a_shortest_path_move_ties_with_wait() {
    // The reason for the defaults: I_E + I_D is the same for Wait and for a step along a
    // shortest path, so nothing but a tie rule makes a one-step planner move.
    let office = World::paper_office();
    let s8 = office.sector_id("S8").unwrap();
    let mut state = MissionState::new(12, &[office.sector_id("S5").unwrap()], &[s8], false);
    state.cleaned[s8.index()] = true;
    let paper = StepModel::build(
        &office,
        &state,
        &PaperCost::new(CostWeights::paper()).unwrap(),
    )
    .unwrap();
    let s7 = office.sector_id("S7").unwrap();
    let go = paper.profile_of(&[Operator::GoTo(s8, s7)]).unwrap();
    let wait = paper.profile_of(&[Operator::Wait]).unwrap();
    assert!((paper.team_cost(&go) - paper.team_cost(&wait)).abs() < 1e-9);
    let ours = StepModel::build(&office, &state, &PaperCost::default()).unwrap();
    assert!(ours.team_cost(&go) < ours.team_cost(&wait) - 1.0);
}

#[test]
fn exhaustive_enumeration_refuses_what_it_cannot_do() {
    let world = office(300, 5);
    let state = mission(&world, 100, 5);
    let mut planner = OneStepNash::default().with(Formulation::Team, StepSolver::Exhaustive);
    let err = planner.plan(&world, &state).unwrap_err();
    assert!(err.to_string().contains("profiles"), "{err}");
    // The assignment solver does it.
    assert_eq!(
        OneStepNash::default().plan(&world, &state).unwrap().len(),
        100
    );
}

#[test]
fn the_optimal_search_refuses_past_its_budget() {
    let world = office(40, 2);
    let state = mission(&world, 4, 3);
    let mut planner = Optimal::with_budget(1_000);
    assert!(planner.plan(&world, &state).is_err());
}

// ------------------------------------------------------------------------ properties

fn planners() -> Vec<Box<dyn Planner<Error = sweep::planner::Error>>> {
    vec![
        Box::new(OneStepNash::default()),
        Box::new(OneStepNash::default().with(Formulation::Individual, StepSolver::BestResponse)),
        Box::new(Greedy),
    ]
}

proptest! {
    #![proptest_config(common::proptest_config(24))]

    /// run_mission refuses any inadmissible operator with an error, so Ok means every
    /// operator of the trace met its preconditions.
    #[test]
    fn preconditions_hold_in_every_trace(sectors in 2usize..30, robots in 1usize..5, seed in any::<u64>()) {
        let base = office(sectors, seed);
        for mut planner in planners() {
            let mut world = base.clone();
            let doors = DoorTruth::sample(&world, seed);
            let state = mission(&world, robots, seed);
            let report = run_mission(&mut world, &mut planner, state, &doors, &MissionConfig::default());
            prop_assert!(report.is_ok(), "{}: {:?}", planner.name(), report.err());
        }
    }

    /// Every reachable goal gets cleaned within `step_bound`, and what is left is
    /// reported unreachable (and really is).
    #[test]
    fn every_reachable_goal_is_cleaned_within_the_bound(sectors in 2usize..60, robots in 1usize..9, seed in any::<u64>()) {
        let mut world = office(sectors, seed);
        let doors = DoorTruth::sample(&world, seed ^ 0x5eed);
        let state = mission(&world, robots, seed);
        let goals = state.uncleaned_goals().count();
        let bound = step_bound(&world, robots, goals);
        let config = MissionConfig { max_steps: bound, ..MissionConfig::default() };
        let report = run_mission(&mut world, &mut OneStepNash::default(), state, &doors, &config).unwrap();
        prop_assert!(matches!(report.outcome, Outcome::Completed | Outcome::Unreachable), "{:?} after {} steps", report.outcome, report.steps);
        let left: Vec<String> = report.final_state.uncleaned_goals().map(|s| world.sectors()[s.index()].name.clone()).collect();
        prop_assert_eq!(&left, &report.unreachable);
        let robots_at = report.final_state.robots.iter().flat_map(|r| std::iter::once(r.node).chain(r.came_from.map(NodeId::Sector)));
        let reach = sweep::planner::model::reachable_from(&world, robots_at);
        for name in &report.unreachable {
            prop_assert!(!reach[world.sector_id(name).unwrap().index()]);
        }
    }

    /// The assignment method's team cost equals exhaustive enumeration's, on random
    /// positions and cleaned sets.
    #[test]
    fn assignment_equals_exhaustive(sectors in 2usize..25, robots in 1usize..5, seed in any::<u64>(), cleaned in any::<u64>()) {
        let world = office(sectors, seed);
        let mut state = mission(&world, robots, seed);
        for (i, c) in state.cleaned.iter_mut().enumerate() {
            *c = cleaned >> (i % 64) & 1 == 1;
        }
        // Move some robots into doors.
        for (k, r) in state.robots.iter_mut().enumerate() {
            if seed >> k & 1 == 1 {
                if let Some(nb) = world.neighbours(r.node).iter().find(|n| n.node.is_door()) {
                    *r = RobotNode { node: nb.node, came_from: r.node.sector(), active: true };
                }
            }
        }
        let model = StepModel::build(&world, &state, &PaperCost::default()).unwrap();
        let fast = model.team_cost(&model.team_optimum().unwrap());
        let space = ProfileSpace::new(&model.action_counts()).unwrap();
        let game = TeamGame::from_fn(space, |p| model.team_cost(p)).unwrap();
        let best = TeamOptimum.solve(&game, &Limits::default()).unwrap().pure();
        let exhaustive = model.team_cost(&best[0]);
        prop_assert!((fast - exhaustive).abs() <= 1e-9 * exhaustive.abs().max(1.0), "{fast} vs {exhaustive}");
    }
}

/// A static world where every door is open (o = 1), so that planning with perfect
/// actions is exact.
fn static_office(sectors: usize, seed: u64) -> World {
    let mut g = OfficeGenerator::new(sectors, seed);
    g.open_probability = (1.0, 1.0);
    g.closed_door_chance = 0.0;
    g.generate().unwrap()
}

proptest! {
    #![proptest_config(common::proptest_config(12))]

    /// Guaranteed orderings in a static world with perfect actions: the optimum needs no
    /// more steps than any planner, and the roll-out planner no more than its one-step
    /// base. (Nothing is guaranteed between one-step and greedy.)
    #[test]
    fn optimal_and_rollout_orderings(sectors in 2usize..10, robots in 1usize..3, seed in any::<u64>()) {
        let base = static_office(sectors, seed);
        let state = mission(&base, robots, seed);
        let run = |planner: &mut dyn Planner<Error = sweep::planner::Error>| {
            let mut world = base.clone();
            let doors = DoorTruth::expected(&world);
            run_mission(&mut world, planner, state.clone(), &doors, &MissionConfig::default()).unwrap()
        };
        let optimal = run(&mut Optimal::default());
        let one_step = run(&mut OneStepNash::default());
        let rollout = run(&mut RecedingHorizon::new(1));
        let greedy = run(&mut Greedy);
        for r in [&optimal, &one_step, &rollout, &greedy] {
            prop_assert_eq!(&r.outcome, &Outcome::Completed);
        }
        prop_assert!(optimal.steps <= one_step.steps);
        prop_assert!(optimal.steps <= rollout.steps);
        prop_assert!(optimal.steps <= greedy.steps);
        prop_assert!(rollout.steps <= one_step.steps, "roll-out {} > base {}", rollout.steps, one_step.steps);
    }
}

#[test]
fn any_sweep_game_solver_can_drive_the_planner() {
    use sweep::game::algo::PureNash;
    use sweep::planner::OneStepWithSolver;
    for seed in 0..6 {
        let world = office(12, seed);
        let state = mission(&world, 3, seed);
        let mut custom = OneStepWithSolver::new(PureNash, Formulation::Individual);
        let mut builtin =
            OneStepNash::default().with(Formulation::Individual, StepSolver::Exhaustive);
        assert_eq!(
            custom.plan(&world, &state).unwrap(),
            builtin.plan(&world, &state).unwrap()
        );
        let mut team = OneStepWithSolver::new(TeamOptimum, Formulation::Team);
        let model = StepModel::build(&world, &state, &PaperCost::default()).unwrap();
        let ops = team.plan(&world, &state).unwrap();
        let chosen = model.team_cost(&model.profile_of(&ops).unwrap());
        let exact = model.team_cost(&model.team_optimum().unwrap());
        assert!((chosen - exact).abs() < 1e-9);
    }
}
