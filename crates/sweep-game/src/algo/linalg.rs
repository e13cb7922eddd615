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
pub(crate) fn solve_signed_rel(a: &mut [f64], b: &mut [f64], n: usize, rel: f64) -> Option<f64> {
    debug_assert_eq!(b.len(), n);
    let mut pivots = vec![0; n];
    let sign = factor(a, n, rel, &mut pivots)?;
    substitute(a, &pivots, b);
    Some(sign)
}

/// Factors the `n × n` row-major `a` in place as `P a = L U` by Gaussian elimination
/// with partial pivoting (the multipliers of `L` below the diagonal, `U` on and above
/// it; `pivots[c]` the row swapped with row `c`); the sign of the determinant, or `None`
/// when a pivot is at most `rel` times the largest entry.
#[allow(
    clippy::many_single_char_names,
    reason = "matrix code in the textbook notation (n, m, i, j, k)"
)]
fn factor(a: &mut [f64], n: usize, rel: f64, pivots: &mut [usize]) -> Option<f64> {
    debug_assert_eq!(a.len(), n * n);
    let mut sign = 1.0;
    let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(1e-300);
    for col in 0..n {
        let (piv, best) = (col..n)
            .map(|r| (r, a[r * n + col].abs()))
            .fold((col, -1.0), |acc, x| if x.1 > acc.1 { x } else { acc });
        if best <= rel * scale {
            return None;
        }
        pivots[col] = piv;
        if piv != col {
            let (top, bottom) = a.split_at_mut(piv * n);
            top[col * n..(col + 1) * n].swap_with_slice(&mut bottom[..n]);
            sign = -sign;
        }
        let d = a[col * n + col];
        if d < 0.0 {
            sign = -sign;
        }
        let (top, rest) = a.split_at_mut((col + 1) * n);
        let pivot = &top[col * n + col + 1..];
        for row in rest.chunks_exact_mut(n) {
            let f = row[col] / d;
            row[col] = f;
            if f != 0.0 {
                for (x, &p) in row[col + 1..].iter_mut().zip(pivot) {
                    *x -= f * p;
                }
            }
        }
    }
    Some(sign)
}

/// Solves `a x = b` in place with the factors of [`factor`].
fn substitute(lu: &[f64], pivots: &[usize], b: &mut [f64]) {
    let n = pivots.len();
    for (col, &p) in pivots.iter().enumerate() {
        b.swap(col, p);
    }
    // forward: row by row, each row's subtractions in column order (the arithmetic of
    // eliminating column by column), skipping zeros
    for r in 1..n {
        let (done, rest) = b.split_at_mut(r);
        let mut acc = rest[0];
        for (&l, &x) in lu[r * n..r * n + r].iter().zip(done.iter()) {
            if x != 0.0 {
                acc -= l * x;
            }
        }
        rest[0] = acc;
    }
    for col in (0..n).rev() {
        let row = &lu[col * n + col + 1..(col + 1) * n];
        let s = b[col]
            - row
                .iter()
                .zip(&b[col + 1..])
                .map(|(x, y)| x * y)
                .sum::<f64>();
        b[col] = s / lu[col * n + col];
    }
}

/// An LU factorisation of a square matrix, kept to solve several right-hand sides.
#[derive(Debug, Clone, Default)]
pub(crate) struct Lu {
    factors: Vec<f64>,
    pivots: Vec<usize>,
    sign: f64,
}

impl Lu {
    /// Factors the `n × n` row-major `a`; `None` if it is (numerically) singular, as
    /// [`solve_signed`] says.
    pub(crate) fn new(mut a: Vec<f64>, n: usize) -> Option<Self> {
        let mut pivots = vec![0; n];
        let sign = factor(&mut a, n, 1e-11, &mut pivots)?;
        Some(Self {
            factors: a,
            pivots,
            sign,
        })
    }

    /// The order `n` of the matrix.
    pub(crate) fn len(&self) -> usize {
        self.pivots.len()
    }

    /// The sign of the determinant (±1).
    pub(crate) fn sign(&self) -> f64 {
        self.sign
    }

    /// Solves `a x = b` in place.
    pub(crate) fn solve(&self, b: &mut [f64]) {
        substitute(&self.factors, &self.pivots, b);
    }

