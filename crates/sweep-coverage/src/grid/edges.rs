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

/// How many thresholds [`ColumnEdges::walk`] steps over before it gives up (a guess is
/// off by a rounding, a neighbouring cap's bound by a column or two).
const WALK: usize = 3;

/// A `near` of [`ColumnEdges::left`] and [`ColumnEdges::right`] when there is no bound
/// to start from (out of range: never looked up).
pub(super) const NO_HINT: i64 = -1;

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

    /// The bound `k` of `x` from thresholds `t` if `t[k] ≤ x < t[k + 1]` (`k` being a
    /// bound near it, the other cap's on the row), else `None` (also for a `k` out of
    /// range: a negative one turns into an index past the thresholds).
    #[allow(clippy::inline_always, reason = "twice a row of a sweep, measured")]
    #[inline(always)]
    #[allow(clippy::cast_sign_loss, reason = "see above")]
    fn at(t: &[Real], x: Real, k: i64) -> Option<i64> {
        let j = k as usize;
        // (a range that wraps is empty: no look-up)
        match t.get(j..j.wrapping_add(2)) {
            Some(&[lo, hi]) if lo <= x && x < hi => Some(k),
            _ => None,
        }
    }

    /// The bound of `x` from thresholds `t` whose first `first` tell nothing apart,
    /// searched from `k`, a guess near it: `below` when x is below `t[first]`, `j` when
    /// `t[j] ≤ x < t[j + 1]`, else `None` (no thresholds, past the last one, or more
    /// than [`WALK`] steps from `k`).
    #[allow(
        clippy::cast_possible_wrap,
        reason = "indices of at most MAX_COLUMNS + 2 thresholds"
    )]
    fn walk(t: &[Real], x: Real, k: i64, below: i64, first: usize) -> Option<i64> {
        // the greatest j with a t[j + 1]
        let last = t.len().checked_sub(2)?;
        if last < first {
            return None;
        }
        // (clamped into [first, last]: a fit in usize)
        let mut j = k.clamp(first as i64, last as i64) as usize;
        for _ in 0..WALK {
            let (lo, hi) = (t[j], t[j + 1]);
            if lo <= x && x < hi {
                return Some(j as i64);
            }
            if x < lo {
                if j == first {
                    return Some(below);
                }
                j -= 1;
            } else if x >= hi && j < last {
                j += 1;
            } else {
                return None; // past the last threshold, or NaN
            }
        }
        None
    }

    /// q(x) as a multiplication (it may differ from q(x) by a rounding or two).
    #[inline]
    fn guess(&self, x: Real) -> Real {
        (x - self.origin) * self.inv_cell - 0.5
    }

    /// ⌈q(x)⌉ for the left end `x` of a part, or 0 when it is 0 or less (every such
    /// bound gives the same span: a span's first column is the parts' least bound, then
    /// at least 0): `near` if it is the bound (a bound near it: the other cap's on the
    /// row), else searched from a guess; `None` when no threshold tells it (compute it).
    #[allow(clippy::inline_always, reason = "twice a row of a sweep, measured")]
    #[inline(always)]
    pub(super) fn left(&self, x: Real, near: i64) -> Option<i64> {
        Self::at(&self.lower, x, near).or_else(|| self.guessed(x, true))
    }

    /// ⌊q(x)⌋ for the right end `x` of a part, or −1 when it is −1 or less (every such
    /// bound gives the same span: a span's last column is the parts' greatest bound,
    /// and one below 0 is below its first), found as [`ColumnEdges::left`] finds its
    /// bound; `None` when no threshold tells it.
    #[allow(clippy::inline_always, reason = "twice a row of a sweep, measured")]
    #[inline(always)]
    pub(super) fn right(&self, x: Real, near: i64) -> Option<i64> {
        Self::at(&self.upper, x, near).or_else(|| self.guessed(x, false))
    }

    /// [`ColumnEdges::left`] (`left`) or [`ColumnEdges::right`] from a guess.
    #[cold]
    #[inline(never)]
    fn guessed(&self, x: Real, left: bool) -> Option<i64> {
        let g = self.guess(x);
        // ⌈g⌉ or ⌊g⌋ (a bound too far out of range saturates, and is clamped)
        let t = g as i64;
        if left {
            let k = if (t as Real) < g {
                t.saturating_add(1)
            } else {
                t
            };
            Self::walk(&self.lower, x, k, 0, 1)
        } else {
            let k = if (t as Real) > g {
                t.saturating_sub(1)
            } else {
                t
            };
            Self::walk(&self.upper, x, k, -1, 0)
        }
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
                match e.left(x, NO_HINT) {
                    Some(v) => assert_eq!(v as Real, a.max(0.0), "left {x}"),
                    None if i < 20_000 && a <= columns as Real => computed += 1,
                    None => {}
                }
                match e.right(x, NO_HINT) {
                    Some(v) => assert_eq!(v as Real, b.max(-1.0), "right {x}"),
                    None if i < 20_000 && b <= columns as Real => computed += 1,
                    None => {}
                }
                in_range += usize::from(i < 20_000);
                // from a bound near it, or anywhere (a hint is only checked): the same
                let (ka, kb) = (a as i64, b as i64);
                for d in [-3, -1, 0, 1, 2, i64::MAX / 2, i64::MIN / 2] {
                    let (na, nb) = (ka.saturating_add(d), kb.saturating_add(d));
                    for near in [na, i64::MAX, i64::MIN, NO_HINT] {
                        if let Some(v) = e.left(x, near) {
                            assert_eq!(v as Real, a.max(0.0), "left {x} from {near}");
                        }
                    }
                    for near in [nb, i64::MAX, i64::MIN, NO_HINT] {
                        if let Some(v) = e.right(x, near) {
                            assert_eq!(v as Real, b.max(-1.0), "right {x} from {near}");
                        }
                    }
                }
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
        assert_eq!(ColumnEdges::default().left(0.3, 4), None);
    }
}
