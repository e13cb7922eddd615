//! Every isolated equilibrium of a small N-player game by support enumeration, each
//! support's polynomial system solved by certified interval subdivision (the method of
//! Gambit's `enumpoly`).

use crate::error::Error;
use crate::game::Game;
use crate::profile::MixedProfile;
use crate::solver::{Equilibrium, Flow, Limits, Run, Solution, Solver, Termination};

use super::linalg::for_each_subset;
use super::nplayer::{Tables, clamp_rows};
use super::polysys::{System, combination_offsets};
use super::regret::max_regret;

/// All isolated Nash equilibria of a small N-player game: every support profile that
/// could carry one, smallest first, and on each the polynomial system "each player is
/// indifferent among its support strategies, the probabilities sum to 1", solved for
/// *every* root in the product of simplices; a root where no strategy outside the
/// support costs less is an equilibrium.
///
/// **Supports.** Support profiles come in increasing total size, then increasing spread
/// (largest minus smallest player's support size), then lexicographically, as Gambit
/// orders them for three or more players. A profile is skipped, as by Gambit, when a
/// strategy in some player's support is strictly dominated by another of that player's
/// strategies against every profile of the other players' supports (players not yet
/// chosen count with all their strategies, so whole branches are cut): it can be a best
/// reply to no mix on those supports.
///
/// **Roots, with a guarantee.** A player with `k` support strategies has `k − 1`
/// unknowns; its indifference equations are multilinear in the other players' mixes.
/// They are solved by interval subdivision of the product of simplices (padded by
/// 10⁻⁷, so a root on a face is inside a box): a box is excluded when some equation's
/// range over it excludes 0, or when a strategy outside a player's support costs less
/// than its first support strategy everywhere in the box (no equilibrium there), and
/// those ranges are *exact* up to rounding (a bound on which is added) — a function
/// linear in each variable separately takes its extremes at the box's vertices, and in
/// the last player's variables it is affine. A box is resolved when Krawczyk's operator
/// maps the box (widened by 10 %) into its interior, which proves it holds exactly one
/// root, then polished by Newton's method; any other box is halved, along the side that
/// accounts for most of the equations' ranges (its width times the largest derivative,
/// relative to each range) among those at least 1/32 of the widest. Every isolated
/// equilibrium with a nonsingular Jacobian is therefore found, none twice, and nothing
/// else: the method never relies on a start point or a path. This is why it was chosen
/// over total-degree homotopy continuation, which follows Π deg paths in complex space
/// (most ending outside the simplices or at infinity), needs an endgame at singular
/// ends, and is complete only with probability one (the "gamma trick"); subdivision uses
/// the structure of these systems (multilinear, the domain a product of simplices, the
/// equilibrium inequalities) and certifies each answer.
///
/// **Non-isolated and singular solutions.** Boxes at most 1/128 wide that neither
/// resolve nor vanish are probed: Levenberg–Marquardt (damping `|f|`, which converges to
/// a solution set even where it is not isolated) from the centre to a root, the null
/// direction of a singular Jacobian there, and a step along it projected back. If that
/// lands on another root the solution set is positive-dimensional (a
/// [`Singularity::Continuum`]): the box is not refined, and the rest of that support is
/// covered coarsely (probes from width 1/8; an isolated root within such a box of the
/// continuum is not separated from it). A singular root that stays isolated is refined
/// to boxes 2⁻¹⁷ wide and then reported [`Singularity::Unresolved`]; a support that
/// would need more than [`EnumPoly::max_boxes`] boxes is [`Singularity::BoxBudget`].
/// When an equation vanishes identically (no root of the support can be isolated) the
/// support is covered coarsely from the start and its search ends at the first point
/// that is an equilibrium. None of these loop: each such support is listed by
/// [`EnumPoly::enumerate`] with one of its points and whether that point is an
/// equilibrium, and the run ends with [`Termination::NonIsolated`] (counting them)
/// instead of [`Termination::Complete`]. An equilibrium is listed when it is an
/// isolated solution of some support's equations — its own support's, or a larger
/// one's where some strategies get probability 0 — so every pure equilibrium is listed,
/// and an equilibrium inside a continuum of solutions of every support it solves is not.
///
/// Each equilibrium is reported once (found again on a larger support, where a
/// strategy has probability 0, it is skipped), as soon as it is found, in the order of
/// the supports, with its regret measured on the game. An iteration is one support or
/// one box; [`Limits::max_iterations`] and [`Limits::time_limit`] end the run with
/// [`Error::BudgetExhausted`], carrying what was found.
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::EnumPoly;
/// // Three players pay 1 when alone on their action; player 2 pays 0.5 more for action 1.
/// let g = DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2])?, |i, p| {
///     let alone = p.iter().filter(|&&a| a == p[i]).count() == 1;
///     f64::from(u8::from(alone)) + if i == 2 && p[2] == 1 { 0.5 } else { 0.0 }
/// })?;
/// let s = EnumPoly::default().solve(&g, &Limits::default())?;
/// assert!(s.is_complete());
/// let found = s.mixed();
/// assert_eq!(found.len(), 3); // (0,0,0), (1,1,1) and one totally mixed
/// let mixed = found.iter().find(|p| p.as_pure(1e-9).is_none()).unwrap();
/// assert!((mixed.strategy(2)[0] - 0.75).abs() < 1e-12);
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// Up to `Π_i (2^(k_i) − 1)` supports. On a support with `m = Σ (k_i − 1)` unknowns, an
/// equation's range costs one contraction per vertex combination of all players but two
/// (at most `2^m`), a box `O(m²)` of them (the interval Jacobian); the number of boxes
/// grows with the number of roots and their conditioning. Meant for small games, as
/// Gambit's.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct EnumPoly {
    /// A certified root is an equilibrium when its regret is at most this, relative to
    /// the cost range (default 1e-9); a point of a non-isolated set or an unresolved box
    /// is called one at `max(tolerance, 1e-6)`.
    pub tolerance: f64,
    /// Boxes per support before it is given up as [`Singularity::BoxBudget`] (default
    /// 200,000).
    pub max_boxes: u64,
}