    /// Factors the `n × n` row-major matrix of `entries` in place of this one, in its
    /// buffers (as [`Lu::new`]); `None`, the factors then void, if it is singular.
    pub(crate) fn refactor(&mut self, n: usize, entries: impl Iterator<Item = f64>) -> Option<()> {
        self.factors.clear();
        self.factors.extend(entries);
        debug_assert_eq!(self.factors.len(), n * n);
        self.pivots.clear();
        self.pivots.resize(n, 0);
        self.sign = factor(&mut self.factors, n, 1e-11, &mut self.pivots)?;
        Some(())
    }

    /// Solves `a x = b` in place for every column `b` of the row-major `len() × width`
    /// matrix `y`, with `acc` (`width` entries) as scratch: per column the operations
    /// of [`Lu::solve`], in the same order (so the same results, bit for bit), run
    /// across the columns, whose inner loops then vectorise.
    pub(crate) fn solve_columns(&self, y: &mut [f64], width: usize, acc: &mut Vec<f64>) {
        let n = self.len();
        debug_assert_eq!(y.len(), n * width);
        for (col, &p) in self.pivots.iter().enumerate() {
            if p != col {
                let (top, bottom) = y.split_at_mut(p * width);
                top[col * width..(col + 1) * width].swap_with_slice(&mut bottom[..width]);
            }
        }
        // forward: row r less L[r][p] times row p, p in order, where that entry is
        // nonzero (`substitute` skips the zeros: a − (+0) = a, bit for bit)
        for r in 1..n {
            let (done, rest) = y.split_at_mut(r * width);
            let l = &self.factors[r * n..r * n + r];
            for_column_blocks(&mut rest[..width], |c, a: &mut [f64]| {
                for (p, &l) in l.iter().enumerate() {
                    let src = &done[p * width + c..p * width + c + a.len()];
                    for (a, &x) in a.iter_mut().zip(src) {
                        *a -= if x == 0.0 { 0.0 } else { l * x };
                    }
                }
            });
        }
        // backward: each row less its sum of U[c][i] times row i (i ascending, from −0,
        // as `Iterator::sum`), over the diagonal
        acc.clear();
        acc.resize(width, 0.0);
        for col in (0..n).rev() {
            acc.fill(-0.0);
            let (head, tail) = y.split_at_mut((col + 1) * width);
            let urow = &self.factors[col * n + col + 1..(col + 1) * n];
            axpy_rows(acc, tail, urow);
            let d = self.factors[col * n + col];
            for (b, &s) in head[col * width..].iter_mut().zip(acc.iter()) {
                *b = (*b - s) / d;
            }
        }
    }
}

/// Columns held together in [`for_column_blocks`] (in registers: 4 × 2 lanes).
const BLOCK: usize = 8;

/// Calls `f(c, block)` with the consecutive blocks of `row` (of [`BLOCK`] entries, the
/// last shorter), `c` the first column of each: a kernel that updates a row of sums from
/// several rows then keeps the block's sums in registers across them.
fn for_column_blocks(row: &mut [f64], mut f: impl FnMut(usize, &mut [f64])) {
    let mut c = 0;
    let mut blocks = row.chunks_exact_mut(BLOCK);
    for block in &mut blocks {
        let mut a = [0.0; BLOCK];
        a.copy_from_slice(block);
        f(c, &mut a);
        block.copy_from_slice(&a);
        c += BLOCK;
    }
    let rest = blocks.into_remainder();
    if !rest.is_empty() {
        f(c, rest);
    }
}

/// `acc[c] += coef[p] · rows[p · w + c]` for `p` in order, every column `c` (`w` =
/// `acc.len()`, `rows` at least `coef.len()` rows of `w`): per column the sum of
/// `a += f · v` terms in the order of `coef`, the columns in register blocks.
pub(crate) fn axpy_rows(acc: &mut [f64], rows: &[f64], coef: &[f64]) {
    let w = acc.len();
    for_column_blocks(acc, |c, a| {
        for (p, &f) in coef.iter().enumerate() {
            let src = &rows[p * w + c..p * w + c + a.len()];
            for (a, &v) in a.iter_mut().zip(src) {
                *a += f * v;
            }
        }
    });
}

/// The steps of Broyden's method since the last factorisation `B₀` of the Jacobian,
/// which stand for its "good" rank-one updates `B_{k+1} = B_k + F_{k+1} s_kᵀ / |s_k|²`
/// (full steps, so `B_k s_k = −F_k`): by Sherman and Morrison's formula the next step
/// `−B_{k+1}⁻¹ F_{k+1}` follows from `u = −B₀⁻¹ F_{k+1}` in O(k · n) (Kelley 1995, §7.3).
#[derive(Debug, Default)]
pub(crate) struct Broyden {
    /// the steps `s_0, …, s_k` and their squared norms
    steps: Vec<(Vec<f64>, f64)>,
}

