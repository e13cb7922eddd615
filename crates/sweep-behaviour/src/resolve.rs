//! From operator to goal: where, on the map, an operator sends the robot.

use crate::error::Error;
use sweep_core::{
    DoorAttributes, DoorId, Goal, NodeId, Operator, Point2, Pose, Real, Rect, SectorId, Topology,
    Vector2,
};

/// Two coordinates this close (in meters) are on one wall.
const SAME_LINE: Real = 1e-6;

/// Resolves `operator` into the [`Goal`] the behaviours steer toward, from the map (only
/// through [`Topology`]: sector rectangles and centres, door circles and their sectors),
/// the robot's pose estimate `pose` and its body `radius` (in meters).
///
/// - `FindDoor(D)`: reach the point on D's axis (the normal of the wall D sits on) on the
///   robot's side, `a = max(r_D / 2, 1.25 radius)` (at most `0.9 r_D`) from D's centre,
///   within `r_D − a` (at least a quarter radius): the robot is then inside D's circle.
///   In a sector the world gives cells of ([`Topology::sector_cells`]), the way there is
///   the corners of the shortest path through them ([`sweep_core::CellMask::path`],
///   1.5 radii from the edge where it can): a bent corridor is followed, not cut.
/// - `TraverseDoor(D, S)`: pass D from the same approach point to the far point
///   `min(r_D + 2 radius, depth of S − 1.5 radius)` beyond D's centre inside S, within one
///   radius.
/// - `GoTo(S1, S2)`: a waypoint at the middle of the edge S1 and S2 share (when their
///   rectangles touch), then S2's centre; when the world gives both sectors' cells on
///   one grid (parts of a segmented room), the corners of the shortest way through
///   them instead (as for `FindDoor`), then S2's centre; end anywhere in the square
///   around S2's centre of half-side `max(min(width, height) / 4, 2 radius)`, clipped
///   to S2.
/// - `Wait()`: stop. `Clean(S)`: cover S's rectangle (and only S's own cells when the
///   world gives them, [`Topology::sector_cells`]).
///
/// A door's axis is the normal of the wall its sectors' rectangles share; when they share
/// none (the rooms of a segmented map, whose bounding boxes overlap), it is the axis
/// direction along which the door leads from one sector's cells into the other's, and
/// without cells the dominant axis of the way between the sectors' centres.
///
/// # Errors
///
/// [`Error::NoSuchObject`] for an object the map does not have, [`Error::Unresolvable`]
/// when the door does not join the sector (TraverseDoor) or the robot's sector (`FindDoor`
/// from a sector of neither side is resolved from the nearer side), [`Error::Goal`] for a
/// non-finite pose or radius.
///
/// # Examples
///
/// ```
/// use sweep_behaviour::resolve_goal;
/// use sweep_core::{Circle, DoorAttributes, DoorId, DoorState, Goal, NodeId, Neighbour, Operator};
/// use sweep_core::{Point2, Pose, Real, Rect, SectorAttributes, SectorId, Topology};
///
/// /// A room above a corridor, joined by one door at (1, 2) on the wall y = 2.
/// struct Two;
/// impl Topology for Two {
///     fn sector_count(&self) -> usize { 2 }
///     fn door_count(&self) -> usize { 1 }
///     fn name(&self, _: NodeId) -> Option<&str> { None }
///     fn sector(&self, id: SectorId) -> Option<SectorAttributes> {
///         let (lo, hi) = if id.0 == 0 { (0.0, 2.0) } else { (2.0, 6.0) };
///         let rect = Rect::new(Point2::new(0.0, lo), Point2::new(4.0, hi)).ok()?;
///         (id.0 < 2).then(|| SectorAttributes { rect, centre: rect.centre(), cluttering: 0.0 })
///     }
///     fn door(&self, id: DoorId) -> Option<DoorAttributes> {
///         (id.0 == 0).then(|| DoorAttributes {
///             circle: Circle { centre: Point2::new(1.0, 2.0), radius: 0.45 },
///             open_probability: 1.0, state: DoorState::Unknown, sectors: [SectorId(0), SectorId(1)],
///         })
///     }
///     fn neighbours(&self, _: NodeId) -> &[Neighbour] { &[] }
///     fn shortest_path_cost(&self, _: NodeId, _: NodeId) -> Option<Real> { None }
///     fn shortest_path(&self, _: NodeId, _: NodeId) -> Option<Vec<NodeId>> { None }
/// }
///
/// let pose = Pose::new(1.0, 1.0, 0.0); // in the corridor, below the door
/// let goal = resolve_goal(&Two, Operator::TraverseDoor(DoorId(0), SectorId(1)), &pose, 0.17).unwrap();
/// let Goal::PassDoor { from, to, .. } = goal else { unreachable!() };
/// assert!(from.y < 2.0 && to.y > 2.0 + 0.45); // from the corridor side to beyond the circle
/// ```
pub fn resolve_goal<T: Topology + ?Sized>(
    topology: &T,
    operator: Operator,
    pose: &Pose,
    radius: Real,
) -> Result<Goal, Error> {
    sweep_core::error::require_finite("pose x", pose.x)?;
    sweep_core::error::require_finite("pose y", pose.y)?;
    sweep_core::error::require_positive("robot radius", radius)?;
    let here = pose.position();
    let sector = |s: SectorId| {
        topology.sector(s).ok_or(Error::NoSuchObject {
            operator,
            node: NodeId::Sector(s),
        })
    };
    let door = |d: DoorId| {
        topology.door(d).ok_or(Error::NoSuchObject {
            operator,
            node: NodeId::Door(d),
        })
    };
    let goal = match operator {
        Operator::Wait => Goal::Stop,
        Operator::Clean(s) => Goal::Cover {
            region: sector(s)?.rect,
            cells: topology.sector_cells(s).map(std::sync::Arc::new),
        },
        Operator::FindDoor(d) => {
            let attrs = door(d)?;
            let [a, b] = attrs.sectors;
            let (ra, rb) = (sector(a)?.rect, sector(b)?.rect);
            // The robot's side: the sector the world says holds it (rectangles of a
            // segmented map overlap), the one whose rectangle holds it, else the nearer.
            let holding = topology
                .sector_at(here)
                .filter(|s| attrs.sectors.contains(s));
            let near = if let Some(s) = holding {
                s
            } else if ra.contains(&here) {
                a
            } else if rb.contains(&here) {
                b
            } else if distance_to_rect(&ra, here) <= distance_to_rect(&rb, here) {
                a
            } else {
                b
            };
            let far = attrs.other_side(near).unwrap_or(b);
            let n = door_axis(topology, &attrs, far, operator)?;
            let approach = approach_depth(attrs.circle.radius, radius);
            let target = attrs.circle.centre - n * approach;
            // Through a room of any shape (a bent corridor), the way through its cells;
            // a rectangle's straight line otherwise.
            let waypoints = topology
                .sector_cells(near)
                .and_then(|cells| cells.path_for(here, target, radius, 1.5 * radius))
                .map_or_else(
                    || vec![target],
                    |mut way| {
                        if let Some(last) = way.last_mut() {
                            *last = target;
                        }
                        way
                    },
                );
            Goal::Reach {
                waypoints,
                tolerance: (attrs.circle.radius - approach).max(0.25 * radius),
            }
        }
        Operator::TraverseDoor(d, s) => {
            let attrs = door(d)?;
            if !attrs.sectors.contains(&s) {
                return Err(Error::Unresolvable {
                    operator,
                    reason: "the door does not open into that sector",
                });
            }
            let target = sector(s)?.rect;
            let n = door_axis(topology, &attrs, s, operator)?;
            let c = attrs.circle.centre;
            let depth = depth_along(&target, c, n);
            let far = (attrs.circle.radius + 2.0 * radius).min(depth - 1.5 * radius);
            if far <= 0.0 {
                return Err(Error::Unresolvable {
                    operator,
                    reason: "the sector is too shallow for the robot beyond the door",
                });
            }
            Goal::PassDoor {
                door: attrs.circle,
                from: c - n * approach_depth(attrs.circle.radius, radius),
                to: c + n * far,
                tolerance: radius,
            }
        }
        Operator::GoTo(s1, s2) => {
            let (a, b) = (sector(s1)?, sector(s2)?);
            // In a sector of cells, the place nearest its centre where the body fits
            // (the centre of an L-shaped part can be in its wall); its centre otherwise.
            let into = topology.sector_cells(s2);
            let target = into
                .as_ref()
                .and_then(|cells| {
                    cells
                        .clear_point_near(b.centre, 1.5 * radius)
                        .or_else(|| cells.nearest_inside(b.centre))
                })
                .unwrap_or(b.centre);
            let waypoints = into
                .and_then(|into| goto_through_cells(topology, s1, &into, here, target, radius))
                .unwrap_or_else(|| {
                    let mut way = Vec::with_capacity(2);
                    way.extend(shared_edge_middle(&a.rect, &b.rect));
                    way.push(target);
                    way
                });
            let r = b.rect;
            let half = (r.width().min(r.height()) / 4.0).max(2.0 * radius);
            let lo = Point2::new(
                (target.x - half).max(r.min.x),
                (target.y - half).max(r.min.y),
            );
            let hi = Point2::new(
                (target.x + half).min(r.max.x),
                (target.y + half).min(r.max.y),
            );
            Goal::ReachRegion {
                region: Rect::new(lo, hi)?,
                waypoints,
            }
        }
    };
    goal.validate()?;
    Ok(goal)
}

