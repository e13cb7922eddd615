//! N-player mixed equilibria by the global Newton method (the method of Gambit's `gnm`,
//! after Govindan and Wilson 2003).

use std::cell::RefCell;
use std::collections::HashMap;

use crate::error::Error;
use crate::game::Game;
use crate::profile::MixedProfile;
use crate::solver::{Equilibrium, Run, Solution, Termination};

use super::expect::{Expectations, Scratch};
use super::liap::SplitMix;
use super::linalg::{Broyden, Lu, solve};
use super::nplayer::{OnTables, Tables, tables_solver};
use super::regret::max_regret;

/// Mixed equilibria of an N-player game on the path of the global Newton method: a
/// homotopy from a perturbed game with a unique equilibrium back to the game, followed
/// by a predictor–corrector method; every equilibrium the path crosses is reported.
///
/// **The homotopy.** Write `V_i(a; σ)` for player `i`'s payoff (minus its cost,
/// rescaled into `[−1, 0]`) of strategy `a` against `σ_{-i}`, and `r(z)` for the
/// profile whose strategy `i` is the Euclidean projection of `z_i` onto the simplex.
/// By Kohlberg and Mertens' structure theorem, `σ` is an equilibrium of the game with
/// bonus `g` (payoff `V_i(a) + g_i(a)`) exactly when `σ = r(z)` for a zero of
/// `H(z, λ) = z − r(z) − V(r(z)) − λ b` at `λ b = g`. The bonus `b` gives each
/// player's strategy `s_i` (drawn from `seed`) 1 and the others a draw of `U[0, ½)`;
/// at `λ = 3` it makes `s` strictly dominant, so that game's one equilibrium is the
/// pure profile `s` and `(z₀, 3)` with `z₀ = s + V(s) + 3b` is a zero of `H`. For a
/// generic `b` the zeros of `H` near it form a piecewise smooth path (smooth between
/// changes of the support of `r(z)`) that goes from `λ = +∞` to `λ = −∞`, and every
/// crossing of `λ = 0` is an equilibrium of the game — an odd number of them.
///
/// **Path following.** The tangent `t` solves `DH(z, λ) t = 0`, oriented so that the
/// determinant of `[DH; tᵀ]` keeps the sign it has at the start (where `λ` decreases):
/// the path's orientation, which does not flip where `λ` turns. Where a strategy enters
/// or leaves the support, the step ends on the piece's boundary (found exactly, by
/// Newton's method with the boundary's equation) and the next piece's tangent gets the
/// same orientation. Each step predicts `y + h t` and corrects on `H = 0` orthogonally
/// to the previous tangent by Broyden's method (the Jacobian of the step's start with
/// rank-one updates, kept while the residual falls by 0.6 per iteration and refreshed
/// when it does not; only `H` itself, the expected cost of each action, is evaluated in
/// between), then by Newton's method if that fails other than by a residual that
/// grows, which ends the step at once. A step whose corrector does not converge is
/// halved, one that converges within 7 iterations lengthens the next (up to
/// `max_step`). Between two points on either side of `λ = 0` the zero of `H(·, 0)` is
/// found by Newton's method from the interpolated point (a step whose zero Newton's
/// method does not reach inside the piece is halved, down to 10⁻³; its iterate of least
/// residual is kept), and `r(z)` there (polished, below) is reported when its measured
/// regret is at most `tolerance × (max cost − min cost)`.
///
/// **Degenerate games.** The path is followed on the game with every (rescaled) cost
/// moved by at most `perturbation / 2` (a seeded draw), which makes a degenerate game's
/// path generic; its crossings are equilibria of the game itself to within that
/// perturbation; each is polished on the game itself (Newton's method on its support's
/// indifference equations), and kept if that lowers its regret. A step whose
/// corrector moves farther than `0.3 h` from the prediction, or that turns by more than
/// 25° within one piece, is halved (it may have jumped to another branch); a path that
/// enters a piece where it has entered before has jumped onto a closed loop of the
/// solution set and stalls. A stalled path is followed by up to `restarts` others, from
/// the seeds `seed + 1, …` (other bonus vectors and perturbations); equilibria of all of
/// them are reported.
///
/// **Ends.** The run ends, [`Termination::Complete`], when a path passes
/// `λ = lambda_end`; with [`Termination::Stalled`] if every path stalls (its step
/// collapses below 1e-12, it loops, or it takes `max_steps` steps); with
/// [`Termination::IterationLimit`] / [`Termination::TimeLimit`] when a budget of
/// [`Limits`](crate::solver::Limits) runs out — each keeps what it has reported. An
/// iteration is one predictor–corrector step (a halved step counts again).
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::{GlobalNewton, max_regret};
/// // Three players pay 1 when alone on their action; player 2 pays 0.5 more for action 1.
/// let g = DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2])?, |i, p| {
///     let alone = p.iter().filter(|&&a| a == p[i]).count() == 1;
///     f64::from(u8::from(alone)) + if i == 2 && p[2] == 1 { 0.5 } else { 0.0 }
/// })?;
/// let s = GlobalNewton::default().solve(&g, &Limits::default())?;
/// assert!(s.is_complete() && s.mixed().len() % 2 == 1);
/// for p in s.mixed() {
///     assert!(max_regret(&g, &p, &Limits::default())? <= 1e-9 * 1.5);
/// }
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// Each corrector iteration evaluates the expected costs and their cross-derivatives in
/// O(P · n²) for P profiles and n players and solves a `(Σ k_i + 1)`-square system.
/// The number of steps depends on the path's length, which is not bounded polynomially.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct GlobalNewton {
    /// Target regret, relative to the game's cost range (default 1e-9).
    pub tolerance: f64,
    /// Seed of the bonus vector `b` (default 0).
    pub seed: u64,
    /// The path is followed until `λ` passes this value (default −10).
    pub lambda_end: f64,
    /// Longest predictor step (default 1; on the scale of a payoff range of 1).
    pub max_step: f64,
    /// Steps before the run is declared stalled (default 1,000,000).
    pub max_steps: u64,
    /// Size of the perturbation of the costs (rescaled into `[0, 1]`) the path is
    /// followed on (default 2e-10): it makes degenerate games generic.
    pub perturbation: f64,
    /// Paths tried after one that stalls, each from the next seed (default 7).
    pub restarts: u32,
}

