//! Candidate lists for the time-aware plan at building scale: above a size threshold the
//! plan ([`crate::TimeStep`]) tries a goal only with the robots that stand, in the plan
//! so far, at one of the goal's nearest places, beside the few robots free soonest,
//! instead of with every robot.
//!
//! Nearness is the straight line between centres (sectors' centres, doors' circles'
//! centres): the places in the cells of a uniform grid (about one place a cell) around
//! the goal's cell. It only picks whom to try; every time compared is still the travel
//! time from the world's shortest paths.

use crate::time_plan::{Fleet, Legs, Start, greedy_order};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use sweep_core::{NodeId, Point2, Real, SectorId, Topology};

/// When, and how widely, the time-aware plan narrows the robots it tries for a goal.
///
/// While working robots × reachable dirty goals is at most
/// [`Candidates::exact_pairs`], the plan is exact: the greedy tries every (goal, robot)
/// pair and the local search every other robot's route, as [`crate::TimeStep`]
/// describes. Above it:
/// - the greedy tries a goal with the robots whose place in the plan so far (their
///   start, or the last goal the greedy gave them) is among the goal's nearest places
///   (the robots' starts and the other goals, about [`Candidates::nearest`]), and with
///   the [`Candidates::soonest`] robots free soonest; with every robot only if none of
///   those can reach it, so every reachable goal still gets a robot;
/// - the local search tries a job of the latest robot only in the routes of the robots
///   with a start or a job among the job's nearest places, and of the
///   [`Candidates::soonest`] robots done soonest.
///
/// The default narrows above 250,000 pairs (a plan of 100 robots and 1,000 goals is
/// exact; 1,000 robots and 6,000 goals are narrowed), to about the 81 nearest places
/// (9 × 9 cells) and the 4 soonest robots. docs/benchmarks.md measures its speed and the plans' makespan
/// estimates against the exact plan.
///
/// # Examples
///
/// ```
/// use sweep_planner::Candidates;
///
/// let c = Candidates::default();
/// assert!(!c.narrows(100, 1_000));
/// assert!(c.narrows(1_000, 6_000));
/// assert!(!Candidates::exact().narrows(1_000, 6_000));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Candidates {
    /// The most working robots × goals planned exactly (250,000).
    pub exact_pairs: usize,
    /// About how many nearest places (robots' starts and other goals) a goal looks at
    /// for robots to try (81): the places in the (2ρ + 1)² grid cells around the goal's
    /// (a square ring of ρ cells each way), for the least ρ with (2ρ + 1)² ≥ `nearest`,
    /// in a grid of about one place a cell.
    pub nearest: usize,
    /// How many of the robots free soonest (done soonest, in the local search) every
    /// goal is tried with as well (4).
    pub soonest: usize,
}

impl Default for Candidates {
    fn default() -> Self {
        Self {
            exact_pairs: 250_000,
            nearest: 81,
            soonest: 4,
        }
    }
}

impl Candidates {
    /// Never narrowed: every plan is exact, whatever its size.
    #[must_use]
    pub fn exact() -> Self {
        Self {
            exact_pairs: usize::MAX,
            ..Self::default()
        }
    }

    /// Always narrowed (for tests and measurements): the default lists at any size.
    #[must_use]
    pub fn narrowed() -> Self {
        Self {
            exact_pairs: 0,
            ..Self::default()
        }
    }

    /// Whether a plan of `robots` working robots and `goals` goals is narrowed.
    #[must_use]
    pub fn narrows(&self, robots: usize, goals: usize) -> bool {
        robots.saturating_mul(goals) > self.exact_pairs
    }
}

