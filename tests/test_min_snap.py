"""uavplan.flight.corridor and min_snap: boxes, the polynomial and its certificates.

References written here, independently of the core: the minimum-snap (jerk) problem solved as a
dense equality-constrained quadratic program (NumPy, KKT system) on monomials in each piece's own
time; the distance of points to the blocked squares (cubes) and the grid's outside by NumPy
point-box distances; speeds and accelerations by finite differences of sampled positions. The
finite differences of a curve are averages of its derivatives, so their norms stay within the
derivatives' maxima: a certified trajectory must pass them exactly (up to rounding).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import uavplan
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from uavplan.flight import CertificateFailure, Corridor, PolyTrajectory, Trajectory, Vehicle, corridor, min_snap

SETTINGS = settings(deadline=None, max_examples=30, suppress_health_check=[HealthCheck.too_slow])
QUAD = Vehicle(max_speed=8.0, max_accel=2.5, max_climb_rate=2.0, max_descent_rate=1.5, max_lateral_accel=3.0)


def dense_min_snap(q: np.ndarray, durations: np.ndarray, s: int) -> list[np.ndarray]:
    """Per piece, per axis monomial coefficients in local time of the minimum-s trajectory: the
    QP min sum int (p^(s))^2 with p_i(0) = q_i, p_i(T_i) = q_{i+1}, C^(s-1) at the junctions and
    derivatives 1..s-1 zero at both ends, solved through its KKT system."""
    m, c = len(durations), 2 * s
    n = m * c
    big_q = np.zeros((n, n))
    for i, t in enumerate(durations):
        for k in range(s, c):
            for l in range(s, c):
                p = k + l - 2 * s + 1
                big_q[i * c + k, i * c + l] = math.perm(k, s) * math.perm(l, s) * t**p / p

    def row(i: int, t: float, j: int) -> np.ndarray:
        r = np.zeros(n)
        for k in range(j, c):
            r[i * c + k] = math.perm(k, j) * t ** (k - j)
        return r

    rows, rhs = [], []
    for i, t in enumerate(durations):
        rows += [row(i, 0.0, 0), row(i, t, 0)]
        rhs += [q[i], q[i + 1]]
    for j in range(1, s):
        rows += [row(0, 0.0, j), row(m - 1, durations[-1], j)]
        rhs += [np.zeros(q.shape[1])] * 2
        for i in range(1, m):
            rows.append(row(i - 1, durations[i - 1], j) - row(i, 0.0, j))
            rhs.append(np.zeros(q.shape[1]))
    a, b = np.array(rows), np.array(rhs)
    kkt = np.block([[2 * big_q, a.T], [a, np.zeros((len(a), len(a)))]])
    sol = np.linalg.solve(kkt, np.vstack([np.zeros((n, q.shape[1])), b]))
    return [sol[i * c : (i + 1) * c] for i in range(m)]


def dense_positions(coef: list[np.ndarray], durations: np.ndarray, t: np.ndarray) -> np.ndarray:
    breaks = np.concatenate(([0.0], np.cumsum(durations)))
    out = []
    for ti in t:
        i = min(np.searchsorted(breaks, ti, side="right") - 1, len(durations) - 1)
        u = ti - breaks[i]
        out.append(sum(coef[i][k] * u**k for k in range(len(coef[i]))))
    return np.array(out)


def obstacle_distance(grid: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Distance (cells) of each point to the blocked squares (cubes) and the grid's outside."""
    shape = np.array(grid.shape, dtype=float)
    border = np.minimum(pts + 0.5, shape - 0.5 - pts).min(axis=1)
    blocked = np.argwhere(grid).astype(float)
    if len(blocked) == 0:
        return np.maximum(border, 0.0)
    gap = np.maximum(np.abs(pts[:, None, :] - blocked[None, :, :]) - 0.5, 0.0)
    return np.minimum(np.sqrt((gap**2).sum(axis=2)).min(axis=1), np.maximum(border, 0.0))


def assert_certified_holds(tr: PolyTrajectory, grid: np.ndarray | None, radius: float, cell: np.ndarray) -> None:
    """Dense brute force: positions keep the radius, finite-difference speeds, climb and descent
    rates and accelerations stay within the limits."""
    dt = tr.duration / 4000
    t = np.linspace(0.0, tr.duration, 4001)
    p = tr.evaluate(t)
    d = len(cell)
    if grid is not None:
        dist = obstacle_distance(grid, p[:, :d] / cell)
        assert dist.min() >= radius * (1 - 1e-9) - 1e-9, f"clearance {dist.min()} < {radius}"
        if radius == 0:
            assert dist.min() > 0
    v = np.diff(p, axis=0) / dt
    a = np.diff(p, 2, axis=0) / dt**2
    lim = tr.vehicle
    slack = 1 + 1e-6
    assert np.linalg.norm(v, axis=1).max() <= lim.max_speed * slack
    assert np.linalg.norm(a, axis=1).max() <= min(lim.max_accel, lim.max_lateral_accel or lim.max_accel) * slack + 1e-6
    if d == 3:
        assert v[:, 2].max() <= lim.max_climb_rate * slack
        assert (-v[:, 2]).max() <= lim.max_descent_rate * slack


