//! The Khepera II model against the reference values: IR calibration (white and
//! black walls, monotone fall with distance), kinematics (a 1 m square, odometry and
//! slip drift), and the world's fast path agreeing with its ray casts.

use approx::assert_relative_eq;
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};
use sweep::core::local::LocalGeometry;
use sweep::khepera::{IrResponse, K_TEAM_TABLE, Khepera, KheperaParams};
use sweep::prelude::*;
use sweep::world::arena::arena_spec;
use sweep::world::{FurnitureSpec, ShapeSpec, World};

/// A 1 × 1 m arena whose walls have reflectivity `walls`.
fn room(walls: f64, furniture: Vec<FurnitureSpec>) -> World {
    let mut spec = arena_spec("room".to_owned(), "R", 1.0, 1.0, furniture);
    spec.wall_reflectivity = walls;
    World::from_spec(&spec).unwrap()
}

/// The readings of a noise-free Khepera whose front sensors (2 and 3, 29 mm ahead of
/// the centre) are `distance` meters from the east wall of `world`, facing it.
fn facing_wall(world: &World, distance: f64, response: IrResponse) -> Vec<u16> {
    let mut params = KheperaParams::khepera_ii().noise_free();
    params.ir.response = response;
    let pose = Pose::new(1.0 - 0.029 - distance, 0.5, 0.0);
    let mut k = Khepera::new(params, pose, 1).unwrap();
    k.sense(world);
    k.proximity().to_vec()
}

#[test]
fn white_wall_reads_the_k_team_table() {
    let world = room(1.0, Vec::new());
    for (mm, expected) in [(10.0, 1000), (20.0, 450), (30.0, 275), (50.0, 150)] {
        let r = facing_wall(&world, mm * 1e-3, IrResponse::k_team());
        assert_eq!(r[2], expected, "sensor 2 at {mm} mm: {r:?}");
        assert_eq!(r[3], expected, "sensor 3 at {mm} mm: {r:?}");
        // Side and rear sensors see nothing (the other walls are ≥ 0.47 m away).
        assert_eq!(r[6], 0);
        assert_eq!(r[7], 0);
    }
    // Every table row, through the interpolation.
    for (d, v) in K_TEAM_TABLE {
        if d >= 0.006 {
            let r = facing_wall(&world, d, IrResponse::k_team());
            assert_eq!(f64::from(r[2]), v.round(), "{d} m");
        }
    }
}

#[test]
fn enki_closed_form_matches_its_table() {
    let world = room(1.0, Vec::new());
    for (mm, expected) in [
        (10.0, 758.0),
        (20.0, 509.0),
        (30.0, 347.0),
        (50.0, 181.0),
        (80.0, 87.0),
    ] {
        let mut params_range = facing_wall(&world, mm * 1e-3, IrResponse::enki());
        let got = f64::from(params_range.remove(2));
        assert!(
            (got - expected).abs() <= 1.0,
            "{mm} mm: {got} vs {expected}"
        );
    }
}

#[test]
fn black_wall_is_seen_only_within_about_ten_mm() {
    let white = room(1.0, Vec::new());
    let black = room(0.0, Vec::new());
    // Black looks 5× farther: at 10 mm it reads as white at 50 mm.
    assert_eq!(facing_wall(&black, 0.010, IrResponse::k_team())[2], 150);
    assert!(facing_wall(&black, 0.006, IrResponse::k_team())[2] > 250);
    assert!(facing_wall(&black, 0.020, IrResponse::k_team())[2] <= 80);
    assert_eq!(facing_wall(&black, 0.030, IrResponse::k_team())[2], 0);
    // while white is plainly seen at 30 and 60 mm.
    assert_eq!(facing_wall(&white, 0.030, IrResponse::k_team())[2], 275);
    assert_eq!(facing_wall(&white, 0.060, IrResponse::k_team())[2], 125);
}

