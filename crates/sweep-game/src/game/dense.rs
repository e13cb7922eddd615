//! A game stored as one flat cost tensor.

use std::borrow::Cow;

use super::{Game, check_space};
use crate::error::Error;
use crate::space::ProfileSpace;

/// A game stored as one dense cost tensor of shape `[n, k_0, …, k_{n-1}]` in row-major
/// order: player `i`'s cost at the profile with row-major index `p` (see
/// [`crate::space`]) is `costs()[i * len + p]`, where `len = Π k_j`.
///
/// Storing each player's costs contiguously lets the pure-equilibrium enumeration stream
/// through memory. All costs are checked to be finite on construction.
///
/// # Examples
///
/// ```
/// use sweep_game::{DenseGame, Game, ProfileSpace};
/// // Matching pennies: player 0 wants to match, player 1 to mismatch.
/// let space = ProfileSpace::new(&[2, 2])?;
/// let g = DenseGame::from_fn(space, |i, p| {
///     let matched = p[0] == p[1];
///     if (i == 0) == matched { -1.0 } else { 1.0 }
/// })?;
/// assert_eq!(g.cost(0, &[1, 1]), -1.0);
/// assert_eq!(g.cost(1, &[1, 1]), 1.0);
/// # Ok::<(), sweep_game::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DenseGame {
    space: ProfileSpace,
    costs: Vec<f64>,
    identical: bool,
}

impl DenseGame {
    /// A game from player-major costs: `costs[i * space.len() + p]` is player `i`'s cost at
    /// row-major profile index `p`.
    ///
    /// # Errors
    ///
    /// [`Error::LengthMismatch`] if `costs.len() != n · space.len()`, [`Error::TooManyProfiles`]
    /// if that product overflows, [`Error::NonFiniteCost`] for a NaN or infinite cost.
    pub fn from_player_costs(space: ProfileSpace, costs: Vec<f64>) -> Result<Self, Error> {
        let expected = space
            .len()
            .checked_mul(space.num_players())
            .ok_or(Error::TooManyProfiles { limit: space.len() })?;
        if costs.len() != expected {
            return Err(Error::LengthMismatch {
                what: "cost tensor",
                expected,
                got: costs.len(),
            });
        }
        if let Some(bad) = costs.iter().position(|c| !c.is_finite()) {
            return Err(Error::NonFiniteCost {
                player: bad / space.len(),
                profile: space.profile(bad % space.len()),
            });
        }
        let len = space.len();
        let identical =
            (1..space.num_players()).all(|i| costs[i * len..(i + 1) * len] == costs[..len]);
        Ok(Self {
            space,
            costs,
            identical,
        })
    }

    /// A game from profile-major costs: `costs[p * n + i]` is player `i`'s cost at
    /// row-major profile index `p` (the flattened `costs` list of `gambit_peer.py`'s JSON).
    ///
    /// # Errors
    ///
    /// As [`DenseGame::from_player_costs`].
    pub fn from_profile_costs(space: ProfileSpace, costs: &[f64]) -> Result<Self, Error> {
        let n = space.num_players();
        let len = space.len();
        let expected = len
            .checked_mul(n)
            .ok_or(Error::TooManyProfiles { limit: len })?;
        if costs.len() != expected {
            return Err(Error::LengthMismatch {
                what: "cost list",
                expected,
                got: costs.len(),
            });
        }
        let mut out = vec![0.0; expected];
        for p in 0..len {
            for i in 0..n {
                out[i * len + p] = costs[p * n + i];
            }
        }
        Self::from_player_costs(space, out)
    }

    /// A game whose cost of player `i` at profile `p` is `f(i, p)`.
    ///
    /// # Errors
    ///
    /// [`Error::TooManyProfiles`] if the tensor size overflows, [`Error::NonFiniteCost`]
    /// if `f` returns NaN or an infinity.
    ///
    /// # Complexity
    ///
    /// `n · Π k_i` calls of `f`.
    pub fn from_fn(
        space: ProfileSpace,
        mut f: impl FnMut(usize, &[usize]) -> f64,
    ) -> Result<Self, Error> {
        let n = space.num_players();
        let len = space.len();
        let total = len
            .checked_mul(n)
            .ok_or(Error::TooManyProfiles { limit: len })?;
        let mut costs = vec![0.0; total];
        for (p, profile) in space.iter().enumerate() {
            for i in 0..n {
                costs[i * len + p] = f(i, &profile);
            }
        }
        Self::from_player_costs(space, costs)
    }

    /// A game with payoffs (maximised) `f(i, p)`, stored as costs `-f(i, p)`.
    ///
    /// # Errors
    ///
    /// As [`DenseGame::from_fn`].
    pub fn from_payoff_fn(
        space: ProfileSpace,
        mut f: impl FnMut(usize, &[usize]) -> f64,
    ) -> Result<Self, Error> {
        Self::from_fn(space, |i, p| -f(i, p))
    }

