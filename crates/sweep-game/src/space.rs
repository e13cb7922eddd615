//! The space of pure profiles of a game: action counts, row-major strides, overflow-checked
//! profile counts.
//!
//! # Profile order
//!
//! Profiles are numbered in **row-major** order: the *last* player's action varies fastest,
//! so the index of `(a_0, …, a_{n-1})` is `Σ a_i · s_i` with stride `s_i = Π_{j>i} k_j`.
//! This is the order of `itertools.product(range(k_0), …)` in Python, of numpy's C order,
//! and of the `costs` list in `gambit_peer.py`'s JSON files. It is also lexicographic order,
//! so walking indices upward lists profiles sorted lexicographically.
//!
//! Gambit's `.nfg` files use the opposite convention (the *first* player varies fastest);
//! [`crate::nfg`] converts between the two.

use crate::error::Error;

/// Default upper bound on the number of pure profiles a solver or a dense game accepts:
/// 2^26 = 67,108,864 profiles (a dense 2-player cost tensor of that size takes 1 GiB).
pub const DEFAULT_MAX_PROFILES: usize = 1 << 26;

/// `Π k_i` with overflow checks, refused beyond `limit`.
///
/// # Errors
///
/// [`Error::NoPlayers`] for an empty list, [`Error::NoActions`] for a zero entry, and
/// [`Error::TooManyProfiles`] if the product overflows `usize` or exceeds `limit`.
///
/// # Examples
///
/// ```
/// use sweep_game::{checked_profile_count, Error};
/// assert_eq!(checked_profile_count(&[3, 5, 2], 1000), Ok(30));
/// assert_eq!(checked_profile_count(&[10; 40], usize::MAX), Err(Error::TooManyProfiles { limit: usize::MAX }));
/// assert_eq!(checked_profile_count(&[2, 0], 1000), Err(Error::NoActions { player: 1 }));
/// ```
///
/// # Complexity
///
/// O(n) for n players; stops at the first factor that exceeds the limit.
pub fn checked_profile_count(actions: &[usize], limit: usize) -> Result<usize, Error> {
    if actions.is_empty() {
        return Err(Error::NoPlayers);
    }
    if let Some(player) = actions.iter().position(|&k| k == 0) {
        return Err(Error::NoActions { player });
    }
    let mut count: usize = 1;
    for &k in actions {
        count = count
            .checked_mul(k)
            .filter(|&c| c <= limit)
            .ok_or(Error::TooManyProfiles { limit })?;
    }
    Ok(count)
}

/// The pure-profile space of an N-player game: actions per player, strides and the
/// (checked) number of profiles.
///
/// # Examples
///
/// ```
/// use sweep_game::ProfileSpace;
/// let space = ProfileSpace::new(&[2, 3])?;
/// assert_eq!(space.len(), 6);
/// assert_eq!(space.strides(), &[3, 1]);
/// assert_eq!(space.index(&[1, 2]), 5);
/// assert_eq!(space.profile(5), vec![1, 2]);
/// # Ok::<(), sweep_game::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ProfileSpace {
    actions: Vec<usize>,
    strides: Vec<usize>,
    len: usize,
}

/// Checks that `profile` picks one action for each of `n` players, player `i`'s below
/// `actions(i)`.
///
/// # Errors
///
/// [`Error::LengthMismatch`] or [`Error::ActionOutOfRange`] (the first player out of
/// range).
pub(crate) fn check_actions(
    n: usize,
    actions: impl Fn(usize) -> usize,
    profile: &[usize],
) -> Result<(), Error> {
    if profile.len() != n {
        return Err(Error::LengthMismatch {
            what: "profile",
            expected: n,
            got: profile.len(),
        });
    }
    for (player, &action) in profile.iter().enumerate() {
        let actions = actions(player);
        if action >= actions {
            return Err(Error::ActionOutOfRange {
                player,
                action,
                actions,
            });
        }
    }
    Ok(())
}

