//! The executor's own estimate of how much of a region it has covered: a coarse grid of
//! cells swept by the footprint along its pose estimates, out of the cells the footprint
//! can reach as far as the robot knows (its sensors found obstacles, and the region's
//! boundary is a wall).
//!
//! The estimate is kept up to date as the robot goes: a swept cell is counted when it is
//! swept, and the set of cells the robot's centre can reach (with the cells its footprint
//! covers from there) changes only where a sweep or an obstacle mark changed what is
//! free (see `reach.rs`), so asking for the coverage does not flood the region again.

mod reach;
#[cfg(test)]
mod tests;

use crate::error::{Error, check, positive};
use reach::Reach;
use std::sync::Arc;
use sweep_core::{CellMask, Point2, Real, Rect};

/// The most cells a [`CoverageEstimate`] may have.
pub const MAX_ESTIMATE_CELLS: usize = 4_000_000;

const UNKNOWN: u8 = 0;
const COVERED: u8 = 1;
const OCCUPIED: u8 = 2;

/// No neighbour (off the grid).
const NONE: usize = usize::MAX;

/// The cells of an estimate and what the robot knows of them.
#[derive(Debug, Clone)]
struct Grid {
    nx: usize,
    ny: usize,
    cells: Vec<u8>,
    /// Cells whose centres lie outside the sector's own cells (empty when the sector is
    /// its whole rectangle): never counted.
    outside: Vec<bool>,
    /// How many occupied cells are within one radius of each cell's centre.
    near_obstacle: Vec<u16>,
    /// Whether a cell's centre is within one radius of the region's boundary.
    near_boundary: Vec<bool>,
    /// Cell offsets within one radius.
    stencil: Vec<(i32, i32)>,
}

impl Grid {
    fn len(&self) -> usize {
        self.cells.len()
    }

    fn covered(&self, k: usize) -> bool {
        self.cells[k] == COVERED
    }

    /// Whether cell `k` belongs to the sector (counts in the estimate).
    fn inside(&self, k: usize) -> bool {
        self.outside.get(k) != Some(&true)
    }

    /// Whether the robot's centre can stand in cell `k`.
    fn free(&self, k: usize) -> bool {
        self.near_obstacle[k] == 0 && !self.near_boundary[k]
    }

    /// The cell at `(di, dj)` from cell `k`, if on the grid.
    fn offset(&self, k: usize, (di, dj): (i32, i32)) -> Option<usize> {
        let (i, j) = (k % self.nx, k / self.nx);
        let a = i.checked_add_signed(di as isize)?;
        let b = j.checked_add_signed(dj as isize)?;
        (a < self.nx && b < self.ny).then(|| b * self.nx + a)
    }

    /// The cells within one radius of cell `k`, through `f`.
    fn around(&self, k: usize, mut f: impl FnMut(usize)) {
        for &d in &self.stencil {
            if let Some(n) = self.offset(k, d) {
                f(n);
            }
        }
    }

    /// The four neighbours of cell `k` (left, right, below, above), [`NONE`] off the grid.
    fn neighbours(&self, k: usize) -> [usize; 4] {
        let (i, j) = (k % self.nx, k / self.nx);
        let mut n = [NONE; 4];
        if i > 0 {
            n[0] = k - 1;
        }
        if i + 1 < self.nx {
            n[1] = k + 1;
        }
        if j > 0 {
            n[2] = k - self.nx;
        }
        if j + 1 < self.ny {
            n[3] = k + self.nx;
        }
        n
    }
}

/// Coverage of one region as the robot knows it.
///
/// Cells are swept when the footprint (a disc of the body's radius) covers their
/// centre. Cells where the sensors saw an obstacle, or the body bumped, are occupied;
/// a swept cell is free whatever was marked. What can be covered: the robot's centre
/// can stand in a cell with no occupied cell and no region boundary within one radius;
/// those reachable from the robot (4-connected flood fill) are grown by one radius, the
/// footprint. So a gap narrower than the robot (furniture 0.3 m from a wall, for a
/// 0.34 m robot) seals itself once both sides are seen, and so does the inside of a
/// piece of furniture once marks along its sides are closer than the robot's diameter.
/// The estimate is swept cells out of coverable (or swept) cells.
///
/// # Examples
///
/// ```
/// use sweep_behaviour::CoverageEstimate;
/// use sweep_core::{Point2, Rect};
/// let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 0.2)).unwrap();
/// let mut e = CoverageEstimate::new(room, 0.05, 0.1).unwrap();
/// e.sweep(Point2::new(0.1, 0.1), Point2::new(0.9, 0.1));
/// assert_eq!(e.coverage(Point2::new(0.5, 0.1)), 1.0);
/// ```
#[derive(Debug, Clone)]
pub struct CoverageEstimate {
    region: Rect,
    /// The sector's own cells in `region`, when not all of it.
    cells_inside: Option<Arc<CellMask>>,
    cell: Real,
    radius: Real,
    grid: Grid,
    covered: usize,
    occupied: usize,
    /// The cells the robot's centre reaches and what its footprint covers from them,
    /// kept up to date.
    reach: Reach,
}

