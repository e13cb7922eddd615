//! `office_sim --map FILE.yaml`: the mission on a real building's occupancy-grid map,
//! segmented into rooms and doors, with its report and pictures (`map_run.svg`: the
//! trajectories over the coverage heat map; `map_run.html`: the animation).

use serde_json::json;
use std::collections::BTreeMap;
use std::path::Path;
use sweep::core::{DoorObservation, Geometry, NodeId, Point2, Real, Rect, SectorId, Topology};
use sweep::khepera::{Khepera, KheperaParams};
use sweep::map::{Cell, SegmentedMap, VoronoiSegmenter, free_start_poses, load_ros_map};
use sweep::sim::animation::{Floor, animation_html_over};
use sweep::sim::mission::{
    Mission, MissionBuilder, MissionConfig, MissionReport, RobotFactoryError, Spawn,
};
use sweep::sim::picture::{draw_heat_map, draw_trails};
use sweep::sim::{SplitParams, SplitSectors};
use sweep::world::{SvgCanvas, SvgOptions};

/// The picture's longer side (in pixels).
const PICTURE_SIDE: Real = 1000.0;

/// Runs the mission on the map at `path`; returns whether it completed.
pub(crate) fn run_on_map(args: &crate::Args, path: &Path) -> Result<bool, String> {
    let grid = load_ros_map(path).map_err(|e| e.to_string())?;
    let world =
        SegmentedMap::segment(grid, &VoronoiSegmenter::default()).map_err(|e| e.to_string())?;
    let robot = KheperaParams::vacuum();
    let radius = robot.radius;
    let starts = if args.starts.is_empty() {
        let n = args.robots.unwrap_or(3);
        free_start_poses(world.grid(), &world, n, radius + 0.02, args.seed)
            .map_err(|e| e.to_string())?
    } else {
        if args.robots.is_some_and(|n| n != args.starts.len()) {
            return Err(format!(
                "--robots {} but {} --start poses",
                args.robots.unwrap_or(0),
                args.starts.len()
            ));
        }
        args.starts.clone()
    };
    let mut config = MissionConfig::default();
    config.seed = args.seed;
    config.max_seconds = args.max_seconds;
    config.frame_every = if args.files { 1.0 } else { 0.0 };
    config.cleaning_speed = Some(crate::VACUUM_CRUISE);
    config.clean_waits_for_plan = args.wait_for_lanes;
    if args.perfect_localisation {
        config.localisation = sweep::sim::localisation::LocalisationParams::perfect();
    }
    let make = sweep::sim::khepera_factory(robot.clone());
    let mut events = Vec::new();
    for (door, at) in &args.closes {
        let d = world
            .find(door)
            .and_then(sweep::core::NodeId::door)
            .ok_or(format!("--close: no door {door} on the map"))?;
        events.push(sweep::sim::hybrid::MissionEvent::DoorCloses { at: *at, door: d });
    }
    for &(robot, at) in &args.breaks {
        if robot >= starts.len() {
            return Err(format!("--break: no robot {robot} (0..{})", starts.len()));
        }
        events.push(sweep::sim::hybrid::MissionEvent::RobotBreaksDown { at, robot });
    }
    let planner = crate::planner_of(
        args.planner,
        robot.radius,
        crate::VACUUM_CRUISE,
        (args.clean_factor, args.exact_plan, args.claims),
    )?;
    let clock = std::time::Instant::now();
    let split = match args.split_area {
        Some(area) => Some(
            SplitParams::new(area)
                .and_then(|p| SplitSectors::new(world.clone(), p))
                .map_err(|e| format!("--split-area: {e}"))?,
        ),
        None => None,
    };
    let report = match &split {
        Some(split) => mission_on(split.clone(), planner, make, &starts, events, config, args)?,
        None => mission_on(world.clone(), planner, make, &starts, events, config, args)?,
    };
    let wall = clock.elapsed().as_secs_f64();
    if args.files {
        let title = format!("sweep: {}, {} robots", path.display(), starts.len());
        let (svg, html) = pictures(&world, &report, radius, &title);
        for (name, text) in [("map_run.svg", svg), ("map_run.html", html)] {
            std::fs::write(name, text).map_err(|e| format!("{name}: {e}"))?;
        }
    }
    if args.json {
        outln!(
            "{}",
            report_json(
                &world,
                split.as_ref(),
                &report,
                path,
                (args.seed, args.strategy.name(), args.arbiter.name()),
                wall
            )
        );
    } else {
        print_report(&world, &report, path, starts.len(), wall);
    }
    Ok(report.completed)
}

