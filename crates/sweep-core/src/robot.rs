//! The robot trait: a mobile robot with a disc-shaped body, commanded by wheel speeds or
//! a velocity set-point, that moves through a [`Geometry`], senses it with proximity
//! sensors, keeps an odometry estimate of its pose, and reports contacts.
//!
//! The simulator (`sweep-sim`) drives any [`Robot`]; `sweep-khepera` implements it for
//! the Khepera II. [`GhostRobot`] is the test double.

use crate::error::{Error, require_finite, require_positive};
use crate::geometry::{DiscCast, Geometry, Surface};
use crate::math::{Point2, Pose, Real, Vector2, sin_cos};
use crate::motion::{VelocitySetPoint, WheelSpeeds};
use crate::sensor::SensorLayout;
use serde::{Deserialize, Serialize};

/// A bump: the robot's body met an obstacle while moving into it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactEvent {
    /// Where the body touches the obstacle (world frame, in meters).
    pub point: Point2,
    /// Unit normal of the obstacle at the contact, pointing toward the robot's centre.
    pub normal: Vector2,
    /// What was hit ([`Surface::Other`] for another robot).
    pub surface: Surface,
}

/// A mobile robot with a disc-shaped body and a differential drive.
///
/// Seven methods are required — the body ([`Robot::pose`], [`Robot::radius`],
/// [`Robot::wheel_base`], [`Robot::max_wheel_speed`]), the drive
/// ([`Robot::set_wheel_speeds`], [`Robot::wheel_speeds`]) and [`Robot::advance`] — and
/// the rest are provided, so a robot implements only what it has: one without proximity
/// sensors keeps the empty [`Robot::proximity`] and [`Robot::sensor_layout`], one
/// without encoders the perfect [`Robot::odometry`]. A robot with sensors publishes
/// their layout once, in [`Robot::sensor_layout`]. Commands are held until replaced; [`Robot::advance`] moves the
/// robot for `dt` seconds against `world` (never into any surface), updates odometry,
/// records the contacts of that step and takes a new set of proximity readings.
pub trait Robot {
    /// The true pose (world frame).
    fn pose(&self) -> Pose;

    /// The radius of the body (in meters).
    fn radius(&self) -> Real;

    /// The distance between the wheels (in meters).
    fn wheel_base(&self) -> Real;

    /// The fastest a wheel can turn (in m/s).
    fn max_wheel_speed(&self) -> Real;

    /// Commands wheel speeds (in m/s); the robot applies its own quantisation and limits.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] for a NaN speed (an infinite one is clamped to the limit).
    fn set_wheel_speeds(&mut self, speeds: WheelSpeeds) -> Result<(), Error>;

    /// The wheel speeds of the last step (in m/s), after acceleration limits and motor
    /// noise.
    fn wheel_speeds(&self) -> WheelSpeeds;

    /// Moves the robot for `dt` seconds against `world`, then senses.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] or [`Error::NonPositive`] for a bad `dt`; the robot is then
    /// unchanged.
    fn advance(&mut self, dt: Real, world: &dyn Geometry) -> Result<(), Error>;

    /// A short name for tables and traces ("Khepera II", "vacuum", …). Default "robot".
    #[allow(clippy::unnecessary_literal_bound)] // implementations may return their own field
    fn name(&self) -> &str {
        "robot"
    }

    /// Puts the robot at `pose` (teleport: no motion, no contact check), resetting its
    /// odometry to it.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] for a NaN or infinite component; the default refuses with
    /// [`Error::Unsupported`].
    fn set_pose(&mut self, pose: Pose) -> Result<(), Error> {
        let _ = pose;
        Err(Error::Unsupported {
            what: "teleporting (set_pose)",
        })
    }

    /// Commands a velocity set-point, converted to wheel speeds with
    /// [`Robot::wheel_base`].
    ///
    /// # Errors
    ///
    /// As [`Robot::set_wheel_speeds`].
    fn set_velocity(&mut self, set_point: VelocitySetPoint) -> Result<(), Error> {
        self.set_wheel_speeds(set_point.to_wheel_speeds(self.wheel_base()))
    }

