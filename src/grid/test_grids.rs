//! Small grids for the unit tests of every module.
use super::OccupancyGrid;

/// An `n` x `n` grid with the listed cells `[x, y]` blocked.
pub(crate) fn grid2(n: usize, blocked: &[[usize; 2]]) -> OccupancyGrid {
    let mut flags = vec![false; n * n];
    for b in blocked {
        flags[b[0] * n + b[1]] = true;
    }
    OccupancyGrid::from_blocked(&[n, n], flags).expect("a square grid of n * n flags")
}