/// A uniform grid of points (about one a cell), for nearest-point queries.
struct Grid {
    /// The lower corner (in meters).
    origin: (Real, Real),
    /// The side of a cell (in meters, > 0).
    cell: Real,
    cols: usize,
    rows: usize,
    /// `items[start[c]..start[c + 1]]`: the points in cell c (row-major).
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    /// The grid of the finite points of `points` (the others are left out).
    fn new(points: &[Option<(Real, Real)>]) -> Self {
        let finite = || points.iter().flatten();
        let (mut lo, mut hi) = (
            (Real::INFINITY, Real::INFINITY),
            (Real::NEG_INFINITY, Real::NEG_INFINITY),
        );
        let mut count = 0usize;
        for &(x, y) in finite() {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
            count += 1;
        }
        if count == 0 {
            return Self {
                origin: (0.0, 0.0),
                cell: 1.0,
                cols: 1,
                rows: 1,
                start: vec![0, 0],
                items: Vec::new(),
            };
        }
        let (w, h) = (hi.0 - lo.0, hi.1 - lo.1);
        // about one point a cell, and no more cells along a side than points: at most
        // 3 × count + 1 cells (one cell for a spread of no area, or past f64's range)
        let cell = (w.sqrt() * (h / count as Real).sqrt()).max(w.max(h) / count as Real);
        let (cell, sides) = if cell.is_finite() && cell > 0.0 {
            (cell, true)
        } else {
            (1.0, false)
        };
        let side = |extent: Real| {
            if sides {
                ((extent / cell) as usize).saturating_add(1).min(count + 1)
            } else {
                1
            }
        };
        let (cols, rows) = (side(w), side(h));
        let mut grid = Self {
            origin: lo,
            cell,
            cols,
            rows,
            start: vec![0; cols * rows + 1],
            items: vec![0; count],
        };
        let cells: Vec<Option<usize>> = points
            .iter()
            .map(|p| p.map(|(x, y)| grid.cell_of(x, y)))
            .collect();
        for &c in cells.iter().flatten() {
            grid.start[c + 1] += 1;
        }
        for c in 0..cols * rows {
            grid.start[c + 1] += grid.start[c];
        }
        let mut fill = grid.start.clone();
        for (i, c) in cells.iter().enumerate() {
            if let Some(c) = *c {
                grid.items[fill[c] as usize] = i as u32;
                fill[c] += 1;
            }
        }
        grid
    }

    /// The column and row of the cell nearest (x, y).
    fn col_row(&self, x: Real, y: Real) -> (usize, usize) {
        let at = |v: Real, o: Real, n: usize| (((v - o) / self.cell).max(0.0) as usize).min(n - 1);
        (
            at(x, self.origin.0, self.cols),
            at(y, self.origin.1, self.rows),
        )
    }

    /// The cell nearest (x, y) (row-major index).
    fn cell_of(&self, x: Real, y: Real) -> usize {
        let (c, r) = self.col_row(x, y);
        r * self.cols + c
    }

    /// Calls `f` with the cells (row-major indices `range`) of every grid row within
    /// Chebyshev distance `rings` of cell `(cx, cy)`: the (2 `rings` + 1)² cells
    /// around it that lie in the grid, one run of a row at a time.
    fn visit_square_rows(
        &self,
        (cx, cy): (usize, usize),
        rings: usize,
        mut f: impl FnMut(core::ops::Range<usize>),
    ) {
        let (left, right) = (
            cx.saturating_sub(rings),
            cx.saturating_add(rings).min(self.cols - 1),
        );
        let (top, bottom) = (
            cy.saturating_sub(rings),
            cy.saturating_add(rings).min(self.rows - 1),
        );
        for y in top..=bottom {
            f(y * self.cols + left..y * self.cols + right + 1);
        }
    }

    /// Calls `f` with every point in the cells within Chebyshev distance `rings` of
    /// `centre`: a row's run of cells holds one contiguous run of `items`.
    fn visit_square(&self, centre: (usize, usize), rings: usize, mut f: impl FnMut(u32)) {
        self.visit_square_rows(centre, rings, |cells| {
            let run = self.start[cells.start] as usize..self.start[cells.end] as usize;
            for &i in &self.items[run] {
                f(i);
            }
        });
    }
}

/// The robots in each grid cell, by where the plan so far leaves them: a doubly linked
/// list per cell, so a robot moves in O(1).
struct RobotsByCell {
    /// `head[c]`: the first robot in cell c ([`NONE`]: none).
    head: Vec<u32>,
    /// Per robot: the next and the previous robot in its cell, and its cell.
    next: Vec<u32>,
    prev: Vec<u32>,
    cell: Vec<u32>,
}

/// No robot, or no cell.
const NONE: u32 = u32::MAX;

