//! The crate's error type.

use std::time::Duration;

use crate::solver::{Budget, Equilibrium};

/// Everything that can go wrong when building, reading or solving a game.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A game needs at least one player.
    #[error("a game needs at least one player")]
    NoPlayers,
    /// Every player needs at least one action.
    #[error("player {player} has no actions")]
    NoActions {
        /// The player without actions (0-based).
        player: usize,
    },
    /// The number of pure profiles, `Π k_i`, is over the configured limit (or overflows `usize`).
    #[error("the game has more than {limit} pure profiles")]
    TooManyProfiles {
        /// The configured limit on the number of profiles.
        limit: usize,
    },
    /// Players × profiles, the number of payoff entries to store, is over
    /// [`crate::Limits::max_payoffs`] (or overflows `usize`).
    #[error("the game has more than {limit} payoff entries (players x profiles)")]
    TooManyPayoffs {
        /// The configured limit.
        limit: usize,
    },
    /// A cost (or payoff, or reward) is NaN or infinite.
    #[error("cost of player {player} at profile {profile:?} is not finite")]
    NonFiniteCost {
        /// The player whose cost is not finite.
        player: usize,
        /// The pure profile (0-based action indices) at which it occurs.
        profile: Vec<usize>,
    },
    /// A value that must be finite (e.g. a shared reward) is NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which value.
        what: &'static str,
    },
    /// A buffer or list has the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    LengthMismatch {
        /// What was measured.
        what: &'static str,
        /// The length required.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// An action index is out of range for its player.
    #[error("action {action} of player {player} is out of range (player has {actions} actions)")]
    ActionOutOfRange {
        /// The player.
        player: usize,
        /// The offending action index.
        action: usize,
        /// The player's number of actions.
        actions: usize,
    },
    /// A mixed strategy is not a probability distribution.
    #[error("mixed strategy of player {player} is not a probability distribution: {reason}")]
    InvalidMixedStrategy {
        /// The player.
        player: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// The solver handles only two-player games.
    #[error("this solver needs a two-player game, the game has {players} players")]
    NotTwoPlayer {
        /// The game's number of players.
        players: usize,
    },
    /// The solver handles only two-player constant-sum games.
    #[error("this solver needs a two-player constant-sum game: {reason}")]
    NotConstantSum {
        /// Where the sum of the costs differs.
        reason: String,
    },
    /// The game is too large for this solver's internal representation.
    #[error("game too large for this solver: {reason}")]
    TooLarge {
        /// Why.
        reason: String,
    },
    /// The assignment problem has more rows than columns.
    #[error("assignment needs rows <= columns, got {rows} rows and {cols} columns")]
    AssignmentShape {
        /// Number of rows (agents).
        rows: usize,
        /// Number of columns (tasks).
        cols: usize,
    },
    /// A target index of a shared-reward game is out of range.
    #[error(
        "action {action} of player {player} reaches target {target}, but there are {targets} targets"
    )]
    TargetOutOfRange {
        /// The player.
        player: usize,
        /// The action.
        action: usize,
        /// The offending target.
        target: usize,
        /// The number of targets.
        targets: usize,
    },
    /// A malformed Gambit `.nfg` file.
    #[error("nfg parse error at line {line}, column {column}: {message}")]
    Nfg {
        /// 1-based line.
        line: usize,
        /// 1-based column (in characters).
        column: usize,
        /// What was expected or found.
        message: String,
    },
    /// A budget of [`crate::Limits`] ran out before an exhaustive search finished.
    #[error(
        "{method}: the {budget} ran out after {iterations} iterations and {:.3} s; {} equilibria found so far",
        elapsed.as_secs_f64(),
        found.len()
    )]
    BudgetExhausted {
        /// The solver's name ([`crate::Solver::name`]).
        method: &'static str,
        /// Which budget ran out.
        budget: Budget,
        /// Iterations used (the solver's unit).
        iterations: u64,
        /// Wall-clock time used.
        elapsed: Duration,
        /// Every equilibrium found before the budget ran out, in the order found.
        found: Vec<Equilibrium>,
    },
    /// A solver's internal computation failed (e.g. a linear program reported an
    /// unexpected status).
    #[error("{method}: {reason}")]
    Solver {
        /// The solver's name.
        method: &'static str,
        /// What went wrong.
        reason: String,
    },
}
