"""radius=: a guarantee on the continuous path (issue 9).

Every segment of a returned polyline, and the continuous B-spline, keeps Euclidean distance
>= radius from every blocked cell's square (cube) and from the grid's outside. Checked on
hypothesis-generated 2D and 3D grids, against an independent NumPy brute force of
:func:`uavplan.clearance`, and on the issue's reproduction (room-64-64-8 upscaled 3x, radius 1.5).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pathcheck import brute_clearance, point_clearances
from uavplan import OccupancyGrid, astar, astar_many, clearance
from uavplan.maps import load_movingai
from uavplan.methods import improved_2d, traditional_2d
from uavplan.postprocess import bspline, prune_floyd

SETTINGS = settings(deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow])
TOL = 1e-9
BASIS = np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]]) / 6.0
ROOM = Path(__file__).parent / "data" / "room-64-64-8.map"


def curve(control: np.ndarray, per_segment: int = 200) -> np.ndarray:
    """The paper's matrix form evaluated densely on every segment of a control polygon."""
    t = np.linspace(0.0, 1.0, per_segment + 1)
    powers = np.stack([t**3, t**2, t, np.ones_like(t)], axis=1)
    return np.concatenate([powers @ BASIS @ control[k : k + 4] for k in range(len(control) - 3)])


@st.composite
def grids(draw, ndim=None):
    ndim = draw(st.sampled_from([2, 3])) if ndim is None else ndim
    sides = st.integers(4, 14) if ndim == 2 else st.integers(3, 7)
    shape = tuple(draw(sides) for _ in range(ndim))
    density = draw(st.sampled_from([0.0, 0.05, 0.1, 0.2]))
    seed = draw(st.integers(0, 2**32 - 1))
    return np.random.default_rng(seed).random(shape) < density


def clear_cells(grid: np.ndarray, radius: float) -> list[tuple[int, ...]]:
    """Cells whose centre has clearance >= radius (brute force)."""
    cells = np.argwhere(~grid)
    keep = point_clearances(grid, cells.astype(float)) >= radius
    return [tuple(int(v) for v in c) for c in cells[keep]]


@SETTINGS
@given(grids(), st.data())
def test_clearance_matches_a_numpy_brute_force(grid, data):
    n = data.draw(st.integers(1, 4))
    unit = st.floats(0, 1)
    path = np.array([[data.draw(unit) * s - 0.5 for s in grid.shape] for _ in range(n)])
    samples = 400
    exact = clearance(grid, path)
    brute = brute_clearance(grid, path, samples)
    step = max((np.linalg.norm(b - a) for a, b in zip(path[:-1], path[1:])), default=0.0) / samples
    assert exact <= brute + 1e-12
    assert brute - exact <= 0.5 * step + 1e-12
    assert clearance(OccupancyGrid(grid), path) == exact


def test_clearance_by_hand_and_outside():
    grid = np.zeros((9, 9), bool)
    grid[4, 4] = True
    assert clearance(grid, [[2.0, 2.0], [2.0, 6.0]]) == 1.5
    assert clearance(grid, [[4.0, 0.0], [4.0, 8.0]]) == 0.0
    assert clearance(grid, [[4.0, 4.0]]) == 0.0
    assert clearance(grid, [[-3.0, 2.0], [2.0, 2.0]]) == 0.0  # leaves the grid
    assert clearance(np.zeros((6, 6, 6), bool), [[2.5, 2.5, 2.5]]) == 3.0


