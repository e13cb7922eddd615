//! The checks a world description must pass, each naming the offending object.

use crate::error::Error;
use crate::spec::{ShapeSpec, WorldSpec};
use crate::world::{Door, FurnitureShape, Sector, World};
use core::cmp::{Ordering, Reverse};
use std::collections::{BTreeSet, BinaryHeap, HashMap, HashSet};
use sweep_core::{DoorId, NodeId, Point2, Rect, SectorId, Topology};

/// Coordinates beyond this magnitude (in meters) are refused, so that no area or
/// distance computed from them overflows: every point lies in the square
/// [−10⁶, 10⁶]², so a size (width, height, radius) may reach 2 · 10⁶ m.
pub const MAX_COORDINATE: f64 = 1.0e6;

/// Tolerance (in meters) for "on the wall" and "shares a boundary".
pub const EPSILON: f64 = 1.0e-7;

/// The smallest size (in meters) of anything in a world: a sector's width and height, a
/// door's radius, a furniture's width, height or radius (0.1 mm, a thousand times
/// [`EPSILON`]). Smaller objects are slivers or specks that the tolerances cannot tell
/// apart from nothing, and are refused.
pub const MIN_SIZE: f64 = 1.0e-4;

/// The largest cluttering coefficient: with it and the smallest non-zero open
/// probability, every edge weight and path cost of the default rule stays finite.
pub const MAX_CLUTTERING: f64 = 1.0e6;

/// The most (piece of furniture, sector it touches) pairs a world may have: ten million,
/// far beyond any floor plan (every piece of the largest generated office touches one
/// or two sectors), and a bound on the time of checking and linting furniture.
pub const MAX_FURNITURE_TOUCHES: usize = 10_000_000;

/// The smallest non-zero open probability of a door (an open probability is 0 or in
/// [10⁻⁶, 1]): the default rule divides by it, and a smaller one would make the edge's
/// weight overflow to infinity, which means "no edge".
pub const MIN_OPEN_PROBABILITY: f64 = 1.0e-6;

/// Checks ids are non-empty and unique; maps sector and door ids to nodes.
pub(crate) fn ids(spec: &WorldSpec) -> Result<HashMap<String, NodeId>, Error> {
    if spec.sectors.is_empty() {
        return Err(Error::NoSectors);
    }
    let mut names = HashMap::with_capacity(spec.sectors.len() + spec.doors.len());
    let mut seen = HashSet::with_capacity(spec.furniture.len());
    let check = |kind, index, id: &str| {
        if id.trim().is_empty() {
            Err(Error::EmptyId { kind, index })
        } else {
            Ok(())
        }
    };
    let duplicate = |id: &str| Error::DuplicateId { id: id.to_owned() };
    // Sectors, then doors: the first bad one named.
    let sectors = spec.sectors.iter().enumerate().map(|(i, s)| {
        let node = NodeId::Sector(SectorId(i as u32));
        ("sector", i, &s.id, node)
    });
    let doors = spec.doors.iter().enumerate().map(|(i, d)| {
        let node = NodeId::Door(DoorId(i as u32));
        ("door", i, &d.id, node)
    });
    for (kind, i, id, node) in sectors.chain(doors) {
        check(kind, i, id)?;
        if names.insert(id.clone(), node).is_some() {
            return Err(duplicate(id));
        }
    }
    for (i, f) in spec.furniture.iter().enumerate() {
        check("furniture", i, &f.id)?;
        if names.contains_key(&f.id) || !seen.insert(f.id.as_str()) {
            return Err(duplicate(&f.id));
        }
    }
    Ok(names)
}

/// `Ok` when `reason` is `None`, else the [`Error::InvalidNumber`] it names.
fn invalid(
    object: &str,
    field: &'static str,
    value: f64,
    reason: Option<&'static str>,
) -> Result<(), Error> {
    match reason {
        None => Ok(()),
        Some(reason) => Err(Error::InvalidNumber {
            object: object.to_owned(),
            field,
            value,
            reason,
        }),
    }
}