    /// A two-player game from cost matrices: `a[r][c]` is the row player's cost and
    /// `b[r][c]` the column player's cost when row `r` meets column `c`.
    ///
    /// # Errors
    ///
    /// [`Error::NoActions`] for an empty matrix, [`Error::LengthMismatch`] for ragged or
    /// mismatched matrices, [`Error::NonFiniteCost`] for NaN or infinite entries.
    pub fn from_bimatrix(a: &[Vec<f64>], b: &[Vec<f64>]) -> Result<Self, Error> {
        let rows = a.len();
        let cols = a.first().map_or(0, Vec::len);
        let space = ProfileSpace::new(&[rows, cols])?;
        if b.len() != rows {
            return Err(Error::LengthMismatch {
                what: "column player's matrix",
                expected: rows,
                got: b.len(),
            });
        }
        for row in a.iter().chain(b) {
            if row.len() != cols {
                return Err(Error::LengthMismatch {
                    what: "matrix row",
                    expected: cols,
                    got: row.len(),
                });
            }
        }
        let mut costs = Vec::with_capacity(2 * rows * cols);
        costs.extend(a.iter().flatten());
        costs.extend(b.iter().flatten());
        Self::from_player_costs(space, costs)
    }

    /// Materialises any game, refusing more than `max_profiles` profiles.
    ///
    /// # Errors
    ///
    /// As [`Game::profile_space`] and [`Game::player_costs`].
    pub fn from_game<G: Game + ?Sized>(game: &G, max_profiles: usize) -> Result<Self, Error> {
        let space = game.profile_space(max_profiles)?;
        let mut costs = Vec::with_capacity(space.len() * space.num_players());
        for i in 0..space.num_players() {
            costs.extend_from_slice(&game.player_costs(i, &space)?);
        }
        Self::from_player_costs(space, costs)
    }

    /// The profile space.
    #[must_use]
    pub fn space(&self) -> &ProfileSpace {
        &self.space
    }

    /// The whole player-major cost tensor.
    #[must_use]
    pub fn costs(&self) -> &[f64] {
        &self.costs
    }

    /// Player `i`'s costs at every profile in row-major order.
    ///
    /// # Panics
    ///
    /// If `player` is out of range.
    #[must_use]
    #[track_caller]
    pub fn costs_of(&self, player: usize) -> &[f64] {
        let len = self.space.len();
        &self.costs[player * len..(player + 1) * len]
    }
}

impl Game for DenseGame {
    fn num_players(&self) -> usize {
        self.space.num_players()
    }
    fn num_actions(&self, player: usize) -> usize {
        self.space.actions()[player]
    }
    fn cost(&self, player: usize, profile: &[usize]) -> f64 {
        self.costs[player * self.space.len() + self.space.index(profile)]
    }
    fn actions(&self) -> Vec<usize> {
        self.space.actions().to_vec()
    }
    fn profile_space(&self, max_profiles: usize) -> Result<ProfileSpace, Error> {
        self.space.within(max_profiles)
    }
    fn is_identical_interest(&self) -> bool {
        self.identical
    }
    fn player_costs(&self, player: usize, space: &ProfileSpace) -> Result<Cow<'_, [f64]>, Error> {
        check_space(self, space)?;
        Ok(Cow::Borrowed(self.costs_of(player)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_agree() {
        let space = ProfileSpace::new(&[2, 3]).unwrap();
        let f = |i: usize, p: &[usize]| (10 * i + 3 * p[0] + p[1]) as f64;
        let a = DenseGame::from_fn(space.clone(), f).unwrap();
        let mut profile_major = Vec::new();
        for p in &space {
            profile_major.push(f(0, &p));
            profile_major.push(f(1, &p));
        }
        let b = DenseGame::from_profile_costs(space, &profile_major).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.cost(1, &[1, 2]), 15.0);
        assert_eq!(a.costs_of(1)[5], 15.0);
    }

    #[test]
    fn rejects_bad_input() {
        let space = ProfileSpace::new(&[2, 2]).unwrap();
        assert!(matches!(
            DenseGame::from_player_costs(space.clone(), vec![0.0; 7]),
            Err(Error::LengthMismatch { .. })
        ));
        let mut c = vec![0.0; 8];
        c[6] = f64::NAN;
        assert_eq!(
            DenseGame::from_player_costs(space.clone(), c),
            Err(Error::NonFiniteCost {
                player: 1,
                profile: vec![1, 0]
            })
        );
        assert!(matches!(
            DenseGame::from_fn(space, |_, _| f64::INFINITY),
            Err(Error::NonFiniteCost { .. })
        ));
        assert_eq!(
            DenseGame::from_bimatrix(&[], &[]),
            Err(Error::NoActions { player: 0 })
        );
    }

    #[test]
    fn detects_identical_interest() {
        let space = ProfileSpace::new(&[2, 2]).unwrap();
        let t = DenseGame::from_fn(space.clone(), |_, p| (p[0] + p[1]) as f64).unwrap();
        assert!(t.is_identical_interest());
        let g = DenseGame::from_fn(space, |i, p| (i + p[0]) as f64).unwrap();
        assert!(!g.is_identical_interest());
    }
}
