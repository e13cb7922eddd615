//! The world: both layers of the workspace model, built from a validated [`WorldSpec`].
//!
//! [`World`] and its accessors are here; its [`Sector`]s, [`Door`]s and [`Furniture`]
//! are in `elements`, the conversion from and to a [`WorldSpec`] in `conversion`, the
//! changes to doors, furniture and weights in `dynamics`, and the [`Topology`]
//! implementation in `topology`.
//!
//! [`WorldSpec`]: crate::WorldSpec
//! [`Topology`]: sweep_core::Topology

mod conversion;
mod dynamics;
mod elements;
mod topology;

pub use elements::{Door, Furniture, FurnitureShape, Sector};

use crate::geometry::GeometricLayer;
use crate::sector_grid::SectorGrid;
use crate::weight::WeightRule;
use core::fmt;
use petgraph::graph::UnGraph;
use std::sync::{Arc, OnceLock};
use sweep_core::{
    DoorId, FurnitureId, NodeId, Point2, Real, Rect, SectorId, TopologicalLayer, Topology,
};

/// The workspace model of the paper: a weighted graph of sectors and doors (the
/// topological layer) and their rectangles, circles, walls and furniture (the geometric
/// layer).
///
/// Built only from a validated [`WorldSpec`] (a file, [`World::paper_office`], or the
/// [`crate::OfficeGenerator`]), so every world satisfies the invariants the validation
/// lists. Implements [`Topology`] and [`sweep_core::Geometry`].
///
/// # Examples
///
/// ```
/// use sweep_core::Topology;
/// use sweep_world::World;
///
/// let office = World::paper_office();
/// assert_eq!((office.sector_count(), office.door_count()), (12, 13));
/// let s4 = office.find("S4").unwrap();
/// let s9 = office.find("S9").unwrap();
/// let path = office.shortest_path(s4, s9).unwrap();
/// assert_eq!(path.first(), Some(&s4));
/// assert!(office.shortest_path_cost(s4, s9).unwrap() > 0.0);
/// ```
///
/// [`WorldSpec`]: crate::WorldSpec
/// [`Topology`]: sweep_core::Topology
#[derive(Clone)]
pub struct World {
    name: String,
    wall_reflectivity: Real,
    /// Sectors, doors, links, the weighted graph and its shortest paths: sweep-core's
    /// topological layer, which [`Topology`](sweep_core::Topology) is handed to.
    topology: TopologicalLayer<Sector, Door>,
    furniture: Vec<Furniture>,
    goals: Vec<SectorId>,
    starts: Vec<SectorId>,
    weight_rule: Arc<dyn WeightRule>,
    /// The usable edges as a petgraph graph, built when first asked for after a change.
    graph: OnceLock<UnGraph<NodeId, Real>>,
    /// The sectors for point queries (they never change).
    sector_grid: SectorGrid,
    /// The geometric layer, built when first asked for after a change of what it is
    /// made of (a door closed or no longer closed, furniture moved): a planner's map
    /// learns doors one by one and may never be asked a geometric question.
    geometry: OnceLock<GeometricLayer>,
}

impl fmt::Debug for World {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("World")
            .field("name", &self.name)
            .field("sectors", &self.sectors().len())
            .field("doors", &self.doors().len())
            .field("links", &self.links().len())
            .field("furniture", &self.furniture.len())
            .field("weight_rule", &self.weight_rule)
            .finish_non_exhaustive()
    }
}

/// Worlds are equal when their models are (the weight rule and caches aside).
impl PartialEq for World {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
            && self.wall_reflectivity.to_bits() == other.wall_reflectivity.to_bits()
            && self.sectors() == other.sectors()
            && self.doors() == other.doors()
            && self.links() == other.links()
            && self.furniture == other.furniture
            && self.goals == other.goals
            && self.starts == other.starts
    }
}

impl World {
    /// The world's name.
    #[must_use]
    pub fn world_name(&self) -> &str {
        &self.name
    }

    /// All sectors, indexed by [`SectorId`].
    #[must_use]
    pub fn sectors(&self) -> &[Sector] {
        self.topology.sectors()
    }

    /// All doors, indexed by [`DoorId`].
    #[must_use]
    pub fn doors(&self) -> &[Door] {
        self.topology.doors()
    }

    /// The sector–sector links (parts of one corridor).
    #[must_use]
    pub fn links(&self) -> &[[SectorId; 2]] {
        self.topology.links()
    }

