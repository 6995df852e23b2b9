//! D* Lite (Koenig & Likhachev, AAAI 2002, Fig. 4, the optimised version): incremental
//! replanning as cells change and the start moves, 2D and 3D, on occupancy and cost grids
//! (issue 22). The search runs backwards from the goal, so `g(s)` is the cost from `s` to the
//! goal; a repair re-expands only the cells whose cost to go the changes touched. Keys are
//! `[min(g, rhs) + h(start, s) + km; min(g, rhs)]` with the key modifier `km` raised by
//! `h(last, start)` whenever the start has moved since the keys were last computed.
//!
//! Moves are those of `astar` (the same `MoveSet`, corner rule and connectivity, priced as
//! `MoveCosts` prices them), so a plan's cost equals a fresh search's. With a radius r > 0 the
//! search runs on the exact inflation of `grid::clearance::inflate_to_squares`, kept by a count
//! per cell of the obstacle squares closer than r to its centre and repaired around each
//! changed cell only (the theorem at `search::radius` then gives the clearance of the path).
use super::astar::SearchOutcome;
use super::neighborhood::{moves_with, MoveSet};
use super::status::SearchStatus;
use crate::error::{CoreError, Result};
use crate::grid::clearance::below_square;
use crate::grid::cost::MAX_COST;
use crate::grid::{Connectivity, CostGrid, CostModel, OccupancyGrid};
use crate::interrupt::Interrupt;
use crate::invalid;
use crate::memory;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::Instant;

/// What a replanner is built with; `Default` is every neighbour, no corner cutting, radius 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReplanOptions {
    /// None is every neighbour (8 in 2D, 26 in 3D).
    pub connectivity: Option<Connectivity>,
    pub corner_cutting: bool,
    /// Clearance in cells (needs `corner_cutting = false`, as `RadiusGrid`).
    pub radius: f64,
}

/// Work counters: of the last plan's repair and over the replanner's life.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReplanStats {
    pub last_expanded: u64,
    pub last_elapsed_s: f64,
    pub total_expanded: u64,
    pub total_elapsed_s: f64,
    pub plans: u64,
}

/// Cells per page of search records: records are allocated a page at a time where the search
/// goes, so a local repair on a large 3D map touches little memory.
const PAGE_BITS: u32 = 12;
const ABSENT: u32 = u32::MAX;

/// A cell's search record: its cost to go `g`, its one-step look-ahead `rhs`, and the stamp of
/// its live queue entry (0: not queued).
#[derive(Debug, Clone, Copy)]
struct Record {
    g: f64,
    rhs: f64,
    stamp: u64,
}

const FRESH: Record = Record {
    g: f64::INFINITY,
    rhs: f64::INFINITY,
    stamp: 0,
};

/// Records by storage index, paged.
#[derive(Debug, Default)]
struct Records {
    table: Vec<u32>,
    pages: Vec<Vec<Record>>,
}

impl Records {
    fn new(cells: usize) -> Result<Self> {
        Ok(Self {
            table: memory::filled("replanner pages", (cells >> PAGE_BITS) + 1, ABSENT)?,
            pages: Vec::new(),
        })
    }

    #[inline]
    fn get(&self, idx: usize) -> Record {
        match self.table[idx >> PAGE_BITS] {
            ABSENT => FRESH,
            p => self.pages[p as usize][idx & ((1 << PAGE_BITS) - 1)],
        }
    }

    #[inline]
    fn get_mut(&mut self, idx: usize) -> Result<&mut Record> {
        let page = idx >> PAGE_BITS;
        if self.table[page] == ABSENT {
            memory::reserve("replanner records", &mut self.pages, 1)?;
            self.pages
                .push(memory::filled("replanner records", 1 << PAGE_BITS, FRESH)?);
            self.table[page] = (self.pages.len() - 1) as u32;
        }
        Ok(&mut self.pages[self.table[page] as usize][idx & ((1 << PAGE_BITS) - 1)])
    }

    fn clear(&mut self) {
        self.table.fill(ABSENT);
        self.pages.clear();
    }

    fn bytes(&self) -> usize {
        self.table.len() * 4 + self.pages.len() * (std::mem::size_of::<Record>() << PAGE_BITS)
    }
}

/// A queue entry: the key (k1, k2), the cell and the stamp that makes it live. The queue is a
/// binary heap with lazy deletion: an entry whose stamp differs from its cell's is stale.
#[derive(Debug, Clone, Copy)]
struct Entry {
    k1: f64,
    k2: f64,
    idx: usize,
    stamp: u64,
}

impl Entry {
    fn key(&self) -> (f64, f64) {
        (self.k1, self.k2)
    }
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    /// Reversed, so that `BinaryHeap` pops the least key.
    fn cmp(&self, other: &Self) -> Ordering {
        key_cmp(other.key(), self.key())
    }
}

/// The lexicographic order of keys.
#[inline]
fn key_cmp(a: (f64, f64), b: (f64, f64)) -> Ordering {
    a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1))
}

/// Relative slack of the stopping test: rounding in the sums of k1 (costs, h and km added in
/// different orders) is far below it.
const KEY_SLACK: f64 = 1e-10;

/// D* Lite's stopping test on the least queued key `top` and the start's key: `top` is not
/// below it. In exact arithmetic a cell on an optimal path ties the start's k1 (h is exact on
/// open ground) and is expanded before the start by its smaller k2; rounding can lift such a
/// k1 a few ulps above the start's, so every k1 within `KEY_SLACK` of the start's is expanded
/// (the cells exact arithmetic expands, and those rounding put beside them).
#[inline]
fn settled(top: (f64, f64), start: (f64, f64)) -> bool {
    if start.0.is_finite() {
        top.0 > start.0 + KEY_SLACK * start.0.abs()
    } else {
        key_cmp(top, start) != Ordering::Less
    }
}

/// How moves are priced: their length, or a cost model over the cells' costs (padded storage,
/// `inf` = blocked), as `MoveCosts`.
#[derive(Debug)]
enum Pricing {
    Length,
    Cells(Vec<f64>, CostModel),
}

