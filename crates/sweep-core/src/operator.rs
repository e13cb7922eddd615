//! The five operators of the paper (§2, §3.2): the elementary tasks the planner gives a
//! robot and the behaviour-based executor carries out.

use crate::id::{DoorId, NodeId, SectorId};
use crate::topology::Topology;
use core::fmt;
use serde::{Deserialize, Serialize};

/// An elementary navigational task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Operator {
    /// Move into the area of door-object `D` (from a sector with an edge to `D`).
    FindDoor(DoorId),
    /// Go through door-object `D` (the robot is in it) into sector `S`.
    TraverseDoor(DoorId, SectorId),
    /// Move from sector `S1` to the joined sector `S2` (parts of one corridor).
    GoTo(SectorId, SectorId),
    /// Stop and stay.
    Wait,
    /// Clean sector `S` (the robot is in it).
    Clean(SectorId),
}

/// The kind of an operator, without its arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum OperatorKind {
    /// [`Operator::FindDoor`].
    FindDoor,
    /// [`Operator::TraverseDoor`].
    TraverseDoor,
    /// [`Operator::GoTo`].
    GoTo,
    /// [`Operator::Wait`].
    Wait,
    /// [`Operator::Clean`].
    Clean,
}

impl OperatorKind {
    /// The paper's abbreviation: FD, TD, GT, W, CL.
    #[must_use]
    pub const fn abbreviation(self) -> &'static str {
        match self {
            Self::FindDoor => "FD",
            Self::TraverseDoor => "TD",
            Self::GoTo => "GT",
            Self::Wait => "W",
            Self::Clean => "CL",
        }
    }
}

impl Operator {
    /// The kind of this operator.
    #[must_use]
    pub const fn kind(&self) -> OperatorKind {
        match self {
            Self::FindDoor(_) => OperatorKind::FindDoor,
            Self::TraverseDoor(..) => OperatorKind::TraverseDoor,
            Self::GoTo(..) => OperatorKind::GoTo,
            Self::Wait => OperatorKind::Wait,
            Self::Clean(_) => OperatorKind::Clean,
        }
    }

    /// The node the robot is in after the operator succeeds, starting from `from`
    /// (eq. 5 of the paper): the door for FindDoor, the sector for TraverseDoor and
    /// GoTo, `from` for Wait and Clean.
    #[must_use]
    pub const fn destination(&self, from: NodeId) -> NodeId {
        match *self {
            Self::FindDoor(d) => NodeId::Door(d),
            Self::TraverseDoor(_, s) | Self::GoTo(_, s) => NodeId::Sector(s),
            Self::Wait | Self::Clean(_) => from,
        }
    }

    /// A value that displays the operator in the paper's Table 1 notation, with the
    /// object names of `topology`, e.g. `TD(D3,4,S3)`.
    #[must_use]
    pub fn notation<'a, T: Topology + ?Sized>(&self, topology: &'a T) -> Notation<'a, T> {
        Notation {
            operator: *self,
            topology,
        }
    }
}

/// Displays an operator with object names; see [`Operator::notation`].
#[derive(Debug)]
pub struct Notation<'a, T: ?Sized> {
    operator: Operator,
    topology: &'a T,
}

impl<T: Topology + ?Sized> fmt::Display for Notation<'_, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = |n: NodeId| -> String {
            self.topology
                .name(n)
                .map_or_else(|| n.to_string(), str::to_owned)
        };
        let abbr = self.operator.kind().abbreviation();
        match self.operator {
            Operator::FindDoor(d) => write!(f, "{abbr}({})", name(d.into())),
            Operator::TraverseDoor(d, s) => {
                write!(f, "{abbr}({},{})", name(d.into()), name(s.into()))
            }
            Operator::GoTo(_, s2) => write!(f, "{abbr}({})", name(s2.into())),
            Operator::Wait => write!(f, "{abbr}()"),
            Operator::Clean(s) => write!(f, "{abbr}({})", name(s.into())),
        }
    }
}

impl fmt::Display for Operator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let abbr = self.kind().abbreviation();
        match self {
            Self::FindDoor(d) => write!(f, "{abbr}({d})"),
            Self::TraverseDoor(d, s) => write!(f, "{abbr}({d},{s})"),
            Self::GoTo(s1, s2) => write!(f, "{abbr}({s1},{s2})"),
            Self::Wait => write!(f, "{abbr}()"),
            Self::Clean(s) => write!(f, "{abbr}({s})"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn destinations_follow_equation_five() {
        let here = NodeId::Sector(SectorId(1));
        assert_eq!(
            Operator::FindDoor(DoorId(4)).destination(here),
            NodeId::Door(DoorId(4))
        );
        assert_eq!(
            Operator::TraverseDoor(DoorId(4), SectorId(2)).destination(NodeId::Door(DoorId(4))),
            NodeId::Sector(SectorId(2))
        );
        assert_eq!(Operator::Wait.destination(here), here);
        assert_eq!(Operator::Clean(SectorId(1)).destination(here), here);
    }

    #[test]
    fn plain_display() {
        assert_eq!(Operator::Wait.to_string(), "W()");
        assert_eq!(
            Operator::GoTo(SectorId(0), SectorId(1)).to_string(),
            "GT(sector#0,sector#1)"
        );
    }
}
