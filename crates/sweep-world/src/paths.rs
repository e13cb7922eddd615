//! Shortest paths over the usable edges: Dijkstra from each source, computed on first
//! use and cached until the graph changes.

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::sync::OnceLock;
use sweep_core::{Neighbour, NodeId, Real};

/// The usable edges in compressed-sparse-row form, indexed by dense node index
/// (sectors first, then doors).
#[derive(Debug, Clone, Default)]
pub(crate) struct Adjacency {
    pub(crate) sector_count: usize,
    offsets: Vec<usize>,
    list: Vec<Neighbour>,
}

impl Adjacency {
    /// Builds the CSR from per-node lists.
    pub(crate) fn new(sector_count: usize, lists: Vec<Vec<Neighbour>>) -> Self {
        let mut offsets = Vec::with_capacity(lists.len() + 1);
        offsets.push(0);
        let mut list = Vec::with_capacity(lists.iter().map(Vec::len).sum());
        for l in lists {
            list.extend(l);
            offsets.push(list.len());
        }
        Self {
            sector_count,
            offsets,
            list,
        }
    }

    pub(crate) fn node_count(&self) -> usize {
        self.offsets.len() - 1
    }

    pub(crate) fn neighbours(&self, index: usize) -> &[Neighbour] {
        match (self.offsets.get(index), self.offsets.get(index + 1)) {
            (Some(&a), Some(&b)) => &self.list[a..b],
            _ => &[],
        }
    }

    /// Sets the weight of the existing edge `a`–`b` (both directions); `false` if there
    /// is no such edge.
    pub(crate) fn set_weight(&mut self, a: usize, b: usize, weight: Real) -> bool {
        let sectors = self.sector_count;
        let mut found = false;
        for (from, to) in [(a, b), (b, a)] {
            let (lo, hi) = (self.offsets[from], self.offsets[from + 1]);
            for nb in &mut self.list[lo..hi] {
                if nb.node.dense_index(sectors) == to {
                    nb.weight = weight;
                    found = true;
                }
            }
        }
        found
    }

    pub(crate) fn edge_count(&self) -> usize {
        self.list.len() / 2
    }
}

/// One Dijkstra tree: the cost from the source to every node and each node's
/// predecessor on a minimal path (`u32::MAX` for the source and unreached nodes).
#[derive(Debug, Clone)]
pub(crate) struct Row {
    cost: Box<[Real]>,
    pred: Box<[u32]>,
}

const NONE: u32 = u32::MAX;

