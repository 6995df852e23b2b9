"""Grids mean what the user meant: thresholds, unknown cells and NaN; coordinate errors that name
the axis, its range and the [x, y] order."""

import numpy as np
import pytest
import uavplan
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from uavplan import OccupancyGrid, methods, postprocess
from uavplan.methods import fusion
from uavplan.maps import load_movingai
from uavplan.methods import terrain_3d

SETTINGS = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def reference(a, threshold=None, unknown=None):
    """The NumPy reading of a grid: ``a >= threshold`` (or nonzero), ``unknown`` for negatives and NaN."""
    a = np.asarray(a)
    blocked = (a != 0) if threshold is None else (a >= threshold)
    if unknown is not None:
        special = (a < 0) | (np.isnan(a) if a.dtype.kind == "f" else False)
        blocked = np.where(special, unknown == "blocked", blocked)
    return blocked


def layouts(a):
    """``a`` C-ordered, Fortran-ordered, strided (a view into a larger array) and reversed."""
    big = np.zeros(tuple(3 * n for n in a.shape), dtype=a.dtype)
    view = big[tuple(slice(1, None, 3) for _ in a.shape)]
    view[...] = a
    yield "C", np.ascontiguousarray(a)
    yield "Fortran", np.asfortranarray(a)
    yield "strided", view
    yield "reversed", np.flip(np.flip(a).copy())


def check_reading(a, threshold, unknown):
    want = reference(a, threshold, unknown)
    for name, arr in layouts(a):
        got = OccupancyGrid(arr, threshold=threshold, unknown=unknown).to_numpy()
        np.testing.assert_array_equal(got, want, err_msg=f"{name}, threshold={threshold}, unknown={unknown}")


SHAPES = hnp.array_shapes(min_dims=2, max_dims=3, min_side=1, max_side=6)
UNKNOWN = st.sampled_from(["blocked", "free"])


# --- NaN and unknown ----------------------------------------------------------------------


@pytest.mark.parametrize("dtype", [np.float64, np.float32, np.float16])
def test_nan_is_refused_naming_grid(dtype):
    a = np.zeros((4, 5), dtype=dtype)
    a[2, 3] = np.nan
    for kw in ({}, {"threshold": 0.5}):
        with pytest.raises(ValueError, match=r'^grid: 1 NaN cell\(s\), the first at \[2, 3\].*unknown="blocked"'):
            OccupancyGrid(a, **kw)
    with pytest.raises(ValueError, match="^grid: 1 NaN"):
        uavplan.astar(a, (0, 0), (3, 4))


@pytest.mark.parametrize("unknown", ["blocked", "free"])
def test_unknown_decides_nan_and_negative_one(unknown):
    a = np.array([[0.0, np.nan, -1.0], [0.2, 100.0, -0.0]])
    want = [[False, unknown == "blocked", unknown == "blocked"], [True, True, False]]
    np.testing.assert_array_equal(OccupancyGrid(a, unknown=unknown).to_numpy(), want)
    ros = np.array([[0, -1, 100], [50, 65, -1]], dtype=np.int8)
    want = [[False, unknown == "blocked", True], [False, True, unknown == "blocked"]]
    np.testing.assert_array_equal(OccupancyGrid(ros, threshold=65, unknown=unknown).to_numpy(), want)


def test_negative_values_are_ordinary_without_unknown():
    ros = np.array([[0, -1, 100], [50, 65, -1]], dtype=np.int16)
    np.testing.assert_array_equal(OccupancyGrid(ros).to_numpy(), ros != 0)
    np.testing.assert_array_equal(OccupancyGrid(ros, threshold=65).to_numpy(), ros >= 65)


# --- threshold against NumPy ----------------------------------------------------------------


@SETTINGS
@given(
    a=hnp.arrays(st.sampled_from([np.int8, np.int16, np.int32, np.int64, np.float32, np.float64]), SHAPES,
                 elements=st.integers(-1, 100)),
    threshold=st.one_of(st.integers(0, 101), st.floats(0, 101)),
    unknown=st.one_of(st.none(), UNKNOWN),
)
def test_ros_occupancy_matches_numpy(a, threshold, unknown):
    check_reading(a, threshold, unknown)


@SETTINGS
@given(
    a=hnp.arrays(st.sampled_from([np.float32, np.float64]), SHAPES,
                 elements=st.one_of(st.floats(0, 1, width=32), st.just(np.nan), st.just(-1.0))),
    threshold=st.floats(0, 1),
    unknown=UNKNOWN,
)
def test_probabilities_match_numpy(a, threshold, unknown):
    check_reading(a, threshold, unknown)


@SETTINGS
@given(a=hnp.arrays(st.sampled_from([np.bool_, np.uint8, np.uint16, np.uint64]), SHAPES),
       threshold=st.one_of(st.none(), st.integers(-2, 300), st.floats(-2, 300)))
