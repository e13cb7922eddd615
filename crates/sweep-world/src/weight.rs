//! The rule that weights the edges of the topological graph.

use crate::world::{Door, Sector};
use core::fmt;
use sweep_core::Real;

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
/// number of tries), and is absent when o = 0.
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
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DistanceWeight;

impl WeightRule for DistanceWeight {
    fn sector_door(&self, sector: &Sector, door: &Door) -> Real {
        let o = door.effective_open_probability();
        if o <= 0.0 {
            return Real::INFINITY;
        }
        nalgebra::distance(&sector.centre, &door.circle.centre) * (1.0 + sector.cluttering) / o
    }

    fn sector_sector(&self, a: &Sector, b: &Sector) -> Real {
        nalgebra::distance(&a.centre, &b.centre) * (1.0 + 0.5 * (a.cluttering + b.cluttering))
    }
}
