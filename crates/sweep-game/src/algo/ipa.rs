//! N-player mixed equilibria by iterated polymatrix approximation (the method of
//! Gambit's `ipa`, after Govindan and Wilson 2004).

use crate::error::Error;
use crate::game::Game;
use crate::profile::MixedProfile;
use crate::solver::{Run, Solution, Termination};

use super::expect::{Expectations, Scratch};
use super::lemke::PolymatrixLcp;
use super::liap::SplitMix;
use super::nplayer::{OnTables, Tables, finish_with, tables_solver};

/// One mixed equilibrium of an N-player game by iterated polymatrix approximation.
///
/// **The approximation.** At a profile `σ`, player `i`'s expected cost of strategy `a`
/// against profiles `τ` near `σ` is, to first order,
/// `c_i(a, σ_{-i}) + Σ_{j≠i} Σ_b ∂c_i(a, σ_{-i})/∂σ_j(b) · (τ_j(b) − σ_j(b))`
/// `= Σ_{j≠i} Σ_b c_i(a, b, σ_{-ij}) τ_j(b) − (n − 2) c_i(a, σ_{-i})`: a polymatrix game
/// (each player's cost a sum of two-player terms). Its equilibrium `τ(σ)` is found
/// exactly by Lemke's algorithm on the linear complementarity problem of Miller and
/// Zucker, with a fixed covering vector (the "ray": `1 + U[0, ½)` per strategy, drawn
/// from `seed`), so that nearby approximations tend to pick nearby equilibria. A fixed
/// point `τ(σ) = σ` is an equilibrium of the game itself (there the approximation is
/// exact), and near a regular equilibrium `σ ↦ τ(σ)` converges like Newton's method.
/// Lemke's algorithm is warm-started: when the complementary basis of the previous
/// approximation's equilibrium is still feasible for the new one (same supports and
/// binding constraints, the usual case once the steps are small), its solution is the
/// new equilibrium at the price of one linear solve; otherwise Lemke's path runs from
/// that basis (a few pivots, to an equilibrium near the last one), and only where that
/// fails does Lemke's algorithm start from scratch. A restart forgets the basis.
///
/// **The iteration.** From the centroid, each step solves the approximation at `σ` and
/// moves to `σ + α (τ − σ)` with the largest `α` of `1, ½, ¼, ⅛` that lowers the
/// Lyapunov function `L(σ) = Σ_i Σ_a max(0, c_i(σ) − c_i(a, σ_{-i}))²` of Gambit's
/// `liap` (a damping of Govindan and Wilson's method, which Gambit applies in the
/// Kohlberg–Mertens coordinates instead, with a fixed `α = 0.2`; `L` is smooth where
/// the largest regret has kinks, so fewer steps fail: docs/validation.md). Once the regret is
/// below 10⁻³ of the cost range, every step also tries the polish (Newton's method on
/// the indifference equations of the support). The damped iteration can cycle between
/// equilibria of successive approximations (a step that lowers `L` is then not
/// found): when none does, it restarts from a random profile with a new covering vector
/// (both seeded). The run ends as soon as a profile's regret is at most
/// `tolerance × (max cost − min cost)`, with
/// [`Termination::Stalled`] (reporting the best profile met, with its regret) after
/// `max_steps` approximations or when Lemke's algorithm fails (it does not in exact
/// arithmetic: the LCP is copositive-plus), and with [`Termination::IterationLimit`] /
/// [`Termination::TimeLimit`] when a budget of [`Limits`](crate::solver::Limits) runs
/// out. An iteration is one polymatrix approximation solved.
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::{IteratedPolymatrix, max_regret};
/// // Three players pay 1 when alone on their action; player 2 pays 0.5 more for action 1.
/// let g = DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2])?, |i, p| {
///     let alone = p.iter().filter(|&&a| a == p[i]).count() == 1;
///     f64::from(u8::from(alone)) + if i == 2 && p[2] == 1 { 0.5 } else { 0.0 }
/// })?;
/// let s = IteratedPolymatrix::default().solve(&g, &Limits::default())?;
/// assert!(s.is_complete());
/// assert!(max_regret(&g, &s.mixed()[0], &Limits::default())? <= 1e-9 * 1.5);
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// Each step evaluates the expected costs and their cross-derivatives in O(P · n²) for P
/// profiles and n players, and pivots on a `(Σ k_i + n)`-row tableau: `O((Σ k_i + n)²)`
/// per pivot.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct IteratedPolymatrix {
    /// Target regret, relative to the game's cost range (default 1e-9).
    pub tolerance: f64,
    /// Polymatrix approximations before the run is declared stalled (default 1,000).
    pub max_steps: u64,
    /// Seed of the covering vector (the ray) of Lemke's algorithm (default 0).
    pub seed: u64,
}

