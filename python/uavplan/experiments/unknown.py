"""Beyond the paper: the flight into the unknown (issue 22).

The UAV starts with the free-space assumption: every cell it has not seen is free. A sensor of
range ``R`` cells (a disc in 2D, a ball in 3D, centres within ``R``) reveals the true cells
around it; it moves one cell per step along its current plan and, after every reveal that
changed its map, replans from where it is. Three planners fly the same flight side by side:
:class:`uavplan.Replanner` (D* Lite, repairing its search), and A* and JPS replanning from
scratch (:func:`uavplan.astar`, :func:`uavplan.shortest_path` with ``algorithm="jps"``) on the
map as known. All three plan optimally on what they know, but which of several equally short
paths each takes (its ties) decides what it sees next, so their flights may differ in length.
The report compares their planning work per replan (expansions and time)
and over the whole flight, and the flown length against the optimum with full knowledge.

Maps: MovingAI 2D maps of the test sample (the longest scenario of each), nav2's depot map, and
the paper's 3D terrain (map 1 at 200 cells a side, 64 with ``--quick``; its 500-sided original
makes repeated A* take minutes per flight). Times are each planner's own (measured in Rust);
for A* and JPS the :class:`~uavplan.OccupancyGrid` of the known map is rebuilt before each
replan and that rebuild is not counted (in their favour).
"""
from __future__ import annotations

import math
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Optional

import numpy as np

from .._core import OccupancyGrid
from ..replan import Replanner
from ..search import astar, shortest_path
from .table import Output, Report, Settings, Table, run_all

__all__ = ["PLANNERS", "RANGES", "REPORTS", "fly", "reveal", "reveal_offsets"]

#: The planners of the flight: D* Lite, and A* and JPS from scratch.
PLANNERS = ("dstar_lite", "astar", "jps")
#: The sensor ranges in cells.
RANGES = (10, 20)
_MOVINGAI = ("room-64-64-8", "Berlin_1_256", "den312d", "Milan_1_1024")
_MOVINGAI_QUICK = ("room-64-64-8",)


def reveal_offsets(radius: float, ndim: int) -> np.ndarray:
    """The cell offsets a sensor of range ``radius`` sees: every offset whose Euclidean norm is
    at most ``radius`` (a disc in 2D, a ball in 3D).

    Parameters
    ----------
    radius : float
        The range in cells, >= 1.
    ndim : {2, 3}
        The grid's dimension.

    Returns
    -------
    numpy.ndarray of int64, shape (k, ndim)

    Examples
    --------
    >>> from uavplan.experiments.unknown import reveal_offsets
    >>> len(reveal_offsets(1, 2)), len(reveal_offsets(1.5, 2)), len(reveal_offsets(1, 3))
    (5, 9, 7)
    """
    r = int(math.floor(radius))
    axes = np.meshgrid(*[np.arange(-r, r + 1)] * ndim, indexing="ij")
    offsets = np.stack([a.ravel() for a in axes], axis=1)
    return offsets[(offsets**2).sum(axis=1) <= radius * radius].astype(np.int64)


def reveal(known: np.ndarray, truth: np.ndarray, position: Sequence[int], offsets: np.ndarray) -> np.ndarray:
    """Copies the true cells the sensor sees from ``position`` into ``known`` and returns those
    that changed.

    Parameters
    ----------
    known, truth : numpy.ndarray of bool
        The map as known (updated in place) and the true map.
    position : sequence of int
        The sensor's cell.
    offsets : numpy.ndarray of int64
        :func:`reveal_offsets` of the sensor.

    Returns
    -------
    numpy.ndarray of int64, shape (k, d)
        The cells whose known value changed.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.experiments.unknown import reveal, reveal_offsets
    >>> truth = np.zeros((5, 5), dtype=bool); truth[2, 3] = truth[4, 4] = True
    >>> known = np.zeros_like(truth)
    >>> reveal(known, truth, (2, 2), reveal_offsets(1.5, 2)).tolist(), int(known.sum())
    ([[2, 3]], 1)
    """
    cells = np.asarray(position) + offsets
    cells = cells[((cells >= 0) & (cells < truth.shape)).all(axis=1)]
    index = tuple(cells.T)
    changed = cells[known[index] != truth[index]]
    known[index] = truth[index]
    return changed


