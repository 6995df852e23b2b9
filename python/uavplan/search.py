"""Grid search: A* on an occupancy or cost grid, one query or many in parallel, and cost-to-go
fields."""
from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Optional

import numpy as np

from . import _args, _core
from ._args import cell, cells, choice, flag, integer, occupancy, point, points, real
from .result import PlanResult

__all__ = [
    "ALGORITHMS",
    "HEURISTICS",
    "astar",
    "astar_many",
    "clearance",
    "cost_to_go",
    "line_of_sight",
    "nearest_free",
    "shortest_path",
    "shortest_path_many",
    "theta_star",
]


HEURISTICS = ("octile", "euclidean", "manhattan", "chebyshev", "zero")
ALGORITHMS = ("auto", "jps", "astar")


def astar(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    heuristic: str = "octile",
    weight: float = 1.0,
    corner_cutting: bool = False,
    max_expansions: Optional[int] = None,
    radius: float = 0.0,
    threshold: Optional[float] = None,
    unknown: Optional[str] = None,
    connectivity: Optional[int] = None,
) -> PlanResult:
    """Shortest path from ``start`` to ``goal`` on a 2D (8-connected) or 3D (26-connected) grid.

    Steps cost 1, sqrt 2 and sqrt 3 (cells); on a :class:`~uavplan.CostGrid` what its model
    makes of the two cells' costs. Without ``corner_cutting`` a diagonal step needs every cell
    of its bounding box free (the MovingAI rule). The interpreter is released during the
    search, and Ctrl-C interrupts it (``KeyboardInterrupt``; the grid and its kept search memory
    stay usable).

    Parameters
    ----------
    grid : OccupancyGrid, CostGrid or array_like
        An :class:`~uavplan.OccupancyGrid`, a :class:`~uavplan.CostGrid` (the path of least
        cost under its model), or an array indexed ``[x, y]`` / ``[x, y, z]`` (nonzero =
        blocked) converted once for the call.
    start : sequence of int
        A free cell ``(x, y)`` or ``(x, y, z)``.
    goal : sequence of int, or array_like of shape (k, d)
        A free cell, or several: the path goes to the cheapest to reach and
        :attr:`PlanResult.goal_index` says which (h is the least estimate over the goals).
    heuristic : {"octile", "euclidean", "manhattan", "chebyshev", "zero"}, default "octile"
        "octile", "euclidean", "chebyshev" and "zero" (Dijkstra) never overestimate, so with
        ``weight=1`` the path is a shortest one; "manhattan" overestimates diagonal moves (it is
        not admissible with 8/26 neighbours), so its path can be longer than the shortest.
        See :data:`uavplan.HEURISTICS`.
    weight : float, default 1.0
        ``weight > 1`` gives weighted A*: a cost at most ``weight`` times the optimum.
    corner_cutting : bool, default False
        Let a diagonal step pass a blocked cell's corner (only its target cell must be free).
    max_expansions : int, optional
        Bound on the closed nodes; reaching it gives status ``"budget_exhausted"``. The goal
        test comes before the budget test.
    radius : float, default 0.0
        Clearance in cells, a guarantee on the continuous path: every segment of the returned
        polyline keeps Euclidean distance >= ``radius`` from every blocked cell's square (cube)
        and from the grid's outside (see :func:`uavplan.clearance`); on a CostGrid the blocked
        cells are its ``inf`` cells.
    threshold : float, optional
        For an array: values ``>= threshold`` are blocked (probabilities 0..1, ROS 0..100)
        instead of nonzero ones, as in :class:`~uavplan.OccupancyGrid`.
    unknown : {"blocked", "free"}, optional
        For an array: what negative values (ROS -1) and NaN mean. Without it a NaN is a
        ``ValueError``.
    connectivity : int, optional
        The neighbours a step may reach: 4 or 8 in 2D, 6 (faces), 18 (faces and edges) or 26
        in 3D; default every one (8, 26). With 4 or 6 no step is diagonal, so
        ``corner_cutting`` changes nothing. ``heuristic="octile"`` stands for the
        connectivity's exact empty-grid distance (Manhattan with 4 or 6).

    Returns
    -------
    PlanResult
        ``status`` "found", "no_path" (the goal is unreachable; :attr:`PlanResult.message`
        says why, with a ``radius`` whether the radius blocked it, found by one more search at
        radius 0) or "budget_exhausted"; the cell ``path`` (N, d) int64, its ``cost`` (on a
        CostGrid the model's cost; ``length`` stays the geometric length), the ``expanded``
        and ``generated`` counts and ``elapsed_s``.
        :attr:`PlanResult.min_clearance` is the path's exact clearance from the true
        obstacles.

    Raises
    ------
    IndexError
        If ``start`` or ``goal`` lies outside the grid (the message names it and the shape).
    ValueError
        If ``start`` or ``goal`` is blocked or has the wrong dimension, ``heuristic`` is not one
        of :data:`uavplan.HEURISTICS`, ``weight < 1``, ``radius`` is negative or not finite,
        ``corner_cutting=True`` with ``radius > 0``, ``start`` or ``goal`` is closer than
        ``radius`` to an obstacle or the border, the array has NaN without ``unknown``, or
        ``threshold`` or ``unknown`` is given with an :class:`OccupancyGrid`.
    TypeError
        If an argument has the wrong type (``weight=None``, a non-integer cell, a grid that
        is not an array, a non-integer ``connectivity``).
    MemoryError
        If the search memory cannot be allocated.
    KeyboardInterrupt
        On Ctrl-C during the search.

    See Also
    --------
    shortest_path : The same optimal cost, faster (jump-point search in 2D).
    astar_many : Many queries in parallel.
    uavplan.methods.improved_2d : The paper's method 1.

    Notes
    -----
    With ``radius > 0`` the search runs on the exact inflation (cells whose centre is closer
    than ``radius`` are blocked) without corner cutting, which suffices (docs/interpretation.md,
    "Radius"). The inflation is computed on each call (O(cells x radius)); the weightings then
    read the inflated grid.

    Examples
    --------
    >>> import numpy as np
    >>> import uavplan
    >>> grid = np.zeros((40, 30), dtype=bool)
    >>> grid[20, 0:25] = True                     # a wall with a gap at the top
    >>> r = uavplan.astar(grid, (2, 2), (37, 3))
    >>> r.status, r.path[0].tolist(), r.path[-1].tolist()
    ('found', [2, 2], [37, 3])
    >>> bool(r.cost == r.length)
    True
    >>> uavplan.astar(grid, (2, 2), (37, 3), radius=1.5).min_clearance >= 1.5
    True
    >>> uavplan.astar(grid, (2, 2), (37, 3), max_expansions=5).status
    'budget_exhausted'
    >>> r = uavplan.astar(grid, (2, 2), [(37, 3), (5, 2)])     # the nearer of two goals
    >>> r.goal_index, r.path[-1].tolist()
    (1, [5, 2])
    >>> uavplan.astar(grid, (2, 2), (5, 5), connectivity=4).cost   # no diagonal steps
    6.0
    """
    grid = _target(grid, "astar", threshold, unknown)
    start, goal = cell("start", start), _goals(goal)
    options = {**_astar_options(heuristic, weight, corner_cutting, max_expansions), "connectivity": connectivity}
    radius = real("radius", radius)
    raw = _core.search(grid, start, goal, radius=radius, **options)
    return PlanResult._from_core(
        raw, _walls(grid), _why(raw, grid, start, goal, radius, options), goal_index=_goal_index(goal, raw)
    )


