//! The coverage-strategy trait: how one robot covers a room from its proximity readings
//! and odometry (paper §4.3).

use crate::mask::CellMask;
use crate::math::{Pose, Real};
use crate::motion::VelocitySetPoint;
use crate::sensor::SensorLayout;
use crate::shape::Rect;
use rand_core::RngCore;
use std::ops::DerefMut;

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

/// The region a `Clean` covers and the robot that covers it, handed to a strategy when
/// the covering begins ([`CoverageStrategy::begin`]): what a strategy that plans its
/// path over the region (systematic lanes) needs, and a reactive one ignores.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct CoverageRegion<'a> {
    /// The region's bounding rectangle (meters, the pose estimate's frame).
    pub bounds: Rect,
    /// The region's own cells within `bounds`, when it is not the whole rectangle (a
    /// segmented room, [`Topology::sector_cells`](crate::Topology::sector_cells)).
    pub cells: Option<&'a CellMask>,
    /// The robot's body radius (in meters).
    pub radius: Real,
    /// The robot's top speed (in m/s).
    pub max_speed: Real,
}

impl<'a> CoverageRegion<'a> {
    /// The region `bounds` (with its own `cells`, if any) for a robot of `radius` meters
    /// and a top speed of `max_speed` m/s.
    #[must_use]
    pub fn new(bounds: Rect, cells: Option<&'a CellMask>, radius: Real, max_speed: Real) -> Self {
        Self {
            bounds,
            cells,
            radius,
            max_speed,
        }
    }
}

/// A surface-covering strategy: percepts in, a velocity set-point out, every tick.
///
/// Randomness must come only from the `rng` handed in, so that a seeded run is
/// reproducible bit for bit. Three methods are required; [`begin`](Self::begin) (the
/// region is known) and [`finished`](Self::finished) (nothing left to cover) are
/// provided for strategies that plan over the region.
pub trait CoverageStrategy {
    /// A short name for tables ("random walk", "spiral", …).
    fn name(&self) -> &str;

    /// Forgets all state: the next tick starts a new run.
    fn reset(&mut self);

    /// The set-point for this tick.
    fn command(&mut self, percept: &CoveragePercept<'_>, rng: &mut dyn RngCore)
    -> VelocitySetPoint;

    /// Covering `region` begins (called before the first [`command`](Self::command) of
    /// a `Clean`, after [`reset`](Self::reset)). Default: ignored — the paper's
    /// strategies react to their sensors alone.
    fn begin(&mut self, region: &CoverageRegion<'_>) {
        let _ = region;
    }

    /// Whether the strategy has covered all it can reach of the region, as far as it
    /// knows: the executor then ends the `Clean` as done. Default `false`: a reactive
    /// strategy never knows, and the executor's coverage estimate decides.
    fn finished(&self) -> bool {
        false
    }

    /// Whether the strategy still has work it planned and believes it can reach (a
    /// systematic strategy's lanes still to drive). An executor told to may keep a
    /// `Clean` going past its own coverage estimate's target while this holds: the
    /// estimate can count floor the strategy still means to reach as sealed off.
    /// Default `false`.
    fn work_planned(&self) -> bool {
        false
    }
}

/// Any pointer to a strategy is one (`Box<dyn CoverageStrategy>`, `&mut S`, …).
impl<P> CoverageStrategy for P
where
    P: DerefMut,
    P::Target: CoverageStrategy,
{
    fn name(&self) -> &str {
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
    fn begin(&mut self, region: &CoverageRegion<'_>) {
        (**self).begin(region);
    }
    fn finished(&self) -> bool {
        (**self).finished()
    }
    fn work_planned(&self) -> bool {
        (**self).work_planned()
    }
}
