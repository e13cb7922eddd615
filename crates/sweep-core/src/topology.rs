//! The topological view of a world: the weighted graph M = (V, W) of the paper (eq. 1),
//! whose nodes are sectors and doors.

use crate::id::{DoorId, IdRange, NodeId, SectorId};
use crate::math::{Point2, Real};
use crate::shape::{Circle, Rect};
use serde::{Deserialize, Serialize};

/// What the topological layer knows of a sector.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SectorAttributes {
    /// The sector's rectangle (in meters).
    pub rect: Rect,
    /// The sector's centre point (the paper's (x^p, y^p)); inside `rect`.
    pub centre: Point2,
    /// The cluttering coefficient c ≥ 0: how much stands in the sector.
    pub cluttering: Real,
}

/// What is known at run time of whether a door is open.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DoorState {
    /// Not observed: the door is open with its probability o.
    #[default]
    Unknown,
    /// Seen open: treated as o = 1.
    Open,
    /// Seen closed: treated as o = 0, its edges are unusable and it blocks passage.
    Closed,
}

/// What the topological layer knows of a door-object.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DoorAttributes {
    /// The door's circle (in meters), centred on the wall between its sectors.
    pub circle: Circle,
    /// The prior probability o ∈ [0, 1] that the door is open.
    pub open_probability: Real,
    /// What has been observed of the door.
    pub state: DoorState,
    /// The two sectors the door joins.
    pub sectors: [SectorId; 2],
}

impl DoorAttributes {
    /// The probability of being open given the observed state: o when unknown, 1 when
    /// seen open, 0 when seen closed.
    #[must_use]
    pub fn effective_open_probability(&self) -> Real {
        match self.state {
            DoorState::Unknown => self.open_probability,
            DoorState::Open => 1.0,
            DoorState::Closed => 0.0,
        }
    }

    /// The sector on the other side of the door from `sector`, if `sector` is one of its
    /// two.
    #[must_use]
    pub fn other_side(&self, sector: SectorId) -> Option<SectorId> {
        match self.sectors {
            [a, b] if a == sector => Some(b),
            [a, b] if b == sector => Some(a),
            _ => None,
        }
    }
}

/// A usable edge of the graph as seen from one end: the node at the other end and the
/// cost of moving there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Neighbour {
    /// The node at the other end.
    pub node: NodeId,
    /// The edge weight w (finite, ≥ 0).
    pub weight: Real,
}

/// A read-only view of the topological layer: objects, their attributes, the weighted
/// neighbourhood relation, and shortest paths.
///
/// Sector ids are `0..sector_count()` and door ids `0..door_count()`. Only *usable*
/// edges are reported (finite weight): an edge at a door whose effective open
/// probability is 0 is absent, as the paper's precondition `w ≠ ∞` asks.
///
/// Required methods are few; the rest have defaults.
pub trait Topology {
    /// The number of sectors.
    fn sector_count(&self) -> usize;

    /// The number of doors.
    fn door_count(&self) -> usize;

    /// The name of an object (e.g. "S4", "D3,6"), `None` for an unknown id.
    fn name(&self, node: NodeId) -> Option<&str>;

    /// The attributes of a sector, `None` for an unknown id.
    fn sector(&self, id: SectorId) -> Option<SectorAttributes>;

    /// The attributes of a door, `None` for an unknown id.
    fn door(&self, id: DoorId) -> Option<DoorAttributes>;

    /// The usable edges at `node`, each once; empty for an unknown id.
    fn neighbours(&self, node: NodeId) -> &[Neighbour];

    /// The minimal path cost `p_min(from, to)` (eq. 9 of the paper); `None` when either
    /// id is unknown or no usable path joins them. `p_min(n, n) = 0`.
    fn shortest_path_cost(&self, from: NodeId, to: NodeId) -> Option<Real>;

    /// The nodes of one minimal path from `from` to `to`, both included; `None` as for
    /// [`Topology::shortest_path_cost`].
    fn shortest_path(&self, from: NodeId, to: NodeId) -> Option<Vec<NodeId>>;

    /// The number of nodes (sectors and doors).
    fn node_count(&self) -> usize {
        self.sector_count() + self.door_count()
    }

    /// Whether `node` is an object of this world.
    fn contains(&self, node: NodeId) -> bool {
        match node {
            NodeId::Sector(s) => s.index() < self.sector_count(),
            NodeId::Door(d) => d.index() < self.door_count(),
        }
    }