def astar_many(
    grid: Any,
    starts: Sequence[Sequence[int]],
    goals: Sequence[Sequence[int]],
    *,
    heuristic: str = "octile",
    weight: float = 1.0,
    corner_cutting: bool = False,
    max_expansions: Optional[int] = None,
    radius: float = 0.0,
    threshold: Optional[float] = None,
    unknown: Optional[str] = None,
    connectivity: Optional[int] = None,
) -> list[PlanResult]:
    """Many queries ``starts[i] -> goals[i]`` on one grid, in parallel on all cores.

    The interpreter is released; Ctrl-C stops them all (``KeyboardInterrupt``, no partial
    results). Every option is as for :func:`astar` and applies to every query.

    Parameters
    ----------
    grid : OccupancyGrid, CostGrid or array_like
        As for :func:`astar`; a grid object keeps its search memory between calls.
    starts, goals : sequence of sequence of int
        The queries' cells, pairwise; the same length (one goal per query).
    heuristic : str, default "octile"
        As for :func:`astar`.
    weight : float, default 1.0
        As for :func:`astar`.
    corner_cutting : bool, default False
        As for :func:`astar`.
    max_expansions : int, optional
        As for :func:`astar`, per query.
    radius : float, default 0.0
        Clearance in cells, as for :func:`astar`.
    threshold : float, optional
        For an array: values ``>= threshold`` are blocked (probabilities 0..1, ROS 0..100)
        instead of nonzero ones, as in :class:`~uavplan.OccupancyGrid`.
    unknown : {"blocked", "free"}, optional
        For an array: what negative values (ROS -1) and NaN mean. Without it a NaN is a
        ``ValueError``.
    connectivity : int, optional
        As for :func:`astar`.

    Returns
    -------
    list of PlanResult
        One result per query, in order.

    Raises
    ------
    ValueError, TypeError, IndexError, MemoryError
        As for :func:`astar`, for any query; also a ``ValueError`` if ``starts`` and ``goals``
        differ in length.
    KeyboardInterrupt
        On Ctrl-C.

    Examples
    --------
    >>> import numpy as np
    >>> import uavplan
    >>> g = uavplan.OccupancyGrid(np.zeros((20, 20), dtype=bool))
    >>> [r.cost for r in uavplan.astar_many(g, [(0, 0), (0, 0)], [(3, 0), (5, 5)])]
    [3.0, 7.0710678118654755]
    """
    grid = _target(grid, "astar_many", threshold, unknown)
    starts, goals = cells("starts", starts), cells("goals", goals)
    options = {**_astar_options(heuristic, weight, corner_cutting, max_expansions), "connectivity": connectivity}
    radius = real("radius", radius)
    raws = _core.search_many(grid, starts, goals, radius=radius, **options)
    return [
        PlanResult._from_core(raw, _walls(grid), _why(raw, grid, s, g, radius, options))
        for raw, s, g in zip(raws, starts, goals)
    ]


