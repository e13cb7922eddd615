//! The paper's scenario end to end (§2, §5): three vacuum robots in the 15 × 10 m office
//! of fig. 8, the time-aware one-step planner (`--planner paper`: the paper's one-step
//! Nash planner) choosing operators, each robot's behaviour-based
//! executor carrying them out with its IR sensors, doors open or closed as sampled from
//! their probabilities, furniture the planner does not know. Prints the operator table in
//! the paper's Table 1 notation and the metrics, and writes `office_run.svg` (the
//! trajectories over the coverage heat map) and `office_run.html` (an animation).
//!
//! Run with `cargo run --release --example office_sim -- [--seed S] [--json]
//! [--khepera] [--close DOOR@SECONDS]... [--break ROBOT@SECONDS]... [--strategy NAME]
//! [--arbiter turn-through|fixed] [--paper] [--perfect-localisation] [--wait-for-lanes] [--max-seconds S]
//! [--split-area A] [--no-files]`.
//!
//! `--arbiter fixed` runs the paper's fixed-priority arbiter; the default `turn-through`
//! (`sweep_behaviour::TurnThroughPriority`) lets the coverage strategy choose the side
//! of a turn on the spot the emergency stop makes (office median 1,195 → 1,134 s).
//!
//! `--split-area 8` splits every sector above 8 m² into parts joined by `GoTo`
//! (`sweep_sim::SplitSectors`: the office's rooms halved), so robots can share a room;
//! off by default (`--no-split`), and refused with `--paper`: today it is slower
//! (docs/experiments.md, "Splitting big rooms between robots").
//!
//! `--khepera` runs Khepera IIs in the office scaled down to 1/5 (3 × 2 m);
//! `--close D2,3@120` closes a door mid-run, `--break 1@60` breaks robot 1 (counted
//! from 0) down; `--strategy` picks the coverage strategy of `Clean`: `lanes` (the
//! default: systematic lanes over the room's cells on the pose estimate, at the robot's
//! cruise speed), `random` (the paper's random walk at the cruise speed), or
//! `boustrophedon`, `spiral`, `composite`, `wall` with their Khepera-tuned defaults
//! (80 mm/s, lanes of 65 mm), which are slow for a vacuum. `--paper` runs the paper's
//! system (random-walk `Clean`). `--help` lists every flag.
//!
//! `--map FILE.yaml` runs the mission on a real building instead: the ROS map_server map
//! is segmented into rooms and doors (Voronoi), `--robots N` vacuum robots start at free
//! poses spread over the floor (or one per `--start X,Y,THETA`), and the run writes
//! `map_run.svg` and `map_run.html`. With `--split-area A` the map's rooms above A m²
//! are split into connected parts of their cells (Freiburg101's hall at 60 m²: 9,055 →
//! 4,731 s; not robust on maps of many small rooms yet, docs/maps.md).

#[path = "cli/office_sim.rs"]
mod cli;
#[allow(dead_code, reason = "shared by the examples; each uses a part")]
#[macro_use]
#[path = "cli/common.rs"]
mod common;
#[path = "cli/office_map.rs"]
mod office_map;

use serde_json::json;
use std::process::ExitCode;
use sweep::core::{CoverageStrategy, DoorState, Pose, Real, Topology};
use sweep::khepera::KheperaParams;
use sweep::planner::{PlannerChoice, TimeAware, TimeCost};
use sweep::sim::animation::animation_html;
use sweep::sim::hybrid::{
    HybridConfig, HybridReport, MissionEvent, Outcome, run_hybrid, run_hybrid_split,
};
use sweep::sim::mission::free_starts;
use sweep::sim::picture::{draw_heat_map, draw_trails};
use sweep::sim::{SplitParams, SplitSectors};
use sweep::world::{OfficeGenerator, SvgCanvas, SvgOptions, World};

/// The command line (flags are independent switches).
#[allow(clippy::struct_excessive_bools)]
struct Args {
    seed: u64,
    json: bool,
    khepera: bool,
    closes: Vec<(String, Real)>,
    breaks: Vec<(usize, Real)>,
    strategy: cli::Strategy,
    /// `--paper`: the paper's system.
    paper: bool,
    planner: cli::PlannerKind,
    arbiter: cli::ArbiterKind,
    clean_factor: Real,
    /// `--exact-plan`: never narrow the time-aware plan.
    exact_plan: bool,
    /// `--claims`: which robots standing in a dirty room are given it first.
    claims: cli::ClaimsKind,
    /// `--round-every`: the fewest steps between planning rounds.
    round_every: Option<u64>,
    files: bool,
    perfect_localisation: bool,
    /// `--wait-for-lanes`: a `Clean` goes on past its target while lanes are left.
    wait_for_lanes: bool,
    max_seconds: Real,
    generate: Option<usize>,
    robots: Option<usize>,
    map: Option<std::path::PathBuf>,
    starts: Vec<Pose>,
    /// Sectors above this free area (m²) are split into parts; `None`: not split.
    split_area: Option<Real>,
}

