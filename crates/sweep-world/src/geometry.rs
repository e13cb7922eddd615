//! The geometric layer: walls derived from the sectors, closed door leaves and
//! furniture, as parry2d shapes in a bounding-volume hierarchy, so that a ray cast or a
//! disc query costs O(log n) in the number of surfaces.

use crate::validate::EPSILON;
use crate::world::{FurnitureShape, World};
use parry2d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry2d_f64::query::{self, Ray, ShapeCastOptions};
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Segment, Shape, SharedShape};
use sweep_core::local::{Patch, Primitive};
use sweep_core::{
    DiscCast, DiscCastHit, DiscContact, DoorId, DoorState, FurnitureId, Geometry, Point2, RayHit,
    Real, Rect, SectorId, Surface, Vector2,
};

use sweep_core::math::Isometry2;

/// A straight piece of wall (or a closed door's leaf), for drawing and inspection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallSegment {
    /// One end.
    pub a: Point2,
    /// The other end.
    pub b: Point2,
    /// [`Surface::Wall`] or [`Surface::ClosedDoor`].
    pub surface: Surface,
}

#[derive(Clone)]
struct Obstacle {
    shape: SharedShape,
    position: Isometry2,
    reflectivity: Real,
    surface: Surface,
}

impl core::fmt::Debug for Obstacle {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Obstacle")
            .field("surface", &self.surface)
            .field("reflectivity", &self.reflectivity)
            .finish_non_exhaustive()
    }
}

/// The parry shapes of a world and their spatial indexes.
#[derive(Debug, Clone, Default)]
pub(crate) struct GeometricLayer {
    walls: Vec<WallSegment>,
    obstacles: Vec<Obstacle>,
    obstacle_index: Bvh,
    sector_index: Bvh,
    bounds: Option<Rect>,
    /// Every obstacle as segments and circles, for [`Geometry::surfaces_in`].
    patches: Vec<Patch>,
    /// The range of `patches` of each obstacle (start, end).
    patch_ranges: Vec<(u32, u32)>,
}

/// An obstacle's outline as patches: a segment, a circle, or the edges of a rectangle
/// or convex polygon.
fn push_patches(
    shape: Option<&FurnitureShape>,
    wall: Option<&WallSegment>,
    reflectivity: Real,
    surface: Surface,
    out: &mut Vec<Patch>,
) {
    let ring = |points: &[Point2], out: &mut Vec<Patch>| {
        for (i, &a) in points.iter().enumerate() {
            let b = points[(i + 1) % points.len()];
            out.push(Patch {
                primitive: Primitive::Segment { a, b },
                reflectivity,
                surface,
            });
        }
    };
    match (shape, wall) {
        (_, Some(w)) => out.push(Patch {
            primitive: Primitive::Segment { a: w.a, b: w.b },
            reflectivity,
            surface,
        }),
        (Some(FurnitureShape::Rectangle(r)), None) => ring(
            &[
                r.min,
                Point2::new(r.max.x, r.min.y),
                r.max,
                Point2::new(r.min.x, r.max.y),
            ],
            out,
        ),
        (Some(FurnitureShape::Circle(c)), None) => out.push(Patch {
            primitive: Primitive::Circle {
                centre: c.centre,
                radius: c.radius,
            },
            reflectivity,
            surface,
        }),
        (Some(FurnitureShape::ConvexPolygon(points)), None) => ring(points, out),
        (None, None) => {}
    }
}

fn aabb_of(r: &Rect) -> Aabb {
    Aabb::new(r.min, r.max)
}

/// One side of a sector, or an opening in it, on an axis-parallel line.
#[derive(Clone, Copy)]
struct Piece {
    vertical: bool,
    coordinate: Real,
    low: Real,
    high: Real,
    kind: PieceKind,
}

#[derive(Clone, Copy, PartialEq)]
enum PieceKind {
    Side,
    Opening,
}

