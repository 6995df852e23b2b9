"""Type stubs of the Rust core (uavplan._core). Hand-written; keep in sync with src/py/."""
from collections.abc import Sequence
from typing import Any, Optional, final

import numpy as np
import numpy.typing as npt
from typing_extensions import TypeAlias

__all__ = [
    "CostGrid",
    "JumpTable",
    "OccupancyGrid",
    "aco",
    "anya",
    "apf_field",
    "bezier",
    "bspline",
    "check_limits",
    "clearance",
    "cost_to_go",
    "fillet",
    "fusion_run",
    "line_of_sight",
    "nearest_free",
    "paper_terrain",
    "paper_terrain_points",
    "paper_terrain_surface",
    "path_length",
    "polyline_optimise",
    "prune_floyd",
    "rrt",
    "search",
    "search_many",
    "segment_clearances",
    "shortest_path",
    "shortest_path_many",
    "squared_distance_to_obstacles",
    "theta_star",
    "time_parametrize",
    "turning_angle",
    "validate_fusion_config",
    "widest_bottleneck",
]

_ArrayLike: TypeAlias = Any

@final
class OccupancyGrid:
    """A 2D or 3D occupancy grid, taken once from a NumPy array into core storage.

    Indexed [x, y] / [x, y, z]; nonzero = blocked, or >= threshold; ``unknown``
    ("blocked"/"free") decides negatives and NaN (NaN refused without it). The full docstring,
    with its sections, is the compiled class's (src/py/grid.rs).
    """

    def __new__(
        cls, array: _ArrayLike, *, threshold: Optional[float] = None, unknown: Optional[str] = None
    ) -> OccupancyGrid: ...
    @property
    def shape(self) -> tuple[int, ...]: ...
    @property
    def ndim(self) -> int: ...
    @property
    def blocked_count(self) -> int: ...
    def to_numpy(self) -> npt.NDArray[np.bool_]: ...
    def __array__(self, dtype: Any = None, copy: Optional[bool] = None) -> np.ndarray: ...
    def inflate(self, radius: float) -> OccupancyGrid: ...
    def with_heights(self, min_agl: Optional[float] = None, ceiling: Optional[float] = None) -> OccupancyGrid: ...
    def precompute_jumps(self, *, corner_cutting: bool = False) -> JumpTable: ...

@final
class JumpTable:
    """The JPS+ jump table ``OccupancyGrid.precompute_jumps`` built for one corner rule: the rule,
    the build time in seconds and the bytes held. The full docstring is the compiled class's
    (src/py/grid.rs)."""

    @property
    def corner_cutting(self) -> bool: ...
    @property
    def build_s(self) -> float: ...
    @property
    def bytes(self) -> int: ...

@final
class CostGrid:
    """A 2D or 3D grid of non-negative cell costs (inf = blocked), taken once from a NumPy array,
    with its cost model ("mean" or "enter"). The full docstring is the compiled class's
    (src/py/cost_grid.rs)."""

    def __new__(cls, costs: _ArrayLike, *, model: str = "mean", unknown: Any = None) -> CostGrid: ...
    @property
    def shape(self) -> tuple[int, ...]: ...
    @property
    def ndim(self) -> int: ...
    @property
    def model(self) -> str: ...
    @property
    def min_cost(self) -> float: ...
    @property
    def blocked_count(self) -> int: ...
    @property
    def occupancy(self) -> OccupancyGrid: ...
    def to_numpy(self) -> npt.NDArray[np.float64]: ...
    def __array__(self, dtype: Any = None, copy: Optional[bool] = None) -> np.ndarray: ...

# A cell, or several (a goal of several goals, the sources of a field).
_Cells: TypeAlias = Any

def cost_to_go(
    grid: _ArrayLike,
    sources: _Cells,
    *,
    connectivity: Optional[int] = None,
    corner_cutting: bool = False,
    radius: float = 0.0,
    max_cost: Optional[float] = None,
) -> npt.NDArray[np.float64]: ...

# (status, path, cost, expanded, generated, elapsed_s, length, turning_angle_deg, fallback_used, memory_bytes)
_RawResult: TypeAlias = tuple[str, npt.NDArray[np.int64], float, int, int, float, float, float, bool, int]

# weight, w_max, w_min: None means 1.0, 2.0, 1.0.

