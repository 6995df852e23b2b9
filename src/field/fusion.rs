//! The fusion of the improved A* and the improved artificial potential field (paper, method 2,
//! Table 4), as a deterministic simulation of a point UAV among scripted moving obstacles.
//!
//! Table 4's steps: (1) the grid, start and goal are the caller's; (2) [`plan_global`] searches
//! with f = g + w(n)(1 + r/R) h; (3) it optimises the path with the three-stage polyline
//! optimisation; (4)-(7) [`simulate`] flies it: each iteration the UAV measures its distance to
//! every moving obstacle (4); below the safety threshold it switches to the potential field
//! (5), whose force sets the direction of a step of length l, and it returns to the path once
//! the way is clear (6); it stops at the goal or after the iteration limit (7).
//!
//! Time advances by dt = step / speed per iteration. Within an iteration the UAV and every
//! obstacle move in straight lines between their positions at the iteration's ends (the UAV's
//! own motion may bend at path nodes); collisions are judged against that model. The field (or
//! the path) only proposes a motion; the safety layer (`Sim::choose`) takes it only if it
//! passes `line_of_sight` with the corner rule, keeps `obstacle_margin` from every moving disc
//! during the iteration, and ends where the UAV could stay that clear for `prediction_horizon`
//! seconds of the obstacles' scripted future by stopping or by flying on in the same
//! direction. Otherwise it tries a fan of directions (steps of 22.5 degrees, full and half
//! steps, nearest to the proposal first) and waiting, then the admissible motion that stays
//! clear longest, then the least bad one, which is counted as a collision if it touches.
//! Local minima (no net progress over `stall_window` field-steered iterations, or a vanishing
//! force) and oscillation (a quarter of the window's steps reversing) trigger an escape: a
//! short A* replanning around the moving obstacles inflated by half the safety threshold,
//! rejoining the path beyond them; the UAV follows the detour without the field for at most
//! `2 stall_window` iterations. docs/interpretation.md (method 2) has the details.
use crate::error::Result;
use crate::field::potential::{positive, FieldParams, ObstacleDistance, Point};
use crate::grid::OccupancyGrid;
use crate::invalid;
use crate::path::polyline::{polyline_optimise, segment_free, PolylineOptions, PolylineStages};
use crate::search::{
    astar, Heuristic, Neighborhood, SearchOptions, SearchOutcome, SearchStatus, Weighting,
    Workspace,
};
use rayon::prelude::*;
use std::collections::VecDeque;
use std::f64::consts::PI;
use std::time::Instant;

/// A force below this fraction of the attractive gain counts as vanished (a local minimum).
const FORCE_EPS: f64 = 1e-9;

/// Every parameter of a fusion run. `Default` is the paper's Table 5 (k = 30, m = 10, p0 = 4,
/// l = 0.2, 1000 iterations, a = 0.7) plus our choices for what the paper leaves open.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FusionConfig {
    /// Gains, influence distance, smoothing and decay of the potential fields.
    pub field: FieldParams,
    /// Step size l (cells per iteration).
    pub step: f64,
    /// Iteration limit of the simulation.
    pub max_iterations: u64,
    /// Distance along the path from the UAV's projection to the attraction target; the target
    /// is also kept within this distance of the UAV. Must stay below 1/alpha.
    pub look_ahead: f64,
    /// Distance from a moving obstacle's surface below which the field takes over.
    pub safety_threshold: f64,
    /// Distance every step keeps from a moving obstacle's surface.
    pub obstacle_margin: f64,
    /// UAV speed (cells per second): an iteration lasts step / speed seconds.
    pub speed: f64,
    /// Iterations over which local minima and oscillation are detected.
    pub stall_window: usize,
    /// Seconds over which a step's end point must stay clear of the obstacles' (scripted)
    /// future positions were the UAV to stop there.
    pub prediction_horizon: f64,
    /// The three-stage polyline optimisation of the global path.
    pub polyline: PolylineOptions,
    /// Heuristic h of the global search.
    pub heuristic: Heuristic,
    /// Whether the global search multiplies by the dynamic weight w(n).
    pub dynamic_weight: bool,
}

impl Default for FusionConfig {
    fn default() -> Self {
        Self {
            field: FieldParams::default(),
            step: 0.2,
            max_iterations: 1000,
            look_ahead: 2.0,
            safety_threshold: 2.0,
            obstacle_margin: 0.1,
            speed: 1.0,
            stall_window: 20,
            prediction_horizon: 4.0,
            polyline: PolylineOptions::default(),
            heuristic: Heuristic::Euclidean,
            dynamic_weight: true,
        }
    }
}

