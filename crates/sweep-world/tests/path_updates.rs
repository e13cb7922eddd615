//! The cached shortest paths brought up to date when a door is seen open or closed
//! (`World::set_door_state`) against the same world with its graph rebuilt and its
//! cache dropped (a weight rule set anew): every cost of every row bit for bit, and
//! every path node for node.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;
use sweep_core::{DoorId, DoorState, NodeId, Topology};
use sweep_world::weight::DistanceWeight;
use sweep_world::{OfficeGenerator, World};

/// Every node of `world`.
fn nodes(world: &World) -> Vec<NodeId> {
    (0..world.node_count())
        .map(|i| NodeId::from_dense_index(i, world.sector_count()))
        .collect()
}

/// `kept`'s rows and paths equal those of `kept` with its graph rebuilt.
fn assert_fresh(kept: &World, step: usize) {
    let mut fresh = kept.clone();
    fresh.set_weight_rule(Arc::new(DistanceWeight)).unwrap();
    assert_eq!(fresh.cached_path_sources(), 0);
    for from in nodes(kept) {
        let (a, b) = (
            kept.shortest_path_row(from).unwrap(),
            fresh.shortest_path_row(from).unwrap(),
        );
        let same = a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
        assert!(same && a.len() == b.len(), "step {step}: row from {from:?}");
        for to in nodes(kept).into_iter().step_by(7) {
            assert_eq!(
                kept.shortest_path(from, to),
                fresh.shortest_path(from, to),
                "step {step}: path {from:?} -> {to:?}"
            );
        }
    }
}

#[test]
fn rows_kept_through_door_changes_are_fresh_rows() {
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    let (mut kept, mut total) = (0, 0);
    for seed in 0..3 {
        let mut world = OfficeGenerator::new(40, seed).generate().unwrap();
        let doors = world.door_count();
        for step in 0..24 {
            // every row computed, so that every one is brought up to date
            world.compute_all_shortest_paths();
            let door = DoorId(rng.random_range(0..doors) as u32);
            let state = match rng.random_range(0..4) {
                0 => DoorState::Closed,
                1 => DoorState::Unknown,
                _ => DoorState::Open,
            };
            world.set_door_state(door, state).unwrap();
            kept += world.cached_path_sources();
            total += world.node_count();
            assert_fresh(&world, step);
        }
    }
    // most rows are kept, not dropped
    assert!(2 * kept > total, "{kept} of {total} rows kept");
}
