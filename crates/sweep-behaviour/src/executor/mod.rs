//! The executor: runs one operator at a time on the behaviours, arbitrates every tick,
//! watches progress and reports success or failure to the planner.
//!
//! The [`Executor`] is here; the behaviours' [`Role`]s are in `role`, the
//! [`ExecutorParams`] in `params`, what a tick reads and reports ([`Observation`],
//! [`Step`], [`Status`], [`Failure`]) in `report`, and the watch on progress in
//! `progress`.

mod params;
mod progress;
mod report;
mod role;

pub use params::ExecutorParams;
pub use report::{Failure, Observation, Status, Step};
pub use role::Role;

use crate::arbiter::FixedPriority;
use crate::avoid::AvoidCollision;
use crate::cover::{Cover, CoverParams};
use crate::door::DoorTraversal;
use crate::error::{Error, check, non_negative};
use crate::escape::Escape;
use crate::estimate::CoverageEstimate;
use crate::go_to::GoToPoint;
use crate::wall::WallFollow;
use rand_core::RngCore;
use sweep_core::sensor::Ambient;
use sweep_core::{
    Arbiter, Behaviour, CoverageStrategy, Goal, Operator, Point2, Pose, Real, VelocitySetPoint,
};

/// One behaviour with its role.
pub(super) struct Slot {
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
/// #     fn name(&self) -> &str { "idle" }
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
                let pass = area / (2.0 * p.radius * p.clean_speed());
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
}
