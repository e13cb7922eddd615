//! Planner benchmarks: one planning step (build the step game, solve it) of the
//! one-step Nash planner on the paper's office with 3 robots and on generated offices of
//! (10 robots, 100 sectors) and (100, 1,000); and the exact optimal search on the
//! paper's office; the time-aware planner's step on the office (3 robots to plan; 1 to
//! plan while 2 are busy), on the office with its rooms halved (`SplitSectors`, 20
//! parts) and on (10 robots, 100 sectors); the exact min-makespan
//! baseline on the office.
//!
//! Run with `cargo bench --bench planner`.

#![allow(
    missing_docs,
    reason = "criterion's macros generate undocumented items"
)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use sweep::core::{Commitment, MissionState, NodeId, Operator, Planner, SectorId, Topology};
use sweep::planner::{
    Formulation, MakespanInstance, OneStepNash, StepSolver, TimeAware, TimeCost, min_makespan,
    optimal_plan,
};
use sweep::sim::{SplitParams, SplitSectors};
use sweep::world::{OfficeGenerator, World};

fn case(sectors: usize, robots: usize) -> (World, MissionState) {
    let world = if sectors == 12 {
        World::paper_office()
    } else {
        OfficeGenerator::new(sectors, 1)
            .generate()
            .expect("a valid office")
    };
    let starts: Vec<SectorId> = if sectors == 12 {
        world.starts().to_vec()
    } else {
        (0..robots)
            .map(|i| SectorId((i * sectors / robots) as u32))
            .collect()
    };
    let state = MissionState::new(world.sector_count(), world.goals(), &starts, true);
    (world, state)
}

fn one_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("one_step_plan");
    for (sectors, robots) in [(12, 3), (100, 10), (1_000, 100)] {
        let (world, state) = case(sectors, robots);
        let mut planners = vec![
            ("assignment", OneStepNash::default()),
            (
                "individual_best_response",
                OneStepNash::default().with(Formulation::Individual, StepSolver::BestResponse),
            ),
        ];
        if sectors == 12 {
            planners.push((
                "exhaustive",
                OneStepNash::default().with(Formulation::Team, StepSolver::Exhaustive),
            ));
        }
        for (name, mut planner) in planners {
            let id = BenchmarkId::new(name, format!("{robots}x{sectors}"));
            group.bench_function(id, |b| {
                b.iter(|| black_box(planner.plan(&world, &state).expect("plans")));
            });
        }
    }
    group.finish();
}

fn optimal(c: &mut Criterion) {
    let (world, state) = case(12, 3);
    let mut group = c.benchmark_group("optimal_search");
    group.sample_size(10);
    group.bench_function("paper_office_3_robots", |b| {
        b.iter(|| {
            black_box(
                optimal_plan(&world, &state, 4_000_000)
                    .expect("solves")
                    .steps
                    .len(),
            )
        });
    });
    group.finish();
}

fn time_aware(c: &mut Criterion) {
    let mut group = c.benchmark_group("time_aware_plan");
    // The office at the start: twelve dirty sectors, three robots to plan.
    let world = World::paper_office();
    let start = MissionState::new(12, world.goals(), world.starts(), false);
    let mut planner = TimeAware::default();
    group.bench_function("paper_office_3_planned", |b| {
        b.iter(|| black_box(planner.plan(&world, &start).expect("plans")));
    });
    // Mid-mission: robots 0 and 1 clean S4 and S9, robot 2 is planned in S2.
    let mut mid = start.clone();
    let busy = [(0, SectorId(3)), (1, SectorId(8))];
    let mut commitments = vec![None; 3];
    for (i, s) in busy {
        mid.robots[i].active = false;
        mid.cleaned[s.index()] = true;
        commitments[i] = Some(Commitment::new(Operator::Clean(s), NodeId::Sector(s), 60.0));
    }
    group.bench_function("paper_office_1_planned_2_busy", |b| {
        b.iter(|| {
            black_box(
                planner
                    .plan_committed(&world, &mid, &commitments)
                    .expect("plans"),
            )
        });
    });
    // The office with its rooms halved (SplitSectors): twenty dirty parts.
    let split = SplitSectors::new(World::paper_office(), SplitParams::default()).expect("a split");
    let starts: Vec<SectorId> = world
        .starts()
        .iter()
        .filter_map(|&s| split.sector_at(world.sector(s)?.centre))
        .collect();
    let halves = MissionState::new(split.sector_count(), split.goals(), &starts, false);
    group.bench_function("split_office_20_parts_3_planned", |b| {
        b.iter(|| black_box(planner.plan(&split, &halves).expect("plans")));
    });
    let (world, state) = case(100, 10);
    group.bench_function("10x100", |b| {
        b.iter(|| black_box(planner.plan(&world, &state).expect("plans")));
    });
    // The building scale: 100 robots to plan, 1,000 dirty sectors.
    let (world, state) = case(1_000, 100);
    group.sample_size(10);
    group.bench_function("100x1000", |b| {
        b.iter(|| black_box(planner.plan(&world, &state).expect("plans")));
    });
    group.finish();
}

fn baseline(c: &mut Criterion) {
    let world = World::paper_office();
    let state = MissionState::new(12, world.goals(), world.starts(), false);
    let (instance, _) = MakespanInstance::from_mission(&world, &state, &TimeCost::default());
    let mut group = c.benchmark_group("min_makespan");
    group.sample_size(10);
    group.bench_function("paper_office_12_sectors_3_robots", |b| {
        b.iter(|| black_box(min_makespan(&instance).expect("solves").makespan));
    });
    group.finish();
}

criterion_group!(benches, one_step, optimal, time_aware, baseline);
criterion_main!(benches);
