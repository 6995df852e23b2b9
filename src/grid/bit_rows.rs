//! Bit tables of a 2D grid for block-based jump-point search (Harabor & Grastien, ICAPS 2014,
//! "Improving Jump Point Search"): one bit per cell (1 = free) along x for each y, and the
//! 90-degree-rotated copy along y for each x, so that a vertical jump is the same 64-cell scan as
//! a horizontal one. Two bits per cell in all, built once per grid and kept with it. A 3D grid
//! has three tables, one along each axis (3D jump-point search scans all three).
use super::OccupancyGrid;
use crate::error::Result;
use crate::memory;

/// Lines of free-cell bits in padded coordinates (the blocked border included), each with a zero
/// guard word before and after it, so that a 64-cell window read from 64 cells before a line's
/// start up to its end needs no bounds cases. Stored as little-endian bytes (cell p of a line is
/// bit p % 8 of byte p / 8 + 8), so that one unaligned 64-bit load at any cell reads the 57 cells
/// from there on (`span`) or back from there (`span_back`), as warthog's block scans do.
#[derive(Debug, Clone)]
pub struct BitLines {
    /// Bytes per line: 8 per 64 cells and a guard word at each end.
    stride: usize,
    data: Vec<u8>,
}

/// Cells that one unaligned load (`BitLines::span`, `BitLines::span_back`) reads.
pub const SPAN: u32 = 57;

impl BitLines {
    fn new(lines: usize, len: usize) -> Result<Self> {
        let stride = 8 * (len.div_ceil(64) + 2);
        Ok(Self {
            stride,
            data: memory::filled("bit tables", lines * stride, 0)?,
        })
    }

    /// The 8 bytes from byte `at` as a little-endian word.
    #[inline(always)]
    fn load(&self, at: usize) -> u64 {
        let mut b = [0u8; 8];
        b.copy_from_slice(&self.data[at..at + 8]);
        u64::from_le_bytes(b)
    }

    /// Stores word `w` (cells `64 * w - 64..64 * w`) of `line`.
    fn store(&mut self, line: usize, w: usize, word: u64) {
        let at = line * self.stride + 8 * w;
        self.data[at..at + 8].copy_from_slice(&word.to_le_bytes());
    }

    /// Word `w` of `line` (the front guard is word 0).
    fn word(&self, line: usize, w: usize) -> u64 {
        self.load(line * self.stride + 8 * w)
    }

    /// Bits of cells `base..base + 64` of `line` (bit i = cell base + i; 0 = blocked), for
    /// `-64 <= base < len`.
    #[inline]
    pub fn window(&self, line: usize, base: isize) -> u64 {
        let b = (base + 64) as usize;
        let at = line * self.stride + b / 64 * 8;
        let s = b % 64;
        (self.load(at) >> s) | ((self.load(at + 8) << 1) << (63 - s))
    }

    /// Bits of cells `top, top - 1, .., top - 63` of `line` (bit i = cell top - i), for
    /// `0 <= top`.
    #[inline]
    pub fn window_back(&self, line: usize, top: isize) -> u64 {
        self.window(line, top - 63).reverse_bits()
    }

    /// One load: bits of cells `base..base + SPAN` of `line` (bit i = cell base + i); a bit
    /// above those is that cell's or clear. For `-64 <= base < len`.
    #[inline(always)]
    pub fn span(&self, line: usize, base: isize) -> u64 {
        let b = (base + 64) as usize;
        self.load(line * self.stride + b / 8) >> (b % 8)
    }

    /// One load: bits of cells `top, top - 1, .., top - SPAN + 1` of `line` from the top down
    /// (bit 63 - i = cell top - i, so `leading_zeros` counts cells back from `top`); a bit below
    /// those is that cell's or clear. For `0 <= top < len + 64`.
    #[inline(always)]
    pub fn span_back(&self, line: usize, top: isize) -> u64 {
        let b = (top + 64) as usize;
        self.load(line * self.stride + b / 8 - 7) << (7 - b % 8)
    }

    /// Cells `at - 1, at, at + 1` of `line` as bits 0, 1, 2, for `-63 <= at < len + 63`.
    #[inline(always)]
    pub fn three(&self, line: usize, at: isize) -> u8 {
        (self.span(line, at - 1) & 7) as u8
    }

    pub fn bytes(&self) -> usize {
        self.data.len()
    }
}

