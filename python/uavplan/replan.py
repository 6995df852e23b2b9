"""Incremental replanning as the map changes: D* Lite (Koenig & Likhachev, AAAI 2002) on an
occupancy or cost grid, 2D and 3D (issue 22)."""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from . import _core
from ._args import cell as _cell
from ._args import cell_rows, flag, integer, occupancy, real, values_for
from .result import PlanResult

__all__ = ["ReplanStats", "Replanner"]


@dataclass(frozen=True)
class ReplanStats:
    """The work of a :class:`Replanner`: of its last repair and over its life.

    Attributes
    ----------
    last_expanded : int
        Cells expanded by the last :meth:`Replanner.plan` (with the updates before it).
    last_elapsed_s : float
        Seconds of that repair (the updates' and the plan's), measured inside Rust.
    total_expanded : int
        Cells expanded over all plans.
    total_elapsed_s : float
        Seconds of repair over all plans.
    plans : int
        The number of plans.

    Examples
    --------
    >>> import numpy as np
    >>> import uavplan
    >>> rp = uavplan.Replanner(np.zeros((10, 10), dtype=bool), (0, 0), (9, 0))
    >>> _ = rp.plan(); _ = rp.plan()
    >>> rp.stats.plans, rp.stats.last_expanded <= rp.stats.total_expanded
    (2, True)
    """

    last_expanded: int
    last_elapsed_s: float
    total_expanded: int
    total_elapsed_s: float
    plans: int


