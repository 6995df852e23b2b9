"""A path on its grid, for any planner's result."""
from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["plot_path"]


def plot_path(
    grid: Any,
    result_or_path: Any,
    *,
    ax: Any = None,
    title: str | None = None,
    label: str | None = None,
    y_axis: str = "up",
) -> Any:
    """Draw a 2D grid and a path on it, with its start and goal.

    Blocked cells are dark, x to the right; nothing is drawn for an empty path. The start and
    goal markers are drawn whole on the map's edge, and a new figure keeps its axis labels
    however wide the map.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        A 2D grid indexed ``[x, y]``.
    result_or_path : result or array_like
        Any planner's result (its ``path``) or an (N, 2) array in cells.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.
    title : str, optional
        The axes' title.
    label : str, optional
        The path's legend label (default "path").
    y_axis : {"up", "down"}, default "up"
        "up": +y is north; "down": y = 0 at the top, as a MovingAI ``.map`` file or an image
        shows its first row.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ValueError
        If ``y_axis`` is neither, the grid is not 2D, or the path is not (N, 2).

    Examples
    --------
    >>> import numpy as np
    >>> import uavplan
    >>> from uavplan.plot import plot_path
    >>> grid = np.zeros((10, 8), dtype=bool)
    >>> grid[5, :6] = True
    >>> ax = plot_path(grid, uavplan.astar(grid, (1, 1), (8, 1)), title="around the wall")
    >>> ax.get_title(), ax.get_xlabel()
    ('around the wall', 'x (cells)')
    """
    import matplotlib.pyplot as plt

    if y_axis not in ("up", "down"):
        raise ValueError(f"y_axis: expected 'up' or 'down', got {y_axis!r}")
    cells = _blocked(grid)
    if cells.ndim != 2:
        raise ValueError(f"grid: plot_path draws 2D grids [x, y], got shape {cells.shape}")
    path = _points(result_or_path)
    if ax is None:
        # Constrained layout and room below the map keep the axis labels in the figure on a wide map.
        _, ax = plt.subplots(figsize=(5, 5 * cells.shape[1] / max(cells.shape[0], 1) + 0.8), layout="constrained")
    _draw_cells(ax, cells, origin="lower" if y_axis == "up" else "upper")
    if len(path):
        ax.plot(*path.T, "-", color="tab:orange", lw=1.4, label=label or "path")
        # Not clipped by the axes: a start or goal in a corner cell is drawn whole.
        ax.plot(*path[0], "o", color="tab:green", ms=6, clip_on=False, zorder=5, label="start")
        ax.plot(*path[-1], "*", color="tab:red", ms=9, clip_on=False, zorder=5, label="goal")
        ax.legend(loc="best", fontsize=7)
    ax.set_xlabel("x (cells)")
    ax.set_ylabel("y (cells)")
    if title:
        ax.set_title(title)
    return ax


def _blocked(grid: Any) -> np.ndarray:
    """The blocked cells of an :class:`uavplan.OccupancyGrid` or an array, as bool ``[x, y]``."""
    return np.asarray(grid.to_numpy() if hasattr(grid, "to_numpy") else grid) != 0


def _draw_cells(ax: Any, grid: Any, *, origin: str = "lower") -> np.ndarray:
    """Draws a 2D grid's blocked cells dark on ``ax`` (x right; ``origin="lower"``: y up) and
    returns them as bool ``[x, y]``: the map under every 2D path figure."""
    cells = _blocked(grid)
    ax.imshow(cells.T, origin=origin, cmap="Greys", vmin=0, vmax=1.4, interpolation="nearest")
    return cells


def _points(value: Any) -> np.ndarray:
    points = np.asarray(getattr(value, "path", value), dtype=float)
    if points.ndim != 2 or points.shape[1] != 2:
        raise ValueError(
            f"result_or_path: expected a result with a 2D path or an (N, 2) array, got an array of shape {points.shape}"
        )
    return points
