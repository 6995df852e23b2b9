//! Method 2's three-stage polyline optimisation of the global path (paper: "remove intermediate
//! nodes closer than a safety distance threshold d, keeping only essential turning points;
//! select samples along the path at fixed intervals r, check collision for each sample, and
//! adjust the node position if necessary; reverse the path from the goal to the start and
//! repeat the simplification").
//!
//! Clearance of a point or segment is its exact distance to the nearest blocked cell's square
//! ([`ObstacleDistance`]), capped at the target clearance c: values at or above c all count as
//! "clear". Every change the stages make replaces a few consecutive segments and is accepted
//! only if (docs/interpretation.md, method 2, gives the full algorithm):
//! - each new segment passes `line_of_sight` with the corner rule (no blocked square touched,
//!   nothing outside the grid);
//! - stages 1 and 3 (shortcuts): the new segment's capped clearance is at least the smallest of
//!   the segments it replaces, and it is no longer than them (triangle inequality);
//! - stage 2 (moving or inserting a node): no segment's capped clearance drops, the worst one
//!   of the changed stretch strictly rises, and the whole path stays no longer than the input.
//!
//! With a vehicle radius r > 0 ([`polyline_optimise_radius`]) the segment test is instead the
//! exact clearance (`grid::clearance::segment_clearance`, border included) >= r, for the input
//! and for every new segment, so the output keeps r along its whole continuous polyline; r = 0
//! is the line-of-sight test above, unchanged.
//!
//! Hence the output touches no blocked cell, is never longer than the input, and its capped
//! clearance min(c, clearance) is nowhere below the input's: wherever the input keeps c, so does
//! the output; where the input comes closer, stage 2 pushes nodes outward when a position
//! within reach keeps the other rules.
use crate::error::{positive, Result};
use crate::grid::clearance::SegmentTest;
use crate::grid::line_of_sight::line_of_sight;
use crate::grid::{ObstacleDistance, OccupancyGrid, Point};
use crate::interrupt::Interrupt;
use crate::invalid;
use crate::path::prune_floyd::checked_path;

/// Tolerance of clearance comparisons (cells).
const EPS: f64 = 1e-9;
/// Relative tolerance of the straight-run test (|u x v| <= TOL |u| |v|).
const STRAIGHT_TOL: f64 = 1e-12;
/// Most samples stage 2 may take along the path (length / sample_interval) or along one push
/// (clearance / sample_interval + 1).
pub const MAX_SAMPLES: f64 = 1e7;

/// Parameters of the three stages (cells). The paper gives none of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolylineOptions {
    /// Stage 1 and 3: a node closer than this to the last kept node is dropped when the
    /// shortcut past it is admissible.
    pub safety_distance: f64,
    /// Stage 2: spacing of the samples along each segment and of the pushes; a path may take
    /// at most [`MAX_SAMPLES`] of them (see [`PolylineOptions::check_samples`]).
    pub sample_interval: f64,
    /// Target clearance c from blocked cells.
    pub clearance: f64,
}

impl Default for PolylineOptions {
    fn default() -> Self {
        Self {
            safety_distance: 4.0,
            sample_interval: 0.25,
            clearance: 1.0,
        }
    }
}

impl PolylineOptions {
    pub fn validate(&self) -> Result<()> {
        if !(self.safety_distance.is_finite() && self.safety_distance >= 0.0) {
            return Err(invalid!(
                "safety_distance: must be a finite number >= 0 (cells), got {}",
                self.safety_distance
            ));
        }
        positive("sample_interval", self.sample_interval)?;
        if !(self.clearance.is_finite() && self.clearance >= 0.0) {
            return Err(invalid!(
                "clearance: must be a finite number >= 0 (cells), got {}",
                self.clearance
            ));
        }
        Ok(())
    }

    /// Checks that stage 2 on a path of `length` cells takes at most [`MAX_SAMPLES`] samples
    /// along it and per push (none when the target clearance is 0: stage 2 then does nothing).
    pub fn check_samples(&self, length: f64) -> Result<()> {
        let (r, c) = (self.sample_interval, self.clearance);
        if c == 0.0 {
            return Ok(());
        }
        let implied = (length / r).max(c / r + 1.0);
        if implied <= MAX_SAMPLES {
            return Ok(());
        }
        let least = (length / MAX_SAMPLES).max(c / (MAX_SAMPLES - 1.0));
        Err(invalid!(
            "sample_interval: {r} cells on a {length:.3}-cell path with clearance {c} implies \
             {implied:.0} stage-2 samples, above the limit of {MAX_SAMPLES}; accepted: at least \
             {least:.3e} cells"
        ))
    }
}

