"""Mission files out: a path in cell units, placed on the Earth by a :class:`uavplan.geo.GeoFrame`,
as the MAVLink waypoint text format (``QGC WPL 110``), a QGroundControl ``.plan`` file or a
GeoJSON LineString; a ``.plan`` file also carries GeoJSON zones as its geofence's exclusion
polygons, and a ROS 2 bag takes the path as a ``nav_msgs/Path``. A trajectory's sampled
setpoints (time, position, velocity, acceleration, yaw) go out as CSV or NumPy
(:func:`write_setpoints`) and into its GeoJSON; its mission waypoints are its samples thinned
to within a tolerance (:func:`mission_waypoints`).

The mission's waypoints are the path's corners (:func:`mission_waypoints` drops the points that
lie on the straight line between their neighbours, so a raw grid path gives its turns; pass the
pruned or smoothed path for a short mission), with points added along any leg longer than
``max_spacing`` metres; more than ``max_count`` waypoints is a ValueError (flight controllers
bound mission sizes). With an ``acceptance_radius`` (the distance at which the autopilot counts
a waypoint reached), legs shorter than it are merged: a corner closer than the radius to the
last waypoint kept is dropped (the end is always kept, and a corner too close to the end is
dropped instead of it where that keeps the bound), so the straight legs flown stay within
``acceptance_radius`` of the planned path (docs/interpretation.md, "Mission files"). Altitudes are relative to home (``MAV_FRAME_GLOBAL_RELATIVE_ALT``): home
is below the path's first point at the frame origin's altitude (the map's ground, the altitude
of its ``origin_cell``); a 2D path flies at ``altitude`` metres above it, a 3D path at each
point's height above it.
"""
from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np

from ._args import finite, floats, integer, positive, real
from .geo import GeoFrame, MapFrame

__all__ = [
    "MAV_CMD_NAV_LAND",
    "MAV_CMD_NAV_RETURN_TO_LAUNCH",
    "MAV_CMD_NAV_TAKEOFF",
    "MAV_CMD_NAV_WAYPOINT",
    "MAV_FRAME_GLOBAL",
    "MAV_FRAME_GLOBAL_RELATIVE_ALT",
    "FencePolygon",
    "MissionItem",
    "QgcPlan",
    "SETPOINT_COLUMNS",
    "load_qgc_plan",
    "mission_items",
    "mission_waypoints",
    "setpoints",
    "write_bag_map",
    "write_bag_path",
    "write_geojson",
    "write_qgc_plan",
    "write_setpoints",
    "write_waypoints",
]

# MAVLink common.xml: MAV_CMD and MAV_FRAME values.
#: MAVLink's MAV_CMD_NAV_WAYPOINT (common.xml): fly to a waypoint.
MAV_CMD_NAV_WAYPOINT = 16
#: MAVLink's MAV_CMD_NAV_RETURN_TO_LAUNCH (common.xml): fly home.
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
#: MAVLink's MAV_CMD_NAV_LAND (common.xml): land at a point.
MAV_CMD_NAV_LAND = 21
#: MAVLink's MAV_CMD_NAV_TAKEOFF (common.xml): take off to an altitude.
MAV_CMD_NAV_TAKEOFF = 22
#: MAVLink's MAV_FRAME_GLOBAL: altitude above mean sea level (WGS84 here).
MAV_FRAME_GLOBAL = 0
#: MAVLink's MAV_FRAME_GLOBAL_RELATIVE_ALT: altitude relative to home.
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
#: The most items a MAVLink mission holds (MISSION_COUNT's count is a uint16): the bound on the
#: waypoints ``max_spacing`` may add when no ``max_count`` is given.
MAX_MISSION_ITEMS = 65535
# MAV_AUTOPILOT_PX4 and MAV_TYPE_QUADROTOR: the .plan file's defaults.
MAV_AUTOPILOT_PX4 = 12
MAV_TYPE_QUADROTOR = 2

PathLike = Union[str, os.PathLike[str]]


@dataclass(frozen=True)
class MissionItem:
    """One MAVLink mission item.

    Attributes
    ----------
    command : int
        MAV_CMD (e.g. :data:`MAV_CMD_NAV_WAYPOINT`).
    frame : int
        MAV_FRAME (e.g. :data:`MAV_FRAME_GLOBAL_RELATIVE_ALT`).
    lat, lon : float
        Degrees.
    alt : float
        Metres; relative to home in MAV_FRAME_GLOBAL_RELATIVE_ALT.
    params : tuple of float
        Params 1-4 (param 2 of a waypoint: its acceptance radius in metres).

    Examples
    --------
    >>> from uavplan.export import MAV_CMD_NAV_LAND, MAV_FRAME_GLOBAL_RELATIVE_ALT, MissionItem
    >>> MissionItem(MAV_CMD_NAV_LAND, MAV_FRAME_GLOBAL_RELATIVE_ALT, 47.4, 8.5, 0.0).params
    (0.0, 0.0, 0.0, 0.0)
    """

    command: int
    frame: int
    lat: float
    lon: float
    alt: float
    params: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)


