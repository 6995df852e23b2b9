"""Properties on hypothesis-generated grids, checked against independent references.

Optimal costs come from scipy's Dijkstra on an explicitly built move graph (pathcheck.py); line of
sight from a brute-force test of the segment against every cell, in exact rational arithmetic.
"""

import functools
import itertools
import math
import warnings
from fractions import Fraction

import numpy as np
import pytest
import uavplan
from hypothesis import HealthCheck, event, given, note, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from pathcheck import assert_valid_grid_path, move_graph, path_cost, reference_cost
from scipy.sparse.csgraph import dijkstra

# When a hypothesis test fails, its pytest plugin imports libcst to suggest an @example patch;
# libcst 1.0 warns on import (mypy_extensions.TypedDict is deprecated), and warnings-as-errors
# turns that into a pytest INTERNALERROR that hides the failure. Import it here, warning ignored.
with warnings.catch_warnings():
    warnings.filterwarnings("ignore", "mypy_extensions.TypedDict", DeprecationWarning)
    try:
        import libcst  # noqa: F401
    except ImportError:
        pass

SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
ADMISSIBLE = ("octile", "euclidean", "chebyshev", "zero")


@st.composite
def grids(draw, ndim, max_side):
    """A bool grid (True = blocked) with 0-40 % obstacles; shrinks towards fewer obstacles."""
    shape = tuple(draw(st.integers(1, max_side)) for _ in range(ndim))
    percent = draw(st.integers(0, 40))
    noise = draw(hnp.arrays(np.uint8, shape, elements=st.integers(0, 99)))
    return noise >= 100 - percent


@st.composite
def problems(draw, ndim, max_side):
    """(grid, start, goal) with start and goal free (possibly equal)."""
    grid = draw(grids(ndim, max_side))
    cell = st.tuples(*(st.integers(0, n - 1) for n in grid.shape))
    start, goal = draw(cell), draw(cell)
    grid[start] = grid[goal] = False
    note(f"grid = np.array({grid.astype(int).tolist()}, dtype=bool)  # start {start} goal {goal}")
    return grid, start, goal


PROBLEMS_2D = problems(2, 12)
PROBLEMS_3D = problems(3, 6)
BOTH = pytest.mark.parametrize("problem", [PROBLEMS_2D, PROBLEMS_3D], ids=["2d", "3d"])


def reachable_count(grid, start, corner_cutting):
    distances = dijkstra(
        move_graph(grid, corner_cutting),
        directed=False,
        indices=np.ravel_multi_index(start, grid.shape),
    )
    return int(np.isfinite(distances).sum())


def check_plan(grid, start, goal, r, corner_cutting, optimum, bound=1.0):
    """r is found iff the goal is reachable, its path is legal and costs at most bound * optimum."""
    ndim = grid.ndim
    assert r.path.dtype == np.int64 and r.path.ndim == 2 and r.path.shape[1] == ndim
    if not math.isfinite(optimum):
        assert r.status == "no_path" and not r.found
        assert r.path.shape == (0, ndim) and r.cost == math.inf
        return
    assert r.status == "found" and r.found
    assert_valid_grid_path(grid, r.path, start, goal, corner_cutting=corner_cutting)
    assert r.cost == pytest.approx(path_cost(r.path), abs=1e-9)
    assert r.length == pytest.approx(r.cost, abs=1e-9)
    assert r.cost >= optimum - 1e-9, (r.cost, optimum)
    if math.isfinite(bound):
        assert r.cost <= bound * optimum + 1e-9, (r.cost, optimum, bound)


# --- A* against Dijkstra ---------------------------------------------------------------------


@BOTH
@SETTINGS
@given(data=st.data())
def test_astar_is_optimal(problem, data):
    grid, start, goal = data.draw(problem)
    for corner_cutting in (False, True):
        optimum = reference_cost(grid, start, goal, corner_cutting=corner_cutting)
        r = uavplan.astar(grid, start, goal, corner_cutting=corner_cutting)
        check_plan(grid, start, goal, r, corner_cutting, optimum)
        event(f"corner_cutting={corner_cutting}: {r.status}")
        if not r.found:
            # Giving up means having closed every cell reachable from the start, once.
            assert r.expanded == reachable_count(grid, start, corner_cutting)
        assert r.expanded <= grid.size


@BOTH
@SETTINGS
@given(data=st.data(), weight=st.floats(1, 5))
def test_weighted_astar_is_bounded(problem, data, weight):
    grid, start, goal = data.draw(problem)
    corner_cutting = data.draw(st.booleans())
    optimum = reference_cost(grid, start, goal, corner_cutting=corner_cutting)
    r = uavplan.astar(grid, start, goal, weight=weight, corner_cutting=corner_cutting)
    check_plan(grid, start, goal, r, corner_cutting, optimum, bound=weight)


