//! Tests of the coverage grid.

use super::*;
use approx::assert_relative_eq;

fn arena() -> Rect {
    Rect::new(Point2::new(0.0, 0.0), Point2::new(0.8, 0.5)).unwrap()
}

#[test]
fn a_straight_sweep_covers_a_stadium() {
    let mut g = CoverageGrid::new(arena(), 0.002, 0.07, |_| true).unwrap();
    g.sweep(Point2::new(0.2, 0.25), Point2::new(0.6, 0.25));
    let stadium = 0.07 * 0.4 + std::f64::consts::PI * 0.035 * 0.035;
    assert_relative_eq!(g.covered_area(), stadium, max_relative = 0.01);
    let m = g.metrics(0.08, 5.0);
    // One pass: ρ = w L / (w L + end caps), a little below 1.
    assert_relative_eq!(m.redundancy, 0.07 * 0.4 / stadium, max_relative = 0.01);
    // Going back over the same line doubles the path, not the area.
    g.sweep(Point2::new(0.6, 0.25), Point2::new(0.2, 0.25));
    assert_relative_eq!(g.covered_area(), stadium, max_relative = 0.01);
    assert_relative_eq!(
        g.metrics(0.08, 10.0).redundancy,
        2.0 * 0.07 * 0.4 / stadium,
        max_relative = 0.01
    );
}

#[test]
fn obstacles_are_not_free_and_never_covered() {
    let blocked = |p: Point2| !(p.x > 0.3 && p.x < 0.5 && p.y > 0.2 && p.y < 0.3);
    let mut g = CoverageGrid::new(arena(), 0.005, 0.07, blocked).unwrap();
    assert_relative_eq!(g.free_area(), 0.8 * 0.5 - 0.2 * 0.1, max_relative = 0.01);
    g.sweep(Point2::new(0.1, 0.25), Point2::new(0.7, 0.25));
    assert!(!g.is_swept(Point2::new(0.4, 0.25)));
    assert!(g.is_swept(Point2::new(0.2, 0.25)));
    assert!(g.covered_area() <= g.free_area());
}

#[test]
fn efficiency_compares_with_the_physical_limit() {
    let mut g = CoverageGrid::new(arena(), 0.005, 0.07, |_| true).unwrap();
    // 0.56 m at 0.08 m/s takes 7 s: a straight line is as good as it gets.
    g.sweep(Point2::new(0.1, 0.25), Point2::new(0.66, 0.25));
    let m = g.metrics(0.08, 7.0);
    assert!(
        m.efficiency > 0.95 && m.efficiency < 1.1,
        "{}",
        m.efficiency
    );
}

#[test]
fn interleaved_sweepers_keep_their_own_passes() {
    let bounds = Rect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 0.5)).unwrap();
    let mut g = CoverageGrid::new(bounds, 0.01, 0.07, |_| true).unwrap();
    for k in 0..40 {
        let x = 0.1 + 0.01 * f64::from(k);
        g.sweep_by(0, Point2::new(x, 0.1), Point2::new(x + 0.01, 0.1));
        g.sweep_by(1, Point2::new(x, 0.4), Point2::new(x + 0.01, 0.4));
    }
    assert_eq!(g.passes(Point2::new(0.3, 0.1)), 1);
    assert_eq!(g.passes(Point2::new(0.3, 0.4)), 1);
    // robot 1 crossing robot 0's lane is a second pass there
    g.sweep_by(1, Point2::new(0.3, 0.0), Point2::new(0.3, 0.2));
    assert_eq!(g.passes(Point2::new(0.3, 0.1)), 2);
    // a sweeper past the limit counts every call
    g.sweep_by(usize::MAX, Point2::new(0.8, 0.25), Point2::new(0.81, 0.25));
    g.sweep_by(usize::MAX, Point2::new(0.81, 0.25), Point2::new(0.82, 0.25));
    assert_eq!(g.passes(Point2::new(0.81, 0.25)), 2);
}

