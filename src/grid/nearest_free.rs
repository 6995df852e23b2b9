//! The free cell nearest a given one whose centre keeps a radius: the start or goal that
//! `radius=` accepts (the planners' end check, `search::radius::check_clear_cell`).
//!
//! Cells are examined in shells of growing Chebyshev distance k from the cell, so the work
//! follows the distance found, never the grid's size: every cell of shell k is at least k
//! away, so a cell found at Euclidean distance D ends the search after shell floor(D).
use super::clearance::{meets_radius, segment_clearance};
use super::occupancy::out_of_bounds;
use super::OccupancyGrid;
use crate::error::Result;
use crate::interrupt::Interrupt;
use crate::invalid;

/// The free cell nearest `cell` (Euclidean distance between centres; ties go to the smallest
/// coordinates) whose centre has exact clearance >= `radius` from the blocked squares (cubes)
/// and the grid's outside; `cell` itself when it qualifies, None when no cell does.
///
/// ```
/// use _core::grid::{nearest_free::nearest_free, OccupancyGrid};
/// use _core::interrupt::Interrupt;
/// let grid = OccupancyGrid::from_blocked(&[7, 7], (0..49).map(|i| i / 7 == 3)).unwrap(); // x = 3 blocked
/// let stop = Interrupt::never();
/// assert_eq!(nearest_free(&grid, &[3, 3], 0.0, &stop).unwrap(), Some([2, 3, 0]));
/// assert_eq!(nearest_free(&grid, &[3, 3], 1.5, &stop).unwrap(), Some([1, 3, 0]));
/// assert_eq!(nearest_free(&grid, &[3, 3], 9.0, &stop).unwrap(), None);
/// ```
pub fn nearest_free(
    grid: &OccupancyGrid,
    cell: &[i64],
    radius: f64,
    stop: &Interrupt,
) -> Result<Option<[usize; 3]>> {
    if !radius.is_finite() || radius < 0.0 {
        return Err(invalid!(
            "radius: must be a finite number >= 0 (cells), got {radius}"
        ));
    }
    let d = grid.ndim();
    if cell.len() != d {
        return Err(invalid!(
            "cell: expected {d} coordinates for a {d}D grid, got {}",
            cell.len()
        ));
    }
    let mut full = [0i64; 3];
    full[..d].copy_from_slice(cell);
    if grid.checked(full).is_none() {
        let ranges: Vec<(i64, i64)> = grid.shape().iter().map(|&n| (0, n as i64 - 1)).collect();
        return Err(out_of_bounds("cell", cell, &ranges, grid.shape()));
    }
    let accepts = |p: [i64; 3]| {
        if grid.is_blocked(p) {
            return false;
        }
        let c = p.map(|v| v as f64);
        radius == 0.0 || meets_radius(segment_clearance(grid, c, c, radius), radius)
    };
    let dims = grid.dims();
    let farthest = (0..d)
        .map(|k| full[k].max(dims[k] as i64 - 1 - full[k]))
        .max()
        .unwrap_or(0);
    let mut best: Option<(i64, [i64; 3])> = None;
    for k in 0..=farthest {
        if best.is_some_and(|(d2, _)| k * k > d2) {
            break;
        }
        stop.check()?;
        shell(d, k, |delta| {
            let p = [full[0] + delta[0], full[1] + delta[1], full[2] + delta[2]];
            if grid.checked(p).is_none() {
                return;
            }
            let d2: i64 = delta.iter().map(|v| v * v).sum();
            if best.is_none_or(|(b, q)| (d2, p) < (b, q)) && accepts(p) {
                best = Some((d2, p));
            }
        });
    }
    Ok(best.map(|(_, p)| p.map(|v| v as usize)))
}

/// Calls `visit` with every offset at Chebyshev distance exactly `k` (z = 0 in 2D).
fn shell(d: usize, k: i64, mut visit: impl FnMut([i64; 3])) {
    let span = |a: i64| -> Vec<i64> {
        if a == k {
            (-k..=k).collect()
        } else if k == 0 {
            vec![0]
        } else {
            vec![-k, k]
        }
    };
    for dx in -k..=k {
        if d == 2 {
            for dy in span(dx.abs()) {
                visit([dx, dy, 0]);
            }
            continue;
        }
        for dy in -k..=k {
            for dz in span(dx.abs().max(dy.abs())) {
                visit([dx, dy, dz]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The nearest qualifying cell by scanning every cell: the reference the shells must match.
    fn scanned(grid: &OccupancyGrid, c: [i64; 3], radius: f64) -> Option<[usize; 3]> {
        let dims = grid.dims();
        let mut best: Option<(i64, [i64; 3])> = None;
        for x in 0..dims[0] as i64 {
            for y in 0..dims[1] as i64 {
                for z in 0..dims[2] as i64 {
                    let p = [x, y, z];
                    let free = !grid.is_blocked(p);
                    let f = p.map(|v| v as f64);
                    let ok = free
                        && (radius == 0.0
                            || meets_radius(segment_clearance(grid, f, f, radius), radius));
                    let d2 = (0..3).map(|k| (p[k] - c[k]).pow(2)).sum::<i64>();
                    if ok && best.is_none_or(|(b, q)| (d2, p) < (b, q)) {
                        best = Some((d2, p));
                    }
                }
            }
        }
        best.map(|(_, p)| p.map(|v| v as usize))
    }

    #[test]
    fn shells_cover_each_offset_once() {
        for (d, k) in [(2, 0), (2, 3), (3, 0), (3, 2)] {
            let mut seen = Vec::new();
            shell(d, k, |o| seen.push(o));
            let n = seen.len();
            seen.sort();
            seen.dedup();
            let side = 2 * k + 1;
            let inner = (2 * k - 1).max(0);
            let expected = if d == 2 {
                side * side - inner * inner
            } else {
                side.pow(3) - inner.pow(3)
            };
            assert_eq!((n, seen.len()), (expected as usize, expected as usize));
        }
    }

    #[test]
    fn matches_a_scan_of_every_cell() {
        let stop = Interrupt::never();
        let mut state = 7u64;
        for case in 0..60 {
            let shape: Vec<usize> = if case % 3 == 0 {
                vec![6, 5, 4]
            } else {
                vec![9, 7]
            };
            let count: usize = shape.iter().product();
            let blocked: Vec<bool> = (0..count)
                .map(|_| {
                    state = state
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    (state >> 33) % 10 < 4
                })
                .collect();
            let grid = OccupancyGrid::from_blocked(&shape, blocked).unwrap();
            let c: Vec<i64> = shape
                .iter()
                .map(|&n| (case as i64 * 5) % n as i64)
                .collect();
            let mut full = [0i64; 3];
            full[..c.len()].copy_from_slice(&c);
            for radius in [0.0, 0.5, 0.75, 1.0, 1.5, 2.2] {
                assert_eq!(
                    nearest_free(&grid, &c, radius, &stop).unwrap(),
                    scanned(&grid, full, radius)
                );
            }
        }
    }

    #[test]
    fn bad_arguments_are_named() {
        let grid = OccupancyGrid::empty(&[4, 4]).unwrap();
        let stop = Interrupt::never();
        assert!(nearest_free(&grid, &[4, 0], 0.0, &stop)
            .unwrap_err()
            .to_string()
            .contains("cell"));
        assert!(nearest_free(&grid, &[1, 1, 1], 0.0, &stop)
            .unwrap_err()
            .to_string()
            .contains("cell"));
        assert!(nearest_free(&grid, &[1, 1], -1.0, &stop)
            .unwrap_err()
            .to_string()
            .contains("radius"));
    }
}
