"""The public API by example: results, statuses, options, grids, inflation, metrics, line of sight.

Expected values are worked out by hand or by an independent computation (scipy's Dijkstra in
pathcheck.py, scipy.ndimage's exact distance transform), never by uavplan itself.
"""

import dataclasses
import math

import numpy as np
import pytest
import uavplan
from pathcheck import assert_valid_grid_path, path_cost, reference_cost
from scipy import ndimage
from uavplan import _core
from uavplan.result import PlanResult

SQRT2, SQRT3 = math.sqrt(2), math.sqrt(3)


def random_grid(shape, density, seed, free=()):
    grid = np.random.default_rng(seed).random(shape) < density
    for cell in free:
        grid[cell] = False
    return grid


def u_trap():
    """A U open to the west around (7, 7); the goal (13, 7) lies east, behind the U's bottom."""
    grid = np.zeros((15, 15), dtype=bool)
    grid[9, 4:11] = True
    grid[4:10, 4] = True
    grid[4:10, 10] = True
    return grid, (7, 7), (13, 7)


def same_result(a, b):
    """Field-by-field equality of two PlanResults, apart from the timing."""
    assert a.status == b.status
    assert a.cost == b.cost
    np.testing.assert_array_equal(a.path, b.path)
    assert a.path.shape == b.path.shape and a.path.dtype == b.path.dtype
    assert (a.expanded, a.generated) == (b.expanded, b.generated)
    assert (a.length, a.turning_angle_deg, a.fallback_used) == (
        b.length,
        b.turning_angle_deg,
        b.fallback_used,
    )


# --- quick start and the result type ------------------------------------------------------------


def test_quick_start():
    grid = np.zeros((40, 30), dtype=bool)
    grid[20, 0:25] = True  # a wall with a gap at the top
    result = uavplan.astar(grid, (2, 2), (37, 3))
    assert result.found and result.status == "found"
    assert_valid_grid_path(grid, result.path, (2, 2), (37, 3))
    assert result.cost == pytest.approx(reference_cost(grid, (2, 2), (37, 3)), abs=1e-9)
    # The path must pass the gap: some cell of column 20 with y >= 25.
    assert any(x == 20 and y >= 25 for x, y in result.path)

    g = uavplan.OccupancyGrid(grid)
    safe = g.inflate(1.5)
    many = uavplan.astar_many(safe, [(2, 2), (5, 5)], [(37, 3), (30, 20)])
    assert all(r.found for r in many)
    for r, s, t in zip(many, [(2, 2), (5, 5)], [(37, 3), (30, 20)]):
        assert_valid_grid_path(safe.to_numpy(), r.path, s, t)
    assert uavplan.line_of_sight(grid, (2.0, 27.5), (37.0, 27.0))
    assert not uavplan.line_of_sight(grid, (2.0, 2.0), (37.0, 3.0))


def test_found_result_fields():
    grid = random_grid((20, 15), 0.2, seed=3, free=[(0, 0), (19, 14)])
    r = uavplan.astar(grid, (0, 0), (19, 14))
    assert isinstance(r, PlanResult)
    assert r.found is True and r.status == "found"
    assert r.path.dtype == np.int64 and r.path.ndim == 2 and r.path.shape[1] == 2
    assert_valid_grid_path(grid, r.path, (0, 0), (19, 14))
    assert r.cost == pytest.approx(reference_cost(grid, (0, 0), (19, 14)), abs=1e-9)
    assert r.cost == pytest.approx(path_cost(r.path), abs=1e-9)
    # A grid path's Euclidean polyline length is the sum of its step costs.
    assert r.length == pytest.approx(r.cost, abs=1e-9)
    assert r.length == pytest.approx(uavplan.metrics.path_length(r.path), abs=1e-12)
    assert r.turning_angle_deg == pytest.approx(uavplan.metrics.turning_angle(r.path), abs=1e-9)
    assert isinstance(r.expanded, int) and isinstance(r.generated, int)
    assert 1 <= r.expanded <= r.generated
    assert r.expanded <= 20 * 15
    assert isinstance(r.elapsed_s, float) and r.elapsed_s >= 0
    assert r.fallback_used is False


def test_result_is_frozen():
    r = uavplan.astar(np.zeros((4, 4)), (0, 0), (3, 3))
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.cost = 0.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.status = "no_path"
    with pytest.raises(ValueError):
        r.path[0, 0] = 7  # the path array is read-only too
    assert tuple(r.path[0]) == (0, 0)


