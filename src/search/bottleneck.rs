//! The widest way between two cells: the largest radius r at which `goal` is reachable from
//! `start` under the radius rule (`search::radius`: a move needs every cell of its bounding
//! box to keep clearance r, corner cutting off), and the cell that limits it. This is what a
//! radius's no_path message names. A maximin Dijkstra: cells leave the heap in decreasing
//! order of their best bottleneck, so the goal's, when it leaves, is the widest way's.
use crate::error::Result;
use crate::grid::clearance::segment_clearance;
use crate::grid::OccupancyGrid;
use crate::interrupt::Interrupt;
use crate::memory;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The widest way's limiting cell and its clearance (cells, at most the cap asked for).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bottleneck {
    pub clearance: f64,
    pub cell: [usize; 3],
}

/// One heap entry: a cell and the bottleneck of the best way found to it.
#[derive(PartialEq)]
struct Entry {
    width: f64,
    cell: [usize; 3],
}

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        self.width
            .total_cmp(&other.width)
            .then_with(|| other.cell.cmp(&self.cell))
    }
}

/// The bottleneck of the widest way from free `start` to free `goal` on the 8 (26) neighbour
/// moves without corner cutting, each cell's clearance capped at `cap` (`cap` > 0: the radius
/// that failed, so only clearances below it need be exact); None when no way exists. The
/// expansions are the cells reached more widely than the answer; the tables are the grid's size.
pub fn widest_bottleneck(
    grid: &OccupancyGrid,
    start: [usize; 3],
    goal: [usize; 3],
    cap: f64,
    stop: &Interrupt,
) -> Result<Option<Bottleneck>> {
    let dims = grid.dims();
    let d = grid.ndim();
    let index = |c: [usize; 3]| (c[0] * dims[1] + c[1]) * dims[2] + c[2];
    // Per cell: its clearance (NaN until needed), the best bottleneck reaching it and the cell
    // that sets it (NaN / unset until reached).
    let n = grid.cell_count();
    let mut widths = memory::filled("the clearances", n, f64::NAN)?;
    let mut reached = memory::filled("the bottlenecks", n, f64::NAN)?;
    let mut limiting = memory::filled("the limiting cells", n, [0usize; 3])?;
    let mut width = |c: [usize; 3]| -> f64 {
        let w = &mut widths[index(c)];
        if w.is_nan() {
            *w = if grid.is_blocked(c.map(|v| v as i64)) {
                0.0
            } else {
                let p = c.map(|v| v as f64);
                segment_clearance(grid, p, p, cap)
            };
        }
        *w
    };
    let (ws, wg) = (width(start), width(goal));
    let own = ws.min(wg);
    reached[index(start)] = own;
    limiting[index(start)] = if ws <= wg { start } else { goal };
    let mut heap = BinaryHeap::from([Entry {
        width: own,
        cell: start,
    }]);
    let offsets: Vec<[i64; 3]> = (0..3i64.pow(d as u32))
        .map(|k| {
            let mut o = [0i64; 3];
            for (axis, v) in o.iter_mut().enumerate().take(d) {
                *v = (k / 3i64.pow(axis as u32)) % 3 - 1;
            }
            o
        })
        .filter(|o| o.iter().any(|&v| v != 0))
        .collect();
    let mut popped = 0u64;
    while let Some(Entry { width: w, cell }) = heap.pop() {
        let at = index(cell);
        if reached[at] > w {
            continue;
        }
        if cell == goal {
            return Ok(Some(Bottleneck {
                clearance: w,
                cell: limiting[at],
            }));
        }
        popped += 1;
        if popped.is_multiple_of(4096) {
            stop.check()?;
        }
        'moves: for o in &offsets {
            let mut next = [0usize; 3];
            for axis in 0..3 {
                let v = cell[axis] as i64 + o[axis];
                if v < 0 || v >= dims[axis] as i64 {
                    continue 'moves;
                }
                next[axis] = v as usize;
            }
            let to = index(next);
            if reached[to] >= w {
                continue; // not NaN: reached at least as wide already
            }
            // The move keeps the least clearance of its bounding box's cells.
            let (mut clear, mut cell_limit) = (w, limiting[at]);
            for k in 0..(1usize << d) {
                let mut c = cell;
                for axis in 0..d {
                    if k >> axis & 1 == 1 {
                        c[axis] = next[axis];
                    }
                }
                let cw = width(c);
                if cw < clear {
                    (clear, cell_limit) = (cw, c);
                }
            }
            if clear > 0.0 && (reached[to].is_nan() || reached[to] < clear) {
                reached[to] = clear;
                limiting[to] = cell_limit;
                heap.push(Entry {
                    width: clear,
                    cell: next,
                });
            }
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::test_grids::grid2;
    use crate::search::{RadiusGrid, SearchOptions, SearchStatus, Workspace};

    #[test]
    fn a_gap_limits_the_way() {
        // A wall at x = 10 with a gap of three cells (y = 9..11): the widest way passes its middle.
        let blocked: Vec<[usize; 2]> = (0..20)
            .filter(|y| !(9..12).contains(y))
            .map(|y| [10, y])
            .collect();
        let g = grid2(20, &blocked);
        let b = widest_bottleneck(&g, [3, 3, 0], [16, 16, 0], 5.0, &Interrupt::never())
            .unwrap()
            .unwrap();
        assert_eq!(
            b,
            Bottleneck {
                clearance: 1.5,
                cell: [10, 10, 0]
            }
        );
    }

    #[test]
    fn the_bottleneck_is_the_largest_radius_that_reaches_the_goal() {
        let stop = Interrupt::never();
        let mut state = 11u64;
        for case in 0..25 {
            let n = 14;
            let blocked: Vec<[usize; 2]> = (0..n * n)
                .filter(|_| {
                    state = state
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    (state >> 33) % 100 < 18
                })
                .map(|i| [i / n, i % n])
                .filter(|c| *c != [1, 1] && *c != [12, 12])
                .collect();
            let g = grid2(n, &blocked);
            let Some(b) = widest_bottleneck(&g, [1, 1, 0], [12, 12, 0], 4.0, &stop).unwrap() else {
                continue;
            };
            let reaches = |r: f64| {
                let rg = RadiusGrid::new(&g, r, false, &stop).unwrap();
                match rg.astar(
                    &[1, 1],
                    &[12, 12],
                    &SearchOptions::default(),
                    &mut Workspace::default(),
                    &stop,
                ) {
                    Ok(o) => o.status == SearchStatus::Found,
                    Err(_) => false, // an end closer than r
                }
            };
            assert!(reaches(b.clearance), "case {case}: {b:?}");
            assert!(!reaches(b.clearance + 1e-6), "case {case}: {b:?}");
        }
    }
}