impl Broyden {
    /// Forgets the steps (a new `B₀`).
    pub(crate) fn clear(&mut self) {
        self.steps.clear();
    }

    /// Turns `u = −B₀⁻¹ F` (at the point the last step reached) into the next step and
    /// records it; `None` if the update is singular.
    pub(crate) fn step(&mut self, u: &mut [f64]) -> Option<()> {
        // B_{j+1}⁻¹ v = B_j⁻¹ v + s_{j+1} (s_jᵀ B_j⁻¹ v) / |s_j|²
        for w in self.steps.windows(2) {
            let ((sj, nj), (sk, _)) = (&w[0], &w[1]);
            let f = dot(sj, u) / nj;
            for (x, &v) in u.iter_mut().zip(sk) {
                *x += f * v;
            }
        }
        if let Some((sk, nk)) = self.steps.last() {
            let denominator = 1.0 - dot(sk, u) / nk;
            if denominator.abs() < 1e-12 || !denominator.is_finite() {
                return None;
            }
            for x in u.iter_mut() {
                *x /= denominator;
            }
        }
        let nu = dot(u, u);
        if nu > 0.0 {
            self.steps.push((u.to_vec(), nu));
        }
        Some(())
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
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

/// The minimum-norm least-squares solution `x = A⁺ b` of `a x = b` for the `n × n`
/// row-major `a` (square, possibly singular), by the one-sided Jacobi singular value
/// decomposition (Hestenes): the columns of `a V` are made orthogonal by plane rotations,
/// so `a V = U Σ`, and `x = Σ_k v_k (u_k · b) / σ_k` over the singular values `σ_k`
/// above `rel` times the largest (the others count as zero: their directions are the
/// null space, along which `x` does not move). `b` becomes `x`. `None` if an entry is not
/// finite or every singular value is zero.
#[allow(
    clippy::many_single_char_names,
    reason = "matrix code in the textbook notation (n, p, q, c, s, t)"
)]
pub(crate) fn solve_min_norm(a: &[f64], b: &mut [f64], n: usize, rel: f64) -> Option<()> {
    debug_assert_eq!(a.len(), n * n);
    debug_assert_eq!(b.len(), n);
    if a.iter().chain(b.iter()).any(|x| !x.is_finite()) {
        return None;
    }
    // column-major copies: u[c * n + r] = a[r][c], v = I
    let mut u: Vec<f64> = (0..n * n).map(|i| a[(i % n) * n + i / n]).collect();
    let mut v = vec![0.0; n * n];
    for c in 0..n {
        v[c * n + c] = 1.0;
    }
    let rotate = |m: &mut [f64], p: usize, q: usize, c: f64, s: f64| {
        for r in 0..n {
            let (x, y) = (m[p * n + r], m[q * n + r]);
            m[p * n + r] = c * x - s * y;
            m[q * n + r] = s * x + c * y;
        }
    };
    for _sweep in 0..60 {
        let mut rotated = false;
        for p in 0..n {
            for q in p + 1..n {
                let (up, uq) = (&u[p * n..p * n + n], &u[q * n..q * n + n]);
                let (alpha, beta, gamma) = (dot(up, up), dot(uq, uq), dot(up, uq));
                if gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt() || gamma == 0.0 {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + zeta.mul_add(zeta, 1.0).sqrt());
                let c = 1.0 / t.mul_add(t, 1.0).sqrt();
                let s = c * t;
                rotate(&mut u, p, q, c, s);
                rotate(&mut v, p, q, c, s);
            }
        }
        if !rotated {
            break;
        }
    }
    let sq: Vec<f64> = (0..n)
        .map(|c| dot(&u[c * n..c * n + n], &u[c * n..c * n + n]))
        .collect();
    let largest = sq.iter().copied().fold(0.0, f64::max);
    if largest <= 0.0 {
        return None;
    }
    let mut x = vec![0.0; n];
    for c in (0..n).filter(|&c| sq[c] > rel * rel * largest) {
        // v_c (u_c · b) / σ_c with u_c = (a V)_c / σ_c
        let f = dot(&u[c * n..c * n + n], b) / sq[c];
        for (xi, vi) in x.iter_mut().zip(&v[c * n..c * n + n]) {
            *xi += f * vi;
        }
    }
    b.copy_from_slice(&x);
    Some(())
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
    fn an_lu_factorisation_solves_several_right_hand_sides() {
        let a = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 2.0, 0.0, 3.0];
        let lu = Lu::new(a.clone(), 3).unwrap();
        for b in [[1.0, 2.0, 3.0], [-1.0, 0.5, 4.0]] {
            let mut x = b;
            lu.solve(&mut x);
            for r in 0..3 {
                let ax: f64 = (0..3).map(|c| a[r * 3 + c] * x[c]).sum();
                assert!((ax - b[r]).abs() < 1e-14, "{ax} {}", b[r]);
            }
        }
        // det = 0·(3 − 0) − 2·(3 − 0) + 1·(0 − 2) = −8
        assert_eq!(lu.sign(), -1.0);
        assert!(Lu::new(vec![1.0, 2.0, 2.0, 4.0], 2).is_none());
    }

    #[test]
    fn solving_columns_at_once_is_solving_each_bit_for_bit() {
        // a 5 × 5 matrix with zeros (pivoting, skipped entries) and 7 right-hand sides,
        // some unit vectors and negative zeros
        let a: Vec<f64> = (0..25)
            .map(|i| {
                if i % 7 == 3 {
                    0.0
                } else {
                    f64::from((i * 37 % 11) as u8) - 4.5
                }
            })
            .collect();
        let mut lu = Lu::default();
        lu.refactor(5, a.iter().copied()).unwrap();
        let width = 7;
        let mut y: Vec<f64> = (0..5 * width)
            .map(|i| match i % width {
                0 => f64::from(u8::from(i / width == 2)),
                1 => -0.0,
                _ => (i as f64).sin(),
            })
            .collect();
        let columns: Vec<Vec<f64>> = (0..width)
            .map(|c| {
                let mut b: Vec<f64> = (0..5).map(|r| y[r * width + c]).collect();
                lu.solve(&mut b);
                b
            })
            .collect();
        lu.solve_columns(&mut y, width, &mut Vec::new());
        for (c, b) in columns.iter().enumerate() {
            for r in 0..5 {
                assert_eq!(y[r * width + c].to_bits(), b[r].to_bits(), "{r} {c}");
            }
        }
    }

    #[test]
    fn inverts_and_detects_singular() {
        let inv = invert(&[2.0, 1.0, 1.0, 3.0], 2).unwrap();
        let want = [0.6, -0.2, -0.2, 0.4];
        assert!(inv.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-15));
        assert!(invert(&[1.0, 2.0, 2.0, 4.0], 2).is_none());
    }

    #[test]
    fn the_min_norm_solution_of_a_singular_system() {
        // rank 1: x + y = 2 (twice); the least-norm solution is (1, 1)
        let mut b = vec![2.0, 4.0];
        solve_min_norm(&[1.0, 1.0, 2.0, 2.0], &mut b, 2, 1e-10).unwrap();
        assert!(
            (b[0] - 1.0).abs() < 1e-14 && (b[1] - 1.0).abs() < 1e-14,
            "{b:?}"
        );
        // a regular system: the solution itself
        let mut b = vec![3.0, 5.0];
        solve_min_norm(&[2.0, 1.0, 1.0, 3.0], &mut b, 2, 1e-10).unwrap();
        assert!(
            (b[0] - 0.8).abs() < 1e-14 && (b[1] - 1.4).abs() < 1e-14,
            "{b:?}"
        );
        // rank 2 in 3 × 3 with b in the range: A x = b, x orthogonal to the null space
        let a = [1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 2.0];
        let mut x = vec![1.0, 2.0, 3.0];
        solve_min_norm(&a, &mut x, 3, 1e-10).unwrap();
        let ax: Vec<f64> = (0..3)
            .map(|r| (0..3).map(|c| a[r * 3 + c] * x[c]).sum())
            .collect();
        assert!(
            ax.iter()
                .zip([1.0, 2.0, 3.0])
                .all(|(p, q)| (p - q).abs() < 1e-13),
            "{ax:?}"
        );
        // null space spanned by (1, 1, -1)
        assert!((x[0] + x[1] - x[2]).abs() < 1e-13, "{x:?}");
        assert!(solve_min_norm(&[0.0; 4], &mut [1.0, 1.0], 2, 1e-10).is_none());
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
