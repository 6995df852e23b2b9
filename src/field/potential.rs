//! The artificial potential fields of method 2 and their forces F = -grad U in closed form.
//!
//! Paper: U_att = k rho^2 / 2 and U_rep = m (1/rho - 1/p0)^2 / 2 (rho <= p0), improved to
//! U_att* = k rho e^(-alpha rho) a and U_rep* = m (1/rho - 1/p0)^2 e^(-(p0 - rho)^2) (rho <= p0).
//! Two choices the paper leaves open (docs/interpretation.md, method 2):
//! - alpha (absent from Table 5): dU_att*/drho = a k e^(-alpha rho)(1 - alpha rho) changes sign at
//!   rho = 1/alpha, so the improved attraction pulls toward its target only within 1/alpha. The
//!   simulator keeps its target closer than that (`FusionConfig::look_ahead`).
//! - The width of the smoothing term: taken literally in cell units, e^(-(p0 - rho)^2) is
//!   e^(-16) ~ 1e-7 at contact for p0 = 4 and makes U_rep* grow with rho on most of (0, p0), so
//!   the "repulsion" would attract. `repulsion_width` w reads the term as
//!   e^(-((p0 - rho) / w)^2); w = 1 is the literal formula, the default w = p0 makes the exponent
//!   dimensionless and the force repulsive on all of (0, p0).
//!
//! The distance rho to the static obstacles is the exact Euclidean distance from a point to the
//! nearest blocked cell's square, found with the grid's distance transform and a local search
//! ([`ObstacleDistance`]); the polyline optimisation measures clearance with the same function.
use crate::error::Result;
use crate::grid::distance::squared_distance_to_obstacles;
use crate::grid::OccupancyGrid;
use crate::invalid;
use nalgebra::Vector2;
use std::f64::consts::SQRT_2;

/// A point in cell units (x, y).
pub type Point = Vector2<f64>;

/// Smallest distance a repulsive potential is evaluated at. The simulator never lets the UAV
/// touch an obstacle; this only keeps a degenerate call finite.
const RHO_MIN: f64 = 1e-9;

/// Which pair of potentials a field uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldKind {
    /// U_att = k rho^2 / 2, U_rep = m (1/rho - 1/p0)^2 / 2.
    Traditional,
    /// U_att* = a k rho e^(-alpha rho), U_rep* = m (1/rho - 1/p0)^2 e^(-((p0 - rho)/w)^2).
    Improved,
}

impl FieldKind {
    pub fn as_str(self) -> &'static str {
        match self {
            FieldKind::Traditional => "traditional",
            FieldKind::Improved => "improved",
        }
    }

    /// Parses "traditional" or "improved"; the error names `what`.
    pub fn parse(what: &str, name: &str) -> Result<Self> {
        match name {
            "traditional" => Ok(FieldKind::Traditional),
            "improved" => Ok(FieldKind::Improved),
            other => Err(invalid!(
                "{what}: unknown field {other:?}; accepted: improved, traditional"
            )),
        }
    }
}

/// Gains and distances of the fields (paper, Table 5: k = 30, m = 10, p0 = 4, a = 0.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldParams {
    pub kind: FieldKind,
    /// Attractive gain k.
    pub attractive_gain: f64,
    /// Repulsive gain m.
    pub repulsive_gain: f64,
    /// Obstacle influence distance p0 (cells): no repulsion beyond it.
    pub influence_distance: f64,
    /// Smoothing factor a of the improved attraction.
    pub smoothing: f64,
    /// Decay factor alpha of the improved attraction (1/cells); not given by the paper.
    pub decay: f64,
    /// Width w of the improved repulsion's smoothing term e^(-((p0 - rho)/w)^2) (cells);
    /// 1 is the paper's formula taken literally.
    pub repulsion_width: f64,
}

impl Default for FieldParams {
    fn default() -> Self {
        Self {
            kind: FieldKind::Improved,
            attractive_gain: 30.0,
            repulsive_gain: 10.0,
            influence_distance: 4.0,
            smoothing: 0.7,
            decay: 0.25,
            repulsion_width: 4.0,
        }
    }
}

/// Checks that `value` (named `what`) is a finite number > 0.
pub(crate) fn positive(what: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid!("{what}: must be a finite number > 0, got {value}"))
    }
}

impl FieldParams {
    pub fn validate(&self) -> Result<()> {
        positive("attractive_gain", self.attractive_gain)?;
        positive("repulsive_gain", self.repulsive_gain)?;
        positive("influence_distance", self.influence_distance)?;
        positive("smoothing", self.smoothing)?;
        positive("decay", self.decay)?;
        positive("repulsion_width", self.repulsion_width)
    }