# ---------------------------------------------------------------- the polynomial


@pytest.mark.parametrize("order,s", [("snap", 4), ("jerk", 3)])
@given(data=st.data())
@SETTINGS
def test_solution_is_the_dense_qp_optimum(order, s, data):
    m = data.draw(st.integers(1, 6))
    d = data.draw(st.sampled_from([2, 3]))
    q = np.array(data.draw(st.lists(st.lists(st.floats(-20, 20), min_size=d, max_size=d), min_size=m + 1, max_size=m + 1)))
    durations = np.array(data.draw(st.lists(st.floats(0.5, 4.0), min_size=m, max_size=m)))
    tr = min_snap(q, QUAD, durations=durations, order=order)
    ref = dense_min_snap(q, durations, s)
    t = np.linspace(0, durations.sum(), 97)
    scale = 1 + np.abs(q).max()
    np.testing.assert_allclose(tr.evaluate(t)[:, :d], dense_positions(ref, durations, t), atol=1e-7 * scale)
    np.testing.assert_allclose(tr.durations, durations)


@pytest.mark.parametrize("order,s", [("snap", 4), ("jerk", 3)])
def test_boundary_conditions_and_waypoints(order, s):
    q = np.array([[0, 0, 0], [3, 1, 2], [5, 5, 1], [2, 7, 0]], dtype=float)
    tr = min_snap(q, QUAD, durations=[1.0, 2.0, 1.5], order=order, cell_size=2.0, vertical_cell=0.5)
    scale = np.array([2.0, 2.0, 0.5])
    np.testing.assert_allclose(tr.evaluate(tr.breaks), q * scale, atol=1e-9)
    for j in range(1, s):
        np.testing.assert_allclose(tr.evaluate(0.0, j), 0, atol=1e-9)
        np.testing.assert_allclose(tr.evaluate(tr.duration, j), 0, atol=1e-9)
    # Continuity (of the derivatives evaluate gives, up to 2s - 2) at the interior waypoints.
    eps = 1e-7
    for b in tr.breaks[1:-1]:
        for j in range(0, min(2 * s - 1, 5)):
            left, right = tr.evaluate(b - eps, j), tr.evaluate(b + eps, j)
            assert np.abs(left - right).max() <= 1e-3 * (1 + np.abs(left).max()), (j, left, right)


def test_evaluate_derivatives_match_finite_differences():
    tr = min_snap([[0, 0], [4, 3], [8, -2], [12, 4]], QUAD, cell_size=3.0)
    t = np.linspace(0.01, tr.duration - 0.01, 50)
    h = 1e-5
    for j in range(1, 5):
        fd = (tr.evaluate(t + h, j - 1) - tr.evaluate(t - h, j - 1)) / (2 * h)
        np.testing.assert_allclose(tr.evaluate(t, j), fd, atol=1e-4 * (1 + np.abs(fd).max()))
    assert tr.evaluate(1.0).shape == (3,) and tr.evaluate([[1.0, 2.0]]).shape == (1, 2, 3)


def test_sample_agrees_with_itself():
    """F2: finite differences of the samples agree with their velocities and accelerations."""
    tr = min_snap([[0, 0, 0], [10, 2, 3], [14, 12, 5], [3, 14, 1]], QUAD, cell_size=3.0)
    s = tr.sample(0.01)
    assert isinstance(s, Trajectory) and s.t[-1] == tr.duration and s.length == tr.length
    mid = 0.5 * (s.velocity[1:] + s.velocity[:-1])
    fd = np.diff(s.position, axis=0) / np.diff(s.t)[:, None]
    assert np.abs(fd - mid).max() <= 0.05 * np.abs(s.velocity).max()
    fa = np.diff(s.velocity, axis=0) / np.diff(s.t)[:, None]
    assert np.abs(fa - 0.5 * (s.acceleration[1:] + s.acceleration[:-1])).max() <= 0.05 * np.abs(s.acceleration).max()
    np.testing.assert_allclose(s.speed, np.linalg.norm(s.velocity, axis=1))
    np.testing.assert_allclose(s.cells, s.position / 3.0)
    # The length is the integral of the speed.
    assert abs(np.trapezoid(s.speed, s.t) - tr.length) <= 1e-3 * tr.length


