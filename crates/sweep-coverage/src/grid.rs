//! The coverage measure: the area swept by the cleaning footprint on a fine grid.

use crate::error::{Error, check, positive};
use serde::{Deserialize, Serialize};
use sweep_core::{Point2, Real, Rect};

/// The most footprints [`CoverageGrid::sweep_by`] tells apart (robot indices below it).
pub const MAX_SWEEPERS: usize = NOBODY as usize;

/// The sweeper of a cell no sweeper below [`MAX_SWEEPERS`] was the last to sweep.
const NOBODY: u16 = u16::MAX;

/// The largest grid [`CoverageGrid::new`] builds (cells).
pub const MAX_CELLS: usize = 200_000_000;

/// A fine grid over a rectangle that records which cells the cleaning footprint has
/// swept, and how far the footprint has travelled.
///
/// A cell counts as swept when its centre comes within half the cleaning width of the
/// footprint's centre line; free cells are those whose centre is not inside an obstacle.
///
/// # Examples
///
/// ```
/// use sweep_core::{Point2, Rect};
/// use sweep_coverage::CoverageGrid;
///
/// let arena = Rect::new(Point2::new(0.0, 0.0), Point2::new(0.4, 0.5)).unwrap();
/// let mut grid = CoverageGrid::new(arena, 0.005, 0.07, |_| true).unwrap();
/// // Sweep 0.2 m straight: 0.07 × 0.2 m plus the two half-discs at the ends.
/// grid.sweep(Point2::new(0.1, 0.2), Point2::new(0.3, 0.2));
/// let expected = 0.07 * 0.2 + std::f64::consts::PI * 0.035 * 0.035;
/// assert!((grid.covered_area() - expected).abs() < 0.05 * expected);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoverageGrid {
    bounds: Rect,
    cell: Real,
    columns: usize,
    rows: usize,
    width: Real,
    free: free::FreeBits,
    swept: Vec<u32>,
    /// The sweeper of the last call that swept each cell ([`NOBODY`] for none or one
    /// past [`MAX_SWEEPERS`]); empty, and unwritten, while `lone`.
    #[serde(default)]
    swept_by: Vec<u16>,
    /// Whether only sweeper 0 has swept so far: then a cell its last call also swept
    /// needs no change at all, so those cells are skipped (and `swept_by` is not
    /// needed). The first other sweeper records sweeper 0's last call in `swept_by` and
    /// ends it. (A grid read without the field is not lone.)
    #[serde(default)]
    lone: bool,
    /// Each sweeper's last call: (row, first column, last column) of each row it swept,
    /// rows ascending (by sweeper index, below [`MAX_SWEEPERS`]).
    #[serde(default)]
    last_spans: Vec<Vec<(usize, usize, usize)>>,
    /// Whether another sweeper may have swept a cell of each sweeper's last call since
    /// (by sweeper index; a sweeper missing is taken as disturbed); a cell it swept
    /// before its last call does not disturb it. While a sweeper is
    /// not, every free cell of its last call still names it in `swept_by`, so its next
    /// call skips them as a lone sweeper does.
    #[serde(default)]
    disturbed: Vec<bool>,
    /// Scratch for the spans of the call under way (empty between calls).
    #[serde(skip)]
    spans: Vec<(usize, usize, usize)>,
    /// The last call's `to` cap, row by row, for the next call starting there.
    #[serde(skip)]
    caps: spans::CapCache,
    /// The thresholds of the column bounds (none for a grid read back: then every bound
    /// is computed).
    #[serde(skip)]
    edges: edges::ColumnEdges,
    covered_cells: usize,
    free_cells: usize,
    path_length: Real,
}

/// Figures of one run, as the paper's Table 2 reports them and more.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoverageMetrics {
    /// Free area swept (in square meters).
    pub covered_area: Real,
    /// Free area of the grid (in square meters).
    pub free_area: Real,
    /// covered / free.
    pub coverage: Real,
    /// Redundancy ρ = width × path length / covered area (1 = no overlap).
    pub redundancy: Real,
    /// Efficiency η = covered / min(free area, width × speed × time): the share of the
    /// physical limit reached.
    pub efficiency: Real,
    /// Distance the footprint travelled (in meters).
    pub path_length: Real,
}

