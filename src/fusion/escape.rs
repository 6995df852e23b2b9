//! The escape from local minima and oscillation (the paper's APF weakness, Table 4 step 5):
//! detection over the field-steered iterations and a short A* detour around the moving
//! obstacles that rejoins the route beyond them.
use super::route::Route;
use super::sim::Sim;
use crate::grid::clearance::inflate_to_squares;
use crate::grid::{OccupancyGrid, Point};
use crate::path::polyline::polyline_optimise_radius;
use crate::search::{astar, SearchOptions, SearchStatus};

impl Sim<'_> {
    /// The escape: A* from the UAV's cell to the route beyond the moving obstacles (centres
    /// `c0`) with the cells near them blocked (within radius + safety threshold / 2 of a
    /// centre; if that leaves no short way, within radius + obstacle margin). A detour longer
    /// than twice the stretch of route it replaces plus 2 p0 is refused. The detour,
    /// polyline-optimised on that grid when possible, followed by the rest of the route becomes
    /// (with a UAV radius r > 0 the search runs on that grid's exact inflation by r and the
    /// polyline keeps clearance r from it; the safety layer checks every step anyway)
    /// the route, and the UAV follows it without the field until it has rejoined the old route
    /// or `2 stall_window` iterations have passed.
    pub(super) fn escape(&mut self, c0: &[Point]) {
        let wide = self.cfg.safety_threshold / 2.0;
        let detour = self
            .detour(c0, wide)
            .or_else(|| self.detour(c0, self.cfg.obstacle_margin));
        match detour {
            Some((route, rejoin_arc)) => {
                self.out.escapes += 1;
                self.route = route;
                self.s = 0.0;
                self.on_path = true;
                self.rejoin = None;
                self.apf = false;
                self.escaping = Some((rejoin_arc, 2 * self.cfg.stall_window));
            }
            None => self.out.escape_failures += 1,
        }
        self.window.clear();
        self.cooldown = self.cfg.stall_window;
    }

    /// The detour route of an escape with the obstacles grown by `grow`, and the arc length on
    /// it where it rejoins the old route.
    fn detour(&mut self, c0: &[Point], grow: f64) -> Option<(Route, f64)> {
        let dims = self.grid.dims();
        let (nx, ny) = (dims[0], dims[1]);
        let inflate = |x: usize, y: usize| {
            let cell = Point::new(x as f64, y as f64);
            self.tracks.iter().zip(c0).any(|(t, &c)| {
                let nearest = Point::new(
                    c.x.clamp(cell.x - 0.5, cell.x + 0.5),
                    c.y.clamp(cell.y - 0.5, cell.y + 0.5),
                );
                (nearest - c).norm() < t.radius + grow
            })
        };
        let cell_of = |p: Point| -> [usize; 2] {
            [
                (p.x.round().max(0.0) as usize).min(nx - 1),
                (p.y.round().max(0.0) as usize).min(ny - 1),
            ]
        };
        let mut flags: Vec<bool> = (0..nx * ny)
            .map(|i| {
                self.grid.is_blocked([(i / ny) as i64, (i % ny) as i64, 0])
                    || inflate(i / ny, i % ny)
            })
            .collect();
        let here = cell_of(self.q);
        // Rejoin at the first route point beyond the look-ahead whose cell is free (else the goal).
        let total = self.route.total();
        let mut arc = (self.s + self.cfg.look_ahead).min(total);
        while arc < total {
            let c = cell_of(self.route.at(arc));
            if !flags[c[0] * ny + c[1]] && c != here {
                break;
            }
            arc = (arc + 0.5).min(total);
        }
        let rejoin = self.route.at(arc);
        let there = cell_of(rejoin);
        flags[here[0] * ny + here[1]] = false;
        flags[there[0] * ny + there[1]] = false;
        let inflated = OccupancyGrid::from_blocked(&[nx, ny], flags).ok()?;
        let start = [here[0] as i64, here[1] as i64];
        let goal = [there[0] as i64, there[1] as i64];
        let r = self.cfg.radius;
        // With a radius: the exact inflation (end cells kept free), so the cell path keeps r.
        let search_grid = if r > 0.0 {
            let mut flags = inflate_to_squares(&inflated, r, self.stop)
                .ok()?
                .blocked_flags()
                .ok()?;
            flags[here[0] * ny + here[1]] = false;
            flags[there[0] * ny + there[1]] = false;
            Some(OccupancyGrid::from_blocked(&[nx, ny], flags).ok()?)
        } else {
            None
        };
        let found = astar(
            search_grid.as_ref().unwrap_or(&inflated),
            &start,
            &goal,
            &SearchOptions::default(),
            &mut self.ws,
            self.stop,
        )
        .ok()?;
        // A short replanning step only: a detour more than twice the way it replaces plus
        // 2 p0 is refused (waiting for the obstacle to pass is then the better escape).
        let replaced = (arc - self.s).max(0.0) + (self.q - self.route.at(self.s)).norm();
        let limit = 2.0 * replaced + 2.0 * self.cfg.field.influence_distance;
        if found.status != SearchStatus::Found || found.cost > limit {
            return None;
        }
        let mut pts: Vec<[f64; 3]> = vec![[self.q.x, self.q.y, 0.0]];
        pts.extend(found.path.iter().map(|c| [c[0] as f64, c[1] as f64, 0.0]));
        pts.push([rejoin.x, rejoin.y, 0.0]);
        let detour = polyline_optimise_radius(&inflated, &pts, &self.cfg.polyline, r, self.stop)
            .map(|s| s.third)
            .unwrap_or(pts);
        let mut route: Vec<Point> = detour.iter().map(|p| Point::new(p[0], p[1])).collect();
        route.dedup();
        let rejoin_arc = Route::new(route.clone()).total();
        let k = self.route.segment(arc);
        route.extend(
            self.route.pts[k + 1..]
                .iter()
                .copied()
                .filter(|p| *p != rejoin),
        );
        route.dedup();
        Some((Route::new(route), rejoin_arc))
    }

    /// Local minimum and oscillation detection over the field-steered iterations.
    pub(super) fn watch_stall(&mut self, c0: &[Point]) {
        let w = self.cfg.stall_window;
        self.window.push_back(self.q);
        if self.window.len() > w + 1 {
            self.window.pop_front();
        }
        if self.cooldown > 0 {
            self.cooldown -= 1;
            return;
        }
        if self.window.len() <= w {
            return;
        }
        let net = (self.window[w] - self.window[0]).norm();
        let steps: Vec<Point> = (1..=w)
            .map(|k| self.window[k] - self.window[k - 1])
            .collect();
        let reversals = steps
            .windows(2)
            .filter(|s| s[0].dot(&s[1]) < -0.5 * s[0].norm() * s[1].norm())
            .count();
        if net < self.cfg.step {
            self.out.local_minima += 1;
            self.escape(c0);
        } else if 4 * reversals >= w {
            self.out.oscillations += 1;
            self.escape(c0);
        }
    }
}
