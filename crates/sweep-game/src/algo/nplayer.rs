//! Shared machinery of the N-player methods: a game's cost tables rescaled into
//! `[0, 1]`, expected costs and their derivatives under a mixed profile, and the
//! "polish" (Newton's method on one support's equilibrium equations).

use crate::error::Error;
use crate::game::Game;
use crate::profile::MixedProfile;
use crate::solver::{Equilibrium, Limits, Run, Solution, Termination};
use crate::space::ProfileSpace;

use super::expect::{Expectations, Scratch};
use super::linalg::{solve, solve_min_norm};
use super::regret::max_regret;

/// A game's costs, one table per player in row-major profile order, rescaled by one
/// common affine map into `[0, 1]` (which changes no equilibrium).
#[derive(Clone)]
pub(crate) struct Tables {
    pub(crate) space: ProfileSpace,
    pub(crate) n: usize,
    /// offset of player i's first action in a flat vector of all actions
    pub(crate) offsets: Vec<usize>,
    /// the total number of actions, `Σ k_i`
    pub(crate) d: usize,
    pub(crate) costs: Vec<Vec<f64>>,
    /// Player `i`'s rescaled costs with its own action outermost:
    /// `major[i][a · (P / k_i) + r]`, `r` the row-major index of the others' actions.
    pub(crate) major: Vec<Vec<f64>>,
    /// max cost − min cost of the original game (0 for a constant game)
    pub(crate) range: f64,
}

impl Tables {
    pub(crate) fn new<G: Game + ?Sized>(game: &G, limits: &Limits) -> Result<Self, Error> {
        let space = game.profile_space(limits.max_profiles)?;
        let n = space.num_players();
        let raw: Vec<std::borrow::Cow<'_, [f64]>> = (0..n)
            .map(|i| game.player_costs(i, &space))
            .collect::<Result<_, _>>()?;
        let all = || raw.iter().flat_map(|row| row.iter().copied());
        let max = all().fold(f64::NEG_INFINITY, f64::max);
        let min = all().fold(f64::INFINITY, f64::min);
        let range = max - min;
        if !range.is_finite() {
            return Err(Error::NonFinite {
                what: "the range of the costs (max - min)",
            });
        }
        let costs: Vec<Vec<f64>> = raw
            .iter()
            .map(|row| {
                row.iter()
                    .map(|&c| if range > 0.0 { (c - min) / range } else { 0.0 })
                    .collect()
            })
            .collect();
        let major = costs
            .iter()
            .enumerate()
            .map(|(i, row)| own_action_outermost(row, &space, i))
            .collect();
        let mut offsets = Vec::with_capacity(n);
        let mut d = 0;
        for &k in space.actions() {
            offsets.push(d);
            d += k;
        }
        Ok(Self {
            space,
            n,
            offsets,
            d,
            costs,
            major,
            range,
        })
    }

    /// Player `i`'s expected cost of each action, `e[i][a]`, on the rescaled costs.
    pub(crate) fn action_costs(&self, sigma: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let (mut flat, mut w) = (Vec::new(), Scratch::default());
        self.action_costs_into(sigma, &mut flat, &mut w);
        self.split(&flat)
    }

    /// A flat vector of all actions, split per player.
    pub(crate) fn split(&self, flat: &[f64]) -> Vec<Vec<f64>> {
        self.offsets
            .iter()
            .zip(self.space.actions())
            .map(|(&o, &k)| flat[o..o + k].to_vec())
            .collect()
    }

    /// The largest regret at `sigma`, on the rescaled costs (multiply by `range` for
    /// the original game's).
    pub(crate) fn regret(&self, sigma: &[Vec<f64>]) -> f64 {
        self.regret_with(sigma, &mut (Vec::new(), Scratch::default()))
    }

    /// [`Tables::regret`] in the buffers `work` (the expected costs and their scratch).
    pub(crate) fn regret_with(&self, sigma: &[Vec<f64>], work: &mut (Vec<f64>, Scratch)) -> f64 {
        self.regret_and(sigma, work, |_, _| 0.0).0
    }

    /// [`Tables::regret_with`], and the Lyapunov function of Gambit's `liap`,
    /// `L(σ) = Σ_i Σ_a max(0, c_i(σ) − c_i(a, σ_{-i}))²` (the squared gains of every
    /// pure deviation; 0 exactly at an equilibrium), on the rescaled costs.
    pub(crate) fn regret_and_lyapunov(
        &self,
        sigma: &[Vec<f64>],
        work: &mut (Vec<f64>, Scratch),
    ) -> (f64, f64) {
        self.regret_and(sigma, work, |c, mine| {
            c.iter().map(|&x| (mine - x).max(0.0).powi(2)).sum()
        })
    }

