//! Rapidly-exploring random trees in the grid's continuous space (the paper's RRT baseline,
//! method 3, Tables 8–11), and RRT* as the stronger, asymptotically optimal option.
//!
//! RRT (LaValle 1998): sample a point (the goal with probability `goal_bias`), extend the
//! nearest tree vertex toward it by at most `step`, keep the new vertex when the segment passes
//! `line_of_sight` on the voxel grid; connect to the goal when it is within `step` and visible,
//! and stop there. RRT* (Karaman & Frazzoli 2011): the new vertex takes the cheapest visible
//! parent within radius `min(step, gamma (ln n / n)^(1/d))` and rewires its neighbours; it runs
//! the whole sample budget and returns the cheapest goal connection. `gamma` is OMPL's:
//! `rewire_factor * 2 (1 + 1/d)^(1/d) (free volume / unit-ball volume)^(1/d)`.
//!
//! A run ends at the goal (RRT), when `max_samples` are drawn, or, only when one is given, at
//! the wall-clock `time_limit_s`; `RrtOutcome::stopped_by` says which. Without a time limit a
//! seeded run is the same on every machine.
//!
//! With `radius` r > 0 every segment the tree accepts (extensions, goal connections, RRT*
//! choose-parent and rewiring) has exact clearance >= r (`SegmentTest`; the corner rule is
//! then replaced, so `corner_cutting` must be false as for the grid planners), and a new vertex
//! is first tested on its own (clearance >= r, a cheap rejection); the start and the goal must
//! keep r too. The returned path is made of tree edges, so it keeps r along its whole polyline.
//! Radius 0 is `line_of_sight` under the corner rule, exactly as without it.
//!
//! Search return rate counts: every candidate vertex tested (each extension's new point and
//! each goal connection) is `examined`; each that passed the collision check and joined the
//! tree is `accepted`.
use crate::error::Result;
use crate::grid::clearance::SegmentTest;
use crate::grid::OccupancyGrid;
use crate::interrupt::{Interrupt, STRIDE};
use crate::invalid;
use crate::memory;
use crate::rng::Rng;
use crate::search::radius::{check_clear_cell, check_radius};
use crate::search::{check_time_limit, SearchStatus, StopReason};
use std::time::Instant;

/// Which tree planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RrtVariant {
    /// Goal-biased RRT, stops at the first connection.
    Rrt,
    /// RRT* with choose-parent and rewiring, runs the whole budget.
    RrtStar,
}

/// Tunables of [`rrt`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtOptions {
    pub variant: RrtVariant,
    /// Longest extension, cells (> 0).
    pub step: f64,
    /// Probability of sampling the goal itself, in [0, 1].
    pub goal_bias: f64,
    /// Most samples drawn, 1 to [`MAX_SAMPLES`].
    pub max_samples: u64,
    /// Optional wall-clock limit, seconds (finite, > 0); `None` runs the whole budget.
    pub time_limit_s: Option<f64>,
    pub seed: u64,
    /// Corner rule of the segment checks (as in `line_of_sight`).
    pub corner_cutting: bool,
    /// RRT* radius multiplier (OMPL's default 1.1; must exceed 1 for the optimality guarantee).
    pub rewire_factor: f64,
    /// Clearance (cells) every accepted segment keeps from blocked cubes and the border; 0 is
    /// `line_of_sight`.
    pub radius: f64,
}

impl Default for RrtOptions {
    fn default() -> Self {
        Self {
            variant: RrtVariant::Rrt,
            step: 20.0,
            goal_bias: 0.05,
            max_samples: 200_000,
            time_limit_s: None,
            seed: 0,
            corner_cutting: false,
            rewire_factor: 1.1,
            radius: 0.0,
        }
    }
}

impl RrtOptions {
    pub fn validate(&self) -> Result<()> {
        if !(self.step > 0.0 && self.step.is_finite()) {
            return Err(invalid!(
                "step: must be a positive number of cells, got {}",
                self.step
            ));
        }
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return Err(invalid!(
                "goal_bias: must be a probability in [0, 1], got {}",
                self.goal_bias
            ));
        }
        if self.max_samples == 0 || self.max_samples > MAX_SAMPLES {
            return Err(invalid!(
                "max_samples: must be an integer from 1 to {MAX_SAMPLES}, got {}",
                self.max_samples
            ));
        }
        check_time_limit(self.time_limit_s)?;
        if !(self.rewire_factor > 0.0 && self.rewire_factor.is_finite()) {
            return Err(invalid!(
                "rewire_factor: must be a positive number, got {}",
                self.rewire_factor
            ));
        }
        check_radius(self.radius, self.corner_cutting)
    }
}

