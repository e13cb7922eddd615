//! One support's polynomial system for [`super::EnumPoly`]: every player indifferent
//! among its support strategies, solved for all its roots in (a thin neighbourhood of)
//! the product of the players' simplices by interval subdivision — exact ranges of the
//! multilinear equations over a box exclude it, Krawczyk's test certifies a box with
//! exactly one root, Newton's method polishes that root.
//!
//! **Variables.** A player `l` with `k_l ≥ 2` support strategies (a *mixer*) has
//! `k_l − 1` variables `y`: the probabilities of its first `k_l − 1` support strategies;
//! the last one's is `1 − Σ y`. Players with one support strategy have none.
//!
//! **Equations.** For each mixer `i` and consecutive support strategies `s_j`, `s_(j+1)`:
//! `Σ_(a_-i) (c_i(s_j, a_-i) − c_i(s_(j+1), a_-i)) Π_(l≠i) p_l(a_l) = 0`, a form linear in
//! each other mixer's probability vector: `Σ (k_l − 1)` equations in as many unknowns.
//!
//! **Exact ranges.** Such a form is linear in each variable separately (a player's
//! variables never multiply each other), so over a box its minimum and maximum are taken
//! at vertices: the range is the hull of the values at the vertices of all mixers' boxes
//! but the last, where the form is affine and its range exact in closed form. Only
//! rounding separates the computed range from the true one; a bound on it
//! ([`Form::margin`]) is added before a box is excluded.

use crate::solver::{Run, Termination};

mod probe;

use super::enumpoly::Singularity;
use super::linalg::{invert, solve_signed_rel};
use super::nplayer::Tables;
use probe::Probe;

/// How far the search region reaches outside the product of simplices (in probability),
/// so that a root on its boundary (a probability 0) is inside a box, not on its face.
const PAD: f64 = 1e-7;
/// Boxes at most this wide are probed for a singular or non-isolated root.
const W_PROBE: f64 = 1.0 / 128.0;
/// The same once a continuum has been found on the support, or when an equation
/// vanishes identically (so no root can be isolated): the rest of the search covers the
/// solution set coarsely.
const W_PROBE_COARSE: f64 = 1.0 / 8.0;
/// Boxes at most this wide are not subdivided further: they are reported unresolved.
const W_MIN: f64 = 1.0 / 131_072.0;
/// Boxes are never split to sides more than this many times shorter than their widest.
const ASPECT: f64 = 32.0;
/// Residual (on costs rescaled into `[0, 1]`) below which a point is a root.
const RESIDUAL: f64 = 1e-13;

/// A form linear in each of some mixers' probability vectors:
/// `Σ_a coef[a] Π_q p_(axes[q])(a_q)`.
#[derive(Debug, Clone)]
struct Form {
    /// the mixers of the tensor's axes, slowest first
    axes: Vec<usize>,
    /// coefficients, row-major over the axes' support sizes
    coef: Vec<f64>,
    /// bound on the rounding error of one evaluation
    margin: f64,
}

impl Form {
    fn new(axes: Vec<usize>, coef: Vec<f64>, sizes: &[usize]) -> Self {
        let abs: f64 = coef.iter().map(|c| c.abs()).sum();
        let ks: usize = axes.iter().map(|&q| sizes[q]).sum();
        let spread: f64 = axes.iter().map(|&q| sizes[q] as f64).product();
        let margin = 8.0 * f64::EPSILON * (ks + 2) as f64 * abs * spread;
        Self { axes, coef, margin }
    }

    fn is_zero(&self) -> bool {
        self.coef.iter().all(|&c| c == 0.0)
    }

    /// The value at the mixers' probability vectors `probs`.
    fn eval(&self, probs: &[Vec<f64>], bufs: &mut [Vec<f64>; 2]) -> f64 {
        let Some((&first, rest)) = self.axes.split_first() else {
            return self.coef[0];
        };
        let [a, b] = bufs;
        contract_first(&self.coef, &probs[first], a);
        for &q in rest {
            contract_first(a, &probs[q], b);
            std::mem::swap(a, b);
        }
        a[0]
    }

    /// The range over the box whose mixer vertices are `corners` (widened by
    /// [`Form::margin`]).
    fn range(&self, corners: &Corners, scratch: &mut [Vec<f64>]) -> (f64, f64) {
        let (lo, hi) = range_rec(&self.coef, &self.axes, corners, scratch);
        (lo - self.margin, hi + self.margin)
    }
}