impl RobotsByCell {
    /// `robots` robots in no cell of `cells`.
    fn new(cells: usize, robots: usize) -> Self {
        Self {
            head: vec![NONE; cells],
            next: vec![NONE; robots],
            prev: vec![NONE; robots],
            cell: vec![NONE; robots],
        }
    }

    /// Puts robot `r` (in no cell) into cell `c`.
    fn insert(&mut self, r: usize, c: usize) {
        let first = self.head[c];
        self.next[r] = first;
        self.prev[r] = NONE;
        if first != NONE {
            self.prev[first as usize] = r as u32;
        }
        self.head[c] = r as u32;
        self.cell[r] = c as u32;
    }

    /// Takes robot `r` out of its cell, if it is in one.
    fn remove(&mut self, r: usize) {
        let c = self.cell[r];
        if c == NONE {
            return;
        }
        let (next, prev) = (self.next[r], self.prev[r]);
        if prev == NONE {
            self.head[c as usize] = next;
        } else {
            self.next[prev as usize] = next;
        }
        if next != NONE {
            self.prev[next as usize] = prev;
        }
        self.cell[r] = NONE;
    }

    /// Calls `f` with every robot in cell `c`.
    fn each(&self, c: usize, mut f: impl FnMut(usize)) {
        let mut r = self.head[c];
        while r != NONE {
            f(r as usize);
            r = self.next[r as usize];
        }
    }
}

/// Every goal's nearest places, for a plan of `n` working robots: place r < n is robot
/// r's start, place n + g is goal g.
pub(crate) struct Near {
    /// The number of working robots.
    robots: usize,
    /// The places.
    grid: Grid,
    /// `cells[g]`: the cell of goal g (column, row); `None` where it has no position.
    cells: Vec<Option<(usize, usize)>>,
    /// `start_cells[r]`: the cell of robot r's start (row-major index), if it has one.
    start_cells: Vec<Option<usize>>,
    /// The rings of cells around a goal's cell searched for places.
    rings: usize,
    /// As [`Candidates::soonest`].
    soonest: usize,
}

/// Where `node` is in `world` (a sector's centre, a door's circle's centre), if there
/// and finite.
fn position(world: &dyn Topology, node: NodeId) -> Option<(Real, Real)> {
    let p: Point2 = match node {
        NodeId::Sector(s) => world.sector(s)?.centre,
        NodeId::Door(d) => world.door(d)?.circle.centre,
    };
    (p.x.is_finite() && p.y.is_finite()).then_some((p.x, p.y))
}

/// The least ρ with (2ρ + 1)² ≥ `nearest`.
fn rings(nearest: usize) -> usize {
    let mut rho = 0usize;
    while (2 * rho + 1).saturating_mul(2 * rho + 1) < nearest {
        rho += 1;
    }
    rho
}

impl Near {
    /// The places of a plan with robots starting at `starts` and `goals`.
    ///
    /// # Complexity
    ///
    /// O(N + G + C) for N robots, G goals and C ≤ 4 (N + G) + 1 grid cells.
    pub(crate) fn new(
        world: &dyn Topology,
        goals: &[SectorId],
        starts: &[Start],
        candidates: &Candidates,
    ) -> Self {
        let robots = starts.len();
        let points: Vec<Option<(Real, Real)>> = starts
            .iter()
            .map(|s| position(world, s.node))
            .chain(goals.iter().map(|&g| position(world, NodeId::Sector(g))))
            .collect();
        let grid = Grid::new(&points);
        let cells = points[robots..]
            .iter()
            .map(|p| p.map(|(x, y)| grid.col_row(x, y)))
            .collect();
        let start_cells = points[..robots]
            .iter()
            .map(|p| p.map(|(x, y)| grid.cell_of(x, y)))
            .collect();
        Self {
            robots,
            grid,
            cells,
            start_cells,
            rings: rings(candidates.nearest),
            soonest: candidates.soonest,
        }
    }

    /// Calls `f` with goal g's nearest places (in no particular order).
    pub(crate) fn around_goal(&self, g: usize, mut f: impl FnMut(usize)) {
        if let Some(cell) = self.cells[g] {
            self.grid.visit_square(cell, self.rings, |p| f(p as usize));
        }
    }

