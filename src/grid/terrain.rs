//! The paper's 3D environments (method 3, "a 500×500×500 grid environment"): voxel grids cut
//! from a terrain height field, optionally with no-fly cylinders.
//!
//! The paper shows its three maps only as pictures, so these are our own: each map is a sum of
//! truncated, elliptical Gaussian peaks (and, for map 3, vertical no-fly cylinders), drawn from
//! a fixed seed per map by rejection so that every query point of Tables 8–11 is free with a
//! margin. Nothing is fitted to the paper's path lengths. Voxel `(x, y, z)` is blocked when
//! `z <= surface(x, y)` (the ground layer z = 0 is always blocked) or when it lies in a no-fly
//! cylinder. A grid of another `size` scales the whole scene by `size / 500`.
use super::OccupancyGrid;
use crate::error::Result;
use crate::interrupt::Interrupt;
use crate::invalid;
use crate::memory;
use crate::rng::Rng;

/// Side of the paper's cube, the frame in which maps and query points are defined.
pub const PAPER_SIZE: usize = 500;

/// Tables 8–9: start (10, 10, 1) and goal (440, 380, 50).
pub const SINGLE_TARGET: [[f64; 3]; 2] = [[10.0, 10.0, 1.0], [440.0, 380.0, 50.0]];

/// Tables 10–11: start, two waypoints, destination.
pub const MISSION: [[f64; 3]; 4] = [
    [10.0, 10.0, 50.0],
    [100.0, 150.0, 120.0],
    [100.0, 350.0, 20.0],
    [430.0, 150.0, 50.0],
];

/// Accepted grid sides (a 1000³ grid already takes a gigabyte).
pub const SIZES: std::ops::RangeInclusive<usize> = 16..=1000;

/// One truncated elliptical Gaussian peak (paper frame units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    pub centre: [f64; 2],
    pub height: f64,
    pub sigma: [f64; 2],
    /// Rotation of the ellipse's first axis from +x, radians.
    pub angle: f64,
}

/// Peaks are cut at three standard deviations, so flat ground stays exactly flat.
const CUT: f64 = 9.0;

impl Peak {
    /// Height contribution at `(x, y)`: `h (exp(-m/2) - exp(-4.5)) / (1 - exp(-4.5))` for
    /// Mahalanobis distance² `m < 9`, else 0 (continuous at the cut).
    pub fn at(&self, x: f64, y: f64) -> f64 {
        let (dx, dy) = (x - self.centre[0], y - self.centre[1]);
        let (s, c) = self.angle.sin_cos();
        let u = (dx * c + dy * s) / self.sigma[0];
        let v = (-dx * s + dy * c) / self.sigma[1];
        let m = u * u + v * v;
        if m >= CUT {
            return 0.0;
        }
        let floor = (-CUT / 2.0).exp();
        self.height * ((-m / 2.0).exp() - floor) / (1.0 - floor)
    }
}

/// A vertical no-fly cylinder from the ground up to `top` (paper frame units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoFlyZone {
    pub centre: [f64; 2],
    pub radius: f64,
    pub top: f64,
}

/// How one map is drawn.
struct MapSpec {
    seed: u64,
    peaks: usize,
    /// How many of the peaks are centred on a query route (a random point of the middle 60%
    /// of a random straight leg), so that no query is a trivial straight line.
    on_route: usize,
    height: (f64, f64),
    sigma: (f64, f64),
    zones: usize,
    zone_radius: (f64, f64),
}

/// Map 1: a few broad mountains; map 2: many narrow hills; map 3: medium relief and five no-fly
/// cylinders reaching the top of the cube. Peak heights span the query altitudes (20 to 120)
/// and beyond, so that peaks must be flown around or over; about a quarter of each map's area
/// rises above 50 cells.
const SPECS: [MapSpec; 3] = [
    MapSpec {
        seed: 0x5EED_0001,
        peaks: 8,
        on_route: 3,
        height: (80.0, 260.0),
        sigma: (25.0, 50.0),
        zones: 0,
        zone_radius: (0.0, 0.0),
    },
    MapSpec {
        seed: 0x5EED_0002,
        peaks: 22,
        on_route: 3,
        height: (50.0, 200.0),
        sigma: (12.0, 30.0),
        zones: 0,
        zone_radius: (0.0, 0.0),
    },
    MapSpec {
        seed: 0x5EED_0003,
        peaks: 12,
        on_route: 3,
        height: (60.0, 240.0),
        sigma: (18.0, 40.0),
        zones: 5,
        zone_radius: (20.0, 40.0),
    },
];

/// Highest surface, as a fraction of the cube's height: there is always air above the terrain.
const CEILING: f64 = 0.9;

/// A terrain in the paper frame: peaks and no-fly zones.
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    pub peaks: Vec<Peak>,
    pub no_fly: Vec<NoFlyZone>,
}

