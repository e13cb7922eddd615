//! A world adapter that splits big sectors into parts, so idle robots can help in a big
//! room: [`SplitSectors`].
//!
//! The planner gives a whole sector to one robot. In the paper's office, eight rooms of
//! 15 m² among three robots cannot be shared evenly, and the team's makespan is set by the
//! robot with three rooms. Cutting every big sector into strips that are sectors of their
//! own, joined by sector–sector edges (`GoTo`, as the corridor's parts already are),
//! lets the planner share a room.

mod cut;
mod parts;

use crate::error::Error;
use cut::Cut;
use serde::{Deserialize, Serialize};
use sweep_core::{
    CellMask, DoorAttributes, DoorId, DoorObservation, DoorState, Geometry, Neighbour, NodeId,
    Point2, Real, Rect, SectorAttributes, SectorId, ShortestPaths, Topology,
};

/// The most parts one sector is cut into.
pub const MAX_PARTS: usize = 64;

/// How [`SplitSectors`] cuts sectors.
///
/// A sector whose free area (its cells' when the world gives them, else its rectangle's)
/// exceeds `max_area` is cut into `k = ⌈area ÷ max_area⌉` strips across its long axis,
/// fewer when a strip would be shorter than `min_width` along that axis (and at most
/// [`MAX_PARTS`]). A corridor — a sector whose area over its long side is under
/// `corridor_width` — is not split: robots pass through it, and a chain of parts would
/// make every passage a chain of `GoTo`s.
///
/// # Examples
///
/// ```
/// use sweep_sim::SplitParams;
/// let params = SplitParams::new(8.0)?.with_min_width(1.2)?;
/// assert_eq!(params.max_area, 8.0);
/// assert!(SplitParams::new(-1.0).is_err());
/// # Ok::<(), sweep_sim::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
#[non_exhaustive]
pub struct SplitParams {
    /// Sectors with more free floor than this are split (in m², > 0). Default 8: the
    /// paper's office rooms (15 m²) are halved, its corridor parts (7.5 m²) kept.
    pub max_area: Real,
    /// No part is shorter than this along the axis it is cut on (in meters, > 0), so a
    /// robot still sweeps it in lanes. Default 1.
    pub min_width: Real,
    /// Sectors narrower than this on average (free area ÷ the long side of their
    /// rectangle, in meters, ≥ 0) are corridors and stay whole. Default 2: the paper
    /// office's corridor parts (2 m wide) may still be split, a narrower corridor not.
    pub corridor_width: Real,
    /// Within a part of a sector the world gives cells of, two places join only through
    /// a passage at least this wide (in meters, ≥ 0; 0 joins any touching cells): a
    /// strip's cells behind a narrower neck are a piece of their own (merged into a
    /// neighbour when small). There is no wall between parts, but a robot cleaning a
    /// part keeps to its cells, so a neck between a wall and a cut is one it cannot
    /// clean through. Default 0.6: a vacuum-sized body (0.34 m) with room to steer.
    pub neck_width: Real,
}

impl Default for SplitParams {
    fn default() -> Self {
        Self {
            max_area: 8.0,
            min_width: 1.0,
            corridor_width: 2.0,
            neck_width: 0.6,
        }
    }
}

impl SplitParams {
    /// Sectors above `max_area` (in m²) are split; the default minimum width.
    ///
    /// # Errors
    ///
    /// As [`SplitParams::validate`].
    pub fn new(max_area: Real) -> Result<Self, Error> {
        let params = Self {
            max_area,
            ..Self::default()
        };
        params.validate()?;
        Ok(params)
    }

    /// The same with parts at least `min_width` (in meters) along their cut axis.
    ///
    /// # Errors
    ///
    /// As [`SplitParams::validate`].
    pub fn with_min_width(self, min_width: Real) -> Result<Self, Error> {
        let params = Self { min_width, ..self };
        params.validate()?;
        Ok(params)
    }

    /// The same with sectors narrower than `corridor_width` (in meters, ≥ 0; 0 splits
    /// every sector) kept whole.
    ///
    /// # Errors
    ///
    /// As [`SplitParams::validate`].
    pub fn with_corridor_width(self, corridor_width: Real) -> Result<Self, Error> {
        let params = Self {
            corridor_width,
            ..self
        };
        params.validate()?;
        Ok(params)
    }

