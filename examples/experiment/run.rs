//! Running the grid of a spec: the worlds are loaded once, then each run is one mission
//! (sweep-sim's `Mission`, stepped to its end) and one JSON line.

use crate::spec::{
    MissionOptions, PlannerName, RobotKind, RunId, Spec, SpecError, WorldEntry, WorldKind,
};
use serde::{Deserialize, Serialize};
use std::path::Path;
use sweep::core::{Planner, Pose, Real, SectorId, Topology};
use sweep::khepera::KheperaParams;
use sweep::map::{SegmentedMap, free_start_poses, load_ros_map, segmenter_by_name};
use sweep::planner::{Greedy, OneStepNash, Optimal, RecedingHorizon};
use sweep::sim::localisation::LocalisationParams;
use sweep::sim::mission::{
    Mission, MissionBuilder, MissionConfig, MoveFurniture, free_starts, world_furniture_mover,
};
use sweep::world::{OfficeGenerator, World};

/// What one run did: one line of the output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct RunLine {
    /// The run's number in the grid (from 0).
    pub(crate) index: u64,
    /// The world's name.
    pub(crate) world: String,
    /// The coverage strategy of `Clean`.
    pub(crate) strategy: String,
    /// The planner.
    pub(crate) planner: String,
    /// The mission's seed.
    pub(crate) seed: u64,
    /// Robots in the mission.
    pub(crate) robots: usize,
    /// Whether every reachable goal sector was cleaned before `max_seconds`.
    pub(crate) completed: bool,
    /// Simulated time at the end (in seconds).
    pub(crate) sim_seconds: Real,
    /// `sim_seconds` of a completed run, `null` otherwise.
    pub(crate) makespan_s: Option<Real>,
    /// The physical bound of the makespan (in seconds; see `MissionReport`).
    pub(crate) bound_s: Real,
    /// `sim_seconds / bound_s`.
    pub(crate) makespan_ratio: Real,
    /// Goal sectors the planner counts cleaned ÷ goal sectors.
    pub(crate) cleaned_fraction: Real,
    /// Free floor swept ÷ free floor (the coverage grid over the whole world).
    pub(crate) coverage: Real,
    /// Swept floor swept more than once ÷ swept floor.
    pub(crate) redundancy: Real,
    /// Planning rounds.
    pub(crate) rounds: usize,
    /// Operators that failed, over all robots.
    pub(crate) failures: usize,
    /// Goal sectors no working robot could reach.
    pub(crate) unreachable: Vec<String>,
    /// Seconds between two samples.
    pub(crate) sample_every_s: Real,
    /// `coverage` at 0, `sample_every_s`, 2 `sample_every_s`, … up to the end.
    pub(crate) coverage_samples: Vec<Real>,
    /// `cleaned_fraction` at the same times.
    pub(crate) cleaned_samples: Vec<Real>,
    /// Wall-clock seconds the run took (the only field that differs between two runs
    /// of one seed).
    pub(crate) wall_s: Real,
}

/// A world of the grid, loaded.
pub(crate) enum Loaded {
    /// A sweep-world world (the office, a world file, a generated office).
    World(Box<World>),
    /// A segmented occupancy-grid map.
    Map(Box<SegmentedMap>),
}

impl core::fmt::Debug for Loaded {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::World(w) => write!(f, "World({} sectors)", w.sector_count()),
            Self::Map(m) => write!(f, "Map({} sectors)", m.sector_count()),
        }
    }
}

/// Loads world `index` of a spec whose file lies in `dir`.
///
/// # Errors
///
/// [`SpecError::Field`] naming `worlds[index]` and what failed.
pub(crate) fn load_world(
    entry: &WorldEntry,
    index: usize,
    dir: &Path,
) -> Result<Loaded, SpecError> {
    let field = |f: &str| format!("worlds[{index}].{f}");
    let path = entry.path.as_ref().map(|p| dir.join(p));
    match entry.kind {
        WorldKind::Office => Ok(Loaded::World(Box::new(World::paper_office()))),
        WorldKind::World => {
            let path = path.unwrap_or_default();
            World::load(&path)
                .map(|w| Loaded::World(Box::new(w)))
                .map_err(|e| SpecError::field(field("path"), format!("{}: {e}", path.display())))
        }
        WorldKind::Generated => {
            let sectors = entry.sectors.unwrap_or(1) as usize;
            OfficeGenerator::new(sectors, entry.seed.unwrap_or(1))
                .generate()
                .map(|w| Loaded::World(Box::new(w)))
                .map_err(|e| SpecError::field(field("sectors"), e.to_string()))
        }
        WorldKind::Map => {
            let path = path.unwrap_or_default();
            let grid = load_ros_map(&path)
                .map_err(|e| SpecError::field(field("path"), format!("{}: {e}", path.display())))?;
            let method = entry.segmenter.as_deref().unwrap_or("voronoi");
            let segmenter = segmenter_by_name(method)
                .map_err(|e| SpecError::field(field("segmenter"), e.to_string()))?;
            let segmentation = segmenter
                .segment(&grid)
                .map_err(|e| SpecError::field(field("path"), format!("segmenting: {e}")))?;
            SegmentedMap::new(grid, &segmentation)
                .map(|m| Loaded::Map(Box::new(m)))
                .map_err(|e| SpecError::field(field("path"), format!("segmenting: {e}")))
        }
    }
}

/// The robots' parameters and cleaning speed (in m/s).
fn robot_of(kind: RobotKind) -> (KheperaParams, Real) {
    match kind {
        RobotKind::Vacuum => (KheperaParams::vacuum(), 0.25),
        RobotKind::Khepera => (KheperaParams::khepera_ii(), 0.08),
    }
}

