"""Method 3 of the paper: adaptive-weight A* in 3D, its RRT and ACO baselines, piecewise
Bezier smoothing, and multi-waypoint missions (Tables 8-11).

Every planner runs in Rust with the interpreter released and returns a frozen result. The
pipeline of :func:`plan_3d` and :func:`mission_3d` is the same for all three planners: plan,
prune with the improved Floyd algorithm (:func:`uavplan.postprocess.prune_floyd`), smooth with
:func:`bezier`, so that their path lengths compare like with like.

Search return rate (paper: "the ratio of feasible grid points to total searched grid points"),
defined identically for the three planners: a planner *examines* a candidate point each time it
considers moving to it, and *accepts* it when the move is collision-free and the point is new to
the search; the rate is accepted / examined.

- A*: every expansion examines the 26 (2D: 8) neighbours of the expanded node; a neighbour is
  accepted when it is pushed onto the open list (legal move, not closed, shorter g). From the
  search's counters: accepted = generated - 1 (the start's push), examined = 26 x (expanded - 1)
  when the search stopped at the goal or the budget (that last expansion examines nothing), else
  26 x expanded.
- ACO: at every step an ant examines its cell's 26 neighbours; the legal ones it has not visited
  are accepted (its candidates).
- RRT: every extension examines its new point (and each goal connection the goal); it is
  accepted when the segment from the tree passes ``line_of_sight`` (with ``radius``: keeps it)
  and the point joins the tree.

``radius`` (cells) is the guarantee of :func:`uavplan.astar` for every planner and stage here:
A* and ACO run on the exact inflation without corner cutting, RRT tests every segment's exact
clearance, the pruning keeps it, and the Bezier fit is accepted only if every chord keeps it
plus its piece's deviation bound, so the continuous curve does too.

``min_agl`` (cells above the top of the blocked voxel below) and ``ceiling`` (the path's highest
z, cells) hold on the continuous final path the same way: every stage runs on the derived grid of
:meth:`uavplan.OccupancyGrid.with_heights` (also blocked within ``ceil(min_agl)`` voxels above a
blocked voxel of its column and above ``floor(ceiling - 0.5)``), and a path that keeps off its
blocked cubes keeps both (``src/grid/heights.rs`` has the argument). Results report the
path's ``min_height_above_ground`` (:func:`min_height_above_ground`) and ``max_z``.
"""
from __future__ import annotations

import inspect
import math
import numbers
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, Optional, Union

import numpy as np

from .. import _core
from .._args import cell, cells, choice, flag, frozen, integer, occupancy, real
from .._args import points as as_points
from .._core import OccupancyGrid
from ..metrics import path_length, turning_angle
from ..postprocess import fillet, prune_floyd
from ..result import PlanResult, Result
from ..search import HEURISTICS, shortest_path, theta_star

__all__ = [
    "DEFAULT_BETA",
    "METHODS",
    "BezierResult",
    "ColonyResult",
    "MissionResult",
    "Plan3D",
    "TreeResult",
    "aco",
    "astar_adaptive",
    "astar_return_counts",
    "bezier",
    "min_height_above_ground",
    "mission_3d",
    "plan_3d",
    "rrt",
]

Method = Literal["astar", "rrt", "aco", "optimal", "theta_star", "lazy_theta_star", "ompl"]
#: The planners :func:`plan_3d` and :func:`mission_3d` run: the paper's ``"astar"``, ``"rrt"``,
#: ``"aco"``, then the baselines beyond it (``"optimal"``, ``"theta_star"``,
#: ``"lazy_theta_star"``, ``"ompl"``), all through the same pruning and smoothing.
METHODS = ("astar", "rrt", "aco", "optimal", "theta_star", "lazy_theta_star", "ompl")
# The randomised planners, which take and record a seed.
_SEEDED = ("rrt", "aco", "ompl")
# The paper's beta ("maximum iteration count") is not given; 10^6 expansions exceeds what any
# adaptive query of Tables 8-11 needs (at most a few 10^4), so the budget never cuts them short.
#: The adaptive weight's default beta (the paper's maximum iteration count, eq. of w(n) in Section 4).
DEFAULT_BETA = 1_000_000
_SEED_LIMIT = 2**64


def _grid(grid: Any, threshold: float | None, unknown: str | None) -> OccupancyGrid:
    return occupancy(grid, None, "this planner", threshold, unknown)


def _heights(g: OccupancyGrid, min_agl: Any, ceiling: Any, points: Sequence[tuple[str, Any]] = ()) -> OccupancyGrid:
    """The derived grid of ``min_agl`` and ``ceiling`` (``g`` itself without them); each named
    point (a free cell of ``g``) blocked in it is a ValueError naming the point and why."""
    min_agl = real("min_agl", min_agl)
    ceiling = None if ceiling is None else real("ceiling", ceiling)
    if min_agl == 0.0 and ceiling is None:
        return g
    derived = g.with_heights(min_agl, ceiling)
    ground, free = g.to_numpy(), ~derived.to_numpy()
    for name, p in points:
        cell = tuple(p) if isinstance(p, (Sequence, np.ndarray)) else ()
        if len(cell) != 3 or not all(isinstance(v, numbers.Integral) for v in cell):
            continue  # not a cell: the planner's own check names it
        x, y, z = (int(v) for v in cell)
        if not all(0 <= v < n for v, n in zip((x, y, z), g.shape)) or ground[x, y, z] or free[x, y, z]:
            continue  # out of bounds or blocked: the planner's own check names it
        if ceiling is not None and z > math.floor(ceiling - 0.5):
            raise ValueError(
                f"{name}: {(x, y, z)} lies above the ceiling: its cube reaches z = {z + 0.5} > ceiling={ceiling}"
            )
        below = int(np.flatnonzero(ground[x, y, :z])[-1])
        raise ValueError(
            f"{name}: {(x, y, z)} is too low above the ground below: the blocked voxel at z = {below} is "
            f"{z - below} voxels below; min_agl={min_agl} needs more than ceil(min_agl) = {math.ceil(min_agl)}"
        )
    return derived


