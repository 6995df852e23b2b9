"""The paper's tables for method 2 (Tables 4-7), re-run on our maps beside the paper's values,
and two studies beyond the paper: statistics over seeded moving-obstacle scenarios, and the
traditional against the improved potential field on the same scenarios.

Every function returns the :class:`uavplan.experiments.Table` of method 1's experiments.
:func:`reproduce_tables` is the hook behind ``uavplan reproduce`` for tables 4 to 7.

What is counted (docs/interpretation.md, method 2): "Improved A*" is method 1 alone
(:func:`uavplan.methods.improved_2d`); its path length is that of its final (B-spline)
trajectory and its iterations are its A* expansions. "Fusion" is this method on the same static
map (no moving obstacle, as the paper's tables give no obstacle scenario): its path length is the
flown trajectory's and its iterations are simulation steps (each at most l = 0.2 long). The
paper's fusion iterations equal its path length / 0.2 to within one step on 7 of 8 maps, which is
why we read them as steps; its improved-A* iterations match no such relation and are read as
search iterations.

Every experiment here flies with :data:`PAPER_CONFIG` unless given another config: Table 5's
values including its fixed "maximum iterations 1000", where :class:`FusionConfig` otherwise
sizes the budget from the path (``max_iterations=None``). Our paper maps' paths are at most
about 75 cells long, well within 1000 steps of 0.2.
"""
from __future__ import annotations

import math
import numbers
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor
from pathlib import Path
from typing import Optional

import numpy as np

from ..maps.blocks import PAPER_KINDS, PAPER_SIZES, paper_2d
from ..methods.fusion import (
    FusionConfig,
    FusionResult,
    random_scenarios,
    run_fusion,
    run_fusion_many,
)
from ..methods.improved_astar_2d import MethodResult, improved_2d
from .claims import Claim, compare, decide
from .table import Output, Report, Settings, Size, Table, percent, run_all, variant_seeds

__all__ = [
    "FIELD_VARIANTS",
    "PAPER_CONFIG",
    "PAPER_TABLE5",
    "PAPER_TABLE6",
    "PAPER_TABLE7",
    "REPORTS",
    "apf_comparison",
    "claims",
    "comparison",
    "statistics",
    "table4",
    "table5",
    "table6",
    "table7",
]

# Paper, Table 5: (parameter, FusionConfig field, value).
#: The paper's Table 5: (parameter, FusionConfig field, value).
PAPER_TABLE5 = (
    ("Attractive gain k", "attractive_gain", 30.0),
    ("Repulsive gain m", "repulsive_gain", 10.0),
    ("Obstacle influence distance p0", "influence_distance", 4.0),
    ("Step size l", "step", 0.2),
    ("Maximum iterations", "max_iterations", 1000),
    ("Smoothing factor a", "smoothing", 0.7),
)

# The configuration of the reproduction: FusionConfig's defaults are Table 5's except the
# iteration limit, automatic there (sized from the path) and the paper's fixed 1000 here.
#: The paper's Table 5 parameters as a :class:`~uavplan.methods.FusionConfig`, with its fixed 1000-iteration limit.
PAPER_CONFIG = FusionConfig(max_iterations=1000)

# Paper, Tables 6 (simple maps) and 7 (complex maps): per map size, (path length / m,
# iterations) of the improved A* and of the fusion. As in Tables 2 and 3, the paper's second
# rows lack their map-size cell; they are read as the fusion's length and iterations.
#: The paper's Table 6 (simple maps): (size, improved A*, fusion), each (length, iterations).
PAPER_TABLE6 = (
    (20, (33.301, 174), (31.153, 156)),
    (30, (49.635, 404), (47.692, 238)),
    (40, (61.062, 548), (60.268, 301)),
    (50, (74.360, 856), (73.207, 366)),
)
#: The paper's Table 7 (complex maps): (size, improved A*, fusion), each (length, iterations).
PAPER_TABLE7 = (
    (20, (33.247, 152), (30.363, 144)),
    (30, (52.116, 340), (48.590, 243)),
    (40, (67.333, 536), (64.900, 324)),
    (50, (81.712, 977), (77.204, 386)),
)

# The paper's two claims about Tables 6 and 7 (largest reductions, in %).
PAPER_CLAIMS = {"length": 8.67, "iterations": 60.49}

# The fields :func:`apf_comparison` puts side by side: (label, FusionConfig changes).
#: The fields :func:`apf_comparison` puts side by side: (label, FusionConfig changes).
FIELD_VARIANTS = (
    ("Traditional APF", {"field": "traditional"}),
    ("Improved APF (w = p0)", {"field": "improved"}),
    ("Improved APF, literal (w = 1)", {"field": "improved", "repulsion_width": 1.0}),
)

