//! Exact geometric queries against the solid cells of a grid: ray casts by a
//! cell-by-cell walk (Amanatides and Woo), disc contact and disc sweeps against the
//! cells' squares, culled by the grid's distance transform.
//!
//! Solid cells are the occupied and unknown ones (and, in a segmented map, the doorway
//! cells of doors known to be closed); everything outside the grid is solid too, so a
//! ray always ends at the map's border.

use crate::grid::{Cell, OccupancyGrid};
use sweep_core::local::{Patch, Primitive};
use sweep_core::{
    DiscCast, DiscCastHit, DiscContact, Geometry, Point2, RayHit, Real, Rect, Surface, Vector2,
};

/// The reflectivity reported for a grid's walls (white paint; the same default as the
/// rectangle world's walls).
pub const WALL_REFLECTIVITY: Real = 0.9;

/// What the queries need of a grid: its placement, which cells are solid, and a lower
/// bound on the distance to the nearest solid cell.
pub(crate) trait SolidCells {
    fn grid(&self) -> &OccupancyGrid;
    /// The surface of the cell at image index `index`, `None` when it is free.
    fn surface(&self, index: usize) -> Option<Surface>;
    /// Distance (in cells) between each cell centre and the nearest cell centre that is
    /// or may become solid.
    fn clearance(&self) -> &[f32];
}

impl SolidCells for OccupancyGrid {
    fn grid(&self) -> &OccupancyGrid {
        self
    }

    #[inline]
    fn surface(&self, index: usize) -> Option<Surface> {
        (self.cells()[index] != Cell::Free).then_some(Surface::Wall)
    }

    fn clearance(&self) -> &[f32] {
        OccupancyGrid::clearance(self)
    }
}

/// One axis of a ray's walk through the cells, for a direction component `d` from
/// coordinate `at` (in cells) in cell `cell`: the cell step (±1), the distance along the
/// ray per cell, and the distance to the first cell line (both in cells, infinite when
/// the ray runs along the axis' lines).
fn axis_walk(d: Real, cell: i64, at: Real) -> (i64, Real, Real) {
    let step = if d > 0.0 { 1 } else { -1 };
    if d == 0.0 {
        return (step, Real::INFINITY, Real::INFINITY);
    }
    let inv = 1.0 / d.abs();
    let next = if d > 0.0 {
        (cell as Real + 1.0 - at) * inv
    } else {
        (at - cell as Real) * inv
    };
    (step, inv, next)
}

/// Cell coordinates with y up: `(i, j)` is column i, j-th row from the bottom.
#[inline]
fn solid_at<S: SolidCells + ?Sized>(s: &S, i: i64, j: i64) -> Option<Surface> {
    let g = s.grid();
    let (w, h) = (g.width() as i64, g.height() as i64);
    if i < 0 || j < 0 || i >= w || j >= h {
        return Some(Surface::Wall);
    }
    s.surface(((h - 1 - j) * w + i) as usize)
}

#[inline]
fn to_cells(g: &OccupancyGrid, p: Point2) -> (Real, Real) {
    let r = g.resolution();
    ((p.x - g.origin().x) / r, (p.y - g.origin().y) / r)
}

/// A lower bound (in meters) on the distance from `p` to any solid cell; 0 outside.
#[inline]
fn clearance_bound<S: SolidCells + ?Sized>(s: &S, p: Point2) -> Real {
    let g = s.grid();
    let (u, v) = to_cells(g, p);
    let (i, j) = (u.floor(), v.floor());
    if i < 0.0 || j < 0.0 || i >= g.width() as Real || j >= g.height() as Real {
        return 0.0;
    }
    let index = (g.height() - 1 - j as usize) * g.width() + i as usize;
    let c = Real::from(s.clearance()[index]);
    // The outside of the grid is solid too.
    let b = g.bounds();
    let border = (p.x - b.min.x)
        .min(b.max.x - p.x)
        .min(p.y - b.min.y)
        .min(b.max.y - p.y);
    ((c - std::f64::consts::SQRT_2) * g.resolution()).clamp(0.0, border.max(0.0))
}

