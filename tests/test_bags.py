"""ROS 2 bags (issue 21, item 3): maps and paths through rosbags, written and read back on the nav2
depot map (uavplan.data): a bag the test writes with rosbags' own Writer reads into the same
RosMap as the map_server files; what uavplan writes reads back through rosbags' own Reader
exactly; a nav2 costmap (nav2_msgs/msg/Costmap, its definition carried by the bag, and the
OccupancyGrid its publisher translates it to) reads as costs.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from uavplan import astar, costs, data, export, maps
from uavplan.maps.ros import occupancy_costs

rosbags = pytest.importorskip("rosbags")
from rosbags.rosbag2 import Reader, Writer  # noqa: E402
from rosbags.typesys import Stores, get_types_from_msg, get_typestore  # noqa: E402

DEPOT = data.path("depot.yaml")

COSTMAP_MSG = """
std_msgs/Header header
nav2_msgs/CostmapMetaData metadata
uint8[] data
"""
COSTMAP_METADATA_MSG = """
builtin_interfaces/Time map_load_time
builtin_interfaces/Time update_time
string layer
float32 resolution
uint32 size_x
uint32 size_y
geometry_msgs/Pose origin
"""


@pytest.fixture(scope="module")
def depot():
    return maps.load_ros_map(DEPOT)


def typestore():
    ts = get_typestore(Stores.ROS2_HUMBLE)
    ts.register(get_types_from_msg(COSTMAP_METADATA_MSG, "nav2_msgs/msg/CostmapMetaData"))
    ts.register(get_types_from_msg(COSTMAP_MSG, "nav2_msgs/msg/Costmap"))
    return ts


def origin_pose(ts, x: float, y: float, yaw: float):
    t = ts.types
    return t["geometry_msgs/msg/Pose"](
        position=t["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
        orientation=t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)),
    )


def write(bag, messages):
    """Write (topic, message) pairs with rosbags' Writer, one timestamp each."""
    ts = typestore()
    with Writer(bag, version=9) as writer:
        connections = {}
        for stamp, (topic, msg) in enumerate(messages):
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msg.__msgtype__, typestore=ts)
            writer.write(connections[topic], stamp, ts.serialize_cdr(msg, msg.__msgtype__))


def occupancy_message(ts, values_xy: np.ndarray, resolution: float, origin, yaw: float = 0.0):
    t = ts.types
    width, height = values_xy.shape
    stamp = t["builtin_interfaces/msg/Time"](sec=0, nanosec=0)
    return t["nav_msgs/msg/OccupancyGrid"](
        header=t["std_msgs/msg/Header"](stamp=stamp, frame_id="map"),
        info=t["nav_msgs/msg/MapMetaData"](map_load_time=stamp, resolution=resolution, width=width, height=height,
                                           origin=origin_pose(ts, *origin, yaw)),
        data=values_xy.T.astype(np.int8).ravel(),   # row by row from the origin: data[y * width + x]
    )


def read_all(bag, topic):
    ts = typestore()
    with Reader(bag) as reader:
        connections = [c for c in reader.connections if c.topic == topic]
        return [(c.msgtype, ts.deserialize_cdr(raw, c.msgtype)) for c, _, raw in reader.messages(connections=connections)]


def test_a_bag_written_by_rosbags_reads_as_the_map_server_map(tmp_path, depot):
    ts = typestore()
    old = np.zeros_like(depot.occupancy)
    # Two messages on /map: the last one is the map.
    write(tmp_path / "depot", [("/map", occupancy_message(ts, old, 0.05, (0.0, 0.0))),
                               ("/map", occupancy_message(ts, depot.occupancy, 0.05, (0.0, 0.0)))])
    m = maps.read_bag_map(tmp_path / "depot")
    assert m.frame == depot.frame and m.mode == "raw" and m.image == tmp_path / "depot"
    assert np.array_equal(m.occupancy, depot.occupancy) and m.occupancy.dtype == np.int8
    assert np.array_equal(m.grid, depot.grid) and m.costs is None
    free = maps.read_bag_map(tmp_path / "depot", unknown_as_free=True, as_costs=True)
    assert np.array_equal(free.costs, occupancy_costs(depot.occupancy, unknown_as_free=True))


def test_a_rotated_origin_comes_back_as_the_frame(tmp_path, depot):
    ts = typestore()
    write(tmp_path / "rotated", [("/map", occupancy_message(ts, depot.occupancy[:50, :40], 0.1, (-3.5, 2.25), yaw=0.5))])
    frame = maps.read_bag_map(tmp_path / "rotated").frame
    assert frame.resolution == 0.1 and frame.origin == (-3.5, 2.25)
    assert frame.yaw_deg == pytest.approx(math.degrees(0.5), abs=1e-12)


def test_write_bag_map_reads_back_in_rosbags_exactly(tmp_path, depot):
    export.write_bag_map(tmp_path / "map", depot, frame_id="world", stamp_ns=1_500_000_000)
    [(msgtype, msg)] = read_all(tmp_path / "map", "/map")
    assert msgtype == "nav_msgs/msg/OccupancyGrid"
    assert msg.header.frame_id == "world" and (msg.header.stamp.sec, msg.header.stamp.nanosec) == (1, 500_000_000)
    assert (msg.info.width, msg.info.height) == depot.occupancy.shape
    assert np.float32(msg.info.resolution) == np.float32(0.05)
    assert (msg.info.origin.position.x, msg.info.origin.position.y) == depot.frame.origin
    assert np.array_equal(np.asarray(msg.data).reshape(msg.info.height, msg.info.width).T, depot.occupancy)
    with pytest.raises(FileExistsError, match="bag"):
        export.write_bag_map(tmp_path / "map", depot)


