//! Loading (validating and building) worlds whose sectors all share an x coordinate:
//! the case that made the sector-overlap check quadratic (30,000 sectors 2.2 s, 60,000
//! 8.8 s before the sweep line).
//!
//! Run with `cargo bench -p sweep-world --bench validate`.

#![allow(
    missing_docs,
    reason = "criterion's macros generate undocumented items"
)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sweep_world::{SectorSpec, World, WorldSpec};

/// `n` sectors of 1 × 1 m stacked in one column, each linked to the next.
fn column(n: usize) -> WorldSpec {
    WorldSpec {
        name: String::new(),
        wall_reflectivity: 0.9,
        sectors: (0..n)
            .map(|i| SectorSpec {
                id: format!("S{i}"),
                top_left: [0.0, i as f64 + 1.0],
                bottom_right: [1.0, i as f64],
                centre: None,
                cluttering: 0.0,
            })
            .collect(),
        doors: Vec::new(),
        links: (1..n)
            .map(|i| [format!("S{}", i - 1), format!("S{i}")])
            .collect(),
        furniture: Vec::new(),
        goals: None,
        starts: Vec::new(),
    }
}

fn load_column(c: &mut Criterion) {
    let mut group = c.benchmark_group("load_column");
    group.sample_size(10);
    for n in [10_000, 30_000, 60_000, 100_000] {
        let spec = column(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &spec, |b, spec| {
            b.iter(|| World::from_spec(spec).map(|w| w.sectors().len()));
        });
    }
    group.finish();
}

criterion_group!(benches, load_column);
criterion_main!(benches);
