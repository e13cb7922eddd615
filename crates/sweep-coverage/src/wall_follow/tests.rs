use super::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;
use sweep_core::{CoveragePercept, CoverageStrategy};

use crate::motion::{spoiled, test_percept as percept};

#[test]
fn a_wall_ahead_makes_it_turn_away_from_the_following_side() {
    let mut f = WallFollow::default();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let clear = [0u16; 8];
    let pose = Pose::default();
    assert_eq!(f.command(&percept(&clear, pose), &mut rng).linear, 0.08);
    let ahead = [100, 280, 600, 600, 270, 80, 0, 0];
    let v = f.command(&percept(&ahead, pose), &mut rng);
    assert_eq!(v.linear, 0.0);
    assert!(v.angular > 0.0, "right-hand wall: turns left");
    let mut left = WallFollow::new(WallFollowParams {
        side: WallSide::Left,
        ..WallFollowParams::default()
    })
    .unwrap();
    left.command(&percept(&clear, pose), &mut rng);
    assert!(left.command(&percept(&ahead, pose), &mut rng).angular < 0.0);
}

#[test]
fn the_controller_steers_toward_a_far_wall_and_away_from_a_near_one() {
    let mut f = WallFollow::default();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let clear = [0u16; 8];
    f.command(&percept(&clear, Pose::default()), &mut rng);
    // Right wall about 7 mm away (readings from the simulated Khepera): too close.
    let near = [0, 0, 0, 0, 200, 550, 0, 0];
    let v = f.command(&percept(&near, Pose::default()), &mut rng);
    assert!(v.linear > 0.0 && v.angular > 0.0, "{v:?}");
    // Touching: turns away in place.
    let touching = [0, 0, 0, 0, 300, 1000, 0, 0];
    let v = f.command(&percept(&touching, Pose::default()), &mut rng);
    assert!(v.linear == 0.0 && v.angular > 0.0, "{v:?}");
    // 20 mm away: too far, steer right.
    let far = [0, 0, 0, 0, 122, 252, 0, 0];
    let mut v = f.command(&percept(&far, Pose::default()), &mut rng);
    for _ in 0..5 {
        v = f.command(&percept(&far, Pose::default()), &mut rng);
    }
    assert!(v.linear > 0.0 && v.angular < 0.0, "{v:?}");
}

#[test]
fn a_wall_ending_ahead_is_not_turned_toward_and_a_corner_ahead_is_turned_from() {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let clear = [0u16; 8];
    let start = |f: &mut WallFollow, rng: &mut ChaCha8Rng| {
        f.command(&percept(&clear, Pose::default()), rng);
        f.command(
            &percept(&[0, 0, 0, 0, 178, 441, 0, 0], Pose::default()),
            rng,
        );
        assert!(f.is_following());
    };
    // The wall 20 mm away along its length (diagonal 122): steer toward it.
    let mut f = WallFollow::default();
    start(&mut f, &mut rng);
    let mut v = VelocitySetPoint::STOP;
    for _ in 0..30 {
        v = f.command(
            &percept(&[0, 0, 0, 0, 122, 252, 0, 0], Pose::default()),
            &mut rng,
        );
    }
    assert!(v.linear > 0.0 && v.angular < 0.0, "{v:?}");
    // The same side reading with the diagonal blind (the wall ends ahead): straight.
    let mut f = WallFollow::default();
    start(&mut f, &mut rng);
    for _ in 0..30 {
        v = f.command(
            &percept(&[0, 0, 0, 0, 20, 252, 0, 0], Pose::default()),
            &mut rng,
        );
    }
    assert!(v.linear > 0.0 && v.angular == 0.0, "{v:?}");
    // A corner ahead beside the body on the diagonal: turn away (left) in place.
    let mut f = WallFollow::default();
    start(&mut f, &mut rng);
    let v = f.command(
        &percept(&[0, 0, 0, 0, 350, 200, 0, 0], Pose::default()),
        &mut rng,
    );
    assert!(v.linear == 0.0 && v.angular > 0.0, "{v:?}");
    assert!(f.is_following());
}

