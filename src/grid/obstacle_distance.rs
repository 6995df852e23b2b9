//! Exact distances from points and segments to the static obstacles of a 2D grid: the
//! clearance the potential fields (paper, method 2, U_rep's rho) and the three-stage polyline
//! optimisation read.
use super::distance::squared_distance_to_obstacles;
use super::OccupancyGrid;
use crate::error::Result;
use crate::interrupt::Interrupt;
use crate::invalid;
use crate::memory;
use nalgebra::Vector2;
use std::f64::consts::SQRT_2;

/// A point of a 2D grid in cell units (x, y).
pub type Point = Vector2<f64>;

/// Distances to the static obstacles of a 2D grid: the centre-to-centre distance transform
/// (computed once) bounds a local search for the exact nearest point of a blocked square.
///
/// Cell `c` is the closed unit square centred on `c`; the map border is not an obstacle here
/// (the grid's distance transform convention); leaving the grid is a collision for
/// `line_of_sight`, which the callers check separately.
#[derive(Debug, Clone)]
pub struct ObstacleDistance<'g> {
    grid: &'g OccupancyGrid,
    /// Distance from each cell centre to the nearest blocked cell centre, row-major [x, y].
    centre: Vec<f64>,
    ny: usize,
}

impl<'g> ObstacleDistance<'g> {
    /// One distance transform of a 2D grid.
    pub fn new(grid: &'g OccupancyGrid, stop: &Interrupt) -> Result<Self> {
        if grid.ndim() != 2 {
            return Err(invalid!(
                "grid: method 2 (polyline optimisation, potential fields) works on 2D grids, got {} dimensions",
                grid.ndim()
            ));
        }
        let squared = squared_distance_to_obstacles(grid, stop)?;
        let centre = memory::collect(
            "obstacle distances",
            squared.len(),
            squared.iter().map(|&d| f64::from(d).sqrt()),
        )?;
        Ok(Self {
            grid,
            centre,
            ny: grid.dims()[1],
        })
    }

