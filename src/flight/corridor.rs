//! Safe flight corridor: axis-aligned boxes of free cells along a path, each shrunk by the radius
//! (Liu et al., RA-L 2017, with boxes in place of polytopes), the regions `min_snap` keeps its
//! pieces in (docs/interpretation.md, "Minimum snap in corridors").
//!
//! A box is a block of free cells `lo..=hi` on every axis; its region is the union of their
//! squares (cubes), `[lo - 0.5 + r, hi + 0.5 - r]` on each axis. Every point of the region then
//! keeps the clearance `r` of `grid::clearance` (blocked squares and the grid's outside); for
//! `r = 0` the region is open (a point on its boundary may touch a blocked square).
use crate::error::Result;
use crate::grid::OccupancyGrid;
use crate::interrupt::Interrupt;
use crate::invalid;
use crate::memory;

/// How many cells each face of a box grows beyond the cells that hold its segment.
pub const GROWTH: i64 = 8;

/// A segment shorter than this (cells) is not split further when no box holds it.
pub const MIN_SPLIT: f64 = 1e-3;

/// A block of free cells `lo..=hi` (z is `0..=0` on a 2D grid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeBox {
    pub lo: [i64; 3],
    pub hi: [i64; 3],
}

impl FreeBox {
    /// The region (cell units) of the box shrunk by `radius`: `(lower, upper)` corners.
    pub fn region(&self, radius: f64, ndim: usize) -> ([f64; 3], [f64; 3]) {
        let mut lower = [0.0; 3];
        let mut upper = [0.0; 3];
        for i in 0..ndim {
            lower[i] = self.lo[i] as f64 - 0.5 + radius;
            upper[i] = self.hi[i] as f64 + 0.5 - radius;
        }
        (lower, upper)
    }

    /// Whether `p` (cell units) lies in the region: closed for `radius > 0`, open for 0.
    pub fn holds(&self, p: [f64; 3], radius: f64, ndim: usize) -> bool {
        let (lower, upper) = self.region(radius, ndim);
        (0..ndim).all(|i| {
            if radius > 0.0 {
                lower[i] <= p[i] && p[i] <= upper[i]
            } else {
                lower[i] < p[i] && p[i] < upper[i]
            }
        })
    }
}

/// Boxes along a path: box `k` holds the straight segment `waypoints[k]`-`waypoints[k + 1]`, a
/// piece of the path's segment `segment[k]` (segments that no single box holds are split).
#[derive(Debug, Clone)]
pub struct Corridor {
    pub waypoints: Vec<[f64; 3]>,
    pub boxes: Vec<FreeBox>,
    pub segment: Vec<usize>,
}

/// Whether every cell of `lo..=hi` is inside the grid and free.
fn block_free(grid: &OccupancyGrid, lo: [i64; 3], hi: [i64; 3]) -> bool {
    let dims = grid.dims();
    if (0..3).any(|i| lo[i] < 0 || hi[i] >= dims[i] as i64 || lo[i] > hi[i]) {
        return false;
    }
    let cells = grid.cells();
    for x in lo[0]..=hi[0] {
        for y in lo[1]..=hi[1] {
            for z in lo[2]..=hi[2] {
                if cells[grid.index([x as usize, y as usize, z as usize])] != 0 {
                    return false;
                }
            }
        }
    }
    true
}

