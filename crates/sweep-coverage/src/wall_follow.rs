//! Wall following (edge cleaning): find a wall, follow it at a set distance on one side,
//! around inside and outside corners, and after a lap sweep offset laps further in.

use crate::error::{Error, check};
use crate::motion::{Breakout, Explored, Turn, ambient};
use rand::Rng;
use rand::RngCore;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use sweep_core::math::wrap_angle;
use sweep_core::sensor::{Ambient, SensorLayout, Side};
use sweep_core::{CoveragePercept, CoverageStrategy, Pose, Real, VelocitySetPoint};

/// The side the wall is kept on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum WallSide {
    /// The wall on the left (a Khepera's sensors 0 and 1); the robot goes clockwise
    /// round a room.
    Left,
    /// The wall on the right (a Khepera's sensors 5 and 4), the usual choice of vacuum
    /// robots; the
    /// robot goes counter-clockwise round a room and clockwise round furniture.
    #[default]
    Right,
}

impl WallSide {
    fn side(self) -> Side {
        match self {
            Self::Left => Side::Left,
            Self::Right => Side::Right,
        }
    }

    /// The side sensor and the diagonal one of `layout` on this side.
    fn sensors(self, layout: &SensorLayout) -> (Option<usize>, Option<usize>) {
        let side = self.side();
        (layout.side_sensor(side), layout.diagonal(side))
    }

    /// The side sensor and the diagonal one on the other side, away from the wall.
    fn far_sensors(self, layout: &SensorLayout) -> (Option<usize>, Option<usize>) {
        let side = self.side().opposite();
        (layout.side_sensor(side), layout.diagonal(side))
    }
}

/// The parameters of [`WallFollow`]; `docs/coverage.md` justifies the defaults.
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
        self.side.side().sign()
    }

    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        let positive = [
            ("speed", self.speed),
            ("kp", self.kp),
            ("max_turn_rate", self.max_turn_rate),
            ("corner_radius", self.corner_radius),
            ("min_follow_radius", self.min_follow_radius),
            ("max_search_turn", self.max_search_turn),
            ("turn_rate", self.turn_rate),
            ("lap_radius", self.lap_radius),
            ("lane_spacing", self.lane_spacing),
            ("lookahead", self.lookahead),
            ("breakout_cell", self.breakout_cell),
        ];
        for (name, v) in positive {
            check(name, v, v > 0.0, "must be positive")?;
        }
        let non_negative = [
            ("kd", self.kd),
            ("filter_time", self.filter_time),
            ("corner_advance", self.corner_advance),
            ("min_lap_length", self.min_lap_length),
            ("leave_turn_min", self.leave_turn_min),
            ("breakout_time", self.breakout_time),
            ("breakout_distance", self.breakout_distance),
        ];
        for (name, v) in non_negative {
            check(name, v, v >= 0.0, "must be >= 0")?;
        }
        check(
            "max_lap_length",
            self.max_lap_length,
            self.max_lap_length >= self.min_lap_length,
            "must be >= min_lap_length",
        )?;
        check(
            "leave_turn_max",
            self.leave_turn_max,
            self.leave_turn_max >= self.leave_turn_min,
            "must be >= leave_turn_min",
        )?;
        check(
            "target",
            f64::from(self.target),
            self.target > self.lost_threshold,
            "must be above lost_threshold",
        )?;
        check(
            "corner_threshold",
            f64::from(self.corner_threshold),
            self.corner_threshold > self.wall_end_threshold,
            "must be above wall_end_threshold",
        )?;
        check(
            "front_clear",
            f64::from(self.front_clear),
            self.front_clear <= self.front_threshold,
            "must be <= front_threshold",
        )
    }
}

/// What the wall follower is doing.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    /// Straight on until a wall is seen.
    Seek,
    /// Turning in place away from the wall until the way ahead is clear (a wall met
    /// ahead, or an inside corner).
    Inside,
    /// Following the wall with the controller.
    Follow,
    /// The wall is lost (an outside corner): straight for `corner_advance`, then an arc
    /// toward the wall.
    Corner { start: Pose, turned: Real },
    /// Driving an offset lap on odometry: index of the next path point.
    Offset { next: usize },
    /// Turning away from the wall before looking for another.
    Leave(Turn),
    /// Breaking out after no new ground for `breakout_time`.
    Breakout(Breakout),
}