/// What a tree search returns; `path` runs from start to goal (empty unless found).
#[derive(Debug, Clone, PartialEq)]
pub struct RrtOutcome {
    pub status: SearchStatus,
    pub path: Vec<[f64; 3]>,
    /// Euclidean length of `path` (infinity when not found).
    pub cost: f64,
    pub samples: u64,
    pub tree_size: usize,
    pub examined: u64,
    pub accepted: u64,
    pub elapsed_s: f64,
    pub seed: u64,
    pub memory_bytes: usize,
    /// What ended the run: the goal (RRT), the sample budget, or the time limit.
    pub stopped_by: StopReason,
}

/// Most samples a run may draw: the tree keeps a vertex per accepted sample, and without a
/// time limit the budget is the only bound on the work.
pub const MAX_SAMPLES: u64 = 10_000_000;

const NO_PARENT: u32 = u32::MAX;

#[derive(Debug, Clone, Copy)]
struct Vertex {
    p: [f64; 3],
    parent: u32,
    cost: f64,
}

/// Plans from cell `start` to cell `goal` (integer coordinates, `ndim` of them). `stop` is
/// polled, and the tree's room for the next samples allocated fallibly, every `STRIDE` samples.
pub fn rrt(
    grid: &OccupancyGrid,
    start: &[i64],
    goal: &[i64],
    opts: &RrtOptions,
    stop: &Interrupt,
) -> Result<RrtOutcome> {
    let clock = Instant::now();
    opts.validate()?;
    let s = check_clear_cell(grid, "start", start, opts.radius)?.map(|v| v as f64);
    let g = check_clear_cell(grid, "goal", goal, opts.radius)?.map(|v| v as f64);
    let three = grid.ndim() == 3;
    let dims = grid.dims();
    let hi: [f64; 3] = std::array::from_fn(|k| (dims[k] - 1) as f64);
    if s == g {
        return Ok(RrtOutcome {
            status: SearchStatus::Found,
            path: vec![s],
            cost: 0.0,
            samples: 0,
            tree_size: 1,
            examined: 0,
            accepted: 0,
            elapsed_s: clock.elapsed().as_secs_f64(),
            seed: opts.seed,
            memory_bytes: 0,
            stopped_by: StopReason::Goal,
        });
    }
    let mut rng = Rng::new(opts.seed);
    let mut tree = vec![Vertex {
        p: s,
        parent: NO_PARENT,
        cost: 0.0,
    }];
    let mut children: Vec<Vec<u32>> = Vec::new();
    let star = opts.variant == RrtVariant::RrtStar;
    if star {
        children.push(Vec::new());
    }
    let mut index = PointIndex::new(dims, opts.step);
    index.insert(s, 0);
    let gamma = star_gamma(grid, opts.rewire_factor);
    let d = if three { 3.0 } else { 2.0 };
    let test = SegmentTest::new(opts.radius, opts.corner_cutting)?;
    let sees = |a: [f64; 3], b: [f64; 3]| test.passes(grid, a, b, 0.0);
    let roomy = |p: [f64; 3]| opts.radius == 0.0 || test.passes(grid, p, p, 0.0);
    let (mut examined, mut accepted, mut samples) = (0u64, 0u64, 0u64);
    let mut goal_links: Vec<u32> = Vec::new();
    let mut near = Vec::new();
    let mut stopped_by = StopReason::Budget;
    let over_time = |limit: f64| clock.elapsed().as_secs_f64() > limit;
    while samples < opts.max_samples {
        if samples % 256 == 0 && opts.time_limit_s.is_some_and(over_time) {
            stopped_by = StopReason::TimeLimit;
            break;
        }
        if samples % STRIDE == 0 {
            stop.check()?;
            memory::reserve("RRT tree", &mut tree, STRIDE as usize)?;
            if star {
                memory::reserve("RRT* children", &mut children, STRIDE as usize)?;
            }
        }
        samples += 1;
        let target = if rng.uniform() < opts.goal_bias {
            g
        } else {
            let z = if three { rng.range(0.0, hi[2]) } else { 0.0 };
            [rng.range(0.0, hi[0]), rng.range(0.0, hi[1]), z]
        };
        let nearest = index.nearest(&tree, target);
        let from = tree[nearest as usize].p;
        let new = steer(from, target, opts.step);
        if dist(from, new) == 0.0 {
            continue;
        }
        examined += 1;
        if !roomy(new) || !sees(from, new) {
            continue;
        }
        accepted += 1;
        let id = tree.len() as u32;
        let (mut parent, mut cost) = (nearest, tree[nearest as usize].cost + dist(from, new));
        if star {
            let n = tree.len() as f64 + 1.0;
            let radius = opts.step.min(gamma * (n.ln() / n).powf(1.0 / d));
            index.within(&tree, new, radius, &mut near);
            for &m in &near {
                let v = tree[m as usize];
                let c = v.cost + dist(v.p, new);
                if m != parent && c < cost && sees(v.p, new) {
                    (parent, cost) = (m, c);
                }
            }
            tree.push(Vertex {
                p: new,
                parent,
                cost,
            });
            children.push(Vec::new());
            children[parent as usize].push(id);
            for &m in &near {
                let v = tree[m as usize];
                let c = cost + dist(new, v.p);
                if m != parent && c < v.cost && sees(new, v.p) {
                    reparent(&mut tree, &mut children, m, id, c);
                }
            }
        } else {
            tree.push(Vertex {
                p: new,
                parent,
                cost,
            });
        }
        index.insert(new, id);
        let to_goal = dist(new, g);
        if to_goal == 0.0 {
            goal_links.push(id);
        } else if to_goal <= opts.step {
            examined += 1;
            if sees(new, g) {
                accepted += 1;
                goal_links.push(id);
            }
        }
        if !star && !goal_links.is_empty() {
            stopped_by = StopReason::Goal;
            break;
        }
    }
    let best = goal_links.iter().copied().min_by(|&a, &b| {
        let ca = tree[a as usize].cost + dist(tree[a as usize].p, g);
        let cb = tree[b as usize].cost + dist(tree[b as usize].p, g);
        ca.total_cmp(&cb)
    });
    let (status, path) = match best {
        Some(mut v) => {
            let mut path = Vec::new();
            if dist(tree[v as usize].p, g) > 0.0 {
                path.push(g);
            }
            loop {
                path.push(tree[v as usize].p);
                v = tree[v as usize].parent;
                if v == NO_PARENT {
                    break;
                }
            }
            path.reverse();
            (SearchStatus::Found, path)
        }
        None => (SearchStatus::BudgetExhausted, Vec::new()),
    };
    let cost = if path.is_empty() {
        f64::INFINITY
    } else {
        crate::path::metrics::path_length(&path)
    };
    let memory_bytes = tree.capacity() * std::mem::size_of::<Vertex>()
        + index.bytes()
        + children
            .iter()
            .map(|c| c.capacity() * 4 + 24)
            .sum::<usize>();
    Ok(RrtOutcome {
        status,
        path,
        cost,
        samples,
        tree_size: tree.len(),
        examined,
        accepted,
        elapsed_s: clock.elapsed().as_secs_f64(),
        seed: opts.seed,
        memory_bytes,
        stopped_by,
    })
}

