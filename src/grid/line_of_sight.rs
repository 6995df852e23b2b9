//! Exact, conservative segment traversal: every cell whose square (cube) a straight segment
//! touches. Pruning and smoothing are built on it.
//!
//! Cell `c` is the closed unit square (cube) centred on `c`. Without corner cutting a segment
//! collides with a blocked cell when it meets the closed square, so grazing an edge or corner
//! counts; with corner cutting only entering the open interior counts. A grid path is valid under
//! the MovingAI rule exactly when each of its steps passes the closed test.
use super::bit_rows::{BitLines, BitTables};
use super::obstacle_count::BrickCounts;
use super::occupancy::out_of_bounds;
use super::OccupancyGrid;
use crate::error::Result;
use crate::invalid;
use nalgebra::Vector3;

/// Margin by which candidate ranges are widened before the exact per-cell test, so that
/// rounding in the range arithmetic never drops a cell.
const MARGIN: f64 = 1e-9;

/// Whether the segment from `a` to `b` (cell units) touches no blocked cell. Cells outside the
/// grid count as blocked. Paper, method 1 ("connect two non-adjacent nodes without hitting
/// obstacles") and method 3's pruning.
pub fn line_of_sight(grid: &OccupancyGrid, a: [f64; 3], b: [f64; 3], corner_cutting: bool) -> bool {
    for_each_touched_cell(grid, a, b, !corner_cutting, |c| !grid.is_blocked(c))
}

/// Checks a user point named `what`: finite, `ndim` coordinates, inside the grid's extent
/// `[-0.5, n - 0.5]` on every axis.
pub fn check_point(grid: &OccupancyGrid, what: &str, p: &[f64]) -> Result<[f64; 3]> {
    if p.len() != grid.ndim() {
        return Err(invalid!(
            "{what}: expected {} coordinates for a {}D grid, got {}",
            grid.ndim(),
            grid.ndim(),
            p.len()
        ));
    }
    if p.iter().any(|v| !v.is_finite()) {
        return Err(invalid!(
            "{what}: coordinates must be finite numbers, got {p:?}"
        ));
    }
    let shape = grid.shape();
    let ranges: Vec<(f64, f64)> = shape.iter().map(|&n| (-0.5, n as f64 - 0.5)).collect();
    if p.iter()
        .zip(&ranges)
        .any(|(&v, &(lo, hi))| v < lo || v > hi)
    {
        return Err(out_of_bounds(what, p, &ranges, shape));
    }
    let mut q = [0.0; 3];
    q[..p.len()].copy_from_slice(p);
    Ok(q)
}

/// Calls `visit` on every cell the segment touches (closed squares when `closed`, open interiors
/// otherwise), in no particular order; stops and returns false as soon as `visit` does.
pub fn for_each_touched_cell<F: FnMut([i64; 3]) -> bool>(
    grid: &OccupancyGrid,
    a: [f64; 3],
    b: [f64; 3],
    closed: bool,
    mut visit: F,
) -> bool {
    let pa = Vector3::from(a);
    let d = Vector3::from(b) - pa;
    let dims = grid.dims();
    let planar = grid.ndim() == 2;
    let at = |t: f64, k: usize| pa[k] + d[k] * t;
    for i in cell_span(a[0].min(b[0]), a[0].max(b[0]), dims[0]) {
        let Some((t0, t1)) = slab(pa[0], d[0], i, 0.0, 1.0) else {
            continue;
        };
        let (ylo, yhi) = ordered(at(t0, 1), at(t1, 1));
        for j in cell_span(ylo, yhi, dims[1]) {
            let Some((u0, u1)) = slab(pa[1], d[1], j, t0, t1) else {
                continue;
            };
            let zs = if planar {
                0..=0
            } else {
                let (zlo, zhi) = ordered(at(u0, 2), at(u1, 2));
                cell_span(zlo, zhi, dims[2])
            };
            for k in zs {
                let c = [i, j, k];
                if touches(&pa, &d, c, closed, planar) && !visit(c) {
                    return false;
                }
            }
        }
    }
    true
}