/// For a sector the world gives cells of and the cells `into` of the sector beyond, on
/// one grid (two parts of a segmented room): the way from `here` to `target` through the
/// cells of both, 1.5 radii from their edge where it can, ending at `target`; `None`
/// otherwise.
fn goto_through_cells<T: Topology + ?Sized>(
    topology: &T,
    from: SectorId,
    into: &sweep_core::CellMask,
    here: Point2,
    target: Point2,
    radius: Real,
) -> Option<Vec<Point2>> {
    let both = topology.sector_cells(from)?.union(into)?;
    let mut way = both.path_for(here, target, radius, 1.5 * radius)?;
    if let Some(last) = way.last_mut() {
        *last = target;
    }
    Some(way)
}

/// How far from the door's centre, on the near side, the approach point lies.
fn approach_depth(door_radius: Real, radius: Real) -> Real {
    (0.5 * door_radius)
        .max(1.25 * radius)
        .min(0.9 * door_radius)
}

/// The unit normal of the wall the door sits on, pointing into sector `into`.
fn door_axis<T: Topology + ?Sized>(
    topology: &T,
    door: &DoorAttributes,
    into: SectorId,
    operator: Operator,
) -> Result<Vector2, Error> {
    let from = door.other_side(into).ok_or(Error::Unresolvable {
        operator,
        reason: "the door does not join that sector",
    })?;
    let (Some(a), Some(b)) = (topology.sector(from), topology.sector(into)) else {
        return Err(Error::Unresolvable {
            operator,
            reason: "a sector of the door is missing",
        });
    };
    let (ra, rb) = (a.rect, b.rect);
    let n = if (ra.max.x - rb.min.x).abs() < SAME_LINE {
        Vector2::x()
    } else if (rb.max.x - ra.min.x).abs() < SAME_LINE {
        -Vector2::x()
    } else if (ra.max.y - rb.min.y).abs() < SAME_LINE {
        Vector2::y()
    } else if (rb.max.y - ra.min.y).abs() < SAME_LINE {
        -Vector2::y()
    } else if let Some(n) = axis_from_cells(topology, door, from, into) {
        // Not on a shared wall (rooms of any shape): the axis that leads from the door
        // through its own room's cells on one side and the target's on the other.
        n
    } else {
        // Not on a shared wall: the dominant axis of the way between the centres.
        let d = b.centre - a.centre;
        if d.x.abs() >= d.y.abs() {
            Vector2::x() * d.x.signum()
        } else {
            Vector2::y() * d.y.signum()
        }
    };
    if n.norm() > 0.0 {
        Ok(n)
    } else {
        Err(Error::Unresolvable {
            operator,
            reason: "the door's sectors share a centre",
        })
    }
}

