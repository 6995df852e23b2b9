"""Figures of method 2 (matplotlib, imported inside the functions only): maps with the improved
A* path and the fusion's flight, one flight among moving obstacles, and its animation, whose
frames crowd around the encounters with the obstacles (:func:`animation_frames`)."""
from __future__ import annotations

import numbers
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..methods.fusion import FusionResult

__all__ = ["animation", "animation_frames", "animation_html", "draw_flight", "maps_figure"]

_OBSTACLE_COLOURS = ("tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")
# Share of the animation's spare frames spent on the iterations near an obstacle.
_NEAR_SHARE = 0.75


def _draw_grid(ax: Any, grid: Any, *, fontsize: float | None = None) -> None:
    array = np.asarray(grid.to_numpy() if hasattr(grid, "to_numpy") else grid) != 0
    ax.imshow(array.T, origin="lower", cmap="Greys", vmin=0, vmax=1.6, extent=(-0.5, array.shape[0] - 0.5, -0.5, array.shape[1] - 0.5))
    ax.set_xlim(-0.5, array.shape[0] - 0.5)
    ax.set_ylim(-0.5, array.shape[1] - 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cells)", fontsize=fontsize)
    ax.set_ylabel("y (cells)", fontsize=fontsize)
    if fontsize is not None:
        ax.tick_params(labelsize=fontsize)


def _draw_ends(ax: Any, result: FusionResult) -> None:
    """Start and goal markers: the flight's first point and the global plan's goal, drawn whole
    where they sit on the map's edge or corner."""
    if len(result.path):
        ax.plot(*result.path[0], "s", color="black", ms=6, zorder=5, clip_on=False, label="start")
    if result.plan.found:
        ax.plot(*result.plan.grid_path[-1], "*", color="black", ms=11, zorder=5, clip_on=False, label="goal")


def _obstacle_label(k: int, result: FusionResult) -> str:
    obstacle = result.obstacles[k]
    return f"obstacle {k + 1} ({obstacle.kind}, r {obstacle.radius:.2f})"


def _uav_at_iterations(result: FusionResult) -> np.ndarray:
    """The UAV's position at every iteration boundary, (iterations + 1, 2)."""
    dt = result.config.step / result.config.speed
    ticks = np.arange(result.iterations + 1) * dt
    index = np.searchsorted(result.times, ticks + 1e-9, side="right") - 1
    return result.path[np.clip(index, 0, len(result.path) - 1)]


def _surface_distances(result: FusionResult) -> np.ndarray:
    """Distance from the UAV to each moving obstacle's surface at every iteration boundary,
    (iterations + 1, K)."""
    radii = np.array([o.radius for o in result.obstacles])
    centres = result.obstacle_positions
    return np.linalg.norm(centres - _uav_at_iterations(result)[:, None, :], axis=2) - radii