impl Default for IteratedPolymatrix {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            max_steps: 1_000,
            seed: 0,
        }
    }
}

impl IteratedPolymatrix {
    /// The default method with the covering vector drawn from `seed`.
    #[must_use]
    pub fn with_seed(seed: u64) -> Self {
        Self {
            seed,
            ..Self::default()
        }
    }
}

/// Pivots allowed in one Lemke solve, per tableau row squared.
const PIVOTS_PER_ROW2: usize = 50;

/// The buffers of one run: the expected costs, the LCP, the regret's and the damped
/// step's candidate profile.
#[derive(Default)]
struct Work {
    ex: Expectations,
    lcp: PolymatrixLcp,
    regret: (Vec<f64>, Scratch),
    cand: Vec<Vec<f64>>,
}

/// The equilibrium of the polymatrix approximation of the game at `sigma`, with its
/// complementary basis; from the basis `warm` of the previous approximation when that
/// is still feasible, else by Lemke's algorithm from the start.
fn approximation(
    t: &Tables,
    sigma: &[Vec<f64>],
    covering: &[f64],
    warm: Option<&[usize]>,
    work: &mut Work,
) -> Option<(Vec<Vec<f64>>, Vec<usize>)> {
    let Work { ex, lcp, .. } = work;
    t.expect_into(sigma, ex);
    let n = t.n;
    let actions = t.space.actions();
    let rows = t.d + n;
    lcp.equilibrium(
        actions,
        |i, j| ex.block(n, i, j, actions[i] * actions[j]),
        |i, a| -(n as f64 - 2.0) * ex.e[t.offsets[i] + a],
        covering,
        PIVOTS_PER_ROW2 * rows * rows,
        warm,
    )
}

/// `a + alpha (b − a)`, per player, into `out` (its rows reused).
fn toward(a: &[Vec<f64>], b: &[Vec<f64>], alpha: f64, out: &mut Vec<Vec<f64>>) {
    out.resize_with(a.len(), Vec::new);
    for ((x, y), o) in a.iter().zip(b).zip(out.iter_mut()) {
        o.clear();
        o.extend(x.iter().zip(y).map(|(p, q)| p + alpha * (q - p)));
    }
}

/// The shortest damping factor of the iteration, `α ≥ MIN_ALPHA`.
const MIN_ALPHA: f64 = 1.0 / 8.0;

/// The damped step from `sigma` (of Lyapunov function `merit`) toward the
/// approximation's equilibrium `tau`: `sigma + α (tau − sigma)` into `work.cand`, and
/// its regret and Lyapunov function ([`Tables::regret_and_lyapunov`]), for the largest
/// `α` of `1, ½, …, MIN_ALPHA` that lowers the Lyapunov function; `None` if none does.
fn damped_step(
    t: &Tables,
    sigma: &[Vec<f64>],
    tau: &[Vec<f64>],
    merit: f64,
    work: &mut Work,
) -> Option<(f64, f64)> {
    let mut alpha = 1.0;
    while alpha >= MIN_ALPHA {
        toward(sigma, tau, alpha, &mut work.cand);
        let (r, l) = t.regret_and_lyapunov(&work.cand, &mut work.regret);
        if l < merit {
            return Some((r, l));
        }
        alpha /= 2.0;
    }
    None
}

/// How the iteration ended: an equilibrium (within the target), or the best profile met
/// and why it stopped.
enum Outcome {
    Equilibrium(Vec<Vec<f64>>),
    Best(Vec<Vec<f64>>, Termination),
}

impl IteratedPolymatrix {
    fn iterate(&self, t: &Tables, run: &mut Run<'_>) -> Outcome {
        let target = self.tolerance;
        let mut rng = SplitMix(self.seed);
        let mut covering: Vec<f64> = (0..t.d).map(|_| 1.0 + 0.5 * rng.next_f64()).collect();
        let mut sigma: Vec<Vec<f64>> = t
            .space
            .actions()
            .iter()
            .map(|&k| vec![1.0 / k as f64; k])
            .collect();
        let mut work = Work::default();
        let (mut regret, mut merit) = t.regret_and_lyapunov(&sigma, &mut work.regret);
        let mut best = (regret, sigma.clone());
        // the previous approximation's complementary basis (none after a restart)
        let mut basis: Option<Vec<usize>> = None;
        let mut restart = false;
        for _ in 0..self.max_steps {
            if regret <= target {
                return Outcome::Equilibrium(sigma);
            }
            if restart {
                // another ray from another start
                covering = (0..t.d).map(|_| 1.0 + 0.5 * rng.next_f64()).collect();
                sigma = t.space.actions().iter().map(|&k| rng.simplex(k)).collect();
                (regret, merit) = t.regret_and_lyapunov(&sigma, &mut work.regret);
                basis = None;
                restart = false;
            }
            if let Some(term) = run.tick(1) {
                return Outcome::Best(best.1, term);
            }
            let Some((tau, next_basis)) =
                approximation(t, &sigma, &covering, basis.as_deref(), &mut work)
            else {
                break;
            };
            basis = Some(next_basis);
            // every step lowers the Lyapunov function; where none does, the iteration
            // would cycle
            let Some((r, l)) = damped_step(t, &sigma, &tau, merit, &mut work) else {
                restart = true;
                continue;
            };
            std::mem::swap(&mut sigma, &mut work.cand);
            (regret, merit) = (r, l);
            if regret < best.0 {
                best.0 = regret;
                best.1.clone_from(&sigma);
            }
            if regret < 1e-3
                && regret > target
                && let Some((p, r)) = t.polish_scored(&MixedProfile::from_raw(sigma.clone()))
                && r <= target
            {
                return Outcome::Equilibrium(p.probabilities().to_vec());
            }
        }
        Outcome::Best(best.1, Termination::Stalled)
    }
}