/// The lap being driven: where the wall was met, how far the robot has gone along it
/// and how much it has turned, and the path on odometry.
#[derive(Debug, Clone, PartialEq, Default)]
struct Lap {
    origin: Option<Pose>,
    length: Real,
    turned: Real,
    /// Odometry poses every centimetre.
    path: Vec<Pose>,
}

impl Lap {
    fn start(&mut self, pose: Pose) {
        self.origin = Some(pose);
        self.length = 0.0;
        self.turned = 0.0;
        self.path.clear();
        self.path.push(pose);
    }

    fn record(&mut self, last: &Pose, pose: &Pose) {
        if self.origin.is_none() {
            return;
        }
        self.length += (pose.x - last.x).hypot(pose.y - last.y);
        self.turned += wrap_angle(pose.theta - last.theta);
        if self
            .path
            .last()
            .is_none_or(|p| (pose.x - p.x).hypot(pose.y - p.y) >= 0.01)
        {
            self.path.push(*pose);
        }
    }
}

/// Wall following for edge cleaning: drive straight until something is sensed, turn
/// in place to put it on the chosen side, then keep the side reading at a target with
/// a PD controller; turn in place at inside corners (a wall ahead), and at outside
/// corners (the wall lost) drive a little further and arc toward the wall until it is
/// seen again.
///
/// Laps are tracked on odometry. A lap closes when the robot is back near where it met
/// the wall. If it turned, in all, a full turn toward the wall, it went round furniture:
/// it turns away and looks for another wall. If it went round the room, it drives up to
/// [`WallFollowParams::offset_laps`] laps more, each one lane further in, following the
/// first lap's path shifted on odometry (a loop of the shifted path at an inside corner
/// is cut off); a wall met on the way starts a new lap there. When the offset laps are
/// done it turns away by a random angle and looks for another wall. An arc that finds
/// no wall after [`WallFollowParams::max_search_turn`] ends in a straight search, so
/// the robot never circles on the spot.
///
/// Something close on the other side while following
/// ([`WallFollowParams::narrow_threshold`]) closes the way like a wall ahead: the robot
/// does not squeeze into a gap narrower than its body. And having entered no new cell
/// of a coarse grid on its odometry for [`WallFollowParams::breakout_time`], it breaks
/// out (a random turn, a straight drive) and looks for a wall afresh.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_core::{CoveragePercept, CoverageStrategy, Pose};
/// use sweep_coverage::WallFollow;
///
/// let mut follow = WallFollow::default();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let clear = [0u16; 8];
/// # let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
/// let p = CoveragePercept { proximity: &clear, layout: &layout, odometry: Pose::default(), bumped: false, time: 0.0, dt: 0.01 };
/// let v = follow.command(&p, &mut rng);
/// assert_eq!((v.linear, v.angular), (0.08, 0.0)); // no wall yet: straight on
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct WallFollow {
    params: WallFollowParams,
    mode: Mode,
    baseline: Ambient,
    /// The side reading, low-pass filtered, and its filtered rate (counts, counts/s).
    filtered: Option<Real>,
    last_pose: Option<Pose>,
    lap: Lap,
    /// The offset lap being driven (1, 2, …) and its path.
    offset: u32,
    offset_path: Vec<Pose>,
    /// How many inside corners the robot has turned (for strategies built on it).
    corners: u64,
    /// Distance followed since the controller last took over (in meters).
    run: Real,
    /// Where it has been, for the breakout.
    explored: Explored,
}

/// A lap starts once the controller has followed the wall this far without a corner
/// (in meters), so that it starts on a steady stretch, not in a corner.
const LAP_START_RUN: Real = 0.05;

impl Default for WallFollow {
    fn default() -> Self {
        Self::from_valid(WallFollowParams::default())
    }
}

