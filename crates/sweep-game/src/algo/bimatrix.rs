//! Two-player mixed equilibria: support enumeration, vertex enumeration and
//! Lemke–Howson.
//!
//! All three work on the payoff form of the game after a positive affine rescaling of
//! each player's costs, `payoff = 1 + (max − cost) / (max − min)`, which maps payoffs into
//! `[1, 2]` and leaves equilibria unchanged. Floating-point tolerances are relative to
//! that scale ([`TOLERANCE`]).

use crate::error::Error;
use crate::game::Game;
use crate::profile::MixedProfile;
use crate::solver::{Equilibrium, Flow, Limits, Run, Solution, Solver, Termination};

use super::linalg::{for_each_subset, solve};
use super::regret::max_regret;
use super::tableau::Tableau;

/// Numerical tolerance of the two-player solvers, on payoffs rescaled into `[1, 2]`.
pub const TOLERANCE: f64 = 1e-9;

/// Two equilibria closer than this (max-norm on probabilities) are reported once.
const SAME_POINT: f64 = 1e-7;

/// Payoff matrices of a two-player game, rescaled into [1, 2], row-major `n × m`.
struct Bimatrix {
    n: usize,
    m: usize,
    a: Vec<f64>,
    b: Vec<f64>,
}

impl Bimatrix {
    fn new<G: Game + ?Sized>(game: &G, limits: &Limits) -> Result<Self, Error> {
        if game.num_players() != 2 {
            return Err(Error::NotTwoPlayer {
                players: game.num_players(),
            });
        }
        let space = game.profile_space(limits.max_profiles)?;
        let (n, m) = (space.actions()[0], space.actions()[1]);
        if n + m > 64 {
            return Err(Error::TooLarge {
                reason: format!("{n} + {m} actions; the two-player solvers take at most 64"),
            });
        }
        let rescale = |c: &[f64]| -> Vec<f64> {
            let max = c.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let min = c.iter().copied().fold(f64::INFINITY, f64::min);
            let range = if max > min { max - min } else { 1.0 };
            c.iter().map(|&x| 1.0 + (max - x) / range).collect()
        };
        let a = rescale(&game.player_costs(0, &space)?);
        let b = rescale(&game.player_costs(1, &space)?);
        Ok(Self { n, m, a, b })
    }

    fn a(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.m + j]
    }

    fn b(&self, i: usize, j: usize) -> f64 {
        self.b[i * self.m + j]
    }
}

/// Normalises two non-negative vectors into a mixed profile (clamping rounding noise).
fn normalised(x: &[f64], y: &[f64]) -> Option<MixedProfile> {
    let norm = |v: &[f64]| -> Option<Vec<f64>> {
        let clamped: Vec<f64> = v.iter().map(|&p| if p > 0.0 { p } else { 0.0 }).collect();
        let s: f64 = clamped.iter().sum();
        (s > TOLERANCE).then(|| clamped.iter().map(|p| p / s).collect())
    };
    Some(MixedProfile::from_raw(vec![norm(x)?, norm(y)?]))
}

/// Collects equilibria, dropping duplicates, measuring regret, calling back.
struct Collector<'r, 'a, G: ?Sized> {
    game: &'r G,
    limits: Limits,
    run: Run<'a>,
    found: Vec<MixedProfile>,
}

impl<'r, 'a, G: Game + ?Sized> Collector<'r, 'a, G> {
    fn new(
        game: &'r G,
        limits: &Limits,
        callback: &'a mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Self {
        Self {
            game,
            limits: *limits,
            run: Run::new(limits, callback),
            found: Vec::new(),
        }
    }

    fn offer(&mut self, p: MixedProfile) -> Result<Option<Termination>, Error> {
        if self.found.iter().any(|q| q.distance(&p) < SAME_POINT) {
            return Ok(None);
        }
        let regret = max_regret(self.game, &p, &self.limits)?;
        self.found.push(p.clone());
        Ok(self.run.report(Equilibrium::Mixed { profile: p, regret }))
    }

    fn finish(self, t: Termination) -> Solution {
        let mut s = self.run.finish(t);
        if t == Termination::Complete {
            sort_mixed(&mut s.equilibria);
        }
        s
    }

