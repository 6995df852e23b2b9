"""uavplan: UAV path planning on NumPy occupancy and cost grids, with a Rust core.

Grids are indexed ``[x, y]`` / ``[x, y, z]``, nonzero = blocked; paths are ``(N, d)`` arrays in
cell units. The tree follows the paper: :mod:`uavplan.methods` holds its three methods,
:mod:`uavplan.maps` the maps (benchmark readers, the 2D block maps, the 3D terrain),
:mod:`uavplan.experiments` its tables, and :mod:`uavplan.plot` the figures (imported only when
asked for: matplotlib is an extra).

``uavplan.fusion`` and ``uavplan.terrain`` are the same modules as
:mod:`uavplan.methods.fusion` and :mod:`uavplan.maps.terrain`, under their short names.
"""
import sys as _sys

from . import baselines, costs, experiments, maps, methods, metrics, postprocess, search
from ._core import CostGrid, OccupancyGrid
from .maps import terrain
from .methods import fusion
from .replan import Replanner
from .result import PlanResult, Status
from .search import (
    ALGORITHMS,
    HEURISTICS,
    astar,
    astar_many,
    clearance,
    cost_to_go,
    line_of_sight,
    shortest_path,
    shortest_path_many,
    theta_star,
)

_sys.modules[__name__ + ".fusion"] = fusion
_sys.modules[__name__ + ".terrain"] = terrain

__all__ = [
    "ALGORITHMS",
    "CostGrid",
    "HEURISTICS",
    "OccupancyGrid",
    "PlanResult",
    "Replanner",
    "Status",
    "astar",
    "astar_many",
    "baselines",
    "clearance",
    "cost_to_go",
    "costs",
    "experiments",
    "fusion",
    "line_of_sight",
    "maps",
    "methods",
    "metrics",
    "postprocess",
    "search",
    "shortest_path",
    "shortest_path_many",
    "terrain",
    "theta_star",
]
__version__ = "0.1.0"
