"""Method 3: the paper's 3D terrain maps, adaptive-weight A*, the RRT and ACO baselines, piecewise
Bezier smoothing, missions and the Tables 8-11 machinery. Reduced grids keep this fast; one test
runs the paper's full-size map-1 query."""

import math

import numpy as np
import pytest
import uavplan
from pathcheck import assert_valid_grid_path
from uavplan.maps import terrain
from uavplan.experiments import method3 as te
from uavplan.methods import terrain_3d as p3


@pytest.fixture(scope="module")
def small():
    """Map 3 (terrain and no-fly cylinders) at 48^3 and its scaled queries."""
    return terrain.paper_3d(3, size=48), terrain.paper_3d_queries(48)


def segments_clear(grid, path):
    return all(uavplan.line_of_sight(grid, a, b) for a, b in zip(path[:-1], path[1:]))


# --- Maps -----------------------------------------------------------------------------------


@pytest.mark.parametrize("k", terrain.MAPS)
def test_reduced_maps_are_deterministic_and_keep_the_queries_free(k):
    grid = terrain.paper_3d(k, size=40)
    again = terrain.paper_3d(k, size=40).to_numpy()
    blocked = grid.to_numpy()
    assert blocked.shape == (40, 40, 40) and np.array_equal(blocked, again)
    # Ground always blocked; the top layer only inside map 3's no-fly cylinders.
    assert blocked[:, :, 0].all()
    assert not terrain.paper_3d(k, size=40, no_fly=False).to_numpy()[:, :, -1].any()
    # Every column is blocked from the ground up to its surface, never above a free voxel.
    assert not (np.diff(blocked.astype(np.int8), axis=2) > 0).any()
    for size in (40, 100):
        q = terrain.paper_3d_queries(size)
        g = grid if size == 40 else terrain.paper_3d(k, size=size)
        for p in (q.start, q.goal, *q.mission):
            assert not g.to_numpy()[p], f"map {k} size {size}: {p} blocked"


def test_maps_differ_and_no_fly_zones_are_optional():
    a, b = terrain.paper_3d(1, size=32).to_numpy(), terrain.paper_3d(2, size=32).to_numpy()
    assert not np.array_equal(a, b)
    with_zones = terrain.paper_3d(3, size=50)
    without = terrain.paper_3d(3, size=50, no_fly=False)
    assert with_zones.blocked_count > without.blocked_count
    surface = terrain.paper_3d_surface(3, size=50)
    assert surface.heights.shape == (50, 50) and len(surface.no_fly) == 5
    zone = surface.no_fly[0]
    assert with_zones.to_numpy()[round(zone.x), round(zone.y), 49]
    assert terrain.paper_3d_queries().start == terrain.SINGLE_TARGET[0]
    assert terrain.paper_3d_queries().mission == terrain.MISSION


def test_map_errors_name_the_argument():
    with pytest.raises(ValueError, match="k: the paper has maps 1, 2 and 3"):
        terrain.paper_3d(4)
    with pytest.raises(TypeError, match="^k:"):
        terrain.paper_3d("1")
    with pytest.raises(ValueError, match="^size:"):
        terrain.paper_3d(1, size=8)
    with pytest.raises(TypeError, match="^no_fly:"):
        terrain.paper_3d(1, size=32, no_fly="yes")


def test_full_size_map1_query():
    """The paper's own setting: map 1 at 500^3, (10, 10, 1) -> (440, 380, 50)."""
    grid = terrain.paper_3d(1)
    assert grid.shape == (500, 500, 500)
    q = terrain.paper_3d_queries()
    r = p3.astar_adaptive(grid, q.start, q.goal)
    assert r.status == "found"
    assert tuple(r.path[0]) == q.start and tuple(r.path[-1]) == q.goal
    steps = np.abs(np.diff(r.path, axis=0))
    assert steps.max() == 1 and steps.sum(axis=1).min() >= 1
    assert segments_clear(grid, r.path)
    assert r.cost >= math.dist(q.start, q.goal)
    assert r.elapsed_s < 5.0 and r.memory_bytes < 200 * 2**20
    for k in (2, 3):
        blocked = terrain.paper_3d(k)
        for p in (q.start, q.goal, *q.mission):
            assert uavplan.line_of_sight(blocked, p, p), f"map {k}: {p} blocked"


# --- Adaptive A* and the return rate ----------------------------------------------------------


def test_adaptive_weight_budget_and_return_counts(small):
    grid, q = small
    r = p3.astar_adaptive(grid, q.start, q.goal)
    assert r.found
    accepted, examined = p3.astar_return_counts(r, 3)
    assert accepted == r.generated - 1 and examined == 26 * (r.expanded - 1)
    assert 0 < accepted <= examined
    spent = p3.astar_adaptive(grid, q.start, q.goal, beta=5)
    assert spent.status == "budget_exhausted" and spent.expanded == 5
    with pytest.raises(ValueError, match="^beta:"):
        p3.astar_adaptive(grid, q.start, q.goal, beta=0)


