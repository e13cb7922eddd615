//! The whole hybrid system of the paper (§2, fig. 1) as one generic, stepwise
//! [`Mission`]: the planner chooses operators, each robot's behaviour-based executor
//! carries its operator out on a simulated robot with proximity sensors, the coverage
//! grid measures what was cleaned, and the planner replans whenever a robot finishes or
//! fails its operator.
//!
//! The mission is generic over every part, each behind a core trait:
//! - the world `W`: any [`Topology`] + [`Geometry`] + [`DoorObservation`] + [`Clone`]
//!   (sweep-world's `World`, a segmented map, your own);
//! - the robots `R`: any [`Robot`], made by a factory `(robot index, start pose) → R`;
//! - the planner `P`: any [`Planner`];
//! - each robot's executor: its behaviours and its [`sweep_core::Arbiter`], from a
//!   factory ([`MissionBuilder::executor`], [`MissionBuilder::arbiter`]);
//! - the coverage strategy of each `Clean`: any [`sweep_core::CoverageStrategy`], from a
//!   factory ([`MissionBuilder::coverage`]).
//!
//! Two copies of the world take part: the *map* — the planner's topology, where doors
//! start unknown and become open or closed as robots find them so — and the *floor*, the
//! physical world the robots move in, where every door is open or closed from the start
//! (sampled from its probability of being open, or given) and furniture sits that the
//! planner does not know. Scheduled [`MissionEvent`]s close doors, move furniture and
//! break robots; between steps, [`Mission::close_door`] and [`Mission::stop_robot`] do the
//! same at once.
//!
//! # Examples
//!
//! The paper's office with today's defaults (three vacuums, the one-step Nash planner,
//! the fixed-priority arbiter, the random walk for `Clean`), stepped by hand:
//!
//! ```
//! use sweep_sim::mission::{MissionBuilder, StepEvent};
//! let mut mission = MissionBuilder::paper_office()?.seed(3).build()?;
//! let mut started = 0;
//! for _ in 0..50 {
//!     for event in mission.step()? {
//!         if let StepEvent::OperatorStarted { .. } = event {
//!             started += 1;
//!         }
//!     }
//! }
//! assert_eq!(started, 3); // one operator per robot in the first round
//! assert_eq!(mission.poses().count(), 3);
//! assert!(mission.time() > 0.9);
//! # Ok::<(), sweep_sim::Error>(())
//! ```

mod builder;
mod config;
mod defaults;
mod event;
mod report;
mod tick;

pub use builder::{
    MakeCoverage, MakeExecutor, MakeRobot, MissionBuilder, MoveFurniture, RobotFactoryError, Spawn,
};
pub use config::{
    DEFAULT_CLEAN_TARGET, DEFAULT_COVERAGE_CELL, DEFAULT_DOOR_RETRIES, DEFAULT_DT,
    DEFAULT_FRAME_EVERY, DEFAULT_GIVE_UP_AFTER, DEFAULT_MAX_SECONDS, DEFAULT_ROOM_RETRIES,
    IDLE_REPLAN_EVERY, MAX_FRAME_POSES, MissionConfig, PowerModel, ROBOTS_PER_ROUND_STEP,
};
pub use defaults::{
    DEFAULT_CRUISE_SPEED, LANES_CLEAN_FACTOR, RANDOM_WALK_CLEAN_FACTOR, free_start_near,
    free_starts, paper_office_starts, split_furniture_mover, world_furniture_mover,
};
pub use event::{MissionEvent, Outcome, StepEvent};
pub use report::{MissionReport, OperatorRecord, RobotReport, SectorReport};

use crate::animation::AnimationFrame;
use crate::error::Error;
use crate::grid::Grid;
use crate::localisation::Localisation;
use crate::scene::{Body, Scene, WorldCache};
use core::cell::RefCell;
use rand_chacha::ChaCha8Rng;
use sweep_behaviour::Executor;
use sweep_core::{
    DoorId, DoorObservation, DoorState, Geometry, MissionState, NodeId, Operator, Planner, Pose,
    Real, Robot, RobotNode, SectorId, Topology,
};
use sweep_coverage::CoverageGrid;

