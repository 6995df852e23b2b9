#!/usr/bin/env python3
"""Time uavplan.theta_star (Theta* and Lazy Theta*) beside JPS and A* on the same queries, and
uavplan's 3D search beside tcod on random 96³ and 128³ maps (issue 24, item 2 and the 3D peer
target).

Cases, each side by side in one run with its ratios:
- open 3000² map (no obstacle), corner to corner and a generic direction: Theta* and Lazy
  Theta* against JPS (target: under 2 s);
- random 1024² map, 5 % blocked (peers.random_problem), corner to corner: Theta* / JPS
  (target: near JPS's time);
- a corridor one cell wide, 10⁴ to 10⁶ cells long, end to end: Theta*'s time per cell should
  stay flat (no quadratic blow-up);
- the Table 8 query on each of the paper's 500³ maps (uavplan.maps.paper_3d): Lazy Theta*,
  the first query on a fresh OccupancyGrid (its bit tables and brick counts built on the way)
  and a repeated one, beside A* (target: under 3 s each);
- random 96³ (no corner cutting) and 128³ (corner cutting) maps at 20 % (peers.random_problem,
  the maps of benchmarks/shortest_path.py), ``shortest_path(algorithm="auto")`` against tcod,
  prepared and one-shot (target: >= 30x tcod on 96³).

Every path found is checked: its segments pass ``uavplan.line_of_sight`` (any-angle) or
peers.check_path (grid paths), and costs agree between the planners that solve the same
problem. Times are the best of ``--repeats`` runs on the clock chosen by ``--clock``: ``thread``
(default) is the CPU time of the calling thread, which is where every timed search runs (uavplan
releases the interpreter but stays on the thread; tcod too), so that a shared, loaded machine
does not inflate it; ``wall`` is perf_counter. Results go to benchmarks/results/theta[-quick].
{json,md}.
"""

from __future__ import annotations

import argparse
import gc
import json
import sys
import time
from pathlib import Path
from typing import Any, Callable, Iterator

import numpy as np
import uavplan

sys.path.insert(0, str(Path(__file__).resolve().parent))
from peers import TcodPeer, check_path, random_problem, run_meta, to_json  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
SEED = 20240601
CLOCKS = {"thread": time.thread_time, "wall": time.perf_counter}


def best(run: Callable[[], Any], repeats: int, clock: Callable[[], float]) -> tuple[float, Any]:
    """(best seconds, last result) of `repeats` calls, garbage collection off while timed."""
    times, out = [], None
    for _ in range(repeats):
        gc.collect()
        gc.disable()
        try:
            t0 = clock()
            out = run()
            times.append(clock() - t0)
        finally:
            gc.enable()
    return min(times), out


def shown(row: dict, line: Callable[[dict], str]) -> dict:
    """`row`, printed as its table line."""
    print(line(row), flush=True)
    return row


def shown_all(line: Callable[[dict], str], rows: Iterator[dict]) -> list[dict]:
    return [shown(row, line) for row in rows]


def any_angle_valid(blocked: np.ndarray, r: Any, corner_cutting: bool = False) -> bool:
    p = np.asarray(r.path, dtype=float)
    return all(uavplan.line_of_sight(blocked, a, b, corner_cutting=corner_cutting) for a, b in zip(p[:-1], p[1:]))


def theta_rows(name: str, blocked: np.ndarray, start: tuple, goal: tuple, repeats: int, clock) -> dict:
    """Theta*, Lazy Theta*, JPS and A* on one prepared grid, one query."""
    grid = uavplan.OccupancyGrid(blocked)
    runs = {
        "theta_star": lambda: uavplan.theta_star(grid, start, goal),
        "lazy_theta_star": lambda: uavplan.theta_star(grid, start, goal, lazy=True),
        "jps": lambda: uavplan.shortest_path(grid, start, goal, algorithm="jps"),
        "astar": lambda: uavplan.astar(grid, start, goal),
    }
    row: dict[str, Any] = {"case": name, "shape": blocked.shape, "start": start, "goal": goal}
    for key, run in runs.items():
        first, r = best(run, 1, clock)
        s, r = best(run, repeats, clock)
        row[key] = {"first_s": first, "s": s, "expanded": r.expanded, "cost": r.cost, "found": r.found}
    for key in ("theta_star", "lazy_theta_star"):
        r = runs[key]()
        assert r.found and any_angle_valid(blocked, r), (name, key)
        assert r.cost <= row["astar"]["cost"] + 1e-9, (name, key, r.cost)
        row[f"{key}_over_jps"] = row[key]["s"] / row["jps"]["s"]
    assert abs(row["jps"]["cost"] - row["astar"]["cost"]) < 1e-9
    return shown(row, theta_line)


def theta_line(row: dict) -> str:
    t, lz, j, a = (row[k] for k in ("theta_star", "lazy_theta_star", "jps", "astar"))
    return (
        f"| {row['case']} | {ms(t['s'])} ({ms(t['first_s'])}) | {ms(lz['s'])} ({ms(lz['first_s'])}) "
        f"| {ms(j['s'])} | {ms(a['s'])} | {row['theta_star_over_jps']:.2f}× | {row['lazy_theta_star_over_jps']:.2f}× "
        f"| {t['expanded']:,} / {lz['expanded']:,} / {j['expanded']:,} | {t['cost']:.2f} / {a['cost']:.2f} |"
    )