impl WallFollow {
    /// A wall follower with `params`.
    ///
    /// # Errors
    ///
    /// As [`WallFollowParams::validate`].
    pub fn new(params: WallFollowParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self::from_valid(params))
    }

    fn from_valid(params: WallFollowParams) -> Self {
        Self {
            params,
            mode: Mode::Seek,
            baseline: ambient(),
            filtered: None,
            last_pose: None,
            lap: Lap::default(),
            offset: 0,
            offset_path: Vec::new(),
            corners: 0,
            run: 0.0,
            explored: Explored::default(),
        }
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &WallFollowParams {
        &self.params
    }

    /// How many inside corners (walls met ahead while following) it has turned.
    #[must_use]
    pub fn inside_corners(&self) -> u64 {
        self.corners
    }

    /// Whether it is following a wall (with the controller) right now.
    #[must_use]
    pub fn is_following(&self) -> bool {
        matches!(self.mode, Mode::Follow)
    }

    /// Whether it is turning in place at a wall met ahead.
    #[must_use]
    pub fn is_turning_at_wall(&self) -> bool {
        matches!(self.mode, Mode::Inside)
    }

    /// Distance followed since the controller last took over (in meters).
    pub(crate) fn followed(&self) -> Real {
        self.run
    }

    /// Starts over looking for a wall, keeping the learnt ambient levels and where it
    /// has been.
    pub(crate) fn restart(&mut self) {
        let baseline = std::mem::take(&mut self.baseline);
        let explored = std::mem::take(&mut self.explored);
        *self = Self::from_valid(self.params);
        self.baseline = baseline;
        self.explored = explored;
    }

    /// Whether it is breaking out of a place it kept going round.
    #[must_use]
    pub fn is_breaking_out(&self) -> bool {
        matches!(self.mode, Mode::Breakout(_))
    }

    fn side_reading(&self, proximity: &[u16], layout: &SensorLayout) -> u16 {
        let (side, diagonal) = self.params.side.sensors(layout);
        // One sensor that is both (a layout with one on this side) counts once.
        let diagonal = diagonal.filter(|&d| Some(d) != side);
        side.into_iter()
            .chain(diagonal)
            .map(|i| self.baseline.level(proximity, i))
            .fold(0u16, u16::saturating_add)
    }

    /// The offset path of lap `k`: the recorded lap shifted `k` lanes away from the
    /// wall, without the points that come closer than the shift to the lap itself (the
    /// loops a shifted path makes at inside corners).
    fn offset_path(&self, k: u32) -> Vec<Pose> {
        let shift = f64::from(k) * self.params.lane_spacing;
        let away = -self.params.side.side().sign();
        let path = &self.lap.path;
        let min2 = (0.9 * shift).powi(2);
        path.iter()
            .map(|p| {
                let (s, c) = p.theta.sin_cos();
                Pose::new(p.x - away * shift * s, p.y + away * shift * c, p.theta)
            })
            .filter(|q| {
                path.iter()
                    .all(|p| (p.x - q.x).powi(2) + (p.y - q.y).powi(2) >= min2)
            })
            .collect()
    }

    /// What to do once a lap has closed.
    fn lap_closed(&mut self, pose: &Pose, rng: &mut dyn RngCore) -> Mode {
        let p = self.params;
        let toward = p.side.side().sign();
        let island = self.lap.turned * toward > PI;
        if !island && self.offset < p.offset_laps {
            self.offset += 1;
            let path = self.offset_path(self.offset);
            if path.len() >= 10 {
                self.offset_path = path;
                self.lap.origin = None;
                return Mode::Offset {
                    next: self.nearest_start(pose),
                };
            }
        }
        self.leave(pose, rng)
    }

    fn leave(&mut self, pose: &Pose, rng: &mut dyn RngCore) -> Mode {
        let p = self.params;
        self.lap.origin = None;
        self.offset = 0;
        let angle = rng.random_range(p.leave_turn_min..=p.leave_turn_max);
        Mode::Leave(Turn::new(
            p.side.side().opposite(),
            angle,
            p.turn_rate,
            pose,
        ))
    }

    fn pd(&mut self, y: Real, diagonal: Real, dt: Real) -> VelocitySetPoint {
        let p = self.params;
        let alpha = dt / (p.filter_time + dt);
        let previous = self.filtered.unwrap_or(y);
        let filtered = previous + alpha * (y - previous);
        self.filtered = Some(filtered);
        let rate = (filtered - previous) / dt.max(1e-9);
        let error = y - f64::from(p.target);
        // Too close (error > 0) turns away from the wall.
        let away = -p.side.side().sign();
        let w = (p.kp * error + p.kd * rate).clamp(-p.max_turn_rate, p.max_turn_rate);
        let v = if y > 1.5 * f64::from(p.target) {
            // Touching or nearly: turn away in place.
            0.0
        } else {
            p.speed * (1.0 - w.abs() / p.max_turn_rate).max(0.0)
        };
        // Toward the wall (w < 0): no tighter than the smallest radius.
        let w = w.max(-v / p.min_follow_radius);
        // The wall ends ahead (an outside corner): no turn toward it until it is lost.
        let w = if diagonal < f64::from(p.wall_end_threshold) {
            w.max(0.0)
        } else {
            w
        };
        VelocitySetPoint::new(v, away * w)
    }

    /// Where to join the offset path: its point nearest to `pose` among its first
    /// fifth (the robot is back where the lap started).
    fn nearest_start(&self, pose: &Pose) -> usize {
        let d2 = |q: &Pose| (q.x - pose.x).powi(2) + (q.y - pose.y).powi(2);
        let n = self.offset_path.len().div_ceil(5);
        (0..n)
            .min_by(|&a, &b| d2(&self.offset_path[a]).total_cmp(&d2(&self.offset_path[b])))
            .unwrap_or(0)
    }

    /// Pure pursuit along the offset path; `None` at its end.
    fn pursue(&mut self, pose: &Pose, next: &mut usize) -> Option<VelocitySetPoint> {
        let p = self.params;
        let path = &self.offset_path;
        while *next < path.len()
            && (path[*next].x - pose.x).hypot(path[*next].y - pose.y) < p.lookahead
        {
            *next += 1;
        }
        let target = path.get(*next)?;
        let bearing = wrap_angle((target.y - pose.y).atan2(target.x - pose.x) - pose.theta);
        if bearing.abs() > FRAC_PI_2 {
            return Some(VelocitySetPoint::new(0.0, p.turn_rate.copysign(bearing)));
        }
        let distance = (target.x - pose.x).hypot(target.y - pose.y);
        let w = (2.0 * p.speed * bearing.sin() / distance.max(1e-3))
            .clamp(-p.max_turn_rate, p.max_turn_rate);
        Some(VelocitySetPoint::new(
            p.speed * (1.0 - w.abs() / p.max_turn_rate).max(0.0),
            w,
        ))
    }
}

