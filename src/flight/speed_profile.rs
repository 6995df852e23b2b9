//! The fastest speed profile along a fixed path within a vehicle's limits, and the check of
//! those limits on any timed or untimed path.
//!
//! The path is flown along the polyline through its points (metres). It is resampled so that no
//! piece is longer than `max_step`, every piece flown at constant tangential acceleration (v^2
//! linear in arc length). Where the polyline turns, the curvature is that of the circle through
//! the point and the neighbouring turning points (`turn_curvature`; exact for samples of a
//! circle), the curvature of the curve the samples stand for: pass a densely
//! sampled smooth path such as the B-spline's or Bezier's, whose chords stay within the
//! smoother's deviation bound of the curve; a turn of 90 degrees or more is a stop. Speed limits per point: `max_speed`, sqrt(max_lateral_accel / curvature), and on every
//! piece climbing (descending) at slope dz/ds, max_climb_rate (max_descent_rate) / |dz/ds|. The
//! profile is the classic forward-backward pass (Bobrow, Dubowsky & Gibson 1985; Shiller 1992
//! for the lateral limit): forward v_{i+1} <= sqrt(v_i^2 + 2 a h_i), backward the reverse, both
//! under the point limits, which gives the largest speed at every point (hence the shortest time)
//! that any profile of this piecewise model can reach.
use crate::error::Result;
use crate::flight::curve::{CurvePiece, Piece};
use crate::interrupt::Interrupt;
use crate::{invalid, memory};

/// A vehicle's limits (SI units). `max_lateral_accel` defaults to `max_accel`; `min_turn_radius`
/// and `min_speed > 0` describe a fixed-wing vehicle, which cannot stop or turn on the spot.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    pub max_speed: f64,
    pub max_accel: f64,
    pub max_climb_rate: f64,
    pub max_descent_rate: f64,
    pub max_lateral_accel: Option<f64>,
    pub min_turn_radius: Option<f64>,
    pub min_speed: f64,
}

impl Limits {
    /// Every limit finite, within [1/`SPAN`, `SPAN`] (`min_speed` >= 0 and below `max_speed`);
    /// the error names it.
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("max_speed", Some(self.max_speed)),
            ("max_accel", Some(self.max_accel)),
            ("max_climb_rate", Some(self.max_climb_rate)),
            ("max_descent_rate", Some(self.max_descent_rate)),
            ("max_lateral_accel", self.max_lateral_accel),
            ("min_turn_radius", self.min_turn_radius),
        ];
        for (what, v) in positive {
            if let Some(v) = v {
                if !(v.is_finite() && (1.0 / SPAN..=SPAN).contains(&v)) {
                    return Err(invalid!(
                        "{what}: must be a finite number from {:e} to {SPAN:e}, got {v}",
                        1.0 / SPAN
                    ));
                }
            }
        }
        if !(self.min_speed.is_finite() && self.min_speed >= 0.0 && self.min_speed < self.max_speed)
        {
            return Err(invalid!(
                "min_speed: must be finite, >= 0 and below max_speed ({}), got {}",
                self.max_speed,
                self.min_speed
            ));
        }
        Ok(())
    }

    fn lateral(&self) -> f64 {
        self.max_lateral_accel.unwrap_or(self.max_accel)
    }

    /// The resampling step when none is given: a twentieth of the distance to brake from
    /// `max_speed`, max_speed^2 / (2 max_accel) / 20 (metres; finite for limits within `SPAN`).
    pub fn default_step(&self) -> f64 {
        self.max_speed / (40.0 * self.max_accel) * self.max_speed
    }
}

/// Which limit a point breaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitKind {
    Speed,
    MinSpeed,
    Accel,
    LateralAccel,
    ClimbRate,
    DescentRate,
    TurnRadius,
}

impl LimitKind {
    /// The name of the `Limits` field.
    pub fn name(self) -> &'static str {
        match self {
            LimitKind::Speed => "max_speed",
            LimitKind::MinSpeed => "min_speed",
            LimitKind::Accel => "max_accel",
            LimitKind::LateralAccel => "max_lateral_accel",
            LimitKind::ClimbRate => "max_climb_rate",
            LimitKind::DescentRate => "max_descent_rate",
            LimitKind::TurnRadius => "min_turn_radius",
        }
    }
}

/// A broken limit: at point `index` (of the checked samples) the quantity is `value` against the
/// limit's `bound`.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    pub index: usize,
    pub kind: LimitKind,
    pub value: f64,
    pub bound: f64,
}

/// A time-parametrised path: samples `position` (metres) at times `t` with `speed`, `velocity`
/// and `acceleration` (central differences of the velocity), and the limits it still breaks
/// (empty when the vehicle can fly it).
#[derive(Debug, Clone)]
pub struct Profile {
    pub t: Vec<f64>,
    pub position: Vec<[f64; 3]>,
    pub speed: Vec<f64>,
    pub velocity: Vec<[f64; 3]>,
    pub acceleration: Vec<[f64; 3]>,
    pub length: f64,
    pub violations: Vec<Violation>,
}

/// Relative tolerance of the limit checks (the profile meets its limits up to rounding).
const TOLERANCE: f64 = 1e-9;
/// Ulps of rounding the limit check grants each time and coordinate it is given (so a
/// profile's own rounding, magnified by a short piece, is never reported as a violation).
const ROUNDING: f64 = 4.0 * f64::EPSILON;
/// Turns below this angle (radians) are straight: points inserted on a piece are collinear only
/// up to rounding.
const STRAIGHT: f64 = 1e-8;
/// At most this many samples (a finer `max_step` on a long path is refused).
pub const MAX_SAMPLES: usize = 20_000_000;
/// Limits (SI units) and coordinates (metres) lie within [1/SPAN, SPAN] in magnitude, so that
/// the squares, products and quotients of two of them that the profile forms stay finite.
pub const SPAN: f64 = 1e100;