    /// The wheel speeds the robot is commanded to reach (after quantisation and limits,
    /// in m/s). Default: [`Robot::wheel_speeds`] (a robot that reaches its command at
    /// once).
    fn commanded_wheel_speeds(&self) -> WheelSpeeds {
        self.wheel_speeds()
    }

    /// Takes a new set of proximity readings at the current pose. Default: nothing (a
    /// robot without proximity sensors).
    fn sense(&mut self, world: &dyn Geometry) {
        let _ = world;
    }

    /// The last proximity readings, one per sensor (raw counts, higher =
    /// closer). Default: none.
    fn proximity(&self) -> &[u16] {
        &[]
    }

    /// Where the proximity sensors are and which ones watch ahead, left, right and
    /// behind, in the order of [`Robot::proximity`]: what behaviours and coverage
    /// strategies read the readings with. Default: no sensors.
    fn sensor_layout(&self) -> &SensorLayout {
        SensorLayout::empty()
    }

    /// The pose the robot believes it has, from its wheel encoders. Default: the true
    /// pose (perfect odometry).
    fn odometry(&self) -> Pose {
        self.pose()
    }

    /// The contacts of the last [`Robot::advance`]. Default: none reported.
    fn contacts(&self) -> &[ContactEvent] {
        &[]
    }

    /// How well the robot's body reflects other robots' IR light, in [0, 1] (1 =
    /// white); 0.5 unless the robot says otherwise.
    fn reflectivity(&self) -> Real {
        0.5
    }
}

macro_rules! forward_robot {
    ($($ty:ty),*) => {$(
        impl<T: Robot + ?Sized> Robot for $ty {
            fn pose(&self) -> Pose { (**self).pose() }
            fn set_pose(&mut self, pose: Pose) -> Result<(), Error> { (**self).set_pose(pose) }
            fn radius(&self) -> Real { (**self).radius() }
            fn wheel_base(&self) -> Real { (**self).wheel_base() }
            fn set_wheel_speeds(&mut self, speeds: WheelSpeeds) -> Result<(), Error> { (**self).set_wheel_speeds(speeds) }
            fn set_velocity(&mut self, set_point: VelocitySetPoint) -> Result<(), Error> { (**self).set_velocity(set_point) }
            fn commanded_wheel_speeds(&self) -> WheelSpeeds { (**self).commanded_wheel_speeds() }
            fn wheel_speeds(&self) -> WheelSpeeds { (**self).wheel_speeds() }
            fn advance(&mut self, dt: Real, world: &dyn Geometry) -> Result<(), Error> { (**self).advance(dt, world) }
            fn sense(&mut self, world: &dyn Geometry) { (**self).sense(world) }
            fn proximity(&self) -> &[u16] { (**self).proximity() }
            fn sensor_layout(&self) -> &SensorLayout { (**self).sensor_layout() }
            fn odometry(&self) -> Pose { (**self).odometry() }
            fn contacts(&self) -> &[ContactEvent] { (**self).contacts() }
            fn max_wheel_speed(&self) -> Real { (**self).max_wheel_speed() }
            fn reflectivity(&self) -> Real { (**self).reflectivity() }
            fn name(&self) -> &str { (**self).name() }
        }
    )*};
}

forward_robot!(&mut T, Box<T>);

/// The pose reached from `pose` when the wheels travel `left` and `right` meters at
/// constant speeds, on wheels `wheel_base` meters apart: the exact arc (not an Euler
/// step). Also returns the chord, the straight displacement of the centre.
///
/// # Examples
///
/// ```
/// use sweep_core::robot::arc_step;
/// use sweep_core::Pose;
/// // Half a turn on a circle of radius 1 m: the centre ends 2 m to the left.
/// let b = 0.1;
/// let half = std::f64::consts::PI;
/// let (p, _) = arc_step(&Pose::default(), half * (1.0 - b / 2.0), half * (1.0 + b / 2.0), b);
/// assert!(p.x.abs() < 1e-12 && (p.y - 2.0).abs() < 1e-12);
/// ```
#[must_use]
pub fn arc_step(pose: &Pose, left: Real, right: Real, wheel_base: Real) -> (Pose, Vector2) {
    arc_step_from(pose, sin_cos(pose.theta), left, right, wheel_base)
}

