//! World benchmarks: all-pairs shortest paths on offices of 12, 1,000 and 10,000
//! sectors, and ray casts and disc queries in the 12-sector office and a 1,000-sector
//! office (the spatial index should make them cost about the same).
//!
//! Run with `cargo bench --bench world`.

#![allow(
    missing_docs,
    reason = "criterion's macros generate undocumented items"
)]

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use sweep::prelude::*;
use sweep::world::{OfficeGenerator, World};

fn office(sectors: usize) -> World {
    if sectors == 12 {
        World::paper_office()
    } else {
        OfficeGenerator::new(sectors, 1)
            .generate()
            .expect("a valid office")
    }
}

fn shortest_paths(c: &mut Criterion) {
    let mut group = c.benchmark_group("all_pairs_shortest_paths");
    for sectors in [12, 1_000, 10_000] {
        let world = office(sectors);
        if sectors >= 10_000 {
            group.sample_size(10);
        }
        group.bench_with_input(BenchmarkId::from_parameter(sectors), &world, |b, w| {
            b.iter_batched(
                || w.clone(),
                |w| black_box(w.compute_all_shortest_paths()),
                BatchSize::PerIteration,
            );
        });
    }
    group.finish();
}

/// 256 rays from the centre of every 16th sector, fanned over a full turn.
fn rays(world: &World) -> Vec<(Point2, Vector2)> {
    let sources: Vec<Point2> = world
        .sectors()
        .iter()
        .step_by(16)
        .map(|s| s.centre)
        .collect();
    (0..256)
        .map(|i| {
            let angle = f64::from(i) * std::f64::consts::TAU / 256.0 + 0.01;
            let origin = sources[i as usize % sources.len()];
            (origin, Vector2::new(angle.cos(), angle.sin()))
        })
        .collect()
}

fn geometry_queries(c: &mut Criterion) {
    let mut group = c.benchmark_group("ray_cast_256");
    for sectors in [12, 1_000] {
        let world = office(sectors);
        let rays = rays(&world);
        group.bench_with_input(BenchmarkId::from_parameter(sectors), &world, |b, w| {
            b.iter(|| {
                let mut total = 0.0;
                for (o, d) in &rays {
                    if let Some(hit) = w.cast_ray(*o, *d, 10.0) {
                        total += hit.distance;
                    }
                }
                black_box(total)
            });
        });
    }
    group.finish();

    let mut group = c.benchmark_group("disc_contact_256");
    for sectors in [12, 1_000] {
        let world = office(sectors);
        let discs: Vec<Point2> = rays(&world).iter().map(|(o, d)| o + d * 1.4).collect();
        group.bench_with_input(BenchmarkId::from_parameter(sectors), &world, |b, w| {
            b.iter(|| {
                let touching = discs.iter().filter(|p| !w.disc_is_free(**p, 0.17)).count();
                black_box(touching)
            });
        });
    }
    group.finish();
}

criterion_group!(benches, shortest_paths, geometry_queries);
criterion_main!(benches);
