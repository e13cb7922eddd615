//! What a mission did: per sector, per robot, per operator, and the coverage accounting
//! at the end.

use crate::animation::AnimationFrame;
use crate::mission::event::{MissionEvent, Outcome};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use sweep_core::{Geometry, Operator, Point2, Real, Topology};
use sweep_coverage::CoverageGrid;

/// One operator as a robot carried it out; a run of Waits of one robot, back to back, is
/// one record (`repeats` of them), so a long idle spell costs one record.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OperatorRecord {
    /// The robot.
    pub robot: usize,
    /// The planning round that gave it.
    pub round: usize,
    /// When it started and ended (in seconds).
    pub start: Real,
    /// See `start`.
    pub end: Real,
    /// The operator.
    pub operator: Operator,
    /// How it ended (for merged Waits: how the last one ended).
    pub outcome: Outcome,
    /// How many operators this record stands for: 1, or the number of back-to-back
    /// Waits merged into it.
    pub repeats: u32,
}

impl OperatorRecord {
    /// The operator in the paper's Table 1 notation, e.g. `TD(D4,5, S5)`, with the names
    /// of `topology`.
    #[must_use]
    pub fn notation<T: Topology + ?Sized>(&self, topology: &T) -> String {
        self.operator.notation(topology).to_string()
    }
}

/// The figures of one sector.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SectorReport {
    /// Its name, e.g. "S1".
    pub id: String,
    /// Share of its coverable floor the robots swept (true poses): floor the footprint
    /// can reach, i.e. within one body radius of a point where the whole body fits and
    /// which the body can get to from where the robots are.
    pub coverage: Real,
    /// Share of all its floor (outside furniture) swept, reachable or not.
    pub floor_coverage: Real,
    /// Whether the planner counts it cleaned.
    pub cleaned: bool,
    /// Whether a working robot could still reach it at the end (on the map).
    pub reachable: bool,
    /// The robot whose Clean finished it.
    pub cleaned_by: Option<usize>,
    /// When that Clean ended (in seconds).
    pub cleaned_at: Option<Real>,
}

/// The figures of one robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotReport {
    /// Distance driven (true pose, in meters).
    pub distance_m: Real,
    /// Time spent waiting or with nothing to do while working (in seconds).
    pub idle_s: Real,
    /// Time spent on FindDoor, TraverseDoor and GoTo (in seconds).
    pub travel_s: Real,
    /// Time spent on Clean (in seconds).
    pub cleaning_s: Real,
    /// Energy used (in joules), from the power model.
    pub energy_j: Real,
    /// Operators started.
    pub operators: usize,
    /// Operators failed.
    pub failures: usize,
    /// Whether it broke down (or was taken out after failing too often).
    pub broken: bool,
}

impl RobotReport {
    pub(crate) const NEW: Self = Self {
        distance_m: 0.0,
        idle_s: 0.0,
        travel_s: 0.0,
        cleaning_s: 0.0,
        energy_j: 0.0,
        operators: 0,
        failures: 0,
        broken: false,
    };
}

/// What a mission did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MissionReport {
    /// Every goal sector a working robot can reach is cleaned and no robot is busy. A
    /// mission whose robots all broke down with goal sectors left dirty has not
    /// completed (those sectors are listed in `unreachable`).
    pub completed: bool,
    /// Simulated time at the end (in seconds).
    pub sim_seconds: Real,
    /// The physical bound of the makespan (in seconds): the coverable floor of the goal
    /// sectors ÷ Σ over robots of cleaning width (the body's diameter) × cleaning speed
    /// ([`crate::mission::MissionConfig::cleaning_speed`], else the robot's top wheel
    /// speed). No team sweeps its floor faster, even with no travel, no overlap and no
    /// waiting.
    pub bound_seconds: Real,
    /// `sim_seconds / bound_seconds` (1 would be the physical limit).
    pub makespan_ratio: Real,
    /// Floor swept more than once ÷ floor swept (0 = no cell swept twice), over the
    /// floor of every sector; passes are counted per robot (a robot's consecutive steps
    /// over a cell are one pass).
    pub redundancy: Real,
    /// Per sector.
    pub sectors: Vec<SectorReport>,
    /// Per robot.
    pub robots: Vec<RobotReport>,
    /// Every operator carried out, in order of end.
    pub operators: Vec<OperatorRecord>,
    /// Planning rounds.
    pub rounds: usize,
    /// Goal sectors left dirty because no working robot can reach them.
    pub unreachable: Vec<String>,
    /// Which doors were open on the floor at the start (by door index).
    pub doors_open: Vec<bool>,
    /// Events applied, with the time they took effect.
    pub events: Vec<(Real, MissionEvent)>,
    /// Animation frames.
    pub frames: Vec<AnimationFrame>,
    /// The coverage grid of the whole floor.
    #[serde(skip)]
    pub grid: Option<CoverageGrid>,
}