_TABLE4 = (
    (
        "Build the grid map and initialize the start and goal positions.",
        "uavplan.methods.fusion.run_fusion(grid, start, goal, obstacles, config): the grid becomes an OccupancyGrid once",
        "Start and goal are free cells; moving obstacles are MovingObstacle scripts (bounce or loop), seeded by random_obstacles.",
    ),
    (
        "Run the improved A* to obtain a global path.",
        "Rust field::fusion::plan_global -> search::astar with Weighting::DistanceRatio (uavplan.methods.fusion.global_plan)",
        "f = g + w(n)(1 + r/R) h, Euclidean h, 8 neighbours, no corner cutting; w(n) of method 1.",
    ),
    (
        "Apply polyline optimization to smooth the global path.",
        "Rust path::polyline::polyline_optimise (uavplan.methods.fusion.polyline_optimise / polyline_stages)",
        "Stage 1 drops nodes within d of the last kept node, stage 2 pushes nodes toward clearance c, stage 3 repeats stage 1 from the goal.",
    ),
    (
        "While the UAV moves, check distances to obstacles in real time.",
        "Rust field::fusion::Sim::update_mode, every iteration",
        "Distance from the UAV to every moving disc's surface at the iteration's start.",
    ),
    (
        "If the distance is below the safety threshold, switch to the improved APF to compute attractive and repulsive forces.",
        "Rust Sim::field_motion -> potential::FieldParams::evaluate (uavplan.methods.fusion.apf_field)",
        "Attraction to a look-ahead point on the path (kept within 1/alpha), repulsion from the nearest blocked cell and every disc within p0.",
    ),
    (
        "Update the local path and continue moving toward the goal.",
        "Rust Sim::choose (admissible step), Sim::follow_motion (rejoin), Sim::watch_stall + Sim::escape (local minima, oscillation)",
        "A step is taken only if it touches no blocked cell and keeps the margin from every disc; a detour is replanned when stuck.",
    ),
    (
        "If the goal is reached, stop; otherwise, return to step 4.",
        "Rust Sim::run",
        "Stops at the goal (status 'found') or after max_iterations (status 'budget_exhausted').",
    ),
)


def table4() -> Table:
    """Table 4: the fusion's seven steps as implemented, each with the function that does it.

    Returns
    -------
    Table
        One row per step.

    Examples
    --------
    >>> from uavplan.experiments import table4
    >>> table4().column("Step")
    (1, 2, 3, 4, 5, 6, 7)
    """
    rows = tuple((i, op, impl, note) for i, (op, impl, note) in enumerate(_TABLE4, 1))
    return Table(
        title="Table 4: the fusion algorithm's steps and where they are implemented",
        columns=("Step", "Operation (paper)", "Implementation", "What it does here"),
        rows=rows,
        notes=("Rust paths are modules of the core (src/); all of steps 2-7 run in Rust with the interpreter released.",),
    )


def table5(config: FusionConfig = PAPER_CONFIG) -> Table:
    """Table 5: the paper's parameters beside the values used, and every parameter we chose.

    Parameters
    ----------
    config : FusionConfig, default PAPER_CONFIG
        The fusion's parameters (the paper's Table 5, 1000 iterations).

    Returns
    -------
    Table
        One row per parameter.

    Examples
    --------
    >>> from uavplan.experiments import table5
    >>> table5().rows[0][:2]
    ('Attractive gain k', 30.0)
    """
    rows = [(label, value, _used(config, name), "paper, Table 5") for label, name, value in PAPER_TABLE5]
    width = config.influence_distance if config.repulsion_width is None else config.repulsion_width
    ours = (
        ("Decay factor alpha (1/cells)", config.decay, "not in the paper; 1/alpha = 4 cells bounds the attraction's reach"),
        ("Look-ahead distance (cells)", config.look_ahead, "attraction target on the path; kept below 1/alpha"),
        ("Safety threshold (cells)", config.safety_threshold, "distance to a moving obstacle's surface that switches on the field"),
        ("Repulsion smoothing width w (cells)", width, "exponent -((p0 - rho)/w)^2; the paper's literal formula is w = 1"),
        ("Step margin from moving obstacles (cells)", config.obstacle_margin, "kept by every step"),
        ("UAV speed (cells/s)", config.speed, "an iteration lasts l / speed"),
        ("Prediction horizon (s)", config.prediction_horizon, "a step's end point must stay clear that long"),
        ("Stall window (iterations)", config.stall_window, "local-minimum and oscillation detection"),
        ("Polyline safety distance d (cells)", config.polyline_safety_distance, "stage 1 and 3; = p0, the paper gives no value"),
        ("Polyline sample interval r (cells)", config.polyline_sample_interval, "stage 2"),
        ("Polyline clearance c (cells)", config.polyline_clearance, "stage 2 target distance to blocked cells"),
        ("Global search", f"{config.heuristic} h, dynamic weight {config.dynamic_weight}", "f = g + w(n)(1 + r/R) h"),
    )
    rows += [(label, None, value, note) for label, value, note in ours]
    return Table(
        title="Table 5: parameters of the fusion (paper and ours)",
        columns=("Parameter", "Paper", "Used", "Source / meaning"),
        rows=tuple(rows),
        notes=("Distances are in cells (the paper's metres: one cell = one metre); the field is 'improved' unless stated.",),
    )


