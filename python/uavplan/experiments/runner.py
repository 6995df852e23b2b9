"""The runner behind ``uavplan reproduce``: every report of the three methods, each printed and
written as soon as it is computed; a failing report is named and the others still run; reports
that need data a user may not have are skipped with the reason and the way to enable them.

With an output directory, each report's CSV files and figures go there as it finishes, and
``summary.md`` (every table printed, with its verdict lines and times) and ``claims.json`` (every
claim decided, with its figures, and the run's record) are rewritten after every report, so that
nothing computed is lost if a later report fails or the run is interrupted.
"""
from __future__ import annotations

import json
import math
import os
import platform
import time
import traceback
from collections.abc import Iterable
from concurrent.futures import Executor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Literal, Optional, Union

from . import baselines, flights, method1, method2, method3, risk, unknown
from .claims import Claim, stability, stability_markdown
from .table import Report, Settings, report_directory

__all__ = ["GROUPS", "REPORTS", "ReportRun", "Reproduction", "reproduce", "reproduce_seeds"]

# Every report, in the order "all" runs them: the paper's tables 1-11 first, then the studies
# beyond the paper, method by method, then the baselines beyond the paper's comparisons.
_ALL = method1.REPORTS + method2.REPORTS + method3.REPORTS
#: Every report of ``uavplan reproduce``, in the order ``"all"`` runs them: Tables 1-11, then the
#: studies beyond the paper, then the baselines, then the risk trade-off, the flights and the
#: flight into the unknown.
REPORTS: tuple[Report, ...] = (
    tuple(r for r in _ALL if r.name.isdigit())
    + tuple(r for r in _ALL if not r.name.isdigit())
    + baselines.REPORTS
    + risk.REPORTS
    + flights.REPORTS
    + unknown.REPORTS
)
#: Names that request several reports at once (``--tables baselines``).
GROUPS: dict[str, tuple[str, ...]] = {"baselines": tuple(r.name for r in baselines.REPORTS)}


@dataclass(frozen=True)
class ReportRun:
    """How one report of a :func:`reproduce` run went.

    Attributes
    ----------
    name, title : str
        The report's.
    status : {"done", "skipped", "failed"}
        "skipped": ``message`` says why and how to enable it; "failed": ``message`` holds the
        error.
    seconds : float
        Its wall time.
    markdown : str
        Its tables and verdict lines.
    claims : tuple of Claim
        The claims it decided.
    files : tuple of str
        The files it wrote.
    message : str
        Why it was skipped, or its error.

    Examples
    --------
    >>> from uavplan.experiments import reproduce
    >>> run = reproduce(["1", "4"], quick=True, progress=False)
    >>> [(r.name, r.status) for r in run.reports]
    [('1', 'done'), ('4', 'done')]
    """

    name: str
    title: str
    status: Literal["done", "skipped", "failed"]
    seconds: float
    markdown: str = ""
    claims: tuple[Claim, ...] = ()
    files: tuple[str, ...] = ()
    message: str = ""


