//! Today's defaults, in one line: the paper's office, three vacuum robots, the
//! time-aware one-step planner (the paper's one-step Nash planner one constructor away),
//! the fixed-priority arbiter and the paper's random walk for `Clean`.
//! This is the only part of the mission that names concrete types of other crates.

use super::builder::{MakeCoverage, MissionBuilder, MoveFurniture};
use crate::error::Error;
use crate::split::SplitSectors;
use sweep_core::{CoverageStrategy, Geometry, Point2, Pose, Real, SectorId, Topology};
use sweep_coverage::{RandomWalk, RandomWalkParams};
use sweep_khepera::{Khepera, KheperaParams};
use sweep_planner::{PlannerChoice, TimeAware, TimeCost};
use sweep_world::World;

/// The speed of the default `Clean` (the random walk, in m/s): a vacuum's cruise speed.
pub const DEFAULT_CRUISE_SPEED: Real = 0.25;

/// How many times the ideal sweep time (free area × (1 + c) ÷ (diameter × cruise
/// speed)) the paper's random walk takes to clean a sector of the office: 4.4, measured
/// (`office_sim --seed 1 --planner paper`: 9,582 s of cleaning for 2,196 s of ideal
/// sweeping; docs/experiments.md). The default time-aware planner expects it.
pub const RANDOM_WALK_CLEAN_FACTOR: Real = 4.4;

/// How many times the ideal sweep time the systematic lanes (sweep-coverage's `Lanes`)
/// take to clean a sector of the office: 1.6, measured (`office_sim --seed 1 --strategy
/// lanes --planner paper`: 3,500 s of cleaning for 2,196 s of ideal sweeping;
/// docs/experiments.md).
pub const LANES_CLEAN_FACTOR: Real = 1.6;

/// The default coverage factory: the paper's random walk at [`DEFAULT_CRUISE_SPEED`].
pub(super) fn random_walk_coverage() -> MakeCoverage {
    random_walk_at(DEFAULT_CRUISE_SPEED)
}

/// The paper's random walk at `speed` (in m/s) for every robot.
fn random_walk_at(speed: Real) -> MakeCoverage {
    Box::new(move |_| -> Box<dyn CoverageStrategy> {
        let params = RandomWalkParams {
            speed,
            ..RandomWalkParams::default()
        };
        match RandomWalk::new(params) {
            Ok(walk) => Box::new(walk),
            // a speed the walk refuses: its own default
            Err(_) => Box::new(RandomWalk::default()),
        }
    })
}

/// A free start pose for a robot of `radius` near the centre of `sector`: the first
/// point, on rings a quarter radius apart (16 directions each, up to 400 rings), that
/// lies in the sector with the body and 2 cm to spare free; heading 0. `None` when there
/// is none.
pub fn free_start_near<W>(world: &W, sector: SectorId, radius: Real) -> Option<Pose>
where
    W: Topology + Geometry + ?Sized,
{
    free_point_near(world, sector, radius, |_| true).map(|p| Pose::new(p.x, p.y, 0.0))
}

/// The search of [`free_start_near`]: the first point on the rings around the centre of
/// `sector` that lies in the sector with the body and 2 cm to spare free, and for which
/// `also` holds.
fn free_point_near<W>(
    world: &W,
    sector: SectorId,
    radius: Real,
    also: impl Fn(Point2) -> bool,
) -> Option<Point2>
where
    W: Topology + Geometry + ?Sized,
{
    let c = world.sector(sector)?.centre;
    (0..400)
        .flat_map(|ring| (0..16).map(move |k| (ring, k)))
        .map(|(ring, k)| {
            let a = f64::from(k) * std::f64::consts::TAU / 16.0;
            let d = radius * 0.25 * f64::from(ring);
            Point2::new(c.x + d * a.cos(), c.y + d * a.sin())
        })
        .find(|&p| {
            world.sector_at(p) == Some(sector) && world.disc_is_free(p, radius + 0.02) && also(p)
        })
}

