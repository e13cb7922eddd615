//! What [`Lanes`](super::Lanes) knows of the region it covers: a grid of cells over the
//! region's bounds with the region's own cells, the known walls' distance, the
//! obstacles its sensors found, what its footprint swept, and the lanes.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use sweep_core::{CoverageRegion, Point2, Real};

/// The most cells a region map holds; larger regions get larger cells.
pub(super) const MAX_CELLS: usize = 1_000_000;

/// The share of the body's radius the map counts as swept around the centre: a little
/// less than the body, for the estimate's error.
const FOOTPRINT: Real = 0.98;

/// A gap is worth a visit when its footprint sweeps this many cells not swept yet.
const MIN_GAP_CELLS: u16 = 2;

/// A target planned (or given up) this many times is not planned again.
pub(super) const MAX_TRIES: u8 = 4;

/// Offsets of the cells whose centres lie within `radius` of a cell's centre.
fn stencil(radius: Real, cell: Real) -> Vec<(i32, i32)> {
    let reach = (radius / cell).ceil() as i32;
    let mut out = Vec::new();
    for dj in -reach..=reach {
        for di in -reach..=reach {
            if Real::from(di).hypot(Real::from(dj)) * cell <= radius {
                out.push((di, dj));
            }
        }
    }
    out
}

/// The knowledge grid of one region.
#[derive(Debug, Clone)]
pub(super) struct RegionMap {
    origin: Point2,
    cell: Real,
    nx: usize,
    ny: usize,
    /// Lanes run along x (else along y).
    along_x: bool,
    /// The cell's centre lies in the region.
    inside: Vec<bool>,
    /// Distance from the cell's centre to the region's boundary (in meters; 0 outside).
    wall: Vec<Real>,
    /// The sensors or a bump found an obstacle in the cell.
    obstacle: Vec<bool>,
    /// Obstacle cells within `clear` of the cell's centre.
    near_clear: Vec<u16>,
    /// Obstacle cells within `pass` of the cell's centre.
    near_pass: Vec<u16>,
    /// The footprint covered the cell's centre.
    swept: Vec<bool>,
    /// How many cells are swept.
    swept_cells: usize,
    /// The cell lies on a lane.
    lane: Vec<bool>,
    /// A lane cell the robot's centre passed close to.
    done: Vec<bool>,
    /// Per row (or column, as the lanes run) of cells: where its lane's line lies
    /// across the lanes (NaN off the lanes).
    lane_line: Vec<Real>,
    /// How often a target at the cell failed.
    tries: Vec<u8>,
    /// A way closer than `pass` to what the robot knows, beyond `escape` from its
    /// start, that a relaxed path squeezed through and the robot then failed on: no
    /// path runs through it again but within `escape` of its start, as a strict one.
    closed: Vec<bool>,
    /// The cells of the last path that squeezed so (empty after a strict one).
    squeeze: Vec<Cell>,
    /// Distance of a target's centre from walls and obstacles (in meters).
    clear: Real,
    /// Distance of a path's centre from walls and obstacles (in meters).
    pass: Real,
    /// The footprint's radius the map counts as swept (in meters).
    footprint: Real,
    clear_stencil: Vec<(i32, i32)>,
    pass_stencil: Vec<(i32, i32)>,
    swept_stencil: Vec<(i32, i32)>,
    done_stencil: Vec<(i32, i32)>,
    /// How far a path may run through cells closer than `pass` to what the robot knows,
    /// from its start (in meters).
    escape: Real,
    /// Scratch of the path search.
    cost: Vec<Real>,

    parent: Vec<u32>,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
    /// Scratch of [`reachable_swept_share`](Self::reachable_swept_share): cells the
    /// footprint can reach.
    useful: Vec<bool>,
    /// How many free cells not swept yet lie within the footprint's reach of each cell
    /// (kept up to date as cells are swept or marked: the gaps' gains).
    unswept_near: Vec<u16>,
    /// The cell is a gap target ([`is_gap`](Self::is_gap)), kept up to date as gains,
    /// marks and tries change, so a plan of the gaps does not scan the region.
    gap: Vec<bool>,
    /// How many cells are gap targets.
    gap_count: usize,
    /// `gap` and `gap_count` are not kept (none asked for the gaps yet, or many cells
    /// changed): the next [`find_gaps`](Self::find_gaps) makes them anew.
    gaps_stale: bool,
}

/// A cell index.
pub(super) type Cell = usize;

