"""Figures of method 2 (matplotlib, imported inside the functions only): maps with the improved
A* path and the fusion trajectory, one flight among moving obstacles, and its animation."""
from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Optional

import numpy as np

from .fusion import FusionResult

__all__ = ["animation", "animation_html", "draw_flight", "maps_figure"]


def _draw_grid(ax: Any, grid: Any) -> None:
    array = np.asarray(grid, dtype=bool)
    ax.imshow(array.T, origin="lower", cmap="Greys", vmin=0, vmax=1.6, extent=(-0.5, array.shape[0] - 0.5, -0.5, array.shape[1] - 0.5))
    ax.set_xlim(-0.5, array.shape[0] - 0.5)
    ax.set_ylim(-0.5, array.shape[1] - 0.5)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def maps_figure(runs: Sequence[tuple[str, Any, np.ndarray, FusionResult]], *, title: Optional[str] = None, columns: int = 4) -> Any:
    """One panel per ``(label, grid, improved_path, fusion_result)``: the grid, the improved A*
    (method 1) path, the fusion's A* grid path, its optimised polyline and the flown trajectory."""
    import matplotlib.pyplot as plt

    rows = max(1, -(-len(runs) // columns))
    width = min(columns, max(1, len(runs)))
    fig, axes = plt.subplots(rows, width, figsize=(3.4 * width, 3.6 * rows), squeeze=False)
    for ax in axes.flat[len(runs):]:
        ax.axis("off")
    for ax, (label, grid, improved, fusion) in zip(axes.flat, runs):
        _draw_grid(ax, grid)
        if fusion.plan.found:
            cells = fusion.plan.grid_path
            ax.plot(cells[:, 0], cells[:, 1], color="0.6", lw=0.8, ls=":", label="fusion A* cells")
            poly = fusion.plan.polyline
            ax.plot(poly[:, 0], poly[:, 1], "o", color="tab:orange", ms=2.5, label="polyline nodes")
            ax.plot(fusion.trajectory[:, 0], fusion.trajectory[:, 1], color="tab:orange", lw=1.6, label="fusion")
        if len(improved):
            ax.plot(improved[:, 0], improved[:, 1], color="tab:blue", lw=1.2, label="improved A*")
        ax.set_title(label, fontsize=9)
    axes.flat[0].legend(loc="lower right", fontsize=6, framealpha=0.8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def draw_flight(ax: Any, grid: Any, result: FusionResult, *, obstacle_trails: bool = True) -> None:
    """One flight on ``ax``: grid, optimised path, trajectory (field-steered parts are not
    distinguished), moving obstacles' tracks and their final discs."""
    from matplotlib.patches import Circle

    _draw_grid(ax, grid)
    if result.plan.found:
        poly = result.plan.polyline
        ax.plot(poly[:, 0], poly[:, 1], color="0.5", lw=1.0, ls="--", label="optimised global path")
    ax.plot(result.trajectory[:, 0], result.trajectory[:, 1], color="tab:orange", lw=1.5, label="UAV")
    positions = result.obstacle_positions
    for k, obstacle in enumerate(result.obstacles):
        if obstacle_trails and len(positions):
            ax.plot(positions[:, k, 0], positions[:, k, 1], color="tab:red", lw=0.5, alpha=0.5)
        if len(positions):
            ax.add_patch(Circle(tuple(positions[-1, k]), obstacle.radius, color="tab:red", alpha=0.6))
    ax.legend(loc="lower right", fontsize=7, framealpha=0.8)


def animation(
    grid: Any, result: FusionResult, *, frames: int = 60, interval: int = 80, size: float = 4.0, dpi: int = 72
) -> Any:
    """A ``matplotlib.animation.FuncAnimation`` of the flight: the UAV and the moving discs at
    ``frames`` evenly spaced iterations (fewer if the flight is shorter), on a ``size`` inch
    square figure at ``dpi``."""
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation
    from matplotlib.patches import Circle

    fig, ax = plt.subplots(figsize=(size, size), dpi=dpi)
    _draw_grid(ax, grid)
    if result.plan.found:
        poly = result.plan.polyline
        ax.plot(poly[:, 0], poly[:, 1], color="0.5", lw=1.0, ls="--")
    ticks = np.unique(np.linspace(0, result.iterations, num=min(frames, result.iterations + 1)).round().astype(int))
    dt = result.config.step / result.config.speed
    trail, = ax.plot([], [], color="tab:orange", lw=1.5)
    uav, = ax.plot([], [], "o", color="tab:orange", ms=5)
    discs = [ax.add_patch(Circle((0.0, 0.0), o.radius, color="tab:red", alpha=0.6)) for o in result.obstacles]
    label = ax.set_title("")
    fig.tight_layout()

    def draw(tick: int) -> list:
        shown = result.times <= tick * dt + 1e-9
        trail.set_data(result.trajectory[shown, 0], result.trajectory[shown, 1])
        here = result.trajectory[shown][-1]
        uav.set_data([here[0]], [here[1]])
        for k, disc in enumerate(discs):
            disc.center = tuple(result.obstacle_positions[tick, k])
        label.set_text(f"t = {tick * dt:.1f} s, iteration {tick}")
        return [trail, uav, label, *discs]

    anim = FuncAnimation(fig, draw, frames=ticks, interval=interval, blit=False)
    plt.close(fig)
    return anim


def animation_html(grid: Any, result: FusionResult, **options: Any) -> str:
    """:func:`animation` as self-contained JavaScript/HTML (``to_jshtml``), for notebooks."""
    return animation(grid, result, **options).to_jshtml(default_mode="once")
