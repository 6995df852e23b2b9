"""Flight: a path in cell units as a trajectory within a vehicle's limits.

:func:`time_parametrize` gives the fastest speed profile along the path (the forward-backward
pass of the Rust core, ``flight::speed_profile``): the vehicle flies the polyline through the
path's points, every interior point limited by the curvature of the circle through it and its
neighbours, a turn of 90 degrees or more is a stop, and climbs and descents are bounded by the
vertical rates. Pass a densely sampled smooth path (the B-spline's or the Bezier's points) to
fly curves; a pruned polyline is flown corner to corner, stopping at sharp corners.
:func:`check` tests the same limits on any path or trajectory.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from . import _core
from ._args import positive, real

__all__ = ["LimitViolation", "Trajectory", "Vehicle", "check", "time_parametrize"]


@dataclass(frozen=True)
class Vehicle:
    """A vehicle's limits in SI units: ``max_speed`` (m/s), ``max_accel`` (tangential, m/s^2),
    ``max_climb_rate`` and ``max_descent_rate`` (m/s), ``max_lateral_accel`` (m/s^2, default
    ``max_accel``: v^2 kappa <= it), ``min_turn_radius`` (m) and ``min_speed`` (m/s) for a
    fixed-wing vehicle that cannot hover (``min_speed > 0`` also makes every sharp corner and
    every stop a violation). Each finite and > 0 (``min_speed`` >= 0, below ``max_speed``)."""

    max_speed: float
    max_accel: float
    max_climb_rate: float
    max_descent_rate: float
    max_lateral_accel: Optional[float] = None
    min_turn_radius: Optional[float] = None
    min_speed: float = 0.0

    def __post_init__(self) -> None:
        for name in ("max_speed", "max_accel", "max_climb_rate", "max_descent_rate"):
            object.__setattr__(self, name, positive(name, getattr(self, name)))
        for name in ("max_lateral_accel", "min_turn_radius"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, positive(name, getattr(self, name)))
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
    """Sample ``index`` breaks ``limit`` (the :class:`Vehicle` field's name): its ``value``
    against the limit's ``bound`` (a turn radius of 0 is a corner)."""

    index: int
    limit: str
    value: float
    bound: float

    def __str__(self) -> str:
        return f"sample {self.index}: {self.limit} {self.bound:g} broken ({self.value:.6g})"


@dataclass(frozen=True)
class Trajectory:
    """A time-parametrised path: ``t`` (N,) seconds, ``position`` (N, 3) metres (cell (0, 0, 0)
    at the origin, x, y scaled by the cell size and z by the vertical cell), ``cells`` (N, d) the
    same samples in cell units (for :mod:`uavplan.export`), ``speed`` (N,), ``velocity`` and
    ``acceleration`` (N, 3; tangential, plus v^2 kappa toward the turn at the path's own turning
    samples), its ``duration`` and
    ``length``, and the ``violations`` of the vehicle's limits that the path itself forces (a
    turn tighter than ``min_turn_radius``, a curve that needs less than ``min_speed``);
    ``feasible`` when there are none."""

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
    """The fastest speed profile of ``vehicle`` along ``path`` (cell coordinates (N, 2) or
    (N, 3), or a result with a ``path``; ``cell_size`` metres across, ``vertical_cell`` high,
    default ``cell_size``), starting at ``start_speed`` and ending at ``end_speed`` (m/s,
    default ``min_speed``: at rest for a multicopter). The path is resampled every ``max_step``
    metres at most (default a twentieth of the distance to brake from ``max_speed``), each piece
    at constant acceleration. A path with fewer than two distinct points is a ValueError."""
    vehicle = _vehicle(vehicle)
    cells, metres, scale = _metres(path, cell_size, vertical_cell)
    if max_step is None:
        max_step = vehicle.max_speed**2 / (2.0 * vehicle.max_accel) / 20.0
    t, position, speed, velocity, acceleration, length, violations = _core.time_parametrize(
        metres,
        vehicle._limits(),
        vehicle.min_speed if start_speed is None else real("start_speed", start_speed),
        vehicle.min_speed if end_speed is None else real("end_speed", end_speed),
        positive("max_step", max_step),
    )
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
    """The limits of ``vehicle`` that a :class:`Trajectory` (its positions and times), or a
    path in cell units flown at times ``t`` (seconds, one per point, increasing), breaks; a path
    without ``t`` is checked only for what its geometry forces (the turn radius, and corners for
    a vehicle with ``min_speed > 0``). From positions and times alone each piece's speed is its
    length over its duration, the tangential acceleration the change of consecutive pieces'
    speeds over the time between their midpoints, the lateral one the slowest speed at a sample
    that its two pieces allow within ``max_accel``, squared, times the curvature (so it is
    reported only when certain)."""
    vehicle = _vehicle(vehicle)
    if isinstance(path_or_trajectory, Trajectory):
        metres, times = np.ascontiguousarray(path_or_trajectory.position), np.asarray(path_or_trajectory.t)
    else:
        _, metres, _ = _metres(path_or_trajectory, cell_size, vertical_cell)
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


def _metres(path: Any, cell_size: float, vertical_cell: Optional[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(cells, metres, metres per cell along each axis) of a path in cell units."""
    cells = np.asarray(getattr(path, "path", path), dtype=np.float64)
    if cells.ndim != 2 or cells.shape[1] not in (2, 3):
        raise ValueError(f"path: expected an (N, 2) or (N, 3) array of cell coordinates, got shape {cells.shape}")
    if len(cells) < 2:
        raise ValueError(f"path: a trajectory needs at least two points, got {len(cells)}")
    scale = _scale(cells.shape[1], cell_size, vertical_cell)
    return cells, np.ascontiguousarray(cells * scale), scale
