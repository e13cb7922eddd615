//! The executor's own estimate of how much of a region it has covered: a coarse grid of
//! cells swept by the footprint along its pose estimates, out of the cells the footprint
//! can reach as far as the robot knows (its sensors found obstacles, and the region's
//! boundary is a wall).

use crate::error::{Error, check, positive};
use std::sync::Arc;
use sweep_core::{CellMask, Point2, Real, Rect};

/// The most cells a [`CoverageEstimate`] may have.
pub const MAX_ESTIMATE_CELLS: usize = 4_000_000;

const UNKNOWN: u8 = 0;
const COVERED: u8 = 1;
const OCCUPIED: u8 = 2;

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
#[derive(Debug, Clone, PartialEq)]
pub struct CoverageEstimate {
    region: Rect,
    /// The sector's own cells in `region`, when not all of it.
    cells_inside: Option<Arc<CellMask>>,
    /// Cells whose centres lie outside `cells_inside` (empty without it): never counted.
    outside: Vec<bool>,
    cell: Real,
    radius: Real,
    nx: usize,
    ny: usize,
    cells: Vec<u8>,
    covered: usize,
    occupied: usize,
    /// How many occupied cells are within one radius of each cell's centre.
    near_obstacle: Vec<u16>,
    /// Whether a cell's centre is within one radius of the region's boundary.
    near_boundary: Vec<bool>,
    /// Cell offsets within one radius.
    stencil: Vec<(i32, i32)>,
    reached: Vec<bool>,
    coverable: Vec<bool>,
    queue: Vec<u32>,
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
            outside: Vec::new(),
            cell,
            radius,
            nx,
            ny,
            cells: vec![UNKNOWN; nx * ny],
            covered: 0,
            occupied: 0,
            near_obstacle: vec![0; nx * ny],
            near_boundary: vec![false; nx * ny],
            stencil,
            reached: vec![false; nx * ny],
            coverable: vec![false; nx * ny],
            queue: Vec::with_capacity(nx * ny),
        };
        for j in 0..ny {
            for i in 0..nx {
                let c = e.centre(i, j);
                let d = (c.x - region.min.x)
                    .min(region.max.x - c.x)
                    .min(c.y - region.min.y)
                    .min(region.max.y - c.y);
                e.near_boundary[j * nx + i] = d < radius * (1.0 - 1e-9);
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
        e.outside = (0..e.cells.len())
            .map(|k| !inside.contains(e.centre(k % e.nx, k / e.nx)))
            .collect();
        let mut near = std::mem::take(&mut e.near_boundary);
        for k in 0..e.cells.len() {
            if e.outside[k] {
                e.around(k, |n| near[n] = true);
            }
        }
        e.near_boundary = near;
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
        self.cells.len()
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
        Point2::new(
            self.region.min.x + (i as Real + 0.5) * self.cell,
            self.region.min.y + (j as Real + 0.5) * self.cell,
        )
    }

    fn index_of(&self, p: Point2) -> Option<usize> {
        if !self.region.contains(&p) {
            return None;
        }
        let i = (((p.x - self.region.min.x) / self.cell) as usize).min(self.nx - 1);
        let j = (((p.y - self.region.min.y) / self.cell) as usize).min(self.ny - 1);
        Some(j * self.nx + i)
    }

    /// The cells within one radius of cell `k`, through `f`.
    fn around(&self, k: usize, mut f: impl FnMut(usize)) {
        let (i, j) = (k % self.nx, k / self.nx);
        for &(di, dj) in &self.stencil {
            let (Some(a), Some(b)) = (
                i.checked_add_signed(di as isize),
                j.checked_add_signed(dj as isize),
            ) else {
                continue;
            };
            if a < self.nx && b < self.ny {
                f(b * self.nx + a);
            }
        }
    }

    fn inflate(&mut self, k: usize, add: bool) {
        let mut near = std::mem::take(&mut self.near_obstacle);
        self.around(k, |n| {
            near[n] = if add {
                near[n].saturating_add(1)
            } else {
                near[n].saturating_sub(1)
            };
        });
        self.near_obstacle = near;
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
        let i1 = (to_i(hi.x) + 1.0).clamp(-1.0, self.nx as Real - 1.0);
        let j1 = (to_j(hi.y) + 1.0).clamp(-1.0, self.ny as Real - 1.0);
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
                    let k = j * self.nx + i;
                    if self.cells[k] == OCCUPIED {
                        self.occupied -= 1;
                        self.inflate(k, false);
                    }
                    if self.cells[k] != COVERED {
                        self.cells[k] = COVERED;
                        self.covered += 1;
                    }
                }
            }
        }
    }

    /// Marks the cell holding `p` as occupied, unless it was swept; points outside the
    /// region are ignored.
    pub fn mark_occupied(&mut self, p: Point2) {
        if let Some(k) = self.index_of(p) {
            if self.cells[k] == UNKNOWN {
                self.cells[k] = OCCUPIED;
                self.occupied += 1;
                self.inflate(k, true);
            }
        }
    }

    /// The cell nearest `start` (breadth first over all cells) for which `accept` holds.
    fn nearest(&mut self, start: usize, accept: impl Fn(&Self, usize) -> bool) -> Option<usize> {
        if accept(self, start) {
            return Some(start);
        }
        self.reached.fill(false);
        self.queue.clear();
        self.reached[start] = true;
        self.queue.push(start as u32);
        let mut head = 0;
        while head < self.queue.len() {
            let k = self.queue[head] as usize;
            head += 1;
            let (i, j) = (k % self.nx, k / self.nx);
            let candidates = [
                (i > 0).then(|| k - 1),
                (i + 1 < self.nx).then(|| k + 1),
                (j > 0).then(|| k - self.nx),
                (j + 1 < self.ny).then(|| k + self.nx),
            ];
            for n in candidates.into_iter().flatten() {
                if !self.reached[n] {
                    if accept(self, n) {
                        return Some(n);
                    }
                    self.reached[n] = true;
                    self.queue.push(n as u32);
                }
            }
        }
        None
    }

    /// The fraction of all cells swept (what can be covered ignored).
    #[must_use]
    pub fn swept_fraction(&self) -> Real {
        self.covered as Real / self.cells.len() as Real
    }

    /// The robot's estimate of its coverage: swept cells out of the cells its footprint
    /// can reach from `from` (see the type's documentation), swept ones included. Falls
    /// back to [`CoverageEstimate::swept_fraction`] when `from` is outside the region.
    ///
    /// # Complexity
    ///
    /// O(cells × cells within one radius); no allocation.
    pub fn coverage(&mut self, from: Point2) -> Real {
        let Some(start) = self.index_of(from) else {
            return self.swept_fraction();
        };
        let free = |s: &Self, k: usize| s.near_obstacle[k] == 0 && !s.near_boundary[k];
        // The robot's centre may stand where the estimate thinks it cannot (a noisy
        // pose against a wall): the flood starts from the nearest cell where it can.
        // (In a region where it can stand nowhere, the flood is just its own cell.)
        let seed = self.nearest(start, free).unwrap_or(start);
        self.reached.fill(false);
        self.queue.clear();
        self.reached[seed] = true;
        self.queue.push(seed as u32);
        // Every free cell the footprint has swept was reached by the robot's centre's
        // neighbourhood too: the flood starts from all of them, so a pocket the robot
        // is stuck in (its mouth sealed by marks) does not hide the rest of the room.
        for k in 0..self.cells.len() {
            if self.cells[k] == COVERED && !self.reached[k] && free(self, k) {
                self.reached[k] = true;
                self.queue.push(k as u32);
            }
        }
        let mut head = 0;
        while head < self.queue.len() {
            let k = self.queue[head] as usize;
            head += 1;
            let (i, j) = (k % self.nx, k / self.nx);
            let mut neighbours = [usize::MAX; 4];
            if i > 0 {
                neighbours[0] = k - 1;
            }
            if i + 1 < self.nx {
                neighbours[1] = k + 1;
            }
            if j > 0 {
                neighbours[2] = k - self.nx;
            }
            if j + 1 < self.ny {
                neighbours[3] = k + self.nx;
            }
            for n in neighbours {
                if n != usize::MAX && !self.reached[n] && free(self, n) {
                    self.reached[n] = true;
                    self.queue.push(n as u32);
                }
            }
        }
        let mut coverable = std::mem::take(&mut self.coverable);
        coverable.fill(false);
        for q in 0..self.queue.len() {
            let k = self.queue[q] as usize;
            self.around(k, |n| coverable[n] = true);
        }
        let (mut total, mut swept) = (0usize, 0usize);
        for (k, &c) in coverable.iter().enumerate() {
            if self.outside.get(k) == Some(&true) {
                continue;
            }
            let done = self.cells[k] == COVERED;
            if c || done {
                total += 1;
            }
            if done {
                swept += 1;
            }
        }
        self.coverable = coverable;
        if total == 0 {
            0.0
        } else {
            swept as Real / total as Real
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gap_narrower_than_the_robot_is_left_out() {
        // A 2 × 1 m room, footprint radius 0.1; an obstacle wall at x = 1.5 from y = 0.15
        // up, leaving a 0.15 m slot at the bottom (narrower than the 0.2 m robot).
        let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 1.0)).unwrap();
        let mut e = CoverageEstimate::new(room, 0.05, 0.1).unwrap();
        for k in 0..17 {
            e.mark_occupied(Point2::new(1.51, 0.175 + 0.05 * f64::from(k)));
        }
        // Sweep the left part in rows.
        for k in 0..9 {
            let y = 0.1 + 0.1 * f64::from(k);
            e.sweep(Point2::new(0.1, y), Point2::new(1.35, y));
        }
        let c = e.coverage(Point2::new(0.5, 0.5));
        assert!(c > 0.95, "{c}");
        assert!(e.swept_fraction() < 0.75);
    }

    #[test]
    fn a_pose_against_the_boundary_still_sees_the_whole_room() {
        // A noisy pose estimate puts the centre closer to the wall than the body allows.
        let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 2.0)).unwrap();
        let mut e = CoverageEstimate::new(room, 0.05, 0.17).unwrap();
        e.sweep(Point2::new(1.0, 1.0), Point2::new(1.95, 1.0));
        let c = e.coverage(Point2::new(1.95, 1.0));
        assert!(c < 0.3, "a stripe is not the whole room: {c}");
    }

    #[test]
    fn swept_cells_are_free() {
        let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)).unwrap();
        let mut e = CoverageEstimate::new(room, 0.1, 0.1).unwrap();
        e.mark_occupied(Point2::new(0.55, 0.55));
        assert_eq!(e.occupied_cells(), 1);
        e.sweep(Point2::new(0.5, 0.5), Point2::new(0.6, 0.6));
        assert_eq!(e.occupied_cells(), 0);
        assert!(e.near_obstacle.iter().all(|&n| n == 0));
    }

    #[test]
    fn cells_outside_the_sector_never_count() {
        // A 2 × 1 m box whose sector is an L: the top-right 1 × 0.5 m is another room.
        let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 1.0)).unwrap();
        let inside = (0..200).map(|k| !(k % 20 >= 10 && k / 20 >= 5)).collect();
        let l = CellMask::new(Point2::new(0.0, 0.0), 0.1, 20, 10, inside).unwrap();
        let mut masked = CoverageEstimate::within(room, Arc::new(l), 0.05, 0.1).unwrap();
        let mut whole = CoverageEstimate::new(room, 0.05, 0.1).unwrap();
        // Sweep the L (and, on the way, a stripe of the other room).
        for e in [&mut masked, &mut whole] {
            for k in 0..9 {
                let y = 0.1 + 0.1 * f64::from(k);
                let x1 = if y < 0.45 { 1.9 } else { 0.9 };
                e.sweep(Point2::new(0.1, y), Point2::new(x1, y));
            }
            e.sweep(Point2::new(1.5, 0.7), Point2::new(1.6, 0.7));
        }
        let c = masked.coverage(Point2::new(0.5, 0.5));
        assert!(c > 0.95, "the L is covered: {c}");
        let w = whole.coverage(Point2::new(0.5, 0.5));
        assert!(w < 0.85, "in the whole box the other room is left: {w}");
    }

    #[test]
    fn bad_sizes_are_errors() {
        let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)).unwrap();
        assert!(CoverageEstimate::new(room, 0.0, 0.1).is_err());
        assert!(CoverageEstimate::new(room, f64::NAN, 0.1).is_err());
        assert!(CoverageEstimate::new(room, 1e-5, 0.1).is_err());
    }
}
