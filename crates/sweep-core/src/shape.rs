//! The planar shapes of the workspace model: axis-aligned rectangles and circles.

use crate::error::{Error, require_finite, require_positive};
use crate::math::{Point2, Real};
use serde::{Deserialize, Serialize};

/// An axis-aligned rectangle (in meters), stored as its minimum and maximum corners.
///
/// The paper describes a sector by its top-left and bottom-right corners; with y up, the
/// top-left corner is `(min.x, max.y)` and the bottom-right one `(max.x, min.y)`.
///
/// # Examples
///
/// ```
/// use sweep_core::{Point2, Rect};
/// let r = Rect::from_corners(Point2::new(0.0, 10.0), Point2::new(3.75, 6.0)).unwrap();
/// assert_eq!(r.width(), 3.75);
/// assert_eq!(r.height(), 4.0);
/// assert!(r.contains(&Point2::new(1.0, 7.0)));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rect {
    /// The corner of smallest x and y.
    pub min: Point2,
    /// The corner of largest x and y.
    pub max: Point2,
}

impl Rect {
    /// A rectangle from its minimum and maximum corners.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] for a NaN or infinite coordinate, [`Error::NonPositive`] when
    /// the width or height is not positive.
    pub fn new(min: Point2, max: Point2) -> Result<Self, Error> {
        for (what, v) in [
            ("rectangle min.x", min.x),
            ("rectangle min.y", min.y),
            ("rectangle max.x", max.x),
            ("rectangle max.y", max.y),
        ] {
            require_finite(what, v)?;
        }
        require_positive("rectangle width", max.x - min.x)?;
        require_positive("rectangle height", max.y - min.y)?;
        Ok(Self { min, max })
    }

    /// A rectangle from the paper's top-left and bottom-right corners (y up).
    ///
    /// # Errors
    ///
    /// As [`Rect::new`].
    pub fn from_corners(top_left: Point2, bottom_right: Point2) -> Result<Self, Error> {
        Self::new(
            Point2::new(top_left.x, bottom_right.y),
            Point2::new(bottom_right.x, top_left.y),
        )
    }

    /// The rectangle a grid of `columns` × `rows` square cells of side `cell` spans from
    /// its corner `min` (the grid's numbers, unchecked: a grid has checked them).
    #[must_use]
    pub fn of_cells(min: Point2, cell: Real, columns: usize, rows: usize) -> Self {
        Self {
            min,
            max: Point2::new(min.x + columns as Real * cell, min.y + rows as Real * cell),
        }
    }

    /// The top-left corner `(min.x, max.y)`.
    #[must_use]
    pub fn top_left(&self) -> Point2 {
        Point2::new(self.min.x, self.max.y)
    }

    /// The bottom-right corner `(max.x, min.y)`.
    #[must_use]
    pub fn bottom_right(&self) -> Point2 {
        Point2::new(self.max.x, self.min.y)
    }

    /// Width along x (in meters).
    #[must_use]
    pub fn width(&self) -> Real {
        self.max.x - self.min.x
    }

    /// Height along y (in meters).
    #[must_use]
    pub fn height(&self) -> Real {
        self.max.y - self.min.y
    }

    /// Area (in square meters).
    #[must_use]
    pub fn area(&self) -> Real {
        self.width() * self.height()
    }

    /// The centre point.
    #[must_use]
    pub fn centre(&self) -> Point2 {
        nalgebra::center(&self.min, &self.max)
    }

    /// Whether `p` is inside or on the boundary.
    #[must_use]
    pub fn contains(&self, p: &Point2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// The area (in square meters) that `self` and `other` have in common.
    #[must_use]
    pub fn overlap_area(&self, other: &Rect) -> Real {
        let w = self.max.x.min(other.max.x) - self.min.x.max(other.min.x);
        let h = self.max.y.min(other.max.y) - self.min.y.max(other.min.y);
        if w > 0.0 && h > 0.0 { w * h } else { 0.0 }
    }

    /// The smallest rectangle holding both.
    #[must_use]
    pub fn union(&self, other: &Rect) -> Rect {
        Rect {
            min: Point2::new(self.min.x.min(other.min.x), self.min.y.min(other.min.y)),
            max: Point2::new(self.max.x.max(other.max.x), self.max.y.max(other.max.y)),
        }
    }
}

/// A circle (in meters): how the paper describes a door-object.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Circle {
    /// The centre.
    pub centre: Point2,
    /// The radius (in meters).
    pub radius: Real,
}

impl Circle {
    /// A circle of `radius` meters around `centre`.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] or [`Error::NonPositive`] for a bad centre or radius.
    pub fn new(centre: Point2, radius: Real) -> Result<Self, Error> {
        require_finite("circle centre x", centre.x)?;
        require_finite("circle centre y", centre.y)?;
        require_positive("circle radius", radius)?;
        Ok(Self { centre, radius })
    }

    /// Whether `p` is inside or on the circle.
    #[must_use]
    pub fn contains(&self, p: &Point2) -> bool {
        nalgebra::distance_squared(&self.centre, p) <= self.radius * self.radius
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_match_paper_convention() {
        let r = Rect::from_corners(Point2::new(0.0, 10.0), Point2::new(3.75, 6.0)).unwrap();
        assert_eq!(r.top_left(), Point2::new(0.0, 10.0));
        assert_eq!(r.bottom_right(), Point2::new(3.75, 6.0));
        assert_eq!(r.centre(), Point2::new(1.875, 8.0));
    }

    #[test]
    fn bad_rectangles_are_errors() {
        assert!(Rect::new(Point2::new(0.0, 0.0), Point2::new(f64::NAN, 1.0)).is_err());
        assert!(Rect::new(Point2::new(0.0, 0.0), Point2::new(0.0, 1.0)).is_err());
        assert!(Circle::new(Point2::origin(), -1.0).is_err());
    }

    #[test]
    fn overlap() {
        let a = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 2.0)).unwrap();
        let b = Rect::new(Point2::new(1.0, 1.0), Point2::new(3.0, 3.0)).unwrap();
        let c = Rect::new(Point2::new(2.0, 0.0), Point2::new(3.0, 1.0)).unwrap();
        assert_eq!(a.overlap_area(&b), 1.0);
        assert_eq!(a.overlap_area(&c), 0.0);
    }
}