impl Default for GlobalNewton {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            seed: 0,
            lambda_end: -10.0,
            max_step: 1.0,
            max_steps: 1_000_000,
            perturbation: 2e-10,
            restarts: 7,
        }
    }
}

impl GlobalNewton {
    /// The default method with the bonus vector drawn from `seed` (another path, which
    /// may cross other equilibria).
    #[must_use]
    pub fn with_seed(seed: u64) -> Self {
        Self {
            seed,
            ..Self::default()
        }
    }
}

/// The homotopy of one game and bonus vector.
struct Homotopy<'t> {
    t: &'t Tables,
    b: Vec<f64>,
    /// the expected costs of the last evaluation (reused buffers)
    scratch: RefCell<Expectations>,
    /// the expected costs of each action, scratch and the profile, for
    /// [`Homotopy::residual`]
    costs: RefCell<(Vec<f64>, Scratch, Vec<Vec<f64>>)>,
}

/// `H` and its Jacobian at one point of one piece.
struct Eval {
    h: Vec<f64>,
    /// `d × (d + 1)`, row-major
    jac: Vec<f64>,
}

/// The last equation of a corrector: steps orthogonal to the row its factorisation
/// was built with, or the boundary `g_k = 0` of the piece.
enum Last {
    Orthogonal,
    Boundary(usize),
}

