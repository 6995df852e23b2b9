//! The open list: a bucket queue over f whose current bucket is kept as levels of equal f, with
//! a heap for what falls below the bucket range.
//!
//! Entries whose f lies in the current bucket go to its levels; other ones are appended to
//! their bucket, which is sorted into levels only when the search reaches it. An entry below
//! the current bucket (weighted or adaptive f is not monotone) moves the cursor down to its
//! bucket, putting the current levels back into theirs; only f below the base and the overflow
//! of a bucket with too many distinct f go to a binary heap. A pop takes the smaller f of the
//! heap and the levels, so pops come in exact f order; among equal f the most recently pushed
//! entry comes first (depth-first among ties, which on grids favours the deeper node just as
//! "larger g first" does, and never changes the cost found). A grid A* frontier holds huge
//! plateaus of equal f: as levels, pushing onto and popping from a plateau are O(1), where a
//! heap pays O(log n) each.
//!
//! Every buffer grows by `try_reserve`: a failed allocation is `OutOfMemory` ("search open
//! list"), never an abort, and a bucket is sorted into levels without a sort's scratch buffer.
use crate::error::Result;
use crate::memory;
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

/// Width of a bucket in f (cell units).
const WIDTH: f64 = 1.0 / 32.0;
/// Buckets above the base; entries beyond wait in `overflow` until the buckets are spent.
const SPAN: usize = 1 << 17;
/// Distinct f values kept as levels in the current bucket; further ones go to the heap.
const MAX_LEVELS: usize = 64;
/// What a failed allocation names.
const WHAT: &str = "search open list";

/// Room for one more item in `v`, fallibly (amortised doubling, as `push` would grow it); the
/// items of capacity it added.
#[inline(always)]
fn room<T>(v: &mut Vec<T>) -> Result<usize> {
    if v.len() < v.capacity() {
        return Ok(0);
    }
    grown(v, |v| memory::reserve(WHAT, v, 1))
}

/// The capacity `grow` adds to `v`.
#[cold]
fn grown<T>(v: &mut Vec<T>, grow: impl FnOnce(&mut Vec<T>) -> Result<()>) -> Result<usize> {
    let before = v.capacity();
    grow(v)?;
    Ok(v.capacity() - before)
}

/// The f value an entry is ordered by, as bits (f >= 0, so bits order like values).
pub(crate) trait Keyed {
    fn key_bits(&self) -> u64;
}

/// A heap entry: lowest f first, then the latest pushed.
#[derive(Debug, Clone, Copy)]
struct Low<E> {
    key: u64,
    seq: u64,
    entry: E,
}

impl<E> PartialEq for Low<E> {
    fn eq(&self, other: &Self) -> bool {
        (self.key, self.seq) == (other.key, other.seq)
    }
}
impl<E> Eq for Low<E> {}
impl<E> PartialOrd for Low<E> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl<E> Ord for Low<E> {
    fn cmp(&self, other: &Self) -> Ordering {
        (Reverse(self.key), self.seq).cmp(&(Reverse(other.key), other.seq))
    }
}

#[derive(Debug)]
pub(crate) struct OpenList<E: Copy + Keyed> {
    base: f64,
    current: usize,
    /// The current bucket: (f bits, entries) by descending f, none empty; the last is the minimum.
    levels: Vec<(u64, Vec<E>)>,
    spare: Vec<Vec<E>>,
    low: BinaryHeap<Low<E>>,
    seq: u64,
    buckets: Vec<Vec<E>>,
    /// Entries of capacity held by the buckets, the levels and the spare vectors (kept as they
    /// grow, so that `capacity_bytes` costs nothing per bucket).
    held: usize,
    /// One past the highest bucket pushed to since the reset: buckets below `current` are empty
    /// (spent), so a reset clears `current..high` and costs what the search pushed, not every
    /// bucket an earlier, longer search allocated.
    high: usize,
    overflow: Vec<E>,
    pending: usize,
    /// Whether the levels hold bucket `current` (else it waits in `buckets`, unsorted).
    loaded: bool,
}

impl<E: Copy + Keyed> Default for OpenList<E> {
    fn default() -> Self {
        Self {
            base: 0.0,
            current: 0,
            levels: Vec::new(),
            spare: Vec::new(),
            low: BinaryHeap::new(),
            seq: 0,
            buckets: Vec::new(),
            held: 0,
            high: 0,
            overflow: Vec::new(),
            pending: 0,
            loaded: true,
        }
    }
}

