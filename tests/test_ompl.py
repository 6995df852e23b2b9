"""uavplan.baselines.ompl_plan: OMPL's five sampling planners on uavplan's grids with uavplan's
exact collision tests (issue 13, part 3).

Every found path is checked here independently of the adapter: each segment by
uavplan.line_of_sight and by dense sampling against the blocked cells, its ends, and with a
radius its exact clearance. Budgets are iteration counts (reproducible on any machine), never
time limits, so no test depends on the machine's speed. The tests skip where ompl is missing,
except the one that simulates its absence.
"""
from __future__ import annotations

import doctest
import math
import subprocess
import sys

import numpy as np
import pytest
import uavplan
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pathcheck import point_clearances
from uavplan.maps import terrain
from uavplan.baselines import OMPL_PLANNERS, OmplResult, ompl_plan

PLANNERS = ("RRT", "RRTConnect", "RRTstar", "InformedRRTstar", "BITstar")


@pytest.fixture
def ompl():
    return pytest.importorskip("ompl")


def wall_with_gap():
    """A wall across x = 10 with a gap at the top: every path must climb to y >= 15."""
    grid = np.zeros((20, 20), dtype=bool)
    grid[10, :15] = True
    return grid, (2, 2), (17, 2)


def assert_collision_free(grid, path, start, goal, corner_cutting=False):
    occupancy = grid if isinstance(grid, uavplan.OccupancyGrid) else uavplan.OccupancyGrid(grid)
    grid = np.asarray(occupancy, dtype=bool)
    assert path.dtype == np.float64 and path.ndim == 2 and path.shape[1] == grid.ndim
    assert len(path) >= 2
    np.testing.assert_array_equal(path[0], start)
    np.testing.assert_array_equal(path[-1], goal)
    lo, hi = -0.5, np.array(grid.shape) - 0.5
    assert (path >= lo).all() and (path <= hi).all()
    for a, b in zip(path[:-1], path[1:]):
        assert uavplan.line_of_sight(occupancy, a, b, corner_cutting=corner_cutting), (a, b)
        # Independently: no sample of the segment lies inside a blocked cell (the cell whose
        # square contains it; samples on a boundary are skipped, the exact test covers them).
        t = np.linspace(0.0, 1.0, int(np.ceil(np.linalg.norm(b - a) * 20)) + 2)[:, None]
        pts = a + t * (b - a)
        inside = np.abs(pts - np.round(pts)) < 0.5 - 1e-9
        cells = np.round(pts[inside.all(axis=1)]).astype(int)
        assert not grid[tuple(cells.T)].any(), (a, b)


# --- each planner, 2D and 3D -------------------------------------------------------------------


@pytest.mark.parametrize("planner", PLANNERS)
def test_each_planner_on_a_2d_map(ompl, planner):
    grid, start, goal = wall_with_gap()
    r = ompl_plan(grid, start, goal, planner=planner, iterations=3000, time_limit_s=None, seed=1)
    assert isinstance(r, OmplResult)
    assert r.status == "found" and r.found and r.message == ""
    assert_collision_free(grid, r.path, start, goal)
    assert r.path[:, 1].max() > 14.5  # through the gap
    assert r.length == pytest.approx(uavplan.metrics.path_length(r.path))
    assert r.turning_angle_deg == pytest.approx(uavplan.metrics.turning_angle(r.path))
    # The shortest curve runs over the gap's corner (9.5, 14.5) ... (10.5, 14.5).
    shortest = math.dist((2, 2), (9.5, 14.5)) + 1.0 + math.dist((10.5, 14.5), (17, 2))
    assert r.length >= shortest - 1e-9
    assert (r.planner, r.seed, r.time_limit_s, r.iterations) == (planner, 1, None, 3000)
    assert r.ompl_status == "Exact solution" and not r.approximate and r.simplified
    assert 0 < r.iterations_run <= 3000 and r.elapsed_s > 0
    assert 0 <= r.min_clearance == pytest.approx(uavplan.clearance(grid, r.path))
    assert not r.path.flags.writeable


