//! Local surface patches: the few segments and circles near a robot, intersected
//! analytically.
//!
//! A robot step asks a world once for the surfaces in a small rectangle around it
//! ([`Geometry::surfaces_in`]) and then answers all of that step's ray casts and disc
//! sweeps against only those, without the world's spatial index. [`LocalGeometry`] is that
//! set of patches, itself a [`Geometry`] valid inside its region.
//!
//! All quantities are in world coordinates (meters).

use crate::geometry::{DiscCast, DiscCastHit, DiscContact, Geometry, RayHit, Surface};
use crate::math::{Point2, Real, Vector2};
use crate::shape::Rect;
use serde::{Deserialize, Serialize};

/// The shape of a patch: a straight segment (a wall, a polygon's edge) or a circle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Primitive {
    /// The segment from `a` to `b` (in meters).
    Segment {
        /// One end.
        a: Point2,
        /// The other end.
        b: Point2,
    },
    /// A solid circle (in meters).
    Circle {
        /// The centre.
        centre: Point2,
        /// The radius (in meters).
        radius: Real,
    },
}

impl Primitive {
    /// How far the ray from `origin` along the unit vector `dir` travels before it meets
    /// the primitive, if within `max_distance` meters (the normal is not computed).
    #[inline]
    #[must_use]
    pub fn ray_distance(&self, origin: Point2, dir: Vector2, max_distance: Real) -> Option<Real> {
        match *self {
            Self::Segment { a, b } => ray_segment(origin, dir, a, b, max_distance),
            Self::Circle { centre, radius } => {
                ray_circle(origin, dir, centre, radius, max_distance)
            }
        }
    }
}

/// One piece of surface: a primitive with the reflectivity and identity of what it
/// belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Patch {
    /// Its shape.
    pub primitive: Primitive,
    /// Reflectivity in [0, 1] (1 = white, 0 = black).
    pub reflectivity: Real,
    /// What it belongs to.
    pub surface: Surface,
}

/// How much farther than the sweep's reach (in meters) a patch must be for
/// [`LocalGeometry::cast_disc`] to skip it.
const SWEEP_SLACK: Real = 1e-9;

/// A disc whose rim is within this distance (in meters) of a patch touches it, for
/// [`Patch::cast_disc`]: a body that slid to a stop against a wall lies a rounding
/// error beyond its radius from it, and the sweep from there, solved as a ray against
/// the patch grown by the radius, met the wall at `-0.0` even moving straight away —
/// a robot touching a wall could then never leave it (found on `office_c` furnished,
/// where one sat 5,500 s against a wall it could have backed away from).
pub const TOUCH_TOLERANCE: Real = 1e-9;

/// The closest point of segment `a`–`b` to `p`.
fn closest_on_segment(a: Point2, b: Point2, p: Point2) -> Point2 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 <= 0.0 {
        return a;
    }
    let t = ((p - a).dot(&ab) / len2).clamp(0.0, 1.0);
    a + ab * t
}

#[inline]
/// The smallest `t` in `[0, max]` where the ray `origin + t·dir` (unit `dir`) enters the
/// circle of `radius` around `centre`, if the origin is outside it.
fn ray_circle(
    origin: Point2,
    dir: Vector2,
    centre: Point2,
    radius: Real,
    max: Real,
) -> Option<Real> {
    let m = origin - centre;
    let b = m.dot(&dir);
    let c = m.norm_squared() - radius * radius;
    if c > 0.0 && b > 0.0 {
        return None;
    }
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let t = (-b - disc.sqrt()).max(0.0);
    (t <= max).then_some(t)
}