impl CoverageGrid {
    /// A grid of `cell`-meter cells over `bounds` for a footprint `width` meters wide;
    /// `is_free(p)` says whether the cell centred at `p` is floor (not furniture).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a non-positive or non-finite cell or width,
    /// [`Error::TooManyCells`] past [`MAX_CELLS`].
    pub fn new(
        bounds: Rect,
        cell: Real,
        width: Real,
        is_free: impl Fn(Point2) -> bool,
    ) -> Result<Self, Error> {
        positive("cell size", cell)?;
        positive("cleaning width", width)?;
        for v in [bounds.min.x, bounds.min.y, bounds.max.x, bounds.max.y] {
            check("grid bounds", v, true, "must be finite")?;
        }
        let columns_f = (bounds.width() / cell).ceil();
        let rows_f = (bounds.height() / cell).ceil();
        let cells = columns_f * rows_f;
        if !(cells.is_finite() && cells <= MAX_CELLS as f64) {
            return Err(Error::TooManyCells {
                cells: if cells.is_finite() {
                    cells as u128
                } else {
                    u128::MAX
                },
                limit: MAX_CELLS,
            });
        }
        let (columns, rows) = (columns_f as usize, rows_f as usize);
        let free = free::FreeBits::from_fn(columns * rows, |i| {
            let p = sweep_core::cell_centre(bounds.min, cell, i % columns, i / columns);
            bounds.contains(&p) && is_free(p)
        });
        let free_cells = free.count();
        Ok(Self {
            bounds,
            cell,
            columns,
            rows,
            width,
            free,
            swept: vec![0; columns * rows],
            swept_by: Vec::new(),
            lone: true,
            last_spans: Vec::new(),
            disturbed: Vec::new(),
            spans: Vec::new(),
            caps: spans::CapCache::default(),
            edges: edges::ColumnEdges::new(bounds.min.x, cell, columns),
            covered_cells: 0,
            free_cells,
            path_length: 0.0,
        })
    }

    /// The cleaning width (in meters).
    #[must_use]
    pub fn width(&self) -> Real {
        self.width
    }

    /// The cell size (in meters).
    #[must_use]
    pub fn cell(&self) -> Real {
        self.cell
    }

    /// Records the footprint moving straight from `from` to `to`: every free cell whose
    /// centre lies within half the width of the segment is swept. A cell that the
    /// previous call also swept is not counted as a new pass (see [`CoverageGrid::passes`]).
    ///
    /// # Complexity
    ///
    /// O(rows of the segment's bounding box + cells swept): each row's span of the
    /// footprint is solved in closed form; no allocation.
    pub fn sweep(&mut self, from: Point2, to: Point2) {
        self.sweep_by(0, from, to);
    }

