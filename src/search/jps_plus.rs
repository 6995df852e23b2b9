//! JPS+ on 2D grids (Harabor & Grastien, ICAPS 2014, "Improving Jump Point Search"): the jump
//! of every free cell in each of the eight directions is computed once per grid and corner rule
//! (`JumpTable`), so a search reads one number where online JPS scans. The search expands
//! diagonal jump points in place (the paper's intercardinal pruning, "JPS+ (P)"): a diagonal
//! successor walks its precomputed diagonal jumps and generates the straight jump points seen
//! from each, never the diagonal cell itself; and at each expansion the goal is tested along the
//! octile path towards it (diagonal first), the search ending as soon as that path is free.
//! Optimal octile paths under both corner rules (the pruning rules of `jps.rs`).
use super::jps::{cells_between, JumpOptions, JumpOutcome, DIRS};
use super::status::SearchStatus;
use super::workspace::{Workspace, PATH};
use super::SearchOutcome;
use crate::error::Result;
use crate::grid::OccupancyGrid;
use crate::interrupt::Interrupt;
use crate::invalid;
use crate::memory;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::SQRT_2;
use std::time::Instant;

/// The largest distance a table entry holds; a longer jump is cut there by an intermediate
/// jump point (a cell from which the same jump continues, so optimality is kept).
const LONGEST: i16 = i16::MAX;

/// Precomputed jumps of a 2D grid for one corner rule: for every free cell (padded storage
/// order) and direction of `DIRS`, `d > 0` if the jump from it ends at a jump point `d` moves
/// away, `-d <= 0` if it runs into a wall after `d` legal moves. A diagonal jump ends where a
/// straight jump along either of its components ends at a jump point (or, cutting corners, at
/// a forced neighbour). 17 bytes per cell of the padded grid (the jumps and the free
/// neighbours), built in four passes over it.
#[derive(Debug, Clone)]
pub struct JumpTable {
    corner_cutting: bool,
    stride: usize,
    offsets: [isize; 8],
    jumps: Vec<[i16; 8]>,
    /// Per cell, its free neighbours (bit k = neighbour `DIRS[k]`), read at each expansion.
    around: Vec<u8>,
    /// Per arrival direction (`DIRS` index, 8 = none) and set of free neighbours (bit k =
    /// neighbour `DIRS[k]`), the directions to jump in: natural and forced neighbours.
    successors: [[u8; 256]; 9],
    build_s: f64,
}

impl JumpTable {
    /// The table of `grid` (2D) under `corner_cutting`; `stop` is polled every 1024 cells.
    pub fn build(grid: &OccupancyGrid, corner_cutting: bool, stop: &Interrupt) -> Result<Self> {
        let clock = Instant::now();
        if grid.ndim() != 2 {
            return Err(invalid!(
                "grid: precompute_jumps takes a 2D grid, got a {}D one",
                grid.ndim()
            ));
        }
        let [px, py, _] = grid.padded_dims();
        let offsets = DIRS.map(|(dx, dy)| dx * py as isize + dy);
        let mut table = Self {
            corner_cutting,
            stride: py,
            offsets,
            jumps: memory::filled("jump table", px * py, [0i16; 8])?,
            around: memory::filled("jump table", px * py, 0u8)?,
            successors: successor_sets(corner_cutting),
            build_s: 0.0,
        };
        // A jump's value follows from its next cell's, so each pass visits cells in the order
        // that puts that cell first: descending storage order for positive offsets (east,
        // north, north-east, south-east), ascending for the others. Straight jumps come first:
        // diagonal ones read them. The border is blocked, so it is skipped with the obstacles.
        let cells = grid.cells();
        table.pass::<0, 2>(cells, stop)?;
        table.pass::<1, 3>(cells, stop)?;
        table.pass::<4, 6>(cells, stop)?;
        table.pass::<5, 7>(cells, stop)?;
        table.build_s = clock.elapsed().as_secs_f64();
        Ok(table)
    }

