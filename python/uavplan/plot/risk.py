"""Figures of the ``risk`` report: the Pareto front of path length against ground risk, and the
paths of the sweep over the population they avoid.

matplotlib is imported inside the functions, never when uavplan is imported.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Optional

import numpy as np

__all__ = ["plot_risk_paths", "plot_tradeoff", "risk_tradeoff_figure"]


def plot_tradeoff(
    ax: Any, points: Sequence[Mapping[str, Any]], *, budgets: Sequence[Mapping[str, Any]] = (), title: str = ""
) -> Any:
    """Draw a sweep's Pareto front: risk removed against the length added, in percent of the
    reference's (the first point: the shortest path), each labelled with its weight; a dashed
    line and a star per length budget.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    points : sequence of dict
        :func:`uavplan.experiments.risk.sweep` results of one map, the reference first.
    budgets : sequence of dict, default ()
        :func:`uavplan.experiments.risk.within_budget` results of the map: each budget's line
        and its best point.
    title : str, default ""
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from uavplan.plot.risk import plot_tradeoff
    >>> points = [{"weight": 0.0, "length": 100.0, "risk": 10.0}, {"weight": 2.0, "length": 104.0, "risk": 4.0}]
    >>> best = [{"budget": 5.0, "longer_pct": 4.0, "risk_removed_pct": 60.0}]
    >>> ax = plot_tradeoff(plt.figure().add_subplot(), points, budgets=best)
    >>> [round(float(v), 1) for v in ax.lines[0].get_ydata()]
    [0.0, 60.0]
    """
    base = points[0]
    ordered = sorted(points, key=lambda p: p["weight"])
    longer = [100 * (p["length"] / base["length"] - 1) for p in ordered]
    removed = [100 * (1 - p["risk"] / base["risk"]) for p in ordered]
    ax.plot(longer, removed, "o-", color="tab:red", lw=1.4, ms=4)
    # One label per point drawn: weights giving the same path share it; labels alternate below and
    # above the front so that neighbouring points' labels do not overwrite each other.
    labels: dict[tuple[float, float], list[str]] = {}
    for x, y, p in zip(longer, removed, ordered):
        labels.setdefault((round(x, 2), round(y, 2)), []).append(f"{p['weight']:g}")
    for k, ((x, y), weights) in enumerate(labels.items()):
        ax.annotate("w=" + ", ".join(weights), (x, y), textcoords="offset points", xytext=(4, -10 if k % 2 == 0 else 5), fontsize=7)
    for b in budgets:
        ax.axvline(b["budget"], ls="--", color="grey", lw=0.8)
        ax.plot([b["longer_pct"]], [b["risk_removed_pct"]], "*", color="tab:blue", ms=11)
        ax.annotate(
            f"{b['risk_removed_pct']:.0f} % less risk, {b['longer_pct']:.1f} % longer",
            (b["longer_pct"], b["risk_removed_pct"]), textcoords="offset points", xytext=(6, 6), fontsize=7, color="tab:blue",
        )
    ax.set_xlabel("Path longer than the shortest (%)")
    ax.set_ylabel("Ground risk removed (%)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    return ax


def plot_risk_paths(ax: Any, grid: Any, density: np.ndarray, points: Sequence[Mapping[str, Any]], *, title: str = "") -> Any:
    """Draw a map's population (shade), its blocked cells (black) and every sweep path, coloured
    by weight.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    grid : array_like
        ``[x, y]``, nonzero blocked.
    density : numpy.ndarray
        The population ``[x, y]``.
    points : sequence of dict
        :func:`uavplan.experiments.risk.sweep` results (their ``path``).
    title : str, default ""
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> import numpy as np
    >>> from uavplan.plot.risk import plot_risk_paths
    >>> grid = np.zeros((8, 6), dtype=bool)
    >>> points = [{"weight": 0.0, "path": np.array([[0, 0], [7, 5]])}]
    >>> len(plot_risk_paths(plt.figure().add_subplot(), grid, np.ones((8, 6)), points).lines)
    1
    """
    import matplotlib.pyplot as plt

    blocked = np.asarray(grid) != 0
    ax.imshow(np.where(blocked, np.nan, density).T, origin="lower", cmap="YlOrBr", interpolation="nearest")
    ax.imshow(np.where(blocked, 1.0, np.nan).T, origin="lower", cmap="Greys", vmin=0, vmax=1, interpolation="nearest")
    ordered = sorted(points, key=lambda p: p["weight"])
    colours = plt.get_cmap("viridis")(np.linspace(0, 1, max(len(ordered), 2)))
    for colour, p in zip(colours, ordered):
        path = np.asarray(p["path"], dtype=float)
        ax.plot(path[:, 0], path[:, 1], color=colour, lw=1.0, label=f"w={p['weight']:g}")
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    return ax


def risk_tradeoff_figure(
    sweeps: Mapping[str, Sequence[Mapping[str, Any]]],
    maps: Mapping[str, tuple],
    *,
    budgets: Optional[Mapping[str, Sequence[Mapping[str, Any]]]] = None,
) -> Any:
    """The ``risk`` report's figure: per map, its paths over the population and its Pareto front.

    Parameters
    ----------
    sweeps : mapping
        Map label -> its :func:`uavplan.experiments.risk.sweep` results.
    maps : mapping
        Map label -> ``(grid, density, start, goal)`` (:func:`uavplan.experiments.risk.risk_map`).
    budgets : mapping, optional
        Map label -> its :func:`uavplan.experiments.risk.within_budget` results, marked.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels per map.

    Examples
    --------
    >>> import numpy as np
    >>> from uavplan.plot.risk import risk_tradeoff_figure
    >>> points = [{"weight": 0.0, "length": 9.0, "risk": 3.0, "path": np.array([[0, 0], [7, 5]])}]
    >>> figure = risk_tradeoff_figure({"demo": points}, {"demo": (np.zeros((8, 6)), np.ones((8, 6)), (0, 0), (7, 5))})
    >>> len(figure.axes)
    2
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(sweeps), 2, figsize=(11, 4.4 * len(sweeps)), squeeze=False)
    for (label, points), row in zip(sweeps.items(), axes):
        grid, density, *_ = maps[label]
        plot_risk_paths(row[0], grid, density, points, title=f"{label}: optimal paths as the risk weight w grows")
        plot_tradeoff(row[1], points, budgets=(budgets or {}).get(label, ()), title=f"{label}: Pareto front")
    handles, names = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, names, loc="lower center", ncol=min(len(names), 8), fontsize=8)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    return fig