fn coordinate(object: &str, field: &'static str, value: f64) -> Result<(), Error> {
    let reason = if value.is_nan() {
        Some("not a number")
    } else if value.is_infinite() {
        Some("infinite")
    } else if value.abs() > MAX_COORDINATE {
        Some("beyond the coordinate range of ±1e6 m")
    } else {
        None
    };
    invalid(object, field, value, reason)
}

/// A size: finite, at least [`MIN_SIZE`] and at most twice [`MAX_COORDINATE`] (the
/// coordinates' range; a difference of two valid coordinates always is).
fn size(object: &str, field: &'static str, value: f64) -> Result<(), Error> {
    let reason = if value.is_nan() {
        Some("not a number")
    } else if value <= 0.0 {
        Some("must be positive")
    } else if value < MIN_SIZE {
        Some("below the smallest size of 1e-4 m")
    } else if value > 2.0 * MAX_COORDINATE {
        Some("beyond the largest size of 2e6 m")
    } else {
        None
    };
    invalid(object, field, value, reason)
}

fn corners(object: &str, top_left: [f64; 2], bottom_right: [f64; 2]) -> Result<(), Error> {
    coordinate(object, "top_left x", top_left[0])?;
    coordinate(object, "top_left y", top_left[1])?;
    coordinate(object, "bottom_right x", bottom_right[0])?;
    coordinate(object, "bottom_right y", bottom_right[1])?;
    size(object, "width", bottom_right[0] - top_left[0])?;
    size(object, "height", top_left[1] - bottom_right[1])
}

fn reflectivity(object: &str, value: f64) -> Result<(), Error> {
    if (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(Error::ReflectivityOutOfRange {
            object: object.to_owned(),
            value,
        })
    }
}

/// Checks every number: finite, in range, positive sizes, probabilities and
/// reflectivities in [0, 1], non-negative cluttering, centres inside sectors.
pub(crate) fn numbers(spec: &WorldSpec) -> Result<(), Error> {
    reflectivity("walls", spec.wall_reflectivity)?;
    for s in &spec.sectors {
        corners(&s.id, s.top_left, s.bottom_right)?;
        if let Some(c) = s.centre {
            coordinate(&s.id, "centre x", c[0])?;
            coordinate(&s.id, "centre y", c[1])?;
            let inside = c[0] >= s.top_left[0]
                && c[0] <= s.bottom_right[0]
                && c[1] >= s.bottom_right[1]
                && c[1] <= s.top_left[1];
            if !inside {
                return Err(Error::CentreOutsideSector {
                    sector: s.id.clone(),
                });
            }
        }
        if !(s.cluttering >= 0.0 && s.cluttering <= MAX_CLUTTERING) {
            return Err(Error::InvalidNumber {
                object: s.id.clone(),
                field: "cluttering",
                value: s.cluttering,
                reason: "must be in [0, 1e6]",
            });
        }
    }
    for d in &spec.doors {
        coordinate(&d.id, "centre x", d.centre[0])?;
        coordinate(&d.id, "centre y", d.centre[1])?;
        size(&d.id, "radius", d.radius)?;
        open_probability(&d.id, d.open_probability)?;
    }
    for f in &spec.furniture {
        reflectivity(&f.id, f.reflectivity)?;
        match &f.shape {
            ShapeSpec::Rectangle {
                top_left,
                bottom_right,
            } => corners(&f.id, *top_left, *bottom_right)?,
            ShapeSpec::Circle { centre, radius } => {
                coordinate(&f.id, "centre x", centre[0])?;
                coordinate(&f.id, "centre y", centre[1])?;
                size(&f.id, "radius", *radius)?;
            }
            ShapeSpec::ConvexPolygon { points } => {
                for p in points {
                    coordinate(&f.id, "point x", p[0])?;
                    coordinate(&f.id, "point y", p[1])?;
                }
                let points: Vec<Point2> = points.iter().map(|p| Point2::new(p[0], p[1])).collect();
                convex(&f.id, &points)?;
            }
        }
    }
    Ok(())
}

