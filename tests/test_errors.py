"""Bad input raises ValueError / TypeError / IndexError naming the argument; junk never panics.

pyo3 reports its own argument-conversion failures (a str where a float is wanted, ...) with the
argument's name in a PEP 678 note ("while processing 'weight'"), which tracebacks print after the
message; `message_of` reads both.
"""

import math
import warnings

import numpy as np
import pytest
import uavplan
from hypothesis import HealthCheck, event, example, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from uavplan import _core

# When a hypothesis test fails, its pytest plugin imports libcst to suggest an @example patch;
# libcst 1.0 warns on import (mypy_extensions.TypedDict is deprecated), and warnings-as-errors
# turns that into a pytest INTERNALERROR that hides the failure. Import it here, warning ignored.
with warnings.catch_warnings():
    warnings.filterwarnings("ignore", "mypy_extensions.TypedDict", DeprecationWarning)
    try:
        import libcst  # noqa: F401
    except ImportError:
        pass

GRID = np.zeros((5, 4), dtype=bool)
GRID[2, 2] = True  # the one blocked cell
GRID3 = np.zeros((3, 4, 5), dtype=bool)
GRID3[1, 1, 1] = True


def message_of(exc: BaseException) -> str:
    return "\n".join([str(exc), *getattr(exc, "__notes__", [])])


def check_raises(kind, name, func, *args, **kwargs):
    with pytest.raises(kind) as info:
        func(*args, **kwargs)
    assert name in message_of(info.value), message_of(info.value)
    return info.value


def astar_many_one(grid, start, goal, **options):
    """astar_many with a single query, so that every astar error case is also checked here."""
    return uavplan.astar_many(grid, [start], [goal], **options)


PLANNERS = pytest.mark.parametrize("plan", [uavplan.astar, astar_many_one], ids=["astar", "many"])


# --- grids ------------------------------------------------------------------------------------

BAD_GRIDS = [
    (ValueError, np.zeros(5)),
    (ValueError, np.zeros((2, 2, 2, 2))),
    (ValueError, np.zeros((2, 2, 2, 2), dtype=bool)),
    (ValueError, np.zeros((0, 5))),
    (ValueError, np.zeros((0, 5), dtype=bool)),
    (ValueError, np.zeros((3, 0, 2), dtype=np.uint8)),
    (ValueError, np.zeros((), dtype=bool)),
    (TypeError, np.array([["a", "b"], ["c", "d"]])),
    (TypeError, np.array([[b"a", b"b"], [b"c", b"d"]])),
    (TypeError, np.zeros((3, 3), dtype=object)),
    (TypeError, np.array([[0, None], [1, 0]], dtype=object)),
    (TypeError, np.zeros((3, 3), dtype="datetime64[s]")),
    (TypeError, np.zeros((3, 3), dtype=[("a", "i4"), ("b", "f8")])),
    (TypeError, [[0, 1], [1]]),  # ragged
    (TypeError, "grid"),
    (TypeError, None),
]


@pytest.mark.parametrize("kind, grid", BAD_GRIDS, ids=lambda v: getattr(v, "__name__", None))
def test_bad_grid(kind, grid):
    check_raises(kind, "grid", uavplan.OccupancyGrid, grid)
    check_raises(kind, "grid", uavplan.astar, grid, (0, 0), (1, 1))
    check_raises(kind, "grid", uavplan.astar_many, grid, [(0, 0)], [(1, 1)])
    check_raises(kind, "grid", uavplan.line_of_sight, grid, (0, 0), (1, 1))


@pytest.mark.parametrize("grid", [np.zeros(()), np.float64(1.0), 5, np.array(3, dtype=np.int32)])
def test_scalar_grid(grid):
    check_raises((ValueError, TypeError), "grid", uavplan.OccupancyGrid, grid)


# --- start and goal ------------------------------------------------------------------------

