"""uavplan.postprocess: improved Floyd pruning and B-spline smoothing.

The product's promise is checked on random 2D and 3D maps: an A* path, pruned, then smoothed,
never cuts an obstacle (every consecutive pair of returned points passes line_of_sight with the
same corner rule), keeps its end points, and the pruned path is never longer than the raw one.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from uavplan import OccupancyGrid, astar, clearance, line_of_sight
from uavplan.metrics import path_length
from uavplan.postprocess import SmoothResult, bspline, prune_floyd

SETTINGS = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow])

# The paper's basis matrix (rows multiply t^3, t^2, t, 1).
BASIS = np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]]) / 6.0


def segments_clear(grid, points, corner_cutting) -> bool:
    pts = [tuple(map(float, p)) for p in points]
    if len(pts) == 1:
        return line_of_sight(grid, pts[0], pts[0], corner_cutting=corner_cutting)
    return all(line_of_sight(grid, a, b, corner_cutting=corner_cutting) for a, b in zip(pts, pts[1:]))


def first_collision(grid, points, corner_cutting):
    pts = [tuple(map(float, p)) for p in points]
    for i, (a, b) in enumerate(zip(pts, pts[1:])):
        if not line_of_sight(grid, a, b, corner_cutting=corner_cutting):
            return i, a, b
    return None


def evaluate(control: np.ndarray, samples_per_segment: int) -> np.ndarray:
    """The paper's matrix form at t = 0, 1/s, ..., 1 of every segment of a control polygon."""
    t = np.arange(samples_per_segment) / samples_per_segment
    powers = np.stack([t**3, t**2, t, np.ones_like(t)], axis=1)
    pieces = [powers @ BASIS @ control[k : k + 4] for k in range(len(control) - 3)]
    pieces.append(np.array([[1.0, 1.0, 1.0, 1.0]]) @ BASIS @ control[-4:])
    return np.concatenate(pieces)


def distance_to_curve(points: np.ndarray, control: np.ndarray) -> float:
    """Largest distance from `points` to the densely sampled curve of `control`."""
    dense = evaluate(control, 840)  # a multiple of the sample counts used here
    a, b = dense[:-1], dense[1:]
    d = b - a
    worst = 0.0
    for p in points:
        t = np.clip(np.einsum("ij,ij->i", p - a, d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-300), 0, 1)
        worst = max(worst, float(np.min(np.linalg.norm(a + t[:, None] * d - p, axis=1))))
    return worst


def has_sharp_corner(control: np.ndarray) -> bool:
    """An interior control point repeated three times: the curve has a corner there."""
    same = np.all(control[1:] == control[:-1], axis=1)
    triples = same[:-1] & same[1:]
    return bool(triples[2:-2].any())


@st.composite
def problems(draw, ndim: int):
    """A random grid (density up to 35 %), free start and goal, and a corner rule."""
    if ndim == 2:
        shape = (draw(st.integers(2, 30)), draw(st.integers(2, 30)))
    else:
        shape = tuple(draw(st.integers(2, 10)) for _ in range(3))
    density = draw(st.floats(0.0, 0.35))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    grid = rng.random(shape) < density
    start = tuple(int(rng.integers(n)) for n in shape)
    goal = tuple(int(rng.integers(n)) for n in shape)
    grid[start] = grid[goal] = False
    return grid, start, goal, draw(st.booleans())


def check_pipeline(grid, start, goal, corner_cutting, samples_per_segment=20) -> SmoothResult | None:
    """A* -> prune_floyd -> bspline with every guarantee asserted; None when there is no path."""
    g = OccupancyGrid(grid)
    plan = astar(g, start, goal, corner_cutting=corner_cutting)
    if not plan.found:
        return None
    raw = plan.path.astype(np.float64)
    pruned = prune_floyd(g, plan.path, corner_cutting=corner_cutting)
    ctx = f"raw={raw.tolist()} pruned={pruned.tolist()}"
    assert pruned.dtype == np.float64 and pruned.shape[1] == g.ndim
    assert np.array_equal(pruned[0], raw[0]) and np.array_equal(pruned[-1], raw[-1]), ctx
    assert len(pruned) <= len(raw), ctx
    assert path_length(pruned) <= path_length(raw) + 1e-9, ctx
    assert first_collision(g, pruned, corner_cutting) is None, ctx

    s = bspline(g, pruned, corner_cutting=corner_cutting, samples_per_segment=samples_per_segment)
    assert np.array_equal(s.points[0], pruned[0]) and np.array_equal(s.points[-1], pruned[-1])
    assert s.collision_free, ctx
    assert first_collision(g, s.points, corner_cutting) is None, ctx
    assert s.length == pytest.approx(path_length(s.points))
    if s.fallback:
        assert np.array_equal(s.points, pruned)
    elif len(pruned) == 1:
        assert np.array_equal(s.points, pruned) and s.length == 0.0
    else:
        # Straight runs may drop their interior samples, nothing else is left out.
        assert len(s.points) <= (len(s.control_points) - 3) * samples_per_segment + 1
        assert np.isfinite(s.max_curvature) or has_sharp_corner(s.control_points)
    return s


