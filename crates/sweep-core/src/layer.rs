//! The topological layer, written once: a world's sectors and doors, the usable edges
//! between them (the weighted graph M = (V, W) of the paper, eq. 1) and its shortest
//! paths `p_min` (eq. 9). A world type holds a [`TopologicalLayer`] and hands its
//! [`Topology`] to it with [`forward_topology!`](crate::forward_topology).
//!
//! `sweep-world`'s `World` and `sweep-map`'s `SegmentedMap` both do: the neighbourhood
//! relation, the edge weights, the Dijkstra rows and how they are brought up to date when
//! a door is seen open or closed are the same code for both.

use crate::error::Error;
use crate::id::{DoorId, NodeId, SectorId};
use crate::math::Real;
use crate::paths::{Adjacency, PathCache, Row};
use crate::topology::{DoorAttributes, Neighbour, SectorAttributes, Topology};
use std::collections::HashMap;

/// A sector as a [`TopologicalLayer`] holds it: a world's own sector type, which may
/// carry more (a segmented map's room area, say).
pub trait SectorRecord {
    /// Its name (e.g. "S4"), unique among the layer's objects.
    fn name(&self) -> &str;

    /// What the topological layer knows of it.
    fn attributes(&self) -> SectorAttributes;
}

/// A door as a [`TopologicalLayer`] holds it: a world's own door type.
pub trait DoorRecord {
    /// Its name (e.g. "D3,4"), unique among the layer's objects.
    fn name(&self) -> &str;

    /// What the topological layer knows of it: its circle, open probability, observed
    /// state and the two sectors it joins.
    fn attributes(&self) -> DoorAttributes;
}

/// Implements [`SectorRecord`] and [`DoorRecord`] for a world's own sector and door types
/// whose fields are named as sweep-core's attributes: a sector type with `name: String`,
/// `rect`, `centre` and `cluttering`; a door type with `name: String`, `circle`,
/// `open_probability`, `state` and `sectors`. Other fields (a room's area, a doorway's
/// cells) are the world's own.
///
/// # Examples
///
/// ```
/// use sweep_core::{Circle, DoorRecord, DoorState, Point2, Real, Rect, SectorId, SectorRecord};
///
/// struct Room { name: String, rect: Rect, centre: Point2, cluttering: Real, area: Real }
/// struct Door {
///     name: String,
///     circle: Circle,
///     open_probability: Real,
///     state: DoorState,
///     sectors: [SectorId; 2],
/// }
/// sweep_core::topology_records!(sector: Room, door: Door);
///
/// let rect = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 3.0)).unwrap();
/// let room = Room { name: "S1".into(), rect, centre: rect.centre(), cluttering: 0.1, area: 6.0 };
/// assert_eq!((room.name(), room.attributes().cluttering), ("S1", 0.1));
/// let door = Door {
///     name: "D1,2".into(),
///     circle: Circle::new(Point2::new(2.0, 1.5), 0.4).unwrap(),
///     open_probability: 0.9,
///     state: DoorState::Closed,
///     sectors: [SectorId(0), SectorId(1)],
/// };
/// assert_eq!(door.attributes().effective_open_probability(), 0.0);
/// # let _ = room.area;
/// ```
#[macro_export]
macro_rules! topology_records {
    (sector: $sector:ty, door: $door:ty) => {
        $crate::topology_records!(@record SectorRecord for $sector =>
            SectorAttributes { rect, centre, cluttering });
        $crate::topology_records!(@record DoorRecord for $door =>
            DoorAttributes { circle, open_probability, state, sectors });
    };
    (@record $record:ident for $ty:ty => $attributes:ident { $($field:ident),* }) => {
        impl $crate::$record for $ty {
            fn name(&self) -> &str {
                &self.name
            }

            fn attributes(&self) -> $crate::$attributes {
                $crate::$attributes {
                    $($field: self.$field),*
                }
            }
        }
    };
}

/// The cost of moving along each edge of the topological graph, from the records of its
/// two ends.
///
/// Return [`Real::INFINITY`] for "no usable edge" (a door that is surely closed); a
/// weight must be ≥ 0, the layer refuses NaN or negative ones with
/// [`Error::InvalidWeight`].
pub trait EdgeWeight<S, D> {
    /// The weight of the edge between `sector` and `door` (one of the door's two
    /// sectors), given the door's current state.
    fn sector_door(&self, sector: &S, door: &D) -> Real;