impl FusionConfig {
    /// Checks every parameter; the error names the first bad one.
    pub fn validate(&self) -> Result<()> {
        self.field.validate()?;
        positive("step", self.step)?;
        if self.max_iterations == 0 {
            return Err(invalid!(
                "max_iterations: must be a positive integer, got 0"
            ));
        }
        positive("look_ahead", self.look_ahead)?;
        let reach = self.field.attraction_reach();
        if self.look_ahead >= reach {
            return Err(invalid!(
                "look_ahead: must be below 1/decay = {reach} so that the improved attraction \
                 points toward its target, got {}",
                self.look_ahead
            ));
        }
        positive("safety_threshold", self.safety_threshold)?;
        if !(self.obstacle_margin.is_finite()
            && self.obstacle_margin >= 0.0
            && self.obstacle_margin < self.safety_threshold)
        {
            return Err(invalid!(
                "obstacle_margin: must be a finite number >= 0 and below safety_threshold = {}, got {}",
                self.safety_threshold,
                self.obstacle_margin
            ));
        }
        positive("speed", self.speed)?;
        if !(self.prediction_horizon.is_finite() && self.prediction_horizon >= 0.0) {
            return Err(invalid!(
                "prediction_horizon: must be a finite number >= 0 (seconds), got {}",
                self.prediction_horizon
            ));
        }
        if self.stall_window < 2 {
            return Err(invalid!(
                "stall_window: must be an integer >= 2, got {}",
                self.stall_window
            ));
        }
        self.polyline.validate()
    }

    /// Duration of one iteration (seconds).
    pub fn dt(&self) -> f64 {
        self.step / self.speed
    }
}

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
struct Track {
    motion: Motion,
    radius: f64,
    /// Reflection bounds of the centre per axis (bounce).
    lo: [f64; 2],
    hi: [f64; 2],
    /// Cumulative lengths around the loop, first entry 0, last the perimeter (loop).
    cum: Vec<f64>,
}

impl Track {
    fn new(i: usize, o: &MovingObstacle, dims: [usize; 3]) -> Result<Self> {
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
    fn at(&self, t: f64) -> Point {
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

/// Steps 2 and 3 of Table 4: the global search and the optimised polyline.
#[derive(Debug, Clone, PartialEq)]
pub struct GlobalPlan {
    pub search: SearchOutcome,
    /// The three polyline stages of the found path; `None` when the search found none.
    pub polyline: Option<PolylineStages>,
}

/// Plans the global path: A* with f = g + w(n)(1 + r/R) h (paper, method 2; the weighting
/// `DistanceRatio` of the shared search, 8 neighbours, no corner cutting), then the three-stage
/// polyline optimisation.
pub fn plan_global(
    grid: &OccupancyGrid,
    start: &[i64],
    goal: &[i64],
    config: &FusionConfig,
    ws: &mut Workspace,
) -> Result<GlobalPlan> {
    config.validate()?;
    if grid.ndim() != 2 {
        return Err(invalid!(
            "grid: method 2 plans on 2D grids [x, y], got {} dimensions",
            grid.ndim()
        ));
    }
    let options = SearchOptions {
        heuristic: config.heuristic,
        weighting: Weighting::DistanceRatio {
            dynamic_weight: config.dynamic_weight,
        },
        corner_cutting: false,
        max_expansions: None,
        neighborhood: Neighborhood::Full,
    };
    let search = astar(grid, start, goal, &options, ws)?;
    let polyline = if search.status == SearchStatus::Found {
        let pts: Vec<[f64; 3]> = search
            .path
            .iter()
            .map(|p| [p[0] as f64, p[1] as f64, 0.0])
            .collect();
        Some(polyline_optimise(grid, &pts, &config.polyline)?)
    } else {
        None
    };
    Ok(GlobalPlan { search, polyline })
}

/// How a simulation ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FusionStatus {
    Reached,
    IterationLimit,
    /// The global search found no path; nothing was flown.
    NoPath,
}

impl FusionStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            FusionStatus::Reached => "reached",
            FusionStatus::IterationLimit => "iteration_limit",
            FusionStatus::NoPath => "no_path",
        }
    }
}

