"""The one argument coercion of the Python front ends: grids, points and numbers, with clear
TypeErrors and ValueErrors naming the argument and what is accepted."""
from __future__ import annotations

import math
import numbers
import operator
from collections.abc import Mapping, Sequence, Set
from typing import Any, Optional

import numpy as np


def integer(what: str, value: Any, low: int | None = None, high: int | None = None) -> int:
    """``value`` as an int (bools refused), optionally within ``[low, high)``; the errors name
    the bounds."""
    if low is None and high is None:
        bound = ""
    elif high is None:
        bound = f" >= {low}"
    else:
        bound = f" from {low if low is not None else '-inf'} to {high - 1}"
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{what}: expected an integer{bound}, got bool")
    try:
        n = operator.index(value)
    except TypeError:
        raise TypeError(f"{what}: expected an integer{bound}, got {type(value).__name__}") from None
    if (low is not None and n < low) or (high is not None and n >= high):
        raise ValueError(f"{what}: must be an integer{bound}, got {n}")
    return n


def choice(what: str, value: Any, accepted: Sequence[str]) -> str:
    """``value`` as one of the strings ``accepted``."""
    names = ", ".join(accepted)
    if not isinstance(value, str):
        raise TypeError(f"{what}: expected one of {names}, got {type(value).__name__}")
    if value not in accepted:
        raise ValueError(f'{what}: unknown name "{value}"; accepted: {names}')
    return value


def _coordinates(what: str, value: Any, kind: str) -> list:
    """The items of a single point or cell ``value``: a list, tuple or 1-D array (mappings,
    sets, strings and nested arrays refused: their order or meaning is not a point's)."""
    accepted = f"expected {kind} such as (x, y) or (x, y, z)"
    if isinstance(unmasked(what, value), np.ndarray):
        if value.ndim != 1:
            raise ValueError(f"{what}: {accepted}, got an array of shape {value.shape}")
        return list(value)
    if isinstance(value, (str, bytes, Mapping, Set)) or not isinstance(value, Sequence):
        raise TypeError(f"{what}: {accepted} (a tuple, list or 1-D array), got {type(value).__name__}")
    return list(value)


def cell(what: str, value: Any) -> tuple[int, ...]:
    """``value`` as a cell: a tuple of Python ints (NumPy integers accepted; bools and floats
    refused). Whether it lies in the grid is the core's check (an IndexError)."""
    return tuple(_cell_coordinate(what, v) for v in _coordinates(what, value, "integer cell coordinates"))


def _cell_coordinate(what: str, v: Any) -> int:
    try:
        if not isinstance(v, (bool, np.bool_, np.ndarray)):
            return operator.index(v)
    except TypeError:
        pass
    raise TypeError(f"{what}: coordinates must be integers, got {v!r} ({type(v).__name__})")


def cells(what: str, value: Any) -> list[tuple[int, ...]]:
    """``value`` as a list of cells (many queries' starts or goals)."""
    if isinstance(value, np.ndarray) and value.ndim == 2:
        value = list(value)
    if isinstance(value, (str, bytes, Mapping, Set)) or not isinstance(value, (Sequence, np.ndarray)):
        raise TypeError(f"{what}: expected a sequence of cells such as [(x, y), ...], got {type(value).__name__}")
    return [cell(f"{what}[{i}]", v) for i, v in enumerate(value)]


def point(what: str, value: Any) -> tuple[float, ...]:
    """``value`` as a point in cell units: a tuple of floats (bools refused; NaN and inf are
    kept for the core to refuse with its own bounds)."""
    return tuple(real(what, v) for v in _coordinates(what, value, "real coordinates"))


def real(what: str, value: Any) -> float:
    """``value`` as a float (bools refused); integers too large for a float become +-inf."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{what}: expected a real number, got {type(value).__name__}")
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf


def finite(what: str, value: Any) -> float:
    """``value`` as a finite float (``real`` and not inf or NaN)."""
    v = real(what, value)
    if not math.isfinite(v):
        raise ValueError(f"{what}: expected a finite number, got {value!r}")
    return v


def positive(what: str, value: Any) -> float:
    """``value`` as a finite float > 0."""
    v = real(what, value)
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{what}: expected a finite number > 0, got {value!r}")
    return v


def flag(what: str, value: Any) -> bool:
    """``value`` as a bool: only True or False (Python or NumPy)."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{what}: expected True or False, got {type(value).__name__}")
    return bool(value)


def frozen(array: np.ndarray) -> np.ndarray:
    """``array`` made read-only (results are frozen)."""
    array.flags.writeable = False
    return array


