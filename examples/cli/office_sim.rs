//! The command line of `office_sim`.

use clap::Parser;

pub(crate) use crate::common::Strategy;

/// The paper's scenario end to end: three vacuum robots in the paper's office, the
/// time-aware (or the paper's) one-step planner choosing operators, behaviour-based
/// executors carrying them out;
/// writes `office_run.svg` and `office_run.html`.
#[derive(Debug, Parser)]
#[command(name = "office_sim")]
#[allow(clippy::struct_excessive_bools, reason = "independent switches")]
pub(crate) struct Cli {
    /// The seed of the doors, the noise and the strategies.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Print one JSON object instead of the tables.
    #[arg(long)]
    pub(crate) json: bool,
    /// Khepera IIs in the office scaled down to 1/5 (3 × 2 m).
    #[arg(long)]
    pub(crate) khepera: bool,
    /// Close a door mid-run, e.g. `D2,3@120` (repeatable).
    #[arg(long = "close", value_name = "DOOR@SECONDS", value_parser = crate::common::at)]
    pub(crate) closes: Vec<(String, f64)>,
    /// Break robot ROBOT (counted from 0) down at SECONDS, e.g. `1@60` (repeatable).
    #[arg(long = "break", value_name = "ROBOT@SECONDS", value_parser = robot_at)]
    pub(crate) breaks: Vec<(usize, f64)>,
    /// The coverage strategy of `Clean` (default: `lanes`, systematic; with `--paper`,
    /// `random`).
    #[arg(long, value_enum)]
    pub(crate) strategy: Option<Strategy>,
    /// The paper's system as the paper describes it: the random walk for `Clean`, the
    /// paper's one-step Nash planner with its cost terms (and the fix that keeps it from
    /// stalling). Without it, the best system we have.
    #[arg(long, conflicts_with_all = ["strategy", "planner", "split_area", "arbiter", "claims"])]
    pub(crate) paper: bool,
    /// The executor's arbiter: `turn-through` (the default: fixed priority, with the
    /// emergency stop's turn on the spot giving way to the strategy's) or `fixed` (the
    /// paper's fixed-priority arbiter, the one `--paper` runs).
    #[arg(long, value_enum)]
    pub(crate) arbiter: Option<ArbiterKind>,
    /// The planner: `time` (the default: the time-aware one-step planner, balancing the
    /// makespan) or `paper` (the paper's one-step Nash planner with the progress fix;
    /// the one `--paper` runs).
    #[arg(long, value_enum)]
    pub(crate) planner: Option<PlannerKind>,
    /// The time-aware planner plans exactly at any size (default: above 250,000 working
    /// robots × goals it narrows each goal's candidates to the robots nearby,
    /// `sweep_planner::Candidates`).
    #[arg(long)]
    pub(crate) exact_plan: bool,
    /// Which robots standing in a dirty room the time-aware planner gives it first:
    /// `heading` (the default: a robot that reached the room its last plan led it to)
    /// or `standing` (any robot standing in it: `sweep_planner::Claims`).
    #[arg(long, value_enum)]
    pub(crate) claims: Option<ClaimsKind>,
    /// The fewest steps between two planning rounds (default: one per 100 robots,
    /// rounded up: `sweep_sim::mission::MissionConfig::round_every_steps`).
    #[arg(long, value_name = "STEPS")]
    pub(crate) round_every: Option<u64>,
    /// The time-aware planner expects a `Clean` to take this many times the ideal sweep
    /// time (free area × (1 + c) ÷ (width × speed)). Default: as measured in the office,
    /// 4.4 with the random walk, 1.6 with the lanes, 1 with the other strategies.
    #[arg(long)]
    pub(crate) clean_factor: Option<f64>,
    /// The robots know their poses exactly (no localisation layer).
    #[arg(long)]
    pub(crate) perfect_localisation: bool,
    /// A `Clean` at its coverage target goes on while its lanes have lanes left to drive
    /// (`MissionConfig::clean_waits_for_plan`): every sector ≥ 95 % on the office's seeds
    /// 0-39, at a median 17 % longer. Not with `--paper`.
    #[arg(long, conflicts_with = "paper")]
    pub(crate) wait_for_lanes: bool,
    /// Give up after this many simulated seconds (> 0, at most 1e6: 11.6 days).
    #[arg(long, default_value_t = 20_000.0, value_parser = |s: &str| crate::common::positive_at_most(s, 1e6))]
    pub(crate) max_seconds: f64,
    /// Split every sector whose free area exceeds AREA (m²) into parts, strips joined by
    /// `GoTo`, so idle robots help in big rooms (0: no split). Not with `--paper`.
    #[arg(long, value_name = "AREA", value_parser = split_area)]
    pub(crate) split_area: Option<f64>,
    /// Do not split sectors (the same as `--split-area 0`).
    #[arg(long, conflicts_with = "split_area")]
    pub(crate) no_split: bool,
    /// Write no SVG or HTML file.
    #[arg(long)]
    pub(crate) no_files: bool,
    /// Run in a random office of SECTORS sectors from the library's generator (seeded
    /// by `--seed`) instead of the paper's office.
    #[arg(long, value_name = "SECTORS", value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub(crate) generate: Option<u64>,
    /// The number of robots (default: one per start sector of the world, 3). More robots
    /// than start sectors share them.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub(crate) robots: Option<u64>,
    /// Run on a real building: a ROS map_server map (YAML + PGM/PNG), segmented into
    /// rooms and doors (Voronoi), robots at free start poses (or `--start`). Prints the
    /// report and writes `map_run.svg` and `map_run.html`.
    #[arg(long, value_name = "FILE.yaml", conflicts_with_all = ["generate", "khepera"])]
    pub(crate) map: Option<std::path::PathBuf>,
    /// A robot's start pose on the map, `x,y,θ` (meters, meters, radians), one per robot
    /// (repeatable; with `--map`).
    #[arg(long = "start", value_name = "X,Y,THETA", value_parser = start_pose, requires = "map")]
    pub(crate) starts: Vec<sweep::core::Pose>,
}

