//! The paper's mission in sweep-world's [`World`] with Khepera-model robots, in one call:
//! [`run_hybrid`], a thin wrapper over the generic [`crate::mission::Mission`] kept for
//! the examples and for scripts written against it, and [`run_hybrid_split`], the same in
//! a world whose big sectors are split into parts ([`SplitSectors`]). New code builds a mission with
//! [`crate::mission::MissionBuilder`], which swaps any part.

use crate::error::Error;
use crate::localisation::LocalisationParams;
use crate::mission::{
    MissionBuilder, MissionConfig, MoveFurniture, split_furniture_mover, world_furniture_mover,
};
use crate::split::SplitSectors;
use serde::{Deserialize, Serialize};
use sweep_behaviour::ExecutorParams;
use sweep_core::{
    Arbiter, CoverageStrategy, DoorObservation, Geometry, Planner, Pose, Real, Topology,
};
use sweep_khepera::KheperaParams;
use sweep_world::World;

pub use crate::mission::{
    MissionEvent, MissionReport as HybridReport, OperatorRecord, Outcome, PowerModel, RobotReport,
    SectorReport,
};

/// How [`run_hybrid`] runs a mission: [`MissionConfig`]'s fields plus the robots'
/// parameters (all robots alike).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HybridConfig {
    /// The step (in seconds). Default [`crate::mission::DEFAULT_DT`].
    pub dt: Real,
    /// The seed of everything random: doors (unless given), robot noise, fixes,
    /// behaviours. Default 0.
    pub seed: u64,
    /// The robots (all alike). Default [`KheperaParams::vacuum`].
    pub robot: KheperaParams,
    /// The localisation layer. Default [`LocalisationParams::default`].
    pub localisation: LocalisationParams,
    /// As [`MissionConfig::executor`].
    pub executor: Option<ExecutorParams>,
    /// As [`MissionConfig::clean_target`].
    pub clean_target: Real,
    /// As [`MissionConfig::clean_waits_for_plan`].
    #[serde(default)]
    pub clean_waits_for_plan: bool,
    /// As [`MissionConfig::doors_open`].
    pub doors_open: Option<Vec<bool>>,
    /// As [`MissionConfig::starts_cleaned`].
    pub starts_cleaned: bool,
    /// As [`MissionConfig::coverage_cell`].
    pub coverage_cell: Real,
    /// As [`MissionConfig::max_seconds`].
    pub max_seconds: Real,
    /// As [`MissionConfig::frame_every`].
    pub frame_every: Real,
    /// As [`MissionConfig::give_up_after`].
    pub give_up_after: usize,
    /// The power model.
    pub power: PowerModel,
    /// As [`MissionConfig::cleaning_speed`].
    pub cleaning_speed: Option<Real>,
    /// The arbiter of every robot's executor. Default [`ArbiterChoice::FixedPriority`],
    /// the paper's.
    #[serde(default)]
    pub arbiter: ArbiterChoice,
    /// As [`MissionConfig::round_every_steps`].
    #[serde(default)]
    pub round_every_steps: Option<u64>,
}

/// The arbiter [`run_hybrid`] gives every robot's executor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[non_exhaustive]
pub enum ArbiterChoice {
    /// The paper's fixed-priority arbiter ([`sweep_behaviour::FixedPriority`]).
    #[default]
    FixedPriority,
    /// Fixed priority, with the emergency stop's turn on the spot giving way to the next
    /// behaviour's ([`sweep_behaviour::TurnThroughPriority`]).
    TurnThrough,
}

impl ArbiterChoice {
    /// A new arbiter of this kind.
    #[must_use]
    pub fn make(self) -> Box<dyn Arbiter> {
        match self {
            Self::FixedPriority => Box::new(sweep_behaviour::FixedPriority),
            Self::TurnThrough => Box::new(sweep_behaviour::TurnThroughPriority),
        }
    }
}

