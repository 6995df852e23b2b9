"""uavplan: UAV path planning on NumPy occupancy grids, with a Rust core.

Grids are indexed ``[x, y]`` / ``[x, y, z]``, nonzero = blocked; paths are ``(N, d)`` arrays in
cell units. Plotting lives in :mod:`uavplan.plot` and is imported only when asked for.
"""
from . import (
    experiments,
    fusion,
    maps,
    methods,
    metrics,
    planners3d,
    postprocess,
    terrain,
)
from ._core import OccupancyGrid
from .planning import HEURISTICS, astar, astar_many, line_of_sight
from .result import PlanResult

__all__ = [
    "HEURISTICS",
    "OccupancyGrid",
    "PlanResult",
    "astar",
    "astar_many",
    "experiments",
    "fusion",
    "line_of_sight",
    "maps",
    "methods",
    "metrics",
    "planners3d",
    "postprocess",
    "terrain",
]
__version__ = "0.1.0"
