//! A payoff (maximisation) view of a cost game.

use super::Game;

/// Shows a cost game in payoff form, for users who think in payoffs: `payoff = −cost`.
///
/// # Examples
///
/// ```
/// use sweep_game::{DenseGame, PayoffView};
/// let g = DenseGame::from_bimatrix(&[vec![1.0, 2.0]], &[vec![3.0, 4.0]])?;
/// let view = PayoffView::new(&g);
/// assert_eq!(view.payoff(1, &[0, 1]), -4.0);
/// assert_eq!(view.payoffs(&[0, 0]), vec![-1.0, -3.0]);
/// # Ok::<(), sweep_game::Error>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct PayoffView<G> {
    game: G,
}

impl<G: Game> PayoffView<G> {
    /// Wraps a game (or a reference to one).
    pub fn new(game: G) -> Self {
        Self { game }
    }

    /// Number of players.
    pub fn num_players(&self) -> usize {
        self.game.num_players()
    }

    /// Number of actions of `player`.
    pub fn num_actions(&self, player: usize) -> usize {
        self.game.num_actions(player)
    }

    /// Payoff of `player` at a pure profile.
    pub fn payoff(&self, player: usize, profile: &[usize]) -> f64 {
        self.game.payoff(player, profile)
    }

    /// Payoffs of all players at a pure profile.
    pub fn payoffs(&self, profile: &[usize]) -> Vec<f64> {
        (0..self.num_players())
            .map(|i| self.payoff(i, profile))
            .collect()
    }

    /// The underlying cost game.
    pub fn game(&self) -> &G {
        &self.game
    }

    /// Unwraps the cost game.
    pub fn into_inner(self) -> G {
        self.game
    }
}