    /// The weight of the edge between two linked sectors (parts of one corridor).
    fn sector_sector(&self, a: &S, b: &S) -> Real;
}

/// DESIGN.md's rule: the Euclidean distance between the two objects' centre points,
/// times (1 + c) of the sector end (the mean c of both ends for a sector–sector edge);
/// an edge at a door is divided by the door's effective open probability o (the expected
/// number of tries), and is absent when o = 0.
///
/// # Examples
///
/// ```
/// use sweep_core::{Circle, DoorAttributes, DoorState, DistanceWeight, Point2, Rect,
///     SectorAttributes, SectorId};
///
/// let sector = SectorAttributes {
///     rect: Rect::new(Point2::new(0.0, 0.0), Point2::new(4.0, 4.0)).unwrap(),
///     centre: Point2::new(2.0, 2.0),
///     cluttering: 0.5,
/// };
/// let mut door = DoorAttributes {
///     circle: Circle::new(Point2::new(4.0, 2.0), 0.4).unwrap(),
///     open_probability: 0.5,
///     state: DoorState::Unknown,
///     sectors: [SectorId(0), SectorId(1)],
/// };
/// // 2 m × (1 + 0.5) ÷ 0.5
/// assert_eq!(DistanceWeight::door_edge(&sector, &door), 6.0);
/// door.state = DoorState::Closed;
/// assert_eq!(DistanceWeight::door_edge(&sector, &door), f64::INFINITY);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DistanceWeight;

impl DistanceWeight {
    /// The weight of the edge between `sector` and `door`: infinite (no edge) when the
    /// door's effective open probability is 0.
    #[must_use]
    pub fn door_edge(sector: &SectorAttributes, door: &DoorAttributes) -> Real {
        let o = door.effective_open_probability();
        if o <= 0.0 {
            return Real::INFINITY;
        }
        nalgebra::distance(&sector.centre, &door.circle.centre) * (1.0 + sector.cluttering) / o
    }

    /// The weight of the edge between two linked sectors.
    #[must_use]
    pub fn link_edge(a: &SectorAttributes, b: &SectorAttributes) -> Real {
        nalgebra::distance(&a.centre, &b.centre) * (1.0 + 0.5 * (a.cluttering + b.cluttering))
    }
}

impl<S: SectorRecord, D: DoorRecord> EdgeWeight<S, D> for DistanceWeight {
    fn sector_door(&self, sector: &S, door: &D) -> Real {
        Self::door_edge(&sector.attributes(), &door.attributes())
    }

    fn sector_sector(&self, a: &S, b: &S) -> Real {
        Self::link_edge(&a.attributes(), &b.attributes())
    }
}

/// The topological layer of a world: its sectors and doors (records of the world's own
/// types), the sector–sector links (parts of one corridor), the usable edges weighted by
/// an [`EdgeWeight`] rule, and the shortest paths between all objects — Dijkstra from
/// each source on first use, cached, and brought up to date rather than dropped when a
/// door changes (the same costs as fresh rows, bit for bit).
///
/// Nodes are dense ([`NodeId::dense_index`]: sectors first, then doors). Each door's
/// edges are listed at both ends, doors in id order, then the links in their order: the
/// order [`Topology::neighbours`] reports them in.
///
/// # Examples
///
/// ```
/// use sweep_core::{
///     Circle, DistanceWeight, DoorAttributes, DoorRecord, DoorState, Point2, Rect,
///     SectorAttributes, SectorId, SectorRecord, TopologicalLayer, Topology,
/// };
///
/// struct Room(&'static str, SectorAttributes);
/// impl SectorRecord for Room {
///     fn name(&self) -> &str { self.0 }
///     fn attributes(&self) -> SectorAttributes { self.1 }
/// }
/// struct Door(&'static str, DoorAttributes);
/// impl DoorRecord for Door {
///     fn name(&self) -> &str { self.0 }
///     fn attributes(&self) -> DoorAttributes { self.1 }
/// }
///
/// let room = |x: f64| SectorAttributes {
///     rect: Rect::new(Point2::new(x, 0.0), Point2::new(x + 4.0, 4.0)).unwrap(),
///     centre: Point2::new(x + 2.0, 2.0),
///     cluttering: 0.0,
/// };
/// let door = DoorAttributes {
///     circle: Circle::new(Point2::new(4.0, 2.0), 0.4).unwrap(),
///     open_probability: 1.0,
///     state: DoorState::Unknown,
///     sectors: [SectorId(0), SectorId(1)],
/// };
/// let mut layer = TopologicalLayer::new(
///     vec![Room("S1", room(0.0)), Room("S2", room(4.0))],
///     vec![Door("D1,2", door)],
///     Vec::new(),
///     &DistanceWeight,
/// )
/// .unwrap();
/// let (s1, s2) = (layer.find("S1").unwrap(), layer.find("S2").unwrap());
/// assert_eq!(layer.shortest_path_cost(s1, s2), Some(4.0));
/// assert_eq!(layer.shortest_path(s1, s2).unwrap().len(), 3);
///
/// // The door is seen closed: its edges go, and S2 is out of reach.
/// layer
///     .change_door(sweep_core::DoorId(0), |d| d.1.state = DoorState::Closed, &DistanceWeight)
///     .unwrap();
/// assert_eq!(layer.shortest_path_cost(s1, s2), None);
/// ```
#[derive(Debug, Clone)]
pub struct TopologicalLayer<S, D> {
    sectors: Vec<S>,
    doors: Vec<D>,
    links: Vec<[SectorId; 2]>,
    names: HashMap<String, NodeId>,
    adjacency: Adjacency,
    paths: PathCache,
}

