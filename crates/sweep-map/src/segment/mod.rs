//! Room segmentation: free space split into rooms, each a label 1..=k.
//!
//! Four methods share the [`Segmenter`] trait, after the survey of Bormann et al.
//! (ICRA 2016): [`MorphologicalSegmenter`] (erode until rooms come apart),
//! [`DistanceSegmenter`] (threshold the distance transform where it yields the most
//! rooms), [`VoronoiSegmenter`] (cut the free space's Voronoi graph at its narrow
//! points) and [`WatershedSegmenter`] (ours: flood the distance transform from room
//! centres, and keep a boundary only at a door-like constriction). All parameters are in
//! meters.

mod common;
mod distance;
mod morphological;
mod voronoi;
mod watershed;

pub(crate) use common::components;
pub use distance::DistanceSegmenter;
pub use morphological::MorphologicalSegmenter;
pub use voronoi::VoronoiSegmenter;
pub use watershed::WatershedSegmenter;

use crate::error::Error;
use crate::grid::OccupancyGrid;

/// Room-size limits shared by the methods (areas in m², widths in meters).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct RoomParams {
    /// Smaller rooms are merged into a neighbour or dropped (in m²).
    pub min_room_area: f64,
    /// Larger regions are split further where the method can (in m²).
    pub max_room_area: f64,
    /// The widest passage that counts as a door (in meters).
    pub max_door_width: f64,
}

impl RoomParams {
    /// Limits with the given areas (in m²) and door width (in meters).
    #[must_use]
    pub fn new(min_room_area: f64, max_room_area: f64, max_door_width: f64) -> Self {
        Self {
            min_room_area,
            max_room_area,
            max_door_width,
        }
    }

    pub(crate) fn check(&self) -> Result<(), Error> {
        if !(self.min_room_area.is_finite() && self.min_room_area >= 0.0) {
            return Err(Error::parameter(
                "min_room_area",
                format!("must be finite and >= 0, got {}", self.min_room_area),
            ));
        }
        if self.max_room_area.is_nan() || self.max_room_area <= self.min_room_area {
            return Err(Error::parameter(
                "max_room_area",
                format!(
                    "must exceed min_room_area ({} <= {})",
                    self.max_room_area, self.min_room_area
                ),
            ));
        }
        if !(self.max_door_width.is_finite() && self.max_door_width > 0.0) {
            return Err(Error::parameter(
                "max_door_width",
                format!("must be finite and > 0, got {}", self.max_door_width),
            ));
        }
        Ok(())
    }
}

/// A segmentation: one label per cell of the map, in image order (0 = no room,
/// k = room k, 1 ≤ k ≤ `room_count`).
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct Segmentation {
    /// Width in cells.
    pub width: usize,
    /// Height in cells.
    pub height: usize,
    /// Labels in image order.
    pub labels: Vec<u16>,
    /// The number of rooms.
    pub room_count: usize,
}

impl Segmentation {
    /// A segmentation from labels (image order); rooms are renumbered 1..=k in the order
    /// of their first cell, so that equal partitions compare equal.
    ///
    /// # Errors
    ///
    /// [`Error::SizeMismatch`] when `labels` is not `width × height`.
    pub fn from_labels(width: usize, height: usize, labels: Vec<u16>) -> Result<Self, Error> {
        if labels.len() != width * height {
            return Err(Error::SizeMismatch {
                what: "labels".into(),
                got: (labels.len(), 1),
                expected: (width, height),
            });
        }
        let mut labels: Vec<u32> = labels.into_iter().map(u32::from).collect();
        let room_count = common::renumber(&mut labels);
        Ok(Self {
            width,
            height,
            labels: labels.into_iter().map(|l| l as u16).collect(),
            room_count,
        })
    }
}

/// A room segmentation method.
pub trait Segmenter {
    /// A short name ("morphological", "distance", "voronoi", "watershed").
    fn name(&self) -> &'static str;

