"""The paper's path metrics for any polyline."""
from __future__ import annotations

import numpy as np

from . import _core

__all__ = ["path_length", "turning_angle"]


def _as_path(path: object) -> np.ndarray:
    arr = np.asarray(path, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] not in (2, 3):
        raise ValueError(f"path: expected an (N, 2) or (N, 3) array of points, got shape {arr.shape}")
    return np.ascontiguousarray(arr)


def path_length(path: object) -> float:
    """Euclidean length of an (N, d) polyline: the sum of its segment lengths."""
    return _core.path_length(_as_path(path))


def turning_angle(path: object) -> float:
    """Sum of absolute heading changes at the interior vertices of an (N, d) polyline, in
    degrees; repeated points are skipped."""
    return _core.turning_angle(_as_path(path))
