//! Ant colony optimisation on the grid graph (the paper's ACO baseline, method 3, Tables 8–11):
//! the Ant System of Dorigo, Maniezzo & Colorni (1996) applied to shortest paths.
//!
//! Each iteration `ants` ants walk from the start over legal moves (8- or 26-connected, the
//! search's corner rule), never revisiting a cell of their own walk (tabu list), choosing the
//! move i→j with probability ∝ τ_ij^α η_ij^β. An ant dies in a dead end or after `max_steps`.
//! Then every pheromone evaporates by ρ and each ant that reached the goal deposits `q / L` on
//! the edges of its walk (L its cost). τ starts at `ants / d(start, goal)` (the AS rule
//! τ0 = m / C, with the straight-line distance as C). The best walk of all iterations is
//! returned. Runs stop after `iterations`, or, only when one is given, at the wall-clock
//! `time_limit_s`; `AcoOutcome::stopped_by` says which. Without a time limit a seeded run is the
//! same on every machine (walks draw from per-ant streams, whatever the thread count).
//!
//! Pheromone lives in a hash map keyed by directed edge (cell, move), so memory follows the
//! edges ants used, not the 26 × 125 million edges of a 500³ grid. Evaporation is lazy and
//! exact: all edges decay alike, so the map stores deposits in a growing unit and edges never
//! used keep the common base value.
//!
//! Visibility η: the textbook η = 1/d(j, goal) (`Visibility::GoalDistance`) differs by under
//! 0.2% between the neighbours of a cell 500 cells from the goal, so the ants random-walk and
//! rarely arrive; the default `Visibility::Detour` is η = 1/(ε + c_ij + d(j, goal) − d(i, goal))
//! with ε = 0.1: the inverse of the detour a move adds to the remaining straight-line distance
//! (0 for a move straight at the goal), which is scale-free.
//!
//! With `radius` r > 0 the ants walk on the exact inflation `I_r` (`search::RadiusGrid`)
//! without corner cutting, so every move, and so the returned path, keeps Euclidean distance of
//! at least r from the blocked cubes and the border (the theorem at `search::radius`); the start
//! and the goal must keep r. Radius 0 walks on the grid itself, exactly as without it.
//!
//! Search return rate counts: at every step an ant examines each of its cell's 8 or 26
//! neighbours (`examined`); the legal ones are `feasible`, and those of them it has not visited
//! are `accepted` (its candidates).
use crate::error::Result;
use crate::grid::OccupancyGrid;
use crate::interrupt::Interrupt;
use crate::invalid;
use crate::memory;
use crate::rng::Rng;
use crate::search::neighborhood::{moves, MoveSet};
use crate::search::RadiusGrid;
use crate::search::{check_time_limit, SearchStatus, StopReason};
use rayon::prelude::*;
use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};
use std::time::Instant;

/// The heuristic desirability η of a move.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Visibility {
    /// η = 1 / (ε + c_ij + d(j, goal) − d(i, goal)), ε = 0.1.
    Detour,
    /// η = 1 / (1 + d(j, goal)), the textbook form (1 added so that the goal is finite).
    GoalDistance,
}

/// ε of `Visibility::Detour`, cells.
const DETOUR_EPS: f64 = 0.1;

/// Tunables of [`aco`]; defaults are the usual Ant System values (α = 1, β = 2, ρ = 0.1, Q = 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AcoOptions {
    pub ants: usize,
    pub iterations: u32,
    pub alpha: f64,
    pub beta: f64,
    /// Evaporation rate, in (0, 1).
    pub rho: f64,
    /// Deposit constant: each arriving ant adds `q / L` to the edges of its walk.
    pub q: f64,
    pub visibility: Visibility,
    /// Longest walk; `None` is 4 × the Chebyshev distance + 100.
    pub max_steps: Option<usize>,
    /// Optional wall-clock limit, seconds (finite, > 0); `None` runs every iteration.
    pub time_limit_s: Option<f64>,
    pub seed: u64,
    pub corner_cutting: bool,
    /// Clearance (cells) of every move from blocked cubes and the border (needs
    /// `corner_cutting = false`); 0 walks on the grid itself.
    pub radius: f64,
}

