//! A* for a vehicle of radius r: the search runs on the exact inflation I_r
//! (`grid::clearance::inflate_to_squares`) without corner cutting, and every returned path keeps
//! Euclidean distance >= r from the blocked squares (cubes) and the grid's outside along its
//! whole continuous polyline, not only at the cell centres.
//!
//! Theorem: on I_r, a move whose bounding box of cells is free in I_r (the no-corner-cutting
//! rule) keeps distance >= r along its segment. Proof: a point p of the segment lies in the box
//! spanned by the move's cell centres. For an obstacle square centred on an integer q outside
//! those cells, each per-axis term max(|p_i - q_i| - 0.5, 0) is monotone in p_i over
//! [c_i, c_i + 1] (q_i <= c_i or q_i >= c_i + 1), so the distance is smallest at a corner of the
//! box, a cell centre of the move's bounding box, whose clearance is >= r; an obstacle among the
//! move's cells is excluded, since they are free in I_r (r > 0). The outside's distance is
//! concave along each axis, so it is also smallest at a corner.
//!
//! The inflation is computed once per call, O(N r) (nothing is cached on the grid yet); its time
//! is counted in every outcome's `elapsed_s` (docs/interpretation.md, "Results").
use super::astar::{astar_with, MoveCosts, SearchOptions, SearchOutcome};
use super::workspace::{Workspace, WorkspacePool};
use crate::error::Result;
use crate::grid::clearance::{inflate_to_squares, meets_radius, path_clearance, segment_clearance};
use crate::grid::OccupancyGrid;
use crate::interrupt::Interrupt;
use crate::invalid;
use rayon::prelude::*;
use std::time::Instant;

/// A grid prepared for planning with `radius`: the exact inflation when radius > 0.
pub struct RadiusGrid<'g> {
    grid: &'g OccupancyGrid,
    inflated: Option<OccupancyGrid>,
    radius: f64,
    inflation_s: f64,
}

/// Validates `radius` (finite, >= 0) and the corner rule (radius > 0 needs no corner cutting,
/// which the theorem above relies on); the errors name `radius`. Shared by every planner that
/// takes a radius, so they accept and refuse the same values.
pub fn check_radius(radius: f64, corner_cutting: bool) -> Result<()> {
    if !radius.is_finite() || radius < 0.0 {
        return Err(invalid!(
            "radius: must be a finite number >= 0 (cells), got {radius}"
        ));
    }
    if radius > 0.0 && corner_cutting {
        return Err(invalid!(
            "radius: needs corner_cutting=False (the clearance guarantee holds for moves \
             whose bounding box is free), got corner_cutting=True with radius {radius}"
        ));
    }
    Ok(())
}

/// The error for an end point `p` named `what` whose clearance `clear` is below `radius`.
fn too_close(what: &str, p: &[i64], clear: f64, radius: f64) -> crate::CoreError {
    let cell: Vec<String> = p.iter().map(i64::to_string).collect();
    invalid!(
        "{what}: cell ({}) is closer than radius {radius} to an obstacle or the grid's border \
         (its clearance is {clear:.4} cells); pick a cell with clearance >= radius \
         (uavplan.nearest_free(grid, cell, radius=...)) or a smaller radius",
        cell.join(", ")
    )
}

/// Checks an end point named `what` without an inflation (planners in continuous space): a
/// free cell of `grid` whose centre has exact clearance >= `radius` (`meets_radius`).
/// Returns the cell.
pub fn check_clear_cell(
    grid: &OccupancyGrid,
    what: &str,
    p: &[i64],
    radius: f64,
) -> Result<[usize; 3]> {
    let q = grid.free_cell(what, p)?;
    if radius > 0.0 {
        let c = q.map(|v| v as f64);
        let clear = segment_clearance(grid, c, c, radius);
        if !meets_radius(clear, radius) {
            return Err(too_close(what, p, clear, radius));
        }
    }
    Ok(q)
}

impl<'g> RadiusGrid<'g> {
    /// Validates `radius` and the corner rule (`check_radius`) and inflates once.
    pub fn new(
        grid: &'g OccupancyGrid,
        radius: f64,
        corner_cutting: bool,
        stop: &Interrupt,
    ) -> Result<Self> {
        check_radius(radius, corner_cutting)?;
        let clock = Instant::now();
        let inflated = (radius > 0.0)
            .then(|| inflate_to_squares(grid, radius, stop))
            .transpose()?;
        let inflation_s = if inflated.is_some() {
            clock.elapsed().as_secs_f64()
        } else {
            0.0
        };
        Ok(Self {
            grid,
            inflated,
            radius,
            inflation_s,
        })
    }

    /// The time the inflation took, seconds (0 without a radius): every search on this grid
    /// counts it in its `elapsed_s`, so a query's time is what answering it took.
    pub fn inflation_s(&self) -> f64 {
        self.inflation_s
    }