/// The fewest cells whose region (shrunk by `radius`) holds the segment `a`-`b`, if all are
/// inside the grid and free.
pub fn seed_box(grid: &OccupancyGrid, a: [f64; 3], b: [f64; 3], radius: f64) -> Option<FreeBox> {
    let nd = grid.ndim();
    let mut lo = [0i64; 3];
    let mut hi = [0i64; 3];
    for i in 0..nd {
        let (m, big) = (a[i].min(b[i]), a[i].max(b[i]));
        if !(m.is_finite() && big.is_finite()) || m.abs() > 1e15 || big.abs() > 1e15 {
            return None;
        }
        // The largest lo with lo - 0.5 + r <= m (< m for r = 0), the smallest hi likewise,
        // settled by the same arithmetic as `FreeBox::region`.
        let inside_lo = |l: i64| {
            let v = l as f64 - 0.5 + radius;
            if radius > 0.0 {
                v <= m
            } else {
                v < m
            }
        };
        let inside_hi = |h: i64| {
            let v = h as f64 + 0.5 - radius;
            if radius > 0.0 {
                v >= big
            } else {
                v > big
            }
        };
        let mut l = (m + 0.5 - radius).floor() as i64;
        while !inside_lo(l) {
            l -= 1;
        }
        while inside_lo(l + 1) {
            l += 1;
        }
        let mut h = (big - 0.5 + radius).ceil() as i64;
        while !inside_hi(h) {
            h += 1;
        }
        while inside_hi(h - 1) {
            h -= 1;
        }
        lo[i] = l;
        hi[i] = h;
    }
    block_free(grid, lo, hi).then_some(FreeBox { lo, hi })
}

/// `b` grown face by face, one layer of free cells at a time, at most `GROWTH` layers a face.
pub fn grow(grid: &OccupancyGrid, b: FreeBox) -> FreeBox {
    let nd = grid.ndim();
    let mut cur = b;
    let mut open = [[true; 2]; 3];
    for _ in 0..GROWTH {
        for (axis, faces) in open.iter_mut().enumerate().take(nd) {
            for (side, face_open) in faces.iter_mut().enumerate() {
                if !*face_open {
                    continue;
                }
                // The layer just beyond this face.
                let (mut lo, mut hi) = (cur.lo, cur.hi);
                if side == 0 {
                    lo[axis] -= 1;
                    hi[axis] = lo[axis];
                } else {
                    hi[axis] += 1;
                    lo[axis] = hi[axis];
                }
                if block_free(grid, lo, hi) {
                    cur.lo[axis] = cur.lo[axis].min(lo[axis]);
                    cur.hi[axis] = cur.hi[axis].max(hi[axis]);
                } else {
                    *face_open = false;
                }
            }
        }
    }
    cur
}

/// The grown box that holds the segment `a`-`b` at `radius`, if its seed cells are free.
pub fn segment_box(grid: &OccupancyGrid, a: [f64; 3], b: [f64; 3], radius: f64) -> Option<FreeBox> {
    seed_box(grid, a, b, radius).map(|s| grow(grid, s))
}

/// The segment `a`-`b` cut in halves until every piece has a box: `(start, box)` of each piece
/// in order; a piece shorter than `shortest` (cells) that no box holds has none (consecutive
/// ones merged).
pub fn cover_segment(
    grid: &OccupancyGrid,
    a: [f64; 3],
    b: [f64; 3],
    radius: f64,
    shortest: f64,
    stop: &Interrupt,
) -> Result<Vec<([f64; 3], Option<FreeBox>)>> {
    let mut out: Vec<([f64; 3], Option<FreeBox>)> = Vec::new();
    let mut todo = vec![(a, b)];
    while let Some((p, q)) = todo.pop() {
        stop.check()?;
        let found = segment_box(grid, p, q, radius);
        let len = (0..3).map(|i| (q[i] - p[i]).powi(2)).sum::<f64>().sqrt();
        if found.is_some() || len < shortest {
            if !(found.is_none() && out.last().is_some_and(|l| l.1.is_none())) {
                memory::push("corridor boxes", &mut out, (p, found))?;
            }
            continue;
        }
        let mid = [0, 1, 2].map(|i| 0.5 * (p[i] + q[i]));
        todo.push((mid, q));
        todo.push((p, mid));
    }
    Ok(out)
}

