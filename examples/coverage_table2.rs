//! The paper's Table 2 experiment (§5.2): a Khepera II covering four arenas for 60 s with
//! the random walk (algorithm I) and the hybrid spiral (algorithm II), R seeds each, from
//! random start poses, from the centre and from near a wall. Prints, per arena,
//! strategy and start, the mean, standard deviation and 95 % confidence interval of the
//! area covered (cm²), the efficiency η and the redundancy ρ, beside the paper's numbers,
//! and for each of the paper's claims whether our simulation supports it (one-sided
//! Welch's t-test at the 5 % level).
//!
//! Run with `cargo run --release --example coverage_table2 -- [--runs R] [--seconds 60] [--json]`.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde_json::json;
use sweep::core::{CoveragePercept, CoverageStrategy, Geometry, Point2, Pose, Robot};
use sweep::coverage::stats::{summary, welch_greater};
use sweep::coverage::{CoverageGrid, HybridSpiral, RandomWalk};
use sweep::khepera::{Khepera, KheperaParams};
use sweep::world::{FurnitureSpec, SectorSpec, ShapeSpec, World, WorldSpec};

const DT: f64 = 0.01;

/// Makes a fresh strategy for one run.
type MakeStrategy = fn() -> Box<dyn CoverageStrategy>;
const CELL: f64 = 0.005;

/// The paper's four arenas (meters). Obstacle positions are ours (the paper does not
/// give them): one 10 × 10 cm block right of centre; five 5.48 × 5.48 cm blocks
/// (30 cm² each, 150 cm² in all) spread over the arena.
fn arenas() -> Vec<(&'static str, World, [f64; 2])> {
    let arena = |w: f64, h: f64, blocks: &[(f64, f64, f64)]| {
        let spec = WorldSpec {
            name: String::new(),
            wall_reflectivity: 0.9,
            sectors: vec![SectorSpec {
                id: "arena".into(),
                top_left: [0.0, h],
                bottom_right: [w, 0.0],
                centre: None,
                cluttering: 0.0,
            }],
            doors: vec![],
            links: vec![],
            furniture: blocks
                .iter()
                .enumerate()
                .map(|(i, &(x, y, side))| FurnitureSpec {
                    id: format!("block {i}"),
                    shape: ShapeSpec::Rectangle {
                        top_left: [x - side / 2.0, y + side / 2.0],
                        bottom_right: [x + side / 2.0, y - side / 2.0],
                    },
                    reflectivity: 0.9,
                })
                .collect(),
            goals: None,
            starts: vec![],
        };
        World::from_spec(&spec).expect("a valid arena")
    };
    let s5 = 30f64.sqrt() / 100.0;
    vec![
        ("400x500 empty", arena(0.4, 0.5, &[]), [1114.0, 1430.0]),
        ("800x500 empty", arena(0.8, 0.5, &[]), [1850.0, 2034.0]),
        (
            "800x500 one obstacle 100 cm2",
            arena(0.8, 0.5, &[(0.58, 0.25, 0.1)]),
            [1532.0, 1296.0],
        ),
        (
            "800x500 five obstacles 150 cm2",
            arena(
                0.8,
                0.5,
                &[
                    (0.2, 0.15, s5),
                    (0.2, 0.35, s5),
                    (0.4, 0.25, s5),
                    (0.6, 0.15, s5),
                    (0.6, 0.35, s5),
                ],
            ),
            [870.0, 540.0],
        ),
    ]
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Start {
    Random,
    Centre,
    NearWall,
}

impl Start {
    fn name(self) -> &'static str {
        match self {
            Self::Random => "random",
            Self::Centre => "centre",
            Self::NearWall => "near wall",
        }
    }
}

fn start_pose(world: &World, start: Start, rng: &mut ChaCha8Rng) -> Pose {
    let b = world.bounds();
    let r = 0.035;
    match start {
        // The free point nearest the centre (an obstacle may sit on it), on rings of
        // 5 mm, 16 directions each.
        Start::Centre => {
            let c = b.centre();
            let heading = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            for ring in 0..200 {
                for k in 0..16 {
                    let a = f64::from(k) * std::f64::consts::TAU / 16.0;
                    let d = 0.005 * f64::from(ring);
                    let p = Point2::new(c.x + d * a.cos(), c.y + d * a.sin());
                    if world.disc_is_free(p, r + 0.005) {
                        return Pose::new(p.x, p.y, heading);
                    }
                }
            }
            Pose::new(c.x, c.y, heading)
        }
        Start::NearWall => Pose::new(
            b.min.x + r + 0.01,
            b.centre().y,
            std::f64::consts::FRAC_PI_2,
        ),
        Start::Random => loop {
            let p = Point2::new(
                rng.random_range(b.min.x + r..b.max.x - r),
                rng.random_range(b.min.y + r..b.max.y - r),
            );
            if world.disc_is_free(p, r + 0.005) {
                break Pose::new(
                    p.x,
                    p.y,
                    rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
                );
            }
        },
    }
}