/// For sectors the world gives cells of ([`Topology::sector_cells`]): of the four axis
/// directions, the one along which points beyond the door's centre (out to its radius
/// plus a meter) lie most in `into`'s cells and, the other way, in `from`'s; `None` when
/// the world gives no cells or no direction has a point in both.
fn axis_from_cells<T: Topology + ?Sized>(
    topology: &T,
    door: &DoorAttributes,
    from: SectorId,
    into: SectorId,
) -> Option<Vector2> {
    const SAMPLES: u32 = 20;
    let (cells_from, cells_into) = (topology.sector_cells(from)?, topology.sector_cells(into)?);
    let c = door.circle.centre;
    let reach = door.circle.radius + 1.0;
    let score = |n: Vector2| {
        (1..=SAMPLES)
            .map(|k| Real::from(k) / Real::from(SAMPLES) * reach)
            .map(|t| {
                u32::from(cells_into.contains(c + n * t))
                    + u32::from(cells_from.contains(c - n * t))
            })
            .sum::<u32>()
    };
    let axes = [Vector2::x(), -Vector2::x(), Vector2::y(), -Vector2::y()];
    let (best, hits) = axes
        .into_iter()
        .map(|n| (n, score(n)))
        .max_by_key(|&(_, hits)| hits)?;
    (hits > 0).then_some(best)
}

