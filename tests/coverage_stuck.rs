//! No strategy gets stuck: over 1,000 random arenas with random furniture, the share of
//! runs in which a strategy goes 10 s without sweeping new area while less than 95 % is
//! covered must stay at or below 1 %. The rates are printed (`-- --nocapture`).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use sweep::core::{CoverageStrategy, Geometry, Point2, Pose};
use sweep::coverage::{
    Boustrophedon, Composite, HybridSpiral, RandomWalk, SpiralStc, SpiralStcParams, WallFollow,
};
use sweep::khepera::KheperaParams;
use sweep::sim::arena;
use sweep::sim::coverage::{CoverageRunConfig, run_coverage};
use sweep::world::{FurnitureSpec, ShapeSpec, World};

const ARENAS: u64 = 1000;
const SECONDS: f64 = 30.0;
const RADIUS: f64 = 0.035;

/// A random arena: 0.4–1.0 × 0.4–0.8 m with up to five blocks or discs of 3–10 cm that
/// the sensors can see, and a free start pose.
fn random_arena(seed: u64) -> (World, Pose) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (w, h) = (rng.random_range(0.4..1.0), rng.random_range(0.4..0.8));
    let mut furniture: Vec<FurnitureSpec> = Vec::new();
    let mut placed: Vec<(f64, f64, f64)> = Vec::new(); // centre and half-size
    for i in 0..rng.random_range(0..=5) {
        let half = rng.random_range(0.015..0.05);
        let (x, y) = (
            rng.random_range(0.03 + half..w - 0.03 - half),
            rng.random_range(0.03 + half..h - 0.03 - half),
        );
        // keep pieces apart, so no gap is narrower than the body
        if placed.iter().any(|&(px, py, ph)| {
            (px - x).abs() < ph + half + 0.08 && (py - y).abs() < ph + half + 0.08
        }) {
            continue;
        }
        placed.push((x, y, half));
        let shape = if rng.random_bool(0.5) {
            ShapeSpec::Rectangle {
                top_left: [x - half, y + half],
                bottom_right: [x + half, y - half],
            }
        } else {
            ShapeSpec::Circle {
                centre: [x, y],
                radius: half,
            }
        };
        furniture.push(FurnitureSpec {
            id: format!("piece {i}"),
            shape,
            reflectivity: rng.random_range(0.3..0.9),
        });
    }
    let world = arena(w, h, furniture).expect("a valid arena");
    let start = loop {
        let p = Point2::new(
            rng.random_range(RADIUS + 0.005..w - RADIUS - 0.005),
            rng.random_range(RADIUS + 0.005..h - RADIUS - 0.005),
        );
        if world.disc_is_free(p, RADIUS + 0.005) {
            break Pose::new(p.x, p.y, rng.random_range(-3.1..3.1));
        }
    };
    (world, start)
}

type Make = fn(&World, Pose) -> Box<dyn CoverageStrategy>;

#[test]
fn no_strategy_is_stuck_in_more_than_one_percent_of_random_arenas() {
    let strategies: [(&str, Make); 6] = [
        ("random walk", |_, _| Box::new(RandomWalk::default())),
        ("hybrid spiral", |_, _| Box::new(HybridSpiral::default())),
        ("wall follow", |_, _| Box::new(WallFollow::default())),
        ("boustrophedon", |_, _| Box::new(Boustrophedon::default())),
        ("composite", |_, _| Box::new(Composite::default())),
        ("spiral-STC", |w, start| {
            Box::new(
                SpiralStc::new(w, w.bounds(), start, RADIUS, SpiralStcParams::default())
                    .expect("a free start"),
            )
        }),
    ];
    let mut failures = Vec::new();
    for (name, make) in strategies {
        let stuck: Vec<(u64, f64)> = (0..ARENAS)
            .into_par_iter()
            .filter_map(|seed| {
                let (world, start) = random_arena(seed);
                let config = CoverageRunConfig {
                    seconds: SECONDS,
                    path_every: 0,
                    seed,
                    ..CoverageRunConfig::default()
                };
                let run = run_coverage(
                    &world,
                    KheperaParams::khepera_ii(),
                    start,
                    &mut *make(&world, start),
                    &config,
                )
                .expect("a valid run");
                (run.longest_stall >= 10.0).then_some((seed, run.longest_stall))
            })
            .collect();
        let rate = stuck.len() as f64 / ARENAS as f64;
        eprintln!(
            "{name:<14} stuck (10 s without new area, < 95 % covered) in {} of {ARENAS} arenas: {:.1} %{}",
            stuck.len(),
            rate * 100.0,
            if stuck.is_empty() {
                String::new()
            } else {
                format!(" (seeds {:?})", &stuck[..stuck.len().min(5)])
            }
        );
        if rate > 0.01 {
            failures.push(format!("{name}: {:.1} %", rate * 100.0));
        }
    }
    assert!(failures.is_empty(), "stuck too often: {failures:?}");
}