@SETTINGS
@given(grids(), st.floats(0, 2.5))
def test_astar_with_radius_keeps_it(grid, radius):
    free = clear_cells(grid, radius)
    if len(free) < 2:
        return
    queries = [(free[0], free[-1]), (free[len(free) // 2], free[-1])]
    for (start, goal), many in zip(queries, astar_many(grid, *zip(*queries), radius=radius)):
        plan = astar(grid, start, goal, radius=radius)
        assert plan.status == many.status
        assert plan.status in ("found", "no_path")
        if plan.found:
            assert clearance(grid, plan.path) >= radius - TOL
            assert brute_clearance(grid, plan.path) >= radius - TOL
            assert plan.cost == pytest.approx(many.cost)


@SETTINGS
@given(grids(), st.floats(0, 2.5))
def test_pruning_and_the_bspline_keep_the_radius(grid, radius):
    free = clear_cells(grid, radius)
    if len(free) < 2:
        return
    plan = astar(grid, free[0], free[-1], radius=radius)
    if not plan.found:
        return
    pruned = prune_floyd(grid, plan.path, radius=radius)
    assert clearance(grid, pruned) >= radius - TOL
    assert np.array_equal(pruned[[0, -1]], plan.path[[0, -1]])
    s = bspline(grid, pruned, radius=radius, samples_per_segment=8)
    assert s.collision_free and not s.fallback
    assert clearance(grid, s.points) >= radius - TOL
    if radius > 0 and len(s.control_points) >= 4:
        # The continuous curve, not only its samples.
        assert point_clearances(grid, curve(s.control_points)).min() >= radius - TOL


@SETTINGS
@given(grids(ndim=2), st.floats(0, 2.5))
def test_method1_stages_keep_the_radius(grid, radius):
    free = clear_cells(grid, radius)
    if len(free) < 2:
        return
    result = improved_2d(grid, free[0], free[-1], radius=radius)
    base = traditional_2d(grid, free[0], free[-1], radius=radius)
    assert result.found == base.found
    if not result.found:
        return
    assert clearance(grid, base.raw) >= radius - TOL
    for stage in (result.raw, result.pruned, result.smooth.points):
        assert clearance(grid, stage) >= radius - TOL


def room_x3() -> np.ndarray:
    return np.kron(load_movingai(ROOM), np.ones((3, 3), dtype=bool)).astype(bool)


def room_queries(grid: np.ndarray, radius: float, count: int = 12) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    rng = np.random.default_rng(9)
    cells: list[tuple[int, int]] = []
    while len(cells) < 2 * count:
        c = (int(rng.integers(grid.shape[0])), int(rng.integers(grid.shape[1])))
        if not grid[c] and clearance(grid, [c]) >= radius:
            cells.append(c)
    return list(zip(cells[::2], cells[1::2]))


def test_issue_reproduction_room_64_x3_radius_1_5():
    grid = OccupancyGrid(room_x3())
    radius = 1.5
    found = 0
    for start, goal in room_queries(grid.to_numpy(), radius):
        plan = astar(grid, start, goal, radius=radius)
        assert plan.status in ("found", "no_path")
        if not plan.found:
            continue
        found += 1
        pruned = prune_floyd(grid, plan.path, radius=radius)
        smooth = bspline(grid, pruned, radius=radius)
        assert not smooth.fallback
        for stage in (plan.path, pruned, smooth.points):
            assert clearance(grid, stage) >= radius - TOL
        dense = curve(smooth.control_points, 50)
        assert min(clearance(grid, p[None, :]) for p in dense) >= radius - TOL
    assert found >= 10


@pytest.mark.parametrize("radius", [-1.0, math.nan, math.inf])
def test_bad_radius_names_it(radius):
    grid = np.zeros((8, 8), bool)
    for call in (
        lambda: astar(grid, (3, 3), (4, 4), radius=radius),
        lambda: astar_many(grid, [(3, 3)], [(4, 4)], radius=radius),
        lambda: improved_2d(grid, (3, 3), (4, 4), radius=radius),
    ):
        with pytest.raises(ValueError, match="^radius: must be a finite number >= 0"):
            call()
    with pytest.raises(TypeError, match="^radius"):
        astar(grid, (3, 3), (4, 4), radius="1")


def test_start_or_goal_too_close_names_it():
    grid = np.zeros((9, 9), bool)
    grid[4, 4] = True
    with pytest.raises(ValueError, match=r"^start: cell \(4, 5\) is closer than radius 1.5") as info:
        astar(grid, (4, 5), (1, 1), radius=1.5)
    assert "clearance is 0.5" in str(info.value)
    with pytest.raises(ValueError, match="^goal: cell"):
        astar(grid, (1, 1), (0, 4), radius=1.0)
    with pytest.raises(ValueError, match="^query 0: start: cell"):
        astar_many(grid, [(4, 5)], [(1, 1)], radius=1.5)
    with pytest.raises(ValueError, match="blocked"):
        astar(grid, (4, 4), (1, 1), radius=1.5)
    assert astar(grid, (1, 1), (7, 7), radius=1.5).found


def test_corner_cutting_with_a_radius_is_refused():
    grid = np.zeros((8, 8), bool)
    with pytest.raises(ValueError, match="^radius: needs corner_cutting=False"):
        astar(grid, (3, 3), (4, 4), radius=1.0, corner_cutting=True)
    with pytest.raises(ValueError, match="^radius: needs corner_cutting=False"):
        improved_2d(grid, (3, 3), (4, 4), radius=1.0, corner_cutting=True)
    assert astar(grid, (3, 3), (4, 4), radius=0.0, corner_cutting=True).found


def test_radius_study_keeps_the_radius_where_the_old_recipe_does_not_promise_it():
    from uavplan.experiments import method1

    room = np.kron(load_movingai(Path(__file__).parent / "data" / "room-64-64-8.map"), np.ones((3, 3), dtype=bool))
    table = method1.radius_study(room, radius=1.5, queries=6, seed=2)
    rows = {row[0]: row for row in table.rows}
    new = rows["radius=1.5"]
    assert new[1] == "6/6" and all(v >= 1.5 - 1e-9 for v in new[2:])
    old = rows["inflate(1.5) + line of sight"]
    assert old[2] >= 1.5 - 1e-9  # the raw grid path of the inflated grid keeps it; later stages need not
    with pytest.raises(ValueError, match="grid"):
        method1.radius_study(np.zeros((4, 4, 4), dtype=bool))
