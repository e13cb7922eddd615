//! Small motion primitives the strategies share: turning in place by an angle and
//! driving straight for a distance, both measured on odometry.

use sweep_core::math::wrap_angle;
use sweep_core::{Pose, Real, VelocitySetPoint};

/// Which way to turn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Side {
    /// Counter-clockwise (positive ω).
    Left,
    /// Clockwise (negative ω).
    Right,
}

impl Side {
    pub(crate) fn sign(self) -> Real {
        match self {
            Self::Left => 1.0,
            Self::Right => -1.0,
        }
    }
}

/// Chooses the side away from the obstacle: compares the left sensors' readings with
/// the right ones (indices `left` and `right`) and turns away from the larger sum;
/// ties turn right.
pub(crate) fn away_from_obstacle(proximity: &[u16], left: &[usize], right: &[usize]) -> Side {
    let sum = |idx: &[usize]| -> u32 {
        idx.iter()
            .filter_map(|&i| proximity.get(i))
            .map(|&v| u32::from(v))
            .sum()
    };
    if sum(left) > sum(right) {
        Side::Right
    } else {
        Side::Left
    }
}

/// Turning in place through `angle` radians, tracked on odometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Turn {
    side: Side,
    remaining: Real,
    last_heading: Real,
    elapsed: Real,
    budget: Real,
}

impl Turn {
    /// A turn of `angle` (≥ 0) radians to `side` at `rate` rad/s from `pose`; it gives up
    /// after twice the time it should take (a robot held fast by something).
    pub(crate) fn new(side: Side, angle: Real, rate: Real, pose: &Pose) -> Self {
        Self {
            side,
            remaining: angle.max(0.0),
            last_heading: pose.theta,
            elapsed: 0.0,
            budget: 2.0 * angle.max(0.0) / rate + 0.5,
        }
    }

    /// The set-point for this tick, or `None` when the turn is done.
    pub(crate) fn step(&mut self, pose: &Pose, rate: Real, dt: Real) -> Option<VelocitySetPoint> {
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

/// Driving straight for `distance` meters, tracked on odometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Drive {
    start: Pose,
    distance: Real,
    elapsed: Real,
    budget: Real,
}

impl Drive {
    pub(crate) fn new(distance: Real, speed: Real, pose: &Pose) -> Self {
        Self {
            start: *pose,
            distance,
            elapsed: 0.0,
            budget: 2.0 * distance / speed + 0.5,
        }
    }

    pub(crate) fn step(&mut self, pose: &Pose, speed: Real, dt: Real) -> Option<VelocitySetPoint> {
        let done = ((pose.x - self.start.x).powi(2) + (pose.y - self.start.y).powi(2)).sqrt();
        self.elapsed += dt;
        if done >= self.distance || self.elapsed > self.budget {
            return None;
        }
        Some(VelocitySetPoint::new(speed, 0.0))
    }
}

/// Each sensor's ambient level, learnt as the smallest reading it has given: real IR
/// sensors read 20–150 counts with nothing in sight, different for every unit, so
/// thresholds are counted above this level rather than from zero.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Baseline {
    ambient: Vec<u16>,
}

impl Baseline {
    /// Learns from `proximity` and returns each reading above the ambient level.
    pub(crate) fn update(&mut self, proximity: &[u16]) {
        if self.ambient.len() != proximity.len() {
            self.ambient = proximity.to_vec();
        }
        for (a, &v) in self.ambient.iter_mut().zip(proximity) {
            *a = (*a).min(v);
        }
    }

    /// Whether any of `sensors` reads more than `margin` above its ambient level.
    pub(crate) fn sees(&self, proximity: &[u16], sensors: &[usize], margin: u16) -> bool {
        sensors
            .iter()
            .any(|&i| match (proximity.get(i), self.ambient.get(i)) {
                (Some(&v), Some(&a)) => v.saturating_sub(a) > margin,
                _ => false,
            })
    }

    pub(crate) fn clear(&mut self) {
        self.ambient.clear();
    }
}

impl Side {
    /// The other side.
    pub(crate) fn opposite(self) -> Self {
        match self {
            Self::Left => Self::Right,
            Self::Right => Self::Left,
        }
    }
}

impl Baseline {
    /// The reading of sensor `i` above its ambient level (0 for a missing sensor).
    pub(crate) fn above(&self, proximity: &[u16], i: usize) -> u16 {
        match (proximity.get(i), self.ambient.get(i)) {
            (Some(&v), Some(&a)) => v.saturating_sub(a),
            _ => 0,
        }
    }

    /// The largest reading above ambient among `sensors`.
    pub(crate) fn max_above(&self, proximity: &[u16], sensors: &[usize]) -> u16 {
        sensors
            .iter()
            .map(|&i| self.above(proximity, i))
            .max()
            .unwrap_or(0)
    }

    /// The ambient levels learnt so far (one per sensor; empty before the first tick).
    pub(crate) fn ambient(&self) -> &[u16] {
        &self.ambient
    }
}

/// Turning in place to an absolute odometry heading (in radians), the short way round;
/// it gives up after twice the time it should take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TurnTo {
    heading: Real,
    elapsed: Real,
    budget: Real,
}

impl TurnTo {
    /// A turn from `pose` to `heading` at `rate` rad/s.
    pub(crate) fn new(heading: Real, rate: Real, pose: &Pose) -> Self {
        let angle = wrap_angle(heading - pose.theta).abs();
        Self {
            heading,
            elapsed: 0.0,
            budget: 2.0 * angle / rate + 0.5,
        }
    }

    /// The set-point for this tick, or `None` when the heading is reached.
    pub(crate) fn step(&mut self, pose: &Pose, rate: Real, dt: Real) -> Option<VelocitySetPoint> {
        let error = wrap_angle(self.heading - pose.theta);
        self.elapsed += dt;
        if error.abs() <= 0.5 * rate * dt || self.elapsed > self.budget {
            return None;
        }
        let w = rate.min(error.abs() / dt.max(1e-9));
        Some(VelocitySetPoint::new(0.0, w.copysign(error)))
    }
}