/// The fastest profile along `points` (metres, at least two distinct) starting at `start_speed`
/// and ending at `end_speed` (each at most the limits there), resampled every `max_step` metres
/// at most (None: [`Limits::default_step`]). Limits the path cannot meet (a turn tighter than
/// `min_turn_radius`, a curvature that needs less than `min_speed`) are reported in
/// `violations`, the profile then flying as fast as the other limits allow. A step that gives
/// more than [`MAX_SAMPLES`] samples is an error naming `max_step`, counted before anything is
/// allocated.
pub fn time_parametrize(
    points: &[[f64; 3]],
    limits: &Limits,
    start_speed: f64,
    end_speed: f64,
    max_step: Option<f64>,
    stop: &Interrupt,
) -> Result<Profile> {
    let step = checked_step(limits, start_speed, end_speed, max_step)?;
    let path = distinct(points)?;
    let legs: Vec<f64> = path.windows(2).map(|w| dist(w[0], w[1])).collect();
    let pieces = leg_pieces(&legs, step, max_step.is_none(), stop)?;
    let curvature = sampled_curvature(&path);
    let corners = turn_curvature(&path, false);
    let samples = pieces.iter().sum::<usize>() + 1;
    let mut violations = Vec::new();
    let mut position = memory::with_capacity("trajectory samples", samples)?;
    let mut kappa = memory::with_capacity("trajectory samples", samples)?;
    for i in 0..path.len() {
        stop.tick(i as u64)?;
        let k = curvature[i];
        // A fixed wing cannot fly a polyline's corner: its curve (a fillet's arc) must be
        // given (`time_parametrize_curve`), never guessed from the neighbouring corners.
        if let Some(r) = limits.min_turn_radius {
            if corners[i] > 0.0 {
                violations.push(Violation {
                    index: position.len(),
                    kind: LimitKind::TurnRadius,
                    value: 0.0,
                    bound: r,
                });
            }
        }
        position.push(path[i]);
        kappa.push(k);
        if i + 1 < path.len() {
            let (a, b) = (path[i], path[i + 1]);
            // A chord of a sampled curve stands for its arc: it keeps the smaller curvature of
            // its ends (a corner's neighbours keep the other end's). A leg between two stops
            // (corners of 90 degrees or more) is straight: the vehicle accelerates out of the
            // first and brakes into the second.
            let next = curvature[i + 1];
            let chord = if k.is_infinite() && next.is_infinite() {
                0.0
            } else {
                k.min(next)
            };
            for p in 1..pieces[i] {
                let s = p as f64 / pieces[i] as f64;
                let q = [0, 1, 2].map(|j| a[j] + s * (b[j] - a[j]));
                // Pieces finer than the coordinates' precision collapse: no empty piece.
                if q != b && position.last() != Some(&q) {
                    position.push(q);
                    kappa.push(chord);
                }
            }
        }
    }
    let mut limit: Vec<f64> = memory::collect(
        "trajectory samples",
        samples,
        kappa.iter().map(|&k| {
            if k.is_infinite() {
                0.0
            } else if k > 0.0 {
                limits.max_speed.min((limits.lateral() / k).sqrt())
            } else {
                limits.max_speed
            }
        }),
    )?;
    let n = position.len();
    // Climb and descent bound the speed on each piece, so at both of its ends.
    for i in 0..n - 1 {
        let (a, b) = (position[i], position[i + 1]);
        let slope = (b[2] - a[2]) / dist(a, b);
        let rate = if slope > 0.0 {
            limits.max_climb_rate
        } else {
            limits.max_descent_rate
        };
        if slope != 0.0 {
            let v = rate / slope.abs();
            limit[i] = limit[i].min(v);
            limit[i + 1] = limit[i + 1].min(v);
        }
    }
    let h = memory::collect(
        "trajectory samples",
        n - 1,
        (0..n - 1).map(|i| dist(position[i], position[i + 1])),
    )?;
    let ends = (start_speed, end_speed);
    let (speed, t) = fly(&h, limit, ends, limits, &mut violations, stop)?;
    let length = h.iter().sum();
    let velocity = velocities(&position, &speed)?;
    let acceleration = accelerations(&position, &speed, &kappa, limits.max_accel)?;
    violations.sort_by_key(|v| v.index);
    Ok(Profile {
        t,
        position,
        speed,
        velocity,
        acceleration,
        length,
        violations,
    })
}

/// Most turn of the tangent (radians) between two samples of a curve: where it curves, the
/// samples are closer than `max_step`, so that three consecutive ones see one curvature.
const MAX_TURN: f64 = 0.02;
/// Most change of v^2 kappa between two samples of a curve, at `max_speed`, as a fraction of
/// `max_lateral_accel`.
const CHANGE: f64 = 0.02;
/// Relative tolerance of a curve's evaluated curvature against `min_turn_radius` (the
/// curvature vector of a nearly straight rational piece loses digits to cancellation).
const CURVATURE_TOLERANCE: f64 = 1e-6;
/// Pieces shorter than this fraction of their coordinates' magnitude are points.
const RESOLVED: f64 = 1e-6;
/// Turns between two pieces' end tangents above this angle (radians) are corners.
const CORNER: f64 = 1e-6;
/// Points of every interval between samples (its ends included) at which the curvature and
/// the slope are evaluated: the interval is flown within the largest of them.
const PROBES: usize = 5;

