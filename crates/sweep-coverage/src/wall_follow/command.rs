//! The wall follower as a [`CoverageStrategy`]: the command of each tick, one method
//! a mode.

use crate::motion::{Breakout, Turn};
use rand::RngCore;
use sweep_core::math::wrap_angle;
use sweep_core::sensor::SensorLayout;
use sweep_core::wall::WallLaw;
use sweep_core::{CoveragePercept, CoverageStrategy, Pose, Real, VelocitySetPoint};

use super::{LAP_START_RUN, Mode, WallFollow};

impl CoverageStrategy for WallFollow {
    fn name(&self) -> &'static str {
        "wall follow"
    }

    fn reset(&mut self) {
        *self = Self::with(self.params);
    }

    fn command(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        let tick = self.read(percept);
        let p = self.params;
        let pose = tick.pose;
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
        // Each mode either gives a set-point or moves to another mode and goes round
        // again (at most a few times per tick).
        for _ in 0..6 {
            let v = match self.mode {
                Mode::Seek => self.seek(&tick),
                Mode::Inside => self.inside(&tick),
                Mode::Follow => self.follow(&tick),
                Mode::Corner { start, turned } => self.corner(&tick, start, turned),
                Mode::Offset { next } => self.offset_lap(&tick, next, rng),
                Mode::Breakout(breakout) => self.break_out(&tick, breakout, rng),
                Mode::Leave(turn) => Some(self.turn_to_leave(&tick, turn)),
            };
            if let Some(v) = v {
                return v;
            }
        }
        VelocitySetPoint::STOP
    }
}

/// What one tick reads, for the modes.
struct Tick<'a> {
    /// The pose now (odometry).
    pose: Pose,
    /// The pose of the previous tick.
    last: Pose,
    /// The tick's length (in seconds).
    dt: Real,
    /// The proximity readings.
    prox: &'a [u16],
    /// Where the sensors are.
    layout: &'a SensorLayout,
    /// Whether the bumper is pressed.
    bumped: bool,
    /// The reading on the following side.
    y: u16,
    /// The highest reading ahead.
    ahead: u16,
    /// Whether the other side reads the way as narrowing.
    narrow: bool,
    /// Whether the turn away from the wall may end.
    turning_clear: bool,
}

