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

use std::process::ExitCode;
use sweep::core::robot::{DiscStop, clamp_wheel_speeds, drive_disc};
use sweep::core::{
    ContactEvent, Error as CoreError, Geometry, Point2, Pose, Real, Robot, Sensor, SensorLayout,
    Vector2, WheelSpeeds,
};
use sweep::sim::mission::{MissionBuilder, MissionConfig, RobotFactoryError, Spawn};

/// Where the sensors point (robot frame, degrees, counter-clockwise from ahead).
const BEARINGS_DEG: [Real; 5] = [70.0, 30.0, 0.0, -30.0, -70.0];
/// The sensors' range (in meters).
const RANGE: Real = 0.2;

/// A disc robot: unicycle kinematics, stops at whatever it would hit.
#[derive(Debug)]
struct DiscRobot {
    pose: Pose,
    speeds: WheelSpeeds,
    readings: [u16; 5],
    contacts: Vec<ContactEvent>,
    layout: SensorLayout,
}

impl DiscRobot {
    const RADIUS: Real = 0.17;
    const WHEEL_BASE: Real = 0.25;
    const MAX_SPEED: Real = 0.3;

    /// Its five sensors on the rim, grouped by bearing (front 2, left 0 and 1, right 3
    /// and 4): the layout it publishes, which the behaviours and strategies read.
    fn layout() -> SensorLayout {
        let sensors = BEARINGS_DEG
            .iter()
            .map(|d| {
                let b = d.to_radians();
                let rim = Point2::new(Self::RADIUS * b.cos(), Self::RADIUS * b.sin());
                Sensor::new(rim, b, RANGE)
            })
            .collect();
        SensorLayout::from_sensors(sensors).expect("five finite sensors are a valid layout")
    }
}

impl Robot for DiscRobot {
    fn pose(&self) -> Pose {
        self.pose
    }
    fn radius(&self) -> Real {
        Self::RADIUS
    }
    fn wheel_base(&self) -> Real {
        Self::WHEEL_BASE
    }
    fn max_wheel_speed(&self) -> Real {
        Self::MAX_SPEED
    }
    fn set_wheel_speeds(&mut self, speeds: WheelSpeeds) -> Result<(), CoreError> {
        self.speeds = clamp_wheel_speeds(speeds, Self::MAX_SPEED)?;
        Ok(())
    }
    fn wheel_speeds(&self) -> WheelSpeeds {
        self.speeds
    }
    fn advance(&mut self, dt: Real, world: &dyn Geometry) -> Result<(), CoreError> {
        sweep::core::error::require_positive("time step", dt)?;
        self.contacts.clear();
        let travel = (self.speeds.left * dt, self.speeds.right * dt);
        // stop just short of what it would hit; what it moves away from lets it go
        let stop = DiscStop::released(1e-7);
        let (pose, contact) = drive_disc(
            world,
            &self.pose,
            Self::RADIUS,
            travel,
            Self::WHEEL_BASE,
            stop,
        );
        self.pose = pose;
        self.contacts.extend(contact);
        self.sense(world);
        Ok(())
    }
    fn name(&self) -> &'static str {
        "disc robot"
    }
    fn sense(&mut self, world: &dyn Geometry) {
        for (reading, bearing) in self.readings.iter_mut().zip(BEARINGS_DEG) {
            let a = self.pose.theta + bearing.to_radians();
            let dir = Vector2::new(a.cos(), a.sin());
            let origin = self.pose.position() + dir * Self::RADIUS;
            let d = world
                .cast_ray(origin, dir, RANGE)
                .map_or(RANGE, |h| h.distance);
            // 1023 counts at contact, an ambient 40 at the range, linear between
            *reading = (40.0 + 983.0 * (1.0 - d / RANGE)).round() as u16;
        }
    }
    fn proximity(&self) -> &[u16] {
        &self.readings
    }
    fn sensor_layout(&self) -> &SensorLayout {
        &self.layout
    }
    fn contacts(&self) -> &[ContactEvent] {
        &self.contacts
    }
}

/// The robot factory the mission calls once per start pose.
#[allow(clippy::unnecessary_wraps)] // a factory may fail; this one cannot
fn make_robot(spawn: Spawn) -> Result<DiscRobot, RobotFactoryError> {
    Ok(DiscRobot {
        pose: spawn.pose,
        speeds: WheelSpeeds::default(),
        readings: [40; 5],
        contacts: Vec::new(),
        layout: DiscRobot::layout(),
    })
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
    outln!(
        "three disc robots, paper office, seed {seed}: {} after {:.0} s simulated ({:.1} s wall)",
        if report.completed {
            "completed"
        } else {
            "NOT completed"
        },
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
