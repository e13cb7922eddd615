//! The paper's planner: every step, build the team's step game and choose one operator
//! per robot from its Nash equilibrium.

use crate::cost::{CostModel, PaperCost};
use crate::error::Error;
use crate::model::StepModel;
use serde::{Deserialize, Serialize};
use sweep_core::{MissionState, Operator, Planner, Topology};
use sweep_game::algo::{
    BestResponseDynamics, SelectionPolicy, TeamOptimum, select_pure_equilibrium,
};
use sweep_game::{ClosureGame, Limits, ProfileSpace, Solver, TeamGame};

/// Which game the robots play.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Formulation {
    /// Every robot minimises the team cost I (the paper's team game). Its team optimum
    /// is a pure Nash equilibrium; it is the one chosen.
    #[default]
    Team,
    /// Robot i minimises its own −R_i + w_i + D_i (a congestion game with an exact
    /// potential, so a pure equilibrium exists). Among its pure equilibria the one of
    /// least team cost is chosen (ties: lexicographically first).
    Individual,
}

/// How the step game is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum StepSolver {
    /// Exact and polynomial: the team optimum as min-cost assignments of robots to
    /// distinct targets (team formulation). For the individual formulation, the
    /// assignment is the start of best-response dynamics.
    #[default]
    Assignment,
    /// Enumerate every joint action (Π k_i profiles) with sweep-game's solvers; refuses
    /// games beyond [`OneStepNash::limits`].
    Exhaustive,
    /// Sequential best-response dynamics from the team optimum, never enumerating the
    /// game (on the team game the team optimum is already a fixed point).
    BestResponse,
}

/// The paper's one-step Nash planner.
///
/// # Examples
///
/// ```
/// use sweep_core::{MissionState, Planner};
/// use sweep_planner::OneStepNash;
/// use sweep_world::World;
///
/// let office = World::paper_office();
/// let state = MissionState::new(12, office.goals(), office.starts(), true);
/// let ops = OneStepNash::default().plan(&office, &state).unwrap();
/// let names: Vec<String> = ops.iter().map(|o| o.notation(&office).to_string()).collect();
/// assert_eq!(names.len(), 3);
/// assert!(names.iter().all(|n| n.starts_with("FD(")), "{names:?}");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct OneStepNash<C = PaperCost> {
    /// The cost model.
    pub cost: C,
    /// Which game.
    pub formulation: Formulation,
    /// Which solver.
    pub solver: StepSolver,
    /// Bounds on enumeration and iterations.
    pub limits: Limits,
}

impl Default for OneStepNash<PaperCost> {
    fn default() -> Self {
        Self::new(PaperCost::default())
    }
}

impl<C: CostModel> OneStepNash<C> {
    /// The team-game planner with the assignment solver and `cost`.
    #[must_use]
    pub fn new(cost: C) -> Self {
        Self {
            cost,
            formulation: Formulation::Team,
            solver: StepSolver::Assignment,
            limits: Limits::default().with_max_profiles(1 << 22),
        }
    }

    /// The same planner with another formulation and solver.
    #[must_use]
    pub fn with(mut self, formulation: Formulation, solver: StepSolver) -> Self {
        self.formulation = formulation;
        self.solver = solver;
        self
    }

    /// Solves one step: the chosen profile of `model`.
    ///
    /// # Errors
    ///
    /// [`Error::Game`] when the game is too large for the solver.
    pub fn solve(&self, model: &StepModel) -> Result<Vec<usize>, Error> {
        match (self.formulation, self.solver) {
            (Formulation::Team, StepSolver::Assignment | StepSolver::BestResponse) => {
                model.team_optimum()
            }
            (Formulation::Team, StepSolver::Exhaustive) => {
                let space =
                    ProfileSpace::with_limit(&model.action_counts(), self.limits.max_profiles)?;
                let game = TeamGame::from_fn(space, |p| model.team_cost(p))?;
                let optima = TeamOptimum.solve(&game, &self.limits)?.pure();
                Ok(optima
                    .into_iter()
                    .next()
                    .unwrap_or_else(|| vec![0; model.robots()]))
            }
            (Formulation::Individual, StepSolver::Exhaustive) => {
                let robots: Vec<usize> = (0..model.robots()).collect();
                let game = model.shared_reward_game(&robots)?;
                match select_pure_equilibrium(&game, SelectionPolicy::MinTeamCost, &self.limits)? {
                    Some(p) => Ok(p),
                    None => model.team_optimum(),
                }
            }
            (Formulation::Individual, StepSolver::Assignment | StepSolver::BestResponse) => {
                let start = model.team_optimum()?;
                let robots: Vec<usize> = (0..model.robots()).collect();
                let game = model.shared_reward_game(&robots)?;
                let closure = ClosureGame::new(model.action_counts(), |i, p: &[usize]| {
                    sweep_game::Game::cost(&game, i, p)
                })?;
                let solution =
                    BestResponseDynamics::from(start.clone()).solve(&closure, &self.limits)?;
                Ok(solution.pure().into_iter().next().unwrap_or(start))
            }
        }
    }
}

