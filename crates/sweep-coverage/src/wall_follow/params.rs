//! The wall follower's parameters and the side it keeps the wall on.

use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_4, PI};
use sweep_core::Real;
use sweep_core::wall::WallLaw;
pub use sweep_core::wall::WallSide;

/// The parameters of [`WallFollow`](super::WallFollow); `docs/coverage.md` justifies the defaults.
///
/// Readings are counts above each sensor's learnt ambient level. The *side reading* is
/// the sum of the side sensor and the diagonal one on the wall's side (5 + 4 for a
/// right-hand wall, 0 + 1 for a left-hand one): the diagonal sensor makes it rise as
/// soon as the robot points toward the wall, which damps the controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallFollowParams {
    /// Forward speed (in m/s). Default 0.08.
    pub speed: Real,
    /// The side the wall is kept on. Default right.
    pub side: WallSide,
    /// While looking for a wall, a reading of a front, left or right sensor (a Khepera's
    /// 0–5) above this is a wall found (counts). Default 250, about 30 mm, as the random
    /// walk's threshold.
    pub find_threshold: u16,
    /// While following, a reading of a front sensor (a Khepera's 2, 3) above this is an
    /// inside corner: turn in place away from the wall (counts). Default 400: about 15 mm
    /// between the body and the wall ahead.
    pub front_threshold: u16,
    /// The turn in place at an inside corner ends when both front sensors (a Khepera's 2,
    /// 3), and the diagonal sensor on the other side (1 for a right-hand wall), read less
    /// than this (counts). Default 150: the wall ahead is 30 mm or more away.
    pub front_clear: u16,
    /// While following, a reading of a sensor on the side away from the wall (0 or 1
    /// for a right-hand wall) above this means the way between the wall and something
    /// on the other side is too narrow: it is taken as an inside corner, the robot turns
    /// away from the wall until the other thing is behind it and follows that instead
    /// (counts). Default 400, about 15 mm from the body as `front_threshold`: a gap
    /// under about 95 mm (the 70 mm body, the 10 mm kept from the wall and 15 mm) is
    /// not squeezed into; before, the robot pushed into gaps narrower than its body and
    /// stayed wedged there.
    pub narrow_threshold: u16,
    /// On an offset lap, a reading of the side sensor on the wall's side (5 for a
    /// right-hand wall) above this is a wall beside the body, met like a wall ahead
    /// (counts); on the other side `narrow_threshold` does it, and on a breakout's straight
    /// drive any front, left or right sensor above `front_threshold`. Default 700: about 5
    /// mm (713 counts beside a white wall); the lap's own wall, 10 mm away as an offset lap
    /// starts, reads 441. Without these an offset lap pursued on drifted odometry ran its
    /// flank along a wall into the next corner.
    pub side_touch_threshold: u16,
    /// The side reading kept by the controller (counts). Default 620: the robot
    /// parallel to a white wall 10 mm from its body (side 441 + diagonal 178 counts).
    pub target: u16,
    /// Proportional gain (in rad/s per count). Default 0.004: 200 counts off (about 10°
    /// toward the wall) turns at 0.8 rad/s.
    pub kp: Real,
    /// Derivative gain (in rad/s per count/s). Default 0.0003.
    pub kd: Real,
    /// Time constant of the low-pass filter on the side reading before the derivative
    /// (in seconds). Default 0.03: three ticks, against the 10-count sensor noise.
    pub filter_time: Real,
    /// The largest turning rate the controller commands (in rad/s); the forward speed
    /// falls linearly to 0 as the command reaches it, and is 0 while the side reading
    /// is above 1.5 × `target` (the body all but touching). Default 2: a wall 5 mm away
    /// (side reading ≈ 950) all but stops the robot while it turns away.
    pub max_turn_rate: Real,
    /// While following, a reading of the diagonal sensor on the wall's side (4 for a
    /// right-hand wall) above this is a corner of furniture ahead beside the body: the
    /// robot turns in place away from the wall until the diagonal reads less, then
    /// follows on (counts). Default 330: beside a parallel white wall it reads 178 at
    /// 10 mm and 238 at 5 mm; running along a face ahead with the body 1 mm off its line
    /// it reads about 320, so a corner the body would graze is turned from before the
    /// side sensor, which cannot see beside the body, loses it. 400 let the wall
    /// follower graze block corners about four times as often among the five Table 2
    /// blocks (13 steps against 3 in 40 runs); 280 gave the boustrophedon's corner
    /// search more (47 steps against 20 in 40 one-block runs).
    pub corner_threshold: u16,
    /// While following, a reading of the diagonal sensor on the wall's side below this
    /// means the wall ends ahead (an outside corner): the controller does not turn
    /// toward the wall until the wall is lost and the corner manoeuvre takes over
    /// (counts). Default 60: beside a parallel wall the diagonal reads 178 at 10 mm and
    /// 79 at 30 mm. The side sensor looks 69° right of ahead and cannot see the body's
    /// flank behind it; turning toward a corner passing there cut it (most of the
    /// contacts round furniture before this rule).
    pub wall_end_threshold: u16,
    /// The controller never turns toward the wall on an arc tighter than this (in
    /// meters): the side sensors do not see a corner beside the body, so a tight turn
    /// toward a corner ahead would cut it. Default 0.15.
    pub min_follow_radius: Real,
    /// A side reading below this means the wall is lost: an outside corner (counts).
    /// Default 150: the wall is 40 mm or more from the body.
    pub lost_threshold: u16,
    /// After losing the wall, drive straight this far before arcing toward it (in
    /// meters), so that the body clears the corner. Default 0.02.
    pub corner_advance: Real,
    /// Radius of the arc toward the lost wall (in meters). Default 0.05: the body's
    /// centre goes round the corner 15 mm outside the body's radius.
    pub corner_radius: Real,
    /// Turning this much along the arc without meeting the wall again ends the search:
    /// straight on to find another wall (in radians). Default 3π/2: more than any
    /// corner needs, less than a circle on the spot.
    pub max_search_turn: Real,
    /// Turning rate in place (in rad/s). Default 1.5.
    pub turn_rate: Real,
    /// A lap is closed when the odometry comes back within this distance of where the
    /// wall was first met (in meters). Default 0.06: the odometry drift of a lap of a
    /// few meters is well inside it.
    pub lap_radius: Real,
    /// The shortest lap: the distance followed before a lap can close (in meters).
    /// Default 0.3: more than the way round a 55 mm block (about 0.6 m would be the
    /// path), so that the start does not close a lap at once.
    pub min_lap_length: Real,
    /// A lap that has not closed after this distance is taken as closed (in meters).
    /// Default 6: longer than the perimeter of any Table 2 arena; against odometry
    /// drift past `lap_radius`.
    pub max_lap_length: Real,
    /// How many offset laps to drive after a lap round a room, each one lane further
    /// in, on odometry (0 = none). Default 3: in the Table 2 arenas the fourth would
    /// overlap the first ones.
    pub offset_laps: u32,
    /// The offset between successive laps (in meters). Default 0.065, a little under the
    /// 70 mm cleaning width, as the spiral's spacing.
    pub lane_spacing: Real,
    /// Look-ahead distance of the path follower on the offset laps (in meters). Default
    /// 0.04.
    pub lookahead: Real,
    /// After a lap round furniture, or when the laps are done, turn away from the wall
    /// by an angle drawn uniformly from [min, max] (in radians) and look for another
    /// wall. Default [π/4, 3π/4].
    pub leave_turn_min: Real,
    /// See `leave_turn_min`.
    pub leave_turn_max: Real,
    /// The robot keeps a coarse grid, on its own odometry, of the cells of this side it
    /// has been in (in meters). Default 0.03: under half the 65 mm between offset laps,
    /// so every new lap enters new cells, and coarse enough that a lap re-run on
    /// drifted odometry (a few millimetres per lap) enters none; 0.05 fired on old
    /// ground late in runs that still found new strips, and cost 1 % in the small
    /// Table 2 arena.
    pub breakout_cell: Real,
    /// Having entered no new cell for this long, the robot breaks out: it turns by a
    /// random angle (π/2 to π, either way), drives straight `breakout_distance` (turning
    /// again at random if the way is blocked at once), and looks for a wall afresh (in
    /// seconds; 0 = never). Default 5: 40 cm of path, more than a lap round the largest
    /// furniture of the Table 2 arenas; it catches the robot lapping a small block
    /// whose laps never close, or going round in a pocket between furniture and a wall.
    pub breakout_time: Real,
    /// The straight drive of a breakout (in meters). Default 0.15: about two body
    /// widths, out of a pocket between a 10 cm piece of furniture and the walls.
    pub breakout_distance: Real,
}

