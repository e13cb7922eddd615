//! Robots dropped into random sectors, shared by the tests that plan random states.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use sweep_core::{MissionState, SectorId, Topology};
use sweep_world::World;

/// A mission state of `world` with `robots` working robots, each in a sector drawn from
/// `rng`, every goal dirty.
#[must_use]
pub(crate) fn robots_in_random_sectors(
    world: &World,
    robots: usize,
    rng: &mut ChaCha8Rng,
) -> MissionState {
    let sectors = world.sector_count();
    let starts: Vec<SectorId> = (0..robots)
        .map(|_| SectorId(rng.random_range(0..sectors) as u32))
        .collect();
    MissionState::new(sectors, world.goals(), &starts, false)
}
