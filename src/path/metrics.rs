//! Path metrics of the paper's tables: path length and total turning angle.
use nalgebra::Vector3;

/// Euclidean length of a polyline (sum of segment lengths; +0.0 for fewer than two points).
pub fn path_length(points: &[[f64; 3]]) -> f64 {
    points
        .windows(2)
        .map(|w| (Vector3::from(w[1]) - Vector3::from(w[0])).norm())
        .fold(0.0, |a, b| a + b)
}

/// Sum of absolute heading changes at interior vertices, in degrees (paper: "turning angle").
/// Zero-length segments (repeated points) are skipped, so they add no turn.
pub fn turning_angle_deg(points: &[[f64; 3]]) -> f64 {
    let headings: Vec<Vector3<f64>> = points
        .windows(2)
        .map(|w| Vector3::from(w[1]) - Vector3::from(w[0]))
        .filter(|d| d.norm() > 0.0)
        .collect();
    // Equal headings (most vertices of a grid path) turn by atan2(0, |h|^2) = 0 exactly.
    headings
        .windows(2)
        .filter(|h| h[0] != h[1])
        .map(|h| h[0].cross(&h[1]).norm().atan2(h[0].dot(&h[1])).to_degrees())
        .fold(0.0, |a, b| a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn by_hand() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 1.0, 0.0],
            [2.0, 2.0, 0.0],
        ];
        assert!((path_length(&p) - (2.0 + 2f64.sqrt())).abs() < 1e-12);
        assert!((turning_angle_deg(&p) - 90.0).abs() < 1e-9);
        assert!(
            turning_angle_deg(&p[..2]).is_sign_positive()
                && path_length(&p[..1]).is_sign_positive()
        );
        let back = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
        assert!((turning_angle_deg(&back) - 180.0).abs() < 1e-9);
    }
}
