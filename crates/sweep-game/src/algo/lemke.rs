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
/// (the polymatrix LCPs below), there is no ray termination (Eaves 1971). The tableau
/// is built in the buffers of `tab`.
pub(crate) fn lemke(
    m: &[f64],
    q: &[f64],
    d: &[f64],
    n: usize,
    max_pivots: usize,
    tab: &mut CompactTableau,
) -> Option<(Vec<f64>, Vec<usize>)> {
    debug_assert_eq!(m.len(), n * n);
    if q.iter().all(|&x| x >= 0.0) {
        return Some((vec![0.0; n], (0..n).collect()));
    }
    // labels: w_i = i, z_i = n + i, z0 = 2n; the tableau w − M z − d z0 = q, compact
    // (w basic): the columns of z and z0
    tab.reset(n, n + 1, |i, row| {
        for (dst, v) in row.iter_mut().zip(&m[i * n..(i + 1) * n]) {
            *dst = -v;
        }
        row[n] = -d[i];
        row[n + 1] = q[i];
    });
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
    let (z, _) = complementary_path(tab, n, r, max_pivots)?;
    Some((z, tab.basis.clone()))
}

/// Lemke's path on `tab` (labels as [`lemke`]'s, `z0 = 2n`) from `z0` entering at row
/// `r`, until `z0` leaves (then `z` and the pivots taken) or `max_pivots` pivots.
fn complementary_path(
    tab: &mut CompactTableau,
    n: usize,
    r: usize,
    max_pivots: usize,
) -> Option<(Vec<f64>, usize)> {
    let mut leaving = tab.pivot(r, 2 * n)?;
    for pivots in 0..max_pivots {
        let entering = if leaving < n {
            leaving + n
        } else {
            leaving - n
        };
        let r = tab.ratio_row(entering)?;
        leaving = tab.pivot(r, entering)?;
        if leaving == 2 * n {
            let mut z = vec![0.0; n];
            for (r, &label) in tab.basis.iter().enumerate() {
                if (n..2 * n).contains(&label) {
                    z[label - n] = tab.rhs(r).max(0.0);
                }
            }
            return Some((z, pivots + 2));
        }
    }
    None
}

/// Whether each index's `z_i` is basic in the complementary `basis` (labels as
/// [`lemke`]'s) into `in_s`, with `seen` as scratch; `None` if `basis` is not a
/// complementary basis of `n` rows.
fn complementary(
    basis: &[usize],
    n: usize,
    in_s: &mut Vec<bool>,
    seen: &mut Vec<bool>,
) -> Option<()> {
    if basis.len() != n {
        return None;
    }
    in_s.clear();
    in_s.resize(n, false);
    seen.clear();
    seen.resize(n, false);
    for &label in basis {
        let i = if label < n { label } else { label - n };
        if i >= n || seen[i] {
            return None;
        }
        seen[i] = true;
        in_s[i] = label >= n;
    }
    Some(())
}

/// The buffers of [`from_basis`], kept between the calls.
#[derive(Debug, Clone, Default)]
struct WarmScratch {
    in_s: Vec<bool>,
    seen: Vec<bool>,
    /// the indices whose `z_i` is basic
    s: Vec<usize>,
    /// `M_SS`, factored
    lu: linalg::Lu,
    /// `y_S` of the right-hand side
    ys: Vec<f64>,
    /// the basic variables' values
    b: Vec<f64>,
    /// `Y_S` of every column, `|S| × n` row-major
    y: Vec<f64>,
    /// row `i` of `M` restricted to `S`, and a row of sums
    m_is: Vec<f64>,
    acc: Vec<f64>,
}