impl Default for AcoOptions {
    fn default() -> Self {
        Self {
            ants: 20,
            iterations: 50,
            alpha: 1.0,
            beta: 2.0,
            rho: 0.1,
            q: 1.0,
            visibility: Visibility::Detour,
            max_steps: None,
            time_limit_s: None,
            seed: 0,
            corner_cutting: false,
            radius: 0.0,
        }
    }
}

impl AcoOptions {
    pub fn validate(&self) -> Result<()> {
        if self.ants == 0 {
            return Err(invalid!("ants: must be a positive integer, got 0"));
        }
        if self.iterations == 0 {
            return Err(invalid!("iterations: must be a positive integer, got 0"));
        }
        for (name, v) in [("alpha", self.alpha), ("beta", self.beta)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(invalid!("{name}: must be a finite number >= 0, got {v}"));
            }
        }
        if !(self.rho > 0.0 && self.rho < 1.0) {
            return Err(invalid!(
                "rho: the evaporation rate must lie strictly between 0 and 1, got {}",
                self.rho
            ));
        }
        if !(self.q > 0.0 && self.q.is_finite()) {
            return Err(invalid!("q: must be a positive number, got {}", self.q));
        }
        if self.max_steps == Some(0) {
            return Err(invalid!(
                "max_steps: must be a positive integer or None, got 0"
            ));
        }
        check_time_limit(self.time_limit_s)
    }
}

/// What a colony returns; `path` holds cells start to goal (empty unless an ant arrived).
#[derive(Debug, Clone, PartialEq)]
pub struct AcoOutcome {
    pub status: SearchStatus,
    pub path: Vec<[usize; 3]>,
    /// Sum of the step costs of `path` (infinity when not found).
    pub cost: f64,
    pub iterations: u32,
    /// Iteration (1-based) that found `path`; 0 when not found.
    pub best_iteration: u32,
    /// Ant walks started, and how many reached the goal.
    pub walks: u64,
    pub arrivals: u64,
    pub steps: u64,
    pub examined: u64,
    pub feasible: u64,
    pub accepted: u64,
    pub elapsed_s: f64,
    pub seed: u64,
    pub memory_bytes: usize,
    /// What ended the run: every iteration ran (`Budget`) or the time limit stopped it.
    pub stopped_by: StopReason,
}

/// Most ant steps a run may imply (ants × iterations × max_steps): without a time limit the
/// budget is the only bound on the work.
pub const MAX_WALK_STEPS: u64 = 1_000_000_000;

/// Checks that `ants` walks of at most `max_steps` in each of `iterations` stay within
/// [`MAX_WALK_STEPS`]; `default_steps` says whether `max_steps` is the default.
fn check_work(ants: usize, iterations: u32, max_steps: usize, default_steps: bool) -> Result<()> {
    let total = (ants as u128) * u128::from(iterations) * (max_steps as u128);
    if total <= u128::from(MAX_WALK_STEPS) {
        return Ok(());
    }
    let which = if default_steps {
        " (the default, 4 x the Chebyshev distance + 100)"
    } else {
        ""
    };
    Err(invalid!(
        "ants, iterations, max_steps: {ants} ants x {iterations} iterations x {max_steps} steps{which} \
         = {total} ant steps, above the limit of {MAX_WALK_STEPS}; lower one of them"
    ))
}

/// A splitmix finaliser as hasher for integer keys (cells and edges are already unique).
#[derive(Debug, Default, Clone, Copy)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(self.0 ^ u64::from(b));
        }
    }
    fn write_u32(&mut self, x: u32) {
        self.write_u64(u64::from(x));
    }
    fn write_u64(&mut self, x: u64) {
        let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        self.0 = z ^ (z >> 31);
    }
}