/// `out[r] = Σ_a p[a] t[a · n + r]`: contracts the slowest axis of `t` with `p`.
fn contract_first(t: &[f64], p: &[f64], out: &mut Vec<f64>) {
    let n = t.len() / p.len();
    out.clear();
    out.resize(n, 0.0);
    for (a, &w) in p.iter().enumerate() {
        if w != 0.0 {
            for (o, &x) in out.iter_mut().zip(&t[a * n..(a + 1) * n]) {
                *o += w * x;
            }
        }
    }
}

fn range_rec(t: &[f64], axes: &[usize], corners: &Corners, scratch: &mut [Vec<f64>]) -> (f64, f64) {
    match axes {
        [] => (t[0], t[0]),
        [q] => corners.affine_range(*q, t),
        [q, rest @ ..] => {
            let Some((buf, deeper)) = scratch.split_first_mut() else {
                return (f64::NEG_INFINITY, f64::INFINITY);
            };
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for v in &corners.vertices[*q] {
                contract_first(t, v, buf);
                let (a, b) = range_rec(buf, rest, corners, deeper);
                lo = lo.min(a);
                hi = hi.max(b);
            }
            (lo, hi)
        }
    }
}

/// A box of the variables: `lo[v] ≤ y_v ≤ hi[v]`.
#[derive(Debug, Clone, PartialEq)]
struct Region {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Region {
    fn mid(&self) -> Vec<f64> {
        self.lo
            .iter()
            .zip(&self.hi)
            .map(|(a, b)| 0.5 * (a + b))
            .collect()
    }

    fn width(&self) -> f64 {
        self.lo
            .iter()
            .zip(&self.hi)
            .map(|(a, b)| b - a)
            .fold(0.0, f64::max)
    }

    fn inflate(&self, by: f64) -> Self {
        Self {
            lo: self.lo.iter().map(|a| a - by).collect(),
            hi: self.hi.iter().map(|b| b + by).collect(),
        }
    }

    fn contains(&self, y: &[f64], tol: f64) -> bool {
        y.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .all(|(v, (a, b))| *v >= a - tol && *v <= b + tol)
    }

    /// Halves along variable `v`.
    fn bisect(self, v: usize) -> (Self, Self) {
        let cut = 0.5 * (self.lo[v] + self.hi[v]);
        let mut left = self.clone();
        let mut right = self;
        left.hi[v] = cut;
        right.lo[v] = cut;
        (left, right)
    }
}

/// The probability vectors at the vertices of each mixer's box, and the box.
struct Corners<'r> {
    vertices: Vec<Vec<Vec<f64>>>,
    region: &'r Region,
    first_var: &'r [usize],
}

impl Corners<'_> {
    /// The exact range of the affine form `Σ_a t[a] p_q(a)` over mixer `q`'s box.
    fn affine_range(&self, q: usize, t: &[f64]) -> (f64, f64) {
        let k = t.len();
        let last = t[k - 1];
        let (mut lo, mut hi) = (last, last);
        for (a, &ta) in t[..k - 1].iter().enumerate() {
            let g = ta - last;
            let v = self.first_var[q] + a;
            let (x, y) = (g * self.region.lo[v], g * self.region.hi[v]);
            lo += x.min(y);
            hi += x.max(y);
        }
        (lo, hi)
    }
}

/// What solving one support's system found.
#[derive(Debug, Default)]
pub(crate) struct Found {
    /// The certified roots, each as the variables `y`.
    pub(crate) roots: Vec<Vec<f64>>,
    /// A point of a non-isolated or unresolved part of the solution set, whether the
    /// caller accepted it (as an equilibrium), and what kind it is.
    pub(crate) singular: Option<(Singularity, Vec<f64>, bool)>,
    /// The boxes examined.
    pub(crate) boxes: u64,
    /// A budget of the run that ran out.
    pub(crate) budget: Option<Termination>,
}

impl Found {
    /// Keeps the first accepted sample, else the first sample.
    fn note(&mut self, kind: Singularity, y: Vec<f64>, accepted: bool) {
        if self.singular.as_ref().is_none_or(|s| !s.2 && accepted) {
            self.singular = Some((kind, y, accepted));
        }
    }
}

