//! The mission's own invariants, on short runs of the default office.

use super::*;

fn short_office(
    seconds: Real,
) -> Mission<sweep_world::World, sweep_khepera::Khepera, sweep_planner::PlannerChoice> {
    let config = MissionConfig {
        seed: 4,
        max_seconds: seconds,
        frame_every: 0.0,
        cleaning_speed: Some(DEFAULT_CRUISE_SPEED),
        ..MissionConfig::default()
    };
    MissionBuilder::paper_office()
        .unwrap()
        .config(config)
        .build()
        .unwrap()
}

#[test]
fn every_robot_second_is_travel_cleaning_or_idle() {
    let report = short_office(120.0).run().unwrap();
    assert!((report.sim_seconds - 120.0).abs() < 1e-9);
    for r in &report.robots {
        let total = r.travel_s + r.cleaning_s + r.idle_s;
        assert!(
            (total - report.sim_seconds).abs() < 1e-6,
            "{total} vs {}",
            report.sim_seconds
        );
        assert!(r.cleaning_s > 0.0 || r.travel_s > 0.0);
    }
}

#[test]
fn the_bound_is_the_goal_floor_over_the_team_sweep_rate() {
    let report = short_office(20.0).run().unwrap();
    // three 0.34 m vacuums at 0.25 m/s; the office has about 136 m² of coverable floor
    let rate = 3.0 * 0.34 * DEFAULT_CRUISE_SPEED;
    let floor = report.bound_seconds * rate;
    assert!(
        (120.0..150.0).contains(&floor),
        "coverable floor {floor} m²"
    );
    assert!((report.makespan_ratio - report.sim_seconds / report.bound_seconds).abs() < 1e-12);
    assert!((0.0..=1.0).contains(&report.redundancy));
}

#[test]
fn a_stopped_team_with_dirty_goals_has_not_completed() {
    let mut mission = short_office(60.0);
    for i in 0..3 {
        assert!(mission.stop_robot(i));
    }
    assert!(!mission.stop_robot(0), "already stopped");
    let mut finished = None;
    while !mission.is_finished() {
        for e in mission.step().unwrap() {
            if let StepEvent::Finished { completed } = e {
                finished = Some(completed);
            }
        }
    }
    assert_eq!(finished, Some(false));
    let report = mission.into_report();
    assert!(!report.completed);
    assert_eq!(report.unreachable.len(), 12);
    assert!(
        report.sim_seconds < 1.0,
        "ends at once: {}",
        report.sim_seconds
    );
}

#[test]
fn a_door_closes_between_steps_unless_a_robot_stands_in_it() {
    let mut mission = short_office(10.0);
    let door = mission.floor().door_id("D1,8").unwrap();
    assert!(mission.close_door(door));
    assert_eq!(
        mission.floor().door(door).map(|d| d.state),
        Some(DoorState::Closed)
    );
    // the map does not know yet
    assert_ne!(
        mission.map().door(door).map(|d| d.state),
        Some(DoorState::Closed)
    );
    assert!(!mission.close_door(DoorId(999)));
}

#[test]
fn free_starts_place_many_robots_in_one_sector_apart() {
    let world = sweep_world::World::paper_office();
    let s1 = world.sector_id("S1").unwrap();
    let radius = 0.17;
    let poses = free_starts(&world, &[s1; 12], radius).unwrap();
    for (i, p) in poses.iter().enumerate() {
        assert_eq!(world.sector_at(p.position()), Some(s1));
        assert!(world.disc_is_free(p.position(), radius));
        for q in &poses[..i] {
            assert!((p.position() - q.position()).norm() >= 2.0 * radius + 0.02 - 1e-12);
        }
    }
    // a mission takes them all
    let mission = MissionBuilder::paper_office()
        .unwrap()
        .starts(poses)
        .build()
        .unwrap();
    assert_eq!(mission.robot_count(), 12);
    // more robots than a room holds is a clear error
    assert!(matches!(
        free_starts(&world, &[s1; 2000], radius),
        Err(Error::NoFreeStart { .. })
    ));
}

#[test]
fn frames_are_thinned_to_their_cap() {
    let config = MissionConfig {
        seed: 4,
        max_seconds: 60.0,
        frame_every: 0.5,
        max_frame_poses: 30,
        ..MissionConfig::default()
    };
    let report = MissionBuilder::paper_office()
        .unwrap()
        .config(config)
        .build()
        .unwrap()
        .run()
        .unwrap();
    let frames = &report.frames;
    assert!(
        frames.len() <= 10 && frames.len() >= 5,
        "{} frames",
        frames.len()
    );
    assert_eq!(frames[0].time, 0.0);
    let gaps: Vec<Real> = frames.windows(2).map(|w| w[1].time - w[0].time).collect();
    assert!(
        gaps.iter().all(|g| (g - gaps[0]).abs() < 1e-9),
        "even: {gaps:?}"
    );
    assert!(frames.last().unwrap().time > 30.0, "they span the run");
}