def test_unsigned_and_bool_grids_match_numpy(a, threshold):
    check_reading(a, threshold, None)


def test_integer_thresholds_are_exact_and_infinite_ones_allowed():
    a = np.array([[2**62, 2**62 + 1], [0, -5]], dtype=np.int64)
    np.testing.assert_array_equal(OccupancyGrid(a, threshold=2**62 + 1).to_numpy(), [[False, True], [False, False]])
    np.testing.assert_array_equal(OccupancyGrid(a, threshold=float("inf")).to_numpy(), np.zeros((2, 2), bool))
    np.testing.assert_array_equal(OccupancyGrid(a, threshold=-float("inf")).to_numpy(), np.ones((2, 2), bool))
    big_endian = np.array([[0, 70], [30, 100]], dtype=">i4")
    np.testing.assert_array_equal(OccupancyGrid(big_endian, threshold=50).to_numpy(), [[False, True], [False, True]])


# --- every planner takes the keywords ---------------------------------------------------------


def ros_map():
    """A 20 x 16 ROS-style float map: 0..40 free, 70..100 occupied, -1 and NaN unknown; and the
    bool grid it means with threshold=65, unknown="blocked"."""
    rng = np.random.default_rng(3)
    occupied = rng.random((20, 16)) < 0.2
    a = np.where(occupied, rng.integers(70, 101, occupied.shape), rng.integers(0, 41, occupied.shape)).astype(float)
    a[rng.random(a.shape) < 0.05] = -1.0
    a[rng.random(a.shape) < 0.05] = np.nan
    a[:2, :2] = a[-2:, -2:] = a[9:11, 7:9] = 0.0
    return a, reference(a, 65, "blocked")


START, MIDDLE, GOAL = (0, 0), (10, 8), (19, 15)
LINE = np.array([START, MIDDLE, GOAL], dtype=float)

PLANNERS = {
    "astar": lambda g, **kw: uavplan.astar(g, START, GOAL, **kw),
    "astar_many": lambda g, **kw: uavplan.astar_many(g, [START, MIDDLE], [GOAL, START], **kw),
    "line_of_sight": lambda g, **kw: uavplan.line_of_sight(g, START, GOAL, **kw),
    "improved_2d": lambda g, **kw: methods.improved_2d(g, START, GOAL, **kw),
    "traditional_2d": lambda g, **kw: methods.traditional_2d(g, START, GOAL, **kw),
    "run_fusion": lambda g, **kw: fusion.run_fusion(g, START, GOAL, 2, seed=1, **kw),
    "run_fusion_many": lambda g, **kw: fusion.run_fusion_many(g, START, GOAL, [()], **kw),
    "global_plan": lambda g, **kw: fusion.global_plan(g, START, GOAL, **kw),
    "plan_3d": lambda g, **kw: methods.plan_3d(g, START, GOAL, "astar", **kw),
    "mission_3d": lambda g, **kw: methods.mission_3d(g, [START, MIDDLE, GOAL], "rrt", **kw),
    "rrt": lambda g, **kw: terrain_3d.rrt(g, START, GOAL, seed=2, **kw),
    "aco": lambda g, **kw: terrain_3d.aco(g, START, GOAL, ants=4, iterations=3, seed=2, **kw),
    "astar_adaptive": lambda g, **kw: terrain_3d.astar_adaptive(g, START, GOAL, **kw),
    "bezier": lambda g, **kw: terrain_3d.bezier(g, LINE, **kw),
    "prune_floyd": lambda g, **kw: postprocess.prune_floyd(g, LINE, **kw),
    "bspline": lambda g, **kw: postprocess.bspline(g, LINE, **kw),
}


def outcome(r):
    """What a planner decided, without timings: paths, points, flags."""
    if isinstance(r, list):
        return [outcome(x) for x in r]
    if isinstance(r, (bool, np.ndarray)):
        return np.asarray(r).tolist()
    for name in ("points", "path"):
        if hasattr(r, name):
            return (getattr(r, "status", None), np.asarray(getattr(r, name)).tolist())
    raise AssertionError(f"no path in {type(r).__name__}")


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_planners_take_threshold_and_unknown(name):
    plan = PLANNERS[name]
    raw, meant = ros_map()
    assert outcome(plan(raw, threshold=65, unknown="blocked")) == outcome(plan(meant))
    with pytest.raises(ValueError, match="^grid: .*NaN"):
        plan(raw)
    with pytest.raises(ValueError, match="^threshold: the grid is already an OccupancyGrid"):
        plan(OccupancyGrid(meant), threshold=65)
    with pytest.raises(ValueError, match="^unknown: the grid is already an OccupancyGrid"):
        plan(OccupancyGrid(meant), unknown="free")
    with pytest.raises(ValueError, match="^unknown: "):
        plan(raw, threshold=65, unknown="maybe")