/// A vacuum robot's cruise speed, and the cleaning speed of the physical bound (m/s).
const VACUUM_CRUISE: Real = 0.25;
/// The Kheperas' `Clean` ends at 97 % on their own estimate, not the default 98 %: at
/// 1/5 scale the fixes' 2 cm error is more than half the body's radius, and the last
/// point took seeds 0-9 from 1,103 to 1,394 s at the median (docs/hybrid.md).
const KHEPERA_CLEAN_TARGET: Real = 0.97;

/// The coverage strategy of each robot's `Clean`; the random walk runs at `cruise`.
fn coverage_factory(
    strategy: cli::Strategy,
    cruise: Real,
) -> impl Fn(usize) -> Box<dyn CoverageStrategy> + 'static {
    move |_robot: usize| strategy.make(cruise)
}

/// The planner `kind` for robots of `radius` (in meters) cleaning at `cruise` (in m/s).
/// The time-aware planner expects a `Clean` to take `clean_factor` × the ideal sweep time,
/// plans exactly at any size with `exact`, and gives rooms first as `claims` says.
fn planner_of(
    kind: cli::PlannerKind,
    radius: Real,
    cruise: Real,
    (clean_factor, exact, claims): (Real, bool, cli::ClaimsKind),
) -> Result<PlannerChoice, String> {
    match kind {
        cli::PlannerKind::Paper => Ok(PlannerChoice::paper()),
        cli::PlannerKind::Time => {
            let mut cost = TimeCost::new(2.0 * radius, cruise, cruise)
                .map_err(|e| format!("--planner: {e}"))?;
            cost.clean_factor = clean_factor;
            cost.validate()
                .map_err(|e| format!("--clean-factor: {e}"))?;
            let candidates = if exact {
                sweep::planner::Candidates::exact()
            } else {
                sweep::planner::Candidates::default()
            };
            let mut planner = TimeAware::with_candidates(cost, candidates);
            planner.claims = claims.claims();
            Ok(planner.into())
        }
    }
}

/// The command line, checked by clap (`--help` answers, a bad flag exits 2 with the
/// usage).
#[allow(
    clippy::unnecessary_wraps,
    reason = "main expects a Result; clap exits on errors itself"
)]
fn parse() -> Result<Args, String> {
    let c = <cli::Cli as clap::Parser>::parse();
    // the best we have: the lanes, in the offices and on real maps (docs/maps.md: 2.5-4x
    // faster than the random walk there, and they complete maps it does not)
    let strategy = c.strategy.unwrap_or(if c.paper {
        cli::Strategy::Random
    } else {
        cli::Strategy::Lanes
    });
    Ok(Args {
        seed: c.seed,
        json: c.json,
        khepera: c.khepera,
        closes: c.closes,
        breaks: c.breaks,
        strategy,
        paper: c.paper,
        planner: c.planner.unwrap_or(if c.paper {
            cli::PlannerKind::Paper
        } else {
            cli::PlannerKind::Time
        }),
        arbiter: c.arbiter.unwrap_or(if c.paper {
            cli::ArbiterKind::Fixed
        } else {
            cli::ArbiterKind::TurnThrough
        }),
        clean_factor: c.clean_factor.unwrap_or(match strategy {
            cli::Strategy::Random => sweep::sim::mission::RANDOM_WALK_CLEAN_FACTOR,
            cli::Strategy::Lanes => sweep::sim::mission::LANES_CLEAN_FACTOR,
            _ => 1.0,
        }),
        exact_plan: c.exact_plan,
        claims: c.claims.unwrap_or(cli::ClaimsKind::Heading),
        round_every: c.round_every,
        files: !c.no_files,
        perfect_localisation: c.perfect_localisation,
        wait_for_lanes: c.wait_for_lanes,
        max_seconds: c.max_seconds,
        generate: c.generate.map(|n| n as usize),
        robots: c.robots.map(|n| n as usize),
        split_area: if c.paper || c.no_split {
            None
        } else {
            c.split_area.filter(|&a| a > 0.0)
        },
        map: c.map,
        starts: c.starts,
    })
}