def test_start_equals_goal():
    grid = random_grid((6, 6), 0.3, seed=1, free=[(2, 3)])
    r = uavplan.astar(grid, (2, 3), (2, 3))
    assert r.found
    assert r.path.tolist() == [[2, 3]] and r.path.dtype == np.int64
    assert r.cost == 0.0 and r.length == 0.0 and r.turning_angle_deg == 0.0
    assert r.expanded == 1
    r3 = uavplan.astar(np.zeros((3, 3, 3)), (1, 2, 0), (1, 2, 0))
    assert r3.found and r3.path.tolist() == [[1, 2, 0]] and r3.cost == 0.0


def test_trivial_path_metrics_are_positive_zero():
    one = uavplan.astar(np.zeros((3, 3)), (1, 1), (1, 1))
    two = uavplan.astar(np.zeros((3, 3)), (1, 1), (1, 2))
    values = [one.length, one.turning_angle_deg, two.turning_angle_deg]
    values += [
        uavplan.metrics.path_length([[1, 1]]),
        uavplan.metrics.turning_angle([[0, 0], [1, 1]]),
    ]
    assert [math.copysign(1.0, v) for v in values] == [1.0] * len(values), values


@pytest.mark.parametrize("ndim", [2, 3])
def test_no_path_when_goal_is_walled_off(ndim):
    shape = (7,) * ndim
    grid = np.zeros(shape, dtype=bool)
    goal = (5,) * ndim
    ring = tuple(slice(4, 7) for _ in range(ndim))
    grid[ring] = True
    grid[goal] = False
    start = (0,) * ndim
    for cc in (False, True):
        r = uavplan.astar(grid, start, goal, corner_cutting=cc)
        assert r.status == "no_path" and not r.found
        assert r.path.shape == (0, ndim) and r.path.dtype == np.int64
        assert r.cost == math.inf
        # Everything reachable from the start was closed before giving up.
        assert r.expanded == np.count_nonzero(~grid) - 1


def test_corner_rule_decides_a_diagonal_gap():
    grid = np.array([[0, 1], [1, 0]], dtype=bool)  # (0,1) and (1,0) blocked
    r = uavplan.astar(grid, (0, 0), (1, 1))
    assert r.status == "no_path"
    r = uavplan.astar(grid, (0, 0), (1, 1), corner_cutting=True)
    assert r.found and r.path.tolist() == [[0, 0], [1, 1]] and r.cost == SQRT2
    # One blocked cell of the bounding box is enough to forbid the diagonal.
    grid = np.array([[0, 0], [1, 0]], dtype=bool)
    r = uavplan.astar(grid, (0, 0), (1, 1))
    assert r.path.tolist() == [[0, 0], [0, 1], [1, 1]] and r.cost == 2.0


def test_budget_exhausted():
    grid = np.zeros((20, 20), dtype=bool)
    r = uavplan.astar(grid, (0, 0), (19, 19), heuristic="zero", max_expansions=5)
    assert r.status == "budget_exhausted" and not r.found
    assert r.expanded == 5
    assert r.path.shape == (0, 2) and r.cost == math.inf
    # The budget counts closed nodes: exactly the expansions a search needs are enough.
    full = uavplan.astar(grid, (0, 0), (19, 19), heuristic="zero")
    assert full.found and full.expanded > 5
    enough = uavplan.astar(grid, (0, 0), (19, 19), heuristic="zero", max_expansions=full.expanded)
    assert enough.found and enough.cost == full.cost
    short = uavplan.astar(
        grid, (0, 0), (19, 19), heuristic="zero", max_expansions=full.expanded - 1
    )
    assert short.status == "budget_exhausted" and short.expanded == full.expanded - 1
    # The goal test comes before the budget test.
    assert uavplan.astar(grid, (4, 4), (4, 4), max_expansions=1).found


def test_budget_exhausted_3d():
    r = uavplan.astar(np.zeros((8, 8, 8)), (0, 0, 0), (7, 7, 7), heuristic="zero", max_expansions=3)
    assert r.status == "budget_exhausted" and r.path.shape == (0, 3) and r.expanded == 3


def test_weighted_astar_is_bounded_and_valid():
    grid = random_grid((40, 40), 0.3, seed=10, free=[(0, 0), (39, 39)])
    optimum = reference_cost(grid, (0, 0), (39, 39))
    assert math.isfinite(optimum)
    for weight in (1.0, 1.5, 2.0, 5.0):
        r = uavplan.astar(grid, (0, 0), (39, 39), weight=weight)
        assert r.found
        assert_valid_grid_path(grid, r.path, (0, 0), (39, 39))
        assert r.cost == pytest.approx(path_cost(r.path), abs=1e-9)
        assert optimum - 1e-9 <= r.cost <= weight * optimum + 1e-9
    assert uavplan.astar(grid, (0, 0), (39, 39), weight=1.0).cost == pytest.approx(optimum)


