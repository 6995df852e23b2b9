//! The open list: a bucket queue over f whose current bucket is kept as levels of equal f.
//!
//! Entries whose f lies below the current bucket's upper edge go to the current bucket; later
//! ones are appended to their bucket, which is sorted into levels only when the search reaches it.
//! Pops come in exact f order; among equal f the most recently pushed entry comes first
//! (depth-first among ties, which on grids favours the deeper node just as "larger g first" does,
//! and never changes the cost found). A grid A* frontier holds huge plateaus of equal f: as
//! levels, pushing onto and popping from a plateau are O(1), where a heap pays O(log n) each.

/// Width of a bucket in f (cell units).
const WIDTH: f64 = 1.0 / 32.0;
/// Buckets above the base; entries beyond wait in `overflow` until the buckets are spent.
const SPAN: usize = 1 << 17;

/// The f value an entry is ordered by, as bits (f >= 0, so bits order like values).
pub(crate) trait Keyed {
    fn key_bits(&self) -> u64;
}

#[derive(Debug)]
pub(crate) struct OpenList<E: Copy + Keyed> {
    base: f64,
    current: usize,
    /// The current bucket: (f bits, entries) by descending f; the last level is the minimum.
    levels: Vec<(u64, Vec<E>)>,
    spare: Vec<Vec<E>>,
    buckets: Vec<Vec<E>>,
    overflow: Vec<E>,
    pending: usize,
}

impl<E: Copy + Keyed> Default for OpenList<E> {
    fn default() -> Self {
        Self {
            base: 0.0,
            current: 0,
            levels: Vec::new(),
            spare: Vec::new(),
            buckets: Vec::new(),
            overflow: Vec::new(),
            pending: 0,
        }
    }
}

impl<E: Copy + Keyed> OpenList<E> {
    /// Empties the list; f values from `base` on are bucketed.
    pub fn reset(&mut self, base: f64) {
        while let Some((_, mut v)) = self.levels.pop() {
            v.clear();
            self.spare.push(v);
        }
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
        let offset = (f64::from_bits(e.key_bits()) - self.base) * (1.0 / WIDTH);
        // NaN and anything at or below the current bucket go straight to the current levels.
        if !(offset >= (self.current + 1) as f64) {
            self.push_current(e);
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
    fn push_current(&mut self, e: E) {
        let k = e.key_bits();
        if let Some((last, v)) = self.levels.last_mut() {
            if *last == k {
                v.push(e);
                return;
            }
        }
        let i = self.levels.partition_point(|(lk, _)| *lk > k);
        match self.levels.get_mut(i) {
            Some((lk, v)) if *lk == k => v.push(e),
            _ => {
                let mut v = self.spare.pop().unwrap_or_default();
                v.push(e);
                self.levels.insert(i, (k, v));
            }
        }
    }

    #[inline]
    pub fn pop(&mut self) -> Option<E> {
        loop {
            if let Some((_, v)) = self.levels.last_mut() {
                if let Some(e) = v.pop() {
                    return Some(e);
                }
                if let Some((_, v)) = self.levels.pop() {
                    self.spare.push(v);
                }
                continue;
            }
            if self.pending == 0 && self.overflow.is_empty() {
                return None;
            }
            self.advance();
        }
    }

    /// Sorts the next non-empty bucket into levels (rebasing on the overflow when none is left).
    fn advance(&mut self) {
        if self.pending == 0 {
            let rest = std::mem::take(&mut self.overflow);
            let low = rest
                .iter()
                .map(|e| f64::from_bits(e.key_bits()))
                .fold(f64::INFINITY, f64::min);
            self.reset(low);
            for e in rest {
                self.push(e);
            }
            return;
        }
        while self.buckets[self.current].is_empty() {
            self.current += 1;
        }
        let mut next = std::mem::take(&mut self.buckets[self.current]);
        self.pending -= next.len();
        // Stable: equal f keep their push order, so the latest pushed pops first.
        next.sort_by(|a, b| b.key_bits().cmp(&a.key_bits()));
        for e in next.iter().copied() {
            match self.levels.last_mut() {
                Some((k, v)) if *k == e.key_bits() => v.push(e),
                _ => {
                    let mut v = self.spare.pop().unwrap_or_default();
                    v.push(e);
                    self.levels.push((e.key_bits(), v));
                }
            }
        }
        next.clear();
        self.buckets[self.current] = next;
    }

    pub fn capacity_bytes(&self) -> usize {
        let cap: usize = self
            .buckets
            .iter()
            .chain(self.spare.iter())
            .map(Vec::capacity)
            .sum::<usize>()
            + self.levels.iter().map(|(_, v)| v.capacity()).sum::<usize>()
            + self.overflow.capacity();
        cap * std::mem::size_of::<E>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BinaryHeap;

    #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
    struct Rev(std::cmp::Reverse<u64>);
    impl Keyed for Rev {
        fn key_bits(&self) -> u64 {
            (self.0 .0 as f64 / 16.0).to_bits()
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
