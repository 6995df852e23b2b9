//! The optimal path by the fastest exact search for the options: jump-point search where it is
//! exact (2D grids under both corner rules, 3D grids without corner cutting, weighted JPS on 2D
//! cost grids), A* (weight 1, octile) elsewhere (3D grids with corner cutting, fewer
//! neighbours, 3D cost grids, several goals). On a large 2D grid without its bit tables yet,
//! `Auto` tries A* first within a budget that costs about what building the tables would, so a
//! short query on a huge grid costs what it explores.
use super::astar::{astar_with, MoveCosts, SearchOptions, SearchOutcome};
use super::jps::{jps, JumpOptions};
use super::jps3d::jps3d;
use super::jps_plus::jps_plus;
use super::jpsw::jpsw;
use super::radius::RadiusGrid;
use super::status::SearchStatus;
use super::workspace::{Workspace, WorkspacePool};
use crate::error::{CoreError, Result};
use crate::grid::{Connectivity, OccupancyGrid};
use crate::interrupt::Interrupt;
use crate::invalid;
use std::str::FromStr;

/// Which search `shortest_path` runs; `Auto` picks jump-point search where it is exact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    Auto,
    Jps,
    Astar,
    /// JPS on a grid's precomputed jumps (`OccupancyGrid::precompute_jumps`): what `Auto` and
    /// `Jps` run where the table for the corner rule was built; a result's name, not an option.
    JpsPlus,
}

impl Algorithm {
    pub const NAMES: [&'static str; 3] = ["auto", "jps", "astar"];

    pub fn as_str(self) -> &'static str {
        match self {
            Algorithm::Auto => "auto",
            Algorithm::Jps => "jps",
            Algorithm::Astar => "astar",
            Algorithm::JpsPlus => "jps+",
        }
    }

    /// The search that runs on `grid`: `Auto` is JPS on 2D grids and on 3D ones without corner
    /// cutting (3D JPS is exact only there) whose obstacles are not scattered; A* on 3D grids
    /// with corner cutting or with scattered obstacles (see `scattered`).
    /// Building the bit tables may fail for memory (`OutOfMemory`).
    pub fn resolve(self, grid: &OccupancyGrid, corner_cutting: bool) -> Result<Algorithm> {
        Ok(match self {
            Algorithm::Auto if grid.ndim() == 2 => Algorithm::Jps,
            Algorithm::Auto if !corner_cutting && !scattered(grid)? => Algorithm::Jps,
            Algorithm::Auto => Algorithm::Astar,
            other => other,
        })
    }
}

/// Whether a 3D grid's obstacles are scattered: more than one run of blocked cells starts per
/// `SCATTERED_CELLS` cells along z (counted once per grid, with its bit tables, which JPS needs
/// anyway). There nearly every free cell next to an obstacle is a jump point and 3D JPS is
/// slower than A* (benchmarks/shortest_path.py: uniform random grids from 2 % to 30 %
/// obstacles); the Warframe maps and the paper's terrain have far fewer runs, and there JPS is
/// the faster on all but the shortest queries.
fn scattered(grid: &OccupancyGrid) -> Result<bool> {
    let t = grid.bit_tables()?;
    Ok(t.z_runs * SCATTERED_CELLS > t.z_cells)
}

const SCATTERED_CELLS: usize = 256;

/// Padded cells from which `Auto` on a 2D grid whose bit tables are not built yet tries A*
/// first (a 2048^2 grid builds its tables in a few milliseconds; a 20000^2 one takes seconds
/// and a quarter of the grid's bytes).
const PROBE_CELLS: usize = 1 << 22;
/// The A* expansions of that try: one per `PROBE_SHARE` cells, about the time the tables take
/// to build, so a query costs at most about twice what the better of the two would have
/// (ski rental); a query A* cannot finish in them builds the tables and runs JPS.
const PROBE_SHARE: usize = 64;

impl FromStr for Algorithm {
    type Err = CoreError;

    fn from_str(s: &str) -> Result<Self> {
        match s {
            "auto" => Ok(Algorithm::Auto),
            "jps" => Ok(Algorithm::Jps),
            "astar" => Ok(Algorithm::Astar),
            _ => Err(invalid!(
                "algorithm: unknown name {s:?}; accepted: {}",
                Algorithm::NAMES.join(", ")
            )),
        }
    }
}

/// Options of `shortest_path`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PathOptions {
    pub algorithm: Algorithm,
    pub corner_cutting: bool,
    pub max_expansions: Option<u64>,
    /// The neighbours a move may reach; None is every one (8 in 2D, 26 in 3D).
    pub connectivity: Option<Connectivity>,
}

/// A shortest path, the search that found it (never `Auto`) and, for JPS, its jump points.
#[derive(Debug, Clone, PartialEq)]
pub struct ShortestPath {
    pub outcome: SearchOutcome,
    pub algorithm: Algorithm,
    pub jump_points: Option<Vec<[usize; 3]>>,
}