/// What a simulation returns.
#[derive(Debug, Clone, PartialEq)]
pub struct FusionOutcome {
    pub status: FusionStatus,
    /// Positions flown, start first, with `times` (seconds): the end of every iteration and
    /// every path node passed within one.
    pub trajectory: Vec<[f64; 2]>,
    pub times: Vec<f64>,
    /// Iterations (steps of at most l, waiting included) until the goal or the limit.
    pub iterations: u64,
    /// Length of the trajectory.
    pub path_length: f64,
    /// Smallest distance between the trajectory and a blocked cell's square (inf: none).
    pub min_clearance_cells: f64,
    /// Per moving obstacle, the smallest distance between the UAV and its surface.
    pub min_clearance_obstacles: Vec<f64>,
    /// Switches from path following to the field.
    pub apf_activations: u64,
    /// Iterations steered by the field.
    pub apf_iterations: u64,
    pub local_minima: u64,
    pub oscillations: u64,
    /// Escapes that found a detour, and those that did not.
    pub escapes: u64,
    pub escape_failures: u64,
    /// (iteration, obstacle) pairs in which the UAV came closer to a moving obstacle's centre
    /// than its radius, plus iterations whose motion touched a blocked cell.
    pub collisions: u64,
    /// Obstacle centres at the start of every iteration and at the end: (iterations + 1) rows
    /// of one point per obstacle, row-major.
    pub obstacle_positions: Vec<[f64; 2]>,
    pub elapsed_s: f64,
}

/// Steps 4 to 7 of Table 4: flies the plan's optimised path among `obstacles`.
pub fn simulate(
    grid: &OccupancyGrid,
    plan: &GlobalPlan,
    obstacles: &[MovingObstacle],
    config: &FusionConfig,
) -> Result<FusionOutcome> {
    let clock = Instant::now();
    config.validate()?;
    let field = ObstacleDistance::new(grid)?;
    let dims = grid.dims();
    let tracks = obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| Track::new(i, o, dims))
        .collect::<Result<Vec<_>>>()?;
    let Some(stages) = &plan.polyline else {
        return Ok(FusionOutcome {
            status: FusionStatus::NoPath,
            trajectory: vec![],
            times: vec![],
            iterations: 0,
            path_length: 0.0,
            min_clearance_cells: f64::INFINITY,
            min_clearance_obstacles: vec![f64::INFINITY; tracks.len()],
            apf_activations: 0,
            apf_iterations: 0,
            local_minima: 0,
            oscillations: 0,
            escapes: 0,
            escape_failures: 0,
            collisions: 0,
            obstacle_positions: vec![],
            elapsed_s: clock.elapsed().as_secs_f64(),
        });
    };
    let route = Route::new(
        stages
            .third
            .iter()
            .map(|p| Point::new(p[0], p[1]))
            .collect(),
    );
    let mut sim = Sim::new(grid, field, config, tracks, route);
    sim.run();
    let mut out = sim.out;
    out.elapsed_s = clock.elapsed().as_secs_f64();
    Ok(out)
}

/// Many scenarios on one plan, in parallel on all cores.
pub fn simulate_many(
    grid: &OccupancyGrid,
    plan: &GlobalPlan,
    scenarios: &[Vec<MovingObstacle>],
    config: &FusionConfig,
) -> Vec<Result<FusionOutcome>> {
    scenarios
        .par_iter()
        .map(|obstacles| simulate(grid, plan, obstacles, config))
        .collect()
}

/// A polyline with cumulative arc lengths.
#[derive(Debug, Clone)]
struct Route {
    pts: Vec<Point>,
    cum: Vec<f64>,
}

impl Route {
    fn new(pts: Vec<Point>) -> Self {
        let mut cum = Vec::with_capacity(pts.len());
        let mut total = 0.0;
        for (i, p) in pts.iter().enumerate() {
            if i > 0 {
                total += (p - pts[i - 1]).norm();
            }
            cum.push(total);
        }
        Self { pts, cum }
    }

    fn total(&self) -> f64 {
        self.cum[self.cum.len() - 1]
    }

    /// Index of the segment holding arc length `s` (clamped).
    fn segment(&self, s: f64) -> usize {
        let n = self.pts.len();
        if n < 2 {
            return 0;
        }
        (self.cum.partition_point(|&c| c <= s).max(1) - 1).min(n - 2)
    }