/// Per sector: the share of its *coverable* floor swept, and the share of all its floor
/// swept. Floor is a cell inside a sector (`map.sector_at`) and not
/// [`Geometry::occupied`] on the floor at the end (furniture may have moved); coverable
/// floor is floor the footprint can reach — within one body radius of a point where the
/// whole body fits (`floor.disc_is_free`) and which the body can get to from where a
/// robot is (`robots`, true positions), through such points — so neither the strip
/// behind a desk narrower than the robot nor a pocket behind a slot narrower than it
/// counts against it. In a sector no robot can reach (`reachable_sectors[k]` false: behind
/// doors found closed) every point where the body fits counts, as if it could get there.
pub(crate) fn sector_coverage<T, G>(
    map: &T,
    floor: &G,
    grid: &CoverageGrid,
    radius: Real,
    (robots, reachable_sectors): (&[Point2], &[bool]),
) -> FloorTally
where
    T: Topology + ?Sized,
    G: Geometry + ?Sized,
{
    let n = map.sector_count();
    let (mut free, mut swept) = (vec![0usize; n], vec![0usize; n]);
    let (mut coverable, mut swept_coverable) = (vec![0usize; n], vec![0usize; n]);
    let (mut swept_cells, mut swept_twice) = (0usize, 0usize);
    let (columns, rows, cell, origin) =
        (grid.columns(), grid.rows(), grid.cell(), grid.bounds().min);
    let centre_of = |i: usize| sweep_core::cell_centre(origin, cell, i % columns, i / columns);
    // blocks of cells free of everything for a body anywhere over them: there the body
    // fits at every cell and no cell is under furniture, without asking per cell
    let clear = ClearBlocks::new(floor, grid, radius);
    // where the body fits, then grown by one radius
    let mut fits: Vec<bool> = (0..columns * rows)
        .map(|i| {
            grid.is_free_cell(i) && (clear.holds(i) || floor.disc_is_free(centre_of(i), radius))
        })
        .collect();
    let robot_cells = robots.iter().map(|&p| grid.cell_index(p)).collect();
    let got_to = places_got_to(&fits, (columns, rows), robot_cells);
    for (i, f) in fits.iter_mut().enumerate() {
        if *f && !got_to[i] {
            let sector = map.sector_at(centre_of(i)).map(sweep_core::SectorId::index);
            *f = !sector.is_some_and(|k| reachable_sectors.get(k).copied().unwrap_or(false));
        }
    }
    // a cell a flag, as many as the grid has: not kept beside the next ones
    drop(got_to);
    let reach = (radius / cell).ceil() as isize;
    let stencil: Vec<(isize, isize)> = (-reach..=reach)
        .flat_map(|dy| (-reach..=reach).map(move |dx| (dx, dy)))
        .filter(|&(dx, dy)| {
            let (x, y) = (dx as Real * cell, dy as Real * cell);
            x * x + y * y <= radius * radius
        })
        .collect();
    // Cells where the body fits are reachable; only those at the edge of that set (a
    // neighbour where it does not fit) can reach further, so only they are grown.
    let mut reachable = fits.clone();
    let edge = |i: usize| {
        let (c, r) = (i % columns, i / columns);
        (c > 0 && !fits[i - 1])
            || (c + 1 < columns && !fits[i + 1])
            || (r > 0 && !fits[i - columns])
            || (r + 1 < rows && !fits[i + columns])
    };
    for (i, _) in fits.iter().enumerate().filter(|&(i, f)| *f && edge(i)) {
        let (c, r) = (
            isize::try_from(i % columns).unwrap_or(isize::MAX),
            isize::try_from(i / columns).unwrap_or(isize::MAX),
        );
        for &(dx, dy) in &stencil {
            let (x, y) = (c + dx, r + dy);
            if x >= 0 && y >= 0 && (x as usize) < columns && (y as usize) < rows {
                reachable[y as usize * columns + x as usize] = true;
            }
        }
    }
    for (i, (f, &passes)) in grid.free_cells().zip(grid.pass_counts()).enumerate() {
        if !f || (!clear.holds(i) && floor.occupied(centre_of(i))) {
            continue;
        }
        if let Some(s) = map.sector_at(centre_of(i)) {
            let k = s.index();
            free[k] += 1;
            swept[k] += usize::from(passes > 0);
            swept_cells += usize::from(passes > 0);
            swept_twice += usize::from(passes > 1);
            if reachable[i] {
                coverable[k] += 1;
                swept_coverable[k] += usize::from(passes > 0);
            }
        }
    }
    let share = |a: usize, b: usize| if b > 0 { a as Real / b as Real } else { 1.0 };
    FloorTally {
        shares: (0..n)
            .map(|k| {
                (
                    share(swept_coverable[k], coverable[k]),
                    share(swept[k], free[k]),
                )
            })
            .collect(),
        coverable_area: coverable.iter().map(|&c| c as Real * cell * cell).collect(),
        redundancy: if swept_cells > 0 {
            swept_twice as Real / swept_cells as Real
        } else {
            0.0
        },
    }
}

