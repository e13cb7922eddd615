//! The world: both layers of the workspace model, built from a validated [`WorldSpec`].

use crate::error::Error;
use crate::geometry::GeometricLayer;
use crate::paths::{Adjacency, PathCache};
use crate::spec::{DoorSpec, FurnitureSpec, SectorSpec, ShapeSpec, WorldSpec};
use crate::validate;
use crate::weight::{DistanceWeight, WeightRule};
use core::fmt;
use petgraph::graph::UnGraph;
use std::collections::HashMap;
use std::sync::Arc;
use sweep_core::{
    Circle, DoorAttributes, DoorId, DoorState, FurnitureId, IdRange, Neighbour, NodeId, Point2,
    Real, Rect, SectorAttributes, SectorId, Topology,
};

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

    fn attributes(&self) -> DoorAttributes {
        DoorAttributes {
            circle: self.circle,
            open_probability: self.open_probability,
            state: self.state,
            sectors: self.sectors,
        }
    }
}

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

/// The workspace model of the paper: a weighted graph of sectors and doors (the
/// topological layer) and their rectangles, circles, walls and furniture (the geometric
/// layer).
///
/// Built only from a validated [`WorldSpec`] (a file, [`World::paper_office`], or the
/// [`crate::OfficeGenerator`]), so every world satisfies the invariants the validation
/// lists. Implements [`Topology`] and [`sweep_core::Geometry`].
///
/// # Examples
///
/// ```
/// use sweep_core::Topology;
/// use sweep_world::World;
///
/// let office = World::paper_office();
/// assert_eq!((office.sector_count(), office.door_count()), (12, 13));
/// let s4 = office.find("S4").unwrap();
/// let s9 = office.find("S9").unwrap();
/// let path = office.shortest_path(s4, s9).unwrap();
/// assert_eq!(path.first(), Some(&s4));
/// assert!(office.shortest_path_cost(s4, s9).unwrap() > 0.0);
/// ```
#[derive(Clone)]
pub struct World {
    name: String,
    wall_reflectivity: Real,
    sectors: Vec<Sector>,
    doors: Vec<Door>,
    links: Vec<[SectorId; 2]>,
    furniture: Vec<Furniture>,
    goals: Vec<SectorId>,
    starts: Vec<SectorId>,
    names: HashMap<String, NodeId>,
    weight_rule: Arc<dyn WeightRule>,
    graph: UnGraph<NodeId, Real>,
    adjacency: Adjacency,
    paths: PathCache,
    geometry: GeometricLayer,
}

impl fmt::Debug for World {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("World")
            .field("name", &self.name)
            .field("sectors", &self.sectors.len())
            .field("doors", &self.doors.len())
            .field("links", &self.links.len())
            .field("furniture", &self.furniture.len())
            .field("weight_rule", &self.weight_rule)
            .finish_non_exhaustive()
    }
}

/// Worlds are equal when their models are (the weight rule and caches aside).
impl PartialEq for World {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
            && self.wall_reflectivity.to_bits() == other.wall_reflectivity.to_bits()
            && self.sectors == other.sectors
            && self.doors == other.doors
            && self.links == other.links
            && self.furniture == other.furniture
            && self.goals == other.goals
            && self.starts == other.starts
    }
}

fn point(p: [f64; 2]) -> Point2 {
    Point2::new(p[0], p[1])
}

fn pair(p: Point2) -> [f64; 2] {
    [p.x, p.y]
}

