//! The plan of [`SpiralStc`](super::SpiralStc): which sub-cells are free and joined, the
//! spanning tree grown by the spiral rule, its circumnavigation, and breadth-first search
//! on the sub-cell graph.

use super::lattice::{Lattice, Raster};
use std::collections::VecDeque;
use sweep_core::Real;
use sweep_core::math::wrap_angle;

/// The immutable plan: lattice, map, tree and circumnavigation order.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Plan {
    pub(super) lattice: Lattice,
    pub(super) radius: Real,
    /// Per sub-cell: the grown body fits at its centre.
    pub(super) free: Vec<bool>,
    /// Per sub-cell: the edge to the east / north neighbour is passable.
    pub(super) open: Vec<[bool; 2]>,
    /// Per sub-cell: free and reachable from the start.
    pub(super) planned: Vec<bool>,
    pub(super) planned_count: usize,
    /// The circumnavigation order of the planned sub-cells, from the start sub-cell.
    pub(super) order: Vec<usize>,
    /// Per mega-cell: tree edges east, north, west, south.
    pub(super) tree: Vec<[bool; 4]>,
    pub(super) mega_nx: usize,
    pub(super) raster: Raster,
}

impl Plan {
    pub(super) fn open(&self, a: usize, b: usize) -> bool {
        let l = &self.lattice;
        let (ai, aj) = l.coords(a);
        let (bi, bj) = l.coords(b);
        if aj == bj && bi == ai + 1 {
            self.open[a][0]
        } else if aj == bj && ai == bi + 1 {
            self.open[b][0]
        } else if ai == bi && bj == aj + 1 {
            self.open[a][1]
        } else if ai == bi && aj == bj + 1 {
            self.open[b][1]
        } else {
            false
        }
    }
}

/// Breadth-first search on the passable sub-cell graph from `from`, skipping `blocked`
/// cells (the start itself may be blocked). Returns the parent of every reached cell
/// (`usize::MAX` = unreached, the start is its own parent); stops early at `goal`.
pub(super) fn bfs(plan: &Plan, blocked: &[bool], from: usize, goal: Option<usize>) -> Vec<usize> {
    let mut parent = vec![usize::MAX; plan.free.len()];
    parent[from] = from;
    let mut queue = VecDeque::from([from]);
    while let Some(u) = queue.pop_front() {
        if Some(u) == goal {
            break;
        }
        for (v, owner, bit) in plan.lattice.neighbours(u) {
            if parent[v] == usize::MAX && plan.open[owner][bit] && plan.planned[v] && !blocked[v] {
                parent[v] = u;
                queue.push_back(v);
            }
        }
    }
    parent
}

