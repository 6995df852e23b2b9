"""uavplan.flight: the fastest speed profile within a vehicle's limits, and the limit check.

The trajectory is checked by finite differences written here, independently of the core: the
speed at every sample is rebuilt from positions and times alone (constant acceleration on every
piece: v_{i+1} = 2 |piece| / dt - v_i from the start speed), then speed, tangential and lateral
acceleration and the vertical rates are compared with the vehicle's limits. Time-optimality's
necessary condition: no constant time scaling (faster) keeps every limit.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from uavplan.flight import LimitViolation, Trajectory, Vehicle, check, time_parametrize
from uavplan.maps import paper_2d
from uavplan.methods import improved_2d
from uavplan.postprocess import fillet

SETTINGS = settings(deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow])
QUAD = Vehicle(max_speed=8.0, max_accel=2.0, max_climb_rate=2.5, max_descent_rate=1.5, max_lateral_accel=3.0)
SLACK = 1e-6


def rebuilt_speeds(tr: Trajectory, v0: float) -> np.ndarray:
    """Speeds at the samples from positions and times only (constant acceleration per piece)."""
    h = np.linalg.norm(np.diff(tr.position, axis=0), axis=1)
    dt = np.diff(tr.t)
    v = [v0]
    for hi, dti in zip(h, dt):
        v.append(max(2.0 * hi / dti - v[-1], 0.0))
    return np.asarray(v)


def circle_curvature(p: np.ndarray) -> np.ndarray:
    """Curvature of the circle through each turning sample and the neighbouring turning samples."""
    k = np.zeros(len(p))
    turning = []
    for i in range(1, len(p) - 1):
        u, w = p[i] - p[i - 1], p[i + 1] - p[i]
        sin = np.linalg.norm(np.cross(u, w)) / (np.linalg.norm(u) * np.linalg.norm(w))
        if sin > 1e-8 or u @ w <= 0:  # collinear up to the rounding of resampled points
            turning.append(i)
    for j, i in enumerate(turning):
        a = turning[j - 1] if j > 0 else 0
        b = turning[j + 1] if j + 1 < len(turning) else len(p) - 1
        u, w = p[i] - p[i - 1], p[i + 1] - p[i]
        if u @ w <= 0:
            k[i] = math.inf
            continue
        sin = np.linalg.norm(np.cross(u, w)) / (np.linalg.norm(u) * np.linalg.norm(w))
        k[i] = 2 * sin / np.linalg.norm(p[b] - p[a])
    return k


def utilisation(tr: Trajectory, vehicle: Vehicle, v0: float) -> float:
    """The largest ratio of a quantity to its limit along the trajectory (<= 1 when feasible)."""
    v = rebuilt_speeds(tr, v0)
    h = np.linalg.norm(np.diff(tr.position, axis=0), axis=1)
    dz = np.diff(tr.position[:, 2])
    dt = np.diff(tr.t)
    tangential = np.abs(np.diff(v**2)) / (2 * h)
    climb = np.where(dz > 0, dz / dt / vehicle.max_climb_rate, -dz / dt / vehicle.max_descent_rate)
    k = circle_curvature(tr.position)
    finite = np.isfinite(k)
    lateral = v[finite] ** 2 * k[finite] / (vehicle.max_lateral_accel or vehicle.max_accel)
    assert (v[~finite] < 1e-6).all(), "a turn of 90 degrees or more is flown at rest"
    return float(
        max(
            (v / vehicle.max_speed).max(),
            (tangential / vehicle.max_accel).max(),
            climb.max(),
            lateral.max(initial=0.0),
        )
    )


@st.composite
def smooth_paths(draw):
    """Densely sampled smooth 3D curves: a random Fourier curve in cell units."""
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 1, draw(st.integers(50, 400)))
    x = 40 * t + sum(rng.normal(0, 3) * np.sin((k + 1) * np.pi * t) for k in range(3))
    y = sum(rng.normal(0, 5) * np.sin((k + 1) * np.pi * t + rng.uniform(0, 6)) for k in range(3))
    z = 5 + sum(rng.normal(0, 2) * np.sin((k + 1) * np.pi * t) for k in range(2))
    return np.column_stack([x, y, z])


@SETTINGS
@given(smooth_paths(), st.floats(0.5, 3.0))
def test_the_profile_keeps_every_limit_and_cannot_be_uniformly_faster(path, cell_size):
    tr = time_parametrize(path, QUAD, cell_size=cell_size)
    assert tr.feasible
    assert np.all(np.diff(tr.t) > 0)
    assert tr.speed[0] == 0.0 and tr.speed[-1] == 0.0
    np.testing.assert_allclose(rebuilt_speeds(tr, 0.0), tr.speed, atol=1e-6 * QUAD.max_speed)
    used = utilisation(tr, QUAD, 0.0)
    assert used <= 1 + SLACK
    # Some limit is tight, so flying the same profile 2 % faster breaks one (time optimality's
    # necessary condition), and the check says so.
    assert used >= 1 - 1e-6
    assert check(tr, QUAD) == ()
    assert check(tr.cells, QUAD, t=tr.t / 1.02, cell_size=cell_size) != ()
    # The samples lie on the path: the same length, ends kept.
    np.testing.assert_allclose(tr.cells[[0, -1]], path[[0, -1]])
    scale = np.array([cell_size, cell_size, cell_size])
    assert tr.length == pytest.approx(np.linalg.norm(np.diff(path * scale, axis=0), axis=1).sum())


def test_a_straight_line_is_a_trapezoid():
    # 100 m, v = 8, a = 2: 16 m (4 s) up to speed, 68 m cruising (8.5 s), 16 m braking (4 s).
    tr = time_parametrize([[0, 0], [100, 0]], QUAD)
    assert tr.duration == pytest.approx(16.5, abs=1e-9)
    assert tr.speed.max() == pytest.approx(8.0)
    ramp = tr.position[:, 0] <= 16.0
    np.testing.assert_allclose(tr.speed[ramp], np.sqrt(2 * 2.0 * tr.position[ramp, 0]), atol=1e-9)
    # Too short to reach max_speed: 9 m is a triangle, peak sqrt(2 a 4.5) = sqrt 18 m/s, reached
    # after sqrt 18 / a seconds, so the flight lasts sqrt 18 s.
    tr = time_parametrize([[0, 0], [9, 0]], QUAD)
    assert tr.speed.max() == pytest.approx(math.sqrt(18))
    assert tr.duration == pytest.approx(math.sqrt(18))


def test_a_circle_is_flown_at_the_lateral_limit():
    radius = 12.0
    a = np.linspace(0, 1.5 * np.pi, 800)
    arc = np.column_stack([radius * np.cos(a), radius * np.sin(a)])
    cruise = math.sqrt(QUAD.max_lateral_accel * radius)  # 6 m/s < max_speed
    tr = time_parametrize(arc, QUAD, start_speed=cruise, end_speed=cruise)
    np.testing.assert_allclose(tr.speed, cruise, rtol=1e-9)
    assert tr.duration == pytest.approx(tr.length / cruise, rel=1e-9)
    assert tr.length == pytest.approx(1.5 * np.pi * radius, rel=1e-5)
    # At the arc's own samples (the turning points) the acceleration is v^2 / r, inward.
    turns = np.isin(tr.cells, arc).all(axis=1)
    turns[[0, -1]] = False
    inward = -tr.position[turns, :2] / radius
    lateral = np.einsum("ij,ij->i", tr.acceleration[turns, :2], inward)
    np.testing.assert_allclose(lateral, QUAD.max_lateral_accel, rtol=1e-6)


def test_climbing_and_descending_keep_the_vertical_rates():
    tr = time_parametrize([[0, 0, 0], [50, 0, 50], [100, 0, 0]], QUAD)
    dz = np.diff(tr.position[:, 2]) / np.diff(tr.t)
    assert dz.max() <= QUAD.max_climb_rate * (1 + 1e-9)
    assert -dz.min() <= QUAD.max_descent_rate * (1 + 1e-9)
    assert dz.max() == pytest.approx(QUAD.max_climb_rate)
    # The apex is a 90-degree turn: a stop.
    apex = np.argmax(tr.position[:, 2])
    assert tr.speed[apex] == 0.0


def test_a_fixed_wing_reports_what_it_cannot_fly():
    plane = Vehicle(25.0, 3.0, 4.0, 4.0, min_turn_radius=40.0, min_speed=12.0)
    a = np.linspace(0, np.pi / 2, 200)
    tight = np.column_stack([20 * np.cos(a), 20 * np.sin(a)])
    tr = time_parametrize(tight, plane)
    assert not tr.feasible
    kinds = {v.limit for v in tr.violations}
    assert "min_turn_radius" in kinds and "min_speed" in kinds  # sqrt(3 * 20) < 12
    # Points are a polyline: a fixed wing cannot fly its corners, however gentle. The curve
    # itself (a fillet's arc of 80 m) it can.
    wide = np.column_stack([80 * np.cos(a), 80 * np.sin(a)])
    assert {v.limit for v in time_parametrize(wide, plane).violations} == {"min_turn_radius"}
    arc = fillet(np.zeros((100, 100)), [[0, 0], [90, 0], [90, 90]], max_curvature=1 / 80)
    ok = time_parametrize(arc, plane)
    assert ok.feasible and ok.speed.min() >= 12.0 - 1e-9
    corner = check([[0, 0], [10, 0], [10, 10]], plane)
    assert [v.limit for v in corner] == ["min_turn_radius"]
    assert "min_turn_radius" in str(corner[0])


def test_check_finds_each_limit_on_a_timed_path():
    path = np.array([[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [20.0, 0.0, 10.0]])
    # 10 m in 0.5 s is 20 m/s; the climb 10 m in 1 s is 10 m/s.
    found = check(path, QUAD, t=[0.0, 0.5, 1.5])
    assert isinstance(found[0], LimitViolation)
    assert {v.limit for v in found} >= {"max_speed", "max_climb_rate", "max_accel"}
    slow = check(path, QUAD, t=[0.0, 10.0, 30.0])
    assert slow == ()


def test_method_1_paths_get_a_feasible_trajectory():
    grid, start, goal = paper_2d(20, "complex")
    result = improved_2d(grid, start, goal)
    # Its points flown as a polyline (the curve itself: tests/test_flight_consistency.py).
    tr = time_parametrize(result.path, QUAD, cell_size=2.0)
    assert tr.feasible and check(tr, QUAD) == ()
    assert utilisation(tr, QUAD, 0.0) <= 1 + SLACK


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"max_speed": 0.0, "max_accel": 1, "max_climb_rate": 1, "max_descent_rate": 1}, "max_speed"),
        ({"max_speed": 1, "max_accel": math.nan, "max_climb_rate": 1, "max_descent_rate": 1}, "max_accel"),
        ({"max_speed": 1, "max_accel": 1, "max_climb_rate": -1, "max_descent_rate": 1}, "max_climb_rate"),
        ({"max_speed": 1, "max_accel": 1, "max_climb_rate": 1, "max_descent_rate": math.inf}, "max_descent_rate"),
        ({"max_speed": 1, "max_accel": 1, "max_climb_rate": 1, "max_descent_rate": 1, "min_turn_radius": 0}, "min_turn_radius"),
        ({"max_speed": 1, "max_accel": 1, "max_climb_rate": 1, "max_descent_rate": 1, "min_speed": 2}, "min_speed"),
    ],
)
def test_bad_vehicles_are_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Vehicle(**kwargs)


def test_bad_paths_and_arguments_are_named():
    with pytest.raises(ValueError, match="path"):
        time_parametrize([[0, 0]], QUAD)
    with pytest.raises(ValueError, match="path"):
        time_parametrize([[0, 0], [0, 0]], QUAD)
    with pytest.raises(ValueError, match="path"):
        time_parametrize([[0, 0], [math.nan, 1]], QUAD)
    with pytest.raises(ValueError, match="cell_size"):
        time_parametrize([[0, 0], [1, 1]], QUAD, cell_size=0)
    with pytest.raises(ValueError, match="start_speed"):
        time_parametrize([[0, 0], [1, 1]], QUAD, start_speed=100)
    with pytest.raises(TypeError, match="vehicle"):
        time_parametrize([[0, 0], [1, 1]], {"max_speed": 1})
    with pytest.raises(ValueError, match="t:"):
        check([[0, 0], [1, 1]], QUAD, t=[1.0, 0.5])