/// [`arc_step`] from `pose` whose heading's sine and cosine are known, `(sin, cos)`: the
/// chord's direction θ + h (h = half the turn) is θ's rotated by h, not a new
/// `sin_cos`. For |h| ≤ 0.1 sin h / h and cos h are their Taylor series, whose
/// remainders are below f64 resolution; beyond, [`sin_cos`].
///
/// # Examples
///
/// ```
/// use sweep_core::math::sin_cos;
/// use sweep_core::robot::{arc_step, arc_step_from};
/// use sweep_core::Pose;
/// let pose = Pose::new(1.0, 2.0, 0.3);
/// assert_eq!(arc_step_from(&pose, sin_cos(0.3), 0.01, 0.012, 0.052), arc_step(&pose, 0.01, 0.012, 0.052));
/// ```
#[must_use]
pub fn arc_step_from(
    pose: &Pose,
    (sin, cos): (Real, Real),
    left: Real,
    right: Real,
    wheel_base: Real,
) -> (Pose, Vector2) {
    let dtheta = (right - left) / wheel_base;
    let h = 0.5 * dtheta;
    let (sinc, sh, ch) = if h == 0.0 {
        (1.0, 0.0, 1.0) // straight: what the series give, without evaluating them
    } else if h.abs() <= 0.1 {
        // sin(h)/h = Σ (−h²)ᵏ / (2k+1)!, cos h = Σ (−h²)ᵏ / (2k)!
        let h2 = h * h;
        let sinc = 1.0
            + h2 * (-1.0 / 6.0
                + h2 * (1.0 / 120.0 + h2 * (-1.0 / 5040.0 + h2 * (1.0 / 362_880.0))));
        let ch = 1.0
            + h2 * (-0.5
                + h2 * (1.0 / 24.0
                    + h2 * (-1.0 / 720.0 + h2 * (1.0 / 40_320.0 - h2 * (1.0 / 3_628_800.0)))));
        (sinc, h * sinc, ch)
    } else {
        let (sh, ch) = sin_cos(h);
        (sh / h, sh, ch)
    };
    let chord = 0.5 * (left + right) * sinc;
    let (sn, cs) = (sin * ch + cos * sh, cos * ch - sin * sh);
    let d = Vector2::new(chord * cs, chord * sn);
    (
        Pose::new(pose.x + d.x, pose.y + d.y, pose.theta + dtheta),
        d,
    )
}

/// `speeds` with each wheel clamped to ±`max` m/s: the usual
/// [`Robot::set_wheel_speeds`] of a robot without wheel dynamics.
///
/// # Errors
///
/// [`Error::NonFinite`] when a wheel speed is NaN.
///
/// # Examples
///
/// ```
/// use sweep_core::robot::clamp_wheel_speeds;
/// use sweep_core::WheelSpeeds;
/// let w = clamp_wheel_speeds(WheelSpeeds::new(0.5, -0.1), 0.3).unwrap();
/// assert_eq!(w, WheelSpeeds::new(0.3, -0.1));
/// assert!(clamp_wheel_speeds(WheelSpeeds::new(f64::NAN, 0.0), 0.3).is_err());
/// ```
pub fn clamp_wheel_speeds(speeds: WheelSpeeds, max: Real) -> Result<WheelSpeeds, Error> {
    if speeds.left.is_nan() || speeds.right.is_nan() {
        return Err(Error::NonFinite {
            what: "wheel speed",
            value: Real::NAN,
        });
    }
    Ok(WheelSpeeds::new(
        speeds.left.clamp(-max, max),
        speeds.right.clamp(-max, max),
    ))
}

/// How [`drive_disc`] stops a disc at what it meets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscStop {
    /// The disc stops this far short of the surface hit (in meters).
    pub backoff: Real,
    /// Whether a surface the disc already touches and moves away from lets it go
    /// (`false`: every hit stops it).
    pub release: bool,
}

