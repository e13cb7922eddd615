//! Boustrophedon on odometry: back-and-forth lanes from a corner, with lane headings
//! kept on odometry.

use crate::error::{Error, check};
use crate::motion::{Breakout, Drive, Explored, Turn, TurnTo, ambient, front_half, sides};
use crate::wall_follow::{WallFollow, WallFollowParams};
use rand::Rng;
use rand::RngCore;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};
use sweep_core::math::wrap_angle;
use sweep_core::sensor::{Ambient, Side};
use sweep_core::{CoveragePercept, CoverageStrategy, Pose, Real, VelocitySetPoint};

/// The slowest turn in place a Khepera makes: one speed unit (8 mm/s) per wheel on the
/// 52 mm axle (in rad/s).
const MIN_TURN_RATE: Real = 0.31;

/// The parameters of [`Boustrophedon`]; `docs/coverage.md` justifies the defaults.
///
/// Readings are counts above each sensor's learnt ambient level.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BoustrophedonParams {
    /// Forward speed along lanes and shifts (in m/s). Default 0.08.
    pub speed: Real,
    /// Speed of the last few millimetres before a wall (in m/s). Default 0.04 (5
    /// Khepera speed units): 0.4 mm per 10 ms tick, so the stop lands within a
    /// millimetre of the threshold; 0.024 cost 1–2 % of the area in 60 s.
    pub creep_speed: Real,
    /// A front reading (the layout's front sensors, a Khepera's 2 and 3) above this slows
    /// the robot to `creep_speed` (counts). Default 300: about 18 mm from the body.
    pub slow_threshold: u16,
    /// A front reading (a Khepera's 2, 3) above this ends a lane or a shift (counts).
    /// Default 750: about 7 mm between the body and the wall, so the lane ends leave a
    /// thin unswept strip (600, 10 mm, cost 1 % of the 400 × 500 mm arena); the
    /// saturated reading of a sensor with 150 counts of background is still 870 above
    /// its ambient level, and the noise is 10 counts.
    pub stop_threshold: u16,
    /// A diagonal reading (a Khepera's 1, 4) above this also ends a lane or a shift: a
    /// corner of furniture ahead to one side (counts). Default 500: about 6 mm from the
    /// body, far above the 180–240 counts they read beside a parallel wall.
    pub diagonal_threshold: u16,
    /// A side reading (a Khepera's 0 or 5) above this steers the robot away from a wall
    /// beside the lane (counts). Default 700: closer than about 5 mm.
    pub side_threshold: u16,
    /// A diagonal reading (a Khepera's 1 or 4) above this, with no wall ahead (the front
    /// sensors below `slow_threshold`), steers the robot away from that side like
    /// `side_threshold`: the lane runs along a face of furniture ahead with the body
    /// within about 3 mm of its line, and would graze its corner, which the side sensor
    /// cannot see beside the body (counts). Default 260: the diagonal reads 328 with
    /// the body 0.5 mm off the face's line, 269 at 3 mm, 178 at 10 mm. With a wall
    /// ahead both diagonals rise and the lane end handles it; 230 cost 1 % of the area
    /// in the small empty arena.
    pub diagonal_clear_threshold: u16,
    /// The turning rate away from a wall beside the lane (in rad/s). Default 0.5; the
    /// lane heading's pull is then only away from the wall.
    pub side_turn_rate: Real,
    /// The distance between lanes (in meters). Default 0.065: 5 mm under the 70 mm
    /// cleaning width, so lanes overlap; the lane ends square up to the walls, which
    /// keeps the lanes parallel (60 mm swept no more in 60 s).
    pub lane_spacing: Real,
    /// A shift blocked before this fraction of `lane_spacing` counts as blocked: the
    /// lanes restart elsewhere (fraction in [0, 1]). Default 0.2: a shift of 13 mm or
    /// more still gets its lane, the last one along the far wall.
    pub min_shift_fraction: Real,
    /// Heading gain along lanes and shifts (in rad/s per radian of heading error).
    /// Default 4: a 5° error is corrected in a few tenths of a second.
    pub heading_gain: Real,
    /// Turning rate in place (in rad/s). Default 4: ±104 mm/s per wheel, a quarter
    /// turn in 0.4 s; each lane end has two, and at 1.5 rad/s they took a fifth of the
    /// run.
    pub turn_rate: Real,
    /// When lanes restart (a blocked shift), the robot turns by an angle drawn
    /// uniformly from [min, max] to a random side, then looks for a new corner (in
    /// radians). Default [π/2, π].
    pub restart_turn_min: Real,
    /// See `restart_turn_min`.
    pub restart_turn_max: Real,
    /// A wall ahead counts as the corner the lanes start from only after the follower
    /// has followed a wall this far (in meters): the wall first met, seen ahead as the
    /// follower turns onto it, is not a corner. Default 0.03.
    pub min_wall_run: Real,
    /// At the first corner and at every lane end the robot squares up to the wall ahead: it
    /// turns in place until its front sensors left and right of its axis (a Khepera's 2, 3)
    /// read the same, within this many counts (filtered). Default 12: about 1° at 10 mm
    /// from a flat wall.
    pub square_tolerance: u16,
    /// The longest time spent squaring up (in seconds). Default 1.
    pub square_time: Real,
    /// Squaring-up gain (in rad/s per count of difference between the left and right front
    /// sensors); the rate is at least 0.31 rad/s (one Khepera speed unit per wheel).
    /// Default 0.004: a 10° error (about 130 counts) turns at 0.5 rad/s.
    pub square_gain: Real,
    /// At a lane end, a squared-up heading within this angle of the lane's heading
    /// corrects every lane heading by the difference, undoing the odometry's heading
    /// drift; a larger one (a slanted face of furniture) is ignored (in radians).
    /// Default 0.15 (about 9°): three times the drift of a 60 s run.
    pub max_correction: Real,
    /// A lane longer than this ends as if blocked (in meters): a guard against a lane
    /// that never meets a wall. Default 5.
    pub max_lane_length: Real,
    /// The robot keeps a coarse grid, on its own odometry, of the cells of this side it
    /// has been in (in meters). Default 0.03, as the wall follower's: every new lane
    /// (65 mm over) enters new cells; 0.05 cost 1 % in the small Table 2 arena.
    pub breakout_cell: Real,
    /// Having entered no new cell for this long, in any phase, the robot breaks out: a
    /// random turn (π/2 to π, either way), straight on `breakout_distance`, then a new
    /// corner search (in seconds; 0 = never). Default 6: a lane across the Table 2
    /// arenas takes 5–10 s and enters new cells all the way, a lane end under 2 s; it
    /// catches a corner search going round in a pocket between furniture and a wall.
    /// At 5 s it also broke off a corner search along swept walls in the small empty
    /// arena that would have led to new lanes (one start in ten lost 8 % there).
    pub breakout_time: Real,
    /// The straight drive of a breakout (in meters). Default 0.15, as the wall
    /// follower's.
    pub breakout_distance: Real,
    /// The wall follower that finds the corner the lanes start from; its offset laps
    /// are not used, nor its own breakout (the boustrophedon's watches every phase).
    pub wall: WallFollowParams,
}

