"""The ``uavplan`` command line: plan, reproduce, and clean errors on bad arguments."""
import sys
from pathlib import Path

import pytest
from uavplan import cli, data, maps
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


DEPOT = data.path("depot.yaml")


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


# The depot map: 0.05 m cells, origin (0, 0), no yaw, so x m lies in cell floor(x / 0.05 - 0.5 + 0.5).
METRIC = ["--units", "m", "--start", "1.5,1.5", "--goal", "28,13.5", "--radius", "0.25"]


def test_plan_in_metres_writes_the_path_in_metres(tmp_path, capsys):
    import numpy as np
    from uavplan import clearance, shortest_path

    csv, npy = tmp_path / "path.csv", tmp_path / "path.npy"
    assert cli.main(["plan", str(DEPOT), *METRIC, "--out", str(csv), "--out", str(npy)]) == 0
    printed = capsys.readouterr().out
    # 1.5 m / 0.05 = 30 cells from the corner: the boundary of cells 29 and 30, read as 30;
    # 0.25 m = 5 cells.
    grid = maps.load_ros_map(DEPOT).grid
    cells = shortest_path(grid, (30, 30), (560, 270), radius=5.0)
    expected = (cells.path + 0.5) * 0.05
    lines = csv.read_text().splitlines()
    assert lines[0] == "x_m,y_m"
    np.testing.assert_allclose(np.loadtxt(csv, delimiter=",", skiprows=1), expected, rtol=1e-9)
    np.testing.assert_allclose(np.load(npy), expected, rtol=1e-12)
    assert clearance(grid, np.load(npy) / 0.05 - 0.5) >= 5.0 - 1e-9
    assert f"length:     {cells.length:.6f} cells ({cells.length * 0.05:.4f} m)" in printed
    assert f"written:    {csv} (path, CSV, metres)" in printed


def test_plan_in_cells_writes_cells_and_a_figure(tmp_path, capsys):
    import numpy as np
    from uavplan import shortest_path

    pytest.importorskip("matplotlib")
    csv, png = tmp_path / "path.csv", tmp_path / "path.png"
    assert cli.main(["plan", str(MAP), "--start", "0,0", "--goal", "31,31", "--out", str(csv), "--out", str(png)]) == 0
    assert csv.read_text().splitlines()[0] == "x_cell,y_cell"
    expected = shortest_path(maps.load_movingai(MAP), (0, 0), (31, 31)).path
    np.testing.assert_array_equal(np.loadtxt(csv, delimiter=",", skiprows=1), expected)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"written:    {png} (figure)" in capsys.readouterr().out


@pytest.fixture
def no_search(monkeypatch):
    """Every planner the CLI calls fails the test: arguments must be refused before any search."""
    import uavplan.methods
    import uavplan.search

    def searched(*args, **kwargs):
        raise AssertionError("planned before the arguments were checked")

    for module, name in [(uavplan.search, "shortest_path"), (uavplan.search, "astar")] + [
        (uavplan.methods, m) for m in ("traditional_2d", "improved_2d", "plan_3d", "mission_3d")
    ]:
        monkeypatch.setattr(module, name, searched)


