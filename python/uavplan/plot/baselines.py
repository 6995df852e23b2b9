"""Figures of the baselines reports: every planner's final path overlaid on the same map.

matplotlib is imported inside the functions, never when uavplan is imported.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Optional

import numpy as np

from ..experiments.method3 import PLANNERS, Runs
from ..maps.terrain import paper_3d_queries
from .method3 import plot_paths, plot_plan_view
from .path import _draw_cells

__all__ = ["baselines_2d_figure", "baselines_3d_figure", "plot_overlay"]

# Line styles of the 2D planners (key of uavplan.experiments.baselines.PLANNERS_2D, or "anya").
_STYLES = {
    "traditional": ("tab:grey", ":"),
    "method1": ("tab:red", "-"),
    "optimal": ("tab:blue", "-"),
    "theta_star": ("tab:green", "--"),
    "theta_star_bspline": ("tab:green", "-"),
    "lazy_theta_star": ("tab:purple", "--"),
    "lazy_theta_star_bspline": ("tab:purple", "-"),
    "anya": ("black", "-."),
}


def plot_overlay(ax: Any, grid: Any, results: Mapping[str, Any], *, labels: Optional[Mapping[str, str]] = None, title: str = "") -> Any:
    """Draw a 2D grid and the final path of every result on it, each labelled with its length.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    grid : array_like or OccupancyGrid
        A 2D grid indexed ``[x, y]`` (blocked cells are drawn dark).
    results : mapping
        Key -> any planner's result (its ``path`` and ``length``); nothing is drawn for one that
        found no path.
    labels : mapping, optional
        Key -> the name shown in the legend (default: the key).
    title : str, default ""
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> import uavplan
    >>> from uavplan.maps import paper_2d
    >>> from uavplan.plot.baselines import plot_overlay
    >>> grid, start, goal = paper_2d(20, "simple")
    >>> runs = {"optimal": uavplan.shortest_path(grid, start, goal), "theta_star": uavplan.theta_star(grid, start, goal)}
    >>> ax = plot_overlay(plt.figure().add_subplot(), grid, runs)
    >>> len(ax.lines)
    2
    """
    _draw_cells(ax, grid)
    for key, result in results.items():
        if not result.found:
            continue
        colour, style = _STYLES.get(key, (None, "-"))
        name = (labels or {}).get(key, key)
        path = np.asarray(result.path, dtype=float)
        ax.plot(path[:, 0], path[:, 1], style, color=colour, lw=1.3, label=f"{name} ({result.length:.2f})")
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    return ax


def baselines_2d_figure(
    paper_maps: Sequence[tuple[str, Any, Mapping[str, Any]]], labels: Mapping[str, str], *, title: Optional[str] = None
) -> Any:
    """One panel per map with every planner's final path, as the ``baselines2d`` report draws them.

    Parameters
    ----------
    paper_maps : sequence of (str, array_like, mapping)
        Per map: its label, its grid and key -> result (as :func:`uavplan.experiments.baselines.run_2d` returns).
    labels : mapping
        Key -> the planner's name in the legend (e.g.
        :data:`uavplan.experiments.baselines.LABELS_2D`).
    title : str, optional
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, four panels per row.

    Examples
    --------
    >>> from uavplan.experiments import baselines
    >>> from uavplan.maps import paper_2d
    >>> from uavplan.plot.baselines import baselines_2d_figure
    >>> grid, start, goal = paper_2d(20, "simple")
    >>> figure = baselines_2d_figure([("20x20", grid, baselines.run_2d(grid, start, goal))], baselines.LABELS_2D)
    >>> len(figure.axes)
    4
    """
    import matplotlib.pyplot as plt

    columns = 4
    rows = -(-len(paper_maps) // columns)
    # Constrained layout gives every panel's title its own room (tight_layout let the second row's
    # titles overlap the first row's maps) and puts the legend below the panels.
    fig, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 4.4 * rows + 0.6), squeeze=False, layout="constrained")
    for ax, (label, grid, results) in zip(axes.flat, paper_maps):
        plot_overlay(ax, grid, results, labels=labels, title=label)
    for ax in axes.flat[len(paper_maps) :]:
        ax.axis("off")
    handles, names = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, [n.rsplit(" (", 1)[0] for n in names], loc="outside lower center", ncol=4, fontsize=9)
    if title:
        fig.suptitle(title)
    return fig


def baselines_3d_figure(
    runs: Runs, results: Mapping[tuple[int, str], Sequence[Any]], k: int, labels: Optional[Mapping[str, str]] = None
) -> Any:
    """Map ``k`` seen from above with the final path of every planner (the first run of each).

    Parameters
    ----------
    runs : uavplan.experiments.method3.Runs
        The runs of Tables 8-9 (their size and map seed give the map).
    results : mapping
        (map, planner key) -> that planner's runs on the map (:class:`~uavplan.methods.Plan3D`).
    k : int
        The map (1, 2 or 3).
    labels : mapping, optional
        Planner key -> its name in the legend; only these planners are drawn (default: every
        planner of ``results``, named as in :data:`uavplan.experiments.method3.PLANNERS`).

    Returns
    -------
    matplotlib.figure.Figure
        The plan view with the paths; the legend gives each path's length.

    Examples
    --------
    >>> from uavplan.experiments import method3
    >>> from uavplan.plot.baselines import baselines_3d_figure
    >>> runs = method3.run_queries("single", size=40, seeds=(0,), planners=("astar",))
    >>> figure = baselines_3d_figure(runs, runs.results, 1)
    >>> figure.axes[0].get_title()
    "Map 1: every planner's final path, seen from above"
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 7))
    plot_plan_view(k, size=runs.size, ax=ax, seed=runs.map_seed)
    paths = {}
    names = labels if labels is not None else {key: PLANNERS[key][2] if key in PLANNERS else key for _, key in results}
    for (map_k, key), done in results.items():
        if map_k == k and key in names and done and done[0].found:
            paths[f"{names[key]} ({done[0].length:.0f})"] = done[0].path
    q = paper_3d_queries(runs.size)
    plot_paths(ax, paths, np.array([q.start, q.goal], dtype=float))
    ax.set_title(f"Map {k}: every planner's final path, seen from above")
    fig.tight_layout()
    return fig
