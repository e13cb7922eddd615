//! Team optima (social-cost minimisers) and equilibrium selection.

use crate::error::Error;
use crate::game::{Game, SharedRewardGame};
use crate::solver::{Equilibrium, Flow, Limits, Run, Solution, Solver, Termination};

use super::pure_nash::PureNash;

/// Every minimiser of the team cost, by exhaustive search.
///
/// The team cost is the common cost for games that report
/// [`Game::is_identical_interest`], and the social cost `Σ_i c_i(p)` otherwise. In an
/// identical-interest game every team optimum is a pure Nash equilibrium; in other games
/// a social optimum need not be one (use [`select_pure_equilibrium`] to choose among
/// equilibria). Minimisers are compared exactly and reported in lexicographic order; an
/// iteration is one profile.
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::TeamOptimum;
/// let g = TeamGame::from_costs(ProfileSpace::new(&[2, 2])?, vec![3.0, 1.0, 1.0, 2.0])?;
/// let s = TeamOptimum.solve(&g, &Limits::default())?;
/// assert_eq!(s.pure(), vec![vec![0, 1], vec![1, 0]]);
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// O(P · n) time, O(P) memory for P profiles and n players (O(P) time for
/// identical-interest games).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TeamOptimum;

/// The minimum team cost and all profiles attaining it (lexicographic order).
#[derive(Debug, Clone, PartialEq)]
pub struct TeamOptima {
    /// The minimum team cost.
    pub cost: f64,
    /// All minimisers, sorted lexicographically.
    pub profiles: Vec<Vec<usize>>,
}

/// The team cost of every profile, in row-major order (see [`TeamOptimum`]).
///
/// # Errors
///
/// [`Error::TooManyProfiles`] or [`Error::NonFiniteCost`].
///
/// # Complexity
///
/// O(P · n).
pub fn team_costs<G: Game + ?Sized>(game: &G, limits: &Limits) -> Result<Vec<f64>, Error> {
    let space = game.profile_space(limits.max_profiles)?;
    if game.is_identical_interest() {
        return Ok(game.player_costs(0, &space)?.into_owned());
    }
    let mut total = game.player_costs(0, &space)?.into_owned();
    for i in 1..space.num_players() {
        for (t, c) in total.iter_mut().zip(game.player_costs(i, &space)?.iter()) {
            *t += c;
        }
    }
    Ok(total)
}

/// All minimisers of the team cost (see [`TeamOptimum`]).
///
/// # Errors
///
/// [`Error::TooManyProfiles`] or [`Error::NonFiniteCost`].
///
/// # Examples
///
/// ```
/// use sweep_game::{algo::team_optima, Limits, ProfileSpace, TeamGame};
/// let g = TeamGame::from_costs(ProfileSpace::new(&[2, 2])?, vec![3.0, 1.0, 1.0, 2.0])?;
/// let t = team_optima(&g, &Limits::default())?;
/// assert_eq!((t.cost, t.profiles), (1.0, vec![vec![0, 1], vec![1, 0]]));
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// As [`TeamOptimum`].
pub fn team_optima<G: Game + ?Sized>(game: &G, limits: &Limits) -> Result<TeamOptima, Error> {
    let space = game.profile_space(limits.max_profiles)?;
    let costs = team_costs(game, limits)?;
    let cost = costs.iter().copied().fold(f64::INFINITY, f64::min);
    let profiles = costs
        .iter()
        .enumerate()
        // exact ties are what "all minimisers" means
        .filter(|&(_, &c)| c.total_cmp(&cost).is_eq())
        .map(|(i, _)| space.profile(i))
        .collect();
    Ok(TeamOptima { cost, profiles })
}

