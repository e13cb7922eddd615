//! The paper's algorithm II: the hybrid spiral (§4.3, fig. 6–7).

use crate::error::{Error, check, non_negative};
use crate::motion::{Breakout, Drive, Explored, Turn, ambient, away_from_obstacle, sides};
use rand::{Rng, RngCore};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;
use sweep_core::math::wrap_angle;
use sweep_core::sensor::{Ambient, Side};
use sweep_core::{CoveragePercept, CoverageStrategy, Pose, Real, VelocitySetPoint};

/// The parameters of [`HybridSpiral`]; `docs/coverage.md` justifies the defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HybridSpiralParams {
    /// Forward speed along the spiral and when moving away (in m/s). Default 0.08.
    pub speed: Real,
    /// A front reading more than this above the sensor's learnt ambient level is an
    /// obstacle (counts). Default 250, as for the random walk.
    pub obstacle_threshold: u16,
    /// A reading of a side sensor (the layout's
    /// [`side_sensor`](sweep_core::SensorLayout::side_sensor)s) more than this above its ambient level is an
    /// obstacle too (counts); `None`: only the sensors ahead count, as in the paper.
    /// Default `Some(500)`: about 7 mm from the body. The spiral turns toward its right
    /// side all the time and the move-away drive may run along a wall; the front sensors
    /// alone let both press a flank into a block corner (20 contact steps a run among the
    /// five Table 2 blocks before).
    pub side_threshold: Option<u16>,
    /// "Enough room to spiral": every front, left and right sensor reads at most this above
    /// its ambient level (counts). Default 120: nothing within about 55 mm of a white
    /// surface.
    pub room_threshold: u16,
    /// The radius the spiral starts with (in meters). Default 0.07, the cleaning width:
    /// the first loop sweeps a disc of 105 mm radius without the tight inner loops
    /// (radius under half the width) that only sweep what they swept already.
    pub initial_radius: Real,
    /// How much the radius grows per revolution (in meters). Default 0.065: a little
    /// less than the 70 mm cleaning width, so the lanes touch with a slight overlap.
    pub spacing: Real,
    /// The spiral follows its planned heading on odometry with this time constant (in
    /// seconds; 0 = open loop: the commanded turning rate only). Default 0.05. A robot that
    /// rounds its wheel speeds (a Khepera II to 8 mm/s units) can turn at only a few
    /// rates for a given forward speed, so open loop the radius snaps (to 65, 87, 130,
    /// 260 mm at 80 mm/s) instead of growing; tracking the heading makes it alternate
    /// between the neighbouring reachable rates so that the mean follows the plan (and
    /// corrects motor noise too). The correction is at most `turn_rate`.
    pub heading_time: Real,
    /// How the angle turned away from an obstacle is chosen. Default
    /// [`EscapeTurn::Allotted`]: `escape_angle` every time.
    pub escape_turn: EscapeTurn,
    /// The set angle turned away from an obstacle with [`EscapeTurn::Allotted`] (in
    /// radians). Default 3π/4: more than a quarter turn points the robot back into the
    /// room rather than along the wall.
    pub escape_angle: Real,
    /// Blocked again before the move-away drive is done, turn on the same way until the
    /// way ahead is clear, at most a full turn (`true`), or start a new escape with its
    /// side chosen afresh, as the paper does (`false`). Default `true`: the paper's rule
    /// swung a robot between a block and a wall back and forth between two blocked
    /// headings for good (1.4 % of random arenas stalled 10 s, 0.1 % with this rule).
    pub keep_turning: bool,
    /// The distance moved away before spiralling again (in meters). Default 0.10.
    pub escape_distance: Real,
    /// Turning rate when turning in place (in rad/s). Default 1.5.
    pub turn_rate: Real,
    /// The robot keeps a coarse grid, on its own odometry, of the cells of this side it
    /// has been in (in meters), for the breakout. Default 0.03, as the other
    /// strategies'.
    pub breakout_cell: Real,
    /// Having entered no new cell for this long, the robot breaks out: a random turn
    /// (π/2 to π, either way), straight on `breakout_distance`, then room is looked for
    /// again (in seconds; 0 = never). Default 0, off: a new spiral that starts on swept
    /// ground sweeps its first loops there for several seconds before it reaches new
    /// ground, and breaking it off there cost 2–12 % of the area in the Table 2 arenas
    /// at 5 s; the escape's turning on until the way is clear already keeps the spiral
    /// from being held in pockets.
    pub breakout_time: Real,
    /// The straight drive of a breakout (in meters). Default 0.15: about two body
    /// widths, out of a pocket between a 10 cm piece of furniture and the walls.
    pub breakout_distance: Real,
}

