//! Behaviour pins: digests of whole runs that a refactor must not change, bit for bit.
//!
//! Each test runs a seeded simulation through the public API and folds everything it
//! reports (times, poses, coverage, operator outcomes, as raw `f64` bits) into one
//! 64-bit FNV-1a digest. A commit that moves a pin must say why in its message; the new
//! value is printed by the failing assertion.
//!
//! - the office mission as `office_sim` runs it by default (seeds 1 and 7);
//! - the Table 2 coverage runs of `coverage_table2` (six strategies × four arenas, random
//!   starts, five seeds);
//! - a 60 s single-Khepera bump-and-turn run as `sim_speed --robots 1` runs it.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep::core::{CoverageStrategy, Pose, Real, Robot};
use sweep::coverage::{
    Boustrophedon, Composite, HybridSpiral, RandomWalk, RandomWalkParams, SpiralStc,
    SpiralStcParams, WallFollow,
};
use sweep::khepera::KheperaParams;
use sweep::planner::OneStepNash;
use sweep::sim::coverage::{CoverageRunConfig, run_coverage};
use sweep::sim::hybrid::{HybridConfig, run_hybrid};
use sweep::sim::mission::paper_office_starts;
use sweep::sim::{BumpAndTurn, SimConfig, Simulation, arena};
use sweep::world::World;

/// 64-bit FNV-1a.
struct Digest(u64);

impl Digest {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
    fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn real(&mut self, x: Real) {
        self.bytes(&x.to_bits().to_le_bytes());
    }
    fn int(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }
    fn text(&mut self, s: &str) {
        self.int(s.len() as u64);
        self.bytes(s.as_bytes());
    }
    /// Text as it displays (the operator outcome: today a `String`, later a typed enum
    /// whose `Display` gives the same words).
    fn shown(&mut self, x: &impl std::fmt::Display) {
        self.text(&x.to_string());
    }
    fn pose(&mut self, p: &Pose) {
        self.real(p.x);
        self.real(p.y);
        self.real(p.theta);
    }
}

/// `office_sim --seed SEED` (the paper office, three vacuums, one-step Nash, the random
/// walk at 0.25 m/s), folded into a digest.
fn office_digest(seed: u64) -> (u64, Real) {
    let world = World::paper_office();
    let robot = KheperaParams::vacuum();
    let starts = paper_office_starts(&world, robot.radius).expect("free starts");
    let make = |_: usize| -> Box<dyn CoverageStrategy> {
        Box::new(
            RandomWalk::new(RandomWalkParams {
                speed: 0.25,
                ..Default::default()
            })
            .expect("valid"),
        )
    };
    let config = HybridConfig {
        seed,
        robot,
        ..HybridConfig::default()
    };
    let mut planner = OneStepNash::default();
    let report = run_hybrid(&world, &mut planner, &starts, &make, &[], &config).expect("a run");
    let mut d = Digest::new();
    d.int(u64::from(report.completed));
    d.real(report.sim_seconds);
    d.int(report.rounds as u64);
    for o in &report.operators {
        d.int(o.robot as u64);
        d.int(o.round as u64);
        d.real(o.start);
        d.real(o.end);
        d.text(&o.notation(&world));
        d.shown(&o.outcome);
        d.int(u64::from(o.repeats));
    }
    for s in &report.sectors {
        d.text(&s.id);
        d.real(s.coverage);
        d.real(s.floor_coverage);
        d.int(u64::from(s.cleaned));
    }
    for r in &report.robots {
        d.real(r.distance_m);
        d.real(r.idle_s);
        d.real(r.energy_j);
    }
    for f in &report.frames {
        d.real(f.time);
        for p in &f.poses {
            d.pose(p);
        }
    }
    (d.0, report.sim_seconds)
}

#[test]
fn office_sim_seed_1_trace_is_pinned() {
    let (digest, seconds) = office_digest(1);
    assert_eq!(
        digest, 0x24aa_214d_3218_2f64,
        "office seed 1 ({seconds} s): digest {digest:#018x}"
    );
}

