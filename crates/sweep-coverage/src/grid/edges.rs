//! The column bounds of a row part without a division: the exact thresholds of the
//! bound functions, found once per grid.
//!
//! A part [l, h] of a row covers the columns ⌈q(l)⌉ to ⌊q(h)⌋, q(x) = (x − origin) /
//! cell − ½ in floating point. Both bounds are monotone in x (every operation in q is),
//! so each is a staircase: ⌈q(x)⌉ ≥ k exactly from the least float x where it first
//! holds, and likewise ⌊q(x)⌋ ≥ k. Those thresholds, kept per column, give the bound of
//! any x by two comparisons next to a guess — bit for bit what q gives, at the cost of
//! a multiplication instead of a division and a rounding.

use sweep_core::Real;

/// Grids wider than this many columns keep no thresholds (they would take 16 bytes a
/// column) and compute every bound.
const MAX_COLUMNS: usize = 1 << 16;

/// The thresholds of one grid's column bounds (empty: compute every bound).
#[derive(Debug, Clone, Default)]
pub(super) struct ColumnEdges {
    /// `lower[k]`, k = 0..=columns + 1: the least float x with ⌈q(x)⌉ ≥ k.
    lower: Vec<Real>,
    /// `upper[k]`, k = 0..=columns + 1: the least float x with ⌊q(x)⌋ ≥ k.
    upper: Vec<Real>,
    origin: Real,
    /// 1 / cell, for the guess only.
    inv_cell: Real,
}

impl PartialEq for ColumnEdges {
    /// Derived from the grid's own fields: equal grids may hold one or none.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// q(x) of the module docs.
#[inline]
fn q(x: Real, origin: Real, cell: Real) -> Real {
    (x - origin) / cell - 0.5
}

/// A key of a float in the floats' order: a non-NaN float's bits with the sign turned
/// into the top of an unsigned order.
fn key(x: Real) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 { !b } else { b | (1 << 63) }
}

