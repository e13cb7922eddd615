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

/// A row span of one call: (row, first column, last column), each in 32 bits (a grid
/// has at most [`MAX_CELLS`] cells, so every index fits): 12 bytes, not 24. A sweeper's
/// last call's spans are read again at its next call, which at building scale (a
/// hundred robots sweeping between two calls of one) comes from beyond the first-level
/// cache: half the bytes, half the lines.
type Span = (u32, u32, u32);

/// The [`Span`] of row `r`, columns `c0..=c1`.
#[inline]
fn span(r: usize, c0: usize, c1: usize) -> Span {
    (r as u32, c0 as u32, c1 as u32)
}

/// A [`Span`]'s row and columns as indices.
#[inline]
fn unspan((r, c0, c1): Span) -> (usize, usize, usize) {
    (r as usize, c0 as usize, c1 as usize)
}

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
    last_spans: Vec<Vec<Span>>,
    /// Whether another sweeper may have swept a cell of each sweeper's last call since
    /// (by sweeper index; a sweeper missing is taken as disturbed); a cell it swept
    /// before its last call does not disturb it. While a sweeper is
    /// not, every free cell of its last call still names it in `swept_by`, so its next
    /// call skips them as a lone sweeper does.
    #[serde(default)]
    disturbed: Vec<bool>,
    /// The first and last row of each sweeper's last call (by sweeper index; (1, 0)
    /// for a call that swept no row, (0, `u32::MAX`) for one not recorded here, as in a
    /// grid read back): a cell outside them is not in that call, known without reading
    /// its spans.
    #[serde(skip)]
    last_rows: LastRows,
    /// Scratch for the spans of the call under way (empty between calls).
    #[serde(skip)]
    spans: Vec<Span>,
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

/// [`CoverageGrid`]'s `last_rows`: derived from the last calls' spans, so grids equal
/// but for it are equal.
#[derive(Debug, Clone, Default)]
struct LastRows(Vec<(u32, u32)>);

impl PartialEq for LastRows {
    fn eq(&self, _: &Self) -> bool {
        true
    }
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
            last_rows: LastRows::default(),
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
            if sweeper >= self.last_rows.0.len() {
                self.last_rows.0.resize(sweeper + 1, (0, u32::MAX));
            }
            std::mem::take(&mut self.last_spans[sweeper])
        } else {
            Vec::new()
        };
        if self.lone {
            // each row swept as its span is found (sweeper 0: the others ended `lone`)
            let mut k = 0;
            self.each_row_span(from, to, |grid, r, c0, c1| {
                spans.push(span(r, c0, c1));
                grid.sweep_lone_row(r, c0, c1, &last, &mut k);
            });
        } else {
            self.each_row_span(from, to, |_, r, c0, c1| spans.push(span(r, c0, c1)));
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
            self.last_rows.0[sweeper] = match (spans.first(), spans.last()) {
                (Some(a), Some(z)) => (a.0, z.0),
                _ => (1, 0),
            };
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
    fn sweep_lone_row(&mut self, r: usize, c0: usize, c1: usize, last: &[Span], k: &mut usize) {
        // (plain loops and an index into `last`: the iterator adapters cost more than
        // the few new cells of a step)
        while *k < last.len() && (last[*k].0 as usize) < r {
            *k += 1;
        }
        let row = r * self.columns;
        // [c0, c1] minus the last call's span of this row: the part before it and the
        // part after it
        match last.get(*k).map(|&s| unspan(s)) {
            Some((last_row, p0, p1)) if last_row == r => {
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
    fn sweep_shared(&mut self, id: u16, spans: &[Span], last: &[Span]) {
        let undisturbed = id != NOBODY && self.disturbed.get(usize::from(id)) == Some(&false);
        let mut last = last.iter().map(|&s| unspan(s)).peekable();
        for &s in spans {
            let (r, c0, c1) = unspan(s);
            while last.next_if(|s| s.0 < r).is_some() {}
            // the columns of this row the last call swept (none: an empty range)
            let (p0, p1) = match last.peek() {
                Some(&(last_row, p0, p1)) if last_row == r && id != NOBODY => (p0, p1),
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
    #[allow(
        clippy::inline_always,
        reason = "once a new cell, in the sweep's inner loop: measured"
    )]
    #[inline(always)]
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
                // (the rows first: another sweeper's spans are far off in memory, and
                // its last call mostly far off on the floor)
                let rows = self.last_rows.0.get(b).copied().unwrap_or((0, u32::MAX));
                if !*d
                    && rows.0 as usize <= r
                    && r <= rows.1 as usize
                    && self.last_spans.get(b).is_some_and(|s| in_spans(s, r, c))
                {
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
        for &s in last {
            let (r, c0, c1) = unspan(s);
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
fn in_spans(spans: &[Span], r: usize, c: usize) -> bool {
    let Some(k) = spans.first().and_then(|s| r.checked_sub(s.0 as usize)) else {
        return false;
    };
    // the rows of a call are consecutive but where the footprint misses one
    let found = match spans.get(k) {
        Some(&s) if s.0 as usize == r => Some(s),
        _ => spans
            .binary_search_by_key(&r, |s| s.0 as usize)
            .ok()
            .and_then(|j| spans.get(j).copied()),
    };
    found.is_some_and(|s| {
        let (_, p0, p1) = unspan(s);
        c >= p0 && c <= p1
    })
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
mod tests;
