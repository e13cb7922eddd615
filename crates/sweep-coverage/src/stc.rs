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

use crate::error::{Error, check, fraction, non_negative, positive};
use crate::random_walk::{RandomWalk, RandomWalkParams};
use localise::Localiser;
use rand::RngCore;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use sweep_core::math::wrap_angle;
use sweep_core::{
    Ambient, CoveragePercept, CoverageStrategy, Geometry, Point2, Pose, Real, Rect, SensorLayout,
    Vector2, VelocitySetPoint,
};

mod localise;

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
    /// Hand over to [`RandomWalk`] at the same speed, to sweep what the lattice and the
    /// odometry drift left over.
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
        non_negative("clearance", self.clearance)?;
        positive("speed", self.speed)?;
        positive("turn_rate", self.turn_rate)?;
        positive("look_ahead", self.look_ahead)?;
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
        positive("reach_tolerance", self.reach_tolerance)?;
        non_negative("expected_range", self.expected_range)?;
        non_negative("obstacle_distance", self.obstacle_distance)?;
        non_negative("block_margin", self.block_margin)?;
        non_negative("back_off", self.back_off)?;
        positive("waypoint_timeout", self.waypoint_timeout)?;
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
        fraction("reflectivity_floor", self.reflectivity_floor)?;
        non_negative("odometry_noise", self.odometry_noise)?;
        positive("wheel_base", self.wheel_base)?;
        positive("reading_noise", self.reading_noise)?;
        non_negative("reading_relative_noise", self.reading_relative_noise)?;
        non_negative("ambient_bias", self.ambient_bias)?;
        non_negative("min_signal", self.min_signal)?;
        check(
            "guard_threshold",
            f64::from(self.guard_threshold),
            self.guard_threshold >= self.obstacle_threshold,
            "must be >= obstacle_threshold",
        )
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

/// The lattice of sub-cell centres.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Lattice {
    origin: Point2,
    pitch: Vector2,
    nx: usize,
    ny: usize,
}

impl Lattice {
    fn index(&self, i: usize, j: usize) -> usize {
        j * self.nx + i
    }

    fn coords(&self, k: usize) -> (usize, usize) {
        (k % self.nx, k / self.nx)
    }

    fn centre(&self, k: usize) -> Point2 {
        let (i, j) = self.coords(k);
        Point2::new(
            self.origin.x + i as Real * self.pitch.x,
            self.origin.y + j as Real * self.pitch.y,
        )
    }

    fn nearest(&self, p: Point2) -> usize {
        let f = |v: Real, o: Real, s: Real, n: usize| -> usize {
            if s > 0.0 {
                (((v - o) / s).round().max(0.0) as usize).min(n - 1)
            } else {
                0
            }
        };
        self.index(
            f(p.x, self.origin.x, self.pitch.x, self.nx),
            f(p.y, self.origin.y, self.pitch.y, self.ny),
        )
    }

    /// The 4-neighbours of `k` with the edge-bit index of the edge: (neighbour, edge
    /// owner, 0 = east edge / 1 = north edge of the owner).
    fn neighbours(&self, k: usize) -> impl Iterator<Item = (usize, usize, usize)> {
        let (i, j) = self.coords(k);
        let (nx, ny) = (self.nx, self.ny);
        let e = (i + 1 < nx).then(|| (k + 1, k, 0));
        let n = (j + 1 < ny).then(|| (k + nx, k, 1));
        let w = (i > 0).then(|| (k - 1, k - 1, 0));
        let s = (j > 0).then(|| (k - nx, k - nx, 1));
        [e, n, w, s].into_iter().flatten()
    }
}

/// Lanes along one axis: `(first centre, pitch, count)`.
fn lanes(lo: Real, hi: Real, inset: Real, target: Real, fit: bool) -> (Real, Real, usize) {
    let (a, b) = (lo + inset, hi - inset);
    let span = b - a;
    if span <= 0.0 {
        return (0.5 * (lo + hi), target, 1);
    }
    if fit {
        // An even count, so that every mega-cell is whole: a half mega-cell along a
        // side would make the circumnavigation double back along it.
        let n = ((span / target - 1e-9).ceil().max(1.0) as usize + 1).next_multiple_of(2);
        (a, span / (n - 1) as Real, n)
    } else {
        let n = (span / target + 1e-9).floor() as usize + 1;
        (a + 0.5 * (span - (n - 1) as Real * target), target, n)
    }
}

/// A coarse raster of where the map has surfaces, to tell whether a reading is
/// explained by the map.
#[derive(Debug, Clone, PartialEq)]
struct Raster {
    origin: Point2,
    res: Real,
    nx: usize,
    ny: usize,
    occupied: Vec<bool>,
}