    /// The grid the search runs on.
    pub fn planning(&self) -> &OccupancyGrid {
        self.inflated.as_ref().unwrap_or(self.grid)
    }

    /// Checks an end point named `what`: a free cell of the grid whose centre has clearance >=
    /// radius.
    pub fn check(&self, what: &str, p: &[i64]) -> Result<()> {
        let q = self.grid.free_cell(what, p)?;
        if self.planning().is_blocked(q.map(|v| v as i64)) {
            let clear = path_clearance(self.grid, &[q.map(|v| v as f64)], &Interrupt::never())?;
            return Err(too_close(what, p, clear, self.radius));
        }
        Ok(())
    }

    /// A* from `start` to `goal` with the clearance guarantee.
    pub fn astar(
        &self,
        start: &[i64],
        goal: &[i64],
        options: &SearchOptions,
        ws: &mut Workspace,
        stop: &Interrupt,
    ) -> Result<SearchOutcome> {
        self.astar_with(
            MoveCosts::Length,
            start,
            &[goal.to_vec()],
            options,
            ws,
            stop,
        )
    }

    /// `astar_with` (move costs, one or more goals) with the clearance guarantee; the costs
    /// are read on the inflation's free cells, which are free in the costs too.
    pub fn astar_with(
        &self,
        costs: MoveCosts<'_>,
        start: &[i64],
        goals: &[Vec<i64>],
        options: &SearchOptions,
        ws: &mut Workspace,
        stop: &Interrupt,
    ) -> Result<SearchOutcome> {
        self.check_ends(start, goals, stop)?;
        let mut out = astar_with(self.planning(), costs, start, goals, options, ws, stop)?;
        out.elapsed_s += self.inflation_s;
        Ok(out)
    }

    /// Checks a query's start and goals (`check`), after polling `stop`.
    pub(crate) fn check_ends(
        &self,
        start: &[i64],
        goals: &[Vec<i64>],
        stop: &Interrupt,
    ) -> Result<()> {
        stop.check()?;
        self.check("start", start)?;
        goals.iter().try_for_each(|goal| self.check("goal", goal))
    }

    /// Many queries in parallel on all cores; each result is that query's own `Result`, all of
    /// them discarded when `stop` interrupts the run.
    pub fn astar_many(
        &self,
        queries: &[(Vec<i64>, Vec<i64>)],
        options: &SearchOptions,
        pool: &WorkspacePool,
        stop: &Interrupt,
    ) -> Result<Vec<Result<SearchOutcome>>> {
        self.astar_many_with(MoveCosts::Length, queries, options, pool, stop)
    }

    /// `astar_many` with move costs `costs`.
    pub fn astar_many_with(
        &self,
        costs: MoveCosts<'_>,
        queries: &[(Vec<i64>, Vec<i64>)],
        options: &SearchOptions,
        pool: &WorkspacePool,
        stop: &Interrupt,
    ) -> Result<Vec<Result<SearchOutcome>>> {
        self.each_query(queries, pool, stop, |s, g, ws| {
            self.astar_with(costs, s, &[g.to_vec()], options, ws, stop)
        })
    }

