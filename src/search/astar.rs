//! A* on an occupancy grid (paper: f(n) = g(n) + h(n) and its weighted variants), 2D and 3D,
//! with moves costing their length or, on a cost grid, what its cost model says (issue 20).
use super::heuristic::Heuristic;
use super::neighborhood::{five_direction_mask, goal_angle, moves_with, MoveSet, Neighborhood};
use super::open_list::{Keyed, OpenList};
use super::status::SearchStatus;
use super::weighting::{WeightPlan, Weighting};
use super::workspace::{PagedNodes, Workspace, NO_PARENT, PATH};
use crate::error::Result;
use crate::grid::{Connectivity, CostGrid, CostModel, OccupancyGrid};
use crate::interrupt::{Interrupt, STRIDE};
use crate::invalid;
use crate::memory;
use std::time::Instant;

/// Options of a search; `Default` is optimal octile A* without corner cutting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    pub heuristic: Heuristic,
    pub weighting: Weighting,
    pub corner_cutting: bool,
    pub max_expansions: Option<u64>,
    pub neighborhood: Neighborhood,
    /// The neighbours a move may reach; None is every one (8 in 2D, 26 in 3D).
    pub connectivity: Option<Connectivity>,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            heuristic: Heuristic::Octile,
            weighting: Weighting::Constant(1.0),
            corner_cutting: false,
            max_expansions: None,
            neighborhood: Neighborhood::Full,
            connectivity: None,
        }
    }
}

impl SearchOptions {
    pub fn validate(&self, grid: &OccupancyGrid) -> Result<()> {
        self.weighting.validate()?;
        if self.max_expansions == Some(0) {
            return Err(invalid!(
                "max_expansions: must be a positive integer or None, got 0"
            ));
        }
        if matches!(self.neighborhood, Neighborhood::FiveDirection { .. }) && grid.ndim() != 2 {
            return Err(invalid!(
                "neighborhood: the five-direction rule is defined for 2D grids only"
            ));
        }
        self.connectivity_for(grid)?;
        Ok(())
    }

    /// The connectivity on `grid`: the one asked for, which must suit its dimension, or all.
    pub fn connectivity_for(&self, grid: &OccupancyGrid) -> Result<Connectivity> {
        match self.connectivity {
            None => Ok(Connectivity::full(grid.ndim())),
            Some(c) => Connectivity::from_count(c.count(), grid.ndim()),
        }
    }
}

/// What a move costs: its length (1, sqrt 2, sqrt 3) on an occupancy grid, or what a cost
/// model makes of the two cells' costs on a cost grid.
#[derive(Debug, Clone, Copy)]
pub enum MoveCosts<'a> {
    Length,
    /// The costs (of the planning grid's shape; its blocked cells may be more, as an
    /// inflation's are) and the model.
    Cells(&'a CostGrid, CostModel),
}

impl MoveCosts<'_> {
    /// Checks that the costs belong to `grid` (same shape, hence the same storage order).
    pub fn check(&self, grid: &OccupancyGrid) -> Result<()> {
        match self {
            MoveCosts::Cells(c, _) if c.shape() != grid.shape() => Err(invalid!(
                "costs: shape {:?} differs from the grid's {:?}",
                c.shape(),
                grid.shape()
            )),
            _ => Ok(()),
        }
    }

    /// The factor that makes a distance in cells a lower bound of the cost: 1 for lengths, the
    /// smallest cost for a cost grid (0 when a cell costs nothing: Dijkstra).
    pub fn scale(&self) -> f64 {
        match self {
            MoveCosts::Length => 1.0,
            MoveCosts::Cells(c, _) if c.min_cost().is_finite() => c.min_cost(),
            MoveCosts::Cells(..) => 0.0,
        }
    }
}

/// What a search returns. `path` holds cells (z = 0 in 2D), start to goal, empty unless found.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchOutcome {
    pub status: SearchStatus,
    pub path: Vec<[usize; 3]>,
    pub cost: f64,
    pub expanded: u64,
    pub generated: u64,
    pub elapsed_s: f64,
    /// The five-direction search failed and the full neighbourhood found the result.
    pub fallback_used: bool,
    /// Bytes of search memory the query used.
    pub memory_bytes: usize,
}

