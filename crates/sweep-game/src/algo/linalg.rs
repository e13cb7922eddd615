//! Small dense linear algebra for the solvers.

/// Solves `a x = b` in place for an `n × n` row-major `a` by Gaussian elimination with
/// partial pivoting; `b` becomes `x`. `None` if `a` is (numerically) singular.
pub(crate) fn solve(a: &mut [f64], b: &mut [f64], n: usize) -> Option<()> {
    solve_signed(a, b, n).map(|_| ())
}

/// [`solve`], also returning the sign of the determinant of `a` (±1).
pub(crate) fn solve_signed(a: &mut [f64], b: &mut [f64], n: usize) -> Option<f64> {
    solve_signed_rel(a, b, n, 1e-11)
}

/// [`solve_signed`], calling `a` singular when a pivot is at most `rel` times its
/// largest entry.
#[allow(
    clippy::many_single_char_names,
    reason = "matrix code in the textbook notation (n, m, i, j, k)"
)]
pub(crate) fn solve_signed_rel(a: &mut [f64], b: &mut [f64], n: usize, rel: f64) -> Option<f64> {
    debug_assert_eq!(a.len(), n * n);
    debug_assert_eq!(b.len(), n);
    let mut sign = 1.0;
    let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(1e-300);
    for col in 0..n {
        let (piv, best) = (col..n)
            .map(|r| (r, a[r * n + col].abs()))
            .fold((col, -1.0), |acc, x| if x.1 > acc.1 { x } else { acc });
        if best <= rel * scale {
            return None;
        }
        if piv != col {
            for c in 0..n {
                a.swap(piv * n + c, col * n + c);
            }
            b.swap(piv, col);
            sign = -sign;
        }
        let d = a[col * n + col];
        if d < 0.0 {
            sign = -sign;
        }
        for r in col + 1..n {
            let f = a[r * n + col] / d;
            if f != 0.0 {
                for c in col..n {
                    a[r * n + c] -= f * a[col * n + c];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for col in (0..n).rev() {
        let mut s = b[col];
        for c in col + 1..n {
            s -= a[col * n + c] * b[c];
        }
        b[col] = s / a[col * n + col];
    }
    Some(sign)
}

/// The inverse of the `n × n` row-major `a` by Gauss–Jordan elimination with partial
/// pivoting; `None` if `a` is (numerically) singular (a pivot at most 1e-13 of its
/// largest entry).
pub(crate) fn invert(a: &[f64], n: usize) -> Option<Vec<f64>> {
    debug_assert_eq!(a.len(), n * n);
    let mut a = a.to_vec();
    let mut inv = vec![0.0; n * n];
    for i in 0..n {
        inv[i * n + i] = 1.0;
    }
    let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(1e-300);
    for col in 0..n {
        let (piv, best) = (col..n)
            .map(|r| (r, a[r * n + col].abs()))
            .fold((col, -1.0), |acc, x| if x.1 > acc.1 { x } else { acc });
        if best <= 1e-13 * scale || !best.is_finite() {
            return None;
        }
        if piv != col {
            for c in 0..n {
                a.swap(piv * n + c, col * n + c);
                inv.swap(piv * n + c, col * n + c);
            }
        }
        let d = a[col * n + col];
        for c in 0..n {
            a[col * n + c] /= d;
            inv[col * n + c] /= d;
        }
        for r in (0..n).filter(|&r| r != col) {
            let f = a[r * n + col];
            if f != 0.0 {
                for c in 0..n {
                    a[r * n + c] -= f * a[col * n + c];
                    inv[r * n + c] -= f * inv[col * n + c];
                }
            }
        }
    }
    Some(inv)
}

/// Calls `f` with every `k`-subset of `0..n` as a bit mask (n ≤ 64), in increasing order.
#[allow(
    clippy::many_single_char_names,
    reason = "matrix code in the textbook notation (n, m, i, j, k)"
)]
pub(crate) fn for_each_subset(n: usize, k: usize, mut f: impl FnMut(u64) -> bool) {
    if k > n || n > 64 {
        return;
    }
    if k == 0 {
        f(0);
        return;
    }
    let limit: u128 = 1u128 << n;
    let mut s: u64 = if k == 64 { u64::MAX } else { (1u64 << k) - 1 };
    loop {
        if !f(s) {
            return;
        }
        // Gosper's hack
        let c = s & s.wrapping_neg();
        let r = u128::from(s) + u128::from(c);
        if r >= limit {
            return;
        }
        let r = r as u64;
        s = (((r ^ s) >> 2) / c) | r;
    }
}

#[cfg(test)]
#[allow(
    clippy::float_cmp,
    reason = "tests compare exactly representable values"
)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_detects_singular() {
        let mut a = vec![2.0, 1.0, 1.0, 3.0];
        let mut b = vec![3.0, 5.0];
        solve(&mut a, &mut b, 2).unwrap();
        assert!((b[0] - 0.8).abs() < 1e-12 && (b[1] - 1.4).abs() < 1e-12);
        let mut a = vec![1.0, 2.0, 2.0, 4.0];
        assert!(solve(&mut a, &mut [1.0, 2.0], 2).is_none());
    }

    #[test]
    fn inverts_and_detects_singular() {
        let inv = invert(&[2.0, 1.0, 1.0, 3.0], 2).unwrap();
        let want = [0.6, -0.2, -0.2, 0.4];
        assert!(inv.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-15));
        assert!(invert(&[1.0, 2.0, 2.0, 4.0], 2).is_none());
    }

    #[test]
    fn subsets() {
        let mut v = Vec::new();
        for_each_subset(4, 2, |m| {
            v.push(m);
            true
        });
        assert_eq!(v, vec![0b0011, 0b0101, 0b0110, 0b1001, 0b1010, 0b1100]);
        let mut count = 0;
        for_each_subset(10, 4, |_| {
            count += 1;
            true
        });
        assert_eq!(count, 210);
    }
}
