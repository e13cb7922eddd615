//! Controllers: what turns a robot's percepts into a motion command each step.

use rand::{Rng, RngCore};
use serde::{Deserialize, Serialize};
use sweep_core::sensor::Side;
use sweep_core::{ContactEvent, Pose, Real, VelocitySetPoint, WheelSpeeds};

/// What a controller knows at the start of a step (never the true pose).
#[derive(Debug, Clone, Copy)]
pub struct Percept<'a> {
    /// The robot's index in the simulation.
    pub robot: usize,
    /// Simulated time (in seconds).
    pub time: Real,
    /// The step length (in seconds).
    pub dt: Real,
    /// The last proximity readings (raw counts, higher = closer).
    pub proximity: &'a [u16],
    /// Where the sensors are ([`Robot::sensor_layout`](sweep_core::Robot::sensor_layout)).
    pub layout: &'a sweep_core::SensorLayout,
    /// The odometry pose.
    pub odometry: Pose,
    /// The bumps of the last step.
    pub contacts: &'a [ContactEvent],
    /// The robot's wheel base (in meters).
    pub wheel_base: Real,
    /// The robot's fastest wheel speed (in m/s).
    pub max_wheel_speed: Real,
}

/// A motion command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Command {
    /// Wheel speeds (in m/s).
    Wheels(WheelSpeeds),
    /// A velocity set-point.
    Velocity(VelocitySetPoint),
}

impl Command {
    /// The wheel speeds of the command for a robot of `wheel_base` meters.
    #[must_use]
    pub fn wheel_speeds(&self, wheel_base: Real) -> WheelSpeeds {
        match self {
            Self::Wheels(w) => *w,
            Self::Velocity(v) => v.to_wheel_speeds(wheel_base),
        }
    }
}

/// Chooses a command from a percept each step. Randomness comes only from `rng`, a
/// seeded stream of the controller's own.
pub trait Controller {
    /// The command for this step.
    fn command(&mut self, percept: &Percept<'_>, rng: &mut dyn RngCore) -> Command;
}

impl<T: Controller + ?Sized> Controller for Box<T> {
    fn command(&mut self, percept: &Percept<'_>, rng: &mut dyn RngCore) -> Command {
        (**self).command(percept, rng)
    }
}

/// A test double: replays a list of commands, one per step, then repeats the last (or
/// stops if the list is empty).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scripted {
    commands: Vec<Command>,
    next: usize,
}

impl Scripted {
    /// Replays `commands`.
    #[must_use]
    pub fn new(commands: Vec<Command>) -> Self {
        Self { commands, next: 0 }
    }
}

impl Controller for Scripted {
    fn command(&mut self, _: &Percept<'_>, _: &mut dyn RngCore) -> Command {
        let c = self
            .commands
            .get(self.next)
            .or(self.commands.last())
            .copied()
            .unwrap_or(Command::Wheels(WheelSpeeds::default()));
        self.next += 1;
        c
    }
}

/// Bump-and-turn: drive straight until a bump or a front sensor reads above a threshold,
/// then turn on the spot away from the nearer side by a random angle, and go on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BumpAndTurn {
    /// Forward speed (in m/s).
    pub speed: Real,
    /// Wheel speed while turning (in m/s).
    pub turn_speed: Real,
    /// A reading of any of the sensors 0–5 above this (in counts) means an obstacle.
    pub threshold: u16,
    /// The smallest turn (in radians).
    pub min_turn: Real,
    /// The largest turn (in radians).
    pub max_turn: Real,
    /// Time left in the current turn (in seconds) and its sign (+1 left).
    #[serde(skip)]
    turning: Option<(Real, Real)>,
}

impl Default for BumpAndTurn {
    /// 80 mm/s forward (10 Khepera units), turning at 40 mm/s per wheel by 60°–180°,
    /// obstacle above 400 counts (about 25 mm from a white wall).
    fn default() -> Self {
        Self {
            speed: 0.08,
            turn_speed: 0.04,
            threshold: 400,
            min_turn: 60f64.to_radians(),
            max_turn: 180f64.to_radians(),
            turning: None,
        }
    }
}

