//! The JSON file format of a world: plain serde structs that name objects by id.
//!
//! A [`WorldSpec`] is what a file holds; [`crate::World::from_spec`] validates it and
//! builds the world, and [`crate::World::to_spec`] gives it back, so that
//! save → load is the identity. `docs/world-format.md` documents every field with a
//! complete example.

use serde::{Deserialize, Serialize};
use sweep_core::DoorState;

/// The default reflectivity of walls (white paint).
pub const DEFAULT_WALL_REFLECTIVITY: f64 = 0.9;

fn default_wall_reflectivity() -> f64 {
    DEFAULT_WALL_REFLECTIVITY
}

#[allow(
    clippy::trivially_copy_pass_by_ref,
    reason = "serde's skip_serializing_if passes a reference"
)]
fn is_unknown(state: &DoorState) -> bool {
    *state == DoorState::Unknown
}

/// A whole world as a file describes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldSpec {
    /// A free-form name of the world.
    #[serde(default)]
    pub name: String,
    /// Reflectivity of every wall in [0, 1] (default 0.9).
    #[serde(default = "default_wall_reflectivity")]
    pub wall_reflectivity: f64,
    /// The sectors: rooms, corridors and parts of corridors.
    pub sectors: Vec<SectorSpec>,
    /// The door-objects.
    #[serde(default)]
    pub doors: Vec<DoorSpec>,
    /// Sector–sector edges: pairs of sector ids that are parts of one corridor and share
    /// an open boundary.
    #[serde(default)]
    pub links: Vec<[String; 2]>,
    /// Furniture and equipment (unknown to the planner).
    #[serde(default)]
    pub furniture: Vec<FurnitureSpec>,
    /// The goal sectors `M_G`; every sector when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goals: Option<Vec<String>>,
    /// Start sectors of a team, one per robot (optional).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub starts: Vec<String>,
}

impl WorldSpec {
    /// The same world with every length multiplied by `factor` (sectors, centres, doors,
    /// furniture), e.g. the paper's 15 × 10 m office at 1/5 scale for Khepera-sized
    /// robots. Probabilities, cluttering and reflectivities are kept. The result is
    /// validated when it is built into a world.
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_world::World;
    /// let small = World::from_spec(&World::paper_office().to_spec().scaled(0.2)).unwrap();
    /// assert!((small.bounds().width() - 3.0).abs() < 1e-9);
    /// ```
    #[must_use]
    pub fn scaled(&self, factor: f64) -> Self {
        let p = |v: [f64; 2]| [v[0] * factor, v[1] * factor];
        let mut out = self.clone();
        for s in &mut out.sectors {
            s.top_left = p(s.top_left);
            s.bottom_right = p(s.bottom_right);
            s.centre = s.centre.map(p);
        }
        for d in &mut out.doors {
            d.centre = p(d.centre);
            d.radius *= factor;
        }
        for f in &mut out.furniture {
            f.shape = match &f.shape {
                ShapeSpec::Rectangle {
                    top_left,
                    bottom_right,
                } => ShapeSpec::Rectangle {
                    top_left: p(*top_left),
                    bottom_right: p(*bottom_right),
                },
                ShapeSpec::Circle { centre, radius } => ShapeSpec::Circle {
                    centre: p(*centre),
                    radius: radius * factor,
                },
                ShapeSpec::ConvexPolygon { points } => ShapeSpec::ConvexPolygon {
                    points: points.iter().map(|&v| p(v)).collect(),
                },
            };
        }
        out
    }
}

/// A sector: an axis-aligned rectangle given by the paper's top-left and bottom-right
/// corners (y up), a centre point and a cluttering coefficient.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectorSpec {
    /// Unique id, e.g. "S1".
    pub id: String,
    /// `[x, y]` of the top-left corner (smallest x, largest y), in meters.
    pub top_left: [f64; 2],
    /// `[x, y]` of the bottom-right corner (largest x, smallest y), in meters.
    pub bottom_right: [f64; 2],
    /// `[x, y]` of the centre point; the rectangle's centre when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre: Option<[f64; 2]>,
    /// The cluttering coefficient c ≥ 0 (default 0).
    #[serde(default)]
    pub cluttering: f64,
}

/// A door-object: a circle centred on the wall between two sectors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DoorSpec {
    /// Unique id, e.g. "D3,4".
    pub id: String,
    /// The ids of the two sectors the door joins.
    pub sectors: [String; 2],
    /// `[x, y]` of the circle's centre, on the shared wall, in meters.
    pub centre: [f64; 2],
    /// The circle's radius (in meters): half the width of the opening.
    pub radius: f64,
    /// The probability o ∈ [0, 1] that the door is open.
    pub open_probability: f64,
    /// What is known of the door at run time (default "unknown").
    #[serde(default, skip_serializing_if = "is_unknown")]
    pub state: DoorState,
}

/// A piece of furniture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FurnitureSpec {
    /// Unique id.
    pub id: String,
    /// Its outline.
    pub shape: ShapeSpec,
    /// Surface reflectivity in [0, 1]: 1 white, 0 black (nearly invisible to IR).
    pub reflectivity: f64,
}

/// The outline of a piece of furniture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    /// An axis-aligned rectangle.
    Rectangle {
        /// `[x, y]` of the top-left corner.
        top_left: [f64; 2],
        /// `[x, y]` of the bottom-right corner.
        bottom_right: [f64; 2],
    },
    /// A circle.
    Circle {
        /// `[x, y]` of the centre.
        centre: [f64; 2],
        /// The radius (in meters).
        radius: f64,
    },
    /// A convex polygon, its vertices in order (either winding).
    ConvexPolygon {
        /// `[x, y]` of each vertex.
        points: Vec<[f64; 2]>,
    },
}