impl Default for BoustrophedonParams {
    fn default() -> Self {
        Self {
            speed: 0.08,
            creep_speed: 0.04,
            slow_threshold: 300,
            stop_threshold: 750,
            diagonal_threshold: 500,
            side_threshold: 700,
            diagonal_clear_threshold: 260,
            side_turn_rate: 0.5,
            lane_spacing: 0.065,
            min_shift_fraction: 0.2,
            heading_gain: 4.0,
            turn_rate: 4.0,
            restart_turn_min: FRAC_PI_2,
            restart_turn_max: PI,
            max_lane_length: 5.0,
            min_wall_run: 0.03,
            square_tolerance: 12,
            square_time: 1.0,
            square_gain: 0.004,
            max_correction: 0.15,
            breakout_cell: 0.03,
            breakout_time: 6.0,
            breakout_distance: 0.15,
            wall: WallFollowParams {
                offset_laps: 0,
                breakout_time: 0.0,
                ..WallFollowParams::default()
            },
        }
    }
}

impl BoustrophedonParams {
    /// Checks every parameter, the wall follower's too.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        sweep_core::check_fields!(self;
            positive: speed, creep_speed, lane_spacing, heading_gain, turn_rate, max_lane_length,
                square_gain, breakout_cell;
            non_negative: square_time, min_wall_run, max_correction, breakout_time,
                breakout_distance, side_turn_rate;
        );
        check(
            "min_shift_fraction",
            self.min_shift_fraction,
            (0.0..=1.0).contains(&self.min_shift_fraction),
            "must be in [0, 1]",
        )?;
        sweep_core::check_fields!(self;
            non_negative: restart_turn_min;
            at_least(restart_turn_min): restart_turn_max;
            above(slow_threshold): stop_threshold;
        );
        self.wall.validate()
    }
}

