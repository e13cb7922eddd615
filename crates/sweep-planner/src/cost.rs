//! The paper's cost of a joint action (eq. 6–10): I = −I_R + I_E + I_D, with
//! configurable weights, behind the [`CostModel`] trait.

use crate::error::{Error, finite_non_negative, finite_positive};
use serde::{Deserialize, Serialize};
use sweep_core::Real;

/// The unweighted terms of one robot's action: what eq. 7, 8 and 10 add up per robot.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ActionTerms {
    /// w(x_i, x_i'): the edge weight moved along (0 for Wait and Clean).
    pub energy: Real,
    /// D_min,i: the path cost from x_i' to the nearest uncleaned goal sector (0 if x_i'
    /// is one, or if no uncleaned goal is reachable).
    pub distance: Real,
    /// Whether the action is Wait.
    pub idle: bool,
}

/// How the terms of the step cost are weighted.
///
/// The paper's own weights are all 1 with no idle penalty ([`CostWeights::paper`]).
/// With them, a move along a shortest path toward the nearest uncleaned sector costs
/// w + (d − w) = d, exactly what Wait costs (0 + d): a one-step planner can stall with
/// every robot waiting. The defaults ([`CostWeights::default`]) rule that out, see
/// `docs/planner.md`: the distance term weighs twice the energy term, so such a move
/// saves w over waiting, and an idle step costs a small ε > 0, so cleaning a sector is
/// strictly better than waiting in it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CostWeights {
    /// R > 0: the reward of reaching an uncleaned goal sector, shared R/k by the k
    /// robots that end there.
    pub reward: Real,
    /// β: the weight of the energy term I_E.
    pub energy: Real,
    /// γ: the weight of the distance term I_D.
    pub distance: Real,
    /// ε ≥ 0: the cost of one idle robot-step (Wait). `None` picks, each step, half of
    /// β × the lightest positive edge weight of the world, which keeps ε below the cost
    /// of any move (so waiting is preferred to a move that gets nowhere).
    pub idle: Option<Real>,
}

impl Default for CostWeights {
    fn default() -> Self {
        Self {
            reward: 10.0,
            energy: 1.0,
            distance: 2.0,
            idle: None,
        }
    }
}

impl CostWeights {
    /// The paper's weights: I = −I_R + I_E + I_D with R = 10 and no idle penalty. Can
    /// stall (see the type's docs); for comparison only.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            reward: 10.0,
            energy: 1.0,
            distance: 1.0,
            idle: Some(0.0),
        }
    }

    /// Checks every weight is finite and non-negative, and R > 0.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the weight.
    pub fn validate(&self) -> Result<(), Error> {
        finite_positive("reward", self.reward)?;
        finite_non_negative("energy", self.energy)?;
        finite_non_negative("distance", self.distance)?;
        if let Some(e) = self.idle {
            finite_non_negative("idle", e)?;
        }
        Ok(())
    }
}

/// Turns an action's terms into the private part of a robot's cost; the shared part is
/// the reward R, split R/k among the k robots that end in the same uncleaned goal sector.
///
/// The step game's team cost is then Σ_i private_i − R × (number of distinct uncleaned
/// goal sectors reached), and robot i's own cost in the individual game is
/// private_i − R/k_i.
pub trait CostModel {
    /// The reward R of one reached uncleaned goal sector.
    fn reward(&self) -> Real;

    /// The private cost of an action with these terms, given the idle penalty ε in force
    /// this step.
    fn private_cost(&self, terms: &ActionTerms, idle_penalty: Real) -> Real;

    /// The idle penalty ε for a world whose lightest positive edge weighs `lightest_edge`.
    fn idle_penalty(&self, lightest_edge: Real) -> Real;
}

/// The paper's cost, weighted by [`CostWeights`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PaperCost {
    /// The weights.
    pub weights: CostWeights,
}

impl PaperCost {
    /// The paper's cost with `weights`.
    ///
    /// # Errors
    ///
    /// As [`CostWeights::validate`].
    pub fn new(weights: CostWeights) -> Result<Self, Error> {
        weights.validate()?;
        Ok(Self { weights })
    }
}

impl CostModel for PaperCost {
    fn reward(&self) -> Real {
        self.weights.reward
    }

    fn private_cost(&self, terms: &ActionTerms, idle_penalty: Real) -> Real {
        let w = &self.weights;
        w.energy * terms.energy
            + w.distance * terms.distance
            + if terms.idle { idle_penalty } else { 0.0 }
    }

    fn idle_penalty(&self, lightest_edge: Real) -> Real {
        self.weights.idle.unwrap_or_else(|| {
            if lightest_edge.is_finite() && lightest_edge > 0.0 {
                0.5 * self.weights.energy.max(Real::MIN_POSITIVE) * lightest_edge
            } else {
                1e-6
            }
        })
    }
}

impl<C: CostModel + ?Sized> CostModel for &C {
    fn reward(&self) -> Real {
        (**self).reward()
    }
    fn private_cost(&self, terms: &ActionTerms, idle_penalty: Real) -> Real {
        (**self).private_cost(terms, idle_penalty)
    }
    fn idle_penalty(&self, lightest_edge: Real) -> Real {
        (**self).idle_penalty(lightest_edge)
    }
}