    /// As [`Collector::finish`] for an exhaustive method: a budget ends in
    /// [`Error::BudgetExhausted`].
    fn finish_exhaustive(self, method: &'static str, t: Termination) -> Result<Solution, Error> {
        let mut s = self.run.finish_exhaustive(method, t)?;
        if t == Termination::Complete {
            sort_mixed(&mut s.equilibria);
        }
        Ok(s)
    }
}

/// Sorts mixed equilibria lexicographically by their probability vectors.
fn sort_mixed(eqs: &mut [Equilibrium]) {
    let key = |e: &Equilibrium| -> Vec<f64> {
        e.as_mixed()
            .map(|p| p.probabilities().iter().flatten().copied().collect())
            .unwrap_or_default()
    };
    eqs.sort_by(|x, y| {
        key(x)
            .iter()
            .zip(key(y).iter())
            .map(|(a, b)| a.total_cmp(b))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
}

fn bits(mask: u64) -> impl Iterator<Item = usize> {
    (0..64).filter(move |&i| mask >> i & 1 == 1)
}

/// Support enumeration for two-player games: for every pair of supports of equal size,
/// solve the indifference equations and keep the solutions that are equilibria.
///
/// Finds every equilibrium of a nondegenerate game (where a strategy with support of size
/// k never has more than k pure best responses). In degenerate games it may miss
/// equilibria whose supports differ in size; use [`VertexEnumeration`] there. Results are
/// sorted lexicographically when the search completes. An iteration is one pair of
/// supports.
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::SupportEnumeration;
/// // Battle of the sexes: two pure equilibria and one mixed.
/// let g = DenseGame::from_bimatrix(
///     &[vec![-2.0, 0.0], vec![0.0, -1.0]],
///     &[vec![-1.0, 0.0], vec![0.0, -2.0]],
/// )?;
/// let s = SupportEnumeration.solve(&g, &Limits::default())?;
/// let mixed = s.mixed();
/// assert_eq!(mixed.len(), 3);
/// assert!((mixed[1].strategy(0)[0] - 2.0 / 3.0).abs() < 1e-12);
/// assert!((mixed[1].strategy(1)[0] - 1.0 / 3.0).abs() < 1e-12);
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// `Σ_k C(n,k)·C(m,k) ≤ C(n+m, n)` support pairs, each O(k³ + n·m).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SupportEnumeration;

impl<G: Game + ?Sized> Solver<G> for SupportEnumeration {
    fn name(&self) -> &'static str {
        "support-enumeration"
    }

    fn solve_with(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error> {
        let bm = Bimatrix::new(game, limits)?;
        let mut col = Collector::new(game, limits, on_equilibrium);
        let (n, m) = (bm.n, bm.m);
        let mut stop: Option<Termination> = None;
        let mut err: Option<Error> = None;
        for k in 1..=n.min(m) {
            for_each_subset(n, k, |rows| {
                for_each_subset(m, k, |cols| {
                    if let Some(t) = col.run.tick(1) {
                        stop = Some(t);
                        return false;
                    }
                    if let Some(p) = try_supports(&bm, rows, cols) {
                        match col.offer(p) {
                            Ok(None) => {}
                            Ok(Some(t)) => {
                                stop = Some(t);
                                return false;
                            }
                            Err(e) => {
                                err = Some(e);
                                return false;
                            }
                        }
                    }
                    true
                });
                stop.is_none() && err.is_none()
            });
            if let Some(e) = err {
                return Err(e);
            }
            if let Some(t) = stop {
                return col.finish_exhaustive("support-enumeration", t);
            }
        }
        col.finish_exhaustive("support-enumeration", Termination::Complete)
    }
}

/// The mix over `other` (a strategy of `len` actions, zero off `other`) that makes the
/// player choosing among `own` indifferent, with `cost(own action, other action)`:
/// solves `C y − v = 0` on `own`, `Σ y = 1`. Returns the mix and the common cost v, or
/// `None` when the system is singular or a weight is negative.
fn indifference_mix(
    own: &[usize],
    other: &[usize],
    len: usize,
    cost: impl Fn(usize, usize) -> f64,
) -> Option<(Vec<f64>, f64)> {
    let k = own.len();
    let d = k + 1;
    let mut mat = vec![0.0; d * d];
    let mut rhs = vec![0.0; d];
    for (r, &i) in own.iter().enumerate() {
        for (c, &j) in other.iter().enumerate() {
            mat[r * d + c] = cost(i, j);
        }
        mat[r * d + k] = -1.0;
    }
    for c in 0..k {
        mat[k * d + c] = 1.0;
    }
    rhs[k] = 1.0;
    solve(&mut mat, &mut rhs, d)?;
    let mut mix = vec![0.0; len];
    for (c, &j) in other.iter().enumerate() {
        if rhs[c] < -TOLERANCE {
            return None;
        }
        mix[j] = rhs[c];
    }
    Some((mix, rhs[k]))
}

/// Solves the indifference system for supports `rows`, `cols` (both of size `k`).
#[allow(
    clippy::many_single_char_names,
    reason = "matrix code in the textbook notation (n, m, i, j, k)"
)]
fn try_supports(bm: &Bimatrix, rows: u64, cols: u64) -> Option<MixedProfile> {
    let (n, m) = (bm.n, bm.m);
    let ri: Vec<usize> = bits(rows).collect();
    let cj: Vec<usize> = bits(cols).collect();
    // y on cols makes the row player indifferent on rows, x on rows the column player
    // on cols
    let (y, v) = indifference_mix(&ri, &cj, m, |i, j| bm.a(i, j))?;
    let (x, u) = indifference_mix(&cj, &ri, n, |j, i| bm.b(i, j))?;
    // no profitable deviation outside the supports
    for i in 0..n {
        let ay: f64 = (0..m).map(|j| bm.a(i, j) * y[j]).sum();
        if ay > v + TOLERANCE {
            return None;
        }
    }
    for j in 0..m {
        let xb: f64 = (0..n).map(|i| bm.b(i, j) * x[i]).sum();
        if xb > u + TOLERANCE {
            return None;
        }
    }
    normalised(&x, &y)
}

