//! Exact clearance of continuous paths, 2D and 3D: the Euclidean distance from segments to the
//! blocked cells' squares (cubes) and to the grid's outside, and the exact inflation whose free
//! cells are the centres with at least a given clearance. `radius=` in the planners is built on
//! these (docs/interpretation.md, "Radius").
//!
//! Cell `c` is the closed unit square (cube) centred on `c`; the outside is the complement of the
//! box `[-0.5, n_i - 0.5]` on every axis. Unlike `ObstacleDistance` (2D, no border), the border
//! counts as an obstacle here: a vehicle of radius r must stay r inside the map.
use super::{line_of_sight, OccupancyGrid};
use crate::error::Result;
use crate::interrupt::Interrupt;
use crate::invalid;
use crate::memory;

/// Exact distance from the segment `a`-`b` to the closed box `[lo, hi]` (0 if they meet).
///
/// The squared distance along p(t) = a + t (b - a) is a sum of per-axis clamped quadratics, so it
/// is quadratic between the breakpoints where a coordinate crosses `lo_i` or `hi_i`; each piece
/// is minimised in closed form and the point distance is evaluated there.
pub fn segment_box_distance(a: [f64; 3], b: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> f64 {
    let d = [0, 1, 2].map(|i| b[i] - a[i]);
    let at = |t: f64| [0, 1, 2].map(|i| a[i] + t * d[i]);
    let mut ts = [0.0f64; 8];
    ts[1] = 1.0;
    let mut n = 2;
    for i in 0..3 {
        if d[i] != 0.0 {
            for bound in [lo[i], hi[i]] {
                let t = (bound - a[i]) / d[i];
                if t > 0.0 && t < 1.0 {
                    ts[n] = t;
                    n += 1;
                }
            }
        }
    }
    let ts = &mut ts[..n];
    ts.sort_by(f64::total_cmp);
    let mut best = point_box_sq(a, lo, hi).min(point_box_sq(b, lo, hi));
    for w in ts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let mid = at(0.5 * (t0 + t1));
        // On this piece f(t) = sum over outside axes of (e_i + t d_i)^2.
        let (mut qa, mut qb) = (0.0, 0.0);
        for i in 0..3 {
            let e = if mid[i] < lo[i] {
                a[i] - lo[i]
            } else if mid[i] > hi[i] {
                a[i] - hi[i]
            } else {
                continue;
            };
            qa += d[i] * d[i];
            qb += 2.0 * e * d[i];
        }
        if qa > 0.0 {
            let t = (-qb / (2.0 * qa)).clamp(t0, t1);
            best = best.min(point_box_sq(at(t), lo, hi));
        }
    }
    best.sqrt()
}

