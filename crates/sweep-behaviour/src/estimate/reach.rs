//! The cells the robot's centre can reach, kept up to date as cells are swept and marked.
//!
//! The reachable set of [`super::CoverageEstimate::coverage`] is the union of the free
//! cells' 4-connected components holding a swept cell (the *base*), plus the component
//! of the robot's own seed cell when no swept cell is in it. The base changes only where
//! the free cells or the swept ones change:
//! - a cell swept, or one that becomes free (its last nearby obstacle mark swept), may
//!   join the base: it does when it is swept or touches the base, and the base then
//!   grows from it through the free cells not yet in it;
//! - a base cell that stops being free (an obstacle marked within one radius) leaves
//!   it, and the base may split there: each piece next to it keeps its cells if a
//!   search through the base finds a swept cell in it, else the piece leaves too.
//!
//! Each cell holds how many base cells have it within one radius, so the count of
//! coverable cells (inside the sector, swept or within one radius of the base) changes
//! by one exactly when a count goes between zero and one.

use super::{Grid, NONE};
use sweep_core::Real;

/// The reachable cells and the coverable count, with the changes not yet applied.
#[derive(Debug, Clone)]
pub(super) struct Reach {
    /// Whether each cell is in the base.
    reached: Vec<bool>,
    /// How many base cells are within one radius of each cell.
    near_reached: Vec<u32>,
    /// Cells inside the sector that are swept or within one radius of the base.
    coverable: usize,
    /// Swept cells inside the sector.
    swept: usize,
    /// Cells swept or freed since the last update (they may join the base).
    joining: Vec<u32>,
    /// Base cells that stopped being free since the last update (they may leave it).
    leaving: Vec<u32>,
    /// More changes were pending than the grid has cells: rebuild from scratch.
    stale: bool,
    /// Scratch marks of the searches: a cell is marked in a search when its mark is that
    /// search's stamp.
    marks: Vec<u32>,
    stamp: u32,
    queue: Vec<u32>,
    edge: Vec<u32>,
}

impl Reach {
    /// Nothing swept, nothing reached, for a grid of `n` cells.
    pub(super) fn new(n: usize) -> Self {
        Self {
            reached: vec![false; n],
            near_reached: vec![0; n],
            coverable: 0,
            swept: 0,
            joining: Vec::new(),
            leaving: Vec::new(),
            stale: false,
            marks: vec![0; n],
            stamp: 0,
            queue: Vec::new(),
            edge: Vec::new(),
        }
    }

    /// Whether the queued changes outgrew the grid (the next update rebuilds).
    #[cfg(test)]
    pub(super) fn is_stale(&self) -> bool {
        self.stale
    }

    /// Queues `k` in `list`, or gives up on the queues once they hold more entries than
    /// the grid has cells (the next update rebuilds).
    fn queue_change(list: &mut Vec<u32>, stale: &mut bool, n: usize, k: usize) {
        if *stale {
            return;
        }
        if list.len() >= n {
            *stale = true;
        } else {
            list.push(k as u32);
        }
    }

    /// Cell `k` of `grid` has just been swept.
    pub(super) fn swept(&mut self, grid: &Grid, k: usize) {
        if grid.inside(k) {
            self.swept += 1;
            if self.near_reached[k] == 0 {
                self.coverable += 1;
            }
        }
        Self::queue_change(&mut self.joining, &mut self.stale, grid.len(), k);
    }

    /// Cell `k` has just become free (its last nearby obstacle mark was swept).
    pub(super) fn freed(&mut self, k: usize) {
        let n = self.reached.len();
        Self::queue_change(&mut self.joining, &mut self.stale, n, k);
    }

    /// Cell `k` has just stopped being free (an obstacle was marked within one radius).
    pub(super) fn blocked(&mut self, k: usize) {
        if self.reached[k] {
            let n = self.reached.len();
            Self::queue_change(&mut self.leaving, &mut self.stale, n, k);
        }
    }

    /// Puts cell `k` in the base.
    fn enter(&mut self, grid: &Grid, k: usize) {
        self.reached[k] = true;
        grid.around(k, |n| {
            if self.near_reached[n] == 0 && !grid.covered(n) && grid.inside(n) {
                self.coverable += 1;
            }
            self.near_reached[n] += 1;
        });
    }

    /// Takes cell `k` out of the base.
    fn leave(&mut self, grid: &Grid, k: usize) {
        self.reached[k] = false;
        grid.around(k, |n| {
            self.near_reached[n] -= 1;
            if self.near_reached[n] == 0 && !grid.covered(n) && grid.inside(n) {
                self.coverable -= 1;
            }
        });
    }

    /// Puts free cell `k` in the base, with every free cell it joins to.
    fn grow(&mut self, grid: &Grid, k: usize) {
        self.enter(grid, k);
        self.queue.clear();
        self.queue.push(k as u32);
        let mut head = 0;
        while head < self.queue.len() {
            let k = self.queue[head] as usize;
            head += 1;
            for n in grid.neighbours(k) {
                if n != NONE && !self.reached[n] && grid.free(n) {
                    self.enter(grid, n);
                    self.queue.push(n as u32);
                }
            }
        }
    }

    /// A fresh stamp for each of the next `searches` searches: returns the stamp before
    /// the first.
    fn stamps(&mut self, searches: usize) -> u32 {
        if u64::from(self.stamp) + searches as u64 + 2 >= u64::from(u32::MAX) {
            self.marks.fill(0);
            self.stamp = 0;
        }
        self.stamp
    }

