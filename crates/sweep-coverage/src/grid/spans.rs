//! The row spans of one footprint move: the cells whose centre lies within half the
//! width of the segment, row by row, in closed form.
//!
//! A row's span is the hull of three parts: the end cap around `from`, the end cap
//! around `to` and the band between them. Each part's column bounds are taken apart
//! (⌈(l − origin) / cell − ½⌉ and ⌊(h − origin) / cell − ½⌋ are monotone in l and h,
//! so the bounds of the hull are the least and greatest of the parts' bounds, bit for
//! bit what the hull's own bounds are). That allows two savings:
//! - the `to` cap of a call is the `from` cap of the next (a robot's moves chain), so
//!   its bounds are kept per row and reused when the next call starts there;
//! - the band reaches past both caps only on a row that crosses one of its two
//!   straight edges: every other row meets the band, if at all, between the end lines,
//!   inside both discs, by a margin far above rounding (see [`BAND_SLACK`]). The band
//!   is solved on the rows within that slack of an edge only.

use super::edges::NO_HINT;
use super::{CoverageGrid, ceil, floor, least, most};
use sweep_core::{Point2, Real, Vector2};

/// Rows within this many meters (times 1 + the coordinates' scale) of the y-range of
/// one of the band's straight edges solve the band; the others skip it. On a row
/// farther than δ from both edges the band's row section lies between the end lines,
/// at least δ / 2 inside the end caps, so it cannot widen their hull; δ here is
/// about 10⁹ times the rounding of the coordinates.
pub(super) const BAND_SLACK: Real = 1e-6;

/// The column bounds of the `to` cap of the last call, per row, for the next call
/// starting there.
#[derive(Debug, Clone, Default)]
pub(super) struct CapCache {
    /// The cap's centre (bit patterns), when the rows below are valid.
    centre: Option<(u64, u64)>,
    /// The first row kept.
    first: usize,
    /// Per row from `first`: the cap's (⌈…⌉, ⌊…⌋) bounds, [`MISS`] where it misses.
    bounds: Vec<(i64, i64)>,
    /// The call before's rows, kept for their allocation.
    spare: Vec<(i64, i64)>,
    /// Scratch for the rows of the call under way: (the row's centre y, the `to` cap's
    /// half chord there, or −1 where it misses).
    roots: Vec<(Real, Real)>,
}

/// The bounds of a part that misses its row: no column is at or beyond the first, none
/// at or below the last.
const MISS: (i64, i64) = (i64::MAX, i64::MIN);

impl PartialEq for CapCache {
    /// A cache: equal grids may hold different ones.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

fn key(p: Point2) -> (u64, u64) {
    (p.x.to_bits(), p.y.to_bits())
}

/// `i as Real` for an index below 2⁶³ (through i64: the same value, and a signed
/// conversion is one instruction where an unsigned one is several).
#[inline]
#[allow(
    clippy::cast_possible_wrap,
    reason = "indices of a grid of at most MAX_CELLS"
)]
fn real(i: usize) -> Real {
    i as i64 as Real
}

/// `x as usize` for a whole x in [0, 2⁶³) (through i64, as [`real`]).
#[inline]
fn index(x: Real) -> usize {
    x as i64 as usize
}

impl CoverageGrid {
    /// The (⌈…⌉, ⌊…⌋) column bounds of the part [lo, hi] of a row (before clamping),
    /// as integers (saturating: every bound of a part that meets the grid's rows is
    /// far inside i64, and the saturated ones compare as the floats did).
    #[inline]
    fn part_bounds(&self, lo: Real, hi: Real) -> (i64, i64) {
        let origin = self.bounds.min.x;
        (
            ceil((lo - origin) / self.cell - 0.5) as i64,
            floor((hi - origin) / self.cell - 0.5) as i64,
        )
    }

