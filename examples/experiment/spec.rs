//! The spec file of `experiment` (JSON): a grid of worlds × coverage strategies ×
//! planners × seeds, and the mission options every run shares. Runs are numbered from 0
//! with the seed varying fastest, then the planner, the strategy and the world.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The most runs one spec may name (a grid beyond it is refused before anything runs).
pub(crate) const MAX_RUNS: u64 = 10_000_000;
/// The most robots of one mission.
pub(crate) const MAX_ROBOTS: u64 = 1_000;
/// The longest mission (in simulated seconds): 11.6 days.
pub(crate) const MAX_SECONDS: f64 = 1e6;
/// The most coverage-over-time samples of one run.
pub(crate) const MAX_SAMPLES: f64 = 10_000.0;
/// The most sectors of a generated office.
pub(crate) const MAX_SECTORS: u64 = 100_000;

/// What is wrong with a spec file, naming the file or the field.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub(crate) enum SpecError {
    /// The file cannot be read.
    #[error("cannot read the spec {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a spec (bad JSON, an unknown or missing field, a wrong type).
    #[error("the spec {path} is not valid: {source}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What serde found, with the line and column.
        source: serde_json::Error,
    },
    /// A field has a value the experiment cannot run with.
    #[error("spec field `{field}`: {problem}")]
    Field {
        /// The field, e.g. `worlds[1].path` or `mission.max_seconds`.
        field: String,
        /// What is wrong with it.
        problem: String,
    },
}

impl SpecError {
    /// A [`SpecError::Field`].
    pub(crate) fn field(field: impl Into<String>, problem: impl Into<String>) -> Self {
        Self::Field {
            field: field.into(),
            problem: problem.into(),
        }
    }
}

/// A whole spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Spec {
    /// The worlds the missions run in (at least one).
    pub(crate) worlds: Vec<WorldEntry>,
    /// The coverage strategies of `Clean` (at least one).
    pub(crate) strategies: Vec<StrategyName>,
    /// The planners (at least one).
    pub(crate) planners: Vec<PlannerName>,
    /// The seeds of each (world, strategy, planner).
    pub(crate) seeds: Seeds,
    /// What every mission shares.
    #[serde(default)]
    pub(crate) mission: MissionOptions,
}

/// What kind of world an entry is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum WorldKind {
    /// The paper's office (`World::paper_office()`), 15 × 10 m.
    Office,
    /// A world JSON file (`path`, docs/world-format.md).
    World,
    /// A ROS map_server map (`path` to its YAML), segmented into rooms and doors.
    Map,
    /// An office from the library's generator (`sectors`, `seed`).
    Generated,
}

/// One world of the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct WorldEntry {
    /// What kind of world.
    pub(crate) kind: WorldKind,
    /// Its name in the output (default: the kind, or the file's stem).
    #[serde(default)]
    pub(crate) name: Option<String>,
    /// The file of a `world` or `map` (relative to the spec file's folder).
    #[serde(default)]
    pub(crate) path: Option<PathBuf>,
    /// The sectors of a `generated` office.
    #[serde(default)]
    pub(crate) sectors: Option<u64>,
    /// The seed of a `generated` office (default 1); the same world for every run.
    #[serde(default)]
    pub(crate) seed: Option<u64>,
    /// The segmentation method of a `map` (default `voronoi`).
    #[serde(default)]
    pub(crate) segmenter: Option<String>,
}

impl WorldEntry {
    /// The name of the world in the output lines and tables.
    pub(crate) fn label(&self) -> String {
        if let Some(name) = &self.name {
            return name.clone();
        }
        match (&self.kind, &self.path) {
            (WorldKind::World | WorldKind::Map, Some(p)) => p
                .file_stem()
                .map_or_else(|| p.display().to_string(), |s| s.to_string_lossy().into()),
            (WorldKind::Generated, _) => format!(
                "generated {} sectors, seed {}",
                self.sectors.unwrap_or(0),
                self.seed.unwrap_or(1)
            ),
            _ => "office".to_owned(),
        }
    }
}

/// The coverage strategy of `Clean` (shared with `office_sim --strategy`).
pub(crate) use crate::common::Strategy as StrategyName;