tables_solver!(IteratedPolymatrix, "ipa");

impl IteratedPolymatrix {
    /// Solves the game of `c`, as [`Solver::solve_with`](crate::solver::Solver::solve_with).
    fn on_tables<G: Game + ?Sized>(&self, c: OnTables<'_, '_, G>) -> Result<Solution, Error> {
        let (game, t, mut run, limits) = c.into_parts();
        let (sigma, termination) = match self.iterate(&t, &mut run) {
            Outcome::Equilibrium(s) => (s, Termination::Complete),
            Outcome::Best(s, term) => (s, term),
        };
        let profile = MixedProfile::from_raw(sigma);
        finish_with(run, game, Some(profile), limits, termination)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::max_regret;
    use crate::algo::nplayer::fixtures::{assert_cyclic_pennies_solved, cyclic_pennies};
    use crate::game::DenseGame;
    use crate::solver::{Limits, Solver};
    use crate::space::ProfileSpace;

    #[test]
    fn finds_the_unique_mixed_equilibrium() {
        let g = cyclic_pennies();
        let s = IteratedPolymatrix::default()
            .solve(&g, &Limits::default())
            .unwrap();
        assert_cyclic_pennies_solved(&s);
    }

    #[test]
    fn the_lyapunov_function_is_zero_exactly_at_the_equilibrium() {
        // cyclic pennies' one equilibrium is everyone at 1/2–1/2; L bounds the largest
        // squared regret from above (it sums every squared gain)
        let g = cyclic_pennies();
        let t = Tables::new(&g, &Limits::default()).unwrap();
        let mut work = (Vec::new(), Scratch::default());
        let (r, l) = t.regret_and_lyapunov(&vec![vec![0.5; 2]; 3], &mut work);
        assert!(r.abs() < 1e-15 && l.abs() < 1e-15, "{r} {l}");
        for sigma in [
            vec![vec![1.0, 0.0]; 3],
            vec![vec![0.5; 2], vec![0.9, 0.1], vec![0.3, 0.7]],
        ] {
            let (r, l) = t.regret_and_lyapunov(&sigma, &mut work);
            assert!(r > 0.0 && l >= r * r, "{sigma:?}: {r} {l}");
            assert_eq!(r, t.regret_with(&sigma, &mut work));
        }
    }

    #[test]
    fn a_two_player_game_is_its_own_polymatrix_approximation() {
        // one approximation is the game: the first step lands on an equilibrium
        let g = DenseGame::from_bimatrix(
            &[vec![3.0, 0.0, 2.0], vec![1.0, 4.0, 0.0]],
            &[vec![0.0, 3.0, 1.0], vec![2.0, 0.0, 4.0]],
        )
        .unwrap();
        let s = IteratedPolymatrix::default()
            .solve(&g, &Limits::default())
            .unwrap();
        assert!(s.is_complete() && s.iterations <= 2, "{s:?}");
        let r = max_regret(&g, &s.mixed()[0], &Limits::default()).unwrap();
        assert!(r <= 1e-9 * 4.0, "{r}");
    }

    #[test]
    fn stops_on_its_iteration_budget_with_its_best_point() {
        let g = DenseGame::from_fn(ProfileSpace::new(&[3, 3, 3]).unwrap(), |i, p| {
            ((p[0] * 7 + p[1] * 5 + p[2] * 3 + i * 11) % 10) as f64
        })
        .unwrap();
        let limits = Limits::default().with_max_iterations(1);
        let s = IteratedPolymatrix::default().solve(&g, &limits).unwrap();
        assert!(
            matches!(
                s.termination,
                Termination::IterationLimit | Termination::Complete
            ),
            "{s:?}"
        );
        assert_eq!(s.equilibria.len(), 1);
        assert!(s.iterations <= 1);
    }
}