    /// All furniture, indexed by [`FurnitureId`].
    #[must_use]
    pub fn furniture(&self) -> &[Furniture] {
        &self.furniture
    }

    /// The goal sectors `M_G`.
    #[must_use]
    pub fn goals(&self) -> &[SectorId] {
        &self.goals
    }

    /// The start sectors of the team, if the file gave them.
    #[must_use]
    pub fn starts(&self) -> &[SectorId] {
        &self.starts
    }

    /// Reflectivity of the walls in [0, 1].
    #[must_use]
    pub fn wall_reflectivity(&self) -> Real {
        self.wall_reflectivity
    }

    /// The rectangle holding every sector (in meters).
    #[must_use]
    pub fn bounds(&self) -> Rect {
        let sectors = self.sectors();
        sectors
            .iter()
            .skip(1)
            .fold(sectors[0].rect, |r, s| r.union(&s.rect))
    }

    /// The sector id called `name`.
    #[must_use]
    pub fn sector_id(&self, name: &str) -> Option<SectorId> {
        self.topology.find(name).and_then(NodeId::sector)
    }

    /// The door id called `name`.
    #[must_use]
    pub fn door_id(&self, name: &str) -> Option<DoorId> {
        self.topology.find(name).and_then(NodeId::door)
    }

    /// The furniture id called `name`.
    #[must_use]
    pub fn furniture_id(&self, name: &str) -> Option<FurnitureId> {
        self.furniture
            .iter()
            .position(|f| f.name == name)
            .map(|i| FurnitureId(i as u32))
    }

    /// The usable-edge graph as a petgraph graph: node `i` is the object of dense index
    /// `i` (sectors first, then doors; its weight is its [`NodeId`]), edge weights are
    /// the weight rule's, in the order of [`TopologicalLayer::edges`]. For petgraph's
    /// algorithms; built on first use after a change.
    #[must_use]
    pub fn graph(&self) -> &UnGraph<NodeId, Real> {
        self.graph.get_or_init(|| {
            let layer = &self.topology;
            let n = layer.node_count();
            let mut graph = UnGraph::with_capacity(n, layer.edge_count());
            for i in 0..n {
                graph.add_node(NodeId::from_dense_index(i, layer.sector_count()));
            }
            for (a, b, w) in layer.edges() {
                let (a, b) = (
                    a.dense_index(layer.sector_count()),
                    b.dense_index(layer.sector_count()),
                );
                graph.add_edge((a as u32).into(), (b as u32).into(), w);
            }
            graph
        })
    }

    /// The number of usable edges.
    #[must_use]
    pub fn edge_count(&self) -> usize {
        self.topology.edge_count()
    }

    /// The sector containing `p` (on a shared boundary, the one of smaller id).
    #[must_use]
    pub fn sector_at(&self, p: Point2) -> Option<SectorId> {
        self.sector_grid.sector_at(self.sectors(), p)
    }

    /// The wall segments of the geometric layer (closed door leaves included), for
    /// drawing.
    #[must_use]
    pub fn walls(&self) -> &[crate::geometry::WallSegment] {
        self.geometric_layer().walls()
    }

    /// Computes the shortest paths from every node now (they are otherwise computed
    /// per source on first use) and returns the bytes the cache holds.
    ///
    /// # Complexity
    ///
    /// O(V · (V + E) log V) time, spread over every core by rayon with the `parallel`
    /// feature (on by default) from 512 nodes on; V² × 12 bytes of memory.
    #[allow(
        clippy::must_use_candidate,
        reason = "called for its effect on the cache"
    )]
    pub fn compute_all_shortest_paths(&self) -> usize {
        self.topology.compute_all_shortest_paths()
    }

    /// How many sources have their shortest paths cached.
    #[must_use]
    pub fn cached_path_sources(&self) -> usize {
        self.topology.cached_path_sources()
    }

    /// The topological layer: sectors, doors, links, the weighted graph and its cached
    /// shortest paths.
    #[must_use]
    pub fn topological_layer(&self) -> &TopologicalLayer<Sector, Door> {
        &self.topology
    }

    /// The geometric layer, built now if a change dropped it.
    pub(crate) fn geometric_layer(&self) -> &GeometricLayer {
        self.geometry.get_or_init(|| GeometricLayer::build(self))
    }
}