#[test]
fn office_sim_seed_7_trace_is_pinned() {
    let (digest, seconds) = office_digest(7);
    assert_eq!(
        digest, 0xe254_524f_36d0_d7f9,
        "office seed 7 ({seconds} s): digest {digest:#018x}"
    );
}

/// The four arenas of `coverage_table2`.
fn table2_arenas() -> Vec<World> {
    sweep::world::arena::table2_arenas()
        .expect("valid arenas")
        .into_iter()
        .map(|a| a.world)
        .collect()
}

/// A random free start, as `coverage_table2 --starts random` draws it.
fn random_start(world: &World, rng: &mut ChaCha8Rng) -> Pose {
    sweep::world::arena::random_start(world, 0.035, 0.005, rng).expect("a free start")
}

fn table2_strategy(index: usize, world: &World, start: Pose) -> Box<dyn CoverageStrategy> {
    match index {
        0 => Box::new(RandomWalk::default()),
        1 => Box::new(HybridSpiral::default()),
        2 => Box::new(WallFollow::default()),
        3 => Box::new(Boustrophedon::default()),
        4 => Box::new(Composite::default()),
        _ => Box::new(
            SpiralStc::new(
                world,
                world.bounds(),
                start,
                0.035,
                SpiralStcParams::default(),
            )
            .expect("a free start"),
        ),
    }
}

#[test]
fn table2_rows_for_five_seeds_are_pinned() {
    let mut d = Digest::new();
    for world in table2_arenas() {
        for strategy in 0..6 {
            for seed in 0..5u64 {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let pose = random_start(&world, &mut rng);
                let mut s = table2_strategy(strategy, &world, pose);
                let config = CoverageRunConfig {
                    dt: 0.01,
                    seconds: 60.0,
                    cell: 0.005,
                    reference_speed: 0.08,
                    path_every: 10,
                    seed: seed ^ 0x9e37_79b9,
                    ..CoverageRunConfig::default()
                };
                let run = run_coverage(&world, KheperaParams::khepera_ii(), pose, &mut *s, &config)
                    .expect("a run");
                d.text(&run.strategy);
                for sample in &run.series {
                    d.real(sample.time);
                    d.real(sample.covered_area);
                }
                d.int(run.visible_contacts as u64);
                d.int(run.dark_contacts as u64);
                for p in &run.path {
                    d.pose(p);
                }
            }
        }
    }
    assert_eq!(d.0, 0x6796_95ea_bc69_652b, "Table 2 digest {:#018x}", d.0);
}

#[test]
fn sim_speed_one_robot_60_s_is_pinned() {
    let (width, height) = (0.4, 0.5);
    let world = arena(width, height, Vec::new()).expect("a valid arena");
    let config = SimConfig {
        dt: 0.01,
        seed: 1,
        record_every: 0,
    };
    let mut sim = Simulation::new(world, config).expect("a valid config");
    let mut place = ChaCha8Rng::seed_from_u64(1);
    let jitter = (0.5 * width - 0.04).min(0.5 * height - 0.04).max(0.0);
    let x = 0.5 * width + place.random_range(-jitter..=jitter);
    let y = 0.5 * height + place.random_range(-jitter..=jitter);
    let theta = place.random_range(-std::f64::consts::PI..std::f64::consts::PI);
    sim.add_khepera(
        KheperaParams::khepera_ii(),
        Pose::new(x, y, theta),
        BumpAndTurn::default(),
    )
    .expect("a free start");
    let mut d = Digest::new();
    for _ in 0..60 {
        sim.run_for(1.0).expect("a run");
        let r = &sim.robots()[0];
        d.pose(&r.pose());
        d.pose(&r.odometry());
        for &p in r.proximity() {
            d.int(u64::from(p));
        }
    }
    assert_eq!(d.0, 0x0e37_fa99_8cfe_11b5, "sim_speed digest {:#018x}", d.0);
}
