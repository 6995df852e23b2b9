"""3D figures of method 3: the terrain surface (downsampled), no-fly cylinders and planned paths.

matplotlib is imported inside the functions only, so ``import uavplan`` never needs it.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from ..maps.terrain import paper_3d_queries, paper_3d_surface

if TYPE_CHECKING:
    from ..experiments.method3 import Runs

__all__ = ["plot_paths", "plot_plan_view", "plot_runs", "plot_terrain"]

_COLOURS = {"astar": "tab:red", "aco": "tab:green", "rrt": "tab:blue", "rrt_star": "tab:purple"}


def plot_terrain(k: int, *, size: int = 500, ax: Any = None, cells: int = 80, no_fly: bool = True, seed: int = 0) -> Any:
    """Draw terrain ``k``'s surface with its no-fly cylinders on a 3D axes.

    The surface is downsampled to about ``cells`` x ``cells`` quads, the no-fly cylinders drawn
    as wireframes.

    Parameters
    ----------
    k : {1, 2, 3}
        The map.
    size : int, default 500
        Cells a side.
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        Where to draw; a new figure's 3D axes by default.
    cells : int, default 80
        The surface's resolution in quads a side.
    no_fly : bool, default True
        Draw the no-fly cylinders.
    seed : int, default 0
        As in :func:`uavplan.maps.paper_3d`.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> from uavplan.plot import method3
    >>> method3.plot_terrain(3, size=40, cells=10).get_title()
    'Map 3'
    """
    import matplotlib.pyplot as plt

    surface = paper_3d_surface(k, size=size, seed=seed)
    if ax is None:
        ax = plt.figure(figsize=(7, 6)).add_subplot(projection="3d")
    # Draw in artist order (paths added later stay on top of the surface).
    ax.computed_zorder = False
    stride = max(1, size // max(1, cells))
    h = surface.heights[::stride, ::stride]
    x, y = np.meshgrid(np.arange(0, size, stride), np.arange(0, size, stride), indexing="ij")
    ax.plot_surface(
        x, y, h, cmap="terrain", linewidth=0, antialiased=False, alpha=0.45, vmin=-0.15 * size, vmax=0.6 * size, zorder=1
    )
    if no_fly:
        theta = np.linspace(0.0, 2.0 * np.pi, 40)
        for zone in surface.no_fly:
            zs = np.array([0.0, min(zone.top, size - 1)])
            cx = zone.x + zone.radius * np.cos(theta)
            cy = zone.y + zone.radius * np.sin(theta)
            ax.plot_wireframe(
                np.tile(cx, (2, 1)),
                np.tile(cy, (2, 1)),
                np.repeat(zs[:, None], theta.size, 1),
                color="grey",
                linewidth=0.4,
                rstride=1,
                cstride=4,
                zorder=2,
            )
    ax.set_xlim(0, size)
    ax.set_ylim(0, size)
    ax.set_zlim(0, size)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_title(f"Map {k}")
    return ax


def plot_paths(ax: Any, paths: Mapping[str, np.ndarray], points: np.ndarray | None = None) -> Any:
    """Add paths and marked points to an axes: in 3D on a 3D axes, their (x, y) on a 2D one.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    paths : mapping of str to array_like
        Label -> (N, 3) points in cells; a label's first word picks the planner's colour
        ("astar", "rrt", "aco", "rrt_star").
    points : array_like, shape (M, 3), optional
        Points to mark (start, goal, waypoints).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from uavplan.plot import method3
    >>> ax = method3.plot_paths(plt.figure().add_subplot(), {"astar (3)": [[0, 0, 0], [3, 0, 1]]})
    >>> [line.get_label() for line in ax.get_lines()]
    ['astar (3)']
    """
    three = getattr(ax, "name", "") == "3d"
    for label, path in paths.items():
        p = np.asarray(path, dtype=float)
        if len(p):
            colour = _COLOURS.get(label.split()[0])
            coords = (p[:, 0], p[:, 1], p[:, 2]) if three else (p[:, 0], p[:, 1])
            ax.plot(*coords, label=label, color=colour, linewidth=1.6, zorder=5)
    if points is not None:
        m = np.asarray(points, dtype=float)
        coords = (m[:, 0], m[:, 1], m[:, 2]) if three else (m[:, 0], m[:, 1])
        ax.scatter(*coords, color="black", s=18, zorder=6, **({"depthshade": False} if three else {"clip_on": False}))
    ax.legend(loc="upper left", fontsize=8)
    return ax


def plot_plan_view(k: int, *, size: int = 500, ax: Any = None, seed: int = 0) -> Any:
    """Terrain ``k`` seen from above: surface height as filled contours, no-fly zones as circles.

    Parameters
    ----------
    k : {1, 2, 3}
        The map.
    size : int, default 500
        Cells a side.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.
    seed : int, default 0
        As in :func:`uavplan.maps.paper_3d`.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> from uavplan.plot import method3
    >>> tuple(float(v) for v in method3.plot_plan_view(3, size=40).get_xlim())
    (0.0, 40.0)
    """
    import matplotlib.pyplot as plt

    surface = paper_3d_surface(k, size=size, seed=seed)
    if ax is None:
        ax = plt.figure(figsize=(6, 6)).add_subplot()
    stride = max(1, size // 200)
    h = surface.heights[::stride, ::stride]
    x, y = np.meshgrid(np.arange(0, size, stride), np.arange(0, size, stride), indexing="ij")
    filled = ax.contourf(x, y, h, levels=12, cmap="terrain", vmin=-0.15 * size, vmax=0.6 * size)
    for zone in surface.no_fly:
        ax.add_patch(plt.Circle((zone.x, zone.y), zone.radius, fill=False, color="grey", hatch="//"))
    ax.set_aspect("equal")
    ax.set_xlim(0, size)
    ax.set_ylim(0, size)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.figure.colorbar(filled, ax=ax, shrink=0.7, label="surface height")
    return ax


def plot_runs(runs: Runs, k: int, *, seed_index: int = 0) -> Any:
    """A figure of terrain ``k`` in 3D and seen from above, with every planner's final path.

    Parameters
    ----------
    runs : uavplan.experiments.method3.Runs
        The runs of :func:`uavplan.experiments.method3.run_queries`.
    k : {1, 2, 3}
        The map.
    seed_index : int, default 0
        For the seeded planners, the run of ``runs.seeds[seed_index]`` (the legend gives each
        path's length).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels.

    Examples
    --------
    >>> from uavplan.experiments import method3 as experiments
    >>> from uavplan.plot import method3
    >>> runs = experiments.run_queries("single", size=40, seeds=(0,), planners=("astar", "rrt"))
    >>> len(method3.plot_runs(runs, 1).axes)
    3
    """
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(14, 6.2))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    plot_terrain(k, size=runs.size, ax=ax, seed=runs.map_seed)
    paths = {}
    for (map_k, planner), results in runs.results.items():
        if map_k == k and results:
            r = results[min(seed_index, len(results) - 1)]
            if r.found:
                paths[f"{planner} ({r.length:.0f})"] = r.path
    q = paper_3d_queries(runs.size)
    marks = np.array([q.start, q.goal] if runs.kind == "single" else list(q.mission), dtype=float)
    plot_paths(ax, paths, marks)
    title = f"Map {k}: {'single target' if runs.kind == 'single' else 'mission'}"
    ax.set_title(title)
    top = fig.add_subplot(1, 2, 2)
    plot_plan_view(k, size=runs.size, ax=top, seed=runs.map_seed)
    plot_paths(top, paths, marks)
    top.set_title(f"{title}, seen from above")
    fig.tight_layout()
    return fig