/// The fastest profile along a continuous curve: `pieces` (metres) joined end to end, sampled
/// on the curve itself at most `max_step` metres of arc, about `MAX_TURN` of turn and a
/// curvature change of `CHANGE` apart (at least two intervals a piece), every interval at
/// constant tangential acceleration.
/// Each interval is limited by the largest curvature (sqrt(max_lateral_accel / kappa)) and
/// slope (the vertical rates) among `PROBES` points of it, at both of its ends; a joint where
/// the tangent turns is a corner, a stop, and for a vehicle with `min_turn_radius` a
/// violation (value 0), as is an interval curving tighter than that radius. The acceleration
/// reported at a sample is the mean of the motion's one-sided accelerations on its two
/// intervals weighted by their durations, which is what a three-point difference of the
/// samples measures: the interval's constant tangential one plus v^2 times the curvature
/// vector there. Errors as for [`time_parametrize`]; a piece that is not finite or has a
/// weight that is not positive is an error naming `path` and the piece.
pub fn time_parametrize_curve(
    pieces: &[CurvePiece],
    limits: &Limits,
    start_speed: f64,
    end_speed: f64,
    max_step: Option<f64>,
    stop: &Interrupt,
) -> Result<Profile> {
    let step = checked_step(limits, start_speed, end_speed, max_step)?;
    let mut kept: Vec<Piece> = Vec::new();
    for (i, p) in pieces.iter().enumerate() {
        stop.tick(i as u64)?;
        let piece = Piece::new(p, i)?;
        // A piece shorter than `RESOLVED` of its coordinates' magnitude is a point: its
        // curvature is lost to rounding, so its turn is judged at the joint of its neighbours.
        let size = p.control.iter().fold(0.0f64, |m, q| m.max(magnitude(*q)));
        if piece.length() > RESOLVED * size {
            kept.push(piece);
        }
    }
    if kept.is_empty() {
        return Err(invalid!(
            "path: a trajectory needs a curve of some length, got {} piece(s) of none",
            pieces.len()
        ));
    }
    let lengths: Vec<f64> = kept.iter().map(Piece::length).collect();
    let mut counts = leg_pieces(&lengths, step, max_step.is_none(), stop)?;
    // Where the curve bends, closer samples: at most MAX_TURN of turn and a change of
    // curvature that changes v^2 kappa by at most CHANGE x max_lateral_accel at max_speed.
    let scale = [
        step,
        MAX_TURN,
        CHANGE * limits.lateral() / limits.max_speed / limits.max_speed,
    ];
    for (count, piece) in counts.iter_mut().zip(&kept) {
        let turning = piece.intervals(scale);
        if turning > *count as f64 {
            *count = if turning > MAX_SAMPLES as f64 {
                MAX_SAMPLES + 1
            } else {
                turning as usize
            };
        }
    }
    let samples = counts.iter().fold(1usize, |a, &c| a.saturating_add(c));
    if samples > MAX_SAMPLES {
        return Err(invalid!(
            "path: the curve bends so much that sampling every {MAX_TURN} rad of its turn and \
             {:e} 1/m of its curvature gives more than {MAX_SAMPLES} samples",
            scale[2]
        ));
    }
    let mut position = memory::with_capacity("trajectory samples", samples)?;
    // Tangent and curvature vector on each side of every sample (they differ at a joint).
    let mut sides: Vec<[[f64; 3]; 4]> = memory::with_capacity("trajectory samples", samples)?;
    let mut corner = memory::with_capacity("trajectory samples", samples)?;
    let mut intervals: Vec<(usize, f64, f64)> =
        memory::with_capacity("trajectory samples", samples)?;
    let mut h = memory::with_capacity("trajectory samples", samples)?;
    let mut violations = Vec::new();
    for (k, piece) in kept.iter().enumerate() {
        let start = piece.jet(0.0);
        let (tangent, kv) = (piece.end_tangent(false), finite_or_zero(start.curvature()));
        if k == 0 {
            position.push(start.p);
            sides.push([tangent, kv, tangent, kv]);
            corner.push(false);
        } else {
            let last = sides.len() - 1;
            let turn = angle(kept[k - 1].end_tangent(true), tangent);
            corner[last] = turn > CORNER;
            sides[last][2] = tangent;
            sides[last][3] = kv;
        }
        let (mut u0, mut s0) = (0.0, 0.0);
        for j in 1..=counts[k] {
            stop.tick(position.len() as u64)?;
            let (u, s) = if j == counts[k] {
                (1.0, piece.length())
            } else {
                piece.at_length(piece.at_measure(j as f64 / counts[k] as f64, scale))
            };
            // Arcs finer than the quadrature's precision collapse: no empty interval.
            if s <= s0 {
                continue;
            }
            let jet = piece.jet(u);
            let tangent = if j == counts[k] {
                piece.end_tangent(true)
            } else {
                jet.tangent()
            };
            let kv = finite_or_zero(jet.curvature());
            position.push(jet.p);
            sides.push([tangent, kv, tangent, kv]);
            corner.push(false);
            intervals.push((k, u0, u));
            h.push(s - s0);
            (u0, s0) = (u, s);
        }
    }
    let n = position.len();
    let mut limit = memory::filled("trajectory samples", n, limits.max_speed)?;
    for (i, &(k, u0, u1)) in intervals.iter().enumerate() {
        stop.tick(i as u64)?;
        let (mut kappa, mut up, mut down) = (0.0f64, 0.0f64, 0.0f64);
        for q in 0..PROBES {
            let jet = kept[k].jet(u0 + (u1 - u0) * q as f64 / (PROBES - 1) as f64);
            let kv = finite_or_zero(jet.curvature());
            kappa = kappa.max(norm(kv));
            let slope = jet.tangent()[2];
            up = up.max(slope);
            down = down.max(-slope);
        }
        let mut v = limits.max_speed;
        if kappa > 0.0 {
            v = v.min((limits.lateral() / kappa).sqrt());
        }
        if up > 0.0 {
            v = v.min(limits.max_climb_rate / up);
        }
        if down > 0.0 {
            v = v.min(limits.max_descent_rate / down);
        }
        limit[i] = limit[i].min(v);
        limit[i + 1] = limit[i + 1].min(v);
        if let Some(r) = limits.min_turn_radius {
            if kappa * r > 1.0 + CURVATURE_TOLERANCE {
                violations.push(Violation {
                    index: i,
                    kind: LimitKind::TurnRadius,
                    value: 1.0 / kappa,
                    bound: r,
                });
            }
        }
    }
    for (i, &c) in corner.iter().enumerate() {
        if c {
            limit[i] = 0.0;
            if let Some(r) = limits.min_turn_radius {
                violations.push(Violation {
                    index: i,
                    kind: LimitKind::TurnRadius,
                    value: 0.0,
                    bound: r,
                });
            }
        }
    }
    let ends = (start_speed, end_speed);
    let (speed, t) = fly(&h, limit, ends, limits, &mut violations, stop)?;
    let velocity = memory::collect(
        "trajectory samples",
        n,
        (0..n).map(|i| sides[i][if i + 1 < n { 2 } else { 0 }].map(|d| d * speed[i])),
    )?;
    let acceleration = memory::collect(
        "trajectory samples",
        n,
        (0..n).map(|i| {
            let v2 = speed[i] * speed[i];
            let mut sum = [0.0; 3];
            let mut weight = 0.0;
            // (interval, tangent and curvature slots) before and after the sample.
            for (j, slot) in [(i.checked_sub(1), 0), ((i + 1 < n).then_some(i), 2)] {
                let Some(j) = j else { continue };
                let (v0, v1) = (speed[j], speed[j + 1]);
                let tangential = ((v1 - v0) * (v1 + v0) / (2.0 * h[j]))
                    .clamp(-limits.max_accel, limits.max_accel);
                let dt = t[j + 1] - t[j];
                let (tangent, kv) = (sides[i][slot], sides[i][slot + 1]);
                for d in 0..3 {
                    sum[d] += dt * (tangential * tangent[d] + v2 * kv[d]);
                }
                weight += dt;
            }
            sum.map(|v| v / weight)
        }),
    )?;
    violations.sort_by_key(|v| v.index);
    Ok(Profile {
        t,
        position,
        speed,
        velocity,
        acceleration,
        length: h.iter().sum(),
        violations,
    })
}