def mission_waypoints(
    path: Any,
    frame: GeoFrame,
    *,
    max_spacing: Optional[float] = None,
    max_count: Optional[int] = None,
    acceptance_radius: float = 0.0,
    grid: Any = None,
    radius: float = 0.0,
    tolerance: float = 0.5,
) -> np.ndarray:
    """The waypoints a mission flies for ``path``: its first and last points and every corner.

    Collinear interior points are dropped, legs shorter than ``acceptance_radius`` metres are
    merged, and extra points are added evenly along any leg longer than ``max_spacing`` metres.
    A trajectory's samples are first thinned (Douglas-Peucker in East-North-Up metres) so that
    the waypoints' polyline passes within ``tolerance`` metres of every sample.

    Parameters
    ----------
    path : array_like or result or uavplan.flight.Trajectory
        The path in cell coordinates, (N, 2) or (N, 3), a result with a ``path``, or a
        trajectory.
    frame : uavplan.geo.GeoFrame
        Where the cells are on the Earth.
    max_spacing : float, optional
        The longest leg in metres.
    max_count : int, optional
        The most waypoints allowed (flight controllers bound mission sizes).
    acceptance_radius : float, default 0.0
        Metres. Walking the corners from the start, a corner closer (in metres, 3D) than this
        to the last waypoint kept is dropped; the last point is always kept, and when it is
        closer than this to the last corner kept, that corner is dropped too unless a corner
        of the path the new last leg replaces lies ``acceptance_radius`` or more from that
        leg's line (then the short last leg stays). So every leg but the last is at least
        ``acceptance_radius`` long, and every point of the legs flown is closer than
        ``acceptance_radius`` to the path (the deviation an autopilot that turns at that
        radius makes anyway). Two points closer than the radius stay a mission of two.
    grid : OccupancyGrid or array_like, optional
        The grid the path was planned on: a corner is then dropped only where the leg that
        replaces it keeps ``radius`` from the blocked squares (:func:`uavplan.clearance`; at
        radius 0 it must pass :func:`uavplan.line_of_sight` without corner cutting), so merging
        never flies into an obstacle or a no-fly zone the path went around.
    radius : float, default 0.0
        With ``grid``: the clearance (cells) every merged leg keeps, the radius planned with.
    tolerance : float, default 0.5
        For a trajectory: metres its waypoints' polyline may stray from its samples.

    Returns
    -------
    numpy.ndarray of float64, shape (M, d)
        Cell coordinates.

    Raises
    ------
    ValueError
        If the mission needs more than ``max_count`` waypoints (the message says how many),
        ``acceptance_radius`` is negative or not finite, ``max_spacing`` is below
        ``acceptance_radius`` (its added points would be merged again), or the path is not
        (N, 2) / (N, 3).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from uavplan import export
    >>> from uavplan.geo import GeoFrame
    >>> earth = GeoFrame(47.397742, 8.545594, 488.0, cell_size=2.0)
    >>> path = [[0, 0], [5, 0], [10, 0], [10, 8]]          # cells; (5, 0) is on a straight leg
    >>> export.mission_waypoints(path, earth).tolist()
    [[0.0, 0.0], [10.0, 0.0], [10.0, 8.0]]
    >>> len(export.mission_waypoints(path, earth, max_spacing=5.0))    # legs of 20 m and 16 m
    9
    >>> export.mission_waypoints([[0, 0], [1, 0], [1, 1], [9, 1]], earth, acceptance_radius=3.0).tolist()
    [[0.0, 0.0], [9.0, 1.0]]
    """
    pts, frame = _path(path), _frame(frame)
    if _is_trajectory(path):
        pts = pts[_thinned(_placed(frame.to_enu, pts), positive("tolerance", tolerance))]
    keep = [0]
    for i in range(1, len(pts) - 1):
        a, b, c = pts[keep[-1]], pts[i], pts[i + 1]
        if not _collinear(a, b, c):
            keep.append(i)
    if len(pts) > 1:
        keep.append(len(pts) - 1)
    corners = _merged(pts[keep], frame, acceptance_radius, _leg_test(grid, radius))
    most = None if max_count is None else integer("max_count", max_count, 1)
    pieces = [1] * (len(corners) - 1)
    count = len(corners)
    if max_spacing is not None:
        spacing = positive("max_spacing", max_spacing)
        if spacing < acceptance_radius:
            raise ValueError(
                f"max_spacing: {max_spacing!r} m is below acceptance_radius={acceptance_radius!r} m, so the points it adds "
                "would be reached before they are flown to; accepted: max_spacing >= acceptance_radius"
            )
        enu = _placed(frame.to_enu, corners)
        # Counted before any waypoint is made: a tiny spacing must not loop for ever.
        exact = [max(1, math.ceil(float(m) / spacing - 1e-9)) for m in np.linalg.norm(np.diff(enu, axis=0), axis=1)]
        count = 1 + sum(exact)
        if most is None and count > MAX_MISSION_ITEMS:
            raise ValueError(
                f"max_spacing: {max_spacing!r} m gives {_many(count)} waypoints, more than a MAVLink mission holds "
                f"({MAX_MISSION_ITEMS}); accepted: a larger max_spacing"
            )
        pieces = exact
    if most is not None and count > most:
        raise ValueError(
            f"max_count: the path needs {_many(count)} waypoints, more than max_count={max_count}; "
            "prune or smooth it first, or raise max_spacing"
        )
    out = [corners[:1]]
    for a, b, n in zip(corners[:-1], corners[1:], pieces):
        out.append(a + (b - a) * (np.arange(1, n + 1)[:, None] / n))
    return np.concatenate(out)


def mission_items(
    path: Any,
    frame: GeoFrame,
    *,
    altitude: Optional[float] = None,
    takeoff_altitude: Optional[float] = None,
    end: Optional[str] = None,
    acceptance_radius: float = 0.0,
    max_spacing: Optional[float] = None,
    max_count: Optional[int] = None,
    grid: Any = None,
    radius: float = 0.0,
    tolerance: float = 0.5,
) -> tuple[MissionItem, list[MissionItem]]:
    """The home position and the MAVLink mission items for ``path``.

    An optional ``NAV_TAKEOFF``, one ``NAV_WAYPOINT`` per waypoint of :func:`mission_waypoints`
    after the first (home), and an optional end. Altitudes are relative to home
    (MAV_FRAME_GLOBAL_RELATIVE_ALT): home is below the path's first point at the frame
    origin's altitude.

    Parameters
    ----------
    path : array_like or result
        The path in cell coordinates, (N, 2) or (N, 3), or a result with a ``path``.
    frame : uavplan.geo.GeoFrame
        Where the cells are on the Earth.
    altitude : float, optional
        Metres above home a 2D path flies at (required for one; a 3D path takes each point's
        height above home, and giving it is an error).
    takeoff_altitude : float, optional
        Metres above home of a ``NAV_TAKEOFF`` first.
    end : {None, "land", "rtl"}
        ``NAV_LAND`` at the last waypoint, or ``NAV_RETURN_TO_LAUNCH``.
    acceptance_radius : float, default 0.0
        Each waypoint's param 2, metres (0: the autopilot's own); legs shorter than it are
        merged (:func:`mission_waypoints`).
    max_spacing : float, optional
        As for :func:`mission_waypoints`.
    max_count, grid, radius : optional
        As for :func:`mission_waypoints` (``grid`` and ``radius``: merged legs stay clear).
    tolerance : float, default 0.5
        As for :func:`mission_waypoints` (a trajectory's samples thinned).

    Returns
    -------
    home : MissionItem
        MAV_FRAME_GLOBAL, its altitude absolute.
    items : list of MissionItem
        The mission.

    Raises
    ------
    ValueError
        If the path has fewer than two distinct points, ``altitude`` is missing for a 2D path
        or given for a 3D one, ``end`` is not accepted, a number is out of range, or as for
        :func:`mission_waypoints`.
    ImportError
        If pymap3d (the ``geo`` extra) is not installed.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from uavplan import export
    >>> from uavplan.geo import GeoFrame
    >>> earth = GeoFrame(47.397742, 8.545594, 488.0, cell_size=2.0)
    >>> path = [[0, 0], [5, 0], [10, 0], [10, 8]]          # cells; (5, 0) is on a straight leg
    >>> home, items = export.mission_items(path, earth, altitude=10.0, takeoff_altitude=5.0, end="land")
    >>> [i.command for i in items], home.alt, items[1].alt
    ([22, 16, 16, 21], 488.0, 10.0)
    """
    accept = _acceptance(acceptance_radius)
    waypoints = mission_waypoints(
        path, frame, max_spacing=max_spacing, max_count=max_count, acceptance_radius=accept, grid=grid, radius=radius,
        tolerance=tolerance,
    )
    if len(waypoints) < 2:
        raise ValueError("path: a mission needs at least two distinct points")
    geo = _placed(frame.to_geodetic, waypoints)
    if waypoints.shape[1] == 2:
        if altitude is None:
            raise ValueError("altitude: a 2D path needs the altitude (metres above home) to fly at")
        relative = np.full(len(geo), finite("altitude", altitude))
    else:
        if altitude is not None:
            raise ValueError("altitude: a 3D path flies at its own heights; leave altitude unset")
        relative = geo[:, 2] - frame.origin_alt
    home = MissionItem(MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, float(geo[0, 0]), float(geo[0, 1]), frame.origin_alt)
    items = []
    if takeoff_altitude is not None:
        items.append(
            MissionItem(MAV_CMD_NAV_TAKEOFF, MAV_FRAME_GLOBAL_RELATIVE_ALT, home.lat, home.lon, positive("takeoff_altitude", takeoff_altitude))
        )
    for (lat, lon, _), alt in zip(geo[1:], relative[1:]):
        items.append(
            MissionItem(MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL_RELATIVE_ALT, float(lat), float(lon), float(alt), (0.0, accept, 0.0, 0.0))
        )
    if end == "land":
        last = items[-1]
        items.append(MissionItem(MAV_CMD_NAV_LAND, MAV_FRAME_GLOBAL_RELATIVE_ALT, last.lat, last.lon, 0.0))
    elif end == "rtl":
        items.append(MissionItem(MAV_CMD_NAV_RETURN_TO_LAUNCH, MAV_FRAME_GLOBAL_RELATIVE_ALT, 0.0, 0.0, 0.0))
    elif end is not None:
        raise ValueError(f"end: expected None, 'land' or 'rtl', got {end!r}")
    for item in (home, *items):
        _finite_output("path", [item.lat, item.lon, item.alt, *item.params])
    return home, items


