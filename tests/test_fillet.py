"""postprocess.fillet: a smoother with a curvature bound. Every corner becomes the arc of radius
1/max_curvature tangent to both legs; checked here against the geometry by hand (a right angle
is a quarter circle about a known centre), against a discrete curvature estimate of the samples,
against the radius guarantee, and where the bound cannot be kept (the result says so)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from uavplan import clearance
from uavplan.methods import improved_2d, mission_3d, plan_3d
from uavplan.postprocess import fillet

SETTINGS = settings(deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow])
SAGITTA = 0.05  # the core's bound on the distance between an arc and its chords


def discrete_curvature(points: np.ndarray) -> np.ndarray:
    """Turn angle at each sample over the mean of its two chords: for samples of a circle of
    radius R every dphi apart this is dphi / (2 R sin(dphi / 2)), just above 1/R."""
    u, w = points[1:-1] - points[:-2], points[2:] - points[1:-1]
    nu, nw = np.linalg.norm(u, axis=1), np.linalg.norm(w, axis=1)
    cos = np.clip(np.einsum("ij,ij->i", u, w) / (nu * nw), -1.0, 1.0)
    return np.arccos(cos) / (0.5 * (nu + nw))


@st.composite
def polylines(draw, ndim: int = 2):
    """Polylines with long legs (at least 12 cells) and turns below 150 degrees, on a free grid."""
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    pts = [np.full(ndim, 20.0)]
    heading = rng.normal(size=ndim)
    for _ in range(draw(st.integers(1, 5))):
        turn = rng.normal(size=ndim)
        heading = heading / np.linalg.norm(heading) + 0.8 * turn / np.linalg.norm(turn)
        pts.append(pts[-1] + heading / np.linalg.norm(heading) * rng.uniform(12, 20))
    p = np.array(pts)
    return p - p.min(axis=0) + 3.0


@SETTINGS
@given(polylines(), st.floats(0.2, 2.0))
def test_the_curvature_never_exceeds_the_bound(waypoints, k):
    grid = np.zeros(tuple(int(v) + 4 for v in waypoints.max(axis=0)), bool)
    f = fillet(grid, waypoints, max_curvature=k)
    if f.fallback:
        assert "leg from waypoint" in f.reason or "turns back" in f.reason
        return
    assert f.collision_free and f.max_curvature == (k if len(waypoints) > 2 else 0.0)
    np.testing.assert_array_equal(f.points[[0, -1]], waypoints[[0, -1]])
    r = 1.0 / k
    step = 2 * math.acos(1 - SAGITTA / r) if SAGITTA < r else math.pi / 2
    bound = step / (2 * r * math.sin(step / 2))  # the estimate on the arc itself
    assert discrete_curvature(f.points).max(initial=0.0) <= bound * (1 + 1e-9)
    # Never longer than the polyline (an arc is shorter than its two tangent lengths).
    assert f.length <= np.linalg.norm(np.diff(waypoints, axis=0), axis=1).sum() + 1e-9


def test_a_right_angle_is_a_quarter_circle_about_its_centre():
    grid = np.zeros((40, 40), bool)
    f = fillet(grid, [[2.0, 2.0], [30.0, 2.0], [30.0, 30.0]], max_curvature=0.1)
    assert not f.fallback and f.max_curvature == 0.1
    # Radius 10: the arc runs from (20, 2) to (30, 12) about the centre (20, 12).
    arc = f.points[(f.points[:, 0] >= 20) & (f.points[:, 1] <= 12)]
    np.testing.assert_allclose(np.hypot(arc[:, 0] - 20, arc[:, 1] - 12), 10.0, atol=1e-9)
    assert arc[0].tolist() == pytest.approx([20.0, 2.0]) and arc[-1].tolist() == pytest.approx([30.0, 12.0])
    # 18 + 18 straight and a quarter circle of radius 10, its chords a little shorter.
    assert 18 + 18 + 5 * math.pi - 0.05 < f.length < 18 + 18 + 5 * math.pi


@SETTINGS
@given(st.integers(0, 2**32 - 1), st.sampled_from([0.5, 1.0]))
def test_with_a_radius_the_fillet_keeps_it(seed, radius):
    rng = np.random.default_rng(seed)
    grid = rng.random((60, 60)) < 0.03
    grid[:6, :6] = grid[-6:, -6:] = False
    r = improved_2d(grid, (2, 2), (57, 57), radius=radius, max_curvature=0.25)
    if not r.found:
        return
    assert clearance(grid, r.path) >= radius - 1e-9
    if not r.smooth.fallback:
        # The bound where a corner was rounded; a straight pruned path has none to round.
        assert r.smooth.max_curvature == (0.25 if len(r.pruned) > 2 else 0.0)
    else:
        assert r.smooth.reason and np.array_equal(r.path, r.pruned)


def test_where_the_bound_cannot_be_kept_the_result_says_so():
    grid = np.zeros((40, 40), bool)
    short = fillet(grid, [[2.0, 2.0], [5.0, 2.0], [5.0, 30.0]], max_curvature=0.1)
    assert short.fallback and "leg from waypoint 0 to 1" in short.reason
    assert math.isinf(short.max_curvature) and short.points.tolist() == [[2, 2], [5, 2], [5, 30]]
    back = fillet(grid, [[2.0, 2.0], [30.0, 2.0], [10.0, 2.0]], max_curvature=0.1)
    assert back.fallback and "turns back" in back.reason
    walled = np.zeros((40, 40), bool)
    walled[27, 4] = True  # inside the corner's arc of radius 10, clear of the polyline
    blocked = fillet(walled, [[2.0, 2.0], [30.0, 2.0], [30.0, 30.0]], max_curvature=0.1)
    assert blocked.fallback and "no room" in blocked.reason and blocked.collision_free
    straight = fillet(grid, [[2.0, 2.0], [10.0, 2.0], [20.0, 2.0]], max_curvature=1.0)
    assert not straight.fallback and straight.max_curvature == 0.0
    with pytest.raises(ValueError, match="max_curvature"):
        fillet(grid, [[2.0, 2.0], [3.0, 2.0]], max_curvature=0.0)


def test_method_3_asks_for_the_bound_in_3d():
    grid = np.zeros((40, 40, 20), bool)
    grid[:, :, 0] = True
    grid[15:25, :30, :12] = True
    p = plan_3d(grid, (3, 3, 5), (36, 3, 5), max_curvature=0.3)
    assert p.found and p.smoothing == "fillet" and p.smoothing_note == ""
    assert clearance(grid, p.path) > 0
    m = mission_3d(grid, [(3, 3, 5), (36, 3, 5), (36, 36, 5)], max_curvature=0.3)
    assert m.found and m.smoothing in ("fillet", "polyline")
    if m.smoothing == "polyline":
        assert m.smoothing_note
    tight = plan_3d(grid, (3, 3, 5), (36, 3, 5), max_curvature=0.01)
    assert tight.smoothing == "polyline" and "curvature 0.01" in tight.smoothing_note