BAD_CELLS = [
    (ValueError, (0,)),
    (ValueError, (0, 0, 0)),
    (ValueError, ()),
    (TypeError, (1.5, 0)),
    (TypeError, (1.0, 0)),
    (TypeError, (np.float64(1.0), 0)),
    (TypeError, ("a", 0)),
    (TypeError, (None, 0)),
    (TypeError, (True, 0)),
    (TypeError, (math.nan, 0)),
    (TypeError, (0, math.inf)),
    (TypeError, np.array([1.0, 0.0])),
    (TypeError, "ab"),
    (TypeError, None),
    (TypeError, 3),
    (TypeError, 1.5),
    (IndexError, (-1, 0)),
    (IndexError, (0, -1)),
    (IndexError, (5, 0)),
    (IndexError, (0, 4)),
    (IndexError, (2**40, 0)),
    (IndexError, (2**70, 0)),
    (IndexError, (-(2**70), 0)),
    (IndexError, (np.uint64(2**64 - 1), 0)),
    (ValueError, (2, 2)),  # the blocked cell
]


@PLANNERS
@pytest.mark.parametrize("kind, cell", BAD_CELLS, ids=repr)
def test_bad_start_and_goal(plan, kind, cell):
    check_raises(kind, "start", plan, GRID, cell, (0, 0))
    check_raises(kind, "goal", plan, GRID, (0, 0), cell)
    # The message names the bad one of the two, not the other.
    err = check_raises(kind, "start", plan, uavplan.OccupancyGrid(GRID), cell, (4, 3))
    assert "goal" not in str(err)
    err = check_raises(kind, "goal", plan, uavplan.OccupancyGrid(GRID), (4, 3), cell)
    assert "start" not in str(err)


@PLANNERS
@pytest.mark.parametrize(
    "kind, cell",
    [
        (ValueError, (0, 0)),
        (ValueError, (0, 0, 0, 0)),
        (IndexError, (3, 0, 0)),
        (IndexError, (0, 0, 5)),
        (ValueError, (1, 1, 1)),
        (TypeError, (0, 0, 0.5)),
    ],
    ids=repr,
)
def test_bad_start_and_goal_3d(plan, kind, cell):
    check_raises(kind, "start", plan, GRID3, cell, (0, 0, 0))
    check_raises(kind, "goal", plan, GRID3, (0, 0, 0), cell)


def test_bad_cell_in_astar_many_names_the_query():
    err = check_raises(
        IndexError, "start", uavplan.astar_many, GRID, [(0, 0), (9, 0)], [(1, 1)] * 2
    )
    assert "query 1" in str(err)
    err = check_raises(
        ValueError, "goal", uavplan.astar_many, GRID, [(0, 0)] * 3, [(1, 1), (0, 1), (2, 2)]
    )
    assert "query 2" in str(err)
    check_raises(TypeError, "starts", uavplan.astar_many, GRID, [(0, 0), (0.5, 1)], [(1, 1)] * 2)
    check_raises(TypeError, "goals", uavplan.astar_many, GRID, [(0, 0)], None)
    check_raises(TypeError, "starts", uavplan.astar_many, GRID, (0, 0), [(1, 1), (1, 1)])


@pytest.mark.parametrize("n_starts, n_goals", [(1, 2), (2, 1), (0, 1), (3, 0)])
def test_astar_many_lengths_must_match(n_starts, n_goals):
    err = check_raises(
        ValueError, "starts", uavplan.astar_many, GRID, [(0, 0)] * n_starts, [(1, 1)] * n_goals
    )
    assert "goals" in str(err)


# --- options -------------------------------------------------------------------------------

BAD_OPTIONS = [
    (ValueError, "heuristic", {"heuristic": "diagonal"}),
    (ValueError, "heuristic", {"heuristic": "Octile"}),
    (ValueError, "heuristic", {"heuristic": ""}),
    (TypeError, "heuristic", {"heuristic": None}),
    (TypeError, "heuristic", {"heuristic": 1}),
    (ValueError, "weight", {"weight": 0.999}),
    (ValueError, "weight", {"weight": 0.0}),
    (ValueError, "weight", {"weight": -2.0}),
    (ValueError, "weight", {"weight": math.nan}),
    (ValueError, "weight", {"weight": math.inf}),
    (TypeError, "weight", {"weight": "2"}),
    (TypeError, "weight", {"weight": None}),
    (ValueError, "max_expansions", {"max_expansions": 0}),
    (ValueError, "max_expansions", {"max_expansions": -1}),
    (ValueError, "max_expansions", {"max_expansions": -(2**40)}),
    (TypeError, "max_expansions", {"max_expansions": 1.5}),
    (TypeError, "max_expansions", {"max_expansions": "10"}),
    (TypeError, "corner_cutting", {"corner_cutting": "yes"}),
    (TypeError, "corner_cutting", {"corner_cutting": None}),
]