/// The path after each stage; `third` is the result.
#[derive(Debug, Clone, PartialEq)]
pub struct PolylineStages {
    pub first: Vec<[f64; 3]>,
    pub second: Vec<[f64; 3]>,
    pub third: Vec<[f64; 3]>,
}

/// Optimises a collision-free 2D polyline (points `[x, y, 0]`, cell units) in three stages.
///
/// The input must start and end where the output should, and each of its segments must pass
/// `line_of_sight` with the corner rule (a grid path without corner cutting does); otherwise
/// the error names the first segment that fails.
///
/// ```
/// use _core::grid::OccupancyGrid;
/// use _core::path::polyline::{polyline_optimise, PolylineOptions};
/// let grid = OccupancyGrid::empty(&[5, 5]).unwrap();
/// let path = [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [2.0, 1.0, 0.0], [3.0, 2.0, 0.0], [4.0, 2.0, 0.0]];
/// let out = polyline_optimise(&grid, &path, &PolylineOptions::default()).unwrap();
/// assert_eq!(out.third, vec![path[0], path[4]]);
/// ```
pub fn polyline_optimise(
    grid: &OccupancyGrid,
    path: &[[f64; 3]],
    options: &PolylineOptions,
) -> Result<PolylineStages> {
    polyline_optimise_radius(grid, path, options, 0.0, &Interrupt::never())
}

/// [`polyline_optimise`] for a vehicle of `radius` cells (finite, >= 0; the error names
/// `radius`): every input segment must keep exact clearance >= radius from the blocked squares
/// and the grid's outside (a path of `search::RadiusGrid` does), and every segment the stages
/// make keeps it. `radius = 0` is [`polyline_optimise`]. `stop` is polled between the stages
/// and during the repair.
///
/// ```
/// use _core::grid::{clearance::path_clearance, OccupancyGrid};
/// use _core::path::polyline::{polyline_optimise_radius, PolylineOptions};
/// use _core::Interrupt;
/// let never = Interrupt::never();
/// let grid = OccupancyGrid::from_blocked(&[7, 7], (0..49).map(|i| i == 24)).unwrap();
/// // Around the centre block (3, 3) at distance 1.5, and 1.5 inside the border.
/// let path = [[1.0, 1.0, 0.0], [1.0, 5.0, 0.0], [5.0, 5.0, 0.0]];
/// let out = polyline_optimise_radius(&grid, &path, &PolylineOptions::default(), 1.0, &never);
/// assert!(path_clearance(&grid, &out.unwrap().third, &never).unwrap() >= 1.0 - 1e-9);
/// assert!(polyline_optimise_radius(&grid, &path, &PolylineOptions::default(), 1.6, &never).is_err());
/// ```
pub fn polyline_optimise_radius(
    grid: &OccupancyGrid,
    path: &[[f64; 3]],
    options: &PolylineOptions,
    radius: f64,
    stop: &Interrupt,
) -> Result<PolylineStages> {
    options.validate()?;
    let test = SegmentTest::new(radius, false)?;
    let field = ObstacleDistance::new(grid, stop)?;
    let pts: Vec<Point> = checked_path(grid, "path", path)?
        .into_iter()
        .map(|p| Point::new(p[0], p[1]))
        .collect();
    for (i, w) in pts.windows(2).enumerate() {
        if !segment_passes(grid, test, w[0], w[1]) {
            let what = if radius > 0.0 {
                format!("comes closer than radius {radius} to a blocked cell or the border")
            } else {
                "touches a blocked cell or leaves the grid".to_string()
            };
            return Err(invalid!(
                "path: segment {i} from ({}, {}) to ({}, {}) {what}; the optimisation needs a \
                 collision-free input (a grid path without corner cutting, on the radius's \
                 inflation when radius > 0, is one)",
                w[0].x,
                w[0].y,
                w[1].x,
                w[1].y
            ));
        }
    }
    let budget = length(&pts);
    options.check_samples(budget)?;
    let stages = Stages {
        grid,
        field: &field,
        options,
        test,
        stop,
    };
    let first = stages.simplify(pts);
    stop.check()?;
    let second = stages.repair(first.clone(), budget);
    stop.check()?;
    let mut third = second.clone();
    third.reverse();
    let mut third = stages.simplify(third);
    third.reverse();
    stop.check()?;
    Ok(PolylineStages {
        first: to_array(&first),
        second: to_array(&second),
        third: to_array(&third),
    })
}

