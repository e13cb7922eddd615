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

/// Implements [`Topology`] for a type by handing queries to the topology an expression
/// reaches from it: for pointers (`&T`, `Box<T>`, …), and for world types that hold a
/// [`TopologicalLayer`](crate::TopologicalLayer) and add what only they know. Write the
/// impl's generics in brackets, the type, and a closure from `&self` to the inner
/// topology.
///
/// Alone, every method is handed on, the provided ones too. Followed by `;` and a block
/// of methods, the graph's methods (counts, names, attributes, neighbours, shortest
/// paths and their rows, `edge_weight`, `find`) are handed on and the block gives the
/// rest (`sector_at`, `goals`, `sector_cells`), which otherwise keep the trait's
/// defaults.
///
/// # Examples
///
/// ```
/// use sweep_core::{Point2, SectorId, Topology};
///
/// /// A world whose graph is another's, with one goal of its own.
/// struct OneGoal<T> { inner: T, goal: [SectorId; 1] }
/// sweep_core::forward_topology!(impl[T: Topology] OneGoal<T> => |w| &w.inner; {
///     fn goals(&self) -> &[SectorId] {
///         &self.goal
///     }
/// });
///
/// # struct Empty;
/// # impl Topology for Empty {
/// #     fn sector_count(&self) -> usize { 0 }
/// #     fn door_count(&self) -> usize { 0 }
/// #     fn name(&self, _: sweep_core::NodeId) -> Option<&str> { None }
/// #     fn sector(&self, _: SectorId) -> Option<sweep_core::SectorAttributes> { None }
/// #     fn door(&self, _: sweep_core::DoorId) -> Option<sweep_core::DoorAttributes> { None }
/// #     fn neighbours(&self, _: sweep_core::NodeId) -> &[sweep_core::Neighbour] { &[] }
/// #     fn shortest_path_cost(&self, _: sweep_core::NodeId, _: sweep_core::NodeId) -> Option<f64> { None }
/// #     fn shortest_path(&self, _: sweep_core::NodeId, _: sweep_core::NodeId) -> Option<Vec<sweep_core::NodeId>> { None }
/// # }
/// let w = OneGoal { inner: Empty, goal: [SectorId(0)] };
/// assert_eq!(w.goals(), &[SectorId(0)]);
/// assert_eq!(w.sector_count(), 0);
/// assert_eq!(w.sector_at(Point2::origin()), None);
/// ```
#[macro_export]
macro_rules! forward_topology {
    (impl[$($generics:tt)*] $ty:ty => |$s:ident| $inner:expr) => {
        $crate::forward_topology!(impl[$($generics)*] $ty => |$s| $inner; {
            fn sector_at(&self, p: $crate::Point2) -> Option<$crate::SectorId> {
                let $s = self;
                $crate::Topology::sector_at($inner, p)
            }
            fn goals(&self) -> &[$crate::SectorId] {
                let $s = self;
                $crate::Topology::goals($inner)
            }
            fn sector_cells(&self, id: $crate::SectorId) -> Option<$crate::CellMask> {
                let $s = self;
                $crate::Topology::sector_cells($inner, id)
            }
        });
    };
    (impl[$($generics:tt)*] $ty:ty => |$s:ident| $inner:expr; { $($rest:tt)* }) => {
        impl<$($generics)*> $crate::Topology for $ty {
            fn sector_count(&self) -> usize {
                let $s = self;
                $crate::Topology::sector_count($inner)
            }
            fn door_count(&self) -> usize {
                let $s = self;
                $crate::Topology::door_count($inner)
            }
            fn name(&self, node: $crate::NodeId) -> Option<&str> {
                let $s = self;
                $crate::Topology::name($inner, node)
            }
            fn sector(&self, id: $crate::SectorId) -> Option<$crate::SectorAttributes> {
                let $s = self;
                $crate::Topology::sector($inner, id)
            }
            fn door(&self, id: $crate::DoorId) -> Option<$crate::DoorAttributes> {
                let $s = self;
                $crate::Topology::door($inner, id)
            }
            fn neighbours(&self, node: $crate::NodeId) -> &[$crate::Neighbour] {
                let $s = self;
                $crate::Topology::neighbours($inner, node)
            }
            fn shortest_path_cost(
                &self,
                from: $crate::NodeId,
                to: $crate::NodeId,
            ) -> Option<$crate::Real> {
                let $s = self;
                $crate::Topology::shortest_path_cost($inner, from, to)
            }
            fn shortest_path(
                &self,
                from: $crate::NodeId,
                to: $crate::NodeId,
            ) -> Option<Vec<$crate::NodeId>> {
                let $s = self;
                $crate::Topology::shortest_path($inner, from, to)
            }
            fn edge_weight(&self, a: $crate::NodeId, b: $crate::NodeId) -> Option<$crate::Real> {
                let $s = self;
                $crate::Topology::edge_weight($inner, a, b)
            }
            fn find(&self, name: &str) -> Option<$crate::NodeId> {
                let $s = self;
                $crate::Topology::find($inner, name)
            }
            fn shortest_path_row(&self, from: $crate::NodeId) -> Option<&[$crate::Real]> {
                let $s = self;
                $crate::Topology::shortest_path_row($inner, from)
            }
            $($rest)*
        }
    };
}

forward_topology!(impl[T: Topology + ?Sized] &T => |s| &**s);
forward_topology!(impl[T: Topology + ?Sized] &mut T => |s| &**s);
forward_topology!(impl[T: Topology + ?Sized] Box<T> => |s| &**s);
forward_topology!(impl[T: Topology + ?Sized] std::sync::Arc<T> => |s| &**s);
forward_topology!(impl[T: Topology + ?Sized] std::rc::Rc<T> => |s| &**s);
