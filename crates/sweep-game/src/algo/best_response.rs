//! Sequential best-response dynamics.

use std::collections::HashMap;

use crate::error::Error;
use crate::game::{Game, check_shape};
use crate::solver::{Equilibrium, Flow, Limits, Run, Solution, Solver, Termination};

/// Sequential best-response dynamics: players take turns in order 0, 1, …, n−1, 0, …;
/// on its turn a player switches to its best response (the lowest-index action of least
/// cost) if that is *strictly* cheaper than its current action. The run ends
///
/// * with [`Termination::Complete`] and the equilibrium reached, once n turns in a row
///   change nothing;
/// * with [`Termination::Cycle`] if the profile at the start of a round repeats (the
///   dynamics are deterministic, so they would loop forever);
/// * with [`Termination::IterationLimit`] / [`Termination::TimeLimit`] otherwise.
///
/// An iteration is one player's turn. The game is never enumerated, so this works on
/// [`crate::ClosureGame`]s far too large to store; [`Limits::max_profiles`] is not used.
/// In potential games (including identical-interest ones) it always converges.
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::BestResponseDynamics;
/// // 30 players choose one of 3 resources; cost = number of players on it.
/// let g = ClosureGame::new(vec![3; 30], |i, p: &[usize]| {
///     p.iter().filter(|&&a| a == p[i]).count() as f64
/// })?;
/// let s = BestResponseDynamics::default().solve(&g, &Limits::default())?;
/// assert!(s.is_complete());
/// let eq = &s.pure()[0];
/// for r in 0..3 {
///     assert_eq!(eq.iter().filter(|&&a| a == r).count(), 10);
/// }
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// `O(k_i)` cost evaluations per turn; O(n) memory per remembered round for cycle detection.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct BestResponseDynamics {
    /// The starting profile; all zeros if `None`.
    pub start: Option<Vec<usize>>,
}

impl BestResponseDynamics {
    /// Dynamics starting from `start`.
    #[must_use]
    pub fn from(start: Vec<usize>) -> Self {
        Self { start: Some(start) }
    }
}

impl<G: Game + ?Sized> Solver<G> for BestResponseDynamics {
    fn name(&self) -> &'static str {
        "best-response"
    }

    fn solve_with(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error> {
        check_shape(game)?;
        let n = game.num_players();
        let mut profile = self.start.clone().unwrap_or_else(|| vec![0; n]);
        crate::MixedProfile::pure(game, &profile)?; // validates the start
        let mut run = Run::new(limits, on_equilibrium);
        let mut seen: HashMap<Vec<usize>, u64> = HashMap::new();
        let mut round = 0u64;
        let mut unchanged = 0usize;
        loop {
            if let Some(&earlier) = seen.get(&profile) {
                return Ok(run.finish(Termination::Cycle {
                    period: round - earlier,
                }));
            }
            seen.insert(profile.clone(), round);
            for i in 0..n {
                let current = profile[i];
                let mut best = current;
                let mut best_cost = cost_checked(game, i, &profile)?;
                for a in 0..game.num_actions(i) {
                    if a == current {
                        continue;
                    }
                    profile[i] = a;
                    let c = cost_checked(game, i, &profile)?;
                    if c < best_cost {
                        best = a;
                        best_cost = c;
                    }
                }
                profile[i] = best;
                if best == current {
                    unchanged += 1;
                } else {
                    unchanged = 0;
                }
                if unchanged >= n {
                    let t = run
                        .report(Equilibrium::Pure(profile))
                        .unwrap_or(Termination::Complete);
                    run.tick(1);
                    return Ok(run.finish(t));
                }
                if let Some(t) = run.tick(1) {
                    return Ok(run.finish(t));
                }
            }
            round += 1;
        }
    }
}

fn cost_checked<G: Game + ?Sized>(
    game: &G,
    player: usize,
    profile: &[usize],
) -> Result<f64, Error> {
    let c = game.cost(player, profile);
    if c.is_finite() {
        Ok(c)
    } else {
        Err(Error::NonFiniteCost {
            player,
            profile: profile.to_vec(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::fixtures::{matching_pennies as pennies, prisoners_dilemma};

    #[test]
    fn detects_cycles_and_limits() {
        let s = BestResponseDynamics::default()
            .solve(&pennies(), &Limits::default())
            .unwrap();
        assert!(
            matches!(s.termination, Termination::Cycle { period: 2 }),
            "{s:?}"
        );
        assert!(s.equilibria.is_empty());
        let s = BestResponseDynamics::default()
            .solve(&pennies(), &Limits::default().with_max_iterations(3))
            .unwrap();
        assert_eq!(s.termination, Termination::IterationLimit);
        assert_eq!(s.iterations, 3);
    }

    #[test]
    fn converges_on_prisoners_dilemma() {
        let pd = prisoners_dilemma();
        let s = BestResponseDynamics::default()
            .solve(&pd, &Limits::default())
            .unwrap();
        assert_eq!(s.pure(), vec![vec![1, 1]]);
        assert!(
            BestResponseDynamics::from(vec![0, 2])
                .solve(&pd, &Limits::default())
                .is_err()
        );
    }
}
