"""Frames and mission files: GeoFrame against an independent conversion (pyproj's WGS84
geodetic <-> ECEF with the East-North-Up rotation written here), the MAVLink waypoint file read
back by pymavlink's own loader, the QGroundControl .plan checked against every key of
QGroundControl's published format, and GeoJSON.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
import uavplan
from uavplan import astar, export
from uavplan.flight import Vehicle, time_parametrize
from uavplan.geo import GeoFrame, MapFrame
from uavplan.postprocess import prune_floyd

ZURICH = GeoFrame(47.397742, 8.545594, 488.0, 2.0, vertical_cell=1.0)


def reference_geodetic(frame: GeoFrame, cells: np.ndarray) -> np.ndarray:
    """ENU from the cells by hand, then ECEF and back to WGS84 through pyproj."""
    pyproj = pytest.importorskip("pyproj")
    cells = np.column_stack([cells, np.zeros(len(cells))]) if cells.shape[1] == 2 else cells
    d = cells - np.asarray(frame.origin_cell)
    c, s = math.cos(math.radians(frame.yaw_deg)), math.sin(math.radians(frame.yaw_deg))
    east = frame.cell_size * (c * d[:, 0] - s * d[:, 1])
    north = frame.cell_size * (s * d[:, 0] + c * d[:, 1])
    up = frame.vertical_cell * d[:, 2]
    to_ecef = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)
    to_geo = pyproj.Transformer.from_crs("EPSG:4978", "EPSG:4979", always_xy=True)
    x0, y0, z0 = to_ecef.transform(frame.origin_lon, frame.origin_lat, frame.origin_alt)
    lat, lon = math.radians(frame.origin_lat), math.radians(frame.origin_lon)
    rot = np.array(
        [
            [-math.sin(lon), -math.sin(lat) * math.cos(lon), math.cos(lat) * math.cos(lon)],
            [math.cos(lon), -math.sin(lat) * math.sin(lon), math.cos(lat) * math.sin(lon)],
            [0.0, math.cos(lat), math.sin(lat)],
        ]
    )
    ecef = np.array([x0, y0, z0])[:, None] + rot @ np.vstack([east, north, up])
    lon_, lat_, alt_ = to_geo.transform(*ecef)
    return np.column_stack([lat_, lon_, alt_])


@settings(deadline=None, max_examples=50)
@given(
    st.floats(-85, 85),
    st.floats(-180, 180),
    st.floats(-100, 3000),
    st.floats(0.05, 50),
    st.floats(-180, 180),
    st.integers(0, 2**32 - 1),
)
def test_geodetic_matches_an_independent_conversion_and_round_trips(lat, lon, alt, size, yaw, seed):
    frame = GeoFrame(lat, lon, alt, size, vertical_cell=size / 2, yaw_deg=yaw, origin_cell=(3.0, -2.0, 1.0))
    cells = np.random.default_rng(seed).uniform(-500, 500, size=(20, 3))
    geo = frame.to_geodetic(cells)
    ref = reference_geodetic(frame, cells)
    np.testing.assert_allclose(geo[:, :2], ref[:, :2], atol=1e-7, rtol=0)
    np.testing.assert_allclose(geo[:, 2], ref[:, 2], atol=1e-3)
    np.testing.assert_allclose(frame.from_geodetic(geo), cells, atol=1e-6)


def test_a_2d_path_and_yaw():
    # yaw 90: +x points North. One cell along x from the origin cell is size metres north.
    frame = GeoFrame(0.0, 0.0, 0.0, 10.0, yaw_deg=90.0)
    north = frame.to_enu([[1.0, 0.0]])[0]
    np.testing.assert_allclose(north, [0.0, 10.0, 0.0], atol=1e-12)
    geo = frame.to_geodetic([[0.0, 0.0], [1.0, 0.0]])
    assert geo[1, 0] > geo[0, 0] and geo[1, 1] == pytest.approx(geo[0, 1], abs=1e-12)


def test_a_map_frame_on_the_earth():
    # A ROS map with origin (-10, -10): metric (0, 0) is cell (199.5, 199.5) at 0.05 m.
    frame = MapFrame(0.05, origin=(-10.0, -10.0))
    geo = GeoFrame.on_map(frame, 47.0, 8.0, 400.0)
    assert geo.origin_cell == pytest.approx((199.5, 199.5, 0.0))
    np.testing.assert_allclose(geo.to_geodetic([[199.5, 199.5]])[0], [47.0, 8.0, 400.0], atol=1e-9)
    np.testing.assert_allclose(frame.to_cells(frame.to_metres([[3.0, 4.0]])), [[3.0, 4.0]])


@pytest.mark.parametrize(
    "args,kwargs,match",
    [
        ((91.0, 0.0, 0.0, 1.0), {}, "origin_lat"),
        ((0.0, 181.0, 0.0, 1.0), {}, "origin_lon"),
        ((0.0, 0.0, math.nan, 1.0), {}, "origin_alt"),
        ((0.0, 0.0, 0.0, 0.0), {}, "cell_size"),
        ((0.0, 0.0, 0.0, math.inf), {}, "cell_size"),
        ((0.0, 0.0, 0.0, 1.0), {"vertical_cell": -1.0}, "vertical_cell"),
    ],
)
def test_bad_frames_are_named(args, kwargs, match):
    with pytest.raises(ValueError, match=match):
        GeoFrame(*args, **kwargs)
    with pytest.raises(ValueError, match="resolution"):
        MapFrame(0.0)


def corridor_path() -> np.ndarray:
    grid = np.zeros((60, 40), bool)
    grid[20, :30] = True
    grid[40, 10:] = True
    plan = astar(grid, (2, 2), (57, 37), radius=1.0)
    assert plan.found
    return prune_floyd(grid, plan.path, radius=1.0)


def test_the_waypoint_file_reads_back_in_pymavlink(tmp_path):
    mavwp = pytest.importorskip("pymavlink.mavwp")
    path = corridor_path()
    file = tmp_path / "mission.waypoints"
    items = export.write_waypoints(path, ZURICH, file, altitude=25.0, takeoff_altitude=10.0, end="rtl")
    loader = mavwp.MAVWPLoader()
    assert loader.load(str(file)) == len(items) + 1
    home = loader.wp(0)
    geo = ZURICH.to_geodetic(path)
    assert (home.command, home.frame, home.current) == (16, 0, 1)
    assert (home.x, home.y, home.z) == (geo[0, 0], geo[0, 1], ZURICH.origin_alt)
    commands = [loader.wp(i).command for i in range(1, loader.count())]
    assert commands == [22] + [16] * (len(path) - 1) + [20]
    for i, item in enumerate(items, 1):
        w = loader.wp(i)
        assert (w.seq, w.frame, w.command, w.autocontinue) == (i, 3, item.command, 1)
        assert (w.x, w.y, w.z) == (item.lat, item.lon, item.alt)
    waypoints = [loader.wp(i) for i in range(2, loader.count() - 1)]
    np.testing.assert_array_equal([[w.x, w.y] for w in waypoints], geo[1:, :2])
    assert all(w.z == 25.0 for w in waypoints)


def test_the_plan_file_has_every_key_qgroundcontrol_documents(tmp_path):
    path = corridor_path()
    file = tmp_path / "mission.plan"
    doc = export.write_qgc_plan(path, ZURICH, file, altitude=30.0, cruise_speed=12.0, end="land")
    on_disk = json.loads(file.read_text())
    assert on_disk == doc
    # QGroundControl's "Plan File Format": the top level, the mission object, each SimpleItem.
    assert {"fileType", "version", "groundStation", "mission", "geoFence", "rallyPoints"} <= doc.keys()
    assert doc["fileType"] == "Plan" and doc["version"] == 1
    mission = doc["mission"]
    assert {"version", "firmwareType", "vehicleType", "cruiseSpeed", "hoverSpeed", "items", "plannedHomePosition"} <= mission.keys()
    assert mission["version"] == 2 and mission["cruiseSpeed"] == 12.0
    assert len(mission["plannedHomePosition"]) == 3
    for jump, item in enumerate(mission["items"], 1):
        assert {"autoContinue", "command", "doJumpId", "frame", "params", "type"} <= item.keys()
        assert item["type"] == "SimpleItem" and item["doJumpId"] == jump and len(item["params"]) == 7
    assert doc["geoFence"] == {"circles": [], "polygons": [], "version": 2}
    assert doc["rallyPoints"] == {"points": [], "version": 2}
    back = export.load_qgc_plan(file)
    geo = ZURICH.to_geodetic(path)
    assert back.home == (geo[0, 0], geo[0, 1], ZURICH.origin_alt)
    assert [i.command for i in back.items] == [16] * (len(path) - 1) + [21]
    np.testing.assert_array_equal([[i.lat, i.lon] for i in back.items[:-1]], geo[1:, :2])
    del on_disk["mission"]["items"][0]["doJumpId"]
    file.write_text(json.dumps(on_disk))
    with pytest.raises(ValueError, match="doJumpId"):
        export.load_qgc_plan(file)


def test_waypoints_are_the_corners_within_a_spacing_and_a_count():
    raw = np.array([[0, 0], [1, 0], [2, 0], [3, 1], [4, 2], [5, 2]], dtype=float)
    np.testing.assert_array_equal(export.mission_waypoints(raw, ZURICH), [[0, 0], [2, 0], [4, 2], [5, 2]])
    # 2 m cells: the 4 m first leg in pieces of at most 1.5 m is three pieces.
    spaced = export.mission_waypoints(raw[:3], ZURICH, max_spacing=1.5)
    np.testing.assert_allclose(spaced, [[0, 0], [2 / 3, 0], [4 / 3, 0], [2, 0]])
    with pytest.raises(ValueError, match="max_count"):
        export.mission_waypoints(raw, ZURICH, max_count=3)


def test_a_3d_path_flies_at_its_own_heights(tmp_path):
    path = np.array([[0.0, 0.0, 5.0], [10.0, 0.0, 8.0], [10.0, 10.0, 8.0]])
    home, items = export.mission_items(path, ZURICH)
    # 1 m vertical cells above the origin cell's altitude, the home's.
    assert home.alt == ZURICH.origin_alt
    np.testing.assert_allclose([i.alt for i in items], [8.0, 8.0], atol=1e-3)
    with pytest.raises(ValueError, match="altitude"):
        export.mission_items(path[:, :2], ZURICH)
    with pytest.raises(ValueError, match="end"):
        export.mission_items(path, ZURICH, end="crash")


def test_geojson_of_a_trajectory(tmp_path):
    path = corridor_path()
    tr = time_parametrize(path, Vehicle(5.0, 2.0, 2.0, 2.0), cell_size=ZURICH.cell_size)
    doc = export.write_geojson(tr, ZURICH, tmp_path / "route.geojson", altitude=20.0)
    assert json.loads((tmp_path / "route.geojson").read_text()) == doc
    assert doc["type"] == "Feature" and doc["geometry"]["type"] == "LineString"
    coords = np.asarray(doc["geometry"]["coordinates"])
    geo = ZURICH.to_geodetic(tr.cells)
    np.testing.assert_array_equal(coords[:, :2], geo[:, [1, 0]])  # [lon, lat]
    np.testing.assert_allclose(coords[:, 2], geo[:, 2] + 20.0)
    assert doc["properties"]["times_s"] == list(tr.t)
    assert doc["properties"]["length_m"] == pytest.approx(tr.length)


def _polyline_distance(p: np.ndarray, poly: np.ndarray) -> float:
    """Exact distance from point ``p`` to the polyline ``poly`` (by hand, segment by segment)."""
    best = math.inf
    for a, b in zip(poly[:-1], poly[1:]):
        ab = b - a
        square = float(ab @ ab)
        t = 0.0 if square == 0.0 else float(np.clip((p - a) @ ab / square, 0.0, 1.0))
        best = min(best, float(np.linalg.norm(p - (a + t * ab))))
    return best


@settings(deadline=None, max_examples=80)
@given(
    hnp.arrays(np.float64, st.tuples(st.integers(2, 12), st.sampled_from([2, 3])), elements=st.floats(-20, 20)),
    st.floats(0.1, 12.0),
)
def test_short_legs_merge_and_the_legs_stay_within_the_acceptance_radius(path, accept):
    frame = GeoFrame(47.4, 8.5, 400.0, 1.5, vertical_cell=1.5)
    corners = export.mission_waypoints(path, frame)
    merged = export.mission_waypoints(path, frame, acceptance_radius=accept)
    enu, planned = frame.to_enu(merged), frame.to_enu(corners)
    # The waypoints are corners of the path (up to the rounding of a + (b - a)), its ends kept.
    assert np.allclose(merged[[0, -1]], corners[[0, -1]], atol=1e-9)
    assert all(np.abs(corners - p).max(axis=1).min() <= 1e-9 for p in merged)
    legs = np.linalg.norm(np.diff(enu, axis=0), axis=1)
    assert (legs[:-1] >= accept).all()
    for a, b in zip(enu[:-1], enu[1:]):
        for t in np.linspace(0.0, 1.0, 41):
            assert _polyline_distance(a + t * (b - a), planned) < accept * (1 + 1e-9) + 1e-9


def test_merged_legs_keep_the_radius_on_the_grid():
    grid = np.zeros((40, 40), dtype=bool)
    grid[12:28, 12:28] = True
    frame = GeoFrame(47.4, 8.5, 400.0, 0.5)
    for radius in (0.0, 1.5):
        path = astar(grid, (2, 2), (37, 37), radius=radius).path
        free = export.mission_waypoints(path, frame, acceptance_radius=4.0)
        kept = export.mission_waypoints(path, frame, acceptance_radius=4.0, grid=grid, radius=radius)
        assert len(free) <= len(kept)
        for a, b in zip(kept[:-1], kept[1:]):
            if radius == 0.0:
                assert uavplan.line_of_sight(grid, a, b)
            else:
                assert uavplan.clearance(grid, [a, b]) >= radius


def test_the_plan_flies_at_the_vehicles_speeds(tmp_path):
    quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
    out = tmp_path / "m.plan"
    path = [[0, 0], [10, 0], [10, 8]]
    doc = export.write_qgc_plan(path, ZURICH, out, altitude=10.0, vehicle=quad)
    assert (doc["mission"]["cruiseSpeed"], doc["mission"]["hoverSpeed"]) == (3.0, 3.0)
    assert json.loads(out.read_text())["mission"]["hoverSpeed"] == 3.0
    assert export.write_qgc_plan(path, ZURICH, out, altitude=10.0, vehicle=quad, hover_speed=2.0)["mission"]["hoverSpeed"] == 2.0
    with pytest.raises(ValueError, match="hover_speed: 5.0 m/s is above the vehicle's max_speed 3.0"):
        export.write_qgc_plan(path, ZURICH, out, altitude=10.0, vehicle=quad, hover_speed=5.0)
    with pytest.raises(TypeError, match="vehicle"):
        export.write_qgc_plan(path, ZURICH, out, altitude=10.0, vehicle={"max_speed": 3.0})
    plain = export.write_qgc_plan(path, ZURICH, out, altitude=10.0)["mission"]
    assert (plain["cruiseSpeed"], plain["hoverSpeed"]) == (15.0, 5.0)


def test_merged_waypoints_read_back_in_pymavlink(tmp_path):
    mavwp = pytest.importorskip("pymavlink.mavwp")
    out = tmp_path / "m.waypoints"
    path = [[0, 0], [1, 0], [1, 1], [2, 1], [30, 1], [30, 20]]  # three legs of 2 m or less at 2 m cells
    items = export.write_waypoints(path, ZURICH, out, altitude=10.0, acceptance_radius=5.0)
    loader = mavwp.MAVWPLoader()
    assert loader.load(str(out)) == 1 + len(items) == 3
    assert [loader.wp(i).param2 for i in (1, 2)] == [5.0, 5.0]
    with pytest.raises(ValueError, match="max_spacing: 2.0 m is below acceptance_radius=5.0"):
        export.write_waypoints(path, ZURICH, out, altitude=10.0, acceptance_radius=5.0, max_spacing=2.0)
    with pytest.raises(ValueError, match="acceptance_radius"):
        export.mission_waypoints(path, ZURICH, acceptance_radius=-1.0)