@SETTINGS
@given(problems(2))
def test_pipeline_never_cuts_obstacles_2d(problem):
    check_pipeline(*problem)


@SETTINGS
@given(problems(3))
def test_pipeline_never_cuts_obstacles_3d(problem):
    check_pipeline(*problem)


@SETTINGS
@given(problems(2), st.integers(1, 6))
def test_coarse_sampling_is_checked_too(problem, samples):
    check_pipeline(*problem, samples_per_segment=samples)


@SETTINGS
@given(problems(2), st.sampled_from([0.5, 1.0, 1.5, 2.0]))
def test_radius_keeps_the_exact_clearance(problem, radius):
    grid, _, _, _ = problem
    g = OccupancyGrid(grid)
    free = [tuple(map(int, c)) for c in np.argwhere(~g.to_numpy()) if clearance(g, [c]) >= radius]
    if len(free) < 2:
        return
    start, goal = free[0], free[-1]
    plan = astar(g, start, goal, radius=radius)
    if not plan.found:
        return
    assert clearance(g, plan.path) >= radius - 1e-9
    pruned = prune_floyd(g, plan.path, radius=radius)
    assert path_length(pruned) <= plan.length + 1e-9
    assert clearance(g, pruned) >= radius - 1e-9
    s = bspline(g, pruned, radius=radius)
    assert s.collision_free and not s.fallback and clearance(g, s.points) >= radius - 1e-9
    assert np.array_equal(s.points[[0, -1]], pruned[[0, -1]])


@SETTINGS
@given(
    problems(2),
    st.lists(st.tuples(st.floats(0, 1), st.floats(0, 1)), min_size=1, max_size=8),
)
def test_collision_status_is_always_honest(problem, fractions):
    """Arbitrary polylines (which may cross obstacles): collision_free tells the truth, and a
    fallback returns exactly the waypoints."""
    grid, _, _, cc = problem
    g = OccupancyGrid(grid)
    extent = np.array(grid.shape) - 1
    waypoints = np.array(fractions) * extent
    s = bspline(g, waypoints, corner_cutting=cc, max_repairs=10)
    assert s.collision_free == segments_clear(g, s.points, cc)
    if s.fallback:
        assert np.array_equal(s.points, waypoints)
    assert np.array_equal(s.points[[0, -1]], waypoints[[0, -1]])
    pruned = prune_floyd(g, waypoints, corner_cutting=cc)
    assert path_length(pruned) <= path_length(waypoints) + 1e-9
    assert np.array_equal(pruned[[0, -1]], waypoints[[0, -1]])


def test_fallback_is_rare_on_random_maps():
    """Across many random maps the repair, not the fallback, is what keeps curves clear (a clear
    pruned polyline always admits a clear curve: in the limit every corner is sharp)."""
    rng = np.random.default_rng(2024)
    results = []
    for i in range(300):
        shape = (30, 30) if i % 3 else (10, 10, 10)
        grid = rng.random(shape) < 0.3
        start, goal = (0,) * len(shape), tuple(n - 1 for n in shape)
        grid[start] = grid[goal] = False
        s = check_pipeline(grid, start, goal, corner_cutting=bool(i % 2))
        if s is not None:
            results.append(s)
    assert len(results) > 100
    assert sum(s.repairs > 0 for s in results) > 10
    assert not any(s.fallback for s in results)


# --- hand cases ---------------------------------------------------------------------------


def test_prune_tries_both_directions():
    # (1, 0) blocked: from the start the greedy goes (0,0) -> (1,2) -> (1,1) (length 1 + sqrt 5);
    # from the goal it finds (0,0) -> (0,1) -> (1,1) (length 2), which wins.
    grid = np.zeros((3, 3), bool)
    grid[1, 0] = True
    path = [(0, 0), (0, 1), (1, 2), (1, 1)]
    assert prune_floyd(grid, path).tolist() == [[0, 0], [0, 1], [1, 1]]
    assert prune_floyd(grid, path, corner_cutting=True).tolist() == [[0, 0], [1, 1]]


