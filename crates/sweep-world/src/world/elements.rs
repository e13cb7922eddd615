//! The parts of the world: sectors, doors and furniture.

use crate::validate;
use sweep_core::{Circle, DoorRecord, DoorState, Point2, Real, Rect, SectorId};

/// A sector of the world: a room, a corridor or a part of a corridor.
#[derive(Debug, Clone, PartialEq)]
pub struct Sector {
    /// Its id in files and tables, e.g. "S1".
    pub name: String,
    /// Its rectangle (in meters).
    pub rect: Rect,
    /// Its centre point (the paper's (x^p, y^p)), inside `rect`.
    pub centre: Point2,
    /// The cluttering coefficient c ≥ 0.
    pub cluttering: Real,
}

/// A door-object: a circle on the wall between two sectors.
#[derive(Debug, Clone, PartialEq)]
pub struct Door {
    /// Its id in files and tables, e.g. "D3,4".
    pub name: String,
    /// The circle (in meters); its diameter is the width of the opening.
    pub circle: Circle,
    /// The prior probability o ∈ [0, 1] of being open.
    pub open_probability: Real,
    /// What is known of it at run time.
    pub state: DoorState,
    /// The two sectors it joins.
    pub sectors: [SectorId; 2],
}

impl Door {
    /// o given the state: o when unknown, 1 when seen open, 0 when seen closed.
    #[must_use]
    pub fn effective_open_probability(&self) -> Real {
        self.attributes().effective_open_probability()
    }
}

// Their names and attributes, as sweep-core's topological layer reads them.
sweep_core::topology_records!(sector: Sector, door: Door);

/// The outline of a piece of furniture.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FurnitureShape {
    /// An axis-aligned rectangle.
    Rectangle(Rect),
    /// A circle.
    Circle(Circle),
    /// A convex polygon, vertices in the order given.
    ConvexPolygon(Vec<Point2>),
}

impl FurnitureShape {
    /// The bounding rectangle.
    #[must_use]
    pub fn bounding_rect(&self) -> Rect {
        match self {
            Self::Rectangle(r) => *r,
            Self::Circle(c) => Rect {
                min: c.centre - nalgebra::Vector2::repeat(c.radius),
                max: c.centre + nalgebra::Vector2::repeat(c.radius),
            },
            Self::ConvexPolygon(points) => {
                let mut r = Rect {
                    min: points[0],
                    max: points[0],
                };
                for p in points {
                    r.min = r.min.inf(p);
                    r.max = r.max.sup(p);
                }
                r
            }
        }
    }

    /// Whether `p` is inside the outline or on it.
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_core::{Circle, Point2};
    /// use sweep_world::FurnitureShape;
    /// let table = FurnitureShape::Circle(Circle::new(Point2::new(1.0, 1.0), 0.5).unwrap());
    /// assert!(table.contains(Point2::new(1.2, 1.2)) && !table.contains(Point2::new(2.0, 1.0)));
    /// ```
    #[must_use]
    pub fn contains(&self, p: Point2) -> bool {
        match self {
            Self::Rectangle(r) => r.contains(&p),
            Self::Circle(c) => c.contains(&p),
            Self::ConvexPolygon(points) => {
                let sign = validate::polygon_signed_area(points).signum();
                points
                    .iter()
                    .zip(points.iter().cycle().skip(1))
                    .all(|(a, b)| {
                        let (u, v) = (b - a, p - a);
                        (u.x * v.y - u.y * v.x) * sign >= 0.0
                    })
            }
        }
    }

    /// The area (in square meters).
    #[must_use]
    pub fn area(&self) -> Real {
        match self {
            Self::Rectangle(r) => r.area(),
            Self::Circle(c) => std::f64::consts::PI * c.radius * c.radius,
            Self::ConvexPolygon(points) => validate::polygon_signed_area(points).abs(),
        }
    }
}

/// A piece of furniture or equipment: unknown to the planner, seen by the robots.
#[derive(Debug, Clone, PartialEq)]
pub struct Furniture {
    /// Its id.
    pub name: String,
    /// Its outline.
    pub shape: FurnitureShape,
    /// Reflectivity in [0, 1] (1 white, 0 black).
    pub reflectivity: Real,
}
