//! Jump-point search on 2D grids (Harabor & Grastien, AAAI 2011, "Online Graph Pruning for
//! Pathfinding on Grid Maps"), block-based: straight jumps scan 55 cells of the bit tables per
//! round, one unaligned load per row, with `trailing_zeros` (`leading_zeros` backwards), vertical
//! ones on the rotated table (Harabor & Grastien, ICAPS 2014, "Improving Jump Point Search"). As
//! warthog's `jps2` does, a diagonal jump generates the jump points its straight jumps find in
//! place, and the search stops when the goal is generated (docs/interpretation.md, issue 24).
//! Optimal octile paths under both corner rules:
//! - no corner cutting (a diagonal needs its bounding box free): the revised rules of Harabor &
//!   Grastien, SoCS 2012 ("The JPS Pathfinding System"): diagonal moves have no forced
//!   neighbours; moving east, a cell whose north-west is blocked and north free forces north and
//!   north-east;
//! - corner cutting (only the target must be free): the 2011 rules: moving east, a blocked north
//!   with a free north-east forces north-east; moving north-east, a blocked west forces
//!   north-west and a blocked south forces south-east.
use super::astar::{OpenEntry, SearchOutcome};
use super::heuristic::Heuristic;
use super::open_list::OpenList;
use super::status::SearchStatus;
use super::workspace::{PagedNodes, Workspace, NO_PARENT, PATH};
use crate::error::Result;
use crate::grid::bit_rows::{BitLines, BitTables, SPAN};
use crate::grid::{CostModel, OccupancyGrid};
use crate::interrupt::{Interrupt, STRIDE};
use crate::invalid;
use crate::memory;
use std::f64::consts::SQRT_2;
use std::time::Instant;

/// Options of jump-point search: the corner rule and a budget of expanded jump points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct JumpOptions {
    pub corner_cutting: bool,
    pub max_expansions: Option<u64>,
}

/// A search's outcome (`path` is the full cell path) and the jump points it runs through, start
/// and goal included (empty unless found).
#[derive(Debug, Clone, PartialEq)]
pub struct JumpOutcome {
    pub outcome: SearchOutcome,
    pub jump_points: Vec<[usize; 3]>,
}

/// The eight directions; a node's `parent` is the index of the direction it was reached in.
pub(super) const DIRS: [(isize, isize); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (-1, 1),
    (1, -1),
    (-1, -1),
];

/// The index of `d` in `DIRS`, by arithmetic (it runs for every successor).
#[inline(always)]
fn dir_index((dx, dy): (isize, isize)) -> usize {
    let (west, south) = (usize::from(dx < 0), usize::from(dy < 0));
    match (dx != 0, dy != 0) {
        (true, false) => west,
        (false, _) => 2 + south,
        (true, true) => 4 + west + 2 * south,
    }
}

/// Optimal octile path from `start` to `goal` on a 2D grid; errors name the argument.
pub fn jps(
    grid: &OccupancyGrid,
    start: &[i64],
    goal: &[i64],
    options: &JumpOptions,
    ws: &mut Workspace,
    stop: &Interrupt,
) -> Result<JumpOutcome> {
    jump_2d(grid, None, start, goal, options, ws, stop)
}