#[test]
fn readings_fall_monotonically_with_distance() {
    for (reflectivity, response) in [
        (1.0, IrResponse::k_team()),
        (0.5, IrResponse::k_team()),
        (1.0, IrResponse::enki()),
        (1.0, IrResponse::webots()),
    ] {
        let world = room(reflectivity, Vec::new());
        let mut last = [u16::MAX; 2];
        let mut saw_something = false;
        for mm in 6..=160 {
            let r = facing_wall(&world, f64::from(mm) * 1e-3, response.clone());
            for (k, s) in [2, 3].into_iter().enumerate() {
                assert!(
                    r[s] <= last[k],
                    "{response:?} ρ={reflectivity}: {mm} mm gives {r:?}"
                );
                last[k] = r[s];
            }
            saw_something |= r[2] > 0;
        }
        assert!(saw_something);
        assert_eq!(last, [0, 0]);
    }
}

#[test]
fn oblique_walls_read_lower_on_the_far_side() {
    // Turned 30° to the left of the wall's normal: the right sensors (3, 4) are nearer.
    let world = room(1.0, Vec::new());
    let params = KheperaParams::khepera_ii().noise_free();
    let mut k = Khepera::new(params, Pose::new(0.93, 0.5, 30f64.to_radians()), 1).unwrap();
    k.sense(&world);
    let r = k.proximity();
    assert!(r[3] > r[2] && r[4] > r[1], "{r:?}");
}

/// Drives `distance` meters straight at 80 mm/s (10 units) or turns `angle` radians
/// on the spot at 80 mm/s per wheel, in 10 ms steps with a last partial step.
fn drive(k: &mut Khepera, world: &dyn Geometry, speeds: WheelSpeeds, seconds: f64) {
    k.set_wheel_speeds(speeds).unwrap();
    let dt = 0.01;
    let mut left = seconds;
    while left > 1e-12 {
        let step = left.min(dt);
        k.advance(step, world).unwrap();
        left -= step;
    }
}

fn square(k: &mut Khepera, world: &dyn Geometry, side: f64) {
    let v = 0.08;
    let omega = 2.0 * v / k.wheel_base();
    for _ in 0..4 {
        drive(k, world, WheelSpeeds::new(v, v), side / v);
        drive(k, world, WheelSpeeds::new(-v, v), FRAC_PI_2 / omega);
    }
}

#[test]
fn one_metre_square_returns_to_the_start() {
    let start = Pose::new(0.0, 0.0, 0.0);
    let mut k = Khepera::new(KheperaParams::khepera_ii().noise_free(), start, 3).unwrap();
    square(&mut k, &OpenSpace, 1.0);
    let p = k.pose();
    assert!((p.position() - start.position()).norm() < 1e-3, "{p:?}");
    assert_relative_eq!(sweep::core::math::wrap_angle(p.theta), 0.0, epsilon = 1e-9);
    // The odometry integrates whole pulses of 0.08 mm: it agrees to within a few pulses.
    let o = k.odometry();
    let gap = (o.position() - p.position()).norm();
    assert!(gap < 2e-3, "odometry {o:?} vs true {p:?}: {gap} m");
    assert!(sweep::core::math::wrap_angle(o.theta - p.theta).abs() < 0.01);
    // 4 × (1 m + a quarter turn of each wheel) of pulses.
    let per_wheel = 4.0 * (1.0 + FRAC_PI_2 * 0.026) / 0.08e-3;
    let [l, r] = k.encoder_pulses();
    assert!((r as f64 - per_wheel).abs() <= 2.0, "{r} vs {per_wheel}");
    assert!(
        (l as f64 - (4.0 - 4.0 * FRAC_PI_2 * 0.026) / 0.08e-3).abs() <= 2.0,
        "{l}"
    );
}