/// What comes after a turn in place.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Next {
    Lane,
    Shift,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Following a wall until the first inside corner.
    FindCorner,
    /// At the corner: creeping up to the wall ahead before the first turn.
    Approach(Drive),
    /// Squaring up to the wall ahead: the time spent and the filtered difference of
    /// the front sensors; `corner` for the first corner, else a lane end.
    Square {
        elapsed: Real,
        difference: Option<Real>,
        corner: bool,
    },
    /// Turning in place to a lane's or the shift's heading.
    Turning(TurnTo, Next),
    /// Driving a lane.
    Lane { start: Pose },
    /// Shifting one lane over.
    Shift { start: Pose },
    /// A random turn before looking for a new corner.
    Restart(Turn),
    /// Breaking out after no new ground for `breakout_time`, then a new corner search.
    Breakout(Breakout),
}

/// Back-and-forth lanes on odometry, from a corner.
///
/// It first follows a wall (with a [`WallFollow`]) to the first inside corner. There it
/// creeps up to the wall ahead, squares up to it (turns in place until both front
/// sensors read the same) and turns a quarter turn away from the followed wall: the
/// first lane runs along the wall that was ahead. Each lane ends at a wall ahead (front
/// sensors above `stop_threshold`, reached at creep speed) or at a corner of furniture
/// ahead to one side. There the robot squares up again, turns to the shift heading
/// (always away from the first lane), moves one `lane_spacing` over, turns to the
/// opposite lane heading and drives back, so the turns alternate left and right.
///
/// Lane and shift headings are set at the corner on odometry: every turn goes to an
/// absolute odometry heading and the lanes are held on it, so turning errors do not add
/// up. Squaring up at a lane end measures the odometry's heading drift against the wall
/// and corrects all headings by it (when it is small: a slanted face of furniture is
/// ignored). A shift blocked before a fifth of its length means the sweep has reached
/// the far side (or furniture): the robot turns by a random angle and looks for a new
/// corner, and lanes start over from there. Having entered no new cell of a coarse grid
/// on its odometry for [`BoustrophedonParams::breakout_time`], in any phase, it breaks
/// out (a random turn, a straight drive) and looks for a new corner.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_core::{CoveragePercept, CoverageStrategy, Pose};
/// use sweep_coverage::Boustrophedon;
///
/// let mut sweep = Boustrophedon::default();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let clear = [0u16; 8];
/// # let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
/// let p = CoveragePercept { proximity: &clear, layout: &layout, odometry: Pose::default(), bumped: false, time: 0.0, dt: 0.01 };
/// let v = sweep.command(&p, &mut rng);
/// assert_eq!((v.linear, v.angular), (0.08, 0.0)); // looking for a wall: straight on
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Boustrophedon {
    params: BoustrophedonParams,
    phase: Phase,
    baseline: Ambient,
    follower: WallFollow,
    /// The heading of the next lane and of every shift (odometry, radians).
    lane_heading: Real,
    shift_heading: Real,
    /// Lanes driven since the last corner.
    lanes: u64,
    /// Where it has been, for the breakout.
    explored: Explored,
}

