//! Minimum-snap (or minimum-jerk) piecewise polynomials through waypoints, at rest at both ends
//! (Mellinger & Kumar, ICRA 2011; Richter, Bry & Roy, ISRR 2013), solved in time linear in the
//! pieces from the optimality conditions of MINCO (Wang et al., T-RO 2022), and certified in
//! Bernstein form: a piece's Bezier control points inside its corridor box prove containment,
//! its derivative control points within the limits prove feasibility (docs/interpretation.md,
//! "Minimum snap in corridors").
//!
//! For the integral of the squared `s`-th derivative (s = 4 snap, 3 jerk) with fixed waypoints
//! the optimum is of degree 2s - 1 on every piece and `C^(2s-2)` at the interior waypoints, with
//! the derivatives 1..s-1 zero at both ends: 2s linear conditions a piece, a banded system of
//! bandwidth 2s on each side, factored once for the three axes.
use super::corridor::{cover_segment, segment_box, FreeBox, MIN_SPLIT};
use super::speed_profile::{LimitKind, Limits, Violation};
use crate::error::Result;
use crate::grid::clearance::RELATIVE_ROUNDING;
use crate::grid::OccupancyGrid;
use crate::interrupt::Interrupt;
use crate::invalid;
use crate::memory;

/// The derivative whose squared integral is minimised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    Jerk,
    Snap,
}

impl Order {
    /// `"jerk"` or `"snap"`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "jerk" => Ok(Order::Jerk),
            "snap" => Ok(Order::Snap),
            _ => Err(invalid!("order: expected 'snap' or 'jerk', got {name:?}")),
        }
    }

    /// The derivative minimised: 3 (jerk) or 4 (snap).
    pub fn derivative(self) -> usize {
        match self {
            Order::Jerk => 3,
            Order::Snap => 4,
        }
    }

    /// Coefficients of a piece (degree + 1 = 2s).
    pub fn coefficients(self) -> usize {
        2 * self.derivative()
    }
}

/// Rounds of splitting and stretching before the remaining failures are reported.
pub const MAX_ROUNDS: usize = 24;

/// Halvings of a piece's Bezier curve (de Casteljau) tried before its certificate fails.
pub const MAX_SUBDIVISION: usize = 6;

/// The length (cells) down to which a segment is halved in search of boxes; a shorter piece
/// that none holds is flown without one and reported (`FailureKind::NoBox`).
pub const NO_BOX_PIECE: f64 = 0.25;

/// Samples a piece is checked at for `violations` (besides its end).
pub const CHECK_SAMPLES: usize = 32;

/// Why a piece is not certified.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FailureKind {
    /// No free box holds the path's segment at the radius (the corridor cannot be built).
    NoBox,
    /// Its control points leave its box even after splitting.
    Outside,
    /// A limit its derivative control points cannot prove.
    Limit(LimitKind),
}

impl FailureKind {
    pub fn name(self) -> &'static str {
        match self {
            FailureKind::NoBox => "no_box",
            FailureKind::Outside => "outside",
            FailureKind::Limit(k) => k.name(),
        }
    }
}

/// A piece whose certificate fails: at `time` (s from the start) the proven bound is `value`
/// against `bound` (for `Outside`, the distance in cells by which a control point leaves the
/// region; for `NoBox`, 0 against the radius).
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    pub piece: usize,
    pub kind: FailureKind,
    pub time: f64,
    pub value: f64,
    pub bound: f64,
}

/// The corridor a trajectory must keep to: the grid and the radius (cells).
pub struct Keep<'g> {
    pub grid: &'g OccupancyGrid,
    pub radius: f64,
}

/// A piecewise polynomial in metres: piece `i` is `sum_k coefficients[i * c + k] tau^k` for
/// `tau = (t - t_i) / durations[i]` in [0, 1], c = `order.coefficients()`.
#[derive(Debug, Clone)]
pub struct PolyTrajectory {
    pub order: Order,
    pub durations: Vec<f64>,
    pub coefficients: Vec<[f64; 3]>,
    /// The pieces' end points (cells), including the split points added.
    pub waypoints: Vec<[f64; 3]>,
    /// The path's segment each piece lies on.
    pub segment: Vec<usize>,
    /// Each piece's corridor region (cells, lower and upper corners), if it has one.
    pub regions: Vec<Option<([f64; 3], [f64; 3])>>,
    pub certified: Vec<bool>,
    pub failures: Vec<Failure>,
    /// The limits broken at the check samples (`index` = the piece).
    pub violations: Vec<Violation>,
    pub length: f64,
}