impl Homotopy<'_> {
    /// Each player's `v_i` on the piece `s`: `Σ_{a∈S_i} (z_a − v_i) = 1`.
    fn values(&self, z: &[f64], s: &[bool]) -> Vec<f64> {
        let t = self.t;
        (0..t.n)
            .map(|i| {
                let o = t.offsets[i];
                let range = o..o + t.space.actions()[i];
                let (sum, count) = range
                    .filter(|&k| s[k])
                    .fold((0.0, 0.0), |(a, c), k| (a + z[k], c + 1.0));
                (sum - 1.0) / count
            })
            .collect()
    }

    /// `r(z)` on the piece `s` (its linear extension beyond the piece): `z_a − v_i` on
    /// the support, 0 off it.
    fn sigma(&self, z: &[f64], s: &[bool]) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        self.sigma_into(z, s, &mut out);
        out
    }

    /// [`Homotopy::sigma`] into `out` (its rows reused).
    fn sigma_into(&self, z: &[f64], s: &[bool], out: &mut Vec<Vec<f64>>) {
        let t = self.t;
        out.resize(t.n, Vec::new());
        for (i, row) in out.iter_mut().enumerate() {
            let o = t.offsets[i];
            let range = o..o + t.space.actions()[i];
            let (sum, count) = range
                .clone()
                .filter(|&k| s[k])
                .fold((0.0, 0.0), |(a, c), k| (a + z[k], c + 1.0));
            let v = (sum - 1.0) / count;
            row.clear();
            row.extend(range.map(|k| if s[k] { z[k] - v } else { 0.0 }));
        }
    }

    /// The piece's constraints, `≤ 0` inside it: `−σ_a` on the support, `z_a − v_i`
    /// off it.
    fn slack(&self, z: &[f64], s: &[bool]) -> Vec<f64> {
        let t = self.t;
        let v = self.values(z, s);
        (0..t.d)
            .map(|k| {
                let g = z[k] - v[self.player(k)];
                if s[k] { -g } else { g }
            })
            .collect()
    }

    fn player(&self, k: usize) -> usize {
        self.t.offsets.partition_point(|&o| o <= k) - 1
    }

    /// `H(y)` and `DH(y)` for `y = (z, λ)` on the piece `s`.
    fn eval(&self, y: &[f64], s: &[bool]) -> Eval {
        let t = self.t;
        let d = t.d;
        let actions = t.space.actions();
        let mut buffers = self.costs.borrow_mut();
        let sigma = &mut buffers.2;
        self.sigma_into(&y[..d], s, sigma);
        let mut ex = self.scratch.borrow_mut();
        t.expect_into(sigma, &mut ex);
        let lambda = y[d];
        let mut h = vec![0.0; d];
        // room for the row a factorisation appends
        let mut jac = Vec::with_capacity((d + 1) * (d + 1));
        jac.resize(d * (d + 1), 0.0);
        for (i, row) in sigma.iter().enumerate() {
            for (a, &p) in row.iter().enumerate() {
                let k = t.offsets[i] + a;
                h[k] = y[k] - p + ex.e[k] - lambda * self.b[k];
                let row = &mut jac[k * (d + 1)..(k + 1) * (d + 1)];
                row[k] = 1.0;
                row[d] = -self.b[k];
            }
        }
        // − Dr + M Dr, where M[(i,a),(j,b)] = ∂e_i(a)/∂σ_j(b) and Dr is block
        // diagonal: δ − 1/|S_j| on each support S_j
        let mut support = Vec::with_capacity(actions.iter().max().copied().unwrap_or(0));
        for j in 0..t.n {
            let oj = t.offsets[j];
            let kj = actions[j];
            support.clear();
            support.extend((0..kj).filter(|&b| s[oj + b]));
            let inv = 1.0 / support.len() as f64;
            for (i, &ki) in actions.iter().enumerate() {
                for a in 0..ki {
                    let k = t.offsets[i] + a;
                    let row = &mut jac[k * (d + 1)..(k + 1) * (d + 1)];
                    if i == j {
                        if s[k] {
                            for &b in &support {
                                row[oj + b] -= f64::from(u8::from(a == b)) - inv;
                            }
                        }
                        continue;
                    }
                    let mm = &ex.block(t.n, i, j, ki * kj)[a * kj..(a + 1) * kj];
                    let mean: f64 = support.iter().map(|&b| mm[b]).sum::<f64>() * inv;
                    for &b in &support {
                        row[oj + b] += mm[b] - mean;
                    }
                }
            }
        }
        Eval { h, jac }
    }

    /// `H(y)` alone for `y = (z, λ)` on the piece `s` (no derivatives: the expected
    /// costs of each action only).
    fn residual(&self, y: &[f64], s: &[bool]) -> Vec<f64> {
        let t = self.t;
        let d = t.d;
        let mut buffers = self.costs.borrow_mut();
        let (e, w, sigma) = &mut *buffers;
        self.sigma_into(&y[..d], s, sigma);
        t.action_costs_into(sigma, e, w);
        // room for the corrector's last equation
        let mut h = Vec::with_capacity(d + 1);
        h.resize(d, 0.0);
        for (i, row) in sigma.iter().enumerate() {
            for (a, &p) in row.iter().enumerate() {
                let k = t.offsets[i] + a;
                h[k] = y[k] - p + e[k] - y[d] * self.b[k];
            }
        }
        h
    }

    /// The gradient of the constraint `g_k` of the piece `s` (in `z`; 0 in `λ`).
    fn slack_gradient(&self, k: usize, s: &[bool]) -> Vec<f64> {
        let t = self.t;
        let i = self.player(k);
        let o = t.offsets[i];
        let range = o..o + t.space.actions()[i];
        let count = range.clone().filter(|&c| s[c]).count() as f64;
        let sign = if s[k] { -1.0 } else { 1.0 };
        let mut g = vec![0.0; t.d + 1];
        g[k] = sign;
        for c in range.filter(|&c| s[c]) {
            g[c] -= sign / count;
        }
        g
    }

    /// The tangent where `DH` is `jac`, oriented by `orientation` (the sign of
    /// `det [DH; tᵀ]`), using `prev` for the last row, and the factorisation of that
    /// matrix; `None` if it is singular.
    fn tangent(&self, jac: &[f64], prev: &[f64], orientation: f64) -> Option<(Vec<f64>, Lu)> {
        let mut a = Vec::with_capacity(jac.len() + prev.len());
        a.extend_from_slice(jac);
        a.extend_from_slice(prev);
        let lu = Lu::new(a, self.t.d + 1)?;
        Some((null_vector(&lu, orientation), lu))
    }

    /// Newton's method on `H = 0` on the piece `s` from `y`, with `last` as the extra
    /// equation (whose row is `row`), as Broyden's method: the Jacobian `lu` (of the
    /// step's start) with the rank-one ("good" Broyden) updates of the steps taken since,
    /// kept while the residual falls to 0.6 of the last one per iteration, and refreshed
    /// at the current point (up to 3 times) when it does not; with `newton`, refreshed at
    /// every iteration (until the residual fails to halve). A residual that grows ends
    /// it (the step is too long). The point if it converges within 16 iterations.
    fn correct(
        &self,
        mut y: Vec<f64>,
        s: &[bool],
        last: &Last,
        row: &[f64],
        lu: &Lu,
        newton: bool,
    ) -> Result<Corrected, Grew> {
        let n = self.t.d + 1;
        let mut previous = f64::INFINITY;
        let mut fresh: Option<Lu> = None;
        let mut refreshes = 0;
        let mut broyden = Broyden::default();
        for it in 0..16 {
            let mut rhs = self.residual(&y, s);
            let res = norm(&rhs);
            let gap = match last {
                Last::Orthogonal => 0.0,
                Last::Boundary(k) => self.slack(&y[..n - 1], s)[*k],
            };
            if res <= 1e-11 && gap.abs() <= 1e-13 {
                return Ok(Corrected { y, iterations: it });
            }
            // a residual that grows: the step is too long (or, for Newton's method,
            // one that fails to halve)
            if !res.is_finite() || res > previous || (newton && it > 1 && res > 0.5 * previous) {
                return Err(Grew(!newton && res > previous));
            }
            if it > 0 && (newton || res > 0.6 * previous) {
                if !newton && refreshes == 3 {
                    return Err(Grew(false));
                }
                refreshes += 1;
                let mut a = self.eval(&y, s).jac;
                a.extend_from_slice(row);
                fresh = Some(Lu::new(a, n).ok_or(Grew(false))?);
                broyden.clear();
            }
            previous = res;
            for v in &mut rhs {
                *v = -*v;
            }
            rhs.push(-gap);
            fresh.as_ref().unwrap_or(lu).solve(&mut rhs);
            broyden.step(&mut rhs).ok_or(Grew(false))?;
            for (v, dv) in y.iter_mut().zip(&rhs) {
                *v += dv;
            }
        }
        Err(Grew(false))
    }

    /// The zero of `H(·, 0)` on the piece `s` near `z` by Newton's method, as a profile,
    /// and whether it is one: Newton's method converged there, and inside the piece (no
    /// negative probability).
    fn zero_at_lambda_0(&self, mut z: Vec<f64>, s: &[bool]) -> (Vec<Vec<f64>>, bool) {
        let d = self.t.d;
        // the iterate of least residual (Newton's method may run off where its system is
        // nearly singular)
        let mut best = (f64::INFINITY, z.clone());
        for _ in 0..30 {
            let mut y = z.clone();
            y.push(0.0);
            let ev = self.eval(&y, s);
            let res = norm(&ev.h);
            if res < best.0 {
                best = (res, z.clone());
            }
            if res <= 1e-15 {
                break;
            }
            let mut a: Vec<f64> = (0..d)
                .flat_map(|r| ev.jac[r * (d + 1)..r * (d + 1) + d].iter().copied())
                .collect();
            let mut rhs: Vec<f64> = ev.h.iter().map(|v| -v).collect();
            if solve(&mut a, &mut rhs, d).is_none() {
                break;
            }
            for (v, dv) in z.iter_mut().zip(&rhs) {
                *v += dv;
            }
        }
        let sigma = self.sigma(&best.1, s);
        let inside = sigma.iter().flatten().all(|&p| p >= -1e-9);
        (sigma, best.0 <= 1e-9 && inside)
    }
}

