"""uavplan.maps: the MovingAI loaders against the facts in the benchmark README, and bad input."""

import dataclasses
import math
import re
from pathlib import Path

import numpy as np
import pytest
from uavplan.maps import Scenario, load_movingai, load_movingai_scenarios, movingai_dir

DATA = Path(__file__).resolve().parent / "data"

# README "2D files" table: map -> (width, height, passable cells, scenario file, scenario lines).
MAPS_2D = {
    "random-32-32-20": (32, 32, 819, "random-32-32-20-random-1.scen", 409),
    "maze-32-32-2": (32, 32, 666, "maze-32-32-2-random-1.scen", 333),
    "room-64-64-8": (64, 64, 3232, "room-64-64-8-random-1.scen", 1000),
    "warehouse-10-20-10-2-1": (161, 63, 5699, "warehouse-10-20-10-2-1-random-1.scen", 1000),
    "arena": (49, 49, 2054, "arena.map.scen", 160),
    "den312d": (65, 81, 2445, "den312d.map.scen", 290),
    "lak303d": (194, 194, 14784, "lak303d.map.scen", 1060),
    "brc202d": (530, 481, 43151, "brc202d.map.scen", 2519),
    "Berlin_1_256": (256, 256, 47540, "Berlin_1_256.map.scen", 910),
    "Boston_0_256": (256, 256, 47768, "Boston_0_256.map.scen", 950),
    "Paris_1_256": (256, 256, 47240, "Paris_1_256.map.scen", 1090),
    "Milan_1_1024": (1024, 1024, 795765, "Milan_1_1024.map.scen", 3680),
    "maze512-1-0": (512, 512, 131071, "maze512-1-0.map.scen", 12120),
    "random512-40-0": (512, 512, 104950, "random512-40-0.map.scen", 3170),
    "8room_000": (512, 512, 206642, "8room_000.map.scen", 1940),
    "AcrosstheCape": (768, 768, 392287, "AcrosstheCape.map.scen", 2940),
}
# README "Two generations of .scen files": these print lengths to <= 6 significant digits.
OLD_GENERATION = {"arena", "lak303d", "brc202d", "8room_000", "AcrosstheCape"}
# README "Oddities": the only lines whose bucket is not floor(length / 4) (rounded up when printed).
BUCKET_EXCEPTIONS = {"AcrosstheCape": [(264, 1060.0), (279, 1120.0)]}
# README "3D files" table: map -> ((X, Y, Z), blocked voxels); every .3dscen has 10000 problems.
MAPS_3D = {
    "Simple": ((105, 132, 105), 512),
    "Complex": ((246, 154, 205), 46298),
    "A1": ((896, 390, 255), 123236),
    "DA1": ((389, 313, 511), 140501),
    "BC1": ((853, 245, 321), 222663),
}
BUNDLED = ["random-32-32-20", "maze-32-32-2", "room-64-64-8"]


def assert_on_free_cells(grid, scenarios):
    cells = np.array([s.start for s in scenarios] + [s.goal for s in scenarios])
    assert cells.shape[1] == grid.ndim
    assert ((cells >= 0) & (cells < grid.shape)).all()
    assert not grid[tuple(cells.T)].any(), "a start or goal lies on a blocked cell"


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_copies(name):
    width, height, passable, scen, count = MAPS_2D[name]
    grid = load_movingai(DATA / f"{name}.map")
    scenarios = load_movingai_scenarios(DATA / scen)
    assert grid.shape == (width, height)
    assert int((~grid).sum()) == passable
    assert len(scenarios) == count
    assert_on_free_cells(grid, scenarios)


@pytest.mark.parametrize("name", MAPS_2D)
def test_map_2d_matches_readme(movingai, name):
    width, height, passable, _, _ = MAPS_2D[name]
    grid = load_movingai(movingai / "2d" / f"{name}.map")
    assert grid.dtype == np.bool_ and grid.flags.c_contiguous
    assert grid.shape == (width, height)
    assert int((~grid).sum()) == passable