def search(
    grid: _ArrayLike,
    start: Sequence[int],
    goal: _Cells,
    *,
    heuristic: str = "octile",
    weighting: str = "constant",
    weight: Optional[float] = None,
    obstacle_factor: bool = True,
    dynamic_weight: bool = True,
    w_max: Optional[float] = None,
    w_min: Optional[float] = None,
    max_iterations: Optional[int] = None,
    corner_cutting: bool = False,
    max_expansions: Optional[int] = None,
    neighborhood: str = "full",
    radius: float = 0.0,
    connectivity: Optional[int] = None,
) -> _RawResult: ...
def search_many(
    grid: _ArrayLike,
    starts: Sequence[Sequence[int]],
    goals: Sequence[Sequence[int]],
    *,
    heuristic: str = "octile",
    weighting: str = "constant",
    weight: Optional[float] = None,
    obstacle_factor: bool = True,
    dynamic_weight: bool = True,
    w_max: Optional[float] = None,
    w_min: Optional[float] = None,
    max_iterations: Optional[int] = None,
    corner_cutting: bool = False,
    max_expansions: Optional[int] = None,
    neighborhood: str = "full",
    radius: float = 0.0,
    connectivity: Optional[int] = None,
) -> list[_RawResult]: ...
def shortest_path(
    grid: _ArrayLike,
    start: Sequence[int],
    goal: _Cells,
    *,
    corner_cutting: bool = False,
    algorithm: str = "auto",
    max_expansions: Optional[int] = None,
    radius: float = 0.0,
    connectivity: Optional[int] = None,
) -> tuple[_RawResult, str, Optional[npt.NDArray[np.int64]]]: ...
def shortest_path_many(
    grid: _ArrayLike,
    starts: Sequence[Sequence[int]],
    goals: Sequence[Sequence[int]],
    *,
    corner_cutting: bool = False,
    algorithm: str = "auto",
    max_expansions: Optional[int] = None,
    radius: float = 0.0,
    connectivity: Optional[int] = None,
) -> list[tuple[_RawResult, str, Optional[npt.NDArray[np.int64]]]]: ...
def line_of_sight(grid: _ArrayLike, a: Sequence[float], b: Sequence[float], corner_cutting: bool = False) -> bool: ...
def clearance(grid: _ArrayLike, path: npt.NDArray[np.float64], cap: Optional[float] = None) -> float: ...
def nearest_free(grid: _ArrayLike, cell: Sequence[int], radius: float = 0.0) -> Optional[list[int]]: ...
def widest_bottleneck(
    grid: _ArrayLike, start: Sequence[int], goal: Sequence[int], cap: float
) -> Optional[tuple[float, list[int]]]: ...
def path_length(path: npt.NDArray[np.float64]) -> float: ...
def turning_angle(path: npt.NDArray[np.float64]) -> float: ...
def squared_distance_to_obstacles(grid: _ArrayLike) -> npt.NDArray[np.float32]: ...
def prune_floyd(
    grid: _ArrayLike, path: npt.NDArray[np.float64], corner_cutting: bool = False, radius: float = 0.0
) -> npt.NDArray[np.float64]: ...

# (points, control_points, collision_free, repairs, fallback, length, max_curvature,
#  max_chord_deviation)
def bspline(
    grid: _ArrayLike,
    waypoints: npt.NDArray[np.float64],
    samples_per_segment: int = 20,
    corner_cutting: bool = False,
    radius: float = 0.0,
    max_repairs: int = 50,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], bool, int, bool, float, float, float]: ...

# (points, collision_free, fallback, length, max_curvature, reason or None)
def fillet(
    grid: _ArrayLike,
    waypoints: npt.NDArray[np.float64],
    max_curvature: float,
    corner_cutting: bool = False,
    radius: float = 0.0,
) -> tuple[npt.NDArray[np.float64], bool, bool, float, float, Optional[str]]: ...