/// The polynomial system of one support profile.
#[derive(Debug)]
pub(crate) struct System {
    /// players with two or more support strategies
    mixers: Vec<usize>,
    /// support size of each mixer
    sizes: Vec<usize>,
    /// index of each mixer's first variable
    first_var: Vec<usize>,
    /// number of variables (and equations)
    m: usize,
    eqs: Vec<Form>,
    /// `c_l(u, ·) − c_l(s, ·)` for each player `l`, strategy `u` outside its support and
    /// `s` its first support strategy: at an equilibrium none is negative
    ineqs: Vec<Form>,
    /// `jac[e * m + v]`: ∂ `eqs[e]` / ∂ `y_v`, `None` where it is identically 0
    jac: Vec<Option<Form>>,
    /// some equation vanishes identically: no root is isolated
    underdetermined: bool,
}

impl System {
    /// The system of `support` (per player, its support strategies, increasing) on the
    /// game `t`.
    pub(crate) fn new(t: &Tables, support: &[Vec<usize>]) -> Self {
        let strides = t.space.strides();
        let mixers: Vec<usize> = (0..t.n).filter(|&i| support[i].len() > 1).collect();
        let sizes: Vec<usize> = mixers.iter().map(|&i| support[i].len()).collect();
        let mut first_var = Vec::with_capacity(mixers.len());
        let mut m = 0;
        for &k in &sizes {
            first_var.push(m);
            m += k - 1;
        }
        let base: usize = (0..t.n)
            .filter(|&l| support[l].len() == 1)
            .map(|l| strides[l] * support[l][0])
            .sum();
        let mut eqs = Vec::with_capacity(m);
        for (mi, &i) in mixers.iter().enumerate() {
            let axes: Vec<usize> = (0..mixers.len()).filter(|&q| q != mi).collect();
            let offsets = combination_offsets(axes.iter().map(|&q| mixers[q]), support, strides);
            for pair in support[i].windows(2) {
                let (s1, s2) = (strides[i] * pair[0], strides[i] * pair[1]);
                let coef = offsets
                    .iter()
                    .map(|&o| t.costs[i][base + o + s1] - t.costs[i][base + o + s2])
                    .collect();
                eqs.push(Form::new(axes.clone(), coef, &sizes));
            }
        }
        let mut ineqs = Vec::new();
        for l in 0..t.n {
            let axes: Vec<usize> = (0..mixers.len()).filter(|&q| mixers[q] != l).collect();
            let offsets = combination_offsets(axes.iter().map(|&q| mixers[q]), support, strides);
            let base_l = base
                - if support[l].len() == 1 {
                    strides[l] * support[l][0]
                } else {
                    0
                };
            for u in (0..t.space.actions()[l]).filter(|u| !support[l].contains(u)) {
                let coef = offsets
                    .iter()
                    .map(|&o| {
                        t.costs[l][base_l + o + strides[l] * u]
                            - t.costs[l][base_l + o + strides[l] * support[l][0]]
                    })
                    .collect();
                ineqs.push(Form::new(axes.clone(), coef, &sizes));
            }
        }
        let mut jac = Vec::with_capacity(m * m);
        for e in &eqs {
            for (q, &k) in sizes.iter().enumerate() {
                for a in 0..k - 1 {
                    jac.push(derivative(e, q, a, &sizes));
                }
            }
        }
        let underdetermined = eqs.iter().any(Form::is_zero);
        Self {
            mixers,
            sizes,
            first_var,
            m,
            eqs,
            ineqs,
            jac,
            underdetermined,
        }
    }

    /// Each mixer's probability vector at `y`.
    fn probs(&self, y: &[f64]) -> Vec<Vec<f64>> {
        self.sizes
            .iter()
            .zip(&self.first_var)
            .map(|(&k, &f)| {
                let mut p = y[f..f + k - 1].to_vec();
                p.push(1.0 - p.iter().sum::<f64>());
                p
            })
            .collect()
    }

    /// The full profile (every player, every strategy) at `y`, on `support`.
    pub(crate) fn profile(
        &self,
        y: &[f64],
        support: &[Vec<usize>],
        actions: &[usize],
    ) -> Vec<Vec<f64>> {
        let probs = self.probs(y);
        let mut out: Vec<Vec<f64>> = actions.iter().map(|&k| vec![0.0; k]).collect();
        for (l, s) in support.iter().enumerate() {
            if s.len() == 1 {
                out[l][s[0]] = 1.0;
            }
        }
        for (q, &l) in self.mixers.iter().enumerate() {
            for (&a, &p) in support[l].iter().zip(&probs[q]) {
                out[l][a] = p;
            }
        }
        out
    }

