//! The wall follower as a [`CoverageStrategy`]: the command of each tick.

use crate::motion::Breakout;
use rand::RngCore;
use sweep_core::math::wrap_angle;
use sweep_core::{CoveragePercept, CoverageStrategy, VelocitySetPoint};

use super::{LAP_START_RUN, Mode, WallFollow};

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
