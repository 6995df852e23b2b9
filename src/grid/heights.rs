//! Heights in 3D (issue 9, item 3): a minimum height above the ground below and a ceiling, as a
//! derived occupancy grid, so that every planner and stage that keeps off blocked cubes (and with
//! `radius` keeps `radius` from them) keeps the heights too.
//!
//! Voxel `(x, y, z)` of the derived grid is blocked if it is blocked, or a blocked voxel lies in
//! its column within `k = ceil(min_agl)` below it (`z - k <= z' < z`), or `z > floor(ceiling - 0.5)`.
//! Why it holds on the continuous path: a path that never touches a blocked cube of the derived
//! grid (no corner cutting) lies, at every point p, in the closed cube of a free derived voxel
//! `(x, y, z)` of p's column, so `p_z >= z - 0.5`; that voxel being free, the highest original
//! blocked voxel `z'` below it has `z' <= z - k - 1`, whose top face `z' + 0.5 <= z - k - 0.5`,
//! so the height above it is `>= k >= min_agl`. Likewise `z <= floor(ceiling - 0.5)` gives
//! `p_z <= floor(ceiling - 0.5) + 0.5 <= ceiling`.
use super::OccupancyGrid;
use crate::error::Result;
use crate::interrupt::Interrupt;
use crate::invalid;
use crate::memory;

/// Checks `min_agl` and `ceiling` (cells) against `grid`: finite, `0 <= min_agl <= ceiling`,
/// `ceiling` within the grid's height (at most its top face `nz - 0.5`), and a 3D grid.
pub fn check_heights(grid: &OccupancyGrid, min_agl: f64, ceiling: Option<f64>) -> Result<()> {
    if !min_agl.is_finite() || min_agl < 0.0 {
        return Err(invalid!(
            "min_agl: must be a finite number >= 0 (cells above the blocked voxel below), got {min_agl}"
        ));
    }
    if let Some(c) = ceiling {
        if !c.is_finite() {
            return Err(invalid!(
                "ceiling: must be a finite number (the path's highest z, cells) or None, got {c}"
            ));
        }
        if min_agl > c {
            return Err(invalid!(
                "min_agl ({min_agl}) > ceiling ({c}): no height satisfies both; accepted: min_agl <= ceiling"
            ));
        }
    }
    if grid.ndim() != 3 && (min_agl != 0.0 || ceiling.is_some()) {
        return Err(invalid!(
            "min_agl/ceiling: heights need a 3D grid [x, y, z], got a 2D grid"
        ));
    }
    if let Some(c) = ceiling {
        let top = grid.dims()[2] as f64 - 0.5;
        if c > top {
            return Err(invalid!(
                "ceiling: must lie within the grid, at most its top face z = {top}, got {c}"
            ));
        }
    }
    Ok(())
}

/// The derived grid of the module doc: blocked below `min_agl` above the ground and above
/// `ceiling`; the grid itself when `min_agl == 0` and there is no ceiling.
///
/// ```
/// use _core::grid::{heights::with_heights, OccupancyGrid};
/// use _core::Interrupt;
/// // One column of 6 voxels, ground at z = 0.
/// let g = OccupancyGrid::from_blocked(&[1, 1, 6], [true, false, false, false, false, false]).unwrap();
/// let d = with_heights(&g, 1.5, Some(4.0), &Interrupt::never()).unwrap();
/// let free: Vec<bool> = (0..6).map(|z| !d.is_blocked([0, 0, z])).collect();
/// assert_eq!(free, [false, false, false, true, false, false]);
/// ```
pub fn with_heights(
    grid: &OccupancyGrid,
    min_agl: f64,
    ceiling: Option<f64>,
    stop: &Interrupt,
) -> Result<OccupancyGrid> {
    check_heights(grid, min_agl, ceiling)?;
    if min_agl == 0.0 && ceiling.is_none() {
        return Ok(grid.clone());
    }
    let k = min_agl.ceil() as i64;
    let top = ceiling.map(|c| (c - 0.5).floor() as i64);
    let [nx, ny, nz] = grid.dims();
    let mut flags = memory::with_capacity("heights", grid.cell_count())?;
    for x in 0..nx {
        stop.check()?;
        for y in 0..ny {
            let mut last: Option<i64> = None;
            for z in 0..nz as i64 {
                let blocked = grid.is_blocked([x as i64, y as i64, z]);
                let low = last.is_some_and(|zb| z - zb <= k);
                let high = top.is_some_and(|t| z > t);
                flags.push(blocked || low || high);
                if blocked {
                    last = Some(z);
                }
            }
        }
    }
    OccupancyGrid::from_blocked(grid.shape(), flags)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn column(blocked: &[bool]) -> OccupancyGrid {
        OccupancyGrid::from_blocked(&[1, 1, blocked.len()], blocked.iter().copied()).unwrap()
    }

    fn free(g: &OccupancyGrid) -> Vec<bool> {
        (0..g.dims()[2] as i64)
            .map(|z| !g.is_blocked([0, 0, z]))
            .collect()
    }

    #[test]
    fn min_agl_blocks_k_voxels_above_every_blocked_voxel() {
        let g = column(&[true, false, false, true, false, false, false]);
        let d = with_heights(&g, 1.0, None, &Interrupt::never()).unwrap();
        assert_eq!(free(&d), [false, false, true, false, false, true, true]);
        // A fractional min_agl rounds up: 1.2 needs two voxels.
        let d = with_heights(&g, 1.2, None, &Interrupt::never()).unwrap();
        assert_eq!(free(&d), [false, false, false, false, false, false, true]);
    }

    #[test]
    fn ceiling_blocks_every_voxel_above_it() {
        let g = column(&[false; 6]);
        // floor(3.4 - 0.5) = 2: z = 2's top face 2.5 <= 3.4, z = 3's is 3.5 > 3.4.
        assert_eq!(
            free(&with_heights(&g, 0.0, Some(3.4), &Interrupt::never()).unwrap()),
            [true, true, true, false, false, false]
        );
        assert_eq!(
            free(&with_heights(&g, 0.0, Some(3.5), &Interrupt::never()).unwrap()),
            [true, true, true, true, false, false]
        );
    }

    #[test]
    fn no_heights_is_the_grid_itself() {
        let g = column(&[true, false, true, false]);
        assert_eq!(
            free(&with_heights(&g, 0.0, None, &Interrupt::never()).unwrap()),
            free(&g)
        );
    }

    #[test]
    fn bad_heights_are_errors_naming_them() {
        let g = column(&[false; 4]);
        let msg = |r: Result<OccupancyGrid>| r.unwrap_err().to_string();
        assert!(msg(with_heights(&g, -1.0, None, &Interrupt::never())).contains("min_agl"));
        assert!(msg(with_heights(&g, f64::NAN, None, &Interrupt::never())).contains("min_agl"));
        assert!(msg(with_heights(
            &g,
            0.0,
            Some(f64::INFINITY),
            &Interrupt::never()
        ))
        .contains("ceiling"));
        let both = msg(with_heights(&g, 2.0, Some(1.0), &Interrupt::never()));
        assert!(both.contains("min_agl") && both.contains("ceiling"));
        assert!(
            msg(with_heights(&g, 0.0, Some(3.6), &Interrupt::never())).contains("within the grid")
        );
        let flat = OccupancyGrid::empty(&[3, 3]).unwrap();
        assert!(msg(with_heights(&flat, 1.0, None, &Interrupt::never())).contains("3D"));
        assert!(with_heights(&flat, 0.0, None, &Interrupt::never()).is_ok());
    }
}
