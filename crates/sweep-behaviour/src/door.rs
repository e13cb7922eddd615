//! Priority 3: traverse a door.

use crate::error::Error;
use crate::motion::{bearing_to, steer};
use crate::sensing::clearance_factor;
use rand_core::RngCore;
use serde::{Deserialize, Serialize};
use sweep_core::sensor::Ambient;
use sweep_core::{Behaviour, BehaviourPercept, Goal, Real, Vector2, VelocitySetPoint};

/// The parameters of [`DoorTraversal`]; `docs/behaviour.md` explains the defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DoorTraversalParams {
    /// Crossing speed as a fraction of the top speed. Default 0.6: doors are narrow.
    pub cruise_fraction: Real,
    /// The robot starts across once its centre is this fraction of the free half-width
    /// (door radius − body radius) from the door's axis. Default 0.5.
    pub lateral_fraction: Real,
    /// The pursuit point runs this many body radii ahead along the axis. Default 1.5.
    pub lookahead_radii: Real,
    /// Heading gain (rad/s per radian of error). Default 2.
    pub heading_gain: Real,
    /// Largest turning rate (in rad/s). Default 1.5.
    pub turn_rate: Real,
    /// Turn in place when the heading error exceeds this (in radians). Default 0.6.
    pub turn_in_place: Real,
    /// Slow down from this front level (counts above ambient). Default 100.
    pub slow_level: u16,
    /// Hold still, facing the door, from this front level: something stands across the
    /// opening (a closed leaf, a person), and the executor judges whether it stays.
    /// Default 250 (about 35 mm from a white surface on the K-Team calibration).
    pub stop_level: u16,
    /// The cap on a sensor's learnt ambient level (counts). Default 160.
    pub ambient_cap: u16,
}

impl Default for DoorTraversalParams {
    fn default() -> Self {
        Self {
            cruise_fraction: 0.6,
            lateral_fraction: 0.5,
            lookahead_radii: 1.5,
            heading_gain: 2.0,
            turn_rate: 1.5,
            turn_in_place: 0.6,
            slow_level: 100,
            stop_level: 250,
            ambient_cap: 160,
        }
    }
}

impl DoorTraversalParams {
    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        sweep_core::check_fields!(self;
            fraction: cruise_fraction, lateral_fraction;
            positive: lookahead_radii, heading_gain, turn_rate, turn_in_place;
            above(slow_level): stop_level;
        );
        Ok(())
    }
}

/// Traverse a door ([`Goal::PassDoor`]): reach the door's axis on the near side (at the
/// approach point if the robot is off the axis), align with it, and pursue a point
/// running ahead along the axis through the door's circle to the far point, slowing for
/// what the front sensors see and holding still, facing the opening, when something
/// stands across it. Silent for other goals.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_behaviour::DoorTraversal;
/// use sweep_core::{Behaviour, BehaviourPercept, Circle, Goal, Point2, Pose, VelocitySetPoint};
/// let goal = Goal::PassDoor {
///     door: Circle::new(Point2::new(0.0, 0.0), 0.45).unwrap(),
///     from: Point2::new(0.0, -0.25), to: Point2::new(0.0, 0.8), tolerance: 0.17,
/// };
/// let mut door = DoorTraversal::default();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// # let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
/// let p = BehaviourPercept {
///     proximity: &[0; 8], layout: &layout, pose: Pose::new(0.0, -0.25, std::f64::consts::FRAC_PI_2), bumped: false,
///     bump_bearing: None, time: 0.0, dt: 0.02, goal: &goal, radius: 0.17, max_speed: 0.3,
///     last_command: VelocitySetPoint::STOP,
/// };
/// let v = door.opinion(&p, &mut rng).unwrap();
/// assert!(v.linear > 0.1 && v.angular.abs() < 1e-9); // on the axis, facing it: straight through
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DoorTraversal {
    params: DoorTraversalParams,
    ambient: Ambient,
    crossing: bool,
}

validated_constructors!(DoorTraversal, DoorTraversalParams);

impl DoorTraversal {
    fn with(params: DoorTraversalParams) -> Self {
        Self {
            ambient: Ambient::new(params.ambient_cap),
            params,
            crossing: false,
        }
    }

    /// Whether the robot is on its way through (on the axis), rather than still
    /// getting onto it.
    #[must_use]
    pub fn is_crossing(&self) -> bool {
        self.crossing
    }
}

