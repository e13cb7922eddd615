//! Travel times between sectors that the time-aware planner ([`crate::TimeAware`]) keeps
//! from one step to the next while the world's graph stays the same, so that a step
//! looks a time up in the world's shortest paths once, not once per step.

use std::cell::Cell;
use sweep_core::{NodeId, Real, SectorId, Topology};

/// The most travel times kept (2^22: 32 MiB); rows past it are looked up every time.
const MAX_CELLS: usize = 1 << 22;

/// Rows of travel times to goal sectors, valid for one graph and one travel speed.
///
/// A row holds, for one goal sector, the travel time from every sector to it (NaN: not
/// looked up yet). The rows are kept while the world's neighbour lists, with their
/// weights bit for bit, and the travel speed stay the same — shortest-path costs are a
/// function of them ([`Topology::shortest_path_cost`] is p_min over the graph) — and are
/// dropped as soon as any of them changes (a door found closed, say).
#[derive(Debug, Clone, Default)]
pub(crate) struct TravelMemo {
    /// The graph the rows are for: sector count, travel speed (bits), then every node's
    /// neighbour count followed by its neighbours (dense index, weight bits).
    graph: Vec<u64>,
    /// `rows[s]`: the row of sector s (empty when not kept).
    rows: Vec<Vec<Cell<Real>>>,
    /// The number of times kept.
    cells: usize,
    /// Whether every edge of the graph goes both ways with the same weight.
    symmetric: bool,
}

impl TravelMemo {
    /// Readies rows for `goals` in `world` at `travel_speed`, first dropping every row
    /// if the graph or the speed changed since the last step.
    ///
    /// # Complexity
    ///
    /// O(V + E) to compare the graph, and O(S) per new row for S sectors.
    pub(crate) fn prepare(&mut self, world: &dyn Topology, travel_speed: Real, goals: &[SectorId]) {
        let sectors = world.sector_count();
        if !self.same_graph(world, travel_speed) {
            self.graph.clear();
            self.graph.push(sectors as u64);
            self.graph.push(travel_speed.to_bits());
            for i in 0..world.node_count() {
                let list = world.neighbours(NodeId::from_dense_index(i, sectors));
                self.graph.push(list.len() as u64);
                for nb in list {
                    self.graph.push(nb.node.dense_index(sectors) as u64);
                    self.graph.push(nb.weight.to_bits());
                }
            }
            self.rows.clear();
            self.rows.resize_with(sectors, Vec::new);
            self.cells = 0;
            self.symmetric = symmetric(world);
        }
        for g in goals {
            let Some(row) = self.rows.get_mut(g.index()) else {
                continue;
            };
            if row.is_empty() && self.cells + sectors <= MAX_CELLS {
                *row = vec![Cell::new(Real::NAN); sectors];
                self.cells += sectors;
            }
        }
    }

    /// Whether the rows are for `world`'s graph at `travel_speed`.
    fn same_graph(&self, world: &dyn Topology, travel_speed: Real) -> bool {
        let sectors = world.sector_count();
        let mut kept = self.graph.iter().copied();
        if kept.next() != Some(sectors as u64) || kept.next() != Some(travel_speed.to_bits()) {
            return false;
        }
        for i in 0..world.node_count() {
            let list = world.neighbours(NodeId::from_dense_index(i, sectors));
            if kept.next() != Some(list.len() as u64) {
                return false;
            }
            for nb in list {
                if kept.next() != Some(nb.node.dense_index(sectors) as u64)
                    || kept.next() != Some(nb.weight.to_bits())
                {
                    return false;
                }
            }
        }
        kept.next().is_none()
    }

    /// Whether every edge of the graph goes both ways with the same weight, bit for bit:
    /// then p_min(a, b) and p_min(b, a) are sums of the same weights (in another order).
    pub(crate) fn symmetric(&self) -> bool {
        self.symmetric
    }

    /// The row of goal sector `g`: the travel times from every sector to it, NaN where
    /// not looked up yet; `None` when not kept.
    pub(crate) fn row(&self, g: SectorId) -> Option<&[Cell<Real>]> {
        self.rows
            .get(g.index())
            .filter(|row| !row.is_empty())
            .map(Vec::as_slice)
    }
}

/// Whether every edge of `world` goes both ways with the same weight, bit for bit.
fn symmetric(world: &dyn Topology) -> bool {
    let sectors = world.sector_count();
    (0..world.node_count()).all(|i| {
        let node = NodeId::from_dense_index(i, sectors);
        world.neighbours(node).iter().all(|nb| {
            world
                .neighbours(nb.node)
                .iter()
                .any(|back| back.node == node && back.weight.to_bits() == nb.weight.to_bits())
        })
    })
}
