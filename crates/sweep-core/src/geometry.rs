//! The geometric view of a world: what a robot's sensors and body meet.
//!
//! All queries are in world coordinates (meters).

use crate::id::{DoorId, FurnitureId};
use crate::local::Patch;
use crate::math::{Point2, Real, Vector2};
use crate::shape::Rect;
use serde::{Deserialize, Serialize};

/// What a query hit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Surface {
    /// A wall (a sector boundary, minus door openings and open corridor joins).
    Wall,
    /// The leaf of a door that is known to be closed.
    ClosedDoor(DoorId),
    /// A piece of furniture.
    Furniture(FurnitureId),
    /// Something that is not part of the world model (another robot, say).
    Other,
}

/// The first thing a ray meets.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RayHit {
    /// Distance from the ray origin (in meters).
    pub distance: Real,
    /// The point hit.
    pub point: Point2,
    /// The outward unit normal of the surface at the hit point (pointing back toward the
    /// ray's side).
    pub normal: Vector2,
    /// Reflectivity of the surface in [0, 1] (1 = white, 0 = black).
    pub reflectivity: Real,
    /// What was hit.
    pub surface: Surface,
}

/// Where a disc touches or overlaps something.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DiscContact {
    /// The point of the obstacle closest to (or deepest inside) the disc.
    pub point: Point2,
    /// Unit normal pointing from the obstacle toward the disc's centre: moving the disc
    /// along it by `depth` separates the two.
    pub normal: Vector2,
    /// Penetration depth (in meters, ≥ 0; 0 when just touching).
    pub depth: Real,
    /// What the disc touches.
    pub surface: Surface,
}

/// A disc swept along a straight line: the query of [`Geometry::cast_disc`].
///
/// Named fields keep the two lengths apart (a positional `radius` and `max_distance`
/// are easy to swap), and an implementation's signature stays one line.
///
/// # Examples
///
/// ```
/// use sweep_core::{DiscCast, Geometry, OpenSpace, Point2, Vector2};
///
/// let cast = DiscCast {
///     centre: Point2::origin(),
///     radius: 0.1,
///     direction: Vector2::x(),
///     max_distance: 2.0,
/// };
/// assert!(OpenSpace.cast_disc(cast).is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscCast {
    /// Where the disc's centre starts (world frame, in meters).
    pub centre: Point2,
    /// The disc's radius (in meters).
    pub radius: Real,
    /// The direction of the move (need not be unit).
    pub direction: Vector2,
    /// How far the centre moves at the most (in meters).
    pub max_distance: Real,
}

/// The first contact of a disc swept along a straight line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DiscCastHit {
    /// How far the disc's centre travels (in meters) before it touches.
    pub distance: Real,
    /// Unit normal of the obstacle at the contact, pointing toward the disc.
    pub normal: Vector2,
    /// What the disc meets.
    pub surface: Surface,
}

/// Geometric queries against a world's walls, closed doors and furniture.
///
/// Implementations must never report a disc free that overlaps a wall, and must return
/// `None` (not panic) for non-finite input.
pub trait Geometry {
    /// The first surface a ray from `origin` along `direction` (need not be unit) meets
    /// within `max_distance` meters; `None` if nothing is that close or the input is not
    /// finite.
    fn cast_ray(&self, origin: Point2, direction: Vector2, max_distance: Real) -> Option<RayHit>;

    /// The deepest contact of a disc of `radius` meters at `centre` with any surface;
    /// `None` when the disc is free.
    fn disc_contact(&self, centre: Point2, radius: Real) -> Option<DiscContact>;

    /// The first surface a disc of `cast.radius` meters at `cast.centre` meets when
    /// moved along `cast.direction` (need not be unit) for at most `cast.max_distance`
    /// meters (see [`DiscCast`]). A disc that already touches something and moves into it
    /// hits at distance 0.
    ///
    /// The default marches the disc in steps of [`CAST_DISC_STEP`] with
    /// [`disc_contact`](Self::disc_contact) and reports the last free distance, with
    /// the contact's normal: slow, and blind to obstacles thinner than a step, so a
    /// world that can sweep a disc exactly (as `sweep-world`'s and the maps' do)
    /// overrides it. The march ends past [`bounds`](Self::bounds), whatever
    /// `max_distance` says. `None` for non-finite input or a zero direction.
    fn cast_disc(&self, cast: DiscCast) -> Option<DiscCastHit> {
        let d = cast.direction.try_normalize(0.0)?;
        if !(cast.centre.x.is_finite()
            && cast.centre.y.is_finite()
            && cast.max_distance.is_finite())
        {
            return None;
        }
        // every surface lies in `bounds`: beyond it there is nothing to hit, so the march
        // is bounded by the world's size whatever `max_distance` says
        let b = self.bounds();
        let half_diagonal = 0.5 * b.width().hypot(b.height());
        let max_distance = cast
            .max_distance
            .min((cast.centre - b.centre()).norm() + half_diagonal + cast.radius.abs());
        let mut t: Real = 0.0;
        loop {
            let next = (t + CAST_DISC_STEP).min(max_distance);
            if let Some(c) = self.disc_contact(cast.centre + d * next, cast.radius) {
                return Some(DiscCastHit {
                    distance: t,
                    normal: c.normal,
                    surface: c.surface,
                });
            }
            if next >= max_distance {
                return None;
            }
            t = next;
        }
    }