/// Which arbiter each robot's executor runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum ArbiterKind {
    /// Fixed priority, turns on the spot passed down to the strategy.
    TurnThrough,
    /// The paper's fixed-priority arbiter.
    Fixed,
}

impl ArbiterKind {
    /// Its name on the command line and in the JSON.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::TurnThrough => "turn-through",
            Self::Fixed => "fixed",
        }
    }

    /// The library's choice.
    pub(crate) fn choice(self) -> sweep::sim::hybrid::ArbiterChoice {
        match self {
            Self::TurnThrough => sweep::sim::hybrid::ArbiterChoice::TurnThrough,
            Self::Fixed => sweep::sim::hybrid::ArbiterChoice::FixedPriority,
        }
    }
}

/// Which robots standing in a dirty room the time-aware planner gives it first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum ClaimsKind {
    /// A robot that reached the room it was heading for.
    Heading,
    /// Any robot standing in the room.
    Standing,
}

impl ClaimsKind {
    /// Its name on the command line and in the JSON.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::Heading => "heading",
            Self::Standing => "standing",
        }
    }

    /// The planner's option.
    pub(crate) fn claims(self) -> sweep::planner::Claims {
        match self {
            Self::Heading => sweep::planner::Claims::Heading,
            Self::Standing => sweep::planner::Claims::Standing,
        }
    }
}

/// Which planner chooses the operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum PlannerKind {
    /// The time-aware one-step planner.
    Time,
    /// The paper's one-step Nash planner.
    Paper,
}

impl PlannerKind {
    /// Its name on the command line and in the JSON.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::Time => "time",
            Self::Paper => "paper",
        }
    }
}

/// `X,Y,THETA`: a pose of finite numbers.
fn start_pose(text: &str) -> Result<sweep::core::Pose, String> {
    let parts: Vec<&str> = text.split(',').collect();
    let [x, y, theta] = parts[..] else {
        return Err(format!("{text}: expected X,Y,THETA"));
    };
    let number = |v: &str| -> Result<f64, String> {
        match v.trim().parse::<f64>() {
            Ok(n) if n.is_finite() => Ok(n),
            _ => Err(format!("{text}: {v:?} is not a finite number")),
        }
    };
    Ok(sweep::core::Pose::new(
        number(x)?,
        number(y)?,
        number(theta)?,
    ))
}

/// `ROBOT@SECONDS`.
fn robot_at(text: &str) -> Result<(usize, f64), String> {
    let (r, t) = crate::common::at(text)?;
    let robot = r.parse().map_err(|_| format!("{text}: bad robot {r:?}"))?;
    Ok((robot, t))
}

/// A free area in m²: a finite number >= 0 (0: no split).
fn split_area(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("{text}: expected a finite area >= 0 (m²)")),
    }
}
