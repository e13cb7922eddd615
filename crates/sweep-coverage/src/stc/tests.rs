//! Unit tests of Spiral-STC.

use super::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sweep_core::{
    CoveragePercept, CoverageStrategy, DiscCast, DiscCastHit, DiscContact, RayHit, Surface,
    VelocitySetPoint,
};

/// A walled rectangle with axis-aligned boxes inside: the test double.
struct Boxes {
    bounds: Rect,
    boxes: Vec<Rect>,
}

fn rect(x0: Real, y0: Real, x1: Real, y1: Real) -> Rect {
    Rect::new(Point2::new(x0, y0), Point2::new(x1, y1)).unwrap()
}

impl Boxes {
    fn new(w: Real, h: Real, boxes: Vec<Rect>) -> Self {
        Self {
            bounds: rect(0.0, 0.0, w, h),
            boxes,
        }
    }

    /// Distance from `c` to the nearest surface (negative inside), and the normal.
    fn clearance(&self, c: Point2) -> (Real, Vector2) {
        let b = &self.bounds;
        let mut best = (c.x - b.min.x, Vector2::x());
        for (d, n) in [
            (b.max.x - c.x, -Vector2::x()),
            (c.y - b.min.y, Vector2::y()),
            (b.max.y - c.y, -Vector2::y()),
        ] {
            if d < best.0 {
                best = (d, n);
            }
        }
        for r in &self.boxes {
            let q = Point2::new(c.x.clamp(r.min.x, r.max.x), c.y.clamp(r.min.y, r.max.y));
            let d = c - q;
            let (dist, n) = if d.norm() > 0.0 {
                (d.norm(), d / d.norm())
            } else {
                (-1e-3, Vector2::x())
            };
            if dist < best.0 {
                best = (dist, n);
            }
        }
        best
    }
}

impl Geometry for Boxes {
    fn cast_ray(&self, origin: Point2, direction: Vector2, max: Real) -> Option<RayHit> {
        let dir = direction.try_normalize(1e-12)?;
        let mut t = 0.0;
        while t <= max {
            let p = origin + dir * t;
            let (d, normal) = self.clearance(p);
            if d <= 1e-4 {
                return Some(RayHit {
                    distance: t,
                    point: p,
                    normal,
                    reflectivity: 1.0,
                    surface: Surface::Wall,
                });
            }
            t += d.max(1e-4);
        }
        None
    }

    fn disc_contact(&self, centre: Point2, radius: Real) -> Option<DiscContact> {
        let (d, normal) = self.clearance(centre);
        (d < radius).then(|| DiscContact {
            point: centre - normal * d,
            normal,
            depth: radius - d,
            surface: Surface::Wall,
        })
    }

    fn cast_disc(&self, cast: DiscCast) -> Option<DiscCastHit> {
        let DiscCast {
            centre: c,
            radius: r,
            direction: dir,
            max_distance: max,
        } = cast;
        let dir = dir.try_normalize(1e-12)?;
        let mut t = 0.0;
        loop {
            let (d, normal) = self.clearance(c + dir * t);
            if d < r {
                return Some(DiscCastHit {
                    distance: t,
                    normal,
                    surface: Surface::Wall,
                });
            }
            if t >= max {
                return None;
            }
            t = (t + (d - r).max(1e-4)).min(max);
        }
    }

    fn bounds(&self) -> Rect {
        self.bounds
    }
}

const R: Real = 0.035;

fn stc(world: &Boxes, start: Pose) -> SpiralStc {
    SpiralStc::new(world, world.bounds, start, R, SpiralStcParams::default()).unwrap()
}

fn neighbours(a: Point2, b: Point2, pitch: (Real, Real)) -> bool {
    let d = b - a;
    let (dx, dy) = (d.x.abs() / pitch.0, d.y.abs() / pitch.1);
    ((dx - 1.0).abs() < 1e-6 && dy < 1e-6) || ((dy - 1.0).abs() < 1e-6 && dx < 1e-6)
}

