//! Map-based complete coverage: Spiral-STC (Gabriely & Choset 2001), extended to the
//! free sub-cells of partially occupied cells, tracked on odometry and reactive to
//! obstacles the map does not hold.
//!
//! # The plan
//!
//! The region is laid out as a lattice of *sub-cells* whose centres are the positions
//! the robot's centre visits; by default their pitch is at most the cleaning width (the
//! body diameter) and fitted to the region, so that the lanes nearest the walls run one
//! radius plus [`SpiralStcParams::clearance`] from them. A sub-cell is free when the
//! body, grown by the clearance, fits at its centre; two neighbouring sub-cells are
//! joined when the body can move straight from one to the other. Blocks of 2 × 2
//! sub-cells are the *mega-cells* of Spiral-STC (2D × 2D for a tool of width D).
//!
//! A spanning tree over the mega-cells that hold a free sub-cell reachable from the
//! start is grown by the spiral rule: depth first, each cell scanning its neighbours
//! counter-clockwise starting from its parent (so the tree first follows the outer
//! boundary, then spirals inward). The robot's route is the circumnavigation of that
//! tree on the sub-cells, counter-clockwise with the tree on its left. In a partially
//! free mega-cell ("Full Spiral-STC" in spirit) the blocked sub-cells are skipped, and
//! the free ones before and after are joined by a shortest path on the sub-cell graph,
//! so every reachable free sub-cell is on the route, not only those of wholly free
//! mega-cells.
//!
//! # Execution
//!
//! The route is tracked by pure pursuit along the straight segments between sub-cell
//! centres (turning in place when the heading error is large), on odometry corrected by
//! an extended Kalman filter that predicts each IR reading from the map's surfaces
//! ([`Geometry::surfaces_in`]) and the sensors' calibration. The
//! IR readings are compared with the map: a front reading above the obstacle threshold
//! that no mapped surface explains, on the way ahead, marks the sub-cells the obstacle
//! is in as blocked and replans: the next uncovered sub-cell of the circumnavigation
//! order, reached by breadth-first search over the unblocked sub-cells; those no longer
//! reachable are dropped. A bump does the same after backing off, and a very close
//! front reading (the guard) stops the robot short of any surface, mapped or not. When
//! nothing reachable is left the run is finished: the robot stops, or hands over to a
//! random walk ([`AfterCoverage`]).

use crate::error::{Error, check, non_negative, positive};
use localise::Localiser;
use serde::{Deserialize, Serialize};
use sweep_core::{DiscCast, Geometry, Point2, Pose, Real, Rect, Vector2};

mod lattice;
mod localise;
mod plan;
mod track;

use lattice::{Lattice, Raster, lanes};
use plan::{Plan, bfs, build_tree, circumnavigate};
use track::Run;

/// The largest sub-cell lattice [`SpiralStc::new`] builds (sub-cells); a 35 × 35 m
/// floor at 70 mm.
pub const MAX_SUB_CELLS: usize = 250_000;

/// The raster of mapped surfaces that explains IR readings has at most this many cells
/// per sub-cell (its resolution is a quarter of the pitch).
const RASTER_PER_SUB_CELL: usize = 25;

/// What the robot does once no reachable sub-cell is left uncovered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AfterCoverage {
    /// Stop where it is (the default): the plan is complete, and wandering on wastes
    /// energy and risks bumps.
    #[default]
    Stop,
    /// Hand over to [`RandomWalk`](crate::RandomWalk) at the same speed, to sweep what
    /// the lattice and the odometry drift left over.
    RandomWalk,
}