impl ProfileSpace {
    /// The space of `actions[i]` actions for each player `i`, with the default limit
    /// [`DEFAULT_MAX_PROFILES`].
    ///
    /// # Errors
    ///
    /// As [`checked_profile_count`].
    pub fn new(actions: &[usize]) -> Result<Self, Error> {
        Self::with_limit(actions, DEFAULT_MAX_PROFILES)
    }

    /// The space of `actions[i]` actions for each player `i`, refusing more than
    /// `max_profiles` profiles.
    ///
    /// # Errors
    ///
    /// As [`checked_profile_count`].
    pub fn with_limit(actions: &[usize], max_profiles: usize) -> Result<Self, Error> {
        let len = checked_profile_count(actions, max_profiles)?;
        let mut strides = vec![1; actions.len()];
        for i in (0..actions.len().saturating_sub(1)).rev() {
            strides[i] = strides[i + 1] * actions[i + 1];
        }
        Ok(Self {
            actions: actions.to_vec(),
            strides,
            len,
        })
    }

    /// This space, when it has at most `max_profiles` profiles (a game's
    /// [`Game::profile_space`](crate::game::Game::profile_space) for a stored space).
    pub(crate) fn within(&self, max_profiles: usize) -> Result<Self, Error> {
        if self.len > max_profiles {
            return Err(Error::TooManyProfiles {
                limit: max_profiles,
            });
        }
        Ok(self.clone())
    }

    /// Number of players.
    #[must_use]
    pub fn num_players(&self) -> usize {
        self.actions.len()
    }

    /// Number of actions of each player.
    #[must_use]
    pub fn actions(&self) -> &[usize] {
        &self.actions
    }

    /// Row-major strides: `strides()[i] = Π_{j>i} k_j`.
    #[must_use]
    pub fn strides(&self) -> &[usize] {
        &self.strides
    }

    /// Number of pure profiles `Π k_i`.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always `false`: a valid space has at least one profile.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Row-major index of a profile.
    ///
    /// # Panics
    ///
    /// If `profile` has the wrong length or an action out of range.
    #[must_use]
    #[track_caller]
    pub fn index(&self, profile: &[usize]) -> usize {
        assert_eq!(profile.len(), self.actions.len(), "profile length");
        profile
            .iter()
            .zip(&self.actions)
            .zip(&self.strides)
            .map(|((&a, &k), &s)| {
                assert!(a < k, "action {a} out of range 0..{k}");
                a * s
            })
            .sum()
    }

    /// Row-major index of a profile, checked.
    ///
    /// # Errors
    ///
    /// [`Error::LengthMismatch`] or [`Error::ActionOutOfRange`].
    pub fn checked_index(&self, profile: &[usize]) -> Result<usize, Error> {
        self.check_profile(profile)?;
        Ok(self.index(profile))
    }

    /// Checks that `profile` is a pure profile of this space.
    ///
    /// # Errors
    ///
    /// [`Error::LengthMismatch`] or [`Error::ActionOutOfRange`].
    pub fn check_profile(&self, profile: &[usize]) -> Result<(), Error> {
        check_actions(self.actions.len(), |i| self.actions[i], profile)
    }

    /// The profile with row-major index `index`.
    ///
    /// # Panics
    ///
    /// If `index >= self.len()`.
    #[must_use]
    #[track_caller]
    pub fn profile(&self, index: usize) -> Vec<usize> {
        let mut out = vec![0; self.actions.len()];
        self.profile_into(index, &mut out);
        out
    }

    /// Writes the profile with row-major index `index` into `out`.
    ///
    /// # Panics
    ///
    /// If `index >= self.len()` or `out.len()` differs from the number of players.
    #[track_caller]
    pub fn profile_into(&self, index: usize, out: &mut [usize]) {
        assert!(index < self.len, "profile index {index} out of range");
        assert_eq!(out.len(), self.actions.len(), "profile length");
        let mut rest = index;
        for i in (0..self.actions.len()).rev() {
            out[i] = rest % self.actions[i];
            rest /= self.actions[i];
        }
    }

