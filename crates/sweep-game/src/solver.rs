//! The solver interface: one trait, run limits, a per-equilibrium callback, and the
//! shape of a result.

use std::time::{Duration, Instant};

use crate::error::Error;
use crate::game::Game;
use crate::profile::MixedProfile;
use crate::space::DEFAULT_MAX_PROFILES;

/// Bounds on a solver run: the size of a game a solver accepts and the budgets it runs
/// within.
///
/// The iteration and time budgets are checked by every solver between iterations.
/// Exhaustive (exponential) methods — pure-profile and team enumeration, support and
/// vertex enumeration, `enumpoly` — end with [`Error::BudgetExhausted`] when a budget runs
/// out: the error names the budget and carries every equilibrium found so far (which the
/// callback of [`Solver::solve_with`] has also seen as it was found). Iterative methods
/// (Lemke–Howson, logit, Lyapunov, …) return their best candidate with
/// [`Termination::IterationLimit`] or [`Termination::TimeLimit`] instead.
///
/// # Examples
///
/// ```
/// use std::time::Duration;
/// use sweep_game::Limits;
/// let limits = Limits::default()
///     .with_max_profiles(1_000_000)
///     .with_max_iterations(10_000)
///     .with_time_limit(Duration::from_millis(50));
/// assert_eq!(limits.max_profiles, 1_000_000);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Refuse (with [`Error::TooManyProfiles`]) games with more pure profiles than this.
    pub max_profiles: usize,
    /// Stop after this many iterations; what an iteration is depends on the solver
    /// (documented on each).
    pub max_iterations: Option<u64>,
    /// Stop after this much wall-clock time (checked between iterations).
    pub time_limit: Option<Duration>,
    /// Refuse games (and `.nfg` files) that would store more payoff entries than this:
    /// players × profiles (default [`DEFAULT_MAX_PAYOFFS`], 1 GiB of `f64`).
    pub max_payoffs: usize,
}

/// Default of [`Limits::max_payoffs`]: 2²⁷ entries, a two-player game at
/// [`DEFAULT_MAX_PROFILES`].
pub const DEFAULT_MAX_PAYOFFS: usize = 1 << 27;

/// Which budget of [`Limits`] ran out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Budget {
    /// [`Limits::max_iterations`], with its value.
    Iterations(u64),
    /// [`Limits::time_limit`], with its value.
    Time(Duration),
}

impl std::fmt::Display for Budget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Iterations(n) => write!(f, "iteration budget ({n} iterations)"),
            Self::Time(t) => write!(f, "time budget ({} s)", t.as_secs_f64()),
        }
    }
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_profiles: DEFAULT_MAX_PROFILES,
            max_iterations: None,
            time_limit: None,
            max_payoffs: DEFAULT_MAX_PAYOFFS,
        }
    }
}

impl Limits {
    /// Sets [`Limits::max_profiles`].
    #[must_use]
    pub fn with_max_profiles(mut self, max_profiles: usize) -> Self {
        self.max_profiles = max_profiles;
        self
    }

    /// Sets [`Limits::max_payoffs`].
    #[must_use]
    pub fn with_max_payoffs(mut self, max_payoffs: usize) -> Self {
        self.max_payoffs = max_payoffs;
        self
    }

    /// Sets [`Limits::max_iterations`].
    #[must_use]
    pub fn with_max_iterations(mut self, iterations: u64) -> Self {
        self.max_iterations = Some(iterations);
        self
    }

    /// Sets [`Limits::time_limit`].
    #[must_use]
    pub fn with_time_limit(mut self, limit: Duration) -> Self {
        self.time_limit = Some(limit);
        self
    }
}

/// What a per-equilibrium callback tells the solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Keep searching.
    Continue,
    /// Stop now; the equilibrium just reported is kept.
    Stop,
}