def write_waypoints(path: Any, frame: GeoFrame, file: PathLike, **options: Any) -> list[MissionItem]:
    """Write the MAVLink plain-text mission (``QGC WPL 110``) for ``path``.

    Tab separated: index, current, frame, command, params 1-4, latitude, longitude, altitude,
    autocontinue. Item 0 is home (MAV_FRAME_GLOBAL, its altitude absolute), then
    :func:`mission_items`.

    Parameters
    ----------
    path : array_like or result
        The path in cell coordinates, (N, 2) or (N, 3), or a result with a ``path``.
    frame : uavplan.geo.GeoFrame
        Where the cells are on the Earth.
    file : str or os.PathLike
        Where to write.
    **options
        As for :func:`mission_items`: ``altitude``, ``takeoff_altitude``, ``end``,
        ``acceptance_radius``, ``max_spacing``, ``max_count``, ``grid``, ``radius``.

    Returns
    -------
    list of MissionItem
        The items written after home.

    Raises
    ------
    ValueError, ImportError
        As for :func:`mission_items`.
    OSError
        If the file cannot be written.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from uavplan import export
    >>> from uavplan.geo import GeoFrame
    >>> earth = GeoFrame(47.397742, 8.545594, 488.0, cell_size=2.0)
    >>> path = [[0, 0], [5, 0], [10, 0], [10, 8]]          # cells; (5, 0) is on a straight leg
    >>> out = Path(tempfile.mkdtemp()) / "mission.waypoints"
    >>> items = export.write_waypoints(path, earth, out, altitude=10.0)
    >>> lines = out.read_text().splitlines()
    >>> lines[0], len(lines) == 2 + len(items)
    ('QGC WPL 110', True)
    """
    home, items = mission_items(path, frame, **options)
    lines = ["QGC WPL 110"]
    for seq, item in enumerate([home, *items]):
        fields = [seq, 1 if seq == 0 else 0, item.frame, item.command, *item.params, item.lat, item.lon, item.alt, 1]
        lines.append("\t".join(repr(float(v)) if isinstance(v, float) else str(v) for v in fields))
    Path(file).write_text("\n".join(lines) + "\n")
    return items


