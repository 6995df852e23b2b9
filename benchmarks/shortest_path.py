#!/usr/bin/env python3
"""Time uavplan.shortest_path (jump-point search) against its A* and the fastest peer of the
same move rule (tcod; with corner cutting also pyastar2d), prepared and one-shot.

Prepared: the grid (uavplan.OccupancyGrid, tcod's graph, pyastar2d's weights) is built once and
warmed by one query; the best of the repeated queries is reported. One-shot: one call from the
NumPy array, the peer's grid building included. Random maps (corner to corner) at 1024² and
2048² (and 4096² one-shot), 20 % and 30 % obstacles, both corner rules; the MovingAI 2D maps
(their longest scenarios), with the geometric mean of tcod's time over JPS's and JPS's
expansions against A*'s. Every path is checked (peers.check_path) and its cost compared with
the optimum. Targets (issue 11): >= 10x the fastest same-rule peer, prepared and one-shot, and
faster than pyastar2d's one-shot.

3D, in the same run: random 96³ (no corner cutting) and 128³ (corner cutting) maps at 20 % and
the MovingAI Warframe maps against tcod (peers.TcodPeer, prepared and one-shot; uavplan runs
``algorithm="auto"``, which is JPS without corner cutting and A* with it), target >= 30x tcod;
the optimal query between the Table 8 points on each of the paper's 500³ maps
(uavplan.maps.paper_3d), target < 1 s; and the wall time of ``shortest_path_many`` on 1 and on 2
threads (RAYON_NUM_THREADS in a child process each). Results go to
benchmarks/results/shortest_path[-quick].{json,md}.
"""

from __future__ import annotations

import argparse
import gc
import json
import math
import os
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Any, Callable

import numpy as np
import uavplan

sys.path.insert(0, str(Path(__file__).resolve().parent))
from peers import (  # noqa: E402
    CONVENTIONS,
    Config,
    PyAstar2dPeer,
    Query,
    TcodPeer,
    check_path,
    movingai_problems,
    random_problem,
    run_meta,
    to_json,
)

RESULTS = Path(__file__).resolve().parent / "results"