    /// The same with parts joined inside only through passages at least `neck_width`
    /// (in meters, ≥ 0) wide.
    ///
    /// # Errors
    ///
    /// As [`SplitParams::validate`].
    pub fn with_neck_width(self, neck_width: Real) -> Result<Self, Error> {
        let params = Self { neck_width, ..self };
        params.validate()?;
        Ok(params)
    }

    /// Checks `max_area` and `min_width` are finite and > 0, `corridor_width` and
    /// `neck_width` finite and ≥ 0.
    ///
    /// # Errors
    ///
    /// [`Error::SplitParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        for (name, value) in [
            ("corridor_width", self.corridor_width),
            ("neck_width", self.neck_width),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::SplitParameter {
                    name,
                    value,
                    reason: "must be finite and >= 0",
                });
            }
        }
        for (name, value) in [("max_area", self.max_area), ("min_width", self.min_width)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::SplitParameter {
                    name,
                    value,
                    reason: "must be finite and > 0",
                });
            }
        }
        Ok(())
    }
}

/// Any world with its big sectors split into parts: a [`Topology`] whose sectors are the
/// parts, the world's [`Geometry`] unchanged (no wall between parts), door observations
/// passed through.
///
/// - Parts get dense ids, the parts of each sector in turn, in the world's sector order;
///   a sector that is not split keeps its name, attributes and cells; the parts of `S1`
///   are `S1.1`, `S1.2`, … from the smallest coordinate along the cut axis.
/// - A part is a strip of its sector's rectangle, centred in it, with the sector's
///   cluttering coefficient. With cells (a room of a segmented map), a part is one
///   4-connected piece of the sector's cells in a strip (a strip across both arms of a
///   U is two parts), pieces under a quarter of `max_area` merged into the neighbour
///   they share most border with; its rectangle is its cells' span, its centre the
///   inside cell nearest their centroid. `Clean` of a part covers its strip (its
///   cells), its edges a virtual wall like any sector's.
/// - Parts of a sector that touch (consecutive strips; pieces whose cells share a side)
///   are joined by a sector–sector edge (so the planner moves between them with `GoTo`)
///   of weight distance × (1 + c), the DESIGN.md rule. A sector whose pieces would not
///   all join so is not split.
/// - A door keeps its id and joins, on each side, the part that holds its centre (with
///   cells: whose cells hold it or lie nearest it). The world's edges are kept with
///   their weights scaled by the distance from the part's centre over the distance from
///   the sector's centre (the world's own weight when the sector is not split); a
///   sector–sector edge of the world joins the parts whose rectangles touch (the
///   nearest pair when none do).
/// - The goals are the parts of the world's goals.
/// - When a door is observed, the world learns it and the edges and shortest paths are
///   rebuilt from the world's.
///
/// # Examples
///
/// ```
/// use sweep_core::Topology;
/// use sweep_sim::{SplitParams, SplitSectors};
/// use sweep_world::World;
///
/// let office = SplitSectors::new(World::paper_office(), SplitParams::default())?;
/// // eight rooms of 15 m² halved, four corridor parts of 7.5 m² kept
/// assert_eq!(office.sector_count(), 20);
/// let s1 = office.find("S1.1").unwrap();
/// let s1_2 = office.find("S1.2").unwrap();
/// assert!(office.edge_weight(s1, s1_2).is_some()); // a GoTo between the halves
/// assert_eq!(office.door_count(), 13);
/// # Ok::<(), sweep_sim::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct SplitSectors<W> {
    inner: W,
    params: SplitParams,
    /// Per sector of the world: how it is cut, and the id of its first part.
    cuts: Vec<(Cut, usize)>,
    /// Per part: the sector of the world it is part of.
    part_of: Vec<SectorId>,
    names: Vec<String>,
    /// Per door: the part on each side.
    door_sides: Vec<[SectorId; 2]>,
    goals: Vec<SectorId>,
    /// Part pairs whose edge was observed not drivable ([`DoorObservation::observe_link`]),
    /// the lower id first: left out of the graph.
    blocked_links: Vec<(SectorId, SectorId)>,
    graph: ShortestPaths,
}

