"""Results that say what they mean (issue 25, items 5-7): truth is ``found``, ``Plan3D`` has a
message, :func:`uavplan.nearest_free` against a scan of every cell, the radius's no_path
message names the bottleneck, and the map readers' errors name the argument."""

import os
import sys

import numpy as np
import pytest
import uavplan
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from uavplan import data, maps, methods


def walled(shape=(10, 10)):
    grid = np.zeros(shape, dtype=bool)
    grid[shape[0] // 2] = True
    return grid


@pytest.mark.parametrize(
    "plan",
    [
        lambda g: uavplan.astar(g, (0, 0), (9, 9)),
        lambda g: uavplan.shortest_path(g, (0, 0), (9, 9)),
        lambda g: uavplan.theta_star(g, (0, 0), (9, 9)),
        lambda g: methods.traditional_2d(g, (0, 0), (9, 9)),
        lambda g: methods.improved_2d(g, (0, 0), (9, 9)),
    ],
)
def test_truth_is_found(plan):
    open_grid, wall = np.zeros((10, 10), dtype=bool), walled()
    found, blocked = plan(open_grid), plan(wall)
    assert (found.status, bool(found)) == ("found", True)
    assert (blocked.status, bool(blocked)) == ("no_path", False)
    assert ["found" if r else "missed" for r in (found, blocked)] == ["found", "missed"]


def test_budget_exhausted_is_falsy():
    r = uavplan.astar(np.zeros((30, 30)), (0, 0), (29, 29), max_expansions=3)
    assert r.status == "budget_exhausted" and not r and r.found is False


def test_plan_3d_says_why_nothing_was_found():
    grid = np.zeros((8, 8, 4), dtype=bool)
    grid[4] = True
    for method in ("astar", "optimal", "theta_star"):
        r = methods.plan_3d(grid, (1, 1, 1), (6, 6, 1), method)
        assert not r and r.message, method
    assert "expansions" in methods.plan_3d(grid, (1, 1, 1), (6, 6, 1), "astar").message
    assert "not reachable" in methods.plan_3d(grid, (1, 1, 1), (6, 6, 1), "optimal").message
    found = methods.plan_3d(np.zeros((8, 8, 4), dtype=bool), (1, 1, 1), (6, 6, 1))
    assert found and found.message == ""
    rrt = methods.plan_3d(grid, (1, 1, 1), (6, 6, 1), "rrt", max_samples=50)
    assert not rrt and "samples" in rrt.message


def scanned(grid, cell, radius):
    """The nearest accepted cell by trying every cell: free, and its centre's clearance >= radius
    (uavplan.clearance), ties to the smallest coordinates."""
    best = None
    for p in np.ndindex(grid.shape):
        if grid[p] or (radius > 0 and uavplan.clearance(grid, [p]) < radius * (1 - 1e-12)):
            continue
        key = (sum((a - b) ** 2 for a, b in zip(p, cell)), p)
        best = key if best is None or key < best else best
    return None if best is None else best[1]


@settings(deadline=None, max_examples=60)
@given(
    hnp.arrays(bool, st.sampled_from([(7, 6), (9, 9), (4, 5, 3)]), elements=st.booleans()),
    st.data(),
    st.sampled_from([0.0, 0.5, 0.75, 1.0, 1.2, 1.5, 2.0]),
)
def test_nearest_free_is_the_nearest_cell_a_scan_accepts(grid, data, radius):
    cell = tuple(data.draw(st.integers(0, n - 1)) for n in grid.shape)
    found = uavplan.nearest_free(grid, cell, radius=radius)
    assert found == scanned(grid, cell, radius)
    if found is not None and radius > 0:
        # The planners accept it as an end at that radius (no ValueError).
        uavplan.astar(grid, found, found, radius=radius)


def test_nearest_free_refuses_bad_arguments():
    grid = np.zeros((5, 5))
    with pytest.raises(IndexError, match="cell"):
        uavplan.nearest_free(grid, (5, 0))
    with pytest.raises(ValueError, match="cell"):
        uavplan.nearest_free(grid, (1, 1, 1))
    with pytest.raises(ValueError, match="radius"):
        uavplan.nearest_free(grid, (1, 1), radius=-1)
    with pytest.raises(TypeError, match="cell"):
        uavplan.nearest_free(grid, (1.5, 1))


def test_a_radius_no_path_names_the_bottleneck_in_cells():
    grid = np.zeros((20, 20), dtype=bool)
    grid[10, :] = True
    grid[10, 9:12] = False  # a gap three cells wide: its middle cell keeps 1.5 from the wall's ends
    for plan in (uavplan.astar, uavplan.shortest_path, uavplan.theta_star):
        r = plan(grid, (3, 3), (16, 16), radius=2.0)
        assert r.status == "no_path"
        assert "bottleneck is cell (10, 10), clearance 1.5 cells" in r.message and "in cells" in r.message
    # The bottleneck is the largest radius that reaches the goal.
    assert uavplan.astar(grid, (3, 3), (16, 16), radius=1.5).found
    assert not uavplan.astar(grid, (3, 3), (16, 16), radius=1.5 + 1e-9).found


@settings(deadline=None, max_examples=40)
@given(hnp.arrays(bool, (14, 14), elements=st.sampled_from([False] * 3 + [True])))
def test_the_bottleneck_is_the_largest_radius_that_reaches_the_goal(grid):
    grid[:5, :5] = grid[9:, 9:] = False  # the ends (2, 2) and (11, 11) keep 2.5 from everything
    ends = (2, 2), (11, 11)
    r = uavplan.astar(grid, *ends, radius=2.5)
    if r.found or not uavplan.astar(grid, *ends).found:
        return
    clear = float(r.message.split("clearance ")[1].split(" cells")[0])
    cell = tuple(int(v) for v in r.message.split("bottleneck is cell (")[1].split(")")[0].split(","))
    assert clear == pytest.approx(uavplan.clearance(grid, [cell]), rel=1e-3) and clear < 2.5
    assert uavplan.astar(grid, *ends, radius=clear * (1 - 1e-3)).found
    assert not uavplan.astar(grid, *ends, radius=min(clear * (1 + 1e-3), 2.5)).found


def test_an_end_too_close_points_to_nearest_free():
    with pytest.raises(ValueError, match=r"nearest_free"):
        uavplan.astar(walled((20, 20)), (0, 0), (19, 19), radius=2.0)


def test_a_pgm_given_for_the_yaml_is_named():
    with pytest.raises(ValueError, match=r"yaml_path: .*depot\.pgm.*an image.*\.yaml"):
        maps.load_ros_map(data.path("depot.pgm"))


def test_a_missing_movingai_map_names_the_argument_and_file(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"path: no MovingAI map .*nope\.map.*no such file"):
        maps.load_movingai(tmp_path / "nope.map")
    with pytest.raises(FileNotFoundError, match="a directory"):
        maps.load_movingai(tmp_path)


@pytest.mark.parametrize("module, package", [("yaml", "PyYAML"), ("PIL.Image", "Pillow")])
def test_the_ros_reader_says_which_extra_to_install(monkeypatch, module, package):
    monkeypatch.setitem(sys.modules, module, None)
    with pytest.raises(ImportError, match=rf"needs {package}: pip install 'uavplan\[ros\]'"):
        maps.load_ros_map(data.path("depot.yaml"))


def test_the_maps_folder_message_says_where_it_looked(monkeypatch, tmp_path):
    monkeypatch.delenv("UAVPLAN_MOVINGAI_DIR", raising=False)
    monkeypatch.chdir(tmp_path)
    text = maps.movingai_dir_searched()
    assert str(tmp_path) in text and "UAVPLAN_MOVINGAI_DIR is unset" in text and "set UAVPLAN_MOVINGAI_DIR" in text
    assert "None" not in text
    monkeypatch.setenv("UAVPLAN_MOVINGAI_DIR", os.fspath(tmp_path / "m"))
    assert f"$UAVPLAN_MOVINGAI_DIR={tmp_path / 'm'}" in maps.movingai_dir_searched()
