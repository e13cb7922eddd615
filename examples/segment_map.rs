//! Segments an occupancy-grid map into rooms and writes the result.
//!
//! `segment_map MAP.yaml --labels OUT.png [--method NAME] [--json] [--gt GT.png]
//! [--world OUT.json] [--svg OUT.svg]` reads a ROS map_server map, segments it with one
//! of the methods (morphological, distance, voronoi, watershed; default voronoi), and
//! writes a 16-bit grey label image of the map's size (0 = no room, k = sector k). With
//! `--gt` it prints recall and precision against a ground-truth image scored as
//! ipa_room_segmentation scores (rooms = 8-connected components of pixels > 250;
//! regions of at most 100 pixels dropped). `--world` writes a world file (see
//! docs/maps.md), `--svg` a picture of rooms and doors over the map. `--json` prints one
//! JSON object instead of text. With `--method all` every method runs (labels are then
//! written as OUT.<method>.png).

#[allow(dead_code, reason = "shared by the examples; each uses a part")]
#[macro_use]
#[path = "cli/common.rs"]
mod common;

use clap::Parser;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use sweep::map::ros::{LoadOptions, decode_grey};
use sweep::map::score::ground_truth_rooms;
use sweep::map::segment::METHODS;
use sweep::map::world_file::WorldFile;
use sweep::map::{SegmentedMap, load_ros_map, score, segmenter_by_name, write_label_image};
use sweep::prelude::*;

#[derive(Parser, Debug)]
#[command(about = "Segment an occupancy-grid map into rooms (sectors) and doors")]
struct Args {
    /// The map: a ROS map_server YAML file.
    map: PathBuf,
    /// Where to write the 16-bit label image (PNG).
    #[arg(long)]
    labels: PathBuf,
    /// Segmentation method: morphological, distance, voronoi, watershed, or all.
    #[arg(long, default_value = "voronoi")]
    method: String,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// A ground-truth image to score against.
    #[arg(long)]
    gt: Option<PathBuf>,
    /// Write a world file (JSON) referring to the map and the labels.
    #[arg(long)]
    world: Option<PathBuf>,
    /// Write an SVG picture of the segmentation and doors.
    #[arg(long)]
    svg: Option<PathBuf>,
}

fn with_method(path: &Path, method: &str, many: bool) -> PathBuf {
    if !many {
        return path.to_owned();
    }
    let stem = path
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let ext = path
        .extension()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    path.with_file_name(format!("{stem}.{method}.{ext}"))
}

fn run(args: &Args) -> Result<Vec<serde_json::Value>, Box<dyn std::error::Error>> {
    let grid = load_ros_map(&args.map)?;
    let (w, h) = (grid.width(), grid.height());
    let truth = match &args.gt {
        Some(gt) => {
            let bytes = std::fs::read(gt).map_err(|e| format!("{}: {e}", gt.display()))?;
            let (gw, gh, grey) = decode_grey(&bytes, gt, &LoadOptions::default())?;
            if (gw, gh) != (w, h) {
                return Err(format!("{}: {gw} x {gh}, the map is {w} x {h}", gt.display()).into());
            }
            Some(ground_truth_rooms(&grey, w, h))
        }
        None => None,
    };
    let methods: Vec<&str> = if args.method == "all" {
        METHODS.to_vec()
    } else {
        vec![args.method.as_str()]
    };
    let many = methods.len() > 1;
    let mut results = Vec::new();
    for method in methods {
        let segmenter = segmenter_by_name(method)?;
        let start = Instant::now();
        let seg = segmenter.segment(&grid)?;
        let seconds = start.elapsed().as_secs_f64();
        let labels_path = with_method(&args.labels, method, many);
        write_label_image(&labels_path, &seg.labels, w, h)?;
        let mut result = serde_json::json!({
            "map": args.map.display().to_string(),
            "method": method,
            "rooms": seg.room_count,
            "seconds": seconds,
            "labels": labels_path.display().to_string(),
        });
        if let Some(truth) = &truth {
            let s = score(&seg.labels, truth, w, h)?;
            result["recall"] = s.recall.into();
            result["precision"] = s.precision.into();
            result["gt_rooms"] = s.rooms.into();
            result["segments"] = s.segments.into();
        }
        if args.world.is_some() || args.svg.is_some() {
            let world = SegmentedMap::new(grid.clone(), &seg)?;
            result["sectors"] = world.sector_count().into();
            result["doors"] = world.door_count().into();
            if let Some(path) = &args.world {
                let path = with_method(path, method, many);
                let dir = path.parent().unwrap_or(Path::new("."));
                let rel = |p: &Path| {
                    std::path::absolute(p)
                        .ok()
                        .and_then(|a| {
                            let d = std::path::absolute(dir).ok()?;
                            a.strip_prefix(&d).ok().map(Path::to_owned)
                        })
                        .unwrap_or_else(|| std::path::absolute(p).unwrap_or_else(|_| p.to_owned()))
                };
                WorldFile::describe(&world, &rel(&args.map), &rel(&labels_path), method)
                    .save(&path)?;
            }
            if let Some(path) = &args.svg {
                let path = with_method(path, method, many);
                std::fs::write(&path, sweep::map::svg::to_svg(&world))?;
            }
        }
        results.push(result);
    }
    Ok(results)
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(results) => {
            for r in results {
                if args.json {
                    outln!("{r}");
                } else {
                    let mut line = format!(
                        "{} {}: {} rooms in {:.3} s",
                        r["map"].as_str().unwrap_or(""),
                        r["method"].as_str().unwrap_or(""),
                        r["rooms"],
                        r["seconds"].as_f64().unwrap_or(0.0)
                    );
                    if let (Some(rec), Some(prec)) = (r["recall"].as_f64(), r["precision"].as_f64())
                    {
                        let _ = write!(
                            line,
                            ", recall {:.1} %, precision {:.1} %",
                            100.0 * rec,
                            100.0 * prec
                        );
                    }
                    if let (Some(s), Some(d)) = (r["sectors"].as_u64(), r["doors"].as_u64()) {
                        let _ = write!(line, ", {s} sectors, {d} doors");
                    }
                    outln!("{line}");
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("segment_map: {e}");
            ExitCode::FAILURE
        }
    }
}