/// Jump-point search on a 2D grid: unweighted, or with `weighted` (the uniform cells' tables and
/// the costs) for JPSW.
pub(super) fn jump_2d(
    grid: &OccupancyGrid,
    weighted: Option<(&BitTables, Weights<'_>)>,
    start: &[i64],
    goal: &[i64],
    options: &JumpOptions,
    ws: &mut Workspace,
    stop: &Interrupt,
) -> Result<JumpOutcome> {
    let clock = Instant::now();
    if grid.ndim() != 2 {
        return Err(invalid!(
            "grid: 2D jump-point search needs a 2D grid (jps3d searches 3D ones)"
        ));
    }
    if options.max_expansions == Some(0) {
        return Err(invalid!(
            "max_expansions: must be a positive integer or None, got 0"
        ));
    }
    let s = grid.free_cell("start", start)?;
    let g = grid.free_cell("goal", goal)?;
    let (plain, weights) = match weighted {
        Some((plain, weights)) => (plain, Some(weights)),
        None => (grid.bit_tables()?, None),
    };
    let map = Map {
        cells: grid.cells(),
        stride: grid.padded_dims()[1] as isize,
        tables: grid.bit_tables()?,
        plain,
        goal: (g[0] as isize + 1, g[1] as isize + 1),
        corner_cutting: options.corner_cutting,
        weights,
    };
    let from = (s[0] as isize + 1, s[1] as isize + 1);
    let budget = options.max_expansions.unwrap_or(u64::MAX);
    let (nodes, open) = ws.prepare_linked(grid)?;
    let mut out = run(&map, from, budget, nodes, open, stop)?;
    out.outcome.elapsed_s = clock.elapsed().as_secs_f64();
    Ok(out)
}

/// The grid as the jumps read it: byte cells (padded, row stride `stride`), the bit tables of
/// free cells and of plain ones (where the pruning rules hold: every free cell for unweighted
/// JPS, the uniform cells for JPSW), the goal in padded coordinates, the corner rule and, for
/// JPSW, the cell costs.
struct Map<'a> {
    cells: &'a [u8],
    stride: isize,
    tables: &'a BitTables,
    plain: &'a BitTables,
    goal: (isize, isize),
    corner_cutting: bool,
    weights: Option<Weights<'a>>,
}

/// Cell costs (padded storage, as `Map::cells`), the model that prices a move and the smallest
/// cost, which scales the octile heuristic.
pub(super) struct Weights<'a> {
    pub costs: &'a [f64],
    pub model: CostModel,
    pub min_cost: f64,
}