/// Moves vertex `m` under `parent` with cost `c`, and lowers its subtree's costs alike.
fn reparent(tree: &mut [Vertex], children: &mut [Vec<u32>], m: u32, parent: u32, c: f64) {
    let old = tree[m as usize].parent;
    if old != NO_PARENT {
        children[old as usize].retain(|&x| x != m);
    }
    children[parent as usize].push(m);
    let delta = tree[m as usize].cost - c;
    tree[m as usize].parent = parent;
    let mut stack = vec![m];
    while let Some(v) = stack.pop() {
        tree[v as usize].cost -= delta;
        stack.extend_from_slice(&children[v as usize]);
    }
    // `m` itself was lowered by the loop; make it exact.
    tree[m as usize].cost = c;
}

/// OMPL's RRT* gamma for the grid's free volume (cells) and dimension.
fn star_gamma(grid: &OccupancyGrid, rewire_factor: f64) -> f64 {
    let d = grid.ndim() as f64;
    let free = (grid.cell_count() - grid.blocked_count()).max(1) as f64;
    let ball = if grid.ndim() == 3 {
        4.0 / 3.0 * std::f64::consts::PI
    } else {
        std::f64::consts::PI
    };
    rewire_factor * 2.0 * (1.0 + 1.0 / d).powf(1.0 / d) * (free / ball).powf(1.0 / d)
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn steer(from: [f64; 3], to: [f64; 3], step: f64) -> [f64; 3] {
    let d = dist(from, to);
    if d <= step {
        return to;
    }
    let t = step / d;
    std::array::from_fn(|k| from[k] + (to[k] - from[k]) * t)
}

/// Uniform buckets over the grid's box for nearest-vertex and radius queries.
struct PointIndex {
    size: f64,
    dims: [usize; 3],
    buckets: Vec<Vec<u32>>,
}

impl PointIndex {
    /// Buckets about `step` wide, at most 64 per axis.
    fn new(grid: [usize; 3], step: f64) -> Self {
        let longest = grid.iter().copied().max().unwrap_or(1) as f64;
        let size = step.max(longest / 64.0).max(1.0);
        let dims = grid.map(|n| ((n as f64 / size).ceil() as usize).max(1));
        Self {
            size,
            dims,
            buckets: vec![Vec::new(); dims.iter().product()],
        }
    }

    fn cell(&self, p: [f64; 3]) -> [usize; 3] {
        std::array::from_fn(|k| ((p[k].max(0.0) / self.size) as usize).min(self.dims[k] - 1))
    }

    fn slot(&self, c: [usize; 3]) -> usize {
        (c[0] * self.dims[1] + c[1]) * self.dims[2] + c[2]
    }

    fn insert(&mut self, p: [f64; 3], id: u32) {
        let i = self.slot(self.cell(p));
        self.buckets[i].push(id);
    }

    /// The vertex nearest to `q` (the tree is never empty): buckets ring by ring (Chebyshev
    /// distance r around q's bucket) until no unvisited bucket can hold a nearer vertex.
    fn nearest(&self, tree: &[Vertex], q: [f64; 3]) -> u32 {
        let c = self.cell(q);
        let (mut best, mut best_d) = (0u32, dist(tree[0].p, q));
        let reach = self.dims.iter().copied().max().unwrap_or(1);
        for r in 0..=reach {
            self.ring(c, r, |slot| {
                for &id in &self.buckets[slot] {
                    let d = dist(tree[id as usize].p, q);
                    if d < best_d {
                        (best, best_d) = (id, d);
                    }
                }
            });
            if best_d <= r as f64 * self.size {
                break;
            }
        }
        best
    }

    /// Vertices within `radius` of `q`, into `out`.
    fn within(&self, tree: &[Vertex], q: [f64; 3], radius: f64, out: &mut Vec<u32>) {
        out.clear();
        let c = self.cell(q);
        let reach = (radius / self.size).ceil() as usize;
        for r in 0..=reach {
            self.ring(c, r, |slot| {
                out.extend(
                    self.buckets[slot]
                        .iter()
                        .filter(|&&id| dist(tree[id as usize].p, q) <= radius),
                );
            });
        }
    }

    /// Calls `visit` on the slots of the buckets at Chebyshev distance exactly `r` from `c`.
    fn ring(&self, c: [usize; 3], r: usize, mut visit: impl FnMut(usize)) {
        let r = r as i64;
        let c = c.map(|v| v as i64);
        let span = |k: usize| {
            let lo = (c[k] - r).max(0);
            let hi = (c[k] + r).min(self.dims[k] as i64 - 1);
            lo..=hi
        };
        for i in span(0) {
            for j in span(1) {
                let face = (i - c[0]).abs() == r || (j - c[1]).abs() == r;
                let mut one = |k: i64| {
                    if (0..self.dims[2] as i64).contains(&k) {
                        visit(self.slot([i as usize, j as usize, k as usize]));
                    }
                };
                if face {
                    for k in span(2) {
                        one(k);
                    }
                } else {
                    one(c[2] - r);
                    if r > 0 {
                        one(c[2] + r);
                    }
                }
            }
        }
    }

    fn bytes(&self) -> usize {
        self.buckets.iter().map(|b| b.capacity() * 4 + 24).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::clearance::path_clearance;
    use crate::grid::line_of_sight;

    fn wall_grid() -> OccupancyGrid {
        // 30 x 30 x 10 with a wall at x = 15 leaving a gap for y >= 24.
        let (nx, ny, nz) = (30, 30, 10);
        let mut flags = vec![false; nx * ny * nz];
        for y in 0..24 {
            for z in 0..nz {
                flags[(15 * ny + y) * nz + z] = true;
            }
        }
        OccupancyGrid::from_blocked(&[nx, ny, nz], flags).unwrap()
    }

    fn check_path(grid: &OccupancyGrid, out: &RrtOutcome, s: [f64; 3], g: [f64; 3]) {
        assert_eq!(out.status, SearchStatus::Found);
        assert_eq!((out.path[0], *out.path.last().unwrap()), (s, g));
        assert!(out
            .path
            .windows(2)
            .all(|w| line_of_sight(grid, w[0], w[1], false)));
        assert!(out.accepted <= out.examined && out.examined <= 2 * out.samples);
    }

    #[test]
    fn finds_a_collision_free_path_and_is_seeded() {
        let grid = wall_grid();
        for variant in [RrtVariant::Rrt, RrtVariant::RrtStar] {
            let o = RrtOptions {
                variant,
                step: 4.0,
                max_samples: 3000,
                seed: 11,
                ..Default::default()
            };
            let a = rrt(&grid, &[2, 2, 5], &[28, 2, 5], &o, &Interrupt::never()).unwrap();
            check_path(&grid, &a, [2.0, 2.0, 5.0], [28.0, 2.0, 5.0]);
            let b = rrt(&grid, &[2, 2, 5], &[28, 2, 5], &o, &Interrupt::never()).unwrap();
            assert_eq!((a.path.clone(), a.examined), (b.path, b.examined));
            // RRT stops at its first connection; RRT* spends the whole budget.
            match variant {
                RrtVariant::Rrt => assert_eq!(a.stopped_by, StopReason::Goal),
                RrtVariant::RrtStar => {
                    assert_eq!(
                        (a.stopped_by, a.samples),
                        (StopReason::Budget, o.max_samples)
                    )
                }
            }
            // Around the wall's end at y = 23.5: at least 2 * hypot(13, 21.5).
            assert!(a.cost >= 2.0 * 13f64.hypot(21.5) - 1e-9);
        }
    }

    #[test]
    fn rrt_star_improves_on_rrt() {
        let grid = OccupancyGrid::empty(&[40, 40]).unwrap();
        let base = RrtOptions {
            step: 3.0,
            max_samples: 4000,
            ..Default::default()
        };
        let star = RrtOptions {
            variant: RrtVariant::RrtStar,
            ..base
        };
        let (mut plain, mut better) = (0.0, 0.0);
        for seed in 0..5 {
            plain += rrt(
                &grid,
                &[0, 0],
                &[39, 39],
                &RrtOptions { seed, ..base },
                &Interrupt::never(),
            )
            .unwrap()
            .cost;
            better += rrt(
                &grid,
                &[0, 0],
                &[39, 39],
                &RrtOptions { seed, ..star },
                &Interrupt::never(),
            )
            .unwrap()
            .cost;
        }
        assert!(better < plain, "{better} vs {plain}");
        assert!(better / 5.0 < 1.1 * 39.0 * 2f64.sqrt());
    }

    #[test]
    fn budget_and_errors() {
        let mut flags = vec![false; 100];
        for y in 0..10 {
            flags[50 + y] = true;
        }
        let grid = OccupancyGrid::from_blocked(&[10, 10], flags).unwrap();
        let o = RrtOptions {
            step: 2.0,
            max_samples: 500,
            ..Default::default()
        };
        let r = rrt(&grid, &[0, 0], &[9, 9], &o, &Interrupt::never()).unwrap();
        assert_eq!(r.status, SearchStatus::BudgetExhausted);
        assert_eq!((r.stopped_by, r.samples), (StopReason::Budget, 500));
        assert!(r.path.is_empty() && r.cost.is_infinite());
        // A time limit that has passed at the first check ends the run before any sample; the
        // status is still "budget_exhausted", and `stopped_by` tells the two budgets apart.
        let clock = RrtOptions {
            time_limit_s: Some(f64::MIN_POSITIVE),
            ..o
        };
        let t = rrt(&grid, &[0, 0], &[9, 9], &clock, &Interrupt::never()).unwrap();
        assert_eq!(t.status, SearchStatus::BudgetExhausted);
        assert_eq!((t.stopped_by, t.samples), (StopReason::TimeLimit, 0));
        for bad in [
            RrtOptions { step: 0.0, ..o },
            RrtOptions {
                goal_bias: 1.5,
                ..o
            },
            RrtOptions {
                max_samples: 0,
                ..o
            },
            RrtOptions {
                max_samples: MAX_SAMPLES + 1,
                ..o
            },
            RrtOptions {
                time_limit_s: Some(0.0),
                ..o
            },
            RrtOptions {
                time_limit_s: Some(f64::NAN),
                ..o
            },
            RrtOptions {
                time_limit_s: Some(f64::INFINITY),
                ..o
            },
        ] {
            assert!(rrt(&grid, &[0, 0], &[9, 9], &bad, &Interrupt::never()).is_err());
        }
        let e = rrt(
            &grid,
            &[0, 0],
            &[9, 9],
            &RrtOptions {
                max_samples: u64::MAX,
                ..o
            },
            &Interrupt::never(),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("max_samples")
                && e.contains("10000000")
                && e.contains(&u64::MAX.to_string()),
            "{e}"
        );
        assert!(rrt(&grid, &[5, 0], &[9, 9], &o, &Interrupt::never()).is_err());
        let same = rrt(&grid, &[0, 0], &[0, 0], &o, &Interrupt::never()).unwrap();
        assert_eq!(
            (same.status, same.path.len(), same.cost, same.stopped_by),
            (SearchStatus::Found, 1, 0.0, StopReason::Goal)
        );
    }

    #[test]
    fn a_radius_keeps_every_tree_edge_clear_and_zero_changes_nothing() {
        let grid = wall_grid();
        for variant in [RrtVariant::Rrt, RrtVariant::RrtStar] {
            let o = RrtOptions {
                variant,
                step: 4.0,
                max_samples: 3000,
                seed: 5,
                ..Default::default()
            };
            let zero = rrt(
                &grid,
                &[2, 2, 5],
                &[28, 2, 5],
                &RrtOptions { radius: 0.0, ..o },
                &Interrupt::never(),
            );
            assert_eq!(
                zero.unwrap().path,
                rrt(&grid, &[2, 2, 5], &[28, 2, 5], &o, &Interrupt::never())
                    .unwrap()
                    .path
            );
            let r = RrtOptions { radius: 1.5, ..o };
            let out = rrt(&grid, &[2, 3, 5], &[28, 3, 5], &r, &Interrupt::never()).unwrap();
            assert_eq!(out.status, SearchStatus::Found);
            let c = path_clearance(&grid, &out.path, &Interrupt::never()).unwrap();
            assert!(c >= 1.5 - 1e-9, "{c}");
            // The gap is y in [23.5, 29.5]: with radius 1.5 the path passes at y >= 25.
            assert!(out.path.iter().any(|p| p[1] >= 25.0 - 1e-9));
        }
    }

    #[test]
    fn radius_errors_name_the_argument() {
        let grid = wall_grid();
        let o = RrtOptions {
            radius: 1.5,
            ..Default::default()
        };
        let msg = |s: &[i64], g: &[i64], o: &RrtOptions| {
            rrt(&grid, s, g, o, &Interrupt::never())
                .unwrap_err()
                .to_string()
        };
        assert!(msg(&[0, 5, 5], &[28, 5, 5], &o)
            .starts_with("start: cell (0, 5, 5) is closer than radius 1.5"));
        assert!(msg(&[2, 5, 5], &[14, 5, 5], &o).starts_with("goal:"));
        for r in [-0.5, f64::NAN] {
            assert!(
                msg(&[2, 5, 5], &[28, 5, 5], &RrtOptions { radius: r, ..o }).starts_with("radius:")
            );
        }
        let cc = RrtOptions {
            corner_cutting: true,
            ..o
        };
        assert!(msg(&[2, 5, 5], &[28, 5, 5], &cc).contains("corner_cutting=False"));
    }
}