impl<W: Topology> SplitSectors<W> {
    /// Splits the big sectors of `inner` as `params` say.
    ///
    /// # Errors
    ///
    /// As [`SplitParams::validate`]; [`Error::SplitWorld`] when the world's topology does
    /// not describe one of its sectors or doors, or has more parts than ids.
    pub fn new(inner: W, params: SplitParams) -> Result<Self, Error> {
        params.validate()?;
        let bad = |what, index, reason| Error::SplitWorld {
            what,
            index,
            reason,
        };
        let mut cuts = Vec::with_capacity(inner.sector_count());
        let mut part_of = Vec::new();
        let mut names = Vec::new();
        for s in inner.sector_ids() {
            let attributes = inner
                .sector(s)
                .ok_or_else(|| bad("sector", s.index(), "has no attributes"))?;
            let cut = cut::cut(&params, attributes, inner.sector_cells(s));
            let name = inner.name(s.into()).unwrap_or("?");
            let k = cut.pieces.len();
            if k == 1 {
                names.push(name.to_owned());
            } else {
                names.extend((1..=k).map(|i| format!("{name}.{i}")));
            }
            cuts.push((cut, part_of.len()));
            part_of.extend(std::iter::repeat_n(s, k));
        }
        if u32::try_from(part_of.len()).is_err() {
            return Err(bad("sector", part_of.len(), "is past the largest part id"));
        }
        let mut split = Self {
            inner,
            params,
            cuts,
            part_of,
            names,
            door_sides: Vec::new(),
            goals: Vec::new(),
            blocked_links: Vec::new(),
            graph: ShortestPaths::new(0, Vec::new()),
        };
        for d in split.inner.door_ids() {
            let attributes = split
                .inner
                .door(d)
                .ok_or_else(|| bad("door", d.index(), "has no attributes"))?;
            let [a, b] = attributes.sectors;
            let side = |s: SectorId| {
                split
                    .part_holding(s, attributes.circle.centre)
                    .ok_or_else(|| bad("door", d.index(), "joins a sector the world does not have"))
            };
            let sides = [side(a)?, side(b)?];
            split.door_sides.push(sides);
        }
        split.goals = split
            .inner
            .goals()
            .iter()
            .filter_map(|&g| split.cuts.get(g.index()))
            .flat_map(|(cut, first)| (*first..first + cut.pieces.len()).map(part_id))
            .collect();
        split.rebuild_graph();
        Ok(split)
    }

    /// The world inside.
    #[must_use]
    pub fn inner(&self) -> &W {
        &self.inner
    }

    /// The world inside, unwrapped.
    #[must_use]
    pub fn into_inner(self) -> W {
        self.inner
    }

    /// Changes the world inside (moves furniture, say), then rebuilds the edges and
    /// shortest paths from its topology. The cut is not recomputed: an edit that changes
    /// the world's sectors or doors needs a new [`SplitSectors`].
    pub fn edit_inner<T>(&mut self, edit: impl FnOnce(&mut W) -> T) -> T {
        let out = edit(&mut self.inner);
        self.rebuild_graph();
        out
    }

    /// The parameters of the cut.
    #[must_use]
    pub fn params(&self) -> &SplitParams {
        &self.params
    }

    /// The world's sector that part `part` is part of; `None` for an unknown part.
    #[must_use]
    pub fn sector_of(&self, part: SectorId) -> Option<SectorId> {
        self.part_of.get(part.index()).copied()
    }

    /// The parts of the world's sector `sector` (one, itself, when it is not split);
    /// empty for an unknown sector.
    pub fn parts_of(&self, sector: SectorId) -> impl Iterator<Item = SectorId> + use<W> {
        let range = self
            .cuts
            .get(sector.index())
            .map_or(0..0, |(cut, first)| *first..first + cut.pieces.len());
        range.map(part_id)
    }

    /// The part of the world's sector `sector` that holds `p`: along its cut axis
    /// (clamped to its first or last part), or with cells the part whose cells hold `p`
    /// or lie nearest it.
    fn part_holding(&self, sector: SectorId, p: Point2) -> Option<SectorId> {
        let (cut, first) = self.cuts.get(sector.index())?;
        Some(part_id(first + cut.piece_holding(p)))
    }

    /// The piece of part `part`.
    fn piece(&self, part: SectorId) -> Option<&cut::Piece> {
        let sector = self.part_of.get(part.index())?;
        let (cut, first) = self.cuts.get(sector.index())?;
        cut.pieces.get(part.index() - first)
    }

