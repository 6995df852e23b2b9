"""Path post-processing: improved Floyd pruning and cubic B-spline smoothing (paper, method 1).

Both stages are path-to-path functions on an occupancy grid. Collisions follow
:func:`uavplan.line_of_sight`: cell ``c`` is the unit square (cube) centred on ``c``; without
``corner_cutting`` touching a blocked cell counts, with it only entering its interior does.

``radius`` (cells) is a guarantee on the continuous result: with ``radius > 0`` a segment is
accepted only if its exact Euclidean distance to every blocked cell's square (cube) and to the
grid's outside is >= ``radius`` (:func:`uavplan.clearance`; up to 1e-9 cells of rounding), and
``corner_cutting`` is moot. The input should itself keep the radius (plan it with
``astar(..., radius=r)``), otherwise its failing segments are kept as they are.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from . import _core
from ._args import flag, integer, occupancy, real
from ._args import points as as_points

__all__ = ["FilletResult", "SmoothResult", "bspline", "fillet", "prune_floyd"]


@dataclass(frozen=True)
class SmoothResult:
    """Outcome of :func:`bspline`.

    ``points`` is the sampled curve as a ``(K, d)`` float64 array from the first waypoint to the
    last (both exact), or the waypoint polyline itself when ``fallback``. ``control_points`` are
    the control points of that curve: the first and last repeated three times (clamping), plus
    those the repair added (two per flanked corner, a corner repeated three times where it had to
    be made sharp); for a fallback they are the waypoints. ``collision_free`` tells whether every
    consecutive pair of ``points`` passes the call's test (:func:`uavplan.line_of_sight` with its
    corner rule, or with ``radius`` the exact clearance plus that chord's deviation bound); it is true unless ``fallback`` is set and the waypoint polyline itself
    collides. ``repairs`` counts the refits. ``length`` is the polyline length of ``points``.
    ``max_curvature`` (1/cells) is the largest analytic curvature ``|P' x P''| / |P'|^3`` of the
    continuous curve, maximised over each curved segment (not only at the samples); it is
    ``inf`` when a sharp corner turns, or when a fallback polyline does. ``max_chord_deviation`` (cells) bounds how far the continuous curve strays
    from the polyline through ``points``: the collision check covers that polyline, so the
    curve's clearance is at least the polyline's minus this bound (0 for a fallback).
    """

    points: np.ndarray = field(repr=False)
    control_points: np.ndarray = field(repr=False)
    collision_free: bool
    repairs: int
    fallback: bool
    length: float
    max_curvature: float
    max_chord_deviation: float


def prune_floyd(
    grid: Any,
    path: Any,
    *,
    corner_cutting: bool = False,
    radius: float = 0.0,
    threshold: Optional[float] = None,
    unknown: Optional[str] = None,
) -> np.ndarray:
    """Remove redundant waypoints from ``path`` (paper: improved Floyd algorithm).

    ``grid`` is an :class:`OccupancyGrid` or an array indexed ``[x, y]`` / ``[x, y, z]``
    (nonzero = blocked; ``threshold`` and ``unknown`` as for :func:`uavplan.astar`); ``path`` is an ``(N, d)`` array of points in cell units, such as
    ``astar(...).path``. Straight runs are merged, then each waypoint is connected to the farthest
    later one in line of sight; this is done from the start and from the goal and the shorter
    result (tie: fewer waypoints) is returned as a new ``(M, d)`` float64 array.

    The result starts and ends at the input's end points, is never longer than the input, and
    each of its segments passes :func:`uavplan.line_of_sight`, or with ``radius > 0`` keeps
    clearance >= ``radius`` (unless it is a segment of the input that already fails the test:
    such segments are kept unchanged). The interpreter is released during the work.
    """
    return _core.prune_floyd(
        occupancy(grid, None, "prune_floyd", threshold, unknown),
        as_points("path", path),
        corner_cutting=flag("corner_cutting", corner_cutting),
        radius=real("radius", radius),
    )


def bspline(
    grid: Any,
    waypoints: Any,
    *,
    samples_per_segment: int = 20,
    corner_cutting: bool = False,
    radius: float = 0.0,
    max_repairs: int = 50,
    threshold: Optional[float] = None,
    unknown: Optional[str] = None,
) -> SmoothResult:
    """Smooth ``waypoints`` into a uniform cubic B-spline whose samples never collide.

    The waypoints (typically from :func:`prune_floyd`) are the control points of the paper's
    matrix form ``P(t) = 1/6 [t^3 t^2 t 1] M [P0 P1 P2 P3]^T``, one segment per four consecutive
    control points; the first and last are tripled so that the curve starts and ends exactly on
    them. Each segment is sampled at ``t = 0, 1/s, ..., 1`` (``s = samples_per_segment``); a run of
    segments whose control points all lie on one leg is a straight piece of that leg and is
    sampled evenly along it (keeping only its end points if rounding would make the interior
    samples collide). Every consecutive pair of returned points is checked with
    :func:`uavplan.line_of_sight`: the guarantee is on the returned samples and the straight
    segments between them; the continuous curve lies within ``max_chord_deviation`` cells of
    those segments (a bound from the control points' second differences, reported in the result),
    so it keeps that much less clearance than the sampled path at worst. With ``radius > 0`` each
    chord must instead keep clearance >= ``radius`` plus its own deviation bound, so the
    continuous curve itself keeps ``radius`` from the blocked squares (cubes) and the border.

    Repair: where the samples collide, the corners shaping the offending segments are flanked by
    control points on their legs at 1/4, 1/8, ... 1/2048 of the leg, which pulls the curve onto
    the polyline there; one step further a corner is made sharp (tripled: the curve passes
    through it along its legs, as needed where a corner-cutting leg passes exactly through the
    corner between two blocked cells). The curve is refitted each time, up to ``max_repairs``
    times. If it still collides, the waypoint polyline itself is returned with
    ``fallback=True``; with a collision-free polyline and enough repairs this does not happen.
    One waypoint gives that point; two give the straight segment. Works in 2D and 3D; the
    interpreter is released during the work. ``threshold`` and ``unknown`` as for
    :func:`uavplan.astar`.
    """
    raw = _core.bspline(
        occupancy(grid, None, "bspline", threshold, unknown),
        as_points("waypoints", waypoints),
        samples_per_segment=_as_int("samples_per_segment", samples_per_segment),
        corner_cutting=flag("corner_cutting", corner_cutting),
        radius=real("radius", radius),
        max_repairs=_as_int("max_repairs", max_repairs),
    )
    points, control, collision_free, repairs, fallback, length, max_curvature, deviation = raw
    points.flags.writeable = False
    control.flags.writeable = False
    return SmoothResult(points, control, collision_free, repairs, fallback, length, max_curvature, deviation)


@dataclass(frozen=True)
class FilletResult:
    """Outcome of :func:`fillet`. ``points`` (K, d): the sampled lines and arcs, or the waypoint
    polyline itself when ``fallback``; ``collision_free``: every consecutive pair passes the
    call's test (with ``radius``, each arc chord keeps ``radius`` plus the arc's sagitta over it,
    so the arcs themselves keep it); ``length`` of ``points``; ``max_curvature``: the bound the
    curve keeps (the requested one where a corner was rounded, 0 for a straight path, infinite
    for a fallback polyline that turns); ``reason``: why the bound could not be kept (None
    otherwise)."""

    points: np.ndarray = field(repr=False)
    collision_free: bool
    fallback: bool
    length: float
    max_curvature: float
    reason: Optional[str]


def fillet(
    grid: Any,
    waypoints: Any,
    *,
    max_curvature: float,
    corner_cutting: bool = False,
    radius: float = 0.0,
    threshold: Optional[float] = None,
    unknown: Optional[str] = None,
) -> FilletResult:
    """Smooth ``waypoints`` (typically from :func:`prune_floyd`) with a curvature bound: every
    corner becomes the circular arc of radius ``1 / max_curvature`` (cells) tangent to both legs,
    so the curve is tangent-continuous and its curvature never exceeds ``max_curvature`` (e.g.
    ``cell_size / min_turn_radius`` for a fixed-wing vehicle). Where the waypoints are too close
    for that radius, a corner turns back, or an arc would not keep clear of the obstacles (with
    ``radius``: keep ``radius`` from them), the bound cannot be kept there: the waypoint polyline
    is returned with ``fallback=True`` and ``reason`` says where and why. 2D and 3D (an arc lies
    in its legs' plane); the interpreter is released. ``threshold`` and ``unknown`` as for
    :func:`uavplan.astar`."""
    raw = _core.fillet(
        occupancy(grid, None, "fillet", threshold, unknown),
        as_points("waypoints", waypoints),
        real("max_curvature", max_curvature),
        corner_cutting=flag("corner_cutting", corner_cutting),
        radius=real("radius", radius),
    )
    points, collision_free, fallback, length, bound, reason = raw
    points.flags.writeable = False
    return FilletResult(points, collision_free, fallback, length, bound, reason)


def _as_int(what: str, value: Any) -> int:
    # Beyond any meaningful count; clamped so the core sees a representable (and rejected or
    # effectively unlimited) value instead of an OverflowError.
    return max(-(2**62), min(integer(what, value), 2**62))
