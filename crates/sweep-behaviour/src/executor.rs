//! The executor: runs one operator at a time on the behaviours, arbitrates every tick,
//! watches progress and reports success or failure to the planner.

use crate::arbiter::FixedPriority;
use crate::avoid::AvoidCollision;
use crate::cover::{Cover, CoverParams};
use crate::door::DoorTraversal;
use crate::error::{Error, check, fraction, non_negative};
use crate::escape::Escape;
use crate::estimate::CoverageEstimate;
use crate::go_to::GoToPoint;
use crate::wall::WallFollow;
use rand_core::RngCore;
use serde::{Deserialize, Serialize};
use sweep_core::sensor::{Ambient, SensorLayout};
use sweep_core::{
    Arbiter, Behaviour, BehaviourPercept, CoverageStrategy, Goal, Operator, OperatorKind, Point2,
    Pose, Real, Vector2, VelocitySetPoint,
};

/// What a behaviour is for: decides for which operators the executor consults it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Avoid collision / emergency stop: every operator but Wait.
    AvoidCollision,
    /// Escape from a trap: every operator but Wait.
    Escape,
    /// Traverse a door: `TraverseDoor`.
    DoorTraversal,
    /// Go to a point: `FindDoor`, `GoTo`.
    GoToPoint,
    /// Follow a wall: `FindDoor`, `GoTo`.
    WallFollow,
    /// Cover a region: `Clean`.
    Cover,
}

impl Role {
    /// The six roles in our fixed priority order, highest first. The paper has six
    /// behaviours under a fixed-priority arbiter (§2) but names neither them nor their
    /// order; these and their order are ours (`docs/behaviour.md` says why).
    pub const PRIORITY: [Role; 6] = [
        Role::AvoidCollision,
        Role::Escape,
        Role::DoorTraversal,
        Role::GoToPoint,
        Role::WallFollow,
        Role::Cover,
    ];

    /// The role's name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::AvoidCollision => "avoid collision",
            Self::Escape => "escape",
            Self::DoorTraversal => "traverse door",
            Self::GoToPoint => "go to point",
            Self::WallFollow => "follow wall",
            Self::Cover => "cover",
        }
    }

    /// Whether the executor consults a behaviour of this role for an operator of `kind`
    /// (Wait consults none: the robot stops).
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_behaviour::Role;
    /// use sweep_core::OperatorKind;
    /// assert!(Role::DoorTraversal.is_active_for(OperatorKind::TraverseDoor));
    /// assert!(!Role::GoToPoint.is_active_for(OperatorKind::Clean));
    /// assert!(Role::PRIORITY.iter().all(|r| !r.is_active_for(OperatorKind::Wait)));
    /// ```
    #[must_use]
    pub const fn is_active_for(self, kind: OperatorKind) -> bool {
        use OperatorKind as K;
        match self {
            Self::AvoidCollision | Self::Escape => !matches!(kind, K::Wait),
            Self::DoorTraversal => matches!(kind, K::TraverseDoor),
            Self::GoToPoint | Self::WallFollow => matches!(kind, K::FindDoor | K::GoTo),
            Self::Cover => matches!(kind, K::Clean),
        }
    }
}

/// Why an operator failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// Trying to pass a door, the robot was held at it by something its sensors see
    /// across the opening, for [`ExecutorParams::door_closed_time`].
    DoorClosed,
    /// No progress toward the goal for [`ExecutorParams::stuck_time`].
    Stuck,
    /// The operator's time budget ran out.
    Timeout,
}

/// What the executor reports to the planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// No operator was started yet: the robot stands still.
    Idle,
    /// The operator is under way.
    Running,
    /// The operator completed (a Wait: its time is up); the robot stands still until the
    /// next one.
    Succeeded,
    /// The operator failed; the robot stands still until the next one.
    Failed(Failure),
}

impl Status {
    /// Whether the operator is over (succeeded or failed).
    #[must_use]
    pub const fn is_finished(self) -> bool {
        matches!(self, Self::Succeeded | Self::Failed(_))
    }
}