/// The optimal octile path from `start` to `goal` by the search `options.algorithm` names.
pub fn shortest_path(
    grid: &OccupancyGrid,
    start: &[i64],
    goal: &[i64],
    options: &PathOptions,
    ws: &mut Workspace,
    stop: &Interrupt,
) -> Result<ShortestPath> {
    shortest_path_with(
        grid,
        MoveCosts::Length,
        start,
        &[goal.to_vec()],
        options,
        ws,
        stop,
    )
}

/// `shortest_path` with move costs and one or more goals (the path to the cheapest). Jump-point
/// search plans with every neighbour and one goal, on occupancy grids and on 2D cost grids
/// whose costs are > 0 (weighted jump-point search, `jpsw`); `Auto` runs A* otherwise, and `Jps` asked for there is
/// an error naming what it does not take.
pub fn shortest_path_with(
    grid: &OccupancyGrid,
    costs: MoveCosts<'_>,
    start: &[i64],
    goals: &[Vec<i64>],
    options: &PathOptions,
    ws: &mut Workspace,
    stop: &Interrupt,
) -> Result<ShortestPath> {
    let full = options
        .connectivity
        .is_none_or(|c| c == Connectivity::full(grid.ndim()));
    let (weighted, zero) = match costs {
        MoveCosts::Cells(c, _) => (true, c.min_cost() == 0.0),
        MoveCosts::Length => (false, false),
    };
    let jumps = full && goals.len() == 1 && (!weighted || (grid.ndim() == 2 && !zero));
    let algorithm = match options.algorithm {
        Algorithm::Auto if !jumps => Algorithm::Astar,
        // Weighted JPS is exact on 2D cost grids with costs > 0 under both corner rules.
        Algorithm::Auto if weighted => Algorithm::Jps,
        Algorithm::Jps if !jumps => {
            let why = if !full {
                "a connectivity below 8 (2D) / 26 (3D)"
            } else if goals.len() > 1 {
                "several goals"
            } else if zero {
                "a zero cost"
            } else {
                "a 3D cost grid"
            };
            return Err(invalid!(
                "algorithm: \"jps\" plans with every neighbour and one goal on occupancy grids \
                 and 2D cost grids of costs > 0, not with {why}; use \"astar\" or \"auto\""
            ));
        }
        a => a.resolve(grid, options.corner_cutting)?,
    };
    let o = SearchOptions {
        corner_cutting: options.corner_cutting,
        max_expansions: options.max_expansions,
        connectivity: options.connectivity,
        ..SearchOptions::default()
    };
    if algorithm == Algorithm::Jps
        && options.algorithm == Algorithm::Auto
        && !weighted
        && grid.ndim() == 2
        && !grid.has_bit_tables()
        && grid.cells().len() >= PROBE_CELLS
    {
        // Ski rental: A* first, for as many expansions as building the bit tables would cost.
        let probe = (grid.cells().len() / PROBE_SHARE) as u64;
        let budget = options.max_expansions.map_or(probe, |m| m.min(probe));
        let probed = SearchOptions {
            max_expansions: Some(budget),
            ..o
        };
        let out = astar_with(grid, costs, start, goals, &probed, ws, stop)?;
        if out.status != SearchStatus::BudgetExhausted || Some(budget) == options.max_expansions {
            return Ok(ShortestPath {
                outcome: out,
                algorithm: Algorithm::Astar,
                jump_points: None,
            });
        }
    }
    if algorithm == Algorithm::Jps {
        let goal = &goals[0];
        let o = JumpOptions {
            corner_cutting: options.corner_cutting,
            max_expansions: options.max_expansions,
        };
        let table = grid.jump_table(options.corner_cutting);
        let out = match costs {
            MoveCosts::Cells(c, model) => jpsw(grid, c, model, start, goal, &o, ws, stop)?,
            MoveCosts::Length if grid.ndim() == 3 => jps3d(grid, start, goal, &o, ws, stop)?,
            MoveCosts::Length => match table {
                Some(t) => jps_plus(grid, t, start, goal, &o, ws, stop)?,
                None => jps(grid, start, goal, &o, ws, stop)?,
            },
        };
        let plus = table.is_some() && matches!(costs, MoveCosts::Length);
        return Ok(ShortestPath {
            outcome: out.outcome,
            algorithm: if plus { Algorithm::JpsPlus } else { algorithm },
            jump_points: Some(out.jump_points),
        });
    }
    Ok(ShortestPath {
        outcome: astar_with(grid, costs, start, goals, &o, ws, stop)?,
        algorithm,
        jump_points: None,
    })
}