# --- RRT and ACO ----------------------------------------------------------------------------


@pytest.mark.parametrize("variant", ["rrt", "rrt_star"])
def test_rrt_is_seeded_and_collision_free(small, variant):
    grid, q = small
    options = {"variant": variant, "max_samples": 3000}
    a = p3.rrt(grid, q.start, q.goal, seed=7, **options)
    b = p3.rrt(grid, q.start, q.goal, seed=7, **options)
    c = p3.rrt(grid, q.start, q.goal, seed=8, **options)
    assert a.found and a.seed == 7 and c.seed == 8
    assert np.array_equal(a.path, b.path) and a.examined == b.examined
    assert not np.array_equal(a.path, c.path)
    assert tuple(a.path[0]) == q.start and tuple(a.path[-1]) == q.goal
    assert segments_clear(grid, a.path)
    assert 0 < a.search_return_rate <= 1 and a.accepted <= a.examined


def test_aco_is_seeded_and_walks_legal_moves(small):
    grid, q = small
    a = p3.aco(grid, q.start, q.goal, ants=8, iterations=6, seed=3)
    b = p3.aco(grid, q.start, q.goal, ants=8, iterations=6, seed=3)
    assert a.found and a.seed == 3 and np.array_equal(a.path, b.path)
    assert (a.examined, a.feasible, a.accepted) == (b.examined, b.feasible, b.accepted)
    assert a.accepted <= a.feasible <= a.examined
    assert_valid_grid_path(grid.to_numpy(), a.path, q.start, q.goal)
    assert a.cost == pytest.approx(float(np.linalg.norm(np.diff(a.path, axis=0), axis=1).sum()))
    assert 1 <= a.best_iteration <= a.iterations == 6 and a.arrivals <= a.walks == 48


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda g, s, t: p3.rrt(g, s, t, step=0.0), "^step:"),
        (lambda g, s, t: p3.rrt(g, s, t, goal_bias=1.5), "^goal_bias:"),
        (lambda g, s, t: p3.rrt(g, s, t, variant="prm"), "^variant:"),
        (lambda g, s, t: p3.rrt(g, s, t, seed=-1), "^seed:"),
        (lambda g, s, t: p3.aco(g, s, t, rho=1.0), "^rho:"),
        (lambda g, s, t: p3.aco(g, s, t, ants=0), "^ants:"),
        (lambda g, s, t: p3.aco(g, s, t, beta=-2.0), "^beta:"),
        (lambda g, s, t: p3.aco(g, s, t, visibility="smell"), "^visibility:"),
        (lambda g, s, t: p3.plan_3d(g, s, t, "dijkstra"), "^method:"),
        (lambda g, s, t: p3.mission_3d(g, [s]), "^waypoints:"),
        (lambda g, s, t: p3.bezier(g, [s, t], degree=2), "^degree:"),
        (lambda g, s, t: p3.bezier(g, [s, t], spacing=-1.0), "^spacing:"),
    ],
)
def test_bad_parameters_raise_value_errors(small, call, match):
    grid, q = small
    with pytest.raises(ValueError, match=match):
        call(grid, q.start, q.goal)


def test_bad_types_and_blocked_points(small):
    grid, q = small
    with pytest.raises(TypeError, match="^seed:"):
        p3.rrt(grid, q.start, q.goal, seed=1.5)
    with pytest.raises(TypeError, match="^ants:"):
        p3.aco(grid, q.start, q.goal, ants=True)
    with pytest.raises(ValueError, match="start.*blocked"):
        p3.aco(grid, (5, 5, 0), q.goal)
    with pytest.raises(IndexError, match="^goal:"):
        p3.rrt(grid, q.start, (99, 0, 0))


# --- Bezier -----------------------------------------------------------------------------------


def assert_c1(result):
    n = result.controls.shape[1] - 1
    c, d = result.controls, result.durations
    left = n * (c[:-1, -1] - c[:-1, -2]) / d[:-1, None]
    right = n * (c[1:, 1] - c[1:, 0]) / d[1:, None]
    np.testing.assert_allclose(left, right, atol=1e-9)
    np.testing.assert_array_equal(c[:-1, -1], c[1:, 0])


@pytest.mark.parametrize("degree", [3, 5])
def test_bezier_is_c1_and_interpolates(degree):
    grid = np.zeros((30, 30, 30), dtype=bool)
    w = np.array([[0, 0, 0], [10, 2, 5], [12, 20, 5], [25, 22, 20], [28, 5, 10]], dtype=float)
    b = p3.bezier(grid, w, degree=degree)
    assert b.outcome == "smooth" and b.collision_free
    assert b.controls.shape == (4, degree + 1, 3)
    assert_c1(b)
    for p in w:
        assert (b.points == p).all(axis=1).any()
    assert b.length >= uavplan.metrics.path_length(w) - 1e-9


