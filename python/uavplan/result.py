"""The result every planner returns."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

__all__ = ["PlanResult", "Status"]

Status = Literal["found", "no_path", "budget_exhausted"]


@dataclass(frozen=True)
class PlanResult:
    """Outcome of one grid search.

    ``path`` holds the cells from start to goal inclusive as an ``(N, d)`` int64 array, or an
    ``(0, d)`` array when nothing was found; ``cost`` is the sum of step costs (1, sqrt 2,
    sqrt 3) and ``inf`` when nothing was found. ``expanded`` counts closed nodes and
    ``generated`` pushed ones; ``elapsed_s`` is measured inside Rust. ``length`` and
    ``turning_angle_deg`` are the paper's path metrics of ``path``. ``fallback_used`` tells that
    the five-direction search failed and the full neighbourhood found the result.
    """

    status: Status
    path: np.ndarray = field(repr=False)
    cost: float
    expanded: int
    generated: int
    elapsed_s: float
    length: float
    turning_angle_deg: float
    fallback_used: bool = False
    memory_bytes: int = field(default=0, repr=False)

    @property
    def found(self) -> bool:
        return self.status == "found"

    @classmethod
    def _from_core(cls, raw: tuple) -> PlanResult:
        path = raw[1]
        path.flags.writeable = False
        return cls(*raw)