/// Line of sight between cell centres read from the grid's bit tables, with exactly
/// `line_of_sight`'s rule (closed squares without corner cutting, open interiors with it): the
/// segment's cells are, along its major axis, one run per line of the other axes, found in
/// integer arithmetic and tested a 64-cell word at a time. Obstacle counts over 4x4(x4) bricks
/// first clear whole groups of lines at once (a box holding no obstacle), so a long segment
/// through open space costs a few look-ups rather than a scan. Theta*'s test.
#[derive(Debug, Clone, Copy)]
pub struct CentreSight<'a> {
    tables: &'a BitTables,
    bricks: &'a BrickCounts,
    padded: [usize; 3],
    pad: [usize; 3],
    closed: bool,
}

/// Groups of at most this many lines are scanned rather than split further.
const LEAF_LINES: i64 = 8;

impl<'a> CentreSight<'a> {
    /// The test on `grid` under the corner rule; builds (once, kept with the grid) its bit
    /// tables and its brick counts.
    pub fn new(grid: &'a OccupancyGrid, corner_cutting: bool) -> Result<Self> {
        Ok(Self {
            tables: grid.bit_tables()?,
            bricks: grid.brick_counts()?,
            padded: grid.padded_dims(),
            pad: grid.pad(),
            closed: !corner_cutting,
        })
    }

    /// Whether the segment between the centres of the cells at padded coordinates `a` and `b`
    /// (inside the grid) touches no blocked cell: `line_of_sight` on those centres.
    pub fn clear(&self, a: [u32; 3], b: [u32; 3]) -> bool {
        let seg = Segment::new(a, b, self.closed);
        if seg.major == 0 {
            return self.run_free(&seg, 0, 0, 0, 0);
        }
        self.clear_lines(&seg, 0, seg.e[0])
    }

    /// Lines `p..=q` of the first minor axis are free: a group whose bounding box holds no
    /// obstacle at once, a small one by scanning its runs (from b's end: a shortcut from an
    /// expanded node's parent fails near the new node), a larger one split in two.
    fn clear_lines(&self, seg: &Segment, p: i64, q: i64) -> bool {
        let (first, last) = seg.major_span(p, q);
        let (k2_lo, k2_hi) = (seg.k2_span(p).0, seg.k2_span(q).1);
        let lo = self.cell(seg, first, p, k2_lo);
        let hi = self.cell(seg, last, q, k2_hi);
        let (lo, hi) = (
            std::array::from_fn(|k| lo[k].min(hi[k]) - self.pad[k]),
            std::array::from_fn(|k| lo[k].max(hi[k]) - self.pad[k]),
        );
        if self.bricks.empty(lo, hi) {
            return true;
        }
        if q - p < LEAF_LINES {
            return (p..=q).rev().all(|k1| {
                let (lo, hi) = seg.k2_span(k1);
                (lo..=hi).all(|k2| {
                    seg.run(k1, k2)
                        .is_none_or(|(f, l)| self.run_free(seg, k1, k2, f, l))
                })
            });
        }
        let mid = p + (q - p) / 2;
        self.clear_lines(seg, mid + 1, q) && self.clear_lines(seg, p, mid)
    }

    /// Padded coordinates of major offset `i` on line (`k1`, `k2`).
    #[inline]
    fn cell(&self, seg: &Segment, i: i64, k1: i64, k2: i64) -> [usize; 3] {
        let mut c = [0usize; 3];
        c[seg.axes[0]] = seg.at(0, i);
        c[seg.axes[1]] = seg.at(1, k1);
        c[seg.axes[2]] = seg.at(2, k2);
        c
    }

    /// Whether cells `first..=last` (major offsets) of line (`k1`, `k2`) are all free.
    fn run_free(&self, seg: &Segment, k1: i64, k2: i64, first: i64, last: i64) -> bool {
        let c = self.cell(seg, first, k1, k2);
        let (x, y) = (c[seg.axes[0]], seg.at(0, last));
        let (lo, hi) = (x.min(y), x.max(y));
        let [_, py, pz] = self.padded;
        let (lines, line): (&BitLines, usize) = match seg.axes[0] {
            0 => (&self.tables.rows, c[1] * pz + c[2]),
            1 => (&self.tables.columns, c[0] * pz + c[2]),
            _ => (&self.tables.stacks, c[0] * py + c[1]),
        };
        run_free(lines, line, lo, hi)
    }
}

/// Whether cells `lo..=hi` of a bit line are all free, a 64-cell window at a time.
#[inline]
fn run_free(lines: &BitLines, line: usize, lo: usize, hi: usize) -> bool {
    let mut base = lo;
    loop {
        let w = lines.window(line, base as isize);
        let n = hi - base + 1;
        if n <= 64 {
            let mask = u64::MAX >> (64 - n);
            return w & mask == mask;
        }
        if w != u64::MAX {
            return false;
        }
        base += 64;
    }
}

