//! Changes to a built world: door states and probabilities, furniture shapes and the
//! weight rule, each followed by the reweighing it needs.

use crate::error::Error;
use crate::validate;
use crate::weight::{Rule, WeightRule};
use std::sync::{Arc, OnceLock};
use sweep_core::{DoorId, DoorState, FurnitureId, NodeId, Real, Topology};

use super::{Door, FurnitureShape, World};

impl World {
    /// Replaces the weight rule and recomputes weights and paths.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidWeight`] when the rule gives a NaN or negative weight; the world
    /// is then unchanged.
    pub fn set_weight_rule(&mut self, rule: Arc<dyn WeightRule>) -> Result<(), Error> {
        self.topology
            .reweigh(&Rule(&*rule))
            .map_err(|e| layer_error(e, |n| self.names_of(n)))?;
        self.weight_rule = rule;
        self.graph = OnceLock::new();
        Ok(())
    }

    /// Records what is known of a door (seen open, seen closed, unknown). Weights and
    /// shortest paths are brought up to date (see [`TopologicalLayer::change_door`]);
    /// a closed door also blocks its opening in the geometric layer.
    ///
    /// # Errors
    ///
    /// [`Error::NoSuchObject`] for an unknown door.
    ///
    /// [`TopologicalLayer::change_door`]: sweep_core::TopologicalLayer::change_door
    pub fn set_door_state(&mut self, door: DoorId, state: DoorState) -> Result<(), Error> {
        let old = self.known_door(door)?.state;
        if old == state {
            return Ok(());
        }
        self.change_door(door, |d| d.state = state)?;
        // Only a closed door has a leaf in the geometric layer.
        if (old == DoorState::Closed) != (state == DoorState::Closed) {
            self.geometry = OnceLock::new();
        }
        Ok(())
    }

    /// Changes door `door` by `change` and brings weights and paths up to date.
    fn change_door(&mut self, door: DoorId, change: impl FnOnce(&mut Door)) -> Result<(), Error> {
        self.graph = OnceLock::new();
        let result = self
            .topology
            .change_door(door, change, &Rule(&*self.weight_rule));
        result.map_err(|e| layer_error(e, |n| self.names_of(n)))
    }

    fn names_of(&self, node: NodeId) -> String {
        self.topology.name(node).unwrap_or_default().to_owned()
    }

    /// Changes a door's prior probability of being open; weights and paths are
    /// recomputed.
    ///
    /// # Errors
    ///
    /// [`Error::NoSuchObject`] for an unknown door, [`Error::ProbabilityOutOfRange`]
    /// for a value that is neither 0 nor in [10⁻⁶, 1] (or NaN).
    pub fn set_door_open_probability(&mut self, door: DoorId, p: Real) -> Result<(), Error> {
        validate::open_probability(&self.known_door(door)?.name, p)?;
        self.change_door(door, |d| d.open_probability = p)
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

    /// Door `door`, or the error naming it unknown.
    fn known_door(&self, door: DoorId) -> Result<&Door, Error> {
        self.doors().get(door.index()).ok_or(Error::NoSuchObject {
            kind: "door",
            index: door.index(),
        })
    }
}

/// The world's error for the topological layer's, objects named by `name`.
pub(super) fn layer_error(e: sweep_core::Error, name: impl Fn(NodeId) -> String) -> Error {
    match e {
        sweep_core::Error::InvalidWeight {
            edge: [from, to],
            weight,
        } => Error::InvalidWeight {
            from: name(from),
            to: name(to),
            weight,
        },
        sweep_core::Error::UnknownObject { kind, index, .. } => Error::NoSuchObject { kind, index },
        source => Error::Layer { source },
    }
}