/// The parameters of [`SpiralStc`]; `docs/coverage.md` justifies the defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpiralStcParams {
    /// The target sub-cell pitch (in meters); `None` (the default) = the cleaning
    /// width, twice the robot's radius, as Spiral-STC's D.
    pub cell_size: Option<Real>,
    /// Fit the lattice to the region (the default): the lanes nearest the region's
    /// sides run at radius + clearance from them and the pitch shrinks below
    /// `cell_size` so that an even number of lanes (whole mega-cells) spans the rest.
    /// Off: the pitch is exactly `cell_size` and the lattice is centred.
    pub fit_to_region: bool,
    /// Extra space kept between the body and the map's surfaces (in meters). Default
    /// 0.006: the odometry drift of a 60 s run on the Khepera model, with a margin.
    pub clearance: Real,
    /// Forward speed (in m/s). Default 0.08 (10 Khepera speed units).
    pub speed: Real,
    /// Turning rate when turning in place (in rad/s). Default 1.5.
    pub turn_rate: Real,
    /// Pure-pursuit look-ahead along the path (in meters). Default 0.03.
    pub look_ahead: Real,
    /// A heading error above this makes the robot stop and turn in place (in radians).
    /// Default π/3.
    pub turn_in_place_angle: Real,
    /// Turning in place ends when the heading error is below this (in radians).
    /// Default 0.05.
    pub align_tolerance: Real,
    /// A waypoint counts as reached within this distance (in meters), or once the
    /// robot has passed it. Default 0.01.
    pub reach_tolerance: Real,
    /// A front reading more than this above the sensor's learnt ambient level is an
    /// obstacle (counts). Default 250, as for the random walk.
    pub obstacle_threshold: u16,
    /// A front reading more than this above ambient stops the robot whatever the map
    /// says (counts). Default 800: about 12 mm from a white surface.
    pub guard_threshold: u16,
    /// Correct the odometry with the IR readings against the map (default on). Needs a
    /// geometry that lists its surfaces ([`Geometry::surfaces_in`]); otherwise the
    /// robot runs on odometry alone.
    pub localise: bool,
    /// The sensors' calibration: (distance from the sensor in meters, counts above
    /// background) for a white surface, distances increasing; past the last row the
    /// reading falls linearly to 0 at the sensor's range (its
    /// [`Sensor::range`](sweep_core::Sensor::range) in the percept's layout, as are
    /// where it sits and points). Default the K-Team manual's table, 1023 counts at 8 mm
    /// to 80 at 100 mm.
    pub ir_table: [[Real; 2]; 9],
    /// Half the opening of a sensor's cone (in radians). Default 15°.
    pub ir_half_aperture: Real,
    /// A surface of reflectivity ρ reads as a white one at distance d / (floor + (1 −
    /// floor) ρ). Default 0.2 (Webots' rule: black looks 5× farther).
    pub reflectivity_floor: Real,
    /// Wheel slip assumed by the filter: the standard deviation of a wheel's travel
    /// error grows as this × √(distance) (in m/√m). Default 0.003.
    pub odometry_noise: Real,
    /// The distance between the wheels (in meters), for the filter's turn noise.
    /// Default 0.052 (Khepera II).
    pub wheel_base: Real,
    /// Standard deviation of a reading about the model (counts). Default 20.
    pub reading_noise: Real,
    /// Further standard deviation of a reading, as a fraction of it. Default 0.15.
    pub reading_relative_noise: Real,
    /// The learnt ambient level, a minimum over noisy readings, sits about this far
    /// below the true background (counts); the filter adds it back. Default 25: 2.5 σ
    /// of the Khepera's 10-count noise.
    pub ambient_bias: Real,
    /// The filter uses a reading only when it, or its prediction, is at least this
    /// far above ambient (counts). Default 150: within about 50 mm of a white surface,
    /// where a count is worth a fraction of a millimetre.
    pub min_signal: Real,
    /// A sensor's ambient level is the smallest reading it has given, but at most this
    /// (counts). Default 150, the highest background of a real Khepera II sensor.
    pub max_ambient: u16,
    /// A mapped surface within this distance of the body, in a sensor's direction,
    /// explains that sensor's reading (in meters). Default 0.05.
    pub expected_range: Real,
    /// The distance from the body at which an obstacle is placed when a reading crosses
    /// the threshold (in meters). Default 0.03: 250 counts is about 32 mm from a white
    /// surface.
    pub obstacle_distance: Real,
    /// Sub-cells whose grown body comes within this much more of a sensed obstacle are
    /// blocked too (in meters). Default 0.01: the obstacle's position is an estimate.
    pub block_margin: Real,
    /// How far to back off after a bump (in meters). Default 0.02.
    pub back_off: Real,
    /// A waypoint not reached within this time is blocked and the route replanned (in
    /// seconds). Default 5: the slowest normal step, a U-turn and a pitch, takes 3.
    pub waypoint_timeout: Real,
    /// What to do when everything reachable is covered. Default [`AfterCoverage::Stop`].
    pub after: AfterCoverage,
}

