//! The building-scale state shared by the narrowed-plan tests and the building bench.

use sweep_core::{MissionState, SectorId, Topology};
use sweep_world::{OfficeGenerator, World};

/// A generated building (seed `seed`) of `sectors` with `robots` spread evenly over the
/// sector ids, every sector a dirty goal but the starts (cleaned).
///
/// # Panics
///
/// If the generator fails (it does not for these sizes).
#[must_use]
pub(crate) fn case(sectors: usize, robots: usize, seed: u64) -> (World, MissionState) {
    let world = OfficeGenerator::new(sectors, seed)
        .generate()
        .expect("a valid office");
    let starts: Vec<SectorId> = (0..robots)
        .map(|i| SectorId((i * sectors / robots) as u32))
        .collect();
    let state = MissionState::new(world.sector_count(), world.goals(), &starts, true);
    (world, state)
}