fn finite_or_zero(a: [f64; 3]) -> [f64; 3] {
    if a.iter().all(|v| v.is_finite()) {
        a
    } else {
        [0.0; 3]
    }
}

/// The angle between two unit vectors (radians).
fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm(cross(a, b)).atan2(dot(a, b))
}

/// The limits validated, the end speeds within them, and the resampling step (given or
/// [`Limits::default_step`]).
fn checked_step(
    limits: &Limits,
    start_speed: f64,
    end_speed: f64,
    max_step: Option<f64>,
) -> Result<f64> {
    limits.validate()?;
    for (what, v) in [("start_speed", start_speed), ("end_speed", end_speed)] {
        if !(v.is_finite() && v >= 0.0 && v <= limits.max_speed) {
            return Err(invalid!(
                "{what}: must be finite, >= 0 and at most max_speed ({}), got {v}",
                limits.max_speed
            ));
        }
    }
    let step = max_step.unwrap_or_else(|| limits.default_step());
    if !(step.is_finite() && step > 0.0) {
        return Err(invalid!(
            "max_step: must be a finite number > 0 (metres), got {step}"
        ));
    }
    Ok(step)
}

/// The forward-backward pass over pieces of arc lengths `h` under the point limits `limit`
/// (one more than `h`), starting at `start` and ending at `end` m/s; speeds below `min_speed`
/// are pushed as violations.
fn fastest(
    h: &[f64],
    limit: Vec<f64>,
    start: f64,
    end: f64,
    limits: &Limits,
    violations: &mut Vec<Violation>,
    stop: &Interrupt,
) -> Result<Vec<f64>> {
    let n = limit.len();
    let mut speed = limit;
    speed[0] = speed[0].min(start);
    speed[n - 1] = speed[n - 1].min(end);
    let a = limits.max_accel;
    stop.check()?;
    for i in 0..n - 1 {
        speed[i + 1] = speed[i + 1].min((speed[i] * speed[i] + 2.0 * a * h[i]).sqrt());
    }
    stop.check()?;
    for i in (0..n - 1).rev() {
        speed[i] = speed[i].min((speed[i + 1] * speed[i + 1] + 2.0 * a * h[i]).sqrt());
    }
    if limits.min_speed > 0.0 {
        for (i, &v) in speed.iter().enumerate() {
            if v < limits.min_speed * (1.0 - TOLERANCE) {
                violations.push(Violation {
                    index: i,
                    kind: LimitKind::MinSpeed,
                    value: v,
                    bound: limits.min_speed,
                });
            }
        }
    }
    Ok(speed)
}

