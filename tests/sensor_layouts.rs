//! One sensor model: the behaviours (through the executor) and the coverage strategies
//! read a robot's proximity sensors through the layout it publishes
//! (`Robot::sensor_layout`), whatever their count and bearings. A test robot with 6
//! sensors and one with 12, neither at the Khepera's bearings, go round a block to a goal
//! under the executor and cover an arena with the random walk and the hybrid spiral;
//! the same robot publishing no layout (its readings unread) bumps far more often.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sweep::behaviour::{Executor, ExecutorParams, Observation, Status};
use sweep::core::behaviour::bump_bearing;
use sweep::core::robot::GhostRobot;
use sweep::core::{
    ContactEvent, CoveragePercept, CoverageStrategy, Error as CoreError, Geometry, Goal, Operator,
    Point2, Pose, Real, Robot, SectorId, Sensor, SensorLayout, Vector2, WheelSpeeds,
};
use sweep::coverage::{CoverageGrid, HybridSpiral, RandomWalk};
use sweep::sim::arena;
use sweep::world::{FurnitureSpec, ShapeSpec, World};

/// How far the test robots' sensors see (in meters).
const RANGE: Real = 0.15;
/// The reading with nothing in sight (counts).
const AMBIENT: Real = 40.0;

/// A disc robot with proximity sensors on its rim at `bearings` (degrees), reading
/// 1023 counts at contact falling linearly to the ambient 40 at the range; it moves as
/// sweep-core's test double, [`GhostRobot`].
#[derive(Debug)]
struct RingBot {
    body: GhostRobot,
    readings: Vec<u16>,
    layout: SensorLayout,
    /// Whether the layout is published (otherwise the robot says it has none).
    publish: bool,
}

impl RingBot {
    const RADIUS: Real = 0.05;
    const WHEEL_BASE: Real = 0.09;
    const MAX_SPEED: Real = 0.2;

    fn new(bearings: &[Real], pose: Pose, publish: bool) -> Self {
        let sensors = bearings
            .iter()
            .map(|d| {
                let b = d.to_radians();
                let rim = Point2::new(Self::RADIUS * b.cos(), Self::RADIUS * b.sin());
                Sensor::new(rim, b, RANGE)
            })
            .collect();
        Self {
            body: GhostRobot::new(pose, Self::RADIUS, Self::WHEEL_BASE, Self::MAX_SPEED)
                .expect("a valid body"),
            readings: vec![AMBIENT as u16; bearings.len()],
            layout: SensorLayout::from_sensors(sensors).expect("a valid layout"),
            publish,
        }
    }
}

impl Robot for RingBot {
    fn pose(&self) -> Pose {
        self.body.pose()
    }
    fn radius(&self) -> Real {
        self.body.radius()
    }
    fn wheel_base(&self) -> Real {
        self.body.wheel_base()
    }
    fn max_wheel_speed(&self) -> Real {
        self.body.max_wheel_speed()
    }
    fn set_wheel_speeds(&mut self, speeds: WheelSpeeds) -> Result<(), CoreError> {
        self.body.set_wheel_speeds(speeds)
    }
    fn wheel_speeds(&self) -> WheelSpeeds {
        self.body.wheel_speeds()
    }
    fn advance(&mut self, dt: Real, world: &dyn Geometry) -> Result<(), CoreError> {
        self.body.advance(dt, world)?;
        self.sense(world);
        Ok(())
    }
    fn sense(&mut self, world: &dyn Geometry) {
        let pose = self.body.pose();
        for (reading, s) in self.readings.iter_mut().zip(self.layout.sensors()) {
            let a = pose.theta + s.bearing;
            let dir = Vector2::new(a.cos(), a.sin());
            let d = world
                .cast_ray(pose.transform_point(&s.position), dir, s.range)
                .map_or(s.range, |h| h.distance);
            *reading = (AMBIENT + (1023.0 - AMBIENT) * (1.0 - d / s.range)).round() as u16;
        }
    }
    fn proximity(&self) -> &[u16] {
        &self.readings
    }
    fn sensor_layout(&self) -> &SensorLayout {
        if self.publish {
            &self.layout
        } else {
            SensorLayout::empty()
        }
    }
    fn contacts(&self) -> &[ContactEvent] {
        self.body.contacts()
    }
}

/// Six sensors, none at a Khepera bearing.
const SIX: [Real; 6] = [80.0, 40.0, 10.0, -10.0, -40.0, -80.0];

/// Twelve sensors every 30°, from 15°.
fn twelve() -> Vec<Real> {
    (0..12).map(|k| 15.0 + 30.0 * Real::from(k)).collect()
}

/// A 1.2 × 0.8 m arena with a 0.2 m block in the middle.
fn arena_with_block() -> World {
    let block = FurnitureSpec {
        id: "block".into(),
        shape: ShapeSpec::Rectangle {
            top_left: [0.5, 0.5],
            bottom_right: [0.7, 0.3],
        },
        reflectivity: 0.9,
    };
    arena(1.2, 0.8, vec![block]).expect("a valid arena")
}

