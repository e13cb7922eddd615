//! Finite N-player games in cost form (every player minimises its cost), and their
//! implementations.
//!
//! | type | storage | use |
//! |---|---|---|
//! | [`DenseGame`] | one flat tensor of shape `[n, k_0, …, k_{n-1}]` | general games |
//! | [`TeamGame`] | one cost per profile | identical-interest games |
//! | [`ClosureGame`] | none: a closure | huge or structured games |
//! | [`SharedRewardGame`] | per-action cost and target | the robots' step game |
//!
//! [`PayoffView`] shows any of them in payoff form (payoff = −cost).

mod closure;
mod dense;
mod payoff;
mod shared_reward;
mod team;

pub use closure::ClosureGame;
pub use dense::DenseGame;
pub use payoff::PayoffView;
pub use shared_reward::{SharedRewardAction, SharedRewardGame, SharedRewardOptimum};
pub use team::TeamGame;

use std::borrow::Cow;

use crate::error::Error;
use crate::space::{ProfileSpace, advance};

/// A finite game in cost form: `num_players()` players, player `i` has
/// `num_actions(i)` actions numbered `0..num_actions(i)`, and `cost(i, profile)` is what
/// player `i` pays at a pure profile. Players **minimise** cost.
///
/// Only the three first methods are required; the others have default implementations
/// that implementors with flat storage override for speed.
///
/// # Examples
///
/// ```
/// use sweep_game::{Game, DenseGame};
/// // Prisoner's dilemma in years of prison (action 0 = cooperate, 1 = defect).
/// let pd = DenseGame::from_bimatrix(
///     &[vec![1.0, 3.0], vec![0.0, 2.0]],
///     &[vec![1.0, 0.0], vec![3.0, 2.0]],
/// )?;
/// assert_eq!(pd.num_players(), 2);
/// assert_eq!(pd.cost(0, &[1, 0]), 0.0);
/// assert_eq!(pd.payoff(0, &[1, 0]), 0.0);
/// # Ok::<(), sweep_game::Error>(())
/// ```
pub trait Game {
    /// Number of players (at least one in a valid game).
    fn num_players(&self) -> usize;

    /// Number of actions of `player` (at least one in a valid game).
    ///
    /// Implementations may panic if `player >= self.num_players()`.
    fn num_actions(&self, player: usize) -> usize;

    /// Cost of `player` at the pure profile `profile` (one action index per player).
    ///
    /// Implementations may panic if `player` or an action is out of range.
    fn cost(&self, player: usize, profile: &[usize]) -> f64;

    /// Payoff (= −cost) of `player` at `profile`.
    fn payoff(&self, player: usize, profile: &[usize]) -> f64 {
        -self.cost(player, profile)
    }

    /// Number of actions of every player.
    fn actions(&self) -> Vec<usize> {
        (0..self.num_players())
            .map(|i| self.num_actions(i))
            .collect()
    }

    /// The profile space, refusing more than `max_profiles` profiles.
    ///
    /// # Errors
    ///
    /// As [`crate::checked_profile_count`].
    fn profile_space(&self, max_profiles: usize) -> Result<ProfileSpace, Error> {
        ProfileSpace::with_limit(&self.actions(), max_profiles)
    }

    /// Whether all players are known to share one cost function (identical interests).
    /// The default, `false`, means "not known", not "certainly not".
    fn is_identical_interest(&self) -> bool {
        false
    }

    /// The costs of `player` at every profile of `space`, in row-major order.
    /// The default evaluates [`Game::cost`] at each profile; games with flat storage
    /// borrow it.
    ///
    /// # Errors
    ///
    /// [`Error::NonFiniteCost`] if a cost is NaN or infinite, [`Error::LengthMismatch`]
    /// if `space` is not this game's space.
    ///
    /// # Complexity
    ///
    /// O(|space| · cost of one [`Game::cost`] call), O(|space|) memory.
    fn player_costs(&self, player: usize, space: &ProfileSpace) -> Result<Cow<'_, [f64]>, Error> {
        check_space(self, space)?;
        let mut out = Vec::with_capacity(space.len());
        let mut profile = vec![0; space.num_players()];
        loop {
            let c = self.cost(player, &profile);
            if !c.is_finite() {
                return Err(Error::NonFiniteCost { player, profile });
            }
            out.push(c);
            if !advance(&mut profile, space.actions()) {
                break;
            }
        }
        Ok(Cow::Owned(out))
    }
}

/// Checks that `space` has the game's actions.
pub(crate) fn check_space<G: Game + ?Sized>(game: &G, space: &ProfileSpace) -> Result<(), Error> {
    if space.num_players() != game.num_players() {
        return Err(Error::LengthMismatch {
            what: "profile space",
            expected: game.num_players(),
            got: space.num_players(),
        });
    }
    for (i, &k) in space.actions().iter().enumerate() {
        if game.num_actions(i) != k {
            return Err(Error::LengthMismatch {
                what: "actions of a player in the profile space",
                expected: game.num_actions(i),
                got: k,
            });
        }
    }
    Ok(())
}

/// Checks that the game has at least one player and every player an action.
///
/// # Errors
///
/// [`Error::NoPlayers`] or [`Error::NoActions`].
pub(crate) fn check_shape<G: Game + ?Sized>(game: &G) -> Result<(), Error> {
    if game.num_players() == 0 {
        return Err(Error::NoPlayers);
    }
    if let Some(player) = (0..game.num_players()).find(|&i| game.num_actions(i) == 0) {
        return Err(Error::NoActions { player });
    }
    Ok(())
}

macro_rules! forward_game {
    ($($t:tt)*) => {
        impl<G: Game + ?Sized> Game for $($t)* {
            fn num_players(&self) -> usize {
                (**self).num_players()
            }
            fn num_actions(&self, player: usize) -> usize {
                (**self).num_actions(player)
            }
            fn cost(&self, player: usize, profile: &[usize]) -> f64 {
                (**self).cost(player, profile)
            }
            fn payoff(&self, player: usize, profile: &[usize]) -> f64 {
                (**self).payoff(player, profile)
            }
            fn actions(&self) -> Vec<usize> {
                (**self).actions()
            }
            fn profile_space(&self, max_profiles: usize) -> Result<ProfileSpace, Error> {
                (**self).profile_space(max_profiles)
            }
            fn is_identical_interest(&self) -> bool {
                (**self).is_identical_interest()
            }
            fn player_costs(
                &self,
                player: usize,
                space: &ProfileSpace,
            ) -> Result<Cow<'_, [f64]>, Error> {
                (**self).player_costs(player, space)
            }
        }
    };
}

forward_game!(&G);
forward_game!(&mut G);
forward_game!(Box<G>);