@PLANNERS
@pytest.mark.parametrize("kind, name, options", BAD_OPTIONS, ids=repr)
def test_bad_options(plan, kind, name, options):
    check_raises(kind, name, plan, GRID, (0, 0), (4, 3), **options)


@PLANNERS
@pytest.mark.parametrize(
    "name, options",
    [("weight", {"weight": 10**400}), ("max_expansions", {"max_expansions": -(2**70)})],
    ids=["weight=10**400", "max=-2**70"],
)
def test_huge_int_options(plan, name, options):
    check_raises((ValueError, TypeError), name, plan, GRID, (0, 0), (4, 3), **options)


@PLANNERS
@pytest.mark.parametrize("budget", [2**63, 2**70], ids=["2**63", "2**70"])
def test_budgets_beyond_u64_mean_unlimited(plan, budget):
    out = plan(GRID, (0, 0), (4, 3), max_expansions=budget)
    results = out if isinstance(out, list) else [out]
    assert all(r.status == "found" for r in results)


@pytest.mark.parametrize(
    "kind, name, options",
    [
        (ValueError, "weighting", {"weighting": "exponential"}),
        (ValueError, "neighborhood", {"neighborhood": "four"}),
        (ValueError, "max_iterations", {"weighting": "adaptive"}),
        (ValueError, "max_iterations", {"weighting": "adaptive", "max_iterations": 0}),
        (ValueError, "w_max", {"weighting": "adaptive", "max_iterations": 9, "w_max": 0.5}),
        (ValueError, "w_min", {"weighting": "adaptive", "max_iterations": 9, "w_min": -1.0}),
        (ValueError, "w_max", {"weighting": "adaptive", "max_iterations": 9, "w_max": math.nan}),
        (ValueError, "max_iterations", {"weighting": "adaptive", "max_iterations": -1}),
        (ValueError, "max_expansions", {"max_expansions": 0, "neighborhood": "five"}),
    ],
    ids=repr,
)
def test_bad_core_search_options(kind, name, options):
    check_raises(kind, name, _core.search, GRID, (0, 0), (4, 3), **options)


@pytest.mark.parametrize(
    "name, options",
    [
        ("neighborhood", {"neighborhood": "five"}),
        ("neighborhood", {"neighborhood": "five_strict"}),
        ("weighting", {"weighting": "obstacle_ratio"}),
    ],
    ids=repr,
)
def test_2d_only_options_in_3d(name, options):
    check_raises(ValueError, name, _core.search, GRID3, (0, 0, 0), (2, 3, 4), **options)


# --- line of sight ---------------------------------------------------------------------------

BAD_POINTS = [
    (ValueError, (math.nan, 0.0)),
    (ValueError, (0.0, math.nan)),
    (ValueError, (math.inf, 0.0)),
    (ValueError, (0.0, -math.inf)),
    (ValueError, (0.0,)),
    (ValueError, (0.0, 0.0, 0.0)),
    (IndexError, (-0.51, 0.0)),
    (IndexError, (0.0, -0.75)),
    (IndexError, (4.51, 0.0)),
    (IndexError, (0.0, 3.6)),
    (IndexError, (1e300, 0.0)),
    (IndexError, (2**70, 0)),
    (TypeError, ("a", 0.0)),
    (TypeError, (None, 0.0)),
    (TypeError, (True, 0.0)),
    ((TypeError, ValueError), (10**400, 0.0)),
    (TypeError, (1j, 0.0)),
    (TypeError, "ab"),
    (TypeError, None),
    (TypeError, 1.0),
]


@pytest.mark.parametrize("kind, point", BAD_POINTS, ids=repr)
def test_bad_line_of_sight_points(kind, point):
    check_raises(kind, "a", uavplan.line_of_sight, GRID, point, (1.0, 1.0))
    check_raises(kind, "b", uavplan.line_of_sight, GRID, (1.0, 1.0), point)
    check_raises(kind, "a", uavplan.line_of_sight, GRID, point, (1.0, 1.0), corner_cutting=True)