/// What the robot observed this tick: the executor's input.
#[derive(Debug, Clone, Copy)]
pub struct Observation<'a> {
    /// The proximity readings (raw counts, see [`BehaviourPercept::proximity`]).
    pub proximity: &'a [u16],
    /// Where the sensors are and which ones watch where: the robot's
    /// [`Robot::sensor_layout`](sweep_core::Robot::sensor_layout) (unless
    /// [`ExecutorParams::layout`] overrides it).
    pub layout: &'a SensorLayout,
    /// The pose estimate (world frame): the robot knows nothing better.
    pub pose: Pose,
    /// Whether the body bumped into something during the last step.
    pub bumped: bool,
    /// The bump's bearing in the robot frame (in radians), when known (see
    /// [`sweep_core::behaviour::bump_bearing`]).
    pub bump_bearing: Option<Real>,
    /// Time (in seconds).
    pub time: Real,
    /// The control period (in seconds, > 0).
    pub dt: Real,
}

/// What the executor decided this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The set-point for the robot.
    pub set_point: VelocitySetPoint,
    /// The operator's status after this tick.
    pub status: Status,
    /// The role of the behaviour that won the arbitration, `None` when none spoke (or the
    /// operator is over).
    pub winner: Option<Role>,
}

/// The executor's parameters; `docs/behaviour.md` explains the defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExecutorParams {
    /// The robot's body radius (in meters).
    pub radius: Real,
    /// The robot's top linear speed (in m/s); set-points are clamped to it.
    pub max_speed: Real,
    /// Largest turning rate a set-point may ask (in rad/s). Default 4.
    pub max_turn_rate: Real,
    /// Which sensors point where, for every behaviour and the door and occupancy watch:
    /// `None` (the default) reads the robot's own layout from each [`Observation`]; a
    /// layout here overrides it.
    pub layout: Option<SensorLayout>,
    /// The speed budgets assume (fraction of the top speed). Default 0.8.
    pub cruise_fraction: Real,
    /// An intermediate waypoint counts as passed within this many radii. Default 2.
    pub waypoint_radii: Real,
    /// Stuck after this long without progress (in seconds). Default 40.
    pub stuck_time: Real,
    /// Progress on a way is getting this many body radii closer to its end than ever
    /// before; on a Clean, moving this many body radii. Default 1.
    pub progress_radii: Real,
    /// Door closed after being held this long at the door (in seconds). Default 3.
    pub door_closed_time: Real,
    /// Held at the door: a front sensor reads this much above ambient (counts), or a bump
    /// ahead. Default 150 (about 50 mm from a white surface).
    pub door_blocked_level: u16,
    /// At the door: the centre is on the near side within radius + this distance (in
    /// meters) of the wall, within the door's radius of its axis, facing it within 45°.
    /// Default 0.15 (beyond the IR sensors' reach).
    pub door_probe: Real,
    /// A Clean ends when the coverage estimate reaches this. Default 0.9.
    pub coverage_target: Real,
    /// Coverage cells are this many body radii wide. Default 0.5.
    pub coverage_cell_radii: Real,
    /// A sensor this far above ambient (counts) marks the cell just beyond the rim in its
    /// direction as occupied. Default 150 (about 50 mm from a white surface).
    pub occupied_level: u16,
    /// How far beyond the rim the occupied cell is marked (in meters). Default 0.05.
    pub occupied_range: Real,
    /// The reachable-coverage estimate is recomputed this often (in seconds). Default 1.
    pub coverage_period: Real,
    /// Default budget of a way (`FindDoor`, `TraverseDoor`, `GoTo`): this many seconds …
    /// Default 30.
    pub way_budget_base: Real,
    /// … plus this many times the time the way takes at cruise speed. Default 4.
    pub way_budget_factor: Real,
    /// Default budget of a Clean: this many seconds … Default 60.
    pub clean_budget_base: Real,
    /// … plus this many times the time one pass over the region takes at cruise speed
    /// (area / (diameter × speed)). Default 8.
    pub clean_budget_factor: Real,
    /// How long a Wait lasts before it succeeds (in seconds). Default 1.
    pub wait_time: Real,
    /// The cap on a sensor's learnt ambient level (counts). Default 160.
    pub ambient_cap: u16,
}