    /// Distance from the target within which the attraction pulls toward it: 1/alpha for the
    /// improved attraction (its force vanishes there and reverses beyond), unbounded for the
    /// traditional one.
    pub fn attraction_reach(&self) -> f64 {
        match self.kind {
            FieldKind::Traditional => f64::INFINITY,
            FieldKind::Improved => 1.0 / self.decay,
        }
    }

    /// Attractive potential and its derivative dU/drho at distance `rho` >= 0 from the target.
    pub fn attraction(&self, rho: f64) -> (f64, f64) {
        let k = self.attractive_gain;
        match self.kind {
            FieldKind::Traditional => (0.5 * k * rho * rho, k * rho),
            FieldKind::Improved => {
                let (a, alpha) = (self.smoothing, self.decay);
                let e = (-alpha * rho).exp();
                (a * k * rho * e, a * k * e * (1.0 - alpha * rho))
            }
        }
    }

    /// Repulsive potential and its derivative dU/drho at distance `rho` from an obstacle's
    /// surface; both zero beyond the influence distance p0.
    pub fn repulsion(&self, rho: f64) -> (f64, f64) {
        let (m, p0) = (self.repulsive_gain, self.influence_distance);
        if rho > p0 {
            return (0.0, 0.0);
        }
        let rho = rho.max(RHO_MIN);
        let b = 1.0 / rho - 1.0 / p0;
        let db = -1.0 / (rho * rho);
        match self.kind {
            FieldKind::Traditional => (0.5 * m * b * b, m * b * db),
            FieldKind::Improved => {
                let w2 = self.repulsion_width * self.repulsion_width;
                let e = (-(p0 - rho) * (p0 - rho) / w2).exp();
                let de = e * 2.0 * (p0 - rho) / w2;
                (m * b * b * e, m * (2.0 * b * db * e + b * b * de))
            }
        }
    }

    /// The total field at `q`: attraction to `target`, repulsion from the nearest blocked cell
    /// (when `statics` is given) and from every moving disc `(centre, radius)` within p0.
    pub fn evaluate(
        &self,
        q: Point,
        target: Point,
        statics: Option<&ObstacleDistance<'_>>,
        moving: &[(Point, f64)],
    ) -> FieldSample {
        let rho_t = (q - target).norm();
        let (u_att, du_att) = self.attraction(rho_t);
        let attraction = radial_force(du_att, target, q);
        let mut potential = u_att;
        let mut repulsion = Point::zeros();
        if let Some((rho, nearest)) = statics.and_then(|s| s.nearest(q, self.influence_distance)) {
            let (u, du) = self.repulsion(rho);
            potential += u;
            repulsion += radial_force(du, nearest, q);
        }
        for &(centre, radius) in moving {
            let rho = (q - centre).norm() - radius;
            if rho <= self.influence_distance {
                let (u, du) = self.repulsion(rho);
                potential += u;
                repulsion += radial_force(du, centre, q);
            }
        }
        FieldSample {
            potential,
            force: attraction + repulsion,
            attraction,
            repulsion,
        }
    }
}

/// The force -dU/drho grad rho for a distance rho that grows along q - `from` (a target, a
/// nearest obstacle point, a disc's centre); zero where the direction is undefined.
fn radial_force(du_drho: f64, from: Point, q: Point) -> Point {
    let d = q - from;
    let n = d.norm();
    if n > 0.0 {
        d * (-du_drho / n)
    } else {
        Point::zeros()
    }
}

