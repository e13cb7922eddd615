//! How a mission is run: the step, the seed, the localisation layer, the executor's
//! parameters, the coverage target, doors, limits, outputs and the power model. Every
//! default is a `pub const` of this module, which the docs cite.

use crate::localisation::LocalisationParams;
use serde::{Deserialize, Serialize};
use sweep_behaviour::ExecutorParams;
use sweep_core::Real;

/// The default step (in seconds): 50 Hz control, as the paper's robots.
pub const DEFAULT_DT: Real = 0.02;
/// The default coverage a robot's own estimate must reach to end a `Clean`.
pub const DEFAULT_CLEAN_TARGET: Real = 0.98;
/// The default cell of the ground-truth coverage grid (in meters).
pub const DEFAULT_COVERAGE_CELL: Real = 0.02;
/// The default limit of simulated time (in seconds).
pub const DEFAULT_MAX_SECONDS: Real = 20_000.0;
/// The default period of animation frames (in seconds).
pub const DEFAULT_FRAME_EVERY: Real = 0.5;
/// The default number of failures in a row after which an operator's target is given up.
pub const DEFAULT_GIVE_UP_AFTER: usize = 3;

/// How many times, by default, the team tries again the doors it gave up on (see
/// [`MissionConfig::door_retries`]).
pub const DEFAULT_DOOR_RETRIES: usize = 1;
/// How many times, by default, the team tries again the rooms it gave up on (see
/// [`MissionConfig::room_retries`]).
pub const DEFAULT_ROOM_RETRIES: usize = 1;
/// The most robot poses the animation frames of a mission hold (frames × robots): past
/// it every other frame is dropped and frames are taken half as often, so memory stays
/// bounded however long the run (250,000 poses ≈ 6 MB, plus the labels ≈ 14 MB; a
/// team of three keeps every frame of 20,000 s).
pub const MAX_FRAME_POSES: usize = 250_000;

/// How often the planner is asked again while every robot waits (in seconds).
pub const IDLE_REPLAN_EVERY: Real = 5.0;

/// How many robots one step's planning round is for, by default (see
/// [`MissionConfig::round_every_steps`]): a team of up to this many is planned again in
/// the step after any of its robots finished or failed; a larger one at most every
/// ⌈robots / this⌉ steps.
pub const ROBOTS_PER_ROUND_STEP: usize = 100;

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