# Method 2 (uavplan.methods.fusion wraps these; ``config`` is a uavplan.methods.fusion.FusionConfig).
def validate_fusion_config(config: Any) -> None: ...
def polyline_optimise(
    grid: _ArrayLike,
    path: npt.NDArray[np.float64],
    safety_distance: float = 4.0,
    sample_interval: float = 0.25,
    clearance: float = 1.0,
    radius: float = 0.0,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def segment_clearances(
    grid: _ArrayLike, path: npt.NDArray[np.float64], cap: float = ...
) -> npt.NDArray[np.float64]: ...

# (potential, force, attraction, repulsion)
def apf_field(
    grid: _ArrayLike, q: Sequence[float], target: Sequence[float], obstacles: npt.NDArray[np.float64], config: Any
) -> tuple[float, npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...

# (plan, outcomes): plan = (status, grid path, expanded, generated, elapsed_s, stages or None);
# each outcome = (status "found" | "budget_exhausted" | "no_path", trajectory, times, iterations,
# path_length, min_clearance_cells, min_clearance_obstacles, apf_activations, apf_iterations,
# local_minima, oscillations, escapes, escape_failures, collisions, obstacle_positions, elapsed_s,
# remaining_distance, max_iterations)
def fusion_run(
    grid: _ArrayLike, start: Sequence[int], goal: Sequence[int], scenarios: Sequence[Sequence[Any]], config: Any
) -> tuple[tuple[Any, ...], list[tuple[Any, ...]]]: ...

# Method 3 (uavplan.maps.terrain and uavplan.methods.terrain_3d wrap these).
def paper_terrain(k: int, size: int = 500, no_fly: bool = True, seed: int = 0) -> OccupancyGrid: ...
def paper_terrain_surface(
    k: int, size: int = 500, seed: int = 0
) -> tuple[npt.NDArray[np.float64], list[tuple[float, float, float, float]]]: ...
def paper_terrain_points(size: int = 500) -> tuple[list[list[int]], list[list[int]]]: ...
# (status, path, cost, samples, tree_size, examined, accepted, elapsed_s, seed, memory_bytes,
#  stopped_by "goal" | "budget" | "time_limit")
def rrt(
    grid: _ArrayLike,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    variant: str = "rrt",
    step: float = 20.0,
    goal_bias: float = 0.05,
    max_samples: int = 200000,
    time_limit_s: Optional[float] = None,
    seed: int = 0,
    corner_cutting: bool = False,
    rewire_factor: float = 1.1,
    radius: float = 0.0,
) -> tuple[str, npt.NDArray[np.float64], float, int, int, int, int, float, int, int, str]: ...
# (status, path, cost, (iterations, best_iteration, walks, arrivals, steps),
#  (examined, feasible, accepted), elapsed_s, seed, memory_bytes, stopped_by "budget" | "time_limit")
def aco(
    grid: _ArrayLike,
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
    max_steps: Optional[int] = None,
    time_limit_s: Optional[float] = None,
    seed: int = 0,
    corner_cutting: bool = False,
    radius: float = 0.0,
) -> tuple[
    str, npt.NDArray[np.int64], float, tuple[int, int, int, int, int], tuple[int, int, int], float, int, int, str
]: ...
# (status, points, joints, controls, durations, rounds, inserted, collision_free, length,
#  max_chord_deviation, max_curvature)
def bezier(
    grid: _ArrayLike,
    waypoints: npt.NDArray[np.float64],
    *,
    degree: int = 3,
    spacing: float = 0.5,
    corner_cutting: bool = False,
    max_rounds: int = 30,
    radius: float = 0.0,
) -> tuple[str, np.ndarray, np.ndarray, np.ndarray, np.ndarray, int, int, bool, float, float, float]: ...

# Flight (uavplan.flight wraps these). vehicle = (max_speed, max_accel, max_climb_rate,
# max_descent_rate, max_lateral_accel | None, min_turn_radius | None, min_speed); violations are
# (index, limit name, value, bound).
_Limits: TypeAlias = tuple[float, float, float, float, Optional[float], Optional[float], float]
_Violations: TypeAlias = list[tuple[int, str, float, float]]

def time_parametrize(
    path: npt.NDArray[np.float64], vehicle: _Limits, start_speed: float, end_speed: float, max_step: Optional[float]
) -> tuple[
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    float,
    _Violations,
]: ...
def check_limits(
    path: npt.NDArray[np.float64], vehicle: _Limits, t: Optional[npt.NDArray[np.float64]] = None
) -> _Violations: ...

# Any-angle search (uavplan.theta_star wraps this).
def theta_star(
    grid: _ArrayLike,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    lazy: bool = False,
    corner_cutting: bool = False,
    max_expansions: Optional[int] = None,
    radius: float = 0.0,
) -> _RawResult: ...

# (status, path (N, 2) float64 vertices, length, expanded, generated, elapsed_s, turning_angle_deg)
def anya(
    grid: _ArrayLike,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    corner_cutting: bool = False,
    max_expansions: Optional[int] = None,
) -> tuple[str, npt.NDArray[np.float64], float, int, int, float, float]: ...
