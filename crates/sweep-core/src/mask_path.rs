//! A way through a [`CellMask`]: the shortest path between two points that keeps a body
//! clear of the mask's edge where it can, as a few waypoints.
//!
//! A room of a segmented floor plan can be a long, bent corridor: a robot heading
//! straight for a door at its far end runs into the first corner. This plans the way at
//! the mask's resolution (A* over the cells, eight neighbours, a penalty for cells closer
//! to the edge than the body's clearance) and keeps only the corners of it (a waypoint
//! where the straight line from the last one would leave the clear cells).
//!
//! The grid is small and regular, so the search is written here over flat arrays rather
//! than as a graph of 10⁵–10⁶ nodes.

use crate::mask::CellMask;
use crate::math::{Point2, Real};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Extra cost, per cell of missing clearance, of stepping on a cell nearer the edge than
/// the body's clearance: a way along a wall is taken only when there is no other.
const TIGHT_PENALTY: Real = 8.0;

/// An open cell of the search, ordered by its estimated total cost (smallest first).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    estimate: Real,
    cell: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .estimate
            .total_cmp(&self.estimate)
            .then_with(|| other.cell.cmp(&self.cell))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl CellMask {
    /// Each inside cell's distance (in cells, chamfer 3-4 ÷ 3, so within 6% of the
    /// Euclidean distance) to the nearest cell outside or to the grid's border; 0 for
    /// outside cells.
    #[must_use]
    pub fn edge_distances(&self) -> Vec<Real> {
        const FAR: u32 = u32::MAX / 2;
        let (nx, ny) = self.size();
        let mut d: Vec<u32> = (0..nx * ny)
            .map(|k| {
                if self.cell_inside(k % nx, k / nx) {
                    FAR
                } else {
                    0
                }
            })
            .collect();
        // Cells beyond the grid's border are outside (distance 0).
        let forward: [(isize, isize, u32); 4] = [(-1, 0, 3), (-1, -1, 4), (0, -1, 3), (1, -1, 4)];
        for k in 0..nx * ny {
            for (di, dj, w) in forward {
                let there = self.neighbour(k, di, dj).map_or(0, |n| d[n]);
                d[k] = d[k].min(there + w);
            }
        }
        for k in (0..nx * ny).rev() {
            for (di, dj, w) in forward {
                let there = self.neighbour(k, -di, -dj).map_or(0, |n| d[n]);
                d[k] = d[k].min(there + w);
            }
        }
        d.into_iter().map(|v| Real::from(v) / 3.0).collect()
    }

    /// The flat index of the cell `(di, dj)` from cell `k`, if on the grid.
    fn neighbour(&self, k: usize, di: isize, dj: isize) -> Option<usize> {
        let (nx, ny) = self.size();
        let i = (k % nx).checked_add_signed(di).filter(|&i| i < nx)?;
        let j = (k / nx).checked_add_signed(dj).filter(|&j| j < ny)?;
        Some(j * nx + i)
    }

    /// The way from `from` to `to` through the inside cells, as waypoints (the corners of
    /// the shortest path, then `to`), keeping `clearance` meters from the edge where the
    /// cells allow; the ends are moved to their nearest inside cell when outside. `None`
    /// when no inside cells join them or a point is not finite.
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_core::{CellMask, Point2};
    /// // A U of 1 m cells: the bottom row and both arms; the middle of the top is not in it.
    /// let inside = vec![true, true, true, true, false, true, true, false, true];
    /// let u = CellMask::new(Point2::new(0.0, 0.0), 1.0, 3, 3, inside).unwrap();
    /// let way = u.path(Point2::new(0.5, 2.5), Point2::new(2.5, 2.5), 0.0).unwrap();
    /// // down the left arm, along the bottom, up the right arm: never through the gap
    /// assert_eq!(way.last(), Some(&Point2::new(2.5, 2.5)));
    /// assert!(way.len() >= 3 && way.iter().all(|p| u.contains(*p)));
    /// ```
    #[must_use]
    pub fn path(&self, from: Point2, to: Point2, clearance: Real) -> Option<Vec<Point2>> {
        let start_point = self.nearest_inside(from)?;
        let goal_point = self.nearest_inside(to)?;
        let start = self.index_of(if self.contains(from) {
            from
        } else {
            start_point
        })?;
        let goal = self.index_of(if self.contains(to) { to } else { goal_point })?;
        let need = (clearance / self.cell()).max(0.0);
        let edge = self.edge_distances();
        let cells = self.search(start, goal, need, &edge)?;
        let mut way = self.corners(&cells, need, &edge);
        way.push(if self.contains(to) { to } else { goal_point });
        Some(way)
    }

    /// The flat index of the inside cell holding `p`.
    fn index_of(&self, p: Point2) -> Option<usize> {
        let (nx, _) = self.size();
        let b = self.bounds();
        let (i, j) = (
            ((p.x - b.min.x) / self.cell()) as usize,
            ((p.y - b.min.y) / self.cell()) as usize,
        );
        self.cell_inside(i, j).then_some(j * nx + i)
    }

    /// The centre of cell `k`.
    fn centre_of(&self, k: usize) -> Point2 {
        let (nx, _) = self.size();
        let b = self.bounds();
        Point2::new(
            b.min.x + ((k % nx) as Real + 0.5) * self.cell(),
            b.min.y + ((k / nx) as Real + 0.5) * self.cell(),
        )
    }

    /// A* from cell `start` to cell `goal` over the inside cells; the cells of the way,
    /// from start to goal.
    fn search(&self, start: usize, goal: usize, need: Real, edge: &[Real]) -> Option<Vec<usize>> {
        let (nx, ny) = self.size();
        let n = nx * ny;
        let mut cost = vec![Real::INFINITY; n];
        let mut parent = vec![usize::MAX; n];
        let (gx, gy) = ((goal % nx) as Real, (goal / nx) as Real);
        let heuristic = |k: usize| {
            let (x, y) = ((k % nx) as Real - gx, (k / nx) as Real - gy);
            x.hypot(y)
        };
        let mut open = BinaryHeap::new();
        cost[start] = 0.0;
        open.push(Open {
            estimate: heuristic(start),
            cell: start,
        });
        let steps: [(isize, isize, Real); 8] = [
            (1, 0, 1.0),
            (-1, 0, 1.0),
            (0, 1, 1.0),
            (0, -1, 1.0),
            (1, 1, std::f64::consts::SQRT_2),
            (1, -1, std::f64::consts::SQRT_2),
            (-1, 1, std::f64::consts::SQRT_2),
            (-1, -1, std::f64::consts::SQRT_2),
        ];
        while let Some(Open { estimate, cell }) = open.pop() {
            if cell == goal {
                break;
            }
            if estimate > cost[cell] + heuristic(cell) + 1e-9 {
                continue; // a stale entry
            }
            for (di, dj, length) in steps {
                let Some(next) = self.neighbour(cell, di, dj) else {
                    continue;
                };
                // no corner cutting: a diagonal step needs both side cells inside
                let side_a = self.neighbour(cell, di, 0);
                let side_b = self.neighbour(cell, 0, dj);
                if ![Some(next), side_a, side_b]
                    .into_iter()
                    .all(|c| c.is_some_and(|c| self.cell_inside(c % nx, c / nx)))
                {
                    continue;
                }
                let tight = (need - edge[next]).max(0.0);
                let c = cost[cell] + length * (1.0 + TIGHT_PENALTY * tight);
                if c < cost[next] {
                    cost[next] = c;
                    parent[next] = cell;
                    open.push(Open {
                        estimate: c + heuristic(next),
                        cell: next,
                    });
                }
            }
        }
        if !cost[goal].is_finite() {
            return None;
        }
        let mut way = vec![goal];
        let mut k = goal;
        while k != start {
            k = parent[k];
            way.push(k);
        }
        way.reverse();
        Some(way)
    }

    /// The corners of a way of cells: from the first cell, the farthest cell reachable
    /// in a straight line through cells at least as clear as the way's own there, and
    /// so on (the first cell itself is left out: the robot stands there).
    fn corners(&self, way: &[usize], need: Real, edge: &[Real]) -> Vec<Point2> {
        let mut out = Vec::new();
        let mut anchor = 0;
        while anchor + 1 < way.len() {
            let from = self.centre_of(way[anchor]);
            let mut next = anchor + 1;
            for k in (anchor + 1..way.len()).rev() {
                if self.clear_line(from, self.centre_of(way[k]), need, edge) {
                    next = k;
                    break;
                }
            }
            if next + 1 < way.len() {
                out.push(self.centre_of(way[next]));
            }
            anchor = next;
        }
        out
    }

    /// Whether the segment from `a` to `b` stays in inside cells of at least
    /// `min(need, the clearance at its ends)` cells of clearance (sampled every quarter
    /// cell).
    fn clear_line(&self, a: Point2, b: Point2, need: Real, edge: &[Real]) -> bool {
        let clear_at = |p: Point2| self.index_of(p).map(|k| edge[k]);
        let (Some(ea), Some(eb)) = (clear_at(a), clear_at(b)) else {
            return false;
        };
        let want = need.min(ea).min(eb);
        let length = (b - a).norm();
        let samples = (4.0 * length / self.cell()).ceil().max(1.0) as usize;
        (0..=samples).all(|s| {
            let p = a + (b - a) * (s as Real / samples as Real);
            clear_at(p).is_some_and(|e| e + 1e-9 >= want)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 m wide corridor bent like an L: x 0-10, y 0-2, and x 8-10, y 2-10, at 0.1 m.
    fn l_corridor() -> CellMask {
        let cell = 0.1;
        let (nx, ny) = (100, 100);
        let inside = (0..nx * ny)
            .map(|k| {
                let (x, y) = ((k % nx) as Real * cell, (k / nx) as Real * cell);
                y < 2.0 || x >= 8.0
            })
            .collect();
        CellMask::new(Point2::new(0.0, 0.0), cell, nx, ny, inside).unwrap()
    }

    #[test]
    fn edge_distances_grow_inward() {
        let m = l_corridor();
        let d = m.edge_distances();
        let (nx, _) = m.size();
        // row 5: six steps from the grid's border below it
        assert_eq!(d[5 * nx + 50], 6.0);
        assert!(d[0] <= 1.0);
        assert_eq!(d[50 * nx + 20], 0.0, "outside");
    }

    #[test]
    fn the_way_round_a_corner_keeps_clear_and_stays_inside() {
        let m = l_corridor();
        let (from, to) = (Point2::new(0.5, 1.0), Point2::new(9.0, 9.5));
        let way = m.path(from, to, 0.5).unwrap();
        assert_eq!(way.last(), Some(&to));
        // one corner or a few, not a waypoint per cell
        assert!((2..=5).contains(&way.len()), "{way:?}");
        let mut last = from;
        for &p in &way {
            // every leg stays inside
            for s in 0..=100 {
                let q = last + (p - last) * (Real::from(s) / 100.0);
                assert!(m.contains(q), "{q} on the leg {last} -> {p}");
            }
            last = p;
        }
        // the corner is taken clear of the inner corner of the walls at (8, 2), within
        // a cell and the chamfer's error; with no clearance asked, it hugs it
        let inner = Point2::new(8.0, 2.0);
        let gap = |way: &[Point2]| (way[0] - inner).norm();
        assert!(gap(&way) >= 0.4, "{way:?}");
        let hugging = m.path(from, to, 0.0).unwrap();
        assert!(gap(&hugging) < 0.2, "{hugging:?}");
    }

    #[test]
    fn no_way_between_parts_that_do_not_touch() {
        let inside = vec![true, false, true];
        let m = CellMask::new(Point2::new(0.0, 0.0), 1.0, 3, 1, inside).unwrap();
        assert!(
            m.path(Point2::new(0.5, 0.5), Point2::new(2.5, 0.5), 0.0)
                .is_none()
        );
        assert!(
            m.path(Point2::new(Real::NAN, 0.5), Point2::new(0.5, 0.5), 0.0)
                .is_none()
        );
        // the same cell: only the goal
        let way = m
            .path(Point2::new(0.4, 0.5), Point2::new(0.6, 0.5), 0.0)
            .unwrap();
        assert_eq!(way, vec![Point2::new(0.6, 0.5)]);
    }
}