/// How a mission is run (the robots themselves come from the builder's robot factory).
///
/// # Examples
///
/// ```
/// use sweep_sim::mission::MissionConfig;
/// let mut config = MissionConfig::default();
/// config.seed = 7;
/// config.frame_every = 0.0; // no animation frames
/// assert_eq!(config.dt, sweep_sim::mission::DEFAULT_DT);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct MissionConfig {
    /// The step (in seconds). Default [`DEFAULT_DT`].
    pub dt: Real,
    /// The seed of everything random the mission draws: doors (unless given), fixes,
    /// behaviours. The robots' own noise is seeded by the robot factory. Default 0.
    pub seed: u64,
    /// The localisation layer. Default [`LocalisationParams::default`].
    pub localisation: LocalisationParams,
    /// The executor's parameters; `None` = [`ExecutorParams::new`] for the robot's
    /// radius and top speed, with `clean_target` as its coverage target. Default `None`.
    pub executor: Option<ExecutorParams>,
    /// The coverage a robot's own estimate must reach to end a `Clean` when `executor` is
    /// `None`. Default [`DEFAULT_CLEAN_TARGET`]: the estimate (coarse cells of half a body
    /// radius, counted swept when their centre is, on a noisy pose) runs a few points
    /// above the truth.
    pub clean_target: Real,
    /// When `executor` is `None`: a `Clean` at `clean_target` goes on while its covering
    /// strategy still has work it planned (the lanes' lanes left;
    /// `ExecutorParams::wait_for_planned_work`). Default `false`: on the office's seeds
    /// 0-39 it leaves every sector ≥ 95 % on all 40 runs, at a median of 1,308 s against
    /// 1,115 s (docs/experiments.md).
    #[serde(default)]
    pub clean_waits_for_plan: bool,
    /// Which doors are open on the floor, by door index; `None` = sampled from each
    /// door's probability of being open with the seed. Default `None`.
    pub doors_open: Option<Vec<bool>>,
    /// Whether the start sectors count as cleaned (the paper's `M_V = X_init`); a
    /// physical run cleans them too. Default `false`.
    pub starts_cleaned: bool,
    /// The coverage grid's cell (in meters). Default [`DEFAULT_COVERAGE_CELL`].
    pub coverage_cell: Real,
    /// Give up after this much simulated time (in seconds). Default
    /// [`DEFAULT_MAX_SECONDS`].
    pub max_seconds: Real,
    /// How often an animation frame is recorded (in seconds; 0 = never). Default
    /// [`DEFAULT_FRAME_EVERY`]. A long run takes them less often (see
    /// `max_frame_poses`).
    pub frame_every: Real,
    /// After this many failures in a row of one robot, the operator's target is given up
    /// (a door taken as closed, a sector as cleaned as far as it goes, a robot that cannot
    /// move as broken down). Default [`DEFAULT_GIVE_UP_AFTER`].
    pub give_up_after: usize,
    /// How many times the team tries again the doors it gave up on: a door taken as
    /// closed only because robots failed to get through it `give_up_after` times (not
    /// seen closed) becomes unknown again once nothing else is left to do, so the
    /// sectors behind it are planned for once more (a door held by another robot, a
    /// doorway that needs a better approach). Each round of retries counts one; 0 = a
    /// door given up on stays closed. Default [`DEFAULT_DOOR_RETRIES`].
    pub door_retries: usize,
    /// How many times the team tries again the rooms it gave up on: a sector counted
    /// cleaned "as far as it goes" only because `Clean`s of it failed `give_up_after`
    /// times in a row (a robot wedged among furniture the way its lanes led it, whose
    /// next `Clean`s started in the same pocket) is dirty again once nothing else is
    /// left to do, after the doors' retries, so a robot comes to it once more through a
    /// door. Each round of retries counts one; 0 = a room given up on stays given up.
    /// Default [`DEFAULT_ROOM_RETRIES`].
    #[serde(default = "default_room_retries")]
    pub room_retries: usize,
    /// The power model.
    pub power: PowerModel,
    /// The speed (in m/s) a robot cleans at, for the physical bound of the report
    /// ([`crate::mission::MissionReport::bound_seconds`]); `None` = each robot's top
    /// wheel speed. Default `None`; [`crate::mission::MissionBuilder::paper_office`] sets
    /// the default `Clean`'s speed, [`crate::mission::DEFAULT_CRUISE_SPEED`].
    pub cleaning_speed: Option<Real>,
    /// The most robot poses the animation frames hold (frames × robots). Default
    /// [`MAX_FRAME_POSES`].
    pub max_frame_poses: usize,
    /// The fewest steps between two planning rounds (at least 1): a robot whose
    /// operator ended in between waits for the next round, with the others whose
    /// operators ended by then. `None` = ⌈robots / [`ROBOTS_PER_ROUND_STEP`]⌉, so a
    /// team of up to 100 robots is planned again in the step after any operator ended,
    /// and 1,000 robots (whose operators end in almost every other step, each round a
    /// plan over every dirty goal) at most every 10 steps. Default `None`.
    #[serde(default)]
    pub round_every_steps: Option<u64>,
}

/// [`MissionConfig::room_retries`]' default, for configurations written before it
/// existed.
fn default_room_retries() -> usize {
    DEFAULT_ROOM_RETRIES
}

impl Default for MissionConfig {
    fn default() -> Self {
        Self {
            dt: DEFAULT_DT,
            seed: 0,
            localisation: LocalisationParams::default(),
            executor: None,
            clean_target: DEFAULT_CLEAN_TARGET,
            clean_waits_for_plan: false,
            doors_open: None,
            starts_cleaned: false,
            coverage_cell: DEFAULT_COVERAGE_CELL,
            max_seconds: DEFAULT_MAX_SECONDS,
            frame_every: DEFAULT_FRAME_EVERY,
            give_up_after: DEFAULT_GIVE_UP_AFTER,
            door_retries: DEFAULT_DOOR_RETRIES,
            room_retries: DEFAULT_ROOM_RETRIES,
            power: PowerModel::default(),
            cleaning_speed: None,
            max_frame_poses: MAX_FRAME_POSES,
            round_every_steps: None,
        }
    }
}

impl MissionConfig {
    /// Checks the numbers.
    ///
    /// # Errors
    ///
    /// [`sweep_core::Error`] for a step, coverage cell or time limit that is not a
    /// positive (finite) number, or a bad localisation layer.
    pub fn validate(&self) -> Result<(), sweep_core::Error> {
        sweep_core::error::require_positive("time step", self.dt)?;
        sweep_core::error::require_positive("coverage cell", self.coverage_cell)?;
        sweep_core::error::require_finite("max seconds", self.max_seconds)?;
        self.localisation.validate()
    }
}