def min_height_above_ground(grid: Any, path: Any) -> float:
    """The lowest height of a 3D polyline above the ground below it.

    The ground of a column is the top face (z + 0.5) of its highest blocked voxel below the
    path, measured exactly per segment: the segment's xy-projection is cut where it crosses
    cell borders; within one cell z is linear in t and the voxels below stay the same for a
    path off blocked cubes, so the minimum is at the cut points, each measured against every
    column whose closed square holds it (a point on a border, to 1e-9 cells, belongs to the
    columns on both sides).

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        A 3D grid indexed ``[x, y, z]``.
    path : array_like, shape (N, 3)
        The polyline in cell units.

    Returns
    -------
    float
        The height in cells. Columns with no blocked voxel below the point do not count; NaN
        when none counts or ``path`` is empty.

    Raises
    ------
    ValueError
        If the grid is not 3D or ``path`` is not an (N, 3) array.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.methods.terrain_3d import min_height_above_ground
    >>> ground = np.zeros((4, 4, 6), dtype=bool)
    >>> ground[:, :, 0] = True                   # its top face is z = 0.5
    >>> min_height_above_ground(ground, [[0, 0, 3.0], [3, 3, 2.0]])
    1.5
    """
    ground = _grid(grid, None, None).to_numpy()
    if ground.ndim != 3:
        raise ValueError(f"grid: heights need a 3D grid [x, y, z], got {ground.ndim}D")
    pts = as_points("path", path)
    if len(pts) == 0:
        return math.nan
    nx, ny, _ = ground.shape
    heights: list[float] = []

    def columns(v: float, n: int) -> set[int]:
        # A cut point computed on a border may round off it: within 1e-9 it counts as on it.
        border = round(v + 0.5)
        cells = {border, border - 1} if abs(v + 0.5 - border) <= 1e-9 else {math.floor(v + 0.5)}
        return {c for c in cells if 0 <= c < n}

    def at(p: np.ndarray) -> None:
        for cx in columns(p[0], nx):
            for cy in columns(p[1], ny):
                col = np.flatnonzero(ground[cx, cy, : max(math.floor(p[2] - 0.5 + 1e-9) + 1, 0)])
                if len(col):
                    heights.append(float(p[2] - (col[-1] + 0.5)))

    at(pts[0])
    for a, b in zip(pts[:-1], pts[1:]):
        d = b - a
        cuts = {1.0}
        for axis in (0, 1):
            if d[axis] != 0.0:
                lo, hi = sorted((a[axis], b[axis]))
                for border in np.arange(math.ceil(lo - 0.5), math.floor(hi - 0.5) + 1) + 0.5:
                    t = (border - a[axis]) / d[axis]
                    if 0.0 < t < 1.0:
                        cuts.add(float(t))
        for t in sorted(cuts):
            at(b if t == 1.0 else a + t * d)
    return min(heights) if heights else math.nan


def _height(g: OccupancyGrid, ground: OccupancyGrid, path: np.ndarray) -> float:
    """The path's height above ``ground``, measured only where heights were asked for (``g``,
    the derived grid, is not ``ground`` itself): measuring reads the whole grid, a cost a plain
    query should not pay."""
    return min_height_above_ground(ground, path) if g is not ground and ground.ndim == 3 else math.nan


def _max_z(path: np.ndarray) -> float:
    return float(path[:, 2].max()) if path.ndim == 2 and path.shape[1] == 3 and len(path) else math.nan


def _rate(accepted: int, examined: int) -> float:
    return accepted / examined if examined else math.nan


# --- A* -------------------------------------------------------------------------------------


def astar_adaptive(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    w_max: float = 2.0,
    w_min: float = 1.0,
    beta: int = DEFAULT_BETA,
    heuristic: str = "euclidean",
    corner_cutting: bool = False,
    radius: float = 0.0,
    min_agl: float = 0.0,
    ceiling: float | None = None,
    threshold: float | None = None,
    unknown: str | None = None,
) -> PlanResult:
    """The paper's improved 3D A* with the adaptive weight (method 3, Tables 8-11).

    Euclidean h and 26-connectivity as in the paper; ``beta`` is also the search budget.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        A 3D grid indexed ``[x, y, z]`` (nonzero = blocked; 2D grids work too), converted once
        for every stage.
    start, goal : sequence of int
        Free cells ``(x, y, z)``.
    w_max, w_min : float, default 2.0 and 1.0
        The weight's range (the paper's w_max = 2, w_min = 1).
    beta : int, default DEFAULT_BETA
        The paper's "maximum iteration count": the weight reaches ``w_min`` after ``beta``
        expansions, and the search stops there (status ``"budget_exhausted"``).
    heuristic : str, default "euclidean"
        As for :func:`uavplan.astar`.
    corner_cutting : bool, default False
        As for :func:`uavplan.astar`.
    radius : float, default 0.0
        Clearance in cells, as for :func:`uavplan.astar`: the search runs on the exact inflation and the path keeps ``radius`` along every segment; needs ``corner_cutting=False``,
        and a start or goal closer than ``radius`` is a ValueError.
    min_agl : float, default 0.0
        Cells to keep above the top face of the highest blocked voxel below (3D grids): the run
        uses the derived grid of heights (module docstring).
    ceiling : float, optional
        The path's highest z, in cells (3D grids), on the same derived grid.
    threshold : float, optional
        For an array, as in :func:`uavplan.astar`: values ``>= threshold`` are blocked.
    unknown : {"blocked", "free"}, optional
        For an array, as in :func:`uavplan.astar`: what negative values and NaN mean.

    Returns
    -------
    PlanResult
        The grid search's result.

    Raises
    ------
    ValueError
        If ``start``, ``goal`` or a waypoint is blocked, closer than ``radius`` to an obstacle
        or the border, or violates ``min_agl``/``ceiling`` (the message says which and why), a
        parameter is out of range, or as for :func:`uavplan.astar`.
    IndexError
        If a cell lies outside the grid.
    TypeError
        If an argument has the wrong type.
    KeyboardInterrupt
        On Ctrl-C (the interpreter is released during the run).

    Notes
    -----
    The paper's evaluation ``f(n) = g(n) + w(n) h(n)`` with
    ``w(n) = w_max - (w_max - w_min) alpha / beta``, alpha the expansions so far
    (docs/interpretation.md, "Adaptive-weight A*").

    Examples
    --------
    >>> from uavplan import maps, methods
    >>> terrain = maps.paper_3d(1, size=60)
    >>> q = maps.paper_3d_queries(60)
    >>> r = methods.astar_adaptive(terrain, q.start, q.goal)
    >>> r.status, r.path.shape[1]
    ('found', 3)
    """
    ground = _grid(grid, threshold, unknown)
    start, goal = cell("start", start), cell("goal", goal)
    g = _heights(ground, min_agl, ceiling, [("start", start), ("goal", goal)])
    raw = _core.search(
        g,
        start,
        goal,
        heuristic=choice("heuristic", heuristic, HEURISTICS),
        weighting="adaptive",
        w_max=real("w_max", w_max),
        w_min=real("w_min", w_min),
        max_iterations=integer("beta", beta, 1),
        corner_cutting=flag("corner_cutting", corner_cutting),
        radius=real("radius", radius),
    )
    return PlanResult._from_core(raw, ground)


def astar_return_counts(result: PlanResult, ndim: int) -> tuple[int, int]:
    """The search return rate's counters of an A* result (see the module docstring).

    Parameters
    ----------
    result : PlanResult
        An A* result.
    ndim : int
        The grid's dimension: 26 neighbours in 3D, 8 in 2D.

    Returns
    -------
    accepted : int
        Neighbours pushed onto the open list (``generated - 1``).
    examined : int
        Neighbours examined: ``26 x (expanded - 1)`` when the search stopped at the goal or the
        budget, else ``26 x expanded`` (8 in 2D).

    Examples
    --------
    >>> import numpy as np
    >>> import uavplan
    >>> from uavplan.methods.terrain_3d import astar_return_counts
    >>> r = uavplan.astar(np.zeros((3, 3, 3)), (0, 0, 0), (0, 0, 1))
    >>> astar_return_counts(r, 3)
    (7, 26)
    """
    neighbours = 26 if ndim == 3 else 8
    last_examined = result.status in ("found", "budget_exhausted")
    examined = neighbours * max(result.expanded - (1 if last_examined else 0), 0)
    return max(result.generated - 1, 0), examined


