"""Beyond the paper: how much ground risk a slightly longer path removes (issue 21).

Published risk-aware planners trade little length for much less risk over people: 72 % less
ground risk for a 6 % longer path (Drones 2025, 9(10):666), 89 % less third-party risk for 1.9 %
more distance (Zhou et al., Risk Analysis). The ``risk`` report measures the same trade-off with
uavplan's optimal search on a :class:`uavplan.CostGrid`: each cell costs ``1 + w p`` per unit
length (``"mean"`` model), ``p`` a seeded synthetic population density in [0, 1], and the risk
weight ``w`` sweeps up from :data:`REFERENCE_WEIGHT` (the shortest path, its ties broken towards
less risk: the reference every percentage is against). Each ``w`` gives the path of least
``length + w risk``, so the sweep traces the Pareto front of length against accumulated risk
(its supported points). The accumulated risk is the population's line integral along the path
under the same model, ``sum_i |step_i| (p_a + p_b) / 2``.

Two maps: a 1024 x 1024 block map (:func:`uavplan.maps.random_2d`, 5 % blocked; 256 x 256 with
``--quick``) and nav2's depot map (``uavplan.data.path("depot.yaml")``, 604 x 307), each under its
own seeded population (:func:`population`). The verdict lines say how much of the shortest
path's risk the least risky path at most 5 % and 10 % longer removes (:func:`within_budget`:
bisection on the weight for the front's best supported point within the budget).
"""
from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .. import data
from .._core import CostGrid
from ..maps.blocks import random_2d
from ..maps.ros import load_ros_map
from ..search import shortest_path
from .claims import Claim, decide
from .table import Output, Report, Settings, Size, Table, run_all

__all__ = [
    "BUDGETS",
    "DEPOT",
    "DEPOT_QUERY",
    "REFERENCE_WEIGHT",
    "REPORTS",
    "WEIGHTS",
    "WEIGHTS_QUICK",
    "accumulated_risk",
    "population",
    "risk_map",
    "sweep",
    "within_budget",
]

#: The reference's risk weight: the shortest path, its ties broken towards less risk (a plain
#: search's shortest path is any one of the ties, some far riskier).
REFERENCE_WEIGHT = 1e-6
#: The risk weights of the sweep (cost per unit length ``1 + w p``), the reference first.
WEIGHTS = (REFERENCE_WEIGHT, 0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0, 256.0)
#: The risk weights with ``--quick``.
WEIGHTS_QUICK = (REFERENCE_WEIGHT, 0.5, 2.0, 8.0, 32.0, 128.0)
#: The length budgets of the verdicts: at most 5 % and 10 % longer than the shortest path.
BUDGETS = (5.0, 10.0)
#: The depot map of nav2, shipped with the package (:mod:`uavplan.data`).
DEPOT = data.path("depot.yaml")
#: The depot's start and goal: free cells 12 cells in from its lower-left and upper-right corners.
DEPOT_QUERY = ((12, 12), (590, 294))
_PUBLISHED = "not in the paper; published: 72 % less ground risk for a 6 % longer path (Drones 2025, 9(10):666)"


def population(shape: Sequence[int], seed: int, *, towns: int = 14) -> np.ndarray:
    """A seeded synthetic population density over a 2D map, in [0, 1].

    A thin background (0.02) and ``towns`` Gaussian towns: half centred near the diagonal from
    cell (0, 0) to the far corner (where a shortest path between them runs, within 15 % of the
    map's side), half anywhere; each town's spread is 3-10 % of the side, its peak
    log-normal. The sum is scaled to a maximum of 1.

    Parameters
    ----------
    shape : sequence of int
        ``(nx, ny)``.
    seed : int
        The seed.
    towns : int, default 14
        How many towns.

    Returns
    -------
    numpy.ndarray of float64
        ``[x, y]`` densities.

    Examples
    --------
    >>> from uavplan.experiments.risk import population
    >>> p = population((64, 48), 0)
    >>> p.shape, float(p.max()), bool(p.min() > 0)
    ((64, 48), 1.0, True)
    """
    nx, ny = (int(n) for n in shape)
    side = max(nx, ny)
    rng = np.random.default_rng(seed)
    x = np.arange(nx, dtype=np.float64)[:, None]
    y = np.arange(ny, dtype=np.float64)[None, :]
    density = np.full((nx, ny), 0.02)
    for k in range(towns):
        if k % 2 == 0:
            t = rng.uniform(0.1, 0.9)
            cx, cy = t * (nx - 1) + rng.normal(0, 0.15 * side), t * (ny - 1) + rng.normal(0, 0.15 * side)
        else:
            cx, cy = rng.uniform(0, nx - 1), rng.uniform(0, ny - 1)
        spread = rng.uniform(0.03, 0.10) * side
        peak = rng.lognormal(0.0, 0.7)
        density += peak * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2 * spread**2))
    return density / density.max()


