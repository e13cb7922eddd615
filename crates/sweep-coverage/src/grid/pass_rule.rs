//! The pass counts of several interleaved sweepers against the rule written out cell by
//! cell: a swept free cell is a new pass unless the same sweeper's previous call swept
//! it and no call of another sweeper since.

use super::*;
use std::collections::HashSet;

/// The rule, cell by cell, over the cells each call's row spans hold.
struct Reference {
    passes: Vec<u32>,
    last_sweeper: Vec<Option<usize>>,
    last_cells: Vec<HashSet<usize>>,
}

impl Reference {
    fn sweep_by(&mut self, grid: &CoverageGrid, sweeper: usize, from: Point2, to: Point2) {
        let spans = grid.reference_spans(from, to);
        let cells: HashSet<usize> = spans
            .iter()
            .flat_map(|&(r, c0, c1)| (c0..=c1).map(move |c| r * grid.columns() + c))
            .filter(|&i| grid.is_free_cell(i))
            .collect();
        let known = sweeper < MAX_SWEEPERS;
        for &i in &cells {
            let again = known
                && self.last_cells[sweeper].contains(&i)
                && self.last_sweeper[i] == Some(sweeper);
            if !again {
                self.passes[i] += 1;
            }
            self.last_sweeper[i] = known.then_some(sweeper);
        }
        if known {
            self.last_cells[sweeper] = cells;
        }
    }
}

/// Three sweepers wandering over each other's paths (the same wander, shifted by a few
/// cells), and now and then one past [`MAX_SWEEPERS`], in a seeded random order.
#[test]
fn interleaved_sweepers_count_passes_by_the_rule() {
    let arena = Rect::new(Point2::new(0.0, 0.0), Point2::new(0.4, 0.5)).unwrap();
    let blocked = |p: Point2| !(p.x > 0.2 && p.x < 0.24 && p.y > 0.2 && p.y < 0.3);
    let mut grid = CoverageGrid::new(arena, 0.005, 0.07, blocked).unwrap();
    let n = grid.free_cells().len();
    let mut reference = Reference {
        passes: vec![0; n],
        last_sweeper: vec![None; n],
        last_cells: vec![HashSet::new(); 3],
    };
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let mut at = [
        Point2::new(0.1, 0.1),
        Point2::new(0.12, 0.11),
        Point2::new(0.3, 0.4),
    ];
    let mut heading = [0.0f64, 0.5, 2.0];
    for _ in 0..6000 {
        let k = (next() % 3) as usize;
        if next() % 40 == 0 {
            heading[k] += 1.0 + (next() % 100) as f64 * 0.03;
        }
        let step = 0.001 + (next() % 100) as f64 * 0.0001;
        let to = at[k] + sweep_core::Vector2::new(heading[k].cos(), heading[k].sin()) * step;
        let to = Point2::new(to.x.clamp(0.0, 0.4), to.y.clamp(0.0, 0.5));
        if to.x <= 0.0 || to.x >= 0.4 || to.y <= 0.0 || to.y >= 0.5 {
            heading[k] += 2.0;
        }
        let sweeper = if next() % 50 == 0 { usize::MAX } else { k };
        reference.sweep_by(&grid, sweeper, at[k], to);
        grid.sweep_by(sweeper, at[k], to);
        at[k] = to;
    }
    assert_eq!(grid.pass_counts(), &reference.passes[..]);
    let covered = reference.passes.iter().filter(|&&p| p > 0).count();
    assert_eq!(grid.covered_cells, covered);
    assert!(reference.passes.iter().any(|&p| p > 3), "the paths recross");
}
