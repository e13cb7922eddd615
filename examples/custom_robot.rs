//! Bring your own robot: the paper's office mission (the default world, planner,
//! arbiter and coverage) with a robot written here — a 34 cm disc with perfect
//! odometry, no wheel dynamics, and five proximity sensors of its own (a linear
//! response over 20 cm) — instead of the Khepera model. Prints who cleaned what and how
//! long it took.
//!
//! Run with `cargo run --release --example custom_robot -- [--seed S]`.

#[path = "cli/custom_robot.rs"]
mod cli;
#[allow(dead_code, reason = "shared by the examples; each uses a part")]
#[macro_use]
#[path = "cli/common.rs"]
mod common;

/// The robot, written against sweep-core's `Robot` alone (`tests/swap_everything.rs`
/// writes one like it of its own).
#[path = "parts/disc_robot.rs"]
mod disc_robot;

use disc_robot::{DiscBody, DiscRobot};
use std::process::ExitCode;
use sweep::sim::mission::{MissionBuilder, MissionConfig, RobotFactoryError, Spawn};

/// The robot factory the mission calls once per start pose: a 34 cm disc with five
/// sensors on its rim at ±70°, ±30° and 0°, seeing 0.2 m (front 2, left 0 and 1, right
/// 3 and 4).
#[allow(clippy::unnecessary_wraps)] // a factory may fail; this one cannot
fn make_robot(spawn: Spawn) -> Result<DiscRobot, RobotFactoryError> {
    let body = DiscBody {
        name: "disc robot",
        radius: 0.17,
        wheel_base: 0.25,
        max_speed: 0.3,
        bearings_deg: vec![70.0, 30.0, 0.0, -30.0, -70.0],
        range: 0.2,
        backoff: 1e-7,
    };
    Ok(DiscRobot::new(body, spawn.pose))
}

fn main() -> ExitCode {
    let seed = <cli::Args as clap::Parser>::parse().seed;
    let mut config = MissionConfig::default();
    config.seed = seed;
    config.frame_every = 0.0;
    let clock = std::time::Instant::now();
    let report = MissionBuilder::paper_office()
        .map(|b| b.robots(make_robot).config(config))
        .and_then(MissionBuilder::build)
        .and_then(sweep::sim::mission::Mission::run);
    let report = match report {
        Ok(r) => r,
        Err(e) => {
            eprintln!("the mission failed: {e}");
            return ExitCode::FAILURE;
        }
    };
    let (done, _) = common::ending(&report);
    outln!(
        "three disc robots, paper office, seed {seed}: {done} after {:.0} s simulated ({:.1} s wall)",
        report.sim_seconds,
        clock.elapsed().as_secs_f64()
    );
    outln!("sector  covered  cleaned by  at (s)");
    for s in &report.sectors {
        outln!(
            "{:<6}  {:>6.1} %  {:>10}  {:>6}",
            s.id,
            100.0 * s.coverage,
            s.cleaned_by.map_or("-".into(), |r| format!("robot {r}")),
            s.cleaned_at.map_or("-".into(), |t| format!("{t:.0}"))
        );
    }
    if !report.unreachable.is_empty() {
        outln!("unreachable: {}", report.unreachable.join(", "));
    }
    if report.completed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