impl Default for Boustrophedon {
    fn default() -> Self {
        Self::from_valid(&BoustrophedonParams::default())
    }
}

impl Boustrophedon {
    /// A boustrophedon with `params`.
    ///
    /// # Errors
    ///
    /// As [`BoustrophedonParams::validate`].
    pub fn new(params: BoustrophedonParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self::from_valid(&params))
    }

    fn from_valid(params: &BoustrophedonParams) -> Self {
        let params = *params;
        Self {
            params,
            phase: Phase::FindCorner,
            baseline: ambient(),
            follower: WallFollow::new(params.wall).unwrap_or_default(),
            lane_heading: 0.0,
            shift_heading: 0.0,
            lanes: 0,
            explored: Explored::default(),
        }
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &BoustrophedonParams {
        &self.params
    }

    /// Lanes driven since the lanes last started from a corner.
    #[must_use]
    pub fn lanes(&self) -> u64 {
        self.lanes
    }

    /// Whether the way ahead ends the lane or the shift.
    fn blocked(&self, percept: &CoveragePercept<'_>) -> bool {
        let p = &self.params;
        let (prox, l) = (percept.proximity, percept.layout);
        percept.bumped
            || self.baseline.max_level(prox, l.front()) > p.stop_threshold
            || self.baseline.max_level(prox, l.diagonals()) > p.diagonal_threshold
    }

    /// Straight on along `heading`, slowing near a wall ahead and keeping off walls
    /// beside.
    fn hold(&self, percept: &CoveragePercept<'_>, heading: Real) -> VelocitySetPoint {
        let p = &self.params;
        let (prox, l) = (percept.proximity, percept.layout);
        let near = self.baseline.max_level(prox, l.front()) > p.slow_threshold;
        let v = if near { p.creep_speed } else { p.speed };
        let mut w = p.heading_gain * wrap_angle(heading - percept.odometry.theta);
        // Something close beside the lane (or a face ahead to one side the body would
        // run along within a few millimetres, while no wall is ahead): steer away, and
        // let the lane heading pull only away from it.
        let diagonal = if near {
            u16::MAX
        } else {
            p.diagonal_clear_threshold
        };
        if self.baseline.max_level(prox, l.side_sensor(Side::Right)) > p.side_threshold
            || self.baseline.max_level(prox, l.diagonal(Side::Right)) > diagonal
        {
            w = w.max(0.0) + p.side_turn_rate;
        }
        if self.baseline.max_level(prox, l.side_sensor(Side::Left)) > p.side_threshold
            || self.baseline.max_level(prox, l.diagonal(Side::Left)) > diagonal
        {
            w = w.min(0.0) - p.side_turn_rate;
        }
        VelocitySetPoint::new(v, w.clamp(-p.turn_rate, p.turn_rate))
    }

    /// One tick of squaring up; `None` when done (the phase then is the next turn).
    fn square(
        &mut self,
        percept: &CoveragePercept<'_>,
        elapsed: Real,
        difference: Option<Real>,
        corner: bool,
    ) -> Option<VelocitySetPoint> {
        let p = self.params;
        let (prox, l) = (percept.proximity, percept.layout);
        let pose = percept.odometry;
        let front = |side| self.baseline.max_level(prox, front_half(l, side));
        let raw = f64::from(front(Side::Left)) - f64::from(front(Side::Right));
        // Three-tick low-pass filter against the sensor noise.
        let d = difference.map_or(raw, |d| d + (raw - d) / 3.0);
        let seen = self.baseline.max_level(prox, l.front()) > p.slow_threshold;
        let elapsed = elapsed + percept.dt;
        if seen
            && elapsed <= p.square_time
            && (d.abs() > f64::from(p.square_tolerance) || elapsed < 0.05)
        {
            self.phase = Phase::Square {
                elapsed,
                difference: Some(d),
                corner,
            };
            if d.abs() <= f64::from(p.square_tolerance) {
                return Some(VelocitySetPoint::STOP);
            }
            // Left sensor closer: the robot points right of the wall's normal.
            let w = (p.square_gain * d.abs()).clamp(MIN_TURN_RATE, p.turn_rate);
            return Some(VelocitySetPoint::new(0.0, w.copysign(d)));
        }
        let squared = seen && d.abs() <= f64::from(p.square_tolerance);
        if corner {
            // The wall ahead is the first lane's wall.
            let away = -p.wall.side_sign();
            self.lane_heading = wrap_angle(pose.theta + away * FRAC_PI_2);
            self.shift_heading = wrap_angle(pose.theta + PI);
        } else {
            let error = wrap_angle(pose.theta - self.lane_heading);
            if squared && error.abs() <= p.max_correction {
                self.lane_heading = wrap_angle(self.lane_heading + error);
                self.shift_heading = wrap_angle(self.shift_heading + error);
            }
            self.lane_heading = wrap_angle(self.lane_heading + PI);
        }
        let (heading, next) = if corner {
            (self.lane_heading, Next::Lane)
        } else {
            (self.shift_heading, Next::Shift)
        };
        self.phase = Phase::Turning(TurnTo::new(heading, p.turn_rate, &pose), next);
        None
    }

    fn restart(&mut self, pose: &Pose, rng: &mut dyn RngCore) -> Phase {
        let p = &self.params;
        let side = if rng.random_bool(0.5) {
            Side::Left
        } else {
            Side::Right
        };
        let angle = rng.random_range(p.restart_turn_min..=p.restart_turn_max);
        Phase::Restart(Turn::new(side, angle, p.turn_rate, pose))
    }
}