    /// Fills the entries of directions `A` and `B` (whose offsets have one sign) of every free
    /// cell, and with east its free neighbours.
    fn pass<const A: usize, const B: usize>(
        &mut self,
        cells: &[u8],
        stop: &Interrupt,
    ) -> Result<()> {
        let (first, last) = (self.stride + 1, cells.len() - self.stride - 2);
        let descending = self.offsets[A] > 0;
        for k in 0..=last - first {
            let i = if descending { last - k } else { first + k };
            stop.tick(k as u64)?;
            if cells[i] != 0 {
                continue;
            }
            if A == 0 {
                self.around[i] = (0..8).fold(0, |nb, k| {
                    nb | u8::from(cells[(i as isize + self.offsets[k]) as usize] == 0) << k
                });
            }
            let (a, b) = (self.next_value(cells, i, A), self.next_value(cells, i, B));
            let entry = &mut self.jumps[i];
            (entry[A], entry[B]) = (a, b);
        }
        Ok(())
    }

    /// The entry of free cell `i` in direction `d`, from that of the next cell.
    #[inline(always)]
    fn next_value(&self, cells: &[u8], i: usize, d: usize) -> i16 {
        let free = |j: isize| cells[j as usize] == 0;
        let o = &self.offsets;
        let (i, n) = (i as isize, i as isize + o[d]);
        let (dx, dy) = DIRS[d];
        let diagonal = dx != 0 && dy != 0;
        let (h, v) = (dir_of(dx, 0), dir_of(0, dy));
        let legal =
            free(n) && (!diagonal || self.corner_cutting || (free(i + o[h]) && free(i + o[v])));
        if !legal {
            return 0;
        }
        let ends = if diagonal {
            self.jumps[n as usize][h] > 0
                || self.jumps[n as usize][v] > 0
                || (self.corner_cutting && forced_diagonal(cells, n, o[h], o[v]))
        } else {
            // The unit offsets across the move.
            let side = if dx != 0 { o[2] } else { o[0] };
            [side, -side].iter().any(|&s| {
                if self.corner_cutting {
                    !free(n + s) && free(n + o[d] + s)
                } else {
                    !free(i + s) && free(n + s)
                }
            })
        };
        let w = self.jumps[n as usize][d];
        if ends || w == LONGEST || w == -LONGEST {
            1
        } else if w > 0 {
            w + 1
        } else {
            w - 1
        }
    }

    /// Bytes held by the table.
    pub fn bytes(&self) -> usize {
        self.jumps.capacity() * std::mem::size_of::<[i16; 8]>()
            + self.around.capacity()
            + std::mem::size_of::<Self>()
    }

    /// Seconds the build took.
    pub fn build_s(&self) -> f64 {
        self.build_s
    }

    pub fn corner_cutting(&self) -> bool {
        self.corner_cutting
    }

    #[inline(always)]
    fn jump(&self, i: usize, d: usize) -> i32 {
        // Cells the search reaches are free and inside the grid.
        i32::from(self.jumps[i][d])
    }

    /// Whether `len` moves in direction `d` from cell `i` are legal, following the jumps.
    #[inline]
    fn reaches(&self, mut i: usize, d: usize, len: i32) -> bool {
        let mut left = len;
        while left > 0 {
            let v = self.jump(i, d);
            if v <= 0 {
                return -v >= left;
            }
            left -= v;
            i = (i as isize + v as isize * self.offsets[d]) as usize;
        }
        true
    }
}

/// The index in `DIRS` of a unit move.
const fn dir_of(dx: isize, dy: isize) -> usize {
    match (dx, dy) {
        (1, 0) => 0,
        (-1, 0) => 1,
        (0, 1) => 2,
        (0, -1) => 3,
        (1, 1) => 4,
        (-1, 1) => 5,
        (1, -1) => 6,
        _ => 7,
    }
}

/// Whether cell `n`, reached diagonally along offsets `oh` then `ov`, has a forced neighbour
/// when corners may be cut (the 2011 rules: a blocked cell behind it beside a free one).
#[inline]
fn forced_diagonal(cells: &[u8], n: isize, oh: isize, ov: isize) -> bool {
    let free = |j: isize| cells[j as usize] == 0;
    (!free(n - oh) && free(n - oh + ov)) || (!free(n - ov) && free(n + oh - ov))
}

