//! Expected times (in seconds) of the step game: how long a robot needs to clean a
//! sector and to travel along the graph, for the time-aware planner
//! ([`crate::TimeAware`]) and the min-makespan baseline ([`crate::min_makespan`]).

use crate::error::{Error, finite_non_negative, finite_positive};
use serde::{Deserialize, Serialize};
use sweep_core::{Commitment, NodeId, Operator, Real, SectorId, Topology};

/// The robot's rates that turn the topology into expected times, and the weights of the
/// time-aware step cost.
///
/// A sector's cleaning time is its free area (the cells of its floor when the world
/// gives them, else its rectangle), inflated by its cluttering coefficient c, divided by
/// the sweep rate: area × (1 + c) ÷ (cleaning width × cleaning speed). A move's time is
/// the edge weight (the world's expected path length: distance × (1 + c) ÷ o) divided by
/// the travel speed. The defaults are the vacuum preset's: a 0.34 m wide sweep at
/// 0.25 m/s, travelling at 0.25 m/s.
///
/// # Examples
///
/// ```
/// use sweep_core::{SectorId, Topology};
/// use sweep_planner::TimeCost;
/// use sweep_world::World;
///
/// let office = World::paper_office();
/// let cost = TimeCost::default();
/// // S1 is 3.75 m × 4 m = 15 m²; 0.34 m × 0.25 m/s sweeps 0.085 m²/s.
/// let c = office.sector(SectorId(0)).unwrap().cluttering;
/// let t = cost.clean_time(&office, SectorId(0)).unwrap();
/// assert!((t - 15.0 * (1.0 + c) / 0.085).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TimeCost {
    /// The width swept by the robot (in meters; the vacuum's diameter, 0.34).
    pub sweep_width: Real,
    /// The speed while cleaning (in m/s; 0.25).
    pub sweep_speed: Real,
    /// The speed while travelling between sectors (in m/s; 0.25).
    pub travel_speed: Real,
    /// How many times the ideal sweep time a `Clean` takes (≥ 1 in practice): 1 for
    /// systematic coverage (the default); the paper's random walk takes about 4.4 in the
    /// office (docs/experiments.md).
    pub clean_factor: Real,
    /// η ≥ 0: the weight of the sum of the robots' finishing times beside the makespan
    /// estimate, which breaks ties the makespan leaves (a robot off the critical path
    /// still moves toward work rather than waiting). Default 0.05.
    pub balance: Real,
    /// τ ≥ 0: the idle time charged for a Wait (in seconds). `None` picks, each step,
    /// half the travel time of the world's quickest edge, so a move that gets nowhere
    /// costs more than waiting and waiting costs more than stepping toward work.
    pub idle: Option<Real>,
}

impl Default for TimeCost {
    fn default() -> Self {
        Self {
            sweep_width: 0.34,
            sweep_speed: 0.25,
            travel_speed: 0.25,
            clean_factor: 1.0,
            balance: 0.05,
            idle: None,
        }
    }
}

impl TimeCost {
    /// The time cost of a robot sweeping `sweep_width` (in meters) at `sweep_speed` and
    /// travelling at `travel_speed` (in m/s), with the default weights.
    ///
    /// # Errors
    ///
    /// As [`TimeCost::validate`].
    pub fn new(sweep_width: Real, sweep_speed: Real, travel_speed: Real) -> Result<Self, Error> {
        let cost = Self {
            sweep_width,
            sweep_speed,
            travel_speed,
            ..Self::default()
        };
        cost.validate()?;
        Ok(cost)
    }

    /// Checks the rates are finite and > 0 and the weights finite and ≥ 0.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the value.
    pub fn validate(&self) -> Result<(), Error> {
        finite_positive("sweep_width", self.sweep_width)?;
        finite_positive("sweep_speed", self.sweep_speed)?;
        finite_positive("travel_speed", self.travel_speed)?;
        finite_positive("clean_factor", self.clean_factor)?;
        finite_non_negative("balance", self.balance)?;
        if let Some(idle) = self.idle {
            finite_non_negative("idle", idle)?;
        }
        Ok(())
    }

