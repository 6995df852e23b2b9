"""Trajectories as piecewise polynomials: corridors of free boxes and minimum snap in them.

:func:`corridor` covers a path (cell units, from any planner) with axis-aligned boxes of free
cells, each shrunk by the radius (Liu et al., RA-L 2017, with boxes for polytopes).
:func:`min_snap` flies the path's waypoints as the piecewise polynomial of least squared snap (or
jerk), at rest at both ends, solved in time linear in the pieces (the optimality conditions of
MINCO, Wang et al., T-RO 2022), and certifies it in Bernstein form: each piece's Bezier control
points inside its box prove that the curve keeps the radius, its derivatives' control points
within the limits prove that the vehicle can fly it (docs/interpretation.md, "Minimum snap in
corridors"). Both are re-exported by :mod:`uavplan.flight`.
"""
from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Optional

import numpy as np

from . import _core
from ._args import choice, floats, frozen, integer, occupancy, points, positive, real

if TYPE_CHECKING:
    from .flight import LimitViolation, Trajectory, Vehicle

__all__ = ["CertificateFailure", "Corridor", "PolyTrajectory", "corridor", "min_snap"]


def _flight() -> Any:
    """:mod:`uavplan.flight`, looked up when called: it re-exports this module, so importing it
    here at load time would be an import cycle (the lead may move Vehicle, Trajectory and
    LimitViolation to a module of their own to drop this)."""
    return importlib.import_module(".flight", __package__)


def _radius(radius: Any) -> float:
    r = real("radius", radius)
    if not (math.isfinite(r) and r >= 0):
        raise ValueError(f"radius: expected a finite number >= 0 (cells), got {radius!r}")
    return r


@dataclass(frozen=True)
class Corridor:
    """Boxes of free cells along a path (:func:`corridor`).

    Attributes
    ----------
    waypoints : numpy.ndarray of float64, shape (K + 1, d)
        The path's points with the points added where a segment needed more than one box
        (cell units): box ``k`` holds the straight segment ``waypoints[k]``-``waypoints[k + 1]``.
    lower, upper : numpy.ndarray of float64, shape (K, d)
        The boxes' corners (cell units), already shrunk by the radius: every point of a box
        keeps ``radius`` from every blocked square and the grid's outside (for radius 0 the box
        is open: its boundary may touch them).
    segment : numpy.ndarray of int64, shape (K,)
        The path's segment each box lies on.
    radius : float
        Cells.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.flight import corridor
    >>> c = corridor(np.zeros((6, 4), bool), [[0, 0], [5, 3]])
    >>> len(c), c.lower.tolist(), c.upper.tolist()
    (1, [[-0.5, -0.5]], [[5.5, 3.5]])
    """

    waypoints: np.ndarray = field(repr=False)
    lower: np.ndarray = field(repr=False)
    upper: np.ndarray = field(repr=False)
    segment: np.ndarray = field(repr=False)
    radius: float

    def __len__(self) -> int:
        return len(self.lower)