impl Raster {
    fn new(geometry: &dyn Geometry, area: Rect, res: Real) -> Self {
        let nx = (area.width() / res).ceil().max(1.0) as usize;
        let ny = (area.height() / res).ceil().max(1.0) as usize;
        let half_diagonal = res * std::f64::consts::FRAC_1_SQRT_2;
        let mut occupied = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let c = Point2::new(
                    area.min.x + (i as Real + 0.5) * res,
                    area.min.y + (j as Real + 0.5) * res,
                );
                occupied.push(!geometry.disc_is_free(c, half_diagonal));
            }
        }
        Self {
            origin: area.min,
            res,
            nx,
            ny,
            occupied,
        }
    }

    /// Whether the map has a surface near `p`; points off the raster count as
    /// occupied (unknown: the map may hold anything there).
    fn occupied(&self, p: Point2) -> bool {
        let (x, y) = (
            (p.x - self.origin.x) / self.res,
            (p.y - self.origin.y) / self.res,
        );
        if !(x >= 0.0 && y >= 0.0) {
            return true;
        }
        let (i, j) = (x as usize, y as usize);
        if i >= self.nx || j >= self.ny {
            return true;
        }
        self.occupied[j * self.nx + i]
    }
}

/// The immutable plan: lattice, map, tree and circumnavigation order.
#[derive(Debug, Clone, PartialEq)]
struct Plan {
    lattice: Lattice,
    radius: Real,
    /// Per sub-cell: the grown body fits at its centre.
    free: Vec<bool>,
    /// Per sub-cell: the edge to the east / north neighbour is passable.
    open: Vec<[bool; 2]>,
    /// Per sub-cell: free and reachable from the start.
    planned: Vec<bool>,
    planned_count: usize,
    /// The circumnavigation order of the planned sub-cells, from the start sub-cell.
    order: Vec<usize>,
    /// Per mega-cell: tree edges east, north, west, south.
    tree: Vec<[bool; 4]>,
    mega_nx: usize,
    raster: Raster,
}

impl Plan {
    fn open(&self, a: usize, b: usize) -> bool {
        let l = &self.lattice;
        let (ai, aj) = l.coords(a);
        let (bi, bj) = l.coords(b);
        if aj == bj && bi == ai + 1 {
            self.open[a][0]
        } else if aj == bj && ai == bi + 1 {
            self.open[b][0]
        } else if ai == bi && bj == aj + 1 {
            self.open[a][1]
        } else if ai == bi && aj == bj + 1 {
            self.open[b][1]
        } else {
            false
        }
    }
}

/// Breadth-first search on the passable sub-cell graph from `from`, skipping `blocked`
/// cells (the start itself may be blocked). Returns the parent of every reached cell
/// (`usize::MAX` = unreached, the start is its own parent); stops early at `goal`.
fn bfs(plan: &Plan, blocked: &[bool], from: usize, goal: Option<usize>) -> Vec<usize> {
    let mut parent = vec![usize::MAX; plan.free.len()];
    parent[from] = from;
    let mut queue = VecDeque::from([from]);
    while let Some(u) = queue.pop_front() {
        if Some(u) == goal {
            break;
        }
        for (v, owner, bit) in plan.lattice.neighbours(u) {
            if parent[v] == usize::MAX && plan.open[owner][bit] && plan.planned[v] && !blocked[v] {
                parent[v] = u;
                queue.push_back(v);
            }
        }
    }
    parent
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Track,
    BackOff { from: Point2, until: Real },
}

/// The state of one run.
#[derive(Debug, Clone, PartialEq)]
struct Run {
    started: bool,
    covered: Vec<bool>,
    blocked: Vec<bool>,
    unreachable: Vec<bool>,
    queued: Vec<bool>,
    covered_count: usize,
    blocked_count: usize,
    unreachable_count: usize,
    route: VecDeque<usize>,
    prev: Point2,
    at: Option<usize>,
    cursor: usize,
    mode: Mode,
    turning: bool,
    since: Real,
    done: bool,
    ambient: Ambient,
    fallback: Option<RandomWalk>,
}

impl Run {
    fn new(cells: usize, max_ambient: u16) -> Self {
        Self {
            started: false,
            covered: vec![false; cells],
            blocked: vec![false; cells],
            unreachable: vec![false; cells],
            queued: vec![false; cells],
            covered_count: 0,
            blocked_count: 0,
            unreachable_count: 0,
            route: VecDeque::new(),
            prev: Point2::origin(),
            at: None,
            cursor: 0,
            mode: Mode::Track,
            turning: false,
            since: 0.0,
            done: false,
            ambient: Ambient::new(max_ambient),
            fallback: None,
        }
    }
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
                    open[k][bit] = geometry.cast_disc(a, grown, d, d.norm()).is_none();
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
                d.norm() < 1e-12 || geometry.cast_disc(s, radius, d, d.norm()).is_none()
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

    fn centre(&self, k: usize) -> Point2 {
        self.plan.lattice.centre(k)
    }

    fn mark_covered(&mut self, k: usize) {
        if !self.run.covered[k] {
            self.run.covered[k] = true;
            if self.plan.planned[k] {
                self.run.covered_count += 1;
            }
        }
    }