#[test]
fn an_empty_room_is_one_hamiltonian_cycle_of_neighbours() {
    let world = Boxes::new(0.4, 0.5, vec![]);
    let s = stc(&world, Pose::new(0.2, 0.25, 0.0));
    let path = s.planned_path();
    // 6 × 8 lanes; every sub-cell once.
    assert_eq!(path.len(), 48);
    assert_eq!(s.progress().planned, 48);
    let pitch = s.pitch();
    assert!(pitch.0 <= 2.0 * R && pitch.1 <= 2.0 * R);
    for w in path.windows(2) {
        assert!(neighbours(w[0], w[1], pitch), "{w:?}");
    }
    // A cycle: the last is a neighbour of the first.
    assert!(neighbours(path[0], path[47], pitch));
    // 3 × 4 mega-cells: a tree has 11 edges.
    assert_eq!(s.tree_edges().len(), 11);
}

#[test]
fn the_spiral_rule_follows_the_boundary_first() {
    // From the bottom-left corner facing east, the first child is to the right
    // (south: none), then ahead (east): the tree runs along the bottom edge.
    let world = Boxes::new(0.6, 0.6, vec![]);
    let s = stc(&world, Pose::new(0.05, 0.05, 0.0));
    let edges = s.tree_edges();
    let (a, b) = edges
        .iter()
        .find(|(a, _)| (a.x - edges[0].0.x).abs() < 1e-9 && (a.y - edges[0].0.y).abs() < 1e-9)
        .unwrap();
    assert!(b.x > a.x && (b.y - a.y).abs() < 1e-9, "{a:?} -> {b:?}");
}

#[test]
fn furniture_cells_are_skipped_and_the_rest_are_visited_by_neighbour_steps() {
    let world = Boxes::new(0.8, 0.5, vec![rect(0.53, 0.2, 0.63, 0.3)]);
    let s = stc(&world, Pose::new(0.1, 0.1, 1.0));
    let path = s.planned_path();
    let mut seen = std::collections::HashSet::new();
    for p in &path {
        assert!(
            world.disc_is_free(*p, R),
            "planned cell in furniture: {p:?}"
        );
        assert!(
            seen.insert(((p.x * 1e6) as i64, (p.y * 1e6) as i64)),
            "twice: {p:?}"
        );
    }
    let l = s.plan.lattice;
    let free = (0..l.nx * l.ny)
        .filter(|&k| world.disc_is_free(l.centre(k), R + s.params.clearance))
        .count();
    assert_eq!(path.len(), free, "every free sub-cell is planned");
    assert!(free < l.nx * l.ny);
}

/// Drives the strategy on perfect odometry in `world` (no sensors); returns the
/// visited positions.
fn drive(s: &mut SpiralStc, start: Pose, seconds: Real) -> Vec<Point2> {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let (mut pose, dt, clear) = (start, 0.01, [0u16; 8]);
    let mut out = vec![pose.position()];
    for k in 0..(seconds / dt) as usize {
        let p = CoveragePercept {
            proximity: &clear,
            layout: crate::motion::khepera(),
            odometry: pose,
            bumped: false,
            time: k as Real * dt,
            dt,
        };
        let v = s.command(&p, &mut rng);
        pose = Pose::new(pose.x, pose.y, pose.theta + v.angular * dt).advanced(v.linear * dt, 0.0);
        out.push(pose.position());
    }
    out
}

#[test]
fn on_perfect_odometry_it_covers_every_planned_cell_and_stops() {
    let world = Boxes::new(0.8, 0.5, vec![rect(0.53, 0.2, 0.63, 0.3)]);
    let start = Pose::new(0.1, 0.1, 2.0);
    let mut s = stc(&world, start);
    let trail = drive(&mut s, start, 120.0);
    let pr = s.progress();
    assert!(pr.done, "{pr:?}");
    assert_eq!(pr.covered, pr.planned, "{pr:?}");
    assert_eq!(pr.blocked, 0);
    for p in &trail {
        assert!(world.disc_is_free(*p, R), "body in an obstacle at {p:?}");
    }
    // Stopped at the end.
    let n = trail.len();
    assert_eq!(trail[n - 1], trail[n - 100]);
    // Reset starts over.
    s.reset();
    assert_eq!(s.progress().covered, 0);
}

