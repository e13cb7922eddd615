//! The world built from a validated [`WorldSpec`] and written back to one, as JSON or
//! a file.

use crate::error::Error;
use crate::sector_grid::SectorGrid;
use crate::spec::{DoorSpec, FurnitureSpec, SectorSpec, ShapeSpec, WorldSpec};
use crate::validate;
use crate::weight::{DistanceWeight, Rule, WeightRule};
use std::sync::{Arc, OnceLock};
use sweep_core::{Circle, IdRange, NodeId, Point2, Rect, SectorId, TopologicalLayer};

use super::{Door, Furniture, FurnitureShape, Sector, World};

pub(super) fn point(p: [f64; 2]) -> Point2 {
    Point2::new(p[0], p[1])
}

pub(super) fn pair(p: Point2) -> [f64; 2] {
    [p.x, p.y]
}

pub(super) fn rect_from(top_left: [f64; 2], bottom_right: [f64; 2]) -> Rect {
    // Validated beforehand: finite and positive size.
    Rect {
        min: Point2::new(top_left[0], bottom_right[1]),
        max: Point2::new(bottom_right[0], top_left[1]),
    }
}

impl World {
    /// Validates `spec` and builds the world, with the default [`DistanceWeight`] rule.
    ///
    /// # Errors
    ///
    /// The first fault found, naming the object: see [`Error`] for the list.
    pub fn from_spec(spec: &WorldSpec) -> Result<Self, Error> {
        Self::from_spec_with_rule(spec, Arc::new(DistanceWeight))
    }

    /// As [`World::from_spec`], with a weight rule of your own.
    ///
    /// # Errors
    ///
    /// As [`World::from_spec`], and [`Error::InvalidWeight`] when the rule gives a NaN
    /// or negative weight.
    pub fn from_spec_with_rule(
        spec: &WorldSpec,
        weight_rule: Arc<dyn WeightRule>,
    ) -> Result<Self, Error> {
        let names = validate::ids(spec)?;
        validate::numbers(spec)?;
        let sector_of = |object: &str, field: &'static str, id: &str| -> Result<SectorId, Error> {
            match names.get(id) {
                Some(NodeId::Sector(s)) => Ok(*s),
                _ => Err(Error::UnknownId {
                    object: object.to_owned(),
                    field,
                    id: id.to_owned(),
                }),
            }
        };
        let sectors: Vec<Sector> = spec
            .sectors
            .iter()
            .map(|s| {
                let rect = rect_from(s.top_left, s.bottom_right);
                Sector {
                    name: s.id.clone(),
                    rect,
                    centre: s.centre.map_or_else(|| rect.centre(), point),
                    cluttering: s.cluttering,
                }
            })
            .collect();
        let mut doors = Vec::with_capacity(spec.doors.len());
        for d in &spec.doors {
            let mut ends = [SectorId(0); 2];
            for (end, id) in ends.iter_mut().zip(&d.sectors) {
                if let Some(NodeId::Door(_)) = names.get(id.as_str()) {
                    return Err(Error::DoorDoorEdge {
                        object: d.id.clone(),
                        door: d.id.clone(),
                        other: id.clone(),
                    });
                }
                *end = sector_of(&d.id, "sectors", id)?;
            }
            doors.push(Door {
                name: d.id.clone(),
                circle: Circle {
                    centre: point(d.centre),
                    radius: d.radius,
                },
                open_probability: d.open_probability,
                state: d.state,
                sectors: ends,
            });
        }
        let mut links = Vec::with_capacity(spec.links.len());
        for (index, [a, b]) in spec.links.iter().enumerate() {
            let object = format!("links[{index}]");
            match (names.get(a.as_str()), names.get(b.as_str())) {
                (Some(NodeId::Door(_)), Some(NodeId::Door(_))) => {
                    return Err(Error::DoorDoorEdge {
                        object,
                        door: a.clone(),
                        other: b.clone(),
                    });
                }
                (Some(NodeId::Door(_)), _) => {
                    return Err(Error::LinkToDoor {
                        index,
                        door: a.clone(),
                    });
                }
                (_, Some(NodeId::Door(_))) => {
                    return Err(Error::LinkToDoor {
                        index,
                        door: b.clone(),
                    });
                }
                _ => {}
            }
            links.push([
                sector_of(&object, "links", a)?,
                sector_of(&object, "links", b)?,
            ]);
        }
        let goals = match &spec.goals {
            Some(goals) => goals
                .iter()
                .map(|g| sector_of("goals", "goals", g))
                .collect::<Result<Vec<_>, _>>()?,
            None => IdRange::new(sectors.len()).collect(),
        };
        let starts = spec
            .starts
            .iter()
            .map(|s| sector_of("starts", "starts", s))
            .collect::<Result<Vec<_>, _>>()?;
        let furniture: Vec<Furniture> = spec
            .furniture
            .iter()
            .map(|f| Furniture {
                name: f.id.clone(),
                shape: match &f.shape {
                    ShapeSpec::Rectangle {
                        top_left,
                        bottom_right,
                    } => FurnitureShape::Rectangle(rect_from(*top_left, *bottom_right)),
                    ShapeSpec::Circle { centre, radius } => FurnitureShape::Circle(Circle {
                        centre: point(*centre),
                        radius: *radius,
                    }),
                    ShapeSpec::ConvexPolygon { points } => {
                        FurnitureShape::ConvexPolygon(points.iter().copied().map(point).collect())
                    }
                },
                reflectivity: f.reflectivity,
            })
            .collect();

