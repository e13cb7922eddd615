//! Distance-transform segmentation: threshold the distance to the nearest obstacle at
//! every level, and keep the level that splits the map into the most rooms of an
//! acceptable size; those grow back over the free space.

use super::common::finish;
use super::morphological::sweep_levels;
use super::{Crop, RoomParams, Segmentation, Segmenter, cell_area};
use crate::distance::squared_edt_to_walls;
use crate::error::Error;
use crate::grid::OccupancyGrid;

/// Distance-transform room segmentation (the survey's "distance" method).
///
/// # Examples
///
/// ```
/// use sweep_map::{DistanceSegmenter, FloorPlanGenerator, Segmenter};
/// let plan = FloorPlanGenerator::new(3).generate().unwrap();
/// let seg = DistanceSegmenter::default().segment(&plan.plain).unwrap();
/// assert!(seg.room_count >= 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct DistanceSegmenter {
    /// Room limits (areas of the thresholded parts).
    pub params: RoomParams,
}

impl Default for DistanceSegmenter {
    /// ipa_room_segmentation's limits: 0.35 m² to 163 m².
    fn default() -> Self {
        Self {
            params: RoomParams::new(0.35, 163.0, 1.5),
        }
    }
}

impl DistanceSegmenter {
    /// A segmenter with these limits.
    #[must_use]
    pub fn new(params: RoomParams) -> Self {
        Self { params }
    }
}

impl Segmenter for DistanceSegmenter {
    fn name(&self) -> &'static str {
        "distance"
    }

    fn segment(&self, grid: &OccupancyGrid) -> Result<Segmentation, Error> {
        self.params.check()?;
        let (crop, free) = Crop::of(grid);
        let (w, h) = (crop.width, crop.height);
        let (d2, _) = squared_edt_to_walls(&free, w, h, false);
        // Distance in whole cells (level k keeps the cells farther than k).
        let depth: Vec<u16> = d2
            .iter()
            .map(|&d| {
                if d.is_finite() {
                    d.sqrt().min(65_000.0) as u16
                } else {
                    65_000
                }
            })
            .collect();
        let a = cell_area(grid);
        let (lo, hi) = (self.params.min_room_area / a, self.params.max_room_area / a);
        let all: Vec<usize> = (0..free.len()).filter(|&i| free[i]).collect();
        // First pass: count the rooms at every level.
        let mut counts: Vec<usize> = Vec::new();
        let mut scratch = depth.clone();
        let mut active = all.clone();
        sweep_levels(&mut scratch, &mut active, w, h, |level, cells| {
            let n = cells.len() as f64;
            let level = level as usize;
            if counts.len() <= level {
                counts.resize(level + 1, 0);
            }
            if n >= lo && n <= hi {
                counts[level] += 1;
            }
            false
        });
        let best = counts
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(&a.0)))
            .map_or(1, |(l, _)| l);
        // Second pass: take the rooms of the best level.
        let mut labels = vec![0u32; free.len()];
        let mut next = 1u32;
        let mut scratch = depth;
        let mut active = all;
        sweep_levels(&mut scratch, &mut active, w, h, |level, cells| {
            let n = cells.len() as f64;
            if level as usize == best && n >= lo && n <= hi {
                for &i in cells {
                    labels[i] = next;
                }
                next += 1;
            }
            level as usize >= best
        });
        let min_cells = (self.params.min_room_area / a).ceil() as usize;
        Ok(crop.expand(&finish(labels, &free, w, h, min_cells)))
    }
}