/// After this many failed operators with no success between, a robot is taken out of
/// the mission: whatever holds it (a doorway it shares, a trap its behaviours cannot
/// leave), retrying forever would keep the mission from ending.
pub const MAX_FAILURES_SINCE_SUCCESS: usize = 12;

/// A `Clean` that failed having swept at least this share of its room's floor anew
/// made progress: it does not count toward giving the room up (nor toward
/// [`MAX_FAILURES_SINCE_SUCCESS`]). A room is cleaned "as far as it goes" only after
/// `give_up_after` failed tries in a row that swept less; each progressing try sweeps
/// this much more of the estimate the robot's next `Clean` of the room goes on from, so
/// about 1 / this many of them come at most while it keeps that estimate.
pub const CLEAN_PROGRESS_SHARE: Real = 0.01;

/// How long (in simulated seconds) a robot that turned back at a door another robot
/// stands near keeps away from that door: it waits instead of heading for it again.
///
/// Two robots facing each other at a door (one inside a room wanting out, one outside
/// wanting in) can make the one-step plan flip: from the room, "out through the door";
/// at the door, with the other robot beyond it, "back into the room" — each operator
/// ending "succeeded", the robot back at the door at once, the other held off (traced
/// on `office_f`, docs/maps.md). After such a turn-back the robot yields this long, so
/// the other passes.
pub const TURN_BACK_YIELD_S: Real = 20.0;

/// A robot near a door (its centre within this many meters of the door's) makes a
/// robot that turns back there yield ([`TURN_BACK_YIELD_S`]).
pub const TURN_BACK_NEAR_M: Real = 2.0;

/// A robot's task: what it is doing and since when.
#[derive(Debug, Clone, Copy)]
struct Task {
    operator: Operator,
    round: usize,
    start: Real,
}

/// One robot of the team and everything the mission keeps of it.
struct Member<R> {
    robot: R,
    localisation: Localisation,
    executor: Executor,
    rng: ChaCha8Rng,
    node: RobotNode,
    task: Option<Task>,
    broken: bool,
    failures_in_row: usize,
    /// Failures since the last success (see [`MAX_FAILURES_SINCE_SUCCESS`]).
    failures_since_success: usize,
    /// The coverage cells the robot's estimate had swept when its operator started.
    swept_at_start: usize,
    /// The door this robot keeps away from, and until when ([`TURN_BACK_YIELD_S`]).
    yielding: Option<(DoorId, Real)>,
    report: RobotReport,
}

/// The bodies of the robots as the others see them, their broad phase and each robot's
/// cache of world patches.
struct Physics {
    bodies: Vec<Body>,
    grid: Grid,
    caches: Vec<RefCell<WorldCache>>,
    max_radius: Real,
}

impl Physics {
    /// What robot `me` meets during its step: `floor` and every other robot.
    fn scene<'a, G: Geometry + ?Sized>(&'a self, floor: &'a G, me: usize) -> Scene<'a, G> {
        Scene {
            world: floor,
            cache: &self.caches[me],
            grid: &self.grid,
            bodies: &self.bodies,
            max_radius: self.max_radius,
            me,
        }
    }

    /// Drops every robot's cached world patches (the floor changed).
    fn forget_world(&self) {
        for c in &self.caches {
            *c.borrow_mut() = WorldCache::default();
        }
    }
}

/// The clock: steps taken, the limit, and the frame period in steps.
#[derive(Debug, Clone, Copy)]
struct Clock {
    step: u64,
    steps: u64,
    frame_steps: u64,
    idle_replan_steps: u64,
    /// The fewest steps between two planning rounds
    /// ([`MissionConfig::round_every_steps`]).
    round_steps: u64,
    /// The step of the last planning round.
    last_round: Option<u64>,
    /// Simulated time (in seconds) at the end of the last step.
    time: Real,
    finished: bool,
}

/// What the mission has recorded so far.
#[derive(Debug, Default)]
struct Log {
    operators: Vec<OperatorRecord>,
    /// Each robot's last record (index into `operators`), to merge back-to-back Waits.
    last_record: Vec<Option<usize>>,
    rounds: usize,
    events: Vec<(Real, MissionEvent)>,
    frames: Vec<AnimationFrame>,
}

