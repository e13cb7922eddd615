//! Unit tests of the coverage estimate, and its incremental bookkeeping against the
//! flood fill from scratch it replaced.

use super::*;
use proptest::prelude::*;

#[test]
fn a_gap_narrower_than_the_robot_is_left_out() {
    // A 2 × 1 m room, footprint radius 0.1; an obstacle wall at x = 1.5 from y = 0.15
    // up, leaving a 0.15 m slot at the bottom (narrower than the 0.2 m robot).
    let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 1.0)).unwrap();
    let mut e = CoverageEstimate::new(room, 0.05, 0.1).unwrap();
    for k in 0..17 {
        e.mark_occupied(Point2::new(1.51, 0.175 + 0.05 * f64::from(k)));
    }
    // Sweep the left part in rows.
    for k in 0..9 {
        let y = 0.1 + 0.1 * f64::from(k);
        e.sweep(Point2::new(0.1, y), Point2::new(1.35, y));
    }
    let c = e.coverage(Point2::new(0.5, 0.5));
    assert!(c > 0.95, "{c}");
    assert!(e.swept_fraction() < 0.75);
}

#[test]
fn a_pose_against_the_boundary_still_sees_the_whole_room() {
    // A noisy pose estimate puts the centre closer to the wall than the body allows.
    let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 2.0)).unwrap();
    let mut e = CoverageEstimate::new(room, 0.05, 0.17).unwrap();
    e.sweep(Point2::new(1.0, 1.0), Point2::new(1.95, 1.0));
    let c = e.coverage(Point2::new(1.95, 1.0));
    assert!(c < 0.3, "a stripe is not the whole room: {c}");
}

#[test]
fn swept_cells_are_free() {
    let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)).unwrap();
    let mut e = CoverageEstimate::new(room, 0.1, 0.1).unwrap();
    e.mark_occupied(Point2::new(0.55, 0.55));
    assert_eq!(e.occupied_cells(), 1);
    e.sweep(Point2::new(0.5, 0.5), Point2::new(0.6, 0.6));
    assert_eq!(e.occupied_cells(), 0);
    assert!(e.grid.near_obstacle.iter().all(|&n| n == 0));
}

#[test]
fn cells_outside_the_sector_never_count() {
    // A 2 × 1 m box whose sector is an L: the top-right 1 × 0.5 m is another room.
    let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 1.0)).unwrap();
    let inside = (0..200).map(|k| !(k % 20 >= 10 && k / 20 >= 5)).collect();
    let l = CellMask::new(Point2::new(0.0, 0.0), 0.1, 20, 10, inside).unwrap();
    let mut masked = CoverageEstimate::within(room, Arc::new(l), 0.05, 0.1).unwrap();
    let mut whole = CoverageEstimate::new(room, 0.05, 0.1).unwrap();
    // Sweep the L (and, on the way, a stripe of the other room).
    for e in [&mut masked, &mut whole] {
        for k in 0..9 {
            let y = 0.1 + 0.1 * f64::from(k);
            let x1 = if y < 0.45 { 1.9 } else { 0.9 };
            e.sweep(Point2::new(0.1, y), Point2::new(x1, y));
        }
        e.sweep(Point2::new(1.5, 0.7), Point2::new(1.6, 0.7));
    }
    let c = masked.coverage(Point2::new(0.5, 0.5));
    assert!(c > 0.95, "the L is covered: {c}");
    let w = whole.coverage(Point2::new(0.5, 0.5));
    assert!(w < 0.85, "in the whole box the other room is left: {w}");
}

#[test]
fn bad_sizes_are_errors() {
    let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)).unwrap();
    assert!(CoverageEstimate::new(room, 0.0, 0.1).is_err());
    assert!(CoverageEstimate::new(room, f64::NAN, 0.1).is_err());
    assert!(CoverageEstimate::new(room, 1e-5, 0.1).is_err());
}

