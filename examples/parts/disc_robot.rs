//! A robot written against sweep-core's `Robot` trait alone: a disc with perfect
//! odometry, no wheel dynamics, and proximity sensors of its own on the rim with a
//! linear response. `examples/custom_robot.rs` runs the office mission with it;
//! `tests/swap_everything.rs` writes one like it of its own (issue 12 asks the
//! acceptance test for a robot written in the test).

use sweep::core::robot::{DiscStop, clamp_wheel_speeds, drive_disc};
use sweep::core::{
    ContactEvent, Error as CoreError, Geometry, Point2, Pose, Real, Robot, Sensor, SensorLayout,
    Vector2, WheelSpeeds,
};

/// The numbers of a [`DiscRobot`].
#[derive(Debug, Clone)]
pub(crate) struct DiscBody {
    /// Its name.
    pub(crate) name: &'static str,
    /// Body radius (in meters).
    pub(crate) radius: Real,
    /// Distance between the wheels (in meters).
    pub(crate) wheel_base: Real,
    /// Top wheel speed (in m/s).
    pub(crate) max_speed: Real,
    /// Where the sensors point (robot frame, degrees, counter-clockwise from ahead).
    pub(crate) bearings_deg: Vec<Real>,
    /// The sensors' range (in meters): 1023 counts at contact, an ambient 40 at the
    /// range, linear between.
    pub(crate) range: Real,
    /// How far short of what it would hit it stops (in meters).
    pub(crate) backoff: Real,
}

/// A disc robot: unicycle kinematics, stops at whatever it would hit.
#[derive(Debug)]
pub(crate) struct DiscRobot {
    body: DiscBody,
    pose: Pose,
    speeds: WheelSpeeds,
    readings: Vec<u16>,
    contacts: Vec<ContactEvent>,
    layout: SensorLayout,
}

impl DiscRobot {
    /// A robot of `body` at `pose`, still, reading the ambient level.
    pub(crate) fn new(body: DiscBody, pose: Pose) -> Self {
        // Its sensors on the rim, grouped by bearing: the layout it publishes, which the
        // behaviours and strategies read.
        let sensors = body
            .bearings_deg
            .iter()
            .map(|d| {
                let b = d.to_radians();
                let rim = Point2::new(body.radius * b.cos(), body.radius * b.sin());
                Sensor::new(rim, b, body.range)
            })
            .collect();
        let layout =
            SensorLayout::from_sensors(sensors).expect("finite sensors are a valid layout");
        Self {
            readings: vec![40; body.bearings_deg.len()],
            body,
            pose,
            speeds: WheelSpeeds::default(),
            contacts: Vec::new(),
            layout,
        }
    }
}

impl Robot for DiscRobot {
    fn pose(&self) -> Pose {
        self.pose
    }
    fn radius(&self) -> Real {
        self.body.radius
    }
    fn wheel_base(&self) -> Real {
        self.body.wheel_base
    }
    fn max_wheel_speed(&self) -> Real {
        self.body.max_speed
    }
    fn set_wheel_speeds(&mut self, speeds: WheelSpeeds) -> Result<(), CoreError> {
        self.speeds = clamp_wheel_speeds(speeds, self.body.max_speed)?;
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
        let stop = DiscStop::released(self.body.backoff);
        let b = &self.body;
        let (pose, contact) = drive_disc(world, &self.pose, b.radius, travel, b.wheel_base, stop);
        self.pose = pose;
        self.contacts.extend(contact);
        self.sense(world);
        Ok(())
    }
    fn name(&self) -> &'static str {
        self.body.name
    }
    fn sense(&mut self, world: &dyn Geometry) {
        let range = self.body.range;
        for (reading, bearing) in self.readings.iter_mut().zip(&self.body.bearings_deg) {
            let a = self.pose.theta + bearing.to_radians();
            let dir = Vector2::new(a.cos(), a.sin());
            let origin = self.pose.position() + dir * self.body.radius;
            let d = world
                .cast_ray(origin, dir, range)
                .map_or(range, |h| h.distance);
            *reading = (40.0 + 983.0 * (1.0 - d / range)).round() as u16;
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
