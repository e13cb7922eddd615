//! The mission's own invariants, on short runs of the default office.

use super::*;
use rand::SeedableRng;
use sweep_behaviour::{CoverageEstimate, Observation, resolve_goal};
use sweep_core::{Goal, Pose};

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

/// Ten seconds of seed 4, no frames.
fn ten_seconds() -> MissionConfig {
    MissionConfig {
        seed: 4,
        max_seconds: 10.0,
        frame_every: 0.0,
        ..MissionConfig::default()
    }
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

/// The steps at which planning rounds started operators, running `mission` to its end.
fn round_steps(
    mut mission: Mission<sweep_world::World, sweep_khepera::Khepera, sweep_planner::PlannerChoice>,
) -> (Vec<usize>, MissionReport) {
    let (mut steps, mut last_round, mut step) = (Vec::new(), 0, 0);
    while !mission.is_finished() {
        for e in mission.step().unwrap() {
            if let StepEvent::OperatorStarted { round, .. } = e {
                if round != last_round {
                    last_round = round;
                    steps.push(step);
                }
            }
        }
        step += 1;
    }
    (steps, mission.into_report())
}

#[test]
fn planning_rounds_are_spaced_by_round_every_steps() {
    let spaced = |every| {
        let mut config = short_office(150.0).config().clone();
        config.round_every_steps = every;
        let builder = MissionBuilder::paper_office().unwrap().config(config);
        round_steps(builder.build().unwrap())
    };
    // a team of three is planned again in the step after an operator ends, as before
    let (steps, report) = spaced(None);
    assert_eq!(report.rounds, round_steps(short_office(150.0)).1.rounds);
    assert!(steps.windows(2).any(|w| w[1] - w[0] < 200), "{steps:?}");
    let (wide, wide_report) = spaced(Some(200));
    assert!(wide.windows(2).all(|w| w[1] - w[0] >= 200), "{wide:?}");
    let operators: usize = wide_report.robots.iter().map(|r| r.operators).sum();
    assert!(
        operators > wide_report.robots.len(),
        "{operators} operators"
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

/// The doors of a goal no robot starts in: closing them all cuts it off from the team.
fn doors_round_a_goal(
    mission: &Mission<sweep_world::World, sweep_khepera::Khepera, sweep_planner::PlannerChoice>,
) -> Vec<DoorId> {
    let starts: Vec<NodeId> = mission.members.iter().map(|m| m.node.node).collect();
    let goal = mission
        .map
        .goals()
        .iter()
        .find(|&&g| !starts.contains(&NodeId::Sector(g)))
        .copied()
        .expect("the office has a goal no robot starts in");
    mission
        .map
        .neighbours(NodeId::Sector(goal))
        .iter()
        .filter_map(|nb| match nb.node {
            NodeId::Door(d) => Some(d),
            NodeId::Sector(_) => None,
        })
        .collect()
}

/// Robot 0 fails `FindDoor` at each of `doors` as often as it takes to give it up.
fn give_up_on<W>(
    mission: &mut Mission<W, sweep_khepera::Khepera, sweep_planner::PlannerChoice>,
    doors: &[DoorId],
    failure: sweep_behaviour::Failure,
) where
    W: Topology + Geometry + DoorObservation + Clone,
{
    let mut events = Vec::new();
    for &door in doors {
        for _ in 0..mission.config.give_up_after {
            mission.members[0].task = Some(Task {
                operator: Operator::FindDoor(door),
                round: 0,
                start: 0.0,
            });
            mission.failed(0, failure, 0.0, &mut events);
        }
        assert!(
            events
                .iter()
                .any(|e| matches!(e, StepEvent::DoorFoundClosed { door: d, .. } if *d == door))
        );
    }
}

#[test]
fn a_door_given_up_on_failures_is_tried_again_once_when_nothing_else_is_left() {
    let mut mission = short_office(10.0);
    let doors = doors_round_a_goal(&mission);
    let before = mission.unreachable_goals().len();
    give_up_on(&mut mission, &doors, sweep_behaviour::Failure::Stuck);
    assert!(
        mission.unreachable_goals().len() > before,
        "the door cuts goals off"
    );
    assert!(mission.retry_given_up_doors(), "a round of retries is left");
    assert_eq!(mission.unreachable_goals().len(), before);
    // given up once more: no round is left, the door stays closed
    give_up_on(&mut mission, &doors, sweep_behaviour::Failure::Stuck);
    assert!(!mission.retry_given_up_doors());
    assert!(mission.unreachable_goals().len() > before);
}

#[test]
fn a_door_seen_closed_is_not_tried_again() {
    let mut mission = short_office(10.0);
    let doors = doors_round_a_goal(&mission);
    give_up_on(&mut mission, &doors, sweep_behaviour::Failure::DoorClosed);
    assert!(!mission.retry_given_up_doors());
    // taken closed on failures first, then seen closed: off the list
    let mut mission = short_office(10.0);
    mission.config.door_retries = 3;
    mission.door_retries_left = 3;
    give_up_on(&mut mission, &doors, sweep_behaviour::Failure::Timeout);
    give_up_on(&mut mission, &doors, sweep_behaviour::Failure::DoorClosed);
    assert!(!mission.retry_given_up_doors());
}

#[test]
fn a_robot_that_turns_back_at_a_door_another_robot_stands_by_yields() {
    let mut mission = short_office(10.0);
    let door = DoorId(0);
    let attrs = mission.map.door(door).expect("the office has door 0");
    let from = attrs.sectors[0];
    let place = |mission: &mut Mission<_, _, _>, robot: usize, at: sweep_core::Point2| {
        let pose = Pose::new(at.x, at.y, 0.0);
        mission.members[robot].localisation = crate::localisation::Localisation::new(
            crate::localisation::LocalisationParams::perfect(),
            pose,
            pose,
            0,
        )
        .unwrap();
    };
    // Robot 0 came to the door from `from` and goes back into it.
    let turn_back = |mission: &mut Mission<_, _, _>, time: Real| {
        mission.members[0].node = RobotNode {
            node: NodeId::Door(door),
            came_from: Some(from),
            active: true,
        };
        mission.members[0].task = Some(Task {
            operator: Operator::TraverseDoor(door, from),
            round: 0,
            start: time - 3.0,
        });
        let mut events = Vec::new();
        mission.succeeded(0, time, &mut events);
    };
    let c = attrs.circle.centre;
    for k in 1..mission.members.len() {
        place(&mut mission, k, c + sweep_core::Vector2::new(30.0, 30.0));
    }
    turn_back(&mut mission, 5.0);
    assert_eq!(
        mission.members[0].yielding, None,
        "nobody by the door: no yield"
    );
    place(&mut mission, 1, c + sweep_core::Vector2::new(0.0, 0.6));
    turn_back(&mut mission, 6.0);
    assert_eq!(
        mission.members[0].yielding,
        Some((door, 6.0 + TURN_BACK_YIELD_S))
    );
    // Waiting, it may go again once the yield is over.
    mission.members[0].task = Some(Task {
        operator: Operator::Wait,
        round: 1,
        start: 6.0,
    });
    assert!(!mission.yield_ended(6.0 + TURN_BACK_YIELD_S - 0.1));
    assert!(mission.yield_ended(6.0 + TURN_BACK_YIELD_S));
}

/// Sends robot 1 through door `.0` while robot 1 can be planned, else robot 0.
struct DoorToRobotOneElseZero(DoorId);

impl Planner for DoorToRobotOneElseZero {
    type Error = std::convert::Infallible;

    fn name(&self) -> &'static str {
        "door to robot 1, else robot 0"
    }

    fn plan(
        &mut self,
        _: &dyn Topology,
        state: &MissionState,
    ) -> Result<Vec<Operator>, Self::Error> {
        let through = usize::from(state.robots[1].active);
        Ok((0..state.robots.len())
            .map(|i| {
                if i == through {
                    Operator::FindDoor(self.0)
                } else {
                    Operator::Wait
                }
            })
            .collect())
    }
}

#[test]
fn a_door_the_plan_gives_a_yielding_robot_goes_to_another() {
    let door = DoorId(0);
    let config = ten_seconds();
    let mut mission = MissionBuilder::paper_office()
        .unwrap()
        .planner(DoorToRobotOneElseZero(door))
        .config(config)
        .build()
        .unwrap();
    let from = mission.map.door(door).unwrap().sectors[0];
    for m in &mut mission.members {
        m.node = RobotNode {
            node: NodeId::Sector(from),
            came_from: None,
            active: true,
        };
    }
    // Robot 1 turned back at the door a moment ago and keeps away from it.
    mission.members[1].yielding = Some((door, 1.0 + TURN_BACK_YIELD_S));
    let mut events = Vec::new();
    mission.plan_round(1.0, &mut events).unwrap();
    let task = |i: usize| mission.members[i].task.map(|t| t.operator);
    assert_eq!(task(1), Some(Operator::Wait), "the yielding robot waits");
    assert_eq!(
        task(0),
        Some(Operator::FindDoor(door)),
        "planned again knowing robot 1 waits, robot 0 takes the door"
    );
}

/// Robot 0, placed at `at`, fails `GoTo(from, to)` as often as it takes to give it up.
fn give_up_go_to<W>(
    mission: &mut Mission<W, sweep_khepera::Khepera, sweep_planner::PlannerChoice>,
    at: sweep_core::Point2,
    from: SectorId,
    to: SectorId,
) -> Vec<StepEvent>
where
    W: Topology + Geometry + DoorObservation + Clone,
{
    let pose = Pose::new(at.x, at.y, 0.0);
    mission.members[0].localisation = crate::localisation::Localisation::new(
        crate::localisation::LocalisationParams::perfect(),
        pose,
        pose,
        0,
    )
    .unwrap();
    let mut events = Vec::new();
    for _ in 0..mission.config.give_up_after {
        mission.members[0].task = Some(Task {
            operator: Operator::GoTo(from, to),
            round: 0,
            start: 0.0,
        });
        mission.failed(0, sweep_behaviour::Failure::Stuck, 0.0, &mut events);
    }
    events
}

#[test]
fn go_tos_that_keep_failing_take_the_link_out_of_a_map_that_keeps_links() {
    let split = crate::SplitSectors::new(
        sweep_world::World::paper_office(),
        crate::SplitParams::default(),
    )
    .unwrap();
    let part = |name: &str| split.find(name).unwrap().sector().unwrap();
    let (a, b) = (part("S1.1"), part("S1.2"));
    let at = split.sector(a).unwrap().centre;
    let config = ten_seconds();
    let mut mission = MissionBuilder::paper_office()
        .unwrap()
        .world(split)
        .config(config)
        .build()
        .unwrap();
    assert!(mission.map.edge_weight(a.into(), b.into()).is_some());
    let events = give_up_go_to(&mut mission, at, a, b);
    assert!(events.contains(&StepEvent::LinkGivenUp {
        robot: 0,
        from: a,
        to: b
    }));
    assert!(!events.contains(&StepEvent::RobotFailed { robot: 0 }));
    assert!(!mission.members[0].broken, "the robot stays in the mission");
    assert_eq!(mission.members[0].failures_in_row, 0);
    assert_eq!(mission.map.edge_weight(a.into(), b.into()), None);
    // S1.2 is still reached through its doors: nothing to try again
    let unreachable = mission.unreachable_goals().len();
    assert!(!mission.retry_given_up_doors());
    assert_eq!(mission.map.edge_weight(a.into(), b.into()), None);
    // with its doors given up too it is cut off: tried again, doors and link
    let doors: Vec<DoorId> = mission
        .map
        .neighbours(b.into())
        .iter()
        .filter_map(|nb| nb.node.door())
        .collect();
    assert!(!doors.is_empty());
    give_up_on(&mut mission, &doors, sweep_behaviour::Failure::Stuck);
    assert!(mission.unreachable_goals().len() > unreachable);
    assert!(mission.retry_given_up_doors());
    assert_eq!(mission.unreachable_goals().len(), unreachable);
    assert!(mission.map.edge_weight(a.into(), b.into()).is_some());
}

#[test]
fn go_tos_that_keep_failing_on_a_map_without_links_take_the_robot_out() {
    let mut mission = short_office(10.0);
    let (from, to) = mission
        .map
        .sector_ids()
        .find_map(|s| {
            mission
                .map
                .neighbours(s.into())
                .iter()
                .find_map(|nb| nb.node.sector())
                .map(|t| (s, t))
        })
        .expect("the office's corridor parts are joined by GoTo edges");
    let at = mission.map.sector(from).unwrap().centre;
    let events = give_up_go_to(&mut mission, at, from, to);
    assert!(events.contains(&StepEvent::RobotFailed { robot: 0 }));
    assert!(mission.members[0].broken);
    assert!(mission.map.edge_weight(from.into(), to.into()).is_some());
}

/// Robot 0 starts a `Clean` of `s`, drives its estimate along `strip` (the share of the
/// room's height it drives across at; `None`: it does not move) and fails stuck.
fn a_failed_clean<W>(
    mission: &mut Mission<W, sweep_khepera::Khepera, sweep_planner::PlannerChoice>,
    s: SectorId,
    strip: Option<Real>,
    events: &mut Vec<StepEvent>,
) where
    W: Topology + Geometry + DoorObservation + Clone,
{
    let m = &mut mission.members[0];
    let estimate = m.localisation.estimate();
    let radius = m.robot.radius();
    let goal = resolve_goal(&mission.map, Operator::Clean(s), &estimate, radius).unwrap();
    let Goal::Cover { region, .. } = &goal else {
        panic!("a Clean covers")
    };
    let region = *region;
    m.executor
        .start_at(Operator::Clean(s), goal, &estimate, 0.0)
        .unwrap();
    m.swept_at_start = m
        .executor
        .coverage_estimate()
        .map_or(0, CoverageEstimate::covered_cells);
    let proximity = vec![0; m.robot.proximity().len()];
    let layout = m.robot.sensor_layout().clone();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    if let Some(share) = strip {
        let y = region.min.y + share * region.height();
        for k in 1..=100 {
            let x = region.min.x + region.width() * Real::from(k) / 100.0;
            let obs = Observation {
                proximity: &proximity,
                layout: &layout,
                pose: Pose::new(x, y, 0.0),
                bumped: false,
                bump_bearing: None,
                time: 0.05 * Real::from(k),
                dt: 0.05,
            };
            m.executor.step(&obs, &mut rng).unwrap();
        }
    }
    m.task = Some(Task {
        operator: Operator::Clean(s),
        round: 0,
        start: 0.0,
    });
    mission.failed(0, sweep_behaviour::Failure::Stuck, 10.0, events);
}

#[test]
fn a_room_is_given_up_after_failed_cleans_in_a_row_only_when_they_swept_little() {
    let s = SectorId(0);
    let tries = |strips: [Option<Real>; 3]| {
        let mut mission = short_office(10.0);
        let mut events = Vec::new();
        for strip in strips {
            a_failed_clean(&mut mission, s, strip, &mut events);
        }
        (
            mission.state.cleaned[s.index()],
            mission.members[0].failures_in_row,
        )
    };
    // three tries that swept nothing: cleaned as far as it goes
    assert_eq!(tries([None; 3]), (true, 0));
    // each try swept a strip across the room (a few per cent of it): no failure in a
    // row, the room stays dirty
    assert_eq!(tries([Some(0.2), Some(0.5), Some(0.8)]), (false, 0));
    // progress, then two tries that swept nothing: one more is left
    assert_eq!(tries([Some(0.5), None, None]), (false, 2));
}

#[test]
fn a_room_given_up_on_failed_cleans_is_dirty_again_once_when_nothing_else_is_left() {
    let s = SectorId(0);
    let give_up = |mission: &mut Mission<_, _, _>| {
        let mut events = Vec::new();
        for _ in 0..mission.config.give_up_after {
            a_failed_clean(mission, s, None, &mut events);
        }
        assert!(events.contains(&StepEvent::SectorCleaned {
            sector: s,
            robot: 0
        }));
    };
    let mut mission = short_office(10.0);
    give_up(&mut mission);
    assert!(
        mission.state.cleaned[s.index()],
        "cleaned as far as it goes"
    );
    assert!(!mission.retry_given_up_doors(), "no door was given up");
    assert!(mission.retry_given_up_rooms(), "a round of retries is left");
    assert!(!mission.state.cleaned[s.index()]);
    assert_eq!(mission.cleaned_by[s.index()], None);
    assert!(!mission.retry_given_up_rooms(), "nothing given up since");
    // given up once more: no round is left, the room stays cleaned
    give_up(&mut mission);
    assert!(!mission.retry_given_up_rooms());
    assert!(mission.state.cleaned[s.index()]);
    // with no round at all it is never tried again
    let mut mission = short_office(10.0);
    mission.room_retries_left = 0;
    give_up(&mut mission);
    assert!(!mission.retry_given_up_rooms());
    // a room already cleaned (another robot's `Clean` succeeded) is not listed
    let mut mission = short_office(10.0);
    mission.state.cleaned[s.index()] = true;
    let mut events = Vec::new();
    for _ in 0..mission.config.give_up_after {
        a_failed_clean(&mut mission, s, None, &mut events);
    }
    assert!(!mission.retry_given_up_rooms());
    assert!(mission.state.cleaned[s.index()]);
}