    /// The largest regret at `sigma` and the sum over the players of
    /// `extra(costs of i's actions, i's expected cost)`, in the buffers `work`.
    fn regret_and(
        &self,
        sigma: &[Vec<f64>],
        work: &mut (Vec<f64>, Scratch),
        extra: impl Fn(&[f64], f64) -> f64,
    ) -> (f64, f64) {
        let (flat, w) = work;
        self.action_costs_into(sigma, flat, w);
        self.offsets
            .iter()
            .zip(sigma)
            .map(|(&o, s)| {
                let c = &flat[o..o + s.len()];
                let mine: f64 = c.iter().zip(s).map(|(a, b)| a * b).sum();
                let best = c.iter().copied().fold(f64::INFINITY, f64::min);
                (mine - best, extra(c, mine))
            })
            .fold((0.0, 0.0), |(r, l), (a, b)| (f64::max(r, a), l + b))
    }

    /// [`Tables::polish_on`] the support of `start` (probabilities above 1e-5, then
    /// above 1e-3 and 1e-2), and on each player's near-best replies; the first candidate
    /// that is an equilibrium (relative regret ≤ 1e-12), else the one of least regret.
    pub(crate) fn polish(&self, start: &MixedProfile) -> Option<MixedProfile> {
        self.polish_scored(start).map(|(p, _)| p)
    }

    /// [`Tables::polish`], with the candidate's regret ([`Tables::regret`]).
    pub(crate) fn polish_scored(&self, start: &MixedProfile) -> Option<(MixedProfile, f64)> {
        self.polish_scored_by(start, solve)
    }

    /// [`Tables::polish_scored`] by Gauss–Newton with minimum-norm steps
    /// ([`solve_min_norm`]: the pseudo-inverse of the Jacobian, its null space dropped)
    /// instead of Newton's: on a support whose equations are singular at their solution,
    /// as on a segment of equilibria (ties between costs), the iteration still converges,
    /// to a solution near `start` (moving orthogonally to the solution set, to first
    /// order the nearest point of it), where Newton's system cannot be solved.
    pub(crate) fn polish_scored_min_norm(
        &self,
        start: &MixedProfile,
    ) -> Option<(MixedProfile, f64)> {
        self.polish_scored_by(start, |a, b, n| solve_min_norm(a, b, n, 1e-10))
    }

    /// [`Tables::polish_scored`], each Newton system solved by `step`.
    fn polish_scored_by(
        &self,
        start: &MixedProfile,
        step: impl Fn(&mut [f64], &mut [f64], usize) -> Option<()> + Copy,
    ) -> Option<(MixedProfile, f64)> {
        let n = self.n;
        // each player's near-best replies (the last candidate only: found lazily)
        let replies = || -> Vec<Vec<usize>> {
            self.action_costs(start.probabilities())
                .iter()
                .zip(start.probabilities())
                .map(|(c, s)| {
                    let lo = c.iter().copied().fold(f64::INFINITY, f64::min);
                    let slack =
                        1e-3 + 10.0 * (c.iter().zip(s).map(|(a, b)| a * b).sum::<f64>() - lo);
                    (0..c.len())
                        .filter(|&a| c[a] <= lo + slack && s[a] > 1e-9)
                        .collect()
                })
                .collect()
        };
        let mut tried: Vec<Vec<Vec<usize>>> = Vec::new();
        let mut best: Option<(f64, MixedProfile)> = None;
        for threshold in [1e-5, 1e-3, 1e-2, -1.0] {
            let support: Vec<Vec<usize>> = if threshold < 0.0 {
                replies()
            } else {
                (0..n).map(|i| start.support(i, threshold)).collect()
            };
            if tried.contains(&support) {
                continue;
            }
            if let Some(p) = self.polish_on_by(start, &support, step) {
                let r = self.regret(p.probabilities());
                if r <= 1e-12 {
                    return Some((p, r));
                }
                if best.as_ref().is_none_or(|(b, _)| r < *b) {
                    best = Some((r, p));
                }
            }
            tried.push(support);
        }
        best.map(|(r, p)| (p, r))
    }