    /// The edges of the parts from the world's usable edges, and the shortest paths.
    fn rebuild_graph(&mut self) {
        let parts = self.part_of.len();
        let mut lists: Vec<Vec<Neighbour>> = vec![Vec::new(); parts + self.door_sides.len()];
        let centre = |part: SectorId| self.piece(part).map(|p| p.attributes.centre);
        let scaled = |w: Real, inner: Option<Point2>, part: Option<Point2>, other: Point2| match (
            inner, part,
        ) {
            (Some(i), Some(p)) if (i - other).norm() > 1e-9 => {
                w * (p - other).norm() / (i - other).norm()
            }
            _ => w,
        };
        let blocked = &self.blocked_links;
        let join = |lists: &mut Vec<Vec<Neighbour>>, a: NodeId, b: NodeId, weight: Real| {
            if !(weight.is_finite() && weight >= 0.0) {
                return;
            }
            if let (NodeId::Sector(x), NodeId::Sector(y)) = (a, b)
                && blocked.contains(&ordered(x, y))
            {
                return;
            }
            lists[a.dense_index(parts)].push(Neighbour { node: b, weight });
            lists[b.dense_index(parts)].push(Neighbour { node: a, weight });
        };
        for s in self.inner.sector_ids() {
            let inner_centre = self.inner.sector(s).map(|a| a.centre);
            for nb in self.inner.neighbours(s.into()) {
                match nb.node {
                    NodeId::Door(d) => {
                        let (Some(door), Some(sides)) =
                            (self.inner.door(d), self.door_sides.get(d.index()))
                        else {
                            continue;
                        };
                        let side = if door.sectors[0] == s {
                            sides[0]
                        } else {
                            sides[1]
                        };
                        let w = scaled(nb.weight, inner_centre, centre(side), door.circle.centre);
                        join(&mut lists, side.into(), d.into(), w);
                    }
                    NodeId::Sector(b) if b.index() > s.index() => {
                        for (pa, pb, w) in self.sector_links(s, b, nb.weight) {
                            join(&mut lists, pa.into(), pb.into(), w);
                        }
                    }
                    NodeId::Sector(_) => {}
                }
            }
            if let Some((cut, first)) = self.cuts.get(s.index()) {
                for &(x, y) in &cut.links {
                    let (a, b) = (part_id(first + x), part_id(first + y));
                    if let (Some(pa), Some(pb)) = (self.piece(a), self.piece(b)) {
                        let c = pa.attributes.cluttering.max(0.0);
                        let w = (pa.attributes.centre - pb.attributes.centre).norm() * (1.0 + c);
                        join(&mut lists, a.into(), b.into(), w);
                    }
                }
            }
        }
        self.graph = ShortestPaths::new(parts, lists);
    }

    /// The part pairs a sector–sector edge `a`–`b` of weight `w` of the world becomes:
    /// every pair whose rectangles touch, else the pair of nearest centres, weights
    /// scaled by the distance between the parts' centres over the sectors'.
    fn sector_links(&self, a: SectorId, b: SectorId, w: Real) -> Vec<(SectorId, SectorId, Real)> {
        let (Some(ia), Some(ib)) = (self.inner.sector(a), self.inner.sector(b)) else {
            return Vec::new();
        };
        let whole = (ia.centre - ib.centre).norm();
        let scale = |pa: &SectorAttributes, pb: &SectorAttributes| {
            if whole > 1e-9 {
                w * (pa.centre - pb.centre).norm() / whole
            } else {
                w
            }
        };
        let mut pairs = Vec::new();
        let mut nearest: Option<(Real, SectorId, SectorId, Real)> = None;
        for pa in self.parts_of(a) {
            for pb in self.parts_of(b) {
                let (Some(x), Some(y)) = (self.piece(pa), self.piece(pb)) else {
                    continue;
                };
                let (x, y) = (&x.attributes, &y.attributes);
                let weight = scale(x, y);
                if touch(&x.rect, &y.rect) {
                    pairs.push((pa, pb, weight));
                }
                let d = (x.centre - y.centre).norm();
                if nearest.is_none_or(|n| d < n.0) {
                    nearest = Some((d, pa, pb, weight));
                }
            }
        }
        if pairs.is_empty() {
            pairs.extend(nearest.map(|(_, pa, pb, weight)| (pa, pb, weight)));
        }
        pairs
    }
}

