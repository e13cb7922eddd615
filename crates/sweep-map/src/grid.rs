//! The occupancy grid: cells that are free, occupied or unknown, at a resolution in
//! meters per cell, placed in the world by the position of its lower-left corner.

use crate::distance::squared_edt;
use crate::error::Error;
use sweep_core::{Point2, Real, Rect};

/// The state of one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Cell {
    /// Known to be free.
    Free,
    /// Known to be occupied (a wall, furniture).
    Occupied,
    /// Not observed. The geometry treats it as solid; segmentation as not free.
    Unknown,
}

/// An occupancy grid in image order: row 0 is the top row (largest y), column 0 the
/// left one (smallest x), as the map's image shows it.
///
/// Cell `(col, row)` covers x ∈ [ox + col·r, ox + (col+1)·r] and
/// y ∈ [oy + (h−1−row)·r, oy + (h−row)·r] for origin (ox, oy) and resolution r, the
/// ROS map_server convention (the origin is the lower-left corner of the image).
///
/// # Examples
///
/// ```
/// use sweep_map::{Cell, OccupancyGrid};
/// use sweep_core::Point2;
/// let mut grid = OccupancyGrid::new(4, 3, 0.5, Point2::new(1.0, 2.0), Cell::Free).unwrap();
/// grid.set(0, 0, Cell::Occupied);
/// // The top-left cell spans x in [1, 1.5], y in [3, 3.5].
/// assert_eq!(grid.cell_at(Point2::new(1.2, 3.4)), Some((0, 0)));
/// assert_eq!(grid.get(0, 0), Some(Cell::Occupied));
/// assert_eq!(grid.bounds().max, Point2::new(3.0, 3.5));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    resolution: Real,
    origin: Point2,
    cells: Vec<Cell>,
    /// Distance (in cells) from each cell's centre to the nearest solid cell's centre;
    /// computed on first geometric query.
    clearance: std::sync::OnceLock<Vec<f32>>,
}

impl OccupancyGrid {
    /// A grid of `width` × `height` cells, all `fill`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a zero size, a resolution that is not finite and
    /// positive, or a non-finite origin.
    pub fn new(
        width: usize,
        height: usize,
        resolution: Real,
        origin: Point2,
        fill: Cell,
    ) -> Result<Self, Error> {
        Self::from_cells(
            width,
            height,
            resolution,
            origin,
            vec![fill; width.saturating_mul(height)],
        )
    }

    /// A grid from its cells in image order (row 0 at the top).
    ///
    /// # Errors
    ///
    /// As [`OccupancyGrid::new`], and [`Error::InvalidParameter`] when `cells` does not
    /// hold `width × height` cells.
    pub fn from_cells(
        width: usize,
        height: usize,
        resolution: Real,
        origin: Point2,
        cells: Vec<Cell>,
    ) -> Result<Self, Error> {
        if width == 0 || height == 0 {
            return Err(Error::parameter(
                "size",
                format!("must be at least 1 x 1, got {width} x {height}"),
            ));
        }
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(Error::parameter(
                "resolution",
                format!("must be finite and > 0, got {resolution}"),
            ));
        }
        if !(origin.x.is_finite() && origin.y.is_finite()) {
            return Err(Error::parameter(
                "origin",
                format!("must be finite, got ({}, {})", origin.x, origin.y),
            ));
        }
        if cells.len() != width * height {
            return Err(Error::parameter(
                "cells",
                format!("{} cells for a {width} x {height} grid", cells.len()),
            ));
        }
        Ok(Self {
            width,
            height,
            resolution,
            origin,
            cells,
            clearance: std::sync::OnceLock::new(),
        })
    }

    /// A grid from a grey image (row 0 at the top) with ipa_room_segmentation's rule: a
    /// pixel ≥ 250 is free, anything darker occupied.
    ///
    /// # Errors
    ///
    /// As [`OccupancyGrid::from_cells`].
    pub fn from_grey(
        width: usize,
        height: usize,
        resolution: Real,
        origin: Point2,
        pixels: &[u8],
    ) -> Result<Self, Error> {
        let cells = pixels
            .iter()
            .map(|&p| if p >= 250 { Cell::Free } else { Cell::Occupied })
            .collect();
        Self::from_cells(width, height, resolution, origin, cells)
    }

    /// Width in cells.
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in cells.
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// The side of a cell (in meters).
    #[must_use]
    pub fn resolution(&self) -> Real {
        self.resolution
    }

    /// The world position of the grid's lower-left corner (in meters).
    #[must_use]
    pub fn origin(&self) -> Point2 {
        self.origin
    }

    /// All cells in image order.
    #[must_use]
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// The cell at column `col`, row `row` (row 0 at the top), `None` outside.
    #[must_use]
    pub fn get(&self, col: usize, row: usize) -> Option<Cell> {
        (col < self.width && row < self.height).then(|| self.cells[row * self.width + col])
    }

    /// Sets a cell; does nothing outside the grid.
    pub fn set(&mut self, col: usize, row: usize, cell: Cell) {
        if col < self.width && row < self.height {
            self.cells[row * self.width + col] = cell;
            self.clearance = std::sync::OnceLock::new();
        }
    }

    /// Whether a cell is free.
    #[must_use]
    pub fn is_free(&self, col: usize, row: usize) -> bool {
        self.get(col, row) == Some(Cell::Free)
    }

    /// A mask, in image order, of the free cells.
    #[must_use]
    pub fn free_mask(&self) -> Vec<bool> {
        self.cells.iter().map(|&c| c == Cell::Free).collect()
    }

    /// The number of free cells.
    #[must_use]
    pub fn free_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c == Cell::Free).count()
    }

    /// The cell (col, row) holding the world point `p`, `None` outside the grid or for a
    /// non-finite point.
    #[must_use]
    pub fn cell_at(&self, p: Point2) -> Option<(usize, usize)> {
        let fx = (p.x - self.origin.x) / self.resolution;
        let fy = (p.y - self.origin.y) / self.resolution;
        if !(fx.is_finite() && fy.is_finite()) || fx < 0.0 || fy < 0.0 {
            return None;
        }
        let (i, j) = (fx.floor() as usize, fy.floor() as usize);
        (i < self.width && j < self.height).then(|| (i, self.height - 1 - j))
    }

    /// The world position of a cell's centre.
    #[must_use]
    pub fn cell_centre(&self, col: usize, row: usize) -> Point2 {
        Point2::new(
            self.origin.x + (col as Real + 0.5) * self.resolution,
            self.origin.y + ((self.height - row) as Real - 0.5) * self.resolution,
        )
    }

    /// The rectangle the grid covers (in meters).
    #[must_use]
    pub fn bounds(&self) -> Rect {
        Rect::of_cells(self.origin, self.resolution, self.width, self.height)
    }

    /// Distance (in cells) from each cell centre to the nearest solid (not free) cell
    /// centre, image order; computed once and cached.
    pub(crate) fn clearance(&self) -> &[f32] {
        self.clearance.get_or_init(|| {
            let solid: Vec<bool> = self.cells.iter().map(|&c| c != Cell::Free).collect();
            clearance_of(&solid, self.width, self.height)
        })
    }
}

/// Distances (in cells) to the nearest `solid` cell centre, as f32.
pub(crate) fn clearance_of(solid: &[bool], width: usize, height: usize) -> Vec<f32> {
    let (d2, _) = squared_edt(solid, width, height, false);
    d2.iter().map(|&d| d.sqrt()).collect()
}