    /// As [`CoverageGrid::sweep`], for one of several footprints sweeping the same grid
    /// (the robots of a team, by index): a cell that *this* sweeper's previous call also
    /// swept is not a new pass, unless another sweeper swept it in between. Sweepers
    /// past [`MAX_SWEEPERS`] count every call as a new pass.
    ///
    /// # Complexity
    ///
    /// As [`CoverageGrid::sweep`]; a sweeper's first call allocates its record of the
    /// rows it swept. While only sweeper 0 sweeps, or no other sweeper swept a cell of
    /// this sweeper's previous call since, the cells that call also swept are skipped:
    /// O(rows + new cells).
    pub fn sweep_by(&mut self, sweeper: usize, from: Point2, to: Point2) {
        if !(from.x.is_finite() && from.y.is_finite() && to.x.is_finite() && to.y.is_finite()) {
            return;
        }
        if self.lone && sweeper != 0 {
            self.end_lone();
        }
        self.path_length += sweep_core::nalgebra::distance(&from, &to);
        let mut spans = std::mem::take(&mut self.spans);
        spans.clear();
        let last = if sweeper < MAX_SWEEPERS {
            if sweeper >= self.last_spans.len() {
                self.last_spans.resize_with(sweeper + 1, Vec::new);
            }
            if sweeper >= self.disturbed.len() {
                self.disturbed.resize(sweeper + 1, true);
            }
            std::mem::take(&mut self.last_spans[sweeper])
        } else {
            Vec::new()
        };
        if self.lone {
            // each row swept as its span is found (sweeper 0: the others ended `lone`)
            let mut k = 0;
            self.each_row_span(from, to, |grid, r, c0, c1| {
                spans.push((r, c0, c1));
                grid.sweep_lone_row(r, c0, c1, &last, &mut k);
            });
        } else {
            self.row_spans(from, to, &mut spans);
            // (below MAX_SWEEPERS, so it fits)
            let id = if sweeper < MAX_SWEEPERS {
                sweeper as u16
            } else {
                NOBODY
            };
            self.sweep_shared(id, &spans, &last);
        }
        // the call's spans become the sweeper's last, the last ones the scratch
        let mut scratch = if sweeper < MAX_SWEEPERS {
            self.last_spans[sweeper] = spans;
            last
        } else {
            spans
        };
        scratch.clear();
        self.spans = scratch;
    }

    /// Sweeps the span `c0..=c1` of row `r` while only sweeper 0 sweeps: a free cell is
    /// a new pass unless the last call swept it too (it lies in that call's span of its
    /// row, found in `last` from `*k` on, the rows coming in ascending order), and only
    /// new passes change a cell, so the cells both calls swept are skipped.
    #[inline]
    fn sweep_lone_row(
        &mut self,
        r: usize,
        c0: usize,
        c1: usize,
        last: &[(usize, usize, usize)],
        k: &mut usize,
    ) {
        // (plain loops and an index into `last`: the iterator adapters cost more than
        // the few new cells of a step)
        while *k < last.len() && last[*k].0 < r {
            *k += 1;
        }
        let row = r * self.columns;
        // [c0, c1] minus the last call's span of this row: the part before it and the
        // part after it
        match last.get(*k) {
            Some(&(last_row, p0, p1)) if last_row == r => {
                if p0 <= c0 && c1 <= p1 {
                    return; // (mostly: a step is short) nothing new
                }
                // (c0..p0 is empty for p0 = 0)
                self.pass_lone(row + c0, row + p0.min(c1 + 1));
                self.pass_lone(row + c0.max(p1 + 1), row + c1 + 1);
            }
            _ => self.pass_lone(row + c0, row + c1 + 1),
        }
    }

    /// A new pass of the lone sweeper over the cells `start..end` (free ones only).
    #[inline]
    fn pass_lone(&mut self, start: usize, end: usize) {
        for i in start..end {
            if self.free.get(i) {
                if self.swept[i] == 0 {
                    self.covered_cells += 1;
                }
                self.swept[i] = self.swept[i].saturating_add(1);
            }
        }
    }

    /// Sweeps `spans` by sweeper `id` when several sweep: a free cell is a new pass
    /// unless this sweeper's last call (`last`) swept it and no other call since
    /// (it was the last to sweep it). When no other sweeper swept a cell of the last
    /// call since, those cells are skipped without reading them (nothing changes
    /// there); at building scale their loads are what the sweep waits for.
    fn sweep_shared(
        &mut self,
        id: u16,
        spans: &[(usize, usize, usize)],
        last: &[(usize, usize, usize)],
    ) {
        let undisturbed = id != NOBODY && self.disturbed.get(usize::from(id)) == Some(&false);
        let mut last = last.iter().peekable();
        for &(r, c0, c1) in spans {
            while last.next_if(|s| s.0 < r).is_some() {}
            // the columns of this row the last call swept (none: an empty range)
            let (p0, p1) = match last.peek() {
                Some(&&(last_row, p0, p1)) if last_row == r && id != NOBODY => (p0, p1),
                _ => (1, 0),
            };
            let row = r * self.columns;
            if undisturbed {
                // [c0, c1] minus [p0, p1]: the part before it and the part after it
                let (before, after) = if p0 <= p1 {
                    (c0..p0.min(c1 + 1), c0.max(p1 + 1)..c1 + 1)
                } else {
                    (c0..c1 + 1, 0..0)
                };
                for c in before.chain(after) {
                    self.pass(id, r, c, row + c);
                }
            } else {
                for c in c0..=c1 {
                    let i = row + c;
                    // (`swept_by` names a sweeper only on free cells it swept)
                    if !(c >= p0 && c <= p1 && self.swept_by[i] == id) {
                        self.pass(id, r, c, i);
                    }
                }
            }
        }
        if let Some(d) = self.disturbed.get_mut(usize::from(id)) {
            *d = false;
        }
    }