def corridor(grid: Any, path: Any, *, radius: float = 0.0) -> Corridor:
    """Convex free regions (axis-aligned boxes) along ``path``, each shrunk by ``radius``.

    Each segment is covered by the fewest cells whose squares (cubes) hold it with a margin of
    ``radius``; when one of them is blocked or outside the grid the segment is cut in halves
    until every piece has its cells. Each box then grows face by face, one layer of free cells
    at a time, up to 8 layers a face. Consecutive boxes share the waypoint between them, so they
    overlap.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        2D or 3D, indexed ``[x, y]`` / ``[x, y, z]``, nonzero = blocked.
    path : array_like or result
        Cell coordinates (N, d), or a result with a ``path``.
    radius : float, default 0.0
        Cells, measured as :func:`uavplan.clearance` measures: to the blocked cells' squares
        (cubes) and the grid's outside.

    Returns
    -------
    Corridor

    Raises
    ------
    ValueError
        If the path does not match the grid or has fewer than two points, ``radius`` is
        negative, or a segment has no box (it passes within ``radius`` of a blocked square or
        the border, or an obstacle's corner nearer than an axis-aligned box can follow; the
        message names the segment and the point).
    IndexError
        If a point lies outside the grid.
    TypeError
        If an argument has the wrong type.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.flight import corridor
    >>> grid = np.zeros((7, 7), bool)
    >>> grid[2:5, 2:5] = True                    # a block in the middle
    >>> c = corridor(grid, [[0, 0], [6, 0], [6, 6]], radius=0.25)
    >>> c.lower.tolist(), c.upper.tolist()
    ([[-0.25, -0.25], [4.75, -0.25]], [[6.25, 1.25], [6.25, 6.25]])
    """
    r = _radius(radius)
    g = occupancy(grid, None, "corridor")
    cells = points("path", getattr(path, "path", path))
    waypoints, lower, upper, segment = _core.corridor(g, cells, r)
    return Corridor(
        waypoints=frozen(waypoints),
        lower=frozen(lower),
        upper=frozen(upper),
        segment=frozen(np.asarray(segment, dtype=np.int64)),
        radius=r,
    )


@dataclass(frozen=True)
class CertificateFailure:
    """A piece of a :class:`PolyTrajectory` whose certificate fails, and why.

    Attributes
    ----------
    piece : int
        The piece.
    kind : str
        ``"no_box"`` (no free box holds the path's segment at the radius), ``"outside"`` (its
        control points leave its box even after splitting), or the :class:`~uavplan.flight.Vehicle`
        limit its control points cannot prove (``min_speed`` and ``min_turn_radius``: a
        trajectory at rest at both ends proves neither).
    time : float
        Seconds from the start, where it fails.
    value, bound : float
        The bound the control points prove against the limit (for ``"outside"``, cells beyond
        the box against 0; for ``"no_box"``, 0 against the radius).

    Examples
    --------
    >>> from uavplan.flight import CertificateFailure
    >>> str(CertificateFailure(2, "max_speed", 4.5, 3.2, 3.0))
    'piece 2 at 4.5 s: max_speed 3 not proven (control points give 3.2)'
    """

    piece: int
    kind: str
    time: float
    value: float
    bound: float

    def __str__(self) -> str:
        if self.kind == "no_box":
            return f"piece {self.piece} at {self.time:g} s: no free box holds its segment at radius {self.bound:g}"
        if self.kind == "outside":
            return f"piece {self.piece} at {self.time:g} s: a control point lies {self.value:.3g} cells outside its box"
        return f"piece {self.piece} at {self.time:g} s: {self.kind} {self.bound:g} not proven (control points give {self.value:.6g})"