impl Behaviour for DoorTraversal {
    fn name(&self) -> &'static str {
        "traverse door"
    }

    fn reset(&mut self) {
        self.crossing = false;
    }

    fn opinion(
        &mut self,
        percept: &BehaviourPercept<'_>,
        _rng: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint> {
        let Goal::PassDoor {
            door,
            from,
            to,
            tolerance,
        } = percept.goal
        else {
            return None;
        };
        if !percept.is_valid() {
            return Some(VelocitySetPoint::STOP);
        }
        self.ambient.update(percept.proximity);
        let p = &self.params;
        let r = percept.radius;
        let axis = to - from;
        let length = axis.norm();
        if length <= 0.0 || !length.is_finite() {
            return Some(VelocitySetPoint::STOP);
        }
        let n = axis / length;
        let side = Vector2::new(-n.y, n.x);
        let rel = percept.pose.position() - door.centre;
        let (s, lateral) = (rel.dot(&n), rel.dot(&side));
        let s_to = (to - door.centre).dot(&n);
        if s >= s_to - tolerance && (percept.pose.position() - to).norm() <= *tolerance {
            return Some(VelocitySetPoint::STOP);
        }
        let free = (door.radius - r).max(0.25 * door.radius);
        let lateral_ok = p.lateral_fraction * free;
        if self.crossing {
            if s < 0.0 && lateral.abs() > 2.0 * lateral_ok {
                self.crossing = false;
            }
        } else if lateral.abs() <= lateral_ok || s >= 0.0 {
            self.crossing = true;
        }
        let target = if self.crossing {
            door.centre + n * (s + p.lookahead_radii * r).min(s_to)
        } else {
            *from
        };
        let bearing = bearing_to(&percept.pose, &target);
        let front = self
            .ambient
            .max_level(percept.proximity, percept.layout.front());
        let cruise = p.cruise_fraction * percept.max_speed;
        // Slow down over the last two radii to the far point.
        let remaining = (to - percept.pose.position()).norm();
        let near = (remaining / (2.0 * r)).clamp(0.25, 1.0);
        let speed = if front >= p.stop_level {
            0.0
        } else {
            cruise * near * clearance_factor(front, p.slow_level, p.stop_level, 0.2)
        };
        Some(steer(
            bearing,
            speed,
            p.heading_gain,
            p.turn_rate,
            p.turn_in_place,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use sweep_core::{Circle, Point2, Pose};

    fn goal() -> Goal {
        Goal::PassDoor {
            door: Circle::new(Point2::new(0.0, 0.0), 0.45).unwrap(),
            from: Point2::new(0.0, -0.25),
            to: Point2::new(0.0, 0.8),
            tolerance: 0.17,
        }
    }

    fn percept<'a>(goal: &'a Goal, pose: Pose, proximity: &'a [u16]) -> BehaviourPercept<'a> {
        crate::sensing::test_percept(goal, pose, proximity, 0.0)
    }

    #[test]
    fn off_axis_it_heads_for_the_approach_point_first() {
        let g = goal();
        let mut d = DoorTraversal::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        // 0.3 m to the right of the axis, facing the wall.
        let v = d
            .opinion(
                &percept(
                    &g,
                    Pose::new(0.3, -0.3, std::f64::consts::FRAC_PI_2),
                    &[0; 8],
                ),
                &mut rng,
            )
            .unwrap();
        assert!(!d.is_crossing());
        assert!(v.angular > 0.0, "turns left toward the approach point");
    }

    #[test]
    fn holds_still_when_something_stands_across_the_opening() {
        let g = goal();
        let mut d = DoorTraversal::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let blocked = [0, 0, 600, 600, 0, 0, 0, 0];
        let v = d
            .opinion(
                &percept(
                    &g,
                    Pose::new(0.0, -0.22, std::f64::consts::FRAC_PI_2),
                    &blocked,
                ),
                &mut rng,
            )
            .unwrap();
        assert_eq!(v.linear, 0.0);
    }

    #[test]
    fn silent_for_other_goals() {
        let mut d = DoorTraversal::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        assert_eq!(
            d.opinion(&percept(&Goal::Stop, Pose::default(), &[0; 8]), &mut rng),
            None
        );
    }
}