    /// Splits the free cells of `grid` into rooms. Every free cell that is connected to
    /// a room gets that room's label; free specks smaller than the minimal room area
    /// stay 0.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for parameters out of range.
    fn segment(&self, grid: &OccupancyGrid) -> Result<Segmentation, Error>;
}

impl<T: Segmenter + ?Sized> Segmenter for Box<T> {
    fn name(&self) -> &'static str {
        (**self).name()
    }
    fn segment(&self, grid: &OccupancyGrid) -> Result<Segmentation, Error> {
        (**self).segment(grid)
    }
}

/// The names [`segmenter_by_name`] knows.
pub const METHODS: [&str; 4] = ["morphological", "distance", "voronoi", "watershed"];

/// A segmenter with default parameters by its name (see [`METHODS`]).
///
/// # Errors
///
/// [`Error::InvalidParameter`] for an unknown name.
pub fn segmenter_by_name(name: &str) -> Result<Box<dyn Segmenter>, Error> {
    Ok(match name {
        "morphological" => Box::new(MorphologicalSegmenter::default()),
        "distance" => Box::new(DistanceSegmenter::default()),
        "voronoi" => Box::new(VoronoiSegmenter::default()),
        "watershed" => Box::new(WatershedSegmenter::default()),
        other => {
            return Err(Error::parameter(
                "method",
                format!("unknown method {other:?}; known: {}", METHODS.join(", ")),
            ));
        }
    })
}

/// Cells to m² for a grid.
pub(crate) fn cell_area(grid: &OccupancyGrid) -> f64 {
    grid.resolution() * grid.resolution()
}

/// The free cells' bounding box plus a one-cell margin: segmenting only inside it gives
/// the same result (the margin is all obstacle, so every distance is the same) on maps
/// with wide unknown surroundings, at a fraction of the work.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Crop {
    x0: usize,
    y0: usize,
    pub(crate) width: usize,
    pub(crate) height: usize,
    full_width: usize,
    full_height: usize,
}

impl Crop {
    /// The crop of `grid` and its free mask (image order, cropped).
    pub(crate) fn of(grid: &OccupancyGrid) -> (Self, Vec<bool>) {
        let (w, h) = (grid.width(), grid.height());
        let cells = grid.cells();
        let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
        for y in 0..h {
            let row = &cells[y * w..(y + 1) * w];
            if let Some(first) = row.iter().position(|&c| c == crate::Cell::Free) {
                let last = row
                    .iter()
                    .rposition(|&c| c == crate::Cell::Free)
                    .unwrap_or(first);
                x0 = x0.min(first);
                x1 = x1.max(last);
                y0 = y0.min(y);
                y1 = y;
            }
        }
        if x0 == usize::MAX {
            let crop = Self {
                x0: 0,
                y0: 0,
                width: 1,
                height: 1,
                full_width: w,
                full_height: h,
            };
            return (crop, vec![false]);
        }
        let (x0, y0) = (x0.saturating_sub(1), y0.saturating_sub(1));
        let (x1, y1) = ((x1 + 1).min(w - 1), (y1 + 1).min(h - 1));
        let crop = Self {
            x0,
            y0,
            width: x1 - x0 + 1,
            height: y1 - y0 + 1,
            full_width: w,
            full_height: h,
        };
        let mut free = Vec::with_capacity(crop.width * crop.height);
        for y in y0..=y1 {
            free.extend(
                cells[y * w + x0..=y * w + x1]
                    .iter()
                    .map(|&c| c == crate::Cell::Free),
            );
        }
        (crop, free)
    }

    /// A segmentation of the crop placed back into the whole map.
    pub(crate) fn expand(&self, seg: &Segmentation) -> Segmentation {
        let mut labels = vec![0u16; self.full_width * self.full_height];
        for y in 0..self.height {
            let src = &seg.labels[y * self.width..(y + 1) * self.width];
            let at = (self.y0 + y) * self.full_width + self.x0;
            labels[at..at + self.width].copy_from_slice(src);
        }
        Segmentation {
            width: self.full_width,
            height: self.full_height,
            labels,
            room_count: seg.room_count,
        }
    }
}
