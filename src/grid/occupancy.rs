//! A 2D or 3D occupancy grid stored one byte per cell with a one-cell blocked border, so that
//! neighbour look-ups in the search need no bounds checks.
use super::obstacle_count::{BrickCounts, ObstacleCounts};
use crate::error::{CoreError, Result};
use crate::invalid;
use crate::memory;
use std::sync::OnceLock;

/// Occupancy grid indexed `[x, y]` or `[x, y, z]`; a blocked cell is stored as 1.
///
/// 2D grids are stored as 3D grids of depth one without padding along z, so one search serves
/// both. Everything outside the grid reads as blocked.
#[derive(Debug, Clone)]
pub struct OccupancyGrid {
    ndim: usize,
    dims: [usize; 3],
    pad: [usize; 3],
    padded: [usize; 3],
    cells: Vec<u8>,
    blocked: usize,
    counts: OnceLock<ObstacleCounts>,
    bricks: OnceLock<BrickCounts>,
    pub(super) bit_tables: OnceLock<super::bit_rows::BitTables>,
    /// JPS+ jump tables without and with corner cutting, built by `precompute_jumps`.
    pub(crate) jump_tables: [OnceLock<crate::search::JumpTable>; 2],
}

impl OccupancyGrid {
    /// Builds a grid from its shape and the blocked flags in row-major order of `[x, y(, z)]`.
    pub fn from_blocked<I: IntoIterator<Item = bool>>(shape: &[usize], blocked: I) -> Result<Self> {
        let mut it = blocked.into_iter();
        let mut short = false;
        let grid = Self::from_lines(shape, |_, line| {
            for c in line {
                match it.next() {
                    Some(b) => *c = u8::from(b),
                    None => short = true,
                }
            }
        })?;
        if short {
            return Err(invalid!("grid: fewer cells than its shape {shape:?}"));
        }
        if it.next().is_some() {
            return Err(invalid!("grid: more cells than its shape {shape:?}"));
        }
        Ok(grid)
    }

    /// Builds a grid line by line along its last axis: `fill(i, line)` writes the `i`-th line
    /// (row-major order of the other axes) nonzero where blocked. The storage is written once,
    /// front to back, and each line is normalised to 0/1 and counted while it is in cache.
    pub fn from_lines(shape: &[usize], mut fill: impl FnMut(usize, &mut [u8])) -> Result<Self> {
        let (ndim, dims) = check_shape(shape)?;
        let pad = [1, 1, usize::from(ndim == 3)];
        let padded = [dims[0] + 2, dims[1] + 2, dims[2] + 2 * pad[2]];
        let total = padded
            .iter()
            .try_fold(1usize, |acc, &n| acc.checked_mul(n))
            .filter(|&n| n < u32::MAX as usize)
            .ok_or_else(|| invalid!("grid: shape {shape:?} has too many cells (limit 2^32)"))?;
        // Padded storage is a sequence of stored lines of `len` cells (y in 2D, z in 3D), each
        // interior one holding a logical line of `n` cells after `before` border cells.
        let (len, n, before) = if ndim == 2 {
            (padded[1], dims[1], 1)
        } else {
            (padded[2], dims[2], 1)
        };
        // Reserved (fallibly) and grown one stored line at a time, so each page is written while
        // its line is in cache, once.
        let mut cells = memory::with_capacity("grid", total)?;
        let mut blocked = 0usize;
        let mut i = 0usize;
        for k in 0..total / len {
            let start = cells.len();
            cells.resize(start + len, 0);
            let stored = &mut cells[start..];
            let (a, b) = if ndim == 2 {
                (k, 1)
            } else {
                (k / padded[1], k % padded[1])
            };
            if !(1..=dims[0]).contains(&a) || !(1..=dims[1]).contains(&b) {
                stored.fill(1);
                continue;
            }
            stored[..before].fill(1);
            stored[before + n..].fill(1);
            let line = &mut stored[before..before + n];
            fill(i, line);
            i += 1;
            blocked += normalise(line);
        }
        Ok(Self {
            ndim,
            dims,
            pad,
            padded,
            cells,
            blocked,
            counts: OnceLock::new(),
            bricks: OnceLock::new(),
            bit_tables: OnceLock::new(),
            jump_tables: Default::default(),
        })
    }

    /// A grid of the given shape with every cell free.
    pub fn empty(shape: &[usize]) -> Result<Self> {
        Self::from_lines(shape, |_, line| line.fill(0))
    }

    pub fn ndim(&self) -> usize {
        self.ndim
    }

