"""The cost layers of uavplan.costs (issue 21, item 1) against independent references: the exact
distance to the blocked squares by brute force over every blocked cell (and shapely's distance),
nav2's inflation formula by hand, nav2's cost values and its publisher's translation table,
heights above the ground by min_height_above_ground at every voxel centre, and the geofence
raster against shapely's own per-cell geometry on hypothesis-generated polygons and frames.
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from uavplan import costs, data, maps
from uavplan.maps.ros import occupancy_costs
from uavplan.methods.terrain_3d import min_height_above_ground

shapely = pytest.importorskip("shapely")
pytest.importorskip("pymap3d")
from uavplan.geo import GeoFrame  # noqa: E402

SETTINGS = settings(deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow])


def grids(ndim: int, side: int = 9):
    shape = st.tuples(*[st.integers(1, side)] * ndim)
    return shape.flatmap(
        lambda s: st.lists(st.booleans(), min_size=math.prod(s), max_size=math.prod(s)).map(
            lambda cells: np.array(cells, dtype=bool).reshape(s)
        )
    )


def brute_distance(grid: np.ndarray) -> np.ndarray:
    """Distance from every cell centre to every blocked closed unit square, minimised by brute force."""
    centres = np.argwhere(np.ones(grid.shape, dtype=bool)).astype(float)
    blocked = np.argwhere(grid).astype(float)
    if len(blocked) == 0:
        return np.full(grid.shape, np.inf)
    gap = np.maximum(np.abs(centres[:, None, :] - blocked[None, :, :]) - 0.5, 0.0)
    return np.sqrt((gap**2).sum(axis=2)).min(axis=1).reshape(grid.shape)


@SETTINGS
@given(grids(2))
def test_obstacle_distance_is_the_exact_distance_to_the_blocked_squares_2d(grid):
    assert np.allclose(costs.obstacle_distance(grid), brute_distance(grid), rtol=0, atol=1e-12)


@SETTINGS
@given(grids(3, side=6))
def test_obstacle_distance_is_the_exact_distance_to_the_blocked_cubes_3d(grid):
    assert np.allclose(costs.obstacle_distance(grid), brute_distance(grid), rtol=0, atol=1e-12)


def test_obstacle_distance_equals_shapely_distance_to_the_union_of_squares():
    rng = np.random.default_rng(3)
    grid = rng.random((12, 10)) < 0.15
    union = shapely.union_all([shapely.box(x - 0.5, y - 0.5, x + 0.5, y + 0.5) for x, y in np.argwhere(grid)])
    expected = np.array([[union.distance(shapely.Point(x, y)) for y in range(10)] for x in range(12)])
    assert np.allclose(costs.obstacle_distance(grid), expected, atol=1e-12)


def test_inflation_is_nav2s_formula_by_hand():
    # One obstacle at (0, 0); a 0.05 m map, inscribed radius 0.1 m (2 cells), cost_scaling_factor
    # 10 / m (0.5 per cell), inflation_radius 0.2 m (4 cells); nav2's 252 scale.
    grid = np.zeros((7, 3), dtype=bool)
    grid[0, 0] = True
    layer = costs.inflation(grid, 0.1 / 0.05, decay=10 * 0.05, weight=252.0, cutoff=0.2 / 0.05)
    # Cell (3, 0) is 2.5 cells = 0.125 m from the square: 252 exp(-10 (0.125 - 0.1)).
    assert layer[3, 0] == pytest.approx(252 * math.exp(-0.25), rel=1e-12)
    # Cell (3, 2): gap (2.5, 1.5) cells -> sqrt(8.5) * 0.05 m.
    assert layer[3, 2] == pytest.approx(252 * math.exp(-10 * (math.sqrt(8.5) * 0.05 - 0.1)), rel=1e-12)
    # Within the inscribed radius (cell (2, 0) is 1.5 cells away; (2, 1) sqrt(2.5)) lethal; (5, 0) is past the cutoff.
    assert np.isinf(layer[[0, 1, 2, 2], [0, 0, 0, 1]]).all()
    assert layer[5, 0] == 0.0 and layer[4, 0] == pytest.approx(252 * math.exp(-0.5 * 1.5))


@SETTINGS
@given(grids(2), st.floats(0, 4), st.floats(0, 3), st.floats(0, 10))
def test_inflation_is_lethal_within_the_radius_and_decays_outside(grid, radius, decay, weight):
    layer = costs.inflation(grid, radius, decay=decay, weight=weight)
    d = brute_distance(grid)
    inside = d <= radius
    assert np.isinf(layer[inside]).all() and np.isfinite(layer[~inside]).all()
    with np.errstate(invalid="ignore"):
        expected = weight * np.exp(-decay * (d - radius))
    finite = ~inside & np.isfinite(d)
    assert np.allclose(layer[finite], expected[finite], rtol=1e-12, atol=0)
    # The decay never increases with distance.
    order = np.argsort(d[finite])
    assert (np.diff(layer[finite][order]) <= 1e-12).all()


def test_inflation_without_obstacles_and_bad_arguments():
    assert (costs.inflation(np.zeros((3, 3)), 1.0, decay=1.0) == 0).all()
    assert (costs.inflation(np.zeros((3, 3)), 1.0, decay=0.0, weight=2.0) == 2).all()
    for kwargs, name in [({"radius": -1, "decay": 1}, "radius"), ({"radius": 1, "decay": math.nan}, "decay"),
                         ({"radius": 1, "decay": 1, "weight": -2}, "weight"),
                         ({"radius": 2, "decay": 1, "cutoff": 1}, "cutoff")]:
        with pytest.raises(ValueError, match=name):
            costs.inflation(np.zeros((3, 3)), **kwargs)
    with pytest.raises(TypeError, match="decay"):
        costs.inflation(np.zeros((3, 3)), 1, decay="fast")


def test_from_nav2_maps_every_value():
    values = np.arange(256).reshape(16, 16)
    layer = costs.from_nav2(values, weight=3.0)
    graded = layer.ravel()[:253]
    assert graded[0] == 0 and graded[252] == 3.0 and (np.diff(graded) > 0).all()
    assert np.allclose(graded, np.arange(253) * 3.0 / 252)
    assert np.isinf(layer.ravel()[253:]).all()
    assert costs.from_nav2([255], unknown=7.0)[0] == 7.0 and np.isinf(costs.from_nav2([254], unknown=7.0)[0])


@pytest.mark.parametrize("bad", [[256], [-1], [1.5], [math.nan]])
def test_from_nav2_refuses_values_outside_0_255(bad):
    with pytest.raises(ValueError, match="values"):
        costs.from_nav2(bad)


def test_from_nav2_refuses_non_numbers():
    with pytest.raises(TypeError, match="values"):
        costs.from_nav2([True, False])
    with pytest.raises(TypeError, match="values"):
        costs.from_nav2(["a"])


def nav2_translation(cost: int) -> int:
    """nav2's Costmap2DPublisher cost_translation_table, written out."""
    table = {0: 0, 253: 99, 254: 100, 255: -1}
    return table.get(cost, 1 + (97 * (cost - 1)) // 251)


def test_occupancy_costs_invert_nav2s_publisher_translation():
    nav2 = np.arange(256)
    published = np.array([nav2_translation(int(c)) for c in nav2])
    read = occupancy_costs(published)
    # Each published value reads as the smallest nav2 cost that publishes to it.
    for o in np.unique(published):
        smallest = nav2[published == o].min()
        assert np.all(read[published == o] == costs.from_nav2([smallest])[0])
    # Monotone: a higher nav2 cost never reads cheaper.
    assert (np.diff(read[:253]) >= 0).all()
    assert occupancy_costs([-1], unknown_as_free=True)[0] == 0.0
    with pytest.raises(ValueError, match="occupancy"):
        occupancy_costs([101])


def test_load_ros_map_as_costs_reads_a_costmap_image(tmp_path):
    pil = pytest.importorskip("PIL.Image")
    # A raw-mode map_server image of a published costmap: the pixel is the ROS value, 255 unknown.
    pixels = np.array([[0, 10, 50], [98, 99, 100], [255, 0, 1]], dtype=np.uint8)
    pil.fromarray(pixels).save(tmp_path / "costmap.pgm")
    (tmp_path / "costmap.yaml").write_text(
        "image: costmap.pgm\nmode: raw\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n"
    )
    m = maps.load_ros_map(tmp_path / "costmap.yaml", as_costs=True)
    occupancy = np.where(pixels == 255, -1, pixels.astype(np.int64))[::-1].T  # [x, y], y up
    assert (m.occupancy == occupancy).all()
    assert np.array_equal(m.costs, occupancy_costs(occupancy))
    assert maps.load_ros_map(tmp_path / "costmap.yaml").costs is None
    free = maps.load_ros_map(tmp_path / "costmap.yaml", as_costs=True, unknown_as_free=True)
    assert free.costs[0, 0] == 0.0 and np.isinf(m.costs[0, 0])  # image row 2 is y = 0


def test_depot_costs_block_what_the_grid_blocks():
    m = maps.load_ros_map(data.path("depot.yaml"), as_costs=True)
    assert m.costs.shape == m.grid.shape and np.array_equal(np.isinf(m.costs), m.grid)


@SETTINGS
@given(st.lists(st.integers(0, 7), min_size=12, max_size=12), st.floats(0, 6), st.floats(0, 3), st.integers(0, 2**31))
def test_height_penalty_reads_min_height_above_ground_at_every_voxel_centre(heights, preferred, weight, seed):
    nz = 9
    terrain = np.arange(nz)[None, None, :] < np.array(heights).reshape(3, 4)[:, :, None]
    # Floating obstacles too: a column's ground is its highest blocked voxel below the point.
    rng = np.random.default_rng(seed)
    terrain |= rng.random(terrain.shape) < 0.08
    layer = costs.height_penalty(terrain, preferred, weight)
    assert np.isinf(layer[terrain]).all()
    for x, y, z in np.argwhere(~terrain):
        h = min_height_above_ground(terrain, [[x, y, z]])
        if math.isnan(h):  # no ground below: measured from the grid's floor
            h = z + 0.5
        assert layer[x, y, z] == pytest.approx(weight * abs(h - preferred), abs=1e-12)


def test_height_penalty_refuses_2d_and_bad_numbers():
    with pytest.raises(ValueError, match="terrain"):
        costs.height_penalty(np.zeros((3, 3)), 1.0, 1.0)
    with pytest.raises(ValueError, match="preferred_agl"):
        costs.height_penalty(np.zeros((3, 3, 3)), -1.0, 1.0)
    with pytest.raises(ValueError, match="weight"):
        costs.height_penalty(np.zeros((3, 3, 3)), 1.0, math.inf)


def ring_lonlat(frame: GeoFrame, cells) -> list:
    lla = frame.to_geodetic(np.asarray(cells, dtype=float))
    ring = [[float(lon), float(lat)] for lat, lon, _ in lla]
    return ring + ring[:1]


frames = st.builds(
    GeoFrame,
    st.floats(-60, 60),
    st.floats(-179, 179),
    st.just(100.0),
    st.floats(0.5, 50),
    yaw_deg=st.floats(-180, 180),
)
polygons = st.lists(st.tuples(st.floats(-3, 14), st.floats(-3, 12)), min_size=3, max_size=7).map(
    lambda pts: shapely.convex_hull(shapely.MultiPoint(pts))
).filter(lambda p: p.geom_type == "Polygon" and p.area > 0.05)


@SETTINGS
@given(frames, polygons)
def test_geofence_marks_exactly_the_cells_whose_square_meets_the_zone(frame, polygon):
    shape = (11, 9)
    zone = {"type": "Polygon", "coordinates": [ring_lonlat(frame, list(polygon.exterior.coords))]}
    layer = costs.geofence(shape, frame, zone)
    assert set(np.unique(layer)) <= {0.0, math.inf}
    inner = polygon.buffer(-1e-6)
    for x in range(shape[0]):
        for y in range(shape[1]):
            square = shapely.box(x - 0.5, y - 0.5, x + 0.5, y + 0.5)
            # Undecidable within the round trip through WGS84 (1e-6 cells): skip those cells.
            if polygon.distance(square) > 1e-6:
                assert layer[x, y] == 0.0, (x, y)
            elif not square.intersection(inner).is_empty:
                assert layer[x, y] == math.inf, (x, y)


def test_geofence_collections_holes_files_penalties_and_3d(tmp_path):
    frame = GeoFrame(47.397742, 8.545594, 488.0, cell_size=5.0)
    outer = [[1.2, 1.2], [8.8, 1.2], [8.8, 8.8], [1.2, 8.8]]
    hole = [[3.8, 3.8], [6.2, 3.8], [6.2, 6.2], [3.8, 6.2]]
    far = [[12.3, 0.3], [13.7, 0.3], [13.7, 1.7]]
    collection = {
        "type": "FeatureCollection",
        "features": [
            {"type": "Feature", "properties": {"name": "ring"},
             "geometry": {"type": "Polygon", "coordinates": [ring_lonlat(frame, outer), ring_lonlat(frame, hole)]}},
            {"type": "Feature", "properties": {},
             "geometry": {"type": "MultiPolygon", "coordinates": [[ring_lonlat(frame, far)]]}},
        ],
    }
    file = tmp_path / "zones.geojson"
    file.write_text(json.dumps(collection))
    layer = costs.geofence((15, 10), frame, file, penalty=4.0)
    assert np.array_equal(layer, costs.geofence((15, 10), frame, collection, penalty=4.0))
    assert layer[1, 1] == 4.0 and layer[5, 5] == 0.0 and layer[4, 4] == 4.0 and layer[0, 5] == 0.0
    assert layer[13, 1] == 4.0 and layer[11, 5] == 0.0
    volume = costs.geofence((15, 10, 4), frame, collection)
    assert volume.shape == (15, 10, 4) and np.array_equal(np.isinf(volume), np.repeat((layer > 0)[:, :, None], 4, axis=2))
    # A zone wholly off the grid marks nothing.
    off = {"type": "Polygon", "coordinates": [ring_lonlat(frame, [[100, 100], [101, 100], [101, 101]])]}
    assert (costs.geofence((15, 10), frame, off) == 0).all()


def test_geofence_refuses_what_is_not_a_polygon_zone():
    frame = GeoFrame(47.4, 8.5, 0.0, cell_size=1.0)
    point = {"type": "Feature", "geometry": {"type": "Point", "coordinates": [8.5, 47.4]}, "properties": {}}
    with pytest.raises(ValueError, match="Point"):
        costs.geofence((4, 4), frame, point)
    bowtie = {"type": "Polygon", "coordinates": [[[8.5, 47.4], [8.6, 47.5], [8.6, 47.4], [8.5, 47.5], [8.5, 47.4]]]}
    with pytest.raises(ValueError, match="valid"):
        costs.geofence((4, 4), frame, bowtie)
    square = {"type": "Polygon", "coordinates": [[[8.5, 47.4], [8.6, 47.4], [8.6, 47.5], [8.5, 47.4]]]}
    with pytest.raises(ValueError, match="penalty"):
        costs.geofence((4, 4), frame, square, penalty=0)
    with pytest.raises(ValueError, match="shape"):
        costs.geofence((4,), frame, square)
    with pytest.raises(TypeError, match="frame"):
        costs.geofence((4, 4), "wgs84", square)
    with pytest.raises(ValueError, match="zones"):
        costs.geofence((4, 4), frame, [1, 2])
