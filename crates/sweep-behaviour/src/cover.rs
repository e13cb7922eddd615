//! Priority 6: cover a region with a coverage strategy.

use crate::error::Error;
use crate::motion::{bearing_to, steer};
use crate::sensing::clearance_factor;
use rand_core::RngCore;
use serde::{Deserialize, Serialize};
use sweep_core::sensor::Ambient;
use sweep_core::{
    Behaviour, BehaviourPercept, CellMask, CoveragePercept, CoverageRegion, CoverageStrategy, Goal,
    Point2, Real, Rect, Vector2, VelocitySetPoint,
};

/// The parameters of [`Cover`]; `docs/behaviour.md` explains the defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoverParams {
    /// The virtual wall lies this many body radii inside the region's boundary, measured
    /// to the robot's rim. Default 0: the rim may reach the boundary, as at a real wall,
    /// but the robot never crosses an open doorway.
    pub margin_radii: Real,
    /// A sensor reads the virtual wall when it is within this distance (in meters).
    /// Default 0.03: as close as a real wall makes the paper's strategies turn (their
    /// threshold is about 32 mm).
    pub virtual_range: Real,
    /// What a sensor reads at the virtual wall (counts). Default 600.
    pub virtual_level: u16,
    /// The strategy's set-points are multiplied by this (to run a strategy tuned for one
    /// robot on a faster one). Default 1.
    pub speed_scale: Real,
    /// Largest turning rate (in rad/s) when steering back into a region the robot has
    /// left. Default 1.5.
    pub turn_rate: Real,
    /// The strategy's forward speed is cut from this front or diagonal level (counts above
    /// ambient) … Default 80 (about 10 cm from a white surface): a strategy tuned for a
    /// slow robot then meets obstacles slowly on a fast one.
    pub slow_level: u16,
    /// … down to `slow_floor` of it at this level. Default 250.
    pub stop_level: u16,
    /// See `slow_level`. Default 0.3.
    pub slow_floor: Real,
    /// The cap on a sensor's learnt ambient level (counts). Default 160.
    pub ambient_cap: u16,
}

impl Default for CoverParams {
    fn default() -> Self {
        Self {
            margin_radii: 0.0,
            virtual_range: 0.03,
            virtual_level: 600,
            speed_scale: 1.0,
            turn_rate: 1.5,
            slow_level: 80,
            stop_level: 250,
            slow_floor: 0.3,
            ambient_cap: 160,
        }
    }
}

impl CoverParams {
    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        sweep_core::check_fields!(self;
            non_negative: margin_radii, virtual_range;
            positive: speed_scale, turn_rate;
            fraction: slow_floor;
        );
        Ok(())
    }
}

/// Cover a region ([`Goal::Cover`]) with any [`CoverageStrategy`] (the paper's random walk
/// or hybrid spiral from `sweep-coverage`, or your own), run through its trait. The
/// region's boundary is a virtual wall: the strategy sees it in its proximity readings
/// (each sensor reads [`CoverParams::virtual_level`] when the boundary is within
/// [`CoverParams::virtual_range`] along its axis), so it turns away from an open doorway
/// as from a wall; a robot whose estimate is outside the region anyway steers back to its
/// centre. Silent for other goals.
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_behaviour::Cover;
/// use sweep_core::{Behaviour, BehaviourPercept, CoveragePercept, CoverageStrategy, Goal, Point2, Pose, Rect, VelocitySetPoint};
///
/// /// Drives on as long as nothing reads above 300.
/// #[derive(Debug)]
/// struct Straight;
/// impl CoverageStrategy for Straight {
///     fn name(&self) -> &'static str { "straight" }
///     fn reset(&mut self) {}
///     fn command(&mut self, p: &CoveragePercept<'_>, _: &mut dyn rand_core::RngCore) -> VelocitySetPoint {
///         if p.proximity.iter().any(|&r| r > 300) { VelocitySetPoint::new(0.0, 1.0) } else { VelocitySetPoint::new(0.1, 0.0) }
///     }
/// }
/// let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 2.0)).unwrap();
/// let goal = Goal::cover(room);
/// let mut cover = Cover::new(Box::new(Straight), Default::default()).unwrap();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
/// let at = |x| BehaviourPercept {
///     proximity: &[0; 8], layout: &layout, pose: Pose::new(x, 1.0, 0.0), bumped: false, bump_bearing: None,
///     time: 0.0, dt: 0.02, goal: &goal, radius: 0.17, max_speed: 0.3,
///     last_command: VelocitySetPoint::STOP,
/// };
/// assert_eq!(cover.opinion(&at(1.0), &mut rng).unwrap().linear, 0.1);
/// // 2 cm from the region's east edge, nothing real in sight: the virtual wall turns it.
/// assert_eq!(cover.opinion(&at(2.0 - 0.17 - 0.02), &mut rng).unwrap().linear, 0.0);
/// ```
pub struct Cover {
    strategy: Box<dyn CoverageStrategy>,
    params: CoverParams,
    readings: Vec<u16>,
    ambient: Ambient,
    /// The region the strategy was told it covers ([`CoverageStrategy::begin`]) since
    /// the last reset.
    begun: Option<Rect>,
}