/// The planner of the mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum PlannerName {
    /// The one-step Nash planner (the default of the missions).
    OneStep,
    /// Receding horizon, H = 1, over the one-step planner.
    Receding,
    /// A* over joint states (exponential in the robots: small worlds only).
    Optimal,
    /// Each robot to its nearest uncleaned sector.
    Greedy,
}

impl PlannerName {
    /// Its name in the spec and the output.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::OneStep => "one_step",
            Self::Receding => "receding",
            Self::Optimal => "optimal",
            Self::Greedy => "greedy",
        }
    }
}

/// The seeds `first`, `first + 1`, …, `first + count - 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Seeds {
    /// The first seed (default 0).
    #[serde(default)]
    pub(crate) first: u64,
    /// How many (at least 1).
    pub(crate) count: u64,
}

/// The robots of a mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum RobotKind {
    /// A vacuum robot (`KheperaParams::vacuum`), cleaning at 250 mm/s.
    #[default]
    Vacuum,
    /// A Khepera II, cleaning at 80 mm/s.
    Khepera,
}

/// What every mission of the grid shares.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub(crate) struct MissionOptions {
    /// Robots per mission (default: one per start sector of a world; 3 on a map).
    pub(crate) robots: Option<u64>,
    /// The robots.
    pub(crate) robot: RobotKind,
    /// Give up after this many simulated seconds (default 3600).
    pub(crate) max_seconds: f64,
    /// Seconds between two coverage-over-time samples (default 10).
    pub(crate) sample_every: f64,
    /// The robots know their poses exactly (no localisation layer).
    pub(crate) perfect_localisation: bool,
}

impl Default for MissionOptions {
    fn default() -> Self {
        Self {
            robots: None,
            robot: RobotKind::Vacuum,
            max_seconds: 3600.0,
            sample_every: 10.0,
            perfect_localisation: false,
        }
    }
}

/// One run of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct RunId {
    /// Its number (from 0).
    pub(crate) index: u64,
    /// Index into `Spec::worlds`.
    pub(crate) world: usize,
    /// The strategy.
    pub(crate) strategy: StrategyName,
    /// The planner.
    pub(crate) planner: PlannerName,
    /// The seed.
    pub(crate) seed: u64,
}

/// `--shard K/N`: the runs whose index % N == K − 1 (K counts from 1, as Slurm's
/// `SLURM_ARRAY_TASK_ID` with `--array=1-N`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Shard {
    /// K, in 1..=N.
    pub(crate) k: u64,
    /// N ≥ 1.
    pub(crate) n: u64,
}

impl Shard {
    /// Every run.
    pub(crate) const ALL: Self = Self { k: 1, n: 1 };

    /// Whether run `index` is this shard's.
    pub(crate) fn holds(self, index: u64) -> bool {
        index % self.n == self.k - 1
    }
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let (k, n) = text
            .split_once('/')
            .ok_or(format!("{text}: expected K/N, e.g. 3/8"))?;
        let k: u64 = k.parse().map_err(|_| format!("{text}: bad K {k:?}"))?;
        let n: u64 = n.parse().map_err(|_| format!("{text}: bad N {n:?}"))?;
        if n == 0 || k == 0 || k > n {
            return Err(format!("{text}: need 1 <= K <= N"));
        }
        Ok(Self { k, n })
    }
}

impl Spec {
    /// Reads and checks the spec at `path`.
    pub(crate) fn load(path: &Path) -> Result<Self, SpecError> {
        let text = std::fs::read_to_string(path).map_err(|source| SpecError::Read {
            path: path.to_owned(),
            source,
        })?;
        Self::from_json(&text, path)
    }

    /// Parses and checks a spec; `path` names it in errors.
    pub(crate) fn from_json(text: &str, path: &Path) -> Result<Self, SpecError> {
        let spec: Self = serde_json::from_str(text).map_err(|source| SpecError::Parse {
            path: path.to_owned(),
            source,
        })?;
        spec.check()?;
        Ok(spec)
    }

