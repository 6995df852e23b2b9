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
}