def _used(config: FusionConfig, name: str) -> object:
    """The value of ``config``'s field ``name`` as Table 5 shows it (the automatic budget by name)."""
    value = getattr(config, name)
    return "automatic: max(1000, ceil(5 L / l))" if name == "max_iterations" and value is None else value


def table6(*, obstacle_scenarios: int = 20, config: FusionConfig = PAPER_CONFIG) -> Table:
    """Table 6: improved A* (method 1) against the fusion on the four simple maps.

    Parameters
    ----------
    obstacle_scenarios : int, default 20
        Seeded moving-obstacle scenarios per map, adding a row of means (0: none).
    config : FusionConfig, default PAPER_CONFIG
        The fusion's parameters (the paper's Table 5, 1000 iterations).

    Returns
    -------
    Table
        Length and iterations, ours and the paper's.

    Examples
    --------
    >>> from uavplan.experiments import table6
    >>> table6(obstacle_scenarios=0).column("Algorithm")[:2]
    ('Improved A* (method 1)', 'Fusion')
    """
    return comparison("simple", obstacle_scenarios=obstacle_scenarios, config=config)[0]


def table7(*, obstacle_scenarios: int = 20, config: FusionConfig = PAPER_CONFIG) -> Table:
    """Table 7: improved A* (method 1) against the fusion on the four complex maps.

    Parameters
    ----------
    obstacle_scenarios : int, default 20
        Seeded moving-obstacle scenarios per map, adding a row of means (0: none).
    config : FusionConfig, default PAPER_CONFIG
        The fusion's parameters (the paper's Table 5, 1000 iterations).

    Returns
    -------
    Table
        As :func:`table6`.

    Examples
    --------
    >>> from uavplan.experiments import table7
    >>> len(table7(obstacle_scenarios=0).rows)
    8
    """
    return comparison("complex", obstacle_scenarios=obstacle_scenarios, config=config)[0]


def comparison(
    kind: str, *, obstacle_scenarios: int = 20, config: FusionConfig = PAPER_CONFIG
) -> tuple[Table, list[tuple[str, np.ndarray, np.ndarray, FusionResult]]]:
    """Table 6 or 7 and the runs behind it.

    Parameters
    ----------
    kind : {"simple", "complex"}
        Table 6 or Table 7.
    obstacle_scenarios : int, default 20
        Seeded moving-obstacle scenarios per map, adding a row of means (0: none).
    config : FusionConfig, default PAPER_CONFIG
        The fusion's parameters (the paper's Table 5, 1000 iterations).

    Returns
    -------
    table : Table
        The table.
    runs : list of tuple
        One ``(label, grid, improved_trajectory, fusion_result)`` per map, for
        :func:`uavplan.plot.method2.maps_figure`.

    Raises
    ------
    ValueError
        If ``kind`` is neither.

    Examples
    --------
    >>> from uavplan.experiments import method2
    >>> table, runs = method2.comparison("complex", obstacle_scenarios=0)
    >>> [fusion.status for *_, fusion in runs]
    ['found', 'found', 'found', 'found']
    """
    if kind not in PAPER_KINDS:
        raise ValueError(f"kind: expected 'simple' or 'complex', got {kind!r}")
    number, paper = (6, PAPER_TABLE6) if kind == "simple" else (7, PAPER_TABLE7)
    output, runs = _comparison(number, kind, paper, obstacle_scenarios, config)
    return output.tables[0][1], runs


def claims(*, config: FusionConfig = PAPER_CONFIG) -> Table:
    """Whether the paper's claims on Tables 6 and 7 hold on our eight maps.

    The fusion's path is shorter (by up to 8.67 %) and takes fewer iterations (by up to
    60.49 %) than the improved A*'s. Iterations are compared as the paper's tables do (fusion
    steps against A* expansions) and, like for like, as A* expansions of both searches.

    Parameters
    ----------
    config : FusionConfig, default PAPER_CONFIG
        The fusion's parameters (the paper's Table 5, 1000 iterations).

    Returns
    -------
    Table
        One row per claim, with the verdict.

    Examples
    --------
    >>> from uavplan.experiments import method2
    >>> len(method2.claims().rows)
    3
    """
    return _claims(config)[0]


