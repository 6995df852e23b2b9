//! A continuous curve given to the speed profile: pieces in rational Bezier (Bernstein) form,
//! metres. The smoothers' curves are all of this form: a uniform cubic B-spline segment is a
//! cubic Bezier, the paper's Bezier pieces are themselves, a fillet's circular arc is the
//! rational quadratic (tangent point, corner, tangent point) with middle weight cos(turn / 2),
//! and a line is a piece of degree 1.
use crate::error::Result;
use crate::flight::speed_profile::{dot, norm, sub, SPAN};
use crate::invalid;

/// One piece: `control` (degree + 1 points, metres) with `weights` (positive, one per control
/// point; all 1 for a polynomial piece), parameter u in [0, 1].
#[derive(Debug, Clone, PartialEq)]
pub struct CurvePiece {
    pub control: Vec<[f64; 3]>,
    pub weights: Vec<f64>,
}

/// A piece ready to evaluate: homogeneous control points (w x, w y, w z, w) and those of
/// their first and second derivatives (the hodographs).
#[derive(Debug, Clone)]
pub struct Piece {
    h: Vec<[f64; 4]>,
    d1: Vec<[f64; 4]>,
    d2: Vec<[f64; 4]>,
    /// Arc length at the ends of `SUB` equal parameter intervals (metres, from u = 0).
    table: Vec<f64>,
    /// The tangent's turn (radians, the integral of the curvature over the arc) at the same
    /// points.
    turns: Vec<f64>,
    /// The curvature's total variation (1/m) at the same points.
    variation: Vec<f64>,
}

/// Points per table interval at which the curvature's variation is summed.
const VARIATION: usize = 8;

/// Parameter intervals per piece in the arc-length table (each integrated by Gauss-Legendre).
const SUB: usize = 16;
/// The five-point Gauss-Legendre nodes and weights on [-1, 1] (exact for degree 9).
const GAUSS: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// A point of the curve: position, first and second derivative with respect to u.
#[derive(Debug, Clone, Copy)]
pub struct Jet {
    pub p: [f64; 3],
    pub d1: [f64; 3],
    pub d2: [f64; 3],
}

impl Jet {
    /// The unit tangent (zero where the parametric speed vanishes).
    pub fn tangent(&self) -> [f64; 3] {
        let n = norm(self.d1);
        if n > 0.0 {
            self.d1.map(|v| v / n)
        } else {
            [0.0; 3]
        }
    }

    /// The curvature vector (toward the centre of the osculating circle, length the curvature):
    /// the part of p'' across p', over |p'|^2. Not finite where |p'| = 0.
    pub fn curvature(&self) -> [f64; 3] {
        let s2 = dot(self.d1, self.d1);
        let along = dot(self.d2, self.d1) / s2;
        [0, 1, 2].map(|j| (self.d2[j] - along * self.d1[j]) / s2)
    }
}

fn hodograph(c: &[[f64; 4]]) -> Vec<[f64; 4]> {
    let n = (c.len() - 1) as f64;
    c.windows(2)
        .map(|w| [0, 1, 2, 3].map(|j| n * (w[1][j] - w[0][j])))
        .collect()
}

/// De Casteljau in homogeneous coordinates (an empty or single list: zero or the point).
fn casteljau(c: &[[f64; 4]], u: f64) -> [f64; 4] {
    let mut b: Vec<[f64; 4]> = c.to_vec();
    if b.is_empty() {
        return [0.0; 4];
    }
    for r in 1..b.len() {
        for i in 0..b.len() - r {
            b[i] = [0, 1, 2, 3].map(|j| (1.0 - u) * b[i][j] + u * b[i + 1][j]);
        }
    }
    b[0]
}

