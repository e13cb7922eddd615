//! Pieces the segmenters share: connected components, region growing, merging of small
//! regions, renumbering.

use super::Segmentation;
use std::collections::{BTreeMap, VecDeque};

/// Connected components of `mask` (4- or 8-connected), labels 1.. in the order of their
/// first cell (0 outside the mask), and each label's size (`sizes[0]` = 0).
pub(crate) fn components(
    mask: &[bool],
    width: usize,
    height: usize,
    eight: bool,
) -> (Vec<u32>, Vec<usize>) {
    let mut labels = vec![0u32; mask.len()];
    let mut sizes = vec![0usize];
    let mut stack = Vec::new();
    for start in 0..mask.len() {
        if !mask[start] || labels[start] != 0 {
            continue;
        }
        let id = sizes.len() as u32;
        let mut size = 0;
        labels[start] = id;
        stack.push(start);
        while let Some(i) = stack.pop() {
            size += 1;
            for_neighbours(i, width, height, eight, |j| {
                if mask[j] && labels[j] == 0 {
                    labels[j] = id;
                    stack.push(j);
                }
            });
        }
        sizes.push(size);
    }
    (labels, sizes)
}

/// Calls `f` with the index of each 4- (or 8-) neighbour of cell `i` inside the grid.
#[inline]
pub(crate) fn for_neighbours(
    i: usize,
    width: usize,
    height: usize,
    eight: bool,
    mut f: impl FnMut(usize),
) {
    let (x, y) = (i % width, i / width);
    let (l, r, u, d) = (x > 0, x + 1 < width, y > 0, y + 1 < height);
    if l {
        f(i - 1);
    }
    if r {
        f(i + 1);
    }
    if u {
        f(i - width);
    }
    if d {
        f(i + width);
    }
    if eight {
        if l && u {
            f(i - width - 1);
        }
        if r && u {
            f(i - width + 1);
        }
        if l && d {
            f(i + width - 1);
        }
        if r && d {
            f(i + width + 1);
        }
    }
}

/// Renumbers nonzero labels 1..=k in the order of their first cell; returns k.
pub(crate) fn renumber(labels: &mut [u32]) -> usize {
    let max = labels.iter().copied().max().unwrap_or(0) as usize;
    let mut map = vec![0u32; max + 1];
    let mut next = 0u32;
    for l in labels.iter_mut() {
        if *l != 0 {
            let slot = &mut map[*l as usize];
            if *slot == 0 {
                next += 1;
                *slot = next;
            }
            *l = *slot;
        }
    }
    next as usize
}

/// Grows the labels into the unlabelled `free` cells, breadth first (4-connected), so
/// each free cell joins the nearest room by path length.
pub(crate) fn grow(labels: &mut [u32], free: &[bool], width: usize, height: usize) {
    // Seeds: labelled cells with an unlabelled free neighbour.
    let mut queue: VecDeque<usize> = VecDeque::new();
    for i in 0..labels.len() {
        if labels[i] != 0 {
            let mut frontier = false;
            for_neighbours(i, width, height, false, |j| {
                frontier |= free[j] && labels[j] == 0;
            });
            if frontier {
                queue.push_back(i);
            }
        }
    }
    while let Some(i) = queue.pop_front() {
        let l = labels[i];
        for_neighbours(i, width, height, false, |j| {
            if free[j] && labels[j] == 0 {
                labels[j] = l;
                queue.push_back(j);
            }
        });
    }
}

/// Areas (in cells) and shared-boundary lengths (in 4-neighbour cell pairs) of labels.
pub(crate) struct RegionGraph {
    pub(crate) area: Vec<usize>,
    pub(crate) border: Vec<BTreeMap<u32, usize>>,
}

impl RegionGraph {
    pub(crate) fn new(labels: &[u32], width: usize, height: usize) -> Self {
        let n = labels.iter().copied().max().unwrap_or(0) as usize + 1;
        let mut area = vec![0usize; n];
        let mut border = vec![BTreeMap::new(); n];
        for (i, &a) in labels.iter().enumerate() {
            if a == 0 {
                continue;
            }
            area[a as usize] += 1;
            let (x, y) = (i % width, i / width);
            for j in [
                (x + 1 < width).then(|| i + 1),
                (y + 1 < height).then(|| i + width),
            ]
            .into_iter()
            .flatten()
            {
                let b = labels[j];
                if b != 0 && b != a {
                    *border[a as usize].entry(b).or_insert(0) += 1;
                    *border[b as usize].entry(a).or_insert(0) += 1;
                }
            }
        }
        Self { area, border }
    }

