//! Distance estimates h(n) between cells (paper: Manhattan, diagonal and Euclidean heuristics).
use crate::error::{CoreError, Result};
use crate::invalid;
use std::f64::consts::SQRT_2;
use std::str::FromStr;

const SQRT_3: f64 = 1.732_050_807_568_877_2;

/// A heuristic of the search. `Octile` is the exact cost on an empty 8- or 26-connected grid
/// (1, sqrt 2, sqrt 3 moves), so it is admissible and consistent; `Zero` turns A* into Dijkstra.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Heuristic {
    Octile,
    Euclidean,
    Manhattan,
    Chebyshev,
    Zero,
}

impl Heuristic {
    pub const NAMES: [&'static str; 5] = ["octile", "euclidean", "manhattan", "chebyshev", "zero"];

    /// Estimate for absolute coordinate differences `d` (z = 0 in 2D).
    #[inline]
    pub fn estimate(self, d: [f64; 3]) -> f64 {
        match self {
            Heuristic::Octile => octile(d),
            Heuristic::Euclidean => (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt(),
            Heuristic::Manhattan => d[0] + d[1] + d[2],
            Heuristic::Chebyshev => d[0].max(d[1]).max(d[2]),
            Heuristic::Zero => 0.0,
        }
    }

    /// `estimate` for a 2D difference (dz = 0), without the 3D sort.
    #[inline]
    pub fn estimate_2d(self, dx: f64, dy: f64) -> f64 {
        match self {
            Heuristic::Octile => dx.max(dy) + (SQRT_2 - 1.0) * dx.min(dy),
            Heuristic::Euclidean => (dx * dx + dy * dy).sqrt(),
            Heuristic::Manhattan => dx + dy,
            Heuristic::Chebyshev => dx.max(dy),
            Heuristic::Zero => 0.0,
        }
    }
}

/// 3D octile distance sqrt3*d1 + sqrt2*(d2 - d1) + (d3 - d2) with d1 <= d2 <= d3 (2D when d1 = 0).
#[inline]
pub fn octile(d: [f64; 3]) -> f64 {
    let (mut a, mut b, mut c) = (d[0], d[1], d[2]);
    if a > b {
        std::mem::swap(&mut a, &mut b);
    }
    if b > c {
        std::mem::swap(&mut b, &mut c);
    }
    if a > b {
        std::mem::swap(&mut a, &mut b);
    }
    SQRT_3 * a + SQRT_2 * (b - a) + (c - b)
}

impl FromStr for Heuristic {
    type Err = CoreError;

    fn from_str(s: &str) -> Result<Self> {
        Ok(match s {
            "octile" => Heuristic::Octile,
            "euclidean" => Heuristic::Euclidean,
            "manhattan" => Heuristic::Manhattan,
            "chebyshev" => Heuristic::Chebyshev,
            "zero" => Heuristic::Zero,
            _ => {
                return Err(invalid!(
                    "heuristic: unknown name {s:?}; accepted: {}",
                    Heuristic::NAMES.join(", ")
                ))
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn octile_by_hand() {
        assert!((octile([3.0, 1.0, 0.0]) - (2.0 + SQRT_2)).abs() < 1e-12);
        assert!((octile([2.0, 5.0, 3.0]) - (2.0 * SQRT_3 + SQRT_2 + 2.0)).abs() < 1e-12);
        assert_eq!(Heuristic::Chebyshev.estimate([2.0, 5.0, 3.0]), 5.0);
        assert_eq!(Heuristic::Manhattan.estimate([2.0, 5.0, 3.0]), 10.0);
        for h in Heuristic::NAMES.map(|n| n.parse::<Heuristic>().unwrap()) {
            assert!((h.estimate([3.0, 1.5, 0.0]) - h.estimate_2d(3.0, 1.5)).abs() < 1e-12);
        }
        assert!("Octile".parse::<Heuristic>().is_err());
    }
}
