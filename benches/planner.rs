//! Planner benchmarks: one planning step (build the step game, solve it) of the
//! one-step Nash planner on the paper's office with 3 robots and on generated offices of
//! (10 robots, 100 sectors) and (100, 1,000); and the exact optimal search on the
//! paper's office.
//!
//! Run with `cargo bench --bench planner`.

#![allow(
    missing_docs,
    reason = "criterion's macros generate undocumented items"
)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use sweep::core::{MissionState, Planner, SectorId, Topology};
use sweep::planner::{Formulation, OneStepNash, StepSolver, optimal_plan};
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

criterion_group!(benches, one_step, optimal);
criterion_main!(benches);
