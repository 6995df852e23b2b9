"""Frames: where a grid's cells are in metres (:class:`MapFrame`) and on the Earth
(:class:`GeoFrame`).

Cell ``c`` is the unit square (cube) centred on ``c`` in cell units, so the grid's lower corner is
cell coordinate -0.5 on every axis. A :class:`MapFrame` is the metric frame a robot's map comes
in (ROS ``map_server``: ``resolution`` and the ``origin`` pose of the lower-left pixel's corner;
OctoMap: the tree's resolution and the bounds' corner). A :class:`GeoFrame` places cells on the
WGS84 ellipsoid through a local East-North-Up tangent plane at a geodetic origin; the conversion
is pymap3d's (``enu2geodetic`` / ``geodetic2enu``), installed with the ``geo`` extra.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from ._args import finite as _finite
from ._args import positive as _positive
from ._args import real

__all__ = ["GeoFrame", "MapFrame"]


def _rows(what: str, value: Any, ndim: int) -> np.ndarray:
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != ndim:
        raise ValueError(f"{what}: expected an (N, {ndim}) array of points, got shape {np.shape(value)}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{what}: every coordinate must be finite")
    return arr


def _rotation(yaw_deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    return np.array([[c, -s], [s, c]])


@dataclass(frozen=True)
class MapFrame:
    """The metric frame of a 2D or 3D grid: cell ``(i, j[, k])`` has its centre at
    ``origin[:2] + R(yaw) ((i + 0.5) resolution, (j + 0.5) resolution)`` and, in 3D,
    ``origin[2] + (k + 0.5) vertical_resolution`` metres, with R the counter-clockwise rotation by
    ``yaw_deg``. So ``origin`` is where the grid's lower corner lies (ROS: the lower-left pixel's
    corner, the ``origin`` of a map YAML). ``vertical_resolution`` defaults to ``resolution``.
    """

    resolution: float
    origin: tuple[float, ...] = (0.0, 0.0)
    yaw_deg: float = 0.0
    vertical_resolution: Optional[float] = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "resolution", _positive("resolution", self.resolution))
        if not isinstance(self.origin, Sequence) or len(self.origin) not in (2, 3):
            raise ValueError(f"origin: expected (x, y) or (x, y, z) metres, got {self.origin!r}")
        object.__setattr__(self, "origin", tuple(_finite("origin", v) for v in self.origin))
        object.__setattr__(self, "yaw_deg", _finite("yaw_deg", self.yaw_deg))
        vertical = self.resolution if self.vertical_resolution is None else self.vertical_resolution
        object.__setattr__(self, "vertical_resolution", _positive("vertical_resolution", vertical))

    @property
    def ndim(self) -> int:
        """2 or 3: the dimension of the grids this frame places."""
        return len(self.origin)

    def to_metres(self, cells: Any) -> np.ndarray:
        """Cell coordinates (N, d), fractional allowed, to metres in the map frame (N, d)."""
        c = _rows("cells", cells, self.ndim)
        out = np.empty_like(c)
        out[:, :2] = np.asarray(self.origin[:2]) + ((c[:, :2] + 0.5) * self.resolution) @ _rotation(self.yaw_deg).T
        if self.ndim == 3:
            out[:, 2] = self.origin[2] + (c[:, 2] + 0.5) * self.vertical_resolution
        return out

    def to_cells(self, metres: Any) -> np.ndarray:
        """Metres in the map frame (N, d) to fractional cell coordinates (N, d): the inverse of
        :meth:`to_metres`; round to get the cell that holds a point."""
        m = _rows("metres", metres, self.ndim)
        out = np.empty_like(m)
        out[:, :2] = ((m[:, :2] - np.asarray(self.origin[:2])) @ _rotation(self.yaw_deg)) / self.resolution - 0.5
        if self.ndim == 3:
            out[:, 2] = (m[:, 2] - self.origin[2]) / self.vertical_resolution - 0.5
        return out


@dataclass(frozen=True)
class GeoFrame:
    """Cells on the Earth: cell coordinate ``origin_cell`` (default the centre of cell (0, 0, 0))
    lies at latitude ``origin_lat``, longitude ``origin_lon`` (degrees, WGS84) and altitude
    ``origin_alt`` (metres above the ellipsoid, or whatever datum the user keeps: altitudes are
    passed through as offsets). Cells are ``cell_size`` metres across and ``vertical_cell``
    metres high (default ``cell_size``); the grid's +x axis points ``yaw_deg`` counter-clockwise
    from East (0: +x East, +y North, z up). Positions go through a local East-North-Up plane at
    the origin (pymap3d; the ``geo`` extra).
    """

    origin_lat: float
    origin_lon: float
    origin_alt: float
    cell_size: float
    vertical_cell: Optional[float] = None
    yaw_deg: float = 0.0
    origin_cell: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        lat, lon = _finite("origin_lat", self.origin_lat), _finite("origin_lon", self.origin_lon)
        if not -90.0 <= lat <= 90.0:
            raise ValueError(f"origin_lat: expected degrees in [-90, 90], got {self.origin_lat!r}")
        if not -180.0 <= lon <= 180.0:
            raise ValueError(f"origin_lon: expected degrees in [-180, 180], got {self.origin_lon!r}")
        object.__setattr__(self, "origin_lat", lat)
        object.__setattr__(self, "origin_lon", lon)
        object.__setattr__(self, "origin_alt", _finite("origin_alt", self.origin_alt))
        object.__setattr__(self, "cell_size", _positive("cell_size", self.cell_size))
        vertical = self.cell_size if self.vertical_cell is None else self.vertical_cell
        object.__setattr__(self, "vertical_cell", _positive("vertical_cell", vertical))
        object.__setattr__(self, "yaw_deg", _finite("yaw_deg", self.yaw_deg))
        cell = tuple(self.origin_cell)
        if len(cell) == 2:
            cell = (*cell, 0.0)
        if len(cell) != 3:
            raise ValueError(f"origin_cell: expected (x, y) or (x, y, z) cell coordinates, got {self.origin_cell!r}")
        object.__setattr__(self, "origin_cell", tuple(_finite("origin_cell", v) for v in cell))

    @classmethod
    def on_map(cls, frame: MapFrame, lat: float, lon: float, alt: float, *, yaw_deg: float = 0.0) -> GeoFrame:
        """Places a map's metric ``frame`` on the Earth: the map frame's point (0, 0[, 0]) metres
        lies at ``lat``, ``lon``, ``alt`` and its +x axis points ``yaw_deg`` counter-clockwise
        from East."""
        if not isinstance(frame, MapFrame):
            raise TypeError(f"frame: expected a MapFrame, got {type(frame).__name__}")
        zero = frame.to_cells(np.zeros((1, frame.ndim)))[0]
        return cls(
            lat,
            lon,
            alt,
            frame.resolution,
            vertical_cell=frame.vertical_resolution,
            yaw_deg=real("yaw_deg", yaw_deg) + frame.yaw_deg,
            origin_cell=tuple(float(v) for v in zero),
        )

    def to_enu(self, cells: Any) -> np.ndarray:
        """Cell coordinates (N, 2) or (N, 3) to East-North-Up metres (N, 3) from the origin; a 2D
        path lies at the origin's altitude (up = 0)."""
        c = _cells(cells)
        d = c - np.asarray(self.origin_cell)
        enu = np.empty_like(d)
        enu[:, :2] = (d[:, :2] * self.cell_size) @ _rotation(self.yaw_deg).T
        enu[:, 2] = d[:, 2] * self.vertical_cell
        return enu

    def from_enu(self, enu: Any) -> np.ndarray:
        """East-North-Up metres (N, 3) to cell coordinates (N, 3): the inverse of :meth:`to_enu`."""
        e = _rows("enu", enu, 3)
        out = np.empty_like(e)
        out[:, :2] = (e[:, :2] @ _rotation(self.yaw_deg)) / self.cell_size
        out[:, 2] = e[:, 2] / self.vertical_cell
        return out + np.asarray(self.origin_cell)

    def to_geodetic(self, cells: Any) -> np.ndarray:
        """Cell coordinates (N, 2) or (N, 3) to (N, 3) latitude, longitude (degrees) and
        altitude (metres)."""
        pymap3d = _pymap3d()
        e, n, u = self.to_enu(cells).T
        lat, lon, alt = pymap3d.enu2geodetic(e, n, u, self.origin_lat, self.origin_lon, self.origin_alt)
        return np.column_stack([np.atleast_1d(lat), np.atleast_1d(lon), np.atleast_1d(alt)]).astype(np.float64)

    def from_geodetic(self, points: Any) -> np.ndarray:
        """(N, 3) latitude, longitude, altitude to cell coordinates (N, 3): the inverse of
        :meth:`to_geodetic`."""
        pymap3d = _pymap3d()
        p = _rows("points", points, 3)
        if (np.abs(p[:, 0]) > 90).any():
            raise ValueError("points: latitudes must lie in [-90, 90] degrees")
        e, n, u = pymap3d.geodetic2enu(p[:, 0], p[:, 1], p[:, 2], self.origin_lat, self.origin_lon, self.origin_alt)
        return self.from_enu(np.column_stack([np.atleast_1d(e), np.atleast_1d(n), np.atleast_1d(u)]))


def _cells(cells: Any) -> np.ndarray:
    arr = np.asarray(cells, dtype=np.float64)
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] not in (2, 3):
        raise ValueError(f"cells: expected an (N, 2) or (N, 3) array of cell coordinates, got shape {np.shape(cells)}")
    if not np.isfinite(arr).all():
        raise ValueError("cells: every coordinate must be finite")
    if arr.shape[1] == 2:
        arr = np.column_stack([arr, np.zeros(len(arr))])
    return arr


def _pymap3d():
    try:
        import pymap3d
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("uavplan.geo needs pymap3d: pip install 'uavplan[geo]'") from None
    return pymap3d