impl Terrain {
    /// The paper's map `k` (1, 2 or 3), drawn deterministically from its fixed seed mixed with
    /// `seed` (0 gives the published maps; any other value another draw of the same kind).
    pub fn paper(k: u32, seed: u64) -> Result<Terrain> {
        let spec = usize::try_from(k)
            .ok()
            .and_then(|k| k.checked_sub(1))
            .and_then(|i| SPECS.get(i))
            .ok_or_else(|| invalid!("k: the paper has maps 1, 2 and 3, got {k}"))?;
        let mut rng = Rng::new(spec.seed ^ seed.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let side = PAPER_SIZE as f64;
        let mut terrain = Terrain {
            peaks: Vec::with_capacity(spec.peaks),
            no_fly: Vec::with_capacity(spec.zones),
        };
        for i in 0..spec.peaks {
            let peak = (0..10_000)
                .map(|_| Peak {
                    centre: if i < spec.on_route {
                        route_point(&mut rng)
                    } else {
                        [rng.range(0.0, side), rng.range(0.0, side)]
                    },
                    height: rng.range(spec.height.0, spec.height.1),
                    sigma: [
                        rng.range(spec.sigma.0, spec.sigma.1),
                        rng.range(spec.sigma.0, spec.sigma.1),
                    ],
                    angle: rng.range(0.0, std::f64::consts::PI),
                })
                .find(|p| terrain.keeps_queries_free_with(Some(p)))
                .ok_or_else(|| invalid!("map {k}: cannot place peak {i}"))?;
            terrain.peaks.push(peak);
        }
        for i in 0..spec.zones {
            let zone = (0..10_000)
                .map(|_| NoFlyZone {
                    centre: [
                        rng.range(0.15 * side, 0.85 * side),
                        rng.range(0.15 * side, 0.85 * side),
                    ],
                    radius: rng.range(spec.zone_radius.0, spec.zone_radius.1),
                    top: side,
                })
                .find(|z| {
                    queries().all(|q| {
                        let d = (q[0] - z.centre[0]).hypot(q[1] - z.centre[1]);
                        d > z.radius + QUERY_MARGIN
                    })
                })
                .ok_or_else(|| invalid!("map {k}: cannot place no-fly zone {i}"))?;
            terrain.no_fly.push(zone);
        }
        Ok(terrain)
    }

    /// Surface height at `(x, y)` in the paper frame: the sum of the peaks, capped below the top.
    pub fn surface(&self, x: f64, y: f64) -> f64 {
        let h: f64 = self.peaks.iter().map(|p| p.at(x, y)).sum();
        h.min(CEILING * PAPER_SIZE as f64)
    }

    /// Whether every query point keeps its clearance with `extra` added: the surface within
    /// `QUERY_MARGIN` of the point stays below 60% of its altitude.
    fn keeps_queries_free_with(&self, extra: Option<&Peak>) -> bool {
        queries().all(|q| {
            disk(q, QUERY_MARGIN).all(|(x, y)| {
                let h = self.surface(x, y) + extra.map_or(0.0, |p| p.at(x, y));
                h <= 0.6 * q[2]
            })
        })
    }

    /// Surface heights of a `size`-sided grid, row-major `[x, y]`, in that grid's cells.
    pub fn surface_grid(&self, size: usize, stop: &Interrupt) -> Result<Vec<f64>> {
        let s = scale(size)?;
        let mut out = memory::with_capacity("terrain surface", size * size)?;
        for i in 0..size {
            stop.check()?;
            for j in 0..size {
                out.push(s * self.surface(i as f64 / s, j as f64 / s));
            }
        }
        Ok(out)
    }

    /// The `size`³ voxel grid; `no_fly` adds the no-fly cylinders.
    pub fn build(&self, size: usize, no_fly: bool, stop: &Interrupt) -> Result<OccupancyGrid> {
        let s = scale(size)?;
        let surface = self.surface_grid(size, stop)?;
        // Every column is blocked on one interval from the ground up: z <= tops[column].
        let mut tops = memory::collect(
            "terrain columns",
            surface.len(),
            surface.iter().map(|h| h.floor() as i64),
        )?;
        drop(surface);
        if no_fly {
            for z in &self.no_fly {
                let top = (s * z.top).floor() as i64;
                for i in 0..size {
                    stop.check()?;
                    for j in 0..size {
                        let (x, y) = (i as f64 / s, j as f64 / s);
                        if (x - z.centre[0]).hypot(y - z.centre[1]) <= z.radius {
                            let t = &mut tops[i * size + j];
                            *t = (*t).max(top);
                        }
                    }
                }
            }
        }
        let grid = OccupancyGrid::from_blocked(
            &[size, size, size],
            Columns {
                tops: &tops,
                nz: size,
                col: 0,
                z: 0,
                stop,
            },
        );
        // A stop ends the columns early, which `from_blocked` reports as missing cells.
        stop.check()?;
        grid
    }
}

/// Horizontal clearance kept around every query point, paper frame units.
const QUERY_MARGIN: f64 = 12.0;

fn queries() -> impl Iterator<Item = [f64; 3]> {
    SINGLE_TARGET.into_iter().chain(MISSION)
}

/// The straight legs of the queries: the single target's, then the mission's.
fn legs() -> [[[f64; 3]; 2]; 4] {
    [
        SINGLE_TARGET,
        [MISSION[0], MISSION[1]],
        [MISSION[1], MISSION[2]],
        [MISSION[2], MISSION[3]],
    ]
}

/// A random point (x, y) of the middle 60% of a random leg.
fn route_point(rng: &mut Rng) -> [f64; 2] {
    let all = legs();
    let leg = all[((rng.uniform() * all.len() as f64) as usize).min(all.len() - 1)];
    let t = rng.range(0.2, 0.8);
    std::array::from_fn(|k| leg[0][k] + t * (leg[1][k] - leg[0][k]))
}

/// Sample points of the disk of radius `r` around `q`'s (x, y): centre, and rings of 8.
fn disk(q: [f64; 3], r: f64) -> impl Iterator<Item = (f64, f64)> {
    std::iter::once((q[0], q[1])).chain((1..=3).flat_map(move |ring| {
        let rr = r * ring as f64 / 3.0;
        (0..8).map(move |a| {
            let t = a as f64 * std::f64::consts::FRAC_PI_4;
            (q[0] + rr * t.cos(), q[1] + rr * t.sin())
        })
    }))
}

fn scale(size: usize) -> Result<f64> {
    if !SIZES.contains(&size) {
        return Err(invalid!(
            "size: must be an integer from {} to {} cells per axis, got {size}",
            SIZES.start(),
            SIZES.end()
        ));
    }
    Ok(size as f64 / PAPER_SIZE as f64)
}

/// A paper-frame point on a `size`-sided grid: coordinates scaled and rounded, altitude at
/// least 1 (just above the ground layer), everything inside the grid.
pub fn scaled_point(p: [f64; 3], size: usize) -> Result<[i64; 3]> {
    let s = scale(size)?;
    let hi = size as i64 - 1;
    let c = |v: f64, lo: i64| ((v * s).round() as i64).clamp(lo, hi);
    Ok([c(p[0], 0), c(p[1], 0), c(p[2], 1)])
}

/// Blocked flags in `[x, y, z]` order from per-column tops; they end early once `stop` says so.
struct Columns<'a> {
    tops: &'a [i64],
    nz: usize,
    col: usize,
    z: usize,
    stop: &'a Interrupt<'a>,
}

