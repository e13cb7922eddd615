//! [`Cheapest`], the entry of a [`BinaryHeap`](std::collections::BinaryHeap) that pops
//! the smallest cost first: the open list of Dijkstra's and A*'s searches.

use crate::math::Real;
use std::cmp::Ordering;

/// A heap entry ordered so that a max-heap pops the smallest `cost` first (costs compared
/// with [`f64::total_cmp`]), and of equal costs the smallest `item`: searches that pop
/// them are deterministic.
///
/// # Examples
///
/// ```
/// use std::collections::BinaryHeap;
/// use sweep_core::heap::Cheapest;
///
/// let mut open = BinaryHeap::new();
/// open.push(Cheapest { cost: 2.0, item: 0 });
/// open.push(Cheapest { cost: 1.0, item: 7 });
/// open.push(Cheapest { cost: 1.0, item: 3 });
/// let order: Vec<u32> = std::iter::from_fn(|| open.pop().map(|e| e.item)).collect();
/// assert_eq!(order, [3, 7, 0]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cheapest<T> {
    /// The cost (or estimate) the heap orders by, smallest first.
    pub cost: Real,
    /// What is queued (a node, a cell); of equal costs the smallest pops first.
    pub item: T,
}

impl<T: Eq> Eq for Cheapest<T> {}

impl<T: Ord> Ord for Cheapest<T> {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .cost
            .total_cmp(&self.cost)
            .then_with(|| other.item.cmp(&self.item))
    }
}

impl<T: Ord> PartialOrd for Cheapest<T> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