@pytest.mark.parametrize("name", MAPS_2D)
def test_scenarios_2d_match_readme(movingai, name):
    _, _, _, scen, count = MAPS_2D[name]
    scenarios = load_movingai_scenarios(movingai / "2d" / scen)
    assert len(scenarios) == count
    assert_on_free_cells(load_movingai(movingai / "2d" / f"{name}.map"), scenarios)
    names = {s.map_name for s in scenarios}
    if name in OLD_GENERATION:
        assert len(names) == 1 and re.fullmatch(rf"maps/\w+/{re.escape(name)}\.map", names.pop())
        assert max(s.decimals for s in scenarios) <= 5
        assert max(len(str(int(s.optimal))) + s.decimals for s in scenarios) <= 6
    else:
        assert names == {f"{name}.map"}
        assert {s.decimals for s in scenarios} == {8}
    odd = [(s.bucket, s.optimal) for s in scenarios if s.bucket != math.floor(s.optimal / 4)]
    assert odd == BUCKET_EXCEPTIONS.get(name, [])


@pytest.mark.parametrize("name", MAPS_3D)
def test_map_3d_matches_readme(movingai, name):
    shape, blocked = MAPS_3D[name]
    grid = load_movingai(movingai / "3d" / f"{name}.3dmap")
    assert grid.dtype == np.bool_ and grid.flags.c_contiguous
    assert grid.shape == shape
    assert int(grid.sum()) == blocked


@pytest.mark.parametrize("name", MAPS_3D)
def test_scenarios_3d_match_readme(movingai, name):
    scenarios = load_movingai_scenarios(movingai / "3d" / f"{name}.3dmap.3dscen")
    assert len(scenarios) == 10000
    assert {s.map_name for s in scenarios} == {f"{name}.3dmap"}
    assert {s.bucket for s in scenarios} == {None}
    assert {s.decimals for s in scenarios} == {8}
    assert_on_free_cells(load_movingai(movingai / "3d" / f"{name}.3dmap"), scenarios)


def test_milan_crlf(movingai, tmp_path):
    raw = (movingai / "2d" / "Milan_1_1024.map").read_bytes()
    assert raw.count(b"\r\n") == 1028  # 4 header lines + 1024 rows, all CRLF
    lf = tmp_path / "Milan_1_1024.map"
    lf.write_bytes(raw.replace(b"\r\n", b"\n"))
    assert np.array_equal(load_movingai(movingai / "2d" / "Milan_1_1024.map"), load_movingai(lf))


def test_berlin_missing_final_newline(movingai, tmp_path):
    raw = (movingai / "2d" / "Berlin_1_256.map").read_bytes()
    assert not raw.endswith(b"\n")
    terminated = tmp_path / "Berlin_1_256.map"
    terminated.write_bytes(raw + b"\n")
    grid = load_movingai(movingai / "2d" / "Berlin_1_256.map")
    assert grid.shape == (256, 256)
    assert np.array_equal(grid, load_movingai(terminated))


def test_single_tree_in_random_32_32_20():
    # The README puts this T at (x=31, y=17): that is its 1-based column. 0-based (the
    # convention of the README and of the loader) it is character 30 of row 17, i.e. (30, 17).
    path = DATA / "random-32-32-20.map"
    rows = path.read_text().splitlines()[4:]
    assert "".join(rows).count("T") == 1 and rows[17][30] == "T"
    grid = load_movingai(path)
    assert grid[30, 17] and grid[31, 17]  # the T and the '@' beside it
    assert int(grid.sum()) == "".join(rows).count("@") + 1