#[test]
fn slip_makes_odometry_drift_more_the_farther_it_drives() {
    let params = KheperaParams {
        motor_noise: 0.0,
        ..KheperaParams::khepera_ii()
    };
    let mut drift = [0.0; 3];
    let seeds = 24;
    for seed in 0..seeds {
        let mut k = Khepera::new(params.clone(), Pose::default(), seed).unwrap();
        let mut driven = 0.0;
        for (i, until) in [0.5, 2.0, 8.0].into_iter().enumerate() {
            drive(
                &mut k,
                &OpenSpace,
                WheelSpeeds::new(0.2, 0.2),
                (until - driven) / 0.2,
            );
            driven = until;
            drift[i] +=
                (k.odometry().position() - k.pose().position()).norm() / f64::from(seeds as u32);
        }
    }
    assert!(drift[0] > 0.0);
    assert!(drift[0] < drift[1] && drift[1] < drift[2], "{drift:?}");
    // With the slip off, the odometry of a straight run stays within a pulse.
    let mut k = Khepera::new(KheperaParams::khepera_ii().noise_free(), Pose::default(), 0).unwrap();
    drive(&mut k, &OpenSpace, WheelSpeeds::new(0.2, 0.2), 40.0);
    assert!((k.odometry().position() - k.pose().position()).norm() < 1e-4);
}

#[test]
fn the_same_seed_gives_the_same_noisy_run() {
    let world = room(0.9, Vec::new());
    let run = |seed| {
        let mut k = Khepera::new(
            KheperaParams::khepera_ii(),
            Pose::new(0.5, 0.5, PI / 5.0),
            seed,
        )
        .unwrap();
        let mut out = Vec::new();
        for i in 0..300 {
            let w = if i % 100 < 70 {
                WheelSpeeds::new(0.3, 0.3)
            } else {
                WheelSpeeds::new(-0.1, 0.1)
            };
            k.set_wheel_speeds(w).unwrap();
            k.advance(0.02, &world).unwrap();
            out.push((k.pose(), k.odometry(), k.proximity().to_vec()));
        }
        out
    };
    assert_eq!(run(11), run(11));
    assert_ne!(run(11), run(12));
}

#[test]
fn vacuum_preset_is_bigger_and_slower() {
    let v = KheperaParams::vacuum();
    assert!((v.radius - 0.17).abs() < 1e-12 && (v.max_speed - 0.3).abs() < 1e-12);
    let mut k = Khepera::new(v, Pose::new(0.5, 0.5, 0.0), 1).unwrap();
    k.set_wheel_speeds(WheelSpeeds::new(1.0, 1.0)).unwrap();
    assert!((k.commanded_wheel_speeds().left - 0.3).abs() < 1e-12);
    let world = room(0.9, Vec::new());
    for _ in 0..400 {
        k.advance(0.01, &world).unwrap();
        assert!(
            world
                .disc_contact(k.pose().position(), 0.17)
                .is_none_or(|c| c.depth < 1e-9)
        );
    }
    assert!(k.pose().x > 1.0 - 0.17 - 1e-6);
    assert!(k.proximity()[2] > 800);
}

/// A world with the office's walls and some furniture of every shape and shade.
fn furnished_office() -> World {
    let mut spec = World::paper_office().to_spec();
    spec.furniture.push(FurnitureSpec {
        id: "black box".to_owned(),
        shape: ShapeSpec::Rectangle {
            top_left: [6.0, 5.6],
            bottom_right: [6.5, 5.2],
        },
        reflectivity: 0.0,
    });
    spec.furniture.push(FurnitureSpec {
        id: "bin".to_owned(),
        shape: ShapeSpec::Circle {
            centre: [8.0, 4.6],
            radius: 0.2,
        },
        reflectivity: 0.6,
    });
    spec.furniture.push(FurnitureSpec {
        id: "wedge".to_owned(),
        shape: ShapeSpec::ConvexPolygon {
            points: vec![[9.0, 5.0], [9.6, 5.1], [9.2, 5.7]],
        },
        reflectivity: 1.0,
    });
    World::from_spec(&spec).unwrap()
}

/// The world without its fast path: every query goes to its index.
struct NoFastPath<'a>(&'a World);