def shortest_path(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    corner_cutting: bool = False,
    algorithm: str = "auto",
    max_expansions: Optional[int] = None,
    radius: float = 0.0,
    threshold: Optional[float] = None,
    unknown: Optional[str] = None,
    connectivity: Optional[int] = None,
) -> PlanResult:
    """The optimal octile path from ``start`` to ``goal``: the cost of :func:`astar` with its
    defaults, found faster.

    Parameters
    ----------
    grid : OccupancyGrid, CostGrid or array_like
        2D (8-connected) or 3D (26-connected) grid indexed ``[x, y]`` / ``[x, y, z]``, nonzero =
        blocked, as for :func:`astar`. Steps cost 1, sqrt 2, sqrt 3; on a
        :class:`~uavplan.CostGrid` what its model says (the least-cost path).
    start : sequence of int
        A free cell, one coordinate per axis.
    goal : sequence of int, or array_like of shape (k, d)
        A free cell, or several (the path goes to the cheapest; :attr:`PlanResult.goal_index`).
    corner_cutting : bool, default False
        Without it a diagonal step needs every cell of its bounding box free (the MovingAI rule).
    algorithm : {"auto", "jps", "astar"}, default "auto"
        ``"jps"``: jump-point search; in 2D block-based (Harabor & Grastien 2011 and 2014) under
        both corner rules, in 3D after Nobes et al. (SoCS 2022) without corner cutting only.
        ``"astar"``: :func:`astar`'s search. ``"auto"``: JPS in 2D; in 3D JPS without corner
        cutting unless the obstacles are scattered (uniform random cells, where nearly every cell
        is a jump point and A* is faster), else A*; on a 2D CostGrid whose costs are all > 0
        weighted jump-point search (after JPSW, Carlson et al., AAAI 2023; exact under both
        corner rules and both models); A* on a 3D CostGrid or one with a zero cost, with a
        ``connectivity`` below 8 (26) and with several goals. On a 2D grid of about 2048² cells
        or more whose bit tables are not built yet, ``"auto"`` first runs A* for about what
        building them costs (one expansion per 64 cells) and answers with it when that is enough
        (``algorithm == "astar"``), so a short query on a huge grid costs what it explores; a
        longer one builds the tables (kept with an :class:`OccupancyGrid`) and runs JPS. All are
        exact. On an :class:`OccupancyGrid` whose :meth:`~OccupancyGrid.precompute_jumps` built
        the table for the corner rule, ``"auto"`` and ``"jps"`` in 2D run JPS+ on it
        (``algorithm`` of the result ``"jps+"``).
    max_expansions : int, optional
        Budget of expanded nodes (for JPS: expanded jump points); reaching it gives status
        ``"budget_exhausted"``.
    radius : float, default 0.0
        Clearance guarantee in cells, as for :func:`astar`: the search runs on the exact
        inflation (requires ``corner_cutting=False``).
    threshold, unknown : optional
        How an array's values are read, as in :class:`OccupancyGrid`.
    connectivity : int, optional
        4 or 8 in 2D, 6, 18 or 26 in 3D, as for :func:`astar`.

    Returns
    -------
    PlanResult
        ``path`` is the full cell path with adjacent steps, like A*'s; ``cost`` on a CostGrid
        is the model's cost; :attr:`PlanResult.algorithm`
        names the search that ran (never ``"auto"``); JPS also fills
        :attr:`PlanResult.jump_points` (start and goal included). An unreachable goal gives
        status ``"no_path"`` and :attr:`PlanResult.message` says why.

    Raises
    ------
    ValueError
        A blocked or out-of-range ``start``/``goal``, an unknown ``algorithm``,
        ``max_expansions=0``, ``radius > 0`` with ``corner_cutting=True``, ``"jps"`` with
        ``corner_cutting=True`` on a 3D grid, or ``"jps"`` on a 3D CostGrid or one with a zero
        cost, with fewer neighbours or with several goals.
    TypeError
        ``algorithm`` not a string.
    MemoryError
        Search memory that cannot be allocated.
    KeyboardInterrupt
        Ctrl-C during the search (the interpreter is released; the grid stays usable).

    Notes
    -----
    Ties between equally short paths may be broken differently from :func:`astar`. The 3D
    pruning rules, the bounded diagonal jumps and the choice ``"auto"`` makes are in
    docs/interpretation.md, "3D jump-point search".

    Examples
    --------
    >>> import numpy as np, uavplan
    >>> grid = np.zeros((8, 8, 8), dtype=bool)
    >>> grid[4, :7, :] = True                  # a wall with a gap at y = 7
    >>> r = uavplan.shortest_path(grid, (0, 0, 0), (7, 0, 0))
    >>> r.algorithm, r.status, len(r.path) == r.path.shape[0]
    ('jps', 'found', True)
    >>> round(r.cost, 6) == round(uavplan.astar(grid, (0, 0, 0), (7, 0, 0)).cost, 6)
    True
    >>> r.jump_points[0].tolist(), r.jump_points[-1].tolist()
    ([0, 0, 0], [7, 0, 0])
    """
    algorithm = choice("algorithm", algorithm, ALGORITHMS)
    grid = _target(grid, "shortest_path", threshold, unknown)
    start, goal = cell("start", start), _goals(goal)
    options = {**_path_options(corner_cutting, max_expansions), "connectivity": connectivity}
    radius = real("radius", radius)
    raw, ran, jumps = _core.shortest_path(grid, start, goal, algorithm=algorithm, radius=radius, **options)
    why = _why(raw, grid, start, goal, radius, options)
    return PlanResult._from_core(raw, _walls(grid), why, ran, jumps, goal_index=_goal_index(goal, raw))