    /// Player `i`'s expected cost of each action, `e[i][a]`, and the expected cost of
    /// each pair of actions of two players, `m[i][j][a · k_j + b]` (player `i` on `a`,
    /// player `j` on `b`, the others mixing; empty for `j = i`), on the rescaled costs.
    pub(crate) fn expectations(&self, sigma: &[Vec<f64>]) -> (Vec<Vec<f64>>, Vec<Vec<Vec<f64>>>) {
        let n = self.n;
        let actions = self.space.actions();
        let mut ex = Expectations::default();
        self.expect_into(sigma, &mut ex);
        let m = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let len = if i == j { 0 } else { actions[i] * actions[j] };
                        if len == 0 {
                            Vec::new()
                        } else {
                            ex.block(n, i, j, len).to_vec()
                        }
                    })
                    .collect()
            })
            .collect();
        (self.split(&ex.e), m)
    }

    /// Newton's method on the equilibrium equations restricted to `support`, from
    /// `start` (indifference within each support, probabilities summing to 1).
    pub(crate) fn polish_on(
        &self,
        start: &MixedProfile,
        support: &[Vec<usize>],
    ) -> Option<MixedProfile> {
        self.polish_on_by(start, support, solve)
    }

    /// [`Tables::polish_on`], each Newton system (`jac`, `rhs`, its size) solved in place
    /// by `step`.
    fn polish_on_by(
        &self,
        start: &MixedProfile,
        support: &[Vec<usize>],
        step: impl Fn(&mut [f64], &mut [f64], usize) -> Option<()>,
    ) -> Option<MixedProfile> {
        let n = self.n;
        let actions = self.space.actions();
        if support.iter().any(Vec::is_empty) {
            return None;
        }
        let size: usize = support.iter().map(Vec::len).sum::<usize>() + n;
        let mut sigma: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                let mut row = vec![0.0; actions[i]];
                for &a in &support[i] {
                    row[a] = start.strategy(i)[a];
                }
                row
            })
            .collect();
        let mut ex = Expectations::default();
        self.expect_into(&sigma, &mut ex);
        let mut values: Vec<f64> = (0..n)
            .map(|i| ex.e[self.offsets[i] + support[i][0]])
            .collect();
        // unknown layout: supports in player order, then the n values
        let mut col_of = vec![Vec::new(); n];
        let mut c = 0;
        for i in 0..n {
            for _ in &support[i] {
                col_of[i].push(c);
                c += 1;
            }
        }
        let mut jac = vec![0.0; size * size];
        let mut rhs = vec![0.0; size];
        for iteration in 0..30 {
            // the first iteration's expectations are those at the start, just computed
            if iteration > 0 {
                self.expect_into(&sigma, &mut ex);
            }
            jac.fill(0.0);
            let mut r = 0;
            for i in 0..n {
                for &a in &support[i] {
                    rhs[r] = -(ex.e[self.offsets[i] + a] - values[i]);
                    jac[r * size + size - n + i] = -1.0;
                    for j in (0..n).filter(|&j| j != i) {
                        let block = ex.block(n, i, j, actions[i] * actions[j]);
                        for (bi, &b) in support[j].iter().enumerate() {
                            jac[r * size + col_of[j][bi]] = block[a * actions[j] + b];
                        }
                    }
                    r += 1;
                }
            }
            for i in 0..n {
                rhs[r] = 1.0 - support[i].iter().map(|&a| sigma[i][a]).sum::<f64>();
                for &cc in &col_of[i] {
                    jac[r * size + cc] = 1.0;
                }
                r += 1;
            }
            step(&mut jac, &mut rhs, size)?;
            for i in 0..n {
                for (bi, &b) in support[i].iter().enumerate() {
                    sigma[i][b] += rhs[col_of[i][bi]];
                }
                values[i] += rhs[size - n + i];
            }
            if norm(&rhs) <= 1e-15 {
                break;
            }
        }
        Some(MixedProfile::from_raw(clamp_rows(sigma, 1e-12)?))
    }
}

/// What an N-player method solves a game from: the game, its [`Tables`], the run (with
/// the caller's callback) and the limits.
pub(crate) struct OnTables<'a, 'r, G: ?Sized> {
    pub(crate) game: &'a G,
    pub(crate) t: Tables,
    pub(crate) run: Run<'r>,
    pub(crate) limits: &'a Limits,
}

impl<'a, 'r, G: ?Sized> OnTables<'a, 'r, G> {
    /// The game, its tables, the run and the limits.
    pub(crate) fn into_parts(self) -> (&'a G, Tables, Run<'r>, &'a Limits) {
        (self.game, self.t, self.run, self.limits)
    }
}