impl<E: Copy + Keyed> OpenList<E> {
    /// Empties the list; f values from `base` on are bucketed.
    pub fn reset(&mut self, base: f64) {
        // The spare vectors come from the levels, which `spare` had room for (`take_spare`).
        while let Some((_, mut v)) = self.levels.pop() {
            v.clear();
            self.spare.push(v);
        }
        let high = self.high.min(self.buckets.len());
        for b in &mut self.buckets[self.current.min(high)..high] {
            b.clear();
        }
        self.high = 0;
        self.low.clear();
        self.overflow.clear();
        self.base = base;
        self.current = 0;
        self.pending = 0;
        self.loaded = true;
    }

    #[inline]
    pub fn push(&mut self, e: E) -> Result<()> {
        let offset = (f64::from_bits(e.key_bits()) - self.base) * (1.0 / WIDTH);
        if offset >= self.current as f64 {
            let b = offset as usize;
            if b == self.current && self.loaded {
                self.push_current(e)
            } else if b >= SPAN {
                room(&mut self.overflow)?;
                self.overflow.push(e);
                Ok(())
            } else {
                self.push_bucket(b, e)
            }
        } else if offset >= 0.0 {
            self.unload()?;
            self.current = offset as usize;
            self.push_bucket(self.current, e)
        } else {
            // Below the base (or NaN).
            self.push_low(e)
        }
    }

    /// Makes `buckets[b]` exist, fallibly.
    fn bucket(&mut self, b: usize) -> Result<&mut Vec<E>> {
        if b >= self.buckets.len() {
            let more = b + 1 - self.buckets.len();
            memory::reserve(WHAT, &mut self.buckets, more)?;
            self.buckets.resize_with(b + 1, Vec::new);
        }
        Ok(&mut self.buckets[b])
    }

    #[inline]
    fn push_bucket(&mut self, b: usize, e: E) -> Result<()> {
        let v = self.bucket(b)?;
        let more = room(v)?;
        v.push(e);
        self.held += more;
        self.pending += 1;
        self.high = self.high.max(b + 1);
        Ok(())
    }

    /// Puts the levels back into the current bucket (equal f keep their push order).
    fn unload(&mut self) -> Result<()> {
        if !self.loaded {
            return Ok(());
        }
        let held: usize = self.levels.iter().map(|(_, v)| v.len()).sum();
        let v = self.bucket(self.current)?;
        self.held += grown(v, |v| memory::reserve(WHAT, v, held))?;
        self.loaded = false;
        self.high = self.high.max(self.current + 1);
        while let Some((_, mut v)) = self.levels.pop() {
            self.pending += v.len();
            self.buckets[self.current].append(&mut v);
            self.spare.push(v);
        }
        Ok(())
    }

    #[inline]
    fn push_low(&mut self, entry: E) -> Result<()> {
        if self.low.len() == self.low.capacity() {
            self.low
                .try_reserve(1)
                .map_err(|_| memory::out_of_memory::<Low<E>>(WHAT, self.low.len() + 1))?;
        }
        self.seq += 1;
        self.low.push(Low {
            key: entry.key_bits(),
            seq: self.seq,
            entry,
        });
        Ok(())
    }

    /// A vector for a new level, with room for one entry: a spare one, or a new one (with a
    /// place kept for it in `spare`, where it goes when the level empties).
    fn take_spare(&mut self) -> Result<Vec<E>> {
        let mut v = match self.spare.pop() {
            Some(v) => v,
            None => {
                memory::reserve(WHAT, &mut self.spare, self.levels.len() + 1)?;
                Vec::new()
            }
        };
        self.held += room(&mut v)?;
        Ok(v)
    }

    #[inline]
    fn push_current(&mut self, e: E) -> Result<()> {
        let k = e.key_bits();
        if let Some((last, v)) = self.levels.last_mut() {
            if *last == k {
                let more = room(v)?;
                v.push(e);
                self.held += more;
                return Ok(());
            }
        }
        let i = self.levels.partition_point(|(lk, _)| *lk > k);
        let full = self.levels.len() >= MAX_LEVELS;
        match self.levels.get_mut(i) {
            Some((lk, v)) if *lk == k => {
                let more = room(v)?;
                v.push(e);
                self.held += more;
            }
            _ if full => self.push_low(e)?,
            _ => {
                room(&mut self.levels)?;
                let mut v = self.take_spare()?;
                v.push(e);
                self.levels.insert(i, (k, v));
            }
        }
        Ok(())
    }