def occupancy(
    grid: Any,
    ndim: Optional[int] = None,
    who: str = "this planner",
    threshold: Optional[float] = None,
    unknown: Optional[str] = None,
):
    """``grid`` as an :class:`uavplan.OccupancyGrid` (arrays converted once: nonzero = blocked, or
    ``>= threshold``; ``unknown`` decides negatives and NaN), optionally required to have ``ndim``
    dimensions: ``who`` names the planner in the error. An OccupancyGrid with ``threshold`` or
    ``unknown`` is a ValueError (its cells are already decided)."""
    from ._core import OccupancyGrid

    occupancy = OccupancyGrid(grid, threshold=threshold, unknown=unknown)
    if threshold is None and occupancy.blocked_count == math.prod(occupancy.shape) and not isinstance(grid, OccupancyGrid):
        _every_cell_blocked(grid, who)
    if ndim is not None and occupancy.ndim != ndim:
        axes = "[x, y]" if ndim == 2 else "[x, y, z]"
        raise ValueError(f"grid: {who} plans on {ndim}D grids {axes}, got a grid of shape {occupancy.shape}")
    return occupancy


def unmasked(what: str, value: Any) -> Any:
    """``value`` unless it is a NumPy masked array, which is a TypeError: ``np.asarray`` would
    drop its mask silently, and whether a masked cell is blocked, free or unknown is the
    caller's to say (``.filled(...)``)."""
    if isinstance(value, np.ma.MaskedArray):
        raise TypeError(
            f"{what}: a masked array's mask would be ignored; pass value.filled(x) with the value masked entries mean"
        )
    return value


def floats(what: str, value: Any, shape: str = "an array") -> np.ndarray:
    """``value`` as a float64 array of any shape (the caller checks it): masked arrays, and
    values NumPy cannot read as numbers, are a TypeError naming ``what`` (``shape`` says what
    is accepted)."""
    value = unmasked(what, value)
    if isinstance(value, (str, bytes)):
        raise TypeError(f"{what}: expected {shape} of numbers, got {type(value).__name__}")
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{what}: expected {shape} of numbers ({e})") from None


def _every_cell_blocked(grid: Any, who: str) -> None:
    """Raises the ValueError for a float array read as occupancy whose every cell is nonzero
    (blocked): costs (values >= 1 with inf walls, as pyastar2d takes) or probabilities."""
    values = np.asarray(grid)
    if values.dtype.kind != "f":
        return
    finite = values[np.isfinite(values)]
    if np.isinf(values).any() and (finite >= 1).all():
        raise ValueError(
            f"grid: every cell is nonzero, so {who} reads every cell as blocked; the values "
            f"(>= 1 with inf walls) look like a cost grid: plan on costs with "
            f"uavplan.CostGrid(grid, model='enter') (pyastar2d's model) or model='mean'"
        )
    raise ValueError(
        f"grid: every cell of this float array is nonzero, so {who} reads every cell as blocked; "
        f"for probabilities or costs pass threshold= (cells >= threshold are blocked), "
        f"or plan on costs with uavplan.CostGrid"
    )


def points(what: str, value: Any) -> np.ndarray:
    """``value`` as a C-contiguous (N, 2) or (N, 3) float64 array of points."""
    arr = floats(what, value, "an (N, 2) or (N, 3) array")
    if arr.ndim != 2 or arr.shape[1] not in (2, 3):
        raise ValueError(f"{what}: expected an (N, 2) or (N, 3) array of points, got shape {arr.shape}")
    return np.ascontiguousarray(arr)


def cell_rows(what: str, value: Any, ndim: int) -> np.ndarray:
    """``value`` as a C-contiguous (k, ``ndim``) int64 array of cells: one cell, or a sequence or
    array of them (integers only; bools and floats are a TypeError)."""
    arr = np.asarray(unmasked(what, value))
    if arr.dtype.kind == "O" or (arr.size and arr.dtype.kind not in "iu"):
        raise TypeError(f"{what}: cells must be integers, got an array of {arr.dtype}")
    if arr.ndim == 1 and arr.size == ndim:
        arr = arr.reshape(1, ndim)
    elif arr.size == 0:
        arr = arr.reshape(0, ndim)
    if arr.ndim != 2 or arr.shape[1] != ndim:
        raise ValueError(f"{what}: expected a cell or a (k, {ndim}) array of cells, got shape {arr.shape}")
    return np.ascontiguousarray(arr, dtype=np.int64)


def values_for(what: str, value: Any, count: int) -> np.ndarray:
    """``value`` as a C-contiguous (``count``,) float64 array: one value per cell, or one value
    for all of them (bools read as 0/1)."""
    arr = floats(what, np.asarray(unmasked(what, value), dtype=float) if isinstance(value, (bool, np.bool_)) else value)
    if arr.ndim == 0:
        arr = np.full(count, float(arr))
    if arr.shape != (count,):
        raise ValueError(f"{what}: expected one value or {count} values (one per cell), got shape {arr.shape}")
    return np.ascontiguousarray(arr)