impl Log {
    /// Records that `robot`'s `task` ended at `end` with `outcome`; a Wait that follows
    /// the robot's last record, itself a Wait that ended at most `gap` seconds before this
    /// one began (the step in which the robot asked for a new plan), extends it.
    fn record(&mut self, robot: usize, task: Task, end: Real, outcome: Outcome, gap: Real) {
        if self.last_record.len() <= robot {
            self.last_record.resize(robot + 1, None);
        }
        if task.operator == Operator::Wait {
            if let Some(last) = self.last_record[robot].and_then(|k| self.operators.get_mut(k)) {
                if last.operator == Operator::Wait && task.start - last.end <= gap {
                    last.end = end;
                    last.outcome = outcome;
                    last.repeats = last.repeats.saturating_add(1);
                    return;
                }
            }
        }
        self.last_record[robot] = Some(self.operators.len());
        self.operators.push(OperatorRecord {
            robot,
            round: task.round,
            start: task.start,
            end,
            operator: task.operator,
            outcome,
            repeats: 1,
        });
    }
}

/// The whole hybrid mission, generic over the world `W`, the robots `R` and the planner
/// `P`; built by a [`MissionBuilder`], advanced by [`Mission::step`] or [`Mission::run`].
///
/// Between steps everything is readable — poses, coverage so far, the current plan, the
/// map — and a door can be closed or a robot stopped.
pub struct Mission<W, R, P> {
    floor: W,
    map: W,
    planner: P,
    members: Vec<Member<R>>,
    physics: Physics,
    coverage: CoverageGrid,
    state: MissionState,
    cleaned_by: Vec<Option<(usize, Real)>>,
    log: Log,
    doors_open: Vec<bool>,
    /// Scheduled events, latest first (popped from the back in time order).
    pending: Vec<MissionEvent>,
    config: MissionConfig,
    clock: Clock,
    need_plan: bool,
    /// Doors taken as closed because robots could not get through them (not seen
    /// closed), to be tried again (see [`MissionConfig::door_retries`]).
    given_up_doors: Vec<DoorId>,
    /// Sector–sector edges taken out of the map because robots' `GoTo`s along them kept
    /// failing, to be tried again like the doors.
    given_up_links: Vec<(SectorId, SectorId)>,
    /// Rounds of door retries left.
    door_retries_left: usize,
    /// Sectors counted cleaned because their `Clean`s kept failing, to be tried again
    /// (see [`MissionConfig::room_retries`]).
    given_up_rooms: Vec<SectorId>,
    /// Rounds of room retries left.
    room_retries_left: usize,
    /// The robots' cleaning width (in meters): the first robot's diameter.
    width: Real,
    move_furniture: Option<MoveFurniture<W>>,
}

impl<W, R, P> core::fmt::Debug for Mission<W, R, P> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Mission")
            .field("robots", &self.members.len())
            .field("time", &self.clock.time)
            .field("rounds", &self.log.rounds)
            .field("finished", &self.clock.finished)
            .finish_non_exhaustive()
    }
}