/// A segment between cell centres in integer arithmetic. The axes are ordered major first
/// (`axes[0]`, the longest extent `major`), then the minor ones with extents `e[0]`, `e[1]`;
/// cells are counted as offsets from `a` along each axis towards `b`. Positions along the major
/// axis are scaled by `2 E1 E2` (E = max(e, 1)), which makes every cell and slab boundary an
/// integer: a minor line k spans major positions `major (2k -+ 1) E_other`, a major cell i
/// spans `(2i -+ 1) E1 E2`.
struct Segment {
    a: [i64; 3],
    sign: [i64; 3],
    axes: [usize; 3],
    major: i64,
    e: [i64; 2],
    /// E2 and E1: the factor of each minor axis's slab bounds.
    factor: [i64; 2],
    half: i64,
    /// 1 / (2 E1 E2) and 1 / (2 major E1): the divisors of `floor_div`.
    inv: [f64; 2],
    closed: bool,
}

/// floor(x / d) for d > 0, by a multiplication with the rounded reciprocal `inv`, truncated,
/// and one correction (exact: |x| < 2^40 here, so the product is off by far less than 1 / d,
/// and the truncation by at most one).
#[inline(always)]
fn floor_div(x: i64, d: i64, inv: f64) -> i64 {
    let q = (x as f64 * inv) as i64;
    if q * d > x {
        q - 1
    } else if (q + 1) * d <= x {
        q + 1
    } else {
        q
    }
}

