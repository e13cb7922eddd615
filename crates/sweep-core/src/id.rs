//! Typed ids of the objects of a world.
//!
//! Ids are dense indices given by the world that owns the objects (sector `k` is the
//! `k`-th sector of that world), so implementations can store attributes in plain
//! vectors. Objects also have names ("S1", "D3,4") for files and tables.

use core::fmt;
use core::marker::PhantomData;
use serde::{Deserialize, Serialize};

macro_rules! typed_id {
    ($(#[$doc:meta])* $name:ident, $prefix:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
        #[serde(transparent)]
        pub struct $name(pub u32);

        impl $name {
            /// The id as an index into the owning world's storage.
            #[must_use]
            pub const fn index(self) -> usize {
                self.0 as usize
            }
        }

        impl From<u32> for $name {
            fn from(index: u32) -> Self {
                Self(index)
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, concat!($prefix, "#{}"), self.0)
            }
        }
    };
}

typed_id!(
    /// The id of a sector: a room, a corridor or a part of a corridor.
    SectorId,
    "sector"
);
typed_id!(
    /// The id of a door-object: a passage between two sectors.
    DoorId,
    "door"
);
typed_id!(
    /// The id of a piece of furniture (unknown to the planner).
    FurnitureId,
    "furniture"
);

/// A node of the topological graph: a sector or a door.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeId {
    /// A sector node.
    Sector(SectorId),
    /// A door node.
    Door(DoorId),
}

impl NodeId {
    /// The sector, if this node is one.
    #[must_use]
    pub const fn sector(self) -> Option<SectorId> {
        match self {
            Self::Sector(s) => Some(s),
            Self::Door(_) => None,
        }
    }

    /// The door, if this node is one.
    #[must_use]
    pub const fn door(self) -> Option<DoorId> {
        match self {
            Self::Door(d) => Some(d),
            Self::Sector(_) => None,
        }
    }

    /// Whether this node is a sector.
    #[must_use]
    pub const fn is_sector(self) -> bool {
        matches!(self, Self::Sector(_))
    }

    /// Whether this node is a door.
    #[must_use]
    pub const fn is_door(self) -> bool {
        matches!(self, Self::Door(_))
    }

    /// A dense index over all nodes of a world with `sector_count` sectors: sectors first,
    /// then doors.
    #[must_use]
    pub const fn dense_index(self, sector_count: usize) -> usize {
        match self {
            Self::Sector(s) => s.index(),
            Self::Door(d) => sector_count + d.index(),
        }
    }

    /// The inverse of [`NodeId::dense_index`].
    #[must_use]
    pub const fn from_dense_index(index: usize, sector_count: usize) -> Self {
        if index < sector_count {
            Self::Sector(SectorId(index as u32))
        } else {
            Self::Door(DoorId((index - sector_count) as u32))
        }
    }
}

impl From<SectorId> for NodeId {
    fn from(s: SectorId) -> Self {
        Self::Sector(s)
    }
}

impl From<DoorId> for NodeId {
    fn from(d: DoorId) -> Self {
        Self::Door(d)
    }
}

impl fmt::Display for NodeId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Sector(s) => s.fmt(f),
            Self::Door(d) => d.fmt(f),
        }
    }
}

/// The ids `0..count` of one kind, as an iterator (what [`crate::Topology::sector_ids`]
/// returns).
///
/// # Examples
///
/// ```
/// use sweep_core::{IdRange, SectorId};
/// let ids: Vec<SectorId> = IdRange::new(3).collect();
/// assert_eq!(ids, vec![SectorId(0), SectorId(1), SectorId(2)]);
/// ```
#[derive(Debug, Clone)]
pub struct IdRange<T> {
    next: u32,
    end: u32,
    kind: PhantomData<T>,
}

impl<T> IdRange<T> {
    /// The ids `0..count` (saturating at `u32::MAX`).
    #[must_use]
    pub fn new(count: usize) -> Self {
        Self {
            next: 0,
            end: u32::try_from(count).unwrap_or(u32::MAX),
            kind: PhantomData,
        }
    }
}

impl<T: From<u32>> Iterator for IdRange<T> {
    type Item = T;

    fn next(&mut self) -> Option<T> {
        (self.next < self.end).then(|| {
            self.next += 1;
            T::from(self.next - 1)
        })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = (self.end - self.next) as usize;
        (n, Some(n))
    }
}

impl<T: From<u32>> ExactSizeIterator for IdRange<T> {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_index_round_trip() {
        for i in 0..10 {
            let n = NodeId::from_dense_index(i, 4);
            assert_eq!(n.dense_index(4), i);
            assert_eq!(n.is_sector(), i < 4);
        }
    }

    #[test]
    fn ids_serialize_as_numbers() {
        assert_eq!(serde_json::to_string(&SectorId(7)).unwrap(), "7");
        let n: NodeId = serde_json::from_str(r#"{"door":3}"#).unwrap();
        assert_eq!(n, NodeId::Door(DoorId(3)));
    }
}