def test_line_of_sight_extent_is_inclusive():
    for point, cell in [
        ((-0.5, -0.5), (0, 0)),
        ((4.5, 3.5), (4, 3)),
        ((-0.5, 3.5), (0, 3)),
        ((4.5, -0.5), (4, 0)),
    ]:
        assert uavplan.line_of_sight(GRID, point, cell, corner_cutting=True)
        assert not uavplan.line_of_sight(GRID, point, cell)  # the corner touches outside cells
    check_raises(IndexError, "b", uavplan.line_of_sight, GRID3, (0, 0, 0), (0, 0, 4.6))
    check_raises(ValueError, "a", uavplan.line_of_sight, GRID3, (0, 0), (0, 0, 1))
    check_raises(
        TypeError, "corner_cutting", uavplan.line_of_sight, GRID, (0, 0), (1, 1), corner_cutting=1
    )


# --- inflate and metrics -----------------------------------------------------------------------


@pytest.mark.parametrize(
    "kind, radius",
    [
        (ValueError, -1.0),
        (ValueError, -1e-12),
        (ValueError, math.nan),
        (ValueError, math.inf),
        (ValueError, -math.inf),
        (TypeError, "1"),
        (TypeError, None),
    ],
    ids=repr,
)
def test_bad_inflate_radius(kind, radius):
    check_raises(kind, "radius", uavplan.OccupancyGrid(GRID).inflate, radius)
    check_raises(kind, "radius", uavplan.OccupancyGrid(GRID3).inflate, radius)


def test_huge_int_inflate_radius():
    check_raises((ValueError, TypeError), "radius", uavplan.OccupancyGrid(GRID).inflate, 10**400)


@pytest.mark.parametrize(
    "path",
    [
        np.zeros(3),
        np.zeros((3, 1)),
        np.zeros((3, 4)),
        np.zeros((2, 2, 2)),
        [[0, 0], [math.nan, 1]],
        [[0, 0], [math.inf, 1]],
    ],
    ids=repr,
)
def test_bad_metrics_path(path):
    check_raises(ValueError, "path", uavplan.metrics.path_length, path)
    check_raises(ValueError, "path", uavplan.metrics.turning_angle, path)


# --- junk never gets further than a clean exception ------------------------------------------

ACCEPTED = (ValueError, TypeError, IndexError)


def outcome(func, *args, **kwargs):
    """The result, or None for an accepted exception; anything else (a Rust panic surfaces as
    pyo3_runtime.PanicException, a BaseException) fails the test."""
    try:
        value = func(*args, **kwargs)
    except ACCEPTED as exc:
        event(f"{func.__name__}: {type(exc).__name__}")
        return None
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # noqa: BLE001 - that is the point
        pytest.fail(f"{func.__name__} raised {type(exc).__module__}.{type(exc).__name__}: {exc!r}")
    event(f"{func.__name__}: result")
    return value


