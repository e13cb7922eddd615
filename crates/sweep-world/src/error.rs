//! Errors of loading, validating and changing a world.

/// What is wrong with a world description or a change to a world.
///
/// Every variant names the offending object by its id (its name in the file).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The text is not valid JSON, or does not have the shape of a world file.
    #[error("invalid world file at line {line}, column {column}: {message}")]
    Parse {
        /// 1-based line of the fault.
        line: usize,
        /// 1-based column of the fault.
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// A file could not be read or written.
    #[error("cannot access {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// What the operating system said.
        message: String,
    },
    /// The world has no sector.
    #[error("the world has no sector")]
    NoSectors,
    /// An object has an empty id, or one of only white space.
    #[error("{kind} number {index} has an empty or blank id")]
    EmptyId {
        /// "sector", "door" or "furniture".
        kind: &'static str,
        /// Its 0-based position in its list.
        index: usize,
    },
    /// Two objects share an id.
    #[error("duplicate id {id:?}")]
    DuplicateId {
        /// The id used twice.
        id: String,
    },
    /// An object refers to an id that names nothing.
    #[error("{object:?} refers in {field} to unknown id {id:?}")]
    UnknownId {
        /// Who refers to it (`"links[3]"`, `"goals"`, a door's id...).
        object: String,
        /// Which field.
        field: &'static str,
        /// The dangling id.
        id: String,
    },
    /// An edge would join two doors (the graph has only sector–door and sector–sector
    /// edges).
    #[error(
        "{object:?} would join door {door:?} to door {other:?}: door–door edges are not allowed"
    )]
    DoorDoorEdge {
        /// The object that asks for the edge (a door, or `"links[k]"`).
        object: String,
        /// One door.
        door: String,
        /// The other door.
        other: String,
    },
    /// A corridor link names a door; sector–door edges come from a door's `sectors`.
    #[error(
        "links[{index}] names door {door:?}: links join sectors; a door's edges come from its sectors field"
    )]
    LinkToDoor {
        /// 0-based position in `links`.
        index: usize,
        /// The door named.
        door: String,
    },
    /// A door or link joins a sector to itself.
    #[error("{object:?} joins sector {sector:?} to itself")]
    SelfEdge {
        /// The door or `"links[k]"`.
        object: String,
        /// The sector.
        sector: String,
    },
    /// The same pair of sectors is linked twice.
    #[error("links[{index}] repeats the link between {a:?} and {b:?}")]
    DuplicateLink {
        /// 0-based position of the repeat in `links`.
        index: usize,
        /// One sector.
        a: String,
        /// The other.
        b: String,
    },
    /// A corridor link joins sectors that do not share a boundary.
    #[error("links[{index}] joins {a:?} and {b:?}, which share no boundary")]
    LinkNotAdjacent {
        /// 0-based position in `links`.
        index: usize,
        /// One sector.
        a: String,
        /// The other.
        b: String,
    },
    /// A door's circle is not centred on a wall its two sectors share, or its opening
    /// runs past the shared part.
    #[error("door {door:?} is not on a wall that {a:?} and {b:?} share")]
    DoorNotOnSharedWall {
        /// The door.
        door: String,
        /// One sector.
        a: String,
        /// The other.
        b: String,
    },
    /// A door's probability of being open is neither 0 nor in [10⁻⁶, 1] (see
    /// [`crate::validate::MIN_OPEN_PROBABILITY`]).
    #[error("door {door:?} has open probability {value:?}: it must be 0 or in [1e-6, 1]")]
    ProbabilityOutOfRange {
        /// The door.
        door: String,
        /// The value given.
        value: f64,
    },
    /// A reflectivity is outside [0, 1].
    #[error("{object:?} has reflectivity {value}, outside [0, 1]")]
    ReflectivityOutOfRange {
        /// The object ("walls" for the wall reflectivity).
        object: String,
        /// The value given.
        value: f64,
    },
    /// A number is NaN, infinite, negative where it must not be, or beyond the world's
    /// coordinate range.
    #[error("{object:?} has invalid {field}: {value:?} ({reason})")]
    InvalidNumber {
        /// The object.
        object: String,
        /// The field.
        field: &'static str,
        /// The value given.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// A sector's centre point lies outside its rectangle.
    #[error("sector {sector:?} has its centre outside its rectangle")]
    CentreOutsideSector {
        /// The sector.
        sector: String,
    },
    /// Two sectors overlap (they may only share boundaries).
    #[error("sectors {a:?} and {b:?} overlap")]
    OverlappingSectors {
        /// One sector.
        a: String,
        /// The other.
        b: String,
    },
    /// Two doors between the same sectors have overlapping openings (one door written
    /// twice, or two doors in one opening).
    #[error("doors {a:?} and {b:?} overlap: their openings share a piece of wall")]
    OverlappingDoors {
        /// One door.
        a: String,
        /// The other.
        b: String,
    },
    /// The goal list is given but empty: nothing to clean.
    #[error("the goal list is empty (leave it out to make every sector a goal)")]
    NoGoals,
    /// A sector is named twice in the goal list.
    #[error("goal sector {goal:?} is listed more than once")]
    DuplicateGoal {
        /// The goal.
        goal: String,
    },
    /// A piece of furniture is not wholly inside the sectors.
    #[error("furniture {furniture:?} lies (partly) outside every sector")]
    FurnitureOutsideSectors {
        /// The furniture.
        furniture: String,
    },
    /// A polygon is not convex, has fewer than 3 points or no area.
    #[error("furniture {furniture:?} is not a convex polygon with positive area")]
    NonConvexPolygon {
        /// The furniture.
        furniture: String,
    },
    /// A goal sector that no usable path reaches (from the start sectors, or from the
    /// first goal when there are none).
    #[error("goal sector {goal:?} cannot be reached")]
    UnreachableGoal {
        /// The goal.
        goal: String,
    },
    /// A weight rule gave a negative or NaN weight.
    #[error(
        "weight rule gave {weight} for the edge {from:?} – {to:?}; weights must be >= 0 or infinite (no edge)"
    )]
    InvalidWeight {
        /// One end.
        from: String,
        /// The other end.
        to: String,
        /// The weight given.
        weight: f64,
    },
    /// An id given to a run-time change names no object of this world.
    #[error("no {kind} with index {index} in this world")]
    NoSuchObject {
        /// "sector", "door" or "furniture".
        kind: &'static str,
        /// The index given.
        index: usize,
    },
    /// A request is larger than the configured limit.
    #[error("{what}: {requested} is beyond the limit of {limit}")]
    TooLarge {
        /// What was asked for.
        what: &'static str,
        /// How many.
        requested: usize,
        /// The limit.
        limit: usize,
    },
    /// Another fault the topological layer found (sweep-core's error).
    #[error("topological layer: {source}")]
    Layer {
        /// What the layer reported.
        #[source]
        source: sweep_core::Error,
    },
}
