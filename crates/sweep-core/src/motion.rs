//! Motion commands: the velocity set-point behaviours produce and the wheel speeds a
//! differential-drive robot takes.

use crate::math::{Pose, Real, wrap_angle};
use crate::sensor::Side;
use serde::{Deserialize, Serialize};

/// A velocity set-point for the motion controller: what a behaviour asks for.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct VelocitySetPoint {
    /// Linear velocity along the robot's heading (in meters per second).
    pub linear: Real,
    /// Angular velocity (in radians per second, counter-clockwise positive).
    pub angular: Real,
}

impl VelocitySetPoint {
    /// Standing still.
    pub const STOP: Self = Self {
        linear: 0.0,
        angular: 0.0,
    };

    /// A set-point of `linear` m/s and `angular` rad/s.
    #[must_use]
    pub const fn new(linear: Real, angular: Real) -> Self {
        Self { linear, angular }
    }

    /// The wheel speeds that realise this set-point on a differential drive whose wheels
    /// are `wheel_base` meters apart.
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_core::VelocitySetPoint;
    /// let w = VelocitySetPoint::new(0.1, 1.0).to_wheel_speeds(0.052);
    /// assert!((w.left - 0.074).abs() < 1e-12 && (w.right - 0.126).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn to_wheel_speeds(&self, wheel_base: Real) -> WheelSpeeds {
        let half = 0.5 * self.angular * wheel_base;
        WheelSpeeds::new(self.linear - half, self.linear + half)
    }
}

/// Speeds of the two wheels of a differential drive (in meters per second).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WheelSpeeds {
    /// Left wheel speed (in meters per second).
    pub left: Real,
    /// Right wheel speed (in meters per second).
    pub right: Real,
}

impl WheelSpeeds {
    /// Wheel speeds of `left` and `right` m/s.
    #[must_use]
    pub const fn new(left: Real, right: Real) -> Self {
        Self { left, right }
    }

    /// The set-point these wheel speeds realise with wheels `wheel_base` meters apart.
    #[must_use]
    pub fn to_set_point(&self, wheel_base: Real) -> VelocitySetPoint {
        VelocitySetPoint::new(
            0.5 * (self.left + self.right),
            (self.right - self.left) / wheel_base,
        )
    }
}

/// Turning in place through a set angle to one side, tracked on a pose estimate (the
/// odometry, or a localised pose): the motion primitive behaviours and coverage
/// strategies share. It gives up after twice the time the turn should take (a robot
/// held fast by something).
///
/// # Examples
///
/// ```
/// use sweep_core::motion::Turn;
/// use sweep_core::sensor::Side;
/// use sweep_core::Pose;
/// let mut pose = Pose::default();
/// let mut turn = Turn::new(Side::Right, 1.0, 1.5, &pose);
/// while let Some(v) = turn.step(&pose, 1.5, 0.01) {
///     assert!(v.linear == 0.0 && v.angular < 0.0);
///     pose.theta += v.angular * 0.01;
/// }
/// assert!((pose.theta + 1.0).abs() < 0.01);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turn {
    side: Side,
    remaining: Real,
    last_heading: Real,
    elapsed: Real,
    budget: Real,
}

impl Turn {
    /// A turn of `angle` radians (a negative one is none) to `side` at `rate` rad/s
    /// from `pose`.
    #[must_use]
    pub fn new(side: Side, angle: Real, rate: Real, pose: &Pose) -> Self {
        Self {
            side,
            remaining: angle.max(0.0),
            last_heading: pose.theta,
            elapsed: 0.0,
            budget: 2.0 * angle.max(0.0) / rate + 0.5,
        }
    }

    /// The set-point for this tick at `pose`, turning at `rate` rad/s with a control
    /// period of `dt` seconds, or `None` when the turn is done (or given up).
    pub fn step(&mut self, pose: &Pose, rate: Real, dt: Real) -> Option<VelocitySetPoint> {
        let turned = wrap_angle(pose.theta - self.last_heading) * self.side.sign();
        self.last_heading = pose.theta;
        self.remaining -= turned.max(0.0);
        self.elapsed += dt;
        if self.remaining <= 0.5 * rate * dt || self.elapsed > self.budget {
            return None;
        }
        // Slow down on the last tick so as not to overshoot.
        let w = rate.min(self.remaining / dt.max(1e-9));
        Some(VelocitySetPoint::new(0.0, self.side.sign() * w))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn wheel_speed_round_trip() {
        let v = VelocitySetPoint::new(0.08, -0.6);
        let back = v.to_wheel_speeds(0.052).to_set_point(0.052);
        assert_relative_eq!(v.linear, back.linear, epsilon = 1e-15);
        assert_relative_eq!(v.angular, back.angular, epsilon = 1e-12);
    }
}