/// The float of a [`key`].
fn unkey(k: u64) -> Real {
    Real::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// The least float x (from −MAX) at which the monotone `holds` turns true, searched
/// outwards from `guess` in doubling steps and then halved; +∞ if it never does.
fn threshold(guess: Real, holds: impl Fn(Real) -> bool) -> Real {
    let (min, max) = (key(-Real::MAX), key(Real::MAX));
    let g = if guess.is_nan() {
        key(0.0)
    } else {
        key(guess).clamp(min, max)
    };
    // lo: false (or below −MAX), hi: true
    let (mut lo, mut hi);
    let mut step = 1u64;
    if holds(unkey(g)) {
        hi = g;
        loop {
            if hi == min {
                return -Real::MAX;
            }
            let c = hi.saturating_sub(step).max(min);
            if !holds(unkey(c)) {
                lo = c;
                break;
            }
            hi = c;
            step = step.saturating_mul(2);
        }
    } else {
        lo = g;
        loop {
            if lo == max {
                return Real::INFINITY;
            }
            let c = lo.saturating_add(step).min(max);
            if holds(unkey(c)) {
                hi = c;
                break;
            }
            lo = c;
            step = step.saturating_mul(2);
        }
    }
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if holds(unkey(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    unkey(hi)
}

impl ColumnEdges {
    /// The thresholds of a grid of `columns` columns of `cell` meters from `origin`
    /// (none past [`MAX_COLUMNS`]).
    pub(super) fn new(origin: Real, cell: Real, columns: usize) -> Self {
        if columns > MAX_COLUMNS || !(cell > 0.0 && cell.is_finite() && origin.is_finite()) {
            return Self::default();
        }
        let ceil = super::ceil;
        let floor = super::floor;
        // (k is below 2¹⁷: exact as a float)
        let lower = (0..=columns + 1)
            .map(|k| {
                let k = k as Real;
                threshold(origin + (k - 0.5) * cell, |x| ceil(q(x, origin, cell)) >= k)
            })
            .collect();
        let upper = (0..=columns + 1)
            .map(|k| {
                let k = k as Real;
                threshold(origin + (k + 0.5) * cell, |x| {
                    floor(q(x, origin, cell)) >= k
                })
            })
            .collect();
        Self {
            lower,
            upper,
            origin,
            inv_cell: 1.0 / cell,
        }
    }

    /// The bound of `x` from thresholds `t` whose first `first` tell nothing apart,
    /// checked at `k`, the bound q gives near x (the guess): `below` when `k` is
    /// below `first` and x below `t[first]`, `k` when `t[k] ≤ x < t[k + 1]`, else
    /// `None` (no thresholds, past the last one, or a guess off by a rounding).
    #[inline]
    fn check(t: &[Real], x: Real, k: i64, below: Real, first: i64) -> Option<Real> {
        if k < first {
            // (first is 0 or 1)
            return t
                .get(first as usize)
                .is_some_and(|&f| x < f)
                .then_some(below);
        }
        // (k ≥ first ≥ 0 here)
        let k = k as usize;
        match (t.get(k), t.get(k + 1)) {
            (Some(&lo), Some(&hi)) if lo <= x && x < hi => Some(k as Real),
            _ => None,
        }
    }

    /// q(x) as a multiplication (it may differ from q(x) by a rounding or two).
    #[inline]
    fn guess(&self, x: Real) -> Real {
        (x - self.origin) * self.inv_cell - 0.5
    }

    /// ⌈q(x)⌉ for the left end `x` of a part, or 0 when it is 0 or less (every such
    /// bound gives the same span: a span's first column is the parts' least bound, then
    /// at least 0); `None` when no threshold tells it (compute it).
    #[inline]
    pub(super) fn left(&self, x: Real) -> Option<Real> {
        let g = self.guess(x);
        // ⌈g⌉ (a bound too far out of range saturates, and is checked as such)
        let t = g as i64;
        let k = if (t as Real) < g {
            t.saturating_add(1)
        } else {
            t
        };
        Self::check(&self.lower, x, k, 0.0, 1)
    }

    /// ⌊q(x)⌋ for the right end `x` of a part, or −1 when it is −1 or less (every such
    /// bound gives the same span: a span's last column is the parts' greatest bound,
    /// and one below 0 is below its first); `None` when no threshold tells it.
    #[inline]
    pub(super) fn right(&self, x: Real) -> Option<Real> {
        let g = self.guess(x);
        // ⌊g⌋
        let t = g as i64;
        let k = if (t as Real) > g {
            t.saturating_sub(1)
        } else {
            t
        };
        Self::check(&self.upper, x, k, -1.0, 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The float just below `x` (`f64::next_down` is newer than the workspace's Rust).
    fn down(x: Real) -> Real {
        unkey(key(x) - 1)
    }

    fn up(x: Real) -> Real {
        unkey(key(x) + 1)
    }

    /// Every threshold is where its bound first reaches k: the float just below it
    /// gives less.
    #[test]
    fn thresholds_are_exact() {
        for (origin, cell, columns) in [(0.0, 0.005, 160), (-3.7, 0.02, 500), (1e3, 0.01, 40)] {
            let e = ColumnEdges::new(origin, cell, columns);
            for k in 0..=columns + 1 {
                let kf = k as Real;
                let (l, u) = (e.lower[k], e.upper[k]);
                assert!(super::super::ceil(q(l, origin, cell)) >= kf);
                assert!(super::super::ceil(q(down(l), origin, cell)) < kf);
                assert!(super::super::floor(q(u, origin, cell)) >= kf);
                assert!(super::super::floor(q(down(u), origin, cell)) < kf);
            }
        }
    }

    /// The bounds from the thresholds equal the computed ones (up to the clamps the
    /// docs name), on points spread over the grid and on each threshold's neighbours.
    #[test]
    fn bounds_equal_the_computed_ones() {
        let ceil = super::super::ceil;
        let floor = super::super::floor;
        for (origin, cell, columns) in [(0.0, 0.005, 160), (-3.7, 0.02, 500), (1e3, 0.01, 40)] {
            let e = ColumnEdges::new(origin, cell, columns);
            let width = cell * columns as Real;
            let mut xs: Vec<Real> = (0..20_000)
                .map(|i| origin - 0.1 * width + 1.2 * width * f64::from(i) / 20_000.0)
                .collect();
            for &t in e.lower.iter().chain(&e.upper) {
                xs.extend([down(down(t)), down(t), t, up(t)]);
            }
            // (the spread points first: a bound in range should rarely need computing)
            let (mut computed, mut in_range) = (0, 0);
            for (i, x) in xs.into_iter().enumerate() {
                let (a, b) = (ceil(q(x, origin, cell)), floor(q(x, origin, cell)));
                match e.left(x) {
                    Some(v) => assert_eq!(v, a.max(0.0), "left {x}"),
                    None if i < 20_000 && a <= columns as Real => computed += 1,
                    None => {}
                }
                match e.right(x) {
                    Some(v) => assert_eq!(v, b.max(-1.0), "right {x}"),
                    None if i < 20_000 && b <= columns as Real => computed += 1,
                    None => {}
                }
                in_range += usize::from(i < 20_000);
            }
            assert!(
                computed * 100 < in_range,
                "{computed} of {in_range} computed"
            );
        }
        assert!(
            ColumnEdges::new(0.0, 0.01, MAX_COLUMNS + 1)
                .lower
                .is_empty()
        );
        assert_eq!(ColumnEdges::default().left(0.3), None);
    }
}