    /// A rectangle holding every surface of the world.
    fn bounds(&self) -> Rect;

    /// Whether a disc of `radius` meters at `centre` touches nothing.
    fn disc_is_free(&self, centre: Point2, radius: Real) -> bool {
        self.disc_contact(centre, radius).is_none()
    }

    /// Appends to `out` patches (segments and circles, see [`crate::local`]) that hold
    /// every surface point inside `region` (they may reach beyond it) and returns
    /// `true`; or appends nothing and returns `false` when this geometry cannot list its
    /// surfaces, the default, and callers then use the other queries.
    ///
    /// Patches are outlines: a closed outline's interior is not solid to them, so the
    /// patches answer like the geometry for rays and discs that start outside every
    /// obstacle. Robots use it for a fast path: one query per step, then analytic ray
    /// casts and disc sweeps against only the patches near them.
    fn surfaces_in(&self, region: &Rect, out: &mut Vec<Patch>) -> bool {
        let _ = (region, out);
        false
    }

    /// Whether `p` lies inside (or on) a solid obstacle: floor nobody can clean, such as
    /// the ground under furniture or an occupied map cell. Walls of zero thickness do not
    /// make floor beside them occupied. The default asks whether a disc of
    /// [`OCCUPIED_PROBE`] radius at `p` touches anything; worlds that know their
    /// obstacles' interiors override it with an exact test.
    fn occupied(&self, p: Point2) -> bool {
        self.disc_contact(p, OCCUPIED_PROBE).is_some()
    }
}

/// The step of the default [`Geometry::cast_disc`] (in meters): one millimetre.
pub const CAST_DISC_STEP: Real = 0.001;

/// The radius of the probe disc of the default [`Geometry::occupied`] (in meters): one
/// micrometre.
pub const OCCUPIED_PROBE: Real = 1e-6;

/// Implements [`Geometry`] for a type by handing every query, the provided ones too, to
/// the geometry an expression reaches from it: for pointers (`&T`, `Box<T>`, …) and for
/// wrappers that change the topology but not the geometry (`sweep-sim`'s split sectors).
/// Write the impl's generics in brackets, the type, and a closure from `&self` to the
/// inner geometry.
///
/// # Examples
///
/// ```
/// use sweep_core::{Geometry, OpenSpace, Point2, Vector2};
///
/// /// A world with a name, whose geometry is the inner one's.
/// struct Named<G> { name: &'static str, inner: G }
/// sweep_core::forward_geometry!(impl[G: Geometry] Named<G> => |w| &w.inner);
///
/// let w = Named { name: "open", inner: OpenSpace };
/// assert!(w.cast_ray(Point2::origin(), Vector2::x(), 1.0).is_none());
/// assert_eq!(w.bounds(), OpenSpace.bounds());
/// # let _ = w.name;
/// ```
#[macro_export]
macro_rules! forward_geometry {
    (impl[$($generics:tt)*] $ty:ty => |$s:ident| $inner:expr) => {
        impl<$($generics)*> $crate::Geometry for $ty {
            fn cast_ray(&self, origin: $crate::Point2, direction: $crate::Vector2, max_distance: $crate::Real) -> Option<$crate::RayHit> {
                let $s = self;
                $crate::Geometry::cast_ray($inner, origin, direction, max_distance)
            }
            fn disc_contact(&self, centre: $crate::Point2, radius: $crate::Real) -> Option<$crate::DiscContact> {
                let $s = self;
                $crate::Geometry::disc_contact($inner, centre, radius)
            }
            fn cast_disc(&self, cast: $crate::DiscCast) -> Option<$crate::DiscCastHit> {
                let $s = self;
                $crate::Geometry::cast_disc($inner, cast)
            }
            fn bounds(&self) -> $crate::Rect {
                let $s = self;
                $crate::Geometry::bounds($inner)
            }
            fn disc_is_free(&self, centre: $crate::Point2, radius: $crate::Real) -> bool {
                let $s = self;
                $crate::Geometry::disc_is_free($inner, centre, radius)
            }
            fn surfaces_in(&self, region: &$crate::Rect, out: &mut Vec<$crate::Patch>) -> bool {
                let $s = self;
                $crate::Geometry::surfaces_in($inner, region, out)
            }
            fn occupied(&self, p: $crate::Point2) -> bool {
                let $s = self;
                $crate::Geometry::occupied($inner, p)
            }
        }
    };
}