impl Map<'_> {
    #[inline]
    fn index(&self, (x, y): (isize, isize)) -> usize {
        (x * self.stride + y) as usize
    }

    #[inline]
    fn blocked(&self, x: isize, y: isize) -> bool {
        self.cells[(x * self.stride + y) as usize] != 0
    }

    /// Whether a free cell is not plain (always false without weights).
    #[inline]
    fn cost_boundary(&self, x: isize, y: isize) -> bool {
        self.weights.is_some() && self.plain.rows.window(y as usize, x) & 1 == 0
    }

    /// Directions to jump in from `(x, y)` reached in direction `arrived` (all eight from the
    /// start and from a cost boundary): the natural neighbours and the forced ones, as a bit set
    /// over `DIRS`.
    #[inline]
    fn successors(&self, (x, y): (isize, isize), arrived: u8) -> u8 {
        if arrived == NO_PARENT || self.cost_boundary(x, y) {
            return u8::MAX;
        }
        let (dx, dy) = DIRS[arrived as usize];
        let bit = |d: (isize, isize)| 1u8 << dir_index(d);
        let mut set = bit((dx, dy));
        if dx != 0 && dy != 0 {
            set |= bit((dx, 0)) | bit((0, dy));
            if self.corner_cutting {
                if self.blocked(x - dx, y) && !self.blocked(x - dx, y + dy) {
                    set |= bit((-dx, dy));
                }
                if self.blocked(x, y - dy) && !self.blocked(x + dx, y - dy) {
                    set |= bit((dx, -dy));
                }
            }
            return set;
        }
        // Straight: (px, py) is the unit vector across the move.
        let (px, py) = (dy.abs(), dx.abs());
        for s in [1, -1] {
            let side = (px * s, py * s);
            if self.corner_cutting {
                if self.blocked(x + side.0, y + side.1)
                    && !self.blocked(x + dx + side.0, y + dy + side.1)
                {
                    set |= bit((dx + side.0, dy + side.1));
                }
            } else if self.blocked(x - dx + side.0, y - dy + side.1)
                && !self.blocked(x + side.0, y + side.1)
            {
                set |= bit(side) | bit((dx + side.0, dy + side.1));
            }
        }
        set
    }

    /// Steps from `(x, y)` in direction `d` to the next jump point or the goal, if any.
    #[inline(always)]
    fn jump(&self, (x, y): (isize, isize), d: (isize, isize)) -> Option<isize> {
        match d {
            (dx, 0) => self.jump_line(
                (&self.tables.rows, &self.plain.rows),
                y,
                x,
                dx,
                self.goal.1 == y,
                self.goal.0,
            ),
            (0, dy) => self.jump_line(
                (&self.tables.columns, &self.plain.columns),
                x,
                y,
                dy,
                self.goal.0 == x,
                self.goal.1,
            ),
            _ => self.jump_diagonal((x, y), d),
        }
    }

    /// A straight jump along `line` of the free and plain tables from position `from` in
    /// direction `step` (+-1), 55 cells per round, each row read with one unaligned load
    /// (`BitLines::span`, `span_back`: no bit reversal backwards): a dead end at the first
    /// blocked cell of the line, a jump point at the first cell that is not plain or has a
    /// forced neighbour in the lines beside it, or `target` (when `on_line`) if it comes first.
    #[inline(always)]
    fn jump_line(
        &self,
        tables: (&BitLines, &BitLines),
        line: isize,
        from: isize,
        step: isize,
        on_line: bool,
        target: isize,
    ) -> Option<isize> {
        let ahead = (target - from) * step;
        let target = if on_line && ahead > 0 {
            ahead
        } else {
            isize::MAX
        };
        if step > 0 {
            self.scan::<true>(tables, line as usize, from, target)
        } else {
            self.scan::<false>(tables, line as usize, from, target)
        }
    }

    /// `jump_line` forwards (`FWD`: bit i of a read is the cell i ahead) or backwards (bit
    /// 63 - i is), `target` cells ahead or `isize::MAX`.
    #[inline(always)]
    fn scan<const FWD: bool>(
        &self,
        (table, plain): (&BitLines, &BitLines),
        l: usize,
        from: isize,
        target: isize,
    ) -> Option<isize> {
        // Cells 1..=ROUND ahead are tested per round; a read covers 0..SPAN, and the forced
        // test of cell i reads cell i - 1 (no corner cutting) or i + 1 (corner cutting).
        const ROUND: isize = SPAN as isize - 2;
        let mask = if FWD {
            ((1u64 << ROUND) - 1) << 1
        } else {
            ((1u64 << ROUND) - 1) << (63 - ROUND)
        };
        let read = |t: &BitLines, l: usize, at: isize| {
            if FWD {
                t.span(l, at)
            } else {
                t.span_back(l, at)
            }
        };
        let mut dist = 0isize;
        loop {
            let at = if FWD { from + dist } else { from - dist };
            // Plain and free: a cost grid's uniform cells may be blocked in an inflation.
            let free = read(table, l, at);
            let m = if self.weights.is_some() {
                read(plain, l, at) & free
            } else {
                free
            };
            let (a, b) = (read(table, l - 1, at), read(table, l + 1, at));
            // Forced: a side cell free after a blocked one (no corner cutting), or blocked
            // before a free one (corner cutting), in the direction of travel.
            let forced = match (FWD, self.corner_cutting) {
                (true, false) => ((!a << 1) & a) | ((!b << 1) & b),
                (true, true) => (!a & (a >> 1)) | (!b & (b >> 1)),
                (false, false) => ((!a >> 1) & a) | ((!b >> 1) & b),
                (false, true) => (!a & (a << 1)) | (!b & (b << 1)),
            };
            let stop = (forced | !m) & mask;
            if stop != 0 {
                let k = if FWD {
                    stop.trailing_zeros()
                } else {
                    stop.leading_zeros()
                };
                let hit = dist + k as isize;
                if target <= hit {
                    return Some(target);
                }
                let open = if FWD {
                    free >> k & 1 == 1
                } else {
                    free << k >> 63 == 1
                };
                return open.then_some(hit);
            }
            dist += ROUND;
            if target <= dist {
                return Some(target);
            }
        }
    }

    /// A diagonal jump: step while the move is legal, stopping at the goal, at a cell that is not
    /// plain, at a forced neighbour (corner cutting only) or where a straight jump along either
    /// component finds something.
    fn jump_diagonal(
        &self,
        (mut x, mut y): (isize, isize),
        (dx, dy): (isize, isize),
    ) -> Option<isize> {
        let mut k = 0;
        loop {
            let (nx, ny) = (x + dx, y + dy);
            if self.blocked(nx, ny)
                || (!self.corner_cutting && (self.blocked(nx, y) || self.blocked(x, ny)))
            {
                return None;
            }
            (x, y) = (nx, ny);
            k += 1;
            if (x, y) == self.goal || self.cost_boundary(x, y) {
                return Some(k);
            }
            if self.corner_cutting
                && ((self.blocked(x - dx, y) && !self.blocked(x - dx, y + dy))
                    || (self.blocked(x, y - dy) && !self.blocked(x + dx, y - dy)))
            {
                return Some(k);
            }
            if self.jump((x, y), (dx, 0)).is_some() || self.jump((x, y), (0, dy)).is_some() {
                return Some(k);
            }
        }
    }

    /// A diagonal jump that handles its jump points in place (warthog's `jps2`): at each cell
    /// `D` of the walk whose straight jumps find something, those jump points are generated
    /// through `emit(cell, direction, cost from the start of the walk)` and the walk goes on, so
    /// `D` itself is neither pushed nor expanded (its expansion would be those straight jumps
    /// and this walk). `D` is emitted itself only where it has more successors: the goal, a
    /// forced neighbour (corner cutting). Returns whether `emit` said stop (the goal).
    #[inline(always)]
    fn walk_diagonal(
        &self,
        (mut x, mut y): (isize, isize),
        (dx, dy): (isize, isize),
        mut emit: impl FnMut((isize, isize), usize, f64) -> Result<bool>,
    ) -> Result<bool> {
        let (diagonal, across, along) =
            (dir_index((dx, dy)), dir_index((dx, 0)), dir_index((0, dy)));
        let mut k = 0;
        loop {
            let (nx, ny) = (x + dx, y + dy);
            if self.blocked(nx, ny)
                || (!self.corner_cutting && (self.blocked(nx, y) || self.blocked(x, ny)))
            {
                return Ok(false);
            }
            (x, y) = (nx, ny);
            k += 1;
            let walked = k as f64 * SQRT_2;
            if (x, y) == self.goal
                || (self.corner_cutting
                    && ((self.blocked(x - dx, y) && !self.blocked(x - dx, y + dy))
                        || (self.blocked(x, y - dy) && !self.blocked(x + dx, y - dy))))
            {
                return emit((x, y), diagonal, walked);
            }
            if let Some(m) = self.jump((x, y), (dx, 0)) {
                if emit((x + dx * m, y), across, walked + m as f64)? {
                    return Ok(true);
                }
            }
            if let Some(m) = self.jump((x, y), (0, dy)) {
                if emit((x, y + dy * m), along, walked + m as f64)? {
                    return Ok(true);
                }
            }
        }
    }

    fn h(&self, (x, y): (isize, isize)) -> f64 {
        let octile = Heuristic::Octile.estimate_2d(
            (x - self.goal.0).unsigned_abs() as f64,
            (y - self.goal.1).unsigned_abs() as f64,
        );
        match &self.weights {
            None => octile,
            Some(w) => octile * w.min_cost,
        }
    }

    /// Cost of `k` moves in direction `d` from storage index `from` to `to`. With weights,
    /// every cell strictly between them is plain and so costs what `to` costs (each lies in the
    /// 3x3 neighbourhood of the next), and so does `from` when `k > 1`.
    #[inline]
    fn jump_cost(&self, from: usize, to: usize, d: (isize, isize), k: isize) -> f64 {
        let len = step_cost(d);
        match &self.weights {
            None => k as f64 * len,
            Some(w) => {
                let end = w.costs[to];
                w.model.step_cost(len, w.costs[from], end) + (k - 1) as f64 * len * end
            }
        }
    }
}

