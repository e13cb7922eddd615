//! Small motion primitives the strategies share: turning in place by an angle and
//! driving straight for a distance, both measured on odometry; and the watch on where
//! the robot has been ([`Explored`]) with the [`Breakout`] it triggers.

use rand::{Rng, RngCore};
use std::collections::HashSet;
use std::f64::consts::{FRAC_PI_2, PI};
use sweep_core::math::wrap_angle;
pub(crate) use sweep_core::motion::Turn;
use sweep_core::sensor::{Ambient, SensorLayout, Side};
use sweep_core::{Pose, Real, VelocitySetPoint};

/// Chooses the side away from the obstacle: compares the raw readings of the sensors
/// that look left of the robot's axis with those that look right
/// ([`SensorLayout::half`]) and turns away from the larger sum; ties turn left.
pub(crate) fn away_from_obstacle(proximity: &[u16], layout: &SensorLayout) -> Side {
    let sum = |side| -> u32 {
        layout
            .half(side)
            .filter_map(|i| proximity.get(i))
            .map(|&v| u32::from(v))
            .sum()
    };
    if sum(Side::Left) > sum(Side::Right) {
        Side::Right
    } else {
        Side::Left
    }
}

/// The side sensor of each side ([`SensorLayout::side_sensor`]): left, then right.
pub(crate) fn sides(layout: &SensorLayout) -> impl Iterator<Item = usize> {
    layout
        .side_sensor(Side::Left)
        .into_iter()
        .chain(layout.side_sensor(Side::Right))
}

/// The front sensors that look to `side` of the robot's axis (for a Khepera II: 2 on
/// the left, 3 on the right).
pub(crate) fn front_half(layout: &SensorLayout, side: Side) -> impl Iterator<Item = usize> {
    layout.half(side).filter(|i| layout.front().contains(i))
}

/// Driving straight for `distance` meters, tracked on odometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Drive {
    start: Pose,
    distance: Real,
    elapsed: Real,
    budget: Real,
}

impl Drive {
    pub(crate) fn new(distance: Real, speed: Real, pose: &Pose) -> Self {
        Self {
            start: *pose,
            distance,
            elapsed: 0.0,
            budget: 2.0 * distance / speed + 0.5,
        }
    }

    pub(crate) fn step(&mut self, pose: &Pose, speed: Real, dt: Real) -> Option<VelocitySetPoint> {
        let done = ((pose.x - self.start.x).powi(2) + (pose.y - self.start.y).powi(2)).sqrt();
        self.elapsed += dt;
        if done >= self.distance || self.elapsed > self.budget {
            return None;
        }
        Some(VelocitySetPoint::new(speed, 0.0))
    }
}

/// The highest ambient level a strategy learns for a sensor (in counts): the Khepera
/// II's background offsets are at most 150 counts (20–150, `KHEPERA.md`). The level is
/// the smallest reading seen, which the 20-count noise soon pulls below the true
/// offset; the cap only matters when the first readings already see something (a
/// robot started beside a wall), and there it keeps the wall from being taken for the
/// background.
pub const MAX_AMBIENT: u16 = 150;

/// A strategy's ambient learner: levels capped at [`MAX_AMBIENT`].
pub(crate) fn ambient() -> Ambient {
    Ambient::new(MAX_AMBIENT)
}

/// Turning in place to an absolute odometry heading (in radians), the short way round;
/// it gives up after twice the time it should take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TurnTo {
    heading: Real,
    elapsed: Real,
    budget: Real,
}

impl TurnTo {
    /// A turn from `pose` to `heading` at `rate` rad/s.
    pub(crate) fn new(heading: Real, rate: Real, pose: &Pose) -> Self {
        let angle = wrap_angle(heading - pose.theta).abs();
        Self {
            heading,
            elapsed: 0.0,
            budget: 2.0 * angle / rate + 0.5,
        }
    }

    /// The set-point for this tick, or `None` when the heading is reached.
    pub(crate) fn step(&mut self, pose: &Pose, rate: Real, dt: Real) -> Option<VelocitySetPoint> {
        let error = wrap_angle(self.heading - pose.theta);
        self.elapsed += dt;
        if error.abs() <= 0.5 * rate * dt || self.elapsed > self.budget {
            return None;
        }
        let w = rate.min(error.abs() / dt.max(1e-9));
        Some(VelocitySetPoint::new(0.0, w.copysign(error)))
    }
}