# --- RRT ------------------------------------------------------------------------------------


class _ReturnRate:
    """The search return rate of a 3D planner's result (accepted / examined candidate points,
    docs/interpretation.md)."""

    accepted: int
    examined: int

    @property
    def search_return_rate(self) -> float:
        """The paper's search return rate: accepted / examined candidate points (Tables 9, 11)."""
        return _rate(self.accepted, self.examined)


@dataclass(frozen=True)
class TreeResult(_ReturnRate, Result):
    """Outcome of :func:`rrt`.

    Attributes
    ----------
    status : {"found", "no_path", "budget_exhausted"}
        The outcome.
    path : numpy.ndarray of float64, shape (N, d)
        From start to goal; empty unless found.
    length, turning_angle_deg, elapsed_s : float
        Its metrics (cells, degrees) and the time measured in Rust (seconds).
    variant : {"rrt", "rrt_star"}
        Which planner ran.
    cost : float
        The path's length in cells.
    samples : int
        The samples drawn.
    tree_size : int
        The tree's nodes.
    examined, accepted : int
        The return-rate counters (every collision-free candidate joins the tree, so the
        collision-only reading of the rate is the same).
    seed : int
        The seed of the run.
    stopped_by : {"goal", "budget", "time_limit"}
        What ended the run: RRT connected, ``max_samples`` drawn, or the time limit.
    memory_bytes : int
        The tree's memory.

    Examples
    --------
    >>> from uavplan import maps, methods
    >>> terrain = maps.paper_3d(1, size=60)
    >>> q = maps.paper_3d_queries(60)
    >>> r = methods.rrt(terrain, q.start, q.goal, seed=1)
    >>> r.status, r.variant, r.stopped_by, r.seed
    ('found', 'rrt', 'goal', 1)
    """

    variant: str
    cost: float
    samples: int
    tree_size: int
    examined: int
    accepted: int
    seed: int
    stopped_by: str
    memory_bytes: int = field(repr=False)


def rrt(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    variant: str = "rrt",
    step: float | None = None,
    goal_bias: float = 0.05,
    max_samples: int = 200_000,
    time_limit_s: float | None = None,
    seed: int = 0,
    corner_cutting: bool = False,
    rewire_factor: float = 1.1,
    radius: float = 0.0,
    min_agl: float = 0.0,
    ceiling: float | None = None,
    threshold: float | None = None,
    unknown: str | None = None,
) -> TreeResult:
    """RRT or RRT* in the grid's continuous box (method 3's sampling baseline, Tables 8-11).

    ``variant="rrt"`` (LaValle 1998) stops at the first connection; ``"rrt_star"`` (Karaman &
    Frazzoli 2011) adds choose-parent and rewiring within ``min(step, gamma (ln n / n)^(1/d))``,
    OMPL's gamma with ``rewire_factor``, and runs the whole budget. Every segment is checked
    with :func:`uavplan.line_of_sight`. The run stops at ``max_samples``, so a seed gives the
    same result on every machine.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        A 3D grid indexed ``[x, y, z]`` (nonzero = blocked; 2D grids work too), converted once
        for every stage.
    start, goal : sequence of int
        Free cells ``(x, y, z)``.
    variant : {"rrt", "rrt_star"}, default "rrt"
        The planner.
    step : float, optional
        The extension length in cells; default 4% of the longest side (20 cells on the
        paper's 500^3 maps).
    goal_bias : float, default 0.05
        The share of samples drawn at the goal (OMPL's default).
    max_samples : int, default 200000
        The sample budget.
    time_limit_s : float, optional
        A wall-clock stop in seconds, which makes results depend on the machine.
    seed : int, default 0
        Fixes the run (0 to 2^64 - 1); recorded in the result.
    corner_cutting : bool, default False
        As for :func:`uavplan.astar`.
    rewire_factor : float, default 1.1
        RRT*'s factor on OMPL's gamma.
    radius : float, default 0.0
        Clearance in cells, as for :func:`uavplan.astar`: every segment the tree accepts (extensions, goal connections, RRT* rewiring) keeps exact clearance >= ``radius`` from the blocked cubes and the border, and so does the returned path; needs ``corner_cutting=False``,
        and a start or goal closer than ``radius`` is a ValueError.
    min_agl : float, default 0.0
        Cells to keep above the top face of the highest blocked voxel below (3D grids): the run
        uses the derived grid of heights (module docstring).
    ceiling : float, optional
        The path's highest z, in cells (3D grids), on the same derived grid (samples are still drawn from the whole box).
    threshold : float, optional
        For an array, as in :func:`uavplan.astar`: values ``>= threshold`` are blocked.
    unknown : {"blocked", "free"}, optional
        For an array, as in :func:`uavplan.astar`: what negative values and NaN mean.

    Returns
    -------
    TreeResult
        The path, the tree's counters and ``stopped_by``.

    Raises
    ------
    ValueError
        If ``start``, ``goal`` or a waypoint is blocked, closer than ``radius`` to an obstacle
        or the border, or violates ``min_agl``/``ceiling`` (the message says which and why), a
        parameter is out of range (``variant``, ``step``, ``goal_bias``, ``max_samples``), or as for :func:`uavplan.astar`.
    IndexError
        If a cell lies outside the grid.
    TypeError
        If an argument has the wrong type.
    KeyboardInterrupt
        On Ctrl-C (the interpreter is released during the run).

    Examples
    --------
    >>> from uavplan import maps, methods
    >>> terrain = maps.paper_3d(1, size=60)
    >>> q = maps.paper_3d_queries(60)
    >>> star = methods.rrt(terrain, q.start, q.goal, variant="rrt_star", max_samples=2000)
    >>> star.status, star.samples, star.stopped_by
    ('found', 2000, 'budget')
    """
    ground = _grid(grid, threshold, unknown)
    start, goal = cell("start", start), cell("goal", goal)
    g = _heights(ground, min_agl, ceiling, [("start", start), ("goal", goal)])
    if step is None:
        step = 0.04 * max(g.shape)
    raw = _core.rrt(
        g,
        start,
        goal,
        variant=choice("variant", variant, ("rrt", "rrt_star")),
        step=real("step", step),
        goal_bias=real("goal_bias", goal_bias),
        max_samples=integer("max_samples", max_samples, 1, _SEED_LIMIT),
        time_limit_s=None if time_limit_s is None else real("time_limit_s", time_limit_s),
        seed=integer("seed", seed, 0, _SEED_LIMIT),
        corner_cutting=flag("corner_cutting", corner_cutting),
        rewire_factor=real("rewire_factor", rewire_factor),
        radius=real("radius", radius),
    )
    status, path, cost, samples, tree_size, examined, accepted, elapsed, seed_used, memory, stopped_by = raw
    return TreeResult(
        status=status,
        path=frozen(path),
        **_metrics(status, path),
        elapsed_s=elapsed,
        variant=variant,
        cost=cost,
        samples=samples,
        tree_size=tree_size,
        examined=examined,
        accepted=accepted,
        seed=seed_used,
        stopped_by=stopped_by,
        memory_bytes=memory,
    )._planned_on(ground)


