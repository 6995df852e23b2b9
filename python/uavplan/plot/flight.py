"""Figures of a flight: the trajectory's speed and acceleration profiles against the vehicle's
limits, and the mission drawn on its map (metres, map frame; a 3D map seen from above).

matplotlib is imported inside the functions only, so ``import uavplan`` never needs it.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ..experiments.mission import Flight
    from ..flight import Trajectory

__all__ = ["flight_figure", "plot_acceleration_profile", "plot_mission", "plot_speed_profile", "profile_figure"]


def plot_speed_profile(trajectory: Trajectory, *, ax: Any = None, title: str | None = None) -> Any:
    """Draw a trajectory's speed over time against its vehicle's limits.

    The speed (m/s) with the vehicle's ``max_speed`` (and ``min_speed`` when set), and the
    vertical speed with the climb and descent rates where the path climbs or descends.

    Parameters
    ----------
    trajectory : uavplan.flight.Trajectory
        The trajectory.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.
    title : str, optional
        Default: the duration and length.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> from uavplan.flight import Vehicle, time_parametrize
    >>> from uavplan.plot import flight
    >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
    >>> ax = flight.plot_speed_profile(time_parametrize([[0, 0], [10, 0]], quad))
    >>> ax.get_ylabel()
    'm/s'
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3))
    v = trajectory.vehicle
    ax.plot(trajectory.t, trajectory.speed, color="tab:blue", lw=1.5, label="speed")
    ax.axhline(v.max_speed, color="tab:red", ls="--", lw=1, label="max_speed")
    if v.min_speed > 0:
        ax.axhline(v.min_speed, color="tab:orange", ls="--", lw=1, label="min_speed")
    climb = trajectory.velocity[:, 2]
    if np.abs(climb).max() > 0:
        ax.plot(trajectory.t, climb, color="tab:green", lw=1, label="vertical speed")
        ax.axhline(v.max_climb_rate, color="tab:green", ls=":", lw=1, label="max_climb_rate")
        ax.axhline(-v.max_descent_rate, color="tab:olive", ls=":", lw=1, label="-max_descent_rate")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("m/s")
    ax.set_title(title or f"{trajectory.duration:.1f} s over {trajectory.length:.1f} m")
    ax.legend(loc="lower right", fontsize=7)
    return ax

