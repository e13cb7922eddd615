//! The simulation: no body ever overlaps a wall, furniture or another robot (proptest
//! over random rooms, starts, commands and steps), and runs are reproducible bit for bit.

mod common;

use proptest::prelude::*;
use sweep::khepera::KheperaParams;
use sweep::prelude::*;
use sweep::sim::{BumpAndTurn, Command, Scripted, SimConfig, Simulation, Trace, arena};
use sweep::world::{FurnitureSpec, ShapeSpec, SvgOptions, World};

/// A piece of furniture from (kind, x, y, size, reflectivity) in a 1 × 0.8 m arena.
fn furniture(
    i: usize,
    (kind, x, y, size, reflectivity): (u8, f64, f64, f64, f64),
) -> FurnitureSpec {
    let shape = match kind {
        0 => ShapeSpec::Rectangle {
            top_left: [x, y + size],
            bottom_right: [x + 1.5 * size, y],
        },
        1 => ShapeSpec::Circle {
            centre: [x + size, y + size],
            radius: size,
        },
        _ => ShapeSpec::ConvexPolygon {
            points: vec![
                [x, y],
                [x + 2.0 * size, y + 0.3 * size],
                [x + 0.5 * size, y + 1.5 * size],
            ],
        },
    };
    FurnitureSpec {
        id: format!("f{i}"),
        shape,
        reflectivity,
    }
}

fn overlaps(world: &World, sim: &Simulation<World>) -> Option<String> {
    let robots = sim.robots();
    for (i, r) in robots.iter().enumerate() {
        let c = r.pose().position();
        if let Some(contact) = world.disc_contact(c, r.radius()) {
            if contact.depth > 1e-9 {
                return Some(format!("robot {i} at {c:?} overlaps {contact:?}"));
            }
        }
        for (j, q) in robots.iter().enumerate().skip(i + 1) {
            let d = (q.pose().position() - c).norm();
            if d < r.radius() + q.radius() - 1e-9 {
                return Some(format!("robots {i} and {j} overlap: {d} m apart"));
            }
        }
    }
    None
}

proptest! {
    #![proptest_config(common::proptest_config(48))]

    /// Random furniture, random starts, random wheel commands up to full speed (and
    /// beyond: they are clamped) and random steps up to 50 ms: no overlap after any step.
    #[test]
    fn bodies_never_overlap(
        pieces in prop::collection::vec((0u8..3, 0.05f64..0.8, 0.05f64..0.6, 0.02f64..0.1, 0.0f64..1.0), 0..5),
        starts in prop::collection::vec((0.04f64..0.96, 0.04f64..0.76, -3.2f64..3.2), 1..5),
        commands in prop::collection::vec((-1.2f64..1.2, -1.2f64..1.2), 8),
        dt in 0.001f64..0.05,
        seed in 0u64..1000,
    ) {
        let world = arena(1.0, 0.8, pieces.iter().copied().enumerate().map(|(i, p)| furniture(i, p)).collect());
        prop_assume!(world.is_ok());
        let world = world.unwrap();
        let mut sim = Simulation::new(world.clone(), SimConfig { dt, seed, record_every: 0 }).unwrap();
        for (k, &(x, y, theta)) in starts.iter().enumerate() {
            // Each robot replays the commands from its own offset, 5 steps each.
            let script: Vec<Command> = (0..60)
                .map(|s| {
                    let (l, r) = commands[(s / 5 + k) % commands.len()];
                    Command::Wheels(WheelSpeeds::new(l, r))
                })
                .collect();
            // Starts that are not free are refused; skip them.
            let _ = sim.add_khepera(KheperaParams::khepera_ii(), Pose::new(x, y, theta), Scripted::new(script));
        }
        prop_assume!(!sim.robots().is_empty());
        prop_assert!(overlaps(&world, &sim).is_none());
        for _ in 0..60 {
            sim.step().unwrap();
            let fault = overlaps(&world, &sim);
            prop_assert!(fault.is_none(), "{}", fault.unwrap_or_default());
        }
    }
}