#[inline]
/// The `t` in `[0, max]` where the ray `origin + t·dir` crosses the segment `a`–`b`.
fn ray_segment(origin: Point2, dir: Vector2, a: Point2, b: Point2, max: Real) -> Option<Real> {
    let e = b - a;
    let denom = dir.perp(&e);
    let w = a - origin;
    if denom == 0.0 {
        // Parallel: a hit only when collinear, at the nearer end ahead of the origin.
        if w.perp(&dir) != 0.0 {
            return None;
        }
        let (ta, tb) = (w.dot(&dir), (b - origin).dot(&dir));
        let (lo, hi) = if ta <= tb { (ta, tb) } else { (tb, ta) };
        if hi < 0.0 {
            return None;
        }
        let t = lo.max(0.0);
        return (t <= max).then_some(t);
    }
    // t = tn / denom along the ray, s = sn / denom along the segment; compare before
    // dividing, so a miss costs no division.
    let tn = w.perp(&e);
    let sn = w.perp(&dir);
    let inside = if denom > 0.0 {
        sn >= 0.0 && sn <= denom && tn >= 0.0 && tn <= max * denom
    } else {
        sn <= 0.0 && sn >= denom && tn <= 0.0 && tn >= max * denom
    };
    if !inside {
        return None;
    }
    let t = (tn / denom).clamp(0.0, max);
    Some(t)
}

impl Patch {
    /// The distance (in meters) from `p` to the patch and the patch's closest point
    /// (for a circle containing `p`, the distance is 0 and the point is `p`).
    #[must_use]
    pub fn closest_point(&self, p: Point2) -> (Real, Point2) {
        match self.primitive {
            Primitive::Segment { a, b } => {
                let q = closest_on_segment(a, b, p);
                ((p - q).norm(), q)
            }
            Primitive::Circle { centre, radius } => {
                let d = p - centre;
                let n = d.norm();
                if n <= radius {
                    (0.0, p)
                } else {
                    (n - radius, centre + d * (radius / n))
                }
            }
        }
    }

    /// How far the ray from `origin` along the unit vector `dir` travels before it meets
    /// the patch, if within `max_distance` meters (the normal is not computed).
    #[inline]
    #[must_use]
    pub fn ray_distance(&self, origin: Point2, dir: Vector2, max_distance: Real) -> Option<Real> {
        self.primitive.ray_distance(origin, dir, max_distance)
    }

    /// The squared distance (in square meters) from `p` to the patch's bounding
    /// rectangle: a cheap lower bound of the squared distance to the patch (NaN, never
    /// a bound to rely on, for a NaN patch or point).
    #[inline]
    #[must_use]
    pub fn bounding_distance_squared(&self, p: Point2) -> Real {
        // plain comparisons (one instruction each, unlike f64::min and f64::max)
        let (lo_x, hi_x, lo_y, hi_y) = match self.primitive {
            Primitive::Segment { a, b } => {
                let (lo_x, hi_x) = if a.x <= b.x { (a.x, b.x) } else { (b.x, a.x) };
                let (lo_y, hi_y) = if a.y <= b.y { (a.y, b.y) } else { (b.y, a.y) };
                (lo_x, hi_x, lo_y, hi_y)
            }
            Primitive::Circle { centre, radius } => (
                centre.x - radius,
                centre.x + radius,
                centre.y - radius,
                centre.y + radius,
            ),
        };
        let gap = |lo: Real, hi: Real, v: Real| {
            let (below, above) = (lo - v, v - hi);
            let d = if below > above { below } else { above };
            if d <= 0.0 { 0.0 } else { d }
        };
        let (dx, dy) = (gap(lo_x, hi_x, p.x), gap(lo_y, hi_y, p.y));
        dx * dx + dy * dy
    }

    /// Where the ray from `origin` along the unit vector `dir` first meets the patch
    /// within `max_distance` meters: the distance and the unit normal facing the ray.
    #[must_use]
    pub fn cast_ray(
        &self,
        origin: Point2,
        dir: Vector2,
        max_distance: Real,
    ) -> Option<(Real, Vector2)> {
        match self.primitive {
            Primitive::Segment { a, b } => {
                let t = ray_segment(origin, dir, a, b, max_distance)?;
                let e = b - a;
                let mut n = Vector2::new(-e.y, e.x);
                let len = n.norm();
                if len > 0.0 {
                    n /= len;
                }
                if n.dot(&dir) > 0.0 {
                    n = -n;
                }
                Some((t, n))
            }
            Primitive::Circle { centre, radius } => {
                let t = ray_circle(origin, dir, centre, radius, max_distance)?;
                let p = origin + dir * t;
                let d = p - centre;
                let len = d.norm();
                let n = if len > 0.0 { d / len } else { -dir };
                Some((t, n))
            }
        }
    }