    /// Calls `f` with the cells (row-major index) around goal g's, a row's run at a
    /// time.
    fn cells_around_goal(&self, g: usize, f: impl FnMut(core::ops::Range<usize>)) {
        if let Some(cell) = self.cells[g] {
            self.grid.visit_square_rows(cell, self.rings, f);
        }
    }

    /// Goal g's cell (row-major index), if it has one.
    fn goal_cell(&self, g: usize) -> Option<usize> {
        self.cells[g].map(|(c, r)| r * self.grid.cols + c)
    }

    /// As [`Candidates::soonest`].
    pub(crate) fn soonest(&self) -> usize {
        self.soonest
    }
}

/// A key ordering free times (≥ 0, or infinity) as numbers: 0 for anything not above 0.
fn time_key(t: Real) -> u64 {
    if t.is_nan() {
        u64::MAX
    } else if t > 0.0 {
        t.to_bits()
    } else {
        0
    }
}

/// The greedy plan of [`crate::TimeStep`], each goal tried only with its candidates
/// (see [`Candidates`]): largest job first, each to the candidate robot that would
/// finish it soonest (ties: the lower robot index), or to any robot when no candidate
/// reaches it.
pub(crate) fn greedy(
    legs: &Legs,
    clean: &[Real],
    starts: &[Start],
    near: &Near,
) -> Vec<Vec<usize>> {
    let n = starts.len();
    let mut fleet = Fleet::new(starts);
    // where the plan so far leaves every robot: its start's cell, then its last goal's
    let mut at = RobotsByCell::new(near.grid.start.len() - 1, n);
    for (r, c) in near.start_cells.iter().enumerate() {
        if let Some(c) = *c {
            at.insert(r, c);
        }
    }
    let mut soon: BTreeSet<(u64, usize)> = (0..n).map(|r| (time_key(fleet.free(r)), r)).collect();
    let mut pool: Vec<usize> = Vec::new();
    let taken = fleet.claim(legs, clean, starts);
    for (r, start) in starts.iter().enumerate() {
        if let Some(g) = start
            .claim
            .filter(|&g| fleet.routes_of(r).first() == Some(&g))
        {
            soon.remove(&(time_key(start.free), r));
            soon.insert((time_key(fleet.free(r)), r));
            at.remove(r);
            if let Some(c) = near.goal_cell(g) {
                at.insert(r, c);
            }
        }
    }
    for g in greedy_order(clean).into_iter().filter(|&g| !taken[g]) {
        pool.clear();
        near.cells_around_goal(g, |cells| {
            for c in cells {
                at.each(c, |r| pool.push(r));
            }
        });
        pool.extend(soon.iter().take(near.soonest).map(|&(_, r)| r));
        pool.sort_unstable();
        pool.dedup();
        let best = fleet
            .best(legs, starts, g, pool.iter().copied())
            .or_else(|| fleet.best(legs, starts, g, 0..n));
        if let Some((t, r)) = best {
            soon.remove(&(time_key(fleet.free(r)), r));
            fleet.assign(legs, clean, g, (t, r));
            soon.insert((time_key(fleet.free(r)), r));
            at.remove(r);
            if let Some(c) = near.goal_cell(g) {
                at.insert(r, c);
            }
        }
    }
    fleet.into_routes()
}

