//! The behaviour-based executor driving a real robot model: the vacuum preset of
//! sweep-khepera in the paper's office (sweep-world), stepped by hand. Operators are
//! resolved from the office's topology; the pose estimate is the localisation layer's:
//! a true-pose fix every second, odometry in between.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sweep::behaviour::{Executor, ExecutorParams, Failure, Observation, Status, resolve_goal};
use sweep::core::behaviour::bump_bearing;
use sweep::core::{
    DoorId, DoorState, NodeId, Operator, Pose, Real, Rect, Robot, SectorId, Surface, Topology,
};
use sweep::coverage::{RandomWalk, RandomWalkParams};
use sweep::khepera::{Khepera, KheperaParams};
use sweep::world::{FurnitureShape, World};

/// Whether `p` is within 1 cm of a vertex of a rectangle or polygon.
fn at_corner(shape: &FurnitureShape, p: sweep::core::Point2) -> bool {
    let near = |q: sweep::core::Point2| (q - p).norm() < 0.01;
    match shape {
        FurnitureShape::Rectangle(r) => [r.min, r.max, r.top_left(), r.bottom_right()]
            .into_iter()
            .any(near),
        FurnitureShape::ConvexPolygon(points) => points.iter().copied().any(near),
        FurnitureShape::Circle(_) => false,
    }
}

const DT: Real = 0.05;
/// How often the localisation layer gives a true-pose fix (in seconds).
const FIX_PERIOD: Real = 1.0;

fn sector(world: &World, name: &str) -> SectorId {
    match world.find(name) {
        Some(NodeId::Sector(s)) => s,
        other => panic!("{name} is not a sector: {other:?}"),
    }
}

fn door(world: &World, name: &str) -> DoorId {
    match world.find(name) {
        Some(NodeId::Door(d)) => d,
        other => panic!("{name} is not a door: {other:?}"),
    }
}

/// The localisation layer: the true pose every `FIX_PERIOD`, odometry in between.
struct Localiser {
    fix_true: Pose,
    fix_odometry: Pose,
    last_fix: Real,
}

impl Localiser {
    fn new(robot: &Khepera) -> Self {
        Self {
            fix_true: robot.pose(),
            fix_odometry: robot.odometry(),
            last_fix: 0.0,
        }
    }

    fn estimate(&mut self, robot: &Khepera, time: Real) -> Pose {
        if time - self.last_fix >= FIX_PERIOD {
            self.fix_true = robot.pose();
            self.fix_odometry = robot.odometry();
            self.last_fix = time;
        }
        let delta = self.fix_odometry.to_isometry().inverse() * robot.odometry().to_isometry();
        Pose::from_isometry(&(self.fix_true.to_isometry() * delta))
    }
}

/// A vacuum robot in the paper's office with its executor.
struct Run {
    world: World,
    robot: Khepera,
    executor: Executor,
    rng: ChaCha8Rng,
    localiser: Localiser,
    time: Real,
    /// Contact steps with a face of furniture the IR sensors can see (reflectivity ≥ 0.3).
    visible_furniture_contacts: usize,
    /// Contact steps with a corner of such furniture: a corner can slip between two
    /// sensors' fans and be seen only at the last moment.
    corner_contacts: usize,
    /// Whether the true pose stayed inside `keep_in` (when set).
    keep_in: Option<Rect>,
    left_region: bool,
}

