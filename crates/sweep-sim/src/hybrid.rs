//! The whole hybrid system of the paper (§2, fig. 1) end to end: the game-theoretic
//! planner chooses operators, each robot's behaviour-based executor carries its operator
//! out on a simulated robot with IR sensors, the coverage grid measures what was
//! cleaned, and the planner replans whenever a robot finishes or fails its operator.
//!
//! Two worlds take part: the *map* — the planner's topology, where doors start unknown
//! and become open or closed as robots find them so — and the *floor*, the physical
//! world the robots move in, where every door is open or closed from the start (sampled
//! from its probability of being open, or given) and furniture sits that the planner does
//! not know. Mid-run [`MissionEvent`]s close doors, move furniture and break robots.

use crate::animation::AnimationFrame;
use crate::error::Error;
use crate::grid::Grid;
use crate::localisation::{Localisation, LocalisationParams};
use crate::scene::{Body, Scene, WorldCache};
use core::cell::RefCell;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use sweep_behaviour::{Executor, ExecutorParams, Failure, Observation, Status, resolve_goal};
use sweep_core::error::require_positive;
use sweep_core::{
    CoverageStrategy, DoorId, DoorObservation, DoorState, FurnitureId, Geometry, MissionState,
    NodeId, Operator, Planner, Point2, Pose, Real, Robot, RobotNode, SectorId, Topology,
    VelocitySetPoint,
};
use sweep_coverage::CoverageGrid;
use sweep_khepera::{Khepera, KheperaParams};
use sweep_planner::DoorTruth;
use sweep_world::{FurnitureShape, World};

/// Something that happens during a mission, at a set time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MissionEvent {
    /// The door closes (on the floor; the map learns it when a robot finds it so). A door
    /// does not close on a robot: the event waits until no robot is in its circle.
    DoorCloses {
        /// When (in seconds).
        at: Real,
        /// Which door.
        door: DoorId,
    },
    /// A piece of furniture moves to a new outline (on the floor only). It waits, like a
    /// door, until no robot stands where it goes.
    FurnitureMoves {
        /// When (in seconds).
        at: Real,
        /// Which piece.
        furniture: FurnitureId,
        /// Its new outline.
        to: FurnitureShape,
    },
    /// A robot stops for good; the others take over its work.
    RobotBreaksDown {
        /// When (in seconds).
        at: Real,
        /// Which robot (index into the start poses).
        robot: usize,
    },
}

impl MissionEvent {
    /// When it is due (in seconds).
    #[must_use]
    pub fn at(&self) -> Real {
        match self {
            Self::DoorCloses { at, .. }
            | Self::FurnitureMoves { at, .. }
            | Self::RobotBreaksDown { at, .. } => *at,
        }
    }
}

/// A robot's power draw, for the energy figures (the vacuum's defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PowerModel {
    /// Electronics and sensors, always on while the robot works (in watts). Default 3.
    pub base_w: Real,
    /// The suction and brushes, on while the robot works (in watts). Default 30, a
    /// small robot vacuum's fan.
    pub suction_w: Real,
    /// Driving, per m/s of forward speed (in watts per m/s). Default 20.
    pub drive_w_per_m_s: Real,
}

impl Default for PowerModel {
    fn default() -> Self {
        Self {
            base_w: 3.0,
            suction_w: 30.0,
            drive_w_per_m_s: 20.0,
        }
    }
}

/// How a hybrid mission is run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HybridConfig {
    /// The step (in seconds). Default 0.02.
    pub dt: Real,
    /// The seed of everything random: doors (unless given), robot noise, fixes,
    /// behaviours. Default 0.
    pub seed: u64,
    /// The robots (all alike). Default [`KheperaParams::vacuum`].
    pub robot: KheperaParams,
    /// The localisation layer. Default [`LocalisationParams::default`].
    pub localisation: LocalisationParams,
    /// The executor's parameters; `None` = [`ExecutorParams::new`] for the robot's
    /// radius and top speed, with `clean_target` as its coverage target. Default `None`.
    pub executor: Option<ExecutorParams>,
    /// The coverage a robot's own estimate must reach to end a `Clean` when `executor` is
    /// `None`. Default 0.95: the estimate (coarse cells of half a body radius, counted
    /// swept when their centre is, on a noisy pose) runs a few points above the truth,
    /// and 0.95 on it gives about 0.9 of the coverable floor swept in fact.
    pub clean_target: Real,
    /// Which doors are open on the floor, by door index; `None` = sampled from each
    /// door's probability of being open with the seed. Default `None`.
    pub doors_open: Option<Vec<bool>>,
    /// Whether the start sectors count as cleaned (the paper's `M_V = X_init`); a
    /// physical run cleans them too. Default `false`.
    pub starts_cleaned: bool,
    /// The coverage grid's cell (in meters). Default 0.02.
    pub coverage_cell: Real,
    /// Give up after this much simulated time (in seconds). Default 20,000.
    pub max_seconds: Real,
    /// How often an animation frame is recorded (in seconds; 0 = never). Default 0.5.
    pub frame_every: Real,
    /// After this many failures in a row of one robot, the operator's target is given up
    /// (a door taken as closed, a sector as cleaned as far as it goes, a robot that cannot
    /// move as broken down). Default 3.
    pub give_up_after: usize,
    /// The power model.
    pub power: PowerModel,
}