fn step_cost((dx, dy): (isize, isize)) -> f64 {
    if dx != 0 && dy != 0 {
        SQRT_2
    } else {
        1.0
    }
}

/// A* over the jump points from `start` (padded coordinates).
fn run(
    map: &Map<'_>,
    start: (isize, isize),
    budget: u64,
    nodes: &mut PagedNodes,
    open: &mut OpenList<OpenEntry>,
    stop: &Interrupt,
) -> Result<JumpOutcome> {
    let q = |(x, y): (isize, isize)| [x as u32, y as u32, 0];
    let (mut expanded, mut generated) = (0u64, 1u64);
    let mut status = SearchStatus::NoPath;
    let goal_idx = map.index(map.goal);
    let start_idx = map.index(start);
    let start_slot = nodes.slot(q(start))?;
    *nodes.g(start_slot) = 0.0;
    open.reset(map.h(start));
    open.push(OpenEntry::new(map.h(start), start_idx, start_slot))?;
    while let Some(entry) = open.pop()? {
        let (here, slot) = (entry.idx as usize, entry.slot as usize);
        let at = (here as isize / map.stride, here as isize % map.stride);
        let Some(g) = nodes.close(slot) else {
            continue;
        };
        let arrived = *nodes.parent(slot);
        expanded += 1;
        if expanded % STRIDE == 0 {
            stop.check()?;
        }
        if here == goal_idx {
            status = SearchStatus::Found;
            break;
        }
        if expanded >= budget {
            status = SearchStatus::BudgetExhausted;
            break;
        }
        let mut dirs = map.successors(at, arrived);
        // Offers `to`, reached in direction `dir` at `cost` from here; true when it is the goal
        // of an unweighted search, which then stops: its jump is a straight or diagonal-then-
        // straight walk, so its cost is the octile distance and the goal's f equals this node's,
        // the lowest in the list (the heuristic is consistent), so that g is optimal.
        let mut offer = |to: (isize, isize), dir: usize, cost: f64| -> Result<bool> {
            let idx = map.index(to);
            let ng = g + cost;
            let nslot = nodes.slot(q(to))?;
            // Closed records hold a negative g, so this also skips them.
            let old = nodes.g(nslot);
            if ng >= *old {
                return Ok(false);
            }
            *old = ng;
            *nodes.parent(nslot) = dir as u8;
            *nodes.link(nslot) = slot as u32;
            generated += 1;
            if idx == goal_idx && map.weights.is_none() {
                return Ok(true);
            }
            open.push(OpenEntry::new(ng + map.h(to), idx, nslot))?;
            Ok(false)
        };
        let mut reached = false;
        while dirs != 0 && !reached {
            let dir = dirs.trailing_zeros() as usize;
            dirs &= dirs - 1;
            let d = DIRS[dir];
            if d.0 != 0 && d.1 != 0 && map.weights.is_none() {
                reached = map.walk_diagonal(at, d, &mut offer)?;
                continue;
            }
            let Some(k) = map.jump(at, d) else {
                continue;
            };
            let to = (at.0 + d.0 * k, at.1 + d.1 * k);
            reached = offer(to, dir, map.jump_cost(here, map.index(to), d, k))?;
        }
        if reached {
            status = SearchStatus::Found;
            break;
        }
    }
    let memory_bytes = nodes.bytes() + open.capacity_bytes();
    let (path, jump_points, cost) = if status == SearchStatus::Found {
        let (jumps, cost) = jump_chain(map, nodes)?;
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
            elapsed_s: 0.0,
            fallback_used: false,
            memory_bytes,
        },
        jump_points,
    })
}

