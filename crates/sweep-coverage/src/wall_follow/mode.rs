//! What the wall follower is doing, and the record of its lap.

use crate::motion::{Breakout, Turn};
use sweep_core::math::wrap_angle;
use sweep_core::{Pose, Real};

/// What the wall follower is doing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Mode {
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
pub(super) struct Lap {
    pub(super) origin: Option<Pose>,
    pub(super) length: Real,
    pub(super) turned: Real,
    /// Odometry poses every centimetre.
    pub(super) path: Vec<Pose>,
}

impl Lap {
    pub(super) fn start(&mut self, pose: Pose) {
        self.origin = Some(pose);
        self.length = 0.0;
        self.turned = 0.0;
        self.path.clear();
        self.path.push(pose);
    }

    pub(super) fn record(&mut self, last: &Pose, pose: &Pose) {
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