/// The side of a small block of cells (in cells), and how many small blocks a large
/// block's side holds.
const SMALL_BLOCK: usize = 4;
/// See [`SMALL_BLOCK`].
const SMALL_PER_LARGE: usize = 4;

/// The cells where the body fits (`fits`, a `columns` × `rows` grid) that it can get to
/// from `starts` through such cells, 8-connected: from each start's cell, or, where the
/// body does not fit at that cell's centre (a robot against a wall), from the cells
/// where it fits within two cells of it. Breadth first: the queue holds a front of the
/// flood, not the cells behind it.
fn places_got_to(
    fits: &[bool],
    (columns, rows): (usize, usize),
    starts: Vec<Option<usize>>,
) -> Vec<bool> {
    let mut got_to = vec![false; fits.len()];
    let mut front: VecDeque<usize> = VecDeque::new();
    let visit = |i: usize, got_to: &mut Vec<bool>, front: &mut VecDeque<usize>| {
        if fits[i] && !got_to[i] {
            got_to[i] = true;
            front.push_back(i);
        }
    };
    let around = |i: usize, reach: usize| {
        let (c, r) = (i % columns, i / columns);
        let (c0, r0) = (c.saturating_sub(reach), r.saturating_sub(reach));
        let (c1, r1) = ((c + reach).min(columns - 1), (r + reach).min(rows - 1));
        (r0..=r1).flat_map(move |y| (c0..=c1).map(move |x| y * columns + x))
    };
    for start in starts.into_iter().flatten() {
        let reach = if fits[start] { 0 } else { 2 };
        for i in around(start, reach) {
            visit(i, &mut got_to, &mut front);
        }
    }
    while let Some(i) = front.pop_front() {
        for n in around(i, 1) {
            visit(n, &mut got_to, &mut front);
        }
    }
    got_to
}

/// Which square blocks of a coverage grid's cells are clear: a disc over the whole
/// block grown by the body's radius (and a nanometre, so rounding in the contact
/// query cannot matter) touches nothing on the floor. Every cell centre in a clear
/// block then has room for the body (a smaller disc inside a free one is free) and
/// lies under no furniture (a free disc holds no point of a solid obstacle), so
/// [`sector_coverage`] skips both per-cell queries there and gives the same answer.
/// Large blocks are asked first, the small blocks of a large one that is not clear
/// next.
struct ClearBlocks {
    /// Grid columns.
    columns: usize,
    /// Small blocks along a row of the grid.
    block_columns: usize,
    /// Per small block (row-major): whether it is clear.
    clear: Vec<bool>,
}

