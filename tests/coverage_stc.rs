//! Spiral-STC on the simulated Khepera II in the paper's four Table 2 arenas: coverage
//! grows with time, is high, never touches what the sensors can see, is reproducible
//! by seed, and the run finishes when the region is done.
//!
//! `cargo test --release --test coverage_stc -- --nocapture` prints the figures.

use sweep::core::{Geometry, Point2, Pose};
use sweep::coverage::{AfterCoverage, SpiralStc, SpiralStcParams};
use sweep::khepera::KheperaParams;
use sweep::sim::arena;
use sweep::sim::coverage::{CoverageRun, CoverageRunConfig, run_coverage};
use sweep::world::World;
use sweep::world::arena::{Table2Arena, block, table2_arenas};

const RADIUS: f64 = 0.035;

/// Starts: the free point nearest the centre, near the west wall facing north, and
/// the bottom-left corner facing diagonally.
fn starts(world: &World) -> Vec<(&'static str, Pose)> {
    let b = world.bounds();
    let c = b.centre();
    let mut centre = Pose::new(c.x, c.y, 0.4);
    'rings: for ring in 0..200 {
        for k in 0..16 {
            let a = f64::from(k) * std::f64::consts::TAU / 16.0;
            let d = 0.005 * f64::from(ring);
            let p = Point2::new(c.x + d * a.cos(), c.y + d * a.sin());
            if world.disc_is_free(p, RADIUS + 0.005) {
                centre = Pose::new(p.x, p.y, 0.4);
                break 'rings;
            }
        }
    }
    vec![
        ("centre", centre),
        (
            "near wall",
            Pose::new(b.min.x + RADIUS + 0.01, c.y, std::f64::consts::FRAC_PI_2),
        ),
        (
            "corner",
            Pose::new(b.min.x + 0.05, b.min.y + 0.05, std::f64::consts::FRAC_PI_4),
        ),
    ]
}

fn plan(map: &World, start: Pose, params: &SpiralStcParams) -> SpiralStc {
    SpiralStc::new(map, map.bounds(), start, RADIUS, *params).unwrap()
}

fn run(world: &World, stc: &mut SpiralStc, start: Pose, seed: u64, seconds: f64) -> CoverageRun {
    let config = CoverageRunConfig {
        seconds,
        seed,
        ..CoverageRunConfig::default()
    };
    run_coverage(world, KheperaParams::khepera_ii(), start, stc, &config).unwrap()
}

/// The covered area (cm²) each arena must reach in 60 s from every start: 90 % of the
/// 400 × 500 mm arena; in the larger ones (4,000 cm², more than the 3,360 cm² a 70 mm
/// footprint can sweep in 60 s at 80 mm/s) at least 2,500 cm².
const FLOOR_CM2: [f64; 4] = [1800.0, 2900.0, 2650.0, 2500.0];

#[test]
fn table2_arenas_high_coverage_no_contact_monotone() {
    println!(
        "{:<22} {:<10} {:>4} {:>8} {:>9} {:>6} {:>6}  progress",
        "arena", "start", "seed", "cm2", "coverage", "eta", "rho"
    );
    for (a, Table2Arena { name, world, .. }) in table2_arenas().unwrap().into_iter().enumerate() {
        for (start_name, start) in starts(&world) {
            for seed in [1, 2] {
                let mut stc = plan(&world, start, &SpiralStcParams::default());
                let r = run(&world, &mut stc, start, seed, 60.0);
                let m = r.metrics;
                println!(
                    "{name:<22} {start_name:<10} {seed:>4} {:>8.0} {:>8.1}% {:>6.3} {:>6.3}  {:?}",
                    m.covered_area * 1e4,
                    100.0 * m.coverage,
                    m.efficiency,
                    m.redundancy,
                    stc.progress()
                );
                let what = format!("{name}, {start_name}, seed {seed}");
                assert_eq!(r.visible_contacts, 0, "{what}");
                assert_eq!(r.dark_contacts, 0, "{what}");
                for w in r.series.windows(2) {
                    assert!(w[1].covered_area >= w[0].covered_area, "{what}");
                }
                assert!(m.covered_area * 1e4 >= FLOOR_CM2[a], "{what}: {m:?}");
                let p = stc.progress();
                assert_eq!(p.blocked, 0, "{what}: nothing unmapped, nothing blocked");
            }
        }
    }
}

