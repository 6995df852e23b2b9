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

/// A seeded random grid of `shape` (each cell blocked with probability `percent` / 100) and up
/// to `tries` random cell centres on it, each kept when `keep(grid, previous, point)` says so
/// (`previous` is None for the first): the waypoints the smoothing proptests feed in.
pub(crate) fn random_walk(
    seed: u64,
    shape: &[usize],
    percent: u64,
    tries: usize,
    mut keep: impl FnMut(&OccupancyGrid, Option<[f64; 3]>, [f64; 3]) -> bool,
) -> (OccupancyGrid, Vec<[f64; 3]>) {
    let mut rng = crate::rng::Rng::new(seed);
    let grid = blocked_at_random(&mut rng, shape, percent);
    let dims = grid.dims();
    let mut walk: Vec<[f64; 3]> = vec![];
    for _ in 0..tries {
        let c = [0, 1, 2].map(|k| (rng.next_u64() % dims[k] as u64) as f64);
        if keep(&grid, walk.last().copied(), c) {
            walk.push(c);
        }
    }
    (grid, walk)
}

/// A seeded random grid of `shape`, each cell blocked with probability `percent` / 100.
pub(crate) fn random_grid(shape: &[usize], percent: u64, seed: u64) -> OccupancyGrid {
    blocked_at_random(&mut crate::rng::Rng::new(seed), shape, percent)
}

fn blocked_at_random(rng: &mut crate::rng::Rng, shape: &[usize], percent: u64) -> OccupancyGrid {
    let n: usize = shape.iter().product();
    let flags: Vec<bool> = (0..n).map(|_| rng.next_u64() % 100 < percent).collect();
    OccupancyGrid::from_blocked(shape, flags).expect("flags match the shape")
}

/// Whether `path` is a walk of legal 2D moves over free cells (under the corner rule `cc`), and
/// its octile cost: the check of the 2D jump-point searches' property tests.
pub(crate) fn walk_cost(grid: &OccupancyGrid, path: &[[usize; 3]], cc: bool) -> Option<f64> {
    let free = |x: i64, y: i64| !grid.is_blocked([x, y, 0]);
    let mut cost = 0.0;
    for w in path.windows(2) {
        let (a, b) = (w[0].map(|v| v as i64), w[1].map(|v| v as i64));
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let legal = dx.abs() <= 1
            && dy.abs() <= 1
            && (dx, dy) != (0, 0)
            && free(b[0], b[1])
            && (cc || (free(a[0] + dx, a[1]) && free(a[0], a[1] + dy)));
        if !legal {
            return None;
        }
        cost += if dx != 0 && dy != 0 {
            std::f64::consts::SQRT_2
        } else {
            1.0
        };
    }
    Some(cost)
}

/// Two free cells of a 2D `grid` picked by `ends` (each taken modulo the free cells), or None
/// when every cell is blocked: the start and goal of the search proptests.
pub(crate) fn free_ends(grid: &OccupancyGrid, ends: [u64; 2]) -> Option<([i64; 2], [i64; 2])> {
    let [nx, ny, _] = grid.dims();
    let free: Vec<[i64; 2]> = (0..nx * ny)
        .map(|i| [(i / ny) as i64, (i % ny) as i64])
        .filter(|p| !grid.is_blocked([p[0], p[1], 0]))
        .collect();
    let pick = |e: u64| free[(e % free.len() as u64) as usize];
    (!free.is_empty()).then(|| (pick(ends[0]), pick(ends[1])))
}