impl Default for EnumPoly {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            max_boxes: 200_000,
        }
    }
}

/// Why a support's solutions were not all certified isolated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Singularity {
    /// The support's equations have a positive-dimensional set of solutions (a curve or
    /// more), found by stepping from a singular root along its null direction.
    Continuum,
    /// A box 2⁻¹⁷ wide still held a possible root that could not be certified unique: a
    /// singular isolated root, or roots closer than that.
    Unresolved,
    /// The support needed more than [`EnumPoly::max_boxes`] boxes.
    BoxBudget,
}

/// A support whose solution set was not all certified isolated, with one point of it.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct NonIsolated {
    /// Each player's support strategies (0-based, increasing).
    pub support: Vec<Vec<usize>>,
    /// What was found there.
    pub kind: Singularity,
    /// A point of that set (probabilities clamped at 0 and renormalised).
    pub point: MixedProfile,
    /// Whether `point` is an equilibrium (regret ≤ `max(tolerance, 1e-6)` of the range,
    /// no probability below −10⁻⁹ before clamping).
    pub equilibrium: bool,
}

/// What [`EnumPoly::enumerate`] returns: the solution, the supports examined, and the
/// supports where solutions were not certified isolated.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct EnumPolyReport {
    /// The isolated equilibria, as [`Solver::solve`] returns them.
    pub solution: Solution,
    /// Support profiles examined (those not pruned by dominance).
    pub supports: u64,
    /// Supports with non-isolated, singular or unresolved solutions, in the order met.
    pub non_isolated: Vec<NonIsolated>,
}