@BOTH
@SETTINGS
@given(data=st.data())
def test_every_heuristic(problem, data):
    grid, start, goal = data.draw(problem)
    corner_cutting = data.draw(st.booleans())
    optimum = reference_cost(grid, start, goal, corner_cutting=corner_cutting)
    for heuristic in uavplan.HEURISTICS:
        r = uavplan.astar(grid, start, goal, heuristic=heuristic, corner_cutting=corner_cutting)
        # Manhattan overestimates diagonal moves: any legal path, no optimality claim.
        bound = math.inf if heuristic == "manhattan" else 1.0
        check_plan(grid, start, goal, r, corner_cutting, optimum, bound=bound)
        if heuristic in ADMISSIBLE and r.found:
            assert r.cost == pytest.approx(optimum, abs=1e-9), heuristic


@BOTH
@SETTINGS
@given(data=st.data())
def test_budget(problem, data):
    """A budget of the expansions an unbounded search needed suffices; one less does not."""
    grid, start, goal = data.draw(problem)
    full = uavplan.astar(grid, start, goal)
    budget = data.draw(st.integers(1, full.expanded + 2))
    r = uavplan.astar(grid, start, goal, max_expansions=budget)
    if budget == full.expanded and not full.found:
        # The last reachable cell spends the budget before the search learns there is no more.
        assert r.status in ("no_path", "budget_exhausted") and r.expanded == budget
    elif budget >= full.expanded:
        assert (r.status, r.cost, r.expanded) == (full.status, full.cost, full.expanded)
        np.testing.assert_array_equal(r.path, full.path)
    else:
        assert r.status == "budget_exhausted" and r.expanded == budget
        assert r.path.shape == (0, grid.ndim) and r.cost == math.inf


# --- line of sight against exact brute force ------------------------------------------------

HALF = Fraction(1, 2)


def segment_meets_cell(a, b, cell, closed):
    """Whether segment a-b (Fractions) meets the closed square/cube of `cell` (closed=True) or its
    open interior: clip the parameter range [0, 1] axis by axis."""
    low, high = Fraction(0), Fraction(1)
    for p, q, c in zip(a, b, cell):
        lo, hi, d = c - HALF, c + HALF, q - p
        if d == 0:
            if not (lo <= p <= hi if closed else lo < p < hi):
                return False
            continue
        u, v = sorted(((lo - p) / d, (hi - p) / d))
        low, high = max(low, u), min(high, v)
    # Closed: [low, high] nonempty. Open: some t strictly inside every open slab, which holds
    # iff low < high (a tie at 0 or 1 leaves only a boundary point).
    return low <= high if closed else low < high


def brute_line_of_sight(grid, a, b, corner_cutting):
    a = [Fraction(v) for v in a]
    b = [Fraction(v) for v in b]
    for cell in itertools.product(*(range(-1, n + 1) for n in grid.shape)):
        inside = all(0 <= c < n for c, n in zip(cell, grid.shape))
        if (not inside or grid[cell]) and segment_meets_cell(a, b, cell, not corner_cutting):
            return False
    return True


def quarter_points(shape):
    """Points on the quarter lattice over the grid's whole extent [-0.5, n - 0.5]."""
    return st.tuples(*(st.integers(-2, 4 * n - 2).map(lambda q: q / 4) for n in shape))


def test_brute_force_reference_by_hand():
    grid = np.zeros((3, 3), dtype=bool)
    grid[1, 0] = True
    assert not brute_line_of_sight(grid, (0, 0), (1, 1), False)
    assert brute_line_of_sight(grid, (0, 0), (1, 1), True)
    assert not brute_line_of_sight(grid, (-0.5, 0), (0, 0), False)
    assert brute_line_of_sight(grid, (-0.5, 0), (0, 0), True)
    assert not brute_line_of_sight(grid, (0.75, 0), (0.75, 0), True)
    assert brute_line_of_sight(grid, (0.5, 0), (0.5, 0), True)
    assert not brute_line_of_sight(grid, (0.5, 0), (0.5, 0), False)


@pytest.mark.parametrize("ndim, max_side", [(2, 12), (3, 6)], ids=["2d", "3d"])
@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_line_of_sight_matches_brute_force(ndim, max_side, data):
    grid = data.draw(grids(ndim, max_side))
    a = data.draw(quarter_points(grid.shape))
    b = data.draw(st.one_of(quarter_points(grid.shape), st.just(a)))
    note(f"grid = np.array({grid.astype(int).tolist()}, dtype=bool); a = {a}; b = {b}")
    wants = []
    for corner_cutting in (False, True):
        want = brute_line_of_sight(grid, a, b, corner_cutting)
        assert uavplan.line_of_sight(grid, a, b, corner_cutting=corner_cutting) == want
        assert uavplan.line_of_sight(grid, b, a, corner_cutting=corner_cutting) == want
        wants.append(want)
    event(f"clear without corner cutting {wants[0]}, with {wants[1]}")