def test_planner_reading_on_a_3d_grid():
    rng = np.random.default_rng(5)
    prob = rng.random((6, 7, 5))
    prob[0, 0, 0] = prob[-1, -1, -1] = 0.0
    want = uavplan.astar(prob >= 0.8, (0, 0, 0), (5, 6, 4))
    got = uavplan.astar(prob, (0, 0, 0), (5, 6, 4), threshold=0.8)
    assert got.path.tolist() == want.path.tolist()


# --- bad threshold / unknown ------------------------------------------------------------------


@pytest.mark.parametrize(
    "kw,exc,text",
    [
        ({"threshold": True}, TypeError, "threshold: expected a real number, got True (bool)"),
        ({"threshold": "0.5"}, TypeError, "threshold: expected a real number, got '0.5' (str)"),
        ({"threshold": [0.5]}, TypeError, "threshold: expected a real number"),
        ({"threshold": float("nan")}, ValueError, "threshold: expected a real number (cells >= threshold are blocked), got nan"),
        ({"unknown": "maybe"}, ValueError, 'unknown: expected "blocked", "free" or None'),
        ({"unknown": "Blocked"}, ValueError, 'got "Blocked"'),
        ({"unknown": 1}, TypeError, 'unknown: expected "blocked", "free" or None (what negative values and NaN mean), got int'),
        ({"unknown": True}, TypeError, "got bool"),
    ],
)
def test_bad_threshold_and_unknown(kw, exc, text):
    a = np.zeros((3, 3))
    with pytest.raises(exc) as info:
        OccupancyGrid(a, **kw)
    assert text in str(info.value)
    with pytest.raises(exc):
        uavplan.astar(a, (0, 0), (2, 2), **kw)


def test_complex_grids_are_refused():
    with pytest.raises(TypeError, match="^grid: dtype complex128 is not a real number type"):
        OccupancyGrid(np.zeros((3, 3), dtype=complex))


# --- coordinate errors ------------------------------------------------------------------------


GRID = np.zeros((40, 50), dtype=bool)


@pytest.mark.parametrize(
    "call,text,hint",
    [
        (lambda: uavplan.astar(GRID, (0, 0), (45, 3)), "goal: x must be in 0..39, got 45", True),
        (lambda: uavplan.astar(GRID, (0, 55), (3, 3)), "start: y must be in 0..49, got 55", False),
        (lambda: uavplan.astar(GRID, (-1, 0), (3, 3)), "start: x must be in 0..39, got -1", False),
        (lambda: uavplan.astar_many(GRID, [(0, 0)], [(41, 2)]), "query 0: goal: x must be in 0..39, got 41", True),
        (lambda: terrain_3d.rrt(GRID, (0, 0), (45, 3)), "goal: x must be in 0..39, got 45", True),
        (lambda: terrain_3d.aco(GRID, (45, 3), (0, 0)), "start: x must be in 0..39, got 45", True),
        (lambda: uavplan.line_of_sight(GRID, (0, 0), (45.0, 3.0)), "b: x must be in -0.5..39.5, got 45", True),
        (lambda: uavplan.line_of_sight(GRID, (0, 0), (3.0, 50.0)), "b: y must be in -0.5..49.5, got 50", False),
        (lambda: postprocess.prune_floyd(GRID, [(0, 0), (45, 3)]), "path[1]: x must be in -0.5..39.5", True),
        (lambda: uavplan.astar(np.zeros((3, 4, 5)), (0, 0, 0), (0, 0, 5)), "goal: z must be in 0..4, got 5", False),
    ],
)
def test_coordinate_errors_name_axis_and_range(call, text, hint):
    with pytest.raises(IndexError) as info:
        call()
    message = str(info.value)
    assert message.startswith(text), message
    assert "is outside the grid of shape" in message
    assert ("indexed [x, y]" in message and ".T" in message) == hint, message


def test_image_order_array_gets_the_transpose_hint():
    image = np.zeros((30, 40), dtype=bool)  # rows = y (30), columns = x (40)
    with pytest.raises(IndexError, match=r"^goal: x must be in 0\.\.29, got 35 .*needs \.T"):
        uavplan.astar(image, (0, 0), (35, 10))
    assert uavplan.astar(image.T, (0, 0), (35, 10)).found


def test_coordinates_beyond_any_grid_name_the_axis():
    with pytest.raises(IndexError, match=r"^start: y = 1180591620717411303424 is outside any grid"):
        uavplan.astar(GRID, (0, 2**70), (1, 1))


def test_movingai_first_file_row_is_y0(tmp_path):
    path = tmp_path / "tiny.map"
    path.write_text("type octile\nheight 2\nwidth 3\nmap\n@..\n..@\n")
    grid = load_movingai(path)
    assert grid.shape == (3, 2)
    assert grid[0, 0] and grid[2, 1] and grid.sum() == 2
