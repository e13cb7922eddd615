//! Games where players share the reward of the targets they reach.

use super::Game;
use crate::algo::assignment::min_cost_assignment;
use crate::error::Error;

/// One action of a [`SharedRewardGame`] player: its private cost and the target it
/// reaches, if any.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SharedRewardAction {
    /// The private cost of taking the action.
    pub cost: f64,
    /// The target (0-based) the action reaches, if any.
    pub target: Option<usize>,
}

impl SharedRewardAction {
    /// An action of cost `cost` reaching `target`.
    #[must_use]
    pub fn reaching(cost: f64, target: usize) -> Self {
        Self {
            cost,
            target: Some(target),
        }
    }

    /// An action of cost `cost` reaching no target.
    #[must_use]
    pub fn idle(cost: f64) -> Self {
        Self { cost, target: None }
    }
}

/// A game with shared rewards: each player's action has a private cost and may reach one
/// target; every distinct target reached earns a reward `R`, shared equally among the
/// players that reach it. Player `i`'s cost at a profile is
/// `c_i(a_i) − R / m_t` if its action reaches target `t` (reached by `m_t` players), and
/// `c_i(a_i)` otherwise.
///
/// The social (team) cost `Σ_i cost_i = Σ_i c_i(a_i) − R · |targets reached|` is minimised
/// exactly and in polynomial time by [`SharedRewardGame::team_optimum`].
///
/// # Examples
///
/// ```
/// use sweep_game::{Game, SharedRewardAction as A, SharedRewardGame};
/// // Two robots, two dirty cells worth 10 each; robot 1 is far from cell 0.
/// let g = SharedRewardGame::new(
///     vec![
///         vec![A::idle(0.0), A::reaching(2.0, 0), A::reaching(3.0, 1)],
///         vec![A::idle(0.0), A::reaching(9.0, 0), A::reaching(1.0, 1)],
///     ],
///     2,
///     10.0,
/// )?;
/// assert_eq!(g.cost(0, &[1, 1]), 2.0 - 10.0 / 2.0); // both on cell 0: shared
/// let best = g.team_optimum()?;
/// assert_eq!(best.profile, vec![1, 2]);
/// assert_eq!(best.cost, 2.0 + 1.0 - 20.0);
/// # Ok::<(), sweep_game::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SharedRewardGame {
    actions: Vec<Vec<SharedRewardAction>>,
    num_targets: usize,
    reward: f64,
}

/// An optimal profile of a [`SharedRewardGame`] and its social cost.
#[derive(Debug, Clone, PartialEq)]
pub struct SharedRewardOptimum {
    /// One action per player.
    pub profile: Vec<usize>,
    /// Its social cost `Σ_i c_i(a_i) − R · |targets reached|`.
    pub cost: f64,
}

impl SharedRewardGame {
    /// A game where `actions[i]` lists player `i`'s actions, targets are numbered
    /// `0..num_targets` and each reached target is worth `reward`.
    ///
    /// # Errors
    ///
    /// [`Error::NoPlayers`], [`Error::NoActions`], [`Error::TargetOutOfRange`],
    /// [`Error::NonFiniteCost`] for a NaN or infinite action cost (reported at the
    /// profile where that player takes the action and the others take action 0), and
    /// [`Error::NonFinite`] for a NaN or infinite reward.
    pub fn new(
        actions: Vec<Vec<SharedRewardAction>>,
        num_targets: usize,
        reward: f64,
    ) -> Result<Self, Error> {
        if actions.is_empty() {
            return Err(Error::NoPlayers);
        }
        if !reward.is_finite() {
            return Err(Error::NonFinite {
                what: "the shared reward",
            });
        }
        for (player, list) in actions.iter().enumerate() {
            if list.is_empty() {
                return Err(Error::NoActions { player });
            }
            for (action, a) in list.iter().enumerate() {
                if !a.cost.is_finite() {
                    let mut profile = vec![0; actions.len()];
                    profile[player] = action;
                    return Err(Error::NonFiniteCost { player, profile });
                }
                if let Some(target) = a.target {
                    if target >= num_targets {
                        return Err(Error::TargetOutOfRange {
                            player,
                            action,
                            target,
                            targets: num_targets,
                        });
                    }
                }
            }
        }
        Ok(Self {
            actions,
            num_targets,
            reward,
        })
    }

    /// The reward of one reached target.
    #[must_use]
    pub fn reward(&self) -> f64 {
        self.reward
    }

    /// Number of targets.
    #[must_use]
    pub fn num_targets(&self) -> usize {
        self.num_targets
    }

    /// Player `i`'s actions.
    ///
    /// # Panics
    ///
    /// If `player` is out of range.
    #[must_use]
    #[track_caller]
    pub fn player_actions(&self, player: usize) -> &[SharedRewardAction] {
        &self.actions[player]
    }

    /// The social cost `Σ_i c_i(a_i) − R · |distinct targets reached|` at `profile`.
    ///
    /// # Panics
    ///
    /// If `profile` has the wrong length or an action out of range.
    ///
    /// # Complexity
    ///
    /// O(n + targets).
    #[must_use]
    #[track_caller]
    pub fn team_cost(&self, profile: &[usize]) -> f64 {
        assert_eq!(profile.len(), self.actions.len(), "profile length");
        let mut reached = vec![false; self.num_targets];
        let mut cost = 0.0;
        let mut count = 0usize;
        for (list, &a) in self.actions.iter().zip(profile) {
            let action = list[a];
            cost += action.cost;
            if let Some(t) = action.target {
                if !reached[t] {
                    reached[t] = true;
                    count += 1;
                }
            }
        }
        cost - self.reward * count as f64
    }