impl<W, R, P> Mission<W, R, P>
where
    W: Topology + Geometry + DoorObservation + Clone,
    R: Robot,
    P: Planner,
{
    /// Simulated time (in seconds) at the end of the last step.
    #[must_use]
    pub fn time(&self) -> Real {
        self.clock.time
    }

    /// The time of the next step (in seconds): when what is done between steps happens.
    fn now(&self) -> Real {
        self.clock.step as Real * self.config.dt
    }

    /// Whether the mission is over (nothing left to do, or the time limit).
    #[must_use]
    pub fn is_finished(&self) -> bool {
        self.clock.finished
    }

    /// The number of robots.
    #[must_use]
    pub fn robot_count(&self) -> usize {
        self.members.len()
    }

    /// Robot `i`, if there is one.
    #[must_use]
    pub fn robot(&self, i: usize) -> Option<&R> {
        self.members.get(i).map(|m| &m.robot)
    }

    /// Every robot's true pose.
    pub fn poses(&self) -> impl Iterator<Item = Pose> + '_ {
        self.members.iter().map(|m| m.robot.pose())
    }

    /// Every robot's pose estimate (the localisation layer's).
    pub fn estimates(&self) -> impl Iterator<Item = Pose> + '_ {
        self.members.iter().map(|m| m.localisation.estimate())
    }

    /// The operator each robot is carrying out (`None`: nothing, or out of the mission).
    pub fn plan(&self) -> impl Iterator<Item = Option<Operator>> + '_ {
        self.members.iter().map(|m| {
            if m.broken {
                None
            } else {
                m.task.map(|t| t.operator)
            }
        })
    }

    /// Whether robot `i` is out of the mission (broken down, stopped, failed too often).
    #[must_use]
    pub fn is_broken(&self, i: usize) -> bool {
        self.members.get(i).is_some_and(|m| m.broken)
    }

    /// The ground-truth coverage grid so far (every pass of every working robot).
    #[must_use]
    pub fn coverage(&self) -> &CoverageGrid {
        &self.coverage
    }

    /// The mission state the planner sees: robots' nodes and cleaned sectors.
    #[must_use]
    pub fn state(&self) -> &MissionState {
        &self.state
    }

    /// The planner's map (doors as the robots have found them).
    #[must_use]
    pub fn map(&self) -> &W {
        &self.map
    }

    /// The floor the robots move in (doors as they are).
    #[must_use]
    pub fn floor(&self) -> &W {
        &self.floor
    }

    /// Changes the floor between steps (e.g. moves furniture your way); the robots'
    /// cached views of it are dropped. The map (the planner's view) is not changed.
    pub fn edit_floor<T>(&mut self, edit: impl FnOnce(&mut W) -> T) -> T {
        let out = edit(&mut self.floor);
        self.physics.forget_world();
        out
    }

    /// The planner.
    #[must_use]
    pub fn planner(&self) -> &P {
        &self.planner
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &MissionConfig {
        &self.config
    }

    /// Operators ended so far.
    #[must_use]
    pub fn operators(&self) -> &[OperatorRecord] {
        &self.log.operators
    }

    /// Closes `door` on the floor now (the map learns it when a robot finds it so).
    /// Returns `false`, and changes nothing, when a robot stands in the door's circle or
    /// the world has no such door.
    pub fn close_door(&mut self, door: DoorId) -> bool {
        let Some(circle) = self.floor.door(door).map(|a| a.circle) else {
            return false;
        };
        let blocked = self
            .physics
            .bodies
            .iter()
            .any(|b| (b.centre - circle.centre).norm() < b.radius + circle.radius);
        if blocked {
            return false;
        }
        self.floor.observe_door(door, DoorState::Closed);
        self.physics.forget_world();
        true
    }

    /// Takes robot `i` out of the mission now (it stops where it is; the others take
    /// over its work). Returns `false` when there is no such robot or it is out already.
    pub fn stop_robot(&mut self, i: usize) -> bool {
        let time = self.now();
        let Some(m) = self.members.get_mut(i) else {
            return false;
        };
        if m.broken {
            return false;
        }
        if let Some(task) = m.task.take() {
            self.log
                .record(i, task, time, Outcome::BrokenDown, 1.5 * self.config.dt);
        }
        m.broken = true;
        m.report.broken = true;
        m.node.active = false;
        self.need_plan = true;
        true
    }

    /// Schedules `event` (it takes effect at the first step at or after its time).
    ///
    /// # Errors
    ///
    /// [`Error::NoSuchTarget`] for a door or furniture the world does not have, or a
    /// furniture move on a world without a furniture mover.
    pub fn schedule(&mut self, event: MissionEvent) -> Result<(), Error> {
        builder::check_event(&self.floor, self.move_furniture, &event)?;
        // kept latest first, events of one time in the order given
        self.pending.reverse();
        self.pending.push(event);
        self.pending.sort_by(|a, b| a.at().total_cmp(&b.at()));
        self.pending.reverse();
        Ok(())
    }

    /// Steps until the mission is over, then reports.
    ///
    /// # Errors
    ///
    /// As [`Mission::step`].
    pub fn run(mut self) -> Result<MissionReport, Error> {
        while !self.clock.finished {
            self.step()?;
        }
        Ok(self.into_report())
    }

    /// Which sectors a working robot can reach on the map (by sector index).
    fn reachable_sectors(&self) -> Vec<bool> {
        let starts = self
            .members
            .iter()
            .filter(|m| !m.broken)
            .map(|m| m.node.node);
        let dense = sweep_planner::model::reachable_from(&self.map, starts);
        self.map
            .sector_ids()
            .map(|s| {
                dense
                    .get(NodeId::Sector(s).dense_index(self.map.sector_count()))
                    .copied()
                    .unwrap_or(false)
            })
            .collect()
    }

    /// The uncleaned goals no working robot can reach.
    fn unreachable_goals(&self) -> Vec<SectorId> {
        let reachable = self.reachable_sectors();
        self.state
            .uncleaned_goals()
            .filter(|s| !reachable.get(s.index()).copied().unwrap_or(false))
            .collect()
    }

    /// The report of the mission so far (complete once [`Mission::is_finished`]).
    #[must_use]
    pub fn report(&self) -> MissionReport {
        MissionReport {
            operators: self.log.operators.clone(),
            events: self.log.events.clone(),
            frames: self.log.frames.clone(),
            grid: Some(self.coverage.clone()),
            ..self.figures()
        }
    }

    /// The report's figures, without the logs and the grid (which the caller copies or
    /// moves in).
    fn figures(&self) -> MissionReport {
        let reachable = self.reachable_sectors();
        let completed = self.report_completed();
        let unreachable = self
            .unreachable_goals()
            .into_iter()
            .map(|s| self.map.name(s.into()).unwrap_or("?").to_owned())
            .collect();
        let robots: Vec<sweep_core::Point2> = self
            .members
            .iter()
            .map(|m| m.robot.pose().position())
            .collect();
        let tally = report::sector_coverage(
            &self.map,
            &self.floor,
            &self.coverage,
            0.5 * self.width,
            (&robots, &reachable),
        );
        let per_sector = &tally.shares;
        let goal_floor: Real = self
            .state
            .goal
            .iter()
            .zip(&tally.coverable_area)
            .filter(|(g, _)| **g)
            .map(|(_, a)| a)
            .sum();
        let sweep_rate: Real = self
            .members
            .iter()
            .map(|m| {
                let speed = self
                    .config
                    .cleaning_speed
                    .unwrap_or_else(|| m.robot.max_wheel_speed());
                2.0 * m.robot.radius() * speed
            })
            .sum();
        let bound_seconds = if sweep_rate > 0.0 {
            goal_floor / sweep_rate
        } else {
            Real::INFINITY
        };
        let sectors = self
            .map
            .sector_ids()
            .map(|s| SectorReport {
                id: self.map.name(s.into()).unwrap_or("?").to_owned(),
                coverage: per_sector[s.index()].0,
                floor_coverage: per_sector[s.index()].1,
                cleaned: self.state.cleaned[s.index()],
                reachable: reachable.get(s.index()).copied().unwrap_or(false),
                cleaned_by: self.cleaned_by[s.index()].map(|c| c.0),
                cleaned_at: self.cleaned_by[s.index()].map(|c| c.1),
            })
            .collect();
        MissionReport {
            completed,
            sim_seconds: self.clock.time,
            bound_seconds,
            makespan_ratio: if bound_seconds > 0.0 {
                self.clock.time / bound_seconds
            } else {
                Real::INFINITY
            },
            redundancy: tally.redundancy,
            sectors,
            robots: self
                .members
                .iter()
                .map(|m| RobotReport {
                    broken: m.broken,
                    ..m.report.clone()
                })
                .collect(),
            operators: Vec::new(),
            rounds: self.log.rounds,
            unreachable,
            doors_open: self.doors_open.clone(),
            events: Vec::new(),
            frames: Vec::new(),
            grid: None,
        }
    }

    /// The report, consuming the mission (no copies of the logs or the grid).
    #[must_use]
    pub fn into_report(self) -> MissionReport {
        let figures = self.figures();
        MissionReport {
            operators: self.log.operators,
            frames: self.log.frames,
            events: self.log.events,
            grid: Some(self.coverage),
            ..figures
        }
    }
}

#[cfg(test)]
mod tests;