#[test]
fn same_seed_same_run_other_seed_other_run() {
    let world = table2_arenas().unwrap().swap_remove(3).world;
    let start = starts(&world)[2].1;
    let go = |seed| {
        let mut stc = plan(&world, start, &SpiralStcParams::default());
        let r = run(&world, &mut stc, start, seed, 30.0);
        (r.metrics, r.path)
    };
    assert_eq!(go(7), go(7));
    assert_ne!(go(7).1, go(8).1);
    // reset() starts the same plan over: a second run of one planner is the first.
    let mut stc = plan(&world, start, &SpiralStcParams::default());
    let a = run(&world, &mut stc, start, 7, 30.0);
    let b = run(&world, &mut stc, start, 7, 30.0);
    assert_eq!(a.path, b.path);
}

#[test]
fn it_finishes_the_region_and_stops() {
    const FINISHED: [f64; 4] = [0.9, 0.9, 0.84, 0.77];
    for (a, Table2Arena { name, world, .. }) in table2_arenas().unwrap().into_iter().enumerate() {
        let start = starts(&world)[0].1;
        let mut stc = plan(&world, start, &SpiralStcParams::default());
        let r = run(&world, &mut stc, start, 3, 150.0);
        let p = stc.progress();
        println!(
            "{name:<22} 150 s: {:>5.0} cm2 {:>5.1}%  {p:?}",
            r.metrics.covered_area * 1e4,
            100.0 * r.metrics.coverage
        );
        assert!(p.done, "{name}: {p:?}");
        assert_eq!(p.covered, p.planned, "{name}");
        assert_eq!(r.visible_contacts, 0, "{name}");
        // The lattice drops the sub-cells whose body would touch furniture, leaving a
        // strip of up to a pitch beside it: measured 91.8 / 92.8 / 85.6 / 79.5 %.
        assert!(r.metrics.coverage > FINISHED[a], "{name}: {:?}", r.metrics);
        // Stopped: the last 10 s of the path stand still.
        let tail = &r.path[r.path.len() - 100..];
        assert!(tail.iter().all(|q| q == &tail[0]), "{name}: still moving");
    }
}

#[test]
fn unmapped_furniture_is_avoided_or_bumped_and_the_run_still_finishes() {
    let map = arena(0.8, 0.5, Vec::new()).unwrap();
    for (reflectivity, seen) in [(0.9, true), (0.05, false)] {
        let world = arena(0.8, 0.5, vec![block(0, (0.58, 0.25), 0.1, reflectivity)]).unwrap();
        for (start_name, start) in starts(&world) {
            let mut stc = plan(&map, start, &SpiralStcParams::default());
            let r = run(&world, &mut stc, start, 5, 180.0);
            let p = stc.progress();
            println!(
                "unmapped block ρ={reflectivity} {start_name:<10} {:>5.0} cm2, {} visible / {} dark contact steps, {p:?}",
                r.metrics.covered_area * 1e4,
                r.visible_contacts,
                r.dark_contacts
            );
            assert!(p.done, "{start_name}: {p:?}");
            assert!(p.blocked > 0, "{start_name}: the block was noticed");
            assert!(r.metrics.coverage > 0.85, "{start_name}: {:?}", r.metrics);
            if seen {
                assert_eq!(r.visible_contacts, 0, "{start_name}: a white block is seen");
            }
        }
    }
}

#[test]
fn a_random_walk_can_take_over_when_done() {
    let world = table2_arenas().unwrap().swap_remove(0).world;
    let start = starts(&world)[0].1;
    let params = SpiralStcParams {
        after: AfterCoverage::RandomWalk,
        ..SpiralStcParams::default()
    };
    let mut stop = plan(&world, start, &SpiralStcParams::default());
    let mut walk = plan(&world, start, &params);
    let a = run(&world, &mut stop, start, 4, 90.0);
    let b = run(&world, &mut walk, start, 4, 90.0);
    assert!(walk.progress().done);
    assert!(b.metrics.path_length > a.metrics.path_length + 0.5);
    assert!(b.metrics.covered_area >= a.metrics.covered_area);
}