def _metrics(status: str, path: np.ndarray) -> dict[str, float]:
    """The ``length`` and ``turning_angle_deg`` of a planner's path, NaN when nothing was found."""
    found = status == "found"
    return {
        "length": path_length(path) if found else math.nan,
        "turning_angle_deg": turning_angle(path) if found else math.nan,
    }


# --- ACO ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ColonyResult(_ReturnRate, Result):
    """Outcome of :func:`aco`.

    Attributes
    ----------
    status : {"found", "no_path", "budget_exhausted"}
        The outcome.
    path : numpy.ndarray of int64, shape (N, d)
        The best ant's cells; empty unless an ant arrived.
    length, turning_angle_deg, elapsed_s : float
        Its metrics (cells, degrees) and the time measured in Rust (seconds).
    cost : float
        The sum of its step costs.
    iterations, best_iteration : int
        Iterations run and the one that found the path.
    walks, arrivals : int
        Ant walks started and arrived.
    steps : int
        Ant steps.
    examined, feasible, accepted : int
        The return-rate counters: neighbours examined, legal moves among them, and legal
        unvisited ones (the ant's candidates).
    seed : int
        The seed of the run.
    stopped_by : {"budget", "time_limit"}
        What ended the run: every iteration ran, or the time limit.
    memory_bytes : int
        The pheromone map's memory.

    Examples
    --------
    >>> from uavplan import maps, methods
    >>> terrain = maps.paper_3d(1, size=60)
    >>> q = maps.paper_3d_queries(60)
    >>> r = methods.aco(terrain, q.start, q.goal, ants=5, iterations=5)
    >>> r.status, r.iterations, bool(0 < r.search_return_rate <= r.collision_free_rate <= 1)
    ('found', 5, True)
    """

    cost: float
    iterations: int
    best_iteration: int
    walks: int
    arrivals: int
    steps: int
    examined: int
    feasible: int
    accepted: int
    seed: int
    stopped_by: str
    memory_bytes: int = field(repr=False)

    @property
    def collision_free_rate(self) -> float:
        """The share of examined neighbours that were legal moves, ``feasible / examined``.

        Legal whether or not the ant had visited them: the collision-only reading of the
        paper's rate.
        """
        return _rate(self.feasible, self.examined)


def aco(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    ants: int = 20,
    iterations: int = 50,
    alpha: float = 1.0,
    beta: float = 2.0,
    rho: float = 0.1,
    q: float = 1.0,
    visibility: str = "detour",
    max_steps: int | None = None,
    time_limit_s: float | None = None,
    seed: int = 0,
    corner_cutting: bool = False,
    radius: float = 0.0,
    min_agl: float = 0.0,
    ceiling: float | None = None,
    threshold: float | None = None,
    unknown: str | None = None,
) -> ColonyResult:
    """Ant System on the 8/26-connected grid graph (method 3's swarm baseline, Tables 8-11).

    Dorigo et al. 1996: move probability proportional to tau^alpha eta^beta over the legal,
    unvisited neighbours; evaporation ``rho``; each arriving ant deposits ``q / L``; tau starts
    at ``ants / d(start, goal)``. Pheromone is stored sparsely per directed edge. Ants of one
    iteration walk in parallel, each with its own stream of ``seed``, so results do not depend
    on the thread count; the run stops after ``iterations``, so a seed gives the same result on
    every machine.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        A 3D grid indexed ``[x, y, z]`` (nonzero = blocked; 2D grids work too), converted once
        for every stage.
    start, goal : sequence of int
        Free cells ``(x, y, z)``.
    ants : int, default 20
        Ants per iteration.
    iterations : int, default 50
        Iterations.
    alpha, beta : float, default 1.0 and 2.0
        The exponents of pheromone and visibility.
    rho : float, default 0.1
        Evaporation per iteration.
    q : float, default 1.0
        The deposit's numerator.
    visibility : {"detour", "goal_distance"}, default "detour"
        eta = 1 / (0.1 + c_ij + d(j, goal) - d(i, goal)), or the textbook
        1 / (1 + d(j, goal)).
    max_steps : int, optional
        Walks end in dead ends or after this many steps (default 4 x the Chebyshev distance +
        100).
    time_limit_s : float, optional
        A wall-clock stop in seconds, which makes results depend on the machine.
    seed : int, default 0
        Fixes the run (0 to 2^64 - 1); recorded in the result.
    corner_cutting : bool, default False
        As for :func:`uavplan.astar`.
    radius : float, default 0.0
        Clearance in cells, as for :func:`uavplan.astar`: the ants walk on the exact inflation, so every move keeps ``radius``; needs ``corner_cutting=False``,
        and a start or goal closer than ``radius`` is a ValueError.
    min_agl : float, default 0.0
        Cells to keep above the top face of the highest blocked voxel below (3D grids): the run
        uses the derived grid of heights (module docstring).
    ceiling : float, optional
        The path's highest z, in cells (3D grids), on the same derived grid.
    threshold : float, optional
        For an array, as in :func:`uavplan.astar`: values ``>= threshold`` are blocked.
    unknown : {"blocked", "free"}, optional
        For an array, as in :func:`uavplan.astar`: what negative values and NaN mean.

    Returns
    -------
    ColonyResult
        The best ant's path and the colony's counters.

    Raises
    ------
    ValueError
        If ``start``, ``goal`` or a waypoint is blocked, closer than ``radius`` to an obstacle
        or the border, or violates ``min_agl``/``ceiling`` (the message says which and why), a
        parameter is out of range (``ants``, ``iterations``, ``rho``, ``visibility``), or as for :func:`uavplan.astar`.
    IndexError
        If a cell lies outside the grid.
    TypeError
        If an argument has the wrong type.
    KeyboardInterrupt
        On Ctrl-C (the interpreter is released during the run).

    Examples
    --------
    >>> from uavplan import maps, methods
    >>> terrain = maps.paper_3d(1, size=60)
    >>> q = maps.paper_3d_queries(60)
    >>> a = methods.aco(terrain, q.start, q.goal, ants=5, iterations=5, seed=3)
    >>> b = methods.aco(terrain, q.start, q.goal, ants=5, iterations=5, seed=3)
    >>> a.found, bool((a.path == b.path).all())      # a seed fixes the run
    (True, True)
    """
    ground = _grid(grid, threshold, unknown)
    start, goal = cell("start", start), cell("goal", goal)
    raw = _core.aco(
        _heights(ground, min_agl, ceiling, [("start", start), ("goal", goal)]),
        start,
        goal,
        ants=integer("ants", ants, 1, 2**32),
        iterations=integer("iterations", iterations, 1, 2**32),
        alpha=real("alpha", alpha),
        beta=real("beta", beta),
        rho=real("rho", rho),
        q=real("q", q),
        visibility=choice("visibility", visibility, ("detour", "goal_distance")),
        max_steps=None if max_steps is None else integer("max_steps", max_steps, 1, 2**63),
        time_limit_s=None if time_limit_s is None else real("time_limit_s", time_limit_s),
        seed=integer("seed", seed, 0, _SEED_LIMIT),
        corner_cutting=flag("corner_cutting", corner_cutting),
        radius=real("radius", radius),
    )
    (status, path, cost, (its, best_it, walks, arrivals, steps), (examined, feasible, accepted), elapsed, seed_used, memory,
     stopped_by) = raw
    return ColonyResult(
        status=status,
        path=frozen(path),
        **_metrics(status, path),
        elapsed_s=elapsed,
        cost=cost,
        iterations=its,
        best_iteration=best_it,
        walks=walks,
        arrivals=arrivals,
        steps=steps,
        examined=examined,
        feasible=feasible,
        accepted=accepted,
        seed=seed_used,
        stopped_by=stopped_by,
        memory_bytes=memory,
    )._planned_on(ground)