def plot_acceleration_profile(trajectory: Trajectory, *, ax: Any = None, title: str | None = None) -> Any:
    """Draw a trajectory's accelerations over time against its vehicle's limits.

    The reported acceleration split along the velocity (tangential, signed) and across it
    (lateral), with ``max_accel`` and ``max_lateral_accel``, and the magnitude against their
    vector sum.

    Parameters
    ----------
    trajectory : uavplan.flight.Trajectory
        The trajectory.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> from uavplan.flight import Vehicle, time_parametrize
    >>> from uavplan.plot import flight
    >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
    >>> ax = flight.plot_acceleration_profile(time_parametrize([[0, 0], [10, 0], [10, 5]], quad))
    >>> ax.get_ylabel()
    'm/s$^2$'
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3))
    v = trajectory.vehicle
    a = trajectory.acceleration
    speed = np.linalg.norm(trajectory.velocity, axis=1)
    unit = trajectory.velocity / np.where(speed > 0, speed, 1.0)[:, None]
    along = np.einsum("ij,ij->i", a, unit)
    across = np.linalg.norm(a - along[:, None] * unit, axis=1)
    lateral = v.max_lateral_accel or v.max_accel
    ax.plot(trajectory.t, along, color="tab:blue", lw=1.2, label="tangential")
    ax.plot(trajectory.t, across, color="tab:purple", lw=1.2, label="lateral")
    ax.plot(trajectory.t, np.linalg.norm(a, axis=1), color="0.4", lw=0.8, label="magnitude")
    ax.axhline(v.max_accel, color="tab:red", ls="--", lw=1, label="max_accel")
    ax.axhline(-v.max_accel, color="tab:red", ls="--", lw=1)
    ax.axhline(lateral, color="tab:orange", ls="--", lw=1, label="max_lateral_accel")
    ax.axhline(float(np.hypot(v.max_accel, lateral)), color="0.4", ls=":", lw=1, label="vector sum of the limits")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("m/s$^2$")
    if title:
        ax.set_title(title)
    ax.legend(loc="lower right", fontsize=7)
    return ax


def profile_figure(trajectory: Trajectory, *, title: str | None = None) -> Any:
    """The speed profile above the acceleration profile, each against the vehicle's limits.

    Parameters
    ----------
    trajectory : uavplan.flight.Trajectory
        The trajectory.
    title : str, optional
        The top panel's title (default: the duration and length).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels, :func:`plot_speed_profile` and :func:`plot_acceleration_profile`.

    Examples
    --------
    >>> from uavplan.flight import Vehicle, time_parametrize
    >>> from uavplan.plot import flight
    >>> quad = Vehicle(max_speed=3.0, max_accel=1.5, max_climb_rate=1.0, max_descent_rate=0.8)
    >>> len(flight.profile_figure(time_parametrize([[0, 0], [10, 0]], quad)).axes)
    2
    """
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    plot_speed_profile(trajectory, ax=top, title=title)
    plot_acceleration_profile(trajectory, ax=bottom)
    fig.tight_layout()
    return fig



def plot_mission(flight: Flight, *, ax: Any = None, title: str | None = None) -> Any:
    """Draw a mission on its map, in metres of the map frame.

    The map (blocked dark; a 3D map as the share of blocked voxels per column, seen from
    above), the trajectory and the mission's waypoints.

    Parameters
    ----------
    flight : uavplan.experiments.mission.Flight
        The mission.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> from uavplan import data
    >>> from uavplan.experiments import mission
    >>> depot = mission.ros_flight(data.path("depot.yaml"), (1.5, 1.5), (28.0, 13.5))
    >>> from uavplan.plot import flight
    >>> flight.plot_mission(depot).get_xlabel()
    'x (m)'
    """
    import matplotlib.pyplot as plt

    grid = np.asarray(flight.grid)
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 7 * grid.shape[1] / grid.shape[0] + 0.5))
    frame = flight.frame
    lo = np.asarray(frame.origin[:2])
    extent = (lo[0], lo[0] + grid.shape[0] * frame.resolution, lo[1], lo[1] + grid.shape[1] * frame.resolution)
    shade = grid.mean(axis=2) if grid.ndim == 3 else grid.astype(float)
    ax.imshow(shade.T, origin="lower", extent=extent, cmap="Greys", vmin=0, vmax=1.3, interpolation="nearest")
    track = frame.to_metres(flight.trajectory.cells)
    ax.plot(track[:, 0], track[:, 1], color="tab:red", lw=1.5, label="trajectory")
    marks = frame.to_metres(flight.waypoints)
    ax.plot(marks[:, 0], marks[:, 1], "o", color="tab:blue", ms=4, label="mission waypoints")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=7)
    if title:
        ax.set_title(title)
    return ax


def flight_figure(flight: Flight, *, title: str | None = None) -> Any:
    """The mission on its map above its speed profile.

    Parameters
    ----------
    flight : uavplan.experiments.mission.Flight
        The mission.
    title : str, optional
        The map panel's title.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels, :func:`plot_mission` and :func:`plot_speed_profile`.

    Examples
    --------
    >>> from uavplan import data
    >>> from uavplan.experiments import mission
    >>> depot = mission.ros_flight(data.path("depot.yaml"), (1.5, 1.5), (28.0, 13.5))
    >>> from uavplan.plot import flight
    >>> len(flight.flight_figure(depot, title="depot").axes)
    2
    """
    import matplotlib.pyplot as plt

    grid = np.asarray(flight.grid)
    ratio = grid.shape[1] / grid.shape[0]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 8 * ratio + 3), gridspec_kw={"height_ratios": [8 * ratio, 3]})
    plot_mission(flight, ax=top, title=title)
    plot_speed_profile(flight.trajectory, ax=bottom)
    fig.tight_layout()
    return fig
