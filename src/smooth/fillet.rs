//! Corner fillets: a waypoint polyline smoothed with a bounded curvature. Every corner is replaced
//! by the circular arc of radius R = 1 / max_curvature tangent to both legs, in their plane
//! (2D or 3D), so the curve is G1 (lines and arcs) and its curvature is exactly 1/R on the arcs
//! and 0 elsewhere. An arc needs R tan(turn / 2) of each leg: where two corners need more than
//! the leg between them, or a corner turns back, the bound cannot be kept with these waypoints;
//! where an arc's chords fail the segment test (plus the arc's sagitta over each chord, so that
//! with a radius the arc itself keeps it), the map leaves no room for it. In both cases the
//! waypoint polyline is returned with `fallback` set and the reason.
use crate::error::Result;
use crate::grid::clearance::SegmentTest;
use crate::grid::OccupancyGrid;
use crate::interrupt::Interrupt;
use crate::invalid;
use crate::path::metrics::path_length;
use crate::path::prune_floyd::checked_path;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Largest distance (cells) between an arc and the chords of its samples.
const SAGITTA: f64 = 0.05;

/// The filleted path: its samples (the waypoints themselves on `fallback`), whether every chord
/// passed the test, its length, its curvature bound (1/R where a corner was rounded, infinite on
/// a fallback that turns, else 0) and, on `fallback`, why.
#[derive(Debug, Clone)]
pub struct Filleted {
    pub points: Vec<[f64; 3]>,
    pub collision_free: bool,
    pub fallback: bool,
    pub length: f64,
    pub max_curvature: f64,
    pub reason: Option<String>,
    /// The curve itself, piece by piece: rational quadratic Bezier control points and middle
    /// weight, an arc (tangent point, corner, tangent point) with weight cos(turn / 2), a line
    /// (end, midpoint, end) with weight 1 (`flight::time_parametrize_curve` flies it).
    pub pieces: Vec<([[f64; 3]; 3], f64)>,
}

/// The straight pieces of a polyline in the form of [`Filleted::pieces`].
fn lines(points: &[[f64; 3]]) -> Vec<([[f64; 3]; 3], f64)> {
    points
        .windows(2)
        .filter(|w| w[0] != w[1])
        .map(|w| {
            (
                [w[0], [0, 1, 2].map(|j| 0.5 * (w[0][j] + w[1][j])), w[1]],
                1.0,
            )
        })
        .collect()
}

/// Fillets the corners of `waypoints` with arcs of curvature `max_curvature` (1 / cells, finite,
/// > 0; the error names it), checking every chord with `test`.
pub fn fillet(
    grid: &OccupancyGrid,
    waypoints: &[[f64; 3]],
    max_curvature: f64,
    test: SegmentTest,
    stop: &Interrupt,
) -> Result<Filleted> {
    if !(max_curvature.is_finite() && max_curvature > 0.0) {
        return Err(invalid!(
            "max_curvature: must be a finite number > 0 (1/cells), got {max_curvature}"
        ));
    }
    let mut pts: Vec<Vector3<f64>> = checked_path(grid, "waypoints", waypoints)?
        .into_iter()
        .map(Vector3::from)
        .collect();
    pts.dedup();
    let corners = turning_corners(&pts);
    let r = 1.0 / max_curvature;
    let polyline: Vec<[f64; 3]> = corners.iter().map(|&i| pts[i].into()).collect();
    let fallback = |reason: String, grid: &OccupancyGrid| Filleted {
        collision_free: polyline
            .windows(2)
            .all(|w| test.passes(grid, w[0], w[1], 0.0)),
        length: path_length(&polyline),
        max_curvature: if polyline.len() > 2 {
            f64::INFINITY
        } else {
            0.0
        },
        pieces: lines(&polyline),
        points: polyline.clone(),
        fallback: true,
        reason: Some(reason),
    };
    let p: Vec<Vector3<f64>> = corners.iter().map(|&i| pts[i]).collect();
    let n = p.len();
    // Per corner: the unit legs in and out and the turn between them (none at the ends).
    let legs: Vec<(Vector3<f64>, Vector3<f64>, f64)> = (1..n.saturating_sub(1))
        .map(|i| {
            let (u, w) = ((p[i] - p[i - 1]).normalize(), (p[i + 1] - p[i]).normalize());
            (u, w, u.dot(&w).clamp(-1.0, 1.0).acos())
        })
        .collect();
    // Tangent length of each corner (0 at the ends).
    let mut need = vec![0.0; n];
    for (i, &(_, _, turn)) in (1..).zip(&legs) {
        if turn >= PI - 1e-9 {
            return Ok(fallback(
                format!("waypoint {i} turns back: no arc of curvature {max_curvature} rounds it"),
                grid,
            ));
        }
        need[i] = r * (turn / 2.0).tan();
    }
    for j in 0..n.saturating_sub(1) {
        let leg = (p[j + 1] - p[j]).norm();
        if need[j] + need[j + 1] > leg + 1e-9 {
            return Ok(fallback(
                format!(
                    "the leg from waypoint {j} to {} ({leg:.3} cells) is shorter than the \
                     {:.3} cells its corners need at curvature {max_curvature}",
                    j + 1,
                    need[j] + need[j + 1]
                ),
                grid,
            ));
        }
    }
    let mut points = vec![p[0].into()];
    let mut chords: Vec<f64> = Vec::new();
    let mut pieces = Vec::new();
    let mut end: [f64; 3] = p[0].into();
    for (i, &(u, w, turn)) in (1..).zip(&legs) {
        stop.check()?;
        let a = p[i] - u * need[i];
        pieces.extend(lines(&[end, a.into()]));
        end = (p[i] + w * need[i]).into();
        pieces.push(([a.into(), p[i].into(), end], (turn / 2.0).cos()));
        points.push(a.into());
        chords.push(0.0);
        let normal = (w - u * w.dot(&u)).normalize();
        let centre = a + normal * r;
        let step = if SAGITTA < r {
            2.0 * (1.0 - SAGITTA / r).acos()
        } else {
            PI / 2.0
        };
        let pieces = ((turn / step).ceil() as usize).max(1);
        let dphi = turn / pieces as f64;
        let sagitta = r * (1.0 - (dphi / 2.0).cos());
        for k in 1..=pieces {
            let phi = k as f64 * dphi;
            points.push((centre - normal * (r * phi.cos()) + u * (r * phi.sin())).into());
            chords.push(sagitta);
        }
    }
    points.push(p[n - 1].into());
    pieces.extend(lines(&[end, p[n - 1].into()]));
    chords.push(0.0);
    points.dedup();
    for (k, w) in points.windows(2).enumerate() {
        if stop.stopped() {
            break;
        }
        let extra = chords.get(k).copied().unwrap_or(0.0);
        if !test.passes(grid, w[0], w[1], extra) {
            stop.check()?;
            return Ok(fallback(
                format!(
                    "the fillet of curvature {max_curvature} near ({:.2}, {:.2}, {:.2}) does not \
                     keep clear of the obstacles: the map leaves no room for that curvature there",
                    w[0][0], w[0][1], w[0][2]
                ),
                grid,
            ));
        }
    }
    stop.check()?;
    Ok(Filleted {
        length: path_length(&points),
        max_curvature: if n > 2 { max_curvature } else { 0.0 },
        points,
        collision_free: true,
        fallback: false,
        reason: None,
        pieces,
    })
}