/// The successor sets of both rules (`jps.rs`'s pruning) for every arrival direction and
/// neighbourhood.
fn successor_sets(corner_cutting: bool) -> [[u8; 256]; 9] {
    let mut sets = [[u8::MAX; 256]; 9];
    for (arrived, row) in sets.iter_mut().enumerate().take(8) {
        let (dx, dy) = DIRS[arrived];
        for (nb, set) in row.iter_mut().enumerate() {
            let free = |x: isize, y: isize| nb >> dir_of(x, y) & 1 == 1;
            let bit = |x: isize, y: isize| 1u8 << dir_of(x, y);
            let mut s = bit(dx, dy);
            if dx != 0 && dy != 0 {
                s |= bit(dx, 0) | bit(0, dy);
                if corner_cutting {
                    if !free(-dx, 0) && free(-dx, dy) {
                        s |= bit(-dx, dy);
                    }
                    if !free(0, -dy) && free(dx, -dy) {
                        s |= bit(dx, -dy);
                    }
                }
            } else {
                let (px, py) = (dy.abs(), dx.abs());
                for k in [1, -1] {
                    let (sx, sy) = (px * k, py * k);
                    if corner_cutting {
                        if !free(sx, sy) && free(dx + sx, dy + sy) {
                            s |= bit(dx + sx, dy + sy);
                        }
                    } else if !free(sx - dx, sy - dy) && free(sx, sy) {
                        s |= bit(sx, sy) | bit(dx + sx, dy + sy);
                    }
                }
            }
            *set = s;
        }
    }
    sets
}

impl OccupancyGrid {
    /// The JPS+ jump table of this 2D grid under `corner_cutting`, built on the first call
    /// (fallibly, polling `stop`) and kept with the grid, whose cells never change.
    pub fn precompute_jumps(&self, corner_cutting: bool, stop: &Interrupt) -> Result<&JumpTable> {
        let slot = &self.jump_tables[usize::from(corner_cutting)];
        if let Some(t) = slot.get() {
            return Ok(t);
        }
        let t = JumpTable::build(self, corner_cutting, stop)?;
        Ok(slot.get_or_init(|| t))
    }

    /// The jump table under `corner_cutting` if `precompute_jumps` built it.
    pub fn jump_table(&self, corner_cutting: bool) -> Option<&JumpTable> {
        self.jump_tables[usize::from(corner_cutting)].get()
    }
}

/// A node record: g, the jump point it was generated from and a tag (search number << 5 |
/// closed << 4 | arrival direction), so records need no clearing between searches.
#[derive(Debug, Clone, Copy, Default)]
struct Node {
    g: f64,
    parent: u32,
    tag: u32,
}

const CLOSED: u32 = 1 << 4;
const NO_DIR: u32 = 8;

/// An open-list entry: lowest f first, then the highest g.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Entry {
    f: u64,
    g: u64,
    idx: u32,
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        // f, g >= 0, so their bits order like their values.
        other.f.cmp(&self.f).then(self.g.cmp(&other.g))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The search memory of JPS+: a record per cell of the padded grid (16 bytes),
/// stamped with the search number, and a binary heap. Kept with a workspace.
#[derive(Debug, Default)]
pub(crate) struct PlusNodes {
    nodes: Vec<Node>,
    search: u32,
    open: BinaryHeap<Entry>,
}

impl PlusNodes {
    /// Prepares for a search over `cells` records: a new search number, records allocated
    /// (fallibly) when the grid's size changed and cleared when the numbers wrap.
    fn prepare(&mut self, cells: usize) -> Result<()> {
        self.open.clear();
        if self.nodes.len() != cells || self.search >= (u32::MAX >> 5) {
            self.nodes = Vec::new();
            self.nodes = memory::filled("search nodes", cells, Node::default())?;
            self.search = 0;
        }
        self.search += 1;
        Ok(())
    }

    pub(crate) fn bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>()
            + self.open.capacity() * std::mem::size_of::<Entry>()
    }
}

/// The search state of one query.
struct Search<'a> {
    table: &'a JumpTable,
    cells: &'a [u8],
    goal: (i32, i32),
    goal_idx: usize,
    tag: u32,
    nodes: &'a mut Vec<Node>,
    open: &'a mut BinaryHeap<Entry>,
    generated: u64,
}

