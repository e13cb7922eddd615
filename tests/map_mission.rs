//! The whole mission on a segmented occupancy-grid map the project generates: every Clean
//! covers its room's own cells (not its bounding box, which also holds parts of the
//! corridor and the neighbouring rooms), so the mission ends with every room covered.

use sweep::khepera::KheperaParams;
use sweep::map::{FloorPlanGenerator, SegmentedMap, VoronoiSegmenter, free_start_poses};
use sweep::planner::OneStepNash;
use sweep::prelude::*;
use sweep::sim::mission::{Mission, MissionBuilder, MissionConfig};

fn generated_office(seed: u64) -> SegmentedMap {
    let mut generator = FloorPlanGenerator::new(seed);
    generator.rooms_per_row = (2, 3);
    let plan = generator.generate().unwrap();
    SegmentedMap::segment(plan.plain, &VoronoiSegmenter::default()).unwrap()
}

/// The mission of two vacuums on `world`, started at free poses of `map`'s floor, on
/// `seed`.
fn two_vacuums<W>(world: W, map: &SegmentedMap, seed: u64) -> sweep::sim::mission::MissionReport
where
    W: Topology + Geometry + DoorObservation + Clone + 'static,
{
    let robot = KheperaParams::vacuum();
    let starts = free_start_poses(map.grid(), map, 2, robot.radius + 0.02, 1).unwrap();
    let mut config = MissionConfig::default();
    config.seed = seed;
    config.max_seconds = 20_000.0;
    config.frame_every = 0.0;
    config.cleaning_speed = Some(0.25);
    let make = sweep::sim::khepera_factory(robot.clone());
    MissionBuilder::new(world, OneStepNash::default(), make)
        .starts(starts)
        .config(config)
        .build()
        .and_then(Mission::run)
        .unwrap()
}

#[test]
fn a_clean_covers_a_rooms_own_cells() {
    let world = generated_office(3);
    // A room of this office is not its bounding box: the mask has fewer cells inside.
    let shaped = world
        .sector_ids()
        .filter_map(|s| world.sector_cells(s))
        .any(|cells| {
            let (nx, ny) = cells.size();
            cells.inside_count() < nx * ny
        });
    assert!(
        shaped,
        "no room of the generated office differs from its bounding box"
    );
}

#[test]
fn the_mission_completes_on_a_generated_office_with_every_room_covered() {
    let world = generated_office(3);
    let report = two_vacuums(world.clone(), &world, 1);
    assert!(report.completed, "{} s simulated", report.sim_seconds);
    for s in report.sectors.iter().filter(|s| s.reachable) {
        assert!(s.cleaned, "{} not cleaned", s.id);
        assert!(s.coverage >= 0.9, "{}: {:.3} covered", s.id, s.coverage);
    }
    // The Cleans ended because their rooms were covered, none because it got stuck; a
    // random walk may outrun its budget once (with the start poses of this seed one
    // does, in S3, after covering it), but a Clean that aimed at its room's bounding
    // box timed out in every room.
    let cleans: Vec<_> = report
        .operators
        .iter()
        .filter(|o| matches!(o.operator, Operator::Clean(_)))
        .collect();
    let timed_out = cleans
        .iter()
        .filter(|o| o.outcome == sweep::sim::mission::Outcome::Timeout)
        .count();
    assert!(
        timed_out <= 1,
        "{timed_out} of {} Cleans timed out",
        cleans.len()
    );
    for o in &cleans {
        assert!(
            matches!(
                o.outcome,
                sweep::sim::mission::Outcome::Succeeded | sweep::sim::mission::Outcome::Timeout
            ),
            "{o:?}"
        );
    }
}

#[test]
fn the_mission_completes_with_the_big_rooms_split_into_parts_of_their_cells() {
    let world = generated_office(3);
    let largest = world
        .sector_ids()
        .filter_map(|s| world.sector_cells(s))
        .map(|cells| cells.area())
        .fold(0.0, f64::max);
    let params = sweep::sim::SplitParams::new(0.6 * largest).unwrap();
    let split = sweep::sim::SplitSectors::new(world.clone(), params).unwrap();
    assert!(split.sector_count() > world.sector_count(), "nothing split");
    // Every part is one piece of its room's cells, and the parts of a room join.
    for room in world.sector_ids() {
        let parts: Vec<SectorId> = split.parts_of(room).collect();
        for &p in &parts {
            let cells = split.sector_cells(p).unwrap();
            let centre = split.sector(p).unwrap().centre;
            assert!(cells.contains(centre), "{p:?}'s centre off its cells");
            for &q in &parts {
                assert!(split.shortest_path_cost(p.into(), q.into()).is_some());
            }
        }
    }
    // Room S4 is a T cut down its stem: without `neck_width` one part held the right
    // of the band and the right of the stem, joined by a 0.5 m neck between a wall and
    // the cut that a robot keeping to the part's cells could not clean through; its
    // Clean ended at 66 % on 7 of seeds 0-11 (4 of 12 before the touch tolerance).
    for seed in 0..3 {
        let report = two_vacuums(split.clone(), &world, seed);
        assert!(report.completed, "seed {seed}: {} s", report.sim_seconds);
        assert!(report.unreachable.is_empty(), "{:?}", report.unreachable);
        for s in &report.sectors {
            assert!(s.cleaned, "seed {seed}: {} not cleaned", s.id);
            assert!(
                s.coverage >= 0.9,
                "seed {seed}: {}: {:.3} covered",
                s.id,
                s.coverage
            );
        }
    }
}