    /// A profile of minimum social cost, found as a min-cost assignment of players to
    /// distinct targets.
    ///
    /// Each player either *represents* one target `t` (taking its cheapest action reaching
    /// `t`, worth `cost − R`) or stays *unassigned* (taking its cheapest action overall);
    /// a target has at most one representative. Every profile costs at least the best such
    /// assignment, and the assignment's profile costs at most that, so it is optimal.
    /// Ties between actions are broken towards the lowest action index.
    ///
    /// # Errors
    ///
    /// Only [`Error::TooLarge`] if `n · (targets + n)` overflows `usize`.
    ///
    /// # Complexity
    ///
    /// O(n² · (targets + n) + `Σ_i k_i`) time, O(n · (targets + n)) memory, for n players.
    pub fn team_optimum(&self) -> Result<SharedRewardOptimum, Error> {
        let n = self.actions.len();
        let t = self.num_targets;
        let cols = t.checked_add(n).ok_or_else(|| Error::TooLarge {
            reason: "targets + players overflows".into(),
        })?;
        let size = n.checked_mul(cols).ok_or_else(|| Error::TooLarge {
            reason: "assignment matrix size overflows".into(),
        })?;
        // cheapest action overall, and per target, for each player
        let mut null_action = vec![0usize; n];
        let mut best_for_target = vec![usize::MAX; size];
        let mut matrix = vec![0.0; size];
        for (i, list) in self.actions.iter().enumerate() {
            let mut best = 0;
            for (a, act) in list.iter().enumerate() {
                if act.cost < list[best].cost {
                    best = a;
                }
                if let Some(target) = act.target {
                    let slot = &mut best_for_target[i * cols + target];
                    if *slot == usize::MAX || act.cost < list[*slot].cost {
                        *slot = a;
                    }
                }
            }
            null_action[i] = best;
            let null_cost = list[best].cost;
            for target in 0..t {
                let a = best_for_target[i * cols + target];
                if a != usize::MAX {
                    let gain = (list[a].cost - self.reward) - null_cost;
                    matrix[i * cols + target] = gain.min(0.0);
                }
            }
        }
        let assignment = min_cost_assignment(&matrix, n, cols)?;
        let profile: Vec<usize> = (0..n)
            .map(|i| {
                let c = assignment.column_of_row[i];
                if c < t && matrix[i * cols + c] < 0.0 {
                    best_for_target[i * cols + c]
                } else {
                    null_action[i]
                }
            })
            .collect();
        let cost = self.team_cost(&profile);
        Ok(SharedRewardOptimum { profile, cost })
    }
}

impl Game for SharedRewardGame {
    fn num_players(&self) -> usize {
        self.actions.len()
    }
    fn num_actions(&self, player: usize) -> usize {
        self.actions[player].len()
    }
    fn cost(&self, player: usize, profile: &[usize]) -> f64 {
        let mine = self.actions[player][profile[player]];
        match mine.target {
            None => mine.cost,
            Some(t) => {
                let m = self
                    .actions
                    .iter()
                    .zip(profile)
                    .filter(|(list, a)| list[**a].target == Some(t))
                    .count();
                mine.cost - self.reward / m as f64
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::ProfileSpace;
    use proptest::prelude::*;

    fn arb_game() -> impl Strategy<Value = SharedRewardGame> {
        (1usize..=4, 1usize..=4, 0.0f64..20.0).prop_flat_map(|(n, t, r)| {
            let action = (0.0f64..10.0, proptest::option::of(0..t))
                .prop_map(|(cost, target)| SharedRewardAction { cost, target });
            let player = proptest::collection::vec(action, 1..=4);
            (proptest::collection::vec(player, n), Just(t), Just(r))
                .prop_map(|(a, t, r)| SharedRewardGame::new(a, t, r).unwrap())
        })
    }

    #[test]
    fn bad_input() {
        assert_eq!(SharedRewardGame::new(vec![], 1, 1.0), Err(Error::NoPlayers));
        assert_eq!(
            SharedRewardGame::new(vec![vec![]], 1, 1.0),
            Err(Error::NoActions { player: 0 })
        );
        assert!(matches!(
            SharedRewardGame::new(vec![vec![SharedRewardAction::reaching(0.0, 3)]], 1, 1.0),
            Err(Error::TargetOutOfRange { target: 3, .. })
        ));
        assert!(matches!(
            SharedRewardGame::new(vec![vec![SharedRewardAction::idle(f64::NAN)]], 1, 1.0),
            Err(Error::NonFiniteCost { .. })
        ));
        assert!(matches!(
            SharedRewardGame::new(vec![vec![SharedRewardAction::idle(0.0)]], 1, f64::INFINITY),
            Err(Error::NonFinite { .. })
        ));
    }

    proptest! {
        #![proptest_config(proptest::test_runner::Config {
            rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_2026),
            ..proptest::test_runner::Config::default()
        })]

        #[test]
        fn assignment_equals_exhaustive(g in arb_game()) {
            let space = ProfileSpace::new(&g.actions()).unwrap();
            let best = space.iter().map(|p| g.team_cost(&p)).fold(f64::INFINITY, f64::min);
            let opt = g.team_optimum().unwrap();
            prop_assert!((opt.cost - best).abs() <= 1e-9, "{} vs {}", opt.cost, best);
            // the social cost is the sum of the players' costs
            let sum: f64 = (0..g.num_players()).map(|i| g.cost(i, &opt.profile)).sum();
            prop_assert!((sum - opt.cost).abs() <= 1e-9);
        }
    }
}