impl RadiusGrid<'_> {
    /// `shortest_path` with the clearance guarantee (on the exact inflation).
    pub fn shortest_path(
        &self,
        start: &[i64],
        goal: &[i64],
        options: &PathOptions,
        ws: &mut Workspace,
        stop: &Interrupt,
    ) -> Result<ShortestPath> {
        self.shortest_path_with(
            MoveCosts::Length,
            start,
            &[goal.to_vec()],
            options,
            ws,
            stop,
        )
    }

    /// `shortest_path_with` (move costs, one or more goals) with the clearance guarantee.
    pub fn shortest_path_with(
        &self,
        costs: MoveCosts<'_>,
        start: &[i64],
        goals: &[Vec<i64>],
        options: &PathOptions,
        ws: &mut Workspace,
        stop: &Interrupt,
    ) -> Result<ShortestPath> {
        self.check_ends(start, goals, stop)?;
        let mut out = shortest_path_with(self.planning(), costs, start, goals, options, ws, stop)?;
        out.outcome.elapsed_s += self.inflation_s();
        Ok(out)
    }

    /// Many queries in parallel on all cores; each result is that query's own `Result`, all of
    /// them discarded when `stop` interrupts the run.
    pub fn shortest_path_many(
        &self,
        queries: &[(Vec<i64>, Vec<i64>)],
        options: &PathOptions,
        pool: &WorkspacePool,
        stop: &Interrupt,
    ) -> Result<Vec<Result<ShortestPath>>> {
        self.shortest_path_many_with(MoveCosts::Length, queries, options, pool, stop)
    }

    /// `shortest_path_many` with move costs `costs`.
    pub fn shortest_path_many_with(
        &self,
        costs: MoveCosts<'_>,
        queries: &[(Vec<i64>, Vec<i64>)],
        options: &PathOptions,
        pool: &WorkspacePool,
        stop: &Interrupt,
    ) -> Result<Vec<Result<ShortestPath>>> {
        self.each_query(queries, pool, stop, |s, g, ws| {
            self.shortest_path_with(costs, s, &[g.to_vec()], options, ws, stop)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const AUTO: PathOptions = PathOptions {
        algorithm: Algorithm::Auto,
        corner_cutting: false,
        max_expansions: None,
        connectivity: None,
    };

    #[test]
    fn auto_resolves_by_dimension_and_corner_rule_and_names_are_checked() {
        let g2 = OccupancyGrid::empty(&[5, 5]).unwrap();
        let g3 = OccupancyGrid::empty(&[3, 3, 3]).unwrap();
        let mut ws = Workspace::default();
        let o = AUTO;
        let r = shortest_path(&g2, &[0, 0], &[4, 2], &o, &mut ws, &Interrupt::never()).unwrap();
        assert_eq!(r.algorithm, Algorithm::Jps);
        assert!(r.jump_points.is_some());
        let r = shortest_path(
            &g3,
            &[0, 0, 0],
            &[2, 2, 1],
            &o,
            &mut ws,
            &Interrupt::never(),
        )
        .unwrap();
        assert_eq!(r.algorithm, Algorithm::Jps);
        assert!(r.jump_points.is_some());
        let cc = PathOptions {
            corner_cutting: true,
            ..o
        };
        let r = shortest_path(
            &g3,
            &[0, 0, 0],
            &[2, 2, 1],
            &cc,
            &mut ws,
            &Interrupt::never(),
        )
        .unwrap();
        assert_eq!((r.algorithm, r.jump_points), (Algorithm::Astar, None));
        // Scattered obstacles (one blocked cell in 8 along z): A*.
        let dotted = crate::grid::test_grids::random_grid(&[20, 20, 20], 12, 3);
        assert_eq!(
            Algorithm::Auto.resolve(&dotted, false),
            Ok(Algorithm::Astar)
        );
        let e = "dijkstra".parse::<Algorithm>().unwrap_err().to_string();
        assert!(
            e.starts_with("algorithm:") && e.contains("auto, jps, astar"),
            "{e}"
        );
    }

    /// On a large grid without bit tables, `Auto` answers a short query by A* (building no
    /// tables) and a long one by JPS, with A*'s cost either way.
    #[test]
    fn auto_tries_astar_first_on_a_large_grid_without_tables() {
        let mut walled = vec![false; 2048 * 2048];
        for y in 0..2040 {
            walled[1000 * 2048 + y] = true;
        }
        let grid = OccupancyGrid::from_blocked(&[2048, 2048], walled).unwrap();
        assert!(grid.cells().len() >= PROBE_CELLS);
        let mut ws = Workspace::default();
        let o = AUTO;
        let stop = Interrupt::never();
        let short = shortest_path(&grid, &[5, 5], &[10, 10], &o, &mut ws, &stop).unwrap();
        assert_eq!(
            (short.algorithm, short.outcome.cost),
            (Algorithm::Astar, 5.0 * 2f64.sqrt())
        );
        assert!(!grid.has_bit_tables());
        let long = shortest_path(&grid, &[0, 0], &[2047, 0], &o, &mut ws, &stop).unwrap();
        let a = PathOptions {
            algorithm: Algorithm::Astar,
            ..o
        };
        let want = shortest_path(&grid, &[0, 0], &[2047, 0], &a, &mut ws, &stop).unwrap();
        assert_eq!(long.algorithm, Algorithm::Jps);
        assert!((long.outcome.cost - want.outcome.cost).abs() < 1e-9);
        assert!(grid.has_bit_tables());
        let again = shortest_path(&grid, &[5, 5], &[10, 10], &o, &mut ws, &stop).unwrap();
        assert_eq!(again.algorithm, Algorithm::Jps);
    }
}
