//! What happens in a mission: events scheduled from outside ([`MissionEvent`]), how an
//! operator ended ([`Outcome`]), and what one step did ([`StepEvent`]).

use serde::{Deserialize, Serialize};
use sweep_core::{DoorId, FurnitureId, Operator, Real, SectorId};
use sweep_world::FurnitureShape;

/// Something that happens during a mission, at a set time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum MissionEvent {
    /// The door closes (on the floor; the map learns it when a robot finds it so). A door
    /// does not close on a robot: the event waits until no robot is in its circle.
    DoorCloses {
        /// When (in seconds).
        at: Real,
        /// Which door.
        door: DoorId,
    },
    /// A piece of furniture moves to a new outline (on the floor only). It waits, like a
    /// door, until no robot stands where it goes. Only worlds with a furniture mover
    /// (see [`crate::mission::MissionBuilder::furniture_mover`]; sweep-world's `World` has
    /// one by default) take it.
    FurnitureMoves {
        /// When (in seconds).
        at: Real,
        /// Which piece.
        furniture: FurnitureId,
        /// Its new outline.
        to: FurnitureShape,
    },
    /// A robot stops for good; the others take over its work.
    RobotBreaksDown {
        /// When (in seconds).
        at: Real,
        /// Which robot (index into the start poses).
        robot: usize,
    },
}

impl MissionEvent {
    /// When it is due (in seconds).
    #[must_use]
    pub fn at(&self) -> Real {
        match self {
            Self::DoorCloses { at, .. }
            | Self::FurnitureMoves { at, .. }
            | Self::RobotBreaksDown { at, .. } => *at,
        }
    }
}

/// How an operator ended.
///
/// Serialised, and displayed, as the words the reports have always printed
/// ("succeeded", "door closed", "stuck", "timeout", "replanned", "broken down").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Outcome {
    /// It did what it was for.
    Succeeded,
    /// The door was found closed.
    #[serde(rename = "door closed")]
    DoorClosed,
    /// The robot made no progress for too long.
    Stuck,
    /// It ran out of its time budget.
    Timeout,
    /// A `Wait` (or an operator of a robot with nothing to do) ended by a new planning
    /// round.
    Replanned,
    /// The robot broke down (or was stopped) while carrying it out.
    #[serde(rename = "broken down")]
    BrokenDown,
}

impl Outcome {
    /// The outcome in words, as the reports print it ("succeeded", "door closed", …).
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Succeeded => "succeeded",
            Self::DoorClosed => "door closed",
            Self::Stuck => "stuck",
            Self::Timeout => "timeout",
            Self::Replanned => "replanned",
            Self::BrokenDown => "broken down",
        }
    }

    /// Whether the operator failed (door closed, stuck, timeout).
    #[must_use]
    pub const fn is_failure(self) -> bool {
        matches!(self, Self::DoorClosed | Self::Stuck | Self::Timeout)
    }
}

impl core::fmt::Display for Outcome {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl From<sweep_behaviour::Failure> for Outcome {
    fn from(failure: sweep_behaviour::Failure) -> Self {
        match failure {
            sweep_behaviour::Failure::DoorClosed => Self::DoorClosed,
            sweep_behaviour::Failure::Stuck => Self::Stuck,
            sweep_behaviour::Failure::Timeout => Self::Timeout,
        }
    }
}

/// Something one [`crate::mission::Mission::step`] did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum StepEvent {
    /// A scheduled [`MissionEvent`] took effect.
    Applied(MissionEvent),
    /// A planning round gave `robot` an operator.
    OperatorStarted {
        /// The robot.
        robot: usize,
        /// The operator.
        operator: Operator,
        /// The planning round.
        round: usize,
    },
    /// `robot`'s operator ended.
    OperatorEnded {
        /// The robot.
        robot: usize,
        /// The operator.
        operator: Operator,
        /// How.
        outcome: Outcome,
    },
    /// `robot` found `door` closed; the map knows it now.
    DoorFoundClosed {
        /// The robot.
        robot: usize,
        /// The door.
        door: DoorId,
    },
    /// `robot`'s `GoTo`s from `from` to `to` kept failing: the map takes the edge between
    /// the two as not drivable (until the retries of [`crate::mission::MissionConfig::door_retries`]).
    LinkGivenUp {
        /// The robot.
        robot: usize,
        /// The sector the `GoTo`s left from.
        from: SectorId,
        /// The sector they were for.
        to: SectorId,
    },
    /// `robot` is out of the mission: broken down, stopped, or failing too often.
    RobotFailed {
        /// The robot.
        robot: usize,
    },
    /// `sector` counts as cleaned, by `robot`'s Clean. A sector given up on failed
    /// `Clean`s also counts as cleaned (as far as it goes); if it is tried again
    /// ([`MissionConfig::room_retries`](crate::mission::MissionConfig::room_retries)) it
    /// is dirty again without an event, and a second `SectorCleaned` follows when it is
    /// done or given up once more.
    SectorCleaned {
        /// The sector.
        sector: SectorId,
        /// The robot.
        robot: usize,
    },
    /// The mission ended: nothing is left that a working robot can do, or the time limit
    /// was reached.
    Finished {
        /// Whether every goal a working robot can reach was cleaned.
        completed: bool,
    },
}
