//! Priority 2: escape from a trap.

use crate::error::{Error, check};
use crate::motion::Drive;
use rand::Rng;
use rand_core::RngCore;
use serde::{Deserialize, Serialize};
use sweep_core::motion::Turn;
use sweep_core::sensor::Side;
use sweep_core::{Behaviour, BehaviourPercept, Point2, Real, VelocitySetPoint};

/// Pose samples kept over the trap window.
const SAMPLES: usize = 9;
/// Bump times kept (the most `trap_bumps` may be).
const MAX_BUMPS: usize = 8;

/// The parameters of [`Escape`]; `docs/behaviour.md` explains the defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EscapeParams {
    /// The window over which progress is judged (in seconds). Default 6.
    pub window: Real,
    /// Trapped when, while trying to move for a whole window, the pose estimate stayed
    /// within this many body radii of where it is. Default 0.5.
    pub trap_radii: Real,
    /// Trapped after this many separate bumps within one window (1..=8). Default 3.
    pub trap_bumps: usize,
    /// The escape first backs up this many body radii. Default 0.5.
    pub back_radii: Real,
    /// Backing speed as a fraction of the top speed. Default 0.3.
    pub back_fraction: Real,
    /// Then it turns by an angle drawn uniformly from [min, max] (in radians) to a random
    /// side. Default [π/2, π].
    pub turn_min: Real,
    /// See `turn_min`.
    pub turn_max: Real,
    /// Turning rate (in rad/s). Default 1.5.
    pub turn_rate: Real,
    /// The robot counts as trying to move when its last command's linear speed is above
    /// this fraction of the top speed, or its turn rate above 0.2 rad/s. Default 0.05.
    pub trying_fraction: Real,
}

impl Default for EscapeParams {
    fn default() -> Self {
        Self {
            window: 6.0,
            trap_radii: 0.5,
            trap_bumps: 3,
            back_radii: 0.5,
            back_fraction: 0.3,
            turn_min: std::f64::consts::FRAC_PI_2,
            turn_max: std::f64::consts::PI,
            turn_rate: 1.5,
            trying_fraction: 0.05,
        }
    }
}

impl EscapeParams {
    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        sweep_core::check_fields!(self; positive: window, trap_radii;);
        check(
            "trap_bumps",
            self.trap_bumps as Real,
            (1..=MAX_BUMPS).contains(&self.trap_bumps),
            "must be in 1..=8",
        )?;
        sweep_core::check_fields!(self;
            non_negative: back_radii;
            fraction: back_fraction;
            non_negative: turn_min;
            at_least(turn_min): turn_max;
            positive: turn_rate;
            non_negative: trying_fraction;
        );
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Watching,
    Backing(Drive),
    Turning(Turn),
}

/// Escape from a trap: when the robot has been trying to move for a whole window but its
/// pose estimate has stayed put (a corner, a gap it cannot pass, two behaviours undoing
/// each other), or when it bumps again and again, back up and turn by a seeded random
/// angle to a random side. Silent while watching.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_behaviour::Escape;
/// use sweep_core::{Behaviour, BehaviourPercept, Goal, Pose, VelocitySetPoint};
/// let mut escape = Escape::default();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// // Pushing forward against something for 7 s without moving: a trap.
/// let mut said = None;
/// for k in 0..350 {
///     let p = BehaviourPercept {
///         proximity: &[0; 8], layout: sweep_core::SensorLayout::empty(), pose: Pose::default(), bumped: false, bump_bearing: None,
///         time: f64::from(k) * 0.02, dt: 0.02, goal: &Goal::Stop, radius: 0.17, max_speed: 0.3,
///         last_command: VelocitySetPoint::new(0.2, 0.0),
///     };
///     said = said.or(escape.opinion(&p, &mut rng));
/// }
/// assert!(said.unwrap().linear < 0.0); // backing up
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Escape {
    params: EscapeParams,
    phase: Phase,
    samples: [(Real, Point2); SAMPLES],
    sample_count: usize,
    next_sample: usize,
    since: Option<Real>,
    bumps: [Real; MAX_BUMPS],
    bump_count: usize,
    was_bumped: bool,
    escapes: u64,
}

validated_constructors!(Escape, EscapeParams);

impl Escape {
    fn with(params: EscapeParams) -> Self {
        Self {
            params,
            phase: Phase::Watching,
            samples: [(0.0, Point2::origin()); SAMPLES],
            sample_count: 0,
            next_sample: 0,
            since: None,
            bumps: [0.0; MAX_BUMPS],
            bump_count: 0,
            was_bumped: false,
            escapes: 0,
        }
    }

    /// How many escapes this behaviour has started since it was made.
    #[must_use]
    pub fn escapes(&self) -> u64 {
        self.escapes
    }

    fn forget(&mut self) {
        self.sample_count = 0;
        self.next_sample = 0;
        self.since = None;
        self.bump_count = 0;
    }