/// The jump points from start to goal (unpadded) and the goal's cost, read off the parent
/// links.
fn jump_chain(map: &Map<'_>, nodes: &mut PagedNodes) -> Result<(Vec<[usize; 3]>, f64)> {
    let unpad = |q: [u32; 3]| [q[0] as usize - 1, q[1] as usize - 1, 0];
    let mut slot = nodes.slot([map.goal.0 as u32, map.goal.1 as u32, 0])?;
    let cost = nodes.cost(slot);
    let mut chain = Vec::new();
    let mut at = unpad(nodes.coords(slot));
    memory::push(PATH, &mut chain, at)?;
    while *nodes.parent(slot) != NO_PARENT {
        slot = *nodes.link(slot) as usize;
        let back = unpad(nodes.coords(slot));
        // A jump point generated in place is reached diagonally first, then straight: the turn
        // is min(|dx|, |dy|) diagonal moves from its parent.
        let (dx, dy) = (
            at[0] as isize - back[0] as isize,
            at[1] as isize - back[1] as isize,
        );
        let k = dx.abs().min(dy.abs());
        if k != 0 && dx.abs() != dy.abs() {
            let turn = [
                (back[0] as isize + k * dx.signum()) as usize,
                (back[1] as isize + k * dy.signum()) as usize,
                0,
            ];
            memory::push(PATH, &mut chain, turn)?;
        }
        memory::push(PATH, &mut chain, back)?;
        at = back;
    }
    chain.reverse();
    Ok((chain, cost))
}