/// Walls are the union of the sectors' sides, minus the openings of corridor links and
/// doors, each wall once however many sectors share it. Closed doors add a leaf across
/// their opening.
fn derive_walls(world: &World) -> Vec<WallSegment> {
    let mut pieces = Vec::with_capacity(4 * world.sectors().len() + world.doors().len());
    for s in world.sectors() {
        let r = s.rect;
        for (vertical, coordinate, low, high) in [
            (false, r.min.y, r.min.x, r.max.x),
            (false, r.max.y, r.min.x, r.max.x),
            (true, r.min.x, r.min.y, r.max.y),
            (true, r.max.x, r.min.y, r.max.y),
        ] {
            pieces.push(Piece {
                vertical,
                coordinate,
                low,
                high,
                kind: PieceKind::Side,
            });
        }
    }
    for [a, b] in world.links() {
        let (ra, rb) = (
            world.sectors()[a.index()].rect,
            world.sectors()[b.index()].rect,
        );
        if let Some(w) = crate::validate::shared_boundary(&ra, &rb) {
            pieces.push(Piece {
                vertical: w.vertical,
                coordinate: w.coordinate,
                low: w.low,
                high: w.high,
                kind: PieceKind::Opening,
            });
        }
    }
    let mut walls = Vec::new();
    for (i, d) in world.doors().iter().enumerate() {
        let [a, b] = d.sectors;
        let (ra, rb) = (
            world.sectors()[a.index()].rect,
            world.sectors()[b.index()].rect,
        );
        let Some(w) = crate::validate::shared_boundary(&ra, &rb) else {
            continue;
        };
        let along = if w.vertical {
            d.circle.centre.y
        } else {
            d.circle.centre.x
        };
        let (low, high) = (along - d.circle.radius, along + d.circle.radius);
        pieces.push(Piece {
            vertical: w.vertical,
            coordinate: w.coordinate,
            low,
            high,
            kind: PieceKind::Opening,
        });
        if d.state == DoorState::Closed {
            walls.push(segment(
                w.vertical,
                w.coordinate,
                low,
                high,
                Surface::ClosedDoor(DoorId(i as u32)),
            ));
        }
    }
    pieces.sort_by(|p, q| {
        p.vertical
            .cmp(&q.vertical)
            .then(p.coordinate.total_cmp(&q.coordinate))
    });
    let mut start = 0;
    while start < pieces.len() {
        let first = pieces[start];
        let mut end = start + 1;
        while end < pieces.len()
            && pieces[end].vertical == first.vertical
            && pieces[end].coordinate - first.coordinate <= EPSILON
        {
            end += 1;
        }
        let line = &pieces[start..end];
        let sides = merged(line.iter().filter(|p| p.kind == PieceKind::Side));
        let openings = merged(line.iter().filter(|p| p.kind == PieceKind::Opening));
        for (low, high) in subtract(&sides, &openings) {
            walls.push(segment(
                first.vertical,
                first.coordinate,
                low,
                high,
                Surface::Wall,
            ));
        }
        start = end;
    }
    walls
}

fn segment(
    vertical: bool,
    coordinate: Real,
    low: Real,
    high: Real,
    surface: Surface,
) -> WallSegment {
    let (a, b) = if vertical {
        (Point2::new(coordinate, low), Point2::new(coordinate, high))
    } else {
        (Point2::new(low, coordinate), Point2::new(high, coordinate))
    };
    WallSegment { a, b, surface }
}

/// The union of intervals, sorted and merged.
fn merged<'a>(pieces: impl Iterator<Item = &'a Piece>) -> Vec<(Real, Real)> {
    let mut intervals: Vec<(Real, Real)> = pieces.map(|p| (p.low, p.high)).collect();
    intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(Real, Real)> = Vec::with_capacity(intervals.len());
    for (lo, hi) in intervals {
        match out.last_mut() {
            Some(last) if lo <= last.1 + EPSILON => last.1 = last.1.max(hi),
            _ => out.push((lo, hi)),
        }
    }
    out
}

/// `sides` minus `openings` (both sorted and disjoint), dropping slivers.
fn subtract(sides: &[(Real, Real)], openings: &[(Real, Real)]) -> Vec<(Real, Real)> {
    let mut out = Vec::new();
    for &(lo, hi) in sides {
        let mut at = lo;
        for &(olo, ohi) in openings {
            if ohi <= at || olo >= hi {
                continue;
            }
            if olo - at > EPSILON {
                out.push((at, olo));
            }
            at = at.max(ohi);
        }
        if hi - at > EPSILON {
            out.push((at, hi));
        }
    }
    out
}

fn furniture_shape(shape: &FurnitureShape) -> Option<(SharedShape, Isometry2)> {
    match shape {
        FurnitureShape::Rectangle(r) => Some((
            SharedShape::new(Cuboid::new(Vector2::new(0.5 * r.width(), 0.5 * r.height()))),
            Isometry2::translation(r.centre().x, r.centre().y),
        )),
        FurnitureShape::Circle(c) => Some((
            SharedShape::new(Ball::new(c.radius)),
            Isometry2::translation(c.centre.x, c.centre.y),
        )),
        FurnitureShape::ConvexPolygon(points) => {
            let mut points = points.clone();
            if crate::validate::polygon_signed_area(&points) < 0.0 {
                points.reverse();
            }
            ConvexPolygon::from_convex_polyline(points.clone())
                .or_else(|| ConvexPolygon::from_convex_hull(&points))
                .map(|p| (SharedShape::new(p), Isometry2::identity()))
        }
    }
}