impl ExecutorParams {
    /// The defaults for a robot of `radius` meters and `max_speed` m/s.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a non-positive or non-finite size or speed.
    pub fn new(radius: Real, max_speed: Real) -> Result<Self, Error> {
        let p = Self {
            radius,
            max_speed,
            max_turn_rate: 4.0,
            layout: None,
            cruise_fraction: 0.8,
            waypoint_radii: 2.0,
            stuck_time: 40.0,
            progress_radii: 1.0,
            door_closed_time: 3.0,
            door_blocked_level: 150,
            door_probe: 0.15,
            coverage_target: 0.9,
            coverage_cell_radii: 0.5,
            occupied_level: 150,
            occupied_range: 0.05,
            coverage_period: 1.0,
            way_budget_base: 30.0,
            way_budget_factor: 4.0,
            clean_budget_base: 60.0,
            clean_budget_factor: 8.0,
            wait_time: 1.0,
            ambient_cap: 160,
        };
        p.validate()?;
        Ok(p)
    }

    /// A Khepera II: radius 35 mm, top speed 0.1 m/s (its typical cruise is 0.08).
    #[must_use]
    pub fn khepera_ii() -> Self {
        Self::new(0.035, 0.1).unwrap_or_else(|_| unreachable!("fixed valid numbers"))
    }

    /// The vacuum preset: radius 0.17 m, top speed 0.3 m/s.
    #[must_use]
    pub fn vacuum() -> Self {
        Self::new(0.17, 0.3).unwrap_or_else(|_| unreachable!("fixed valid numbers"))
    }

    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        if let Some(layout) = &self.layout {
            layout.validate()?;
        }
        let positive = [
            ("radius", self.radius),
            ("max_speed", self.max_speed),
            ("max_turn_rate", self.max_turn_rate),
            ("waypoint_radii", self.waypoint_radii),
            ("stuck_time", self.stuck_time),
            ("progress_radii", self.progress_radii),
            ("door_closed_time", self.door_closed_time),
            ("coverage_cell_radii", self.coverage_cell_radii),
            ("coverage_period", self.coverage_period),
        ];
        for (name, v) in positive {
            check(name, v, v > 0.0, "must be positive")?;
        }
        let non_negative = [
            ("door_probe", self.door_probe),
            ("occupied_range", self.occupied_range),
            ("way_budget_base", self.way_budget_base),
            ("way_budget_factor", self.way_budget_factor),
            ("clean_budget_base", self.clean_budget_base),
            ("clean_budget_factor", self.clean_budget_factor),
            ("wait_time", self.wait_time),
        ];
        for (name, v) in non_negative {
            check(name, v, v >= 0.0, "must be >= 0")?;
        }
        fraction("cruise_fraction", self.cruise_fraction)?;
        fraction("coverage_target", self.coverage_target)
    }

    fn cruise(&self) -> Real {
        self.cruise_fraction * self.max_speed
    }
}

/// One behaviour with its role.
struct Slot {
    role: Role,
    behaviour: Box<dyn Behaviour>,
}