DTYPES = st.one_of(
    hnp.boolean_dtypes(),
    hnp.integer_dtypes(),
    hnp.unsigned_integer_dtypes(),
    hnp.floating_dtypes(),
    hnp.complex_number_dtypes(),
    hnp.datetime64_dtypes(),
    hnp.timedelta64_dtypes(),
    hnp.byte_string_dtypes(max_len=3),
    hnp.unicode_string_dtypes(max_len=3),
)
SHAPES = hnp.array_shapes(min_dims=0, max_dims=5, min_side=0, max_side=5)
ARRAYS = st.one_of(
    hnp.arrays(DTYPES, SHAPES),
    hnp.arrays(np.int64, SHAPES).map(lambda a: a.astype(object)),
    hnp.arrays(np.float64, SHAPES).map(np.asfortranarray),
    hnp.arrays(np.bool_, hnp.array_shapes(min_dims=2, max_dims=3, max_side=6)).map(
        lambda a: a[::-1]
    ),
)
NUMPY_SCALARS = st.sampled_from(
    [
        np.int64(2),
        np.int8(-1),
        np.uint64(2**64 - 1),
        np.float32(1.5),
        np.float64(np.nan),
        np.bool_(True),
        np.complex128(1 + 1j),
        np.datetime64("2020-01-01"),
        np.str_("1"),
    ]
)
SCALARS = st.one_of(
    st.integers(-3, 8),
    st.integers(),
    st.integers(min_value=2**62).flatmap(lambda n: st.sampled_from([n, -n])),
    st.floats(),
    st.floats(-1, 8),
    st.sampled_from([math.nan, math.inf, -math.inf, -0.0, 1e308, 5e-324, 10**400]),
    st.text(max_size=3),
    st.binary(max_size=3),
    st.none(),
    st.booleans(),
    st.complex_numbers(),
    NUMPY_SCALARS,
)
JUNK = st.recursive(
    st.one_of(SCALARS, ARRAYS),
    lambda inner: st.one_of(
        st.lists(inner, max_size=4),
        st.tuples(inner, inner),
        st.tuples(inner, inner, inner),
        st.dictionaries(st.integers(0, 3), inner, max_size=3),
    ),
    max_leaves=6,
)
# Mostly-plausible values, so that the junk in one argument reaches code past the others.
CELL2 = st.tuples(st.integers(-1, 5), st.integers(-1, 5))
CELL3 = st.tuples(st.integers(-1, 5), st.integers(-1, 5), st.integers(-1, 5))
CELLS = st.one_of(CELL2, CELL2, CELL3, JUNK)
POINT2 = st.tuples(st.floats(-0.75, 5), st.floats(-0.75, 5))
POINT3 = st.tuples(st.floats(-0.75, 5), st.floats(-0.75, 5), st.floats(-0.75, 5))
POINTS = st.one_of(POINT2, POINT2, POINT3, JUNK)
GRIDS = st.one_of(
    st.sampled_from([GRID, GRID3, uavplan.OccupancyGrid(GRID), uavplan.OccupancyGrid(GRID3)]),
    hnp.arrays(np.bool_, hnp.array_shapes(min_dims=2, max_dims=3, max_side=6)),
    JUNK,
)


def native(value) -> bool:
    """Not an integer beyond the i64 range (those are covered by test_junk_options_with_huge_ints)."""
    return not (isinstance(value, (int, np.integer)) and abs(int(value)) > 2**63 - 1)


def native_unsigned(value) -> bool:
    """Not an integer outside the u64 range (covered by the huge-int tests)."""
    return not (isinstance(value, (int, np.integer)) and not 0 <= int(value) < 2**64)


# Plausible options, so that junk in the grid and cells is what gets tested.
PLAUSIBLE_OPTIONS = st.fixed_dictionaries(
    {},
    optional={
        "heuristic": st.sampled_from(uavplan.HEURISTICS),
        "weight": st.floats(1, 5),
        "corner_cutting": st.booleans(),
        "max_expansions": st.one_of(st.none(), st.integers(1, 50)),
    },
)
# Junk options within the native ranges (i64, f64): these must be clean.
OPTIONS = st.fixed_dictionaries(
    {},
    optional={
        "heuristic": st.one_of(st.sampled_from(uavplan.HEURISTICS), JUNK),
        "weight": st.one_of(
            st.floats(), st.floats(1, 1e308), st.integers(-(2**63), 2**63 - 1), JUNK.filter(native)
        ),
        "corner_cutting": st.one_of(st.booleans(), JUNK),
        "max_expansions": st.one_of(
            st.none(), st.integers(-(2**63), 2**63 - 1), JUNK.filter(native)
        ),
    },
)
CORE_OPTIONS = st.fixed_dictionaries(
    {},
    optional={
        "weighting": st.one_of(
            st.sampled_from(["constant", "obstacle_ratio", "distance_ratio", "adaptive"]), JUNK
        ),
        "neighborhood": st.one_of(st.sampled_from(["full", "five", "five_strict"]), JUNK),
        "obstacle_factor": st.one_of(st.booleans(), JUNK),
        "dynamic_weight": st.one_of(st.booleans(), JUNK),
        "w_max": st.one_of(st.floats(), st.floats(0, 10), JUNK.filter(native)),
        "w_min": st.one_of(st.floats(), st.floats(0, 10), JUNK.filter(native)),
        "max_iterations": st.one_of(
            st.none(), st.integers(0, 2**64 - 1), JUNK.filter(native_unsigned)
        ),
    },
)
GOOD_QUERIES = st.sampled_from(
    [
        (GRID, (0, 0), (4, 3)),
        (GRID, (1, 1), (1, 1)),
        (uavplan.OccupancyGrid(GRID), (4, 0), (0, 3)),
        (GRID3, (0, 0, 0), (2, 3, 4)),
        (uavplan.OccupancyGrid(GRID3), (2, 0, 4), (0, 3, 0)),
    ]
)
JUNK_SETTINGS = settings(
    max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)