impl Pricing {
    #[inline]
    fn edge(&self, len: f64, from: usize, to: usize) -> f64 {
        match self {
            Pricing::Length => len,
            Pricing::Cells(c, model) => model.step_cost(len, c[from], c[to]),
        }
    }
}

/// The exact inflation kept up to date: for each cell the number of blocked squares closer than
/// r to its centre (`near`), the offsets at which a blocked square is that close (`reach`), and
/// the true obstacles (`walls`).
#[derive(Debug)]
struct Inflation {
    radius: f64,
    walls: Vec<u8>,
    near: Vec<u32>,
    reach: Vec<[i32; 3]>,
}

/// D* Lite's state on one map: the map (its true cells, its costs, its inflation), the search
/// records and queue, the start, the goal and the key modifier.
#[derive(Debug)]
pub struct DStarLite {
    ndim: usize,
    dims: [usize; 3],
    pad: [usize; 3],
    padded: [usize; 3],
    /// The grid the search runs on (the inflation with a radius), padded, 1 = blocked.
    planning: Vec<u8>,
    inflation: Option<Inflation>,
    pricing: Pricing,
    /// The heuristic's factor: 1 for lengths, the least cost met so far on a cost grid.
    scale: f64,
    connectivity: Connectivity,
    moves: MoveSet,
    records: Records,
    queue: BinaryHeap<Entry>,
    live: usize,
    next_stamp: u64,
    start: usize,
    last: usize,
    goal: usize,
    km: f64,
    pending_expanded: u64,
    pending_generated: u64,
    pending_s: f64,
    stats: ReplanStats,
    /// A call failed half-way: the search state must be rebuilt (`recover`).
    stale: bool,
}

impl DStarLite {
    /// A replanner on an occupancy grid (moves cost their length).
    pub fn new(
        grid: &OccupancyGrid,
        start: &[i64],
        goal: &[i64],
        options: &ReplanOptions,
        stop: &Interrupt,
    ) -> Result<Self> {
        Self::build(grid, Pricing::Length, 1.0, start, goal, options, stop)
    }

    /// A replanner on a cost grid; every finite cost must be > 0 (D* Lite assumes positive
    /// move costs: with zero-cost moves a repair can leave a cycle of cells supporting each
    /// other's stale cost).
    pub fn with_costs(
        costs: &CostGrid,
        model: CostModel,
        start: &[i64],
        goal: &[i64],
        options: &ReplanOptions,
        stop: &Interrupt,
    ) -> Result<Self> {
        if costs.min_cost() == 0.0 {
            return Err(invalid!(
                "grid: the replanner needs every finite cost > 0 (D* Lite assumes positive move \
                 costs), got a cell costing 0"
            ));
        }
        let scale = if costs.min_cost().is_finite() {
            costs.min_cost()
        } else {
            1.0
        };
        let values = memory::collect(
            "replanner costs",
            costs.costs().len(),
            costs.costs().iter().copied(),
        )?;
        Self::build(
            costs.occupancy(),
            Pricing::Cells(values, model),
            scale,
            start,
            goal,
            options,
            stop,
        )
    }

    fn build(
        grid: &OccupancyGrid,
        pricing: Pricing,
        scale: f64,
        start: &[i64],
        goal: &[i64],
        options: &ReplanOptions,
        stop: &Interrupt,
    ) -> Result<Self> {
        super::radius::check_radius(options.radius, options.corner_cutting)?;
        let connectivity = match options.connectivity {
            None => Connectivity::full(grid.ndim()),
            Some(c) => Connectivity::from_count(c.count(), grid.ndim())?,
        };
        let cells = grid.cells();
        let mut me = Self {
            ndim: grid.ndim(),
            dims: grid.dims(),
            pad: grid.pad(),
            padded: grid.padded_dims(),
            planning: memory::collect("replanner grid", cells.len(), cells.iter().copied())?,
            inflation: None,
            pricing,
            scale,
            connectivity,
            moves: moves_with(grid, options.corner_cutting, connectivity),
            records: Records::new(cells.len())?,
            queue: BinaryHeap::new(),
            live: 0,
            next_stamp: 1,
            start: 0,
            last: 0,
            goal: 0,
            km: 0.0,
            pending_expanded: 0,
            pending_generated: 0,
            pending_s: 0.0,
            stats: ReplanStats::default(),
            stale: false,
        };
        if options.radius > 0.0 {
            let walls = std::mem::take(&mut me.planning);
            me.inflate(options.radius, walls, stop)?;
        }
        me.start = me.end_cell("start", start)?;
        me.last = me.start;
        me.goal = me.end_cell("goal", goal)?;
        me.restart()?;
        Ok(me)
    }

    pub fn ndim(&self) -> usize {
        self.ndim
    }

    /// The logical shape.
    pub fn shape(&self) -> &[usize] {
        &self.dims[..self.ndim]
    }

    pub fn stats(&self) -> ReplanStats {
        self.stats
    }

    /// The start and the goal cells (z = 0 in 2D).
    pub fn ends(&self) -> ([usize; 3], [usize; 3]) {
        (self.cell_of(self.start), self.cell_of(self.goal))
    }

    /// The radius the plans keep.
    pub fn radius(&self) -> f64 {
        self.inflation.as_ref().map_or(0.0, |i| i.radius)
    }

    /// Bytes held: the grid copies and the search records and queue.
    pub fn memory_bytes(&self) -> usize {
        let costs = match &self.pricing {
            Pricing::Cells(c, _) => c.len() * 8,
            Pricing::Length => 0,
        };
        let inflation = self
            .inflation
            .as_ref()
            .map_or(0, |i| i.walls.len() + i.near.len() * 4);
        self.planning.len()
            + costs
            + inflation
            + self.records.bytes()
            + self.queue.capacity() * std::mem::size_of::<Entry>()
    }