/// Whether the segment passes `line_of_sight` with the corner rule.
pub(crate) fn segment_free(grid: &OccupancyGrid, a: Point, b: Point) -> bool {
    line_of_sight(grid, [a.x, a.y, 0.0], [b.x, b.y, 0.0], false)
}

/// Whether the 2D segment passes `test`: [`segment_free`] at radius 0, else exact clearance
/// >= the radius.
pub(crate) fn segment_passes(grid: &OccupancyGrid, test: SegmentTest, a: Point, b: Point) -> bool {
    match test {
        SegmentTest::LineOfSight { .. } => segment_free(grid, a, b),
        SegmentTest::Radius(_) => test.passes(grid, [a.x, a.y, 0.0], [b.x, b.y, 0.0], 0.0),
    }
}

fn to_array(pts: &[Point]) -> Vec<[f64; 3]> {
    pts.iter().map(|p| [p.x, p.y, 0.0]).collect()
}

fn length(pts: &[Point]) -> f64 {
    pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

/// The stages' shared context.
struct Stages<'a> {
    grid: &'a OccupancyGrid,
    field: &'a ObstacleDistance<'a>,
    options: &'a PolylineOptions,
    /// The segment test of every new segment (line of sight, or clearance >= the radius).
    test: SegmentTest,
    stop: &'a Interrupt<'a>,
}