/// The behaviour-based executor (paper §2): given an operator and its goal, it consults
/// the behaviours that operator activates (see [`Role::is_active_for`]), in priority
/// order, every tick; the arbiter makes one set-point of their opinions; it watches
/// progress and reports [`Status::Running`], [`Status::Succeeded`] or
/// [`Status::Failed`].
///
/// Success: `FindDoor` — within the goal's tolerance of the point inside the door's
/// circle; `TraverseDoor` — within tolerance of the far point; `GoTo` — inside the region
/// around the sector's centre; `Clean` — the coverage estimate reaches
/// [`ExecutorParams::coverage_target`]; `Wait` — its time is up. Failure: door closed,
/// stuck, timeout ([`Failure`]).
///
/// # Examples
///
/// ```
/// use rand::SeedableRng;
/// use sweep_behaviour::{Executor, ExecutorParams, Observation, Status};
/// use sweep_core::{Goal, Operator, Pose, VelocitySetPoint};
/// # #[derive(Debug)] struct Idle;
/// # impl sweep_core::CoverageStrategy for Idle {
/// #     fn name(&self) -> String { "idle".into() }
/// #     fn reset(&mut self) {}
/// #     fn command(&mut self, _: &sweep_core::CoveragePercept<'_>, _: &mut dyn rand_core::RngCore) -> VelocitySetPoint { VelocitySetPoint::STOP }
/// # }
/// let mut ex = Executor::new(ExecutorParams::vacuum(), Box::new(Idle)).unwrap();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// ex.start(Operator::Wait, Goal::Stop, 0.0).unwrap();
/// let obs = |t| Observation { proximity: &[0; 8], layout: sweep_core::SensorLayout::empty(), pose: Pose::default(), bumped: false, bump_bearing: None, time: t, dt: 0.05 };
/// let step = ex.step(&obs(0.05), &mut rng).unwrap();
/// assert_eq!((step.set_point, step.status), (VelocitySetPoint::STOP, Status::Running));
/// assert_eq!(ex.step(&obs(1.0), &mut rng).unwrap().status, Status::Succeeded);
/// ```
pub struct Executor {
    params: ExecutorParams,
    slots: Vec<Slot>,
    arbiter: Box<dyn Arbiter>,
    opinions: Vec<Option<VelocitySetPoint>>,
    ambient: Ambient,
    operator: Option<Operator>,
    goal: Goal,
    status: Status,
    started: Real,
    budget: Real,
    last_command: VelocitySetPoint,
    next_waypoint: usize,
    best: Real,
    last_progress: Real,
    door_held_since: Option<Real>,
    estimate: Option<CoverageEstimate>,
    /// The estimate of the last Clean, kept for a Clean of the same region.
    last_estimate: Option<CoverageEstimate>,
    coverage: Real,
    last_check: Real,
    last_pose: Option<Point2>,
    anchor: Option<Point2>,
}

impl std::fmt::Debug for Executor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Executor")
            .field(
                "behaviours",
                &self
                    .slots
                    .iter()
                    .map(|s| s.behaviour.name())
                    .collect::<Vec<_>>(),
            )
            .field("arbiter", &self.arbiter.name())
            .field("operator", &self.operator)
            .field("status", &self.status)
            .finish_non_exhaustive()
    }
}

impl Executor {
    /// The executor of the paper's design — six behaviours under a fixed-priority
    /// arbiter — with our six behaviours and their default parameters, in our priority
    /// order ([`Role::PRIORITY`]; the paper gives no order), covering with `coverage`,
    /// under the [`FixedPriority`] arbiter.
    ///
    /// # Errors
    ///
    /// As [`ExecutorParams::validate`].
    pub fn new(params: ExecutorParams, coverage: Box<dyn CoverageStrategy>) -> Result<Self, Error> {
        let cover = Cover::new(coverage, CoverParams::default())?;
        let behaviours: Vec<(Role, Box<dyn Behaviour>)> = vec![
            (Role::AvoidCollision, Box::new(AvoidCollision::default())),
            (Role::Escape, Box::new(Escape::default())),
            (Role::DoorTraversal, Box::new(DoorTraversal::default())),
            (Role::GoToPoint, Box::new(GoToPoint::default())),
            (Role::WallFollow, Box::new(WallFollow::default())),
            (Role::Cover, Box::new(cover)),
        ];
        Self::with_behaviours(params, behaviours, Box::new(FixedPriority))
    }

    /// An executor of your own behaviours, listed in priority order (highest first),
    /// each with the role that decides when it is consulted, under `arbiter`.
    ///
    /// # Errors
    ///
    /// As [`ExecutorParams::validate`].
    pub fn with_behaviours(
        params: ExecutorParams,
        behaviours: Vec<(Role, Box<dyn Behaviour>)>,
        arbiter: Box<dyn Arbiter>,
    ) -> Result<Self, Error> {
        params.validate()?;
        let n = behaviours.len();
        Ok(Self {
            ambient: Ambient::new(params.ambient_cap),
            params,
            slots: behaviours
                .into_iter()
                .map(|(role, behaviour)| Slot { role, behaviour })
                .collect(),
            arbiter,
            opinions: vec![None; n],
            operator: None,
            goal: Goal::Stop,
            status: Status::Idle,
            started: 0.0,
            budget: 0.0,
            last_command: VelocitySetPoint::STOP,
            next_waypoint: 0,
            best: Real::INFINITY,
            last_progress: 0.0,
            door_held_since: None,
            estimate: None,
            last_estimate: None,
            coverage: 0.0,
            last_check: Real::NEG_INFINITY,
            last_pose: None,
            anchor: None,
        })
    }