def write_qgc_plan(
    path: Any,
    frame: GeoFrame,
    file: PathLike,
    *,
    cruise_speed: Optional[float] = None,
    hover_speed: Optional[float] = None,
    vehicle: Any = None,
    firmware_type: int = MAV_AUTOPILOT_PX4,
    vehicle_type: int = MAV_TYPE_QUADROTOR,
    geofence: Any = None,
    **options: Any,
) -> dict:
    """Write a QGroundControl ``.plan`` file for ``path``.

    JSON in QGroundControl's published "Plan File Format": ``fileType`` "Plan", ``version`` 1,
    ``groundStation``, ``mission`` version 2 with ``firmwareType``, ``vehicleType``,
    ``cruiseSpeed``, ``hoverSpeed``, ``plannedHomePosition`` [lat, lon, alt] and ``items`` of
    ``SimpleItem`` s, a ``geoFence`` (version 2: ``polygons`` and no ``circles``) and empty
    ``rallyPoints``; the items are :func:`mission_items`. Each zone of ``geofence`` becomes an
    exclusion polygon ``{"polygon": [[lat, lon], ...], "inclusion": false, "version": 1}``
    (its exterior ring without the closing repeat, as QGroundControl keeps them), so the
    autopilot enforces what the planner avoided (plan on
    ``uavplan.costs.geofence(shape, frame, zones)``).

    Parameters
    ----------
    path : array_like or result
        The path in cell coordinates, (N, 2) or (N, 3), or a result with a ``path``.
    frame : uavplan.geo.GeoFrame
        Where the cells are on the Earth.
    file : str or os.PathLike
        Where to write.
    cruise_speed, hover_speed : float, optional
        m/s; default the ``vehicle``'s ``max_speed`` (both), else 15 and 5 (QGroundControl's).
    vehicle : uavplan.flight.Vehicle, optional
        The vehicle that flies it: its ``max_speed`` is the default of both speeds and bounds
        them (a quadrotor limited to 3 m/s never gets QGroundControl's 5 m/s hover speed).
    firmware_type : int, default 12
        MAV_AUTOPILOT (default PX4).
    vehicle_type : int, default 2
        MAV_TYPE (default quadrotor).
    geofence : dict or str or os.PathLike, optional
        GeoJSON zones (as :func:`uavplan.costs.geofence` takes them) written as exclusion
        polygons; needs shapely (the ``geofence`` extra).
    **options
        As for :func:`mission_items`: ``altitude``, ``takeoff_altitude``, ``end``,
        ``acceptance_radius``, ``max_spacing``, ``max_count``, ``grid``, ``radius``.

    Returns
    -------
    dict
        The document written.

    Raises
    ------
    ValueError, ImportError
        As for :func:`mission_items`; also a ValueError for a speed that is not > 0 or above
        the ``vehicle``'s ``max_speed``, for zones
        that are not GeoJSON polygons, and for a zone with a hole (an exclusion polygon has
        none: the hole would be fenced off although the planner may fly through it).
    OSError
        If the file cannot be written.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from uavplan import export
    >>> from uavplan.geo import GeoFrame
    >>> earth = GeoFrame(47.397742, 8.545594, 488.0, cell_size=2.0)
    >>> path = [[0, 0], [5, 0], [10, 0], [10, 8]]          # cells; (5, 0) is on a straight leg
    >>> out = Path(tempfile.mkdtemp()) / "mission.plan"
    >>> doc = export.write_qgc_plan(path, earth, out, altitude=10.0, end="rtl")
    >>> doc["fileType"], len(doc["mission"]["items"]), doc["mission"]["items"][-1]["command"]
    ('Plan', 3, 20)
    >>> zone = {"type": "Polygon", "coordinates": [[[8.5457, 47.3979], [8.5458, 47.3979], [8.5458, 47.398], [8.5457, 47.3979]]]}
    >>> fenced = export.write_qgc_plan(path, earth, out, altitude=10.0, geofence=zone)
    >>> fenced["geoFence"]["polygons"]
    [{'inclusion': False, 'polygon': [[47.3979, 8.5457], [47.3979, 8.5458], [47.398, 8.5458]], 'version': 1}]
    """
    cruise, hover = _speeds(cruise_speed, hover_speed, vehicle)
    fence = [] if geofence is None else _fence_polygons(geofence)
    home, items = mission_items(path, frame, **options)
    simple = []
    for jump, item in enumerate(items, 1):
        simple.append(
            {
                "AMSLAltAboveTerrain": None,
                "Altitude": item.alt,
                "AltitudeMode": 1,
                "autoContinue": True,
                "command": item.command,
                "doJumpId": jump,
                "frame": item.frame,
                "params": [*item.params, item.lat, item.lon, item.alt],
                "type": "SimpleItem",
            }
        )
    doc = {
        "fileType": "Plan",
        "version": 1,
        "groundStation": "uavplan",
        "mission": {
            "version": 2,
            "firmwareType": integer("firmware_type", firmware_type, 0),
            "vehicleType": integer("vehicle_type", vehicle_type, 0),
            "cruiseSpeed": cruise,
            "hoverSpeed": hover,
            "globalPlanAltitudeMode": 1,
            "plannedHomePosition": [home.lat, home.lon, home.alt],
            "items": simple,
        },
        "geoFence": {"circles": [], "polygons": fence, "version": 2},
        "rallyPoints": {"points": [], "version": 2},
    }
    _finite_output("geofence", [v for polygon in fence for vertex in polygon["polygon"] for v in vertex])
    Path(file).write_text(json.dumps(doc, indent=2, allow_nan=False))
    return doc


def _speeds(cruise_speed: Any, hover_speed: Any, vehicle: Any) -> tuple[float, float]:
    """The plan's (cruiseSpeed, hoverSpeed): as given, else the vehicle's ``max_speed``, else
    QGroundControl's 15 and 5 m/s; none above the vehicle's ``max_speed``."""
    from .flight import Vehicle

    if vehicle is not None and not isinstance(vehicle, Vehicle):
        raise TypeError(f"vehicle: expected a uavplan.flight.Vehicle or None, got {type(vehicle).__name__}")
    fastest = None if vehicle is None else vehicle.max_speed
    out = []
    for name, given, default in (("cruise_speed", cruise_speed, 15.0), ("hover_speed", hover_speed, 5.0)):
        speed = (default if fastest is None else fastest) if given is None else positive(name, given)
        if fastest is not None and speed > fastest:
            raise ValueError(f"{name}: {speed!r} m/s is above the vehicle's max_speed {fastest!r} m/s; accepted: 0 < {name} <= max_speed")
        out.append(speed)
    return out[0], out[1]


def _fence_polygons(zones: Any) -> list[dict]:
    """GeoJSON zones as the plan's exclusion polygons ([lat, lon] vertices, no closing repeat)."""
    from .costs import zone_polygons

    fence = []
    for i, polygon in enumerate(zone_polygons(zones)):
        if len(polygon.interiors):
            raise ValueError(
                f"geofence: zone {i} has a hole; a QGroundControl exclusion polygon has none (split the zone around it)"
            )
        ring = list(polygon.exterior.coords)[:-1]
        fence.append({"inclusion": False, "polygon": [[float(lat), float(lon)] for lon, lat, *_ in ring], "version": 1})
    return fence


@dataclass(frozen=True)
class FencePolygon:
    """A geofence polygon of a ``.plan`` file.

    Attributes
    ----------
    polygon : tuple of (float, float)
        Its vertices, latitude and longitude in degrees, the ring not closed.
    inclusion : bool
        True: the vehicle must stay inside; False: it must stay out.

    Examples
    --------
    >>> from uavplan.export import FencePolygon
    >>> FencePolygon(((47.0, 8.0), (47.0, 8.1), (47.1, 8.1)), inclusion=False).inclusion
    False
    """

    polygon: tuple[tuple[float, float], ...]
    inclusion: bool


@dataclass(frozen=True)
class QgcPlan:
    """A QGroundControl ``.plan`` file read back by :func:`load_qgc_plan`.

    Attributes
    ----------
    home : tuple of float
        ``plannedHomePosition``: latitude, longitude (degrees), altitude (metres).
    items : tuple of MissionItem
        The mission.
    cruise_speed, hover_speed : float
        m/s.
    firmware_type : int
        MAV_AUTOPILOT.
    vehicle_type : int
        MAV_TYPE.
    geofence : tuple of FencePolygon
        The ``geoFence`` polygons (empty when the file has none).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from uavplan import export
    >>> from uavplan.geo import GeoFrame
    >>> earth = GeoFrame(47.397742, 8.545594, 488.0, cell_size=2.0)
    >>> path = [[0, 0], [5, 0], [10, 0], [10, 8]]          # cells; (5, 0) is on a straight leg
    >>> out = Path(tempfile.mkdtemp()) / "mission.plan"
    >>> _ = export.write_qgc_plan(path, earth, out, altitude=10.0, cruise_speed=3.0)
    >>> plan = export.load_qgc_plan(out)
    >>> plan.cruise_speed, plan.home[2], [i.alt for i in plan.items]
    (3.0, 488.0, [10.0, 10.0])
    """

    home: tuple[float, float, float]
    items: tuple[MissionItem, ...]
    cruise_speed: float
    hover_speed: float
    firmware_type: int
    vehicle_type: int
    geofence: tuple[FencePolygon, ...] = ()