# --- Bezier ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class BezierResult:
    """Outcome of :func:`bezier`.

    Attributes
    ----------
    outcome : {"smooth", "repaired", "polyline"}
        The first fit was clear, a repaired one, or the fallback polyline.
    points : numpy.ndarray of float64, shape (K, d)
        The sampled curve from the first waypoint to the last (the waypoint polyline itself
        when ``outcome == "polyline"``).
    joints : numpy.ndarray of float64, shape (J, d)
        The points it passes through: the waypoints, repeated ones merged, plus midpoints the
        repair inserted.
    controls : numpy.ndarray of float64, shape (P, degree + 1, d)
        The control points of each piece.
    durations : numpy.ndarray of float64, shape (P,)
        Each piece's chord length, its parameter span (dp/dt = degree (P_1 - P_0) / duration
        at a piece's start).
    rounds : int
        Refits made.
    inserted : int
        Joints the repair inserted.
    collision_free : bool
        Whether consecutive ``points`` pass :func:`uavplan.line_of_sight` (the samples and the
        segments between them are checked, not the curve itself, which lies within
        ``max_chord_deviation`` of those segments); with ``radius > 0`` whether each of those
        segments keeps ``radius`` plus its piece's deviation bound, which makes the curve
        itself keep ``radius``.
    length : float
        The length of ``points``, in cells.
    max_chord_deviation : float
        The bound in cells on the curve's distance from the polyline through ``points``.
    max_curvature : float
        The largest curvature of the continuous curve over every piece in 1/cells (not only at
        the samples), infinite for a fallback polyline that turns.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.methods import bezier
    >>> b = bezier(np.zeros((10, 10, 10)), [[0, 0, 0], [5, 5, 2], [9, 2, 9]])
    >>> b.outcome, b.collision_free, b.joints.shape
    ('smooth', True, (3, 3))
    """

    outcome: str
    points: np.ndarray = field(repr=False)
    joints: np.ndarray = field(repr=False)
    controls: np.ndarray = field(repr=False)
    durations: np.ndarray = field(repr=False)
    rounds: int
    inserted: int
    collision_free: bool
    length: float
    max_chord_deviation: float
    max_curvature: float

    @property
    def turning_angle_deg(self) -> float:
        """The total turning of ``points``, in degrees."""
        return turning_angle(self.points)


def bezier(
    grid: Any,
    waypoints: Any,
    *,
    degree: int = 3,
    spacing: float = 0.5,
    corner_cutting: bool = False,
    max_rounds: int = 30,
    radius: float = 0.0,
    min_agl: float = 0.0,
    ceiling: float | None = None,
    threshold: float | None = None,
    unknown: str | None = None,
) -> BezierResult:
    """Piecewise Bezier curve through every waypoint, C1 at every joint, collision-checked.

    Piece i joins waypoint i to i + 1; its inner control points sit on the joints' tangents
    (bisectors of the adjacent legs) at tension x chord / degree, which makes the first
    derivative continuous across joints. The curve is sampled every ``spacing`` cells of
    control polygon; consecutive samples are checked with :func:`uavplan.line_of_sight`. Works
    on 2D and 3D grids.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        A 3D grid indexed ``[x, y, z]`` (nonzero = blocked; 2D grids work too), converted once
        for every stage.
    waypoints : array_like, shape (N, d)
        The points to pass through, in cells (typically pruned).
    degree : int, default 3
        The pieces' degree, 3 to 12.
    spacing : float, default 0.5
        Sample spacing along the control polygon, in cells.
    corner_cutting : bool, default False
        As for :func:`uavplan.astar`.
    max_rounds : int, default 30
        Refits allowed (at most 1000); after that the waypoint polyline is returned with
        ``outcome="polyline"``.
    radius : float, default 0.0
        Clearance in cells: a fit is accepted only if every chord between samples has exact
        clearance >= ``radius`` plus its piece's deviation bound, so the continuous curve
        itself keeps ``radius`` from the blocked squares (cubes) and the border; the waypoints
        should keep it too (the fallback is their polyline), and ``corner_cutting`` is moot.
    min_agl : float, default 0.0
        Cells to keep above the top face of the highest blocked voxel below (3D grids): the run
        uses the derived grid of heights (module docstring).
    ceiling : float, optional
        The path's highest z, in cells (3D grids), on the same derived grid.
    threshold : float, optional
        For an array, as in :func:`uavplan.astar`: values ``>= threshold`` are blocked.
    unknown : {"blocked", "free"}, optional
        For an array, as in :func:`uavplan.astar`: what negative values and NaN mean.

    Returns
    -------
    BezierResult
        The sampled curve, its pieces and the outcome.

    Raises
    ------
    ValueError
        If ``waypoints`` is empty or not (N, d) for the grid's d, ``degree`` is outside 3..12,
        ``spacing`` or ``radius`` is out of range.
    TypeError
        If an argument has the wrong type.

    Notes
    -----
    The paper's Bezier curve ``p(u) = sum_i p_i B_{i,n}(u)`` with the Bernstein polynomials
    ``B_{i,n}(u) = C(n, i) u^i (1 - u)^(n - i)``, pieced so that each ends where the next
    begins. A colliding piece has its joints' tensions halved twice, then its chord's midpoint
    inserted as a joint, and the curve is refitted, up to ``max_rounds`` times.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.methods import bezier
    >>> b = bezier(np.zeros((10, 10)), [[0, 0], [5, 9], [9, 0]], degree=4)
    >>> b.points[0].tolist(), b.points[-1].tolist(), b.controls.shape
    ([0.0, 0.0], [9.0, 0.0], (2, 5, 2))
    """
    raw = _core.bezier(
        _heights(_grid(grid, threshold, unknown), min_agl, ceiling),
        as_points("waypoints", waypoints),
        degree=integer("degree", degree, 3, 13),
        spacing=real("spacing", spacing),
        corner_cutting=flag("corner_cutting", corner_cutting),
        max_rounds=integer("max_rounds", max_rounds, 0, 1001),
        radius=real("radius", radius),
    )
    outcome, points, joints, controls, durations, rounds, inserted, clear, length, deviation, curvature = raw
    return BezierResult(
        outcome, frozen(points), frozen(joints), frozen(controls), frozen(durations), rounds, inserted, clear, length, deviation,
        curvature,
    )


# --- Pipeline -------------------------------------------------------------------------------

PlannerResult = Union[PlanResult, TreeResult, ColonyResult]