fn rect_from(top_left: [f64; 2], bottom_right: [f64; 2]) -> Rect {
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
        let mut world = Self {
            name: spec.name.clone(),
            wall_reflectivity: spec.wall_reflectivity,
            sectors,
            doors,
            links,
            furniture,
            goals,
            starts,
            names,
            weight_rule,
            graph: UnGraph::default(),
            adjacency: Adjacency::default(),
            paths: PathCache::default(),
            geometry: GeometricLayer::default(),
        };
        world.rebuild_graph()?;
        world.geometry = GeometricLayer::build(&world);
        validate::furniture_inside(&world)?;
        validate::goals_reachable(&world)?;
        Ok(world)
    }

    /// The description of this world, such that `World::from_spec(&w.to_spec())`
    /// equals `w`.
    #[must_use]
    pub fn to_spec(&self) -> WorldSpec {
        let name = |s: SectorId| self.sectors[s.index()].name.clone();
        WorldSpec {
            name: self.name.clone(),
            wall_reflectivity: self.wall_reflectivity,
            sectors: self
                .sectors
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
                .doors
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
                .links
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

    /// Replaces the weight rule and recomputes weights and paths.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidWeight`] when the rule gives a NaN or negative weight; the world
    /// is then unchanged.
    pub fn set_weight_rule(&mut self, rule: Arc<dyn WeightRule>) -> Result<(), Error> {
        let old = std::mem::replace(&mut self.weight_rule, rule);
        if let Err(e) = self.rebuild_graph() {
            self.weight_rule = old;
            self.rebuild_graph()?;
            return Err(e);
        }
        Ok(())
    }

    /// Records what is known of a door (seen open, seen closed, unknown). Weights and
    /// shortest paths are recomputed; a closed door also blocks its opening in the
    /// geometric layer.
    ///
    /// # Errors
    ///
    /// [`Error::NoSuchObject`] for an unknown door.
    pub fn set_door_state(&mut self, door: DoorId, state: DoorState) -> Result<(), Error> {
        let d = self.door_mut(door)?;
        let old = d.state;
        if old == state {
            return Ok(());
        }
        d.state = state;
        self.reweigh_door(door)?;
        // Only a closed door has a leaf in the geometric layer.
        if (old == DoorState::Closed) != (state == DoorState::Closed) {
            self.geometry = GeometricLayer::build(self);
        }
        Ok(())
    }

    /// Recomputes the two edges of `door` after its state or probability changed: in
    /// place when both edges stay usable (a door seen open), else by a full rebuild.
    /// The path cache is dropped either way.
    fn reweigh_door(&mut self, door: DoorId) -> Result<(), Error> {
        let sector_count = self.sectors.len();
        let d = &self.doors[door.index()];
        let di = NodeId::Door(door).dense_index(sector_count);
        let weights: Vec<(SectorId, Real)> = d
            .sectors
            .iter()
            .map(|&s| (s, self.weight_rule.sector_door(&self.sectors[s.index()], d)))
            .collect();
        let in_place = weights.iter().all(|&(s, w)| {
            w.is_finite()
                && w >= 0.0
                && self
                    .adjacency
                    .neighbours(s.index())
                    .iter()
                    .any(|n| n.node == NodeId::Door(door))
        });
        if !in_place {
            return self.rebuild_graph();
        }
        for (s, w) in weights {
            self.adjacency.set_weight(s.index(), di, w);
            let (a, b) = ((s.index() as u32).into(), (di as u32).into());
            if let Some(e) = self.graph.find_edge(a, b) {
                self.graph[e] = w;
            }
        }
        self.paths = PathCache::new(sector_count + self.doors.len());
        Ok(())
    }

    /// Changes a door's prior probability of being open; weights and paths are
    /// recomputed.
    ///
    /// # Errors
    ///
    /// [`Error::NoSuchObject`] for an unknown door, [`Error::ProbabilityOutOfRange`]
    /// for a value that is neither 0 nor in [10⁻⁶, 1] (or NaN).
    pub fn set_door_open_probability(&mut self, door: DoorId, p: Real) -> Result<(), Error> {
        let d = self.door_mut(door)?;
        validate::open_probability(&d.name, p)?;
        d.open_probability = p;
        self.reweigh_door(door)
    }

    /// Moves or reshapes a piece of furniture at run time (the planner never knows).
    ///
    /// # Errors
    ///
    /// [`Error::NoSuchObject`] for an unknown piece, [`Error::InvalidNumber`],
    /// [`Error::NonConvexPolygon`] or [`Error::FurnitureOutsideSectors`] for a bad
    /// shape; the world is then unchanged.
    pub fn set_furniture_shape(
        &mut self,
        furniture: FurnitureId,
        shape: FurnitureShape,
    ) -> Result<(), Error> {
        let Some(piece) = self.furniture.get(furniture.index()) else {
            return Err(Error::NoSuchObject {
                kind: "furniture",
                index: furniture.index(),
            });
        };
        validate::furniture_shape(&piece.name, &shape)?;
        let old = std::mem::replace(&mut self.furniture[furniture.index()].shape, shape);
        if let Err(e) = validate::furniture_inside(self) {
            self.furniture[furniture.index()].shape = old;
            return Err(e);
        }
        self.geometry = GeometricLayer::build(self);
        Ok(())
    }

    fn door_mut(&mut self, door: DoorId) -> Result<&mut Door, Error> {
        self.doors.get_mut(door.index()).ok_or(Error::NoSuchObject {
            kind: "door",
            index: door.index(),
        })
    }

    /// Recomputes every edge weight, the usable-edge graph and clears the path cache.
    fn rebuild_graph(&mut self) -> Result<(), Error> {
        let sector_count = self.sectors.len();
        let n = sector_count + self.doors.len();
        let mut lists: Vec<Vec<Neighbour>> = vec![Vec::new(); n];
        let mut graph = UnGraph::with_capacity(n, 2 * self.doors.len() + self.links.len());
        for i in 0..n {
            graph.add_node(NodeId::from_dense_index(i, sector_count));
        }
        let mut add = |a: NodeId, b: NodeId, w: Real| -> Result<(), Error> {
            if w.is_nan() || w < 0.0 {
                return Err(Error::InvalidWeight {
                    from: self.names_of(a),
                    to: self.names_of(b),
                    weight: w,
                });
            }
            if w.is_finite() {
                let (ia, ib) = (a.dense_index(sector_count), b.dense_index(sector_count));
                lists[ia].push(Neighbour { node: b, weight: w });
                lists[ib].push(Neighbour { node: a, weight: w });
                graph.add_edge((ia as u32).into(), (ib as u32).into(), w);
            }
            Ok(())
        };
        for (i, door) in self.doors.iter().enumerate() {
            for s in door.sectors {
                let w = self.weight_rule.sector_door(&self.sectors[s.index()], door);
                add(NodeId::Sector(s), NodeId::Door(DoorId(i as u32)), w)?;
            }
        }
        for [a, b] in &self.links {
            let w = self
                .weight_rule
                .sector_sector(&self.sectors[a.index()], &self.sectors[b.index()]);
            add(NodeId::Sector(*a), NodeId::Sector(*b), w)?;
        }
        self.adjacency = Adjacency::new(sector_count, lists);
        self.graph = graph;
        self.paths = PathCache::new(n);
        Ok(())
    }

    fn names_of(&self, n: NodeId) -> String {
        self.name(n).unwrap_or_default().to_owned()
    }

    /// The world's name.
    #[must_use]
    pub fn world_name(&self) -> &str {
        &self.name
    }

    /// All sectors, indexed by [`SectorId`].
    #[must_use]
    pub fn sectors(&self) -> &[Sector] {
        &self.sectors
    }

    /// All doors, indexed by [`DoorId`].
    #[must_use]
    pub fn doors(&self) -> &[Door] {
        &self.doors
    }

    /// The sector–sector links (parts of one corridor).
    #[must_use]
    pub fn links(&self) -> &[[SectorId; 2]] {
        &self.links
    }

    /// All furniture, indexed by [`FurnitureId`].
    #[must_use]
    pub fn furniture(&self) -> &[Furniture] {
        &self.furniture
    }

    /// The goal sectors `M_G`.
    #[must_use]
    pub fn goals(&self) -> &[SectorId] {
        &self.goals
    }

    /// The start sectors of the team, if the file gave them.
    #[must_use]
    pub fn starts(&self) -> &[SectorId] {
        &self.starts
    }

    /// Reflectivity of the walls in [0, 1].
    #[must_use]
    pub fn wall_reflectivity(&self) -> Real {
        self.wall_reflectivity
    }

    /// The rectangle holding every sector (in meters).
    #[must_use]
    pub fn bounds(&self) -> Rect {
        self.sectors
            .iter()
            .skip(1)
            .fold(self.sectors[0].rect, |r, s| r.union(&s.rect))
    }

    /// The sector id called `name`.
    #[must_use]
    pub fn sector_id(&self, name: &str) -> Option<SectorId> {
        self.names.get(name).and_then(|n| n.sector())
    }

    /// The door id called `name`.
    #[must_use]
    pub fn door_id(&self, name: &str) -> Option<DoorId> {
        self.names.get(name).and_then(|n| n.door())
    }

    /// The furniture id called `name`.
    #[must_use]
    pub fn furniture_id(&self, name: &str) -> Option<FurnitureId> {
        self.furniture
            .iter()
            .position(|f| f.name == name)
            .map(|i| FurnitureId(i as u32))
    }

    /// The usable-edge graph as a petgraph graph: node `i` is the object of dense index
    /// `i` (sectors first, then doors; its weight is its [`NodeId`]), edge weights are
    /// the weight rule's. For petgraph's algorithms.
    #[must_use]
    pub fn graph(&self) -> &UnGraph<NodeId, Real> {
        &self.graph
    }

    /// The number of usable edges.
    #[must_use]
    pub fn edge_count(&self) -> usize {
        self.adjacency.edge_count()
    }

    /// The sector containing `p` (on a shared boundary, the one of smaller id).
    #[must_use]
    pub fn sector_at(&self, p: Point2) -> Option<SectorId> {
        self.geometry.sector_at(&self.sectors, p)
    }

    /// The wall segments of the geometric layer (closed door leaves included), for
    /// drawing.
    #[must_use]
    pub fn walls(&self) -> &[crate::geometry::WallSegment] {
        self.geometry.walls()
    }

    /// Computes the shortest paths from every node now (they are otherwise computed
    /// per source on first use) and returns the bytes the cache holds.
    ///
    /// # Complexity
    ///
    /// O(V · (V + E) log V) time, spread over every core by rayon with the `parallel`
    /// feature (on by default); V² × 12 bytes of
    /// memory.
    #[allow(
        clippy::must_use_candidate,
        reason = "called for its effect on the cache"
    )]
    pub fn compute_all_shortest_paths(&self) -> usize {
        let n = self.adjacency.node_count();
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            // Below a few hundred nodes a thread pool costs more than it saves.
            if n >= 512 {
                (0..n).into_par_iter().for_each(|i| {
                    let _ = self.paths.row(&self.adjacency, i);
                });
                return self.paths.heap_bytes();
            }
        }
        for i in 0..n {
            let _ = self.paths.row(&self.adjacency, i);
        }
        self.paths.heap_bytes()
    }

    /// How many sources have their shortest paths cached.
    #[must_use]
    pub fn cached_path_sources(&self) -> usize {
        self.paths.computed_rows()
    }

    pub(crate) fn geometric_layer(&self) -> &GeometricLayer {
        &self.geometry
    }
}

