"""The one result vocabulary of uavplan's planners.

Every planner returns a frozen :class:`Result` subclass: A* a :class:`PlanResult`, method 1 a
:class:`uavplan.methods.MethodResult`, the fusion a :class:`uavplan.methods.FusionResult`, the 3D
planners :class:`uavplan.methods.terrain_3d.TreeResult` (RRT),
:class:`~uavplan.methods.terrain_3d.ColonyResult` (ACO), :class:`~uavplan.methods.Plan3D` and
:class:`~uavplan.methods.MissionResult`. They share the fields of :class:`Result` and one
status vocabulary, :data:`Status`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Literal, Optional, TypeVar, get_args

import numpy as np

from . import _core
from ._args import points

__all__ = ["STATUSES", "PlanResult", "Result", "Status"]

Status = Literal["found", "no_path", "budget_exhausted"]
"""The outcome of every planner.

``"found"``: a path from start to goal; ``"no_path"``: the goal is unreachable (the search
ended without one); ``"budget_exhausted"``: the work budget (expansions, samples, iterations, or a
time limit where one was asked for) ran out first."""
#: The values of :data:`Status`, in that order.
STATUSES: tuple[str, ...] = get_args(Status)

_R = TypeVar("_R", bound="Result")


@dataclass(frozen=True)
class Result:
    """What every planner's result holds.

    Results are frozen (their arrays read-only) and made by the planners; subclasses add their
    own fields, and ``seed`` where the planner is randomised. ``min_clearance`` (below) is the
    returned path's exact clearance.

    Attributes
    ----------
    status : {"found", "no_path", "budget_exhausted"}
        The outcome (:data:`Status`).
    path : numpy.ndarray, shape (N, d)
        The returned path in cell units; (0, d) when nothing was found.
    length : float
        Its Euclidean length in cells (the paper's metric); NaN when nothing was found.
    turning_angle_deg : float
        Its total turning angle in degrees (the paper's metric); NaN when nothing was found.
    elapsed_s : float
        The planner's own time, in seconds; for the grid searches it counts the radius
        inflation too (:attr:`PlanResult.elapsed_s`).

    Truth is :attr:`found`: ``if result:`` takes the found branch only when a path was found
    (``"no_path"`` and ``"budget_exhausted"`` results are falsy), so ``bool(result) ==
    result.found`` (docs/interpretation.md, "Results").

    Raises
    ------
    ValueError
        If ``status`` is not one of :data:`STATUSES` (on construction).

    Examples
    --------
    >>> import numpy as np
    >>> import uavplan
    >>> r = uavplan.astar(np.zeros((4, 4)), (0, 0), (3, 0))
    >>> isinstance(r, uavplan.result.Result), r.found, r.length
    (True, True, 3.0)
    >>> r.min_clearance       # the path runs along the border
    0.5
    >>> walled = np.zeros((4, 4))
    >>> walled[2, :] = 1
    >>> blocked = uavplan.astar(walled, (0, 0), (3, 0))
    >>> bool(r), bool(blocked), blocked.status
    (True, False, 'no_path')
    """

    status: Status
    path: np.ndarray = field(repr=False)
    length: float
    turning_angle_deg: float
    elapsed_s: float

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status: expected one of {', '.join(STATUSES)}, got {self.status!r}")

    @property
    def found(self) -> bool:
        """Whether a path from start to goal was found (``status == "found"``)."""
        return self.status == "found"

    def __bool__(self) -> bool:
        """Truth is :attr:`found` (a ``no_path`` or ``budget_exhausted`` result is falsy)."""
        return self.found

    @cached_property
    def min_clearance(self) -> float:
        """Exact Euclidean distance (cells) from the continuous returned ``path`` to the obstacles.

        The obstacles are the blocked squares (cubes) of the grid it was planned on and that
        grid's outside: :func:`uavplan.clearance` of the path, measured against the true
        obstacles (never an inflation), so ``>= radius`` whenever a ``radius`` was asked for.
        NaN when the path is empty. Computed on first access (it costs about path length x
        clearance^d) and kept.
        """
        grid = self.__dict__.get("_grid")
        if grid is None or not len(self.path):
            return math.nan
        return float(_core.clearance(grid, points("path", self.path)))

    def __getstate__(self) -> dict:
        # The grid stays behind (it can be large); min_clearance travels as a number.
        state = dict(self.__dict__)
        if state.pop("_grid", None) is not None:
            state["min_clearance"] = self.min_clearance
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)

    def _planned_on(self: _R, grid: Any) -> _R:
        """Records the :class:`uavplan.OccupancyGrid` that ``min_clearance`` measures against."""
        object.__setattr__(self, "_grid", grid)
        return self


@dataclass(frozen=True)
class PlanResult(Result):
    """Outcome of one grid search (:func:`uavplan.astar`, :func:`uavplan.shortest_path`,
    :func:`uavplan.theta_star`, :func:`uavplan.baselines.anya`).

    Attributes
    ----------
    status : {"found", "no_path", "budget_exhausted"}
        The outcome (:data:`Status`).
    path : numpy.ndarray, shape (N, d)
        The cells from start to goal inclusive (int64), or an ``(0, d)`` array when nothing was
        found. For Theta* the any-angle vertices (cells); for Anya float64 vertices, obstacle
        corners at half-integer coordinates between start and goal.
    length : float
        The paper's path length of ``path`` in cells (NaN when nothing was found).
    turning_angle_deg : float
        The paper's total turning angle of ``path`` in degrees (NaN when nothing was found).
    elapsed_s : float
        The search's time in seconds, measured inside Rust, the radius inflation included (with
        a ``radius``, the exact inflation is built first: its time is part of the query's); for
        the ``*_many`` functions, which inflate once for all queries, every query's time
        includes that shared inflation.
    cost : float
        The sum of step costs (1, sqrt 2, sqrt 3; on a :class:`~uavplan.CostGrid` its model's
        step costs); for Theta* and Anya the Euclidean length; ``inf`` when nothing was found.
    expanded : int
        Closed nodes (for jump-point search: expanded jump points).
    generated : int
        Pushed nodes.
    fallback_used : bool
        The five-direction search failed and the full neighbourhood found the result.
    memory_bytes : int
        The search memory the query used, in bytes.
    message : str
        Why nothing was found: the budget, an unreachable goal, or, with a ``radius``,
        whether the radius blocked it (the goal is reachable at radius 0); empty when found.
    algorithm : {"astar", "jps", "jps+", "theta_star", "lazy_theta_star", "anya"}
        The search that ran (for :func:`uavplan.shortest_path`, the one ``"auto"`` chose).
    jump_points : numpy.ndarray of int64, shape (M, d), or None
        For jump-point search, the jump points the path runs through, start and goal
        included; ``None`` for A*.
    goal_index : int or None
        With several goals (a ``(k, d)`` ``goal``), the row of the goal the path reached (the
        cheapest to reach); ``None`` for a single goal or when nothing was found.

    Examples
    --------
    >>> import numpy as np
    >>> import uavplan
    >>> grid = np.zeros((10, 10), dtype=bool)
    >>> grid[5, :] = True
    >>> r = uavplan.astar(grid, (0, 0), (9, 9))
    >>> r.status, r.cost, r.path.shape
    ('no_path', inf, (0, 2))
    >>> r.message
    'the goal (9, 9) is not reachable from the start (0, 0)'
    >>> r.path.flags.writeable      # results are frozen
    False
    """

    cost: float
    expanded: int
    generated: int
    fallback_used: bool = False
    memory_bytes: int = field(default=0, repr=False)
    message: str = ""
    algorithm: str = "astar"
    jump_points: Optional[np.ndarray] = field(default=None, repr=False)
    goal_index: Optional[int] = None

    @classmethod
    def _from_core(
        cls,
        raw: tuple,
        grid: Any = None,
        message: str = "",
        algorithm: str = "astar",
        jump_points: Optional[np.ndarray] = None,
        goal_index: Optional[int] = None,
    ) -> PlanResult:
        status, path, cost, expanded, generated, elapsed_s, length, turning, fallback_used, memory_bytes = raw
        path.flags.writeable = False
        if jump_points is not None:
            jump_points.flags.writeable = False
        found = status == "found"
        return cls(
            status=status,
            path=path,
            length=length if found else math.nan,
            turning_angle_deg=turning if found else math.nan,
            elapsed_s=elapsed_s,
            cost=cost,
            expanded=expanded,
            generated=generated,
            fallback_used=fallback_used,
            memory_bytes=memory_bytes,
            message=message,
            algorithm=algorithm,
            jump_points=jump_points,
            goal_index=goal_index,
        )._planned_on(grid)
