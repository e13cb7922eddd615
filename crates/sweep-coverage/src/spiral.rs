//! The paper's algorithm II: the hybrid spiral (§4.3, fig. 6–7).

use crate::error::{Error, check};
use crate::motion::{Baseline, Drive, Turn, away_from_obstacle};
use rand::RngCore;
use serde::{Deserialize, Serialize};
use sweep_core::{CoveragePercept, CoverageStrategy, Real, VelocitySetPoint};

/// The parameters of [`HybridSpiral`]; `docs/coverage.md` justifies the defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HybridSpiralParams {
    /// Forward speed along the spiral and when moving away (in m/s). Default 0.08.
    pub speed: Real,
    /// A front reading more than this above the sensor's learnt ambient level is an
    /// obstacle (counts). Default 250, as for the random walk.
    pub obstacle_threshold: u16,
    /// "Enough room to spiral": every sensor in `room_sensors` reads at most this above
    /// its ambient level (counts). Default 120: nothing within about 55 mm of a white
    /// surface.
    pub room_threshold: u16,
    /// The sensors that watch ahead. Default 1, 2, 3, 4.
    pub front_sensors: [usize; 4],
    /// The sensors that must be quiet to start a spiral. Default 0..=5 (all but the
    /// rear ones).
    pub room_sensors: [usize; 6],
    /// Left and right sensors compared to choose the side. Default 0, 1, 2 and 3, 4, 5.
    pub left_sensors: [usize; 3],
    /// See `left_sensors`.
    pub right_sensors: [usize; 3],
    /// The radius the spiral starts with (in meters). Default 0.07, the cleaning width:
    /// the first loop sweeps a disc of 105 mm radius without the tight inner loops
    /// (radius under half the width) that only sweep what they swept already.
    pub initial_radius: Real,
    /// How much the radius grows per revolution (in meters). Default 0.065: a little
    /// less than the 70 mm cleaning width, so the lanes touch with a slight overlap.
    pub spacing: Real,
    /// The set angle turned away from an obstacle (in radians). Default 3π/4: more than
    /// a quarter turn points the robot back into the room rather than along the wall.
    pub escape_angle: Real,
    /// The distance moved away before spiralling again (in meters). Default 0.10.
    pub escape_distance: Real,
    /// Turning rate when turning in place (in rad/s). Default 1.5.
    pub turn_rate: Real,
}

impl Default for HybridSpiralParams {
    fn default() -> Self {
        Self {
            speed: 0.08,
            obstacle_threshold: 250,
            room_threshold: 120,
            front_sensors: [1, 2, 3, 4],
            room_sensors: [0, 1, 2, 3, 4, 5],
            left_sensors: [0, 1, 2],
            right_sensors: [3, 4, 5],
            initial_radius: 0.07,
            spacing: 0.065,
            escape_angle: 0.75 * std::f64::consts::PI,
            escape_distance: 0.10,
            turn_rate: 1.5,
        }
    }
}