    /// Blocks `k`; returns whether it was new.
    fn block(&mut self, k: usize) -> bool {
        if self.run.blocked[k] {
            return false;
        }
        self.run.blocked[k] = true;
        self.run.blocked_count += 1;
        true
    }

    /// Blocks every sub-cell whose grown body would hold `p`; returns how many were new.
    fn block_around(&mut self, p: Point2) -> usize {
        let reach = self.plan.radius + self.params.clearance + self.params.block_margin;
        let l = self.plan.lattice;
        let span_x = (reach / l.pitch.x.max(1e-9)).ceil() as usize + 1;
        let span_y = (reach / l.pitch.y.max(1e-9)).ceil() as usize + 1;
        let (ci, cj) = l.coords(l.nearest(p));
        let mut new = 0;
        for j in cj.saturating_sub(span_y)..=(cj + span_y).min(l.ny - 1) {
            for i in ci.saturating_sub(span_x)..=(ci + span_x).min(l.nx - 1) {
                let k = l.index(i, j);
                if (l.centre(k) - p).norm() <= reach && self.block(k) {
                    new += 1;
                }
            }
        }
        new
    }

    /// Drops the route and plans afresh from where the robot is.
    fn replan(&mut self, pos: Point2) {
        for k in self.run.route.drain(..) {
            self.run.queued[k] = false;
        }
        self.run.cursor = 0;
        let origin = if let Some(k) = self.run.at {
            k
        } else {
            // Not yet at the start sub-cell: head for the nearest unblocked one.
            let mut best: Option<(Real, usize)> = None;
            for k in 0..self.plan.free.len() {
                if self.plan.planned[k] && !self.run.blocked[k] {
                    let d = (self.centre(k) - pos).norm();
                    if best.is_none_or(|(bd, _)| d < bd) {
                        best = Some((d, k));
                    }
                }
            }
            let Some((_, k)) = best else {
                self.run.done = true;
                return;
            };
            self.run.route.push_back(k);
            self.run.queued[k] = true;
            k
        };
        let parent = bfs(&self.plan, &self.run.blocked, origin, None);
        for (k, &up) in parent.iter().enumerate() {
            if self.plan.planned[k]
                && up == usize::MAX
                && !self.run.blocked[k]
                && !self.run.covered[k]
                && !self.run.unreachable[k]
            {
                self.run.unreachable[k] = true;
                self.run.unreachable_count += 1;
            }
        }
        self.run.prev = pos;
        self.run.since = f64::NAN;
        self.run.turning = false;
    }

    /// Keeps at least two waypoints queued when the plan has them.
    fn refill(&mut self) {
        while self.run.route.len() < 2 {
            let ((Some(&from), _) | (None, Some(from))) = (self.run.route.back(), self.run.at)
            else {
                return;
            };
            let target = loop {
                let Some(&k) = self.plan.order.get(self.run.cursor) else {
                    return;
                };
                self.run.cursor += 1;
                let r = &self.run;
                if !(r.covered[k] || r.blocked[k] || r.unreachable[k] || r.queued[k]) {
                    break k;
                }
            };
            if self.plan.open(from, target) {
                self.run.route.push_back(target);
                self.run.queued[target] = true;
                continue;
            }
            let parent = bfs(&self.plan, &self.run.blocked, from, Some(target));
            if parent[target] == usize::MAX {
                self.run.unreachable[target] = true;
                self.run.unreachable_count += 1;
                continue;
            }
            let mut path = vec![target];
            let mut k = target;
            while parent[k] != k {
                k = parent[k];
                if k != from {
                    path.push(k);
                }
            }
            for &k in path.iter().rev() {
                self.run.route.push_back(k);
                self.run.queued[k] = true;
            }
        }
    }