    /// Records the pose and bumps; whether the robot is trapped.
    fn trapped(&mut self, percept: &BehaviourPercept<'_>) -> bool {
        let p = &self.params;
        let now = percept.time;
        let here = percept.pose.position();
        // Bumps: count rising edges within the window.
        if percept.bumped && !self.was_bumped {
            if self.bump_count == MAX_BUMPS {
                self.bumps.copy_within(1.., 0);
                self.bump_count -= 1;
            }
            self.bumps[self.bump_count] = now;
            self.bump_count += 1;
        }
        self.was_bumped = percept.bumped;
        let recent = self.bumps[..self.bump_count]
            .iter()
            .filter(|&&t| now - t <= p.window)
            .count();
        if recent >= p.trap_bumps {
            return true;
        }
        // No progress while trying to move.
        let c = percept.last_command;
        let trying =
            c.linear.abs() > p.trying_fraction * percept.max_speed || c.angular.abs() > 0.2;
        if !trying {
            self.sample_count = 0;
            self.since = None;
            return false;
        }
        let since = *self.since.get_or_insert(now);
        let period = p.window / (SAMPLES - 1) as Real;
        let due = self.sample_count == 0
            || now - self.samples[(self.next_sample + SAMPLES - 1) % SAMPLES].0 >= period;
        if due {
            self.samples[self.next_sample] = (now, here);
            self.next_sample = (self.next_sample + 1) % SAMPLES;
            self.sample_count = (self.sample_count + 1).min(SAMPLES);
        }
        if now - since < p.window {
            return false;
        }
        let reach = p.trap_radii * percept.radius;
        self.samples[..self.sample_count]
            .iter()
            .filter(|(t, _)| now - t <= p.window + period)
            .all(|(_, q)| (q - here).norm() <= reach)
    }
}

impl Behaviour for Escape {
    fn name(&self) -> &'static str {
        "escape"
    }

    fn reset(&mut self) {
        self.phase = Phase::Watching;
        self.forget();
        self.was_bumped = false;
    }

    fn opinion(
        &mut self,
        percept: &BehaviourPercept<'_>,
        rng: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint> {
        if !percept.is_valid() {
            return None;
        }
        let p = self.params;
        loop {
            match &mut self.phase {
                Phase::Watching => {
                    if !self.trapped(percept) {
                        return None;
                    }
                    self.escapes += 1;
                    self.forget();
                    self.phase = Phase::Backing(Drive::new(
                        p.back_radii * percept.radius,
                        -p.back_fraction * percept.max_speed,
                        0.0,
                        &percept.pose,
                    ));
                }
                Phase::Backing(drive) => {
                    // A bump behind ends the backing at once.
                    let rear_bump = percept.bumped
                        && percept
                            .bump_bearing
                            .is_some_and(|b| b.abs() > std::f64::consts::FRAC_PI_2);
                    match drive.step(&percept.pose, percept.dt) {
                        Some(v) if !rear_bump => return Some(v),
                        _ => {
                            let angle = rng.random_range(p.turn_min..=p.turn_max);
                            let side = if rng.random_bool(0.5) {
                                Side::Left
                            } else {
                                Side::Right
                            };
                            self.phase =
                                Phase::Turning(Turn::new(side, angle, p.turn_rate, &percept.pose));
                        }
                    }
                }
                Phase::Turning(turn) => {
                    if let Some(v) = turn.step(&percept.pose, p.turn_rate, percept.dt) {
                        return Some(v);
                    }
                    self.phase = Phase::Watching;
                    self.forget();
                    return None;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use sweep_core::{Goal, Pose};

    fn percept(
        k: u32,
        pose: Pose,
        bumped: bool,
        command: VelocitySetPoint,
    ) -> BehaviourPercept<'static> {
        BehaviourPercept {
            proximity: &[0; 8],
            layout: sweep_core::SensorLayout::empty(),
            pose,
            bumped,
            bump_bearing: bumped.then_some(0.0),
            time: f64::from(k) * 0.02,
            dt: 0.02,
            goal: &Goal::Stop,
            radius: 0.035,
            max_speed: 0.1,
            last_command: command,
        }
    }

    #[test]
    fn a_moving_robot_is_not_trapped() {
        let mut e = Escape::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for k in 0..1000 {
            let pose = Pose::new(f64::from(k) * 0.0016, 0.0, 0.0);
            let v = e.opinion(
                &percept(k, pose, false, VelocitySetPoint::new(0.08, 0.0)),
                &mut rng,
            );
            assert_eq!(v, None);
        }
    }

    #[test]
    fn a_waiting_robot_is_not_trapped() {
        let mut e = Escape::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for k in 0..1000 {
            assert_eq!(
                e.opinion(
                    &percept(k, Pose::default(), false, VelocitySetPoint::STOP),
                    &mut rng
                ),
                None
            );
        }
    }

    #[test]
    fn repeated_bumps_trigger_an_escape_then_a_seeded_turn() {
        let run = |seed| {
            let mut e = Escape::default();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let mut out = Vec::new();
            let mut pose = Pose::default();
            for k in 0..400 {
                let bumped = matches!(k, 10 | 30 | 50);
                if let Some(v) = e.opinion(
                    &percept(k, pose, bumped, VelocitySetPoint::new(0.08, 0.0)),
                    &mut rng,
                ) {
                    pose = Pose::new(pose.x, pose.y, pose.theta + v.angular * 0.02)
                        .advanced(v.linear * 0.02, 0.0);
                    out.push(v);
                }
            }
            (out, e.escapes())
        };
        let (a, n) = run(5);
        assert_eq!(n, 1);
        assert!(a[0].linear < 0.0);
        assert!(a.iter().any(|v| v.angular != 0.0));
        assert_eq!(run(5).0, a);
    }
}
