//! Small motion primitives the behaviours share.

use sweep_core::math::wrap_angle;
use sweep_core::{Point2, Pose, Real, VelocitySetPoint};

/// The heading error (robot frame, in radians) of `target` seen from `pose`.
pub(crate) fn bearing_to(pose: &Pose, target: &Point2) -> Real {
    let d = target - pose.position();
    wrap_angle(d.y.atan2(d.x) - pose.theta)
}

/// A proportional heading controller: turn toward `bearing` at `gain` × error, at most
/// `turn_rate`; move at `speed` scaled by the cosine of the error, or turn in place
/// when the error exceeds `in_place`.
pub(crate) fn steer(
    bearing: Real,
    speed: Real,
    gain: Real,
    turn_rate: Real,
    in_place: Real,
) -> VelocitySetPoint {
    let angular = (gain * bearing).clamp(-turn_rate, turn_rate);
    let linear = if bearing.abs() > in_place {
        0.0
    } else {
        speed * bearing.cos().max(0.0)
    };
    VelocitySetPoint::new(linear, angular)
}

/// Driving straight (forward or back) for a distance, tracked on the pose estimate;
/// gives up after twice the time it should take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Drive {
    speed: Real,
    angular: Real,
    remaining: Real,
    last: Point2,
    elapsed: Real,
    budget: Real,
}

impl Drive {
    /// `distance` meters at `speed` m/s (negative: backwards) while turning at
    /// `angular` rad/s, from `pose`.
    pub(crate) fn new(distance: Real, speed: Real, angular: Real, pose: &Pose) -> Self {
        Self {
            speed,
            angular,
            remaining: distance.abs(),
            last: pose.position(),
            elapsed: 0.0,
            budget: 2.0 * distance.abs() / speed.abs().max(1e-9) + 0.5,
        }
    }

    /// The set-point for this tick, `None` when done.
    pub(crate) fn step(&mut self, pose: &Pose, dt: Real) -> Option<VelocitySetPoint> {
        let p = pose.position();
        self.remaining -= (p - self.last).norm();
        self.last = p;
        self.elapsed += dt;
        if self.remaining <= 0.0 || self.elapsed > self.budget {
            return None;
        }
        Some(VelocitySetPoint::new(self.speed, self.angular))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steer_turns_in_place_for_a_large_error() {
        let v = steer(2.0, 0.2, 2.0, 1.5, 0.8);
        assert_eq!(v.linear, 0.0);
        assert_eq!(v.angular, 1.5);
        let v = steer(0.0, 0.2, 2.0, 1.5, 0.8);
        assert_eq!((v.linear, v.angular), (0.2, 0.0));
    }
}