impl<S: SectorRecord, D: DoorRecord> TopologicalLayer<S, D> {
    /// The layer of `sectors`, `doors` and `links`, its edges weighted by `rule`.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownObject`] when a door or link names a sector beyond `sectors`;
    /// [`Error::InvalidWeight`] when the rule gives a NaN or negative weight.
    ///
    /// # Complexity
    ///
    /// O(V + E); no shortest path is computed before it is asked for.
    pub fn new(
        sectors: Vec<S>,
        doors: Vec<D>,
        links: Vec<[SectorId; 2]>,
        rule: &impl EdgeWeight<S, D>,
    ) -> Result<Self, Error> {
        let mut names = HashMap::with_capacity(sectors.len() + doors.len());
        let sector_names = sectors.iter().enumerate().map(|(i, s)| (s.name(), i, true));
        let door_names = doors.iter().enumerate().map(|(i, d)| (d.name(), i, false));
        for (name, i, sector) in sector_names.chain(door_names) {
            let node = if sector {
                NodeId::Sector(SectorId(i as u32))
            } else {
                NodeId::Door(DoorId(i as u32))
            };
            names.entry(name.to_owned()).or_insert(node);
        }
        let mut layer = Self {
            sectors,
            doors,
            links,
            names,
            adjacency: Adjacency::default(),
            paths: PathCache::default(),
        };
        layer.reweigh(rule)?;
        Ok(layer)
    }

    /// The sectors, indexed by [`SectorId`].
    #[must_use]
    pub fn sectors(&self) -> &[S] {
        &self.sectors
    }

    /// The doors, indexed by [`DoorId`].
    #[must_use]
    pub fn doors(&self) -> &[D] {
        &self.doors
    }

    /// The sector–sector links (parts of one corridor).
    #[must_use]
    pub fn links(&self) -> &[[SectorId; 2]] {
        &self.links
    }

    /// The number of usable edges.
    #[must_use]
    pub fn edge_count(&self) -> usize {
        self.adjacency.edge_count()
    }

