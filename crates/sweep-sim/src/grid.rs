//! The broad phase for robot–robot queries: a uniform grid of robot indices, updated
//! incrementally as robots move, so a robot meets only its neighbours (cost linear in
//! the number of robots, not quadratic).

use crate::scene::Body;
use std::collections::HashMap;
use sweep_core::{Point2, Real, Rect};

/// A uniform grid over a rectangle; points outside fall into the border cells.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    origin: Point2,
    /// 1 / the cell size (a point's cell is ⌊(p − origin) / cell⌋, computed as a
    /// product: monotone in p, which is all the queries need).
    inv_cell: Real,
    /// The last column's and row's indices, as reals.
    last: (Real, Real),
    columns: usize,
    /// Per cell: the first robot filed there ([`NONE`] for none); the others follow
    /// through `next`, in the order they entered the cell. (One index a cell rather
    /// than a list a cell: at 100 robots the lists' headers and buffers missed the
    /// cache on nearly every query.)
    head: Vec<u32>,
    /// Per robot: the next robot filed in its cell ([`NONE`] for the last).
    next: Vec<u32>,
    cell_of: Vec<usize>,
    /// Where a lone robot moved to since its cell was last filed (its cell is not
    /// needed while it is alone: see [`Grid::for_each_near`]).
    lone_at: Option<Point2>,
}

/// At most this many cells along a side.
const MAX_SIDE: usize = 4096;

/// No robot (the end of a cell's list).
const NONE: u32 = u32::MAX;

impl Grid {
    /// A grid over `bounds` with cells of about `cell` meters.
    pub(crate) fn new(bounds: Rect, cell: Real) -> Self {
        let finite = [bounds.min.x, bounds.min.y, bounds.max.x, bounds.max.y]
            .iter()
            .all(|v| v.is_finite())
            && bounds.width() < 1e9
            && bounds.height() < 1e9;
        let (origin, w, h) = if finite {
            (
                bounds.min,
                bounds.width().max(0.0),
                bounds.height().max(0.0),
            )
        } else {
            (Point2::origin(), 0.0, 0.0)
        };
        let cell = cell
            .max(w / MAX_SIDE as Real)
            .max(h / MAX_SIDE as Real)
            .max(1e-6);
        let columns = ((w / cell).ceil() as usize).clamp(1, MAX_SIDE);
        let rows = ((h / cell).ceil() as usize).clamp(1, MAX_SIDE);
        Self {
            origin,
            inv_cell: 1.0 / cell,
            last: ((columns - 1) as Real, (rows - 1) as Real),
            columns,
            head: vec![NONE; columns * rows],
            next: Vec::new(),
            cell_of: Vec::new(),
            lone_at: None,
        }
    }

    #[inline]
    fn coords(&self, p: Point2) -> (usize, usize) {
        let cx = (p.x - self.origin.x) * self.inv_cell;
        let cy = (p.y - self.origin.y) * self.inv_cell;
        // truncation is the floor for v ≥ 0; NaN and negatives go to cell 0, the far
        // side to the last cell (sides are at most MAX_SIDE cells, so u32 holds them)
        let clamp = |v: Real, last: Real| {
            if v > 0.0 {
                (if v < last { v } else { last }) as u32 as usize
            } else {
                0
            }
        };
        (clamp(cx, self.last.0), clamp(cy, self.last.1))
    }

    fn index(&self, p: Point2) -> usize {
        let (x, y) = self.coords(p);
        y * self.columns + x
    }

    /// Adds robot `id` (the next index) at `p`.
    pub(crate) fn insert(&mut self, id: usize, p: Point2) {
        debug_assert_eq!(id, self.cell_of.len());
        if let Some(at) = self.lone_at.take() {
            // no longer alone: file the first robot where it is
            self.refile(0, at);
        }
        let c = self.index(p);
        self.next.push(NONE);
        self.append(id, c);
        self.cell_of.push(c);
    }

    /// Files robot `id` last in cell `c`'s list.
    fn append(&mut self, id: usize, c: usize) {
        self.next[id] = NONE;
        let mut at = self.head[c];
        if at == NONE {
            self.head[c] = id as u32;
            return;
        }
        while self.next[at as usize] != NONE {
            at = self.next[at as usize];
        }
        self.next[at as usize] = id as u32;
    }