#[test]
fn the_layouts_are_grouped_by_bearing() {
    let six = RingBot::new(&SIX, Pose::default(), true);
    let l = six.sensor_layout();
    assert_eq!(
        (l.front(), l.left(), l.right()),
        (&[2, 3][..], &[0, 1][..], &[4, 5][..])
    );
    assert!(l.rear().is_empty());
    let twelve = RingBot::new(&twelve(), Pose::default(), true);
    let l = twelve.sensor_layout();
    assert_eq!(l.front(), &[0, 11]);
    assert_eq!(l.left(), &[1, 2, 3, 4]);
    assert_eq!(l.rear(), &[5, 6]);
    assert_eq!(l.right(), &[7, 8, 9, 10]);
    assert_eq!(l.ahead().collect::<Vec<_>>(), [0, 1, 10, 11]);
}

/// Runs a `GoTo` from the arena's west end to its east end, past the block, under the
/// default executor; returns the status, the time taken and the contact steps.
fn go_round_the_block(robot: &mut RingBot) -> (Status, Real, usize) {
    let world = arena_with_block();
    let walk = RandomWalk::default();
    let params = ExecutorParams::new(RingBot::RADIUS, RingBot::MAX_SPEED).expect("valid");
    let mut executor = Executor::new(params, Box::new(walk)).expect("an executor");
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let goal = Goal::Reach {
        waypoints: vec![Point2::new(1.05, 0.4)],
        tolerance: 0.05,
    };
    let operator = Operator::GoTo(SectorId(0), SectorId(0));
    executor
        .start_at(operator, goal, &robot.pose(), 0.0)
        .expect("a valid start");
    robot.sense(&world);
    let dt = 0.02;
    let (mut time, mut contacts) = (0.0, 0);
    while time < 120.0 {
        let obs = Observation {
            proximity: robot.proximity(),
            layout: robot.sensor_layout(),
            pose: robot.pose(),
            bumped: !robot.contacts().is_empty(),
            bump_bearing: bump_bearing(robot.contacts(), &robot.pose()),
            time,
            dt,
        };
        let step = executor.step(&obs, &mut rng).expect("a good observation");
        if step.status != Status::Running {
            return (step.status, time, contacts);
        }
        robot.set_velocity(step.set_point).expect("finite");
        robot.advance(dt, &world).expect("a step");
        contacts += usize::from(!robot.contacts().is_empty());
        time += dt;
    }
    (Status::Running, time, contacts)
}

#[test]
fn the_executor_takes_six_and_twelve_sensor_robots_round_a_block() {
    let twelve = twelve();
    for bearings in [&SIX[..], &twelve[..]] {
        let start = Pose::new(0.15, 0.4, 0.0);
        let (status, time, contacts) = go_round_the_block(&mut RingBot::new(bearings, start, true));
        let n = bearings.len();
        assert_eq!(status, Status::Succeeded, "{n} sensors: {time} s");
        assert!(contacts <= 2, "{n} sensors: {contacts} contact steps");
        // Unread, the same readings do nothing: the robot meets the block body first.
        let (_, _, blind) = go_round_the_block(&mut RingBot::new(bearings, start, false));
        assert!(
            blind > contacts + 10,
            "{n} sensors: {blind} blind against {contacts}"
        );
    }
}

/// Runs `strategy` on `robot` for 60 s in the arena; returns the contact steps and the
/// area covered (in square meters).
fn cover(robot: &mut RingBot, strategy: &mut dyn CoverageStrategy) -> (usize, Real) {
    let world = arena_with_block();
    let mut grid =
        CoverageGrid::new(world.bounds(), 0.01, 2.0 * RingBot::RADIUS, |_| true).expect("a grid");
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    robot.sense(&world);
    let dt = 0.02;
    let mut contacts = 0;
    for k in 0..3_000 {
        let percept = CoveragePercept {
            proximity: robot.proximity(),
            layout: robot.sensor_layout(),
            odometry: robot.pose(),
            bumped: !robot.contacts().is_empty(),
            time: Real::from(k) * dt,
            dt,
        };
        let v = strategy.command(&percept, &mut rng);
        robot.set_velocity(v).expect("finite");
        let before = robot.pose().position();
        robot.advance(dt, &world).expect("a step");
        grid.sweep(before, robot.pose().position());
        contacts += usize::from(!robot.contacts().is_empty());
    }
    (contacts, grid.metrics(0.08, 60.0).covered_area)
}

/// Makes a fresh strategy.
type MakeStrategy = fn() -> Box<dyn CoverageStrategy>;

#[test]
fn coverage_strategies_read_six_and_twelve_sensor_robots() {
    let twelve = twelve();
    for bearings in [&SIX[..], &twelve[..]] {
        let n = bearings.len();
        let start = Pose::new(0.2, 0.2, 0.3);
        let strategies: [(&str, MakeStrategy); 2] = [
            ("random walk", || Box::new(RandomWalk::default())),
            ("spiral", || Box::new(HybridSpiral::default())),
        ];
        for (name, make) in strategies {
            let (contacts, area) = cover(&mut RingBot::new(bearings, start, true), &mut *make());
            let (blind, _) = cover(&mut RingBot::new(bearings, start, false), &mut *make());
            assert!(area > 0.1, "{name}, {n} sensors: {area} m²");
            assert!(
                contacts * 5 < blind,
                "{name}, {n} sensors: {contacts} contact steps, {blind} blind"
            );
        }
    }
}