    fn residual(&self, y: &[f64]) -> Vec<f64> {
        let probs = self.probs(y);
        let mut bufs = [Vec::new(), Vec::new()];
        self.eqs.iter().map(|e| e.eval(&probs, &mut bufs)).collect()
    }

    /// The Jacobian at `y`, row-major.
    fn jacobian(&self, y: &[f64]) -> Vec<f64> {
        let probs = self.probs(y);
        let mut bufs = [Vec::new(), Vec::new()];
        self.jac
            .iter()
            .map(|d| d.as_ref().map_or(0.0, |d| d.eval(&probs, &mut bufs)))
            .collect()
    }

    fn corners<'r>(&'r self, r: &'r Region) -> Corners<'r> {
        let vertices = self
            .sizes
            .iter()
            .zip(&self.first_var)
            .map(|(&k, &f)| {
                (0..1usize << (k - 1))
                    .map(|mask| {
                        let mut p: Vec<f64> = (0..k - 1)
                            .map(|a| {
                                if mask >> a & 1 == 1 {
                                    r.hi[f + a]
                                } else {
                                    r.lo[f + a]
                                }
                            })
                            .collect();
                        p.push(1.0 - p.iter().sum::<f64>());
                        p
                    })
                    .collect()
            })
            .collect();
        Corners {
            vertices,
            region: r,
            first_var: &self.first_var,
        }
    }

    /// Shrinks `r` to `y ≥ −PAD`, `Σ y ≤ 1 + PAD` per mixer; `false` if that is empty.
    fn tighten(&self, r: &mut Region) -> bool {
        for (&k, &f) in self.sizes.iter().zip(&self.first_var) {
            let sum_lo: f64 = r.lo[f..f + k - 1].iter().sum();
            if sum_lo > 1.0 + PAD {
                return false;
            }
            for v in f..f + k - 1 {
                r.hi[v] = r.hi[v].min(1.0 + PAD - (sum_lo - r.lo[v]));
                if r.hi[v] < r.lo[v] {
                    return false;
                }
            }
        }
        true
    }

    /// The width of each equation's range over the box, or `None` if some range
    /// excludes 0.
    fn eq_widths(&self, c: &Corners<'_>, scratch: &mut [Vec<f64>]) -> Option<Vec<f64>> {
        self.eqs
            .iter()
            .map(|e| {
                let (lo, hi) = e.range(c, scratch);
                (lo <= 0.0 && hi >= 0.0).then_some(hi - lo)
            })
            .collect()
    }

    /// The range of every Jacobian entry over `r` (row-major).
    fn jacobian_ranges(&self, r: &Region, scratch: &mut [Vec<f64>]) -> Vec<(f64, f64)> {
        let corners = self.corners(r);
        self.jac
            .iter()
            .map(|d| {
                d.as_ref()
                    .map_or((0.0, 0.0), |d| d.range(&corners, scratch))
            })
            .collect()
    }

    /// The variable to halve: of those wider than [`W_MIN`] / 2 and than `1 / ASPECT` of
    /// the widest (so every side keeps shrinking), the one that accounts
    /// for the largest share of the equations' ranges (its width times the largest
    /// derivative over the box, relative to each equation's range width, summed) — so a
    /// variable no near-zero equation depends on much is not split.
    fn split_variable(&self, r: &Region, jr: &[(f64, f64)], widths: &[f64]) -> usize {
        let m = self.m;
        let widest = r.width();
        let mut best = (0, f64::NEG_INFINITY);
        for v in 0..m {
            let w = r.hi[v] - r.lo[v];
            if w <= 0.5 * W_MIN || w < widest / ASPECT {
                continue;
            }
            let share: f64 = (0..m)
                .map(|e| {
                    let (a, b) = jr[e * m + v];
                    a.abs().max(b.abs()) * w / widths[e].max(1e-300)
                })
                .sum();
            // ties (e.g. a variable no equation depends on) go to the widest
            let score = share + 1e-9 * w;
            if score > best.1 {
                best = (v, score);
            }
        }
        best.0
    }