/// The speeds ([`fastest`], from `ends.0` to `ends.1` m/s) and the sample times ([`times`]).
fn fly(
    h: &[f64],
    limit: Vec<f64>,
    ends: (f64, f64),
    limits: &Limits,
    violations: &mut Vec<Violation>,
    stop: &Interrupt,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let speed = fastest(h, limit, ends.0, ends.1, limits, violations, stop)?;
    let t = times(h, &speed)?;
    Ok((speed, t))
}

/// The sample times of pieces of arc lengths `h` flown at constant acceleration between the
/// `speed`s at their ends (the mean speed is the mean of the ends, > 0: a piece between two
/// stops has an inserted sample that is not one).
fn times(h: &[f64], speed: &[f64]) -> Result<Vec<f64>> {
    let mut t = memory::filled("trajectory samples", speed.len(), 0.0)?;
    for (i, &h) in h.iter().enumerate() {
        t[i + 1] = t[i] + 2.0 * h / (speed[i] + speed[i + 1]);
        if !(t[i + 1] > t[i] && t[i + 1].is_finite()) {
            return Err(invalid!(
                "path: the time of sample {} ({} s after {} s) is not representable: a piece of \
                 {h:e} m is too short against a flight of {} s so far (or the flight too long)",
                i + 1,
                t[i + 1] - t[i],
                t[i],
                t[i]
            ));
        }
    }
    Ok(t)
}

/// The limits broken by samples `points` (metres) flown at times `t` (seconds, increasing), or
/// only the geometric ones (the turn radius; every turn of 90 degrees or more for a vehicle
/// with `min_speed > 0`) when `t` is None. From positions and times alone: each piece's speed is
/// its length over its duration (speed, climb and descent limits, at its first sample); the
/// tangential acceleration at a sample is the change of the two pieces' speeds over the time
/// between their midpoints (exact for constant acceleration); the lateral one is the slowest
/// speed at the sample that its two pieces allow within `max_accel` (each piece's mean speed
/// less max_accel x half its duration), squared, times the curvature: reported only when even
/// that is too much. Each piece's speed is known only up to the rounding of its times and
/// coordinates (`ROUNDING` ulps of each): a limit counts as broken only when every speed that
/// rounding leaves possible breaks it, so the short pieces of a fine resampling, whose
/// durations are a few ulps of the clock, are judged by what the data can show.
pub fn check(points: &[[f64; 3]], t: Option<&[f64]>, limits: &Limits) -> Result<Vec<Violation>> {
    limits.validate()?;
    if points.len() < 2 {
        return Err(invalid!(
            "path: needs at least two points, got {}",
            points.len()
        ));
    }
    let curvature = turn_curvature(points, true);
    let mut out = Vec::new();
    let mut push = |index, kind, value: f64, bound: f64| {
        out.push(Violation {
            index,
            kind,
            value,
            bound,
        })
    };
    for (i, &k) in curvature.iter().enumerate() {
        if let Some(r) = limits.min_turn_radius {
            if k * r > 1.0 + TOLERANCE {
                push(i, LimitKind::TurnRadius, 1.0 / k, r);
            }
        } else if limits.min_speed > 0.0 && k.is_infinite() {
            push(i, LimitKind::TurnRadius, 0.0, 0.0);
        }
    }
    let Some(t) = t else {
        out.sort_by_key(|v| v.index);
        return Ok(out);
    };
    if t.len() != points.len() {
        return Err(invalid!(
            "t: expected one time per point ({}), got {}",
            points.len(),
            t.len()
        ));
    }
    if t.iter().any(|v| !v.is_finite()) || t.windows(2).any(|w| w[1] <= w[0]) {
        return Err(invalid!("t: times must be finite and strictly increasing"));
    }
    let over = |value: f64, bound: f64| value > bound * (1.0 + TOLERANCE) + 1e-12;
    let pieces = points.len() - 1;
    let dt = memory::collect("limit check", pieces, (0..pieces).map(|i| t[i + 1] - t[i]))?;
    let w = memory::collect(
        "limit check",
        pieces,
        (0..pieces).map(|i| dist(points[i], points[i + 1]) / dt[i]),
    )?;
    // What the data's own rounding leaves open: the relative uncertainty of each piece's
    // duration and length (a few ulps of the times and coordinates at hand), and so of its
    // speed. Where the samples turn by less than 90 degrees they may be samples of a curve:
    // the piece may be the arc over its chord, up to 1 / cos(turn / 2) - 1 longer for the
    // larger turn at its ends. A value is a violation only when it is one for every value this
    // leaves possible.
    let bend = |i: usize| {
        if i == 0 || i + 1 >= points.len() {
            return 0.0;
        }
        let (u, w) = (sub(points[i], points[i - 1]), sub(points[i + 1], points[i]));
        let a = norm(cross(u, w)).atan2(dot(u, w));
        if a < 0.5 * std::f64::consts::PI {
            1.0 / (0.5 * a).cos() - 1.0
        } else {
            0.0
        }
    };
    let spread = memory::collect(
        "limit check",
        pieces,
        (0..pieces).map(|i| {
            let ulps = |x: f64, y: f64| ROUNDING * (x.abs() + y.abs());
            ulps(t[i], t[i + 1]) / dt[i]
                + ulps(magnitude(points[i]), magnitude(points[i + 1]))
                    / dist(points[i], points[i + 1]).max(f64::MIN_POSITIVE)
                + bend(i).max(bend(i + 1))
        }),
    )?;
    let low = |i: usize| w[i] * (1.0 - spread[i]).max(0.0);
    for i in 0..pieces {
        if over(low(i), limits.max_speed) {
            push(i, LimitKind::Speed, w[i], limits.max_speed);
        }
        if limits.min_speed > 0.0 && w[i] * (1.0 + spread[i]) < limits.min_speed * (1.0 - TOLERANCE)
        {
            push(i, LimitKind::MinSpeed, w[i], limits.min_speed);
        }
        let climb = (points[i + 1][2] - points[i][2]) / dt[i];
        let sure = climb.abs() * (1.0 - spread[i]).max(0.0) * climb.signum();
        if over(sure, limits.max_climb_rate) {
            push(i, LimitKind::ClimbRate, climb, limits.max_climb_rate);
        }
        if over(-sure, limits.max_descent_rate) {
            push(i, LimitKind::DescentRate, -climb, limits.max_descent_rate);
        }
    }
    for i in 1..pieces {
        let between = 0.5 * (dt[i - 1] + dt[i]);
        let tangential = (w[i] - w[i - 1]).abs() / between;
        let open = (spread[i] * w[i] + spread[i - 1] * w[i - 1]) / between;
        let sure = (tangential - open).max(0.0) / (1.0 + spread[i].max(spread[i - 1]));
        if over(sure, limits.max_accel) {
            push(i, LimitKind::Accel, tangential, limits.max_accel);
        }
        let k = curvature[i];
        if k.is_finite() && k > 0.0 {
            // The slowest speed at the sample that the two pieces allow within max_accel.
            let a = limits.max_accel;
            let slowest = (low(i - 1) - 0.5 * a * dt[i - 1])
                .max(low(i) - 0.5 * a * dt[i])
                .max(0.0);
            let lateral = slowest * slowest * k;
            if over(lateral, limits.lateral()) {
                push(i, LimitKind::LateralAccel, lateral, limits.lateral());
            }
        }
    }
    out.sort_by_key(|v| v.index);
    Ok(out)
}