_PLAN_KEYS = ("fileType", "version", "groundStation", "mission")
_MISSION_KEYS = ("version", "firmwareType", "vehicleType", "cruiseSpeed", "hoverSpeed", "items", "plannedHomePosition")
_ITEM_KEYS = ("autoContinue", "command", "doJumpId", "frame", "params", "type")


def load_qgc_plan(file: PathLike) -> QgcPlan:
    """Read a QGroundControl ``.plan`` file of ``SimpleItem`` s, checking every required key.

    Parameters
    ----------
    file : str or os.PathLike
        The ``.plan`` file.

    Returns
    -------
    QgcPlan
        Home, the items and the mission's settings.

    Raises
    ------
    ValueError
        If a key the format requires is missing, ``fileType`` is not "Plan", an item is not a
        ``SimpleItem`` or has other than 7 params, or a ``geoFence`` polygon is not
        ``{"polygon": [[lat, lon], ...], "inclusion": bool}`` with 3 or more vertices (the
        message names it).
    json.JSONDecodeError
        If the file is not JSON (a ValueError too).
    OSError
        If the file cannot be read.

    Examples
    --------
    >>> import json, tempfile
    >>> from pathlib import Path
    >>> from uavplan.export import load_qgc_plan
    >>> bad = Path(tempfile.mkdtemp()) / "bad.plan"
    >>> _ = bad.write_text(json.dumps({"fileType": "Plan", "version": 1}))
    >>> load_qgc_plan(bad)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
        ...
    ValueError: ...bad.plan: missing required key(s) groundStation, mission
    """
    doc = json.loads(Path(file).read_text())
    _require(doc, _PLAN_KEYS, str(file))
    if doc["fileType"] != "Plan":
        raise ValueError(f"{file}: fileType must be 'Plan', got {doc['fileType']!r}")
    mission = doc["mission"]
    _require(mission, _MISSION_KEYS, f"{file}: mission")
    items = []
    for i, item in enumerate(mission["items"]):
        _require(item, _ITEM_KEYS, f"{file}: mission.items[{i}]")
        if item["type"] != "SimpleItem":
            raise ValueError(f"{file}: mission.items[{i}] is a {item['type']!r}; only SimpleItem is read")
        p = item["params"]
        if len(p) != 7:
            raise ValueError(f"{file}: mission.items[{i}].params must have 7 values, got {len(p)}")
        items.append(MissionItem(item["command"], item["frame"], p[4], p[5], p[6], tuple(p[:4])))
    home = tuple(float(v) for v in mission["plannedHomePosition"])
    fence = []
    for i, entry in enumerate(doc.get("geoFence", {}).get("polygons", [])):
        where = f"{file}: geoFence.polygons[{i}]"
        _require(entry, ("polygon", "inclusion"), where)
        vertices = entry["polygon"]
        if not isinstance(vertices, list) or len(vertices) < 3 or any(len(v) != 2 for v in vertices):
            raise ValueError(f"{where}: polygon must be 3 or more [lat, lon] vertices")
        if not isinstance(entry["inclusion"], bool):
            raise ValueError(f"{where}: inclusion must be true or false, got {entry['inclusion']!r}")
        fence.append(FencePolygon(tuple((float(a), float(b)) for a, b in vertices), entry["inclusion"]))
    return QgcPlan(
        home,
        tuple(items),
        mission["cruiseSpeed"],
        mission["hoverSpeed"],
        mission["firmwareType"],
        mission["vehicleType"],
        tuple(fence),
    )


def write_geojson(path: Any, frame: GeoFrame, file: PathLike, *, times: Any = None, altitude: float = 0.0) -> dict:
    """Write a path as a GeoJSON Feature (RFC 7946) whose geometry is a LineString.

    Positions are [longitude, latitude, altitude]; ``times``, the altitudes and the length in
    metres go into the properties, and for a trajectory placed by a frame with its own cell
    sizes its setpoints' East-North-Up velocities and accelerations and their yaw (as
    :func:`setpoints`; another frame's metres are not the trajectory's, so they are left out).

    Parameters
    ----------
    path : array_like or result or uavplan.flight.Trajectory
        Cell coordinates (N, 2) or (N, 3), a result with a ``path``, or a trajectory.
    frame : uavplan.geo.GeoFrame
        Where the cells are on the Earth.
    file : str or os.PathLike
        Where to write.
    times : array_like, optional
        Seconds, one per point; a trajectory's own by default.
    altitude : float, default 0.0
        Metres above the frame's origin a 2D path lies at.

    Returns
    -------
    dict
        The document written.

    Raises
    ------
    ValueError
        If the path is not (N, 2) / (N, 3) or ``times`` does not match it.
    ImportError
        If pymap3d (the ``geo`` extra) is not installed.
    OSError
        If the file cannot be written.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from uavplan import export
    >>> from uavplan.geo import GeoFrame
    >>> earth = GeoFrame(47.397742, 8.545594, 488.0, cell_size=2.0)
    >>> path = [[0, 0], [5, 0], [10, 0], [10, 8]]          # cells; (5, 0) is on a straight leg
    >>> out = Path(tempfile.mkdtemp()) / "route.geojson"
    >>> doc = export.write_geojson(path, earth, out, altitude=10.0)
    >>> doc["type"], doc["geometry"]["type"], len(doc["geometry"]["coordinates"])
    ('Feature', 'LineString', 4)
    """
    pts, frame = _path(path), _frame(frame)
    if times is None and getattr(path, "cells", None) is not None:
        times = getattr(path, "t", None)
    geo = _placed(frame.to_geodetic, pts)
    if pts.shape[1] == 2:
        geo[:, 2] += finite("altitude", altitude)
    enu = frame.to_enu(pts)
    properties: dict[str, Any] = {
        "altitudes_m": [float(a) for a in geo[:, 2]],
        "length_m": float(np.linalg.norm(np.diff(enu, axis=0), axis=1).sum()),
    }
    if times is not None:
        t = np.asarray(times, dtype=np.float64)
        if t.shape != (len(pts),) or not np.isfinite(t).all() or (np.diff(t) < 0).any():
            raise ValueError(f"times: expected {len(pts)} finite non-decreasing seconds, one per point, got shape {t.shape}")
        properties["times_s"] = [float(v) for v in t]
    if _is_trajectory(path) and _placed_trajectory(path, frame) is not None:
        rows = setpoints(path, frame)
        for key, columns in (("velocities_m_s", slice(4, 7)), ("accelerations_m_s2", slice(7, 10))):
            properties[key] = rows[:, columns].tolist()
        properties["yaw_rad"] = rows[:, 10].tolist()
    _finite_output("path", [*geo.ravel().tolist(), properties["length_m"]])
    doc = {
        "type": "Feature",
        "geometry": {"type": "LineString", "coordinates": [[float(lon), float(lat), float(alt)] for lat, lon, alt in geo]},
        "properties": properties,
    }
    Path(file).write_text(json.dumps(doc, allow_nan=False))
    return doc



