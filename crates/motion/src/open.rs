//! The open list of the best-first searches (A*, weighted A*, Dijkstra):
//! one binary min-heap of `(priority, index)` used by the car's holonomic
//! grid searches and by the trailer's distance field and primitive lattice.
//!
//! Ties are broken by the smaller index, so a search pops the same node
//! sequence on every platform (priorities are compared with
//! [`f64::total_cmp`]).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// One entry: priority `f` of the node `idx`.
#[derive(Clone, Copy)]
struct Entry {
    f: f64,
    idx: usize,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o).is_eq()
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    // Min-heap on f, ties by the smaller index (deterministic).
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f).then(o.idx.cmp(&self.idx))
    }
}

/// A min-priority queue of node indices (duplicates allowed: a search
/// pushes a node again when it finds a better priority and skips stale
/// entries when it pops them).
#[derive(Default)]
pub(crate) struct OpenList(BinaryHeap<Entry>);

impl OpenList {
    /// An empty list.
    pub(crate) fn new() -> Self {
        OpenList(BinaryHeap::new())
    }

    /// Adds node `idx` with priority `f`.
    pub(crate) fn push(&mut self, f: f64, idx: usize) {
        self.0.push(Entry { f, idx });
    }

    /// The entry of least priority (ties: least index), removed.
    pub(crate) fn pop(&mut self) -> Option<(f64, usize)> {
        self.0.pop().map(|e| (e.f, e.idx))
    }

    /// `true` if no entry is left.
    pub(crate) fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_by_priority_then_index() {
        let mut o = OpenList::new();
        for (f, i) in [(2.0, 5), (1.0, 9), (1.0, 3), (f64::INFINITY, 0), (0.5, 7)] {
            o.push(f, i);
        }
        let order: Vec<usize> = std::iter::from_fn(|| o.pop().map(|e| e.1)).collect();
        assert_eq!(order, vec![7, 3, 9, 5, 0]);
        assert!(o.is_empty());
    }
}