#[test]
fn crowded_arena_stays_apart_and_bumps_are_reported() {
    // 12 bump-and-turn Kheperas at full speed in a 40 × 50 cm arena, 50 ms steps.
    let world = arena(0.4, 0.5, Vec::new()).unwrap();
    let mut sim = Simulation::new(
        world.clone(),
        SimConfig {
            dt: 0.05,
            seed: 5,
            record_every: 1,
        },
    )
    .unwrap();
    for i in 0..12 {
        let (x, y) = (
            0.06 + 0.095 * f64::from(i % 4),
            0.07 + 0.12 * f64::from(i / 4),
        );
        let mut fast = BumpAndTurn::default();
        fast.speed = 1.0;
        fast.threshold = 1024; // blind: only bumps stop it
        sim.add_khepera(
            KheperaParams::khepera_ii(),
            Pose::new(x, y, f64::from(i)),
            fast,
        )
        .unwrap();
    }
    let mut robot_bumps = 0;
    for _ in 0..400 {
        sim.step().unwrap();
        assert_eq!(overlaps(&world, &sim), None);
        for r in sim.robots() {
            robot_bumps += r
                .contacts()
                .iter()
                .filter(|c| c.surface == Surface::Other)
                .count();
        }
    }
    assert!(robot_bumps > 0);
    let trace = sim.trace().unwrap();
    assert!(
        trace
            .frames
            .iter()
            .flat_map(|f| &f.robots)
            .any(|r| !r.contacts.is_empty())
    );
}

#[test]
fn placing_a_robot_in_an_obstacle_is_an_error() {
    let world = arena(0.4, 0.5, Vec::new()).unwrap();
    let mut sim = Simulation::new(world, SimConfig::default()).unwrap();
    let k = KheperaParams::khepera_ii();
    assert!(
        sim.add_khepera(k.clone(), Pose::new(0.01, 0.2, 0.0), BumpAndTurn::default())
            .is_err()
    );
    sim.add_khepera(k.clone(), Pose::new(0.2, 0.2, 0.0), BumpAndTurn::default())
        .unwrap();
    assert!(
        sim.add_khepera(k, Pose::new(0.25, 0.2, 0.0), BumpAndTurn::default())
            .is_err()
    );
    assert!(
        Simulation::new(
            arena(0.4, 0.5, Vec::new()).unwrap(),
            SimConfig {
                dt: f64::NAN,
                ..SimConfig::default()
            }
        )
        .is_err()
    );
}

fn run(seed: u64, robots: usize, seconds: f64) -> Trace {
    let world = arena(0.8, 0.5, vec![furniture(0, (0, 0.5, 0.2, 0.08, 0.3))]).unwrap();
    let mut sim = Simulation::new(
        world,
        SimConfig {
            dt: 0.01,
            seed,
            record_every: 5,
        },
    )
    .unwrap();
    let starts = [(0.1, 0.1, 0.5), (0.7, 0.4, 2.0), (0.3, 0.4, -1.0)];
    for &(x, y, theta) in starts.iter().take(robots) {
        sim.add_khepera(
            KheperaParams::khepera_ii(),
            Pose::new(x, y, theta),
            BumpAndTurn::default(),
        )
        .unwrap();
    }
    sim.run_for(seconds).unwrap();
    sim.take_trace().unwrap()
}

#[test]
fn the_same_seed_gives_the_same_trace_and_another_seed_another() {
    let a = run(42, 3, 20.0);
    let b = run(42, 3, 20.0);
    assert_eq!(a, b);
    assert_eq!(a.to_json(), b.to_json());
    let c = run(43, 3, 20.0);
    assert_ne!(a.frames, c.frames);
    assert_eq!(a.frames.len(), 400);
}

#[test]
fn adding_a_robot_does_not_change_the_others_noise() {
    // Over 1 s the robots stay far apart, so robot 0 and 1 see the same noise either way.
    let two = run(9, 2, 1.0);
    let three = run(9, 3, 1.0);
    for (f2, f3) in two.frames.iter().zip(&three.frames) {
        assert_eq!(f2.robots[..2], f3.robots[..2]);
    }
}

#[test]
fn trace_round_trips_through_json_and_draws() {
    let trace = run(1, 2, 3.0);
    let back = Trace::from_json(&trace.to_json()).unwrap();
    assert_eq!(back, trace);
    assert!(Trace::from_json("{").is_err());
    let world = arena(0.8, 0.5, vec![furniture(0, (0, 0.5, 0.2, 0.08, 0.3))]).unwrap();
    let svg = trace.to_svg(
        &world,
        SvgOptions {
            scale: 1000.0,
            ..SvgOptions::default()
        },
    );
    let plain = world.to_svg_with(SvgOptions {
        scale: 1000.0,
        ..SvgOptions::default()
    });
    // 2 true paths and 2 dashed odometry paths over the world's own picture
    assert_eq!(
        svg.matches("<polyline").count(),
        plain.matches("<polyline").count() + 4
    );
    assert_eq!(svg.matches("stroke-dasharray").count(), 2);
    assert!(svg.trim_end().ends_with("</svg>"));
}