/// The unit vector `t` with `DH t = 0` from the factors `lu` of `[DH; cᵀ]` (any `c`
/// with `cᵀ t ≠ 0`), oriented so that `det [DH; tᵀ]` has the sign `orientation`: the
/// determinant is linear in its last row, and `[DH; cᵀ] x = e_n` gives `cᵀ x = 1`, so
/// `det [DH; xᵀ]` has the sign of `det [DH; cᵀ]`.
fn null_vector(lu: &Lu, orientation: f64) -> Vec<f64> {
    let n = lu.len();
    let mut x = vec![0.0; n];
    x[n - 1] = 1.0;
    lu.solve(&mut x);
    let scale = lu.sign() * orientation / norm(&x);
    for v in &mut x {
        *v *= scale;
    }
    x
}

/// A corrector that failed; `Grew(true)` when Broyden's method saw its residual grow
/// (the step is too long).
struct Grew(bool);

/// A converged corrector: the point and the iterations it took.
struct Corrected {
    y: Vec<f64>,
    iterations: usize,
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// What the path calls at a crossing of `λ = 0`, with the profile there: `Some` ends the
/// search.
type OnZero<'f> = dyn FnMut(&mut Run<'_>, Vec<Vec<f64>>) -> Option<Termination> + 'f;

/// Where the path is: a point, its piece, its tangent, `DH` there and the factorisation
/// of `DH` with the previous tangent as last row (the next step's corrector).
struct Point {
    y: Vec<f64>,
    s: Vec<bool>,
    t: Vec<f64>,
    jac: Vec<f64>,
    /// the previous tangent (the last row of `lu`)
    prev: Vec<f64>,
    lu: Lu,
}

