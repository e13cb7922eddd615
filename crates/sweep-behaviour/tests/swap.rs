//! Behaviours and arbiters are swapped through sweep-core's traits: a behaviour written
//! here replaces a built-in one, and the fusion arbiter replaces fixed priority.

use rand::SeedableRng;
use rand_core::RngCore;
use sweep_behaviour::{Executor, ExecutorParams, Observation, Role, Status, WeightedFusion};
use sweep_core::{
    Behaviour, BehaviourPercept, CoveragePercept, CoverageStrategy, Goal, Operator, Point2, Pose,
    SectorId, VelocitySetPoint,
};

/// Goes to the goal in two legs, x first, then y (a user's own go-to-point).
#[derive(Debug, Default)]
struct Manhattan {
    calls: usize,
}

impl Behaviour for Manhattan {
    fn name(&self) -> &'static str {
        "manhattan"
    }
    fn reset(&mut self) {}
    fn opinion(
        &mut self,
        p: &BehaviourPercept<'_>,
        _: &mut dyn RngCore,
    ) -> Option<VelocitySetPoint> {
        self.calls += 1;
        let goal = p.goal.final_point()?;
        let here = p.pose.position();
        let d = goal - here;
        let heading = if d.x.abs() > 0.02 {
            if d.x > 0.0 { 0.0 } else { std::f64::consts::PI }
        } else if d.y > 0.0 {
            std::f64::consts::FRAC_PI_2
        } else {
            -std::f64::consts::FRAC_PI_2
        };
        let e = sweep_core::math::wrap_angle(heading - p.pose.theta);
        let v = if e.abs() < 0.1 {
            0.5 * p.max_speed
        } else {
            0.0
        };
        Some(VelocitySetPoint::new(v, (3.0 * e).clamp(-2.0, 2.0)))
    }
}

#[derive(Debug)]
struct Idle;

impl CoverageStrategy for Idle {
    fn name(&self) -> &'static str {
        "idle"
    }
    fn reset(&mut self) {}
    fn command(&mut self, _: &CoveragePercept<'_>, _: &mut dyn RngCore) -> VelocitySetPoint {
        VelocitySetPoint::STOP
    }
}

/// Runs a GoTo to (1, 1) on an ideal robot in open space; the path and the status.
fn run(ex: &mut Executor) -> (Vec<Pose>, Status) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let goal = Goal::Reach {
        waypoints: vec![Point2::new(1.0, 1.0)],
        tolerance: 0.05,
    };
    let mut pose = Pose::default();
    ex.start_at(Operator::GoTo(SectorId(0), SectorId(1)), goal, &pose, 0.0)
        .unwrap();
    let (dt, mut path) = (0.02, Vec::new());
    for k in 1..5000 {
        let obs = Observation {
            proximity: &[0; 8],
            layout: sweep_core::SensorLayout::empty(),
            pose,
            bumped: false,
            bump_bearing: None,
            time: f64::from(k) * dt,
            dt,
        };
        let step = ex.step(&obs, &mut rng).unwrap();
        if step.status != Status::Running {
            return (path, step.status);
        }
        let v = step.set_point;
        pose = Pose::new(pose.x, pose.y, pose.theta + v.angular * dt).advanced(v.linear * dt, 0.0);
        path.push(pose);
    }
    (path, Status::Running)
}

#[test]
fn a_user_behaviour_replaces_go_to_point() {
    let mut ex = Executor::new(ExecutorParams::khepera_ii(), Box::new(Idle)).unwrap();
    let old = ex
        .replace(Role::GoToPoint, Box::new(Manhattan::default()))
        .unwrap();
    assert_eq!(old.name(), "go to point");
    assert!(
        ex.behaviours()
            .any(|(r, n)| r == Role::GoToPoint && n == "manhattan")
    );
    let (path, status) = run(&mut ex);
    assert_eq!(status, Status::Succeeded);
    // Manhattan legs: the robot reached x = 1 while still near y = 0.
    assert!(
        path.iter()
            .any(|p| (p.x - 1.0).abs() < 0.03 && p.y.abs() < 0.03)
    );
}