impl Piece {
    /// Validates `piece` (finite control points within `SPAN` metres, weights finite and > 0,
    /// degree 1 or more); `index` names it in the error.
    pub fn new(piece: &CurvePiece, index: usize) -> Result<Piece> {
        let (c, w) = (&piece.control, &piece.weights);
        if c.len() < 2 || w.len() != c.len() {
            return Err(invalid!(
                "path: curve piece {index} needs two or more control points and one weight each, got {} and {}",
                c.len(),
                w.len()
            ));
        }
        if c.iter()
            .flatten()
            .any(|v| !(v.is_finite() && v.abs() <= SPAN))
        {
            return Err(invalid!(
                "path: curve piece {index} has a control point that is not finite or beyond {SPAN:e} m"
            ));
        }
        if w.iter()
            .any(|v| !(v.is_finite() && *v > 0.0 && (1.0 / SPAN..=SPAN).contains(v)))
        {
            return Err(invalid!(
                "path: curve piece {index} has a weight that is not a finite number from {:e} to {SPAN:e}",
                1.0 / SPAN
            ));
        }
        let h: Vec<[f64; 4]> = c
            .iter()
            .zip(w)
            .map(|(p, &w)| [p[0] * w, p[1] * w, p[2] * w, w])
            .collect();
        let d1 = hodograph(&h);
        let d2 = if d1.len() > 1 {
            hodograph(&d1)
        } else {
            Vec::new()
        };
        let mut piece = Piece {
            h,
            d1,
            d2,
            table: vec![0.0],
            turns: vec![0.0],
            variation: vec![0.0],
        };
        for k in 0..SUB {
            let a = k as f64 / SUB as f64;
            let l = piece.table[k] + piece.arc(a, a + 1.0 / SUB as f64);
            let turn = piece.turns[k] + piece.turn(a, a + 1.0 / SUB as f64);
            let kappa = |q: usize| {
                let k = norm(
                    piece
                        .jet(a + q as f64 / (VARIATION * SUB) as f64)
                        .curvature(),
                );
                if k.is_finite() {
                    k
                } else {
                    0.0
                }
            };
            let change: f64 = (0..VARIATION)
                .map(|q| (kappa(q + 1) - kappa(q)).abs())
                .sum();
            let variation = piece.variation[k] + change;
            piece.table.push(l);
            piece.turns.push(turn);
            piece.variation.push(variation);
        }
        Ok(piece)
    }

    /// Position and derivatives at u (the quotient rule of the homogeneous form).
    pub fn jet(&self, u: f64) -> Jet {
        let a = casteljau(&self.h, u);
        let b = casteljau(&self.d1, u);
        let c = casteljau(&self.d2, u);
        let w = a[3];
        let p = [0, 1, 2].map(|j| a[j] / w);
        let d1 = [0, 1, 2].map(|j| (b[j] - b[3] * p[j]) / w);
        let d2 = [0, 1, 2].map(|j| (c[j] - 2.0 * b[3] * d1[j] - c[3] * p[j]) / w);
        Jet { p, d1, d2 }
    }

    /// Arc length from u0 to u1 (five-point Gauss-Legendre).
    pub fn arc(&self, u0: f64, u1: f64) -> f64 {
        self.integral(u0, u1, |j| norm(j.d1))
    }

    /// The tangent's turn from u0 to u1: the curvature integrated over the arc.
    fn turn(&self, u0: f64, u1: f64) -> f64 {
        self.integral(u0, u1, |j| {
            let k = norm(j.curvature()) * norm(j.d1);
            if k.is_finite() {
                k
            } else {
                0.0
            }
        })
    }

    /// The integral of `f` (of the jet) over u from u0 to u1, five-point Gauss-Legendre.
    fn integral(&self, u0: f64, u1: f64, f: impl Fn(&Jet) -> f64) -> f64 {
        let (mid, half) = (0.5 * (u0 + u1), 0.5 * (u1 - u0));
        GAUSS
            .iter()
            .map(|&(x, w)| w * f(&self.jet(mid + half * x)))
            .sum::<f64>()
            * half
    }

    /// The piece's length (metres).
    pub fn length(&self) -> f64 {
        self.table[SUB]
    }

