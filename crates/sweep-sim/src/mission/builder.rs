//! Building a [`Mission`]: the world, the robots, the planner, the executors, the
//! coverage strategies, events and the configuration — each replaceable on its own.

use super::config::{IDLE_REPLAN_EVERY, ROBOTS_PER_ROUND_STEP};
use super::report::RobotReport;
use super::{Clock, Log, Member, Mission, MissionConfig, MissionEvent, Physics};
use crate::error::Error;
use crate::grid::Grid;
use crate::localisation::Localisation;
use crate::scene::{Body, WorldCache};
use core::cell::RefCell;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;
use sweep_behaviour::{Executor, ExecutorParams};
use sweep_core::{
    Arbiter, CoverageStrategy, DoorObservation, DoorState, FurnitureId, Geometry, MissionState,
    Planner, Pose, Real, Robot, RobotNode, SectorId, Topology,
};
use sweep_coverage::CoverageGrid;
use sweep_planner::DoorTruth;
use sweep_world::FurnitureShape;

/// What a robot factory is told about the robot it makes.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Spawn {
    /// The robot's index in the team (the index of its start pose).
    pub index: usize,
    /// Where it starts.
    pub pose: Pose,
    /// The mission's seed ([`MissionConfig::seed`]), to seed the robot's own noise.
    pub seed: u64,
}

/// The error a robot factory may return.
pub type RobotFactoryError = Box<dyn std::error::Error + Send + Sync>;

/// Makes each robot of the team.
pub type MakeRobot<R> = Box<dyn FnMut(Spawn) -> Result<R, RobotFactoryError>>;

/// Makes the coverage strategy robot `i` runs for `Clean(S)`.
pub type MakeCoverage = Box<dyn FnMut(usize) -> Box<dyn CoverageStrategy>>;

/// Makes robot `i`'s executor from its parameters and its coverage strategy: the
/// behaviours, their priorities and the arbiter. The default is [`Executor::new`] (the
/// six behaviours under the fixed-priority arbiter).
pub type MakeExecutor = Box<
    dyn FnMut(
        usize,
        ExecutorParams,
        Box<dyn CoverageStrategy>,
    ) -> Result<Executor, sweep_behaviour::Error>,
>;

/// How a world's furniture moves (for [`MissionEvent::FurnitureMoves`]): how many
/// pieces it has, and how one is moved to a new outline on the floor.
#[derive(Debug)]
pub struct MoveFurniture<W> {
    /// The number of pieces (furniture ids are `0..count`).
    pub count: fn(&W) -> usize,
    /// Moves a piece; an error leaves the floor unchanged.
    pub apply: fn(&mut W, FurnitureId, &FurnitureShape) -> Result<(), Error>,
}

impl<W> Clone for MoveFurniture<W> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<W> Copy for MoveFurniture<W> {}

/// Builds a [`Mission`]. [`MissionBuilder::paper_office`] gives today's defaults in one
/// line; every part can then be replaced on its own ([`MissionBuilder::world`],
/// [`MissionBuilder::robots`], [`MissionBuilder::planner`], [`MissionBuilder::executor`],
/// [`MissionBuilder::arbiter`], [`MissionBuilder::coverage`]).
pub struct MissionBuilder<W, R, P> {
    pub(super) world: W,
    pub(super) planner: P,
    pub(super) starts: Vec<Pose>,
    pub(super) make_robot: MakeRobot<R>,
    pub(super) make_coverage: MakeCoverage,
    pub(super) make_executor: MakeExecutor,
    pub(super) events: Vec<MissionEvent>,
    pub(super) config: MissionConfig,
    pub(super) move_furniture: Option<MoveFurniture<W>>,
}

impl<W, R, P> core::fmt::Debug for MissionBuilder<W, R, P> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("MissionBuilder")
            .field("starts", &self.starts)
            .field("events", &self.events)
            .field("config", &self.config)
            .finish_non_exhaustive()
    }
}