def check_result(r):
    assert isinstance(r, uavplan.PlanResult)
    assert r.status in ("found", "no_path", "budget_exhausted")
    assert r.path.ndim == 2 and r.path.dtype == np.int64
    assert r.found == (len(r.path) > 0) == math.isfinite(r.cost)


@JUNK_SETTINGS
@given(grid=GRIDS, start=CELLS, goal=CELLS, options=PLAUSIBLE_OPTIONS)
def test_junk_astar(grid, start, goal, options):
    r = outcome(uavplan.astar, grid, start, goal, **options)
    if r is not None:
        check_result(r)


@JUNK_SETTINGS
@given(query=GOOD_QUERIES, options=OPTIONS)
def test_junk_astar_options(query, options):
    r = outcome(uavplan.astar, *query, **options)
    if r is not None:
        check_result(r)


@JUNK_SETTINGS
@given(query=GOOD_QUERIES, options=CORE_OPTIONS, more=PLAUSIBLE_OPTIONS)
def test_junk_core_search_options(query, options, more):
    raw = outcome(_core.search, *query, **options, **more)
    if raw is not None:
        check_result(uavplan.PlanResult._from_core(raw))


@JUNK_SETTINGS
@given(
    grid=GRIDS,
    starts=st.one_of(st.lists(CELLS, max_size=4), JUNK),
    goals=st.one_of(st.lists(CELLS, max_size=4), JUNK),
    options=PLAUSIBLE_OPTIONS,
)
def test_junk_astar_many(grid, starts, goals, options):
    rs = outcome(uavplan.astar_many, grid, starts, goals, **options)
    if rs is not None:
        assert isinstance(rs, list) and len(rs) == len(starts) == len(goals)
        for r in rs:
            check_result(r)


@JUNK_SETTINGS
@given(grid=GRIDS, a=POINTS, b=POINTS, corner_cutting=st.one_of(st.booleans(), st.booleans(), JUNK))
def test_junk_line_of_sight(grid, a, b, corner_cutting):
    seen = outcome(uavplan.line_of_sight, grid, a, b, corner_cutting=corner_cutting)
    assert seen in (None, True, False)


@JUNK_SETTINGS
@given(
    array=st.one_of(ARRAYS, JUNK),
    radius=st.one_of(st.floats(), st.floats(0, 3), JUNK.filter(native)),
)
def test_junk_occupancy_grid(array, radius):
    g = outcome(uavplan.OccupancyGrid, array)
    if g is not None:
        assert g.ndim in (2, 3) and len(g.shape) == g.ndim
        flags = g.to_numpy()
        assert flags.shape == g.shape and flags.dtype == np.bool_
        assert g.blocked_count == int(flags.sum())
        np.testing.assert_array_equal(flags, np.asarray(array) != 0)
        grown = outcome(g.inflate, radius)
        if grown is not None:
            assert grown.shape == g.shape
            assert (grown.to_numpy() | ~flags).all()  # blocked cells stay blocked
        outcome(_core.squared_distance_to_obstacles, g)


@settings(max_examples=50, deadline=None)
@given(options=st.fixed_dictionaries({}, optional={"weight": JUNK, "max_expansions": JUNK}))
@example(options={"weight": 10**400})
@example(options={"max_expansions": 2**64})
def test_junk_options_with_huge_ints(options):
    outcome(uavplan.astar, GRID, (0, 0), (4, 3), **options)