/// The LCP `w = q + M z ≥ 0, z ≥ 0, wᵀz = 0` solved from the complementary basis
/// `basis` (labels as [`lemke`]'s) of an earlier, nearby problem: the warm start of a
/// sequence of such problems. With `S` the indices whose `z_i` is basic, `B` the basis
/// matrix and `M_SS` factored once, `B y = c` is `y_S = −M_SS⁻¹ c_S` on the z-basic
/// rows and `y_i = c_i + M_iS y_S` on the others.
///
/// When `basis` is still feasible (`B⁻¹ q ≥ 0` up to rounding) its solution is the
/// answer, without pivoting. Otherwise Lemke's path runs from `basis`: the tableau
/// brought into it (`B⁻¹` of every nonbasic column) with the covering vector `B·1`, so
/// that `z0`'s column is `−1` on every row and `z0` enters at the most negative basic
/// variable; where the problem moved little the path ends in a few pivots, at a
/// solution near the old one, where a cold start from the slack basis would take a
/// path of its own (about 1.4 pivots a row on 5×5×5 games) to whichever solution its
/// covering vector leads to. `Some((z, basis))`; `None` if `basis` is not
/// complementary, `M_SS` is singular, or the path does not end within `max_pivots`
/// (the caller then starts cold). The tableau is built in the buffers of `tab`, the
/// rest in those of `w`.
fn from_basis(
    (m, q, n): (&[f64], &[f64], usize),
    basis: &[usize],
    max_pivots: usize,
    tab: &mut CompactTableau,
    w: &mut WarmScratch,
) -> Option<(Vec<f64>, Vec<usize>)> {
    complementary(basis, n, &mut w.in_s, &mut w.seen)?;
    let in_s = &w.in_s;
    w.s.clear();
    w.s.extend((0..n).filter(|&i| in_s[i]));
    let s = &w.s;
    let k = s.len();
    if k > 0 {
        w.lu.refactor(
            k,
            s.iter().flat_map(|&r| s.iter().map(move |&c| m[r * n + c])),
        )?;
    }
    // y_S = −M_SS⁻¹ c_S of the right-hand side, then row r of y: y_S's entry for a
    // z-basic label, c_i + M_iS y_S for w_i basic
    w.ys.clear();
    w.ys.extend(s.iter().map(|&i| -q[i]));
    if k > 0 {
        w.lu.solve(&mut w.ys);
    }
    let ys = &w.ys;
    w.b.clear();
    w.b.extend(basis.iter().map(|&label| {
        if label < n {
            let row = &m[label * n..(label + 1) * n];
            q[label] + s.iter().zip(ys).map(|(&j, v)| row[j] * v).sum::<f64>()
        } else {
            ys[s.partition_point(|&j| j < label - n)]
        }
    }));
    let b = &w.b;
    let largest = b.iter().fold(0.0_f64, |l, v| l.max(v.abs()));
    if !largest.is_finite() {
        return None;
    }
    let z_of = |values: &[f64], basis: &[usize]| {
        let mut z = vec![0.0; n];
        for (&label, &v) in basis.iter().zip(values) {
            if (n..2 * n).contains(&label) {
                z[label - n] = v.max(0.0);
            }
        }
        z
    };
    // the row of the most negative basic variable (the first on a tie)
    let mut r = 0;
    let mut lowest = f64::INFINITY;
    for (row, &v) in b.iter().enumerate() {
        if v < lowest - 1e-12 * (1.0 + v.abs()) {
            (r, lowest) = (row, v);
        }
    }
    if lowest >= -1e-12 * (1.0 + largest) {
        return Some((z_of(b, basis), basis.to_vec()));
    }
    // nonbasic: w_i for i in S (column e_i), z_j for j not in S (column −M e_j), then
    // z0 (column −1 in this basis); b last. Y_S = −M_SS⁻¹ C_S of all of them at once
    // (row p of `y` for index s[p])
    w.y.clear();
    for &i in s {
        let mrow = &m[i * n..(i + 1) * n];
        w.y.extend((0..n).map(|col| {
            -if in_s[col] {
                f64::from(u8::from(i == col))
            } else {
                -mrow[col]
            }
        }));
    }
    if k > 0 {
        w.lu.solve_columns(&mut w.y, n, &mut w.acc);
    }
    let (y, m_is, acc) = (&w.y, &mut w.m_is, &mut w.acc);
    let width = n + 2;
    tab.reset_in_basis(
        basis,
        (0..n)
            .map(|i| if in_s[i] { i } else { n + i })
            .chain([2 * n]),
        |data| {
            data.resize(n * width, 0.0);
            for (r, row) in data.chunks_exact_mut(width).enumerate() {
                let label = basis[r];
                if label < n {
                    // c_i + M_iS y_S for every column at once (each sum over S in order,
                    // from −0, as `Iterator::sum`)
                    let mrow = &m[label * n..(label + 1) * n];
                    m_is.clear();
                    m_is.extend(s.iter().map(|&j| mrow[j]));
                    acc.clear();
                    acc.resize(n, -0.0);
                    linalg::axpy_rows(acc, y, m_is);
                    for (col, (dst, &a)) in row[..n].iter_mut().zip(acc.iter()).enumerate() {
                        *dst = if in_s[col] { 0.0 } else { -mrow[col] } + a;
                    }
                } else {
                    let p = s.partition_point(|&j| j < label - n);
                    row[..n].copy_from_slice(&y[p * n..(p + 1) * n]);
                }
                row[n] = -1.0;
                row[n + 1] = b[r];
            }
        },
    );
    let (z, _) = complementary_path(tab, n, r, max_pivots)?;
    Some((z, tab.basis.clone()))
}

