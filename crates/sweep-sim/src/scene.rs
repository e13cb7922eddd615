//! What one robot meets during its step: the world plus the other robots' bodies, found
//! through the grid.

use crate::grid::Grid;
use core::cell::RefCell;
use sweep_core::local::{Patch, Primitive};
use sweep_core::{
    DiscCast, DiscCastHit, DiscContact, Geometry, Point2, RayHit, Real, Rect, Surface, Vector2,
};

/// A robot body as others see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Body {
    pub(crate) centre: Point2,
    pub(crate) radius: Real,
    pub(crate) reflectivity: Real,
}

impl Body {
    fn patch(&self) -> Patch {
        Patch {
            primitive: Primitive::Circle {
                centre: self.centre,
                radius: self.radius,
            },
            reflectivity: self.reflectivity,
            surface: Surface::Other,
        }
    }
}

/// How much larger than asked a robot's cached world query is (in meters): the cache
/// serves the robot until it has moved this far.
const CACHE_MARGIN: Real = 0.05;

/// A robot's last world query: the patches of the world within `region`.
#[derive(Debug, Clone, Default)]
pub(crate) struct WorldCache {
    region: Option<Rect>,
    patches: Vec<Patch>,
}

fn contains(outer: &Rect, inner: &Rect) -> bool {
    outer.min.x <= inner.min.x
        && outer.min.y <= inner.min.y
        && outer.max.x >= inner.max.x
        && outer.max.y >= inner.max.y
}

/// The world and every robot but `me`.
pub(crate) struct Scene<'a, G: Geometry + ?Sized> {
    pub(crate) world: &'a G,
    /// `me`'s cache of world patches (the world does not change during a run).
    pub(crate) cache: &'a RefCell<WorldCache>,
    pub(crate) grid: &'a Grid,
    pub(crate) bodies: &'a [Body],
    pub(crate) max_radius: Real,
    pub(crate) me: usize,
}

impl<G: Geometry + ?Sized> Scene<'_, G> {
    /// Calls `visit` with the other robots whose bodies may meet `region`.
    fn bodies_near(&self, region: &Rect, mut visit: impl FnMut(&Body)) {
        if self.bodies.is_empty() || (self.bodies.len() == 1 && self.me == 0) {
            return; // no other robot (a lone robot's step skips the grid)
        }
        self.grid.for_each_near(region, self.max_radius, |i| {
            if i == self.me {
                return;
            }
            let b = &self.bodies[i];
            let r = b.radius;
            if b.centre.x + r >= region.min.x
                && b.centre.x - r <= region.max.x
                && b.centre.y + r >= region.min.y
                && b.centre.y - r <= region.max.y
            {
                visit(b);
            }
        });
    }
}

fn swept_rect(from: Point2, dir: Vector2, length: Real, grow: Real) -> Option<Rect> {
    let n = dir.norm();
    if !(n.is_finite() && n > 0.0 && length.is_finite() && length >= 0.0) {
        return None;
    }
    let to = from + dir / n * length;
    Some(Rect {
        min: Point2::new(from.x.min(to.x) - grow, from.y.min(to.y) - grow),
        max: Point2::new(from.x.max(to.x) + grow, from.y.max(to.y) + grow),
    })
}

impl<G: Geometry + ?Sized> Geometry for Scene<'_, G> {
    fn cast_ray(&self, origin: Point2, direction: Vector2, max_distance: Real) -> Option<RayHit> {
        let mut best = self.world.cast_ray(origin, direction, max_distance);
        let Some(region) = swept_rect(origin, direction, max_distance.min(1e12), 0.0) else {
            return best;
        };
        let dir = direction.normalize();
        self.bodies_near(&region, |b| {
            let limit = best.map_or(max_distance, |h| h.distance);
            if let Some((t, normal)) = b.patch().cast_ray(origin, dir, limit) {
                if best.is_none_or(|h| t < h.distance) {
                    best = Some(RayHit {
                        distance: t,
                        point: origin + dir * t,
                        normal,
                        reflectivity: b.reflectivity,
                        surface: Surface::Other,
                    });
                }
            }
        });
        best
    }

    fn disc_contact(&self, centre: Point2, radius: Real) -> Option<DiscContact> {
        let mut best = self.world.disc_contact(centre, radius);
        let Some(region) = swept_rect(centre, Vector2::x(), 0.0, radius) else {
            return best;
        };
        self.bodies_near(&region, |b| {
            let d = centre - b.centre;
            let depth = b.radius + radius - d.norm();
            if depth >= 0.0 && best.is_none_or(|c| depth > c.depth) {
                let normal = d.try_normalize(0.0).unwrap_or_else(Vector2::x);
                best = Some(DiscContact {
                    point: b.centre + normal * b.radius,
                    normal,
                    depth,
                    surface: Surface::Other,
                });
            }
        });
        best
    }

    fn cast_disc(&self, cast: DiscCast) -> Option<DiscCastHit> {
        let mut best = self.world.cast_disc(cast);
        let Some(region) = swept_rect(cast.centre, cast.direction, cast.max_distance, cast.radius)
        else {
            return best;
        };
        let dir = cast.direction.normalize();
        self.bodies_near(&region, |b| {
            let limit = best.map_or(cast.max_distance, |h| h.distance);
            if let Some((t, normal)) = b.patch().cast_disc(cast.centre, cast.radius, dir, limit) {
                if best.is_none_or(|h| t < h.distance) {
                    best = Some(DiscCastHit {
                        distance: t,
                        normal,
                        surface: Surface::Other,
                    });
                }
            }
        });
        best
    }

    fn bounds(&self) -> Rect {
        self.world.bounds()
    }

    fn surfaces_in(&self, region: &Rect, out: &mut Vec<Patch>) -> bool {
        let mut cache = self.cache.borrow_mut();
        if !cache.region.is_some_and(|r| contains(&r, region)) {
            let m = CACHE_MARGIN;
            let grown = Rect {
                min: Point2::new(region.min.x - m, region.min.y - m),
                max: Point2::new(region.max.x + m, region.max.y + m),
            };
            cache.patches.clear();
            cache.region = None;
            if !self.world.surfaces_in(&grown, &mut cache.patches) {
                return false;
            }
            cache.region = Some(grown);
        }
        out.extend_from_slice(&cache.patches);
        self.bodies_near(region, |b| out.push(b.patch()));
        true
    }
}