/// The world of the run: the paper's office, its 1/5 model, or a generated office; the
/// robots' parameters; pixels per metre for the pictures.
fn world_of(args: &Args) -> Result<(World, KheperaParams, Real), String> {
    let robots = args.robots.unwrap_or(3);
    if let Some(sectors) = args.generate {
        let mut generator = OfficeGenerator::new(sectors, args.seed);
        generator.robots = robots.min(sectors);
        let world = generator
            .generate()
            .map_err(|e| format!("--generate: {e}"))?;
        let width = sweep::core::Geometry::bounds(&world).width().max(1.0);
        let robot = if args.khepera {
            KheperaParams::khepera_ii()
        } else {
            KheperaParams::vacuum()
        };
        return Ok((world, robot, (3000.0 / width).min(60.0)));
    }
    if args.khepera {
        let spec = World::paper_office().to_spec().scaled(0.2);
        let world = World::from_spec(&spec).map_err(|e| format!("the scaled office: {e}"))?;
        Ok((world, KheperaParams::khepera_ii(), 300.0))
    } else {
        Ok((World::paper_office(), KheperaParams::vacuum(), 60.0))
    }
}

/// One start pose per robot: the world's start sectors in turn, each robot clear of the
/// others (`free_starts`).
fn starts_of(world: &World, robots: Option<usize>, radius: Real) -> Result<Vec<Pose>, String> {
    let sectors = world.starts();
    if sectors.is_empty() {
        return Err("the world has no start sectors".into());
    }
    let n = robots.unwrap_or(sectors.len());
    let wanted: Vec<_> = (0..n).map(|i| sectors[i % sectors.len()]).collect();
    free_starts(world, &wanted, radius).map_err(|e| e.to_string())
}

fn print_tables<T: Topology + ?Sized>(world: &T, report: &HybridReport, robots: usize) {
    if robots <= 12 {
        print_operators(world, report, robots);
    } else {
        outln!("(the operator table is left out for more than 12 robots: see --json)");
    }
    print_summary(world, report);
}

/// The operators in the paper's notation, one column per robot.
fn print_operators<T: Topology + ?Sized>(world: &T, report: &HybridReport, robots: usize) {
    outln!(
        "Operators in the paper's notation, by planning round (… = still busy with an earlier one):"
    );
    out!("{:>5} {:>8}", "round", "t (s)");
    for r in 0..robots {
        out!("  {:<20}", format!("R{}", r + 1));
    }
    outln!();
    let mut waits = 0usize;
    for round in 1..=report.rounds {
        let ops: Vec<_> = report
            .operators
            .iter()
            .filter(|o| o.round == round)
            .collect();
        let Some(first) = ops.first() else { continue };
        // Rounds in which every robot asked only waits are folded into one line.
        if ops
            .iter()
            .all(|o| o.operator == sweep::core::Operator::Wait)
        {
            waits += 1;
            if round < report.rounds {
                continue;
            }
        }
        if waits > 0 {
            outln!(
                "{:>5} {:>8}  ({waits} rounds in which the idle robots wait: W())",
                "…",
                ""
            );
            waits = 0;
            if ops
                .iter()
                .all(|o| o.operator == sweep::core::Operator::Wait)
            {
                continue;
            }
        }
        out!("{round:>5} {:>8.1}", first.start);
        for r in 0..robots {
            let cell = ops.iter().find(|o| o.robot == r).map_or_else(
                || "…".to_owned(),
                |o| {
                    if o.repeats > 1 {
                        format!("{}×{} to {:.0} s", o.notation(world), o.repeats, o.end)
                    } else if matches!(o.outcome, Outcome::Succeeded | Outcome::Replanned) {
                        o.notation(world)
                    } else {
                        format!("{} ✗{}", o.notation(world), o.outcome)
                    }
                },
            );
            out!("  {cell:<20}");
        }
        outln!();
    }
    if waits > 0 {
        outln!(
            "{:>5} {:>8}  ({waits} rounds in which the idle robots wait: W())",
            "…",
            ""
        );
    }
    outln!();
}

