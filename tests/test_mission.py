"""experiments.mission on the maps shipped in uavplan.data (so it runs anywhere):
each flight keeps its radius from the true obstacles, its trajectory keeps the vehicle's
limits, and pymavlink reads the waypoint file back with the mission's coordinates."""

from __future__ import annotations


import numpy as np
import pytest
from uavplan import data
from uavplan.experiments import mission
from uavplan.flight import check



@pytest.fixture(scope="module")
def flights(tmp_path_factory):
    out = tmp_path_factory.mktemp("missions")
    depot = mission.ros_flight(data.path("depot.yaml"), (1.5, 1.5), (28.0, 13.5), radius=0.25, out=out / "depot")
    floor = mission.octomap_flight(
        data.path("geb079.bt"), (-6.16, -0.72, 2.16), (30.48, -1.36, 1.2), radius=0.12, out=out / "floor"
    )
    return {"depot": (depot, 0.25), "floor": (floor, 0.12)}


@pytest.mark.parametrize("name", ["depot", "floor"])
def test_a_flight_keeps_its_radius_and_its_limits(flights, name):
    f, radius = flights[name]
    assert f.result.found
    assert f.result.min_clearance * f.frame.resolution >= radius - 1e-9
    assert f.trajectory.feasible and check(f.trajectory, mission.QUADROTOR) == ()
    ends = f.frame.to_metres(f.trajectory.cells[[0, -1]])
    assert np.linalg.norm(ends[0] - ends[1]) > 25  # across the map


@pytest.mark.parametrize("name", ["depot", "floor"])
def test_the_files_read_back(flights, name):
    mavwp = pytest.importorskip("pymavlink.mavwp")
    f, _ = flights[name]
    loader = mavwp.MAVWPLoader()
    loader.load(str(f.files["waypoints"]))
    commands = [loader.wp(i).command for i in range(loader.count())]
    assert commands[0] == 16 and commands[1] == 22 and commands[-1] == 21
    geo = f.geo.to_geodetic(f.waypoints)
    got = np.array([[loader.wp(i).x, loader.wp(i).y] for i in range(2, loader.count() - 1)])
    np.testing.assert_array_equal(got, geo[1:, :2])
    from uavplan.export import load_qgc_plan

    plan = load_qgc_plan(f.files["plan"])
    # takeoff, a waypoint after home for each of the others, land
    assert plan.home[:2] == (geo[0, 0], geo[0, 1]) and len(plan.items) == len(f.waypoints) + 1
    assert f.files["geojson"].exists()


def test_the_table_reports_both(flights):
    table = mission.flight_table({k: v[0] for k, v in flights.items()})
    assert table.column("Feasible") == ("yes", "yes")
    assert all(c >= r - 1e-9 for c, (_, r) in zip(table.column("Clearance (m)"), flights.values()))
