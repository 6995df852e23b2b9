//! The largest curvature of a smooth curve piece over its whole parameter interval, not only at
//! its samples: the analytic curvature is evaluated on an even grid of `GRID` intervals and every
//! grid-local maximum is refined by golden-section search (to 1e-12 in the parameter), which
//! finds the maximum of a curvature that has at most one peak per grid interval.

/// Grid intervals per piece before refinement.
const GRID: usize = 64;

/// The maximum over t in [0, 1] of `kappa(t)` (None where the speed vanishes: skipped).
pub fn max_over_piece(kappa: impl Fn(f64) -> Option<f64>) -> f64 {
    let at = |t: f64| kappa(t).unwrap_or(0.0);
    let values: Vec<f64> = (0..=GRID).map(|j| at(j as f64 / GRID as f64)).collect();
    let mut best = values.iter().cloned().fold(0.0, f64::max);
    for j in 0..=GRID {
        let left = if j > 0 {
            values[j - 1]
        } else {
            f64::NEG_INFINITY
        };
        let right = if j < GRID {
            values[j + 1]
        } else {
            f64::NEG_INFINITY
        };
        if values[j] >= left && values[j] >= right {
            let lo = (j.saturating_sub(1)) as f64 / GRID as f64;
            let hi = ((j + 1).min(GRID)) as f64 / GRID as f64;
            best = best.max(golden_max(&at, lo, hi));
        }
    }
    best
}

/// Golden-section search for the maximum of a unimodal `f` on [lo, hi].
fn golden_max(f: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (hi - r * (hi - lo), lo + r * (hi - lo));
    let (mut fa, mut fb) = (f(a), f(b));
    while hi - lo > 1e-12 {
        if fa < fb {
            lo = a;
            a = b;
            fa = fb;
            b = lo + r * (hi - lo);
            fb = f(b);
        } else {
            hi = b;
            b = a;
            fb = fa;
            a = hi - r * (hi - lo);
            fa = f(a);
        }
    }
    fa.max(fb).max(f(lo)).max(f(hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_peak_between_grid_points_is_found() {
        // A narrow peak of height 5 at t = 0.503 (between grid points 32/64 and 33/64).
        let k = |t: f64| Some(5.0 / (1.0 + ((t - 0.503) / 1e-3).powi(2)));
        assert!((max_over_piece(k) - 5.0).abs() < 1e-9);
        // At an end, and where the speed vanishes.
        assert!((max_over_piece(|t| Some(1.0 + t)) - 2.0).abs() < 1e-12);
        assert_eq!(max_over_piece(|_| None), 0.0);
    }
}