    /// How far a disc of `radius` meters at `centre` moves along the unit vector `dir`
    /// (at most `max_distance`) before it touches the patch, and the unit contact normal
    /// pointing toward the disc. A disc already touching or overlapping the patch (to
    /// within [`TOUCH_TOLERANCE`]) hits at 0 when it moves into it and is free when it
    /// moves away or along it.
    #[must_use]
    pub fn cast_disc(
        &self,
        centre: Point2,
        radius: Real,
        dir: Vector2,
        max_distance: Real,
    ) -> Option<(Real, Vector2)> {
        let (d, q) = self.closest_point(centre);
        if d <= radius + TOUCH_TOLERANCE {
            let away = match self.primitive {
                Primitive::Circle { centre: c, .. } if d == 0.0 => centre - c,
                _ => centre - q,
            };
            let len = away.norm();
            if len == 0.0 {
                return Some((0.0, -dir));
            }
            let n = away / len;
            return (dir.dot(&n) < 0.0).then_some((0.0, n));
        }
        match self.primitive {
            Primitive::Circle {
                centre: c,
                radius: r,
            } => {
                let t = ray_circle(centre, dir, c, r + radius, max_distance)?;
                let at = centre + dir * t;
                let n = (at - c).normalize();
                Some((t, n))
            }
            Primitive::Segment { a, b } => {
                let mut best: Option<Real> = None;
                let mut keep = |t: Option<Real>| {
                    if let Some(t) = t {
                        if best.is_none_or(|b| t < b) {
                            best = Some(t);
                        }
                    }
                };
                let e = b - a;
                let len = e.norm();
                if len > 0.0 {
                    let n = Vector2::new(-e.y, e.x) / len;
                    let side = if (centre - a).dot(&n) >= 0.0 { n } else { -n };
                    let off = side * radius;
                    keep(ray_segment(centre, dir, a + off, b + off, max_distance));
                }
                keep(ray_circle(centre, dir, a, radius, max_distance));
                keep(ray_circle(centre, dir, b, radius, max_distance));
                let t = best?;
                let at = centre + dir * t;
                let q = closest_on_segment(a, b, at);
                let away = at - q;
                let l = away.norm();
                let n = if l > 0.0 { away / l } else { -dir };
                Some((t, n))
            }
        }
    }

    /// The smallest axis-aligned rectangle holding the patch.
    #[must_use]
    pub fn bounding_rect(&self) -> Rect {
        match self.primitive {
            Primitive::Segment { a, b } => Rect {
                min: a.inf(&b),
                max: a.sup(&b),
            },
            Primitive::Circle { centre, radius } => Rect {
                min: centre - Vector2::repeat(radius),
                max: centre + Vector2::repeat(radius),
            },
        }
    }
}

/// The patches of a world within a rectangle: a [`Geometry`] that answers queries by
/// testing every patch analytically, exact for queries that stay inside
/// [`LocalGeometry::region`].
///
/// # Examples
///
/// ```
/// use sweep_core::local::{LocalGeometry, Patch, Primitive};
/// use sweep_core::{DiscCast, Geometry, Point2, Rect, Surface, Vector2};
///
/// let wall = Patch {
///     primitive: Primitive::Segment { a: Point2::new(1.0, -1.0), b: Point2::new(1.0, 1.0) },
///     reflectivity: 0.9,
///     surface: Surface::Wall,
/// };
/// let region = Rect::new(Point2::new(-2.0, -2.0), Point2::new(2.0, 2.0)).unwrap();
/// let local = LocalGeometry::new(region, vec![wall]);
/// let hit = local.cast_ray(Point2::origin(), Vector2::x(), 5.0).unwrap();
/// assert!((hit.distance - 1.0).abs() < 1e-12);
/// let sweep = local.cast_disc(DiscCast { centre: Point2::origin(), radius: 0.25, direction: Vector2::x(), max_distance: 5.0 }).unwrap();
/// assert!((sweep.distance - 0.75).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LocalGeometry {
    region: Rect,
    patches: Vec<Patch>,
}

