//! Expected costs under a mixed profile by contracting each player's cost tensor one
//! axis (one other player) at a time: the inner loops run over contiguous slices, and a
//! strategy of probability 0 costs nothing.

use super::nplayer::Tables;

/// A tensor's axes: (player, number of actions), in player order.
type Shape = Vec<(usize, usize)>;

/// Expected costs and their cross-derivatives, kept between calls so that a method's
/// hot loop allocates nothing ([`Tables::expect_into`]).
#[derive(Debug, Clone, Default)]
pub(crate) struct Expectations {
    /// Player `i`'s expected cost of action `a` at `e[offsets[i] + a]`.
    pub(crate) e: Vec<f64>,
    /// The pair block of players `(i, j)`, `i ≠ j`, starts at `base[i * n + j]`:
    /// `pair[base + a · k_j + b]` is player `i`'s expected cost when `i` plays `a` and
    /// `j` plays `b` (the others mixing).
    pub(crate) pair: Vec<f64>,
    base: Vec<usize>,
    /// scratch tensors
    first: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    shape: Shape,
    first_shape: Shape,
}

impl Expectations {
    /// The block of players `(i, j)`, `i ≠ j`, of `n` (row `a` of player `i`, column `b`
    /// of player `j`; `len = k_i · k_j` entries).
    pub(crate) fn block(&self, n: usize, i: usize, j: usize, len: usize) -> &[f64] {
        let b = self.base[i * n + j];
        &self.pair[b..b + len]
    }
}

/// The buffer of [`Tables::action_costs_into`]: the others' joint probabilities.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    w: Vec<f64>,
    spare: Vec<f64>,
}

/// Contracts axis `pos` of `src` (axes `shape`) with the weights `w` into `out`, and
/// removes the axis from `shape`.
fn contract_axis(src: &[f64], shape: &mut Shape, pos: usize, w: &[f64], out: &mut Vec<f64>) {
    let outer: usize = shape[..pos].iter().map(|s| s.1).product();
    let inner: usize = shape[pos + 1..].iter().map(|s| s.1).product();
    let k = shape[pos].1;
    out.clear();
    out.resize(outer * inner, 0.0);
    if inner == 1 {
        // each entry the sum of its row's products in order, from −0 (as
        // `Iterator::sum`), four rows at a time so that their sums run side by side
        let mut dst = out.chunks_exact_mut(4);
        let mut rows = src.chunks_exact(4 * k);
        for (d, rows) in (&mut dst).zip(&mut rows) {
            let mut acc = [-0.0; 4];
            for (b, &wb) in w.iter().enumerate() {
                for (l, a) in acc.iter_mut().enumerate() {
                    *a += rows[l * k + b] * wb;
                }
            }
            d.copy_from_slice(&acc);
        }
        for (d, s) in dst
            .into_remainder()
            .iter_mut()
            .zip(rows.remainder().chunks_exact(k))
        {
            *d = s.iter().zip(w).map(|(a, b)| a * b).sum();
        }
    } else {
        for (dst, block) in out.chunks_exact_mut(inner).zip(src.chunks_exact(k * inner)) {
            for (&wb, s) in w.iter().zip(block.chunks_exact(inner)) {
                if wb == 0.0 {
                    continue;
                }
                for (d, &v) in dst.iter_mut().zip(s) {
                    *d += wb * v;
                }
            }
        }
    }
    shape.remove(pos);
}

/// Contracts the axes of the players `drop` (in decreasing order) of `src` (axes
/// `shape`, updated) into `x`, using `y` as scratch.
fn reduce(
    src: &[f64],
    shape: &mut Shape,
    drop: impl Iterator<Item = usize>,
    sigma: &[Vec<f64>],
    x: &mut Vec<f64>,
    y: &mut Vec<f64>,
) {
    let mut first = true;
    for l in drop {
        let pos = shape.partition_point(|s| s.0 < l);
        if first {
            contract_axis(src, shape, pos, &sigma[l], x);
            first = false;
        } else {
            contract_axis(x, shape, pos, &sigma[l], y);
            std::mem::swap(x, y);
        }
    }
    if first {
        x.clear();
        x.extend_from_slice(src);
    }
}

impl Tables {
    /// Every player's axis, in player order.
    fn full_shape(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.space.actions().iter().copied().enumerate()
    }