impl GlobalNewton {
    /// The game's tables with every cost moved by a draw of `perturbation × U[−½, ½)`.
    fn perturbed(&self, t: &Tables) -> Tables {
        let mut p = t.clone();
        let mut rng = SplitMix(self.seed ^ 0x5EED_0F6A_3E00);
        for row in &mut p.costs {
            for c in row.iter_mut() {
                *c += self.perturbation * (rng.next_f64() - 0.5);
            }
        }
        p
    }

    /// The bonus vector and the start of the path: `(z₀, λ₀)` and its (pure) support.
    fn start(&self, t: &Tables) -> (Vec<f64>, Vec<f64>, Vec<bool>) {
        let mut rng = SplitMix(self.seed);
        let actions = t.space.actions();
        let mut b = Vec::with_capacity(t.d);
        let mut support = Vec::with_capacity(t.d);
        let mut pure: Vec<Vec<f64>> = Vec::with_capacity(t.n);
        for &k in actions {
            let s = ((rng.next_f64() * k as f64) as usize).min(k - 1);
            let mut row = vec![0.0; k];
            row[s] = 1.0;
            for a in 0..k {
                b.push(if a == s { 1.0 } else { 0.5 * rng.next_f64() });
                support.push(a == s);
            }
            pure.push(row);
        }
        let lambda0 = 3.0;
        let e = t.action_costs(&pure);
        let mut y: Vec<f64> = Vec::with_capacity(t.d + 1);
        for (i, row) in pure.iter().enumerate() {
            for (a, &p) in row.iter().enumerate() {
                y.push(p - e[i][a] + lambda0 * b[t.offsets[i] + a]);
            }
        }
        y.push(lambda0);
        (b, y, support)
    }