impl Default for LocalGeometry {
    fn default() -> Self {
        Self {
            region: Rect {
                min: Point2::origin(),
                max: Point2::origin(),
            },
            patches: Vec::new(),
        }
    }
}

impl LocalGeometry {
    /// The patches `patches`, taken to hold every surface within `region`.
    #[must_use]
    pub fn new(region: Rect, patches: Vec<Patch>) -> Self {
        Self { region, patches }
    }

    /// Empties the set and sets a new region, keeping the allocation; fill it with
    /// [`Geometry::surfaces_in`] on [`LocalGeometry::patches_mut`].
    pub fn reset(&mut self, region: Rect) {
        self.region = region;
        self.patches.clear();
    }

    /// The rectangle inside which the patches are complete.
    #[must_use]
    pub fn region(&self) -> Rect {
        self.region
    }

    /// The patches.
    #[must_use]
    pub fn patches(&self) -> &[Patch] {
        &self.patches
    }

    /// The patches, to fill or edit.
    pub fn patches_mut(&mut self) -> &mut Vec<Patch> {
        &mut self.patches
    }

    /// Whether every patch's bounding rectangle lies farther than `distance` from `p`
    /// (and so every patch): a disc of radius r that moves at most l from `p` meets no
    /// patch when this holds for r + l.
    #[must_use]
    pub fn all_farther_than(&self, p: Point2, distance: Real) -> bool {
        let d2 = distance * distance;
        self.patches
            .iter()
            .all(|q| q.bounding_distance_squared(p) > d2)
    }

    /// The first patch a ray meets: like [`Geometry::cast_ray`] with a unit `dir`, over
    /// the patches whose index is in `subset` (all when `None`).
    #[must_use]
    pub fn cast_ray_among(
        &self,
        subset: Option<&[u32]>,
        origin: Point2,
        dir: Vector2,
        max_distance: Real,
    ) -> Option<RayHit> {
        let best = match subset {
            Some(indices) => nearest_ray_hit(
                indices.iter().map(|&i| &self.patches[i as usize]),
                origin,
                dir,
                max_distance,
            ),
            None => nearest_ray_hit(self.patches.iter(), origin, dir, max_distance),
        };
        best.map(|(t, normal, p)| RayHit {
            distance: t,
            point: origin + dir * t,
            normal,
            reflectivity: p.reflectivity,
            surface: p.surface,
        })
    }
}