    /// The true obstacles now (not the inflation) as an occupancy grid: what a plan's
    /// clearance is measured against.
    pub fn walls(&self) -> Result<OccupancyGrid> {
        let walls = self.walls_ref();
        let ny = self.dims[1];
        OccupancyGrid::from_lines(self.shape(), |i, line| {
            let (x, y) = if self.ndim == 2 {
                (i, 0)
            } else {
                (i / ny, i % ny)
            };
            let at = self.index([x, y, 0]);
            line.copy_from_slice(&walls[at..at + line.len()]);
        })
    }

    #[inline]
    fn index(&self, p: [usize; 3]) -> usize {
        ((p[0] + self.pad[0]) * self.padded[1] + p[1] + self.pad[1]) * self.padded[2]
            + p[2]
            + self.pad[2]
    }

    #[inline]
    fn padded_coords(&self, idx: usize) -> [usize; 3] {
        let (xy, z) = (idx / self.padded[2], idx % self.padded[2]);
        [xy / self.padded[1], xy % self.padded[1], z]
    }

    fn cell_of(&self, idx: usize) -> [usize; 3] {
        let q = self.padded_coords(idx);
        std::array::from_fn(|k| q[k] - self.pad[k])
    }

    /// The storage index of the in-bounds cell `p` named `what`.
    fn in_bounds(&self, what: &str, p: &[i64]) -> Result<usize> {
        if p.len() != self.ndim {
            return Err(invalid!(
                "{what}: expected {} coordinates for a {}D grid, got {}",
                self.ndim,
                self.ndim,
                p.len()
            ));
        }
        let mut q = [0usize; 3];
        for k in 0..self.ndim {
            if p[k] < 0 || p[k] as u64 >= self.dims[k] as u64 {
                return Err(CoreError::OutOfBounds(format!(
                    "{what}: {} must be in 0..{}, got {} ({p:?} is outside the grid of shape {:?})",
                    ["x", "y", "z"][k],
                    self.dims[k] - 1,
                    p[k],
                    self.shape()
                )));
            }
            q[k] = p[k] as usize;
        }
        Ok(self.index(q))
    }

    /// The storage index of the cell `p` named `what`, which must be free on the planning grid.
    fn end_cell(&self, what: &str, p: &[i64]) -> Result<usize> {
        let idx = self.in_bounds(what, p)?;
        if self.planning[idx] != 0 {
            let r = self.radius();
            return Err(
                if r > 0.0 && self.inflation.as_ref().is_some_and(|i| i.walls[idx] == 0) {
                    invalid!(
                    "{what}: cell {p:?} is closer than radius {r} to an obstacle or the grid's \
                     border; pick a cell with clearance >= radius or a smaller radius"
                )
                } else {
                    invalid!("{what}: cell {p:?} is blocked; it must be a free cell")
                },
            );
        }
        Ok(idx)
    }

    /// The heuristic from the start to `idx`: the connectivity's empty-grid distance times the
    /// least cost (consistent, and a metric, so `km` keeps the keys lower bounds).
    #[inline]
    fn h(&self, a: usize, b: usize) -> f64 {
        let (p, q) = (self.padded_coords(a), self.padded_coords(b));
        let d = std::array::from_fn(|k| p[k].abs_diff(q[k]) as f64);
        self.scale * self.connectivity.distance(d)
    }

    #[inline]
    fn key(&self, idx: usize, r: Record) -> (f64, f64) {
        let m = r.g.min(r.rhs);
        (m + self.h(self.start, idx) + self.km, m)
    }

    /// Clears the search and seeds it at the goal (D* Lite's Initialize).
    fn restart(&mut self) -> Result<()> {
        self.records.clear();
        self.queue.clear();
        self.live = 0;
        self.km = 0.0;
        self.last = self.start;
        self.records.get_mut(self.goal)?.rhs = 0.0;
        self.update_vertex(self.goal)
    }

    /// Queues `idx` with its key if it is locally inconsistent, dequeues it otherwise.
    fn update_vertex(&mut self, idx: usize) -> Result<()> {
        let r = self.records.get(idx);
        if r.g != r.rhs {
            let (k1, k2) = self.key(idx, r);
            let stamp = self.next_stamp;
            self.next_stamp += 1;
            if r.stamp == 0 {
                self.live += 1;
            }
            self.records.get_mut(idx)?.stamp = stamp;
            if self.queue.len() == self.queue.capacity() {
                let n = self.queue.len() + 1;
                self.queue
                    .try_reserve(n)
                    .map_err(|_| memory::out_of_memory::<Entry>("replanner queue", 2 * n))?;
            }
            self.queue.push(Entry { k1, k2, idx, stamp });
            self.pending_generated += 1;
        } else if r.stamp != 0 {
            self.live -= 1;
            self.records.get_mut(idx)?.stamp = 0;
        }
        if self.queue.len() > 4 * self.live + 4096 {
            self.compact();
        }
        Ok(())
    }

    /// Drops the stale entries.
    fn compact(&mut self) {
        let entries = std::mem::take(&mut self.queue).into_vec();
        let records = &self.records;
        let kept: Vec<Entry> = entries
            .into_iter()
            .filter(|e| records.get(e.idx).stamp == e.stamp)
            .collect();
        self.queue = BinaryHeap::from(kept);
    }

    /// Recomputes every live entry's key (the heuristic's scale changed): the keys are then
    /// exact for the current start, as after a restart, with the search's values kept.
    fn rekey(&mut self) {
        self.km = 0.0;
        self.last = self.start;
        let entries = std::mem::take(&mut self.queue).into_vec();
        let kept: Vec<Entry> = entries
            .into_iter()
            .filter_map(|e| {
                let r = self.records.get(e.idx);
                (r.stamp == e.stamp).then(|| {
                    let (k1, k2) = self.key(e.idx, r);
                    Entry { k1, k2, ..e }
                })
            })
            .collect();
        self.queue = BinaryHeap::from(kept);
    }

