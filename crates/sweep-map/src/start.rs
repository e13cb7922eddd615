//! Free start poses for a team of robots on a grid.

use crate::error::Error;
use crate::grid::OccupancyGrid;
use crate::segment::components;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sweep_core::{Geometry, Pose, Real};

/// The most candidate cells farthest-point sampling looks at.
const CAP: usize = 50_000;

/// `count` poses where a disc of `radius` meters is free in `geometry`, spread over the
/// largest connected free region of `grid` (farthest-point sampling from a seeded first
/// pick), no two closer than `2 · radius` plus one cell, with seeded headings. Pass the
/// grid itself as `geometry`, or a segmented map built on it (closed doors count).
///
/// The poses are first drawn among the cells with [`START_CLEARANCE_RADII`] times `radius` of
/// clearance, so that a robot starts where it can turn and drive off: farthest-point
/// sampling favours the map's extremities, and on `office_e` (furnished) it put a robot
/// in a pocket a body's width wide that it never left. Only when `count` poses do not
/// fit so are they drawn among every cell where the disc is free.
///
/// # Errors
///
/// [`Error::InvalidParameter`] for a radius that is not finite and > 0;
/// [`Error::NotEnoughSpace`] when fewer than `count` such poses fit.
///
/// # Examples
///
/// ```
/// use sweep_map::{FloorPlanGenerator, free_start_poses};
/// use sweep_core::Geometry;
/// let plan = FloorPlanGenerator::new(2).generate().unwrap();
/// let poses = free_start_poses(&plan.plain, &plan.plain, 3, 0.035, 9).unwrap();
/// assert_eq!(poses.len(), 3);
/// assert!(poses.iter().all(|p| plan.plain.disc_is_free(p.position(), 0.035)));
/// ```
pub fn free_start_poses(
    grid: &OccupancyGrid,
    geometry: &impl Geometry,
    count: usize,
    radius: Real,
    seed: u64,
) -> Result<Vec<Pose>, Error> {
    if !(radius.is_finite() && radius > 0.0) {
        return Err(Error::parameter(
            "radius",
            format!("must be finite and > 0, got {radius}"),
        ));
    }
    if count == 0 {
        return Ok(Vec::new());
    }
    let (w, h) = (grid.width(), grid.height());
    let free = grid.free_mask();
    let (comp, sizes) = components(&free, w, h, false);
    let Some((biggest, _)) = sizes
        .iter()
        .enumerate()
        .skip(1)
        .max_by_key(|&(k, &s)| (s, std::cmp::Reverse(k)))
    else {
        return Err(Error::NotEnoughSpace("the map has no free cell".into()));
    };
    let clearance = grid.clearance();
    let need = (radius / grid.resolution()) as f32;
    let roomy = spread(
        grid,
        geometry,
        (&comp, biggest),
        (clearance, need * START_CLEARANCE_RADII as f32),
        (count, radius, seed),
    );
    match roomy {
        Ok(poses) => Ok(poses),
        Err(_) => spread(
            grid,
            geometry,
            (&comp, biggest),
            (clearance, need),
            (count, radius, seed),
        ),
    }
}

/// Start poses are first drawn where the clearance is this many radii.
pub const START_CLEARANCE_RADII: Real = 2.0;