/// Sectors, robots, doors, events and the totals.
fn print_summary<T: Topology + ?Sized>(world: &T, report: &HybridReport) {
    outln!("Sectors:");
    let width = report
        .sectors
        .iter()
        .map(|s| s.id.len())
        .max()
        .unwrap_or(0)
        .max(4);
    for s in &report.sectors {
        outln!(
            "  {:<width$} coverage {:>5.1} % ({:>5.1} % of all its floor)  {}{}",
            s.id,
            s.coverage * 100.0,
            s.floor_coverage * 100.0,
            if s.cleaned { "cleaned" } else { "not cleaned" },
            match (s.cleaned_by, s.cleaned_at) {
                (Some(r), Some(t)) => format!(" by R{} at {t:.0} s", r + 1),
                _ if !s.reachable => " (unreachable)".to_owned(),
                _ => String::new(),
            }
        );
    }
    outln!("Robots:");
    for (i, r) in report.robots.iter().enumerate() {
        outln!(
            "  R{}: {:>7.1} m driven, {:>6.1} s travel, {:>6.1} s cleaning, {:>6.1} s idle, {:>8.0} J, {} operators, {} failed{}",
            i + 1,
            r.distance_m,
            r.travel_s,
            r.cleaning_s,
            r.idle_s,
            r.energy_j,
            r.operators,
            r.failures,
            if r.broken { ", broken down" } else { "" }
        );
    }
    let closed: Vec<&str> = world
        .door_ids()
        .filter(|d| !report.doors_open[d.index()])
        .filter_map(|d| world.name(d.into()))
        .collect();
    outln!(
        "Doors closed from the start: {}",
        if closed.is_empty() {
            "none".to_owned()
        } else {
            closed.join(", ")
        }
    );
    for (t, e) in &report.events {
        outln!("  event at {t:.1} s: {e:?}");
    }
    let (done, unreachable) = common::ending(report);
    outln!(
        "{done} in {:.0} s of simulated time ({} planning rounds){unreachable}",
        report.sim_seconds,
        report.rounds,
    );
    outln!(
        "physical bound {:.0} s (coverable goal floor ÷ Σ width × cleaning speed): makespan {:.2}× the bound; redundancy {:.1} % of the swept floor swept more than once",
        report.bound_seconds,
        report.makespan_ratio,
        100.0 * report.redundancy
    );
}

/// The name of the office's sector that sector `k` of the split office is part of;
/// `None` when the office is not split.
fn part_of<'a>(split: Option<&SplitSectors<World>>, world: &'a World, k: usize) -> Option<&'a str> {
    let sector = split?.sector_of(sweep::core::SectorId(u32::try_from(k).ok()?))?;
    world.name(sector.into())
}

fn pictures(world: &World, report: &HybridReport, radius: Real, scale: Real) -> (String, String) {
    // The floor as it was: doors open or closed.
    let mut floor = world.clone();
    for d in world.door_ids() {
        let state = if report.doors_open[d.index()] {
            DoorState::Open
        } else {
            DoorState::Closed
        };
        let _ = floor.set_door_state(d, state);
    }
    let options = SvgOptions {
        scale,
        ..SvgOptions::default()
    };
    let mut canvas = SvgCanvas::new(floor.bounds(), options.clone());
    canvas.draw_world(&floor);
    if let Some(grid) = &report.grid {
        draw_heat_map(&mut canvas, grid, None);
    }
    let robots = report.robots.len();
    draw_trails(&mut canvas, &report.frames, robots, radius, 1.5);
    let svg = canvas.finish();
    let html = animation_html(
        &floor,
        "sweep: the paper's office, three robots",
        &vec![radius; robots],
        &report.frames,
        &options,
        report.grid.as_ref(),
    );
    (svg, html)
}