/// Checks an open probability is 0 or in [[`MIN_OPEN_PROBABILITY`], 1].
pub(crate) fn open_probability(door: &str, value: f64) -> Result<(), Error> {
    if value == 0.0 || (MIN_OPEN_PROBABILITY..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(Error::ProbabilityOutOfRange {
            door: door.to_owned(),
            value,
        })
    }
}

/// The signed area of a polygon (positive when counter-clockwise).
pub(crate) fn polygon_signed_area(points: &[Point2]) -> f64 {
    let n = points.len();
    0.5 * (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
}

fn convex(name: &str, points: &[Point2]) -> Result<(), Error> {
    let bad = || Error::NonConvexPolygon {
        furniture: name.to_owned(),
    };
    let n = points.len();
    if n < 3 {
        return Err(bad());
    }
    let area = polygon_signed_area(points);
    if area.abs() <= EPSILON * EPSILON || !area.is_finite() {
        return Err(bad());
    }
    // A convex polygon's smallest width is at least its area over its diameter, and
    // the diameter is at most the bounding box's diagonal.
    let (lo, hi) = points
        .iter()
        .fold((points[0], points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let width = area.abs() / (hi - lo).norm();
    if width < 0.5 * MIN_SIZE {
        return Err(Error::InvalidNumber {
            object: name.to_owned(),
            field: "width",
            value: width,
            reason: "a sliver: thinner than the smallest size of 1e-4 m",
        });
    }
    let sign = area.signum();
    // Every turn goes the same way (collinear points allowed), and the boundary winds
    // once: the turning angles add up to one full turn.
    let mut total_turn = 0.0;
    for i in 0..n {
        let (a, b, c) = (points[i], points[(i + 1) % n], points[(i + 2) % n]);
        let (u, v) = (b - a, c - b);
        if u.norm() == 0.0 {
            return Err(bad());
        }
        let cross = u.x * v.y - u.y * v.x;
        if cross * sign < -1e-12 * u.norm() * v.norm() {
            return Err(bad());
        }
        total_turn += cross.atan2(u.dot(&v));
    }
    if (total_turn.abs() - std::f64::consts::TAU).abs() > 1e-6 {
        return Err(bad());
    }
    Ok(())
}

/// Checks a furniture shape built in code (run-time changes).
pub(crate) fn furniture_shape(name: &str, shape: &FurnitureShape) -> Result<(), Error> {
    let spec = match shape {
        FurnitureShape::Rectangle(r) => ShapeSpec::Rectangle {
            top_left: [r.min.x, r.max.y],
            bottom_right: [r.max.x, r.min.y],
        },
        FurnitureShape::Circle(c) => ShapeSpec::Circle {
            centre: [c.centre.x, c.centre.y],
            radius: c.radius,
        },
        FurnitureShape::ConvexPolygon(points) => ShapeSpec::ConvexPolygon {
            points: points.iter().map(|p| [p.x, p.y]).collect(),
        },
    };
    let probe = WorldSpec {
        name: String::new(),
        wall_reflectivity: 1.0,
        sectors: Vec::new(),
        doors: Vec::new(),
        links: Vec::new(),
        furniture: vec![crate::spec::FurnitureSpec {
            id: name.to_owned(),
            shape: spec,
            reflectivity: 1.0,
        }],
        goals: None,
        starts: Vec::new(),
    };
    numbers(&probe)
}

/// A key that orders reals totally (for the sweep's ordered set).
#[derive(Debug, Clone, Copy)]
struct Key(f64, usize);

impl PartialEq for Key {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Key {}

impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Key {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0).then(self.1.cmp(&other.1))
    }
}

/// Checks no two sectors overlap (sharing a boundary is fine), by sweeping along x.
///
/// Sectors are taken in order of their left side. The active ones (whose right side is
/// more than [`EPSILON`] past the current left side) overlap the new one in x, so they
/// must be disjoint in y: kept in an ordered set by their bottom, the only candidate
/// is the last one that starts below the new sector's top. Needs sizes above
/// 2 [`EPSILON`] (see [`MIN_SIZE`]).
///
/// # Complexity
///
/// O(n log n) for n sectors, however they are placed.
pub(crate) fn sectors_disjoint(sectors: &[Sector]) -> Result<(), Error> {
    let overlap = |i: usize, j: usize| {
        let (r, o) = (&sectors[i].rect, &sectors[j].rect);
        let w = r.max.x.min(o.max.x) - r.min.x.max(o.min.x);
        let h = r.max.y.min(o.max.y) - r.min.y.max(o.min.y);
        w > EPSILON && h > EPSILON
    };
    let mut order: Vec<usize> = (0..sectors.len()).collect();
    order.sort_by(|&a, &b| sectors[a].rect.min.x.total_cmp(&sectors[b].rect.min.x));
    // the active sectors by bottom, and by right side (a min-heap) to retire them
    let mut active: BTreeSet<Key> = BTreeSet::new();
    let mut ends: BinaryHeap<Reverse<Key>> = BinaryHeap::new();
    for &i in &order {
        let r = &sectors[i].rect;
        while let Some(Reverse(Key(right, j))) = ends.peek().copied() {
            if right > r.min.x + EPSILON {
                break;
            }
            ends.pop();
            active.remove(&Key(sectors[j].rect.min.y, j));
        }
        let below_top = active
            .range(..Key(r.max.y - EPSILON, 0))
            .next_back()
            .copied();
        if let Some(Key(_, j)) = below_top {
            if overlap(i, j) {
                let (a, b) = (i.min(j), i.max(j));
                return Err(Error::OverlappingSectors {
                    a: sectors[a].name.clone(),
                    b: sectors[b].name.clone(),
                });
            }
        }
        active.insert(Key(r.min.y, i));
        ends.push(Reverse(Key(r.max.x, i)));
    }
    Ok(())
}

/// Checks no two doors between the same two sectors have openings that overlap (an
/// identical door written twice, or two doors in one opening).
///
/// # Complexity
///
/// O(n log n) for n doors.
pub(crate) fn doors_apart(sectors: &[Sector], doors: &[Door]) -> Result<(), Error> {
    // (pair of sectors, position along their wall, radius, door)
    let mut along: Vec<((SectorId, SectorId), f64, f64, usize)> = doors
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let [a, b] = d.sectors;
            let vertical = shared_boundary(&sectors[a.index()].rect, &sectors[b.index()].rect)
                .is_some_and(|w| w.vertical);
            let c = d.circle.centre;
            (
                (a.min(b), a.max(b)),
                if vertical { c.y } else { c.x },
                d.circle.radius,
                k,
            )
        })
        .collect();
    along.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
    // the door reaching furthest along the wall so far, per run of one pair
    let mut reach: Option<((SectorId, SectorId), f64, usize)> = None;
    for &(pair, at, radius, k) in &along {
        if let Some((p, end, j)) = reach {
            if p == pair && at - radius < end - EPSILON {
                let (a, b) = (j.min(k), j.max(k));
                return Err(Error::OverlappingDoors {
                    a: doors[a].name.clone(),
                    b: doors[b].name.clone(),
                });
            }
        }
        match reach {
            Some((p, end, _)) if p == pair && end >= at + radius => {}
            _ => reach = Some((pair, at + radius, k)),
        }
    }
    Ok(())
}