def test_a_planned_path_reads_back_in_rosbags_exactly(tmp_path, depot):
    from scipy import ndimage

    labels, _ = ndimage.label(~depot.grid, structure=np.ones((3, 3)))
    largest = np.bincount(labels.ravel())[1:].argmax() + 1
    free = np.argwhere(labels == largest)
    start, goal = tuple(free[0]), tuple(free[-1])
    result = astar(depot.grid, start, goal)
    assert result.found
    export.write_bag_path(tmp_path / "plan", result, depot.frame, stamp_ns=42)
    [(msgtype, msg)] = read_all(tmp_path / "plan", "/plan")
    assert msgtype == "nav_msgs/msg/Path" and msg.header.frame_id == "map"
    metres = depot.frame.to_metres(result.path.astype(float))
    poses = np.array([[p.pose.position.x, p.pose.position.y, p.pose.position.z] for p in msg.poses])
    assert np.array_equal(poses[:, :2], metres) and (poses[:, 2] == 0).all()
    assert all(p.header.stamp.nanosec == 42 and p.header.frame_id == "map" for p in msg.poses)
    # Each pose faces the next point.
    for pose, a, b in zip(msg.poses, metres[:-1], metres[1:]):
        q = pose.pose.orientation
        heading = np.array([1 - 2 * q.z**2, 2 * q.w * q.z])
        d = (b - a) / np.linalg.norm(b - a)
        assert np.allclose(heading, d, atol=1e-12) and q.x == 0 and q.y == 0


def test_a_3d_path_keeps_its_heights(tmp_path):
    from uavplan.geo import MapFrame

    frame = MapFrame(0.5, origin=(1.0, 2.0, 10.0), vertical_resolution=0.25)
    path = np.array([[0, 0, 0], [3, 0, 2], [3, 0, 5], [3, 4, 5]], dtype=float)
    export.write_bag_path(tmp_path / "plan3d", path, frame, topic="/uav/plan")
    [(_, msg)] = read_all(tmp_path / "plan3d", "/uav/plan")
    poses = np.array([[p.pose.position.x, p.pose.position.y, p.pose.position.z] for p in msg.poses])
    assert np.array_equal(poses, frame.to_metres(path))
    # The vertical leg keeps the heading before it (+x), the last leg faces +y.
    s = math.sin(math.pi / 4)
    assert np.allclose([p.pose.orientation.z for p in msg.poses], [0.0, 0.0, s, s], atol=1e-15)


def test_a_nav2_costmap_message_reads_as_costs(tmp_path, depot):
    ts = typestore()
    t = ts.types
    # nav2's own layers on the depot: lethal walls, an inscribed band and graded inflation.
    d = costs.obstacle_distance(depot.grid)
    values = np.where(d == 0, 254, np.where(d <= 2, 253, np.floor(252 * np.exp(-0.5 * (d - 2))))).astype(np.uint8)
    values[:5, :5] = 255
    stamp = t["builtin_interfaces/msg/Time"](sec=0, nanosec=0)
    width, height = values.shape
    msg = t["nav2_msgs/msg/Costmap"](
        header=t["std_msgs/msg/Header"](stamp=stamp, frame_id="map"),
        metadata=t["nav2_msgs/msg/CostmapMetaData"](map_load_time=stamp, update_time=stamp, layer="master",
                                                     resolution=0.05, size_x=width, size_y=height,
                                                     origin=origin_pose(ts, 0.0, 0.0, 0.0)),
        data=values.T.ravel(),
    )
    write(tmp_path / "costmap", [("/global_costmap/costmap_raw", msg)])
    m = maps.read_bag_map(tmp_path / "costmap", "/global_costmap/costmap_raw")
    assert np.array_equal(m.costs, costs.from_nav2(values))
    assert np.array_equal(m.grid, values >= 253) and m.frame == depot.frame
    assert (m.occupancy[values == 254] == 100).all() and (m.occupancy[values == 255] == -1).all()


def test_bag_errors_name_the_topic_and_the_bag(tmp_path, depot):
    with pytest.raises(FileNotFoundError, match="bag"):
        maps.read_bag_map(tmp_path / "nothing")
    export.write_bag_path(tmp_path / "plan", [[0, 0], [1, 1]], depot.frame)
    with pytest.raises(ValueError, match=r"no topic '/map' \(its topics: /plan\)"):
        maps.read_bag_map(tmp_path / "plan")
    with pytest.raises(ValueError, match="nav_msgs/msg/Path"):
        maps.read_bag_map(tmp_path / "plan", "/plan")
    with pytest.raises(TypeError, match="frame"):
        export.write_bag_path(tmp_path / "other", [[0, 0]], "map")
    with pytest.raises(TypeError, match="ros_map"):
        export.write_bag_map(tmp_path / "other", depot.grid)