/// Indices of the ends and of the points where the polyline turns (collinear points dropped).
fn turning_corners(p: &[Vector3<f64>]) -> Vec<usize> {
    let mut keep = vec![0];
    for i in 1..p.len().saturating_sub(1) {
        let (u, w) = (p[i] - p[keep[keep.len() - 1]], p[i + 1] - p[i]);
        if u.cross(&w).norm() > 1e-12 * u.norm() * w.norm() || u.dot(&w) < 0.0 {
            keep.push(i);
        }
    }
    if p.len() > 1 {
        keep.push(p.len() - 1);
    }
    keep
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(grid: &OccupancyGrid, pts: &[[f64; 3]], k: f64, radius: f64) -> Filleted {
        let test = SegmentTest::new(radius, false).unwrap();
        fillet(grid, pts, k, test, &Interrupt::never()).unwrap()
    }

    #[test]
    fn a_right_angle_becomes_a_quarter_circle() {
        let grid = OccupancyGrid::empty(&[30, 30]).unwrap();
        let f = run(
            &grid,
            &[[2.0, 2.0, 0.0], [20.0, 2.0, 0.0], [20.0, 20.0, 0.0]],
            0.25,
            0.0,
        );
        assert!(!f.fallback && f.collision_free && f.max_curvature == 0.25);
        // Every arc sample is 4 cells from the centre (16, 6); the ends are kept.
        for q in &f.points {
            if q[0] > 16.0 && q[1] < 6.0 {
                let d = ((q[0] - 16.0).powi(2) + (q[1] - 6.0).powi(2)).sqrt();
                assert!((d - 4.0).abs() < 1e-9, "{q:?}");
            }
        }
        assert_eq!(f.points[0], [2.0, 2.0, 0.0]);
        assert_eq!(*f.points.last().unwrap(), [20.0, 20.0, 0.0]);
        // 14 + 14 straight and a quarter circle of radius 4 (its chords a little shorter).
        assert!(
            f.length < 28.0 + 2.0 * PI && f.length > 28.0 + 2.0 * PI - 0.05,
            "{}",
            f.length
        );
    }

    #[test]
    fn short_legs_and_walls_are_reported() {
        let grid = OccupancyGrid::empty(&[30, 30]).unwrap();
        let f = run(
            &grid,
            &[[2.0, 2.0, 0.0], [4.0, 2.0, 0.0], [4.0, 20.0, 0.0]],
            0.1,
            0.0,
        );
        assert!(f.fallback && f.reason.unwrap().contains("leg from waypoint 0 to 1"));
        let mut flags = vec![false; 900];
        flags[19 * 30 + 3] = true; // cell (19, 3), inside the corner's arc of radius 10
        let walled = OccupancyGrid::from_blocked(&[30, 30], flags).unwrap();
        let f = run(
            &walled,
            &[[2.0, 2.0, 0.0], [24.0, 2.0, 0.0], [24.0, 26.0, 0.0]],
            0.1,
            0.0,
        );
        assert!(f.fallback && f.reason.unwrap().contains("no room"));
        assert!(f.collision_free && f.max_curvature.is_infinite()); // the polyline itself is clear
        let e = fillet(
            &grid,
            &[[0.0; 3]],
            0.0,
            SegmentTest::new(0.0, false).unwrap(),
            &Interrupt::never(),
        );
        assert!(e.unwrap_err().to_string().starts_with("max_curvature"));
    }
}