@dataclass(frozen=True)
class Plan3D(_ReturnRate, Result):
    """One planner run through method 3's shared pipeline: plan, prune, smooth.

    Attributes
    ----------
    status : {"found", "no_path", "budget_exhausted"}
        The planner's status.
    path : numpy.ndarray of float64, shape (N, d)
        The final path: the Bezier samples when smoothed, else the waypoints.
    length, turning_angle_deg : float
        Of ``path`` (cells, degrees), NaN when nothing was found.
    elapsed_s : float
        The planner's time (Rust), seconds.
    method : str
        The planner, one of :data:`METHODS`.
    min_height_above_ground : float
        :func:`min_height_above_ground` of ``path`` on the grid as given, measured when
        ``min_agl`` or ``ceiling`` was given; NaN when nothing was found, on a 2D grid, or when
        no height was asked for.
    max_z : float
        The highest z of ``path``; NaN when nothing was found or on a 2D grid.
    raw_path : numpy.ndarray of float64, shape (N, d)
        The planner's path.
    raw_length : float
        Its length in cells.
    waypoints : numpy.ndarray of float64
        Its Floyd-pruned form.
    smoothing : str
        The Bezier outcome, ``"fillet"`` / ``"polyline"`` with ``max_curvature``, or ``"off"``.
    examined, accepted : int
        The return-rate counters.
    post_s : float
        The pruning and smoothing wall time, seconds.
    seed : int or None
        The seed (None for A*).
    work : int
        Expansions (A*), samples (RRT) or ant steps (ACO).
    memory_bytes : int
        The planner's memory.
    planner : PlanResult or TreeResult or ColonyResult
        The planner's own result.
    smoothing_note : str
        Why the curvature bound could not be kept, when it could not.
    message : str
        Why nothing was found, empty when found: the planner's own message where it has one
        (:attr:`uavplan.PlanResult.message` of the A*, optimal and Theta* planners), else the
        status and the work the sampling planner spent.

    Examples
    --------
    >>> from uavplan import maps, methods
    >>> terrain = maps.paper_3d(1, size=60)
    >>> q = maps.paper_3d_queries(60)
    >>> p = methods.plan_3d(terrain, q.start, q.goal, "rrt", seed=2)
    >>> p.method, p.seed, p.smoothing in ("smooth", "repaired"), 0 < p.search_return_rate <= 1
    ('rrt', 2, True, True)
    >>> import numpy as np
    >>> walled = np.zeros((8, 8, 4), dtype=bool)
    >>> walled[4] = True
    >>> blocked = methods.plan_3d(walled, (1, 1, 1), (6, 6, 1))
    >>> bool(blocked), blocked.message
    (False, 'the astar planner ended after 128 expansions without reaching the goal')
    """

    method: str
    min_height_above_ground: float
    max_z: float
    raw_path: np.ndarray = field(repr=False)
    raw_length: float
    waypoints: np.ndarray = field(repr=False)
    smoothing: str
    examined: int
    accepted: int
    post_s: float
    seed: int | None
    work: int
    memory_bytes: int = field(repr=False)
    planner: PlannerResult = field(repr=False)
    smoothing_note: str = ""
    message: str = ""


def _message(method: str, result: Any, work: int) -> str:
    """:attr:`Plan3D.message`: empty when found, else the planner's own or its status and work."""
    if result.status == "found":
        return ""
    own = getattr(result, "message", "")
    if own:
        return own
    spent = f"after {work} {_WORK.get(method, 'steps')}" if work else "within its limits"
    if result.status == "budget_exhausted":
        return f"the {method} planner's budget ran out {spent} before it reached the goal"
    return f"the {method} planner ended {spent} without reaching the goal"


# What Plan3D.work counts for each planner.
_WORK = {"rrt": "samples", "aco": "ant steps", "astar": "expansions", "optimal": "expansions"}


def _run_planner(g: OccupancyGrid, start, goal, method: str, seed: int, options: dict) -> tuple:
    """(planner result, raw path as float64, accepted, examined, work, memory, seed or None)."""
    planner = _planner(method)
    taken = ("grid", "start", "goal", "seed", "lazy", "min_agl", "ceiling", "threshold", "unknown")
    names = [p for p in inspect.signature(planner).parameters if p not in taken]
    unknown = sorted(set(options) - set(names))
    if unknown:
        raise TypeError(
            f"options: {', '.join(unknown)} not accepted by the {method!r} planner ({planner.__name__}); "
            f"accepted: {', '.join(names)}"
        )
    if method == "rrt":
        r = rrt(g, start, goal, seed=seed, **options)
        return r, np.asarray(r.path, dtype=np.float64), r.accepted, r.examined, r.samples, r.memory_bytes, r.seed
    if method == "aco":
        r = aco(g, start, goal, seed=seed, **options)
        return r, r.path.astype(np.float64), r.accepted, r.examined, r.steps, r.memory_bytes, r.seed
    if method == "ompl":
        r = planner(g, start, goal, seed=seed, **options)
        return r, np.asarray(r.path, dtype=np.float64), 0, 0, 0, 0, r.seed
    if method in ("theta_star", "lazy_theta_star"):
        r = planner(g, start, goal, lazy=method == "lazy_theta_star", **options)
    else:
        r = planner(g, start, goal, **options)
    # The return rate counts neighbours examined per expansion: jump-point search examines
    # none that way, so its rate is undefined (NaN) rather than a number on another scale.
    accepted, examined = (0, 0) if r.algorithm == "jps" else astar_return_counts(r, g.ndim)
    return r, r.path.astype(np.float64), accepted, examined, r.expanded, r.memory_bytes, None


def _planner(method: str) -> Any:
    """The function :func:`plan_3d`'s ``method`` names (OMPL imported only when asked for)."""
    if method == "ompl":
        from ..baselines.ompl import ompl_plan

        return ompl_plan
    planners = {
        "astar": astar_adaptive,
        "rrt": rrt,
        "aco": aco,
        "optimal": shortest_path,
        "theta_star": theta_star,
        "lazy_theta_star": theta_star,
    }
    if method not in planners:
        raise ValueError(f"method: unknown planner {method!r}; accepted: {', '.join(METHODS)}")
    return planners[method]


def _smooth(
    g: OccupancyGrid,
    waypoints: np.ndarray,
    smooth: bool,
    degree: int,
    spacing: float,
    corner_cutting: bool,
    radius: float,
    max_curvature: Optional[float],
):
    """(points, outcome, note): the Bezier fit, or with ``max_curvature`` the corner fillets
    (outcome "fillet", or "polyline" with the reason as the note)."""
    if not smooth or len(waypoints) == 0:
        return waypoints, "off", ""
    if max_curvature is not None:
        f = fillet(g, waypoints, max_curvature=max_curvature, corner_cutting=corner_cutting, radius=radius)
        return f.points, "polyline" if f.fallback else "fillet", f.reason or ""
    b = bezier(g, waypoints, degree=degree, spacing=spacing, corner_cutting=corner_cutting, radius=radius)
    return b.points, b.outcome, ""