#[test]
fn one_pass_in_many_steps_counts_once_and_a_return_twice() {
    let mut g = CoverageGrid::new(arena(), 0.005, 0.07, |_| true).unwrap();
    for k in 0..100 {
        let x = 0.1 + 0.004 * f64::from(k);
        g.sweep(Point2::new(x, 0.25), Point2::new(x + 0.004, 0.25));
    }
    assert_eq!(g.passes(Point2::new(0.3, 0.25)), 1);
    assert_eq!(g.passes(Point2::new(0.3, 0.4)), 0);
    // standing still keeps the pass going
    g.sweep(Point2::new(0.5, 0.25), Point2::new(0.5, 0.25));
    assert_eq!(g.passes(Point2::new(0.49, 0.25)), 1);
    g.sweep(Point2::new(0.5, 0.26), Point2::new(0.1, 0.26));
    g.sweep(Point2::new(0.1, 0.26), Point2::new(0.1, 0.26));
    g.sweep(Point2::new(0.1, 0.25), Point2::new(0.5, 0.25));
    assert_eq!(g.passes(Point2::new(0.3, 0.25)), 3);
    assert_eq!(g.pass_counts().len(), g.columns() * g.rows());
    assert_eq!(g.free_cells().len(), g.columns() * g.rows());
}

/// A wandering path of short steps (a fixed pseudo-random sequence), with stops,
/// reversals and steps off the grid.
fn wander(steps: usize) -> Vec<Point2> {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut p, mut heading) = (Point2::new(0.4, 0.25), 0.0f64);
    let mut out = vec![p];
    for _ in 0..steps {
        let r = next();
        if r < 0.05 {
            heading += std::f64::consts::PI * next();
        }
        let step = if r > 0.97 { 0.0 } else { 0.002 + 0.01 * next() };
        p += sweep_core::Vector2::new(heading.cos(), heading.sin()) * step;
        if !(-0.1..0.9).contains(&p.x) || !(-0.1..0.6).contains(&p.y) {
            heading += 2.0;
            p = Point2::new(p.x.clamp(-0.1, 0.9), p.y.clamp(-0.1, 0.6));
        }
        out.push(p);
    }
    out
}

#[test]
fn ceil_and_floor_are_the_standard_ones() {
    let mut xs = vec![
        0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 2.5e15, -2.5e15, 1e300, -1e300,
    ];
    xs.extend([f64::INFINITY, f64::NEG_INFINITY, 4_503_599_627_370_495.5]);
    xs.extend((0..20_000).map(|k| (f64::from(k) - 10_000.0) * 0.013_7));
    xs.extend((0..2000).map(|k| f64::from(k) * 0.25 - 250.0));
    for x in xs {
        assert_eq!(
            ceil(x).to_bits() | (1 << 63),
            x.ceil().to_bits() | (1 << 63),
            "{x}"
        );
        assert_eq!(
            floor(x).to_bits() | (1 << 63),
            x.floor().to_bits() | (1 << 63),
            "{x}"
        );
        assert_eq!(ceil(x), x.ceil(), "{x}");
        assert_eq!(floor(x), x.floor(), "{x}");
    }
    assert!(ceil(f64::NAN).is_nan() && floor(f64::NAN).is_nan());
}

