//! Lemke's complementary pivoting algorithm for the linear complementarity problem, and
//! the polymatrix games of `ipa` solved with it.

use super::tableau::Tableau;

/// Lemke's algorithm with covering vector `d > 0` on the LCP
/// `w = q + M z ≥ 0, z ≥ 0, wᵀz = 0` for a row-major `n × n` matrix `M`; the
/// lexicographic ratio test (right-hand side `q − (ε, ε², …)`) keeps degenerate problems
/// from cycling. `Some(z)` when the artificial variable leaves the basis within
/// `max_pivots` pivots; `None` on ray termination, on the pivot budget, or on a
/// numerically failed ratio test. With `M` copositive-plus and the problem feasible
/// (the polymatrix LCPs below), there is no ray termination (Eaves 1971).
pub(crate) fn lemke(
    m: &[f64],
    q: &[f64],
    d: &[f64],
    n: usize,
    max_pivots: usize,
) -> Option<Vec<f64>> {
    debug_assert_eq!(m.len(), n * n);
    if q.iter().all(|&x| x >= 0.0) {
        return Some(vec![0.0; n]);
    }
    // labels: w_i = i, z_i = n + i, z0 = 2n
    let vars = 2 * n + 1;
    let width = vars + 1;
    let mut data = vec![0.0; n * width];
    for i in 0..n {
        let row = &mut data[i * width..(i + 1) * width];
        row[i] = 1.0;
        for j in 0..n {
            row[n + j] = -m[i * n + j];
        }
        row[2 * n] = -d[i];
        row[vars] = q[i];
    }
    let mut tab = Tableau {
        data,
        rows: n,
        vars,
        basis: (0..n).collect(),
        slack: (0..n).collect(),
    };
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
    let mut leaving = tab.basis[r];
    tab.pivot(r, 2 * n);
    for _ in 0..max_pivots {
        let entering = if leaving < n {
            leaving + n
        } else {
            leaving - n
        };
        let r = tab.ratio_row(entering)?;
        leaving = tab.basis[r];
        tab.pivot(r, entering);
        if leaving == 2 * n {
            return Some((0..n).map(|j| tab.value(n + j).max(0.0)).collect());
        }
    }
    None
}

/// An equilibrium of the polymatrix game whose player `i` pays, for strategy `a` against
/// the others' mixed strategies `τ`,
/// `cost_i(a) = Σ_{j≠i} Σ_b pair[i][j][a·k_j + b] τ_j(b) + constant[i][a]`, by Lemke's algorithm on the LCP of Miller and Zucker (1991):
/// unknowns `τ` and one value `u_i` per player, `w_ia = cost_i(a) − u_i ≥ 0`,
/// `Σ_a τ_i(a) − 1 ≥ 0`, complementary to `τ` and `u`. The constant goes into the
/// diagonal block (`constant[i][a]` against every `τ_i(b)`) and a shift `K` into every
/// block, which changes no equilibrium since every `τ_j` sums to 1 at a solution, and
/// makes every block positive
/// — so `M` is copositive-plus and Lemke's algorithm ends at a solution. `covering` is
/// the covering vector on the `τ` rows (the `u` rows get 1). `None` if pivoting failed.
pub(crate) fn polymatrix_equilibrium(
    actions: &[usize],
    pair: &[Vec<Vec<f64>>],
    constant: &[Vec<f64>],
    covering: &[f64],
    max_pivots: usize,
) -> Option<Vec<Vec<f64>>> {
    let players = actions.len();
    let mut offsets = Vec::with_capacity(players);
    let mut total = 0;
    for &k in actions {
        offsets.push(total);
        total += k;
    }
    let entry = |i: usize, j: usize, a: usize, b: usize| {
        if i == j {
            constant[i][a]
        } else {
            pair[i][j][a * actions[j] + b]
        }
    };
    // the smallest entry of a block, to shift every block to at least 1
    let mut low = f64::INFINITY;
    for i in 0..players {
        for j in 0..players {
            for a in 0..actions[i] {
                for b in 0..actions[j] {
                    low = low.min(entry(i, j, a, b));
                }
            }
        }
    }
    if !low.is_finite() {
        return None;
    }
    let shift = 1.0 - low.min(0.0);
    let n = total + players;
    let mut m = vec![0.0; n * n];
    for i in 0..players {
        for a in 0..actions[i] {
            let row = offsets[i] + a;
            for j in 0..players {
                for b in 0..actions[j] {
                    m[row * n + offsets[j] + b] = entry(i, j, a, b) + shift;
                }
            }
            m[row * n + total + i] = -1.0;
            m[(total + i) * n + row] = 1.0;
        }
    }
    let mut q = vec![0.0; n];
    let mut d = vec![1.0; n];
    for i in 0..players {
        q[total + i] = -1.0;
    }
    d[..total].copy_from_slice(covering);
    let z = lemke(&m, &q, &d, n, max_pivots)?;
    (0..players)
        .map(|i| {
            let row = &z[offsets[i]..offsets[i] + actions[i]];
            let s: f64 = row.iter().sum();
            (s > 0.0 && s.is_finite()).then(|| row.iter().map(|x| x / s).collect())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lemke_solves_a_small_lcp() {
        // M = [[2, 1], [1, 2]], q = (-5, -6): z = (4/3, 7/3), w = 0
        let z = lemke(&[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0], &[1.0, 1.0], 2, 100).unwrap();
        assert!(
            (z[0] - 4.0 / 3.0).abs() < 1e-12 && (z[1] - 7.0 / 3.0).abs() < 1e-12,
            "{z:?}"
        );
        assert_eq!(lemke(&[1.0], &[2.0], &[1.0], 1, 10), Some(vec![0.0]));
    }

    #[test]
    fn matching_pennies_as_a_polymatrix_game() {
        // player 0 pays 1 on a mismatch, player 1 on a match
        let pair = vec![
            vec![vec![], vec![0.0, 1.0, 1.0, 0.0]],
            vec![vec![1.0, 0.0, 0.0, 1.0], vec![]],
        ];
        let constant = vec![vec![0.0; 2]; 2];
        let t = polymatrix_equilibrium(&[2, 2], &pair, &constant, &[1.0; 4], 100).unwrap();
        for s in &t {
            assert!((s[0] - 0.5).abs() < 1e-12, "{t:?}");
        }
    }
}