/// A part id from its index (the constructor checked every index fits).
fn part_id(index: usize) -> SectorId {
    SectorId(u32::try_from(index).unwrap_or(u32::MAX))
}

/// Whether two rectangles share more than a point of their boundaries, or overlap.
fn touch(a: &Rect, b: &Rect) -> bool {
    const EPS: Real = 1e-6;
    let span = |lo1: Real, hi1: Real, lo2: Real, hi2: Real| hi1.min(hi2) - lo1.max(lo2);
    let (sx, sy) = (
        span(a.min.x, a.max.x, b.min.x, b.max.x),
        span(a.min.y, a.max.y, b.min.y, b.max.y),
    );
    (sx > EPS && sy > -EPS) || (sy > EPS && sx > -EPS)
}

impl<W: Topology> Topology for SplitSectors<W> {
    fn sector_count(&self) -> usize {
        self.part_of.len()
    }

    fn door_count(&self) -> usize {
        self.door_sides.len()
    }

    fn name(&self, node: NodeId) -> Option<&str> {
        match node {
            NodeId::Sector(s) => self.names.get(s.index()).map(String::as_str),
            NodeId::Door(d) if d.index() < self.door_sides.len() => self.inner.name(node),
            NodeId::Door(_) => None,
        }
    }

    fn sector(&self, id: SectorId) -> Option<SectorAttributes> {
        self.piece(id).map(|p| p.attributes)
    }

    fn door(&self, id: DoorId) -> Option<DoorAttributes> {
        let sides = self.door_sides.get(id.index())?;
        self.inner.door(id).map(|a| DoorAttributes {
            sectors: *sides,
            ..a
        })
    }

    fn neighbours(&self, node: NodeId) -> &[Neighbour] {
        self.graph.neighbours(node)
    }

    fn shortest_path_cost(&self, from: NodeId, to: NodeId) -> Option<Real> {
        self.graph.cost(from, to)
    }

    fn shortest_path(&self, from: NodeId, to: NodeId) -> Option<Vec<NodeId>> {
        self.graph.path(from, to)
    }

    fn sector_at(&self, p: Point2) -> Option<SectorId> {
        self.part_holding(self.inner.sector_at(p)?, p)
    }

    fn goals(&self) -> &[SectorId] {
        &self.goals
    }

    fn sector_cells(&self, id: SectorId) -> Option<CellMask> {
        let sector = *self.part_of.get(id.index())?;
        if self.cuts.get(sector.index())?.0.pieces.len() == 1 {
            return self.inner.sector_cells(sector);
        }
        self.piece(id)?.cells.clone()
    }
}

// The parts change the topology only: every geometric query is the inner world's.
sweep_core::forward_geometry!(impl[W: Geometry] SplitSectors<W> => |s| &s.inner);

impl<W: DoorObservation> DoorObservation for SplitSectors<W> {
    fn observe_door(&mut self, door: DoorId, state: DoorState) -> bool {
        if !self.inner.observe_door(door, state) {
            return false;
        }
        self.rebuild_graph();
        true
    }

    /// Keeps the observation for an edge between two parts (of one sector, or of two
    /// sectors the world joins without a door); `false` for a pair with no such edge.
    fn observe_link(&mut self, a: SectorId, b: SectorId, usable: bool) -> bool {
        let pair = ordered(a, b);
        let listed = self.blocked_links.iter().position(|&p| p == pair);
        match (usable, listed) {
            (true, Some(k)) => {
                self.blocked_links.swap_remove(k);
            }
            (true, None) => return self.edge_weight(a.into(), b.into()).is_some(),
            (false, Some(_)) => return true,
            (false, None) => {
                if self.edge_weight(a.into(), b.into()).is_none() {
                    return false;
                }
                self.blocked_links.push(pair);
            }
        }
        self.rebuild_graph();
        true
    }
}

/// A part pair with the lower id first.
fn ordered(a: SectorId, b: SectorId) -> (SectorId, SectorId) {
    if a.index() <= b.index() {
        (a, b)
    } else {
        (b, a)
    }
}

#[cfg(test)]
mod tests;