THETA_HEADER = (
    "| case | Theta* ms (first) | Lazy Theta* ms (first) | JPS ms | A* ms | Theta* / JPS | Lazy / JPS "
    "| expanded Theta* / Lazy / JPS | cost any-angle / grid |\n|---|---|---|---|---|---|---|---|---|"
)


def corridor_rows(lengths: tuple[int, ...], clock) -> Iterator[dict]:
    for n in lengths:
        blocked = np.zeros((n, 1), bool)
        grid = uavplan.OccupancyGrid(blocked)
        s, r = best(lambda: uavplan.theta_star(grid, (0, 0), (n - 1, 0)), 1, clock)
        lz, rl = best(lambda: uavplan.theta_star(grid, (0, 0), (n - 1, 0), lazy=True), 1, clock)
        assert r.found and rl.found and np.asarray(r.path).tolist() == [[0, 0], [n - 1, 0]]
        row = {"cells": n, "theta_s": s, "lazy_s": lz, "theta_ns_per_cell": s / n * 1e9, "lazy_ns_per_cell": lz / n * 1e9}
        yield row


def corridor_line(row: dict) -> str:
    return (
        f"| {row['cells']:,} | {ms(row['theta_s'])} | {row['theta_ns_per_cell']:.0f} "
        f"| {ms(row['lazy_s'])} | {row['lazy_ns_per_cell']:.0f} |"
    )


CORRIDOR_HEADER = "| cells | Theta* ms | ns / cell | Lazy Theta* ms | ns / cell |\n|---:|---:|---:|---:|---:|"


def paper_rows(size: int, repeats: int, clock) -> Iterator[dict]:
    from uavplan.maps import paper_3d, paper_3d_queries

    q = paper_3d_queries(size)
    for k in (1, 2, 3):
        blocked = paper_3d(k, size=size)
        grid = uavplan.OccupancyGrid(blocked)
        first, r = best(lambda: uavplan.theta_star(grid, q.start, q.goal, lazy=True), 1, clock)
        again, _ = best(lambda: uavplan.theta_star(grid, q.start, q.goal, lazy=True), repeats, clock)
        astar_s, a = best(lambda: uavplan.astar(grid, q.start, q.goal), 1, clock)
        assert r.found and any_angle_valid(blocked, r) and r.cost <= a.cost + 1e-9, (k, r.cost, a.cost)
        row = {
            "map": k,
            "size": size,
            "start": q.start,
            "goal": q.goal,
            "lazy_first_s": first,
            "lazy_repeated_s": again,
            "astar_s": astar_s,
            "expanded": r.expanded,
            "expanded_astar": a.expanded,
            "cost": r.cost,
            "cost_astar": a.cost,
        }
        yield row


def paper_line(row: dict) -> str:
    return (
        f"| {row['map']} | {row['size']}³ | {row['start']} → {row['goal']} | {ms(row['lazy_first_s'])} "
        f"| {ms(row['lazy_repeated_s'])} | {ms(row['astar_s'])} | {row['expanded']:,} / {row['expanded_astar']:,} "
        f"| {row['cost']:.2f} / {row['cost_astar']:.2f} |"
    )


PAPER_HEADER = (
    "| map | size | query | Lazy Theta* ms, first | repeated | A* ms | expanded Lazy / A* | cost Lazy / A* |\n"
    "|---|---|---|---:|---:|---:|---:|---:|"
)


def tcod_rows(sizes: tuple[tuple[int, bool], ...], repeats: int, clock) -> Iterator[dict]:
    tcod = TcodPeer()
    for size, cc in sizes:
        p = random_problem(size, 0.2, 3, SEED)
        (q,) = p.queries
        grid = uavplan.OccupancyGrid(p.blocked)
        ours = lambda g: uavplan.shortest_path(g, q.start, q.goal, corner_cutting=cc)  # noqa: E731
        ours(grid)
        prepared, r = best(lambda: ours(grid), repeats, clock)
        oneshot, _ = best(lambda: ours(p.blocked), repeats, clock)
        graph = tcod.prepare(p.blocked, cc)
        tcod.solve(graph, q, cc)
        tcod_prepared, run = best(lambda: tcod.solve(graph, q, cc), repeats, clock)
        tcod_oneshot, _ = best(lambda: tcod.solve(tcod.prepare(p.blocked, cc), q, cc), repeats, clock)
        problem, cost = check_path(run.path, p.blocked, q, cc)
        ours_problem, _ = check_path(r.path, p.blocked, q, cc)
        assert problem is None and ours_problem is None and abs(cost - r.cost) < 1e-6, (problem, cost, r.cost)
        row = {
            "map": p.name,
            "rule": "corner-cutting" if cc else "no-corner-cutting",
            "algorithm": r.algorithm,
            "prepared_s": prepared,
            "oneshot_s": oneshot,
            "tcod_prepared_s": tcod_prepared,
            "tcod_oneshot_s": tcod_oneshot,
            "ratio_prepared": tcod_prepared / prepared,
            "ratio_oneshot": tcod_oneshot / oneshot,
            "expanded": r.expanded,
            "cost": r.cost,
        }
        yield row


