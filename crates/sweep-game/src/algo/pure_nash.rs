//! All pure Nash equilibria by best-response marking.

use crate::error::Error;
use crate::game::Game;
use crate::solver::{Equilibrium, Flow, Limits, Run, Solution, Solver, Termination};

/// Finds every pure Nash equilibrium of any finite N-player game.
///
/// For each player `i` and each profile `a_{-i}` of the others, the costs
/// `c_i(·, a_{-i})` are read once, their minimum taken, and the profiles attaining it are
/// marked as best responses of `i`; a profile is an equilibrium iff it is marked for every
/// player. Costs are compared exactly (no tolerance): an action is a best response iff its
/// cost equals the minimum.
///
/// Equilibria are reported in lexicographic order of profiles. An *iteration* is one
/// (player, profile) cost read; limits are checked every few thousand iterations, and a
/// run stopped by a budget ends in [`Error::BudgetExhausted`] with no equilibria (the
/// marking must finish before any profile is known to be one).
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::PureNash;
/// // Battle of the sexes (costs): two pure equilibria.
/// let g = DenseGame::from_bimatrix(
///     &[vec![-2.0, 0.0], vec![0.0, -1.0]],
///     &[vec![-1.0, 0.0], vec![0.0, -2.0]],
/// )?;
/// let s = PureNash.solve(&g, &Limits::default())?;
/// assert_eq!(s.pure(), vec![vec![0, 0], vec![1, 1]]);
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// O(P · n) time for `P = Π k_i` profiles and n players (two reads of each cost), and
/// P bytes plus `max_i Π_{j>i} k_j` floats of extra memory; games that are not stored
/// densely need P floats more for one player's costs at a time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PureNash;

/// All pure Nash equilibria of `game`, sorted lexicographically.
///
/// # Errors
///
/// [`Error::TooManyProfiles`] if the game has more than `limits.max_profiles` profiles,
/// [`Error::NonFiniteCost`] for a NaN or infinite cost.
///
/// # Examples
///
/// ```
/// use sweep_game::{algo::pure_nash, DenseGame, Limits};
/// let pd = DenseGame::from_bimatrix(
///     &[vec![1.0, 3.0], vec![0.0, 2.0]],
///     &[vec![1.0, 0.0], vec![3.0, 2.0]],
/// )?;
/// assert_eq!(pure_nash(&pd, &Limits::default())?, vec![vec![1, 1]]);
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// As [`PureNash`].
pub fn pure_nash<G: Game + ?Sized>(game: &G, limits: &Limits) -> Result<Vec<Vec<usize>>, Error> {
    Ok(PureNash.solve(game, limits)?.pure())
}

/// How many cost reads between two checks of the limits.
const CHECK_EVERY: usize = 1 << 14;

impl<G: Game + ?Sized> Solver<G> for PureNash {
    fn name(&self) -> &'static str {
        "pure"
    }

    fn solve_with(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error> {
        let space = game.profile_space(limits.max_profiles)?;
        let mut run = Run::new(limits, on_equilibrium);
        let len = space.len();
        let n = space.num_players();
        let mut ok = vec![true; len];
        let mut mins = vec![0.0_f64; space.strides().first().copied().unwrap_or(1)];
        let mut since_check = 0usize;
        for i in 0..n {
            let costs = game.player_costs(i, &space)?;
            let k = space.actions()[i];
            let stride = space.strides()[i];
            let block = k * stride;
            let row_min = &mut mins[..stride];
            for base in (0..len).step_by(block) {
                let c = &costs[base..base + block];
                let okb = &mut ok[base..base + block];
                if stride == 1 {
                    // the last player: its actions are contiguous
                    let m = c.iter().copied().fold(f64::INFINITY, f64::min);
                    for (o, &cj) in okb.iter_mut().zip(c) {
                        *o &= cj <= m;
                    }
                } else {
                    row_min.copy_from_slice(&c[..stride]);
                    for row in c.chunks_exact(stride).skip(1) {
                        for (mj, &cj) in row_min.iter_mut().zip(row) {
                            // branch-free select, so the loop vectorises
                            *mj = if cj < *mj { cj } else { *mj };
                        }
                    }
                    for (row, okrow) in c.chunks_exact(stride).zip(okb.chunks_exact_mut(stride)) {
                        for ((o, &cj), &mj) in okrow.iter_mut().zip(row).zip(row_min.iter()) {
                            *o &= cj <= mj;
                        }
                    }
                }
                since_check += block;
                if since_check >= CHECK_EVERY {
                    if let Some(t) = run.tick(since_check as u64) {
                        return run.finish_exhaustive("pure", t);
                    }
                    since_check = 0;
                }
            }
        }
        run.tick(since_check as u64);
        let mut profile = vec![0; n];
        for (idx, _) in ok.iter().enumerate().filter(|(_, o)| **o) {
            space.profile_into(idx, &mut profile);
            if let Some(t) = run.report(Equilibrium::Pure(profile.clone())) {
                return Ok(run.finish(t));
            }
        }
        Ok(run.finish(Termination::Complete))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::{ClosureGame, DenseGame};
    use crate::space::ProfileSpace;

    #[test]
    fn finds_coordination_equilibria_and_honours_callback() {
        let g = DenseGame::from_fn(ProfileSpace::new(&[3, 3, 3]).unwrap(), |_, p| {
            if p[0] == p[1] && p[1] == p[2] {
                0.0
            } else {
                1.0
            }
        })
        .unwrap();
        let all = pure_nash(&g, &Limits::default()).unwrap();
        // all-equal profiles, plus every profile where no single player can create unanimity
        assert!(all.contains(&vec![0, 0, 0]) && all.contains(&vec![2, 2, 2]));
        assert!(all.contains(&vec![0, 1, 2]));
        assert!(!all.contains(&vec![0, 0, 1]));
        let mut seen = 0;
        let s = PureNash
            .solve_with(&g, &Limits::default(), &mut |_| {
                seen += 1;
                if seen == 2 {
                    Flow::Stop
                } else {
                    Flow::Continue
                }
            })
            .unwrap();
        assert_eq!(s.termination, Termination::Stopped);
        assert_eq!(s.pure(), all[..2].to_vec());
    }

    #[test]
    fn limits() {
        let g = ClosureGame::new(vec![10; 5], |i, p: &[usize]| (p[i] + p[0]) as f64).unwrap();
        assert_eq!(
            PureNash
                .solve(&g, &Limits::default().with_max_profiles(99_999))
                .unwrap_err(),
            Error::TooManyProfiles { limit: 99_999 }
        );
        match PureNash.solve(&g, &Limits::default().with_max_iterations(10_000)) {
            Err(Error::BudgetExhausted {
                method: "pure",
                budget: crate::Budget::Iterations(10_000),
                found,
                ..
            }) => assert!(found.is_empty()),
            other => panic!("expected the iteration budget to run out, got {other:?}"),
        }
        let s = PureNash.solve(&g, &Limits::default()).unwrap();
        assert_eq!(s.termination, Termination::Complete);
        assert_eq!(s.pure(), vec![vec![0; 5]]);
        let bad = ClosureGame::new(
            vec![2, 2],
            |_, p: &[usize]| if p[0] == 1 { f64::NAN } else { 0.0 },
        )
        .unwrap();
        assert!(matches!(
            PureNash.solve(&bad, &Limits::default()),
            Err(Error::NonFiniteCost { .. })
        ));
    }
}