/// All extreme equilibria of a two-player game by vertex enumeration of the
/// best-response polytopes (the method of Gambit's `enummixed`), degenerate games
/// included.
///
/// With payoffs rescaled to be positive, `P = {x ≥ 0 : Bᵀx ≤ 1}` and
/// `Q = {y ≥ 0 : Ay ≤ 1}`; every vertex is labelled by its tight constraints, and each
/// completely labelled pair of nonzero vertices, normalised, is an extreme equilibrium.
/// Every equilibrium is a convex combination of extreme ones within a common support.
/// Results are sorted lexicographically when the search completes. An iteration is one
/// candidate vertex basis.
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::VertexEnumeration;
/// // Rock-paper-scissors: the unique equilibrium is uniform.
/// let rps = DenseGame::from_bimatrix(
///     &[vec![0.0, 1.0, -1.0], vec![-1.0, 0.0, 1.0], vec![1.0, -1.0, 0.0]],
///     &[vec![0.0, -1.0, 1.0], vec![1.0, 0.0, -1.0], vec![-1.0, 1.0, 0.0]],
/// )?;
/// let s = VertexEnumeration.solve(&rps, &Limits::default())?;
/// let eq = &s.mixed()[0];
/// assert_eq!(s.mixed().len(), 1);
/// assert!(eq.probabilities().iter().flatten().all(|p| (p - 1.0 / 3.0).abs() < 1e-12));
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// C(n+m, n) + C(n+m, m) bases, each O(n³ + m³ + n·m), plus a pairing step over
/// |vertices(P)| · |vertices(Q)|.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct VertexEnumeration;

/// A vertex of a best-response polytope: coordinates and label mask.
struct Vertex {
    point: Vec<f64>,
    labels: u64,
}