fn finite(p: Point2) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

pub(crate) fn cast_ray<S: SolidCells + ?Sized>(
    s: &S,
    origin: Point2,
    direction: Vector2,
    max_distance: Real,
) -> Option<RayHit> {
    let norm = direction.norm();
    if !(finite(origin) && norm.is_finite() && norm > 0.0)
        || max_distance.is_nan()
        || max_distance < 0.0
    {
        return None;
    }
    let d = direction / norm;
    let g = s.grid();
    let res = g.resolution();
    let (u, v) = to_cells(g, origin);
    let (mut i, mut j) = (u.floor() as i64, v.floor() as i64);
    let hit = |t: Real, normal: Vector2, surface: Surface| RayHit {
        distance: t,
        point: origin + d * t,
        normal,
        reflectivity: WALL_REFLECTIVITY,
        surface,
    };
    if let Some(surface) = solid_at(s, i, j) {
        return Some(hit(0.0, -d, surface));
    }
    // Distances (in cells along the ray) to the next vertical and horizontal lines.
    let (step_i, inv_x, mut next_x) = axis_walk(d.x, i, u);
    let (step_j, inv_y, mut next_y) = axis_walk(d.y, j, v);
    let limit = max_distance / res;
    // The walk leaves the grid (solid) after at most width + height + 2 steps.
    let steps = g.width() + g.height() + 4;
    for _ in 0..steps {
        let (t, normal) = if next_x < next_y {
            i += step_i;
            let t = next_x;
            next_x += inv_x;
            (t, Vector2::new(-step_i as Real, 0.0))
        } else {
            j += step_j;
            let t = next_y;
            next_y += inv_y;
            (t, Vector2::new(0.0, -step_j as Real))
        };
        if t > limit {
            return None;
        }
        if let Some(surface) = solid_at(s, i, j) {
            return Some(hit(t * res, normal, surface));
        }
    }
    None
}

/// The square of cell (i, j) in meters: (x0, y0, x1, y1).
#[inline]
fn square(g: &OccupancyGrid, i: i64, j: i64) -> (Real, Real, Real, Real) {
    let r = g.resolution();
    let (ox, oy) = (g.origin().x, g.origin().y);
    (
        ox + i as Real * r,
        oy + j as Real * r,
        ox + (i + 1) as Real * r,
        oy + (j + 1) as Real * r,
    )
}

/// The closest point of a square to `p`, the unit normal from the square toward `p`,
/// and the signed distance (negative inside).
fn square_closest(
    p: Point2,
    (x0, y0, x1, y1): (Real, Real, Real, Real),
) -> (Point2, Vector2, Real) {
    let q = Point2::new(p.x.clamp(x0, x1), p.y.clamp(y0, y1));
    let diff = p - q;
    let dist = diff.norm();
    if dist > 0.0 {
        return (q, diff / dist, dist);
    }
    // Inside: leave through the nearest face.
    let faces = [
        (p.x - x0, Vector2::new(-1.0, 0.0), Point2::new(x0, p.y)),
        (x1 - p.x, Vector2::new(1.0, 0.0), Point2::new(x1, p.y)),
        (p.y - y0, Vector2::new(0.0, -1.0), Point2::new(p.x, y0)),
        (y1 - p.y, Vector2::new(0.0, 1.0), Point2::new(p.x, y1)),
    ];
    let mut best = faces[0];
    for f in &faces[1..] {
        if f.0 < best.0 {
            best = *f;
        }
    }
    (best.2, best.1, -best.0)
}

/// Index ranges (i, j) of the cells that meet the box centred at `p` with half side
/// `reach` (in meters).
fn cell_box(g: &OccupancyGrid, p: Point2, reach: Real) -> (i64, i64, i64, i64) {
    let (u, v) = to_cells(g, p);
    let k = reach / g.resolution();
    (
        (u - k).floor() as i64,
        (v - k).floor() as i64,
        (u + k).floor() as i64,
        (v + k).floor() as i64,
    )
}

