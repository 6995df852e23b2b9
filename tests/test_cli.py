"""The ``uavplan`` command line: plan, reproduce, and clean errors on bad arguments."""
import sys
from pathlib import Path

import pytest
from uavplan import cli, maps
from uavplan.search import astar

MAP = Path(__file__).resolve().parent / "data" / "random-32-32-20.map"


def test_plan_prints_the_optimal_cost(capsys):
    assert cli.main(["plan", str(MAP), "--start", "0,0", "--goal", "31,31"]) == 0
    out = capsys.readouterr().out
    cost = astar(maps.load_movingai(MAP), (0, 0), (31, 31)).cost
    assert "status:     found" in out
    assert f"cost:       {cost:.6f}" in out
    assert "method:     shortest (jps)" in out
    argv = ["plan", str(MAP), "--start", "0,0", "--goal", "31,31", "--method", "astar", "--heuristic", "zero"]
    assert cli.main(argv) == 0
    out = capsys.readouterr().out
    assert "method:     astar (astar)" in out and f"cost:       {cost:.6f}" in out


def test_plan_reports_no_path_with_exit_code_1(tmp_path, capsys):
    import numpy as np

    grid = np.zeros((5, 5), dtype=bool)
    grid[2, :] = True
    path = tmp_path / "wall.npy"
    np.save(path, grid)
    assert cli.main(["plan", str(path), "--start", "0,0", "--goal", "4,4"]) == 1
    assert "status:     no_path" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, message",
    [
        (["plan", str(MAP), "--start", "0,0", "--goal", "99,31"], "goal"),
        (["plan", "missing.map", "--start", "0,0", "--goal", "1,1"], "map: no such file"),
        (["reproduce", "--tables", "12"], "tables"),
    ],
)
def test_bad_arguments_exit_2_with_a_message(argv, message, capsys):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"uavplan {argv[0]}: error:") and message in err


@pytest.mark.parametrize("start", ["0,a", "1", "1,2,3,4"])
def test_malformed_cells_are_usage_errors(start, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["plan", str(MAP), "--start", start, "--goal", "1,1"])
    assert exc.value.code == 2
    assert "--start" in capsys.readouterr().err


def test_reproduce_writes_tables_and_figures(tmp_path, capsys):
    assert cli.main(["reproduce", "--tables", "1,5", "--out", str(tmp_path), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "**Table 1" in out and "**Table 5" in out
    assert {"table1.csv", "table1_five_directions.png", "table5.csv"} <= {p.name for p in tmp_path.iterdir()}


def test_reproduce_without_matplotlib_says_what_to_install(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert cli.main(["reproduce", "--tables", "1", "--out", str(tmp_path / "r")]) == 2
    assert "uavplan[reproduce]" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


DEPOT = Path(__file__).resolve().parents[1] / "notebooks" / "data" / "ros" / "depot.yaml"


def test_plan_flies_a_ros_map_and_writes_a_mission_pymavlink_reads(tmp_path, capsys):
    mavwp = pytest.importorskip("pymavlink.mavwp")
    out = tmp_path / "mission.waypoints"
    argv = ["plan", str(DEPOT), "--start", "30,30", "--goal", "560,270", "--method", "improved_2d", "--radius", "5",
            "--origin", "47.397742,8.545594,488", "--altitude", "2", "--out", str(out)]
    assert cli.main(argv) == 0
    printed = capsys.readouterr().out
    assert "feasible:   yes" in printed and "duration:" in printed and f"written:    {out}" in printed
    loader = mavwp.MAVWPLoader()
    assert loader.load(str(out)) >= 4
    assert [loader.wp(i).command for i in (0, 1)] == [16, 22] and loader.wp(loader.count() - 1).command == 21
    plan = tmp_path / "mission.plan"
    assert cli.main([*argv[:-1], str(plan)]) == 0
    from uavplan.export import load_qgc_plan

    assert load_qgc_plan(plan).home[:2] == (loader.wp(0).x, loader.wp(0).y)


def test_plan_reports_the_limits_a_vehicle_breaks(capsys):
    argv = ["plan", str(DEPOT), "--start", "30,30", "--goal", "560,270", "--method", "improved_2d", "--radius", "5",
            "--vehicle", "max_speed=15,max_accel=3,max_climb_rate=3,max_descent_rate=3,min_turn_radius=15,min_speed=8"]
    assert cli.main(argv) == 3
    printed = capsys.readouterr().out
    assert "feasible:   no" in printed and "violation:  sample" in printed


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--out", "m.plan"], "--origin"),
        (["--origin", "1,2,3", "--out", "m.kml"], "--out"),
        (["--vehicle", "max_speed=0,max_accel=1,max_climb_rate=1,max_descent_rate=1"], "max_speed"),
        (["--via", "3,3"], "--via"),
    ],
)
def test_bad_flight_arguments_exit_2(extra, message, capsys):
    argv = ["plan", str(DEPOT), "--start", "30,30", "--goal", "560,270", *extra]
    assert cli.main(argv) == 2
    assert message in capsys.readouterr().err


def test_a_grid_without_a_frame_needs_a_cell_size(tmp_path, capsys):
    import numpy as np

    np.save(tmp_path / "g.npy", np.zeros((10, 10), bool))
    argv = ["plan", str(tmp_path / "g.npy"), "--start", "0,0", "--goal", "9,9", "--vehicle", "max_speed=1,max_accel=1,max_climb_rate=1,max_descent_rate=1"]
    assert cli.main(argv) == 2 and "--cell-size" in capsys.readouterr().err
    assert cli.main([*argv, "--cell-size", "2"]) == 0
    assert "duration:" in capsys.readouterr().out



def _depot_zone(tmp_path):
    """A GeoJSON no-fly square over the depot's middle, at the origin the flight tests use."""
    from uavplan.geo import GeoFrame

    earth = GeoFrame.on_map(maps.load_ros_map(DEPOT).frame, 47.397742, 8.545594, 488.0)
    corners = earth.to_geodetic([[250.3, 60.3], [330.7, 60.3], [330.7, 250.7], [250.3, 250.7]])
    ring = [[lon, lat] for lat, lon, _ in corners.tolist()]
    zone = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [ring + ring[:1]]}}]}
    path = tmp_path / "zone.geojson"
    import json

    path.write_text(json.dumps(zone))
    return path


