//! Correlated and coarse correlated equilibria by linear programming, and two-player
//! constant-sum games by their maximin linear programs (Gambit's `lp`).

use microlp::{ComparisonOp, OptimizationDirection, Problem, Variable};

use crate::error::Error;
use crate::game::Game;
use crate::profile::MixedProfile;
use crate::solver::{Correlated, Equilibrium, Flow, Limits, Run, Solution, Solver, Termination};

use super::nplayer::Tables;
use super::regret::max_regret;

/// What a correlated equilibrium maximises.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum CeObjective {
    /// Total payoff (minus the sum of all players' costs), the default.
    #[default]
    Welfare,
    /// One player's payoff (0-based).
    Player(usize),
}

/// One correlated equilibrium of an N-player game, optimal for an objective, by linear
/// programming (with [`microlp`]).
///
/// The variables are the probabilities `x_p ≥ 0` of the pure profiles, `Σ x_p = 1`. A
/// correlated equilibrium satisfies, for every player i, recommended action a and
/// deviation a′ ≠ a, the obedience constraint `Σ_{p: p_i = a} x_p (c_i(p) − c_i(a′, p_{-i})) ≤ 0`;
/// a coarse one (`coarse: true`) only, for every i and a′,
/// `Σ_p x_p (c_i(p) − c_i(a′, p_{-i})) ≤ 0`. Costs are rescaled into `[0, 1]` for the
/// LP; the answer's largest obedience violation is measured on the original game and
/// reported in [`Correlated::max_violation`]. Every Nash equilibrium is a correlated
/// one, so the feasible set is never empty. One iteration.
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::CorrelatedLp;
/// // Chicken (costs): dare-dare is a crash. The welfare-optimal correlated equilibrium
/// // mixes (chicken, chicken), (dare, chicken) and (chicken, dare).
/// let g = DenseGame::from_bimatrix(
///     &[vec![0.0, 1.0], vec![-1.0, 10.0]],
///     &[vec![0.0, -1.0], vec![1.0, 10.0]],
/// )?;
/// let s = CorrelatedLp::default().solve(&g, &Limits::default())?;
/// let Equilibrium::Correlated(ce) = &s.equilibria[0] else { unreachable!() };
/// assert!(ce.max_violation <= 1e-9);
/// assert!(!ce.profiles.contains(&vec![1, 1]));
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// An LP of P variables and `Σ_i k_i (k_i − 1)` constraints (`Σ_i k_i` if coarse) with
/// `P · Σ_i (k_i − 1)` nonzeros, for P profiles.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct CorrelatedLp {
    /// What to maximise.
    pub objective: CeObjective,
    /// A coarse correlated equilibrium instead.
    pub coarse: bool,
}

impl CorrelatedLp {
    /// The coarse correlated equilibrium maximising welfare.
    #[must_use]
    pub fn coarse() -> Self {
        Self {
            coarse: true,
            ..Self::default()
        }
    }

    /// The correlated equilibrium maximising `objective`.
    #[must_use]
    pub fn maximising(objective: CeObjective) -> Self {
        Self {
            objective,
            ..Self::default()
        }
    }
}

fn lp_error(method: &'static str, e: &microlp::Error) -> Error {
    Error::Solver {
        method,
        reason: format!("linear program: {e}"),
    }
}

/// The obedience rows of a game: `(row, profile, coefficient)` for each profile and
/// deviation, rows numbered by (player, recommended action, deviation) — or by
/// (player, deviation) if `coarse`.
fn for_each_obedience_term(
    costs: &[Vec<f64>],
    actions: &[usize],
    strides: &[usize],
    coarse: bool,
    mut f: impl FnMut(usize, usize, f64),
) {
    let len = costs.first().map_or(0, Vec::len);
    let mut row_base = 0;
    for (i, (&k, &stride)) in actions.iter().zip(strides).enumerate() {
        for p in 0..len {
            let a = (p / stride) % k;
            let base = p - a * stride;
            for d in (0..k).filter(|&d| d != a) {
                let gain = costs[i][p] - costs[i][base + d * stride];
                let row = if coarse { d } else { a * k + d };
                f(row_base + row, p, gain);
            }
        }
        row_base += if coarse { k } else { k * k };
    }
}

/// The largest gain any player makes by disobeying the distribution `x` over the
/// profiles of `space` (for every recommendation if not `coarse`, or by ignoring them).
fn max_violation(
    costs: &[Vec<f64>],
    actions: &[usize],
    strides: &[usize],
    x: &[f64],
    coarse: bool,
) -> f64 {
    let rows: usize = actions
        .iter()
        .map(|&k| if coarse { k } else { k * k })
        .sum();
    let mut sums = vec![0.0; rows];
    for_each_obedience_term(costs, actions, strides, coarse, |r, p, g| {
        sums[r] += x[p] * g;
    });
    sums.into_iter().fold(0.0, f64::max)
}

