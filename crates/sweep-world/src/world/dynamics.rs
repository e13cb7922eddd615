//! Changes to a built world: door states and probabilities, furniture shapes and the
//! weight rule, each followed by the reweighing it needs.

use crate::error::Error;
use crate::paths::{Adjacency, PathCache};
use crate::validate;
use crate::weight::WeightRule;
use petgraph::graph::UnGraph;
use std::sync::{Arc, OnceLock};
use sweep_core::{DoorId, DoorState, FurnitureId, Neighbour, NodeId, Real, SectorId, Topology};

use super::{Door, FurnitureShape, World};

impl World {
    /// Replaces the weight rule and recomputes weights and paths.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidWeight`] when the rule gives a NaN or negative weight; the world
    /// is then unchanged.
    pub fn set_weight_rule(&mut self, rule: Arc<dyn WeightRule>) -> Result<(), Error> {
        let old = std::mem::replace(&mut self.weight_rule, rule);
        if let Err(e) = self.rebuild_graph() {
            self.weight_rule = old;
            self.rebuild_graph()?;
            return Err(e);
        }
        Ok(())
    }

    /// Records what is known of a door (seen open, seen closed, unknown). Weights and
    /// shortest paths are recomputed; a closed door also blocks its opening in the
    /// geometric layer.
    ///
    /// # Errors
    ///
    /// [`Error::NoSuchObject`] for an unknown door.
    pub fn set_door_state(&mut self, door: DoorId, state: DoorState) -> Result<(), Error> {
        let d = self.door_mut(door)?;
        let old = d.state;
        if old == state {
            return Ok(());
        }
        d.state = state;
        self.reweigh_door(door)?;
        // Only a closed door has a leaf in the geometric layer.
        if (old == DoorState::Closed) != (state == DoorState::Closed) {
            self.geometry = OnceLock::new();
        }
        Ok(())
    }

