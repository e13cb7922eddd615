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
    #[allow(
        clippy::many_single_char_names,
        reason = "matrix code in the textbook notation (n, m, i, j, k)"
    )]
    pub(crate) fn ratio_row(&self, e: usize) -> Option<usize> {
        let mut best: Option<usize> = None;
        for r in 0..self.rows {
            let p = self.at(r, e);
            if p <= 1e-12 {
                continue;
            }
            best = Some(match best {
                None => r,
                Some(b) => {
                    let q = self.at(b, e);
                    let mut choice = b;
                    // key 0 is the rhs (smallest ratio wins), keys 1.. the slack columns
                    // (largest ratio wins)
                    let keys = std::iter::once(self.vars).chain(self.slack.iter().copied());
                    for (k, c) in keys.enumerate() {
                        let x = self.at(r, c) / p;
                        let y = self.at(b, c) / q;
                        if (x - y).abs() > 1e-12 * (1.0 + x.abs().max(y.abs())) {
                            if (x < y) == (k == 0) {
                                choice = r;
                            }
                            break;
                        }
                    }
                    choice
                }
            });
        }
        best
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
