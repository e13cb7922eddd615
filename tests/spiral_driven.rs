//! The hybrid spiral drives the spiral it plans: on the Khepera II model (speed
//! quantisation to 8 mm/s units, motor noise, slip, IR noise all on), in a room too big
//! for it to meet a wall, the *driven* path (the true poses, not the commanded speeds)
//! grows its radius by the planned spacing per turn (within 10 %) and sweeps the area of
//! the planned Archimedean spiral (within 5 %).
//!
//! Without the spiral's heading tracking the robot rounds each commanded pair of wheel
//! speeds to whole units, so with v = 10 units the turning radius can only be
//! 260 / k mm (65, 87, 130, 260 mm...): the radius snaps instead of growing, and the area
//! swept (noise off) is 19.4 % below the planned spiral's in 15 s, 48.8 % in 60 s.
//!
//! Run with `cargo test --release --test spiral_driven`.

use std::f64::consts::TAU;
use std::fmt::Write;
use sweep::core::{Point2, Pose, Rect};
use sweep::coverage::{CoverageGrid, HybridSpiral, HybridSpiralParams};
use sweep::khepera::KheperaParams;
use sweep::sim::coverage::{CoverageRun, CoverageRunConfig, run_coverage};

const DT: f64 = 0.01;
const WIDTH: f64 = 0.07;
/// The room (meters): the spiral's radius after 60 s is about 0.35 m.
const SIDE: f64 = 2.0;

fn drive(
    robot: &KheperaParams,
    params: HybridSpiralParams,
    seconds: f64,
    seed: u64,
) -> CoverageRun {
    let world = sweep::sim::arena(SIDE, SIDE, Vec::new()).expect("a valid arena");
    let config = CoverageRunConfig {
        dt: DT,
        seconds,
        path_every: 1,
        seed,
        ..CoverageRunConfig::default()
    };
    let start = Pose::new(0.5 * SIDE, 0.5 * SIDE, 0.0);
    let mut spiral = HybridSpiral::new(params).expect("valid parameters");
    run_coverage(&world, robot.clone(), start, &mut spiral, &config).expect("a run")
}

/// The planned path: the Archimedean spiral r(φ) = r0 + spacing · φ / 2π driven at the
/// set speed from the same start, integrated finely.
fn planned(params: &HybridSpiralParams, seconds: f64) -> Vec<Pose> {
    let fine = 1e-4;
    let mut pose = Pose::new(0.5 * SIDE, 0.5 * SIDE, 0.0);
    let mut radius = params.initial_radius;
    let mut path = vec![pose];
    let steps = (seconds / fine).round() as usize;
    for k in 0..steps {
        let turned = params.speed * fine / radius;
        pose = pose.advanced(params.speed * fine * 0.5, 0.0);
        pose.theta -= turned;
        pose = pose.advanced(params.speed * fine * 0.5, 0.0);
        radius += params.spacing / TAU * turned;
        if (k + 1) % 100 == 0 {
            path.push(pose);
        }
    }
    path
}

/// The mean radius of curvature of each whole revolution of `path` (path length over
/// 2π, revolutions counted on the heading turned clockwise).
fn radius_per_turn(path: &[Pose]) -> Vec<f64> {
    let mut out = Vec::new();
    let (mut turned, mut length) = (0.0, 0.0);
    for w in path.windows(2) {
        let dtheta = sweep::core::math::wrap_angle(w[1].theta - w[0].theta);
        turned -= dtheta;
        length += (w[1].x - w[0].x).hypot(w[1].y - w[0].y);
        if turned >= TAU {
            out.push(length / turned);
            turned = 0.0;
            length = 0.0;
        }
    }
    out
}

fn swept(path: &[Pose]) -> f64 {
    let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(SIDE, SIDE)).expect("a room");
    let mut grid = CoverageGrid::new(room, 0.005, WIDTH, |_| true).expect("a grid");
    for w in path.windows(2) {
        grid.sweep(w[0].position(), w[1].position());
    }
    grid.covered_area()
}

/// Checks the driven path of `params` against the plan; returns what was measured (the
/// per-turn growths, the swept area against the plan's at 15 s and 60 s).
fn check(robot: &KheperaParams, params: HybridSpiralParams, seed: u64) -> Result<String, String> {
    let run = drive(robot, params, 60.0, seed);
    if run.visible_contacts > 0 {
        return Err(format!("{} contact steps", run.visible_contacts));
    }
    let plan = planned(&params, 60.0);
    let driven = radius_per_turn(&run.path);
    let wanted = radius_per_turn(&plan);
    if driven.len() < 3 {
        return Err(format!("only {} revolutions: {driven:?}", driven.len()));
    }
    let growth: Vec<f64> = driven.windows(2).map(|w| w[1] - w[0]).collect();
    for (k, g) in growth.iter().enumerate() {
        if (g - params.spacing).abs() > 0.1 * params.spacing {
            return Err(format!(
                "revolution {k} -> {}: radius grew {:.1} mm, planned {:.1} mm (driven radii {driven:.3?}, planned {wanted:.3?})",
                k + 1,
                g * 1e3,
                params.spacing * 1e3
            ));
        }
    }
    for (k, (d, w)) in driven.iter().zip(&wanted).enumerate() {
        if (d - w).abs() > 0.1 * params.spacing {
            return Err(format!(
                "revolution {k}: mean radius {:.1} mm, planned {:.1} mm",
                d * 1e3,
                w * 1e3
            ));
        }
    }
    let mut measured = format!(
        "growth per turn {:.1?} mm;",
        growth.iter().map(|g| g * 1e3).collect::<Vec<_>>()
    );
    for seconds in [15.0, 60.0] {
        let n = (seconds / DT).round() as usize;
        let area = swept(&run.path[..=n]);
        let plan_area = swept(&plan[..=n]);
        let ratio = area / plan_area;
        if (ratio - 1.0).abs() > 0.05 {
            return Err(format!(
                "in {seconds} s swept {:.0} cm², the planned spiral {:.0} cm² ({:+.1} %)",
                area * 1e4,
                plan_area * 1e4,
                (ratio - 1.0) * 100.0
            ));
        }
        let _ = write!(
            measured,
            " swept in {seconds} s {:+.1} %",
            (ratio - 1.0) * 100.0
        );
    }
    Ok(measured)
}

#[test]
fn the_driven_spiral_grows_as_planned_despite_speed_quantisation() {
    // Quantisation alone (noise off): growth 65.3, 64.8 mm per turn, area within 0.2 %.
    let quantised = KheperaParams::khepera_ii().noise_free();
    let measured = check(&quantised, HybridSpiralParams::default(), 0)
        .unwrap_or_else(|e| panic!("noise off: {e}"));
    eprintln!("noise off: {measured}");
    // With motor noise and slip too: the odometry does not see slip, so the driven
    // spiral strays a little more (area 0-5 % short over these seeds).
    for seed in 0..4 {
        let measured = check(
            &KheperaParams::khepera_ii(),
            HybridSpiralParams::default(),
            seed,
        )
        .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        eprintln!("seed {seed}: {measured}");
    }
}

#[test]
fn without_heading_tracking_the_radius_snaps() {
    // The check can fail: the open-loop spiral (commanded speeds only) does.
    let open = HybridSpiralParams {
        heading_time: 0.0,
        ..HybridSpiralParams::default()
    };
    let quantised = KheperaParams::khepera_ii().noise_free();
    let failure = check(&quantised, open, 0).expect_err("the open-loop spiral snaps");
    eprintln!("open loop: {failure}");
}
