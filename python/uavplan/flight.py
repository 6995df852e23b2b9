"""Flight: a path in cell units as a trajectory within a vehicle's limits.

:func:`time_parametrize` gives the fastest speed profile along the path (the forward-backward
pass of the Rust core, ``flight::speed_profile``). Given a smoother's result (the B-spline's
:class:`~uavplan.postprocess.SmoothResult`, the Bezier's
:class:`~uavplan.methods.BezierResult`, the fillet's :class:`~uavplan.postprocess.FilletResult`,
or a method's result that carries one in ``smooth``), it flies that continuous curve: the
samples lie on it, limited by its own curvature, and a joint where its tangent turns is a
stop. Given points, it flies the polyline through them, every interior point limited by the
curvature of the circle through it and its neighbours (a multicopter; for a vehicle with
``min_turn_radius`` every corner of a polyline is a violation), a turn of 90 degrees or more
being a stop. Climbs and descents are bounded by the vertical rates. :func:`check` tests the
same limits on any path or trajectory.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from . import _core
from ._args import points, positive, real

__all__ = ["LimitViolation", "Trajectory", "Vehicle", "check", "time_parametrize"]

#: Limits (SI units) and coordinates (metres) lie within [1/SPAN, SPAN] in magnitude: the squares,
#: products and quotients the speed profile forms then stay finite (``flight::speed_profile::SPAN``).
SPAN = 1e100


@dataclass(frozen=True)
class Vehicle:
    """A vehicle's limits, in SI units.

    Each is a number from 1e-100 to 1e100 (``min_speed`` >= 0, below ``max_speed``), the range
    in which the speed profile's arithmetic stays finite.

    Parameters
    ----------
    max_speed : float
        Metres per second.
    max_accel : float
        Tangential acceleration, m/s^2.
    max_climb_rate, max_descent_rate : float
        Vertical speeds, m/s.
    max_lateral_accel : float, optional
        m/s^2, default ``max_accel``: ``v^2 kappa <= max_lateral_accel``.
    min_turn_radius : float, optional
        Metres, for a fixed-wing vehicle.
    min_speed : float, default 0.0
        m/s, for a fixed-wing vehicle that cannot hover; ``min_speed > 0`` also makes every
        sharp corner and every stop a violation.

    Raises
    ------
    ValueError
        If a limit is not a number from 1e-100 to 1e100, or ``min_speed`` is negative or not
        below ``max_speed``.
    TypeError
        If a limit is not a number.

    Examples
    --------
    >>> from uavplan.flight import Vehicle
    >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
    >>> quad.max_lateral_accel is None, quad.min_speed
    (True, 0.0)
    >>> Vehicle(max_speed=0, max_accel=1, max_climb_rate=1, max_descent_rate=1)
    Traceback (most recent call last):
        ...
    ValueError: max_speed: expected a finite number > 0, got 0
    """

    max_speed: float
    max_accel: float
    max_climb_rate: float
    max_descent_rate: float
    max_lateral_accel: Optional[float] = None
    min_turn_radius: Optional[float] = None
    min_speed: float = 0.0

    def __post_init__(self) -> None:
        required = ("max_speed", "max_accel", "max_climb_rate", "max_descent_rate")
        for name in required + ("max_lateral_accel", "min_turn_radius"):
            if name in required or getattr(self, name) is not None:
                value = positive(name, getattr(self, name))
                if not 1.0 / SPAN <= value <= SPAN:
                    raise ValueError(f"{name}: expected a number from {1.0 / SPAN:g} to {SPAN:g}, got {value!r}")
                object.__setattr__(self, name, value)
        low = real("min_speed", self.min_speed)
        if not (math.isfinite(low) and 0.0 <= low < self.max_speed):
            raise ValueError(f"min_speed: expected a finite number >= 0 and below max_speed ({self.max_speed}), got {self.min_speed!r}")
        object.__setattr__(self, "min_speed", low)

    def _limits(self) -> tuple:
        return (
            self.max_speed,
            self.max_accel,
            self.max_climb_rate,
            self.max_descent_rate,
            self.max_lateral_accel,
            self.min_turn_radius,
            self.min_speed,
        )


@dataclass(frozen=True)
class LimitViolation:
    """One broken limit: sample ``index`` breaks ``limit``.

    Attributes
    ----------
    index : int
        The sample (of the trajectory or the path).
    limit : str
        The :class:`Vehicle` field's name.
    value : float
        The sample's value (SI units; a turn radius of 0 is a corner).
    bound : float
        The limit's bound.

    Examples
    --------
    >>> from uavplan.flight import LimitViolation
    >>> str(LimitViolation(3, "max_speed", 4.2, 3.0))
    'sample 3: max_speed 3 broken (4.2)'
    """

    index: int
    limit: str
    value: float
    bound: float

    def __str__(self) -> str:
        return f"sample {self.index}: {self.limit} {self.bound:g} broken ({self.value:.6g})"


@dataclass(frozen=True)
class Trajectory:
    """A time-parametrised path (:func:`time_parametrize`).

    Attributes
    ----------
    t : numpy.ndarray of float64, shape (N,)
        Seconds.
    position : numpy.ndarray of float64, shape (N, 3)
        Metres: cell (0, 0, 0) at the origin, x, y scaled by the cell size and z by the
        vertical cell.
    cells : numpy.ndarray of float64, shape (N, d)
        The same samples in cell units (for :mod:`uavplan.export`).
    speed : numpy.ndarray of float64, shape (N,)
        m/s.
    velocity, acceleration : numpy.ndarray of float64, shape (N, 3)
        m/s and m/s^2 (tangential, plus v^2 kappa toward the turn: on a curve its curvature
        vector, each sample's value the duration-weighted mean of its two intervals'; on points
        at the path's own turning samples).
    duration : float
        Seconds.
    length : float
        Metres.
    violations : tuple of LimitViolation
        The vehicle's limits that the path itself forces (a turn tighter than
        ``min_turn_radius``, a curve that needs less than ``min_speed``).
    vehicle : Vehicle
        The limits flown within.

    Examples
    --------
    >>> from uavplan.flight import Vehicle, time_parametrize
    >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
    >>> tr = time_parametrize([[0, 0], [10, 0]], quad)
    >>> tr.feasible, float(tr.speed.max()), tr.length, tr.position[-1].tolist()
    (True, 3.0, 10.0, [10.0, 0.0, 0.0])
    """

    t: np.ndarray = field(repr=False)
    position: np.ndarray = field(repr=False)
    cells: np.ndarray = field(repr=False)
    speed: np.ndarray = field(repr=False)
    velocity: np.ndarray = field(repr=False)
    acceleration: np.ndarray = field(repr=False)
    duration: float
    length: float
    violations: tuple[LimitViolation, ...]
    vehicle: Vehicle = field(repr=False)

    @property
    def feasible(self) -> bool:
        """Whether the vehicle can fly it: no limit is broken."""
        return not self.violations


def time_parametrize(
    path: Any,
    vehicle: Vehicle,
    *,
    cell_size: float = 1.0,
    vertical_cell: Optional[float] = None,
    start_speed: Optional[float] = None,
    end_speed: Optional[float] = None,
    max_step: Optional[float] = None,
) -> Trajectory:
    """The fastest speed profile of ``vehicle`` along ``path``, within its limits.

    Given a smoother's result, the vehicle flies its continuous curve: the samples lie on the
    curve (evaluated, not interpolated), at most ``max_step`` metres of arc apart, each
    interval between them limited by the largest curvature and slope on it. Given points, it
    flies the polyline through them, every interior point limited by the curvature of the
    circle through it and its neighbours, resampled every ``max_step`` metres at most. A turn
    of 90 degrees or more of a polyline, and a joint where a curve's tangent turns, is a stop;
    climbs and descents are bounded by the vertical rates; each interval is flown at constant
    acceleration.

    Parameters
    ----------
    path : array_like or result
        A smoother's result (:func:`uavplan.postprocess.bspline`,
        :func:`uavplan.postprocess.fillet`, :func:`uavplan.methods.bezier`, or a result whose
        ``smooth`` is one, such as :func:`uavplan.methods.improved_2d`'s): its curve is flown.
        Otherwise cell coordinates (N, 2) or (N, 3), or a result with a ``path``: that
        polyline is flown.
    vehicle : Vehicle
        The limits.
    cell_size : float, default 1.0
        Metres per cell.
    vertical_cell : float, optional
        Metres per voxel layer; default ``cell_size``.
    start_speed, end_speed : float, optional
        m/s; default ``min_speed`` (at rest for a multicopter).
    max_step : float, optional
        Metres; default a twentieth of the distance to brake from ``max_speed``. A step that
        would give more than 20 million samples is refused before anything is allocated.

    Returns
    -------
    Trajectory
        The samples' times, positions, speeds, velocities and accelerations, and the
        ``violations`` the path itself forces (never hidden). On a curve the acceleration at a
        sample is the mean of the motion's accelerations on its two intervals weighted by
        their durations (the interval's constant tangential one plus ``v^2`` times the curve's
        curvature vector): what a three-point difference of the samples measures.

    Raises
    ------
    ValueError
        If the path has fewer than two distinct points or is not (N, 2) / (N, 3), a size or
        speed is out of range, ``max_step`` (given or default) gives more than 20 million
        samples, or the path reaches beyond 1e100 m.
    MemoryError
        If the samples cannot be allocated.
    TypeError
        If ``vehicle`` is not a :class:`Vehicle`.
    KeyboardInterrupt
        On Ctrl-C.

    Notes
    -----
    The forward-backward pass of the Rust core (``flight::speed_profile``): the speed at every
    sample is the lowest of the curvature bound ``sqrt(max_lateral_accel / kappa)``, what
    accelerating from the start allows and what braking to the end allows, with climbs and
    descents within the vertical rates. A curve is passed to the core as rational Bezier
    pieces: a B-spline segment as its cubic Bezier, a fillet arc as the rational quadratic
    with weight ``cos(turn / 2)``; a fallback polyline as its lines. For a vehicle with
    ``min_turn_radius`` a polyline's corner, and a curve's joint where the tangent turns, is a
    ``min_turn_radius`` violation of value 0 (docs/interpretation.md, "Trajectories a flight
    controller can follow").

    Examples
    --------
    >>> from uavplan.flight import Vehicle, time_parametrize
    >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
    >>> tr = time_parametrize([[0, 0], [20, 0], [20, 20]], quad, cell_size=0.5)
    >>> round(tr.length, 9), tr.feasible, float(tr.speed[0]), float(tr.speed[-1])
    (20.0, True, 0.0, 0.0)

    A smoother's result is flown as its curve (here a quarter circle of 4 cells):

    >>> import numpy as np
    >>> from uavplan.postprocess import fillet
    >>> arc = fillet(np.zeros((30, 30)), [[0, 0], [20, 0], [20, 20]], max_curvature=0.25)
    >>> tr = time_parametrize(arc, quad, cell_size=0.5)
    >>> round(tr.length, 6) == round(2 * 16 * 0.5 + np.pi, 6), tr.feasible
    (True, True)
    """
    vehicle = _vehicle(vehicle)
    options = (
        vehicle._limits(),
        vehicle.min_speed if start_speed is None else real("start_speed", start_speed),
        vehicle.min_speed if end_speed is None else real("end_speed", end_speed),
        None if max_step is None else positive("max_step", max_step),
    )
    curve = _curve(path)
    if curve is None:
        cells, metres, scale = _metres(path, cell_size, vertical_cell)
        raw = _core.time_parametrize(metres, *options)
    else:
        controls, weights = curve
        cells = controls[0]
        scale = _scale(controls.shape[2], cell_size, vertical_cell)
        padded = np.zeros(controls.shape[:2] + (3,))
        padded[:, :, : controls.shape[2]] = controls * scale
        _within_span(padded, cell_size, vertical_cell)
        raw = _core.time_parametrize_curve(padded, weights, *options)
    t, position, speed, velocity, acceleration, length, violations = raw
    sample_cells = position[:, : cells.shape[1]] / scale
    for a in (t, position, sample_cells, speed, velocity, acceleration):
        a.flags.writeable = False
    return Trajectory(
        t=t,
        position=position,
        cells=sample_cells,
        speed=speed,
        velocity=velocity,
        acceleration=acceleration,
        duration=float(t[-1]),
        length=float(length),
        violations=tuple(LimitViolation(*v) for v in violations),
        vehicle=vehicle,
    )


def check(
    path_or_trajectory: Any,
    vehicle: Vehicle,
    *,
    t: Any = None,
    cell_size: float = 1.0,
    vertical_cell: Optional[float] = None,
) -> tuple[LimitViolation, ...]:
    """The limits of ``vehicle`` that a trajectory, or a path flown at given times, breaks.

    A path without ``t`` is checked only for what its geometry forces (the turn radius, and
    corners for a vehicle with ``min_speed > 0``). From positions and times alone each piece's
    speed is its length over its duration, the tangential acceleration the change of
    consecutive pieces' speeds over the time between their midpoints, the lateral one the
    slowest speed at a sample that its two pieces allow within ``max_accel``, squared, times the
    curvature (so it is reported only when certain). The given times and coordinates are
    granted 4 ulps of rounding each: a limit counts as broken only when every value that rounding
    leaves possible breaks it, so a trajectory :func:`time_parametrize` calls feasible passes.

    Parameters
    ----------
    path_or_trajectory : Trajectory or array_like
        A :class:`Trajectory` (its positions and times), or a path in cell units (N, 2) or
        (N, 3).
    vehicle : Vehicle
        The limits.
    t : array_like, optional
        Seconds, one per point of a path, increasing.
    cell_size : float, default 1.0
        Metres per cell, for a path.
    vertical_cell : float, optional
        Metres per voxel layer, for a path; default ``cell_size``.

    Returns
    -------
    tuple of LimitViolation
        Empty when the vehicle can fly it.

    Raises
    ------
    ValueError
        If the path has fewer than two points or is not (N, 2) / (N, 3), or ``t`` does not
        match it.
    TypeError
        If ``vehicle`` is not a :class:`Vehicle`.

    Examples
    --------
    >>> from uavplan.flight import Vehicle, check
    >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
    >>> check([[0, 0], [10, 0]], quad, t=[0, 1])
    (LimitViolation(index=0, limit='max_speed', value=10.0, bound=3.0),)
    >>> plane = Vehicle(max_speed=15.0, max_accel=3.0, max_climb_rate=3.0, max_descent_rate=3.0,
    ...                 min_turn_radius=15.0, min_speed=8.0)
    >>> [v.limit for v in check([[0, 0], [10, 0], [10, 10]], plane, cell_size=5.0)]
    ['min_turn_radius']
    """
    vehicle = _vehicle(vehicle)
    if isinstance(path_or_trajectory, Trajectory):
        metres, times = np.ascontiguousarray(path_or_trajectory.position), np.asarray(path_or_trajectory.t)
    else:
        _, metres, _ = _metres(path_or_trajectory, cell_size, vertical_cell, "path_or_trajectory")
        times = None if t is None else np.ascontiguousarray(np.asarray(t, dtype=np.float64))
    found = _core.check_limits(metres, vehicle._limits(), times)
    return tuple(LimitViolation(*v) for v in found)


def _vehicle(vehicle: Any) -> Vehicle:
    if not isinstance(vehicle, Vehicle):
        raise TypeError(f"vehicle: expected a uavplan.flight.Vehicle, got {type(vehicle).__name__}")
    return vehicle


def _scale(ndim: int, cell_size: float, vertical_cell: Optional[float]) -> np.ndarray:
    size = positive("cell_size", cell_size)
    height = size if vertical_cell is None else positive("vertical_cell", vertical_cell)
    return np.array([size, size, height][:ndim])


def _metres(
    path: Any, cell_size: float, vertical_cell: Optional[float], what: str = "path"
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(cells, metres, metres per cell along each axis) of a path in cell units (the argument
    ``what``)."""
    cells = points(what, getattr(path, "path", path))
    if len(cells) < 2:
        raise ValueError(f"{what}: a trajectory needs at least two points, got {len(cells)}")
    scale = _scale(cells.shape[1], cell_size, vertical_cell)
    with np.errstate(over="ignore", invalid="ignore"):
        metres = np.ascontiguousarray(cells * scale)
    if np.isfinite(cells).all():
        _within_span(metres, cell_size, vertical_cell)
    return cells, metres, scale


def _within_span(metres: np.ndarray, cell_size: float, vertical_cell: Optional[float]) -> None:
    if not (np.abs(metres) <= SPAN).all():
        raise ValueError(
            f"cell_size: {cell_size!r} m per cell (vertical_cell {vertical_cell!r}) puts the path beyond {SPAN:g} m "
            f"from the origin; accepted: sizes that keep every coordinate within +-{SPAN:g} m"
        )


#: A uniform cubic B-spline segment's control points (rows) as its cubic Bezier's (the paper's
#: basis matrix, method 1).
_BSPLINE_TO_BEZIER = np.array([[1, 4, 1, 0], [0, 4, 2, 0], [0, 2, 4, 0], [0, 1, 4, 1]]) / 6.0


def _curve(path: Any) -> Optional[tuple[np.ndarray, np.ndarray]]:
    """(control points (P, m + 1, d) in cells, weights (P, m + 1)) of the continuous curve a
    smoother's result describes, as rational Bezier pieces; None for points."""
    from .methods.terrain_3d import BezierResult
    from .postprocess import FilletResult, SmoothResult

    smooth = getattr(path, "smooth", None)
    if isinstance(smooth, (SmoothResult, FilletResult)):
        path = smooth
    if isinstance(path, FilletResult):
        return np.asarray(path.controls, dtype=np.float64), np.asarray(path.weights, dtype=np.float64)
    if isinstance(path, SmoothResult) and not path.fallback and len(path.control_points) >= 4:
        c = np.asarray(path.control_points, dtype=np.float64)
        windows = np.stack([c[:-3], c[1:-2], c[2:-1], c[3:]], axis=1)
        controls = np.einsum("ij,pjd->pid", _BSPLINE_TO_BEZIER, windows)
    elif isinstance(path, BezierResult) and path.outcome != "polyline" and len(path.controls):
        controls = np.asarray(path.controls, dtype=np.float64)
    elif isinstance(path, (SmoothResult, BezierResult)):
        p = points("path", path.points)
        controls = np.stack([p[:-1], p[1:]], axis=1)
    else:
        return None
    if len(controls) == 0:
        raise ValueError("path: a trajectory needs at least two points, got a curve of none")
    return controls, np.ones(controls.shape[:2])


from .trajectory import CertificateFailure, Corridor, PolyTrajectory, corridor, min_snap  # noqa: E402  (re-export)