/// Squared distance from `p` to the closed box `[lo, hi]`.
fn point_box_sq(p: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> f64 {
    (0..3)
        .map(|i| {
            let e = (lo[i] - p[i]).max(p[i] - hi[i]).max(0.0);
            e * e
        })
        .sum()
}

/// Distance from `p` to the grid's outside: min over the axes of `min(p_i + 0.5, n_i - 0.5 - p_i)`,
/// 0 if `p` is outside (or on the border).
pub fn border_distance(grid: &OccupancyGrid, p: [f64; 3]) -> f64 {
    let dims = grid.dims();
    (0..grid.ndim())
        .map(|i| (p[i] + 0.5).min(dims[i] as f64 - 0.5 - p[i]))
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
}

/// Exact distance from the segment `a`-`b` to the blocked squares (cubes) and the outside, or
/// `cap` if that is farther. 2D grids ignore z (pass 0).
///
/// The outside's distance is concave along a segment inside the box, so its minimum is at an end
/// point. Blocked cells: the segment is cut into pieces of length <= 1 and each piece scans the
/// cells whose square can lie within the current best of it (its bounding box grown by best +
/// 0.5), so the cost is about length x (2 cap + 3)^d.
///
/// ```
/// use _core::grid::{clearance::segment_clearance, OccupancyGrid};
/// let grid = OccupancyGrid::from_blocked(&[5, 5], (0..25).map(|i| i == 12)).unwrap();
/// // y = 0.5 passes 1 below the square of (2, 2) and 1 inside the border; y = 1 is 0.5 below.
/// assert_eq!(segment_clearance(&grid, [1.0, 0.5, 0.0], [3.0, 0.5, 0.0], 9.0), 1.0);
/// assert_eq!(segment_clearance(&grid, [1.0, 1.0, 0.0], [3.0, 1.0, 0.0], 9.0), 0.5);
/// assert_eq!(segment_clearance(&grid, [1.0, 1.0, 0.0], [3.0, 1.0, 0.0], 0.25), 0.25);
/// ```
pub fn segment_clearance(grid: &OccupancyGrid, a: [f64; 3], b: [f64; 3], cap: f64) -> f64 {
    let mut best = cap
        .min(border_distance(grid, a))
        .min(border_distance(grid, b));
    if best <= 0.0 || grid.blocked_count() == 0 {
        return best.max(0.0);
    }
    let nd = grid.ndim();
    let dims = grid.dims();
    let cells = grid.cells();
    let len = (0..nd).map(|i| (b[i] - a[i]).powi(2)).sum::<f64>().sqrt();
    let m = (len.ceil() as usize).max(1);
    let at = |k: usize| {
        let t = k as f64 / m as f64;
        [0, 1, 2].map(|i| a[i] + t * (b[i] - a[i]))
    };
    for k in 0..m {
        let (p0, p1) = (at(k), at(k + 1));
        let mut span = [(0i64, 0i64); 3];
        for i in 0..nd {
            let reach = best + 0.5 + 1e-9;
            let lo = ((p0[i].min(p1[i]) - reach).ceil() as i64).max(0);
            let hi = ((p0[i].max(p1[i]) + reach).floor() as i64).min(dims[i] as i64 - 1);
            span[i] = (lo, hi);
        }
        for x in span[0].0..=span[0].1 {
            for y in span[1].0..=span[1].1 {
                for z in span[2].0..=span[2].1 {
                    let q = [x as usize, y as usize, z as usize];
                    if cells[grid.index(q)] == 0 {
                        continue;
                    }
                    let c = [x as f64, y as f64, z as f64];
                    let lo = c.map(|v| v - 0.5);
                    let hi = c.map(|v| v + 0.5);
                    best = best.min(segment_box_distance(p0, p1, lo, hi));
                    if best == 0.0 {
                        return 0.0;
                    }
                }
            }
        }
    }
    best
}

/// Exact distance from the polyline `points` (a single point: that point) to the blocked squares
/// (cubes) and the outside. The cap of `segment_clearance` doubles (1, 2, 4, ...) until the
/// result is below it; the outside bounds the distance, so this ends.
pub fn path_clearance(grid: &OccupancyGrid, points: &[[f64; 3]], stop: &Interrupt) -> Result<f64> {
    let mut cap = 1.0;
    loop {
        let best = capped_path_clearance(grid, points, cap, stop)?;
        if best < cap {
            return Ok(best);
        }
        cap *= 2.0;
    }
}

/// `path_clearance` of `points`, or `cap` if that is farther: one pass of `segment_clearance` at
/// that cap (about length x (2 cap + 3)^d), for the test "clearance >= r" that needs to look no
/// farther than r, however open the space around the path is.
pub fn capped_path_clearance(
    grid: &OccupancyGrid,
    points: &[[f64; 3]],
    cap: f64,
    stop: &Interrupt,
) -> Result<f64> {
    if points.is_empty() {
        return Err(invalid!("path: is empty; expected at least one point"));
    }
    let mut best = cap;
    if points.len() == 1 {
        best = segment_clearance(grid, points[0], points[0], best);
    }
    for w in points.windows(2) {
        stop.check()?;
        best = segment_clearance(grid, w[0], w[1], best);
    }
    Ok(best)
}

/// Relative rounding allowed in the radius test: a computed clearance passes radius r > 0 when
/// it is >= r (1 - RELATIVE_ROUNDING), since exact distances equal to r may round just below it.
/// No absolute tolerance: it would admit contact for r below it (docs/interpretation.md,
/// "How r > 0 is compared").
pub const RELATIVE_ROUNDING: f64 = 1e-12;

/// Whether a computed clearance `clear` meets `radius` > 0, up to `RELATIVE_ROUNDING`: 0 never
/// does, however small the radius.
pub fn meets_radius(clear: f64, radius: f64) -> bool {
    clear > 0.0 && clear >= radius * (1.0 - RELATIVE_ROUNDING)
}

/// Whether the segment `a`-`b` keeps clearance >= `radius` > 0 from the blocked squares (cubes)
/// and the outside: it touches none of them (`line_of_sight` without corner cutting, the exact
/// contact test, so a clearance of 0 never passes whatever the rounding of the distance) and its
/// exact clearance `meets_radius`.
pub fn segment_keeps(grid: &OccupancyGrid, a: [f64; 3], b: [f64; 3], radius: f64) -> bool {
    meets_radius(segment_clearance(grid, a, b, radius), radius) && line_of_sight(grid, a, b, false)
}

/// The segment test of the post-processing stages (pruning, B-spline).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SegmentTest {
    /// `line_of_sight` under the corner rule: radius 0, the exact collision test.
    LineOfSight { corner_cutting: bool },
    /// Exact clearance (`segment_clearance`) >= the radius (> 0); the corner rule is moot.
    Radius(f64),
}

