//! Today's defaults, in one line: the paper's office, three vacuum robots, the one-step
//! Nash planner, the fixed-priority arbiter and the paper's random walk for `Clean`.
//! This is the only part of the mission that names concrete types of other crates.

use super::builder::{MakeCoverage, MissionBuilder, MoveFurniture};
use crate::error::Error;
use sweep_core::{CoverageStrategy, Geometry, Point2, Pose, Real, SectorId, Topology};
use sweep_coverage::{RandomWalk, RandomWalkParams};
use sweep_khepera::{Khepera, KheperaParams};
use sweep_planner::OneStepNash;
use sweep_world::World;

/// The speed of the default `Clean` (the random walk, in m/s): a vacuum's cruise speed.
pub const DEFAULT_CRUISE_SPEED: Real = 0.25;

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
    let c = world.sector(sector)?.centre;
    (0..400)
        .flat_map(|ring| (0..16).map(move |k| (ring, k)))
        .map(|(ring, k)| {
            let a = f64::from(k) * std::f64::consts::TAU / 16.0;
            let d = radius * 0.25 * f64::from(ring);
            Point2::new(c.x + d * a.cos(), c.y + d * a.sin())
        })
        .find(|&p| world.sector_at(p) == Some(sector) && world.disc_is_free(p, radius + 0.02))
        .map(|p| Pose::new(p.x, p.y, 0.0))
}

/// One free start pose per start sector of `world` ([`World::starts`]), as
/// [`free_start_near`] finds them.
///
/// # Errors
///
/// [`Error::NoFreeStart`] naming the first sector with no room for the robot.
pub fn paper_office_starts(world: &World, radius: Real) -> Result<Vec<Pose>, Error> {
    world
        .starts()
        .iter()
        .map(|&s| {
            free_start_near(world, s, radius).ok_or_else(|| Error::NoFreeStart {
                sector: world.name(s.into()).unwrap_or("?").to_owned(),
            })
        })
        .collect()
}

/// The furniture mover of sweep-world's [`World`] ([`World::set_furniture_shape`]).
#[must_use]
pub fn world_furniture_mover() -> MoveFurniture<World> {
    MoveFurniture {
        count: |w| w.furniture().len(),
        apply: |w, id, to| w.set_furniture_shape(id, to.clone()).map_err(Error::from),
    }
}

impl MissionBuilder<World, Khepera, OneStepNash> {
    /// Today's defaults in one line: the paper's office ([`World::paper_office`]), three
    /// vacuum robots ([`KheperaParams::vacuum`]) in its start sectors, the one-step Nash
    /// planner, the fixed-priority arbiter, and the paper's random walk at
    /// [`DEFAULT_CRUISE_SPEED`] for `Clean`.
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

    /// The defaults in `world`: one robot of `robot` in each start sector, the random
    /// walk at `cruise_speed` (in m/s), the one-step Nash planner.
    ///
    /// # Errors
    ///
    /// [`Error::NoFreeStart`] naming a start sector with no room for the robot.
    pub fn for_world(
        world: World,
        robot: KheperaParams,
        cruise_speed: Real,
    ) -> Result<Self, Error> {
        let starts = paper_office_starts(&world, robot.radius)?;
        let builder = MissionBuilder::new(world, OneStepNash::default(), move |spawn| {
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