/// An open-list entry: f as its bit pattern, the cell's storage index and its record's slot.
/// The open list pops the lowest f; among equal f the latest pushed (see `open_list`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct OpenEntry {
    f_bits: u64,
    pub(crate) idx: u32,
    pub(crate) slot: u32,
}

impl OpenEntry {
    #[inline]
    pub(crate) fn new(f: f64, idx: usize, slot: usize) -> Self {
        Self {
            f_bits: f.to_bits(),
            idx: idx as u32,
            slot: slot as u32,
        }
    }
}

impl Keyed for OpenEntry {
    #[inline]
    fn key_bits(&self) -> u64 {
        self.f_bits
    }
}

/// Plans from `start` to `goal` (cell coordinates, `ndim` of them). Validates its input and
/// returns an error rather than panicking; "no path" is a status. `stop` is polled every
/// `interrupt::STRIDE` expansions.
pub fn astar(
    grid: &OccupancyGrid,
    start: &[i64],
    goal: &[i64],
    options: &SearchOptions,
    ws: &mut Workspace,
    stop: &Interrupt,
) -> Result<SearchOutcome> {
    astar_with(
        grid,
        MoveCosts::Length,
        start,
        &[goal.to_vec()],
        options,
        ws,
        stop,
    )
}

/// `astar` with move costs `costs` and one or more goals: the path to the cheapest goal to
/// reach. With several goals h is the least estimate over them (still consistent), and the
/// weighting must be constant and the neighbourhood full (the paper's weightings and Table 1
/// are defined for one goal).
pub fn astar_with(
    grid: &OccupancyGrid,
    costs: MoveCosts<'_>,
    start: &[i64],
    goals: &[Vec<i64>],
    options: &SearchOptions,
    ws: &mut Workspace,
    stop: &Interrupt,
) -> Result<SearchOutcome> {
    let clock = Instant::now();
    options.validate(grid)?;
    costs.check(grid)?;
    let s = grid.free_cell("start", start)?;
    let Some(first) = goals.first() else {
        return Err(invalid!("goal: expected at least one goal cell, got none"));
    };
    let g = grid.free_cell("goal", first)?;
    let mut targets = Vec::with_capacity(goals.len());
    for p in goals {
        targets.push(grid.free_cell("goal", p)?);
    }
    if targets.len() > 1
        && (!matches!(options.weighting, Weighting::Constant(_))
            || options.neighborhood != Neighborhood::Full)
    {
        return Err(invalid!(
            "goal: several goals need the constant weighting and the full neighbourhood"
        ));
    }
    let plan = options.weighting.plan(grid, s, g)?;
    let budget = match (options.max_expansions, plan.budget()) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    let connectivity = options.connectivity_for(grid)?;
    let mv = moves_with(grid, options.corner_cutting, connectivity);
    // The exact empty-grid distance of the connectivity stands for "octile" (Manhattan with
    // 4/6 neighbours, the face-diagonal count with 18).
    let heuristic = match (options.heuristic, connectivity.max_axes()) {
        (Heuristic::Octile, 1) => Heuristic::Manhattan,
        (h, _) => h,
    };
    let mut query = Query {
        grid,
        start: s,
        goal: g,
        goals: targets,
        costs,
        heuristic,
        eighteen: heuristic == Heuristic::Octile && connectivity == Connectivity::Eighteen,
        plan,
        moves: &mv,
        five_direction: matches!(options.neighborhood, Neighborhood::FiveDirection { .. }),
        budget,
        stop,
    };
    let mut out = search(&query, ws)?;
    if out.status == SearchStatus::NoPath
        && options.neighborhood == (Neighborhood::FiveDirection { strict: false })
    {
        query.five_direction = false;
        query.budget = budget.map(|b| b.saturating_sub(out.expanded).max(1));
        let full = search(&query, ws)?;
        out = SearchOutcome {
            expanded: out.expanded + full.expanded,
            generated: out.generated + full.generated,
            fallback_used: true,
            memory_bytes: out.memory_bytes.max(full.memory_bytes),
            ..full
        };
    }
    out.elapsed_s = clock.elapsed().as_secs_f64();
    Ok(out)
}