impl Default for SpiralStcParams {
    fn default() -> Self {
        Self {
            cell_size: None,
            fit_to_region: true,
            clearance: 0.006,
            speed: 0.08,
            turn_rate: 1.5,
            look_ahead: 0.03,
            turn_in_place_angle: std::f64::consts::FRAC_PI_3,
            align_tolerance: 0.05,
            reach_tolerance: 0.01,
            obstacle_threshold: 250,
            guard_threshold: 800,
            localise: true,
            ir_table: [
                [0.008, 1023.0],
                [0.010, 1000.0],
                [0.020, 450.0],
                [0.030, 275.0],
                [0.040, 190.0],
                [0.050, 150.0],
                [0.060, 125.0],
                [0.080, 100.0],
                [0.100, 80.0],
            ],
            ir_half_aperture: 15f64.to_radians(),
            reflectivity_floor: 0.2,
            odometry_noise: 0.003,
            wheel_base: 0.052,
            reading_noise: 20.0,
            reading_relative_noise: 0.15,
            ambient_bias: 25.0,
            min_signal: 150.0,
            max_ambient: 150,
            expected_range: 0.05,
            obstacle_distance: 0.03,
            block_margin: 0.01,
            back_off: 0.02,
            waypoint_timeout: 5.0,
            after: AfterCoverage::Stop,
        }
    }
}

impl SpiralStcParams {
    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        if let Some(s) = self.cell_size {
            positive("cell_size", s)?;
        }
        sweep_core::check_fields!(self;
            non_negative: clearance;
            positive: speed, turn_rate, look_ahead;
        );
        check(
            "turn_in_place_angle",
            self.turn_in_place_angle,
            self.turn_in_place_angle > 0.0 && self.turn_in_place_angle <= std::f64::consts::PI,
            "must be in (0, pi]",
        )?;
        check(
            "align_tolerance",
            self.align_tolerance,
            self.align_tolerance > 0.0 && self.align_tolerance <= self.turn_in_place_angle,
            "must be in (0, turn_in_place_angle]",
        )?;
        sweep_core::check_fields!(self;
            positive: reach_tolerance;
            non_negative: expected_range, obstacle_distance, block_margin, back_off;
            positive: waypoint_timeout;
        );
        for w in self.ir_table.windows(2) {
            check(
                "ir_table distance",
                w[1][0],
                w[1][0] > w[0][0],
                "must increase",
            )?;
        }
        for [d, v] in self.ir_table {
            non_negative("ir_table distance", d)?;
            non_negative("ir_table value", v)?;
        }
        check(
            "ir_half_aperture",
            self.ir_half_aperture,
            (0.0..std::f64::consts::FRAC_PI_2).contains(&self.ir_half_aperture),
            "must be in [0, pi/2)",
        )?;
        sweep_core::check_fields!(self;
            fraction: reflectivity_floor;
            non_negative: odometry_noise;
            positive: wheel_base, reading_noise;
            non_negative: reading_relative_noise, ambient_bias, min_signal;
            at_least(obstacle_threshold): guard_threshold;
        );
        Ok(())
    }
}

/// How far a [`SpiralStc`] run has got.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct StcProgress {
    /// Sub-cells planned: free and reachable from the start on the map.
    pub planned: usize,
    /// Planned sub-cells whose centre the robot has reached.
    pub covered: usize,
    /// Sub-cells found blocked during the run (sensed, bumped into or not reached in
    /// time).
    pub blocked: usize,
    /// Planned sub-cells dropped because blocked ones cut them off.
    pub unreachable: usize,
    /// Whether nothing reachable is left uncovered.
    pub done: bool,
}

/// Spiral-STC complete coverage on a map: a spanning tree of 2 × 2 sub-cell blocks grown
/// by the spiral rule, circumnavigated on the sub-cells and tracked on odometry, with
/// replanning around obstacles the map does not hold. See the [module docs](self).
///
/// # Examples
///
/// ```
/// use sweep_core::{OpenSpace, Point2, Pose, Rect};
/// use sweep_coverage::{SpiralStc, SpiralStcParams};
///
/// // A 0.42 × 0.42 m region of open floor, a 35 mm robot starting in a corner.
/// let region = Rect::new(Point2::new(0.0, 0.0), Point2::new(0.42, 0.42)).unwrap();
/// let start = Pose::new(0.05, 0.05, 0.0);
/// let stc = SpiralStc::new(&OpenSpace, region, start, 0.035, SpiralStcParams::default()).unwrap();
/// let p = stc.progress();
/// assert_eq!(p.planned, 36); // 6 × 6 lanes at 67.6 mm
/// assert_eq!((p.covered, p.done), (0, false));
/// assert_eq!(stc.planned_path().len(), 36);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SpiralStc {
    params: SpiralStcParams,
    plan: Plan,
    run: Run,
    start: Pose,
    localiser: Localiser,
}