    /// The least live entry, dropping stale ones on the way.
    fn top(&mut self) -> Option<Entry> {
        while let Some(&e) = self.queue.peek() {
            if self.records.get(e.idx).stamp == e.stamp {
                return Some(e);
            }
            self.queue.pop();
        }
        None
    }

    /// The best successor of `idx` and `rhs(idx)`: the least move cost plus cost to go.
    #[inline]
    fn best_successor(&self, idx: usize) -> (f64, usize) {
        if self.planning[idx] != 0 {
            return (f64::INFINITY, idx);
        }
        let mut bits = self.moves.legal(&self.planning, idx);
        let mut best = (f64::INFINITY, idx);
        while bits != 0 {
            let dir = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let m = &self.moves.moves[dir];
            let next = idx.wrapping_add_signed(m.offset);
            let via = self.pricing.edge(m.cost, idx, next) + self.records.get(next).g;
            if via < best.0 {
                best = (via, next);
            }
        }
        best
    }

    /// Raises `km` by how far the start moved since the keys were computed (D* Lite, Fig. 4).
    fn sync_start(&mut self) {
        if self.start != self.last {
            self.km += self.h(self.last, self.start);
            self.last = self.start;
        }
    }

    /// D* Lite's ComputeShortestPath: expands until the start is consistent and no key is below
    /// its own. Returns the expansions.
    fn compute(&mut self, stop: &Interrupt) -> Result<u64> {
        let mut expanded = 0u64;
        while let Some(top) = self.top() {
            let s = self.records.get(self.start);
            if settled(top.key(), self.key(self.start, s)) && s.rhs <= s.g {
                break;
            }
            expanded += 1;
            stop.tick(expanded)?;
            let u = top.idx;
            let r = self.records.get(u);
            let fresh = self.key(u, r);
            self.queue.pop();
            if key_cmp(top.key(), fresh) == Ordering::Less {
                let stamp = self.next_stamp;
                self.next_stamp += 1;
                self.records.get_mut(u)?.stamp = stamp;
                self.queue.push(Entry {
                    k1: fresh.0,
                    k2: fresh.1,
                    idx: u,
                    stamp,
                });
                continue;
            }
            self.live -= 1;
            self.records.get_mut(u)?.stamp = 0;
            let free = self.planning[u] == 0;
            let mut bits = if free {
                self.moves.legal(&self.planning, u)
            } else {
                0
            };
            if r.g > r.rhs {
                self.records.get_mut(u)?.g = r.rhs;
                while bits != 0 {
                    let dir = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    let m = &self.moves.moves[dir];
                    let s = u.wrapping_add_signed(m.offset);
                    if s != self.goal {
                        let via = self.pricing.edge(m.cost, s, u) + r.rhs;
                        let rec = self.records.get_mut(s)?;
                        if via < rec.rhs {
                            rec.rhs = via;
                        }
                    }
                    self.update_vertex(s)?;
                }
            } else {
                self.records.get_mut(u)?.g = f64::INFINITY;
                while bits != 0 {
                    let dir = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    let m = &self.moves.moves[dir];
                    let s = u.wrapping_add_signed(m.offset);
                    if s != self.goal
                        && self.records.get(s).rhs == self.pricing.edge(m.cost, s, u) + r.g
                    {
                        let (rhs, _) = self.best_successor(s);
                        self.records.get_mut(s)?.rhs = rhs;
                    }
                    self.update_vertex(s)?;
                }
                self.update_vertex(u)?;
            }
        }
        Ok(expanded)
    }

    /// The plan from the current start: repairs the search, then follows the least move cost
    /// plus cost to go from the start (D* Lite's Main), summing the moves' costs. The outcome's
    /// `expanded`, `generated` and `elapsed_s` are the repair's since the previous plan
    /// (updates included); with it, which end ("start" or "goal") is blocked on the current map
    /// when that is why there is no path.
    pub fn plan(&mut self, stop: &Interrupt) -> Result<(SearchOutcome, Option<&'static str>)> {
        let clock = Instant::now();
        self.recover(stop)?;
        let blocked_end = if self.planning[self.start] != 0 {
            Some("start")
        } else if self.planning[self.goal] != 0 {
            Some("goal")
        } else {
            None
        };
        let mut expanded = 0;
        let (mut path, mut cost, mut status) = (Vec::new(), f64::INFINITY, SearchStatus::NoPath);
        if blocked_end.is_none() {
            self.sync_start();
            self.stale = true;
            expanded = self.compute(stop)?;
            self.stale = false;
            if self.records.get(self.start).rhs.is_finite() {
                (path, cost) = self.trace()?;
                status = SearchStatus::Found;
            }
        }
        let elapsed_s = self.pending_s + clock.elapsed().as_secs_f64();
        let expanded = self.pending_expanded + expanded;
        let out = SearchOutcome {
            status,
            path,
            cost,
            expanded,
            generated: self.pending_generated,
            elapsed_s,
            fallback_used: false,
            memory_bytes: self.memory_bytes(),
        };
        self.stats.last_expanded = expanded;
        self.stats.last_elapsed_s = elapsed_s;
        self.stats.total_expanded += expanded;
        self.stats.total_elapsed_s += elapsed_s;
        self.stats.plans += 1;
        self.pending_expanded = 0;
        self.pending_generated = 0;
        self.pending_s = 0.0;
        Ok((out, blocked_end))
    }

    /// The path by the least move cost plus cost to go, and its cost summed start to goal.
    fn trace(&self) -> Result<(Vec<[usize; 3]>, f64)> {
        let mut path = Vec::new();
        let mut cur = self.start;
        let mut cost = 0.0;
        let mut ahead = self.records.get(cur).rhs;
        memory::push("path", &mut path, self.cell_of(cur))?;
        while cur != self.goal {
            let (_, next) = self.best_successor(cur);
            let g_next = self.records.get(next).g;
            // Costs to go fall strictly along the path; only rounding (a move cost below the
            // precision of the cost to go) could stop them, and then the path is refused.
            if next == cur || g_next >= ahead || path.len() > self.planning.len() {
                return Err(invalid!(
                    "costs: a move cost is below the rounding of the path's cost (costs spanning \
                     more than 15 orders of magnitude); rescale the costs"
                ));
            }
            let d: [i32; 3] = {
                let (a, b) = (self.padded_coords(cur), self.padded_coords(next));
                std::array::from_fn(|k| b[k] as i32 - a[k] as i32)
            };
            let len = crate::grid::cost::move_length(d.iter().filter(|&&v| v != 0).count());
            cost += self.pricing.edge(len, cur, next);
            ahead = g_next;
            cur = next;
            memory::push("path", &mut path, self.cell_of(cur))?;
        }
        Ok((path, cost))
    }