/// One search run: everything fixed for the query.
struct Query<'a> {
    grid: &'a OccupancyGrid,
    start: [usize; 3],
    goal: [usize; 3],
    goals: Vec<[usize; 3]>,
    costs: MoveCosts<'a>,
    heuristic: Heuristic,
    /// The octile heuristic under 18-connectivity: `Connectivity::Eighteen.distance`.
    eighteen: bool,
    plan: WeightPlan,
    moves: &'a MoveSet,
    five_direction: bool,
    budget: Option<u64>,
    stop: &'a Interrupt<'a>,
}

/// How the loop prices a move; monomorphised so that the occupancy search stays as it was.
pub(crate) trait StepCost: Copy {
    /// What the cell at storage index `here` contributes to each move out of it.
    fn from(self, here: usize) -> f64;
    /// The cost of a move of length `len` from a cell contributing `from` into `there`.
    fn step(self, len: f64, from: f64, there: usize) -> f64;
    /// A lower bound of the cost from a distance `h` in cells.
    fn bound(self, h: f64) -> f64;
    /// The open list's key of `f`: `f` times a power of two (so the order is exactly f's)
    /// that brings a typical move's cost near 1, the scale the list's buckets are made for.
    fn key(self, f: f64) -> f64;
}

#[derive(Clone, Copy)]
pub(crate) struct ByLength;

impl StepCost for ByLength {
    #[inline(always)]
    fn from(self, _: usize) -> f64 {
        0.0
    }
    #[inline(always)]
    fn step(self, len: f64, _: f64, _: usize) -> f64 {
        len
    }
    #[inline(always)]
    fn bound(self, h: f64) -> f64 {
        h
    }
    #[inline(always)]
    fn key(self, f: f64) -> f64 {
        f
    }
}

/// Cell costs under the mean (`ENTER = false`) or the enter model, `CostModel::step_cost`.
#[derive(Clone, Copy)]
pub(crate) struct ByCells<'a, const ENTER: bool> {
    pub(crate) costs: &'a [f64],
    pub(crate) scale: f64,
    pub(crate) key: f64,
}

impl<const ENTER: bool> StepCost for ByCells<'_, ENTER> {
    #[inline(always)]
    fn from(self, here: usize) -> f64 {
        if ENTER {
            0.0
        } else {
            self.costs[here]
        }
    }
    #[inline(always)]
    fn step(self, len: f64, from: f64, there: usize) -> f64 {
        let model = if ENTER {
            CostModel::Enter
        } else {
            CostModel::Mean
        };
        model.step_cost(len, from, self.costs[there])
    }
    #[inline(always)]
    fn bound(self, h: f64) -> f64 {
        h * self.scale
    }
    #[inline(always)]
    fn key(self, f: f64) -> f64 {
        f * self.key
    }
}

/// The power of two nearest to 1 / `typical` (1 for a typical cost of 0 or beyond f64's
/// normal range), which `StepCost::key` multiplies f by.
pub(crate) fn key_scale(typical: f64) -> f64 {
    if typical > 0.0 && typical.is_finite() {
        2f64.powi(-(typical.log2().round() as i32).clamp(-1000, 1000))
    } else {
        1.0
    }
}

/// Neighbour records by slot offset: a move that stays in the node's page (most of them, also
/// from a node on a page's face) moves its slot by a fixed offset; the others go through the
/// page table.
pub(crate) struct PageSteps {
    in_page: Vec<isize>,
    /// Per set of page faces a cell lies on (bit 2k: the low face along axis k, 2k + 1: the
    /// high one), the moves that leave the page.
    leaving: Vec<u32>,
    shift: [u32; 3],
    mask: [u32; 3],
}

impl PageSteps {
    pub(crate) fn new(nodes: &PagedNodes, moves: &MoveSet) -> Self {
        let shift = nodes.shift();
        let in_page = moves
            .moves
            .iter()
            .map(|m| {
                ((m.delta[0] as isize) << (shift[1] + shift[2]))
                    + ((m.delta[1] as isize) << shift[2])
                    + m.delta[2] as isize
            })
            .collect();
        let leaving = (0..64usize)
            .map(|f| {
                moves.moves.iter().enumerate().fold(0u32, |bits, (i, m)| {
                    let out = (0..3).any(|k| {
                        (f >> (2 * k) & 1 == 1 && m.delta[k] < 0)
                            || (f >> (2 * k + 1) & 1 == 1 && m.delta[k] > 0)
                    });
                    bits | u32::from(out) << i
                })
            })
            .collect();
        Self {
            in_page,
            leaving,
            shift,
            mask: shift.map(|b| (1u32 << b) - 1),
        }
    }

