"""Figures of the ``unknown`` report: the flown path over the map as the UAV revealed it.

matplotlib is imported inside the functions, never when uavplan is imported.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["flight_figure", "plot_flight"]


def plot_flight(ax: Any, truth: np.ndarray, flight: Mapping[str, Any], *, title: str = "") -> Any:
    """Draw one flight of :func:`uavplan.experiments.unknown.fly`: the true obstacles the UAV
    never saw (light), those it revealed (dark), the flown track, start and goal. A 3D flight is
    drawn from above (obstacles: any blocked voxel in the column).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    truth : numpy.ndarray of bool
        The true map the flight flew in.
    flight : dict
        :func:`~uavplan.experiments.unknown.fly`'s result (its ``known`` and ``track``).
    title : str, default ""
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> import numpy as np
    >>> from uavplan.experiments.unknown import fly
    >>> from uavplan.plot.unknown import plot_flight
    >>> truth = np.zeros((20, 20), dtype=bool); truth[10, :15] = True
    >>> f = fly(truth, (2, 2), (17, 2), sensor_range=4)
    >>> ax = plot_flight(plt.figure().gca(), truth, f, title="demo")
    >>> ax.get_title()
    'demo'
    """
    truth = np.asarray(truth, dtype=bool)
    known = np.asarray(flight["known"], dtype=bool)
    track = np.asarray(flight["track"])
    if truth.ndim == 3:
        truth, known = truth.any(axis=2), known.any(axis=2)
    unseen = truth & ~known
    image = np.zeros(truth.shape, dtype=float)
    image[unseen] = 0.35
    image[known] = 1.0
    ax.imshow(image.T, origin="lower", cmap="Greys", vmin=0, vmax=1, interpolation="nearest")
    ax.plot(track[:, 0], track[:, 1], "-", color="tab:red", lw=1.2, label=f"flown ({flight['steps']} steps)")
    ax.plot(*track[0, :2], "o", color="tab:green", label="start")
    ax.plot(*track[-1, :2], "*", color="tab:blue", ms=10, label="end")
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize="small")
    ax.set_xlabel("x (cells)")
    ax.set_ylabel("y (cells)")
    return ax


def flight_figure(truth: np.ndarray, flight: Mapping[str, Any], *, title: str = "") -> Any:
    """A figure with one flight (:func:`plot_flight`).

    Parameters
    ----------
    truth : numpy.ndarray of bool
        The true map the flight flew in.
    flight : dict
        :func:`~uavplan.experiments.unknown.fly`'s result.
    title : str, default ""
        The axes' title.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np
    >>> from uavplan.experiments.unknown import fly
    >>> from uavplan.plot.unknown import flight_figure
    >>> truth = np.zeros((20, 20), dtype=bool); truth[10, :15] = True
    >>> len(flight_figure(truth, fly(truth, (2, 2), (17, 2), sensor_range=4)).axes)
    1
    """
    import matplotlib.pyplot as plt

    figure, ax = plt.subplots(figsize=(6, 6))
    plot_flight(ax, truth, flight, title=title)
    figure.tight_layout()
    return figure