def shortest_path_many(
    grid: Any,
    starts: Sequence[Sequence[int]],
    goals: Sequence[Sequence[int]],
    *,
    corner_cutting: bool = False,
    algorithm: str = "auto",
    max_expansions: Optional[int] = None,
    radius: float = 0.0,
    threshold: Optional[float] = None,
    unknown: Optional[str] = None,
    connectivity: Optional[int] = None,
) -> list[PlanResult]:
    """Many queries ``starts[i] -> goals[i]`` of :func:`shortest_path` on one grid, in parallel.

    Parameters
    ----------
    grid : OccupancyGrid, CostGrid or array_like
        As for :func:`shortest_path`; an :class:`OccupancyGrid` keeps its bit tables and search
        memory between calls, a :class:`CostGrid` its search memory.
    starts, goals : sequence of sequence of int
        Equally many start and goal cells (one goal per query).
    corner_cutting, algorithm, max_expansions, radius, threshold, unknown, connectivity
        As for :func:`shortest_path`, the same for every query.

    Returns
    -------
    list of PlanResult
        One per query, in order, each what :func:`shortest_path` returns for it.

    Raises
    ------
    ValueError
        ``starts`` and ``goals`` of different lengths, or any error :func:`shortest_path` raises
        for a query.
    KeyboardInterrupt
        Ctrl-C during the run (all results are discarded).

    Notes
    -----
    The queries run on all cores (rayon's pool: ``RAYON_NUM_THREADS`` or the number of cores),
    with the interpreter released; each thread reuses one workspace of search memory kept with
    the grid. benchmarks/results/shortest_path.md records the speed-up from 1 to 2 threads.

    Examples
    --------
    >>> import numpy as np, uavplan
    >>> grid = uavplan.OccupancyGrid(np.zeros((16, 16), dtype=bool))
    >>> rs = uavplan.shortest_path_many(grid, [(0, 0), (3, 4)], [(15, 15), (3, 9)])
    >>> [(r.algorithm, r.status, round(r.cost, 3)) for r in rs]
    [('jps', 'found', 21.213), ('jps', 'found', 5.0)]
    """
    algorithm = choice("algorithm", algorithm, ALGORITHMS)
    grid = _target(grid, "shortest_path_many", threshold, unknown)
    starts, goals = cells("starts", starts), cells("goals", goals)
    options = {**_path_options(corner_cutting, max_expansions), "connectivity": connectivity}
    radius = real("radius", radius)
    raws = _core.shortest_path_many(grid, starts, goals, algorithm=algorithm, radius=radius, **options)
    return [
        PlanResult._from_core(raw, _walls(grid), _why(raw, grid, s, g, radius, options), ran, jumps)
        for (raw, ran, jumps), s, g in zip(raws, starts, goals)
    ]


def _path_options(corner_cutting: Any, max_expansions: Any) -> dict:
    """The search options every grid search shares, coerced (errors name them)."""
    budget = None if max_expansions is None else integer("max_expansions", max_expansions, 1)
    return {"corner_cutting": flag("corner_cutting", corner_cutting), "max_expansions": budget}


def _astar_options(heuristic: Any, weight: Any, corner_cutting: Any, max_expansions: Any) -> dict:
    """:func:`astar`'s options, coerced; an explicit ``weight=None`` is a mistake, not "default"."""
    if weight is None:
        raise TypeError("weight: expected a real number >= 1, got None")
    options = {"heuristic": choice("heuristic", heuristic, HEURISTICS), "weight": real("weight", weight)}
    return {**options, **_path_options(corner_cutting, max_expansions)}


