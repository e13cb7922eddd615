//! The world as a [`Topology`](sweep_core::Topology) (the topological layer the planner reads) and as a
//! [`sweep_core::DoorObservation`].
//!
//! The graph's queries go to the world's [`TopologicalLayer`](sweep_core::TopologicalLayer);
//! point queries and the goals are the world's own.

use sweep_core::{DoorId, DoorState, Point2, SectorId};

use super::World;

sweep_core::forward_topology!(impl[] World => |w| &w.topology; {
    fn sector_at(&self, p: Point2) -> Option<SectorId> {
        World::sector_at(self, p)
    }

    fn goals(&self) -> &[SectorId] {
        World::goals(self)
    }
});

impl sweep_core::DoorObservation for World {
    fn observe_door(&mut self, door: DoorId, state: DoorState) -> bool {
        self.set_door_state(door, state).is_ok()
    }
}