@pytest.mark.parametrize("planner", PLANNERS)
def test_each_planner_on_a_small_3d_terrain(ompl, planner):
    size = 40
    grid = terrain.paper_3d(3, size=size)
    q = terrain.paper_3d_queries(size)
    r = ompl_plan(grid, q.start, q.goal, planner=planner, iterations=1500, time_limit_s=None)
    assert r.found, r.message
    assert_collision_free(grid, r.path, q.start, q.goal)
    assert r.length >= math.dist(q.start, q.goal) - 1e-9


@pytest.mark.parametrize("planner", PLANNERS)
def test_without_simplification_the_raw_path_is_collision_free(ompl, planner):
    grid, start, goal = wall_with_gap()
    r = ompl_plan(grid, start, goal, planner=planner, iterations=3000, time_limit_s=None, simplify=False)
    assert r.found and not r.simplified and r.simplify_s == 0.0
    assert_collision_free(grid, r.path, start, goal)


def test_simplification_shortens_the_path(ompl):
    grid, start, goal = wall_with_gap()
    options = {"planner": "RRT", "iterations": 3000, "time_limit_s": None, "seed": 4}
    raw, simplified = ompl_plan(grid, start, goal, simplify=False, **options), ompl_plan(grid, start, goal, **options)
    assert simplified.length <= raw.length + 1e-9


def test_first_solution_stops_the_optimising_planners_early(ompl):
    grid, start, goal = wall_with_gap()
    for planner in ("RRTstar", "InformedRRTstar", "BITstar"):
        full = ompl_plan(grid, start, goal, planner=planner, iterations=2000, time_limit_s=None)
        first = ompl_plan(grid, start, goal, planner=planner, iterations=2000, time_limit_s=None, first_solution=True)
        assert full.found and full.stopped_by == "iterations" and full.iterations_run == 2000
        assert first.found and first.stopped_by == "solution" and first.iterations_run < 2000, planner
        assert_collision_free(grid, first.path, start, goal)


def test_a_time_limit_is_a_budget_too(ompl):
    grid, start, goal = wall_with_gap()
    r = ompl_plan(grid, start, goal, planner="RRTstar", time_limit_s=0.05)
    assert r.time_limit_s == 0.05 and r.iterations is None and r.stopped_by == "time_limit"
    if r.found:  # however slow the machine, a found path is collision-free
        assert_collision_free(grid, r.path, start, goal)


# --- corner rule and radius --------------------------------------------------------------------


def corner_gap():
    """Two quadrants of free cells, x, y <= 4 and x, y >= 5, that meet only at the corner point
    (4.5, 4.5) between the blocked cells (4, 5) and (5, 4)."""
    grid = np.ones((10, 10), dtype=bool)
    grid[:5, :5] = False
    grid[5:, 5:] = False
    return grid, (1, 2), (8, 8)


def test_corner_rule_decides_no_path_or_a_budget(ompl):
    grid, start, goal = corner_gap()
    assert uavplan.astar(grid, start, goal).status == "no_path"
    assert uavplan.astar(grid, start, goal, corner_cutting=True).found
    strict = ompl_plan(grid, start, goal, planner="RRTConnect", iterations=300, time_limit_s=None)
    assert strict.status == "no_path" and "is not reachable" in strict.message
    # With corner cutting the corner point is free, but it is a way of zero width (start, goal
    # and corner are not collinear, so no straight move of the planners hits it): the goal is
    # reachable by uavplan's rule, so the run is a spent budget, not a proof of no path.
    assert uavplan.line_of_sight(grid, (4.0, 4.0), (5.0, 5.0), corner_cutting=True)
    cut = ompl_plan(grid, start, goal, planner="RRT", iterations=300, time_limit_s=None, corner_cutting=True)
    assert cut.status == "budget_exhausted"
    assert "only edges and corners of blocked cells join" in cut.message