impl Default for HybridConfig {
    fn default() -> Self {
        Self {
            dt: 0.02,
            seed: 0,
            robot: KheperaParams::vacuum(),
            localisation: LocalisationParams::default(),
            executor: None,
            clean_target: 0.97,
            doors_open: None,
            starts_cleaned: false,
            coverage_cell: 0.02,
            max_seconds: 20_000.0,
            frame_every: 0.5,
            give_up_after: 3,
            power: PowerModel::default(),
        }
    }
}

/// One operator as a robot carried it out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OperatorRecord {
    /// The robot.
    pub robot: usize,
    /// The planning round that gave it.
    pub round: usize,
    /// When it started and ended (in seconds).
    pub start: Real,
    /// See `start`.
    pub end: Real,
    /// The operator.
    pub operator: Operator,
    /// In the paper's Table 1 notation, e.g. `TD(D4,5, S5)`.
    pub notation: String,
    /// "succeeded", "door closed", "stuck", "timeout", "replanned" (a Wait ended by a new
    /// round) or "broken down".
    pub outcome: String,
}

/// The figures of one sector.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SectorReport {
    /// Its name, e.g. "S1".
    pub id: String,
    /// Share of its coverable floor the robots swept (true poses): floor the footprint
    /// can reach, i.e. within one body radius of a point where the whole body fits.
    pub coverage: Real,
    /// Share of all its floor (outside furniture) swept, reachable or not.
    pub floor_coverage: Real,
    /// Whether the planner counts it cleaned.
    pub cleaned: bool,
    /// Whether a working robot could still reach it at the end (on the map).
    pub reachable: bool,
    /// The robot whose Clean finished it.
    pub cleaned_by: Option<usize>,
    /// When that Clean ended (in seconds).
    pub cleaned_at: Option<Real>,
}

/// The figures of one robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotReport {
    /// Distance driven (true pose, in meters).
    pub distance_m: Real,
    /// Time spent waiting or with nothing to do while working (in seconds).
    pub idle_s: Real,
    /// Energy used (in joules), from the power model.
    pub energy_j: Real,
    /// Operators started.
    pub operators: usize,
    /// Operators failed.
    pub failures: usize,
    /// Whether it broke down (or was taken out after failing too often).
    pub broken: bool,
}

/// What a hybrid mission did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HybridReport {
    /// Every goal sector a working robot can reach is cleaned.
    pub completed: bool,
    /// Simulated time at the end (in seconds).
    pub sim_seconds: Real,
    /// Per sector.
    pub sectors: Vec<SectorReport>,
    /// Per robot.
    pub robots: Vec<RobotReport>,
    /// Every operator carried out, in order of start.
    pub operators: Vec<OperatorRecord>,
    /// Planning rounds.
    pub rounds: usize,
    /// Goal sectors left dirty because no working robot can reach them.
    pub unreachable: Vec<String>,
    /// Which doors were open on the floor at the start (by door index).
    pub doors_open: Vec<bool>,
    /// Events applied, with the time they took effect.
    pub events: Vec<(Real, MissionEvent)>,
    /// Animation frames.
    pub frames: Vec<AnimationFrame>,
    /// The coverage grid of the whole floor.
    #[serde(skip)]
    pub grid: Option<CoverageGrid>,
}

/// A robot's task: what it is doing and since when.
struct Task {
    operator: Operator,
    round: usize,
    start: Real,
}