#[derive(Clone, Copy, PartialEq)]
struct Entry {
    cost: Real,
    node: u32,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        // Min-heap on cost, ties by node index: deterministic paths.
        other
            .cost
            .total_cmp(&self.cost)
            .then_with(|| other.node.cmp(&self.node))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Row {
    /// Dijkstra from `source`. Doors are passed through rather than queued: every door
    /// has at most two neighbours, both sectors (the world forbids door–door edges), so
    /// when a sector is settled each door beside it gets its cost and the sector beyond
    /// is relaxed at once. The heap then holds sectors only, about half the nodes.
    fn dijkstra(adjacency: &Adjacency, source: usize) -> Self {
        let n = adjacency.node_count();
        let sectors = adjacency.sector_count;
        let mut cost = vec![Real::INFINITY; n].into_boxed_slice();
        let mut pred = vec![NONE; n].into_boxed_slice();
        let mut heap = BinaryHeap::new();
        cost[source] = 0.0;
        let relax = |heap: &mut BinaryHeap<Entry>,
                     cost: &mut [Real],
                     pred: &mut [u32],
                     from: usize,
                     c: Real| {
            for nb in adjacency.neighbours(from) {
                let v = nb.node.dense_index(sectors);
                let next = c + nb.weight;
                if next >= cost[v] {
                    continue;
                }
                cost[v] = next;
                pred[v] = from as u32;
                if v < sectors {
                    heap.push(Entry {
                        cost: next,
                        node: v as u32,
                    });
                } else {
                    // A door: pass through to the sector(s) beyond it.
                    for beyond in adjacency.neighbours(v) {
                        let w = beyond.node.dense_index(sectors);
                        let through = next + beyond.weight;
                        if w != from && through < cost[w] {
                            cost[w] = through;
                            pred[w] = v as u32;
                            heap.push(Entry {
                                cost: through,
                                node: w as u32,
                            });
                        }
                    }
                }
            }
        };
        if source < sectors {
            heap.push(Entry {
                cost: 0.0,
                node: source as u32,
            });
        } else {
            for nb in adjacency.neighbours(source) {
                let v = nb.node.dense_index(sectors);
                if nb.weight < cost[v] {
                    cost[v] = nb.weight;
                    pred[v] = source as u32;
                    heap.push(Entry {
                        cost: nb.weight,
                        node: v as u32,
                    });
                }
            }
        }
        while let Some(Entry { cost: c, node }) = heap.pop() {
            let u = node as usize;
            if c > cost[u] {
                continue;
            }
            relax(&mut heap, &mut cost, &mut pred, u, c);
        }
        Self { cost, pred }
    }

    pub(crate) fn cost(&self, to: usize) -> Option<Real> {
        self.cost.get(to).copied().filter(|c| c.is_finite())
    }

    pub(crate) fn path(
        &self,
        source: usize,
        to: usize,
        sector_count: usize,
    ) -> Option<Vec<NodeId>> {
        self.cost(to)?;
        let mut nodes = vec![NodeId::from_dense_index(to, sector_count)];
        let mut at = to;
        while at != source {
            at = self.pred[at] as usize;
            nodes.push(NodeId::from_dense_index(at, sector_count));
        }
        nodes.reverse();
        Some(nodes)
    }

    fn heap_bytes(&self) -> usize {
        self.cost.len() * (size_of::<Real>() + size_of::<u32>())
    }
}

/// Lazily computed Dijkstra rows, one per source node.
#[derive(Debug, Clone, Default)]
pub(crate) struct PathCache {
    rows: Vec<OnceLock<Row>>,
}

impl PathCache {
    pub(crate) fn new(node_count: usize) -> Self {
        Self {
            rows: (0..node_count).map(|_| OnceLock::new()).collect(),
        }
    }

    pub(crate) fn row(&self, adjacency: &Adjacency, source: usize) -> Option<&Row> {
        self.rows
            .get(source)
            .map(|cell| cell.get_or_init(|| Row::dijkstra(adjacency, source)))
    }

    pub(crate) fn computed_rows(&self) -> usize {
        self.rows.iter().filter(|r| r.get().is_some()).count()
    }

    pub(crate) fn heap_bytes(&self) -> usize {
        self.rows
            .iter()
            .filter_map(|r| r.get().map(Row::heap_bytes))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sweep_core::SectorId;

    fn line(weights: &[Real]) -> Adjacency {
        // Sectors 0 - 1 - 2 - ... joined in a line.
        let n = weights.len() + 1;
        let mut lists = vec![Vec::new(); n];
        for (i, &w) in weights.iter().enumerate() {
            lists[i].push(Neighbour {
                node: NodeId::Sector(SectorId(i as u32 + 1)),
                weight: w,
            });
            lists[i + 1].push(Neighbour {
                node: NodeId::Sector(SectorId(i as u32)),
                weight: w,
            });
        }
        Adjacency::new(n, lists)
    }

    #[test]
    fn dijkstra_on_a_line() {
        let adjacency = line(&[1.0, 2.0, 0.5]);
        let cache = PathCache::new(adjacency.node_count());
        let row = cache.row(&adjacency, 0).unwrap();
        assert_eq!(row.cost(3), Some(3.5));
        assert_eq!(
            row.path(0, 3, 4).unwrap(),
            (0..4)
                .map(|i| NodeId::Sector(SectorId(i)))
                .collect::<Vec<_>>()
        );
        assert_eq!(cache.computed_rows(), 1);
        assert!(cache.row(&adjacency, 9).is_none());
    }

    #[test]
    fn unreached_nodes_have_no_cost() {
        let adjacency = Adjacency::new(2, vec![Vec::new(), Vec::new()]);
        let cache = PathCache::new(2);
        let row = cache.row(&adjacency, 0).unwrap();
        assert_eq!(row.cost(0), Some(0.0));
        assert_eq!(row.cost(1), None);
        assert!(row.path(0, 1, 2).is_none());
    }
}
