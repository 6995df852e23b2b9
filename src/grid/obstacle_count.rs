//! Obstacle counts over axis-aligned rectangles in O(1) from a summed-area table (paper, method 1:
//! M, the obstacle cells between start and goal).
use super::OccupancyGrid;
use crate::error::Result;
use crate::memory;

/// Summed-area table of a 2D grid's blocked cells.
#[derive(Debug, Clone)]
pub struct ObstacleCounts {
    ny1: usize,
    sums: Vec<u32>,
}

impl ObstacleCounts {
    /// Builds the table of a 2D grid (a 3D grid is read at z = 0).
    pub(crate) fn build(grid: &OccupancyGrid) -> Result<Self> {
        let [nx, ny, _] = grid.dims();
        let ny1 = ny + 1;
        let mut sums = memory::filled("obstacle counts", (nx + 1) * ny1, 0u32)?;
        for x in 0..nx {
            let mut row = 0u32;
            for y in 0..ny {
                row += grid.cells()[grid.index([x, y, 0])] as u32;
                sums[(x + 1) * ny1 + y + 1] = sums[x * ny1 + y + 1] + row;
            }
        }
        Ok(Self { ny1, sums })
    }

    /// Blocked cells in the rectangle spanned by cells `a` and `b`, both inclusive.
    pub fn count(&self, a: [usize; 2], b: [usize; 2]) -> u32 {
        let (x0, x1) = (a[0].min(b[0]), a[0].max(b[0]) + 1);
        let (y0, y1) = (a[1].min(b[1]), a[1].max(b[1]) + 1);
        let s = |x: usize, y: usize| self.sums[x * self.ny1 + y];
        s(x1, y1) + s(x0, y0) - s(x0, y1) - s(x1, y0)
    }

    /// Paper eq. P = M / ((|x_g - x_s| + 1)(|y_g - y_s| + 1)): the obstacle ratio of the
    /// start-goal rectangle.
    pub fn ratio(&self, a: [usize; 2], b: [usize; 2]) -> f64 {
        let area = (a[0].abs_diff(b[0]) + 1) * (a[1].abs_diff(b[1]) + 1);
        self.count(a, b) as f64 / area as f64
    }
}

/// Log2 of the side of a `BrickCounts` brick.
const BRICK_SHIFT: u32 = 2;

/// Blocked-cell counts summed over bricks of 4x4x4 cells (4x4 in 2D): whether a box may hold an
/// obstacle in O(1), conservatively (the box widened to whole bricks), in 1/16 of a byte per
/// cell of a 3D grid and 1/2 of a 2D one, where a table per cell takes four bytes.
#[derive(Debug, Clone)]
pub struct BrickCounts {
    /// Bricks per axis, plus one.
    n: [usize; 3],
    sums: Vec<u32>,
}

impl BrickCounts {
    pub(crate) fn build(grid: &OccupancyGrid) -> Result<Self> {
        let dims = grid.dims();
        let bricks = dims.map(|d| d.div_ceil(1 << BRICK_SHIFT));
        let n = bricks.map(|b| b + 1);
        let mut sums = memory::filled("obstacle counts", n[0] * n[1] * n[2], 0u32)?;
        let at = |i: usize, j: usize, k: usize| (i * n[1] + j) * n[2] + k;
        for x in 0..dims[0] {
            for y in 0..dims[1] {
                let start = grid.index([x, y, 0]);
                let line = &grid.cells()[start..start + dims[2]];
                let base = at((x >> BRICK_SHIFT) + 1, (y >> BRICK_SHIFT) + 1, 1);
                for (k, chunk) in line.chunks(1 << BRICK_SHIFT).enumerate() {
                    sums[base + k] += chunk.iter().map(|&c| u32::from(c)).sum::<u32>();
                }
            }
        }
        // Summed volume, one axis at a time.
        for i in 1..n[0] {
            for j in 0..n[1] {
                for k in 0..n[2] {
                    sums[at(i, j, k)] += sums[at(i - 1, j, k)];
                }
            }
        }
        for i in 0..n[0] {
            for j in 1..n[1] {
                for k in 0..n[2] {
                    sums[at(i, j, k)] += sums[at(i, j - 1, k)];
                }
            }
        }
        for i in 0..n[0] {
            for j in 0..n[1] {
                for k in 1..n[2] {
                    sums[at(i, j, k)] += sums[at(i, j, k - 1)];
                }
            }
        }
        Ok(Self { n, sums })
    }

