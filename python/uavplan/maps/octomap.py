"""OctoMap files (``.bt`` maximum-likelihood, ``.ot`` full probabilities), read with the OctoMap
library through its Python binding ``pyoctomap`` (the ``octomap`` extra).

The tree's leaves are painted onto a voxel grid aligned with the tree's own voxels (their faces
lie at integer multiples of the tree's resolution): every voxel a leaf covers takes its state,
occupied (the library's ``isNodeOccupied``) or free; voxels no leaf covers are unknown. A grid
coarser than the tree (``resolution`` an integer multiple of the tree's) takes, per block of
tree voxels, occupied if any is occupied, else unknown if any is unknown, else free.
"""
from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np

from .._args import real
from ..geo import MapFrame

__all__ = ["OctoMap", "load_octomap"]

UNKNOWN, FREE, OCCUPIED = 0, 1, 2


@dataclass(frozen=True)
class OctoMap:
    """An OctoMap read by :func:`load_octomap`.

    Attributes
    ----------
    grid : numpy.ndarray of bool
        Indexed ``[x, y, z]``: occupied voxels blocked, and unknown ones unless loaded with
        ``unknown_as_free=True``.
    state : numpy.ndarray of uint8
        The same shape: 0 unknown, 1 free, 2 occupied.
    frame : uavplan.geo.MapFrame
        Its ``origin`` is the grid's lower corner in the tree's metric frame (metres).
    tree_resolution : float
        The file's resolution, metres.

    Examples
    --------
    >>> from uavplan import data, maps
    >>> m = maps.load_octomap(data.path("geb079.bt"), resolution=0.32)
    >>> m.grid.shape == m.state.shape, m.tree_resolution, bool(m.unknown.any())
    (True, 0.08, True)
    """

    grid: np.ndarray = field(repr=False)
    state: np.ndarray = field(repr=False)
    frame: MapFrame
    tree_resolution: float

    @property
    def unknown(self) -> np.ndarray:
        """Voxels no leaf of the tree covers: a bool array indexed ``[x, y, z]``."""
        return self.state == UNKNOWN