impl HybridSpiralParams {
    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        check("speed", self.speed, self.speed > 0.0, "must be positive")?;
        check(
            "initial_radius",
            self.initial_radius,
            self.initial_radius > 0.0,
            "must be positive",
        )?;
        check("spacing", self.spacing, self.spacing >= 0.0, "must be >= 0")?;
        check(
            "escape_angle",
            self.escape_angle,
            self.escape_angle >= 0.0,
            "must be >= 0",
        )?;
        check(
            "escape_distance",
            self.escape_distance,
            self.escape_distance >= 0.0,
            "must be >= 0",
        )?;
        check(
            "turn_rate",
            self.turn_rate,
            self.turn_rate > 0.0,
            "must be positive",
        )
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum State {
    /// Looking for room: straight on.
    Forward,
    /// Spiralling clockwise (the paper's right-hand side) at this radius.
    Spiral { radius: Real },
    /// Turning away from an obstacle.
    Turning(Turn),
    /// Moving away before spiralling again.
    Away(Drive),
}

/// Algorithm II of the paper: if there is room, spiral outward clockwise with a growing
/// radius until an obstacle is sensed; then stop, choose the side away from it from the
/// readings, turn by a set angle, move away for a set distance, and spiral again.
/// Without room it drives straight on until there is room or an obstacle.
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
/// let p = CoveragePercept { proximity: &clear, odometry: Pose::default(), bumped: false, time: 0.0, dt: 0.01 };
/// let v = spiral.command(&p, &mut rng);
/// assert!(v.linear > 0.0 && v.angular < 0.0); // room: spiral clockwise
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct HybridSpiral {
    params: HybridSpiralParams,
    state: State,
    baseline: Baseline,
}

impl Default for HybridSpiral {
    fn default() -> Self {
        Self {
            params: HybridSpiralParams::default(),
            state: State::Forward,
            baseline: Baseline::default(),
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
            baseline: Baseline::default(),
        })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &HybridSpiralParams {
        &self.params
    }
}

impl CoverageStrategy for HybridSpiral {
    fn name(&self) -> String {
        "hybrid spiral".to_owned()
    }

    fn reset(&mut self) {
        self.state = State::Forward;
        self.baseline.clear();
    }

    fn command(
        &mut self,
        percept: &CoveragePercept<'_>,
        _rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        let p = self.params;
        let pose = percept.odometry;
        self.baseline.update(percept.proximity);
        let blocked = percept.bumped
            || self
                .baseline
                .sees(percept.proximity, &p.front_sensors, p.obstacle_threshold);
        if let State::Turning(turn) = &mut self.state {
            if let Some(v) = turn.step(&pose, p.turn_rate, percept.dt) {
                return v;
            }
            self.state = State::Away(Drive::new(p.escape_distance, p.speed, &pose));
        }
        if let State::Away(drive) = &mut self.state {
            if !blocked {
                if let Some(v) = drive.step(&pose, p.speed, percept.dt) {
                    return v;
                }
            }
            self.state = State::Forward;
        }
        if blocked {
            let side = away_from_obstacle(percept.proximity, &p.left_sensors, &p.right_sensors);
            let mut turn = Turn::new(side, p.escape_angle, p.turn_rate, &pose);
            let v = turn
                .step(&pose, p.turn_rate, percept.dt)
                .unwrap_or(VelocitySetPoint::STOP);
            self.state = State::Turning(turn);
            return v;
        }
        let room = !self
            .baseline
            .sees(percept.proximity, &p.room_sensors, p.room_threshold);
        match self.state {
            State::Spiral { radius } => {
                // Archimedean spiral: the radius grows by `spacing` per revolution, i.e.
                // dr = spacing / 2π per radian turned, and a tick turns v·dt / r.
                let turned = p.speed * percept.dt / radius;
                let next = radius + p.spacing / std::f64::consts::TAU * turned;
                self.state = State::Spiral { radius: next };
                VelocitySetPoint::new(p.speed, -p.speed / radius)
            }
            _ if room => {
                self.state = State::Spiral {
                    radius: p.initial_radius,
                };
                VelocitySetPoint::new(p.speed, -p.speed / p.initial_radius)
            }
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
    use sweep_core::Pose;

    fn percept(proximity: &[u16], pose: Pose) -> CoveragePercept<'_> {
        CoveragePercept {
            proximity,
            odometry: pose,
            bumped: false,
            time: 0.0,
            dt: 0.01,
        }
    }

    #[test]
    fn in_the_open_the_radius_grows_by_the_spacing_per_turn() {
        let mut s = HybridSpiral::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let mut turned = 0.0;
        let mut radius = 0.0;
        for _ in 0..20_000 {
            let v = s.command(&percept(&clear, Pose::default()), &mut rng);
            assert!(v.linear > 0.0 && v.angular < 0.0);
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
}