impl CoverageStrategy for WallFollow {
    fn name(&self) -> String {
        "wall follow".to_owned()
    }

    fn reset(&mut self) {
        *self = Self::from_valid(self.params);
    }

    #[allow(
        clippy::too_many_lines,
        reason = "one state machine, read top to bottom"
    )]
    fn command(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        let p = self.params;
        let pose = percept.odometry;
        let dt = percept.dt;
        self.baseline.update(percept.proximity);
        let prox = percept.proximity;
        let last = self.last_pose.replace(pose).unwrap_or(pose);
        self.lap.record(&last, &pose);
        let layout = percept.layout;
        let y = self.side_reading(prox, layout);
        let ahead = self.baseline.max_level(prox, layout.front());
        let (far_side, far_diagonal) = p.side.far_sensors(layout);
        let narrow = self
            .baseline
            .max_level(prox, far_side.into_iter().chain(far_diagonal))
            > p.narrow_threshold;
        // The turn away from the wall goes on until the other side's diagonal is clear
        // too and its side sensor no longer narrow: what closed the way in is then
        // behind the robot.
        let turning_clear = ahead < p.front_clear
            && self.baseline.max_level(prox, far_diagonal) < p.front_clear
            && self.baseline.max_level(prox, far_side) <= p.narrow_threshold;
        let toward = p.side.side().sign();
        let on_wall = matches!(self.mode, Mode::Follow | Mode::Inside | Mode::Corner { .. });
        if self
            .explored
            .stalled(&pose, p.breakout_cell, p.breakout_time, percept.time)
            && !matches!(self.mode, Mode::Breakout(_))
        {
            self.lap.origin = None;
            self.offset = 0;
            self.mode = Mode::Breakout(Breakout::new(&pose, p.turn_rate, rng));
        }
        if let (true, Some(origin)) = (on_wall, self.lap.origin) {
            let back = (pose.x - origin.x).hypot(pose.y - origin.y) < p.lap_radius;
            if (back && self.lap.length > p.min_lap_length) || self.lap.length > p.max_lap_length {
                self.mode = self.lap_closed(&pose, rng);
            }
        }
        // Each arm either returns a set-point or moves to another mode and goes round
        // again (at most a few times per tick).
        for _ in 0..6 {
            match self.mode {
                Mode::Seek => {
                    // Sensors 0 and 5 too: a wall grazed on either side is a wall.
                    let found = percept.bumped
                        || self.baseline.sees(prox, layout.forward(), p.find_threshold);
                    if found {
                        self.mode = Mode::Inside;
                        continue;
                    }
                    if y > p.target / 2 {
                        self.run = 0.0;
                        self.mode = Mode::Follow;
                        continue;
                    }
                    return VelocitySetPoint::new(p.speed, 0.0);
                }
                Mode::Inside => {
                    if !turning_clear || percept.bumped {
                        return VelocitySetPoint::new(0.0, -toward * p.turn_rate);
                    }
                    self.mode = Mode::Follow;
                    self.filtered = None;
                    self.run = 0.0;
                }
                Mode::Follow => {
                    let diagonal = self.baseline.max_level(prox, p.side.sensors(layout).1);
                    if ahead > p.front_threshold || narrow || percept.bumped {
                        self.corners += 1;
                        self.mode = Mode::Inside;
                        continue;
                    }
                    self.run += (pose.x - last.x).hypot(pose.y - last.y);
                    if self.lap.origin.is_none() && self.run >= LAP_START_RUN {
                        self.lap.start(pose);
                    }
                    if y < p.lost_threshold {
                        self.mode = Mode::Corner {
                            start: pose,
                            turned: 0.0,
                        };
                        continue;
                    }
                    // The controller runs either way, so that its filter keeps up.
                    let v = self.pd(f64::from(y), f64::from(diagonal), dt);
                    if diagonal > p.corner_threshold {
                        // A corner ahead beside the body: turn away in place until the
                        // diagonal sensor reads less, then follow on.
                        return VelocitySetPoint::new(0.0, -toward * p.turn_rate);
                    }
                    return v;
                }
                Mode::Corner { start, turned } => {
                    if ahead > p.front_threshold || narrow || percept.bumped {
                        self.mode = Mode::Inside;
                        continue;
                    }
                    if y > 2 * p.lost_threshold {
                        self.mode = Mode::Follow;
                        self.filtered = None;
                        self.run = 0.0;
                        continue;
                    }
                    let gone = (pose.x - start.x).hypot(pose.y - start.y);
                    if gone < p.corner_advance && turned == 0.0 {
                        return VelocitySetPoint::new(p.speed, 0.0);
                    }
                    let turned = turned + wrap_angle(pose.theta - last.theta).abs();
                    if turned > p.max_search_turn {
                        self.lap.origin = None;
                        self.mode = Mode::Seek;
                        continue;
                    }
                    self.mode = Mode::Corner {
                        start,
                        turned: turned.max(1e-9),
                    };
                    return VelocitySetPoint::new(p.speed, toward * p.speed / p.corner_radius);
                }
                Mode::Offset { mut next } => {
                    let (near_side, _) = p.side.sensors(layout);
                    if percept.bumped
                        || narrow
                        || self.baseline.sees(prox, layout.ahead(), p.front_threshold)
                        || self.baseline.max_level(prox, near_side) > p.side_touch_threshold
                    {
                        // A wall on the way: follow it, a new lap.
                        self.lap.origin = None;
                        self.mode = Mode::Inside;
                        continue;
                    }
                    if let Some(v) = self.pursue(&pose, &mut next) {
                        self.mode = Mode::Offset { next };
                        return v;
                    }
                    // The offset lap is done: the next one, or leave.
                    let path = self.offset_path(self.offset + 1);
                    if self.offset < p.offset_laps && path.len() >= 10 {
                        self.offset += 1;
                        self.offset_path = path;
                        self.mode = Mode::Offset {
                            next: self.nearest_start(&pose),
                        };
                        continue;
                    }
                    self.mode = self.leave(&pose, rng);
                }
                Mode::Breakout(mut breakout) => {
                    let blocked = percept.bumped
                        || self
                            .baseline
                            .sees(prox, layout.forward(), p.front_threshold);
                    if let Some(v) = breakout.step(
                        &pose,
                        blocked,
                        p.breakout_distance,
                        p.speed,
                        p.turn_rate,
                        dt,
                        rng,
                    ) {
                        self.mode = Mode::Breakout(breakout);
                        return v;
                    }
                    self.mode = Mode::Seek;
                }
                Mode::Leave(mut turn) => {
                    if let Some(v) = turn.step(&pose, p.turn_rate, dt) {
                        self.mode = Mode::Leave(turn);
                        return v;
                    }
                    self.mode = Mode::Seek;
                    // Straight on: the wall just left must not count as found.
                    return VelocitySetPoint::new(p.speed, 0.0);
                }
            }
        }
        VelocitySetPoint::STOP
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::TAU;

    use crate::motion::test_percept as percept;

    #[test]
    fn a_wall_ahead_makes_it_turn_away_from_the_following_side() {
        let mut f = WallFollow::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let pose = Pose::default();
        assert_eq!(f.command(&percept(&clear, pose), &mut rng).linear, 0.08);
        let ahead = [100, 280, 600, 600, 270, 80, 0, 0];
        let v = f.command(&percept(&ahead, pose), &mut rng);
        assert_eq!(v.linear, 0.0);
        assert!(v.angular > 0.0, "right-hand wall: turns left");
        let mut left = WallFollow::new(WallFollowParams {
            side: WallSide::Left,
            ..WallFollowParams::default()
        })
        .unwrap();
        left.command(&percept(&clear, pose), &mut rng);
        assert!(left.command(&percept(&ahead, pose), &mut rng).angular < 0.0);
    }

    #[test]
    fn the_controller_steers_toward_a_far_wall_and_away_from_a_near_one() {
        let mut f = WallFollow::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        f.command(&percept(&clear, Pose::default()), &mut rng);
        // Right wall about 7 mm away (readings from the simulated Khepera): too close.
        let near = [0, 0, 0, 0, 200, 550, 0, 0];
        let v = f.command(&percept(&near, Pose::default()), &mut rng);
        assert!(v.linear > 0.0 && v.angular > 0.0, "{v:?}");
        // Touching: turns away in place.
        let touching = [0, 0, 0, 0, 300, 1000, 0, 0];
        let v = f.command(&percept(&touching, Pose::default()), &mut rng);
        assert!(v.linear == 0.0 && v.angular > 0.0, "{v:?}");
        // 20 mm away: too far, steer right.
        let far = [0, 0, 0, 0, 122, 252, 0, 0];
        let mut v = f.command(&percept(&far, Pose::default()), &mut rng);
        for _ in 0..5 {
            v = f.command(&percept(&far, Pose::default()), &mut rng);
        }
        assert!(v.linear > 0.0 && v.angular < 0.0, "{v:?}");
    }

    #[test]
    fn a_wall_ending_ahead_is_not_turned_toward_and_a_corner_ahead_is_turned_from() {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let start = |f: &mut WallFollow, rng: &mut ChaCha8Rng| {
            f.command(&percept(&clear, Pose::default()), rng);
            f.command(
                &percept(&[0, 0, 0, 0, 178, 441, 0, 0], Pose::default()),
                rng,
            );
            assert!(f.is_following());
        };
        // The wall 20 mm away along its length (diagonal 122): steer toward it.
        let mut f = WallFollow::default();
        start(&mut f, &mut rng);
        let mut v = VelocitySetPoint::STOP;
        for _ in 0..30 {
            v = f.command(
                &percept(&[0, 0, 0, 0, 122, 252, 0, 0], Pose::default()),
                &mut rng,
            );
        }
        assert!(v.linear > 0.0 && v.angular < 0.0, "{v:?}");
        // The same side reading with the diagonal blind (the wall ends ahead): straight.
        let mut f = WallFollow::default();
        start(&mut f, &mut rng);
        for _ in 0..30 {
            v = f.command(
                &percept(&[0, 0, 0, 0, 20, 252, 0, 0], Pose::default()),
                &mut rng,
            );
        }
        assert!(v.linear > 0.0 && v.angular == 0.0, "{v:?}");
        // A corner ahead beside the body on the diagonal: turn away (left) in place.
        let mut f = WallFollow::default();
        start(&mut f, &mut rng);
        let v = f.command(
            &percept(&[0, 0, 0, 0, 350, 200, 0, 0], Pose::default()),
            &mut rng,
        );
        assert!(v.linear == 0.0 && v.angular > 0.0, "{v:?}");
        assert!(f.is_following());
    }

    #[test]
    fn a_bump_while_following_turns_away_until_it_clears() {
        let mut f = WallFollow::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let wall = [0, 0, 0, 0, 178, 441, 0, 0];
        f.command(&percept(&clear, Pose::default()), &mut rng);
        f.command(&percept(&wall, Pose::default()), &mut rng);
        let mut bumped = percept(&wall, Pose::default());
        bumped.bumped = true;
        // Front clear and the side reading steady: it used to fall back to following
        // and stop on the spot, pressed against a corner beside it.
        for _ in 0..3 {
            let v = f.command(&bumped, &mut rng);
            assert!(v.linear == 0.0 && v.angular > 0.0, "{v:?}");
        }
        let v = f.command(&percept(&wall, Pose::default()), &mut rng);
        assert!(v.linear > 0.0, "{v:?}");
    }

    /// Drives the follower round a lap on synthetic percepts: the right wall at the
    /// target all the way, the odometry on a circle that turns left, a full turn.
    #[test]
    fn a_lap_round_a_room_starts_an_offset_lap_and_one_round_furniture_leaves() {
        for (turn_sign, expect_offset) in [(1.0, true), (-1.0, false)] {
            let mut f = WallFollow::default();
            let mut rng = ChaCha8Rng::seed_from_u64(0);
            let clear = [0u16; 8];
            let wall = [0, 0, 0, 0, 178, 441, 0, 0];
            f.command(&percept(&clear, Pose::default()), &mut rng);
            let radius = 0.2;
            let mut saw_offset = false;
            let mut saw_leave = false;
            for k in 0..3_000 {
                let a = f64::from(k) * 0.004 * turn_sign;
                let pose = Pose::new(
                    radius * a.sin() * turn_sign,
                    radius * (1.0 - a.cos()) * turn_sign,
                    a,
                );
                f.command(&percept(&wall, pose), &mut rng);
                saw_offset |= matches!(f.mode, Mode::Offset { .. });
                saw_leave |= matches!(f.mode, Mode::Leave(_));
                if saw_offset || saw_leave {
                    break;
                }
            }
            assert_eq!(saw_offset, expect_offset);
            assert_eq!(saw_leave, !expect_offset);
        }
    }

    #[test]
    fn an_arc_that_finds_no_wall_ends_in_a_straight_search() {
        let mut f = WallFollow::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let wall = [0, 0, 0, 0, 178, 441, 0, 0];
        let mut pose = Pose::default();
        f.command(&percept(&clear, pose), &mut rng);
        f.command(&percept(&wall, pose), &mut rng);
        assert!(f.is_following());
        // The wall vanishes: advance, arc right, then after 3π/2 go straight.
        let mut straight_after_arc = false;
        let mut arced = 0.0;
        for _ in 0..5_000 {
            let v = f.command(&percept(&clear, pose), &mut rng);
            pose.theta += v.angular * 0.01;
            pose = pose.advanced(v.linear * 0.01, 0.0);
            if v.angular < 0.0 {
                arced += -v.angular * 0.01;
            }
            if arced > PI && v.angular == 0.0 {
                straight_after_arc = true;
                break;
            }
        }
        assert!(straight_after_arc);
        assert!(arced < TAU, "{arced}");
    }

    #[test]
    fn the_offset_path_is_shifted_inward_and_loses_its_corner_loops() {
        let mut f = WallFollow::default();
        // A square lap, counter-clockwise (right-hand wall outside), 10 mm steps,
        // turning in place at the corners.
        let mut path = Vec::new();
        let mut pose = Pose::default();
        for _ in 0..4 {
            for _ in 0..30 {
                path.push(pose);
                pose = pose.advanced(0.01, 0.0);
            }
            for k in 0..9 {
                path.push(Pose::new(
                    pose.x,
                    pose.y,
                    pose.theta + f64::from(k) * 0.1745,
                ));
            }
            pose = Pose::new(pose.x, pose.y, pose.theta + FRAC_PI_2);
        }
        f.lap.path = path;
        let inner = f.offset_path(1);
        assert!(!inner.is_empty());
        for q in &inner {
            // Inside the square, at least 0.9 lanes from each side.
            assert!(
                q.x > 0.058 && q.x < 0.3 - 0.058 && q.y > 0.058 && q.y < 0.3 - 0.058,
                "{q:?}"
            );
        }
    }

    #[test]
    fn a_narrowing_way_is_an_inside_corner_turned_until_the_other_side_is_behind() {
        let mut f = WallFollow::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let wall = [0, 0, 0, 0, 178, 441, 0, 0];
        let pose = Pose::default();
        f.command(&percept(&clear, pose), &mut rng);
        f.command(&percept(&wall, pose), &mut rng);
        assert!(f.is_following());
        // Something close on the left too, nothing ahead: the gap is too narrow.
        let narrow = [700, 450, 0, 0, 178, 441, 0, 0];
        let v = f.command(&percept(&narrow, pose), &mut rng);
        assert!(f.is_turning_at_wall());
        assert!(
            v.linear == 0.0 && v.angular > 0.0,
            "turns left, away from the wall: {v:?}"
        );
        // Turning on while the left diagonal still sees it ...
        let turning = [100, 300, 100, 0, 178, 441, 0, 0];
        assert!(f.command(&percept(&turning, pose), &mut rng).angular > 0.0);
        assert!(f.is_turning_at_wall());
        // ... and following once it is behind (on the right, the side followed).
        f.command(&percept(&wall, pose), &mut rng);
        assert!(f.is_following());
    }

    #[test]
    fn going_round_the_same_cells_breaks_out_with_a_random_turn_and_a_drive() {
        let mut f = WallFollow::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let wall = [0, 0, 0, 0, 178, 441, 0, 0];
        f.command(&percept(&clear, Pose::default()), &mut rng);
        // Round a 3 cm circle with the wall on the right, on odometry: the lap is too
        // short to close, so only the breakout ends it.
        let mut broke_out = None;
        for k in 0..1_000 {
            let a = f64::from(k) * 0.05;
            let pose = Pose::new(0.03 * a.sin(), 0.03 * (1.0 - a.cos()), a);
            let p = CoveragePercept {
                time: f64::from(k) * 0.01,
                ..percept(&wall, pose)
            };
            f.command(&p, &mut rng);
            if f.is_breaking_out() {
                broke_out = Some(p.time);
                break;
            }
        }
        let t = broke_out.expect("a breakout");
        assert!((5.0..6.3).contains(&t), "{t}");
        // It turns in place, then drives straight, then looks for a wall.
        let mut pose = Pose::default();
        let mut phases: Vec<&str> = Vec::new();
        for k in 0..2_000 {
            let p = CoveragePercept {
                time: 6.0 + f64::from(k) * 0.01,
                ..percept(&clear, pose)
            };
            let v = f.command(&p, &mut rng);
            let phase = match (f.is_breaking_out(), v.linear == 0.0) {
                (true, true) => "turn",
                (true, false) => "drive",
                (false, _) => "seek",
            };
            if phases.last() != Some(&phase) {
                phases.push(phase);
            }
            pose = Pose::new(pose.x, pose.y, pose.theta + v.angular * 0.01)
                .advanced(v.linear * 0.01, 0.0);
        }
        assert_eq!(phases, ["turn", "drive", "seek"]);
        let params = WallFollowParams::default();
        assert!(
            WallFollow::new(WallFollowParams {
                breakout_cell: 0.0,
                ..params
            })
            .is_err()
        );
    }

    #[test]
    fn bad_parameters_are_refused() {
        for p in [
            WallFollowParams {
                speed: 0.0,
                ..WallFollowParams::default()
            },
            WallFollowParams {
                target: 100,
                ..WallFollowParams::default()
            },
            WallFollowParams {
                leave_turn_max: 0.1,
                ..WallFollowParams::default()
            },
            WallFollowParams {
                kd: f64::NAN,
                ..WallFollowParams::default()
            },
        ] {
            assert!(matches!(
                WallFollow::new(p),
                Err(Error::InvalidParameter { .. })
            ));
        }
    }
}