impl<W, R, P> MissionBuilder<W, R, P>
where
    W: Topology + Geometry + DoorObservation + Clone,
    R: Robot,
    P: Planner,
{
    /// A mission in `world` planned by `planner`, with robots from `make_robot` (called
    /// once per start pose), no robots yet ([`MissionBuilder::starts`]), the paper's
    /// random walk at [`super::DEFAULT_CRUISE_SPEED`] for `Clean`, the default executor
    /// and [`MissionConfig::default`].
    pub fn new(
        world: W,
        planner: P,
        make_robot: impl FnMut(Spawn) -> Result<R, RobotFactoryError> + 'static,
    ) -> Self {
        Self {
            world,
            planner,
            starts: Vec::new(),
            make_robot: Box::new(make_robot),
            make_coverage: super::defaults::random_walk_coverage(),
            make_executor: Box::new(|_, params, coverage| Executor::new(params, coverage)),
            events: Vec::new(),
            config: MissionConfig::default(),
            move_furniture: None,
        }
    }

    /// One robot per start pose (world frame), replacing any given before.
    #[must_use]
    pub fn starts(mut self, starts: Vec<Pose>) -> Self {
        self.starts = starts;
        self
    }

    /// Another world (the start poses are kept; the furniture mover is dropped).
    pub fn world<V>(self, world: V) -> MissionBuilder<V, R, P>
    where
        V: Topology + Geometry + DoorObservation + Clone,
    {
        MissionBuilder {
            world,
            planner: self.planner,
            starts: self.starts,
            make_robot: self.make_robot,
            make_coverage: self.make_coverage,
            make_executor: self.make_executor,
            events: self.events,
            config: self.config,
            move_furniture: None,
        }
    }

    /// Other robots, from `make_robot` (called once per start pose).
    pub fn robots<S>(
        self,
        make_robot: impl FnMut(Spawn) -> Result<S, RobotFactoryError> + 'static,
    ) -> MissionBuilder<W, S, P>
    where
        S: Robot,
    {
        MissionBuilder {
            world: self.world,
            planner: self.planner,
            starts: self.starts,
            make_robot: Box::new(make_robot),
            make_coverage: self.make_coverage,
            make_executor: self.make_executor,
            events: self.events,
            config: self.config,
            move_furniture: self.move_furniture,
        }
    }

    /// Another planner.
    pub fn planner<Q>(self, planner: Q) -> MissionBuilder<W, R, Q>
    where
        Q: Planner,
    {
        MissionBuilder {
            world: self.world,
            planner,
            starts: self.starts,
            make_robot: self.make_robot,
            make_coverage: self.make_coverage,
            make_executor: self.make_executor,
            events: self.events,
            config: self.config,
            move_furniture: self.move_furniture,
        }
    }

    /// The coverage strategy robot `i` runs for `Clean`.
    #[must_use]
    pub fn coverage(
        mut self,
        make_coverage: impl FnMut(usize) -> Box<dyn CoverageStrategy> + 'static,
    ) -> Self {
        self.make_coverage = Box::new(make_coverage);
        self
    }

    /// How each robot's executor is made (its behaviours, their priorities, its arbiter).
    #[must_use]
    pub fn executor(
        mut self,
        make_executor: impl FnMut(
            usize,
            ExecutorParams,
            Box<dyn CoverageStrategy>,
        ) -> Result<Executor, sweep_behaviour::Error>
        + 'static,
    ) -> Self {
        self.make_executor = Box::new(make_executor);
        self
    }

    /// Each robot's executor as before, under the arbiter `make_arbiter(i)`.
    #[must_use]
    pub fn arbiter(
        mut self,
        mut make_arbiter: impl FnMut(usize) -> Box<dyn Arbiter> + 'static,
    ) -> Self {
        let mut inner = self.make_executor;
        self.make_executor = Box::new(move |i, params, coverage| {
            let mut executor = inner(i, params, coverage)?;
            executor.set_arbiter(make_arbiter(i));
            Ok(executor)
        });
        self
    }

    /// Schedules `event`.
    #[must_use]
    pub fn event(mut self, event: MissionEvent) -> Self {
        self.events.push(event);
        self
    }

    /// Schedules `events` (after any given before).
    #[must_use]
    pub fn events(mut self, events: impl IntoIterator<Item = MissionEvent>) -> Self {
        self.events.extend(events);
        self
    }

    /// The configuration.
    #[must_use]
    pub fn config(mut self, config: MissionConfig) -> Self {
        self.config = config;
        self
    }

    /// The seed of everything random ([`MissionConfig::seed`]).
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.config.seed = seed;
        self
    }

    /// How [`MissionEvent::FurnitureMoves`] changes the floor (sweep-world's `World` has
    /// one by default; other worlds refuse furniture moves without one).
    #[must_use]
    pub fn furniture_mover(mut self, mover: MoveFurniture<W>) -> Self {
        self.move_furniture = Some(mover);
        self
    }

    /// Builds the mission: the floor and the map, the team on its start poses, the
    /// coverage grid, and a first set of proximity readings.
    ///
    /// # Errors
    ///
    /// [`Error::Core`] for bad numbers in the configuration; [`Error::Robot`] when the
    /// robot factory fails; [`Error::RobotInObstacle`] / [`Error::RobotsOverlap`] for
    /// start poses that are not free or not in a sector; [`Error::NoSuchTarget`] for an
    /// event naming a door or furniture the world does not have; [`Error::Behaviour`] for
    /// bad executor parameters.
    pub fn build(mut self) -> Result<Mission<W, R, P>, Error> {
        let config = self.config.clone();
        config.validate()?;
        let world = &self.world;
        // The floor: doors as they really are.
        let doors_open: Vec<bool> = if let Some(open) = &config.doors_open {
            (0..world.door_count())
                .map(|d| open.get(d).copied().unwrap_or(false))
                .collect()
        } else {
            let truth = DoorTruth::sample(world, config.seed);
            world.door_ids().map(|d| truth.is_open(d)).collect()
        };
        let mut floor = world.clone();
        let mut map = world.clone();
        for d in world.door_ids() {
            let state = if doors_open[d.index()] {
                DoorState::Open
            } else {
                DoorState::Closed
            };
            floor.observe_door(d, state);
            map.observe_door(d, DoorState::Unknown);
        }
        for e in &self.events {
            check_event(&floor, self.move_furniture, e)?;
        }
        let mut pending = std::mem::take(&mut self.events);
        pending.sort_by(|a, b| a.at().total_cmp(&b.at()));
        pending.reverse(); // pop from the back in time order
        let (members, bodies) = self.team(&floor, &map, &config)?;
        let max_radius = bodies.iter().map(|b| b.radius).fold(0.0, Real::max);
        let mut grid = Grid::new(floor.bounds(), (4.0 * max_radius).max(0.3));
        for (i, b) in bodies.iter().enumerate() {
            grid.insert(i, b.centre);
        }
        let caches: Vec<RefCell<WorldCache>> = (0..members.len())
            .map(|_| RefCell::new(WorldCache::default()))
            .collect();
        let width = 2.0 * members.first().map_or(0.17, |m| m.robot.radius());
        // Every cell of a sector can be swept: furniture may move during the run, so what
        // is floor is decided at the end, from where the furniture stands then.
        let coverage = CoverageGrid::new(floor.bounds(), config.coverage_cell, width, |p| {
            map.sector_at(p).is_some()
        })?;
        let start_sectors: Vec<SectorId> = members
            .iter()
            .filter_map(|m| m.node.node.sector())
            .collect();
        let goals: Vec<SectorId> = if map.goals().is_empty() {
            map.sector_ids().collect()
        } else {
            map.goals().to_vec()
        };
        let state = MissionState::new(
            map.sector_count(),
            &goals,
            &start_sectors,
            config.starts_cleaned,
        );
        let dt = config.dt;
        let clock = Clock {
            step: 0,
            steps: (config.max_seconds / dt).ceil().max(0.0) as u64,
            frame_steps: if config.frame_every > 0.0 {
                ((config.frame_every / dt).round() as u64).max(1)
            } else {
                0
            },
            idle_replan_steps: ((IDLE_REPLAN_EVERY / dt).round() as u64).max(1),
            round_steps: config
                .round_every_steps
                .unwrap_or(members.len().div_ceil(ROBOTS_PER_ROUND_STEP) as u64)
                .max(1),
            last_round: None,
            time: 0.0,
            finished: false,
        };
        let door_retries_left = config.door_retries;
        let room_retries_left = config.room_retries;
        let mut mission = Mission {
            cleaned_by: vec![None; map.sector_count()],
            floor,
            map,
            planner: self.planner,
            members,
            physics: Physics {
                bodies,
                grid,
                caches,
                max_radius,
            },
            coverage,
            state,
            log: Log::default(),
            doors_open,
            pending,
            config,
            clock,
            need_plan: true,
            given_up_doors: Vec::new(),
            given_up_links: Vec::new(),
            door_retries_left,
            given_up_rooms: Vec::new(),
            room_retries_left,
            width,
            move_furniture: self.move_furniture,
        };
        mission.sense_all();
        Ok(mission)
    }

    /// The team on its start poses, and their bodies.
    fn team(
        &mut self,
        floor: &W,
        map: &W,
        config: &MissionConfig,
    ) -> Result<(Vec<Member<R>>, Vec<Body>), Error> {
        let mut members = Vec::with_capacity(self.starts.len());
        let mut bodies: Vec<Body> = Vec::with_capacity(self.starts.len());
        for (i, &pose) in self.starts.iter().enumerate() {
            let robot = (self.make_robot)(Spawn {
                index: i,
                pose,
                seed: config.seed,
            })
            .map_err(|e| Error::Robot {
                robot: i,
                source: Arc::from(e),
            })?;
            let (c, r) = (pose.position(), robot.radius());
            if !floor.disc_is_free(c, r) {
                return Err(Error::RobotInObstacle {
                    robot: i,
                    x: c.x,
                    y: c.y,
                });
            }
            if let Some(other) = bodies
                .iter()
                .position(|b| (b.centre - c).norm() < b.radius + r)
            {
                return Err(Error::RobotsOverlap { robot: i, other });
            }
            let sector = map.sector_at(c).ok_or(Error::RobotInObstacle {
                robot: i,
                x: c.x,
                y: c.y,
            })?;
            bodies.push(Body {
                centre: c,
                radius: r,
                reflectivity: robot.reflectivity(),
            });
            let localisation = Localisation::new(
                config.localisation,
                pose,
                robot.odometry(),
                config.seed ^ (0x10ca_u64 << 32) ^ i as u64,
            )?;
            let params = match &config.executor {
                Some(p) => p.clone(),
                None => ExecutorParams {
                    coverage_target: config.clean_target,
                    wait_for_planned_work: config.clean_waits_for_plan,
                    cleaning_speed: config.cleaning_speed,
                    ..ExecutorParams::new(robot.radius(), robot.max_wheel_speed())?
                },
            };
            let coverage = (self.make_coverage)(i);
            let executor = (self.make_executor)(i, params, coverage)?;
            let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
            rng.set_stream(0x00be_4a71 + i as u64);
            members.push(Member {
                robot,
                localisation,
                executor,
                rng,
                node: RobotNode::in_sector(sector),
                task: None,
                broken: false,
                failures_in_row: 0,
                failures_since_success: 0,
                swept_at_start: 0,
                yielding: None,
                report: RobotReport::NEW,
            });
        }
        Ok((members, bodies))
    }
}