def fly(
    truth: np.ndarray,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    sensor_range: float = 10.0,
    planner: str = "dstar_lite",
    prior: Optional[np.ndarray] = None,
    max_steps: Optional[int] = None,
) -> dict[str, Any]:
    """One flight into the unknown: reveal, replan if the map changed, move one cell; repeat.

    Parameters
    ----------
    truth : numpy.ndarray of bool
        The true map, ``[x, y]`` or ``[x, y, z]``, True blocked.
    start, goal : sequence of int
        Free cells of ``truth``.
    sensor_range : float, default 10.0
        The sensor's range in cells (:func:`reveal_offsets`), >= 1.5 so that the next cell and
        the cells a diagonal move passes are always seen.
    planner : {"dstar_lite", "astar", "jps"}, default "dstar_lite"
        How the UAV replans (:data:`PLANNERS`).
    prior : numpy.ndarray of bool, optional
        The map known at the start (default: all free).
    max_steps : int, optional
        Stop after that many moves (default: 4 times the cells of the grid).

    Returns
    -------
    dict
        ``reached`` (bool), ``status`` ("found" or the last plan's), ``steps`` (moves),
        ``flown`` (length in cells), ``optimum`` (the shortest path's cost with full
        knowledge), ``replans``, ``expanded`` and ``seconds`` (lists, one per plan, the first
        the initial plan), ``track`` (the cells flown, (steps + 1, d)) and ``known`` (the map
        as revealed at the end).

    Raises
    ------
    ValueError
        If ``planner`` is not one of :data:`PLANNERS` or ``sensor_range`` is below 1.5.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.experiments.unknown import fly
    >>> truth = np.zeros((30, 30), dtype=bool)
    >>> truth[15, :25] = True                     # a wall the UAV cannot see from the start
    >>> flights = [fly(truth, (2, 2), (27, 2), sensor_range=5, planner=p) for p in ("dstar_lite", "astar", "jps")]
    >>> [f["reached"] for f in flights], round(flights[0]["optimum"], 3)
    ([True, True, True], 57.527)
    >>> all(f["flown"] >= f["optimum"] and f["replans"] > 1 for f in flights)   # ties differ: so do flights
    True
    >>> sum(flights[0]["expanded"][1:]) < sum(flights[1]["expanded"][1:])
    True
    """
    if planner not in PLANNERS:
        raise ValueError(f"planner: expected one of {', '.join(PLANNERS)}, got {planner!r}")
    if sensor_range < 1.5:
        raise ValueError(f"sensor_range: must be >= 1.5 cells (the next cell must be seen), got {sensor_range}")
    truth = np.asarray(truth, dtype=bool)
    known = np.zeros_like(truth) if prior is None else np.array(prior, dtype=bool)
    offsets = reveal_offsets(sensor_range, truth.ndim)
    position, goal = tuple(int(v) for v in start), tuple(int(v) for v in goal)
    limit = 4 * truth.size if max_steps is None else int(max_steps)
    optimum = shortest_path(truth, position, goal).cost
    replanner = Replanner(known, position, goal) if planner == "dstar_lite" else None
    expanded: list[int] = []
    seconds: list[float] = []
    track = [position]
    path: Optional[np.ndarray] = None
    status = "found"
    flown = 0.0
    while position != goal and len(track) <= limit:
        changed = reveal(known, truth, position, offsets)
        if len(changed) or path is None:
            if replanner is not None:
                replanner.update(changed, truth[tuple(changed.T)])
                result = replanner.plan()
                elapsed = replanner.stats.last_elapsed_s
            else:
                grid = OccupancyGrid(known)
                result = astar(grid, position, goal) if planner == "astar" else shortest_path(grid, position, goal, algorithm="jps")
                elapsed = result.elapsed_s
            expanded.append(int(result.expanded))
            seconds.append(float(elapsed))
            status = result.status
            if not result.found:
                break
            path = np.asarray(result.path)
        assert path is not None
        step = tuple(int(v) for v in path[1])
        path = path[1:]
        flown += math.dist(position, step)
        position = step
        track.append(position)
        if replanner is not None:
            replanner.move_to(position)
    return {
        "reached": position == goal,
        "status": status,
        "steps": len(track) - 1,
        "flown": flown,
        "optimum": float(optimum),
        "replans": len(expanded),
        "expanded": expanded,
        "seconds": seconds,
        "track": np.array(track),
        "known": known,
    }


