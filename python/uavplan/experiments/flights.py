"""Beyond the paper: its missions flown as minimum-snap trajectories (issue 23, item 6).

The paper's 3D missions (Tables 10-11: A* legs, Floyd-pruned, one Bezier curve through every
mission waypoint) on its three terrains, and a 2D route on nav2's depot map (the ROS map of
notebook 04: A*, Floyd pruning, the B-spline), each flown four ways by the multirotor of issue 23
(8 m/s, 2.5 m/s^2 tangential, 3 m/s^2 lateral, climb 2 m/s, descent 1.5 m/s): the speed profile
of :func:`uavplan.flight.time_parametrize` on the pruned polyline (a stop at every sharp corner)
and on the smoothed curve's samples, and :func:`uavplan.flight.min_snap` through the pruned
waypoints and through the curve's samples, both kept in the grid's corridor (radius 0) and
certified. The table gives each flight's duration, length, pieces and whether it is certified
(min_snap) or feasible.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from .. import data
from ..flight import Vehicle, min_snap, time_parametrize
from ..maps.ros import load_ros_map
from ..maps.terrain import PAPER_SIZE, paper_3d, paper_3d_queries
from ..methods.terrain_3d import mission_3d
from ..postprocess import bspline, prune_floyd
from ..search import astar
from .table import Output, Report, Settings, Table

__all__ = ["QUAD", "REPORTS", "fly", "flights"]

#: The multirotor of issue 23.
QUAD = Vehicle(max_speed=8.0, max_accel=2.5, max_climb_rate=2.0, max_descent_rate=1.5, max_lateral_accel=3.0)
#: nav2's depot map and the route flown on it (free cells 12 cells in from two corners).
DEPOT_QUERY = ((12, 12), (590, 294))


def fly(grid: Any, polyline: np.ndarray, curve: np.ndarray, cell_size: float) -> list[tuple]:
    """The four flights of one route: (flown as, duration s, length m, pieces or samples,
    certified or feasible) for the polyline and the curve by the speed profile and by min_snap.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.experiments.flights import fly
    >>> rows = fly(np.zeros((8, 8), bool), np.array([[0.0, 0.0], [7.0, 7.0]]), np.array([[0.0, 0.0], [7.0, 7.0]]), 1.0)
    >>> [r[0] for r in rows][:2], all(r[4] for r in rows)
    (['time_parametrize, pruned polyline', 'time_parametrize, smoothed curve'], True)
    """
    rows = []
    for label, path in (("pruned polyline", polyline), ("smoothed curve", curve)):
        tr = time_parametrize(path, QUAD, cell_size=cell_size)
        rows.append((f"time_parametrize, {label}", tr.duration, tr.length, len(tr.t), tr.feasible))
    for label, path in (("pruned waypoints", polyline), ("smoothed curve", curve)):
        ms = min_snap(path, QUAD, grid=grid, cell_size=cell_size)
        rows.append((f"min_snap in corridor, {label}", ms.duration, ms.length, len(ms.durations), ms.certified))
    return rows


def flights(*, size: int = PAPER_SIZE) -> Table:
    """The table of the report: the paper's missions on ``size``-sided terrains and the depot
    route, each flown four ways (:func:`fly`).

    Examples
    --------
    >>> from uavplan.experiments.flights import flights
    >>> t = flights(size=32)
    >>> len(t.rows), t.columns[2]
    (16, 'Duration (s)')
    """
    rows = []
    queries = paper_3d_queries(size)
    for k in (1, 2, 3):
        grid = paper_3d(k, size=size)
        res = mission_3d(grid, queries.mission, "astar")
        if not len(res.path):
            continue
        legs = [leg.waypoints for leg in res.legs]
        polyline = np.vstack([legs[0]] + [leg[1:] for leg in legs[1:]])
        rows += [(f"terrain {k} mission ({size}^3)",) + r for r in fly(grid, polyline, res.path, 1.0)]
    depot = load_ros_map(data.path("depot.yaml"))
    grid = np.asarray(depot.grid)
    found = astar(grid, *DEPOT_QUERY)
    if found.found:
        pruned = prune_floyd(grid, found.path)
        curve = bspline(grid, pruned).points
        rows += [("nav2 depot",) + r for r in fly(grid, pruned, curve, depot.frame.resolution)]
    return Table(
        "Missions flown as minimum-snap trajectories",
        ("Map", "Flown as", "Duration (s)", "Length (m)", "Pieces / samples", "Certified / feasible"),
        tuple(rows),
        notes=(
            "Vehicle: 8 m/s, 2.5 m/s^2 tangential, 3 m/s^2 lateral, climb 2 m/s, descent 1.5 m/s; terrain cells 1 m, the depot's 5 cm.",
            "time_parametrize: the fastest speed profile along the points given (a stop at every corner of 90 degrees or more).",
            "min_snap: at rest at both ends, kept in the grid's free boxes (radius 0), durations allocated and stretched until certified.",
        ),
    )


def _report(settings: Settings, cache: dict) -> Output:
    return Output(tables=(("flights", flights(size=100 if settings.quick else PAPER_SIZE)),))


REPORTS = (Report("flights", "Missions flown as minimum-snap trajectories", 3, _report),)