def plan_3d(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    method: str = "astar",
    *,
    seed: int = 0,
    prune: bool = True,
    smooth: bool = True,
    degree: int = 3,
    spacing: float = 0.5,
    radius: float = 0.0,
    min_agl: float = 0.0,
    ceiling: float | None = None,
    max_curvature: float | None = None,
    threshold: float | None = None,
    unknown: str | None = None,
    **options: Any,
) -> Plan3D:
    """Method 3's pipeline: plan with one planner, prune with Floyd, smooth with Bezier curves.

    ``method`` is one of the paper's planners, "astar" (:func:`astar_adaptive`), "rrt"
    (:func:`rrt`) or "aco" (:func:`aco`), or a baseline beyond the paper, "optimal"
    (:func:`uavplan.shortest_path`), "theta_star" / "lazy_theta_star"
    (:func:`uavplan.theta_star`) or "ompl" (:func:`uavplan.baselines.ompl_plan`), so that every
    planner's path length compares like with like (Tables 8-9). Works on 2D and 3D grids; the
    grid is converted once for every stage.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        A 3D grid indexed ``[x, y, z]`` (nonzero = blocked; 2D grids work too), converted once
        for every stage.
    start, goal : sequence of int
        Free cells ``(x, y, z)``.
    method : {"astar", "rrt", "aco", "optimal", "theta_star", "lazy_theta_star", "ompl"}, default "astar"
        The planner (:data:`METHODS`).
    seed : int, default 0
        Passed to RRT, ACO and OMPL.
    prune : bool, default True
        Prune with :func:`uavplan.postprocess.prune_floyd`.
    smooth : bool, default True
        Smooth with :func:`bezier`.
    degree : int, default 3
        The Bezier pieces' degree.
    spacing : float, default 0.5
        The Bezier sample spacing, cells.
    radius : float, default 0.0
        Clearance in cells for the planner, the pruning and the smoothing: the raw path, the
        waypoints and the final path (the continuous Bezier curve too) keep Euclidean distance
        >= ``radius`` from the blocked squares (cubes) and the border; needs
        ``corner_cutting=False``, and a start or goal closer than ``radius`` is a ValueError.
    min_agl : float, default 0.0
        Cells above the top face of the highest blocked voxel below, held on the continuous
        final path (3D grids, ``0 <= min_agl <= ceiling <= nz - 0.5``).
    ceiling : float, optional
        The final path's highest z, in cells (3D grids).
    max_curvature : float, optional
        1/cells: smooth with :func:`uavplan.postprocess.fillet` instead, so the final path's
        curvature never exceeds it (``smoothing == "fillet"``); where the waypoints or the map
        leave no room for that, the result keeps the waypoint polyline
        (``smoothing == "polyline"``) and ``smoothing_note`` says where and why.
    threshold : float, optional
        For an array, as in :func:`uavplan.astar`: values ``>= threshold`` are blocked.
    unknown : {"blocked", "free"}, optional
        For an array, as in :func:`uavplan.astar`: what negative values and NaN mean.
    **options
        Passed to the planner (e.g. ``w_max`` for A*, ``max_samples`` for RRT, ``ants`` for
        ACO, ``corner_cutting`` for any).

    Returns
    -------
    Plan3D
        The final path, the planner's path and the return-rate counters.

    Raises
    ------
    ValueError
        If ``start``, ``goal`` or a waypoint is blocked, closer than ``radius`` to an obstacle
        or the border, or violates ``min_agl``/``ceiling`` (the message says which and why), a
        parameter is out of range, ``method`` is not one of :data:`METHODS`, or an option is unknown to the planner, or as for :func:`uavplan.astar`.
    IndexError
        If a cell lies outside the grid.
    TypeError
        If an argument has the wrong type.
    KeyboardInterrupt
        On Ctrl-C (the interpreter is released during the run).

    Notes
    -----
    ``min_agl`` and ``ceiling``: the planner, the pruning and the smoothing run on the derived
    grid of heights, built once (module docstring). The result reports ``max_z`` of the final
    path and, when ``min_agl`` or ``ceiling`` is given, its ``min_height_above_ground`` (NaN
    otherwise: measuring reads the whole grid; :func:`min_height_above_ground` measures any
    path).

    Examples
    --------
    >>> from uavplan import maps, methods
    >>> terrain = maps.paper_3d(1, size=60)
    >>> q = maps.paper_3d_queries(60)
    >>> p = methods.plan_3d(terrain, q.start, q.goal)
    >>> p.status, p.method, p.seed, bool(p.length <= p.raw_length)
    ('found', 'astar', None, True)
    >>> high = methods.plan_3d(terrain, q.mission[0], q.mission[-1], min_agl=1.0)
    >>> bool(high.min_height_above_ground >= 1.0)
    True
    """
    g = _grid(grid, threshold, unknown)
    start, goal = cell("start", start), cell("goal", goal)
    derived = _heights(g, min_agl, ceiling, [("start", start), ("goal", goal)])
    return _plan(derived, g, start, goal, method, seed, prune, smooth, degree, spacing, radius, options, max_curvature)


def _plan(
    g: OccupancyGrid,
    ground: OccupancyGrid,
    start: Sequence[int],
    goal: Sequence[int],
    method: str,
    seed: int,
    prune: bool,
    smooth: bool,
    degree: int,
    spacing: float,
    radius: float,
    options: dict,
    max_curvature: Optional[float] = None,
) -> Plan3D:
    """:func:`plan_3d` on the derived grid ``g``; heights are measured on ``ground``."""
    prune, smooth = flag("prune", prune), flag("smooth", smooth)
    radius = real("radius", radius)
    corner_cutting = flag("corner_cutting", options.get("corner_cutting", False))
    result, raw, accepted, examined, work, memory, used_seed = _run_planner(
        g, start, goal, method, seed, {**options, "radius": radius}
    )
    clock = time.perf_counter()
    if len(raw) and prune:
        waypoints = prune_floyd(g, raw, corner_cutting=corner_cutting, radius=radius)
    else:
        waypoints = raw
    path, smoothing, note = _smooth(g, waypoints, smooth, degree, spacing, corner_cutting, radius, max_curvature)
    post = time.perf_counter() - clock
    found = len(raw) > 0
    path = np.asarray(path, dtype=np.float64)
    return Plan3D(
        method=method,
        min_height_above_ground=_height(g, ground, path) if found else math.nan,
        max_z=_max_z(path) if found else math.nan,
        status=result.status,
        raw_path=frozen(raw),
        raw_length=path_length(raw) if found else math.nan,
        waypoints=frozen(np.asarray(waypoints)),
        path=frozen(np.asarray(path)),
        length=path_length(path) if found else math.nan,
        turning_angle_deg=turning_angle(path) if found else math.nan,
        smoothing=smoothing,
        examined=examined,
        accepted=accepted,
        elapsed_s=result.elapsed_s,
        post_s=post,
        seed=used_seed,
        work=work,
        memory_bytes=memory,
        planner=result,
        smoothing_note=note,
        message=_message(method, result, work),
    )._planned_on(ground)