# --- Setpoints ---------------------------------------------------------------------------------

#: The columns of :func:`setpoints` and :func:`write_setpoints`, units in the names: seconds,
#: East-North-Up metres from the frame's origin (the trajectory's own metres without a frame),
#: m/s, m/s^2, and the yaw in radians counter-clockwise from East (+x without a frame).
SETPOINT_COLUMNS = ("t_s", "x_m", "y_m", "z_m", "vx_m_s", "vy_m_s", "vz_m_s", "ax_m_s2", "ay_m_s2", "az_m_s2", "yaw_rad")


def setpoints(trajectory: Any, frame: Optional[GeoFrame] = None) -> np.ndarray:
    """A trajectory's samples as setpoints: time, position, velocity, acceleration and yaw.

    Parameters
    ----------
    trajectory : uavplan.flight.Trajectory
        The trajectory (:func:`uavplan.flight.time_parametrize`).
    frame : uavplan.geo.GeoFrame, optional
        Where its cells are on the Earth: positions become East-North-Up metres from the
        frame's origin, velocities and accelerations are turned by its ``yaw_deg``. It must
        have the trajectory's own cell sizes. Without it, the trajectory's own metres.

    Returns
    -------
    numpy.ndarray of float64, shape (N, 11)
        One row per sample, the columns :data:`SETPOINT_COLUMNS`. The yaw is the heading of
        the velocity; at rest it keeps the last heading in motion (before the vehicle first
        moves, the first; 0 for a trajectory that never moves horizontally).

    Raises
    ------
    TypeError
        If ``trajectory`` is not a Trajectory or ``frame`` not a GeoFrame.
    ValueError
        If the frame's cell sizes are not the trajectory's.

    Examples
    --------
    >>> from uavplan import export
    >>> from uavplan.flight import Vehicle, time_parametrize
    >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
    >>> rows = export.setpoints(time_parametrize([[0, 0], [0, 10]], quad))
    >>> rows.shape[1], float(rows[-1, 2]), float(rows[:, 5].max()), round(float(rows[0, 10]), 6)
    (11, 10.0, 3.0, 1.570796)
    """
    if not _is_trajectory(trajectory):
        raise TypeError(f"trajectory: expected a uavplan.flight.Trajectory, got {type(trajectory).__name__}")
    position, velocity, acceleration = trajectory.position, trajectory.velocity, trajectory.acceleration
    if frame is not None:
        placed = _placed_trajectory(trajectory, _frame(frame))
        if placed is None:
            raise ValueError(
                "frame: its cell sizes (cell_size, vertical_cell) are not the trajectory's; accepted: the frame "
                "with the cell_size and vertical_cell passed to time_parametrize"
            )
        position, turn = placed
        velocity, acceleration = velocity @ turn.T, acceleration @ turn.T
    return np.column_stack([trajectory.t, position, velocity, acceleration, _yaw(velocity)])


def write_setpoints(trajectory: Any, file: PathLike, frame: Optional[GeoFrame] = None) -> np.ndarray:
    """Write a trajectory's :func:`setpoints` as CSV (``.csv``) or NumPy (``.npy``).

    The CSV has a header row naming the columns with their units (:data:`SETPOINT_COLUMNS`)
    and one row per sample at full precision; the ``.npy`` file holds a structured array whose
    fields are those columns.

    Parameters
    ----------
    trajectory : uavplan.flight.Trajectory
        The trajectory.
    file : str or os.PathLike
        Where to write, ending in ``.csv`` or ``.npy``.
    frame : uavplan.geo.GeoFrame, optional
        As in :func:`setpoints`.

    Returns
    -------
    numpy.ndarray of float64, shape (N, 11)
        The setpoints written.

    Raises
    ------
    ValueError
        If ``file`` ends otherwise, or as :func:`setpoints`.
    OSError
        If the file cannot be written.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> import numpy as np
    >>> from uavplan import export
    >>> from uavplan.flight import Vehicle, time_parametrize
    >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
    >>> out = Path(tempfile.mkdtemp()) / "setpoints.csv"
    >>> rows = export.write_setpoints(time_parametrize([[0, 0], [10, 0]], quad), out)
    >>> out.read_text().splitlines()[0]
    't_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,ax_m_s2,ay_m_s2,az_m_s2,yaw_rad'
    >>> bool(np.array_equal(np.loadtxt(out, delimiter=",", skiprows=1), rows))
    True
    """
    rows = setpoints(trajectory, frame)
    target = Path(file)
    if target.suffix == ".csv":
        np.savetxt(target, rows, delimiter=",", header=",".join(SETPOINT_COLUMNS), comments="", fmt="%.17g")
    elif target.suffix == ".npy":
        table = np.zeros(len(rows), dtype=[(name, np.float64) for name in SETPOINT_COLUMNS])
        for i, name in enumerate(SETPOINT_COLUMNS):
            table[name] = rows[:, i]
        np.save(target, table)
    else:
        raise ValueError(f"file: expected a name ending in .csv or .npy, got {target.name!r}")
    return rows


def _placed_trajectory(trajectory: Any, frame: GeoFrame) -> Optional[tuple[np.ndarray, np.ndarray]]:
    """(ENU positions, the frame's rotation) of a trajectory's samples, or None when the frame's
    cell sizes are not the trajectory's (its metres would not be the frame's)."""
    cells, position = trajectory.cells, trajectory.position
    enu = _placed(frame.to_enu, cells)
    turn = np.eye(3)
    c, s = math.cos(math.radians(frame.yaw_deg)), math.sin(math.radians(frame.yaw_deg))
    turn[:2, :2] = [[c, -s], [s, c]]
    moved = (position - position[0]) @ turn.T
    if cells.shape[1] == 2:
        moved[:, 2] = enu[:, 2] - enu[0, 2]
    if not np.allclose(enu - enu[0], moved, rtol=1e-9, atol=1e-9 * (1.0 + np.abs(moved).max())):
        return None
    return enu, turn


def _is_trajectory(obj: Any) -> bool:
    from .flight import Trajectory

    return isinstance(obj, Trajectory)


def _yaw(velocity: np.ndarray) -> np.ndarray:
    """The heading of each velocity (radians from +x); at rest the last one in motion (before
    the vehicle first moves, the first)."""
    moving = np.hypot(velocity[:, 0], velocity[:, 1]) > 0
    if not moving.any():
        return np.zeros(len(velocity))
    last = np.maximum.accumulate(np.where(moving, np.arange(len(velocity)), -1))
    last[last < 0] = np.flatnonzero(moving)[0]
    return np.arctan2(velocity[last, 1], velocity[last, 0])