    /// Logical shape, `[nx, ny, 1]` for a 2D grid.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    pub fn shape(&self) -> &[usize] {
        &self.dims[..self.ndim]
    }

    pub fn cell_count(&self) -> usize {
        self.dims.iter().product()
    }

    pub fn blocked_count(&self) -> usize {
        self.blocked
    }

    /// Summed-area table of blocked cells (2D only), built on first use and kept with the grid.
    pub fn obstacle_counts(&self) -> Result<Option<&ObstacleCounts>> {
        if self.ndim != 2 {
            return Ok(None);
        }
        if self.counts.get().is_none() {
            let _ = self.counts.set(ObstacleCounts::build(self)?);
        }
        Ok(self.counts.get())
    }

    /// Obstacle counts over 4x4(x4) bricks (`BrickCounts`), built on first use and kept with
    /// the grid.
    pub fn brick_counts(&self) -> Result<&BrickCounts> {
        if let Some(b) = self.bricks.get() {
            return Ok(b);
        }
        let b = BrickCounts::build(self)?;
        Ok(self.bricks.get_or_init(|| b))
    }

    /// Padding added before each axis (1 on x and y, 1 on z for 3D grids).
    pub fn pad(&self) -> [usize; 3] {
        self.pad
    }

    /// Padded shape of the stored array.
    pub fn padded_dims(&self) -> [usize; 3] {
        self.padded
    }

    /// Storage index of an in-bounds cell.
    #[inline]
    pub fn index(&self, p: [usize; 3]) -> usize {
        ((p[0] + self.pad[0]) * self.padded[1] + p[1] + self.pad[1]) * self.padded[2]
            + p[2]
            + self.pad[2]
    }

    /// Storage index of a cell given in padded coordinates.
    #[inline]
    pub fn padded_index(&self, q: [u32; 3]) -> usize {
        (q[0] as usize * self.padded[1] + q[1] as usize) * self.padded[2] + q[2] as usize
    }

    /// Padded coordinates of a storage index (inverse of `padded_index`).
    #[inline]
    pub fn padded_coords(&self, idx: usize) -> [u32; 3] {
        let (xy, z) = if self.padded[2] == 1 {
            (idx, 0)
        } else {
            (idx / self.padded[2], idx % self.padded[2])
        };
        [
            (xy / self.padded[1]) as u32,
            (xy % self.padded[1]) as u32,
            z as u32,
        ]
    }

    /// Signed storage offset of a move `delta`.
    pub fn offset(&self, delta: [i32; 3]) -> isize {
        (delta[0] as isize * self.padded[1] as isize + delta[1] as isize) * self.padded[2] as isize
            + delta[2] as isize
    }

    /// Padded cell storage: 1 blocked, 0 free, border blocked.
    #[inline]
    pub fn cells(&self) -> &[u8] {
        &self.cells
    }

    /// Whether a cell is blocked; anything outside the grid is.
    #[inline]
    pub fn is_blocked(&self, p: [i64; 3]) -> bool {
        match self.checked(p) {
            Some(q) => self.cells[self.index(q)] != 0,
            None => true,
        }
    }

    /// The cell as unsigned coordinates if it lies inside the grid.
    #[inline]
    pub fn checked(&self, p: [i64; 3]) -> Option<[usize; 3]> {
        let ok = (0..3).all(|k| p[k] >= 0 && (p[k] as u64) < self.dims[k] as u64);
        ok.then(|| [p[0] as usize, p[1] as usize, p[2] as usize])
    }

    /// Blocked flags in row-major order of the logical shape.
    pub fn blocked_flags(&self) -> Result<Vec<bool>> {
        let [nx, ny, nz] = self.dims;
        let mut out = memory::with_capacity("grid flags", self.cell_count())?;
        for x in 0..nx {
            for y in 0..ny {
                let row = self.index([x, y, 0]);
                out.extend(self.cells[row..row + nz].iter().map(|&c| c != 0));
            }
        }
        Ok(out)
    }

    /// Parses a user coordinate named `what` into a free in-bounds cell.
    pub fn free_cell(&self, what: &str, p: &[i64]) -> Result<[usize; 3]> {
        if p.len() != self.ndim {
            return Err(invalid!(
                "{what}: expected {} coordinates for a {}D grid, got {}",
                self.ndim,
                self.ndim,
                p.len()
            ));
        }
        let mut full = [0i64; 3];
        full[..p.len()].copy_from_slice(p);
        let q = self.checked(full).ok_or_else(|| {
            let ranges: Vec<(i64, i64)> = self.shape().iter().map(|&n| (0, n as i64 - 1)).collect();
            out_of_bounds(what, p, &ranges, self.shape())
        })?;
        if self.cells[self.index(q)] != 0 {
            return Err(invalid!(
                "{what}: cell {p:?} is blocked; it must be a free cell"
            ));
        }
        Ok(q)
    }
}