    /// One step from `p`: to the next point on its piece, or to the piece's boundary
    /// and into the next piece; `Err(true)` to retry with a shorter step, `Err(false)`
    /// on failure. `crossing` receives the equilibrium if the step crosses `λ = 0`.
    fn step(
        hom: &Homotopy<'_>,
        p: &Point,
        h: f64,
        orientation: f64,
        crossing: &mut Option<Vec<Vec<f64>>>,
    ) -> Result<(Point, usize), bool> {
        let d = hom.t.d;
        let pred: Vec<f64> = p.y.iter().zip(&p.t).map(|(a, b)| a + h * b).collect();
        // Broyden's method first, Newton's method if it fails other than by a growing
        // residual (the step is too long: shortened)
        let correct = |newton| {
            hom.correct(
                pred.clone(),
                &p.s,
                &Last::Orthogonal,
                &p.prev,
                &p.lu,
                newton,
            )
        };
        let next = match correct(false) {
            Ok(c) => c,
            Err(Grew(true)) => return Err(true),
            Err(Grew(false)) => correct(true).map_err(|_| true)?,
        };
        let its = next.iterations;
        // a corrector that moves far from the prediction may have jumped to another
        // branch of the path
        let moved = next
            .y
            .iter()
            .zip(&pred)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>();
        if moved.sqrt() > 0.3 * h {
            return Err(true);
        }
        let g1 = hom.slack(&next.y[..d], &p.s);
        let (mut s, mut end) = (p.s.clone(), next.y);

        if let Some(first) = first_crossing(&hom.slack(&p.y[..d], &p.s), &g1) {
            let (w, k) = first;
            let guess: Vec<f64> = p.y.iter().zip(&end).map(|(a, b)| a + w * (b - a)).collect();
            let mut a = p.jac.clone();
            let row = hom.slack_gradient(k, &p.s);
            a.extend_from_slice(&row);
            let lu = Lu::new(a, d + 1).ok_or(true)?;
            let yb = [false, true]
                .into_iter()
                .find_map(|newton| {
                    hom.correct(guess.clone(), &p.s, &Last::Boundary(k), &row, &lu, newton)
                        .ok()
                })
                .ok_or(true)?
                .y;
            if hom
                .slack(&yb[..d], &p.s)
                .iter()
                .enumerate()
                .any(|(c, &g)| c != k && g > 1e-12)
            {
                return Err(true);
            }
            end = yb;
            s[k] = !s[k];
        }
        let (l0, l1) = (p.y[d], end[d]);
        if (l0 > 0.0) != (l1 > 0.0) {
            let w = l0 / (l0 - l1);
            let z: Vec<f64> = (0..d).map(|k| p.y[k] + w * (end[k] - p.y[k])).collect();
            let (sigma, found) = hom.zero_at_lambda_0(z, &p.s);
            // a shorter step starts Newton's method nearer the zero (where its system is
            // singular, as on a continuum of equilibria, the last try is reported)
            if !found && h > 1e-3 {
                return Err(true);
            }
            *crossing = Some(sigma);
        }
        let jac = hom.eval(&end, &s).jac;
        let (t, lu) = hom.tangent(&jac, &p.t, orientation).ok_or(false)?;
        // within a piece the path is smooth: a sharp turn means the step was too long
        let turn: f64 = t.iter().zip(&p.t).map(|(a, b)| a * b).sum();
        if s == p.s && turn < 0.9 && h > 1e-9 {
            return Err(true);
        }
        Ok((
            Point {
                y: end,
                s,
                t,
                jac,
                prev: p.t.clone(),
                lu,
            },
            its,
        ))
    }

    /// Follows the path, calling `found` at each crossing of `λ = 0`; the termination.
    fn follow(
        &self,
        hom: &Homotopy<'_>,
        y: Vec<f64>,
        s: Vec<bool>,
        run: &mut Run<'_>,
        found: &mut OnZero<'_>,
    ) -> Termination {
        let d = hom.t.d;
        let mut t: Vec<f64> = hom.b.iter().map(|v| -v).collect();
        t.push(-1.0);
        let scale = 1.0 / norm(&t);
        for v in &mut t {
            *v *= scale;
        }
        let jac = hom.eval(&y, &s).jac;
        let mut a = jac.clone();
        a.extend_from_slice(&t);
        let Some(lu) = Lu::new(a, d + 1) else {
            return Termination::Stalled;
        };
        let orientation = lu.sign();
        let mut p = Point {
            y,
            s,
            prev: t.clone(),
            t,
            jac,
            lu,
        };
        let mut h = self.max_step;
        let mut visited: HashMap<Vec<bool>, Vec<Vec<f64>>> = HashMap::new();
        for _ in 0..self.max_steps {
            if let Some(term) = run.tick(1) {
                return term;
            }
            let mut crossing = None;
            match Self::step(hom, &p, h, orientation, &mut crossing) {
                Ok((next, its)) => {
                    if next.s != p.s && revisits(&mut visited, &next) {
                        return Termination::Stalled;
                    }
                    p = next;
                    if its <= 7 {
                        h = (h * 2.0).min(self.max_step);
                    }
                }
                Err(true) if h > 1e-12 => {
                    h /= 2.0;
                    continue;
                }
                Err(_) => return Termination::Stalled,
            }
            if let Some(sigma) = crossing
                && let Some(term) = found(run, sigma)
            {
                return term;
            }
            if p.y[d] < self.lambda_end {
                return Termination::Complete;
            }
        }
        Termination::Stalled
    }
}