    /// A new pass of sweeper `id` over cell `i` (row `r`, column `c`): the sweeper it
    /// takes the cell from is disturbed if the cell lies in that sweeper's last call.
    /// (A cell it swept before that call does not matter to its next call's skip, and
    /// at building scale most cells a robot sweeps were swept by another long ago:
    /// disturbing for those sent nearly every sweeper down the reading path.)
    #[inline]
    fn pass(&mut self, id: u16, r: usize, c: usize, i: usize) {
        if !self.free.get(i) {
            return;
        }
        if self.swept[i] == 0 {
            self.covered_cells += 1;
        }
        self.swept[i] = self.swept[i].saturating_add(1);
        let before = self.swept_by[i];
        if before != id {
            let b = usize::from(before);
            if let Some(d) = self.disturbed.get_mut(b) {
                if !*d && self.last_spans.get(b).is_some_and(|s| in_spans(s, r, c)) {
                    *d = true;
                }
            }
            self.swept_by[i] = id;
        }
    }

    /// Ends the lone-sweeper mode: `swept_by` comes into use, with sweeper 0 the last
    /// to sweep its last call's cells (the other cells' last sweeper does not matter:
    /// no sweeper's last call swept them).
    #[cold]
    fn end_lone(&mut self) {
        self.lone = false;
        self.swept_by = vec![NOBODY; self.free.len()];
        let Some(last) = self.last_spans.first() else {
            return;
        };
        for &(r, c0, c1) in last {
            let row = r * self.columns;
            for i in row + c0..=row + c1 {
                if self.free.get(i) {
                    self.swept_by[i] = 0;
                }
            }
        }
    }

    /// How many separate passes of the footprint swept the cell containing `p` (a pass
    /// is a run of consecutive [`CoverageGrid::sweep`] calls that all touch the cell);
    /// 0 outside the grid or for a cell never swept.
    #[must_use]
    pub fn passes(&self, p: Point2) -> u32 {
        self.index(p).map_or(0, |i| self.swept[i])
    }

    /// The index of the cell containing `p` into [`CoverageGrid::pass_counts`] (and
    /// [`CoverageGrid::is_free_cell`]); `None` outside the grid.
    #[must_use]
    pub fn cell_index(&self, p: Point2) -> Option<usize> {
        self.index(p)
    }

    /// The pass count of every cell, row by row from the bottom (`min.y`), each row
    /// from `min.x`: [`CoverageGrid::columns`] × [`CoverageGrid::rows`] values, for heat
    /// maps.
    #[must_use]
    pub fn pass_counts(&self) -> &[u32] {
        &self.swept
    }

