//! Priority 5: follow a wall.

use crate::error::Error;
use crate::motion::bearing_to;
use rand_core::RngCore;
use serde::{Deserialize, Serialize};
use sweep_core::sensor::Ambient;
use sweep_core::wall::WallLaw;
pub use sweep_core::wall::WallSide;
use sweep_core::{Behaviour, BehaviourPercept, Goal, Real, VelocitySetPoint};

/// The parameters of [`WallFollow`]; `docs/behaviour.md` explains the defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WallFollowParams {
    /// Speed along the wall as a fraction of the top speed. Default 0.5.
    pub cruise_fraction: Real,
    /// Engage when a front or side sensor reads this much above ambient (counts).
    /// Default 150.
    pub engage_level: u16,
    /// The side level to hold (counts above ambient). Default 200 (about 35 mm from a
    /// white wall).
    pub follow_level: u16,
    /// Turn away in place when the front reads this. Default 250.
    pub front_level: u16,
    /// Steering gain (rad/s per count of side-level error). Default 0.006.
    pub gain: Real,
    /// Largest turning rate (in rad/s). Default 1.5.
    pub turn_rate: Real,
    /// After losing the wall, arc toward it for this many body radii (to round a
    /// corner), then give up. Default 4.
    pub lost_radii: Real,
    /// The cap on a sensor's learnt ambient level (counts). Default 160.
    pub ambient_cap: u16,
}

impl Default for WallFollowParams {
    fn default() -> Self {
        Self {
            cruise_fraction: 0.5,
            engage_level: 150,
            follow_level: 200,
            front_level: 250,
            gain: 0.006,
            turn_rate: 1.5,
            lost_radii: 4.0,
            ambient_cap: 160,
        }
    }
}

impl WallFollowParams {
    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        sweep_core::check_fields!(self;
            fraction: cruise_fraction;
            positive: gain, turn_rate;
            non_negative: lost_radii;
        );
        Ok(())
    }
}

/// Follow a wall, so that a robot gets around furniture the planner does not know (the
/// bug algorithms' boundary following): when an obstacle is met, keep it on the side
/// away from the goal and hold a set side reading, turning away in place at a wall ahead
/// and arcing toward a lost wall to round its corner. It runs under go-to-point, which
/// takes back over when the way to the goal is free again and closer. Active for
/// [`Goal::Reach`] and [`Goal::ReachRegion`] only.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_behaviour::{WallFollow, WallSide};
/// use sweep_core::{Behaviour, BehaviourPercept, Goal, Point2, Pose, VelocitySetPoint};
/// let goal = Goal::Reach { waypoints: vec![Point2::new(3.0, 0.5)], tolerance: 0.1 };
/// let mut wall = WallFollow::default();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// # let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
/// let p = BehaviourPercept {
///     proximity: &[0, 0, 500, 500, 0, 0, 0, 0], layout: &layout, pose: Pose::default(), bumped: false,
///     bump_bearing: None, time: 0.0, dt: 0.02, goal: &goal, radius: 0.17, max_speed: 0.3,
///     last_command: VelocitySetPoint::STOP,
/// };
/// let v = wall.opinion(&p, &mut rng).unwrap();
/// assert_eq!(wall.side(), Some(WallSide::Right)); // the goal is to the left: wall on the right
/// assert!(v.angular > 0.0 && v.linear == 0.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct WallFollow {
    params: WallFollowParams,
    ambient: Ambient,
    side: Option<WallSide>,
    lost_for: Real,
    last: Option<sweep_core::Point2>,
}

validated_constructors!(WallFollow, WallFollowParams);

impl WallFollow {
    fn with(params: WallFollowParams) -> Self {
        Self {
            ambient: Ambient::new(params.ambient_cap),
            params,
            side: None,
            lost_for: 0.0,
            last: None,
        }
    }

    /// The side of the wall being followed, `None` when not following.
    #[must_use]
    pub fn side(&self) -> Option<WallSide> {
        self.side
    }
}