/// The coverage as it was computed before the bookkeeping: a flood fill of the whole
/// region from scratch (the nearest free cell to the robot and every swept free cell),
/// grown by the footprint, written out again independently of `reach.rs`.
fn from_scratch(e: &CoverageEstimate, from: Point2) -> Real {
    let Some(start) = e.index_of(from) else {
        return e.swept_fraction();
    };
    let g = &e.grid;
    let (nx, ny) = (g.nx, g.ny);
    let free = |k: usize| g.near_obstacle[k] == 0 && !g.near_boundary[k];
    let steps = |k: usize| {
        let (i, j) = (k % nx, k / nx);
        [
            (i > 0).then(|| k - 1),
            (i + 1 < nx).then(|| k + 1),
            (j > 0).then(|| k - nx),
            (j + 1 < ny).then(|| k + nx),
        ]
    };
    // The seed: breadth first over all cells to the nearest free one.
    let mut seen = vec![false; g.len()];
    let mut queue = vec![start];
    seen[start] = true;
    let mut seed = free(start).then_some(start);
    let mut head = 0;
    while seed.is_none() && head < queue.len() {
        let k = queue[head];
        head += 1;
        for n in steps(k).into_iter().flatten() {
            if seed.is_none() && !seen[n] {
                if free(n) {
                    seed = Some(n);
                }
                seen[n] = true;
                queue.push(n);
            }
        }
    }
    let seed = seed.unwrap_or(start);
    let mut reached = vec![false; g.len()];
    reached[seed] = true;
    let mut queue = vec![seed];
    for (k, &c) in g.cells.iter().enumerate() {
        if c == COVERED && !reached[k] && free(k) {
            reached[k] = true;
            queue.push(k);
        }
    }
    let mut head = 0;
    while head < queue.len() {
        let k = queue[head];
        head += 1;
        for n in steps(k).into_iter().flatten() {
            if !reached[n] && free(n) {
                reached[n] = true;
                queue.push(n);
            }
        }
    }
    let mut coverable = vec![false; g.len()];
    for &k in &queue {
        let (i, j) = (k % nx, k / nx);
        for &(di, dj) in &g.stencil {
            let a = i.checked_add_signed(di as isize).filter(|&a| a < nx);
            let b = j.checked_add_signed(dj as isize).filter(|&b| b < ny);
            if let (Some(a), Some(b)) = (a, b) {
                coverable[b * nx + a] = true;
            }
        }
    }
    let inside = |k: usize| g.outside.is_empty() || !g.outside[k];
    let total = (0..g.len())
        .filter(|&k| inside(k) && (coverable[k] || g.cells[k] == COVERED))
        .count();
    let swept = (0..g.len())
        .filter(|&k| inside(k) && g.cells[k] == COVERED)
        .count();
    if total == 0 {
        0.0
    } else {
        swept as Real / total as Real
    }
}

/// What the robot does next in a random mission.
#[derive(Debug, Clone)]
enum Act {
    /// Drive by this much (in meters), sweeping.
    Drive(Real, Real),
    /// The pose estimate jumps here (fractions of the region), sweeping nothing.
    Jump(Real, Real),
    /// A sensor sees an obstacle at this bearing (in radians) and distance (in radii).
    See(Real, Real),
    /// An obstacle mark here (fractions of the region; may be outside it).
    Mark(Real, Real),
    /// Ask for the coverage from where the robot is.
    Ask,
    /// Ask for the coverage from here (fractions of the region; may be outside it).
    AskAt(Real, Real),
}

fn act() -> impl Strategy<Value = Act> {
    prop_oneof![
        6 => (-0.3f64..0.3, -0.3f64..0.3).prop_map(|(x, y)| Act::Drive(x, y)),
        1 => (0.0f64..1.0, 0.0f64..1.0).prop_map(|(x, y)| Act::Jump(x, y)),
        6 => (-3.2f64..3.2, 0.9f64..2.5).prop_map(|(b, d)| Act::See(b, d)),
        2 => (-0.1f64..1.1, -0.1f64..1.1).prop_map(|(x, y)| Act::Mark(x, y)),
        3 => Just(Act::Ask),
        1 => (-0.1f64..1.1, -0.1f64..1.1).prop_map(|(x, y)| Act::AskAt(x, y)),
    ]
}

/// A region (width, height in meters), a cell size and radius (in meters), whether the
/// sector is only part of it (a random mask of 0.25 m cells, from the seed), and what
/// the robot does.
fn mission() -> impl Strategy<Value = (Real, Real, Real, Real, Option<u64>, Vec<Act>)> {
    (0.2f64..2.0, 0.2f64..2.0, 0.05f64..0.12, 0.5f64..3.0).prop_flat_map(|(w, h, cell, radii)| {
        (
            Just(w),
            Just(h),
            Just(cell),
            Just(cell * radii),
            proptest::option::of(any::<u64>()),
            proptest::collection::vec(act(), 1..300),
        )
    })
}

