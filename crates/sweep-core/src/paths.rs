//! Shortest paths over the usable edges of a sector–door graph: Dijkstra from each
//! source, computed on first use, cached, and brought up to date when a door changes.
//!
//! [`TopologicalLayer`](crate::TopologicalLayer) holds this machinery for every world
//! type; [`ShortestPaths`] lends it to a topology that builds its own graph.

use crate::heap::Cheapest;
use crate::{Neighbour, NodeId, Real};
use std::collections::BinaryHeap;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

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
///
/// The costs are the unique solution of the Bellman equations in floating point
/// (cost[v] = min over neighbours u of cost[u] + w(u, v), cost[source] = 0: with
/// positive weights, induction over the nodes in cost order shows there is one), so
/// costs brought up to date after a change ([`Row::lower_door`], [`Row::keeps_without`])
/// are those of a fresh Dijkstra, bit for bit. The predecessors are then dropped and
/// recomputed by a fresh Dijkstra when a path is asked for, so that ties go as a fresh
/// one breaks them.
#[derive(Debug)]
pub(crate) struct Row {
    cost: Box<[Real]>,
    pred: OnceLock<Box<[u32]>>,
    /// The cache's count of door changes when the row was last read (see
    /// [`KEEP_UNREAD`]).
    read: AtomicU64,
}

impl Clone for Row {
    fn clone(&self) -> Self {
        Self {
            cost: self.cost.clone(),
            pred: self.pred.clone(),
            read: AtomicU64::new(self.read.load(Ordering::Relaxed)),
        }
    }
}

/// How many door changes a cached row is brought up to date through without being
/// read: at the next it is dropped instead, to be computed afresh (the same costs, bit
/// for bit) if it is read again. A mission reads the rows of the goals still dirty at
/// every planning round; a cleaned goal's row, read no more, would otherwise cost a
/// partial Dijkstra at every door seen open or closed for the rest of the run.
const KEEP_UNREAD: u64 = 64;

/// From this many rows on, the rows are brought up to date on every core (rayon, the
/// `parallel` feature): each row is on its own.
#[cfg(feature = "parallel")]
const PARALLEL_ROWS: usize = 512;

const NONE: u32 = u32::MAX;

/// A queued node (its dense index), popped cheapest first, ties by node index:
/// deterministic paths.
type Entry = Cheapest<u32>;

/// Relaxes the edges out of sector `from`, settled at cost `c`. Doors are passed
/// through rather than queued: every door has at most two neighbours, both sectors (the
/// world forbids door–door edges), so each door beside `from` gets its cost and the
/// sector beyond is relaxed at once. The heap then holds sectors only.
fn relax(
    adjacency: &Adjacency,
    heap: &mut BinaryHeap<Entry>,
    cost: &mut [Real],
    mut pred: Option<&mut [u32]>,
    from: usize,
    c: Real,
) {
    let sectors = adjacency.sector_count;
    for nb in adjacency.neighbours(from) {
        let v = nb.node.dense_index(sectors);
        let next = c + nb.weight;
        if next >= cost[v] {
            continue;
        }
        cost[v] = next;
        if let Some(p) = pred.as_deref_mut() {
            p[v] = from as u32;
        }
        if v < sectors {
            heap.push(Entry {
                cost: next,
                item: v as u32,
            });
        } else {
            // A door: pass through to the sector(s) beyond it.
            for beyond in adjacency.neighbours(v) {
                let w = beyond.node.dense_index(sectors);
                let through = next + beyond.weight;
                if w != from && through < cost[w] {
                    cost[w] = through;
                    if let Some(p) = pred.as_deref_mut() {
                        p[w] = v as u32;
                    }
                    heap.push(Entry {
                        cost: through,
                        item: w as u32,
                    });
                }
            }
        }
    }
}

