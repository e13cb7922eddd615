//! A dense simplex tableau with the lexicographic ratio test, shared by the Lemke-type
//! pivoting methods (two-player Lemke–Howson and Lemke's algorithm for the polymatrix
//! games of `ipa`).

/// A simplex tableau `T z = rhs` over variables identified by label (0..n+m).
#[derive(Clone)]
pub(crate) struct Tableau {
    /// rows × (vars + 1); last column is the right-hand side.
    pub(crate) data: Vec<f64>,
    pub(crate) rows: usize,
    pub(crate) vars: usize,
    /// label of the basic variable of each row
    pub(crate) basis: Vec<usize>,
    /// labels of the initial (slack) basis, for the lexicographic ratio test
    pub(crate) slack: Vec<usize>,
}

impl Tableau {
    pub(crate) fn at(&self, r: usize, c: usize) -> f64 {
        self.data[r * (self.vars + 1) + c]
    }

    pub(crate) fn rhs(&self, r: usize) -> f64 {
        self.at(r, self.vars)
    }

    pub(crate) fn is_basic(&self, label: usize) -> bool {
        self.basis.contains(&label)
    }

    /// Leaving row for entering column `e`, as Gambit's `LemkeTableau::ExitIndex`: among
    /// rows with a positive pivot, the smallest ratio rhs / pivot; on a tie, for each slack
    /// column in label order, the largest ratio column / pivot (the lexicographic rule for
    /// the right-hand side `1 − (ε, ε², …)`).
    pub(crate) fn ratio_row(&self, e: usize) -> Option<usize> {
        let w = self.vars + 1;
        let data = &self.data[..self.rows * w];
        lexicographic_row(
            data,
            w,
            e,
            |r, k| self.at(r, self.slack[k]),
            self.slack.len(),
        )
    }

    #[allow(
        clippy::many_single_char_names,
        reason = "matrix code in the textbook notation (n, m, i, j, k)"
    )]
    pub(crate) fn pivot(&mut self, r: usize, e: usize) {
        let w = self.vars + 1;
        let (before, rest) = self.data.split_at_mut(r * w);
        let (row, after) = rest.split_at_mut(w);
        let p = row[e];
        for x in row.iter_mut() {
            *x /= p;
        }
        for other in before.chunks_exact_mut(w).chain(after.chunks_exact_mut(w)) {
            let f = other[e];
            if f != 0.0 {
                for (x, &y) in other.iter_mut().zip(row.iter()) {
                    *x -= f * y;
                }
            }
        }
        self.basis[r] = e;
    }

    pub(crate) fn value(&self, label: usize) -> f64 {
        self.basis
            .iter()
            .position(|&b| b == label)
            .map_or(0.0, |r| self.rhs(r))
    }
}

/// The lexicographic ratio test on a row-major tableau `data` of rows of `width`
/// entries, the last the right-hand side: among the rows whose entry in column `col`
/// (the pivot) is positive, the smallest ratio rhs / pivot; on a tie, for each slack
/// key `k < keys` in order, the largest ratio `slack(r, k) / pivot`. `None` if no
/// pivot is positive.
pub(crate) fn lexicographic_row(
    data: &[f64],
    width: usize,
    col: usize,
    slack: impl Fn(usize, usize) -> f64,
    keys: usize,
) -> Option<usize> {
    let differ = |x: f64, y: f64| (x - y).abs() > 1e-12 * (1.0 + x.abs().max(y.abs()));
    // the best row, its pivot and its ratio
    let mut best: Option<(usize, f64, f64)> = None;
    for (r, row) in data.chunks_exact(width).enumerate() {
        let p = row[col];
        if p <= 1e-12 {
            continue;
        }
        let ratio = row[width - 1] / p;
        let Some((b, q, y)) = best else {
            best = Some((r, p, ratio));
            continue;
        };
        // key 0 is the rhs (smallest ratio wins), keys 1.. the slack columns (largest
        // ratio wins)
        let wins = if differ(ratio, y) {
            ratio < y
        } else {
            (0..keys)
                .map(|k| (slack(r, k) / p, slack(b, k) / q))
                .find(|&(x, y)| differ(x, y))
                .is_some_and(|(x, y)| x > y)
        };
        if wins {
            best = Some((r, p, ratio));
        }
    }
    best.map(|(r, _, _)| r)
}

/// A simplex tableau of Lemke's algorithm in compact form: `x_B + A x_N = b` with only
/// the nonbasic columns stored (one per nonbasic label), so a pivot updates
/// `rows × (nonbasic + 1)` entries instead of every variable's column.
#[derive(Debug, Clone, Default)]
pub(crate) struct CompactTableau {
    /// `rows × (nonbasic + 1)` entries, row-major; the last column is `b`.
    data: Vec<f64>,
    /// label of the basic variable of each row
    pub(crate) basis: Vec<usize>,
    /// label of the variable of each stored column
    nonbasic: Vec<usize>,
    /// the stored column of each label, `NONE` for a basic one (the inverse of
    /// `nonbasic`, so a label's column is found in O(1) in the ratio test)
    column: Vec<usize>,
    /// the labels of the initial basis `0..rows`, for the lexicographic ratio test
    slack_rows: usize,
}