@given(data=st.data())
@SETTINGS
def test_allocated_trajectories_are_certified_and_hold(data):
    d = data.draw(st.sampled_from([2, 3]))
    n = data.draw(st.integers(2, 7))
    q = np.array(data.draw(st.lists(st.lists(st.integers(0, 30), min_size=d, max_size=d), min_size=n, max_size=n)), float)
    assume(np.linalg.norm(np.diff(q, axis=0), axis=1).min() > 0)
    cell = data.draw(st.sampled_from([0.5, 1.0, 3.0]))
    order = data.draw(st.sampled_from(["snap", "jerk"]))
    tr = min_snap(q, QUAD, cell_size=cell, order=order)
    assert tr.certified and tr.feasible and not tr.failures
    assert_certified_holds(tr, None, 0.0, np.full(d, cell))


# ---------------------------------------------------------------- corridors


def random_grid(data, d: int) -> np.ndarray:
    shape = (14, 14) if d == 2 else (10, 10, 5)
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    return rng.random(shape) < data.draw(st.sampled_from([0.1, 0.2, 0.3]))


def planned(data, d: int, radii: tuple[float, ...]):
    """A radius drawn from ``radii``, a random grid and an A* path at that radius (pruned or not)."""
    radius = data.draw(st.sampled_from(radii))
    grid = random_grid(data, d)
    free = np.argwhere(~grid)
    assume(len(free) >= 2)
    i, j = data.draw(st.integers(0, len(free) - 1)), data.draw(st.integers(0, len(free) - 1))
    assume(i != j)
    res = uavplan.astar(grid, tuple(free[i]), tuple(free[j]), radius=radius)
    assume(res.found)
    path = res.path.astype(float)
    if data.draw(st.booleans()):
        path = uavplan.postprocess.prune_floyd(grid, path, radius=radius)
        path = getattr(path, "path", path)
    return radius, grid, np.asarray(path, dtype=float)


@pytest.mark.parametrize("d", [2, 3])
@given(data=st.data())
@SETTINGS
def test_corridor_boxes_are_free_and_overlap(d, data):
    radius, grid, path = planned(data, d, (0.0, 0.2, 0.45))
    try:
        c = corridor(grid, path, radius=radius)
    except ValueError as e:
        assert "no free box" in str(e)
        return
    assert isinstance(c, Corridor) and len(c) == len(c.waypoints) - 1
    blocked = np.argwhere(grid).astype(float)
    shape = np.array(grid.shape, float)
    for k in range(len(c)):
        lo, hi = c.lower[k], c.upper[k]
        assert (lo <= hi).all()
        assert (lo >= -0.5 + radius - 1e-12).all() and (hi <= shape - 0.5 - radius + 1e-12).all()
        if len(blocked):
            # Box-to-square distance: every blocked square keeps the radius from the box.
            gap = np.maximum(np.maximum(lo - (blocked + 0.5), (blocked - 0.5) - hi), 0.0)
            dist = np.sqrt((gap**2).sum(axis=1))
            assert dist.min() >= radius - 1e-12
            if radius == 0:
                # Open box: a square may touch its boundary, never overlap it.
                overlap = np.minimum(hi, blocked + 0.5) - np.maximum(lo, blocked - 0.5)
                assert (overlap <= 1e-12).any(axis=1).all()
        for p in (c.waypoints[k], c.waypoints[k + 1]):
            assert (lo <= p + 1e-12).all() and (p <= hi + 1e-12).all()
    # The boxes cover the path's segments in order.
    assert (np.diff(c.segment) >= 0).all() and c.segment[-1] == len(path) - 2
    np.testing.assert_array_equal(c.waypoints[[0, -1]], path[[0, -1]])


@pytest.mark.parametrize("d", [2, 3])
@given(data=st.data())
@SETTINGS
def test_certified_corridor_trajectories_hold_by_brute_force(d, data):
    radius, grid, path = planned(data, d, (0.0, 0.25, 0.45))
    cell = np.array([2.0] * d) if d == 2 else np.array([2.0, 2.0, 1.0])
    tr = min_snap(path, QUAD, grid=grid, radius=radius, cell_size=2.0, vertical_cell=1.0 if d == 3 else None)
    if tr.certified:
        assert_certified_holds(tr, grid, radius, cell)
    else:
        assert tr.failures and all(isinstance(f, CertificateFailure) and str(f) for f in tr.failures)
        assert not tr.piece_certified.all()
    # Every piece stays on its segment's box: the waypoints lie in their boxes.
    for k in range(len(tr.durations)):
        if tr.piece_certified[k]:
            lo, hi = tr.lower[k], tr.upper[k]
            for p in (tr.waypoints[k], tr.waypoints[k + 1]):
                assert (lo - 1e-12 <= p).all() and (p <= hi + 1e-12).all()