@BOTH
@SETTINGS
@given(data=st.data())
def test_grid_paths_are_line_of_sight_valid(problem, data):
    grid, start, goal = data.draw(problem)
    g = uavplan.OccupancyGrid(grid)
    for corner_cutting in (False, True):
        r = uavplan.astar(g, start, goal, corner_cutting=corner_cutting)
        for p, q in zip(r.path[:-1], r.path[1:]):
            assert uavplan.line_of_sight(
                g, p.astype(float), q.astype(float), corner_cutting=corner_cutting
            ), (p, q)


@pytest.mark.parametrize("ndim, max_side", [(2, 12), (3, 6)], ids=["2d", "3d"])
@SETTINGS
@given(data=st.data())
def test_a_move_is_legal_iff_its_segment_is_clear(ndim, max_side, data):
    """Centre-to-centre segments of single moves: the closed test is exactly the MovingAI rule
    (every cell of the move's bounding box free); the open test passes every move between free
    cells."""
    grid = data.draw(grids(ndim, max_side))
    p = np.array(data.draw(st.tuples(*(st.integers(0, n - 1) for n in grid.shape))))
    offset = np.array(data.draw(st.tuples(*[st.integers(-1, 1)] * ndim)))
    q = p + offset
    if not ((q >= 0) & (q < grid.shape)).all():
        return
    grid[tuple(p)] = grid[tuple(q)] = False
    box = [p + offset * np.array(corner) for corner in itertools.product((0, 1), repeat=ndim)]
    legal = not any(grid[tuple(c)] for c in box)
    assert uavplan.line_of_sight(grid, p, q) == legal
    assert uavplan.line_of_sight(grid, p, q, corner_cutting=True)


# --- the brick node store of large 3D grids -----------------------------------------------

ROOM, PERIOD, ROOMS = 6, 7, 23  # rooms of 6^3 cells behind one-cell walls, 23 per axis


@functools.lru_cache(maxsize=1)
def world():
    """A large 3D grid (3D searches store their nodes in 8^3 bricks allocated on first touch),
    made of many small random rooms walled off from each other; the rooms straddle the bricks in
    every way and the search touches thousands of them."""
    shape = (ROOMS * PERIOD + 1, ROOMS * PERIOD + 1, ROOMS * PERIOD + 2)
    rng = np.random.default_rng(2024)
    density = rng.uniform(0.0, 0.4, (ROOMS,) * 3)
    coords = np.indices(shape, sparse=True)
    inside = np.ones(shape, dtype=bool)
    rooms = []
    for c in coords:
        inside &= ((c - 1) % PERIOD < ROOM) & (c >= 1) & (c < 1 + ROOMS * PERIOD)
        rooms.append(np.minimum((np.maximum(c - 1, 0)) // PERIOD, ROOMS - 1))
    blocked = ~inside | (rng.random(shape) < density[rooms[0], rooms[1], rooms[2]])
    return blocked, uavplan.OccupancyGrid(blocked)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(room=st.tuples(*[st.integers(0, ROOMS - 1)] * 3), data=st.data())
def test_large_3d_grid_search_equals_small(room, data):
    blocked, grid = world()
    corner = np.array(room) * PERIOD + 1
    local = blocked[tuple(slice(c, c + ROOM) for c in corner)]
    free = np.argwhere(~local)
    assert len(free) > 0
    i, j = data.draw(st.integers(0, len(free) - 1)), data.draw(st.integers(0, len(free) - 1))
    s, t = tuple(free[i]), tuple(free[j])
    start, goal = tuple(int(v) for v in free[i] + corner), tuple(int(v) for v in free[j] + corner)
    for corner_cutting in (False, True):
        big = uavplan.astar(grid, start, goal, corner_cutting=corner_cutting)
        small = uavplan.astar(local, s, t, corner_cutting=corner_cutting)
        optimum = reference_cost(local, s, t, corner_cutting=corner_cutting)
        check_plan(local, s, t, small, corner_cutting, optimum)
        assert (big.status, big.cost, big.expanded, big.generated) == (
            small.status,
            small.cost,
            small.expanded,
            small.generated,
        )
        np.testing.assert_array_equal(big.path, small.path + corner if small.found else small.path)
        if big.found:
            assert_valid_grid_path(blocked, big.path, start, goal, corner_cutting=corner_cutting)
