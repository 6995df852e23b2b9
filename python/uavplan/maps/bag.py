"""Maps recorded in ROS 2 bags, read with rosbags (pure Python, no ROS install: the ``ros2`` extra).

A ``nav_msgs/msg/OccupancyGrid`` holds ``info.width * info.height`` values row by row from the
map's origin (``data[y * width + x]``, -1 unknown, 0..100), the metric frame in ``info``:
``resolution`` (a float32, read as its shortest decimal: a YAML's 0.05 comes back as 0.05) and
the ``origin`` pose of cell (0, 0)'s corner (its yaw from the quaternion).
A nav2 costmap comes either as that message (its publisher's 0..100 translation, read back as
:func:`uavplan.maps.ros.occupancy_costs` does) or as ``nav2_msgs/msg/Costmap`` (the 0..255
values themselves, ``metadata.size_x`` by ``size_y``, read by :func:`uavplan.costs.from_nav2`),
whose definition the bag must carry (rosbag2 stores the definitions of what it records).
"""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any, Union

import numpy as np

from ..geo import MapFrame
from .ros import RosMap, _frozen, occupancy_costs

__all__ = ["read_bag_map"]

OCCUPANCY_GRID = "nav_msgs/msg/OccupancyGrid"
NAV2_COSTMAP = "nav2_msgs/msg/Costmap"


def read_bag_map(
    bag: Union[str, os.PathLike[str]],
    topic: str = "/map",
    *,
    unknown_as_free: bool = False,
    as_costs: bool = False,
) -> RosMap:
    """The last map recorded on ``topic`` in a ROS 2 bag, as :func:`uavplan.maps.load_ros_map`
    gives a ``map_server`` map.

    The last message is the map as it stood when the recording stopped (a map topic is
    latched; a costmap is republished as it changes).

    Parameters
    ----------
    bag : str or os.PathLike
        The bag's directory (rosbag2: ``metadata.yaml`` and its storage files).
    topic : str, default "/map"
        A ``nav_msgs/msg/OccupancyGrid`` or ``nav2_msgs/msg/Costmap`` topic.
    unknown_as_free : bool, default False
        Plan through unknown cells instead of blocking them (in the costs too: they cost 0).
    as_costs : bool, default False
        Also read the values as a nav2 costmap into ``costs``; always done for a
        ``nav2_msgs/msg/Costmap``.

    Returns
    -------
    RosMap
        ``grid``, ``occupancy``, ``frame``, ``mode`` "raw" and ``image`` the bag's path. For a
        ``Costmap``, ``grid`` blocks what the costs block (253, 254, and 255 unless
        ``unknown_as_free``) and ``occupancy`` is what nav2's publisher would send (99
        inscribed, 100 lethal, -1 unknown, the graded costs scaled to 1..98).

    Raises
    ------
    FileNotFoundError
        If ``bag`` does not exist.
    ValueError
        If the bag has no such topic or no message on it, the topic is of another type (the
        message names the types read), or the map's size does not match its data.
    ImportError
        If rosbags (the ``ros2`` extra) is not installed.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from uavplan import data, export, maps
    >>> depot = maps.load_ros_map(data.path("depot.yaml"))
    >>> bag = Path(tempfile.mkdtemp()) / "depot_bag"
    >>> export.write_bag_map(bag, depot)
    >>> m = maps.read_bag_map(bag)
    >>> m.grid.shape, m.frame == depot.frame, bool((m.occupancy == depot.occupancy).all())
    ((604, 307), True, True)
    """
    from rosbags.highlevel import AnyReader  # the ros2 extra
    from rosbags.typesys import Stores, get_typestore

    path = Path(bag)
    if not path.exists():
        raise FileNotFoundError(f"bag: no such bag {str(path)!r}")
    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
        connections = [c for c in reader.connections if c.topic == topic]
        if not connections:
            topics = ", ".join(sorted(reader.topics)) or "none"
            raise ValueError(f"topic: {path} has no topic {topic!r} (its topics: {topics})")
        types = {c.msgtype for c in connections}
        if not types <= {OCCUPANCY_GRID, NAV2_COSTMAP}:
            raise ValueError(f"topic: {topic!r} carries {', '.join(sorted(types))}; a map is {OCCUPANCY_GRID} or {NAV2_COSTMAP}")
        last = None
        for connection, _, raw in reader.messages(connections=connections):
            last = (connection.msgtype, reader.deserialize(raw, connection.msgtype))
    if last is None:
        raise ValueError(f"topic: {topic!r} in {path} has no message")
    msgtype, msg = last
    if msgtype == OCCUPANCY_GRID:
        info = msg.info
        width, height, values = info.width, info.height, np.asarray(msg.data, dtype=np.int8)
        costs = None
    else:
        info = msg.metadata
        width, height, values = info.size_x, info.size_y, np.asarray(msg.data, dtype=np.uint8)
    if values.size != width * height:
        raise ValueError(f"{topic}: {values.size} values for a {width} x {height} map")
    values = np.ascontiguousarray(values.reshape(height, width).T)
    if msgtype == OCCUPANCY_GRID:
        occupancy = values
        if as_costs:
            costs = occupancy_costs(occupancy, unknown_as_free=unknown_as_free)
    else:
        from ..costs import from_nav2

        costs = from_nav2(values, unknown=0.0 if unknown_as_free else math.inf)
        occupancy = _published(values)
    q = info.origin.orientation
    frame = MapFrame(
        # The message's resolution is a float32: its shortest decimal (0.05, not 0.0500000007).
        float(str(np.float32(info.resolution))),
        origin=(float(info.origin.position.x), float(info.origin.position.y)),
        yaw_deg=math.degrees(math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))),
    )
    if msgtype == NAV2_COSTMAP:
        grid = np.isinf(costs)
    else:
        grid = occupancy == 100
        if not unknown_as_free:
            grid |= occupancy < 0
    return RosMap(
        grid=_frozen(grid),
        occupancy=_frozen(occupancy),
        frame=frame,
        mode="raw",
        image=path,
        costs=None if costs is None else _frozen(costs),
    )


def _published(values: Any) -> np.ndarray:
    """nav2's Costmap2DPublisher table: 0..255 costs to ROS occupancy values (int8)."""
    v = np.asarray(values, dtype=np.int64)
    out = np.where(v > 0, 1 + (97 * (v - 1)) // 251, 0)
    out[v == 253] = 99
    out[v == 254] = 100
    out[v == 255] = -1
    return out.astype(np.int8)