/// Plays `acts` on `e`, comparing every answer with the flood from scratch.
fn play(e: &mut CoverageEstimate, acts: &[Act]) -> Result<(), TestCaseError> {
    let r = *e.region();
    let at = |x: Real, y: Real| {
        Point2::new(
            r.min.x + x * (r.max.x - r.min.x),
            r.min.y + y * (r.max.y - r.min.y),
        )
    };
    let radius = e.radius;
    let mut here = at(0.5, 0.5);
    e.sweep(here, here);
    for a in acts {
        match *a {
            Act::Drive(dx, dy) => {
                let next = Point2::new(here.x + dx, here.y + dy);
                e.sweep(here, next);
                here = next;
            }
            Act::Jump(x, y) => here = at(x, y),
            Act::See(b, d) => {
                e.mark_occupied(Point2::new(
                    here.x + d * radius * b.cos(),
                    here.y + d * radius * b.sin(),
                ));
            }
            Act::Mark(x, y) => e.mark_occupied(at(x, y)),
            Act::Ask | Act::AskAt(..) => {
                let p = match *a {
                    Act::AskAt(x, y) => at(x, y),
                    _ => here,
                };
                let want = from_scratch(e, p);
                let got = e.coverage(p);
                prop_assert_eq!(
                    got.to_bits(),
                    want.to_bits(),
                    "at {:?}: {} vs {}",
                    p,
                    got,
                    want
                );
            }
        }
    }
    let want = from_scratch(e, here);
    prop_assert_eq!(e.coverage(here).to_bits(), want.to_bits());
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: proptest::test_runner::RngSeed::Fixed(18),
        ..ProptestConfig::default()
    })]

    #[test]
    fn kept_up_to_date_it_equals_the_flood_from_scratch(
        (w, h, cell, radius, mask, acts) in mission()
    ) {
        let region = Rect::new(Point2::new(0.3, -0.2), Point2::new(0.3 + w, -0.2 + h)).unwrap();
        let mut e = match mask {
            None => CoverageEstimate::new(region, cell, radius).unwrap(),
            Some(bits) => {
                let (mx, my) = ((w / 0.25).ceil() as usize, (h / 0.25).ceil() as usize);
                // Mostly inside, with a few cells of other rooms.
                let inside = (0..mx * my).map(|k| (bits >> (k % 61)) & 7 != 0).collect();
                let m = CellMask::new(region.min, 0.25, mx, my, inside).unwrap();
                CoverageEstimate::within(region, Arc::new(m), cell, radius).unwrap()
            }
        };
        play(&mut e, &acts)?;
    }
}

#[test]
fn more_changes_than_cells_rebuild_from_scratch() {
    // Every cell marked, then the whole room swept without asking: the queued changes
    // outgrow the grid and the next answer rebuilds.
    let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)).unwrap();
    let mut e = CoverageEstimate::new(room, 0.05, 0.1).unwrap();
    e.sweep(Point2::new(0.5, 0.5), Point2::new(0.5, 0.5));
    assert_eq!(
        e.coverage(Point2::new(0.5, 0.5)).to_bits(),
        from_scratch(&e, Point2::new(0.5, 0.5)).to_bits()
    );
    for k in 0..400 {
        e.mark_occupied(Point2::new(
            0.025 + 0.05 * f64::from(k % 20),
            0.025 + 0.05 * f64::from(k / 20),
        ));
    }
    for k in 0..10 {
        let y = 0.05 + 0.1 * f64::from(k);
        e.sweep(Point2::new(0.0, y), Point2::new(1.0, y));
    }
    assert!(e.reach.is_stale());
    let p = Point2::new(0.3, 0.3);
    let want = from_scratch(&e, p);
    assert_eq!(e.coverage(p).to_bits(), want.to_bits());
    assert!(!e.reach.is_stale());
    assert_eq!(want, 1.0);
}

#[test]
fn a_seal_cuts_the_unswept_part_off() {
    // A 2 × 1 m room swept on its left; marks across x = 1 seal off the right half, then
    // a sweep through the seal opens it again.
    let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 1.0)).unwrap();
    let mut e = CoverageEstimate::new(room, 0.05, 0.1).unwrap();
    for k in 0..9 {
        let y = 0.1 + 0.1 * f64::from(k);
        e.sweep(Point2::new(0.1, y), Point2::new(0.8, y));
    }
    let p = Point2::new(0.5, 0.5);
    let open = e.coverage(p);
    for k in 0..20 {
        e.mark_occupied(Point2::new(1.01, 0.025 + 0.05 * f64::from(k)));
    }
    let sealed = e.coverage(p);
    assert_eq!(sealed.to_bits(), from_scratch(&e, p).to_bits());
    assert!(sealed > 0.9 && open < 0.5, "{open} then {sealed}");
    // From the far side, the far side counts again.
    let far = Point2::new(1.6, 0.5);
    assert_eq!(e.coverage(far).to_bits(), from_scratch(&e, far).to_bits());
    assert!(e.coverage(far) < 0.5);
    e.sweep(Point2::new(0.8, 0.5), Point2::new(1.3, 0.5));
    let reopened = e.coverage(p);
    assert_eq!(reopened.to_bits(), from_scratch(&e, p).to_bits());
    assert!(reopened < 0.6, "{reopened}");
}