def _claims(config: FusionConfig, seed: int = 0, variants: Optional[Settings] = None) -> tuple[Table, tuple[Claim, ...]]:
    paper_maps = {f"{size}x{size} {kind}": (size, kind, seed) for kind in PAPER_KINDS for size in PAPER_SIZES}
    measured = {label: _fusion_pair(*task, config) for label, task in paper_maps.items()}
    extra = {} if variants is None else _variants(config, variants)
    cases = {**measured, **extra}
    changes = {key: {m: percent(v[k][0], v[k][1]) for m, v in measured.items()} for k, key in enumerate(_CLAIM_KEYS)}
    rows = []
    decided = []
    for k, (key, label, paper) in enumerate(
        (
            ("length", "Fusion path shorter than improved A*", PAPER_CLAIMS["length"]),
            ("iterations", "Fusion iterations (steps) fewer than improved A* iterations (expansions)", PAPER_CLAIMS["iterations"]),
            ("expansions", "Like for like: fusion A* expansions fewer than improved A* expansions", None),
        )
    ):
        values = changes[key]
        better = sum(v < 0 for v in values.values())
        best = min(values.values())
        claim = compare(
            f"m2.claims.{key}",
            "claims",
            label if paper is None else f"{label} (by up to {paper:g}%)",
            "Tables 6-7" if paper is None else f"up to {paper:g}% on Tables 6-7",
            {m: v[k] for m, v in cases.items()},
            best=paper,
            figures={"best_change_pct": best, "mean_change_pct": float(np.mean(list(values.values()))), "per_map_change_pct": values},
            detail=f"best change on the 8 maps {best:+.1f}%" + (f"; decided on the 8 maps and {len(extra)} seeded variants" if extra else ""),
            headline=key != "expansions",
        )
        decided.append(claim)
        rows.append((label, None if paper is None else -paper, best, float(np.mean(list(values.values()))), f"{better}/{len(values)}", claim.verdict))
    table = Table(
        title="Claims of Tables 6 and 7: fusion against improved A* on our eight maps",
        columns=("Claim", "Paper: best change %", "Ours: best change %", "Ours: mean change %", "Maps where the fusion is better", "Verdict"),
        rows=tuple(rows),
        notes=(
            "Change: (fusion - improved A*) / improved A*, negative = a reduction; best = the most negative over the eight maps "
            "(the paper: 'up to 8.67 % shorter', 'up to 60.49 % fewer iterations').",
            "Verdict: from the paired statistics on the eight maps and their seeded variants (see the claim lines): the 95% "
            "interval of the median change below 0 and (where the paper gives a figure) the best change reaching the paper's.",
            f"Maps: uavplan.maps.paper_2d(size, kind, seed={seed}) for sizes 20-50, simple and complex; no moving obstacle "
            "(as in the paper's tables).",
        ),
    )
    return table, tuple(decided)


# The claims of Tables 6-7, in the order of _fusion_pair's pairs.
_CLAIM_KEYS = ("length", "iterations", "expansions")


def _fusion_pair(size: int, kind: str, seed: int, config: FusionConfig) -> tuple[tuple[float, float], ...]:
    """One paper map (or a seeded variant) with no moving obstacle (run in a worker): (fusion,
    improved A*) path length, iterations (fusion steps, A* expansions) and A* expansions."""
    grid, start, goal = paper_2d(size, kind, seed=seed)
    improved, fusion = improved_2d(grid, start, goal), run_fusion(grid, start, goal, config=config)
    expanded = float(improved.final.expanded)
    return (
        (float(fusion.length), float(improved.final.length)),
        (float(fusion.iterations), expanded),
        (float(fusion.plan.expanded), expanded),
    )


def _variants(config: FusionConfig, settings: Settings) -> dict[str, tuple[tuple[float, float], ...]]:
    """Seeded variants of every paper map (:func:`~.table.variant_seeds`), on the run's executor."""
    count = 2 if settings.quick else 10
    tasks = [
        (size, kind, seed, config)
        for kind in PAPER_KINDS
        for size in PAPER_SIZES
        for seed in variant_seeds(settings.seed, f"fusion {kind} {size}", count)
    ]
    measured = run_all(_fusion_pair, tasks, settings, "method 2 variants", unit="maps")
    return {f"{size}x{size} {kind} variant {seed}": pairs for (size, kind, seed, _), pairs in zip(tasks, measured)}