impl RegionMap {
    /// The map of `region` for lanes `spacing` apart, with cells of `cell` meters (made
    /// larger when the region would need more than [`MAX_CELLS`]); targets keep `clear`
    /// and paths `pass` meters between the robot's centre and what it knows.
    pub(super) fn new(
        region: &CoverageRegion<'_>,
        cell: Real,
        spacing: Real,
        clear: Real,
        pass: Real,
    ) -> Self {
        let b = region.bounds;
        let mut cell = cell;
        let count = |c: Real| (b.width() / c).ceil().max(1.0) * (b.height() / c).ceil().max(1.0);
        while count(cell) > MAX_CELLS as Real {
            cell *= 1.5;
        }
        let nx = (b.width() / cell).ceil().max(1.0) as usize;
        let ny = (b.height() / cell).ceil().max(1.0) as usize;
        let n = nx * ny;
        let mut map = Self {
            origin: b.min,
            cell,
            nx,
            ny,
            along_x: b.width() >= b.height(),
            inside: vec![false; n],
            wall: vec![0.0; n],
            obstacle: vec![false; n],
            near_clear: vec![0; n],
            near_pass: vec![0; n],
            swept: vec![false; n],
            swept_cells: 0,
            lane: vec![false; n],
            done: vec![false; n],
            lane_line: vec![Real::NAN; nx.max(ny)],
            tries: vec![0; n],
            closed: vec![false; n],
            squeeze: Vec::new(),
            clear,
            pass,
            clear_stencil: stencil(clear, cell),
            pass_stencil: stencil(pass, cell),
            footprint: FOOTPRINT * region.radius,
            swept_stencil: stencil(FOOTPRINT * region.radius, cell),
            done_stencil: stencil(0.35 * spacing, cell),
            escape: 2.0 * region.radius,
            cost: vec![Real::INFINITY; n],

            parent: vec![u32::MAX; n],
            heap: BinaryHeap::new(),
            useful: vec![false; n],
            unswept_near: vec![0; n],
            gap: vec![false; n],
            gap_count: 0,
            gaps_stale: true,
        };
        for j in 0..ny {
            for i in 0..nx {
                let p = map.centre(j * nx + i);
                map.inside[j * nx + i] =
                    b.contains(&p) && region.cells.is_none_or(|c| c.contains(p));
            }
        }
        // every free cell counts in the gains of the cells its footprint reaches
        // (the gaps are found once the walls' distance is known)
        for k in 0..n {
            if map.inside[k] {
                for idx in 0..map.swept_stencil.len() {
                    let (di, dj) = map.swept_stencil[idx];
                    if let Some(m) = map.offset(k, di, dj) {
                        let c = &mut map.unswept_near[m];
                        *c = c.saturating_add(1);
                    }
                }
            }
        }
        map.distance_to_boundary(region);
        map.lay_lanes(region, spacing);
        map
    }

    /// Fills `wall`: the distance to the bounds' edge, lowered by a chamfer transform
    /// from the cells outside the region (whose edge is half a cell from their centre).
    fn distance_to_boundary(&mut self, region: &CoverageRegion<'_>) {
        let b = region.bounds;
        let h = 0.5 * self.cell;
        for k in 0..self.inside.len() {
            self.wall[k] = if self.inside[k] {
                let p = self.centre(k);
                (p.x - b.min.x)
                    .min(b.max.x - p.x)
                    .min(p.y - b.min.y)
                    .min(b.max.y - p.y)
                    + h
            } else {
                0.0
            };
        }
        let (nx, ny) = (self.nx, self.ny);
        let (a, d) = (self.cell, self.cell * std::f64::consts::SQRT_2);
        let forward = [(-1, 0, a), (-1, -1, d), (0, -1, a), (1, -1, d)];
        for pass in 0..2 {
            for jj in 0..ny {
                for ii in 0..nx {
                    let (i, j) = if pass == 0 {
                        (ii, jj)
                    } else {
                        (nx - 1 - ii, ny - 1 - jj)
                    };
                    let k = j * nx + i;
                    let mut best = self.wall[k];
                    for &(di, dj, w) in &forward {
                        let (di, dj) = if pass == 0 { (di, dj) } else { (-di, -dj) };
                        if let Some(n) = self.offset(k, di, dj) {
                            best = best.min(self.wall[n] + w);
                        }
                    }
                    self.wall[k] = best;
                }
            }
        }
        for w in &mut self.wall {
            *w = (*w - h).max(0.0);
        }
    }

