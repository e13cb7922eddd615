//! The parts of a sector the world gives cells of: each strip's connected pieces, the
//! small ones merged into the neighbour they share most border with, and which parts
//! touch.
//!
//! A strip across a room of any shape (an L, a U, a hall with a pillar) can hold cells
//! that do not join inside the strip: a robot cleaning that part would have to leave it
//! to reach the rest. So a part is a 4-connected set of cells, never a whole strip.

use std::collections::BTreeMap;
use sweep_core::{CellMask, Point2, Real, Rect};

/// The label of a cell outside the sector.
const OUTSIDE: u32 = u32::MAX;

/// The cells of a sector's mask, each labelled with its part.
#[derive(Debug, Clone)]
pub(super) struct Labels {
    /// Per cell of the mask (row order from the bottom row): its part, or [`OUTSIDE`].
    label: Vec<u32>,
    nx: usize,
    ny: usize,
    /// How many labels are in use (`0..count`).
    count: usize,
}

/// One part as cells: its own mask, the rectangle its cells span and their centroid.
#[derive(Debug, Clone)]
pub(super) struct PartCells {
    pub(super) mask: CellMask,
    pub(super) rect: Rect,
    pub(super) centroid: Point2,
}

impl Labels {
    /// The 4-connected pieces of `mask`'s inside cells, two cells joined only when
    /// `strip(i, j)` gives both the same strip, and a strip's cells joined only through
    /// passages at least `neck` cells wide: the cells with at least `neck / 2` of their
    /// strip around them (roomy) are joined 4-connected; the rest of a strip's cells join
    /// the roomy piece they reach first (breadth first, within the strip); cells of a
    /// strip no roomy cell reaches are pieces as they join. With `neck` 0 every cell is
    /// roomy.
    pub(super) fn pieces_of_strips(
        mask: &CellMask,
        strip: impl Fn(usize, usize) -> usize,
        neck: Real,
    ) -> Self {
        let (nx, ny) = mask.size();
        // (with `neck` 0 every inside cell is roomy: no clearance needed)
        let clearance = if neck > 0.0 {
            strip_clearance(mask, &strip)
        } else {
            Vec::new()
        };
        let roomy = |k: usize| neck <= 0.0 || clearance[k] - 0.5 >= 0.5 * neck;
        let mut labels = Self {
            label: vec![OUTSIDE; nx * ny],
            nx,
            ny,
            count: 0,
        };
        let joined = |k: usize, n: usize| {
            let (i, j, a, b) = (k % nx, k / nx, n % nx, n / nx);
            mask.cell_inside(a, b) && strip(a, b) == strip(i, j)
        };
        labels.flood(
            |k| mask.cell_inside(k % nx, k / nx) && roomy(k),
            |k, n| roomy(n) && joined(k, n),
        );
        // the rest of each strip, breadth first from its roomy pieces
        let mut queue: std::collections::VecDeque<usize> = (0..nx * ny)
            .filter(|&k| labels.label[k] != OUTSIDE)
            .collect();
        while let Some(k) = queue.pop_front() {
            for n in labels.around(k) {
                if labels.label[n] == OUTSIDE && joined(k, n) {
                    labels.label[n] = labels.label[k];
                    queue.push_back(n);
                }
            }
        }
        labels.flood(|k| mask.cell_inside(k % nx, k / nx), joined);
        labels
    }

    /// The 4-neighbours of cell `k` on the grid.
    fn around(&self, k: usize) -> impl Iterator<Item = usize> + use<> {
        let (nx, ny) = (self.nx, self.ny);
        let (i, j) = (k % nx, k / nx);
        [
            (i.wrapping_sub(1), j),
            (i + 1, j),
            (i, j.wrapping_sub(1)),
            (i, j + 1),
        ]
        .into_iter()
        .filter(move |&(a, b)| a < nx && b < ny)
        .map(move |(a, b)| b * nx + a)
    }

    /// Labels, as new pieces, the still unlabelled cells `start` accepts, each with the
    /// unlabelled cells it reaches through pairs `join(k, n)` accepts.
    fn flood(&mut self, start: impl Fn(usize) -> bool, join: impl Fn(usize, usize) -> bool) {
        let mut stack = Vec::new();
        for first in 0..self.nx * self.ny {
            if self.label[first] != OUTSIDE || !start(first) {
                continue;
            }
            let piece = self.count as u32;
            self.label[first] = piece;
            stack.push(first);
            while let Some(k) = stack.pop() {
                for n in self.around(k) {
                    if self.label[n] == OUTSIDE && join(k, n) {
                        self.label[n] = piece;
                        stack.push(n);
                    }
                }
            }
            self.count += 1;
        }
    }