def test_corner_cutting_frees_the_edges_between_blocked_cells(ompl):
    # A wall two cells thick: with corner cutting the seam y = 4.5 between its rows is free
    # (uavplan.line_of_sight's rule), so a failure there is never "no_path".
    grid = np.zeros((10, 10), dtype=bool)
    grid[4:6, :] = True
    assert uavplan.line_of_sight(grid, (2.0, 4.5), (7.0, 4.5), corner_cutting=True)
    r = ompl_plan(grid, (1, 1), (8, 1), planner="RRTConnect", iterations=200, time_limit_s=None, corner_cutting=True)
    assert r.status == "budget_exhausted" and "zero width" in r.message
    strict = ompl_plan(grid, (1, 1), (8, 1), planner="RRTConnect", iterations=200, time_limit_s=None)
    assert strict.status == "no_path"


@pytest.mark.parametrize("planner", PLANNERS)
def test_corner_cutting_paths_pass_the_weaker_test(ompl, planner):
    grid, start, goal = wall_with_gap()
    r = ompl_plan(grid, start, goal, planner=planner, iterations=3000, time_limit_s=None, corner_cutting=True)
    assert r.found
    assert_collision_free(grid, r.path, start, goal, corner_cutting=True)


@pytest.mark.parametrize("planner", PLANNERS)
def test_radius_keeps_the_clearance(ompl, planner):
    grid, start, goal = wall_with_gap()
    radius = 0.75
    r = ompl_plan(grid, start, goal, planner=planner, iterations=4000, time_limit_s=None, radius=radius)
    assert r.found, r.message
    assert_collision_free(grid, r.path, start, goal)
    assert uavplan.clearance(grid, r.path) >= radius - 1e-9
    assert r.min_clearance >= radius - 1e-9
    # Dense sampling with exact point distances (pathcheck) agrees.
    t = np.linspace(0, 1, 200)[:, None]
    pts = np.concatenate([a + t * (b - a) for a, b in zip(r.path[:-1], r.path[1:])])
    assert point_clearances(grid, pts).min() >= radius - 1e-9


def test_radius_too_large_for_the_gap_is_not_found(ompl):
    grid = np.zeros((30, 30), dtype=bool)
    grid[15, :26] = True  # the gap y = 26..29 is 4 cells wide: radius 3 cannot pass
    start, goal = (5, 5), (25, 5)
    r = ompl_plan(grid, start, goal, planner="RRTConnect", iterations=300, time_limit_s=None, radius=3.0, seed=2)
    assert r.status == "budget_exhausted" and not r.found
    assert r.path.shape == (0, 2) and math.isnan(r.length) and math.isnan(r.min_clearance)
    assert "iterations=300 ran out" in r.message and "radius 3.0 may block it" in r.message


# --- statuses ----------------------------------------------------------------------------------


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    shape=st.sampled_from([(8, 8), (12, 7), (5, 6, 4)]),
    density=st.floats(0.0, 0.45),
    seed=st.integers(0, 2**16),
    planner=st.sampled_from(PLANNERS),
    corner_cutting=st.booleans(),
)
def test_status_agrees_with_a_grid_search_on_random_grids(ompl, shape, density, seed, planner, corner_cutting):
    # Property: a found path is collision-free from start to goal; "no_path" only where a grid
    # search without corner cutting cannot reach the goal (never with corner cutting); a goal
    # that grid search reaches is never "no_path".
    rng = np.random.default_rng(seed)
    grid = rng.random(shape) < density
    start, goal = (0,) * len(shape), tuple(n - 1 for n in shape)
    grid[start] = grid[goal] = False
    r = ompl_plan(grid, start, goal, planner=planner, iterations=400, time_limit_s=None, seed=seed,
                  corner_cutting=corner_cutting)
    reachable = uavplan.astar(grid, start, goal).found
    if r.found:
        assert_collision_free(grid, r.path, start, goal, corner_cutting=corner_cutting)
        assert reachable or corner_cutting
    elif r.status == "no_path":
        assert not reachable and not corner_cutting and "not reachable" in r.message
    else:
        assert r.status == "budget_exhausted" and (reachable or corner_cutting)


