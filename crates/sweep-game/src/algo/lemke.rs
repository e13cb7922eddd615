//! Lemke's complementary pivoting algorithm for the linear complementarity problem, and
//! the polymatrix games of `ipa` solved with it.

use super::linalg;
use super::tableau::CompactTableau;

/// Lemke's algorithm with covering vector `d > 0` on the LCP
/// `w = q + M z ≥ 0, z ≥ 0, wᵀz = 0` for a row-major `n × n` matrix `M`; the
/// lexicographic ratio test (right-hand side `q − (ε, ε², …)`) keeps degenerate problems
/// from cycling. `Some((z, basis))` when the artificial variable leaves the basis within
/// `max_pivots` pivots, with the labels of the final complementary basis (`w_i = i`,
/// `z_i = n + i`, one per row); `None` on ray termination, on the pivot budget, or on a
/// numerically failed ratio test. With `M` copositive-plus and the problem feasible
/// (the polymatrix LCPs below), there is no ray termination (Eaves 1971).
pub(crate) fn lemke(
    m: &[f64],
    q: &[f64],
    d: &[f64],
    n: usize,
    max_pivots: usize,
) -> Option<(Vec<f64>, Vec<usize>)> {
    debug_assert_eq!(m.len(), n * n);
    if q.iter().all(|&x| x >= 0.0) {
        return Some((vec![0.0; n], (0..n).collect()));
    }
    // labels: w_i = i, z_i = n + i, z0 = 2n; the tableau w − M z − d z0 = q, compact
    // (w basic): the columns of z and z0
    let mut data = Vec::with_capacity(n * (n + 2));
    for i in 0..n {
        data.extend(m[i * n..(i + 1) * n].iter().map(|v| -v));
        data.extend([-d[i], q[i]]);
    }
    let mut tab = CompactTableau::new(data, (n..=2 * n).collect());
    // z0 enters; the row of the largest −q_i / d_i leaves (the first on a tie: the
    // lexicographic rule of the perturbation −(ε, ε², …))
    let mut r = 0;
    let mut best = f64::NEG_INFINITY;
    for i in 0..n {
        let v = -q[i] / d[i];
        if v > best + 1e-12 * (1.0 + v.abs()) {
            (r, best) = (i, v);
        }
    }
    let mut leaving = tab.pivot(r, 2 * n)?;
    for _ in 0..max_pivots {
        let entering = if leaving < n {
            leaving + n
        } else {
            leaving - n
        };
        let r = tab.ratio_row(entering)?;
        leaving = tab.pivot(r, entering)?;
        if leaving == 2 * n {
            let z = (0..n).map(|j| tab.value(n + j).max(0.0)).collect();
            return Some((z, tab.basis));
        }
    }
    None
}

/// The solution `z` of the LCP `w = q + M z ≥ 0, z ≥ 0, wᵀz = 0` in the complementary
/// basis `basis` (labels as [`lemke`]'s: `w_i = i`, `z_i = n + i`), when that basis is
/// nonsingular and its basic solution is feasible (every basic variable ≥ 0 up to
/// rounding); `None` otherwise. One `n × n` solve (in the buffers `a`, `x`) instead of
/// Lemke's path: the warm start of a sequence of nearby problems.
fn basic_solution(
    m: &[f64],
    q: &[f64],
    n: usize,
    basis: &[usize],
    a: &mut Vec<f64>,
    x: &mut Vec<f64>,
) -> Option<Vec<f64>> {
    if basis.len() != n {
        return None;
    }
    // the columns of `w − M z = q`: `e_i` for `w_i`, `−M e_j` for `z_j`
    a.clear();
    a.resize(n * n, 0.0);
    for (c, &label) in basis.iter().enumerate() {
        for r in 0..n {
            a[r * n + c] = if label < n {
                f64::from(u8::from(r == label))
            } else {
                -m[r * n + label - n]
            };
        }
    }
    x.clear();
    x.extend_from_slice(q);
    linalg::solve(a, x, n)?;
    let tol = 1e-12 * (1.0 + x.iter().fold(0.0_f64, |s, v| s.max(v.abs())));
    if x.iter().any(|&v| !v.is_finite() || v < -tol) {
        return None;
    }
    let mut z = vec![0.0; n];
    for (c, &label) in basis.iter().enumerate() {
        if label >= n {
            z[label - n] = x[c].max(0.0);
        }
    }
    Some(z)
}