    /// Marks the lane cells: the outer rows (or columns) the nearest to `clear` from the
    /// bounds' edges on the room's side, and between them as few lanes as keep their
    /// lines at most `spacing` apart, evenly spaced. A lane's line lies within half a
    /// cell of its row's centres: the robot drives the line (see [`Self::goal_point`]),
    /// so rounding to cells neither widens a gap nor adds a lane. (Spaced in whole
    /// cells instead, the lanes of a 3.75 m room were 0.28 m apart for a 0.34 m body,
    /// 13 of them where 12 keep the overlap asked for.)
    fn lay_lanes(&mut self, region: &CoverageRegion<'_>, spacing: Real) {
        let b = region.bounds;
        let (lo, hi, origin) = if self.along_x {
            (b.min.y, b.max.y, self.origin.y)
        } else {
            (b.min.x, b.max.x, self.origin.x)
        };
        let across = if self.along_x { self.ny } else { self.nx };
        let along = if self.along_x { self.nx } else { self.ny };
        let last_row = (across - 1) as Real;
        // the row whose centre is nearest `v`, rounded toward the middle
        let row_at = |v: Real, up: bool| {
            let f = (v - origin) / self.cell - 0.5;
            (if up { f.ceil() } else { f.floor() }).clamp(0.0, last_row) as usize
        };
        let (first, last) = (
            row_at(lo + self.clear, true),
            row_at(hi - self.clear, false),
        );
        let row_centre = |row: usize| origin + (row as Real + 0.5) * self.cell;
        let lines: Vec<(usize, Real)> = if first >= last {
            let row = row_at(0.5 * (lo + hi), false);
            vec![(row, row_centre(row))]
        } else {
            // as few lanes as keep them at most `spacing` apart, evenly between the
            // outer rows' centres: each on the row nearest its line, driven on the line
            let (a, b) = (row_centre(first), row_centre(last));
            let count = ((b - a) / spacing - 1e-9).ceil().max(1.0) as usize + 1;
            (0..count)
                .map(|k| {
                    let at = a + (b - a) * k as Real / (count - 1) as Real;
                    let row = ((at - origin) / self.cell - 0.5).round().max(0.0) as usize;
                    (row.clamp(first, last), at)
                })
                .collect()
        };
        for (row, at) in lines {
            self.lane_line[row] = at;
            for u in 0..along {
                let k = if self.along_x {
                    row * self.nx + u
                } else {
                    u * self.nx + row
                };
                self.lane[k] = true;
            }
        }
    }

    /// The cell `(di, dj)` from `k`, if on the grid.
    fn offset(&self, k: Cell, di: i32, dj: i32) -> Option<Cell> {
        let i = (k % self.nx).checked_add_signed(isize::try_from(di).ok()?)?;
        let j = (k / self.nx).checked_add_signed(isize::try_from(dj).ok()?)?;
        (i < self.nx && j < self.ny).then_some(j * self.nx + i)
    }

    /// Where the robot's centre aims for at cell `k`: on a lane, the point of the
    /// lane's line level with the cell's centre; elsewhere the centre.
    pub(super) fn goal_point(&self, k: Cell) -> Point2 {
        let c = self.centre(k);
        let row = if self.along_x {
            k / self.nx
        } else {
            k % self.nx
        };
        match self.lane_line.get(row) {
            Some(&at) if self.lane[k] && at.is_finite() => {
                if self.along_x {
                    Point2::new(c.x, at)
                } else {
                    Point2::new(at, c.y)
                }
            }
            _ => c,
        }
    }

    /// The centre of cell `k`.
    pub(super) fn centre(&self, k: Cell) -> Point2 {
        sweep_core::cell_centre(self.origin, self.cell, k % self.nx, k / self.nx)
    }

    /// The cell holding `p`, clamped to the grid.
    pub(super) fn cell_at(&self, p: Point2) -> Cell {
        let f = |v: Real, n: usize| (v / self.cell).floor().clamp(0.0, (n - 1) as Real) as usize;
        f(p.y - self.origin.y, self.ny) * self.nx + f(p.x - self.origin.x, self.nx)
    }

    /// The cell size (in meters).
    pub(super) fn cell(&self) -> Real {
        self.cell
    }

    /// The robot's centre may be the goal of a target at `k`.
    fn is_clear(&self, k: Cell) -> bool {
        self.inside[k] && self.wall[k] >= self.clear && self.near_clear[k] == 0
    }

    /// The robot's centre may pass through `k`.
    pub(super) fn is_passable(&self, k: Cell) -> bool {
        self.inside[k] && self.wall[k] >= self.pass && self.near_pass[k] == 0
    }

    /// How far `p`'s cell is from the region's edge (0 outside the region).
    pub(super) fn wall_distance(&self, p: Point2) -> Real {
        let k = self.cell_at(p);
        if self.inside[k] { self.wall[k] } else { 0.0 }
    }

    /// Whether the footprint swept `p`'s cell.
    #[cfg(test)]
    pub(super) fn swept_at(&self, p: Point2) -> bool {
        self.swept[self.cell_at(p)]
    }