def test_threshold_and_unknown_coerce_an_array(ompl):
    grid, start, goal = wall_with_gap()
    values = np.where(grid, 0.9, 0.2)
    values[0, 19] = np.nan
    r = ompl_plan(values, start, goal, threshold=0.5, unknown="free", iterations=2000, time_limit_s=None)
    assert r.found
    assert_collision_free(grid, r.path, start, goal)
    with pytest.raises(ValueError, match="threshold"):
        ompl_plan(uavplan.OccupancyGrid(grid), start, goal, threshold=0.5)


def test_an_unreachable_goal_is_no_path(ompl):
    grid, start, goal = wall_with_gap()
    grid[10, :] = True
    r = ompl_plan(grid, start, goal, planner="RRTstar", iterations=500, time_limit_s=None)
    assert r.status == "no_path" and r.path.shape == (0, 2)
    assert "is not reachable" in r.message and r.approximate and r.ompl_status == "Approximate solution"


def test_a_small_budget_is_budget_exhausted(ompl):
    grid, start, goal = wall_with_gap()
    r = ompl_plan(grid, start, goal, planner="RRT", iterations=3, time_limit_s=None)
    assert r.status == "budget_exhausted" and r.stopped_by == "iterations" and r.iterations_run == 3
    assert r.message.startswith("iterations=3 ran out") and "reachable" in r.message


def test_start_equals_goal(ompl):
    grid, start, _ = wall_with_gap()
    r = ompl_plan(grid, start, start)
    assert r.found and r.path.tolist() == [list(map(float, start))] and r.length == 0.0


def test_a_colliding_path_is_never_returned(ompl, monkeypatch):
    # Plan with a motion validator that accepts every move: OMPL returns a path through the
    # wall, and the adapter's own final check must refuse it.
    import uavplan.baselines.ompl as module

    monkeypatch.setattr(module, "_collision_tests", lambda g, c, r: (lambda p: True, lambda p, q: True))
    grid, start, goal = wall_with_gap()
    r = ompl_plan(grid, start, goal, planner="RRTConnect", iterations=100, time_limit_s=None, simplify=False)
    assert r.status == "no_path" and r.path.shape == (0, 2) and math.isnan(r.length)
    assert "fails uavplan's check" in r.message and "collides" in r.message


# --- reproducibility ---------------------------------------------------------------------------


@pytest.mark.parametrize("planner", PLANNERS)
def test_same_seed_and_iterations_repeat_exactly(ompl, planner):
    grid, start, goal = wall_with_gap()
    options = {"planner": planner, "iterations": 800, "time_limit_s": None}
    a = ompl_plan(grid, start, goal, seed=5, **options)
    b = ompl_plan(grid, start, goal, seed=5, **options)
    assert a.found and b.found
    np.testing.assert_array_equal(a.path, b.path)
    assert a.iterations_run == b.iterations_run
    others = [ompl_plan(grid, start, goal, seed=s, **options).path for s in (6, 7)]
    assert any(p.shape != a.path.shape or not np.array_equal(p, a.path) for p in others)


def test_a_fresh_interpreter_repeats_the_run(ompl):
    code = (
        "import numpy as np; from uavplan.baselines import ompl_plan\n"
        "g = np.zeros((20, 20), bool); g[10, :15] = True\n"
        "r = ompl_plan(g, (2, 2), (17, 2), planner='RRTstar', iterations=500, time_limit_s=None, seed=9)\n"
        "print(repr(r.path.tolist()))"
    )
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True) for _ in range(2)]
    grid, start, goal = wall_with_gap()
    here = ompl_plan(grid, start, goal, planner="RRTstar", iterations=500, time_limit_s=None, seed=9)
    assert runs[0].stdout == runs[1].stdout == repr(here.path.tolist()) + "\n"
    assert "nanobind: leaked" not in runs[0].stderr and "Random number" not in runs[0].stderr