/// The jump points from the start to `goal` (padded coordinates; `pad` is taken off the
/// result) and the goal's cost, for 2D and 3D jump-point search. A node records only the
/// direction it was reached in (`step` gives its displacement and cost); its parent is the first
/// closed node back along that direction whose g plus the distance equals its g (the recorded
/// parent does; any other such node is an equally short way, and the cells between lie on the
/// jump that reached the node, so they are free).
pub(super) fn chain_back(
    nodes: &mut PagedNodes,
    goal: [u32; 3],
    pad: [usize; 3],
    step: impl Fn(u8) -> ([isize; 3], f64),
) -> Result<(Vec<[usize; 3]>, f64)> {
    chain_back_by(
        nodes,
        goal,
        pad,
        |dir| step(dir).0,
        |_, _, dir, k| k as f64 * step(dir).1,
    )
}

/// `chain_back` where `walk(back, at, dir, k)` is the cost of the `k` moves in direction `dir`
/// from `back` to `at` (padded coordinates), for weighted jumps.
fn chain_back_by(
    nodes: &mut PagedNodes,
    goal: [u32; 3],
    pad: [usize; 3],
    step: impl Fn(u8) -> [isize; 3],
    walk: impl Fn([u32; 3], [u32; 3], u8, isize) -> f64,
) -> Result<(Vec<[usize; 3]>, f64)> {
    let unpad = |q: [u32; 3]| -> [usize; 3] { std::array::from_fn(|k| q[k] as usize - pad[k]) };
    let mut at = goal;
    let goal_slot = nodes.slot(at)?;
    let cost = nodes.cost(goal_slot);
    let mut chain = Vec::new();
    memory::push(PATH, &mut chain, unpad(at))?;
    loop {
        let slot = nodes.slot(at)?;
        let (parent, g) = (*nodes.parent(slot), nodes.cost(slot));
        if parent == NO_PARENT {
            break;
        }
        let d = step(parent);
        let mut k = 1isize;
        loop {
            let back: [u32; 3] = std::array::from_fn(|i| (at[i] as isize - d[i] * k) as u32);
            let b = nodes.slot(back)?;
            // Closed: the sign bit of g is set.
            let closed = nodes.g(b).is_sign_negative();
            // The recorded parent matches exactly (its g plus the same sum, as the search
            // computed it); a node between it and `at` may match too, an equally short way.
            // Moves cost > 0, so g falls along the chain and it cannot loop.
            if closed && nodes.cost(b) + walk(back, at, parent, k) == g {
                at = back;
                break;
            }
            k += 1;
        }
        memory::push(PATH, &mut chain, unpad(at))?;
    }
    chain.reverse();
    Ok((chain, cost))
}