    /// Moves the start to the free cell `p` (the vehicle flew there); the key modifier takes it
    /// into account at the next repair.
    pub fn move_to(&mut self, p: &[i64]) -> Result<()> {
        self.start = self.end_cell("cell", p)?;
        Ok(())
    }

    /// A new goal: the search starts afresh (D* Lite's values are costs to this goal).
    pub fn set_goal(&mut self, p: &[i64]) -> Result<()> {
        let clock = Instant::now();
        self.goal = self.end_cell("cell", p)?;
        self.stale = true;
        self.restart()?;
        self.stale = false;
        self.pending_s += clock.elapsed().as_secs_f64();
        Ok(())
    }

    /// Changes many cells at once: `values[i]` is the new blocked flag (nonzero = blocked) of
    /// `cells[i]` on an occupancy grid, its new cost (`inf` = blocked, > 0) on a cost grid.
    /// Everything is checked before anything changes; a later entry for a cell wins. With a
    /// radius the inflation is repaired around the changed cells only. The work is bounded by
    /// the cells given (times the radius' window), so it is not interrupted.
    pub fn update(&mut self, cells: &[Vec<i64>], values: &[f64], stop: &Interrupt) -> Result<()> {
        let clock = Instant::now();
        if cells.len() != values.len() {
            return Err(invalid!(
                "values: {} values for {} cells; give one value per cell",
                values.len(),
                cells.len()
            ));
        }
        let costs = matches!(self.pricing, Pricing::Cells(..));
        let mut targets = memory::with_capacity("replanner update", cells.len())?;
        for (p, &v) in cells.iter().zip(values) {
            let idx = self.in_bounds("cells", p)?;
            if v.is_nan() {
                return Err(invalid!("values: NaN for cell {p:?}; expected a number"));
            }
            if costs && !(v > 0.0 && (v <= MAX_COST || v == f64::INFINITY)) {
                return Err(invalid!(
                    "values: a cost must be > 0 and at most {MAX_COST:e}, or inf (blocked), got \
                     {v} for cell {p:?}"
                ));
            }
            targets.push((idx, v));
        }
        self.recover(stop)?;
        self.stale = true;
        // The cells whose moves may have changed: those whose cost changed, and those whose
        // planning flag changed (a cell given twice may end as it was, its cost not).
        let mut touched: Vec<usize> = Vec::new();
        let mut walls_changed: Vec<(usize, bool)> = Vec::new();
        for &(idx, v) in &targets {
            let blocked = if costs { v == f64::INFINITY } else { v != 0.0 };
            let wall = self.walls_ref()[idx] != 0;
            if let Pricing::Cells(c, _) = &mut self.pricing {
                if c[idx] != v {
                    c[idx] = v;
                    if v < self.scale {
                        self.scale = v;
                        self.rekey();
                    }
                    memory::push("replanner update", &mut touched, idx)?;
                }
            }
            if wall != blocked {
                memory::push("replanner update", &mut walls_changed, (idx, blocked))?;
                match &mut self.inflation {
                    Some(i) => i.walls[idx] = u8::from(blocked),
                    None => self.planning[idx] = u8::from(blocked),
                }
            }
        }
        touched.extend(self.repair_inflation(&walls_changed)?);
        if !touched.is_empty() {
            self.sync_start();
            for idx in self.neighbourhood(&touched)? {
                if idx != self.goal {
                    let (rhs, _) = self.best_successor(idx);
                    self.records.get_mut(idx)?.rhs = rhs;
                }
                self.update_vertex(idx)?;
            }
        }
        self.stale = false;
        self.pending_s += clock.elapsed().as_secs_f64();
        Ok(())
    }

    /// After a call that failed half-way (interrupted, out of memory), rebuilds the
    /// inflation from the walls and restarts the search: the map is always whole, the search
    /// state then is not.
    fn recover(&mut self, stop: &Interrupt) -> Result<()> {
        if self.stale {
            if let Some(i) = self.inflation.take() {
                self.inflate(i.radius, i.walls, stop)?;
            }
            self.restart()?;
            self.stale = false;
        }
        Ok(())
    }

    /// The true obstacles, padded.
    fn walls_ref(&self) -> &[u8] {
        self.inflation.as_ref().map_or(&self.planning, |i| &i.walls)
    }