#[test]
fn a_bump_while_following_turns_away_until_it_clears() {
    let mut f = WallFollow::default();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let clear = [0u16; 8];
    let wall = [0, 0, 0, 0, 178, 441, 0, 0];
    f.command(&percept(&clear, Pose::default()), &mut rng);
    f.command(&percept(&wall, Pose::default()), &mut rng);
    let mut bumped = percept(&wall, Pose::default());
    bumped.bumped = true;
    // Front clear and the side reading steady: it used to fall back to following
    // and stop on the spot, pressed against a corner beside it.
    for _ in 0..3 {
        let v = f.command(&bumped, &mut rng);
        assert!(v.linear == 0.0 && v.angular > 0.0, "{v:?}");
    }
    let v = f.command(&percept(&wall, Pose::default()), &mut rng);
    assert!(v.linear > 0.0, "{v:?}");
}

/// Drives the follower round a lap on synthetic percepts: the right wall at the
/// target all the way, the odometry on a circle that turns left, a full turn.
#[test]
fn a_lap_round_a_room_starts_an_offset_lap_and_one_round_furniture_leaves() {
    for (turn_sign, expect_offset) in [(1.0, true), (-1.0, false)] {
        let mut f = WallFollow::default();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let clear = [0u16; 8];
        let wall = [0, 0, 0, 0, 178, 441, 0, 0];
        f.command(&percept(&clear, Pose::default()), &mut rng);
        let radius = 0.2;
        let mut saw_offset = false;
        let mut saw_leave = false;
        for k in 0..3_000 {
            let a = f64::from(k) * 0.004 * turn_sign;
            let pose = Pose::new(
                radius * a.sin() * turn_sign,
                radius * (1.0 - a.cos()) * turn_sign,
                a,
            );
            f.command(&percept(&wall, pose), &mut rng);
            saw_offset |= matches!(f.mode, Mode::Offset { .. });
            saw_leave |= matches!(f.mode, Mode::Leave(_));
            if saw_offset || saw_leave {
                break;
            }
        }
        assert_eq!(saw_offset, expect_offset);
        assert_eq!(saw_leave, !expect_offset);
    }
}

#[test]
fn an_arc_that_finds_no_wall_ends_in_a_straight_search() {
    let mut f = WallFollow::default();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let clear = [0u16; 8];
    let wall = [0, 0, 0, 0, 178, 441, 0, 0];
    let mut pose = Pose::default();
    f.command(&percept(&clear, pose), &mut rng);
    f.command(&percept(&wall, pose), &mut rng);
    assert!(f.is_following());
    // The wall vanishes: advance, arc right, then after 3π/2 go straight.
    let mut straight_after_arc = false;
    let mut arced = 0.0;
    for _ in 0..5_000 {
        let v = f.command(&percept(&clear, pose), &mut rng);
        pose.theta += v.angular * 0.01;
        pose = pose.advanced(v.linear * 0.01, 0.0);
        if v.angular < 0.0 {
            arced += -v.angular * 0.01;
        }
        if arced > PI && v.angular == 0.0 {
            straight_after_arc = true;
            break;
        }
    }
    assert!(straight_after_arc);
    assert!(arced < TAU, "{arced}");
}

#[test]
fn the_offset_path_is_shifted_inward_and_loses_its_corner_loops() {
    let mut f = WallFollow::default();
    // A square lap, counter-clockwise (right-hand wall outside), 10 mm steps,
    // turning in place at the corners.
    let mut path = Vec::new();
    let mut pose = Pose::default();
    for _ in 0..4 {
        for _ in 0..30 {
            path.push(pose);
            pose = pose.advanced(0.01, 0.0);
        }
        for k in 0..9 {
            path.push(Pose::new(
                pose.x,
                pose.y,
                pose.theta + f64::from(k) * 0.1745,
            ));
        }
        pose = Pose::new(pose.x, pose.y, pose.theta + FRAC_PI_2);
    }
    f.lap.path = path;
    let inner = f.offset_path(1);
    assert!(!inner.is_empty());
    for q in &inner {
        // Inside the square, at least 0.9 lanes from each side.
        assert!(
            q.x > 0.058 && q.x < 0.3 - 0.058 && q.y > 0.058 && q.y < 0.3 - 0.058,
            "{q:?}"
        );
    }
}