    /// Whether the bricks covering cells `lo..=hi` (per axis, `lo <= hi`) hold no blocked cell,
    /// hence the box neither.
    #[inline]
    pub fn empty(&self, lo: [usize; 3], hi: [usize; 3]) -> bool {
        let (a, b) = (
            lo.map(|v| v >> BRICK_SHIFT),
            hi.map(|v| (v >> BRICK_SHIFT) + 1),
        );
        let s = |i: usize, j: usize, k: usize| self.sums[(i * self.n[1] + j) * self.n[2] + k];
        let top = s(b[0], b[1], b[2]).wrapping_sub(s(a[0], b[1], b[2]));
        let side = s(b[0], a[1], b[2]).wrapping_sub(s(a[0], a[1], b[2]));
        let under = s(b[0], b[1], a[2]).wrapping_sub(s(a[0], b[1], a[2]));
        let corner = s(b[0], a[1], a[2]).wrapping_sub(s(a[0], a[1], a[2]));
        top.wrapping_sub(side)
            .wrapping_sub(under.wrapping_sub(corner))
            == 0
    }

    pub fn bytes(&self) -> usize {
        self.sums.len() * std::mem::size_of::<u32>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_match_direct_sums() {
        let shape = [6usize, 5];
        let flags: Vec<bool> = (0..30).map(|i| (i * 7) % 5 == 0).collect();
        let g = OccupancyGrid::from_blocked(&shape, flags.clone()).unwrap();
        let c = g.obstacle_counts().unwrap().unwrap();
        for (a, b) in [
            ([0, 0], [5, 4]),
            ([2, 3], [1, 1]),
            ([4, 4], [4, 4]),
            ([5, 0], [0, 2]),
        ] {
            let direct = (a[0].min(b[0])..=a[0].max(b[0]))
                .flat_map(|x| (a[1].min(b[1])..=a[1].max(b[1])).map(move |y| (x, y)))
                .filter(|&(x, y)| flags[x * 5 + y])
                .count() as u32;
            assert_eq!(c.count(a, b), direct);
        }
        assert_eq!(c.ratio([0, 0], [5, 4]), 6.0 / 30.0);
    }

    /// A box is empty exactly when no cell of the bricks covering it is blocked.
    #[test]
    fn brick_counts_match_direct_scans() {
        for shape in [&[13, 9, 18][..], &[37, 22]] {
            brick_counts_on(&crate::grid::test_grids::random_grid(shape, 2, 5));
        }
    }

    fn brick_counts_on(g: &OccupancyGrid) {
        let b = g.brick_counts().unwrap();
        let mut rng = crate::rng::Rng::new(3);
        let dims = g.dims();
        for _ in 0..500 {
            let p: [[usize; 2]; 3] = std::array::from_fn(|k| {
                let (u, v) = (
                    rng.next_u64() as usize % dims[k],
                    rng.next_u64() as usize % dims[k],
                );
                [u.min(v), u.max(v)]
            });
            let direct = (p[0][0] & !3..((p[0][1] | 3) + 1).min(dims[0])).all(|x| {
                (p[1][0] & !3..((p[1][1] | 3) + 1).min(dims[1])).all(|y| {
                    (p[2][0] & !3..((p[2][1] | 3) + 1).min(dims[2]))
                        .all(|z| !g.is_blocked([x, y, z].map(|v| v as i64)))
                })
            });
            let lo = p.map(|r| r[0]);
            let hi = p.map(|r| r[1]);
            assert_eq!(b.empty(lo, hi), direct, "{p:?}");
        }
    }
}