def risk_map(name: str, seed: int, *, quick: bool = False) -> tuple[np.ndarray, np.ndarray, tuple[int, int], tuple[int, int]]:
    """One map of the report: its grid, population, start and goal.

    Parameters
    ----------
    name : {"blocks", "depot"}
        The 1024 x 1024 block map (256 x 256 with ``quick``) or nav2's depot map.
    seed : int
        The run's seed (the block map's and the population's).
    quick : bool, default False
        The smaller block map.

    Returns
    -------
    grid : numpy.ndarray of bool
        ``[x, y]``, True blocked.
    density : numpy.ndarray of float64
        :func:`population` over it (seed ``seed`` for the block map, ``seed + 1`` for the depot).
    start, goal : tuple of int
        The block map's corners; on the depot, :data:`DEPOT_QUERY` (near its lower-left and
        upper-right corners).

    Raises
    ------
    ValueError
        If ``name`` is not a map of the report.

    Examples
    --------
    >>> from uavplan.experiments.risk import risk_map
    >>> grid, density, start, goal = risk_map("depot", 0)
    >>> grid.shape == density.shape, start, goal
    (True, (12, 12), (590, 294))
    """
    if name not in _LABELS:
        raise ValueError(f"name: the risk report's maps are 'blocks' and 'depot', got {name!r}")
    return _built(name, int(seed), bool(quick))


@functools.lru_cache(maxsize=4)
def _built(name: str, seed: int, quick: bool) -> tuple[np.ndarray, np.ndarray, tuple[int, int], tuple[int, int]]:
    """:func:`risk_map`, built once per process (a sweep searches each map many times); read-only."""
    if name == "blocks":
        grid, start, goal = random_2d(256 if quick else 1024, 0.05, seed)
        density = population(grid.shape, seed)
    else:
        grid, (start, goal) = load_ros_map(DEPOT).grid, DEPOT_QUERY
        density = population(grid.shape, seed + 1)
    density.flags.writeable = False
    return np.asarray(grid), density, start, goal


def accumulated_risk(path: Any, density: np.ndarray) -> float:
    """The population's line integral along a cell path under the ``"mean"`` model.

    ``sum_i |p_{i+1} - p_i| (density[p_i] + density[p_{i+1}]) / 2``: each step's length times
    the mean density of its two cells, the risk part of a ``1 + w p`` cost grid's cost.

    Parameters
    ----------
    path : array_like of int, shape (N, 2)
        Cells.
    density : numpy.ndarray
        ``[x, y]``.

    Returns
    -------
    float
        In cells times density; 0 for a single cell.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.experiments.risk import accumulated_risk
    >>> density = np.array([[0.0, 1.0], [1.0, 1.0]])
    >>> round(accumulated_risk([[0, 0], [1, 1]], density), 6)      # sqrt(2) (0 + 1) / 2
    0.707107
    """
    cells = np.asarray(path, dtype=np.int64)
    values = density[cells[:, 0], cells[:, 1]]
    steps = np.linalg.norm(np.diff(cells, axis=0).astype(np.float64), axis=1)
    return float((steps * (values[:-1] + values[1:]) / 2).sum())