/// Where the robot has been, on its own odometry: the cells of a coarse square grid its
/// centre has entered, and when it last entered one it had not been in. A strategy that
/// has entered no new cell for a while is going round in circles (lapping a piece of
/// furniture, held in a pocket between furniture and a wall, re-running old lanes) and
/// breaks out. It sees only the odometry, never the true pose or the coverage grid.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Explored {
    visited: HashSet<(i64, i64)>,
    /// The cell of the last visit (in `visited`): the robot stays in one for many ticks,
    /// and a cell already visited needs no lookup.
    last: Option<(i64, i64)>,
    /// When a new cell was last entered, or the clock last restarted (in seconds).
    last_new: Option<Real>,
}

impl Explored {
    /// Marks the cell of side `cell` (in meters) under `pose` as visited at `time` and
    /// returns the time since a new cell was last entered (in seconds).
    pub(crate) fn visit(&mut self, pose: &Pose, cell: Real, time: Real) -> Real {
        let key = (
            (pose.x / cell).floor() as i64,
            (pose.y / cell).floor() as i64,
        );
        let new = self.last != Some(key) && self.visited.insert(key);
        self.last = Some(key);
        if new || self.last_new.is_none() {
            self.last_new = Some(time);
        }
        time - self.last_new.unwrap_or(time)
    }

    /// Whether `patience` seconds (> 0; 0 turns the watch off) have gone by at `time`
    /// without a new cell; if so the clock restarts, so the next alarm comes no sooner
    /// than `patience` later.
    pub(crate) fn stalled(&mut self, pose: &Pose, cell: Real, patience: Real, time: Real) -> bool {
        let idle = self.visit(pose, cell, time);
        let stalled = patience > 0.0 && idle >= patience;
        if stalled {
            self.last_new = Some(time);
        }
        stalled
    }

    /// How many cells have been visited.
    #[cfg(test)]
    fn len(&self) -> usize {
        self.visited.len()
    }
}

/// How many random turns a breakout tries when the way ahead is blocked at once.
pub(crate) const BREAKOUT_TRIES: u32 = 6;

/// Breaking out of a place the robot keeps going round: a turn in place by a random
/// angle of π/2 to π to a random side, then straight on for a distance. A drive blocked
/// before a third of the distance turns again at random, up to [`BREAKOUT_TRIES`] turns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Breakout {
    /// The random turn, and how many turns so far.
    Turning { turn: Turn, tries: u32 },
    /// Straight on from `start`.
    Driving {
        drive: Drive,
        start: Pose,
        tries: u32,
    },
}

impl Breakout {
    /// A breakout from `pose`, its first turn drawn from `rng`.
    pub(crate) fn new(pose: &Pose, turn_rate: Real, rng: &mut dyn RngCore) -> Self {
        Self::Turning {
            turn: Self::random_turn(pose, turn_rate, rng),
            tries: 1,
        }
    }

    fn random_turn(pose: &Pose, turn_rate: Real, rng: &mut dyn RngCore) -> Turn {
        let side = if rng.random_bool(0.5) {
            Side::Left
        } else {
            Side::Right
        };
        let angle = rng.random_range(FRAC_PI_2..=PI);
        Turn::new(side, angle, turn_rate, pose)
    }

    /// The set-point for this tick, or `None` when the breakout is over. `blocked` says
    /// whether the way ahead is blocked (the strategy's own obstacle test); the drive
    /// goes `distance` meters at `speed`.
    #[allow(
        clippy::too_many_arguments,
        reason = "a motion primitive: the pose, the test and the strategy's own rates"
    )]
    pub(crate) fn step(
        &mut self,
        pose: &Pose,
        blocked: bool,
        distance: Real,
        speed: Real,
        turn_rate: Real,
        dt: Real,
        rng: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint> {
        for _ in 0..=BREAKOUT_TRIES {
            match self {
                Self::Turning { turn, tries } => {
                    if let Some(v) = turn.step(pose, turn_rate, dt) {
                        return Some(v);
                    }
                    *self = Self::Driving {
                        drive: Drive::new(distance, speed, pose),
                        start: *pose,
                        tries: *tries,
                    };
                }
                Self::Driving {
                    drive,
                    start,
                    tries,
                } => {
                    if !blocked {
                        return drive.step(pose, speed, dt);
                    }
                    let gone = (pose.x - start.x).hypot(pose.y - start.y);
                    if gone >= distance / 3.0 || *tries >= BREAKOUT_TRIES {
                        return None;
                    }
                    *self = Self::Turning {
                        turn: Self::random_turn(pose, turn_rate, rng),
                        tries: *tries + 1,
                    };
                }
            }
        }
        None
    }
}

