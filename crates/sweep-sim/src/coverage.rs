//! Coverage runs: one robot covering a world with a [`CoverageStrategy`], measured on a
//! [`CoverageGrid`] — the harness of the paper's Table 2 experiment (§5.2).
//!
//! [`run_coverage`] steps a [`Khepera`] in a sweep-world `World` (and [`run_coverage_with`]
//! any [`Robot`] in any [`Geometry`]) against the world with a fixed step (through the
//! same per-robot surface cache as [`Simulation`](crate::Simulation)), hands the
//! strategy the readings, odometry and bump flag each tick, sweeps the true footprint on
//! the grid and records the covered area over time, the path, the contacts (split into
//! furniture the sensors can see and dark furniture they cannot) and the longest stall.
//! [`CoverageController`] adapts any strategy to a simulation [`Controller`].

use crate::controller::{Command, Controller, Percept};
use crate::error::Error;
use crate::grid::Grid;
use crate::scene::{Scene, WorldCache};
use core::cell::RefCell;
use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use sweep_core::error::{require_finite, require_positive};
use sweep_core::{
    ContactEvent, CoveragePercept, CoverageStrategy, Geometry, Point2, Pose, Real, Robot, Surface,
};
use sweep_coverage::{CoverageGrid, CoverageMetrics};
use sweep_khepera::{Khepera, KheperaParams};
use sweep_world::World;

/// Furniture at or below this reflectivity is "dark": the IR sensors see it only within
/// about 10 mm, so touching it is not a strategy's fault.
pub const DARK_REFLECTIVITY: Real = 0.2;

/// How a coverage run is set up.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoverageRunConfig {
    /// The step (in seconds). Default 0.01.
    pub dt: Real,
    /// How long the run lasts (in seconds). Default 60, as the paper's Table 2.
    pub seconds: Real,
    /// The coverage grid's cell (in meters). Default 0.005.
    pub cell: Real,
    /// The cleaning width (in meters); `None` = the robot's body diameter.
    pub width: Option<Real>,
    /// The speed the efficiency η is measured against (in m/s): no robot sweeps more
    /// than width × this per second. Default 0.08, the strategies' speed.
    pub reference_speed: Real,
    /// The covered area is sampled every this many seconds. Default 1.
    pub sample_every: Real,
    /// The true pose is recorded every this many steps (0 = never). Default 10.
    pub path_every: u64,
    /// The seed of the robot's noise (the strategy draws from its own stream derived
    /// from it). Default 0.
    pub seed: u64,
}

impl Default for CoverageRunConfig {
    fn default() -> Self {
        Self {
            dt: 0.01,
            seconds: 60.0,
            cell: 0.005,
            width: None,
            reference_speed: 0.08,
            sample_every: 1.0,
            path_every: 10,
            seed: 0,
        }
    }
}

/// The covered area at one moment of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoverageSample {
    /// Time since the start (in seconds).
    pub time: Real,
    /// Free area swept so far (in square meters).
    pub covered_area: Real,
}

/// What one coverage run measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoverageRun {
    /// The strategy's name.
    pub strategy: String,
    /// The figures at the end (covered area, coverage, ρ, η, path length).
    pub metrics: CoverageMetrics,
    /// Covered area over time, every `sample_every` seconds from 0 to the end.
    pub series: Vec<CoverageSample>,
    /// The true pose every `path_every` steps, from the start.
    pub path: Vec<Pose>,
    /// Steps with a contact against a wall or against furniture the sensors can see.
    pub visible_contacts: usize,
    /// Steps with a contact against dark furniture only (reflectivity ≤
    /// [`DARK_REFLECTIVITY`]).
    pub dark_contacts: usize,
    /// The longest time without new area while less than 95 % was covered (in seconds).
    pub longest_stall: Real,
    /// The grid, with how many times each cell was passed over.
    pub grid: CoverageGrid,
}

/// Whether a cell centre is floor: inside the world's bounds and outside all furniture.
pub fn floor_of(world: &World) -> impl Fn(Point2) -> bool + '_ {
    move |p| !world.furniture().iter().any(|f| f.shape.contains(p))
}