type Fast = BuildHasherDefault<KeyHasher>;

/// Pheromone of every directed edge: `base` for edges never deposited on, `base + map[e]`
/// otherwise, all in a unit that grows by 1/(1 − ρ) per evaporation (so that stored values
/// never need decaying); renormalised before the unit overflows.
struct Pheromone {
    base: f64,
    unit: f64,
    map: HashMap<u64, f64, Fast>,
}

impl Pheromone {
    #[inline]
    fn tau(&self, edge: u64) -> f64 {
        self.base + self.map.get(&edge).copied().unwrap_or(0.0)
    }

    fn evaporate(&mut self, rho: f64) {
        self.unit /= 1.0 - rho;
        if self.unit > 1e100 {
            for v in self.map.values_mut() {
                *v /= self.unit;
            }
            self.base /= self.unit;
            self.unit = 1.0;
        }
    }

    fn deposit(&mut self, edge: u64, amount: f64) {
        *self.map.entry(edge).or_insert(0.0) += amount * self.unit;
    }
}

/// One ant's walk: its edges (storage index of the cell left, move index) and counters.
struct Walk {
    edges: Vec<(u32, u8)>,
    arrived: bool,
    cost: f64,
    examined: u64,
    feasible: u64,
    accepted: u64,
}

#[inline]
fn edge_key(cell: u32, dir: u8) -> u64 {
    u64::from(cell) << 5 | u64::from(dir)
}

/// Everything fixed for one colony run.
struct Colony<'a> {
    cells: &'a [u8],
    mv: &'a MoveSet,
    goal: [f64; 3],
    start: (usize, [i64; 3]),
    goal_idx: usize,
    max_steps: usize,
    opts: &'a AcoOptions,
    stop: &'a Interrupt<'a>,
}

impl Colony<'_> {
    fn h(&self, p: [i64; 3]) -> f64 {
        let d: [f64; 3] = std::array::from_fn(|k| p[k] as f64 - self.goal[k]);
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
    }

    fn walk(&self, pher: &Pheromone, mut rng: Rng) -> Walk {
        let o = self.opts;
        let (mut here, mut p) = self.start;
        let mut visited: HashSet<u32, Fast> = HashSet::default();
        visited.insert(here as u32);
        let mut w = Walk {
            edges: Vec::new(),
            arrived: false,
            cost: 0.0,
            examined: 0,
            feasible: 0,
            accepted: 0,
        };
        let mut cand: Vec<(u8, f64)> = Vec::with_capacity(26);
        for step in 0..self.max_steps {
            if self.stop.tick(step as u64).is_err() {
                break;
            }
            if here == self.goal_idx {
                w.arrived = true;
                break;
            }
            let hp = self.h(p);
            let mut bits = self.mv.legal(self.cells, here);
            w.examined += self.mv.moves.len() as u64;
            w.feasible += u64::from(bits.count_ones());
            cand.clear();
            let mut total = 0.0;
            while bits != 0 {
                let dir = bits.trailing_zeros() as u8;
                bits &= bits - 1;
                let m = &self.mv.moves[dir as usize];
                let next = here.wrapping_add_signed(m.offset);
                if visited.contains(&(next as u32)) {
                    continue;
                }
                let q: [i64; 3] = std::array::from_fn(|k| p[k] + i64::from(m.delta[k]));
                let eta = match o.visibility {
                    Visibility::Detour => 1.0 / (DETOUR_EPS + (m.cost + self.h(q) - hp).max(0.0)),
                    Visibility::GoalDistance => 1.0 / (1.0 + self.h(q)),
                };
                let tau = pher.tau(edge_key(here as u32, dir));
                let weight = pow(tau, o.alpha) * pow(eta, o.beta);
                total += weight;
                cand.push((dir, weight));
            }
            w.accepted += cand.len() as u64;
            if cand.is_empty() || total.is_nan() || total <= 0.0 {
                break;
            }
            let mut pick = rng.uniform() * total;
            let mut dir = cand[cand.len() - 1].0;
            for &(d, weight) in &cand {
                if pick < weight {
                    dir = d;
                    break;
                }
                pick -= weight;
            }
            let m = &self.mv.moves[dir as usize];
            w.edges.push((here as u32, dir));
            w.cost += m.cost;
            here = here.wrapping_add_signed(m.offset);
            p = std::array::from_fn(|k| p[k] + i64::from(m.delta[k]));
            visited.insert(here as u32);
        }
        if here == self.goal_idx {
            w.arrived = true;
        }
        w
    }
}