@pytest.mark.parametrize("heuristic", uavplan.HEURISTICS)
@pytest.mark.parametrize("shape", [(25, 25), (7, 6, 5)])
def test_every_heuristic(heuristic, shape):
    ndim = len(shape)
    start, goal = (0,) * ndim, tuple(n - 1 for n in shape)
    grid = random_grid(shape, 0.25, seed=5, free=[start, goal])
    optimum = reference_cost(grid, start, goal)
    assert math.isfinite(optimum)
    r = uavplan.astar(grid, start, goal, heuristic=heuristic)
    assert r.found
    assert_valid_grid_path(grid, r.path, start, goal)
    if heuristic == "manhattan":  # not admissible with diagonal moves
        assert r.cost >= optimum - 1e-9
    else:
        assert r.cost == pytest.approx(optimum, abs=1e-9)


def test_heuristic_guides_the_search():
    grid = np.zeros((30, 30), dtype=bool)
    informed = uavplan.astar(grid, (0, 0), (29, 29))
    blind = uavplan.astar(grid, (0, 0), (29, 29), heuristic="zero")
    assert informed.cost == blind.cost == pytest.approx(29 * SQRT2)
    # Octile is exact on an empty grid: only the diagonal is closed. Dijkstra floods the square.
    assert informed.expanded == 30
    assert blind.expanded > 800


def test_long_paths_beyond_the_open_list_buckets():
    """Costs in the thousands: f spans far more than the open list's bucketed window."""
    rng = np.random.default_rng(7)
    n = 360
    grid = np.zeros((n, n), dtype=bool)
    for x in range(2, n - 2, 4):  # walls across the grid, each with two gaps at random places
        grid[x, :] = True
        grid[x, rng.choice(n, 2, replace=False)] = False
    start, goal = (0, 0), (n - 1, int(rng.integers(n)))
    for cc in (False, True):
        optimum = reference_cost(grid, start, goal, corner_cutting=cc)
        assert optimum > 4096
        for options in [{}, {"heuristic": "zero"}, {"weight": 4.0}]:
            r = uavplan.astar(grid, start, goal, corner_cutting=cc, **options)
            assert r.found
            assert_valid_grid_path(grid, r.path, start, goal, corner_cutting=cc)
            bound = options.get("weight", 1.0)
            assert optimum - 1e-6 <= r.cost <= bound * optimum + 1e-6, (options, r.cost, optimum)


def test_3d_queries():
    grid = np.zeros((5, 5, 5), dtype=bool)
    grid[2] = True
    grid[2, 4, 4] = False  # the only hole in the x = 2 wall
    r = uavplan.astar(grid, (0, 0, 0), (4, 0, 0))
    assert r.found and r.path.shape[1] == 3 and r.path.dtype == np.int64
    assert_valid_grid_path(grid, r.path, (0, 0, 0), (4, 0, 0))
    assert [2, 4, 4] in r.path.tolist()
    assert r.cost == pytest.approx(reference_cost(grid, (0, 0, 0), (4, 0, 0)), abs=1e-9)
    # Straight moves of each kind cost 1, sqrt 2, sqrt 3.
    empty = np.zeros((4, 4, 4))
    assert uavplan.astar(empty, (0, 0, 0), (3, 0, 0)).cost == pytest.approx(3)
    assert uavplan.astar(empty, (0, 0, 0), (3, 3, 0)).cost == pytest.approx(3 * SQRT2)
    assert uavplan.astar(empty, (0, 0, 0), (3, 3, 3)).cost == pytest.approx(3 * SQRT3)
    assert uavplan.astar(empty, (0, 0, 0), (3, 2, 1)).cost == pytest.approx(SQRT3 + SQRT2 + 1)
    for cc in (False, True):
        g = random_grid((6, 6, 6), 0.3, seed=9, free=[(0, 0, 0), (5, 5, 5)])
        r = uavplan.astar(g, (0, 0, 0), (5, 5, 5), corner_cutting=cc)
        want = reference_cost(g, (0, 0, 0), (5, 5, 5), corner_cutting=cc)
        assert r.found == math.isfinite(want)
        if r.found:
            assert_valid_grid_path(g, r.path, (0, 0, 0), (5, 5, 5), corner_cutting=cc)
            assert r.cost == pytest.approx(want, abs=1e-9)


