//! Rectangular min-cost assignment (Hungarian method, shortest augmenting paths).

use crate::error::Error;

/// An optimal assignment of rows to distinct columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// `column_of_row[r]` is the column assigned to row `r`; all distinct.
    pub column_of_row: Vec<usize>,
    /// Total cost `Σ_r cost(r, column_of_row[r])`.
    pub cost: f64,
}

/// Assigns each of `rows` rows to a distinct column of a `rows × cols` cost matrix
/// (row-major, `costs[r * cols + c]`) at minimum total cost. Needs `rows <= cols`.
///
/// This is the Hungarian method in its shortest-augmenting-path form (Kuhn–Munkres with
/// potentials, as in Jonker–Volgenant's augmentation): rows are added one at a time, each
/// by a Dijkstra-like search on reduced costs.
///
/// # Errors
///
/// [`Error::AssignmentShape`] if `rows > cols`, [`Error::LengthMismatch`] if
/// `costs.len() != rows * cols`, [`Error::NonFinite`] for NaN or infinite costs.
///
/// # Examples
///
/// ```
/// use sweep_game::algo::min_cost_assignment;
/// let a = min_cost_assignment(&[4.0, 1.0, 3.0,
///                               2.0, 0.0, 5.0], 2, 3)?;
/// assert_eq!(a.column_of_row, vec![1, 0]);
/// assert_eq!(a.cost, 3.0);
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// O(rows² · cols) time, O(rows + cols) extra memory.
pub fn min_cost_assignment(costs: &[f64], rows: usize, cols: usize) -> Result<Assignment, Error> {
    if rows > cols {
        return Err(Error::AssignmentShape { rows, cols });
    }
    let expected = rows.checked_mul(cols).ok_or_else(|| Error::TooLarge {
        reason: format!("{rows} × {cols} matrix"),
    })?;
    if costs.len() != expected {
        return Err(Error::LengthMismatch {
            what: "assignment cost matrix",
            expected,
            got: costs.len(),
        });
    }
    if costs.iter().any(|c| !c.is_finite()) {
        return Err(Error::NonFinite {
            what: "an assignment cost",
        });
    }
    // 1-based potentials; column 0 is a virtual start column.
    let mut u = vec![0.0_f64; rows + 1];
    let mut v = vec![0.0_f64; cols + 1];
    let mut row_of_col = vec![0_usize; cols + 1];
    let mut way = vec![0_usize; cols + 1];
    let mut minv = vec![0.0_f64; cols + 1];
    let mut used = vec![false; cols + 1];
    for i in 1..=rows {
        row_of_col[0] = i;
        let mut j0 = 0;
        minv.fill(f64::INFINITY);
        used.fill(false);
        loop {
            used[j0] = true;
            let i0 = row_of_col[j0];
            let row = &costs[(i0 - 1) * cols..i0 * cols];
            let mut delta = f64::INFINITY;
            let mut j1 = 0;
            for j in 1..=cols {
                if !used[j] {
                    let cur = row[j - 1] - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=cols {
                if used[j] {
                    u[row_of_col[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if row_of_col[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            row_of_col[j0] = row_of_col[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut column_of_row = vec![0; rows];
    for j in 1..=cols {
        if row_of_col[j] != 0 {
            column_of_row[row_of_col[j] - 1] = j - 1;
        }
    }
    let cost = column_of_row
        .iter()
        .enumerate()
        .map(|(r, &c)| costs[r * cols + c])
        .sum();
    Ok(Assignment {
        column_of_row,
        cost,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute(costs: &[f64], rows: usize, cols: usize) -> f64 {
        fn rec(r: usize, rows: usize, cols: usize, costs: &[f64], used: &mut [bool]) -> f64 {
            if r == rows {
                return 0.0;
            }
            let mut best = f64::INFINITY;
            for c in 0..cols {
                if !used[c] {
                    used[c] = true;
                    best = best.min(costs[r * cols + c] + rec(r + 1, rows, cols, costs, used));
                    used[c] = false;
                }
            }
            best
        }
        rec(0, rows, cols, costs, &mut vec![false; cols])
    }

    #[test]
    fn errors() {
        assert_eq!(
            min_cost_assignment(&[0.0; 6], 3, 2),
            Err(Error::AssignmentShape { rows: 3, cols: 2 })
        );
        assert!(matches!(
            min_cost_assignment(&[0.0; 5], 2, 3),
            Err(Error::LengthMismatch { .. })
        ));
        assert!(matches!(
            min_cost_assignment(&[0.0, f64::NAN], 1, 2),
            Err(Error::NonFinite { .. })
        ));
        assert_eq!(min_cost_assignment(&[], 0, 3).unwrap().cost, 0.0);
    }

    proptest! {
        #![proptest_config(proptest::test_runner::Config {
            rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_2026),
            ..proptest::test_runner::Config::default()
        })]

        #[test]
        fn matches_brute_force(
            (rows, cols, costs) in (1usize..=5, 0usize..=3).prop_flat_map(|(r, extra)| {
                let c = r + extra;
                (Just(r), Just(c), proptest::collection::vec(-50.0f64..50.0, r * c))
            })
        ) {
            let a = min_cost_assignment(&costs, rows, cols).unwrap();
            let mut seen = vec![false; cols];
            for &c in &a.column_of_row {
                prop_assert!(!seen[c]);
                seen[c] = true;
            }
            let b = brute(&costs, rows, cols);
            prop_assert!((a.cost - b).abs() <= 1e-9 * (1.0 + b.abs()), "{} vs {}", a.cost, b);
        }

        #[test]
        fn matches_brute_force_on_integer_ties(
            (rows, cols, costs) in (1usize..=5, 0usize..=2).prop_flat_map(|(r, extra)| {
                let c = r + extra;
                (Just(r), Just(c), proptest::collection::vec((0i32..4).prop_map(f64::from), r * c))
            })
        ) {
            let a = min_cost_assignment(&costs, rows, cols).unwrap();
            prop_assert_eq!(a.cost, brute(&costs, rows, cols));
        }
    }
}
