"""Figures of method 1: maps with their paths, and Table 1's five-direction rule.

matplotlib is imported inside the functions that need it, never when uavplan is imported (it is
an optional dependency: ``pip install uavplan[plot]``). Axes show x to the right and y up, cells
centred on integer coordinates.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Optional

import numpy as np

from ..methods.improved_astar_2d import (
    PAPER_DIRECTIONS,
    MethodResult,
    goal_angle,
    kept_directions,
)
from .path import _draw_cells

__all__ = ["five_directions_figure", "maps_figure", "plot_five_directions", "plot_map"]


def plot_map(
    ax: Any,
    grid: Any,
    result: MethodResult,
    *,
    baseline: Optional[MethodResult] = None,
    title: Optional[str] = None,
    legend: bool = True,
) -> Any:
    """Draw a grid and method 1's stages on ``ax``: the raw path, the pruned waypoints, the B-spline.

    Each stage is drawn when present; the start is a square, the goal a star.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    grid : OccupancyGrid or array_like
        The 2D grid, blocked cells dark.
    result : uavplan.methods.MethodResult
        The run to draw.
    baseline : uavplan.methods.MethodResult, optional
        E.g. the traditional A*: its raw path is added dashed.
    title : str, optional
        The axes' title.
    legend : bool, default True
        Draw the legend.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from uavplan import maps, methods
    >>> grid, start, goal = maps.paper_2d(20, "simple")
    >>> improved = methods.improved_2d(grid, start, goal)
    >>> traditional = methods.traditional_2d(grid, start, goal)
    >>> from uavplan.plot import plot_map
    >>> ax = plot_map(plt.figure().add_subplot(), grid, improved, baseline=traditional)
    >>> [t.get_text() for t in ax.get_legend().get_texts()][:2]
    ['traditional A* (raw)', 'improved search (raw)']
    """
    nx, ny = _draw_cells(ax, grid).shape
    if baseline is not None and baseline.found:
        ax.plot(*baseline.raw.T, "--", color="tab:blue", lw=1.2, label=f"{baseline.method} A* (raw)")
    if result.found:
        ax.plot(*result.raw.T, "-", color="tab:orange", lw=1.0, alpha=0.8, label=f"{result.method} search (raw)")
        if result.pruned is not None:
            ax.plot(*result.pruned.T, "o-", color="tab:green", lw=1.2, ms=3.5, label="Floyd-pruned")
        if result.smooth is not None:
            label = "B-spline (fell back to polyline)" if result.smooth.fallback else "B-spline"
            ax.plot(*result.smooth.points.T, "-", color="tab:red", lw=2.0, label=label)
        start, goal = result.raw[0], result.raw[-1]
        ax.plot(*start, "s", color="black", ms=6, clip_on=False, zorder=5)  # whole in a corner cell
        ax.plot(*goal, "*", color="black", ms=10, clip_on=False, zorder=5)
    ax.set_xlim(-0.5, nx - 0.5)
    ax.set_ylim(-0.5, ny - 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if title is not None:
        ax.set_title(title)
    if legend:
        ax.legend(loc="lower right", fontsize="x-small", framealpha=0.85)
    return ax


def plot_five_directions(ax: Any, offset: Sequence[int] = (1, 2), *, kept: Optional[Sequence[int]] = None) -> Any:
    """Draw Table 1's five-direction rule for a goal at ``offset`` from a node.

    The eight moves O1..O8, the five kept ones solid, the three discarded ones dashed, the goal
    direction and its 45-degree row of Table 1 shaded.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    offset : sequence of int, default (1, 2)
        ``(dx, dy)`` from the node to the goal, in cells.
    kept : sequence of int, optional
        The directions to draw kept; default those the search keeps
        (:func:`uavplan.methods.kept_directions`).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from uavplan.plot import plot_five_directions
    >>> ax = plot_five_directions(plt.figure().add_subplot(), (3, 1))
    >>> ax.get_title()
    'goal at α = 71.6° ∈ [67.5°, 112.5°)'
    """
    from matplotlib.patches import Wedge

    kept = tuple(kept_directions(offset) if kept is None else kept)
    alpha = goal_angle(offset)
    low = (math.floor((alpha + 22.5) / 45.0) * 45.0 - 22.5) % 360.0
    # Wedge angles run counter-clockwise from +x; alpha runs clockwise from +y.
    ax.add_patch(Wedge((0, 0), 1.9, 90.0 - (low + 45.0), 90.0 - low, color="tab:orange", alpha=0.15, lw=0))
    for v in (-1.5, -0.5, 0.5, 1.5):
        ax.axhline(v, color="0.85", lw=0.8)
        ax.axvline(v, color="0.85", lw=0.8)
    for number, (dx, dy) in enumerate(PAPER_DIRECTIONS, 1):
        keep = number in kept
        ax.annotate(
            "",
            xy=(dx, dy),
            xytext=(0, 0),
            arrowprops={"arrowstyle": "->", "lw": 2.0 if keep else 1.0, "ls": "-" if keep else "--", "color": "tab:green" if keep else "0.6"},
        )
        ax.text(1.3 * dx, 1.3 * dy, f"O{number}", ha="center", va="center", color="tab:green" if keep else "0.5", fontsize=9)
    norm = math.hypot(*offset)
    ax.annotate(
        "",
        xy=(1.75 * offset[0] / norm, 1.75 * offset[1] / norm),
        xytext=(0, 0),
        arrowprops={"arrowstyle": "-|>", "lw": 1.5, "color": "tab:red"},
    )
    ax.plot(0, 0, "o", color="black")
    high = (low + 45.0) % 360.0
    ax.set_title(f"goal at α = {alpha:.1f}° ∈ [{low:g}°, {high:g}°)", fontsize=9)
    ax.set_xlim(-2, 2)
    ax.set_ylim(-2, 2)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    return ax


def maps_figure(runs: Sequence[tuple[str, Any, MethodResult, MethodResult]], *, title: Optional[str] = None) -> Any:
    """A figure with one panel per map of method 1, drawn by :func:`plot_map`.

    A matplotlib Figure made without pyplot (show it with ``plt.figure(fig)`` or save it with
    ``fig.savefig``); the legend is on the first panel.

    Parameters
    ----------
    runs : sequence of tuple
        ``(label, grid, improved, traditional)`` per panel, the two results
        :class:`~uavplan.methods.MethodResult` s (as :func:`uavplan.experiments.method1.comparison`
        returns them).
    title : str, optional
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Examples
    --------
    >>> from uavplan import maps, methods
    >>> grid, start, goal = maps.paper_2d(20, "simple")
    >>> improved = methods.improved_2d(grid, start, goal)
    >>> traditional = methods.traditional_2d(grid, start, goal)
    >>> from uavplan.plot import maps_figure
    >>> fig = maps_figure([("20x20 simple", grid, improved, traditional)], title="Table 2")
    >>> len(fig.axes)
    1
    """
    from matplotlib.figure import Figure

    figure = Figure(figsize=(4.2 * len(runs), 4.6), layout="constrained")
    axes = np.atleast_1d(figure.subplots(1, len(runs)))
    for index, (ax, (label, grid, improved, traditional)) in enumerate(zip(axes, runs)):
        plot_map(ax, grid, improved, baseline=traditional, title=label, legend=index == 0)
    if title is not None:
        figure.suptitle(title)
    return figure


def five_directions_figure() -> Any:
    """A figure of Table 1: one panel per row, the goal at the row's centre direction.

    A matplotlib Figure made without pyplot (show it with ``plt.figure(fig)`` or save it with
    ``fig.savefig``).

    Returns
    -------
    matplotlib.figure.Figure
        Eight panels drawn by :func:`plot_five_directions`.

    Examples
    --------
    >>> from uavplan.plot import five_directions_figure
    >>> len(five_directions_figure().axes)
    8
    """
    from matplotlib.figure import Figure

    figure = Figure(figsize=(12, 6.4), layout="constrained")
    axes = figure.subplots(2, 4)
    centres = ((0, 2), (2, 2), (2, 0), (2, -2), (0, -2), (-2, -2), (-2, 0), (-2, 2))
    for ax, offset in zip(axes.flat, centres):
        plot_five_directions(ax, offset)
    figure.suptitle("Table 1: the five directions kept for each goal direction (green), the three discarded (grey)")
    return figure
