//! N-player mixed equilibria by minimising a Lyapunov function (Gambit's `liap`).

use crate::error::Error;
use crate::game::Game;
use crate::profile::MixedProfile;
use crate::solver::{Equilibrium, Run, Solution, Termination};

use super::nplayer::{OnTables, Tables, tables_solver};
use super::regret::max_regret;

/// Mixed equilibria of N-player games as the zeros of the Lyapunov function
/// `L(σ) = Σ_i Σ_a max(0, c_i(σ) − c_i(a, σ_{-i}))²` (the squared gains of every pure
/// deviation), which is ≥ 0 and 0 exactly at the Nash equilibria (the Lyapunov function
/// the objective of Gambit's `liap`).
///
/// From each start — the centroid first, then `starts − 1` profiles drawn uniformly
/// from the product of simplices with a generator seeded by `seed` — `L` is minimised
/// by projected gradient descent on the product of simplices (exact gradient, Armijo
/// backtracking). Every 25 steps, and when descent stalls, the support of the current
/// profile is "polished": Newton's method on the indifference equations of that
/// support (and, failing that, of the players' near-best replies). A start ends when
/// the regret, measured on the original game, is at most `tolerance × (max cost − min
/// cost)`; each distinct equilibrium found is reported with its measured regret.
/// A start that reaches no equilibrium within `max_steps` (a local minimum of `L`) is
/// dropped; if no start reaches one, the best profile met is reported with
/// [`Termination::Stalled`]. An iteration is one gradient step.
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::{Liapunov, max_regret};
/// // Three players pay 1 when alone on their action; player 2 pays 0.5 more for action 1.
/// let g = DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2])?, |i, p| {
///     let alone = p.iter().filter(|&&a| a == p[i]).count() == 1;
///     f64::from(u8::from(alone)) + if i == 2 && p[2] == 1 { 0.5 } else { 0.0 }
/// })?;
/// let s = Liapunov::default().solve(&g, &Limits::default())?;
/// assert!(s.is_complete() && !s.mixed().is_empty());
/// for p in s.mixed() {
///     assert!(max_regret(&g, &p, &Limits::default())? <= 1e-9 * 1.5);
/// }
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// Each step evaluates expected costs and their cross-derivatives in O(P · n²) for P
/// profiles and n players; a polish solves a (Σ support + n)-square system.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Liapunov {
    /// Number of starts (default 10; the first is the centroid).
    pub starts: usize,
    /// Seed of the random starts.
    pub seed: u64,
    /// Target regret, relative to the game's cost range (default 1e-9).
    pub tolerance: f64,
    /// Gradient steps per start (default 500).
    pub max_steps: usize,
}

impl Default for Liapunov {
    fn default() -> Self {
        Self {
            starts: 10,
            seed: 0,
            tolerance: 1e-9,
            max_steps: 500,
        }
    }
}

impl Liapunov {
    /// The default method with `starts` starts.
    #[must_use]
    pub fn with_starts(starts: usize) -> Self {
        Self {
            starts,
            ..Self::default()
        }
    }
}

/// `splitmix64`: a small seeded generator for the random starts.
pub(crate) struct SplitMix(pub(crate) u64);

impl SplitMix {
    pub(crate) fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A point drawn uniformly from the simplex of dimension `k − 1`.
    pub(crate) fn simplex(&mut self, k: usize) -> Vec<f64> {
        let w: Vec<f64> = (0..k).map(|_| -(1.0 - self.next_f64()).ln()).collect();
        let s: f64 = w.iter().sum();
        w.into_iter().map(|x| x / s).collect()
    }
}

/// Euclidean projection of `v` onto the probability simplex.
pub(crate) fn project_simplex(v: &mut [f64]) {
    let mut u = v.to_vec();
    u.sort_by(|a, b| b.total_cmp(a));
    let mut cum = 0.0;
    let mut theta = 0.0;
    for (j, &x) in u.iter().enumerate() {
        cum += x;
        let t = (cum - 1.0) / (j + 1) as f64;
        if x - t > 0.0 {
            theta = t;
        }
    }
    for x in v.iter_mut() {
        *x = (*x - theta).max(0.0);
    }
}

/// `L(σ)` and its gradient (one vector per player).
fn liap_and_gradient(t: &Tables, sigma: &[Vec<f64>]) -> (f64, Vec<Vec<f64>>) {
    let n = t.n;
    let actions = t.space.actions();
    let (e, m) = t.expectations(sigma);
    let mut value = 0.0;
    let mut grad: Vec<Vec<f64>> = actions.iter().map(|&k| vec![0.0; k]).collect();
    for i in 0..n {
        let v: f64 = e[i].iter().zip(&sigma[i]).map(|(a, b)| a * b).sum();
        let g: Vec<f64> = e[i].iter().map(|&ea| (v - ea).max(0.0)).collect();
        let gsum: f64 = g.iter().sum();
        value += g.iter().map(|x| x * x).sum::<f64>();
        if gsum == 0.0 {
            continue;
        }
        for (b, gr) in grad[i].iter_mut().enumerate() {
            *gr += 2.0 * e[i][b] * gsum;
        }
        for j in (0..n).filter(|&j| j != i) {
            let kj = actions[j];
            for b in 0..kj {
                let w: f64 = (0..actions[i])
                    .map(|a| sigma[i][a] * m[i][j][a * kj + b])
                    .sum();
                let s: f64 = (0..actions[i])
                    .map(|a| g[a] * (w - m[i][j][a * kj + b]))
                    .sum();
                grad[j][b] += 2.0 * s;
            }
        }
    }
    (value, grad)
}