    /// The moves from the cell at padded coordinates `q` that leave its page.
    #[inline(always)]
    pub(crate) fn leaving(&self, q: [u32; 3]) -> u32 {
        let faces = (0..3).fold(0usize, |f, k| {
            let l = q[k] & self.mask[k];
            let on = self.shift[k] != 0;
            f | usize::from(on && l == 0) << (2 * k)
                | usize::from(on && l == self.mask[k]) << (2 * k + 1)
        });
        self.leaving[faces]
    }

    /// The slot of neighbour `nq`, reached from `slot` by move `dir` (`crossing` is
    /// `leaving` of the node).
    #[inline(always)]
    pub(crate) fn slot(
        &self,
        nodes: &mut PagedNodes,
        crossing: u32,
        slot: usize,
        dir: usize,
        nq: [u32; 3],
    ) -> Result<usize> {
        if crossing >> dir & 1 == 0 {
            Ok(slot.wrapping_add_signed(self.in_page[dir]))
        } else {
            nodes.slot(nq)
        }
    }
}

fn search(query: &Query<'_>, ws: &mut Workspace) -> Result<SearchOutcome> {
    let (nodes, open) = ws.prepare(query.grid)?;
    let three = query.grid.ndim() == 3;
    let many = query.goals.len() > 1;
    let scale = query.costs.scale();
    let key = match query.costs {
        MoveCosts::Cells(c, _) => key_scale(c.mean_cost()),
        MoveCosts::Length => 1.0,
    };
    macro_rules! dispatch {
        ($cost:expr) => {
            match (three, many) {
                (true, true) => run::<true, true, _>(query, $cost, nodes, open),
                (true, false) => run::<true, false, _>(query, $cost, nodes, open),
                (false, true) => run::<false, true, _>(query, $cost, nodes, open),
                (false, false) => run::<false, false, _>(query, $cost, nodes, open),
            }
        };
    }
    match query.costs {
        MoveCosts::Length => dispatch!(ByLength),
        MoveCosts::Cells(c, CostModel::Mean) => dispatch!(ByCells::<false> {
            costs: c.costs(),
            scale,
            key
        }),
        MoveCosts::Cells(c, CostModel::Enter) => dispatch!(ByCells::<true> {
            costs: c.costs(),
            scale,
            key
        }),
    }
}