def _thinned(points: np.ndarray, tolerance: float) -> np.ndarray:
    """Indices of the points Douglas-Peucker keeps: every point within ``tolerance`` of the
    polyline through the kept ones (metres)."""
    keep = np.zeros(len(points), dtype=bool)
    keep[[0, -1]] = True
    spans = [(0, len(points) - 1)]
    while spans:
        a, b = spans.pop()
        if b - a < 2:
            continue
        chord = points[b] - points[a]
        inner = points[a + 1 : b] - points[a]
        size = float(np.linalg.norm(chord))
        if size > 0:
            along = np.clip(inner @ chord / size**2, 0.0, 1.0)
            gap = np.linalg.norm(inner - along[:, None] * chord, axis=1)
        else:
            gap = np.linalg.norm(inner, axis=1)
        worst = int(np.argmax(gap))
        if gap[worst] > tolerance:
            keep[a + 1 + worst] = True
            spans += [(a, a + 1 + worst), (a + 1 + worst, b)]
    return np.flatnonzero(keep)


def _path(path: Any) -> np.ndarray:
    """Cell coordinates of a path, a result (its ``path``) or a trajectory (its ``cells``)."""
    cells = getattr(path, "cells", None)
    arr = floats("path", getattr(path, "path", path) if cells is None else cells, "an (N, 2) or (N, 3) array")
    if arr.ndim != 2 or arr.shape[1] not in (2, 3) or len(arr) < 1:
        raise ValueError(f"path: expected an (N, 2) or (N, 3) array of cell coordinates, got shape {arr.shape}")
    if not np.isfinite(arr).all():
        raise ValueError("path: every coordinate must be finite")
    return arr


def _frame(frame: Any) -> GeoFrame:
    if not isinstance(frame, GeoFrame):
        raise TypeError(f"frame: expected a uavplan.geo.GeoFrame, got {type(frame).__name__}")
    return frame


def _many(count: int) -> str:
    """A waypoint count for a message: exact, or to three digits when astronomically large."""
    return str(count) if count < 10**15 else f"{count:.3g}"


def _placed(convert: Any, pts: np.ndarray) -> np.ndarray:
    """``convert(pts)`` (the frame's ``to_enu`` or ``to_geodetic``); a point the frame cannot
    place is a ValueError naming ``path``."""
    try:
        return convert(pts)
    except ValueError as e:
        raise ValueError(f"path: {e}") from None


def _finite_output(what: str, values: list[float]) -> None:
    """Every number a writer is about to write is finite; else a ValueError naming ``what``."""
    bad = [v for v in values if not math.isfinite(v)]
    if bad:
        raise ValueError(f"{what}: gives the non-finite value {bad[0]!r} to write; every number a file gets must be finite")


def _acceptance(radius: Any) -> float:
    """``acceptance_radius`` coerced: a finite number >= 0, metres."""
    r = real("acceptance_radius", radius)
    if not (math.isfinite(r) and r >= 0):
        raise ValueError(f"acceptance_radius: expected a finite number >= 0 (metres), got {radius!r}")
    return r


def _merged(corners: np.ndarray, frame: GeoFrame, acceptance_radius: Any, free: Any) -> np.ndarray:
    """``corners`` without those closer than ``acceptance_radius`` metres to the last one kept
    where the leg replacing them is ``free`` (:func:`mission_waypoints`' rule; the last corner
    always stays)."""
    radius = _acceptance(acceptance_radius)
    if radius == 0.0 or len(corners) < 3:
        return corners
    enu = _placed(frame.to_enu, corners)
    last = len(corners) - 1
    keep = [0]
    for i in range(1, last):
        a = keep[-1]
        # Dropping i joins a to i + 1 (or to a later corner, checked when i + 1 is dropped too).
        if np.linalg.norm(enu[i] - enu[a]) >= radius or not free(corners[a], corners[i + 1]):
            keep.append(i)
    if len(keep) > 1 and np.linalg.norm(enu[last] - enu[keep[-1]]) < radius:
        a = keep[-2]
        if _line_distance(enu[a + 1 : last], enu[a], enu[last]) < radius and free(corners[a], corners[last]):
            keep.pop()
    return corners[[*keep, last]]


def _leg_test(grid: Any, radius: Any) -> Any:
    """``free(a, b)``: whether the leg from cell point ``a`` to ``b`` keeps ``radius`` on
    ``grid`` (always true without a grid)."""
    r = real("radius", radius)
    if not (math.isfinite(r) and r >= 0):
        raise ValueError(f"radius: expected a finite number >= 0 (cells), got {radius!r}")
    if grid is None:
        return lambda a, b: True
    from ._args import occupancy
    from ._core import CostGrid
    from .search import clearance, line_of_sight

    walls = occupancy(grid.occupancy if isinstance(grid, CostGrid) else grid, None, "mission_waypoints")
    if r == 0.0:
        return lambda a, b: line_of_sight(walls, a, b)
    return lambda a, b: clearance(walls, [a, b]) >= r


def _line_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """The largest distance of ``points`` from the line through ``a`` and ``b`` (a != b). A
    leg from ``a`` to ``b`` that replaces a path through ``points`` stays that close to it:
    the path crosses the plane normal to the leg at any point of the leg."""
    u = (b - a) / np.linalg.norm(b - a)
    d = points - a
    return float(np.linalg.norm(d - np.outer(d @ u, u), axis=1).max())