    /// Whether an obstacle is marked at `p`'s cell.
    #[cfg(test)]
    pub(super) fn obstacle_at(&self, p: Point2) -> bool {
        self.obstacle[self.cell_at(p)]
    }

    /// Whether `p` is in a known wall's or obstacle's reach: a reading there is
    /// explained by the region's boundary.
    pub(super) fn near_boundary(&self, p: Point2) -> bool {
        self.wall_distance(p) < 2.0 * self.cell
    }

    /// Records an obstacle at `p` (a point on the grid). Returns whether it is new.
    pub(super) fn mark_obstacle(&mut self, p: Point2) -> bool {
        let k = self.cell_at(p);
        if self.obstacle[k] || !self.inside[k] {
            return false;
        }
        if !self.swept[k] {
            self.uncount_free_near(k);
        }
        self.obstacle[k] = true;
        for idx in 0..self.clear_stencil.len() {
            let (di, dj) = self.clear_stencil[idx];
            if let Some(n) = self.offset(k, di, dj) {
                self.near_clear[n] = self.near_clear[n].saturating_add(1);
                self.refresh_gap(n);
            }
        }
        for idx in 0..self.pass_stencil.len() {
            let (di, dj) = self.pass_stencil[idx];
            if let Some(n) = self.offset(k, di, dj) {
                self.near_pass[n] = self.near_pass[n].saturating_add(1);
            }
        }
        true
    }

    /// The robot's centre is at `p`: the footprint sweeps, lane cells nearby are done.
    pub(super) fn visit(&mut self, p: Point2) {
        let k = self.cell_at(p);
        // the cells whose centres the footprint at `p` itself covers (a stencil about
        // the cell's centre would lose a row to rounding: a gap between lanes)
        let reach = (self.footprint / self.cell).ceil() as i32 + 1;
        let f2 = self.footprint * self.footprint;
        for dj in -reach..=reach {
            for di in -reach..=reach {
                if let Some(n) = self.offset(k, di, dj)
                    && !self.swept[n]
                    && (self.centre(n) - p).norm_squared() <= f2
                {
                    if self.inside[n] && !self.obstacle[n] {
                        self.uncount_free_near(n);
                    }
                    self.swept[n] = true;
                    self.swept_cells += 1;
                }
            }
        }
        for idx in 0..self.done_stencil.len() {
            let (di, dj) = self.done_stencil[idx];
            if let Some(n) = self.offset(k, di, dj) {
                self.done[n] = true;
            }
        }
    }

    /// How many cells the footprint swept.
    pub(super) fn swept_cells(&self) -> usize {
        self.swept_cells
    }

    /// Forgets every target's tries, so the targets given up (tried [`MAX_TRIES`]
    /// times, or near where the robot struggled or thrashed) are planned again, when
    /// one of them still has floor to sweep: a lane cell not done, or a cell from which
    /// the footprint sweeps a gap. Returns whether it did. The squeezes a relaxed path
    /// failed through stay closed.
    pub(super) fn try_given_up_again(&mut self) -> bool {
        let worth = |m: &Self, k: Cell| {
            m.tries[k] >= MAX_TRIES
                && m.is_clear(k)
                && ((m.lane[k] && !m.done[k]) || m.unswept_near[k] >= MIN_GAP_CELLS)
        };
        let any = (0..self.tries.len()).any(|k| worth(self, k));
        if any {
            self.tries.fill(0);
            self.gaps_stale = true;
        }
        any
    }

    /// A target at `k` failed once more.
    pub(super) fn failed(&mut self, k: Cell) {
        self.tries[k] = self.tries[k].saturating_add(1);
        self.refresh_gap(k);
    }

    /// Gives up every target within `radius` of `p` (the robot struggled there: what
    /// it could not reach is behind something it cannot see).
    pub(super) fn abandon_near(&mut self, p: Point2, radius: Real) {
        let k = self.cell_at(p);
        let reach = (radius / self.cell).ceil() as i32;
        let r2 = radius * radius;
        for dj in -reach..=reach {
            for di in -reach..=reach {
                if let Some(n) = self.offset(k, di, dj)
                    && (self.centre(n) - p).norm_squared() <= r2
                {
                    self.tries[n] = MAX_TRIES;
                    self.refresh_gap(n);
                }
            }
        }
    }

    /// The robot failed on the last path: where it ran closer than `pass` to what the
    /// robot knows beyond `escape` from its start (a gap between marks the body may not
    /// fit through), no path runs again.
    pub(super) fn close_squeeze(&mut self) {
        for &k in &self.squeeze {
            self.closed[k] = true;
        }
        self.squeeze.clear();
    }