/// Runs `strategy` on a [`Khepera`] of `robot` parameters from `start` in `world`.
///
/// The robot's noise comes from `ChaCha8Rng::seed_from_u64(config.seed)`, the strategy's
/// randomness from a second stream of that seed, so a run is reproducible bit for bit.
///
/// # Errors
///
/// [`Error::Core`] for a non-finite or non-positive step, duration or sampling period;
/// [`Error::Khepera`] for bad robot parameters; [`Error::RobotInObstacle`] when the body
/// at `start` touches the world; [`Error::Coverage`] for a bad grid.
///
/// # Examples
///
/// ```
/// use sweep_core::Pose;
/// use sweep_coverage::RandomWalk;
/// use sweep_khepera::KheperaParams;
/// use sweep_sim::coverage::{CoverageRunConfig, run_coverage};
///
/// let world = sweep_sim::arena(0.4, 0.5, Vec::new()).unwrap();
/// let config = CoverageRunConfig { seconds: 5.0, seed: 1, ..Default::default() };
/// let start = Pose::new(0.2, 0.25, 0.3);
/// let run = run_coverage(&world, KheperaParams::khepera_ii(), start, &mut RandomWalk::default(), &config).unwrap();
/// assert!(run.metrics.covered_area > 0.002); // at least 20 cm² in 5 s
/// assert_eq!(run.series.len(), 6); // 0, 1, …, 5 s
/// ```
pub fn run_coverage(
    world: &World,
    robot: KheperaParams,
    start: Pose,
    strategy: &mut dyn CoverageStrategy,
    config: &CoverageRunConfig,
) -> Result<CoverageRun, Error> {
    check_config(config)?;
    let khepera = Khepera::with_rng(robot, start, ChaCha8Rng::seed_from_u64(config.seed))?;
    let dark = |c: &ContactEvent| match c.surface {
        Surface::Furniture(id) => world
            .furniture()
            .get(id.index())
            .is_some_and(|f| f.reflectivity <= DARK_REFLECTIVITY),
        _ => false,
    };
    cover(world, floor_of(world), khepera, strategy, config, dark)
}

/// A coverage run in any world with any robot: `robot` starts where it stands and
/// covers `world` with `strategy` for `config.seconds`. Floor is every cell that is not
/// [`Geometry::occupied`]; a contact is with dark furniture when a ray from the robot's
/// centre to the contact point meets a surface of reflectivity at most
/// [`DARK_REFLECTIVITY`]. [`run_coverage`] is this for sweep-world's `World` and the
/// Khepera model.
///
/// # Errors
///
/// As [`run_coverage`].
pub fn run_coverage_with<G, R>(
    world: &G,
    robot: R,
    strategy: &mut dyn CoverageStrategy,
    config: &CoverageRunConfig,
) -> Result<CoverageRun, Error>
where
    G: Geometry + ?Sized,
    R: Robot,
{
    check_config(config)?;
    let dark = |c: &ContactEvent| {
        let from = c.point + c.normal * PROBE_BACK;
        world
            .cast_ray(from, c.point - from, 2.0 * PROBE_BACK)
            .is_some_and(|h| h.reflectivity <= DARK_REFLECTIVITY)
    };
    cover(world, |p| !world.occupied(p), robot, strategy, config, dark)
}

/// How far back from a contact point its reflectivity probe starts (in meters).
const PROBE_BACK: Real = 0.01;

fn check_config(config: &CoverageRunConfig) -> Result<(), Error> {
    require_positive("time step", config.dt)?;
    require_finite("duration", config.seconds)?;
    require_positive("sampling period", config.sample_every)?;
    require_positive("reference speed", config.reference_speed)?;
    if config.seconds < 0.0 {
        return Err(sweep_core::Error::NonPositive {
            what: "duration",
            value: config.seconds,
        }
        .into());
    }
    Ok(())
}