/// The linear complementarity problem of a polymatrix game, with its buffers kept
/// between the calls of [`PolymatrixLcp::equilibrium`] (a method's hot loop then
/// allocates little).
#[derive(Debug, Clone, Default)]
pub(crate) struct PolymatrixLcp {
    m: Vec<f64>,
    q: Vec<f64>,
    d: Vec<f64>,
    a: Vec<f64>,
    x: Vec<f64>,
}

impl PolymatrixLcp {
    /// An equilibrium of the polymatrix game whose player `i` pays, for strategy `a`
    /// against the others' mixed strategies `τ`,
    /// `cost_i(a) = Σ_{j≠i} Σ_b pair(i, j)[a·k_j + b] τ_j(b) + constant(i, a)`, by
    /// Lemke's algorithm on the LCP of Miller and Zucker (1991): unknowns `τ` and one
    /// value `u_i` per player, `w_ia = cost_i(a) − u_i ≥ 0`, `Σ_a τ_i(a) − 1 ≥ 0`,
    /// complementary to `τ` and `u`. The constant goes into the diagonal block
    /// (`constant(i, a)` against every `τ_i(b)`) and a shift `K` into every block, which
    /// changes no equilibrium since every `τ_j` sums to 1 at a solution, and makes every
    /// block positive — so `M` is copositive-plus and Lemke's algorithm ends at a
    /// solution. `covering` is the covering vector on the `τ` rows (the `u` rows get 1).
    /// `None` if pivoting failed.
    ///
    /// `warm` is a complementary basis returned by an earlier call on a game of the same
    /// shape: when it is still feasible for this game its solution is returned without
    /// pivoting (the equilibrium with the same supports and binding constraints),
    /// otherwise Lemke's algorithm starts cold. The basis of the equilibrium comes back
    /// with it.
    pub(crate) fn equilibrium<'p>(
        &mut self,
        actions: &[usize],
        pair: impl Fn(usize, usize) -> &'p [f64],
        constant: impl Fn(usize, usize) -> f64,
        covering: &[f64],
        max_pivots: usize,
        warm: Option<&[usize]>,
    ) -> Option<(Vec<Vec<f64>>, Vec<usize>)> {
        let players = actions.len();
        let mut offsets = Vec::with_capacity(players);
        let mut total = 0;
        for &k in actions {
            offsets.push(total);
            total += k;
        }
        // the smallest entry of a block, to shift every block to at least 1
        let mut low = f64::INFINITY;
        for (i, &k) in actions.iter().enumerate() {
            for a in 0..k {
                low = low.min(constant(i, a));
            }
            for j in (0..players).filter(|&j| j != i) {
                low = pair(i, j).iter().fold(low, |l, &v| l.min(v));
            }
        }
        if !low.is_finite() {
            return None;
        }
        let shift = 1.0 - low.min(0.0);
        let n = total + players;
        let m = &mut self.m;
        m.clear();
        m.resize(n * n, 0.0);
        for i in 0..players {
            for a in 0..actions[i] {
                let row = offsets[i] + a;
                let r = &mut m[row * n..(row + 1) * n];
                for j in 0..players {
                    let cols = &mut r[offsets[j]..offsets[j] + actions[j]];
                    if i == j {
                        cols.fill(constant(i, a) + shift);
                    } else {
                        let block = &pair(i, j)[a * actions[j]..(a + 1) * actions[j]];
                        for (dst, &v) in cols.iter_mut().zip(block) {
                            *dst = v + shift;
                        }
                    }
                }
                r[total + i] = -1.0;
                m[(total + i) * n + row] = 1.0;
            }
        }
        self.q.clear();
        self.q.resize(n, 0.0);
        self.q[total..].fill(-1.0);
        self.d.clear();
        self.d.extend_from_slice(covering);
        self.d.resize(n, 1.0);
        // each player's τ, normalised; `None` if a player's block is empty
        let strategies = |z: &[f64]| -> Option<Vec<Vec<f64>>> {
            (0..players)
                .map(|i| {
                    let row = &z[offsets[i]..offsets[i] + actions[i]];
                    let s: f64 = row.iter().sum();
                    (s > 0.0 && s.is_finite()).then(|| row.iter().map(|x| x / s).collect())
                })
                .collect()
        };
        if let Some(basis) = warm
            && let Some(z) = basic_solution(&self.m, &self.q, n, basis, &mut self.a, &mut self.x)
            && let Some(tau) = strategies(&z)
        {
            return Some((tau, basis.to_vec()));
        }
        let (z, basis) = lemke(&self.m, &self.q, &self.d, n, max_pivots)?;
        Some((strategies(&z)?, basis))
    }
}

