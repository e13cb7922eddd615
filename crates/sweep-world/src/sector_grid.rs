//! A uniform grid over the sectors' rectangles, for [`crate::World::sector_at`]: a point
//! query reads one cell's short list instead of walking a tree, which matters for the
//! per-cell queries of the coverage grid and the end-of-run accounting (millions of
//! points in a large building).

use crate::world::Sector;
use sweep_core::{Point2, Real, SectorId};

/// The most cells per sector (the grid is about as fine as a sector).
const CELLS_PER_SECTOR: usize = 4;

/// Each cell lists (in CSR form) the sectors whose rectangle meets it, boundaries
/// included, in id order.
#[derive(Debug, Clone, Default)]
pub(crate) struct SectorGrid {
    min: Point2,
    cell: Real,
    nx: usize,
    ny: usize,
    offsets: Vec<u32>,
    list: Vec<u32>,
}

impl SectorGrid {
    /// The grid of `sectors` (empty when there are none or their extent is not finite).
    pub(crate) fn new(sectors: &[Sector]) -> Self {
        let Some(first) = sectors.first() else {
            return Self::default();
        };
        let (mut min, mut max) = (first.rect.min, first.rect.max);
        let mut area = 0.0;
        for s in sectors {
            min = Point2::new(min.x.min(s.rect.min.x), min.y.min(s.rect.min.y));
            max = Point2::new(max.x.max(s.rect.max.x), max.y.max(s.rect.max.y));
            area += s.rect.area();
        }
        let (w, h) = (max.x - min.x, max.y - min.y);
        let cells = (CELLS_PER_SECTOR * sectors.len()) as Real;
        let cell = (area / sectors.len() as Real)
            .sqrt()
            .max((w * h / cells).sqrt());
        if !(cell.is_finite() && cell > 0.0) {
            return Self::default();
        }
        let nx = ((w / cell).floor() as usize + 1).max(1);
        let ny = ((h / cell).floor() as usize + 1).max(1);
        let mut grid = Self {
            min,
            cell,
            nx,
            ny,
            offsets: Vec::new(),
            list: Vec::new(),
        };
        // count, then fill (sectors in id order within each cell)
        let mut counts = vec![0u32; nx * ny + 1];
        let ranges: Vec<_> = sectors
            .iter()
            .map(|s| (grid.cell_of(s.rect.min), grid.cell_of(s.rect.max)))
            .collect();
        for &((x0, y0), (x1, y1)) in &ranges {
            for y in y0..=y1 {
                for x in x0..=x1 {
                    counts[y * nx + x + 1] += 1;
                }
            }
        }
        for i in 1..counts.len() {
            counts[i] += counts[i - 1];
        }
        let mut fill = counts.clone();
        grid.list = vec![0; counts[nx * ny] as usize];
        for (id, &((x0, y0), (x1, y1))) in ranges.iter().enumerate() {
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let at = &mut fill[y * nx + x];
                    grid.list[*at as usize] = id as u32;
                    *at += 1;
                }
            }
        }
        grid.offsets = counts;
        grid
    }

    /// The cell of `p`, clamped to the grid (monotone in each coordinate, so a point of
    /// a rectangle lies in a cell between those of its corners).
    fn cell_of(&self, p: Point2) -> (usize, usize) {
        let u = ((p.x - self.min.x) / self.cell).floor().max(0.0) as usize;
        let v = ((p.y - self.min.y) / self.cell).floor().max(0.0) as usize;
        (u.min(self.nx - 1), v.min(self.ny - 1))
    }

    /// The sector of least id whose rectangle holds `p` (boundary included), if any.
    pub(crate) fn sector_at(&self, sectors: &[Sector], p: Point2) -> Option<SectorId> {
        if self.offsets.is_empty() || !(p.x.is_finite() && p.y.is_finite()) {
            return None;
        }
        let (x, y) = self.cell_of(p);
        let i = y * self.nx + x;
        let (a, b) = (self.offsets[i] as usize, self.offsets[i + 1] as usize);
        self.list[a..b]
            .iter()
            .find(|&&s| sectors[s as usize].rect.contains(&p))
            .map(|&s| SectorId(s))
    }
}

#[cfg(test)]
mod tests {
    use crate::OfficeGenerator;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use sweep_core::{Point2, SectorId};

    #[test]
    fn the_grid_agrees_with_a_scan_of_every_sector() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for (sectors, seed) in [(12, 0), (60, 1), (300, 2)] {
            let world = OfficeGenerator::new(sectors, seed).generate().unwrap();
            let scan = |p: Point2| {
                world
                    .sectors()
                    .iter()
                    .position(|s| s.rect.contains(&p))
                    .map(|i| SectorId(i as u32))
            };
            let b = world.bounds();
            // random points, a margin outside the bounds included, and every corner
            // and edge midpoint of every sector (shared boundaries)
            let mut points: Vec<Point2> = (0..2000)
                .map(|_| {
                    Point2::new(
                        rng.random_range(b.min.x - 1.0..b.max.x + 1.0),
                        rng.random_range(b.min.y - 1.0..b.max.y + 1.0),
                    )
                })
                .collect();
            for s in world.sectors() {
                let (lo, hi, c) = (s.rect.min, s.rect.max, s.rect.centre());
                points.extend([lo, hi, Point2::new(lo.x, hi.y), Point2::new(hi.x, lo.y)]);
                points.extend([Point2::new(lo.x, c.y), Point2::new(c.x, hi.y)]);
            }
            for p in points {
                assert_eq!(world.sector_at(p), scan(p), "at {p:?}");
            }
        }
    }
}