def statistics(
    *,
    scenarios: int = 30,
    seed: int = 0,
    sizes: Sequence[int] = PAPER_SIZES,
    kinds: Sequence[str] = PAPER_KINDS,
    config: FusionConfig = PAPER_CONFIG,
    progress: bool = False,
    executor: Optional[Executor] = None,
) -> Table:
    """Beyond the paper: the fusion among seeded moving obstacles on every paper map.

    ``scenarios`` seeded scenarios of max(2, size // 10) random obstacles per map
    (:func:`uavplan.methods.fusion.random_scenarios`); per map and over all: success rate,
    collisions, clearances, time to goal, the extra length over the static flight, field
    activations and escapes.

    Parameters
    ----------
    scenarios : int, default 30
        Seeded scenarios per map.
    seed : int, default 0
        Their base seed.
    sizes : sequence of int, default (20, 30, 40, 50)
        The paper's map sizes to run.
    kinds : sequence of str, default ("simple", "complex")
        The paper's map kinds to run.
    config : FusionConfig, default PAPER_CONFIG
        The fusion's parameters (the paper's Table 5, 1000 iterations).
    progress : bool, default False
        The progress display on stderr.
    executor : concurrent.futures.Executor, optional
        Where the maps run; default a local process pool.

    Returns
    -------
    Table
        One row per map and one over all.

    Examples
    --------
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> from uavplan.experiments import method2
    >>> with ThreadPoolExecutor(2) as pool:
    ...     t = method2.statistics(scenarios=2, sizes=(20,), kinds=("simple",), executor=pool)
    >>> t.column("Runs")
    (2, 2)
    """
    return _statistics(Settings(seed=seed, progress=progress, executor=executor), scenarios, sizes, kinds, config)[0]


def _statistics(
    settings: Settings, scenarios: int, sizes: Sequence[int], kinds: Sequence[str], config: FusionConfig
) -> tuple[Table, tuple[Claim, ...]]:
    seed = settings.seed
    runs = _scenario_runs(scenarios, settings, sizes, kinds, {"": config})
    rows = []
    groups = [(Size(size, size), kind, runs[size, kind][""]) for kind in kinds for size in sizes]
    groups.append(("all", "all", [r for per in runs.values() for r in per[""]]))
    for label, kind, results in groups:
        rows.append((label, kind, *_summary(results)))
    table = Table(
        title="Statistics: the fusion among seeded moving obstacles",
        columns=("Map size", "Kind", "Runs", "Obstacles", *_SUMMARY),
        rows=tuple(rows),
        notes=_scenario_notes(scenarios, seed, config),
    )
    flights = [r for per in runs.values() for r, _ in per[""]]
    safe = decide(
        "m2.stats.no_collision",
        "fusion_stats",
        "The fusion flies around moving obstacles without collision, when their future motion is known over the "
        f"{config.prediction_horizon:g} s prediction horizon (seeded discs crossing the path; no sensing noise, no "
        "obstacle that changes course unpredictably, no vehicle dynamics)",
        "Section 3.3: the UAV avoids the dynamic obstacles",
        {f"{size}x{size} {kind}": all(r.collisions == 0 for r, _ in runs[size, kind][""]) for kind in kinds for size in sizes},
        figures={
            "flights": len(flights),
            "collisions": int(sum(r.collisions for r in flights)),
            "reached": int(sum(r.found for r in flights)),
            "min_clearance_to_obstacles": float(min(r.min_clearance_moving for r in flights)),
        },
        detail=f"{sum(r.collisions for r in flights)} collisions in {len(flights)} flights, "
        f"{sum(r.found for r in flights)} reached the goal",
        headline=True,
    )
    return table, (safe,)