/// The Khepera II's layout, as the robot publishes it, for the unit tests.
#[cfg(test)]
pub(crate) fn khepera() -> &'static SensorLayout {
    static LAYOUT: std::sync::LazyLock<SensorLayout> = std::sync::LazyLock::new(|| {
        sweep_khepera::IrParams::khepera_ii()
            .layout()
            .expect("the Khepera's layout")
    });
    &LAYOUT
}

/// A percept for the strategies' unit tests: `proximity` of a Khepera II at `pose`, no
/// bump, at time 0 with a 10 ms period.
#[cfg(test)]
pub(crate) fn test_percept(proximity: &[u16], pose: Pose) -> sweep_core::CoveragePercept<'_> {
    sweep_core::CoveragePercept {
        proximity,
        layout: khepera(),
        odometry: pose,
        bumped: false,
        time: 0.0,
        dt: 0.01,
    }
}

/// The defaults of `P` spoiled by each of `spoils` in turn, for the strategies'
/// `bad_parameters_are_refused` tests: one field out of range per set.
#[cfg(test)]
pub(crate) fn spoiled<P: Default>(spoils: &[fn(&mut P)]) -> impl Iterator<Item = P> + '_ {
    spoils.iter().map(|spoil| {
        let mut p = P::default();
        spoil(&mut p);
        p
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn the_watch_fires_only_after_the_patience_without_a_new_cell_and_then_rearms() {
        let mut e = Explored::default();
        // Going round a 4 cm circle: after the first lap no cell is new.
        let at = |k: u32| {
            let a = f64::from(k) * 0.1;
            Pose::new(0.02 * a.cos(), 0.02 * a.sin(), a)
        };
        let mut alarms = Vec::new();
        for k in 0..2000 {
            let t = f64::from(k) * 0.01;
            if e.stalled(&at(k), 0.05, 5.0, t) {
                alarms.push(t);
            }
        }
        assert!(e.len() <= 4, "{}", e.len());
        // The circle's cells are all seen within its first lap (0.63 s); then the
        // alarm every 5 s.
        assert_eq!(alarms.len(), 3, "{alarms:?}");
        assert!(alarms[0] > 5.0 && alarms[0] < 5.7, "{alarms:?}");
        assert!((alarms[1] - alarms[0] - 5.0).abs() < 0.02, "{alarms:?}");
        // Straight on, a new cell every 5 cm: never an alarm; patience 0: never.
        let mut e = Explored::default();
        let mut off = Explored::default();
        for k in 0..2000 {
            let t = f64::from(k) * 0.01;
            let p = Pose::new(0.0008 * f64::from(k), 0.0, 0.0);
            assert!(!e.stalled(&p, 0.05, 5.0, t));
            assert!(!off.stalled(&Pose::default(), 0.05, 0.0, t));
        }
    }

    /// Drives a breakout on perfect odometry; `wall` says where the way is blocked.
    fn drive(blocked: impl Fn(&Pose) -> bool) -> (Vec<&'static str>, Pose) {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut pose = Pose::default();
        let mut b = Breakout::new(&pose, 1.5, &mut rng);
        let mut phases = Vec::new();
        for _ in 0..5000 {
            let Some(v) = b.step(&pose, blocked(&pose), 0.15, 0.08, 1.5, 0.01, &mut rng) else {
                return (phases, pose);
            };
            let phase = if v.linear == 0.0 { "turn" } else { "drive" };
            if phases.last() != Some(&phase) {
                phases.push(phase);
            }
            pose = Pose::new(pose.x, pose.y, pose.theta + v.angular * 0.01)
                .advanced(v.linear * 0.01, 0.0);
        }
        panic!("the breakout never ended");
    }

    #[test]
    fn a_breakout_turns_at_random_then_drives_away() {
        let (phases, pose) = drive(|_| false);
        assert_eq!(phases, ["turn", "drive"]);
        assert!((pose.x.hypot(pose.y) - 0.15).abs() < 0.005, "{pose:?}");
        // It turned between a quarter and a half turn.
        let back = wrap_angle(pose.y.atan2(pose.x)).abs();
        assert!((FRAC_PI_2 - 0.02..=PI).contains(&back), "{back}");
    }

    #[test]
    fn a_breakout_blocked_at_once_turns_again_and_gives_up_after_its_tries() {
        // Blocked whenever heading into x > 0: it turns again until it points away.
        let (phases, pose) = drive(|p| p.theta.cos() > 0.0);
        assert_eq!(phases.last(), Some(&"drive"));
        assert!(pose.x < 0.0, "{pose:?}");
        // Blocked everywhere: a turn per try, then it gives up.
        let (phases, pose) = drive(|_| true);
        assert_eq!(phases, ["turn"]);
        assert!(pose.x.hypot(pose.y) < 1e-9);
    }
}
