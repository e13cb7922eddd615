//! Wall following's control law, written once for the behaviour that takes a robot
//! round furniture on its way (`sweep-behaviour`) and the coverage strategy that cleans
//! along walls (`sweep-coverage`): turn in place away from a wall ahead, steer on the
//! error of a side reading against a set level while the wall is seen, and arc toward
//! it when it is lost (an outside corner).
//!
//! What the two users sense (which sensors make the side reading, when a wall is met,
//! lost or given up) and the modes around the law are theirs; where their laws differ,
//! the difference is a field of [`WallLaw`] or an argument.

use crate::math::Real;
use crate::motion::VelocitySetPoint;
use crate::sensor::{SensorLayout, Side};
use serde::{Deserialize, Serialize};

/// The side a followed wall is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum WallSide {
    /// The wall on the robot's left (a Khepera's sensors 0 and 1); the robot goes
    /// clockwise round a room.
    Left,
    /// The wall on the robot's right (a Khepera's sensors 5 and 4), the usual choice of
    /// vacuum robots; the robot goes counter-clockwise round a room and clockwise round
    /// furniture.
    #[default]
    Right,
}

impl WallSide {
    /// The side of the robot the wall is on.
    #[must_use]
    pub const fn side(self) -> Side {
        match self {
            Self::Left => Side::Left,
            Self::Right => Side::Right,
        }
    }

    /// +1 for left, −1 for right: the sign of a turn toward the wall.
    #[must_use]
    pub const fn toward(self) -> Real {
        self.side().sign()
    }

    /// The side sensor and the diagonal one of `layout` on the wall's side.
    #[must_use]
    pub fn sensors(self, layout: &SensorLayout) -> (Option<usize>, Option<usize>) {
        let side = self.side();
        (layout.side_sensor(side), layout.diagonal(side))
    }

    /// The side sensor and the diagonal one of `layout` on the other side, away from the
    /// wall.
    #[must_use]
    pub fn far_sensors(self, layout: &SensorLayout) -> (Option<usize>, Option<usize>) {
        let side = self.side().opposite();
        (layout.side_sensor(side), layout.diagonal(side))
    }
}

/// The law that holds a side reading at a set level: a proportional-derivative steer
/// away from the wall when the reading is above the level and toward it when below,
/// with the limits each user needs as named fields.
///
/// # Examples
///
/// ```
/// use sweep_core::wall::{WallLaw, WallSide};
/// let law = WallLaw::proportional(200.0, 0.006, 1.5, 0.1);
/// // 100 counts too close to a wall on the right: turn left (away), at full speed.
/// let v = law.follow(WallSide::Right, 300.0, 0.0, true);
/// assert!((v.angular - 0.6).abs() < 1e-12 && v.linear == 0.1);
/// // A wall ahead: turn in place away from it.
/// assert_eq!(WallLaw::turn_away(WallSide::Right, 1.5).angular, 1.5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallLaw {
    /// The side reading to hold (counts above ambient).
    pub target: Real,
    /// Proportional gain (in rad/s per count of error).
    pub kp: Real,
    /// Derivative gain (in rad/s per count/s); 0 for a proportional law.
    pub kd: Real,
    /// The largest steering rate (in rad/s).
    pub max_turn_rate: Real,
    /// The speed along the wall (in m/s).
    pub speed: Real,
    /// Whether the speed falls linearly to 0 as the steering rate reaches
    /// `max_turn_rate` (`false`: the speed holds in turns).
    pub slow_in_turns: bool,
    /// A side reading above this stops the robot while it steers away (the body all
    /// but touching); `None`: never.
    pub touch_level: Option<Real>,
    /// The tightest arc toward the wall the steer may take (in meters): the side
    /// sensors do not see a corner beside the body, so a tight turn toward one ahead
    /// would cut it. `None`: no limit.
    pub min_toward_radius: Option<Real>,
}

impl WallLaw {
    /// A proportional law holding `target` counts with gain `kp`, steering at most
    /// `max_turn_rate` rad/s at a constant `speed` m/s, with no other limit.
    #[must_use]
    pub const fn proportional(target: Real, kp: Real, max_turn_rate: Real, speed: Real) -> Self {
        Self {
            target,
            kp,
            kd: 0.0,
            max_turn_rate,
            speed,
            slow_in_turns: false,
            touch_level: None,
            min_toward_radius: None,
        }
    }

    /// The set-point that follows a wall on `side` from a side reading `level` (counts
    /// above ambient) rising at `rate` counts/s; `toward_allowed` false forbids any
    /// turn toward the wall (it ends ahead: an outside corner is coming).
    #[must_use]
    pub fn follow(
        &self,
        side: WallSide,
        level: Real,
        rate: Real,
        toward_allowed: bool,
    ) -> VelocitySetPoint {
        let error = level - self.target;
        // Too close (error > 0) turns away from the wall (w > 0).
        let w = (self.kp * error + self.kd * rate).clamp(-self.max_turn_rate, self.max_turn_rate);
        let v = if self.touch_level.is_some_and(|touch| level > touch) {
            0.0
        } else if self.slow_in_turns {
            self.speed * (1.0 - w.abs() / self.max_turn_rate).max(0.0)
        } else {
            self.speed
        };
        let w = match self.min_toward_radius {
            Some(radius) => w.max(-v / radius),
            None => w,
        };
        let w = if toward_allowed { w } else { w.max(0.0) };
        VelocitySetPoint::new(v, -side.toward() * w)
    }

    /// Turning in place away from a wall on `side` at `rate` rad/s (a wall ahead, an
    /// inside corner).
    #[must_use]
    pub fn turn_away(side: WallSide, rate: Real) -> VelocitySetPoint {
        VelocitySetPoint::new(0.0, -side.toward() * rate)
    }

    /// An arc toward a lost wall on `side` (rounding an outside corner): `speed` m/s
    /// on a circle of `radius` meters, turning at most `max_rate` rad/s
    /// (`Real::INFINITY`: no cap).
    #[must_use]
    pub fn arc_toward(
        side: WallSide,
        speed: Real,
        radius: Real,
        max_rate: Real,
    ) -> VelocitySetPoint {
        VelocitySetPoint::new(speed, side.toward() * (speed / radius).min(max_rate))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limits_bound_the_steer() {
        let law = WallLaw {
            target: 600.0,
            kp: 0.004,
            kd: 0.0003,
            max_turn_rate: 2.0,
            speed: 0.08,
            slow_in_turns: true,
            touch_level: Some(900.0),
            min_toward_radius: Some(0.15),
        };
        // Far from the wall: toward it (right: clockwise), no tighter than 0.15 m.
        let v = law.follow(WallSide::Right, 200.0, 0.0, true);
        assert!(v.angular < 0.0 && (v.angular + v.linear / 0.15).abs() < 1e-12);
        // The wall ends ahead: no turn toward it.
        assert_eq!(law.follow(WallSide::Right, 200.0, 0.0, false).angular, 0.0);
        // Touching: stop and turn away at the largest rate.
        assert_eq!(
            law.follow(WallSide::Left, 1200.0, 0.0, true),
            VelocitySetPoint::new(0.0, -2.0)
        );
        // A reading rising fast steers away before the level is reached.
        assert!(law.follow(WallSide::Left, 590.0, 1000.0, true).angular < 0.0);
        let arc = WallLaw::arc_toward(WallSide::Left, 0.1, 0.05, 1.5);
        assert_eq!(arc, VelocitySetPoint::new(0.1, 1.5));
    }
}