/// The number of axes and the logical shape (`[nx, ny, 1]` in 2D) of a valid grid shape.
fn check_shape(shape: &[usize]) -> Result<(usize, [usize; 3])> {
    if shape.len() != 2 && shape.len() != 3 {
        return Err(invalid!(
            "grid: must be 2D [x, y] or 3D [x, y, z], got {} dimensions",
            shape.len()
        ));
    }
    if shape.contains(&0) {
        return Err(invalid!(
            "grid: every axis must have at least one cell, got shape {shape:?}"
        ));
    }
    let third = if shape.len() == 3 { shape[2] } else { 1 };
    Ok((shape.len(), [shape[0], shape[1], third]))
}

/// Maps every nonzero cell of `line` to 1 and returns how many there are.
#[inline]
fn normalise(line: &mut [u8]) -> usize {
    let mut count = 0u32;
    let mut total = 0usize;
    for chunk in line.chunks_mut(1 << 16) {
        for c in chunk.iter_mut() {
            *c = u8::from(*c != 0);
            count += u32::from(*c);
        }
        total += count as usize;
        count = 0;
    }
    total
}

/// The error for `p` (named `what`) outside the inclusive `ranges`: the first offending axis with
/// its range, and in 2D, when `(y, x)` would fit, that grids are indexed [x, y] (image-order
/// arrays, rows = y, need `.T`). Every coordinate bounds error of the core comes from here.
pub(crate) fn out_of_bounds<T: Copy + PartialOrd + std::fmt::Display>(
    what: &str,
    p: &[T],
    ranges: &[(T, T)],
    shape: &[usize],
) -> CoreError {
    let fits = |k: usize, v: T| ranges[k].0 <= v && v <= ranges[k].1;
    let k = (0..p.len()).find(|&k| !fits(k, p[k])).unwrap_or(0);
    let mut msg = format!(
        "{what}: {} must be in {}..{}, got {} ({} is outside the grid of shape {})",
        ["x", "y", "z"][k],
        ranges[k].0,
        ranges[k].1,
        p[k],
        tuple(p),
        tuple(shape)
    );
    if p.len() == 2 && fits(0, p[1]) && fits(1, p[0]) {
        msg.push_str(
            "; grids are indexed [x, y] and the swapped pair would fit: \
             an image-order array (rows = y) needs .T",
        );
    }
    CoreError::OutOfBounds(msg)
}

/// `(a, b, c)`, as Python shows a point or shape.
fn tuple<T: std::fmt::Display>(items: &[T]) -> String {
    let inner: Vec<String> = items.iter().map(|v| v.to_string()).collect();
    format!("({})", inner.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_flags_and_counts() {
        let flags = vec![false, true, false, false, false, true];
        let g = OccupancyGrid::from_blocked(&[2, 3], flags.clone()).unwrap();
        assert_eq!(g.blocked_flags().unwrap(), flags);
        assert_eq!(g.blocked_count(), 2);
        assert!(g.is_blocked([0, 1, 0]));
        assert!(!g.is_blocked([1, 0, 0]));
        assert!(g.is_blocked([-1, 0, 0]));
        assert!(g.is_blocked([2, 0, 0]));
    }

    #[test]
    fn rejects_bad_shapes() {
        assert!(OccupancyGrid::empty(&[3]).is_err());
        assert!(OccupancyGrid::empty(&[3, 0]).is_err());
        assert!(OccupancyGrid::empty(&[2, 2, 2, 2]).is_err());
    }

    #[test]
    fn free_cell_names_the_argument() {
        let g = OccupancyGrid::from_blocked(&[2, 2], [false, true, false, false]).unwrap();
        assert!(
            matches!(g.free_cell("start", &[2, 0]), Err(CoreError::OutOfBounds(m)) if m.contains("start"))
        );
        assert!(
            matches!(g.free_cell("goal", &[0, 1]), Err(CoreError::InvalidArgument(m)) if m.contains("blocked"))
        );
        assert!(g.free_cell("goal", &[0, 0, 0]).is_err());
        let wide = OccupancyGrid::from_blocked(&[3, 2], [false; 6]).unwrap();
        let msg = |p: &[i64]| match wide.free_cell("goal", p) {
            Err(CoreError::OutOfBounds(m)) => m,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            msg(&[0, 3]),
            "goal: y must be in 0..1, got 3 ((0, 3) is outside the grid of shape (3, 2))"
        );
        assert!(!msg(&[0, 3]).contains(".T"));
        assert!(msg(&[0, 2]).contains(".T"), "{}", msg(&[0, 2]));
        assert_eq!(g.free_cell("goal", &[1, 1]).unwrap(), [1, 1, 0]);
    }
}