    /// The sweep rate: cleaning width × cleaning speed (in m²/s).
    #[must_use]
    pub fn sweep_rate(&self) -> Real {
        self.sweep_width * self.sweep_speed
    }

    /// The floor area of `sector` (in m²): its cells when the world gives them, else
    /// its rectangle; `None` for an unknown sector.
    #[must_use]
    pub fn free_area(world: &(impl Topology + ?Sized), sector: SectorId) -> Option<Real> {
        let attributes = world.sector(sector)?;
        Some(
            world
                .sector_cells(sector)
                .map_or_else(|| attributes.rect.area(), |cells| cells.area()),
        )
    }

    /// The expected time to clean `sector` (in seconds): free area × (1 + c) ÷ sweep
    /// rate × [`TimeCost::clean_factor`]; `None` for an unknown sector.
    #[must_use]
    pub fn clean_time(&self, world: &(impl Topology + ?Sized), sector: SectorId) -> Option<Real> {
        let c = world.sector(sector)?.cluttering.max(0.0);
        Some(Self::free_area(world, sector)? * (1.0 + c) / self.sweep_rate() * self.clean_factor)
    }

    /// The time to travel a path of cost `path` (the world's weights, in meters):
    /// `path` ÷ travel speed (in seconds).
    #[must_use]
    pub fn travel_time(&self, path: Real) -> Real {
        path / self.travel_speed
    }

    /// The expected duration of `operator` begun at `from` (in seconds): the cleaning
    /// time for `Clean`, the travel time of the edge for a move (0 over an edge that is
    /// no longer usable), 0 for `Wait`.
    #[must_use]
    pub fn operator_time(
        &self,
        world: &(impl Topology + ?Sized),
        operator: Operator,
        from: NodeId,
    ) -> Real {
        match operator {
            Operator::Wait => 0.0,
            Operator::Clean(s) => self.clean_time(world, s).unwrap_or(0.0),
            _ => world
                .edge_weight(from, operator.destination(from))
                .map_or(0.0, |w| self.travel_time(w)),
        }
    }

    /// How long a busy robot is still expected to be committed (in seconds): the
    /// operator's expected duration less the time it has run, at least 0.
    #[must_use]
    pub fn remaining(&self, world: &(impl Topology + ?Sized), commitment: &Commitment) -> Real {
        let total = self.operator_time(world, commitment.operator, commitment.from);
        (total - commitment.elapsed_s.max(0.0)).max(0.0)
    }

    /// The idle time τ charged for a Wait in a world whose lightest positive edge weighs
    /// `lightest_edge` (see [`TimeCost::idle`]).
    #[must_use]
    pub fn idle_time(&self, lightest_edge: Real) -> Real {
        self.idle.unwrap_or_else(|| {
            if lightest_edge.is_finite() && lightest_edge > 0.0 {
                0.5 * self.travel_time(lightest_edge)
            } else {
                1e-6
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_rates_are_named() {
        let e = TimeCost::new(0.34, 0.0, 0.25).unwrap_err();
        assert!(matches!(
            e,
            Error::InvalidParameter {
                name: "sweep_speed",
                ..
            }
        ));
        let cost = TimeCost {
            idle: Some(Real::NAN),
            ..TimeCost::default()
        };
        assert!(matches!(
            cost.validate(),
            Err(Error::InvalidParameter { name: "idle", .. })
        ));
        assert!(TimeCost::new(0.34, 0.25, 0.3).is_ok());
    }

    #[test]
    fn idle_time_is_half_the_quickest_edge() {
        let cost = TimeCost::default();
        assert!((cost.idle_time(1.0) - 2.0).abs() < 1e-12);
        assert!(cost.idle_time(Real::INFINITY) > 0.0);
    }
}