/// Builds and runs the mission on `world` (the map, or the map with its big rooms
/// split).
fn mission_on<W: Topology + Geometry + DoorObservation + Clone>(
    world: W,
    planner: sweep::planner::PlannerChoice,
    make: impl FnMut(Spawn) -> Result<Khepera, RobotFactoryError> + 'static,
    starts: &[sweep::core::Pose],
    events: Vec<sweep::sim::hybrid::MissionEvent>,
    config: MissionConfig,
    args: &crate::Args,
) -> Result<MissionReport, String> {
    let arbiter = args.arbiter.choice();
    MissionBuilder::new(world, planner, make)
        .starts(starts.to_vec())
        .coverage(crate::coverage_factory(args.strategy, crate::VACUUM_CRUISE))
        .events(events)
        .config(config)
        .arbiter(move |_| arbiter.make())
        .build()
        .and_then(Mission::run)
        .map_err(|e| e.to_string())
}

/// The name of the map's room that sector `k` of the mission's world is (part of).
fn part_of<'a>(
    world: &'a SegmentedMap,
    split: Option<&SplitSectors<SegmentedMap>>,
    k: usize,
) -> Option<&'a str> {
    let id = SectorId(u32::try_from(k).ok()?);
    let room = match split {
        Some(split) => split.sector_of(id)?,
        None => id,
    };
    world.name(NodeId::Sector(room))
}

/// The report as JSON (the keys of the office run where they apply, `map`, and with
/// `--split-area` each part's `part_of` room and the `parts` count).
fn report_json(
    world: &SegmentedMap,
    split: Option<&SplitSectors<SegmentedMap>>,
    report: &MissionReport,
    path: &Path,
    (seed, strategy, arbiter): (u64, &str, &str),
    wall: f64,
) -> serde_json::Value {
    let mut out = json!({
        "map": path.display().to_string(),
        "seed": seed,
        "strategy": strategy,
        "arbiter": arbiter,
        "rooms": world.sector_count(),
        "doors": world.door_count(),
        "split_area": split.map(|s| s.params().max_area),
        "parts": report.sectors.len(),
        "sectors": report.sectors.iter().enumerate().map(|(k, s)| json!({
            "id": s.id, "coverage": s.coverage, "floor_coverage": s.floor_coverage,
            "cleaned": s.cleaned, "reachable": s.reachable,
            "part_of": part_of(world, split, k),
        })).collect::<Vec<_>>(),
        "robots": report.robots.iter().map(|r| json!({
            "distance_m": r.distance_m, "idle_s": r.idle_s, "travel_s": r.travel_s,
            "cleaning_s": r.cleaning_s, "operators": r.operators, "failures": r.failures,
            "broken": r.broken,
        })).collect::<Vec<_>>(),
        "operators": report.operators.iter().map(|o| json!({
            "robot": o.robot, "round": o.round, "start": o.start, "end": o.end,
            "operator": match split {
                Some(split) => o.notation(split),
                None => o.notation(world),
            },
            "outcome": o.outcome, "repeats": o.repeats,
        })).collect::<Vec<_>>(),
    });
    with_figures(&mut out, report, wall);
    out
}

/// Adds to the JSON object `out` the figures every mission report has: completion, the
/// simulated and the bound seconds, makespan ratio, redundancy, wall time and real-time
/// factor, planning rounds and the unreachable sectors (the keys stay sorted).
pub(crate) fn with_figures(out: &mut serde_json::Value, report: &MissionReport, wall: f64) {
    let figures = json!({
        "completed": report.completed,
        "sim_seconds": report.sim_seconds,
        "bound_seconds": report.bound_seconds,
        "makespan_ratio": report.makespan_ratio,
        "redundancy": report.redundancy,
        "wall_seconds": wall,
        "real_time_factor": report.sim_seconds / wall.max(1e-9),
        "rounds": report.rounds,
        "unreachable": report.unreachable,
    });
    if let (Some(out), serde_json::Value::Object(figures)) = (out.as_object_mut(), figures) {
        out.extend(figures);
    }
}

