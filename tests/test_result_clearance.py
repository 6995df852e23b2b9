"""Every planner's result reports ``min_clearance``, the exact clearance of its returned path from
the true obstacles and the border, and a failed A* says why in ``message`` (issue 9).

``min_clearance`` is checked against :func:`uavplan.clearance` and against an independent NumPy
brute force (exact point-to-square distances on a dense sampling, an upper bound within half a
sampling step), and against the radius each result was asked to keep.
"""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pathcheck import brute_clearance
from uavplan import astar, astar_many, clearance
from uavplan.methods import improved_2d, traditional_2d
from uavplan.methods.fusion import (
    FusionConfig,
    global_plan,
    polyline_stages,
    run_fusion,
    segment_clearances,
)
from uavplan.methods.terrain_3d import aco, astar_adaptive, mission_3d, plan_3d, rrt

SETTINGS = settings(deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow])
TOL = 1e-9


def roomy(grid: np.ndarray, radius: float) -> list[tuple[int, ...]]:
    """Free cells whose centre keeps ``radius`` (with a margin away from ties)."""
    cells = np.argwhere(~grid)
    keep = [c for c in cells if brute_clearance(grid, c[None, :].astype(float)) >= radius + 1e-6]
    return [tuple(int(v) for v in c) for c in keep]


def check(result, grid: np.ndarray, radius: float) -> None:
    """``min_clearance`` is the exact clearance of ``path``, at least ``radius``, and a brute
    force of it agrees to within half a sampling step."""
    if not result.found:
        assert math.isnan(result.min_clearance) or len(result.path) > 0
        return
    exact = clearance(grid, result.path)
    assert result.min_clearance == exact
    assert exact >= radius - TOL
    brute = brute_clearance(grid, result.path, samples=200)
    step = np.linalg.norm(np.diff(np.asarray(result.path, float), axis=0), axis=1).max(initial=0.0) / 200
    assert exact - TOL <= brute <= exact + step / 2 + 1e-6


@SETTINGS
@given(st.integers(0, 2**32 - 1), st.sampled_from([0.0, 0.05, 0.15, 0.25]), st.sampled_from([0.0, 0.7, 1.5]))
def test_2d_results_report_their_exact_clearance(seed, density, radius):
    grid = np.random.default_rng(seed).random((14, 12)) < density
    cells = roomy(grid, radius)
    if len(cells) < 2:
        return
    start, goal = cells[0], cells[-1]
    results = [
        astar(grid, start, goal, radius=radius),
        *astar_many(grid, [start, goal], [goal, start], radius=radius),
        improved_2d(grid, start, goal, radius=radius),
        traditional_2d(grid, start, goal, radius=radius),
    ]
    for r in results:
        check(r, grid, radius)
    method = results[3]
    if method.found:
        # The search inside keeps its own (raw path) clearance, measured on the true obstacles too.
        check(method.search, grid, radius)


@pytest.mark.parametrize("radius", [0.0, 1.0])
def test_3d_results_report_their_exact_clearance(radius):
    grid = np.zeros((12, 12, 8), bool)
    grid[3:9, 5:7, :5] = True
    grid[:, :, 0] = True
    start, goal = (2, 2, 3), (9, 9, 3)
    results = [
        astar_adaptive(grid, start, goal, radius=radius),
        rrt(grid, start, goal, step=2.0, max_samples=3000, seed=1, radius=radius),
        aco(grid, start, goal, ants=8, iterations=8, seed=1, radius=radius),
        plan_3d(grid, start, goal, radius=radius),
        mission_3d(grid, [start, (9, 2, 4), goal], radius=radius),
    ]
    assert all(r.found for r in results)
    for r in results:
        check(r, grid, radius)


@pytest.mark.parametrize("radius", [0.0, 1.2])
def test_the_fusion_reports_its_exact_static_clearance(radius):
    grid = np.zeros((30, 30), bool)
    grid[8:22, 14:16] = True
    config = FusionConfig(radius=radius)
    plan = global_plan(grid, (3, 3), (26, 26), config)
    flight = run_fusion(grid, (3, 3), (26, 26), 2, seed=3, config=config)
    for r in (plan, flight):
        check(r, grid, radius)
    if radius > 0:
        assert flight.min_clearance == pytest.approx(flight.min_clearance_cells, abs=1e-9)
    assert flight.min_clearance_moving == flight.min_clearance_obstacles.min()


def test_min_clearance_travels_with_a_pickled_result():
    grid = np.zeros((20, 20), bool)
    grid[5:15, 10] = True
    r = improved_2d(grid, (2, 2), (17, 17), radius=1.0)
    back = pickle.loads(pickle.dumps(r))
    assert back.min_clearance == r.min_clearance == clearance(grid, r.path)
    assert back.search.min_clearance == clearance(grid, r.search.path)


def test_an_empty_path_has_no_clearance():
    grid = np.zeros((10, 10), bool)
    grid[:, 5] = True
    assert math.isnan(astar(grid, (1, 1), (8, 8)).min_clearance)


def wall_with_gap(gap: int) -> np.ndarray:
    grid = np.zeros((20, 20), bool)
    grid[:, 10] = True
    grid[9 : 9 + gap, 10] = False
    return grid


def test_the_message_says_the_radius_blocked_it():
    grid = wall_with_gap(2)
    assert astar(grid, (2, 2), (17, 17)).found
    r = astar(grid, (2, 2), (17, 17), radius=1.5)
    assert r.status == "no_path"
    assert r.message.startswith("radius=1.5 blocked it: the goal (17, 17) is reachable at radius 0")
    [many] = astar_many(grid, [(2, 2)], [(17, 17)], radius=1.5)
    assert many.message == r.message


def test_the_message_says_when_no_radius_would_help():
    grid = wall_with_gap(0)
    assert astar(grid, (2, 2), (17, 17)).message == "the goal (17, 17) is not reachable from the start (2, 2)"
    assert astar(grid, (2, 2), (17, 17), radius=1.0).message.endswith("even at radius 0")
    assert astar(grid, (2, 2), (17, 17), max_expansions=3).message == "max_expansions=3 ran out after 3 expansions"
    assert astar(wall_with_gap(2), (2, 2), (17, 17)).message == ""


def test_the_polyline_stages_keep_a_radius_and_refuse_a_path_that_does_not():
    grid = np.zeros((30, 30), bool)
    grid[10:20, 15] = True
    plan = astar(grid, (3, 3), (26, 26), radius=1.5)
    for stage in polyline_stages(grid, plan.path, radius=1.5):
        assert clearance(grid, stage) >= 1.5 - TOL
    close = astar(grid, (3, 3), (26, 26)).path
    with pytest.raises(ValueError, match="radius"):
        polyline_stages(grid, close, radius=1.5)
    with pytest.raises(ValueError, match="radius"):
        polyline_stages(grid, plan.path, radius=-1.0)


def test_the_fusion_helpers_read_grids_like_the_planners():
    ros = np.zeros((20, 20), np.int8)
    ros[5:15, 10] = 100
    ros[0, :] = -1
    path = np.array([[2.0, 2.0], [17.0, 3.0]])
    by_threshold = segment_clearances(ros, path, threshold=50, unknown="free")
    assert by_threshold == pytest.approx(segment_clearances(ros >= 50, path))
    assert segment_clearances(ros, path, threshold=50, unknown="blocked")[0] == pytest.approx(1.5)
    with pytest.raises(ValueError, match="unknown"):
        segment_clearances(ros, path, threshold=50, unknown="maybe")