    /// The pure-pursuit target: `look_ahead` along the route beyond the robot's
    /// projection on the current segment, and the segment parameter of that projection.
    fn carrot(&self, pos: Point2) -> (Point2, Real) {
        let Some(&first) = self.run.route.front() else {
            return (pos, 1.0);
        };
        let (a, b) = (self.run.prev, self.centre(first));
        let ab = b - a;
        let len = ab.norm();
        let t = if len > 1e-12 {
            ((pos - a).dot(&ab) / (len * len)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let mut at = a + ab * t;
        let mut left = self.params.look_ahead;
        let mut seg_end = b;
        let mut rest = self.run.route.iter().skip(1);
        loop {
            let d = (seg_end - at).norm();
            if d >= left {
                return (at + (seg_end - at) * (left / d), t);
            }
            left -= d;
            let before = seg_end - at;
            at = seg_end;
            match rest.next() {
                // Not around a turn of more than a right angle: there the robot has to
                // stop and turn anyway, and a carrot folded back onto it has no
                // direction.
                Some(&k) if (self.centre(k) - at).dot(&before) >= -1e-12 => {
                    seg_end = self.centre(k);
                }
                _ => return (at, t),
            }
        }
    }

    /// Whether a front sensor sees something ahead the map does not explain; returns
    /// the estimated obstacle point.
    fn unexpected_obstacle(
        &self,
        proximity: &[u16],
        layout: &SensorLayout,
        pose: &Pose,
    ) -> Option<Point2> {
        let p = &self.params;
        let r = self.plan.radius;
        let pos = pose.position();
        for s in layout.ahead() {
            if !self.run.ambient.sees(proximity, [s], p.obstacle_threshold) {
                continue;
            }
            let bearing = layout.bearing(s).unwrap_or(0.0);
            let step = 0.5 * self.plan.raster.res;
            let explained = [-0.26, 0.0, 0.26].iter().any(|da| {
                let dir = Vector2::new(
                    (pose.theta + bearing + da).cos(),
                    (pose.theta + bearing + da).sin(),
                );
                let mut d = r;
                while d <= r + p.expected_range + 1e-12 {
                    if self.plan.raster.occupied(pos + dir * d) {
                        return true;
                    }
                    d += step;
                }
                false
            });
            if explained {
                continue;
            }
            let dir = Vector2::new((pose.theta + bearing).cos(), (pose.theta + bearing).sin());
            let obstacle = pos + dir * (r + p.obstacle_distance);
            // Only what lies on the way ahead matters.
            let reach = r + p.clearance + p.block_margin;
            let mut a = pos;
            for &k in self.run.route.iter().take(2) {
                let b = self.centre(k);
                if segment_distance(obstacle, a, b) <= reach {
                    return Some(obstacle);
                }
                a = b;
            }
        }
        None
    }

    fn finished(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        self.run.done = true;
        match self.params.after {
            AfterCoverage::Stop => VelocitySetPoint::STOP,
            AfterCoverage::RandomWalk => {
                let speed = self.params.speed;
                let walk = self.run.fallback.get_or_insert_with(|| {
                    RandomWalk::new(RandomWalkParams {
                        speed,
                        ..RandomWalkParams::default()
                    })
                    .unwrap_or_default()
                });
                walk.command(percept, rng)
            }
        }
    }
}

fn segment_distance(p: Point2, a: Point2, b: Point2) -> Real {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
}

/// Grows the spanning tree over the mega-cells holding a planned sub-cell, depth first
/// from the start's mega-cell, each cell scanning its neighbours counter-clockwise from
/// its parent (the spiral rule).
fn build_tree(plan: &mut Plan, start_cell: usize, heading: Real) {
    let l = plan.lattice;
    let (mnx, mny) = (l.nx.div_ceil(2), l.ny.div_ceil(2));
    let mega_of = |k: usize| {
        let (i, j) = l.coords(k);
        (j / 2) * mnx + i / 2
    };
    let mut has = vec![false; mnx * mny];
    for k in 0..plan.planned.len() {
        if plan.planned[k] {
            has[mega_of(k)] = true;
        }
    }
    // Whether mega-cells m and its neighbour in direction d (0 E, 1 N, 2 W, 3 S) are
    // joined by a passable pair of planned sub-cells.
    let joined = |m: usize, d: usize| -> Option<usize> {
        let (mi, mj) = (m % mnx, m / mnx);
        let (ni, nj) = match d {
            0 if mi + 1 < mnx => (mi + 1, mj),
            1 if mj + 1 < mny => (mi, mj + 1),
            2 if mi > 0 => (mi - 1, mj),
            3 if mj > 0 => (mi, mj - 1),
            _ => return None,
        };
        let nm = nj * mnx + ni;
        if !has[nm] {
            return None;
        }
        let sub = |i: usize, j: usize| (i < l.nx && j < l.ny).then(|| l.index(i, j));
        let pairs = match d {
            0 => [
                ((2 * mi + 1, 2 * mj), (2 * ni, 2 * nj)),
                ((2 * mi + 1, 2 * mj + 1), (2 * ni, 2 * nj + 1)),
            ],
            1 => [
                ((2 * mi, 2 * mj + 1), (2 * ni, 2 * nj)),
                ((2 * mi + 1, 2 * mj + 1), (2 * ni + 1, 2 * nj)),
            ],
            2 => [
                ((2 * mi, 2 * mj), (2 * ni + 1, 2 * nj)),
                ((2 * mi, 2 * mj + 1), (2 * ni + 1, 2 * nj + 1)),
            ],
            _ => [
                ((2 * mi, 2 * mj), (2 * ni, 2 * nj + 1)),
                ((2 * mi + 1, 2 * mj), (2 * ni + 1, 2 * nj + 1)),
            ],
        };
        pairs
            .iter()
            .any(|&((ai, aj), (bi, bj))| match (sub(ai, aj), sub(bi, bj)) {
                (Some(a), Some(b)) => plan.planned[a] && plan.planned[b] && plan.open(a, b),
                _ => false,
            })
            .then_some(nm)
    };
    let mut tree = vec![[false; 4]; mnx * mny];
    let mut seen = vec![false; mnx * mny];
    let root = mega_of(start_cell);
    // The root scans from the direction behind the robot, so its first choice is to
    // the robot's right, as every later cell's.
    let ahead =
        ((wrap_angle(heading) / std::f64::consts::FRAC_PI_2).round() as i64).rem_euclid(4) as usize;
    let behind = (ahead + 2) % 4;
    seen[root] = true;
    // (cell, direction of its parent, candidates tried, candidates to try)
    let mut stack = vec![(root, behind, 0usize, 4usize)];
    while let Some(top) = stack.last_mut() {
        let (m, p, tried, total) = *top;
        if tried == total {
            stack.pop();
            continue;
        }
        top.2 += 1;
        let d = (p + 1 + tried) % 4;
        if let Some(nm) = joined(m, d) {
            if !seen[nm] {
                seen[nm] = true;
                tree[m][d] = true;
                tree[nm][(d + 2) % 4] = true;
                stack.push((nm, (d + 2) % 4, 0, 3));
            }
        }
    }
    plan.tree = tree;
}

/// The circumnavigation of the tree on the sub-cells, counter-clockwise with the tree
/// on the left, from `start_cell`: each sub-cell moves on around its own mega-cell
/// (bottom-left east, bottom-right north, top-right west, top-left south) unless a tree
/// edge lies to its right, which it then crosses. Only planned sub-cells are kept.
fn circumnavigate(plan: &Plan, start_cell: usize) -> Vec<usize> {
    let l = plan.lattice;
    let mnx = l.nx.div_ceil(2);
    let (si, sj) = l.coords(start_cell);
    let (mut i, mut j) = (si, sj);
    let mut order = Vec::with_capacity(plan.planned_count);
    let limit = 4 * plan.tree.len() + 4;
    for _ in 0..limit {
        if i < l.nx && j < l.ny {
            let k = l.index(i, j);
            if plan.planned[k] {
                order.push(k);
            }
        }
        let m = (j / 2) * mnx + i / 2;
        let edges = plan.tree[m];
        // (own move, move to the right): 0 E, 1 N, 2 W, 3 S
        let (own, right) = match (i % 2, j % 2) {
            (0, 0) => (0, 3),
            (1, 0) => (1, 0),
            (1, 1) => (2, 1),
            _ => (3, 2),
        };
        let d = if edges[right] { right } else { own };
        match d {
            0 => i += 1,
            1 => j += 1,
            2 => i -= 1,
            _ => j -= 1,
        }
        if (i, j) == (si, sj) {
            break;
        }
    }
    order
}

impl CoverageStrategy for SpiralStc {
    fn name(&self) -> String {
        "spiral-STC".to_owned()
    }

    fn reset(&mut self) {
        self.run = Run::new(self.plan.free.len(), self.params.max_ambient);
        self.localiser.reset(self.start);
    }

    fn command(
        &mut self,
        percept: &CoveragePercept<'_>,
        rng: &mut dyn RngCore,
    ) -> VelocitySetPoint {
        let odometry = percept.odometry;
        if !odometry.is_finite() || !percept.dt.is_finite() || !percept.time.is_finite() {
            return VelocitySetPoint::STOP;
        }
        let p = self.params;
        self.run.ambient.update(percept.proximity);
        if !self.run.started {
            // The odometry frame is the map's: start the estimate at its first pose.
            self.localiser.reset(odometry);
        }
        self.localiser.update(
            odometry,
            percept.proximity,
            percept.layout,
            &self.run.ambient,
        );
        let pose = self.localiser.estimate();
        let pos = pose.position();
        if !self.run.started {
            self.run.started = true;
            self.run.prev = pos;
            let first = self.plan.order[0];
            self.run.route.push_back(first);
            self.run.queued[first] = true;
            self.run.since = percept.time;
        }
        if self.run.done {
            return self.finished(percept, rng);
        }
        if let Mode::BackOff { from, until } = self.run.mode {
            if (pos - from).norm() < p.back_off && percept.time < until {
                return VelocitySetPoint::new(-0.5 * p.speed, 0.0);
            }
            self.run.mode = Mode::Track;
            self.replan(pos);
        }
        if percept.bumped {
            let ahead = pos + pose.heading() * (self.plan.radius + 0.005);
            if self.block_around(ahead) == 0 {
                if let Some(&k) = self.run.route.front() {
                    self.block(k);
                }
            }
            self.run.mode = Mode::BackOff {
                from: pos,
                until: percept.time + 2.0 * p.back_off / p.speed + 0.5,
            };
            return VelocitySetPoint::new(-0.5 * p.speed, 0.0);
        }
        if self.run.since.is_nan() {
            self.run.since = percept.time;
        }
        // Waypoints reached.
        loop {
            self.refill();
            let Some(&k) = self.run.route.front() else {
                break;
            };
            let c = self.centre(k);
            let (_, t) = self.carrot(pos);
            let ab = c - self.run.prev;
            let lateral = if ab.norm() > 1e-12 {
                (ab.x * (pos.y - self.run.prev.y) - ab.y * (pos.x - self.run.prev.x)).abs()
                    / ab.norm()
            } else {
                (pos - c).norm()
            };
            let half = 0.5 * self.plan.lattice.pitch.x.min(self.plan.lattice.pitch.y);
            if (pos - c).norm() <= p.reach_tolerance || (t >= 1.0 && lateral <= half) {
                self.run.route.pop_front();
                self.run.queued[k] = false;
                self.mark_covered(k);
                self.run.at = Some(k);
                self.run.prev = c;
                self.run.since = percept.time;
            } else {
                break;
            }
        }
        let Some(&target) = self.run.route.front() else {
            return self.finished(percept, rng);
        };
        if percept.time - self.run.since > p.waypoint_timeout {
            self.block(target);
            self.replan(pos);
            return VelocitySetPoint::STOP;
        }
        let (carrot, _) = self.carrot(pos);
        let to = carrot - pos;
        let dist = to.norm();
        let alpha = if dist > 1e-9 {
            wrap_angle(to.y.atan2(to.x) - pose.theta)
        } else {
            0.0
        };
        self.run.turning = if self.run.turning {
            alpha.abs() > p.align_tolerance.max(p.turn_rate * percept.dt)
        } else {
            alpha.abs() > p.turn_in_place_angle
        };
        if self.run.turning {
            return VelocitySetPoint::new(0.0, p.turn_rate.copysign(alpha));
        }
        // About to drive: first the guard, then what the map does not explain.
        if self
            .run
            .ambient
            .sees(percept.proximity, percept.layout.front(), p.guard_threshold)
        {
            let c = self.centre(target);
            if (pos - c).norm() <= 0.5 * self.plan.lattice.pitch.x.min(self.plan.lattice.pitch.y) {
                // As close as it gets: count it as reached.
                self.run.route.pop_front();
                self.run.queued[target] = false;
                self.mark_covered(target);
                self.run.at = Some(target);
                self.run.prev = pos;
                self.run.since = percept.time;
            } else {
                self.block(target);
                self.replan(pos);
            }
            return VelocitySetPoint::STOP;
        }
        if let Some(obstacle) = self.unexpected_obstacle(percept.proximity, percept.layout, &pose) {
            if self.block_around(obstacle) == 0 {
                self.block(target);
            }
            self.replan(pos);
            return VelocitySetPoint::STOP;
        }
        let v = p.speed;
        let limit = 2.0 * p.turn_rate.max(v / (0.5 * self.plan.radius));
        let omega = if dist > 1e-9 {
            (2.0 * v * alpha.sin() / dist).clamp(-limit, limit)
        } else {
            0.0
        };
        VelocitySetPoint::new(v, omega)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use sweep_core::{DiscCastHit, DiscContact, RayHit, Surface};

    /// A walled rectangle with axis-aligned boxes inside: the test double.
    struct Boxes {
        bounds: Rect,
        boxes: Vec<Rect>,
    }

    fn rect(x0: Real, y0: Real, x1: Real, y1: Real) -> Rect {
        Rect::new(Point2::new(x0, y0), Point2::new(x1, y1)).unwrap()
    }

    impl Boxes {
        fn new(w: Real, h: Real, boxes: Vec<Rect>) -> Self {
            Self {
                bounds: rect(0.0, 0.0, w, h),
                boxes,
            }
        }

        /// Distance from `c` to the nearest surface (negative inside), and the normal.
        fn clearance(&self, c: Point2) -> (Real, Vector2) {
            let b = &self.bounds;
            let mut best = (c.x - b.min.x, Vector2::x());
            for (d, n) in [
                (b.max.x - c.x, -Vector2::x()),
                (c.y - b.min.y, Vector2::y()),
                (b.max.y - c.y, -Vector2::y()),
            ] {
                if d < best.0 {
                    best = (d, n);
                }
            }
            for r in &self.boxes {
                let q = Point2::new(c.x.clamp(r.min.x, r.max.x), c.y.clamp(r.min.y, r.max.y));
                let d = c - q;
                let (dist, n) = if d.norm() > 0.0 {
                    (d.norm(), d / d.norm())
                } else {
                    (-1e-3, Vector2::x())
                };
                if dist < best.0 {
                    best = (dist, n);
                }
            }
            best
        }
    }

    impl Geometry for Boxes {
        fn cast_ray(&self, origin: Point2, direction: Vector2, max: Real) -> Option<RayHit> {
            let dir = direction.try_normalize(1e-12)?;
            let mut t = 0.0;
            while t <= max {
                let p = origin + dir * t;
                let (d, normal) = self.clearance(p);
                if d <= 1e-4 {
                    return Some(RayHit {
                        distance: t,
                        point: p,
                        normal,
                        reflectivity: 1.0,
                        surface: Surface::Wall,
                    });
                }
                t += d.max(1e-4);
            }
            None
        }

        fn disc_contact(&self, centre: Point2, radius: Real) -> Option<DiscContact> {
            let (d, normal) = self.clearance(centre);
            (d < radius).then(|| DiscContact {
                point: centre - normal * d,
                normal,
                depth: radius - d,
                surface: Surface::Wall,
            })
        }

        fn cast_disc(&self, c: Point2, r: Real, dir: Vector2, max: Real) -> Option<DiscCastHit> {
            let dir = dir.try_normalize(1e-12)?;
            let mut t = 0.0;
            loop {
                let (d, normal) = self.clearance(c + dir * t);
                if d < r {
                    return Some(DiscCastHit {
                        distance: t,
                        normal,
                        surface: Surface::Wall,
                    });
                }
                if t >= max {
                    return None;
                }
                t = (t + (d - r).max(1e-4)).min(max);
            }
        }

        fn bounds(&self) -> Rect {
            self.bounds
        }
    }

    const R: Real = 0.035;

    fn stc(world: &Boxes, start: Pose) -> SpiralStc {
        SpiralStc::new(world, world.bounds, start, R, SpiralStcParams::default()).unwrap()
    }

    fn neighbours(a: Point2, b: Point2, pitch: (Real, Real)) -> bool {
        let d = b - a;
        let (dx, dy) = (d.x.abs() / pitch.0, d.y.abs() / pitch.1);
        ((dx - 1.0).abs() < 1e-6 && dy < 1e-6) || ((dy - 1.0).abs() < 1e-6 && dx < 1e-6)
    }

    #[test]
    fn an_empty_room_is_one_hamiltonian_cycle_of_neighbours() {
        let world = Boxes::new(0.4, 0.5, vec![]);
        let s = stc(&world, Pose::new(0.2, 0.25, 0.0));
        let path = s.planned_path();
        // 6 × 8 lanes; every sub-cell once.
        assert_eq!(path.len(), 48);
        assert_eq!(s.progress().planned, 48);
        let pitch = s.pitch();
        assert!(pitch.0 <= 2.0 * R && pitch.1 <= 2.0 * R);
        for w in path.windows(2) {
            assert!(neighbours(w[0], w[1], pitch), "{w:?}");
        }
        // A cycle: the last is a neighbour of the first.
        assert!(neighbours(path[0], path[47], pitch));
        // 3 × 4 mega-cells: a tree has 11 edges.
        assert_eq!(s.tree_edges().len(), 11);
    }

    #[test]
    fn the_spiral_rule_follows_the_boundary_first() {
        // From the bottom-left corner facing east, the first child is to the right
        // (south: none), then ahead (east): the tree runs along the bottom edge.
        let world = Boxes::new(0.6, 0.6, vec![]);
        let s = stc(&world, Pose::new(0.05, 0.05, 0.0));
        let edges = s.tree_edges();
        let (a, b) = edges
            .iter()
            .find(|(a, _)| (a.x - edges[0].0.x).abs() < 1e-9 && (a.y - edges[0].0.y).abs() < 1e-9)
            .unwrap();
        assert!(b.x > a.x && (b.y - a.y).abs() < 1e-9, "{a:?} -> {b:?}");
    }

    #[test]
    fn furniture_cells_are_skipped_and_the_rest_are_visited_by_neighbour_steps() {
        let world = Boxes::new(0.8, 0.5, vec![rect(0.53, 0.2, 0.63, 0.3)]);
        let s = stc(&world, Pose::new(0.1, 0.1, 1.0));
        let path = s.planned_path();
        let mut seen = std::collections::HashSet::new();
        for p in &path {
            assert!(
                world.disc_is_free(*p, R),
                "planned cell in furniture: {p:?}"
            );
            assert!(
                seen.insert(((p.x * 1e6) as i64, (p.y * 1e6) as i64)),
                "twice: {p:?}"
            );
        }
        let l = s.plan.lattice;
        let free = (0..l.nx * l.ny)
            .filter(|&k| world.disc_is_free(l.centre(k), R + s.params.clearance))
            .count();
        assert_eq!(path.len(), free, "every free sub-cell is planned");
        assert!(free < l.nx * l.ny);
    }

    /// Drives the strategy on perfect odometry in `world` (no sensors); returns the
    /// visited positions.
    fn drive(s: &mut SpiralStc, start: Pose, seconds: Real) -> Vec<Point2> {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let (mut pose, dt, clear) = (start, 0.01, [0u16; 8]);
        let mut out = vec![pose.position()];
        for k in 0..(seconds / dt) as usize {
            let p = CoveragePercept {
                proximity: &clear,
                layout: crate::motion::khepera(),
                odometry: pose,
                bumped: false,
                time: k as Real * dt,
                dt,
            };
            let v = s.command(&p, &mut rng);
            pose =
                Pose::new(pose.x, pose.y, pose.theta + v.angular * dt).advanced(v.linear * dt, 0.0);
            out.push(pose.position());
        }
        out
    }

    #[test]
    fn on_perfect_odometry_it_covers_every_planned_cell_and_stops() {
        let world = Boxes::new(0.8, 0.5, vec![rect(0.53, 0.2, 0.63, 0.3)]);
        let start = Pose::new(0.1, 0.1, 2.0);
        let mut s = stc(&world, start);
        let trail = drive(&mut s, start, 120.0);
        let pr = s.progress();
        assert!(pr.done, "{pr:?}");
        assert_eq!(pr.covered, pr.planned, "{pr:?}");
        assert_eq!(pr.blocked, 0);
        for p in &trail {
            assert!(world.disc_is_free(*p, R), "body in an obstacle at {p:?}");
        }
        // Stopped at the end.
        let n = trail.len();
        assert_eq!(trail[n - 1], trail[n - 100]);
        // Reset starts over.
        s.reset();
        assert_eq!(s.progress().covered, 0);
    }

    #[test]
    fn an_unmapped_obstacle_ahead_is_blocked_and_the_run_still_finishes() {
        let world = Boxes::new(0.4, 0.5, vec![]);
        let start = Pose::new(0.05, 0.05, 0.0);
        let mut s = stc(&world, start);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let seen = [0, 0, 600, 600, 0, 0, 0, 0];
        let pose = Pose::new(0.045, 0.045, 0.0);
        let percept = |prox| CoveragePercept {
            proximity: prox,
            layout: crate::motion::khepera(),
            odometry: pose,
            bumped: false,
            time: 0.0,
            dt: 0.01,
        };
        s.command(&percept(&clear), &mut rng);
        // Facing east in the open, with something bright just ahead.
        let v = s.command(&percept(&seen), &mut rng);
        assert_eq!(v, VelocitySetPoint::STOP);
        assert!(s.progress().blocked >= 1);
        // A mapped wall ahead is not an obstacle: the west wall, facing west.
        let mut t = stc(&world, Pose::new(0.045, 0.25, std::f64::consts::PI));
        let west = CoveragePercept {
            proximity: &seen,
            layout: crate::motion::khepera(),
            odometry: Pose::new(0.045, 0.25, std::f64::consts::PI),
            bumped: false,
            time: 0.0,
            dt: 0.01,
        };
        t.command(&percept(&clear), &mut rng);
        t.command(&west, &mut rng);
        assert_eq!(t.progress().blocked, 0);
    }

    #[test]
    fn bumps_everywhere_end_in_done_not_a_loop() {
        let world = Boxes::new(0.4, 0.5, vec![]);
        let start = Pose::new(0.2, 0.25, 0.0);
        let mut s = stc(&world, start);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let mut pose = start;
        for k in 0..200_000 {
            let p = CoveragePercept {
                proximity: &clear,
                layout: crate::motion::khepera(),
                odometry: pose,
                bumped: k % 50 == 49,
                time: Real::from(k) * 0.01,
                dt: 0.01,
            };
            let v = s.command(&p, &mut rng);
            pose = Pose::new(pose.x, pose.y, pose.theta + v.angular * 0.01)
                .advanced(v.linear * 0.01, 0.0);
            if s.progress().done {
                break;
            }
        }
        assert!(s.progress().done, "{:?}", s.progress());
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let world = Boxes::new(0.4, 0.5, vec![rect(0.1, 0.1, 0.3, 0.3)]);
        let p = SpiralStcParams::default();
        let r = world.bounds;
        let e = SpiralStc::new(&world, r, Pose::new(f64::NAN, 0.1, 0.0), R, p);
        assert!(matches!(e, Err(Error::InvalidParameter { .. })));
        let e = SpiralStc::new(&world, r, Pose::new(0.2, 0.2, 0.0), R, p);
        assert!(matches!(e, Err(Error::StartNotFree { .. })));
        let flat = Rect {
            min: Point2::new(0.0, 0.0),
            max: Point2::new(0.4, 0.0),
        };
        let e = SpiralStc::new(&world, flat, Pose::new(0.05, 0.05, 0.0), R, p);
        assert!(matches!(e, Err(Error::EmptyRegion { .. })));
        let tiny = SpiralStcParams {
            cell_size: Some(1e-5),
            ..p
        };
        let e = SpiralStc::new(&world, r, Pose::new(0.05, 0.05, 0.0), R, tiny);
        assert!(matches!(e, Err(Error::TooManyCells { .. })));
        let e = SpiralStc::new(&OpenSpace, r, Pose::new(0.05, 0.05, 0.0), R, p);
        assert!(e.is_ok());
        let bad = SpiralStcParams { speed: -1.0, ..p };
        assert!(bad.validate().is_err());
        assert!(SpiralStcParams::default().validate().is_ok());
        // A start boxed in: nothing to cover.
        let cage = Boxes::new(
            0.4,
            0.5,
            vec![rect(0.0, 0.08, 0.4, 0.09), rect(0.08, 0.0, 0.09, 0.09)],
        );
        let e = SpiralStc::new(&cage, cage.bounds, Pose::new(0.045, 0.045, 0.0), R, p);
        assert!(matches!(e, Err(Error::NothingToCover { .. })), "{e:?}");
    }

    use sweep_core::OpenSpace;
}