/// Records the point where the path entered a piece; whether it had entered that piece
/// there before (the path has jumped onto a closed loop of the solution set, which a
/// degenerate game may have close to the path).
fn revisits(visited: &mut HashMap<Vec<bool>, Vec<Vec<f64>>>, p: &Point) -> bool {
    let seen = visited.entry(p.s.clone()).or_default();
    let close = |q: &Vec<f64>| q.iter().zip(&p.y).all(|(a, b)| (a - b).abs() <= 1e-9);
    if seen.iter().any(close) {
        return true;
    }
    seen.push(p.y.clone());
    false
}

/// The first constraint to pass 0 on the segment from `g0` to `g1` (values at its
/// ends): the fraction of the segment and the constraint's index.
fn first_crossing(g0: &[f64], g1: &[f64]) -> Option<(f64, usize)> {
    g0.iter()
        .zip(g1)
        .enumerate()
        .filter(|(_, (_, b))| **b > 1e-12)
        .map(|(k, (a, b))| ((-a).max(0.0) / (b - a), k))
        .min_by(|x, y| x.0.total_cmp(&y.0))
}

tables_solver!(GlobalNewton, "gnm");

impl GlobalNewton {
    /// Solves the game of `c`, as [`Solver::solve_with`](crate::solver::Solver::solve_with).
    fn on_tables<G: Game + ?Sized>(&self, c: OnTables<'_, '_, G>) -> Result<Solution, Error> {
        let (game, t, mut run, limits) = c.into_parts();
        let mut found: Vec<MixedProfile> = Vec::new();
        let mut error = None;
        let target = self.tolerance;
        let mut on_zero = |run: &mut Run<'_>, sigma: Vec<Vec<f64>>| {
            // the crossing is an equilibrium of the perturbed game: polished on the
            // game itself, it is usually exact
            // (on the piece's support first: one short Newton solve)
            let support: Vec<Vec<usize>> = sigma
                .iter()
                .map(|row| (0..row.len()).filter(|&a| row[a] > 0.0).collect())
                .collect();
            let mut p = MixedProfile::from_raw(sigma);
            let mut regret = t.regret(p.probabilities());
            let polish =
                |q: Option<(MixedProfile, f64)>, p: &mut MixedProfile, regret: &mut f64| {
                    if let Some((q, r)) = q
                        && r < *regret
                    {
                        (*p, *regret) = (q, r);
                    }
                };
            let on_support = t.polish_on(&p, &support).map(|q| {
                let r = t.regret(q.probabilities());
                (q, r)
            });
            polish(on_support, &mut p, &mut regret);
            if regret > 1e-13 {
                polish(t.polish_scored(&p), &mut p, &mut regret);
            }
            if regret > target {
                return None;
            }
            if found.iter().any(|q| q.distance(&p) < 1e-6) {
                return None;
            }
            found.push(p.clone());
            match max_regret(game, &p, limits) {
                Ok(regret) => run.report(Equilibrium::Mixed { profile: p, regret }),
                Err(e) => {
                    error = Some(e);
                    Some(Termination::Stopped)
                }
            }
        };
        let mut termination = Termination::Stalled;
        for attempt in 0..=self.restarts {
            let path = Self {
                seed: self.seed.wrapping_add(u64::from(attempt)),
                ..*self
            };
            let perturbed = path.perturbed(&t);
            let (b, y, support) = path.start(&perturbed);
            let hom = Homotopy {
                t: &perturbed,
                b,
                scratch: RefCell::default(),
                costs: RefCell::default(),
            };
            termination = path.follow(&hom, y, support, &mut run, &mut on_zero);
            if termination != Termination::Stalled {
                break;
            }
        }
        if let Some(e) = error {
            return Err(e);
        }
        Ok(run.finish(termination))
    }
}