    /// Whether a lane target at `k` is still to do.
    fn is_lane_target(&self, k: Cell) -> bool {
        self.lane[k] && !self.done[k] && self.tries[k] < MAX_TRIES && self.is_clear(k)
    }

    /// Takes free cell `k` out of the gains of the cells whose footprint reaches it (it
    /// was swept or marked): the footprint's stencil is symmetric, so those are the
    /// cells `k`'s footprint reaches. A cell whose gain falls below the threshold stops
    /// being a gap.
    #[expect(
        clippy::inline_always,
        reason = "once a newly swept cell, measured: left to the compiler it is a call"
    )]
    #[inline(always)]
    fn uncount_free_near(&mut self, k: Cell) {
        for idx in 0..self.swept_stencil.len() {
            let (di, dj) = self.swept_stencil[idx];
            if let Some(n) = self.offset(k, di, dj) {
                let before = self.unswept_near[n];
                self.unswept_near[n] = before.saturating_sub(1);
                if before == MIN_GAP_CELLS {
                    self.refresh_gap(n);
                }
            }
        }
    }

    /// Whether `k` is a gap target: a clear cell, not given up, from which the
    /// footprint would sweep at least [`MIN_GAP_CELLS`] free cells not swept yet (a
    /// sliver of a cell or two is not worth the way).
    fn is_gap(&self, k: Cell) -> bool {
        self.tries[k] < MAX_TRIES && self.is_clear(k) && self.unswept_near[k] >= MIN_GAP_CELLS
    }

    /// Brings `gap[k]` (and the count) up to date after what it depends on changed
    /// (nothing while they are not kept).
    fn refresh_gap(&mut self, k: Cell) {
        if self.gaps_stale {
            return;
        }
        let now = self.is_gap(k);
        if now != self.gap[k] {
            self.gap[k] = now;
            if now {
                self.gap_count += 1;
            } else {
                self.gap_count -= 1;
            }
        }
    }

    /// Whether some cell is a gap target; makes the flags anew first when they are not
    /// kept, and keeps them from then on.
    fn find_gaps(&mut self) -> bool {
        if self.gaps_stale {
            self.gaps_stale = false;
            self.gap_count = 0;
            for k in 0..self.gap.len() {
                let now = self.is_gap(k);
                self.gap[k] = now;
                self.gap_count += usize::from(now);
            }
        }
        self.gap_count > 0
    }

    /// The nearest target from `from` by a shortest path through passable cells: a
    /// lane cell to do, else (when `gaps`) a cell from which the footprint sweeps
    /// something new. Returns the target and the path's cells from `from` to it.
    pub(super) fn nearest_target(&mut self, from: Cell, gaps: bool) -> Option<(Cell, Vec<Cell>)> {
        if gaps && !self.find_gaps() {
            return None;
        }
        // Paths keep `pass` from what the robot knows beyond `escape` from the start;
        // when nothing is reachable so, any free cell will do: the marks of a noisy
        // estimate may have closed a way the robot fits through (a target it cannot
        // reach costs its tries, and is dropped).
        // Last, marks within `escape` of the start may be crossed: marks of a noisy
        // estimate round a robot in a narrow pocket (between furniture and a wall) can
        // close it in, where it would walk at random until its budget ran out.
        // A relaxed path's squeeze (what a strict one would not run through) is kept:
        // when the robot fails on it, `close_squeeze` closes it for good.
        let strict = self.escape;
        self.squeeze.clear();
        if let Some(found) = self.search(from, gaps, strict, 0.0) {
            return Some(found);
        }
        let found = self
            .search(from, gaps, Real::INFINITY, 0.0)
            .or_else(|| self.search(from, gaps, Real::INFINITY, strict));
        if let Some((_, path)) = &found {
            // the cells a strict path would not have run through
            self.squeeze = path
                .iter()
                .copied()
                .filter(|&k| !self.is_passable(k) && self.cost[k] > strict)
                .collect();
        }
        found
    }

    /// [`nearest_target`](Self::nearest_target) with paths closer than `pass` to what
    /// the robot knows only within `escape` of the start, and through marked cells only
    /// within `through_marks` of it.
    fn search(
        &mut self,
        from: Cell,
        gaps: bool,
        escape: Real,
        through_marks: Real,
    ) -> Option<(Cell, Vec<Cell>)> {
        self.cost.iter_mut().for_each(|c| *c = Real::INFINITY);
        self.heap.clear();
        self.cost[from] = 0.0;
        self.parent[from] = u32::MAX;
        self.heap.push(Reverse((0, from as u32)));
        let (a, d) = (self.cell, self.cell * std::f64::consts::SQRT_2);
        let steps = [
            (1, 0, a),
            (-1, 0, a),
            (0, 1, a),
            (0, -1, a),
            (1, 1, d),
            (1, -1, d),
            (-1, 1, d),
            (-1, -1, d),
        ];
        while let Some(Reverse((key, k))) = self.heap.pop() {
            let k = k as usize;
            let c = self.cost[k];
            if key > c.to_bits() {
                continue;
            }
            let hit = if gaps {
                self.gap[k]
            } else {
                self.is_lane_target(k) && self.is_run_end(k)
            };
            if hit {
                let mut path = vec![k];
                let mut at = k;
                while self.parent[at] != u32::MAX {
                    at = self.parent[at] as usize;
                    path.push(at);
                }
                path.reverse();
                return Some((k, path));
            }
            // The robot may stand closer to a wall or an obstacle than a path keeps (it
            // found the obstacle there, or the estimate moved): a path may run through
            // free cells closer than that within `escape` of the start.
            if !self.is_passable(k) && (c > escape || (self.closed[k] && c > self.escape)) {
                continue;
            }
            for &(di, dj, w) in &steps {
                let Some(n) = self.offset(k, di, dj) else {
                    continue;
                };
                let nc = c + w;
                if !self.inside[n] || (self.obstacle[n] && nc > through_marks) {
                    continue;
                }
                if nc < self.cost[n] {
                    self.cost[n] = nc;
                    self.parent[n] = k as u32;
                    // non-negative costs: their bits order as the numbers do
                    self.heap.push(Reverse((nc.to_bits(), n as u32)));
                }
            }
        }
        None
    }

    /// Whether lane target `k` ends its run of lane targets along the lane (on one side
    /// or both): a run entered at an end is driven whole, where one entered in the
    /// middle leaves a stub to come back for.
    fn is_run_end(&self, k: Cell) -> bool {
        let (di, dj) = if self.along_x { (1, 0) } else { (0, 1) };
        let target = |n: Option<Cell>| n.is_some_and(|n| self.is_lane_target(n));
        !target(self.offset(k, di, dj)) || !target(self.offset(k, -di, -dj))
    }

    /// From lane cell `k`, the last cell of the longer run of lane cells still to do
    /// along the lane, in either direction (`k` itself when there is none).
    pub(super) fn run_end(&self, k: Cell) -> Cell {
        let (di, dj) = if self.along_x { (1, 0) } else { (0, 1) };
        let walk = |sign: i32| {
            let (mut at, mut len) = (k, 0usize);
            while let Some(n) = self.offset(at, sign * di, sign * dj) {
                if !self.is_lane_target(n) {
                    break;
                }
                at = n;
                len += 1;
            }
            (at, len)
        };
        let (plus, minus) = (walk(1), walk(-1));
        if plus.1 >= minus.1 { plus.0 } else { minus.0 }
    }

    /// Where a lane run ending at cell `end` (coming from `from`) ends: the cell's
    /// [goal point](Self::goal_point), moved on along the lane to `clear` from the wall when the wall is what
    /// ends it (so the last half cell along a wall is swept too).
    pub(super) fn run_end_point(&self, from: Cell, end: Cell) -> Point2 {
        let centre = self.goal_point(end);
        let dir = centre - self.goal_point(from);
        let len = dir.norm();
        if len <= 0.0 {
            return centre;
        }
        let (di, dj) = if self.along_x {
            (dir.x.signum() as i32, 0)
        } else {
            (0, dir.y.signum() as i32)
        };
        let walled = self
            .offset(end, di, dj)
            .is_none_or(|n| self.near_clear[n] == 0 && self.wall[n] < self.clear);
        if !walled {
            return centre;
        }
        let extra = (self.wall[end] - self.clear).clamp(0.0, self.cell);
        centre + dir * (extra / len)
    }

    /// Whether the straight line from `a` to `b` stays in passable cells (sampled at
    /// half a cell).
    pub(super) fn line_passable(&self, a: Point2, b: Point2) -> bool {
        let d = b - a;
        let n = (d.norm() / (0.5 * self.cell)).ceil().max(1.0) as usize;
        (1..=n).all(|s| self.is_passable(self.cell_at(a + d * (s as Real / n as Real))))
    }

    /// Whether `k` is on a lane.
    pub(super) fn is_lane(&self, k: Cell) -> bool {
        self.lane[k]
    }

    /// The share of the region's free cells the footprint swept (free: not an
    /// obstacle).
    pub(super) fn swept_share(&self) -> Real {
        self.swept_among(|m, k| m.inside[k] && !m.obstacle[k])
    }

    /// The share of the cells `counted` says count that are swept (1 when none count).
    fn swept_among(&self, counted: impl Fn(&Self, Cell) -> bool) -> Real {
        let (mut all, mut swept) = (0usize, 0usize);
        for k in 0..self.inside.len() {
            if counted(self, k) {
                all += 1;
                swept += usize::from(self.swept[k]);
            }
        }
        if all == 0 {
            1.0
        } else {
            swept as Real / all as Real
        }
    }

    /// The share of the cells the footprint can reach (within its radius of a cell the
    /// centre may be a target at) that it swept: what is left that lanes and gaps could
    /// still sweep. 1 when nothing is reachable.
    pub(super) fn reachable_swept_share(&mut self) -> Real {
        self.useful.iter_mut().for_each(|u| *u = false);
        for k in 0..self.inside.len() {
            if !self.is_clear(k) {
                continue;
            }
            for idx in 0..self.swept_stencil.len() {
                let (di, dj) = self.swept_stencil[idx];
                if let Some(n) = self.offset(k, di, dj)
                    && self.inside[n]
                    && !self.obstacle[n]
                {
                    self.useful[n] = true;
                }
            }
        }
        self.swept_among(|m, k| m.useful[k])
    }

    /// Whether the map was made for `region` (same bounds, same own cells).
    pub(super) fn is_for(&self, region: &CoverageRegion<'_>) -> bool {
        let b = region.bounds;
        self.origin == b.min
            && self.nx == (b.width() / self.cell).ceil().max(1.0) as usize
            && self.ny == (b.height() / self.cell).ceil().max(1.0) as usize
            && (0..self.inside.len()).all(|k| {
                let p = self.centre(k);
                self.inside[k] == (b.contains(&p) && region.cells.is_none_or(|c| c.contains(p)))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sweep_core::{CellMask, Rect, Vector2};

    /// The lanes' lines of `map`, across the lanes, in order.
    fn lines(map: &RegionMap) -> Vec<Real> {
        map.lane_line
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .collect()
    }

    #[test]
    fn lanes_are_as_few_as_keep_them_the_spacing_apart_and_driven_on_their_lines() {
        // the office's rooms (3.75 m across the lanes) and corridor parts (2 m), the
        // vacuum's 0.17 m radius, Lanes' defaults: cells of 42.5 mm, lanes at most
        // 306 mm apart, the outer ones 187 mm from the walls
        let (r, spacing) = (0.17, 0.306);
        for (width, height, count) in [(3.75, 4.0, 12), (3.75, 2.0, 7), (2.0, 1.0, 3)] {
            let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(width, height)).unwrap();
            let region = CoverageRegion::new(room, None, r, 0.3);
            let map = RegionMap::new(&region, 0.25 * r, spacing, 1.1 * r, 1.025 * r);
            let lines = lines(&map);
            assert_eq!(lines.len(), count, "{width} x {height}: {lines:?}");
            let gaps: Vec<Real> = lines.windows(2).map(|w| w[1] - w[0]).collect();
            for g in &gaps {
                // evenly spread, none wider than asked, and one lane fewer would be
                assert!((g - gaps[0]).abs() < 1e-9 && *g <= spacing, "{gaps:?}");
            }
            let span = lines[count - 1] - lines[0];
            assert!(
                span / (count - 2) as Real > spacing,
                "{count} lanes are one too many"
            );
            // the robot aims for the line, within half a cell of its row's centres
            for k in (0..map.lane.len()).filter(|&k| map.lane[k]) {
                let (goal, centre) = (map.goal_point(k), map.centre(k));
                let across = if map.along_x { goal.y } else { goal.x };
                assert!(lines.iter().any(|l| (l - across).abs() < 1e-12));
                assert!((goal - centre).norm() <= 0.5 * map.cell + 1e-12);
            }
        }
    }

    /// The gains as a scan of every free cell finds them: for each clear cell with
    /// tries left, how many free cells not swept its footprint reaches (0 elsewhere).
    fn gains_by_scan(map: &RegionMap) -> Vec<Real> {
        let mut gain = vec![0.0; map.inside.len()];
        for k in 0..map.inside.len() {
            if !map.inside[k] || map.obstacle[k] || map.swept[k] {
                continue;
            }
            for &(di, dj) in &map.swept_stencil {
                if let Some(n) = map.offset(k, di, dj)
                    && map.tries[n] < MAX_TRIES
                    && map.is_clear(n)
                {
                    gain[n] += 1.0;
                }
            }
        }
        gain
    }

    #[test]
    fn the_gaps_kept_up_to_date_are_the_gaps_a_scan_finds() {
        use rand::{Rng, SeedableRng};
        // an L-shaped region (a mask), visits along random walks, marks here and there,
        // targets tried, given up near a point and tried again: every 100 changes the
        // kept gains and gap flags give the scan's gaps
        let r = 0.17;
        let (cols, rows) = (30usize, 20usize);
        let inside: Vec<bool> = (0..rows)
            .flat_map(|j| (0..cols).map(move |i| i < 12 || j < 8))
            .collect();
        let cells = CellMask::new(Point2::new(0.0, 0.0), 0.1, cols, rows, inside).unwrap();
        let bounds = Rect::new(Point2::new(0.0, 0.0), Point2::new(3.0, 2.0)).unwrap();
        let region = CoverageRegion::new(bounds, Some(&cells), r, 0.3);
        let mut map = RegionMap::new(&region, 0.25 * r, 0.306, 1.1 * r, 1.025 * r);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut p = Point2::new(0.5, 0.5);
        for step in 0..3_000 {
            match rng.random_range(0..40) {
                0..4 => {
                    let q = Point2::new(rng.random_range(0.0..3.0), rng.random_range(0.0..2.0));
                    map.mark_obstacle(q);
                }
                4..8 => {
                    // a target tried up to the limit: no longer a gap
                    let k = rng.random_range(0..map.inside.len());
                    for _ in 0..rng.random_range(1..=MAX_TRIES) {
                        map.failed(k);
                    }
                }
                8 => {
                    let q = Point2::new(rng.random_range(0.0..3.0), rng.random_range(0.0..2.0));
                    map.abandon_near(q, 0.3);
                }
                _ => {
                    let step_to = p + Vector2::new(
                        rng.random_range(-0.05..0.05),
                        rng.random_range(-0.05..0.05),
                    );
                    p = Point2::new(step_to.x.clamp(0.0, 2.99), step_to.y.clamp(0.0, 1.99));
                    map.visit(p);
                }
            }
            // now and then every target is tried again: the flags are made anew once
            if step % 1_000 == 550 {
                map.try_given_up_again();
            }
            if step % 100 == 0 {
                let any = map.find_gaps();
                let gains = gains_by_scan(&map);
                for (k, &gain) in gains.iter().enumerate() {
                    if map.tries[k] < MAX_TRIES && map.is_clear(k) {
                        assert_eq!(
                            Real::from(map.unswept_near[k]),
                            gain,
                            "cell {k}, step {step}"
                        );
                    }
                    assert_eq!(
                        map.gap[k],
                        gain >= Real::from(MIN_GAP_CELLS),
                        "cell {k}, step {step}"
                    );
                }
                let count = gains
                    .iter()
                    .filter(|&&g| g >= Real::from(MIN_GAP_CELLS))
                    .count();
                assert_eq!(map.gap_count, count, "step {step}");
                assert_eq!(any, count > 0);
                assert!(any || step > 0, "the room starts with gaps");
            }
        }
    }

    #[test]
    fn a_gap_between_marks_a_relaxed_path_failed_through_is_not_planned_again() {
        // a 3 x 2 m room cut at x = 1.5 m by a line of marks with one cell left open:
        // no strict path crosses it, a relaxed one squeezes through the open cell
        let r = 0.17;
        let room = Rect::new(Point2::new(0.0, 0.0), Point2::new(3.0, 2.0)).unwrap();
        let region = CoverageRegion::new(room, None, r, 0.3);
        let mut map = RegionMap::new(&region, 0.25 * r, 0.306, 1.1 * r, 1.025 * r);
        let cell = map.cell();
        let open = map.cell_at(Point2::new(1.5, 1.0));
        for j in 0..map.ny {
            let p = Point2::new(1.5, (j as Real + 0.5) * cell);
            if map.cell_at(p) != open {
                map.mark_obstacle(p);
            }
        }
        // the left half is swept: what is left lies beyond the marks
        for k in 0..map.inside.len() {
            if map.centre(k).x < 1.3 {
                let c = map.centre(k);
                map.visit(c);
            }
        }
        let from = map.cell_at(Point2::new(0.5, 1.0));
        let (_, path) = map
            .nearest_target(from, false)
            .expect("through the open cell");
        assert!(path.contains(&open), "the relaxed path squeezes through");
        // planned again, it squeezes through again: nothing closes it but a failure
        assert!(map.nearest_target(from, false).is_some());
        map.close_squeeze();
        assert!(map.nearest_target(from, false).is_none());
        // the robot in the gap itself may still leave it (within `escape` of its start)
        assert!(map.nearest_target(open, false).is_some());
    }
}