impl Default for WallFollowParams {
    fn default() -> Self {
        Self {
            speed: 0.08,
            side: WallSide::Right,
            find_threshold: 250,
            front_threshold: 400,
            front_clear: 150,
            narrow_threshold: 400,
            side_touch_threshold: 700,
            target: 620,
            kp: 0.004,
            kd: 0.0003,
            filter_time: 0.03,
            max_turn_rate: 2.0,
            corner_threshold: 330,
            wall_end_threshold: 60,
            min_follow_radius: 0.15,
            lost_threshold: 150,
            corner_advance: 0.02,
            corner_radius: 0.05,
            max_search_turn: 1.5 * PI,
            turn_rate: 1.5,
            lap_radius: 0.06,
            min_lap_length: 0.3,
            max_lap_length: 6.0,
            offset_laps: 3,
            lane_spacing: 0.065,
            lookahead: 0.04,
            leave_turn_min: FRAC_PI_4,
            leave_turn_max: 3.0 * FRAC_PI_4,
            breakout_cell: 0.03,
            breakout_time: 5.0,
            breakout_distance: 0.15,
        }
    }
}

impl WallFollowParams {
    /// The sign of a turn toward the wall (−1 for a right-hand wall).
    pub(crate) fn side_sign(&self) -> Real {
        self.side.toward()
    }

    /// The law of the follow controller: the PD steer on the side reading, slowing in
    /// turns, stopping at 1.5 × `target`, never tighter than `min_follow_radius` toward
    /// the wall.
    pub(super) fn law(&self) -> WallLaw {
        let target = f64::from(self.target);
        WallLaw {
            target,
            kp: self.kp,
            kd: self.kd,
            max_turn_rate: self.max_turn_rate,
            speed: self.speed,
            slow_in_turns: true,
            touch_level: Some(1.5 * target),
            min_toward_radius: Some(self.min_follow_radius),
        }
    }

    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        sweep_core::check_fields!(self;
            positive: speed, kp, max_turn_rate, corner_radius, min_follow_radius,
                max_search_turn, turn_rate, lap_radius, lane_spacing, lookahead, breakout_cell;
            non_negative: kd, filter_time, corner_advance, min_lap_length, leave_turn_min,
                breakout_time, breakout_distance;
            at_least(min_lap_length): max_lap_length;
            at_least(leave_turn_min): leave_turn_max;
            above(lost_threshold): target;
            above(wall_end_threshold): corner_threshold;
            at_most(front_threshold): front_clear;
        );
        Ok(())
    }
}
