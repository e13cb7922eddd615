//! Rasterising any [`Geometry`] into an occupancy grid.

use crate::error::Error;
use crate::grid::{Cell, OccupancyGrid};
use sweep_core::{Geometry, Real, Rect};

/// The occupancy grid of `geometry` over `bounds` at `resolution` meters per cell: a
/// cell is occupied when the disc inscribed in it touches a surface (walls of zero
/// thickness on a cell boundary mark the cells on both sides), free otherwise.
///
/// The grid's origin is `bounds.min`; its size is `bounds` rounded up to whole cells.
///
/// # Errors
///
/// [`Error::InvalidParameter`] for a resolution that is not > 0, bounds that are not
/// finite or empty, or a grid of more than 100 million cells.
///
/// # Examples
///
/// ```
/// use sweep_core::{OpenSpace, Point2, Rect};
/// use sweep_map::rasterise;
/// let bounds = Rect { min: Point2::new(0.0, 0.0), max: Point2::new(1.0, 0.5) };
/// let grid = rasterise(&OpenSpace, bounds, 0.1).unwrap();
/// assert_eq!((grid.width(), grid.height()), (10, 5));
/// assert_eq!(grid.free_count(), 50);
/// ```
pub fn rasterise(
    geometry: &impl Geometry,
    bounds: Rect,
    resolution: Real,
) -> Result<OccupancyGrid, Error> {
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(Error::parameter(
            "resolution",
            format!("must be finite and > 0, got {resolution}"),
        ));
    }
    let (w, h) = (bounds.width() / resolution, bounds.height() / resolution);
    if !(w.is_finite() && h.is_finite() && w > 0.0 && h > 0.0) || w * h > 1e8 {
        return Err(Error::parameter(
            "bounds",
            format!("give an empty, infinite or too large grid ({w} x {h} cells)"),
        ));
    }
    // Round, but tolerate floating error in sizes that are whole numbers of cells.
    let (w, h) = ((w - 1e-9).ceil() as usize, (h - 1e-9).ceil() as usize);
    let mut grid = OccupancyGrid::new(w, h, resolution, bounds.min, Cell::Free)?;
    let radius = 0.5 * resolution;
    for row in 0..h {
        for col in 0..w {
            if !geometry.disc_is_free(grid.cell_centre(col, row), radius) {
                grid.set(col, row, Cell::Occupied);
            }
        }
    }
    Ok(grid)
}