struct Member {
    robot: Khepera,
    localisation: Localisation,
    executor: Executor,
    rng: ChaCha8Rng,
    node: RobotNode,
    task: Option<Task>,
    broken: bool,
    failures_in_row: usize,
    report: RobotReport,
}

/// Makes the coverage strategy a robot runs for `Clean(S)`.
pub type MakeCoverage = dyn Fn(usize) -> Box<dyn CoverageStrategy>;

/// Runs the paper's cleaning mission on `world` with one robot per start pose.
///
/// `planner` plans on the map (a copy of `world` whose doors are unknown);
/// `make_coverage(robot)` gives each robot's coverage strategy for `Clean`.
///
/// # Errors
///
/// [`Error::Core`] for bad numbers in the configuration; [`Error::Khepera`] for bad
/// robot parameters; [`Error::RobotInObstacle`] / [`Error::RobotsOverlap`] for start
/// poses that are not free; [`Error::World`] for an event naming a door or furniture the
/// world does not have; [`Error::Planner`] when the planner fails.
#[allow(clippy::too_many_lines)]
pub fn run_hybrid<P>(
    world: &World,
    planner: &mut P,
    starts: &[Pose],
    make_coverage: &MakeCoverage,
    events: &[MissionEvent],
    config: &HybridConfig,
) -> Result<HybridReport, Error>
where
    P: Planner + ?Sized,
{
    require_positive("time step", config.dt)?;
    require_positive("coverage cell", config.coverage_cell)?;
    sweep_core::error::require_finite("max seconds", config.max_seconds)?;
    config.localisation.validate()?;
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
        let open = doors_open[d.index()];
        floor.set_door_state(
            d,
            if open {
                DoorState::Open
            } else {
                DoorState::Closed
            },
        )?;
        map.set_door_state(d, DoorState::Unknown)?;
    }
    for e in events {
        match e {
            MissionEvent::DoorCloses { door, .. } => {
                floor.door(*door).ok_or(sweep_world::Error::NoSuchObject {
                    kind: "door",
                    index: door.index(),
                })?;
            }
            MissionEvent::FurnitureMoves { furniture, .. } => {
                if furniture.index() >= floor.furniture().len() {
                    return Err(sweep_world::Error::NoSuchObject {
                        kind: "furniture",
                        index: furniture.index(),
                    }
                    .into());
                }
            }
            MissionEvent::RobotBreaksDown { .. } => {}
        }
    }
    let mut pending: Vec<MissionEvent> = events.to_vec();
    pending.sort_by(|a, b| a.at().total_cmp(&b.at()));
    pending.reverse(); // pop from the back in time order

    // The team.
    let mut members = Vec::with_capacity(starts.len());
    let mut bodies: Vec<Body> = Vec::with_capacity(starts.len());
    for (i, &pose) in starts.iter().enumerate() {
        let robot_rng = crate::sim::robot_rng(config.seed, i);
        let robot = Khepera::with_rng(config.robot.clone(), pose, robot_rng)?;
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
                ..ExecutorParams::new(robot.radius(), robot.max_wheel_speed())?
            },
        };
        let executor = Executor::new(params, make_coverage(i))?;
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
            report: RobotReport {
                distance_m: 0.0,
                idle_s: 0.0,
                energy_j: 0.0,
                operators: 0,
                failures: 0,
                broken: false,
            },
        });
    }
    let max_radius = bodies.iter().map(|b| b.radius).fold(0.0, Real::max);
    let mut grid = Grid::new(floor.bounds(), (4.0 * max_radius).max(0.3));
    for (i, b) in bodies.iter().enumerate() {
        grid.insert(i, b.centre);
    }
    let caches: Vec<RefCell<WorldCache>> = (0..members.len())
        .map(|_| RefCell::new(WorldCache::default()))
        .collect();
    let width = 2.0 * members.first().map_or(0.17, |m| m.robot.radius());
    // Every cell of a sector can be swept: furniture may move during the run, so what is
    // floor is decided at the end, from where the furniture stands then.
    let mut coverage = CoverageGrid::new(floor.bounds(), config.coverage_cell, width, |p| {
        world.sector_at(p).is_some()
    })?;

    // The mission.
    let start_sectors: Vec<SectorId> = members
        .iter()
        .filter_map(|m| m.node.node.sector())
        .collect();
    let goals: Vec<SectorId> = if world.goals().is_empty() {
        world.sector_ids().collect()
    } else {
        world.goals().to_vec()
    };
    let mut state = MissionState::new(
        world.sector_count(),
        &goals,
        &start_sectors,
        config.starts_cleaned,
    );
    let mut cleaned_by: Vec<Option<(usize, Real)>> = vec![None; world.sector_count()];
    let mut report = HybridReport {
        completed: false,
        sim_seconds: 0.0,
        sectors: Vec::new(),
        robots: Vec::new(),
        operators: Vec::new(),
        rounds: 0,
        unreachable: Vec::new(),
        doors_open,
        events: Vec::new(),
        frames: Vec::new(),
        grid: None,
    };
    let dt = config.dt;
    let steps = (config.max_seconds / dt).ceil().max(0.0) as u64;
    let frame_steps = if config.frame_every > 0.0 {
        ((config.frame_every / dt).round() as u64).max(1)
    } else {
        0
    };
    let mut need_plan = true;
    // Sense once before the first step.
    for (i, m) in members.iter_mut().enumerate() {
        let scene = Scene {
            world: &floor,
            cache: &caches[i],
            grid: &grid,
            bodies: &bodies,
            max_radius,
            me: i,
        };
        m.robot.sense(&scene);
    }
    let mut time = 0.0;
    for step in 0..steps {
        time = step as Real * dt;
        // Events that are due and can happen now.
        while let Some(e) = pending.last() {
            if e.at() > time {
                break;
            }
            let applied = match e {
                MissionEvent::DoorCloses { door, .. } => {
                    let circle = floor.door(*door).map(|a| a.circle);
                    let blocked = circle.is_some_and(|c| {
                        bodies
                            .iter()
                            .any(|b| (b.centre - c.centre).norm() < b.radius + c.radius)
                    });
                    if blocked {
                        false
                    } else {
                        floor.set_door_state(*door, DoorState::Closed)?;
                        true
                    }
                }
                MissionEvent::FurnitureMoves { furniture, to, .. } => {
                    let bounds = to.bounding_rect();
                    let blocked = bodies.iter().any(|b| {
                        b.centre.x + b.radius >= bounds.min.x
                            && b.centre.x - b.radius <= bounds.max.x
                            && b.centre.y + b.radius >= bounds.min.y
                            && b.centre.y - b.radius <= bounds.max.y
                    });
                    if blocked {
                        false
                    } else {
                        floor.set_furniture_shape(*furniture, to.clone())?;
                        true
                    }
                }
                MissionEvent::RobotBreaksDown { robot, .. } => {
                    if let Some(m) = members.get_mut(*robot) {
                        if !m.broken {
                            if let Some(task) = m.task.take() {
                                report.operators.push(OperatorRecord {
                                    robot: *robot,
                                    round: task.round,
                                    start: task.start,
                                    end: time,
                                    operator: task.operator,
                                    notation: task.operator.notation(&map).to_string(),
                                    outcome: "broken down".into(),
                                });
                            }
                            m.broken = true;
                            m.report.broken = true;
                            m.node.active = false;
                            need_plan = true;
                        }
                    }
                    true
                }
            };
            if !applied {
                break; // try again next step; later events wait behind it
            }
            let Some(e) = pending.pop() else { break };
            if !matches!(e, MissionEvent::RobotBreaksDown { .. }) {
                for c in &caches {
                    *c.borrow_mut() = WorldCache::default();
                }
            }
            report.events.push((time, e));
        }
        // Planning.
        if need_plan {
            need_plan = false;
            if mission_over(&map, &state, &members) {
                break;
            }
            report.rounds += 1;
            let round = report.rounds;
            let mut planning = state.clone();
            for (i, m) in members.iter().enumerate() {
                let idle = !m.broken
                    && m.task
                        .as_ref()
                        .is_none_or(|t| matches!(t.operator, Operator::Wait));
                planning.robots[i] = if idle {
                    m.node
                } else if let Some(t) = &m.task {
                    if let Operator::Clean(s) = t.operator {
                        planning.cleaned[s.index()] = true;
                    }
                    RobotNode {
                        node: t.operator.destination(m.node.node),
                        came_from: m.node.node.sector(),
                        active: false,
                    }
                } else {
                    RobotNode {
                        active: false,
                        ..m.node
                    }
                };
            }
            let ops = planner
                .plan(&map, &planning)
                .map_err(|e| Error::Planner(e.to_string()))?;
            for (i, m) in members.iter_mut().enumerate() {
                if !planning.robots[i].active {
                    continue;
                }
                let op = ops.get(i).copied().unwrap_or(Operator::Wait);
                if let Some(old) = m.task.take() {
                    // a Wait ends with the new round
                    report.operators.push(OperatorRecord {
                        robot: i,
                        round: old.round,
                        start: old.start,
                        end: time,
                        operator: old.operator,
                        notation: old.operator.notation(&map).to_string(),
                        outcome: "replanned".into(),
                    });
                }
                let estimate = m.localisation.estimate();
                let goal = resolve_goal(&map, op, &estimate, m.robot.radius())?;
                m.executor.start_at(op, goal, &estimate, time)?;
                m.report.operators += 1;
                m.task = Some(Task {
                    operator: op,
                    round,
                    start: time,
                });
            }
        }
        // Execution: every robot decides on what it sensed at the end of the last step,
        // then moves.
        let mut all_waiting = true;
        for (i, m) in members.iter_mut().enumerate() {
            let pose = m.robot.pose();
            let estimate = m.localisation.update(dt, pose, m.robot.odometry());
            let mut v = VelocitySetPoint::default();
            if !m.broken {
                let waiting = m
                    .task
                    .as_ref()
                    .is_none_or(|t| matches!(t.operator, Operator::Wait));
                if waiting {
                    m.report.idle_s += dt;
                } else {
                    all_waiting = false;
                }
                let contacts = m.robot.contacts();
                let observation = Observation {
                    proximity: m.robot.proximity(),
                    pose: estimate,
                    bumped: !contacts.is_empty(),
                    bump_bearing: sweep_core::behaviour::bump_bearing(contacts, &estimate),
                    time,
                    dt,
                };
                let out = m.executor.step(&observation, &mut m.rng)?;
                v = out.set_point;
                match out.status {
                    Status::Running | Status::Idle => {}
                    Status::Succeeded => {
                        if let Some(task) = m.task.take() {
                            m.failures_in_row = 0;
                            let passes_door = match task.operator {
                                Operator::TraverseDoor(_, s) => m.node.came_from != Some(s),
                                _ => false,
                            };
                            if let Operator::TraverseDoor(d, _) = task.operator {
                                if passes_door
                                    && map.door(d).is_some_and(|a| a.state == DoorState::Unknown)
                                {
                                    map.observe_door(d, DoorState::Open);
                                }
                            }
                            if let Operator::Clean(s) = task.operator {
                                if !state.cleaned[s.index()] {
                                    state.cleaned[s.index()] = true;
                                    cleaned_by[s.index()] = Some((i, time));
                                }
                            }
                            m.node = advance_node(m.node, task.operator);
                            report.operators.push(OperatorRecord {
                                robot: i,
                                round: task.round,
                                start: task.start,
                                end: time,
                                operator: task.operator,
                                notation: task.operator.notation(&map).to_string(),
                                outcome: "succeeded".into(),
                            });
                            need_plan = true;
                        }
                    }
                    Status::Failed(failure) => {
                        if let Some(task) = m.task.take() {
                            m.report.failures += 1;
                            m.failures_in_row += 1;
                            let outcome = match failure {
                                Failure::DoorClosed => "door closed",
                                Failure::Stuck => "stuck",
                                Failure::Timeout => "timeout",
                            };
                            let give_up = m.failures_in_row >= config.give_up_after;
                            match (task.operator, failure) {
                                (Operator::TraverseDoor(d, s), Failure::DoorClosed)
                                    if m.node.came_from != Some(s) =>
                                {
                                    map.observe_door(d, DoorState::Closed);
                                }
                                (Operator::FindDoor(d), Failure::DoorClosed) => {
                                    map.observe_door(d, DoorState::Closed);
                                }
                                (Operator::FindDoor(d) | Operator::TraverseDoor(d, _), _)
                                    if give_up =>
                                {
                                    // a door that cannot be passed counts as closed
                                    map.observe_door(d, DoorState::Closed);
                                    m.failures_in_row = 0;
                                }
                                (Operator::Clean(s), _) if give_up => {
                                    // cleaned as far as it goes
                                    if !state.cleaned[s.index()] {
                                        state.cleaned[s.index()] = true;
                                        cleaned_by[s.index()] = Some((i, time));
                                    }
                                    m.failures_in_row = 0;
                                }
                                (_, _) if give_up => {
                                    m.broken = true;
                                    m.report.broken = true;
                                    m.node.active = false;
                                }
                                _ => {}
                            }
                            report.operators.push(OperatorRecord {
                                robot: i,
                                round: task.round,
                                start: task.start,
                                end: time,
                                operator: task.operator,
                                notation: task.operator.notation(&map).to_string(),
                                outcome: outcome.into(),
                            });
                            need_plan = true;
                        }
                    }
                }
            }
            m.robot.set_velocity(v)?;
        }
        if all_waiting && !need_plan && step % ((5.0 / dt).round() as u64).max(1) == 0 {
            // Everyone waits and nobody will finish anything: ask again now and then
            // (a robot broke down, a door was found closed…), and stop when nothing is
            // left to do.
            need_plan = true;
        }
        for i in 0..members.len() {
            let m = &mut members[i];
            let before = m.robot.pose().position();
            if m.broken {
                m.robot.set_velocity(VelocitySetPoint::default())?;
            }
            {
                let scene = Scene {
                    world: &floor,
                    cache: &caches[i],
                    grid: &grid,
                    bodies: &bodies,
                    max_radius,
                    me: i,
                };
                m.robot.advance(dt, &scene)?;
            }
            let after = m.robot.pose().position();
            bodies[i].centre = after;
            grid.update(i, after);
            let moved = (after - before).norm();
            m.report.distance_m += moved;
            if !m.broken {
                coverage.sweep(before, after);
                let p = &config.power;
                m.report.energy_j += (p.base_w + p.suction_w + p.drive_w_per_m_s * moved / dt) * dt;
            }
        }
        if frame_steps > 0 && step % frame_steps == 0 {
            report.frames.push(AnimationFrame {
                time,
                poses: members.iter().map(|m| m.robot.pose()).collect(),
                labels: members
                    .iter()
                    .map(|m| {
                        if m.broken {
                            "broken down".to_owned()
                        } else {
                            m.task.as_ref().map_or_else(
                                || "idle".to_owned(),
                                |t| t.operator.notation(&map).to_string(),
                            )
                        }
                    })
                    .collect(),
            });
        }
        time += dt;
    }
    report.sim_seconds = time;
    // What is left.
    let reachable = reachable_sectors(&map, &members);
    report.completed = state
        .uncleaned_goals()
        .all(|s| !reachable.get(s.index()).copied().unwrap_or(false))
        && members.iter().all(|m| {
            m.broken
                || m.task
                    .as_ref()
                    .is_none_or(|t| matches!(t.operator, Operator::Wait))
        });
    report.unreachable = state
        .uncleaned_goals()
        .filter(|s| !reachable.get(s.index()).copied().unwrap_or(false))
        .map(|s| map.name(s.into()).unwrap_or("?").to_owned())
        .collect();
    let per_sector = sector_coverage(world, &floor, &coverage, 0.5 * width);
    report.sectors = world
        .sector_ids()
        .map(|s| SectorReport {
            id: map.name(s.into()).unwrap_or("?").to_owned(),
            coverage: per_sector[s.index()].0,
            floor_coverage: per_sector[s.index()].1,
            cleaned: state.cleaned[s.index()],
            reachable: reachable.get(s.index()).copied().unwrap_or(false),
            cleaned_by: cleaned_by[s.index()].map(|c| c.0),
            cleaned_at: cleaned_by[s.index()].map(|c| c.1),
        })
        .collect();
    for m in &mut members {
        m.report.broken = m.broken;
    }
    report.robots = members.into_iter().map(|m| m.report).collect();
    report.grid = Some(coverage);
    Ok(report)
}