/// How many pieces of at most `step` metres each leg (of `lengths` metres) is cut into (at least two, so
/// that a leg between two stops has a sample to fly through), counted in floating point so
/// that no count wraps; more than [`MAX_SAMPLES`] samples in all is an error naming
/// `max_step` (`default`: the step was [`Limits::default_step`]).
fn leg_pieces(lengths: &[f64], step: f64, default: bool, stop: &Interrupt) -> Result<Vec<usize>> {
    let mut total = 1.0;
    let mut length = 0.0;
    let mut pieces = memory::with_capacity("trajectory legs", lengths.len())?;
    for (i, &h) in lengths.iter().enumerate() {
        stop.tick(i as u64)?;
        let count = (h / step).ceil().max(2.0);
        total += count;
        length += h;
        pieces.push(count);
    }
    if total.is_nan() || total > MAX_SAMPLES as f64 {
        let given = if default {
            "the default max_step (a twentieth of the braking distance, max_speed^2 / (2 max_accel) / 20)"
        } else {
            "max_step"
        };
        return Err(invalid!(
            "max_step: {given} = {step:e} m gives {total:.3e} samples on this {length:e} m path, \
             above the limit of {MAX_SAMPLES}; accepted: a larger max_step (about {:e} m or more)",
            2.0 * length / MAX_SAMPLES as f64
        ));
    }
    Ok(pieces.into_iter().map(|c| c as usize).collect())
}

/// The points without consecutive repeats (points closer than `ROUNDING` ulps of their
/// coordinates count as one); fewer than two distinct points or a non-finite coordinate is an
/// error naming `path`.
fn distinct(points: &[[f64; 3]]) -> Result<Vec<[f64; 3]>> {
    if points
        .iter()
        .flatten()
        .any(|v| !v.is_finite() || v.abs() > SPAN)
    {
        return Err(invalid!(
            "path: every coordinate must be finite and at most {SPAN:e} m in magnitude"
        ));
    }
    let mut out: Vec<[f64; 3]> = memory::with_capacity("path", points.len())?;
    for &p in points {
        // Closer than the rounding of the coordinates is a repeat: no direction to fly.
        if out
            .last()
            .is_none_or(|&q| dist(p, q) > ROUNDING * magnitude(p).max(magnitude(q)))
        {
            out.push(p);
        }
    }
    if out.len() < 2 {
        return Err(invalid!(
            "path: a trajectory needs at least two distinct points, got {}",
            out.len()
        ));
    }
    Ok(out)
}

/// `turn_curvature`, the ends taking their neighbour's finite curvature (one-sided, for a sampled curve).
fn sampled_curvature(p: &[[f64; 3]]) -> Vec<f64> {
    let mut k = turn_curvature(p, false);
    let n = k.len();
    if n >= 3 {
        for (end, next) in [(0, 1), (n - 1, n - 2)] {
            if k[next].is_finite() {
                k[end] = k[next];
            }
        }
    }
    k
}

