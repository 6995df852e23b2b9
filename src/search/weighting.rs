//! The weight W(n) in f(n) = g(n) + W(n) h(n): a constant, or one of the paper's formulas.
use crate::error::Result;
use crate::grid::OccupancyGrid;
use crate::invalid;

/// How the heuristic is weighted. Every variant is one formula of the paper, implemented
/// literally; `docs/interpretation.md` records the choices where the paper is silent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Weighting {
    /// f = g + w h (weighted A*, w >= 1; w = 1 is plain A*).
    Constant(f64),
    /// Method 1: f = g + w(n) (1 - ln P) h, each factor switchable for ablations.
    ObstacleRatio {
        obstacle_factor: bool,
        dynamic_weight: bool,
    },
    /// Method 2: f = g + w(n) (1 + r/R) h, with r = d(n, goal), R = d(start, goal).
    DistanceRatio { dynamic_weight: bool },
    /// Method 3: f = g + (w_max - (w_max - w_min) alpha/beta) h, alpha = expansions so far,
    /// beta = the maximum iteration count (also the search budget).
    Adaptive {
        w_max: f64,
        w_min: f64,
        max_iterations: u64,
    },
}

/// Method 1's dynamic weight: min(0.8, 0.2 + ratio) when ratio = d(n, goal)/d(start, goal) >= 0.3,
/// else 1 (paper eq. w(n), taken literally).
#[inline]
pub fn dynamic_weight(ratio: f64) -> f64 {
    if ratio >= 0.3 {
        (0.2 + ratio).min(0.8)
    } else {
        1.0
    }
}

/// Method 1's obstacle factor 1 - ln P (natural log). P = 0 (no obstacle in the start-goal
/// rectangle) would make it infinite; P is clamped to 1/area, one obstacle's worth.
pub fn obstacle_factor(blocked: u32, area: usize) -> f64 {
    let p = (blocked.max(1) as f64) / area as f64;
    1.0 - p.ln()
}

impl Weighting {
    pub fn validate(&self) -> Result<()> {
        match *self {
            Weighting::Constant(w) if !(w >= 1.0 && w.is_finite()) => {
                Err(invalid!("weight: must be a finite number >= 1, got {w}"))
            }
            Weighting::Adaptive {
                w_max,
                w_min,
                max_iterations,
            } => {
                if !(w_min.is_finite() && w_max.is_finite() && w_min >= 0.0 && w_max >= w_min) {
                    return Err(invalid!(
                        "w_max, w_min: need finite 0 <= w_min <= w_max, got w_min={w_min}, w_max={w_max}"
                    ));
                }
                if max_iterations == 0 {
                    return Err(invalid!(
                        "max_iterations: must be a positive integer, got 0"
                    ));
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// Resolves the per-query constants (P, R) of the formula.
    pub(crate) fn plan(
        &self,
        grid: &OccupancyGrid,
        start: [usize; 3],
        goal: [usize; 3],
    ) -> Result<WeightPlan> {
        let span = euclid(start, goal);
        let factor = match *self {
            Weighting::ObstacleRatio {
                obstacle_factor: true,
                ..
            } => {
                let counts = grid.obstacle_counts()?.ok_or_else(|| {
                    invalid!("weighting: the obstacle ratio P is defined for 2D grids only")
                })?;
                let (a, b) = ([start[0], start[1]], [goal[0], goal[1]]);
                let area = (a[0].abs_diff(b[0]) + 1) * (a[1].abs_diff(b[1]) + 1);
                obstacle_factor(counts.count(a, b), area)
            }
            _ => 1.0,
        };
        Ok(WeightPlan {
            weighting: *self,
            factor,
            inv_span: if span > 0.0 { 1.0 / span } else { 0.0 },
        })
    }
}

/// A weighting with its per-query constants resolved.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WeightPlan {
    weighting: Weighting,
    factor: f64,
    inv_span: f64,
}

impl WeightPlan {
    /// W(n) for a node at Euclidean distance `to_goal` from the goal after `expanded` expansions.
    #[inline]
    pub fn weight(&self, to_goal: impl FnOnce() -> f64, expanded: u64) -> f64 {
        match self.weighting {
            Weighting::Constant(w) => w,
            Weighting::ObstacleRatio {
                dynamic_weight: dynamic,
                ..
            } => {
                let w = if dynamic {
                    dynamic_weight(to_goal() * self.inv_span)
                } else {
                    1.0
                };
                w * self.factor
            }
            Weighting::DistanceRatio {
                dynamic_weight: dynamic,
            } => {
                let ratio = to_goal() * self.inv_span;
                let w = if dynamic { dynamic_weight(ratio) } else { 1.0 };
                w * (1.0 + ratio)
            }
            Weighting::Adaptive {
                w_max,
                w_min,
                max_iterations,
            } => w_max - (w_max - w_min) * (expanded as f64 / max_iterations as f64),
        }
    }

    /// The budget the formula itself imposes (method 3's beta).
    pub fn budget(&self) -> Option<u64> {
        match self.weighting {
            Weighting::Adaptive { max_iterations, .. } => Some(max_iterations),
            _ => None,
        }
    }
}

pub(crate) fn euclid(a: [usize; 3], b: [usize; 3]) -> f64 {
    (0..3)
        .map(|k| (a[k] as f64 - b[k] as f64).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dynamic_weight_branches() {
        assert_eq!(dynamic_weight(1.0), 0.8);
        assert_eq!(dynamic_weight(0.5), 0.7);
        assert_eq!(dynamic_weight(0.3), 0.5);
        assert_eq!(dynamic_weight(0.29), 1.0);
    }

    #[test]
    fn obstacle_factor_by_hand() {
        assert!((obstacle_factor(25, 100) - (1.0 + 4f64.ln())).abs() < 1e-12);
        assert!((obstacle_factor(0, 100) - (1.0 + 100f64.ln())).abs() < 1e-12);
    }

    #[test]
    fn adaptive_weight_falls_linearly() {
        let g = OccupancyGrid::empty(&[4, 4]).unwrap();
        let w = Weighting::Adaptive {
            w_max: 2.0,
            w_min: 1.0,
            max_iterations: 100,
        };
        let plan = w.plan(&g, [0, 0, 0], [3, 3, 0]).unwrap();
        assert_eq!(plan.weight(|| 0.0, 0), 2.0);
        assert_eq!(plan.weight(|| 0.0, 25), 1.75);
        assert_eq!(plan.budget(), Some(100));
    }

    #[test]
    fn distance_ratio_by_hand() {
        let g = OccupancyGrid::empty(&[11, 11]).unwrap();
        let plan = Weighting::DistanceRatio {
            dynamic_weight: true,
        }
        .plan(&g, [0, 0, 0], [6, 8, 0])
        .unwrap();
        // r/R = 5/10: w = 0.7, factor 1.5.
        assert!((plan.weight(|| 5.0, 0) - 0.7 * 1.5).abs() < 1e-12);
    }

    #[test]
    fn validation() {
        assert!(Weighting::Constant(0.5).validate().is_err());
        assert!(Weighting::Constant(f64::NAN).validate().is_err());
        assert!(Weighting::Constant(1.0).validate().is_ok());
    }
}