def test_astar_accepts_grid_or_array_and_any_integer_cells():
    grid = random_grid((12, 9), 0.25, seed=2, free=[(1, 1), (10, 7)])
    want = uavplan.astar(grid, (1, 1), (10, 7))
    same_result(want, uavplan.astar(uavplan.OccupancyGrid(grid), (1, 1), (10, 7)))
    same_result(want, uavplan.astar(grid, [1, 1], np.array([10, 7])))
    same_result(want, uavplan.astar(grid, (np.int32(1), np.uint8(1)), (np.int64(10), 7)))
    same_result(want, uavplan.astar(grid.tolist(), (1, 1), (10, 7)))


# --- OccupancyGrid --------------------------------------------------------------------------


def _variants(base):
    """The same blocked pattern as `base` (bool) in many dtypes and memory layouts."""
    rng = np.random.default_rng(0)
    nonzero_int = np.where(base, rng.choice([-3, 1, 2, 255], size=base.shape), 0)
    nonzero_float = np.where(base, rng.choice([0.25, -2.0, 1e5, np.inf, -np.inf], base.shape), 0.0)
    nonzero_float[~base] = np.where(rng.random((~base).sum()) < 0.5, 0.0, -0.0)
    big = np.zeros(tuple(2 * n + 1 for n in base.shape), dtype=bool)
    big[tuple(slice(1, None, 2) for _ in base.shape)] = base
    yield "bool", base
    yield "uint8", np.where(base, rng.choice([1, 7, 255], size=base.shape), 0).astype(np.uint8)
    yield "int32", nonzero_int.astype(np.int32)
    yield "int8", nonzero_int.astype(np.int8)
    yield "float64", nonzero_float
    yield "float32", nonzero_float.astype(np.float32)
    yield "fortran bool", np.asfortranarray(base)
    yield "fortran float64", np.asfortranarray(nonzero_float)
    yield "fortran uint8", np.asfortranarray(base.astype(np.uint8))
    yield "strided slice", big[tuple(slice(1, None, 2) for _ in base.shape)]
    yield "reversed twice", base[::-1][::-1]
    yield "negative strides", np.flip(np.flip(base).copy())
    yield "transposed copy", np.ascontiguousarray(base.T).T
    yield "transposed copy uint8", np.ascontiguousarray(base.T.astype(np.uint8)).T


@pytest.mark.parametrize("shape", [(13, 8), (5, 7, 4)])
def test_dtypes_and_layouts_give_identical_results(shape):
    ndim = len(shape)
    start, goal = (0,) * ndim, tuple(n - 1 for n in shape)
    base = random_grid(shape, 0.3, seed=4, free=[start, goal])
    want = uavplan.astar(base, start, goal)
    want_cc = uavplan.astar(base, start, goal, corner_cutting=True)
    for name, arr in _variants(base):
        assert arr.shape == shape
        g = uavplan.OccupancyGrid(arr)
        assert g.to_numpy().dtype == np.bool_
        np.testing.assert_array_equal(g.to_numpy(), base, err_msg=name)
        assert g.blocked_count == int(base.sum()), name
        same_result(want, uavplan.astar(arr, start, goal))
        same_result(want_cc, uavplan.astar(g, start, goal, corner_cutting=True))
        a, b = np.zeros(ndim), np.array(goal, dtype=float)
        assert uavplan.line_of_sight(arr, a, b) == uavplan.line_of_sight(base, a, b), name


def test_nonzero_means_blocked():
    arr = np.array([[0.0, -0.0, 0.5], [np.inf, -1.0, 1e-300]])
    np.testing.assert_array_equal(
        uavplan.OccupancyGrid(arr).to_numpy(), [[False, False, True], [True, True, True]]
    )
    with pytest.raises(ValueError, match="^grid: 1 NaN"):
        uavplan.OccupancyGrid(np.where(arr == np.inf, np.nan, arr))
    arr = np.array([[0, 1, 255]], dtype=np.uint8).T
    np.testing.assert_array_equal(uavplan.OccupancyGrid(arr).to_numpy(), [[False], [True], [True]])