/// Vertices of `{z ≥ 0 : M z ≤ 1}` in dimension `dim` with `cons` inequality rows given by
/// `coef(r, c)`; labels: `z_c = 0` ↦ `zero_label(c)`, row r tight ↦ `row_label(r)`.
fn vertices(
    dim: usize,
    cons: usize,
    coef: &dyn Fn(usize, usize) -> f64,
    zero_label: &dyn Fn(usize) -> usize,
    row_label: &dyn Fn(usize) -> usize,
    run: &mut Run<'_>,
) -> Result<Vec<Vertex>, Termination> {
    let total = dim + cons;
    let mut out: Vec<Vertex> = Vec::new();
    let mut stop = None;
    // choose `dim` tight constraints among the `dim` nonnegativity and `cons` rows
    for_each_subset(total, dim, |tight| {
        if let Some(t) = run.tick(1) {
            stop = Some(t);
            return false;
        }
        // fixed zero coordinates and tight rows
        let zeros: Vec<usize> = bits(tight).filter(|&c| c < dim).collect();
        let rows: Vec<usize> = bits(tight).filter(|&c| c >= dim).map(|c| c - dim).collect();
        if rows.is_empty() {
            return true; // the origin
        }
        let free: Vec<usize> = (0..dim).filter(|c| !zeros.contains(c)).collect();
        let d = free.len();
        if d != rows.len() {
            return true;
        }
        let mut mat = vec![0.0; d * d];
        let mut rhs = vec![1.0; d];
        for (r, &row) in rows.iter().enumerate() {
            for (c, &col) in free.iter().enumerate() {
                mat[r * d + c] = coef(row, col);
            }
        }
        if solve(&mut mat, &mut rhs, d).is_none() {
            return true;
        }
        let mut z = vec![0.0; dim];
        for (c, &col) in free.iter().enumerate() {
            if rhs[c] < -TOLERANCE {
                return true;
            }
            z[col] = rhs[c].max(0.0);
        }
        let mut labels = 0u64;
        for (c, &zc) in z.iter().enumerate() {
            if zc <= TOLERANCE {
                labels |= 1 << zero_label(c);
            }
        }
        for r in 0..cons {
            let s: f64 = (0..dim).map(|c| coef(r, c) * z[c]).sum();
            if s > 1.0 + TOLERANCE {
                return true;
            }
            if s >= 1.0 - TOLERANCE {
                labels |= 1 << row_label(r);
            }
        }
        if !out.iter().any(|v| v.labels == labels) {
            out.push(Vertex { point: z, labels });
        }
        true
    });
    match stop {
        Some(t) => Err(t),
        None => Ok(out),
    }
}

const VERTEX: &str = "vertex-enumeration";

impl<G: Game + ?Sized> Solver<G> for VertexEnumeration {
    fn name(&self) -> &'static str {
        VERTEX
    }

    fn solve_with(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error> {
        let bm = Bimatrix::new(game, limits)?;
        let (n, m) = (bm.n, bm.m);
        let mut col = Collector::new(game, limits, on_equilibrium);
        // P: x in R^n, rows j: Σ_i B[i][j] x_i <= 1; labels x_i = 0 -> i, row j -> n + j
        let px = vertices(n, m, &|j, i| bm.b(i, j), &|i| i, &|j| n + j, &mut col.run);
        let px = match px {
            Ok(v) => v,
            Err(t) => return col.finish_exhaustive(VERTEX, t),
        };
        // Q: y in R^m, rows i: Σ_j A[i][j] y_j <= 1; labels row i -> i, y_j = 0 -> n + j
        let qy = vertices(m, n, &|i, j| bm.a(i, j), &|j| n + j, &|i| i, &mut col.run);
        let qy = match qy {
            Ok(v) => v,
            Err(t) => return col.finish_exhaustive(VERTEX, t),
        };
        let all = if n + m == 64 {
            u64::MAX
        } else {
            (1u64 << (n + m)) - 1
        };
        for vx in &px {
            for vy in &qy {
                if vx.labels | vy.labels == all {
                    if let Some(p) = normalised(&vx.point, &vy.point) {
                        if let Some(t) = col.offer(p)? {
                            return col.finish_exhaustive(VERTEX, t);
                        }
                    }
                }
            }
        }
        col.finish_exhaustive(VERTEX, Termination::Complete)
    }
}