/// Optimal octile path from `start` to `goal` on a 2D grid by JPS+ on `table`, which must be
/// `grid`'s table for `options.corner_cutting`; errors name the argument.
pub fn jps_plus(
    grid: &OccupancyGrid,
    table: &JumpTable,
    start: &[i64],
    goal: &[i64],
    options: &JumpOptions,
    ws: &mut Workspace,
    stop: &Interrupt,
) -> Result<JumpOutcome> {
    let clock = Instant::now();
    if grid.ndim() != 2 || table.corner_cutting != options.corner_cutting {
        return Err(invalid!(
            "grid: JPS+ needs a 2D grid's jump table for the corner rule asked for"
        ));
    }
    if options.max_expansions == Some(0) {
        return Err(invalid!(
            "max_expansions: must be a positive integer or None, got 0"
        ));
    }
    let s = grid.free_cell("start", start)?;
    let g = grid.free_cell("goal", goal)?;
    let pad = |p: [usize; 3]| (p[0] as i32 + 1, p[1] as i32 + 1);
    let (from, to) = (pad(s), pad(g));
    let stride = table.stride;
    let index = |(x, y): (i32, i32)| x as usize * stride + y as usize;
    let plus = &mut ws.plus;
    plus.prepare(grid.cells().len())?;
    let mut search = Search {
        table,
        cells: grid.cells(),
        goal: to,
        goal_idx: index(to),
        tag: plus.search << 5,
        nodes: &mut plus.nodes,
        open: &mut plus.open,
        generated: 1,
    };
    let start_idx = index(from);
    search.nodes[start_idx] = Node {
        g: 0.0,
        parent: start_idx as u32,
        tag: search.tag | NO_DIR,
    };
    search.push(start_idx, 0.0, from)?;
    let budget = options.max_expansions.unwrap_or(u64::MAX);
    let (status, expanded) = search.run(budget, stop)?;
    let generated = search.generated;
    let memory_bytes = plus.bytes();
    let (path, jump_points, cost) = if status == SearchStatus::Found {
        let (jumps, cost) = chain(&plus.nodes, index(to), stride)?;
        (cells_between(&jumps)?, jumps, cost)
    } else {
        (Vec::new(), Vec::new(), f64::INFINITY)
    };
    Ok(JumpOutcome {
        outcome: SearchOutcome {
            status,
            path,
            cost,
            expanded,
            generated,
            elapsed_s: clock.elapsed().as_secs_f64(),
            fallback_used: false,
            memory_bytes,
        },
        jump_points,
    })
}

