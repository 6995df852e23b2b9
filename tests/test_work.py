"""Cost proportional to the work: arrays read in any memory layout, searches on grids whose
sides are not multiples of the search's 16x16 pages, and repeated queries on one grid."""
import math

import numpy as np
import pytest
import uavplan
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from pathcheck import reference_cost
from uavplan import OccupancyGrid

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
DTYPES = [np.bool_, np.uint8, np.int8, np.int32, np.uint16, np.float32, np.float64]


def views(a):
    """``a`` in memory layouts whose last axis is contiguous, strided or reversed."""
    yield "C", np.ascontiguousarray(a)
    yield "Fortran", np.asfortranarray(a)
    yield "transposed view", np.ascontiguousarray(a.T).T
    big = np.zeros(tuple(2 * n + 1 for n in a.shape), dtype=a.dtype)
    inner = big[tuple(slice(1, None, 2) for _ in a.shape)]
    inner[...] = a
    yield "every other cell", inner
    wide = np.zeros(a.shape[:-1] + (a.shape[-1] + 7,), dtype=a.dtype)
    wide[..., 3 : 3 + a.shape[-1]] = a
    yield "rows of a wider array", wide[..., 3 : 3 + a.shape[-1]]
    yield "reversed", np.flip(np.flip(a).copy())


@SETTINGS
@given(
    a=st.sampled_from(DTYPES).flatmap(
        lambda dtype: hnp.arrays(
            dtype,
            hnp.array_shapes(min_dims=2, max_dims=3, min_side=1, max_side=40),
            elements=st.booleans() if dtype is np.bool_ else st.integers(0, 3),
        )
    ),
    threshold=st.one_of(st.none(), st.integers(1, 3)),
)
def test_every_layout_reads_like_numpy(a, threshold):
    want = (a != 0) if threshold is None else (a >= threshold)
    for name, view in views(a):
        grid = OccupancyGrid(view, threshold=threshold)
        np.testing.assert_array_equal(grid.to_numpy(), want, err_msg=name)
        assert grid.blocked_count == int(want.sum()), name


@pytest.mark.parametrize("order", ["C", "F"])
def test_the_first_nan_is_named_in_index_order_whatever_the_layout(order):
    a = np.zeros((30, 20), dtype=np.float32, order=order)
    a[17, 3] = a[4, 19] = a[4, 18] = np.nan
    with pytest.raises(ValueError, match=r"^grid: 3 NaN cell\(s\), the first at \[4, 18\]"):
        OccupancyGrid(a)
    with pytest.raises(ValueError, match=r"the first at \[4, 18\]"):
        OccupancyGrid(a[:, ::-1][:, ::-1])
    np.testing.assert_array_equal(OccupancyGrid(a, unknown="free").to_numpy(), np.zeros((30, 20)))


@pytest.mark.parametrize("shape", [(1, 1), (1, 50), (50, 1), (2, 2), (17, 33), (33, 17), (16, 16), (47, 31)])
@pytest.mark.parametrize("corner_cutting", [False, True])
def test_odd_shapes_find_the_optimum(shape, corner_cutting):
    rng = np.random.default_rng(shape[0] * 100 + shape[1])
    density = 0.0 if 1 in shape else 0.25
    blocked = rng.random(shape) < density
    start, goal = (0, 0), (shape[0] - 1, shape[1] - 1)
    blocked[start] = blocked[goal] = False
    r = uavplan.astar(blocked, start, goal, corner_cutting=corner_cutting)
    want = reference_cost(blocked, start, goal, corner_cutting)
    if math.isinf(want):
        assert r.status == "no_path"
    else:
        assert r.found and r.cost == pytest.approx(want, abs=1e-9)
        assert tuple(r.path[0]) == start and tuple(r.path[-1]) == goal


@pytest.mark.parametrize("corner_cutting", [False, True])
def test_repeated_queries_match_a_fresh_grid(corner_cutting):
    rng = np.random.default_rng(5)
    blocked = rng.random((75, 61)) < 0.2
    grid = OccupancyGrid(blocked)
    free = np.argwhere(~blocked)
    pick = rng.integers(0, len(free), size=(25, 2))
    keywords = [{}, {"heuristic": "zero"}, {"max_expansions": 30}, {"weight": 2.0}]
    for i, (a, b) in enumerate(pick):
        start, goal = tuple(free[a]), tuple(free[b])
        kw = {"corner_cutting": corner_cutting, **keywords[i % len(keywords)]}
        reused = uavplan.astar(grid, start, goal, **kw)
        fresh = uavplan.astar(OccupancyGrid(blocked), start, goal, **kw)
        assert (reused.status, reused.cost, reused.expanded) == (fresh.status, fresh.cost, fresh.expanded)
        np.testing.assert_array_equal(reused.path, fresh.path)
    many = uavplan.astar_many(grid, [tuple(free[a]) for a, _ in pick], [tuple(free[b]) for _, b in pick],
                              corner_cutting=corner_cutting)
    for r, (a, b) in zip(many, pick):
        fresh = uavplan.astar(blocked, tuple(free[a]), tuple(free[b]), corner_cutting=corner_cutting)
        assert (r.status, r.cost, r.expanded) == (fresh.status, fresh.cost, fresh.expanded)


def test_a_short_query_on_a_large_grid_uses_little_search_memory():
    grid = OccupancyGrid(np.zeros((4000, 4000), dtype=bool))
    r = uavplan.astar(grid, (2000, 2000), (2005, 2000))
    assert r.found and r.expanded == 6
    assert r.memory_bytes < 4000 * 4000 // 16
