//! Which part of a rectangle a sector's floor is: a grid of cells, each inside or not.
//!
//! A sector of the paper's office is its rectangle, but a room of a segmented floor plan
//! is any shape: its bounding rectangle also holds parts of the corridor and of the rooms
//! beside it. [`Topology::sector_cells`](crate::Topology::sector_cells) gives such a
//! sector's cells, and `Clean(S)` covers those, with the rest of the rectangle behind a
//! virtual wall.

use crate::error::{Error, require_finite, require_positive};
use crate::math::{Point2, Real};
use crate::shape::Rect;
use serde::{Deserialize, Serialize};

/// The most cells a [`CellMask`] may have (64 M: a 400 × 400 m room at 5 cm).
pub const MAX_MASK_CELLS: usize = 1 << 26;

/// A grid of square cells over a rectangle, each inside the region or not.
///
/// Cell (i, j) spans `[min.x + i·cell, min.x + (i+1)·cell) × [min.y + j·cell, …)`; row
/// j = 0 is at the bottom (smallest y).
///
/// # Examples
///
/// ```
/// use sweep_core::{CellMask, Point2};
/// // An L-shaped room of three 1 m cells: the top-right cell is not in it.
/// let room = CellMask::new(Point2::new(0.0, 0.0), 1.0, 2, 2, vec![true, true, true, false]).unwrap();
/// assert!(room.contains(Point2::new(1.5, 0.5)));
/// assert!(!room.contains(Point2::new(1.5, 1.5)));
/// assert!(!room.contains(Point2::new(5.0, 0.5)));
/// assert_eq!(room.area(), 3.0);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MaskData", into = "MaskData")]
pub struct CellMask {
    min: Point2,
    cell: Real,
    nx: usize,
    ny: usize,
    inside: Vec<bool>,
    count: usize,
}

/// The serialised form, checked on the way in.
#[derive(Serialize, Deserialize)]
struct MaskData {
    min: Point2,
    cell: Real,
    nx: usize,
    ny: usize,
    inside: Vec<bool>,
}

impl TryFrom<MaskData> for CellMask {
    type Error = Error;
    fn try_from(d: MaskData) -> Result<Self, Error> {
        Self::new(d.min, d.cell, d.nx, d.ny, d.inside)
    }
}

impl From<CellMask> for MaskData {
    fn from(m: CellMask) -> Self {
        Self {
            min: m.min,
            cell: m.cell,
            nx: m.nx,
            ny: m.ny,
            inside: m.inside,
        }
    }
}

impl CellMask {
    /// A mask of `nx × ny` cells of `cell` meters from `min` (its lower-left corner),
    /// `inside` in row order from the bottom row.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] or [`Error::NonPositive`] for a bad corner or cell size, an
    /// empty grid, an `inside` of another length than `nx × ny`, more than
    /// [`MAX_MASK_CELLS`] cells, or no cell inside (as a non-positive "cells inside").
    pub fn new(
        min: Point2,
        cell: Real,
        nx: usize,
        ny: usize,
        inside: Vec<bool>,
    ) -> Result<Self, Error> {
        require_finite("mask corner x", min.x)?;
        require_finite("mask corner y", min.y)?;
        require_positive("mask cell size", cell)?;
        require_positive("mask columns", nx as Real)?;
        require_positive("mask rows", ny as Real)?;
        let n = nx.checked_mul(ny).filter(|&n| n <= MAX_MASK_CELLS);
        if n != Some(inside.len()) {
            return Err(Error::NonPositive {
                what: "mask cells matching columns × rows (at most MAX_MASK_CELLS)",
                value: -(inside.len() as Real),
            });
        }
        require_finite("mask corner x + width", min.x + nx as Real * cell)?;
        require_finite("mask corner y + height", min.y + ny as Real * cell)?;
        let count = inside.iter().filter(|&&b| b).count();
        require_positive("mask cells inside", count as Real)?;
        Ok(Self {
            min,
            cell,
            nx,
            ny,
            inside,
            count,
        })
    }

    /// The side of a cell (in meters).
    #[must_use]
    pub fn cell(&self) -> Real {
        self.cell
    }

    /// The columns and rows.
    #[must_use]
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// The rectangle the grid spans.
    #[must_use]
    pub fn bounds(&self) -> Rect {
        Rect {
            min: self.min,
            max: Point2::new(
                self.min.x + self.nx as Real * self.cell,
                self.min.y + self.ny as Real * self.cell,
            ),
        }
    }

    /// How many cells are inside.
    #[must_use]
    pub fn inside_count(&self) -> usize {
        self.count
    }

    /// The area inside (in m²).
    #[must_use]
    pub fn area(&self) -> Real {
        self.count as Real * self.cell * self.cell
    }

    /// Whether cell (i, j) is inside (`false` off the grid).
    #[must_use]
    pub fn cell_inside(&self, i: usize, j: usize) -> bool {
        i < self.nx && j < self.ny && self.inside[j * self.nx + i]
    }

    /// Whether `p` lies in a cell that is inside (`false` off the grid or for a
    /// non-finite point).
    #[must_use]
    pub fn contains(&self, p: Point2) -> bool {
        let (u, v) = (
            (p.x - self.min.x) / self.cell,
            (p.y - self.min.y) / self.cell,
        );
        if !(u >= 0.0 && v >= 0.0 && u < self.nx as Real && v < self.ny as Real) {
            return false;
        }
        self.cell_inside(u as usize, v as usize)
    }