impl ClearBlocks {
    fn new<G: Geometry + ?Sized>(floor: &G, grid: &CoverageGrid, radius: Real) -> Self {
        let (columns, rows, cell, origin) =
            (grid.columns(), grid.rows(), grid.cell(), grid.bounds().min);
        let block_columns = columns.div_ceil(SMALL_BLOCK);
        let block_rows = rows.div_ceil(SMALL_BLOCK);
        let large = SMALL_BLOCK * SMALL_PER_LARGE;
        // is the square of `side` cells with its lower corner at cell (c, r) clear?
        let square_clear = |c: usize, r: usize, side: usize| {
            let half = 0.5 * side as Real * cell;
            let centre = Point2::new(
                origin.x + c as Real * cell + half,
                origin.y + r as Real * cell + half,
            );
            floor.disc_is_free(centre, radius + half * core::f64::consts::SQRT_2 + 1e-9)
        };
        let mut clear = vec![false; block_columns * block_rows];
        for lr in 0..block_rows.div_ceil(SMALL_PER_LARGE) {
            for lc in 0..block_columns.div_ceil(SMALL_PER_LARGE) {
                let whole = square_clear(lc * large, lr * large, large);
                let small_rows = lr * SMALL_PER_LARGE..((lr + 1) * SMALL_PER_LARGE).min(block_rows);
                for br in small_rows {
                    let small_columns =
                        lc * SMALL_PER_LARGE..((lc + 1) * SMALL_PER_LARGE).min(block_columns);
                    for bc in small_columns {
                        clear[br * block_columns + bc] =
                            whole || square_clear(bc * SMALL_BLOCK, br * SMALL_BLOCK, SMALL_BLOCK);
                    }
                }
            }
        }
        Self {
            columns,
            block_columns,
            clear,
        }
    }

    /// Whether cell `i` (row-major) lies in a clear block.
    fn holds(&self, i: usize) -> bool {
        let (c, r) = (i % self.columns, i / self.columns);
        self.clear[(r / SMALL_BLOCK) * self.block_columns + c / SMALL_BLOCK]
    }
}

/// The floor accounting at the end of a mission.
pub(crate) struct FloorTally {
    /// Per sector: the share of its coverable floor swept, and of all its floor.
    pub(crate) shares: Vec<(Real, Real)>,
    /// Per sector: its coverable floor (in square meters).
    pub(crate) coverable_area: Vec<Real>,
    /// Floor swept more than once ÷ floor swept.
    pub(crate) redundancy: Real,
}

#[cfg(test)]
mod tests {
    use super::places_got_to;

    /// A 7 × 3 grid from rows of `#` (the body fits) and `.` (it does not).
    fn grid(rows: [&str; 3]) -> Vec<bool> {
        rows.iter()
            .flat_map(|r| r.chars().map(|c| c == '#'))
            .collect()
    }

    #[test]
    fn a_pocket_behind_a_slot_the_body_cannot_pass_is_not_got_to() {
        // two places where the body fits, joined by nothing: the robot's and a pocket
        let fits = grid(["###.##.", "###.##.", "###...."]);
        let got_to = places_got_to(&fits, (7, 3), vec![Some(8)]);
        let expected = grid(["###....", "###....", "###...."]);
        assert_eq!(got_to, expected);
        // a robot in the pocket gets to the pocket only
        let from_pocket = places_got_to(&fits, (7, 3), vec![Some(4), None]);
        assert_eq!(from_pocket, grid(["....##.", "....##.", "......."]));
        // a diagonal step joins (8-connected)
        let diagonal = grid(["##.....", "..#....", "...#..."]);
        assert_eq!(places_got_to(&diagonal, (7, 3), vec![Some(0)]), diagonal);
    }

    #[test]
    fn a_robot_where_its_centre_cell_does_not_fit_starts_from_the_cells_around() {
        let fits = grid(["##.....", "##.....", "#......"]);
        // the robot at cell (3, 1): nothing fits there, (1, 1) is within two cells
        let got_to = places_got_to(&fits, (7, 3), vec![Some(10)]);
        assert_eq!(got_to, fits);
        // five cells away: nothing got to
        let far = places_got_to(&fits, (7, 3), vec![Some(13)]);
        assert!(far.iter().all(|&g| !g));
    }
}
