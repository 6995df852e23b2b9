"""time_parametrize agrees with itself: finite differences of its positions and times against its
velocities and accelerations (issue 23, item 4), and the fixed-wing corner rule.

The differences are written here, independently of the core: a piece's mean velocity is its
chord over its duration, to be compared with the mean of its ends' velocities (exact for a
straight piece at constant acceleration); a sample's acceleration is the three-point second
divided difference of the positions, to be compared with the reported one within 5 % of the
vehicle's acceleration bound sqrt(max_accel^2 + max_lateral_accel^2), and kept within the
limits. The curves are checked against independent references: scipy's B-spline, the fillet's
length in closed form.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import uavplan
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from uavplan.flight import Trajectory, Vehicle, time_parametrize
from uavplan.methods import bezier
from uavplan.postprocess import bspline, fillet, prune_floyd

SETTINGS = settings(deadline=None, max_examples=8, suppress_health_check=[HealthCheck.too_slow])
#: The vehicle of issue 23's measurement.
QUAD = Vehicle(max_speed=8, max_accel=2.5, max_climb_rate=2, max_descent_rate=1.5, max_lateral_accel=3)
BOUND = math.hypot(QUAD.max_accel, QUAD.max_lateral_accel)  # 3.9 m/s^2
AGREE = 0.05


def differences(tr: Trajectory) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(chord velocity of each piece, the mean of its ends' velocities, second divided
    difference of the positions at each interior sample)."""
    dt = np.diff(tr.t)
    chord = np.diff(tr.position, axis=0) / dt[:, None]
    mean = 0.5 * (tr.velocity[1:] + tr.velocity[:-1])
    second = 2 * (chord[1:] - chord[:-1]) / (dt[1:] + dt[:-1])[:, None]
    return chord, mean, second


def assert_consistent(tr: Trajectory) -> None:
    chord, mean, second = differences(tr)
    speed = np.linalg.norm(mean, axis=1)
    assert (np.linalg.norm(chord - mean, axis=1) <= AGREE * speed + 1e-9).all(), "velocities disagree"
    reported = tr.acceleration[1:-1]
    error = np.linalg.norm(second - reported, axis=1)
    assert error.max() <= AGREE * BOUND, f"accelerations disagree by {error.max():.3f} m/s^2"
    # The reported accelerations keep the limits, and so do the differences (up to the 5 %).
    v = tr.velocity[1:-1]
    unit = v / np.maximum(np.linalg.norm(v, axis=1), 1e-300)[:, None]
    along = np.einsum("ij,ij->i", second, unit)
    across = np.linalg.norm(second - along[:, None] * unit, axis=1)
    assert np.abs(along).max() <= QUAD.max_accel * (1 + AGREE)
    assert across.max() <= QUAD.max_lateral_accel * (1 + AGREE)
    assert np.linalg.norm(tr.acceleration, axis=1).max() <= BOUND * (1 + 1e-9)
    assert np.linalg.norm(second, axis=1).max() <= np.linalg.norm(tr.acceleration, axis=1).max() * (1 + AGREE)


def holdout_path(seed: int):
    """A B-spline through a pruned A* path on a random 40 x 40 x 12 map (issue 23's maps)."""
    rng = np.random.default_rng(seed)
    grid = rng.random((40, 40, 12)) < 0.2
    start, goal = (1, 1, 2), (38, 38, 8)
    grid[start] = grid[goal] = False
    found = uavplan.astar(grid, start, goal)
    if not found.found:
        return None
    return bspline(grid, prune_floyd(grid, found.path))


@SETTINGS
@given(st.integers(0, 2**32 - 1))
def test_the_bspline_is_flown_as_its_curve_and_agrees_with_itself(seed):
    fit = holdout_path(seed)
    if fit is None:
        return
    tr = time_parametrize(fit, QUAD, cell_size=3.0)
    assert tr.feasible
    assert_consistent(tr)
    # The samples lie on the curve: scipy's uniform cubic B-spline on the same control points.
    interpolate = pytest.importorskip("scipy.interpolate")
    c = fit.control_points
    curve = interpolate.BSpline(np.arange(len(c) + 4, dtype=float), c, 3)
    dense = curve(np.linspace(3, len(c), 40 * len(c))) * 3.0
    gap = np.min(np.linalg.norm(tr.position[:, None, :] - dense[None], axis=2), axis=1)
    spacing = np.linalg.norm(np.diff(dense, axis=0), axis=1).max()
    assert gap.max() <= spacing
    assert tr.length >= np.linalg.norm(np.diff(dense, axis=0), axis=1).sum() * (1 - 1e-9)