@dataclass(frozen=True)
class PolyTrajectory:
    """A piecewise polynomial trajectory in metres (:func:`min_snap`).

    Piece ``i`` runs from ``breaks[i]`` to ``breaks[i + 1]`` seconds as
    ``sum_k coefficients[i, k] * tau**k`` with ``tau = (t - breaks[i]) / durations[i]``.

    Attributes
    ----------
    durations : numpy.ndarray of float64, shape (M,)
        Seconds per piece.
    coefficients : numpy.ndarray of float64, shape (M, c, 3)
        Metres, in normalised time (c = 8 for snap, 6 for jerk); z is 0 on a 2D path.
    waypoints : numpy.ndarray of float64, shape (M + 1, d)
        The pieces' end points in cell units: the path's points and the points added where a
        piece was split.
    segment : numpy.ndarray of int64, shape (M,)
        The path's segment each piece lies on.
    lower, upper : numpy.ndarray of float64, shape (M, d)
        Each piece's corridor box (cell units, shrunk by the radius); NaN without a grid.
    piece_certified : numpy.ndarray of bool, shape (M,)
        Whether each piece's certificate holds.
    failures : tuple of CertificateFailure
        The certificates that fail, where and why.
    violations : tuple of LimitViolation
        The limits broken at 33 samples of every piece (``index`` = the piece): certain, where
        a failed certificate is only unproven.
    length : float
        Metres.
    order : str
        ``"snap"`` or ``"jerk"``.
    vehicle : Vehicle
        The limits.
    scale : numpy.ndarray of float64, shape (d,)
        Metres per cell along each axis.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.flight import Vehicle, min_snap
    >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
    >>> tr = min_snap([[0, 0], [10, 0], [10, 10]], quad)
    >>> tr.certified, tr.feasible, len(tr.durations)
    (True, True, 2)
    >>> tr.evaluate(0.0).tolist(), bool(np.allclose(tr.evaluate(tr.duration, derivative=1), 0))
    ([0.0, 0.0, 0.0], True)
    """

    durations: np.ndarray = field(repr=False)
    coefficients: np.ndarray = field(repr=False)
    waypoints: np.ndarray = field(repr=False)
    segment: np.ndarray = field(repr=False)
    lower: np.ndarray = field(repr=False)
    upper: np.ndarray = field(repr=False)
    piece_certified: np.ndarray = field(repr=False)
    failures: tuple[CertificateFailure, ...]
    violations: tuple[LimitViolation, ...]
    length: float
    order: str
    vehicle: Vehicle = field(repr=False)
    scale: np.ndarray = field(repr=False)

    @property
    def duration(self) -> float:
        """Seconds."""
        return float(self.breaks[-1])

    @property
    def breaks(self) -> np.ndarray:
        """The pieces' start times and the end time, seconds, shape (M + 1,)."""
        return np.concatenate(([0.0], np.cumsum(self.durations)))

    @property
    def feasible(self) -> bool:
        """Whether no limit is broken at the check samples."""
        return not self.violations

    @property
    def certified(self) -> bool:
        """Whether every piece's certificate holds: the control points prove that the curve
        stays in its boxes (with a grid) and within the vehicle's limits."""
        return bool(self.piece_certified.all()) and not self.failures

    def evaluate(self, t: Any, derivative: int = 0) -> np.ndarray:
        """Position (metres) or its ``derivative`` (0 to 4) in time at ``t`` seconds.

        Parameters
        ----------
        t : float or array_like
            Seconds from 0 to :attr:`duration`.
        derivative : int, default 0
            0 position, 1 velocity, 2 acceleration, 3 jerk, 4 snap.

        Returns
        -------
        numpy.ndarray of float64
            Shape (3,) for a scalar ``t``, else ``t.shape + (3,)``.

        Raises
        ------
        ValueError
            If a time is outside [0, duration] or ``derivative`` is not 0 to 4.
        TypeError
            If ``t`` is not numbers or ``derivative`` not an integer.

        Examples
        --------
        >>> from uavplan.flight import Vehicle, min_snap
        >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
        >>> tr = min_snap([[0, 0], [4, 0]], quad, durations=[2.0], order="jerk")
        >>> tr.evaluate([0.0, 1.0, 2.0])[:, 0].tolist()    # the quintic 10 s^3 - 15 s^4 + 6 s^5
        [0.0, 2.0, 4.0]
        """
        r = integer("derivative", derivative, 0, 5)
        times = floats("t", t, "a time or an array")
        end = self.duration
        if not (np.isfinite(times).all() and (times >= 0).all() and (times <= end).all()):
            raise ValueError(f"t: expected times from 0 to the duration {end:g} s")
        flat = times.reshape(-1)
        breaks = self.breaks
        piece = np.clip(np.searchsorted(breaks, flat, side="right") - 1, 0, len(self.durations) - 1)
        dt = self.durations[piece]
        tau = np.clip((flat - breaks[piece]) / dt, 0.0, 1.0)
        coef = self.coefficients[piece]
        out = np.zeros((len(flat), 3))
        for k in range(coef.shape[1] - 1, r - 1, -1):
            out = out * tau[:, None] + math.perm(k, r) * coef[:, k, :]
        out /= (dt**r)[:, None]
        return out.reshape(times.shape + (3,))

    def sample(self, dt: float = 0.1) -> Trajectory:
        """The trajectory sampled every ``dt`` seconds (and at its end), as a
        :class:`~uavplan.flight.Trajectory`.

        Positions, velocities and accelerations are the polynomial's own (not differences);
        ``violations`` are the polynomial's, ``index`` the first sample of the piece.

        Parameters
        ----------
        dt : float, default 0.1
            Seconds; at most 20 million samples.

        Returns
        -------
        Trajectory

        Raises
        ------
        ValueError
            If ``dt`` is not a number > 0 or gives more than 20 million samples.

        Examples
        --------
        >>> from uavplan.flight import Vehicle, min_snap
        >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
        >>> tr = min_snap([[0, 0], [4, 0]], quad, durations=[2.0]).sample(0.5)
        >>> tr.t.tolist(), tr.position[-1].tolist(), float(tr.speed[0])
        ([0.0, 0.5, 1.0, 1.5, 2.0], [4.0, 0.0, 0.0], 0.0)
        """
        flight = _flight()
        step = positive("dt", dt)
        end = self.duration
        if end / step > 2e7:
            raise ValueError(f"dt: {dt!r} s gives more than 20 million samples over {end:g} s")
        t = np.arange(0.0, end, step)
        t = np.append(t[t < end], end)
        position = self.evaluate(t)
        velocity = self.evaluate(t, 1)
        acceleration = self.evaluate(t, 2)
        d = len(self.scale)
        first = np.searchsorted(t, self.breaks[:-1])
        violations = tuple(
            flight.LimitViolation(int(min(first[v.index], len(t) - 1)), v.limit, v.value, v.bound)
            for v in self.violations
        )
        return flight.Trajectory(
            t=frozen(t),
            position=frozen(position),
            cells=frozen(position[:, :d] / self.scale),
            speed=frozen(np.linalg.norm(velocity, axis=1)),
            velocity=frozen(velocity),
            acceleration=frozen(acceleration),
            duration=end,
            length=self.length,
            violations=violations,
            vehicle=self.vehicle,
        )


