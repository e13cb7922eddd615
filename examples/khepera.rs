//! One Khepera II in the paper's smallest arena (400 × 500 mm, no obstacles) running a
//! bump-and-turn controller for 60 s with 10 ms steps. First prints what its 8 IR
//! sensors read at a few poses next to the east wall (noise off, then on), then runs,
//! prints a summary and writes the trajectory over the arena to `khepera.svg`.
//!
//! Run with `cargo run --example khepera` (no arguments; `--help` says so).

#[path = "cli/khepera.rs"]
mod cli;
#[allow(dead_code, reason = "shared by the examples; each uses a part")]
#[macro_use]
#[path = "cli/common.rs"]
mod common;

use sweep::core::math::wrap_angle;
use sweep::khepera::{Khepera, KheperaParams};
use sweep::prelude::*;
use sweep::sim::{BumpAndTurn, SimConfig, Simulation, arena};
use sweep::world::SvgOptions;

fn main() {
    let cli::Args {} = <cli::Args as clap::Parser>::parse();
    let world = arena(0.4, 0.5, Vec::new()).expect("a valid arena");

    outln!(
        "IR readings next to the east wall (x = 400 mm, reflectivity 0.9), sensors 0..7 (0 left, 2-3 front, 5 right, 6-7 rear):"
    );
    let poses = [
        (
            "facing the wall, front sensors 10 mm away",
            Pose::new(0.4 - 0.029 - 0.010, 0.25, 0.0),
        ),
        (
            "facing the wall, front sensors 30 mm away",
            Pose::new(0.4 - 0.029 - 0.030, 0.25, 0.0),
        ),
        (
            "facing the wall, front sensors 60 mm away",
            Pose::new(0.4 - 0.029 - 0.060, 0.25, 0.0),
        ),
        (
            "wall on the left, body 10 mm off",
            Pose::new(0.4 - 0.045, 0.25, -std::f64::consts::FRAC_PI_2),
        ),
        (
            "wall on the right, body 10 mm off",
            Pose::new(0.4 - 0.045, 0.25, std::f64::consts::FRAC_PI_2),
        ),
        (
            "back to the wall, body 5 mm off",
            Pose::new(0.4 - 0.040, 0.25, std::f64::consts::PI),
        ),
        (
            "in the corner, facing it",
            Pose::new(0.4 - 0.05, 0.5 - 0.05, std::f64::consts::FRAC_PI_4),
        ),
    ];
    let mut quiet =
        Khepera::new(KheperaParams::khepera_ii().noise_free(), Pose::default(), 1).expect("valid");
    let mut noisy = Khepera::new(KheperaParams::khepera_ii(), Pose::default(), 1).expect("valid");
    for (what, pose) in poses {
        for k in [&mut quiet, &mut noisy] {
            k.set_pose(pose).expect("a finite pose");
            k.sense(&world);
        }
        outln!("  {what:<44} noise off {:?}", quiet.proximity());
        outln!("  {:<44} noise on  {:?}", "", noisy.proximity());
    }
    let near = {
        quiet.set_pose(poses[0].1).expect("finite");
        quiet.sense(&world);
        quiet.proximity()[2]
    };
    // The walls have reflectivity 0.9: 10 mm reads as a white sheet at 10.9 mm.
    assert!(
        (900..1000).contains(&near),
        "near the K-Team table's 1000 at 10 mm: {near}"
    );

    let config = SimConfig {
        dt: 0.01,
        seed: 2024,
        record_every: 5,
    };
    let mut sim = Simulation::new(world, config).expect("a valid step");
    sim.add_khepera(
        KheperaParams::khepera_ii(),
        Pose::new(0.2, 0.25, 0.4),
        BumpAndTurn::default(),
    )
    .expect("a free start");
    sim.run_for(60.0).expect("a run");
    let trace = sim.take_trace().expect("recording");
    let bumps: usize = trace
        .frames
        .iter()
        .map(|f| f.robots[0].contacts.len())
        .sum();
    let length: f64 = trace.path(0).windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let robot = &sim.robots()[0];
    let (p, o) = (robot.pose(), robot.odometry());
    outln!(
        "\n60 s of bump-and-turn: {length:.2} m driven, {bumps} bump steps, ends at ({:.3}, {:.3}) m; odometry says ({:.3}, {:.3}) m, heading off by {:.1}°",
        p.x,
        p.y,
        o.x,
        o.y,
        wrap_angle(o.theta - p.theta).to_degrees()
    );
    for q in trace.path(0) {
        assert!(
            q.x >= 0.035 - 1e-9
                && q.x <= 0.365 + 1e-9
                && q.y >= 0.035 - 1e-9
                && q.y <= 0.465 + 1e-9
        );
    }
    assert!(length > 1.0, "the robot moved");
    let svg = trace.to_svg(
        sim.world(),
        SvgOptions {
            scale: 1500.0,
            margin: 20.0,
            labels: false,
        },
    );
    std::fs::write("khepera.svg", svg).expect("khepera.svg is writable");
    outln!("wrote khepera.svg");
}
