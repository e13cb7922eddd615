//! The uncoordinated baseline: each robot heads for its own nearest uncleaned goal
//! sector, as frontier-based exploration does, ignoring the others.

use crate::error::Error;
use crate::model::{admissible, distances_to_nearest};
use sweep_core::{MissionState, NodeId, Operator, Planner, Real, Topology};

/// Every robot independently: clean the sector it is in if it is an uncleaned goal,
/// else take the first step of a cheapest path toward the nearest uncleaned goal
/// sector (a robot at a closed door steps back), else wait. No coordination: robots may
/// all chase the same sector.
///
/// # Examples
///
/// ```
/// use sweep_core::{MissionState, Operator, Planner};
/// use sweep_planner::Greedy;
/// use sweep_world::World;
///
/// let office = World::paper_office();
/// let state = MissionState::new(12, office.goals(), office.starts(), false);
/// // With nothing cleaned yet, everyone cleans where it stands.
/// let ops = Greedy.plan(&office, &state).unwrap();
/// assert!(ops.iter().all(|o| matches!(o, Operator::Clean(_))));
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Greedy;

impl Planner for Greedy {
    type Error = Error;

    fn name(&self) -> &'static str {
        "greedy (nearest uncleaned)"
    }

    fn plan(&mut self, world: &dyn Topology, state: &MissionState) -> Result<Vec<Operator>, Error> {
        let sectors = world.sector_count();
        let dist = distances_to_nearest(world, state.uncleaned_goals());
        let at = |n: NodeId| {
            dist.get(n.dense_index(sectors))
                .copied()
                .unwrap_or(Real::INFINITY)
        };
        let mut plan = Vec::with_capacity(state.robots.len());
        for robot in &state.robots {
            let ops = admissible(world, state, robot);
            if let Some(clean) = ops.iter().find(|o| matches!(o, Operator::Clean(_))) {
                plan.push(*clean);
                continue;
            }
            let mut here = at(robot.node);
            if let (NodeId::Door(_), Some(back)) = (robot.node, robot.came_from) {
                here = here.min(at(back.into()));
            }
            // The neighbour that lies on a cheapest path: weight + its distance = ours.
            let mut best: Option<(Real, Operator)> = None;
            for op in &ops {
                let to = op.destination(robot.node);
                if to == robot.node {
                    continue;
                }
                let w = world.edge_weight(robot.node, to).unwrap_or(0.0);
                let through = w + at(to);
                if through.is_finite()
                    && through <= here + 1e-9 * here.max(1.0)
                    && best.is_none_or(|(b, _)| through < b)
                {
                    best = Some((through, *op));
                }
            }
            plan.push(best.map_or(Operator::Wait, |(_, op)| op));
        }
        Ok(plan)
    }
}