@dataclass(frozen=True)
class Reproduction:
    """Everything one run of :func:`reproduce` produced; ``str()`` of it is the markdown.

    Attributes
    ----------
    reports : tuple of ReportRun
        In :data:`REPORTS` order.
    settings : Settings
        How the run ran.
    seconds : float
        Its wall time.

    Examples
    --------
    >>> from uavplan.experiments import reproduce
    >>> run = reproduce(["1", "4"], quick=True, progress=False)
    >>> run.ok, run.failed, run.skipped
    (True, (), ())
    >>> str(run).startswith("**Table 1")
    True
    """

    reports: tuple[ReportRun, ...]
    settings: Settings = field(repr=False)
    seconds: float

    @property
    def markdown(self) -> str:
        """Every report's markdown, in order."""
        return "\n\n".join(r.markdown for r in self.reports if r.markdown) + "\n"

    @property
    def claims(self) -> tuple[Claim, ...]:
        """Every claim the reports decided."""
        return tuple(c for r in self.reports for c in r.claims)

    @property
    def failed(self) -> tuple[ReportRun, ...]:
        """The reports that raised."""
        return tuple(r for r in self.reports if r.status == "failed")

    @property
    def skipped(self) -> tuple[ReportRun, ...]:
        """The reports that could not run here."""
        return tuple(r for r in self.reports if r.status == "skipped")

    @property
    def ok(self) -> bool:
        """Whether no report failed."""
        return not self.failed

    def __str__(self) -> str:
        return self.markdown

    def record(self, command: str = "uavplan reproduce") -> dict[str, Any]:
        """The ``claims.json`` record of the run.

        The run (command, seed, quick, machine, times), each claim with its verdict and
        figures, and what was skipped or failed.

        Parameters
        ----------
        command : str, default "uavplan reproduce"
            The command recorded.

        Returns
        -------
        dict
            JSON values.

        Examples
        --------
        >>> from uavplan.experiments import reproduce
        >>> run = reproduce(["1", "4"], quick=True, progress=False)
        >>> sorted(run.record())
        ['claims', 'failed', 'quick', 'run', 'seed', 'skipped', 'uavplan']
        """
        return {
            "uavplan": _version(),
            "seed": self.settings.seed,
            "quick": self.settings.quick,
            "run": {
                "command": command,
                "seconds": round(self.seconds, 1),
                "machine": machine(),
                "report_seconds": {r.name: round(r.seconds, 1) for r in self.reports},
            },
            "claims": [c.to_json() for c in self.claims],
            "skipped": [{"report": r.name, "reason": r.message} for r in self.skipped],
            "failed": [{"report": r.name, "error": r.message.strip().splitlines()[-1]} for r in self.failed],
        }


def reproduce(
    tables: Iterable[Union[str, int]] = ("all",),
    out: Optional[Union[str, os.PathLike]] = None,
    *,
    quick: bool = False,
    seed: int = 0,
    executor: Optional[Executor] = None,
    progress: bool = True,
    movingai: Optional[Union[str, os.PathLike]] = None,
    echo: Optional[Callable[[str], None]] = None,
    command: str = "uavplan reproduce",
) -> Reproduction:
    """Run the requested reports of the paper's reproduction; backs ``uavplan reproduce``.

    Reports run in :data:`REPORTS` order. A report that raises is recorded as failed (and
    echoed with its error) and the remaining reports still run.

    Parameters
    ----------
    tables : iterable of str or int, default ("all",)
        Table numbers 1-11, report names of :data:`REPORTS`, groups of :data:`GROUPS` (such as
        "baselines"), or "all".
    out : str or os.PathLike, optional
        A directory (created if missing): every report's CSV files and PNG figures are written
        there as it finishes, with ``summary.md`` and ``claims.json`` (needs matplotlib).
    quick : bool, default False
        See :class:`Settings`.
    seed : int, default 0
        See :class:`Settings`.
    executor : concurrent.futures.Executor, optional
        See :class:`Settings`.
    progress : bool, default True
        See :class:`Settings`.
    movingai : str or os.PathLike, optional
        See :class:`Settings`.
    echo : callable, optional
        Receives each report's markdown (or its skip or failure line) as soon as it is known.
    command : str, default "uavplan reproduce"
        Recorded in ``claims.json``.

    Returns
    -------
    Reproduction
        Every report's outcome.

    Raises
    ------
    ValueError
        If a table or report name is unknown, or ``out`` is not a directory.
    ModuleNotFoundError
        Without scipy, or if ``out`` is given without matplotlib (before any work).

    Examples
    --------
    >>> from uavplan.experiments import reproduce
    >>> lines = []
    >>> run = reproduce([1], quick=True, progress=False, echo=lines.append)
    >>> run.reports[0].status, lines[0].startswith("**Table 1")
    ('done', True)
    """
    settings = Settings(quick=quick, seed=seed, executor=executor, progress=progress, movingai=None if movingai is None else Path(movingai))
    chosen = _select(tables)
    _require_scipy()
    if out is not None:
        _require_matplotlib()
    directory = report_directory(out)
    say = echo or (lambda text: None)
    cache: dict = {}
    done: list[ReportRun] = []
    started = time.perf_counter()
    for report in chosen:
        run = _run(report, settings, cache, directory)
        done.append(run)
        say(run.markdown if run.status == "done" else _line(run))
        if directory is not None:
            _write_summary(directory, Reproduction(tuple(done), settings, time.perf_counter() - started), command)
    result = Reproduction(tuple(done), settings, time.perf_counter() - started)
    if directory is not None:
        _write_summary(directory, result, command)
    return result