impl Default for HybridSpiralParams {
    fn default() -> Self {
        Self {
            speed: 0.08,
            obstacle_threshold: 250,
            side_threshold: Some(500),
            room_threshold: 120,
            initial_radius: 0.07,
            spacing: 0.065,
            heading_time: 0.05,
            escape_turn: EscapeTurn::Allotted,
            escape_angle: 0.75 * std::f64::consts::PI,
            keep_turning: true,
            escape_distance: 0.10,
            turn_rate: 1.5,
            breakout_cell: 0.03,
            breakout_time: 0.0,
            breakout_distance: 0.15,
        }
    }
}

/// How [`HybridSpiral`] chooses the angle it turns away from an obstacle: the paper's
/// "turns a given direction for a previously allotted angle" (§4.3) read two ways.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum EscapeTurn {
    /// A set angle, allotted once beforehand: [`HybridSpiralParams::escape_angle`].
    Allotted,
    /// An angle drawn uniformly from [min, max] (in radians) at each obstacle: the
    /// "random turning" the paper couples the spiral with.
    Random {
        /// The smallest turn (in radians).
        min: Real,
        /// The largest turn (in radians).
        max: Real,
    },
}

impl HybridSpiralParams {
    /// Algorithm II as the paper's §4.3 has it: spiral when there is room, and at an
    /// obstacle sensed ahead stop, choose the side from the readings, turn, move away and
    /// spiral again; no side threshold (`None`), no turning on when blocked again
    /// (`keep_turning: false`), no breakout. The turn is drawn at random from (0, π]
    /// ([`EscapeTurn::Random`]): the paper couples the spiral with "random turning" and
    /// says both its algorithms "involved random movement", and a turn "for a previously
    /// allotted angle" reads as well as an angle allotted (drawn) before the turn as one
    /// set in advance; the range is the random walk's ([`RandomWalkParams::paper`]), as
    /// the paper says the spiral avoids obstacles "likewise to algorithm I". For the set
    /// angle reading use `EscapeTurn::Allotted` (3π/4). Values the paper does not give
    /// (speed, thresholds, radii, distances) are ours.
    ///
    /// [`RandomWalkParams::paper`]: crate::RandomWalkParams::paper
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_coverage::{EscapeTurn, HybridSpiral, HybridSpiralParams};
    /// let p = HybridSpiralParams::paper();
    /// assert!(p.side_threshold.is_none() && !p.keep_turning);
    /// assert!(matches!(p.escape_turn, EscapeTurn::Random { .. }));
    /// let allotted = HybridSpiralParams { escape_turn: EscapeTurn::Allotted, ..p };
    /// assert!(HybridSpiral::new(allotted).is_ok());
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        Self {
            side_threshold: None,
            escape_turn: EscapeTurn::Random {
                min: 0.0,
                max: std::f64::consts::PI,
            },
            keep_turning: false,
            breakout_time: 0.0,
            ..Self::default()
        }
    }

    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        sweep_core::check_fields!(self;
            positive: speed, initial_radius;
            non_negative: spacing, heading_time, escape_angle;
        );
        if let EscapeTurn::Random { min, max } = self.escape_turn {
            non_negative("escape_turn min", min)?;
            check(
                "escape_turn max",
                max,
                max >= min,
                "must be >= escape_turn min",
            )?;
        }
        sweep_core::check_fields!(self;
            non_negative: escape_distance;
            positive: turn_rate, breakout_cell;
            non_negative: breakout_time, breakout_distance;
        );
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum State {
    /// Looking for room: straight on.
    Forward,
    /// Spiralling clockwise (the paper's right-hand side) at this radius, the planned
    /// heading now (on odometry, in radians).
    Spiral { radius: Real, heading: Real },
    /// Turning away from an obstacle.
    Turning(Turn),
    /// Blocked again before getting away: turning on the same way until the way ahead
    /// is clear, at most a full turn (radians turned so far, last heading).
    Clearing {
        side: Side,
        turned: Real,
        last: Real,
    },
    /// Moving away before spiralling again.
    Away(Drive),
    /// Breaking out after no new ground for `breakout_time`.
    Breakout(Breakout),
}