/// Whether a disc of `radius` at `from` drives the straight `d` without touching
/// anything.
fn clear_drive(geometry: &dyn Geometry, from: Point2, radius: Real, d: Vector2) -> bool {
    let cast = DiscCast {
        centre: from,
        radius,
        direction: d,
        max_distance: d.norm(),
    };
    geometry.cast_disc(cast).is_none()
}

impl SpiralStc {
    /// Plans the coverage of `region` in `geometry` for a robot of `radius` meters
    /// starting at `start` (its odometry frame must be the map's).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for bad `params`, a non-finite start pose or a
    /// non-positive radius; [`Error::EmptyRegion`] for a region without area;
    /// [`Error::TooManyCells`] past [`MAX_SUB_CELLS`]; [`Error::StartNotFree`] when the
    /// body at the start touches the map; [`Error::NothingToCover`] when no free
    /// sub-cell can be reached from the start.
    ///
    /// # Complexity
    ///
    /// O(n) geometry queries for n sub-cells (three per sub-cell) and about 25 n for the
    /// raster that explains IR readings.
    pub fn new(
        geometry: &dyn Geometry,
        region: Rect,
        start: Pose,
        radius: Real,
        params: SpiralStcParams,
    ) -> Result<Self, Error> {
        params.validate()?;
        check("start x", start.x, true, "must be finite")?;
        check("start y", start.y, true, "must be finite")?;
        check("start theta", start.theta, true, "must be finite")?;
        positive("radius", radius)?;
        for v in [region.min.x, region.min.y, region.max.x, region.max.y] {
            check("region", v, true, "must be finite")?;
        }
        if !(region.width() > 0.0 && region.height() > 0.0) {
            return Err(Error::EmptyRegion {
                width: region.width(),
                height: region.height(),
            });
        }
        let target = params.cell_size.unwrap_or(2.0 * radius);
        // A tenth of a millimetre more, so that the outer lanes' bodies do not touch
        // the walls they were fitted to.
        let inset = radius + params.clearance + 1e-4;
        let (x0, px, nx_f) = lanes(
            region.min.x,
            region.max.x,
            inset,
            target,
            params.fit_to_region,
        );
        let (y0, py, ny_f) = lanes(
            region.min.y,
            region.max.y,
            inset,
            target,
            params.fit_to_region,
        );
        let cells = (nx_f as u128) * (ny_f as u128);
        if cells > MAX_SUB_CELLS as u128 || !(region.width() / target).is_finite() {
            return Err(Error::TooManyCells {
                cells,
                limit: MAX_SUB_CELLS,
            });
        }
        let lattice = Lattice {
            origin: Point2::new(x0, y0),
            pitch: Vector2::new(px, py),
            nx: nx_f,
            ny: ny_f,
        };
        let n = nx_f * ny_f;
        if !geometry.disc_is_free(start.position(), radius) {
            return Err(Error::StartNotFree {
                x: start.x,
                y: start.y,
                radius,
            });
        }
        let grown = radius + params.clearance;
        let free: Vec<bool> = (0..n)
            .map(|k| geometry.disc_is_free(lattice.centre(k), grown))
            .collect();
        let mut open = vec![[false; 2]; n];
        for k in 0..n {
            if !free[k] {
                continue;
            }
            let a = lattice.centre(k);
            for (v, owner, bit) in lattice.neighbours(k) {
                if owner == k && free[v] {
                    let d = lattice.centre(v) - a;
                    open[k][bit] = clear_drive(geometry, a, grown, d);
                }
            }
        }
        // The start sub-cell: the nearest free one the body can drive to straight.
        let mut by_distance: Vec<usize> = (0..n).filter(|&k| free[k]).collect();
        let s = start.position();
        by_distance.sort_by(|&a, &b| {
            let (da, db) = (
                (lattice.centre(a) - s).norm_squared(),
                (lattice.centre(b) - s).norm_squared(),
            );
            da.total_cmp(&db).then(a.cmp(&b))
        });
        let start_cell = by_distance
            .iter()
            .copied()
            .find(|&k| {
                let d = lattice.centre(k) - s;
                d.norm() < 1e-12 || clear_drive(geometry, s, radius, d)
            })
            .ok_or(Error::NothingToCover {
                x: start.x,
                y: start.y,
            })?;
        let res = 0.25 * px.min(py).max(1e-3);
        let margin = radius + params.expected_range + 2.0 * res;
        let area = Rect {
            min: Point2::new(region.min.x - margin, region.min.y - margin),
            max: Point2::new(region.max.x + margin, region.max.y + margin),
        };
        let raster_cells = (area.width() / res).ceil() * (area.height() / res).ceil();
        let res = if raster_cells > (RASTER_PER_SUB_CELL * n.max(16)) as Real {
            res * (raster_cells / (RASTER_PER_SUB_CELL * n.max(16)) as Real).sqrt() * 1.01
        } else {
            res
        };
        let raster = Raster::new(geometry, area, res);
        let mut patches = Vec::new();
        if !geometry.surfaces_in(&area, &mut patches) {
            patches.clear();
        }
        let mut plan = Plan {
            lattice,
            radius,
            free,
            open,
            planned: vec![true; n],
            planned_count: 0,
            order: Vec::new(),
            tree: Vec::new(),
            mega_nx: nx_f.div_ceil(2),
            raster,
        };
        // Reachable free sub-cells.
        let parent = bfs(&plan, &vec![false; n], start_cell, None);
        plan.planned = (0..n)
            .map(|k| plan.free[k] && parent[k] != usize::MAX)
            .collect();
        plan.planned_count = plan.planned.iter().filter(|p| **p).count();
        build_tree(&mut plan, start_cell, start.theta);
        plan.order = circumnavigate(&plan, start_cell);
        Ok(Self {
            params,
            run: Run::new(n, params.max_ambient),
            plan,
            start,
            localiser: Localiser::new(&params, patches, start),
        })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &SpiralStcParams {
        &self.params
    }

    /// The sub-cell pitch along x and y (in meters).
    #[must_use]
    pub fn pitch(&self) -> (Real, Real) {
        (self.plan.lattice.pitch.x, self.plan.lattice.pitch.y)
    }

    /// How far the run has got.
    #[must_use]
    pub fn progress(&self) -> StcProgress {
        StcProgress {
            planned: self.plan.planned_count,
            covered: self.run.covered_count,
            blocked: self.run.blocked_count,
            unreachable: self.run.unreachable_count,
            done: self.run.done,
        }
    }

    /// The planned sub-cell centres in the order the tree's circumnavigation visits
    /// them, from the start sub-cell (world frame, in meters). Consecutive ones are
    /// neighbours except where blocked sub-cells are skipped; the robot joins those by
    /// a shortest path.
    #[must_use]
    pub fn planned_path(&self) -> Vec<Point2> {
        self.plan
            .order
            .iter()
            .map(|&k| self.plan.lattice.centre(k))
            .collect()
    }

    /// The spanning tree's edges, as pairs of mega-cell centres (world frame, in
    /// meters).
    #[must_use]
    pub fn tree_edges(&self) -> Vec<(Point2, Point2)> {
        let l = &self.plan.lattice;
        let mega_centre = |m: usize| {
            let (mi, mj) = (m % self.plan.mega_nx, m / self.plan.mega_nx);
            Point2::new(
                l.origin.x + (2.0 * mi as Real + 0.5) * l.pitch.x,
                l.origin.y + (2.0 * mj as Real + 0.5) * l.pitch.y,
            )
        };
        let mut out = Vec::new();
        for (m, e) in self.plan.tree.iter().enumerate() {
            if e[0] {
                out.push((mega_centre(m), mega_centre(m + 1)));
            }
            if e[1] {
                out.push((mega_centre(m), mega_centre(m + self.plan.mega_nx)));
            }
        }
        out
    }

    /// The pose the planner believes the robot is at: odometry corrected by the IR
    /// readings against the map (see [`SpiralStcParams::localise`]).
    #[must_use]
    pub fn estimate(&self) -> Pose {
        self.localiser.estimate()
    }

    /// Whether the sub-cell nearest `p` has been covered.
    #[must_use]
    pub fn is_covered(&self, p: Point2) -> bool {
        self.run.covered[self.plan.lattice.nearest(p)]
    }
}

#[cfg(test)]
mod tests;