    /// Takes robot `id` out of cell `c`'s list (the others keep their order).
    fn unlink(&mut self, id: usize, c: usize) {
        let after = self.next[id];
        if self.head[c] as usize == id {
            self.head[c] = after;
            return;
        }
        let mut at = self.head[c];
        while at != NONE {
            if self.next[at as usize] as usize == id {
                self.next[at as usize] = after;
                return;
            }
            at = self.next[at as usize];
        }
    }

    /// Moves robot `id` to `p`.
    pub(crate) fn update(&mut self, id: usize, p: Point2) {
        if self.cell_of.len() == 1 {
            self.lone_at = Some(p);
        } else {
            self.refile(id, p);
        }
    }

    /// Puts robot `id` into the cell of `p`.
    fn refile(&mut self, id: usize, p: Point2) {
        let c = self.index(p);
        let old = self.cell_of[id];
        if c != old {
            self.unlink(id, old);
            self.append(id, c);
            self.cell_of[id] = c;
        }
    }

    /// Calls `visit` with every robot whose cell meets `region` grown by `margin`, cell
    /// by cell (rows, then columns), each cell's robots in the order they entered it; a
    /// lone robot is visited without the cell test (a broad phase: callers test the
    /// bodies themselves).
    pub(crate) fn for_each_near(&self, region: &Rect, margin: Real, mut visit: impl FnMut(usize)) {
        if self.cell_of.len() == 1 {
            visit(0);
            return;
        }
        let lo = self.coords(Point2::new(region.min.x - margin, region.min.y - margin));
        let hi = self.coords(Point2::new(region.max.x + margin, region.max.y + margin));
        for y in lo.1..=hi.1 {
            let row = y * self.columns;
            for &first in &self.head[row + lo.0..=row + hi.0] {
                let mut r = first;
                while r != NONE {
                    visit(r as usize);
                    r = self.next[r as usize];
                }
            }
        }
    }
}

/// Robots' bodies hashed by square cells of at least twice the largest radius, for the
/// overlap test of a robot being placed: unbounded (any world size, any spread), so a
/// new robot meets only the bodies of the 3 × 3 cells around it.
#[derive(Debug, Clone, Default)]
pub(crate) struct BodyHash {
    cell: Real,
    cells: HashMap<(i64, i64), Vec<u32>>,
    /// Bodies filed (the rest are filed on the next query).
    filed: usize,
}

impl BodyHash {
    fn key(&self, p: Point2) -> (i64, i64) {
        // `as` saturates: far or NaN points share the border keys, which is only slower
        (
            (p.x / self.cell).floor() as i64,
            (p.y / self.cell).floor() as i64,
        )
    }

    /// Forgets every filing (the bodies moved).
    pub(crate) fn clear(&mut self) {
        if self.filed == 0 {
            return;
        }
        self.cells.clear();
        self.filed = 0;
    }

