//! The time-aware step at building scale, exact and narrowed to candidates
//! ([`sweep_planner::Candidates`]): a generated office (seed 1) of 600 sectors with 100
//! robots and of 6,000 sectors with 1,000 robots, spread over the sector ids, every
//! sector a dirty goal but the starts — the state of `examples/time_step.rs`.
//!
//! `cargo bench -p sweep-planner --bench building`

#![allow(
    missing_docs,
    reason = "criterion's macros generate undocumented items"
)]

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use sweep_core::Planner;
use sweep_planner::{Candidates, TimeAware, TimeCost};

#[path = "../tests/support/building.rs"]
mod support;
use support::case;

fn building(c: &mut Criterion) {
    let mut group = c.benchmark_group("time_aware_building");
    group.sample_size(10);
    for (sectors, robots) in [(600, 100), (6_000, 1_000)] {
        let (world, state) = case(sectors, robots, 1);
        for (name, candidates) in [
            ("exact", Candidates::exact()),
            ("narrowed", Candidates::narrowed()),
        ] {
            let mut planner = TimeAware::with_candidates(TimeCost::default(), candidates);
            // fills the world's shortest-path rows, as a mission's first step does
            black_box(planner.plan(&world, &state).expect("plans"));
            group.bench_function(format!("{robots}x{sectors}_{name}"), |b| {
                b.iter(|| black_box(planner.plan(&world, &state).expect("plans")));
            });
        }
    }
    group.finish();
}

criterion_group!(benches, building);
criterion_main!(benches);