#[inline]
fn pow(x: f64, e: f64) -> f64 {
    if e == 1.0 {
        x
    } else if e == 0.0 {
        1.0
    } else {
        x.powf(e)
    }
}

/// Runs the colony from cell `start` to cell `goal` (integer coordinates, `ndim` of them).
pub fn aco(
    grid: &OccupancyGrid,
    start: &[i64],
    goal: &[i64],
    opts: &AcoOptions,
    stop: &Interrupt,
) -> Result<AcoOutcome> {
    let clock = Instant::now();
    opts.validate()?;
    let rg = RadiusGrid::new(grid, opts.radius, opts.corner_cutting, stop)?;
    rg.check("start", start)?;
    rg.check("goal", goal)?;
    let grid = rg.planning();
    let s = grid.free_cell("start", start)?;
    let g = grid.free_cell("goal", goal)?;
    let mv = moves(grid, opts.corner_cutting);
    let si = s.map(|v| v as i64);
    let chebyshev = (0..3).map(|k| s[k].abs_diff(g[k])).max().unwrap_or(0);
    let max_steps = opts
        .max_steps
        .unwrap_or(chebyshev.saturating_mul(4).saturating_add(100));
    check_work(
        opts.ants,
        opts.iterations,
        max_steps,
        opts.max_steps.is_none(),
    )?;
    let colony = Colony {
        cells: grid.cells(),
        mv: &mv,
        goal: g.map(|v| v as f64),
        start: (grid.index(s), si),
        goal_idx: grid.index(g),
        max_steps,
        opts,
        stop,
    };
    let straight = colony.h(si).max(1.0);
    let mut pher = Pheromone {
        base: opts.ants as f64 / straight,
        unit: 1.0,
        map: HashMap::default(),
    };
    let mut best: Option<(f64, Vec<(u32, u8)>)> = None;
    let mut out = AcoOutcome {
        status: SearchStatus::BudgetExhausted,
        path: Vec::new(),
        cost: f64::INFINITY,
        iterations: 0,
        best_iteration: 0,
        walks: 0,
        arrivals: 0,
        steps: 0,
        examined: 0,
        feasible: 0,
        accepted: 0,
        elapsed_s: 0.0,
        seed: opts.seed,
        memory_bytes: 0,
        stopped_by: StopReason::Budget,
    };
    let over_time = |limit: f64| clock.elapsed().as_secs_f64() > limit;
    for it in 0..opts.iterations {
        if opts.time_limit_s.is_some_and(over_time) {
            out.stopped_by = StopReason::TimeLimit;
            break;
        }
        let first = u64::from(it) * opts.ants as u64;
        let walks: Vec<Walk> = stop.join(|| {
            (0..opts.ants as u64)
                .into_par_iter()
                .map(|a| colony.walk(&pher, Rng::stream(opts.seed, first + a)))
                .collect()
        });
        stop.check()?;
        let edges = walks.iter().map(|w| w.edges.len()).sum();
        pher.map
            .try_reserve(edges)
            .map_err(|_| memory::out_of_memory::<(u64, f64)>("pheromone trails", edges))?;
        pher.evaporate(opts.rho);
        out.iterations = it + 1;
        for w in walks {
            out.walks += 1;
            out.steps += w.edges.len() as u64;
            out.examined += w.examined;
            out.feasible += w.feasible;
            out.accepted += w.accepted;
            if !w.arrived {
                continue;
            }
            out.arrivals += 1;
            let amount = opts.q / w.cost.max(f64::MIN_POSITIVE);
            for &(c, d) in &w.edges {
                pher.deposit(edge_key(c, d), amount);
            }
            if best.as_ref().is_none_or(|(c, _)| w.cost < *c) {
                out.best_iteration = it + 1;
                best = Some((w.cost, w.edges));
            }
        }
    }
    if let Some((cost, edges)) = best {
        let mut cells = Vec::with_capacity(edges.len() + 1);
        let mut p = s;
        cells.push(p);
        for &(_, d) in &edges {
            let delta = mv.moves[d as usize].delta;
            p = std::array::from_fn(|k| p[k].wrapping_add_signed(delta[k] as isize));
            cells.push(p);
        }
        out.status = SearchStatus::Found;
        out.path = cells;
        out.cost = cost;
    }
    out.memory_bytes = pher.map.capacity() * (std::mem::size_of::<(u64, f64)>() + 1);
    out.elapsed_s = clock.elapsed().as_secs_f64();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn box_grid() -> OccupancyGrid {
        // 20 x 20 x 6 with a block in the middle of the straight line.
        let (nx, ny, nz) = (20, 20, 6);
        let mut flags = vec![false; nx * ny * nz];
        for x in 7..13 {
            for y in 7..13 {
                for z in 0..nz {
                    flags[(x * ny + y) * nz + z] = true;
                }
            }
        }
        OccupancyGrid::from_blocked(&[nx, ny, nz], flags).unwrap()
    }

    #[test]
    fn finds_a_legal_path_and_is_seeded() {
        let grid = box_grid();
        let o = AcoOptions {
            ants: 8,
            iterations: 10,
            seed: 5,
            ..Default::default()
        };
        let a = aco(&grid, &[1, 1, 2], &[18, 18, 3], &o, &Interrupt::never()).unwrap();
        assert_eq!(a.status, SearchStatus::Found);
        assert_eq!(
            (a.path[0], *a.path.last().unwrap()),
            ([1, 1, 2], [18, 18, 3])
        );
        let mut cost = 0.0;
        for w in a.path.windows(2) {
            let d: Vec<i64> = (0..3).map(|k| w[1][k] as i64 - w[0][k] as i64).collect();
            assert!(d.iter().all(|v| v.abs() <= 1) && d.iter().any(|&v| v != 0));
            assert!(!grid.is_blocked(w[1].map(|v| v as i64)));
            cost += (d.iter().map(|v| (v * v) as f64).sum::<f64>()).sqrt();
        }
        assert!((cost - a.cost).abs() < 1e-9);
        assert!(a.accepted <= a.feasible && a.feasible <= a.examined && a.arrivals <= a.walks);
        let b = aco(&grid, &[1, 1, 2], &[18, 18, 3], &o, &Interrupt::never()).unwrap();
        assert_eq!((a.path, a.examined), (b.path, b.examined));
        assert_eq!((a.stopped_by, a.iterations), (StopReason::Budget, 10));
        // A time limit already passed at the first check: no iteration, "budget_exhausted".
        let clock = AcoOptions {
            time_limit_s: Some(f64::MIN_POSITIVE),
            ..o
        };
        let t = aco(&grid, &[1, 1, 2], &[18, 18, 3], &clock, &Interrupt::never()).unwrap();
        assert_eq!(
            (t.status, t.stopped_by, t.iterations),
            (SearchStatus::BudgetExhausted, StopReason::TimeLimit, 0)
        );
    }

    #[test]
    fn errors_name_the_parameter() {
        let grid = box_grid();
        let o = AcoOptions::default();
        for (bad, name) in [
            (AcoOptions { ants: 0, ..o }, "ants"),
            (AcoOptions { rho: 1.0, ..o }, "rho"),
            (AcoOptions { beta: -1.0, ..o }, "beta"),
            (AcoOptions { q: 0.0, ..o }, "q"),
            (AcoOptions { iterations: 0, ..o }, "iterations"),
            (
                AcoOptions {
                    time_limit_s: Some(-1.0),
                    ..o
                },
                "time_limit_s",
            ),
            (
                AcoOptions {
                    ants: 1000,
                    iterations: 1000,
                    max_steps: Some(1001),
                    ..o
                },
                "ants, iterations, max_steps",
            ),
        ] {
            let e = aco(&grid, &[1, 1, 2], &[18, 18, 3], &bad, &Interrupt::never()).unwrap_err();
            assert!(e.to_string().starts_with(name), "{e}");
        }
        let e = check_work(1000, 1000, 1001, false).unwrap_err().to_string();
        assert!(
            e.contains("= 1001000000 ant steps") && e.contains("limit of 1000000000"),
            "{e}"
        );
        assert!(check_work(1000, 1000, 1000, false).is_ok());
    }

    #[test]
    fn lazy_evaporation_matches_eager() {
        let mut p = Pheromone {
            base: 2.0,
            unit: 1.0,
            map: HashMap::default(),
        };
        let (mut eager_a, mut eager_b) = (2.0, 2.0);
        for i in 0..3000 {
            p.evaporate(0.2);
            eager_a *= 0.8;
            eager_b *= 0.8;
            if i % 7 == 0 {
                p.deposit(1, 0.5);
                eager_a += 0.5;
            }
            let ratio = p.tau(1) / p.tau(2);
            assert!((ratio - eager_a / eager_b).abs() <= 1e-9 * ratio, "{i}");
        }
    }

    #[test]
    fn a_radius_walks_on_the_exact_inflation() {
        use crate::grid::clearance::path_clearance;
        let grid = box_grid();
        let o = AcoOptions {
            ants: 8,
            iterations: 10,
            seed: 5,
            ..Default::default()
        };
        let zero = aco(
            &grid,
            &[1, 1, 2],
            &[18, 18, 3],
            &AcoOptions { radius: 0.0, ..o },
            &Interrupt::never(),
        )
        .unwrap();
        let plain = aco(&grid, &[1, 1, 2], &[18, 18, 3], &o, &Interrupt::never()).unwrap();
        assert_eq!((zero.path, zero.examined), (plain.path, plain.examined));
        let r = AcoOptions { radius: 1.5, ..o };
        let a = aco(&grid, &[1, 1, 2], &[18, 18, 3], &r, &Interrupt::never()).unwrap();
        assert_eq!(a.status, SearchStatus::Found);
        let pts: Vec<[f64; 3]> = a.path.iter().map(|c| c.map(|v| v as f64)).collect();
        let c = path_clearance(&grid, &pts, &Interrupt::never()).unwrap();
        assert!(c >= 1.5 - 1e-9, "{c}");
        let msg = |s: &[i64], o: &AcoOptions| {
            aco(&grid, s, &[18, 18, 3], o, &Interrupt::never())
                .unwrap_err()
                .to_string()
        };
        assert!(msg(&[0, 1, 2], &r).starts_with("start: cell (0, 1, 2) is closer than radius 1.5"));
        assert!(msg(&[1, 1, 2], &AcoOptions { radius: -1.0, ..o }).starts_with("radius:"));
        let cc = AcoOptions {
            corner_cutting: true,
            ..r
        };
        assert!(msg(&[1, 1, 2], &cc).contains("corner_cutting=False"));
        let e = aco(&grid, &[1, 1, 2], &[18, 18, 0], &r, &Interrupt::never())
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("goal:"), "{e}");
    }
}