impl<W, R, P> Mission<W, R, P>
where
    W: Topology + Geometry + DoorObservation + Clone,
    R: Robot,
    P: Planner,
{
    /// Every robot senses once (before the first step).
    fn sense_all(&mut self) {
        for (i, m) in self.members.iter_mut().enumerate() {
            m.robot.sense(&self.physics.scene(&self.floor, i));
        }
    }
}

/// Checks that `event` names a door or piece of furniture the floor has.
pub(super) fn check_event<W: Topology + Geometry>(
    floor: &W,
    mover: Option<MoveFurniture<W>>,
    event: &MissionEvent,
) -> Result<(), Error> {
    match event {
        MissionEvent::DoorCloses { door, .. } => {
            if floor.door(*door).is_none() {
                return Err(Error::NoSuchTarget {
                    kind: "door",
                    index: door.index(),
                });
            }
        }
        MissionEvent::FurnitureMoves { furniture, .. } => {
            let Some(mover) = mover else {
                return Err(Error::NoSuchTarget {
                    kind: "furniture mover",
                    index: furniture.index(),
                });
            };
            if furniture.index() >= (mover.count)(floor) {
                return Err(Error::NoSuchTarget {
                    kind: "furniture",
                    index: furniture.index(),
                });
            }
        }
        MissionEvent::RobotBreaksDown { .. } => {}
    }
    Ok(())
}