/// A band matrix with `kl` sub- and `ku` superdiagonals, LU-factored in place without pivoting
/// (MINCO's banded system: the row order of `solve` keeps the pivots on the diagonal).
struct Banded {
    n: usize,
    kl: usize,
    ku: usize,
    data: Vec<f64>,
}

impl Banded {
    fn new(n: usize, kl: usize, ku: usize) -> Result<Self> {
        let data = memory::filled("min_snap system", n * (kl + ku + 1), 0.0)?;
        Ok(Self { n, kl, ku, data })
    }

    #[inline]
    fn slot(&self, r: usize, c: usize) -> usize {
        r * (self.kl + self.ku + 1) + c + self.kl - r
    }

    #[inline]
    fn get(&self, r: usize, c: usize) -> f64 {
        self.data[self.slot(r, c)]
    }

    #[inline]
    fn set(&mut self, r: usize, c: usize, v: f64) {
        let s = self.slot(r, c);
        self.data[s] = v;
    }

    fn factor(&mut self) -> Result<()> {
        for k in 0..self.n {
            let p = self.get(k, k);
            if !(p.is_finite() && p != 0.0) {
                return Err(invalid!(
                    "durations: the minimum-snap system is singular at unknown {k} (durations too far apart?)"
                ));
            }
            let row_end = (k + self.kl).min(self.n - 1);
            let col_end = (k + self.ku).min(self.n - 1);
            for i in k + 1..=row_end {
                let f = self.get(i, k) / p;
                if f == 0.0 {
                    continue;
                }
                self.set(i, k, f);
                for j in k + 1..=col_end {
                    let s = self.slot(i, j);
                    self.data[s] -= f * self.get(k, j);
                }
            }
        }
        Ok(())
    }