/// The robots the local search tries job `job` with: those with a start or a job
/// (`owner`: the robot of every goal) among the job's nearest places, and the
/// `soonest` ones of `by_finish` (robots, done soonest first), but `crit`; sorted.
pub(crate) fn search_pool(
    near: &Near,
    owner: &[Option<u32>],
    by_finish: &[usize],
    (job, crit): (usize, usize),
    pool: &mut Vec<usize>,
) {
    pool.clear();
    let n = near.robots;
    near.around_goal(job, |p| {
        if p < n {
            pool.push(p);
        } else if let Some(r) = owner[p - n] {
            pool.push(r as usize);
        }
    });
    pool.extend(by_finish.iter().take(near.soonest).copied());
    pool.sort_unstable();
    pool.dedup();
    pool.retain(|&r| r != crit);
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The places `near` finds around goal `g`, sorted.
    fn around(near: &Near, g: usize) -> Vec<usize> {
        let mut found = Vec::new();
        near.around_goal(g, |p| found.push(p));
        found.sort_unstable();
        found
    }

    #[test]
    fn a_goal_finds_every_place_within_its_rings() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for case in 0..20 {
            let count = 1 + case * 13;
            let points: Vec<Option<(Real, Real)>> = (0..count)
                .map(|i| {
                    // a few points missing, the rest spread or along a corridor
                    let x = rng.random_range(0.0..100.0);
                    let y = if case % 2 == 0 {
                        rng.random_range(0.0..100.0)
                    } else {
                        rng.random_range(0.0..3.0)
                    };
                    (i % 17 != 5).then_some((x, y))
                })
                .collect();
            let grid = Grid::new(&points);
            let cells = points
                .iter()
                .map(|p| p.map(|(x, y)| grid.col_row(x, y)))
                .collect();
            let nearest = rng.random_range(1..50);
            let near = Near {
                robots: 0,
                start_cells: Vec::new(),
                rings: rings(nearest),
                grid,
                cells,
                soonest: 0,
            };
            let reach = near.rings as Real * near.grid.cell;
            for (g, p) in points.iter().enumerate() {
                let found = around(&near, g);
                let Some((x, y)) = *p else {
                    assert!(found.is_empty());
                    continue;
                };
                let distance = |q: &(Real, Real)| (q.0 - x).hypot(q.1 - y);
                for (i, q) in points.iter().enumerate() {
                    let Some(q) = q else {
                        assert!(!found.contains(&i));
                        continue;
                    };
                    // within the rings' reach: found; beyond one more cell's diagonal: not
                    if distance(q) <= reach {
                        assert!(found.contains(&i), "case {case}: {i} near {g}");
                    }
                    if distance(q) > (reach + near.grid.cell) * 2.0_f64.sqrt() {
                        assert!(!found.contains(&i), "case {case}: {i} far from {g}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_grid_of_nothing_or_of_one_spot_answers() {
        let nowhere = Grid::new(&[None, None]);
        assert_eq!((nowhere.cols, nowhere.rows), (1, 1));
        let points = [Some((1.0, 1.0)), Some((1.0, 1.0)), Some((1e300, -1e300))];
        let grid = Grid::new(&points);
        let near = Near {
            robots: 1,
            start_cells: vec![None],
            cells: vec![Some(grid.col_row(1.0, 1.0)), None],
            grid,
            rings: 0,
            soonest: 0,
        };
        assert!(around(&near, 1).is_empty());
        assert!(around(&near, 0).contains(&1));
        // a spread past f64's range: one cell
        let far = [Some((Real::MAX, 0.0)), Some((-Real::MAX, 1.0))];
        assert_eq!((Grid::new(&far).cols, Grid::new(&far).rows), (1, 1));
        assert_eq!(rings(0), 0);
        assert_eq!(rings(1), 0);
        assert_eq!(rings(9), 1);
        assert_eq!(rings(25), 2);
        assert_eq!(rings(26), 3);
    }

    #[test]
    fn robots_move_between_cells() {
        let mut at = RobotsByCell::new(3, 4);
        let listed = |at: &RobotsByCell, c| {
            let mut found = Vec::new();
            at.each(c, |r| found.push(r));
            found.sort_unstable();
            found
        };
        for (r, c) in [(0, 0), (1, 0), (2, 0), (3, 2)] {
            at.insert(r, c);
        }
        at.remove(1);
        assert_eq!(listed(&at, 0), [0, 2]);
        at.insert(1, 2);
        at.remove(2);
        at.remove(2);
        at.remove(0);
        assert!(listed(&at, 0).is_empty());
        assert_eq!(listed(&at, 2), [1, 3]);
        at.remove(3);
        assert_eq!(listed(&at, 2), [1]);
    }

    #[test]
    fn time_keys_order_times() {
        assert!(time_key(0.0) == time_key(-0.0));
        assert!(time_key(1.0) < time_key(2.0));
        assert!(time_key(2.0) < time_key(Real::INFINITY));
    }
}
