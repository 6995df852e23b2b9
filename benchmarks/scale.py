#!/usr/bin/env python3
"""Does shortest_path's cost follow the work on a huge grid? (issue 24, item 1)

On an N x N free grid (default 20000², a 381 MiB boolean array) the query (5, 5) -> (10, 10):
- one-shot: one ``shortest_path`` call from the NumPy array, in a fresh child process: its wall
  time and the extra peak memory it takes (growth of the process's peak resident set over the
  peak after the array was made and written), against the array's bytes;
- prepared: on one ``OccupancyGrid``, the first query and the best of the repeated ones, while
  the grid has no bit tables yet and again after a long ``algorithm="jps"`` query has built them.

Targets: one-shot under 0.5 s with extra memory at most 1.05x the array; repeated prepared
queries under 1 ms. Results go to benchmarks/results/scale.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).resolve().parent / "results"
QUERY = ((5, 5), (10, 10))


def peak_bytes() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def cpu_s() -> float:
    u = resource.getrusage(resource.RUSAGE_SELF)
    return u.ru_utime + u.ru_stime


def one_shot(n: int, algorithm: str) -> dict:
    """In this (fresh) process: the array, then one call from it."""
    blocked = np.zeros((n, n), dtype=bool)
    blocked.fill(False)  # written, so resident before the call
    import uavplan

    before = peak_bytes()
    c0, t0 = cpu_s(), time.perf_counter()
    r = uavplan.shortest_path(blocked, *QUERY, algorithm=algorithm)
    wall, cpu = time.perf_counter() - t0, cpu_s() - c0
    extra = peak_bytes() - before
    return {
        "wall_s": wall,
        "cpu_s": cpu,
        "extra_bytes": extra,
        "array_bytes": blocked.nbytes,
        "extra_over_array": extra / blocked.nbytes,
        "algorithm": r.algorithm,
        "cost": r.cost,
        "expanded": r.expanded,
    }


def best_of(run, repeats: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = run()
        times.append(time.perf_counter() - t0)
    return min(times), out


def prepared(n: int, repeats: int) -> dict:
    import uavplan

    grid = uavplan.OccupancyGrid(np.zeros((n, n), dtype=bool))
    query = lambda: uavplan.shortest_path(grid, *QUERY)  # noqa: E731
    first, r0 = best_of(query, 1)
    again, r1 = best_of(query, repeats)
    t0 = time.perf_counter()
    uavplan.shortest_path(grid, (0, 0), (n - 1, n // 2), algorithm="jps")  # builds the bit tables
    tables = time.perf_counter() - t0
    first_jps, r2 = best_of(query, 1)
    again_jps, r3 = best_of(query, repeats)
    astar, _ = best_of(lambda: uavplan.shortest_path(grid, *QUERY, algorithm="astar"), repeats)
    for r in (r0, r1, r2, r3):
        assert r.found and abs(r.cost - 5 * 2**0.5) < 1e-9, r
    return {
        "no_tables": {"first_s": first, "repeated_s": again, "algorithm": r1.algorithm},
        "long_jps_query_s": tables,
        "with_tables": {"first_s": first_jps, "repeated_s": again_jps, "algorithm": r3.algorithm},
        "astar_repeated_s": astar,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--out", default=str(RESULTS / "scale.json"))
    args = ap.parse_args()
    if args.child:
        print(json.dumps(one_shot(args.size, args.child)))
        return 0

    def child(algorithm: str) -> dict:
        cmd = [sys.executable, __file__, "--child", algorithm, "--size", str(args.size)]
        return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)

    once, once_astar = child("auto"), child("astar")
    prep = prepared(args.size, args.repeat)
    n = args.size
    meta = {
        "command": " ".join([Path(sys.executable).name, *sys.argv]),
        "date": time.strftime("%Y-%m-%d %H:%M"),
        "threads": os.environ.get("RAYON_NUM_THREADS"),
    }
    Path(args.out).write_text(json.dumps({"meta": meta, "size": n, "one_shot": once, "one_shot_astar": once_astar, "prepared": prep}, indent=1))
    ms = lambda s: f"{s * 1e3:.3g} ms"  # noqa: E731
    md = [
        f"# shortest_path on a {n}² free grid, (5, 5) -> (10, 10)",
        "",
        f"`{meta['command']}` on {meta['date']}.",
        "",
        "| case | time | target | met | notes |",
        "|---|---:|---|---|---|",
        f"| one-shot from the array | {ms(once['wall_s'])} (CPU {ms(once['cpu_s'])}) | < 500 ms "
        f"| {'yes' if once['wall_s'] < 0.5 else 'no'} | ran {once['algorithm']}, {once['expanded']} expanded; "
        f"`astar` one-shot in the same run: {ms(once_astar['wall_s'])} (CPU {ms(once_astar['cpu_s'])}), "
        f"{once_astar['extra_over_array']:.3f}× |",
        f"| one-shot extra peak memory | {once['extra_bytes'] / 2**20:.0f} MiB = {once['extra_over_array']:.3f}× "
        f"the {once['array_bytes'] / 2**20:.0f} MiB array | ≤ 1.05× | {'yes' if once['extra_over_array'] <= 1.05 else 'no'} "
        "| the grid's own copy is 1.0× |",
        f"| prepared, first query (no bit tables) | {ms(prep['no_tables']['first_s'])} | | | |",
        f"| prepared, repeated (no bit tables) | {ms(prep['no_tables']['repeated_s'])} | < 1 ms "
        f"| {'yes' if prep['no_tables']['repeated_s'] < 1e-3 else 'no'} | ran {prep['no_tables']['algorithm']} |",
        f"| a long `jps` query (builds the tables) | {ms(prep['long_jps_query_s'])} | | | |",
        f"| prepared, first query (tables built) | {ms(prep['with_tables']['first_s'])} | | | |",
        f"| prepared, repeated (tables built) | {ms(prep['with_tables']['repeated_s'])} | < 1 ms "
        f"| {'yes' if prep['with_tables']['repeated_s'] < 1e-3 else 'no'} | ran {prep['with_tables']['algorithm']} |",
        f"| `astar`, repeated | {ms(prep['astar_repeated_s'])} | | | |",
        "",
    ]
    Path(args.out).with_suffix(".md").write_text("\n".join(md))
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