/// Settles the queued sectors, in order of cost, relaxing each (see [`relax`]).
fn settle(
    adjacency: &Adjacency,
    heap: &mut BinaryHeap<Entry>,
    cost: &mut [Real],
    mut pred: Option<&mut [u32]>,
) {
    while let Some(Entry {
        cost: c,
        item: node,
    }) = heap.pop()
    {
        let u = node as usize;
        if c > cost[u] {
            continue;
        }
        relax(adjacency, heap, cost, pred.as_deref_mut(), u, c);
    }
}

/// Dijkstra from `source`: the costs and predecessors (see [`Row`]).
fn dijkstra(adjacency: &Adjacency, source: usize) -> (Box<[Real]>, Box<[u32]>) {
    let n = adjacency.node_count();
    let sectors = adjacency.sector_count;
    let mut cost = vec![Real::INFINITY; n].into_boxed_slice();
    let mut pred = vec![NONE; n].into_boxed_slice();
    let mut heap = BinaryHeap::new();
    cost[source] = 0.0;
    if source < sectors {
        heap.push(Entry {
            cost: 0.0,
            item: source as u32,
        });
    } else {
        for nb in adjacency.neighbours(source) {
            let v = nb.node.dense_index(sectors);
            if nb.weight < cost[v] {
                cost[v] = nb.weight;
                pred[v] = source as u32;
                heap.push(Entry {
                    cost: nb.weight,
                    item: v as u32,
                });
            }
        }
    }
    settle(adjacency, &mut heap, &mut cost, Some(&mut pred));
    (cost, pred)
}

impl Row {
    /// Dijkstra from `source` (see [`relax`] for how doors are passed), read at door
    /// change `now`.
    fn dijkstra(adjacency: &Adjacency, source: usize, now: u64) -> Self {
        let (cost, pred) = dijkstra(adjacency, source);
        Self {
            cost,
            pred: OnceLock::from(pred),
            read: AtomicU64::new(now),
        }
    }

    /// The cost from the source to every node, by dense index (infinity: unreached).
    pub(crate) fn costs(&self) -> &[Real] {
        &self.cost
    }

    pub(crate) fn cost(&self, to: usize) -> Option<Real> {
        self.cost.get(to).copied().filter(|c| c.is_finite())
    }

    /// One least path from `source` (this row's) to `to`, the predecessors recomputed
    /// first if a change dropped them.
    pub(crate) fn path(
        &self,
        adjacency: &Adjacency,
        source: usize,
        to: usize,
    ) -> Option<Vec<NodeId>> {
        self.cost(to)?;
        let sector_count = adjacency.sector_count;
        let pred = self.pred.get_or_init(|| dijkstra(adjacency, source).1);
        let mut nodes = vec![NodeId::from_dense_index(to, sector_count)];
        let mut at = to;
        while at != source {
            at = pred[at] as usize;
            nodes.push(NodeId::from_dense_index(at, sector_count));
        }
        nodes.reverse();
        Some(nodes)
    }

    /// Brings the costs up to date after the edges of door `door` became lighter (or
    /// appeared) in `adjacency`: the door is re-priced from its sides, and whatever got
    /// cheaper is settled again from there, as a Dijkstra would. The predecessors are
    /// dropped when any cost changed or tied.
    fn lower_door(&mut self, adjacency: &Adjacency, source: usize, door: usize) {
        let sectors = adjacency.sector_count;
        let cost = &mut self.cost;
        let mut heap = BinaryHeap::new();
        let mut touched = false;
        // queues `v` at cost `c` if that is cheaper; whether it ties or is cheaper
        let offer = |heap: &mut BinaryHeap<Entry>, cost: &mut [Real], v: usize, c: Real| {
            let tied = c.is_finite() && c <= cost[v];
            if c < cost[v] {
                cost[v] = c;
                heap.push(Entry {
                    cost: c,
                    item: v as u32,
                });
            }
            tied
        };
        let sides = adjacency.neighbours(door);
        if source == door {
            for nb in sides {
                touched |= offer(&mut heap, cost, nb.node.dense_index(sectors), nb.weight);
            }
        } else {
            let via = sides
                .iter()
                .map(|nb| cost[nb.node.dense_index(sectors)] + nb.weight)
                .fold(Real::INFINITY, Real::min);
            touched |= via.is_finite() && via <= cost[door];
            if via < cost[door] {
                cost[door] = via;
                for nb in sides {
                    touched |= offer(
                        &mut heap,
                        cost,
                        nb.node.dense_index(sectors),
                        via + nb.weight,
                    );
                }
            }
        }
        settle(adjacency, &mut heap, cost, None);
        if touched {
            self.pred = OnceLock::new();
        }
    }

