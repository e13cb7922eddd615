//! What a planner sees of a mission, the trait every planner implements, and the one
//! change to a world a mission makes at run time (learning that a door is open or
//! closed).

use crate::id::{DoorId, NodeId, SectorId};
use crate::math::Real;
use crate::operator::Operator;
use crate::topology::{DoorState, Topology};
use serde::{Deserialize, Serialize};

/// Where one robot of the team is, on the topological level.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct RobotNode {
    /// The sector or door the robot is in (the paper's `x_i`).
    pub node: NodeId,
    /// For a robot at a door: the sector it came from, so that it can step back when the
    /// door turns out closed. `None` in a sector.
    pub came_from: Option<SectorId>,
    /// Whether the robot still works; a broken robot is given [`Operator::Wait`] and
    /// counts for nothing.
    pub active: bool,
}

impl RobotNode {
    /// A working robot in `sector`.
    #[must_use]
    pub const fn in_sector(sector: SectorId) -> Self {
        Self {
            node: NodeId::Sector(sector),
            came_from: None,
            active: true,
        }
    }
}

/// The state of a cleaning mission: the team X, the goal set `M_G` and the cleaned set
/// `M_V` (paper §3.2).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct MissionState {
    /// One entry per robot.
    pub robots: Vec<RobotNode>,
    /// Whether each sector (indexed by [`SectorId`]) is a goal (in `M_G`).
    pub goal: Vec<bool>,
    /// Whether each sector has been cleaned (is in `M_V`).
    pub cleaned: Vec<bool>,
}

impl MissionState {
    /// A mission over `sector_count` sectors with `goals` to clean and robots starting
    /// in `starts`. With `starts_cleaned` the start sectors count as cleaned, as in the
    /// paper (`M_V = X_init`).
    #[must_use]
    pub fn new(
        sector_count: usize,
        goals: &[SectorId],
        starts: &[SectorId],
        starts_cleaned: bool,
    ) -> Self {
        let mut goal = vec![false; sector_count];
        for g in goals {
            if let Some(slot) = goal.get_mut(g.index()) {
                *slot = true;
            }
        }
        let mut cleaned = vec![false; sector_count];
        if starts_cleaned {
            for s in starts {
                if let Some(slot) = cleaned.get_mut(s.index()) {
                    *slot = true;
                }
            }
        }
        Self {
            robots: starts.iter().map(|&s| RobotNode::in_sector(s)).collect(),
            goal,
            cleaned,
        }
    }

    /// Whether `sector` is a goal not yet cleaned (in `M_G \ M_V`).
    #[must_use]
    pub fn is_uncleaned_goal(&self, sector: SectorId) -> bool {
        let i = sector.index();
        self.goal.get(i).copied().unwrap_or(false) && !self.cleaned.get(i).copied().unwrap_or(true)
    }

    /// The goals not yet cleaned.
    pub fn uncleaned_goals(&self) -> impl Iterator<Item = SectorId> + '_ {
        (0..self.goal.len())
            .map(|i| SectorId(i as u32))
            .filter(|&s| self.is_uncleaned_goal(s))
    }

    /// Whether every goal is cleaned (`M_V ⊇ M_G`).
    #[must_use]
    pub fn is_complete(&self) -> bool {
        self.uncleaned_goals().next().is_none()
    }
}

/// What a busy robot is doing when a plan is asked for: the operator it carries out,
/// where it started it, and for how long it has been at it. A mission that replans while
/// some robots are still busy tells a planner so through [`Planner::plan_committed`]; a
/// planner that weighs time (sweep-planner's time-aware planner) estimates from it how
/// long the robot stays committed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Commitment {
    /// The operator under way.
    pub operator: Operator,
    /// The node the robot started it from.
    pub from: NodeId,
    /// How long it has been under way (in seconds, ≥ 0).
    pub elapsed_s: Real,
}

impl Commitment {
    /// A robot carrying out `operator`, begun at `from`, `elapsed_s` seconds ago.
    #[must_use]
    pub const fn new(operator: Operator, from: NodeId, elapsed_s: Real) -> Self {
        Self {
            operator,
            from,
            elapsed_s,
        }
    }
}

/// A planner: given the world's topology and the mission state, one operator per robot.
///
/// Implementations must be deterministic: the same inputs give the same plan.
pub trait Planner {
    /// What can go wrong.
    type Error: std::error::Error + Send + Sync + 'static;

