"""Setpoints out to the vehicle (issue 23, item 5): a trajectory's samples as CSV and NumPy, in the
GeoJSON, and as the mission waypoints of a QGroundControl plan and a MAVLink waypoint file, each
read back with its real consumer (numpy's and the csv module's readers, json, pymavlink, the
plan loader); the positions compared with the frame's own conversion.
"""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from uavplan import export
from uavplan.flight import Vehicle, time_parametrize
from uavplan.geo import GeoFrame
from uavplan.postprocess import fillet

QUAD = Vehicle(max_speed=6.0, max_accel=2.0, max_climb_rate=2.0, max_descent_rate=1.5, max_lateral_accel=3.0)
SETTINGS = settings(deadline=None, max_examples=10, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


def flown(yaw_deg: float = 0.0, cell: float = 2.0):
    arc = fillet(np.zeros((60, 60)), [[5, 5], [40, 5], [40, 40]], max_curvature=0.2)
    frame = GeoFrame(47.397742, 8.545594, 488.0, cell_size=cell, yaw_deg=yaw_deg)
    return time_parametrize(arc, QUAD, cell_size=cell), frame


@SETTINGS
@given(st.floats(-180, 180))
def test_setpoints_are_the_samples_in_the_frame(tmp_path, yaw):
    tr, frame = flown(yaw)
    rows = export.setpoints(tr, frame)
    np.testing.assert_allclose(rows[:, 0], tr.t)
    np.testing.assert_allclose(rows[:, 1:4], frame.to_enu(tr.cells), atol=1e-9)
    # Turned with the frame: speeds and acceleration magnitudes kept, headings along the motion.
    np.testing.assert_allclose(np.linalg.norm(rows[:, 4:7], axis=1), tr.speed, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(rows[:, 7:10], axis=1), np.linalg.norm(tr.acceleration, axis=1), atol=1e-9)
    moving = tr.speed > 0
    heading = np.arctan2(rows[moving, 5], rows[moving, 4])
    np.testing.assert_allclose(np.cos(rows[moving, 10] - heading), 1.0, atol=1e-9)
    # The yaw at rest is the nearest motion's: the start faces the first leg.
    assert math.cos(rows[0, 10] - math.radians(yaw)) == pytest.approx(1.0)
    # The ENU velocities agree with the ENU positions' differences (the samples are a curve).
    chord = np.diff(rows[:, 1:4], axis=0) / np.diff(rows[:, 0])[:, None]
    mean = 0.5 * (rows[1:, 4:7] + rows[:-1, 4:7])
    assert (np.linalg.norm(chord - mean, axis=1) <= 0.05 * np.linalg.norm(mean, axis=1) + 1e-9).all()


def test_csv_and_npy_read_back(tmp_path):
    tr, frame = flown(30.0)
    rows = export.write_setpoints(tr, tmp_path / "s.csv", frame)
    with open(tmp_path / "s.csv", newline="") as f:
        table = list(csv.reader(f))
    assert tuple(table[0]) == export.SETPOINT_COLUMNS
    assert all(c.endswith(("_s", "_m", "_m_s", "_m_s2", "_rad")) for c in table[0])
    np.testing.assert_array_equal(np.array(table[1:], dtype=float), rows)
    export.write_setpoints(tr, tmp_path / "s.npy", frame)
    back = np.load(tmp_path / "s.npy")
    assert back.dtype.names == export.SETPOINT_COLUMNS
    np.testing.assert_array_equal(back["vy_m_s"], rows[:, 5])
    with pytest.raises(ValueError, match="file"):
        export.write_setpoints(tr, tmp_path / "s.txt")
    with pytest.raises(TypeError, match="trajectory"):
        export.setpoints(tr.cells)
    with pytest.raises(ValueError, match="frame"):
        export.setpoints(tr, GeoFrame(47.0, 8.0, 400.0, cell_size=3.0))


def test_the_geojson_carries_the_setpoints(tmp_path):
    pytest.importorskip("pymap3d")
    tr, frame = flown()
    export.write_geojson(tr, frame, tmp_path / "r.geojson")
    doc = json.loads((tmp_path / "r.geojson").read_text())
    rows = export.setpoints(tr, frame)
    props = doc["properties"]
    assert len(doc["geometry"]["coordinates"]) == len(tr.t)
    np.testing.assert_array_equal(props["times_s"], tr.t)
    np.testing.assert_array_equal(props["velocities_m_s"], rows[:, 4:7])
    np.testing.assert_array_equal(props["accelerations_m_s2"], rows[:, 7:10])
    np.testing.assert_array_equal(props["yaw_rad"], rows[:, 10])


@pytest.mark.parametrize("tolerance", [0.05, 0.5, 2.0])
def test_mission_waypoints_of_a_trajectory_read_back_in_pymavlink_and_qgc(tmp_path, tolerance):
    mavwp = pytest.importorskip("pymavlink.mavwp")
    tr, frame = flown()
    cells = export.mission_waypoints(tr, frame, tolerance=tolerance)
    # Every sample lies within the tolerance of the waypoints' polyline (metres, ENU).
    samples, corners = frame.to_enu(tr.cells), frame.to_enu(cells)
    a, b = corners[:-1], corners[1:]
    d = b - a
    along = np.clip(np.einsum("skd,kd->sk", samples[:, None] - a[None], d) / np.einsum("kd,kd->k", d, d), 0, 1)
    gap = np.linalg.norm(samples[:, None] - (a[None] + along[..., None] * d[None]), axis=2).min(axis=1)
    assert gap.max() <= tolerance + 1e-9
    assert 3 <= len(cells) < len(tr.t)
    items = export.write_waypoints(tr, frame, tmp_path / "m.waypoints", altitude=20.0, tolerance=tolerance)
    loader = mavwp.MAVWPLoader()
    assert loader.load(str(tmp_path / "m.waypoints")) == len(items) + 1 == len(cells)
    geo = frame.to_geodetic(cells)
    np.testing.assert_array_equal([[loader.wp(i).x, loader.wp(i).y] for i in range(1, loader.count())], geo[1:, :2])
    export.write_qgc_plan(tr, frame, tmp_path / "m.plan", altitude=20.0, tolerance=tolerance)
    plan = export.load_qgc_plan(tmp_path / "m.plan")
    assert len(plan.items) == len(cells) - 1
