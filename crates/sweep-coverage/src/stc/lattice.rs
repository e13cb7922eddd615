//! The sub-cell lattice of [`SpiralStc`](super::SpiralStc), how its lanes are fitted to
//! a region, and the coarse raster of mapped surfaces that tells whether a reading is
//! explained by the map.

use sweep_core::{Geometry, Point2, Real, Rect, Vector2};

/// The lattice of sub-cell centres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Lattice {
    pub(super) origin: Point2,
    pub(super) pitch: Vector2,
    pub(super) nx: usize,
    pub(super) ny: usize,
}

impl Lattice {
    pub(super) fn index(&self, i: usize, j: usize) -> usize {
        j * self.nx + i
    }

    pub(super) fn coords(&self, k: usize) -> (usize, usize) {
        (k % self.nx, k / self.nx)
    }

    pub(super) fn centre(&self, k: usize) -> Point2 {
        let (i, j) = self.coords(k);
        Point2::new(
            self.origin.x + i as Real * self.pitch.x,
            self.origin.y + j as Real * self.pitch.y,
        )
    }

    pub(super) fn nearest(&self, p: Point2) -> usize {
        let f = |v: Real, o: Real, s: Real, n: usize| -> usize {
            if s > 0.0 {
                (((v - o) / s).round().max(0.0) as usize).min(n - 1)
            } else {
                0
            }
        };
        self.index(
            f(p.x, self.origin.x, self.pitch.x, self.nx),
            f(p.y, self.origin.y, self.pitch.y, self.ny),
        )
    }

    /// The 4-neighbours of `k` with the edge-bit index of the edge: (neighbour, edge
    /// owner, 0 = east edge / 1 = north edge of the owner).
    pub(super) fn neighbours(&self, k: usize) -> impl Iterator<Item = (usize, usize, usize)> {
        let (i, j) = self.coords(k);
        let (nx, ny) = (self.nx, self.ny);
        let e = (i + 1 < nx).then(|| (k + 1, k, 0));
        let n = (j + 1 < ny).then(|| (k + nx, k, 1));
        let w = (i > 0).then(|| (k - 1, k - 1, 0));
        let s = (j > 0).then(|| (k - nx, k - nx, 1));
        [e, n, w, s].into_iter().flatten()
    }
}

/// Lanes along one axis: `(first centre, pitch, count)`.
pub(super) fn lanes(
    lo: Real,
    hi: Real,
    inset: Real,
    target: Real,
    fit: bool,
) -> (Real, Real, usize) {
    let (a, b) = (lo + inset, hi - inset);
    let span = b - a;
    if span <= 0.0 {
        return (0.5 * (lo + hi), target, 1);
    }
    if fit {
        // An even count, so that every mega-cell is whole: a half mega-cell along a
        // side would make the circumnavigation double back along it.
        let n = ((span / target - 1e-9).ceil().max(1.0) as usize + 1).next_multiple_of(2);
        (a, span / (n - 1) as Real, n)
    } else {
        let n = (span / target + 1e-9).floor() as usize + 1;
        (a + 0.5 * (span - (n - 1) as Real * target), target, n)
    }
}

/// A coarse raster of where the map has surfaces, to tell whether a reading is
/// explained by the map.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Raster {
    pub(super) origin: Point2,
    pub(super) res: Real,
    pub(super) nx: usize,
    pub(super) ny: usize,
    pub(super) occupied: Vec<bool>,
}

impl Raster {
    pub(super) fn new(geometry: &dyn Geometry, area: Rect, res: Real) -> Self {
        let nx = (area.width() / res).ceil().max(1.0) as usize;
        let ny = (area.height() / res).ceil().max(1.0) as usize;
        let half_diagonal = res * std::f64::consts::FRAC_1_SQRT_2;
        let mut occupied = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let c = sweep_core::cell_centre(area.min, res, i, j);
                occupied.push(!geometry.disc_is_free(c, half_diagonal));
            }
        }
        Self {
            origin: area.min,
            res,
            nx,
            ny,
            occupied,
        }
    }

    /// Whether the map has a surface near `p`; points off the raster count as
    /// occupied (unknown: the map may hold anything there).
    pub(super) fn occupied(&self, p: Point2) -> bool {
        let (x, y) = (
            (p.x - self.origin.x) / self.res,
            (p.y - self.origin.y) / self.res,
        );
        if !(x >= 0.0 && y >= 0.0) {
            return true;
        }
        let (i, j) = (x as usize, y as usize);
        if i >= self.nx || j >= self.ny {
            return true;
        }
        self.occupied[j * self.nx + i]
    }
}