    /// How many parts there are.
    pub(super) fn count(&self) -> usize {
        self.count
    }

    /// Per part, its number of cells.
    fn sizes(&self) -> Vec<usize> {
        let mut sizes = vec![0; self.count];
        for &l in self.label.iter().filter(|&&l| l != OUTSIDE) {
            sizes[l as usize] += 1;
        }
        sizes
    }

    /// Per pair of parts `(a, b)`, `a < b`, that touch: how many cell sides they share.
    pub(super) fn borders(&self) -> BTreeMap<(u32, u32), usize> {
        let mut shared = BTreeMap::new();
        let mut count = |a: u32, b: u32| {
            if a != OUTSIDE && b != OUTSIDE && a != b {
                *shared.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        };
        for j in 0..self.ny {
            for i in 0..self.nx {
                let a = self.label[j * self.nx + i];
                if i + 1 < self.nx {
                    count(a, self.label[j * self.nx + i + 1]);
                }
                if j + 1 < self.ny {
                    count(a, self.label[(j + 1) * self.nx + i]);
                }
            }
        }
        shared
    }

    /// Merges, smallest first, every part of fewer than `small` cells into the
    /// neighbour it shares most border with — a part that touches none (a speck of the
    /// room's cells on its own) into the part whose centroid is nearest — and more
    /// while there are more than `max_parts`. Labels are then `0..count` again, in the
    /// order of their first cell.
    pub(super) fn merge_small(&mut self, small: usize, max_parts: usize) {
        loop {
            let sizes = self.sizes();
            let alive = sizes.iter().filter(|&&n| n > 0).count();
            if alive < 2 {
                break;
            }
            let too_small = |c: usize| sizes[c] > 0 && (sizes[c] < small || alive > max_parts);
            let Some(victim) = (0..self.count)
                .filter(|&c| too_small(c))
                .min_by_key(|&c| (sizes[c], c))
            else {
                break;
            };
            let victim = victim as u32;
            let into = self
                .best_neighbour(victim)
                .or_else(|| self.nearest_part(victim, &sizes));
            let Some(into) = into else { break };
            for l in &mut self.label {
                if *l == victim {
                    *l = into;
                }
            }
        }
        self.compact();
    }

    /// The part `victim` shares most border with (the smaller label on ties).
    fn best_neighbour(&self, victim: u32) -> Option<u32> {
        self.borders()
            .into_iter()
            .filter(|&((a, b), _)| a == victim || b == victim)
            .map(|((a, b), n)| (n, if a == victim { b } else { a }))
            .max_by_key(|&(n, other)| (n, std::cmp::Reverse(other)))
            .map(|(_, other)| other)
    }

    /// The other part in use whose centroid (in cells) is nearest `victim`'s.
    fn nearest_part(&self, victim: u32, sizes: &[usize]) -> Option<u32> {
        let mut sum = vec![(0.0, 0.0); self.count];
        for (k, &l) in self.label.iter().enumerate() {
            if l != OUTSIDE {
                let s = &mut sum[l as usize];
                *s = (s.0 + (k % self.nx) as Real, s.1 + (k / self.nx) as Real);
            }
        }
        let centroid = |c: usize| {
            let n = sizes[c] as Real;
            (sum[c].0 / n, sum[c].1 / n)
        };
        let (vx, vy) = centroid(victim as usize);
        (0..self.count)
            .filter(|&c| sizes[c] > 0 && c != victim as usize)
            .map(|c| {
                let (x, y) = centroid(c);
                ((x - vx).hypot(y - vy), c)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .and_then(|(_, c)| u32::try_from(c).ok())
    }

    /// Renumbers the labels in use `0..count`, in the order of their first cell.
    fn compact(&mut self) {
        let mut new = vec![OUTSIDE; self.count];
        let mut next = 0u32;
        for l in &mut self.label {
            if *l == OUTSIDE {
                continue;
            }
            let slot = &mut new[*l as usize];
            if *slot == OUTSIDE {
                *slot = next;
                next += 1;
            }
            *l = *slot;
        }
        self.count = next as usize;
    }

    /// Whether the parts, joined where they touch, form one connected whole.
    pub(super) fn connected(&self, links: &[(usize, usize)]) -> bool {
        if self.count == 0 {
            return false;
        }
        let mut seen = vec![false; self.count];
        let mut stack = vec![0];
        seen[0] = true;
        while let Some(p) = stack.pop() {
            for &(a, b) in links {
                let other = if a == p {
                    b
                } else if b == p {
                    a
                } else {
                    continue;
                };
                if !seen[other] {
                    seen[other] = true;
                    stack.push(other);
                }
            }
        }
        seen.into_iter().all(|s| s)
    }

    /// Each part's cells as a mask of its own over the cells it spans (on `mask`'s
    /// grid), with that rectangle and its cells' centroid; `None` if a mask cannot be
    /// made.
    pub(super) fn part_cells(&self, mask: &CellMask) -> Option<Vec<PartCells>> {
        let cell = mask.cell();
        let origin = mask.bounds().min;
        let mut span = vec![(usize::MAX, usize::MAX, 0usize, 0usize); self.count];
        let mut sum = vec![(0.0, 0.0, 0usize); self.count];
        for (k, &l) in self.label.iter().enumerate() {
            if l == OUTSIDE {
                continue;
            }
            let (i, j) = (k % self.nx, k / self.nx);
            let s = &mut span[l as usize];
            *s = (s.0.min(i), s.1.min(j), s.2.max(i), s.3.max(j));
            let c = &mut sum[l as usize];
            *c = (c.0 + i as Real + 0.5, c.1 + j as Real + 0.5, c.2 + 1);
        }
        (0..self.count)
            .map(|p| {
                let (i0, j0, i1, j1) = span[p];
                let (w, h) = (i1.checked_sub(i0)? + 1, j1.checked_sub(j0)? + 1);
                let inside = (j0..=j1)
                    .flat_map(|j| (i0..=i1).map(move |i| (i, j)))
                    .map(|(i, j)| self.label[j * self.nx + i] == p as u32)
                    .collect();
                let min = Point2::new(origin.x + i0 as Real * cell, origin.y + j0 as Real * cell);
                let part = CellMask::new(min, cell, w, h, inside).ok()?;
                let (sx, sy, n) = sum[p];
                Some(PartCells {
                    rect: part.bounds(),
                    mask: part,
                    centroid: Point2::new(
                        origin.x + sx / n as Real * cell,
                        origin.y + sy / n as Real * cell,
                    ),
                })
            })
            .collect()
    }
}

/// Each cell's distance (in cells, as [`CellMask::edge_distances`]) to the nearest cell
/// that is outside `mask` or in another strip; 0 outside.
fn strip_clearance(mask: &CellMask, strip: &impl Fn(usize, usize) -> usize) -> Vec<Real> {
    let (nx, ny) = mask.size();
    let strip_of: Vec<Option<usize>> = (0..nx * ny)
        .map(|k| {
            let (i, j) = (k % nx, k / nx);
            mask.cell_inside(i, j).then(|| strip(i, j))
        })
        .collect();
    let mut strips: Vec<usize> = strip_of.iter().flatten().copied().collect();
    strips.sort_unstable();
    strips.dedup();
    let mut clearance = vec![0.0; nx * ny];
    for s in strips {
        let inside = strip_of.iter().map(|&t| t == Some(s)).collect();
        let Ok(own) = CellMask::new(mask.bounds().min, mask.cell(), nx, ny, inside) else {
            continue;
        };
        for (k, d) in own.edge_distances().into_iter().enumerate() {
            if strip_of[k] == Some(s) {
                clearance[k] = d;
            }
        }
    }
    clearance
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A U of 1 m cells, 5 wide and 3 high: the bottom row and the two outer columns.
    fn u_room() -> CellMask {
        let inside = (0..15)
            .map(|k| {
                let (i, j) = (k % 5, k / 5);
                j == 0 || i == 0 || i == 4
            })
            .collect();
        CellMask::new(Point2::new(0.0, 0.0), 1.0, 5, 3, inside).unwrap()
    }

    #[test]
    fn a_strip_across_both_arms_of_a_u_is_two_pieces() {
        // strips: the bottom row, and the two rows above (which hold both arms)
        let labels = Labels::pieces_of_strips(&u_room(), |_, j| usize::from(j > 0), 0.0);
        assert_eq!(labels.count(), 3);
        let borders = labels.borders();
        // each arm touches the bottom row by one cell side, the arms not each other
        assert_eq!(borders.len(), 2);
        assert!(borders.values().all(|&n| n == 1));
        let links: Vec<(usize, usize)> = borders
            .keys()
            .map(|&(a, b)| (a as usize, b as usize))
            .collect();
        assert!(labels.connected(&links));
        assert!(!labels.connected(&links[..1]));
    }

    /// A T of 0.1 m cells cut down its middle (strips `i < 6` and `i >= 6`): a band of
    /// 5 rows on top, a wall row open at `opening`, a stem of 8 cells below.
    fn t_room(opening: std::ops::Range<usize>) -> CellMask {
        let inside = (0..12 * 11)
            .map(|k| {
                let (i, j) = (k % 12, k / 12);
                match j {
                    6.. => true,
                    5 => opening.contains(&i),
                    _ => (2..10).contains(&i),
                }
            })
            .collect();
        CellMask::new(Point2::new(0.0, 0.0), 0.1, 12, 11, inside).unwrap()
    }

    #[test]
    fn a_neck_between_a_wall_and_the_cut_parts_a_strip() {
        let halves = |i: usize, _| usize::from(i >= 6);
        // a 0.4 m opening: each strip's half is a 0.2 m neck between the wall and the cut
        let narrow = t_room(4..8);
        // touching cells: each half is one piece through its 0.2 m of the opening
        assert_eq!(Labels::pieces_of_strips(&narrow, halves, 0.0).count(), 2);
        // joined only through passages of 0.3 m: band and stem apart in each half
        let labels = Labels::pieces_of_strips(&narrow, halves, 3.0);
        assert_eq!(labels.count(), 4);
        let parts = labels.part_cells(&narrow).unwrap();
        assert_eq!(
            parts.iter().map(|p| p.mask.inside_count()).sum::<usize>(),
            narrow.inside_count(),
            "every cell in one piece"
        );
        let in_band = |p: &PartCells| p.centroid.y > 0.6;
        assert_eq!(parts.iter().filter(|p| in_band(p)).count(), 2);
        // an opening of 0.8 m (0.4 m each side of the cut) keeps each half whole
        let wide = t_room(2..10);
        assert_eq!(Labels::pieces_of_strips(&wide, halves, 3.0).count(), 2);
    }

    #[test]
    fn small_pieces_merge_into_their_neighbour() {
        let mut labels = Labels::pieces_of_strips(&u_room(), |_, j| usize::from(j > 0), 0.0);
        // the arms have 2 cells each, the bottom 5: both arms merge into it
        labels.merge_small(3, 64);
        assert_eq!(labels.count(), 1);
        let parts = labels.part_cells(&u_room()).unwrap();
        assert_eq!(parts[0].mask.inside_count(), 9);
        // and a limit on the count merges the smallest first
        let mut labels = Labels::pieces_of_strips(&u_room(), |_, j| usize::from(j > 0), 0.0);
        labels.merge_small(0, 2);
        assert_eq!(labels.count(), 2);
    }

    #[test]
    fn a_speck_on_its_own_joins_the_nearest_part() {
        // two 3-cell rows joined by a column, and one cell on its own far right
        let rows = [
            "###....#", //
            "#.......", //
            "###.....", //
        ];
        let inside: Vec<bool> = rows
            .iter()
            .rev()
            .flat_map(|r| r.chars().map(|c| c == '#'))
            .collect();
        let mask = CellMask::new(Point2::new(0.0, 0.0), 1.0, 8, 3, inside).unwrap();
        let mut labels = Labels::pieces_of_strips(&mask, |_, _| 0, 0.0);
        assert_eq!(labels.count(), 2);
        let links: Vec<(usize, usize)> = labels
            .borders()
            .keys()
            .map(|&(a, b)| (a as usize, b as usize))
            .collect();
        assert!(!labels.connected(&links));
        labels.merge_small(2, 64);
        assert_eq!(labels.count(), 1);
        assert_eq!(labels.part_cells(&mask).unwrap()[0].mask.inside_count(), 8);
    }

    #[test]
    fn part_cells_keep_the_grid() {
        let labels = Labels::pieces_of_strips(&u_room(), |_, j| usize::from(j > 0), 0.0);
        let parts = labels.part_cells(&u_room()).unwrap();
        let right_arm = parts
            .iter()
            .find(|p| p.rect.min.x == 4.0)
            .expect("the right arm is a part");
        assert_eq!(right_arm.mask.inside_count(), 2);
        assert_eq!(right_arm.rect.min.y, 1.0);
        assert_eq!(right_arm.rect.max.y, 3.0);
        assert!((right_arm.centroid - Point2::new(4.5, 2.0)).norm() < 1e-12);
    }
}