def _target(grid: Any, who: str, threshold: Optional[float], unknown: Optional[str]) -> Any:
    """``grid`` as the optimal searches take it: a :class:`CostGrid` as is, anything else as an
    :class:`OccupancyGrid` (``_args.occupancy``)."""
    if isinstance(grid, _core.CostGrid):
        if threshold is not None or unknown is not None:
            raise ValueError(
                "threshold, unknown: the grid is a CostGrid, its cells already read; they apply to "
                "occupancy arrays (a CostGrid's NaN cells are decided by CostGrid(..., unknown=))"
            )
        return grid
    return occupancy(grid, None, who, threshold, unknown)


def _walls(grid: Any) -> Any:
    """The :class:`OccupancyGrid` a result's clearance is measured on."""
    return grid.occupancy if isinstance(grid, _core.CostGrid) else grid


def _goal_index(goal: Any, raw: tuple) -> Optional[int]:
    """Which of several goals (a (k, d) ``goal``) the path reached; None for one goal or no path."""
    goals = np.asarray(goal)
    if goals.ndim != 2 or raw[0] != "found":
        return None
    return int(np.flatnonzero((goals == raw[1][-1]).all(axis=1))[0])


def _goals(goal: Any, what: str = "goal") -> Any:
    """``goal`` coerced: one cell, or several (a (k, d) array or a sequence of cells)."""
    rows = isinstance(goal, np.ndarray) and goal.ndim == 2
    nested = isinstance(goal, (list, tuple)) and len(goal) > 0 and isinstance(goal[0], (list, tuple, np.ndarray))
    return cells(what, goal) if rows or nested else cell(what, goal)


def _why(raw: tuple, grid: Any, start: Any, goal: Any, radius: float, options: dict) -> str:
    """:attr:`PlanResult.message` of a finished search ``raw``; with a radius and no path, one
    more search at radius 0 tells whether the radius blocked the goal."""
    status, expanded = raw[0], raw[3]
    if status == "budget_exhausted":
        return f"max_expansions={options['max_expansions']} ran out after {expanded} expansions"
    if status != "no_path":
        return ""
    if np.ndim(goal) == 2:
        goal = [tuple(int(v) for v in g) for g in np.asarray(goal)]
    if radius == 0.0:
        return f"the goal {tuple(goal)} is not reachable from the start {tuple(start)}"
    free = _core.search(grid, start, goal, **{**options, "max_expansions": None})
    if free[0] == "found":
        clear, where = _core.widest_bottleneck(_walls(grid), start, free[1][-1], radius)
        return (
            f"radius={radius} blocked it: the goal {tuple(goal)} is reachable at radius 0 (cost {free[2]:.6g}), "
            f"but every way passes closer than {radius} cells to an obstacle or the grid's border; the widest way's "
            f"bottleneck is cell {tuple(where)}, clearance {clear:.4g} cells (the largest radius that reaches the goal; "
            "radius and clearance are in cells)"
        )
    return f"the goal {tuple(goal)} is not reachable from the start {tuple(start)}, even at radius 0"


