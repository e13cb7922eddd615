//! The rule that weights the edges of the topological graph.

use crate::world::{Door, Sector};
use core::fmt;
use sweep_core::{DoorRecord, EdgeWeight, Real, SectorRecord};

/// Gives the cost of moving along each edge of the topological graph.
///
/// Return [`Real::INFINITY`] for "no usable edge" (a door that is surely closed). A
/// weight must be ≥ 0; the world refuses NaN or negative ones with
/// [`crate::Error::InvalidWeight`].
pub trait WeightRule: fmt::Debug + Send + Sync {
    /// The weight of the edge between `sector` and `door` (one of the door's two
    /// sectors), given the door's current state.
    fn sector_door(&self, sector: &Sector, door: &Door) -> Real;

    /// The weight of the edge between two linked sectors (parts of one corridor).
    fn sector_sector(&self, a: &Sector, b: &Sector) -> Real;
}

/// DESIGN.md's rule: the Euclidean distance between the two objects' centre points,
/// times (1 + c) of the sector end (the mean c of both ends for a sector–sector edge);
/// an edge at a door is divided by the door's effective open probability o (the expected
/// number of tries), and is absent when o = 0. It is sweep-core's `DistanceWeight`,
/// which a segmented map's doors are weighted by too.
///
/// # Examples
///
/// ```
/// use sweep_world::{World, DistanceWeight};
/// use sweep_core::Topology;
/// let office = World::paper_office();
/// let s3 = office.find("S3").unwrap();
/// let d36 = office.find("D3,6").unwrap();
/// let d34 = office.find("D3,4").unwrap();
/// // D3,6 is almost surely closed: o = 0.02 makes it 50 times dearer.
/// assert!(office.edge_weight(s3, d36).unwrap() > 20.0 * office.edge_weight(s3, d34).unwrap());
/// # let _ = DistanceWeight;
/// ```
pub use sweep_core::DistanceWeight;

impl WeightRule for DistanceWeight {
    fn sector_door(&self, sector: &Sector, door: &Door) -> Real {
        DistanceWeight::door_edge(&sector.attributes(), &door.attributes())
    }

    fn sector_sector(&self, a: &Sector, b: &Sector) -> Real {
        DistanceWeight::link_edge(&a.attributes(), &b.attributes())
    }
}

/// A world's weight rule as the [`TopologicalLayer`](sweep_core::TopologicalLayer) asks
/// for one.
pub(crate) struct Rule<'a>(pub(crate) &'a dyn WeightRule);

impl EdgeWeight<Sector, Door> for Rule<'_> {
    fn sector_door(&self, sector: &Sector, door: &Door) -> Real {
        self.0.sector_door(sector, door)
    }

    fn sector_sector(&self, a: &Sector, b: &Sector) -> Real {
        self.0.sector_sector(a, b)
    }
}