    /// The parameter at arc length `s` from u = 0 (Newton steps inside the table's interval)
    /// and the arc length there, measured (so the pair is exact to the quadrature).
    pub fn at_length(&self, s: f64) -> (f64, f64) {
        let k = self.table[1..]
            .iter()
            .position(|&l| l >= s)
            .unwrap_or(SUB - 1);
        let (lo, hi) = (k as f64 / SUB as f64, (k + 1) as f64 / SUB as f64);
        let span = self.table[k + 1] - self.table[k];
        let mut u = if span > 0.0 {
            lo + (s - self.table[k]) / span * (hi - lo)
        } else {
            lo
        };
        for _ in 0..4 {
            let speed = norm(self.jet(u).d1);
            if speed <= 0.0 {
                break;
            }
            let f = self.table[k] + self.arc(lo, u) - s;
            u = (u - f / speed).clamp(lo, hi);
        }
        (u, self.table[k] + self.arc(lo, u))
    }

    /// The sampling measure at the table's point `k`: arc / `step` + turn / `max_turn` +
    /// the curvature's variation / `max_change`.
    fn measure(&self, k: usize, scale: [f64; 3]) -> f64 {
        self.table[k] / scale[0] + self.turns[k] / scale[1] + self.variation[k] / scale[2]
    }

    /// How many intervals the piece needs so that each is at most about `scale[0]` metres
    /// long, turns at most about `scale[1]` radians and its curvature changes by at most
    /// about `scale[2]` 1/m.
    pub fn intervals(&self, scale: [f64; 3]) -> f64 {
        self.measure(SUB, scale).ceil()
    }

    /// The arc length at which the measure reaches the fraction `f` of its value over the
    /// piece (linear within the table's intervals).
    pub fn at_measure(&self, f: f64, scale: [f64; 3]) -> f64 {
        let m = |k: usize| self.measure(k, scale);
        let target = f * m(SUB);
        let k = (1..=SUB).position(|k| m(k) >= target).unwrap_or(SUB - 1);
        let span = m(k + 1) - m(k);
        let frac = if span > 0.0 {
            ((target - m(k)) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.table[k] + frac * (self.table[k + 1] - self.table[k])
    }

    /// The unit tangent at an end (`end`: u = 1), from the first control-point difference that
    /// does not vanish where the parametric speed does (a tripled control point).
    pub fn end_tangent(&self, end: bool) -> [f64; 3] {
        let pts: Vec<[f64; 3]> = self
            .h
            .iter()
            .map(|q| [q[0] / q[3], q[1] / q[3], q[2] / q[3]])
            .collect();
        let n = pts.len();
        for j in 1..n {
            let d = if end {
                sub(pts[n - 1], pts[n - 1 - j])
            } else {
                sub(pts[j], pts[0])
            };
            if norm(d) > 0.0 {
                return d.map(|v| v / norm(d));
            }
        }
        [0.0; 3]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rational_quadratic_is_the_quarter_circle() {
        // Tangent points (1, 0), (0, 1), corner (1, 1), turn 90 degrees: weight cos 45.
        let arc = CurvePiece {
            control: vec![[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
            weights: vec![1.0, 0.5f64.sqrt(), 1.0],
        };
        let p = Piece::new(&arc, 0).unwrap();
        assert!((p.length() - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        for u in [0.0, 0.3, 0.5, 0.9, 1.0] {
            let j = p.jet(u);
            assert!((norm(j.p) - 1.0).abs() < 1e-12);
            assert!((norm(j.curvature()) - 1.0).abs() < 1e-9, "{u}");
        }
        let (u, s) = p.at_length(1.0);
        assert!((s - 1.0).abs() < 1e-12);
        let q = p.jet(u).p;
        assert!((q[1].atan2(q[0]) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn bad_pieces_are_named() {
        let bad = CurvePiece {
            control: vec![[0.0; 3], [1.0, 0.0, 0.0]],
            weights: vec![1.0, 0.0],
        };
        assert!(Piece::new(&bad, 3)
            .unwrap_err()
            .to_string()
            .contains("piece 3"));
    }
}