impl Controller for BumpAndTurn {
    fn command(&mut self, p: &Percept<'_>, rng: &mut dyn RngCore) -> Command {
        if let Some((left, sign)) = self.turning {
            if left > 0.0 {
                self.turning = Some((left - p.dt, sign));
                let w = self.turn_speed * sign;
                return Command::Wheels(WheelSpeeds::new(-w, w));
            }
            self.turning = None;
        }
        // the sensors of the robot's published layout (a Khepera's 0–5 forward, 0–2 left
        // half, 3–5 right half); a reading the robot does not give counts as nothing seen
        let reading = |i: usize| p.proximity.get(i).copied().unwrap_or(0);
        let blocked =
            !p.contacts.is_empty() || p.layout.forward().any(|i| reading(i) > self.threshold);
        if blocked {
            let sum = |side| -> u32 { p.layout.half(side).map(|i| u32::from(reading(i))).sum() };
            let (left, right) = (sum(Side::Left), sum(Side::Right));
            let sign = if left > right { -1.0 } else { 1.0 };
            let (lo, hi) = (
                self.min_turn.min(self.max_turn),
                self.max_turn.max(self.min_turn),
            );
            let angle = if hi > lo {
                rng.random_range(lo..hi)
            } else {
                lo
            };
            let omega = 2.0 * self.turn_speed.abs() / p.wheel_base;
            let time = if omega > 0.0 { angle / omega } else { 0.0 };
            self.turning = Some((time - p.dt, sign));
            let w = self.turn_speed * sign;
            return Command::Wheels(WheelSpeeds::new(-w, w));
        }
        Command::Wheels(WheelSpeeds::new(self.speed, self.speed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// A Khepera II's published layout.
    fn khepera_layout() -> &'static sweep_core::SensorLayout {
        static LAYOUT: std::sync::OnceLock<sweep_core::SensorLayout> = std::sync::OnceLock::new();
        LAYOUT.get_or_init(|| {
            sweep_khepera::KheperaParams::khepera_ii()
                .ir
                .layout()
                .expect("the Khepera's layout is valid")
        })
    }

    fn percept<'a>(proximity: &'a [u16], contacts: &'a [ContactEvent]) -> Percept<'a> {
        Percept {
            robot: 0,
            time: 0.0,
            dt: 0.01,
            proximity,
            layout: khepera_layout(),
            odometry: Pose::default(),
            contacts,
            wheel_base: 0.052,
            max_wheel_speed: 1.0,
        }
    }

    #[test]
    fn turns_away_from_the_obstacle_then_goes_on() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut c = BumpAndTurn::default();
        let clear = [0; 8];
        assert_eq!(
            c.command(&percept(&clear, &[]), &mut rng),
            Command::Wheels(WheelSpeeds::new(0.08, 0.08))
        );
        // Obstacle on the left: turn right (left wheel forward).
        let left = [900, 600, 500, 100, 0, 0, 0, 0];
        let Command::Wheels(w) = c.command(&percept(&left, &[]), &mut rng) else {
            panic!("wheels expected");
        };
        assert!(w.left > 0.0 && w.right < 0.0);
        let mut steps = 0;
        while c.command(&percept(&clear, &[]), &mut rng)
            != Command::Wheels(WheelSpeeds::new(0.08, 0.08))
        {
            steps += 1;
            assert!(steps < 1000);
        }
        // 60°–180° at 2 × 0.04 / 0.052 rad/s: 0.68 s to 2.04 s.
        assert!((60..=210).contains(&steps), "{steps}");
        // a robot that publishes no sensors turns only on a bump
        let mut blind = BumpAndTurn::default();
        let mut p = percept(&left, &[]);
        p.layout = sweep_core::SensorLayout::empty();
        assert_eq!(
            blind.command(&p, &mut rng),
            Command::Wheels(WheelSpeeds::new(0.08, 0.08))
        );
    }

    #[test]
    fn scripted_replays() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let a = Command::Wheels(WheelSpeeds::new(0.1, 0.1));
        let b = Command::Velocity(VelocitySetPoint::new(0.0, 1.0));
        let mut s = Scripted::new(vec![a, b]);
        let p = percept(&[], &[]);
        assert_eq!(s.command(&p, &mut rng), a);
        assert_eq!(s.command(&p, &mut rng), b);
        assert_eq!(s.command(&p, &mut rng), b);
        assert_eq!(b.wheel_speeds(0.1), WheelSpeeds::new(-0.05, 0.05));
    }
}
