//! Warnings about valid worlds that are probably not what their author meant: furniture
//! that blocks a door or fills a goal sector, goals that only blocked doors lead to.
//!
//! A world with warnings is still a world (furniture may move at run time, and the
//! planner does not know it), so these are not errors; `world_check` prints them.

use crate::world::World;
use core::fmt;
use sweep_core::{DoorId, NodeId, Point2, Rect, SectorId, Topology};

/// Samples along a door's opening tested for furniture.
const OPENING_SAMPLES: usize = 17;

/// Samples along each side of a goal sector tested for furniture.
const SECTOR_SAMPLES: usize = 16;

/// A goal sector whose free part (as sampled) is below this fraction is "filled".
pub const FILLED_FREE_FRACTION: f64 = 0.05;

/// Something about a valid world that is probably a mistake.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Warning {
    /// Furniture covers the whole opening of a door (at the wall or just inside
    /// either sector): no robot gets through while it stands there.
    DoorBlocked {
        /// The door.
        door: String,
        /// The pieces of furniture that cover it.
        furniture: Vec<String>,
    },
    /// A goal sector that no path reaches once the blocked doors are taken away (its
    /// only doors are blocked).
    GoalCutOff {
        /// The goal.
        goal: String,
    },
    /// Furniture covers (nearly) all of a goal sector: less than
    /// [`FILLED_FREE_FRACTION`] of it is free.
    GoalFilled {
        /// The goal.
        goal: String,
        /// The free fraction of the sector, as sampled on a 16 × 16 grid.
        free_fraction: f64,
    },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::DoorBlocked { door, furniture } => {
                write!(f, "door {door:?} is blocked by furniture {furniture:?}")
            }
            Self::GoalCutOff { goal } => write!(
                f,
                "goal sector {goal:?} cannot be reached while furniture blocks its doors"
            ),
            Self::GoalFilled {
                goal,
                free_fraction,
            } => write!(
                f,
                "goal sector {goal:?} is filled by furniture ({:.0} % free)",
                free_fraction * 100.0
            ),
        }
    }
}

/// The furniture indices whose bounding rectangle meets each sector.
fn furniture_by_sector(world: &World) -> Vec<Vec<usize>> {
    let mut by_sector = vec![Vec::new(); world.sector_count()];
    for (k, f) in world.furniture().iter().enumerate() {
        for s in world
            .geometric_layer()
            .sectors_touching(&f.shape.bounding_rect())
        {
            by_sector[s.index()].push(k);
        }
    }
    by_sector
}

/// The furniture (among `candidates`) containing `p`, if any.
fn covering(world: &World, candidates: &[usize], p: Point2) -> Option<usize> {
    candidates
        .iter()
        .copied()
        .find(|&k| world.furniture()[k].shape.contains(p))
}

/// The pieces of furniture that together cover the whole opening of `door`, or `None`
/// when some sample of the opening is free.
fn door_blockers(world: &World, door: DoorId, by_sector: &[Vec<usize>]) -> Option<Vec<usize>> {
    let d = &world.doors()[door.index()];
    let [a, b] = d.sectors;
    let (ra, rb) = (
        &world.sectors()[a.index()].rect,
        &world.sectors()[b.index()].rect,
    );
    let mut candidates: Vec<usize> = by_sector[a.index()]
        .iter()
        .chain(&by_sector[b.index()])
        .copied()
        .collect();
    candidates.sort_unstable();
    candidates.dedup();
    if candidates.is_empty() {
        return None;
    }
    // The wall runs along y when the sectors sit side by side in x.
    let vertical = ra.max.x <= rb.min.x + crate::validate::EPSILON
        || rb.max.x <= ra.min.x + crate::validate::EPSILON;
    let (along, across) = if vertical {
        (nalgebra::Vector2::y(), nalgebra::Vector2::x())
    } else {
        (nalgebra::Vector2::x(), nalgebra::Vector2::y())
    };
    let (c, r) = (d.circle.centre, d.circle.radius);
    let mut blockers = Vec::new();
    for i in 0..OPENING_SAMPLES {
        let t = (i as f64 + 0.5) / OPENING_SAMPLES as f64 * 2.0 - 1.0;
        let on_wall = c + along * (t * r);
        let probes = [
            on_wall,
            on_wall + across * (0.5 * r),
            on_wall - across * (0.5 * r),
        ];
        let k = probes
            .iter()
            .find_map(|&p| covering(world, &candidates, p))?;
        blockers.push(k);
    }
    blockers.sort_unstable();
    blockers.dedup();
    Some(blockers)
}

/// The free fraction of `rect` as sampled on a grid, against `candidates`.
fn free_fraction(world: &World, rect: &Rect, candidates: &[usize]) -> f64 {
    let n = SECTOR_SAMPLES;
    let mut free = 0usize;
    for i in 0..n {
        for j in 0..n {
            let p = Point2::new(
                rect.min.x + (i as f64 + 0.5) / n as f64 * rect.width(),
                rect.min.y + (j as f64 + 0.5) / n as f64 * rect.height(),
            );
            if covering(world, candidates, p).is_none() {
                free += 1;
            }
        }
    }
    free as f64 / (n * n) as f64
}