#[test]
fn a_narrowing_way_is_an_inside_corner_turned_until_the_other_side_is_behind() {
    let mut f = WallFollow::default();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let clear = [0u16; 8];
    let wall = [0, 0, 0, 0, 178, 441, 0, 0];
    let pose = Pose::default();
    f.command(&percept(&clear, pose), &mut rng);
    f.command(&percept(&wall, pose), &mut rng);
    assert!(f.is_following());
    // Something close on the left too, nothing ahead: the gap is too narrow.
    let narrow = [700, 450, 0, 0, 178, 441, 0, 0];
    let v = f.command(&percept(&narrow, pose), &mut rng);
    assert!(f.is_turning_at_wall());
    assert!(
        v.linear == 0.0 && v.angular > 0.0,
        "turns left, away from the wall: {v:?}"
    );
    // Turning on while the left diagonal still sees it ...
    let turning = [100, 300, 100, 0, 178, 441, 0, 0];
    assert!(f.command(&percept(&turning, pose), &mut rng).angular > 0.0);
    assert!(f.is_turning_at_wall());
    // ... and following once it is behind (on the right, the side followed).
    f.command(&percept(&wall, pose), &mut rng);
    assert!(f.is_following());
}

#[test]
fn going_round_the_same_cells_breaks_out_with_a_random_turn_and_a_drive() {
    let mut f = WallFollow::default();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let clear = [0u16; 8];
    let wall = [0, 0, 0, 0, 178, 441, 0, 0];
    f.command(&percept(&clear, Pose::default()), &mut rng);
    // Round a 3 cm circle with the wall on the right, on odometry: the lap is too
    // short to close, so only the breakout ends it.
    let mut broke_out = None;
    for k in 0..1_000 {
        let a = f64::from(k) * 0.05;
        let pose = Pose::new(0.03 * a.sin(), 0.03 * (1.0 - a.cos()), a);
        let p = CoveragePercept {
            time: f64::from(k) * 0.01,
            ..percept(&wall, pose)
        };
        f.command(&p, &mut rng);
        if f.is_breaking_out() {
            broke_out = Some(p.time);
            break;
        }
    }
    let t = broke_out.expect("a breakout");
    assert!((5.0..6.3).contains(&t), "{t}");
    // It turns in place, then drives straight, then looks for a wall.
    let mut pose = Pose::default();
    let mut phases: Vec<&str> = Vec::new();
    for k in 0..2_000 {
        let p = CoveragePercept {
            time: 6.0 + f64::from(k) * 0.01,
            ..percept(&clear, pose)
        };
        let v = f.command(&p, &mut rng);
        let phase = match (f.is_breaking_out(), v.linear == 0.0) {
            (true, true) => "turn",
            (true, false) => "drive",
            (false, _) => "seek",
        };
        if phases.last() != Some(&phase) {
            phases.push(phase);
        }
        pose =
            Pose::new(pose.x, pose.y, pose.theta + v.angular * 0.01).advanced(v.linear * 0.01, 0.0);
    }
    assert_eq!(phases, ["turn", "drive", "seek"]);
    let params = WallFollowParams::default();
    assert!(
        WallFollow::new(WallFollowParams {
            breakout_cell: 0.0,
            ..params
        })
        .is_err()
    );
}

#[test]
fn bad_parameters_are_refused() {
    for p in spoiled::<WallFollowParams>(&[
        |p| p.speed = 0.0,
        |p| p.target = 100,
        |p| p.leave_turn_max = 0.1,
        |p| p.kd = f64::NAN,
    ]) {
        assert!(matches!(
            WallFollow::new(p),
            Err(Error::InvalidParameter(_))
        ));
    }
}