def sweep(name: str, seed: int, weight: float, quick: bool = False) -> dict[str, Any]:
    """The least ``length + weight * risk`` path on one map of the report.

    Parameters
    ----------
    name : {"blocks", "depot"}
        As for :func:`risk_map`.
    seed : int
        The run's seed.
    weight : float
        The risk weight ``w`` (cells cost ``1 + w p``).
    quick : bool, default False
        As for :func:`risk_map`.

    Returns
    -------
    dict
        ``map``, ``weight``, ``found``, ``length`` (cells), ``risk`` (:func:`accumulated_risk`),
        ``cost`` (the search's), ``expanded``, ``seconds`` and the ``path``.

    Examples
    --------
    >>> from uavplan.experiments.risk import sweep
    >>> plain, careful = sweep("depot", 0, 0.0), sweep("depot", 0, 64.0)
    >>> bool(careful["length"] >= plain["length"] and careful["risk"] <= plain["risk"])
    True
    """
    grid, density, start, goal = risk_map(name, seed, quick=quick)
    costs = np.where(grid, np.inf, 1.0 + weight * density)
    result = shortest_path(CostGrid(costs, model="mean"), start, goal)
    found = result.status == "found"
    return {
        "map": name,
        "weight": float(weight),
        "found": found,
        "length": float(result.length) if found else math.nan,
        "risk": accumulated_risk(result.path, density) if found else math.nan,
        "cost": float(result.cost),
        "expanded": int(result.expanded),
        "seconds": float(result.elapsed_s),
        "path": np.asarray(result.path),
    }


def within_budget(name: str, seed: int, budget: float, quick: bool = False, steps: int = 10) -> dict[str, Any]:
    """The least risky path at most ``budget`` percent longer than the shortest, by bisection on
    the risk weight.

    Along the sweep the optimal path's length never falls and its risk never rises as the weight
    grows, so the largest weight whose path fits the budget gives the least risk among the
    front's supported points there; it is found by bisection on ``log w`` between
    :data:`REFERENCE_WEIGHT` and ``2**10``.

    Parameters
    ----------
    name : {"blocks", "depot"}
        As for :func:`risk_map`.
    seed : int
        The run's seed.
    budget : float
        Percent more length than the shortest path, >= 0.
    quick : bool, default False
        As for :func:`risk_map`.
    steps : int, default 10
        Bisection steps.

    Returns
    -------
    dict
        ``map``, ``budget``, ``weight``, ``longer_pct`` and ``risk_removed_pct`` (against the
        reference path), ``searches``.

    Examples
    --------
    >>> from uavplan.experiments.risk import within_budget
    >>> t = within_budget("depot", 0, 5.0, steps=3)
    >>> bool(t["longer_pct"] <= 5.0 and t["risk_removed_pct"] >= 0.0), t["searches"]
    (True, 5)
    """
    base = sweep(name, seed, REFERENCE_WEIGHT, quick)
    limit = base["length"] * (1 + budget / 100)
    best, lo, hi = base, math.log2(REFERENCE_WEIGHT), 10.0
    top = sweep(name, seed, 2.0**hi, quick)
    searches = 2
    if top["length"] <= limit:
        best, lo = top, hi
    for _ in range(steps if lo < hi else 0):
        mid = (lo + hi) / 2
        p = sweep(name, seed, 2.0**mid, quick)
        searches += 1
        if p["length"] <= limit:
            best, lo = p, mid
        else:
            hi = mid
    return {
        "map": name,
        "budget": float(budget),
        "weight": best["weight"],
        "longer_pct": 100.0 * (best["length"] / base["length"] - 1),
        "risk_removed_pct": 100.0 * (1 - best["risk"] / base["risk"]) if base["risk"] > 0 else 0.0,
        "searches": searches,
    }


def _task(kind: str, *args: Any) -> dict[str, Any]:
    """One job of the report for :func:`~uavplan.experiments.table.run_all`: a sweep point or a budget's bisection."""
    return sweep(*args) if kind == "sweep" else within_budget(*args)


def _pareto(points: Sequence[Mapping[str, Any]]) -> list[bool]:
    """Whether each point is not dominated (no other has length and risk both <=, one <)."""
    def dominated(p: Mapping[str, Any]) -> bool:
        return any(
            q["length"] <= p["length"] and q["risk"] <= p["risk"] and (q["length"] < p["length"] or q["risk"] < p["risk"])
            for q in points
        )

    return [not dominated(p) for p in points]


_LABELS = {"blocks": "Block map", "depot": "nav2 depot"}