/// The most cells one disc query walks.
const MAX_CELLS: i64 = 4_000_000;

pub(crate) fn disc_contact<S: SolidCells + ?Sized>(
    s: &S,
    centre: Point2,
    radius: Real,
) -> Option<DiscContact> {
    if !(finite(centre) && radius.is_finite() && radius > 0.0) {
        return None;
    }
    if clearance_bound(s, centre) > radius {
        return None;
    }
    let g = s.grid();
    let (i0, j0, i1, j1) = cell_box(g, centre, radius);
    // A disc over more than MAX_CELLS cells (radius > 1,000 cells) is not walked
    // cell by cell: it touches something (the bound above says so), reported
    // conservatively at its centre.
    if (i1 - i0 + 1).saturating_mul(j1 - j0 + 1) > MAX_CELLS {
        return Some(DiscContact {
            point: centre,
            normal: Vector2::x(),
            depth: radius - clearance_bound(s, centre),
            surface: Surface::Wall,
        });
    }
    let mut best: Option<DiscContact> = None;
    for j in j0..=j1 {
        for i in i0..=i1 {
            let Some(surface) = solid_at(s, i, j) else {
                continue;
            };
            let (point, normal, dist) = square_closest(centre, square(g, i, j));
            if dist > radius {
                continue;
            }
            let depth = radius - dist;
            if best.is_none_or(|b| depth > b.depth) {
                best = Some(DiscContact {
                    point,
                    normal,
                    depth,
                    surface,
                });
            }
        }
    }
    best
}

/// When a disc of `radius` moving from `c` along unit `d` first touches the square, with
/// the normal at the contact; `Some((0, n))` when it already touches and moves into it.
fn toi_square(
    c: Point2,
    d: Vector2,
    sq: (Real, Real, Real, Real),
    radius: Real,
    max: Real,
) -> Option<(Real, Vector2)> {
    let (x0, y0, x1, y1) = sq;
    let (_, n, dist) = square_closest(c, sq);
    if dist <= radius {
        return (d.dot(&n) < 0.0).then_some((0.0, n));
    }
    // The slab test against the square grown by the radius.
    let (bx0, by0, bx1, by1) = (x0 - radius, y0 - radius, x1 + radius, y1 + radius);
    let mut t_enter = Real::NEG_INFINITY;
    let mut t_exit = Real::INFINITY;
    let mut normal = Vector2::zeros();
    for (o, dd, lo, hi, axis) in [(c.x, d.x, bx0, bx1, 0), (c.y, d.y, by0, by1, 1)] {
        if dd == 0.0 {
            if o < lo || o > hi {
                return None;
            }
            continue;
        }
        let (mut ta, mut tb) = ((lo - o) / dd, (hi - o) / dd);
        let mut sign = -1.0;
        if ta > tb {
            std::mem::swap(&mut ta, &mut tb);
            sign = 1.0;
        }
        if ta > t_enter {
            t_enter = ta;
            normal = if axis == 0 {
                Vector2::new(sign, 0.0)
            } else {
                Vector2::new(0.0, sign)
            };
        }
        t_exit = t_exit.min(tb);
    }
    if t_enter > t_exit || t_exit < 0.0 || t_enter > max {
        return None;
    }
    // A start inside the grown square but clear of the disc's reach lies in one of its
    // corner regions: only that corner's circle can be met.
    let e = c + d * t_enter.max(0.0);
    if t_enter >= 0.0 && ((x0..=x1).contains(&e.x) || (y0..=y1).contains(&e.y)) {
        return Some((t_enter, normal));
    }
    // A rounded corner.
    let k = Point2::new(
        if e.x < x0 { x0 } else { x1 },
        if e.y < y0 { y0 } else { y1 },
    );
    let m = c - k;
    let b = m.dot(&d);
    let disc = b * b - (m.norm_squared() - radius * radius);
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    if t < 0.0 || t > max {
        return None;
    }
    let n = (c + d * t - k) / radius;
    Some((t, n))
}