    /// Merges region `from` into `into` (areas, borders).
    pub(crate) fn merge(&mut self, from: u32, into: u32) {
        let (f, t) = (from as usize, into as usize);
        self.area[t] += self.area[f];
        self.area[f] = 0;
        let moved = std::mem::take(&mut self.border[f]);
        for (other, n) in moved {
            self.border[other as usize].remove(&from);
            if other != into {
                *self.border[t].entry(other).or_insert(0) += n;
                *self.border[other as usize].entry(into).or_insert(0) += n;
            }
        }
        self.border[t].remove(&from);
    }

    /// The neighbour sharing the longest border with `r`, if any.
    pub(crate) fn best_neighbour(&self, r: u32) -> Option<u32> {
        self.border[r as usize]
            .iter()
            .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
            .map(|(&k, _)| k)
    }
}

/// Union-find "where did this label go" map, with path halving.
pub(crate) fn resolve(parent: &mut [u32], mut r: u32) -> u32 {
    while parent[r as usize] != r {
        let p = parent[r as usize];
        parent[r as usize] = parent[p as usize];
        r = p;
    }
    r
}

/// Applies a merge map to the labels.
pub(crate) fn apply(labels: &mut [u32], parent: &mut [u32]) {
    for l in labels.iter_mut() {
        if *l != 0 {
            *l = resolve(parent, *l);
        }
    }
}

/// Merges every region smaller than `min_cells` into the neighbour with which it shares
/// the longest border (smallest first); one with no neighbour is dropped (label 0).
pub(crate) fn merge_small(labels: &mut [u32], width: usize, height: usize, min_cells: usize) {
    let mut g = RegionGraph::new(labels, width, height);
    let n = g.area.len();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    let mut order: Vec<u32> = (1..n as u32).filter(|&r| g.area[r as usize] > 0).collect();
    order.sort_by_key(|&r| (g.area[r as usize], r));
    for r in order {
        if g.area[r as usize] == 0 || g.area[r as usize] >= min_cells {
            continue;
        }
        if let Some(b) = g.best_neighbour(r) {
            g.merge(r, b);
            parent[r as usize] = b;
        } else {
            parent[r as usize] = 0;
            g.area[r as usize] = 0;
        }
    }
    // A label merged into one that was later dropped follows it to 0.
    parent[0] = 0;
    apply(labels, &mut parent);
}

/// Finishing steps every method shares: grow the room seeds into all free cells, merge
/// rooms smaller than `min_cells`, and renumber.
pub(crate) fn finish(
    mut labels: Vec<u32>,
    free: &[bool],
    width: usize,
    height: usize,
    min_cells: usize,
) -> Segmentation {
    grow(&mut labels, free, width, height);
    merge_small(&mut labels, width, height, min_cells);
    let room_count = renumber(&mut labels);
    Segmentation {
        width,
        height,
        labels: labels
            .into_iter()
            .map(|l| l.min(u32::from(u16::MAX)) as u16)
            .collect(),
        room_count: room_count.min(usize::from(u16::MAX)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_four_and_eight() {
        // Two cells touching at a corner.
        let mask = [true, false, false, true];
        assert_eq!(components(&mask, 2, 2, false).1, vec![0, 1, 1]);
        assert_eq!(components(&mask, 2, 2, true).1, vec![0, 2]);
    }

    #[test]
    fn small_regions_merge_into_longest_border() {
        // 1 1 2 3 / 1 1 2 3: region 2 (2 cells) borders 1 and 3 equally: lower label.
        let mut labels = vec![1, 1, 2, 3, 1, 1, 2, 3];
        merge_small(&mut labels, 4, 2, 3);
        // 2 and 3 both small: 2 goes to 1 (tie, lower), then 3 borders 1 and goes there.
        assert_eq!(labels, vec![1; 8]);
        let mut lonely = vec![5, 0, 0, 0];
        merge_small(&mut lonely, 2, 2, 2);
        assert_eq!(lonely, vec![0; 4]);
    }
}