/// Checks the goal list is not empty and names each sector at most once.
pub(crate) fn goals_distinct(sectors: &[Sector], goals: &[SectorId]) -> Result<(), Error> {
    if goals.is_empty() {
        return Err(Error::NoGoals);
    }
    let mut seen = vec![false; sectors.len()];
    for g in goals {
        if std::mem::replace(&mut seen[g.index()], true) {
            return Err(Error::DuplicateGoal {
                goal: sectors[g.index()].name.clone(),
            });
        }
    }
    Ok(())
}

/// A piece of boundary two rectangles share: on the line `x = coordinate` (vertical) or
/// `y = coordinate`, from `low` to `high` along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SharedBoundary {
    pub(crate) vertical: bool,
    pub(crate) coordinate: f64,
    pub(crate) low: f64,
    pub(crate) high: f64,
}

/// The boundary `a` and `b` share with positive length, if any.
pub(crate) fn shared_boundary(a: &Rect, b: &Rect) -> Option<SharedBoundary> {
    let overlap = |lo1: f64, hi1: f64, lo2: f64, hi2: f64| {
        let (lo, hi) = (lo1.max(lo2), hi1.min(hi2));
        (hi - lo > EPSILON).then_some((lo, hi))
    };
    for (x, other) in [(a.max.x, b.min.x), (a.min.x, b.max.x)] {
        if (x - other).abs() <= EPSILON {
            if let Some((low, high)) = overlap(a.min.y, a.max.y, b.min.y, b.max.y) {
                return Some(SharedBoundary {
                    vertical: true,
                    coordinate: x,
                    low,
                    high,
                });
            }
        }
    }
    for (y, other) in [(a.max.y, b.min.y), (a.min.y, b.max.y)] {
        if (y - other).abs() <= EPSILON {
            if let Some((low, high)) = overlap(a.min.x, a.max.x, b.min.x, b.max.x) {
                return Some(SharedBoundary {
                    vertical: false,
                    coordinate: y,
                    low,
                    high,
                });
            }
        }
    }
    None
}

