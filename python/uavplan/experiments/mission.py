"""Beyond the paper: from the map a robot produced to a mission a flight stack flies (notebook
04 and its tests).

:func:`ros_flight` plans method 1 (improved A*, Floyd pruning, B-spline) on a ROS ``map_server``
map, :func:`octomap_flight` method 3 (adaptive A* with Bezier smoothing) on an OctoMap; both
keep a UAV radius from the true obstacles, time-parametrise the smoothed path for a vehicle,
place the map on the Earth and write the mission as a MAVLink waypoint file, a QGroundControl
``.plan`` and a GeoJSON route. Start and goal are metres in the map's own frame.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np

from .. import export
from .._args import positive
from ..flight import Trajectory, Vehicle, time_parametrize
from ..geo import GeoFrame, MapFrame
from ..maps import load_octomap, load_ros_map
from ..methods import improved_2d, plan_3d
from .table import Table

__all__ = ["GEO_ORIGIN", "QUADROTOR", "Flight", "flight_table", "octomap_flight", "ros_flight"]

# A small indoor quadrotor (SI units).
#: A small indoor quadrotor's limits (SI units), the default of the flights.
QUADROTOR = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8, max_lateral_accel=1.5)
# Where the map's frame origin is placed on the Earth: PX4's default simulator home (Zurich).
#: Where the map frame's origin is placed on the Earth (degrees, degrees, metres): PX4's default simulator home (Zurich).
GEO_ORIGIN = (47.397742, 8.545594, 488.0)


@dataclass(frozen=True)
class Flight:
    """One mission, from a robot's map to the files a flight stack flies.

    Attributes
    ----------
    grid : numpy.ndarray of bool
        The planning grid.
    frame : uavplan.geo.MapFrame
        Its metric frame.
    geo : uavplan.geo.GeoFrame
        Where it is placed on the Earth.
    result : MethodResult or Plan3D
        The planner's result.
    waypoints : numpy.ndarray of float64
        The mission waypoints, in cells.
    trajectory : uavplan.flight.Trajectory
        The smoothed path flown within the vehicle's limits.
    files : dict of str to pathlib.Path
        The files written, by kind: "waypoints", "plan", "geojson".

    Examples
    --------
    >>> from uavplan import data
    >>> from uavplan.experiments import mission
    >>> depot = mission.ros_flight(data.path("depot.yaml"), (1.5, 1.5), (28.0, 13.5))
    >>> depot.result.status, depot.trajectory.feasible, depot.files
    ('found', True, {})
    """

    grid: np.ndarray = field(repr=False)
    frame: MapFrame
    geo: GeoFrame
    result: Any = field(repr=False)
    waypoints: np.ndarray = field(repr=False)
    trajectory: Trajectory = field(repr=False)
    files: dict

    @property
    def radius_cells(self) -> float:
        """The clearance the plan keeps (its exact ``min_clearance``), in cells of ``grid``."""
        return float(self.result.min_clearance)


def ros_flight(
    yaml_path: Union[str, Path],
    start: Sequence[float],
    goal: Sequence[float],
    *,
    vehicle: Vehicle = QUADROTOR,
    radius: float = 0.25,
    altitude: float = 1.5,
    origin: tuple[float, float, float] = GEO_ORIGIN,
    out: Optional[Union[str, Path]] = None,
) -> Flight:
    """Method 1 on a ROS map, flown and written as mission files.

    Plans method 1 (improved A*, Floyd pruning, B-spline) keeping ``radius`` from the true
    obstacles, time-parametrises the smoothed path for ``vehicle``, places the map on the Earth
    and writes the mission as a MAVLink waypoint file, a QGroundControl ``.plan`` and a GeoJSON
    route.

    Parameters
    ----------
    yaml_path : str or pathlib.Path
        The ROS ``map_server`` YAML.
    start, goal : sequence of float
        Metres in the map's frame.
    vehicle : uavplan.flight.Vehicle, default QUADROTOR
        The limits flown within.
    radius : float, default 0.25
        The UAV's radius, metres.
    altitude : float, default 1.5
        Metres above home the mission flies at (and takes off to).
    origin : tuple of float, default GEO_ORIGIN
        Latitude, longitude (degrees) and altitude (metres) of the map frame's origin.
    out : str or pathlib.Path, optional
        A folder (created) for ``mission.waypoints``, ``mission.plan`` and ``route.geojson``.

    Returns
    -------
    Flight
        The mission.

    Raises
    ------
    ValueError
        If no path keeps ``radius`` from ``start`` to ``goal``, or as for
        :func:`uavplan.maps.load_ros_map` and :func:`uavplan.methods.improved_2d`.

    Examples
    --------
    >>> from uavplan import data
    >>> import tempfile
    >>> from uavplan.experiments import mission
    >>> f = mission.ros_flight(data.path("depot.yaml"), (1.5, 1.5), (28.0, 13.5), out=tempfile.mkdtemp())
    >>> sorted(f.files), bool(f.radius_cells * f.frame.resolution >= 0.25 - 1e-9)
    (['geojson', 'plan', 'waypoints'], True)
    """
    m = load_ros_map(yaml_path)
    s, g = _cells(m.frame, start, goal)
    r = positive("radius", radius) / m.frame.resolution
    result = improved_2d(m.grid, s, g, radius=r)
    if not result.found:
        raise ValueError(f"goal: no path from {tuple(start)} to {tuple(goal)} m keeps radius {radius} m on {yaml_path}")
    trajectory = time_parametrize(result, vehicle, cell_size=m.frame.resolution)
    geo = GeoFrame.on_map(m.frame, *origin)
    return _flight(m.grid, m.frame, geo, result, result.pruned, trajectory, out, altitude=altitude, takeoff_altitude=altitude)


def octomap_flight(
    path: Union[str, Path],
    start: Sequence[float],
    goal: Sequence[float],
    *,
    resolution: Optional[float] = None,
    vehicle: Vehicle = QUADROTOR,
    radius: float = 0.2,
    origin: tuple[float, float, float] = GEO_ORIGIN,
    out: Optional[Union[str, Path]] = None,
) -> Flight:
    """Method 3 in an OctoMap, flown and written as mission files.

    Adaptive-weight A* and Bezier smoothing, unknown space blocked, keeping ``radius`` from the
    true obstacles; then as :func:`ros_flight`.

    Parameters
    ----------
    path : str or pathlib.Path
        The ``.bt`` or ``.ot`` file.
    start, goal : sequence of float
        Metres in the tree's frame, 3D.
    resolution : float, optional
        As in :func:`uavplan.maps.load_octomap`.
    vehicle : uavplan.flight.Vehicle, default QUADROTOR
        The limits flown within.
    radius : float, default 0.2
        The UAV's radius, metres.
    origin : tuple of float, default GEO_ORIGIN
        Latitude, longitude (degrees) and altitude (metres) of the map frame's origin.
    out : str or pathlib.Path, optional
        A folder (created) for the mission files.

    Returns
    -------
    Flight
        The mission.

    Raises
    ------
    ValueError
        If no path keeps ``radius`` from ``start`` to ``goal``, or as for
        :func:`uavplan.maps.load_octomap` and :func:`uavplan.methods.plan_3d`.

    Examples
    --------
    >>> from uavplan import data
    >>> from uavplan.experiments import mission
    >>> f = mission.octomap_flight(data.path("geb079.bt"), (-6.16, -0.72, 2.16), (30.48, -1.36, 1.2),
    ...                            radius=0.12)
    >>> f.result.status, f.grid.ndim
    ('found', 3)
    """
    m = load_octomap(path, resolution=resolution)
    s, g = _cells(m.frame, start, goal)
    result = plan_3d(m.grid, s, g, method="astar", radius=positive("radius", radius) / m.frame.resolution)
    if not result.found:
        raise ValueError(f"goal: no path from {tuple(start)} to {tuple(goal)} m keeps radius {radius} m in {path}")
    trajectory = time_parametrize(result.path, vehicle, cell_size=m.frame.resolution)
    geo = GeoFrame.on_map(m.frame, *origin)
    takeoff = float(geo.to_enu(result.waypoints[:1])[0, 2])
    return _flight(m.grid, m.frame, geo, result, result.waypoints, trajectory, out, takeoff_altitude=takeoff)


def _cells(frame: MapFrame, *points: Sequence[float]) -> list[tuple[int, ...]]:
    return [tuple(int(v) for v in c) for c in frame.to_cells(np.asarray(points, dtype=float)).round()]


def _flight(grid, frame, geo, result, waypoints, trajectory, out, **mission) -> Flight:
    files: dict[str, Path] = {}
    if out is not None:
        folder = Path(out)
        folder.mkdir(parents=True, exist_ok=True)
        files["waypoints"] = folder / "mission.waypoints"
        files["plan"] = folder / "mission.plan"
        files["geojson"] = folder / "route.geojson"
        export.write_waypoints(waypoints, geo, files["waypoints"], end="land", **mission)
        export.write_qgc_plan(waypoints, geo, files["plan"], cruise_speed=trajectory.vehicle.max_speed, end="land", **mission)
        export.write_geojson(trajectory, geo, files["geojson"], altitude=mission.get("altitude", 0.0))
    return Flight(
        grid=grid,
        frame=frame,
        geo=geo,
        result=result,
        waypoints=export.mission_waypoints(waypoints, geo),
        trajectory=trajectory,
        files=files,
    )


def flight_table(flights: dict[str, Flight]) -> Table:
    """A table of flights: one row per named flight.

    The clearance it keeps (metres, exact, to the true obstacles), the trajectory's length,
    duration and top speed, whether the vehicle can fly it, and the number of mission
    waypoints.

    Parameters
    ----------
    flights : dict of str to Flight
        Name -> flight.

    Returns
    -------
    Table
        One row per flight.

    Examples
    --------
    >>> from uavplan import data
    >>> from uavplan.experiments import mission
    >>> depot = mission.ros_flight(data.path("depot.yaml"), (1.5, 1.5), (28.0, 13.5))
    >>> mission.flight_table({"depot": depot}).column("Feasible")
    ('yes',)
    """
    rows = []
    for name, f in flights.items():
        tr = f.trajectory
        rows.append(
            (
                name,
                f"{f.grid.shape}",
                float(f.result.min_clearance * f.frame.resolution),
                tr.length,
                tr.duration,
                float(tr.speed.max()),
                "yes" if tr.feasible else f"no ({len(tr.violations)} violations)",
                len(f.waypoints),
            )
        )
    return Table(
        title="From a robot's map to a mission",
        columns=("Flight", "Grid", "Clearance (m)", "Length (m)", "Duration (s)", "Top speed (m/s)", "Feasible", "Waypoints"),
        rows=tuple(rows),
        notes=(
            "Clearance: uavplan.clearance of the planned path to the true obstacle squares (cubes) and the border, in metres.",
            "Length, duration and top speed: the fastest profile of the vehicle along the smoothed path.",
            "Waypoints: the mission's corners (collinear points dropped) written to the .waypoints and .plan files.",
        ),
    )
