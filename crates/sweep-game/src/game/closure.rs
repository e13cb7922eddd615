//! Games computed on demand from a closure.

use std::fmt;

use super::Game;
use crate::error::Error;

/// A game whose costs are computed by a closure `f(player, profile)`, so that a game too
/// large to store can still be explored (e.g. by best-response dynamics). Solvers that
/// read many costs check each one for finiteness and report [`Error::NonFiniteCost`].
///
/// # Examples
///
/// ```
/// use sweep_game::{ClosureGame, Game};
/// // 50 players with 4 actions each (4^50 profiles): the cost is the number of others on
/// // the same action.
/// let g = ClosureGame::new(vec![4; 50], |i, p: &[usize]| {
///     p.iter().enumerate().filter(|&(j, &a)| j != i && a == p[i]).count() as f64
/// })?;
/// assert_eq!(g.cost(0, &[0; 50]), 49.0);
/// # Ok::<(), sweep_game::Error>(())
/// ```
pub struct ClosureGame<F> {
    actions: Vec<usize>,
    f: F,
}

impl<F: Fn(usize, &[usize]) -> f64> ClosureGame<F> {
    /// A game with `actions[i]` actions for player `i` and costs `f(player, profile)`.
    ///
    /// # Errors
    ///
    /// [`Error::NoPlayers`] or [`Error::NoActions`]. The number of profiles is not
    /// limited here; solvers that enumerate profiles check it.
    pub fn new(actions: Vec<usize>, f: F) -> Result<Self, Error> {
        if actions.is_empty() {
            return Err(Error::NoPlayers);
        }
        if let Some(player) = actions.iter().position(|&k| k == 0) {
            return Err(Error::NoActions { player });
        }
        Ok(Self { actions, f })
    }
}

impl<F> fmt::Debug for ClosureGame<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ClosureGame")
            .field("actions", &self.actions)
            .finish_non_exhaustive()
    }
}

impl<F: Fn(usize, &[usize]) -> f64> Game for ClosureGame<F> {
    fn num_players(&self) -> usize {
        self.actions.len()
    }
    fn num_actions(&self, player: usize) -> usize {
        self.actions[player]
    }
    fn cost(&self, player: usize, profile: &[usize]) -> f64 {
        (self.f)(player, profile)
    }
    fn actions(&self) -> Vec<usize> {
        self.actions.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::ProfileSpace;

    #[test]
    fn validates_and_checks_costs() {
        let f = |_: usize, _: &[usize]| 0.0;
        assert_eq!(ClosureGame::new(vec![], f).unwrap_err(), Error::NoPlayers);
        assert_eq!(
            ClosureGame::new(vec![1, 0], f).unwrap_err(),
            Error::NoActions { player: 1 }
        );
        let g = ClosureGame::new(vec![2, 2], |i: usize, p: &[usize]| {
            if i == 1 && p == [1, 1] { f64::NAN } else { 1.0 }
        })
        .unwrap();
        let space = ProfileSpace::new(&[2, 2]).unwrap();
        assert_eq!(g.player_costs(0, &space).unwrap().len(), 4);
        assert_eq!(
            g.player_costs(1, &space).unwrap_err(),
            Error::NonFiniteCost {
                player: 1,
                profile: vec![1, 1]
            }
        );
        assert!(g.profile_space(3).is_err());
    }
}
