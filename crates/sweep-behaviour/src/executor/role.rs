//! What a behaviour is for: the roles the executor consults behaviours by.

use serde::{Deserialize, Serialize};
use sweep_core::OperatorKind;

/// What a behaviour is for: decides for which operators the executor consults it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Avoid collision / emergency stop: every operator but Wait.
    AvoidCollision,
    /// Escape from a trap: every operator but Wait.
    Escape,
    /// Traverse a door: `TraverseDoor`.
    DoorTraversal,
    /// Go to a point: `FindDoor`, `GoTo`.
    GoToPoint,
    /// Follow a wall: `FindDoor`, `GoTo`.
    WallFollow,
    /// Cover a region: `Clean`.
    Cover,
}

impl Role {
    /// The six roles in our fixed priority order, highest first. The paper has six
    /// behaviours under a fixed-priority arbiter (§2) but names neither them nor their
    /// order; these and their order are ours (`docs/behaviour.md` says why).
    pub const PRIORITY: [Role; 6] = [
        Role::AvoidCollision,
        Role::Escape,
        Role::DoorTraversal,
        Role::GoToPoint,
        Role::WallFollow,
        Role::Cover,
    ];

    /// The role's name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::AvoidCollision => "avoid collision",
            Self::Escape => "escape",
            Self::DoorTraversal => "traverse door",
            Self::GoToPoint => "go to point",
            Self::WallFollow => "follow wall",
            Self::Cover => "cover",
        }
    }

    /// Whether the executor consults a behaviour of this role for an operator of `kind`
    /// (Wait consults none: the robot stops).
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_behaviour::Role;
    /// use sweep_core::OperatorKind;
    /// assert!(Role::DoorTraversal.is_active_for(OperatorKind::TraverseDoor));
    /// assert!(!Role::GoToPoint.is_active_for(OperatorKind::Clean));
    /// assert!(Role::PRIORITY.iter().all(|r| !r.is_active_for(OperatorKind::Wait)));
    /// ```
    #[must_use]
    pub const fn is_active_for(self, kind: OperatorKind) -> bool {
        use OperatorKind as K;
        match self {
            Self::AvoidCollision | Self::Escape => !matches!(kind, K::Wait),
            Self::DoorTraversal => matches!(kind, K::TraverseDoor),
            Self::GoToPoint | Self::WallFollow => matches!(kind, K::FindDoor | K::GoTo),
            Self::Cover => matches!(kind, K::Clean),
        }
    }
}
