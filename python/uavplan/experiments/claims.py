"""The paper's claims and their verdicts on our maps.

A **comparative** claim (method A is better than B on a metric) is decided from paired
statistics on the same cases (maps, scenarios, seeds; :func:`compare`, :mod:`.paired`): it
**holds** when the 95% interval of the median paired difference lies on the claimed side (and
reaches the paper's stated size where the paper states one), **does not hold** when the interval
lies on the other side (or short of that size), and is **inconclusive** otherwise, the case
counts still in its summary. A **rule** claim (true on every case, such as Table 1's directions
for every goal angle) is decided by counting (:func:`decide`): it **holds** when it is true on
every case, **holds partly** when on some, and **does not hold** when on none.
Every verdict carries the figures behind it, and ``uavplan reproduce`` writes them all to
``claims.json``; the README's claim table is rendered from that file (:func:`claims_markdown`).
"""
from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Literal, Optional, Union

__all__ = [
    "DECIDED",
    "VERDICTS",
    "Claim",
    "Verdict",
    "claims_markdown",
    "compare",
    "decide",
    "load_claims",
    "run_times_line",
    "stability",
    "stability_line",
    "stability_markdown",
    "verdict",
]

#: A claim's verdict: ``"holds"``, ``"holds partly"`` (rule claims), ``"inconclusive"``
#: (comparative claims) or ``"does not hold"``.
Verdict = Literal["holds", "holds partly", "inconclusive", "does not hold"]
#: The values of :data:`Verdict`, strongest first.
VERDICTS: tuple[Verdict, ...] = ("holds", "holds partly", "inconclusive", "does not hold")
#: The verdicts that decide a claim one way or the other.
DECIDED: tuple[Verdict, ...] = ("holds", "does not hold")


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims, decided on our maps.

    Attributes
    ----------
    id : str
        Stable across runs (e.g. "m1.stats.fewer_expanded").
    report : str
        The report that decided it.
    statement : str
        The claim in the paper's words (shortened).
    paper : str
        The paper's own figure.
    verdict : {"holds", "holds partly", "inconclusive", "does not hold"}
        One of :data:`VERDICTS`.
    summary : str
        The verdict's reason in a few words ("on 3 of 4 maps (not 50×50)").
    figures : mapping
        The numbers behind it (JSON values).
    headline : bool
        Shown in the README's table.

    Examples
    --------
    >>> from uavplan.experiments.claims import decide
    >>> c = decide("demo", "2", "A is shorter", "Table 2", {"20": True, "30": False})
    >>> c.verdict, c.summary
    ('holds partly', 'on 1 of 2 maps (not 30)')
    >>> c.line()
    '- Claim: A is shorter: **holds partly**: on 1 of 2 maps (not 30) (paper: Table 2)'
    """

    id: str
    report: str
    statement: str
    paper: str
    verdict: Verdict
    summary: str
    figures: Mapping[str, Any] = field(default_factory=dict)
    headline: bool = False

    def line(self) -> str:
        """The one verdict line printed under the report's table.

        Returns
        -------
        str
            A markdown list item.

        Examples
        --------
        >>> from uavplan.experiments import Claim
        >>> Claim("x", "1", "It holds", "Table 1", "holds", "on 8 of 8 rows").line()
        '- Claim: It holds: **holds**: on 8 of 8 rows (paper: Table 1)'
        """
        return f"- Claim: {self.statement}: **{self.verdict}**: {self.summary} (paper: {self.paper})"

    def to_json(self) -> dict[str, Any]:
        """The claim as a JSON object (its fields), as ``claims.json`` holds it.

        Returns
        -------
        dict
            Field name -> value.

        Examples
        --------
        >>> from uavplan.experiments import Claim
        >>> Claim("x", "1", "It holds", "Table 1", "holds", "on 8 of 8 rows").to_json()["verdict"]
        'holds'
        """
        return asdict(self)


def verdict(successes: int, cases: int, *, reaches_paper: bool = True) -> Verdict:
    """The verdict of a claim true on ``successes`` of ``cases``.

    Parameters
    ----------
    successes : int
        Cases the claim is true on.
    cases : int
        Cases, >= 1.
    reaches_paper : bool, default True
        When the paper quotes a size, whether ours reaches it.

    Returns
    -------
    {"holds", "holds partly", "does not hold"}
        "holds" on all of them (and ``reaches_paper``), "does not hold" on none, else "holds
        partly".

    Raises
    ------
    ValueError
        Unless ``0 <= successes <= cases`` and ``cases >= 1``.

    Examples
    --------
    >>> from uavplan.experiments import verdict
    >>> verdict(3, 3), verdict(3, 3, reaches_paper=False), verdict(0, 3)
    ('holds', 'holds partly', 'does not hold')
    """
    if cases <= 0 or not 0 <= successes <= cases:
        raise ValueError(f"successes: expected 0 <= successes <= cases with cases >= 1, got {successes} of {cases}")
    if successes == 0:
        return "does not hold"
    if successes == cases and reaches_paper:
        return "holds"
    return "holds partly"


def decide(
    id: str,
    report: str,
    statement: str,
    paper: str,
    outcomes: Mapping[str, bool],
    *,
    unit: str = "maps",
    figures: Optional[Mapping[str, Any]] = None,
    reaches_paper: bool = True,
    detail: str = "",
    headline: bool = False,
) -> Claim:
    """A claim decided case by case.

    The summary counts the cases and names the exceptions when there are few.

    Parameters
    ----------
    id : str
        The claim's stable id.
    report : str
        The report deciding it.
    statement : str
        The claim in the paper's words.
    paper : str
        The paper's own figure.
    outcomes : mapping of str to bool
        Each case's label -> whether the claim is true on it.
    unit : str, default "maps"
        What a case is.
    figures : mapping, optional
        The numbers behind it (added to the case counts).
    reaches_paper : bool, default True
        As for :func:`verdict`.
    detail : str, default ""
        Appended to the summary.
    headline : bool, default False
        Shown in the README's table.

    Returns
    -------
    Claim
        The decided claim.

    Raises
    ------
    ValueError
        If ``outcomes`` is empty.

    Examples
    --------
    >>> from uavplan.experiments.claims import decide
    >>> decide("d", "3", "B", "Table 3", {"a": True, "b": True}, unit="rows").summary
    'on 2 of 2 rows'
    """
    if not outcomes:
        raise ValueError("outcomes: need at least one case")
    good = [label for label, ok in outcomes.items() if ok]
    bad = [label for label, ok in outcomes.items() if not ok]
    n = len(outcomes)
    summary = f"on {len(good)} of {n} {unit}"
    if bad and len(bad) <= 3 and len(good) > 0:
        summary += f" (not {', '.join(bad)})"
    elif good and len(good) <= 3 and bad:
        summary += f" ({', '.join(good)})"
    if detail:
        summary += f"; {detail}"
    all_figures = {"cases": n, "true_on": len(good), **({} if figures is None else dict(figures))}
    return Claim(id, report, statement, paper, verdict(len(good), n, reaches_paper=reaches_paper), summary, all_figures, headline)


def compare(
    id: str,
    report: str,
    statement: str,
    paper: str,
    cases: Mapping[str, tuple[float, float]],
    *,
    better: Literal["lower", "higher"] = "lower",
    unit: str = "maps",
    percent_of: Literal["theirs", "ours"] = "theirs",
    size: Optional[float] = None,
    best: Optional[float] = None,
    figures: Optional[Mapping[str, Any]] = None,
    detail: str = "",
    headline: bool = False,
) -> Claim:
    """A comparative claim, ours better than theirs on a metric, decided from paired statistics.

    The per-case relative changes ``100 (ours - theirs) / theirs`` (or ``/ ours``) decide it,
    or the differences ``ours - theirs`` in the metric's unit where a reference is not positive:
    their effect (the Hodges–Lehmann shift, or the median under the sign test), its 95% interval and the paired test of :func:`~uavplan.experiments.paired.paired`.
    The claim **holds** when the interval lies on the claimed side (beyond ``size`` where the
    paper states one; with ``best``, the best case must reach it too), **does not hold** when it
    lies on the other side or short of ``size`` (or the best case misses ``best``), and is
    **inconclusive** otherwise (also below 6 cases, where no 95% interval exists).

    Parameters
    ----------
    id, report, statement, paper : str
        As for :func:`decide`.
    cases : mapping of str to (float, float)
        Each case's label -> (ours, theirs) on the metric; a case without a finite value on
        both sides is left out (and counted in the summary).
    better : {"lower", "higher"}, default "lower"
        The side the claim says ours is on.
    unit : str, default "maps"
        What a case is.
    percent_of : {"theirs", "ours"}, default "theirs"
        The reference of the relative change (the paper's formula).
    size : float, optional
        The paper's stated size in % (a magnitude: "by 10.1%" is 10.1), required of the whole
        interval.
    best : float, optional
        The paper's "up to" size in %, required of the best case.
    figures : mapping, optional
        More numbers behind it.
    detail, headline : str, bool
        As for :func:`decide`.

    Returns
    -------
    Claim
        Its figures hold ``cases``, ``true_on`` (cases where ours is strictly better), ``n``,
        ``effect`` and ``ci`` (the metric's unit; the effect is the estimate the interval belongs
        to), ``median`` (the plain median difference), ``effect_pct``, ``ci_pct`` and
        ``median_pct`` (None where a reference is not positive), ``p_value``, ``test`` and
        ``decided_on``.

    Raises
    ------
    ValueError
        If ``cases`` is empty or ``better`` or ``percent_of`` is not one of the accepted values.

    Examples
    --------
    >>> from uavplan.experiments.claims import compare
    >>> lengths = {f"map {i}": (10.0 - 0.1 * (i % 3), 11.0 + 0.1 * (i % 4)) for i in range(12)}
    >>> c = compare("demo.shorter", "2", "A is shorter", "Table 2", lengths)
    >>> c.verdict, c.figures["n"], c.figures["test"]
    ('holds', 12, 'wilcoxon')
    >>> c.summary
    'better on 12 of 12 maps, shift -11.2% [-12, -10.4], p = 0.00049'
    """
    from .paired import paired

    if not cases:
        raise ValueError("cases: need at least one case")
    if better not in ("lower", "higher"):
        raise ValueError(f"better: expected 'lower' or 'higher', got {better!r}")
    if percent_of not in ("theirs", "ours"):
        raise ValueError(f"percent_of: expected 'theirs' or 'ours', got {percent_of!r}")
    ours = [float(a) for a, _ in cases.values()]
    theirs = [float(b) for _, b in cases.values()]
    in_unit = paired(ours, theirs)
    references = theirs if percent_of == "theirs" else ours
    usable = [(a, b, r) for a, b, r in zip(ours, theirs, references) if _finite(a, b, r)]
    relative = all(r > 0 for _, _, r in usable) and usable
    in_percent = paired([100.0 * (a - b) / r for a, b, r in usable], [0.0] * len(usable)) if relative else None
    decisive = in_percent if in_percent is not None else in_unit
    sign = -1.0 if better == "lower" else 1.0
    true_on = in_unit.lower if better == "lower" else in_unit.higher
    gains = [sign * 100.0 * (a - b) / r for a, b, r in usable] if relative else []
    verdict_, why = _paired_verdict(decisive, sign, size, best, max(gains, default=float("nan")))
    summary = f"better on {true_on} of {in_unit.n} {unit}"
    if in_unit.ties and in_unit.ties * 10 >= in_unit.n:
        summary += f", tied on {in_unit.ties}"
    missing = len(cases) - in_unit.n
    if missing:
        summary += f" ({missing} without a value)"
    if decisive.n:
        low, high = decisive.ci
        suffix = "%" if decisive is in_percent else ""
        estimate = "median" if decisive.test == "sign" else "shift"
        summary += f", {estimate} {_number(decisive.effect)}{suffix} [{_number(low)}, {_number(high)}], {_p(decisive.p_value)}"
        if decisive.test == "sign":
            summary += " (sign test)"
    if why:
        summary += f"; {why}"
    if detail:
        summary += f"; {detail}"
    all_figures = {
        "cases": len(cases),
        "true_on": true_on,
        "n": in_unit.n,
        "effect": in_unit.effect,
        "ci": list(in_unit.ci),
        "median": in_unit.median,
        "effect_pct": None if in_percent is None else in_percent.effect,
        "ci_pct": None if in_percent is None else list(in_percent.ci),
        "median_pct": None if in_percent is None else in_percent.median,
        "p_value": decisive.p_value,
        "test": decisive.test,
        "decided_on": "percent" if in_percent is not None else "unit",
        "better": better,
        **({} if size is None else {"paper_size_pct": size}),
        **({} if best is None else {"paper_best_pct": best}),
        **({} if figures is None else dict(figures)),
    }
    return Claim(id, report, statement, paper, verdict_, summary, all_figures, headline)


def _finite(*values: float) -> bool:
    return all(v == v and abs(v) != float("inf") for v in values)


def _paired_verdict(stats: Any, sign: float, size: Optional[float], best: Optional[float], best_gain: float) -> tuple[Verdict, str]:
    """The verdict from the interval, oriented so that the claimed side is positive."""
    if stats.n == 0:
        return "inconclusive", "no case with a value"
    low, high = sorted((sign * stats.ci[0], sign * stats.ci[1]))
    if not _finite(low, high):
        return "inconclusive", "too few cases for a 95% interval"
    if size is not None and high < size:
        return "does not hold", f"short of the paper's {size:g}%"
    if high <= 0.0:
        return "does not hold", ""
    if low > 0.0 and (size is None or low >= size):
        if best is not None and not best_gain >= best:
            return "does not hold", f"its best case ({_number(best_gain)}%) short of the paper's up to {best:g}%"
        return "holds", ""
    return "inconclusive", ""


def _number(value: float) -> str:
    """A figure of a summary: three significant digits, no exponent below a million."""
    if not _finite(value):
        return "inf" if value > 0 else "-inf" if value < 0 else "nan"
    if value == 0.0:
        return "0"
    if abs(value) >= 100.0:
        return f"{value:.0f}"
    return f"{value:.3g}"


def _p(p_value: float) -> str:
    if p_value < 1e-6:
        return "p < 1e-6"
    return f"p = {p_value:.2g}"


def load_claims(path: Union[str, os.PathLike]) -> dict[str, Any]:
    """Read a ``claims.json`` written by ``uavplan reproduce``.

    Parameters
    ----------
    path : str or os.PathLike
        The file.

    Returns
    -------
    dict
        The record: the run, every claim with its verdict and figures, what was skipped or
        failed.

    Raises
    ------
    OSError
        If the file cannot be read.
    ValueError
        If it is not JSON.

    Examples
    --------
    >>> from uavplan.experiments import load_claims
    >>> from uavplan.experiments.claims import VERDICTS
    >>> record = load_claims("docs/results/claims.json")
    >>> record["seed"], {c["verdict"] for c in record["claims"]} <= set(VERDICTS)
    (0, True)
    """
    return json.loads(Path(path).read_text(encoding="utf-8"))


def claims_markdown(
    record: Mapping[str, Any],
    *,
    headline_only: bool = True,
    reports: Optional[Sequence[str]] = None,
    stability: Optional[Mapping[str, Any]] = None,
) -> str:
    """The claim table of a ``claims.json`` record as markdown.

    The README's "The paper on our maps" table is exactly this, for the committed
    ``docs/results/claims.json`` (and the ``stability.json`` beside it); with ``reports``, its
    baselines table. Columns: the claim, its verdict, the cases it is true on out of those with a
    value, the effect (the Hodges–Lehmann shift, or the median under the sign test) with its 95%
    interval (comparative claims: in % where the claim was decided on relative changes) and, with ``stability``, the verdicts over the seeds.

    Parameters
    ----------
    record : mapping
        A record of :func:`load_claims`.
    headline_only : bool, default True
        Only the claims marked ``headline``.
    reports : sequence of str, optional
        Every claim decided by these reports instead (e.g. the baselines reports), headed as
        comparisons rather than the paper's claims; ``headline_only`` is then ignored.
    stability : mapping, optional
        A record of :func:`stability` (``stability.json``).

    Returns
    -------
    str
        Markdown: the table and the run's line.

    Examples
    --------
    >>> from uavplan.experiments import claims_markdown, load_claims
    >>> claims_markdown(load_claims("docs/results/claims.json")).splitlines()[0]
    "| Paper's claim | Verdict on our maps | Better on | Effect [95% CI] |"
    """
    claims: Sequence[Mapping[str, Any]] = record["claims"]
    seeds = {} if stability is None else {c["id"]: c for c in stability["claims"]}
    head = "| Comparison | Verdict on our maps | Better on | Effect [95% CI] |"
    if reports is not None:
        chosen = [c for c in claims if c["report"] in reports]
    else:
        chosen = [c for c in claims if c.get("headline") or not headline_only]
        head = head.replace("Comparison", "Paper's claim")
    if stability is not None:
        head += f" Seeds {', '.join(map(str, stability['seeds']))} |"
    lines = [head, "|---" * head.count(" |") + "|"]
    for c in chosen:
        name = c["statement"] if reports is not None else f"{c['statement']} ({c['paper']})"
        cells = [name, c["verdict"], _cases_cell(c["figures"]), _effect_cell(c["figures"])]
        if stability is not None:
            cells.append(_seeds_cell(seeds.get(c["id"])))
        lines.append("| " + " | ".join(cells) + " |")
    run = record.get("run", {})
    if run:
        lines += [
            "",
            f"Recorded run: `{run.get('command', 'uavplan reproduce')}` (seed {record.get('seed')}) took "
            f"{run.get('seconds', float('nan')):.0f} s on {run.get('machine', 'an unnamed machine')}.",
        ]
    if stability is not None:
        lines += ["", stability_line(stability)]
    return "\n".join(lines)


def _cases_cell(figures: Mapping[str, Any]) -> str:
    return f"{figures.get('true_on', '?')} of {figures.get('n', figures.get('cases', '?'))}"


def _effect_cell(figures: Mapping[str, Any]) -> str:
    """The effect and its interval, or "–" for a rule claim."""
    if "test" not in figures:
        return "–"
    percent = figures.get("decided_on") == "percent"
    effect, ci = (figures["effect_pct"], figures["ci_pct"]) if percent else (figures["effect"], figures["ci"])
    if effect is None:
        return "–"
    low = "-inf" if ci[0] is None else _number(ci[0])  # JSON holds an unbounded end as null
    high = "inf" if ci[1] is None else _number(ci[1])
    return f"{_number(effect)}{'%' if percent else ''} [{low}, {high}]"


def _seeds_cell(entry: Optional[Mapping[str, Any]]) -> str:
    if entry is None:
        return "not run"
    if entry["stable"]:
        return "stable"
    return " / ".join(entry["verdicts"].values())


def stability(records: Mapping[int, Mapping[str, Any]], *, command: str = "uavplan reproduce --seeds") -> dict[str, Any]:
    """Every claim's verdict on each seed's run, and whether it is stable.

    A claim is **stable** when it has the same verdict on every seed; it **changes** when some
    seed decides it ("holds" or "does not hold") and another gives it another verdict, and
    **flips** when one seed says "holds" and another "does not hold".

    Parameters
    ----------
    records : mapping of int to mapping
        Seed -> its ``claims.json`` record (:func:`load_claims`, ``Reproduction.record``).
    command : str, default "uavplan reproduce --seeds"
        Recorded.

    Returns
    -------
    dict
        ``seeds``, ``quick``, ``command``, ``claims`` (per claim: ``id``, ``report``,
        ``statement``, ``verdicts`` seed -> verdict, ``stable``, ``changes``, ``flips``) and the
        counts (``count``, ``stable``, ``changes``, ``flips``); the ``stability.json`` record.

    Raises
    ------
    ValueError
        Without records.

    Examples
    --------
    >>> from uavplan.experiments.claims import stability
    >>> run = lambda v: {"quick": True, "claims": [{"id": "a", "report": "2", "statement": "A", "verdict": v}]}
    >>> s = stability({0: run("holds"), 1: run("inconclusive")})
    >>> s["claims"][0]["verdicts"], s["claims"][0]["stable"], s["changes"], s["flips"]
    ({'0': 'holds', '1': 'inconclusive'}, False, 1, 0)
    """
    if not records:
        raise ValueError("records: need the record of at least one seed")
    seeds = sorted(records)
    per: dict[str, dict[str, Any]] = {}
    for seed in seeds:
        for claim in records[seed]["claims"]:
            entry = per.setdefault(claim["id"], {"id": claim["id"], "report": claim["report"], "statement": claim["statement"], "verdicts": {}})
            entry["verdicts"][str(seed)] = claim["verdict"]
    for entry in per.values():
        seen = [entry["verdicts"].get(str(seed), "not decided") for seed in seeds]
        entry["verdicts"] = dict(zip(map(str, seeds), seen))
        entry["stable"] = len(set(seen)) == 1
        entry["changes"] = not entry["stable"] and any(v in DECIDED for v in seen)
        entry["flips"] = {"holds", "does not hold"} <= set(seen)
    claims = list(per.values())
    return {
        "seeds": seeds,
        "quick": any(records[seed].get("quick") for seed in seeds),
        "command": command,
        "count": len(claims),
        "stable": sum(c["stable"] for c in claims),
        "changes": sum(c["changes"] for c in claims),
        "flips": sum(c["flips"] for c in claims),
        "claims": claims,
    }


def stability_line(record: Mapping[str, Any]) -> str:
    """One sentence on a :func:`stability` record: the seeds and the counts.

    Parameters
    ----------
    record : mapping
        What :func:`stability` returns.

    Returns
    -------
    str
        The sentence.

    Examples
    --------
    >>> from uavplan.experiments.claims import stability, stability_line
    >>> run = lambda v: {"quick": False, "claims": [{"id": "a", "report": "2", "statement": "A", "verdict": v}]}
    >>> stability_line(stability({0: run("holds"), 1: run("holds")}))
    'Seeds 0, 1 (`uavplan reproduce --seeds`): 1 of 1 claims stable; 0 decided verdicts change between seeds, 0 flip.'
    """
    seeds = ", ".join(map(str, record["seeds"]))
    return (
        f"Seeds {seeds} (`{record['command']}`): {record['stable']} of {record['count']} claims stable; "
        f"{record['changes']} decided verdicts change between seeds, {record['flips']} flip."
    )


def stability_markdown(record: Mapping[str, Any]) -> str:
    """``stability.md``: every claim's verdict per seed, the unstable ones first.

    Parameters
    ----------
    record : mapping
        What :func:`stability` returns.

    Returns
    -------
    str
        The page, in Markdown.

    Examples
    --------
    >>> from uavplan.experiments.claims import stability, stability_markdown
    >>> run = lambda v: {"quick": False, "claims": [{"id": "a", "report": "2", "statement": "A", "verdict": v}]}
    >>> print(stability_markdown(stability({0: run("holds"), 1: run("holds")})).splitlines()[4])
    | Claim | Report | Seed 0 | Seed 1 | Stable |
    """
    seeds = [str(s) for s in record["seeds"]]
    lines = [
        "# Seed stability of the claims",
        "",
        stability_line(record) + (" Quick runs." if record.get("quick") else ""),
        "",
        "| Claim | Report | " + " | ".join(f"Seed {s}" for s in seeds) + " | Stable |",
        "|---|---|" + "---|" * len(seeds) + "---|",
    ]
    ordered = sorted(record["claims"], key=lambda c: (c["stable"], not c["changes"]))
    for c in ordered:
        mark = "yes" if c["stable"] else "**no: a decided verdict changes**" if c["changes"] else "no"
        lines.append(f"| {c['statement']} (`{c['id']}`) | {c['report']} | " + " | ".join(c["verdicts"][s] for s in seeds) + f" | {mark} |")
    return "\n".join(lines) + "\n"


def run_times_line(full: Mapping[str, Any], quick: Mapping[str, Any]) -> str:
    """The README's set-up line: how long the main job took, in full and with ``--quick``.

    Read from two ``claims.json`` records (their ``run`` entries: command, seconds and machine),
    the committed full run and a quick one, so the README's times are the recorded ones.

    Parameters
    ----------
    full, quick : mapping
        Records of :func:`load_claims`: a full run and a ``--quick`` run.

    Returns
    -------
    str
        One line of Markdown.

    Raises
    ------
    ValueError
        If ``full`` is a quick run or ``quick`` is not.

    Examples
    --------
    >>> from uavplan.experiments.claims import run_times_line
    >>> run = lambda quick, s: {"quick": quick, "run": {"command": "uavplan reproduce", "seconds": s, "machine": "2 cores"}}
    >>> run_times_line(run(False, 2153.2), run(True, 305.1))
    'Recorded times: the full run 36 min (2153 s), `--quick` 5 min (305 s), on 2 cores.'
    """
    if full.get("quick") or not quick.get("quick"):
        raise ValueError("full, quick: expected a full run's record and a --quick run's record, in that order")
    times = [(r["run"]["seconds"], r["run"]["machine"]) for r in (full, quick)]
    machines = {m for _, m in times}
    where = f", on {times[0][1]}" if len(machines) == 1 else f" (full on {times[0][1]}, quick on {times[1][1]})"
    return (
        f"Recorded times: the full run {times[0][0] / 60:.0f} min ({times[0][0]:.0f} s), "
        f"`--quick` {times[1][0] / 60:.0f} min ({times[1][0]:.0f} s){where}."
    )
