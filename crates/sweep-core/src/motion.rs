//! Motion commands: the velocity set-point behaviours produce and the wheel speeds a
//! differential-drive robot takes.

use crate::math::Real;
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
