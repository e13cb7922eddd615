//! Priority 4: go to a point.

use crate::error::{Error, check};
use crate::motion::{bearing_to, steer};
use crate::sensing::clearance_factor;
use rand_core::RngCore;
use serde::{Deserialize, Serialize};
use sweep_core::sensor::Ambient;
use sweep_core::{Behaviour, BehaviourPercept, Goal, Point2, Real, VelocitySetPoint};

/// The parameters of [`GoToPoint`]; `docs/behaviour.md` explains the defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GoToPointParams {
    /// Cruise speed as a fraction of the top speed. Default 0.8.
    pub cruise_fraction: Real,
    /// An intermediate waypoint counts as passed within this many body radii. Default 2.
    pub waypoint_radii: Real,
    /// Heading gain (rad/s per radian of error). Default 2.
    pub heading_gain: Real,
    /// Largest turning rate (in rad/s). Default 1.5.
    pub turn_rate: Real,
    /// Turn in place when the heading error exceeds this (in radians). Default 0.8.
    pub turn_in_place: Real,
    /// Slow down over the last this many body radii to the goal. Default 3.
    pub slow_radii: Real,
    /// Slow down from this level (counts above ambient) of the sensors toward the goal.
    /// Default 100.
    pub slow_level: u16,
    /// The way to the goal is blocked at this level: the behaviour falls silent and
    /// leaves the obstacle to the wall follower (bug-style). Default 250.
    pub block_level: u16,
    /// Sensors within this angle (in radians) of the goal direction judge whether the
    /// way is free. Default 1.0 (57°).
    pub cone: Real,
    /// The way counts as free again below this level. Default 120.
    pub free_level: u16,
    /// Back from the wall only once this many body radii closer to the goal than where
    /// the wall was met (the bug algorithms' leave rule). Default 0.5.
    pub leave_radii: Real,
    /// Give the wall up after this long in any case (in seconds) and head straight for the
    /// goal again. Default 30.
    pub max_follow_time: Real,
    /// The cap on a sensor's learnt ambient level (counts). Default 160.
    pub ambient_cap: u16,
}

impl Default for GoToPointParams {
    fn default() -> Self {
        Self {
            cruise_fraction: 0.8,
            waypoint_radii: 2.0,
            heading_gain: 2.0,
            turn_rate: 1.5,
            turn_in_place: 0.8,
            slow_radii: 3.0,
            slow_level: 100,
            block_level: 250,
            cone: 1.0,
            free_level: 120,
            leave_radii: 0.5,
            max_follow_time: 30.0,
            ambient_cap: 160,
        }
    }
}

impl GoToPointParams {
    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        sweep_core::check_fields!(self;
            positive: waypoint_radii, heading_gain, turn_rate, turn_in_place, slow_radii, cone,
                max_follow_time;
            non_negative: leave_radii;
            fraction: cruise_fraction;
        );
        Ok(check(
            "block_level",
            f64::from(self.block_level),
            self.block_level > self.slow_level && self.block_level > self.free_level,
            "must be above slow_level and free_level",
        )?)
    }
}

/// Go to a point ([`Goal::Reach`], [`Goal::ReachRegion`]): follow the waypoints on the
/// pose estimate, heading-proportional steering, slowing near the goal and for what the
/// sensors toward it see. When the way to the goal is blocked it falls silent (the wall
/// follower below it takes over) until the way is free again and the robot is closer to
/// the goal than where it met the obstacle. Silent for other goals.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_behaviour::GoToPoint;
/// use sweep_core::{Behaviour, BehaviourPercept, Goal, Point2, Pose, VelocitySetPoint};
/// let goal = Goal::Reach { waypoints: vec![Point2::new(0.0, 2.0)], tolerance: 0.1 };
/// let mut go = GoToPoint::default();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// # let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
/// let p = BehaviourPercept {
///     proximity: &[0; 8], layout: &layout, pose: Pose::default(), bumped: false, bump_bearing: None,
///     time: 0.0, dt: 0.02, goal: &goal, radius: 0.17, max_speed: 0.3,
///     last_command: VelocitySetPoint::STOP,
/// };
/// let v = go.opinion(&p, &mut rng).unwrap();
/// assert_eq!(v.linear, 0.0); // the goal is 90° to the left: turn in place first
/// assert!(v.angular > 0.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GoToPoint {
    params: GoToPointParams,
    ambient: Ambient,
    next: usize,
    blocked: Option<(Real, Real)>,
}

validated_constructors!(GoToPoint, GoToPointParams);

impl GoToPoint {
    fn with(params: GoToPointParams) -> Self {
        Self {
            ambient: Ambient::new(params.ambient_cap),
            params,
            next: 0,
            blocked: None,
        }
    }