def reproduce_seeds(
    tables: Iterable[Union[str, int]] = ("all",),
    out: Optional[Union[str, os.PathLike]] = None,
    *,
    seeds: Iterable[int] = (0, 1, 2),
    quick: bool = False,
    executor: Optional[Executor] = None,
    progress: bool = True,
    movingai: Optional[Union[str, os.PathLike]] = None,
    echo: Optional[Callable[[str], None]] = None,
    command: str = "uavplan reproduce --seeds 0,1,2",
) -> tuple[dict[str, Any], tuple[Reproduction, ...]]:
    """The requested reports once per seed, and every claim's verdict per seed; backs
    ``uavplan reproduce --seeds``.

    Each seed's run is that of :func:`reproduce` with that seed (its sweeps on ``executor``,
    Dask included), without tables or figures; with ``out``, its record goes to
    ``claims-seed<N>.json`` and the verdicts to ``stability.json`` and ``stability.md``
    (:func:`~uavplan.experiments.claims.stability`). ``claims.json`` in ``out`` is left alone.

    Parameters
    ----------
    tables : iterable of str or int, default ("all",)
        As for :func:`reproduce`.
    out : str or os.PathLike, optional
        A directory (created if missing).
    seeds : iterable of int, default (0, 1, 2)
        The seeds, at least one, no repeats.
    quick, executor, progress, movingai
        As for :func:`reproduce`.
    echo : callable, optional
        Receives one line per seed's run when it ends.
    command : str, default "uavplan reproduce --seeds 0,1,2"
        Recorded in ``stability.json``.

    Returns
    -------
    stability : dict
        The ``stability.json`` record.
    runs : tuple of Reproduction
        One per seed, in order.

    Raises
    ------
    ValueError
        If ``seeds`` is empty or repeats one, or as :func:`reproduce`.

    Examples
    --------
    >>> from uavplan.experiments import reproduce_seeds
    >>> record, runs = reproduce_seeds(["1"], seeds=(0, 1), quick=True, progress=False)
    >>> record["seeds"], record["claims"][0]["verdicts"], record["claims"][0]["stable"]
    ([0, 1], {'0': 'holds', '1': 'holds'}, True)
    """
    chosen = [int(seed) for seed in seeds]
    if not chosen or len(set(chosen)) != len(chosen):
        raise ValueError(f"seeds: expected at least one seed and no repeats, got {chosen}")
    _select(tables)
    directory = report_directory(out)
    say = echo or (lambda text: None)
    runs = []
    for seed in chosen:
        run = reproduce(tables, quick=quick, seed=seed, executor=executor, progress=progress, movingai=movingai, command=command)
        runs.append(run)
        failed = f", failed: {', '.join(r.name for r in run.failed)}" if run.failed else ""
        say(f"Seed {seed}: {len(run.reports)} reports, {len(run.claims)} claims in {run.seconds:.0f} s{failed}.")
        if directory is not None:
            _write_json(directory / f"claims-seed{seed}.json", run.record(f"{command} (seed {seed})"))
    record = stability({run.settings.seed: _plain(run.record(command)) for run in runs}, command=command)
    if directory is not None:
        _write_json(directory / "stability.json", record)
        (directory / "stability.md").write_text(stability_markdown(record), encoding="utf-8")
    return record, tuple(runs)


def machine() -> str:
    """The machine a run was recorded on, in a few words: cores, processor, OS, Python.

    Returns
    -------
    str
        E.g. "2 cores (Intel(R) Xeon(R) Processor), Linux x86_64, Python 3.11.7".

    Examples
    --------
    >>> from uavplan.experiments.runner import machine
    >>> "Python" in machine()
    True
    """
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{os.cpu_count()} cores ({model}), {platform.system()} {platform.machine()}, Python {platform.python_version()}"


