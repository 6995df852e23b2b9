//! Collision repair for the smoothing spline: a control polygon that can be pulled, corner by
//! corner, onto the waypoint polyline.
//!
//! Every control point lies on the waypoint polyline. An interior waypoint `W_i` with pull level
//! `1 <= L <= MAX_PULL` is flanked by two extra control points on its legs, at fraction
//! `2^-(L+1)` of each leg from `W_i` (1/4, 1/8, ...), which pulls the curve toward the corner.
//! One level more makes the corner sharp: `W_i` is tripled, so the curve passes through it
//! exactly and runs straight along both legs. A polyline whose corners are all sharp is the
//! polyline itself, so a collision-free polyline is always reached, while corners that never
//! collide keep the plain, smoother spline.

/// Highest flanking level (flanks at 2^-11 of the leg); the level after it is sharp.
const MAX_PULL: u32 = 10;
const SHARP: u32 = MAX_PULL + 1;

/// Where a control point lies on the waypoint polyline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Site {
    /// On waypoint `i`, the shared end of legs `i - 1` and `i`.
    Waypoint(usize),
    /// Strictly inside leg `j` (from waypoint `j` to `j + 1`).
    OnLeg(usize),
}

impl Site {
    fn on_leg(self, j: usize) -> bool {
        match self {
            Site::Waypoint(i) => i == j || i == j + 1,
            Site::OnLeg(l) => l == j,
        }
    }
}

/// One control point, the waypoint whose pull level placed it, and where it lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Control {
    pub point: [f64; 3],
    pub owner: usize,
    pub site: Site,
}

/// The leg on which all the control points of `window` lie, if any: the curve piece they shape
/// is then a straight part of that leg.
pub fn straight_leg(window: &[Control]) -> Option<usize> {
    let candidates = match window.first()?.site {
        Site::Waypoint(i) => [i.checked_sub(1), Some(i)],
        Site::OnLeg(j) => [Some(j), None],
    };
    candidates
        .into_iter()
        .flatten()
        .find(|&j| window.iter().all(|c| c.site.on_leg(j)))
}

/// The waypoints and one pull level per waypoint (the two ends are never pulled: clamping
/// already makes the curve start and end on their legs).
pub struct ControlPolygon<'a> {
    waypoints: &'a [[f64; 3]],
    levels: Vec<u32>,
}

impl<'a> ControlPolygon<'a> {
    pub fn new(waypoints: &'a [[f64; 3]]) -> Self {
        Self {
            waypoints,
            levels: vec![0; waypoints.len()],
        }
    }

    /// The clamped control points: first and last waypoint tripled, each interior waypoint as
    /// its pull level says.
    pub fn controls(&self) -> Vec<Control> {
        let w = self.waypoints;
        let n = w.len();
        let mut out = Vec::with_capacity(3 * n);
        for (i, &p) in w.iter().enumerate() {
            let at = |point, site| Control {
                point,
                owner: i,
                site,
            };
            let level = self.levels[i];
            if i == 0 || i + 1 == n || level == SHARP {
                out.extend([at(p, Site::Waypoint(i)); 3]);
            } else if level == 0 {
                out.push(at(p, Site::Waypoint(i)));
            } else {
                let f = 0.5f64.powi(level as i32 + 1);
                out.push(at(toward(p, w[i - 1], f), Site::OnLeg(i - 1)));
                out.push(at(p, Site::Waypoint(i)));
                out.push(at(toward(p, w[i + 1], f), Site::OnLeg(i)));
            }
        }
        out
    }

    /// Whether waypoint `i` can be pulled further (it is interior and not yet sharp).
    pub fn can_pull(&self, i: usize) -> bool {
        i > 0 && i + 1 < self.waypoints.len() && self.levels[i] < SHARP
    }

    /// Raises the pull level of waypoint `i` if it can be pulled.
    pub fn pull(&mut self, i: usize) {
        if self.can_pull(i) {
            self.levels[i] += 1;
        }
    }

    /// Whether some sharp corner actually turns (its curvature is then infinite).
    pub fn has_sharp_turn(&self) -> bool {
        let w = self.waypoints;
        (1..w.len().saturating_sub(1)).any(|i| {
            let u = [0, 1, 2].map(|k| w[i][k] - w[i - 1][k]);
            let v = [0, 1, 2].map(|k| w[i + 1][k] - w[i][k]);
            let cross = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            let dot: f64 = (0..3).map(|k| u[k] * v[k]).sum();
            self.levels[i] == SHARP && (cross.iter().any(|&c| c != 0.0) || dot < 0.0)
        })
    }
}

/// The point at fraction `f` of the way from `p` to `q`.
fn toward(p: [f64; 3], q: [f64; 3], f: f64) -> [f64; 3] {
    [0, 1, 2].map(|k| p[k] + f * (q[k] - p[k]))
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: [[f64; 3]; 3] = [[0.0, 0.0, 0.0], [8.0, 0.0, 0.0], [8.0, 8.0, 0.0]];

    fn points(poly: &ControlPolygon) -> Vec<[f64; 3]> {
        poly.controls().iter().map(|c| c.point).collect()
    }

    #[test]
    fn pulling_flanks_a_corner_then_makes_it_sharp() {
        let mut poly = ControlPolygon::new(&W);
        let c = poly.controls();
        assert_eq!(c.len(), 7);
        assert_eq!(
            c.iter().map(|c| c.owner).collect::<Vec<_>>(),
            [0, 0, 0, 1, 2, 2, 2]
        );
        assert!(!poly.can_pull(0) && !poly.can_pull(2) && !poly.can_pull(3));
        assert!(poly.can_pull(1));
        poly.pull(1);
        poly.pull(2);
        let p = points(&poly);
        assert_eq!(
            &p[3..6],
            &[[6.0, 0.0, 0.0], [8.0, 0.0, 0.0], [8.0, 2.0, 0.0]]
        );
        poly.pull(1);
        assert_eq!(points(&poly)[3], [7.0, 0.0, 0.0]);
        assert!(!poly.has_sharp_turn());
        for _ in 2..SHARP {
            assert!(poly.can_pull(1));
            poly.pull(1);
        }
        assert!(!poly.can_pull(1));
        assert_eq!(&points(&poly)[3..6], &[W[1]; 3]);
        assert!(poly.has_sharp_turn());
    }

    #[test]
    fn windows_on_one_leg_are_straight() {
        let mut poly = ControlPolygon::new(&W);
        let legs = |poly: &ControlPolygon| {
            poly.controls()
                .windows(4)
                .map(straight_leg)
                .collect::<Vec<_>>()
        };
        // W0 W0 W0 W1 W2 W2 W2: only the clamped ends are straight.
        assert_eq!(legs(&poly), [Some(0), None, None, Some(1)]);
        poly.pull(1);
        // W0 W0 W0 a1 W1 b1 W2 W2 W2.
        assert_eq!(
            legs(&poly),
            [Some(0), Some(0), None, None, Some(1), Some(1)]
        );
        while poly.can_pull(1) {
            poly.pull(1);
        }
        // W0 W0 W0 W1 W1 W1 W2 W2 W2: the polyline itself.
        assert_eq!(
            legs(&poly),
            [Some(0), Some(0), Some(0), Some(1), Some(1), Some(1)]
        );
    }
}