    /// `search(start, goal, workspace)` for every query in parallel on all cores, each with a
    /// workspace of `pool`; every result is discarded when `stop` interrupts the run.
    pub(crate) fn each_query<T: Send>(
        &self,
        queries: &[(Vec<i64>, Vec<i64>)],
        pool: &WorkspacePool,
        stop: &Interrupt,
        search: impl Fn(&[i64], &[i64], &mut Workspace) -> Result<T> + Sync,
    ) -> Result<Vec<Result<T>>> {
        let results: Vec<_> = stop.join(|| {
            queries
                .par_iter()
                .map(|(s, g)| pool.with(self.grid, |ws| search(s, g, ws)))
                .collect()
        });
        stop.check()?;
        Ok(results)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::clearance::path_clearance;
    use crate::grid::test_grids::grid2;
    use crate::grid::test_grids::random_grid;
    use crate::search::SearchStatus;
    use proptest::prelude::*;

    fn cells_to_points(path: &[[usize; 3]]) -> Vec<[f64; 3]> {
        path.iter().map(|c| c.map(|v| v as f64)).collect()
    }

    #[test]
    fn elapsed_counts_the_inflation() {
        let g = grid2(60, &[[30, 30]]);
        let stop = Interrupt::never();
        let plain = RadiusGrid::new(&g, 0.0, false, &stop).unwrap();
        assert_eq!(plain.inflation_s(), 0.0);
        let rg = RadiusGrid::new(&g, 8.0, false, &stop).unwrap();
        assert!(rg.inflation_s() > 0.0);
        let mut ws = Workspace::default();
        // The search of a start that is its goal takes next to nothing; its time still counts
        // the inflation before it.
        let out = rg
            .astar(
                &[10, 10],
                &[10, 10],
                &SearchOptions::default(),
                &mut ws,
                &stop,
            )
            .unwrap();
        assert!(out.elapsed_s >= rg.inflation_s());
    }

    #[test]
    fn errors_name_the_argument() {
        let g = grid2(9, &[[4, 4]]);
        let bad = |r: f64, cc: bool| match RadiusGrid::new(&g, r, cc, &Interrupt::never()) {
            Err(crate::CoreError::InvalidArgument(m)) => m,
            _ => panic!("accepted radius {r}"),
        };
        assert!(bad(-1.0, false).starts_with("radius:"));
        assert!(bad(f64::NAN, false).starts_with("radius:"));
        assert!(bad(f64::INFINITY, false).starts_with("radius:"));
        assert!(bad(1.0, true).contains("corner_cutting=False"));
        assert!(RadiusGrid::new(&g, 0.0, true, &Interrupt::never()).is_ok());
        let rg = RadiusGrid::new(&g, 1.5, false, &Interrupt::never()).unwrap();
        let mut ws = Workspace::default();
        let opts = SearchOptions::default();
        let msg = rg
            .astar(&[4, 5], &[1, 1], &opts, &mut ws, &Interrupt::never())
            .unwrap_err();
        assert!(msg
            .to_string()
            .starts_with("start: cell (4, 5) is closer than radius 1.5"));
        let msg = rg
            .astar(&[1, 1], &[0, 3], &opts, &mut ws, &Interrupt::never())
            .unwrap_err();
        assert!(msg.to_string().starts_with("goal:"), "{msg}");
        let out = rg
            .astar(&[1, 1], &[7, 7], &opts, &mut ws, &Interrupt::never())
            .unwrap();
        assert_eq!(out.status, SearchStatus::Found);
        assert!(
            path_clearance(&g, &cells_to_points(&out.path), &Interrupt::never()).unwrap() >= 1.5
        );
        // The check without an inflation agrees with the inflation's and says the same.
        for p in [[4, 5], [1, 1], [0, 3], [2, 4], [6, 6]] {
            let by_grid = rg.check("start", &p).map_err(|e| e.to_string());
            let exact = check_clear_cell(&g, "start", &p, 1.5)
                .map(|_| ())
                .map_err(|e| e.to_string());
            assert_eq!(by_grid, exact, "{p:?}");
        }
        assert!(check_clear_cell(&g, "goal", &[4, 4], 0.0).is_err());
        assert!(check_clear_cell(&g, "goal", &[0, 0], 0.0).is_ok());
    }

    #[test]
    fn the_adaptive_weighting_keeps_the_radius() {
        use crate::search::Weighting;
        let g = grid2(20, &[[8, 8], [8, 9], [9, 8], [12, 3], [3, 12]]);
        let rg = RadiusGrid::new(&g, 1.2, false, &Interrupt::never()).unwrap();
        let opts = SearchOptions {
            weighting: Weighting::Adaptive {
                w_max: 2.0,
                w_min: 1.0,
                max_iterations: 1_000_000,
            },
            ..SearchOptions::default()
        };
        let out = rg
            .astar(
                &[2, 2],
                &[17, 17],
                &opts,
                &mut Workspace::default(),
                &Interrupt::never(),
            )
            .unwrap();
        assert_eq!(out.status, SearchStatus::Found);
        assert!(
            path_clearance(&g, &cells_to_points(&out.path), &Interrupt::never()).unwrap()
                >= 1.2 - 1e-9
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100))]

        /// Property (the theorem): every path found with a radius keeps that clearance along its
        /// continuous polyline, in 2D and 3D.
        #[test]
        fn paths_keep_the_radius(
            three_d in any::<bool>(),
            seed in any::<u64>(),
            density in 0u64..5,
            radius in 0.0f64..2.5,
        ) {
            let shape: Vec<usize> = if three_d { vec![9, 8, 7] } else { vec![16, 13] };
            let n: usize = shape.iter().product();
            let g = random_grid(&shape, density * 100 / 16, seed);
            let rg = RadiusGrid::new(&g, radius, false, &Interrupt::never()).unwrap();
            let free: Vec<[i64; 3]> = (0..n)
                .map(|i| {
                    let c = if three_d { [i / 56, i / 7 % 8, i % 7] } else { [i / 13, i % 13, 0] };
                    c.map(|v| v as i64)
                })
                .filter(|&c| !rg.planning().is_blocked(c))
                .collect();
            prop_assume!(free.len() >= 2);
            let d = shape.len();
            let (a, b) = (&free[0][..d], &free[free.len() - 1][..d]);
            let mut ws = Workspace::default();
            let out = rg.astar(a, b, &SearchOptions::default(), &mut ws, &Interrupt::never()).unwrap();
            if out.status == SearchStatus::Found {
                let c = path_clearance(&g, &cells_to_points(&out.path), &Interrupt::never()).unwrap();
                prop_assert!(c >= radius - 1e-9, "{} < {}", c, radius);
            }
        }
    }
}