    #[inline]
    pub fn pop(&mut self) -> Result<Option<E>> {
        loop {
            let level = self.levels.last().map(|(k, _)| *k);
            let low = self.low.peek().map(|l| l.key);
            match (level, low) {
                (Some(k), Some(l)) if l < k => return Ok(self.low.pop().map(|l| l.entry)),
                (Some(_), _) => return Ok(self.pop_level()),
                // A bucket still waiting may hold lower f than the heap.
                (None, Some(_)) if self.pending > 0 => self.advance()?,
                (None, Some(_)) => return Ok(self.low.pop().map(|l| l.entry)),
                (None, None) => {
                    if self.pending == 0 && self.overflow.is_empty() {
                        return Ok(None);
                    }
                    self.advance()?;
                }
            }
        }
    }

    /// Pops the latest entry of the lowest level, dropping the level when it empties.
    #[inline]
    fn pop_level(&mut self) -> Option<E> {
        let (_, v) = self.levels.last_mut()?;
        let e = v.pop();
        if v.is_empty() {
            if let Some((_, v)) = self.levels.pop() {
                self.spare.push(v);
            }
        }
        e
    }

    /// Sorts the next non-empty bucket into levels (rebasing on the overflow when none is left):
    /// its `MAX_LEVELS` highest distinct f become levels, by descending f, each holding its
    /// entries in push order (so the latest pushed pops first); the other entries go to the heap
    /// in push order, which pops them as a stable sort by f would have pushed them (the heap
    /// orders by f, then push number). No sort, so no scratch buffer to allocate.
    fn advance(&mut self) -> Result<()> {
        if self.pending == 0 {
            let rest = std::mem::take(&mut self.overflow);
            let low = rest
                .iter()
                .map(|e| f64::from_bits(e.key_bits()))
                .fold(f64::INFINITY, f64::min);
            self.reset(low);
            for e in rest {
                self.push(e)?;
            }
            return Ok(());
        }
        if self.loaded {
            self.current += 1;
        }
        self.loaded = true;
        while self.buckets[self.current].is_empty() {
            self.current += 1;
        }
        let mut next = std::mem::take(&mut self.buckets[self.current]);
        self.pending -= next.len();
        let mut top = [0u64; MAX_LEVELS];
        let mut distinct = 0usize;
        for e in &next {
            let k = e.key_bits();
            let i = top[..distinct].partition_point(|&t| t > k);
            if (i < distinct && top[i] == k) || i == MAX_LEVELS {
                continue;
            }
            distinct = (distinct + 1).min(MAX_LEVELS);
            top.copy_within(i..distinct - 1, i + 1);
            top[i] = k;
        }
        memory::reserve(WHAT, &mut self.levels, distinct)?;
        for &k in &top[..distinct] {
            let v = self.take_spare()?;
            self.levels.push((k, v));
        }
        for e in next.iter().copied() {
            let k = e.key_bits();
            let i = top[..distinct].partition_point(|&t| t > k);
            if i < distinct && top[i] == k {
                let v = &mut self.levels[i].1;
                let more = room(v)?;
                v.push(e);
                self.held += more;
            } else {
                self.push_low(e)?;
            }
        }
        next.clear();
        self.buckets[self.current] = next;
        Ok(())
    }

    pub fn capacity_bytes(&self) -> usize {
        (self.held + self.overflow.capacity()) * std::mem::size_of::<E>()
            + self.low.capacity() * std::mem::size_of::<Low<E>>()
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

    /// Keys 1/4096 apart: far more distinct f per bucket than MAX_LEVELS, and decreasing runs
    /// (as weighted and adaptive f produce).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
    struct Fine(std::cmp::Reverse<u64>);
    impl Keyed for Fine {
        fn key_bits(&self) -> u64 {
            (self.0 .0 as f64 / 4096.0).to_bits()
        }
    }

    #[test]
    fn many_distinct_and_falling_keys_pop_in_order() {
        let mut x = 11u64;
        let mut list: OpenList<Fine> = OpenList::default();
        let mut reference = BinaryHeap::new();
        list.reset(0.0);
        let mut floor = 100_000u64;
        for round in 0..50_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            if round % 4 != 3 {
                let k = if x.is_multiple_of(3) {
                    floor.saturating_sub(x % 5000)
                } else {
                    floor + x % 3000
                };
                list.push(Fine(std::cmp::Reverse(k))).unwrap();
                reference.push(Fine(std::cmp::Reverse(k)));
            } else {
                let (a, b) = (list.pop().unwrap(), reference.pop());
                assert_eq!(a, b);
                if let Some(Fine(std::cmp::Reverse(k))) = a {
                    floor = k;
                }
            }
        }
        while let Some(b) = reference.pop() {
            assert_eq!(list.pop().unwrap(), Some(b));
        }
        assert_eq!(list.pop().unwrap(), None);
    }

