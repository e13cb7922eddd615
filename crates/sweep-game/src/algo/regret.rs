//! Regret: how much a player could gain by deviating unilaterally.

use crate::error::Error;
use crate::game::Game;
use crate::profile::{MixedProfile, check_pure};
use crate::solver::Limits;
use crate::space::advance;

/// Each player's regret at a pure profile: its cost there minus its best cost over
/// unilateral deviations (≥ 0; 0 for all players iff the profile is a pure Nash
/// equilibrium).
///
/// # Errors
///
/// [`Error::LengthMismatch`] or [`Error::ActionOutOfRange`] for a bad profile,
/// [`Error::NonFiniteCost`] if a cost read is not finite.
///
/// # Examples
///
/// ```
/// use sweep_game::{algo::pure_regrets, DenseGame};
/// let pd = DenseGame::from_bimatrix(
///     &[vec![1.0, 3.0], vec![0.0, 2.0]],
///     &[vec![1.0, 0.0], vec![3.0, 2.0]],
/// )?;
/// assert_eq!(pure_regrets(&pd, &[0, 0])?, vec![1.0, 1.0]);
/// assert_eq!(pure_regrets(&pd, &[1, 1])?, vec![0.0, 0.0]);
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// `Σ_i k_i` cost evaluations.
pub fn pure_regrets<G: Game + ?Sized>(game: &G, profile: &[usize]) -> Result<Vec<f64>, Error> {
    check_pure(game, profile)?;
    let n = game.num_players();
    let mut dev = profile.to_vec();
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut best = f64::INFINITY;
        let mut here = f64::NAN;
        for a in 0..game.num_actions(i) {
            dev[i] = a;
            let c = game.cost(i, &dev);
            if !c.is_finite() {
                return Err(Error::NonFiniteCost {
                    player: i,
                    profile: dev,
                });
            }
            if a == profile[i] {
                here = c;
            }
            best = best.min(c);
        }
        dev[i] = profile[i];
        out.push(here - best);
    }
    Ok(out)
}

/// Expected cost of each pure action of each player against the others' mixed
/// strategies: `out[i][a] = E[c_i(a, σ_{-i})]`.
///
/// # Errors
///
/// [`Error::TooManyProfiles`], [`Error::NonFiniteCost`], or [`Error::LengthMismatch`] if
/// the profile does not fit the game.
///
/// # Complexity
///
/// O(P · n) for P profiles and n players.
pub fn expected_action_costs<G: Game + ?Sized>(
    game: &G,
    profile: &MixedProfile,
    limits: &Limits,
) -> Result<Vec<Vec<f64>>, Error> {
    let space = game.profile_space(limits.max_profiles)?;
    let n = space.num_players();
    check_fits(game, profile)?;
    let probs = profile.probabilities();
    let mut out: Vec<Vec<f64>> = space.actions().iter().map(|&k| vec![0.0; k]).collect();
    let tables: Vec<_> = (0..n)
        .map(|i| game.player_costs(i, &space))
        .collect::<Result<_, _>>()?;
    // profiles in row-major order, the last player's action innermost: `prefix[i]` is
    // the product of the probabilities of players 0..i (left to right), `suffix[i]`
    // that of players i.. (right to left), player i's weight their product
    let last = n - 1;
    let mut p = vec![0usize; n];
    let mut prefix = vec![1.0; n + 1];
    let mut suffix = vec![1.0; n + 1];
    let mut idx = 0usize;
    loop {
        for i in 0..last {
            prefix[i + 1] = prefix[i] * probs[i][p[i]];
        }
        for (b, &q) in probs[last].iter().enumerate() {
            p[last] = b;
            suffix[last] = suffix[n] * q;
            for i in (0..last).rev() {
                suffix[i] = suffix[i + 1] * probs[i][p[i]];
            }
            for i in 0..n {
                let w = prefix[i] * suffix[i + 1];
                if w != 0.0 {
                    out[i][p[i]] += w * tables[i][idx];
                }
            }
            idx += 1;
        }
        if !advance(&mut p[..last], &space.actions()[..last]) {
            break;
        }
    }
    Ok(out)
}

/// Each player's regret at a mixed profile: its expected cost minus the expected cost of
/// its best pure reply to the others (≥ 0 up to rounding; all 0 iff the profile is a Nash
/// equilibrium, all ≤ ε iff it is an ε-equilibrium).
///
/// # Errors
///
/// As [`expected_action_costs`].
///
/// # Examples
///
/// ```
/// use sweep_game::{algo::mixed_regrets, DenseGame, Limits, MixedProfile};
/// let pennies = DenseGame::from_bimatrix(
///     &[vec![-1.0, 1.0], vec![1.0, -1.0]],
///     &[vec![1.0, -1.0], vec![-1.0, 1.0]],
/// )?;
/// let half = MixedProfile::new(&pennies, vec![vec![0.5, 0.5]; 2])?;
/// assert_eq!(mixed_regrets(&pennies, &half, &Limits::default())?, vec![0.0, 0.0]);
/// let skewed = MixedProfile::new(&pennies, vec![vec![0.5, 0.5], vec![1.0, 0.0]])?;
/// assert_eq!(mixed_regrets(&pennies, &skewed, &Limits::default())?, vec![1.0, 0.0]);
/// # Ok::<(), sweep_game::Error>(())
/// ```
///
/// # Complexity
///
/// As [`expected_action_costs`].
pub fn mixed_regrets<G: Game + ?Sized>(
    game: &G,
    profile: &MixedProfile,
    limits: &Limits,
) -> Result<Vec<f64>, Error> {
    let e = expected_action_costs(game, profile, limits)?;
    Ok(e.iter()
        .zip(profile.probabilities())
        .map(|(costs, sigma)| {
            let mine: f64 = costs.iter().zip(sigma).map(|(c, p)| c * p).sum();
            let best = costs.iter().copied().fold(f64::INFINITY, f64::min);
            (mine - best).max(0.0)
        })
        .collect())
}

/// The largest player regret at a mixed profile (0 at a Nash equilibrium).
///
/// # Errors
///
/// As [`mixed_regrets`].
pub fn max_regret<G: Game + ?Sized>(
    game: &G,
    profile: &MixedProfile,
    limits: &Limits,
) -> Result<f64, Error> {
    Ok(mixed_regrets(game, profile, limits)?
        .into_iter()
        .fold(0.0, f64::max))
}

fn check_fits<G: Game + ?Sized>(game: &G, profile: &MixedProfile) -> Result<(), Error> {
    if profile.num_players() != game.num_players() {
        return Err(Error::LengthMismatch {
            what: "mixed profile",
            expected: game.num_players(),
            got: profile.num_players(),
        });
    }
    for i in 0..game.num_players() {
        if profile.strategy(i).len() != game.num_actions(i) {
            return Err(Error::LengthMismatch {
                what: "mixed strategy",
                expected: game.num_actions(i),
                got: profile.strategy(i).len(),
            });
        }
    }
    Ok(())
}