impl Search<'_> {
    #[inline]
    fn h(&self, (x, y): (i32, i32)) -> f64 {
        let dx = f64::from((x - self.goal.0).abs());
        let dy = f64::from((y - self.goal.1).abs());
        dx.max(dy) + (SQRT_2 - 1.0) * dx.min(dy)
    }

    #[inline]
    fn push(&mut self, idx: usize, g: f64, at: (i32, i32)) -> Result<()> {
        if self.open.len() == self.open.capacity() {
            self.open
                .try_reserve(self.open.len().max(64))
                .map_err(|_| memory::out_of_memory::<Entry>("search open list", self.open.len()))?;
        }
        self.open.push(Entry {
            f: (g + self.h(at)).to_bits(),
            g: g.to_bits(),
            idx: idx as u32,
        });
        Ok(())
    }

    /// Generates `idx` at `at`, reached from `parent` in direction `dir` at cost `g`, unless
    /// it is closed or already as cheap.
    #[inline]
    fn generate(
        &mut self,
        idx: usize,
        at: (i32, i32),
        g: f64,
        parent: usize,
        dir: usize,
    ) -> Result<()> {
        let n = &mut self.nodes[idx];
        if n.tag >> 5 == self.tag >> 5 && (n.tag & CLOSED != 0 || g >= n.g) {
            return Ok(());
        }
        *n = Node {
            g,
            parent: parent as u32,
            tag: self.tag | dir as u32,
        };
        self.generated += 1;
        self.push(idx, g, at)
    }

    /// A* over the jump points: the status and the expanded count.
    fn run(&mut self, budget: u64, stop: &Interrupt) -> Result<(SearchStatus, u64)> {
        let stride = self.table.stride;
        let mut expanded = 0u64;
        while let Some(e) = self.open.pop() {
            let here = e.idx as usize;
            let node = self.nodes[here];
            if node.tag & CLOSED != 0 || node.g.to_bits() != e.g {
                continue;
            }
            self.nodes[here].tag |= CLOSED;
            expanded += 1;
            stop.tick(expanded)?;
            let at = ((here / stride) as i32, (here % stride) as i32);
            if here == self.goal_idx {
                return Ok((SearchStatus::Found, expanded));
            }
            let arrived = (node.tag & 15) as usize;
            let dirs = if arrived == NO_DIR as usize {
                u8::MAX
            } else {
                self.table.successors[arrived][usize::from(self.table.around[here])]
            };
            if self.goal_in_sight(here, at, dirs) {
                return Ok((SearchStatus::Found, expanded));
            }
            if expanded >= budget {
                return Ok((SearchStatus::BudgetExhausted, expanded));
            }
            self.expand(here, at, node.g, dirs)?;
        }
        Ok((SearchStatus::NoPath, expanded))
    }

    /// Whether the octile path from `here` to the goal (diagonal moves first) is free and
    /// starts in a successor direction; if so the goal is recorded, reached from `here`.
    #[inline]
    fn goal_in_sight(&mut self, here: usize, at: (i32, i32), dirs: u8) -> bool {
        let (dx, dy) = (self.goal.0 - at.0, self.goal.1 - at.1);
        let (sx, sy) = (dx.signum() as isize, dy.signum() as isize);
        let diagonal = dx.abs().min(dy.abs());
        let first = dir_of(sx, sy);
        if dirs >> first & 1 == 0 {
            return false;
        }
        let t = self.table;
        let (straight, rest) = if dx.abs() > dy.abs() {
            (dir_of(sx, 0), dx.abs() - diagonal)
        } else {
            (dir_of(0, sy), dy.abs() - diagonal)
        };
        let corner = (here as isize + diagonal as isize * t.offsets[first]) as usize;
        let free = (diagonal == 0 || t.reaches(here, first, diagonal))
            && (rest == 0 || t.reaches(corner, straight, rest));
        if free {
            let g = self.nodes[here].g + f64::from(diagonal) * SQRT_2 + f64::from(rest);
            let last = if rest > 0 { straight } else { first };
            self.nodes[self.goal_idx] = Node {
                g,
                parent: here as u32,
                tag: self.tag | CLOSED | last as u32,
            };
        }
        free
    }

    /// Generates the successors of `here` (g `g`) in the directions `dirs`.
    #[inline]
    fn expand(&mut self, here: usize, at: (i32, i32), g: f64, dirs: u8) -> Result<()> {
        let t = self.table;
        let step = |p: (i32, i32), d: usize, k: i32| {
            (p.0 + DIRS[d].0 as i32 * k, p.1 + DIRS[d].1 as i32 * k)
        };
        let move_by =
            |i: usize, d: usize, k: i32| (i as isize + k as isize * t.offsets[d]) as usize;
        for d in 0..4 {
            if dirs >> d & 1 == 1 {
                let k = t.jump(here, d);
                if k > 0 {
                    self.generate(
                        move_by(here, d, k),
                        step(at, d, k),
                        g + f64::from(k),
                        here,
                        d,
                    )?;
                }
            }
        }
        for (d, &(dx, dy)) in DIRS.iter().enumerate().skip(4) {
            if dirs >> d & 1 == 0 {
                continue;
            }
            let (h, v) = (dir_of(dx, 0), dir_of(0, dy));
            let (mut i, mut p, mut total) = (here, at, 0);
            loop {
                let k = t.jump(i, d);
                if k <= 0 {
                    break;
                }
                total += k;
                i = move_by(i, d, k);
                p = step(p, d, k);
                let gd = g + f64::from(total) * SQRT_2;
                if t.corner_cutting
                    && forced_diagonal(self.cells, i as isize, t.offsets[h], t.offsets[v])
                {
                    // Its forced neighbours need it expanded: it is a node of its own.
                    self.generate(i, p, gd, here, d)?;
                    break;
                }
                for s in [h, v] {
                    let k = t.jump(i, s);
                    if k > 0 {
                        self.generate(move_by(i, s, k), step(p, s, k), gd + f64::from(k), here, s)?;
                    }
                }
            }
        }
        Ok(())
    }
}