@dataclass(frozen=True)
class MissionResult(_ReturnRate, Result):
    """A multi-waypoint mission (:func:`mission_3d`, Tables 10-11).

    Attributes
    ----------
    status : {"found", "no_path", "budget_exhausted"}
        "found" when every leg was, else the failing leg's.
    path : numpy.ndarray of float64, shape (N, d)
        The final path: the whole route smoothed once, passing through every mission waypoint;
        empty unless found.
    length, turning_angle_deg : float
        Of ``path`` (cells, degrees).
    elapsed_s : float
        The planners' time summed over the legs, seconds.
    method : str
        The planner, one of :data:`METHODS`.
    min_height_above_ground, max_z : float
        Of ``path``, as in :class:`Plan3D`; NaN unless found.
    legs : tuple of Plan3D
        One per leg (planned and pruned, not smoothed).
    waypoints : numpy.ndarray of float64
        The stitched waypoints of the legs.
    smoothing : str
        As in :class:`Plan3D`.
    examined, accepted : int
        The return-rate counters, summed over the legs.
    post_s : float
        The pruning and smoothing wall time, seconds.
    seed : int or None
        Leg i used seed ``seed + i`` (RRT, ACO); None for A*.
    smoothing_note : str
        As in :class:`Plan3D`.

    Examples
    --------
    >>> from uavplan import maps, methods
    >>> terrain = maps.paper_3d(1, size=60)
    >>> q = maps.paper_3d_queries(60)
    >>> m = methods.mission_3d(terrain, q.mission)
    >>> m.status, len(m.legs), bool(m.length <= m.raw_length)
    ('found', 3, True)
    """

    method: str
    min_height_above_ground: float
    max_z: float
    legs: tuple[Plan3D, ...] = field(repr=False)
    waypoints: np.ndarray = field(repr=False)
    smoothing: str
    examined: int
    accepted: int
    post_s: float
    seed: int | None
    smoothing_note: str = ""

    @property
    def raw_length(self) -> float:
        """The planners' path lengths summed over the legs, in cells."""
        return float(sum(leg.raw_length for leg in self.legs))


def mission_3d(
    grid: Any,
    waypoints: Sequence[Sequence[int]],
    method: str = "astar",
    *,
    seed: int = 0,
    smooth: bool = True,
    degree: int = 3,
    spacing: float = 0.5,
    radius: float = 0.0,
    min_agl: float = 0.0,
    ceiling: float | None = None,
    max_curvature: float | None = None,
    threshold: float | None = None,
    unknown: str | None = None,
    **options: Any,
) -> MissionResult:
    """Plan a mission through several waypoints in order (paper, Tables 10-11).

    Plans each leg with ``method`` (as in :func:`plan_3d`, leg i with seed ``seed + i``),
    prunes each leg on its own so that every mission waypoint stays a joint, stitches the legs,
    and smooths the whole route with one :func:`bezier` curve, which interpolates its joints
    and so passes through every mission waypoint, with a continuous tangent there too. A leg
    that fails makes the mission's status that leg's status and leaves ``path`` empty. Works in
    2D too.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        A 3D grid indexed ``[x, y, z]`` (nonzero = blocked; 2D grids work too), converted once
        for every stage.
    waypoints : sequence of sequence of int
        The start, the intermediate waypoints and the destination, free cells (at least 2).
    method : str, default "astar"
        The planner of every leg, one of :data:`METHODS` (as in :func:`plan_3d`).
    seed : int, default 0
        Leg i uses ``seed + i`` (RRT, ACO, OMPL).
    smooth : bool, default True
        Smooth the route with :func:`bezier`.
    degree : int, default 3
        The Bezier pieces' degree.
    spacing : float, default 0.5
        The Bezier sample spacing, cells.
    radius : float, default 0.0
        As for :func:`plan_3d`: every leg and the smoothed route keep it (every mission
        waypoint must keep it too).
    min_agl : float, default 0.0
        As for :func:`plan_3d`, on every leg and the smoothed route (the derived grid is built
        once).
    ceiling : float, optional
        As for :func:`plan_3d`.
    max_curvature : float, optional
        As for :func:`plan_3d` (the whole route is filleted).
    threshold : float, optional
        For an array, as in :func:`uavplan.astar`: values ``>= threshold`` are blocked.
    unknown : {"blocked", "free"}, optional
        For an array, as in :func:`uavplan.astar`: what negative values and NaN mean.
    **options
        Passed to the planner, as for :func:`plan_3d`.

    Returns
    -------
    MissionResult
        The route and its legs.

    Raises
    ------
    ValueError
        If ``start``, ``goal`` or a waypoint is blocked, closer than ``radius`` to an obstacle
        or the border, or violates ``min_agl``/``ceiling`` (the message says which and why), a
        parameter is out of range, fewer than 2 waypoints are given (a waypoint's error names its index, ``waypoints[2]: ...``), or as for :func:`uavplan.astar`.
    IndexError
        If a cell lies outside the grid.
    TypeError
        If an argument has the wrong type.
    KeyboardInterrupt
        On Ctrl-C (the interpreter is released during the run).

    Examples
    --------
    >>> from uavplan import maps, methods
    >>> terrain = maps.paper_3d(1, size=60)
    >>> q = maps.paper_3d_queries(60)
    >>> m = methods.mission_3d(terrain, q.mission, "rrt", seed=5)
    >>> m.status, [leg.seed for leg in m.legs]
    ('found', [5, 6, 7])
    """
    ground = _grid(grid, threshold, unknown)
    seed = integer("seed", seed, 0, _SEED_LIMIT)
    radius = real("radius", radius)
    points = cells("waypoints", waypoints)
    if len(points) < 2:
        raise ValueError(f"waypoints: a mission needs at least 2 points (start and destination), got {len(points)}")
    g = _heights(ground, min_agl, ceiling, [(f"waypoints[{i}]", p) for i, p in enumerate(points)])
    legs = []
    for i, (a, b) in enumerate(zip(points[:-1], points[1:])):
        leg_seed = (seed + i) % _SEED_LIMIT
        leg = _plan(g, ground, a, b, method, leg_seed, True, False, degree, spacing, radius, options)
        legs.append(leg)
        if not leg.found:
            break
    status = next((leg.status for leg in legs if not leg.found), "found")
    corner_cutting = flag("corner_cutting", options.get("corner_cutting", False))
    clock = time.perf_counter()
    if status == "found":
        stitched = np.concatenate([legs[0].waypoints] + [leg.waypoints[1:] for leg in legs[1:]])
        path, smoothing, note = _smooth(g, stitched, smooth, degree, spacing, corner_cutting, radius, max_curvature)
        length, turning = path_length(path), turning_angle(path)
        path = np.asarray(path, dtype=np.float64)
        height, top = _height(g, ground, path), _max_z(path)
    else:
        stitched = np.zeros((0, g.ndim))
        path, smoothing, note, length, turning = stitched, "off", "", math.nan, math.nan
        height, top = math.nan, math.nan
    post = time.perf_counter() - clock + sum(leg.post_s for leg in legs)
    return MissionResult(
        method=method,
        min_height_above_ground=height,
        max_z=top,
        status=status,
        legs=tuple(legs),
        waypoints=frozen(np.asarray(stitched, dtype=np.float64)),
        path=frozen(np.asarray(path, dtype=np.float64)),
        length=length,
        turning_angle_deg=turning,
        smoothing=smoothing,
        examined=sum(leg.examined for leg in legs),
        accepted=sum(leg.accepted for leg in legs),
        elapsed_s=sum(leg.elapsed_s for leg in legs),
        post_s=post,
        seed=seed if method in _SEEDED else None,
        smoothing_note=note,
    )._planned_on(ground)