    /// Krawczyk's operator on `r`: `K = c − Y f(c) + (I − Y J(r)) (r − c)`, `Y` the
    /// inverse of the Jacobian at the centre `c`; `None` if that is singular.
    fn krawczyk(&self, r: &Region, jr: &[(f64, f64)]) -> Option<Region> {
        let m = self.m;
        let c = r.mid();
        let fc = self.residual(&c);
        let y = invert(&self.jacobian(&c), m)?;
        let mut lo = Vec::with_capacity(m);
        let mut hi = Vec::with_capacity(m);
        for row in 0..m {
            let yr = &y[row * m..(row + 1) * m];
            let yf: f64 = yr.iter().zip(&fc).map(|(a, b)| a * b).sum();
            let yf_abs: f64 = yr.iter().zip(&fc).map(|(a, b)| (a * b).abs()).sum();
            let centre = c[row] - yf;
            let mut spread = 0.0;
            for s in 0..m {
                let (mut mid, mut rad) = (if s == row { 1.0 } else { 0.0 }, 0.0);
                for (t, &ya) in yr.iter().enumerate() {
                    let (jl, jh) = jr[t * m + s];
                    mid -= ya * 0.5 * (jl + jh);
                    rad += ya.abs() * 0.5 * (jh - jl);
                }
                spread += (mid.abs() + rad) * 0.5 * (r.hi[s] - r.lo[s]);
            }
            let slack = 1e-12 * (c[row].abs() + yf_abs + spread) + 1e-15;
            let half = spread * (1.0 + 1e-12) + slack;
            lo.push(centre - half);
            hi.push(centre + half);
        }
        Some(Region { lo, hi })
    }

    /// The root in `r`, where Krawczyk's test proved there is exactly one: Newton's method
    /// from the centre, or (if it leaves `r`) the centre of `r` contracted by Krawczyk's
    /// operator.
    fn polish(&self, r: &Region, scratch: &mut [Vec<f64>]) -> Vec<f64> {
        if let Some(y) = self.newton(r.mid(), r) {
            return y;
        }
        let mut r = r.clone();
        for _ in 0..100 {
            let jr = self.jacobian_ranges(&r, scratch);
            let Some(k) = self.krawczyk(&r, &jr) else {
                break;
            };
            let next = Region {
                lo: r.lo.iter().zip(&k.lo).map(|(a, b)| a.max(*b)).collect(),
                hi: r.hi.iter().zip(&k.hi).map(|(a, b)| a.min(*b)).collect(),
            };
            if next.lo.iter().zip(&next.hi).any(|(a, b)| a > b) || next == r {
                break;
            }
            r = next;
        }
        r.mid()
    }

    /// Newton's method from `y` while it stays in `r`; `None` if it leaves.
    fn newton(&self, mut y: Vec<f64>, r: &Region) -> Option<Vec<f64>> {
        let m = self.m;
        for _ in 0..50 {
            let mut f: Vec<f64> = self.residual(&y).iter().map(|v| -v).collect();
            let mut j = self.jacobian(&y);
            solve_signed_rel(&mut j, &mut f, m, 1e-15)?;
            let step = f.iter().fold(0.0_f64, |a, d| a.max(d.abs()));
            for (v, d) in y.iter_mut().zip(&f) {
                *v += d;
            }
            if !r.contains(&y, 0.0) {
                return None;
            }
            if step <= 4.0 * f64::EPSILON {
                break;
            }
        }
        Some(y)
    }