    /// The point at arc length `s`; exactly the last point for s >= total.
    fn at(&self, s: f64) -> Point {
        let n = self.pts.len();
        if n < 2 || s >= self.total() {
            return self.pts[n - 1];
        }
        if s <= 0.0 {
            return self.pts[0];
        }
        let k = self.segment(s);
        let len = self.cum[k + 1] - self.cum[k];
        let f = if len > 0.0 {
            (s - self.cum[k]) / len
        } else {
            0.0
        };
        self.pts[k] + (self.pts[k + 1] - self.pts[k]) * f
    }

    /// Arc length of the point nearest to `q` with arc length in [lo, hi].
    fn project(&self, q: Point, lo: f64, hi: f64) -> f64 {
        let n = self.pts.len();
        if n < 2 {
            return 0.0;
        }
        let (lo, hi) = (lo.max(0.0), hi.min(self.total()));
        let mut best = (f64::INFINITY, lo);
        for k in self.segment(lo)..=self.segment(hi) {
            let (a, b) = (self.pts[k], self.pts[k + 1]);
            let len = self.cum[k + 1] - self.cum[k];
            let mut s = self.cum[k];
            if len > 0.0 {
                let f = ((q - a).dot(&(b - a)) / (len * len)).clamp(0.0, 1.0);
                s += f * len;
            }
            let s = s.clamp(lo, hi);
            let d = (self.at(s) - q).norm();
            if d < best.0 {
                best = (d, s);
            }
        }
        best.1
    }

    /// The motion of one iteration along the route from `s0` over `len`: the nodes passed and
    /// the end point, each with its time fraction of the iteration.
    fn advance(&self, s0: f64, len: f64) -> (Vec<(Point, f64)>, f64) {
        let s1 = (s0 + len).min(self.total());
        let mut motion: Vec<(Point, f64)> = (0..self.pts.len())
            .filter(|&k| self.cum[k] > s0 && self.cum[k] < s1)
            .map(|k| (self.pts[k], (self.cum[k] - s0) / len))
            .collect();
        let end = self.at(s1);
        motion.push((end, ((s1 - s0) / len).min(1.0)));
        if motion[motion.len() - 1].1 < 1.0 {
            motion.push((end, 1.0));
        }
        (motion, s1)
    }
}

/// A candidate motion of one iteration: points with their time fractions, ending at 1.
type Moves = Vec<(Point, f64)>;

/// What produced the motion that was taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Choice {
    /// The motion the mode intended (path step, rejoin step, field step).
    Primary,
    /// Another direction of the fan, or the least bad motion.
    Deviation,
    Wait,
}

struct Sim<'a> {
    grid: &'a OccupancyGrid,
    field: ObstacleDistance<'a>,
    cfg: &'a FusionConfig,
    tracks: Vec<Track>,
    route: Route,
    /// Progress: arc length of the UAV on the route (exact while on it, else its projection).
    s: f64,
    on_path: bool,
    rejoin: Option<(Point, f64)>,
    apf: bool,
    q: Point,
    goal: Point,
    tick: u64,
    /// Positions at the end of the last iterations steered by the field.
    window: VecDeque<Point>,
    cooldown: usize,
    /// After an escape: the arc length where the detour rejoins, and iterations left.
    escaping: Option<(f64, usize)>,
    ws: Workspace,
    out: FusionOutcome,
}

impl<'a> Sim<'a> {
    fn new(
        grid: &'a OccupancyGrid,
        field: ObstacleDistance<'a>,
        cfg: &'a FusionConfig,
        tracks: Vec<Track>,
        route: Route,
    ) -> Self {
        let q = route.pts[0];
        let goal = route.pts[route.pts.len() - 1];
        let k = tracks.len();
        let out = FusionOutcome {
            status: FusionStatus::IterationLimit,
            trajectory: vec![[q.x, q.y]],
            times: vec![0.0],
            iterations: 0,
            path_length: 0.0,
            min_clearance_cells: f64::INFINITY,
            min_clearance_obstacles: vec![f64::INFINITY; k],
            apf_activations: 0,
            apf_iterations: 0,
            local_minima: 0,
            oscillations: 0,
            escapes: 0,
            escape_failures: 0,
            collisions: 0,
            obstacle_positions: tracks
                .iter()
                .map(|t| {
                    let c = t.at(0.0);
                    [c.x, c.y]
                })
                .collect(),
            elapsed_s: 0.0,
        };
        Self {
            grid,
            field,
            cfg,
            tracks,
            route,
            s: 0.0,
            on_path: true,
            rejoin: None,
            apf: false,
            q,
            goal,
            tick: 0,
            window: VecDeque::new(),
            cooldown: 0,
            escaping: None,
            ws: Workspace::default(),
            out,
        }
    }