impl Stages<'_> {
    fn free(&self, a: Point, b: Point) -> bool {
        segment_passes(self.grid, self.test, a, b)
    }

    /// Capped segment clearance.
    fn clear(&self, a: Point, b: Point) -> f64 {
        self.field.segment_clearance(a, b, self.options.clearance)
    }

    /// Stages 1 and 3. Repeated points and the interior points of straight runs go first (the
    /// polyline is unchanged); then, walking from the first point, a node closer than the
    /// safety distance to the last kept node is dropped when the segment from the kept node to
    /// the node after it is free and at least as clear as the two segments it replaces.
    fn simplify(&self, pts: Vec<Point>) -> Vec<Point> {
        let pts = drop_straight_runs(pts);
        if pts.len() <= 2 {
            return pts;
        }
        let mut out = vec![pts[0]];
        // Clearance of the current segment from the last kept node to pts[i].
        let mut current = self.clear(pts[0], pts[1]);
        for i in 1..pts.len() - 1 {
            let (a, b, next) = (out[out.len() - 1], pts[i], pts[i + 1]);
            if (b - a).norm() < self.options.safety_distance && self.free(a, next) {
                let need = current.min(self.clear(b, next));
                let shortcut = self.clear(a, next);
                if shortcut >= need {
                    current = shortcut;
                    continue;
                }
            }
            out.push(b);
            current = self.clear(b, next);
        }
        out.push(pts[pts.len() - 1]);
        out
    }

    /// Stage 2: samples every `sample_interval` along each segment below the target clearance
    /// locate its worst point; the node there (or a new node at that sample, when it lies
    /// farther than one interval from both ends) is pushed away from its nearest obstacle in
    /// steps of one interval, up to c + one interval. The smallest push that reaches c is taken,
    /// else the one that raises the worst clearance most, if any does (the rules in the module
    /// comment). The first and last points never move. Bounded by 8 n + 64 changes.
    fn repair(&self, mut pts: Vec<Point>, budget: f64) -> Vec<Point> {
        let c = self.options.clearance;
        if pts.len() < 2 || c == 0.0 {
            return pts;
        }
        let ends = (
            self.field.clearance(pts[0], c),
            self.field.clearance(pts[pts.len() - 1], c),
        );
        let mut total = length(&pts);
        let max_changes = 8 * pts.len() + 64;
        let (mut changes, mut i) = (0, 0);
        while i + 1 < pts.len() && changes < max_changes && !self.stop.stopped() {
            let last = pts.len() - 1;
            // A segment at the path's start or goal can be no clearer than that fixed point.
            let mut target = c;
            if i == 0 {
                target = target.min(ends.0);
            }
            if i + 1 == last {
                target = target.min(ends.1);
            }
            if self.clear(pts[i], pts[i + 1]) >= target - EPS {
                i += 1;
                continue;
            }
            if self.adjust(&mut pts, i, &mut total, budget) {
                changes += 1;
            } else {
                i += 1;
            }
        }
        pts
    }

    /// One stage-2 change on segment `i`; whether one was made.
    fn adjust(&self, pts: &mut Vec<Point>, i: usize, total: &mut f64, budget: f64) -> bool {
        let (a, b) = (pts[i], pts[i + 1]);
        let r = self.options.sample_interval;
        let reach = self.options.clearance + r;
        let samples = ((b - a).norm() / r).ceil().max(1.0) as usize;
        let worst = (0..=samples)
            .map(|k| {
                let x = a + (b - a) * (k as f64 / samples as f64);
                (self.field.clearance(x, reach), k, x)
            })
            .min_by(|p, q| p.0.total_cmp(&q.0));
        let Some((_, k, x)) = worst else {
            return false;
        };
        let last = pts.len() - 1;
        let near_a = k == 0 || (x - a).norm() <= r;
        let near_b = k == samples || (x - b).norm() <= r;
        if near_a && i > 0 {
            self.move_node(pts, i, None, total, budget)
        } else if near_b && i + 1 < last {
            self.move_node(pts, i + 1, None, total, budget)
        } else if !near_a && !near_b {
            self.move_node(pts, i + 1, Some(x), total, budget)
        } else {
            false
        }
    }

    /// Pushes node `j` (or, with `insert`, a new node inserted before index `j` at that point)
    /// away from its nearest obstacle if a push within reach is admissible.
    fn move_node(
        &self,
        pts: &mut Vec<Point>,
        j: usize,
        insert: Option<Point>,
        total: &mut f64,
        budget: f64,
    ) -> bool {
        let c = self.options.clearance;
        let r = self.options.sample_interval;
        let (prev, next, node) = match insert {
            Some(x) => (pts[j - 1], pts[j], x),
            None => (pts[j - 1], pts[j + 1], pts[j]),
        };
        let Some((dist, nearest)) = self.field.nearest(node, c + r) else {
            return false;
        };
        if dist <= 0.0 {
            return false;
        }
        let away = (node - nearest) / dist;
        // Clearances (capped) and length of the stretch being replaced, per old segment.
        let (old, old_len) = match insert {
            Some(_) => {
                let cl = self.clear(prev, next);
                ([cl, cl], (next - prev).norm())
            }
            None => (
                [self.clear(prev, node), self.clear(node, next)],
                (node - prev).norm() + (next - node).norm(),
            ),
        };
        let old_worst = old[0].min(old[1]);
        let steps = ((c + r) / r).ceil() as usize;
        let mut best: Option<(f64, Point, f64)> = None;
        for t in 1..=steps {
            let y = node + away * (r * t as f64);
            if !(self.free(prev, y) && self.free(y, next)) {
                continue;
            }
            let new_len = (y - prev).norm() + (next - y).norm();
            if *total - old_len + new_len > budget {
                continue;
            }
            let new = [self.clear(prev, y), self.clear(y, next)];
            let new_worst = new[0].min(new[1]);
            if new[0] < old[0] - EPS || new[1] < old[1] - EPS || new_worst <= old_worst + EPS {
                continue;
            }
            if best.is_none_or(|(w, _, _)| new_worst > w + EPS) {
                best = Some((new_worst, y, new_len));
            }
            if new_worst >= c - EPS {
                break;
            }
        }
        let Some((_, y, new_len)) = best else {
            return false;
        };
        match insert {
            Some(_) => pts.insert(j, y),
            None => pts[j] = y,
        }
        *total += new_len - old_len;
        true
    }
}

