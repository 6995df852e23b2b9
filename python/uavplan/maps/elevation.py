"""Elevation models: a height field (a DEM) as the 3D terrain grid of method 3.

Voxel ``(x, y, k)`` spans the altitudes ``[z0 + k v, z0 + (k + 1) v)`` with ``v`` the vertical
cell and ``z0`` one vertical cell below the lowest height, so that the bottom layer is ground
everywhere, as in the paper's maps. It is blocked when any part of it lies below the surface
raised by ``clearance``: ``z0 + k v < heights[x, y] + clearance``. Heights are metres at the
cell centres; :func:`load_dem` reads a GeoTIFF (or any raster rasterio reads) into them.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any, Optional, Union

import numpy as np

from .._args import positive as _positive
from .._args import real
from ..geo import MapFrame

__all__ = ["Dem", "TerrainMap", "load_dem", "terrain_from_heights"]


@dataclass(frozen=True)
class TerrainMap:
    """A height field as voxels: ``grid`` (bool ``[x, y, z]``, blocked = ground) and its
    ``frame`` (:class:`uavplan.geo.MapFrame`, 3D: cell size, vertical cell and the lower corner
    ``origin``, whose z is ``z0``)."""

    grid: np.ndarray = field(repr=False)
    frame: MapFrame

    def altitude(self, z: Any) -> np.ndarray:
        """The altitude (metres) of the centre of voxel layer ``z`` (fractional allowed)."""
        return self.frame.origin[2] + (np.asarray(z, dtype=np.float64) + 0.5) * self.frame.vertical_resolution


def terrain_from_heights(
    heights: Any,
    *,
    cell_size: float,
    vertical_cell: Optional[float] = None,
    clearance: float = 0.0,
    top: Optional[float] = None,
    origin: tuple[float, float] = (0.0, 0.0),
) -> TerrainMap:
    """The voxel terrain of a height field ``heights[x, y]`` (metres, finite; x east, y north,
    ``cell_size`` metres apart; the module docstring gives the voxel rule). ``vertical_cell``
    defaults to ``cell_size``; ``clearance`` (metres, >= 0) raises the blocked surface, e.g. a
    minimum height above ground; ``top`` (metres) is the altitude the grid reaches up to (default:
    the highest point plus ``clearance`` plus the relief again, at least ten vertical cells above
    it); ``origin`` (metres) is the lower-left corner of cell (0, 0) in the map frame."""
    h = np.asarray(heights, dtype=np.float64)
    if h.ndim != 2 or 0 in h.shape:
        raise ValueError(f"heights: expected a non-empty 2D array [x, y] of metres, got shape {np.shape(heights)}")
    if not np.isfinite(h).all():
        raise ValueError("heights: every height must be finite (fill or crop a DEM's no-data cells first)")
    size = _positive("cell_size", cell_size)
    v = size if vertical_cell is None else _positive("vertical_cell", vertical_cell)
    lift = real("clearance", clearance)
    if not (math.isfinite(lift) and lift >= 0):
        raise ValueError(f"clearance: expected a finite number >= 0 (metres), got {clearance!r}")
    low, high = float(h.min()), float(h.max()) + lift
    z0 = low - v
    if top is None:
        top = high + max(high - low, 10 * v)
    ceiling = real("top", top)
    if not (math.isfinite(ceiling) and ceiling > high):
        raise ValueError(f"top: expected an altitude above the highest blocked point {high} m, got {top!r}")
    nz = int(math.ceil((ceiling - z0) / v))
    bottoms = z0 + np.arange(nz) * v
    grid = bottoms[None, None, :] < (h + lift)[:, :, None]
    grid.flags.writeable = False
    frame = MapFrame(size, origin=(real("origin", origin[0]), real("origin", origin[1]), z0), vertical_resolution=v)
    return TerrainMap(grid=grid, frame=frame)


@dataclass(frozen=True)
class Dem:
    """A raster elevation model read by :func:`load_dem`: ``heights[x, y]`` (metres; x east, y
    north, the raster's bottom row is y = 0), ``cell_size`` (metres), ``origin`` (the lower-left
    corner in the raster's CRS), ``crs`` (its name, e.g. ``"EPSG:32632"``, or None)."""

    heights: np.ndarray = field(repr=False)
    cell_size: float
    origin: tuple[float, float]
    crs: Optional[str]


def load_dem(path: Union[str, os.PathLike[str]], *, band: int = 1) -> Dem:
    """Reads one ``band`` of a north-up raster with square pixels (a GeoTIFF DEM) with rasterio
    (the ``dem`` extra). No-data cells are a ValueError (fill or crop them first)."""
    try:
        import rasterio
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("uavplan.maps.load_dem needs rasterio: pip install 'uavplan[dem]'") from None
    if not os.path.isfile(path):
        raise FileNotFoundError(f"path: no such file {str(path)!r}")
    with rasterio.open(path) as src:
        t = src.transform
        if t.b != 0 or t.d != 0 or t.e >= 0 or abs(t.a + t.e) > 1e-9 * abs(t.a):
            raise ValueError(f"path: {str(path)!r} is not a north-up raster with square pixels (transform {tuple(t)[:6]})")
        data = src.read(band, masked=True)
        if np.ma.is_masked(data) and data.mask.any():
            raise ValueError(f"path: {str(path)!r} has {int(data.mask.sum())} no-data cells in band {band}")
        heights = np.ascontiguousarray(np.asarray(data, dtype=np.float64)[::-1].T)
        origin = (float(t.c), float(t.f + t.e * src.height))
        crs = None if src.crs is None else src.crs.to_string()
    heights.flags.writeable = False
    return Dem(heights=heights, cell_size=float(t.a), origin=origin, crs=crs)