    fn run(&mut self) {
        let dt = self.cfg.dt();
        if self.q == self.goal {
            self.out.status = FusionStatus::Reached;
        }
        while self.out.status != FusionStatus::Reached && self.tick < self.cfg.max_iterations {
            let t0 = self.tick as f64 * dt;
            let c0: Vec<Point> = self.tracks.iter().map(|t| t.at(t0)).collect();
            let c1: Vec<Point> = self.tracks.iter().map(|t| t.at(t0 + dt)).collect();
            match self.escaping {
                Some((arc, left)) if self.s < arc && left > 0 => {
                    self.escaping = Some((arc, left - 1));
                }
                _ => {
                    self.escaping = None;
                    self.update_mode(&c0, &c1);
                }
            }
            let motion = if self.apf {
                self.out.apf_iterations += 1;
                self.field_motion(&c0, &c1)
            } else {
                self.follow_motion(&c0, &c1, true)
            };
            self.execute(&motion, &c0, &c1, t0);
            if self.apf {
                self.watch_stall(&c0);
            }
            if self.q == self.goal {
                self.out.status = FusionStatus::Reached;
            }
        }
        self.out.iterations = self.tick;
    }

    /// Step 4 and the switches of steps 5 and 6: the field takes over when a moving obstacle's
    /// surface is closer than the safety threshold, and hands back once every obstacle is
    /// beyond it and either beyond p0 or not approaching.
    fn update_mode(&mut self, c0: &[Point], c1: &[Point]) {
        let (safety, p0) = (self.cfg.safety_threshold, self.cfg.field.influence_distance);
        let mut near = false;
        let mut clear = true;
        for (i, t) in self.tracks.iter().enumerate() {
            let d = (self.q - c0[i]).norm() - t.radius;
            let approaching = (c1[i] - c0[i]).dot(&(self.q - c0[i])) > 0.0;
            near |= d < safety;
            clear &= d >= safety && (d > p0 || !approaching);
        }
        if !self.apf && near {
            self.apf = true;
            self.out.apf_activations += 1;
            self.rejoin = None;
            self.window.clear();
        } else if self.apf && clear {
            self.apf = false;
            self.window.clear();
            self.on_path = self.q == self.route.at(self.s);
            self.rejoin = None;
        }
    }