    fn solve(&self, b: &mut [[f64; 3]]) {
        for i in 0..self.n {
            for k in i.saturating_sub(self.kl)..i {
                let f = self.get(i, k);
                let y = b[k];
                for (x, y) in b[i].iter_mut().zip(y) {
                    *x -= f * y;
                }
            }
        }
        for i in (0..self.n).rev() {
            for j in i + 1..=(i + self.ku).min(self.n - 1) {
                let f = self.get(i, j);
                let y = b[j];
                for (x, y) in b[i].iter_mut().zip(y) {
                    *x -= f * y;
                }
            }
            let d = self.get(i, i);
            for x in b[i].iter_mut() {
                *x /= d;
            }
        }
    }
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// The normalised-time coefficients (`durations.len()` pieces of `order.coefficients()`) of the
/// minimum-`order` trajectory through `q` (metres) with the given `durations`, at rest at both
/// ends.
///
/// ```
/// use _core::flight::min_snap::{solve, Order};
/// let c = solve(&[[0.0; 3], [1.0, 0.0, 0.0]], &[1.0], Order::Jerk).unwrap();
/// // The rest-to-rest quintic 10 t^3 - 15 t^4 + 6 t^5.
/// let x: Vec<f64> = c.iter().map(|p| p[0]).collect();
/// assert!(x.iter().zip([0.0, 0.0, 0.0, 10.0, -15.0, 6.0]).all(|(a, b)| (a - b).abs() < 1e-12));
/// ```
pub fn solve(q: &[[f64; 3]], durations: &[f64], order: Order) -> Result<Vec<[f64; 3]>> {
    let m = durations.len();
    if m == 0 || q.len() != m + 1 {
        return Err(invalid!(
            "durations: expected one per piece ({} for {} waypoints), got {m}",
            q.len().saturating_sub(1),
            q.len()
        ));
    }
    let s = order.derivative();
    let c = 2 * s;
    let n = c * m;
    let mut a = Banded::new(n, c, c)?;
    let mut rhs = memory::filled("min_snap right-hand side", n, [0.0; 3])?;
    // Start at rest: a_{0,j} = 0 for j = 1..s-1, a_{0,0} = q_0.
    for j in 0..s {
        a.set(j, j, 1.0);
    }
    rhs[0] = q[0];
    // Continuity of derivative j between pieces i-1 and i, scaled by T_i^j / j!:
    // rho^j sum_k C(k, j) a_{i-1,k} - a_{i,j} = 0, rho = T_i / T_{i-1}.
    let continuity = |a: &mut Banded, row: usize, i: usize, j: usize, rho: f64| {
        let w = rho.powi(j as i32);
        for k in j..c {
            a.set(row, c * (i - 1) + k, w * binomial(k, j));
        }
        a.set(row, c * i + j, -1.0);
    };
    for i in 1..m {
        let rho = durations[i] / durations[i - 1];
        let base = c * i - s;
        for j in s..=2 * s - 2 {
            continuity(&mut a, base + j - s, i, j, rho);
        }
        for k in 0..c {
            a.set(base + s - 1, c * (i - 1) + k, 1.0);
        }
        rhs[base + s - 1] = q[i];
        for j in 0..s {
            continuity(&mut a, base + s + j, i, j, rho);
        }
    }
    // End at rest at q_m: sum_k C(k, j) a_{m-1,k} = q_m (j = 0) or 0.
    let base = c * (m - 1) + s;
    for j in 0..s {
        for k in j..c {
            a.set(base + j, c * (m - 1) + k, binomial(k, j));
        }
    }
    rhs[base] = q[m];
    a.factor()?;
    a.solve(&mut rhs);
    Ok(rhs)
}

/// Bezier control points of a piece from its normalised-time coefficients.
fn bezier(coef: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let n = coef.len() - 1;
    (0..=n)
        .map(|j| {
            let mut p = [0.0; 3];
            for (k, ck) in coef.iter().enumerate().take(j + 1) {
                let w = binomial(j, k) / binomial(n, k);
                for d in 0..3 {
                    p[d] += w * ck[d];
                }
            }
            p
        })
        .collect()
}

/// The two halves (de Casteljau at 1/2) of a Bezier curve.
fn halves(p: &[[f64; 3]]) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let n = p.len();
    let mut work = p.to_vec();
    let mut left = Vec::with_capacity(n);
    let mut right = Vec::with_capacity(n);
    left.push(work[0]);
    right.push(work[n - 1]);
    for level in 1..n {
        for j in 0..n - level {
            work[j] = [0, 1, 2].map(|d| 0.5 * (work[j][d] + work[j + 1][d]));
        }
        left.push(work[0]);
        right.push(work[n - 1 - level]);
    }
    right.reverse();
    (left, right)
}

/// Differences of a Bezier curve's control points scaled to a derivative in time over `dt`.
fn derivative(p: &[[f64; 3]], dt: f64) -> Vec<[f64; 3]> {
    let n = (p.len() - 1) as f64;
    p.windows(2)
        .map(|w| [0, 1, 2].map(|d| n * (w[1][d] - w[0][d]) / dt))
        .collect()
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The bounds a piece's certificate proves and what must hold.
struct Certifier<'a> {
    limits: &'a Limits,
    scale: [f64; 3],
    ndim: usize,
    radius: f64,
}

/// The worst of a piece's failing leaves: kind, local time (s), proven value, bound, and the
/// time stretch that would fix a limit (1 for containment).
type Worst = Option<(FailureKind, f64, f64, f64, f64)>;