impl DiscStop {
    /// Stops `backoff` meters short of every hit.
    #[must_use]
    pub const fn held(backoff: Real) -> Self {
        Self {
            backoff,
            release: false,
        }
    }

    /// Stops `backoff` meters short of a hit, but lets a disc that touches a surface
    /// move away from it.
    #[must_use]
    pub const fn released(backoff: Real) -> Self {
        Self {
            backoff,
            release: true,
        }
    }
}

/// Drives a disc of `radius` meters from `pose` along the exact arc of wheels that
/// travel `(left, right)` meters, `wheel_base` meters apart ([`arc_step`]), and
/// stops it `stop.backoff` short of the first surface it would hit: the pose reached
/// and the contact, if any. The motion of a robot without wheel dynamics.
///
/// # Examples
///
/// ```
/// use sweep_core::robot::{DiscStop, drive_disc};
/// use sweep_core::{OpenSpace, Pose};
/// let stop = DiscStop::released(1e-7);
/// let (p, contact) = drive_disc(&OpenSpace, &Pose::default(), 0.1, (0.5, 0.5), 0.1, stop);
/// assert!((p.x - 0.5).abs() < 1e-12 && contact.is_none());
/// ```
#[must_use]
pub fn drive_disc(
    world: &dyn Geometry,
    pose: &Pose,
    radius: Real,
    (left, right): (Real, Real),
    wheel_base: Real,
    stop: DiscStop,
) -> (Pose, Option<ContactEvent>) {
    let (end, chord) = arc_step(pose, left, right, wheel_base);
    let len = chord.norm();
    if len > 0.0 {
        let from = pose.position();
        let hit = world
            .cast_disc(DiscCast {
                centre: from,
                radius,
                direction: chord,
                max_distance: len,
            })
            .filter(|h| {
                // a surface it touches and moves away from does not hold it
                !stop.release
                    || chord.dot(&h.normal) < 0.0
                    || !world.disc_is_free(end.position(), radius)
            });
        if let Some(hit) = hit {
            let c = from + chord / len * (hit.distance - stop.backoff).max(0.0);
            let contact = ContactEvent {
                point: c - hit.normal * radius,
                normal: hit.normal,
                surface: hit.surface,
            };
            return (Pose::new(c.x, c.y, end.theta), Some(contact));
        }
    }
    (end, None)
}

/// A test double: an ideal differential-drive disc that moves by exact arcs, never
/// slips, senses nothing (no sensors) and stops dead at the first contact.
///
/// # Examples
///
/// ```
/// use sweep_core::robot::{GhostRobot, Robot};
/// use sweep_core::{OpenSpace, Pose, WheelSpeeds};
///
/// let mut r = GhostRobot::new(Pose::default(), 0.05, 0.1, 1.0).unwrap();
/// r.set_wheel_speeds(WheelSpeeds::new(0.5, 0.5)).unwrap();
/// r.advance(2.0, &OpenSpace).unwrap();
/// assert!((r.pose().x - 1.0).abs() < 1e-12);
/// assert_eq!(r.odometry(), r.pose());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GhostRobot {
    pose: Pose,
    radius: Real,
    wheel_base: Real,
    max_speed: Real,
    command: WheelSpeeds,
    contacts: Vec<ContactEvent>,
}

impl GhostRobot {
    /// A ghost at `pose` with a body of `radius` meters, wheels `wheel_base` meters
    /// apart and wheel speeds limited to `max_speed` m/s.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] or [`Error::NonPositive`] for a bad number.
    pub fn new(pose: Pose, radius: Real, wheel_base: Real, max_speed: Real) -> Result<Self, Error> {
        require_finite("pose x", pose.x)?;
        require_finite("pose y", pose.y)?;
        require_finite("pose theta", pose.theta)?;
        Ok(Self {
            pose,
            radius: require_positive("radius", radius)?,
            wheel_base: require_positive("wheel base", wheel_base)?,
            max_speed: require_positive("max speed", max_speed)?,
            command: WheelSpeeds::default(),
            contacts: Vec::new(),
        })
    }
}