    pub fn grid(&self) -> &'g OccupancyGrid {
        self.grid
    }

    /// The in-grid cell nearest to `p` and the distance from `p` to its centre.
    fn cell_of(&self, p: Point) -> ([i64; 2], f64) {
        let dims = self.grid.dims();
        let c = [
            (p.x.round() as i64).clamp(0, dims[0] as i64 - 1),
            (p.y.round() as i64).clamp(0, dims[1] as i64 - 1),
        ];
        let e = (p - Point::new(c[0] as f64, c[1] as f64)).norm();
        (c, e)
    }

    fn centre_distance(&self, c: [i64; 2]) -> f64 {
        self.centre[c[0] as usize * self.ny + c[1] as usize]
    }

    /// Calls `visit` on each blocked in-grid cell within Euclidean `radius` of cell `c`. Only
    /// the annulus beyond `c`'s own centre distance d is scanned (the transform says no blocked
    /// centre is closer), so the work grows with d rather than d^2.
    /// The scan is clipped to the grid, so a huge `radius` (a point far outside) costs at most
    /// one pass over the grid.
    fn blocked_within(&self, c: [i64; 2], radius: f64, mut visit: impl FnMut([i64; 2])) {
        let d = self.centre_distance(c);
        // d^2 is an integer; half a unit below it keeps the bound safe from rounding.
        let inner2 = d * d - 0.5;
        let dims = self.grid.dims();
        let (nx, ny) = (dims[0] as i64, dims[1] as i64);
        let r = radius.ceil().min((nx + ny) as f64) as i64;
        let r2 = radius * radius;
        // Farthest in-grid offset along y from c, on either side.
        let reach_y = (ny - 1 - c[1]).max(c[1]);
        let mut probe = |cell: [i64; 2]| {
            if self.grid.checked([cell[0], cell[1], 0]).is_some()
                && self.grid.is_blocked([cell[0], cell[1], 0])
            {
                visit(cell);
            }
        };
        for dx in (-r).max(-c[0])..=r.min(nx - 1 - c[0]) {
            let dx2 = (dx * dx) as f64;
            if dx2 > r2 {
                continue;
            }
            let top = ((r2 - dx2).sqrt().floor() as i64).min(reach_y);
            let bottom = if inner2 > dx2 {
                (inner2 - dx2).sqrt().ceil() as i64
            } else {
                0
            };
            for dy in bottom..=top {
                probe([c[0] + dx, c[1] + dy]);
                if dy != 0 {
                    probe([c[0] + dx, c[1] - dy]);
                }
            }
        }
    }

    /// The nearest point of any blocked cell's square to `q` and its distance, when that
    /// distance is at most `cap`; `None` otherwise (or when the grid has no blocked cell).
    pub fn nearest(&self, q: Point, cap: f64) -> Option<(f64, Point)> {
        let (c, e) = self.cell_of(q);
        let d = self.centre_distance(c);
        // For any blocked c': dist(q, square c') >= |c - c'| - e - sqrt2/2, and the blocked cell
        // nearest to c (centre distance d) is at most e + d from q.
        let half_diag = SQRT_2 / 2.0;
        if !d.is_finite() || d - e - half_diag > cap {
            return None;
        }
        let radius = (e + d).min(cap) + e + half_diag + 1e-9;
        let mut best: Option<(f64, Point)> = None;
        self.blocked_within(c, radius, |cell| {
            let p = nearest_on_square(q, cell);
            let dist = (q - p).norm();
            if best.is_none_or(|(b, _)| dist < b) {
                best = Some((dist, p));
            }
        });
        best.filter(|&(dist, _)| dist <= cap)
    }

    /// Distance from `q` to the nearest blocked square, or `cap` if that is farther.
    pub fn clearance(&self, q: Point, cap: f64) -> f64 {
        self.nearest(q, cap).map_or(cap, |(d, _)| d)
    }

    /// Exact distance from the segment `a`-`b` to the nearest blocked square (0 when it
    /// touches one), or `cap` if that is farther. The segment is cut into pieces (see
    /// `pieces`), each searched locally around its midpoint.
    pub fn segment_clearance(&self, a: Point, b: Point, cap: f64) -> f64 {
        let half_diag = SQRT_2 / 2.0;
        let mut best = cap;
        for (t0, t1) in self.pieces(a, b) {
            let (p0, p1) = (a + (b - a) * t0, a + (b - a) * t1);
            let (m, h) = ((p0 + p1) * 0.5, (p1 - p0).norm() * 0.5);
            let (c, e) = self.cell_of(m);
            let d = self.centre_distance(c);
            if !d.is_finite() || d - e - h - half_diag >= best {
                continue;
            }
            let radius = (e + d).min(best) + e + h + half_diag + 1e-9;
            self.blocked_within(c, radius, |cell| {
                best = best.min(segment_square_distance(p0, p1, cell));
            });
            if best == 0.0 {
                break;
            }
        }
        best
    }

    /// Parameter intervals of the pieces of `a`-`b` that `segment_clearance` searches: pieces
    /// of at most one cell within the grid's extent, and each part outside it (where no
    /// blocked square lies) as one piece, so that the work is bounded by the grid whatever the
    /// segment's length. A segment inside the extent is cut at t = i / ceil(length).
    fn pieces(&self, a: Point, b: Point) -> Vec<(f64, f64)> {
        let dims = self.grid.dims();
        let hi = [dims[0] as f64 - 0.5, dims[1] as f64 - 0.5];
        let d = b - a;
        let (mut t_in, mut t_out) = (0.0f64, 1.0f64);
        for k in 0..2 {
            if d[k] == 0.0 {
                if a[k] < -0.5 || a[k] > hi[k] {
                    return vec![(0.0, 1.0)];
                }
            } else {
                let (u, v) = ((-0.5 - a[k]) / d[k], (hi[k] - a[k]) / d[k]);
                t_in = t_in.max(u.min(v));
                t_out = t_out.min(u.max(v));
            }
        }
        if t_in >= t_out && d.norm() > 0.0 {
            return vec![(0.0, 1.0)];
        }
        let span = t_out - t_in;
        let inside = ((d.norm() * span).ceil() as usize).max(1);
        let at = |i: usize| t_in + span * (i as f64 / inside as f64);
        let mut out = Vec::with_capacity(inside + 2);
        if t_in > 0.0 {
            out.push((0.0, t_in));
        }
        out.extend((0..inside).map(|i| (at(i), at(i + 1))));
        if t_out < 1.0 {
            out.push((t_out, 1.0));
        }
        out
    }
}

/// The point of cell `c`'s closed square nearest to `q`.
fn nearest_on_square(q: Point, c: [i64; 2]) -> Point {
    let (x, y) = (c[0] as f64, c[1] as f64);
    Point::new(q.x.clamp(x - 0.5, x + 0.5), q.y.clamp(y - 0.5, y + 0.5))
}

/// Distance from the point `p` to the segment `a`-`b`.
fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + d * t)).norm()
}

