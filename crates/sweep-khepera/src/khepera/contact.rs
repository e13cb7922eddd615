//! Motion through contact: the disc swept along its chord, sliding along what it
//! meets.

use super::Khepera;
use sweep_core::robot::ContactEvent;
use sweep_core::{DiscCast, Geometry, Point2, Real, Vector2};

/// How far the body stays back from a surface it stops at (in meters), so rounding
/// never leaves it inside.
const SKIN: Real = 1e-9;

/// How much farther than the body's radius plus its motion (in meters) every surface
/// must be for a step to skip the sweep (covers rounding).
pub(super) const SWEEP_CLEARANCE: Real = 1e-9;

/// At most this many slides along surfaces in one step.
const MAX_SLIDES: usize = 3;

impl Khepera {
    /// Moves the disc from the current position by `chord`, stopping at contacts and
    /// sliding along what it meets; records the contacts.
    pub(super) fn move_disc<G: Geometry + ?Sized>(&mut self, geo: &G, chord: Vector2) -> Point2 {
        let (r, start) = (self.params.radius, self.pose.position());
        sweep_disc(geo, r, start, chord, &mut self.contacts)
    }
}

/// Moves a disc of radius `r` from `start` by `chord` through `geo`, stopping at contacts
/// and sliding along what it meets; records the contacts in `contacts`.
pub(super) fn sweep_disc<G: Geometry + ?Sized>(
    geo: &G,
    r: Real,
    start: Point2,
    chord: Vector2,
    contacts: &mut Vec<ContactEvent>,
) -> Point2 {
    let mut pos = start;
    let mut rem = chord;
    let mut touched = false;
    for _ in 0..MAX_SLIDES {
        let len = rem.norm();
        if len <= 0.0 {
            break;
        }
        let Some(hit) = geo.cast_disc(DiscCast {
            centre: pos,
            radius: r,
            direction: rem,
            max_distance: len,
        }) else {
            pos += rem;
            break;
        };
        touched = true;
        let dir = rem / len;
        let t = (hit.distance - SKIN).max(0.0).min(len);
        pos += dir * t;
        let mut normal = hit.normal;
        if hit.distance <= 1e-6 {
            // Already touching: a contact query gives the surface's normal more
            // reliably than a sweep of length ~0 does.
            if let Some(c) = geo.disc_contact(pos, r + 1e-6) {
                if c.normal.dot(&dir) < 0.0 {
                    normal = c.normal;
                }
            }
        }
        contacts.push(ContactEvent {
            point: pos - normal * r,
            normal,
            surface: hit.surface,
        });
        let left = dir * (len - t);
        let into = left.dot(&normal);
        rem = if into < 0.0 {
            left - normal * into
        } else {
            left
        };
    }
    // A step that met something ends where the body is free, or does not move.
    if touched && geo.disc_contact(pos, r).is_some_and(|c| c.depth > SKIN) {
        return start;
    }
    pos
}