impl SegmentTest {
    /// The test for `radius` (finite, >= 0; the error names `radius`) and the corner rule.
    pub fn new(radius: f64, corner_cutting: bool) -> Result<Self> {
        if !radius.is_finite() || radius < 0.0 {
            return Err(invalid!(
                "radius: must be a finite number >= 0 (cells), got {radius}"
            ));
        }
        Ok(if radius > 0.0 {
            Self::Radius(radius)
        } else {
            Self::LineOfSight { corner_cutting }
        })
    }

    /// Whether the segment `a`-`b` passes, keeping `extra` cells beyond the radius (the
    /// B-spline's chord deviation); line of sight ignores `extra`.
    pub fn passes(&self, grid: &OccupancyGrid, a: [f64; 3], b: [f64; 3], extra: f64) -> bool {
        match *self {
            Self::LineOfSight { corner_cutting } => line_of_sight(grid, a, b, corner_cutting),
            Self::Radius(r) => segment_keeps(grid, a, b, r + extra),
        }
    }
}

/// The grid whose blocked cells are those whose centre lies closer than `radius` to a blocked
/// square (cube) or the outside: the exact inflation. Its free cells have clearance >= radius, and
/// so do the moves between them without corner cutting (the theorem at `search::radius`).
/// `radius = 0` gives the grid itself.
///
/// The squared distance from centre c to the square of q is sum_i h(c_i - q_i) with
/// h(D) = max(|D| - 0.5, 0)^2, so one min-plus pass per axis (window |D| <= ceil(radius) + 1)
/// computes it exactly. It is kept as 4 h = (2|D| - 1)^2 in integers, saturated just above
/// 4 radius^2 (u32: radius <= half the smallest side, else everything is blocked by the border),
/// and compared with (2 radius)^2 exactly (`below_square`): no rounding of the square and no
/// underflow, so a blocked cell stays blocked for every radius > 0, however small.
pub fn inflate_to_squares(
    grid: &OccupancyGrid,
    radius: f64,
    stop: &Interrupt,
) -> Result<OccupancyGrid> {
    if !radius.is_finite() || radius < 0.0 {
        return Err(invalid!(
            "radius: must be a finite number >= 0 (cells), got {radius}"
        ));
    }
    if radius == 0.0 {
        return Ok(grid.clone());
    }
    let nd = grid.ndim();
    let dims = grid.dims();
    let shape = grid.shape();
    if shape.iter().any(|&n| 2.0 * radius > n as f64) {
        return OccupancyGrid::from_blocked(shape, std::iter::repeat_n(true, grid.cell_count()));
    }
    let r4 = 4.0 * radius * radius;
    let cap = (r4.floor() as u64 + 1).min(u64::from(u32::MAX)) as u32;
    let flags = grid.blocked_flags()?;
    let mut d = memory::collect(
        "inflation",
        flags.len(),
        flags.iter().map(|&b| if b { 0 } else { cap }),
    )?;
    drop(flags);
    let window = radius.ceil() as usize + 1;
    let kernel: Vec<u32> = (0..=window)
        .map(|k| {
            if k == 0 {
                0
            } else {
                ((2 * k - 1) * (2 * k - 1)) as u32
            }
        })
        .collect();
    let strides = [dims[1] * dims[2], dims[2], 1];
    let mut line = vec![0u32; *dims.iter().max().unwrap_or(&1)];
    for axis in 0..nd {
        let n = dims[axis];
        let others: Vec<usize> = (0..3).filter(|&k| k != axis).collect();
        for i in 0..dims[others[0]] {
            stop.check()?;
            for j in 0..dims[others[1]] {
                let base = i * strides[others[0]] + j * strides[others[1]];
                let at = |k: usize| base + k * strides[axis];
                for (k, v) in line[..n].iter_mut().enumerate() {
                    *v = d[at(k)];
                }
                for k in 0..n {
                    let mut best = cap;
                    for q in k.saturating_sub(window)..=(k + window).min(n - 1) {
                        let v = line[q].saturating_add(kernel[k.abs_diff(q)]);
                        best = best.min(v);
                    }
                    d[at(k)] = best;
                }
            }
        }
    }
    let near_border = |idx: usize| {
        (0..nd).any(|i| {
            let c = ((idx / strides[i]) % dims[i]) as f64;
            c < radius - 0.5 || c > dims[i] as f64 - 0.5 - radius
        })
    };
    OccupancyGrid::from_blocked(
        shape,
        d.iter()
            .enumerate()
            .map(|(idx, &v)| below_square(v, 2.0 * radius) || near_border(idx)),
    )
}

