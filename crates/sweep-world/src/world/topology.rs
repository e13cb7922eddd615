//! The world as a [`Topology`] (the topological layer the planner reads) and as a
//! [`sweep_core::DoorObservation`].

use sweep_core::{
    DoorAttributes, DoorId, DoorState, Neighbour, NodeId, Point2, Real, SectorAttributes, SectorId,
    Topology,
};

use super::{Door, World};

impl Topology for World {
    fn sector_count(&self) -> usize {
        self.sectors.len()
    }

    fn door_count(&self) -> usize {
        self.doors.len()
    }

    fn name(&self, node: NodeId) -> Option<&str> {
        match node {
            NodeId::Sector(s) => self.sectors.get(s.index()).map(|s| s.name.as_str()),
            NodeId::Door(d) => self.doors.get(d.index()).map(|d| d.name.as_str()),
        }
    }

    fn sector(&self, id: SectorId) -> Option<SectorAttributes> {
        self.sectors.get(id.index()).map(|s| SectorAttributes {
            rect: s.rect,
            centre: s.centre,
            cluttering: s.cluttering,
        })
    }

    fn door(&self, id: DoorId) -> Option<DoorAttributes> {
        self.doors.get(id.index()).map(Door::attributes)
    }

    fn neighbours(&self, node: NodeId) -> &[Neighbour] {
        if !self.contains(node) {
            return &[];
        }
        self.adjacency
            .neighbours(node.dense_index(self.sectors.len()))
    }

    fn shortest_path_cost(&self, from: NodeId, to: NodeId) -> Option<Real> {
        if !self.contains(from) || !self.contains(to) {
            return None;
        }
        let n = self.sectors.len();
        self.paths
            .row(&self.adjacency, from.dense_index(n))?
            .cost(to.dense_index(n))
    }

    fn shortest_path(&self, from: NodeId, to: NodeId) -> Option<Vec<NodeId>> {
        if !self.contains(from) || !self.contains(to) {
            return None;
        }
        let n = self.sectors.len();
        let source = from.dense_index(n);
        self.paths
            .row(&self.adjacency, source)?
            .path(&self.adjacency, source, to.dense_index(n))
    }

    fn shortest_path_row(&self, from: NodeId) -> Option<&[Real]> {
        if !self.contains(from) {
            return None;
        }
        self.paths
            .row(&self.adjacency, from.dense_index(self.sectors.len()))
            .map(crate::paths::Row::costs)
    }

    fn find(&self, name: &str) -> Option<NodeId> {
        self.names.get(name).copied()
    }

    fn sector_at(&self, p: Point2) -> Option<SectorId> {
        World::sector_at(self, p)
    }

    fn goals(&self) -> &[SectorId] {
        World::goals(self)
    }
}

impl sweep_core::DoorObservation for World {
    fn observe_door(&mut self, door: DoorId, state: DoorState) -> bool {
        self.set_door_state(door, state).is_ok()
    }
}
