"""Argument coercion shared by the Python front ends: clear TypeErrors naming the argument."""
from __future__ import annotations

import math
import numbers
import operator
from typing import Any

import numpy as np


def integer(what: str, value: Any, low: int | None = None, high: int | None = None) -> int:
    """``value`` as an int (bools refused), optionally within ``[low, high)``."""
    if isinstance(value, bool):
        raise TypeError(f"{what}: expected an integer, got bool")
    try:
        n = operator.index(value)
    except TypeError:
        raise TypeError(f"{what}: expected an integer, got {type(value).__name__}") from None
    if (low is not None and n < low) or (high is not None and n >= high):
        bound = f"from {low}" + (f" to {high - 1}" if high is not None else " up")
        raise ValueError(f"{what}: must be an integer {bound}, got {n}")
    return n


def real(what: str, value: Any) -> float:
    """``value`` as a float (bools refused); integers too large for a float become +-inf."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{what}: expected a real number, got {type(value).__name__}")
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf


def flag(what: str, value: Any) -> bool:
    """``value`` as a bool: only True or False (Python or NumPy)."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{what}: expected True or False, got {type(value).__name__}")
    return bool(value)


def frozen(array: np.ndarray) -> np.ndarray:
    """``array`` made read-only (results are frozen)."""
    array.flags.writeable = False
    return array
