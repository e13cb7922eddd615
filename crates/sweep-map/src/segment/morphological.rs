//! Morphological segmentation: erode the free space step by step; a part that comes
//! apart with an area within the room limits is a room, and is taken out; at the end
//! the rooms grow back over the free space.

use super::common::{finish, for_neighbours};
use super::{Crop, RoomParams, Segmentation, Segmenter, cell_area};
use crate::distance::chessboard;
use crate::error::Error;
use crate::grid::OccupancyGrid;

/// Erosion-based room segmentation (the survey's "morphological" method).
///
/// # Examples
///
/// ```
/// use sweep_map::{FloorPlanGenerator, MorphologicalSegmenter, Segmenter};
/// let plan = FloorPlanGenerator::new(3).generate().unwrap();
/// let seg = MorphologicalSegmenter::default().segment(&plan.plain).unwrap();
/// assert!(seg.room_count >= 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct MorphologicalSegmenter {
    /// Room limits; a region counts as a room when its eroded area is within
    /// [`RoomParams::min_room_area`], [`RoomParams::max_room_area`].
    pub params: RoomParams,
}

impl Default for MorphologicalSegmenter {
    /// ipa_room_segmentation's limits: 0.8 m² to 47 m².
    fn default() -> Self {
        Self {
            params: RoomParams::new(0.8, 47.0, 1.5),
        }
    }
}

impl MorphologicalSegmenter {
    /// A segmenter with these limits.
    #[must_use]
    pub fn new(params: RoomParams) -> Self {
        Self { params }
    }
}

/// The shared loop of the level-set methods: for each level k = 1, 2, … the cells with
/// `depth > k` form components (8-connected); `visit` sees each component's cells and
/// returns whether to take them out of later levels.
pub(crate) fn sweep_levels<D: Copy + PartialOrd + From<u16>>(
    depth: &mut [D],
    active: &mut Vec<usize>,
    width: usize,
    height: usize,
    mut visit: impl FnMut(u32, &[usize]) -> bool,
) {
    let n = depth.len();
    let mut seen = vec![0u32; n];
    let mut stack = Vec::new();
    let mut cells = Vec::new();
    let zero = D::from(0);
    for level in 1..u32::from(u16::MAX) {
        let lv = D::from(level as u16);
        active.retain(|&i| depth[i] > lv);
        if active.is_empty() {
            break;
        }
        for &start in active.iter() {
            if seen[start] == level || depth[start] <= lv {
                continue;
            }
            cells.clear();
            seen[start] = level;
            stack.push(start);
            while let Some(i) = stack.pop() {
                cells.push(i);
                for_neighbours(i, width, height, true, |j| {
                    if seen[j] != level && depth[j] > lv {
                        seen[j] = level;
                        stack.push(j);
                    }
                });
            }
            if visit(level, &cells) {
                for &i in &cells {
                    depth[i] = zero;
                }
            }
        }
    }
}

impl Segmenter for MorphologicalSegmenter {
    fn name(&self) -> &'static str {
        "morphological"
    }

    fn segment(&self, grid: &OccupancyGrid) -> Result<Segmentation, Error> {
        self.params.check()?;
        let (crop, free) = Crop::of(grid);
        let (w, h) = (crop.width, crop.height);
        let mut depth: Vec<u16> = chessboard(&free, w, h)
            .into_iter()
            .map(|d| d.min(u32::from(u16::MAX - 1)) as u16)
            .collect();
        let mut active: Vec<usize> = (0..free.len()).filter(|&i| free[i]).collect();
        let a = cell_area(grid);
        let (lo, hi) = (self.params.min_room_area / a, self.params.max_room_area / a);
        let mut labels = vec![0u32; free.len()];
        let mut next = 1u32;
        sweep_levels(&mut depth, &mut active, w, h, |_, cells| {
            let n = cells.len() as f64;
            if n >= lo && n <= hi {
                for &i in cells {
                    labels[i] = next;
                }
                next += 1;
                true
            } else {
                false
            }
        });
        let min_cells = (self.params.min_room_area / a).ceil() as usize;
        Ok(crop.expand(&finish(labels, &free, w, h, min_cells)))
    }
}