    /// The first body (by index) that a disc at `c` of radius `r` overlaps, among
    /// `bodies`, whose radii are at most `max_radius`.
    pub(crate) fn first_overlap(
        &mut self,
        bodies: &[Body],
        max_radius: Real,
        c: Point2,
        r: Real,
    ) -> Option<usize> {
        let need = 2.0 * max_radius.max(r);
        if need > self.cell || self.filed > bodies.len() {
            self.cell = need.max(2.0 * self.cell).max(1e-9);
            self.clear();
        }
        for (i, b) in bodies.iter().enumerate().skip(self.filed) {
            let k = self.key(b.centre);
            self.cells.entry(k).or_default().push(i as u32);
        }
        self.filed = bodies.len();
        let (kx, ky) = self.key(c);
        let mut first: Option<usize> = None;
        for dx in -1..=1 {
            for dy in -1..=1 {
                let k = (kx.saturating_add(dx), ky.saturating_add(dy));
                for &i in self.cells.get(&k).map_or(&[][..], Vec::as_slice) {
                    let b = &bodies[i as usize];
                    if (b.centre - c).norm() < b.radius + r
                        && first.is_none_or(|f| (i as usize) < f)
                    {
                        first = Some(i as usize);
                    }
                }
            }
        }
        first
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_body_hash_finds_the_first_overlap_only() {
        let body = |x: Real, y: Real, radius: Real| Body {
            centre: Point2::new(x, y),
            radius,
            reflectivity: 0.5,
        };
        let mut bodies = vec![body(0.0, 0.0, 0.1), body(1e5, -1e5, 0.1)];
        let mut h = BodyHash::default();
        assert_eq!(
            h.first_overlap(&bodies, 0.1, Point2::new(0.15, 0.0), 0.1),
            Some(0)
        );
        assert_eq!(
            h.first_overlap(&bodies, 0.1, Point2::new(0.25, 0.0), 0.1),
            None
        );
        assert_eq!(
            h.first_overlap(&bodies, 0.1, Point2::new(1e5, -1e5), 0.01),
            Some(1)
        );
        // a big newcomer re-files with larger cells and still sees both small ones
        bodies.push(body(3.0, 0.0, 0.1));
        assert_eq!(
            h.first_overlap(&bodies, 0.1, Point2::new(2.0, 0.0), 2.5),
            Some(0)
        );
        bodies.truncate(1);
        h.clear();
        assert_eq!(
            h.first_overlap(&bodies, 0.1, Point2::new(3.0, 0.0), 0.1),
            None
        );
    }

    /// The robots `g` files near (x, y), within 0.1 m.
    fn near(g: &Grid, x: Real, y: Real) -> Vec<usize> {
        let r = Rect::new(Point2::new(x - 0.1, y - 0.1), Point2::new(x + 0.1, y + 0.1)).unwrap();
        let mut v = Vec::new();
        g.for_each_near(&r, 0.0, |i| v.push(i));
        v
    }

    /// A 10 × 10 m floor and its grid of 1 m cells.
    fn ten_metres() -> (Rect, Grid) {
        let bounds = Rect::new(Point2::new(0.0, 0.0), Point2::new(10.0, 10.0)).unwrap();
        (bounds, Grid::new(bounds, 1.0))
    }

    #[test]
    fn finds_neighbours_only() {
        let (_, mut g) = ten_metres();
        g.insert(0, Point2::new(0.5, 0.5));
        g.insert(1, Point2::new(5.5, 5.5));
        g.insert(2, Point2::new(20.0, -3.0)); // outside: a border cell
        assert_eq!(near(&g, 0.5, 0.5), vec![0]);
        assert_eq!(near(&g, 9.9, 0.1), vec![2]);
        g.update(1, Point2::new(0.7, 0.2));
        let mut v = near(&g, 0.5, 0.5);
        v.sort_unstable();
        assert_eq!(v, vec![0, 1]);
        assert!(near(&g, 5.5, 5.5).is_empty());
    }

    #[test]
    fn a_cell_lists_its_robots_in_the_order_they_entered() {
        let (_, mut g) = ten_metres();
        for (id, x) in [(0, 0.2), (1, 0.4), (2, 0.6), (3, 5.5)] {
            g.insert(id, Point2::new(x, 0.5));
        }
        assert_eq!(near(&g, 0.5, 0.5), vec![0, 1, 2]);
        // the middle one leaves and comes back: last now; the first leaves too
        g.update(1, Point2::new(5.2, 0.5));
        g.update(0, Point2::new(5.7, 0.5));
        assert_eq!(near(&g, 0.5, 0.5), vec![2]);
        assert_eq!(near(&g, 5.5, 0.5), vec![3, 1, 0]);
        g.update(1, Point2::new(0.3, 0.5));
        g.update(3, Point2::new(0.8, 0.5));
        assert_eq!(near(&g, 0.5, 0.5), vec![2, 1, 3]);
        assert_eq!(near(&g, 5.5, 0.5), vec![0]);
    }

    #[test]
    fn a_lone_robot_is_filed_when_another_comes() {
        let (all, mut g) = ten_metres();
        g.insert(0, Point2::new(0.5, 0.5));
        g.update(0, Point2::new(7.5, 7.5));
        let mut v = Vec::new();
        g.for_each_near(&all, 0.0, |i| v.push(i));
        assert_eq!(v, vec![0]);
        g.insert(1, Point2::new(0.5, 0.5));
        assert_eq!(near(&g, 7.5, 7.5), vec![0]);
        assert_eq!(near(&g, 0.5, 0.5), vec![1]);
    }
}