/// The node a robot is in after `operator` succeeded (the paper's eq. 5), with where it
/// came from when it stands in a door.
fn advance_node(node: RobotNode, operator: Operator) -> RobotNode {
    match operator {
        Operator::FindDoor(d) => RobotNode {
            node: NodeId::Door(d),
            came_from: node.node.sector(),
            active: node.active,
        },
        Operator::TraverseDoor(_, s) | Operator::GoTo(_, s) => RobotNode {
            node: NodeId::Sector(s),
            came_from: None,
            active: node.active,
        },
        Operator::Wait | Operator::Clean(_) => node,
    }
}

/// Which sectors a working robot can reach on the map (by sector index).
fn reachable_sectors(map: &World, members: &[Member]) -> Vec<bool> {
    let starts = members.iter().filter(|m| !m.broken).map(|m| m.node.node);
    let dense = sweep_planner::model::reachable_from(map, starts);
    map.sector_ids()
        .map(|s| {
            dense
                .get(NodeId::Sector(s).dense_index(map.sector_count()))
                .copied()
                .unwrap_or(false)
        })
        .collect()
}

/// Whether nothing is left to do: every goal a working robot can reach is cleaned and
/// no robot is busy.
fn mission_over(map: &World, state: &MissionState, members: &[Member]) -> bool {
    let busy = members.iter().any(|m| {
        !m.broken
            && m.task
                .as_ref()
                .is_some_and(|t| !matches!(t.operator, Operator::Wait))
    });
    if busy {
        return false;
    }
    let reachable = reachable_sectors(map, members);
    state
        .uncleaned_goals()
        .all(|s| !reachable.get(s.index()).copied().unwrap_or(false))
}