impl WallFollow {
    /// Reads the tick's percept: updates the baseline and the lap record and sums up
    /// what the modes need.
    fn read<'a>(&mut self, percept: &CoveragePercept<'a>) -> Tick<'a> {
        let p = self.params;
        let pose = percept.odometry;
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
        Tick {
            pose,
            last,
            dt: percept.dt,
            prox,
            layout,
            bumped: percept.bumped,
            y,
            ahead,
            narrow,
            turning_clear,
        }
    }

    /// Seeking a wall: straight on until one is found.
    fn seek(&mut self, t: &Tick<'_>) -> Option<VelocitySetPoint> {
        let p = self.params;
        // Sensors 0 and 5 too: a wall grazed on either side is a wall.
        let found = t.bumped
            || self
                .baseline
                .sees(t.prox, t.layout.forward(), p.find_threshold);
        if found {
            self.mode = Mode::Inside;
            return None;
        }
        if t.y > p.target / 2 {
            self.run = 0.0;
            self.mode = Mode::Follow;
            return None;
        }
        Some(VelocitySetPoint::new(p.speed, 0.0))
    }

    /// Turning away from the wall in place until the way is clear.
    fn inside(&mut self, t: &Tick<'_>) -> Option<VelocitySetPoint> {
        let p = self.params;
        if !t.turning_clear || t.bumped {
            return Some(WallLaw::turn_away(p.side, p.turn_rate));
        }
        self.mode = Mode::Follow;
        self.filtered = None;
        self.run = 0.0;
        None
    }

    /// Following the wall at the target reading.
    fn follow(&mut self, t: &Tick<'_>) -> Option<VelocitySetPoint> {
        let p = self.params;
        let (pose, last) = (t.pose, t.last);
        let diagonal = self.baseline.max_level(t.prox, p.side.sensors(t.layout).1);
        if t.ahead > p.front_threshold || t.narrow || t.bumped {
            self.corners += 1;
            self.mode = Mode::Inside;
            return None;
        }
        self.run += (pose.x - last.x).hypot(pose.y - last.y);
        if self.lap.origin.is_none() && self.run >= LAP_START_RUN {
            self.lap.start(pose);
        }
        if t.y < p.lost_threshold {
            self.mode = Mode::Corner {
                start: pose,
                turned: 0.0,
            };
            return None;
        }
        // The controller runs either way, so that its filter keeps up.
        let v = self.pd(f64::from(t.y), f64::from(diagonal), t.dt);
        if diagonal > p.corner_threshold {
            // A corner ahead beside the body: turn away in place until the
            // diagonal sensor reads less, then follow on.
            return Some(WallLaw::turn_away(p.side, p.turn_rate));
        }
        Some(v)
    }

    /// Round an outside corner: a little ahead, then an arc toward the lost wall.
    fn corner(&mut self, t: &Tick<'_>, start: Pose, turned: Real) -> Option<VelocitySetPoint> {
        let p = self.params;
        let (pose, last) = (t.pose, t.last);
        if t.ahead > p.front_threshold || t.narrow || t.bumped {
            self.mode = Mode::Inside;
            return None;
        }
        if t.y > 2 * p.lost_threshold {
            self.mode = Mode::Follow;
            self.filtered = None;
            self.run = 0.0;
            return None;
        }
        let gone = (pose.x - start.x).hypot(pose.y - start.y);
        if gone < p.corner_advance && turned == 0.0 {
            return Some(VelocitySetPoint::new(p.speed, 0.0));
        }
        let turned = turned + wrap_angle(pose.theta - last.theta).abs();
        if turned > p.max_search_turn {
            self.lap.origin = None;
            self.mode = Mode::Seek;
            return None;
        }
        self.mode = Mode::Corner {
            start,
            turned: turned.max(1e-9),
        };
        // The arc is not capped at a turning rate.
        Some(WallLaw::arc_toward(
            p.side,
            p.speed,
            p.corner_radius,
            Real::INFINITY,
        ))
    }

    /// Along an offset lap, further in; then the next one, or leave.
    fn offset_lap(
        &mut self,
        t: &Tick<'_>,
        mut next: usize,
        rng: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint> {
        let p = self.params;
        let pose = t.pose;
        let (near_side, _) = p.side.sensors(t.layout);
        if t.bumped
            || t.narrow
            || self
                .baseline
                .sees(t.prox, t.layout.ahead(), p.front_threshold)
            || self.baseline.max_level(t.prox, near_side) > p.side_touch_threshold
        {
            // A wall on the way: follow it, a new lap.
            self.lap.origin = None;
            self.mode = Mode::Inside;
            return None;
        }
        if let Some(v) = self.pursue(&pose, &mut next) {
            self.mode = Mode::Offset { next };
            return Some(v);
        }
        // The offset lap is done: the next one, or leave.
        let path = self.offset_path(self.offset + 1);
        if self.offset < p.offset_laps && path.len() >= 10 {
            self.offset += 1;
            self.offset_path = path;
            self.mode = Mode::Offset {
                next: self.nearest_start(&pose),
            };
            return None;
        }
        self.mode = self.leave(&pose, rng);
        None
    }

    /// Breaking out of cells gone round too often: a random turn and a drive.
    fn break_out(
        &mut self,
        t: &Tick<'_>,
        mut breakout: Breakout,
        rng: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint> {
        let p = self.params;
        let blocked = t.bumped
            || self
                .baseline
                .sees(t.prox, t.layout.forward(), p.front_threshold);
        if let Some(v) = breakout.step(
            &t.pose,
            blocked,
            p.breakout_distance,
            p.speed,
            p.turn_rate,
            t.dt,
            rng,
        ) {
            self.mode = Mode::Breakout(breakout);
            return Some(v);
        }
        self.mode = Mode::Seek;
        None
    }

    /// Turning away from what was followed, then straight on to seek another wall.
    fn turn_to_leave(&mut self, t: &Tick<'_>, mut turn: Turn) -> VelocitySetPoint {
        let p = self.params;
        if let Some(v) = turn.step(&t.pose, p.turn_rate, t.dt) {
            self.mode = Mode::Leave(turn);
            return v;
        }
        self.mode = Mode::Seek;
        // Straight on: the wall just left must not count as found.
        VelocitySetPoint::new(p.speed, 0.0)
    }
}