/// Implements [`Solver`](crate::solver::Solver), named `$name`, for the N-player method
/// `$ty`, whose inherent `on_tables` solves a game from its [`OnTables`]: the tables are
/// built and the run begun here, once for every such method.
macro_rules! tables_solver {
    ($ty:ty, $name:literal) => {
        impl<G: $crate::game::Game + ?Sized> $crate::solver::Solver<G> for $ty {
            fn name(&self) -> &'static str {
                $name
            }

            fn solve_with(
                &self,
                game: &G,
                limits: &$crate::solver::Limits,
                on_equilibrium: &mut dyn FnMut(
                    &$crate::solver::Equilibrium,
                ) -> $crate::solver::Flow,
            ) -> Result<$crate::solver::Solution, $crate::error::Error> {
                let t = $crate::algo::nplayer::Tables::new(game, limits)?;
                let run = $crate::solver::Run::new(limits, on_equilibrium);
                self.on_tables($crate::algo::nplayer::OnTables {
                    game,
                    t,
                    run,
                    limits,
                })
            }
        }
    };
}
pub(crate) use tables_solver;

/// A tensor in row-major profile order rearranged with player `i`'s axis outermost.
fn own_action_outermost(row: &[f64], space: &ProfileSpace, i: usize) -> Vec<f64> {
    let stride = space.strides()[i];
    let k = space.actions()[i];
    let rest = row.len() / k.max(1);
    let mut out = vec![0.0; row.len()];
    // entry (o, a, t) of the row-major `row` (o the players before i, t those after)
    // goes to a · rest + o · stride + t
    for (o, block) in row.chunks_exact(stride * k).enumerate() {
        for (a, run) in block.chunks_exact(stride).enumerate() {
            let at = a * rest + o * stride;
            out[at..at + stride].copy_from_slice(run);
        }
    }
    out
}

/// Each row of probabilities clamped at 0 and renormalised; `None` if an entry is not
/// finite or below `-tol`, or a row sums to 0.
pub(crate) fn clamp_rows(rows: Vec<Vec<f64>>, tol: f64) -> Option<Vec<Vec<f64>>> {
    rows.into_iter()
        .map(|row| {
            if row.iter().any(|&p| !p.is_finite() || p < -tol) {
                return None;
            }
            let row: Vec<f64> = row.into_iter().map(|p| p.max(0.0)).collect();
            let s: f64 = row.iter().sum();
            (s > 0.0).then(|| row.into_iter().map(|p| p / s).collect())
        })
        .collect()
}

/// Ends a run that found one profile (or none): reports it with its regret measured on
/// `game`, then finishes with `termination` (or [`Termination::Stopped`] if the callback
/// asked to stop).
pub(crate) fn finish_with<G: Game + ?Sized>(
    mut run: Run<'_>,
    game: &G,
    profile: Option<MixedProfile>,
    limits: &Limits,
    termination: Termination,
) -> Result<Solution, Error> {
    if let Some(profile) = profile {
        let regret = max_regret(game, &profile, limits)?;
        if let Some(term) = run.report(Equilibrium::Mixed { profile, regret }) {
            return Ok(run.finish(term));
        }
    }
    Ok(run.finish(termination))
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Games shared by the N-player methods' unit tests.
#[cfg(test)]
pub(crate) mod fixtures {
    use crate::game::DenseGame;
    use crate::space::ProfileSpace;

    /// Player 0 wants to match player 1, player 1 to match player 2, player 2 to
    /// mismatch player 0: the unique equilibrium has everyone mixing 1/2–1/2.
    pub(crate) fn cyclic_pennies() -> DenseGame {
        DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2]).unwrap(), |i, p| {
            let same = p[i] == p[(i + 1) % 3];
            let win = if i == 2 { !same } else { same };
            if win { 0.0 } else { 1.0 }
        })
        .unwrap()
    }

    /// Asserts that `s` completed at cyclic pennies' equilibrium (everyone 1/2–1/2).
    #[track_caller]
    pub(crate) fn assert_cyclic_pennies_solved(s: &crate::solver::Solution) {
        assert!(s.is_complete(), "{s:?}");
        let p = &s.mixed()[0];
        for i in 0..3 {
            assert!((p.strategy(i)[0] - 0.5).abs() < 1e-6, "{p:?}");
        }
    }
}