def test_occupancy_grid_properties_and_round_trip():
    base = random_grid((6, 9, 4), 0.3, seed=8)
    g = uavplan.OccupancyGrid(base)
    assert g.shape == (6, 9, 4) and isinstance(g.shape, tuple)
    assert g.ndim == 3
    assert g.blocked_count == int(base.sum())
    out = g.to_numpy()
    assert out.dtype == np.bool_ and out.shape == (6, 9, 4)
    np.testing.assert_array_equal(out, base)
    np.testing.assert_array_equal(np.asarray(g), base)
    assert np.asarray(g).dtype == np.bool_
    np.testing.assert_array_equal(np.asarray(g, dtype=np.uint8), base.astype(np.uint8))
    # Round trip through another grid, and the grid owns its data.
    np.testing.assert_array_equal(uavplan.OccupancyGrid(out).to_numpy(), base)
    np.testing.assert_array_equal(uavplan.OccupancyGrid(g).to_numpy(), base)
    out[:] = True
    base[:] = True
    np.testing.assert_array_equal(g.to_numpy(), random_grid((6, 9, 4), 0.3, seed=8))
    g2 = uavplan.OccupancyGrid(np.zeros((3, 5)))
    assert (g2.shape, g2.ndim, g2.blocked_count) == ((3, 5), 2, 0)
    assert "OccupancyGrid" in repr(g2)


def test_array_is_copied_at_construction():
    arr = np.zeros((5, 5), dtype=bool)
    g = uavplan.OccupancyGrid(arr)
    arr[:, 2] = True
    assert g.blocked_count == 0
    assert uavplan.astar(g, (0, 0), (4, 4)).found
    assert not uavplan.astar(arr, (0, 0), (4, 4)).found


RADII = [
    0.0,
    0.5,
    0.99,
    1.0,
    SQRT2,
    1.5,
    2.0,
    math.sqrt(5),
    2.5,
    2.9,
    3.0,
    math.sqrt(13),
    4.7,
    50.0,
]


def expected_inflation(grid, radius):
    """Blocked iff the distance between cell centres to the nearest blocked cell is <= radius."""
    if not grid.any():
        return np.zeros_like(grid)
    return ndimage.distance_transform_edt(~grid) <= radius


@pytest.mark.parametrize("shape", [(23, 17), (1, 12), (9, 8, 7), (1, 6, 5)])
@pytest.mark.parametrize("radius", RADII)
def test_inflate_matches_exact_distance_transform(shape, radius):
    for seed, density in [(0, 0.04), (1, 0.15), (2, 0.0), (3, 1.0)]:
        base = random_grid(shape, density, seed)
        inflated = uavplan.OccupancyGrid(base).inflate(radius)
        assert isinstance(inflated, uavplan.OccupancyGrid)
        assert inflated.shape == shape
        out = inflated.to_numpy()
        np.testing.assert_array_equal(out, expected_inflation(base, radius), err_msg=f"seed {seed}")
        assert inflated.blocked_count == int(out.sum())


def test_inflate_by_hand():
    base = np.zeros((9, 9), dtype=bool)
    base[4, 4] = True
    counts = {0: 1, 1: 5, SQRT2: 9, 2: 13, math.sqrt(5): 21, 3: 29}
    for radius, count in counts.items():
        assert uavplan.OccupancyGrid(base).inflate(radius).blocked_count == count, radius
    g = uavplan.OccupancyGrid(base).inflate(2)
    assert g.to_numpy()[4, 6] and g.to_numpy()[5, 5] and not g.to_numpy()[6, 6]
    # Growing obstacles never frees a cell, and the source grid is untouched.
    assert uavplan.OccupancyGrid(base).blocked_count == 1


@pytest.mark.parametrize("radius", [1 - 1e-9, 2 - 1e-9, 0.3 / 0.1, math.nextafter(1.0, 0.0)])
def test_inflate_radius_just_below_a_threshold(radius):
    base = np.zeros((9, 9), dtype=bool)
    base[4, 4] = True
    np.testing.assert_array_equal(
        uavplan.OccupancyGrid(base).inflate(radius).to_numpy(), expected_inflation(base, radius)
    )


@pytest.mark.parametrize("radius", [1e20, 1e300])
def test_inflate_obstacle_free_grid_by_a_huge_radius(radius):
    assert uavplan.OccupancyGrid(np.zeros((4, 4))).inflate(radius).blocked_count == 0


def test_squared_distance_to_obstacles():
    base = random_grid((11, 7, 5), 0.05, seed=6)
    d2 = _core.squared_distance_to_obstacles(base)
    assert d2.shape == base.shape
    assert base.any()
    np.testing.assert_array_equal(d2, np.rint(ndimage.distance_transform_edt(~base) ** 2))