    /// Every root of the system in the search region, by subdivision: at most
    /// `max_boxes` boxes (one iteration of `run` each). `accept` says whether a point of
    /// a non-isolated or unresolved part is an equilibrium; when every equation cannot
    /// be independent (one vanishes identically), the search ends at the first accepted
    /// such point.
    pub(crate) fn solve(
        &self,
        run: &mut Run<'_>,
        max_boxes: u64,
        accept: &dyn Fn(&[f64]) -> bool,
    ) -> Found {
        let mut found = Found::default();
        if self.m == 0 {
            found.roots.push(Vec::new());
            return found;
        }
        let mut w_probe = if self.underdetermined {
            W_PROBE_COARSE
        } else {
            W_PROBE
        };
        let mut scratch = vec![Vec::new(); self.mixers.len()];
        let mut stack = vec![Region {
            lo: vec![-PAD; self.m],
            hi: vec![1.0 + PAD; self.m],
        }];
        while let Some(mut r) = stack.pop() {
            if let Some(t) = run.tick(1) {
                found.budget = Some(t);
                break;
            }
            found.boxes += 1;
            if found.boxes > max_boxes {
                let y = r.mid();
                let ok = accept(&y);
                found.note(Singularity::BoxBudget, y, ok);
                break;
            }
            if !self.tighten(&mut r) {
                continue;
            }
            let corners = self.corners(&r);
            let Some(widths) = self.eq_widths(&corners, &mut scratch) else {
                continue;
            };
            // a strategy outside the support cheaper everywhere in the box: no
            // equilibrium there
            if self
                .ineqs
                .iter()
                .any(|g| g.range(&corners, &mut scratch).1 < 0.0)
            {
                continue;
            }
            let w = r.width();
            let wide = r.inflate(0.1 * w + 1e-12);
            let jr = self.jacobian_ranges(&wide, &mut scratch);
            if let Some(k) = self.krawczyk(&wide, &jr) {
                if wide.strictly_holds(&k) {
                    let y = self.polish(&wide, &mut scratch);
                    if r.contains(&y, 1e-12)
                        && !found.roots.iter().any(|z| max_dist(z, &y) <= 1e-10)
                    {
                        found.roots.push(y);
                    }
                    continue;
                }
                if k.disjoint(&wide) {
                    continue;
                }
            }
            if w <= w_probe {
                let probe = self.probe(&r);
                match probe {
                    Probe::Continuum(z) => {
                        let ok = accept(&z);
                        found.note(Singularity::Continuum, z, ok);
                        if ok && self.underdetermined {
                            break;
                        }
                        w_probe = W_PROBE_COARSE;
                        continue;
                    }
                    Probe::Singular(z) if w <= W_MIN => {
                        let ok = accept(&z);
                        found.note(Singularity::Unresolved, z, ok);
                        continue;
                    }
                    _ if w <= W_MIN => {
                        let y = r.mid();
                        let ok = accept(&y);
                        found.note(Singularity::Unresolved, y, ok);
                        continue;
                    }
                    _ => {}
                }
            }
            let v = self.split_variable(&r, &jr, &widths);
            let (a, b) = r.bisect(v);
            stack.push(b);
            stack.push(a);
        }
        found
    }
}

impl Region {
    /// `k` lies in the interior of `self`.
    fn strictly_holds(&self, k: &Self) -> bool {
        (0..self.lo.len()).all(|v| k.lo[v] > self.lo[v] && k.hi[v] < self.hi[v])
    }

    /// `self` and `other` do not meet.
    fn disjoint(&self, other: &Self) -> bool {
        (0..self.lo.len()).any(|v| self.hi[v] < other.lo[v] || self.lo[v] > other.hi[v])
    }
}

fn max_dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The profile-index offset (with `strides`) of every combination of one strategy of
/// `sets[l]` for each of `players` (row-major, the first player slowest).
pub(crate) fn combination_offsets(
    players: impl IntoIterator<Item = usize>,
    sets: &[Vec<usize>],
    strides: &[usize],
) -> Vec<usize> {
    let mut offsets = vec![0usize];
    for l in players {
        offsets = offsets
            .iter()
            .flat_map(|&o| sets[l].iter().map(move |&a| o + strides[l] * a))
            .collect();
    }
    offsets
}

/// ∂ e / ∂ y, `y` the probability of mixer `q`'s `a`-th support strategy (the last one's
/// is `1 − Σ y`); `None` where it vanishes identically.
fn derivative(e: &Form, q: usize, a: usize, sizes: &[usize]) -> Option<Form> {
    let pos = e.axes.iter().position(|&x| x == q)?;
    let k = sizes[q];
    let inner: usize = e.axes[pos + 1..].iter().map(|&x| sizes[x]).product();
    let outer = e.coef.len() / (k * inner);
    let mut coef = Vec::with_capacity(outer * inner);
    for o in 0..outer {
        let block = &e.coef[o * k * inner..(o + 1) * k * inner];
        for r in 0..inner {
            coef.push(block[a * inner + r] - block[(k - 1) * inner + r]);
        }
    }
    let mut axes = e.axes.clone();
    axes.remove(pos);
    let d = Form::new(axes, coef, sizes);
    (!d.is_zero()).then_some(d)
}