/// The run itself, for any world, floor test, robot and dark-contact test.
fn cover<G, R>(
    world: &G,
    floor: impl Fn(Point2) -> bool,
    mut robot: R,
    strategy: &mut dyn CoverageStrategy,
    config: &CoverageRunConfig,
    dark: impl Fn(&ContactEvent) -> bool,
) -> Result<CoverageRun, Error>
where
    G: Geometry + ?Sized,
    R: Robot,
{
    let start = robot.pose();
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    rng.set_stream(1);
    let (centre, radius) = (start.position(), robot.radius());
    if !world.disc_is_free(centre, radius) {
        return Err(Error::RobotInObstacle {
            robot: 0,
            x: centre.x,
            y: centre.y,
        });
    }
    let width = config.width.unwrap_or(2.0 * radius);
    let mut grid = CoverageGrid::new(world.bounds(), config.cell, width, floor)?;
    let cache = RefCell::new(WorldCache::default());
    let cells = Grid::new(world.bounds(), 1.0);
    let scene = Scene {
        world,
        cache: &cache,
        grid: &cells,
        bodies: &[],
        max_radius: radius,
        me: 0,
    };
    strategy.reset();
    robot.sense(&scene);
    let steps = (config.seconds / config.dt).round() as u64;
    let sample_steps = ((config.sample_every / config.dt).round() as u64).max(1);
    let mut series = vec![CoverageSample {
        time: 0.0,
        covered_area: 0.0,
    }];
    let mut path = vec![start];
    let (mut visible_contacts, mut dark_contacts) = (0, 0);
    let (mut last_new, mut longest_stall, mut covered_before) = (0u64, 0.0f64, 0.0);
    let mut bumped = false;
    for k in 0..steps {
        let percept = CoveragePercept {
            proximity: robot.proximity(),
            layout: robot.sensor_layout(),
            odometry: robot.odometry(),
            bumped,
            time: k as Real * config.dt,
            dt: config.dt,
        };
        let v = strategy.command(&percept, &mut rng);
        robot.set_velocity(v)?;
        let before = robot.pose().position();
        robot.advance(config.dt, &scene)?;
        let after = robot.pose().position();
        grid.sweep(before, after);
        let contacts = robot.contacts();
        bumped = !contacts.is_empty();
        if bumped {
            let dark = contacts.iter().all(&dark);
            if dark {
                dark_contacts += 1;
            } else {
                visible_contacts += 1;
            }
        }
        let step = k + 1;
        let covered = grid.covered_area();
        if covered > covered_before {
            covered_before = covered;
            last_new = step;
        } else if grid.coverage() < 0.95 {
            longest_stall = longest_stall.max((step - last_new) as Real * config.dt);
        }
        if step % sample_steps == 0 {
            series.push(CoverageSample {
                time: step as Real * config.dt,
                covered_area: covered,
            });
        }
        if config.path_every > 0 && step % config.path_every == 0 {
            path.push(robot.pose());
        }
    }
    Ok(CoverageRun {
        strategy: strategy.name().to_owned(),
        metrics: grid.metrics(config.reference_speed, config.seconds),
        series,
        path,
        visible_contacts,
        dark_contacts,
        longest_stall,
        grid,
    })
}

/// Drives a simulated robot with a [`CoverageStrategy`]: the adapter from the coverage
/// trait to the simulation's [`Controller`].
#[derive(Debug, Clone, Default)]
pub struct CoverageController<S> {
    strategy: S,
}

impl<S: CoverageStrategy> CoverageController<S> {
    /// Wraps `strategy` (reset first, so a run starts afresh).
    pub fn new(mut strategy: S) -> Self {
        strategy.reset();
        Self { strategy }
    }

    /// The strategy inside.
    pub fn strategy(&self) -> &S {
        &self.strategy
    }
}