#[test]
fn a_lone_sweeper_counts_passes_as_shared_sweeping_does() {
    let blocked = |p: Point2| !(p.x > 0.3 && p.x < 0.35 && p.y > 0.2 && p.y < 0.3);
    let path = wander(4000);
    let mut lone = CoverageGrid::new(arena(), 0.005, 0.07, blocked).unwrap();
    let mut stamped = lone.clone();
    // a sweeper 1 far off the grid ends the lone mode without touching a cell
    let far = Point2::new(-5.0, -5.0);
    stamped.sweep_by(1, far, far);
    for w in path.windows(2) {
        lone.sweep(w[0], w[1]);
        stamped.sweep(w[0], w[1]);
    }
    assert!(lone.lone && !stamped.lone);
    assert_eq!(lone.pass_counts(), stamped.pass_counts());
    assert_eq!(lone.covered_cells, stamped.covered_cells);
    assert!(
        lone.pass_counts().iter().any(|&p| p > 2),
        "the path recrosses"
    );
    // a second sweeper joining mid-run: the same as shared sweeping from the start
    let (mut a, mut b) = (lone.clone(), stamped.clone());
    for (k, w) in path.windows(2).enumerate().take(1500) {
        let sweeper = usize::from(k % 3 == 0);
        let shift = sweep_core::Vector2::new(0.0, 0.01 * sweeper as f64);
        a.sweep_by(sweeper, w[0] + shift, w[1] + shift);
        b.sweep_by(sweeper, w[0] + shift, w[1] + shift);
    }
    assert!(!a.lone);
    assert_eq!(a.pass_counts(), b.pass_counts());
    assert_eq!(a.covered_cells, b.covered_cells);
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config {
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_2026),
        ..proptest::test_runner::Config::default()
    })]

    /// A straight pass of length L sweeps the footprint's stadium, width × L plus the
    /// two half-disc end caps, to within one cell's width along its outline: every
    /// boundary point of the raster is within half a cell of the true one, so the
    /// area is off by at most half a cell times the perimeter.
    #[test]
    fn a_straight_pass_sweeps_width_times_length(
        x0 in 0.1f64..0.3, y0 in 0.1f64..0.4, length in 0.0f64..0.4, angle in 0.0f64..std::f64::consts::TAU,
        width in 0.02f64..0.1, cell in 0.002f64..0.01,
    ) {
        let big = Rect::new(Point2::new(-1.0, -1.0), Point2::new(2.0, 2.0)).unwrap();
        let mut g = CoverageGrid::new(big, cell, width, |_| true).unwrap();
        let a = Point2::new(x0, y0);
        let b = a + sweep_core::Vector2::new(angle.cos(), angle.sin()) * length;
        g.sweep(a, b);
        let r = width / 2.0;
        let exact = width * length + std::f64::consts::PI * r * r;
        let perimeter = 2.0 * length + std::f64::consts::TAU * r;
        let err = (g.covered_area() - exact).abs();
        proptest::prop_assert!(err <= 0.5 * cell * perimeter + cell * cell, "area {} vs {}", g.covered_area(), exact);
        proptest::prop_assert!((g.path_length() - length).abs() < 1e-12);
    }

    /// The closed-form row spans sweep exactly the cells whose centre is within half
    /// the width of the segment (up to rounding at the boundary).
    #[test]
    fn spans_equal_the_distance_test(
        x0 in -0.1f64..0.9, y0 in -0.1f64..0.6, x1 in -0.1f64..0.9, y1 in -0.1f64..0.6,
        width in 0.001f64..0.2,
    ) {
        let mut g = CoverageGrid::new(arena(), 0.01, width, |_| true).unwrap();
        let (a, b) = (Point2::new(x0, y0), Point2::new(x1, y1));
        g.sweep(a, b);
        let d = b - a;
        for r in 0..g.rows() {
            for c in 0..g.columns() {
                let p = Point2::new((c as f64 + 0.5) * 0.01, (r as f64 + 0.5) * 0.01);
                let t = if d.norm_squared() > 0.0 { ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
                let dist = (p - (a + d * t)).norm();
                let swept = g.passes(p) > 0;
                if (dist - width / 2.0).abs() > 1e-9 {
                    proptest::prop_assert_eq!(swept, dist < width / 2.0, "cell ({}, {}) at {}", c, r, dist);
                }
            }
        }
    }
}

#[test]
fn bad_parameters_are_errors() {
    assert!(CoverageGrid::new(arena(), 0.0, 0.07, |_| true).is_err());
    assert!(CoverageGrid::new(arena(), 0.005, f64::NAN, |_| true).is_err());
    assert!(matches!(
        CoverageGrid::new(arena(), 1e-9, 0.07, |_| true),
        Err(Error::TooManyCells { .. })
    ));
}