/// Two estimates are equal when they estimate the same region with the same cells and
/// know the same (swept and occupied cells); how far their bookkeeping has caught up
/// does not matter.
impl PartialEq for CoverageEstimate {
    fn eq(&self, other: &Self) -> bool {
        self.region == other.region
            && self.cells_inside == other.cells_inside
            && self.cell == other.cell
            && self.radius == other.radius
            && self.grid.cells == other.grid.cells
    }
}

impl CoverageEstimate {
    /// An empty estimate of `region` with square cells of `cell` meters for a footprint of
    /// `radius` meters.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a non-positive or non-finite size, more cells than
    /// [`MAX_ESTIMATE_CELLS`], or a radius of more than 100 cells.
    pub fn new(region: Rect, cell: Real, radius: Real) -> Result<Self, Error> {
        positive("coverage cell", cell)?;
        positive("footprint radius", radius)?;
        check(
            "footprint radius in cells",
            radius / cell,
            radius / cell <= 100.0,
            "at most 100: use larger cells",
        )?;
        let region = Rect::new(region.min, region.max)?;
        let nx = (region.width() / cell).ceil().max(1.0);
        let ny = (region.height() / cell).ceil().max(1.0);
        let n = nx * ny;
        check(
            "coverage cell count",
            n,
            n <= MAX_ESTIMATE_CELLS as Real,
            "too many cells: use larger ones",
        )?;
        let (nx, ny) = (nx as usize, ny as usize);
        let reach = (radius / cell).floor() as i32;
        let mut stencil = Vec::new();
        for dj in -reach..=reach {
            for di in -reach..=reach {
                let d = Real::from(di).hypot(Real::from(dj)) * cell;
                if d <= radius {
                    stencil.push((di, dj));
                }
            }
        }
        let mut e = Self {
            region,
            cells_inside: None,
            cell,
            radius,
            grid: Grid {
                nx,
                ny,
                cells: vec![UNKNOWN; nx * ny],
                outside: Vec::new(),
                near_obstacle: vec![0; nx * ny],
                near_boundary: vec![false; nx * ny],
                stencil,
            },
            covered: 0,
            occupied: 0,
            reach: Reach::new(nx * ny),
        };
        for j in 0..ny {
            for i in 0..nx {
                let c = e.centre(i, j);
                let d = (c.x - region.min.x)
                    .min(region.max.x - c.x)
                    .min(c.y - region.min.y)
                    .min(region.max.y - c.y);
                e.grid.near_boundary[j * nx + i] = d < radius * (1.0 - 1e-9);
            }
        }
        Ok(e)
    }

    /// An empty estimate of the cells of `region` that `inside` holds (a sector that is
    /// not its whole rectangle): the edge of `inside` is a boundary like the region's, and
    /// cells outside it never count.
    ///
    /// # Errors
    ///
    /// As [`CoverageEstimate::new`].
    ///
    /// # Examples
    ///
    /// ```
    /// use std::sync::Arc;
    /// use sweep_behaviour::CoverageEstimate;
    /// use sweep_core::{CellMask, Point2, Rect};
    /// // The left half of a 2 × 0.2 m strip is the sector.
    /// let strip = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 0.2)).unwrap();
    /// let left = CellMask::new(Point2::new(0.0, 0.0), 0.1, 20, 2, (0..40).map(|k| k % 20 < 10).collect()).unwrap();
    /// let mut e = CoverageEstimate::within(strip, Arc::new(left), 0.05, 0.1).unwrap();
    /// e.sweep(Point2::new(0.1, 0.1), Point2::new(0.9, 0.1));
    /// assert_eq!(e.coverage(Point2::new(0.5, 0.1)), 1.0);
    /// ```
    pub fn within(
        region: Rect,
        inside: Arc<CellMask>,
        cell: Real,
        radius: Real,
    ) -> Result<Self, Error> {
        let mut e = Self::new(region, cell, radius)?;
        let nx = e.grid.nx;
        e.grid.outside = (0..e.grid.len())
            .map(|k| !inside.contains(e.centre(k % nx, k / nx)))
            .collect();
        let mut near = std::mem::take(&mut e.grid.near_boundary);
        for k in 0..e.grid.len() {
            if e.grid.outside[k] {
                e.grid.around(k, |n| near[n] = true);
            }
        }
        e.grid.near_boundary = near;
        e.cells_inside = Some(inside);
        Ok(e)
    }

    /// The region.
    #[must_use]
    pub fn region(&self) -> &Rect {
        &self.region
    }

    /// The sector's own cells in the region, when not all of it.
    #[must_use]
    pub fn cells_inside(&self) -> Option<&Arc<CellMask>> {
        self.cells_inside.as_ref()
    }

    /// The number of cells.
    #[must_use]
    pub fn cell_count(&self) -> usize {
        self.grid.len()
    }

    /// The number of cells swept so far.
    #[must_use]
    pub fn covered_cells(&self) -> usize {
        self.covered
    }

    /// The number of cells found occupied (and not swept since).
    #[must_use]
    pub fn occupied_cells(&self) -> usize {
        self.occupied
    }