    /// Checks the numbers and the world entries (not the files they name).
    fn check(&self) -> Result<(), SpecError> {
        for (list, len) in [
            ("worlds", self.worlds.len()),
            ("strategies", self.strategies.len()),
            ("planners", self.planners.len()),
        ] {
            if len == 0 {
                return Err(SpecError::field(list, "must name at least one"));
            }
        }
        for (i, w) in self.worlds.iter().enumerate() {
            let field = |f: &str| format!("worlds[{i}].{f}");
            let needs_path = matches!(w.kind, WorldKind::World | WorldKind::Map);
            if needs_path != w.path.is_some() {
                let problem = if needs_path {
                    "is required for this kind"
                } else {
                    "is only for kinds world and map"
                };
                return Err(SpecError::field(field("path"), problem));
            }
            match (w.kind, w.sectors) {
                (WorldKind::Generated, None) => {
                    return Err(SpecError::field(field("sectors"), "is required"));
                }
                (WorldKind::Generated, Some(s)) if s == 0 || s > MAX_SECTORS => {
                    return Err(SpecError::field(
                        field("sectors"),
                        format!("{s}: must be in 1..={MAX_SECTORS}"),
                    ));
                }
                (WorldKind::Generated, _) | (_, None) => {}
                (_, Some(_)) => {
                    return Err(SpecError::field(field("sectors"), "is only for generated"));
                }
            }
            if w.seed.is_some() && w.kind != WorldKind::Generated {
                return Err(SpecError::field(field("seed"), "is only for generated"));
            }
            if w.segmenter.is_some() && w.kind != WorldKind::Map {
                return Err(SpecError::field(field("segmenter"), "is only for map"));
            }
        }
        let labels: Vec<String> = self.worlds.iter().map(WorldEntry::label).collect();
        for (i, label) in labels.iter().enumerate() {
            if labels[..i].contains(label) {
                return Err(SpecError::field(
                    format!("worlds[{i}].name"),
                    format!("{label:?} names two worlds; give each a name"),
                ));
            }
        }
        if self.seeds.count == 0 {
            return Err(SpecError::field("seeds.count", "must be at least 1"));
        }
        if self.seeds.first.checked_add(self.seeds.count - 1).is_none() {
            return Err(SpecError::field("seeds.first", "first + count overflows"));
        }
        let m = &self.mission;
        if let Some(r) = m.robots.filter(|r| !(1..=MAX_ROBOTS).contains(r)) {
            return Err(SpecError::field(
                "mission.robots",
                format!("{r}: must be in 1..={MAX_ROBOTS}"),
            ));
        }
        if !(m.max_seconds.is_finite() && m.max_seconds > 0.0 && m.max_seconds <= MAX_SECONDS) {
            return Err(SpecError::field(
                "mission.max_seconds",
                format!("{}: must be > 0 and at most {MAX_SECONDS}", m.max_seconds),
            ));
        }
        if !(m.sample_every.is_finite()
            && m.sample_every > 0.0
            && m.max_seconds / m.sample_every <= MAX_SAMPLES)
        {
            return Err(SpecError::field(
                "mission.sample_every",
                format!(
                    "{}: must be > 0 and give at most {MAX_SAMPLES} samples in max_seconds",
                    m.sample_every
                ),
            ));
        }
        if self.run_count().is_none_or(|n| n > MAX_RUNS) {
            return Err(SpecError::field(
                "seeds.count",
                format!("the grid has more than {MAX_RUNS} runs"),
            ));
        }
        Ok(())
    }

    /// Worlds × strategies × planners × seeds (`None` on overflow).
    pub(crate) fn run_count(&self) -> Option<u64> {
        (self.worlds.len() as u64)
            .checked_mul(self.strategies.len() as u64)?
            .checked_mul(self.planners.len() as u64)?
            .checked_mul(self.seeds.count)
    }

    /// Run `index` (< `run_count`): the seed varies fastest, then the planner, the
    /// strategy, the world.
    pub(crate) fn run(&self, index: u64) -> RunId {
        let seeds = self.seeds.count;
        let planners = self.planners.len() as u64;
        let strategies = self.strategies.len() as u64;
        let seed = index % seeds;
        let rest = index / seeds;
        let planner = (rest % planners) as usize;
        let rest = rest / planners;
        let strategy = (rest % strategies) as usize;
        let world = (rest / strategies) as usize;
        RunId {
            index,
            world,
            strategy: self.strategies[strategy],
            planner: self.planners[planner],
            seed: self.seeds.first + seed,
        }
    }

    /// The runs of `shard`, in order.
    pub(crate) fn runs(&self, shard: Shard) -> impl Iterator<Item = RunId> + '_ {
        (0..self.run_count().unwrap_or(0))
            .filter(move |&i| shard.holds(i))
            .map(|i| self.run(i))
    }
}