impl std::fmt::Debug for Cover {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Cover")
            .field("strategy", &self.strategy.name())
            .field("params", &self.params)
            .finish_non_exhaustive()
    }
}

impl Cover {
    /// Covers with `strategy`.
    ///
    /// # Errors
    ///
    /// As [`CoverParams::validate`].
    pub fn new(strategy: Box<dyn CoverageStrategy>, params: CoverParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self {
            strategy,
            ambient: Ambient::new(params.ambient_cap),
            params,
            readings: Vec::new(),
            begun: None,
        })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &CoverParams {
        &self.params
    }

    /// The coverage strategy.
    #[must_use]
    pub fn strategy(&self) -> &dyn CoverageStrategy {
        &*self.strategy
    }

    /// Adds the virtual wall to the readings in `self.readings`.
    fn add_virtual_wall(
        &mut self,
        percept: &BehaviourPercept<'_>,
        region: &Rect,
        cells: Option<&CellMask>,
    ) {
        let p = &self.params;
        let r = percept.radius;
        let inset = p.margin_radii * r;
        let pose = &percept.pose;
        for (i, sensor) in percept.layout.sensors().iter().enumerate() {
            let Some(slot) = self.readings.get_mut(i) else {
                break;
            };
            let local = Vector2::new(sensor.bearing.cos(), sensor.bearing.sin());
            let dir = pose.transform_vector(&local);
            let origin = pose.position() + dir * r;
            let d = virtual_wall_distance(region, cells, inset, origin, dir, p.virtual_range);
            if d <= p.virtual_range {
                *slot = (*slot).max(p.virtual_level);
            }
        }
    }
}

/// How far a ray from `origin` along unit `dir` travels before it meets the virtual wall:
/// the edge of `region` shrunk by `inset`, or of `cells` (when given) shrunk by `inset`.
/// The cells are marched a cell beyond `range`, so a ray that stays inside them reads
/// farther than `range`.
fn virtual_wall_distance(
    region: &Rect,
    cells: Option<&CellMask>,
    inset: Real,
    origin: Point2,
    dir: Vector2,
    range: Real,
) -> Real {
    let d = exit_distance(region, inset, origin, dir);
    cells.map_or(d, |cells| {
        let reach = range + inset + cells.cell();
        d.min((cells.exit_distance(origin, dir, reach) - inset).max(0.0))
    })
}

/// How far a ray from `origin` along unit `dir` travels before it leaves `region` shrunk
/// by `inset` on every side (0 when `origin` is already outside).
fn exit_distance(region: &Rect, inset: Real, origin: Point2, dir: Vector2) -> Real {
    let (lo, hi) = (
        Point2::new(region.min.x + inset, region.min.y + inset),
        Point2::new(region.max.x - inset, region.max.y - inset),
    );
    if origin.x < lo.x || origin.x > hi.x || origin.y < lo.y || origin.y > hi.y {
        return 0.0;
    }
    let axis = |o: Real, d: Real, lo: Real, hi: Real| -> Real {
        if d > 0.0 {
            (hi - o) / d
        } else if d < 0.0 {
            (lo - o) / d
        } else {
            Real::INFINITY
        }
    };
    axis(origin.x, dir.x, lo.x, hi.x).min(axis(origin.y, dir.y, lo.y, hi.y))
}