    /// Puts `behaviour` in the place of the first behaviour of `role` and returns that
    /// one; `None` (and nothing changes) when no behaviour has that role.
    pub fn replace(
        &mut self,
        role: Role,
        behaviour: Box<dyn Behaviour>,
    ) -> Option<Box<dyn Behaviour>> {
        let slot = self.slots.iter_mut().find(|s| s.role == role)?;
        Some(std::mem::replace(&mut slot.behaviour, behaviour))
    }

    /// Swaps the arbiter and returns the old one.
    pub fn set_arbiter(&mut self, arbiter: Box<dyn Arbiter>) -> Box<dyn Arbiter> {
        std::mem::replace(&mut self.arbiter, arbiter)
    }

    /// The behaviours' names and roles, in priority order.
    pub fn behaviours(&self) -> impl Iterator<Item = (Role, &str)> {
        self.slots.iter().map(|s| (s.role, s.behaviour.name()))
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &ExecutorParams {
        &self.params
    }

    /// The operator under way (or the last one), `None` before the first.
    #[must_use]
    pub fn operator(&self) -> Option<Operator> {
        self.operator
    }

    /// The current goal.
    #[must_use]
    pub fn goal(&self) -> &Goal {
        &self.goal
    }

    /// The status after the last tick.
    #[must_use]
    pub fn status(&self) -> Status {
        self.status
    }

    /// The operator's time budget (in seconds).
    #[must_use]
    pub fn budget(&self) -> Real {
        self.budget
    }

    /// The last coverage estimate of a Clean (0 otherwise).
    #[must_use]
    pub fn coverage(&self) -> Real {
        self.coverage
    }

    /// The coverage grid of the current (or last) Clean.
    #[must_use]
    pub fn coverage_estimate(&self) -> Option<&CoverageEstimate> {
        self.estimate.as_ref()
    }

    /// The default budget (in seconds) of `goal` for a robot at `pose`.
    #[must_use]
    pub fn default_budget(&self, goal: &Goal, pose: &Pose) -> Real {
        let p = &self.params;
        let here = pose.position();
        let way = |points: &[Point2]| -> Real {
            let mut length = 0.0;
            let mut at = here;
            for &q in points {
                length += (q - at).norm();
                at = q;
            }
            p.way_budget_base + p.way_budget_factor * length / p.cruise()
        };
        let budget = match goal {
            Goal::Stop => p.wait_time,
            Goal::Reach { waypoints, .. } | Goal::ReachRegion { waypoints, .. } => way(waypoints),
            Goal::PassDoor { from, to, .. } => way(&[*from, *to]),
            Goal::Cover { region, cells } => {
                let area = cells.as_ref().map_or(region.area(), |c| c.area());
                let pass = area / (2.0 * p.radius * p.cruise());
                p.clean_budget_base + p.clean_budget_factor * pass
            }
        };
        if budget.is_finite() {
            budget
        } else {
            Real::MAX
        }
    }

    /// Starts `operator` toward `goal` at `time`, with the default budget for a robot at
    /// `pose`. Every behaviour is reset.
    ///
    /// # Errors
    ///
    /// As [`Executor::start_with_budget`].
    pub fn start_at(
        &mut self,
        operator: Operator,
        goal: Goal,
        pose: &Pose,
        time: Real,
    ) -> Result<(), Error> {
        let budget = self.default_budget(&goal, pose);
        self.start_with_budget(operator, goal, time, budget)
    }

    /// Starts `operator` toward `goal` at `time`, with the default budget measured from
    /// the goal's first point (use [`Executor::start_at`] to count the way from the
    /// robot).
    ///
    /// # Errors
    ///
    /// As [`Executor::start_with_budget`].
    pub fn start(&mut self, operator: Operator, goal: Goal, time: Real) -> Result<(), Error> {
        let from = match &goal {
            Goal::Reach { waypoints, .. } | Goal::ReachRegion { waypoints, .. } => {
                waypoints.first().copied()
            }
            Goal::PassDoor { from, .. } => Some(*from),
            _ => None,
        }
        .unwrap_or_else(Point2::origin);
        let budget = self.default_budget(&goal, &Pose::new(from.x, from.y, 0.0));
        self.start_with_budget(operator, goal, time, budget)
    }

    /// Starts `operator` toward `goal` at `time` with a budget of `budget` seconds.
    ///
    /// # Errors
    ///
    /// [`Error::Goal`] for a goal with a bad number, [`Error::GoalMismatch`] for a goal
    /// of another kind than the operator needs (`FindDoor`: reach; `TraverseDoor`: pass
    /// door; `GoTo`: reach region or reach; Wait: stop; Clean: cover),
    /// [`Error::InvalidParameter`] for a bad time or budget. The executor is unchanged.
    pub fn start_with_budget(
        &mut self,
        operator: Operator,
        goal: Goal,
        time: Real,
        budget: Real,
    ) -> Result<(), Error> {
        check("start time", time, true, "must be finite")?;
        non_negative("budget", budget)?;
        goal.validate()?;
        let fits = matches!(
            (operator, &goal),
            (Operator::FindDoor(_), Goal::Reach { .. })
                | (Operator::TraverseDoor(..), Goal::PassDoor { .. })
                | (
                    Operator::GoTo(..),
                    Goal::ReachRegion { .. } | Goal::Reach { .. }
                )
                | (Operator::Wait, Goal::Stop)
                | (Operator::Clean(_), Goal::Cover { .. })
        );
        if !fits {
            return Err(Error::GoalMismatch { operator });
        }
        // A Clean of the region the last Clean covered goes on from its estimate (a
        // Clean that failed and is tried again does not forget what it swept).
        if let Some(e) = self.estimate.take() {
            self.last_estimate = Some(e);
        }
        let same_region = |e: &CoverageEstimate| {
            matches!(&goal, Goal::Cover { region, cells }
                if e.region() == region && e.cells_inside() == cells.as_ref())
        };
        let kept = if self.last_estimate.as_ref().is_some_and(same_region) {
            self.last_estimate.take()
        } else {
            None
        };
        self.estimate = match (&goal, kept) {
            (Goal::Cover { .. }, Some(e)) => Some(e),
            (Goal::Cover { region, cells }, None) => {
                let cell = self.params.coverage_cell_radii * self.params.radius;
                Some(match cells {
                    Some(c) => {
                        CoverageEstimate::within(*region, c.clone(), cell, self.params.radius)?
                    }
                    None => CoverageEstimate::new(*region, cell, self.params.radius)?,
                })
            }
            _ => None,
        };
        for s in &mut self.slots {
            s.behaviour.reset();
        }
        self.operator = Some(operator);
        self.goal = goal;
        self.status = Status::Running;
        self.started = time;
        self.budget = budget;
        self.next_waypoint = 0;
        self.best = Real::INFINITY;
        self.last_progress = time;
        self.door_held_since = None;
        self.coverage = 0.0;
        self.last_check = Real::NEG_INFINITY;
        self.last_pose = None;
        self.anchor = None;
        Ok(())
    }

    /// One control tick: the set-point for the robot and the operator's status.
    ///
    /// Once the operator is over (or before the first), the set-point is stop.
    ///
    /// # Errors
    ///
    /// [`Error::BadObservation`] for a non-finite pose or time, or a time step that is
    /// not positive: stop the robot. The executor's state is unchanged.
    pub fn step(&mut self, obs: &Observation<'_>, rng: &mut dyn RngCore) -> Result<Step, Error> {
        for (what, v) in [
            ("pose x", obs.pose.x),
            ("pose y", obs.pose.y),
            ("pose theta", obs.pose.theta),
            ("time", obs.time),
            ("time step", obs.dt),
        ] {
            if !v.is_finite() {
                return Err(Error::BadObservation { what, value: v });
            }
        }
        if obs.dt <= 0.0 {
            return Err(Error::BadObservation {
                what: "time step",
                value: obs.dt,
            });
        }
        let stop = |status| Step {
            set_point: VelocitySetPoint::STOP,
            status,
            winner: None,
        };
        let Some(operator) = self.operator else {
            return Ok(stop(self.status));
        };
        if self.status.is_finished() {
            self.last_command = VelocitySetPoint::STOP;
            return Ok(stop(self.status));
        }
        // The override is taken out for the tick, so that the behaviours can borrow it
        // while the executor changes.
        let own = self.params.layout.take();
        let step = self.decide(operator, obs, own.as_ref().unwrap_or(obs.layout), rng);
        self.params.layout = own;
        Ok(step)
    }

    /// The tick of a running operator, with the sensors read through `layout`.
    fn decide(
        &mut self,
        operator: Operator,
        obs: &Observation<'_>,
        layout: &SensorLayout,
        rng: &mut dyn RngCore,
    ) -> Step {
        let stop = |status| Step {
            set_point: VelocitySetPoint::STOP,
            status,
            winner: None,
        };
        self.ambient.update(obs.proximity);
        self.watch_coverage(obs, layout);
        if let Some(status) = self.judge(obs, layout) {
            self.status = status;
            self.last_command = VelocitySetPoint::STOP;
            return stop(status);
        }
        let kind = operator.kind();
        let percept = BehaviourPercept {
            proximity: obs.proximity,
            layout,
            pose: obs.pose,
            bumped: obs.bumped,
            bump_bearing: obs.bump_bearing.filter(|b| b.is_finite()),
            time: obs.time,
            dt: obs.dt,
            goal: &self.goal,
            radius: self.params.radius,
            max_speed: self.params.max_speed,
            last_command: self.last_command,
        };
        for (slot, opinion) in self.slots.iter_mut().zip(self.opinions.iter_mut()) {
            *opinion = if slot.role.is_active_for(kind) {
                slot.behaviour.opinion(&percept, rng)
            } else {
                None
            };
        }
        let decision = self.arbiter.arbitrate(&self.opinions);
        let v = decision.set_point;
        let set_point = if v.linear.is_finite() && v.angular.is_finite() {
            let (m, w) = (self.params.max_speed, self.params.max_turn_rate);
            VelocitySetPoint::new(v.linear.clamp(-m, m), v.angular.clamp(-w, w))
        } else {
            VelocitySetPoint::STOP
        };
        self.last_command = set_point;
        Step {
            set_point,
            status: self.status,
            winner: decision
                .winner
                .and_then(|i| self.slots.get(i))
                .map(|s| s.role),
        }
    }

    /// Updates the coverage grid of a Clean.
    fn watch_coverage(&mut self, obs: &Observation<'_>, layout: &SensorLayout) {
        let Some(estimate) = &mut self.estimate else {
            return;
        };
        let p = &self.params;
        let here = obs.pose.position();
        estimate.sweep(self.last_pose.unwrap_or(here), here);
        self.last_pose = Some(here);
        let r = p.radius;
        for (i, sensor) in layout.sensors().iter().enumerate() {
            let bearing = sensor.bearing;
            if self.ambient.level(obs.proximity, i) >= p.occupied_level {
                let local = Point2::new(
                    (r + p.occupied_range) * bearing.cos(),
                    (r + p.occupied_range) * bearing.sin(),
                );
                estimate.mark_occupied(obs.pose.transform_point(&local));
            }
        }
        if obs.bumped {
            let b = obs.bump_bearing.filter(|b| b.is_finite()).unwrap_or(0.0);
            let d = r + 0.5 * p.coverage_cell_radii * r;
            estimate.mark_occupied(
                obs.pose
                    .transform_point(&Point2::new(d * b.cos(), d * b.sin())),
            );
        }
        if obs.time - self.last_check >= p.coverage_period {
            self.last_check = obs.time;
            self.coverage = estimate.coverage(here);
        }
    }

    /// Success, failure, or `None` to go on.
    fn judge(&mut self, obs: &Observation<'_>, layout: &SensorLayout) -> Option<Status> {
        let p = &self.params;
        let here = obs.pose.position();
        let elapsed = obs.time - self.started;
        if matches!(self.goal, Goal::Stop) {
            return (elapsed >= self.budget).then_some(Status::Succeeded);
        }
        let way_step = p.progress_radii * p.radius;
        let wp_tol = p.waypoint_radii * p.radius;
        let (done, remaining, step) = match &self.goal {
            Goal::Stop => unreachable!("handled above"),
            Goal::Reach {
                waypoints,
                tolerance,
            } => {
                let last = waypoints.len() - 1;
                let done = (waypoints[last] - here).norm() <= *tolerance;
                (
                    done,
                    remaining_way(&mut self.next_waypoint, wp_tol, waypoints, here),
                    way_step,
                )
            }
            Goal::ReachRegion { region, waypoints } => (
                region.contains(&here),
                remaining_way(&mut self.next_waypoint, wp_tol, waypoints, here),
                way_step,
            ),
            Goal::PassDoor { to, tolerance, .. } => {
                let d = (to - here).norm();
                (d <= *tolerance, d, way_step)
            }
            Goal::Cover { .. } => {
                // Progress on a Clean is moving: the strategy decides where.
                let anchor = *self.anchor.get_or_insert(here);
                let moved = (here - anchor).norm();
                if moved >= way_step {
                    self.anchor = Some(here);
                }
                (self.coverage >= p.coverage_target, -moved, way_step)
            }
        };
        if done {
            return Some(Status::Succeeded);
        }
        if elapsed >= self.budget {
            return Some(Status::Failed(Failure::Timeout));
        }
        let front = self.ambient.max_level(obs.proximity, layout.front());
        if door_held(&mut self.door_held_since, p, front, &self.goal, obs) {
            return Some(Status::Failed(Failure::DoorClosed));
        }
        if matches!(self.goal, Goal::Cover { .. }) {
            if remaining <= -step {
                self.last_progress = obs.time;
            }
        } else if remaining <= self.best - step || !self.best.is_finite() {
            self.best = remaining;
            self.last_progress = obs.time;
        }
        if obs.time - self.last_progress > p.stuck_time {
            return Some(Status::Failed(Failure::Stuck));
        }
        None
    }
}

/// The length of the way left along `waypoints` from `here`, passing the waypoints
/// within `tolerance` (`next` is the one being headed for).
fn remaining_way(next: &mut usize, tolerance: Real, waypoints: &[Point2], here: Point2) -> Real {
    let last = waypoints.len() - 1;
    while *next < last && (waypoints[*next] - here).norm() <= tolerance {
        *next += 1;
    }
    let k = (*next).min(last);
    let rest: Real = waypoints[k..]
        .windows(2)
        .map(|w| (w[1] - w[0]).norm())
        .sum();
    (waypoints[k] - here).norm() + rest
}

/// Whether the robot has been held at the door of a pass-door goal for long enough.
fn door_held(
    held_since: &mut Option<Real>,
    p: &ExecutorParams,
    front: u16,
    goal: &Goal,
    obs: &Observation<'_>,
) -> bool {
    let Goal::PassDoor { door, from, to, .. } = goal else {
        return false;
    };
    let axis = to - from;
    let n = axis / axis.norm();
    let rel = obs.pose.position() - door.centre;
    let s = rel.dot(&n);
    let lateral = rel.dot(&Vector2::new(-n.y, n.x));
    let facing = obs.pose.heading().dot(&n) >= std::f64::consts::FRAC_1_SQRT_2;
    let at_door = s < 0.0 && s > -(p.radius + p.door_probe) && lateral.abs() < door.radius;
    let bumped_ahead = obs.bumped
        && obs
            .bump_bearing
            .is_none_or(|b| b.abs() < std::f64::consts::FRAC_PI_3);
    if at_door && facing && (front >= p.door_blocked_level || bumped_ahead) {
        let since = *held_since.get_or_insert(obs.time);
        obs.time - since >= p.door_closed_time
    } else {
        *held_since = None;
        false
    }
}
