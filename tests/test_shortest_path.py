"""uavplan.shortest_path: jump-point search and A* against an independent Dijkstra, on random
and jump-stressing grids under both corner rules, on the MovingAI benchmarks, with a radius, and
its errors."""

import math
import warnings

import numpy as np
import pytest
import uavplan
from hypothesis import HealthCheck, given, note, settings
from hypothesis import strategies as st
from pathcheck import grid_path_problem, path_cost, reference_cost
from test_movingai import (
    BENCH_2D,
    BENCH_3D,
    OLD_GENERATION,
    REFERENCE_SAMPLE,
    SMALL_2D,
    evenly_spaced,
    load_2d,
    published_tolerance,
    result_problem,
)
from uavplan.maps import load_movingai, load_movingai_scenarios

# As in test_properties: hypothesis's failure report imports libcst, which warns on import.
with warnings.catch_warnings():
    warnings.filterwarnings("ignore", "mypy_extensions.TypedDict", DeprecationWarning)
    try:
        import libcst  # noqa: F401
    except ImportError:
        pass

SETTINGS = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
# Widths around the 64-bit words of the bit tables, the 62-cell rounds of a 3D scan and the
# 55-cell rounds of a 2D one (one unaligned load reads 57 cells).
WIDTHS = [1, 2, 3, 54, 55, 56, 57, 58, 61, 62, 63, 64, 65, 66, 110, 111, 112, 126, 127, 128, 130]


@st.composite
def random_grids(draw):
    """0-45 % obstacles, one side drawn around word sizes, either orientation."""
    long = draw(st.sampled_from(WIDTHS) | st.integers(1, 140))
    short = draw(st.integers(1, 16))
    shape = (long, short) if draw(st.booleans()) else (short, long)
    percent = draw(st.integers(0, 45))
    seed = draw(st.integers(0, 2**32 - 1))
    return np.random.default_rng(seed).random(shape) < percent / 100