    /// A short name for tables ("one-step Nash", "greedy", …).
    fn name(&self) -> &str;

    /// One operator per robot of `state.robots`, each admissible where the robot is.
    ///
    /// # Errors
    ///
    /// Planner-specific: an instance too large for the method, an inconsistent state.
    fn plan(
        &mut self,
        world: &dyn Topology,
        state: &MissionState,
    ) -> Result<Vec<Operator>, Self::Error>;

    /// As [`Planner::plan`], told what the busy robots are doing: `commitments[i]` is
    /// robot i's operator under way (`None` for a robot to plan, a broken one, or when
    /// nothing is known). A busy robot appears in `state` as inactive, at its operator's
    /// destination, with a sector it is cleaning counted as cleaned. The default ignores
    /// the commitments and calls [`Planner::plan`].
    ///
    /// # Errors
    ///
    /// As [`Planner::plan`].
    fn plan_committed(
        &mut self,
        world: &dyn Topology,
        state: &MissionState,
        commitments: &[Option<Commitment>],
    ) -> Result<Vec<Operator>, Self::Error> {
        let _ = commitments;
        self.plan(world, state)
    }
}

/// A boxed or borrowed planner plans as the planner does.
macro_rules! forward_planner {
    ($($ty:ty),*) => {$(
        impl<P: Planner + ?Sized> Planner for $ty {
            type Error = P::Error;

            fn name(&self) -> &str {
                (**self).name()
            }

            fn plan(
                &mut self,
                world: &dyn Topology,
                state: &MissionState,
            ) -> Result<Vec<Operator>, Self::Error> {
                (**self).plan(world, state)
            }

            fn plan_committed(
                &mut self,
                world: &dyn Topology,
                state: &MissionState,
                commitments: &[Option<Commitment>],
            ) -> Result<Vec<Operator>, Self::Error> {
                (**self).plan_committed(world, state, commitments)
            }
        }
    )*};
}

forward_planner!(Box<P>, &mut P);

/// A topology whose doors can be observed at run time: when a robot finds a door open
/// or closed, the world records it, and weights and shortest paths follow.
pub trait DoorObservation: Topology {
    /// Records what is known of `door`. Returns `false` (and changes nothing) for an
    /// unknown door.
    fn observe_door(&mut self, door: DoorId, state: DoorState) -> bool;

    /// Records whether the sector–sector edge between `a` and `b` (the way a `GoTo`
    /// drives, where no door stands) can be driven: `false` takes the edge out of the
    /// graph, `true` puts it back. Returns whether the world keeps such observations
    /// and knows the edge; the default keeps none and returns `false` (a mission then
    /// takes out a robot that keeps failing a `GoTo`, having nothing to plan around).
    fn observe_link(&mut self, a: SectorId, b: SectorId, usable: bool) -> bool {
        let _ = (a, b, usable);
        false
    }
}

impl<T: DoorObservation + ?Sized> DoorObservation for &mut T {
    fn observe_door(&mut self, door: DoorId, state: DoorState) -> bool {
        (**self).observe_door(door, state)
    }

    fn observe_link(&mut self, a: SectorId, b: SectorId, usable: bool) -> bool {
        (**self).observe_link(a, b, usable)
    }
}

impl<T: DoorObservation + ?Sized> DoorObservation for Box<T> {
    fn observe_door(&mut self, door: DoorId, state: DoorState) -> bool {
        (**self).observe_door(door, state)
    }

    fn observe_link(&mut self, a: SectorId, b: SectorId, usable: bool) -> bool {
        (**self).observe_link(a, b, usable)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_start_counts_start_sectors_as_cleaned() {
        let s = MissionState::new(
            4,
            &[SectorId(0), SectorId(1), SectorId(3)],
            &[SectorId(1)],
            true,
        );
        let left: Vec<SectorId> = s.uncleaned_goals().collect();
        assert_eq!(left, vec![SectorId(0), SectorId(3)]);
        assert!(!s.is_complete());
        assert!(!s.is_uncleaned_goal(SectorId(2)));
        assert!(!s.is_uncleaned_goal(SectorId(9)));
        let empty = MissionState::new(4, &[SectorId(1)], &[SectorId(1)], false);
        assert!(empty.is_uncleaned_goal(SectorId(1)));
    }
}