impl Behaviour for Cover {
    fn name(&self) -> &'static str {
        "cover"
    }

    fn reset(&mut self) {
        self.strategy.reset();
        self.begun = None;
    }

    fn finished(&self) -> bool {
        self.begun.is_some() && self.strategy.finished()
    }

    fn work_planned(&self) -> bool {
        self.begun.is_some() && self.strategy.work_planned()
    }

    fn opinion(
        &mut self,
        percept: &BehaviourPercept<'_>,
        rng: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint> {
        let Goal::Cover { region, cells } = percept.goal else {
            return None;
        };
        if !percept.is_valid() {
            return Some(VelocitySetPoint::STOP);
        }
        let cells = cells.as_deref();
        if self.begun != Some(*region) {
            self.begun = Some(*region);
            let area = CoverageRegion::new(*region, cells, percept.radius, percept.max_speed);
            self.strategy.begin(&area);
        }
        let p = &self.params;
        let here = percept.pose.position();
        let back_to = if region.contains(&here) {
            cells
                .filter(|c| !c.contains(here))
                .and_then(|c| c.nearest_inside(here))
        } else {
            Some(
                cells
                    .and_then(|c| c.nearest_inside(here))
                    .unwrap_or(region.centre()),
            )
        };
        if let Some(target) = back_to {
            // Outside the region (the estimate crossed the virtual wall): back into it,
            // to the middle of a rectangle or the nearest cell of a sector's cells.
            let bearing = bearing_to(&percept.pose, &target);
            let speed = 0.5 * percept.max_speed;
            return Some(steer(bearing, speed, 2.0, p.turn_rate, 0.5));
        }
        self.readings.clear();
        self.readings.extend_from_slice(percept.proximity);
        self.add_virtual_wall(percept, region, cells);
        let view = CoveragePercept {
            proximity: &self.readings,
            ..percept.coverage_percept()
        };
        let v = self.strategy.command(&view, rng);
        self.ambient.update(percept.proximity);
        let p = &self.params;
        let front = self
            .ambient
            .max_level(percept.proximity, percept.layout.ahead());
        let k = p.speed_scale;
        let slow = if v.linear > 0.0 {
            clearance_factor(front, p.slow_level, p.stop_level, p.slow_floor)
        } else {
            1.0
        };
        let v = VelocitySetPoint::new(v.linear * k * slow, v.angular * k);
        if v.linear.is_finite() && v.angular.is_finite() {
            Some(v)
        } else {
            Some(VelocitySetPoint::STOP)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counts `begin` calls and says it is finished after the first command.
    #[derive(Debug, Default)]
    struct Planned {
        begun: std::rc::Rc<std::cell::Cell<u32>>,
        commanded: bool,
    }

    impl CoverageStrategy for Planned {
        fn name(&self) -> &'static str {
            "planned"
        }
        fn reset(&mut self) {
            self.commanded = false;
        }
        fn command(&mut self, _: &CoveragePercept<'_>, _: &mut dyn RngCore) -> VelocitySetPoint {
            self.commanded = true;
            VelocitySetPoint::new(0.1, 0.0)
        }
        fn begin(&mut self, region: &CoverageRegion<'_>) {
            assert!((region.radius - 0.17).abs() < 1e-12);
            self.begun.set(self.begun.get() + 1);
        }
        fn finished(&self) -> bool {
            self.commanded
        }
    }

    #[test]
    fn the_strategy_is_told_its_region_once_and_its_end_is_passed_on() {
        use rand::SeedableRng;
        let begun = std::rc::Rc::new(std::cell::Cell::new(0));
        let strategy = Planned {
            begun: begun.clone(),
            commanded: false,
        };
        let mut cover = Cover::new(Box::new(strategy), CoverParams::default()).unwrap();
        let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 2.0)).unwrap();
        let goal = Goal::cover(room);
        let layout = sweep_core::SensorLayout::empty();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let percept = BehaviourPercept {
            proximity: &[],
            layout,
            pose: sweep_core::Pose::new(1.0, 1.0, 0.0),
            bumped: false,
            bump_bearing: None,
            time: 0.0,
            dt: 0.02,
            goal: &goal,
            radius: 0.17,
            max_speed: 0.3,
            last_command: VelocitySetPoint::STOP,
        };
        assert!(!cover.finished(), "not before it covers");
        for _ in 0..3 {
            assert!(cover.opinion(&percept, &mut rng).is_some());
        }
        assert_eq!(begun.get(), 1, "one region, one begin");
        assert!(cover.finished());
        cover.reset();
        assert!(!cover.finished(), "a reset forgets it");
        cover.opinion(&percept, &mut rng);
        assert_eq!(begun.get(), 2, "a new Clean begins again");
    }

    #[test]
    fn exit_distance_along_each_axis() {
        let r = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 1.0)).unwrap();
        let o = Point2::new(1.0, 0.5);
        assert!((exit_distance(&r, 0.0, o, Vector2::x()) - 1.0).abs() < 1e-12);
        assert!((exit_distance(&r, 0.1, o, -Vector2::y()) - 0.4).abs() < 1e-12);
        assert_eq!(
            exit_distance(&r, 0.0, Point2::new(3.0, 0.5), Vector2::x()),
            0.0
        );
    }

    #[test]
    fn the_virtual_wall_of_a_sectors_cells() {
        // An L-shaped room of 1 m cells in a 2 x 2 m rectangle: the top-right cell is not
        // in it.
        let r = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 2.0)).unwrap();
        let cells = CellMask::new(
            Point2::new(0.0, 0.0),
            1.0,
            2,
            2,
            vec![true, true, true, false],
        )
        .unwrap();
        let range = 0.03;
        let wall =
            |o: Point2, dir: Vector2| virtual_wall_distance(&r, Some(&cells), 0.0, o, dir, range);
        // far from every edge of the cells: no wall within range, in any direction
        let middle = Point2::new(0.5, 0.5);
        for k in 0..8 {
            let a = Real::from(k) * std::f64::consts::FRAC_PI_4;
            assert!(
                wall(middle, Vector2::new(a.cos(), a.sin())) > range,
                "direction {k}"
            );
        }
        // toward the missing cell the wall is at its edge, though the rectangle goes on
        let d = wall(Point2::new(1.5, 0.9), Vector2::y());
        assert!((d - 0.1).abs() <= 0.25 * cells.cell(), "{d}");
        let rect_only =
            virtual_wall_distance(&r, None, 0.0, Point2::new(1.5, 0.9), Vector2::y(), range);
        assert!((rect_only - 1.1).abs() < 1e-12);
    }
}