    /// Recomputes the two edges of `door` after its state or probability changed: in
    /// place when both edges stay usable (a door seen open), else by a full rebuild.
    /// The cached shortest paths are brought up to date when no edge got heavier (a door
    /// seen open, or no longer known closed) and kept where they do not need a door that
    /// lost its edges (a door seen closed) — the same costs as recomputed rows, bit for
    /// bit; otherwise they are dropped.
    fn reweigh_door(&mut self, door: DoorId) -> Result<(), Error> {
        let sector_count = self.sectors.len();
        let d = &self.doors[door.index()];
        let di = NodeId::Door(door).dense_index(sector_count);
        let sides: Vec<usize> = d.sectors.iter().map(|s| s.index()).collect();
        // the edges now (infinity: absent) and as they will be
        let old: Vec<Real> = d
            .sectors
            .iter()
            .map(|&s| {
                self.adjacency
                    .neighbours(s.index())
                    .iter()
                    .find(|n| n.node == NodeId::Door(door))
                    .map_or(Real::INFINITY, |n| n.weight)
            })
            .collect();
        let weights: Vec<(SectorId, Real)> = d
            .sectors
            .iter()
            .map(|&s| (s, self.weight_rule.sector_door(&self.sectors[s.index()], d)))
            .collect();
        let lighter = weights.iter().zip(&old).all(|(&(_, w), &o)| w <= o);
        let in_place = weights
            .iter()
            .zip(&old)
            .all(|(&(_, w), &o)| w.is_finite() && w >= 0.0 && o.is_finite());
        let gone = weights.iter().all(|&(_, w)| !w.is_finite());
        if !in_place {
            let paths = std::mem::take(&mut self.paths);
            if let Err(e) = self.rebuild_graph() {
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
            let (a, b) = ((s.index() as u32).into(), (di as u32).into());
            if let Some(e) = self.graph.find_edge(a, b) {
                self.graph[e] = w;
            }
        }
        if lighter {
            self.paths.lower_door(&self.adjacency, di);
        } else {
            self.paths = PathCache::new(sector_count + self.doors.len());
        }
        Ok(())
    }

    /// Changes a door's prior probability of being open; weights and paths are
    /// recomputed.
    ///
    /// # Errors
    ///
    /// [`Error::NoSuchObject`] for an unknown door, [`Error::ProbabilityOutOfRange`]
    /// for a value that is neither 0 nor in [10⁻⁶, 1] (or NaN).
    pub fn set_door_open_probability(&mut self, door: DoorId, p: Real) -> Result<(), Error> {
        let d = self.door_mut(door)?;
        validate::open_probability(&d.name, p)?;
        d.open_probability = p;
        self.reweigh_door(door)
    }

    /// Moves or reshapes a piece of furniture at run time (the planner never knows).
    ///
    /// # Errors
    ///
    /// [`Error::NoSuchObject`] for an unknown piece, [`Error::InvalidNumber`],
    /// [`Error::NonConvexPolygon`] or [`Error::FurnitureOutsideSectors`] for a bad
    /// shape; the world is then unchanged.
    pub fn set_furniture_shape(
        &mut self,
        furniture: FurnitureId,
        shape: FurnitureShape,
    ) -> Result<(), Error> {
        let Some(piece) = self.furniture.get(furniture.index()) else {
            return Err(Error::NoSuchObject {
                kind: "furniture",
                index: furniture.index(),
            });
        };
        validate::furniture_shape(&piece.name, &shape)?;
        let old = std::mem::replace(&mut self.furniture[furniture.index()].shape, shape);
        if let Err(e) = validate::furniture_inside(self) {
            self.furniture[furniture.index()].shape = old;
            return Err(e);
        }
        self.geometry = OnceLock::new();
        Ok(())
    }

    fn door_mut(&mut self, door: DoorId) -> Result<&mut Door, Error> {
        self.doors.get_mut(door.index()).ok_or(Error::NoSuchObject {
            kind: "door",
            index: door.index(),
        })
    }

    /// Recomputes every edge weight, the usable-edge graph and clears the path cache.
    pub(super) fn rebuild_graph(&mut self) -> Result<(), Error> {
        let sector_count = self.sectors.len();
        let n = sector_count + self.doors.len();
        let mut lists: Vec<Vec<Neighbour>> = vec![Vec::new(); n];
        let mut graph = UnGraph::with_capacity(n, 2 * self.doors.len() + self.links.len());
        for i in 0..n {
            graph.add_node(NodeId::from_dense_index(i, sector_count));
        }
        let mut add = |a: NodeId, b: NodeId, w: Real| -> Result<(), Error> {
            if w.is_nan() || w < 0.0 {
                return Err(Error::InvalidWeight {
                    from: self.names_of(a),
                    to: self.names_of(b),
                    weight: w,
                });
            }
            if w.is_finite() {
                let (ia, ib) = (a.dense_index(sector_count), b.dense_index(sector_count));
                lists[ia].push(Neighbour { node: b, weight: w });
                lists[ib].push(Neighbour { node: a, weight: w });
                graph.add_edge((ia as u32).into(), (ib as u32).into(), w);
            }
            Ok(())
        };
        for (i, door) in self.doors.iter().enumerate() {
            for s in door.sectors {
                let w = self.weight_rule.sector_door(&self.sectors[s.index()], door);
                add(NodeId::Sector(s), NodeId::Door(DoorId(i as u32)), w)?;
            }
        }
        for [a, b] in &self.links {
            let w = self
                .weight_rule
                .sector_sector(&self.sectors[a.index()], &self.sectors[b.index()]);
            add(NodeId::Sector(*a), NodeId::Sector(*b), w)?;
        }
        self.adjacency = Adjacency::new(sector_count, lists);
        self.graph = graph;
        self.paths = PathCache::new(n);
        Ok(())
    }

    fn names_of(&self, n: NodeId) -> String {
        self.name(n).unwrap_or_default().to_owned()
    }
}