def test_ompl_log_is_silenced_and_restored(ompl, capfd):
    from ompl import util as ou

    grid, start, goal = wall_with_gap()
    handler = ou.getOutputHandler()
    ompl_plan(grid, start, goal, iterations=500, time_limit_s=None)
    ompl_plan(grid, start, goal, iterations=500, time_limit_s=None, seed=3)
    out, err = capfd.readouterr()
    assert out == "" and err == ""
    assert type(ou.getOutputHandler()) is type(handler)


# --- the paper's 500^3 maps --------------------------------------------------------------------


@pytest.fixture(scope="module", params=terrain.MAPS)
def paper_map(request):
    return terrain.paper_3d(request.param)


@pytest.mark.parametrize("planner", PLANNERS)
def test_each_planner_on_the_paper_maps_between_the_table_8_points(ompl, paper_map, planner):
    # The first solution (a budget in iterations, so the outcome does not depend on the
    # machine); benchmarks/ompl_paper3d.py records the times.
    grid = paper_map
    q = terrain.paper_3d_queries(terrain.PAPER_SIZE)
    r = ompl_plan(grid, q.start, q.goal, planner=planner, iterations=3000, time_limit_s=None, first_solution=True)
    assert r.found, r.message
    assert_collision_free(grid, r.path, q.start, q.goal)
    assert r.length >= math.dist(q.start, q.goal) - 1e-9


# --- errors ------------------------------------------------------------------------------------


def test_unknown_planner_lists_the_accepted_names(ompl):
    grid, start, goal = wall_with_gap()
    with pytest.raises(ValueError, match="planner: unknown name 'PRM'; accepted: RRT, RRTConnect, RRTstar, "
                                         "InformedRRTstar, BITstar"):
        ompl_plan(grid, start, goal, planner="PRM")
    with pytest.raises(TypeError, match="planner: expected one of RRT, .*got int"):
        ompl_plan(grid, start, goal, planner=3)
    assert OMPL_PLANNERS == PLANNERS


@pytest.mark.parametrize(
    "start, goal, error, match",
    [
        ((10, 3), (17, 2), ValueError, r"start: cell \[10, 3\] is blocked"),
        ((2, 2), (20, 2), IndexError, r"goal: x must be in 0\.\.19, got 20"),
        ((2.0, 2), (17, 2), TypeError, "start: coordinates must be integers"),
        ((2, 2, 0), (17, 2), ValueError, "start: expected 2 coordinates for a 2D grid"),
    ],
)
def test_bad_start_and_goal_as_astar(ompl, start, goal, error, match):
    grid, _, _ = wall_with_gap()
    with pytest.raises(error, match=match):
        ompl_plan(grid, start, goal)
    with pytest.raises(error, match=match):
        uavplan.astar(grid, start, goal)


@pytest.mark.parametrize(
    "options, error, match",
    [
        ({"time_limit_s": None}, ValueError, "need a budget"),
        ({"time_limit_s": 0}, ValueError, "time_limit_s: expected a finite number > 0"),
        ({"time_limit_s": math.inf}, ValueError, "time_limit_s: expected a finite number > 0"),
        ({"iterations": 0}, ValueError, "iterations: must be an integer >= 1"),
        ({"iterations": 2.5}, TypeError, "iterations: expected an integer"),
        ({"seed": -1}, ValueError, "seed: must be an integer from 0 to 4294967294"),
        ({"seed": 2**32 - 1}, ValueError, "seed: must be an integer from 0"),
        ({"simplify": 1}, TypeError, "simplify: expected True or False"),
        ({"radius": -1.0}, ValueError, "radius: must be a finite number >= 0"),
        ({"radius": 0.5, "corner_cutting": True}, ValueError, "radius: needs corner_cutting=False"),
        ({"radius": 2.6}, ValueError, r"start: cell \(2, 2\) is closer than radius 2.6"),
    ],
)
def test_bad_options(ompl, options, error, match):
    grid, start, goal = wall_with_gap()
    with pytest.raises(error, match=match):
        ompl_plan(grid, start, goal, **options)