    /// The bounds of the cap of half-width² `half2` around `c` on the row at `y`, the
    /// thresholds searched from `near` (the other cap's bounds on this row) when given.
    #[allow(
        clippy::inline_always,
        reason = "once or twice a row of a sweep, measured"
    )]
    #[inline(always)]
    fn cap_bounds(&self, c: Point2, y: Real, half2: Real, near: (i64, i64)) -> (i64, i64) {
        self.chord_bounds(c, cap_chord(c, y, half2), near)
    }

    /// The bounds of the chord of half-length `s` around `c.x` on its row ([`MISS`] for
    /// a negative `s`: no chord), the thresholds searched from `near`.
    #[allow(
        clippy::inline_always,
        reason = "once or twice a row of a sweep, measured"
    )]
    #[inline(always)]
    fn chord_bounds(&self, c: Point2, s: Real, near: (i64, i64)) -> (i64, i64) {
        if s >= 0.0 {
            let (l, h) = (c.x - s, c.x + s);
            // (from the thresholds: no division; the same bounds, see `edges`)
            match (self.edges.left(l, near.0), self.edges.right(h, near.1)) {
                (Some(a), Some(b)) => (a, b),
                _ => self.part_bounds(l, h),
            }
        } else {
            MISS
        }
    }

    /// The rows (first, last) whose centre lies within the footprint's bounding box
    /// from `from` to `to`, if it meets the grid.
    pub(super) fn rows_of(&self, from: Point2, to: Point2) -> Option<(usize, usize)> {
        let half = 0.5 * self.width;
        let (lo_y, hi_y) = (least(from.y, to.y) - half, most(from.y, to.y) + half);
        let (lo_x, hi_x) = (least(from.x, to.x) - half, most(from.x, to.x) + half);
        if hi_x < self.bounds.min.x
            || lo_x > self.bounds.max.x
            || hi_y < self.bounds.min.y
            || lo_y > self.bounds.max.y
        {
            return None;
        }
        let a = most(ceil((lo_y - self.bounds.min.y) / self.cell - 0.5), 0.0);
        let b = floor((hi_y - self.bounds.min.y) / self.cell - 0.5);
        if b < a || self.rows == 0 || self.columns == 0 {
            return None;
        }
        Some((index(a), index(b).min(self.rows - 1)))
    }

    /// The cells the footprint sweeps from `from` to `to`, row by row: (row, first
    /// column, last column) into `out`, rows ascending (a row the footprint misses is
    /// left out).
    #[cfg(test)]
    pub(super) fn row_spans(
        &mut self,
        from: Point2,
        to: Point2,
        out: &mut Vec<(usize, usize, usize)>,
    ) {
        self.each_row_span(from, to, |_, r, c0, c1| out.push((r, c0, c1)));
    }

    /// [`CoverageGrid::row_spans`], each span given to `emit` (with the grid) as soon as
    /// it is found.
    #[inline]
    #[allow(
        clippy::cast_possible_wrap,
        reason = "indices of a grid of at most MAX_CELLS"
    )]
    pub(super) fn each_row_span(
        &mut self,
        from: Point2,
        to: Point2,
        mut emit: impl FnMut(&mut Self, usize, usize, usize),
    ) {
        let Some((r0, r1)) = self.rows_of(from, to) else {
            return;
        };
        let half = 0.5 * self.width;
        let half2 = half * half;
        let band = Band::new(from, to, half);
        let mut cache = std::mem::take(&mut self.caps);
        let reuse = cache.centre == Some(key(from));
        // the last call's rows become the spare, read as this call's `from` cap
        std::mem::swap(&mut cache.bounds, &mut cache.spare);
        cache.bounds.clear();
        // (a grid has at most MAX_CELLS cells: its indices fit in i64)
        let last = (self.columns - 1) as i64;
        // the `to` cap's chords first, in a loop of their own: no branch waits on a
        // square root (their latency was what a row's time went to)
        let mut roots = std::mem::take(&mut cache.roots);
        roots.clear();
        for r in r0..=r1 {
            let y = self.bounds.min.y + (real(r) + 0.5) * self.cell;
            roots.push((y, cap_chord(to, y, half2)));
        }
        for (r, &(y, root)) in (r0..=r1).zip(&roots) {
            // (a row below the first kept wraps to an index past them)
            let kept = cache.spare.get(r.wrapping_sub(cache.first));
            let (mut a, mut b) = match kept {
                Some(&kept) if reuse => kept,
                _ => self.cap_bounds(from, y, half2, (NO_HINT, NO_HINT)),
            };
            // (the `from` cap's bounds on this row are near the `to` cap's: a robot's
            // step is short; a miss's are out of range, no hint)
            let end = self.chord_bounds(to, root, (a, b));
            cache.bounds.push(end);
            a = a.min(end.0);
            b = b.max(end.1);
            if let Some(band) = &band {
                if band.near_edge(y) {
                    if let Some((l, h)) = band.section(from, y) {
                        let part = self.part_bounds(l, h);
                        a = a.min(part.0);
                        b = b.max(part.1);
                    }
                }
            }
            let a = a.max(0);
            if b < a {
                continue;
            }
            // (0 ≤ a ≤ b: both fit in usize)
            emit(self, r, a as usize, b.min(last) as usize);
        }
        cache.first = r0;
        cache.centre = Some(key(to));
        cache.roots = roots;
        self.caps = cache;
    }
}