        validate::sectors_disjoint(&sectors)?;
        validate::links_adjacent(&sectors, &links)?;
        validate::doors_on_shared_walls(&sectors, &doors)?;
        validate::doors_apart(&sectors, &doors)?;
        validate::goals_distinct(&sectors, &goals)?;
        let sector_grid = SectorGrid::new(&sectors);
        let topology =
            TopologicalLayer::new(sectors, doors, links, &Rule(&*weight_rule)).map_err(|e| {
                super::dynamics::layer_error(e, |n| match n {
                    NodeId::Sector(s) => spec.sectors[s.index()].id.clone(),
                    NodeId::Door(d) => spec.doors[d.index()].id.clone(),
                })
            })?;
        let world = Self {
            name: spec.name.clone(),
            wall_reflectivity: spec.wall_reflectivity,
            topology,
            furniture,
            goals,
            starts,
            weight_rule,
            graph: OnceLock::new(),
            sector_grid,
            geometry: OnceLock::new(),
        };
        validate::furniture_inside(&world)?;
        validate::goals_reachable(&world)?;
        Ok(world)
    }

    /// The description of this world, such that `World::from_spec(&w.to_spec())`
    /// equals `w`.
    #[must_use]
    pub fn to_spec(&self) -> WorldSpec {
        let name = |s: SectorId| self.sectors()[s.index()].name.clone();
        WorldSpec {
            name: self.name.clone(),
            wall_reflectivity: self.wall_reflectivity,
            sectors: self
                .sectors()
                .iter()
                .map(|s| SectorSpec {
                    id: s.name.clone(),
                    top_left: pair(s.rect.top_left()),
                    bottom_right: pair(s.rect.bottom_right()),
                    centre: Some(pair(s.centre)),
                    cluttering: s.cluttering,
                })
                .collect(),
            doors: self
                .doors()
                .iter()
                .map(|d| DoorSpec {
                    id: d.name.clone(),
                    sectors: [name(d.sectors[0]), name(d.sectors[1])],
                    centre: pair(d.circle.centre),
                    radius: d.circle.radius,
                    open_probability: d.open_probability,
                    state: d.state,
                })
                .collect(),
            links: self
                .links()
                .iter()
                .map(|[a, b]| [name(*a), name(*b)])
                .collect(),
            furniture: self
                .furniture
                .iter()
                .map(|f| FurnitureSpec {
                    id: f.name.clone(),
                    shape: match &f.shape {
                        FurnitureShape::Rectangle(r) => ShapeSpec::Rectangle {
                            top_left: pair(r.top_left()),
                            bottom_right: pair(r.bottom_right()),
                        },
                        FurnitureShape::Circle(c) => ShapeSpec::Circle {
                            centre: pair(c.centre),
                            radius: c.radius,
                        },
                        FurnitureShape::ConvexPolygon(points) => ShapeSpec::ConvexPolygon {
                            points: points.iter().copied().map(pair).collect(),
                        },
                    },
                    reflectivity: f.reflectivity,
                })
                .collect(),
            goals: Some(self.goals.iter().map(|g| name(*g)).collect()),
            starts: self.starts.iter().map(|s| name(*s)).collect(),
        }
    }

    /// Parses, validates and builds a world from JSON text.
    ///
    /// # Errors
    ///
    /// [`Error::Parse`] with line and column for text that is not a world file, else
    /// as [`World::from_spec`].
    pub fn from_json(text: &str) -> Result<Self, Error> {
        let spec: WorldSpec = serde_json::from_str(text).map_err(|e| Error::Parse {
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        Self::from_spec(&spec)
    }

    /// The world as pretty-printed JSON.
    #[must_use]
    pub fn to_json(&self) -> String {
        // A WorldSpec holds only strings, finite numbers and sequences: it always
        // serializes.
        serde_json::to_string_pretty(&self.to_spec()).unwrap_or_default()
    }

    /// Reads a world from a JSON file.
    ///
    /// # Errors
    ///
    /// [`Error::Io`] when the file cannot be read, else as [`World::from_json`].
    pub fn load(path: impl AsRef<std::path::Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_json(&text)
    }

    /// Writes the world to a JSON file.
    ///
    /// # Errors
    ///
    /// [`Error::Io`] when the file cannot be written.
    pub fn save(&self, path: impl AsRef<std::path::Path>) -> Result<(), Error> {
        let path = path.as_ref();
        std::fs::write(path, self.to_json() + "\n").map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }
}