/// The full cell path through consecutive jump points (each pair on one line of moves).
pub(super) fn cells_between(jumps: &[[usize; 3]]) -> Result<Vec<[usize; 3]>> {
    let mut path = Vec::new();
    memory::push(PATH, &mut path, jumps[0])?;
    for w in jumps.windows(2) {
        let (a, b) = (w[0], w[1]);
        let d: [isize; 3] = std::array::from_fn(|k| (b[k] as isize - a[k] as isize).signum());
        let mut c = a;
        while c != b {
            c = std::array::from_fn(|k| c[k].wrapping_add_signed(d[k]));
            memory::push(PATH, &mut path, c)?;
        }
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::test_grids::{free_ends, random_grid, walk_cost};
    use crate::search::{astar, SearchOptions};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// Property: JPS finds A*'s optimal cost (A* is checked against Dijkstra), by a legal
        /// walk, under both corner rules, on grids narrower and wider than a 64-bit word.
        #[test]
        fn costs_equal_astar(
            nx in 1usize..140,
            ny in 1usize..20,
            density in 0u64..45,
            seed in any::<u64>(),
            cc in any::<bool>(),
            ends in any::<[u64; 2]>(),
        ) {
            let grid = random_grid(&[nx, ny], density, seed);
            let picked = free_ends(&grid, ends);
            prop_assume!(picked.is_some());
            let (s, g) = picked.unwrap();
            let mut ws = Workspace::default();
            let o = JumpOptions { corner_cutting: cc, max_expansions: None };
            let got = jps(&grid, &s, &g, &o, &mut ws, &Interrupt::never()).unwrap();
            let a = SearchOptions { corner_cutting: cc, ..Default::default() };
            let want = astar(&grid, &s, &g, &a, &mut ws, &Interrupt::never()).unwrap();
            prop_assert_eq!(got.outcome.status, want.status);
            if want.status == SearchStatus::Found {
                prop_assert!((got.outcome.cost - want.cost).abs() < 1e-9,
                    "{} vs {}", got.outcome.cost, want.cost);
                let walked = walk_cost(&grid, &got.outcome.path, cc);
                prop_assert!(walked.is_some_and(|c| (c - want.cost).abs() < 1e-9));
                let ends = |p: &[[usize; 3]]| (p[0], p[p.len() - 1]);
                prop_assert_eq!(ends(&got.outcome.path), ends(&got.jump_points));
            }
        }
    }

    #[test]
    fn directions_index_themselves() {
        for (i, &d) in DIRS.iter().enumerate() {
            assert_eq!(dir_index(d), i);
        }
    }

    #[test]
    fn corridors_longer_than_a_word() {
        let grid = OccupancyGrid::empty(&[300, 1]).unwrap();
        let mut ws = Workspace::default();
        let o = JumpOptions::default();
        let r = jps(&grid, &[299, 0], &[0, 0], &o, &mut ws, &Interrupt::never()).unwrap();
        assert_eq!((r.outcome.cost, r.outcome.path.len()), (299.0, 300));
        assert_eq!(r.jump_points, vec![[299, 0, 0], [0, 0, 0]]);
        // The start's jump generates the goal, which ends the search.
        assert_eq!(r.outcome.expanded, 1);
        let tall = OccupancyGrid::empty(&[1, 200]).unwrap();
        let r = jps(&tall, &[0, 3], &[0, 199], &o, &mut ws, &Interrupt::never()).unwrap();
        assert_eq!(r.outcome.cost, 196.0);
        let same = jps(&tall, &[0, 3], &[0, 3], &o, &mut ws, &Interrupt::never()).unwrap();
        assert_eq!((same.outcome.cost, same.outcome.path.len()), (0.0, 1));
    }

    #[test]
    fn rejects_3d_and_a_zero_budget() {
        let mut ws = Workspace::default();
        let g3 = OccupancyGrid::empty(&[3, 3, 3]).unwrap();
        let o = JumpOptions::default();
        assert!(jps(
            &g3,
            &[0, 0, 0],
            &[1, 1, 1],
            &o,
            &mut ws,
            &Interrupt::never()
        )
        .is_err());
        let g2 = OccupancyGrid::empty(&[3, 3]).unwrap();
        let zero = JumpOptions {
            max_expansions: Some(0),
            ..o
        };
        assert!(jps(&g2, &[0, 0], &[1, 1], &zero, &mut ws, &Interrupt::never()).is_err());
        let one = JumpOptions {
            max_expansions: Some(1),
            ..o
        };
        let r = jps(&g2, &[0, 0], &[2, 1], &one, &mut ws, &Interrupt::never()).unwrap();
        assert_eq!(r.outcome.status, SearchStatus::BudgetExhausted);
    }
}