    /// Minimum over the motion and obstacles of the distance to a disc's surface (linear
    /// motion of both within each piece of the motion); infinite without obstacles.
    fn separations(&self, motion: &[(Point, f64)], c0: &[Point], c1: &[Point]) -> Vec<f64> {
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
                best - t.radius
            })
            .collect()
    }

    fn statically_free(&self, motion: &[(Point, f64)]) -> bool {
        let mut prev = self.q;
        motion.iter().all(|&(p, _)| {
            let ok = prev == p || segment_free(self.grid, prev, p);
            prev = p;
            ok
        })
    }

    /// The first admissible motion among `primary`, the fan around `direction` and waiting
    /// from whose end point the UAV could stay `obstacle_margin` clear of every obstacle over
    /// the prediction horizon, by stopping there or flying on in the same direction; else the
    /// admissible one that stays clear the longest; else the statically free motion that keeps
    /// the largest separation now.
    fn choose(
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
        let dt = self.cfg.dt();
        let horizon = (self.cfg.prediction_horizon / dt).ceil() as usize;
        let stop = self.rollout(p, Point::zeros(), t1, horizon);
        let norm = heading.norm();
        if stop == horizon || norm == 0.0 {
            return (stop, horizon);
        }
        let fly = self.rollout(p, heading * (self.cfg.step / norm), t1, horizon);
        (stop.max(fly), horizon)
    }

    /// Iterations (up to `horizon`) a UAV moving from `p` by `step` per iteration (stopping
    /// where that would touch a blocked cell) keeps the margin from every disc.
    fn rollout(&self, p: Point, step: Point, t1: f64, horizon: usize) -> usize {
        let dt = self.cfg.dt();
        let mut here = p;
        let mut moving = step.norm() > 0.0;
        let mut prev: Vec<Point> = self.tracks.iter().map(|t| t.at(t1)).collect();
        for k in 1..=horizon {
            let mut next = here;
            if moving {
                next = here + step;
                if !segment_free(self.grid, here, next) {
                    next = here;
                    moving = false;
                }
            }
            for (i, t) in self.tracks.iter().enumerate() {
                let o = t.at(t1 + k as f64 * dt);
                if distance_to_origin(here - prev[i], next - o)
                    < t.radius + self.cfg.obstacle_margin
                {
                    return k - 1;
                }
                prev[i] = o;
            }
            here = next;
        }
        horizon
    }

    /// The attraction target: `look_ahead` beyond the UAV's projection on the route, pulled
    /// toward the UAV to within `look_ahead` of it (so rho < 1/alpha). Updates the progress.
    fn target(&mut self) -> Point {
        let (l, p0) = (self.cfg.look_ahead, self.cfg.field.influence_distance);
        let s_proj = self
            .route
            .project(self.q, self.s - p0, self.s + 2.0 * (l + p0));
        self.s = self.s.max(s_proj);
        let t = self.route.at(s_proj + l);
        let d = (t - self.q).norm();
        if d > l {
            self.q + (t - self.q) * (l / d)
        } else {
            t
        }
    }

    /// Step 5: one step of length l along the field's force (straight to the goal when it is
    /// within a step).
    fn field_motion(&mut self, c0: &[Point], c1: &[Point]) -> Moves {
        let target = self.target();
        let moving: Vec<(Point, f64)> = self
            .tracks
            .iter()
            .zip(c0)
            .map(|(t, &c)| (c, t.radius))
            .collect();
        let force = self
            .cfg
            .field
            .evaluate(self.q, target, Some(&self.field), &moving)
            .force;
        if force.norm() <= FORCE_EPS * self.cfg.field.attractive_gain {
            self.out.local_minima += 1;
            self.escape(c0);
            return self.follow_motion(c0, c1, false);
        }
        let step = self.cfg.step;
        let to_goal = self.goal - self.q;
        let primary = if to_goal.norm() <= step && segment_free(self.grid, self.q, self.goal) {
            finish(self.goal, to_goal.norm() / step)
        } else {
            vec![(self.q + force * (step / force.norm()), 1.0)]
        };
        self.choose(primary, force, c0, c1).0
    }

    /// Step 6: along the route when on it; otherwise straight toward a rejoin point on it.
    /// Without a rejoin point in sight it replans to the route (`may_replan`) or waits.
    fn follow_motion(&mut self, c0: &[Point], c1: &[Point], may_replan: bool) -> Moves {
        let step = self.cfg.step;
        if self.on_path {
            let (primary, s1) = self.route.advance(self.s, step);
            let direction = self.route.at(s1) - self.q;
            let (motion, choice) = self.choose(primary, direction, c0, c1);
            match choice {
                Choice::Primary => self.s = s1,
                Choice::Deviation => self.on_path = false,
                Choice::Wait => {}
            }
            return motion;
        }
        if self.rejoin.is_none() {
            self.rejoin = self.pick_rejoin();
        }
        let Some((point, arc)) = self.rejoin else {
            if may_replan {
                // No point of the route is in sight: replan to it around the static obstacles.
                self.escape(&[]);
                return self.follow_motion(c0, c1, false);
            }
            return self.choose(vec![(self.q, 1.0)], Point::zeros(), c0, c1).0;
        };
        let to = point - self.q;
        let primary = if to.norm() <= step {
            finish(point, to.norm() / step)
        } else {
            vec![(self.q + to * (step / to.norm()), 1.0)]
        };
        let (motion, choice) = self.choose(primary, to, c0, c1);
        match choice {
            Choice::Primary if to.norm() <= step => {
                self.on_path = true;
                self.s = arc;
                self.rejoin = None;
            }
            Choice::Deviation => self.rejoin = None,
            _ => {}
        }
        motion
    }

    /// A route point in sight of the UAV at most `look_ahead` beyond its projection (the
    /// farthest of five tried).
    fn pick_rejoin(&mut self) -> Option<(Point, f64)> {
        let (l, p0) = (self.cfg.look_ahead, self.cfg.field.influence_distance);
        let s_proj = self
            .route
            .project(self.q, self.s - p0, self.s + 2.0 * (l + p0));
        self.s = self.s.max(s_proj);
        [1.0, 0.75, 0.5, 0.25, 0.0].iter().find_map(|f| {
            let arc = (s_proj + f * l).min(self.route.total());
            let p = self.route.at(arc);
            segment_free(self.grid, self.q, p).then_some((p, arc))
        })
    }

    /// The escape: A* from the UAV's cell to the route beyond the moving obstacles (centres
    /// `c0`) with the cells near them blocked (within radius + safety threshold / 2 of a
    /// centre; if that leaves no short way, within radius + obstacle margin). A detour longer
    /// than twice the stretch of route it replaces plus 2 p0 is refused. The detour,
    /// polyline-optimised on that grid when possible, followed by the rest of the route becomes
    /// the route, and the UAV follows it without the field until it has rejoined the old route
    /// or `2 stall_window` iterations have passed.
    fn escape(&mut self, c0: &[Point]) {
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
        let found = astar(
            &inflated,
            &start,
            &goal,
            &SearchOptions::default(),
            &mut self.ws,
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
        let detour = polyline_optimise(&inflated, &pts, &self.cfg.polyline)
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

    /// Moves the UAV, records the trajectory and the measurements, counts collisions.
    fn execute(&mut self, motion: &[(Point, f64)], c0: &[Point], c1: &[Point], t0: f64) {
        let dt = self.cfg.dt();
        if !self.statically_free(motion) {
            self.out.collisions += 1;
        }
        let seps = self.separations(motion, c0, c1);
        for (i, sep) in seps.into_iter().enumerate() {
            if sep < 0.0 {
                self.out.collisions += 1;
            }
            let m = &mut self.out.min_clearance_obstacles[i];
            *m = m.min(sep);
        }
        let mut prev = self.q;
        for &(p, tau) in motion {
            if p != prev {
                self.out.path_length += (p - prev).norm();
                let cap = self.out.min_clearance_cells;
                self.out.min_clearance_cells = self.field.segment_clearance(prev, p, cap);
            }
            self.out.trajectory.push([p.x, p.y]);
            self.out.times.push(t0 + tau * dt);
            prev = p;
        }
        self.q = prev;
        self.tick += 1;
        self.out
            .obstacle_positions
            .extend(c1.iter().map(|c| [c.x, c.y]));
    }

    /// Local minimum and oscillation detection over the field-steered iterations.
    fn watch_stall(&mut self, c0: &[Point]) {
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

/// A motion that reaches `p` at time fraction `tau` (<= 1) and stays there.
fn finish(p: Point, tau: f64) -> Moves {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::potential::FieldKind;

    fn plan(grid: &OccupancyGrid, s: [i64; 2], g: [i64; 2], cfg: &FusionConfig) -> GlobalPlan {
        plan_global(grid, &s, &g, cfg, &mut Workspace::default()).unwrap()
    }

    /// xorshift64 in [0, 1).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn random_map(n: usize, density: f64, rng: &mut Rng) -> OccupancyGrid {
        let flags: Vec<bool> = (0..n * n)
            .map(|i| i != 0 && i != n * n - 1 && rng.next() < density)
            .collect();
        OccupancyGrid::from_blocked(&[n, n], flags).unwrap()
    }

    /// Obstacles crossing the path near where the UAV will be.
    fn crossing_obstacles(
        route: &[[f64; 3]],
        n: usize,
        count: usize,
        rng: &mut Rng,
    ) -> Vec<MovingObstacle> {
        let r = Route::new(route.iter().map(|p| Point::new(p[0], p[1])).collect());
        let mut out = vec![];
        for i in 0..count {
            let p = r.at(r.total() * (0.25 + 0.5 * rng.next()));
            let radius = 0.4 + 0.4 * rng.next();
            let clamp = |v: f64| v.clamp(-0.5 + radius, n as f64 - 0.5 - radius);
            let speed = 0.2 + 0.4 * rng.next();
            let motion = if i % 2 == 0 {
                let a = rng.next() * 2.0 * PI;
                Motion::Bounce {
                    position: [clamp(p.x + 3.0 * a.cos()), clamp(p.y + 3.0 * a.sin())],
                    velocity: [-speed * a.cos(), -speed * a.sin()],
                }
            } else {
                let mut waypoints = vec![];
                for _ in 0..3 {
                    let (dx, dy) = (4.0 * rng.next() - 2.0, 4.0 * rng.next() - 2.0);
                    waypoints.push([clamp(p.x + dx), clamp(p.y + dy)]);
                }
                Motion::Loop { waypoints, speed }
            };
            out.push(MovingObstacle { motion, radius });
        }
        out
    }

    #[test]
    fn follows_the_path_on_a_static_map() {
        let g = OccupancyGrid::empty(&[10, 10]).unwrap();
        let cfg = FusionConfig::default();
        let p = plan(&g, [0, 0], [9, 9], &cfg);
        let out = simulate(&g, &p, &[], &cfg).unwrap();
        assert_eq!(out.status, FusionStatus::Reached);
        let length = 9.0 * 2f64.sqrt();
        assert!((out.path_length - length).abs() < 1e-9);
        assert_eq!(out.iterations, (length / cfg.step).ceil() as u64);
        assert_eq!((out.apf_activations, out.collisions), (0, 0));
        assert_eq!(out.trajectory.last(), Some(&[9.0, 9.0]));
        assert_eq!(out.times.len(), out.trajectory.len());
    }

    #[test]
    fn head_on_obstacle_is_avoided() {
        let g = OccupancyGrid::empty(&[20, 9]).unwrap();
        let cfg = FusionConfig::default();
        let p = plan(&g, [0, 4], [19, 4], &cfg);
        let obstacle = MovingObstacle {
            motion: Motion::Bounce {
                position: [15.0, 4.0],
                velocity: [-0.4, 0.0],
            },
            radius: 0.8,
        };
        for kind in [FieldKind::Improved, FieldKind::Traditional] {
            let mut c = cfg;
            c.field.kind = kind;
            let out = simulate(&g, &p, std::slice::from_ref(&obstacle), &c).unwrap();
            assert_eq!(out.status, FusionStatus::Reached, "{kind:?}");
            assert!(out.apf_activations >= 1);
            assert_eq!(out.collisions, 0);
            assert!(out.min_clearance_obstacles[0] >= c.obstacle_margin - 1e-9);
            assert_eq!(out.obstacle_positions.len() as u64, out.iterations + 1);
        }
    }

    #[test]
    fn seeded_scenarios_never_collide_and_terminate() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut cfg = FusionConfig {
            max_iterations: 600,
            ..FusionConfig::default()
        };
        let (mut runs, mut reached) = (0, 0);
        for map in 0..12 {
            let g = random_map(20, 0.2, &mut rng);
            let p = plan(&g, [0, 0], [19, 19], &cfg);
            let Some(stages) = &p.polyline else { continue };
            for kind in [FieldKind::Improved, FieldKind::Traditional] {
                cfg.field.kind = kind;
                let obstacles = crossing_obstacles(&stages.third, 20, 2 + map % 3, &mut rng);
                let out = simulate(&g, &p, &obstacles, &cfg).unwrap();
                assert_eq!(out.collisions, 0, "map {map} {kind:?}");
                assert!(out.iterations <= cfg.max_iterations);
                assert!(out.min_clearance_cells > 0.0);
                let again = simulate(&g, &p, &obstacles, &cfg).unwrap();
                assert_eq!(
                    (again.trajectory, again.times, again.iterations),
                    (out.trajectory, out.times, out.iterations)
                );
                runs += 1;
                reached += usize::from(out.status == FusionStatus::Reached);
            }
        }
        assert!(runs > 10 && reached * 10 >= runs * 8, "{reached}/{runs}");
    }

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

    #[test]
    fn validation_names_the_parameter() {
        type Spoil = fn(&mut FusionConfig);
        let cases: [(&str, Spoil); 7] = [
            ("step", |c| c.step = 0.0),
            ("max_iterations", |c| c.max_iterations = 0),
            ("look_ahead", |c| c.look_ahead = 4.0),
            ("attractive_gain", |c| c.field.attractive_gain = f64::NAN),
            ("repulsive_gain", |c| c.field.repulsive_gain = -1.0),
            ("obstacle_margin", |c| c.obstacle_margin = 5.0),
            ("sample_interval", |c| c.polyline.sample_interval = 0.0),
        ];
        for (name, spoil) in cases {
            let mut c = FusionConfig::default();
            spoil(&mut c);
            let e = c.validate().unwrap_err().to_string();
            assert!(e.starts_with(name), "{name}: {e}");
        }
        assert!(FusionConfig::default().validate().is_ok());
    }
}