/// Why a solver returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Termination {
    /// The search finished: every equilibrium the method can find was reported.
    Complete,
    /// The callback asked to stop.
    Stopped,
    /// [`Limits::max_iterations`] was reached.
    IterationLimit,
    /// [`Limits::time_limit`] was reached.
    TimeLimit,
    /// An approximate method could make no further progress (e.g. its step size
    /// collapsed); what it reports is its best, with its measured regret.
    Stalled,
    /// An enumeration of all isolated equilibria ([`crate::algo::EnumPoly`]) finished,
    /// but on this many supports part of the solution set is not isolated (a continuum
    /// holding an equilibrium) or could not be certified: the equilibria reported are
    /// the certified isolated ones (see [`crate::algo::EnumPoly::enumerate`]).
    NonIsolated {
        /// Number of such supports.
        supports: u64,
    },
    /// Best-response dynamics revisited a state: it cycles with this period (in rounds).
    Cycle {
        /// Number of rounds in the cycle.
        period: u64,
    },
}

/// A correlated equilibrium: a probability distribution over pure profiles (those of
/// positive probability, with their probabilities), such that no player gains by
/// deviating from any recommendation it receives (or, for a coarse one, by ignoring the
/// recommendation altogether).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Correlated {
    /// The pure profiles of positive probability (0-based actions), in lexicographic
    /// order.
    pub profiles: Vec<Vec<usize>>,
    /// Their probabilities, summing to 1.
    pub probabilities: Vec<f64>,
    /// The largest gain any player can make by disobeying (≥ 0; 0 up to rounding).
    pub max_violation: f64,
}

/// An equilibrium (or candidate) reported by a solver.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Equilibrium {
    /// A pure profile: one action index per player.
    Pure(Vec<usize>),
    /// A mixed profile, with the largest player regret measured at it.
    Mixed {
        /// The profile.
        profile: MixedProfile,
        /// `max_i regret_i` (see [`crate::algo::mixed_regrets`]); 0 up to rounding for
        /// exact methods, ε for approximate ones.
        regret: f64,
    },
    /// A correlated (or coarse correlated) equilibrium.
    Correlated(Correlated),
}

impl Equilibrium {
    /// The pure profile, if this is a pure equilibrium.
    #[must_use]
    pub fn as_pure(&self) -> Option<&[usize]> {
        match self {
            Self::Pure(p) => Some(p),
            _ => None,
        }
    }

    /// The mixed profile, if this is a mixed equilibrium.
    #[must_use]
    pub fn as_mixed(&self) -> Option<&MixedProfile> {
        match self {
            Self::Mixed { profile, .. } => Some(profile),
            _ => None,
        }
    }
}

/// What a solver returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The equilibria found, in the solver's documented order.
    pub equilibria: Vec<Equilibrium>,
    /// Why the solver returned.
    pub termination: Termination,
    /// Iterations used (solver-specific unit).
    pub iterations: u64,
    /// Wall-clock time of the solve.
    pub elapsed: Duration,
}

impl Solution {
    /// The pure equilibria, in order.
    #[must_use]
    pub fn pure(&self) -> Vec<Vec<usize>> {
        self.equilibria
            .iter()
            .filter_map(|e| e.as_pure().map(<[usize]>::to_vec))
            .collect()
    }

    /// The mixed equilibria, in order.
    #[must_use]
    pub fn mixed(&self) -> Vec<MixedProfile> {
        self.equilibria
            .iter()
            .filter_map(|e| e.as_mixed().cloned())
            .collect()
    }

    /// Whether the search completed.
    #[must_use]
    pub fn is_complete(&self) -> bool {
        self.termination == Termination::Complete
    }
}

/// A method that finds equilibria of games of type `G`. Implement it to plug your own
/// method into code written against this trait; `Box<dyn Solver<G>>` works.
///
/// # Examples
///
/// ```
/// use sweep_game::prelude::*;
/// use sweep_game::algo::{LemkeHowson, PureNash, SupportEnumeration};
/// let pennies = DenseGame::from_bimatrix(
///     &[vec![-1.0, 1.0], vec![1.0, -1.0]],
///     &[vec![1.0, -1.0], vec![-1.0, 1.0]],
/// )?;
/// let solvers: Vec<Box<dyn Solver<DenseGame>>> =
///     vec![Box::new(PureNash), Box::new(SupportEnumeration), Box::new(LemkeHowson::all())];
/// let found: Vec<usize> = solvers
///     .iter()
///     .map(|s| s.solve(&pennies, &Limits::default()).map(|r| r.equilibria.len()))
///     .collect::<Result<_, _>>()?;
/// assert_eq!(found, vec![0, 1, 1]);
/// # Ok::<(), sweep_game::Error>(())
/// ```
pub trait Solver<G: Game + ?Sized> {
    /// Short name of the method (e.g. `"pure"`).
    fn name(&self) -> &'static str;

