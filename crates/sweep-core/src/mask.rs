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

/// The centre of cell (i, j) of a grid of square cells of side `cell` (in meters) whose
/// cell (0, 0) has its lower-left corner at `min`: column i, row j from the bottom, as
/// [`CellMask`] numbers them. Every grid of the workspace (coverage grids, rasters,
/// masks, the estimators' cells) places its cell centres with it.
///
/// # Examples
///
/// ```
/// use sweep_core::{Point2, cell_centre};
/// let c = cell_centre(Point2::new(1.0, 2.0), 0.5, 3, 0);
/// assert_eq!((c.x, c.y), (2.75, 2.25));
/// ```
#[must_use]
pub fn cell_centre(min: Point2, cell: Real, i: usize, j: usize) -> Point2 {
    Point2::new(
        min.x + (i as Real + 0.5) * cell,
        min.y + (j as Real + 0.5) * cell,
    )
}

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
        Rect::of_cells(self.min, self.cell, self.nx, self.ny)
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
        let centre = |i: usize, j: usize| cell_centre(self.min, self.cell, i, j);
        // How far (in meters, the larger of |dx| and |dy|) `p` lies from the centre of
        // its nearest cell: more than half a cell when `p` is off the grid.
        let off = {
            let c = centre(ci, cj);
            (p.x - c.x).abs().max((p.y - c.y).abs())
        };
        let mut best: Option<(Real, Point2)> = None;
        for ring in 0..self.nx.max(self.ny) {
            let (i0, i1) = (ci.saturating_sub(ring), (ci + ring).min(self.nx - 1));
            let (j0, j1) = (cj.saturating_sub(ring), (cj + ring).min(self.ny - 1));
            for j in j0..=j1 {
                let whole_row = j.abs_diff(cj) == ring;
                // Off the ring's top and bottom rows, only its two ends are on it.
                let (step, last) = if whole_row || i1 == i0 {
                    (1, i1)
                } else {
                    (i1 - i0, i1)
                };
                let mut i = i0;
                loop {
                    let on_ring = whole_row || i.abs_diff(ci) == ring;
                    if on_ring && self.inside[j * self.nx + i] {
                        let c = centre(i, j);
                        let d = (c - p).norm_squared();
                        if best.is_none_or(|(b, _)| d < b) {
                            best = Some((d, c));
                        }
                    }
                    if i >= last {
                        break;
                    }
                    i += step;
                }
            }
            // A cell of a later ring is at least `ring + 1` cells from p's nearest cell,
            // so at least `(ring + 1)·cell − off` from p: stop once the best found is
            // nearer than that.
            if let Some((d, c)) = best {
                let reach = (ring as Real * self.cell).max((ring + 1) as Real * self.cell - off);
                if d.sqrt() <= reach {
                    return Some(c);
                }
            }
        }
        best.map(|(_, c)| c)
    }

    /// The cells inside either mask, on one grid over both: `None` when their cells
    /// differ in size or their grids are not aligned (corners a whole number of cells
    /// apart, within a thousandth of a cell), or the union would exceed
    /// [`MAX_MASK_CELLS`]. Two parts of one segmented room share its grid.
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_core::{CellMask, Point2};
    /// let left = CellMask::new(Point2::new(0.0, 0.0), 1.0, 1, 2, vec![true, true]).unwrap();
    /// let right = CellMask::new(Point2::new(1.0, 1.0), 1.0, 1, 1, vec![true]).unwrap();
    /// let both = left.union(&right).unwrap();
    /// assert_eq!(both.inside_count(), 3);
    /// assert!(both.contains(Point2::new(1.5, 1.5)) && !both.contains(Point2::new(1.5, 0.5)));
    /// ```
    #[must_use]
    pub fn union(&self, other: &Self) -> Option<Self> {
        const ALIGNED: Real = 1e-3;
        if (self.cell - other.cell).abs() > ALIGNED * self.cell {
            return None;
        }
        let offset = |a: Real, b: Real| {
            let cells = (b - a) / self.cell;
            let whole = cells.round();
            ((cells - whole).abs() <= ALIGNED).then_some(whole)
        };
        let (dx, dy) = (
            offset(self.min.x, other.min.x)?,
            offset(self.min.y, other.min.y)?,
        );
        // Cell offsets of `other` in `self`'s grid, and the union's span in it (all
        // within ±2²⁷ cells, else the union is too big anyway).
        let limit = (2 * MAX_MASK_CELLS) as Real;
        if dx.abs() > limit || dy.abs() > limit {
            return None;
        }
        let size = |n: usize| i64::try_from(n).ok();
        // whole numbers within ±2²⁷: exact as i64
        let (ox, oy) = (dx as i64, dy as i64);
        let (i0, j0) = (ox.min(0), oy.min(0));
        let i1 = size(self.nx)?.max(ox + size(other.nx)?);
        let j1 = size(self.ny)?.max(oy + size(other.ny)?);
        let (nx, ny) = (
            usize::try_from(i1 - i0).ok()?,
            usize::try_from(j1 - j0).ok()?,
        );
        if nx.checked_mul(ny)? > MAX_MASK_CELLS {
            return None;
        }
        let mut inside = vec![false; nx * ny];
        let mut mark = |mask: &Self, di: i64, dj: i64| -> Option<()> {
            let (di, dj) = (usize::try_from(di).ok()?, usize::try_from(dj).ok()?);
            for j in 0..mask.ny {
                for i in 0..mask.nx {
                    if mask.inside[j * mask.nx + i] {
                        inside[(j + dj) * nx + i + di] = true;
                    }
                }
            }
            Some(())
        };
        mark(self, -i0, -j0)?;
        mark(other, ox - i0, oy - j0)?;
        let min = Point2::new(
            self.min.x + i0 as Real * self.cell,
            self.min.y + j0 as Real * self.cell,
        );
        Self::new(min, self.cell, nx, ny, inside).ok()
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

    /// The nearest inside cell's centre by looking at every cell: the nearest first in
    /// row order on ties.
    fn nearest_by_every_cell(mask: &CellMask, p: Point2) -> Option<Point2> {
        let (nx, ny) = mask.size();
        let b = mask.bounds();
        let mut best: Option<(Real, Point2)> = None;
        for j in 0..ny {
            for i in 0..nx {
                if mask.cell_inside(i, j) {
                    let c = Point2::new(
                        b.min.x + (i as Real + 0.5) * mask.cell(),
                        b.min.y + (j as Real + 0.5) * mask.cell(),
                    );
                    let d = (c - p).norm_squared();
                    if best.is_none_or(|(e, _)| d < e) {
                        best = Some((d, c));
                    }
                }
            }
        }
        best.map(|(_, c)| c)
    }

    #[test]
    fn nearest_inside_is_the_nearest_cell_on_and_off_the_grid() {
        // A ring-shaped room of 0.1 m cells with a gap: 30 × 20 cells.
        let (nx, ny) = (30, 20);
        let inside = (0..nx * ny)
            .map(|k| {
                let (i, j) = (
                    i32::try_from(k % nx).unwrap_or(i32::MAX),
                    i32::try_from(k / nx).unwrap_or(i32::MAX),
                );
                let r2 = (i - 15).pow(2) + (j - 10).pow(2);
                (25..=81).contains(&r2) && !(i > 20 && j == 10)
            })
            .collect();
        let mask = CellMask::new(Point2::new(-1.0, 2.0), 0.1, nx, ny, inside).unwrap();
        let mut checked = 0;
        for a in -40..=70 {
            for b in -30..=60 {
                let p = Point2::new(-1.0 + 0.037 * Real::from(a), 2.0 + 0.041 * Real::from(b));
                let (fast, slow) = (mask.nearest_inside(p), nearest_by_every_cell(&mask, p));
                let (fast, slow) = (fast.unwrap(), slow.unwrap());
                // the same distance (a tie may pick another cell at it)
                assert!(
                    ((fast - p).norm() - (slow - p).norm()).abs() < 1e-12,
                    "{p:?}: {fast:?} against {slow:?}"
                );
                checked += 1;
            }
        }
        assert_eq!(checked, 111 * 91);
        // far off the grid, too
        let far = Point2::new(250.0, -80.0);
        assert_eq!(mask.nearest_inside(far), nearest_by_every_cell(&mask, far));
    }

    #[test]
    fn union_needs_one_grid() {
        let a = CellMask::new(Point2::new(0.0, 0.0), 0.5, 2, 2, vec![true; 4]).unwrap();
        let b = CellMask::new(Point2::new(-1.5, 2.0), 0.5, 1, 3, vec![true, false, true]).unwrap();
        let both = a.union(&b).unwrap();
        assert_eq!(both.inside_count(), 6);
        assert_eq!(both.bounds().min, Point2::new(-1.5, 0.0));
        assert!(both.contains(Point2::new(-1.2, 2.2)) && !both.contains(Point2::new(-1.2, 2.7)));
        assert!(both.contains(Point2::new(0.9, 0.9)));
        // off by a quarter cell, or another cell size: no union
        let shifted = CellMask::new(Point2::new(0.125, 0.0), 0.5, 1, 1, vec![true]).unwrap();
        assert!(a.union(&shifted).is_none());
        let finer = CellMask::new(Point2::new(0.0, 0.0), 0.25, 1, 1, vec![true]).unwrap();
        assert!(a.union(&finer).is_none());
    }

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