/// Algorithm II of the paper: if there is room, spiral outward clockwise with a growing
/// radius until an obstacle is sensed; then stop, choose the side away from it from the
/// readings, turn by a set angle (or, with [`EscapeTurn::Random`], a random one), move
/// away for a set distance, and spiral again. Without room it drives straight on until
/// there is room or an obstacle. By default (beyond the paper) a side sensor close to a
/// wall counts as an obstacle too, and an obstacle met again before the escape drive is
/// done makes it turn on the same way until the way ahead is clear;
/// [`HybridSpiralParams::paper`] turns both off.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_core::{CoveragePercept, CoverageStrategy, Pose};
/// use sweep_coverage::HybridSpiral;
///
/// let mut spiral = HybridSpiral::default();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let clear = [0u16; 8];
/// # let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
/// let p = CoveragePercept { proximity: &clear, layout: &layout, odometry: Pose::default(), bumped: false, time: 0.0, dt: 0.01 };
/// let v = spiral.command(&p, &mut rng);
/// assert!(v.linear > 0.0 && v.angular < 0.0); // room: spiral clockwise
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct HybridSpiral {
    params: HybridSpiralParams,
    state: State,
    baseline: Ambient,
    /// The side of the last escape turn while the robot has not yet got away (its
    /// escape drive not completed): a new obstacle then turns the same way again.
    escaping: Option<Side>,
    /// Where it has been, for the breakout.
    explored: Explored,
}

impl Default for HybridSpiral {
    fn default() -> Self {
        Self {
            params: HybridSpiralParams::default(),
            state: State::Forward,
            baseline: ambient(),
            escaping: None,
            explored: Explored::default(),
        }
    }
}

impl HybridSpiral {
    /// A hybrid spiral with `params`.
    ///
    /// # Errors
    ///
    /// As [`HybridSpiralParams::validate`].
    pub fn new(params: HybridSpiralParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self {
            params,
            state: State::Forward,
            baseline: ambient(),
            escaping: None,
            explored: Explored::default(),
        })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &HybridSpiralParams {
        &self.params
    }

    /// The radius the spiral is planned at now (in meters), when spiralling.
    #[cfg(test)]
    fn planned_radius(&self) -> Option<Real> {
        match self.state {
            State::Spiral { radius, .. } => Some(radius),
            _ => None,
        }
    }

    /// One tick along the Archimedean spiral: the radius grows by `spacing` per
    /// revolution, i.e. dr = spacing / 2π per radian turned, and a tick turns v·dt / r.
    /// `heading` is where the plan points now; the command adds the heading error over
    /// `heading_time` to the planned rate.
    fn spiral(&mut self, radius: Real, heading: Real, pose: &Pose, dt: Real) -> VelocitySetPoint {
        let p = &self.params;
        let rate = -p.speed / radius;
        let correction = if p.heading_time > 0.0 {
            (wrap_angle(heading - pose.theta) / p.heading_time.max(dt))
                .clamp(-p.turn_rate, p.turn_rate)
        } else {
            0.0
        };
        let turned = p.speed * dt / radius;
        self.state = State::Spiral {
            radius: radius + p.spacing / TAU * turned,
            heading: wrap_angle(heading + rate * dt),
        };
        VelocitySetPoint::new(p.speed, rate + correction)
    }
}