    /// Player `i`'s expected cost of each action into `out[offsets[i] + a]`, for every
    /// player, with `scratch`: the others' joint probabilities (an outer
    /// product) against each row of [`Tables::major`], one contiguous dot product per
    /// action.
    pub(crate) fn action_costs_into(
        &self,
        sigma: &[Vec<f64>],
        out: &mut Vec<f64>,
        scratch: &mut Scratch,
    ) {
        let Scratch { w, spare } = scratch;
        out.clear();
        out.resize(self.d, 0.0);
        for i in 0..self.n {
            joint(sigma, i, w, spare);
            let o = self.offsets[i];
            for (c, row) in self.major[i].chunks_exact(w.len()).enumerate() {
                out[o + c] = dot(row, w);
            }
        }
    }

    /// Every player's expected costs and pair blocks at `sigma` into `out`.
    pub(crate) fn expect_into(&self, sigma: &[Vec<f64>], out: &mut Expectations) {
        let n = self.n;
        let actions = self.space.actions();
        if out.base.len() != n * n {
            out.base.clear();
            let mut size = 0;
            for i in 0..n {
                for j in 0..n {
                    out.base.push(size);
                    if i != j {
                        size += actions[i] * actions[j];
                    }
                }
            }
            out.pair = vec![0.0; size];
        }
        if n == 1 {
            out.e.clear();
            out.e.extend_from_slice(&self.costs[0]);
            return;
        }
        out.e.clear();
        out.e.resize(self.d, 0.0);
        for i in 0..n {
            // the last other player's axis first: its contraction (the costliest) is
            // shared by every pair but one
            let last = if i == n - 1 { n - 2 } else { n - 1 };
            out.first_shape.clear();
            out.first_shape.extend(self.full_shape());
            let pos = out.first_shape.partition_point(|s| s.0 < last);
            contract_axis(
                &self.costs[i],
                &mut out.first_shape,
                pos,
                &sigma[last],
                &mut out.first,
            );
            for j in (0..n).filter(|&j| j != i) {
                out.shape.clear();
                if j == last {
                    out.shape.extend(self.full_shape());
                    let drop = (0..n).rev().filter(|&l| l != i && l != j);
                    reduce(
                        &self.costs[i],
                        &mut out.shape,
                        drop,
                        sigma,
                        &mut out.x,
                        &mut out.y,
                    );
                } else {
                    out.shape.extend_from_slice(&out.first_shape);
                    let drop = (0..n).rev().filter(|&l| l != i && l != j && l != last);
                    reduce(
                        &out.first,
                        &mut out.shape,
                        drop,
                        sigma,
                        &mut out.x,
                        &mut out.y,
                    );
                }
                // x is (i, j) or (j, i) in player order
                let (ki, kj) = (actions[i], actions[j]);
                let b = out.base[i * n + j];
                let block = &mut out.pair[b..b + ki * kj];
                if i < j {
                    block.copy_from_slice(&out.x);
                } else {
                    for a in 0..ki {
                        for c in 0..kj {
                            block[a * kj + c] = out.x[c * ki + a];
                        }
                    }
                }
            }
            // e_i(a) = Σ_b pair(i, j)(a, b) σ_j(b) for any other j
            let j = usize::from(i == 0);
            let kj = actions[j];
            let b = out.base[i * n + j];
            for a in 0..actions[i] {
                let row = &out.pair[b + a * kj..b + (a + 1) * kj];
                out.e[self.offsets[i] + a] = row.iter().zip(&sigma[j]).map(|(p, q)| p * q).sum();
            }
        }
    }
}

/// The dot product of two slices of equal length, in four independent sums (so that it
/// vectorises).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// The joint probabilities of the players other than `i` (an outer product, row-major)
/// into `w`, with `spare` as scratch.
fn joint(sigma: &[Vec<f64>], i: usize, w: &mut Vec<f64>, spare: &mut Vec<f64>) {
    w.clear();
    w.push(1.0);
    for (l, s) in sigma.iter().enumerate() {
        if l == i {
            continue;
        }
        // entry r of `w` becomes entries r·k … r·k + k − 1
        spare.clear();
        for &p in w.iter() {
            spare.extend(s.iter().map(|&q| p * q));
        }
        std::mem::swap(w, spare);
    }
}