impl Certifier<'_> {
    /// The limits the control points `p` (metres) of a curve of duration `dt` break:
    /// (kind, proven bound, limit, stretch that meets it).
    fn limit_breaks(&self, p: &[[f64; 3]], dt: f64) -> Option<(LimitKind, f64, f64, f64)> {
        let l = self.limits;
        let v = derivative(p, dt);
        let a = derivative(&v, dt);
        let speed = v.iter().map(|&x| norm(x)).fold(0.0, f64::max);
        let accel = a.iter().map(|&x| norm(x)).fold(0.0, f64::max);
        let amax = l.max_accel.min(l.max_lateral_accel.unwrap_or(l.max_accel));
        let kind = if l.max_accel <= l.max_lateral_accel.unwrap_or(l.max_accel) {
            LimitKind::Accel
        } else {
            LimitKind::LateralAccel
        };
        let mut worst: Option<(LimitKind, f64, f64, f64)> = None;
        let mut note = |k: LimitKind, value: f64, bound: f64, stretch: f64| {
            if value > bound && worst.is_none_or(|w| stretch > w.3) {
                worst = Some((k, value, bound, stretch));
            }
        };
        note(LimitKind::Speed, speed, l.max_speed, speed / l.max_speed);
        note(kind, accel, amax, (accel / amax).sqrt());
        if self.ndim == 3 {
            let up = v.iter().map(|x| x[2]).fold(0.0, f64::max);
            let down = v.iter().map(|x| -x[2]).fold(0.0, f64::max);
            note(
                LimitKind::ClimbRate,
                up,
                l.max_climb_rate,
                up / l.max_climb_rate,
            );
            note(
                LimitKind::DescentRate,
                down,
                l.max_descent_rate,
                down / l.max_descent_rate,
            );
        }
        worst
    }

    /// How far (cells) the farthest control point lies outside `region`, 0 if all are in it.
    ///
    /// For `radius > 0` a control point within `radius * RELATIVE_ROUNDING / sqrt(3)` of the
    /// region counts as in it: its clearance is then at least `radius (1 - RELATIVE_ROUNDING)`,
    /// what `clearance::meets_radius` accepts (control points on a face, where a waypoint keeps
    /// exactly the radius, round either way).
    fn outside(&self, p: &[[f64; 3]], region: &FreeBox) -> f64 {
        let (lo, hi) = region.region(self.radius, self.ndim);
        let slack = self.radius * RELATIVE_ROUNDING / 3f64.sqrt();
        let mut worst = 0.0f64;
        for q in p {
            let cell = [0, 1, 2].map(|d| q[d] / self.scale[d]);
            if !region.holds(cell, self.radius, self.ndim) {
                let gap = (0..self.ndim)
                    .map(|d| (lo[d] - cell[d]).max(cell[d] - hi[d]))
                    .fold(0.0, f64::max);
                if gap > slack || self.radius == 0.0 {
                    worst = worst.max(gap.max(f64::MIN_POSITIVE));
                }
            }
        }
        worst
    }

    /// The certificate of the curve `p` (metres) of duration `dt` starting at local time `t0`:
    /// None if it holds, else its worst failing leaf after `MAX_SUBDIVISION` halvings.
    fn certify(
        &self,
        p: &[[f64; 3]],
        region: Option<&FreeBox>,
        t0: f64,
        dt: f64,
        depth: usize,
    ) -> Worst {
        let out = region.map_or(0.0, |r| self.outside(p, r));
        let brk = self.limit_breaks(p, dt);
        if out == 0.0 && brk.is_none() {
            return None;
        }
        if depth == MAX_SUBDIVISION {
            return Some(match brk {
                Some((k, v, b, s)) if out == 0.0 => (FailureKind::Limit(k), t0 + 0.5 * dt, v, b, s),
                _ => (FailureKind::Outside, t0 + 0.5 * dt, out, 0.0, 1.0),
            });
        }
        let (left, right) = halves(p);
        let h = 0.5 * dt;
        let a = self.certify(&left, region, t0, h, depth + 1);
        let b = self.certify(&right, region, t0 + h, h, depth + 1);
        match (a, b) {
            (Some(x), Some(y)) => {
                let rank = |w: &(FailureKind, f64, f64, f64, f64)| {
                    (matches!(w.0, FailureKind::Outside), w.4)
                };
                Some(if rank(&y) > rank(&x) { y } else { x })
            }
            (x, y) => x.or(y),
        }
    }
}

/// One piece being refined: its end points (cells), box, path segment and duration.
#[derive(Clone)]
struct Piece {
    a: [f64; 3],
    b: [f64; 3],
    region: Option<FreeBox>,
    segment: usize,
    duration: f64,
}