/// The field at one point: total potential, total force and its two parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldSample {
    pub potential: f64,
    pub force: Point,
    pub attraction: Point,
    pub repulsion: Point,
}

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
    pub fn new(grid: &'g OccupancyGrid) -> Result<Self> {
        if grid.ndim() != 2 {
            return Err(invalid!(
                "grid: method 2 (polyline optimisation, potential fields) works on 2D grids, got {} dimensions",
                grid.ndim()
            ));
        }
        let centre = squared_distance_to_obstacles(grid)
            .into_iter()
            .map(|d| f64::from(d).sqrt())
            .collect();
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
    fn blocked_within(&self, c: [i64; 2], radius: f64, mut visit: impl FnMut([i64; 2])) {
        let d = self.centre_distance(c);
        // d^2 is an integer; half a unit below it keeps the bound safe from rounding.
        let inner2 = d * d - 0.5;
        let r = radius.ceil() as i64;
        let r2 = radius * radius;
        let mut probe = |cell: [i64; 2]| {
            if self.grid.checked([cell[0], cell[1], 0]).is_some()
                && self.grid.is_blocked([cell[0], cell[1], 0])
            {
                visit(cell);
            }
        };
        for dx in -r..=r {
            let dx2 = (dx * dx) as f64;
            if dx2 > r2 {
                continue;
            }
            let top = (r2 - dx2).sqrt().floor() as i64;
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
    /// touches one), or `cap` if that is farther. The segment is cut into pieces of at most
    /// one cell, each searched locally around its midpoint.
    pub fn segment_clearance(&self, a: Point, b: Point, cap: f64) -> f64 {
        let length = (b - a).norm();
        let pieces = (length.ceil() as usize).max(1);
        let half_diag = SQRT_2 / 2.0;
        let mut best = cap;
        for i in 0..pieces {
            let p0 = a + (b - a) * (i as f64 / pieces as f64);
            let p1 = a + (b - a) * ((i + 1) as f64 / pieces as f64);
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

    fn grid(n: usize, blocked: &[[usize; 2]]) -> OccupancyGrid {
        let mut flags = vec![false; n * n];
        for b in blocked {
            flags[b[0] * n + b[1]] = true;
        }
        OccupancyGrid::from_blocked(&[n, n], flags).unwrap()
    }

    fn params(kind: FieldKind, width: f64) -> FieldParams {
        FieldParams {
            kind,
            repulsion_width: width,
            ..FieldParams::default()
        }
    }

    /// Central finite difference of the potential against the analytic force.
    fn check_gradient(p: &FieldParams, q: Point, target: Point, s: Option<&ObstacleDistance>) {
        let moving = [(Point::new(6.3, 4.1), 0.6)];
        let f = p.evaluate(q, target, s, &moving).force;
        let h = 1e-6;
        for axis in 0..2 {
            let mut dq = Point::zeros();
            dq[axis] = h;
            let up = p.evaluate(q + dq, target, s, &moving).potential;
            let down = p.evaluate(q - dq, target, s, &moving).potential;
            let numeric = -(up - down) / (2.0 * h);
            let scale = f[axis].abs().max(1.0);
            assert!(
                (numeric - f[axis]).abs() < 1e-5 * scale,
                "{p:?} at {q:?}: axis {axis} analytic {} numeric {numeric}",
                f[axis]
            );
        }
    }

    #[test]
    fn forces_are_negative_gradients() {
        let g = grid(12, &[[3, 3], [3, 4], [8, 8]]);
        let s = ObstacleDistance::new(&g).unwrap();
        let target = Point::new(7.0, 2.0);
        for kind in [FieldKind::Traditional, FieldKind::Improved] {
            for width in [1.0, 4.0] {
                let p = params(kind, width);
                for q in [
                    Point::new(5.2, 3.7),
                    Point::new(4.4, 5.9),
                    Point::new(6.0, 6.9),
                    Point::new(8.1, 3.3),
                ] {
                    check_gradient(&p, q, target, Some(&s));
                }
            }
        }
    }

    #[test]
    fn improved_attraction_pulls_within_its_reach_only() {
        let p = FieldParams::default();
        let reach = p.attraction_reach();
        for i in 1..100 {
            let rho = reach * i as f64 / 100.0;
            assert!(p.attraction(rho).1 > 0.0, "rho {rho}");
        }
        assert!(p.attraction(reach * 1.5).1 < 0.0);
    }

    #[test]
    fn literal_improved_repulsion_attracts_in_mid_range() {
        // The documented defect of the literal formula (w = 1, p0 = 4): dU/drho > 0 at rho = 1.
        assert!(params(FieldKind::Improved, 1.0).repulsion(1.0).1 > 0.0);
        for i in 1..400 {
            let rho = 4.0 * i as f64 / 400.0;
            assert!(
                params(FieldKind::Improved, 4.0).repulsion(rho).1 < 0.0,
                "rho {rho}"
            );
            assert!(params(FieldKind::Traditional, 1.0).repulsion(rho).1 < 0.0);
        }
        assert_eq!(FieldParams::default().repulsion(4.5), (0.0, 0.0));
    }

    #[test]
    fn nearest_matches_brute_force() {
        check_against_brute_force(10, &[[2, 2], [2, 3], [7, 1], [9, 9], [0, 8]], 99);
        // Sparse: long distances exercise the annulus bounds.
        check_against_brute_force(64, &[[3, 60], [50, 7], [31, 33], [63, 63]], 7);
    }

    fn check_against_brute_force(n: usize, blocked: &[[usize; 2]], seed: u64) {
        let nf = n as f64;
        let g = grid(n, blocked);
        let s = ObstacleDistance::new(&g).unwrap();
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
        let empty = grid(4, &[]);
        let s = ObstacleDistance::new(&empty).unwrap();
        assert_eq!(s.nearest(Point::new(1.0, 1.0), 10.0), None);
        assert_eq!(
            s.segment_clearance(Point::zeros(), Point::new(3.0, 3.0), 2.0),
            2.0
        );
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
        assert!(FieldParams {
            decay: 0.0,
            ..FieldParams::default()
        }
        .validate()
        .is_err());
    }
}