impl<G: Game + ?Sized> Solver<G> for CorrelatedLp {
    fn name(&self) -> &'static str {
        if self.coarse { "cce" } else { "ce" }
    }

    fn solve_with(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error> {
        let method = <Self as Solver<G>>::name(self);
        let t = Tables::new(game, limits)?;
        let actions = t.space.actions().to_vec();
        let strides = t.space.strides().to_vec();
        if let CeObjective::Player(i) = self.objective {
            if i >= t.n {
                return Err(Error::LengthMismatch {
                    what: "objective player (index)",
                    expected: t.n,
                    got: i,
                });
            }
        }
        let mut run = Run::new(limits, on_equilibrium);
        let mut lp = Problem::new(OptimizationDirection::Minimize);
        if let Some(left) = limits.time_limit {
            lp.set_time_limit(left);
        }
        let len = t.space.len();
        let vars: Vec<Variable> = (0..len)
            .map(|p| {
                let cost = match self.objective {
                    CeObjective::Welfare => t.costs.iter().map(|c| c[p]).sum(),
                    CeObjective::Player(i) => t.costs[i][p],
                };
                lp.add_var(cost, (0.0, 1.0))
            })
            .collect();
        let rows: usize = actions
            .iter()
            .map(|&k| if self.coarse { k } else { k * k })
            .sum();
        let mut terms: Vec<Vec<(Variable, f64)>> = vec![Vec::new(); rows];
        for_each_obedience_term(&t.costs, &actions, &strides, self.coarse, |r, p, g| {
            if g != 0.0 {
                terms[r].push((vars[p], g));
            }
        });
        for row in terms.into_iter().filter(|r| !r.is_empty()) {
            lp.add_constraint(row.as_slice(), ComparisonOp::Le, 0.0);
        }
        let all: Vec<(Variable, f64)> = vars.iter().map(|&v| (v, 1.0)).collect();
        lp.add_constraint(all.as_slice(), ComparisonOp::Eq, 1.0);
        let outcome = lp.solve().map_err(|e| lp_error(method, &e))?;
        run.tick(1);
        let Some(sol) = outcome.solution() else {
            return Ok(run.finish(Termination::TimeLimit));
        };
        let mut x: Vec<f64> = vars.iter().map(|&v| sol.var_value(v).max(0.0)).collect();
        let total: f64 = x.iter().sum();
        for v in &mut x {
            *v /= total;
        }
        let keep: Vec<usize> = (0..len).filter(|&p| x[p] > 1e-12).collect();
        let raw: Vec<Vec<f64>> = (0..t.n)
            .map(|i| {
                game.player_costs(i, &t.space)
                    .map(std::borrow::Cow::into_owned)
            })
            .collect::<Result<_, _>>()?;
        let violation = max_violation(&raw, &actions, &strides, &x, self.coarse);
        let ce = Correlated {
            profiles: keep.iter().map(|&p| t.space.profile(p)).collect(),
            probabilities: keep.iter().map(|&p| x[p]).collect(),
            max_violation: violation,
        };
        let term = run
            .report(Equilibrium::Correlated(ce))
            .unwrap_or(Termination::Complete);
        Ok(run.finish(term))
    }
}

/// The largest obedience violation of a correlated distribution on `game` (see
/// [`CorrelatedLp`]): 0 up to rounding iff it is a correlated (or, if `coarse`, coarse
/// correlated) equilibrium.
///
/// # Errors
///
/// [`Error::TooManyProfiles`], [`Error::NonFiniteCost`], [`Error::LengthMismatch`] if
/// the profiles and probabilities differ in length, [`Error::ActionOutOfRange`] for a
/// bad profile.
pub fn correlated_violation<G: Game + ?Sized>(
    game: &G,
    ce: &Correlated,
    coarse: bool,
    limits: &Limits,
) -> Result<f64, Error> {
    let space = game.profile_space(limits.max_profiles)?;
    if ce.profiles.len() != ce.probabilities.len() {
        return Err(Error::LengthMismatch {
            what: "correlated probabilities",
            expected: ce.profiles.len(),
            got: ce.probabilities.len(),
        });
    }
    let mut x = vec![0.0; space.len()];
    for (p, &w) in ce.profiles.iter().zip(&ce.probabilities) {
        x[space.checked_index(p)?] += w;
    }
    let raw: Vec<Vec<f64>> = (0..space.num_players())
        .map(|i| {
            game.player_costs(i, &space)
                .map(std::borrow::Cow::into_owned)
        })
        .collect::<Result<_, _>>()?;
    Ok(max_violation(
        &raw,
        space.actions(),
        space.strides(),
        &x,
        coarse,
    ))
}