impl Robot for GhostRobot {
    fn pose(&self) -> Pose {
        self.pose
    }

    fn set_pose(&mut self, pose: Pose) -> Result<(), Error> {
        require_finite("pose x", pose.x)?;
        require_finite("pose y", pose.y)?;
        require_finite("pose theta", pose.theta)?;
        self.pose = pose;
        Ok(())
    }

    fn radius(&self) -> Real {
        self.radius
    }

    fn wheel_base(&self) -> Real {
        self.wheel_base
    }

    fn set_wheel_speeds(&mut self, speeds: WheelSpeeds) -> Result<(), Error> {
        self.command = clamp_wheel_speeds(speeds, self.max_speed)?;
        Ok(())
    }

    fn commanded_wheel_speeds(&self) -> WheelSpeeds {
        self.command
    }

    fn wheel_speeds(&self) -> WheelSpeeds {
        self.command
    }

    fn advance(&mut self, dt: Real, world: &dyn Geometry) -> Result<(), Error> {
        require_positive("time step", dt)?;
        self.contacts.clear();
        let travel = (self.command.left * dt, self.command.right * dt);
        let stop = DiscStop {
            backoff: 1e-7,
            release: false,
        };
        let (pose, contact) = drive_disc(
            world,
            &self.pose,
            self.radius,
            travel,
            self.wheel_base,
            stop,
        );
        self.pose = pose;
        self.contacts.extend(contact);
        Ok(())
    }

    fn sense(&mut self, _world: &dyn Geometry) {}

    fn proximity(&self) -> &[u16] {
        &[]
    }

    fn odometry(&self) -> Pose {
        self.pose
    }

    fn contacts(&self) -> &[ContactEvent] {
        &self.contacts
    }

    fn max_wheel_speed(&self) -> Real {
        self.max_speed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::local::{LocalGeometry, Patch, Primitive};
    use crate::shape::Rect;
    use approx::assert_relative_eq;

    #[test]
    fn arc_matches_circle() {
        // Wheels 0.1 m apart turning about a centre 0.5 m to the left: radius 0.5.
        let b = 0.1;
        let angle = 1.0;
        let (p, _) = arc_step(&Pose::default(), angle * 0.45, angle * 0.55, b);
        assert_relative_eq!(p.x, 0.5 * angle.sin(), epsilon = 1e-12);
        assert_relative_eq!(p.y, 0.5 * (1.0 - angle.cos()), epsilon = 1e-12);
        assert_relative_eq!(p.theta, angle, epsilon = 1e-12);
        // In-place turn: no displacement.
        let (p, d) = arc_step(&Pose::default(), -0.05, 0.05, b);
        assert_eq!(d.norm(), 0.0);
        assert_relative_eq!(p.theta, 1.0);
    }

    #[test]
    fn ghost_stops_at_a_wall() {
        let wall = Patch {
            primitive: Primitive::Segment {
                a: Point2::new(1.0, -1.0),
                b: Point2::new(1.0, 1.0),
            },
            reflectivity: 1.0,
            surface: Surface::Wall,
        };
        let region = Rect::new(Point2::new(-3.0, -3.0), Point2::new(3.0, 3.0)).unwrap();
        let world = LocalGeometry::new(region, vec![wall]);
        let mut r: Box<dyn Robot> =
            Box::new(GhostRobot::new(Pose::default(), 0.1, 0.1, 2.0).unwrap());
        r.set_velocity(VelocitySetPoint::new(1.0, 0.0)).unwrap();
        r.advance(2.0, &world).unwrap();
        assert!(r.pose().x < 0.9 && r.pose().x > 0.9 - 1e-6);
        assert_eq!(r.contacts().len(), 1);
        assert!(world.disc_is_free(r.pose().position(), 0.1));
        assert!(r.advance(Real::NAN, &world).is_err());
        assert!(
            r.set_wheel_speeds(WheelSpeeds::new(Real::NAN, 0.0))
                .is_err()
        );
    }
}