def test_corridor_splits_pieces_to_stay_inside():
    grid = np.zeros((12, 12), bool)
    grid[2:10, 2:10] = True
    path = [[0.0, 0.0], [11.0, 0.0], [11.0, 11.0], [0.0, 11.0]]
    tr = min_snap(path, QUAD, grid=grid, radius=0.3, cell_size=2.0)
    assert tr.certified and len(tr.durations) > 3
    assert_certified_holds(tr, grid, 0.3, np.array([2.0, 2.0]))
    # Without the grid the same waypoints are not held to the 1.5-cell-wide ring.
    free = min_snap(path, QUAD, cell_size=2.0)
    dist = obstacle_distance(grid, free.evaluate(np.linspace(0, free.duration, 2000))[:, :2] / 2.0)
    assert dist.min() < 0.3


def test_failures_are_reported():
    grid = np.zeros((8, 8), bool)
    grid[4, 2:6] = True
    tr = min_snap([[1.0, 4.0], [7.0, 4.0]], QUAD, grid=grid)  # straight through the wall
    assert not tr.certified and tr.failures[0].kind == "no_box" and "no free box" in str(tr.failures[0])
    with pytest.raises(ValueError, match="segment 0"):
        corridor(grid, [[1.0, 4.0], [7.0, 4.0]])
    # Fixed durations that are too fast: violations and failures, never silently feasible.
    fast = min_snap([[0, 0], [100, 0]], QUAD, durations=[2.0])
    assert not fast.certified and not fast.feasible
    assert {v.limit for v in fast.violations} >= {"max_speed"} and {f.kind for f in fast.failures} >= {"max_speed"}
    # A fixed wing cannot be at rest.
    plane = Vehicle(max_speed=20, max_accel=3, max_climb_rate=3, max_descent_rate=3, min_speed=8, min_turn_radius=30)
    fw = min_snap([[0, 0], [100, 0]], plane)
    assert not fw.certified and {"min_speed", "min_turn_radius"} <= {f.kind for f in fw.failures}
    assert "min_speed" in {v.limit for v in fw.violations}


# ---------------------------------------------------------------- arguments


def test_bad_arguments():
    path = [[0, 0], [5, 0], [5, 5]]
    with pytest.raises(TypeError, match="vehicle"):
        min_snap(path, None)
    with pytest.raises(ValueError, match="order"):
        min_snap(path, QUAD, order="crackle")
    with pytest.raises(ValueError, match="durations"):
        min_snap(path, QUAD, durations=[1.0])
    with pytest.raises(ValueError, match="durations"):
        min_snap(path, QUAD, durations=[1.0, -1.0])
    with pytest.raises(ValueError, match="durations"):
        min_snap(path, QUAD, durations=[[1.0, 1.0]])
    with pytest.raises(ValueError, match="radius"):
        min_snap(path, QUAD, radius=0.5)
    with pytest.raises(ValueError, match="radius"):
        min_snap(path, QUAD, grid=np.zeros((8, 8)), radius=-1)
    with pytest.raises(ValueError, match="path"):
        min_snap([[1, 1], [1, 1]], QUAD)
    with pytest.raises(ValueError, match="grid"):
        min_snap([[0, 0, 0], [1, 1, 1]], QUAD, grid=np.zeros((8, 8)))
    with pytest.raises(IndexError, match="path"):
        min_snap([[0, 0], [9, 0]], QUAD, grid=np.zeros((8, 8)))
    with pytest.raises(ValueError, match="cell_size"):
        min_snap(path, QUAD, cell_size=0)
    with pytest.raises(ValueError, match="finite"):
        min_snap([[0, 0], [np.nan, 1]], QUAD)
    tr = min_snap(path, QUAD)
    with pytest.raises(ValueError, match="t:"):
        tr.evaluate(tr.duration + 1)
    with pytest.raises(ValueError, match="derivative"):
        tr.evaluate(0.0, 5)
    with pytest.raises(TypeError, match="t"):
        tr.evaluate("now")
    with pytest.raises(ValueError, match="dt"):
        tr.sample(0)
    with pytest.raises(ValueError, match="radius"):
        corridor(np.zeros((8, 8)), path, radius=math.inf)
    with pytest.raises(IndexError):
        corridor(np.zeros((4, 4)), path)