def test_bad_grid(ompl):
    with pytest.raises(ValueError, match="grid: must be 2D"):
        ompl_plan(np.zeros(5), (0,), (4,))


def test_missing_ompl_names_the_extra(monkeypatch):
    for name in ("ompl", "ompl.base", "ompl.geometric", "ompl.util"):
        monkeypatch.setitem(sys.modules, name, None)
    grid, start, goal = wall_with_gap()
    with pytest.raises(ModuleNotFoundError, match=r"pip install 'uavplan\[ompl\]'") as info:
        ompl_plan(grid, start, goal)
    assert info.value.name == "ompl"


def test_the_package_imports_without_ompl():
    code = (
        "import sys; sys.modules['ompl'] = None\n"
        "import uavplan.baselines as b; print(b.ompl_plan.__name__, 'ompl' in [m for m in sys.modules if sys.modules[m]])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["ompl_plan", "False"]


def test_the_docstring_example_runs(ompl):
    import uavplan.baselines.ompl as module

    result = doctest.testmod(module, raise_on_error=False, verbose=False)
    assert result.attempted > 0 and result.failed == 0


def test_ompl_1x_is_refused_with_the_extra(ompl, monkeypatch):
    import uavplan.baselines.ompl as module

    monkeypatch.setattr(module.metadata, "version", lambda name: "1.7.0")
    grid, start, goal = wall_with_gap()
    with pytest.raises(ImportError, match=r"needs ompl 2.0 or later, found 1.7.0: pip install 'uavplan\[ompl\]'"):
        ompl_plan(grid, start, goal)


@pytest.mark.parametrize("cap", [0.0, 0.3, 1.0, 2.5, 10.0])
def test_capped_clearance_is_the_clearance_or_the_cap(cap):
    # The motion validator's radius test: _core.clearance with a cap is min(clearance, cap).
    from uavplan import _core

    rng = np.random.default_rng(0)
    grid = uavplan.OccupancyGrid(rng.random((12, 9, 5)) < 0.1)
    for _ in range(20):
        path = rng.uniform(-0.5, 4.5, size=(3, 3))
        assert _core.clearance(grid, path, cap) == pytest.approx(min(_core.clearance(grid, path), cap), abs=1e-12)
    with pytest.raises(ValueError, match="cap: must be a number >= 0"):
        _core.clearance(grid, path, -1.0)


def test_an_exception_in_a_check_propagates_and_restores_the_log(ompl, monkeypatch):
    # Ctrl-C during a run raises KeyboardInterrupt inside the next collision check: it must
    # come out of OMPL, leave OMPL's log handler restored, and the next run must work.
    import uavplan.baselines.ompl as module
    from ompl import util as ou

    real_tests = module._collision_tests
    calls = {"n": 0}

    def interrupted(g, c, r):
        valid, moves = real_tests(g, c, r)

        def check(p, q):
            calls["n"] += 1
            if calls["n"] == 20:
                raise KeyboardInterrupt
            return moves(p, q)

        return valid, check

    handler = type(ou.getOutputHandler())
    monkeypatch.setattr(module, "_collision_tests", interrupted)
    grid, start, goal = wall_with_gap()
    with pytest.raises(KeyboardInterrupt):
        ompl_plan(grid, start, goal, planner="RRTstar", time_limit_s=30.0)
    assert type(ou.getOutputHandler()) is handler
    monkeypatch.undo()
    assert ompl_plan(grid, start, goal, iterations=2000, time_limit_s=None).found