impl GeometricLayer {
    /// Builds the shapes and indexes of `world`.
    pub(crate) fn build(world: &World) -> Self {
        let walls = derive_walls(world);
        let mut patches = Vec::new();
        let mut patch_ranges = Vec::new();
        let mut obstacles: Vec<Obstacle> = walls
            .iter()
            .map(|w| {
                let start = patches.len() as u32;
                push_patches(
                    None,
                    Some(w),
                    world.wall_reflectivity(),
                    w.surface,
                    &mut patches,
                );
                patch_ranges.push((start, patches.len() as u32));
                Obstacle {
                    shape: SharedShape::new(Segment::new(w.a, w.b)),
                    position: Isometry2::identity(),
                    reflectivity: world.wall_reflectivity(),
                    surface: w.surface,
                }
            })
            .collect();
        for (i, f) in world.furniture().iter().enumerate() {
            if let Some((shape, position)) = furniture_shape(&f.shape) {
                let surface = Surface::Furniture(FurnitureId(i as u32));
                let start = patches.len() as u32;
                push_patches(Some(&f.shape), None, f.reflectivity, surface, &mut patches);
                patch_ranges.push((start, patches.len() as u32));
                obstacles.push(Obstacle {
                    shape,
                    position,
                    reflectivity: f.reflectivity,
                    surface,
                });
            }
        }
        let aabbs: Vec<Aabb> = obstacles
            .iter()
            .map(|o| o.shape.compute_aabb(&o.position))
            .collect();
        let sector_aabbs: Vec<Aabb> = world.sectors().iter().map(|s| aabb_of(&s.rect)).collect();
        Self {
            walls,
            obstacle_index: Bvh::from_leaves(BvhBuildStrategy::default(), &aabbs),
            sector_index: Bvh::from_leaves(BvhBuildStrategy::default(), &sector_aabbs),
            obstacles,
            bounds: Some(world.bounds()),
            patches,
            patch_ranges,
        }
    }

    /// Appends the patches of every obstacle whose bounding box meets `region`.
    fn surfaces_in(&self, region: &Rect, out: &mut Vec<Patch>) -> bool {
        let finite = [region.min.x, region.min.y, region.max.x, region.max.y]
            .iter()
            .all(|v| v.is_finite());
        if !finite {
            return false;
        }
        let aabb = aabb_of(region).loosened(EPSILON);
        for leaf in self.obstacle_index.intersect_aabb(&aabb) {
            let (start, end) = self.patch_ranges[leaf as usize];
            out.extend_from_slice(&self.patches[start as usize..end as usize]);
        }
        true
    }

    pub(crate) fn walls(&self) -> &[WallSegment] {
        &self.walls
    }