/// Per sector: the share of its *coverable* floor swept, and the share of all its floor
/// swept. Floor is a cell inside the sector and outside the furniture where it stands at
/// the end; coverable floor is
/// floor the footprint can reach — within one body radius of a point where the whole
/// body fits (`floor.disc_is_free`) — so the strip behind a desk narrower than the
/// robot does not count against it.
fn sector_coverage(
    world: &World,
    floor: &World,
    grid: &CoverageGrid,
    radius: Real,
) -> Vec<(Real, Real)> {
    let n = world.sector_count();
    let (mut free, mut swept) = (vec![0usize; n], vec![0usize; n]);
    let (mut coverable, mut swept_coverable) = (vec![0usize; n], vec![0usize; n]);
    let (columns, rows, cell, origin) =
        (grid.columns(), grid.rows(), grid.cell(), grid.bounds().min);
    let centre_of = |i: usize| {
        Point2::new(
            origin.x + ((i % columns) as Real + 0.5) * cell,
            origin.y + ((i / columns) as Real + 0.5) * cell,
        )
    };
    // where the body fits, then grown by one radius
    let fits: Vec<bool> = (0..columns * rows)
        .map(|i| grid.free_cells()[i] && floor.disc_is_free(centre_of(i), radius))
        .collect();
    let reach = (radius / cell).ceil() as isize;
    let stencil: Vec<(isize, isize)> = (-reach..=reach)
        .flat_map(|dy| (-reach..=reach).map(move |dx| (dx, dy)))
        .filter(|&(dx, dy)| {
            let (x, y) = (dx as Real * cell, dy as Real * cell);
            x * x + y * y <= radius * radius
        })
        .collect();
    // Cells where the body fits are reachable; only those at the edge of that set (a
    // neighbour where it does not fit) can reach further, so only they are grown.
    let mut reachable = fits.clone();
    let edge = |i: usize| {
        let (c, r) = (i % columns, i / columns);
        (c > 0 && !fits[i - 1])
            || (c + 1 < columns && !fits[i + 1])
            || (r > 0 && !fits[i - columns])
            || (r + 1 < rows && !fits[i + columns])
    };
    for (i, _) in fits.iter().enumerate().filter(|&(i, f)| *f && edge(i)) {
        let (c, r) = (
            isize::try_from(i % columns).unwrap_or(isize::MAX),
            isize::try_from(i / columns).unwrap_or(isize::MAX),
        );
        for &(dx, dy) in &stencil {
            let (x, y) = (c + dx, r + dy);
            if x >= 0 && y >= 0 && (x as usize) < columns && (y as usize) < rows {
                reachable[y as usize * columns + x as usize] = true;
            }
        }
    }
    let under_furniture = |p: Point2| floor.furniture().iter().any(|f| f.shape.contains(p));
    for (i, (&f, &passes)) in grid.free_cells().iter().zip(grid.pass_counts()).enumerate() {
        if !f || under_furniture(centre_of(i)) {
            continue;
        }
        if let Some(s) = world.sector_at(centre_of(i)) {
            let k = s.index();
            free[k] += 1;
            swept[k] += usize::from(passes > 0);
            if reachable[i] {
                coverable[k] += 1;
                swept_coverable[k] += usize::from(passes > 0);
            }
        }
    }
    let share = |a: usize, b: usize| if b > 0 { a as Real / b as Real } else { 1.0 };
    (0..n)
        .map(|k| {
            (
                share(swept_coverable[k], coverable[k]),
                share(swept[k], free[k]),
            )
        })
        .collect()
}