/// One free start pose per entry of `sectors` (a sector may be named several times) for
/// robots of `radius`: each the first point near the sector's centre, as
/// [`free_start_near`] searches, that also keeps 2 cm clear of the robots placed before
/// it.
///
/// # Errors
///
/// [`Error::NoFreeStart`] naming the first sector with no room left for a robot.
///
/// # Complexity
///
/// O(robots × rings searched); the robots placed so far are looked up in a hash grid.
pub fn free_starts<W>(world: &W, sectors: &[SectorId], radius: Real) -> Result<Vec<Pose>, Error>
where
    W: Topology + Geometry + ?Sized,
{
    let spacing = 2.0 * radius + 0.02;
    let key = |p: Point2| {
        (
            (p.x / spacing).floor() as i64,
            (p.y / spacing).floor() as i64,
        )
    };
    let mut placed: std::collections::HashMap<(i64, i64), Vec<Point2>> =
        std::collections::HashMap::new();
    let mut poses = Vec::with_capacity(sectors.len());
    for &sector in sectors {
        let clear_of_others = |p: Point2| {
            let (kx, ky) = key(p);
            (-1..=1).all(|dx| {
                (-1..=1).all(|dy| {
                    placed
                        .get(&(kx + dx, ky + dy))
                        .is_none_or(|v| v.iter().all(|q| (p - q).norm() >= spacing))
                })
            })
        };
        let Some(p) = free_point_near(world, sector, radius, clear_of_others) else {
            return Err(Error::NoFreeStart {
                sector: world.name(sector.into()).unwrap_or("?").to_owned(),
            });
        };
        placed.entry(key(p)).or_default().push(p);
        poses.push(Pose::new(p.x, p.y, 0.0));
    }
    Ok(poses)
}

/// One free start pose per start sector of `world` ([`World::starts`]), as
/// [`free_starts`] finds them.
///
/// # Errors
///
/// [`Error::NoFreeStart`] naming the first sector with no room for the robot.
pub fn paper_office_starts(world: &World, radius: Real) -> Result<Vec<Pose>, Error> {
    free_starts(world, world.starts(), radius)
}

/// The furniture mover of sweep-world's [`World`] ([`World::set_furniture_shape`]).
#[must_use]
pub fn world_furniture_mover() -> MoveFurniture<World> {
    MoveFurniture {
        count: |w| w.furniture().len(),
        apply: |w, id, to| w.set_furniture_shape(id, to.clone()).map_err(Error::from),
    }
}

/// The furniture mover of sweep-world's [`World`] with its big sectors split
/// ([`SplitSectors`]): the furniture of the world inside.
#[must_use]
pub fn split_furniture_mover() -> MoveFurniture<SplitSectors<World>> {
    MoveFurniture {
        count: |w| w.inner().furniture().len(),
        apply: |w, id, to| {
            w.edit_inner(|inner| inner.set_furniture_shape(id, to.clone()))
                .map_err(Error::from)
        },
    }
}

impl MissionBuilder<World, Khepera, PlannerChoice> {
    /// Today's defaults in one line: the paper's office ([`World::paper_office`]), three
    /// vacuum robots ([`KheperaParams::vacuum`]) in its start sectors, the time-aware
    /// one-step planner (for the robot's diameter and cruise speed, expecting
    /// [`RANDOM_WALK_CLEAN_FACTOR`]; `.planner(PlannerChoice::paper())` runs the paper's), the fixed-priority
    /// arbiter, and the paper's random walk at [`DEFAULT_CRUISE_SPEED`] for `Clean`.
    ///
    /// # Errors
    ///
    /// [`Error::NoFreeStart`] (not for the embedded office).
    pub fn paper_office() -> Result<Self, Error> {
        Self::for_world(
            World::paper_office(),
            KheperaParams::vacuum(),
            DEFAULT_CRUISE_SPEED,
        )
    }

    /// The defaults in `world` (e.g. one from [`sweep_world::OfficeGenerator`]): one robot
    /// of `robot` in each start sector ([`World::starts`]), the random walk at
    /// `cruise_speed` (in m/s), the time-aware planner for the robot's diameter and that
    /// speed, expecting [`RANDOM_WALK_CLEAN_FACTOR`].
    ///
    /// # Errors
    ///
    /// [`Error::NoFreeStart`] naming a start sector with no room for the robot;
    /// [`Error::Planner`] for a radius or speed the planner's time cost refuses.
    pub fn for_world(
        world: World,
        robot: KheperaParams,
        cruise_speed: Real,
    ) -> Result<Self, Error> {
        let starts = paper_office_starts(&world, robot.radius)?;
        let planner = TimeCost::new(2.0 * robot.radius, cruise_speed, cruise_speed)
            .map(|cost| {
                PlannerChoice::from(TimeAware::new(TimeCost {
                    clean_factor: RANDOM_WALK_CLEAN_FACTOR,
                    ..cost
                }))
            })
            .map_err(|e| Error::Planner {
                planner: "time-aware one-step".to_owned(),
                source: std::sync::Arc::new(e),
            })?;
        let builder = MissionBuilder::new(world, planner, move |spawn| {
            Khepera::with_rng(
                robot.clone(),
                spawn.pose,
                crate::sim::robot_rng(spawn.seed, spawn.index),
            )
            .map_err(Into::into)
        })
        .starts(starts)
        .furniture_mover(world_furniture_mover());
        let mut config = builder.config.clone();
        config.cleaning_speed = Some(cruise_speed);
        Ok(MissionBuilder {
            make_coverage: random_walk_at(cruise_speed),
            config,
            ..builder
        })
    }
}