# --- metrics ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "path, length",
    [
        ([[0, 0], [3, 4]], 5.0),
        ([[0, 0], [1, 0], [1, 1], [0, 1]], 3.0),
        ([[0, 0], [1, 1], [1, 1], [2, 2]], 2 * SQRT2),
        ([[0.5, 0.5], [0.5, 2.0]], 1.5),
        ([[0, 0, 0], [1, 2, 2], [1, 2, 2], [1, 2, 5]], 6.0),
        ([[0, 0, 0], [1, 1, 1]], SQRT3),
        ([[2, 3]], 0.0),
        (np.zeros((0, 3)), 0.0),
    ],
)
def test_path_length_by_hand(path, length):
    assert uavplan.metrics.path_length(path) == pytest.approx(length, abs=1e-12)
    as_array = np.asarray(path, dtype=np.float64)
    if np.array_equal(as_array, np.round(as_array)):  # integer cells as an int64 path
        assert uavplan.metrics.path_length(as_array.astype(np.int64)) == pytest.approx(length)


@pytest.mark.parametrize(
    "path, angle",
    [
        ([[0, 0], [1, 0], [2, 0]], 0.0),
        ([[0, 0], [1, 0], [1, 1]], 90.0),
        ([[0, 0], [1, 0], [2, 1]], 45.0),
        ([[0, 0], [1, 0], [0, 0]], 180.0),  # a U-turn
        ([[0, 0], [2, 0], [2, 1], [0, 1]], 180.0),  # two right angles
        ([[0, 0], [1, 0], [1, 1], [2, 1]], 180.0),  # left then right: absolute values add
        ([[0, 0], [1, 0], [1, 0], [1, 0], [1, 1]], 90.0),  # repeated points are skipped
        ([[0, 0], [0, 0], [1, 0]], 0.0),
        ([[0, 0], [1, 0]], 0.0),
        ([[3, 3]], 0.0),
        ([[0, 0], [1, 0], [0, 0.0001]], 180.0 - math.degrees(math.atan2(0.0001, 1))),
        ([[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1]], 180.0),
        ([[0, 0, 0], [1, 1, 1], [2, 2, 2]], 0.0),
        ([[0, 0, 0], [1, 0, 0], [2, 1, 1]], math.degrees(math.acos(1 / SQRT3))),
        ([[0, 0, 0], [0, 0, 1], [0, 0, 0]], 180.0),
        ([[0, 0, 0], [1, 0, 0], [1, 0, 0], [1, 0, 1]], 90.0),
    ],
)
def test_turning_angle_by_hand(path, angle):
    assert uavplan.metrics.turning_angle(path) == pytest.approx(angle, abs=1e-9)


def test_result_metrics_are_the_metrics_of_the_path():
    grid = random_grid((30, 30), 0.3, seed=13, free=[(0, 0), (29, 29)])
    r = uavplan.astar(grid, (0, 0), (29, 29))
    assert r.found
    turns = 0.0
    steps = np.diff(r.path, axis=0).astype(float)
    for u, v in zip(steps[:-1], steps[1:]):
        turns += math.degrees(math.atan2(abs(u[0] * v[1] - u[1] * v[0]), np.dot(u, v)))
    assert turns > 0
    assert r.turning_angle_deg == pytest.approx(turns, abs=1e-9)
    assert r.length == pytest.approx(np.linalg.norm(steps, axis=1).sum(), abs=1e-9)


# --- line of sight by hand ------------------------------------------------------------------


def test_line_of_sight_grazing_a_corner():
    grid = np.zeros((3, 3), dtype=bool)
    grid[1, 0] = True
    assert not uavplan.line_of_sight(grid, (0, 0), (1, 1))
    assert uavplan.line_of_sight(grid, (0, 0), (1, 1), corner_cutting=True)
    assert uavplan.line_of_sight(grid, (0, 1), (2, 2))  # (0,1)->(2,2) passes far from (1,0)
    # The line x + y = 3 touches the shared corner (1.5, 1.5) of (2, 2) and nothing else blocked.
    grid = np.zeros((5, 5), dtype=bool)
    grid[2, 2] = True
    assert not uavplan.line_of_sight(grid, (0, 3), (3, 0))
    assert uavplan.line_of_sight(grid, (0, 3), (3, 0), corner_cutting=True)
    # Ending exactly at the corner of a blocked cell.
    assert not uavplan.line_of_sight(grid, (0, 0), (1.5, 1.5))
    assert uavplan.line_of_sight(grid, (0, 0), (1.5, 1.5), corner_cutting=True)
    assert not uavplan.line_of_sight(grid, (0, 0), (1.5001, 1.5001), corner_cutting=True)