def apf_comparison(
    *,
    scenarios: int = 30,
    seed: int = 0,
    sizes: Sequence[int] = PAPER_SIZES,
    kinds: Sequence[str] = PAPER_KINDS,
    config: FusionConfig = PAPER_CONFIG,
    progress: bool = False,
    executor: Optional[Executor] = None,
) -> Table:
    """Beyond the paper: the traditional, the improved and the literal improved potential field.

    The variants of :data:`FIELD_VARIANTS` on the same scenarios as :func:`statistics`. Per
    field over all maps: success, collisions, local minima, oscillation, escapes, clearance,
    time and extra length.

    Parameters
    ----------
    scenarios : int, default 30
        Seeded scenarios per map.
    seed : int, default 0
        Their base seed.
    sizes : sequence of int, default (20, 30, 40, 50)
        The paper's map sizes to run.
    kinds : sequence of str, default ("simple", "complex")
        The paper's map kinds to run.
    config : FusionConfig, default PAPER_CONFIG
        The parameters each variant changes.
    progress : bool, default False
        The progress display on stderr.
    executor : concurrent.futures.Executor, optional
        Where the maps run; default a local process pool.

    Returns
    -------
    Table
        One row per field.

    Examples
    --------
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> from uavplan.experiments import method2
    >>> with ThreadPoolExecutor(2) as pool:
    ...     t = method2.apf_comparison(scenarios=1, sizes=(20,), kinds=("simple",), executor=pool)
    >>> len(t.rows) == len(method2.FIELD_VARIANTS)
    True
    """
    variants = {label: config.replace(**changes) for label, changes in FIELD_VARIANTS}
    runs = _scenario_runs(scenarios, Settings(seed=seed, progress=progress, executor=executor), sizes, kinds, variants)
    rows = []
    for label in variants:
        paired = [run for per in runs.values() for run in per[label]]
        results = [r for r, _ in paired]
        n = len(results)
        counts = {key: np.array([getattr(r, key) for r in results]) for key in ("local_minima", "oscillations", "escapes", "escape_failures")}
        rows.append(
            (
                label,
                n,
                sum(r.found for r in results) / n,
                sum(r.collisions for r in results),
                float(np.mean(counts["local_minima"] > 0)),
                float(np.mean(counts["local_minima"])),
                float(np.mean(counts["oscillations"] > 0)),
                float(np.mean(counts["oscillations"])),
                float(np.mean(counts["escapes"])),
                float(np.mean(counts["escape_failures"])),
                float(np.mean([r.min_clearance_moving for r in results])),
                float(min(r.min_clearance_moving for r in results)),
                _mean_finite([r.time_to_goal for r in results]),
                _mean_finite([_extra(run) for run in paired]),
            )
        )
    return Table(
        title="Traditional vs improved potential field on the same moving-obstacle scenarios",
        columns=(
            "Field",
            "Runs",
            "Success rate",
            "Collisions",
            "Runs with a local minimum",
            "Local minima / run",
            "Runs oscillating",
            "Oscillations / run",
            "Escapes / run",
            "Failed escapes / run",
            "Mean min clearance to obstacles",
            "Min clearance to obstacles",
            "Mean time to goal / s",
            "Mean extra length %",
        ),
        rows=tuple(rows),
        notes=_scenario_notes(scenarios, seed, config)
        + (
            "Local minimum: no net progress over the stall window, or a vanishing force; oscillation: a quarter of the window's "
            "steps reversing. Each detection triggers an escape (a short replanning around the inflated obstacles); "
            "a failed escape found no short detour and the UAV keeps to the field and the safety layer.",
            "w = p0 is our reading of the improved repulsion; w = 1 is the paper's formula taken literally, whose repulsion is about "
            "1e-7 of the traditional one at contact and attracts on most of (0, p0): its clearance is the safety layer's margin.",
        ),
    )


# --- Tables 6 and 7 -------------------------------------------------------------------------