    /// Sectors whose rectangle meets `r` (boundaries included).
    pub(crate) fn sectors_touching<'a>(&'a self, r: &Rect) -> impl Iterator<Item = SectorId> + 'a {
        let aabb = aabb_of(r);
        self.sector_index
            .leaves(move |node| node.aabb().intersects(&aabb))
            .map(SectorId)
    }

    fn cast_ray(&self, origin: Point2, direction: Vector2, max_distance: Real) -> Option<RayHit> {
        let norm = direction.norm();
        if !(origin.x.is_finite() && origin.y.is_finite() && norm.is_finite() && norm > 0.0)
            || max_distance.is_nan()
            || max_distance < 0.0
        {
            return None;
        }
        let ray = Ray::new(origin, direction / norm);
        let (leaf, _) = self
            .obstacle_index
            .cast_ray(&ray, max_distance, |leaf, best| {
                let o = &self.obstacles[leaf as usize];
                o.shape.cast_ray(&o.position, &ray, best, true)
            })?;
        let o = &self.obstacles[leaf as usize];
        let hit = o
            .shape
            .cast_ray_and_get_normal(&o.position, &ray, max_distance, true)?;
        let mut normal = hit.normal;
        if normal.dot(&ray.dir) > 0.0 {
            normal = -normal;
        }
        Some(RayHit {
            distance: hit.time_of_impact,
            point: ray.point_at(hit.time_of_impact),
            normal,
            reflectivity: o.reflectivity,
            surface: o.surface,
        })
    }

    /// Whether `inside(i)` holds for a piece of furniture `i` whose bounding box holds
    /// `p`; the candidates are found through the obstacle index in O(log n).
    fn any_furniture_near(&self, p: Point2, mut inside: impl FnMut(usize) -> bool) -> bool {
        let aabb = Aabb::new(p, p).loosened(EPSILON);
        self.obstacle_index.intersect_aabb(&aabb).any(|leaf| {
            match self.obstacles[leaf as usize].surface {
                Surface::Furniture(id) => inside(id.index()),
                _ => false,
            }
        })
    }

    fn disc_contact(&self, centre: Point2, radius: Real) -> Option<DiscContact> {
        if !(centre.x.is_finite() && centre.y.is_finite() && radius.is_finite() && radius > 0.0) {
            return None;
        }
        let ball = Ball::new(radius);
        let at = Isometry2::translation(centre.x, centre.y);
        let aabb = ball.compute_aabb(&at).loosened(EPSILON);
        let mut best: Option<DiscContact> = None;
        for leaf in self.obstacle_index.intersect_aabb(&aabb) {
            let o = &self.obstacles[leaf as usize];
            let Ok(Some(c)) = query::contact(&at, &ball, &o.position, &*o.shape, 0.0) else {
                continue;
            };
            let depth = (-c.dist).max(0.0);
            if best.is_none_or(|b| depth > b.depth) {
                best = Some(DiscContact {
                    point: c.point2,
                    normal: *c.normal2,
                    depth,
                    surface: o.surface,
                });
            }
        }
        best
    }

    fn cast_disc(&self, cast: DiscCast) -> Option<DiscCastHit> {
        let norm = cast.direction.norm();
        let finite =
            cast.centre.x.is_finite() && cast.centre.y.is_finite() && cast.radius.is_finite();
        if !(finite && cast.radius > 0.0 && norm.is_finite() && norm > 0.0)
            || cast.max_distance.is_nan()
            || cast.max_distance < 0.0
            || cast.max_distance.is_infinite()
        {
            return None;
        }
        let dir = cast.direction / norm;
        let ball = Ball::new(cast.radius);
        let at = Isometry2::translation(cast.centre.x, cast.centre.y);
        let end = Isometry2::translation(
            cast.centre.x + dir.x * cast.max_distance,
            cast.centre.y + dir.y * cast.max_distance,
        );
        let swept = ball
            .compute_aabb(&at)
            .merged(&ball.compute_aabb(&end))
            .loosened(EPSILON);
        let options = ShapeCastOptions {
            max_time_of_impact: cast.max_distance,
            target_distance: 0.0,
            stop_at_penetration: false,
            compute_impact_geometry_on_penetration: true,
        };
        let mut best: Option<DiscCastHit> = None;
        for leaf in self.obstacle_index.intersect_aabb(&swept) {
            let o = &self.obstacles[leaf as usize];
            let Ok(Some(hit)) = query::cast_shapes(
                &at,
                &dir,
                &ball,
                &o.position,
                &Vector2::zeros(),
                &*o.shape,
                options,
            ) else {
                continue;
            };
            if best.is_none_or(|b| hit.time_of_impact < b.distance) {
                best = Some(DiscCastHit {
                    distance: hit.time_of_impact,
                    normal: -*hit.normal1,
                    surface: o.surface,
                });
            }
        }
        best
    }
}

impl Geometry for World {
    fn cast_ray(&self, origin: Point2, direction: Vector2, max_distance: Real) -> Option<RayHit> {
        self.geometric_layer()
            .cast_ray(origin, direction, max_distance)
    }

    fn disc_contact(&self, centre: Point2, radius: Real) -> Option<DiscContact> {
        self.geometric_layer().disc_contact(centre, radius)
    }

    fn cast_disc(&self, cast: DiscCast) -> Option<DiscCastHit> {
        self.geometric_layer().cast_disc(cast)
    }

    fn bounds(&self) -> Rect {
        self.geometric_layer()
            .bounds
            .unwrap_or_else(|| World::bounds(self))
    }

    fn surfaces_in(&self, region: &Rect, out: &mut Vec<Patch>) -> bool {
        self.geometric_layer().surfaces_in(region, out)
    }