def _collinear(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> bool:
    """Whether ``b`` lies on the segment from ``a`` to ``c`` (within 1e-9 cells)."""
    ab, ac = b - a, c - a
    length = float(np.linalg.norm(ac))
    if length == 0.0:
        return bool(np.linalg.norm(ab) <= 1e-9)
    t = float(ab @ ac) / length**2
    return 0.0 <= t <= 1.0 and float(np.linalg.norm(ab - t * ac)) <= 1e-9


def _require(doc: Any, keys: tuple[str, ...], where: str) -> None:
    if not isinstance(doc, dict):
        raise ValueError(f"{where}: expected a JSON object")
    missing = [k for k in keys if k not in doc]
    if missing:
        raise ValueError(f"{where}: missing required key(s) {', '.join(missing)}")


def write_bag_path(
    bag: PathLike,
    path: Any,
    frame: MapFrame,
    *,
    topic: str = "/plan",
    frame_id: str = "map",
    stamp_ns: int = 0,
) -> None:
    """Write a path as a ``nav_msgs/msg/Path`` into a new ROS 2 bag (rosbags, the ``ros2`` extra).

    Each point becomes a ``geometry_msgs/msg/PoseStamped`` at ``frame.to_metres`` of it (z 0 for
    a 2D path) facing the next point in the xy-plane (a vertical leg, and the last point, keep
    the heading before them; a single point faces +x), all stamped ``stamp_ns`` in
    ``frame_id``, the map's frame.

    Parameters
    ----------
    bag : str or os.PathLike
        The new bag's directory; it must not exist (rosbag2 bags are written whole).
    path : array_like or result
        Cell coordinates (N, 2) or (N, 3), or a result with a ``path``.
    frame : uavplan.geo.MapFrame
        The map's metric frame (``RosMap.frame``); 3D for a 3D path.
    topic : str, default "/plan"
        Where nav2 publishes its global plan.
    frame_id : str, default "map"
        The header's frame.
    stamp_ns : int, default 0
        The messages' time (header stamp and bag timestamp), nanoseconds.

    Raises
    ------
    ValueError
        If the path is not (N, 2) / (N, 3) or its dimension is not the frame's.
    TypeError
        If ``frame`` is not a MapFrame.
    FileExistsError
        If ``bag`` exists.
    ImportError
        If rosbags (the ``ros2`` extra) is not installed.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from uavplan import export
    >>> from uavplan.geo import MapFrame
    >>> bag = Path(tempfile.mkdtemp()) / "plan_bag"
    >>> export.write_bag_path(bag, [[0, 0], [10, 0], [10, 5]], MapFrame(0.05, origin=(-10.0, -10.0)))
    >>> sorted(p.name for p in bag.iterdir())
    ['metadata.yaml', 'plan_bag.db3']
    """
    if not isinstance(frame, MapFrame):
        raise TypeError(f"frame: expected a uavplan.geo.MapFrame, got {type(frame).__name__}")
    pts = _path(path)
    if pts.shape[1] != frame.ndim and not (pts.shape[1] == 2 and frame.ndim == 3):
        raise ValueError(f"path: a {pts.shape[1]}D path in a {frame.ndim}D frame; pass a frame of the path's dimension")
    metres = frame.to_metres(pts) if pts.shape[1] == frame.ndim else MapFrame(frame.resolution, frame.origin[:2], frame.yaw_deg).to_metres(pts)
    _finite_output("path", metres.ravel().tolist())
    ts, types = _typestore()
    stamp = _stamp(types, stamp_ns)
    header = types["std_msgs/msg/Header"](stamp=stamp, frame_id=str(frame_id))
    poses = []
    yaw = 0.0
    for i, p in enumerate(metres):
        if i + 1 < len(metres):
            d = metres[i + 1, :2] - p[:2]
            if d.any():
                yaw = math.atan2(d[1], d[0])
        poses.append(types["geometry_msgs/msg/PoseStamped"](header=header, pose=_pose(types, p, yaw)))
    msg = types["nav_msgs/msg/Path"](header=header, poses=poses)
    _write_bag(ts, bag, topic, msg, stamp_ns)


def write_bag_map(bag: PathLike, ros_map: Any, *, topic: str = "/map", frame_id: str = "map", stamp_ns: int = 0) -> None:
    """Write a map as a ``nav_msgs/msg/OccupancyGrid`` into a new ROS 2 bag (the ``ros2`` extra).

    The message holds ``ros_map.occupancy`` row by row from the origin (``data[y * width + x]``)
    and its frame (``resolution``, the origin pose with the frame's yaw), so
    :func:`uavplan.maps.read_bag_map` gives the same map back.

    Parameters
    ----------
    bag : str or os.PathLike
        The new bag's directory; it must not exist.
    ros_map : uavplan.maps.RosMap
        The map (from :func:`uavplan.maps.load_ros_map` or :func:`uavplan.maps.read_bag_map`).
    topic : str, default "/map"
        The topic.
    frame_id : str, default "map"
        The header's frame.
    stamp_ns : int, default 0
        The message's time, nanoseconds.

    Raises
    ------
    TypeError
        If ``ros_map`` has no ``occupancy`` and ``frame``.
    FileExistsError
        If ``bag`` exists.
    ImportError
        If rosbags (the ``ros2`` extra) is not installed.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from uavplan import data, export, maps
    >>> bag = Path(tempfile.mkdtemp()) / "map_bag"
    >>> export.write_bag_map(bag, maps.load_ros_map(data.path("tb3_sandbox.yaml")))
    >>> maps.read_bag_map(bag).frame.origin
    (-10.0, -10.0)
    """
    occupancy, frame = getattr(ros_map, "occupancy", None), getattr(ros_map, "frame", None)
    if occupancy is None or not isinstance(frame, MapFrame) or np.ndim(occupancy) != 2:
        raise TypeError(f"ros_map: expected a uavplan.maps.RosMap (2D occupancy and its MapFrame), got {type(ros_map).__name__}")
    ts, types = _typestore()
    stamp = _stamp(types, stamp_ns)
    width, height = occupancy.shape
    corner = np.array([*frame.origin[:2], 0.0])
    info = types["nav_msgs/msg/MapMetaData"](
        map_load_time=stamp,
        resolution=float(frame.resolution),
        width=int(width),
        height=int(height),
        origin=_pose(types, corner, math.radians(frame.yaw_deg)),
    )
    msg = types["nav_msgs/msg/OccupancyGrid"](
        header=types["std_msgs/msg/Header"](stamp=stamp, frame_id=str(frame_id)),
        info=info,
        data=np.ascontiguousarray(np.asarray(occupancy, dtype=np.int8).T).ravel(),
    )
    _write_bag(ts, bag, topic, msg, stamp_ns)


def _typestore() -> tuple[Any, Any]:
    from rosbags.typesys import Stores, get_typestore  # the ros2 extra

    ts = get_typestore(Stores.ROS2_HUMBLE)
    return ts, ts.types


def _stamp(types: Any, stamp_ns: Any) -> Any:
    ns = integer("stamp_ns", stamp_ns, 0)
    return types["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def _pose(types: Any, position: np.ndarray, yaw: float) -> Any:
    """A geometry_msgs/Pose at ``position`` (x, y[, z]) turned ``yaw`` radians about +z."""
    z = float(position[2]) if len(position) > 2 else 0.0
    return types["geometry_msgs/msg/Pose"](
        position=types["geometry_msgs/msg/Point"](x=float(position[0]), y=float(position[1]), z=z),
        orientation=types["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2.0), w=math.cos(yaw / 2.0)),
    )


def _write_bag(ts: Any, bag: PathLike, topic: str, msg: Any, stamp_ns: int) -> None:
    from rosbags.rosbag2 import Writer

    target = Path(bag)
    if target.exists():
        raise FileExistsError(f"bag: {str(target)!r} exists; rosbag2 bags are written whole, into a new directory")
    with Writer(target, version=9) as writer:
        connection = writer.add_connection(str(topic), msg.__msgtype__, typestore=ts)
        writer.write(connection, stamp_ns, ts.serialize_cdr(msg, msg.__msgtype__))