/// Farthest-point sampling of `count` poses over the cells of component `biggest` with
/// more than `need` cells of clearance where the disc is free.
fn spread(
    grid: &OccupancyGrid,
    geometry: &impl Geometry,
    (comp, biggest): (&[u32], usize),
    (clearance, need): (&[f32], f32),
    (count, radius, seed): (usize, Real, u64),
) -> Result<Vec<Pose>, Error> {
    let w = grid.width();
    let mut candidates: Vec<usize> = (0..comp.len())
        .filter(|&i| comp[i] as usize == biggest && clearance[i] > need)
        .filter(|&i| geometry.disc_is_free(grid.cell_centre(i % w, i / w), radius))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // Keep the work bounded on huge maps: a seeded subsample of at most CAP cells.
    if candidates.len() > CAP {
        for k in 0..CAP {
            let j = rng.random_range(k..candidates.len());
            candidates.swap(k, j);
        }
        candidates.truncate(CAP);
        candidates.sort_unstable();
    }
    if candidates.is_empty() {
        return Err(Error::NotEnoughSpace(format!(
            "no free place for a disc of radius {radius} m"
        )));
    }
    let points: Vec<_> = candidates
        .iter()
        .map(|&i| grid.cell_centre(i % w, i / w))
        .collect();
    let mut nearest = vec![Real::INFINITY; points.len()];
    let mut chosen = vec![rng.random_range(0..points.len())];
    let min_gap = 2.0 * radius + grid.resolution();
    while chosen.len() < count {
        let last = points[chosen[chosen.len() - 1]];
        for (k, p) in points.iter().enumerate() {
            nearest[k] = nearest[k].min(sweep_core::nalgebra::distance(p, &last));
        }
        let (k, &d) = nearest
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)))
            .unwrap_or((0, &0.0));
        if d < min_gap {
            return Err(Error::NotEnoughSpace(format!(
                "only {} of {count} robots of radius {radius} m fit",
                chosen.len()
            )));
        }
        chosen.push(k);
    }
    Ok(chosen
        .into_iter()
        .map(|k| {
            Pose::new(
                points[k].x,
                points[k].y,
                rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
            )
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Cell;
    use sweep_core::Point2;

    /// A 4 × 2 m room (cells 10..90 × 10..50 of a 100 × 60 grid at 5 cm) and, when
    /// `slot`, a dead-end slot 0.3 m wide and 0.45 m long off its left wall.
    fn room(slot: bool) -> OccupancyGrid {
        let (w, h) = (100, 60);
        let cells = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                let in_room = (10..90).contains(&x) && (10..50).contains(&y);
                let in_slot = slot && (1..10).contains(&x) && (27..33).contains(&y);
                if in_room || in_slot {
                    Cell::Free
                } else {
                    Cell::Occupied
                }
            })
            .collect();
        OccupancyGrid::from_cells(w, h, 0.05, Point2::origin(), cells).unwrap()
    }

    #[test]
    fn robots_start_where_they_can_turn_not_in_a_dead_end_slot() {
        let grid = room(true);
        let radius = 0.12;
        // the slot holds the disc: only the clearance keeps the poses out of it
        assert!(grid.disc_is_free(Point2::new(0.2, 1.5), radius));
        for seed in 0..20 {
            let poses = free_start_poses(&grid, &grid, 3, radius, seed).unwrap();
            assert_eq!(poses.len(), 3);
            for p in &poses {
                assert!(p.x > 0.5, "seed {seed}: {p:?} in the slot");
                // clearance is to cell centres: half a cell more than to their edges
                let room = START_CLEARANCE_RADII * radius - 0.5 * grid.resolution();
                assert!(grid.disc_is_free(p.position(), room), "seed {seed}: {p:?}");
            }
        }
        let same = free_start_poses(&grid, &grid, 3, radius, 7).unwrap();
        assert_eq!(same, free_start_poses(&grid, &grid, 3, radius, 7).unwrap());
    }

    #[test]
    fn without_room_to_turn_robots_start_where_they_fit() {
        let grid = room(false);
        // 2 m high: a disc of 0.45 m has no START_CLEARANCE_RADII room, but fits
        let poses = free_start_poses(&grid, &grid, 2, 0.45, 3).unwrap();
        assert_eq!(poses.len(), 2);
        assert!(poses.iter().all(|p| grid.disc_is_free(p.position(), 0.45)));
        assert!(matches!(
            free_start_poses(&grid, &grid, 2, 1.2, 3),
            Err(Error::NotEnoughSpace(_))
        ));
    }
}