impl Run {
    fn new(world: World, start: Pose, seed: u64) -> Self {
        let robot = Khepera::new(KheperaParams::vacuum(), start, seed).expect("a valid robot");
        let walk = RandomWalk::new(RandomWalkParams {
            speed: 0.2,
            ..RandomWalkParams::default()
        })
        .expect("valid random-walk parameters");
        let executor = Executor::new(ExecutorParams::vacuum(), Box::new(walk)).expect("executor");
        let localiser = Localiser::new(&robot);
        Self {
            world,
            robot,
            executor,
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5eed),
            localiser,
            time: 0.0,
            visible_furniture_contacts: 0,
            corner_contacts: 0,
            keep_in: None,
            left_region: false,
        }
    }

    fn estimate(&mut self) -> Pose {
        self.localiser.estimate(&self.robot, self.time)
    }

    /// Resolves and runs `operator` until it is over or `limit` simulated seconds pass;
    /// returns its status and how long it took.
    fn run(&mut self, operator: Operator, limit: Real) -> (Status, Real) {
        let pose = self.estimate();
        let goal = resolve_goal(&self.world, operator, &pose, self.robot.radius())
            .expect("a resolvable operator");
        self.executor
            .start_at(operator, goal, &pose, self.time)
            .expect("a valid start");
        let started = self.time;
        while self.time - started < limit {
            let status = self.tick();
            if status != Status::Running {
                return (status, self.time - started);
            }
        }
        (Status::Running, self.time - started)
    }

    fn tick(&mut self) -> Status {
        self.robot.sense(&self.world);
        let pose = self.estimate();
        let contacts = self.robot.contacts();
        let obs = Observation {
            proximity: self.robot.proximity(),
            layout: self.robot.sensor_layout(),
            pose,
            bumped: !contacts.is_empty(),
            bump_bearing: bump_bearing(contacts, &self.robot.pose()),
            time: self.time,
            dt: DT,
        };
        let step = self
            .executor
            .step(&obs, &mut self.rng)
            .expect("a good observation");
        self.robot
            .set_velocity(step.set_point)
            .expect("a finite set-point");
        self.robot.advance(DT, &self.world).expect("a good step");
        self.time += DT;
        for c in self.robot.contacts() {
            if let Surface::Furniture(f) = c.surface {
                let piece = &self.world.furniture()[f.index()];
                if piece.reflectivity >= 0.3 {
                    if at_corner(&piece.shape, c.point) {
                        self.corner_contacts += 1;
                    } else {
                        self.visible_furniture_contacts += 1;
                    }
                }
            }
        }
        if let Some(r) = self.keep_in {
            if !r.contains(&self.robot.pose().position()) {
                self.left_region = true;
            }
        }
        step.status
    }
}

#[test]
fn find_door_then_traverse_it_from_s4_into_s5() {
    let world = World::paper_office();
    let (d45, s4, s5) = (
        door(&world, "D4,5"),
        sector(&world, "S4"),
        sector(&world, "S5"),
    );
    let mut run = Run::new(world, Pose::new(12.0, 8.0, 0.3), 1);
    let (status, t_find) = run.run(Operator::FindDoor(d45), 300.0);
    assert_eq!(status, Status::Succeeded, "FindDoor after {t_find} s");
    let circle = run.world.door(d45).unwrap().circle;
    assert!(circle.contains(&run.robot.pose().position()));
    let (status, t_traverse) = run.run(Operator::TraverseDoor(d45, s5), 300.0);
    assert_eq!(
        status,
        Status::Succeeded,
        "TraverseDoor after {t_traverse} s"
    );
    let p = run.robot.pose().position();
    assert_eq!(run.world.sector_at(p), Some(s5), "in S5 at {p}");
    assert!(run.world.sector_at(p) != Some(s4));
    println!("FindDoor(D4,5) {t_find:.2} s, TraverseDoor(D4,5,S5) {t_traverse:.2} s");
}

#[test]
fn go_to_along_the_corridor_from_s5_to_s6() {
    let world = World::paper_office();
    let (s5, s6) = (sector(&world, "S5"), sector(&world, "S6"));
    let mut run = Run::new(world, Pose::new(13.5, 5.0, 1.0), 2);
    let (status, t) = run.run(Operator::GoTo(s5, s6), 300.0);
    assert_eq!(status, Status::Succeeded, "GoTo after {t} s");
    assert_eq!(run.world.sector_at(run.robot.pose().position()), Some(s6));
    println!("GoTo(S5,S6) {t:.2} s");
}

