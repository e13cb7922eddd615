//! Wall following (edge cleaning): find a wall, follow it at a set distance on one side,
//! around inside and outside corners, and after a lap sweep offset laps further in.
//!
//! [`WallFollow`] and its controller's parts are here; the [`WallFollowParams`] and
//! [`WallSide`] are in `params`, the modes and the lap record in `mode`, and the
//! `CoverageStrategy` implementation (the command of each tick) in `command`.

mod command;
mod mode;
mod params;
#[cfg(test)]
mod tests;

use mode::{Lap, Mode};
pub use params::{WallFollowParams, WallSide};

use crate::error::Error;
use crate::motion::{Explored, Turn, ambient};
use rand::Rng;
use rand::RngCore;
use std::f64::consts::{FRAC_PI_2, PI};
use sweep_core::math::wrap_angle;
use sweep_core::sensor::{Ambient, SensorLayout};
use sweep_core::{Pose, Real, VelocitySetPoint};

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

sweep_core::validated_constructors!(WallFollow, WallFollowParams, Error);

impl WallFollow {
    fn with(params: WallFollowParams) -> Self {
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
        *self = Self::with(self.params);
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
        let away = -self.params.side.toward();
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
        let toward = p.side.toward();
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

    /// The follow controller's set-point for side reading `y` and diagonal reading
    /// `diagonal`: the shared [`WallLaw`](sweep_core::wall::WallLaw) with the rate of
    /// the low-pass filtered reading; no turn toward the wall while the diagonal reads
    /// it ending ahead.
    fn pd(&mut self, y: Real, diagonal: Real, dt: Real) -> VelocitySetPoint {
        let p = self.params;
        let alpha = dt / (p.filter_time + dt);
        let previous = self.filtered.unwrap_or(y);
        let filtered = previous + alpha * (y - previous);
        self.filtered = Some(filtered);
        let rate = (filtered - previous) / dt.max(1e-9);
        // The wall ends ahead (an outside corner): no turn toward it until it is lost.
        let toward_allowed = diagonal >= f64::from(p.wall_end_threshold);
        p.law().follow(p.side, y, rate, toward_allowed)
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