def test_line_of_sight_along_a_cell_edge():
    grid = np.zeros((3, 3), dtype=bool)
    grid[1, 1] = True
    assert not uavplan.line_of_sight(grid, (0.5, 0), (0.5, 2))
    assert uavplan.line_of_sight(grid, (0.5, 0), (0.5, 2), corner_cutting=True)
    assert uavplan.line_of_sight(grid, (0, 0), (0, 2))
    assert uavplan.line_of_sight(grid, (0.49, 0), (0.49, 2))
    assert not uavplan.line_of_sight(grid, (0.51, 0), (0.51, 2), corner_cutting=True)
    # Along the outer edge of the grid: outside counts as blocked.
    assert not uavplan.line_of_sight(grid, (-0.5, 0), (-0.5, 2))
    assert uavplan.line_of_sight(grid, (-0.5, 0), (-0.5, 2), corner_cutting=True)
    assert not uavplan.line_of_sight(grid, (0, 2.5), (2, 2.5))
    assert uavplan.line_of_sight(grid, (0, 2.5), (2, 2.5), corner_cutting=True)


def test_line_of_sight_fractional_points():
    grid = np.zeros((5, 5), dtype=bool)
    grid[2, 2] = True
    # y = 1.9 x / 4 is at 1.1875 when it leaves column 2 (x = 2.5): it passes below (2, 2).
    assert uavplan.line_of_sight(grid, (0, 0), (4, 1.9))
    # y = 3.2 x / 4 is in [1.5, 2.5] for x in [1.875, 3.125]: it crosses (2, 2).
    assert not uavplan.line_of_sight(grid, (0, 0), (4, 3.2))
    assert not uavplan.line_of_sight(grid, (0, 0), (4, 3.2), corner_cutting=True)
    assert uavplan.line_of_sight(grid, (0.25, 3.75), (3.75, 3.75))
    assert not uavplan.line_of_sight(grid, (1.6, 1.6), (1.6, 1.6))  # a point inside (2, 2)
    assert uavplan.line_of_sight(grid, (1.4, 1.4), (1.4, 1.4))
    assert uavplan.line_of_sight(grid, (-0.25, -0.25), (4.25, -0.25))
    assert uavplan.line_of_sight(grid, (4.5, 4.5), (4.5, 4.5), corner_cutting=True)
    assert not uavplan.line_of_sight(grid, (4.5, 4.5), (4.5, 4.5))


def test_line_of_sight_3d():
    grid = np.zeros((3, 3, 3), dtype=bool)
    grid[1, 0, 0] = True
    assert not uavplan.line_of_sight(grid, (0, 0, 0), (1, 1, 1))  # touches the whole cube
    assert uavplan.line_of_sight(grid, (0, 0, 0), (1, 1, 1), corner_cutting=True)
    assert not uavplan.line_of_sight(grid, (0, 0, 0), (1, 1, 0))
    assert uavplan.line_of_sight(grid, (0, 0, 0), (1, 1, 0), corner_cutting=True)
    assert uavplan.line_of_sight(grid, (0, 0, 0), (0, 2, 2))
    grid[1, 1, 1] = True
    assert not uavplan.line_of_sight(grid, (0, 0, 0), (2, 2, 2), corner_cutting=True)
    assert not uavplan.line_of_sight(grid, (0, 2, 2), (2, 0, 0), corner_cutting=True)
    assert uavplan.line_of_sight(grid, (0, 2, 0), (2, 2, 2))
    assert uavplan.line_of_sight(uavplan.OccupancyGrid(grid), (0, 2, 0), (2, 2, 2))


# --- the paper's weightings and neighbourhoods (uavplan._core.search) -----------------------


def core_search(grid, start, goal, **options):
    return PlanResult._from_core(_core.search(grid, start, goal, **options))


WEIGHTINGS = [
    {"weighting": "obstacle_ratio"},
    {"weighting": "obstacle_ratio", "obstacle_factor": False},
    {"weighting": "obstacle_ratio", "dynamic_weight": False},
    {"weighting": "obstacle_ratio", "obstacle_factor": False, "dynamic_weight": False},
    {"weighting": "distance_ratio"},
    {"weighting": "distance_ratio", "dynamic_weight": False},
    {"weighting": "adaptive", "max_iterations": 100_000},
    {"weighting": "adaptive", "max_iterations": 100_000, "w_max": 3.0, "w_min": 0.5},
    {"weighting": "constant", "weight": 1.0},
    {"neighborhood": "five"},
    {"neighborhood": "five", "weighting": "obstacle_ratio"},
    {"neighborhood": "five_strict"},
    {"neighborhood": "five_strict", "weighting": "distance_ratio"},
]