/// Grows the spanning tree over the mega-cells holding a planned sub-cell, depth first
/// from the start's mega-cell, each cell scanning its neighbours counter-clockwise from
/// its parent (the spiral rule).
pub(super) fn build_tree(plan: &mut Plan, start_cell: usize, heading: Real) {
    let l = plan.lattice;
    let (mnx, mny) = (l.nx.div_ceil(2), l.ny.div_ceil(2));
    let mega_of = |k: usize| {
        let (i, j) = l.coords(k);
        (j / 2) * mnx + i / 2
    };
    let mut has = vec![false; mnx * mny];
    for k in 0..plan.planned.len() {
        if plan.planned[k] {
            has[mega_of(k)] = true;
        }
    }
    // Whether mega-cells m and its neighbour in direction d (0 E, 1 N, 2 W, 3 S) are
    // joined by a passable pair of planned sub-cells.
    let joined = |m: usize, d: usize| -> Option<usize> {
        let (mi, mj) = (m % mnx, m / mnx);
        let (ni, nj) = match d {
            0 if mi + 1 < mnx => (mi + 1, mj),
            1 if mj + 1 < mny => (mi, mj + 1),
            2 if mi > 0 => (mi - 1, mj),
            3 if mj > 0 => (mi, mj - 1),
            _ => return None,
        };
        let nm = nj * mnx + ni;
        if !has[nm] {
            return None;
        }
        let sub = |i: usize, j: usize| (i < l.nx && j < l.ny).then(|| l.index(i, j));
        let pairs = match d {
            0 => [
                ((2 * mi + 1, 2 * mj), (2 * ni, 2 * nj)),
                ((2 * mi + 1, 2 * mj + 1), (2 * ni, 2 * nj + 1)),
            ],
            1 => [
                ((2 * mi, 2 * mj + 1), (2 * ni, 2 * nj)),
                ((2 * mi + 1, 2 * mj + 1), (2 * ni + 1, 2 * nj)),
            ],
            2 => [
                ((2 * mi, 2 * mj), (2 * ni + 1, 2 * nj)),
                ((2 * mi, 2 * mj + 1), (2 * ni + 1, 2 * nj + 1)),
            ],
            _ => [
                ((2 * mi, 2 * mj), (2 * ni, 2 * nj + 1)),
                ((2 * mi + 1, 2 * mj), (2 * ni + 1, 2 * nj + 1)),
            ],
        };
        pairs
            .iter()
            .any(|&((ai, aj), (bi, bj))| match (sub(ai, aj), sub(bi, bj)) {
                (Some(a), Some(b)) => plan.planned[a] && plan.planned[b] && plan.open(a, b),
                _ => false,
            })
            .then_some(nm)
    };
    let mut tree = vec![[false; 4]; mnx * mny];
    let mut seen = vec![false; mnx * mny];
    let root = mega_of(start_cell);
    // The root scans from the direction behind the robot, so its first choice is to
    // the robot's right, as every later cell's.
    let ahead =
        ((wrap_angle(heading) / std::f64::consts::FRAC_PI_2).round() as i64).rem_euclid(4) as usize;
    let behind = (ahead + 2) % 4;
    seen[root] = true;
    // (cell, direction of its parent, candidates tried, candidates to try)
    let mut stack = vec![(root, behind, 0usize, 4usize)];
    while let Some(top) = stack.last_mut() {
        let (m, p, tried, total) = *top;
        if tried == total {
            stack.pop();
            continue;
        }
        top.2 += 1;
        let d = (p + 1 + tried) % 4;
        if let Some(nm) = joined(m, d) {
            if !seen[nm] {
                seen[nm] = true;
                tree[m][d] = true;
                tree[nm][(d + 2) % 4] = true;
                stack.push((nm, (d + 2) % 4, 0, 3));
            }
        }
    }
    plan.tree = tree;
}

/// The circumnavigation of the tree on the sub-cells, counter-clockwise with the tree
/// on the left, from `start_cell`: each sub-cell moves on around its own mega-cell
/// (bottom-left east, bottom-right north, top-right west, top-left south) unless a tree
/// edge lies to its right, which it then crosses. Only planned sub-cells are kept.
pub(super) fn circumnavigate(plan: &Plan, start_cell: usize) -> Vec<usize> {
    let l = plan.lattice;
    let mnx = l.nx.div_ceil(2);
    let (si, sj) = l.coords(start_cell);
    let (mut i, mut j) = (si, sj);
    let mut order = Vec::with_capacity(plan.planned_count);
    let limit = 4 * plan.tree.len() + 4;
    for _ in 0..limit {
        if i < l.nx && j < l.ny {
            let k = l.index(i, j);
            if plan.planned[k] {
                order.push(k);
            }
        }
        let m = (j / 2) * mnx + i / 2;
        let edges = plan.tree[m];
        // (own move, move to the right): 0 E, 1 N, 2 W, 3 S
        let (own, right) = match (i % 2, j % 2) {
            (0, 0) => (0, 3),
            (1, 0) => (1, 0),
            (1, 1) => (2, 1),
            _ => (3, 2),
        };
        let d = if edges[right] { right } else { own };
        match d {
            0 => i += 1,
            1 => j += 1,
            2 => i -= 1,
            _ => j -= 1,
        }
        if (i, j) == (si, sj) {
            break;
        }
    }
    order
}