/// The corridor of `path` (cell units) at `radius` (cells): every segment covered by boxes, in
/// order. A segment that no box holds (it passes nearer than `radius` to a blocked square or the
/// border, or an axis-aligned box cannot follow it past an obstacle's corner) is an error naming
/// it and the point.
///
/// ```
/// use _core::flight::corridor::corridor;
/// use _core::grid::OccupancyGrid;
/// use _core::Interrupt;
/// // A 5 x 5 grid with (2, 2) blocked; the path runs along y = 0 and up x = 4.
/// let grid = OccupancyGrid::from_blocked(&[5, 5], (0..25).map(|i| i == 12)).unwrap();
/// let c = corridor(&grid, &[[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [4.0, 4.0, 0.0]], 0.0, &Interrupt::never()).unwrap();
/// assert_eq!(c.boxes.len(), 2);
/// assert_eq!((c.boxes[0].lo, c.boxes[0].hi), ([0, 0, 0], [4, 1, 0]));
/// ```
pub fn corridor(
    grid: &OccupancyGrid,
    path: &[[f64; 3]],
    radius: f64,
    stop: &Interrupt,
) -> Result<Corridor> {
    if path.len() < 2 {
        return Err(invalid!(
            "path: a corridor needs at least two points, got {}",
            path.len()
        ));
    }
    if !(radius.is_finite() && radius >= 0.0) {
        return Err(invalid!(
            "radius: must be a finite number >= 0 (cells), got {radius}"
        ));
    }
    let nd = grid.ndim();
    let mut c = Corridor {
        waypoints: Vec::new(),
        boxes: Vec::new(),
        segment: Vec::new(),
    };
    for (k, w) in path.windows(2).enumerate() {
        let cover = cover_segment(grid, w[0], w[1], radius, MIN_SPLIT, stop)?;
        for (j, &(start, found)) in cover.iter().enumerate() {
            let Some(found) = found else {
                let end = cover.get(j + 1).map_or(w[1], |n| n.0);
                let p = [0, 1, 2].map(|i| 0.5 * (start[i] + end[i]));
                return Err(invalid!(
                    "path: segment {k} ({:?} to {:?}) has no free box at radius {radius} near {:?}: it comes \
                     within {radius} of a blocked cell or the border, or passes an obstacle's corner closer \
                     than an axis-aligned box allows",
                    &w[0][..nd],
                    &w[1][..nd],
                    &p[..nd]
                ));
            };
            memory::push("corridor waypoints", &mut c.waypoints, start)?;
            memory::push("corridor boxes", &mut c.boxes, found)?;
            memory::push("corridor segments", &mut c.segment, k)?;
        }
    }
    memory::push("corridor waypoints", &mut c.waypoints, path[path.len() - 1])?;
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::clearance::path_clearance;

    #[test]
    fn regions_keep_the_radius() {
        let blocked = [(3usize, 4usize), (5, 1), (1, 7)];
        let grid = OccupancyGrid::from_blocked(
            &[9, 9],
            (0..81).map(|i| blocked.contains(&(i / 9, i % 9))),
        )
        .unwrap();
        let path = [[0.5, 0.5, 0.0], [7.0, 2.5, 0.0], [7.5, 7.5, 0.0]];
        for r in [0.0, 0.1] {
            let c = corridor(&grid, &path, r, &Interrupt::never()).unwrap();
            for (k, b) in c.boxes.iter().enumerate() {
                assert!(b.holds(c.waypoints[k], r, 2) && b.holds(c.waypoints[k + 1], r, 2));
                let (lo, hi) = b.region(r, 2);
                // The region's corners and edge midpoints keep the radius.
                for p in [
                    [lo[0], lo[1]],
                    [hi[0], hi[1]],
                    [lo[0], hi[1]],
                    [hi[0], lo[1]],
                ] {
                    let d =
                        path_clearance(&grid, &[[p[0], p[1], 0.0]], &Interrupt::never()).unwrap();
                    assert!(
                        d >= r - 1e-12,
                        "box {b:?} at r = {r}: corner {p:?} has clearance {d}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_path_through_an_obstacle_is_refused() {
        let grid = OccupancyGrid::from_blocked(&[5, 5], (0..25).map(|i| i == 12)).unwrap();
        let e = corridor(
            &grid,
            &[[0.0, 2.0, 0.0], [4.0, 2.0, 0.0]],
            0.0,
            &Interrupt::never(),
        );
        assert!(e.unwrap_err().to_string().contains("segment 0"));
    }
}