/// The linear complementarity problem of a polymatrix game, with its buffers kept
/// between the calls of [`PolymatrixLcp::equilibrium`] (a method's hot loop then
/// allocates little).
#[derive(Debug, Clone, Default)]
pub(crate) struct PolymatrixLcp {
    m: Vec<f64>,
    q: Vec<f64>,
    d: Vec<f64>,
    tab: CompactTableau,
    warm: WarmScratch,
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
    /// otherwise Lemke's path runs from it (within ⌈3n / 2⌉ pivots, `n` the LCP's rows),
    /// and Lemke's algorithm starts cold only where that fails. The basis of the
    /// equilibrium comes back with it.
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
        // warm: the old basis's solution, or Lemke's path from it within 1.5 pivots a
        // row (a cold start takes about 1.4 a row on 5×5×5; with `ipa`'s Lyapunov step,
        // budgets of 0.34, 0.5, 0.67, 0.8, 1 and 2 a row measured worse or no better,
        // docs/validation.md)
        if let Some(basis) = warm
            && let Some((z, basis)) = from_basis(
                (&self.m, &self.q, n),
                basis,
                (3 * n).div_ceil(2),
                &mut self.tab,
                &mut self.warm,
            )
            && let Some(tau) = strategies(&z)
        {
            return Some((tau, basis));
        }
        let (z, basis) = lemke(&self.m, &self.q, &self.d, n, max_pivots, &mut self.tab)?;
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
        let (z, basis) = lemke(
            &[2.0, 1.0, 1.0, 2.0],
            &[-5.0, -6.0],
            &[1.0, 1.0],
            2,
            100,
            &mut CompactTableau::default(),
        )
        .unwrap();
        assert!(
            (z[0] - 4.0 / 3.0).abs() < 1e-12 && (z[1] - 7.0 / 3.0).abs() < 1e-12,
            "{z:?}"
        );
        let mut sorted = basis.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, vec![2, 3], "both z basic");
        assert_eq!(
            lemke(
                &[1.0],
                &[2.0],
                &[1.0],
                1,
                10,
                &mut CompactTableau::default()
            ),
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
    fn an_infeasible_warm_basis_still_gives_an_equilibrium() {
        // a pure coordination game: the basis of one equilibrium, warm-starting a game
        // whose payoffs moved so that equilibrium is gone, still gives an equilibrium
        // (by Lemke's path from that basis, or cold)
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

    /// `w = q + M z`, and whether `(z, w)` solves the LCP to `tol`.
    fn solves(m: &[f64], q: &[f64], z: &[f64], tol: f64) -> bool {
        let n = q.len();
        (0..n).all(|i| {
            let w = q[i] + (0..n).map(|j| m[i * n + j] * z[j]).sum::<f64>();
            z[i] >= -tol && w >= -tol && (z[i] * w).abs() <= tol
        })
    }

    #[test]
    fn lemkes_path_from_an_infeasible_basis_solves_the_moved_problem() {
        // random 3 × 3 × 3 polymatrix LCPs (Miller–Zucker, as `equilibrium` builds them),
        // solved cold; then every pair block moved a little: where the old basis is
        // infeasible, the path from it ends at a solution of the new problem
        let mut rng = crate::algo::liap::SplitMix(7);
        let actions = [3, 3, 3];
        let mut repaired = 0;
        for _ in 0..40 {
            let pair: Vec<Vec<Vec<f64>>> = (0..3)
                .map(|i| {
                    (0..3)
                        .map(|j| {
                            if i == j {
                                vec![]
                            } else {
                                (0..9).map(|_| rng.next_f64()).collect()
                            }
                        })
                        .collect()
                })
                .collect();
            let constant = vec![vec![0.0; 3]; 3];
            let mut lcp = PolymatrixLcp::default();
            let covering = [1.0; 9];
            let (_, basis) = lcp
                .equilibrium(
                    &actions,
                    |i, j| &pair[i][j],
                    |i, a| constant[i][a],
                    &covering,
                    1000,
                    None,
                )
                .unwrap();
            let moved: Vec<Vec<Vec<f64>>> = pair
                .iter()
                .map(|row| {
                    row.iter()
                        .map(|b| b.iter().map(|v| v + 0.2 * rng.next_f64()).collect())
                        .collect()
                })
                .collect();
            // the moved problem's LCP, built by a call that must not pivot (budget 0)
            let _ = lcp.equilibrium(
                &actions,
                |i, j| &moved[i][j],
                |i, a| constant[i][a],
                &covering,
                0,
                None,
            );
            let n = 12;
            let mut tab = CompactTableau::default();
            let mut w = WarmScratch::default();
            let problem = (&lcp.m[..], &lcp.q[..], n);
            if let Some((z, new_basis)) = from_basis(problem, &basis, n, &mut tab, &mut w) {
                assert!(solves(&lcp.m, &lcp.q, &z, 1e-9), "{z:?}");
                let (mut in_s, mut seen) = (Vec::new(), Vec::new());
                assert!(
                    complementary(&new_basis, n, &mut in_s, &mut seen).is_some(),
                    "{new_basis:?}"
                );
                if new_basis != basis {
                    repaired += 1;
                }
            }
        }
        assert!(
            repaired >= 5,
            "only {repaired} of 40 needed and took the path"
        );
    }
}
