//! The executor's parameters.

use crate::error::{Error, check, fraction};
use serde::{Deserialize, Serialize};
use sweep_core::Real;
use sweep_core::sensor::SensorLayout;

/// The executor's parameters; `docs/behaviour.md` explains the defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExecutorParams {
    /// The robot's body radius (in meters).
    pub radius: Real,
    /// The robot's top linear speed (in m/s); set-points are clamped to it.
    pub max_speed: Real,
    /// Largest turning rate a set-point may ask (in rad/s). Default 4.
    pub max_turn_rate: Real,
    /// Which sensors point where, for every behaviour and the door and occupancy watch:
    /// `None` (the default) reads the robot's own layout from each
    /// [`Observation`](super::Observation); a
    /// layout here overrides it.
    pub layout: Option<SensorLayout>,
    /// The speed budgets assume (fraction of the top speed). Default 0.8.
    pub cruise_fraction: Real,
    /// The speed the coverage strategy cleans at (in m/s), when known: a Clean's budget
    /// assumes the slower of it and the cruise speed. `None` (the default): the cruise
    /// speed. A Khepera II cleans at 0.08 m/s with a top wheel speed near 1 m/s: budgets
    /// at 0.8 m/s ran out ten times too early.
    pub cleaning_speed: Option<Real>,
    /// An intermediate waypoint counts as passed within this many radii. Default 2.
    pub waypoint_radii: Real,
    /// Stuck after this long without progress (in seconds). Default 40.
    pub stuck_time: Real,
    /// Progress on a way is getting this many body radii closer to its end than ever
    /// before; on a Clean, moving this many body radii. Default 1.
    pub progress_radii: Real,
    /// Door closed after being held this long at the door (in seconds). Default 3.
    pub door_closed_time: Real,
    /// Held at the door: a front sensor reads this much above ambient (counts), or a bump
    /// ahead. Default 150 (about 50 mm from a white surface).
    pub door_blocked_level: u16,
    /// At the door: the centre is on the near side within radius + this distance (in
    /// meters) of the wall, within the door's radius of its axis, facing it within 45°.
    /// Default 0.15 (beyond the IR sensors' reach).
    pub door_probe: Real,
    /// A Clean ends when the coverage estimate reaches this. Default 0.9.
    pub coverage_target: Real,
    /// A Clean at its coverage target goes on while the covering strategy still has
    /// work it planned (`CoverageStrategy::work_planned`: the lanes' lanes left); its
    /// budget and the strategy's own end still end it. Default `false`.
    pub wait_for_planned_work: bool,
    /// Coverage cells are this many body radii wide. Default 0.5.
    pub coverage_cell_radii: Real,
    /// A sensor this far above ambient (counts) marks the cell just beyond the rim in its
    /// direction as occupied. Default 150 (about 50 mm from a white surface).
    pub occupied_level: u16,
    /// How far beyond the rim the occupied cell is marked (in meters). Default 0.05.
    pub occupied_range: Real,
    /// The reachable-coverage estimate is recomputed this often (in seconds). Default 1.
    pub coverage_period: Real,
    /// Default budget of a way (`FindDoor`, `TraverseDoor`, `GoTo`): this many seconds …
    /// Default 30.
    pub way_budget_base: Real,
    /// … plus this many times the time the way takes at cruise speed. Default 4.
    pub way_budget_factor: Real,
    /// Default budget of a Clean: this many seconds … Default 60.
    pub clean_budget_base: Real,
    /// … plus this many times the time one pass over the region takes at cruise speed
    /// (area / (diameter × speed)). Default 8.
    pub clean_budget_factor: Real,
    /// How long a Wait lasts before it succeeds (in seconds). Default 1.
    pub wait_time: Real,
    /// The cap on a sensor's learnt ambient level (counts). Default 160.
    pub ambient_cap: u16,
}

impl ExecutorParams {
    /// The defaults for a robot of `radius` meters and `max_speed` m/s.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a non-positive or non-finite size or speed.
    pub fn new(radius: Real, max_speed: Real) -> Result<Self, Error> {
        let p = Self {
            radius,
            max_speed,
            max_turn_rate: 4.0,
            layout: None,
            cruise_fraction: 0.8,
            cleaning_speed: None,
            waypoint_radii: 2.0,
            stuck_time: 40.0,
            progress_radii: 1.0,
            door_closed_time: 3.0,
            door_blocked_level: 150,
            door_probe: 0.15,
            coverage_target: 0.9,
            coverage_cell_radii: 0.5,
            occupied_level: 150,
            occupied_range: 0.05,
            coverage_period: 1.0,
            way_budget_base: 30.0,
            way_budget_factor: 4.0,
            clean_budget_base: 60.0,
            clean_budget_factor: 8.0,
            wait_time: 1.0,
            ambient_cap: 160,
            wait_for_planned_work: false,
        };
        p.validate()?;
        Ok(p)
    }

    /// A Khepera II: radius 35 mm, top speed 0.1 m/s (its typical cruise is 0.08).
    #[must_use]
    pub fn khepera_ii() -> Self {
        Self::new(0.035, 0.1).unwrap_or_else(|_| unreachable!("fixed valid numbers"))
    }

    /// The vacuum preset: radius 0.17 m, top speed 0.3 m/s.
    #[must_use]
    pub fn vacuum() -> Self {
        Self::new(0.17, 0.3).unwrap_or_else(|_| unreachable!("fixed valid numbers"))
    }

    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        if let Some(layout) = &self.layout {
            layout.validate()?;
        }
        sweep_core::check_fields!(self;
            positive: radius, max_speed, max_turn_rate, waypoint_radii, stuck_time,
                progress_radii, door_closed_time, coverage_cell_radii, coverage_period;
            non_negative: door_probe, occupied_range, way_budget_base, way_budget_factor,
                clean_budget_base, clean_budget_factor, wait_time;
            fraction: cruise_fraction;
        );
        if let Some(v) = self.cleaning_speed {
            check("cleaning_speed", v, v.is_finite() && v > 0.0, "positive")?;
        }
        Ok(fraction("coverage_target", self.coverage_target)?)
    }

    pub(super) fn cruise(&self) -> Real {
        self.cruise_fraction * self.max_speed
    }

    /// The speed a Clean's budget assumes.
    pub(super) fn clean_speed(&self) -> Real {
        self.cleaning_speed
            .map_or(self.cruise(), |v| v.min(self.cruise()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clean_budget_assumes_the_slower_of_cleaning_and_cruise_speed() {
        // a Khepera-like top wheel speed of 1 m/s that cleans at 0.08 m/s
        let mut p = ExecutorParams::new(0.035, 1.0).unwrap();
        assert!((p.clean_speed() - 0.8).abs() < 1e-12);
        p.cleaning_speed = Some(0.08);
        assert!((p.clean_speed() - 0.08).abs() < 1e-12);
        // a vacuum that cleans at 0.25 m/s and cruises at 0.24 keeps the cruise speed
        let mut v = ExecutorParams::vacuum();
        v.cleaning_speed = Some(0.25);
        assert!((v.clean_speed() - 0.24).abs() < 1e-12);
        v.cleaning_speed = Some(-1.0);
        assert!(v.validate().is_err());
    }
}