/// Checks every link joins two distinct sectors that share a boundary, once.
pub(crate) fn links_adjacent(sectors: &[Sector], links: &[[SectorId; 2]]) -> Result<(), Error> {
    let mut seen = HashSet::with_capacity(links.len());
    for (index, [a, b]) in links.iter().enumerate() {
        let (sa, sb) = (&sectors[a.index()], &sectors[b.index()]);
        if a == b {
            return Err(Error::SelfEdge {
                object: format!("links[{index}]"),
                sector: sa.name.clone(),
            });
        }
        if !seen.insert((*a.min(b), *a.max(b))) {
            return Err(Error::DuplicateLink {
                index,
                a: sa.name.clone(),
                b: sb.name.clone(),
            });
        }
        if shared_boundary(&sa.rect, &sb.rect).is_none() {
            return Err(Error::LinkNotAdjacent {
                index,
                a: sa.name.clone(),
                b: sb.name.clone(),
            });
        }
    }
    Ok(())
}

/// Checks every door joins two distinct sectors and its circle is centred on their
/// shared wall with the whole opening inside the shared part.
pub(crate) fn doors_on_shared_walls(sectors: &[Sector], doors: &[Door]) -> Result<(), Error> {
    for d in doors {
        let [a, b] = d.sectors;
        let (sa, sb) = (&sectors[a.index()], &sectors[b.index()]);
        if a == b {
            return Err(Error::SelfEdge {
                object: d.name.clone(),
                sector: sa.name.clone(),
            });
        }
        let c = d.circle.centre;
        let on_wall = shared_boundary(&sa.rect, &sb.rect).is_some_and(|w| {
            let (across, along) = if w.vertical { (c.x, c.y) } else { (c.y, c.x) };
            (across - w.coordinate).abs() <= EPSILON
                && along - d.circle.radius >= w.low - EPSILON
                && along + d.circle.radius <= w.high + EPSILON
        });
        if !on_wall {
            return Err(Error::DoorNotOnSharedWall {
                door: d.name.clone(),
                a: sa.name.clone(),
                b: sb.name.clone(),
            });
        }
    }
    Ok(())
}