def _maps() -> tuple[str, ...]:
    """The report's maps: the depot only where the ``ros`` extra (PyYAML, Pillow) reads it."""
    import importlib.util

    readable = all(importlib.util.find_spec(m) is not None for m in ("yaml", "PIL"))
    return ("blocks", "depot") if readable else ("blocks",)


def _report(settings: Settings, cache: dict) -> Output:
    weights = WEIGHTS_QUICK if settings.quick else WEIGHTS
    names = _maps()
    tasks = [("sweep", name, settings.seed, w, settings.quick) for name in names for w in weights]
    tasks += [("budget", name, settings.seed, b, settings.quick, 6 if settings.quick else 12) for b in BUDGETS for name in names]
    results = run_all(_task, tasks, settings, "risk sweep", unit="jobs")
    per_map = {name: [r for r in results if "path" in r and r["map"] == name and r["found"]] for name in names}
    budgets = [r for r in results if "budget" in r]
    rows = []
    for name in names:
        points = per_map[name]
        base = points[0]
        size = Size(*risk_map(name, settings.seed, quick=settings.quick)[0].shape)
        for p, front in zip(points, _pareto(points)):
            rows.append((
                _LABELS[name], size, p["weight"], p["length"], 100 * (p["length"] / base["length"] - 1),
                p["risk"], 100 * (1 - p["risk"] / base["risk"]), front, p["expanded"], p["seconds"],
            ))
    table = Table(
        "Ground risk against path length as the risk weight grows",
        ("Map", "Size", "Risk weight", "Length", "Longer (%)", "Risk", "Risk removed (%)", "Pareto", "Expanded", "Time (s)"),
        tuple(rows),
        notes=(
            "Cells cost 1 + w p per unit length (CostGrid, model 'mean'), p a seeded synthetic population in [0, 1]; "
            "each row is uavplan.shortest_path's optimal path for one w. Length in cells; risk = sum of step length "
            f"times the mean density of its two cells; percentages against w = {REFERENCE_WEIGHT:g} (the shortest "
            "path, ties broken towards less risk).",
        ),
    )
    summary = Table(
        "Risk removed within a length budget",
        ("Map", "Budget (%)", "Risk weight", "Longer (%)", "Risk removed (%)", "Searches"),
        tuple((_LABELS[t["map"]], t["budget"], t["weight"], t["longer_pct"], t["risk_removed_pct"], t["searches"]) for t in budgets),
        notes=("The largest risk weight whose optimal path fits the budget, by bisection on log w: the least risk of the "
               "front's supported points within it.",),
    )
    claims: list[Claim] = []
    for b in BUDGETS:
        found = {t["map"]: t for t in budgets if t["budget"] == b}
        detail = "; ".join(
            f"{_LABELS[n]}: {found[n]['risk_removed_pct']:.1f} % less risk for {found[n]['longer_pct']:.1f} % longer" for n in names
        )
        claims.append(
            decide(
                f"risk.within_{int(b)}pct",
                "risk",
                f"A path at most {b:g} % longer than the shortest removes at least half of its ground risk",
                _PUBLISHED,
                {_LABELS[n]: found[n]["risk_removed_pct"] >= 50.0 for n in names},
                figures={n: {k: found[n][k] for k in ("weight", "longer_pct", "risk_removed_pct")} for n in names},
                detail=detail,
            )
        )

    def figures(directory: Path) -> list[Path]:
        import matplotlib.pyplot as plt

        from ..plot.risk import risk_tradeoff_figure

        figure = risk_tradeoff_figure(
            {_LABELS[n]: per_map[n] for n in names},
            {_LABELS[n]: risk_map(n, settings.seed, quick=settings.quick) for n in names},
            budgets={_LABELS[n]: [t for t in budgets if t["map"] == n] for n in names},
        )
        path = directory / "risk_tradeoff.png"
        figure.savefig(path, dpi=110)
        plt.close(figure)
        return [path]

    return Output((("risk", table), ("risk_summary", summary)), tuple(claims), figures)


#: The risk report of ``uavplan reproduce`` (``--tables risk``).
REPORTS = (Report("risk", "Ground risk against path length on a cost grid (population raster)", 0, _report),)