def cost_to_go(
    grid: Any,
    sources: Any,
    *,
    connectivity: Optional[int] = None,
    corner_cutting: bool = False,
    radius: float = 0.0,
    max_cost: Optional[float] = None,
) -> np.ndarray:
    """The least cost from every cell to the nearest of ``sources``: a cost-to-go (distance) field.

    One Dijkstra search grown from all the sources at once, over the moves :func:`astar` takes
    (the same connectivity, corner rule and radius), so ``field[c]`` is the cost of the optimal
    path *from* cell ``c`` *to* its nearest source, priced as :func:`astar` prices a path from
    ``c`` to that source: on a :class:`~uavplan.CostGrid` with ``"enter"`` a move pays the cost
    of the cell it enters going towards the source (the source's own cost is paid, ``c``'s is
    not), with ``"mean"`` the mean of its two cells; on an occupancy grid the length. Following
    the field downhill from any cell is an optimal path to a source (tcod's Dijkstra maps,
    scikit-image's ``MCP.find_costs``).

    Parameters
    ----------
    grid : OccupancyGrid, CostGrid or array_like
        As for :func:`astar` (an array is read nonzero = blocked).
    sources : sequence of int, or array_like of shape (k, d)
        One free cell or several.
    connectivity : int, optional
        4 or 8 in 2D, 6, 18 or 26 in 3D (default 8, 26).
    corner_cutting : bool, default False
        Let a diagonal move pass a blocked cell's corner, as for :func:`astar`.
    radius : float, default 0.0
        Clearance in cells: moves run on the exact inflation, as for :func:`astar` (every
        path down the field keeps ``radius`` from the blocked squares); cells closer than
        ``radius`` to an obstacle are ``inf``. Needs ``corner_cutting=False``.
    max_cost : float, optional
        Stop the search there: cells whose cost to go exceeds it are ``inf``.

    Returns
    -------
    numpy.ndarray of float64
        An array of the grid's shape: the cost to go, 0 at the sources, ``inf`` where no source
        is reachable (blocked cells included) or beyond ``max_cost``.

    Raises
    ------
    IndexError
        A source outside the grid.
    ValueError
        A blocked source or one closer than ``radius`` to an obstacle, no sources, a
        ``connectivity`` the grid's dimension does not have, a negative ``radius`` or
        ``max_cost``, or ``radius > 0`` with ``corner_cutting=True``.
    TypeError
        An argument of the wrong type.
    MemoryError
        If the field cannot be allocated.
    KeyboardInterrupt
        On Ctrl-C (the interpreter is released while it runs).

    See Also
    --------
    astar : One path; ``astar(grid, c, s).cost == cost_to_go(grid, s)[c]``.

    Examples
    --------
    >>> import numpy as np, uavplan
    >>> costs = np.array([[1.0, 1.0, 1.0], [1.0, 5.0, 1.0], [1.0, 1.0, np.inf]])
    >>> field = uavplan.cost_to_go(uavplan.CostGrid(costs, model="enter"), (0, 0), connectivity=4)
    >>> field.tolist()
    [[0.0, 1.0, 2.0], [1.0, 2.0, 3.0], [2.0, 3.0, inf]]
    >>> float(uavplan.astar(uavplan.CostGrid(costs, model="enter"), (1, 1), (0, 0), connectivity=4).cost)
    2.0
    >>> uavplan.cost_to_go(np.zeros((3, 3)), [(0, 0), (2, 2)])[1].round(3).tolist()
    [1.0, 1.414, 1.0]
    """
    grid = _target(grid, "cost_to_go", None, None)
    field = _core.cost_to_go(
        grid, _goals(sources, "sources"), connectivity=connectivity, corner_cutting=flag("corner_cutting", corner_cutting),
        radius=real("radius", radius), max_cost=None if max_cost is None else real("max_cost", max_cost),
    )
    return field


def line_of_sight(
    grid: Any,
    a: Sequence[float],
    b: Sequence[float],
    *,
    corner_cutting: bool = False,
    threshold: Optional[float] = None,
    unknown: Optional[str] = None,
) -> bool:
    """Whether the straight segment from ``a`` to ``b`` touches no blocked cell.

    Cell ``c`` is the unit square (cube) centred on ``c``; without ``corner_cutting`` touching
    a blocked cell's edge or corner counts as a collision, with it only entering its interior
    does.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        An :class:`~uavplan.OccupancyGrid`, or an array indexed ``[x, y]`` / ``[x, y, z]``
        (nonzero = blocked) converted once for the call.
    a, b : sequence of float
        The segment's end points in cell units (fractional allowed), within the grid's extent
        ``[-0.5, n - 0.5]`` on every axis.
    corner_cutting : bool, default False
        Count only entering a blocked cell's open interior as a collision.
    threshold : float, optional
        For an array: values ``>= threshold`` are blocked (probabilities 0..1, ROS 0..100)
        instead of nonzero ones, as in :class:`~uavplan.OccupancyGrid`.
    unknown : {"blocked", "free"}, optional
        For an array: what negative values (ROS -1) and NaN mean. Without it a NaN is a
        ``ValueError``.

    Returns
    -------
    bool
        True when the segment is free.

    Raises
    ------
    IndexError
        If a point is outside the grid's extent.
    ValueError
        If a point is not finite or has the wrong dimension, or the array has NaN without
        ``unknown``.
    TypeError
        If an argument has the wrong type.

    Examples
    --------
    >>> import numpy as np
    >>> import uavplan
    >>> grid = np.zeros((5, 5), dtype=bool)
    >>> grid[2, 2] = True
    >>> uavplan.line_of_sight(grid, (0, 0), (4, 4))
    False
    >>> uavplan.line_of_sight(grid, (0, 1.5), (4, 1.5))       # touches the cell's edge
    False
    >>> uavplan.line_of_sight(grid, (0, 1.5), (4, 1.5), corner_cutting=True)
    True
    """
    grid = occupancy(grid, None, "line_of_sight", threshold, unknown)
    return _core.line_of_sight(grid, point("a", a), point("b", b), flag("corner_cutting", corner_cutting))