#[test]
fn the_fusion_arbiter_swaps_in() {
    let mut ex = Executor::new(ExecutorParams::khepera_ii(), Box::new(Idle)).unwrap();
    let old = ex.set_arbiter(Box::new(WeightedFusion::default()));
    assert_eq!(old.name(), "fixed priority");
    let (_, status) = run(&mut ex);
    assert_eq!(status, Status::Succeeded);
}

#[test]
fn an_own_behaviour_list() {
    let behaviours: Vec<(Role, Box<dyn Behaviour>)> =
        vec![(Role::GoToPoint, Box::new(Manhattan::default()))];
    let mut ex = Executor::with_behaviours(
        ExecutorParams::khepera_ii(),
        behaviours,
        Box::new(sweep_behaviour::FixedPriority),
    )
    .unwrap();
    assert_eq!(run(&mut ex).1, Status::Succeeded);
    // A goal of the wrong kind is refused.
    assert!(
        ex.start(
            Operator::Wait,
            Goal::cover(
                sweep_core::Rect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)).unwrap()
            ),
            0.0
        )
        .is_err()
    );
}

/// A coverage strategy that turns left on the spot, or drives straight on.
#[derive(Debug)]
struct Constant(VelocitySetPoint);

impl CoverageStrategy for Constant {
    fn name(&self) -> &'static str {
        "constant"
    }
    fn reset(&mut self) {}
    fn command(&mut self, _: &CoveragePercept<'_>, _: &mut dyn RngCore) -> VelocitySetPoint {
        self.0
    }
}

/// One step of a `Clean` with a wall close ahead, read more on the left; the set-point
/// and the role that won.
fn step_at_a_wall(
    arbiter: Box<dyn sweep_core::Arbiter>,
    strategy: VelocitySetPoint,
) -> (VelocitySetPoint, Option<Role>) {
    let mut ex = Executor::new(ExecutorParams::khepera_ii(), Box::new(Constant(strategy))).unwrap();
    ex.set_arbiter(arbiter);
    let room = sweep_core::Rect::new(Point2::new(-1.0, -1.0), Point2::new(1.0, 1.0)).unwrap();
    ex.start_at(
        Operator::Clean(SectorId(0)),
        Goal::cover(room),
        &Pose::default(),
        0.0,
    )
    .unwrap();
    let layout = sweep_khepera::IrParams::khepera_ii().layout().unwrap();
    let obs = Observation {
        proximity: &[50, 300, 700, 700, 50, 50, 50, 50],
        layout: &layout,
        pose: Pose::default(),
        bumped: false,
        bump_bearing: None,
        time: 0.02,
        dt: 0.02,
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let step = ex.step(&obs, &mut rng).unwrap();
    (step.set_point, step.winner)
}

#[test]
fn turn_through_lets_the_strategy_choose_the_side_of_a_turn_on_the_spot() {
    let turn_left = VelocitySetPoint::new(0.0, 1.0);
    // the paper's arbiter: the emergency stop turns away from the left, to the right
    let (v, winner) = step_at_a_wall(Box::new(sweep_behaviour::FixedPriority), turn_left);
    assert_eq!(winner, Some(Role::AvoidCollision));
    assert!(v.linear == 0.0 && v.angular < 0.0, "{v:?}");
    // turns through: the strategy's own turn to the left
    let (v, winner) = step_at_a_wall(Box::new(sweep_behaviour::TurnThroughPriority), turn_left);
    assert_eq!((v, winner), (turn_left, Some(Role::Cover)));
    // forward motion toward the wall is still stopped
    let ahead = VelocitySetPoint::new(0.05, 0.0);
    let (v, winner) = step_at_a_wall(Box::new(sweep_behaviour::TurnThroughPriority), ahead);
    assert_eq!(winner, Some(Role::AvoidCollision));
    assert!(v.linear == 0.0 && v.angular < 0.0, "{v:?}");
}
