"""Real map formats in: ROS map_server maps, OctoMap files and elevation models.

ROS maps are written here with Pillow and read back with hand-computed expectations for every
mode (nav2's map_io rules); the two nav2 maps of ../shared are checked against the figures of
their README. OctoMap trees are built with the OctoMap library (pyoctomap) from known boxes,
written, loaded, and every voxel compared; the library's own sample is checked against its
README and, voxel by voxel on a sample, against the library's ``search``. Tests on ../shared
skip without it (CI requires it).
"""

from __future__ import annotations

import hashlib
import math
import os
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from uavplan import astar, data
from uavplan.geo import MapFrame
from uavplan.maps import (
    load_dem,
    load_octomap,
    load_ros_map,
    movingai_dir,
    movingai_dir_searched,
    terrain_from_heights,
)



@pytest.fixture(scope="session")
def shared_maps() -> Path:
    """../shared/maps (holding ros/ and octomap/): skipped when missing, required in CI."""
    found = movingai_dir()
    directory = None if found is None else found.parent
    if directory is None or not ((directory / "ros").is_dir() and (directory / "octomap").is_dir()):
        beside = "" if directory is None else f" in {directory}"
        message = f"shared maps (ros/, octomap/) not found beside the MovingAI maps{beside}: {movingai_dir_searched()}"
        if os.environ.get("UAVPLAN_REQUIRE_MAPS") == "1":
            pytest.fail(message)
        pytest.skip(message)
    return directory