def clearance(
    grid: Any,
    path: Any,
    *,
    threshold: Optional[float] = None,
    unknown: Optional[str] = None,
) -> float:
    """Exact Euclidean distance (cells) from the polyline ``path`` to the obstacles.

    The obstacles are the blocked cells' squares (cubes; cell ``c`` is the closed unit square
    centred on ``c``) and the grid's outside (beyond ``[-0.5, n - 0.5]`` on any axis). This is
    what ``radius=`` guarantees in :func:`astar`, :func:`uavplan.postprocess.prune_floyd` and
    :func:`uavplan.postprocess.bspline`.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        An :class:`~uavplan.OccupancyGrid`, or an array indexed ``[x, y]`` / ``[x, y, z]``
        (nonzero = blocked) converted once for the call.
    path : array_like, shape (N, d)
        Points in cell units; one point (shape (1, d)) gives that point's clearance.
    threshold : float, optional
        For an array: values ``>= threshold`` are blocked (probabilities 0..1, ROS 0..100)
        instead of nonzero ones, as in :class:`~uavplan.OccupancyGrid`.
    unknown : {"blocked", "free"}, optional
        For an array: what negative values (ROS -1) and NaN mean. Without it a NaN is a
        ``ValueError``.

    Returns
    -------
    float
        The distance in cells; 0 if the path touches a blocked square or the border.

    Raises
    ------
    ValueError
        If ``path`` is not an (N, 2) or (N, 3) array of finite points matching the grid's
        dimension, or the array has NaN without ``unknown``.
    TypeError
        If an argument has the wrong type.

    Examples
    --------
    >>> import numpy as np
    >>> import uavplan
    >>> grid = np.zeros((10, 10), dtype=bool)
    >>> grid[5, 5] = True
    >>> uavplan.clearance(grid, [[2.0, 2.0], [7.0, 2.0]])   # 2.5 to the border and the square
    2.5
    >>> uavplan.clearance(grid, [[2.0, 5.0], [3.0, 5.0]])   # the blocked square's edge at x = 4.5
    1.5
    """
    return _core.clearance(occupancy(grid, None, "clearance", threshold, unknown), points("path", path))


def nearest_free(
    grid: Any,
    cell: Sequence[int],
    *,
    radius: float = 0.0,
    threshold: Optional[float] = None,
    unknown: Optional[str] = None,
) -> Optional[tuple[int, ...]]:
    """The free cell nearest ``cell`` whose centre keeps ``radius`` from the obstacles.

    A start or goal the planners accept at that ``radius``: its exact clearance
    (:func:`clearance` of the cell's centre, measured to the blocked squares and the grid's
    outside) is at least ``radius``. Cells are examined in shells of growing Chebyshev distance
    around ``cell``, so the work follows the distance to the answer, not the grid's size.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        An :class:`~uavplan.OccupancyGrid`, or an array indexed ``[x, y]`` / ``[x, y, z]``
        (nonzero = blocked) converted once for the call.
    cell : sequence of int
        Where to look from (inside the grid; it may be blocked).
    radius : float, default 0.0
        The clearance, in cells, the cell's centre must keep (0: any free cell).
    threshold : float, optional
        For an array: values ``>= threshold`` are blocked, as in :class:`~uavplan.OccupancyGrid`.
    unknown : {"blocked", "free"}, optional
        For an array: what negative values (ROS -1) and NaN mean.

    Returns
    -------
    tuple of int or None
        The nearest such cell by Euclidean distance between centres (``cell`` itself when it
        qualifies; among equally near ones the smallest coordinates), or None when no cell of
        the grid keeps ``radius``.

    Raises
    ------
    IndexError
        If ``cell`` lies outside the grid (the message names the axis and its range).
    ValueError
        If ``cell`` has the wrong number of coordinates or ``radius`` is negative or not finite.
    TypeError
        If ``cell`` is not integers, or the grid or ``radius`` has the wrong type.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan import astar, nearest_free
    >>> hall = np.zeros((12, 12), dtype=bool)
    >>> hall[6, :] = True                             # a wall at x = 6
    >>> nearest_free(hall, (6, 6))                    # a blocked cell: its free neighbour
    (5, 6)
    >>> nearest_free(hall, (5, 1), radius=2.0)        # 2 cells from the wall and the border
    (3, 2)
    >>> astar(hall, (3, 2), (3, 9), radius=2.0).min_clearance >= 2.0
    True
    >>> print(nearest_free(hall, (5, 1), radius=6.0))
    None
    """
    grid = occupancy(grid, None, "nearest_free", threshold, unknown)
    found = _core.nearest_free(grid, _args.cell("cell", cell), radius=real("radius", radius))
    return None if found is None else tuple(found)