    /// All sector ids.
    fn sector_ids(&self) -> IdRange<SectorId> {
        IdRange::new(self.sector_count())
    }

    /// All door ids.
    fn door_ids(&self) -> IdRange<DoorId> {
        IdRange::new(self.door_count())
    }

    /// The weight of the usable edge between `a` and `b`, `None` if there is none.
    fn edge_weight(&self, a: NodeId, b: NodeId) -> Option<Real> {
        self.neighbours(a)
            .iter()
            .find(|n| n.node == b)
            .map(|n| n.weight)
    }

    /// The id of the object called `name`, if any. The default scans all objects.
    fn find(&self, name: &str) -> Option<NodeId> {
        self.sector_ids()
            .map(NodeId::Sector)
            .chain(self.door_ids().map(NodeId::Door))
            .find(|&n| self.name(n) == Some(name))
    }

    /// The sector that holds `p` (world frame), if any. The default returns the first
    /// sector whose rectangle contains `p`; a world whose sectors are not rectangles (a
    /// segmented map) or that has a spatial index overrides it.
    fn sector_at(&self, p: Point2) -> Option<SectorId> {
        self.sector_ids()
            .find(|&s| self.sector(s).is_some_and(|a| a.rect.contains(&p)))
    }

    /// The goal sectors of a mission (`M_G`); empty means every sector. The default is
    /// empty.
    fn goals(&self) -> &[SectorId] {
        &[]
    }

    /// The cells of a sector's floor when it is not its whole rectangle (a room of a
    /// segmented map), `None` when it is (the default) or for an unknown sector.
    /// `Clean(S)` covers these cells only, with the rest of the rectangle behind a
    /// virtual wall.
    fn sector_cells(&self, id: SectorId) -> Option<crate::mask::CellMask> {
        let _ = id;
        None
    }

    /// The minimal path costs from `from` to every node, lent from the world's own
    /// cache: entry [`NodeId::dense_index`] (sectors first, then doors) is
    /// [`Topology::shortest_path_cost`]`(from, node)`, bit for bit, with infinity where
    /// no usable path leads. `None` when the world keeps no such row (the default) or
    /// `from` is unknown; callers then ask [`Topology::shortest_path_cost`] per node.
    ///
    /// A caller that reads many costs from one source (a planner's travel times to a
    /// goal from every robot) reads the slice instead of copying the costs into a
    /// table of its own.
    fn shortest_path_row(&self, from: NodeId) -> Option<&[Real]> {
        let _ = from;
        None
    }
}

macro_rules! forward_topology {
    ($($ty:ty),*) => {$(
        impl<T: Topology + ?Sized> Topology for $ty {
            fn sector_count(&self) -> usize { (**self).sector_count() }
            fn door_count(&self) -> usize { (**self).door_count() }
            fn name(&self, node: NodeId) -> Option<&str> { (**self).name(node) }
            fn sector(&self, id: SectorId) -> Option<SectorAttributes> { (**self).sector(id) }
            fn door(&self, id: DoorId) -> Option<DoorAttributes> { (**self).door(id) }
            fn neighbours(&self, node: NodeId) -> &[Neighbour] { (**self).neighbours(node) }
            fn shortest_path_cost(&self, from: NodeId, to: NodeId) -> Option<Real> {
                (**self).shortest_path_cost(from, to)
            }
            fn shortest_path(&self, from: NodeId, to: NodeId) -> Option<Vec<NodeId>> {
                (**self).shortest_path(from, to)
            }
            fn edge_weight(&self, a: NodeId, b: NodeId) -> Option<Real> { (**self).edge_weight(a, b) }
            fn find(&self, name: &str) -> Option<NodeId> { (**self).find(name) }
            fn sector_at(&self, p: Point2) -> Option<SectorId> { (**self).sector_at(p) }
            fn goals(&self) -> &[SectorId] { (**self).goals() }
            fn sector_cells(&self, id: SectorId) -> Option<crate::mask::CellMask> {
                (**self).sector_cells(id)
            }
            fn shortest_path_row(&self, from: NodeId) -> Option<&[Real]> {
                (**self).shortest_path_row(from)
            }
        }
    )*};
}

forward_topology!(&T, &mut T, Box<T>, std::sync::Arc<T>, std::rc::Rc<T>);