impl CoverageStrategy for HybridSpiral {
    fn name(&self) -> &'static str {
        "hybrid spiral"
    }

    fn reset(&mut self) {
        self.state = State::Forward;
        self.baseline.clear();
        self.escaping = None;
        self.explored = Explored::default();
    }

    fn command(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        let p = self.params;
        let pose = percept.odometry;
        self.baseline.update(percept.proximity);
        let blocked = percept.bumped
            || self.baseline.sees(
                percept.proximity,
                percept.layout.ahead(),
                p.obstacle_threshold,
            )
            || p.side_threshold.is_some_and(|threshold| {
                self.baseline
                    .sees(percept.proximity, sides(percept.layout), threshold)
            });
        if self
            .explored
            .stalled(&pose, p.breakout_cell, p.breakout_time, percept.time)
            && !matches!(self.state, State::Breakout(_))
        {
            self.escaping = None;
            self.state = State::Breakout(Breakout::new(&pose, p.turn_rate, rng));
        }
        if let State::Breakout(breakout) = &mut self.state {
            let step = breakout.step(
                &pose,
                blocked,
                p.breakout_distance,
                p.speed,
                p.turn_rate,
                percept.dt,
                rng,
            );
            if let Some(v) = step {
                return v;
            }
            self.state = State::Forward;
        }
        if let State::Turning(turn) = &mut self.state {
            if let Some(v) = turn.step(&pose, p.turn_rate, percept.dt) {
                return v;
            }
            self.state = State::Away(Drive::new(p.escape_distance, p.speed, &pose));
        }
        if let State::Clearing { side, turned, last } = &mut self.state {
            *turned += wrap_angle(pose.theta - *last).abs();
            *last = pose.theta;
            if blocked && *turned < TAU {
                return VelocitySetPoint::new(0.0, side.sign() * p.turn_rate);
            }
            self.state = State::Away(Drive::new(p.escape_distance, p.speed, &pose));
        }
        if let State::Away(drive) = &mut self.state {
            if !blocked {
                if let Some(v) = drive.step(&pose, p.speed, percept.dt) {
                    return v;
                }
                // Got away: the next obstacle chooses its side afresh.
                self.escaping = None;
            }
            self.state = State::Forward;
        }
        if blocked {
            if let Some(side) = self.escaping.filter(|_| p.keep_turning) {
                // Blocked again before getting away: turn on the same way until the way
                // is clear; another set angle, or a side chosen afresh, swung a robot
                // between a block and a wall back and forth between two blocked
                // headings for good.
                self.state = State::Clearing {
                    side,
                    turned: 0.0,
                    last: pose.theta,
                };
                return VelocitySetPoint::new(0.0, side.sign() * p.turn_rate);
            }
            let side = away_from_obstacle(percept.proximity, percept.layout);
            self.escaping = Some(side);
            let angle = match p.escape_turn {
                EscapeTurn::Allotted => p.escape_angle,
                EscapeTurn::Random { min, max } => rng.random_range(min..=max),
            };
            let mut turn = Turn::new(side, angle, p.turn_rate, &pose);
            let v = turn
                .step(&pose, p.turn_rate, percept.dt)
                .unwrap_or(VelocitySetPoint::STOP);
            self.state = State::Turning(turn);
            return v;
        }
        let room = !self.baseline.sees(
            percept.proximity,
            percept.layout.forward(),
            p.room_threshold,
        );
        match self.state {
            State::Spiral { radius, heading } => self.spiral(radius, heading, &pose, percept.dt),
            _ if room => self.spiral(p.initial_radius, pose.theta, &pose, percept.dt),
            _ => {
                self.state = State::Forward;
                VelocitySetPoint::new(p.speed, 0.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::PI;
    use sweep_core::Pose;

    use crate::motion::test_percept as percept;

    #[test]
    fn in_the_open_the_radius_grows_by_the_spacing_per_turn() {
        let mut s = HybridSpiral::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let mut turned = 0.0;
        let mut radius = 0.0;
        let mut pose = Pose::default();
        for _ in 0..20_000 {
            let v = s.command(&percept(&clear, pose), &mut rng);
            assert!(v.linear > 0.0 && v.angular < 0.0);
            pose.theta += v.angular * 0.01;
            turned += -v.angular * 0.01;
            radius = v.linear / -v.angular;
            if turned >= 4.0 * std::f64::consts::TAU {
                break;
            }
        }
        // After four revolutions: r0 + 4 × spacing.
        let p = HybridSpiralParams::default();
        let expected = p.initial_radius + 4.0 * p.spacing;
        assert!((radius - expected).abs() < 0.01, "{radius} vs {expected}");
    }

    #[test]
    fn a_heading_behind_the_plan_is_made_up() {
        // Odometry that does not turn (a robot whose wheels are rounded to one rate):
        // the command turns faster than planned to catch up, by at most `turn_rate`.
        let mut s = HybridSpiral::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let p = HybridSpiralParams::default();
        let first = s.command(&percept(&clear, Pose::default()), &mut rng);
        assert!((first.angular + p.speed / p.initial_radius).abs() < 1e-9);
        for k in 1..100 {
            let v = s.command(&percept(&clear, Pose::default()), &mut rng);
            // the planned rate now: the radius has grown a little
            let planned = -p.speed / s.planned_radius().expect("spiralling");
            let extra = planned - v.angular;
            assert!(extra > 0.0 && extra <= p.turn_rate + 0.01, "{k}: {extra}");
            if k > 20 {
                assert!(extra > 0.5 * p.turn_rate, "{k}: {extra}");
            }
        }
        // Open loop: the planned rate alone.
        let mut open = HybridSpiral::new(HybridSpiralParams {
            heading_time: 0.0,
            ..p
        })
        .unwrap();
        for _ in 0..100 {
            let v = open.command(&percept(&clear, Pose::default()), &mut rng);
            assert!(v.angular > -p.speed / p.initial_radius - 1e-9);
        }
    }

    #[test]
    fn an_obstacle_makes_it_turn_away_then_move_away_then_spiral_again() {
        let mut s = HybridSpiral::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let right_wall = [0, 0, 100, 400, 600, 700, 0, 0];
        let clear = [0u16; 8];
        let mut pose = Pose::default();
        s.command(&percept(&clear, pose), &mut rng); // learns the ambient levels
        let v = s.command(&percept(&right_wall, pose), &mut rng);
        assert_eq!(v.linear, 0.0);
        assert!(v.angular > 0.0, "turns left, away from the right-hand wall");
        // Turn (perfect odometry), then the straight escape, then a new spiral.
        let mut phases = vec!["turn"];
        let mut v = v;
        for _ in 0..10_000 {
            pose.theta += v.angular * 0.01;
            pose = pose.advanced(v.linear * 0.01, 0.0);
            v = s.command(&percept(&clear, pose), &mut rng);
            let phase = if v.linear == 0.0 {
                "turn"
            } else if v.angular == 0.0 {
                "away"
            } else {
                "spiral"
            };
            if phases.last() != Some(&phase) {
                phases.push(phase);
            }
            if phase == "spiral" {
                break;
            }
        }
        assert_eq!(phases, ["turn", "away", "spiral"]);
        assert!(
            (pose.theta - 0.75 * std::f64::consts::PI).abs() < 0.03,
            "{}",
            pose.theta
        );
    }

    #[test]
    fn blocked_again_before_getting_away_it_turns_on_the_same_way_until_clear() {
        let mut s = HybridSpiral::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let right_wall = [0, 0, 100, 400, 600, 700, 0, 0];
        let left_wall = [700, 600, 400, 100, 0, 0, 0, 0];
        let mut pose = Pose::default();
        s.command(&percept(&clear, pose), &mut rng);
        // Wall on the right: the escape turns left.
        let mut v = s.command(&percept(&right_wall, pose), &mut rng);
        assert!(v.angular > 0.0);
        // Finish the turn, then meet a wall on the left at once: the old rule turned
        // right, back toward the first wall; now it turns on left, until clear.
        for _ in 0..1_000 {
            pose.theta += v.angular * 0.01;
            v = s.command(&percept(&clear, pose), &mut rng);
            if v.linear > 0.0 {
                break;
            }
        }
        assert!(v.linear > 0.0 && v.angular == 0.0, "moving away: {v:?}");
        for _ in 0..50 {
            let v = s.command(&percept(&left_wall, pose), &mut rng);
            assert!(v.linear == 0.0 && v.angular > 0.0, "{v:?}");
            pose.theta += v.angular * 0.01;
        }
        // Clear: it moves away.
        let v = s.command(&percept(&clear, pose), &mut rng);
        assert!(v.linear > 0.0 && v.angular == 0.0, "{v:?}");
    }

    #[test]
    fn circling_on_old_ground_breaks_out() {
        // A spiral held to a 3 cm circle on odometry (the robot going round in a
        // pocket): the breakout, when on, turns in place after 5 s without a new cell.
        let mut s = HybridSpiral::new(HybridSpiralParams {
            breakout_time: 5.0,
            ..HybridSpiralParams::default()
        })
        .unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let mut first_stop = None;
        for k in 0..1_000 {
            let a = f64::from(k) * 0.05;
            let pose = Pose::new(0.03 * a.sin(), 0.03 * (1.0 - a.cos()), -a);
            let p = CoveragePercept {
                time: f64::from(k) * 0.01,
                ..percept(&clear, pose)
            };
            if s.command(&p, &mut rng).linear == 0.0 {
                first_stop = Some(p.time);
                break;
            }
        }
        let t = first_stop.expect("a breakout");
        assert!((5.0..6.3).contains(&t), "{t}");
        assert!(matches!(s.state, State::Breakout(_)));
    }

    #[test]
    fn without_room_it_goes_straight_after_the_escape() {
        let mut s = HybridSpiral::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        // A wall close on the left: no obstacle ahead, but no room to spiral.
        let near_side = [200, 0, 0, 0, 0, 0, 0, 0];
        let ahead = [0, 0, 600, 600, 0, 0, 0, 0];
        let mut pose = Pose::default();
        s.command(&percept(&clear, pose), &mut rng);
        let mut v = s.command(&percept(&ahead, pose), &mut rng);
        let mut straight = 0;
        for _ in 0..2_000 {
            pose.theta += v.angular * 0.01;
            pose = pose.advanced(v.linear * 0.01, 0.0);
            v = s.command(&percept(&near_side, pose), &mut rng);
            if v.linear > 0.0 {
                assert_eq!(v.angular, 0.0, "no spiral without room");
                straight += 1;
            }
        }
        assert!(straight > 1_000);
    }

    /// The angles of the escape turns of `s` at a wall met again and again, on perfect
    /// odometry, and the sides (+1 left) turned.
    fn escapes(s: &mut HybridSpiral, rng: &mut ChaCha8Rng, n: usize) -> Vec<(f64, f64)> {
        let clear = [0u16; 8];
        let wall = [0, 300, 600, 600, 300, 0, 0, 0];
        let mut pose = Pose::default();
        s.command(&percept(&clear, pose), rng);
        let mut out = Vec::new();
        for _ in 0..n {
            let mut v = s.command(&percept(&wall, pose), rng);
            let mut turned = 0.0;
            for _ in 0..10_000 {
                if v.linear > 0.0 {
                    break;
                }
                pose.theta += v.angular * 0.01;
                turned += v.angular * 0.01;
                v = s.command(&percept(&clear, pose), rng);
            }
            out.push((turned.abs(), turned.signum()));
        }
        out
    }

    #[test]
    fn the_paper_variant_turns_a_random_angle_and_chooses_afresh_when_blocked_again() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        // Blocked again at once each time (before the move-away drive is done).
        let mut paper = HybridSpiral::new(HybridSpiralParams::paper()).unwrap();
        let turns = escapes(&mut paper, &mut rng, 200);
        let angles: Vec<f64> = turns.iter().map(|t| t.0).collect();
        let mean = angles.iter().sum::<f64>() / angles.len() as f64;
        assert!((mean - 0.5 * PI).abs() < 0.2, "{mean}");
        assert!(angles.iter().any(|&a| a < 0.5) && angles.iter().any(|&a| a > 2.6));
        // Every escape is a new one: a turn of at most π, never the turning-on.
        assert!(angles.iter().all(|&a| a <= PI + 0.03), "{angles:?}");
        // Ours: the first escape turns the set angle, the next ones turn on the same way.
        let mut ours = HybridSpiral::default();
        let turns = escapes(&mut ours, &mut rng, 3);
        assert!((turns[0].0 - 0.75 * PI).abs() < 0.03, "{turns:?}");
        assert!(turns.iter().all(|t| t.1 == turns[0].1), "{turns:?}");
        // The allotted reading of the paper: the set angle every time.
        let mut allotted = HybridSpiral::new(HybridSpiralParams {
            escape_turn: EscapeTurn::Allotted,
            ..HybridSpiralParams::paper()
        })
        .unwrap();
        let turns = escapes(&mut allotted, &mut rng, 5);
        assert!(
            turns.iter().all(|t| (t.0 - 0.75 * PI).abs() < 0.03),
            "{turns:?}"
        );
    }

    #[test]
    fn the_paper_variant_ignores_a_close_side_sensor() {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let side = [0, 0, 0, 0, 0, 700, 0, 0];
        for (params, stops) in [
            (HybridSpiralParams::default(), true),
            (HybridSpiralParams::paper(), false),
        ] {
            let mut s = HybridSpiral::new(params).unwrap();
            s.command(&percept(&clear, Pose::default()), &mut rng);
            let v = s.command(&percept(&side, Pose::default()), &mut rng);
            assert_eq!(v.linear == 0.0, stops, "{params:?}");
        }
    }

    #[test]
    fn a_bad_random_range_is_refused() {
        let p = HybridSpiralParams {
            escape_turn: EscapeTurn::Random { min: 1.0, max: 0.5 },
            ..HybridSpiralParams::paper()
        };
        assert!(HybridSpiral::new(p).is_err());
    }
}