/// The probabilities `p` clamped at 0 (`None` if one is below −10⁻⁹ or not finite) and
/// renormalised.
fn clamp(p: Vec<Vec<f64>>) -> Option<Vec<Vec<f64>>> {
    clamp_rows(p, 1e-9)
}

fn max_dist(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The enumeration's running state.
struct Walk<'r, 'a, 'g, G: ?Sized> {
    game: &'g G,
    limits: &'g Limits,
    run: &'r mut Run<'a>,
    found: Vec<Vec<Vec<f64>>>,
    supports: u64,
    non_isolated: Vec<NonIsolated>,
    flagged: u64,
    stop: Option<Termination>,
    error: Option<Error>,
}

impl<G: Game + ?Sized> Walk<'_, '_, '_, G> {
    /// Reports `p` unless it was found before; `false` if the search must end.
    fn offer(&mut self, p: Vec<Vec<f64>>) -> bool {
        if self.found.iter().any(|q| max_dist(q, &p) <= 1e-9) {
            return true;
        }
        let profile = MixedProfile::from_raw(p.clone());
        let regret = match max_regret(self.game, &profile, self.limits) {
            Ok(r) => r,
            Err(e) => {
                self.error = Some(e);
                return false;
            }
        };
        self.found.push(p);
        if let Some(t) = self.run.report(Equilibrium::Mixed { profile, regret }) {
            self.stop = Some(t);
            return false;
        }
        true
    }
}

impl EnumPoly {
    /// Solves `game` as [`Solver::solve_with`] does, and also returns the number of
    /// supports examined and the supports where solutions were not certified isolated.
    ///
    /// # Errors
    ///
    /// [`Error::TooManyProfiles`] / [`Error::NonFiniteCost`] for the game,
    /// [`Error::TooLarge`] for a player with more than 64 strategies, and
    /// [`Error::BudgetExhausted`] when a budget of `limits` runs out.
    pub fn enumerate<G: Game + ?Sized>(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<EnumPolyReport, Error> {
        let t = Tables::new(game, limits)?;
        let actions = t.space.actions().to_vec();
        if let Some(&k) = actions.iter().find(|&&k| k > 64) {
            return Err(Error::TooLarge {
                reason: format!(
                    "enumpoly enumerates supports of at most 64 strategies, a player has {k}"
                ),
            });
        }
        let mut run = Run::new(limits, on_equilibrium);
        let mut w = Walk {
            game,
            limits,
            run: &mut run,
            found: Vec::new(),
            supports: 0,
            non_isolated: Vec::new(),
            flagged: 0,
            stop: None,
            error: None,
        };
        let sample_tolerance = self.tolerance.max(1e-6);
        for_each_support(&t, &mut |support| {
            if let Some(term) = w.run.tick(1) {
                w.stop = Some(term);
                return false;
            }
            w.supports += 1;
            let sys = System::new(&t, support);
            let point = |y: &[f64]| clamp(sys.profile(y, support, &actions));
            let accept = |y: &[f64]| point(y).is_some_and(|p| t.regret(&p) <= sample_tolerance);
            let out = sys.solve(w.run, self.max_boxes, &accept);
            for y in &out.roots {
                if let Some(p) = point(y).filter(|p| t.regret(p) <= self.tolerance)
                    && !w.offer(p)
                {
                    return false;
                }
            }
            if let Some((kind, y, equilibrium)) = out.singular {
                let raw = sys.profile(&y, support, &actions);
                let p =
                    clamp(raw.clone()).unwrap_or_else(|| clamp(clamp_all(raw)).unwrap_or_default());
                w.flagged += 1;
                w.non_isolated.push(NonIsolated {
                    support: support.to_vec(),
                    kind,
                    point: MixedProfile::from_raw(p),
                    equilibrium,
                });
            }
            if let Some(term) = out.budget {
                w.stop = Some(term);
                return false;
            }
            true
        });
        let Walk {
            supports,
            non_isolated,
            flagged,
            stop,
            error,
            ..
        } = w;
        if let Some(e) = error {
            return Err(e);
        }
        let termination = match stop {
            Some(t) => t,
            None if flagged > 0 => Termination::NonIsolated { supports: flagged },
            None => Termination::Complete,
        };
        let solution = run.finish_exhaustive("enumpoly", termination)?;
        Ok(EnumPolyReport {
            solution,
            supports,
            non_isolated,
        })
    }
}

/// Every probability raised to at least 0 (a point outside the simplices, shown on it).
fn clamp_all(p: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    p.into_iter()
        .map(|row| {
            let row: Vec<f64> = row
                .into_iter()
                .map(|x| if x.is_finite() { x.max(0.0) } else { 0.0 })
                .collect();
            if row.iter().sum::<f64>() > 0.0 {
                row
            } else {
                vec![1.0; row.len()]
            }
        })
        .collect()
}

impl<G: Game + ?Sized> Solver<G> for EnumPoly {
    fn name(&self) -> &'static str {
        "enumpoly"
    }