@st.composite
def stress_grids(draw):
    """Grids built to stress jumping: corridors between walls with random gaps, checkerboards
    with holes, walls with single-cell gaps; either orientation."""
    kind = draw(st.sampled_from(["corridors", "checkerboard", "gaps"]))
    nx = draw(st.sampled_from(WIDTHS))
    ny = draw(st.integers(1, 20))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    grid = np.zeros((nx, ny), dtype=bool)
    if kind == "corridors":
        grid[:, 1::2] = True
        for y in range(1, ny, 2):
            grid[rng.integers(0, nx, size=max(1, nx // 40)), y] = False
    elif kind == "checkerboard":
        x, y = np.indices((nx, ny))
        grid = (x + y) % 2 == 0
        grid[rng.random((nx, ny)) < 0.1] = False
    else:
        for x in range(2, nx, draw(st.integers(2, 9))):
            grid[x, :] = True
            grid[x, rng.integers(0, ny)] = False
    return grid if draw(st.booleans()) else grid.T.copy()


# 3D sides around the 62-cell rounds of a scan and the 8-cell bricks of the search pages.
SIDES_3D = [1, 2, 3, 7, 8, 9, 61, 63, 65, 67]


@st.composite
def random_grids_3d(draw):
    """0-45 % obstacles; usually small in every direction (every local pattern of obstacles),
    sometimes long along one axis (across scan words)."""
    shape = [draw(st.integers(1, 9)) for _ in range(3)]
    if draw(st.booleans()):
        shape[draw(st.integers(0, 2))] = draw(st.sampled_from(SIDES_3D))
    percent = draw(st.integers(0, 45))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    return rng.random(tuple(shape)) < percent / 100


@st.composite
def stress_grids_3d(draw):
    """3D grids built to stress jumping: long corridors along an axis or a diagonal between
    walls with single-cell gaps, checkerboard layers with holes, and slabs with single-cell
    holes; odd sizes."""
    kind = draw(st.sampled_from(["corridors", "diagonal", "checkerboard", "slabs"]))
    axis = draw(st.integers(0, 2))
    shape = [draw(st.integers(2, 8)) for _ in range(3)]
    shape[axis] = draw(st.sampled_from(SIDES_3D[3:]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    x = np.indices(shape)
    others = [x[k] for k in range(3) if k != axis]
    if kind == "corridors":
        grid = (others[0] % 2 == 1) | (others[1] % 2 == 1)
    elif kind == "diagonal":
        grid = (x[axis] + others[0]) % 3 == 0
    elif kind == "checkerboard":
        grid = (x[0] + x[1] + x[2]) % 2 == 0
    else:
        grid = x[axis] % draw(st.integers(2, 9)) == 1
    grid &= rng.random(shape) >= draw(st.sampled_from([0.02, 0.1, 0.3]))
    return grid


def ends(draw, grid):
    """A start and goal cell: usually free, sometimes anything (blocked ends must error)."""
    free = np.argwhere(~grid)
    if len(free) == 0 or draw(st.integers(0, 9)) == 0:
        pick = st.tuples(*(st.integers(0, n - 1) for n in grid.shape))
        return draw(pick), draw(pick)
    i, j = draw(st.integers(0, len(free) - 1)), draw(st.integers(0, len(free) - 1))
    return tuple(map(int, free[i])), tuple(map(int, free[j]))


def check_against_dijkstra(grid, start, goal, corner_cutting, algorithm):
    note(f"grid {grid.shape} {start} -> {goal} cc={corner_cutting} {algorithm}")
    try:
        want = uavplan.astar(grid, start, goal, corner_cutting=corner_cutting)
    except ValueError as e:
        with pytest.raises(ValueError) as got:
            uavplan.shortest_path(grid, start, goal, corner_cutting=corner_cutting, algorithm=algorithm)
        assert str(got.value) == str(e)
        return
    r = uavplan.shortest_path(grid, start, goal, corner_cutting=corner_cutting, algorithm=algorithm)
    assert r.algorithm == algorithm
    assert r.status == want.status
    expected = reference_cost(grid, start, goal, corner_cutting)
    if math.isinf(expected):
        assert r.status == "no_path" and len(r.path) == 0 and r.cost == math.inf
        assert "not reachable" in r.message
        return
    assert r.found and abs(r.cost - expected) <= 1e-9
    assert grid_path_problem(grid, r.path, start, goal, corner_cutting) is None
    assert abs(path_cost(r.path) - r.cost) <= 1e-9
    if algorithm == "jps":
        jumps = {tuple(p) for p in r.jump_points}
        assert jumps <= {tuple(p) for p in r.path}
        assert tuple(r.jump_points[0]) == start and tuple(r.jump_points[-1]) == goal
        # Consecutive jump points lie on one straight or diagonal line (a jump point handled in
        # place during a diagonal jump is listed with the turn before it).
        steps = np.abs(np.diff(r.jump_points, axis=0))
        assert all(len(set(d[d > 0])) <= 1 for d in steps)


@SETTINGS
@given(data=st.data(), corner_cutting=st.booleans(), algorithm=st.sampled_from(["jps", "astar"]))
def test_random_grids_match_dijkstra(data, corner_cutting, algorithm):
    grid = data.draw(random_grids())
    start, goal = ends(data.draw, grid)
    check_against_dijkstra(grid, start, goal, corner_cutting, algorithm)


@SETTINGS
@given(data=st.data(), corner_cutting=st.booleans())
def test_stress_grids_match_dijkstra(data, corner_cutting):
    grid = data.draw(stress_grids())
    start, goal = ends(data.draw, grid)
    check_against_dijkstra(grid, start, goal, corner_cutting, "jps")


@SETTINGS
@given(data=st.data(), corner_cutting=st.booleans())
def test_queries_in_turn_on_one_grid_match_dijkstra(data, corner_cutting):
    """Several queries on one OccupancyGrid, long and trivial in turn, each as on a fresh grid: the
    search memory kept between them (stamped node records, the open list's buckets) leaves nothing
    behind."""
    blocked = data.draw(random_grids())
    free = np.argwhere(~blocked)
    if len(free) == 0:
        return
    grid = uavplan.OccupancyGrid(blocked)
    pick = st.integers(0, len(free) - 1)
    for _ in range(4):
        start, goal = (tuple(map(int, free[data.draw(pick)])) for _ in range(2))
        for s, g in [(start, goal), (goal, goal), (start, start)]:
            r = uavplan.shortest_path(grid, s, g, corner_cutting=corner_cutting)
            expected = reference_cost(blocked, s, g, corner_cutting)
            assert r.cost == expected if math.isinf(expected) else abs(r.cost - expected) <= 1e-9
            if r.found:
                assert grid_path_problem(blocked, r.path, s, g, corner_cutting) is None


def test_auto_tries_astar_first_on_a_large_grid_without_bit_tables():
    """A short query on a large fresh grid is A*'s (no bit tables built, the cost of what it
    explores); one A* cannot finish within its budget builds them and runs JPS; once they are
    built, JPS answers every query. The costs are A*'s throughout."""
    blocked = np.zeros((2048, 2048), dtype=bool)
    blocked[1000, :2040] = True
    grid = uavplan.OccupancyGrid(blocked)
    short = uavplan.shortest_path(grid, (5, 5), (10, 10))
    assert short.algorithm == "astar" and short.jump_points is None
    assert short.cost == pytest.approx(5 * math.sqrt(2), abs=1e-12)
    capped = uavplan.shortest_path(grid, (0, 0), (2047, 0), max_expansions=50)
    assert (capped.algorithm, capped.status) == ("astar", "budget_exhausted")
    long = uavplan.shortest_path(grid, (0, 0), (2047, 0))
    want = uavplan.astar(grid, (0, 0), (2047, 0))
    assert long.algorithm == "jps" and long.cost == pytest.approx(want.cost, abs=1e-9)
    again = uavplan.shortest_path(grid, (5, 5), (10, 10))
    assert again.algorithm == "jps" and again.cost == pytest.approx(short.cost, abs=1e-12)


@SETTINGS
@given(data=st.data(), algorithm=st.sampled_from(["jps", "astar"]))
def test_random_3d_grids_match_dijkstra(data, algorithm):
    grid = data.draw(random_grids_3d())
    start, goal = ends(data.draw, grid)
    check_against_dijkstra(grid, start, goal, False, algorithm)


@SETTINGS
@given(data=st.data())
def test_stress_3d_grids_match_dijkstra(data):
    grid = data.draw(stress_grids_3d())
    start, goal = ends(data.draw, grid)
    check_against_dijkstra(grid, start, goal, False, "jps")


def test_3d_corner_cutting_runs_astar_and_jps_refuses_it():
    grid = np.zeros((4, 5, 6), dtype=bool)
    grid[1, 1, 1] = True
    r = uavplan.shortest_path(grid, (0, 0, 0), (3, 4, 5), corner_cutting=True)
    assert (r.algorithm, r.jump_points) == ("astar", None)
    assert r.cost == pytest.approx(reference_cost(grid, (0, 0, 0), (3, 4, 5), True), abs=1e-9)
    with pytest.raises(ValueError, match='algorithm: "jps" on a 3D grid is exact without corner cutting only'):
        uavplan.shortest_path(grid, (0, 0, 0), (3, 4, 5), corner_cutting=True, algorithm="jps")
    j = uavplan.shortest_path(grid, (0, 0, 0), (3, 4, 5), algorithm="jps")
    assert j.algorithm == "jps" and j.jump_points.shape[1] == 3
    assert j.cost == pytest.approx(reference_cost(grid, (0, 0, 0), (3, 4, 5)), abs=1e-9)


@pytest.mark.parametrize("shape", [(300, 1, 1), (1, 300, 1), (1, 1, 300), (1, 1, 1), (65, 9, 67), (20, 30, 40)])
def test_open_3d_lines_and_start_equals_goal(shape):
    grid = np.zeros(shape, dtype=bool)
    goal = tuple(n - 1 for n in shape)
    r = uavplan.shortest_path(grid, (0, 0, 0), goal)
    assert r.cost == pytest.approx(reference_cost(grid, (0, 0, 0), goal), abs=1e-9)
    assert len(r.path) == max(shape) and r.algorithm == "jps"
    assert grid_path_problem(grid, r.path, (0, 0, 0), goal) is None
    same = uavplan.shortest_path(grid, goal, goal)
    assert same.found and same.cost == 0.0 and same.path.tolist() == [list(goal)]


def test_3d_radius_unknown_and_budget():
    rng = np.random.default_rng(3)
    grid = rng.random((14, 12, 10)) < 0.06
    grid[0, 0, 0] = grid[13, 11, 9] = False
    for radius in (0.0, 0.8):
        try:
            want = uavplan.astar(grid, (1, 1, 1), (12, 10, 8), radius=radius)
        except ValueError:
            continue
        r = uavplan.shortest_path(grid, (1, 1, 1), (12, 10, 8), radius=radius, algorithm="jps")
        assert (r.algorithm, r.status, r.message) == ("jps", want.status, want.message)
        if r.found:
            assert abs(r.cost - want.cost) <= 1e-9 and r.min_clearance >= radius - 1e-9
    values = np.where(grid, 1.0, 0.0)
    values[5, 5, 5] = -1.0
    for unknown in ("free", "blocked"):
        r = uavplan.shortest_path(values, (0, 0, 0), (13, 11, 9), threshold=0.5, unknown=unknown, algorithm="jps")
        want = uavplan.astar(values, (0, 0, 0), (13, 11, 9), threshold=0.5, unknown=unknown)
        assert r.algorithm == "jps" and abs(r.cost - want.cost) <= 1e-9
    wall = np.zeros((6, 6, 6), dtype=bool)
    wall[3] = True
    r = uavplan.shortest_path(wall, (0, 0, 0), (5, 5, 5))
    assert r.algorithm == "jps" and r.status == "no_path" and r.jump_points.shape == (0, 3) and "not reachable" in r.message
    wall[3, 5, 5] = False
    r = uavplan.shortest_path(wall, (0, 0, 0), (5, 0, 0), max_expansions=1)
    assert r.status == "budget_exhausted" and "max_expansions=1" in r.message


def test_3d_many_matches_single_queries():
    rng = np.random.default_rng(1)
    grid = rng.random((30, 25, 20)) < 0.25
    free = np.argwhere(~grid)
    starts = [tuple(map(int, free[i])) for i in rng.integers(0, len(free), 20)]
    goals = [tuple(map(int, free[i])) for i in rng.integers(0, len(free), 20)]
    g = uavplan.OccupancyGrid(grid)
    for s, t, r in zip(starts, goals, uavplan.shortest_path_many(g, starts, goals, algorithm="jps")):
        one = uavplan.shortest_path(g, s, t, algorithm="jps")
        assert (r.status, r.cost, r.path.tolist(), r.algorithm) == (one.status, one.cost, one.path.tolist(), "jps")
        assert r.status == uavplan.astar(g, s, t).status


def test_3d_auto_picks_jps_unless_obstacles_are_scattered():
    """Scattered obstacles (uniform random cells) make nearly every cell a jump point, where A*
    is faster; walls and blocks (terrain, buildings) leave JPS the faster. Both are exact."""
    rng = np.random.default_rng(2)
    scattered = rng.random((30, 30, 30)) < 0.05
    walls = np.zeros((30, 30, 30), dtype=bool)
    walls[10, :25, :] = walls[20, 5:, :] = True
    walls[:, :, :3] = True
    for grid, ran in ((scattered, "astar"), (walls, "jps")):
        free = [tuple(map(int, p)) for p in np.argwhere(~grid)[[0, -1]]]
        r = uavplan.shortest_path(grid, *free)
        assert r.algorithm == ran
        assert r.cost == pytest.approx(reference_cost(grid, *free), abs=1e-9)
    assert uavplan.shortest_path(walls, (0, 0, 5), (29, 29, 29), corner_cutting=True).algorithm == "astar"


@pytest.mark.parametrize("corner_cutting", [False, True])
@pytest.mark.parametrize("shape", [(1, 300), (300, 1), (1, 1), (65, 65), (130, 3)])
def test_open_lines_and_start_equals_goal(shape, corner_cutting):
    grid = np.zeros(shape, dtype=bool)
    goal = (shape[0] - 1, shape[1] - 1)
    r = uavplan.shortest_path(grid, (0, 0), goal, corner_cutting=corner_cutting)
    assert r.cost == pytest.approx(reference_cost(grid, (0, 0), goal, corner_cutting), abs=1e-9)
    assert len(r.path) == max(shape) and r.algorithm == "jps"
    same = uavplan.shortest_path(grid, goal, goal, corner_cutting=corner_cutting)
    assert same.found and same.cost == 0.0 and same.path.tolist() == [list(goal)]


def test_unreachable_and_budget():
    grid = np.zeros((70, 5), dtype=bool)
    grid[66, :] = True
    r = uavplan.shortest_path(grid, (0, 0), (69, 4))
    assert r.status == "no_path" and r.jump_points.shape == (0, 2)
    assert "not reachable" in r.message
    grid[66, :] = False
    grid[5:60, 2] = True
    r = uavplan.shortest_path(grid, (0, 0), (69, 4), max_expansions=1)
    assert r.status == "budget_exhausted" and "max_expansions=1" in r.message


def test_many_matches_single_queries():
    rng = np.random.default_rng(0)
    grid = rng.random((100, 90)) < 0.25
    free = np.argwhere(~grid)
    starts = [tuple(map(int, free[i])) for i in rng.integers(0, len(free), 30)]
    goals = [tuple(map(int, free[i])) for i in rng.integers(0, len(free), 30)]
    g = uavplan.OccupancyGrid(grid)
    many = uavplan.shortest_path_many(g, starts, goals)
    for s, t, r in zip(starts, goals, many):
        one = uavplan.shortest_path(g, s, t)
        assert (r.status, r.cost, r.path.tolist()) == (one.status, one.cost, one.path.tolist())
        assert r.status == uavplan.astar(g, s, t).status
    with pytest.raises(ValueError, match="starts, goals"):
        uavplan.shortest_path_many(g, starts, goals[:-1])


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 2**32 - 1),
    radius=st.floats(0.1, 2.5),
    shape=st.tuples(st.integers(4, 70), st.integers(4, 30)),
)
def test_radius_cost_equals_astar_and_keeps_clearance(seed, radius, shape):
    rng = np.random.default_rng(seed)
    grid = rng.random(shape) < 0.08
    free = np.argwhere(~grid)
    if len(free) < 2:
        return
    start, goal = (tuple(map(int, free[i])) for i in rng.integers(0, len(free), 2))
    try:
        want = uavplan.astar(grid, start, goal, radius=radius)
    except ValueError as e:
        with pytest.raises(ValueError) as got:
            uavplan.shortest_path(grid, start, goal, radius=radius)
        assert str(got.value) == str(e)
        return
    r = uavplan.shortest_path(grid, start, goal, radius=radius)
    assert r.status == want.status and r.message == want.message
    if r.found:
        assert abs(r.cost - want.cost) <= 1e-9
        assert uavplan.clearance(grid, r.path.astype(float)) >= radius - 1e-9
        assert r.min_clearance >= radius - 1e-9


def test_errors_name_the_argument():
    grid = np.zeros((5, 5), dtype=bool)
    grid[2, 2] = True
    with pytest.raises(ValueError, match='algorithm: unknown name "dijkstra"; accepted: auto, jps, astar'):
        uavplan.shortest_path(grid, (0, 0), (4, 4), algorithm="dijkstra")
    with pytest.raises(TypeError, match="algorithm: expected one of auto, jps, astar"):
        uavplan.shortest_path(grid, (0, 0), (4, 4), algorithm=1)
    with pytest.raises(ValueError, match="goal: cell"):
        uavplan.shortest_path(grid, (0, 0), (2, 2))
    with pytest.raises(IndexError, match="start"):
        uavplan.shortest_path(grid, (5, 0), (1, 1))
    with pytest.raises(ValueError, match="max_expansions"):
        uavplan.shortest_path(grid, (0, 0), (4, 4), max_expansions=0)
    with pytest.raises(ValueError, match="radius: needs corner_cutting=False"):
        uavplan.shortest_path(grid, (0, 0), (4, 4), radius=0.5, corner_cutting=True)
    with pytest.raises(ValueError, match="start: cell .* closer than radius"):
        uavplan.shortest_path(grid, (0, 0), (4, 4), radius=0.6)
    r = uavplan.shortest_path(np.zeros((3, 3, 3)), (0, 0, 0), (2, 2, 1))
    assert r.algorithm == "jps" and r.jump_points.tolist() == [[0, 0, 0], [1, 1, 1], [2, 2, 1]]
    assert r.cost == pytest.approx(math.sqrt(3) + math.sqrt(2))


def test_plan_result_stays_backward_compatible():
    r = uavplan.astar(np.zeros((4, 4)), (0, 0), (3, 3))
    assert (r.algorithm, r.jump_points) == ("astar", None)
    j = uavplan.shortest_path(np.zeros((4, 4)), (0, 0), (3, 3))
    assert not j.jump_points.flags.writeable and j.jump_points.tolist() == [[0, 0], [3, 3]]


def assert_matches_published(grid, sample, old_generation, algorithm):
    results = uavplan.shortest_path_many(
        grid, [s.start for _, s in sample], [s.goal for _, s in sample], algorithm=algorithm
    )
    failures = []
    for (index, scenario), result in zip(sample, results):
        assert result.algorithm == algorithm
        problem = result_problem(
            grid, scenario, result, scenario.optimal, published_tolerance(scenario, old_generation)
        )
        if problem:
            failures.append(f"scenario #{index} {scenario.start} -> {scenario.goal}: {problem}")
    assert not failures, f"{len(failures)} of {len(sample)} failed:\n" + "\n".join(failures[:20])


@pytest.mark.parametrize("algorithm", ["jps", "astar"])
@pytest.mark.parametrize("name", BENCH_2D)
def test_published_optima_2d(request, name, algorithm):
    grid, sample = load_2d(request, name, BENCH_2D[name][1])
    assert_matches_published(grid, sample, name in OLD_GENERATION, algorithm)


@pytest.mark.parametrize("name", BENCH_3D)
def test_published_optima_3d(movingai, name):
    grid = load_movingai(movingai / "3d" / f"{name}.3dmap")
    scenarios = load_movingai_scenarios(movingai / "3d" / f"{name}.3dmap.3dscen")
    assert_matches_published(grid, evenly_spaced(scenarios, BENCH_3D[name]), False, "astar")


@pytest.mark.parametrize("corner_cutting", [False, True], ids=["no-corner-cutting", "corner-cutting"])
@pytest.mark.parametrize("name", SMALL_2D)
def test_jps_matches_reference_2d(request, name, corner_cutting):
    grid, sample = load_2d(request, name, REFERENCE_SAMPLE)
    failures = []
    for index, scenario in sample:
        result = uavplan.shortest_path(grid, scenario.start, scenario.goal, corner_cutting=corner_cutting)
        expected = reference_cost(grid, scenario.start, scenario.goal, corner_cutting)
        problem = result_problem(grid, scenario, result, expected, 1e-9 * expected, corner_cutting)
        if problem:
            failures.append(f"scenario #{index} {scenario.start} -> {scenario.goal}: {problem}")
    assert not failures, f"{len(failures)} of {len(sample)} failed:\n" + "\n".join(failures[:20])


def test_docstring_examples_run():
    import doctest

    for f in (uavplan.shortest_path, uavplan.shortest_path_many):
        runner = doctest.DocTestRunner()
        for test in doctest.DocTestFinder().find(f, globs={}):
            runner.run(test)
        assert runner.summarize(verbose=False).attempted > 0
        assert runner.summarize(verbose=False).failed == 0, f.__name__