    /// Brings the costs up to date once door `door`, beside the sectors `sides`, lost
    /// its edges (`adjacency` is the graph without them). The nodes whose cost no longer
    /// holds are found in order of cost — a node is lost when no neighbour that is not
    /// lost reaches it at its cost — then priced afresh from the nodes around them and
    /// settled again. `false` (the row must be recomputed) when the door is the source.
    fn raise_door(
        &mut self,
        adjacency: &Adjacency,
        source: usize,
        door: usize,
        sides: &[usize],
    ) -> bool {
        if source == door {
            return false;
        }
        let sectors = adjacency.sector_count;
        let cost = &mut self.cost;
        cost[door] = Real::INFINITY;
        let needs = |cost: &[Real], lost: &[bool], x: usize| {
            x != source
                && cost[x].is_finite()
                && !adjacency.neighbours(x).iter().any(|nb| {
                    let u = nb.node.dense_index(sectors);
                    !lost.get(u).copied().unwrap_or(false) && cost[u] + nb.weight == cost[x]
                })
        };
        if !sides.iter().any(|&x| needs(cost, &[], x)) {
            self.pred = OnceLock::new();
            return true;
        }
        let mut lost = vec![false; cost.len()];
        lost[door] = true;
        let mut queue: BinaryHeap<Entry> = sides
            .iter()
            .map(|&x| Entry {
                cost: cost[x],
                item: x as u32,
            })
            .collect();
        let mut found = Vec::new();
        while let Some(Entry { item: node, .. }) = queue.pop() {
            let x = node as usize;
            if lost[x] || !needs(cost, &lost, x) {
                continue;
            }
            lost[x] = true;
            found.push(x);
            // the neighbours x reached at their cost may be lost with it
            for nb in adjacency.neighbours(x) {
                let v = nb.node.dense_index(sectors);
                if !lost[v] && cost[x] + nb.weight == cost[v] {
                    queue.push(Entry {
                        cost: cost[v],
                        item: v as u32,
                    });
                }
            }
        }
        for &x in &found {
            cost[x] = Real::INFINITY;
        }
        // price each lost node from its neighbours (a door passes its price through to
        // the sector beyond), then settle what was queued
        let mut heap = BinaryHeap::new();
        for &x in &found {
            let best = adjacency
                .neighbours(x)
                .iter()
                .map(|nb| cost[nb.node.dense_index(sectors)] + nb.weight)
                .fold(Real::INFINITY, Real::min);
            if best >= cost[x] {
                continue;
            }
            cost[x] = best;
            if x < sectors {
                heap.push(Entry {
                    cost: best,
                    item: x as u32,
                });
                continue;
            }
            for nb in adjacency.neighbours(x) {
                let w = nb.node.dense_index(sectors);
                let through = best + nb.weight;
                if through < cost[w] {
                    cost[w] = through;
                    heap.push(Entry {
                        cost: through,
                        item: w as u32,
                    });
                }
            }
        }
        settle(adjacency, &mut heap, cost, None);
        self.pred = OnceLock::new();
        true
    }

    fn heap_bytes(&self) -> usize {
        self.cost.len() * size_of::<Real>()
            + self.pred.get().map_or(0, |p| p.len() * size_of::<u32>())
    }
}

/// Lazily computed Dijkstra rows, one per source node.
#[derive(Debug, Clone, Default)]
pub(crate) struct PathCache {
    rows: Vec<OnceLock<Row>>,
    /// Door changes the rows were brought up to date through.
    changes: u64,
}