    fn solve_with(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error> {
        self.enumerate(game, limits, on_equilibrium)
            .map(|r| r.solution)
    }
}

/// Calls `f` on every support profile not pruned by dominance, in the order of
/// [`EnumPoly`]'s docs, until it returns `false`.
fn for_each_support(t: &Tables, f: &mut dyn FnMut(&[Vec<usize>]) -> bool) {
    let actions = t.space.actions();
    let n = t.n;
    let total_max: usize = actions.iter().sum();
    let k_max = actions.iter().copied().max().unwrap_or(1);
    for total in n..=total_max {
        for spread in 0..k_max {
            let mut sizes = vec![1usize; n];
            loop {
                let lo = sizes.iter().copied().min().unwrap_or(1);
                let hi = sizes.iter().copied().max().unwrap_or(1);
                if sizes.iter().sum::<usize>() == total
                    && hi - lo == spread
                    && !assign(t, &sizes, &mut Vec::with_capacity(n), f)
                {
                    return;
                }
                // next size profile, the last player fastest
                let Some(i) = (0..n).rev().find(|&i| sizes[i] < actions[i]) else {
                    break;
                };
                sizes[i] += 1;
                sizes[i + 1..].iter_mut().for_each(|s| *s = 1);
            }
        }
    }
}

/// Chooses the supports of players `partial.len()..` with `sizes`; `false` to stop.
fn assign(
    t: &Tables,
    sizes: &[usize],
    partial: &mut Vec<Vec<usize>>,
    f: &mut dyn FnMut(&[Vec<usize>]) -> bool,
) -> bool {
    let i = partial.len();
    if i == sizes.len() {
        return f(partial);
    }
    let mut go_on = true;
    for_each_subset(t.space.actions()[i], sizes[i], |mask| {
        partial.push((0..64).filter(|&a| mask >> a & 1 == 1).collect());
        if !any_dominated(t, partial) {
            go_on = assign(t, sizes, partial, f);
        }
        partial.pop();
        go_on
    });
    go_on
}

/// Whether a strategy in the support of one of the players chosen so far is strictly
/// dominated by another of its player's strategies against every profile of the others'
/// supports (all strategies for players not chosen yet).
fn any_dominated(t: &Tables, partial: &[Vec<usize>]) -> bool {
    let actions = t.space.actions();
    let strides = t.space.strides();
    let sets: Vec<Vec<usize>> = (0..t.n)
        .map(|l| {
            partial
                .get(l)
                .cloned()
                .unwrap_or_else(|| (0..actions[l]).collect())
        })
        .collect();
    partial.iter().enumerate().any(|(j, sj)| {
        let offsets = combination_offsets((0..t.n).filter(|&l| l != j), &sets, strides);
        let c = &t.costs[j];
        sj.iter().any(|&s| {
            (0..actions[j]).any(|u| {
                u != s
                    && offsets
                        .iter()
                        .all(|&o| c[o + strides[j] * u] < c[o + strides[j] * s])
            })
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::nplayer::fixtures::cyclic_pennies;
    use crate::game::DenseGame;
    use crate::space::ProfileSpace;

    fn supports_of(g: &DenseGame) -> Vec<Vec<Vec<usize>>> {
        let t = Tables::new(g, &Limits::default()).unwrap();
        let mut out = Vec::new();
        for_each_support(&t, &mut |s| {
            out.push(s.to_vec());
            true
        });
        out
    }

    #[test]
    fn supports_come_smallest_first_and_dominated_ones_are_cut() {
        // no strategy is strictly dominated in a constant game: all 27 support profiles
        let constant = DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2]).unwrap(), |_, _| 1.0);
        let all = supports_of(&constant.unwrap());
        assert_eq!(all.len(), 27);
        assert_eq!(all[0], vec![vec![0], vec![0], vec![0]]);
        assert!(all.windows(2).all(|w| {
            let size = |s: &Vec<Vec<usize>>| s.iter().map(Vec::len).sum::<usize>();
            size(&w[0]) <= size(&w[1])
        }));
        assert_eq!(all[26], vec![vec![0, 1]; 3]);
        // player 0's action 1 costs 1 more everywhere: it is never in a support
        let g = DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2]).unwrap(), |i, p| {
            if i == 0 {
                p[0] as f64
            } else {
                ((p[1] + p[2] + i) % 2) as f64
            }
        })
        .unwrap();
        // and players 1 and 2 play matching pennies: against one strategy of the other,
        // one of theirs is dominated, so only the full supports remain
        assert_eq!(supports_of(&g), vec![vec![vec![0], vec![0, 1], vec![0, 1]]]);
    }

    #[test]
    fn cyclic_pennies_has_one_equilibrium() {
        let s = EnumPoly::default()
            .solve(&cyclic_pennies(), &Limits::default())
            .unwrap();
        assert!(s.is_complete());
        let eqs = s.mixed();
        assert_eq!(eqs.len(), 1);
        for i in 0..3 {
            assert!((eqs[0].strategy(i)[0] - 0.5).abs() < 1e-12);
        }
    }

    #[test]
    fn a_constant_game_is_one_continuum_per_mixed_support() {
        let g = DenseGame::from_fn(ProfileSpace::new(&[2, 2]).unwrap(), |_, _| 1.0).unwrap();
        let r = EnumPoly::default()
            .enumerate(&g, &Limits::default(), &mut |_| Flow::Continue)
            .unwrap();
        // the four pure profiles are isolated on their own supports
        assert_eq!(r.solution.mixed().len(), 4);
        assert_eq!(r.supports, 9);
        assert_eq!(r.non_isolated.len(), 5);
        assert!(
            r.non_isolated
                .iter()
                .all(|x| x.kind == Singularity::Continuum && x.equilibrium)
        );
        assert_eq!(
            r.solution.termination,
            Termination::NonIsolated { supports: 5 }
        );
    }

    #[test]
    fn budgets_end_the_run_with_what_was_found() {
        // cyclic pennies: against a pure opponent one action is dominated, so only the
        // full support is solved (one box: Krawczyk's test holds on the whole domain)
        let s = EnumPoly::default()
            .solve(&cyclic_pennies(), &Limits::default())
            .unwrap();
        assert_eq!(s.iterations, 2);
        let constant = DenseGame::from_fn(ProfileSpace::new(&[2, 2, 2]).unwrap(), |_, _| 1.0);
        let e = EnumPoly::default()
            .solve(
                &constant.unwrap(),
                &Limits::default().with_max_iterations(3),
            )
            .unwrap_err();
        let Error::BudgetExhausted { method, found, .. } = e else {
            panic!("{e}")
        };
        assert_eq!(method, "enumpoly");
        assert_eq!(found.len(), 2, "the first two pure profiles");
    }
}