def test_prune_a_straight_run_and_an_l():
    grid = np.zeros((6, 6), bool)
    grid[1:5, 1:5] = True
    plan = astar(grid, (0, 0), (5, 5))
    pruned = prune_floyd(grid, plan.path)
    assert pruned.tolist() in ([[0, 0], [0, 5], [5, 5]], [[0, 0], [5, 0], [5, 5]])
    assert prune_floyd(grid, [(0, 0), (0, 1), (0, 2), (0, 3)]).tolist() == [[0, 0], [0, 3]]
    assert prune_floyd(grid, [(2.0, 0.0)]).tolist() == [[2.0, 0.0]]


def test_prune_with_radius_keeps_away_from_the_wall():
    grid = np.zeros((9, 9), bool)
    grid[4, :5] = True  # a wall from the bottom, its top end at (4, 4)
    tight = prune_floyd(grid, astar(grid, (1, 1), (7, 1)).path)
    wide = prune_floyd(grid, astar(grid, (1, 1), (7, 1), radius=1.0).path, radius=1.0)
    assert segments_clear(grid, tight, False) and clearance(grid, tight) < 1.0
    assert clearance(grid, wide) >= 1.0 - 1e-9
    assert path_length(wide) > path_length(tight)
    s = bspline(grid, wide, radius=1.0)
    assert s.collision_free and clearance(grid, s.points) >= 1.0 - 1e-9


def test_repair_fixes_a_cut_corner():
    # The raw curve's joint near the corner (8, 1) is (W0 + 4 W1 + W2) / 6 = (6.83, 2.17), inside
    # the blocked (7, 2); the polyline is clear.
    grid = np.zeros((10, 10), bool)
    grid[7, 2] = True
    w = np.array([(1.0, 1.0), (8.0, 1.0), (8.0, 8.0)])
    raw = bspline(grid, w, max_repairs=0)
    assert raw.fallback and raw.collision_free and raw.repairs == 0
    assert np.array_equal(raw.points, w) and raw.max_curvature == float("inf")
    s = bspline(grid, w)
    assert s.repairs > 0 and not s.fallback and s.collision_free
    assert segments_clear(grid, s.points, False)
    assert len(s.control_points) == len(w) + 6  # the corner flanked by two control points
    assert distance_to_curve(s.points, s.control_points) < 1e-9
    assert np.isfinite(s.max_curvature)
    # Without the obstacle the same waypoints need no repair.
    free = bspline(np.zeros((10, 10), bool), w)
    assert free.repairs == 0 and len(free.control_points) == len(w) + 4


def test_control_points_describe_the_curve_and_ends_are_clamped():
    w = np.array([(1.0, 1.0), (6.0, 2.0), (3.0, 7.0), (8.0, 8.0)])
    s = bspline(np.zeros((10, 10)), w, samples_per_segment=7)
    assert len(s.points) == (len(w) + 1) * 7 + 1
    np.testing.assert_array_equal(s.control_points[:3], [w[0]] * 3)
    np.testing.assert_array_equal(s.control_points[-3:], [w[-1]] * 3)
    assert distance_to_curve(s.points, s.control_points) < 1e-9
    # Curved segments are sampled at t = j / 7 of the matrix form (segment 0 is a straight run).
    np.testing.assert_allclose(s.points[7:-7], evaluate(s.control_points, 7)[7:-7], atol=1e-12)
    # At t = 0 the matrix form gives (P0 + 4 P1 + P2) / 6.
    c = s.control_points
    np.testing.assert_allclose(s.points[7 * 2], (c[2] + 4 * c[3] + c[4]) / 6)
    assert 0 < s.max_curvature < float("inf")


def test_straight_line_and_single_point():
    grid = np.zeros((5, 5, 5))
    s = bspline(grid, [(0, 0, 0), (4, 3, 2)], samples_per_segment=4)
    # The clamped polygon (A, A, A, B, B, B) has three segments, all on the one leg.
    np.testing.assert_allclose(s.points, np.linspace((0, 0, 0), (4, 3, 2), 13))
    assert s.max_curvature == 0.0 and s.collision_free and not s.fallback
    assert s.length == pytest.approx(29**0.5)
    one = bspline(grid, [(1, 2, 3)])
    assert one.points.tolist() == [[1, 2, 3]] and one.length == 0.0 and one.collision_free