def _comparison(
    number: int, kind: str, paper: tuple, obstacle_scenarios: int, config: FusionConfig, seed: int = 0
) -> tuple[Output, list[tuple[str, np.ndarray, np.ndarray, FusionResult]]]:
    """Table ``number`` on the ``kind`` maps and its fusion-vs-improved changes, and the runs
    behind them (for figures)."""
    if isinstance(obstacle_scenarios, bool) or not isinstance(obstacle_scenarios, numbers.Integral) or obstacle_scenarios < 0:
        raise ValueError(f"obstacle_scenarios: expected an integer >= 0, got {obstacle_scenarios!r}")
    rows: list[tuple] = []
    changes: list[tuple] = []
    runs = []
    among: list[Optional[FusionResult]] = []  # per map, the first seeded scenario's flight, for the figure
    remarks = []
    for size, paper_improved, paper_fusion in paper:
        grid, start, goal = paper_2d(size, kind, seed=seed)
        improved: MethodResult = improved_2d(grid, start, goal)
        fusion = run_fusion(grid, start, goal, config=config)
        label = f"{size}×{size}"
        cell = Size(size, size)
        runs.append((f"{label} {kind}", grid, improved.path, fusion))
        among.append(None)
        ours_i = (improved.final.length, improved.final.expanded)
        ours_f = (fusion.length, fusion.iterations)
        rows.append(_row(cell, "Improved A* (method 1)", ours_i, paper_improved, improved.final.expanded))
        rows.append(_row(cell, "Fusion", ours_f, paper_fusion, fusion.plan.expanded))
        changes.append(
            (
                cell,
                percent(ours_f[0], ours_i[0]),
                percent(paper_fusion[0], paper_improved[0]),
                percent(ours_f[1], ours_i[1]),
                percent(paper_fusion[1], paper_improved[1]),
                percent(fusion.plan.expanded, improved.final.expanded),
            )
        )
        if obstacle_scenarios:
            scen, seeds = random_scenarios(grid, start, goal, obstacle_scenarios, max(2, size // 10), seed, config=config)
            moving = run_fusion_many(grid, start, goal, scen, config=config, seeds=seeds)
            reached = [r for r in moving if r.found]
            among[-1] = moving[0]
            rows.append(
                (
                    cell,
                    f"Fusion, moving obstacles (mean of {len(reached)}/{len(moving)} reached)",
                    _mean_finite([r.length for r in reached]),
                    None,
                    None,
                    _mean_finite([r.iterations for r in reached]),
                    None,
                    None,
                    fusion.plan.expanded,
                )
            )
            collided = sum(r.collisions for r in moving)
            if collided:
                remarks.append(f"{label}: {collided} collision(s) among the moving-obstacle scenarios")
        if not fusion.found:
            remarks.append(f"{label}: the static fusion flight ended with status {fusion.status}")
        if improved.fallback_used:
            remarks.append(f"{label}: method 1's five-direction search failed; its full neighbourhood was searched too")
    columns = (
        "Map size",
        "Algorithm",
        "Length (ours)",
        "Length (paper)",
        "Length Δ vs paper %",
        "Iterations (ours)",
        "Iterations (paper)",
        "Iterations Δ vs paper %",
        "A* expansions (ours)",
    )
    notes = (
        f"Maps: uavplan.maps.paper_2d(size, {kind!r}, seed={seed}), start (0, 0), goal (size-1, size-1); our own maps (the paper's are "
        "not published), so ours and the paper's columns compare different maps.",
        "Improved A*: method 1 (uavplan.methods.improved_2d): length of its B-spline trajectory; iterations = its A* expansions.",
        "Fusion: this method on the same static map (no moving obstacle): length of the flown trajectory; iterations = simulation "
        "steps of at most l = 0.2 (about length / 0.2, as the paper's fusion iterations are). A* expansions: of the fusion's own "
        "search f = g + w(n)(1 + r/R) h (like for like with method 1's expansions).",
        f"'Fusion, moving obstacles': {obstacle_scenarios} seeded scenarios of max(2, size // 10) obstacles (seed {seed}); "
        "means over the flights that reached the goal; beyond the paper.",
        "Δ vs paper: (ours - paper) / paper. The fusion-vs-improved changes are in their own table.",
        *remarks,
    )
    title = f"Table {number}: improved A* vs fusion on the {kind} maps"
    table = Table(title=title, columns=columns, rows=tuple(rows), notes=notes)
    change_table = Table(
        title=f"Table {number}, fusion vs improved A*: (fusion - improved) / improved in %",
        columns=(
            "Map size",
            "Length change % (ours)",
            "Length change % (paper)",
            "Iterations change % (ours)",
            "Iterations change % (paper)",
            "A* expansions change % (ours)",
        ),
        rows=tuple(changes),
        notes=("Negative = the fusion needs less. Iterations: fusion steps against method 1's expansions, as the paper's tables; "
               "A* expansions: the two searches like for like.",),
    )

    def figures(directory: Path) -> list[Path]:
        from ..plot import method2 as plot

        path = directory / f"table{number}_fusion_maps_{kind}.png"
        title = f"Table {number}: improved A* and fusion on the {kind} maps"
        plot.maps_figure(runs, title=title, moving=among if obstacle_scenarios else None).savefig(path, dpi=120)
        return [path]

    return Output(((f"table{number}", table), (f"table{number}_change", change_table)), (), figures), runs


def _row(label: Size, algorithm: str, ours: tuple, paper: tuple, expansions: int) -> tuple:
    return (
        label,
        algorithm,
        float(ours[0]),
        paper[0],
        percent(ours[0], paper[0]),
        int(ours[1]),
        paper[1],
        percent(ours[1], paper[1]),
        int(expansions),
    )


# --- Moving-obstacle studies ----------------------------------------------------------------

_SUMMARY = (
    "Success rate",
    "Collisions",
    "Mean min clearance to obstacles",
    "Min clearance to obstacles",
    "Min clearance to cells",
    "Mean time to goal / s",
    "Std time to goal / s",
    "Mean extra length %",
    "APF activations / run",
    "Escapes / run",
)


def _scenario_runs(
    scenarios: int, settings: Settings, sizes: Sequence[int], kinds: Sequence[str], variants: Mapping[str, FusionConfig]
) -> dict[tuple[int, str], dict[str, list[tuple[FusionResult, float]]]]:
    """Every paper map's seeded scenarios flown with every config of ``variants``, one map per
    task on ``settings.executor``; each result comes with the length of that map's flight
    without obstacles (same config)."""
    if isinstance(scenarios, bool) or not isinstance(scenarios, numbers.Integral) or scenarios < 1:
        raise ValueError(f"scenarios: expected a positive integer, got {scenarios!r}")
    keys = [(size, kind) for kind in kinds for size in sizes]
    tasks = [(size, kind, scenarios, settings.seed, dict(variants)) for size, kind in keys]
    return dict(zip(keys, run_all(_map_flights, tasks, settings, "method 2 scenarios", unit="maps")))


def _map_flights(
    size: int, kind: str, scenarios: int, seed: int, variants: Mapping[str, FusionConfig]
) -> dict[str, list[tuple[FusionResult, float]]]:
    """One map's scenarios flown with every config (run in a worker; plain arguments); ``seed``
    draws the map and its scenarios."""
    grid, start, goal = paper_2d(size, kind, seed=seed)
    base = next(iter(variants.values()))
    scen, seeds = random_scenarios(grid, start, goal, scenarios, max(2, size // 10), seed, config=base)
    per = {}
    for label, config in variants.items():
        static = run_fusion(grid, start, goal, config=config).length
        results = run_fusion_many(grid, start, goal, scen, config=config, seeds=seeds)
        per[label] = [(r, static) for r in results]
    return per


def _extra(run: tuple[FusionResult, float]) -> float:
    """Extra length (%) of a reached flight over the same map's flight without obstacles."""
    r, static = run
    return 100.0 * (r.length - static) / static if r.found and static > 0 else math.nan


def _mean_finite(values: Sequence[float]) -> float:
    finite = [v for v in values if math.isfinite(v)]
    return float(np.mean(finite)) if finite else math.nan


def _summary(runs: Sequence[tuple[FusionResult, float]]) -> tuple:
    results = [r for r, _ in runs]
    n = len(results)
    times = [r.time_to_goal for r in results if r.found]
    return (
        n,
        int(np.mean([len(r.obstacles) for r in results])) if n else 0,
        sum(r.found for r in results) / n if n else math.nan,
        sum(r.collisions for r in results),
        _mean_finite([r.min_clearance_moving for r in results]),
        float(min((r.min_clearance_moving for r in results), default=math.nan)),
        float(min((r.min_clearance_cells for r in results), default=math.nan)),
        _mean_finite(times),
        float(np.std(times, ddof=1)) if len(times) > 1 else math.nan,
        _mean_finite([_extra(run) for run in runs]),
        float(np.mean([r.apf_activations for r in results])) if n else math.nan,
        float(np.mean([r.escapes for r in results])) if n else math.nan,
    )


def _scenario_notes(scenarios: int, seed: int, config: FusionConfig) -> tuple[str, ...]:
    return (
        f"Maps: the eight paper maps (uavplan.maps.paper_2d, seed {seed}); {scenarios} scenarios per map of max(2, size // 10) moving "
        f"obstacles from uavplan.methods.fusion.random_scenarios (seed {seed}): discs of radius 0.4-0.8 at 0.2-0.6 cells/s crossing the "
        "optimised path, alternately bouncing (constant velocity, reflected at the map border, flying over blocks) and looping "
        "(3-4 waypoints around a path point, in free space).",
        f"UAV: {config.speed:g} cells/s, step {config.step:g}, at most {_budget(config)} iterations; time to goal in seconds "
        "(an iteration lasts step / speed).",
        "Collisions: (iteration, obstacle) pairs closer than the radius, plus iterations touching a blocked cell. Clearance: "
        "distance from the UAV to a moving disc's surface (min over the flight), to blocked squares for cells. Extra length: "
        "flown length against the same map's flight without obstacles, reached flights only.",
    )


def _budget(config: FusionConfig) -> str:
    if config.max_iterations is None:
        return "max(1000, ceil(5 L / step)) (automatic, L: the optimised path's length)"
    return str(config.max_iterations)


# --- Reports --------------------------------------------------------------------------------


def _scenarios(settings: Settings, full: int) -> int:
    return 2 if settings.quick else full


def _report_comparison(number: int, settings: Settings) -> Output:
    kind, paper = ("simple", PAPER_TABLE6) if number == 6 else ("complex", PAPER_TABLE7)
    return _comparison(number, kind, paper, _scenarios(settings, 20), PAPER_CONFIG, settings.seed)[0]


def _report_claims(settings: Settings, cache: dict) -> Output:
    table, decided = _claims(PAPER_CONFIG, settings.seed, settings)
    return Output((("fusion_claims", table),), decided)


def _report_statistics(settings: Settings, cache: dict) -> Output:
    table, decided = _statistics(settings, _scenarios(settings, 30), PAPER_SIZES, PAPER_KINDS, PAPER_CONFIG)
    return Output((("fusion_statistics", table),), decided)


def _report_apf(settings: Settings, cache: dict) -> Output:
    table = apf_comparison(scenarios=_scenarios(settings, 30), seed=settings.seed, executor=settings.executor, progress=settings.progress)
    return Output((("apf_comparison", table),))


#: Method 2's reports for ``uavplan reproduce``: Tables 4-7, the claims, the statistics and the field comparison.
REPORTS = (
    Report("4", "Table 4: the fusion's steps", 2, lambda s, c: Output((("table4", table4()),))),
    Report("5", "Table 5: the fusion's parameters", 2, lambda s, c: Output((("table5", table5()),))),
    Report("6", "Table 6: improved A* vs fusion, simple maps", 2, lambda s, c: _report_comparison(6, s)),
    Report("7", "Table 7: improved A* vs fusion, complex maps", 2, lambda s, c: _report_comparison(7, s)),
    Report("claims", "The claims of Tables 6 and 7", 2, _report_claims),
    Report("fusion_stats", "The fusion among seeded moving obstacles", 2, _report_statistics),
    Report("apf", "Traditional vs improved potential field", 2, _report_apf),
)