/// Which Lemke–Howson paths to follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LemkeHowsonStart {
    /// One path from the artificial equilibrium, dropping this label (0..n are the row
    /// player's actions, n..n+m the column player's).
    Label(usize),
    /// One path from the artificial equilibrium for each of the n + m labels.
    EachLabel,
    /// Every equilibrium reachable by Lemke–Howson paths from the artificial equilibrium
    /// and, recursively, from each equilibrium found, dropping every label (what Gambit's
    /// `lcp` reports as "all accessible equilibria").
    Accessible,
}

/// The Lemke–Howson complementary pivoting algorithm for two-player games, with
/// lexicographic ratio tests (so degenerate games do not cycle).
///
/// Every path ends at an equilibrium; different starting labels may reach different
/// ones. Equilibria are reported to the callback in the order found, and returned
/// sorted lexicographically when the search completes. An iteration is one pivot.
///
/// Paths, labels and the degeneracy rule are those of Gambit's `lcp` on a strategic
/// game (`NashLcpStrategySolver::AllLemke` in `src/solvers/lcp/nfglcp.cc`,
/// `LHTableau::LemkePath` and `LemkeTableau::ExitIndex` in `src/solvers/linalg/`), so
/// [`LemkeHowson::all`] reaches the same equilibria as Gambit's `lcp`, degenerate games
/// included: the row player's tableau `r + A y = 1` and the column player's
/// `Bᵀx + s = 1`, label `i < n` for the row player's action i (`x_i` or `r_i`) and `n + j`
/// for the column player's action j (`s_j` or `y_j`); dropping a label enters its
/// variable where it is nonbasic, and each leaving label's complement enters next, until
/// the dropped label leaves. The leaving row is the one with the smallest ratio
/// rhs / pivot; ties are broken by the slack columns of that tableau in label order,
/// keeping the rows with the *largest* ratio column / pivot — the lexicographic rule for
/// the right-hand side perturbed to `1 − (ε, ε², …)`. (The other sign, `1 + (ε, ε², …)`,
/// is equally valid but takes other paths in degenerate games and reaches other sets of
/// equilibria.) Unlike Gambit, an equilibrium reached by several complementary bases
/// (a degenerate point) is reported once, and the payoffs are rescaled per player rather
/// than shifted by one constant common to both players; that shift changed no set of
/// equilibria in any game tested and is poorly conditioned in floating point
/// (`docs/validation.md`).
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::LemkeHowson;
/// let pennies = DenseGame::from_bimatrix(
///     &[vec![-1.0, 1.0], vec![1.0, -1.0]],
///     &[vec![1.0, -1.0], vec![-1.0, 1.0]],
/// )?;
/// let s = LemkeHowson::from_label(0).solve(&pennies, &Limits::default())?;
/// let eq = &s.mixed()[0];
/// assert!((eq.strategy(0)[0] - 0.5).abs() < 1e-12 && (eq.strategy(1)[1] - 0.5).abs() < 1e-12);
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// Each path takes O((n+m)·n·m) per pivot; the number of pivots is exponential in the
/// worst case (Savani–von Stengel) and small in practice.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LemkeHowson {
    /// Which paths to follow.
    pub start: LemkeHowsonStart,
}

impl LemkeHowson {
    /// One path, dropping `label`.
    #[must_use]
    pub fn from_label(label: usize) -> Self {
        Self {
            start: LemkeHowsonStart::Label(label),
        }
    }

    /// One path per starting label.
    #[must_use]
    pub fn each_label() -> Self {
        Self {
            start: LemkeHowsonStart::EachLabel,
        }
    }

    /// All equilibria accessible by Lemke–Howson paths.
    #[must_use]
    pub fn all() -> Self {
        Self {
            start: LemkeHowsonStart::Accessible,
        }
    }
}

impl Default for LemkeHowson {
    fn default() -> Self {
        Self::all()
    }
}

/// The two tableaux of Lemke–Howson: `p` for the row player's x (rows = columns of B),
/// `q` for the column player's y (rows = rows of A).
#[derive(Clone)]
struct LhState {
    p: Tableau,
    q: Tableau,
    n: usize,
    m: usize,
}