    /// Whether each cell is floor (not furniture), in the order of
    /// [`CoverageGrid::pass_counts`].
    #[must_use]
    pub fn free_cells(&self) -> impl ExactSizeIterator<Item = bool> + '_ {
        (0..self.free.len()).map(|i| self.free.get(i))
    }

    /// Whether cell `i` (an index into [`CoverageGrid::pass_counts`]) is floor (not
    /// furniture); `false` past the last cell.
    #[must_use]
    pub fn is_free_cell(&self, i: usize) -> bool {
        self.free.get(i)
    }

    /// Cells per row.
    #[must_use]
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// Rows of cells.
    #[must_use]
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The rectangle the grid covers.
    #[must_use]
    pub fn bounds(&self) -> Rect {
        self.bounds
    }

    /// covered / free area (0 for a grid without free cells).
    #[must_use]
    pub fn coverage(&self) -> Real {
        if self.free_cells == 0 {
            0.0
        } else {
            self.covered_cells as Real / self.free_cells as Real
        }
    }

    fn index(&self, p: Point2) -> Option<usize> {
        if !self.bounds.contains(&p) {
            return None;
        }
        let c = (((p.x - self.bounds.min.x) / self.cell) as usize).min(self.columns - 1);
        let r = (((p.y - self.bounds.min.y) / self.cell) as usize).min(self.rows - 1);
        Some(r * self.columns + c)
    }

    /// Free area swept (in square meters).
    #[must_use]
    pub fn covered_area(&self) -> Real {
        self.covered_cells as Real * self.cell * self.cell
    }

    /// Free area of the grid (in square meters).
    #[must_use]
    pub fn free_area(&self) -> Real {
        self.free_cells as Real * self.cell * self.cell
    }

    /// Distance the footprint travelled (in meters).
    #[must_use]
    pub fn path_length(&self) -> Real {
        self.path_length
    }

    /// Whether the cell containing `p` has been swept.
    #[must_use]
    pub fn is_swept(&self, p: Point2) -> bool {
        self.passes(p) > 0
    }

    /// The run's figures after `time` seconds at a top speed of `speed` m/s.
    #[must_use]
    pub fn metrics(&self, speed: Real, time: Real) -> CoverageMetrics {
        let covered = self.covered_area();
        let free = self.free_area();
        let limit = free.min(self.width * speed * time);
        CoverageMetrics {
            covered_area: covered,
            free_area: free,
            coverage: if free > 0.0 { covered / free } else { 0.0 },
            redundancy: if covered > 0.0 {
                self.width * self.path_length / covered
            } else {
                0.0
            },
            efficiency: if limit > 0.0 { covered / limit } else { 0.0 },
            path_length: self.path_length,
        }
    }
}

/// Whether cell (`r`, `c`) lies in `spans` ((row, first column, last column), rows
/// ascending, as [`CoverageGrid::sweep_by`] keeps a call's).
#[inline]
fn in_spans(spans: &[(usize, usize, usize)], r: usize, c: usize) -> bool {
    let Some(k) = spans.first().and_then(|s| r.checked_sub(s.0)) else {
        return false;
    };
    // the rows of a call are consecutive but where the footprint misses one
    let span = match spans.get(k) {
        Some(s) if s.0 == r => Some(s),
        _ => spans
            .binary_search_by_key(&r, |s| s.0)
            .ok()
            .and_then(|j| spans.get(j)),
    };
    span.is_some_and(|&(_, p0, p1)| c >= p0 && c <= p1)
}

/// The lesser of two numbers, neither NaN (a comparison: `f64::min` also handles NaN).
#[inline]
fn least(a: Real, b: Real) -> Real {
    if b < a { b } else { a }
}

/// The greater of two numbers, neither NaN (see [`least`]).
#[inline]
fn most(a: Real, b: Real) -> Real {
    if b > a { b } else { a }
}

/// ⌈x⌉, as `f64::ceil` for every finite x (no libm call: the target has no rounding
/// instruction).
#[inline]
fn ceil(x: Real) -> Real {
    // 2⁵² or more is already whole; NaN stays NaN
    if x.is_nan() || x.abs() >= 4_503_599_627_370_496.0 {
        return x;
    }
    let t = x as i64 as Real;
    if t < x { t + 1.0 } else { t }
}

/// ⌊x⌋, as `f64::floor` (see [`ceil`]).
#[inline]
fn floor(x: Real) -> Real {
    if x.is_nan() || x.abs() >= 4_503_599_627_370_496.0 {
        return x;
    }
    let t = x as i64 as Real;
    if t > x { t - 1.0 } else { t }
}