    /// The cells of the closed 3x3(x3) neighbourhoods of `cells` inside the grid, once each:
    /// every move whose cost or legality a change of one of `cells` alters starts there.
    fn neighbourhood(&self, cells: &[usize]) -> Result<Vec<usize>> {
        let zs: &[isize] = if self.ndim == 3 { &[-1, 0, 1] } else { &[0] };
        let mut out = memory::with_capacity("replanner update", cells.len() * 27)?;
        for &c in cells {
            for dx in -1isize..=1 {
                for dy in -1isize..=1 {
                    for &dz in zs {
                        let off =
                            (dx * self.padded[1] as isize + dy) * self.padded[2] as isize + dz;
                        let n = c.wrapping_add_signed(off);
                        if self.interior(n) {
                            out.push(n);
                        }
                    }
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        Ok(out)
    }

    /// Builds the inflation of radius `radius` of the padded `walls` into `planning`.
    fn inflate(&mut self, radius: f64, walls: Vec<u8>, stop: &Interrupt) -> Result<()> {
        let window = radius.ceil() as i32 + 1;
        let kernel = |k: i32| -> u64 {
            let k = u64::from(k.unsigned_abs());
            if k == 0 {
                0
            } else {
                (2 * k - 1) * (2 * k - 1)
            }
        };
        let zs = if self.ndim == 3 { window } else { 0 };
        let mut reach = Vec::new();
        for dx in -window..=window {
            for dy in -window..=window {
                for dz in -zs..=zs {
                    let v = kernel(dx) + kernel(dy) + kernel(dz);
                    if below_square(v.min(u64::from(u32::MAX)) as u32, 2.0 * radius) {
                        reach.push([dx, dy, dz]);
                    }
                }
            }
        }
        match self.counts(&walls, &reach, radius, stop) {
            Ok((near, planning)) => {
                self.planning = planning;
                self.inflation = Some(Inflation {
                    radius,
                    walls,
                    near,
                    reach,
                });
                Ok(())
            }
            Err(e) => {
                // Kept for `recover` to try again.
                self.inflation = Some(Inflation {
                    radius,
                    walls,
                    near: Vec::new(),
                    reach,
                });
                self.stale = true;
                Err(e)
            }
        }
    }

    /// The counts of the inflation of `walls` and the planning grid they give.
    fn counts(
        &self,
        walls: &[u8],
        reach: &[[i32; 3]],
        radius: f64,
        stop: &Interrupt,
    ) -> Result<(Vec<u32>, Vec<u8>)> {
        let mut near = memory::filled("inflation counts", walls.len(), 0u32)?;
        let mut planning = memory::filled("replanner grid", walls.len(), 1u8)?;
        let mut ignored = Vec::new();
        for (q, &w) in walls.iter().enumerate() {
            if w != 0 && self.interior(q) {
                stop.tick(q as u64)?;
                self.stamp(reach, &mut near, q, true, &mut ignored)?;
                ignored.clear();
            }
        }
        for (i, cell) in planning.iter_mut().enumerate() {
            if self.interior(i) {
                *cell = u8::from(near[i] > 0 || self.near_border(i, radius));
            }
        }
        Ok((near, planning))
    }

    /// Whether the storage index `idx` is a cell of the grid (not of its border).
    fn interior(&self, idx: usize) -> bool {
        let q = self.padded_coords(idx);
        (0..3).all(|k| q[k] >= self.pad[k] && q[k] < self.pad[k] + self.dims[k])
    }

    /// Whether the centre of `idx` is closer than `radius` to the grid's outside (as
    /// `inflate_to_squares`).
    fn near_border(&self, idx: usize, radius: f64) -> bool {
        let c = self.cell_of(idx);
        (0..self.ndim).any(|i| {
            let c = c[i] as f64;
            c < radius - 0.5 || c > self.dims[i] as f64 - 0.5 - radius
        })
    }

    /// Adds (or removes) the blocked square of `q` to the counts of the cells it is near,
    /// recording the cells whose count left or reached 0.
    fn stamp(
        &self,
        reach: &[[i32; 3]],
        near: &mut [u32],
        q: usize,
        add: bool,
        flipped: &mut Vec<usize>,
    ) -> Result<()> {
        let p = self.cell_of(q);
        for d in reach {
            let c: [i64; 3] = std::array::from_fn(|k| p[k] as i64 + i64::from(d[k]));
            if (0..3).any(|k| c[k] < 0 || c[k] >= self.dims[k] as i64) {
                continue;
            }
            let idx = self.index(c.map(|v| v as usize));
            let n = &mut near[idx];
            let before = *n;
            *n = if add { before + 1 } else { before - 1 };
            if (before == 0) != (*n == 0) {
                memory::push("replanner update", flipped, idx)?;
            }
        }
        Ok(())
    }

    /// Applies wall changes to the inflation's counts and returns the planning cells that
    /// changed; without a radius the walls are the planning grid, already changed.
    fn repair_inflation(&mut self, walls_changed: &[(usize, bool)]) -> Result<Vec<usize>> {
        let Some(mut inflation) = self.inflation.take() else {
            return Ok(walls_changed.iter().map(|&(i, _)| i).collect());
        };
        let mut flipped = Vec::new();
        let stamped = walls_changed.iter().try_for_each(|&(q, blocked)| {
            self.stamp(
                &inflation.reach,
                &mut inflation.near,
                q,
                blocked,
                &mut flipped,
            )
        });
        let radius = inflation.radius;
        let near = std::mem::take(&mut inflation.near);
        self.inflation = Some(inflation);
        stamped?;
        flipped.sort_unstable();
        flipped.dedup();
        let mut changed = Vec::new();
        for &idx in &flipped {
            let blocked = u8::from(near[idx] > 0 || self.near_border(idx, radius));
            if self.planning[idx] != blocked {
                self.planning[idx] = blocked;
                changed.push(idx);
            }
        }
        if let Some(i) = &mut self.inflation {
            i.near = near;
        }
        Ok(changed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::test_grids::random_grid;
    use crate::rng::Rng;
    use crate::search::{MoveCosts, RadiusGrid, SearchOptions, Workspace};

    /// D* Lite's invariants: every cell's rhs is its best successor's (the goal's 0), and the
    /// queue holds exactly the inconsistent cells.
    fn invariants_hold(d: &DStarLite) -> bool {
        (0..d.planning.len()).filter(|&i| d.interior(i)).all(|i| {
            let r = d.records.get(i);
            let rhs = if i == d.goal {
                0.0
            } else {
                d.best_successor(i).0
            };
            r.rhs == rhs && (r.g != r.rhs) == (r.stamp != 0)
        })
    }

    /// A fresh optimal search on the replanner's current map (its walls, its costs).
    fn fresh(
        d: &DStarLite,
        costs: Option<(&[f64], CostModel)>,
        options: &ReplanOptions,
    ) -> Option<f64> {
        let walls = d.walls().unwrap();
        let (s, g) = d.ends();
        let nd = d.ndim();
        let never = Interrupt::never();
        let rg = RadiusGrid::new(&walls, options.radius, options.corner_cutting, &never).unwrap();
        let cells = costs.map(|(c, m)| {
            let shape = d.shape();
            let n: usize = shape.iter().product();
            let values: Vec<f64> = (0..n)
                .map(|i| {
                    let p = if nd == 2 {
                        [i / shape[1], i % shape[1], 0]
                    } else {
                        [
                            i / (shape[1] * shape[2]),
                            i / shape[2] % shape[1],
                            i % shape[2],
                        ]
                    };
                    c[d.index(p)]
                })
                .collect();
            (CostGrid::from_costs(shape, None, &values).unwrap(), m)
        });
        let mv = match &cells {
            Some((c, m)) => MoveCosts::Cells(c, *m),
            None => MoveCosts::Length,
        };
        let o = SearchOptions {
            corner_cutting: options.corner_cutting,
            connectivity: options.connectivity,
            ..Default::default()
        };
        let s: Vec<i64> = s[..nd].iter().map(|&v| v as i64).collect();
        let g: Vec<i64> = g[..nd].iter().map(|&v| v as i64).collect();
        if rg.check("start", &s).is_err() || rg.check("goal", &g).is_err() {
            return None;
        }
        let out = rg
            .astar_with(mv, &s, &[g], &o, &mut Workspace::default(), &never)
            .unwrap();
        (out.status == SearchStatus::Found).then_some(out.cost)
    }

    /// Random edits, moves along the plan and goal changes; after each the plan's cost equals a
    /// fresh A*'s on the current map and the path is a chain of legal moves.
    fn exercise(shape: &[usize], options: ReplanOptions, with_costs: Option<CostModel>, seed: u64) {
        let mut rng = Rng::new(seed);
        let grid = random_grid(shape, 15, seed);
        let n = grid.cell_count();
        let dims = grid.dims();
        let nd = grid.ndim();
        let coords = |i: usize| -> Vec<i64> {
            let c = [i / (dims[1] * dims[2]), i / dims[2] % dims[1], i % dims[2]];
            c[..nd].iter().map(|&v| v as i64).collect()
        };
        let never = Interrupt::never();
        let cost_grid = with_costs.map(|_| {
            let blocked = grid.blocked_flags().unwrap();
            let values: Vec<f64> = blocked
                .iter()
                .map(|&b| {
                    if b {
                        f64::INFINITY
                    } else {
                        1.0 + (rng.next_u64() % 4) as f64
                    }
                })
                .collect();
            CostGrid::from_costs(shape, None, &values).unwrap()
        });
        let rg = RadiusGrid::new(&grid, options.radius, false, &never).unwrap();
        let free: Vec<usize> = (0..n)
            .filter(|&i| rg.check("start", &coords(i)).is_ok())
            .collect();
        if free.len() < 2 {
            return;
        }
        let (s, g) = (coords(free[0]), coords(free[free.len() - 1]));
        let mut d = match (&cost_grid, with_costs) {
            (Some(c), Some(m)) => DStarLite::with_costs(c, m, &s, &g, &options, &never).unwrap(),
            _ => DStarLite::new(&grid, &s, &g, &options, &never).unwrap(),
        };
        for step in 0..60 {
            assert!(invariants_hold(&d), "seed {seed} step {step}");
            let (plan, _) = d.plan(&never).unwrap();
            assert!(invariants_hold(&d), "seed {seed} step {step}");
            let costs = match &d.pricing {
                Pricing::Cells(c, m) => Some((c.as_slice(), *m)),
                Pricing::Length => None,
            };
            let want = fresh(&d, costs, &options);
            match want {
                Some(w) => {
                    assert_eq!(plan.status, SearchStatus::Found, "seed {seed} step {step}");
                    assert!(
                        (plan.cost - w).abs() <= 1e-9 * w.max(1.0),
                        "seed {seed} step {step}: {} vs {w}",
                        plan.cost
                    );
                    for w in plan.path.windows(2) {
                        let delta: [i32; 3] =
                            std::array::from_fn(|k| w[1][k] as i32 - w[0][k] as i32);
                        assert!(d.connectivity.admits(delta));
                        assert_eq!(d.planning[d.index(w[1])], 0);
                    }
                }
                None => assert_eq!(plan.status, SearchStatus::NoPath, "seed {seed} step {step}"),
            }
            match rng.next_u64() % 4 {
                0 if plan.path.len() > 1 => {
                    let p: Vec<i64> = plan.path[1][..nd].iter().map(|&v| v as i64).collect();
                    d.move_to(&p).unwrap();
                }
                1 if step % 7 == 0 => {
                    let c = coords(free[(rng.next_u64() % free.len() as u64) as usize]);
                    if d.set_goal(&c).is_err() {
                        continue;
                    }
                }
                _ => {
                    let k = 1 + rng.next_u64() % 6;
                    let (s, g) = d.ends();
                    let (s, g) = (d.index(s), d.index(g));
                    let mut cells = Vec::new();
                    let mut values = Vec::new();
                    for _ in 0..k {
                        let i = (rng.next_u64() % n as u64) as usize;
                        let c = coords(i);
                        let mut p = [0usize; 3];
                        for (k, v) in c.iter().enumerate() {
                            p[k] = *v as usize;
                        }
                        let idx = d.index(p);
                        if idx == s || idx == g {
                            continue;
                        }
                        let v = if with_costs.is_some() {
                            match rng.next_u64() % 3 {
                                0 => f64::INFINITY,
                                1 => 0.5 + (rng.next_u64() % 5) as f64,
                                _ => 1.0,
                            }
                        } else {
                            (rng.next_u64() % 2) as f64
                        };
                        if rng.next_u64().is_multiple_of(4) {
                            // The same cell twice, ending where it began: its cost may not.
                            cells.push(c.clone());
                            values.push(if with_costs.is_some() {
                                f64::INFINITY
                            } else {
                                1.0 - v
                            });
                        }
                        cells.push(c);
                        values.push(v);
                    }
                    d.update(&cells, &values, &never).unwrap();
                }
            }
        }
    }

    #[test]
    fn plans_equal_fresh_searches_after_every_change() {
        let conns = [
            (&[14usize, 11][..], None),
            (&[14, 11], Some(Connectivity::Four)),
            (&[6, 5, 4], None),
            (&[6, 5, 4], Some(Connectivity::Six)),
            (&[6, 5, 4], Some(Connectivity::Eighteen)),
        ];
        for seed in 0..6u64 {
            for &(shape, connectivity) in &conns {
                for corner_cutting in [false, true] {
                    let options = ReplanOptions {
                        connectivity,
                        corner_cutting,
                        radius: 0.0,
                    };
                    exercise(shape, options, None, seed);
                }
                let radius = ReplanOptions {
                    connectivity,
                    corner_cutting: false,
                    radius: 0.5 + (seed % 3) as f64 * 0.3,
                };
                exercise(shape, radius, None, seed);
                for model in [CostModel::Mean, CostModel::Enter] {
                    exercise(shape, ReplanOptions::default(), Some(model), seed);
                }
                exercise(shape, radius, Some(CostModel::Enter), seed);
            }
        }
    }

    #[test]
    fn the_repaired_inflation_is_the_inflation_of_the_walls() {
        let never = Interrupt::never();
        for (seed, shape) in [(1u64, &[15usize, 12][..]), (2, &[7, 6, 5])] {
            let grid = random_grid(shape, 10, seed);
            let options = ReplanOptions {
                radius: 1.3,
                ..Default::default()
            };
            let nd = grid.ndim();
            let free: Vec<Vec<i64>> = (0..grid.cell_count())
                .map(|i| {
                    let d = grid.dims();
                    let c = [i / (d[1] * d[2]), i / d[2] % d[1], i % d[2]];
                    c[..nd].iter().map(|&v| v as i64).collect::<Vec<i64>>()
                })
                .collect();
            let rg = RadiusGrid::new(&grid, 1.3, false, &never).unwrap();
            let ends: Vec<&Vec<i64>> = free.iter().filter(|p| rg.check("s", p).is_ok()).collect();
            let mut d = DStarLite::new(&grid, ends[0], ends[1], &options, &never).unwrap();
            let mut rng = Rng::new(seed);
            for _ in 0..40 {
                let cells: Vec<Vec<i64>> = (0..3)
                    .map(|_| free[(rng.next_u64() % free.len() as u64) as usize].clone())
                    .collect();
                let values: Vec<f64> = (0..3).map(|_| (rng.next_u64() % 2) as f64).collect();
                d.update(&cells, &values, &never).unwrap();
                let want = inflate_to_squares_of(&d.walls().unwrap(), 1.3);
                for (i, cell) in free.iter().enumerate() {
                    let mut p = [0usize; 3];
                    for k in 0..nd {
                        p[k] = cell[k] as usize;
                    }
                    assert_eq!(d.planning[d.index(p)] != 0, want[i], "{cell:?}");
                }
            }
        }
    }

    fn inflate_to_squares_of(walls: &OccupancyGrid, r: f64) -> Vec<bool> {
        crate::grid::clearance::inflate_to_squares(walls, r, &Interrupt::never())
            .unwrap()
            .blocked_flags()
            .unwrap()
    }

    #[test]
    fn following_its_own_plan_reaches_the_goal_in_as_many_moves() {
        let never = Interrupt::never();
        let grid = random_grid(&[30, 25], 25, 5);
        let free: Vec<Vec<i64>> = (0..grid.cell_count())
            .map(|i| vec![(i / 25) as i64, (i % 25) as i64])
            .filter(|p| !grid.is_blocked([p[0], p[1], 0]))
            .collect();
        let mut d = DStarLite::new(
            &grid,
            &free[0],
            &free[free.len() - 1],
            &ReplanOptions::default(),
            &never,
        )
        .unwrap();
        let (first, _) = d.plan(&never).unwrap();
        assert_eq!(first.status, SearchStatus::Found);
        for (k, cell) in first.path.iter().enumerate().skip(1) {
            d.move_to(&[cell[0] as i64, cell[1] as i64]).unwrap();
            let (again, _) = d.plan(&never).unwrap();
            assert_eq!(again.path.len(), first.path.len() - k);
            assert_eq!(again.cost.to_bits() != first.cost.to_bits(), k > 0);
        }
        assert_eq!(d.ends().0, d.ends().1);
    }

    #[test]
    fn bad_input_is_an_error_naming_it() {
        let never = Interrupt::never();
        let grid = random_grid(&[8, 8], 0, 1);
        let o = ReplanOptions::default();
        assert!(DStarLite::new(&grid, &[0, 0], &[9, 0], &o, &never).is_err());
        let mut d = DStarLite::new(&grid, &[0, 0], &[7, 7], &o, &never).unwrap();
        let e = d.update(&[vec![0, 9]], &[1.0], &never).unwrap_err();
        assert!(
            matches!(&e, CoreError::OutOfBounds(m) if m.starts_with("cells:")),
            "{e}"
        );
        let e = d.update(&[vec![0, 1]], &[], &never).unwrap_err();
        assert!(e.to_string().starts_with("values:"));
        d.update(&[vec![7, 7]], &[1.0], &never).unwrap();
        let (p, blocked) = d.plan(&never).unwrap();
        assert_eq!((p.status, blocked), (SearchStatus::NoPath, Some("goal")));
        d.update(&[vec![7, 7]], &[0.0], &never).unwrap();
        assert_eq!(d.plan(&never).unwrap().0.status, SearchStatus::Found);
        let zero = CostGrid::from_costs(&[2, 2], None, &[0.0, 1.0, 1.0, 1.0]).unwrap();
        let e = DStarLite::with_costs(&zero, CostModel::Mean, &[0, 1], &[1, 1], &o, &never);
        assert!(e.unwrap_err().to_string().starts_with("grid:"));
    }
}