def maps_figure(
    runs: Sequence[tuple[str, Any, np.ndarray, FusionResult]],
    *,
    title: str | None = None,
    columns: int = 4,
    moving: Sequence[FusionResult | None] | None = None,
) -> Any:
    """A figure with one panel per map of method 2.

    Each panel: the grid, the improved A* (method 1) path, the fusion's A* grid path, its
    optimised polyline, the flown path, start and goal; with ``moving``, also a flight among
    moving obstacles, each obstacle's track and its disc where it came closest to the UAV.

    Parameters
    ----------
    runs : sequence of tuple
        ``(label, grid, improved_path, fusion_result)`` per panel (as
        :func:`uavplan.experiments.method2.comparison` returns them).
    title : str, optional
        The figure's title.
    columns : int, default 4
        Panels per row.
    moving : sequence of FusionResult or None, optional
        Per panel, a flight of the same map among moving obstacles (None: none drawn there), as
        the Table 6-7 reports draw their first seeded scenario.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        If ``moving`` does not have one entry per run.

    Examples
    --------
    >>> from uavplan import maps
    >>> from uavplan.methods import run_fusion
    >>> grid, start, goal = maps.paper_2d(20, "complex")
    >>> static, among = run_fusion(grid, start, goal), run_fusion(grid, start, goal, 2, seed=4)
    >>> from uavplan.methods import improved_2d
    >>> from uavplan.plot import method2
    >>> fig = method2.maps_figure([("20 complex", grid, improved_2d(grid, start, goal).path, static)], moving=[among])
    >>> len(fig.axes), len(fig.axes[0].patches)          # one disc per moving obstacle
    (1, 2)
    """
    import matplotlib.pyplot as plt

    if moving is not None and len(moving) != len(runs):
        raise ValueError(f"moving: expected one flight (or None) per run, {len(runs)}, got {len(moving)}")
    rows = max(1, -(-len(runs) // columns))
    width = min(columns, max(1, len(runs)))
    height = 3.6 * rows + (0.4 if title else 0.0)  # room for the suptitle
    fig, axes = plt.subplots(rows, width, figsize=(3.4 * width, height), squeeze=False, layout="constrained")
    for ax in axes.flat[len(runs):]:
        ax.axis("off")
    for i, (ax, (label, grid, improved, fusion)) in enumerate(zip(axes.flat, runs)):
        _draw_grid(ax, grid, fontsize=7)
        if fusion.plan.found:
            cells = fusion.plan.grid_path
            ax.plot(cells[:, 0], cells[:, 1], color="0.6", lw=0.8, ls=":", label="fusion A* cells")
            poly = fusion.plan.polyline
            ax.plot(poly[:, 0], poly[:, 1], "o", color="tab:orange", ms=2.5, label="polyline nodes")
            ax.plot(fusion.path[:, 0], fusion.path[:, 1], color="tab:orange", lw=1.6, label="fusion (flown)")
        if len(improved):
            ax.plot(improved[:, 0], improved[:, 1], color="tab:blue", lw=1.2, label="improved A*")
        among = None if moving is None else moving[i]
        if among is not None:
            ax.plot(among.path[:, 0], among.path[:, 1], color="tab:green", lw=1.2, ls="--", label="fusion, moving obstacles")
            _draw_obstacles(ax, among, labels=False)
        _draw_ends(ax, fusion)
        ax.set_title(label, fontsize=9)
    if runs:
        axes.flat[0].legend(loc="lower right", fontsize=6, framealpha=0.8)
    if title:
        fig.suptitle(title)
    return fig


def draw_flight(ax: Any, grid: Any, result: FusionResult, *, obstacle_trails: bool = True) -> Any:
    """Draw one flight of the fusion on ``ax``.

    The grid, the optimised global path, the UAV's path, start and goal, and every moving
    obstacle (its track, and its disc where it came closest to the UAV, with the UAV's position
    then marked x), each named in the legend.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    grid : OccupancyGrid or array_like
        The 2D grid.
    result : uavplan.methods.FusionResult
        The flight.
    obstacle_trails : bool, default True
        Draw each obstacle's whole track (else only where it came closest).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from uavplan import maps
    >>> from uavplan.methods import run_fusion
    >>> grid, start, goal = maps.paper_2d(20, "complex")
    >>> flight = run_fusion(grid, start, goal, 2, seed=4)
    >>> from uavplan.plot import method2
    >>> ax = method2.draw_flight(plt.figure().add_subplot(), grid, flight)
    >>> len(ax.patches)                 # one disc per obstacle
    2
    """
    _draw_grid(ax, grid)
    if result.plan.found:
        poly = result.plan.polyline
        ax.plot(poly[:, 0], poly[:, 1], color="0.5", lw=1.0, ls="--", label="optimised global path")
    ax.plot(result.path[:, 0], result.path[:, 1], color="tab:orange", lw=1.5, label="UAV path")
    _draw_ends(ax, result)
    _draw_obstacles(ax, result, trails=obstacle_trails)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7, framealpha=0.8)
    return ax


def _draw_obstacles(ax: Any, result: FusionResult, *, trails: bool = True, labels: bool = True) -> None:
    """Each moving obstacle of a flight: its track, its disc where it came closest to the UAV and
    the UAV's position then (x); each named in the legend with ``labels``, else one entry for all."""
    from matplotlib.patches import Circle

    positions = result.obstacle_positions
    if not (len(positions) and result.obstacles):
        return
    closest = _surface_distances(result).argmin(axis=0)
    uav = _uav_at_iterations(result)
    for k, obstacle in enumerate(result.obstacles):
        colour = _OBSTACLE_COLOURS[k % len(_OBSTACLE_COLOURS)]
        track = positions[:, k] if trails else positions[closest[k] : closest[k] + 1, k]
        ax.plot(track[:, 0], track[:, 1], color=colour, lw=0.8, alpha=0.7, label=_obstacle_label(k, result) if labels else "moving obstacles" if k == 0 else None)
        ax.add_patch(Circle(tuple(positions[closest[k], k]), obstacle.radius, color=colour, alpha=0.55))
        ax.plot(*uav[closest[k]], "x", color=colour, ms=6)


def animation_frames(result: FusionResult, frames: int = 60) -> np.ndarray:
    """The iterations :func:`animation` shows, sorted, dense around the encounters.

    The first and the last, the iteration of each moving obstacle's closest approach to the
    UAV, then the rest of the ``frames`` budget, three quarters spread over the iterations where
    the UAV is within ``config.safety_threshold`` of an obstacle's surface (where the field
    switches on) and the rest over the others.

    Parameters
    ----------
    result : uavplan.methods.FusionResult
        The flight.
    frames : int, default 60
        The budget, >= 2. Fewer when the flight is shorter; more only when ``frames`` is below
        the number of obstacles + 2.

    Returns
    -------
    numpy.ndarray of int
        Iteration numbers.

    Raises
    ------
    ValueError
        If ``frames`` is not an integer >= 2.

    Examples
    --------
    >>> from uavplan import maps
    >>> from uavplan.methods import run_fusion
    >>> grid, start, goal = maps.paper_2d(20, "complex")
    >>> flight = run_fusion(grid, start, goal, 2, seed=4)
    >>> from uavplan.plot import method2
    >>> ticks = method2.animation_frames(flight, 20)
    >>> int(ticks[0]), int(ticks[-1]) == flight.iterations, len(ticks) <= 20
    (0, True, True)
    """
    if isinstance(frames, bool) or not isinstance(frames, numbers.Integral) or frames < 2:
        raise ValueError(f"frames: expected an integer >= 2, got {frames!r}")
    last = result.iterations
    required = {0, last}
    near = np.zeros(last + 1, dtype=bool)
    if last and result.obstacles:
        distances = _surface_distances(result)
        required.update(int(k) for k in distances.argmin(axis=0))
        near = (distances <= result.config.safety_threshold).any(axis=1)
    rest = np.setdiff1d(np.arange(last + 1), sorted(required))
    close, far = rest[near[rest]], rest[~near[rest]]
    spare = max(0, frames - len(required))
    far_count = min(len(far), spare - min(len(close), int(np.ceil(_NEAR_SHARE * spare))))
    close_count = min(len(close), spare - far_count)
    chosen = [*required, *_spread(close, close_count), *_spread(far, far_count)]
    return np.unique(np.asarray(chosen, dtype=int))


def _spread(candidates: np.ndarray, count: int) -> np.ndarray:
    """``count`` (at most all) of the sorted ``candidates``, evenly spaced along them and as far
    from the ones just outside both ends (so that frames already chosen there are not doubled)."""
    return candidates[np.linspace(-1, len(candidates), num=count + 2)[1:-1].round().astype(int)]


def animation(
    grid: Any, result: FusionResult, *, frames: int = 60, interval: int = 80, size: float = 4.0, dpi: int = 72
) -> Any:
    """A matplotlib animation of the flight: the UAV, its path so far and the moving discs.

    The frames are the iterations of :func:`animation_frames`; the title gives the time, the
    iteration and the distance to the nearest obstacle's surface. The figure is closed (the
    animation keeps it), so it does not show twice in a notebook.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        The 2D grid.
    result : uavplan.methods.FusionResult
        The flight.
    frames : int, default 60
        The frame budget of :func:`animation_frames`.
    interval : int, default 80
        Milliseconds between frames.
    size : float, default 4.0
        The figure's height in inches (wider, for the legend).
    dpi : int, default 72
        Dots per inch.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        The animation (``to_jshtml()``, ``save(...)``).

    Raises
    ------
    ValueError
        If the flight has no path.

    Examples
    --------
    >>> from uavplan import maps
    >>> from uavplan.methods import run_fusion
    >>> grid, start, goal = maps.paper_2d(20, "complex")
    >>> flight = run_fusion(grid, start, goal, 2, seed=4)
    >>> from uavplan.plot import method2
    >>> anim = method2.animation(grid, flight, frames=4, size=2.0, dpi=30)
    >>> type(anim).__name__, "<script" in anim.to_jshtml()
    ('FuncAnimation', True)
    """
    if not len(result.path):
        raise ValueError(f"result: nothing to animate, the flight has no path (status {result.status!r})")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation
    from matplotlib.patches import Circle

    fig, ax = plt.subplots(figsize=(size * 1.45, size), dpi=dpi)
    _draw_grid(ax, grid, fontsize=7)
    if result.plan.found:
        poly = result.plan.polyline
        ax.plot(poly[:, 0], poly[:, 1], color="0.5", lw=1.0, ls="--", label="optimised global path")
    _draw_ends(ax, result)
    ticks = animation_frames(result, frames)
    dt = result.config.step / result.config.speed
    uav_points = _uav_at_iterations(result)
    distances = _surface_distances(result) if result.obstacles else None
    trail, = ax.plot([], [], color="tab:orange", lw=1.5, label="UAV path")
    uav, = ax.plot([], [], "o", color="tab:orange", ms=5)
    discs = []
    for k, o in enumerate(result.obstacles):
        colour = _OBSTACLE_COLOURS[k % len(_OBSTACLE_COLOURS)]
        discs.append(ax.add_patch(Circle((0.0, 0.0), o.radius, color=colour, alpha=0.6, label=_obstacle_label(k, result))))
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=6, framealpha=0.8)
    label = ax.set_title("", fontsize=8)

    def draw(tick: int) -> list:
        shown = result.times <= tick * dt + 1e-9
        trail.set_data(result.path[shown, 0], result.path[shown, 1])
        uav.set_data([uav_points[tick, 0]], [uav_points[tick, 1]])
        for k, disc in enumerate(discs):
            disc.center = tuple(result.obstacle_positions[tick, k])
        nearest = f", nearest obstacle {distances[tick].min():.2f}" if distances is not None else ""
        label.set_text(f"t = {tick * dt:.1f} s, iteration {tick}{nearest}")
        return [trail, uav, label, *discs]

    draw(ticks[-1])  # lays the figure out with a title in place
    fig.tight_layout()
    anim = FuncAnimation(fig, draw, frames=ticks, interval=interval, blit=False)
    plt.close(fig)
    return anim


def animation_html(grid: Any, result: FusionResult, **options: Any) -> str:
    """The flight's :func:`animation` as self-contained JavaScript/HTML, for notebooks.

    Parameters
    ----------
    grid : OccupancyGrid or array_like
        The 2D grid.
    result : uavplan.methods.FusionResult
        The flight.
    **options
        As for :func:`animation` (``frames``, ``interval``, ``size``, ``dpi``).

    Returns
    -------
    str
        ``to_jshtml()`` of the animation.

    Examples
    --------
    >>> from uavplan import maps
    >>> from uavplan.methods import run_fusion
    >>> grid, start, goal = maps.paper_2d(20, "complex")
    >>> flight = run_fusion(grid, start, goal, 2, seed=4)
    >>> from uavplan.plot import method2
    >>> method2.animation_html(grid, flight, frames=4, size=2.0, dpi=30).lstrip().startswith("<")
    True
    """
    return animation(grid, result, **options).to_jshtml(default_mode="once")