/// What one start ended with.
enum Outcome {
    Equilibrium(MixedProfile),
    Best(MixedProfile),
    Limit(Termination, MixedProfile),
}

fn descend(
    t: &Tables,
    start: Vec<Vec<f64>>,
    target: f64,
    max_steps: usize,
    run: &mut Run<'_>,
) -> Outcome {
    let mut sigma = start;
    let (mut value, mut grad) = liap_and_gradient(t, &sigma);
    let mut step = 1.0;
    let mut stalled = 0;
    let try_polish = |sigma: &[Vec<f64>]| -> Option<MixedProfile> {
        let (p, r) = t.polish_scored(&MixedProfile::from_raw(sigma.to_vec()))?;
        (r <= target).then_some(p)
    };
    for k in 0..max_steps {
        if let Some(term) = run.tick(1) {
            return Outcome::Limit(term, MixedProfile::from_raw(sigma));
        }
        if t.regret(&sigma) <= target {
            return Outcome::Equilibrium(MixedProfile::from_raw(sigma));
        }
        if (k % 25 == 24 || stalled > 0)
            && let Some(p) = try_polish(&sigma)
        {
            return Outcome::Equilibrium(p);
        }
        // Armijo backtracking along the projected gradient
        let mut accepted = false;
        while step > 1e-14 {
            let mut next = sigma.clone();
            for (row, g) in next.iter_mut().zip(&grad) {
                for (x, d) in row.iter_mut().zip(g) {
                    *x -= step * d;
                }
                project_simplex(row);
            }
            let moved: f64 = next
                .iter()
                .flatten()
                .zip(sigma.iter().flatten())
                .zip(grad.iter().flatten())
                .map(|((a, b), g)| g * (b - a))
                .sum();
            let (v, g) = liap_and_gradient(t, &next);
            if v <= value - 1e-4 * moved {
                (sigma, value, grad) = (next, v, g);
                step *= 2.0;
                accepted = true;
                break;
            }
            step /= 2.0;
        }
        if !accepted {
            stalled += 1;
            if stalled > 2 {
                break;
            }
            step = 1.0;
        }
    }
    match try_polish(&sigma) {
        Some(p) => Outcome::Equilibrium(p),
        None => Outcome::Best(MixedProfile::from_raw(sigma)),
    }
}

tables_solver!(Liapunov, "liap");

impl Liapunov {
    /// Solves the game of `c`, as [`Solver::solve_with`](crate::solver::Solver::solve_with).
    fn on_tables<G: Game + ?Sized>(&self, c: OnTables<'_, '_, G>) -> Result<Solution, Error> {
        let (game, t, mut run, limits) = c.into_parts();
        let target = self.tolerance;
        let mut rng = SplitMix(self.seed);
        let mut found: Vec<MixedProfile> = Vec::new();
        let mut best: Option<(f64, MixedProfile)> = None;
        for s in 0..self.starts.max(1) {
            let start: Vec<Vec<f64>> = t
                .space
                .actions()
                .iter()
                .map(|&k| {
                    if s == 0 {
                        vec![1.0 / k as f64; k]
                    } else {
                        rng.simplex(k)
                    }
                })
                .collect();
            let (p, limit) = match descend(&t, start, target, self.max_steps, &mut run) {
                Outcome::Equilibrium(p) => (p, None),
                Outcome::Best(p) => {
                    let r = t.regret(p.probabilities());
                    if best.as_ref().is_none_or(|(b, _)| r < *b) {
                        best = Some((r, p));
                    }
                    continue;
                }
                Outcome::Limit(term, p) => (p, Some(term)),
            };
            let regret = max_regret(game, &p, limits)?;
            let is_eq = regret <= self.tolerance * t.range;
            if is_eq && !found.iter().any(|q| q.distance(&p) < 1e-6) {
                found.push(p.clone());
                if let Some(term) = run.report(Equilibrium::Mixed { profile: p, regret }) {
                    return Ok(run.finish(term));
                }
            } else if !is_eq && found.is_empty() && limit.is_some() {
                best = Some((regret, p));
            }
            if let Some(term) = limit {
                if found.is_empty() {
                    if let Some((_, p)) = best {
                        let regret = max_regret(game, &p, limits)?;
                        run.report(Equilibrium::Mixed { profile: p, regret });
                    }
                }
                return Ok(run.finish(term));
            }
        }
        if found.is_empty() {
            if let Some((_, p)) = best {
                let regret = max_regret(game, &p, limits)?;
                run.report(Equilibrium::Mixed { profile: p, regret });
            }
            return Ok(run.finish(Termination::Stalled));
        }
        Ok(run.finish(Termination::Complete))
    }
}