/// Curvature at every point: where the polyline turns, that of the circle through the point and
/// the neighbouring turning points (or the ends), 2 sin(turn) / |next - previous|; 0 where it
/// runs straight; infinite for a turn of 90 degrees or more. Exact for samples of a circle, and
/// unchanged by inserting points on the straight pieces (so a resampled trajectory has the
/// curvature of its path). A turn no larger than the rounding of its coordinates can make
/// (`ROUNDING` ulps over the pieces' lengths) is straight: a point inserted on a short piece far
/// from the origin is collinear only to that precision. `sure` (the limit check) takes the
/// smallest turn the rounding leaves possible, so that only a certain curvature is judged.
fn turn_curvature(p: &[[f64; 3]], sure: bool) -> Vec<f64> {
    let n = p.len();
    let mut k = vec![0.0; n];
    let mut turns: Vec<(usize, f64)> = Vec::new();
    for i in 1..n.saturating_sub(1) {
        let u = sub(p[i], p[i - 1]);
        let w = sub(p[i + 1], p[i]);
        let (nu, nw) = (norm(u), norm(w));
        if nu == 0.0 || nw == 0.0 {
            continue;
        }
        let (u1, w1) = (unit(u), unit(w));
        let cos = dot(u1, w1);
        let angle = norm(cross(u1, w1)).atan2(cos);
        let open = ROUNDING
            * ((magnitude(p[i - 1]) + magnitude(p[i])) / nu
                + (magnitude(p[i]) + magnitude(p[i + 1])) / nw);
        if angle - open > STRAIGHT {
            let turn = if sure { angle - open } else { angle };
            turns.push((i, if cos <= 0.0 { f64::INFINITY } else { turn }));
        }
    }
    for (j, &(i, angle)) in turns.iter().enumerate() {
        if angle.is_infinite() {
            k[i] = angle;
            continue;
        }
        let before = if j > 0 { turns[j - 1].0 } else { 0 };
        let after = if j + 1 < turns.len() {
            turns[j + 1].0
        } else {
            n - 1
        };
        k[i] = 2.0 * angle.sin() / dist(p[before], p[after]);
    }
    k
}

/// Velocity vectors: the speed along the mean direction of the two pieces at each sample.
fn velocities(p: &[[f64; 3]], speed: &[f64]) -> Result<Vec<[f64; 3]>> {
    memory::collect(
        "trajectory samples",
        p.len(),
        (0..p.len()).map(|i| {
            let before = (i > 0).then(|| unit(sub(p[i], p[i - 1])));
            let after = (i + 1 < p.len()).then(|| unit(sub(p[i + 1], p[i])));
            let dir = match (before, after) {
                (Some(a), Some(b)) => unit([a[0] + b[0], a[1] + b[1], a[2] + b[2]]),
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => [0.0; 3],
            };
            dir.map(|d| d * speed[i])
        }),
    )
}