def best(run: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    """(best seconds, last result) of `repeats` calls, garbage collection off while timed."""
    times, out = [], None
    for _ in range(repeats):
        gc.collect()
        gc.disable()
        try:
            t0 = time.perf_counter()
            out = run()
            times.append(time.perf_counter() - t0)
        finally:
            gc.enable()
    return min(times), out


def peer_timing(peer: Any, blocked: np.ndarray, q: Query, cc: bool, repeats: int) -> dict:
    """A peer's prepared query time (its own timer, around the library call) and one-shot time
    (grid building + query), and its path's cost."""
    state = peer.prepare(blocked, cc)
    peer.solve(state, q, cc)
    runs = [peer.solve(state, q, cc) for _ in range(repeats)]
    prepared = min(r.seconds for r in runs)
    oneshot, run = best(lambda: peer.solve(peer.prepare(blocked, cc), q, cc), repeats)
    problem, cost = check_path(runs[-1].path, blocked, q, cc)
    return {"prepared_s": prepared, "oneshot_s": oneshot, "cost": cost, "invalid": problem}


def ours(blocked: np.ndarray, q: Query, cc: bool, algorithm: str, repeats: int) -> dict:
    grid = uavplan.OccupancyGrid(blocked)
    run = lambda g: uavplan.shortest_path(g, q.start, q.goal, corner_cutting=cc, algorithm=algorithm)  # noqa: E731
    run(grid)
    prepared, r = best(lambda: run(grid), repeats)
    oneshot, _ = best(lambda: run(blocked), repeats)
    problem, cost = check_path(r.path if r.found else None, blocked, q, cc)
    return {
        "prepared_s": prepared,
        "oneshot_s": oneshot,
        "cost": r.cost,
        "invalid": problem,
        "expanded": r.expanded,
        "algorithm": r.algorithm,
    }


def measure(
    name: str,
    blocked: np.ndarray,
    queries: tuple[Query, ...],
    cc: bool,
    peers: dict,
    repeats: int,
    algorithm: str = "jps",
    our_repeats: int | None = None,
) -> list[dict]:
    """Rows of one map: `algorithm` (in the "jps" column; 3D runs "auto", which is A* with
    corner cutting), our A*, and the peers, per query; ours timed `our_repeats` times (default
    `repeats`), the peers `repeats` times."""
    mine = our_repeats or repeats
    rows = []
    for q in queries:
        row = {"map": name, "shape": blocked.shape, "rule": CONVENTIONS[cc], "start": q.start, "goal": q.goal}
        row["published"] = q.published
        row["jps"] = ours(blocked, q, cc, algorithm, mine)
        row["astar"] = ours(blocked, q, cc, "astar", mine)
        assert abs(row["jps"]["cost"] - row["astar"]["cost"]) < 1e-9 and not row["jps"]["invalid"], row
        for pname, peer in peers.items():
            if pname == "pyastar2d" and not cc:
                continue  # it cannot forbid corner cutting (peers.py)
            row[pname] = peer_timing(peer, blocked, q, cc, repeats)
        same = [p for p in ("tcod", "pyastar2d") if p in row]
        fastest = min(same, key=lambda p: row[p]["prepared_s"])
        fastest_once = min(same, key=lambda p: row[p]["oneshot_s"])
        row["fastest_peer"] = {"prepared": fastest, "oneshot": fastest_once}
        row["ratio_prepared"] = row[fastest]["prepared_s"] / row["jps"]["prepared_s"]
        row["ratio_oneshot"] = row[fastest_once]["oneshot_s"] / row["jps"]["oneshot_s"]
        row["ratio_tcod_prepared"] = row["tcod"]["prepared_s"] / row["jps"]["prepared_s"]
        row["jps_over_astar_prepared"] = row["astar"]["prepared_s"] / row["jps"]["prepared_s"]
        rows.append(row)
        print(line(row), flush=True)
    return rows


def ms(s: float) -> str:
    return f"{s * 1e3:.3g}"


def line(row: dict) -> str:
    py = row.get("pyastar2d")
    ran = "" if row["jps"]["algorithm"] == "jps" else f" ({row['jps']['algorithm']})"
    return (
        f"| {row['map']} | {row['rule']} | {ms(row['jps']['prepared_s'])} / {ms(row['jps']['oneshot_s'])}{ran} "
        f"| {ms(row['astar']['prepared_s'])} / {ms(row['astar']['oneshot_s'])} "
        f"| {ms(row['tcod']['prepared_s'])} / {ms(row['tcod']['oneshot_s'])} "
        f"| {(ms(py['prepared_s']) + ' / ' + ms(py['oneshot_s'])) if py else 'n/a'} "
        f"| {row['ratio_prepared']:.1f}× ({row['fastest_peer']['prepared']}) "
        f"| {row['ratio_oneshot']:.1f}× ({row['fastest_peer']['oneshot']}) "
        f"| {row['jps']['expanded']:,} / {row['astar']['expanded']:,} | {row['jps']['cost']:.2f} |"
    )


HEADER = (
    "| map | rule | JPS ms (prepared / one-shot) | A* ms | tcod ms | pyastar2d ms "
    "| fastest peer / JPS, prepared | one-shot | expanded JPS / A* | cost |\n"
    "|---|---|---|---|---|---|---|---|---|---|"
)


def geomean(values: list[float]) -> float:
    return math.exp(sum(map(math.log, values)) / len(values)) if values else math.nan


def paper_500(repeats: int, size: int) -> list[dict]:
    """The optimal query between the Table 8 points on each of the paper's maps: the first query
    on a fresh grid (the bit tables built on the way) and the best repeated one, with A*'s."""
    from uavplan.maps import paper_3d, paper_3d_queries

    q = paper_3d_queries(size)
    rows = []
    for k in (1, 2, 3):
        grid = paper_3d(k, size=size)
        first, r = best(lambda: uavplan.shortest_path(grid, q.start, q.goal), 1)
        repeated, _ = best(lambda: uavplan.shortest_path(grid, q.start, q.goal), repeats)
        astar_s, a = best(lambda: uavplan.shortest_path(grid, q.start, q.goal, algorithm="astar"), 1)
        assert r.found and abs(r.cost - a.cost) < 1e-9, (k, r.cost, a.cost)
        row = {
            "map": k,
            "size": size,
            "start": q.start,
            "goal": q.goal,
            "algorithm": r.algorithm,
            "first_s": first,
            "repeated_s": repeated,
            "astar_s": astar_s,
            "expanded": r.expanded,
            "expanded_astar": a.expanded,
            "cost": r.cost,
        }
        rows.append(row)
        print(paper_line(row), flush=True)
    return rows


PAPER_HEADER = (
    "| map | size | ran | first query s | repeated s | A* s | expanded / A* | cost |\n"
    "|---|---:|---|---:|---:|---:|---:|---:|"
)


def paper_line(row: dict) -> str:
    return (
        f"| {row['map']} | {row['size']}³ | {row['algorithm']} | {row['first_s']:.3f} | {row['repeated_s']:.3f} "
        f"| {row['astar_s']:.3f} | {row['expanded']:,} / {row['expanded_astar']:,} | {row['cost']:.2f} |"
    )


def many_workloads(quick: bool) -> dict[str, tuple[np.ndarray, list, list]]:
    """Random maps and random free query pairs for the thread measurement (deterministic)."""
    out = {}
    for ndim, size, count in ((2, 512 if quick else 1024, 64), (3, 64 if quick else 96, 32)):
        rng = np.random.default_rng([20240601, ndim, size])
        blocked = rng.random((size,) * ndim) < 0.2
        free = np.argwhere(~blocked)
        picks = rng.choice(len(free), size=(count, 2))
        starts = [tuple(int(v) for v in free[i]) for i in picks[:, 0]]
        goals = [tuple(int(v) for v in free[j]) for j in picks[:, 1]]
        out[f"random {size}{'²' if ndim == 2 else '³'} 20%, {count} queries"] = (blocked, starts, goals)
    return out


def many_child(quick: bool, repeats: int) -> None:
    """In a child process with RAYON_NUM_THREADS set: best wall time of shortest_path_many per
    workload, as JSON on stdout."""
    times = {}
    for name, (blocked, starts, goals) in many_workloads(quick).items():
        grid = uavplan.OccupancyGrid(blocked)
        uavplan.shortest_path_many(grid, starts, goals)
        times[name] = best(lambda: uavplan.shortest_path_many(grid, starts, goals), repeats)[0]
    print(json.dumps(times))


def threads_speedup(quick: bool, repeats: int) -> list[dict]:
    """Wall time of shortest_path_many on 1 and on 2 threads (a child process each, since rayon's
    pool size is fixed per process) and their ratio."""
    walls = {}
    for threads in (1, 2):
        env = {**os.environ, "RAYON_NUM_THREADS": str(threads)}
        cmd = [sys.executable, __file__, "--many-child", "--repeats", str(repeats)] + (["--quick"] if quick else [])
        done = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
        walls[threads] = json.loads(done.stdout.strip().splitlines()[-1])
    rows = []
    for name in walls[1]:
        row = {"workload": name, "one_thread_s": walls[1][name], "two_threads_s": walls[2][name]}
        row["speedup"] = row["one_thread_s"] / row["two_threads_s"]
        rows.append(row)
        print(f"| {name} | {ms(row['one_thread_s'])} | {ms(row['two_threads_s'])} | {row['speedup']:.2f}× |", flush=True)
    return rows


THREADS_HEADER = "| shortest_path_many | 1 thread ms | 2 threads ms | speed-up |\n|---|---:|---:|---:|"

README_START = "<!-- shortest_path: generated by `python benchmarks/shortest_path.py --update-readme README.md` -->"
README_END = "<!-- end of shortest_path -->"
# The sections of the recorded full run the README shows, the random maps cut to the largest size;
# the full tables are docs/benchmarks/shortest_path.md (it includes results/shortest_path.md).
README_SECTIONS = ("## Random maps", "## 3D: the Table 8 query")


def readme_headline(recorded: str) -> str:
    """The README's shortest_path headline, cut from the recorded run's markdown: the random
    maps' table with only the largest map's rows, and the Table 8 query on the paper's 500³ maps."""
    sections = ["## " + s.strip() for s in recorded.split("\n## ")[1:] if ("## " + s).startswith(README_SECTIONS)]
    if len(sections) != len(README_SECTIONS):
        raise SystemExit(f"expected the sections {README_SECTIONS} in the recorded run, found {len(sections)} of them")
    lines = sections[0].splitlines()
    largest = max(int(line.split()[2].rstrip("²")) for line in lines if line.startswith("| random "))
    sections[0] = "\n".join(line for line in lines if not line.startswith("| random ") or line.startswith(f"| random {largest}² "))
    return "\n\n".join(s.replace("## ", "### ", 1) for s in sections)


def update_readme(path: Path, recorded: Path) -> None:
    """Replaces the README's generated block with the headline of the recorded run."""
    text = path.read_text()
    head, sep, rest = text.partition(README_START)
    _, sep2, tail = rest.partition(README_END)
    if not sep or not sep2:
        raise SystemExit(f"{path}: no block between {README_START!r} and {README_END!r}")
    path.write_text(f"{head}{README_START}\n{readme_headline(recorded.read_text())}\n{README_END}{tail}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="1024² at 20 %% and three MovingAI maps")
    parser.add_argument("--out", type=Path, default=None, help="where to write the JSON and markdown")
    parser.add_argument("--no-3d", action="store_true", help="skip the 3D cases and the thread measurement")
    parser.add_argument("--many-child", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--repeats", type=int, default=3, help=argparse.SUPPRESS)
    parser.add_argument(
        "--update-readme",
        type=Path,
        default=None,
        help="rewrite this README's generated block from the recorded full run (results/shortest_path.md) and exit",
    )
    args = parser.parse_args(argv)
    if args.update_readme is not None:
        update_readme(args.update_readme, RESULTS / "shortest_path.md")
        return 0
    if args.many_child:
        many_child(args.quick, args.repeats)
        return 0
    cfg = Config(scenarios=5, seed=20240601)
    if args.quick:
        cfg = replace(cfg, scenarios=2, movingai_2d=("arena", "room-64-64-8", "Berlin_1_256"))
    sizes = (1024,) if args.quick else (1024, 2048)
    densities = (0.2,) if args.quick else (0.2, 0.3)
    peers: dict[str, Any] = {"tcod": TcodPeer()}
    try:
        peers["pyastar2d"] = PyAstar2dPeer()
    except ImportError as exc:
        print(f"pyastar2d not installed ({exc}); skipping it", file=sys.stderr)
    print(HEADER)
    rows: list[dict] = []
    for size in sizes:
        for density in densities:
            p = random_problem(size, density, 2, cfg.seed)
            for cc in (False, True):
                rows += measure(p.name, p.blocked, p.queries, cc, peers, 3 if size <= 1024 else 2)
    if not args.quick:
        for density in densities:
            p = random_problem(4096, density, 2, cfg.seed)
            for cc in (False, True):
                rows += measure(p.name, p.blocked, p.queries, cc, peers, 1)
    movingai = []
    for p in movingai_problems(cfg, 2):
        for cc in (False, True):
            movingai += measure(p.name, p.blocked, p.queries, cc, peers, 3)
    random_3d, movingai_3d, paper, threads = [], [], [], []
    if not args.no_3d:
        print("\n3D\n" + HEADER)
        tcod = {"tcod": peers["tcod"]}
        for size, cc in ((64, False), (64, True)) if args.quick else ((96, False), (128, True)):
            p = random_problem(size, 0.2, 3, cfg.seed)
            random_3d += measure(p.name, p.blocked, p.queries, cc, tcod, 2, "auto", 5)
        cfg3 = replace(cfg, scenarios=2 if args.quick else 3)
        if args.quick:
            cfg3 = replace(cfg3, movingai_3d=("Simple",))
        for p in movingai_problems(cfg3, 3):
            movingai_3d += measure(p.name, p.blocked, p.queries, False, tcod, 1, "auto", 5)
        print("\n" + PAPER_HEADER)
        paper = paper_500(3, 100 if args.quick else 500)
        print("\n" + THREADS_HEADER)
        threads = threads_speedup(args.quick, 3)
    summary = {}
    for cc in (False, True):
        rule = CONVENTIONS[cc]
        mine = [r for r in movingai if r["rule"] == rule]
        summary[rule] = {
            "movingai_geomean_tcod_over_jps_prepared": geomean([r["ratio_tcod_prepared"] for r in mine]),
            "movingai_geomean_astar_over_jps_prepared": geomean([r["jps_over_astar_prepared"] for r in mine]),
            "movingai_expanded_jps": sum(r["jps"]["expanded"] for r in mine),
            "movingai_expanded_astar": sum(r["astar"]["expanded"] for r in mine),
            "random_min_ratio_prepared": min((r["ratio_prepared"] for r in rows if r["rule"] == rule), default=math.nan),
            "random_min_ratio_oneshot": min((r["ratio_oneshot"] for r in rows if r["rule"] == rule), default=math.nan),
        }
    beats_pyastar = [
        r["pyastar2d"]["oneshot_s"] / r["jps"]["oneshot_s"] for r in rows + movingai if "pyastar2d" in r
    ]
    summary["min_pyastar2d_oneshot_over_jps_oneshot"] = min(beats_pyastar, default=math.nan)
    if not args.no_3d:
        summary["3d"] = {
            "tcod_over_ours_prepared": {f"{r['map']} {r['rule']} {r['start']}": r["ratio_tcod_prepared"] for r in random_3d + movingai_3d},
            "tcod_over_ours_oneshot": {f"{r['map']} {r['rule']} {r['start']}": r["tcod"]["oneshot_s"] / r["jps"]["oneshot_s"] for r in random_3d + movingai_3d},
            "warframe_geomean_tcod_over_jps_prepared": geomean([r["ratio_tcod_prepared"] for r in movingai_3d]),
            "warframe_geomean_astar_over_jps_prepared": geomean([r["jps_over_astar_prepared"] for r in movingai_3d]),
            "warframe_expanded_jps": sum(r["jps"]["expanded"] for r in movingai_3d),
            "warframe_expanded_astar": sum(r["astar"]["expanded"] for r in movingai_3d),
            "paper_first_query_max_s": max(r["first_s"] for r in paper),
            "paper_repeated_query_max_s": max(r["repeated_s"] for r in paper),
            "shortest_path_many_speedup_1_to_2_threads": {r["workload"]: r["speedup"] for r in threads},
        }
    meta = run_meta("benchmarks/shortest_path.py", argv)
    out = args.out or RESULTS / ("shortest_path-quick" if args.quick else "shortest_path")
    out.parent.mkdir(parents=True, exist_ok=True)
    Path(f"{out}.json").write_text(
        json.dumps(
            {
                "meta": meta,
                "summary": summary,
                "random": rows,
                "movingai": movingai,
                "random_3d": random_3d,
                "movingai_3d": movingai_3d,
                "paper_3d": paper,
                "threads": threads,
            },
            indent=1,
            default=to_json,
        )
    )
    md = [f"# shortest_path benchmark\n\n`{meta['command']}` on {meta['cpu']} ({meta['machine']}), {meta['date']}\n"]
    md += ["## Random maps\n", HEADER, *map(line, rows), "", "## MovingAI 2D\n", HEADER, *map(line, movingai), ""]
    if not args.no_3d:
        md += ["## 3D: random maps and MovingAI Warframe maps, against tcod\n", HEADER]
        md += [*map(line, random_3d + movingai_3d), ""]
        md += ["## 3D: the Table 8 query on the paper's maps (uavplan.maps.paper_3d)\n", PAPER_HEADER]
        md += [*map(paper_line, paper), ""]
        md += ["## shortest_path_many, 1 and 2 threads (RAYON_NUM_THREADS, a child process each)\n", THREADS_HEADER]
        md += [
            f"| {r['workload']} | {ms(r['one_thread_s'])} | {ms(r['two_threads_s'])} | {r['speedup']:.2f}× |"
            for r in threads
        ]
        md += [""]
    md += ["## Summary\n", "```", json.dumps(summary, indent=1), "```", ""]
    Path(f"{out}.md").write_text("\n".join(md))
    print(json.dumps(summary, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