pub(crate) fn cast_disc<S: SolidCells + ?Sized>(s: &S, cast: DiscCast) -> Option<DiscCastHit> {
    let norm = cast.direction.norm();
    if !(finite(cast.centre)
        && cast.radius.is_finite()
        && cast.radius > 0.0
        && norm.is_finite()
        && norm > 0.0
        && cast.max_distance.is_finite())
        || cast.max_distance < 0.0
    {
        return None;
    }
    let d = cast.direction / norm;
    let g = s.grid();
    let res = g.resolution();
    let reach = cast.radius + 2.0 * res;
    let mut best: Option<DiscCastHit> = None;
    let mut t = 0.0;
    // Each round advances at least half a cell; the grid's border is solid.
    let bound = g.bounds();
    let span = (bound.width() + bound.height()) + 2.0 * reach;
    let rounds = (cast.max_distance.min(span) / (0.5 * res)).ceil() as usize + 4;
    for _ in 0..rounds {
        if t > cast.max_distance {
            break;
        }
        let p = cast.centre + d * t;
        let free_ahead = clearance_bound(s, p) - cast.radius;
        if free_ahead > 0.5 * res {
            t += free_ahead;
            continue;
        }
        let (i0, j0, i1, j1) = cell_box(g, p, reach);
        if (i1 - i0 + 1).saturating_mul(j1 - j0 + 1) > MAX_CELLS {
            // A disc too large to walk (radius > 1,000 cells): conservatively blocked.
            return Some(DiscCastHit {
                distance: t,
                normal: -d,
                surface: Surface::Wall,
            });
        }
        for j in j0..=j1 {
            for i in i0..=i1 {
                let Some(surface) = solid_at(s, i, j) else {
                    continue;
                };
                if let Some((toi, n)) = toi_square(
                    cast.centre,
                    d,
                    square(g, i, j),
                    cast.radius,
                    cast.max_distance,
                ) && best.is_none_or(|b| toi < b.distance)
                {
                    best = Some(DiscCastHit {
                        distance: toi,
                        normal: n,
                        surface,
                    });
                }
            }
        }
        if best.is_some_and(|b| b.distance <= t + res) {
            return best;
        }
        t += res;
    }
    best
}

pub(crate) fn surfaces_in<S: SolidCells + ?Sized>(
    s: &S,
    region: &Rect,
    out: &mut Vec<Patch>,
) -> bool {
    if !(finite(region.min) && finite(region.max)) {
        return false;
    }
    let g = s.grid();
    let (u0, v0) = to_cells(g, region.min);
    let (u1, v1) = to_cells(g, region.max);
    let (w, h) = (g.width() as i64, g.height() as i64);
    let i0 = (u0.floor() as i64 - 1).max(-1);
    let j0 = (v0.floor() as i64 - 1).max(-1);
    let i1 = (u1.floor() as i64 + 1).min(w);
    let j1 = (v1.floor() as i64 + 1).min(h);
    for j in j0..=j1 {
        for i in i0..=i1 {
            let Some(surface) = solid_at(s, i, j) else {
                continue;
            };
            let (x0, y0, x1, y1) = square(g, i, j);
            for (di, dj, a, b) in [
                (-1, 0, Point2::new(x0, y0), Point2::new(x0, y1)),
                (1, 0, Point2::new(x1, y0), Point2::new(x1, y1)),
                (0, -1, Point2::new(x0, y0), Point2::new(x1, y0)),
                (0, 1, Point2::new(x0, y1), Point2::new(x1, y1)),
            ] {
                if solid_at(s, i + di, j + dj).is_none() {
                    out.push(Patch {
                        primitive: Primitive::Segment { a, b },
                        reflectivity: WALL_REFLECTIVITY,
                        surface,
                    });
                }
            }
        }
    }
    true
}