/// Acceleration vectors: the tangential part of the piece after each sample (the last
/// sample's before it), (v_{i+1}^2 - v_i^2) / 2h, along the motion, plus v^2 kappa toward the
/// inside of the turn. The profile keeps the tangential part within `max_accel` by
/// construction; the clamp removes the rounding that dividing by a short piece magnifies.
fn accelerations(
    p: &[[f64; 3]],
    speed: &[f64],
    kappa: &[f64],
    max_accel: f64,
) -> Result<Vec<[f64; 3]>> {
    let n = p.len();
    memory::collect(
        "trajectory samples",
        n,
        (0..n).map(|i| {
            let j = i.min(n - 2);
            let along = unit(sub(p[j + 1], p[j]));
            let (v0, v1) = (speed[j], speed[j + 1]);
            let tangential =
                ((v1 - v0) * (v1 + v0) / (2.0 * dist(p[j], p[j + 1]))).clamp(-max_accel, max_accel);
            let mut a = along.map(|d| d * tangential);
            if i > 0 && i + 1 < n && kappa[i].is_finite() && kappa[i] > 0.0 {
                let before = unit(sub(p[i], p[i - 1]));
                let after = unit(sub(p[i + 1], p[i]));
                let inward = unit(sub(after, before));
                let normal = speed[i] * speed[i] * kappa[i];
                a = [0, 1, 2].map(|d| a[d] + inward[d] * normal);
            }
            a
        }),
    )
}

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The largest component's magnitude.
fn magnitude(a: [f64; 3]) -> f64 {
    a.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Euclidean length, scaled by the largest component so that no square underflows or overflows.
pub(crate) fn norm(a: [f64; 3]) -> f64 {
    let m = magnitude(a);
    if m > 0.0 {
        let b = a.map(|v| v / m);
        m * dot(b, b).sqrt()
    } else {
        0.0
    }
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = norm(a);
    if n > 0.0 {
        a.map(|v| v / n)
    } else {
        a
    }
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm(sub(a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn profile(p: &[[f64; 3]], l: &Limits, v0: f64, v1: f64, step: f64) -> Result<Profile> {
        time_parametrize(p, l, v0, v1, Some(step), &Interrupt::never())
    }

    fn quad() -> Limits {
        Limits {
            max_speed: 10.0,
            max_accel: 2.0,
            max_climb_rate: 3.0,
            max_descent_rate: 2.0,
            max_lateral_accel: None,
            min_turn_radius: None,
            min_speed: 0.0,
        }
    }

    #[test]
    fn a_straight_line_is_a_trapezoid() {
        // 100 m at a = 2, v = 10: 25 m to reach 10 m/s (5 s), 50 m cruising (5 s), 25 m braking.
        let p = profile(&[[0.0; 3], [100.0, 0.0, 0.0]], &quad(), 0.0, 0.0, 0.5).unwrap();
        let duration = *p.t.last().unwrap();
        assert!((duration - 15.0).abs() < 1e-9, "{duration}");
        assert!(p.violations.is_empty());
        // Too short to cruise: 16 m is a triangle, peak sqrt(2 a 8) = sqrt 32, time 2 sqrt(32)/2.
        let p = profile(&[[0.0; 3], [16.0, 0.0, 0.0]], &quad(), 0.0, 0.0, 0.25).unwrap();
        let peak = p.speed.iter().cloned().fold(0.0, f64::max);
        assert!((peak - 32f64.sqrt()).abs() < 1e-9);
        assert!((p.t.last().unwrap() - 32f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn a_circle_is_flown_at_the_lateral_limit() {
        // Radius 20 m, a_lat = 2: v = sqrt(40) on the arc.
        let pts: Vec<[f64; 3]> = (0..=720)
            .map(|i| {
                let a = i as f64 / 720.0 * std::f64::consts::PI;
                [20.0 * a.cos(), 20.0 * a.sin(), 0.0]
            })
            .collect();
        let p = profile(&pts, &quad(), 40f64.sqrt(), 40f64.sqrt(), 1.0).unwrap();
        for &v in &p.speed {
            assert!((v - 40f64.sqrt()).abs() < 1e-6, "{v}");
        }
    }

    #[test]
    fn a_right_angle_is_a_stop_and_a_fixed_wing_cannot_fly_it() {
        let pts = [[0.0; 3], [10.0, 0.0, 0.0], [10.0, 10.0, 0.0]];
        let p = profile(&pts, &quad(), 0.0, 0.0, 1.0).unwrap();
        let corner = p.position.iter().position(|q| *q == pts[1]).unwrap();
        assert_eq!(p.speed[corner], 0.0);
        let plane = Limits {
            min_speed: 3.0,
            min_turn_radius: Some(5.0),
            ..quad()
        };
        let p = profile(&pts, &plane, 3.0, 3.0, 1.0).unwrap();
        assert!(p.violations.iter().any(|v| v.kind == LimitKind::TurnRadius));
        assert!(p.violations.iter().any(|v| v.kind == LimitKind::MinSpeed));
    }

    /// A quarter circle of radius `r` from (r, 0) to (0, r) as one rational quadratic.
    fn quarter(r: f64) -> CurvePiece {
        CurvePiece {
            control: vec![[r, 0.0, 0.0], [r, r, 0.0], [0.0, r, 0.0]],
            weights: vec![1.0, 0.5f64.sqrt(), 1.0],
        }
    }

    #[test]
    fn a_curve_is_flown_on_itself_at_the_lateral_limit() {
        // Radius 20 m, a_lat = 2: sqrt(40) m/s on the arc, every sample on the circle.
        let v = 40f64.sqrt();
        let p = time_parametrize_curve(
            &[quarter(20.0)],
            &quad(),
            v,
            v,
            Some(1.0),
            &Interrupt::never(),
        )
        .unwrap();
        assert!((p.length - 10.0 * std::f64::consts::PI).abs() < 1e-9);
        for (q, a) in p.position.iter().zip(&p.acceleration) {
            assert!((norm(*q) - 20.0).abs() < 1e-9);
            assert!((norm(*a) - 2.0).abs() < 1e-6, "{a:?}");
        }
        assert!(p.speed.iter().all(|&s| (s - v).abs() < 1e-9));
    }

    #[test]
    fn a_joint_where_the_tangent_turns_is_a_corner() {
        let line = |a: [f64; 3], b: [f64; 3]| CurvePiece {
            control: vec![a, b],
            weights: vec![1.0, 1.0],
        };
        let pieces = [
            line([0.0; 3], [10.0, 0.0, 0.0]),
            line([10.0, 0.0, 0.0], [20.0, 1.0, 0.0]),
        ];
        let p =
            time_parametrize_curve(&pieces, &quad(), 0.0, 0.0, None, &Interrupt::never()).unwrap();
        let joint = p
            .position
            .iter()
            .position(|q| *q == [10.0, 0.0, 0.0])
            .unwrap();
        assert_eq!(p.speed[joint], 0.0);
        let plane = Limits {
            min_turn_radius: Some(5.0),
            ..quad()
        };
        let p =
            time_parametrize_curve(&pieces, &plane, 0.0, 0.0, None, &Interrupt::never()).unwrap();
        assert!(p
            .violations
            .iter()
            .any(|v| v.kind == LimitKind::TurnRadius && v.value == 0.0));
    }

    #[test]
    fn climbing_is_limited_by_the_climb_rate() {
        // Slope 1 (45 degrees): vertical speed v / sqrt 2 <= 3, so v <= 3 sqrt 2.
        let p = profile(&[[0.0; 3], [100.0, 0.0, 100.0]], &quad(), 0.0, 0.0, 1.0).unwrap();
        let peak = p.speed.iter().cloned().fold(0.0, f64::max);
        assert!((peak - 3.0 * 2f64.sqrt()).abs() < 1e-9);
        let v = check(&p.position, Some(&p.t), &quad()).unwrap();
        assert!(v.is_empty(), "{:?}", &v[..v.len().min(3)]);
    }

    #[test]
    fn bad_limits_and_paths_are_named() {
        let bad = Limits {
            max_accel: -1.0,
            ..quad()
        };
        let e = profile(&[[0.0; 3], [1.0, 0.0, 0.0]], &bad, 0.0, 0.0, 1.0).unwrap_err();
        assert!(e.to_string().starts_with("max_accel"));
        let e = profile(&[[0.0; 3], [0.0; 3]], &quad(), 0.0, 0.0, 1.0).unwrap_err();
        assert!(e.to_string().starts_with("path"));
    }
}