/// The equilibrium of a two-player constant-sum game by linear programming (Gambit's
/// `lp`): each player's maximin strategy, `max v` subject to its expected payoff being at
/// least `v` against every pure strategy of the other. Every equilibrium of a
/// constant-sum game is a pair of maximin strategies, so one LP per player finds one.
/// One iteration per LP.
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::ZeroSumLp;
/// let rps = DenseGame::from_bimatrix(
///     &[vec![0.0, 1.0, -1.0], vec![-1.0, 0.0, 1.0], vec![1.0, -1.0, 0.0]],
///     &[vec![0.0, -1.0, 1.0], vec![1.0, 0.0, -1.0], vec![-1.0, 1.0, 0.0]],
/// )?;
/// let s = ZeroSumLp.solve(&rps, &Limits::default())?;
/// let eq = &s.mixed()[0];
/// assert!(eq.probabilities().iter().flatten().all(|p| (p - 1.0 / 3.0).abs() < 1e-9));
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Errors
///
/// [`Error::NotTwoPlayer`], [`Error::NotConstantSum`], or as [`Solver::solve`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ZeroSumLp;

/// Player `me`'s maximin strategy in the rescaled costs `c` (`n × m`, row-major, `me`
/// choosing rows if 0, columns if 1).
fn maximin(c: &[f64], n: usize, m: usize, me: usize) -> Result<Vec<f64>, Error> {
    let (mine, theirs) = if me == 0 { (n, m) } else { (m, n) };
    let at = |a: usize, b: usize| if me == 0 { c[a * m + b] } else { c[b * m + a] };
    // minimise the worst expected cost w: Σ_a s_a c(a, b) ≤ w for every b
    let mut lp = Problem::new(OptimizationDirection::Minimize);
    let s: Vec<Variable> = (0..mine).map(|_| lp.add_var(0.0, (0.0, 1.0))).collect();
    let w = lp.add_var(1.0, (f64::NEG_INFINITY, f64::INFINITY));
    for b in 0..theirs {
        let mut row: Vec<(Variable, f64)> = (0..mine).map(|a| (s[a], at(a, b))).collect();
        row.push((w, -1.0));
        lp.add_constraint(row.as_slice(), ComparisonOp::Le, 0.0);
    }
    let all: Vec<(Variable, f64)> = s.iter().map(|&v| (v, 1.0)).collect();
    lp.add_constraint(all.as_slice(), ComparisonOp::Eq, 1.0);
    let outcome = lp.solve().map_err(|e| lp_error("lp", &e))?;
    let sol = outcome.solution().ok_or_else(|| Error::Solver {
        method: "lp",
        reason: "the linear program was interrupted".into(),
    })?;
    let x: Vec<f64> = s.iter().map(|&v| sol.var_value(v).max(0.0)).collect();
    let total: f64 = x.iter().sum();
    Ok(x.into_iter().map(|v| v / total).collect())
}

impl<G: Game + ?Sized> Solver<G> for ZeroSumLp {
    fn name(&self) -> &'static str {
        "lp"
    }

    fn solve_with(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error> {
        if game.num_players() != 2 {
            return Err(Error::NotTwoPlayer {
                players: game.num_players(),
            });
        }
        let space = game.profile_space(limits.max_profiles)?;
        let c0 = game.player_costs(0, &space)?;
        let c1 = game.player_costs(1, &space)?;
        let sum0 = c0[0] + c1[0];
        let scale = c0
            .iter()
            .chain(c1.iter())
            .fold(1.0_f64, |m, v| m.max(v.abs()));
        if let Some(p) = (0..space.len()).find(|&p| (c0[p] + c1[p] - sum0).abs() > 1e-9 * scale) {
            return Err(Error::NotConstantSum {
                reason: format!(
                    "the costs sum to {sum0} at profile {:?} but to {} at {:?}",
                    space.profile(0),
                    c0[p] + c1[p],
                    space.profile(p)
                ),
            });
        }
        let (n, m) = (space.actions()[0], space.actions()[1]);
        let mut run = Run::new(limits, on_equilibrium);
        let x = maximin(&c0, n, m, 0)?;
        run.tick(1);
        let y = maximin(&c1, n, m, 1)?;
        run.tick(1);
        let profile = MixedProfile::from_raw(vec![x, y]);
        let regret = max_regret(game, &profile, limits)?;
        let t = run
            .report(Equilibrium::Mixed { profile, regret })
            .unwrap_or(Termination::Complete);
        Ok(run.finish(t))
    }
}