/// Drops repeated points and the interior points of straight runs (same direction on both
/// sides), which leaves the polyline itself unchanged.
fn drop_straight_runs(pts: Vec<Point>) -> Vec<Point> {
    let mut out: Vec<Point> = Vec::with_capacity(pts.len());
    for p in pts {
        if out.last() == Some(&p) {
            continue;
        }
        if out.len() >= 2 {
            let (a, b) = (out[out.len() - 2], out[out.len() - 1]);
            let (u, v) = (b - a, p - b);
            let cross = u.x * v.y - u.y * v.x;
            if u.dot(&v) > 0.0 && cross.abs() <= STRAIGHT_TOL * u.norm() * v.norm() {
                out.pop();
            }
        }
        out.push(p);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn grid_from(n: usize, flags: Vec<bool>) -> OccupancyGrid {
        OccupancyGrid::from_blocked(&[n, n], flags).unwrap()
    }

    fn astar_path(grid: &OccupancyGrid, s: [i64; 2], g: [i64; 2]) -> Option<Vec<[f64; 3]>> {
        let mut ws = crate::search::Workspace::default();
        let out = crate::search::astar(
            grid,
            &s,
            &g,
            &crate::search::SearchOptions::default(),
            &mut ws,
            &Interrupt::never(),
        )
        .ok()?;
        (out.status == crate::search::SearchStatus::Found).then(|| {
            out.path
                .iter()
                .map(|p| [p[0] as f64, p[1] as f64, 0.0])
                .collect()
        })
    }

    fn pts(path: &[[f64; 3]]) -> Vec<Point> {
        path.iter().map(|p| Point::new(p[0], p[1])).collect()
    }

    fn min_clear(field: &ObstacleDistance, path: &[[f64; 3]], cap: f64) -> f64 {
        let p = pts(path);
        p.windows(2)
            .map(|w| field.segment_clearance(w[0], w[1], cap))
            .fold(cap, f64::min)
    }

    #[test]
    fn pushes_a_wall_hugging_path_to_the_clearance() {
        // A wall along y = 3 from x = 2 to 9; A* from (0, 4) to (11, 4) hugs it.
        let n = 12;
        let mut flags = vec![false; n * n];
        for x in 2..10 {
            flags[x * n + 3] = true;
        }
        // A bump forces a detour, so the input has slack to spend on clearance.
        flags[6 * n + 4] = true;
        let g = grid_from(n, flags);
        let path = astar_path(&g, [0, 4], [11, 4]).unwrap();
        let field = ObstacleDistance::new(&g, &Interrupt::never()).unwrap();
        let before = min_clear(&field, &path, 1.0);
        let out = polyline_optimise(&g, &path, &PolylineOptions::default()).unwrap();
        let after = min_clear(&field, &out.third, 1.0);
        assert!(before < 1.0 && after > before, "{before} -> {after}");
        assert!(length(&pts(&out.third)) <= length(&pts(&path)) + 1e-9);
    }

    #[test]
    fn rejects_colliding_input() {
        let mut flags = vec![false; 25];
        flags[2 * 5 + 2] = true;
        let g = grid_from(5, flags);
        let bad = [[0.0, 2.0, 0.0], [4.0, 2.0, 0.0]];
        let err = polyline_optimise(&g, &bad, &PolylineOptions::default()).unwrap_err();
        assert!(err.to_string().contains("segment 0"));
        let opts = PolylineOptions {
            sample_interval: 0.0,
            ..PolylineOptions::default()
        };
        assert!(polyline_optimise(&g, &bad, &opts).is_err());
        let one = [[1.0, 1.0, 0.0]];
        let out = polyline_optimise(&g, &one, &PolylineOptions::default()).unwrap();
        assert_eq!(out.third, one.to_vec());
    }

    #[test]
    fn a_tiny_sample_interval_is_an_error_naming_it() {
        let g = OccupancyGrid::empty(&[20, 20]).unwrap();
        let path = [[0.0, 0.0, 0.0], [19.0, 0.0, 0.0], [19.0, 19.0, 0.0]];
        let tiny = PolylineOptions {
            sample_interval: 1e-6,
            ..PolylineOptions::default()
        };
        let e = polyline_optimise(&g, &path, &tiny).unwrap_err().to_string();
        assert!(
            e.starts_with("sample_interval: 0.000001 cells on a 38.000-cell path")
                && e.contains("38000000 stage-2 samples")
                && e.contains("limit of 10000000")
                && e.contains("at least 3.800e-6 cells"),
            "{e}"
        );
        // The push count alone: a large clearance over a short path.
        let push = PolylineOptions {
            sample_interval: 1e-6,
            clearance: 100.0,
            ..PolylineOptions::default()
        };
        assert!(push.check_samples(1.0).is_err());
        // At the limit, and with no clearance target (stage 2 samples nothing), it is accepted.
        let edge = PolylineOptions {
            sample_interval: 38.0 / MAX_SAMPLES,
            ..PolylineOptions::default()
        };
        assert!(edge.check_samples(38.0).is_ok());
        let off = PolylineOptions {
            clearance: 0.0,
            ..tiny
        };
        assert!(polyline_optimise(&g, &path, &off).is_ok());
    }

    #[test]
    fn a_radius_rejects_a_close_input_and_keeps_the_clearance() {
        // A block at (3, 3) of a 7 x 7 grid; x = 2 passes 0.5 from it.
        let g = grid_from(7, (0..49).map(|i| i == 24).collect());
        let close = [[2.0, 1.0, 0.0], [2.0, 5.0, 0.0]];
        let opts = PolylineOptions::default();
        assert!(polyline_optimise_radius(&g, &close, &opts, 0.5, &Interrupt::never()).is_ok());
        let e = polyline_optimise_radius(&g, &close, &opts, 0.6, &Interrupt::never())
            .unwrap_err()
            .to_string();
        assert!(e.contains("segment 0") && e.contains("radius 0.6"), "{e}");
        let e = polyline_optimise_radius(&g, &close, &opts, -1.0, &Interrupt::never()).unwrap_err();
        assert!(e.to_string().starts_with("radius:"), "{e}");
        // Radius 0 is the line-of-sight version exactly.
        let path = astar_path(&g, [0, 0], [6, 6]).unwrap();
        assert_eq!(
            polyline_optimise_radius(&g, &path, &opts, 0.0, &Interrupt::never()).unwrap(),
            polyline_optimise(&g, &path, &opts).unwrap()
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Property: from a path of the radius's A*, every stage keeps exact clearance >= the
        /// radius (border included), keeps the end points and is never longer.
        #[test]
        fn every_stage_keeps_the_radius(
            flags in proptest::collection::vec(proptest::bool::weighted(0.12), 16 * 16),
            radius in prop::sample::select(vec![0.5, 1.0, 1.5]),
            d in 0.0f64..8.0,
            c in 0.0f64..2.0,
        ) {
            use crate::grid::clearance::path_clearance;
            use crate::search::{RadiusGrid, SearchOptions, SearchStatus, Workspace};
            let n = 16;
            let g = grid_from(n, flags);
            let rg = RadiusGrid::new(&g, radius, false, &Interrupt::never()).unwrap();
            let (s, t) = ([2i64, 2], [13i64, 13]);
            prop_assume!(!rg.planning().is_blocked([2, 2, 0]) && !rg.planning().is_blocked([13, 13, 0]));
            let out = rg.astar(&s, &t, &SearchOptions::default(), &mut Workspace::default(), &Interrupt::never()).unwrap();
            prop_assume!(out.status == SearchStatus::Found);
            let path: Vec<[f64; 3]> = out.path.iter().map(|p| [p[0] as f64, p[1] as f64, 0.0]).collect();
            let opts = PolylineOptions { safety_distance: d, sample_interval: 0.25, clearance: c };
            let stages = polyline_optimise_radius(&g, &path, &opts, radius, &Interrupt::never()).unwrap();
            for stage in [&stages.first, &stages.second, &stages.third] {
                prop_assert_eq!(stage[0], path[0]);
                prop_assert_eq!(stage[stage.len() - 1], path[path.len() - 1]);
                let clear = path_clearance(&g, stage, &Interrupt::never()).unwrap();
                prop_assert!(clear >= radius - 1e-9, "{} < {}", clear, radius);
                prop_assert!(length(&pts(stage)) <= length(&pts(&path)) + 1e-9);
            }
        }

        #[test]
        fn guarantees_on_random_maps(
            flags in proptest::collection::vec(proptest::bool::weighted(0.25), 14 * 14),
            d in 0.0f64..8.0,
            c in 0.0f64..2.0,
            r in 0.1f64..1.0,
        ) {
            let n = 14;
            let mut flags = flags;
            flags[0] = false;
            flags[n * n - 1] = false;
            let g = grid_from(n, flags);
            let Some(path) = astar_path(&g, [0, 0], [13, 13]) else { return Ok(()); };
            let opts = PolylineOptions { safety_distance: d, sample_interval: r, clearance: c };
            let out = polyline_optimise(&g, &path, &opts).unwrap();
            let field = ObstacleDistance::new(&g, &Interrupt::never()).unwrap();
            let input_clear = min_clear(&field, &path, c);
            for stage in [&out.first, &out.second, &out.third] {
                prop_assert_eq!(stage[0], path[0]);
                prop_assert_eq!(stage[stage.len() - 1], path[path.len() - 1]);
                for w in pts(stage).windows(2) {
                    prop_assert!(segment_free(&g, w[0], w[1]));
                }
                prop_assert!(length(&pts(stage)) <= length(&pts(&path)) + 1e-9);
                prop_assert!(min_clear(&field, stage, c) >= input_clear - 1e-9);
            }
        }
    }
}