impl<S: CoverageStrategy> Controller for CoverageController<S> {
    fn command(&mut self, percept: &Percept<'_>, rng: &mut dyn RngCore) -> Command {
        let p = CoveragePercept {
            proximity: percept.proximity,
            layout: percept.layout,
            odometry: percept.odometry,
            bumped: !percept.contacts.is_empty(),
            time: percept.time,
            dt: percept.dt,
        };
        Command::Velocity(self.strategy.command(&p, rng))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sweep_coverage::{HybridSpiral, RandomWalk};

    fn arena() -> World {
        crate::arena(0.4, 0.5, Vec::new()).unwrap()
    }

    /// The defaults for `seconds` seconds on `seed`.
    fn config(seconds: Real, seed: u64) -> CoverageRunConfig {
        CoverageRunConfig {
            seconds,
            seed,
            ..Default::default()
        }
    }

    /// A Khepera II's run in [`arena`] from `start` with `strategy`.
    fn run_in_arena(
        start: Pose,
        strategy: &mut dyn CoverageStrategy,
        config: &CoverageRunConfig,
    ) -> Result<CoverageRun, Error> {
        run_coverage(
            &arena(),
            KheperaParams::khepera_ii(),
            start,
            strategy,
            config,
        )
    }

    #[test]
    fn the_generic_run_is_the_world_run_for_a_khepera() {
        let config = config(10.0, 9);
        let start = Pose::new(0.2, 0.2, 0.5);
        let world = arena();
        let a = run_in_arena(start, &mut RandomWalk::default(), &config).unwrap();
        let params = KheperaParams::khepera_ii();
        let khepera = Khepera::with_rng(params, start, ChaCha8Rng::seed_from_u64(9)).unwrap();
        let b = run_coverage_with(&world, khepera, &mut RandomWalk::default(), &config).unwrap();
        assert_eq!(a, b);
        // any robot: the core's test double, which has no sensors
        let ghost = sweep_core::robot::GhostRobot::new(start, 0.035, 0.05, 0.1).unwrap();
        let c = run_coverage_with(&world, ghost, &mut RandomWalk::default(), &config).unwrap();
        assert!(c.metrics.covered_area > 0.0);
    }

    #[test]
    fn same_seed_same_run_and_other_seed_other_run() {
        let config = config(10.0, 3);
        let start = Pose::new(0.2, 0.2, 0.0);
        let a = run_in_arena(start, &mut RandomWalk::default(), &config).unwrap();
        let b = run_in_arena(start, &mut RandomWalk::default(), &config).unwrap();
        assert_eq!(a, b);
        let other = CoverageRunConfig { seed: 4, ..config };
        let c = run_in_arena(start, &mut RandomWalk::default(), &other).unwrap();
        assert_ne!(a.path, c.path);
    }

    #[test]
    fn the_series_never_falls_and_ends_at_the_covered_area() {
        let start = Pose::new(0.2, 0.25, 1.0);
        let run = run_in_arena(start, &mut HybridSpiral::default(), &config(20.0, 5)).unwrap();
        assert_eq!(run.series.len(), 21);
        assert!(
            run.series
                .windows(2)
                .all(|w| w[1].covered_area >= w[0].covered_area)
        );
        assert_eq!(
            run.series.last().unwrap().covered_area,
            run.metrics.covered_area
        );
        assert_eq!(run.path.len(), 201);
        assert_eq!(run.strategy, HybridSpiral::default().name());
    }

    #[test]
    fn bad_setups_are_errors() {
        let mut walk = RandomWalk::default();
        let inside_wall = Pose::new(0.01, 0.25, 0.0);
        assert!(matches!(
            run_in_arena(inside_wall, &mut walk, &CoverageRunConfig::default()),
            Err(Error::RobotInObstacle { .. })
        ));
        for config in crate::spoiled::<CoverageRunConfig>(&[
            |c| c.dt = 0.0,
            |c| c.seconds = Real::NAN,
            |c| c.seconds = -1.0,
            |c| c.cell = 0.0,
            |c| c.sample_every = 0.0,
        ]) {
            let start = Pose::new(0.2, 0.25, 0.0);
            assert!(
                run_in_arena(start, &mut walk, &config).is_err(),
                "{config:?}"
            );
        }
    }
}
