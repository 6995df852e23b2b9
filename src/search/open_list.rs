//! The open list: a bucket queue over f with an exact binary heap for the current bucket.
//!
//! Entries whose f lies below the current bucket's upper edge go to a small heap; later ones are
//! appended to their bucket and heapified only when the search reaches it. Pops therefore come in
//! exactly the order of one global heap (same comparator, ties always share a bucket), while the
//! heap the search works on stays a few hundred entries and cache-resident instead of the
//! hundreds of thousands a grid A* frontier holds.
use std::collections::BinaryHeap;

/// Width of a bucket in f (cell units).
const WIDTH: f64 = 1.0 / 32.0;
/// Buckets above the base; entries beyond wait in `overflow` until the buckets are spent.
const SPAN: usize = 1 << 17;

#[derive(Debug)]
pub(crate) struct OpenList<E: Ord + Keyed> {
    base: f64,
    current: usize,
    heap: BinaryHeap<E>,
    buckets: Vec<Vec<E>>,
    overflow: Vec<E>,
    pending: usize,
}

/// The f value an entry is bucketed by.
pub(crate) trait Keyed {
    fn key(&self) -> f64;
}

impl<E: Ord + Keyed> Default for OpenList<E> {
    fn default() -> Self {
        Self {
            base: 0.0,
            current: 0,
            heap: BinaryHeap::new(),
            buckets: Vec::new(),
            overflow: Vec::new(),
            pending: 0,
        }
    }
}

impl<E: Ord + Keyed> OpenList<E> {
    /// Empties the list; f values from `base` on are bucketed.
    pub fn reset(&mut self, base: f64) {
        self.heap.clear();
        for b in &mut self.buckets {
            b.clear();
        }
        self.overflow.clear();
        self.base = base;
        self.current = 0;
        self.pending = 0;
    }

    #[inline]
    pub fn push(&mut self, e: E) {
        let offset = (e.key() - self.base) * (1.0 / WIDTH);
        // NaN and anything at or below the current bucket go straight to the heap.
        if !(offset >= (self.current + 1) as f64) {
            self.heap.push(e);
            return;
        }
        let b = offset as usize;
        if b >= SPAN {
            self.overflow.push(e);
        } else {
            if b >= self.buckets.len() {
                self.buckets.resize_with(b + 1, Vec::new);
            }
            self.buckets[b].push(e);
            self.pending += 1;
        }
    }

    #[inline]
    pub fn pop(&mut self) -> Option<E> {
        loop {
            if let Some(e) = self.heap.pop() {
                return Some(e);
            }
            if self.pending == 0 && self.overflow.is_empty() {
                return None;
            }
            self.advance();
        }
    }

    /// Moves the next non-empty bucket into the heap (rebasing on the overflow when none is left).
    fn advance(&mut self) {
        if self.pending == 0 {
            let rest = std::mem::take(&mut self.overflow);
            let low = rest.iter().map(Keyed::key).fold(f64::INFINITY, f64::min);
            self.reset(low);
            for e in rest {
                self.push(e);
            }
            return;
        }
        while self.buckets[self.current].is_empty() {
            self.current += 1;
        }
        let next = std::mem::take(&mut self.buckets[self.current]);
        self.pending -= next.len();
        let mut spent = std::mem::replace(&mut self.heap, BinaryHeap::from(next)).into_vec();
        spent.clear();
        self.buckets[self.current] = spent;
    }

    pub fn capacity_bytes(&self) -> usize {
        let cap: usize = self.buckets.iter().map(Vec::capacity).sum::<usize>()
            + self.heap.capacity()
            + self.overflow.capacity();
        cap * std::mem::size_of::<E>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
    struct Rev(std::cmp::Reverse<u64>);
    impl Keyed for Rev {
        fn key(&self) -> f64 {
            self.0 .0 as f64 / 16.0
        }
    }

    #[test]
    fn pops_in_heap_order_with_interleaved_pushes() {
        let mut x = 7u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut list: OpenList<Rev> = OpenList::default();
        let mut reference = BinaryHeap::new();
        list.reset(0.0);
        let mut floor = 0u64;
        for round in 0..20_000 {
            if round % 3 != 2 {
                // Mostly monotone keys, with some below the current minimum and some far ahead.
                let k = match next() % 10 {
                    0 => floor.saturating_sub(next() % 50),
                    1 => floor + 16 * (SPAN as u64) + next() % 1000,
                    _ => floor + next() % 400,
                };
                list.push(Rev(std::cmp::Reverse(k)));
                reference.push(Rev(std::cmp::Reverse(k)));
            } else {
                let (a, b) = (list.pop(), reference.pop());
                assert_eq!(a, b);
                if let Some(Rev(std::cmp::Reverse(k))) = a {
                    floor = k;
                }
            }
        }
        while let Some(b) = reference.pop() {
            assert_eq!(list.pop(), Some(b));
        }
        assert_eq!(list.pop(), None);
    }
}