def test_plan_keeps_out_of_a_geofence_and_writes_it_into_the_plan(tmp_path, capsys):
    shapely = pytest.importorskip("shapely")
    zone = _depot_zone(tmp_path)
    plan = tmp_path / "fenced.plan"
    argv = ["plan", str(DEPOT), "--start", "30,30", "--goal", "560,270", "--origin", "47.397742,8.545594,488",
            "--geofence", str(zone), "--out", str(plan)]
    assert cli.main(argv) == 0
    assert f"written:    {plan}" in capsys.readouterr().out
    from uavplan.export import load_qgc_plan

    written = load_qgc_plan(plan)
    [fence] = written.geofence
    polygon = shapely.Polygon([(lon, lat) for lat, lon in fence.polygon])
    legs = shapely.LineString([(item.lon, item.lat) for item in written.items])
    assert not fence.inclusion and not legs.intersects(polygon)
    # Without the fence the same query flies through the zone.
    assert cli.main([a for a in argv if a not in ("--geofence", str(zone))]) == 0
    plain = load_qgc_plan(plan)
    assert plain.geofence == () and shapely.LineString([(i.lon, i.lat) for i in plain.items]).intersects(polygon)


def test_plan_on_a_cost_file_prints_the_cost_grids_cost(tmp_path, capsys):
    import numpy as np
    from uavplan import CostGrid, shortest_path

    grid = maps.load_movingai(MAP)
    costs = 1.0 + np.random.default_rng(0).integers(0, 9, grid.shape)
    np.save(tmp_path / "costs.npy", costs)
    for model in ("mean", "enter"):
        argv = ["plan", str(MAP), "--start", "0,0", "--goal", "31,31", "--costs", str(tmp_path / "costs.npy"), "--cost-model", model]
        assert cli.main(argv) == 0
        expected = shortest_path(CostGrid(np.where(np.asarray(grid) != 0, np.inf, costs), model=model), (0, 0), (31, 31)).cost
        assert f"cost:       {expected:.6f}" in capsys.readouterr().out


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--geofence", "zone.geojson"], "--origin"),
        (["--costs", "small.npy"], "--costs"),
        (["--costs", "small.npy", "--method", "improved_2d"], "--costs"),
    ],
)
def test_bad_layer_arguments_exit_2(tmp_path, monkeypatch, extra, message, capsys):
    import numpy as np

    monkeypatch.chdir(tmp_path)
    np.save("small.npy", np.ones((3, 3)))
    argv = ["plan", str(DEPOT), "--start", "30,30", "--goal", "560,270", *extra]
    assert cli.main(argv) == 2
    assert message in capsys.readouterr().err