    /// The base from scratch: the components of the free cells holding a swept cell.
    fn rebuild(&mut self, grid: &Grid) {
        self.reached.fill(false);
        self.near_reached.fill(0);
        self.coverable = (0..grid.len())
            .filter(|&k| grid.covered(k) && grid.inside(k))
            .count();
        for k in 0..grid.len() {
            if grid.covered(k) && grid.free(k) && !self.reached[k] {
                self.grow(grid, k);
            }
        }
        self.joining.clear();
        self.leaving.clear();
        self.stale = false;
    }

    /// Takes out of the base the cells that stopped being free, and the pieces that
    /// this cut off from every swept cell.
    fn shrink(&mut self, grid: &Grid) {
        let mut leaving = std::mem::take(&mut self.leaving);
        let mut edge = std::mem::take(&mut self.edge);
        edge.clear();
        for &d in &leaving {
            let d = d as usize;
            if self.reached[d] && !grid.free(d) {
                self.leave(grid, d);
                let next = grid.neighbours(d);
                edge.extend(next.iter().filter(|&&n| n != NONE).map(|&n| n as u32));
            }
        }
        leaving.clear();
        self.leaving = leaving;
        // Every base cell is free now. A search from a base cell next to a cut either
        // finds a swept cell (or a cell an earlier search kept: stamp above `base`),
        // and its cells stay, or it has visited its whole piece, which leaves.
        let base = self.stamps(edge.len());
        for &q in &edge {
            let q = q as usize;
            if !self.reached[q] || self.marks[q] > base {
                continue;
            }
            self.stamp += 1;
            let s = self.stamp;
            self.marks[q] = s;
            self.queue.clear();
            self.queue.push(q as u32);
            let mut head = 0;
            let mut kept = false;
            'search: while head < self.queue.len() {
                let k = self.queue[head] as usize;
                head += 1;
                if grid.covered(k) {
                    kept = true;
                    break;
                }
                for n in grid.neighbours(k) {
                    if n == NONE || !self.reached[n] || self.marks[n] == s {
                        continue;
                    }
                    if self.marks[n] > base {
                        kept = true;
                        break 'search;
                    }
                    self.marks[n] = s;
                    self.queue.push(n as u32);
                }
            }
            if !kept {
                let piece = std::mem::take(&mut self.queue);
                for &k in &piece {
                    self.leave(grid, k as usize);
                }
                self.queue = piece;
            }
        }
        self.edge = edge;
    }

    /// Applies the changes since the last update.
    fn update(&mut self, grid: &Grid) {
        if self.stale {
            self.rebuild(grid);
            return;
        }
        if !self.leaving.is_empty() {
            self.shrink(grid);
        }
        let joining = std::mem::take(&mut self.joining);
        for &p in &joining {
            let p = p as usize;
            if self.reached[p] || !grid.free(p) {
                continue;
            }
            let touches = grid
                .neighbours(p)
                .iter()
                .any(|&n| n != NONE && self.reached[n]);
            if grid.covered(p) || touches {
                self.grow(grid, p);
            }
        }
        self.joining = joining;
        self.joining.clear();
    }

    /// The cell nearest `start` (breadth first over all cells) where the robot's centre
    /// can stand, if any.
    fn nearest_free(&mut self, grid: &Grid, start: usize) -> Option<usize> {
        if grid.free(start) {
            return Some(start);
        }
        let s = self.stamps(1) + 1;
        self.stamp = s;
        self.queue.clear();
        self.marks[start] = s;
        self.queue.push(start as u32);
        let mut head = 0;
        while head < self.queue.len() {
            let k = self.queue[head] as usize;
            head += 1;
            for n in grid.neighbours(k) {
                if n != NONE && self.marks[n] != s {
                    if grid.free(n) {
                        return Some(n);
                    }
                    self.marks[n] = s;
                    self.queue.push(n as u32);
                }
            }
        }
        None
    }

    /// The coverable cells the seed's own part adds to the base's: the free cells joined
    /// to `seed` (or `seed` alone, when `flood` is false), grown by one radius, not yet
    /// counted.
    fn seed_part(&mut self, grid: &Grid, seed: usize, flood: bool) -> usize {
        let part = self.stamps(2) + 1;
        self.stamp = part + 1;
        let counted = self.stamp;
        self.queue.clear();
        self.marks[seed] = part;
        self.queue.push(seed as u32);
        let mut head = 0;
        while flood && head < self.queue.len() {
            let k = self.queue[head] as usize;
            head += 1;
            for n in grid.neighbours(k) {
                if n != NONE && self.marks[n] != part && grid.free(n) {
                    self.marks[n] = part;
                    self.queue.push(n as u32);
                }
            }
        }
        let mut extra = 0;
        for q in 0..self.queue.len() {
            grid.around(self.queue[q] as usize, |n| {
                if self.marks[n] != counted
                    && self.near_reached[n] == 0
                    && !grid.covered(n)
                    && grid.inside(n)
                {
                    self.marks[n] = counted;
                    extra += 1;
                }
            });
        }
        extra
    }

    /// Swept cells out of the coverable ones as seen from cell `start`.
    pub(super) fn coverage(&mut self, grid: &Grid, start: usize) -> Real {
        self.update(grid);
        let extra = match self.nearest_free(grid, start) {
            Some(seed) if self.reached[seed] => 0,
            Some(seed) => self.seed_part(grid, seed, true),
            None => self.seed_part(grid, start, false),
        };
        let total = self.coverable + extra;
        if total == 0 {
            0.0
        } else {
            self.swept as Real / total as Real
        }
    }
}
