//! The row spans against the closed form they replace: every part solved on every
//! row, the hull's bounds taken once (the code before the cap cache and the band skip;
//! the row range is shared).

use super::super::{CoverageGrid, ceil, floor, least, most};
use sweep_core::{Point2, Real, Rect, Vector2};

impl CoverageGrid {
    /// What [`CoverageGrid::row_spans`] must give for the move `from` → `to`.
    pub(in crate::grid) fn reference_spans(
        &self,
        from: Point2,
        to: Point2,
    ) -> Vec<(usize, usize, usize)> {
        let mut out = Vec::new();
        // (the row range is the one the code under test uses)
        let Some((r0, r1)) = self.rows_of(from, to) else {
            return out;
        };
        let half = 0.5 * self.width;
        // (every value here is finite or ±∞, never NaN: plain comparisons, as `f64::min`
        // and `f64::max` would give)
        // cells whose centre coordinate lies in [lo, hi] along an axis of n cells
        let span = |lo: Real, hi: Real, origin: Real, n: usize| -> Option<(usize, usize)> {
            let a = most(ceil((lo - origin) / self.cell - 0.5), 0.0);
            let b = floor((hi - origin) / self.cell - 0.5);
            if b < a || n == 0 {
                return None;
            }
            Some((a as usize, (b as usize).min(n - 1)))
        };
        let d = to - from;
        let len = d.norm();
        let half2 = half * half;
        // the band between the end caps: |n·(p − from)| ≤ half, 0 ≤ u·(p − from) ≤ len
        let (u, n) = if len > 0.0 {
            let u = d / len;
            (u, Vector2::new(-u.y, u.x))
        } else {
            (Vector2::zeros(), Vector2::zeros())
        };
        for r in r0..=r1 {
            let y = self.bounds.min.y + (r as Real + 0.5) * self.cell;
            let (mut lo, mut hi) = (Real::INFINITY, Real::NEG_INFINITY);
            for c in [from, to] {
                let dy = y - c.y;
                if dy * dy <= half2 {
                    let s = (half2 - dy * dy).sqrt();
                    lo = least(lo, c.x - s);
                    hi = most(hi, c.x + s);
                }
            }
            if len > 0.0 {
                // a·x + b ∈ [min, max] for x, per constraint
                let solve = |a: Real, b: Real, min: Real, max: Real| -> Option<(Real, Real)> {
                    if a.abs() < 1e-12 {
                        return (b >= min && b <= max)
                            .then_some((Real::NEG_INFINITY, Real::INFINITY));
                    }
                    let (p, q) = ((min - b) / a, (max - b) / a);
                    Some((least(p, q), most(p, q)))
                };
                let dy = y - from.y;
                let across = solve(n.x, n.y * dy - n.x * from.x, -half, half);
                let along = solve(u.x, u.y * dy - u.x * from.x, 0.0, len);
                if let (Some(a), Some(b)) = (across, along) {
                    let (l, h) = (most(a.0, b.0), least(a.1, b.1));
                    if l <= h {
                        lo = least(lo, l);
                        hi = most(hi, h);
                    }
                }
            }
            if let Some((c0, c1)) = span(lo, hi, self.bounds.min.x, self.columns) {
                out.push((r, c0, c1));
            }
        }
        out
    }
}

/// A fixed xorshift sequence in [0, 1).
fn sequence(mut state: u64) -> impl FnMut() -> Real {
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as Real / (1u64 << 53) as Real
    }
}

/// Chains of moves of `steps` steps each, as a robot makes them (each starts where the
/// last ended), with headings near the axes and the diagonals, tiny and zero steps,
/// turns on the spot and moves off the grid; every call's spans equal the reference's.
fn chains_agree(bounds: Rect, cell: Real, width: Real, seed: u64, steps: usize) {
    let mut next = sequence(seed);
    let mut g = CoverageGrid::new(bounds, cell, width, |_| true).unwrap();
    let mut p = Point2::new(
        bounds.min.x + next() * bounds.width(),
        bounds.min.y + next() * bounds.height(),
    );
    let mut heading = 0.0;
    let mut got = Vec::new();
    for k in 0..steps {
        let r = next();
        if r < 0.1 {
            // near an axis or a diagonal, or anywhere
            let base = (next() * 8.0).floor() * std::f64::consts::FRAC_PI_4;
            heading = match (next() * 4.0) as u32 {
                0 => base,
                1 => base + 1e-13 * (next() - 0.5),
                2 => base + 1e-7 * (next() - 0.5),
                _ => next() * std::f64::consts::TAU,
            };
        }
        let step = match (next() * 10.0) as u32 {
            0 => 0.0,
            1 => 1e-12 * next(),
            2 => 0.05 * next(),
            _ => 0.002 * next(),
        };
        let q = p + Vector2::new(heading.cos(), heading.sin()) * step;
        // now and then a call that does not start where the last ended
        let from = if k % 97 == 0 { q } else { p };
        got.clear();
        let want = g.reference_spans(from, q);
        g.row_spans(from, q, &mut got);
        assert_eq!(got, want, "step {k}: {from:?} to {q:?}");
        p = q;
        if !bounds.contains(&p) {
            heading += 2.0;
            if next() < 0.5 {
                p = bounds.centre();
            }
        }
    }
}

#[test]
fn the_spans_are_the_closed_form_ones_bit_for_bit() {
    let table2 = Rect::new(Point2::new(0.0, 0.0), Point2::new(0.8, 0.5)).unwrap();
    chains_agree(table2, 0.005, 0.07, 1, 60_000);
    chains_agree(table2, 0.002, 0.011, 2, 20_000);
    // a building-sized grid far from the origin, coarse cells, a wide footprint
    let far = Rect::new(Point2::new(1e4, -3e4), Point2::new(1e4 + 40.0, -3e4 + 25.0)).unwrap();
    chains_agree(far, 0.02, 0.34, 3, 20_000);
}