    /// Exact: `p` is inside (or on) a piece of furniture where it stands now; only the
    /// pieces the obstacle index finds near `p` are tested (O(log n)).
    fn occupied(&self, p: Point2) -> bool {
        let furniture = self.furniture();
        self.geometric_layer()
            .any_furniture_near(p, |i| furniture.get(i).is_some_and(|f| f.shape.contains(p)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn piece(low: Real, high: Real) -> Piece {
        Piece {
            vertical: true,
            coordinate: 0.0,
            low,
            high,
            kind: PieceKind::Side,
        }
    }

    #[test]
    fn intervals_merge_and_subtract() {
        let sides = merged([piece(0.0, 2.0), piece(1.0, 3.0), piece(5.0, 6.0)].iter());
        assert_eq!(sides, vec![(0.0, 3.0), (5.0, 6.0)]);
        let holes = merged([piece(0.5, 1.0), piece(2.5, 5.5)].iter());
        assert_eq!(
            subtract(&sides, &holes),
            vec![(0.0, 0.5), (1.0, 2.5), (5.5, 6.0)]
        );
        // A hole that covers a whole side leaves nothing.
        assert!(subtract(&[(1.0, 2.0)], &[(0.0, 3.0)]).is_empty());
    }

    #[test]
    fn office_walls_are_each_drawn_once_with_openings() {
        let office = World::paper_office();
        let walls = office.walls();
        // The wall x = 3.75 from y = 0 to 10: S9|S10 (door D9,10 at y = 2), S8|S7 open
        // (corridor link), S1|S2 (doors at y = 7 and 9).
        let mut on_line: Vec<(Real, Real)> = walls
            .iter()
            .filter(|w| w.a.x == 3.75 && w.b.x == 3.75)
            .map(|w| (w.a.y, w.b.y))
            .collect();
        on_line.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert_eq!(
            on_line,
            vec![
                (0.0, 1.55),
                (2.45, 4.0),
                (6.0, 6.55),
                (7.45, 8.55),
                (9.45, 10.0)
            ]
        );
        // No two wall segments overlap.
        for (i, a) in walls.iter().enumerate() {
            for b in &walls[i + 1..] {
                let same_line = (a.a.x == a.b.x && b.a.x == b.b.x && a.a.x == b.a.x)
                    || (a.a.y == a.b.y && b.a.y == b.b.y && a.a.y == b.a.y);
                if same_line {
                    let (alo, ahi, blo, bhi) = if a.a.x == a.b.x {
                        (a.a.y, a.b.y, b.a.y, b.b.y)
                    } else {
                        (a.a.x, a.b.x, b.a.x, b.b.x)
                    };
                    assert!(
                        ahi.min(bhi) - alo.max(blo) <= EPSILON,
                        "{a:?} overlaps {b:?}"
                    );
                }
            }
        }
    }

    /// The layer is built when first asked for after a change; whatever was asked
    /// before, its answers are those of a world built afresh in the same state.
    #[test]
    fn the_layer_after_door_changes_is_a_fresh_worlds() {
        use sweep_core::{DoorId, DoorState, Geometry, Topology, Vector2};
        let mut world = crate::OfficeGenerator::new(60, 4).generate().unwrap();
        // the rays cross every door, so a stale leaf (or a missing one) shows
        let rays: Vec<(Point2, Vector2)> = world
            .door_ids()
            .filter_map(|d| world.door(d))
            .flat_map(|d| {
                let c = d.circle.centre;
                [
                    (c + Vector2::new(0.0, 0.5), -Vector2::y()),
                    (c + Vector2::new(0.5, 0.0), -Vector2::x()),
                ]
            })
            .collect();
        let answers = |w: &World| -> (Vec<WallSegment>, Vec<Option<(Real, Surface)>>) {
            let hits = rays
                .iter()
                .map(|&(o, d)| w.cast_ray(o, d, 1.0).map(|h| (h.distance, h.surface)))
                .collect();
            (w.walls().to_vec(), hits)
        };
        // closed doors may cut goals off: the fresh build's goals are the starts
        let fresh = |w: &World| {
            let mut spec = w.to_spec();
            spec.goals = Some(spec.starts.clone());
            World::from_spec(&spec).unwrap()
        };
        let doors = world.door_count() as u32;
        for (step, state) in [DoorState::Closed, DoorState::Unknown, DoorState::Open]
            .into_iter()
            .cycle()
            .take(9)
            .enumerate()
        {
            for d in (0..doors).filter(|d| (d + step as u32) % 3 == 0) {
                world.set_door_state(DoorId(d), state).unwrap();
            }
            // asked on odd steps only: the next change must drop what was built
            if step % 2 == 1 {
                assert_eq!(answers(&world), answers(&fresh(&world)), "step {step}");
            }
        }
        let (_, hits) = answers(&world);
        assert_eq!(answers(&world), answers(&fresh(&world)));
        // the doors with index a multiple of 3 were closed last
        assert!(
            hits.iter()
                .any(|h| matches!(h, Some((_, Surface::ClosedDoor(_)))))
        );
    }
}
