//! The planner a mission runs by default, with the paper's one a constructor away.

use crate::error::Error;
use crate::one_step::OneStepNash;
use crate::time_aware::TimeAware;
use crate::time_cost::TimeCost;
use sweep_core::{Commitment, MissionState, Operator, Planner, Real, Topology};

/// One of the two one-step planners, chosen at run time (a command-line flag): the
/// time-aware planner, which balances the makespan ([`PlannerChoice::time`], the
/// mission's default), or the paper's planner with the progress fix
/// ([`PlannerChoice::paper`]).
///
/// # Examples
///
/// ```
/// use sweep_core::Planner;
/// use sweep_planner::PlannerChoice;
///
/// assert_eq!(PlannerChoice::paper().name(), "one-step Nash (team, assignment)");
/// assert_eq!(PlannerChoice::time().name(), "time-aware one-step");
/// assert_eq!(PlannerChoice::default(), PlannerChoice::time());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum PlannerChoice {
    /// The paper's one-step Nash planner.
    Paper(OneStepNash),
    /// The time-aware one-step planner.
    Time(TimeAware),
}

impl Default for PlannerChoice {
    fn default() -> Self {
        Self::time()
    }
}

impl PlannerChoice {
    /// The paper's planner: the team game of eq. 6–10 with the progress fix
    /// ([`crate::CostWeights::default`]), solved exactly.
    #[must_use]
    pub fn paper() -> Self {
        Self::Paper(OneStepNash::default())
    }

    /// The time-aware planner with the vacuum preset's rates ([`TimeCost::default`]).
    #[must_use]
    pub fn time() -> Self {
        Self::Time(TimeAware::default())
    }

    /// The time-aware planner for a robot sweeping `sweep_width` (in meters) at
    /// `speed` (in m/s), travelling at the same speed.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a width or speed that is not finite and > 0.
    pub fn time_for(sweep_width: Real, speed: Real) -> Result<Self, Error> {
        Ok(Self::Time(TimeAware::new(TimeCost::new(
            sweep_width,
            speed,
            speed,
        )?)))
    }
}

impl From<TimeAware> for PlannerChoice {
    fn from(planner: TimeAware) -> Self {
        Self::Time(planner)
    }
}

impl From<OneStepNash> for PlannerChoice {
    fn from(planner: OneStepNash) -> Self {
        Self::Paper(planner)
    }
}

impl Planner for PlannerChoice {
    type Error = Error;

    fn name(&self) -> &str {
        match self {
            Self::Paper(p) => p.name(),
            Self::Time(p) => p.name(),
        }
    }

    fn plan(&mut self, world: &dyn Topology, state: &MissionState) -> Result<Vec<Operator>, Error> {
        match self {
            Self::Paper(p) => p.plan(world, state),
            Self::Time(p) => p.plan(world, state),
        }
    }

    fn plan_committed(
        &mut self,
        world: &dyn Topology,
        state: &MissionState,
        commitments: &[Option<Commitment>],
    ) -> Result<Vec<Operator>, Error> {
        match self {
            Self::Paper(p) => p.plan_committed(world, state, commitments),
            Self::Time(p) => p.plan_committed(world, state, commitments),
        }
    }
}