fn main() -> ExitCode {
    let args = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    if let Some(path) = &args.map {
        return match office_map::run_on_map(&args, path) {
            Ok(completed) => ExitCode::from(u8::from(!completed)),
            Err(e) => {
                eprintln!("{}: {e}", path.display());
                ExitCode::FAILURE
            }
        };
    }
    let (world, robot, scale) = match world_of(&args) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let radius = robot.radius;
    let starts = match starts_of(&world, args.robots, radius) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let mut events = Vec::new();
    for (door, at) in &args.closes {
        let Some(d) = world.door_id(door) else {
            eprintln!("--close: no door {door}");
            return ExitCode::from(2);
        };
        events.push(MissionEvent::DoorCloses { at: *at, door: d });
    }
    for &(robot, at) in &args.breaks {
        if robot >= starts.len() {
            eprintln!("--break: no robot {robot} (0..{})", starts.len());
            return ExitCode::from(2);
        }
        events.push(MissionEvent::RobotBreaksDown { at, robot });
    }
    let cruise = if args.khepera { 0.08 } else { VACUUM_CRUISE };
    let make = coverage_factory(args.strategy, cruise);
    let config = HybridConfig {
        seed: args.seed,
        robot,
        clean_target: if args.khepera {
            KHEPERA_CLEAN_TARGET
        } else {
            sweep::sim::mission::DEFAULT_CLEAN_TARGET
        },
        clean_waits_for_plan: args.wait_for_lanes,
        cleaning_speed: Some(cruise),
        arbiter: args.arbiter.choice(),
        max_seconds: args.max_seconds,
        round_every_steps: args.round_every,
        localisation: if args.perfect_localisation {
            sweep::sim::localisation::LocalisationParams::perfect()
        } else {
            sweep::sim::localisation::LocalisationParams::default()
        },
        ..HybridConfig::default()
    };
    let clock = std::time::Instant::now();
    let mut planner = match planner_of(
        args.planner,
        radius,
        cruise,
        (args.clean_factor, args.exact_plan, args.claims),
    ) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let split = match args
        .split_area
        .map(|a| SplitParams::new(a).and_then(|p| SplitSectors::new(world.clone(), p)))
    {
        None => None,
        Some(Ok(split)) => Some(split),
        Some(Err(e)) => {
            eprintln!("--split-area: {e}");
            return ExitCode::from(2);
        }
    };
    let run = match &split {
        Some(split) => run_hybrid_split(split, &mut planner, &starts, &make, &events, &config),
        None => run_hybrid(&world, &mut planner, &starts, &make, &events, &config),
    };
    let report = match run {
        Ok(r) => r,
        Err(e) => {
            eprintln!("the run failed: {e}");
            return ExitCode::FAILURE;
        }
    };
    let wall = clock.elapsed().as_secs_f64();
    if args.files {
        let (svg, html) = pictures(&world, &report, radius, scale);
        for (name, text) in [("office_run.svg", svg), ("office_run.html", html)] {
            if let Err(e) = std::fs::write(name, text) {
                eprintln!("{name}: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    let map: &dyn Topology = match &split {
        Some(split) => split,
        None => &world,
    };
    if args.json {
        let mut out = json!({
            "seed": args.seed,
            "strategy": args.strategy.name(),
            "paper": args.paper,
            "planner": args.planner.name(),
            "claims": args.claims.name(),
            "wait_for_lanes": args.wait_for_lanes,
            "arbiter": args.arbiter.name(),
            "split_area": args.split_area,
            // with --split-area, "part_of" names the office's sector a part is part of
            "sectors": report.sectors.iter().enumerate().map(|(k, s)| json!({
                "id": s.id, "coverage": s.coverage, "floor_coverage": s.floor_coverage, "cleaned": s.cleaned,
                "reachable": s.reachable, "cleaned_by": s.cleaned_by, "cleaned_at": s.cleaned_at,
                "part_of": part_of(split.as_ref(), &world, k).unwrap_or(&s.id),
            })).collect::<Vec<_>>(),
            "robots": report.robots.iter().map(|r| json!({
                "distance_m": r.distance_m, "idle_s": r.idle_s, "travel_s": r.travel_s,
                "cleaning_s": r.cleaning_s, "energy_j": r.energy_j,
                "operators": r.operators, "failures": r.failures, "broken": r.broken,
            })).collect::<Vec<_>>(),
            "operators": report.operators.iter().map(|o| json!({
                "robot": o.robot, "round": o.round, "start": o.start, "end": o.end,
                "operator": o.notation(map), "outcome": o.outcome, "repeats": o.repeats,
            })).collect::<Vec<_>>(),
            "doors_open": world.door_ids().map(|d| json!({
                "id": world.name(d.into()), "open": report.doors_open[d.index()]
            })).collect::<Vec<_>>(),
        });
        office_map::with_figures(&mut out, &report, wall);
        outln!("{out}");
    } else {
        print_tables(map, &report, starts.len());
        outln!(
            "simulated {:.0} s in {wall:.2} s of wall time: {:.0}× real time",
            report.sim_seconds,
            report.sim_seconds / wall.max(1e-9)
        );
        if args.files {
            outln!("wrote office_run.svg and office_run.html");
        }
    }
    if report.completed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