@SETTINGS
@given(st.integers(0, 2**32 - 1))
def test_its_samples_as_points_were_not(seed):
    # Issue 23's finding, kept: the same samples passed as points are flown as their polyline
    # resampled, whose corners a controller meets at up to 2x the lateral limit.
    fit = holdout_path(seed)
    if fit is None:
        return
    tr = time_parametrize(fit.points, QUAD, cell_size=3.0)
    _, _, second = differences(tr)
    assert tr.feasible and np.linalg.norm(second, axis=1).max() > BOUND


@st.composite
def corners(draw):
    """Waypoints on an empty 60 x 60 map with turns below 150 degrees and long legs."""
    heading = draw(st.floats(0, 2 * math.pi))
    pts = [np.array([30.0, 30.0])]
    for _ in range(draw(st.integers(2, 4))):
        heading += draw(st.floats(-2.5, 2.5))
        pts.append(pts[-1] + draw(st.floats(12.0, 20.0)) * np.array([math.cos(heading), math.sin(heading)]))
    return np.array(pts)


@SETTINGS
@given(corners(), st.floats(0.1, 0.4))
def test_a_fillet_is_flown_as_its_arcs(waypoints, curvature):
    grid = np.zeros((200, 200))
    arc = fillet(grid, waypoints + 70, max_curvature=curvature)
    if arc.fallback:
        return
    tr = time_parametrize(arc, QUAD, cell_size=1.0)
    assert tr.feasible
    assert_consistent(tr)
    # Its length in closed form: the legs less R tan(turn / 2) twice per corner, plus R turn.
    legs = np.diff(waypoints, axis=0)
    length = np.linalg.norm(legs, axis=1).sum()
    for u, w in zip(legs[:-1], legs[1:]):
        turn = math.atan2(abs(u[0] * w[1] - u[1] * w[0]), u @ w)
        length += (turn - 2 * math.tan(turn / 2)) / curvature
    assert tr.length == pytest.approx(length, rel=1e-6)  # an arc below 1e-6 of the coordinates is a point


@SETTINGS
@given(corners())
def test_a_bezier_is_flown_as_its_pieces(waypoints):
    b = bezier(np.zeros((200, 200)), waypoints + 70)
    tr = time_parametrize(b, QUAD, cell_size=1.0)
    assert tr.feasible
    assert_consistent(tr)
    np.testing.assert_allclose(tr.cells[[0, -1]], b.points[[0, -1]], atol=1e-9)


@SETTINGS
@given(corners(), st.floats(0.001, 0.1))
def test_a_fixed_wing_cannot_fly_a_polyline_corner(waypoints, bend):
    plane = Vehicle(25.0, 3.0, 4.0, 4.0, max_lateral_accel=15.0, min_turn_radius=5.0, min_speed=8.0)  # 8^2 / 5 <= 15
    # However gentle, a corner of points is a corner: no circle through its neighbours.
    gentle = np.array([[0.0, 0.0], [50.0, 0.0], [100.0, 50.0 * math.tan(bend)]])
    found = time_parametrize(gentle, plane).violations
    assert [(v.limit, v.value) for v in found if v.limit == "min_turn_radius"] == [("min_turn_radius", 0.0)]
    # Its curve flown at the turn radius is fine; a fallback polyline is not.
    grid = np.zeros((200, 200))
    arc = fillet(grid, waypoints + 70, max_curvature=1 / plane.min_turn_radius)
    tr = time_parametrize(arc, plane)
    if arc.fallback:
        assert any(v.limit == "min_turn_radius" and v.value == 0.0 for v in tr.violations)
    else:
        assert tr.feasible and tr.speed.min() >= plane.min_speed - 1e-9
    short = fillet(grid, [[70, 70], [75, 70], [75, 75]], max_curvature=0.01)
    assert short.fallback and not time_parametrize(short, plane).feasible