/// The jump points from the start to the goal (unpadded; the turn of each diagonal-then-straight
/// step included, so that consecutive points lie on one line of moves) and the goal's cost.
fn chain(nodes: &[Node], goal: usize, stride: usize) -> Result<(Vec<[usize; 3]>, f64)> {
    let xy = |i: usize| ((i / stride) as isize, (i % stride) as isize);
    let unpad = |(x, y): (isize, isize)| [x as usize - 1, y as usize - 1, 0];
    let mut points = Vec::new();
    let mut at = goal;
    loop {
        let (x, y) = xy(at);
        memory::push(PATH, &mut points, unpad((x, y)))?;
        let parent = nodes[at].parent as usize;
        if parent == at {
            break;
        }
        let (px, py) = xy(parent);
        let (dx, dy) = (x - px, y - py);
        let k = dx.abs().min(dy.abs());
        if k > 0 && dx.abs() != dy.abs() {
            let turn = (px + k * dx.signum(), py + k * dy.signum());
            memory::push(PATH, &mut points, unpad(turn))?;
        }
        at = parent;
    }
    points.reverse();
    Ok((points, nodes[goal].g))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::test_grids::{free_ends, random_grid, walk_cost};
    use crate::search::{astar, jps, SearchOptions};
    use proptest::prelude::*;

    fn plan(grid: &OccupancyGrid, s: &[i64], g: &[i64], cc: bool) -> JumpOutcome {
        let never = Interrupt::never();
        let table = grid.precompute_jumps(cc, &never).unwrap();
        let o = JumpOptions {
            corner_cutting: cc,
            max_expansions: None,
        };
        jps_plus(grid, table, s, g, &o, &mut Workspace::default(), &never).unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// Property: JPS+ finds A*'s optimal cost (A* is checked against Dijkstra) by a legal
        /// walk through its jump points, under both corner rules.
        #[test]
        fn costs_equal_astar(
            nx in 1usize..90,
            ny in 1usize..40,
            density in 0u64..45,
            seed in any::<u64>(),
            cc in any::<bool>(),
            ends in any::<[u64; 2]>(),
        ) {
            let grid = random_grid(&[nx, ny], density, seed);
            let picked = free_ends(&grid, ends);
            prop_assume!(picked.is_some());
            let (s, g) = picked.unwrap();
            let got = plan(&grid, &s, &g, cc);
            let a = SearchOptions { corner_cutting: cc, ..Default::default() };
            let mut ws = Workspace::default();
            let want = astar(&grid, &s, &g, &a, &mut ws, &Interrupt::never()).unwrap();
            prop_assert_eq!(got.outcome.status, want.status);
            if want.status == SearchStatus::Found {
                prop_assert!((got.outcome.cost - want.cost).abs() < 1e-9,
                    "{} vs {}", got.outcome.cost, want.cost);
                let walked = walk_cost(&grid, &got.outcome.path, cc);
                prop_assert!(walked.is_some_and(|c| (c - want.cost).abs() < 1e-9));
                let ends = |p: &[[usize; 3]]| (p[0], p[p.len() - 1]);
                prop_assert_eq!(ends(&got.outcome.path), ends(&got.jump_points));
                let on_lines = got.jump_points.windows(2).all(|w| {
                    let (dx, dy) = (w[1][0].abs_diff(w[0][0]), w[1][1].abs_diff(w[0][1]));
                    dx == 0 || dy == 0 || dx == dy
                });
                prop_assert!(on_lines, "{:?}", got.jump_points);
            }
        }
    }

    #[test]
    fn jumps_longer_than_an_entry_are_cut_and_stay_exact() {
        let n = LONGEST as usize * 2 + 10;
        let grid = OccupancyGrid::empty(&[n, 2]).unwrap();
        let r = plan(&grid, &[0, 0], &[n as i64 - 1, 1], false);
        assert_eq!(r.outcome.status, SearchStatus::Found);
        assert!((r.outcome.cost - (n as f64 - 2.0 + SQRT_2)).abs() < 1e-9);
        let far = plan(&grid, &[n as i64 - 1, 0], &[0, 0], true);
        assert_eq!(far.outcome.cost, n as f64 - 1.0);
        let t = grid.jump_table(false).unwrap();
        // From the east end: dead-end distances up to LONGEST, then a cut (1) and a count up to
        // LONGEST, then a cut again, 9 moves from the west end.
        let x0 = n - 1 - LONGEST as usize;
        assert_eq!(t.jump(grid.index([x0, 0, 0]), 0), -i32::from(LONGEST));
        assert_eq!(t.jump(grid.index([x0 - 1, 0, 0]), 0), 1);
        assert_eq!(t.jump(grid.index([0, 0, 0]), 0), 9);
        assert!(t.reaches(grid.index([0, 0, 0]), 0, n as i32 - 1));
        assert!(!t.reaches(grid.index([0, 0, 0]), 0, n as i32));
    }

    #[test]
    fn the_table_reads_hand_computed_jumps() {
        // x = 0..5, y = 0..3; (2, 1) blocked: moving east along y = 2 the cell (3, 2) has a
        // forced neighbour (its south-west is blocked, its south free).
        let mut flags = vec![false; 5 * 3];
        flags[2 * 3 + 1] = true;
        let grid = OccupancyGrid::from_blocked(&[5, 3], flags).unwrap();
        let t = JumpTable::build(&grid, false, &Interrupt::never()).unwrap();
        let at = |x, y| grid.index([x, y, 0]);
        assert_eq!(t.jump(at(0, 2), 0), 3); // east to (3, 2)
        assert_eq!(t.jump(at(3, 2), 0), -1); // one move, then the border
        assert_eq!(t.jump(at(1, 1), 0), 0); // blocked at once
        assert_eq!(t.jump(at(0, 0), 2), -2); // north to the border
        assert!(t.bytes() >= 7 * 5 * 16 && t.build_s() >= 0.0 && !t.corner_cutting());
    }

    #[test]
    fn refuses_3d_grids_budgets_of_zero_and_the_other_rule() {
        let never = Interrupt::never();
        let g3 = OccupancyGrid::empty(&[3, 3, 3]).unwrap();
        let e = g3.precompute_jumps(false, &never).unwrap_err().to_string();
        assert!(e.starts_with("grid:") && e.contains("2D"), "{e}");
        let g = OccupancyGrid::empty(&[4, 4]).unwrap();
        let t = g.precompute_jumps(false, &never).unwrap();
        let mut ws = Workspace::default();
        let o = |cc, max| JumpOptions {
            corner_cutting: cc,
            max_expansions: max,
        };
        assert!(jps_plus(&g, t, &[0, 0], &[3, 3], &o(false, Some(0)), &mut ws, &never).is_err());
        assert!(jps_plus(&g, t, &[0, 0], &[3, 3], &o(true, None), &mut ws, &never).is_err());
        let blocked = jps_plus(&g, t, &[0, 0], &[4, 3], &o(false, None), &mut ws, &never);
        assert!(blocked.unwrap_err().to_string().starts_with("goal:"));
        let same = jps_plus(&g, t, &[1, 2], &[1, 2], &o(false, None), &mut ws, &never).unwrap();
        assert_eq!((same.outcome.cost, same.outcome.path.len()), (0.0, 1));
    }

    #[test]
    fn expands_fewer_nodes_than_online_jps_on_open_rooms() {
        let grid = random_grid(&[120, 120], 8, 5);
        let never = Interrupt::never();
        let mut ws = Workspace::default();
        let o = JumpOptions::default();
        let (s, g) = ([0, 0], [119, 119]);
        if grid.is_blocked([0, 0, 0]) || grid.is_blocked([119, 119, 0]) {
            return;
        }
        let online = jps(&grid, &s, &g, &o, &mut ws, &never).unwrap();
        let plus = plan(&grid, &s, &g, false);
        assert!((online.outcome.cost - plus.outcome.cost).abs() < 1e-9);
        assert!(plus.outcome.expanded < online.outcome.expanded);
    }
}