forward_geometry!(impl[T: Geometry + ?Sized] &T => |s| &**s);
forward_geometry!(impl[T: Geometry + ?Sized] &mut T => |s| &**s);
forward_geometry!(impl[T: Geometry + ?Sized] Box<T> => |s| &**s);
forward_geometry!(impl[T: Geometry + ?Sized] std::sync::Arc<T> => |s| &**s);
forward_geometry!(impl[T: Geometry + ?Sized] std::rc::Rc<T> => |s| &**s);

/// A test double: unbounded empty space, where nothing is ever hit.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpenSpace;

impl Geometry for OpenSpace {
    fn cast_ray(&self, _: Point2, _: Vector2, _: Real) -> Option<RayHit> {
        None
    }

    fn disc_contact(&self, _: Point2, _: Real) -> Option<DiscContact> {
        None
    }

    fn cast_disc(&self, _: DiscCast) -> Option<DiscCastHit> {
        None
    }

    fn bounds(&self) -> Rect {
        Rect {
            min: Point2::new(Real::MIN, Real::MIN),
            max: Point2::new(Real::MAX, Real::MAX),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wall along x = 1, known only by its disc contacts.
    struct WallAtOne;

    impl Geometry for WallAtOne {
        fn cast_ray(&self, _: Point2, _: Vector2, _: Real) -> Option<RayHit> {
            None
        }
        fn disc_contact(&self, centre: Point2, radius: Real) -> Option<DiscContact> {
            let depth = centre.x + radius - 1.0;
            (depth > 0.0).then(|| DiscContact {
                point: Point2::new(1.0, centre.y),
                normal: -Vector2::x(),
                depth,
                surface: Surface::Wall,
            })
        }
        fn bounds(&self) -> Rect {
            OpenSpace.bounds()
        }
    }

    #[test]
    fn the_default_disc_cast_marches_to_the_last_free_step() {
        let w = WallAtOne;
        let hit = w
            .cast_disc(DiscCast {
                centre: Point2::origin(),
                radius: 0.1,
                direction: Vector2::new(2.0, 0.0),
                max_distance: 5.0,
            })
            .unwrap();
        assert!(hit.distance <= 0.9 && hit.distance > 0.9 - CAST_DISC_STEP - 1e-9);
        assert_eq!((hit.normal, hit.surface), (-Vector2::x(), Surface::Wall));
        // away from the wall, no direction, no length: no hit
        for (direction, max_distance) in [
            (Vector2::y(), 5.0),
            (Vector2::zeros(), 5.0),
            (Vector2::x(), Real::NAN),
        ] {
            let cast = DiscCast {
                centre: Point2::origin(),
                radius: 0.1,
                direction,
                max_distance,
            };
            assert!(w.cast_disc(cast).is_none(), "{cast:?}");
        }
    }

    /// Nothing inside a 2 m box.
    struct EmptyBox;

    impl Geometry for EmptyBox {
        fn cast_ray(&self, _: Point2, _: Vector2, _: Real) -> Option<RayHit> {
            None
        }
        fn disc_contact(&self, _: Point2, _: Real) -> Option<DiscContact> {
            None
        }
        fn bounds(&self) -> Rect {
            Rect::new(Point2::origin(), Point2::new(2.0, 2.0)).unwrap()
        }
    }

    #[test]
    fn the_default_disc_cast_stops_at_the_worlds_bounds() {
        // 1e15 m in 1 mm steps would never end; past the bounds there is nothing to hit
        let hit = EmptyBox.cast_disc(DiscCast {
            centre: Point2::new(1.0, 1.0),
            radius: 0.1,
            direction: Vector2::x(),
            max_distance: 1e15,
        });
        assert!(hit.is_none());
    }
}