def test_grid_orientation_and_terrain(tmp_path):
    path = tmp_path / "tiny.map"
    path.write_text("type octile\nheight 2\nwidth 4\nmap\n@.GS\nOTW.\n")
    grid = load_movingai(path)
    assert grid.shape == (4, 2)  # [x, y]: cell (x, y) is character x of row y
    assert grid.tolist() == [[True, True], [False, True], [False, True], [False, False]]


def test_voxels(tmp_path):
    path = tmp_path / "tiny.3dmap"
    path.write_text("voxel 2 3 4\n1 2 3\n0 0 0\n\n")
    grid = load_movingai(path)
    assert grid.shape == (2, 3, 4)
    assert sorted(map(tuple, np.argwhere(grid).tolist())) == [(0, 0, 0), (1, 2, 3)]
    empty = tmp_path / "empty.3dmap"
    empty.write_text("voxel 1 1 1")
    assert load_movingai(empty).tolist() == [[[False]]]


@pytest.mark.parametrize(
    "name, text",
    [
        ("a.map", "type octile\nheight 2\nwidth 3\nmap\n.@.\n..@\n"),
        ("a.3dmap", "voxel 3 3 3\n0 1 2\n2 2 2\n"),
        ("a.scen", "version 1\n0\ta.map\t3\t2\t0\t0\t2\t1\t2.41421356\n"),
        ("a.3dscen", "version 1\na.3dmap\n0 0 0 1 1 1 1.73205081 1.000\n"),
    ],
)
def test_crlf_and_missing_final_newline(tmp_path, name, text):
    load = load_movingai_scenarios if "scen" in name else load_movingai
    variants = {"lf": text, "crlf": text.replace("\n", "\r\n"), "no-final-newline": text[:-1]}
    loaded = []
    for label, content in variants.items():
        path = tmp_path / f"{label}-{name}"
        path.write_bytes(content.encode())
        loaded.append(load(path))
    if "scen" in name:
        assert loaded[0] == loaded[1] == loaded[2] and len(loaded[0]) == 1
    else:
        assert all(np.array_equal(loaded[0], other) for other in loaded[1:])


def test_scenario_fields(tmp_path):
    path = tmp_path / "a.scen"
    path.write_text(
        "version 1\n"
        "1\tmaps/dao/a.map\t49\t49\t1\t3\t3\t1\t3.41421\n"
        "0\tmaps/dao/a.map\t49\t49\t1\t11\t1\t12\t1\n"
        "251\tmaps/dao/a.map\t49\t49\t2\t5\t40\t7\t1007.22\n"
        "0\ta.map\t49\t49\t1\t11\t1\t12\t1.00000000\n"
    )
    assert load_movingai_scenarios(path) == [
        Scenario((1, 3), (3, 1), 3.41421, 5, bucket=1, map_name="maps/dao/a.map"),
        Scenario((1, 11), (1, 12), 1.0, 0, bucket=0, map_name="maps/dao/a.map"),
        Scenario((2, 5), (40, 7), 1007.22, 2, bucket=251, map_name="maps/dao/a.map"),
        Scenario((1, 11), (1, 12), 1.0, 8, bucket=0, map_name="a.map"),
    ]
    voxel = tmp_path / "a.3dscen"
    voxel.write_text("version 1\nA1.3dmap\n101 109 191 577 273 142 562.04094761 1.005\n")
    assert load_movingai_scenarios(voxel) == [
        Scenario((101, 109, 191), (577, 273, 142), 562.04094761, 8, map_name="A1.3dmap")
    ]


def test_scenario_is_frozen():
    scenario = Scenario((0, 0), (1, 1), 1.41421356, 8)
    with pytest.raises(dataclasses.FrozenInstanceError):
        scenario.optimal = 2.0  # type: ignore[misc]


MAP_HEADER = "type octile\nheight 2\nwidth 3\nmap\n"