impl<G: Game + ?Sized> Solver<G> for TeamOptimum {
    fn name(&self) -> &'static str {
        "team"
    }

    fn solve_with(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error> {
        let mut run = Run::new(limits, on_equilibrium);
        let space = game.profile_space(limits.max_profiles)?;
        // the exhaustive pass, one player's cost table at a time, the budgets checked
        // between tables (an iteration is one profile of one player)
        let mut total = game.player_costs(0, &space)?.into_owned();
        if let Some(t) = run.tick(space.len() as u64) {
            return run.finish_exhaustive("team", t);
        }
        if !game.is_identical_interest() {
            for i in 1..space.num_players() {
                for (t, c) in total.iter_mut().zip(game.player_costs(i, &space)?.iter()) {
                    *t += c;
                }
                if let Some(t) = run.tick(space.len() as u64) {
                    return run.finish_exhaustive("team", t);
                }
            }
        }
        let cost = total.iter().copied().fold(f64::INFINITY, f64::min);
        for (idx, _) in total
            .iter()
            .enumerate()
            .filter(|&(_, &c)| c.total_cmp(&cost).is_eq())
        {
            if let Some(t) = run.report(Equilibrium::Pure(space.profile(idx))) {
                return Ok(run.finish(t));
            }
        }
        Ok(run.finish(Termination::Complete))
    }
}

/// The exact team optimum of a [`SharedRewardGame`] by min-cost assignment
/// ([`SharedRewardGame::team_optimum`]): one profile, no enumeration, so it works for
/// games far too large to enumerate. One iteration.
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::SharedRewardAssignment;
/// use sweep_game::SharedRewardAction as A;
/// // 100 players, 100 targets: 101^100 profiles, solved directly.
/// let actions = (0..100)
///     .map(|i| (0..100).map(|t| A::reaching(((i * 7 + t * 13) % 31) as f64, t)).collect())
///     .collect();
/// let g = SharedRewardGame::new(actions, 100, 50.0)?;
/// let s = SharedRewardAssignment.solve(&g, &Limits::default())?;
/// assert_eq!(s.pure().len(), 1);
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// As [`SharedRewardGame::team_optimum`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SharedRewardAssignment;

impl Solver<SharedRewardGame> for SharedRewardAssignment {
    fn name(&self) -> &'static str {
        "assignment"
    }

    fn solve_with(
        &self,
        game: &SharedRewardGame,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error> {
        let mut run = Run::new(limits, on_equilibrium);
        let opt = game.team_optimum()?;
        run.tick(1);
        let t = run
            .report(Equilibrium::Pure(opt.profile))
            .unwrap_or(Termination::Complete);
        Ok(run.finish(t))
    }
}

/// How to pick one pure equilibrium among several.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum SelectionPolicy {
    /// The equilibrium of least team cost (see [`TeamOptimum`]); for an
    /// identical-interest game this is a team optimum. Ties go to the lexicographically
    /// smallest profile.
    #[default]
    MinTeamCost,
    /// The lexicographically smallest equilibrium.
    Lexicographic,
}

/// Picks one pure Nash equilibrium by `policy`, deterministically; `None` if the game has
/// none.
///
/// # Errors
///
/// [`Error::TooManyProfiles`] or [`Error::NonFiniteCost`].
///
/// # Examples
///
/// ```
/// use sweep_game::{algo::{select_pure_equilibrium, SelectionPolicy}, DenseGame, Limits};
/// // Battle of the sexes: (0, 0) costs -3 in total, (1, 1) too; the tie goes to (0, 0).
/// let g = DenseGame::from_bimatrix(
///     &[vec![-2.0, 0.0], vec![0.0, -1.0]],
///     &[vec![-1.0, 0.0], vec![0.0, -2.0]],
/// )?;
/// let pick = select_pure_equilibrium(&g, SelectionPolicy::MinTeamCost, &Limits::default())?;
/// assert_eq!(pick, Some(vec![0, 0]));
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// O(P · n).
pub fn select_pure_equilibrium<G: Game + ?Sized>(
    game: &G,
    policy: SelectionPolicy,
    limits: &Limits,
) -> Result<Option<Vec<usize>>, Error> {
    let eqs = PureNash.solve(game, limits)?.pure();
    match policy {
        SelectionPolicy::Lexicographic => Ok(eqs.into_iter().next()),
        SelectionPolicy::MinTeamCost => {
            let space = game.profile_space(limits.max_profiles)?;
            let costs = team_costs(game, limits)?;
            let mut best: Option<(f64, Vec<usize>)> = None;
            for p in eqs {
                let c = costs[space.index(&p)];
                // eqs are in lexicographic order: keep the first of equal cost
                if best.as_ref().is_none_or(|(b, _)| c < *b) {
                    best = Some((c, p));
                }
            }
            Ok(best.map(|(_, p)| p))
        }
    }
}