/// One run: covered cm², η, ρ.
fn run(
    world: &World,
    strategy: &mut dyn CoverageStrategy,
    start: Start,
    seed: u64,
    seconds: f64,
) -> (f64, f64, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pose = start_pose(world, start, &mut rng);
    let params = KheperaParams::khepera_ii();
    let mut robot = Khepera::new(params, pose, seed ^ 0x9e37_79b9).expect("a valid Khepera");
    let width = 2.0 * robot.radius();
    let mut grid = CoverageGrid::new(world.bounds(), CELL, width, |p| {
        !world.furniture().iter().any(|f| f.shape.contains(p))
    })
    .expect("a valid grid");
    strategy.reset();
    let steps = (seconds / DT).round() as usize;
    for k in 0..steps {
        robot.sense(world);
        let bumped = !robot.contacts().is_empty();
        let percept = CoveragePercept {
            proximity: robot.proximity(),
            odometry: robot.odometry(),
            bumped,
            time: k as f64 * DT,
            dt: DT,
        };
        let v = strategy.command(&percept, &mut rng);
        let _ = robot.set_velocity(v);
        let before = robot.pose().position();
        if robot.advance(DT, world).is_err() {
            break;
        }
        grid.sweep(before, robot.pose().position());
    }
    let m = grid.metrics(0.08, seconds);
    (m.covered_area * 1e4, m.efficiency, m.redundancy)
}

fn main() -> Result<(), String> {
    let mut runs = 100usize;
    let mut seconds = 60.0f64;
    let mut json_out = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--runs" => {
                runs = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .filter(|&r| r >= 2)
                    .ok_or("--runs needs a number >= 2")?;
            }
            "--seconds" => {
                seconds = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .filter(|s: &f64| *s > 0.0 && *s <= 3600.0)
                    .ok_or("--seconds needs a number in (0, 3600]")?;
            }
            "--json" => json_out = true,
            other => {
                return Err(format!(
                    "unknown argument {other}; usage: coverage_table2 [--runs R] [--seconds 60] [--json]"
                ));
            }
        }
    }
    let strategies: [(&str, MakeStrategy); 2] = [
        ("random walk", || Box::new(RandomWalk::default())),
        ("hybrid spiral", || Box::new(HybridSpiral::default())),
    ];
    let mut rows = Vec::new();
    let mut samples: std::collections::HashMap<(String, String, &str), Vec<f64>> =
        std::collections::HashMap::new();
    for (arena, world, paper) in arenas() {
        for (si, (strategy, make)) in strategies.iter().enumerate() {
            for start in [Start::Random, Start::Centre, Start::NearWall] {
                let results: Vec<(f64, f64, f64)> = (0..runs as u64)
                    .into_par_iter()
                    .map(|seed| run(&world, &mut *make(), start, seed, seconds))
                    .collect();
                let cm2: Vec<f64> = results.iter().map(|r| r.0).collect();
                let s = summary(&cm2).ok_or("no runs")?;
                let eta = results.iter().map(|r| r.1).sum::<f64>() / results.len() as f64;
                let rho = results.iter().map(|r| r.2).sum::<f64>() / results.len() as f64;
                if !json_out {
                    println!(
                        "{arena:<32} {strategy:<14} {:<9} {:>7.0} ± {:>5.0} cm²  CI [{:>6.0}, {:>6.0}]  η {:.2}  ρ {:.2}  paper {:>5.0}",
                        start.name(),
                        s.mean,
                        s.sd,
                        s.ci95[0],
                        s.ci95[1],
                        eta,
                        rho,
                        paper[si]
                    );
                }
                rows.push(json!({"arena": arena, "strategy": strategy, "start": start.name(), "runs": runs,
                    "mean_cm2": s.mean, "sd_cm2": s.sd, "ci95_cm2": s.ci95, "eta": eta, "rho": rho, "paper_cm2": paper[si]}));
                samples.insert(
                    (arena.to_owned(), (*strategy).to_owned(), start.name()),
                    cm2,
                );
            }
        }
    }
    let get = |a: &str, s: &str, st: &str| {
        samples
            .get(&(a.to_owned(), s.to_owned(), st))
            .cloned()
            .unwrap_or_default()
    };
    let claims = [
        (
            "spiral beats random in the larger empty arena (800x500, random starts)",
            get("800x500 empty", "hybrid spiral", "random"),
            get("800x500 empty", "random walk", "random"),
        ),
        (
            "random beats spiral among obstacles (five obstacles, random starts)",
            get("800x500 five obstacles 150 cm2", "random walk", "random"),
            get("800x500 five obstacles 150 cm2", "hybrid spiral", "random"),
        ),
        (
            "the spiral is best from the centre (800x500 empty: centre vs near a wall)",
            get("800x500 empty", "hybrid spiral", "centre"),
            get("800x500 empty", "hybrid spiral", "near wall"),
        ),
    ];
    let mut claim_rows = Vec::new();
    for (claim, a, b) in claims {
        let (t, df, p) = welch_greater(&a, &b).unwrap_or((0.0, 0.0, 1.0));
        let supported = p < 0.05;
        if !json_out {
            println!(
                "claim: {claim}: {} (Welch's t = {t:.2}, df = {df:.1}, one-sided p = {p:.2e})",
                if supported {
                    "supported"
                } else {
                    "NOT supported"
                }
            );
        }
        claim_rows.push(json!({"claim": claim, "supported": supported, "p_value": p, "test": "one-sided Welch's t-test, 5 % level", "t": t, "df": df}));
    }
    if json_out {
        println!(
            "{}",
            json!({"seconds": seconds, "dt": DT, "cell_m": CELL, "rows": rows, "claims": claim_rows})
        );
    }
    Ok(())
}