/// The bit tables of a grid in padded coordinates: `rows` along x (line = y * pz + z), its
/// transpose `columns` along y (line = x * pz + z) and, in 3D, `stacks` along z (line =
/// x * py + y; empty in 2D). In 2D (pz = 1) a row's line is y and a column's is x.
#[derive(Debug, Clone)]
pub struct BitTables {
    pub rows: BitLines,
    pub columns: BitLines,
    pub stacks: BitLines,
    /// Runs of blocked cells that start after a free cell along z, inside the grid (3D only),
    /// and the cells those lines hold: how scattered the obstacles are.
    pub z_runs: usize,
    pub z_cells: usize,
}

impl BitTables {
    /// The tables of a 2D or 3D grid, built in one pass in storage order (x-major, then y, then
    /// z): 64 values of x (rows), of y (columns) or of z (stacks) are gathered into one word per
    /// line before it is stored.
    pub fn build(grid: &OccupancyGrid) -> Result<Self> {
        Self::from_cells(grid.ndim(), grid.padded_dims(), grid.cells())
    }

    /// The tables of padded cells laid out as `OccupancyGrid::cells` (0 = a set bit, anything
    /// else a clear one), for a grid of `ndim` axes and padded shape `[px, py, pz]`.
    pub fn from_cells(ndim: usize, [px, py, pz]: [usize; 3], cells: &[u8]) -> Result<Self> {
        let (mut rows, mut columns) = (BitLines::new(py * pz, px)?, BitLines::new(px * pz, py)?);
        if ndim == 2 {
            Self::fill_2d(&mut rows, &mut columns, [px, py], cells)?;
            return Ok(Self {
                rows,
                columns,
                stacks: BitLines::new(0, 1)?,
                z_runs: 0,
                z_cells: 0,
            });
        }
        let three = ndim == 3;
        let mut stacks = BitLines::new(if three { px * py } else { 0 }, pz)?;
        let plane = py * pz;
        let mut across = memory::filled("bit tables", plane, 0u64)?;
        let mut up = memory::filled("bit tables", pz, 0u64)?;
        let mut z_runs = 0;
        for x in 0..px {
            let slab = &cells[x * plane..(x + 1) * plane];
            let xbit = x % 64;
            for y in 0..py {
                let column = &slab[y * pz..(y + 1) * pz];
                let ybit = y % 64;
                let row = &mut across[y * pz..(y + 1) * pz];
                for ((&c, acc), u) in column.iter().zip(row).zip(up.iter_mut()) {
                    let free = u64::from(c == 0);
                    *acc |= free << xbit;
                    *u |= free << ybit;
                }
                if three {
                    let line = x * py + y;
                    for (k, chunk) in column.chunks(64).enumerate() {
                        let mut word = 0u64;
                        for (i, &c) in chunk.iter().enumerate() {
                            word |= u64::from(c == 0) << i;
                        }
                        stacks.store(line, k + 1, word);
                    }
                    if (1..px - 1).contains(&x) && (1..py - 1).contains(&y) {
                        // Free cells followed by a blocked one (the guard word after the line
                        // reads blocked), less the last inner cell before the border.
                        let starts: u32 = (1..stacks.stride / 8 - 1)
                            .map(|w| {
                                let (a, b) = (stacks.word(line, w), stacks.word(line, w + 1));
                                (a & !((a >> 1) | (b << 63))).count_ones()
                            })
                            .sum();
                        z_runs += starts as usize - usize::from(column[pz - 2] == 0);
                    }
                }
                if ybit == 63 || y + 1 == py {
                    let w = y / 64 + 1;
                    for (z, u) in up.iter_mut().enumerate() {
                        columns.store(x * pz + z, w, std::mem::take(u));
                    }
                }
            }
            if xbit == 63 || x + 1 == px {
                let w = x / 64 + 1;
                for (line, acc) in across.iter_mut().enumerate() {
                    rows.store(line, w, std::mem::take(acc));
                }
            }
        }
        Ok(Self {
            rows,
            columns,
            stacks,
            z_runs,
            z_cells: if three {
                (px - 2) * (py - 2) * (pz - 2)
            } else {
                0
            },
        })
    }
}