/// The half chord of the cap of half-width² `half2` around `c` on the row at `y`, or −1
/// where the row misses it: √(half2 − dy²) if dy² ≤ half2 (the root is taken either
/// way, so the choice is a select, not a branch).
#[inline]
fn cap_chord(c: Point2, y: Real, half2: Real) -> Real {
    let dy = y - c.y;
    let d = dy * dy;
    let s = (half2 - d).sqrt();
    if d <= half2 { s } else { -1.0 }
}

/// The band between the end caps of a move of positive length: |n·(p − from)| ≤ half,
/// 0 ≤ u·(p − from) ≤ len.
struct Band {
    u: Vector2,
    n: Vector2,
    len: Real,
    half: Real,
    /// The y-ranges of the two straight edges, grown by the slack.
    edges: [(Real, Real); 2],
}

impl Band {
    fn new(from: Point2, to: Point2, half: Real) -> Option<Self> {
        let d = to - from;
        let len = d.norm();
        if len <= 0.0 {
            return None;
        }
        let u = d / len;
        let n = Vector2::new(-u.y, u.x);
        let scale = [from.x, from.y, to.x, to.y, half]
            .iter()
            .fold(1.0, |m: Real, v| most(m, 1.0 + v.abs()));
        let slack = BAND_SLACK * scale;
        let edge = |k: Real| {
            let (p, q) = (from.y + k * n.y * half, to.y + k * n.y * half);
            (least(p, q) - slack, most(p, q) + slack)
        };
        Some(Self {
            u,
            n,
            len,
            half,
            edges: [edge(1.0), edge(-1.0)],
        })
    }

    /// Whether the row at `y` lies within the slack of a straight edge.
    #[inline]
    fn near_edge(&self, y: Real) -> bool {
        self.edges.iter().any(|&(lo, hi)| y >= lo && y <= hi)
    }

    /// The band's section of the row at `y`, if any.
    fn section(&self, from: Point2, y: Real) -> Option<(Real, Real)> {
        // a·x + b ∈ [min, max] for x, per constraint
        let solve = |a: Real, b: Real, min: Real, max: Real| -> Option<(Real, Real)> {
            if a.abs() < 1e-12 {
                return (b >= min && b <= max).then_some((Real::NEG_INFINITY, Real::INFINITY));
            }
            let (p, q) = ((min - b) / a, (max - b) / a);
            Some((least(p, q), most(p, q)))
        };
        let (u, n) = (self.u, self.n);
        let dy = y - from.y;
        let across = solve(n.x, n.y * dy - n.x * from.x, -self.half, self.half)?;
        let along = solve(u.x, u.y * dy - u.x * from.x, 0.0, self.len)?;
        let (l, h) = (most(across.0, along.0), least(across.1, along.1));
        (l <= h).then_some((l, h))
    }
}

#[cfg(test)]
mod tests;