impl Behaviour for WallFollow {
    fn name(&self) -> &'static str {
        "follow wall"
    }

    fn reset(&mut self) {
        self.side = None;
        self.lost_for = 0.0;
        self.last = None;
    }

    fn opinion(
        &mut self,
        percept: &BehaviourPercept<'_>,
        _rng: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint> {
        if !matches!(percept.goal, Goal::Reach { .. } | Goal::ReachRegion { .. }) {
            return None;
        }
        if !percept.is_valid() {
            return Some(VelocitySetPoint::STOP);
        }
        self.ambient.update(percept.proximity);
        let p = &self.params;
        let l = percept.layout;
        let front = self.ambient.max_level(percept.proximity, l.front());
        let left = self.ambient.max_level(percept.proximity, l.left());
        let right = self.ambient.max_level(percept.proximity, l.right());
        let here = percept.pose.position();
        let moved = self.last.map_or(0.0, |q| (here - q).norm());
        self.last = Some(here);
        if self.side.is_none() {
            if front >= p.engage_level {
                // Keep the obstacle on the side away from the goal.
                let goal_left = percept
                    .goal
                    .final_point()
                    .is_some_and(|g| bearing_to(&percept.pose, &g) > 0.0);
                self.side = Some(if goal_left {
                    WallSide::Right
                } else {
                    WallSide::Left
                });
            } else if left >= p.engage_level || right >= p.engage_level {
                self.side = Some(if left >= right {
                    WallSide::Left
                } else {
                    WallSide::Right
                });
            } else {
                return None;
            }
            self.lost_for = 0.0;
        }
        let side = self.side?;
        let cruise = p.cruise_fraction * percept.max_speed;
        if front >= p.front_level {
            return Some(WallLaw::turn_away(side, p.turn_rate));
        }
        let level = match side {
            WallSide::Left => left,
            WallSide::Right => right,
        };
        if level >= p.engage_level / 2 || front >= p.engage_level {
            self.lost_for = 0.0;
            // Too close (level above the set one): turn away; too far: turn toward.
            // A proportional law at cruise speed on the nearer of side and front.
            let law =
                WallLaw::proportional(Real::from(p.follow_level), p.gain, p.turn_rate, cruise);
            return Some(law.follow(side, Real::from(level.max(front)), 0.0, true));
        }
        self.lost_for += moved;
        if self.lost_for > p.lost_radii * percept.radius {
            self.side = None;
            return None;
        }
        // Round the corner: an arc of about 1.5 body radii toward the lost wall.
        Some(WallLaw::arc_toward(
            side,
            0.6 * cruise,
            1.5 * percept.radius,
            p.turn_rate,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use sweep_core::{Point2, Pose};

    fn percept<'a>(goal: &'a Goal, pose: Pose, proximity: &'a [u16]) -> BehaviourPercept<'a> {
        crate::sensing::test_percept(goal, pose, proximity, 0.0)
    }

    /// A goal 5 m ahead and a wall follower that has learnt a zero ambient level.
    fn follower() -> (Goal, WallFollow, rand_chacha::ChaCha8Rng) {
        let goal = Goal::Reach {
            waypoints: vec![Point2::new(5.0, 0.0)],
            tolerance: 0.1,
        };
        let mut w = WallFollow::default();
        w.ambient.update(&[0; 8]);
        (goal, w, rand_chacha::ChaCha8Rng::seed_from_u64(1))
    }

    #[test]
    fn holds_the_side_reading() {
        let (goal, mut w, mut rng) = follower();
        // Wall on the right, too close: turn left (away).
        let close = [0, 0, 0, 0, 300, 400, 0, 0];
        let v = w
            .opinion(&percept(&goal, Pose::default(), &close), &mut rng)
            .unwrap();
        assert_eq!(w.side(), Some(WallSide::Right));
        assert!(v.angular > 0.0 && v.linear > 0.0);
        // Too far (but seen): turn right (toward).
        let far = [0, 0, 0, 0, 80, 100, 0, 0];
        let v = w
            .opinion(&percept(&goal, Pose::default(), &far), &mut rng)
            .unwrap();
        assert!(v.angular < 0.0);
    }

    #[test]
    fn gives_up_a_lost_wall_after_a_while() {
        let (goal, mut w, mut rng) = follower();
        let _ = w.opinion(
            &percept(&goal, Pose::default(), &[0, 0, 0, 0, 300, 300, 0, 0]),
            &mut rng,
        );
        let mut x = 0.0;
        let mut silent = false;
        for _ in 0..200 {
            x += 0.01;
            if w.opinion(&percept(&goal, Pose::new(x, 0.0, 0.0), &[0; 8]), &mut rng)
                .is_none()
            {
                silent = true;
                break;
            }
        }
        assert!(silent && x > 4.0 * 0.17 && x < 4.0 * 0.17 + 0.05);
        assert_eq!(
            w.opinion(&percept(&Goal::Stop, Pose::default(), &[0; 8]), &mut rng),
            None
        );
    }
}