def load_octomap(
    path: Union[str, os.PathLike[str]],
    *,
    resolution: Optional[float] = None,
    bounds: Optional[Sequence[Sequence[float]]] = None,
    unknown_as_free: bool = False,
) -> OctoMap:
    """Read an OctoMap ``.bt`` or ``.ot`` file into a voxel grid indexed ``[x, y, z]``.

    Read through the OctoMap library (the ``octomap`` extra, pyoctomap).

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    resolution : float, optional
        The grid's voxel size in metres, an integer multiple of the tree's (default the
        tree's); a coarse voxel is occupied when any leaf in it is, unknown when it holds
        unknown space and nothing occupied.
    bounds : sequence of sequence of float, optional
        ``((xmin, ymin, zmin), (xmax, ymax, zmax))`` in metres (default the tree's metric
        bounds) to crop the map; widened to whole voxels of the grid.
    unknown_as_free : bool, default False
        Plan through unknown space instead of blocking it.

    Returns
    -------
    OctoMap
        The grid, the voxel states and the metric frame.

    Raises
    ------
    ValueError
        If the file is not an OctoMap (the message names it), ``resolution`` is not a positive
        integer multiple of the tree's, or ``bounds`` hold no voxel.
    FileNotFoundError
        If the file does not exist.

    Examples
    --------
    >>> from uavplan import data, maps
    >>> coarse = maps.load_octomap(data.path("geb079.bt"), resolution=0.16)
    >>> coarse.tree_resolution, coarse.frame.resolution, coarse.grid.ndim
    (0.08, 0.16, 3)
    """
    tree = _read(Path(path))
    base = float(tree.getResolution())
    step = base if resolution is None else real("resolution", resolution)
    factor = step / base
    if not (math.isfinite(step) and step > 0) or abs(factor - round(factor)) > 1e-9 or round(factor) < 1:
        raise ValueError(f"resolution: expected a positive integer multiple of the tree's {base} m, got {resolution!r}")
    factor = int(round(factor))
    lo, hi = _bounds(tree, bounds)
    # Whole grid voxels, aligned with the tree's voxel faces (integer multiples of its resolution).
    first = np.floor(lo / step + 1e-9).astype(np.int64) * factor
    last = np.ceil(hi / step - 1e-9).astype(np.int64) * factor
    shape = tuple(int(v) for v in (last - first))
    if min(shape) <= 0:
        raise ValueError(f"bounds: the box {lo.tolist()}..{hi.tolist()} holds no voxel")
    state = np.zeros(shape, dtype=np.uint8)
    _paint(tree, state, first, base)
    if factor > 1:
        blocks = tuple(n // factor for n in shape)
        view = state.reshape(blocks[0], factor, blocks[1], factor, blocks[2], factor)
        coarse = view.max(axis=(1, 3, 5))
        coarse[(coarse == FREE) & (view.min(axis=(1, 3, 5)) == UNKNOWN)] = UNKNOWN
        state = np.ascontiguousarray(coarse)
    grid = state == OCCUPIED
    if not unknown_as_free:
        grid |= state == UNKNOWN
    frame = MapFrame(step, origin=tuple(float(v) for v in first * base))
    for a in (grid, state):
        a.flags.writeable = False
    return OctoMap(grid=grid, state=state, frame=frame, tree_resolution=base)


def _read(path: Path) -> Any:
    try:
        import pyoctomap
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("uavplan.maps.load_octomap needs pyoctomap: pip install 'uavplan[octomap]'") from None
    if not path.is_file():
        raise FileNotFoundError(f"path: no such file {str(path)!r}")
    with open(path, "rb") as f:
        head = f.read(64)
    if head.startswith(b"# Octomap OcTree binary file"):
        tree = pyoctomap.OcTree(0.1)
        if not tree.readBinary(str(path)):
            raise ValueError(f"path: {str(path)!r} could not be read as an OctoMap binary (.bt) file")
        return tree
    if head.startswith(b"# Octomap OcTree file"):
        tree = pyoctomap.OcTree(0.1).read(str(path))
        if tree is None:
            raise ValueError(f"path: {str(path)!r} could not be read as an OctoMap (.ot) file")
        return tree
    raise ValueError(
        f"path: {str(path)!r} is not an OctoMap file (expected a '# Octomap OcTree binary file' (.bt) "
        "or '# Octomap OcTree file' (.ot) header)"
    )


def _bounds(tree: Any, bounds: Optional[Sequence[Sequence[float]]]) -> tuple[np.ndarray, np.ndarray]:
    if bounds is None:
        return np.asarray(tree.getMetricMin(), float), np.asarray(tree.getMetricMax(), float)
    try:
        lo, hi = (np.asarray(b, dtype=np.float64) for b in bounds)
    except (TypeError, ValueError):
        raise ValueError(f"bounds: expected ((xmin, ymin, zmin), (xmax, ymax, zmax)) metres, got {bounds!r}") from None
    if lo.shape != (3,) or hi.shape != (3,) or not (np.isfinite(lo).all() and np.isfinite(hi).all()) or (hi <= lo).any():
        raise ValueError(f"bounds: expected ((xmin, ymin, zmin), (xmax, ymax, zmax)) with max > min, got {bounds!r}")
    return lo, hi


def _paint(tree: Any, state: np.ndarray, first: np.ndarray, base: float) -> None:
    """Every leaf onto ``state`` (tree voxels; index 0 is tree voxel ``first``): free leaves
    first, occupied ones over them."""
    centres, sizes, occupied = [], [], []
    for leaf in tree.begin_leafs():
        centres.append(leaf.getCoordinate())
        sizes.append(leaf.getSize())
        occupied.append(tree.isNodeOccupied(leaf))
    if not centres:
        return
    centre = np.asarray(centres, dtype=np.float64)
    span = np.rint(np.asarray(sizes, dtype=np.float64) / base).astype(np.int64)
    low = np.rint((centre - 0.5 * span[:, None] * base) / base).astype(np.int64) - first
    occupied_leaf = np.asarray(occupied, dtype=bool)
    shape = np.asarray(state.shape)
    for value, which in ((FREE, ~occupied_leaf), (OCCUPIED, occupied_leaf)):
        for k in np.unique(span[which]):
            rows = low[which & (span == k)]
            if k <= 4:
                # Small leaves (most of them) at once: every covered voxel as an index row.
                offsets = np.stack(np.meshgrid(*(np.arange(k),) * 3, indexing="ij"), axis=-1).reshape(-1, 3)
                cells = (rows[:, None, :] + offsets[None, :, :]).reshape(-1, 3)
                c = cells[((cells >= 0) & (cells < shape)).all(axis=1)]
                state[c[:, 0], c[:, 1], c[:, 2]] = value
                continue
            for r in rows:  # large (pruned) leaves: one box each, clipped to the grid
                a, b = np.clip(r, 0, shape), np.clip(r + k, 0, shape)
                state[a[0] : b[0], a[1] : b[1], a[2] : b[2]] = value
