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

use crate::heap::Cheapest;
use crate::mask::CellMask;
use crate::math::{Point2, Real};
use std::collections::BinaryHeap;

/// Extra cost, per cell of missing clearance, of stepping on a cell nearer the edge than
/// the body's clearance: a way along a wall is taken only when there is no other.
const TIGHT_PENALTY: Real = 8.0;

/// An open cell of the search (`item`), ordered by its estimated total cost (`cost`,
/// smallest first).
type Open = Cheapest<usize>;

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
        self.path_for(from, to, 0.0, clearance)
    }

    /// As [`CellMask::path`] for a round body of radius `body`: the way never steps on
    /// a cell whose centre is nearer the edge than `body` — a gap narrower than the body
    /// is not a way, however long the way round — except within two body radii of
    /// either end (a robot pressed against a wall, a goal by one). When only such cells
    /// join the ends, the way [`CellMask::path`] finds. `None` as there.
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_core::{CellMask, Point2};
    /// // 0.1 m cells, 4 m x 3 m: a wall at y = 1.5 with a 0.2 m slot at x = 2, open
    /// // at the far right end (x > 3.6)
    /// let inside = (0..40 * 30)
    ///     .map(|k| {
    ///         let (x, y) = ((k % 40) as f64 * 0.1 + 0.05, (k / 40) as f64 * 0.1 + 0.05);
    ///         !(1.45..1.55).contains(&y) || (1.9..2.1).contains(&x) || x > 3.6
    ///     })
    ///     .collect();
    /// let room = CellMask::new(Point2::new(0.0, 0.0), 0.1, 40, 30, inside).unwrap();
    /// let (from, to) = (Point2::new(2.0, 0.5), Point2::new(2.0, 2.5));
    /// // a 0.34 m body does not take the 0.2 m slot: it goes round by the open end
    /// let way = room.path_for(from, to, 0.17, 0.25).unwrap();
    /// assert!(way.iter().any(|p| p.x > 3.6));
    /// ```
    #[must_use]
    pub fn path_for(
        &self,
        from: Point2,
        to: Point2,
        body: Real,
        clearance: Real,
    ) -> Option<Vec<Point2>> {
        let start_point = self.nearest_inside(from)?;
        let goal_point = self.nearest_inside(to)?;
        let start = self.index_of(if self.contains(from) {
            from
        } else {
            start_point
        })?;
        let goal = self.index_of(if self.contains(to) { to } else { goal_point })?;
        let first = if self.contains(from) {
            from
        } else {
            start_point
        };
        let need = (clearance / self.cell()).max(0.0);
        let body = (body / self.cell()).max(0.0);
        let edge = self.edge_distances();
        let cells = if body > 0.0 {
            self.search(start, goal, need, &edge, body)
                .or_else(|| self.search(start, goal, need, &edge, 0.0))
        } else {
            self.search(start, goal, need, &edge, 0.0)
        }?;
        let mut way = self.corners(&cells, first, need, &edge, body);
        way.push(if self.contains(to) { to } else { goal_point });
        Some(way)
    }

    /// `p` itself when its cell is inside and at least `clearance` from the edge (a
    /// place a body of that radius fits), else the centre of the nearest such cell;
    /// `None` when no cell is that clear or `p` is not finite. The middle of an
    /// L-shaped or U-shaped room can lie outside it, or in a gap by a wall: a robot
    /// sent there never arrives.
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_core::{CellMask, Point2};
    /// // an L of 0.1 m cells: the bottom 3 m x 1 m and the left 1 m x 3 m
    /// let inside = (0..30 * 30).map(|k| k % 30 < 10 || k / 30 < 10).collect();
    /// let l = CellMask::new(Point2::new(0.0, 0.0), 0.1, 30, 30, inside).unwrap();
    /// let middle = Point2::new(1.5, 1.5); // outside the L
    /// let p = l.clear_point_near(middle, 0.3).unwrap();
    /// // inside, by the L's inner corner, three cells or more from every edge
    /// assert!(l.contains(p) && (p - middle).norm() < 1.2, "{p}");
    /// assert!(l.clear_point_near(middle, 2.0).is_none());
    /// ```
    #[must_use]
    pub fn clear_point_near(&self, p: Point2, clearance: Real) -> Option<Point2> {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return None;
        }
        let need = clearance / self.cell();
        let edge = self.edge_distances();
        let clear = |e: Real| e > 0.0 && e + 1e-9 >= need;
        if self.index_of(p).is_some_and(|k| clear(edge[k])) {
            return Some(p);
        }
        edge.iter()
            .enumerate()
            .filter(|&(_, &e)| clear(e))
            .map(|(k, _)| self.centre_of(k))
            .min_by(|a, b| (a - p).norm_squared().total_cmp(&(b - p).norm_squared()))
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
        crate::mask::cell_centre(self.bounds().min, self.cell(), k % nx, k / nx)
    }

    /// A* from cell `start` to cell `goal` over the inside cells whose edge distance is
    /// at least `body` cells (or that lie within two `body` of either end); the cells of
    /// the way, from start to goal.
    fn search(
        &self,
        start: usize,
        goal: usize,
        need: Real,
        edge: &[Real],
        body: Real,
    ) -> Option<Vec<usize>> {
        let (nx, ny) = self.size();
        let cell_distance = |a: usize, b: usize| {
            let (x, y) = (
                (a % nx) as Real - (b % nx) as Real,
                (a / nx) as Real - (b / nx) as Real,
            );
            x.hypot(y)
        };
        let fits = |k: usize| {
            edge[k] >= body
                || cell_distance(k, start) <= 2.0 * body
                || cell_distance(k, goal) <= 2.0 * body
        };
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
            cost: heuristic(start),
            item: start,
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
        while let Some(Open {
            cost: estimate,
            item: cell,
        }) = open.pop()
        {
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
                    || !fits(next)
                {
                    continue;
                }
                let tight = (need - edge[next]).max(0.0);
                let c = cost[cell] + length * (1.0 + TIGHT_PENALTY * tight);
                if c < cost[next] {
                    cost[next] = c;
                    parent[next] = cell;
                    open.push(Open {
                        cost: c + heuristic(next),
                        item: next,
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

    /// The corners of a way of cells: from `start` (in the first cell), the farthest
    /// cell reachable in a straight line through cells at least as clear as the way's
    /// own there, and so on (the first cell itself is left out: the robot stands there).
    fn corners(
        &self,
        way: &[usize],
        start: Point2,
        need: Real,
        edge: &[Real],
        body: Real,
    ) -> Vec<Point2> {
        let mut out = Vec::new();
        let mut anchor = 0;
        while anchor + 1 < way.len() {
            let from = if anchor == 0 {
                start
            } else {
                self.centre_of(way[anchor])
            };
            let mut next = anchor + 1;
            for k in (anchor + 1..way.len()).rev() {
                if self.clear_line(from, self.centre_of(way[k]), need, edge, body) {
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
    /// `min(need, the clearance at its ends)` cells of clearance, and of at least `body`
    /// cells farther than two `body` from its ends (sampled every quarter cell): a long
    /// leg from a waypoint by a wall does not graze every corner on its way.
    fn clear_line(&self, a: Point2, b: Point2, need: Real, edge: &[Real], body: Real) -> bool {
        let clear_at = |p: Point2| self.index_of(p).map(|k| edge[k]);
        let (Some(ea), Some(eb)) = (clear_at(a), clear_at(b)) else {
            return false;
        };
        let want = need.min(ea).min(eb);
        let length = (b - a).norm();
        let near_end = 2.0 * body * self.cell();
        let samples = (4.0 * length / self.cell()).ceil().max(1.0) as usize;
        (0..=samples).all(|s| {
            let t = s as Real / samples as Real;
            let p = a + (b - a) * t;
            let inner = (t * length).min((1.0 - t) * length) > near_end;
            clear_at(p).is_some_and(|e| e + 1e-9 >= want && (!inner || e + 1e-9 >= body))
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
        // a body of 0.3 m keeps its radius from every wall but near the ends
        let body = m.path_for(Point2::new(0.2, 0.2), to, 0.3, 0.5).unwrap();
        assert_legs_clear(&m, Point2::new(0.2, 0.2), &body, 0.3);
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

    /// 0.1 m cells, 8 m x 3 m: a wall at y = 1.5 with a 0.2 m slot at x = 2, open at the
    /// far end (x > 7.6, 0.4 m).
    fn slotted_wall() -> CellMask {
        let (nx, ny) = (80, 30);
        let inside = (0..nx * ny)
            .map(|k| {
                let (x, y) = ((k % nx) as Real * 0.1 + 0.05, (k / nx) as Real * 0.1 + 0.05);
                !(1.45..1.55).contains(&y) || (1.9..2.1).contains(&x) || x > 7.6
            })
            .collect();
        CellMask::new(Point2::new(0.0, 0.0), 0.1, nx, ny, inside).unwrap()
    }

    /// Every leg of `way` from `from` keeps `body` meters from the mask's edge farther
    /// than two `body` from its ends (sampled every centimetre).
    fn assert_legs_clear(m: &CellMask, from: Point2, way: &[Point2], body: Real) {
        let edge = m.edge_distances();
        let mut last = from;
        for &p in way {
            let length = (p - last).norm();
            let samples = (length / 0.01).ceil().max(1.0) as usize;
            for s in 0..=samples {
                let t = s as Real / samples as Real;
                if (t * length).min((1.0 - t) * length) <= 2.0 * body {
                    continue;
                }
                let q = last + (p - last) * t;
                let k = m.index_of(q).expect("inside");
                assert!(edge[k] * m.cell() + 1e-9 >= body, "{q} on {last} -> {p}");
            }
            last = p;
        }
    }

    #[test]
    fn a_body_does_not_take_a_slot_narrower_than_itself() {
        let m = slotted_wall();
        let (from, to) = (Point2::new(2.0, 0.5), Point2::new(2.0, 2.5));
        // a point (no body): through the slot, the way round is 11 m longer
        let point = m.path(from, to, 0.25).unwrap();
        assert!(point.iter().all(|p| p.x < 3.0), "{point:?}");
        // a 0.34 m body: round by the open end, however long
        let body = m.path_for(from, to, 0.17, 0.25).unwrap();
        assert!(body.iter().any(|p| p.x > 7.6), "{body:?}");
        assert_eq!(body.last(), Some(&to));
        assert_legs_clear(&m, from, &body, 0.17);
        // with the open end closed too, the slot is the only way, and it is taken
        let inside: Vec<bool> = (0..80 * 30)
            .map(|k| {
                let (i, j) = (k % 80, k / 80);
                m.cell_inside(i, j) && !(j == 14 && i >= 77)
            })
            .collect();
        let closed = CellMask::new(Point2::new(0.0, 0.0), 0.1, 80, 30, inside).unwrap();
        let only = closed.path_for(from, to, 0.17, 0.25).unwrap();
        assert!(only.iter().all(|p| p.x < 3.0), "{only:?}");
    }

    #[test]
    fn a_body_pressed_against_a_wall_still_finds_its_way() {
        let m = slotted_wall();
        // the start a few centimetres from the wall, the goal by the grid's border
        let (from, to) = (Point2::new(5.0, 1.35), Point2::new(0.06, 0.2));
        let way = m.path_for(from, to, 0.17, 0.25).unwrap();
        assert_eq!(way.last(), Some(&to));
    }

    #[test]
    fn a_leg_from_a_waypoint_by_a_wall_does_not_graze_a_corner() {
        // 0.1 m cells, 6 x 3 m: a stub of wall up from the bottom to y = 1.4 at x = 3
        let (nx, ny) = (60, 30);
        let inside = (0..nx * ny)
            .map(|k| !((k % nx) == 30 && (k / nx) < 14))
            .collect();
        let m = CellMask::new(Point2::new(0.0, 0.0), 0.1, nx, ny, inside).unwrap();
        // from by the left wall to by the right one, both at y = 1.5
        let (from, to) = (Point2::new(0.15, 1.5), Point2::new(5.85, 1.5));
        let way = m.path_for(from, to, 0.3, 0.45).unwrap();
        assert_eq!(way.last(), Some(&to));
        assert_legs_clear(&m, from, &way, 0.3);
    }
}
