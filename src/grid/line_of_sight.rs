//! Exact, conservative segment traversal: every cell whose square (cube) a straight segment
//! touches. Pruning and smoothing are built on it.
//!
//! Cell `c` is the closed unit square (cube) centred on `c`. Without corner cutting a segment
//! collides with a blocked cell when it meets the closed square, so grazing an edge or corner
//! counts; with corner cutting only entering the open interior counts. A grid path is valid under
//! the MovingAI rule exactly when each of its steps passes the closed test.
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
    use crate::grid::test_grids::grid2;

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

    #[test]
    fn outside_counts_as_blocked() {
        let g = grid2(3, &[]);
        assert!(!line_of_sight(&g, [-0.5, 0.0, 0.0], [2.0, 0.0, 0.0], false));
        assert!(line_of_sight(&g, [-0.5, 0.0, 0.0], [2.0, 0.0, 0.0], true));
        assert!(check_point(&g, "a", &[3.0, 0.0]).is_err());
        assert!(check_point(&g, "a", &[f64::NAN, 0.0]).is_err());
    }
}