/// Checks every piece of furniture lies inside the union of the sectors: the parts of
/// its bounding rectangle inside the (disjoint) sectors add up to all of it.
///
/// # Errors
///
/// As well as [`Error::FurnitureOutsideSectors`], [`Error::TooLarge`] when the pieces
/// touch more than [`MAX_FURNITURE_TOUCHES`] sectors in all (each piece costs the
/// sectors it touches: without a bound, many pieces across many sectors would take
/// quadratic time).
pub(crate) fn furniture_inside(world: &World) -> Result<(), Error> {
    let mut touches = 0usize;
    for f in world.furniture() {
        let r = f.shape.bounding_rect();
        let mut covered = 0.0;
        for s in world.geometric_layer().sectors_touching(&r) {
            touches += 1;
            if touches > MAX_FURNITURE_TOUCHES {
                return Err(Error::TooLarge {
                    what: "sectors touched by furniture, counted per piece",
                    requested: touches,
                    limit: MAX_FURNITURE_TOUCHES,
                });
            }
            covered += world.sectors()[s.index()].rect.overlap_area(&r);
        }
        if covered < r.area() * (1.0 - 1e-9) {
            return Err(Error::FurnitureOutsideSectors {
                furniture: f.name.clone(),
            });
        }
    }
    Ok(())
}

/// Checks every goal is reachable over usable edges from a start sector (or from the
/// first goal when no starts are given).
pub(crate) fn goals_reachable(world: &World) -> Result<(), Error> {
    let sources: Vec<SectorId> = if world.starts().is_empty() {
        world.goals().iter().take(1).copied().collect()
    } else {
        world.starts().to_vec()
    };
    let n = world.sector_count();
    let mut reached = vec![false; world.node_count()];
    let mut stack: Vec<NodeId> = sources.into_iter().map(NodeId::Sector).collect();
    for s in &stack {
        reached[s.dense_index(n)] = true;
    }
    while let Some(u) = stack.pop() {
        for nb in world.neighbours(u) {
            let i = nb.node.dense_index(n);
            if !reached[i] {
                reached[i] = true;
                stack.push(nb.node);
            }
        }
    }
    match world.goals().iter().find(|g| !reached[g.index()]) {
        Some(g) => Err(Error::UnreachableGoal {
            goal: world.sectors()[g.index()].name.clone(),
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sector(i: usize, x: f64, y: f64, w: f64, h: f64) -> Sector {
        let rect = Rect::new(Point2::new(x, y), Point2::new(x + w, y + h)).unwrap();
        Sector {
            name: format!("S{i}"),
            rect,
            centre: rect.centre(),
            cluttering: 0.0,
        }
    }

    /// Whether any two sectors overlap, pair by pair.
    fn brute_force(sectors: &[Sector]) -> bool {
        (0..sectors.len()).any(|i| {
            (0..i).any(|j| {
                let (r, o) = (&sectors[i].rect, &sectors[j].rect);
                let w = r.max.x.min(o.max.x) - r.min.x.max(o.min.x);
                let h = r.max.y.min(o.max.y) - r.min.y.max(o.min.y);
                w > EPSILON && h > EPSILON
            })
        })
    }

    proptest! {
        #![proptest_config(proptest::test_runner::Config {
            rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_2026),
            ..proptest::test_runner::Config::default()
        })]

        /// The sweep finds an overlap exactly when one pair overlaps, on rectangles
        /// snapped to a coarse grid (so shared sides, shared x coordinates and touching
        /// corners are common) with a few nudged by less than the tolerance.
        #[test]
        fn the_sweep_agrees_with_brute_force(
            boxes in proptest::collection::vec((0..12u8, 0..12u8, 1..5u8, 1..5u8, 0..4u8), 1..24)
        ) {
            let sectors: Vec<Sector> = boxes
                .iter()
                .enumerate()
                .map(|(i, &(x, y, w, h, nudge))| {
                    let d = f64::from(nudge) * 0.3 * EPSILON;
                    sector(i, f64::from(x) + d, f64::from(y) - d, f64::from(w), f64::from(h))
                })
                .collect();
            prop_assert_eq!(sectors_disjoint(&sectors).is_err(), brute_force(&sectors));
        }
    }

    #[test]
    fn the_reported_pair_overlaps() {
        let sectors = [
            sector(0, 0.0, 0.0, 1.0, 10.0),
            sector(1, 0.0, 10.0, 1.0, 1.0),
            sector(2, 0.5, 3.0, 2.0, 1.0),
        ];
        assert_eq!(
            sectors_disjoint(&sectors),
            Err(Error::OverlappingSectors {
                a: "S0".into(),
                b: "S2".into()
            })
        );
    }
}
