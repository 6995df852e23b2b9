//! Exact Euclidean distance transform (Felzenszwalb & Huttenlocher, separable lower envelope of
//! parabolas), computed once per grid. Used for clearance: inflation and repulsive fields.
use super::OccupancyGrid;
use crate::error::Result;
use crate::interrupt::Interrupt;
use crate::invalid;
use crate::memory;

/// Squared Euclidean distance (cell units, centre to centre) from every cell to the nearest
/// blocked cell, row-major over the logical shape. Blocked cells are 0; cells outside the grid
/// are not obstacles. With no blocked cell at all every entry is `f32::INFINITY`.
pub fn squared_distance_to_obstacles(grid: &OccupancyGrid, stop: &Interrupt) -> Result<Vec<f32>> {
    let dims = grid.dims();
    let flags = grid.blocked_flags()?;
    let mut d = memory::collect(
        "distance transform",
        flags.len(),
        flags.iter().map(|&b| if b { 0.0 } else { f64::INFINITY }),
    )?;
    drop(flags);
    let strides = [dims[1] * dims[2], dims[2], 1];
    let longest = *dims.iter().max().unwrap_or(&1);
    let mut line = vec![0.0f64; longest];
    let mut out = vec![0.0f64; longest];
    let mut env = Envelope::new(longest);
    for axis in 0..grid.ndim() {
        let n = dims[axis];
        if n == 1 {
            continue;
        }
        let (a, b) = other_axes(axis);
        for i in 0..dims[a] {
            stop.check()?;
            for j in 0..dims[b] {
                let base = i * strides[a] + j * strides[b];
                for k in 0..n {
                    line[k] = d[base + k * strides[axis]];
                }
                env.transform(&line[..n], &mut out[..n]);
                for k in 0..n {
                    d[base + k * strides[axis]] = out[k];
                }
            }
        }
    }
    memory::collect("distances", d.len(), d.iter().map(|&v| v as f32))
}

/// A grid whose obstacles are grown by `radius` cells: a cell is blocked when the centre of some
/// blocked cell lies within Euclidean distance `radius` of its centre (`radius = 0` copies).
pub fn inflate(grid: &OccupancyGrid, radius: f64, stop: &Interrupt) -> Result<OccupancyGrid> {
    if !radius.is_finite() || radius < 0.0 {
        return Err(invalid!(
            "radius: must be a finite number >= 0 (cells), got {radius}"
        ));
    }
    // Squared distances are whole numbers, exact in f32. Comparing the correctly rounded distance
    // with the radius (not d^2 with a rounded radius^2) makes radius = sqrt(k) include distance
    // sqrt(k); an obstacle-free grid's infinite distances are never within reach.
    let d = squared_distance_to_obstacles(grid, stop)?;
    OccupancyGrid::from_blocked(
        grid.shape(),
        d.into_iter()
            .map(|v| v.is_finite() && f64::from(v).sqrt() <= radius),
    )
}

fn other_axes(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// Reusable buffers of the 1D lower-envelope transform.
struct Envelope {
    v: Vec<usize>,
    z: Vec<f64>,
}

impl Envelope {
    fn new(n: usize) -> Self {
        Self {
            v: vec![0; n],
            z: vec![0.0; n + 1],
        }
    }

    /// out[q] = min_p (q - p)^2 + f[p].
    fn transform(&mut self, f: &[f64], out: &mut [f64]) {
        let n = f.len();
        let Some(first) = f.iter().position(|v| v.is_finite()) else {
            out.fill(f64::INFINITY);
            return;
        };
        let (v, z) = (&mut self.v, &mut self.z);
        let mut k = 0usize;
        v[0] = first;
        z[0] = f64::NEG_INFINITY;
        z[1] = f64::INFINITY;
        for q in first + 1..n {
            if !f[q].is_finite() {
                continue;
            }
            let qf = q as f64;
            let mut s;
            loop {
                let p = v[k] as f64;
                s = ((f[q] + qf * qf) - (f[v[k]] + p * p)) / (2.0 * (qf - p));
                // z[0] is -inf, so k never drops below 0.
                if s > z[k] {
                    break;
                }
                k -= 1;
            }
            k += 1;
            v[k] = q;
            z[k] = s;
            z[k + 1] = f64::INFINITY;
        }
        let mut k = 0usize;
        for (q, o) in out.iter_mut().enumerate() {
            let qf = q as f64;
            while z[k + 1] < qf {
                k += 1;
            }
            let p = v[k] as f64;
            *o = (qf - p) * (qf - p) + f[v[k]];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(grid: &OccupancyGrid) -> Vec<f32> {
        let flags = grid.blocked_flags().unwrap();
        let [_, ny, nz] = grid.dims();
        let coord = |i: usize| [i / (ny * nz), (i / nz) % ny, i % nz];
        (0..flags.len())
            .map(|i| {
                let a = coord(i);
                (0..flags.len())
                    .filter(|&j| flags[j])
                    .map(|j| {
                        let b = coord(j);
                        (0..3)
                            .map(|k| (a[k] as f64 - b[k] as f64).powi(2))
                            .sum::<f64>() as f32
                    })
                    .fold(f32::INFINITY, f32::min)
            })
            .collect()
    }

    #[test]
    fn matches_brute_force_2d_and_3d() {
        let mut seed = 12345u64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % 100
        };
        for shape in [vec![7usize, 5], vec![4, 6, 5], vec![1, 9], vec![3, 1, 4]] {
            let n: usize = shape.iter().product();
            let flags: Vec<bool> = (0..n).map(|_| rnd() < 15).collect();
            let g = OccupancyGrid::from_blocked(&shape, flags).unwrap();
            assert_eq!(
                squared_distance_to_obstacles(&g, &Interrupt::never()).unwrap(),
                brute(&g),
                "shape {shape:?}"
            );
        }
    }

    #[test]
    fn inflation_grows_by_radius() {
        let mut flags = vec![false; 81];
        flags[4 * 9 + 4] = true;
        let g = OccupancyGrid::from_blocked(&[9, 9], flags).unwrap();
        let big = inflate(&g, 2.0, &Interrupt::never()).unwrap();
        assert!(big.is_blocked([4, 6, 0]));
        assert!(!big.is_blocked([6, 6, 0]));
        assert!(big.is_blocked([5, 5, 0]));
        assert_eq!(big.blocked_count(), 13);
        assert_eq!(
            inflate(&g, 1.999_999_999, &Interrupt::never())
                .unwrap()
                .blocked_count(),
            9
        );
        assert_eq!(
            inflate(&g, 5f64.sqrt(), &Interrupt::never())
                .unwrap()
                .blocked_count(),
            21
        );
        assert_eq!(
            inflate(&g, 0.3 / 0.1, &Interrupt::never())
                .unwrap()
                .blocked_count(),
            25
        );
        assert_eq!(
            inflate(
                &OccupancyGrid::empty(&[4, 4]).unwrap(),
                1e200,
                &Interrupt::never()
            )
            .unwrap()
            .blocked_count(),
            0
        );
        assert!(inflate(&g, -1.0, &Interrupt::never()).is_err());
        assert!(inflate(&g, f64::NAN, &Interrupt::never()).is_err());
    }
}
