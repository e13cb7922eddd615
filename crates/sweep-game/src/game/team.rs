//! Identical-interest (team) games.

use std::borrow::Cow;

use super::{Game, check_space};
use crate::error::Error;
use crate::space::ProfileSpace;

/// An identical-interest game: every player pays the same cost `team_cost(p)`.
/// Stored as one cost per profile, in row-major order.
///
/// # Examples
///
/// ```
/// use sweep_game::{Game, ProfileSpace, TeamGame};
/// // Two players coordinate: both pay 0 when they pick the same action.
/// let g = TeamGame::from_fn(ProfileSpace::new(&[3, 3])?, |p| if p[0] == p[1] { 0.0 } else { 1.0 })?;
/// assert_eq!(g.cost(0, &[2, 2]), 0.0);
/// assert_eq!(g.cost(1, &[0, 2]), 1.0);
/// assert!(g.is_identical_interest());
/// # Ok::<(), sweep_game::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TeamGame {
    space: ProfileSpace,
    costs: Vec<f64>,
}

impl TeamGame {
    /// A team game with `costs[p]` at row-major profile index `p`.
    ///
    /// # Errors
    ///
    /// [`Error::LengthMismatch`] if `costs.len() != space.len()`, [`Error::NonFiniteCost`]
    /// (reported for player 0) for a NaN or infinite cost.
    pub fn from_costs(space: ProfileSpace, costs: Vec<f64>) -> Result<Self, Error> {
        if costs.len() != space.len() {
            return Err(Error::LengthMismatch {
                what: "team costs",
                expected: space.len(),
                got: costs.len(),
            });
        }
        if let Some(bad) = costs.iter().position(|c| !c.is_finite()) {
            return Err(Error::NonFiniteCost {
                player: 0,
                profile: space.profile(bad),
            });
        }
        Ok(Self { space, costs })
    }

    /// A team game whose common cost at profile `p` is `f(p)`.
    ///
    /// # Errors
    ///
    /// As [`TeamGame::from_costs`].
    pub fn from_fn(space: ProfileSpace, mut f: impl FnMut(&[usize]) -> f64) -> Result<Self, Error> {
        let costs = space.iter().map(|p| f(&p)).collect();
        Self::from_costs(space, costs)
    }

    /// The common cost at `profile`.
    ///
    /// # Panics
    ///
    /// If `profile` is not a profile of this game.
    #[must_use]
    #[track_caller]
    pub fn team_cost(&self, profile: &[usize]) -> f64 {
        self.costs[self.space.index(profile)]
    }

    /// The common costs, in row-major profile order.
    #[must_use]
    pub fn costs(&self) -> &[f64] {
        &self.costs
    }

    /// The profile space.
    #[must_use]
    pub fn space(&self) -> &ProfileSpace {
        &self.space
    }
}

impl Game for TeamGame {
    fn num_players(&self) -> usize {
        self.space.num_players()
    }
    fn num_actions(&self, player: usize) -> usize {
        self.space.actions()[player]
    }
    fn cost(&self, player: usize, profile: &[usize]) -> f64 {
        assert!(player < self.num_players(), "player {player} out of range");
        self.team_cost(profile)
    }
    fn actions(&self) -> Vec<usize> {
        self.space.actions().to_vec()
    }
    fn profile_space(&self, max_profiles: usize) -> Result<ProfileSpace, Error> {
        self.space.within(max_profiles)
    }
    fn is_identical_interest(&self) -> bool {
        true
    }
    fn player_costs(&self, player: usize, space: &ProfileSpace) -> Result<Cow<'_, [f64]>, Error> {
        assert!(player < self.num_players(), "player {player} out of range");
        check_space(self, space)?;
        Ok(Cow::Borrowed(&self.costs))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_costs() {
        let space = ProfileSpace::new(&[2, 2]).unwrap();
        assert!(matches!(
            TeamGame::from_costs(space.clone(), vec![0.0; 3]),
            Err(Error::LengthMismatch { .. })
        ));
        assert_eq!(
            TeamGame::from_costs(space, vec![0.0, 1.0, f64::NEG_INFINITY, 2.0]),
            Err(Error::NonFiniteCost {
                player: 0,
                profile: vec![1, 0]
            })
        );
    }
}