    fn centre(&self, i: usize, j: usize) -> Point2 {
        sweep_core::cell_centre(self.region.min, self.cell, i, j)
    }

    fn index_of(&self, p: Point2) -> Option<usize> {
        if !self.region.contains(&p) {
            return None;
        }
        let i = (((p.x - self.region.min.x) / self.cell) as usize).min(self.grid.nx - 1);
        let j = (((p.y - self.region.min.y) / self.cell) as usize).min(self.grid.ny - 1);
        Some(j * self.grid.nx + i)
    }

    /// Adds (or removes) the occupied cell `k` to the obstacle counts around it, and
    /// tells the reachable set which cells left or joined the free ones.
    fn inflate(&mut self, k: usize, add: bool) {
        for s in 0..self.grid.stencil.len() {
            let Some(n) = self.grid.offset(k, self.grid.stencil[s]) else {
                continue;
            };
            let before = self.grid.near_obstacle[n];
            let after = if add {
                before.saturating_add(1)
            } else {
                before.saturating_sub(1)
            };
            self.grid.near_obstacle[n] = after;
            if before == 0 && after != 0 {
                self.reach.blocked(n);
            } else if before != 0 && after == 0 {
                self.reach.freed(n);
            }
        }
    }

    /// Marks the cells whose centres the footprint covers as it moves straight from `a`
    /// to `b` (a swept cell is free, even if it was marked occupied). Non-finite points
    /// are ignored.
    ///
    /// # Complexity
    ///
    /// O(cells in the segment's bounding box grown by the radius).
    pub fn sweep(&mut self, a: Point2, b: Point2) {
        if !(a.x.is_finite() && a.y.is_finite() && b.x.is_finite() && b.y.is_finite()) {
            return;
        }
        let r = self.radius;
        let lo = Point2::new(a.x.min(b.x) - r, a.y.min(b.y) - r);
        let hi = Point2::new(a.x.max(b.x) + r, a.y.max(b.y) + r);
        let to_i = |x: Real| ((x - self.region.min.x) / self.cell - 0.5).floor();
        let to_j = |y: Real| ((y - self.region.min.y) / self.cell - 0.5).floor();
        let i0 = to_i(lo.x).max(0.0) as usize;
        let j0 = to_j(lo.y).max(0.0) as usize;
        let i1 = (to_i(hi.x) + 1.0).clamp(-1.0, self.grid.nx as Real - 1.0);
        let j1 = (to_j(hi.y) + 1.0).clamp(-1.0, self.grid.ny as Real - 1.0);
        if i1 < 0.0 || j1 < 0.0 {
            return;
        }
        let (i1, j1) = (i1 as usize, j1 as usize);
        let ab = b - a;
        let len2 = ab.norm_squared();
        for j in j0..=j1 {
            for i in i0..=i1 {
                let c = self.centre(i, j);
                let t = if len2 > 0.0 {
                    ((c - a).dot(&ab) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                if (a + ab * t - c).norm_squared() <= r * r {
                    let k = j * self.grid.nx + i;
                    if self.grid.cells[k] == OCCUPIED {
                        self.occupied -= 1;
                        self.inflate(k, false);
                    }
                    if self.grid.cells[k] != COVERED {
                        self.grid.cells[k] = COVERED;
                        self.covered += 1;
                        self.reach.swept(&self.grid, k);
                    }
                }
            }
        }
    }

    /// Marks the cell holding `p` as occupied, unless it was swept; points outside the
    /// region are ignored.
    pub fn mark_occupied(&mut self, p: Point2) {
        if let Some(k) = self.index_of(p) {
            if self.grid.cells[k] == UNKNOWN {
                self.grid.cells[k] = OCCUPIED;
                self.occupied += 1;
                self.inflate(k, true);
            }
        }
    }

    /// The fraction of all cells swept (what can be covered ignored).
    #[must_use]
    pub fn swept_fraction(&self) -> Real {
        self.covered as Real / self.grid.len() as Real
    }

    /// The robot's estimate of its coverage: swept cells out of the cells its footprint
    /// can reach from `from` (see the type's documentation), swept ones included. Falls
    /// back to [`CoverageEstimate::swept_fraction`] when `from` is outside the region.
    ///
    /// The robot's centre may stand where the estimate thinks it cannot (a noisy pose
    /// against a wall): the flood starts from the nearest cell where it can (in a region
    /// where it can stand nowhere, it is just its own cell). Every free cell the
    /// footprint has swept was reached by the robot's centre's neighbourhood too: the
    /// flood starts from all of them, so a pocket the robot is stuck in (its mouth sealed
    /// by marks) does not hide the rest of the room.
    ///
    /// # Complexity
    ///
    /// The reachable cells are kept from the last call: O(cells swept, marked or freed
    /// since then × cells within one radius), plus what a seal cuts off; the whole region
    /// only when `from` is in a part of it nothing swept reaches yet. No allocation
    /// beyond the bookkeeping's own growth.
    pub fn coverage(&mut self, from: Point2) -> Real {
        let Some(start) = self.index_of(from) else {
            return self.swept_fraction();
        };
        self.reach.coverage(&self.grid, start)
    }
}