    /// The centre of the inside cell nearest `p` (by rings of cells around the cell
    /// nearest `p`, at most the grid's size); `None` for a non-finite point.
    #[must_use]
    pub fn nearest_inside(&self, p: Point2) -> Option<Point2> {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return None;
        }
        let clamp = |v: Real, n: usize| (v.max(0.0) as usize).min(n - 1);
        let ci = clamp((p.x - self.min.x) / self.cell, self.nx);
        let cj = clamp((p.y - self.min.y) / self.cell, self.ny);
        let centre = |i: usize, j: usize| {
            Point2::new(
                self.min.x + (i as Real + 0.5) * self.cell,
                self.min.y + (j as Real + 0.5) * self.cell,
            )
        };
        let mut best: Option<(Real, Point2)> = None;
        for ring in 0..self.nx.max(self.ny) {
            let (i0, i1) = (ci.saturating_sub(ring), (ci + ring).min(self.nx - 1));
            let (j0, j1) = (cj.saturating_sub(ring), (cj + ring).min(self.ny - 1));
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let on_ring = i.abs_diff(ci) == ring || j.abs_diff(cj) == ring;
                    if on_ring && self.inside[j * self.nx + i] {
                        let c = centre(i, j);
                        let d = (c - p).norm_squared();
                        if best.is_none_or(|(b, _)| d < b) {
                            best = Some((d, c));
                        }
                    }
                }
            }
            // A cell of a later ring is at least `ring` cells away: stop once the best
            // found is nearer than that.
            if let Some((d, c)) = best {
                let reach = ring as Real * self.cell;
                if d.sqrt() <= reach {
                    return Some(c);
                }
            }
        }
        best.map(|(_, c)| c)
    }

    /// How far a ray from `origin` along the unit vector `dir` stays inside, stepping a
    /// quarter cell at a time, up to `max` meters (0 when `origin` is outside; `max` when
    /// the ray stays inside all the way).
    #[must_use]
    pub fn exit_distance(&self, origin: Point2, dir: crate::Vector2, max: Real) -> Real {
        let step = 0.25 * self.cell;
        let mut t = 0.0;
        while t <= max {
            if !self.contains(origin + dir * t) {
                return t;
            }
            t += step;
        }
        max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_room() -> CellMask {
        CellMask::new(
            Point2::new(1.0, 2.0),
            0.5,
            2,
            2,
            vec![true, true, true, false],
        )
        .unwrap()
    }

    #[test]
    fn cells_and_points() {
        let m = l_room();
        assert_eq!(m.size(), (2, 2));
        assert_eq!(m.inside_count(), 3);
        assert!((m.area() - 0.75).abs() < 1e-12);
        assert!(m.contains(Point2::new(1.1, 2.1)));
        assert!(m.contains(Point2::new(1.9, 2.4)));
        assert!(!m.contains(Point2::new(1.9, 2.6)));
        assert!(!m.contains(Point2::new(0.9, 2.1)));
        assert!(!m.contains(Point2::new(2.0, 2.1)), "max edge is outside");
        assert!(!m.contains(Point2::new(Real::NAN, 2.1)));
        assert_eq!(m.bounds().max, Point2::new(2.0, 3.0));
    }

    #[test]
    fn exit_distance_stops_at_the_first_outside_cell() {
        let m = l_room();
        let d = m.exit_distance(Point2::new(1.25, 2.25), crate::Vector2::y(), 10.0);
        assert!((0.75..=0.875).contains(&d), "{d}");
        let d = m.exit_distance(Point2::new(1.75, 2.25), crate::Vector2::y(), 10.0);
        assert!((0.25..=0.375).contains(&d), "{d}");
        assert_eq!(
            m.exit_distance(Point2::new(1.25, 2.25), crate::Vector2::y(), 0.1),
            0.1
        );
        assert_eq!(
            m.exit_distance(Point2::new(5.0, 5.0), crate::Vector2::x(), 1.0),
            0.0
        );
    }

    #[test]
    fn nearest_inside_cell() {
        let m = l_room();
        let c = m.nearest_inside(Point2::new(1.9, 2.9)).unwrap();
        assert!(
            c == Point2::new(1.25, 2.75) || c == Point2::new(1.75, 2.25),
            "{c:?}"
        );
        assert_eq!(
            m.nearest_inside(Point2::new(-5.0, 2.1)),
            Some(Point2::new(1.25, 2.25))
        );
        assert_eq!(
            m.nearest_inside(Point2::new(1.2, 2.2)),
            Some(Point2::new(1.25, 2.25))
        );
        assert_eq!(m.nearest_inside(Point2::new(Real::NAN, 0.0)), None);
    }

    #[test]
    fn bad_masks_are_errors() {
        let p = Point2::new(0.0, 0.0);
        assert!(CellMask::new(p, 0.0, 1, 1, vec![true]).is_err());
        assert!(CellMask::new(p, Real::NAN, 1, 1, vec![true]).is_err());
        assert!(CellMask::new(p, 1.0, 0, 1, vec![]).is_err());
        assert!(CellMask::new(p, 1.0, 2, 1, vec![true]).is_err());
        assert!(CellMask::new(p, 1.0, 1, 1, vec![false]).is_err());
        assert!(CellMask::new(p, 1.0, usize::MAX, 2, vec![true]).is_err());
        assert!(CellMask::new(Point2::new(Real::MAX, 0.0), 1e300, 2, 1, vec![true; 2]).is_err());
    }

    #[test]
    fn serde_round_trip_checks_on_the_way_in() {
        let m = l_room();
        let json = serde_json::to_string(&m).unwrap();
        let back: CellMask = serde_json::from_str(&json).unwrap();
        assert_eq!(back, m);
        let bad = json.replace("[true,true,true,false]", "[true]");
        assert!(serde_json::from_str::<CellMask>(&bad).is_err());
    }
}