#[test]
fn an_unmapped_obstacle_ahead_is_blocked_and_the_run_still_finishes() {
    let world = Boxes::new(0.4, 0.5, vec![]);
    let start = Pose::new(0.05, 0.05, 0.0);
    let mut s = stc(&world, start);
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let clear = [0u16; 8];
    let seen = [0, 0, 600, 600, 0, 0, 0, 0];
    let pose = Pose::new(0.045, 0.045, 0.0);
    let percept = |prox| CoveragePercept {
        proximity: prox,
        layout: crate::motion::khepera(),
        odometry: pose,
        bumped: false,
        time: 0.0,
        dt: 0.01,
    };
    s.command(&percept(&clear), &mut rng);
    // Facing east in the open, with something bright just ahead.
    let v = s.command(&percept(&seen), &mut rng);
    assert_eq!(v, VelocitySetPoint::STOP);
    assert!(s.progress().blocked >= 1);
    // A mapped wall ahead is not an obstacle: the west wall, facing west.
    let mut t = stc(&world, Pose::new(0.045, 0.25, std::f64::consts::PI));
    let west = CoveragePercept {
        proximity: &seen,
        layout: crate::motion::khepera(),
        odometry: Pose::new(0.045, 0.25, std::f64::consts::PI),
        bumped: false,
        time: 0.0,
        dt: 0.01,
    };
    t.command(&percept(&clear), &mut rng);
    t.command(&west, &mut rng);
    assert_eq!(t.progress().blocked, 0);
}

#[test]
fn bumps_everywhere_end_in_done_not_a_loop() {
    let world = Boxes::new(0.4, 0.5, vec![]);
    let start = Pose::new(0.2, 0.25, 0.0);
    let mut s = stc(&world, start);
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let clear = [0u16; 8];
    let mut pose = start;
    for k in 0..200_000 {
        let p = CoveragePercept {
            proximity: &clear,
            layout: crate::motion::khepera(),
            odometry: pose,
            bumped: k % 50 == 49,
            time: Real::from(k) * 0.01,
            dt: 0.01,
        };
        let v = s.command(&p, &mut rng);
        pose =
            Pose::new(pose.x, pose.y, pose.theta + v.angular * 0.01).advanced(v.linear * 0.01, 0.0);
        if s.progress().done {
            break;
        }
    }
    assert!(s.progress().done, "{:?}", s.progress());
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let world = Boxes::new(0.4, 0.5, vec![rect(0.1, 0.1, 0.3, 0.3)]);
    let p = SpiralStcParams::default();
    let r = world.bounds;
    let e = SpiralStc::new(&world, r, Pose::new(f64::NAN, 0.1, 0.0), R, p);
    assert!(matches!(e, Err(Error::InvalidParameter(_))));
    let e = SpiralStc::new(&world, r, Pose::new(0.2, 0.2, 0.0), R, p);
    assert!(matches!(e, Err(Error::StartNotFree { .. })));
    let flat = Rect {
        min: Point2::new(0.0, 0.0),
        max: Point2::new(0.4, 0.0),
    };
    let e = SpiralStc::new(&world, flat, Pose::new(0.05, 0.05, 0.0), R, p);
    assert!(matches!(e, Err(Error::EmptyRegion { .. })));
    let tiny = SpiralStcParams {
        cell_size: Some(1e-5),
        ..p
    };
    let e = SpiralStc::new(&world, r, Pose::new(0.05, 0.05, 0.0), R, tiny);
    assert!(matches!(e, Err(Error::TooManyCells { .. })));
    let e = SpiralStc::new(&OpenSpace, r, Pose::new(0.05, 0.05, 0.0), R, p);
    assert!(e.is_ok());
    let bad = SpiralStcParams { speed: -1.0, ..p };
    assert!(bad.validate().is_err());
    assert!(SpiralStcParams::default().validate().is_ok());
    // A start boxed in: nothing to cover.
    let cage = Boxes::new(
        0.4,
        0.5,
        vec![rect(0.0, 0.08, 0.4, 0.09), rect(0.08, 0.0, 0.09, 0.09)],
    );
    let e = SpiralStc::new(&cage, cage.bounds, Pose::new(0.045, 0.045, 0.0), R, p);
    assert!(matches!(e, Err(Error::NothingToCover { .. })), "{e:?}");
}

use sweep_core::OpenSpace;