    /// Whether it has given way to the wall follower (the way to the goal is blocked).
    #[must_use]
    pub fn is_blocked(&self) -> bool {
        self.blocked.is_some()
    }

    /// The index of the waypoint it is heading for.
    #[must_use]
    pub fn next_waypoint(&self) -> usize {
        self.next
    }
}

impl Behaviour for GoToPoint {
    fn name(&self) -> &'static str {
        "go to point"
    }

    fn reset(&mut self) {
        self.next = 0;
        self.blocked = None;
    }

    fn opinion(
        &mut self,
        percept: &BehaviourPercept<'_>,
        _rng: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint> {
        let waypoints: &[Point2] = match percept.goal {
            Goal::Reach { waypoints, .. } | Goal::ReachRegion { waypoints, .. } => waypoints,
            _ => return None,
        };
        if waypoints.is_empty() {
            return None;
        }
        if !percept.is_valid() {
            return Some(VelocitySetPoint::STOP);
        }
        self.ambient.update(percept.proximity);
        let p = &self.params;
        let r = percept.radius;
        let here = percept.pose.position();
        let last = waypoints.len() - 1;
        self.next = self.next.min(last);
        while self.next < last && (waypoints[self.next] - here).norm() <= p.waypoint_radii * r {
            self.next += 1;
        }
        let target = waypoints[self.next];
        let distance = (target - here).norm();
        let bearing = bearing_to(&percept.pose, &target);
        let toward = self
            .ambient
            .level_toward(percept.proximity, percept.layout, bearing, p.cone);
        if let Some((met_at, since)) = self.blocked {
            let free = toward < p.free_level;
            let closer = distance < met_at - p.leave_radii * r;
            let expired = percept.time - since > p.max_follow_time;
            if (free && closer) || expired {
                self.blocked = None;
            } else {
                return None;
            }
        }
        if toward >= p.block_level && bearing.abs() < std::f64::consts::FRAC_PI_2 {
            self.blocked = Some((distance, percept.time));
            return None;
        }
        let cruise = p.cruise_fraction * percept.max_speed;
        let near = if self.next == last {
            (distance / (p.slow_radii * r)).clamp(0.15, 1.0)
        } else {
            1.0
        };
        let speed = cruise * near * clearance_factor(toward, p.slow_level, p.block_level, 0.25);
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
    use sweep_core::Pose;

    fn percept<'a>(
        goal: &'a Goal,
        pose: Pose,
        proximity: &'a [u16],
        time: Real,
    ) -> BehaviourPercept<'a> {
        crate::sensing::test_percept(goal, pose, proximity, time)
    }

    #[test]
    fn passes_waypoints_in_order_and_slows_near_the_goal() {
        let goal = Goal::Reach {
            waypoints: vec![Point2::new(1.0, 0.0), Point2::new(1.0, 1.0)],
            tolerance: 0.1,
        };
        let mut g = GoToPoint::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let far = g
            .opinion(&percept(&goal, Pose::default(), &[0; 8], 0.0), &mut rng)
            .unwrap();
        assert_eq!(g.next_waypoint(), 0);
        assert!((far.linear - 0.24).abs() < 1e-12);
        // Within 2 radii of the first waypoint: on to the second.
        let pose = Pose::new(0.8, 0.0, std::f64::consts::FRAC_PI_2);
        let _ = g.opinion(&percept(&goal, pose, &[0; 8], 0.1), &mut rng);
        assert_eq!(g.next_waypoint(), 1);
        let close = Pose::new(1.0, 0.9, std::f64::consts::FRAC_PI_2);
        let v = g
            .opinion(&percept(&goal, close, &[0; 8], 0.2), &mut rng)
            .unwrap();
        assert!(
            v.linear < 0.1 * far.linear + 0.05,
            "slow near the goal: {v:?}"
        );
    }

    #[test]
    fn gives_way_when_blocked_and_comes_back_when_free_and_closer() {
        let goal = Goal::Reach {
            waypoints: vec![Point2::new(3.0, 0.0)],
            tolerance: 0.1,
        };
        let mut g = GoToPoint::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let wall = [0, 0, 500, 500, 0, 0, 0, 0];
        assert_eq!(
            g.opinion(&percept(&goal, Pose::default(), &wall, 0.0), &mut rng),
            None
        );
        assert!(g.is_blocked());
        // Free but no closer: still silent.
        let side = Pose::new(0.0, 0.5, 0.0);
        assert_eq!(
            g.opinion(&percept(&goal, side, &[0; 8], 1.0), &mut rng),
            None
        );
        // Free and closer: back.
        let past = Pose::new(1.5, 0.5, 0.0);
        assert!(
            g.opinion(&percept(&goal, past, &[0; 8], 2.0), &mut rng)
                .is_some()
        );
        assert!(!g.is_blocked());
    }
}
