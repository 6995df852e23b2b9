//! The safety check every proposed motion passes (Table 4, steps 5 and 6, made collision-free):
//! line of sight (with a UAV radius r > 0: exact clearance >= r from the blocked squares and the
//! border), the margin from every moving disc during the iteration (surface to surface: the
//! UAV's disc of radius r against the obstacle's), and a clear future over the prediction
//! horizon; otherwise a fan of other directions, waiting, or the least bad.
use super::sim::Sim;
use crate::grid::Point;
use crate::path::polyline::segment_passes;
use std::f64::consts::PI;

/// A candidate motion of one iteration: points with their time fractions, ending at 1.
pub(super) type Moves = Vec<(Point, f64)>;

/// What produced the motion that was taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Choice {
    /// The motion the mode intended (path step, rejoin step, field step).
    Primary,
    /// Another direction of the fan, or the least bad motion.
    Deviation,
    Wait,
}

impl Sim<'_> {
    /// Per obstacle, the minimum over the motion of the distance between the UAV's surface
    /// (radius r) and the disc's (linear motion of both within each piece of the motion);
    /// infinite without obstacles.
    pub(super) fn separations(
        &self,
        motion: &[(Point, f64)],
        c0: &[Point],
        c1: &[Point],
    ) -> Vec<f64> {
        self.tracks
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let obstacle = |tau: f64| c0[i] + (c1[i] - c0[i]) * tau;
                let mut prev = (self.q, 0.0);
                let mut best = f64::INFINITY;
                for &(p, tau) in motion {
                    let ra = prev.0 - obstacle(prev.1);
                    let rb = p - obstacle(tau);
                    best = best.min(distance_to_origin(ra, rb));
                    prev = (p, tau);
                }
                best - t.radius - self.cfg.radius
            })
            .collect()
    }

    /// Whether every piece of the motion passes the static test: `line_of_sight` (corner rule)
    /// at radius 0, else exact clearance >= the radius from the blocked squares and the border.
    pub(super) fn statically_free(&self, motion: &[(Point, f64)]) -> bool {
        let mut prev = self.q;
        motion.iter().all(|&(p, _)| {
            let ok = prev == p || segment_passes(self.grid, self.test, prev, p);
            prev = p;
            ok
        })
    }

    /// The first admissible motion among `primary`, the fan around `direction` and waiting
    /// from whose end point the UAV could stay `obstacle_margin` clear of every obstacle over
    /// the prediction horizon, by stopping there or flying on in the same direction; else the
    /// admissible one that stays clear the longest; else the statically free motion that keeps
    /// the largest separation now.
    pub(super) fn choose(
        &self,
        primary: Moves,
        direction: Point,
        c0: &[Point],
        c1: &[Point],
    ) -> (Moves, Choice) {
        let margin = self.cfg.obstacle_margin;
        let t1 = (self.tick + 1) as f64 * self.cfg.dt();
        let wait: Moves = vec![(self.q, 1.0)];
        let mut candidates = vec![(primary, Choice::Primary)];
        let norm = direction.norm();
        if norm > 0.0 {
            let u = direction / norm;
            for j in 0..=8 {
                for sign in [1.0, -1.0] {
                    if sign < 0.0 && (j == 0 || j == 8) {
                        continue;
                    }
                    let a = sign * j as f64 * PI / 8.0;
                    let v =
                        Point::new(u.x * a.cos() - u.y * a.sin(), u.x * a.sin() + u.y * a.cos());
                    for len in [self.cfg.step, 0.5 * self.cfg.step] {
                        candidates.push((vec![(self.q + v * len, 1.0)], Choice::Deviation));
                    }
                }
            }
        }
        candidates.push((wait, Choice::Wait));
        let mut fallback: Option<(f64, usize)> = None;
        let mut longest: Option<(usize, usize)> = None;
        for (idx, (motion, _)) in candidates.iter().enumerate() {
            if !self.statically_free(motion) {
                continue;
            }
            let sep = self
                .separations(motion, c0, c1)
                .into_iter()
                .fold(f64::INFINITY, f64::min);
            if sep < margin {
                if fallback.is_none_or(|(s, _)| sep > s) {
                    fallback = Some((sep, idx));
                }
                continue;
            }
            let end = motion[motion.len() - 1].0;
            let (safe, horizon) = self.safe_iterations(end, end - self.q, t1);
            if safe == horizon {
                return candidates.swap_remove(idx);
            }
            if longest.is_none_or(|(k, _)| safe > k) {
                longest = Some((safe, idx));
            }
        }
        // Waiting is always statically free, so there is a fallback.
        let idx = longest
            .map(|(_, i)| i)
            .or(fallback.map(|(_, i)| i))
            .unwrap_or(candidates.len() - 1);
        candidates.swap_remove(idx)
    }

    /// How many of the next iterations within the prediction horizon keep `obstacle_margin`
    /// from every disc (their scripted trajectories, linear within an iteration) for a UAV at
    /// `p` at time `t1` that then either stops or keeps flying along `heading` at full speed
    /// (halting at static obstacles), whichever stays clear longer; and the horizon's length.
    fn safe_iterations(&self, p: Point, heading: Point, t1: f64) -> (usize, usize) {
        let horizon = self.cfg.horizon_steps() as usize;
        let stop = self.rollout(p, Point::zeros(), t1, horizon);
        let norm = heading.norm();
        if stop == horizon || norm == 0.0 {
            return (stop, horizon);
        }
        let fly = self.rollout(p, heading * (self.cfg.step / norm), t1, horizon);
        (stop.max(fly), horizon)
    }

    /// Iterations (up to `horizon`) a UAV moving from `p` by `step` per iteration (stopping
    /// where that step would fail the static test) keeps the margin from every disc.
    fn rollout(&self, p: Point, step: Point, t1: f64, horizon: usize) -> usize {
        let dt = self.cfg.dt();
        let mut here = p;
        let mut moving = step.norm() > 0.0;
        let mut prev: Vec<Point> = self.tracks.iter().map(|t| t.at(t1)).collect();
        for k in 1..=horizon {
            let mut next = here;
            if moving {
                next = here + step;
                if !segment_passes(self.grid, self.test, here, next) {
                    next = here;
                    moving = false;
                }
            }
            for (i, t) in self.tracks.iter().enumerate() {
                let o = t.at(t1 + k as f64 * dt);
                if distance_to_origin(here - prev[i], next - o)
                    < t.radius + self.cfg.radius + self.cfg.obstacle_margin
                {
                    return k - 1;
                }
                prev[i] = o;
            }
            here = next;
        }
        horizon
    }
}

/// A motion that reaches `p` at time fraction `tau` (<= 1) and stays there.
pub(super) fn finish(p: Point, tau: f64) -> Moves {
    let mut m = vec![(p, tau.min(1.0))];
    if tau < 1.0 {
        m.push((p, 1.0));
    }
    m
}

/// Distance from the origin to the segment `a`-`b`.
fn distance_to_origin(a: Point, b: Point) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let t = if len2 > 0.0 {
        (-a.dot(&d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + d * t).norm()
}