/// Exact distance between the segment `a`-`b` and cell `c`'s closed square: 0 if they meet,
/// otherwise attained at a segment end or a square corner (both sets are convex).
fn segment_square_distance(a: Point, b: Point, c: [i64; 2]) -> f64 {
    let (cx, cy) = (c[0] as f64, c[1] as f64);
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let mut meets = true;
    for (p, dp, lo, hi) in [
        (a.x, d.x, cx - 0.5, cx + 0.5),
        (a.y, d.y, cy - 0.5, cy + 0.5),
    ] {
        if dp == 0.0 {
            if p < lo || p > hi {
                meets = false;
            }
        } else {
            let (u, v) = ((lo - p) / dp, (hi - p) / dp);
            t0 = t0.max(u.min(v));
            t1 = t1.min(u.max(v));
        }
    }
    if meets && t0 <= t1 {
        return 0.0;
    }
    let ends = (a - nearest_on_square(a, c))
        .norm()
        .min((b - nearest_on_square(b, c)).norm());
    [(-0.5, -0.5), (-0.5, 0.5), (0.5, -0.5), (0.5, 0.5)]
        .iter()
        .map(|&(ox, oy)| point_segment_distance(Point::new(cx + ox, cy + oy), a, b))
        .fold(ends, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::test_grids::grid2;

    #[test]
    fn nearest_matches_brute_force() {
        check_against_brute_force(10, &[[2, 2], [2, 3], [7, 1], [9, 9], [0, 8]], 99);
        // Sparse: long distances exercise the annulus bounds.
        check_against_brute_force(64, &[[3, 60], [50, 7], [31, 33], [63, 63]], 7);
    }

    fn check_against_brute_force(n: usize, blocked: &[[usize; 2]], seed: u64) {
        let nf = n as f64;
        let g = grid2(n, blocked);
        let s = ObstacleDistance::new(&g, &Interrupt::never()).unwrap();
        let mut seed = seed;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % 10_000) as f64 / 10_000.0
        };
        for _ in 0..500 {
            let q = Point::new(rnd() * nf - 0.5, rnd() * nf - 0.5);
            let brute = blocked
                .iter()
                .map(|b| (q - nearest_on_square(q, [b[0] as i64, b[1] as i64])).norm())
                .fold(f64::INFINITY, f64::min);
            let got = s.clearance(q, f64::INFINITY);
            assert!((got - brute).abs() < 1e-12, "{q:?}: {got} vs {brute}");
            let a = Point::new(rnd() * nf - 0.5, rnd() * nf - 0.5);
            let seg_brute = blocked
                .iter()
                .map(|b| segment_square_distance(q, a, [b[0] as i64, b[1] as i64]))
                .fold(f64::INFINITY, f64::min);
            let seg = s.segment_clearance(q, a, f64::INFINITY);
            assert!((seg - seg_brute).abs() < 1e-12, "{q:?}-{a:?}");
            assert!((s.segment_clearance(q, a, 0.3) - seg_brute.min(0.3)).abs() < 1e-12);
        }
        let empty = grid2(4, &[]);
        let s = ObstacleDistance::new(&empty, &Interrupt::never()).unwrap();
        assert_eq!(s.nearest(Point::new(1.0, 1.0), 10.0), None);
        assert_eq!(
            s.segment_clearance(Point::zeros(), Point::new(3.0, 3.0), 2.0),
            2.0
        );
    }

    #[test]
    fn far_outside_points_and_segments_cost_one_pass() {
        let g = grid2(8, &[[2, 5], [6, 1]]);
        let s = ObstacleDistance::new(&g, &Interrupt::never()).unwrap();
        let far = Point::new(1e15, -3e14);
        let brute = |q: Point| {
            [[2, 5], [6, 1]]
                .iter()
                .map(|&c| (q - nearest_on_square(q, c)).norm())
                .fold(f64::INFINITY, f64::min)
        };
        let got = s.clearance(far, f64::INFINITY);
        assert!((got - brute(far)).abs() <= 1e-9 * got, "{got}");
        // A segment crossing the grid from far away: pieces inside, one piece per outside part.
        let (a, b) = (Point::new(-1e12, 4.0), Point::new(1e12, 4.0));
        // 8 cells of grid in 2e12 of segment: 8 pieces (9 after rounding) and the two outside.
        assert!((10..=11).contains(&s.pieces(a, b).len()));
        assert_eq!(s.segment_clearance(a, b, f64::INFINITY), 0.5);
        let outside = (Point::new(-1e12, -50.0), Point::new(1e12, -40.0));
        assert_eq!(s.pieces(outside.0, outside.1), vec![(0.0, 1.0)]);
        assert!(s.segment_clearance(outside.0, outside.1, f64::INFINITY) > 39.0);
        // Inside the extent the cut is the uniform one.
        let (p, q) = (Point::new(0.2, 0.3), Point::new(6.9, 4.4));
        let n = (q - p).norm().ceil() as usize;
        let uniform: Vec<(f64, f64)> = (0..n)
            .map(|i| (i as f64 / n as f64, (i + 1) as f64 / n as f64))
            .collect();
        assert_eq!(s.pieces(p, q), uniform);
    }

    #[test]
    fn segment_square_distance_by_hand() {
        let c = [2, 2];
        assert_eq!(
            segment_square_distance(Point::new(0.0, 2.0), Point::new(4.0, 2.0), c),
            0.0
        );
        assert!(
            (segment_square_distance(Point::new(0.0, 3.0), Point::new(4.0, 3.0), c) - 0.5).abs()
                < 1e-12
        );
        // x + y = 5.5 passes the corner (2.5, 2.5) at 0.5 / sqrt 2.
        let diag = segment_square_distance(Point::new(1.5, 4.0), Point::new(4.0, 1.5), c);
        assert!((diag - 0.5 / SQRT_2).abs() < 1e-12);
    }
}
