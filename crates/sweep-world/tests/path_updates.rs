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

/// Rows nobody reads are dropped after a run of door changes (and computed afresh,
/// the same costs, when read again); rows read all along are kept and up to date.
#[test]
fn unread_rows_are_dropped_and_come_back_fresh() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut world = OfficeGenerator::new(40, 3).generate().unwrap();
    world.compute_all_shortest_paths();
    let all = world.cached_path_sources();
    assert_eq!(all, world.node_count());
    let read: Vec<NodeId> = nodes(&world).into_iter().step_by(5).collect();
    let doors = world.door_count();
    let mut changes = 0;
    while changes < 200 {
        let door = DoorId(rng.random_range(0..doors) as u32);
        // seen open or closed: changes that keep the rows (a door no longer known
        // open makes its edges heavier, and drops every row)
        let state = if rng.random_range(0..3) == 0 {
            DoorState::Closed
        } else {
            DoorState::Open
        };
        let before = world.door(door).unwrap().state;
        world.set_door_state(door, state).unwrap();
        changes += usize::from(before != state);
        for &from in &read {
            assert!(world.shortest_path_row(from).is_some());
        }
    }
    assert_eq!(world.cached_path_sources(), read.len());
    assert_fresh(&world, changes);
}
