//! Watershed segmentation (ours): flood the free space from its widest points downward
//! in the distance transform; where two floods meet, the meeting point is a door only if
//! the passage there is door-wide and clearly narrower than both rooms; otherwise the
//! floods merge into one room.

use super::common::{finish, for_neighbours};
use super::{Crop, RoomParams, Segmentation, Segmenter, cell_area};
use crate::distance::squared_edt_to_walls;
use crate::error::Error;
use crate::grid::OccupancyGrid;

/// Distance-transform watershed with door rules.
///
/// Two floods with peaks (largest distance to an obstacle) p₁ ≤ p₂ that meet at a cell
/// of distance s stay apart when 2 s is at most [`RoomParams::max_door_width`] and
/// s ≤ [`WatershedSegmenter::constriction`] × p₁; otherwise they merge.
///
/// # Examples
///
/// ```
/// use sweep_map::{FloorPlanGenerator, Segmenter, WatershedSegmenter};
/// let plan = FloorPlanGenerator::new(3).generate().unwrap();
/// let seg = WatershedSegmenter::default().segment(&plan.plain).unwrap();
/// assert!(seg.room_count >= 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct WatershedSegmenter {
    /// Room limits.
    pub params: RoomParams,
    /// How much narrower than the smaller room's widest point a door must be (a
    /// fraction in (0, 1]).
    pub constriction: f64,
}

impl Default for WatershedSegmenter {
    fn default() -> Self {
        Self {
            params: RoomParams::new(1.5, 150.0, 1.3),
            constriction: 0.7,
        }
    }
}

impl WatershedSegmenter {
    /// A segmenter with these limits and the default constriction.
    #[must_use]
    pub fn new(params: RoomParams) -> Self {
        Self {
            params,
            ..Self::default()
        }
    }
}

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let p = parent[i as usize];
        parent[i as usize] = parent[p as usize];
        i = p;
    }
    i
}

impl Segmenter for WatershedSegmenter {
    fn name(&self) -> &'static str {
        "watershed"
    }

    fn segment(&self, grid: &OccupancyGrid) -> Result<Segmentation, Error> {
        self.params.check()?;
        if !(self.constriction > 0.0 && self.constriction <= 1.0) {
            return Err(Error::parameter(
                "constriction",
                format!("must be in (0, 1], got {}", self.constriction),
            ));
        }
        let (crop, free) = Crop::of(grid);
        let (w, h) = (crop.width, crop.height);
        let n = w * h;
        let (d2, _) = squared_edt_to_walls(&free, w, h, false);
        // Squared distances are whole numbers: a counting sort orders the cells.
        let key: Vec<u32> = d2
            .iter()
            .map(|&v| {
                if v.is_finite() {
                    (v as u32).min(u32::MAX - 2)
                } else {
                    u32::MAX - 2
                }
            })
            .collect();
        let mut order: Vec<u32> = (0..n as u32).filter(|&i| free[i as usize]).collect();
        order.sort_unstable_by(|&a, &b| key[b as usize].cmp(&key[a as usize]).then(a.cmp(&b)));
        let max_half2 = (0.5 * self.params.max_door_width / grid.resolution()).powi(2);
        let c2 = self.constriction * self.constriction;
        let mut parent: Vec<u32> = (0..n as u32).collect();
        let mut peak = vec![0u32; n];
        let mut done = vec![false; n];
        let mut roots: Vec<u32> = Vec::with_capacity(8);
        for &p in &order {
            let pi = p as usize;
            roots.clear();
            for_neighbours(pi, w, h, true, |j| {
                if done[j] {
                    let r = find(&mut parent, j as u32);
                    if !roots.contains(&r) {
                        roots.push(r);
                    }
                }
            });
            done[pi] = true;
            let s = key[pi];
            let Some(&first) = roots
                .iter()
                .max_by_key(|&&r| (peak[r as usize], std::cmp::Reverse(r)))
            else {
                peak[pi] = s;
                continue;
            };
            parent[pi] = first;
            for &r in &roots {
                if r == first {
                    continue;
                }
                let (ra, rb) = (find(&mut parent, first), find(&mut parent, r));
                if ra == rb {
                    continue;
                }
                let low = f64::from(peak[ra as usize].min(peak[rb as usize]));
                let door = f64::from(s) <= max_half2 && f64::from(s) <= c2 * low;
                if !door {
                    let (keep, gone) = if peak[ra as usize] >= peak[rb as usize] {
                        (ra, rb)
                    } else {
                        (rb, ra)
                    };
                    parent[gone as usize] = keep;
                }
            }
        }
        let mut labels = vec![0u32; n];
        for &p in &order {
            labels[p as usize] = find(&mut parent, p) + 1;
        }
        let a = cell_area(grid);
        let min_cells = (self.params.min_room_area / a).ceil() as usize;
        Ok(crop.expand(&finish(labels, &free, w, h, min_cells)))
    }
}