impl LhState {
    fn artificial(bm: &Bimatrix) -> Self {
        let (n, m) = (bm.n, bm.m);
        let vars = n + m;
        // P: Bᵀx + s = 1, x_i has label i, s_j label n + j
        let mut pd = vec![0.0; m * (vars + 1)];
        for j in 0..m {
            for i in 0..n {
                pd[j * (vars + 1) + i] = bm.b(i, j);
            }
            pd[j * (vars + 1) + n + j] = 1.0;
            pd[j * (vars + 1) + vars] = 1.0;
        }
        // Q: r + A y = 1, r_i has label i, y_j label n + j
        let mut qd = vec![0.0; n * (vars + 1)];
        for i in 0..n {
            qd[i * (vars + 1) + i] = 1.0;
            for j in 0..m {
                qd[i * (vars + 1) + n + j] = bm.a(i, j);
            }
            qd[i * (vars + 1) + vars] = 1.0;
        }
        Self {
            p: Tableau {
                data: pd,
                rows: m,
                vars,
                basis: (n..n + m).collect(),
                slack: (n..n + m).collect(),
            },
            q: Tableau {
                data: qd,
                rows: n,
                vars,
                basis: (0..n).collect(),
                slack: (0..n).collect(),
            },
            n,
            m,
        }
    }

    /// Follows the path dropping `label`; `Err` on a limit, `Ok(false)` if a ratio test
    /// failed (numerical trouble).
    fn follow(&mut self, label: usize, run: &mut Run<'_>) -> Result<bool, Termination> {
        let mut entering = label;
        let mut in_p = !self.p.is_basic(label);
        loop {
            if let Some(t) = run.tick(1) {
                return Err(t);
            }
            let tab = if in_p { &mut self.p } else { &mut self.q };
            let Some(r) = tab.ratio_row(entering) else {
                return Ok(false);
            };
            let leaving = tab.basis[r];
            tab.pivot(r, entering);
            if leaving == label {
                return Ok(true);
            }
            entering = leaving;
            in_p = !in_p;
        }
    }

    fn key(&self) -> (Vec<usize>, Vec<usize>) {
        let mut a = self.p.basis.clone();
        let mut b = self.q.basis.clone();
        a.sort_unstable();
        b.sort_unstable();
        (a, b)
    }

    fn profile(&self) -> Option<MixedProfile> {
        let x: Vec<f64> = (0..self.n).map(|i| self.p.value(i)).collect();
        let y: Vec<f64> = (0..self.m).map(|j| self.q.value(self.n + j)).collect();
        normalised(&x, &y)
    }
}

impl<G: Game + ?Sized> Solver<G> for LemkeHowson {
    fn name(&self) -> &'static str {
        "lemke-howson"
    }

    fn solve_with(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error> {
        let bm = Bimatrix::new(game, limits)?;
        let labels = bm.n + bm.m;
        let start = LhState::artificial(&bm);
        let mut col = Collector::new(game, limits, on_equilibrium);
        let initial: Vec<usize> = match self.start {
            LemkeHowsonStart::Label(l) => {
                if l >= labels {
                    return Err(Error::ActionOutOfRange {
                        player: usize::from(l >= bm.n),
                        action: l,
                        actions: labels,
                    });
                }
                vec![l]
            }
            LemkeHowsonStart::EachLabel | LemkeHowsonStart::Accessible => (0..labels).collect(),
        };
        let recurse = self.start == LemkeHowsonStart::Accessible;
        let mut visited = vec![start.key()];
        let mut queue = vec![start];
        let mut first = true;
        while let Some(state) = queue.pop() {
            let from: &[usize] = if first { &initial } else { &[] };
            let all: Vec<usize> = (0..labels).collect();
            let from = if first || !recurse { from } else { &all };
            first = false;
            for &l in from {
                let mut s = state.clone();
                match s.follow(l, &mut col.run) {
                    Err(t) => return Ok(col.finish(t)),
                    Ok(false) => continue,
                    Ok(true) => {}
                }
                let key = s.key();
                if visited.contains(&key) {
                    continue;
                }
                visited.push(key);
                if let Some(p) = s.profile() {
                    if let Some(t) = col.offer(p)? {
                        return Ok(col.finish(t));
                    }
                }
                if recurse {
                    queue.push(s);
                }
            }
        }
        Ok(col.finish(Termination::Complete))
    }
}