/// The grid as a world: its solid cells (occupied or unknown, and everything outside
/// the grid) are walls.
/// Implements [`Geometry`] for grids whose solid cells [`SolidCells`] tells: the queries
/// above, bounded by the grid's bounds.
macro_rules! geometry_of_solid_cells {
    ($($ty:ty),+) => {$(
        impl Geometry for $ty {
            fn cast_ray(&self, origin: Point2, direction: Vector2, max_distance: Real) -> Option<RayHit> {
                cast_ray(self, origin, direction, max_distance)
            }
            fn disc_contact(&self, centre: Point2, radius: Real) -> Option<DiscContact> {
                disc_contact(self, centre, radius)
            }
            fn cast_disc(&self, cast: DiscCast) -> Option<DiscCastHit> {
                cast_disc(self, cast)
            }
            fn bounds(&self) -> Rect {
                OccupancyGrid::bounds(self.grid())
            }
            fn surfaces_in(&self, region: &Rect, out: &mut Vec<Patch>) -> bool {
                surfaces_in(self, region, out)
            }
        }
    )+};
}

geometry_of_solid_cells!(OccupancyGrid, crate::world::SegmentedMap);

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use sweep_core::nalgebra;

    /// A 20 x 10 free grid at 0.1 m with a wall column at i = 15 and a block at (5, 5).
    fn room() -> OccupancyGrid {
        let mut g = OccupancyGrid::new(20, 10, 0.1, Point2::origin(), Cell::Free).unwrap();
        for row in 0..10 {
            g.set(15, row, Cell::Occupied);
        }
        g.set(5, 10 - 1 - 5, Cell::Occupied);
        g
    }

    #[test]
    fn ray_hits_the_first_solid_cell_face() {
        let g = room();
        let hit = g
            .cast_ray(Point2::new(0.05, 0.25), Vector2::x(), 10.0)
            .unwrap();
        assert_relative_eq!(hit.distance, 1.45, epsilon = 1e-12);
        assert_eq!(hit.normal, Vector2::new(-1.0, 0.0));
        assert_eq!(hit.surface, Surface::Wall);
        let hit = g
            .cast_ray(Point2::new(0.55, 0.05), Vector2::y(), 10.0)
            .unwrap();
        assert_relative_eq!(hit.distance, 0.45, epsilon = 1e-12);
        assert_eq!(hit.normal, Vector2::new(0.0, -1.0));
        // The map's border is solid.
        let hit = g
            .cast_ray(Point2::new(0.05, 0.25), -Vector2::x(), 10.0)
            .unwrap();
        assert_relative_eq!(hit.distance, 0.05, epsilon = 1e-12);
        assert!(
            g.cast_ray(Point2::new(0.05, 0.25), Vector2::x(), 1.0)
                .is_none()
        );
        assert!(
            g.cast_ray(Point2::new(Real::NAN, 0.0), Vector2::x(), 1.0)
                .is_none()
        );
    }

    #[test]
    fn ray_matches_brute_force_marching() {
        let g = room();
        for k in 0..64 {
            let a = Real::from(k) * 0.1;
            let d = Vector2::new(a.cos(), a.sin());
            let o = Point2::new(1.03, 0.47);
            let hit = g.cast_ray(o, d, 5.0).unwrap();
            // March in tiny steps to the first solid point.
            let mut t = 0.0;
            while t < 5.0 && g.cell_at(o + d * t).is_some_and(|(c, r)| g.is_free(c, r)) {
                t += 1e-4;
            }
            assert!(
                (hit.distance - t).abs() < 2e-4,
                "angle {a}: {} vs {t}",
                hit.distance
            );
        }
    }

    #[test]
    fn disc_contact_and_cast() {
        let g = room();
        // Wall face at x = 1.5.
        assert!(g.disc_is_free(Point2::new(1.3, 0.5), 0.15));
        let c = g.disc_contact(Point2::new(1.4, 0.5), 0.15).unwrap();
        assert_relative_eq!(c.depth, 0.05, epsilon = 1e-12);
        assert_relative_eq!(c.normal.x, -1.0);
        let hit = g
            .cast_disc(DiscCast {
                centre: Point2::new(1.0, 0.3),
                radius: 0.1,
                direction: Vector2::x(),
                max_distance: 2.0,
            })
            .unwrap();
        assert_relative_eq!(hit.distance, 0.4, epsilon = 1e-12);
        assert_relative_eq!(hit.normal.x, -1.0);
        // Moving away from a touching wall is free; into it hits at 0.
        assert!(
            g.cast_disc(DiscCast {
                centre: Point2::new(1.45, 0.3),
                radius: 0.1,
                direction: -Vector2::x(),
                max_distance: 0.2
            })
            .is_none()
        );
        assert_eq!(
            g.cast_disc(DiscCast {
                centre: Point2::new(1.45, 0.3),
                radius: 0.1,
                direction: Vector2::x(),
                max_distance: 0.2
            })
            .unwrap()
            .distance,
            0.0
        );
        // A corner of the block at (0.5..0.6, 0.5..0.6): diagonal approach.
        let d = Vector2::new(1.0, 1.0);
        let hit = g
            .cast_disc(DiscCast {
                centre: Point2::new(0.2, 0.2),
                radius: 0.1,
                direction: d,
                max_distance: 2.0,
            })
            .unwrap();
        let expected = (0.3 * std::f64::consts::SQRT_2) - 0.1;
        assert_relative_eq!(hit.distance, expected, epsilon = 1e-9);
    }

    #[test]
    fn sweep_from_inside_a_corner_region_meets_the_corner() {
        // Found by the proptest: the start is within the radius of the square's
        // grown box, though not of the square, and the disc moves toward its corner.
        let mut cells = vec![Cell::Free; 64];
        cells[23] = Cell::Occupied; // x in [0.7, 0.8], y in [0.5, 0.6]
        let g = OccupancyGrid::from_cells(8, 8, 0.1, Point2::origin(), cells).unwrap();
        let (p, r, d) = (Point2::new(0.614, 0.446), 0.1004, Vector2::new(1.0, 0.3));
        let hit = g
            .cast_disc(DiscCast {
                centre: p,
                radius: r,
                direction: d,
                max_distance: 1.0,
            })
            .unwrap();
        let at = p + d.normalize() * hit.distance;
        assert_relative_eq!(
            nalgebra::distance(&at, &Point2::new(0.7, 0.5)),
            r,
            epsilon = 1e-9
        );
        assert!(g.disc_contact(at - d.normalize() * 1e-9, r).is_none());
    }

    #[test]
    fn huge_discs_are_never_free() {
        let g = room();
        assert!(!g.disc_is_free(Point2::new(0.5, 0.5), 500.0));
        assert!(
            g.cast_disc(DiscCast {
                centre: Point2::new(0.5, 0.5),
                radius: 500.0,
                direction: Vector2::x(),
                max_distance: 1.0
            })
            .is_some()
        );
        // Non-finite input is refused, not answered.
        assert!(g.disc_contact(Point2::new(0.5, Real::NAN), 0.1).is_none());
        assert!(
            g.cast_disc(DiscCast {
                centre: Point2::new(0.5, 0.5),
                radius: 0.1,
                direction: Vector2::x(),
                max_distance: Real::INFINITY
            })
            .is_none()
        );
    }

    #[test]
    fn patches_outline_the_solid_cells() {
        let g = room();
        let mut out = Vec::new();
        let region = Rect {
            min: Point2::new(0.45, 0.45),
            max: Point2::new(0.65, 0.65),
        };
        assert!(g.surfaces_in(&region, &mut out));
        // The block's four faces.
        assert_eq!(out.len(), 4);
        let local = sweep_core::LocalGeometry::new(region, out);
        let a = local
            .cast_ray(Point2::new(0.3, 0.55), Vector2::x(), 1.0)
            .unwrap();
        let b = g
            .cast_ray(Point2::new(0.3, 0.55), Vector2::x(), 1.0)
            .unwrap();
        assert_relative_eq!(a.distance, b.distance, epsilon = 1e-12);
    }
}