def _maps(settings: Settings) -> list[tuple[str, np.ndarray, tuple, tuple]]:
    """The report's flights: (label, true map, start, goal)."""
    from ..maps import load_movingai, load_movingai_scenarios, movingai_dir, paper_3d, paper_3d_queries

    out = []
    directory = settings.movingai or movingai_dir()
    if directory is not None:
        for name in _MOVINGAI_QUICK if settings.quick else _MOVINGAI:
            path = Path(directory) / "2d" / f"{name}.map"
            scenarios = sorted(path.parent.glob(f"{name}*.scen"))
            if path.exists() and scenarios:
                scenario = max(load_movingai_scenarios(scenarios[0]), key=lambda s: s.optimal)
                out.append((name, load_movingai(path), scenario.start, scenario.goal))
    try:
        from .. import data
        from ..maps.ros import load_ros_map
        from .risk import DEPOT_QUERY

        out.append(("nav2 depot", np.asarray(load_ros_map(data.path("depot.yaml")).grid), *DEPOT_QUERY))
    except ImportError:
        pass
    size = 64 if settings.quick else 200
    q = paper_3d_queries(size)
    out.append((f"paper terrain 1 ({size}^3)", paper_3d(1, size=size).to_numpy(), q.start, q.goal))
    return out


def _task(label: str, truth: np.ndarray, start: tuple, goal: tuple, sensor_range: float, planner: str) -> dict[str, Any]:
    """One flight for :func:`~uavplan.experiments.table.run_all`, without its arrays."""
    clock = time.perf_counter()
    f = fly(truth, start, goal, sensor_range=sensor_range, planner=planner)
    f.pop("known")
    f.pop("track")
    return {"map": label, "shape": truth.shape, "range": sensor_range, "planner": planner, "wall_s": time.perf_counter() - clock, **f}


def _report(settings: Settings, cache: dict) -> Output:
    maps = _maps(settings)
    ranges = RANGES[:1] if settings.quick else RANGES
    tasks = [(label, truth, s, g, r, p) for label, truth, s, g in maps for r in ranges for p in PLANNERS]
    flights = run_all(_task, tasks, settings, "flights into the unknown", unit="flights")
    rows = []
    for f in flights:
        replans = f["seconds"][1:] or f["seconds"]
        expanded = f["expanded"][1:] or f["expanded"]
        rows.append((
            f["map"], "x".join(str(n) for n in f["shape"]), f["range"], f["planner"], f["reached"], f["steps"], f["flown"], f["optimum"],
            100 * (f["flown"] / f["optimum"] - 1) if f["reached"] else math.nan, f["replans"],
            float(np.mean(expanded)), 1e3 * float(np.mean(replans)), 1e3 * float(np.percentile(replans, 99)),
            float(np.sum(f["seconds"])),
        ))
    table = Table(
        "The flight into the unknown: D* Lite against replanning from scratch",
        ("Map", "Size", "Range", "Planner", "Reached", "Steps", "Flown", "Optimum", "Longer (%)", "Plans",
         "Expanded / replan", "Mean replan (ms)", "p99 replan (ms)", "Planning total (s)"),
        tuple(rows),
        notes=(
            "Free-space assumption; a sensor of the given range (cells, disc / ball) reveals the true cells; one move "
            "per step; a replan after every reveal that changed the map. Per-replan figures leave out the first plan "
            "(on the empty map). Times are the planners' own, in Rust; A* and JPS rebuild the known OccupancyGrid "
            "before each replan, not counted. Optimum: the shortest path with full knowledge.",
        ),
    )

    def figures(directory: Path) -> list[Path]:
        import matplotlib.pyplot as plt

        from ..plot.unknown import flight_figure

        label, truth, start, goal = maps[0]
        flight = fly(truth, start, goal, sensor_range=ranges[0])
        figure = flight_figure(truth, flight, title=f"{label}, range {ranges[0]}")
        path = directory / "unknown_flight.png"
        figure.savefig(path, dpi=110)
        plt.close(figure)
        return [path]

    return Output((("unknown", table),), (), figures)


#: The report of ``uavplan reproduce`` (``--tables unknown``).
REPORTS = (Report("unknown", "The flight into the unknown: incremental replanning (D* Lite) against A* and JPS", 0, _report),)
