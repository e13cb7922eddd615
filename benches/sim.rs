//! Simulation benchmarks: one Khepera step (8 IR sensors, 3 rays each, noise on) in the
//! 40 × 50 cm arena, a step of 1, 100 and 1,000 bump-and-turn Kheperas in arenas scaled
//! to one robot per 2,000 cm², the IR sensing alone next to a wall, and one second of
//! a vacuum's own coverage estimate while it cleans a room.
//!
//! Run with `cargo bench --bench sim`.

#![allow(
    missing_docs,
    reason = "criterion's macros generate undocumented items"
)]

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use sweep::behaviour::CoverageEstimate;
use sweep::khepera::{Khepera, KheperaParams};
use sweep::prelude::*;
use sweep::sim::{BumpAndTurn, SimConfig, Simulation, arena};
use sweep::world::World;

/// `n` bump-and-turn Kheperas on a jittered grid in a 0.4·√n × 0.5·√n m arena, run for
/// 1 s so that they are spread out.
fn swarm(n: usize) -> Simulation<World> {
    let side = (n as f64).sqrt();
    let (w, h) = (0.4 * side, 0.5 * side);
    let mut sim = Simulation::new(
        arena(w, h, Vec::new()).unwrap(),
        SimConfig {
            seed: 1,
            ..SimConfig::default()
        },
    )
    .unwrap();
    let columns = side.ceil() as usize;
    let rows = n.div_ceil(columns);
    let (cw, ch) = (w / columns as f64, h / rows as f64);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for i in 0..n {
        let x = (f64::from((i % columns) as u32) + 0.5) * cw + rng.random_range(-0.05..0.05);
        let y = (f64::from((i / columns) as u32) + 0.5) * ch + rng.random_range(-0.05..0.05);
        sim.add_khepera(
            KheperaParams::khepera_ii(),
            Pose::new(x, y, rng.random_range(-3.0..3.0)),
            BumpAndTurn::default(),
        )
        .unwrap();
    }
    sim.run_for(1.0).unwrap();
    sim
}

fn simulation_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("sim_step");
    for n in [1usize, 100, 1_000] {
        let mut sim = swarm(n);
        group.throughput(Throughput::Elements(n as u64));
        if n >= 1_000 {
            group.sample_size(20);
        }
        group.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter(|| sim.step().unwrap());
        });
        black_box(sim.steps());
    }
    group.finish();
}

fn khepera(c: &mut Criterion) {
    let mut group = c.benchmark_group("khepera");
    let world = arena(0.4, 0.5, Vec::new()).unwrap();
    let mut k = Khepera::new(KheperaParams::khepera_ii(), Pose::new(0.35, 0.25, 0.0), 3).unwrap();
    group.bench_function("sense_next_to_wall", |b| {
        b.iter(|| {
            k.sense(black_box(&world));
            black_box(k.proximity()[2])
        });
    });
    let mut k = Khepera::new(KheperaParams::khepera_ii(), Pose::new(0.2, 0.25, 0.3), 3).unwrap();
    group.bench_function("advance_in_arena", |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            let w = if i % 200 < 150 {
                WheelSpeeds::new(0.1, 0.1)
            } else {
                WheelSpeeds::new(-0.05, 0.05)
            };
            k.set_wheel_speeds(w).unwrap();
            k.advance(0.01, black_box(&world)).unwrap();
        });
    });
    group.finish();
}

/// One second of a Clean as the executor keeps its estimate: 50 steps of 5 mm swept
/// into new floor (a vacuum at 0.25 m/s, 20 ms steps) and one coverage answer, in a
/// 4 × 4 m room half swept in lanes with a desk seen in the other half, for the vacuum's
/// 0.17 m radius and 0.085 m cells (the estimate is cloned outside the timing).
fn coverage_estimate(c: &mut Criterion) {
    let mut group = c.benchmark_group("coverage_estimate");
    let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(4.0, 4.0)).unwrap();
    let mut half = CoverageEstimate::new(room, 0.085, 0.17).unwrap();
    for k in 0..6 {
        let y = 0.2 + 0.3 * f64::from(k);
        half.sweep(Point2::new(0.2, y), Point2::new(3.8, y));
    }
    for k in 0..20 {
        half.mark_occupied(Point2::new(1.0 + 0.05 * f64::from(k), 3.0));
    }
    black_box(half.coverage(Point2::new(3.8, 1.7)));
    group.bench_function("one_second_of_cleaning", |b| {
        b.iter_batched(
            || half.clone(),
            |mut e| {
                let mut at = Point2::new(1.0, 2.5);
                for _ in 0..50 {
                    let next = Point2::new(at.x + 0.005, at.y);
                    e.sweep(at, next);
                    at = next;
                }
                black_box(e.coverage(at))
            },
            BatchSize::SmallInput,
        );
    });
    group.finish();
}

criterion_group!(benches, simulation_step, khepera, coverage_estimate);
criterion_main!(benches);