/// The nearest hit of a ray (unit `dir`) among `patches`.
fn nearest_ray_hit<'a>(
    patches: impl Iterator<Item = &'a Patch>,
    origin: Point2,
    dir: Vector2,
    max_distance: Real,
) -> Option<(Real, Vector2, &'a Patch)> {
    let mut best: Option<(Real, Vector2, &'a Patch)> = None;
    for p in patches {
        let limit = best.map_or(max_distance, |b| b.0);
        if let Some((t, n)) = p.cast_ray(origin, dir, limit) {
            if best.is_none_or(|b| t < b.0) {
                best = Some((t, n, p));
            }
        }
    }
    best
}

fn unit(direction: Vector2) -> Option<Vector2> {
    let n = direction.norm();
    positive_finite(n).then(|| direction / n)
}

/// Whether both coordinates are finite (as float comparisons: cheaper than
/// `is_finite`'s bit tests).
#[inline]
fn finite(p: Point2) -> bool {
    p.x.abs() < Real::INFINITY && p.y.abs() < Real::INFINITY
}

/// Whether `v` is finite and positive.
#[inline]
fn positive_finite(v: Real) -> bool {
    v > 0.0 && v < Real::INFINITY
}

impl Geometry for LocalGeometry {
    fn cast_ray(&self, origin: Point2, direction: Vector2, max_distance: Real) -> Option<RayHit> {
        let dir = unit(direction)?;
        if !finite(origin) || max_distance.is_nan() || max_distance < 0.0 {
            return None;
        }
        self.cast_ray_among(None, origin, dir, max_distance)
    }

    fn disc_contact(&self, centre: Point2, radius: Real) -> Option<DiscContact> {
        if !(finite(centre) && radius.is_finite() && radius > 0.0) {
            return None;
        }
        let mut best: Option<DiscContact> = None;
        for p in &self.patches {
            let (d, q) = p.closest_point(centre);
            if d > radius {
                continue;
            }
            let depth = radius - d;
            if best.is_none_or(|b| depth > b.depth) {
                let away = match p.primitive {
                    Primitive::Circle { centre: c, .. } if d == 0.0 => centre - c,
                    _ => centre - q,
                };
                let normal = unit(away).unwrap_or_else(Vector2::x);
                best = Some(DiscContact {
                    point: q,
                    normal,
                    depth,
                    surface: p.surface,
                });
            }
        }
        best
    }

    fn cast_disc(&self, cast: DiscCast) -> Option<DiscCastHit> {
        let dir = unit(cast.direction)?;
        if !(finite(cast.centre)
            && positive_finite(cast.radius)
            && (0.0..Real::INFINITY).contains(&cast.max_distance))
        {
            return None;
        }
        let mut best: Option<DiscCastHit> = None;
        for p in &self.patches {
            let limit = best.map_or(cast.max_distance, |b| b.distance);
            // Every point the disc covers while moving `limit` lies within radius + limit
            // of the centre: a patch whose bounding box is farther cannot be met (the
            // slack covers rounding).
            let reach = cast.radius + limit + SWEEP_SLACK;
            if p.bounding_distance_squared(cast.centre) > reach * reach {
                continue;
            }
            if let Some((t, normal)) = p.cast_disc(cast.centre, cast.radius, dir, limit) {
                if best.is_none_or(|b| t < b.distance) {
                    best = Some(DiscCastHit {
                        distance: t,
                        normal,
                        surface: p.surface,
                    });
                }
            }
        }
        best
    }

    fn bounds(&self) -> Rect {
        self.region
    }

    fn surfaces_in(&self, region: &Rect, out: &mut Vec<Patch>) -> bool {
        out.extend(
            self.patches
                .iter()
                .filter(|p| rects_touch(&p.bounding_rect(), region)),
        );
        true
    }
}

/// Whether the two rectangles share at least one point (boundaries included).
fn rects_touch(a: &Rect, b: &Rect) -> bool {
    a.min.x <= b.max.x && b.min.x <= a.max.x && a.min.y <= b.max.y && b.min.y <= a.max.y
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_disc_a_rounding_error_off_a_wall_moves_away_and_along_it_freely() {
        // The wall of office_c's cells at x = 20.15 and a robot that slid to a stop
        // against it: its centre on each of the 200 floats just left of touching.
        let wall = seg(20.15, 19.95, 20.15, 20.1);
        let r = 0.17;
        let mut x: Real = 20.15 - r + 1e-13;
        let mut off_by_rounding = 0;
        for _ in 0..200 {
            x = Real::from_bits(x.to_bits() - 1);
            let centre = Point2::new(x, 20.074);
            let (d, _) = wall.closest_point(centre);
            off_by_rounding += usize::from(d > r);
            for angle in [-1.60_f64, -2.1, -3.1, 2.6, 1.6] {
                let dir = Vector2::new(angle.cos(), angle.sin());
                assert_eq!(wall.cast_disc(centre, r, dir, 0.01), None, "{x} at {angle}");
            }
            for angle in [-1.1_f64, 0.0, 0.9] {
                let dir = Vector2::new(angle.cos(), angle.sin());
                let hit = wall.cast_disc(centre, r, dir, 0.01);
                assert!(
                    hit.is_some_and(|(t, _)| t < 1e-12),
                    "{x} at {angle}: {hit:?}"
                );
            }
        }
        assert!(off_by_rounding > 0, "no centre just off the wall was tried");
        // a disc clearly off the wall still meets it where it should
        let off = Point2::new(19.9, 20.0);
        let (t, _) = wall.cast_disc(off, r, Vector2::x(), 1.0).unwrap();
        assert_relative_eq!(t, 20.15 - r - 19.9, epsilon = 1e-12);
    }

    fn seg(ax: Real, ay: Real, bx: Real, by: Real) -> Patch {
        Patch {
            primitive: Primitive::Segment {
                a: Point2::new(ax, ay),
                b: Point2::new(bx, by),
            },
            reflectivity: 1.0,
            surface: Surface::Wall,
        }
    }

    fn ball(x: Real, y: Real, r: Real) -> Patch {
        Patch {
            primitive: Primitive::Circle {
                centre: Point2::new(x, y),
                radius: r,
            },
            reflectivity: 0.5,
            surface: Surface::Other,
        }
    }

    #[test]
    fn ray_hits_segment_and_circle() {
        let (t, n) = seg(2.0, -1.0, 2.0, 1.0)
            .cast_ray(Point2::origin(), Vector2::x(), 10.0)
            .unwrap();
        assert_relative_eq!(t, 2.0);
        assert_relative_eq!(n.x, -1.0);
        assert!(
            seg(2.0, 0.5, 2.0, 1.0)
                .cast_ray(Point2::origin(), Vector2::x(), 10.0)
                .is_none()
        );
        let (t, n) = ball(3.0, 0.0, 1.0)
            .cast_ray(Point2::origin(), Vector2::x(), 10.0)
            .unwrap();
        assert_relative_eq!(t, 2.0);
        assert_relative_eq!(n.x, -1.0);
        assert!(
            ball(3.0, 0.0, 1.0)
                .cast_ray(Point2::origin(), Vector2::x(), 1.5)
                .is_none()
        );
    }

    #[test]
    fn disc_sweeps_stop_at_contact() {
        let wall = seg(1.0, -1.0, 1.0, 1.0);
        let (t, n) = wall
            .cast_disc(Point2::origin(), 0.25, Vector2::x(), 5.0)
            .unwrap();
        assert_relative_eq!(t, 0.75, epsilon = 1e-12);
        assert_relative_eq!(n.x, -1.0, epsilon = 1e-12);
        // Past the end of the segment, the rounded end stops the disc.
        let dir = Vector2::x();
        let (t, _) = wall
            .cast_disc(Point2::new(0.0, 1.2), 0.25, dir, 5.0)
            .unwrap();
        let expected = 1.0 - (0.25_f64 * 0.25 - 0.2 * 0.2).sqrt();
        assert_relative_eq!(t, expected, epsilon = 1e-12);
        // Touching and moving away is free; moving in hits at 0.
        let touching = Point2::new(0.75, 0.0);
        assert!(wall.cast_disc(touching, 0.25, -Vector2::x(), 1.0).is_none());
        assert_eq!(
            wall.cast_disc(touching, 0.25, Vector2::x(), 1.0).unwrap().0,
            0.0
        );
        let (t, _) = ball(2.0, 0.0, 0.5)
            .cast_disc(Point2::origin(), 0.5, Vector2::x(), 5.0)
            .unwrap();
        assert_relative_eq!(t, 1.0, epsilon = 1e-12);
    }

    #[test]
    fn local_geometry_matches_its_patches() {
        let region = Rect::new(Point2::new(-5.0, -5.0), Point2::new(5.0, 5.0)).unwrap();
        let local =
            LocalGeometry::new(region, vec![seg(1.0, -1.0, 1.0, 1.0), ball(-2.0, 0.0, 0.5)]);
        let hit = local
            .cast_ray(Point2::origin(), -Vector2::x(), 10.0)
            .unwrap();
        assert_relative_eq!(hit.distance, 1.5);
        assert_eq!(hit.surface, Surface::Other);
        let c = local.disc_contact(Point2::new(0.9, 0.0), 0.2).unwrap();
        assert_relative_eq!(c.depth, 0.1, epsilon = 1e-12);
        assert!(local.disc_is_free(Point2::origin(), 0.5));
        let mut out = Vec::new();
        let small = Rect::new(Point2::new(0.5, -0.1), Point2::new(1.5, 0.1)).unwrap();
        assert!(local.surfaces_in(&small, &mut out));
        assert_eq!(out.len(), 1);
        assert!(
            local
                .cast_ray(Point2::new(Real::NAN, 0.0), Vector2::x(), 1.0)
                .is_none()
        );
    }
}