/// [`CompactTableau::column`] of a basic label.
const NONE: usize = usize::MAX;

impl CompactTableau {
    /// Makes this the tableau `x_B + A x_N = b` of `rows` rows with `x_B` the labels
    /// `0..rows` (the slack basis) and `x_N` the labels `rows..rows + nonbasic`, in the
    /// buffers of the last one: `fill(r, row)` writes row `r`, `A`'s row (its column
    /// `c` of label `rows + c`) followed by `b_r`.
    pub(crate) fn reset(
        &mut self,
        rows: usize,
        nonbasic: usize,
        mut fill: impl FnMut(usize, &mut [f64]),
    ) {
        let w = nonbasic + 1;
        self.data.clear();
        self.data.resize(rows * w, 0.0);
        for (r, row) in self.data.chunks_exact_mut(w).enumerate() {
            fill(r, row);
        }
        self.basis.clear();
        self.basis.extend(0..rows);
        self.nonbasic.clear();
        self.nonbasic.extend(rows..rows + nonbasic);
        self.slack_rows = rows;
        self.index();
    }

    /// Makes this the tableau `x_B + A x_N = b` in the basis `basis` (the label of each
    /// row), `nonbasic` the label of each stored column, `data` its `basis.len()` rows
    /// of `A` and `b` (filled by the caller, `(nonbasic.len() + 1)` entries a row); the
    /// lexicographic keys stay the labels `0..basis.len()`.
    pub(crate) fn reset_in_basis(
        &mut self,
        basis: &[usize],
        nonbasic: impl Iterator<Item = usize>,
        fill: impl FnOnce(&mut Vec<f64>),
    ) {
        self.basis.clear();
        self.basis.extend_from_slice(basis);
        self.nonbasic.clear();
        self.nonbasic.extend(nonbasic);
        self.slack_rows = basis.len();
        self.data.clear();
        fill(&mut self.data);
        self.index();
    }

    /// Rebuilds `column` from `nonbasic`.
    fn index(&mut self) {
        self.column.clear();
        self.column
            .resize(self.slack_rows + self.nonbasic.len(), NONE);
        for (c, &l) in self.nonbasic.iter().enumerate() {
            self.column[l] = c;
        }
    }

    fn width(&self) -> usize {
        self.nonbasic.len() + 1
    }

    /// The stored column of `label`, if it is nonbasic.
    fn column_of(&self, label: usize) -> Option<usize> {
        self.column.get(label).copied().filter(|&c| c != NONE)
    }

    /// The entry of row `r` in the column of `label` of the full tableau
    /// (`B⁻¹` times the label's original column): a unit vector for a basic label.
    fn column_entry(&self, r: usize, label: usize) -> f64 {
        match self.column_of(label) {
            Some(c) => self.data[r * self.width() + c],
            None => f64::from(u8::from(self.basis[r] == label)),
        }
    }

    /// The right-hand side of row `r`: the value of its basic variable.
    pub(crate) fn rhs(&self, r: usize) -> f64 {
        self.data[r * self.width() + self.width() - 1]
    }

    /// The leaving row for the nonbasic `label` entering, by [`lexicographic_row`] on
    /// the slack labels `0..rows`; `None` if `label` is basic or no row bounds it.
    pub(crate) fn ratio_row(&self, label: usize) -> Option<usize> {
        let c = self.column_of(label)?;
        lexicographic_row(
            &self.data,
            self.width(),
            c,
            |r, k| self.column_entry(r, k),
            self.slack_rows,
        )
    }

    /// Exchanges the basic variable of row `r` with the nonbasic `label`; the label
    /// that left the basis (`None` if `label` is basic).
    pub(crate) fn pivot(&mut self, r: usize, label: usize) -> Option<usize> {
        let c = self.column_of(label)?;
        let w = self.width();
        let (before, rest) = self.data.split_at_mut(r * w);
        let (row, after) = rest.split_at_mut(w);
        let p = row[c];
        // the leaving variable's column takes the entering one's place: 1 in row r
        row[c] = 1.0;
        for x in row.iter_mut() {
            *x /= p;
        }
        for other in before.chunks_exact_mut(w).chain(after.chunks_exact_mut(w)) {
            let f = other[c];
            if f != 0.0 {
                other[c] = 0.0;
                for (x, &y) in other.iter_mut().zip(row.iter()) {
                    *x -= f * y;
                }
            }
        }
        let leaving = self.basis[r];
        self.basis[r] = label;
        self.nonbasic[c] = leaving;
        self.column[label] = NONE;
        self.column[leaving] = c;
        Some(leaving)
    }
}
