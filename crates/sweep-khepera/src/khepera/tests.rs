use super::*;
use sweep_core::OpenSpace;
use sweep_core::Surface;
use sweep_core::local::Patch;
use sweep_core::local::Primitive;
use sweep_core::{RayHit, Rect};

fn wall_at(x: Real, reflectivity: Real) -> LocalGeometry {
    let region = Rect::new(Point2::new(-10.0, -10.0), Point2::new(10.0, 10.0)).unwrap();
    LocalGeometry::new(
        region,
        vec![Patch {
            primitive: Primitive::Segment {
                a: Point2::new(x, -5.0),
                b: Point2::new(x, 5.0),
            },
            reflectivity,
            surface: Surface::Wall,
        }],
    )
}

#[test]
fn prepared_response_matches_the_parameters() {
    // a dense table: several rows a bucket, looked up by walking
    let dense = (1..100)
        .map(|i| (f64::from(i) * 1e-3, 1000.0 / f64::from(i)))
        .collect();
    for response in [
        crate::IrResponse::k_team(),
        crate::IrResponse::webots(),
        crate::IrResponse::enki(),
        crate::IrResponse::Table(dense),
    ] {
        let fast = Response::new(&response, 0.12);
        if let (crate::IrResponse::Table(rows), Response::Table(t)) = (&response, &fast) {
            // one bucket is 1.875 mm: only the dense table needs the walk
            assert_eq!(t.sparse, rows.len() < 20);
        }
        for i in 0..14_000 {
            let d = f64::from(i) * 1e-5;
            let (a, b) = (response.value(d, 0.12), fast.value(d));
            assert!((a - b).abs() < 1e-9, "{response:?} at {d}: {a} vs {b}");
        }
    }
}

#[test]
fn speeds_are_quantised_and_limited() {
    let mut k = Khepera::new(KheperaParams::khepera_ii(), Pose::default(), 1).unwrap();
    k.set_wheel_speeds(WheelSpeeds::new(0.0831, -0.0121))
        .unwrap();
    let c = k.commanded_wheel_speeds();
    assert!((c.left - 0.080).abs() < 1e-12 && (c.right + 0.016).abs() < 1e-12);
    k.set_wheel_speeds(WheelSpeeds::new(Real::INFINITY, -5.0))
        .unwrap();
    let c = k.commanded_wheel_speeds();
    assert!((c.left - 1.016).abs() < 1e-12 && (c.right + 1.016).abs() < 1e-12);
    assert!(
        k.set_wheel_speeds(WheelSpeeds::new(Real::NAN, 0.0))
            .is_err()
    );
    assert!(k.advance(0.0, &OpenSpace).is_err());
    assert!(k.advance(Real::NAN, &OpenSpace).is_err());
    // a repeated request keeps its command; NaN is refused even as a first request
    for _ in 0..2 {
        k.set_wheel_speeds(WheelSpeeds::new(0.0831, -0.0121))
            .unwrap();
        let c = k.commanded_wheel_speeds();
        assert!((c.left - 0.080).abs() < 1e-12 && (c.right + 0.016).abs() < 1e-12);
    }
    let mut fresh = Khepera::new(KheperaParams::khepera_ii(), Pose::default(), 1).unwrap();
    let nan = WheelSpeeds::new(Real::NAN, Real::NAN);
    assert!(fresh.set_wheel_speeds(nan).is_err());
}

#[test]
fn noise_draws_as_rand_does() {
    // the motor noise as `random_range`, the slip and IR noise as `StandardNormal`
    let rng = ChaCha8Rng::seed_from_u64(4);
    let params = KheperaParams::khepera_ii().noise_free();
    let mut k = Khepera::with_rng(params, Pose::default(), rng.clone()).unwrap();
    let mut rng = rng;
    for _ in 0..10_000 {
        let (a, b): (Real, Real) = (k.uniform(0.95, 1.05), rng.random_range(0.95..1.05));
        assert_eq!(a.to_bits(), b.to_bits());
        let g: Real = rng.sample(rand_distr::StandardNormal);
        assert_eq!(k.gaussian().to_bits(), g.to_bits());
    }
}

#[test]
fn acceleration_ramps_the_speed() {
    let params = KheperaParams {
        acceleration: 0.2,
        ..KheperaParams::khepera_ii().noise_free()
    };
    let mut k = Khepera::new(params, Pose::default(), 1).unwrap();
    k.set_wheel_speeds(WheelSpeeds::new(0.08, 0.08)).unwrap();
    k.advance(0.1, &OpenSpace).unwrap();
    assert!((k.wheel_speeds().left - 0.02).abs() < 1e-12);
    for _ in 0..10 {
        k.advance(0.1, &OpenSpace).unwrap();
    }
    assert!((k.wheel_speeds().left - 0.08).abs() < 1e-12);
}

#[test]
fn motor_noise_is_seeded_and_bounded() {
    let run = |seed| {
        let mut k = Khepera::new(KheperaParams::khepera_ii(), Pose::default(), seed).unwrap();
        k.set_wheel_speeds(WheelSpeeds::new(0.08, 0.08)).unwrap();
        k.advance(0.01, &OpenSpace).unwrap();
        k.wheel_speeds()
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3), run(4));
    let w = run(5);
    assert!(w.left >= 0.08 * 0.95 && w.left <= 0.08 * 1.05);
}

#[test]
fn stops_at_a_wall_and_reports_a_bump() {
    let world = wall_at(0.2, 0.9);
    let mut k = Khepera::new(KheperaParams::khepera_ii(), Pose::default(), 2).unwrap();
    k.set_wheel_speeds(WheelSpeeds::new(1.0, 1.0)).unwrap();
    let mut bumps = 0;
    for _ in 0..50 {
        k.advance(0.05, &world).unwrap();
        bumps += k.contacts().len();
        assert!(k.pose().x <= 0.2 - 0.035);
    }
    assert!(bumps > 0);
    assert!(k.pose().x > 0.2 - 0.035 - 1e-6);
    // Front sensors saturate-ish against the wall: far above the rear ones.
    let r = k.proximity();
    assert!(r[2] > 800 && r[3] > 800 && r[6] < 300);
}

#[test]
fn slower_path_agrees_with_the_fast_path() {
    /// The same patches, but without the fast path.
    struct Slow(LocalGeometry);
    impl Geometry for Slow {
        fn cast_ray(&self, o: Point2, d: Vector2, m: Real) -> Option<RayHit> {
            self.0.cast_ray(o, d, m)
        }
        fn disc_contact(&self, c: Point2, r: Real) -> Option<sweep_core::DiscContact> {
            self.0.disc_contact(c, r)
        }
        fn cast_disc(&self, cast: sweep_core::DiscCast) -> Option<sweep_core::DiscCastHit> {
            self.0.cast_disc(cast)
        }
        fn bounds(&self) -> Rect {
            self.0.bounds()
        }
    }
    let fast = wall_at(0.15, 0.5);
    let slow = Slow(fast.clone());
    let mut a = Khepera::new(KheperaParams::khepera_ii(), Pose::new(0.0, 0.0, 0.3), 9).unwrap();
    let mut b = a.clone();
    for k in [&mut a, &mut b] {
        k.set_wheel_speeds(WheelSpeeds::new(0.3, 0.25)).unwrap();
    }
    for _ in 0..100 {
        a.advance(0.02, &fast).unwrap();
        b.advance(0.02, &slow).unwrap();
        assert_eq!(a.pose(), b.pose());
        assert_eq!(a.proximity(), b.proximity());
    }
}