    /// The usable edges, each once with its weight: each door's (its sectors in their
    /// order), doors in id order, then the links in their order.
    pub fn edges(&self) -> impl Iterator<Item = (NodeId, NodeId, Real)> + '_ {
        let at_doors = self.doors.iter().enumerate().flat_map(move |(i, d)| {
            let door = NodeId::Door(DoorId(i as u32));
            d.attributes()
                .sectors
                .into_iter()
                .map(move |s| (NodeId::Sector(s), door))
        });
        let links = self
            .links
            .iter()
            .map(|&[a, b]| (NodeId::Sector(a), NodeId::Sector(b)));
        at_doors
            .chain(links)
            .filter_map(|(a, b)| self.edge_weight(a, b).map(|w| (a, b, w)))
    }

    /// Recomputes every edge weight by `rule` and forgets the shortest paths (for a new
    /// rule).
    ///
    /// # Errors
    ///
    /// [`Error::UnknownObject`] when a door or link names a sector beyond the layer,
    /// [`Error::InvalidWeight`] when the rule gives a NaN or negative weight; the edges
    /// and paths are then unchanged.
    pub fn reweigh(&mut self, rule: &impl EdgeWeight<S, D>) -> Result<(), Error> {
        let sector_count = self.sectors.len();
        let ends = self
            .doors
            .iter()
            .map(|d| (d.name(), d.attributes().sectors));
        let links = self.links.iter().map(|&l| ("a link", l));
        for (object, pair) in ends.chain(links) {
            if let Some(s) = pair.iter().find(|s| s.index() >= sector_count) {
                return Err(Error::UnknownObject {
                    object: object.to_owned(),
                    kind: "sector",
                    index: s.index(),
                });
            }
        }
        let n = sector_count + self.doors.len();
        let mut lists: Vec<Vec<Neighbour>> = vec![Vec::new(); n];
        let mut add = |a: NodeId, b: NodeId, w: Real| -> Result<(), Error> {
            if w.is_nan() || w < 0.0 {
                return Err(Error::InvalidWeight {
                    edge: [a, b],
                    weight: w,
                });
            }
            if w.is_finite() {
                let (ia, ib) = (a.dense_index(sector_count), b.dense_index(sector_count));
                lists[ia].push(Neighbour { node: b, weight: w });
                lists[ib].push(Neighbour { node: a, weight: w });
            }
            Ok(())
        };
        for (i, door) in self.doors.iter().enumerate() {
            for s in door.attributes().sectors {
                let w = rule.sector_door(&self.sectors[s.index()], door);
                add(NodeId::Sector(s), NodeId::Door(DoorId(i as u32)), w)?;
            }
        }
        for [a, b] in &self.links {
            let w = rule.sector_sector(&self.sectors[a.index()], &self.sectors[b.index()]);
            add(NodeId::Sector(*a), NodeId::Sector(*b), w)?;
        }
        self.adjacency = Adjacency::new(sector_count, lists);
        self.paths = PathCache::new(n);
        Ok(())
    }

    /// Changes door `door`'s record by `change` (its state or open probability) and
    /// recomputes its two edges by `rule`: in place when both
    /// stay usable, else by a full rebuild. The cached shortest paths are brought up to
    /// date when no edge got heavier (a door seen open, or no longer known closed) and
    /// kept where they do not need a door that lost its edges (a door seen closed) — the
    /// same costs as recomputed rows, bit for bit; otherwise they are dropped (and when
    /// `change` moved the door to other sectors, the whole graph is rebuilt).
    ///
    /// # Errors
    ///
    /// [`Error::UnknownObject`] for an unknown door (nothing changed), or when `change`
    /// moved the door to a sector beyond the layer (the edges are those of before);
    /// [`Error::InvalidWeight`] when the rule gives a NaN or negative weight (the record
    /// is changed, the edges are those of before).
    ///
    /// # Complexity
    ///
    /// O(1) per cached row the door does not matter to; a partial Dijkstra per row over
    /// the nodes whose cost it changes.
    pub fn change_door(
        &mut self,
        door: DoorId,
        change: impl FnOnce(&mut D),
        rule: &impl EdgeWeight<S, D>,
    ) -> Result<(), Error> {
        let sector_count = self.sectors.len();
        let Some(record) = self.doors.get_mut(door.index()) else {
            return Err(Error::UnknownObject {
                object: format!("door {}", door.index()),
                kind: "door",
                index: door.index(),
            });
        };
        let before = record.attributes().sectors;
        change(record);
        let d = &self.doors[door.index()];
        let ends = d.attributes().sectors;
        if let Some(s) = ends.iter().find(|s| s.index() >= sector_count) {
            return Err(Error::UnknownObject {
                object: d.name().to_owned(),
                kind: "sector",
                index: s.index(),
            });
        }
        if ends != before {
            // not a change of state: the graph is built afresh
            return self.reweigh(rule);
        }
        let di = NodeId::Door(door).dense_index(sector_count);
        let sides: Vec<usize> = ends.iter().map(|s| s.index()).collect();
        // the edges now (infinity: absent) and as they will be
        let old: Vec<Real> = ends
            .iter()
            .map(|&s| {
                self.edge_weight(NodeId::Sector(s), NodeId::Door(door))
                    .unwrap_or(Real::INFINITY)
            })
            .collect();
        let weights: Vec<(SectorId, Real)> = ends
            .iter()
            .map(|&s| (s, rule.sector_door(&self.sectors[s.index()], d)))
            .collect();
        let lighter = weights.iter().zip(&old).all(|(&(_, w), &o)| w <= o);
        let in_place = weights
            .iter()
            .zip(&old)
            .all(|(&(_, w), &o)| w.is_finite() && w >= 0.0 && o.is_finite());
        let gone = weights.iter().all(|&(_, w)| !w.is_finite());
        if !in_place {
            let paths = std::mem::take(&mut self.paths);
            if let Err(e) = self.reweigh(rule) {
                self.paths = paths;
                return Err(e);
            }
            if lighter {
                self.paths = paths;
                self.paths.lower_door(&self.adjacency, di);
            } else if gone {
                self.paths = paths;
                self.paths.remove_door(&self.adjacency, di, &sides);
            }
            return Ok(());
        }
        for (s, w) in weights {
            self.adjacency.set_weight(s.index(), di, w);
        }
        if lighter {
            self.paths.lower_door(&self.adjacency, di);
        } else {
            self.paths = PathCache::new(sector_count + self.doors.len());
        }
        Ok(())
    }

    /// Computes the shortest paths from every node now (they are otherwise computed per
    /// source on first use) and returns the bytes the cache holds.
    ///
    /// # Complexity
    ///
    /// O(V · (V + E) log V) time, spread over every core by rayon with the `parallel`
    /// feature from 512 nodes on; V² × 12 bytes of memory.
    #[allow(
        clippy::must_use_candidate,
        reason = "called for its effect on the cache"
    )]
    pub fn compute_all_shortest_paths(&self) -> usize {
        self.paths.compute_all(&self.adjacency)
    }

    /// How many sources have their shortest paths cached.
    #[must_use]
    pub fn cached_path_sources(&self) -> usize {
        self.paths.computed_rows()
    }

    /// The dense index of `node`, `None` when the layer has no such object.
    fn dense(&self, node: NodeId) -> Option<usize> {
        self.contains(node)
            .then(|| node.dense_index(self.sectors.len()))
    }

    /// The cached Dijkstra row from `from`, computed now if it is not.
    fn row(&self, from: NodeId) -> Option<(usize, &Row)> {
        let source = self.dense(from)?;
        Some((source, self.paths.row(&self.adjacency, source)?))
    }
}