class Replanner:
    """The optimal path from where the vehicle is now, repaired as the map changes (D* Lite).

    D* Lite (Koenig & Likhachev, AAAI 2002, the optimised version of Fig. 4) searches backwards
    from the goal and keeps its search between calls: after :meth:`update` (cells discovered
    blocked or free, new costs) and :meth:`move_to` (the vehicle moved) the next :meth:`plan`
    re-expands only the cells whose cost to the goal changed, and is exactly as optimal as a
    fresh :func:`uavplan.shortest_path` on the current map. The map is the replanner's own copy;
    the grid passed in is never changed. Every repair runs in Rust with the interpreter
    released, and Ctrl-C interrupts it (``KeyboardInterrupt``; the replanner stays usable: the
    next call rebuilds its search).

    Parameters
    ----------
    grid : OccupancyGrid, CostGrid or array_like
        The map as known at the start (the free-space assumption is an all-free grid): an
        :class:`~uavplan.OccupancyGrid`, a :class:`~uavplan.CostGrid` (least cost under its
        model; every finite cost must be > 0, as D* Lite needs positive move costs), or an
        array indexed ``[x, y]`` / ``[x, y, z]`` (nonzero = blocked).
    start, goal : sequence of int
        Free cells ``(x, y)`` or ``(x, y, z)`` (with a radius, of clearance >= radius).
    connectivity : int, optional
        4 or 8 in 2D, 6, 18 or 26 in 3D; default every neighbour (8, 26), as
        :func:`uavplan.astar`.
    corner_cutting : bool, default False
        Let a diagonal move pass a blocked cell's corner, as :func:`uavplan.astar`.
    radius : float, default 0.0
        Clearance in cells, a guarantee on the continuous path measured to the true obstacle
        squares, as :func:`uavplan.astar` (needs ``corner_cutting=False``). The exact inflation
        is kept with the map and repaired around the changed cells only.

    Attributes
    ----------
    start, goal : tuple of int
        The current start and goal cells.
    stats : ReplanStats
        Expansions and time of the last repair and in total.
    occupancy : OccupancyGrid
        The true obstacles now (what a plan's ``min_clearance`` is measured against).

    Raises
    ------
    ValueError
        If ``start`` or ``goal`` is blocked, closer than ``radius`` to an obstacle or the border,
        or of the wrong dimension; ``radius`` is negative or not finite, or > 0 with
        ``corner_cutting=True``; ``connectivity`` does not suit the grid; a CostGrid has a cell
        costing 0.
    IndexError
        If ``start`` or ``goal`` lies outside the grid.
    TypeError
        If an argument has the wrong type.
    MemoryError
        If the replanner's memory cannot be allocated.

    See Also
    --------
    uavplan.shortest_path : One plan from scratch.
    uavplan.experiments.unknown : The flight into the unknown, against repeated A* and JPS.

    Notes
    -----
    A start or goal that an update blocks (or brings closer than ``radius`` to an obstacle) is
    not an error: :meth:`plan` says ``"no_path"`` until an update frees it. :meth:`set_goal`
    starts the search afresh; :meth:`move_to` keeps it (the key modifier accounts for the
    move). docs/interpretation.md, "Replanning", lists the readings.

    Examples
    --------
    >>> import numpy as np
    >>> import uavplan
    >>> known = np.zeros((20, 20), dtype=bool)
    >>> rp = uavplan.Replanner(known, (0, 10), (19, 10))
    >>> rp.plan().cost                              # free space: straight east
    19.0
    >>> wall = [(10, y) for y in range(3, 18)]
    >>> rp.update(wall, True)                      # a wall is discovered
    >>> r = rp.plan()
    >>> r.status, round(r.cost, 4), r.algorithm
    ('found', 25.6274, 'dstar_lite')
    >>> known[10, 3:18] = True                     # the same as planning afresh
    >>> round(uavplan.shortest_path(known, (0, 10), (19, 10)).cost, 4)
    25.6274
    >>> rp.move_to(r.path[1])                      # one step along the plan
    >>> round(rp.plan().cost, 4), rp.start
    (24.2132, (1, 11))
    >>> rp.update([(10, y) for y in range(20)], True)      # the wall spans the map
    >>> r = rp.plan()
    >>> r.status, r.message
    ('no_path', 'the goal (19, 10) is not reachable from the start (1, 11) on the current map')
    >>> rp.update([(10, 0)], False)                # a gap opens at its south end
    >>> rp.plan().status, rp.stats.plans
    ('found', 5)
    """

    def __init__(
        self,
        grid: Any,
        start: Sequence[int],
        goal: Sequence[int],
        *,
        connectivity: Optional[int] = None,
        corner_cutting: bool = False,
        radius: float = 0.0,
    ) -> None:
        if not isinstance(grid, _core.CostGrid):
            grid = occupancy(grid, None, "Replanner")
        self._costs = isinstance(grid, _core.CostGrid)
        self._ndim = grid.ndim
        self._radius = real("radius", radius)
        self._core = _core.Replanner(
            grid,
            _cell("start", start),
            _cell("goal", goal),
            connectivity=None if connectivity is None else integer("connectivity", connectivity),
            corner_cutting=flag("corner_cutting", corner_cutting),
            radius=self._radius,
        )

    def plan(self) -> PlanResult:
        """The optimal path from the current start to the goal on the current map.

        Returns
        -------
        PlanResult
            ``status`` "found" or "no_path" (the goal is unreachable, or the start or the goal
            is blocked now; :attr:`PlanResult.message` says which); the cell ``path``, its
            ``cost`` (summed start to goal as :func:`uavplan.astar` sums it), ``expanded`` and
            ``generated`` of this repair (with the updates before it), ``elapsed_s`` and
            ``algorithm="dstar_lite"``.

        Raises
        ------
        KeyboardInterrupt
            On Ctrl-C during the repair.
        MemoryError
            If the search memory cannot be allocated.

        Examples
        --------
        >>> import numpy as np
        >>> import uavplan
        >>> rp = uavplan.Replanner(np.zeros((10, 10), dtype=bool), (0, 0), (9, 0))
        >>> r = rp.plan()
        >>> r.status, r.cost, len(r.path)
        ('found', 9.0, 10)
        """
        raw, blocked = self._core.plan()
        start, goal = self.start, self.goal
        if blocked is not None:
            which = start if blocked == "start" else goal
            near = f" or closer than radius {self._radius} to an obstacle" if self._radius > 0 else ""
            message = f"the {blocked} {which} is blocked{near} on the current map"
        elif raw[0] == "no_path":
            message = f"the goal {goal} is not reachable from the start {start} on the current map"
        else:
            message = ""
        return PlanResult._from_core(raw, self.occupancy, message, "dstar_lite")

    def update(self, cells: Any, values: Any) -> None:
        """Changes many cells at once: a sensor's reveal, a new cost layer.

        Parameters
        ----------
        cells : sequence of int, or array_like of shape (k, d)
            One cell or ``k`` cells inside the grid.
        values : bool, float or array_like of shape (k,)
            One value for all the cells, or one per cell: on an occupancy grid blocked (nonzero,
            True) or free; on a CostGrid the new cost (> 0, ``inf`` = blocked). A cell given
            twice takes its last value.

        Raises
        ------
        IndexError
            If a cell lies outside the grid (nothing is changed).
        ValueError
            If the shapes disagree, a value is NaN, or a cost is <= 0 or above 1e290 (nothing is
            changed).
        TypeError
            If the cells are not integers or the values not numbers.

        Examples
        --------
        >>> import numpy as np
        >>> import uavplan
        >>> rp = uavplan.Replanner(np.zeros((10, 10), dtype=bool), (0, 0), (9, 0))
        >>> rp.update([(5, 0), (5, 1)], True)          # two cells seen blocked
        >>> round(rp.plan().cost, 4)    # over (5, 2), no corner cut: 5 straight, 4 diagonal
        10.6569
        """
        rows = cell_rows("cells", cells, self._ndim)
        self._core.update(rows, values_for("values", values, len(rows)))

    def move_to(self, cell: Sequence[int]) -> None:
        """Moves the start to ``cell`` (the vehicle flew there); the search is kept.

        Parameters
        ----------
        cell : sequence of int
            The vehicle's cell now, free on the current map.

        Raises
        ------
        ValueError
            If the cell is blocked (or closer than the radius to an obstacle) on the current map.
        IndexError
            If it lies outside the grid.

        Examples
        --------
        >>> import numpy as np
        >>> import uavplan
        >>> rp = uavplan.Replanner(np.zeros((10, 10), dtype=bool), (0, 0), (9, 0))
        >>> rp.move_to((4, 0))
        >>> rp.start, rp.plan().cost
        ((4, 0), 5.0)
        """
        self._core.move_to(_cell("cell", cell))

    def set_goal(self, cell: Sequence[int]) -> None:
        """A new goal: the search starts afresh (its values are costs to the goal).

        Parameters
        ----------
        cell : sequence of int
            The new goal, free on the current map.

        Raises
        ------
        ValueError, IndexError
            As :meth:`move_to`.

        Examples
        --------
        >>> import numpy as np
        >>> import uavplan
        >>> rp = uavplan.Replanner(np.zeros((10, 10), dtype=bool), (0, 0), (9, 0))
        >>> rp.set_goal((0, 9))
        >>> rp.goal, rp.plan().cost
        ((0, 9), 9.0)
        """
        self._core.set_goal(_cell("cell", cell))

    @property
    def start(self) -> tuple[int, ...]:
        """The current start cell."""
        return tuple(self._core.ends[0])

    @property
    def goal(self) -> tuple[int, ...]:
        """The current goal cell."""
        return tuple(self._core.ends[1])

    @property
    def stats(self) -> ReplanStats:
        """Expansions and time of the last repair and in total (:class:`ReplanStats`)."""
        return ReplanStats(*self._core.stats)

    @property
    def occupancy(self) -> _core.OccupancyGrid:
        """The true obstacles now, as an :class:`~uavplan.OccupancyGrid` (kept until the next
        update)."""
        return self._core.occupancy

    def __repr__(self) -> str:
        kind = "CostGrid" if self._costs else "OccupancyGrid"
        return f"Replanner({kind}, start={self.start}, goal={self.goal}, radius={self._radius})"