/// [`PolymatrixLcp::equilibrium`] with the pair blocks `pair[i][j]` (empty for `j = i`)
/// and the constants `constant[i][a]` as nested vectors, in fresh buffers.
#[cfg(test)]
fn polymatrix_equilibrium(
    actions: &[usize],
    pair: &[Vec<Vec<f64>>],
    constant: &[Vec<f64>],
    covering: &[f64],
    max_pivots: usize,
    warm: Option<&[usize]>,
) -> Option<(Vec<Vec<f64>>, Vec<usize>)> {
    PolymatrixLcp::default().equilibrium(
        actions,
        |i, j| &pair[i][j],
        |i, a| constant[i][a],
        covering,
        max_pivots,
        warm,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lemke_solves_a_small_lcp() {
        // M = [[2, 1], [1, 2]], q = (-5, -6): z = (4/3, 7/3), w = 0
        let (z, basis) = lemke(&[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0], &[1.0, 1.0], 2, 100).unwrap();
        assert!(
            (z[0] - 4.0 / 3.0).abs() < 1e-12 && (z[1] - 7.0 / 3.0).abs() < 1e-12,
            "{z:?}"
        );
        let mut sorted = basis.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, vec![2, 3], "both z basic");
        assert_eq!(
            lemke(&[1.0], &[2.0], &[1.0], 1, 10),
            Some((vec![0.0], vec![0]))
        );
    }

    /// A two-player 2 × 2 game as a polymatrix game: `a` player 0's costs, `b` player 1's
    /// (row-major, own strategy first).
    fn two_by_two(a: [f64; 4], b: [f64; 4]) -> Vec<Vec<Vec<f64>>> {
        vec![vec![vec![], a.to_vec()], vec![b.to_vec(), vec![]]]
    }

    /// [`polymatrix_equilibrium`] on a 2 × 2 game with the covering vector 1.
    fn solve2(
        pair: &[Vec<Vec<f64>>],
        constant: &[Vec<f64>],
        max_pivots: usize,
        warm: Option<&[usize]>,
    ) -> (Vec<Vec<f64>>, Vec<usize>) {
        polymatrix_equilibrium(&[2, 2], pair, constant, &[1.0; 4], max_pivots, warm).unwrap()
    }

    #[test]
    fn matching_pennies_as_a_polymatrix_game() {
        // player 0 pays 1 on a mismatch, player 1 on a match
        let pair = two_by_two([0.0, 1.0, 1.0, 0.0], [1.0, 0.0, 0.0, 1.0]);
        let constant = vec![vec![0.0; 2]; 2];
        let (t, basis) = solve2(&pair, &constant, 100, None);
        for s in &t {
            assert!((s[0] - 0.5).abs() < 1e-12, "{t:?}");
        }
        // warm from its own basis: the same equilibrium, no pivots needed
        let (again, same) = solve2(&pair, &constant, 0, Some(&basis));
        assert_eq!(same, basis);
        for (s, t) in again.iter().zip(&t) {
            assert!((s[0] - t[0]).abs() < 1e-12, "{again:?}");
        }
    }

    #[test]
    fn an_infeasible_warm_basis_falls_back_to_the_cold_start() {
        // a pure coordination game: the basis of one equilibrium, warm-starting a game
        // whose payoffs moved so that equilibrium is gone, still gives an equilibrium
        let pair = two_by_two([0.0, 1.0, 1.0, 0.0], [0.0, 1.0, 1.0, 0.0]);
        let constant = vec![vec![0.0; 2]; 2];
        let (first, basis) = solve2(&pair, &constant, 100, None);
        assert!(
            first[0][0] > 1e-9,
            "not already the equilibrium below: {first:?}"
        );
        // player 0 now pays 2 for strategy 0 whatever player 1 does: only (1, 1) is left
        let moved = vec![vec![2.0, 0.0], vec![0.0; 2]];
        let (t, _) = solve2(&pair, &moved, 100, Some(&basis));
        assert!(t[0][1] > 1.0 - 1e-12 && t[1][1] > 1.0 - 1e-12, "{t:?}");
        // a basis of the wrong size is ignored
        let (u, _) = solve2(&pair, &moved, 100, Some(&[0]));
        assert_eq!(u, t);
    }
}