    /// Solves `game` within `limits`, calling `on_equilibrium` on each equilibrium as it
    /// is found; returning [`Flow::Stop`] ends the search.
    ///
    /// # Errors
    ///
    /// Solver-specific; typically [`Error::TooManyProfiles`] or [`Error::NonFiniteCost`].
    fn solve_with(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error>;

    /// Solves `game` within `limits`, collecting every equilibrium.
    ///
    /// # Errors
    ///
    /// As [`Solver::solve_with`].
    fn solve(&self, game: &G, limits: &Limits) -> Result<Solution, Error> {
        self.solve_with(game, limits, &mut |_| Flow::Continue)
    }
}

/// Any pointer to a solver is one (`Box<dyn Solver<G>>`, `&S`, `Rc<S>`, …).
impl<G: Game + ?Sized, P: std::ops::Deref<Target: Solver<G>>> Solver<G> for P {
    fn name(&self) -> &'static str {
        (**self).name()
    }
    fn solve_with(
        &self,
        game: &G,
        limits: &Limits,
        on_equilibrium: &mut dyn FnMut(&Equilibrium) -> Flow,
    ) -> Result<Solution, Error> {
        (**self).solve_with(game, limits, on_equilibrium)
    }
}

/// Run-time bookkeeping shared by the solvers: iteration count, clock, collected output.
pub(crate) struct Run<'a> {
    limits: Limits,
    start: Instant,
    pub(crate) iterations: u64,
    equilibria: Vec<Equilibrium>,
    callback: &'a mut dyn FnMut(&Equilibrium) -> Flow,
}

impl std::fmt::Debug for Run<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Run")
            .field("limits", &self.limits)
            .field("iterations", &self.iterations)
            .field("found", &self.equilibria.len())
            .finish_non_exhaustive()
    }
}

impl<'a> Run<'a> {
    pub(crate) fn new(limits: &Limits, callback: &'a mut dyn FnMut(&Equilibrium) -> Flow) -> Self {
        Self {
            limits: *limits,
            start: Instant::now(),
            iterations: 0,
            equilibria: Vec::new(),
            callback,
        }
    }

    /// Counts `n` iterations; `Some(reason)` if a limit is reached.
    pub(crate) fn tick(&mut self, n: u64) -> Option<Termination> {
        self.iterations = self.iterations.saturating_add(n);
        if self
            .limits
            .max_iterations
            .is_some_and(|m| self.iterations >= m)
        {
            return Some(Termination::IterationLimit);
        }
        self.check_time()
    }

    /// `Some(TimeLimit)` if the time limit has passed.
    pub(crate) fn check_time(&self) -> Option<Termination> {
        match self.limits.time_limit {
            Some(t) if self.start.elapsed() >= t => Some(Termination::TimeLimit),
            _ => None,
        }
    }

    /// Records an equilibrium; `Some(Stopped)` if the callback asks to stop.
    pub(crate) fn report(&mut self, eq: Equilibrium) -> Option<Termination> {
        let flow = (self.callback)(&eq);
        self.equilibria.push(eq);
        (flow == Flow::Stop).then_some(Termination::Stopped)
    }

    /// Ends an exhaustive search: a budget termination becomes
    /// [`Error::BudgetExhausted`] carrying what was found, anything else a [`Solution`].
    pub(crate) fn finish_exhaustive(
        self,
        method: &'static str,
        termination: Termination,
    ) -> Result<Solution, Error> {
        let budget = match termination {
            Termination::IterationLimit => {
                Budget::Iterations(self.limits.max_iterations.unwrap_or(self.iterations))
            }
            Termination::TimeLimit => Budget::Time(self.limits.time_limit.unwrap_or_default()),
            t => return Ok(self.finish(t)),
        };
        let s = self.finish(termination);
        Err(Error::BudgetExhausted {
            method,
            budget,
            iterations: s.iterations,
            elapsed: s.elapsed,
            found: s.equilibria,
        })
    }

    pub(crate) fn finish(self, termination: Termination) -> Solution {
        Solution {
            equilibria: self.equilibria,
            termination,
            iterations: self.iterations,
            elapsed: self.start.elapsed(),
        }
    }
}
