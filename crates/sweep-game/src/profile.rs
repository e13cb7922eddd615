//! Mixed profiles: one probability distribution over actions per player.

use crate::error::Error;
use crate::game::Game;
use crate::space::check_actions;

/// Tolerance on Σ probabilities = 1 accepted by [`MixedProfile::new`].
pub const PROBABILITY_TOLERANCE: f64 = 1e-9;

/// A mixed profile: `probabilities()[i][a]` is the probability that player `i` plays `a`.
///
/// # Examples
///
/// ```
/// use sweep_game::{DenseGame, MixedProfile};
/// let g = DenseGame::from_bimatrix(&vec![vec![0.0, 1.0]; 2], &vec![vec![0.0, 1.0]; 2])?;
/// let half = MixedProfile::new(&g, vec![vec![0.5, 0.5], vec![0.25, 0.75]])?;
/// assert_eq!(half.strategy(1), &[0.25, 0.75]);
/// assert!(MixedProfile::new(&g, vec![vec![0.5, 0.6], vec![1.0, 0.0]]).is_err());
/// let pure = MixedProfile::pure(&g, &[1, 0])?;
/// assert_eq!(pure.strategy(0), &[0.0, 1.0]);
/// # Ok::<(), sweep_game::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MixedProfile {
    probabilities: Vec<Vec<f64>>,
}

impl MixedProfile {
    /// A mixed profile of `game`, checked: one row per player, one entry per action, each
    /// entry finite and ≥ 0, each row summing to 1 within [`PROBABILITY_TOLERANCE`].
    ///
    /// # Errors
    ///
    /// [`Error::LengthMismatch`] or [`Error::InvalidMixedStrategy`].
    pub fn new<G: Game + ?Sized>(game: &G, probabilities: Vec<Vec<f64>>) -> Result<Self, Error> {
        if probabilities.len() != game.num_players() {
            return Err(Error::LengthMismatch {
                what: "mixed profile",
                expected: game.num_players(),
                got: probabilities.len(),
            });
        }
        for (player, row) in probabilities.iter().enumerate() {
            if row.len() != game.num_actions(player) {
                return Err(Error::LengthMismatch {
                    what: "mixed strategy",
                    expected: game.num_actions(player),
                    got: row.len(),
                });
            }
            if row.iter().any(|p| !p.is_finite() || *p < 0.0) {
                return Err(Error::InvalidMixedStrategy {
                    player,
                    reason: "a probability is negative or not finite".into(),
                });
            }
            let sum: f64 = row.iter().sum();
            if (sum - 1.0).abs() > PROBABILITY_TOLERANCE {
                return Err(Error::InvalidMixedStrategy {
                    player,
                    reason: format!("probabilities sum to {sum}"),
                });
            }
        }
        Ok(Self { probabilities })
    }

    /// The mixed profile that plays the pure profile `profile`.
    ///
    /// # Errors
    ///
    /// [`Error::LengthMismatch`] or [`Error::ActionOutOfRange`].
    pub fn pure<G: Game + ?Sized>(game: &G, profile: &[usize]) -> Result<Self, Error> {
        check_pure(game, profile)?;
        let probabilities = profile
            .iter()
            .enumerate()
            .map(|(player, &action)| {
                let mut row = vec![0.0; game.num_actions(player)];
                row[action] = 1.0;
                row
            })
            .collect();
        Ok(Self { probabilities })
    }

    /// Builds a profile without checks, for solvers whose output is valid by construction.
    pub(crate) fn from_raw(probabilities: Vec<Vec<f64>>) -> Self {
        Self { probabilities }
    }

    /// All players' strategies.
    #[must_use]
    pub fn probabilities(&self) -> &[Vec<f64>] {
        &self.probabilities
    }

    /// Player `i`'s strategy.
    ///
    /// # Panics
    ///
    /// If `player` is out of range.
    #[must_use]
    #[track_caller]
    pub fn strategy(&self, player: usize) -> &[f64] {
        &self.probabilities[player]
    }

    /// Number of players.
    #[must_use]
    pub fn num_players(&self) -> usize {
        self.probabilities.len()
    }

    /// The actions player `i` plays with probability above `tolerance`.
    ///
    /// # Panics
    ///
    /// If `player` is out of range.
    #[must_use]
    #[track_caller]
    pub fn support(&self, player: usize, tolerance: f64) -> Vec<usize> {
        self.probabilities[player]
            .iter()
            .enumerate()
            .filter(|&(_, &p)| p > tolerance)
            .map(|(a, _)| a)
            .collect()
    }

    /// The pure profile if every player plays one action with probability 1 (within
    /// `tolerance`).
    #[must_use]
    pub fn as_pure(&self, tolerance: f64) -> Option<Vec<usize>> {
        self.probabilities
            .iter()
            .map(|row| row.iter().position(|&p| (p - 1.0).abs() <= tolerance))
            .collect()
    }

    /// The largest absolute difference between two profiles' probabilities, or infinity
    /// if their shapes differ.
    #[must_use]
    pub fn distance(&self, other: &Self) -> f64 {
        if self.probabilities.len() != other.probabilities.len() {
            return f64::INFINITY;
        }
        let mut d: f64 = 0.0;
        for (a, b) in self.probabilities.iter().zip(&other.probabilities) {
            if a.len() != b.len() {
                return f64::INFINITY;
            }
            for (x, y) in a.iter().zip(b) {
                d = d.max((x - y).abs());
            }
        }
        d
    }
}

/// Checks that `profile` is a pure profile of `game`: one action per player, each in
/// range.
///
/// # Errors
///
/// [`Error::LengthMismatch`] or [`Error::ActionOutOfRange`] (the first player out of
/// range).
pub(crate) fn check_pure<G: Game + ?Sized>(game: &G, profile: &[usize]) -> Result<(), Error> {
    check_actions(game.num_players(), |i| game.num_actions(i), profile)
}