/// The search loop, specialised for 2D (`THREE = false`: z is constant, 2D distances), for one
/// goal or several (`MANY`: h is the least estimate over the goals, the goal test a look-up)
/// and for how moves are priced. Legality is read from the occupancy bytes; a neighbour in the
/// node's own page is reached by a fixed slot offset (most of them, also for a node on a page's
/// face), the others through the page table.
fn run<const THREE: bool, const MANY: bool, C: StepCost>(
    query: &Query<'_>,
    price: C,
    nodes: &mut PagedNodes,
    open: &mut OpenList<OpenEntry>,
) -> Result<SearchOutcome> {
    let Query {
        grid,
        start,
        goal,
        heuristic,
        plan,
        moves,
        ..
    } = *query;
    let pad = grid.pad();
    let to_padded = |p: [usize; 3]| -> [u32; 3] { std::array::from_fn(|k| (p[k] + pad[k]) as u32) };
    let sq = to_padded(start);
    let mut gq = to_padded(goal);
    let goal_f = gq.map(f64::from);
    let targets: Vec<[f64; 3]> = query
        .goals
        .iter()
        .map(|&p| to_padded(p).map(f64::from))
        .collect();
    let mut goal_cells: Vec<usize> = targets
        .iter()
        .map(|t| grid.padded_index(t.map(|v| v as u32)))
        .collect();
    goal_cells.sort_unstable();
    let cells = grid.cells();
    let budget = query.budget.unwrap_or(u64::MAX);
    let (mut expanded, mut generated) = (0u64, 1u64);
    let mut status = SearchStatus::NoPath;
    let estimate = |d: [f64; 3]| {
        let h = if THREE {
            if query.eighteen {
                Connectivity::Eighteen.distance(d)
            } else {
                heuristic.estimate(d)
            }
        } else {
            heuristic.estimate_2d(d[0], d[1])
        };
        price.bound(h)
    };
    let nearest = |q: [f64; 3]| {
        targets
            .iter()
            .map(|t| estimate(std::array::from_fn(|k| (q[k] - t[k]).abs())))
            .fold(f64::INFINITY, f64::min)
    };

    let steps = PageSteps::new(nodes, moves);

    let start_idx = grid.padded_index(sq);
    let goal_idx = grid.padded_index(gq);
    let start_slot = nodes.slot(sq)?;
    *nodes.g(start_slot) = 0.0;
    open.reset(price.key(if MANY {
        nearest(sq.map(f64::from))
    } else {
        estimate(std::array::from_fn(|k| {
            (f64::from(sq[k]) - goal_f[k]).abs()
        }))
    }));
    open.push(OpenEntry::new(0.0, start_idx, start_slot))?;
    while let Some(entry) = open.pop()? {
        let (here, slot) = (entry.idx as usize, entry.slot as usize);
        let Some(gcur) = nodes.close(slot) else {
            continue;
        };
        expanded += 1;
        if expanded % STRIDE == 0 {
            query.stop.check()?;
        }
        if if MANY {
            goal_cells.binary_search(&here).is_ok()
        } else {
            here == goal_idx
        } {
            status = SearchStatus::Found;
            if MANY {
                gq = nodes.coords(slot);
            }
            break;
        }
        if expanded >= budget {
            status = SearchStatus::BudgetExhausted;
            break;
        }
        let q = nodes.coords(slot);
        let mut bits = moves.legal(cells, here);
        if query.five_direction {
            let alpha = goal_angle(goal_f[0] - f64::from(q[0]), goal_f[1] - f64::from(q[1]));
            bits &= u32::from(five_direction_mask(alpha));
        }
        let crossing = steps.leaving(q);
        let from = price.from(here);
        while bits != 0 {
            let dir = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let m = &moves.moves[dir];
            let nq: [u32; 3] = std::array::from_fn(|k| q[k].wrapping_add_signed(m.delta[k]));
            let there = here.wrapping_add_signed(m.offset);
            let ng = gcur + price.step(m.cost, from, there);
            let nslot = steps.slot(nodes, crossing, slot, dir, nq)?;
            // Closed records hold a negative g, so this also skips them.
            let g = nodes.g(nslot);
            if ng >= *g {
                continue;
            }
            *g = ng;
            *nodes.parent(nslot) = dir as u8;
            let h = if MANY {
                plan.weight(|| 0.0, expanded) * nearest(nq.map(f64::from))
            } else {
                let dz = if THREE {
                    (f64::from(nq[2]) - goal_f[2]).abs()
                } else {
                    0.0
                };
                let d = [
                    (f64::from(nq[0]) - goal_f[0]).abs(),
                    (f64::from(nq[1]) - goal_f[1]).abs(),
                    dz,
                ];
                let w = plan.weight(
                    || (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt(),
                    expanded,
                );
                w * estimate(d)
            };
            open.push(OpenEntry::new(price.key(ng + h), there, nslot))?;
            generated += 1;
        }
    }

    let memory_bytes = nodes.bytes() + open.capacity_bytes();
    let (path, cost) = if status == SearchStatus::Found {
        let mut q = gq;
        let goal_slot = nodes.slot(q)?;
        let cost = nodes.cost(goal_slot);
        let mut path = Vec::new();
        memory::push(
            PATH,
            &mut path,
            std::array::from_fn(|k| (q[k] as usize) - pad[k]),
        )?;
        loop {
            let slot = nodes.slot(q)?;
            let parent = *nodes.parent(slot);
            if parent == NO_PARENT {
                break;
            }
            let d = moves.moves[parent as usize].delta;
            q = std::array::from_fn(|k| q[k].wrapping_add_signed(-d[k]));
            memory::push(
                PATH,
                &mut path,
                std::array::from_fn(|k| (q[k] as usize) - pad[k]),
            )?;
        }
        path.reverse();
        (path, cost)
    } else {
        (Vec::new(), f64::INFINITY)
    };
    Ok(SearchOutcome {
        status,
        path,
        cost,
        expanded,
        generated,
        elapsed_s: 0.0,
        fallback_used: false,
        memory_bytes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::test_grids::random_grid;

    fn run(grid: &OccupancyGrid, s: &[i64], g: &[i64], o: SearchOptions) -> SearchOutcome {
        astar(
            grid,
            s,
            g,
            &o,
            &mut Workspace::default(),
            &Interrupt::never(),
        )
        .unwrap()
    }

    /// Reference Dijkstra over an explicit edge list (independent of the search's move table).
    fn dijkstra(grid: &OccupancyGrid, s: [i64; 3], g: [i64; 3], corner_cutting: bool) -> f64 {
        let dims = grid.dims();
        let three = grid.ndim() == 3;
        let id = |p: [i64; 3]| ((p[0] * dims[1] as i64 + p[1]) * dims[2] as i64 + p[2]) as usize;
        let mut dist = vec![f64::INFINITY; grid.cell_count()];
        let mut done = vec![false; grid.cell_count()];
        dist[id(s)] = 0.0;
        while let Some(u) = (0..dist.len())
            .filter(|&i| !done[i] && dist[i].is_finite())
            .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
        {
            done[u] = true;
            let p = [
                (u / (dims[1] * dims[2])) as i64,
                ((u / dims[2]) % dims[1]) as i64,
                (u % dims[2]) as i64,
            ];
            for dx in -1i64..=1 {
                for dy in -1i64..=1 {
                    for dz in if three { -1i64..=1 } else { 0..=0 } {
                        let d = [dx, dy, dz];
                        if d == [0, 0, 0] {
                            continue;
                        }
                        let t = [p[0] + dx, p[1] + dy, p[2] + dz];
                        if grid.is_blocked(t) {
                            continue;
                        }
                        let legal = corner_cutting
                            || (0..8).all(|m: i64| {
                                let c = [
                                    p[0] + dx * (m & 1),
                                    p[1] + dy * (m >> 1 & 1),
                                    p[2] + dz * (m >> 2 & 1),
                                ];
                                !grid.is_blocked(c)
                            });
                        if legal {
                            let c = (d.iter().map(|v| v * v).sum::<i64>() as f64).sqrt();
                            let v = id(t);
                            dist[v] = dist[v].min(dist[u] + c);
                        }
                    }
                }
            }
        }
        dist[id(g)]
    }

    #[test]
    fn optimal_costs_equal_reference_dijkstra() {
        // Shapes within one page, across page borders, and one cell wide.
        let shapes: [&[usize]; 8] = [
            &[12, 9],
            &[6, 5, 4],
            &[40, 37],
            &[17, 9, 10],
            &[1, 45],
            &[45, 1],
            &[1, 1, 20],
            &[33, 2],
        ];
        for seed in 0..48u64 {
            let shape = shapes[seed as usize % shapes.len()];
            let grid = random_grid(shape, if shape.contains(&1) { 10 } else { 25 }, seed);
            let free: Vec<[i64; 3]> = (0..grid.cell_count())
                .map(|i| {
                    let d = grid.dims();
                    [
                        (i / (d[1] * d[2])) as i64,
                        ((i / d[2]) % d[1]) as i64,
                        (i % d[2]) as i64,
                    ]
                })
                .filter(|&p| !grid.is_blocked(p))
                .collect();
            if free.len() < 2 {
                continue;
            }
            let (s, g) = (free[0], free[free.len() - 1]);
            let nd = grid.ndim();
            for cc in [false, true] {
                let want = dijkstra(&grid, s, g, cc);
                let o = SearchOptions {
                    corner_cutting: cc,
                    ..Default::default()
                };
                let got = run(&grid, &s[..nd], &g[..nd], o);
                if want.is_finite() {
                    assert_eq!(got.status, SearchStatus::Found);
                    assert!(
                        (got.cost - want).abs() < 1e-9,
                        "seed {seed} cc {cc}: {} vs {want}",
                        got.cost
                    );
                    assert_eq!(got.path.first().map(|p| p.map(|v| v as i64)), Some(s));
                } else {
                    assert_eq!(got.status, SearchStatus::NoPath);
                    assert!(got.path.is_empty());
                }
            }
        }
    }

    #[test]
    fn a_reused_workspace_gives_what_a_fresh_one_gives() {
        for shape in [&[70usize, 53][..], &[19, 18, 17]] {
            let grid = random_grid(shape, 20, 3);
            let d = grid.dims();
            let mut ws = Workspace::default();
            let mut x = 99u64;
            let mut cell = || loop {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                let p = [0, 1, 2].map(|k| (x >> (16 * k)) as i64 % d[k] as i64);
                if !grid.is_blocked(p) {
                    return p[..grid.ndim()].to_vec();
                }
            };
            for i in 0..30 {
                let (s, g) = (cell(), cell());
                let o = SearchOptions {
                    corner_cutting: i % 2 == 0,
                    max_expansions: (i % 5 == 0).then_some(40),
                    ..Default::default()
                };
                let reused = astar(&grid, &s, &g, &o, &mut ws, &Interrupt::never()).unwrap();
                let fresh = run(&grid, &s, &g, o);
                assert_eq!(
                    (reused.status, &reused.path, reused.cost, reused.expanded),
                    (fresh.status, &fresh.path, fresh.cost, fresh.expanded),
                    "query {i}: {s:?} -> {g:?}"
                );
            }
        }
    }

    #[test]
    fn start_equals_goal_and_budget() {
        let grid = OccupancyGrid::empty(&[10, 10]).unwrap();
        let r = run(&grid, &[3, 3], &[3, 3], SearchOptions::default());
        assert_eq!(
            (r.status, r.cost, r.path.len()),
            (SearchStatus::Found, 0.0, 1)
        );
        let o = SearchOptions {
            max_expansions: Some(3),
            heuristic: Heuristic::Zero,
            ..Default::default()
        };
        let r = run(&grid, &[0, 0], &[9, 9], o);
        assert_eq!((r.status, r.expanded), (SearchStatus::BudgetExhausted, 3));
    }

    #[test]
    fn five_direction_falls_back_in_a_u_trap() {
        // A U open to the west around the start; the goal lies east behind the U's bottom.
        let mut flags = vec![false; 15 * 15];
        for y in 4..=10 {
            flags[9 * 15 + y] = true;
        }
        for x in 4..=9 {
            flags[x * 15 + 4] = true;
            flags[x * 15 + 10] = true;
        }
        let grid = OccupancyGrid::from_blocked(&[15, 15], flags).unwrap();
        let strict = SearchOptions {
            neighborhood: Neighborhood::FiveDirection { strict: true },
            ..Default::default()
        };
        let r = run(&grid, &[7, 7], &[13, 7], strict);
        assert_eq!(r.status, SearchStatus::NoPath);
        let lenient = SearchOptions {
            neighborhood: Neighborhood::FiveDirection { strict: false },
            ..Default::default()
        };
        let r = run(&grid, &[7, 7], &[13, 7], lenient);
        assert_eq!(r.status, SearchStatus::Found);
        assert!(r.fallback_used);
    }

    #[test]
    fn rejects_bad_options() {
        let grid = OccupancyGrid::empty(&[4, 4, 4]).unwrap();
        let mut ws = Workspace::default();
        let five = SearchOptions {
            neighborhood: Neighborhood::FiveDirection { strict: true },
            ..Default::default()
        };
        assert!(astar(
            &grid,
            &[0, 0, 0],
            &[1, 1, 1],
            &five,
            &mut ws,
            &Interrupt::never()
        )
        .is_err());
        let zero = SearchOptions {
            max_expansions: Some(0),
            ..Default::default()
        };
        assert!(astar(
            &grid,
            &[0, 0, 0],
            &[1, 1, 1],
            &zero,
            &mut ws,
            &Interrupt::never()
        )
        .is_err());
        assert!(astar(
            &grid,
            &[0, 0],
            &[1, 1, 1],
            &SearchOptions::default(),
            &mut ws,
            &Interrupt::never()
        )
        .is_err());
    }
}