/// How far a ray from `origin` along the axis-parallel unit `n` runs inside `rect`.
fn depth_along(rect: &Rect, origin: Point2, n: Vector2) -> Real {
    if n.x > 0.5 {
        rect.max.x - origin.x
    } else if n.x < -0.5 {
        origin.x - rect.min.x
    } else if n.y > 0.5 {
        rect.max.y - origin.y
    } else {
        origin.y - rect.min.y
    }
}

/// The middle of the edge two touching rectangles share, if they do.
fn shared_edge_middle(a: &Rect, b: &Rect) -> Option<Point2> {
    let overlap = |lo1: Real, hi1: Real, lo2: Real, hi2: Real| {
        let (lo, hi) = (lo1.max(lo2), hi1.min(hi2));
        (hi > lo).then_some(0.5 * (lo + hi))
    };
    if (a.max.x - b.min.x).abs() < SAME_LINE || (b.max.x - a.min.x).abs() < SAME_LINE {
        let x = if (a.max.x - b.min.x).abs() < SAME_LINE {
            a.max.x
        } else {
            a.min.x
        };
        return overlap(a.min.y, a.max.y, b.min.y, b.max.y).map(|y| Point2::new(x, y));
    }
    if (a.max.y - b.min.y).abs() < SAME_LINE || (b.max.y - a.min.y).abs() < SAME_LINE {
        let y = if (a.max.y - b.min.y).abs() < SAME_LINE {
            a.max.y
        } else {
            a.min.y
        };
        return overlap(a.min.x, a.max.x, b.min.x, b.max.x).map(|x| Point2::new(x, y));
    }
    None
}