impl CoverageStrategy for Boustrophedon {
    fn name(&self) -> &'static str {
        "boustrophedon"
    }

    fn reset(&mut self) {
        *self = Self::from_valid(&self.params);
    }

    fn command(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        let p = self.params;
        let pose = percept.odometry;
        let dt = percept.dt;
        self.baseline.update(percept.proximity);
        if self
            .explored
            .stalled(&pose, p.breakout_cell, p.breakout_time, percept.time)
            && !matches!(self.phase, Phase::Breakout(_))
        {
            self.phase = Phase::Breakout(Breakout::new(&pose, p.turn_rate, rng));
        }
        for _ in 0..6 {
            match self.phase {
                Phase::FindCorner => {
                    let corners = self.follower.inside_corners();
                    let followed = self.follower.followed();
                    let v = self.follower.command(percept, rng);
                    if self.follower.inside_corners() == corners || followed < p.min_wall_run {
                        return v;
                    }
                    // An inside corner: the wall ahead is the first lane's wall. The
                    // follower turns away from its wall, so the first lane will head a
                    // quarter turn that way and the shifts straight back.
                    self.lanes = 0;
                    self.phase = Phase::Approach(Drive::new(0.03, p.creep_speed, &pose));
                }
                Phase::Approach(mut drive) => {
                    if !self.blocked(percept) {
                        if let Some(_v) = drive.step(&pose, p.creep_speed, dt) {
                            self.phase = Phase::Approach(drive);
                            return VelocitySetPoint::new(p.creep_speed, 0.0);
                        }
                    }
                    self.phase = Phase::Square {
                        elapsed: 0.0,
                        difference: None,
                        corner: true,
                    };
                }
                Phase::Square {
                    elapsed,
                    difference,
                    corner,
                } => {
                    if let Some(v) = self.square(percept, elapsed, difference, corner) {
                        return v;
                    }
                }
                Phase::Turning(mut turn, next) => {
                    if let Some(v) = turn.step(&pose, p.turn_rate, dt) {
                        self.phase = Phase::Turning(turn, next);
                        return v;
                    }
                    self.phase = match next {
                        Next::Lane => Phase::Lane { start: pose },
                        Next::Shift => Phase::Shift { start: pose },
                    };
                    // Do not check the way ahead again this tick: a lane starts with
                    // the wall it shifted along beside it.
                    let heading = match next {
                        Next::Lane => self.lane_heading,
                        Next::Shift => self.shift_heading,
                    };
                    return self.hold(percept, heading);
                }
                Phase::Lane { start } => {
                    let gone = (pose.x - start.x).hypot(pose.y - start.y);
                    if !self.blocked(percept) && gone < p.max_lane_length {
                        return self.hold(percept, self.lane_heading);
                    }
                    self.lanes += 1;
                    self.phase = Phase::Square {
                        elapsed: 0.0,
                        difference: None,
                        corner: false,
                    };
                }
                Phase::Shift { start } => {
                    let gone = (pose.x - start.x).hypot(pose.y - start.y);
                    if gone >= p.lane_spacing {
                        self.phase = Phase::Turning(
                            TurnTo::new(self.lane_heading, p.turn_rate, &pose),
                            Next::Lane,
                        );
                        continue;
                    }
                    if !self.blocked(percept) {
                        return self.hold(percept, self.shift_heading);
                    }
                    if gone >= p.min_shift_fraction * p.lane_spacing {
                        self.phase = Phase::Turning(
                            TurnTo::new(self.lane_heading, p.turn_rate, &pose),
                            Next::Lane,
                        );
                        continue;
                    }
                    self.phase = self.restart(&pose, rng);
                }
                Phase::Breakout(mut breakout) => {
                    // A wall grazed beside the straight drive blocks it too.
                    let blocked = self.blocked(percept)
                        || self.baseline.sees(
                            percept.proximity,
                            sides(percept.layout),
                            p.side_threshold,
                        );
                    if let Some(v) = breakout.step(
                        &pose,
                        blocked,
                        p.breakout_distance,
                        p.speed,
                        p.turn_rate,
                        dt,
                        rng,
                    ) {
                        self.phase = Phase::Breakout(breakout);
                        return v;
                    }
                    self.follower.restart();
                    self.phase = Phase::FindCorner;
                }
                Phase::Restart(mut turn) => {
                    if let Some(v) = turn.step(&pose, p.turn_rate, dt) {
                        self.phase = Phase::Restart(turn);
                        return v;
                    }
                    self.follower.restart();
                    self.phase = Phase::FindCorner;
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

    use crate::motion::{spoiled, test_percept as percept};

    /// Integrates a set-point on perfect odometry.
    fn step(pose: Pose, v: VelocitySetPoint) -> Pose {
        Pose::new(pose.x, pose.y, pose.theta + v.angular * 0.01).advanced(v.linear * 0.01, 0.0)
    }

    #[test]
    fn lanes_alternate_and_shift_one_spacing_the_same_way() {
        let mut b = Boustrophedon::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let wall_right = [0, 0, 0, 0, 178, 441, 0, 0];
        let ahead = [100, 290, 900, 900, 290, 80, 0, 0];
        let mut pose = Pose::default();
        b.command(&percept(&clear, pose), &mut rng);
        // Following a wall on the right, heading +x, then a wall ahead: a corner.
        for _ in 0..60 {
            let v = b.command(&percept(&wall_right, pose), &mut rng);
            pose = step(pose, v);
        }
        // The corner: it squares up (the front readings are equal) and turns.
        for _ in 0..10 {
            b.command(&percept(&ahead, pose), &mut rng);
        }
        assert!(
            matches!(b.phase, Phase::Turning(_, Next::Lane)),
            "{:?}",
            b.phase
        );
        let first = b.lane_heading;
        assert!(
            (wrap_angle(first - pose.theta) - FRAC_PI_2).abs() < 0.05,
            "{first}"
        );
        assert!((wrap_angle(b.shift_heading - pose.theta).abs() - PI).abs() < 1e-9);
        // Drive: each lane ends after 0.2 m at a synthetic wall ahead.
        let mut lane_ends = Vec::new();
        let mut lane_start: Option<Pose> = None;
        for _ in 0..20_000 {
            let at_wall = match (b.phase, lane_start) {
                (Phase::Lane { start }, _) => {
                    lane_start = Some(start);
                    (pose.x - start.x).hypot(pose.y - start.y) > 0.2
                }
                _ => false,
            };
            let prox = if at_wall { ahead } else { clear };
            let v = b.command(&percept(&prox, pose), &mut rng);
            if at_wall {
                lane_ends.push(pose);
            }
            pose = step(pose, v);
            if lane_ends.len() == 4 {
                break;
            }
        }
        assert_eq!(lane_ends.len(), 4);
        assert_eq!(b.lanes(), 4);
        // Lane ends on the same side are two spacings apart along the shift heading.
        let (s, c) = b.shift_heading.sin_cos();
        let along = |q: &Pose| q.x * c + q.y * s;
        let d = along(&lane_ends[2]) - along(&lane_ends[0]);
        assert!((d - 2.0 * 0.065).abs() < 0.01, "{d}");
        let d = along(&lane_ends[1]) - along(&lane_ends[0]);
        assert!((d - 0.065).abs() < 0.01, "{d}");
    }

    #[test]
    fn a_blocked_shift_restarts_with_a_turn() {
        let mut b = Boustrophedon::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let ahead = [100, 290, 900, 900, 290, 80, 0, 0];
        let pose = Pose::default();
        b.command(&percept(&clear, pose), &mut rng);
        b.phase = Phase::Shift { start: pose };
        b.command(&percept(&ahead, pose), &mut rng);
        assert!(matches!(b.phase, Phase::Restart(_)), "{:?}", b.phase);
    }

    #[test]
    fn no_new_ground_for_the_patience_breaks_out_then_looks_for_a_corner() {
        let mut b = Boustrophedon::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let pose = Pose::default();
        // Held in one place (lanes that go nowhere, a robot wedged): 6 s, then out.
        b.phase = Phase::Lane { start: pose };
        let mut t = 0.0;
        while !matches!(b.phase, Phase::Breakout(_)) {
            let p = CoveragePercept {
                time: t,
                ..percept(&clear, pose)
            };
            b.command(&p, &mut rng);
            t += 0.01;
            assert!(t < 7.0, "no breakout");
        }
        assert!(t > 6.0, "{t}");
        let mut pose = pose;
        for k in 0..1_000 {
            let p = CoveragePercept {
                time: t + f64::from(k) * 0.01,
                ..percept(&clear, pose)
            };
            let v = b.command(&p, &mut rng);
            pose = step(pose, v);
            if matches!(b.phase, Phase::FindCorner) {
                break;
            }
        }
        assert!(matches!(b.phase, Phase::FindCorner), "{:?}", b.phase);
        assert!((pose.x.hypot(pose.y) - 0.15).abs() < 0.01, "{pose:?}");
    }

    #[test]
    fn bad_parameters_are_refused() {
        for p in spoiled::<BoustrophedonParams>(&[
            |p| p.lane_spacing = -0.1,
            |p| p.min_shift_fraction = 2.0,
            |p| p.stop_threshold = 100,
            |p| p.wall.speed = 0.0,
        ]) {
            assert!(matches!(
                Boustrophedon::new(p),
                Err(Error::InvalidParameter(_))
            ));
        }
    }
}