impl PathCache {
    pub(crate) fn new(node_count: usize) -> Self {
        Self {
            rows: (0..node_count).map(|_| OnceLock::new()).collect(),
            changes: 0,
        }
    }

    pub(crate) fn row(&self, adjacency: &Adjacency, source: usize) -> Option<&Row> {
        let now = self.changes;
        let row = self
            .rows
            .get(source)?
            .get_or_init(|| Row::dijkstra(adjacency, source, now));
        if row.read.load(Ordering::Relaxed) != now {
            row.read.store(now, Ordering::Relaxed);
        }
        Some(row)
    }

    /// Brings every computed row up to date by `update` (which says whether the row
    /// is kept), on every core for many rows; a row unread through [`KEEP_UNREAD`]
    /// changes is dropped instead.
    fn update_rows(&mut self, update: impl Fn(&mut Row, usize) -> bool + Sync) {
        let now = self.changes;
        self.changes += 1;
        let each = |(source, cell): (usize, &mut OnceLock<Row>)| {
            let keep = cell.get_mut().is_none_or(|row| {
                now.saturating_sub(row.read.load(Ordering::Relaxed)) < KEEP_UNREAD
                    && update(row, source)
            });
            if !keep {
                cell.take();
            }
        };
        #[cfg(feature = "parallel")]
        if self.rows.len() >= PARALLEL_ROWS {
            use rayon::prelude::*;
            self.rows
                .par_iter_mut()
                .enumerate()
                .with_min_len(64)
                .for_each(each);
            return;
        }
        self.rows.iter_mut().enumerate().for_each(each);
    }

    /// Brings every computed row up to date after the edges of door node `door` (a
    /// dense index) became lighter or appeared in `adjacency` — none heavier — instead
    /// of dropping them: the same costs as fresh rows, bit for bit (see [`Row`]). A row
    /// not read through the last [`KEEP_UNREAD`] changes is dropped.
    ///
    /// # Complexity
    ///
    /// O(1) per row the door does not improve; a partial Dijkstra over what it does.
    pub(crate) fn lower_door(&mut self, adjacency: &Adjacency, door: usize) {
        self.update_rows(|row, source| {
            row.lower_door(adjacency, source, door);
            true
        });
    }

    /// Brings every computed row up to date once door node `door`, beside the sectors
    /// `sides` (dense indices), lost its edges (`adjacency` is the graph without them),
    /// instead of dropping them: the same costs as fresh rows, bit for bit (see
    /// [`Row`]); the door's own row, and a row not read through the last
    /// [`KEEP_UNREAD`] changes, are dropped, to be recomputed on use.
    ///
    /// # Complexity
    ///
    /// O(1) per row that does not need the door; a partial Dijkstra over the nodes
    /// whose cost did.
    pub(crate) fn remove_door(&mut self, adjacency: &Adjacency, door: usize, sides: &[usize]) {
        self.update_rows(|row, source| row.raise_door(adjacency, source, door, sides));
    }