impl Segment {
    fn new(a: [u32; 3], b: [u32; 3], closed: bool) -> Self {
        let d: [i64; 3] = std::array::from_fn(|k| i64::from(b[k]) - i64::from(a[k]));
        let m = (0..3).max_by_key(|&k| (d[k].abs(), 3 - k)).unwrap_or(0);
        let (u, v) = match m {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        // The longer minor axis first: its lines are what groups split along.
        let (u, v) = if d[v].abs() > d[u].abs() {
            (v, u)
        } else {
            (u, v)
        };
        let e = [d[u].abs(), d[v].abs()];
        let big = [e[0].max(1), e[1].max(1)];
        Self {
            a: a.map(i64::from),
            sign: d.map(|x| if x < 0 { -1 } else { 1 }),
            axes: [m, u, v],
            major: d[m].abs(),
            e,
            factor: [big[1], big[0]],
            half: big[0] * big[1],
            inv: [
                1.0 / (2 * big[0] * big[1]) as f64,
                1.0 / (2 * d[m].abs() * big[0]).max(1) as f64,
            ],
            closed,
        }
    }

    /// The padded coordinate along `axes[which]` of offset `off`.
    #[inline]
    fn at(&self, which: usize, off: i64) -> usize {
        let k = self.axes[which];
        (self.a[k] + self.sign[k] * off) as usize
    }

    /// Scaled major positions of minor line `k` of minor axis `which` (unbounded when that
    /// axis has no extent: its only line, 0, holds the whole segment).
    #[inline]
    fn slab(&self, which: usize, k: i64) -> (i64, i64) {
        if self.e[which] == 0 {
            (i64::MIN / 4, i64::MAX / 4)
        } else {
            let f = self.major * self.factor[which];
            ((2 * k - 1) * f, (2 * k + 1) * f)
        }
    }

    /// The lines of the second minor axis that line `k1` of the first can meet (a superset).
    fn k2_span(&self, k1: i64) -> (i64, i64) {
        if self.e[1] == 0 {
            return (0, 0);
        }
        let (lo, hi) = self.slab(0, k1);
        let (lo, hi) = (lo.max(0), hi.min(self.major * 2 * self.half));
        let m = self.major * self.factor[1];
        let inv = self.inv[1];
        let first = -floor_div(m - lo, 2 * m, inv);
        let last = floor_div(hi + m, 2 * m, inv);
        (first.max(0), last.min(self.e[1]))
    }

    /// The major offsets of the cells lines `p..=q` of the first minor axis can hold (a
    /// superset under either rule).
    fn major_span(&self, p: i64, q: i64) -> (i64, i64) {
        let (lo, hi) = (
            self.slab(0, p).0.max(0),
            self.slab(0, q).1.min(self.major * 2 * self.half),
        );
        let (l, h) = (2 * self.half, self.half);
        let inv = self.inv[0];
        (-floor_div(h - lo, l, inv), floor_div(hi + h, l, inv))
    }

    /// The major offsets of the cells of line (`k1`, `k2`) the segment touches, if any.
    #[inline]
    fn run(&self, k1: i64, k2: i64) -> Option<(i64, i64)> {
        let (l1, h1) = self.slab(0, k1);
        let (l2, h2) = self.slab(1, k2);
        let lo = l1.max(l2).max(0);
        let hi = h1.min(h2).min(self.major * 2 * self.half);
        let (l, h, inv) = (2 * self.half, self.half, self.inv[0]);
        if self.closed {
            // Cell i's closed span meets [lo, hi].
            (lo <= hi).then(|| (-floor_div(h - lo, l, inv), floor_div(hi + h, l, inv)))
        } else {
            // Cell i's open span meets the open part of [lo, hi], which has positive length.
            (lo < hi).then(|| {
                (
                    floor_div(lo - h, l, inv) + 1,
                    -floor_div(-(hi + h), l, inv) - 1,
                )
            })
        }
    }
}

fn ordered(a: f64, b: f64) -> (f64, f64) {
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}

/// Cells whose closed square meets `[lo, hi]` (widened by MARGIN), clipped to one cell beyond
/// the grid on either side.
fn cell_span(lo: f64, hi: f64, n: usize) -> std::ops::RangeInclusive<i64> {
    let first = ((lo - MARGIN - 0.5).ceil() as i64).max(-1);
    let last = ((hi + MARGIN + 0.5).floor() as i64).min(n as i64);
    first..=last
}

/// Parameter interval within `[t0, t1]` where the coordinate lies in cell `c`'s widened slab.
fn slab(p: f64, d: f64, c: i64, t0: f64, t1: f64) -> Option<(f64, f64)> {
    let (lo, hi) = (c as f64 - 0.5 - MARGIN, c as f64 + 0.5 + MARGIN);
    let (s0, s1) = if d == 0.0 {
        if p < lo || p > hi {
            return None;
        }
        (t0, t1)
    } else {
        let (u, v) = ordered((lo - p) / d, (hi - p) / d);
        (u.max(t0), v.min(t1))
    };
    (s0 <= s1).then_some((s0, s1))
}

/// Exact segment-versus-cell test: closed square (touching counts) or open interior.
fn touches(pa: &Vector3<f64>, d: &Vector3<f64>, c: [i64; 3], closed: bool, planar: bool) -> bool {
    let (mut enter, mut exit) = (f64::NEG_INFINITY, f64::INFINITY);
    let axes = if planar { 2 } else { 3 };
    for k in 0..axes {
        let (lo, hi) = (c[k] as f64 - 0.5, c[k] as f64 + 0.5);
        if d[k] == 0.0 {
            let inside = if closed {
                lo <= pa[k] && pa[k] <= hi
            } else {
                lo < pa[k] && pa[k] < hi
            };
            if !inside {
                return false;
            }
        } else {
            let (u, v) = ordered((lo - pa[k]) / d[k], (hi - pa[k]) / d[k]);
            enter = enter.max(u);
            exit = exit.min(v);
        }
    }
    if closed {
        enter <= exit && enter <= 1.0 && exit >= 0.0
    } else {
        enter < exit && enter < 1.0 && exit > 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::test_grids::{grid2, random_grid};
    use proptest::prelude::*;

    #[test]
    fn diagonal_grazing_a_corner_depends_on_the_rule() {
        let g = grid2(3, &[[1, 0]]);
        assert!(!line_of_sight(&g, [0.0, 0.0, 0.0], [1.0, 1.0, 0.0], false));
        assert!(line_of_sight(&g, [0.0, 0.0, 0.0], [1.0, 1.0, 0.0], true));
    }

    #[test]
    fn axis_segment_along_a_cell_edge() {
        let g = grid2(3, &[[1, 1]]);
        // x = 0.5 is the edge of column 1: touching it collides only without corner cutting.
        assert!(!line_of_sight(&g, [0.5, 0.0, 0.0], [0.5, 2.0, 0.0], false));
        assert!(line_of_sight(&g, [0.5, 0.0, 0.0], [0.5, 2.0, 0.0], true));
        assert!(line_of_sight(&g, [0.0, 0.0, 0.0], [0.0, 2.0, 0.0], false));
    }

    #[test]
    fn lists_exact_cells_of_a_shallow_segment() {
        let g = grid2(5, &[]);
        let mut cells = vec![];
        for_each_touched_cell(&g, [0.0, 0.0, 0.0], [4.0, 1.0, 0.0], true, |c| {
            cells.push([c[0], c[1]]);
            true
        });
        cells.sort();
        // y = x / 4 crosses y = 0.5 at x = 2, the corner shared by columns 1.5..2.5.
        assert_eq!(cells, vec![[0, 0], [1, 0], [2, 0], [2, 1], [3, 1], [4, 1]]);
    }

    #[test]
    fn three_d_corner_diagonal_touches_its_bounding_cube() {
        let flags = vec![false; 8];
        let g = OccupancyGrid::from_blocked(&[2, 2, 2], flags).unwrap();
        let mut n = 0;
        for_each_touched_cell(&g, [0.0; 3], [1.0; 3], true, |_| {
            n += 1;
            true
        });
        assert_eq!(n, 8);
        let mut m = 0;
        for_each_touched_cell(&g, [0.0; 3], [1.0; 3], false, |_| {
            m += 1;
            true
        });
        assert_eq!(m, 2);
    }

    /// The bit-table test on cell centres against the exact test (`line_of_sight`, cell by
    /// cell), on random grids wider than a word, both corner rules, 2D and 3D: random pairs of
    /// cells, and segments along small integer directions (which cross cell corners and run
    /// along edges, where the two rules differ).
    fn centre_sight_agrees(shape: &[usize], percent: u64, seed: u64, corner_cutting: bool) {
        let grid = random_grid(shape, percent, seed);
        let sight = CentreSight::new(&grid, corner_cutting).unwrap();
        let dims = grid.dims();
        let pad = grid.pad();
        let mut rng = crate::rng::Rng::new(seed ^ 0x5eed);
        let cell = |rng: &mut crate::rng::Rng| -> [i64; 3] {
            std::array::from_fn(|k| (rng.next_u64() % dims[k] as u64) as i64)
        };
        for i in 0..200 {
            let a = cell(&mut rng);
            let b = if i % 2 == 0 {
                cell(&mut rng)
            } else {
                let step: [i64; 3] = std::array::from_fn(|k| {
                    if dims[k] == 1 {
                        0
                    } else {
                        (rng.next_u64() % 7) as i64 - 3
                    }
                });
                let n = 1 + (rng.next_u64() % 40) as i64;
                std::array::from_fn(|k| (a[k] + n * step[k]).clamp(0, dims[k] as i64 - 1))
            };
            let padded = |c: [i64; 3]| std::array::from_fn(|k| (c[k] + pad[k] as i64) as u32);
            let centre = |c: [i64; 3]| c.map(|v| v as f64);
            assert_eq!(
                sight.clear(padded(a), padded(b)),
                line_of_sight(&grid, centre(a), centre(b), corner_cutting),
                "{shape:?} {percent}% seed {seed} cc {corner_cutting}: {a:?} -> {b:?}"
            );
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

        #[test]
        fn centre_sight_equals_the_exact_test(
            three in any::<bool>(),
            seed in any::<u64>(),
            percent in prop_oneof![Just(0u64), 1u64..4, 4u64..45],
            corner_cutting in any::<bool>(),
            sides in (1usize..90, 1usize..90, 1usize..12),
        ) {
            let shape: Vec<usize> = if three {
                // Each axis in turn the long one, so every bit table is read across words.
                let mut s = vec![sides.0.min(12), sides.1, sides.2];
                s.rotate_left((seed % 3) as usize);
                s
            } else {
                vec![sides.0 * 2, sides.1]
            };
            centre_sight_agrees(&shape, percent, seed, corner_cutting);
        }
    }

    #[test]
    fn outside_counts_as_blocked() {
        let g = grid2(3, &[]);
        assert!(!line_of_sight(&g, [-0.5, 0.0, 0.0], [2.0, 0.0, 0.0], false));
        assert!(line_of_sight(&g, [-0.5, 0.0, 0.0], [2.0, 0.0, 0.0], true));
        assert!(check_point(&g, "a", &[3.0, 0.0]).is_err());
        assert!(check_point(&g, "a", &[f64::NAN, 0.0]).is_err());
    }
}
