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
    """Draws map ``k``'s surface (drawn with ``seed``) on a 3D axes (made when ``ax`` is None),
    downsampled to about ``cells`` x ``cells`` quads, with its no-fly cylinders as wireframes;
    returns the axes."""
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
    """Adds ``paths`` (label -> (N, 3) points; a label's first word picks the planner's colour)
    and optional marked ``points`` to an axes: in 3D on a 3D axes, their (x, y) on a 2D one."""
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
        ax.scatter(*coords, color="black", s=18, zorder=6, **({"depthshade": False} if three else {}))
    ax.legend(loc="upper left", fontsize=8)
    return ax


def plot_plan_view(k: int, *, size: int = 500, ax: Any = None, seed: int = 0) -> Any:
    """Map ``k`` (drawn with ``seed``) seen from above: surface height as filled contours, no-fly
    zones as circles."""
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
    """A figure of map ``k`` in 3D and seen from above, with the final path of every planner in
    ``runs`` (the run of ``runs.seeds[seed_index]`` for the seeded planners; the legend gives
    each path's length)."""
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