@pytest.mark.parametrize(
    "argv, message",
    [
        ([str(DEPOT), "--start", "30,30", "--goal", "560,270", "--out", "m.plan"], "--out: needs the map's place on the Earth, --origin"),
        ([str(DEPOT), "--start", "30,30", "--goal", "560,270", "--vehicle", "max_speed=3,top_speed=4"], "--vehicle: unknown limit(s) top_speed"),
        ([str(DEPOT), "--start", "30,30", "--goal", "560,270", "--vehicle", "max_speed=3"], "--vehicle: missing max_accel"),
        ([str(DEPOT), "--start", "30,30", "--goal", "560,270", "--out", "p.txt"], "--out: expected a file ending in .csv"),
        ([str(DEPOT), "--start", "30,30", "--goal", "560,270", "--out", "nowhere/p.csv"], "does not exist"),
        ([str(DEPOT), "--start", "30,30", "--goal", "560,270", "--max-curvature", "0.1"], "--max-curvature: only"),
        ([str(DEPOT), "--start", "30,30", "--goal", "560,270", "--radius", "-1"], "--radius"),
        ([str(DEPOT), "--start", "30,30", "--goal", "560,270", "--acceptance-radius", "-1"], "--acceptance-radius"),
        ([str(DEPOT), "--start", "30.5,30", "--goal", "560,270"], "--start: cells are integers"),
        ([str(DEPOT), "--units", "m", "--start", "1.5,1.5", "--goal", "99,13.5"], "--goal: 99,13.5 m lies in cell (1980, 270), outside"),
        ([str(DEPOT), "--units", "m", "--start", "1.5,1.5,1", "--goal", "9,9"], "--start: this map's frame has 2 axes"),
        ([str(DEPOT), "--units", "m", "--cell-size", "1", "--start", "1,1", "--goal", "9,9"], "--cell-size"),
        ([str(DEPOT), "--threshold", "150", "--start", "30,30", "--goal", "560,270"], "--threshold"),
        ([str(MAP), "--units", "m", "--start", "0,0", "--goal", "31,31"], "--units m: random-32-32-20.map has no metric frame"),
        ([str(MAP), "--threshold", "0.5", "--start", "0,0", "--goal", "31,31"], "--threshold"),
        ([str(MAP), "--unknown-as-free", "--start", "0,0", "--goal", "31,31"], "--unknown-as-free"),
    ],
)
def test_every_argument_is_checked_before_planning(argv, message, no_search, capsys):
    assert cli.main(["plan", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("uavplan plan: error:") and message in err


def test_threshold_and_unknown_as_free_read_a_npy(tmp_path, capsys):
    import numpy as np

    values = np.zeros((9, 9))
    values[4, :] = 0.3  # a wall of 30 % occupancy
    np.save(tmp_path / "p.npy", values)
    argv = ["plan", str(tmp_path / "p.npy"), "--start", "0,0", "--goal", "8,8"]
    assert cli.main(argv) == 1  # nonzero is blocked
    assert cli.main([*argv, "--threshold", "0.5"]) == 0
    values[4, :] = np.nan
    np.save(tmp_path / "p.npy", values)
    assert cli.main(argv) == 2 and "NaN" in capsys.readouterr().err
    assert cli.main([*argv, "--unknown-as-free"]) == 0


def test_a_ros_threshold_reads_the_occupancy_values(capsys):
    import numpy as np
    from uavplan import OccupancyGrid, shortest_path

    m = maps.load_ros_map(Path(DEPOT).with_name("tb3_sandbox.yaml"), unknown_as_free=True)
    free = [tuple(int(v) for v in c) for c in np.argwhere(~m.grid)[[0, -1]]]
    argv = ["plan", str(Path(DEPOT).with_name("tb3_sandbox.yaml")), "--start", ",".join(map(str, free[0])),
            "--goal", ",".join(map(str, free[1])), "--threshold", "50", "--unknown-as-free", "--method", "astar"]
    expected = shortest_path(OccupancyGrid(m.occupancy, threshold=50, unknown="free"), free[0], free[1])
    code = cli.main(argv)
    out = capsys.readouterr().out
    assert code == (0 if expected.found else 1) and f"status:     {expected.status}" in out


def test_max_curvature_in_metres_is_converted_to_cells(capsys):
    from uavplan import methods

    argv = ["plan", str(DEPOT), "--units", "m", "--start", "1.5,1.5", "--goal", "28,13.5", "--method", "improved_2d",
            "--radius", "0.25", "--max-curvature", "2"]
    assert cli.main(argv) == 0
    expected = methods.improved_2d(maps.load_ros_map(DEPOT).grid, (30, 30), (560, 270), radius=5.0, max_curvature=0.1)
    assert f"length:     {expected.length:.6f} cells" in capsys.readouterr().out


def test_a_plan_file_flies_at_the_vehicles_speed_with_merged_legs(tmp_path, capsys):
    import json

    plan = tmp_path / "m.plan"
    argv = ["plan", str(DEPOT), "--start", "30,30", "--goal", "560,270", "--method", "improved_2d",
            "--origin", "47.397742,8.545594,488", "--altitude", "2", "--out", str(plan),
            "--vehicle", "max_speed=3,max_accel=1.5,max_climb_rate=1,max_descent_rate=0.8", "--acceptance-radius", "2"]
    for radius in ("0", "5"):
        assert cli.main([*argv, "--radius", radius]) == 0
        printed = capsys.readouterr().out
        mission = json.loads(plan.read_text())["mission"]
        assert (mission["cruiseSpeed"], mission["hoverSpeed"]) == (3.0, 3.0)
        legs = [i for i in mission["items"] if i["command"] == 16]
        assert all(i["params"][1] == 2.0 for i in legs)
        lengths = _leg_lengths_m(mission["plannedHomePosition"], [i["params"][4:6] for i in legs])
        short = sum(length < 2.0 for length in lengths[:-1])
        assert f"legs:       {len(lengths)}, " in printed
        if radius == "0":
            assert short == 0, lengths  # line of sight lets every short leg merge
        else:
            # Around the corners a 5-cell radius keeps, merged legs would cut inside the radius.
            assert short > 0 and f"{short} shorter than the acceptance radius kept" in printed


def _leg_lengths_m(home, points):
    """Leg lengths in metres between [lat, lon] points from home, on the local sphere (WGS84's
    radius of curvature at the latitude; errors far below a millimetre over tens of metres)."""
    import math

    lat0 = math.radians(home[0])
    a, e2 = 6378137.0, 6.69437999014e-3
    north = a * (1 - e2) / (1 - e2 * math.sin(lat0) ** 2) ** 1.5
    east = a / math.sqrt(1 - e2 * math.sin(lat0) ** 2) * math.cos(lat0)
    xy = [(math.radians(lon) * east, math.radians(lat) * north) for lat, lon in [home[:2], *points]]
    return [math.dist(p, q) for p, q in zip(xy, xy[1:])]


def test_the_installed_command_runs_as_a_subprocess(tmp_path):
    import subprocess

    csv = tmp_path / "p.csv"
    run = subprocess.run([sys.executable, "-m", "uavplan.cli", "plan", str(DEPOT), *METRIC, "--out", str(csv)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "status:     found" in run.stdout and csv.read_text().startswith("x_m,y_m\n")
    bad = subprocess.run([sys.executable, "-m", "uavplan.cli", "plan", str(DEPOT), *METRIC, "--out", str(tmp_path / "m.plan")],
                         capture_output=True, text=True, timeout=300)
    assert bad.returncode == 2 and "--origin" in bad.stderr and "status:" not in bad.stdout


def test_the_trajectory_option_flies_the_smoothed_curve(tmp_path, capsys):
    import numpy as np
    from uavplan.flight import Vehicle, time_parametrize
    from uavplan.methods import improved_2d

    grid = np.zeros((30, 30), bool)
    grid[10:20, 5:25] = True
    np.save(tmp_path / "g.npy", grid)
    argv = ["plan", str(tmp_path / "g.npy"), "--start", "2,2", "--goal", "27,27", "--method", "improved_2d", "--cell-size", "2",
            "--vehicle", "max_speed=5,max_accel=2,max_climb_rate=1,max_descent_rate=1", "--trajectory", "time_parametrize"]
    assert cli.main(argv) == 0
    printed = capsys.readouterr().out
    expected = time_parametrize(improved_2d(grid, (2, 2), (27, 27)).smooth, Vehicle(5, 2, 1, 1), cell_size=2.0)
    assert f"duration:   {expected.duration:.3f} s over {expected.length:.3f} m" in printed
    with pytest.raises(SystemExit) as stopped:
        cli.main([*argv[:-1], "fastest"])
    assert stopped.value.code == 2 and "--trajectory" in capsys.readouterr().err