/// Whether the whole number `v` is below `s^2` exactly, for `s` > 0 finite: `v = 0` always is
/// (even where `s * s` underflows to 0), `v >= 1` never for `s <= 1`; else `s^2 = p + e` exactly
/// with `p = s * s` and `e` its error by a fused multiply-add, and `v - p` is exact where it
/// decides (Sterbenz: `p / 2 <= v <= 2 p`).
pub(crate) fn below_square(v: u32, s: f64) -> bool {
    if v == 0 {
        return s > 0.0;
    }
    if s <= 1.0 {
        return false;
    }
    let (v, p) = (f64::from(v), s * s);
    let e = s.mul_add(s, -p);
    if v < 0.5 * p {
        true
    } else if v > 2.0 * p {
        false
    } else {
        v - p < e
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::test_grids::grid2;
    use crate::grid::test_grids::random_grid;
    use proptest::prelude::*;

    /// Exact distance from `p` to the blocked cells and the outside, by scanning every cell.
    fn brute_point(g: &OccupancyGrid, p: [f64; 3]) -> f64 {
        let dims = g.dims();
        let mut best = border_distance(g, p);
        for x in 0..dims[0] {
            for y in 0..dims[1] {
                for z in 0..dims[2] {
                    if g.is_blocked([x as i64, y as i64, z as i64]) {
                        let c = [x as f64, y as f64, z as f64];
                        let mut q = p;
                        if g.ndim() == 2 {
                            q[2] = 0.0;
                        }
                        let s = point_box_sq(q, c.map(|v| v - 0.5), c.map(|v| v + 0.5));
                        best = best.min(s.sqrt());
                    }
                }
            }
        }
        best
    }

    /// Dense sampling of the segment: an upper bound on its distance, within `step` of it.
    fn brute_segment(g: &OccupancyGrid, a: [f64; 3], b: [f64; 3], samples: usize) -> f64 {
        (0..=samples)
            .map(|k| {
                let t = k as f64 / samples as f64;
                brute_point(g, [0, 1, 2].map(|i| a[i] + t * (b[i] - a[i])))
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn segment_box_distance_by_hand() {
        let (lo, hi) = ([1.5, 1.5, -0.5], [2.5, 2.5, 0.5]);
        assert_eq!(
            segment_box_distance([0.0, 2.0, 0.0], [4.0, 2.0, 0.0], lo, hi),
            0.0
        );
        let below = segment_box_distance([0.0, 3.0, 0.0], [4.0, 3.0, 0.0], lo, hi);
        assert!((below - 0.5).abs() < 1e-15);
        // x + y = 5.5 passes the corner (2.5, 2.5) at 0.5 / sqrt 2.
        let diag = segment_box_distance([1.5, 4.0, 0.0], [4.0, 1.5, 0.0], lo, hi);
        assert!((diag - 0.5 / 2f64.sqrt()).abs() < 1e-15);
        // A point, and a 3D segment passing over a cube's edge.
        let p = segment_box_distance([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], lo, hi);
        assert!((p - (2.0f64 * 1.5 * 1.5).sqrt()).abs() < 1e-15);
        let (clo, chi) = ([-0.5; 3], [0.5; 3]);
        let over = segment_box_distance([1.5, -3.0, 1.5], [1.5, 3.0, 1.5], clo, chi);
        assert!((over - 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn border_counts_and_caps_hold() {
        let g = grid2(6, &[]);
        assert_eq!(
            segment_clearance(&g, [1.0, 2.5, 0.0], [4.0, 2.5, 0.0], 9.0),
            1.5
        );
        assert_eq!(
            segment_clearance(&g, [-0.5, 2.0, 0.0], [4.0, 2.0, 0.0], 9.0),
            0.0
        );
        assert_eq!(
            path_clearance(&g, &[[2.5, 2.5, 0.0]], &Interrupt::never()).unwrap(),
            3.0
        );
        assert!(path_clearance(&g, &[], &Interrupt::never()).is_err());
        let g = grid2(9, &[[4, 4]]);
        // The centre cell's square is 3.5 from the border and 0 from itself.
        assert_eq!(
            path_clearance(&g, &[[4.0, 0.0, 0.0], [4.0, 8.0, 0.0]], &Interrupt::never()).unwrap(),
            0.0
        );
        assert_eq!(
            path_clearance(&g, &[[2.0, 2.0, 0.0], [2.0, 6.0, 0.0]], &Interrupt::never()).unwrap(),
            1.5
        );
    }

    #[test]
    fn inflation_by_hand() {
        let g = grid2(9, &[[4, 4]]);
        assert_eq!(
            inflate_to_squares(&g, 0.0, &Interrupt::never())
                .unwrap()
                .blocked_flags(),
            g.blocked_flags()
        );
        let i = inflate_to_squares(&g, 1.5, &Interrupt::never()).unwrap();
        // (4, 6) is exactly 1.5 from the square: free. (5, 5) is sqrt(0.5) from it: blocked.
        assert!(!i.is_blocked([4, 6, 0]) && i.is_blocked([5, 5, 0]));
        assert!(i.is_blocked([4, 5, 0]) && !i.is_blocked([6, 6, 0]));
        // Border: column 0 is 0.5 from the outside, column 1 is 1.5.
        assert!(i.is_blocked([0, 2, 0]) && !i.is_blocked([1, 2, 0]) && i.is_blocked([8, 2, 0]));
        assert!(inflate_to_squares(&g, -1.0, &Interrupt::never()).is_err());
        assert!(inflate_to_squares(&g, f64::NAN, &Interrupt::never()).is_err());
        assert_eq!(
            inflate_to_squares(&g, 5.0, &Interrupt::never())
                .unwrap()
                .blocked_count(),
            81
        );
    }

    #[test]
    fn tiny_radii_keep_blocked_cells_blocked() {
        let g = grid2(12, &[[6, 2], [6, 5], [6, 6], [6, 9]]);
        let g3 = OccupancyGrid::from_blocked(&[5, 5, 5], (0..125).map(|i| i == 62)).unwrap();
        for r in [
            5e-324, 1e-300, 1e-200, 1e-162, 1e-100, 1e-20, 1e-12, 1e-9, 1e-8, 1e-3, 0.5,
        ] {
            for grid in [&g, &g3] {
                let i = inflate_to_squares(grid, r, &Interrupt::never()).unwrap();
                // Below 0.5 the inflation is the grid: every centre is >= 0.5 from other squares.
                assert_eq!(i.blocked_flags(), grid.blocked_flags(), "radius {r}");
            }
        }
        let i = inflate_to_squares(&g, 0.5 + 1e-15, &Interrupt::never()).unwrap();
        assert!(i.is_blocked([5, 6, 0]) && i.is_blocked([0, 3, 0]) && !i.is_blocked([4, 6, 0]));
    }

    #[test]
    fn below_square_is_exact() {
        assert!(below_square(0, 5e-324) && !below_square(1, 1.0) && !below_square(1, 0.9));
        assert!(below_square(1, 1.0 + f64::EPSILON) && !below_square(4, 2.0));
        // sqrt(2) rounded up squares to just above 2, rounded down to just below it.
        let s = 2f64.sqrt();
        let (up, down) = if s * s > 2.0 {
            (s, s.next_down())
        } else {
            (s.next_up(), s)
        };
        assert!(below_square(2, up) && !below_square(2, down));
        assert!(!below_square(u32::MAX, 65535.0) && below_square(u32::MAX, 65536.0));
        // Against integer arithmetic: s = m 2^k exactly, v < s^2 iff v 2^-2k < m^2 (u128).
        let mut rounded = 0;
        for v in 1u32..20000 {
            let root = f64::from(v).sqrt();
            for s in [root.next_down(), root, root.next_up()] {
                let bits = s.to_bits();
                let m = u128::from((bits & ((1 << 52) - 1)) | (1 << 52));
                let k = ((bits >> 52) & 0x7ff) as i32 - 1075;
                let exact = (u128::from(v) << (-2 * k)) < m * m;
                assert_eq!(below_square(v, s), exact, "{v} vs {s}^2");
                rounded += usize::from(s * s == f64::from(v) && exact);
            }
        }
        // Squares that round to v although s^2 > v exactly: a rounded r4 would miss them.
        assert!(rounded > 0);
    }

    #[test]
    fn contact_never_meets_a_radius() {
        let g = grid2(12, &[[6, 6]]);
        // Along the square's edge x = 5.5, and through its corner (5.5, 5.5).
        for (a, b) in [
            ([5.5, 2.0, 0.0], [5.5, 9.0, 0.0]),
            ([3.0, 8.0, 0.0], [8.0, 3.0, 0.0]),
            ([2.0, 6.0, 0.0], [10.0, 6.0, 0.0]),
        ] {
            for r in [5e-324, 1e-300, 1e-200, 1e-20, 1e-9, 1e-3] {
                assert!(!segment_keeps(&g, a, b, r), "{a:?}-{b:?} at {r}");
                assert!(!SegmentTest::new(r, false).unwrap().passes(&g, a, b, 0.0));
            }
        }
        // 1e-13 beside the edge: clearance 1e-13 meets 1e-13 and smaller radii, not 1e-12.
        let (a, b) = ([5.5 - 1e-13, 2.0, 0.0], [5.5 - 1e-13, 9.0, 0.0]);
        let c = segment_clearance(&g, a, b, 1.0);
        assert!(c > 0.0 && segment_keeps(&g, a, b, c) && segment_keeps(&g, a, b, 1e-300));
        assert!(!segment_keeps(&g, a, b, 1e-12));
        assert!(!meets_radius(0.0, 5e-324) && meets_radius(1.0 - 1e-13, 1.0));
        assert!(!meets_radius(1.0 - 1e-11, 1.0));
    }

    fn grid_strategy(three_d: bool) -> impl Strategy<Value = OccupancyGrid> {
        let side = if three_d { 3usize..6 } else { 3usize..11 };
        (side.clone(), side.clone(), side, any::<u64>(), 0u64..5).prop_map(
            move |(nx, ny, nz, seed, density)| {
                let shape: Vec<usize> = if three_d {
                    vec![nx, ny, nz]
                } else {
                    vec![nx, ny]
                };
                random_grid(&shape, density * 100 / 16, seed)
            },
        )
    }

    fn point_in(g: &OccupancyGrid, u: [f64; 3]) -> [f64; 3] {
        let dims = g.dims();
        let mut p = [0, 1, 2].map(|i| u[i] * dims[i] as f64 - 0.5);
        if g.ndim() == 2 {
            p[2] = 0.0;
        }
        p
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Property: segment_clearance equals the brute force within the sampling step, never
        /// exceeds it, and respects the cap.
        #[test]
        fn segment_clearance_matches_dense_sampling(
            three_d in any::<bool>(),
            g in grid_strategy(false),
            g3 in grid_strategy(true),
            u in prop::array::uniform3(0.0f64..=1.0),
            v in prop::array::uniform3(0.0f64..=1.0),
            cap in 0.1f64..4.0,
        ) {
            let g = if three_d { g3 } else { g };
            let (a, b) = (point_in(&g, u), point_in(&g, v));
            let samples = 2000;
            let len = (0..3).map(|i| (b[i] - a[i]).powi(2)).sum::<f64>().sqrt();
            let brute = brute_segment(&g, a, b, samples);
            let exact = segment_clearance(&g, a, b, f64::INFINITY);
            // Sampling overestimates by at most half a step.
            prop_assert!(exact <= brute + 1e-12, "{} > {}", exact, brute);
            prop_assert!(brute - exact <= 0.5 * len / samples as f64 + 1e-12, "{} vs {}", exact, brute);
            let capped = segment_clearance(&g, a, b, cap);
            prop_assert!((capped - exact.min(cap)).abs() < 1e-12);
            let whole = path_clearance(&g, &[a, b], &Interrupt::never()).unwrap();
            prop_assert!((whole - exact).abs() < 1e-12);
            let whole_capped = capped_path_clearance(&g, &[a, b], cap, &Interrupt::never()).unwrap();
            prop_assert!((whole_capped - exact.min(cap)).abs() < 1e-12);
        }

        /// Property: a cell is free in the exact inflation iff its centre's clearance (brute
        /// force) is >= radius.
        #[test]
        fn inflation_matches_centre_clearance(
            three_d in any::<bool>(),
            g in grid_strategy(false),
            g3 in grid_strategy(true),
            radius in 0.0f64..2.5,
        ) {
            let g = if three_d { g3 } else { g };
            let i = inflate_to_squares(&g, radius, &Interrupt::never()).unwrap();
            let dims = g.dims();
            for x in 0..dims[0] {
                for y in 0..dims[1] {
                    for z in 0..dims[2] {
                        let c = [x as i64, y as i64, z as i64];
                        let clear = brute_point(&g, c.map(|v| v as f64));
                        let expect = if radius == 0.0 { g.is_blocked(c) } else { clear < radius };
                        prop_assert_eq!(i.is_blocked(c), expect, "{:?} clear {}", c, clear);
                    }
                }
            }
        }
    }
}
