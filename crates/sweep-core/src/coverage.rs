//! The coverage-strategy trait: how one robot covers a room from its proximity readings
//! and odometry (paper §4.3).

use crate::math::{Pose, Real};
use crate::motion::VelocitySetPoint;
use crate::sensor::SensorLayout;
use rand_core::RngCore;

/// What a coverage strategy perceives at one control tick.
#[derive(Debug, Clone, Copy)]
pub struct CoveragePercept<'a> {
    /// The proximity readings, one per sensor (raw counts, higher is closer), in the
    /// order of `layout`.
    pub proximity: &'a [u16],
    /// Where the sensors are and which ones watch where (the robot's
    /// [`Robot::sensor_layout`](crate::Robot::sensor_layout)).
    pub layout: &'a SensorLayout,
    /// The odometry pose estimate (meters, radians).
    pub odometry: Pose,
    /// Whether the robot bumped into something since the last tick.
    pub bumped: bool,
    /// Time since the start of the run (in seconds).
    pub time: Real,
    /// The control period (in seconds).
    pub dt: Real,
}

/// A surface-covering strategy: percepts in, a velocity set-point out, every tick.
///
/// Randomness must come only from the `rng` handed in, so that a seeded run is
/// reproducible bit for bit.
pub trait CoverageStrategy {
    /// A short name for tables ("random walk", "spiral", …).
    fn name(&self) -> String;

    /// Forgets all state: the next tick starts a new run.
    fn reset(&mut self);

    /// The set-point for this tick.
    fn command(&mut self, percept: &CoveragePercept<'_>, rng: &mut dyn RngCore)
    -> VelocitySetPoint;
}

impl<S: CoverageStrategy + ?Sized> CoverageStrategy for Box<S> {
    fn name(&self) -> String {
        (**self).name()
    }
    fn reset(&mut self) {
        (**self).reset();
    }
    fn command(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        (**self).command(percept, rng)
    }
}

impl<S: CoverageStrategy + ?Sized> CoverageStrategy for &mut S {
    fn name(&self) -> String {
        (**self).name()
    }
    fn reset(&mut self) {
        (**self).reset();
    }
    fn command(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        (**self).command(percept, rng)
    }
}
