"""The paper's tables for method 1 (Tables 1-3), re-run on our maps beside the paper's values,
and two studies beyond the paper: statistics over seeded random maps, and an ablation.

Everything returns a :class:`Table` (plain tuples, no pandas). Times are noisy: every planner
is timed as the best of ``repeats`` (default 5) runs, and only relative changes are comparable
with the paper's MATLAB times. :func:`reproduce` backs ``uavplan reproduce``.
"""
from __future__ import annotations

import csv
import dataclasses
import math
import multiprocessing
import numbers
import os
import sys
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Optional, Union

import numpy as np

from .methods import (
    PAPER_DIRECTIONS,
    Improvements,
    MethodResult,
    goal_angle,
    improved_2d,
    kept_directions,
    traditional_2d,
)
from .paper_maps import paper_2d, random_2d

__all__ = [
    "ABLATION_STEPS",
    "PAPER_TABLE1",
    "PAPER_TABLE2",
    "PAPER_TABLE3",
    "REPORTS",
    "Table",
    "ablation",
    "best_of",
    "reproduce",
    "reproduce_tables",
    "statistics",
    "table1",
    "table2",
    "table3",
]

Cell = Union[str, int, float, bool, None]

# Paper, Table 1: each row's alpha interval [low, low + 45) (degrees clockwise from O2, modulo
# 360) and the five directions it keeps.
PAPER_TABLE1 = (
    (337.5, (1, 2, 3, 4, 5)),
    (22.5, (1, 2, 3, 5, 8)),
    (67.5, (2, 3, 5, 7, 8)),
    (112.5, (3, 5, 6, 7, 8)),
    (157.5, (4, 5, 6, 7, 8)),
    (202.5, (1, 4, 6, 7, 8)),
    (247.5, (1, 2, 4, 6, 7)),
    (292.5, (1, 2, 3, 4, 6)),
)

# Paper, Tables 2 (simple maps) and 3 (complex maps): per map size, (time / s, path length / m,
# turning angle / deg, expanded nodes) of the traditional and of the improved A*. The paper's
# "Improved" rows lack their map-size cell, so their values sit one column to the left; they
# are read here as time, length, turning angle, expanded.
PAPER_TABLE2 = (
    (20, (0.007, 28.627, 495.0, 175), (0.006, 28.200, 153.021, 90)),
    (30, (0.025, 42.770, 360.0, 277), (0.017, 42.409, 160.130, 152)),
    (40, (0.080, 57.498, 315.0, 481), (0.079, 56.343, 140.578, 219)),
    (50, (0.093, 71.054, 315.0, 542), (0.081, 70.596, 238.966, 305)),
)
PAPER_TABLE3 = (
    (20, (0.023, 28.627, 450.0, 131), (0.021, 28.169, 314.882, 65)),
    (30, (0.033, 44.514, 540.0, 237), (0.028, 43.355, 504.144, 115)),
    (40, (0.043, 58.563, 540.0, 367), (0.039, 57.497, 479.251, 173)),
    (50, (0.054, 71.538, 495.0, 450), (0.048, 71.421, 490.224, 227)),
)

# The ablation adds method 1's improvements one at a time, in the paper's order.
ABLATION_STEPS = (
    ("Baseline: traditional A*", Improvements(False, False, False, False, False)),
    ("+ obstacle factor 1 - ln P", Improvements(True, False, False, False, False)),
    ("+ dynamic weight w(n)", Improvements(True, True, False, False, False)),
    ("+ five directions", Improvements(True, True, True, False, False)),
    ("+ Floyd pruning", Improvements(True, True, True, True, False)),
    ("+ B-spline (full method 1)", Improvements(True, True, True, True, True)),
)

# Names :func:`reproduce` accepts, in report order.
REPORTS = ("1", "2", "3", "stats", "ablation")

_METRICS = ("Time / s", "Length", "Turning / deg", "Expanded")
_CLAIMS = ("Share faster", "Share fewer expanded", "Share shorter", "Share less turning", "Share faster search")
# Where each claim's metric sits in a planner's per-map tuple from _measure_map (time, length,
# turning, expanded, fallback used, search time), in _CLAIMS order.
_CLAIM_FIELDS = (0, 3, 1, 2, 5)