/// The sectors reached from the starts (or the first goal) without the blocked doors.
fn reached_without(world: &World, blocked: &[bool]) -> Vec<bool> {
    let n = world.sector_count();
    let mut reached = vec![false; world.node_count()];
    let sources: Vec<SectorId> = if world.starts().is_empty() {
        world.goals().iter().take(1).copied().collect()
    } else {
        world.starts().to_vec()
    };
    let mut stack: Vec<NodeId> = sources.into_iter().map(NodeId::Sector).collect();
    for s in &stack {
        reached[s.dense_index(n)] = true;
    }
    while let Some(u) = stack.pop() {
        for nb in world.neighbours(u) {
            if nb.node.door().is_some_and(|d| blocked[d.index()]) {
                continue;
            }
            let i = nb.node.dense_index(n);
            if !reached[i] {
                reached[i] = true;
                stack.push(nb.node);
            }
        }
    }
    reached
}

impl World {
    /// Warnings about this (valid) world: doors that furniture blocks, goal sectors
    /// only blocked doors lead to, goal sectors furniture fills. Empty for a clean
    /// world.
    ///
    /// The tests sample: 17 points across each door's opening (on the wall and half a
    /// radius into each sector), 16 × 16 points over each goal sector.
    ///
    /// # Complexity
    ///
    /// O((D + G) · F) point tests for D doors, G goals and F pieces of furniture in the
    /// sectors concerned.
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_world::World;
    /// assert!(World::paper_office().lint().is_empty());
    /// ```
    #[must_use]
    pub fn lint(&self) -> Vec<Warning> {
        let by_sector = furniture_by_sector(self);
        let mut warnings = Vec::new();
        let mut blocked = vec![false; self.door_count()];
        for (i, d) in self.doors().iter().enumerate() {
            if let Some(pieces) = door_blockers(self, DoorId(i as u32), &by_sector) {
                blocked[i] = true;
                warnings.push(Warning::DoorBlocked {
                    door: d.name.clone(),
                    furniture: pieces
                        .iter()
                        .map(|&k| self.furniture()[k].name.clone())
                        .collect(),
                });
            }
        }
        let reached = if blocked.contains(&true) {
            Some(reached_without(self, &blocked))
        } else {
            None
        };
        for g in self.goals() {
            let s = &self.sectors()[g.index()];
            if reached.as_ref().is_some_and(|r| !r[g.index()]) {
                warnings.push(Warning::GoalCutOff {
                    goal: s.name.clone(),
                });
            }
            let candidates = &by_sector[g.index()];
            if !candidates.is_empty() {
                let free = free_fraction(self, &s.rect, candidates);
                if free < FILLED_FREE_FRACTION {
                    warnings.push(Warning::GoalFilled {
                        goal: s.name.clone(),
                        free_fraction: free,
                    });
                }
            }
        }
        warnings
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::{FurnitureSpec, ShapeSpec};

    /// A room and a closet joined by one door at (4, 2), with `furniture`.
    fn world(furniture: Vec<([f64; 2], [f64; 2])>) -> World {
        let text = r#"{"sectors": [
            {"id": "room", "top_left": [0, 4], "bottom_right": [4, 0]},
            {"id": "closet", "top_left": [4, 4], "bottom_right": [6, 0]}],
          "doors": [{"id": "D", "sectors": ["room", "closet"], "centre": [4, 2],
                     "radius": 0.4, "open_probability": 1}],
          "starts": ["room"]}"#;
        let mut spec: crate::WorldSpec = serde_json::from_str(text).unwrap();
        spec.furniture = furniture
            .into_iter()
            .enumerate()
            .map(|(i, (top_left, bottom_right))| FurnitureSpec {
                id: format!("f{i}"),
                shape: ShapeSpec::Rectangle {
                    top_left,
                    bottom_right,
                },
                reflectivity: 0.5,
            })
            .collect();
        World::from_spec(&spec).unwrap()
    }

    #[test]
    fn a_clean_world_has_no_warnings() {
        assert!(world(vec![([1.0, 3.0], [2.0, 2.0])]).lint().is_empty());
        // a cabinet beside the door, not in front of it
        assert!(world(vec![([3.5, 4.0], [4.0, 2.5])]).lint().is_empty());
    }

    #[test]
    fn a_wardrobe_in_front_of_the_only_door_cuts_the_closet_off() {
        let w = world(vec![([3.5, 3.0], [4.0, 1.0])]);
        assert_eq!(
            w.lint(),
            vec![
                Warning::DoorBlocked {
                    door: "D".into(),
                    furniture: vec!["f0".into()]
                },
                Warning::GoalCutOff {
                    goal: "closet".into()
                }
            ]
        );
        // two half-width pieces, one on each side of the wall
        let w = world(vec![([3.7, 2.0], [4.0, 1.0]), ([4.0, 3.0], [4.3, 2.0])]);
        assert!(
            matches!(&w.lint()[0], Warning::DoorBlocked { furniture, .. } if furniture.len() == 2)
        );
    }

    #[test]
    fn furniture_filling_a_goal_is_reported() {
        let w = world(vec![([4.0, 4.0], [6.0, 0.0])]);
        let warnings = w.lint();
        assert!(warnings.contains(&Warning::GoalFilled {
            goal: "closet".into(),
            free_fraction: 0.0
        }));
        assert!(warnings.iter().all(|w| !w.to_string().is_empty()));
    }
}
