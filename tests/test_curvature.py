"""The smoothers report the largest curvature of the continuous curve, not only at their samples:
checked against the curvature evaluated densely (2000 points per piece) from the curves' own
control points in matrix (B-spline) and Bernstein (Bezier) form, written here."""

from __future__ import annotations

from math import comb

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from uavplan.methods.terrain_3d import bezier
from uavplan.postprocess import bspline

SETTINGS = settings(deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow])
BASIS = np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]]) / 6.0
T = np.linspace(0.0, 1.0, 2001)


def curvature(d1: np.ndarray, d2: np.ndarray) -> np.ndarray:
    """|P' x P''| / |P'|^3, 0 where the speed all but vanishes (a clamped end, where rounding
    of the nearly parallel tiny derivatives would make up a curvature)."""
    d1 = np.pad(d1, ((0, 0), (0, 3 - d1.shape[1])))
    d2 = np.pad(d2, ((0, 0), (0, 3 - d2.shape[1])))
    speed = np.linalg.norm(d1, axis=1)
    fast = speed > 1e-4 * speed.max()
    k = np.zeros(len(speed))
    k[fast] = np.linalg.norm(np.cross(d1[fast], d2[fast]), axis=1) / speed[fast] ** 3
    return k


def bspline_dense_max(control: np.ndarray) -> float:
    v = np.stack([3 * T**2, 2 * T, np.ones_like(T), np.zeros_like(T)], axis=1)
    a = np.stack([6 * T, 2 * np.ones_like(T), np.zeros_like(T), np.zeros_like(T)], axis=1)
    return max(curvature(v @ BASIS @ control[k : k + 4], a @ BASIS @ control[k : k + 4]).max() for k in range(len(control) - 3))


def bernstein(n: int, u: np.ndarray) -> np.ndarray:
    return np.stack([comb(n, i) * u**i * (1 - u) ** (n - i) for i in range(n + 1)], axis=1)


def bezier_dense_max(controls: np.ndarray) -> float:
    best = 0.0
    for c in controls:
        n = len(c) - 1
        d1, d2 = n * np.diff(c, axis=0), n * (n - 1) * np.diff(c, n=2, axis=0)
        best = max(best, curvature(bernstein(n - 1, T) @ d1, bernstein(n - 2, T) @ d2).max())
    return best


@st.composite
def polylines(draw, ndim: int):
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    count = draw(st.integers(3, 7))
    return np.cumsum(rng.uniform(-4, 4, size=(count, ndim)) + np.r_[6.0, np.zeros(ndim - 1)], axis=0) + 2.0


@SETTINGS
@given(polylines(2), st.integers(1, 6))
def test_bspline_reports_the_continuous_maximum(waypoints, samples):
    grid = np.zeros((int(waypoints[:, 0].max()) + 8, int(np.abs(waypoints[:, 1]).max() * 2) + 16), bool)
    shifted = waypoints + np.r_[0.0, grid.shape[1] / 2]
    s = bspline(grid, shifted, samples_per_segment=samples)
    if s.fallback or not np.isfinite(s.max_curvature) or len(s.control_points) < 4:
        return
    dense = bspline_dense_max(s.control_points)
    # Never below the dense evaluation, and not above the true maximum (which dense approaches).
    assert s.max_curvature >= dense * (1 - 1e-9)
    assert s.max_curvature <= dense * (1 + 1e-3) + 1e-12


@SETTINGS
@given(polylines(3), st.sampled_from([3, 4, 5]))
def test_bezier_reports_the_continuous_maximum(waypoints, degree):
    hi = np.abs(waypoints).max() + 8
    grid = np.zeros((int(hi) * 2, int(hi) * 2, int(hi) * 2), bool)
    b = bezier(grid, waypoints + hi, degree=degree, spacing=2.0)
    assert b.outcome == "smooth"
    dense = bezier_dense_max(b.controls)
    assert b.max_curvature >= dense * (1 - 1e-9)
    assert b.max_curvature <= dense * (1 + 1e-3) + 1e-12


def test_a_coarse_sampling_no_longer_hides_the_peak():
    # One sample per segment sees the curve only at the knots; the peak lies between them.
    grid = np.zeros((40, 40), bool)
    s = bspline(grid, [[2.0, 2.0], [20.0, 3.0], [22.0, 30.0], [37.0, 31.0]], samples_per_segment=1)
    assert s.max_curvature == pytest.approx(bspline_dense_max(s.control_points), rel=1e-6)