#[test]
fn a_closed_door_is_reported_closed() {
    let mut world = World::paper_office();
    let (d45, s5) = (door(&world, "D4,5"), sector(&world, "S5"));
    world.set_door_state(d45, DoorState::Closed).unwrap();
    let mut run = Run::new(world, Pose::new(12.0, 8.0, 0.3), 3);
    let (status, _) = run.run(Operator::FindDoor(d45), 300.0);
    assert_eq!(status, Status::Succeeded);
    let (status, t) = run.run(Operator::TraverseDoor(d45, s5), 300.0);
    assert_eq!(status, Status::Failed(Failure::DoorClosed), "after {t} s");
    assert!(t < 30.0, "reported within {t} s");
    // Still on the near side.
    assert!(run.robot.pose().y > 6.0);
    println!("TraverseDoor(D4,5,S5) at the closed door: DoorClosed after {t:.2} s");
}

#[test]
fn clean_s1_reaches_its_coverage_target_around_the_desk() {
    let world = World::paper_office();
    let s1 = sector(&world, "S1");
    let rect = world.sector(s1).unwrap().rect;
    let mut run = Run::new(world, Pose::new(2.5, 7.5, 0.4), 4);
    run.keep_in = Some(Rect::new(rect.min, rect.max).unwrap());
    let (status, t) = run.run(Operator::Clean(s1), 3600.0);
    let coverage = run.executor.coverage();
    assert_eq!(
        status,
        Status::Succeeded,
        "Clean after {t} s, estimate {coverage}"
    );
    assert!(coverage >= 0.9);
    assert!(t < run.executor.budget());
    assert_eq!(
        run.visible_furniture_contacts, 0,
        "touched a face of visible furniture"
    );
    // Corners are what the IR sensors see worst. Since a body a rounding error off a
    // wall slides along it instead of sticking (Patch::cast_disc's touch tolerance), it
    // more often slides along a face to its corner: over seeds 0-15 of this run the
    // corner contacts went from a median of 7.5 to 11.5 (this seed 6 -> 11).
    assert!(
        run.corner_contacts <= 15,
        "{} corner contacts",
        run.corner_contacts
    );
    assert!(!run.left_region, "left S1");
    println!(
        "Clean(S1) {t:.1} s (budget {:.0} s), coverage estimate {coverage:.3}, swept {:.3} of S1, {} steps touching a furniture corner",
        run.executor.budget(),
        run.executor.coverage_estimate().unwrap().swept_fraction(),
        run.corner_contacts
    );
}

#[test]
fn wait_stops_the_robot() {
    let world = World::paper_office();
    let (s5, s6) = (sector(&world, "S5"), sector(&world, "S6"));
    let mut run = Run::new(world, Pose::new(13.5, 5.0, std::f64::consts::PI), 5);
    let (status, _) = run.run(Operator::GoTo(s5, s6), 3.0);
    assert_eq!(status, Status::Running);
    assert!(
        run.robot.wheel_speeds().left > 0.05,
        "moving before the Wait"
    );
    let (status, t) = run.run(Operator::Wait, 10.0);
    assert_eq!(status, Status::Succeeded);
    assert!((t - 1.0).abs() < 2.0 * DT, "a Wait lasts its second: {t}");
    // Within the acceleration limit the wheels are stopped.
    for _ in 0..10 {
        run.tick();
    }
    let w = run.robot.wheel_speeds();
    assert!(w.left.abs() < 1e-9 && w.right.abs() < 1e-9, "{w:?}");
}

#[test]
fn same_seed_same_result() {
    let go = |seed| {
        let world = World::paper_office();
        let (d45, s5) = (door(&world, "D4,5"), sector(&world, "S5"));
        let mut run = Run::new(world, Pose::new(12.0, 8.0, 0.3), seed);
        let a = run.run(Operator::FindDoor(d45), 300.0);
        let b = run.run(Operator::TraverseDoor(d45, s5), 300.0);
        (a, b, run.robot.pose())
    };
    let first = go(11);
    assert_eq!(first, go(11));
    let ((s1, _), (s2, _), _) = first;
    assert_eq!((s1, s2), (Status::Succeeded, Status::Succeeded));
}