fn metres(p: [f64; 3], scale: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|d| p[d] * scale[d])
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm([0, 1, 2].map(|d| b[d] - a[d]))
}

/// Durations from a speed profile along the polyline (metres): each piece flown at the
/// lowest of its speed cap (`max_speed`, and the climb or descent rate over its slope) and what
/// accelerating from the start and braking to the end at half `max_accel` allow, integrated
/// over eight steps a piece. A first guess: the certificate loop stretches what it must.
fn allocate(q: &[[f64; 3]], limits: &Limits) -> Vec<f64> {
    let lengths: Vec<f64> = q.windows(2).map(|w| distance(w[0], w[1])).collect();
    let total: f64 = lengths.iter().sum();
    let accel = 0.5
        * limits
            .max_accel
            .min(limits.max_lateral_accel.unwrap_or(limits.max_accel));
    let mut s0 = 0.0;
    q.windows(2)
        .zip(&lengths)
        .map(|(w, &len)| {
            let dz = w[1][2] - w[0][2];
            let mut cap = limits.max_speed;
            if dz > 0.0 {
                cap = cap.min(limits.max_climb_rate * len / dz);
            } else if dz < 0.0 {
                cap = cap.min(limits.max_descent_rate * len / -dz);
            }
            let step = len / 8.0;
            let t: f64 = (0..8)
                .map(|k| {
                    let s = s0 + (k as f64 + 0.5) * step;
                    let v = cap
                        .min((accel * s).sqrt())
                        .min((accel * (total - s)).sqrt());
                    step / v
                })
                .sum();
            s0 += len;
            t.max(f64::MIN_POSITIVE)
        })
        .collect()
}

/// Position (derivative 0) or a derivative in time of a piece with normalised coefficients
/// `coef` and duration `dt` at `tau` in [0, 1].
pub fn evaluate_piece(coef: &[[f64; 3]], dt: f64, tau: f64, derivative: usize) -> [f64; 3] {
    let mut out = [0.0; 3];
    for k in (derivative..coef.len()).rev() {
        let w = (k - derivative + 1..=k).fold(1.0, |acc, f| acc * f as f64);
        for d in 0..3 {
            out[d] = out[d] * tau + w * coef[k][d];
        }
    }
    let scale = dt.powi(-(derivative as i32));
    out.map(|v| v * scale)
}

/// The limits broken at `CHECK_SAMPLES + 1` samples of every piece: speed, tangential and
/// lateral acceleration, climb and descent rates, `min_speed`, and the turn radius; the worst
/// sample of each piece and limit, `index` = the piece.
fn sampled_violations(
    coefficients: &[[f64; 3]],
    durations: &[f64],
    c: usize,
    ndim: usize,
    l: &Limits,
) -> Vec<Violation> {
    let mut out: Vec<Violation> = Vec::new();
    let over = |value: f64, bound: f64| value > bound * (1.0 + 1e-9);
    for (i, &dt) in durations.iter().enumerate() {
        let coef = &coefficients[i * c..(i + 1) * c];
        let mut worst: Vec<(LimitKind, f64, f64)> = Vec::new();
        let mut note = |kind: LimitKind, value: f64, bound: f64, broken: bool| {
            if broken {
                match worst.iter_mut().find(|w| w.0 == kind) {
                    Some(w) if (kind == LimitKind::MinSpeed || kind == LimitKind::TurnRadius) => {
                        w.1 = w.1.min(value)
                    }
                    Some(w) => w.1 = w.1.max(value),
                    None => worst.push((kind, value, bound)),
                }
            }
        };
        for k in 0..=CHECK_SAMPLES {
            let tau = k as f64 / CHECK_SAMPLES as f64;
            let v = evaluate_piece(coef, dt, tau, 1);
            let a = evaluate_piece(coef, dt, tau, 2);
            let speed = norm(v);
            let (tangential, lateral) = if speed > 0.0 {
                let along = (0..3).map(|d| a[d] * v[d]).sum::<f64>() / speed;
                let perp = [0, 1, 2].map(|d| a[d] - along * v[d] / speed);
                (along.abs(), norm(perp))
            } else {
                (norm(a), 0.0)
            };
            note(
                LimitKind::Speed,
                speed,
                l.max_speed,
                over(speed, l.max_speed),
            );
            note(
                LimitKind::Accel,
                tangential,
                l.max_accel,
                over(tangential, l.max_accel),
            );
            let lat = l.max_lateral_accel.unwrap_or(l.max_accel);
            note(LimitKind::LateralAccel, lateral, lat, over(lateral, lat));
            if ndim == 3 {
                note(
                    LimitKind::ClimbRate,
                    v[2],
                    l.max_climb_rate,
                    over(v[2], l.max_climb_rate),
                );
                note(
                    LimitKind::DescentRate,
                    -v[2],
                    l.max_descent_rate,
                    over(-v[2], l.max_descent_rate),
                );
            }
            if l.min_speed > 0.0 {
                note(
                    LimitKind::MinSpeed,
                    speed,
                    l.min_speed,
                    speed * (1.0 + 1e-9) < l.min_speed,
                );
            }
            if let Some(r) = l.min_turn_radius {
                let radius = if lateral > 0.0 {
                    speed * speed / lateral
                } else {
                    f64::INFINITY
                };
                note(LimitKind::TurnRadius, radius, r, radius * (1.0 + 1e-9) < r);
            }
        }
        out.extend(worst.into_iter().map(|(kind, value, bound)| Violation {
            index: i,
            kind,
            value,
            bound,
        }));
    }
    out
}