def write_ros(tmp_path: Path, pixels: np.ndarray, mode: str | None = "trinary", **keys) -> Path:
    image = "m.png" if pixels.ndim == 3 else "m.pgm"
    Image.fromarray(pixels).save(tmp_path / image)
    doc = {"image": image, "resolution": 0.5, "origin": [-1.0, 2.0, 0.0], "negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.25}
    if mode is not None:
        doc["mode"] = mode
    doc.update(keys)
    import yaml

    (tmp_path / "m.yaml").write_text(yaml.safe_dump(doc))
    return tmp_path / "m.yaml"


# --- ROS ------------------------------------------------------------------------------------


def test_trinary_pixels_flip_and_frame(tmp_path):
    # Image rows top to bottom; p = (255 - v) / 255: 0 -> 1.0 occupied, 254 -> 0.004 free,
    # 205 -> 0.196 free (< 0.25), 128 -> 0.498 unknown.
    pixels = np.array([[0, 254, 205], [128, 254, 0]], dtype=np.uint8)
    m = load_ros_map(write_ros(tmp_path, pixels))
    assert m.grid.shape == (3, 2)  # [x, y]: width 3, height 2
    # Row 0 of the image is the top, y = 1.
    expected = np.array([[100, 0, 0], [-1, 0, 100]], dtype=np.int8)  # rows y = 1, then y = 0
    np.testing.assert_array_equal(m.occupancy[:, 1], expected[0])
    np.testing.assert_array_equal(m.occupancy[:, 0], expected[1])
    np.testing.assert_array_equal(m.grid, (m.occupancy == 100) | (m.occupancy < 0))
    free_unknown = load_ros_map(write_ros(tmp_path, pixels), unknown_as_free=True)
    np.testing.assert_array_equal(free_unknown.grid, m.occupancy == 100)
    assert m.frame == MapFrame(0.5, origin=(-1.0, 2.0), yaw_deg=0.0)
    # Cell (0, 0)'s centre is half a cell inside the origin corner.
    np.testing.assert_allclose(m.frame.to_metres([[0, 0]]), [[-0.75, 2.25]])


def test_negate_scale_raw_and_alpha(tmp_path):
    grey = np.array([[0, 100, 255]], dtype=np.uint8)
    # negate: p = v / 255: 0 free, 0.39 unknown, 1 occupied.
    negated = load_ros_map(write_ros(tmp_path, grey, negate=1))
    np.testing.assert_array_equal(negated.occupancy[:, 0], [0, -1, 100])
    # scale: between the thresholds p maps linearly: p(100) = 155/255, rint((p - .25) / .4 * 100).
    scaled = load_ros_map(write_ros(tmp_path, grey, mode="scale"))
    p = 155 / 255
    np.testing.assert_array_equal(scaled.occupancy[:, 0], [100, round((p - 0.25) / 0.4 * 100), 0])
    # raw: the value itself when in 0..100.
    raw = load_ros_map(write_ros(tmp_path, np.array([[0, 42, 100, 101, 255]], dtype=np.uint8), mode="raw"))
    np.testing.assert_array_equal(raw.occupancy[:, 0], [0, 42, 100, -1, -1])
    # scale with alpha: a pixel that is not opaque is unknown.
    rgba = np.array([[[0, 0, 0, 255], [0, 0, 0, 128], [254, 254, 254, 255]]], dtype=np.uint8)
    alpha = load_ros_map(write_ros(tmp_path, rgba, mode="scale"))
    np.testing.assert_array_equal(alpha.occupancy[:, 0], [100, -1, 0])
    # trinary with alpha: alpha joins the mean, (254 * 3 + 0) / 4 = 190.5 -> p = 0.253: unknown.
    clear = np.array([[[254, 254, 254, 0]]], dtype=np.uint8)
    np.testing.assert_array_equal(load_ros_map(write_ros(tmp_path, clear)).occupancy, [[-1]])


def test_mode_defaults_to_trinary_and_yaw_is_kept(tmp_path):
    m = load_ros_map(write_ros(tmp_path, np.zeros((2, 2), np.uint8), mode=None, origin=[0.0, 0.0, math.pi / 2]))
    assert m.mode == "trinary" and m.frame.yaw_deg == pytest.approx(90.0)
    np.testing.assert_allclose(m.frame.to_metres([[0, 0]]), [[-0.25, 0.25]], atol=1e-12)


@pytest.mark.parametrize(
    "change,error,match",
    [
        ({"drop": "resolution"}, ValueError, "missing key"),
        ({"mode": "fancy"}, ValueError, "mode"),
        ({"image": "nowhere.pgm"}, FileNotFoundError, "nowhere.pgm"),
        ({"free_thresh": 0.9}, ValueError, "free_thresh"),
        ({"origin": [1, 2]}, ValueError, "origin"),
        ({"resolution": -1.0}, ValueError, "resolution"),
    ],
)
def test_bad_ros_yaml_is_named(tmp_path, change, error, match):
    path = write_ros(tmp_path, np.zeros((2, 2), np.uint8))
    import yaml

    doc = yaml.safe_load(path.read_text())
    if "drop" in change:
        del doc[change["drop"]]
    else:
        doc.update(change)
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(error, match=match):
        load_ros_map(path)
    with pytest.raises(FileNotFoundError, match="yaml_path"):
        load_ros_map(tmp_path / "missing.yaml")


@pytest.mark.parametrize(
    "name,shape,origin,occupied,unknown,free",
    [
        # The README's pixel counts: depot 0: 5,947, 205: 8,894, 254: 170,587 (free_thresh 0.25,
        # so 205 is free); tb3_sandbox 0: 870, 205: 138,683 (free_thresh 0.196 < 50/255: unknown).
        ("depot", (604, 307), (0.0, 0.0), 5947, 0, 8894 + 170587),
        ("tb3_sandbox", (384, 384), (-10.0, -10.0), 870, 138683, 7903),
    ],
)
def test_the_nav2_maps(shared_maps, name, shape, origin, occupied, unknown, free):
    m = load_ros_map(shared_maps / "ros" / f"{name}.yaml")
    assert m.grid.shape == shape and m.frame.resolution == 0.05 and m.frame.origin == origin
    assert (m.occupancy == 100).sum() == occupied
    assert (m.occupancy < 0).sum() == unknown
    assert (m.occupancy == 0).sum() == free
    # The flip: the image's first row is the largest y.
    top_row = np.asarray(Image.open(shared_maps / "ros" / f"{name}.pgm"))[0]
    np.testing.assert_array_equal(m.occupancy[:, -1] == 100, top_row == 0)
    copy = data.path(f"{name}.pgm")
    assert _digest(copy) == _digest(shared_maps / "ros" / f"{name}.pgm")


def test_a_path_across_the_depot(shared_maps):
    m = load_ros_map(shared_maps / "ros" / "depot.yaml")
    start, goal = m.frame.to_cells([[2.0, 2.0], [27.0, 13.0]]).round().astype(int)
    r = astar(m.grid, tuple(start), tuple(goal), radius=4)
    assert r.found and r.min_clearance >= 4


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


# --- OctoMap --------------------------------------------------------------------------------


def build_tree(path: Path, resolution: float = 0.1) -> tuple[set, set]:
    """A tree with an occupied 3x2x2 box and a free 4x4x1 slab (voxel indices from the origin)."""
    from pyoctomap import OcTree

    tree = OcTree(resolution)
    occupied = {(i, j, k) for i in range(2, 5) for j in range(1, 3) for k in range(0, 2)}
    free = {(i, j, 3) for i in range(0, 4) for j in range(0, 4)}
    for cells, state in ((free, False), (occupied, True)):
        for c in cells:
            tree.updateNode(np.array([(v + 0.5) * resolution for v in c]), state)
    tree.updateInnerOccupancy()
    assert tree.writeBinary(str(path))
    return occupied, free


def test_octomap_every_voxel(tmp_path):
    occupied, free = build_tree(tmp_path / "t.bt")
    m = load_octomap(tmp_path / "t.bt")
    assert m.tree_resolution == pytest.approx(0.1)
    lo = np.rint(np.asarray(m.frame.origin) / 0.1).astype(int)
    for index in np.ndindex(m.state.shape):
        cell = tuple(int(v) for v in np.asarray(index) + lo)
        expected = 2 if cell in occupied else 1 if cell in free else 0
        assert m.state[index] == expected, (index, cell)
    np.testing.assert_array_equal(m.grid, m.state != 1)
    np.testing.assert_array_equal(load_octomap(tmp_path / "t.bt", unknown_as_free=True).grid, m.state == 2)


def test_octomap_coarser_grid_and_bounds(tmp_path):
    occupied, free = build_tree(tmp_path / "t.bt")
    fine = load_octomap(tmp_path / "t.bt", bounds=((0, 0, 0), (0.8, 0.4, 0.4)))
    assert fine.grid.shape == (8, 4, 4) and fine.frame.origin == (0.0, 0.0, 0.0)
    coarse = load_octomap(tmp_path / "t.bt", resolution=0.2, bounds=((0, 0, 0), (0.8, 0.4, 0.4)))
    assert coarse.grid.shape == (4, 2, 2)
    blocks = fine.state.reshape(4, 2, 2, 2, 2, 2)
    for index in np.ndindex(4, 2, 2):
        block = blocks[index[0], :, index[1], :, index[2], :]
        expected = 2 if (block == 2).any() else 0 if (block == 0).any() else 1
        assert coarse.state[index] == expected
    with pytest.raises(ValueError, match="resolution"):
        load_octomap(tmp_path / "t.bt", resolution=0.15)
    with pytest.raises(ValueError, match="bounds"):
        load_octomap(tmp_path / "t.bt", bounds=((0, 0, 0), (0, 1, 1)))


def test_octomap_text_format_and_bad_files(tmp_path):
    from pyoctomap import OcTree

    tree = OcTree(0.1)
    tree.updateNode(np.array([0.05, 0.05, 0.05]), True)
    assert tree.write(str(tmp_path / "t.ot"))
    m = load_octomap(tmp_path / "t.ot")
    assert m.grid.shape == (1, 1, 1) and m.state[0, 0, 0] == 2
    (tmp_path / "junk.bt").write_text("not a tree")
    with pytest.raises(ValueError, match="not an OctoMap"):
        load_octomap(tmp_path / "junk.bt")
    with pytest.raises(FileNotFoundError, match="path"):
        load_octomap(tmp_path / "missing.bt")


def test_the_octomap_sample(shared_maps):
    from pyoctomap import OcTree

    path = shared_maps / "octomap" / "geb079.bt"
    m = load_octomap(path)
    # README: resolution 0.08 m, bounds [-8.00, -7.52, -0.32] .. [30.96, 7.44, 2.80] m.
    assert m.tree_resolution == pytest.approx(0.08)
    np.testing.assert_allclose(m.frame.origin, [-8.0, -7.52, -0.32], atol=1e-6)
    np.testing.assert_allclose(np.asarray(m.frame.origin) + 0.08 * np.asarray(m.grid.shape), [30.96, 7.44, 2.80], atol=1e-6)
    tree = OcTree(0.1)
    assert tree.readBinary(str(path))
    rng = np.random.default_rng(0)
    for index in rng.integers(0, m.state.shape, size=(3000, 3)):
        centre = m.frame.to_metres(index[None].astype(float))[0]
        node = tree.search(centre)
        expected = 0 if node is None else 2 if tree.isNodeOccupied(node) else 1
        assert m.state[tuple(index)] == expected, index
    assert _digest(data.path("geb079.bt")) == _digest(path)


# --- Elevation ------------------------------------------------------------------------------


def test_terrain_from_heights_by_hand():
    heights = np.array([[10.0, 12.0], [13.5, 10.0]])
    t = terrain_from_heights(heights, cell_size=5.0, vertical_cell=1.0, top=16.0)
    # z0 = 10 - 1 = 9: layer k spans [9 + k, 10 + k); blocked when 9 + k < height.
    assert t.frame.origin == (0.0, 0.0, 9.0) and t.grid.shape == (2, 2, 7)
    np.testing.assert_array_equal(t.grid[0, 0], [1, 0, 0, 0, 0, 0, 0])
    np.testing.assert_array_equal(t.grid[0, 1], [1, 1, 1, 0, 0, 0, 0])
    np.testing.assert_array_equal(t.grid[1, 0], [1, 1, 1, 1, 1, 0, 0])
    raised = terrain_from_heights(heights, cell_size=5.0, vertical_cell=1.0, top=16.0, clearance=2.0)
    np.testing.assert_array_equal(raised.grid[0, 0], [1, 1, 1, 0, 0, 0, 0])
    assert t.altitude(0) == pytest.approx(9.5)
    with pytest.raises(ValueError, match="heights"):
        terrain_from_heights(np.array([[1.0, math.nan]]), cell_size=1.0)
    with pytest.raises(ValueError, match="cell_size"):
        terrain_from_heights(heights, cell_size=0.0)
    with pytest.raises(ValueError, match="top"):
        terrain_from_heights(heights, cell_size=1.0, top=12.0)


def test_a_dem_from_a_geotiff(tmp_path):
    rasterio = pytest.importorskip("rasterio")
    from affine import Affine

    rows = np.array([[3.0, 4.0, 5.0], [0.0, 1.0, 2.0]])  # north row first
    with rasterio.open(
        tmp_path / "dem.tif", "w", driver="GTiff", height=2, width=3, count=1, dtype="float64",
        crs="EPSG:32632", transform=Affine(10.0, 0.0, 500000.0, 0.0, -10.0, 4000020.0),
    ) as dst:
        dst.write(rows, 1)
    dem = load_dem(tmp_path / "dem.tif")
    np.testing.assert_array_equal(dem.heights, rows[::-1].T)  # [x, y], y = 0 the south row
    assert dem.cell_size == 10.0 and dem.origin == (500000.0, 4000000.0) and dem.crs == "EPSG:32632"
    t = terrain_from_heights(dem.heights, cell_size=dem.cell_size)
    assert t.grid.shape[:2] == (3, 2)