@pytest.mark.parametrize("options", WEIGHTINGS, ids=lambda o: "-".join(map(str, o.values())))
def test_paper_weightings_give_valid_paths(options):
    strict = options.get("neighborhood") == "five_strict"
    for seed in range(8):
        grid = random_grid((25, 20), 0.25, seed)
        free = np.argwhere(~grid)
        rng = np.random.default_rng(100 + seed)
        start, goal = (tuple(int(v) for v in free[i]) for i in rng.choice(len(free), 2))
        for cc in (False, True):
            want = reference_cost(grid, start, goal, corner_cutting=cc)
            r = core_search(grid, start, goal, corner_cutting=cc, **options)
            if not strict:
                assert r.found == math.isfinite(want), (seed, cc)
            if r.found:
                assert_valid_grid_path(grid, r.path, start, goal, corner_cutting=cc)
                assert r.cost == pytest.approx(path_cost(r.path), abs=1e-9)
                assert r.cost >= want - 1e-9
                if options == {"weighting": "constant", "weight": 1.0}:
                    assert r.cost == pytest.approx(want, abs=1e-9)
            else:
                assert r.status == "no_path" and r.path.shape == (0, 2) and r.cost == math.inf


def test_paper_weightings_in_3d():
    grid = random_grid((6, 6, 6), 0.25, seed=3, free=[(0, 0, 0), (5, 5, 5)])
    want = reference_cost(grid, (0, 0, 0), (5, 5, 5))
    for options in [
        {"weighting": "distance_ratio"},
        {"weighting": "obstacle_ratio", "obstacle_factor": False},
        {"weighting": "adaptive", "max_iterations": 10_000},
    ]:
        r = core_search(grid, (0, 0, 0), (5, 5, 5), **options)
        assert r.found == math.isfinite(want)
        assert_valid_grid_path(grid, r.path, (0, 0, 0), (5, 5, 5))


def test_adaptive_weighting_budget_is_max_iterations():
    grid = np.zeros((30, 30), dtype=bool)
    r = core_search(
        grid, (0, 0), (29, 29), heuristic="zero", weighting="adaptive", max_iterations=7
    )
    assert r.status == "budget_exhausted" and r.expanded == 7
    r = core_search(
        grid, (0, 0), (29, 29), weighting="adaptive", max_iterations=10_000, max_expansions=4
    )
    assert r.status == "budget_exhausted" and r.expanded == 4


def test_five_direction_u_trap():
    grid, start, goal = u_trap()
    full = core_search(grid, start, goal)
    assert full.found and not full.fallback_used
    strict = core_search(grid, start, goal, neighborhood="five_strict")
    assert strict.status == "no_path" and strict.path.shape == (0, 2)
    assert strict.fallback_used is False
    five = core_search(grid, start, goal, neighborhood="five")
    assert five.found and five.fallback_used is True
    assert_valid_grid_path(grid, five.path, start, goal)
    assert five.cost == pytest.approx(full.cost, abs=1e-9)
    # Expansions of both runs are summed: the failed pruned run closed at least its start.
    assert five.expanded == strict.expanded + full.expanded
    assert five.cost == pytest.approx(reference_cost(grid, start, goal), abs=1e-9)


def test_five_direction_without_obstacles_needs_no_fallback():
    grid = np.zeros((12, 12), dtype=bool)
    for goal in [(6, 11), (11, 11), (11, 6), (11, 0), (6, 0), (0, 0), (0, 6), (0, 11), (9, 2)]:
        for neighborhood in ("five", "five_strict"):
            r = core_search(grid, (6, 6), goal, neighborhood=neighborhood)
            assert r.found and not r.fallback_used, (goal, neighborhood)
            assert_valid_grid_path(grid, r.path, (6, 6), goal)
            assert r.cost == pytest.approx(reference_cost(grid, (6, 6), goal), abs=1e-9)


def test_five_direction_keeps_the_goal_sector():
    """Table 1: with the goal due north (alpha = 0), O6..O8 (south-west, south, south-east) are
    pruned, so a start boxed in on its north side has no path under the strict rule."""
    grid = np.zeros((9, 9), dtype=bool)
    grid[3:6, 5] = True  # a bar just north of the start (4, 4)
    grid[3, 4] = grid[5, 4] = True  # and its sides
    r = core_search(grid, (4, 4), (4, 8), neighborhood="five_strict")
    assert r.status == "no_path"
    r = core_search(grid, (4, 4), (4, 8), neighborhood="five")
    assert r.found and r.fallback_used
    assert any(y < 4 for _, y in r.path)  # the detour leaves southwards


def test_occupancy_grid_has_a_class_docstring():
    doc = uavplan.OccupancyGrid.__doc__ or ""
    assert "[x, y]" in doc and "nonzero = blocked" in doc and "inflate" in doc