impl Default for HybridConfig {
    fn default() -> Self {
        let m = MissionConfig::default();
        Self {
            dt: m.dt,
            seed: m.seed,
            robot: KheperaParams::vacuum(),
            localisation: m.localisation,
            executor: m.executor,
            clean_target: m.clean_target,
            clean_waits_for_plan: m.clean_waits_for_plan,
            doors_open: m.doors_open,
            starts_cleaned: m.starts_cleaned,
            coverage_cell: m.coverage_cell,
            max_seconds: m.max_seconds,
            frame_every: m.frame_every,
            give_up_after: m.give_up_after,
            power: m.power,
            cleaning_speed: m.cleaning_speed,
            arbiter: ArbiterChoice::default(),
            round_every_steps: m.round_every_steps,
        }
    }
}

impl HybridConfig {
    /// The mission's part of the configuration.
    #[must_use]
    pub fn mission(&self) -> MissionConfig {
        MissionConfig {
            dt: self.dt,
            seed: self.seed,
            localisation: self.localisation,
            executor: self.executor.clone(),
            clean_target: self.clean_target,
            clean_waits_for_plan: self.clean_waits_for_plan,
            doors_open: self.doors_open.clone(),
            starts_cleaned: self.starts_cleaned,
            coverage_cell: self.coverage_cell,
            max_seconds: self.max_seconds,
            frame_every: self.frame_every,
            give_up_after: self.give_up_after,
            power: self.power,
            cleaning_speed: self.cleaning_speed,
            round_every_steps: self.round_every_steps,
            ..MissionConfig::default()
        }
    }
}

/// Makes the coverage strategy a robot runs for `Clean(S)`.
pub type MakeCoverage = dyn Fn(usize) -> Box<dyn CoverageStrategy>;

/// Runs the paper's cleaning mission on `world` with one Khepera-model robot of
/// `config.robot` per start pose, to the end.
///
/// `planner` plans on the map (a copy of `world` whose doors are unknown);
/// `make_coverage(robot)` gives each robot's coverage strategy for `Clean`.
///
/// # Errors
///
/// As [`MissionBuilder::build`] and [`crate::mission::Mission::step`].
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
    let world = (world.clone(), world_furniture_mover());
    run_in(world, planner, starts, make_coverage, events, config)
}

/// [`run_hybrid`] in `world` with its big sectors split into parts
/// ([`SplitSectors`]): the planner shares a big room between robots, each part a sector
/// of its own, joined to the next by `GoTo`.
///
/// # Errors
///
/// As [`run_hybrid`].
pub fn run_hybrid_split<P>(
    world: &SplitSectors<World>,
    planner: &mut P,
    starts: &[Pose],
    make_coverage: &MakeCoverage,
    events: &[MissionEvent],
    config: &HybridConfig,
) -> Result<HybridReport, Error>
where
    P: Planner + ?Sized,
{
    let world = (world.clone(), split_furniture_mover());
    run_in(world, planner, starts, make_coverage, events, config)
}

/// [`run_hybrid`] in any world with its furniture mover.
fn run_in<W, P>(
    (world, mover): (W, MoveFurniture<W>),
    planner: &mut P,
    starts: &[Pose],
    make_coverage: &MakeCoverage,
    events: &[MissionEvent],
    config: &HybridConfig,
) -> Result<HybridReport, Error>
where
    W: Topology + Geometry + DoorObservation + Clone,
    P: Planner + ?Sized,
{
    let arbiter = config.arbiter;
    let mut strategies: Vec<Option<Box<dyn CoverageStrategy>>> =
        (0..starts.len()).map(|i| Some(make_coverage(i))).collect();
    let robots = crate::sim::khepera_factory(config.robot.clone());
    let mission = MissionBuilder::new(world, planner, robots)
        .furniture_mover(mover)
        .starts(starts.to_vec())
        .coverage(move |i| {
            strategies
                .get_mut(i)
                .and_then(Option::take)
                .unwrap_or_else(|| Box::new(sweep_coverage::RandomWalk::default()))
        })
        .events(events.iter().cloned())
        .config(config.mission())
        .arbiter(move |_| arbiter.make())
        .build()?;
    mission.run()
}
