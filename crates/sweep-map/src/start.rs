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
    let mut candidates: Vec<usize> = (0..free.len())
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