impl Iterator for Columns<'_> {
    type Item = bool;

    #[inline]
    fn next(&mut self) -> Option<bool> {
        let top = *self.tops.get(self.col)?;
        let blocked = self.z as i64 <= top;
        self.z += 1;
        if self.z == self.nz {
            self.z = 0;
            self.col += 1;
            if self.stop.tick(self.col as u64).is_err() {
                self.col = self.tops.len();
            }
        }
        Some(blocked)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_are_deterministic_and_distinct() {
        let a = Terrain::paper(1, 0).unwrap();
        assert_eq!(a, Terrain::paper(1, 0).unwrap());
        assert_ne!(a, Terrain::paper(2, 0).unwrap());
        assert!(Terrain::paper(3, 0).unwrap().no_fly.len() == 5);
        assert!(Terrain::paper(0, 0).is_err() && Terrain::paper(4, 0).is_err());
        assert_ne!(a, Terrain::paper(1, 1).unwrap());
        assert_eq!(Terrain::paper(1, 7).unwrap(), Terrain::paper(1, 7).unwrap());
    }

    #[test]
    fn query_points_are_free_on_reduced_grids() {
        for k in 1..=3 {
            let t = Terrain::paper(k, 0).unwrap();
            for size in [40, 100] {
                let g = t.build(size, true, &Interrupt::never()).unwrap();
                assert_eq!(g.shape(), &[size, size, size]);
                for q in queries() {
                    let p = scaled_point(q, size).unwrap();
                    assert!(!g.is_blocked(p), "map {k} size {size}: {p:?} blocked");
                }
                // The ground is blocked everywhere, the top layer nowhere.
                assert!(g.is_blocked([size as i64 / 2, 3, 0]));
                assert!(!g.is_blocked([size as i64 / 2, 3, size as i64 - 1]));
            }
        }
        assert!(scaled_point([1.0; 3], 8).is_err());
    }

    #[test]
    fn no_fly_zones_block_columns() {
        let t = Terrain::paper(3, 0).unwrap();
        let (with, without) = (
            t.build(50, true, &Interrupt::never()).unwrap(),
            t.build(50, false, &Interrupt::never()).unwrap(),
        );
        assert!(with.blocked_count() > without.blocked_count());
        let z = t.no_fly[0];
        let c = [
            (z.centre[0] * 0.1).round() as i64,
            (z.centre[1] * 0.1).round() as i64,
        ];
        assert!(with.is_blocked([c[0], c[1], 49]));
    }
}