def min_snap(
    path: Any,
    vehicle: Vehicle,
    *,
    grid: Any = None,
    radius: float = 0.0,
    order: str = "snap",
    durations: Any = None,
    cell_size: float = 1.0,
    vertical_cell: Optional[float] = None,
) -> PolyTrajectory:
    """The minimum-snap (or minimum-jerk) piecewise polynomial through ``path``'s waypoints.

    The trajectory minimises the integral of the squared snap (jerk) through the waypoints, at
    rest at both ends (velocity, acceleration and jerk zero), one polynomial of degree 7 (5) a
    segment, continuous up to the 6th (4th) derivative at the interior waypoints. The optimality
    conditions are a banded linear system (MINCO, Wang et al., T-RO 2022), factored in time
    linear in the pieces.

    ``durations`` fix the timing. Without them the durations come from a speed profile along
    the polyline (speed, climb and descent caps, accelerating at half the acceleration limit)
    and are stretched, piece by piece, wherever a certificate of a limit fails, then uniformly
    (which keeps the shape) until every piece's limits are proven. With ``grid``, every piece
    must stay in its box of :func:`corridor`: a piece whose control points leave its box is
    split at its segment's midpoint (an added waypoint) and solved again. After 24 rounds the
    certificates still failing are listed in ``failures``.

    Parameters
    ----------
    path : array_like or result
        Cell coordinates (N, 2) or (N, 3), or a result with a ``path``; repeated consecutive
        points are one waypoint unless ``durations`` are given.
    vehicle : Vehicle
        The limits.
    grid : OccupancyGrid or array_like, optional
        Keep the trajectory in the free boxes of :func:`corridor` (the path's dimension).
    radius : float, default 0.0
        Cells, with ``grid``: the clearance from every blocked square and the grid's outside.
    order : {"snap", "jerk"}, default "snap"
        The derivative minimised.
    durations : array_like, optional
        Seconds, one per segment (N - 1), each > 0.
    cell_size : float, default 1.0
        Metres per cell.
    vertical_cell : float, optional
        Metres per voxel layer; default ``cell_size``.

    Returns
    -------
    PolyTrajectory

    Raises
    ------
    ValueError
        If the path has fewer than two (distinct) points or does not match the grid,
        ``durations`` are not N - 1 numbers > 0, ``radius`` is negative or given without a
        grid, ``order`` is unknown, or a size is out of range.
    IndexError
        If a point lies outside the grid.
    TypeError
        If ``vehicle`` is not a :class:`~uavplan.flight.Vehicle` or an argument has the wrong
        type.
    KeyboardInterrupt
        On Ctrl-C.

    Notes
    -----
    The certificates: on each piece the polynomial is written in Bernstein form; the curve lies
    in the convex hull of its control points, and so do its derivatives' curves in the hulls of
    the derivatives' control points. A piece is contained when all its position control points
    lie in its box; its speed is at most the largest norm of its velocity control points (the
    norm is convex, so its maximum over the hull is at a control point), its climb and descent
    rates at most the largest vertical component, and both its tangential and its lateral
    acceleration at most the largest norm of its acceleration control points, which must be
    within ``min(max_accel, max_lateral_accel)`` (conservative: the two parts are not split).
    A test that fails on the whole piece is tried again on its halves (de Casteljau), up to 64
    parts. ``min_speed > 0`` and ``min_turn_radius`` are never certified: the trajectory is at
    rest at both ends. Containment is proven for the control points as computed (rounding of
    the order of 1e-15 relative is not bounded).

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.flight import Vehicle, min_snap
    >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
    >>> grid = np.zeros((12, 12), bool)
    >>> grid[3:9, 3:9] = True
    >>> tr = min_snap([[1, 1], [10, 1], [10, 10]], quad, grid=grid, radius=0.4, cell_size=2.0)
    >>> tr.certified, tr.failures, len(tr.durations) > 2      # pieces split to stay in the boxes
    (True, (), True)
    """
    flight = _flight()
    vehicle = flight._vehicle(vehicle)
    kind = choice("order", order, ("snap", "jerk"))
    r = _radius(radius)
    cells, _, scale = flight._metres(path, cell_size, vertical_cell)
    g = None
    if grid is not None:
        g = occupancy(grid, cells.shape[1], "min_snap")
    elif r > 0:
        raise ValueError("radius: a clearance needs the grid it is measured in; pass grid=")
    times = None
    if durations is not None:
        times = floats("durations", durations, "a 1-D array")
        if times.ndim != 1:
            raise ValueError(f"durations: expected a 1-D array of seconds, got shape {times.shape}")
        times = np.ascontiguousarray(times)
    full = (float(scale[0]), float(scale[1]), float(scale[2]) if len(scale) == 3 else 1.0)
    (
        piece_durations,
        coefficients,
        waypoints,
        segment,
        lower,
        upper,
        certified,
        failures,
        violations,
        length,
    ) = _core.min_snap(cells, vehicle._limits(), full, kind, times, g, r)
    return PolyTrajectory(
        durations=frozen(piece_durations),
        coefficients=frozen(coefficients),
        waypoints=frozen(waypoints),
        segment=frozen(np.asarray(segment, dtype=np.int64)),
        lower=frozen(lower),
        upper=frozen(upper),
        piece_certified=frozen(np.asarray(certified, dtype=bool)),
        failures=tuple(CertificateFailure(*f) for f in failures),
        violations=tuple(flight.LimitViolation(*v) for v in violations),
        length=float(length),
        order=kind,
        vehicle=vehicle,
        scale=frozen(scale.astype(np.float64)),
    )