def tcod_line(row: dict) -> str:
    return (
        f"| {row['map']} | {row['rule']} | {row['algorithm']} | {ms(row['prepared_s'])} / {ms(row['oneshot_s'])} "
        f"| {ms(row['tcod_prepared_s'])} / {ms(row['tcod_oneshot_s'])} | {row['ratio_prepared']:.1f}× "
        f"| {row['ratio_oneshot']:.1f}× | {row['expanded']:,} | {row['cost']:.2f} |"
    )


TCOD_HEADER = (
    "| map | rule | ran | uavplan ms (prepared / one-shot) | tcod ms | tcod / uavplan, prepared | one-shot "
    "| expanded | cost |\n|---|---|---|---|---|---|---|---|---|"
)


def ms(s: float) -> str:
    return f"{s * 1e3:.3g}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="small sizes (a minute)")
    ap.add_argument("--clock", choices=sorted(CLOCKS), default="thread")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", type=Path, default=None, help="results path without suffix")
    args = ap.parse_args(argv)
    clock = CLOCKS[args.clock]
    open_n, rand_n = (600, 256) if args.quick else (3000, 1024)
    print(THETA_HEADER)
    theta = [
        theta_rows(f"open {open_n}² corner to corner", np.zeros((open_n, open_n), bool), (0, 0), (open_n - 1,) * 2, args.repeats, clock),
        theta_rows(f"open {open_n}² generic", np.zeros((open_n, open_n), bool), (3, 7), (open_n - 10, open_n * 2 // 5), args.repeats, clock),
    ]
    p = random_problem(rand_n, 0.05, 2, SEED)
    (q,) = p.queries
    theta.append(theta_rows(p.name, p.blocked, q.start, q.goal, args.repeats, clock))
    print("\n" + CORRIDOR_HEADER)
    corridor = shown_all(corridor_line, corridor_rows((10**4, 3 * 10**4) if args.quick else (10**4, 3 * 10**4, 10**5, 10**6), clock))
    print("\n" + PAPER_HEADER)
    paper = shown_all(paper_line, paper_rows(100 if args.quick else 500, args.repeats, clock))
    print("\n" + TCOD_HEADER)
    sizes = ((48, False), (64, True)) if args.quick else ((96, False), (128, True))
    tcod = shown_all(tcod_line, tcod_rows(sizes, max(args.repeats, 5), clock))
    summary = {
        "open_max_s": max(max(r["theta_star"]["first_s"], r["lazy_theta_star"]["first_s"]) for r in theta[:2]),
        "random_5pct_theta_over_jps": theta[2]["theta_star_over_jps"],
        "random_5pct_lazy_over_jps": theta[2]["lazy_theta_star_over_jps"],
        "corridor_ns_per_cell": {r["cells"]: round(r["theta_ns_per_cell"]) for r in corridor},
        "paper_lazy_first_max_s": max(r["lazy_first_s"] for r in paper),
        "paper_lazy_repeated_max_s": max(r["lazy_repeated_s"] for r in paper),
        "tcod_over_ours_prepared": {f"{r['map']} {r['rule']}": r["ratio_prepared"] for r in tcod},
        "tcod_over_ours_oneshot": {f"{r['map']} {r['rule']}": r["ratio_oneshot"] for r in tcod},
    }
    meta = {**run_meta("benchmarks/theta.py", argv), "clock": args.clock}
    out = args.out or RESULTS / ("theta-quick" if args.quick else "theta")
    out.parent.mkdir(parents=True, exist_ok=True)
    data = {"meta": meta, "summary": summary, "theta": theta, "corridor": corridor, "paper_3d": paper, "tcod_3d": tcod}
    Path(f"{out}.json").write_text(json.dumps(data, indent=1, default=to_json))
    md = [
        f"# Theta* and 3D benchmark\n\n`{meta['command']}` on {meta['cpu']} ({meta['machine']}), "
        f"{meta['date']}; clock: {args.clock} (best of {args.repeats}; 'first' is the first query on the grid)\n",
        "## Any-angle beside JPS and A*\n", THETA_HEADER, *map(theta_line, theta), "",
        "## A corridor one cell wide, end to end\n", CORRIDOR_HEADER, *map(corridor_line, corridor), "",
        "## Lazy Theta*, the Table 8 query on the paper's maps\n", PAPER_HEADER, *map(paper_line, paper), "",
        "## 3D against tcod (shortest_path, algorithm 'auto')\n", TCOD_HEADER, *map(tcod_line, tcod), "",
        "## Summary\n", "```", json.dumps(summary, indent=1, default=to_json), "```", "",
    ]
    Path(f"{out}.md").write_text("\n".join(md))
    print(json.dumps(summary, indent=1, default=to_json))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