def random_terrain(rng, size):
    """Random smooth hills on a size^3 grid (blocked below the surface)."""
    x, y = np.meshgrid(np.arange(size), np.arange(size), indexing="ij")
    h = np.zeros((size, size))
    for _ in range(6):
        cx, cy, s = rng.uniform(0, size), rng.uniform(0, size), rng.uniform(2, size / 4)
        h += rng.uniform(0.2, 0.8) * size * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2 * s * s))
    return np.arange(size)[None, None, :] <= h[:, :, None]


@pytest.mark.parametrize("seed", range(4))
def test_smoothing_random_terrain_never_collides(seed):
    rng = np.random.default_rng(seed)
    grid = uavplan.OccupancyGrid(random_terrain(rng, 36))
    free = np.argwhere(~grid.to_numpy() & (np.arange(36)[None, None, :] >= 2))
    start, goal = (tuple(int(v) for v in free[i]) for i in rng.choice(len(free), 2, replace=False))
    plan = p3.plan_3d(grid, start, goal, "astar")
    if not plan.found:
        pytest.skip("disconnected draw")
    assert plan.smoothing in ("smooth", "repaired", "polyline")
    assert segments_clear(grid, plan.path)
    assert tuple(plan.path[0]) == start and tuple(plan.path[-1]) == goal


def test_bezier_falls_back_to_the_polyline_and_says_so():
    grid = np.zeros((10, 10), dtype=bool)
    grid[5, 5] = True
    w = [[0.0, 5.0], [9.0, 5.0]]
    b = p3.bezier(grid, w, max_rounds=2)
    assert b.outcome == "polyline" and not b.collision_free
    np.testing.assert_array_equal(b.points, w)


# --- Missions -------------------------------------------------------------------------------


@pytest.mark.parametrize("method", p3.METHODS)
def test_mission_passes_every_waypoint(small, method):
    grid, q = small
    options = {"aco": {"ants": 6, "iterations": 4}, "ompl": {"iterations": 3000, "time_limit_s": None}}.get(method, {})
    m = p3.mission_3d(grid, q.mission, method, seed=2, **options)
    assert m.found and len(m.legs) == 3
    for p in q.mission:
        assert (m.path == np.array(p, dtype=float)).all(axis=1).any(), p
    assert segments_clear(grid, m.path)
    assert m.examined == sum(leg.examined for leg in m.legs)
    seeded = method in ("rrt", "aco", "ompl")
    assert m.seed == (2 if seeded else None)
    assert [leg.seed for leg in m.legs] == ([2, 3, 4] if seeded else [None] * 3)
    # The rate counts the neighbours an expansion examines: undefined for OMPL and for
    # jump-point search, which examine none that way.
    if method == "ompl" or getattr(m.legs[0].planner, "algorithm", None) == "jps":
        assert math.isnan(m.search_return_rate)
    else:
        assert 0 < m.search_return_rate <= 1


def test_mission_works_in_2d():
    grid = np.zeros((40, 40), dtype=bool)
    grid[10:30, 20] = True
    grid[20, 5:35] = True
    points = [(2, 2), (35, 5), (35, 35), (2, 30)]
    m = p3.mission_3d(grid, points, "astar")
    assert m.found and m.path.shape[1] == 2
    for p in points:
        assert (m.path == np.array(p, dtype=float)).all(axis=1).any()
    assert segments_clear(grid, m.path)
    one = p3.plan_3d(grid, points[0], points[2], "rrt", seed=1, step=3.0)
    assert one.found and segments_clear(grid, one.path)


# --- Tables ---------------------------------------------------------------------------------


def test_tables_on_a_reduced_configuration():
    single = te.run_queries("single", size=32, seeds=(0, 1), planners=("rrt", "astar"))
    t8, t9 = te.table8(single), te.table9(single)
    assert t8.column("Paper") == (730.793, 614.025, 650.804, 629.980, 632.340, 602.328)
    assert all(f in ("2/2", "1/1") for f in t8.column("Found"))
    assert all(0 < r <= 1 for r in t9.column("Ours (mean)"))
    assert "Seeds [0, 1]" in " ".join(t8.notes)
    with pytest.raises(ValueError, match="^runs:"):
        te.table10(single)


def test_movingai_report_on_the_simple_map(movingai):
    table = te.movingai_3d(sample=6, maps=("Simple",), directory=movingai)
    (row,) = table.rows
    assert row[0] == "Simple" and row[1] == row[2] == 6
    assert row[3] >= -1e-9 and row[5] >= row[3]
    assert row[-1] < 1e-6  # optimal A* reproduces the published optima


def test_an_option_a_planner_does_not_take_names_the_planner_and_its_options():
    grid = np.zeros((8, 8, 4), dtype=bool)
    with pytest.raises(TypeError, match=r"options: ants not accepted by the 'astar' planner \(astar_adaptive\); accepted: w_max"):
        p3.plan_3d(grid, (0, 0, 0), (7, 7, 3), "astar", ants=3)
    with pytest.raises(TypeError, match="accepted: .*max_samples"):
        p3.mission_3d(grid, [(0, 0, 0), (7, 7, 3)], "rrt", beta=2)