    /// Index of the same profile in Gambit's order (first player fastest).
    ///
    /// # Panics
    ///
    /// If `index >= self.len()`.
    #[must_use]
    #[track_caller]
    pub fn to_gambit_index(&self, index: usize) -> usize {
        assert!(index < self.len, "profile index {index} out of range");
        let mut rest = index;
        let mut out = 0;
        let mut gstride = self.len;
        for i in (0..self.actions.len()).rev() {
            let a = rest % self.actions[i];
            rest /= self.actions[i];
            gstride /= self.actions[i];
            out += a * gstride;
        }
        out
    }

    /// An iterator over all profiles in row-major (lexicographic) order.
    #[must_use]
    pub fn iter(&self) -> Profiles<'_> {
        Profiles {
            space: self,
            next: Some(vec![0; self.actions.len()]),
        }
    }
}

impl<'a> IntoIterator for &'a ProfileSpace {
    type Item = Vec<usize>;
    type IntoIter = Profiles<'a>;
    fn into_iter(self) -> Profiles<'a> {
        self.iter()
    }
}

/// Iterator over the profiles of a [`ProfileSpace`], in lexicographic order.
#[derive(Debug, Clone)]
pub struct Profiles<'a> {
    space: &'a ProfileSpace,
    next: Option<Vec<usize>>,
}

impl Iterator for Profiles<'_> {
    type Item = Vec<usize>;
    fn next(&mut self) -> Option<Vec<usize>> {
        let current = self.next.take()?;
        let mut succ = current.clone();
        if advance(&mut succ, self.space.actions()) {
            self.next = Some(succ);
        }
        Some(current)
    }
}

/// Advances `profile` to its lexicographic successor; `false` after the last one (and the
/// profile is then reset to all zeros).
pub(crate) fn advance(profile: &mut [usize], actions: &[usize]) -> bool {
    for i in (0..profile.len()).rev() {
        profile[i] += 1;
        if profile[i] < actions[i] {
            return true;
        }
        profile[i] = 0;
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strides_and_roundtrip() {
        let s = ProfileSpace::new(&[2, 3, 4]).unwrap();
        assert_eq!(s.strides(), &[12, 4, 1]);
        for (i, p) in s.iter().enumerate() {
            assert_eq!(s.index(&p), i);
            assert_eq!(s.profile(i), p);
        }
        assert_eq!(s.iter().count(), 24);
    }

    #[test]
    fn gambit_index_has_first_player_fastest() {
        let s = ProfileSpace::new(&[2, 3, 4]).unwrap();
        for p in &s {
            let g = p[0] + 2 * p[1] + 6 * p[2];
            assert_eq!(s.to_gambit_index(s.index(&p)), g);
        }
    }

    #[test]
    fn limits_are_enforced() {
        assert_eq!(
            ProfileSpace::with_limit(&[5, 5], 24),
            Err(Error::TooManyProfiles { limit: 24 })
        );
        assert!(ProfileSpace::with_limit(&[5, 5], 25).is_ok());
        assert_eq!(ProfileSpace::new(&[]), Err(Error::NoPlayers));
        assert_eq!(
            ProfileSpace::new(&[usize::MAX, 2]),
            Err(Error::TooManyProfiles {
                limit: DEFAULT_MAX_PROFILES
            })
        );
    }

    #[test]
    fn checked_index_rejects_bad_profiles() {
        let s = ProfileSpace::new(&[2, 3]).unwrap();
        assert!(matches!(
            s.checked_index(&[1]),
            Err(Error::LengthMismatch { .. })
        ));
        assert_eq!(
            s.checked_index(&[1, 3]),
            Err(Error::ActionOutOfRange {
                player: 1,
                action: 3,
                actions: 3
            })
        );
    }
}