impl<S: SectorRecord, D: DoorRecord> Topology for TopologicalLayer<S, D> {
    fn sector_count(&self) -> usize {
        self.sectors.len()
    }

    fn door_count(&self) -> usize {
        self.doors.len()
    }

    fn name(&self, node: NodeId) -> Option<&str> {
        match node {
            NodeId::Sector(s) => self.sectors.get(s.index()).map(SectorRecord::name),
            NodeId::Door(d) => self.doors.get(d.index()).map(DoorRecord::name),
        }
    }

    fn sector(&self, id: SectorId) -> Option<SectorAttributes> {
        self.sectors.get(id.index()).map(SectorRecord::attributes)
    }

    fn door(&self, id: DoorId) -> Option<DoorAttributes> {
        self.doors.get(id.index()).map(DoorRecord::attributes)
    }

    fn neighbours(&self, node: NodeId) -> &[Neighbour] {
        self.dense(node)
            .map_or(&[], |i| self.adjacency.neighbours(i))
    }

    fn shortest_path_cost(&self, from: NodeId, to: NodeId) -> Option<Real> {
        let to = self.dense(to)?;
        self.row(from)?.1.cost(to)
    }

    fn shortest_path(&self, from: NodeId, to: NodeId) -> Option<Vec<NodeId>> {
        let to = self.dense(to)?;
        let (source, row) = self.row(from)?;
        row.path(&self.adjacency, source, to)
    }

    fn shortest_path_row(&self, from: NodeId) -> Option<&[Real]> {
        self.row(from).map(|(_, row)| row.costs())
    }

    fn find(&self, name: &str) -> Option<NodeId> {
        self.names.get(name).copied()
    }
}

#[cfg(test)]
mod tests;
