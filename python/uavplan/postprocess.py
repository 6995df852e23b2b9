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

    Attributes
    ----------
    points : numpy.ndarray of float64, shape (K, d)
        The sampled curve from the first waypoint to the last (both exact), or the waypoint
        polyline itself when ``fallback``.
    control_points : numpy.ndarray of float64
        The control points of that curve: the first and last repeated three times (clamping),
        plus those the repair added (two per flanked corner, a corner repeated three times
        where it had to be made sharp); for a fallback they are the waypoints.
    collision_free : bool
        Whether every consecutive pair of ``points`` passes the call's test
        (:func:`uavplan.line_of_sight` with its corner rule, or with ``radius`` the exact
        clearance plus that chord's deviation bound); true unless ``fallback`` is set and the
        waypoint polyline itself collides.
    repairs : int
        The refits made.
    fallback : bool
        The curve still collided after ``max_repairs``: ``points`` is the polyline.
    length : float
        The polyline length of ``points``, in cells.
    max_curvature : float
        The largest analytic curvature ``|P' x P''| / |P'|^3`` of the continuous curve in
        1/cells, maximised over each curved segment (not only at the samples); ``inf`` when a
        sharp corner turns, or when a fallback polyline does.
    max_chord_deviation : float
        A bound (cells) on how far the continuous curve strays from the polyline through
        ``points``: the collision check covers that polyline, so the curve's clearance is at
        least the polyline's minus this bound (0 for a fallback).

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.postprocess import bspline
    >>> fit = bspline(np.zeros((5, 5)), [[0, 0], [2, 4], [4, 0]], samples_per_segment=4)
    >>> fit.points.shape[1], fit.repairs, bool(np.isfinite(fit.max_curvature))
    (2, 0, True)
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
    """Remove redundant waypoints from ``path`` (paper, method 1: the improved Floyd algorithm).

    Straight runs are merged, then each waypoint is connected to the farthest later one in line
    of sight; this is done from the start and from the goal and the shorter result (tie: fewer
    waypoints) is returned. The interpreter is released during the work.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        An :class:`~uavplan.OccupancyGrid` or an array indexed ``[x, y]`` / ``[x, y, z]``
        (nonzero = blocked).
    path : array_like, shape (N, d)
        Points in cell units, such as ``astar(...).path``.
    corner_cutting : bool, default False
        The collision rule of :func:`uavplan.line_of_sight`: with it only entering a blocked
        cell's open interior collides.
    radius : float, default 0.0
        Clearance in cells: with ``radius > 0`` a segment is accepted only if its exact
        Euclidean distance to every blocked square (cube) and to the grid's outside is
        ``>= radius`` (:func:`uavplan.clearance`, up to 1e-9 cells of rounding);
        ``corner_cutting`` is then moot.
    threshold : float, optional
        For an array, as in :func:`uavplan.astar`: values ``>= threshold`` are blocked.
    unknown : {"blocked", "free"}, optional
        For an array, as in :func:`uavplan.astar`: what negative values and NaN mean.

    Returns
    -------
    numpy.ndarray of float64, shape (M, d)
        A new path that starts and ends at the input's end points, is never longer than the
        input, and each of whose segments passes :func:`uavplan.line_of_sight`, or with
        ``radius > 0`` keeps clearance >= ``radius`` (unless it is a segment of the input that
        already fails the test: such segments are kept unchanged).

    Raises
    ------
    ValueError
        If the points are empty, not finite or of the wrong dimension, ``radius`` is negative
        or not finite, or the array has NaN without ``unknown``.
    IndexError
        If a point lies outside the grid's extent ``[-0.5, n - 0.5]``.
    TypeError
        If an argument has the wrong type.
    KeyboardInterrupt
        On Ctrl-C (the interpreter is released during the work).

    Notes
    -----
    The input should itself keep the radius (plan it with ``astar(..., radius=r)``), otherwise
    its failing segments are kept as they are. The paper runs the pruning "from both the start
    and the goal directions"; docs/interpretation.md ("Pruning and smoothing") says how the two
    are combined.

    Examples
    --------
    >>> import numpy as np
    >>> import uavplan
    >>> from uavplan.postprocess import prune_floyd
    >>> grid = np.zeros((10, 10), dtype=bool)
    >>> grid[4:6, 0:7] = True
    >>> path = uavplan.astar(grid, (1, 1), (8, 1)).path
    >>> len(path)
    16
    >>> prune_floyd(grid, path).tolist()
    [[1.0, 1.0], [3.0, 7.0], [6.0, 7.0], [8.0, 1.0]]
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
    matrix form, one segment per four consecutive control points; the first and last are
    tripled so that the curve starts and ends exactly on them. Works in 2D and 3D; the
    interpreter is released during the work.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        An :class:`~uavplan.OccupancyGrid` or an array indexed ``[x, y]`` / ``[x, y, z]``
        (nonzero = blocked).
    waypoints : array_like, shape (N, d)
        The control points in cell units. One waypoint gives that point; two give the straight
        segment.
    samples_per_segment : int, default 20
        ``s``: each segment is sampled at ``t = 0, 1/s, ..., 1``.
    corner_cutting : bool, default False
        The collision rule of :func:`uavplan.line_of_sight`: with it only entering a blocked
        cell's open interior collides.
    radius : float, default 0.0
        Clearance in cells: each chord between samples must keep clearance >= ``radius`` plus
        its own deviation bound, so the continuous curve itself keeps ``radius`` from the
        blocked squares (cubes) and the border.
    max_repairs : int, default 50
        How many times the curve may be refitted.
    threshold : float, optional
        For an array, as in :func:`uavplan.astar`: values ``>= threshold`` are blocked.
    unknown : {"blocked", "free"}, optional
        For an array, as in :func:`uavplan.astar`: what negative values and NaN mean.

    Returns
    -------
    SmoothResult
        The sampled curve ``points`` and its ``control_points``, whether it is
        ``collision_free``, the ``repairs`` made, whether it fell back to the polyline
        (``fallback``), its ``length``, ``max_curvature`` and ``max_chord_deviation``.

    Raises
    ------
    ValueError
        If the points are empty, not finite or of the wrong dimension, ``radius`` is negative
        or not finite, or the array has NaN without ``unknown``, or ``samples_per_segment`` is not positive.
    IndexError
        If a point lies outside the grid's extent ``[-0.5, n - 0.5]``.
    TypeError
        If an argument has the wrong type.
    KeyboardInterrupt
        On Ctrl-C (the interpreter is released during the work).

    Notes
    -----
    The paper's cubic B-spline, ``P(t) = 1/6 [t^3 t^2 t 1] M [P0 P1 P2 P3]^T`` with ``M`` its
    4x4 basis matrix, ``t`` in [0, 1]. A run of segments whose control points all lie on one leg
    is a straight piece of that leg and is sampled evenly along it (keeping only its end points
    if rounding would make the interior samples collide). Every consecutive pair of returned
    points is checked with :func:`uavplan.line_of_sight`: the guarantee is on the returned
    samples and the straight segments between them; the continuous curve lies within
    ``max_chord_deviation`` cells of those segments (a bound from the control points' second
    differences), so it keeps that much less clearance than the sampled path at worst.

    Repair: where the samples collide, the corners shaping the offending segments are flanked
    by control points on their legs at 1/4, 1/8, ... 1/2048 of the leg, which pulls the curve
    onto the polyline there; one step further a corner is made sharp (tripled: the curve passes
    through it along its legs, as needed where a corner-cutting leg passes exactly through the
    corner between two blocked cells). The curve is refitted each time, up to ``max_repairs``
    times. If it still collides, the waypoint polyline itself is returned with
    ``fallback=True``; with a collision-free polyline and enough repairs this does not happen.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.postprocess import bspline
    >>> grid = np.zeros((10, 10), dtype=bool)
    >>> grid[4:6, 0:7] = True
    >>> fit = bspline(grid, [[1, 1], [3, 7], [6, 7], [8, 1]])
    >>> fit.collision_free, fit.fallback
    (True, False)
    >>> fit.points[0].tolist(), fit.points[-1].tolist()     # the end points are exact
    ([1.0, 1.0], [8.0, 1.0])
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
    """Outcome of :func:`fillet`.

    Attributes
    ----------
    points : numpy.ndarray of float64, shape (K, d)
        The sampled lines and arcs, or the waypoint polyline itself when ``fallback``.
    collision_free : bool
        Every consecutive pair passes the call's test (with ``radius``, each arc chord keeps
        ``radius`` plus the arc's sagitta over it, so the arcs themselves keep it).
    fallback : bool
        The bound could not be kept: ``points`` is the polyline.
    length : float
        The length of ``points``, in cells.
    max_curvature : float
        The bound the curve keeps in 1/cells: the requested one where a corner was rounded, 0
        for a straight path, infinite for a fallback polyline that turns.
    reason : str or None
        Why the bound could not be kept (None otherwise).
    controls : numpy.ndarray of float64, shape (P, 3, d)
        The curve itself, piece by piece, as rational quadratic Bezier control points: an arc
        is (tangent point, corner, tangent point), a line (end, midpoint, end); the polyline's
        lines for a fallback. :func:`uavplan.flight.time_parametrize` flies this curve.
    weights : numpy.ndarray of float64, shape (P, 3)
        Their weights: ``(1, cos(turn / 2), 1)`` for an arc, ones for a line.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.postprocess import fillet
    >>> fillet(np.zeros((5, 5)), [[0, 0], [4, 0]], max_curvature=1.0).max_curvature
    0.0
    """

    points: np.ndarray = field(repr=False)
    collision_free: bool
    fallback: bool
    length: float
    max_curvature: float
    reason: Optional[str]
    controls: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 3, 2)))
    weights: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 3)))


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
    """Smooth ``waypoints`` with a curvature bound: every corner becomes a circular arc.

    Each corner of the waypoint polyline (typically from :func:`prune_floyd`) becomes the arc of
    radius ``1 / max_curvature`` (cells) tangent to both legs, so the curve is
    tangent-continuous and its curvature never exceeds ``max_curvature``. 2D and 3D (an arc lies
    in its legs' plane); the interpreter is released.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        An :class:`~uavplan.OccupancyGrid` or an array indexed ``[x, y]`` / ``[x, y, z]``
        (nonzero = blocked).
    waypoints : array_like, shape (N, d)
        The polyline in cell units.
    max_curvature : float
        The bound in 1/cells, e.g. ``cell_size / min_turn_radius`` for a fixed-wing vehicle;
        finite and > 0.
    corner_cutting : bool, default False
        The collision rule of :func:`uavplan.line_of_sight`: with it only entering a blocked
        cell's open interior collides.
    radius : float, default 0.0
        Clearance in cells: each arc chord keeps ``radius`` plus the arc's sagitta over it, so
        the arcs themselves keep it.
    threshold : float, optional
        For an array, as in :func:`uavplan.astar`: values ``>= threshold`` are blocked.
    unknown : {"blocked", "free"}, optional
        For an array, as in :func:`uavplan.astar`: what negative values and NaN mean.

    Returns
    -------
    FilletResult
        The sampled lines and arcs, or the waypoint polyline itself with ``fallback=True`` and
        a ``reason`` where the bound cannot be kept: the waypoints are too close for that
        radius, a corner turns back, or an arc would not keep clear of the obstacles (with
        ``radius``: keep ``radius`` from them).

    Raises
    ------
    ValueError
        If the points are empty, not finite or of the wrong dimension, ``radius`` is negative
        or not finite, or the array has NaN without ``unknown``, or ``max_curvature`` is not finite and > 0.
    IndexError
        If a point lies outside the grid's extent ``[-0.5, n - 0.5]``.
    TypeError
        If an argument has the wrong type.
    KeyboardInterrupt
        On Ctrl-C (the interpreter is released during the work).

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.postprocess import fillet
    >>> grid = np.zeros((10, 10), dtype=bool)
    >>> grid[4:6, 0:7] = True
    >>> corners = [[1, 1], [3, 7], [6, 7], [8, 1]]
    >>> f = fillet(grid, corners, max_curvature=1.0)
    >>> f.fallback, f.max_curvature, f.reason
    (False, 1.0, None)
    >>> fillet(grid, corners, max_curvature=0.1).reason.startswith("the leg from waypoint")
    True
    """
    raw = _core.fillet(
        occupancy(grid, None, "fillet", threshold, unknown),
        as_points("waypoints", waypoints),
        real("max_curvature", max_curvature),
        corner_cutting=flag("corner_cutting", corner_cutting),
        radius=real("radius", radius),
    )
    points, collision_free, fallback, length, bound, reason, controls, weights = raw
    weights = np.asarray(weights, dtype=np.float64).reshape(-1, 3)
    for a in (points, controls, weights):
        a.flags.writeable = False
    return FilletResult(points, collision_free, fallback, length, bound, reason, controls, weights)


def _as_int(what: str, value: Any) -> int:
    # Beyond any meaningful count; clamped so the core sees a representable (and rejected or
    # effectively unlimited) value instead of an OverflowError.
    return max(-(2**62), min(integer(what, value), 2**62))