    /// Computes the row of every source now (on every core for many rows, with the
    /// `parallel` feature) and returns the bytes the rows hold.
    pub(crate) fn compute_all(&self, adjacency: &Adjacency) -> usize {
        let n = adjacency.node_count();
        #[cfg(feature = "parallel")]
        if n >= PARALLEL_ROWS {
            use rayon::prelude::*;
            (0..n).into_par_iter().for_each(|i| {
                let _ = self.row(adjacency, i);
            });
            return self.heap_bytes();
        }
        for i in 0..n {
            let _ = self.row(adjacency, i);
        }
        self.heap_bytes()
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

/// A weighted graph of sectors and doors with lazily cached shortest paths: the machinery
/// of [`TopologicalLayer`](crate::TopologicalLayer), for other topologies (a world
/// adapter that changes the graph, say) to reuse.
///
/// Nodes are dense ([`NodeId::dense_index`]: sectors first, then doors); every door has at
/// most two neighbours, both sectors (no door–door edges), which the Dijkstra passes
/// through rather than queues.
///
/// # Examples
///
/// ```
/// use sweep_core::{Neighbour, NodeId, SectorId};
/// use sweep_core::paths::ShortestPaths;
///
/// // Three sectors in a line, 1 m and 2 m apart.
/// let s = |i| NodeId::Sector(SectorId(i));
/// let lists = vec![
///     vec![Neighbour { node: s(1), weight: 1.0 }],
///     vec![Neighbour { node: s(0), weight: 1.0 }, Neighbour { node: s(2), weight: 2.0 }],
///     vec![Neighbour { node: s(1), weight: 2.0 }],
/// ];
/// let graph = ShortestPaths::new(3, lists);
/// assert_eq!(graph.cost(s(0), s(2)), Some(3.0));
/// assert_eq!(graph.path(s(0), s(2)).unwrap(), vec![s(0), s(1), s(2)]);
/// assert_eq!(graph.neighbours(s(2)).len(), 1);
/// ```
#[derive(Debug, Clone)]
pub struct ShortestPaths {
    adjacency: Adjacency,
    cache: PathCache,
}

impl ShortestPaths {
    /// The graph of `lists[i]`, the usable edges of dense node i (each edge listed at both
    /// ends, weights finite and ≥ 0), with `sector_count` sectors first.
    #[must_use]
    pub fn new(sector_count: usize, lists: Vec<Vec<Neighbour>>) -> Self {
        let adjacency = Adjacency::new(sector_count, lists);
        let cache = PathCache::new(adjacency.node_count());
        Self { adjacency, cache }
    }

    /// The number of nodes.
    #[must_use]
    pub fn node_count(&self) -> usize {
        self.adjacency.node_count()
    }

    /// The dense index of `node`, `None` when the graph has no such node.
    fn index(&self, node: NodeId) -> Option<usize> {
        let sectors = self.adjacency.sector_count;
        let fits = match node {
            NodeId::Sector(s) => s.index() < sectors,
            NodeId::Door(d) => d.index() < self.adjacency.node_count().saturating_sub(sectors),
        };
        fits.then(|| node.dense_index(sectors))
    }

    /// The edges at `node`; empty for an unknown node.
    #[must_use]
    pub fn neighbours(&self, node: NodeId) -> &[Neighbour] {
        self.index(node)
            .map_or(&[], |i| self.adjacency.neighbours(i))
    }

    /// The least path cost from `from` to `to`; `None` for an unknown node or when no
    /// path joins them.
    ///
    /// # Complexity
    ///
    /// The first query from `from` runs one Dijkstra, O(E log V); later ones are O(1).
    #[must_use]
    pub fn cost(&self, from: NodeId, to: NodeId) -> Option<Real> {
        let (a, b) = (self.index(from)?, self.index(to)?);
        self.cache.row(&self.adjacency, a)?.cost(b)
    }

    /// The least path costs from `from` to every node, by dense index (infinity where
    /// no path leads); `None` for an unknown node. Entry i is [`ShortestPaths::cost`]
    /// to node i, bit for bit.
    ///
    /// # Complexity
    ///
    /// As [`ShortestPaths::cost`]: one Dijkstra on the first query from `from`.
    #[must_use]
    pub fn row(&self, from: NodeId) -> Option<&[Real]> {
        let a = self.index(from)?;
        self.cache.row(&self.adjacency, a).map(Row::costs)
    }

    /// The nodes of one least path from `from` to `to`, both included; `None` as for
    /// [`ShortestPaths::cost`].
    #[must_use]
    pub fn path(&self, from: NodeId, to: NodeId) -> Option<Vec<NodeId>> {
        let (a, b) = (self.index(from)?, self.index(to)?);
        self.cache
            .row(&self.adjacency, a)?
            .path(&self.adjacency, a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SectorId;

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
            row.path(&adjacency, 0, 3).unwrap(),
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
        assert!(row.path(&adjacency, 0, 1).is_none());
    }
}