impl Topology for World {
    fn sector_count(&self) -> usize {
        self.sectors.len()
    }

    fn door_count(&self) -> usize {
        self.doors.len()
    }

    fn name(&self, node: NodeId) -> Option<&str> {
        match node {
            NodeId::Sector(s) => self.sectors.get(s.index()).map(|s| s.name.as_str()),
            NodeId::Door(d) => self.doors.get(d.index()).map(|d| d.name.as_str()),
        }
    }

    fn sector(&self, id: SectorId) -> Option<SectorAttributes> {
        self.sectors.get(id.index()).map(|s| SectorAttributes {
            rect: s.rect,
            centre: s.centre,
            cluttering: s.cluttering,
        })
    }

    fn door(&self, id: DoorId) -> Option<DoorAttributes> {
        self.doors.get(id.index()).map(Door::attributes)
    }

    fn neighbours(&self, node: NodeId) -> &[Neighbour] {
        if !self.contains(node) {
            return &[];
        }
        self.adjacency
            .neighbours(node.dense_index(self.sectors.len()))
    }

    fn shortest_path_cost(&self, from: NodeId, to: NodeId) -> Option<Real> {
        if !self.contains(from) || !self.contains(to) {
            return None;
        }
        let n = self.sectors.len();
        self.paths
            .row(&self.adjacency, from.dense_index(n))?
            .cost(to.dense_index(n))
    }

    fn shortest_path(&self, from: NodeId, to: NodeId) -> Option<Vec<NodeId>> {
        if !self.contains(from) || !self.contains(to) {
            return None;
        }
        let n = self.sectors.len();
        let source = from.dense_index(n);
        self.paths
            .row(&self.adjacency, source)?
            .path(source, to.dense_index(n), n)
    }

    fn find(&self, name: &str) -> Option<NodeId> {
        self.names.get(name).copied()
    }

    fn sector_at(&self, p: Point2) -> Option<SectorId> {
        World::sector_at(self, p)
    }

    fn goals(&self) -> &[SectorId] {
        World::goals(self)
    }
}

impl sweep_core::DoorObservation for World {
    fn observe_door(&mut self, door: DoorId, state: DoorState) -> bool {
        self.set_door_state(door, state).is_ok()
    }
}
