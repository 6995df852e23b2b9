"""Hostile inputs to the trajectory, the fusion simulator and the mission writers (issue 19).

Each finding has a regression test here: a speed profile never stalls on a leg between two stops
and what it calls feasible `check()` accepts (property test over random polylines and vehicles);
sample counts are refused before anything is allocated and a failed allocation is a MemoryError
(children under RLIMIT_AS, the pattern of tests/test_interrupt.py); no NaN leaves the fusion or
the writers; a mission's waypoint count is bounded before the loop that makes them.
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from uavplan import export
from uavplan.flight import Vehicle, check, time_parametrize
from uavplan.geo import GeoFrame

SETTINGS = settings(deadline=None, max_examples=100, suppress_health_check=[HealthCheck.too_slow])
QUAD = Vehicle(3.0, 1.5, 1.0, 0.8)
EARTH = GeoFrame(47.397742, 8.545594, 488.0, cell_size=2.0)


# --- finding 2: a leg between two stops ------------------------------------------------------


def test_a_leg_between_two_stops_is_flown_from_rest_to_rest(tmp_path):
    """The issue's square: three 4 m legs, two 90-degree corners (stops). Each leg is flown from
    rest to rest at max_accel 1.5 (peak sqrt(2 * 1.5 * 2) = sqrt 6 < max_speed 3, at the midpoint,
    which max_step = 2 makes a sample): 2 sqrt(6) / 1.5 s per leg."""
    tr = time_parametrize([[0, 0], [4, 0], [4, 4], [0, 4]], QUAD, max_step=2.0)
    assert tr.feasible
    assert tr.duration == pytest.approx(3 * 2 * math.sqrt(6) / 1.5, rel=1e-12)
    assert tr.speed.max() == pytest.approx(math.sqrt(6), rel=1e-12)
    corners = [i for i, c in enumerate(tr.cells.tolist()) if c in ([4.0, 0.0], [4.0, 4.0])]
    assert tr.speed[corners].tolist() == [0.0, 0.0]
    assert check(tr, QUAD) == ()
    doc = export.write_geojson(tr, EARTH, tmp_path / "square.geojson")
    assert doc["properties"]["times_s"][-1] == pytest.approx(tr.duration)


def test_a_reversal_is_a_stop_and_the_legs_around_it_are_flown():
    tr = time_parametrize([[0, 0, 0], [5, 0, 0], [1, 0, 0]], QUAD)
    assert tr.feasible and math.isfinite(tr.duration)
    assert tr.speed[np.argmax(tr.cells[:, 0])] == 0.0
    assert check(tr, QUAD) == ()


def test_a_fixed_wing_leg_too_short_for_min_speed_is_a_violation_not_infinity():
    plane = Vehicle(15.0, 3.0, 3.0, 3.0, min_speed=8.0)
    tr = time_parametrize([[0, 0], [4, 0], [4, 4], [0, 4]], plane, cell_size=0.5)
    assert math.isfinite(tr.duration) and not tr.feasible
    assert {v.limit for v in tr.violations} == {"min_speed"}


def _legs(draw, ndim):
    kind = draw(st.sampled_from(["repeat", "reverse", "tiny", "normal", "huge"]))
    # Components 0 or at least 1e-6: legs down to 1e-12 m, not subnormal ones.
    component = st.just(0.0) | st.floats(1e-6, 1) | st.floats(-1, -1e-6)
    direction = np.array(draw(st.lists(component, min_size=ndim, max_size=ndim)))
    scale = {"repeat": 0.0, "reverse": 1.0, "tiny": draw(st.floats(1e-6, 1e-3)), "normal": draw(st.floats(0.05, 50)), "huge": draw(st.floats(1e3, 1e5))}
    return kind, direction, scale[kind]


@st.composite
def polylines(draw):
    ndim = draw(st.sampled_from([2, 3]))
    points = [np.array(draw(st.lists(st.floats(-100, 100), min_size=ndim, max_size=ndim)))]
    last = np.ones(ndim)
    for _ in range(draw(st.integers(1, 8))):
        kind, direction, scale = _legs(draw, ndim)
        if kind == "reverse":
            step = -last * draw(st.floats(0.1, 2.0))
        else:
            step = direction * scale
        if np.linalg.norm(step) > 0:
            last = step
        points.append(points[-1] + step)
    pts = np.array(points)
    if len(np.unique(pts, axis=0)) < 2:
        pts = np.vstack([pts, pts[-1] + 1.0])
    return pts


def _limit(draw):
    return draw(st.floats(1e-2, 1e3))


@st.composite
def vehicles(draw):
    top = _limit(draw)
    return Vehicle(
        top,
        _limit(draw),
        _limit(draw),
        _limit(draw),
        max_lateral_accel=draw(st.none() | st.floats(1e-2, 1e3)),
        min_turn_radius=draw(st.none() | st.floats(1e-2, 1e3)),
        min_speed=draw(st.sampled_from([0.0, 0.0, 0.3])) * top,
    )


@SETTINGS
@given(polylines(), vehicles(), st.sampled_from([None, 0.5, 7.0]), st.sampled_from([0.01, 1.0, 30.0]))
def test_every_profile_is_finite_increasing_and_checked_by_check(path, vehicle, max_step, cell_size):
    length = np.linalg.norm(np.diff(path, axis=0), axis=1).sum() * cell_size
    step = vehicle.max_speed**2 / (2 * vehicle.max_accel) / 20 if max_step is None else max_step
    if length / step > 2e5:
        # Within the limit but slow to test: the refusal above the limit has its own test.
        max_step = length / 2e5
    try:
        tr = time_parametrize(path, vehicle, cell_size=cell_size, max_step=max_step)
    except ValueError as e:
        # Only a refused sample count (a named argument); nothing else may be refused.
        assert str(e).startswith("max_step:"), e
        return
    assert math.isfinite(tr.duration) and tr.duration > 0
    assert (np.diff(tr.t) > 0).all()
    for a in (tr.t, tr.position, tr.cells, tr.speed, tr.velocity, tr.acceleration):
        assert np.isfinite(a).all()
    assert (tr.speed <= vehicle.max_speed * (1 + 1e-12)).all()
    if tr.feasible:
        assert check(tr, vehicle) == (), check(tr, vehicle)[:3]


# --- finding 3: sample counts and allocations -------------------------------------------------


@pytest.mark.parametrize(
    ("options", "named"),
    [
        ({"vehicle": Vehicle(3.0, 1e20, 1.0, 0.8)}, "max_step: the default max_step"),
        ({"max_step": 1e-300}, "max_step: max_step = 1e-300 m"),
        ({"cell_size": 1e300}, "cell_size: 1e+300 m per cell"),
        ({"cell_size": 1e90}, "max_step:"),
    ],
)
def test_an_absurd_sample_count_is_refused_naming_the_argument(options, named):
    """In a child under RLIMIT_AS: refused before any allocation (they used to abort, -6)."""
    out = _child(
        "from uavplan.flight import Vehicle, time_parametrize\n"
        f"options = {options!r}\n"
        "vehicle = options.pop('vehicle', Vehicle(3.0, 1.5, 1.0, 0.8))\n"
        "try:\n    time_parametrize([[0, 0], [4, 0], [4, 4]], vehicle, **options)\n"
        "except ValueError as e:\n    print('ValueError:', e)\n"
    )
    assert out.startswith("ValueError: " + named), out


def test_a_vehicle_beyond_the_span_is_refused():
    with pytest.raises(ValueError, match="^max_accel: expected a number from 1e-100 to 1e"):
        Vehicle(3.0, 1e101, 1.0, 0.8)


def test_a_long_obstacle_history_is_a_memory_error():
    """100000 moving obstacles: the history of their positions (16 bytes each per iteration)
    outgrows the cap after some 160 iterations: a MemoryError (it used to abort), and the
    interpreter goes on."""
    out = _child(
        "f = uavplan.methods.fusion\n"
        "obstacles = [f.MovingObstacle.bounce(radius=0.5, position=(50.0 + (k % 50) * 0.5, 150.0), velocity=(0.0, 0.1))"
        " for k in range(100000)]\n"
        "try:\n    f.run_fusion(np.zeros((200, 200), bool), (2, 2), (197, 2), obstacles)\n    print('finished')\n"
        "except MemoryError as e:\n    print('MemoryError:', e)\n",
        headroom=2**28,
    )
    assert out.startswith("MemoryError: out of memory: obstacle positions: cannot allocate"), out


# --- finding 4: no NaN out ------------------------------------------------------------------


@pytest.mark.parametrize(
    ("field", "value"),
    [("influence_distance", 1e200), ("repulsion_width", 1e-300), ("repulsive_gain", 1e300), ("attractive_gain", 1e-300)],
)
def test_a_field_parameter_beyond_the_finite_range_is_refused(field, value):
    from uavplan.methods.fusion import FusionConfig

    with pytest.raises(ValueError, match=f"^{field}: "):
        FusionConfig(**{field: value})


def test_the_fusion_never_returns_a_nan_path():
    """Seeded flights near the ends of the accepted field ranges: every flown position finite,
    or a ValueError (never a NaN path with collisions = 0)."""
    from uavplan.methods.fusion import FusionConfig, run_fusion

    rng = np.random.default_rng(0)
    grid = rng.random((40, 40)) < 0.15
    grid[:3, :3] = grid[-3:, -3:] = False
    for field in [
        {"influence_distance": 1e6},
        {"repulsion_width": 1e-6},
        {"repulsion_width": 1e-6, "influence_distance": 1e6},
        {"repulsive_gain": 1e100},
    ]:
        r = run_fusion(grid, (1, 1), (38, 38), 4, config=FusionConfig(**field), seed=1)
        assert np.isfinite(r.path).all(), field
        assert np.isfinite(r.obstacle_positions).all(), field


@pytest.mark.parametrize(
    ("call", "named"),
    [
        (lambda f: export.write_waypoints([[0, 0], [5, 5]], EARTH, f, altitude=math.nan), "altitude:"),
        (lambda f: export.write_qgc_plan([[0, 0], [5, 5]], EARTH, f, altitude=math.inf), "altitude:"),
        (lambda f: export.write_geojson([[0, 0], [5, 5]], EARTH, f, altitude=math.nan), "altitude:"),
        (lambda f: export.write_waypoints([[1e300, 0], [5, 5]], EARTH, f, altitude=10.0), "path:"),
        (lambda f: export.write_qgc_plan([[1e300, 0], [5, 5]], EARTH, f, altitude=10.0), "path:"),
        (lambda f: export.write_geojson([[1e300, 0], [5, 5]], EARTH, f), "path:"),
        (lambda f: export.write_waypoints([[0, 0], [5, 5]], EARTH, f, altitude=10.0, takeoff_altitude=1e309), "takeoff_altitude:"),
    ],
)
def test_a_writer_refuses_a_non_finite_coordinate_naming_the_argument(call, named, tmp_path):
    out = tmp_path / "mission"
    with pytest.raises(ValueError, match=f"^{named}"):
        call(out)
    assert not out.exists()


def test_a_frame_too_large_for_the_earth_is_refused_where_it_enters():
    with pytest.raises(ValueError, match="^cell_size: "):
        GeoFrame(47.0, 8.0, 488.0, cell_size=1e300)
    with pytest.raises(ValueError, match="^cells: "):
        EARTH.to_geodetic([[1e300, 0]])


# --- finding 5: the waypoint count is bounded before the loop --------------------------------


@pytest.mark.parametrize("writer", [export.write_waypoints, export.write_qgc_plan])
def test_a_tiny_spacing_is_refused_before_the_loop(writer, tmp_path):
    """max_spacing 1e-300 m on a 14 m leg would make 1.4e301 waypoints (it used to loop for
    minutes): the count is known before any is made, so it is refused at once, with or without
    max_count."""
    with pytest.raises(ValueError, match=r"^max_count: the path needs 1\.4\d*e\+301 waypoints, more than max_count=100"):
        writer([[0, 0], [5, 5]], EARTH, tmp_path / "m", altitude=10.0, max_spacing=1e-300, max_count=100)
    with pytest.raises(ValueError, match=r"^max_spacing: 1e-300 m gives 1\.4\d*e\+301 waypoints"):
        writer([[0, 0], [5, 5]], EARTH, tmp_path / "m", altitude=10.0, max_spacing=1e-300)


def test_the_spacing_count_is_exact():
    """Legs of 20 m and 16 m at a spacing of 5 m: 4 + 4 pieces, 9 waypoints, evenly spaced."""
    pts = export.mission_waypoints([[0, 0], [10, 0], [10, 8]], EARTH, max_spacing=5.0, max_count=9)
    assert pts.tolist() == [[0, 0], [2.5, 0], [5, 0], [7.5, 0], [10, 0], [10, 2], [10, 4], [10, 6], [10, 8]]
    with pytest.raises(ValueError, match="^max_count: the path needs 9 waypoints"):
        export.mission_waypoints([[0, 0], [10, 0], [10, 8]], EARTH, max_spacing=5.0, max_count=8)


# --- helpers ---------------------------------------------------------------------------------

CHILD = """
import resource
import numpy as np
import uavplan
with open("/proc/self/status") as f:
    size = next(int(line.split()[1]) * 1024 for line in f if line.startswith("VmSize:"))
limit = size + {headroom}
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
{body}
"""


def _child(body: str, headroom: int = 2**30) -> str:
    """Runs `body` in a child interpreter whose address space may grow by `headroom` bytes; its
    output (a crash fails the test with the child's stderr)."""
    if not sys.platform.startswith("linux"):
        pytest.skip("reads /proc/self/status")
    code = CHILD.format(headroom=headroom, body=body)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600, check=False)
    assert out.returncode == 0, f"child ended with {out.returncode}: {out.stderr[-2000:]}"
    return out.stdout