impl Geometry for NoFastPath<'_> {
    fn cast_ray(&self, o: Point2, d: Vector2, m: f64) -> Option<RayHit> {
        self.0.cast_ray(o, d, m)
    }
    fn disc_contact(&self, c: Point2, r: f64) -> Option<DiscContact> {
        self.0.disc_contact(c, r)
    }
    fn cast_disc(&self, cast: DiscCast) -> Option<DiscCastHit> {
        self.0.cast_disc(cast)
    }
    fn bounds(&self) -> Rect {
        self.0.bounds()
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: proptest::test_runner::RngSeed::Fixed(256),
        ..ProptestConfig::default()
    })]

    /// The patches a world lists answer ray casts and disc sweeps as its index does.
    #[test]
    fn fast_path_agrees_with_the_world(
        x in 0.1f64..14.9, y in 0.1f64..9.9, angle in -PI..PI,
        radius in 0.01f64..0.2, length in 0.0f64..0.5,
    ) {
        let world = furnished_office();
        let o = Point2::new(x, y);
        // Patches are outlines: rays start outside every obstacle (as a robot's sensors do).
        prop_assume!(world.disc_is_free(o, 1e-6));
        let dir = Vector2::new(angle.cos(), angle.sin());
        let reach = length + radius + 1e-3;
        let region = Rect::new(
            Point2::new(x - reach, y - reach),
            Point2::new(x + reach, y + reach),
        ).unwrap();
        let mut local = LocalGeometry::default();
        local.reset(region);
        prop_assert!(world.surfaces_in(&region, local.patches_mut()));
        let a = world.cast_ray(o, dir, length);
        let b = local.cast_ray(o, dir, length);
        prop_assert_eq!(a.is_some(), b.is_some(), "{:?} vs {:?}", a, b);
        if let (Some(a), Some(b)) = (a, b) {
            prop_assert!((a.distance - b.distance).abs() < 1e-9);
            prop_assert_eq!(a.reflectivity, b.reflectivity);
            prop_assert_eq!(a.surface, b.surface);
        }
        if world.disc_is_free(o, radius) {
            let a = world.cast_disc(DiscCast { centre: o, radius, direction: dir, max_distance: length });
            let b = local.cast_disc(DiscCast { centre: o, radius, direction: dir, max_distance: length });
            prop_assert_eq!(a.is_some(), b.is_some(), "{:?} vs {:?}", a, b);
            if let (Some(a), Some(b)) = (a, b) {
                // the two sweeps' root finders stop within a few tenths of a micrometre of
                // each other near a grazing contact (seen: 1.9e-7 m at 0.217 m)
                prop_assert!((a.distance - b.distance).abs() < 1e-6, "{:?} vs {:?}", a, b);
            }
        }
        // Patches are outlines: they agree on contacts of a disc whose centre is outside
        // every obstacle.
        match world.disc_contact(o, radius) {
            Some(c) if c.depth < radius - 1e-9 => prop_assert!(!local.disc_is_free(o, radius)),
            Some(_) => {}
            None => prop_assert!(local.disc_is_free(o, radius)),
        }
    }

    /// A Khepera reads and moves the same with and without the fast path.
    #[test]
    fn khepera_is_the_same_without_the_fast_path(
        x in 0.2f64..14.8, y in 0.2f64..9.8, theta in -PI..PI, seed in 0u64..1000,
    ) {
        let world = furnished_office();
        prop_assume!(world.disc_is_free(Point2::new(x, y), 0.035));
        let mut a = Khepera::new(KheperaParams::khepera_ii(), Pose::new(x, y, theta), seed).unwrap();
        let mut b = a.clone();
        let slow = NoFastPath(&world);
        // The same until the first contact (parry's sweeps and the analytic ones then
        // differ by rounding); neither ever overlaps anything.
        let mut same = true;
        for i in 0..20 {
            let w = if i < 10 { WheelSpeeds::new(0.5, 0.45) } else { WheelSpeeds::new(1.0, 1.0) };
            a.set_wheel_speeds(w).unwrap();
            b.set_wheel_speeds(w).unwrap();
            a.advance(0.05, &world).unwrap();
            b.advance(0.05, &slow).unwrap();
            for k in [&a, &b] {
                let c = world.disc_contact(k.pose().position(), 0.035);
                prop_assert!(c.is_none_or(|c| c.depth <= 1e-9), "{:?}", c);
            }
            same &= a.contacts().is_empty() && b.contacts().is_empty();
            if same {
                prop_assert!((a.pose().position() - b.pose().position()).norm() < 1e-9);
                prop_assert_eq!(a.proximity(), b.proximity());
            }
        }
    }
}
