"""uavplan: UAV path planning on NumPy occupancy and cost grids, with a Rust core.

Grids are indexed ``[x, y]`` / ``[x, y, z]``, nonzero = blocked; paths are ``(N, d)`` arrays in
cell units. The tree follows the paper: :mod:`uavplan.methods` holds its three methods,
:mod:`uavplan.maps` the maps (benchmark readers, the 2D block maps, the 3D terrain),
:mod:`uavplan.experiments` its tables, and :mod:`uavplan.plot` the figures (imported only when
asked for: matplotlib is an extra), and :mod:`uavplan.data` the sample maps the examples read.

``uavplan.fusion`` and ``uavplan.terrain`` are deprecated: import :mod:`uavplan.methods.fusion`
and :mod:`uavplan.maps.terrain` (docs/changelog.md says why).
"""
from . import baselines, costs, data, experiments, maps, methods, metrics, postprocess, search
from ._core import CostGrid, JumpTable, OccupancyGrid
from .result import PlanResult, Status
from .search import (
    ALGORITHMS,
    HEURISTICS,
    astar,
    astar_many,
    clearance,
    cost_to_go,
    line_of_sight,
    nearest_free,
    shortest_path,
    shortest_path_many,
    theta_star,
)

__all__ = [
    "ALGORITHMS",
    "CostGrid",
    "HEURISTICS",
    "JumpTable",
    "OccupancyGrid",
    "PlanResult",
    "Status",
    "astar",
    "astar_many",
    "baselines",
    "clearance",
    "cost_to_go",
    "costs",
    "data",
    "experiments",
    "line_of_sight",
    "maps",
    "methods",
    "metrics",
    "nearest_free",
    "postprocess",
    "search",
    "shortest_path",
    "shortest_path_many",
    "theta_star",
]
__version__ = "0.1.0"




def __getattr__(name: str) -> object:
    """``uavplan.fusion`` / ``uavplan.terrain``: the deprecated short names, with a warning."""
    from ._deprecated import MODULES, module

    if name in MODULES:
        return module(name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