mod edges;
mod free;
#[cfg(test)]
mod pass_rule;
mod spans;

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn arena() -> Rect {
        Rect::new(Point2::new(0.0, 0.0), Point2::new(0.8, 0.5)).unwrap()
    }

    #[test]
    fn a_straight_sweep_covers_a_stadium() {
        let mut g = CoverageGrid::new(arena(), 0.002, 0.07, |_| true).unwrap();
        g.sweep(Point2::new(0.2, 0.25), Point2::new(0.6, 0.25));
        let stadium = 0.07 * 0.4 + std::f64::consts::PI * 0.035 * 0.035;
        assert_relative_eq!(g.covered_area(), stadium, max_relative = 0.01);
        let m = g.metrics(0.08, 5.0);
        // One pass: ρ = w L / (w L + end caps), a little below 1.
        assert_relative_eq!(m.redundancy, 0.07 * 0.4 / stadium, max_relative = 0.01);
        // Going back over the same line doubles the path, not the area.
        g.sweep(Point2::new(0.6, 0.25), Point2::new(0.2, 0.25));
        assert_relative_eq!(g.covered_area(), stadium, max_relative = 0.01);
        assert_relative_eq!(
            g.metrics(0.08, 10.0).redundancy,
            2.0 * 0.07 * 0.4 / stadium,
            max_relative = 0.01
        );
    }

    #[test]
    fn obstacles_are_not_free_and_never_covered() {
        let blocked = |p: Point2| !(p.x > 0.3 && p.x < 0.5 && p.y > 0.2 && p.y < 0.3);
        let mut g = CoverageGrid::new(arena(), 0.005, 0.07, blocked).unwrap();
        assert_relative_eq!(g.free_area(), 0.8 * 0.5 - 0.2 * 0.1, max_relative = 0.01);
        g.sweep(Point2::new(0.1, 0.25), Point2::new(0.7, 0.25));
        assert!(!g.is_swept(Point2::new(0.4, 0.25)));
        assert!(g.is_swept(Point2::new(0.2, 0.25)));
        assert!(g.covered_area() <= g.free_area());
    }

    #[test]
    fn efficiency_compares_with_the_physical_limit() {
        let mut g = CoverageGrid::new(arena(), 0.005, 0.07, |_| true).unwrap();
        // 0.56 m at 0.08 m/s takes 7 s: a straight line is as good as it gets.
        g.sweep(Point2::new(0.1, 0.25), Point2::new(0.66, 0.25));
        let m = g.metrics(0.08, 7.0);
        assert!(
            m.efficiency > 0.95 && m.efficiency < 1.1,
            "{}",
            m.efficiency
        );
    }

    #[test]
    fn interleaved_sweepers_keep_their_own_passes() {
        let bounds = Rect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 0.5)).unwrap();
        let mut g = CoverageGrid::new(bounds, 0.01, 0.07, |_| true).unwrap();
        for k in 0..40 {
            let x = 0.1 + 0.01 * f64::from(k);
            g.sweep_by(0, Point2::new(x, 0.1), Point2::new(x + 0.01, 0.1));
            g.sweep_by(1, Point2::new(x, 0.4), Point2::new(x + 0.01, 0.4));
        }
        assert_eq!(g.passes(Point2::new(0.3, 0.1)), 1);
        assert_eq!(g.passes(Point2::new(0.3, 0.4)), 1);
        // robot 1 crossing robot 0's lane is a second pass there
        g.sweep_by(1, Point2::new(0.3, 0.0), Point2::new(0.3, 0.2));
        assert_eq!(g.passes(Point2::new(0.3, 0.1)), 2);
        // a sweeper past the limit counts every call
        g.sweep_by(usize::MAX, Point2::new(0.8, 0.25), Point2::new(0.81, 0.25));
        g.sweep_by(usize::MAX, Point2::new(0.81, 0.25), Point2::new(0.82, 0.25));
        assert_eq!(g.passes(Point2::new(0.81, 0.25)), 2);
    }

    #[test]
    fn one_pass_in_many_steps_counts_once_and_a_return_twice() {
        let mut g = CoverageGrid::new(arena(), 0.005, 0.07, |_| true).unwrap();
        for k in 0..100 {
            let x = 0.1 + 0.004 * f64::from(k);
            g.sweep(Point2::new(x, 0.25), Point2::new(x + 0.004, 0.25));
        }
        assert_eq!(g.passes(Point2::new(0.3, 0.25)), 1);
        assert_eq!(g.passes(Point2::new(0.3, 0.4)), 0);
        // standing still keeps the pass going
        g.sweep(Point2::new(0.5, 0.25), Point2::new(0.5, 0.25));
        assert_eq!(g.passes(Point2::new(0.49, 0.25)), 1);
        g.sweep(Point2::new(0.5, 0.26), Point2::new(0.1, 0.26));
        g.sweep(Point2::new(0.1, 0.26), Point2::new(0.1, 0.26));
        g.sweep(Point2::new(0.1, 0.25), Point2::new(0.5, 0.25));
        assert_eq!(g.passes(Point2::new(0.3, 0.25)), 3);
        assert_eq!(g.pass_counts().len(), g.columns() * g.rows());
        assert_eq!(g.free_cells().len(), g.columns() * g.rows());
    }

    /// A wandering path of short steps (a fixed pseudo-random sequence), with stops,
    /// reversals and steps off the grid.
    fn wander(steps: usize) -> Vec<Point2> {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut p, mut heading) = (Point2::new(0.4, 0.25), 0.0f64);
        let mut out = vec![p];
        for _ in 0..steps {
            let r = next();
            if r < 0.05 {
                heading += std::f64::consts::PI * next();
            }
            let step = if r > 0.97 { 0.0 } else { 0.002 + 0.01 * next() };
            p += sweep_core::Vector2::new(heading.cos(), heading.sin()) * step;
            if !(-0.1..0.9).contains(&p.x) || !(-0.1..0.6).contains(&p.y) {
                heading += 2.0;
                p = Point2::new(p.x.clamp(-0.1, 0.9), p.y.clamp(-0.1, 0.6));
            }
            out.push(p);
        }
        out
    }

    #[test]
    fn ceil_and_floor_are_the_standard_ones() {
        let mut xs = vec![
            0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 2.5e15, -2.5e15, 1e300, -1e300,
        ];
        xs.extend([f64::INFINITY, f64::NEG_INFINITY, 4_503_599_627_370_495.5]);
        xs.extend((0..20_000).map(|k| (f64::from(k) - 10_000.0) * 0.013_7));
        xs.extend((0..2000).map(|k| f64::from(k) * 0.25 - 250.0));
        for x in xs {
            assert_eq!(
                ceil(x).to_bits() | (1 << 63),
                x.ceil().to_bits() | (1 << 63),
                "{x}"
            );
            assert_eq!(
                floor(x).to_bits() | (1 << 63),
                x.floor().to_bits() | (1 << 63),
                "{x}"
            );
            assert_eq!(ceil(x), x.ceil(), "{x}");
            assert_eq!(floor(x), x.floor(), "{x}");
        }
        assert!(ceil(f64::NAN).is_nan() && floor(f64::NAN).is_nan());
    }

    #[test]
    fn a_lone_sweeper_counts_passes_as_shared_sweeping_does() {
        let blocked = |p: Point2| !(p.x > 0.3 && p.x < 0.35 && p.y > 0.2 && p.y < 0.3);
        let path = wander(4000);
        let mut lone = CoverageGrid::new(arena(), 0.005, 0.07, blocked).unwrap();
        let mut stamped = lone.clone();
        // a sweeper 1 far off the grid ends the lone mode without touching a cell
        let far = Point2::new(-5.0, -5.0);
        stamped.sweep_by(1, far, far);
        for w in path.windows(2) {
            lone.sweep(w[0], w[1]);
            stamped.sweep(w[0], w[1]);
        }
        assert!(lone.lone && !stamped.lone);
        assert_eq!(lone.pass_counts(), stamped.pass_counts());
        assert_eq!(lone.covered_cells, stamped.covered_cells);
        assert!(
            lone.pass_counts().iter().any(|&p| p > 2),
            "the path recrosses"
        );
        // a second sweeper joining mid-run: the same as shared sweeping from the start
        let (mut a, mut b) = (lone.clone(), stamped.clone());
        for (k, w) in path.windows(2).enumerate().take(1500) {
            let sweeper = usize::from(k % 3 == 0);
            let shift = sweep_core::Vector2::new(0.0, 0.01 * sweeper as f64);
            a.sweep_by(sweeper, w[0] + shift, w[1] + shift);
            b.sweep_by(sweeper, w[0] + shift, w[1] + shift);
        }
        assert!(!a.lone);
        assert_eq!(a.pass_counts(), b.pass_counts());
        assert_eq!(a.covered_cells, b.covered_cells);
    }

    proptest::proptest! {
        #![proptest_config(proptest::test_runner::Config {
            rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_2026),
            ..proptest::test_runner::Config::default()
        })]

        /// A straight pass of length L sweeps the footprint's stadium, width × L plus the
        /// two half-disc end caps, to within one cell's width along its outline: every
        /// boundary point of the raster is within half a cell of the true one, so the
        /// area is off by at most half a cell times the perimeter.
        #[test]
        fn a_straight_pass_sweeps_width_times_length(
            x0 in 0.1f64..0.3, y0 in 0.1f64..0.4, length in 0.0f64..0.4, angle in 0.0f64..std::f64::consts::TAU,
            width in 0.02f64..0.1, cell in 0.002f64..0.01,
        ) {
            let big = Rect::new(Point2::new(-1.0, -1.0), Point2::new(2.0, 2.0)).unwrap();
            let mut g = CoverageGrid::new(big, cell, width, |_| true).unwrap();
            let a = Point2::new(x0, y0);
            let b = a + sweep_core::Vector2::new(angle.cos(), angle.sin()) * length;
            g.sweep(a, b);
            let r = width / 2.0;
            let exact = width * length + std::f64::consts::PI * r * r;
            let perimeter = 2.0 * length + std::f64::consts::TAU * r;
            let err = (g.covered_area() - exact).abs();
            proptest::prop_assert!(err <= 0.5 * cell * perimeter + cell * cell, "area {} vs {}", g.covered_area(), exact);
            proptest::prop_assert!((g.path_length() - length).abs() < 1e-12);
        }

        /// The closed-form row spans sweep exactly the cells whose centre is within half
        /// the width of the segment (up to rounding at the boundary).
        #[test]
        fn spans_equal_the_distance_test(
            x0 in -0.1f64..0.9, y0 in -0.1f64..0.6, x1 in -0.1f64..0.9, y1 in -0.1f64..0.6,
            width in 0.001f64..0.2,
        ) {
            let mut g = CoverageGrid::new(arena(), 0.01, width, |_| true).unwrap();
            let (a, b) = (Point2::new(x0, y0), Point2::new(x1, y1));
            g.sweep(a, b);
            let d = b - a;
            for r in 0..g.rows() {
                for c in 0..g.columns() {
                    let p = Point2::new((c as f64 + 0.5) * 0.01, (r as f64 + 0.5) * 0.01);
                    let t = if d.norm_squared() > 0.0 { ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
                    let dist = (p - (a + d * t)).norm();
                    let swept = g.passes(p) > 0;
                    if (dist - width / 2.0).abs() > 1e-9 {
                        proptest::prop_assert_eq!(swept, dist < width / 2.0, "cell ({}, {}) at {}", c, r, dist);
                    }
                }
            }
        }
    }

    #[test]
    fn bad_parameters_are_errors() {
        assert!(CoverageGrid::new(arena(), 0.0, 0.07, |_| true).is_err());
        assert!(CoverageGrid::new(arena(), 0.005, f64::NAN, |_| true).is_err());
        assert!(matches!(
            CoverageGrid::new(arena(), 1e-9, 0.07, |_| true),
            Err(Error::TooManyCells { .. })
        ));
    }
}