def _select(tables: Iterable[Union[str, int]]) -> list[Report]:
    requested = [tables] if isinstance(tables, (str, int)) else list(tables)
    names = {r.name for r in REPORTS}
    wanted: set[str] = set()
    for item in requested:
        name = str(item).strip().lower()
        if name == "all":
            wanted |= names
        elif name in GROUPS:
            wanted |= set(GROUPS[name])
        elif name in names:
            wanted.add(name)
        else:
            accepted = ", ".join(["all", *GROUPS] + [r.name for r in REPORTS])
            raise ValueError(f"tables: unknown report {item!r}; accepted: {accepted}")
    if not wanted:
        raise ValueError(f"tables: no report requested; accepted: all, {', '.join(r.name for r in REPORTS)}")
    return [r for r in REPORTS if r.name in wanted]


def _run(report: Report, settings: Settings, cache: dict, directory: Optional[Path]) -> ReportRun:
    clock = time.perf_counter()
    missing = report.missing(settings)
    if missing is not None:
        return ReportRun(report.name, report.title, "skipped", 0.0, message=missing)
    try:
        output = report.run(settings, cache)
        files: list[str] = []
        if directory is not None:
            for stem, table in output.tables:
                files.append(table.to_csv(directory / f"{stem}.csv").name)
            if output.figures is not None:
                files += [p.name for p in output.figures(directory)]
    except Exception:  # noqa: BLE001 - any failure of one report is recorded and the run goes on
        return ReportRun(report.name, report.title, "failed", time.perf_counter() - clock, message=traceback.format_exc())
    seconds = time.perf_counter() - clock
    parts = [table.to_markdown() for _, table in output.tables]
    if output.claims:
        parts.append("\n".join(c.line() for c in output.claims))
    parts.append(f"_Report {report.name}: {seconds:.1f} s._")
    return ReportRun(report.name, report.title, "done", seconds, "\n\n".join(parts), tuple(output.claims), tuple(files))


def _line(run: ReportRun) -> str:
    if run.status == "skipped":
        return f"_Report {run.name} ({run.title}) skipped: {run.message}._"
    error = run.message.strip().splitlines()[-1] if run.message.strip() else "unknown error"
    return f"_Report {run.name} ({run.title}) FAILED after {run.seconds:.1f} s: {error}_"


def _write_summary(directory: Path, result: Reproduction, command: str) -> None:
    settings = result.settings
    lines = [
        "# uavplan reproduce: results",
        "",
        f"Command: `{command}`; seed {settings.seed}{', quick' if settings.quick else ''}; "
        f"{result.seconds:.0f} s on {machine()}.",
        "",
    ]
    for run in result.reports:
        lines += [run.markdown if run.status == "done" else _line(run), ""]
    lines += ["## Report times", "", "| Report | Status | Time / s |", "|---|---|---|"]
    lines += [f"| {r.name} | {r.status} | {r.seconds:.1f} |" for r in result.reports]
    (directory / "summary.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    _write_json(directory / "claims.json", result.record(command))


def _write_json(path: Path, record: Any) -> None:
    path.write_text(json.dumps(_plain(record), indent=2, allow_nan=False) + "\n", encoding="utf-8")


def _plain(value: Any) -> Any:
    """``value`` as plain JSON: NumPy numbers as Python numbers, NaN and infinities as null."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _require_matplotlib() -> None:
    """Figures need matplotlib, which is an extra: say so before any work is done."""
    try:
        import matplotlib  # noqa: F401
    except ModuleNotFoundError:
        raise ModuleNotFoundError(
            "out: writing figures needs matplotlib; install it with pip install 'uavplan[reproduce]', "
            "or leave out the output directory"
        ) from None


def _require_scipy() -> None:
    """The claims' statistics need scipy.stats, which is an extra: say so before any work is done."""
    try:
        import scipy.stats  # noqa: F401
    except ModuleNotFoundError:
        raise ModuleNotFoundError(
            "reproduce: the claims' paired statistics need scipy; install it with pip install 'uavplan[reproduce]'"
        ) from None


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("uavplan")
    except PackageNotFoundError:
        return "unknown"