/// Arc length (metres): 5-point Gauss-Legendre on eight steps of every piece.
fn arc_length(coefficients: &[[f64; 3]], durations: &[f64], c: usize) -> f64 {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683,
        0.538_469_310_105_683,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
        0.236_926_885_056_189,
    ];
    let mut total = 0.0;
    for (i, &dt) in durations.iter().enumerate() {
        let coef = &coefficients[i * c..(i + 1) * c];
        for step in 0..8 {
            for (x, w) in X.iter().zip(W) {
                let tau = (step as f64 + 0.5 + 0.5 * x) / 8.0;
                total += w * 0.5 / 8.0 * dt * norm(evaluate_piece(coef, dt, tau, 1));
            }
        }
    }
    total
}

/// The minimum-`order` trajectory through `path` (cells; `ndim` 2 or 3, z = 0 in 2D) in metres
/// (`scale` metres per cell on each axis), at rest at both ends. `durations` (s, one a segment)
/// fix the timing; without them the durations are allocated (`allocate`) and stretched until
/// every piece's limits are certified. With `keep`, every piece must stay in a corridor box
/// (`corridor::cover_segment`); a piece whose control points leave its box is split at its
/// segment's midpoint (a split piece shares its duration out by length). After `MAX_ROUNDS` the
/// pieces still failing are reported in `failures` (never silently); the last stretch is
/// uniform, which keeps the shape, so only containment and the vehicle's fixed-wing limits
/// (`min_speed`, `min_turn_radius`: a trajectory at rest cannot meet them) can remain.
#[allow(clippy::too_many_arguments)]
pub fn min_snap(
    path: &[[f64; 3]],
    ndim: usize,
    scale: [f64; 3],
    limits: &Limits,
    order: Order,
    durations: Option<&[f64]>,
    keep: Option<&Keep<'_>>,
    stop: &Interrupt,
) -> Result<PolyTrajectory> {
    limits.validate()?;
    if path.iter().flatten().any(|v| !v.is_finite()) {
        return Err(invalid!("path: coordinates must be finite"));
    }
    if let Some(k) = keep {
        if !(k.radius.is_finite() && k.radius >= 0.0) {
            return Err(invalid!(
                "radius: must be a finite number >= 0 (cells), got {}",
                k.radius
            ));
        }
        if k.grid.ndim() != ndim {
            return Err(invalid!(
                "path: has {ndim} coordinates per point but the grid is {}D",
                k.grid.ndim()
            ));
        }
    }
    // Without given durations, repeated points are one waypoint.
    let mut points: Vec<[f64; 3]> = Vec::new();
    for &p in path {
        if durations.is_some() || points.last() != Some(&p) {
            memory::push("min_snap waypoints", &mut points, p)?;
        }
    }
    if points.len() < 2 {
        return Err(invalid!(
            "path: a trajectory needs at least two distinct points, got {}",
            points.len()
        ));
    }
    let given = match durations {
        Some(d) => {
            if d.len() != points.len() - 1 {
                return Err(invalid!(
                    "durations: expected one per segment ({}), got {}",
                    points.len() - 1,
                    d.len()
                ));
            }
            if let Some(bad) = d.iter().find(|t| !(t.is_finite() && **t > 0.0)) {
                return Err(invalid!(
                    "durations: must be finite numbers > 0 (seconds), got {bad}"
                ));
            }
            d.to_vec()
        }
        None => allocate(
            &points.iter().map(|&p| metres(p, scale)).collect::<Vec<_>>(),
            limits,
        ),
    };
    // The pieces: each segment, split until a box holds every piece (with a corridor).
    let mut pieces: Vec<Piece> = Vec::new();
    for (k, w) in points.windows(2).enumerate() {
        let whole = Piece {
            a: w[0],
            b: w[1],
            region: None,
            segment: k,
            duration: given[k],
        };
        let Some(keep) = keep else {
            memory::push("min_snap pieces", &mut pieces, whole)?;
            continue;
        };
        let cover = cover_segment(keep.grid, w[0], w[1], keep.radius, NO_BOX_PIECE, stop)?;
        let len = distance(w[0], w[1]);
        for (j, &(start, region)) in cover.iter().enumerate() {
            let end = cover.get(j + 1).map_or(w[1], |n| n.0);
            let share = if len > 0.0 {
                distance(start, end) / len
            } else {
                1.0
            };
            let piece = Piece {
                a: start,
                b: end,
                region,
                duration: given[k] * share,
                ..whole
            };
            memory::push("min_snap pieces", &mut pieces, piece)?;
        }
    }
    let certifier = Certifier {
        limits,
        scale,
        ndim,
        radius: keep.map_or(0.0, |k| k.radius),
    };
    let c = order.coefficients();
    let fixed = durations.is_some();
    let split_cap = 16 * points.len() + 64;
    let mut round = 0;
    let (coefficients, worst) = loop {
        stop.check()?;
        let q: Vec<[f64; 3]> = pieces
            .iter()
            .map(|p| metres(p.a, scale))
            .chain(std::iter::once(metres(pieces[pieces.len() - 1].b, scale)))
            .collect();
        let t: Vec<f64> = pieces.iter().map(|p| p.duration).collect();
        let coefficients = solve(&q, &t, order)?;
        let worst: Vec<Worst> = pieces
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let ctrl = bezier(&coefficients[i * c..(i + 1) * c]);
                certifier.certify(&ctrl, p.region.as_ref(), 0.0, p.duration, 0)
            })
            .collect();
        if round == MAX_ROUNDS {
            break (coefficients, worst);
        }
        // A piece whose limits fail is stretched, and its neighbours with it (the square root
        // of its factor one piece away, the fourth root two away), so that neighbouring
        // durations stay alike: uneven durations make the polynomial swing.
        let factor: Vec<f64> = worst
            .iter()
            .map(|w| match w {
                Some((FailureKind::Limit(_), .., s)) if !fixed => (s * 1.05).min(1.5),
                _ => 1.0,
            })
            .collect();
        let smoothed: Vec<f64> = (0..pieces.len())
            .map(|i| {
                let lo = i.saturating_sub(2);
                let hi = (i + 2).min(pieces.len() - 1);
                (lo..=hi)
                    .map(|j| factor[j].powf(0.5f64.powi(i.abs_diff(j) as i32)))
                    .fold(1.0, f64::max)
            })
            .collect();
        let mut next: Vec<Piece> = Vec::with_capacity(pieces.len());
        let mut changed = false;
        for ((p, w), &g) in pieces.iter().zip(&worst).zip(&smoothed) {
            match w {
                Some((FailureKind::Outside, ..))
                    if pieces.len() < split_cap && distance(p.a, p.b) > MIN_SPLIT =>
                {
                    let keep = keep.expect("only pieces with a box can leave it");
                    let mid = [0, 1, 2].map(|d| 0.5 * (p.a[d] + p.b[d]));
                    for (a, b) in [(p.a, mid), (mid, p.b)] {
                        let region = segment_box(keep.grid, a, b, keep.radius).or(p.region);
                        next.push(Piece {
                            a,
                            b,
                            region,
                            duration: 0.5 * p.duration,
                            ..*p
                        });
                    }
                    changed = true;
                }
                _ if g > 1.0 => {
                    next.push(Piece {
                        duration: p.duration * g,
                        ..p.clone()
                    });
                    changed = true;
                }
                _ => next.push(p.clone()),
            }
        }
        if !changed {
            break (coefficients, worst);
        }
        pieces = next;
        round += 1;
    };
    let mut durations: Vec<f64> = pieces.iter().map(|p| p.duration).collect();
    let mut worst = worst;
    // The last stretch: uniform, so the shape (and containment) stays and the limits scale.
    if !fixed {
        let lambda = worst
            .iter()
            .filter_map(|w| match w {
                Some((FailureKind::Limit(_), .., s)) => Some(*s),
                _ => None,
            })
            .fold(1.0, f64::max);
        if lambda > 1.0 {
            for t in durations.iter_mut() {
                *t *= lambda * (1.0 + 1e-6);
            }
            worst = pieces
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    let ctrl = bezier(&coefficients[i * c..(i + 1) * c]);
                    certifier.certify(&ctrl, p.region.as_ref(), 0.0, durations[i], 0)
                })
                .collect();
        }
    }
    let starts: Vec<f64> = durations
        .iter()
        .scan(0.0, |acc, t| {
            let s = *acc;
            *acc += t;
            Some(s)
        })
        .collect();
    // With a corridor, a piece without a box is one no box holds.
    let no_box = |i: usize| keep.is_some() && pieces[i].region.is_none();
    let mut failures = Vec::new();
    for (i, w) in worst.iter().enumerate() {
        if no_box(i) {
            failures.push(Failure {
                piece: i,
                kind: FailureKind::NoBox,
                time: starts[i],
                value: 0.0,
                bound: certifier.radius,
            });
        } else if let Some((kind, t, value, bound, _)) = w {
            failures.push(Failure {
                piece: i,
                kind: *kind,
                time: starts[i] + t,
                value: *value,
                bound: *bound,
            });
        }
    }
    let mut certified: Vec<bool> = (0..pieces.len())
        .map(|i| worst[i].is_none() && !no_box(i))
        .collect();
    // A fixed-wing vehicle: a trajectory at rest breaks min_speed, and control points bound no
    // turn radius, so nothing is certified.
    let fixed_wing = [
        (
            limits.min_speed > 0.0,
            LimitKind::MinSpeed,
            limits.min_speed,
        ),
        (
            limits.min_turn_radius.is_some(),
            LimitKind::TurnRadius,
            limits.min_turn_radius.unwrap_or(0.0),
        ),
    ];
    for (applies, kind, bound) in fixed_wing {
        if applies {
            failures.push(Failure {
                piece: 0,
                kind: FailureKind::Limit(kind),
                time: 0.0,
                value: 0.0,
                bound,
            });
            certified.iter_mut().for_each(|c| *c = false);
        }
    }
    let violations = sampled_violations(&coefficients, &durations, c, ndim, limits);
    let length = arc_length(&coefficients, &durations, c);
    let mut waypoints: Vec<[f64; 3]> = pieces.iter().map(|p| p.a).collect();
    waypoints.push(pieces[pieces.len() - 1].b);
    Ok(PolyTrajectory {
        order,
        regions: pieces
            .iter()
            .map(|p| p.region.map(|r| r.region(certifier.radius, ndim)))
            .collect(),
        segment: pieces.iter().map(|p| p.segment).collect(),
        durations,
        coefficients,
        waypoints,
        certified,
        failures,
        violations,
        length,
    })
}