impl BitTables {
    /// The 2D tables, one stored line (a column, along y) at a time: its words packed from 64
    /// cells each, and each cell's bit or-ed into the row word of its y.
    fn fill_2d(
        rows: &mut BitLines,
        columns: &mut BitLines,
        [px, py]: [usize; 2],
        cells: &[u8],
    ) -> Result<()> {
        let mut across = memory::filled("bit tables", py, 0u64)?;
        for (x, column) in cells.chunks_exact(py).enumerate().take(px) {
            for (k, chunk) in column.chunks(64).enumerate() {
                let word = chunk
                    .iter()
                    .enumerate()
                    .fold(0u64, |w, (i, &c)| w | u64::from(c == 0) << i);
                columns.store(x, k + 1, word);
            }
            let xbit = x % 64;
            for (acc, &c) in across.iter_mut().zip(column) {
                *acc |= u64::from(c == 0) << xbit;
            }
            if xbit == 63 || x + 1 == px {
                for (y, acc) in across.iter_mut().enumerate() {
                    rows.store(y, x / 64 + 1, std::mem::take(acc));
                }
            }
        }
        Ok(())
    }
}

impl OccupancyGrid {
    /// Whether the bit tables are built (`bit_tables` has been called).
    pub fn has_bit_tables(&self) -> bool {
        self.bit_tables.get().is_some()
    }

    /// The bit tables of a grid, built on first use (fallibly) and kept with the grid.
    pub fn bit_tables(&self) -> Result<&BitTables> {
        if let Some(t) = self.bit_tables.get() {
            return Ok(t);
        }
        let t = BitTables::build(self)?;
        Ok(self.bit_tables.get_or_init(|| t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_read_cells_and_the_border() {
        let flags: Vec<bool> = (0..70 * 3).map(|i| i % 7 == 0).collect();
        let g = OccupancyGrid::from_blocked(&[70, 3], flags).unwrap();
        let t = g.bit_tables().unwrap();
        let free = |x: isize, y: usize| {
            (0..72).contains(&x) && !g.is_blocked([x as i64 - 1, y as i64 - 1, 0])
        };
        for y in 0..5 {
            for base in -64..72isize {
                let w = t.rows.window(y, base);
                let back = t.rows.window_back(y, base.max(0));
                for i in 0..64isize {
                    assert_eq!(
                        w >> i & 1 == 1,
                        free(base + i, y),
                        "y {y} base {base} i {i}"
                    );
                    let top = base.max(0);
                    assert_eq!(back >> i & 1 == 1, free(top - i, y), "back {top} {i}");
                }
                let one = t.rows.span(y, base);
                let top = base + 64;
                let one_back = t.rows.span_back(y, top);
                for i in 0..64isize {
                    let (got, back) = (one >> i & 1 == 1, one_back >> (63 - i) & 1 == 1);
                    if i < SPAN as isize {
                        assert_eq!(got, free(base + i, y), "span y {y} base {base} i {i}");
                        assert_eq!(back, free(top - i, y), "span_back {top} {i}");
                    } else {
                        assert!(!got || free(base + i, y), "span y {y} base {base} i {i}");
                        assert!(!back || free(top - i, y), "span_back {top} {i}");
                    }
                }
                let three = t.rows.three(y, base + 1);
                for i in 0..8isize {
                    assert_eq!(three >> i & 1 == 1, i < 3 && free(base + i, y), "three");
                }
            }
        }
        for x in 0..72 {
            let w = t.columns.window(x, -1);
            for y in 0..5 {
                assert_eq!(w >> (y + 1) & 1 == 1, free(x as isize, y), "x {x} y {y}");
            }
        }
    }

    #[test]
    fn three_tables_read_the_same_cells_in_3d() {
        for shape in [[5, 70, 4], [3, 4, 130]] {
            three_tables_on(&crate::grid::test_grids::random_grid(&shape, 30, 7));
        }
    }

    fn three_tables_on(g: &OccupancyGrid) {
        let [px, py, pz] = g.padded_dims();
        let t = g.bit_tables().unwrap();
        let free = |x: usize, y: usize, z: usize| g.cells()[(x * py + y) * pz + z] == 0;
        for x in 0..px {
            for y in 0..py {
                for z in 0..pz {
                    let bit = |l: &BitLines, line: usize, pos: usize| {
                        l.window(line, pos as isize) & 1 == 1
                    };
                    assert_eq!(bit(&t.rows, y * pz + z, x), free(x, y, z));
                    assert_eq!(bit(&t.columns, x * pz + z, y), free(x, y, z));
                    assert_eq!(bit(&t.stacks, x * py + y, z), free(x, y, z));
                }
            }
        }
        let mut runs = 0;
        for x in 1..px - 1 {
            for y in 1..py - 1 {
                for z in 1..pz - 2 {
                    runs += usize::from(free(x, y, z) && !free(x, y, z + 1));
                }
            }
        }
        assert_eq!((t.z_runs, t.z_cells), (runs, g.cell_count()));
    }
}
