//! Map benchmarks: ray casts, disc contacts and disc sweeps on the paper's office as a
//! rectangle world (parry BVH) and rasterised to a 0.05 m grid (cell walk), and room
//! segmentation of a generated map the size of the largest shared map (`office_g`,
//! 2050 x 2314 cells) by each method.
//!
//! Run with `cargo bench --bench map`.

#![allow(
    missing_docs,
    reason = "criterion's macros generate undocumented items"
)]

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use sweep::map::{Cell, FloorPlanGenerator, OccupancyGrid, rasterise, segmenter_by_name};
use sweep::prelude::*;
use sweep::world::World;

/// Rays from a few open points of the office in 64 directions, with IR range (0.1 m)
/// and long range (20 m).
fn rays() -> Vec<(Point2, Vector2)> {
    let origins = [(7.5, 5.0), (2.0, 8.0), (12.0, 2.0), (5.6, 4.9), (13.0, 7.5)];
    origins
        .iter()
        .flat_map(|&(x, y)| {
            (0..64).map(move |k| {
                let a = f64::from(k) * std::f64::consts::TAU / 64.0;
                (Point2::new(x, y), Vector2::new(a.cos(), a.sin()))
            })
        })
        .collect()
}

/// Ray casts along `rays` at `range` of one geometry, as `name`. Generic (as the disc
/// queries below), so each geometry's queries are called as directly as by hand.
fn ray_queries<G: Geometry>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    g: &G,
    rays: &[(Point2, Vector2)],
    range: Real,
) {
    group.bench_function(name, |b| {
        b.iter(|| {
            rays.iter()
                .filter_map(|&(o, d)| g.cast_ray(black_box(o), d, range))
                .count()
        });
    });
}

/// Disc contacts at `discs` and 1 m disc sweeps along `rays` of one geometry, as
/// `{name}_contact` and `{name}_cast_1m`.
fn disc_queries<G: Geometry>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    g: &G,
    discs: &[Point2],
    rays: &[(Point2, Vector2)],
) {
    group.bench_function(format!("{name}_contact"), |b| {
        b.iter(|| {
            discs
                .iter()
                .filter(|&&p| g.disc_contact(black_box(p), 0.035).is_some())
                .count()
        });
    });
    group.bench_function(format!("{name}_cast_1m"), |b| {
        b.iter(|| {
            rays.iter()
                .filter_map(|&(o, d)| {
                    g.cast_disc(DiscCast {
                        centre: black_box(o),
                        radius: 0.035,
                        direction: d,
                        max_distance: 1.0,
                    })
                })
                .count()
        });
    });
}

fn geometry(c: &mut Criterion) {
    let office = World::paper_office();
    let grid = rasterise(&office, Geometry::bounds(&office), 0.05).expect("rasterise");
    let rays = rays();
    for range in [0.1, 20.0] {
        let mut group = c.benchmark_group(format!("ray_cast_{range}m_320_rays"));
        ray_queries(&mut group, "world", &office, &rays, range);
        ray_queries(&mut group, "grid", &grid, &rays, range);
        group.finish();
    }
    let mut group = c.benchmark_group("disc_320_queries");
    let discs: Vec<Point2> = rays.iter().map(|(o, d)| o + d * 0.5).collect();
    disc_queries(&mut group, "world", &office, &discs, &rays);
    disc_queries(&mut group, "grid", &grid, &discs, &rays);
    group.finish();
}

/// Generated offices tiled into a map of `width` x `height` cells (unknown between).
fn tiled_map(width: usize, height: usize, furnished: bool) -> OccupancyGrid {
    let mut big =
        OccupancyGrid::new(width, height, 0.05, Point2::origin(), Cell::Unknown).expect("grid");
    let (mut x, mut y, mut row_height, mut seed) = (0, 0, 0, 0);
    while y < height {
        let mut generator = FloorPlanGenerator::new(seed);
        generator.rooms_per_row = (4, 8);
        seed += 1;
        let plan = generator.generate().expect("plan");
        let g = if furnished {
            &plan.furnished
        } else {
            &plan.plain
        };
        if x + g.width() > width {
            x = 0;
            y += row_height;
            row_height = 0;
            continue;
        }
        for row in 0..g.height().min(height.saturating_sub(y)) {
            for col in 0..g.width() {
                big.set(x + col, y + row, g.get(col, row).unwrap_or(Cell::Unknown));
            }
        }
        x += g.width();
        row_height = row_height.max(g.height());
    }
    big
}

fn segmentation(c: &mut Criterion) {
    for furnished in [false, true] {
        let map = tiled_map(2050, 2314, furnished);
        let mut group = c.benchmark_group(if furnished {
            "segment_2050x2314_furnished"
        } else {
            "segment_2050x2314"
        });
        group.sample_size(10);
        for method in sweep::map::segment::METHODS {
            let segmenter = segmenter_by_name(method).expect("method");
            group.bench_function(method, |b| {
                b.iter(|| {
                    segmenter
                        .segment(black_box(&map))
                        .expect("segment")
                        .room_count
                });
            });
        }
        group.finish();
    }
}

criterion_group!(benches, geometry, segmentation);
criterion_main!(benches);