def theta_star(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    lazy: bool = False,
    corner_cutting: bool = False,
    max_expansions: Optional[int] = None,
    radius: float = 0.0,
    threshold: Optional[float] = None,
    unknown: Optional[str] = None,
) -> PlanResult:
    """Any-angle path from ``start`` to ``goal`` by Theta* or Lazy Theta*, 2D and 3D.

    A* over the 8-connected (2D) or 26-connected (3D) cells with the moves of :func:`astar`,
    where a node may take its parent's parent as its own parent when the straight segment
    between them is free, so the path is a polyline through cell centres at any angle rather
    than a chain of grid steps. ``g`` is the Euclidean length of that polyline and the
    heuristic the Euclidean distance to the goal. Theta* tests each shortcut when it generates
    a node; Lazy Theta* assumes it and tests it once, when the node is expanded (fewer tests,
    the faster one in 3D).

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        Indexed ``[x, y]`` or ``[x, y, z]``, nonzero = blocked; for an array ``threshold`` and
        ``unknown`` are as in :class:`OccupancyGrid`.
    start, goal : sequence of int
        Free cells (``d`` integers each, cell units).
    lazy : bool, default False
        Lazy Theta* instead of Theta*.
    corner_cutting : bool, default False
        Without it a diagonal grid move needs every cell of its bounding box free and a segment
        collides when it touches a blocked square (cube), edge or corner included; with it only
        the target cell must be free and only entering a blocked cell's interior collides
        (:func:`line_of_sight`).
    max_expansions : int, optional
        Bound on the expanded nodes; reaching it gives status ``"budget_exhausted"``.
    radius : float, default 0.0
        Clearance (cells) the returned polyline keeps from every blocked square (cube) and from
        the grid's outside (:func:`clearance`). The nodes live on the exact inflation, as for
        :func:`astar`, and every shortcut is tested on the exact segment clearance against the
        true obstacles. Needs ``corner_cutting=False``.
    threshold : float, optional
        For an array ``grid``: values ``>= threshold`` are blocked.
    unknown : str, optional
        For an array ``grid``: what negatives and NaN mean (as in :class:`OccupancyGrid`).

    Returns
    -------
    PlanResult
        ``path``: the polyline's vertices, ``(N, d)`` int64 cells from start to goal inclusive
        (``(0, d)`` when nothing was found); ``length`` and ``cost``: its Euclidean length
        (cells); ``expanded``: expanded nodes; ``algorithm``: ``"theta_star"`` or
        ``"lazy_theta_star"``; ``message``: why nothing was found, as for :func:`astar`.
        Every segment passes :func:`line_of_sight` under ``corner_cutting`` (with a radius:
        keeps the radius), and the length never exceeds that of the optimal :func:`astar`
        path on the same query (up to rounding); an unreachable goal gives ``"no_path"``
        exactly when :func:`astar` finds none.

    Raises
    ------
    TypeError
        A ``grid``, ``start``, ``goal``, flag or number of the wrong type.
    ValueError
        A blocked ``start`` or ``goal``, a wrong number of coordinates, ``max_expansions`` below
        1, a negative or non-finite ``radius``, ``radius > 0`` with ``corner_cutting=True``, or
        an end closer than ``radius`` to an obstacle or the border.
    IndexError
        A ``start`` or ``goal`` outside the grid.
    MemoryError
        Search memory that cannot be allocated.
    KeyboardInterrupt
        Ctrl-C during the search (the interpreter is released while it runs).

    Notes
    -----
    Theta*: A. Nash, K. Daniel, S. Koenig and A. Felner, "Theta*: Any-Angle Path Planning on
    Grids", AAAI 2007. Lazy Theta*: A. Nash, S. Koenig and C. Tovey, "Lazy Theta*: Any-Angle
    Path Planning and Path Length Analysis in 3D", AAAI 2010. Neither is optimal among
    any-angle paths. Choices (docs/interpretation.md, "Theta*"): ties among equal f pop the
    latest pushed node; a shortcut is tested only where it would improve the neighbour; Lazy
    Theta*'s failed shortcut is repaired from the node's closed legal neighbours (least
    ``g + step``), and a node whose repaired ``g`` grew goes back onto the open list rather
    than being expanded at once (the paper expands it), which keeps the length within the
    octile optimum.

    Examples
    --------
    >>> import numpy as np, uavplan
    >>> grid = np.zeros((10, 10), dtype=bool)
    >>> grid[5, :8] = True                      # a wall with a gap at y = 8, 9
    >>> r = uavplan.theta_star(grid, (1, 1), (9, 1))
    >>> r.status, r.algorithm, r.path.tolist()
    ('found', 'theta_star', [[1, 1], [4, 8], [6, 8], [9, 1]])
    >>> bool(r.length < uavplan.astar(grid, (1, 1), (9, 1)).length)
    True
    >>> uavplan.theta_star(grid, (1, 1), (9, 1), lazy=True).algorithm
    'lazy_theta_star'
    """
    grid = occupancy(grid, None, "theta_star", threshold, unknown)
    start, goal = cell("start", start), cell("goal", goal)
    options = _path_options(corner_cutting, max_expansions)
    radius = real("radius", radius)
    raw = _core.theta_star(grid, start, goal, lazy=flag("lazy", lazy), radius=radius, **options)
    algorithm = "lazy_theta_star" if lazy else "theta_star"
    return PlanResult._from_core(raw, grid, _why(raw, grid, start, goal, radius, options), algorithm)
