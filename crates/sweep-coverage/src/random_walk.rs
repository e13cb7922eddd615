//! The paper's algorithm I: random walk (§4.3, fig. 4–5).

use crate::error::Error;
use crate::motion::{Turn, ambient, away_from_obstacle};
use rand::Rng;
use rand::RngCore;
use serde::{Deserialize, Serialize};
use sweep_core::{Ambient, CoveragePercept, CoverageStrategy, Real, VelocitySetPoint};

/// The parameters of [`RandomWalk`]; `docs/coverage.md` justifies the defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RandomWalkParams {
    /// Forward speed (in m/s). Default 0.08 (10 Khepera speed units).
    pub speed: Real,
    /// A front sensor reading more than this above its ambient level means "obstacle
    /// closer than the threshold distance" (counts). Default 250: about 32 mm from a
    /// white wall on the K-Team calibration, far above the noise. Each sensor's ambient
    /// level (20–150 counts on a real robot) is learnt as the smallest reading it gave.
    pub obstacle_threshold: u16,
    /// The random turn is drawn uniformly from [min, max] (in radians). Default
    /// [π/6, π]: never a glancing turn that re-meets the wall at once, at most a U-turn.
    pub turn_min: Real,
    /// See `turn_min`.
    pub turn_max: Real,
    /// Turning rate (in rad/s). Default 1.5.
    pub turn_rate: Real,
}

impl Default for RandomWalkParams {
    fn default() -> Self {
        Self {
            speed: 0.08,
            obstacle_threshold: 250,
            turn_min: std::f64::consts::FRAC_PI_6,
            turn_max: std::f64::consts::PI,
            turn_rate: 1.5,
        }
    }
}

impl RandomWalkParams {
    /// Algorithm I as the paper's §4.3 has it: the random turn drawn from the whole
    /// range (0, π] of turns away from the obstacle, since the paper says only that "by
    /// generating a random number [the robot] decides how much to turn"; the rest as
    /// [`Default`] (the paper gives no speed, threshold or turning rate). Our default
    /// turns at least π/6, so that the robot does not re-meet the same wall at once.
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_coverage::{RandomWalk, RandomWalkParams};
    /// let p = RandomWalkParams::paper();
    /// assert_eq!((p.turn_min, p.turn_max), (0.0, std::f64::consts::PI));
    /// assert!(RandomWalk::new(p).is_ok());
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        Self {
            turn_min: 0.0,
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
            positive: speed, turn_rate;
            non_negative: turn_min;
            at_least(turn_min): turn_max;
        );
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum State {
    Forward,
    Turning(Turn),
}

/// Algorithm I of the paper: drive forward until an obstacle is closer than the
/// threshold (or a bump), stop, compare the left and right readings to choose the side
/// away from it, turn by a random angle, go on.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_core::{CoveragePercept, CoverageStrategy, Pose};
/// use sweep_coverage::RandomWalk;
///
/// let mut walk = RandomWalk::default();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let clear = [0u16; 8];
/// # let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
/// let p = CoveragePercept { proximity: &clear, layout: &layout, odometry: Pose::default(), bumped: false, time: 0.0, dt: 0.01 };
/// let v = walk.command(&p, &mut rng);
/// assert_eq!((v.linear, v.angular), (0.08, 0.0)); // nothing ahead: straight on
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RandomWalk {
    params: RandomWalkParams,
    state: State,
    baseline: Ambient,
}

impl Default for RandomWalk {
    fn default() -> Self {
        Self {
            params: RandomWalkParams::default(),
            state: State::Forward,
            baseline: ambient(),
        }
    }
}

impl RandomWalk {
    /// A random walk with `params`.
    ///
    /// # Errors
    ///
    /// As [`RandomWalkParams::validate`].
    pub fn new(params: RandomWalkParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self {
            params,
            state: State::Forward,
            baseline: ambient(),
        })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &RandomWalkParams {
        &self.params
    }
}

impl CoverageStrategy for RandomWalk {
    fn name(&self) -> &'static str {
        "random walk"
    }

    fn reset(&mut self) {
        self.state = State::Forward;
        self.baseline.clear();
    }