    /// An entry with its key (in 1/4096 cell units: up to 128 distinct keys per bucket) and the
    /// order it was pushed in.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    struct Tagged {
        key: u64,
        id: u64,
    }
    impl Keyed for Tagged {
        fn key_bits(&self) -> u64 {
            (self.key as f64 / 4096.0).to_bits()
        }
    }

    /// Ties pop latest pushed first, exactly as a heap on (lowest key, highest push number),
    /// through falling keys (the cursor moving down), plateaus and buckets with many keys.
    #[test]
    fn ties_pop_latest_first_like_a_reference_heap() {
        for seed in 1..6u64 {
            let mut x = seed;
            let mut next = move || {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                x
            };
            let mut list: OpenList<Tagged> = OpenList::default();
            let mut reference = BinaryHeap::new();
            list.reset(1.0);
            let mut floor = 6400u64;
            for id in 0..60_000u64 {
                if next() % 3 != 0 {
                    let key = match next() % 8 {
                        0 => floor.saturating_sub(next() % 400),
                        1 => floor,
                        2 => next() % 5000,
                        _ => floor + next() % (200 * seed),
                    };
                    list.push(Tagged { key, id }).unwrap();
                    reference.push((std::cmp::Reverse(key), id));
                } else {
                    let want = reference
                        .pop()
                        .map(|(std::cmp::Reverse(key), id)| Tagged { key, id });
                    assert_eq!(list.pop().unwrap(), want, "seed {seed}");
                    if let Some(t) = want {
                        floor = t.key;
                    }
                }
            }
            assert_eq!(list.capacity_bytes(), summed(&list), "seed {seed}");
            while let Some((std::cmp::Reverse(key), id)) = reference.pop() {
                assert_eq!(list.pop().unwrap(), Some(Tagged { key, id }));
            }
            assert_eq!(list.pop().unwrap(), None);
            assert_eq!(list.capacity_bytes(), summed(&list), "seed {seed}");
        }
    }

    /// The bytes the list holds, summed over every vector.
    fn summed<E: Copy + Keyed>(list: &OpenList<E>) -> usize {
        let cap: usize = list
            .buckets
            .iter()
            .chain(list.spare.iter())
            .chain(list.levels.iter().map(|(_, v)| v))
            .map(Vec::capacity)
            .sum::<usize>()
            + list.overflow.capacity();
        cap * std::mem::size_of::<E>() + list.low.capacity() * std::mem::size_of::<Low<E>>()
    }

    /// A reset empties the list even when buckets far above the last pop still hold entries
    /// (it clears only the buckets pushed to since the previous reset).
    #[test]
    fn a_reset_after_a_long_search_leaves_nothing() {
        let mut list: OpenList<Rev> = OpenList::default();
        for round in 0..3u64 {
            list.reset(0.0);
            for k in 0..5000u64 {
                list.push(Rev(std::cmp::Reverse(k * 16 + round))).unwrap();
            }
            for k in 0..10u64 {
                assert_eq!(
                    list.pop().unwrap(),
                    Some(Rev(std::cmp::Reverse(k * 16 + round)))
                );
            }
        }
        list.reset(0.0);
        list.push(Rev(std::cmp::Reverse(3))).unwrap();
        assert_eq!(list.pop().unwrap(), Some(Rev(std::cmp::Reverse(3))));
        assert_eq!(list.pop().unwrap(), None);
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
                list.push(Rev(std::cmp::Reverse(k))).unwrap();
                reference.push(Rev(std::cmp::Reverse(k)));
            } else {
                let (a, b) = (list.pop().unwrap(), reference.pop());
                assert_eq!(a, b);
                if let Some(Rev(std::cmp::Reverse(k))) = a {
                    floor = k;
                }
            }
        }
        while let Some(b) = reference.pop() {
            assert_eq!(list.pop().unwrap(), Some(b));
        }
        assert_eq!(list.pop().unwrap(), None);
    }
}
