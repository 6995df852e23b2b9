//! The scripted moving obstacles: discs that bounce inside the map or loop around a polygon.
use crate::error::Result;
use crate::grid::Point;
use crate::invalid;

/// How a moving obstacle moves; positions are disc centres in cell units, time in seconds.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Constant velocity from `position` at t = 0, reflected at the map's extent so that the
    /// whole disc stays inside it.
    Bounce {
        position: [f64; 2],
        velocity: [f64; 2],
    },
    /// Around the closed polygon of `waypoints` (back to the first) at constant `speed`,
    /// starting at the first waypoint; a single waypoint is a standing obstacle.
    Loop {
        waypoints: Vec<[f64; 2]>,
        speed: f64,
    },
}

/// A moving disc obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingObstacle {
    pub motion: Motion,
    pub radius: f64,
}

/// A moving obstacle with its map-dependent constants resolved.
#[derive(Debug, Clone)]
pub(super) struct Track {
    motion: Motion,
    pub(super) radius: f64,
    /// Reflection bounds of the centre per axis (bounce).
    lo: [f64; 2],
    hi: [f64; 2],
    /// Cumulative lengths around the loop, first entry 0, last the perimeter (loop).
    cum: Vec<f64>,
}

impl Track {
    pub(super) fn new(i: usize, o: &MovingObstacle, dims: [usize; 3]) -> Result<Self> {
        let what = format!("obstacles[{i}]");
        if !(o.radius.is_finite() && o.radius > 0.0) {
            return Err(invalid!(
                "{what}.radius: must be a finite number > 0, got {}",
                o.radius
            ));
        }
        let lo = [-0.5 + o.radius; 2];
        let hi = [
            dims[0] as f64 - 0.5 - o.radius,
            dims[1] as f64 - 0.5 - o.radius,
        ];
        let mut cum = vec![0.0];
        match &o.motion {
            Motion::Bounce { position, velocity } => {
                if position.iter().chain(velocity).any(|v| !v.is_finite()) {
                    return Err(invalid!(
                        "{what}: position and velocity must be finite, got {position:?}, {velocity:?}"
                    ));
                }
                for k in 0..2 {
                    if !(lo[k] <= position[k] && position[k] <= hi[k]) {
                        return Err(invalid!(
                            "{what}.position: the disc must start inside the map, axis {k} accepts \
                             {} to {} for radius {}, got {}",
                            lo[k],
                            hi[k],
                            o.radius,
                            position[k]
                        ));
                    }
                }
            }
            Motion::Loop { waypoints, speed } => {
                if waypoints.is_empty() {
                    return Err(invalid!("{what}.waypoints: needs at least one point"));
                }
                if waypoints.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(invalid!("{what}.waypoints: must be finite"));
                }
                if !(speed.is_finite() && *speed >= 0.0) {
                    return Err(invalid!(
                        "{what}.speed: must be a finite number >= 0, got {speed}"
                    ));
                }
                let n = waypoints.len();
                for k in 0..n {
                    let (a, b) = (waypoints[k], waypoints[(k + 1) % n]);
                    let last = cum[cum.len() - 1];
                    cum.push(last + (b[0] - a[0]).hypot(b[1] - a[1]));
                }
            }
        }
        Ok(Self {
            motion: o.motion.clone(),
            radius: o.radius,
            lo,
            hi,
            cum,
        })
    }

    /// Centre at time `t`.
    pub(super) fn at(&self, t: f64) -> Point {
        match &self.motion {
            Motion::Bounce { position, velocity } => {
                let axis = |k: usize| {
                    let span = self.hi[k] - self.lo[k];
                    if span <= 0.0 {
                        return self.lo[k];
                    }
                    let m = (position[k] - self.lo[k] + velocity[k] * t).rem_euclid(2.0 * span);
                    self.lo[k] + if m <= span { m } else { 2.0 * span - m }
                };
                Point::new(axis(0), axis(1))
            }
            Motion::Loop { waypoints, speed } => {
                let perimeter = self.cum[self.cum.len() - 1];
                let first = Point::new(waypoints[0][0], waypoints[0][1]);
                if perimeter <= 0.0 {
                    return first;
                }
                let s = (speed * t).rem_euclid(perimeter);
                let n = waypoints.len();
                let k = self.cum.partition_point(|&c| c <= s).clamp(1, n) - 1;
                let (a, b) = (waypoints[k], waypoints[(k + 1) % n]);
                let seg = self.cum[k + 1] - self.cum[k];
                let f = if seg > 0.0 {
                    (s - self.cum[k]) / seg
                } else {
                    0.0
                };
                Point::new(a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounce_reflects_inside_the_map() {
        let o = MovingObstacle {
            motion: Motion::Bounce {
                position: [1.0, 2.0],
                velocity: [1.3, -0.7],
            },
            radius: 0.5,
        };
        let t = Track::new(0, &o, [6, 4, 1]).unwrap();
        for i in 0..1000 {
            let c = t.at(i as f64 * 0.1);
            assert!(
                (0.0..=5.0).contains(&c.x) && (0.0..=3.0).contains(&c.y),
                "{c:?}"
            );
        }
        assert_eq!(t.at(0.0), Point::new(1.0, 2.0));
        let bad = MovingObstacle { radius: 3.0, ..o };
        assert!(Track::new(0, &bad, [6, 4, 1]).is_err());
    }
}