/// The report as text: the rooms' coverage and the summary.
fn print_report(
    world: &SegmentedMap,
    report: &MissionReport,
    path: &Path,
    robots: usize,
    wall: f64,
) {
    outln!(
        "{}: {} rooms, {} doors; {robots} vacuum robots",
        path.display(),
        world.sector_count(),
        world.door_count()
    );
    for s in &report.sectors {
        outln!(
            "  {:<5} coverage {:>5.1} %{}",
            s.id,
            100.0 * s.coverage,
            if s.reachable { "" } else { "  (unreachable)" }
        );
    }
    let (done, unreachable) = crate::common::ending(report);
    outln!(
        "{done} in {:.0} s simulated ({:.1} s wall); bound {:.0} s, makespan {:.2}× the bound{unreachable}",
        report.sim_seconds,
        wall,
        report.bound_seconds,
        report.makespan_ratio,
    );
}

/// The picture's options: the map's longer side [`PICTURE_SIDE`] pixels.
fn options_for(bounds: &Rect) -> SvgOptions {
    SvgOptions {
        scale: PICTURE_SIDE / bounds.width().max(bounds.height()).max(1e-3),
        ..SvgOptions::default()
    }
}

/// The static picture and the animation of a run on a map.
fn pictures(
    world: &SegmentedMap,
    report: &MissionReport,
    radius: Real,
    title: &str,
) -> (String, String) {
    let bounds = sweep::core::Geometry::bounds(world);
    let options = options_for(&bounds);
    let mut canvas = SvgCanvas::new(bounds, options.clone());
    draw_map(&mut canvas, world);
    if let Some(grid) = &report.grid {
        draw_heat_map(&mut canvas, grid, None);
    }
    draw_trails(
        &mut canvas,
        &report.frames,
        report.robots.len(),
        radius,
        1.0,
    );
    let svg = canvas.finish();
    let floor = Floor {
        bounds,
        draw: &|c| draw_map(c, world),
    };
    let radii = vec![radius; report.robots.len()];
    let html = animation_html_over(
        &floor,
        title,
        &radii,
        &report.frames,
        &options,
        report.grid.as_ref(),
    );
    (svg, html)
}

/// Draws the map: unknown space light grey, free cells white, walls dark (equal runs of
/// cells merged into rectangles, row by row and then down the rows), doors as red
/// circles, room names at their centres.
fn draw_map(canvas: &mut SvgCanvas, world: &SegmentedMap) {
    let g = world.grid();
    let (w, h, res) = (g.width(), g.height(), g.resolution());
    let origin = g.origin();
    canvas.rect(&sweep::core::Geometry::bounds(world), "#cfcfcf", 1.0);
    // Open rectangles: (first column, end column, cell kind) -> first row.
    let mut open: BTreeMap<(usize, usize, bool), usize> = BTreeMap::new();
    let emit =
        |canvas: &mut SvgCanvas, (x0, x1, wall): (usize, usize, bool), r0: usize, r1: usize| {
            // rows r0..r1 in image order (row 0 at the top)
            let rect = Rect {
                min: Point2::new(
                    origin.x + x0 as Real * res,
                    origin.y + (h - r1) as Real * res,
                ),
                max: Point2::new(
                    origin.x + x1 as Real * res,
                    origin.y + (h - r0) as Real * res,
                ),
            };
            canvas.rect(&rect, if wall { "#333" } else { "#fff" }, 1.0);
        };
    let mut runs = Vec::new();
    for row in 0..=h {
        runs.clear();
        if row < h {
            let cells = &g.cells()[row * w..(row + 1) * w];
            let mut x = 0;
            while x < w {
                let kind = cells[x];
                let mut end = x + 1;
                while end < w && cells[end] == kind {
                    end += 1;
                }
                if kind != Cell::Unknown {
                    runs.push((x, end, kind == Cell::Occupied));
                }
                x = end;
            }
        }
        open.retain(|key, &mut r0| {
            let goes_on = runs.contains(key);
            if !goes_on {
                emit(canvas, *key, r0, row);
            }
            goes_on
        });
        for key in &runs {
            open.entry(*key).or_insert(row);
        }
    }
    for d in world.doors() {
        canvas.circle(d.circle.centre, d.circle.radius, "none", "#d00");
    }
    for s in world.sectors() {
        canvas.text(s.centre, &s.name, 12.0, "#555");
    }
}