    fn command(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        let p = &self.params;
        self.baseline.update(percept.proximity);
        if let State::Turning(turn) = &mut self.state {
            if let Some(v) = turn.step(&percept.odometry, p.turn_rate, percept.dt) {
                return v;
            }
            self.state = State::Forward;
        }
        let blocked = percept.bumped
            || self.baseline.sees(
                percept.proximity,
                percept.layout.ahead(),
                p.obstacle_threshold,
            );
        if !blocked {
            return VelocitySetPoint::new(p.speed, 0.0);
        }
        let side = away_from_obstacle(percept.proximity, percept.layout);
        let angle = rng.random_range(p.turn_min..=p.turn_max);
        let mut turn = Turn::new(side, angle, p.turn_rate, &percept.odometry);
        let v = turn
            .step(&percept.odometry, p.turn_rate, percept.dt)
            .unwrap_or(VelocitySetPoint::STOP);
        self.state = State::Turning(turn);
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use sweep_core::Pose;

    use crate::motion::test_percept as percept;

    #[test]
    fn an_obstacle_on_the_left_makes_it_turn_right_then_go_on() {
        let mut walk = RandomWalk::default();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut pose = Pose::default();
        let clear = [0u16; 8];
        // The first tick, in the open, teaches it each sensor's ambient level.
        assert_eq!(walk.command(&percept(&clear, pose), &mut rng).linear, 0.08);
        let left_wall = [600, 500, 400, 100, 0, 0, 0, 0];
        let v = walk.command(&percept(&left_wall, pose), &mut rng);
        assert_eq!(v.linear, 0.0);
        assert!(v.angular < 0.0);
        // Integrate the turn on perfect odometry until it ends.
        let mut ticks = 0;
        loop {
            pose.theta += v.angular.min(0.0) * 0.01;
            let v = walk.command(&percept(&clear, pose), &mut rng);
            ticks += 1;
            if v.linear > 0.0 {
                break;
            }
            assert!(v.angular < 0.0 && ticks < 1000);
        }
        let turned = -pose.theta;
        assert!(
            (std::f64::consts::FRAC_PI_6 - 0.02..=std::f64::consts::PI + 0.02).contains(&turned),
            "{turned}"
        );
    }

    /// The angle of the turn the walk makes at a wall, on perfect odometry.
    fn turn_at_wall(walk: &mut RandomWalk, rng: &mut ChaCha8Rng) -> f64 {
        let wall = [0, 300, 600, 600, 300, 0, 0, 0];
        let clear = [0u16; 8];
        let mut pose = Pose::default();
        walk.command(&percept(&clear, pose), rng);
        let mut v = walk.command(&percept(&wall, pose), rng);
        for _ in 0..10_000 {
            if v.linear > 0.0 {
                break;
            }
            pose.theta += v.angular * 0.01;
            v = walk.command(&percept(&clear, pose), rng);
        }
        pose.theta.abs()
    }

    #[test]
    fn the_same_seed_gives_the_same_turns_and_another_seed_others() {
        let angles = |seed| {
            let mut walk = RandomWalk::default();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            (0..5)
                .map(|_| turn_at_wall(&mut walk, &mut rng))
                .collect::<Vec<_>>()
        };
        assert_eq!(angles(7), angles(7));
        assert_ne!(angles(7), angles(8));
        // The turns really are spread over [π/6, π].
        let many: Vec<f64> = {
            let mut walk = RandomWalk::default();
            let mut rng = ChaCha8Rng::seed_from_u64(1);
            (0..200)
                .map(|_| turn_at_wall(&mut walk, &mut rng))
                .collect()
        };
        let mean = many.iter().sum::<f64>() / many.len() as f64;
        let expected = 0.5 * (std::f64::consts::FRAC_PI_6 + std::f64::consts::PI);
        assert!((mean - expected).abs() < 0.15, "{mean} vs {expected}");
    }

    #[test]
    fn bad_parameters_are_refused() {
        let p = RandomWalkParams {
            turn_max: 0.1,
            ..RandomWalkParams::default()
        };
        assert!(RandomWalk::new(p).is_err());
    }
}