impl<C: CostModel> Planner for OneStepNash<C> {
    type Error = Error;

    fn name(&self) -> &'static str {
        match (self.formulation, self.solver) {
            (Formulation::Team, StepSolver::Assignment) => "one-step Nash (team, assignment)",
            (Formulation::Team, StepSolver::Exhaustive) => "one-step Nash (team, exhaustive)",
            (Formulation::Team, StepSolver::BestResponse) => "one-step Nash (team, best-response)",
            (Formulation::Individual, StepSolver::Assignment) => {
                "one-step Nash (individual, assignment)"
            }
            (Formulation::Individual, StepSolver::Exhaustive) => {
                "one-step Nash (individual, exhaustive)"
            }
            (Formulation::Individual, StepSolver::BestResponse) => {
                "one-step Nash (individual, best-response)"
            }
        }
    }

    fn plan(&mut self, world: &dyn Topology, state: &MissionState) -> Result<Vec<Operator>, Error> {
        let model = StepModel::build(world, state, &self.cost)?;
        let profile = self.solve(&model)?;
        Ok(model.operators(&profile))
    }
}

/// The one-step planner with a sweep-game solver of your choice: the step game is built
/// as a dense [`TeamGame`] (team formulation) or as the
/// [`SharedRewardGame`](sweep_game::SharedRewardGame) (individual formulation), handed
/// to `solver`, and among the pure equilibria it
/// reports the one of least team cost is chosen (ties: the first reported). Exhaustive
/// solvers see at most [`OneStepWithSolver::limits`] profiles.
///
/// # Examples
///
/// ```
/// use sweep_core::{MissionState, Planner};
/// use sweep_game::algo::PureNash;
/// use sweep_planner::{Formulation, OneStepNash, OneStepWithSolver};
/// use sweep_world::World;
///
/// let office = World::paper_office();
/// let state = MissionState::new(12, office.goals(), office.starts(), true);
/// let mut planner = OneStepWithSolver::new(PureNash, Formulation::Team);
/// // The team optimum is an equilibrium of the team game: same choice as the default.
/// assert_eq!(planner.plan(&office, &state)?, OneStepNash::default().plan(&office, &state)?);
/// # Ok::<(), sweep_planner::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct OneStepWithSolver<S, C = PaperCost> {
    /// The solver.
    pub solver: S,
    /// The cost model.
    pub cost: C,
    /// Which game.
    pub formulation: Formulation,
    /// Bounds handed to the solver.
    pub limits: Limits,
}

impl<S> OneStepWithSolver<S, PaperCost> {
    /// `solver` on the given formulation with the default cost.
    #[must_use]
    pub fn new(solver: S, formulation: Formulation) -> Self {
        Self {
            solver,
            cost: PaperCost::default(),
            formulation,
            limits: Limits::default().with_max_profiles(1 << 22),
        }
    }
}

impl<S, C> Planner for OneStepWithSolver<S, C>
where
    S: Solver<TeamGame> + Solver<sweep_game::SharedRewardGame>,
    C: CostModel,
{
    type Error = Error;

    /// "one-step Nash (team, a sweep-game solver)" or "(individual, …)"; the solver's
    /// own name is `Solver::name` of [`OneStepWithSolver::solver`].
    fn name(&self) -> &'static str {
        match self.formulation {
            Formulation::Team => "one-step Nash (team, a sweep-game solver)",
            Formulation::Individual => "one-step Nash (individual, a sweep-game solver)",
        }
    }

    fn plan(&mut self, world: &dyn Topology, state: &MissionState) -> Result<Vec<Operator>, Error> {
        let model = StepModel::build(world, state, &self.cost)?;
        let equilibria = match self.formulation {
            Formulation::Team => {
                let space =
                    ProfileSpace::with_limit(&model.action_counts(), self.limits.max_profiles)?;
                let game = TeamGame::from_fn(space, |p| model.team_cost(p))?;
                <S as Solver<TeamGame>>::solve(&self.solver, &game, &self.limits)?.pure()
            }
            Formulation::Individual => {
                let robots: Vec<usize> = (0..model.robots()).collect();
                let game = model.shared_reward_game(&robots)?;
                <S as Solver<sweep_game::SharedRewardGame>>::solve(
                    &self.solver,
                    &game,
                    &self.limits,
                )?
                .pure()
            }
        };
        let mut best: Option<(f64, Vec<usize>)> = None;
        for p in equilibria {
            let c = model.team_cost(&p);
            if best.as_ref().is_none_or(|(b, _)| c < *b) {
                best = Some((c, p));
            }
        }
        // A solver that finds no pure equilibrium (a mixed-only method, a limit hit):
        // fall back to the exact team optimum rather than stall.
        let profile = match best {
            Some((_, p)) => p,
            None => model.team_optimum()?,
        };
        Ok(model.operators(&profile))
    }
}