@dataclass(frozen=True)
class Table:
    """A result table: ``columns`` names, ``rows`` of cells (str, int, float, bool or None for
    blank), a ``title`` and ``notes`` (what was measured and how)."""

    title: str
    columns: tuple[str, ...]
    rows: tuple[tuple[Cell, ...], ...]
    notes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        for i, row in enumerate(self.rows):
            if len(row) != len(self.columns):
                raise ValueError(f"rows[{i}]: has {len(row)} cells, expected {len(self.columns)} (one per column)")

    def column(self, name: str) -> tuple[Cell, ...]:
        """The cells of the column called ``name``."""
        try:
            index = self.columns.index(name)
        except ValueError:
            raise KeyError(f"name: no column {name!r}; columns: {', '.join(self.columns)}") from None
        return tuple(row[index] for row in self.rows)

    def to_markdown(self) -> str:
        """The table in GitHub markdown: the title in bold, the table, the notes as a list."""
        lines = [f"**{self.title}**", "", _markdown_row(self.columns), _markdown_row(["---"] * len(self.columns))]
        lines += [_markdown_row([_format(cell) for cell in row]) for row in self.rows]
        if self.notes:
            lines += [""] + [f"- {note}" for note in self.notes]
        return "\n".join(lines)

    def to_csv(self, path: Union[str, os.PathLike]) -> Path:
        """Writes the columns and rows (full float precision, blank cells empty) to ``path``."""
        path = Path(path)
        with path.open("w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow(self.columns)
            writer.writerows(["" if cell is None else cell for cell in row] for row in self.rows)
        return path


def best_of(
    method: Callable[..., MethodResult], grid: Any, start: Sequence[int], goal: Sequence[int], *, repeats: int = 5, **options: Any
) -> MethodResult:
    """Runs ``method(grid, start, goal, **options)`` ``repeats`` times and returns the run with
    the smallest final planning time (the runs differ in nothing else: the planners are
    deterministic)."""
    if isinstance(repeats, bool) or not isinstance(repeats, numbers.Integral) or repeats < 1:
        raise ValueError(f"repeats: expected a positive integer, got {repeats!r}")
    runs = [method(grid, start, goal, **options) for _ in range(repeats)]
    return min(runs, key=lambda run: run.final.time_s)


def table1() -> Table:
    """Table 1 as the search implements it. Each row's kept directions are measured through the
    search (:func:`uavplan.methods.kept_directions`) for goals at the row's centre angle and at
    the integer offsets nearest to both ends of its interval, and compared with the paper's."""
    rows = []
    for low, paper_kept in PAPER_TABLE1:
        probes = _row_probes(low)
        measured = {kept_directions(offset) for offset in probes}
        kept = measured.pop() if len(measured) == 1 else None
        rows.append(
            (
                _interval(low),
                _directions(kept) if kept else "differs within the row",
                _directions(_complement(kept)) if kept else "",
                _directions(paper_kept),
                _directions(_complement(paper_kept)),
                ", ".join(f"{goal_angle(offset):.1f}" for offset in probes),
                kept == paper_kept,
            )
        )
    return Table(
        title="Table 1: directions kept by the five-direction search, by goal angle alpha",
        columns=("Angle alpha", "Kept (ours)", "Discarded (ours)", "Kept (paper)", "Discarded (paper)", "Probed alpha / deg", "Matches paper"),
        rows=tuple(rows),
        notes=(
            "alpha: clockwise from O2 (+y) to the goal direction. O1..O8 = "
            + ", ".join(f"O{i} {d}" for i, d in enumerate(PAPER_DIRECTIONS, 1))
            + " (x right, y up).",
            "Kept directions measured through the search: for each direction, a grid where it is the start's only free neighbour, "
            "two expansions of the strict five-direction search; kept = that neighbour was generated.",
            "Goals on integer cells never fall exactly on a row boundary (tan 22.5 deg is irrational), so the half-open intervals never matter.",
        ),
    )


def table2(*, repeats: int = 5) -> Table:
    """Table 2: traditional against improved A* on the four simple maps."""
    return _comparison(2, "simple", PAPER_TABLE2, repeats)[0]


def table3(*, repeats: int = 5) -> Table:
    """Table 3: traditional against improved A* on the four complex maps."""
    return _comparison(3, "complex", PAPER_TABLE3, repeats)[0]


def statistics(
    sizes: Sequence[int] = (20, 30, 40, 50),
    densities: Sequence[float] = (0.15, 0.25, 0.35),
    maps_per_cell: int = 30,
    seed: int = 0,
    executor: Optional[Executor] = None,
    progress: bool = True,
    *,
    repeats: int = 5,
) -> Table:
    """Beyond the paper: traditional and improved A* on ``maps_per_cell`` seeded random maps
    (:func:`uavplan.paper_maps.random_2d`) for every size and density. Per cell (and over all
    maps): mean +- std of each metric, the share of maps where the five-direction fallback ran,
    and on the improved rows the share of maps on which each of the paper's claims holds
    (improved strictly faster, fewer expansions, shorter, less turning than traditional; and
    faster counting the search alone).

    Maps run through ``executor`` (any ``concurrent.futures.Executor``, e.g. a Dask
    ``Client.get_executor()``; default a local process pool); ``progress`` writes a progress bar
    to stderr.
    """
    configs = ("Traditional", "Improved")
    cells = _sweep("statistics", sizes, densities, maps_per_cell, seed, executor, progress, repeats)
    rows = []
    groups = [((size, density), cells[size, density]) for size in sizes for density in densities]
    groups.append((("all", "all"), [m for per_map in cells.values() for m in per_map]))
    for (size, density), maps in groups:
        values = np.array(maps, dtype=float)  # (maps, planners, fields of _measure_map)
        for index, label in enumerate(configs):
            shares: tuple[Cell, ...] = (None,) * len(_CLAIMS)
            if label == "Improved":
                shares = tuple(float(np.mean(values[:, 1, k] < values[:, 0, k])) for k in _CLAIM_FIELDS)
            rows.append(
                (size, density, label, len(maps), *_summaries(values[:, index]), float(np.mean(values[:, index, 4])), *shares)
            )
    return Table(
        title="Statistics: traditional vs improved A* on seeded random block maps",
        columns=("Map size", "Density", "Algorithm", "Maps", *_METRICS, "Fallback share", *_CLAIMS),
        rows=tuple(rows),
        notes=_sweep_notes(sizes, densities, maps_per_cell, seed, repeats)
        + (
            "Shares: fraction of maps on which the improved planner is strictly better than the traditional one on that metric "
            "(the paper's claims: less time, fewer expanded nodes, shorter path, less turning). 'Share faster search' compares "
            "the search times alone (without pruning and smoothing) of the same best runs.",
        ),
    )


def ablation(
    sizes: Sequence[int] = (20, 30, 40, 50),
    densities: Sequence[float] = (0.15, 0.25, 0.35),
    maps_per_cell: int = 30,
    seed: int = 0,
    executor: Optional[Executor] = None,
    progress: bool = True,
    *,
    repeats: int = 5,
) -> Table:
    """Beyond the paper: method 1's improvements added one at a time (:data:`ABLATION_STEPS`) on
    the same maps as :func:`statistics` with the same arguments. Mean +- std of each metric over
    all maps, the fallback share, and each mean's change against the baseline's mean."""
    cells = _sweep("ablation", sizes, densities, maps_per_cell, seed, executor, progress, repeats)
    values = np.array([m for per_map in cells.values() for m in per_map], dtype=float)
    baseline = values[:, 0, :4].mean(axis=0)
    rows = []
    for index, (label, _) in enumerate(ABLATION_STEPS):
        change = 100.0 * (values[:, index, :4].mean(axis=0) - baseline) / baseline
        rows.append(
            (label, len(values), *_summaries(values[:, index]), float(np.mean(values[:, index, 4])), *map(float, change))
        )
    return Table(
        title="Ablation: method 1's improvements added one at a time",
        columns=("Configuration", "Maps", *_METRICS, "Fallback share", "Δ time %", "Δ length %", "Δ turning %", "Δ expanded %"),
        rows=tuple(rows),
        notes=_sweep_notes(sizes, densities, maps_per_cell, seed, repeats)
        + (
            "Each configuration's metrics are those of its final path (raw grid path until pruning is added). "
            "Δ: change of the mean over all maps against the baseline's mean, in %.",
        ),
    )


def reproduce(tables: Iterable[Union[str, int]] = ("all",), out: Optional[Union[str, os.PathLike]] = None, progress: bool = True) -> str:
    """Every requested report of the three methods as markdown, in the order given: the paper's
    table numbers 1 to 11 (str or int), the beyond-the-paper reports of each method (method 1:
    "stats", "ablation"; method 2 and 3: see their modules' ``REPORTS``), or "all" (Tables 1-11,
    then every beyond-the-paper report). With ``out`` (a directory) each method also writes its
    CSV files and PNG figures there. Backs ``uavplan reproduce``.
    """
    if out is not None:
        _require_matplotlib()
    hooks = _report_hooks()
    requested = [tables] if isinstance(tables, (str, int)) else list(tables)
    names: list[str] = []
    for item in requested:
        name = str(item).strip().lower()
        expanded = [n for group, _ in hooks for n in group if n.isdigit()] if name == "all" else [name]
        if name == "all":
            expanded += [n for group, _ in hooks for n in group if not n.isdigit()]
        for n in expanded:
            if not any(n in group for group, _ in hooks):
                accepted = ", ".join(["all"] + [n for group, _ in hooks for n in group])
                raise ValueError(f"tables: unknown report {item!r}; accepted: {accepted}")
            if n not in names:
                names.append(n)
    if not names:
        raise ValueError("tables: no report requested; accepted: all, or table numbers 1-11")
    # Consecutive reports of one method go to its hook together, so that it can share its runs
    # between them (Tables 8 and 9 come from one set of 3D runs).
    batches: list[tuple[Callable[..., str], list[str]]] = []
    for name in names:
        hook = next(h for group, h in hooks if name in group)
        if batches and batches[-1][0] is hook:
            batches[-1][1].append(name)
        else:
            batches.append((hook, [name]))
    parts = [hook(batch, out=out, progress=progress).strip() for hook, batch in batches]
    return "\n\n".join(parts) + "\n"


def _require_matplotlib() -> None:
    """Figures need matplotlib, which is an extra: say so before any work is done."""
    try:
        import matplotlib  # noqa: F401
    except ModuleNotFoundError:
        raise ModuleNotFoundError(
            "out: writing figures needs matplotlib; install it with pip install 'uavplan[plot]', "
            "or leave out the output directory"
        ) from None


def _report_hooks() -> list[tuple[tuple[str, ...], Callable[..., str]]]:
    """(report names, hook) of each method; methods 2 and 3 are imported only when asked for."""
    from . import fusion_experiments, terrain_experiments

    return [
        (REPORTS, reproduce_tables),
        (fusion_experiments.REPORTS, fusion_experiments.reproduce_tables),
        (terrain_experiments.REPORTS, terrain_experiments.reproduce_tables),
    ]


def reproduce_tables(tables: Iterable[Union[str, int]], out: Optional[Union[str, os.PathLike]] = None, progress: bool = True) -> str:
    """The requested method-1 reports as markdown: table numbers "1", "2", "3" (or ints), "stats"
    (:func:`statistics` with its defaults) and "ablation" (:func:`ablation` with its defaults),
    in the order given. With ``out`` (a directory, created if missing) also writes one CSV per
    report (``table1.csv`` .. ``table3.csv``, ``statistics.csv``, ``ablation.csv``) and the
    figures: ``table1_five_directions.png`` (Table 1's rule), ``table2_maps_simple.png`` and
    ``table3_maps_complex.png`` (every map with its raw, pruned and B-spline paths).
    """
    names = report_names(tables)
    directory = report_directory(out)
    parts = []
    for name in names:
        runs: Sequence[tuple[str, Any, MethodResult, MethodResult]] = ()
        if name == "1":
            table, stem = table1(), "table1"
        elif name == "2":
            table, runs = _comparison(2, "simple", PAPER_TABLE2, 5)
            stem = "table2"
        elif name == "3":
            table, runs = _comparison(3, "complex", PAPER_TABLE3, 5)
            stem = "table3"
        elif name == "stats":
            table, stem = statistics(progress=progress), "statistics"
        else:
            table, stem = ablation(progress=progress), "ablation"
        parts.append(table.to_markdown())
        if directory is not None:
            table.to_csv(directory / f"{stem}.csv")
            _write_figures(directory, name, runs)
    return "\n\n".join(parts) + "\n"


# --- Tables 2 and 3 -------------------------------------------------------------------------


def _comparison(
    number: int, kind: str, paper: tuple, repeats: int
) -> tuple[Table, list[tuple[str, np.ndarray, MethodResult, MethodResult]]]:
    """Table ``number`` on the ``kind`` maps, and the runs behind it (for figures)."""
    rows: list[tuple[Cell, ...]] = []
    runs = []
    remarks = []
    for size, paper_traditional, paper_improved in paper:
        grid, start, goal = paper_2d(size, kind)
        traditional = best_of(traditional_2d, grid, start, goal, repeats=repeats)
        improved = best_of(improved_2d, grid, start, goal, repeats=repeats)
        label = f"{size}×{size}"
        runs.append((f"{label} {kind}", grid, improved, traditional))
        ours_t, ours_i = _values(traditional), _values(improved)
        rows.append(_paper_row(label, "Traditional", ours_t, paper_traditional))
        rows.append(_paper_row(label, "Improved", ours_i, paper_improved))
        change = []
        for ours_a, ours_b, paper_a, paper_b in zip(ours_t, ours_i, paper_traditional, paper_improved):
            change += [_percent(ours_b, ours_a), _percent(paper_b, paper_a), None]
        rows.append((label, "Improved vs traditional %", *change))
        if improved.fallback_used:
            remarks.append(f"{label}: the five-direction search failed; the full neighbourhood was searched too")
        if improved.smooth is not None and (improved.smooth.repairs or improved.smooth.fallback):
            remarks.append(
                f"{label}: B-spline needed {improved.smooth.repairs} collision repair(s)"
                + ("; it fell back to the pruned polyline" if improved.smooth.fallback else "")
            )
    columns = ["Map size", "Algorithm"]
    for metric in _METRICS:
        columns += [f"{metric} (ours)", f"{metric} (paper)", f"{metric} Δ vs paper %"]
    notes = (
        f"Maps: uavplan.paper_maps.paper_2d(size, {kind!r}), start (0, 0), goal (size-1, size-1); our own maps "
        "(the paper's are not published), so the columns compare different maps.",
        "Traditional: A* with f = g + h (Euclidean h), 8 neighbours, no corner cutting; its metrics are those of the raw grid path. "
        "Improved: f = g + w(n)(1 - ln P) h with the five-direction rule (full-neighbourhood fallback), then improved Floyd "
        "pruning and a cubic B-spline; its metrics are those of the final trajectory, its expanded nodes those of its search.",
        f"Time: best of {repeats} runs; the search time measured inside Rust, plus (improved) the wall-clock time of pruning and "
        "smoothing. The paper's times are MATLAB 2022a on an i5-8265U: compare relative changes only.",
        "Δ vs paper: (ours - paper) / paper. 'Improved vs traditional %' rows: (improved - traditional) / traditional, "
        "ours in the '(ours)' columns, the paper's in the '(paper)' columns.",
        *remarks,
    )
    title = f"Table {number}: traditional vs improved A* on the {kind} maps"
    return Table(title=title, columns=tuple(columns), rows=tuple(rows), notes=notes), runs


def _values(result: MethodResult) -> tuple[float, float, float, int]:
    final = result.final
    return (final.time_s, final.length, final.turning_angle_deg, final.expanded)


def _paper_row(label: str, algorithm: str, ours: Sequence[float], paper: Sequence[float]) -> tuple[Cell, ...]:
    cells: list[Cell] = [label, algorithm]
    for mine, theirs in zip(ours, paper):
        cells += [mine, theirs, _percent(mine, theirs)]
    return tuple(cells)


def _percent(value: float, reference: float) -> float:
    return 100.0 * (value - reference) / reference if reference else math.nan


# --- Table 1 --------------------------------------------------------------------------------


def _row_probes(low: float) -> tuple[tuple[int, int], ...]:
    """Goal offsets (max |component| in 2..12) at the start, the centre and the end of the
    alpha interval [low, low + 45): the smallest and the largest angle inside it, and the
    shortest offset on its centre line."""
    inside = []
    for dx in range(-12, 13):
        for dy in range(-12, 13):
            if max(abs(dx), abs(dy)) >= 2:
                position = (goal_angle((dx, dy)) - low) % 360.0
                if position < 45.0:
                    inside.append((position, dx * dx + dy * dy, (dx, dy)))
    first, last = min(inside)[2], max(inside)[2]
    centre = min((norm, offset) for position, norm, offset in inside if position == 22.5)[1]
    return (first, centre, last)


def _interval(low: float) -> str:
    high = low + 45.0
    if high > 360.0:
        return f"[{low:g}°, 360°) ∪ [0°, {high - 360.0:g}°)"
    return f"[{low:g}°, {high:g}°)"


def _directions(numbers: Sequence[int]) -> str:
    return ",".join(f"O{n}" for n in numbers)


def _complement(kept: Sequence[int]) -> tuple[int, ...]:
    return tuple(n for n in range(1, 9) if n not in kept)


# --- Sweeps over random maps ----------------------------------------------------------------


def _study(study: str) -> tuple[tuple[Callable[..., MethodResult], dict], ...]:
    """The planners (function, keywords) a sweep compares, in column order."""
    if study == "statistics":
        return ((traditional_2d, {}), (improved_2d, {}))
    return tuple((improved_2d, dataclasses.asdict(step)) for _, step in ABLATION_STEPS)


def _measure_map(study: str, size: int, density: float, map_seed: int, repeats: int) -> tuple[tuple[float, ...], ...]:
    """One map of a sweep (run in a worker; plain arguments and results): per planner (time,
    length, turning, expanded, fallback used, search time)."""
    grid, start, goal = random_2d(size, density, map_seed)
    out = []
    for method, options in _study(study):
        best = best_of(method, grid, start, goal, repeats=repeats, **options)
        final = best.final
        out.append(
            (final.time_s, final.length, final.turning_angle_deg, float(final.expanded), float(final.fallback_used), best.search.elapsed_s)
        )
    return tuple(out)


def _map_seed(seed: int, size: int, density: float, index: int) -> int:
    """Seed of map ``index`` of a sweep cell: independent streams per (seed, size, density, index)."""
    entropy = [seed, size, int(round(density * 1_000_000)), index]
    return int(np.random.SeedSequence(entropy).generate_state(1)[0])


def _sweep(
    study: str,
    sizes: Sequence[int],
    densities: Sequence[float],
    maps_per_cell: int,
    seed: int,
    executor: Optional[Executor],
    progress: bool,
    repeats: int,
) -> dict[tuple[int, float], list[tuple[tuple[float, ...], ...]]]:
    """Runs every map of the sweep through ``executor``; results per (size, density) in map order."""
    _check_sweep(sizes, densities, maps_per_cell, seed, repeats)
    tasks = [
        (size, density, index, _map_seed(seed, size, density, index))
        for size in sizes
        for density in densities
        for index in range(maps_per_cell)
    ]
    own = executor is None
    if own:
        workers = max(1, min(len(tasks), os.cpu_count() or 1))
        executor = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
    results: dict[tuple[int, float, int], tuple] = {}
    try:
        futures = {
            executor.submit(_measure_map, study, size, density, map_seed, repeats): (size, density, index)
            for size, density, index, map_seed in tasks
        }
        bar = _Progress(study, len(futures), enabled=progress)
        for future in as_completed(futures):
            results[futures[future]] = future.result()
            bar.advance()
        bar.close()
    finally:
        if own:
            executor.shutdown(cancel_futures=True)
    return {
        (size, density): [results[size, density, index] for index in range(maps_per_cell)]
        for size in sizes
        for density in densities
    }


def _check_sweep(sizes: Sequence[int], densities: Sequence[float], maps_per_cell: int, seed: int, repeats: int) -> None:
    if not sizes or any(isinstance(s, bool) or not isinstance(s, numbers.Integral) or s < 4 for s in sizes):
        raise ValueError(f"sizes: expected a non-empty sequence of integers >= 4, got {sizes!r}")
    if not densities or any(isinstance(d, bool) or not isinstance(d, numbers.Real) or not 0 <= d <= 0.5 for d in densities):
        raise ValueError(f"densities: expected a non-empty sequence of numbers in [0, 0.5], got {densities!r}")
    if isinstance(maps_per_cell, bool) or not isinstance(maps_per_cell, numbers.Integral) or maps_per_cell < 1:
        raise ValueError(f"maps_per_cell: expected a positive integer, got {maps_per_cell!r}")
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ValueError(f"seed: expected a non-negative integer, got {seed!r}")
    if isinstance(repeats, bool) or not isinstance(repeats, numbers.Integral) or repeats < 1:
        raise ValueError(f"repeats: expected a positive integer, got {repeats!r}")


def _sweep_notes(sizes: Sequence[int], densities: Sequence[float], maps_per_cell: int, seed: int, repeats: int) -> tuple[str, ...]:
    return (
        f"Maps: uavplan.paper_maps.random_2d, sizes {', '.join(map(str, sizes))}, block densities "
        f"{', '.join(f'{d:g}' for d in densities)}, {maps_per_cell} maps per size and density, seed {seed}; "
        "start (0, 0), goal (size-1, size-1).",
        f"Time: best of {repeats} runs per planner and map (Rust search time plus wall-clock pruning and smoothing); "
        "maps run in parallel, so times carry the noise of a shared machine.",
        "Cells: mean ± sample standard deviation over the maps.",
    )


def _summaries(values: np.ndarray) -> tuple[str, ...]:
    """'mean ± std' of the four metrics of one planner over maps (rows of ``values``)."""
    std = values[:, :4].std(axis=0, ddof=1) if len(values) > 1 else np.zeros(4)
    return tuple(f"{_format(float(m))} ± {_format(float(s))}" for m, s in zip(values[:, :4].mean(axis=0), std))


class _Progress:
    """A one-line progress bar on stderr (no dependency); silent when not ``enabled``."""

    def __init__(self, label: str, total: int, enabled: bool) -> None:
        self.label, self.total, self.enabled = label, total, enabled
        self.done, self.started = 0, time.perf_counter()
        self._draw()

    def advance(self) -> None:
        self.done += 1
        self._draw()

    def close(self) -> None:
        if self.enabled:
            sys.stderr.write("\n")
            sys.stderr.flush()

    def _draw(self) -> None:
        if not self.enabled:
            return
        filled = int(30 * self.done / self.total) if self.total else 30
        elapsed = time.perf_counter() - self.started
        sys.stderr.write(f"\r{self.label}: [{'#' * filled}{'.' * (30 - filled)}] {self.done}/{self.total} maps, {elapsed:.1f} s")
        sys.stderr.flush()


# --- Reports --------------------------------------------------------------------------------


def report_names(tables: Iterable[Union[str, int]], accepted: Sequence[str] = REPORTS, method: str = "method-1") -> list[str]:
    """The distinct report names in ``tables`` (str or int, in order), each one of ``accepted``."""
    if isinstance(tables, (str, int)):
        tables = [tables]
    names: list[str] = []
    for item in tables:
        name = str(item).strip().lower()
        if name not in accepted:
            raise ValueError(f"tables: unknown {method} report {item!r}; accepted: {', '.join(accepted)}")
        if name not in names:
            names.append(name)
    if not names:
        raise ValueError(f"tables: no report requested; accepted: {', '.join(accepted)}")
    return names


def report_directory(out: Optional[Union[str, os.PathLike]]) -> Optional[Path]:
    """``out`` as a directory, created if missing (None stays None)."""
    directory = None if out is None else Path(out)
    if directory is not None:
        if directory.exists() and not directory.is_dir():
            raise ValueError(f"out: {directory} exists and is not a directory")
        directory.mkdir(parents=True, exist_ok=True)
    return directory


def _write_figures(directory: Path, name: str, runs: Sequence[tuple[str, Any, MethodResult, MethodResult]]) -> None:
    from . import plot

    if name == "1":
        plot.five_directions_figure().savefig(directory / "table1_five_directions.png", dpi=120)
    elif name in ("2", "3"):
        kind = "simple" if name == "2" else "complex"
        figure = plot.maps_figure(runs, title=f"Table {name}: the {kind} maps")
        figure.savefig(directory / f"table{name}_maps_{kind}.png", dpi=120)


# --- Formatting -----------------------------------------------------------------------------


def _format(cell: Cell) -> str:
    if cell is None:
        return ""
    if isinstance(cell, bool):
        return "yes" if cell else "no"
    if isinstance(cell, numbers.Integral):
        return str(cell)
    if isinstance(cell, numbers.Real):
        value = float(cell)
        if math.isnan(value):
            return "–"
        if value == 0.0 or abs(value) >= 0.01:
            return f"{value + 0.0:.3f}"
        return f"{value:.3g}"
    return str(cell)


def _markdown_row(cells: Sequence[str]) -> str:
    return "| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |"