def test_3d_pillar():
    grid = np.zeros((8, 8, 8), bool)
    grid[3:5, 3:5, :] = True
    plan = astar(grid, (0, 0, 0), (7, 7, 7))
    pruned = prune_floyd(grid, plan.path)
    assert 3 <= len(pruned) < len(plan.path)
    s = bspline(grid, pruned)
    assert s.collision_free and segments_clear(grid, s.points, False)
    assert s.points.shape[1] == 3 and np.array_equal(s.points[-1], (7, 7, 7))


def test_a_colliding_polyline_falls_back_and_says_so():
    grid = np.zeros((5, 5), bool)
    grid[2, :] = True
    s = bspline(grid, [(0, 0), (4, 0), (4, 4)])
    assert s.fallback and not s.collision_free
    assert s.points.tolist() == [[0, 0], [4, 0], [4, 4]]
    # Pruning cannot remove the input's own collision; it keeps that segment unchanged.
    assert prune_floyd(grid, [(0, 0), (4, 0), (4, 4)]).tolist() == [[0, 0], [4, 0], [4, 4]]


def test_result_is_frozen_and_read_only():
    s = bspline(np.zeros((4, 4)), [(0, 0), (3, 1), (3, 3)])
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.fallback = True  # type: ignore[misc]
    with pytest.raises(ValueError):
        s.points[0, 0] = 9.0
    assert isinstance(s.repairs, int) and isinstance(s.length, float)


def test_accepts_occupancy_grids_arrays_and_lists():
    grid = np.zeros((5, 5), np.uint8)
    path = [(0, 0), (1, 1), (2, 2)]
    expected = [[0.0, 0.0], [2.0, 2.0]]
    assert prune_floyd(grid, path).tolist() == expected
    assert prune_floyd(OccupancyGrid(grid), np.array(path, np.int32)).tolist() == expected
    assert prune_floyd(grid.tolist(), np.array(path, float)).tolist() == expected


@pytest.mark.parametrize(
    "call, exc, words",
    [
        (lambda g: prune_floyd(g, np.zeros((0, 2))), ValueError, ["path", "empty"]),
        (lambda g: prune_floyd(g, [(0, 0), (np.nan, 1)]), ValueError, ["path", "finite"]),
        (lambda g: prune_floyd(g, [(0, 0, 0)]), ValueError, ["path", "2D"]),
        (lambda g: prune_floyd(g, [0, 1, 2]), ValueError, ["path", "shape"]),
        (lambda g: prune_floyd(g, [("a", "b")]), TypeError, ["path"]),
        (lambda g: prune_floyd(g, [(0, 0), (9, 1)]), IndexError, ["path[1]", "outside"]),
        (lambda g: prune_floyd(g, [(0, 0)], radius=-1.0), ValueError, ["radius"]),
        (lambda g: prune_floyd(g, [(0, 0)], radius=float("inf")), ValueError, ["radius"]),
        (lambda g: prune_floyd(g, [(0, 0)], radius=float("nan")), ValueError, ["radius"]),
        (lambda g: prune_floyd(g, [(0, 0)], radius="1"), TypeError, ["radius"]),
        (lambda g: prune_floyd(g, [(0, 0)], corner_cutting=1), TypeError, ["corner_cutting"]),
        (lambda g: bspline(g, []), ValueError, ["waypoints"]),
        (lambda g: bspline(g, [(0, 0)], samples_per_segment=0), ValueError, ["samples_per_segment"]),
        (lambda g: bspline(g, [(0, 0)], samples_per_segment=2.5), TypeError, ["samples_per_segment"]),
        (lambda g: bspline(g, [(0, 0)], samples_per_segment=True), TypeError, ["samples_per_segment"]),
        (lambda g: bspline(g, [(0, 0)], samples_per_segment=10**9), ValueError, ["samples_per_segment"]),
        (lambda g: bspline(g, [(0, 0)], max_repairs=-1), ValueError, ["max_repairs"]),
        (lambda g: bspline(g, [(0, 0), (-1, 0)]), IndexError, ["waypoints[1]"]),
        (lambda g: bspline(g, [(0, 0)], radius=-0.5), ValueError, ["radius"]),
    ],
)
def test_bad_input_names_the_argument(call, exc, words):
    with pytest.raises(exc) as info:
        call(np.zeros((4, 4), bool))
    for word in words:
        assert word in str(info.value)


def test_core_rejects_non_float_arrays_with_a_type_error():
    from uavplan import _core

    with pytest.raises(TypeError, match="path"):
        _core.prune_floyd(np.zeros((4, 4)), np.zeros((2, 2), np.int64))
    with pytest.raises(ValueError, match="waypoints"):
        _core.bspline(np.zeros((4, 4)), np.zeros((2, 3)))