fn distance_to_rect(r: &Rect, p: Point2) -> Real {
    let dx = (r.min.x - p.x).max(0.0).max(p.x - r.max.x);
    let dy = (r.min.y - p.y).max(0.0).max(p.y - r.max.y);
    dx.hypot(dy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_edges() {
        let a = Rect::new(Point2::new(0.0, 0.0), Point2::new(2.0, 2.0)).unwrap();
        let b = Rect::new(Point2::new(2.0, 1.0), Point2::new(4.0, 5.0)).unwrap();
        assert_eq!(shared_edge_middle(&a, &b), Some(Point2::new(2.0, 1.5)));
        assert_eq!(shared_edge_middle(&b, &a), Some(Point2::new(2.0, 1.5)));
        let c = Rect::new(Point2::new(5.0, 0.0), Point2::new(6.0, 1.0)).unwrap();
        assert_eq!(shared_edge_middle(&a, &c), None);
        assert_eq!(depth_along(&b, Point2::new(2.0, 3.0), Vector2::x()), 2.0);
    }

    /// A room (x 0-2, y 2-4) above a long corridor (x 0-10, y 0-2), their rectangles
    /// overlapping by a cell as a segmented map's bounding boxes do, joined by a door at
    /// (1, 2); the corridor's centre lies far to the right, so the way between the
    /// centres points along x. `l_shaped`: the corridor keeps only its bottom 0.6 m and
    /// its right 2 m, so its centre (5, 1.025) is wall.
    struct RoomOverCorridor {
        l_shaped: bool,
    }

    impl RoomOverCorridor {
        const CELL: Real = 0.05;
        const PLAIN: Self = Self { l_shaped: false };
        fn rect(id: SectorId) -> Rect {
            if id.0 == 0 {
                Rect::new(Point2::new(0.0, 1.95), Point2::new(2.0, 4.0)).unwrap()
            } else {
                Rect::new(Point2::new(0.0, 0.0), Point2::new(10.0, 2.05)).unwrap()
            }
        }
    }

    impl Topology for RoomOverCorridor {
        fn sector_count(&self) -> usize {
            2
        }
        fn door_count(&self) -> usize {
            1
        }
        fn name(&self, _: NodeId) -> Option<&str> {
            None
        }
        fn sector(&self, id: SectorId) -> Option<sweep_core::SectorAttributes> {
            (id.0 < 2).then(|| sweep_core::SectorAttributes {
                rect: Self::rect(id),
                centre: Self::rect(id).centre(),
                cluttering: 0.0,
            })
        }
        fn door(&self, id: DoorId) -> Option<DoorAttributes> {
            (id.0 == 0).then(|| DoorAttributes {
                circle: sweep_core::Circle {
                    centre: Point2::new(1.0, 2.0),
                    radius: 0.45,
                },
                open_probability: 1.0,
                state: sweep_core::DoorState::Unknown,
                sectors: [SectorId(0), SectorId(1)],
            })
        }
        fn sector_cells(&self, id: SectorId) -> Option<sweep_core::CellMask> {
            let r = Self::rect(id);
            let nx = (r.width() / Self::CELL).round() as usize;
            let ny = (r.height() / Self::CELL).round() as usize;
            let inside = (0..ny)
                .flat_map(|j| (0..nx).map(move |i| (i, j)))
                .map(|(i, j)| {
                    let y = r.min.y + (j as Real + 0.5) * Self::CELL;
                    let x = r.min.x + (i as Real + 0.5) * Self::CELL;
                    let cut = self.l_shaped && id.0 == 1 && y > 0.6 && x < 8.0;
                    (x < 10.0) && !cut && if id.0 == 0 { y > 2.0 } else { y < 2.0 }
                })
                .collect();
            sweep_core::CellMask::new(r.min, Self::CELL, nx, ny, inside).ok()
        }
        fn neighbours(&self, _: NodeId) -> &[sweep_core::Neighbour] {
            &[]
        }
        fn shortest_path_cost(&self, _: NodeId, _: NodeId) -> Option<Real> {
            None
        }
        fn shortest_path(&self, _: NodeId, _: NodeId) -> Option<Vec<NodeId>> {
            None
        }
    }

    #[test]
    fn a_door_between_rooms_of_any_shape_is_crossed_along_its_cells() {
        let world = RoomOverCorridor::PLAIN;
        let in_room = Pose::new(1.0, 3.0, 0.0);
        let down = Operator::TraverseDoor(DoorId(0), SectorId(1));
        let Goal::PassDoor { from, to, .. } = resolve_goal(&world, down, &in_room, 0.17).unwrap()
        else {
            panic!("not a door pass");
        };
        // straight down through the door, not sideways along the wall
        assert!(
            (from.x - 1.0).abs() < 1e-9 && (to.x - 1.0).abs() < 1e-9,
            "{from} {to}"
        );
        assert!(from.y > 2.0 && to.y < 2.0, "{from} {to}");
        let in_corridor = Pose::new(1.0, 1.0, 0.0);
        let up = Operator::TraverseDoor(DoorId(0), SectorId(0));
        let Goal::PassDoor { from, to, .. } = resolve_goal(&world, up, &in_corridor, 0.17).unwrap()
        else {
            panic!("not a door pass");
        };
        assert!(from.y < 2.0 && to.y > 2.0, "{from} {to}");
    }

    #[test]
    fn a_goto_between_sectors_of_cells_follows_their_cells() {
        let world = RoomOverCorridor::PLAIN;
        // from the corridor's far right to the room: the straight line to the room's
        // centre would cross the wall above the corridor
        let far_right = Pose::new(9.0, 1.0, 0.0);
        let goal = resolve_goal(
            &world,
            Operator::GoTo(SectorId(1), SectorId(0)),
            &far_right,
            0.17,
        )
        .unwrap();
        let Goal::ReachRegion { waypoints, .. } = goal else {
            panic!("not a region to reach");
        };
        let both = world
            .sector_cells(SectorId(0))
            .unwrap()
            .union(&world.sector_cells(SectorId(1)).unwrap())
            .unwrap();
        assert_eq!(
            waypoints.last(),
            Some(&RoomOverCorridor::rect(SectorId(0)).centre())
        );
        let mut from = far_right.position();
        for &to in &waypoints {
            for k in 0..=50 {
                let p = from + (to - from) * (Real::from(k) / 50.0);
                assert!(
                    both.contains(p),
                    "{p} off the cells on the way {waypoints:?}"
                );
            }
            from = to;
        }
    }

    #[test]
    fn a_goto_into_a_part_whose_centre_is_wall_aims_where_the_body_fits() {
        let world = RoomOverCorridor { l_shaped: true };
        let cells = world.sector_cells(SectorId(1)).unwrap();
        let centre = world.sector(SectorId(1)).unwrap().centre;
        assert!(!cells.contains(centre), "the test's centre should be wall");
        let goal = resolve_goal(
            &world,
            Operator::GoTo(SectorId(0), SectorId(1)),
            &Pose::new(1.0, 3.0, 0.0),
            0.17,
        )
        .unwrap();
        let Goal::ReachRegion { region, waypoints } = goal else {
            panic!("not a region to reach");
        };
        let last = *waypoints.last().unwrap();
        assert!(
            cells.contains(last),
            "{last} is not in the corridor's cells"
        );
        assert!(region.contains(&last), "{last} is not in {region:?}");
    }
}