@pytest.mark.parametrize(
    "name, text, line, fragment",
    [
        ("short-row.map", MAP_HEADER + "...\n..\n", 6, "expected 3 characters"),
        ("long-row.map", MAP_HEADER + "....\n...\n", 5, "expected 3 characters"),
        ("few-rows.map", MAP_HEADER + "...\n", 6, "expected 2 grid rows"),
        ("many-rows.map", MAP_HEADER + "...\n...\n...\n", 7, "expected 2 grid rows"),
        ("terrain.map", MAP_HEADER + "...\n.x.\n", 6, "unknown terrain 'x' at x=1"),
        ("header.map", "type octile\nheight two\nwidth 3\nmap\n...\n...\n", None, "integer"),
        ("key.map", "type octile\ndepth 2\nwidth 3\nmap\n", 2, "expected 'type T'"),
        ("no-map-line.map", "type octile\nheight 2\nwidth 3", None, "no 'map' line"),
        ("blank-header.map", "type octile\nheight 2\nwidth 3\n", 4, "or 'map', got b''"),
        ("unknown.map", "P1\n3 2\n", 1, "not a MovingAI map"),
        ("pair.3dmap", "voxel 2 2 2\n0 0 0\n1 1\n", 3, "three non-negative integers"),
        ("four.3dmap", "voxel 2 2 2\n0 0 0 0\n", 2, "three non-negative integers"),
        ("negative.3dmap", "voxel 2 2 2\n0 0 0\n-1 0 0\n", 3, "three non-negative integers"),
        ("float.3dmap", "voxel 2 2 2\n0.5 0 0\n", 2, "three non-negative integers"),
        ("huge.3dmap", "voxel 2 2 2\n0 0 1234567890123456789\n", 2, "three non-negative"),
        ("outside.3dmap", "voxel 2 2 2\n1 1 1\n0 2 0\n", 3, "outside the (2, 2, 2) box"),
        ("size.3dmap", "voxel 2 2\n", 1, "expected 'voxel X Y Z'"),
        ("version.scen", "0\ta.map\t3\t2\t0\t0\t2\t1\t2.41421356\n", 1, "'version N'"),
        ("fields.scen", "version 1\n0\ta.map\t3\t2\t0\t0\t2\t2.4\n", 2, "expected 9 fields"),
        ("length.scen", "version 1\n\n0\ta.map\t3\t2\t0\t0\t2\t1\tabc\n", 3, "decimal"),
        ("coord.scen", "version 1\n0\ta.map\t3\t2\t-1\t0\t2\t1\t2.4\n", 2, "integer, got '-1'"),
        ("fields.3dscen", "version 1\na.3dmap\n0 0 0 1 1 1 1.7\n", 3, "expected 8 fields"),
        ("ratio.3dscen", "version 1\na.3dmap\n0 0 0 1 1 1 1.7 x\n", 3, "decimal"),
    ],
)
def test_malformed_input(tmp_path, name, text, line, fragment):
    path = tmp_path / name
    path.write_text(text)
    load = load_movingai_scenarios if "scen" in name else load_movingai
    where = re.escape(str(path)) + (f":{line}:" if line else ":")
    with pytest.raises(ValueError, match=where) as excinfo:
        load(path)
    assert fragment in str(excinfo.value)


@pytest.mark.parametrize("load", [load_movingai, load_movingai_scenarios])
def test_missing_file(tmp_path, load):
    with pytest.raises(FileNotFoundError, match="nowhere.map"):
        load(tmp_path / "nowhere.map")


def test_movingai_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("UAVPLAN_MOVINGAI_DIR", str(tmp_path / "elsewhere"))
    assert movingai_dir() == tmp_path / "elsewhere"
    monkeypatch.delenv("UAVPLAN_MOVINGAI_DIR")
    maps = tmp_path / "shared" / "maps" / "movingai"
    maps.mkdir(parents=True)
    (tmp_path / "repo" / "tests").mkdir(parents=True)
    monkeypatch.chdir(tmp_path / "repo" / "tests")
    assert movingai_dir() == maps