/// The planner of a run.
type BoxedPlanner = Box<dyn Planner<Error = sweep::planner::Error>>;

/// A fresh planner of the kind named.
fn planner_of(name: PlannerName) -> BoxedPlanner {
    match name {
        PlannerName::OneStep => Box::new(OneStepNash::default()),
        PlannerName::Receding => Box::new(RecedingHorizon::new(1)),
        PlannerName::Optimal => Box::new(Optimal::default()),
        PlannerName::Greedy => Box::new(Greedy),
    }
}

/// Runs `id` of `spec` in `world` (loaded from `spec.worlds[id.world]`).
///
/// # Errors
///
/// No room for the robots' start poses, or a mission that fails to build or step, as a
/// message naming the run.
pub(crate) fn run_one(spec: &Spec, world: &Loaded, id: RunId) -> Result<RunLine, String> {
    let clock = std::time::Instant::now();
    let options = &spec.mission;
    let (params, cruise) = robot_of(options.robot);
    let radius = params.radius;
    let fail = |e: &dyn core::fmt::Display| format!("run {}: {e}", id.index);
    let mut line = match world {
        Loaded::World(w) => {
            let w: &World = w;
            let sectors = w.starts();
            if sectors.is_empty() {
                return Err(fail(&"the world has no start sectors"));
            }
            let n = options.robots.map_or(sectors.len(), |r| r as usize);
            let wanted: Vec<SectorId> = (0..n).map(|i| sectors[i % sectors.len()]).collect();
            let starts = free_starts(w, &wanted, radius).map_err(|e| fail(&e))?;
            mission(
                w,
                starts,
                Some(world_furniture_mover()),
                options,
                id,
                (params, cruise),
            )
        }
        Loaded::Map(m) => {
            let m: &SegmentedMap = m;
            let n = options.robots.map_or(3, |r| r as usize);
            let starts =
                free_start_poses(m.grid(), m, n, radius + 0.02, id.seed).map_err(|e| fail(&e))?;
            mission(m, starts, None, options, id, (params, cruise))
        }
    }
    .map_err(|e| fail(&e))?;
    line.world = spec.worlds[id.world].label();
    line.wall_s = clock.elapsed().as_secs_f64();
    Ok(line)
}

/// One mission in `world` from `starts`, stepped to its end, sampling coverage every
/// `options.sample_every` seconds.
fn mission<W>(
    world: &W,
    starts: Vec<Pose>,
    mover: Option<MoveFurniture<W>>,
    options: &MissionOptions,
    id: RunId,
    (params, cruise): (KheperaParams, Real),
) -> Result<RunLine, sweep::sim::Error>
where
    W: Topology + sweep::core::Geometry + sweep::core::DoorObservation + Clone,
{
    let mut config = MissionConfig::default();
    config.seed = id.seed;
    config.max_seconds = options.max_seconds;
    config.frame_every = 0.0;
    config.cleaning_speed = Some(cruise);
    if options.perfect_localisation {
        config.localisation = LocalisationParams::perfect();
    }
    let robots = starts.len();
    let make = sweep::sim::khepera_factory(params.clone());
    let strategy = id.strategy;
    let mut builder = MissionBuilder::new(world.clone(), planner_of(id.planner), make)
        .starts(starts)
        .coverage(move |_| strategy.make(cruise))
        .config(config);
    if let Some(mover) = mover {
        builder = builder.furniture_mover(mover);
    }
    let mut mission = builder.build()?;
    let every = options.sample_every;
    let (mut coverage_samples, mut cleaned_samples) = (Vec::new(), Vec::new());
    let mut next = 0u64;
    loop {
        // every sample time passed by the last step gets the state after it
        while next as Real * every <= mission.time() + 1e-9 {
            coverage_samples.push(mission.coverage().coverage());
            cleaned_samples.push(cleaned_fraction(&mission));
            next += 1;
        }
        if mission.is_finished() {
            break;
        }
        mission.step()?;
    }
    let cleaned = cleaned_fraction(&mission);
    let coverage = mission.coverage().coverage();
    let report = mission.into_report();
    Ok(RunLine {
        index: id.index,
        world: String::new(),
        strategy: id.strategy.name().to_owned(),
        planner: id.planner.name().to_owned(),
        seed: id.seed,
        robots,
        completed: report.completed,
        sim_seconds: report.sim_seconds,
        makespan_s: report.completed.then_some(report.sim_seconds),
        bound_s: report.bound_seconds,
        makespan_ratio: report.makespan_ratio,
        cleaned_fraction: cleaned,
        coverage,
        redundancy: report.redundancy,
        rounds: report.rounds,
        failures: report.robots.iter().map(|r| r.failures).sum(),
        unreachable: report.unreachable,
        sample_every_s: every,
        coverage_samples,
        cleaned_samples,
        wall_s: 0.0,
    })
}

/// Goal sectors cleaned ÷ goal sectors (1 with no goals).
fn cleaned_fraction<W, R, P>(mission: &Mission<W, R, P>) -> Real
where
    W: Topology + sweep::core::Geometry + sweep::core::DoorObservation + Clone,
    R: sweep::core::Robot,
    P: Planner,
{
    let state = mission.state();
    let goals = state.goal.iter().filter(|g| **g).count();
    if goals == 0 {
        return 1.0;
    }
    let cleaned = state
        .goal
        .iter()
        .zip(&state.cleaned)
        .filter(|(g, c)| **g && **c)
        .count();
    cleaned as Real / goals as Real
}
